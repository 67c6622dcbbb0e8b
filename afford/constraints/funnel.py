"""The approach funnel of paper III-C, equations 1-4, exactly as PAPER.md §3 states it.

{Approach} frame A: origin at the grasp `point`, z along `axis`, x-y any orthonormal
completion. With ᴬx̄ = R_BAᵀ (ᴮx̄ − point) = (x, y, z):
α = log(1 + z) for z ≥ 0, α = 0 for z < 0 (z in metres), ᴬx̃ = (αx, αy, z),
ᴮx̃ = point + R_BA ᴬx̃. The law acts inside the funnel (lateral distance ≤ radius and
z ≤ depth); outside it the fixture is disabled and the reference passes through.

Note: α < 1 for z < e − 1 ≈ 1.72 m, so inside a 0.4 m deep funnel the lateral offset is
scaled down everywhere (α(0.4) ≈ 0.336): entering the funnel is a jump of the reference,
which the IK's joint velocity bounds absorb. The optional `law="rim"` variant is continuous
at the rim instead (α reaches 1 at z = depth and across an outer lateral band); it is never
the default.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from afford.constraints.constraint_protocol import complete_frame, mat3, vec3
from afford.constraints.fixture_bounds import check_lengths

AXIS_MIN_NORM = 1e-12  # [m] an axis shorter than this has no direction

LAWS = ("paper", "rim")
RIM_BAND = 0.2  # the rim law blends α to 1 over the outer 20 % of the radius


def alpha_paper(z: float) -> float:
    """The paper's scaling, eq. 3: log(1 + z) for z ≥ 0, else 0 [z in m]."""
    return math.log1p(z) if z > 0.0 else 0.0


def alpha_rim(z: float, r: float, radius: float, depth: float) -> float:
    """The rim-continuous variant: log(1 + (e − 1) z / depth), blended to 1 near r = radius."""
    a = math.log1p((math.e - 1.0) * min(z, depth) / depth) if z > 0.0 else 0.0
    s = (r / radius - (1.0 - RIM_BAND)) / RIM_BAND
    if s > 0.0:
        s = min(s, 1.0)
        a += (1.0 - a) * s * s * (3.0 - 2.0 * s)  # smoothstep: continuous, no kink at 1-band
    return a


@dataclass(frozen=True, eq=False)
class Funnel:
    """An approach funnel in the base frame.

    Attributes:
        point: grasp (or contact) point, origin of {Approach} [m, base].
        frame: R_BA, columns the {Approach} x, y, z axes in base coordinates.
        radius: lateral half-width [m]; beyond it the operator has left.
        depth: extent along the axis from the point [m]; beyond it the operator has left.
        node: the graph node the funnel belongs to; label its affordance label.
        local_point, local_axis: the same in the object frame, to re-place it.
        law: "paper" (default, eq. 3) or "rim" (continuous at the rim).
    """

    point: np.ndarray
    frame: np.ndarray
    radius: float = 0.10
    depth: float = 0.40
    node: str = ""
    label: str | None = None
    local_point: np.ndarray | None = None
    local_axis: np.ndarray | None = None
    law: str = "paper"
    _rt: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "point", vec3(self.point, "funnel point"))
        object.__setattr__(self, "frame", mat3(self.frame, "funnel frame"))
        check_lengths([self.radius], "funnel radius")  # the compiler's rule (fixture_bounds)
        check_lengths([self.depth], "funnel depth")
        if self.law not in LAWS:
            raise ValueError(f"unknown funnel law {self.law!r}; one of {', '.join(LAWS)}")
        object.__setattr__(self, "_rt", np.ascontiguousarray(self.frame.T))

    @classmethod
    def from_axis(cls, point: Any, axis: Any, radius: float = 0.10, depth: float = 0.40,
                  **kw: Any) -> Funnel:
        """A funnel from its point and approach axis (the x-y completion is arbitrary)."""
        a = vec3(axis, "funnel axis")
        if np.linalg.norm(a) < AXIS_MIN_NORM:
            raise ValueError("funnel axis has zero length")
        return cls(point=point, frame=complete_frame(a), radius=radius, depth=depth, **kw)

    @property
    def axis(self) -> np.ndarray:
        z: np.ndarray = self.frame[:, 2]
        return z

    @property
    def goal(self) -> np.ndarray:
        return self.point

    def local(self, x: np.ndarray) -> np.ndarray:
        """ᴬx = R_BAᵀ (x − point), eq. 1 with the inverse transform [m]."""
        a: np.ndarray = self._rt @ (x - self.point)
        return a

    def alpha(self, a: np.ndarray) -> float:
        """α for a point a given in {Approach} coordinates."""
        if self.law == "paper":
            return alpha_paper(a[2])
        return alpha_rim(a[2], math.hypot(a[0], a[1]), self.radius, self.depth)

    def _inside_local(self, a: np.ndarray) -> bool:
        return bool(a[0] * a[0] + a[1] * a[1] <= self.radius * self.radius and a[2] <= self.depth)

    def apply(self, x: np.ndarray) -> np.ndarray:
        """ᴮx̃ (eq. 2-4) inside the funnel; x itself outside, where the fixture is off."""
        a = self.local(x)
        if not self._inside_local(a):
            return np.array(x, dtype=float)
        k = self.alpha(a)
        constrained: np.ndarray = self.point + self.frame @ np.array([k * a[0], k * a[1], a[2]])
        return constrained

    def inside(self, x: np.ndarray) -> bool:
        return self._inside_local(self.local(x))

    def left(self, x: np.ndarray) -> bool:
        """Left laterally (√(x² + y²) > radius) or beyond the depth (z > depth)."""
        return not self.inside(x)

    def lateral(self, x: np.ndarray) -> float:
        """Distance of x from the approach axis [m]."""
        a = self.local(x)
        return math.hypot(a[0], a[1])

    def at_goal(self, x: np.ndarray, tol: float) -> bool:
        d = x - self.point
        return float(d @ d) <= tol * tol

    def rows(self, x: np.ndarray, margin: float = 0.005) -> tuple[np.ndarray, np.ndarray]:
        """Four rows bounding the end effector's lateral offset in {Approach}.

        The half-width is the constrained reference's own lateral extent at x's depth,
        α·radius, plus `margin` [m], so the rows hold the end effector in the shrinking
        funnel even while it lags behind its reference.
        """
        a = self.local(x)
        w = self.alpha(a) * self.radius + margin
        ex, ey = self.frame[:, 0], self.frame[:, 1]
        A = np.vstack([ex, -ex, ey, -ey])
        return A, A @ self.point + w

    def placed(self, pose: np.ndarray) -> Funnel:
        """The funnel on its object at `pose` (4x4, base <- object), from the local parts."""
        if self.local_point is None or self.local_axis is None:
            raise ValueError(f"funnel on {self.node!r} has no local parts to re-place it")
        rot, pos = pose[:3, :3], pose[:3, 3]
        return Funnel.from_axis(
            rot @ self.local_point + pos, rot @ self.local_axis, self.radius, self.depth,
            node=self.node, label=self.label, local_point=self.local_point,
            local_axis=self.local_axis, law=self.law,
        )

    def shifted(self, offset: np.ndarray) -> Funnel:
        return Funnel(
            self.point + offset, self.frame, self.radius, self.depth, node=self.node,
            label=self.label, local_point=self.local_point, local_axis=self.local_axis,
            law=self.law,
        )

    def with_law(self, law: str) -> Funnel:
        return Funnel(
            self.point, self.frame, self.radius, self.depth, node=self.node, label=self.label,
            local_point=self.local_point, local_axis=self.local_axis, law=law,
        )
