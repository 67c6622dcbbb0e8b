"""ClassifierIntent at the supervisor's rate: the model sees at most max_rate samples a second."""

from __future__ import annotations

import numpy as np

from afford.intent.classifier_source import ClassifierIntent

OBJECTS = {"lid": np.array([0.70, -0.05, -0.05]), "pot": np.array([0.80, 0.25, -0.05]),
           "scoop": np.array([0.65, 0.35, -0.05])}


def reach(rate: float, seconds: float = 2.0):
    """A smooth reach from the rest position to the lid, sampled at `rate` [Hz]."""
    t = np.arange(0.0, seconds, 1.0 / rate)
    s = np.clip((t - 0.3) / 1.0, 0.0, 1.0)
    s = 10 * s**3 - 15 * s**4 + 6 * s**5  # minimum jerk
    start = np.array([0.45, 0.0, 0.15])
    return t, start + np.outer(s, OBJECTS["lid"] + [0, 0, 0.1] - start)


def counting(src: ClassifierIntent) -> list[float]:
    seen: list[float] = []
    inner = src._update

    def spy(t, *args):
        seen.append(t)
        return inner(t, *args)

    src._update = spy
    return seen


def test_at_most_max_rate_samples_reach_the_model_and_the_decision_is_the_same() -> None:
    allowed = frozenset(OBJECTS)
    t100, x100 = reach(100.0)
    fast = ClassifierIntent(max_rate=30.0)
    seen = counting(fast)
    decisions = [fast.update(t, x, OBJECTS, allowed) for t, x in zip(t100, x100)]
    assert len(seen) <= 30 * 2.0 + 1
    assert np.all(np.diff(seen) >= 1 / 30 - 1e-9)
    assert "lid" in decisions  # the reach engages the lid
    first = decisions.index("lid")
    assert all(d == "lid" for d in decisions[first:])


def test_a_held_decision_never_leaves_a_state_that_disallows_it() -> None:
    t100, x100 = reach(100.0)
    src = ClassifierIntent(max_rate=30.0)
    allowed = frozenset(OBJECTS)
    for t, x in zip(t100, x100):
        if src.update(t, x, OBJECTS, allowed) == "lid":
            break
    # the next tick falls between tracker samples: the state (now ACTION(lid)) allows nothing
    assert src.update(t + 0.01, x, OBJECTS, frozenset()) is None
    assert src.update(t + 0.01, x, OBJECTS, frozenset({"pot"})) is None


def test_max_rate_none_feeds_every_sample() -> None:
    t100, x100 = reach(100.0, 0.5)
    src = ClassifierIntent(max_rate=None)
    seen = counting(src)
    for t, x in zip(t100, x100):
        src.update(t, x, OBJECTS, frozenset(OBJECTS))
    assert len(seen) == len(t100)
