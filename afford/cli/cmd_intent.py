"""`afford intent dataset | train | eval | plot`: datasets and intention classifiers."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import click

from afford.cli.common import SuggestingGroup
from afford.errors import InputError
from afford.untrusted import refuse_input_as_output
from afford.untrusted.shown_name import shown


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


@click.group("intent", cls=SuggestingGroup)
def intent_group() -> None:
    """Make datasets, train and evaluate intention classifiers.

    \b
    A dataset is a folder of trial files (*.json, see INTERFACES.md). Models:
      paper    the paper's network (one hidden layer of 30, 1 s segments, fixed object count)
      mincost  the minimum-cost goal predictor (Dragan & Srinivasa): training-free (name it
               `mincost` in eval and simulate --intent), or beta fitted by `train`
      learned  mincost plus what the dataset's operators teach (where they stop, how they
               curve, how fast), shrunk towards mincost by cross-validation over the
               operators (meta.operator), sessions or layouts (`default`: the shipped one)
      default  issue 13's shared per-object network: any number of objects, any names
    \b
    Example:
      afford intent dataset --layouts 200 --trials 6 --seed 1 -o data/train
      afford intent dataset --layouts 50 --trials 6 --seed 2 -o data/test
      afford intent train data/train -o model.json
      afford intent eval model.json data/test --json
      afford intent eval default data/test --against mincost
      afford intent import recordings/ --objects objects.csv -o data/lab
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
              help="Folder to write trial_NNNNN.json files into (replaced as a whole).")
def dataset_command(layouts, trials, seed, objects, operator, hard, space, out) -> None:
    """Simulate reaches of the operator model and write them as a dataset."""
    from afford.intent.dataset import write_dataset
    from afford.intent.layouts import simulate_trials

    data = simulate_trials(layouts, trials, seed, _objects(objects), operator, hard, space)
    paths = write_dataset(out, data)
    click.echo(f"{len(paths)} trials -> {shown(out)}/")


@intent_group.command("train")
@click.argument("dataset", type=click.Path(path_type=Path))
@click.option("--model", "kind", type=click.Choice(["learned", "paper", "mincost", "default"]),
              default="learned", show_default=True, help="Which classifier to train.")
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
        raise InputError(f"{shown(dataset)}: cannot train: {e}") from None
    _done(progress)
    save_model(model, out)
    click.echo(f"{kind} model trained on {len(trials)} trials -> {shown(out)}")


def _fractions(value: str) -> tuple[float, ...]:
    try:
        out = tuple(float(p) for p in value.split(",") if p.strip())
    except ValueError:
        raise click.BadParameter("comma-separated fractions of the reach, e.g. 0.1,0.25,0.5",
                                 param_hint="--fractions") from None
    if not out or len(out) > 20 or any(not 0 < f <= 1 for f in out):
        raise click.BadParameter("1-20 fractions, each in (0, 1]", param_hint="--fractions")
    return out


def _run_eval(models, dataset, fractions=None, online=None):
    """Per-trial scores of each model on DATASET (the onsets found once for all); `online`
    (learn, every): the trials in session order, and the first model predicts while a model of
    kind `learn` learns from each trial after it (afford.intent.online); the others as they are."""
    from afford.intent.dataset import read_dataset
    from afford.intent.evaluate import FRACTIONS, score_trials
    from afford.intent.models import load_model
    from afford.intent.online import Prequential, session_order
    from afford.intent.onset import trial_onset

    trials = read_dataset(dataset)
    loaded = [load_model(m) for m in models]  # every model file checked before any work
    if online is not None:
        trials = session_order(trials)
        loaded = [Prequential(loaded[0], *online), *loaded[1:]]
    progress = _progress()
    onsets = [trial_onset(tr.t, tr.x) for tr in trials]
    try:
        scores = [score_trials(m, trials, fractions or FRACTIONS, progress, onsets) for m in loaded]
    except InputError as e:
        raise InputError(f"{shown(dataset)}: {e}") from None
    _done(progress)
    return scores, loaded


def _summary(score, model_name):
    from afford.intent.evaluate import summarise

    r = summarise(score)
    r["model_file"] = str(model_name)
    return r


@intent_group.command("eval")
@click.argument("model")
@click.argument("dataset", type=click.Path(path_type=Path))
@click.option("--fractions", default="0.1,0.25,0.5,0.75", show_default=True,
              help="Fractions of the reach (by time and by path length) to report accuracy at.")
@click.option("--against", "against", metavar="MODEL",
              help="A second model scored on the same trials: a paired comparison (exact McNemar).")
@click.option("--json", "as_json", is_flag=True, help="Print the metrics as one JSON object.")
@click.option("--plot", type=click.Path(dir_okay=False, path_type=Path),
              help="Also draw accuracy against time since onset (PNG).")
@click.option("--confusion", type=click.Path(dir_okay=False, path_type=Path),
              help="Also draw the confusion matrix (PNG).")
@click.option("--online", is_flag=True,
              help="Prequential: the trials in session order, each predicted before it is learned from "
                   "(MODEL predicts until a model of kind --learn is first trained on the trials before).")
@click.option("--learn", type=click.Choice(["learned", "paper", "mincost", "default"]), default="learned",
              show_default=True, help="With --online: the kind of model learnt from the session's trials.")
@click.option("--every", type=click.IntRange(1, 100_000), default=10, show_default=True,
              help="With --online: retrain after this many trials. (--against's model is scored as it is.)")
def eval_command(model, dataset, fractions, against, as_json, plot, confusion, online, learn, every) -> None:
    """Evaluate MODEL on DATASET: a model file, `default` (the shipped model) or `mincost`
    (training-free).

    Accuracy at 0.25, 0.5 and 1.0 s after the motion's onset (found from the data) and at
    fractions of the reach by time and by path length, overall accuracy, the confusion
    matrix and 95 % Wilson intervals; how many trials are too short for each horizon and
    how each onset was found (cut trials: estimated from the speed profile, or unknown).
    With --against, the paired comparison of the two models trial by trial (docs/intent.md).
    With --online, each trial is scored before it is learned from (session order).
    """
    for option, path in (("--plot", plot), ("--confusion", confusion)):
        if path is not None:
            refuse_input_as_output(path, [("model file", None if model == "default" else model),
                                          ("dataset folder", dataset)], option)
    from afford.intent.paired import compare

    fr = _fractions(fractions)
    scores, used = _run_eval([model] + ([against] if against else []), dataset, fr, (learn, every) if online else None)
    r = _summary(scores[0], model)
    if online:
        r["online"] = {"learn": learn, "every": every, "retrained": used[0].retrained, "not_trainable": used[0].refused}
    if against:
        r["against"] = _summary(scores[1], against)
        r["paired"] = compare(scores[0], scores[1])
    if plot or confusion:
        from afford.intent import plots
        if plot:
            plots.accuracy_curve([r] + ([r["against"]] if against else []), plot)
        if confusion:
            plots.confusion(r, confusion)
    if as_json:
        click.echo(json.dumps(r, indent=1))
        return
    _print_result(r, dataset)
    if online:
        o = r["online"]
        click.echo(f"  online: {learn} retrained {o['retrained']} time(s) every {every} trials"
                   + (f", {o['not_trainable']} time(s) not trainable yet (too few trials or groups)"
                      if o["not_trainable"] else ""))
    if against:
        click.echo("")
        _print_result(r["against"], dataset)
        click.echo("")
        _print_paired(r["paired"], model, against)


def _print_result(r, dataset) -> None:
    n = r["trials"]
    click.echo(f"{shown(r['model'])} ({shown(r['model_file'])}) on {n} trials of {shown(dataset)}")
    on = r["onset"]
    click.echo(f"  onset: {on['detected']} detected after the first sample, {on['first_sample']} at "
               f"the first sample from rest, {on['estimated']} cut while moving (onset estimated "
               f"from the speed profile), {on['unknown']} cut while moving (onset unknown: first "
               f"sample used), {on['none']} without motion; end of motion not found in "
               f"{r['end_not_found']}")
    at, ci, short, early, none = (r["accuracy_at"], r["accuracy_at_ci"], r["short_trials"],
                                  r["before_first_sample"], r["no_prediction"])
    for s in at:
        note = []
        if short[s]:
            note.append(f"{short[s]} trials end before it (scored at their last sample)")
        if early["seconds"][s]:
            note.append(f"{early['seconds'][s]} before their first sample")
        if none["seconds"][s]:
            note.append(_no_prediction(none["seconds"][s]))
        click.echo(f"  accuracy {s:>4} s after onset: {at[s]:.3f}  [{ci[s][0]:.3f}, {ci[s][1]:.3f}]"
                   + (f"  ({'; '.join(note)})" if note else ""))
    for kind, what in (("time", "of the reach's time"), ("path", "of its path length")):
        acc, aci = r["accuracy_at_fraction"][kind], r["accuracy_at_fraction_ci"][kind]
        for f in acc:
            e, u = early[kind][f], none[kind][f]
            note = ([f"{e} before their first sample"] if e else []) + ([_no_prediction(u)] if u else [])
            click.echo(f"  accuracy at {100 * float(f):>4.0f} % {what}: {acc[f]:.3f}  "
                       f"[{aci[f][0]:.3f}, {aci[f][1]:.3f}]" + (f"  ({'; '.join(note)})" if note else ""))
    click.echo(f"  (rounding: {r['rounding']})")
    click.echo(f"  accuracy over the first 1.5 s: {r['accuracy']:.3f}")
    labels, mat, undecided = (r["confusion"]["labels"], r["confusion"]["matrix"],
                              r["confusion"]["no_prediction"])
    w = max(6, max(len(n) for n in labels) + 1)
    click.echo("  confusion (rows true, columns predicted; none: no prediction, counted wrong):")
    click.echo("  " + " " * w + "".join(f"{n:>{w}}" for n in labels) + f"{'none':>{w}}")
    for n, row, u in zip(labels, mat, undecided):
        click.echo(f"  {n:>{w}}" + "".join(f"{v:>{w}}" for v in row) + f"{u:>{w}}")


def _no_prediction(count: int) -> str:
    return f"{count} without a prediction (the model could not tell; counted wrong)"


def _print_paired(p, a, b) -> None:
    click.echo(f"paired, A = {a}, B = {b}, {p['trials']} trials ({p['test']}):")
    click.echo("  horizon            A-B    95 % CI           A only  B only  p")
    for kind, unit in (("seconds", " s"), ("time", " of time"), ("path", " of path")):
        for h, c in p[kind].items():
            name = f"{h}{unit}" if kind == "seconds" else f"{100 * float(h):.0f} %{unit}"
            click.echo(f"  {name:<17} {c['diff']:+.3f}  [{c['diff_ci'][0]:+.3f}, {c['diff_ci'][1]:+.3f}]"
                       f"  {c['a_only']:>6}  {c['b_only']:>6}  {c['p']:.3g}")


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
    results = [_summary(sc, m) for sc, m in zip(_run_eval(models, dataset)[0], models)]
    plots.accuracy_curve(results, out, title=title)
    click.echo(shown(out))


@intent_group.command("import")
@click.argument("sources", nargs=-1, required=True, type=click.Path(path_type=Path))
@click.option("--objects", "object_table", required=True, type=click.Path(dir_okay=False, path_type=Path),
              help="Object table CSV: name,x,y,z[,trial] (trial: a trial file's stem; empty: every trial).")
@click.option("--time", "time_col", default="t", show_default=True, help="Time column.")
@click.option("--position", "position", default="x,y,z", show_default=True,
              help="The three position columns, comma-separated.")
@click.option("--target", "target_col", default="target", show_default=True,
              help="Column holding the trial's target object (one name per trial).")
@click.option("--units", type=click.Choice(["m", "cm", "mm"]), default="m", show_default=True,
              help="Units of the trials' positions (and of the object table, unless --object-units).")
@click.option("--time-units", type=click.Choice(["s", "ms"]), default="s", show_default=True,
              help="Units of the time column.")
@click.option("--object-units", type=click.Choice(["m", "cm", "mm"]), default=None,
              help="Units of the object table's positions [default: --units].")
@click.option("-o", "--out", "out", required=True, type=click.Path(file_okay=False, path_type=Path),
              help="Dataset folder to write trial_NNNNN.json files into (replaced as a whole).")
def import_command(sources, object_table, time_col, position, target_col, units, time_units,
                   object_units, out) -> None:
    """Import recordings: one CSV per trial (SOURCES: files or folders of *.csv) -> a dataset.

    \b
    Each trial CSV has a header with a time column, three position columns (the hand, in the
    robot base frame) and a target column naming the object reached for; the object table
    places the objects, for every trial or per trial. Then evaluate on it:
      afford intent import lab/trials --objects lab/objects.csv --units mm -o data/lab
      afford intent eval default data/lab --against mincost

    The dataset folder is written afresh and swapped in whole: trials of an earlier import
    there are replaced, not kept.
    """
    from afford.intent.dataset import write_dataset
    from afford.intent.trial_import import ImportSpec, import_trials

    cols = tuple(c.strip() for c in position.split(","))
    if len(cols) != 3 or not all(cols):
        raise click.BadParameter("three column names, e.g. x,y,z", param_hint="--position")
    spec = ImportSpec(time_col, (cols[0], cols[1], cols[2]), target_col, units, time_units, object_units)
    refuse_input_as_output(out, [("object table", object_table)]
                           + [("trial folder" if s.is_dir() else "trial file", s) for s in sources])
    res = import_trials(list(sources), object_table, spec)
    write_dataset(out, res.trials)
    click.echo(f"{len(res.trials)} trials -> {shown(out)}/"
               + (f" ({res.skipped_rows} rows without a position skipped)" if res.skipped_rows else ""))
