"""Leave one operator style out: does a model generalise to a person it has not seen?

`python -m studies.style_study DIR [--ship] [--styles a,b] [--layouts N] [MODEL.json ...]`:
for each style of operator_styles.STYLES, trains the default model on the other styles
only (the default and wide layout spaces, 2-6 objects) and evaluates it, `mincost`
(training-free) and any extra model files on new layouts of the held-out style, in two
test sets: the hard spaces of training (default and wide, 2-6 objects) and the `desk`
space (six objects spread on a desk, like issue 13's real data; never trained on).
Accuracy at 0.25/0.5/1.0 s and at 10/25/50/75 % of the reach (by time and by path length),
and the paired exact McNemar test of default against mincost. Never validated within one
style. With --ship it first trains the shipped model on every style
(afford/data/intent_default.json: the `learned` model of studies.learned_study) and times it. --styles holds out only those styles,
--layouts sets the hard test set's layouts per space (the desk set has a third as many):
reduced runs while iterating. Writes style_study.json and style_study.md into DIR.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

from afford.data import data_file
from afford.intent.evaluate import FRACTIONS, score_trials, summarise
from afford.intent.models import load_model
from afford.intent.models.default import DefaultModel
from afford.intent.onset import trial_onset
from afford.intent.paired import compare
from studies.operator_styles import STYLES, augment, simulate_style

TRAIN_PER_SPACE = {"layouts": 15, "trials": 5, "n_objects": (2, 6)}  # per style and layout space
TEST_LAYOUTS = 60  # per held-out style and space
TEST = {"layouts": TEST_LAYOUTS, "trials": 5, "n_objects": (2, 6)}
DESK_LAYOUTS = 20  # per held-out style, desk space
DESK_TEST = {"layouts": DESK_LAYOUTS, "trials": 5, "n_objects": 6}
SPACES = ("default", "wide")
AUGMENT = {"cut": 0.25, "decimate": 0.25, "slow": 0.25}  # fractions of operator_styles.augment
TEST_SETS = ("hard", "desk")
SHIPPED = data_file("intent_default.json")  # the editable install's afford/data: --ship rewrites it


def default_model() -> DefaultModel:
    """The shipped model's recipe (DefaultModel's defaults): every fold and --ship train it."""
    return DefaultModel()


def shown_diff(c: dict) -> str:
    """One comparison's difference and its 95 % interval, as the study tables print them."""
    return f"{c['diff']:+.3f} [{c['diff_ci'][0]:+.2f}, {c['diff_ci'][1]:+.2f}]"


def _log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def style_data(style: str, seed: int, spec: dict) -> list:
    return [tr for k, sp in enumerate(SPACES)
            for tr in simulate_style(style, seed=seed + 17 * k, space=sp, **spec)]


def training_set(styles, seed: int = 3000) -> list:
    """The styles' trials, augmented (operator_styles.augment: cut starts, halved rates)."""
    names = list(STYLES)
    data = [tr for s in styles for tr in style_data(s, seed + 100 * names.index(s), TRAIN_PER_SPACE)]
    return augment(data, seed + 1, **AUGMENT)


def ship(path: Path) -> tuple[float, float]:
    """Train the shipped model (now the `learned` one: studies.learned_study.ship) on every
    style; returns the training time [s], wall clock and this process's CPU (on a shared
    machine the two differ by the load)."""
    from studies.learned_study import ship as ship_learned  # it imports this module

    info = ship_learned(path)
    return info["wall_s"], info["cpu_s"]


def held_out_sets(held: str, i: int, layouts: int, truth: bool = False) -> dict:
    """The held-out style's two test sets (the i-th style's seeds); `truth` keeps each
    hand's true start in meta, for the style oracle only."""
    hard: dict[str, Any] = {**TEST, "layouts": layouts, "truth": truth}
    desk: dict[str, Any] = {**DESK_TEST, "layouts": max(1, round(layouts * DESK_LAYOUTS / TEST_LAYOUTS)), "truth": truth}
    return {"hard": style_data(held, 5000 + 100 * i, hard),
            "desk": simulate_style(held, seed=7000 + 100 * i, space="desk", **desk)}


def main(out: Path, do_ship: bool = False, extra: tuple[str, ...] = (), styles: tuple[str, ...] = (),
         layouts: int = TEST_LAYOUTS) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    res: dict = {"train_per_space": TRAIN_PER_SPACE, "test": {**TEST, "layouts": layouts}, "desk_test": DESK_TEST,
                 "spaces": SPACES, "styles": {k: v.note for k, v in STYLES.items()}, "folds": {}}
    if do_ship:
        wall, cpu = ship(SHIPPED)
        res["ship_train_s"], res["ship_train_cpu_s"] = round(wall, 1), round(cpu, 1)
        _log(f"shipped model trained in {wall:.1f} s ({cpu:.1f} s CPU)")
    names = list(STYLES)
    for i, held in enumerate(names):
        if styles and held not in styles:
            continue
        train = training_set([s for s in names if s != held])
        t0, c0 = time.perf_counter(), time.process_time()
        model = default_model().fit(train, seed=0)
        fit_s = round(time.perf_counter() - t0, 1)
        fit_cpu_s = round(time.process_time() - c0, 1)
        models = {"default": model, "mincost": load_model("mincost")}
        models.update({Path(e).stem: load_model(e) for e in extra})
        fold: dict = {"train_trials": len(train), "fit_s": fit_s, "fit_cpu_s": fit_cpu_s}
        for name, test in held_out_sets(held, i, layouts).items():
            onsets = [trial_onset(tr.t, tr.x) for tr in test]
            scores = {k: score_trials(m, test, FRACTIONS, onsets=onsets) for k, m in models.items()}
            r = {k: summarise(sc) for k, sc in scores.items()}
            for k in models:
                r[k].pop("curve")
                r[k].pop("confusion")
            fold[name] = {"results": r, "paired": compare(scores["default"], scores["mincost"])}
            _log(f"{held} ({name}): default {r['default']['accuracy_at_fraction']} mincost "
                 f"{r['mincost']['accuracy_at_fraction']} ({fit_s} s)")
        res["folds"][held] = fold
    (out / "style_study.json").write_text(json.dumps(res, indent=1) + "\n")
    (out / "style_study.md").write_text(markdown(res))
    return res


def markdown(res: dict) -> str:
    """The leave-one-style-out tables of NOTEBOOK.md: the hard test set's, then the desk's."""
    return "\n".join(f"### Test set: {name}\n\n" + _tables(res, name) for name in TEST_SETS)


def _tables(res: dict, test_set: str) -> str:
    head = ("| held-out style (trials) | model | 0.25 s | 0.5 s | 1.0 s | 10 % time | 25 % | 50 % "
            "| 75 % | 10 % path | 25 % | 50 % | 75 % |")
    rows = [head, "|" + "---|" * 13]
    pair = ["| held-out style | horizon | default − mincost [95 % CI] | default only / mincost only | p |",
            "|---|---|---|---|---|"]
    for held, all_sets in res["folds"].items():
        fold = all_sets[test_set]
        for j, (k, r) in enumerate(fold["results"].items()):
            a, fr = r["accuracy_at"], r["accuracy_at_fraction"]
            cells = [f"{v:.2f}" for v in a.values()] + [f"{v:.2f}" for v in fr["time"].values()] \
                + [f"{v:.2f}" for v in fr["path"].values()]
            name = f"{held} ({r['trials']})" if j == 0 else ""
            rows.append(f"| {name} | {k} | " + " | ".join(cells) + " |")
        p = fold["paired"]
        for kind, label in (("time", "time"), ("path", "path")):
            for f in ("0.1", "0.25", "0.5"):
                c = p[kind][f]
                pair.append(f"| {held} | {100 * float(f):.0f} % {label} | {shown_diff(c)} | "
                            f"{c['a_only']} / {c['b_only']} | {c['p']:.2g} |")
    return "\n".join(rows) + "\n\n" + "\n".join(pair) + "\n"


def cli(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="python -m studies.style_study",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default="style-study", help="folder for style_study.json and .md")
    ap.add_argument("models", nargs="*", help="extra model files to evaluate beside default and mincost")
    ap.add_argument("--ship", action="store_true", help="first train the shipped model into afford/data")
    ap.add_argument("--styles", default="", help=f"held-out styles, comma-separated (default: all of {', '.join(STYLES)})")
    ap.add_argument("--layouts", type=int, default=TEST_LAYOUTS,
                    help="hard test set's layouts per space and style (the desk set gets a third as many)")
    a = ap.parse_intermixed_args(argv)
    styles = tuple(x for x in a.styles.split(",") if x)
    unknown = [x for x in styles if x not in STYLES]
    if unknown or a.layouts < 1:
        ap.error(f"unknown style {', '.join(unknown)} (expected {', '.join(STYLES)})" if unknown
                 else "--layouts must be at least 1")
    main(Path(a.out), a.ship, tuple(a.models), styles, a.layouts)


if __name__ == "__main__":
    cli()
