"""`afford plot`: a simulate log as a picture (states, fixture distance, intentions, xyz)."""

from __future__ import annotations

from pathlib import Path

import click

from afford.untrusted import shown


@click.command("plot")
@click.argument("log", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--scene", "scene", type=click.Path(dir_okay=False, path_type=Path),
              help="The scene the log was made with, for the distance to the active fixture "
                   "(and the state colours by kind).")
@click.option("-o", "--out", "out", required=True, type=click.Path(dir_okay=False, path_type=Path),
              help="The picture to write: .png or .svg.")
def plot_command(log: Path, scene: Path | None, out: Path) -> None:
    """Plot a log from `afford simulate` without a browser.

    Panels: the supervisor state over time (coloured bands), the distance from the end
    effector to the active fixture's point (with --scene), the intention probabilities (a
    classifier's; the intended target for the geometric source), and the x, y and z of the
    operator reference, the constrained reference and the end effector.

    \b
    Exit codes: 0 done, 2 bad input (log, scene, options), 1 internal fault.
    \b
    Examples:
      afford simulate scenes/kitchen.yaml --operator scenes/recordings/kitchen_operator.csv -o log.csv
      afford plot log.csv --scene scenes/kitchen.yaml -o log.png
    """
    from afford.errors import DataError
    from afford.outputs import write_output_file
    from afford.viewer.log_track import read_log
    from afford.viz.log_plot import plot_log

    fmt = out.suffix.lower().lstrip(".")
    if fmt not in ("png", "svg"):
        raise click.BadParameter(f"{shown(out)}: the picture's format is its suffix; give a name ending in .png or .svg", param_hint="-o")
    track = read_log(log)
    world = None
    if scene is not None:
        from afford.runtime.load import load_spec
        from afford.viewer.world import World

        world = World(load_spec(scene))
        unknown = sorted(set(track.state) - set(world.states))
        if unknown:
            raise DataError(f"states {', '.join(unknown)} are not in {shown(scene)}; give the scene "
                            "the log was made with", file=str(log))
    data = plot_log(track, world, fmt)
    write_output_file(out, data, [log] + ([scene] if scene is not None else []))
    click.echo(f"wrote {shown(out)}" + ("" if world is not None else
               " (without the distance to the active fixture: give --scene, the scene of the log)"))
