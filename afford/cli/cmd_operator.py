"""`afford operator`: a scripted operator recording for a task on any scene."""

from __future__ import annotations

from pathlib import Path

import click

from afford.untrusted.shown_name import shown


@click.command("operator")
@click.argument("scene", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--task", "task", required=True, metavar="STEPS",
              help="Steps separated by ';': 'VERB OBJECT' (a robot action: grasp lid, press "
                   "button, pull drawer; a held object's: cover pot, unlock lock) or 'release'.")
@click.option("-o", "--out", "out", required=True, type=click.Path(dir_okay=False, path_type=Path),
              help="The recording to write: an operator CSV t,x,y,z,gripper (base frame, metres).")
@click.option("--skeleton", is_flag=True,
              help="Write a skeleton CSV (camera frame, as `afford simulate --skeleton` reads) instead.")
@click.option("--seed", default=0, show_default=True, type=click.IntRange(0, 2**31 - 1),
              help="Seed of the operator's and the tracker's random draws.")
@click.option("--noise", type=click.Choice(["low", "kinect"]), default="low", show_default=True,
              help="Tracking: 'low' (2-3 mm noise, no outliers or dropouts) or 'kinect' (the "
                   "experiment's tracker: 3-10 mm, outliers, dropouts).")
@click.option("-q", "--quiet", is_flag=True, help="Print no summary.")
def operator_command(scene: Path, task: str, out: Path, skeleton: bool, seed: int, noise: str,
                     quiet: bool) -> None:
    """Write a plausible operator recording of TASK on SCENE, to try a scene in one line.

    The operator is the experiment's (closed-loop sub-movements corrected by watching the
    gripper, seen by a Kinect-like tracker), run against the scene's supervisor with its
    fixtures on, so each step starts where the last really ended. A step the scene does
    not allow, or one not done in 20 s, is an error that says what the supervisor waited for.

    \b
    Exit codes: 0 written, 2 bad input (scene, task), 1 internal fault.
    \b
    Examples:
      afford operator scenes/kitchen.yaml --task "grasp lid; cover pot; release" -o op.csv
      afford simulate scenes/kitchen.yaml --operator op.csv -o log.csv
      afford operator scenes/workshop.afford --task "grasp key; unlock lock; grasp key; lock lock; release" -o key.csv
    """
    from afford.runtime.supervisor import Supervisor
    from afford.sim.task_operator import record_task

    sup = Supervisor(scene)
    rec = record_task(sup, task, seed=seed, noise=noise)
    if skeleton:
        rec.write_skeleton(out, arm=sup.arm)
    else:
        rec.write(out)
    if not quiet:
        click.echo(f"{shown(out)}: {len(rec.rows)} samples, {rec.rows[-1][0]:.2f} s of task '{task}'")
        click.echo("states entered (closed loop):")
        for t, s in rec.entered:
            click.echo(f"  {t:7.2f} s  {s}")
        for t, obj, state, why in rec.object_states:
            click.echo(f"  {t:7.2f} s  {obj} -> {state} ({why})")
