"""The fixtures' true geometry as triangle meshes and line segments, in the base frame.

The funnel is drawn as the surface the law of eq. 1-4 bounds: inside the funnel a reference
at height z over the grasp point is pulled to within α(z)·radius of the axis, with
α = log(1 + z) (PAPER.md §3), so the drawn horn has radius α(z)·radius at height z. Its
capture volume (radius, depth: where the law acts at all) is drawn as a faint cylinder
outline. A region is a box aligned with its object's frame.
"""

from __future__ import annotations

import math

import numpy as np

from afford.constraints import Funnel, Region, alpha_paper

RINGS = 24  # heights sampled along the funnel axis
SIDES = 32  # points around each ring


def funnel_surface(f: Funnel, rings: int = RINGS, sides: int = SIDES) -> tuple[np.ndarray, np.ndarray]:
    """The bound surface r(z) = log(1 + z)·radius, 0 ≤ z ≤ depth: (vertices (m, 3), faces (k, 3)).

    Heights are spaced more densely near the point, where the radius changes fastest.
    """
    zs = f.depth * (np.linspace(0.0, 1.0, rings + 1) ** 1.5)
    th = np.linspace(0.0, 2.0 * math.pi, sides, endpoint=False)
    r = np.array([alpha_paper(float(z)) * f.radius for z in zs])
    local = np.stack([
        (r[:, None] * np.cos(th)[None, :]).ravel(),
        (r[:, None] * np.sin(th)[None, :]).ravel(),
        np.repeat(zs, sides),
    ], axis=1)
    verts = f.point + local @ f.frame.T
    i = np.arange(rings)[:, None] * sides
    j = np.arange(sides)[None, :]
    a, b = i + j, i + (j + 1) % sides
    c, d = a + sides, b + sides
    faces = np.concatenate([np.stack([a, b, d], -1).reshape(-1, 3),
                            np.stack([a, d, c], -1).reshape(-1, 3)])
    return verts.astype(np.float32), faces.astype(np.uint32)


def funnel_outline(f: Funnel, sides: int = SIDES) -> np.ndarray:
    """The capture cylinder (radius, depth) and the axis as segments (n, 2, 3)."""
    th = np.linspace(0.0, 2.0 * math.pi, sides + 1)
    ring = np.stack([np.cos(th), np.sin(th), np.zeros_like(th)], 1) * f.radius
    segs = []
    for z in (0.0, f.depth):
        pts = ring + [0.0, 0.0, z]
        segs += [(pts[k], pts[k + 1]) for k in range(sides)]
    for k in range(0, sides, sides // 4):
        segs.append((ring[k], ring[k] + [0.0, 0.0, f.depth]))
    segs.append((np.zeros(3), np.array([0.0, 0.0, f.depth])))
    local = np.asarray(segs, dtype=float)
    return (f.point + local @ f.frame.T).astype(np.float32)


def region_box(r: Region) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(center (3,), wxyz (4,), dimensions (3,)) of a region's box."""
    return r.center, rotation_wxyz(r.rotation), r.size


def rotation_wxyz(rot: np.ndarray) -> np.ndarray:
    """A rotation matrix as a unit quaternion (w, x, y, z), w ≥ 0."""
    m = np.asarray(rot, dtype=float)
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s]
    a = np.asarray(q)
    a /= np.linalg.norm(a)
    return -a if a[0] < 0 else a
