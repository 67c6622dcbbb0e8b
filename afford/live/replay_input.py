"""`replay:FILE.csv`: an operator or skeleton recording played in real time, as a tracker would.

Each row is delivered when its time comes (rows are never interpolated: a live tracker
gives no look-ahead), so a 30 Hz recording arrives at 30 Hz. The file is read through the
same readers as `afford simulate` (bad rows reported and skipped); a skeleton file is told
from an operator file by its header.
"""

from __future__ import annotations

import bisect
from pathlib import Path

from afford.errors import DataError
from afford.live.live_types import Sample
from afford.runtime.tracking import DEFAULT_MAPPING, BaseMapping
from afford.sim.operator_csv import MAX_DURATION, check_span, read_recording


class ReplayInput:
    """Plays a recording from the first `poll` on; `finished` after its last row.

    A recording longer than `max_duration` [s], or pausing longer than a recording may,
    is refused as `afford simulate` refuses it (`check_span`): it would never end.
    """

    def __init__(self, path: str | Path, arm: str = "left", mapping: BaseMapping = DEFAULT_MAPPING,
                 max_duration: float = MAX_DURATION):
        p = Path(path)
        if not str(path):
            raise DataError("replay: needs a file, e.g. replay:scenes/recordings/kitchen_operator.csv")
        self.recording = read_recording(p, arm=arm, mapping=mapping)
        check_span(self.recording, max_duration, option=None)
        self.description = f"replay:{p}"
        self.bad = len(self.recording.bad)
        self.last_problem = (f"{p}:{self.recording.bad[-1][0]}: {self.recording.bad[-1][1]}"
                             if self.recording.bad else "")
        self._rel = self.recording.t - self.recording.t[0]
        # Plain lists for the per-tick lookup: bisect on a list is a few lines of C, where
        # numpy's searchsorted and scalar indexing run much more code every tick.
        self._rel_list = self._rel.tolist()
        self._x_rows = list(self.recording.x)
        self._g_list = [float(g) for g in self.recording.gripper]
        self._t_list = self.recording.t.tolist()
        self._start: float | None = None
        self._i = -1
        self._done = False

    @property
    def duration(self) -> float:
        return float(self._rel[-1])

    def poll(self, now: float) -> Sample | None:
        if self._start is None:
            self._start = now
        i = bisect.bisect_right(self._rel_list, now - self._start) - 1
        if i < 0:
            return None
        self._done = i == len(self._rel_list) - 1
        return Sample(self._x_rows[i], self._g_list[i], self._start + self._rel_list[i], self._t_list[i])

    def rewind(self) -> None:
        """Play the recording again from its first row, from the next `poll` on."""
        self._start, self._i, self._done = None, -1, False

    @property
    def finished(self) -> bool:
        return self._done

    def close(self) -> None:
        pass
