"""The trigger (FSM filter, hysteresis, hold, recovery) and the ClassifierIntent source."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from afford.intent.classifier_source import ClassifierIntent
from afford.intent.models.mincost import MinCost
from afford.intent.trigger import Trigger, TriggerParams
from afford.runtime.geometric_intent import IntentSource

NAMES = ("a", "b", "c", "d")


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.lists(st.floats(0, 1), min_size=4, max_size=4),
                          st.frozensets(st.sampled_from(NAMES + ("zz",)))), min_size=1, max_size=60))
def test_filter_never_yields_a_disallowed_target(ticks):
    trig = Trigger(TriggerParams(on=0.6, off=0.3, hold=0.0))
    for k, (ps, allowed) in enumerate(ticks):
        probs = dict(zip(NAMES, ps))
        out = trig.update(k * 0.05, probs, allowed)
        assert out is None or out in allowed


def _run(trig, seq, allowed=frozenset("ab"), dt=0.05):
    return [trig.update(k * dt, {"a": p, "b": 1 - p}, allowed) for k, p in enumerate(seq)]


def test_brief_confidence_does_not_engage():
    trig = Trigger(TriggerParams(on=0.8, off=0.5, hold=0.15))
    out = _run(trig, [0.3, 0.85, 0.85, 0.7, 0.85, 0.85, 0.7, 0.4])  # never 0.15 s above on
    assert out == [None] * 8


def test_hysteresis_on_an_ambiguous_reach():
    """p(a) wavers around the threshold: engaging needs a hold; releasing needs p < off."""
    trig = Trigger(TriggerParams(on=0.8, off=0.5, hold=0.1))
    seq = [0.5, 0.82, 0.78, 0.83, 0.84, 0.86, 0.79, 0.65, 0.78, 0.55, 0.45, 0.3, 0.2]
    out = _run(trig, seq)
    first = out.index("a")
    assert first == 5  # 0.83 at tick 3 -> held 0.1 s at tick 5 (the 0.82 was interrupted)
    assert out[first:10] == ["a"] * 5  # 0.79, 0.65, 0.78, 0.55: above off, stays engaged
    assert out[10:] == [None] * 3  # 0.45 < off: released
    # the other way round: b takes over only when a has fallen and b is confident
    out = _run(Trigger(TriggerParams(on=0.8, off=0.5, hold=0.1)), [0.9] * 4 + [0.1] * 4)
    assert out == [None, None, "a", "a", None, None, "b", "b"]


def test_recovery_after_leaving_the_funnel():
    trig = Trigger(TriggerParams(on=0.8, off=0.5, hold=0.0, refractory=1.0))
    both = frozenset("ab")
    assert trig.update(0.0, {"a": 0.9, "b": 0.1}, both) == "a"
    assert trig.update(0.1, {"a": 0.9, "b": 0.1}, frozenset()) is None  # in ACTION(a)
    # the operator left a's funnel: back in free motion, a is blocked though still likely
    assert trig.update(0.2, {"a": 0.9, "b": 0.1}, both) is None
    assert trig.update(0.5, {"a": 0.9, "b": 0.1}, both) is None
    # ... but another target may engage at once
    assert trig.update(0.6, {"a": 0.1, "b": 0.9}, both) == "b"
    # and a, once its probability has dropped, may engage again
    trig2 = Trigger(TriggerParams(on=0.8, off=0.5, hold=0.0, refractory=10.0))
    trig2.update(0.0, {"a": 0.9}, both)
    trig2.update(0.1, {"a": 0.9}, frozenset())
    assert trig2.update(0.2, {"a": 0.9}, both) is None
    assert trig2.update(0.3, {"a": 0.2}, both) is None
    assert trig2.update(0.4, {"a": 0.9}, both) == "a"
    # the refractory time also unblocks it
    trig.update(0.7, {"a": 0.1, "b": 0.9}, frozenset())
    assert trig.update(0.8, {"a": 0.1, "b": 0.9}, both) is None  # b blocked now
    assert trig.update(1.9, {"a": 0.1, "b": 0.9}, both) == "b"


def test_probabilities_are_not_renormalised_over_allowed():
    trig = Trigger(TriggerParams(on=0.8, off=0.5, hold=0.0))
    # heading for c (not allowed): b, the best allowed, must not inherit c's mass
    assert trig.update(0.0, {"a": 0.05, "b": 0.15, "c": 0.8}, frozenset("ab")) is None


def _reach_to(goal, rest=(0.45, 0.0, 0.15), T=0.9):
    t = np.arange(0, 1.6, 1 / 30)
    s = np.clip((t - 0.2) / T, 0, 1)
    s = s ** 3 * (10 - 15 * s + 6 * s * s)
    return t, np.asarray(rest) + np.outer(s, np.asarray(goal) - np.asarray(rest))


def test_classifier_intent_is_an_intent_source_and_finds_the_target():
    objects = {"pot": np.array([0.7, -0.2, -0.05]), "lid": np.array([0.7, 0.2, -0.05]),
               "scoop": np.array([0.65, 0.0, -0.05])}
    src = ClassifierIntent(MinCost(beta=60.0), threshold=0.8, hold=0.1)
    assert isinstance(src, IntentSource)
    t, x = _reach_to(objects["lid"])
    outs = [src.update(float(tk), xk, objects, frozenset(objects)) for tk, xk in zip(t, x)]
    assert "lid" in outs and set(outs) <= {"lid", None}
    assert abs(sum(src.probs.values()) - 1.0) < 1e-9
    src.reset()
    outs = [src.update(float(tk), xk, objects, frozenset({"pot"})) for tk, xk in zip(t, x)]
    assert set(outs) == {None}  # lid is not allowed, and pot is not intended


def test_nodes_at_one_place_share_its_probability():
    objects = {"lock.closed": np.array([0.7, 0.1, -0.05]), "lock.open": np.array([0.7, 0.1, -0.05]),
               "cup": np.array([0.65, -0.2, -0.05])}
    src = ClassifierIntent(MinCost(beta=60.0), hold=0.0)
    t, x = _reach_to(objects["lock.open"])
    outs = [src.update(float(tk), xk, objects, frozenset({"lock.open", "cup"})) for tk, xk in zip(t, x)]
    assert src.probs["lock.open"] == src.probs["lock.closed"]
    assert "lock.open" in outs and "lock.closed" not in outs


def test_trigger_params_are_checked():
    with pytest.raises(ValueError):
        TriggerParams(on=0.4, off=0.6)


def test_only_an_approached_target_engages():
    trig = Trigger(TriggerParams(on=0.8, off=0.5, hold=0.0))
    both = frozenset("ab")
    assert trig.update(0.0, {"a": 0.9, "b": 0.1}, both, approaching=frozenset("b")) is None
    assert trig.update(0.1, {"a": 0.9, "b": 0.1}, both, approaching=frozenset("a")) == "a"
    # once engaged, a pause in the approach does not release it (hysteresis is on p only)
    assert trig.update(0.2, {"a": 0.9, "b": 0.1}, both, approaching=frozenset()) == "a"


def test_classifier_intent_ignores_a_hand_retreating_from_everything():
    objects = {"pot": np.array([0.8, 0.25, -0.05]), "scoop": np.array([0.65, 0.35, -0.05])}
    src = ClassifierIntent(MinCost(beta=60.0), hold=0.0)
    t = np.arange(0, 1.5, 1 / 30)
    x = np.array([0.8, 0.25, 0.1]) + np.outer(np.clip(t - 0.2, 0, 1), [0.0, 0.0, 0.3])  # lift up
    outs = [src.update(float(tk), xk, objects, frozenset(objects)) for tk, xk in zip(t, x)]
    assert set(outs) == {None}


def test_an_ambiguous_reach_engages_only_once_it_is_resolved():
    """The hand heads between a and b (a little towards a), then turns to b: with the
    threshold and hold, a never engages; a naive trigger (0.6, no hold) takes a."""
    objects = {"a": np.array([0.72, -0.10, -0.05]), "b": np.array([0.72, 0.10, -0.05])}
    rest = np.array([0.45, 0.0, 0.15])
    mid = (objects["a"] + objects["b"]) / 2
    t = np.arange(0, 2.5, 1 / 30)
    s1 = np.clip((t - 0.2) / 0.8, 0, 1)
    s1 = s1 ** 3 * (10 - 15 * s1 + 6 * s1 * s1)
    s2 = np.clip((t - 0.9) / 0.6, 0, 1)
    s2 = s2 ** 3 * (10 - 15 * s2 + 6 * s2 * s2)
    via = rest + 0.7 * (mid + 0.2 * (objects["a"] - mid) - rest)
    x = rest + np.outer(s1, via - rest) + np.outer(s2, objects["b"] - via)

    def run(threshold, hold):
        src = ClassifierIntent(MinCost(beta=60.0), threshold=threshold, release=0.5, hold=hold)
        return [src.update(float(tk), xk, objects, frozenset(objects)) for tk, xk in zip(t, x)]

    outs = run(0.8, 0.15)
    assert "a" not in outs
    assert t[outs.index("b")] > 0.9  # not before the turn
    naive = run(0.6, 0.0)
    assert "a" in naive and naive.index("a") < naive.index("b")
