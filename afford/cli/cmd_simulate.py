"""`afford simulate`: replay an operator recording through supervisor, fixtures and IK."""

from __future__ import annotations

from pathlib import Path

import click

from afford.cli.common import intent_source, max_edges_option
from afford.untrusted.shown_name import shown

BAD_ROWS_PRINTED = 20


@click.command("simulate")
@click.argument("scene", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--operator", "operator", type=click.Path(dir_okay=False, path_type=Path),
              help="Operator CSV t,x,y,z,gripper: the hand in the robot base frame [m].")
@click.option("--skeleton", "skeleton", type=click.Path(dir_okay=False, path_type=Path),
              help="Skeleton CSV (camera frame): t, ls_*, rs_*, neck_*, torso_*, lhand_*, rhand_* "
                   "[, gripper]; the torso frame is estimated first.")
@click.option("--no-fixture", "no_fixture", is_flag=True,
              help="Run the state machine but pass the operator's reference through.")
@click.option("--arm", type=click.Choice(["left", "right"]),
              help="The arm to drive (and, with --skeleton, the hand to follow); default the scene's.")
@click.option("--offset", nargs=3, type=float, default=None, metavar="X Y Z",
              help="With --skeleton: torso frame -> robot base offset [m] (default 0.35 0 0).")
@click.option("--law", type=click.Choice(["paper", "rim"]), default="paper", show_default=True,
              help="Funnel law: the paper's (eq. 3) or the variant continuous at the rim.")
@click.option("--intent", "intent", default="geometric", show_default=True, metavar="SOURCE",
              help="Intention source: 'geometric' (inside an allowed target's funnel and heading "
                   "in), 'classifier' (the shipped model), 'mincost' (training-free), or a model file "
                   "from `afford intent train`.")
@click.option("--states", "states", type=click.Path(dir_okay=False, path_type=Path),
              help="Observed object states, CSV t,object,state: from time t the object is seen in "
                   "that state (object recognition); e.g. 0,lock,open.")
@click.option("--events", "events", type=click.Path(dir_okay=False, path_type=Path),
              help="Write every event (applied, refused, diagnosed, object state changes) as JSON "
                   "lines: t, state, trigger, target, reason, applied.")
@click.option("-o", "--out", "out", required=True, type=click.Path(dir_okay=False, path_type=Path),
              help="The log CSV to write (one row per 10 ms tick).")
@click.option("--max-duration", "max_duration", type=click.FloatRange(min=0.01), default=3600.0,
              show_default=True, metavar="SECONDS",
              help="Longest recording replayed [s]; a longer one is refused (each second is 100 "
                   "ticks and ~20 kB of log).")
@click.option("--physics", is_flag=True,
              help="Replay in MuJoCo: the commands drive the arm, grasps hold by contact only, and "
                   "the measured object poses feed the supervisor and the log (docs/physics.md). "
                   "SCENE must be a scene file with the objects' shapes.")
@click.option("--reaches", "reaches_dir", type=click.Path(file_okay=False, path_type=Path), metavar="DIR",
              help="Write the reaches the supervisor confirmed (a grasp, an interaction done) as an "
                   "intention dataset folder, labelled for free, for `afford intent train`/`eval`.")
@click.option("-q", "--quiet", is_flag=True, help="Print no summary.")
@max_edges_option
def simulate_command(scene: Path, operator: Path | None, skeleton: Path | None, no_fixture: bool,
                     arm: str | None, offset: tuple[float, float, float] | None, law: str,
                     intent: str, states: Path | None, events: Path | None, out: Path,
                     max_duration: float, physics: bool, reaches_dir: Path | None, quiet: bool,
                     max_edges: int) -> None:
    """Replay a recording of the operator on SCENE with the scene's arm, kinematic, at 100 Hz.

    SCENE is a scene file (.yaml, .afford) or compiled artefacts (supervisor.json, or the
    generated supervisor.py). Each tick: intention (geometric default: inside an allowed
    target's funnel and heading in), supervisor events, the state's fixture, one QP IK
    step; the log has one row per tick (docs/runtime.md). Rows of the recording that are
    malformed, non-finite or out of order are reported with their line numbers and
    skipped; where samples are missing for more than 0.1 s the robot holds. A recording
    longer than --max-duration, or with a pause of more than 600 s, is refused. The log
    replaces an earlier one at -o only when the replay has finished; -o may not name the
    scene, the recording or the model.

    \b
    Exit codes: 0 done, 2 bad input (scene, recording, options), 1 internal fault.
    \b
    Examples:
      afford simulate scenes/kitchen.yaml --operator scenes/recordings/kitchen_operator.csv -o log.csv
      afford simulate scenes/kitchen.yaml --skeleton scenes/recordings/kitchen_skeleton.csv -o log.csv
      afford simulate generated/kitchen/supervisor.json --operator rec.csv --no-fixture -o log.csv
      afford simulate scenes/workshop.afford --operator op.csv --events events.jsonl -o log.csv
      afford simulate scenes/kitchen_physics.yaml --operator rec.csv --physics -o log.csv
    """
    from afford.errors import InputError
    from afford.runtime.load import load_spec
    from afford.runtime.tracking import DEFAULT_MAPPING, BaseMapping
    from afford.sim.operator_csv import read_operator, read_skeleton
    from afford.sim.replay import simulate
    from afford.spec.supervisor_spec import parse_spec
    from afford.untrusted import refuse_input_as_output

    if (operator is None) == (skeleton is None):
        raise click.UsageError("give exactly one of --operator FILE.csv or --skeleton FILE.csv")
    if offset is not None and skeleton is None:
        raise click.UsageError("--offset applies to --skeleton only")
    refuse_input_as_output(out, [("scene", scene), ("recording", operator or skeleton),
                                 ("model", None if intent in ("geometric", "classifier") else intent)])
    spec = load_spec(scene, max_edges)
    parse_spec(spec, str(scene))  # every field checked, errors named by the file
    arm = arm or str(spec.get("arm", "left"))
    if operator is not None:
        rec = read_operator(operator)
    else:
        try:
            mapping = BaseMapping(offset) if offset is not None else DEFAULT_MAPPING
        except ValueError as e:
            raise InputError(f"--offset: {e}") from None
        assert skeleton is not None  # exactly one of the two, checked above
        rec = read_skeleton(skeleton, arm=arm, mapping=mapping)
    for line, msg in rec.bad[:BAD_ROWS_PRINTED]:
        click.echo(f"{shown(rec.source)}:{line}: skipped: {msg}", err=True)
    if len(rec.bad) > BAD_ROWS_PRINTED:
        click.echo(f"{shown(rec.source)}: ... and {len(rec.bad) - BAD_ROWS_PRINTED} more bad rows", err=True)
    source = intent_source(intent)
    observed: list[tuple[float, str, str]] | tuple[()] = ()
    if states is not None:
        from afford.sim.observed_states import read_observed_states

        observed = read_observed_states(states)
    world = None
    if physics:
        from afford.physics.from_scene import physics_for

        world = physics_for(scene, arm)
    reaches = None
    if reaches_dir is not None:
        from afford.sim.confirmed_reaches import ConfirmedReaches

        refuse_input_as_output(reaches_dir, [("scene", scene), ("recording", operator or skeleton), ("log", out)])
        reaches = ConfirmedReaches()
    result = simulate(spec, rec, fixtures=not no_fixture, arm=arm, log=out, law=law,
                      intent=source, progress=True, max_duration=max_duration, observed=observed,
                      events_log=events, physics=world, reaches=reaches)
    if not quiet:
        click.echo(result.summary())
    if reaches is not None and reaches_dir is not None:
        click.echo(f"reaches: {reaches.write(reaches_dir)} -> {shown(reaches_dir)}")
