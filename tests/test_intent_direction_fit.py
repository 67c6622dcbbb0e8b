"""The direction fitted over the recent samples (direction_fit) and the desk layout space."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from afford.intent.direction_fit import DirectionFit, FittedKinematics, fit_evidence
from afford.intent.layouts import SPACES, sample_layout


def _reach(direction, rest=0.2, rate=30.0, speed=0.3, moving=0.3, start=(0.4, 0.0, 0.15)):
    """Rest for `rest` s, then accelerate (x ∝ t³) along `direction` for `moving` s."""
    t = np.arange(0.0, rest + moving, 1.0 / rate)
    s = speed * np.maximum(0.0, t - rest) ** 3 / moving ** 2
    return t, np.asarray(start) + np.outer(s, direction)


@settings(max_examples=40, deadline=None)
@given(st.floats(-np.pi, np.pi), st.floats(-0.6, 0.6), st.floats(0.0, 0.4), st.sampled_from([15.0, 30.0, 60.0]))
def test_a_clean_reach_gives_its_own_direction_and_start(az, el, rest, rate):
    u = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    t, x = _reach(u, rest, rate)
    f = DirectionFit()
    for tk, xk in zip(t, x):
        f.add(float(tk), xk)
    c, S, var = f.fit()
    assert c @ u / np.linalg.norm(c) > 0.999
    assert np.linalg.norm(S - x[0]) < 2e-3  # the rest point, not the hand now
    assert var >= 0


def test_no_evidence_without_samples_or_motion():
    f = DirectionFit()
    objs = np.array([[0.7, 0.2, 0.0], [0.7, -0.2, 0.0], [0.8, 0.0, 0.0]])
    cos, logp, kappa = fit_evidence(f.fit(), objs)  # nothing seen
    assert kappa == 0 and np.allclose(cos, 0) and np.allclose(np.exp(logp), 1 / 3)
    rng = np.random.default_rng(0)
    for k in range(30):  # a hand at rest with 8 mm noise: some direction, little confidence
        f.add(k / 30, np.array([0.4, 0.0, 0.15]) + rng.normal(0, 0.008, 3))
    _, logp, kappa = fit_evidence(f.fit(), objs)
    assert kappa < 0.5
    assert np.exp(logp).max() < 0.5


def test_the_likelihood_favours_the_object_the_hand_heads_for_and_the_window_forgets():
    objs = np.array([[0.75, 0.25, 0.0], [0.75, -0.25, 0.0], [0.85, 0.0, 0.0]])
    start = np.array([0.4, 0.0, 0.15])
    u = (objs[1] - start) / np.linalg.norm(objs[1] - start)
    t, x = _reach(u, start=start)
    f = DirectionFit(window=0.5)
    rng = np.random.default_rng(1)
    for tk, xk in zip(t, x):
        f.add(float(tk), xk + rng.normal(0, 0.003, 3))
    cos, logp, kappa = fit_evidence(f.fit(), objs)
    assert int(np.argmax(logp)) == 1 and int(np.argmax(cos)) == 1 and kappa > 1
    assert f.samples[0][0] >= t[-1] - 0.5 - 1e-9


def test_fitted_kinematics_leaves_outliers_out_and_restarts_with_the_filter():
    k = FittedKinematics()
    for i in range(20):
        k.update(i / 30, np.array([0.4, 0.0, 0.15]))
    n = len(k.direction.samples)
    k.update(20 / 30, np.array([0.4, 0.1, 0.15]))  # a 10 cm jump: the filter rejects it
    assert len(k.direction.samples) == n
    k.update(5.0, np.array([0.5, 0.0, 0.15]))  # after a gap the filter restarts: so does the fit
    assert len(k.direction.samples) == 1


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000))
def test_desk_layouts_spread_six_objects_and_put_none_behind_another(seed):
    sp = SPACES["desk"]
    lay = sample_layout(np.random.default_rng(seed), 6, hard=1.0, space=sp)  # the space's own hard wins
    d = np.linalg.norm(lay.objects[:, None] - lay.objects[None], axis=2)
    assert d[np.triu_indices(6, 1)].min() >= sp.separation
    r = np.linalg.norm(lay.objects - lay.rest, axis=1)
    assert np.all((r >= sp.dist[0]) & (r <= sp.dist[1]))
