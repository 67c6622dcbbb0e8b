"""The funnel law (PAPER.md §3, eq. 1-4), the region lock and their spec dicts."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from afford.constraints import Funnel, Region, alpha_paper, complete_frame, from_spec

finite = st.floats(-1.0, 1.0, allow_nan=False)
vec = st.tuples(finite, finite, finite).map(np.array)
unit = vec.filter(lambda v: np.linalg.norm(v) > 0.1).map(lambda v: v / np.linalg.norm(v))
angle = st.floats(0.0, 2 * math.pi)


def rot_about(axis, theta):
    """Rotation by theta about a unit axis (Rodrigues)."""
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(theta) * k + (1 - math.cos(theta)) * k @ k


@settings(max_examples=200, deadline=None)
@given(point=vec, axis=unit, theta=angle, x=vec)
def test_law_is_invariant_to_the_xy_choice(point, axis, theta, x):
    f1 = Funnel.from_axis(point, axis, 0.3, 0.5)
    # Spin the x-y pair about the axis: the constrained reference must not change.
    frame2 = rot_about(axis, theta) @ f1.frame
    f2 = Funnel(point, frame2, 0.3, 0.5)
    # On the rim itself (lateral = radius to rounding) inside/outside is decided by the last ulp.
    assume(abs(f1.lateral(x) - 0.3) > 1e-9)
    assert np.allclose(f1.apply(x), f2.apply(x), atol=1e-9)
    assert f1.inside(x) == f2.inside(x)


@settings(max_examples=200, deadline=None)
@given(point=vec, axis=unit, x=vec)
def test_law_matches_equations_1_to_4(point, axis, x):
    f = Funnel.from_axis(point, axis, 0.5, 0.6)
    a = f.frame.T @ (x - point)  # eq. 1
    inside = math.hypot(a[0], a[1]) <= 0.5 and a[2] <= 0.6
    alpha = math.log(1 + a[2]) if a[2] >= 0 else 0.0  # eq. 3
    expected = point + f.frame @ np.array([alpha * a[0], alpha * a[1], a[2]])  # eq. 2, 4
    assert np.allclose(f.apply(x), expected if inside else x, atol=1e-12)


@given(z=st.floats(-2.0, 2.0))
def test_alpha(z):
    assert math.isclose(alpha_paper(z), math.log(1 + z) if z > 0 else 0.0, rel_tol=1e-12, abs_tol=1e-15)
    assert alpha_paper(0.0) == 0.0
    assert math.isclose(alpha_paper(0.4), 0.33647, rel_tol=1e-4)


@settings(max_examples=100, deadline=None)
@given(point=vec, axis=unit, lat=st.tuples(finite, finite))
def test_reference_is_on_the_axis_at_the_grasp_point(point, axis, lat):
    f = Funnel.from_axis(point, axis, 2.0, 0.4)
    # any point of the grasp plane (z = 0) inside the funnel maps onto the grasp point
    x = point + f.frame[:, 0] * lat[0] + f.frame[:, 1] * lat[1]
    assert np.allclose(f.apply(x), point, atol=1e-12)
    # below the point (z < 0): alpha = 0, the reference stays on the axis, z kept
    below = x - 0.1 * axis
    assert np.allclose(f.apply(below), point - 0.1 * axis, atol=1e-12)


@given(r=st.floats(0.0, 0.3), z=st.floats(-0.2, 0.7))
def test_leave_detection(r, z):
    f = Funnel.from_axis([0.7, 0.0, 0.0], [0, 0, 1], radius=0.1, depth=0.4)
    x = np.array([0.7 + r, 0.0, z])
    assert f.left(x) == (r > 0.1 or z > 0.4)
    assert f.inside(x) == (not f.left(x))


def test_lateral_offset_shrinks_with_depth():
    f = Funnel.from_axis([0, 0, 0], [0, 0, 1], radius=0.1, depth=0.4)
    offsets = [np.linalg.norm(f.apply(np.array([0.05, 0.0, z]))[:2]) for z in (0.4, 0.2, 0.05, 0.0)]
    assert offsets == sorted(offsets, reverse=True) and offsets[-1] == 0.0
    assert math.isclose(offsets[0], 0.05 * math.log(1.4))


@settings(max_examples=100, deadline=None)
@given(phi=angle, z=st.floats(0.01, 0.39))
def test_rim_variant_is_continuous_at_the_rim(phi, z):
    f = Funnel.from_axis([0, 0, 0], [0, 0, 1], radius=0.1, depth=0.4, law="rim")
    d = np.array([math.cos(phi), math.sin(phi), 0.0])
    rim_in = d * (0.1 - 1e-9) + [0, 0, z]
    assert np.allclose(f.apply(rim_in), rim_in, atol=1e-6)  # alpha -> 1 at the lateral rim
    top = d * 0.05 + [0, 0, 0.4]
    assert np.allclose(f.apply(top), top, atol=1e-9)  # and at the depth
    assert np.allclose(f.apply(np.array([0.05, 0.0, 0.0])), 0.0)  # still on the axis at z=0
    paper = f.with_law("paper")
    assert not np.allclose(paper.apply(rim_in), rim_in, atol=1e-3)  # the paper's law jumps


def test_funnel_rows_hold_the_shrinking_width():
    f = Funnel.from_axis([0.7, 0.0, 0.0], [0, 0, 1], radius=0.1, depth=0.4)
    A, b = f.rows(np.array([0.72, 0.0, 0.2]))
    assert A.shape == (4, 3) and b.shape == (4,)
    on_axis = np.array([0.7, 0.0, 0.1])
    assert np.all(A @ on_axis <= b)
    assert not np.all(A @ np.array([0.7 + 0.1, 0.0, 0.1]) <= b)


@settings(max_examples=200, deadline=None)
@given(x=vec, theta=angle, c=vec)
def test_region_lock_gives_the_nearest_point(x, theta, c):
    rot = rot_about(np.array([0.0, 0.0, 1.0]), theta)
    r = Region(c, rot, [0.2, 0.1, 0.3])
    y = r.apply(x)
    assert r.at_goal(y, 1e-9)
    if r.inside(x):
        assert np.allclose(y, x)
    # nearest: no sampled point of the box is closer to x than y
    rng = np.random.default_rng(0)
    local = rng.uniform(-0.5, 0.5, (200, 3)) * [0.2, 0.1, 0.3]
    pts = c + local @ rot.T
    assert np.linalg.norm(x - y) <= np.min(np.linalg.norm(pts - x, axis=1)) + 1e-9
    assert math.isclose(r.distance(x), np.linalg.norm(x - y), abs_tol=1e-9)
    A, b = r.rows()
    assert np.all(A @ y <= b + 1e-9)


def test_region_leave_margin():
    r = Region([0, 0, 0], np.eye(3), [0.2, 0.2, 0.2], leave_margin=0.1)
    assert not r.left(np.array([0.15, 0, 0])) and r.left(np.array([0.25, 0, 0]))


def test_from_spec_and_placing():
    funnel = from_spec({"type": "funnel", "node": "lid", "label": "grasp",
                        "point": [0.7, -0.05, -0.01], "axis": [0, 0, 1],
                        "frame": np.eye(3).tolist(), "radius": 0.1, "depth": 0.4,
                        "local": {"point": [0, 0, 0.04], "axis": [0, 0, 1]}})
    assert isinstance(funnel, Funnel) and funnel.node == "lid"
    pose = np.eye(4)
    pose[:3, :3] = rot_about(np.array([1.0, 0.0, 0.0]), math.pi / 2)  # lid on its side
    pose[:3, 3] = [0.5, 0.1, 0.0]
    moved = funnel.placed(pose)
    assert np.allclose(moved.point, [0.5, 0.1 - 0.04, 0.0])
    assert np.allclose(moved.axis, [0, -1, 0])
    region = from_spec({"type": "region", "node": "pot", "center": [0.8, 0.25, 0.11],
                        "rotation": np.eye(3).tolist(), "size": [0.12, 0.12, 0.08],
                        "local": {"center": [0, 0, 0.16]}})
    assert np.allclose(region.placed(np.eye(4)).center, [0, 0, 0.16])
    assert np.allclose(region.shifted(np.array([0, 0, 1.0])).center, [0.8, 0.25, 1.11])
    with pytest.raises(ValueError):
        from_spec({"type": "cone"})
    with pytest.raises(ValueError):
        Funnel.from_axis([0, 0, 0], [0, 0, 0])


@given(axis=unit)
def test_complete_frame(axis):
    r = complete_frame(axis)
    assert np.allclose(r.T @ r, np.eye(3)) and np.isclose(np.linalg.det(r), 1.0)
    assert np.allclose(r[:, 2], axis)
