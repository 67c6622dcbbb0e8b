"""Tracking: the operator's torso frame from the skeleton, and hands in it (PAPER.md §5).

Equations 6-12 of the paper's appendix A, from the left shoulder LS, right shoulder RS,
neck NE and torso TO in camera coordinates:
ũ_y = (LS − RS)/|LS − RS|, u_z = (NE − TO)/|NE − TO|, u_x = ũ_y × u_z, u_y = u_z × u_x,
R_CT = (u_x u_y u_z) (the torso axes in camera coordinates), c = TO.
Two corrections to a literal reading: u_x is normalised (ũ_y and u_z are rarely exactly
orthogonal, so ũ_y × u_z is shorter than 1), and a camera point goes to the torso frame
with the inverse transform, ᵀx = R_CTᵀ (ᶜx − c); eq. 12 writes T_{T,C} ᶜx, which would map
torso coordinates to the camera, not the other way.

The torso frame is taken to coincide with the robot base frame up to a fixed offset
(`BaseMapping`): x_B = x_T + offset. The default offset puts a relaxed hand, held forward at
about elbow height, in front of the robot over the table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike

# Torso (OpenNI's mid-torso joint) -> robot base [m]. A hand held forward at working height
# is about (0.30, ±0.15, 0.0) in the torso frame; +0.35 m in x puts it at x ≈ 0.65 m, the
# middle of the paper's table workspace (`--offset` moves it for another arm). Documented in
# docs/runtime.md.
DEFAULT_OFFSET = (0.35, 0.0, 0.0)
MIN_SEGMENT = 1e-3  # [m]: shoulders or neck-torso closer than this give no frame


Vec = Sequence[float] | np.ndarray  # a point as 3 numbers: a tuple, a list, a (3,) array


def _cross(a: Vec, b: Vec) -> tuple[float, float, float]:
    # Plain floats: np.cross is slow for 3-vectors in a tick.
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _unit(v: Vec) -> tuple[float, float, float] | None:
    n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    if not n > MIN_SEGMENT:  # also False for NaN
        return None
    return (v[0] / n, v[1] / n, v[2] / n)


def _sub(a: Vec, b: Vec) -> tuple[float, float, float]:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@dataclass(frozen=True, eq=False)
class TorsoFrame:
    """The torso frame in camera coordinates: R (columns u_x, u_y, u_z) and origin c [m]."""

    rotation: np.ndarray
    origin: np.ndarray

    def to_torso(self, x_camera: ArrayLike) -> np.ndarray:
        """ᵀx = Rᵀ (ᶜx − c) for one point (3,) or many (N, 3) [m]."""
        d = np.asarray(x_camera, dtype=float) - self.origin
        x: np.ndarray = d @ self.rotation  # row-vector form of Rᵀ d
        return x

    def to_camera(self, x_torso: ArrayLike) -> np.ndarray:
        """ᶜx = R ᵀx + c, the forward transform."""
        x: np.ndarray = np.asarray(x_torso, dtype=float) @ self.rotation.T + self.origin
        return x


def torso_frame(ls: Vec, rs: Vec, ne: Vec, to: Vec) -> TorsoFrame | None:
    """Eq. 6-11 from four camera-frame joints [m]; None when the joints give no frame."""
    uy_t = _unit(_sub(ls, rs))
    uz = _unit(_sub(ne, to))
    if uy_t is None or uz is None:
        return None
    ux = _unit(_cross(uy_t, uz))  # zero when the shoulders line up with the spine
    if ux is None or not all(math.isfinite(c) for c in to):
        return None
    uy = _cross(uz, ux)
    rot = np.array([[ux[0], uy[0], uz[0]], [ux[1], uy[1], uz[1]], [ux[2], uy[2], uz[2]]])
    return TorsoFrame(rot, np.array(to, dtype=float))


@dataclass(frozen=True)
class BaseMapping:
    """Torso frame -> robot base frame: x_B = x_T + offset [m] (the frames are coherent)."""

    offset: tuple[float, float, float] = DEFAULT_OFFSET
    _off: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        off = np.asarray(self.offset, dtype=float)
        if off.shape != (3,) or not np.all(np.isfinite(off)):
            raise ValueError("the base offset is 3 finite numbers [m]")
        object.__setattr__(self, "_off", off)

    def to_base(self, x_torso: ArrayLike) -> np.ndarray:
        x: np.ndarray = np.asarray(x_torso, dtype=float) + self._off
        return x

    def to_torso(self, x_base: ArrayLike) -> np.ndarray:
        x: np.ndarray = np.asarray(x_base, dtype=float) - self._off
        return x


DEFAULT_MAPPING = BaseMapping()  # the paper's torso -> base offset: one instance, shared


def hand_in_base(ls: Vec, rs: Vec, ne: Vec, to: Vec, hand: Vec,
                 mapping: BaseMapping = DEFAULT_MAPPING) -> np.ndarray | None:
    """One skeleton sample (camera frame) -> the hand in the robot base frame, or None (gap).

    The per-tick path: the same equations as `torso_frame` and `TorsoFrame.to_torso`, in
    plain floats (a few µs instead of tens with small numpy arrays).
    """
    uy_t = _unit(_sub(ls, rs))
    uz = _unit(_sub(ne, to))
    if uy_t is None or uz is None:
        return None
    ux = _unit(_cross(uy_t, uz))
    if ux is None:
        return None
    uy = _cross(uz, ux)
    d = _sub(hand, to)
    if not (math.isfinite(d[0]) and math.isfinite(d[1]) and math.isfinite(d[2])):
        return None
    x = (ux[0] * d[0] + ux[1] * d[1] + ux[2] * d[2],  # Rᵀ d: the rows of Rᵀ are u_x, u_y, u_z
         uy[0] * d[0] + uy[1] * d[1] + uy[2] * d[2],
         uz[0] * d[0] + uz[1] * d[1] + uz[2] * d[2])
    if not (math.isfinite(x[0]) and math.isfinite(x[1]) and math.isfinite(x[2])):
        return None
    off = mapping.offset
    return np.array((x[0] + off[0], x[1] + off[1], x[2] + off[2]))
