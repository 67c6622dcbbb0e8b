"""Colours, fonts and spacing shared by the figures and the DOT exports."""

from __future__ import annotations

FONT = "DejaVu Sans"  # ships with matplotlib: the same glyphs, hence the same bytes, everywhere

ROBOT_COLOUR = "#c6dbef"
OBJECT_COLOUR = "#fdf1dc"
FRAME_COLOUR = "#b0b0b0"
EDGE_COLOUR = "#444444"
BORDER_COLOUR = "#333333"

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

NAME_PT = 9.0  # [pt] node and state names
SMALL_PT = 7.0  # [pt] constraint line under a state name
EDGE_PT = 7.5  # [pt] edge labels
PAD = 0.09  # [in] padding inside a box
LINE_GAP = 0.04  # [in] between the lines of a box
