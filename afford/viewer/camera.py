"""Where the viewer's camera starts: looking at the work between the robot's base and the objects,
from as far as the arm reaches (a desk arm close up, a two-armed robot from the room's corner)."""

from __future__ import annotations

import numpy as np

from afford.viewer.world import World

SIDE = np.array([0.71, -0.58, 0.41])  # the unit direction from the work to the camera: front left, above
DISTANCE_PER_REACH = 1.35  # the camera's distance over the arm's reach
LIFT_PER_REACH = 0.07  # the point looked at, above the work's middle, over the reach


def start_camera(world: World, reach: float) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """(position, look-at) [m, base] for a robot of `reach` [m] and the world's objects."""
    points = [pose[:3, 3] for pose in world.nominal.values()]
    middle = 0.5 * np.mean(points, axis=0) if points else np.zeros(3)  # between the base and the objects
    look = middle + [0.0, 0.0, LIFT_PER_REACH * reach]
    eye = look + DISTANCE_PER_REACH * reach * SIDE / np.linalg.norm(SIDE)
    return (float(eye[0]), float(eye[1]), float(eye[2])), (float(look[0]), float(look[1]), float(look[2]))
