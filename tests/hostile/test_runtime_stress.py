"""The supervisor fed anything (issue 8): random adversarial ticks, mixed with plausible ones.

Per tick: a time, hand, gripper, poses and intent override drawn from plausible values and
from every kind of hostile one (non-finite, huge, text, wrong shapes, objects whose float()
raises, times that jump to 1e300 and back, rotations that are not rotations, unknown nodes).
The guarantees checked on every tick: the only exception is InputError, and only for bad
poses; every command is finite, within the joint limits, and within vmax·dt of the last.

The IK: the real ArmIK (10⁴ ticks in `make test`, 10⁵ in `make test-slow`; the supervisor,
not the IK, takes most of a tick); and `ChaoticIK`, a stand-in that moves like a bounded
point arm but answers garbage one call in ten (NaN, beyond a limit, too fast, the wrong
shape), so the supervisor's own output check is exercised too. The slowest test runs 5·10⁵
ticks.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from afford.errors import InputError
from afford.runtime import Supervisor

KITCHEN_JSON = Path("generated/kitchen/supervisor.json")


class ChaoticIK:
    """7 joints; joints 0-2 are the end effector's position; one answer in ten is garbage."""

    joint_names = [f"j{i}" for i in range(7)]
    lower, upper = np.full(7, -1.5), np.full(7, 1.5)
    vmax = np.full(7, 2.0)
    q_neutral = np.array([0.6, 0.1, 0.2, 0.0, 0.0, 0.0, 0.0])

    def __init__(self, seed: int):
        self.rng = np.random.default_rng(seed)

    def fk(self, q):
        return np.array(q[:3], dtype=float), np.eye(3)

    def step(self, q, p_target, R_target=None, dt=0.01, rows=None, axis=None):
        q = np.array(q, dtype=float)
        u = self.rng.random()
        if u < 0.1:
            return [np.full(7, math.nan), q + 1.0, np.full(7, 9.0), q[:3], q + 0.021, "x"][int(u * 60)]
        vdt = self.vmax[0] * dt
        dq = np.empty(7)
        dq[:3] = np.asarray(p_target) - q[:3]
        dq[3:] = (u - 0.55) * 0.02  # a little wrist motion
        lo = np.minimum(np.maximum(self.lower - q, -vdt), vdt)
        hi = np.minimum(np.maximum(self.upper - q, -vdt), vdt)
        return q + np.minimum(np.maximum(dq, lo), hi)


class Raising:
    def __float__(self):
        raise RuntimeError("a sensor driver's bug")


class Ticks:
    """Random ticks: about half plausible, half hostile, in runs (a time jump, then normal time)."""

    def __init__(self, seed: int, nodes: list[str], states: list[str]):
        self.rng = np.random.default_rng(seed)
        self.nodes, self.states = nodes, states
        self.t, self.x = 0.0, np.array([0.6, 0.1, 0.2])

    def _hostile_number(self):
        r = self.rng
        return [math.nan, math.inf, -math.inf, 1e155, -1e200, 1e300, 10 ** 400, "1", None, object(),
                1j, Raising(), [1.0], float(r.normal(0, 1e6))][int(r.integers(14))]

    def _hand(self):
        r = self.rng
        k = r.random()
        if k < 0.65:
            self.x = np.clip(self.x + r.normal(0, 0.01, 3), [-1.0, -1.0, -0.5], [1.5, 1.0, 1.5])
            return self.x.copy()
        if k < 0.7:
            return r.uniform(-9.9, 9.9, 3)  # far but plausible numbers
        c = int(r.integers(8))
        if c == 0:
            return [self._hostile_number(), 0.2, 0.2]
        if c == 1:
            return r.normal(0, 1, int(r.integers(0, 6)))
        if c == 2:
            return "0.6,0.1,0.2"
        if c == 3:
            return np.full((3, 3), 0.5)
        if c == 4:
            return self.x * 1e160
        if c == 5:
            return [[0.6], [0.1], [0.2]]
        if c == 6:
            return np.array([0.6, 0.1, 0.2], dtype=object)
        return self._hostile_number()

    def _time(self):
        r = self.rng
        k = r.random()
        if k < 0.85:
            self.t += 0.01
            return self.t
        if k < 0.93:
            return self._hostile_number()
        return [self.t - 5.0, self.t + 1e6, 1e300, -1.0, self.t][int(r.integers(5))]  # a jump, one tick

    def _gripper(self):
        r = self.rng
        k = r.random()
        if k < 0.85:
            return float(r.random() < 0.3)
        if k < 0.9:
            return float(r.random())
        return self._hostile_number()

    def _pose(self):
        r = self.rng
        c = int(r.integers(10))
        if c < 4:
            return r.uniform(-1.0, 1.0, 3)
        if c < 6:
            a = r.normal(0, 1, 3)
            a /= np.linalg.norm(a)
            th = r.uniform(-math.pi, math.pi)
            k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
            p = np.eye(4)
            p[:3, :3] = np.eye(3) + math.sin(th) * k + (1 - math.cos(th)) * k @ k
            p[:3, 3] = r.uniform(-1.0, 1.0, 3)
            return p
        return [np.zeros((4, 4)), np.eye(4) * 2, [math.nan, 0, 0], ["a", 0, 0], [1e200, 0, 0],
                np.eye(3), None, Raising(), np.diag([1, 1, -1, 1.0]), "here"][int(r.integers(10))]

    def _poses(self):
        r = self.rng
        k = r.random()
        if k < 0.95:
            return None
        if k < 0.99:
            return {self.nodes[int(r.integers(len(self.nodes)))]: self._pose() for _ in range(int(r.integers(1, 3)))}
        return [{"ghost": [0, 0, 0]}, [("lid", [0, 0, 0])], "lid", {7: [0, 0, 0]}][int(r.integers(4))]

    def _intent(self):
        r = self.rng
        k = r.random()
        if k < 0.97:
            return None
        pool = self.nodes + ["ghost", "", "__import__('os')"]
        if k < 0.995:
            return pool[int(r.integers(len(pool)))]
        return [["lid"], 3, object(), b"lid"][int(r.integers(4))]

    def __next__(self):
        return self._time(), self._hand(), self._gripper(), self._poses(), self._intent()


def stress(sup: Supervisor, ticks: Ticks, n: int) -> dict[str, int]:
    """Run n ticks; return the counts; fail at the first broken guarantee."""
    lo, hi = np.asarray(sup.ik.lower) - 1e-9, np.asarray(sup.ik.upper) + 1e-9
    step = np.asarray(sup.ik.vmax) * sup.dt * (1 + 1e-6) + 1e-9
    counts = {"ticks": 0, "held": 0, "input_errors": 0, "moved": 0}
    q = sup.q.copy()
    for k in range(n):
        t, hand, g, poses, intent = next(ticks)
        try:
            r = sup.step(t, hand, g, poses=poses, intent=intent)
        except InputError:
            assert poses is not None, f"tick {k}: InputError without poses"
            counts["input_errors"] += 1
            assert np.array_equal(sup.q, q)
            continue
        counts["ticks"] += 1
        counts["held"] += r.hold
        rq = np.asarray(r.q, dtype=float)
        assert rq.shape == (7,), f"tick {k}: command of shape {rq.shape}"
        d = rq - q
        # one vector test (NaN fails every comparison): finite, within limits, within vmax·dt
        if not ((rq >= lo) & (rq <= hi) & (d <= step) & (d >= -step)).all():
            pytest.fail(f"tick {k}: unsafe command {rq} (step {d})")
        if not np.isfinite(np.concatenate([r.reference, r.constrained, r.ee])).all():
            pytest.fail(f"tick {k}: non-finite reference, constrained reference or ee")
        counts["moved"] += bool(d.any())
        q = rq
        if k % 1000 == 0:
            v = getattr(sup.intent_source, "velocity", lambda: np.zeros(3))()
            assert np.all(np.isfinite(v)) and np.all(np.abs(v) < 1e4), f"tick {k}: velocity {v}"
    return counts


def _supervisor(ik) -> Supervisor:
    spec = json.loads(KITCHEN_JSON.read_text(encoding="utf-8"))
    return Supervisor(spec, ik=ik)


def _run(n: int, seed: int, ik=None) -> dict[str, int]:
    sup = _supervisor(ik if ik is not None else ChaoticIK(seed))
    nodes = [str(o["id"]) for o in sup.spec.objects]
    counts = stress(sup, Ticks(seed, nodes, list(sup.spec.by_name)), n)
    # the run did things: it moved, held, refused poses and left FREE_MOTION at some point
    assert counts["moved"] > n // 10 and counts["held"] > n // 10 and counts["input_errors"] > 0
    assert len(sup.entered) > 1
    return counts


def test_10_000_random_ticks_with_the_real_ik(left_ik) -> None:
    counts = _run(10_000, seed=3, ik=left_ik)
    assert counts["ticks"] + counts["input_errors"] == 10_000


@pytest.mark.slow
def test_100_000_random_ticks_with_the_real_ik(left_ik) -> None:
    counts = _run(100_000, seed=1, ik=left_ik)
    assert counts["ticks"] + counts["input_errors"] == 100_000


def test_10_000_random_ticks_with_an_ik_that_answers_garbage() -> None:
    _run(10_000, seed=2)


@pytest.mark.slow
def test_half_a_million_random_ticks(left_ik) -> None:
    for seed in range(10, 12):
        _run(100_000, seed=seed, ik=left_ik)
    for seed in range(20, 23):
        _run(100_000, seed=seed)
