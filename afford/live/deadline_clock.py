"""A periodic schedule on absolute deadlines: tick k starts at start + k*dt, never drifting.

Sleeping `dt` after each tick would add the tick's own time and the wake-up delay every
period; sleeping until an absolute time does not. A tick that ends after the start of the
next one is a deadline miss; the periods it overran are skipped (counted), never run in
a burst to catch up, so the schedule stays on its grid.
"""

from __future__ import annotations

import time


class DeadlineClock:
    """`wait()` sleeps until the next tick's start and returns (k, scheduled start, wake time)."""

    def __init__(self, dt: float, start: float | None = None):
        self.dt = float(dt)
        self.start = time.monotonic() if start is None else float(start)
        self.k = -1
        self.skipped = 0  # periods never started because a tick overran them

    def scheduled(self, k: int) -> float:
        return self.start + k * self.dt

    def wait(self) -> tuple[int, float, float]:
        k = self.k + 1
        now = time.monotonic()
        late = int((now - self.start) / self.dt)  # the period `now` falls in
        if late > k:  # overran: start with the period we are in, on the grid
            self.skipped += late - k
            k = late
        target = self.scheduled(k)
        if target > now:
            time.sleep(target - now)
            now = time.monotonic()
        self.k = k
        return k, target, now
