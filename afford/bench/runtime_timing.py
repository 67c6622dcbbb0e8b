"""Bench section "runtime": the whole tick and its stages on the bundled kitchen recording.

The tick is tracking (skeleton -> torso frame -> base), intention, FSM (events and the
machine), constraint and one IK step, without logging, timed with perf_counter_ns over a
few thousand ticks (the recording replayed several times), with the garbage collector off
while timing. Also the tracking error |ee − constrained reference| and the count of ticks
whose command broke a joint position or speed limit.
"""

from __future__ import annotations

import gc
from pathlib import Path
from time import perf_counter_ns

import numpy as np

from afford.command_limits import CommandLimits
from afford.data import bundled_recording, bundled_scene
from afford.runtime.supervisor import STAGES, Supervisor
from afford.runtime.tracking import hand_in_base
from afford.sim.operator_csv import SKELETON_COLUMNS, read_skeleton, resample

SCENE = bundled_scene()
SKELETON = bundled_recording("kitchen_skeleton.csv")


def _skeleton_rows(path: Path) -> list[list[float]]:
    data = np.genfromtxt(path, delimiter=",", names=True)
    return np.column_stack([data[c] for c in SKELETON_COLUMNS]).tolist()  # floats, as a driver gives


def _pct(values_ns: list[int]) -> dict[str, float]:
    a = np.asarray(values_ns, dtype=float) / 1e3
    return {"p50": round(float(np.percentile(a, 50)), 2), "p99": round(float(np.percentile(a, 99)), 2)}


def _replay(sup: Supervisor, stream, raw, row_of, out: dict) -> None:
    limits = CommandLimits(sup.ik.lower, sup.ik.upper, sup.ik.vmax, sup.dt)
    sup.reset()
    q_prev = sup.q.copy()
    for k in range(len(stream.t)):
        j = raw[row_of[k]]
        t0 = perf_counter_ns()
        hand_in_base(j[1:4], j[4:7], j[7:10], j[10:13], j[13:16])
        t1 = perf_counter_ns()
        r = sup.step(float(stream.t[k]), stream.x[k], float(stream.gripper[k]))
        t2 = perf_counter_ns()
        out["tick"].append(t2 - t0)
        out["tracking"].append(t1 - t0)
        for s in STAGES:
            out[s].append(sup.timing[s])
        out["err"].append(float(np.linalg.norm(r.ee - r.constrained)))
        if not limits.accepts(r.q, q_prev):
            out["violations"].append(k)
        q_prev = r.q


def run(quick: bool = False) -> dict:
    """Time the tick; `quick` replays the recording once instead of four times."""
    stream = resample(read_skeleton(SKELETON))
    raw = _skeleton_rows(SKELETON)
    # each tick re-estimates the torso frame from the skeleton row it falls in (30 Hz rows)
    row_of = np.clip(np.searchsorted([r[0] for r in raw], stream.t, side="right") - 1, 0, len(raw) - 1)
    sup = Supervisor(SCENE, profile=True)
    out: dict[str, list] = {k: [] for k in ("tick", "tracking", *STAGES, "err", "violations")}
    # the same replay with the shipped intention classifier as the source (what triggers the assists)
    from afford.intent.classifier_source import ClassifierIntent

    sup_c = Supervisor(SCENE, profile=True, intent=ClassifierIntent())
    out_c: dict[str, list] = {k: [] for k in out}
    gc.collect()
    gc.disable()  # a collection inside a timed tick is the collector's cost, not the tick's
    try:
        for _ in range(1 if quick else 4):
            _replay(sup, stream, raw, row_of, out)
            _replay(sup_c, stream, raw, row_of, out_c)
    finally:
        gc.enable()
    e = np.asarray(out["err"]) * 1e3
    return {
        "tick_us": _pct(out["tick"]),
        "stages_us": {s: _pct(out[s]) for s in ("tracking", *STAGES)},
        "tracking_error_mm": {"median": round(float(np.median(e)), 3),
                              "p95": round(float(np.percentile(e, 95)), 3)},
        "limit_violations": len(out["violations"]),
        "tick_us_classifier": _pct(out_c["tick"]),
        "intent_stage_us_classifier": _pct(out_c["intent"]),
        "runtime_ticks": len(out["tick"]),
    }


def table(result: dict) -> list[tuple[str, str]]:
    rows = [("tick (tracking+intent+fsm+constraint+ik)",
             f"p50 {result['tick_us']['p50']:.1f} µs, p99 {result['tick_us']['p99']:.1f} µs")]
    for s, v in result["stages_us"].items():
        rows.append((f"  stage {s}", f"p50 {v['p50']:.1f} µs, p99 {v['p99']:.1f} µs"))
    tc, ic = result["tick_us_classifier"], result["intent_stage_us_classifier"]
    rows.append(("tick with the intention classifier", f"p50 {tc['p50']:.1f} µs, p99 {tc['p99']:.1f} µs "
                 f"(its intent stage p50 {ic['p50']:.1f} µs, p99 {ic['p99']:.1f} µs)"))
    te = result["tracking_error_mm"]
    rows.append(("tracking error |ee - cref|", f"median {te['median']:.2f} mm, p95 {te['p95']:.2f} mm"))
    rows.append(("joint limit/speed violations", str(result["limit_violations"])))
    rows.append(("runtime ticks timed", str(result["runtime_ticks"])))
    return rows
