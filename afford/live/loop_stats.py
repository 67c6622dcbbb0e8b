"""The live loop's figures: ticks, deadline misses, tick time percentiles, input and command age.

Times are kept per tick in preallocated blocks (8 bytes a figure, 100 ticks a second), so
the end-of-session percentiles are over every tick, and the live line over the last second.
"""

from __future__ import annotations

from array import array
from dataclasses import dataclass

import numpy as np

BLAME_NS = 1_000_000  # off the CPU or late this long within a missed tick: the machine's doing


@dataclass
class Figures:
    """A summary: counts and times [µs for the tick, ms for ages]."""

    ticks: int
    misses: int
    skipped: int
    tick_p50_us: float
    tick_p99_us: float
    tick_max_us: float
    own_p50_us: float  # the loop's own work before the command leaves (input, robot): tick - step
    own_p99_us: float
    step_p50_us: float
    work_p50_us: float  # all the loop's own work in a period (also counting, audit, log): busy - step
    work_p99_us: float
    late_p99_us: float
    input_age_ms: float
    input_age_max_ms: float
    command_age_ms: float
    command_age_max_ms: float
    stale_ticks: int
    sent: int
    misses_off_cpu: int = 0  # missed ticks in which the loop was off its CPU >= BLAME_NS
    misses_late_wake: int = 0  # the others, woken >= BLAME_NS after their start

    def misses_per_10k(self) -> float:
        return 1e4 * self.missed() / max(1, self.ticks + self.skipped)

    def missed(self) -> int:
        """Deadlines missed: ticks that ended late, and periods skipped whole (no tick at all)."""
        return self.misses + self.skipped

    def miss_causes(self) -> str:
        """Why the deadlines were missed, where the loop can tell, in parts that add up to
        missed() ("" with no miss)."""
        if not self.missed():
            return ""
        own = self.misses - self.misses_off_cpu - self.misses_late_wake
        return (f" ({self.missed()} missed: {self.misses_off_cpu} with the loop off its CPU for over "
                f"{BLAME_NS / 1e6:g} ms inside the tick (the host or the kernel held it), {self.misses_late_wake} "
                f"woken over {BLAME_NS / 1e6:g} ms late, {own} slow on the CPU, {self.skipped} periods skipped "
                "whole after a late tick)")

    def line(self) -> str:
        return f"ticks {self.ticks}, deadline misses {self.missed()}, {self.times()}"

    def times(self) -> str:
        return (f"tick p50 {self.tick_p50_us:.0f} µs p99 {self.tick_p99_us:.0f} µs max {self.tick_max_us:.0f} µs, "
                f"input age {self.input_age_ms:.0f} ms (max {self.input_age_max_ms:.0f}), "
                f"command age {self.command_age_ms:.2f} ms (max {self.command_age_max_ms:.2f})")


class LoopStats:
    """Per-tick records; `figures()` over all ticks, `figures(last=n)` over the last n."""

    def __init__(self) -> None:
        self.tick_ns = array("q")  # wake -> command sent
        self.step_ns = array("q")  # the supervisor's step within it (the rest is the loop's own)
        self.late_ns = array("q")  # scheduled start -> wake
        self.input_age = array("d")  # [s] the newest sample's age at the tick (nan: none yet)
        self.cmd_age = array("d")  # [s] scheduled start -> command sent
        self.busy_ns = array("q")  # wake -> the tick's work done (the loop goes back to sleep)
        self.misses = self.stale = self.sent = 0
        self.misses_off_cpu = self.misses_late_wake = 0

    def add(self, tick_ns: int, step_ns: int, late_ns: int, input_age: float, cmd_age: float, miss: bool,
            stale: bool, sent: bool) -> None:
        self.tick_ns.append(tick_ns)
        self.step_ns.append(step_ns)
        self.late_ns.append(late_ns)
        self.input_age.append(input_age)
        self.cmd_age.append(cmd_age)
        self.misses += miss
        self.stale += stale
        self.sent += sent

    def why_missed(self, off_cpu_ns: int, late_ns: int) -> None:
        """A missed tick: off_cpu_ns of it the loop was not running (wall time - its CPU
        time: the host took the CPU, or the kernel), late_ns it woke after its start."""
        if off_cpu_ns >= BLAME_NS:
            self.misses_off_cpu += 1
        elif late_ns >= BLAME_NS:
            self.misses_late_wake += 1

    def figures(self, skipped: int = 0, last: int | None = None) -> Figures:
        n = len(self.tick_ns)
        lo = 0 if last is None else max(0, n - last)
        tick = np.frombuffer(self.tick_ns, dtype=np.int64)[lo:] / 1e3 if n else np.zeros(1)
        step = np.frombuffer(self.step_ns, dtype=np.int64)[lo:] / 1e3 if n else np.zeros(1)
        own = tick - step
        nb = min(len(self.busy_ns), n)
        busy = np.frombuffer(self.busy_ns, dtype=np.int64)[lo:nb] / 1e3 if nb > lo else tick
        work = busy - step[:busy.size]
        late = np.frombuffer(self.late_ns, dtype=np.int64)[lo:] / 1e3 if n else np.zeros(1)
        age = np.frombuffer(self.input_age, dtype=float)[lo:] * 1e3 if n else np.zeros(1)
        age = age[np.isfinite(age)]
        if not age.size:
            age = np.full(1, np.nan)
        cmd = np.frombuffer(self.cmd_age, dtype=float)[lo:] * 1e3 if n else np.zeros(1)
        return Figures(
            ticks=n, misses=self.misses, skipped=skipped,
            tick_p50_us=float(np.percentile(tick, 50)), tick_p99_us=float(np.percentile(tick, 99)),
            tick_max_us=float(tick.max()), own_p50_us=float(np.percentile(own, 50)),
            own_p99_us=float(np.percentile(own, 99)), step_p50_us=float(np.percentile(step, 50)),
            work_p50_us=float(np.percentile(work, 50)), work_p99_us=float(np.percentile(work, 99)),
            late_p99_us=float(np.percentile(late, 99)),
            input_age_ms=float(np.median(age)), input_age_max_ms=float(age.max()),
            command_age_ms=float(np.median(cmd)), command_age_max_ms=float(cmd.max()),
            stale_ticks=self.stale, sent=self.sent, misses_off_cpu=self.misses_off_cpu,
            misses_late_wake=self.misses_late_wake)
