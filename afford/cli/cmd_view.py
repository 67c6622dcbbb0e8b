"""`afford view`: the 3D browser viewer of a scene, a simulate log's replay, or an export."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import click

from afford.untrusted.shown_name import shown


@click.command("view")
@click.argument("scene", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--log", "log", type=click.Path(dir_okay=False, path_type=Path),
              help="A log from `afford simulate` to replay (timeline slider, play, speed).")
@click.option("--port", type=click.IntRange(1, 65535), default=None,
              help="The port on the loopback address; refused if taken. Default 8080, or the next free "
                   "one if that is taken.")
@click.option("--export", "export", type=click.Path(dir_okay=False, path_type=Path),
              help="Write the replay to FILE.html (a page that opens in any browser, with the "
                   "panel: state machine, intention, object states, events, a timeline) or "
                   "FILE.viser (viser's recording; the state and intention as a scene label) and exit.")
@click.option("--fps", type=click.FloatRange(1, 60), default=20.0, show_default=True,
              help="With --export: frames per second recorded.")
@click.option("--time", "start", type=float, default=None, metavar="T",
              help="Open the replay at time T [s] (default its start).")
@click.option("--play", is_flag=True, help="Start playing at once.")
@click.option("--no-robot", "no_robot", is_flag=True, help="Do not draw the robot's meshes.")
def view_command(scene: Path, log: Path | None, port: int | None, export: Path | None, fps: float,
                 start: float | None, play: bool, no_robot: bool) -> None:
    """Show SCENE in the browser: the robot, the objects, every fixture, and with --log a replay.

    Open the printed address in a browser. The panel draws the supervisor's state machine
    with the current state lit, the intention probabilities, the objects with their run-time
    states, and the last events with their reasons.
    A log of `afford simulate --physics` (obj.NAME.x .. .qw columns) shows each object
    where, and as turned as, MuJoCo measured it, and its fixtures with it.
    Ctrl-C stops the viewer. SCENE is a scene file (.yaml, .afford).

    \b
    Exit codes: 0 done, 2 bad input (scene, log, options), 1 internal fault.
    \b
    Examples:
      afford simulate scenes/kitchen.yaml --operator scenes/recordings/kitchen_operator.csv -o log.csv
      afford view scenes/kitchen.yaml --log log.csv
      afford view scenes/kitchen.yaml --log log.csv --export kitchen.html
    """
    import time

    from afford.runtime.load import load_spec
    from afford.viewer.app import Replay, Viewer, scene_shapes
    from afford.viewer.log_track import read_log
    from afford.viewer.world import Frame, World

    spec = load_spec(scene)
    world = World(spec)
    shapes, base = scene_shapes(scene)
    track = read_log(log) if log is not None else None
    if track is not None:
        unknown = sorted(set(track.state) - set(world.states))
        if unknown:
            raise click.BadParameter(f"{shown(str(log))}: states {', '.join(unknown)} are not in {shown(scene)}; "
                                     "give the scene the log was made with", param_hint="--log")
    if export is not None and track is None:
        raise click.UsageError("--export records a replay: give --log LOG.csv too")
    # an export prints only what it wrote: viser's banner and "Server stopped" go nowhere
    quiet = (lambda: contextlib.redirect_stdout(io.StringIO())) if export is not None else contextlib.nullcontext
    with quiet():
        viewer = Viewer(world, f"{world.spec.scene}" + (f" · {log.name}" if log else ""), shapes,
                        base, world.spec.arm, not no_robot, port=8080 if port is None else port,
                        exact_port=port is not None)
    try:
        if track is None:
            from afford.ik.kinematics import Kinematics

            model = viewer.arm_model
            q = model.home
            p = {n: v[:3, 3] for n, v in world.nominal.items()}
            tool = Kinematics(model).fk(q)[0]
            viewer.show(Frame(0.0, world.spec.initial, tool, tool, tool, q, objects=p))
        if track is not None:
            from afford.sim.logged_poses import read_logged_poses

            frames = world.frames(track, read_logged_poses(track.source))  # measured poses, from a physics log
        else:
            frames = []
        if export is not None:
            from afford.viewer.export import export_replay

            n = export_replay(viewer, frames, export, fps)
            click.echo(f"wrote {shown(export)} ({n / 1e6:.1f} MB, {len(frames)} ticks at {fps:g} fps)")
            return
        if frames:
            replay = Replay(viewer, frames)
            if start is not None:
                replay.seek(start)
            replay.play.value = play  # type: ignore[misc]  # viser's handles take values
            replay.start()
        click.echo(f"viewer at {viewer.url} (Ctrl-C stops it)", err=False)
        while True:
            time.sleep(3600)
    finally:
        with quiet():
            viewer.stop()
