"""The torso frame (PAPER.md §5, eq. 6-12) against known transforms."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from afford.runtime.tracking import BaseMapping, hand_in_base, torso_frame

angle = st.floats(-math.pi, math.pi)
coord = st.floats(-3.0, 3.0)


def rotation(r, p, y):
    cr, sr, cp, sp, cy, sy = map(float, (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                                         math.cos(y), math.sin(y)))
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


# The skeleton in its own torso frame: x forward, y left, z up [m]; shoulders a little above
# the neck's foot and not quite orthogonal to the spine (a real skeleton's slouch).
LS_T, RS_T = np.array([0.0, 0.18, 0.28]), np.array([0.0, -0.18, 0.28])
NE_T, TO_T = np.array([0.0, 0.0, 0.30]), np.zeros(3)


@settings(max_examples=200, deadline=None)
@given(r=angle, p=angle, y=angle, c=st.tuples(coord, coord, coord),
       h=st.tuples(coord, coord, coord))
def test_torso_frame_recovers_a_known_transform(r, p, y, c, h):
    R, c = rotation(r, p, y), np.array(c)
    def cam(x):  # torso -> camera
        return R @ x + c

    frame = torso_frame(cam(LS_T), cam(RS_T), cam(NE_T), cam(TO_T))
    assert frame is not None
    assert np.allclose(frame.rotation, R, atol=1e-9)
    assert np.allclose(frame.origin, c, atol=1e-12)
    hand_t = np.array(h)
    assert np.allclose(frame.to_torso(cam(hand_t)), hand_t, atol=1e-9)  # x_T = Rᵀ(x_C − c)
    assert np.allclose(frame.to_camera(hand_t), cam(hand_t), atol=1e-9)


def test_slanted_shoulders_still_give_an_orthonormal_frame():
    ls = np.array([0.05, 0.2, 0.35])  # not orthogonal to the spine: u_x must be normalised
    frame = torso_frame(ls, RS_T, NE_T, TO_T)
    R = frame.rotation
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-12) and np.isclose(np.linalg.det(R), 1.0)
    assert np.allclose(R[:, 2], [0, 0, 1])


def test_degenerate_skeletons_give_no_frame():
    assert torso_frame(LS_T, LS_T, NE_T, TO_T) is None  # shoulders on one point
    assert torso_frame(LS_T, RS_T, TO_T, TO_T) is None  # neck on the torso
    assert torso_frame([0, 0, 1.0], [0, 0, 0.5], NE_T, TO_T) is None  # shoulders along the spine
    assert torso_frame([math.nan, 0, 0], RS_T, NE_T, TO_T) is None


@given(h=st.tuples(coord, coord, coord))
def test_hand_in_base_adds_the_offset(h):
    m = BaseMapping((0.35, 0.0, 0.1))
    got = hand_in_base(LS_T, RS_T, NE_T, TO_T, h, m)
    assert np.allclose(got, np.array(h) + [0.35, 0.0, 0.1])
    assert np.allclose(m.to_torso(got), h)
    assert hand_in_base(LS_T, RS_T, NE_T, TO_T, (math.inf, 0, 0), m) is None
