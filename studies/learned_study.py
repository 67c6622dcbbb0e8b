"""The `learned` model (mincost + what the operators teach, shrunk by grouped cross-validation).

`python -m studies.learned_study DIR [--ship] [--only loso,within,stop] [--layouts N]`:

- **loso**: the style study's leave-one-style-out folds (style_study: training on the
  other four styles, augmented, each trial's `meta.operator` its style, so that the
  model's cross-validation holds out whole operators; tested on the held-out style's
  hard and desk sets): `learned` against `mincost`, exact McNemar at 10 / 25 / 50 % of
  the reach's time (and by path).
- **within**: trained on one style only (WITHIN_LAYOUTS new layouts per space, not
  augmented; the cross-validation holds out layouts) and tested on the first
  ORACLE_LAYOUTS layouts per space of that style's hard set, the trials the style oracle
  of NOTEBOOK.md was scored on: the gain over `mincost` at 50 % of the reach's time,
  against half the style oracle's (ORACLE_GAIN_50).
- **stop**: operators who stop 20 cm above the object (a gripper approaching from
  above): accuracy at 0.25 / 0.5 / 1.0 s after onset, against `mincost`.

With --ship it first trains the shipped model (afford/data/intent_default.json) on every
style, grouped by operator, and times it. Writes learned_study.json and learned_study.md.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from afford.intent.evaluate import FRACTIONS, score_trials, summarise
from afford.intent.layouts import simulate_trials
from afford.intent.models import load_model, save_model
from afford.intent.models.learned import LearnedModel
from afford.intent.onset import trial_onset
from afford.intent.operator import OperatorParams
from afford.intent.paired import compare
from studies.operator_styles import STYLES, augment
from studies.style_study import AUGMENT, SHIPPED, TRAIN_PER_SPACE, held_out_sets, shown_diff, style_data

PARTS = ("loso", "within", "stop")
WITHIN_LAYOUTS = 60  # training layouts per space for one style
ORACLE_LAYOUTS = 30  # the style oracle's trials: the first 30 layouts per space of the hard set
# the style oracle's gain over mincost at 50 % of the reach's time, hard set, its first 300
# trials (studies/NOTEBOOK.md, "What the samples allow: the style oracle")
ORACLE_GAIN_50 = {"smooth": 0.12, "quick": 0.20, "hesitant": 0.01, "cut": 0.07, "sloppy": 0.20}
STOP_HEIGHT = 0.2  # [m] above the object's point
SHOWN = ("0.1", "0.25", "0.5")


def _log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def operators_training_set(styles, seed: int = 3000) -> list:
    """style_study.training_set with each trial's style as its `meta.operator`."""
    names = list(STYLES)
    data = []
    for s in styles:
        for tr in style_data(s, seed + 100 * names.index(s), TRAIN_PER_SPACE):
            tr.meta["operator"] = s
            data.append(tr)
    return augment(data, seed + 1, **AUGMENT)


def ship(path: Path) -> dict:
    """Train the shipped model on every style; the training time [s] (wall clock and CPU)."""
    data = operators_training_set(list(STYLES))
    t0, c0 = time.perf_counter(), time.process_time()
    m = LearnedModel().fit(data)
    out = {"wall_s": round(time.perf_counter() - t0, 1), "cpu_s": round(time.process_time() - c0, 1),
           "trials": len(data), "kept": kept(m), "offset": [round(v, 4) for v in m.offset.tolist()]}
    save_model(m, path)
    return out


def kept(m: LearnedModel) -> str:
    """What the cross-validation kept, as the tables print it."""
    return "mincost" if not m.use_offset else ("δ" if m.shrink == 0 else f"δ, λ {m.shrink:g}")


def _paired(model, test) -> dict:
    onsets = [trial_onset(tr.t, tr.x) for tr in test]
    a = score_trials(model, test, FRACTIONS, onsets=onsets)
    b = score_trials(load_model("mincost"), test, FRACTIONS, onsets=onsets)
    ra, rb = summarise(a), summarise(b)
    return {"trials": len(test), "learned": {"seconds": ra["accuracy_at"], **ra["accuracy_at_fraction"]},
            "mincost": {"seconds": rb["accuracy_at"], **rb["accuracy_at_fraction"]}, "paired": compare(a, b)}


def _fit(train) -> tuple[LearnedModel, dict]:
    t0 = time.perf_counter()
    m = LearnedModel().fit(train)
    return m, {"train_trials": len(train), "fit_s": round(time.perf_counter() - t0, 1), "kept": kept(m),
               "offset": [round(v, 4) for v in m.offset.tolist()], "cv": m.cv}


def loso(layouts: int) -> dict:
    out = {}
    names = list(STYLES)
    for i, held in enumerate(names):
        m, info = _fit(operators_training_set([s for s in names if s != held]))
        info["tests"] = {k: _paired(m, test) for k, test in held_out_sets(held, i, layouts).items()}
        out[held] = info
        _log(f"loso {held}: {kept(m)}")
    return out


def within() -> dict:
    out = {}
    for i, s in enumerate(STYLES):
        spec = {**TRAIN_PER_SPACE, "layouts": WITHIN_LAYOUTS}
        m, info = _fit(style_data(s, 9000 + 100 * i, spec))
        info["test"] = _paired(m, held_out_sets(s, i, ORACLE_LAYOUTS)["hard"])
        info["oracle_gain_50"] = ORACLE_GAIN_50[s]
        out[s] = info
        _log(f"within {s}: {kept(m)}, gain at 50 % {info['test']['paired']['time']['0.5']['diff']:+.3f}")
    return out


def stop() -> dict:
    op = OperatorParams(approach_height=(STOP_HEIGHT, STOP_HEIGHT))
    m, info = _fit(simulate_trials(60, 6, 101, 3, op))
    info["test"] = _paired(m, simulate_trials(60, 6, 102, 3, op))
    return info


def main(out: Path, do_ship: bool = False, parts: tuple[str, ...] = PARTS, layouts: int = 60) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    res: dict = {}
    if do_ship:
        res["ship"] = ship(SHIPPED)
        _log(f"shipped: {res['ship']}")
    for part, fn in (("loso", lambda: loso(layouts)), ("within", within), ("stop", stop)):
        if part in parts:
            res[part] = fn()
    (out / "learned_study.json").write_text(json.dumps(res, indent=1) + "\n")
    (out / "learned_study.md").write_text(markdown(res))
    return res


def _acc(r: dict, kind: str = "time") -> str:
    return " / ".join(f"{r[kind][f]:.2f}" for f in SHOWN)


def _diffs(p: dict, kind: str = "time") -> str:
    return " / ".join(f"{p[kind][f]['diff']:+.2f} ({p[kind][f]['p']:.2g})" for f in SHOWN)


def markdown(res: dict) -> str:
    lines = []
    if "loso" in res:
        for name in ("hard", "desk"):
            lines += [f"### Leave one style out, {name} test set: 10 / 25 / 50 % of the reach's time", "",
                      "| held-out style (trials) | kept | learned | mincost | learned − mincost (exact McNemar p) |",
                      "|---|---|---|---|---|"]
            for held, f in res["loso"].items():
                t = f["tests"][name]
                lines.append(f"| {held} ({t['trials']}) | {f['kept']} | {_acc(t['learned'])} | "
                             f"{_acc(t['mincost'])} | {_diffs(t['paired'])} |")
            lines.append("")
    if "within" in res:
        lines += ["### Within one style, new layouts: 50 % of the reach's time", "",
                  "| style | kept | δ [m] | learned | mincost | learned − mincost [95 % CI] (p) | half the oracle's gain |",
                  "|---|---|---|---|---|---|---|"]
        for s, f in res["within"].items():
            t = f["test"]
            c = t["paired"]["time"]["0.5"]
            lines.append(f"| {s} | {f['kept']} | {f['offset']} | {t['learned']['time']['0.5']:.2f} | "
                         f"{t['mincost']['time']['0.5']:.2f} | {shown_diff(c)} ({c['p']:.2g}) | "
                         f"{f['oracle_gain_50'] / 2:+.3f} |")
        lines.append("")
    if "stop" in res:
        t = res["stop"]["test"]
        sec = ("0.25", "0.5", "1.0")
        lines += ["### Operators stopping 20 cm above the object: 0.25 / 0.5 / 1.0 s after onset", "",
                  "| model | accuracy | learned − mincost (exact McNemar p) |", "|---|---|---|",
                  f"| learned ({res['stop']['kept']}; δ {res['stop']['offset']} m) | "
                  + " / ".join(f"{t['learned']['seconds'][s]:.3f}" for s in sec) + " | "
                  + " / ".join(f"{t['paired']['seconds'][s]['diff']:+.2f} ({t['paired']['seconds'][s]['p']:.2g})"
                               for s in sec) + " |",
                  "| mincost | " + " / ".join(f"{t['mincost']['seconds'][s]:.3f}" for s in sec) + " | |", ""]
    return "\n".join(lines)


def cli(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="python -m studies.learned_study", description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default="learned-study", help="folder for learned_study.json and .md")
    ap.add_argument("--ship", action="store_true", help="first train the shipped model into afford/data")
    ap.add_argument("--only", default=",".join(PARTS), help=f"parts to run, comma-separated ({', '.join(PARTS)})")
    ap.add_argument("--layouts", type=int, default=60, help="hard test set's layouts per space and style (loso)")
    a = ap.parse_args(argv)
    parts = tuple(x for x in a.only.split(",") if x)
    if any(p not in PARTS for p in parts) or a.layouts < 1:
        ap.error(f"--only takes {', '.join(PARTS)}; --layouts at least 1")
    main(Path(a.out), a.ship, parts, a.layouts)


if __name__ == "__main__":
    cli()
