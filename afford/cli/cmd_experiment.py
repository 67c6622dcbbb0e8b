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
                   "xarm7, kinova, z1, so101; with --physics scenes/kitchen_physics_NAME.yaml: panda); default "
                   "the paper's scenes/kitchen.yaml (with --physics kitchen_physics.yaml).")
@click.option("--scene", "scene_file", default=None, type=click.Path(dir_okay=False, path_type=Path),
              help="Run it on this scene instead (it needs a lid to grasp: ACTION(lid); with --physics, its "
                   "shape and its place on the pot too).")
@click.option("--physics", is_flag=True,
              help="Pick the lid and put it on the pot in MuJoCo: real grasps, success judged from the lid's "
                   "measured pose; with and without the fixture (docs/physics.md).")
@click.option("-j", "--jobs", type=click.IntRange(1, 64), default=1, show_default=True,
              help="With --physics: trials run in this many processes (the results do not depend on it).")
@click.option("-o", "--out", "out", required=True, type=click.Path(file_okay=False, path_type=Path),
              help="Folder for report.md, summary.json and the figures.")
def experiment_command(trials, seed, quick, robot, scene_file, physics, jobs, out) -> None:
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
    With --physics: only the picking, now in MuJoCo, and on to the pot: the lid is picked
    from above, carried over the pot, lowered and let go; success when the settled lid is
    upright on the pot's top; with and without the fixture, -j processes.
    \b
    The operator model and every parameter's source: docs/experiment.md.
    Examples:
      afford experiment --quick -o out/experiment
      afford experiment --robot panda --quick -o out/experiment_panda
      afford experiment --physics --trials 10 -j 2 -o out/physics
      afford experiment --physics --robot panda -j 2 -o out/physics_panda
    """
    from afford.data import kitchen_scene
    from afford.sim.experiment.physics_experiment import physics_scene, run_physics_experiment
    from afford.sim.experiment.trials import run_experiment
    from afford.untrusted import refuse_input_as_output

    if robot is not None and scene_file is not None:
        raise click.UsageError("give --robot or --scene, not both")
    if jobs != 1 and not physics:
        raise click.UsageError("-j/--jobs applies to --physics only")
    if scene_file is not None:
        scene = scene_file
    else:
        scene = physics_scene(robot) if physics else kitchen_scene(robot)
    refuse_input_as_output(out, [("scene", scene), ("scene's folder", scene.parent)])
    if physics:
        report = run_physics_experiment(out, trials=trials, seed=seed, quick=quick, jobs=jobs,
                                        progress=sys.stderr.isatty(), scene=scene)
    else:
        report = run_experiment(out, trials=trials, seed=seed, quick=quick, progress=sys.stderr.isatty(),
                                scene=scene)
    click.echo(f"report: {shown(report)}")
    click.echo(f"summary: {shown(report.parent / 'summary.json')}")
