"""The live loop's batched limit audit and log (afford/live/tick_audit.py): the same counts
and columns as a check after every tick, whatever the batch boundaries."""

from __future__ import annotations

import csv

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from afford.command_limits import CommandLimits
from afford.live.session_log import SessionLog
from afford.live.tick_audit import TickAudit
from afford.runtime.result import StepResult

LOWER, UPPER, VMAX, DT = -np.ones(7), np.ones(7), np.full(7, 2.0), 0.01  # a step of 0.02 rad at most


def result(q: np.ndarray) -> StepResult:
    x = np.array([0.6, 0.2, 0.1])
    return StepResult("FREE_MOTION", x, x, q, x + [0.0, 0.0, 0.003], None, ())


def per_tick_violations(q0: np.ndarray, qs: list[np.ndarray]) -> int:
    """What the supervisor's check after every tick refuses."""
    limits = CommandLimits(LOWER, UPPER, VMAX, DT)
    n, prev = 0, q0
    for q in qs:
        n += not limits.accepts(q, prev)
        prev = q
    return n


loop_values = (0.0, 0.0, 0.0005, 0.01, 0.001, False, True, False)


@settings(max_examples=60, deadline=None)
@given(steps=st.lists(st.lists(st.floats(-0.05, 0.05), min_size=7, max_size=7), min_size=1, max_size=40),
       every=st.integers(1, 12))
def test_batched_counts_equal_the_count_after_every_tick(steps, every):
    q0 = np.zeros(7)
    qs = list(np.cumsum(np.array(steps), axis=0))  # walks that may leave the limits or go too fast
    audit = TickAudit(q0, LOWER, UPPER, VMAX, DT, every=every)
    for k, q in enumerate(qs):
        audit.add(k * DT, result(q), 0.0, loop_values)
    audit.flush()
    assert audit.violations == per_tick_violations(q0, qs)


def test_a_jump_across_a_batch_boundary_is_counted():
    audit = TickAudit(np.zeros(7), LOWER, UPPER, VMAX, DT, every=2)
    for k, v in enumerate((0.0, 0.01, 0.5, 0.5)):  # the jump is the first tick of the second batch
        audit.add(k * DT, result(np.full(7, v)), 0.0, loop_values)
    audit.flush()
    assert audit.violations == 1


def test_every_kept_tick_reaches_the_log_with_its_error_and_speed(tmp_path):
    log = SessionLog(tmp_path / "s.csv")
    audit = TickAudit(np.zeros(7), LOWER, UPPER, VMAX, DT, writer=log, every=100)
    for k in range(150):  # one full batch and half of another, flushed at the end
        audit.add(k * DT, result(np.full(7, 0.001 * k)), 1.0, loop_values)
    with open(tmp_path / "s.csv") as f:
        assert len(list(csv.DictReader(f))) == 100  # the first second is on disk while running
    audit.flush()
    log.close()
    with open(tmp_path / "s.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 150 and float(rows[-1]["t"]) == 1.49
    assert all(abs(float(r["err"]) - 0.003) < 1e-6 for r in rows)
    assert abs(float(rows[5]["qd_max"]) - 0.1) < 1e-3 and abs(float(rows[5]["qd_frac"]) - 0.05) < 1e-3
    assert rows[0]["tick_us"] == "500" and rows[0]["sent"] == "1"
