"""Notices of refused messages, at most one a second per source, with the count since the last.

A flood of bad datagrams must not become a flood of lines on the terminal: each notice
counts what was refused since the previous one; the session's summary keeps the totals.
"""

from __future__ import annotations

EVERY = 1.0  # [s] between two notices of one source


class RefusalNotice:
    """Turns a source's running count of refusals into rate-limited notices."""

    def __init__(self, source: str, noun: str, count: int = 0, every: float = EVERY):
        """source: its description; noun: what it refuses, e.g. "input(s)"; count: the count so far."""
        self.source, self.noun = source, noun
        self.every = float(every)
        self._seen = count
        self._next = -float("inf")

    def due(self, now: float, count: int) -> bool:
        """True if `count` grew and no notice was given in the last `every` seconds."""
        return count != self._seen and now >= self._next

    def say(self, now: float, t: float, count: int, last: str = "") -> str:
        """The notice for the refusals since the previous one (t: the session's time [s])."""
        n, self._seen, self._next = count - self._seen, count, now + self.every
        return f"{t:7.2f} s  {self.source}: {n} {self.noun} refused" + (f" (last: {last})" if last else "")
