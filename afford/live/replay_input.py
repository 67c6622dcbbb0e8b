"""`replay:FILE.csv`: an operator or skeleton recording played in real time, as a tracker would.

Each row is delivered when its time comes (rows are never interpolated: a live tracker
gives no look-ahead), so a 30 Hz recording arrives at 30 Hz. The file is read through the
same readers as `afford simulate` (bad rows reported and skipped); a skeleton file is told
from an operator file by its header.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from afford.errors import DataError
from afford.live.operator_source import Sample
from afford.runtime.tracking import BaseMapping
from afford.sim.operator_csv import read_operator, read_skeleton
from afford.untrusted.file_failure import cannot_read

DEFAULT_MAPPING = BaseMapping()  # the paper's torso -> base offset


def _is_skeleton(path: Path) -> bool:
    try:
        with path.open(encoding="utf-8-sig", errors="replace") as f:
            header = f.readline(4096)
    except OSError as e:
        raise DataError(cannot_read(e), file=str(path)) from None
    return "ls_x" in [h.strip() for h in header.split(",")]


class ReplayInput:
    """Plays a recording from the first `poll` on; `finished` after its last row."""

    def __init__(self, path: str | Path, arm: str = "left", mapping: BaseMapping = DEFAULT_MAPPING):
        p = Path(path)
        if not str(path):
            raise DataError("replay: needs a file, e.g. replay:scenes/recordings/kitchen_operator.csv")
        self.recording = read_skeleton(p, arm=arm, mapping=mapping) if _is_skeleton(p) else read_operator(p)
        self.description = f"replay:{p}"
        self.bad = len(self.recording.bad)
        self.last_problem = (f"{p}:{self.recording.bad[-1][0]}: {self.recording.bad[-1][1]}"
                             if self.recording.bad else "")
        self._rel = self.recording.t - self.recording.t[0]
        self._start: float | None = None
        self._i = -1
        self._done = False

    @property
    def duration(self) -> float:
        return float(self._rel[-1])

    def poll(self, now: float) -> Sample | None:
        if self._start is None:
            self._start = now
        i = int(np.searchsorted(self._rel, now - self._start, side="right")) - 1
        if i < 0:
            return None
        self._done = i == len(self._rel) - 1
        rec = self.recording
        return Sample(rec.x[i], float(rec.gripper[i]), self._start + float(self._rel[i]), float(rec.t[i]))

    @property
    def finished(self) -> bool:
        return self._done

    def close(self) -> None:
        pass
