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
@click.option("--physics", is_flag=True,
              help="Pick the lid and put it on the pot in MuJoCo (scenes/kitchen_physics.yaml): real grasps, "
                   "success judged from the lid's measured pose; with and without the fixture (docs/physics.md).")
@click.option("--scene", "scene", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="With --physics: a physics-ready scene with the lid and its place on the pot "
                   "(default scenes/kitchen_physics.yaml; scenes/kitchen_physics_panda.yaml for a Panda).")
@click.option("-j", "--jobs", type=click.IntRange(1, 64), default=1, show_default=True,
              help="With --physics: trials run in this many processes (the results do not depend on it).")
@click.option("-o", "--out", "out", required=True, type=click.Path(file_okay=False, path_type=Path),
              help="Folder for report.md, summary.json and the figures.")
def experiment_command(trials, seed, quick, physics, scene, jobs, out) -> None:
    """Reproduce the paper's experiment on scenes/kitchen.yaml with a simulated operator.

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
    Example:
      afford experiment --quick -o out/experiment
      afford experiment --physics --trials 10 -j 2 -o out/physics
      afford experiment --physics --scene scenes/kitchen_physics_panda.yaml -j 2 -o out/panda
    """
    from afford.data import kitchen_scene
    from afford.sim.experiment.physics_experiment import physics_scene, run_physics_experiment
    from afford.sim.experiment.trials import run_experiment
    from afford.untrusted import refuse_input_as_output

    if (jobs != 1 or scene is not None) and not physics:
        raise click.UsageError("-j/--jobs and --scene apply to --physics only")
    scene = scene or (physics_scene() if physics else kitchen_scene())
    refuse_input_as_output(out, [("scene", scene), ("scene's folder", scene.parent)])
    if physics:
        report = run_physics_experiment(out, trials=trials, seed=seed, quick=quick, jobs=jobs,
                                        progress=sys.stderr.isatty(), scene=scene)
    else:
        report = run_experiment(out, trials=trials, seed=seed, quick=quick, progress=sys.stderr.isatty())
    click.echo(f"report: {shown(report)}")
    click.echo(f"summary: {shown(report.parent / 'summary.json')}")
