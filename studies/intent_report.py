"""Issue 4's measured results (studies/NOTEBOOK.md), reproducible: `python -m studies.intent_report DIR`.

Generates the datasets (fixed seeds, layouts never shared between training and testing),
trains paper, mincost and default on three-object layouts of the default operator, and
evaluates every model on: new layouts of the same operator (in distribution), the "other"
operator (faster, more curved, noisier, 50 Hz), and five-object layouts; the shipped model
too. Writes results.json, the trained models (paper.json, mincost.json, default.json), the
accuracy-against-time plots and a confusion matrix into DIR.
With --ship it first trains the shipped model into afford/data (style_study.ship: every
operator style of operator_styles, both layout spaces, 2-6 objects; none of these test
sets' operators is among those styles, though "smooth" is close to the default operator).
"""

from __future__ import annotations

import json
import re
import sys
import time
from pathlib import Path
from typing import Any

from afford.intent.evaluate import evaluate, evaluate_trigger
from afford.intent.layouts import simulate_trials
from afford.intent.models import make_model, save_model, shipped_model
from studies.style_study import SHIPPED, ship

TRAIN: dict[str, Any] = dict(layouts=200, trials=6, seed=1, n_objects=3)
TESTS: dict[str, dict[str, Any]] = {
    "in-distribution (3 objects)": dict(layouts=100, trials=6, seed=2, n_objects=3),
    "other operator (3 objects)": dict(layouts=100, trials=6, seed=3, n_objects=3, operator="other"),
    "5 objects": dict(layouts=100, trials=5, seed=4, n_objects=5),
    "wide layouts, broad operator (3-5 objects)": dict(layouts=100, trials=5, seed=5, n_objects=(3, 5),
                                                       operator="broad", space="wide"),
}


def _log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def main(out: Path, do_ship: bool = False) -> dict:
    from afford.intent import plots

    out.mkdir(parents=True, exist_ok=True)
    res: dict = {"train": TRAIN, "tests": TESTS, "train_s": {}, "results": {}}
    if do_ship:
        res["ship_train_s"], res["ship_train_cpu_s"] = ship(SHIPPED)
        _log(f"shipped model trained in {res['ship_train_s']:.1f} s ({res['ship_train_cpu_s']:.1f} s CPU)")
    train = simulate_trials(**TRAIN)
    models = {}
    for kind in ("paper", "mincost", "default"):
        t0 = time.perf_counter()
        models[kind] = make_model(kind).fit(train, seed=0)
        res["train_s"][kind] = round(time.perf_counter() - t0, 1)
        save_model(models[kind], out / f"{kind}.json")
        _log(f"{kind} trained in {res['train_s'][kind]} s")
    models["shipped"] = shipped_model()
    for name, spec in TESTS.items():
        test = simulate_trials(**spec)
        rows = []
        for label, m in models.items():
            if label == "paper" and spec["n_objects"] != TRAIN["n_objects"]:
                continue  # fixed object count: the paper model cannot run there
            r = evaluate(m, test)
            r["label"] = label
            if label != "paper":
                r["trigger"] = evaluate_trigger(m, test)
            rows.append(r)
            _log(f"{name}: {label} {r['accuracy_at']}")
        res["results"][name] = rows
        slug = re.sub(r"[^a-z0-9]+", "_", name.split(" (")[0].lower()).strip("_")
        plots.accuracy_curve(rows, out / f"intent_accuracy_{slug}.png",
                             title=f"{name}: {len(test)} trials, 95 % Wilson bands")
        if slug == "in_distribution":
            plots.confusion(rows[-2], out / "intent_confusion_default.png")
    (out / "results.json").write_text(json.dumps(res, indent=1) + "\n")
    (out / "results.md").write_text(markdown(res))
    return res


def _f(v) -> str:
    return "—" if v is None else f"{v:.2f}"


def markdown(res: dict) -> str:
    """The accuracy and trigger tables of studies/NOTEBOOK.md (issue 4's results)."""
    acc = ["| test set | model | 0.25 s | 0.5 s | 1.0 s | overall (0-1.5 s) "
           "| at true onset + 0.25 / 0.5 / 1.0 s | NLL at 0.25 / 0.5 s |", "|---|---|---|---|---|---|---|---|"]
    trig = ["| test set | model | right | wrong | none | delay median / p90 [s] |", "|---|---|---|---|---|---|"]
    for name, rows in res["results"].items():
        n = rows[0]["trials"] if rows else 0
        shown = False
        for i, r in enumerate(rows):
            a, ci, tr = r["accuracy_at"], r["accuracy_at_ci"], r.get("accuracy_at_true_onset", {})
            head = f"{name} ({n})" if i == 0 else ""
            cells = " | ".join(f"{a[k]:.3f} [{ci[k][0]:.2f}, {ci[k][1]:.2f}]" for k in a)
            acc.append(f"| {head} | {r['label']} | {cells} | {r['accuracy']:.3f} | "
                       + " / ".join(_f(tr.get(k)) for k in a)
                       + f" | {r['nll_at']['0.25']:.2f} / {r['nll_at']['0.5']:.2f} |")
            g = r.get("trigger")
            if g:
                trig.append(f"| {'' if shown else name} | {r['label']} "
                            f"| {g['right']:.3f} | {g['wrong']:.3f} | {g['none']:.3f} "
                            f"| {_f(g['delay_s']['median'])} / {_f(g['delay_s']['p90'])} |")
                shown = True
    return "\n".join(acc) + "\n\n" + "\n".join(trig) + "\n"


if __name__ == "__main__":
    args = sys.argv[1:]
    main(Path(next((a for a in args if not a.startswith("-")), "intent-report")), "--ship" in args)
