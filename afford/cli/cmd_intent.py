"""`afford intent dataset | train | eval | plot`: datasets and intention classifiers."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import click

from afford.errors import InputError
from afford.untrusted import refuse_input_as_output


def _progress():
    """A progress printer on stderr when it is a terminal, else None (quiet)."""
    if not sys.stderr.isatty():
        return None
    return lambda msg: click.echo(f"\r\033[K{msg}", err=True, nl=False)


def _done(progress) -> None:
    if progress:
        click.echo("\r\033[K", err=True, nl=False)


def _objects(value: str):
    try:
        parts = [int(p) for p in value.split("-")]
    except ValueError:
        raise click.BadParameter("an object count (3) or a range (3-5)") from None
    if len(parts) not in (1, 2) or min(parts) < 1 or max(parts) > 12 or parts[0] > parts[-1]:
        raise click.BadParameter("an object count 1-12 or a range lo-hi")
    return parts[0] if len(parts) == 1 else (parts[0], parts[1])


@click.group("intent")
def intent_group() -> None:
    """Make datasets, train and evaluate intention classifiers.

    \b
    A dataset is a folder of trial files (*.json, see INTERFACES.md). Models:
      paper    the paper's network (one hidden layer of 30, 1 s segments, fixed object count)
      mincost  the training-free minimum-cost goal predictor (Dragan & Srinivasa), beta fitted
      default  a shared per-object scorer: any number of objects, any names
    \b
    Example:
      afford intent dataset --layouts 200 --trials 6 --seed 1 -o data/train
      afford intent dataset --layouts 50 --trials 6 --seed 2 -o data/test
      afford intent train data/train --model default -o model.json
      afford intent eval model.json data/test --json
    """


@intent_group.command("dataset")
@click.option("--layouts", type=click.IntRange(1, 100_000), default=100, show_default=True,
              help="Scene layouts (object positions drawn afresh for each).")
@click.option("--trials", type=click.IntRange(1, 1000), default=6, show_default=True,
              help="Reaches per layout; targets cycle through the objects.")
@click.option("--seed", type=int, default=0, show_default=True, help="Random seed.")
@click.option("--objects", "objects", default="3", show_default=True,
              help="Objects per layout: a count (3) or a range drawn per layout (3-5).")
@click.option("--operator", type=click.Choice(["default", "other", "broad"]), default="default",
              show_default=True, help="Operator model (see docs/intent.md).")
@click.option("--hard", type=click.FloatRange(0, 1), default=0.2, show_default=True,
              help="Fraction of layouts with one object nearly behind another.")
@click.option("--space", type=click.Choice(["default", "wide"]), default="default", show_default=True,
              help="Where objects go: the brief's 0.25-0.45 m, or wide (0.15-0.65 m, shelves).")
@click.option("-o", "--out", "out", required=True, type=click.Path(file_okay=False, path_type=Path),
              help="Folder to write trial_NNNNN.json files into.")
def dataset_command(layouts, trials, seed, objects, operator, hard, space, out) -> None:
    """Simulate reaches of the operator model and write them as a dataset."""
    from afford.intent.dataset import write_dataset
    from afford.intent.layouts import simulate_trials

    data = simulate_trials(layouts, trials, seed, _objects(objects), operator, hard, space)
    paths = write_dataset(out, data)
    click.echo(f"{len(paths)} trials -> {out}/")


@intent_group.command("train")
@click.argument("dataset", type=click.Path(path_type=Path))
@click.option("--model", "kind", type=click.Choice(["paper", "mincost", "default"]),
              default="default", show_default=True, help="Which classifier to train.")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the initial weights.")
@click.option("-o", "--out", "out", required=True, type=click.Path(dir_okay=False, path_type=Path),
              help="Model file to write (JSON).")
def train_command(dataset, kind, seed, out) -> None:
    """Train a classifier on DATASET and write it as a JSON model file."""
    from afford.intent.dataset import read_dataset
    from afford.intent.models import make_model, save_model

    refuse_input_as_output(out, [("dataset folder", dataset)])
    trials = read_dataset(dataset)
    progress = _progress()
    try:
        model = make_model(kind).fit(trials, seed=seed, progress=progress)
    except ValueError as e:
        raise InputError(f"{dataset}: cannot train: {e}") from None
    _done(progress)
    save_model(model, out)
    click.echo(f"{kind} model trained on {len(trials)} trials -> {out}")


def _run_eval(models, dataset):
    from afford.intent.dataset import read_dataset
    from afford.intent.evaluate import evaluate
    from afford.intent.models import load_model

    trials = read_dataset(dataset)
    progress = _progress()
    results = []
    for m in models:
        r = evaluate(load_model(m), trials, progress)
        r["model_file"] = str(m)
        results.append(r)
    _done(progress)
    return results


@intent_group.command("eval")
@click.argument("model")
@click.argument("dataset", type=click.Path(path_type=Path))
@click.option("--json", "as_json", is_flag=True, help="Print the metrics as one JSON object.")
@click.option("--plot", type=click.Path(dir_okay=False, path_type=Path),
              help="Also draw accuracy against time since onset (PNG).")
@click.option("--confusion", type=click.Path(dir_okay=False, path_type=Path),
              help="Also draw the confusion matrix (PNG).")
def eval_command(model, dataset, as_json, plot, confusion) -> None:
    """Evaluate MODEL (a model file, or `default`: the shipped one) on DATASET.

    Accuracy at 0.25, 0.5 and 1.0 s after the motion's onset (found from the data), overall
    accuracy, the confusion matrix and 95 % Wilson intervals (docs/intent.md).
    """
    for option, path in (("--plot", plot), ("--confusion", confusion)):
        if path is not None:
            refuse_input_as_output(path, [("model file", None if model == "default" else model),
                                          ("dataset folder", dataset)], option)
    r = _run_eval([model], dataset)[0]
    if plot or confusion:
        from afford.intent import plots
        if plot:
            plots.accuracy_curve([r], plot)
        if confusion:
            plots.confusion(r, confusion)
    if as_json:
        click.echo(json.dumps(r, indent=1))
        return
    at = r["accuracy_at"]
    ci = r["accuracy_at_ci"]
    click.echo(f"{r['model']} on {r['trials']} trials of {dataset}")
    for s in at:
        click.echo(f"  accuracy {s:>4} s after onset: {at[s]:.3f}  [{ci[s][0]:.3f}, {ci[s][1]:.3f}]")
    click.echo(f"  accuracy over the first 1.5 s: {r['accuracy']:.3f}")
    labels, mat = r["confusion"]["labels"], r["confusion"]["matrix"]
    w = max(6, max(len(n) for n in labels) + 1)
    click.echo("  confusion (rows true, columns predicted):")
    click.echo("  " + " " * w + "".join(f"{n:>{w}}" for n in labels))
    for n, row in zip(labels, mat):
        click.echo(f"  {n:>{w}}" + "".join(f"{v:>{w}}" for v in row))


@intent_group.command("plot")
@click.argument("dataset", type=click.Path(path_type=Path))
@click.argument("models", nargs=-1, required=True)
@click.option("-o", "--out", "out", required=True, type=click.Path(dir_okay=False, path_type=Path),
              help="PNG to write.")
@click.option("--title", default=None, help="Plot title.")
def plot_command(dataset, models, out, title) -> None:
    """Accuracy against time since onset of several MODELS on DATASET, on one plot."""
    from afford.intent import plots

    refuse_input_as_output(out, [("dataset folder", dataset)]
                           + [("model file", m) for m in models if m != "default"])
    results = _run_eval(models, dataset)
    plots.accuracy_curve(results, out, title=title)
    click.echo(f"{out}")
