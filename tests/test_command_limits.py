"""The command-limit rule (afford/command_limits.py): the IK's step box lies inside what the
check accepts, the batched count is the per-tick check, and a joint beyond a limit may move
back towards its range wherever the rule is applied (supervisor, live audit, replay)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from afford.command_limits import CommandLimits, step_box
from afford.live.tick_audit import TickAudit
from afford.runtime.result import StepResult

LOWER, UPPER, VMAX, DT = -np.ones(7), np.ones(7), np.full(7, 2.0), 0.01  # a step of 0.02 rad at most
LIMITS = CommandLimits(LOWER, UPPER, VMAX, DT)
joints = st.lists(st.floats(-1.5, 1.5), min_size=7, max_size=7).map(np.array)  # some beyond a limit
steps = st.lists(st.floats(-0.05, 0.05), min_size=7, max_size=7).map(np.array)


@settings(max_examples=200, deadline=None)
@given(q=joints, dq=steps)
def test_every_step_inside_the_box_is_accepted(q, dq):
    lo, hi = step_box(LOWER, UPPER, VMAX, q, DT)
    assert LIMITS.accepts(q + np.clip(dq, lo, hi), q)


@settings(max_examples=60, deadline=None)
@given(q0=joints, walk=st.lists(steps, min_size=1, max_size=30))
def test_the_batched_count_is_the_check_after_every_tick(q0, walk):
    qs = q0 + np.cumsum(np.array(walk), axis=0)
    prev = np.vstack((q0, qs[:-1]))
    assert list(LIMITS.broken(qs, q0)) == [not LIMITS.accepts(q, p) for q, p in zip(qs, prev)]


def test_a_joint_beyond_a_limit_may_move_back_but_not_further_out():
    out = np.full(7, 0.3)
    out[2] = UPPER[2] + 0.1  # a q0 beyond its upper limit
    back, further = out.copy(), out.copy()
    back[2] -= 0.015
    further[2] += 0.001
    assert LIMITS.accepts(back, out) and LIMITS.accepts(out, out)
    assert not LIMITS.accepts(further, out)
    assert list(LIMITS.broken([back, back - [0, 0, 0.015, 0, 0, 0, 0]], out)) == [False, False]


def test_the_live_audit_accepts_the_move_back_into_range():
    x = np.array([0.6, 0.2, 0.1])
    q0 = np.full(7, 0.3)
    q0[2] = UPPER[2] + 0.05
    audit = TickAudit(q0, LOWER, UPPER, VMAX, DT, every=3)
    q = q0.copy()
    for k in range(6):  # back into range at full speed, then a step further out
        q = q.copy()
        q[2] += -0.02 if k < 5 else 0.2
        audit.add(k * DT, StepResult("FREE_MOTION", x, x, q, x, None, ()), 0.0,
                  (0.0, 0.0, 0.0005, 0.01, 0.001, False, True, False))
    audit.flush()
    assert audit.violations == 1  # only the last
