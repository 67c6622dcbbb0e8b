"""Colours shared by the pictures and the DOT exports."""

from __future__ import annotations

ROBOT_COLOUR = "#c6dbef"
OBJECT_COLOUR = "#fdf1dc"
EDGE_COLOUR = "#444444"

# One fill per supervisor state kind (a colour-blind-safe light palette).
KIND_COLOURS = {
    "free_motion": "#dbe9f6",
    "action": "#fdd9b5",
    "holding": "#d4edd0",
    "interaction": "#e3d7f0",
}
KIND_LEGEND = {
    "free_motion": "free motion",
    "action": "action (approach X)",
    "holding": "holding X",
    "interaction": "interaction X with Y",
}
