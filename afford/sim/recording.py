"""Writing recordings: the CSV writer, and the same hand seen by a camera (skeleton rows).

The camera stands 2.3 m in front of the operator, whose torso sways a little (2 cm, 3
degrees of yaw): the torso-frame estimation must undo it. `afford operator --skeleton`
writes its recordings through it; studies/kitchen_recording.py makes the bundled ones.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from afford.runtime.tracking import DEFAULT_MAPPING, BaseMapping


def torso_motion(t: np.ndarray):
    """The operator's torso in the camera frame over time: rotations (N,3,3), origins (N,3)."""
    # Camera frame: x to the camera's left, y up, z from the camera towards the operator;
    # the operator faces the camera, so torso forward = -z, torso left = -x, torso up = +y.
    base = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]])
    yaw = math.radians(3.0) * np.sin(2 * math.pi * 0.15 * t)
    rots = np.empty((len(t), 3, 3))
    for k, a in enumerate(yaw):
        c, s = math.cos(a), math.sin(a)
        rots[k] = base @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    origins = np.column_stack([0.02 * np.sin(2 * math.pi * 0.1 * t), -0.1 + 0 * t,
                               2.3 + 0.02 * np.sin(2 * math.pi * 0.07 * t)])
    return rots, origins


def skeleton_rows(t, x_base, gripper, arm: str = "left", mapping: BaseMapping = DEFAULT_MAPPING):
    """Camera-frame skeleton rows whose `arm` hand is x_base (robot base frame)."""
    rots, origins = torso_motion(t)
    joints_t = {"ls": (0.0, 0.18, 0.30), "rs": (0.0, -0.18, 0.30), "neck": (0.0, 0.0, 0.32),
                "torso": (0.0, 0.0, 0.0)}
    rest = np.array([0.05, -0.2 if arm == "left" else 0.2, -0.25])  # the other hand hangs down
    rows = []
    for k in range(len(t)):
        def cam(v: np.ndarray | tuple[float, ...], k: int = k) -> np.ndarray:
            return rots[k] @ np.asarray(v) + origins[k]

        hand = cam(mapping.to_torso(x_base[k]))
        other = cam(rest)
        pts = [cam(joints_t[j]) for j in ("ls", "rs", "neck", "torso")]
        lh, rh = (hand, other) if arm == "left" else (other, hand)
        rows.append([t[k], *np.concatenate(pts + [lh, rh]), gripper[k]])
    return rows


def write_csv(path: Path, header: list[str], rows, digits: int = 5) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", encoding="utf-8", newline="") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(f"{v:.{digits}f}" if i else f"{v:.4f}" for i, v in enumerate(r)) + "\n")
