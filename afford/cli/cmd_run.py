"""`afford run`: the live 100 Hz loop from an operator input to a robot (afford/live/)."""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

import click

from afford.cli.ros_options import ros_options
from afford.untrusted.shown_name import shown as shown_name
from afford.untrusted.shown_name import terminal_safe

if TYPE_CHECKING:
    from afford.live.ros_topics import RosTopics

EXIT_ROBOT_LOST = 1


@click.command("run")
@click.argument("scene", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--input", "source", required=True, metavar="SRC",
              help="The operator: udp://HOST:PORT (JSON datagrams, docs/live.md; e.g. udp://127.0.0.1:5005, "
                   "port 0 for any free one), replay:FILE.csv "
                   "(an operator or skeleton recording in real time), viewer[:PORT] (a draggable hand "
                   "in the browser) or spacemouse (needs pyspacemouse).")
@click.option("--key", "key", type=click.Path(dir_okay=False, path_type=Path), default=None, metavar="FILE",
              help="UDP input: take only datagrams signed with the key in FILE (HMAC-SHA256; "
                   "`afford send --key FILE` signs).")
@click.option("--allow-remote", "allow_remote", is_flag=True,
              help="UDP input: listen on an address beyond this machine's loopback (e.g. 0.0.0.0): "
                   "whoever reaches the port drives the arm, so give --key too.")
@click.option("--robot", "robot", default="sim", show_default=True, metavar="DST",
              help="sim (the kinematic arm of `simulate`), mujoco (the scene's robot and objects "
                   "in MuJoCo, grasps by contact: docs/physics.md; SCENE must be a scene file) or "
                   "rosbridge://HOST:PORT (the scene's robot through rosbridge: on its own messages where its data file names them, "
                   "any other arm on ROS's controller topics, options below).")
@click.option("--view", is_flag=True, help="Show the arm, the hand and the fixture in the browser (viser).")
@click.option("--dry-run", "dry_run", is_flag=True,
              help="Run everything (state, input, supervisor, log) but send nothing to the robot.")
@click.option("--arm", type=click.Choice(["left", "right"]), help="The arm to drive; default the scene's.")
@click.option("--intent", "intent", default="geometric", show_default=True, metavar="SOURCE",
              help="Intention source: geometric, classifier, or a model file.")
@click.option("--no-fixture", "no_fixture", is_flag=True, help="Pass the operator's reference through.")
@click.option("--law", type=click.Choice(["paper", "rim"]), default="paper", show_default=True,
              help="Funnel law.")
@click.option("--offset", nargs=3, type=float, default=None, metavar="X Y Z",
              help="Skeleton inputs: torso frame -> robot base offset [m] (default 0.35 0 0).")
@click.option("--seconds", type=click.FloatRange(min=0.01), default=None,
              help="End after this long [s] (default: until the input ends or Ctrl-C).")
@click.option("--stale-after", "stale_after", type=click.FloatRange(min=0.02, max=5.0), default=0.25,
              show_default=True, help="Hold the arm when the newest sample is older than this [s].")
@click.option("--state-timeout", "state_timeout", type=click.FloatRange(min=0.02, max=5.0), default=0.25,
              show_default=True, help="Stop sending when the robot's joint state is older than this [s].")
@click.option("--speed-ratio", "speed_ratio", type=click.FloatRange(0.0, 1.0, min_open=True), default=0.3,
              show_default=True, help="rosbridge, a robot on its own messages: its joint speed ratio.")
@click.option("--command-timeout", "command_timeout", type=click.FloatRange(min=0.02, max=2.0), default=0.2,
              show_default=True, help="rosbridge, a robot on its own messages: it stops following after this long without a command [s].")
@ros_options
@click.option("--track-latency", "track_latency", type=click.FloatRange(min=0.05, max=2.0), default=0.25,
              show_default=True, help="How far [s] the measured arm may lag its commands before the "
                                      "session ends as robot lost (docs/live.md).")
@click.option("-o", "--log", "log", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="The session log (default afford-live-YYYYmmdd-HHMMSS.csv here).")
@click.option("--realtime/--no-realtime", default=True, show_default=True,
              help="Ask for SCHED_FIFO scheduling (or a lower niceness) for the loop where allowed.")
@click.option("-q", "--quiet", is_flag=True, help="No live status line (notices and the summary stay).")
@click.option("--reaches", "reaches_dir", type=click.Path(file_okay=False, path_type=Path), metavar="DIR",
              help="At the end, write the reaches the supervisor confirmed (a grasp, an interaction "
                   "done) as an intention dataset folder, labelled for free.")
@click.pass_context
def run_command(ctx: click.Context, scene: Path, source: str, key: Path | None, allow_remote: bool, robot: str,
                view: bool, dry_run: bool,
                arm: str | None, intent: str, no_fixture: bool, law: str,
                offset: tuple[float, float, float] | None, seconds: float | None, stale_after: float,
                state_timeout: float, speed_ratio: float, command_timeout: float, ros_topics: RosTopics | None,
                track_latency: float, log: Path | None,
                realtime: bool, quiet: bool, reaches_dir: Path | None) -> None:
    """Drive a robot live from an operator input at 100 Hz, through SCENE's supervisor.

    Each 10 ms tick (absolute deadlines: no drift) takes the input's newest sample, steps
    the supervisor (intention, events, fixture, IK, limit check) and sends the joint
    command. A stale input holds the arm; a lost robot state or connection stops sending;
    Ctrl-C or SIGTERM ends with the arm holding. The session log has simulate's columns
    plus the loop's (docs/live.md) and is flushed every 0.1 s.

    \b
    Exit codes: 0 done, 2 bad input (scene, options, input, robot unreachable), 1 the robot
    was lost during the session (or an internal fault).
    \b
    Examples:
      afford run scenes/kitchen.yaml --input viewer --robot sim --view
      afford run scenes/kitchen.yaml --input udp://127.0.0.1:5005 --robot rosbridge://baxter:9090
      afford run scenes/kitchen.yaml --input udp://0.0.0.0:5005 --allow-remote --key afford.key
      afford run scenes/kitchen.yaml --input replay:scenes/recordings/kitchen_operator.csv --dry-run
    """
    from afford.cli.common import intent_source
    from afford.cli.live_endpoints import check_input, check_robot, open_input, open_robot
    from afford.errors import InputError
    from afford.ik import ArmIK
    from afford.ik.spec_arm import arm_model_of
    from afford.live.live_loop import run_live
    from afford.live.realtime import make_realtime
    from afford.runtime.load import load_spec
    from afford.runtime.supervisor import Supervisor
    from afford.runtime.tracking import DEFAULT_MAPPING, BaseMapping
    from afford.spec.supervisor_spec import parse_spec
    from afford.untrusted import refuse_input_as_output

    if log is None:
        log = Path(time.strftime("afford-live-%Y%m%d-%H%M%S.csv"))
    reaches = None
    if reaches_dir is not None:
        from afford.sim.confirmed_reaches import ConfirmedReaches

        refuse_input_as_output(reaches_dir, [("scene", scene), ("log", log), ("key", key)])
        reaches = ConfirmedReaches()
    refuse_input_as_output(log, [("scene", scene),
                                 ("recording", source[len("replay:"):] if source.startswith("replay:") else None),
                                 ("model", None if intent in ("geometric", "classifier") else intent),
                                 ("key", key)])
    check_input(source, key, allow_remote)
    check_robot(robot, ros_topics)
    spec = parse_spec(load_spec(scene), str(scene))
    model = arm_model_of(spec, arm)
    arm = model.arm or spec.arm
    try:
        mapping = BaseMapping(offset) if offset is not None else DEFAULT_MAPPING
    except ValueError as e:
        raise InputError(f"--offset: {e}") from None
    intention = intent_source(intent)
    ik = ArmIK(robot=model)
    sched = make_realtime() if realtime else "ordinary scheduling (--no-realtime)"
    link = open_robot(robot, arm, ik.q_neutral, send=not dry_run, speed_ratio=speed_ratio,
                      command_timeout=command_timeout, scene=scene, model=ik.model, topics=ros_topics)
    closers = [link.close]
    try:
        state = link.read_state()
        if state is None:
            raise InputError(f"--robot {robot}: no joint state; check that the robot is on and publishes its joint states")
        out = [f"{n} = {v:.3f}" for n, v, lo, hi in zip(ik.joint_names, state.q, ik.lower, ik.upper)
               if not lo - 1e-6 <= v <= hi + 1e-6]
        if out:
            raise InputError(f"--robot {robot}: the arm is outside its joint limits ({', '.join(out)}); "
                             "move it inside them before starting")
        sup = Supervisor(spec, arm=arm, ik=ik, intent=intention, fixtures=not no_fixture, law=law,
                         q0=state.q)
        if hasattr(link, "attach"):  # the mujoco robot: measured object poses to the supervisor
            link.attach(sup)
        inp = open_input(source, arm=arm, mapping=mapping, start=sup.ee, supervisor=sup, scene=scene,
                         key=key, allow_remote=allow_remote, stale_after=stale_after)
        closers.append(inp.close)
        warning = getattr(inp, "warning", "")  # a UDP input open to the network
        if warning:
            click.echo(f"warning: {terminal_safe(warning)}", err=True)
        on_tick = None
        shown = getattr(inp, "viewer", None)  # the viewer input's page shows the run too
        if view or shown is not None:
            if shown is None:
                from afford.viewer.live import LiveView

                shown = LiveView(sup, scene=scene)  # compiled artefacts carry no shapes: none drawn
                closers.append(shown.close)
            on_tick = shown.publish
            click.echo(f"view: {shown.url}" + (f" ({shown.notice})" if shown.notice else ""), err=True)
        click.echo(f"afford run: {shown_name(sup.spec.scene)}, {arm + ' arm, ' if arm else ''}{inp.description} -> {link.description}"
                   + (" (dry run: nothing is sent)" if dry_run else "")
                   + f" at {1 / sup.dt:.0f} Hz ({sched}); log {shown_name(log)}; Ctrl-C stops (the arm holds)", err=True)
        tty = sys.stderr.isatty()
        status = None if quiet else (
            (lambda m: click.echo("\r" + m[:160].ljust(160), nl=False, err=True)) if tty
            else (lambda m: click.echo(m, err=True)))
        every = 1.0 if tty else 5.0

        def notice(m: str) -> None:
            click.echo(("\n" if tty and status else "") + m, err=True)

        if reaches is not None:
            on_tick = reaches.following(sup, on_tick)
        result = run_live(sup, inp, link, dry_run=dry_run, seconds=seconds, stale_after=stale_after,
                          state_timeout=state_timeout, track_latency=track_latency, log=log, report=notice, status=status,
                          status_every=every, on_tick=on_tick)
        closers.remove(link.close)  # run_live closed it, holding
        if tty and status:
            click.echo("", err=True)
    finally:
        for close in reversed(closers):
            close()
    click.echo(terminal_safe(result.summary()))  # the live loop names its scene and log
    if reaches is not None and reaches_dir is not None:
        click.echo(f"reaches: {reaches.write(reaches_dir)} -> {shown_name(reaches_dir)}")
    if result.robot_lost:
        ctx.exit(EXIT_ROBOT_LOST)

