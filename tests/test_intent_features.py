"""Eq. 5 features, the hand filter and onset detection."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from afford.intent.features import V0, Kinematics, eq5
from afford.intent.operator import min_jerk
from afford.intent.velocity import HandFilter, detect_onset, velocity_lag


def test_eq5_hand_computed():
    p = np.zeros(3)
    v = np.array([0.3, 0.0, 0.0])
    objs = np.array([[1.0, 0, 0], [0, 2.0, 0], [-1.0, 0, 0], [3.0, 4.0, 0]])
    d, dd, th = eq5(p, v, objs)
    w = 0.09 / (0.09 + V0 ** 2)  # the low-speed shrinkage of cos θ
    assert d == pytest.approx([1, 2, 1, 5])
    assert dd == pytest.approx([-0.3, 0, 0.3, -0.3 * 3 / 5])
    assert th == pytest.approx([math.acos(w), math.pi / 2, math.acos(-w), math.acos(w * 0.6)])


def test_eq5_stationary_hand_and_object_at_hand():
    objs = np.array([[0.2, 0.1, 0.0], [0.0, 0.0, 0.0]])
    d, dd, th = eq5(np.zeros(3), np.zeros(3), objs)
    assert d == pytest.approx([math.hypot(0.2, 0.1), 0.0])
    assert dd == pytest.approx([0, 0])
    assert th == pytest.approx([math.pi / 2] * 2)
    # moving hand, object exactly at the hand: no line of sight
    d, dd, th = eq5(np.zeros(3), np.array([0.5, 0, 0]), objs)
    assert dd[1] == 0 and th[1] == pytest.approx(math.pi / 2)


def _rotation(a, b, c):
    ca, sa, cb, sb, cc, sc = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(c), np.sin(c)
    rz = np.array([[ca, -sa, 0], [sa, ca, 0], [0, 0, 1]])
    ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    rx = np.array([[1, 0, 0], [0, cc, -sc], [0, sc, cc]])
    return rz @ ry @ rx


coords = st.floats(-1, 1, allow_nan=False)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.tuples(coords, coords, coords), min_size=1, max_size=6),
       st.tuples(coords, coords, coords), st.tuples(coords, coords, coords),
       st.tuples(coords, coords, coords), st.tuples(coords, coords, coords))
def test_eq5_is_frame_independent(objs, p, v, angles, shift):
    """The paper: the features do not depend on the reference frame."""
    objs, p, v = np.array(objs), np.array(p), np.array(v)
    R = _rotation(*angles)
    a = eq5(p, v, objs)
    b = eq5(R @ p + shift, R @ v, objs @ R.T + np.array(shift))
    for x, y in zip(a, b):
        assert x == pytest.approx(y, abs=1e-6)


def test_filter_tracks_constant_velocity_exactly():
    f = HandFilter()
    for k in range(90):
        t = k / 30
        f.update(t, (0.1 + 0.2 * t, -0.3 * t, 0.05))
    assert f.vel == pytest.approx([0.2, -0.3, 0.0], abs=1e-3)


def test_filter_lag_is_positive_small_and_rate_independent():
    lag30 = velocity_lag(rate=30.0)
    lag100 = velocity_lag(rate=100.0)
    assert 0.01 < lag30 < 0.1
    assert abs(lag100 - lag30) < 0.4 * lag30  # R scaled by Δt: about the same bandwidth


def test_filter_rejects_an_outlier():
    rng = np.random.default_rng(3)
    f = HandFilter()
    for k in range(60):
        f.update(k / 30, rng.normal(0, 0.003, 3))
    before = np.array(f.pos)
    f.update(60 / 30, np.array([0.08, 0.0, 0.0]))  # an 8 cm jump, one sample
    assert np.linalg.norm(np.array(f.pos) - before) < 0.005
    for k in range(61, 70):  # the hand really moved: the filter re-acquires
        f.update(k / 30, np.array([0.2, 0.0, 0.0]))
    assert f.pos[0] == pytest.approx(0.2, abs=0.02)


def test_kinematics_start_and_path():
    kin = Kinematics()
    for k in range(30):  # rest at the origin
        kin.update(k / 30, (0.0, 0.0, 0.0))
    for k in range(30, 60):  # then move along x at 0.3 m/s
        kin.update(k / 30, (0.3 * (k - 30) / 30, 0.0, 0.0))
    assert np.linalg.norm(kin.start) < 0.01
    assert kin.path == pytest.approx(kin.pos[0], abs=0.03)


def _reach(rest, T=1.0, D=0.3, sigma=0.004, rate=30.0, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(0, rest + T + 0.5, 1 / rate)
    s = min_jerk((t - rest) / T)
    x = np.outer(s, [D, 0.1 * D, -0.5 * D]) + rng.normal(0, sigma, (len(t), 3))
    return t, x


@pytest.mark.parametrize("rest,rate", [(0.5, 30.0), (0.3, 100.0), (0.0, 30.0)])
def test_onset_is_found_from_the_data(rest, rate):
    t, x = _reach(rest, rate=rate)
    onset = detect_onset(t, x)
    assert onset is not None
    assert rest - 0.03 <= onset <= rest + 0.2  # a threshold rule finds it a little late


def test_onset_of_a_still_hand_is_none():
    t = np.arange(0, 2, 1 / 30)
    assert detect_onset(t, np.tile([0.4, 0.0, 0.1], (len(t), 1))) is None


def test_onset_ignores_an_outlier_during_rest():
    t, x = _reach(0.6)
    x[5] += [0.07, 0, 0]  # a tracking jump long before the reach
    assert detect_onset(t, x) >= 0.55


def test_a_non_finite_sample_is_ignored():
    f = HandFilter()
    for k in range(30):
        f.update(k / 30, (0.01 * k, 0.0, 0.0))
    before = (list(f.pos), list(f.vel))
    f.update(1.0, (float("nan"), 0.0, 0.0))
    f.update(1.01, (0.3, float("inf"), 0.0))
    assert (list(f.pos), list(f.vel)) == before
    kin = Kinematics()
    kin.update(0.0, (float("nan"),) * 3)  # before any good sample: nothing breaks
    kin.update(0.1, (0.4, 0.0, 0.1))
    assert np.all(np.isfinite(kin.pos)) and np.all(np.isfinite(kin.start))
