"""The dataset format of INTERFACES.md: a folder of trial files `*.json`, read and written.

A trial: `{"target": NAME, "objects": {NAME: [x, y, z], ...}, "t": [...], "x": [[x, y, z], ...]}`
(robot base frame [m], time [s]); an optional `"meta"` object is kept but never needed.
Reading checks every file and raises DataError naming it and what is wrong.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from afford.errors import DataError
from afford.scene.limits import MAX_NAME_LENGTH
from afford.untrusted import describe, read_json

MAX_TRIAL_BYTES = 32 << 20  # 32 MiB: an hour at 1 kHz fits
MAX_SAMPLES = 1_000_000
MAX_OBJECTS = 1000
MAX_TRIALS = 200_000
MAX_COORD = 1e3  # [m] a hand or object further than a kilometre is not data


@dataclass(frozen=True)
class Trial:
    """One reach: the target's name, the objects (names and where the hand goes for each), and the samples.

    `objects` are the points the models compare the hand with: each object's goal when the
    trial gives one (a funnel's point, a region's centre: JSON `goals`), else its position;
    `origins` keeps the objects' own positions when goals were given (None otherwise).
    """

    target: str
    names: tuple[str, ...]
    objects: np.ndarray  # (n, 3) [m]
    t: np.ndarray  # (m,) [s], strictly increasing
    x: np.ndarray  # (m, 3) [m]
    meta: dict = field(default_factory=dict, compare=False)
    source: str = ""
    origins: np.ndarray | None = field(default=None, compare=False)

    @property
    def label(self) -> int:
        return self.names.index(self.target)

    def to_json(self) -> dict:
        out = _head(self)
        out.update({
            "t": [round(float(v), 6) for v in self.t],
            "x": [[round(float(c), 6) for c in p] for p in self.x],
        })
        if self.meta:
            out["meta"] = self.meta
        return out


def _head(trial: Trial) -> dict:
    """The trial's target, objects (their positions) and, when it has them, goals."""
    def points(a: np.ndarray) -> dict[str, list[float]]:
        return {n: [round(float(c), 6) for c in p] for n, p in zip(trial.names, a)}

    if trial.origins is None:
        return {"target": trial.target, "objects": points(trial.objects)}
    return {"target": trial.target, "objects": points(trial.origins), "goals": points(trial.objects)}


def _fail(path: str, msg: str) -> DataError:
    return DataError(msg, file=path)


def _point(v, path: str, what: str) -> list[float]:
    if not isinstance(v, list) or len(v) != 3:
        raise _fail(path, f"{what} must be a list [x, y, z]")
    out = []
    for c in v:
        if isinstance(c, bool) or not isinstance(c, (int, float)):
            raise _fail(path, f"{what} has a non-number {describe(c)}")
        if not (abs(c) <= MAX_COORD):  # NaN fails; a huge int compares without overflowing
            raise _fail(path, f"{what} has a non-finite value or one beyond ±{MAX_COORD:g} m: {describe(c)}")
        out.append(float(c))
    return out


def trial_from_json(data, path: str = "<trial>") -> Trial:
    """Validate one trial's decoded JSON; DataError naming `path` and the problem."""
    if not isinstance(data, dict):
        raise _fail(path, "a trial must be a JSON object")
    for key in ("target", "objects", "t", "x"):
        if key not in data:
            raise _fail(path, f"missing key {key!r}")
    objs = data["objects"]
    if not isinstance(objs, dict) or not objs:
        raise _fail(path, "'objects' must be a non-empty object {name: [x, y, z]}")
    if len(objs) > MAX_OBJECTS:
        raise _fail(path, f"too many objects ({len(objs)} > {MAX_OBJECTS})")
    for name in objs:
        if not name or len(name) > MAX_NAME_LENGTH:
            raise _fail(path, f"object name {name[:80]!r} is empty or longer than {MAX_NAME_LENGTH}")
    target = data["target"]
    if not isinstance(target, str) or target not in objs:
        raise _fail(path, f"target {describe(target, 80)} is not among the objects {sorted(objs)[:10]}")
    t, x = data["t"], data["x"]
    if not isinstance(t, list) or not isinstance(x, list):
        raise _fail(path, "'t' and 'x' must be lists")
    if len(t) != len(x):
        raise _fail(path, f"'t' has {len(t)} samples but 'x' has {len(x)}")
    if len(t) < 2:
        raise _fail(path, "a trial needs at least 2 samples")
    if len(t) > MAX_SAMPLES:
        raise _fail(path, f"too many samples ({len(t)} > {MAX_SAMPLES})")
    for i, v in enumerate(t):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not abs(v) <= 1e12:
            raise _fail(path, f"t[{i}] is not a finite number within ±1e12 s: {describe(v)}")
    tt = np.asarray(t, float)
    bad = np.nonzero(np.diff(tt) <= 0)[0]
    if len(bad):
        raise _fail(path, f"t is not strictly increasing at index {int(bad[0]) + 1}")
    xx = np.array([_point(p, path, f"x[{i}]") for i, p in enumerate(x)])
    names = tuple(objs)
    pts = np.array([_point(objs[n], path, f"object {n!r}") for n in names])
    meta = data.get("meta") if isinstance(data.get("meta"), dict) else {}
    goals = data.get("goals")
    if goals is None:
        return Trial(target, names, pts, tt, xx, meta, path)  # type: ignore[arg-type]  # meta: a dict by the test above
    if not isinstance(goals, dict) or set(goals) - set(objs):
        raise _fail(path, "'goals' must be an object {name: [x, y, z]} naming only objects of 'objects'")
    at = np.array([_point(goals[n], path, f"goal of {n!r}") if n in goals else pts[k] for k, n in enumerate(names)])
    return Trial(target, names, at, tt, xx, meta, path, origins=pts)  # type: ignore[arg-type]


def read_trial(path: str | Path) -> Trial:
    p = Path(path)
    data = read_json(p, MAX_TRIAL_BYTES)  # bounded: size read, nesting, no NaN, no huge integers
    return trial_from_json(data, str(p))


def read_dataset(folder: str | Path) -> list[Trial]:
    """Every `*.json` trial in `folder` (sorted by file name); DataError if none or one is bad."""
    d = Path(folder)
    if not d.is_dir():
        raise DataError("not a dataset folder", file=str(d))
    files = sorted(d.glob("*.json"))
    if not files:
        raise DataError("no trial files (*.json) in the dataset folder", file=str(d))
    if len(files) > MAX_TRIALS:
        raise DataError(f"too many trials ({len(files)} > {MAX_TRIALS})", file=str(d))
    return [read_trial(f) for f in files]


TRIAL_FILE = re.compile(r"trial_\d{5,}\.json\Z")  # what write_dataset names its files


_CHUNK = 1 << 16  # samples formatted at once


def rounded(values: np.ndarray, digits: int = 6) -> list[float]:
    """`round(v, digits)` of each value, as Python gives it, at numpy's speed.

    numpy's rint(v * 10**digits) / 10**digits is the same double except where v * 10**digits
    lies within a few ulps of a half (the product's own rounding may pick the other integer)
    or is too large for rint to matter: those few go through Python's round.
    """
    v = np.asarray(values, dtype=float).ravel()
    scale = 10.0 ** digits
    scaled = v * scale
    out = (np.rint(scaled) / scale).tolist()
    frac = np.abs(scaled - np.floor(scaled))
    unsure = ~(np.abs(frac - 0.5) > 4 * np.spacing(np.abs(scaled))) | ~(np.abs(scaled) < 2.0 ** 52)
    for i in np.flatnonzero(unsure).tolist():
        out[i] = round(float(v[i]), digits)
    return out


def trial_text(trial: Trial) -> str:
    """`json.dumps(trial.to_json(), separators=(",", ":"))`, byte for byte, made from the arrays
    without building a list per sample."""
    parts = [json.dumps(_head(trial), separators=(",", ":"))[:-1], ',"t":[']
    for i in range(0, len(trial.t), _CHUNK):  # a chunk at a time: one chunk's strings at once
        parts += ["," if i else "", ",".join(map(repr, rounded(trial.t[i:i + _CHUNK])))]
    parts.append('],"x":[')
    for i in range(0, len(trial.x), _CHUNK):
        xs = iter(map(repr, rounded(trial.x[i:i + _CHUNK])))
        parts += ["," if i else "", ",".join(map("[{},{},{}]".format, xs, xs, xs))]
    parts.append("]")
    if trial.meta:
        parts += [',"meta":', json.dumps(trial.meta, separators=(",", ":"))]
    return "".join(parts) + "}"


class _TrialTexts(Mapping[str, str]):
    """File name -> text of each trial, each made when its file is written, not all at once."""

    def __init__(self, trials: Iterable[Trial]) -> None:
        self._trials = list(trials)
        self._index = {f"trial_{i:05d}.json": i for i in range(len(self._trials))}

    def __getitem__(self, name: str) -> str:
        return trial_text(self._trials[self._index[name]]) + "\n"

    def __iter__(self) -> Iterator[str]:
        return iter(self._index)

    def __len__(self) -> int:
        return len(self._index)


def write_dataset(folder: str | Path, trials: Iterable[Trial]) -> list[Path]:
    """Write trials as `trial_00000.json`, ... (deterministic bytes for the same trials).

    The folder is built afresh and swapped in whole, as `afford compile` writes its folder:
    an older dataset there is replaced, never mixed with the new trials; a folder holding
    other files, a link or the working folder is refused (InputError); no link is followed.
    """
    from afford.outputs import replace_folder

    d = Path(folder)
    old = [n for n in os.listdir(d) if TRIAL_FILE.match(n)] if d.is_dir() and not d.is_symlink() else []
    return replace_folder(d, _TrialTexts(trials), old)
