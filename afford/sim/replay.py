"""The replay: operator stream -> supervisor (intention, events, fixtures) -> IK -> log.

The robot is the scene's arm, kinematic: the joint command is the next joint state, as in a
joint position mode at 100 Hz. A held object moves with the gripper, and the
supervisor puts it down where the gripper let it go, so later fixtures on it follow it.
"""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from afford.command_limits import CommandLimits
from afford.runtime.supervisor import Supervisor
from afford.sim.operator_csv import MAX_DURATION, Recording, Stream, resample
from afford.sim.progress import progress_bar
from afford.sim.replay_log import LogWriter

if TYPE_CHECKING:
    from afford.sim.confirmed_reaches import ConfirmedReaches
from afford.runtime.sample_check import GAP
from afford.untrusted.shown_name import shown

BAD_ROWS_SHOWN = 5
SETTLED = 0.005  # [m] the move to the first sample ends when |ee - cref| first falls below this


@dataclass(frozen=True, eq=False)
class SimResult:
    """What a replay did.

    Attributes:
        scene: the scene's name; arm the arm driven; fixtures whether they were on.
        ticks: control ticks run; duration [s].
        entered: (time [s], state) of each state entered, the initial one first.
        events: (time [s], event text) of every event, refused ones marked `!`.
        err_median, err_p95, err_max: |ee − constrained reference| over ticks not held [m],
            leaving out the move from the start pose to the first sample (`settle` [s] long).
        limit_violations: ticks whose command broke a joint position or speed limit.
        holds: ticks that held the last command (gaps and unsafe IK outputs); gaps the
            tracking-gap ticks among them; refused the events the states refused.
        bad: (line, message) of the recording's skipped rows; source its file.
        log: the log file written, or None.
        trace: per-tick arrays (t, ref, cref, ee, q, state index) when asked for.
        object_states: (time [s], object, state, why) of each object state change.
        final_states: each stateful object's state at the end.
        event_counts: (event kind, count): "grasp", "!grasp" (refused), ... in first-seen order.
        events_log: the JSON-lines file of events written, or None.
        waiting: what each way out of the last state waited for at the end (Supervisor.explain).
        measured: with the physics, (object, its measured position [m]) at the end.
    """

    scene: str
    arm: str
    fixtures: bool
    ticks: int
    duration: float
    entered: tuple[tuple[float, str], ...]
    events: tuple[tuple[float, str], ...]
    err_median: float
    err_p95: float
    err_max: float
    limit_violations: int
    holds: int
    gaps: int
    refused: int
    bad: tuple[tuple[int, str], ...] = ()
    source: str = ""
    log: str | None = None
    trace: dict[str, Any] | None = field(default=None, repr=False)
    settle: float = 0.0
    object_states: tuple[tuple[float, str, str, str], ...] = ()
    final_states: tuple[tuple[str, str], ...] = ()
    event_counts: tuple[tuple[str, int], ...] = ()
    events_log: str | None = None
    waiting: tuple[str, ...] = ()
    measured: tuple[tuple[str, tuple[float, float, float]], ...] = ()

    def summary(self) -> str:
        """A few lines a person reads: states entered, errors, limits, bad rows, the log."""
        out = [f"scene {shown(self.scene)}, {self.arm + ' arm, ' if self.arm else ''}fixtures {'on' if self.fixtures else 'off'}: "
               f"{self.ticks} ticks, {self.duration:.2f} s"
               + (f" from {shown(self.source)}" if self.source else "")]
        out.append("states entered:")
        out += [f"  {t:7.2f} s  {s}" for t, s in self.entered]
        if self.object_states or self.final_states:
            out.append("object states: " + ", ".join(f"{o} {s}" for o, s in self.final_states) + " at the end")
            out += [f"  {t:7.2f} s  {o} -> {s} ({why})" for t, o, s, why in self.object_states]
        out.append(f"tracking error |ee - cref|: median {self.err_median * 1e3:.2f} mm, "
                   f"p95 {self.err_p95 * 1e3:.2f} mm, max {self.err_max * 1e3:.2f} mm"
                   + (f" (after the {self.settle:.2f} s move to the first sample)" if self.settle > 0 else ""))
        out.append(f"joint limit or speed violations: {self.limit_violations}")
        out.append(f"held ticks: {self.holds} ({self.gaps} in tracking gaps); "
                   f"refused events: {self.refused}")
        if self.bad:
            out.append(f"bad rows skipped: {len(self.bad)} (lines "
                       + ", ".join(str(line) for line, _ in self.bad[:BAD_ROWS_SHOWN])
                       + (", ..." if len(self.bad) > BAD_ROWS_SHOWN else "") + ")")
        if self.waiting and self.entered:
            out.append(f"at the end, in {self.entered[-1][1]}, waiting for:")
            out += [f"  {w}" for w in self.waiting]
        if self.event_counts:
            out.append("events: " + ", ".join(f"{k} {n}" for k, n in self.event_counts)
                       + " ('!': refused or diagnosed, with a reason)")
        if self.measured:
            out.append("measured at the end (physics): " + ", ".join(
                f"{name} at ({x:.3f}, {y:.3f}, {z:.3f}) m" for name, (x, y, z) in self.measured))
        if self.log:
            out.append(f"log: {shown(self.log)}")
        if self.events_log:
            out.append(f"events log: {self.events_log}")
        return "\n".join(out)


def simulate(scene_or_spec: Any, samples: Recording | Stream, *, fixtures: bool = True,
             arm: str | None = None, log: str | Path | None = None, ik: Any = None,
             intent: Any = None, dt: float = 0.01, max_gap: float = 0.1,
             max_duration: float = MAX_DURATION, law: str = "paper",
             keep_trace: bool = False, progress: bool = False,
             supervisor: Supervisor | None = None, observed: Any = (),
             events_log: str | Path | None = None, physics: Any = None,
             reaches: ConfirmedReaches | None = None) -> SimResult:
    """Replay an operator recording on the scene's arm, kinematic.

    Args:
        scene_or_spec: a scene path or Scene, a spec dict, or compiled artefacts' path.
        samples: a Recording (resampled to dt here) or an already resampled Stream.
        fixtures: False passes the operator's reference through (the machine still runs).
        arm: "left" or "right"; default the scene's.
        log: the CSV log to write, or None; it replaces an earlier one only once the replay
            has finished (a failed replay leaves the earlier log as it was).
        ik, intent: passed to the Supervisor (default: an ArmIK on the scene's robot, the geometric intent).
        dt: control period [s]; max_gap: longest hole between samples that is interpolated [s];
            max_duration: longest recording replayed [s] (DataError beyond; see check_span).
        law: the funnel law ("paper" or "rim").
        keep_trace: keep per-tick arrays in `SimResult.trace`.
        progress: report progress on stderr (only when it is a terminal).
        supervisor: an existing Supervisor to use instead of building one (it is reset).
        observed: observed object states, (t [s], object, state) in time order
            (afford.sim.observed_states): given to the supervisor from that tick on.
        events_log: a JSON-lines file to write every event to (one object per line: t, state,
            trigger, target, reason, applied; and "state" lines for object state changes).
        physics: an afford.physics.feedback.MeasuredWorld: each command drives it, the measured
            object poses replace the supervisor's (its `put_down` is turned off); the log gains
            their columns.
        reaches: an afford.sim.confirmed_reaches.ConfirmedReaches that keeps the reaches the
            supervisor confirmed (labels for free).
    """
    stream = samples if isinstance(samples, Stream) else resample(samples, dt, max_gap, max_duration)
    sup = supervisor or Supervisor(scene_or_spec, arm=arm, ik=ik, intent=intent,
                                   fixtures=fixtures, dt=dt, law=law)
    sup.reset()
    vmax = sup.ik.vmax
    limits = CommandLimits(sup.ik.lower, sup.ik.upper, vmax, dt)
    n = len(stream.t)
    errs: list[float] = []
    events: list[tuple[float, str]] = []
    violations, gaps = 0, 0
    names = {name: i for i, name in enumerate(sup.spec.by_name)}
    trace: dict[str, Any] | None = {k: np.zeros((n, 3)) for k in ("ref", "cref", "ee")} if keep_trace else None
    if trace is not None:
        trace.update(t=stream.t.copy(), q=np.zeros((n, len(sup.q))), state=np.zeros(n, dtype=int),
                     gripper=stream.gripper.copy(), states=list(sup.spec.by_name))
    if physics is not None:
        physics.start(sup)
        sup.put_down = False  # objects are where the physics measures them
    writer = (LogWriter(log, physics.columns if physics is not None else (), joints=len(sup.q))
              if log is not None else None)
    jsonl = _open_events(events_log)
    counts: Counter[str] = Counter()
    pending = list(observed)
    n_changes = 0
    last_gap: str | None = None
    settled = False  # the arm has reached the first sample: tracking is judged from then on
    settle, first = 0.0, 0
    bar = progress_bar(n, "simulating", progress)
    done = False
    try:
        q_prev = sup.q.copy()
        for k in range(n):
            t, g = float(stream.t[k]), float(stream.gripper[k])
            seen: dict[str, str] = {}
            while pending and pending[0][0] <= t + 1e-9:
                _, obj, st = pending.pop(0)
                seen[obj] = st
            before = sup.state
            if stream.valid[k]:
                r = sup.step(t, stream.x[k], g, states=seen or None)
            else:
                gaps += 1
                r = sup.step(t, GAP, g, states=seen or None)
            measured = physics.tick(sup, r.q, g) if physics is not None else ()
            if reaches is not None:
                reaches.tick(sup, t, r)
            dq = np.abs(r.q - q_prev)
            qd_max = float(dq.max()) / dt
            qd_frac = float((dq / (vmax * dt)).max())
            violations += not limits.accepts(r.q, q_prev)
            q_prev = r.q
            err = float(np.linalg.norm(r.ee - r.constrained))
            if not settled and err < SETTLED:
                settled, settle, first = True, t - float(stream.t[0]), len(errs)
            if not r.hold:
                errs.append(err)
            events += [(t, str(e)) for e in r.events if e.trigger != "gap"]
            gap = next((ev.reason for ev in r.events if ev.trigger == "gap"), None)
            for ev in r.events:
                if ev.trigger != "gap":
                    counts[("" if ev.applied else "!") + ev.trigger] += 1
                elif ev.reason == last_gap:
                    continue  # a hold lasting many ticks is written once, where it starts
                if jsonl is not None:
                    jsonl.write(json.dumps({"t": round(t, 6), "state": before, "trigger": ev.trigger,
                                            "target": ev.target, "reason": ev.reason, "applied": ev.applied}) + "\n")
            last_gap = gap
            changes = sup.world.changes
            if jsonl is not None:
                for ct, obj, st, why in changes[n_changes:]:
                    jsonl.write(json.dumps({"t": round(ct, 6), "trigger": "state", "object": obj,
                                            "state": st, "reason": why, "applied": True}) + "\n")
            n_changes = len(changes)
            if writer is not None:
                writer.write(t, r, g, err, qd_max, qd_frac, getattr(sup.intent_source, "probs", None),
                             sup.object_states, measured)
            if trace is not None:
                trace["ref"][k], trace["cref"][k], trace["ee"][k] = r.reference, r.constrained, r.ee
                trace["q"][k], trace["state"][k] = r.q, names[r.state]
            bar.update(1)
        done = True
    finally:
        if writer is not None:
            writer.commit() if done else writer.discard()
        if jsonl is not None:
            jsonl.close()
        bar.render_finish()
    errs = errs[first:]  # never settled: every tick counts
    e = np.array(errs) if errs else np.zeros(1)
    return SimResult(
        scene=sup.spec.scene, arm=sup.arm, fixtures=sup.fixtures, ticks=n,
        duration=float(stream.t[-1] - stream.t[0]) if n else 0.0,
        entered=tuple(sup.entered), events=tuple(events),
        err_median=float(np.median(e)), err_p95=float(np.percentile(e, 95)),
        err_max=float(e.max()), limit_violations=violations, holds=sup.holds, gaps=gaps,
        refused=sup.refused, bad=getattr(samples, "bad", ()), source=getattr(samples, "source", ""),
        log=None if log is None else str(log), trace=trace, settle=settle,
        object_states=tuple(sup.world.changes), final_states=tuple(sup.object_states.items()),
        event_counts=tuple(counts.items()), events_log=None if events_log is None else str(events_log),
        waiting=tuple(str(w) for w in sup.explain()),
        measured=() if physics is None or physics.last is None else tuple(
            (name, (float(T[0, 3]), float(T[1, 3]), float(T[2, 3]))) for name, T in physics.last.poses.items()),
    )


def _open_events(path: str | Path | None):
    if path is None:
        return None
    from afford.errors import DataError
    from afford.untrusted.file_failure import cannot_write

    try:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        return open(path, "w", encoding="utf-8")
    except OSError as e:
        raise DataError(cannot_write(e, "the events"), file=str(path)) from None
