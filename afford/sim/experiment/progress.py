"""A tiny progress bar on stderr, drawn only when stderr is a terminal."""

from __future__ import annotations

import sys
import time


class Progress:
    """`tick()` after each unit of work; `close()` clears the line."""

    def __init__(self, total: int, enabled: bool = True, label: str = "experiment", stream=None):
        self.stream = stream or sys.stderr
        self.total, self.done, self.label = max(1, int(total)), 0, label
        self.enabled = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.t0 = time.perf_counter()

    def stage(self, label: str) -> None:
        self.label = label
        self._draw()

    def tick(self, n: int = 1) -> None:
        self.done = min(self.total, self.done + n)
        self._draw()

    def _draw(self) -> None:
        if not self.enabled:
            return
        f = self.done / self.total
        bar = "#" * int(30 * f)
        el = time.perf_counter() - self.t0
        self.stream.write(f"\r\033[K[{bar:<30}] {100 * f:5.1f} % {el:5.0f} s  {self.label}")
        self.stream.flush()

    def close(self) -> None:
        if self.enabled:
            self.stream.write("\r\033[K")
            self.stream.flush()
