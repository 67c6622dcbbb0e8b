"""The live loop: newest operator sample -> Supervisor.step -> robot, once per 10 ms deadline.

Per tick, on an absolute schedule (DeadlineClock): read the robot's state (too old, or the
link down: stop sending, say so, end); take the input's newest sample (none for longer
than `stale_after`: hold the last command and say so); step the supervisor, whose limit
check every command passes; send; then check the measured state against the commands and
the limits (joint_watch: a robot that does not follow ends the session as lost), count
and keep the tick for the batched limit audit and log (tick_audit). SIGINT and SIGTERM end
the session between ticks with the arm holding its last command. The figures (ticks,
deadline misses, tick time p50/p99/max, input age, command age) are reported every second
and at the end; refused inputs and joint states at most once a second (refusal_notice).
"""

from __future__ import annotations

import gc
import math
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from typing_extensions import Self

from afford.live.deadline_clock import DeadlineClock
from afford.live.joint_watch import TRACK_LATENCY, JointWatch
from afford.live.live_types import OperatorInput, Robot
from afford.live.loop_stats import Figures, LoopStats
from afford.live.refusal_notice import RefusalNotice
from afford.live.session_log import SessionLog, stale_reason
from afford.live.tick_audit import TickAudit
from afford.runtime.sample_check import GAP
from afford.runtime.supervisor import Supervisor

STALE_AFTER = 0.25  # [s] without a new sample: hold (a 30 Hz tracker is 33 ms a sample)
STATE_TIMEOUT = 0.25  # [s] without a robot state: stop sending (a robot publishes at 100 Hz)
STATE_REFUSED = "not the arm's seven joints as finite numbers in range"


@dataclass
class LiveResult:
    """What a live session did, and why it ended."""

    scene: str
    arm: str
    input: str
    robot: str
    dry_run: bool
    ended: str  # "input finished", "time limit", "SIGINT", "SIGTERM", or "robot lost: ..."
    figures: Figures
    duration: float
    entered: tuple[tuple[float, str], ...]
    holds: int
    refused: int
    limit_violations: int
    bad_input: int
    notices: list[str] = field(default_factory=list)
    log: str | None = None
    bad_states: int = 0  # joint states the robot link refused
    log_problem: str = ""  # why the log stopped before the end ("" if it did not)

    @property
    def robot_lost(self) -> bool:
        return self.ended.startswith("robot lost")

    def summary(self) -> str:
        f = self.figures
        head = (f"scene {self.scene}, {self.arm + ' arm, ' if self.arm else ''}{self.input} -> {self.robot}"
                + (" (dry run: nothing sent)" if self.dry_run else "")
                + f": {self.duration:.2f} s, ended: {self.ended}")
        out = [head, f.line(),
               (f"deadline misses per 10 000 ticks: {f.misses_per_10k():.1f}{f.miss_causes()}; "
                f"wake-up late p99 {f.late_p99_us:.0f} µs; the loop's own work before the command p50 "
                f"{f.own_p50_us:.0f} µs p99 {f.own_p99_us:.0f} µs, in all p50 {f.work_p50_us:.0f} µs "
                f"(the supervisor's step p50 {f.step_p50_us:.0f} µs)"),
               (f"commands sent: {f.sent}; held ticks: {self.holds} ({f.stale_ticks} with stale input); "
                f"refused events: {self.refused}; limit violations: {self.limit_violations}; "
                f"input refused: {self.bad_input}; robot states refused: {self.bad_states}"),
               "states entered:"]
        out += [f"  {t:7.2f} s  {s}" for t, s in self.entered]
        if self.log:
            out.append(f"log: {self.log}" + (f" (stopped early: {self.log_problem})" if self.log_problem else ""))
        return "\n".join(out)


class _Stop:
    """SIGINT/SIGTERM set a flag the loop reads between ticks (a tick is never cut in half)."""

    def __init__(self) -> None:
        self.why = ""
        self._old: dict[int, Any] = {}

    def __enter__(self) -> Self:
        if threading.current_thread() is threading.main_thread():
            for s in (signal.SIGINT, signal.SIGTERM):
                self._old[s] = signal.signal(s, self._on)
        return self

    def _on(self, signum: int, _frame: Any) -> None:
        self.why = signal.Signals(signum).name

    def __exit__(self, *exc: object) -> None:
        for s, h in self._old.items():
            signal.signal(s, h)


def run_live(sup: Supervisor, source: OperatorInput, robot: Robot, *, dry_run: bool = False,
             seconds: float | None = None, stale_after: float = STALE_AFTER,
             state_timeout: float = STATE_TIMEOUT, track_latency: float = TRACK_LATENCY,
             log: str | Path | None = None,
             report: Callable[[str], None] | None = None, status: Callable[[str], None] | None = None,
             status_every: float = 1.0,
             on_tick: Callable[[Any, float, float], None] | None = None,
             clock: DeadlineClock | None = None) -> LiveResult:
    """Run the loop until the input finishes, `seconds` pass, a signal comes or the robot is lost.

    Args:
        sup: the supervisor, its q at the robot's measured joints (Supervisor(q0=...)).
        source, robot: the input and the robot (afford.live.live_types; afford.cli.live_endpoints opens them).
        dry_run: step everything but never call robot.send.
        stale_after: input age [s] from which the arm holds; state_timeout: robot state age
            [s] from which sending stops and the session ends.
        track_latency: how far [s] behind the commands a following robot may be (joint_watch).
        log: the session log to write (session_log), or None; if it fails mid-session,
            logging stops and the session goes on (said once).
        report: called with each notice (stale input, input back, refused messages, robot
            lost, the log stopped).
        status: called every `status_every` seconds with the live figures.
        on_tick: called with each tick's StepResult, its time [s] and the gripper (0..1)
            after the command is sent, e.g. afford.viewer.LiveView.publish.
        clock: the schedule (a DeadlineClock of the supervisor's dt, started now, if None);
            the bench passes one that never sleeps, to time the loop's own work back to back.
    """
    dt = sup.dt
    stats, notices = LoopStats(), []

    def say(m: str) -> None:
        notices.append(m)
        if report is not None:
            report(m)

    writer = SessionLog(log, joints=len(sup.q)) if log is not None else None
    audit = TickAudit(sup.q, sup.ik.lower, sup.ik.upper, sup.ik.vmax, dt, writer)
    names = getattr(sup.ik, "joint_names", None) or tuple(f"q{i}" for i in range(len(sup.q)))  # (a test's IK has none)
    watch = JointWatch(sup.q, sup.ik.lower, sup.ik.upper, sup.ik.vmax, names,
                       speed_ratio=getattr(robot, "speed_ratio", 1.0), latency=track_latency, track=not dry_run)
    refused_inputs = RefusalNotice(source.description, "input(s)", source.bad)
    refused_states = RefusalNotice(robot.description, "joint state(s)", getattr(robot, "bad_states", 0))
    log_said = False
    stale_since = None
    gripper, ended = 0.0, ""
    t_status = time.monotonic() + status_every
    # Everything built so far (the IK, the machine, imported libraries: ~10^6 objects) moves to
    # the collector's permanent generation, so that a full collection inside a tick only walks
    # what the session itself makes, not the whole process.
    gc.collect()
    gc.freeze()
    clock = DeadlineClock(dt) if clock is None else clock
    try:
        with _Stop() as stop:
            while True:
                k, sched, wake = clock.wait()
                wake_ns = time.perf_counter_ns()
                cpu_ns = time.thread_time_ns()  # off the CPU inside a missed tick = the machine's doing
                if stop.why:
                    ended = stop.why
                    break
                t = k * dt
                st = robot.read_state()
                if not robot.connected or st is None or wake - st.received > state_timeout:
                    why = getattr(robot, "lost", "") or (
                        "no joint state yet" if st is None else
                        f"no joint state for {1e3 * (wake - st.received):.0f} ms")
                    ended = f"robot lost: {why}"
                    say(f"{ended}: stopped sending; the arm holds its last command")
                    break
                s = source.poll(wake)
                age = wake - s.received if s is not None else math.inf
                stale = age > stale_after
                step_ns = time.perf_counter_ns()
                if stale:
                    r = sup.step(t, GAP, gripper)
                    if stale_since is None:
                        stale_since = wake
                        say(f"{t:7.2f} s  input stale: {stale_reason(age)}: holding the arm")
                else:
                    assert s is not None  # a fresh sample exists (its age is finite)
                    gripper = s.gripper
                    r = sup.step(t, s.x, gripper)
                    if stale_since is not None:
                        say(f"{t:7.2f} s  input back after {wake - stale_since:.2f} s")
                        stale_since = None
                step_ns = time.perf_counter_ns() - step_ns
                if not dry_run:
                    robot.send(r.q, gripper)
                sent_at = time.monotonic()
                not_following = watch.check(t, st.q)  # the state read this tick, the commands before it
                if not dry_run:
                    watch.sent(r.q)
                tick_ns = time.perf_counter_ns() - wake_ns
                miss = sent_at > sched + dt
                late_ns = int((wake - sched) * 1e9)
                stats.add(tick_ns, step_ns, late_ns, age if s is not None else math.nan,
                          sent_at - sched, miss, stale, not dry_run)
                if miss:
                    stats.why_missed(tick_ns - (time.thread_time_ns() - cpu_ns), late_ns)
                audit.add(t, r, gripper, (time.time(), wake - sched, tick_ns / 1e9,
                                          age if s is not None else math.nan, sent_at - sched, stale,
                                          not dry_run, miss))
                if on_tick is not None:
                    on_tick(r, t, gripper)
                if not_following:
                    ended = f"robot lost: {not_following}"
                    say(f"{t:7.2f} s  {ended}: stopped sending; the arm holds its last command")
                    break
                if refused_inputs.due(wake, source.bad):
                    say(refused_inputs.say(wake, t, source.bad, source.last_problem))
                if refused_states.due(wake, getattr(robot, "bad_states", 0)):
                    say(refused_states.say(wake, t, getattr(robot, "bad_states", 0), STATE_REFUSED))
                if writer is not None and writer.problem and not log_said:
                    log_said = True
                    say(f"{t:7.2f} s  logging stopped: {writer.problem}; the session goes on without the log")
                if source.finished:
                    ended = "input finished"
                    break
                if seconds is not None and t + dt >= seconds - 1e-9:
                    ended = "time limit"
                    break
                if status is not None and sent_at >= t_status:
                    t_status = sent_at + status_every
                    f = stats.figures(clock.skipped, last=round(status_every / dt))
                    status(f"{t:7.1f} s  {sup.state}: ticks {len(stats.tick_ns)}, deadline misses "
                           f"{stats.misses + clock.skipped}; last {status_every:g} s: {f.times()}")
                stats.busy_ns.append(time.perf_counter_ns() - wake_ns)
    finally:
        gc.unfreeze()
        try:
            audit.flush()
        finally:
            if writer is not None:
                writer.close()
            bad_states = getattr(robot, "bad_states", 0)
            robot.close()
    end = len(stats.tick_ns) * dt
    if refused_inputs.due(math.inf, source.bad):  # what came since the last notice
        say(refused_inputs.say(math.inf, end, source.bad, source.last_problem))
    if refused_states.due(math.inf, bad_states):
        say(refused_states.say(math.inf, end, bad_states, STATE_REFUSED))
    log_problem = writer.problem if writer is not None else ""
    if log_problem and not log_said:
        say(f"{end:7.2f} s  logging stopped: {log_problem}")
    figures = stats.figures(clock.skipped)
    return LiveResult(
        scene=sup.spec.scene, arm=sup.arm, input=source.description, robot=robot.description,
        dry_run=dry_run, ended=ended, figures=figures, duration=end,
        entered=tuple(sup.entered), holds=sup.holds, refused=sup.refused,
        limit_violations=audit.violations, bad_input=source.bad, notices=notices,
        log=None if log is None else str(log), bad_states=bad_states, log_problem=log_problem)
