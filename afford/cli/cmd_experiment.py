"""`afford experiment`: the paper's experiment (section V) end to end on the simulated operator."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from afford.untrusted.shown_name import shown


@click.command("experiment")
@click.option("--trials", type=click.IntRange(2, 1000), default=None,
              help="Paired trials per condition (default 30; 6 with --quick).")
@click.option("--seed", type=int, default=0, show_default=True,
              help="Seed of every random draw: the same seed gives the same numbers.")
@click.option("--quick", is_flag=True,
              help="A short run (under a minute): 6 trials, 2 folds, no noise sweep.")
@click.option("--robot", default=None, metavar="NAME",
              help="Run it on the bundled kitchen of another robot (scenes/kitchen_NAME.yaml: panda, ur5, "
                   "xarm7, kinova, z1, so101); default the paper's scenes/kitchen.yaml.")
@click.option("--scene", "scene_file", default=None, type=click.Path(dir_okay=False, path_type=Path),
              help="Run it on this scene instead (it needs a lid to grasp: ACTION(lid)).")
@click.option("-o", "--out", "out", required=True, type=click.Path(file_okay=False, path_type=Path),
              help="Folder for report.md, summary.json and the figures.")
def experiment_command(trials, seed, quick, robot, scene_file, out) -> None:
    """Reproduce the paper's experiment on scenes/kitchen.yaml (or another arm's kitchen) with a simulated operator.

    \b
    1. intention: 45 reaches (3 objects x 3 positions x 5) cut into 1 s segments; the
       paper's network and the default model, by cross-validation (Fig. 4);
    2. the relations graph and its state machine (Figs. 5, 6);
    3. picking the lid with and without the fixture, the same operator in closed loop
       (Figs. 7-9), a wrong-goal and a leave-the-funnel condition, and a sweep of the
       tracking noise (not with --quick);
    4. DIR/summary.json and DIR/report.md (each result beside the paper's, with a paired
       t-test, a Wilcoxon signed-rank test, effect sizes and intervals).
    \b
    The operator model and every parameter's source: docs/experiment.md.
    Examples:
      afford experiment --quick -o out/experiment
      afford experiment --robot panda --quick -o out/experiment_panda
    """
    from afford.data import kitchen_scene
    from afford.sim.experiment.trials import run_experiment
    from afford.untrusted import refuse_input_as_output

    if robot is not None and scene_file is not None:
        raise click.UsageError("give --robot or --scene, not both")
    scene = scene_file if scene_file is not None else kitchen_scene(robot)
    refuse_input_as_output(out, [("scene", scene), ("scene's folder", scene.parent)])
    report = run_experiment(out, trials=trials, seed=seed, quick=quick, progress=sys.stderr.isatty(), scene=scene)
    click.echo(f"report: {shown(report)}")
    click.echo(f"summary: {shown(report.parent / 'summary.json')}")
