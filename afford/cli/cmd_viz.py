"""`afford viz graph export` and `afford viz fsm export`: the graph or the supervisor, as data or a figure."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import click

from afford.viz import FSM_FORMATS, GRAPH_FORMATS, TEXT_FORMATS

SUFFIXES = {
    ".dot": "dot", ".gv": "dot", ".graphml": "graphml", ".json": "json",
    ".mmd": "mermaid", ".mermaid": "mermaid", ".svg": "svg", ".png": "png",
}


def _resolve_format(fmt: str | None, out: str, valid: tuple[str, ...]) -> str:
    """The format given, or the one the output file's suffix names; a usage error otherwise."""
    listing = ", ".join(valid)
    if fmt is None:
        if out == "-":
            raise click.UsageError(f"writing to stdout needs --format (one of: {listing})")
        fmt = SUFFIXES.get(Path(out).suffix.lower())
        if fmt is None:
            raise click.UsageError(
                f"cannot tell the format from {out!r}; give --format (one of: {listing})")
    fmt = fmt.lower()
    if fmt not in valid:
        raise click.BadParameter(f"{fmt!r} is not one of: {listing}", param_hint="'--format'")
    return fmt


def _write(data: bytes, out: str, fmt: str, text_formats: tuple[str, ...]) -> None:
    if out == "-":
        if fmt not in text_formats and sys.stdout.isatty():
            raise click.UsageError(f"{fmt} is binary: write it to a file with -o FILE, not to a terminal")
        stream: Any = getattr(sys.stdout, "buffer", sys.stdout)
        stream.write(data)
        stream.flush()
        return
    try:
        Path(out).write_bytes(data)
    except OSError as e:
        raise click.FileError(out, hint=e.strerror or str(e)) from None
    click.echo(out, err=True)


def _options(valid: tuple[str, ...]):
    def wrap(f):
        f = click.option("-o", "--output", "out", required=True, metavar="FILE",
                         help="Output file, or - for stdout.")(f)
        f = click.option("--format", "-f", "fmt", metavar="FMT", default=None,
                         help=f"One of: {', '.join(valid)}. Default: from the suffix of -o.")(f)
        f = click.argument("scene", type=click.Path(exists=True, dir_okay=False))(f)
        return f
    return wrap


@click.group("viz")
def viz_group() -> None:
    """Export the affordance graph or the supervisor FSM as a picture or as data.

    \b
    Examples:
      afford viz graph export scenes/kitchen.yaml -o graph.svg
      afford viz fsm export scenes/kitchen.yaml --format png -o fsm.png
      afford viz fsm export scenes/kitchen.yaml --format mermaid -o -
    """


@viz_group.group("graph")
def graph_group() -> None:
    """The affordance graph: robot and objects, one edge per affordance."""


@viz_group.group("fsm")
def fsm_group() -> None:
    """The supervisor state machine compiled from the graph."""


@graph_group.command("export")
@_options(GRAPH_FORMATS)
def graph_export(scene: str, fmt: str | None, out: str) -> None:
    """Write the affordance graph of SCENE: dot, graphml, json (node-link), mermaid, svg or png.

    Pictures are drawn with matplotlib (no Graphviz needed): the robot on the left, objects in
    layers by their distance from it, the states of a stateful object framed together.
    """
    import afford
    from afford.viz import export_graph

    fmt = _resolve_format(fmt, out, GRAPH_FORMATS)
    graph = afford.build_graph(afford.load_scene(scene))
    _write(export_graph(graph, fmt), out, fmt, TEXT_FORMATS)


@fsm_group.command("export")
@_options(FSM_FORMATS)
def fsm_export(scene: str, fmt: str | None, out: str) -> None:
    """Write the supervisor of SCENE: dot, graphml, json (supervisor.json), mermaid, svg or png.

    Pictures show one column per state kind (FREE_MOTION, ACTION(X), FREE_MOTION(X),
    INTERACTION(X, Y)), each state's constraint under its name, the initial state marked.
    """
    import afford
    from afford.viz import export_fsm

    fmt = _resolve_format(fmt, out, FSM_FORMATS)
    scene_model = afford.load_scene(scene)
    spec = afford.compile_supervisor(afford.build_graph(scene_model), scene_model)
    _write(export_fsm(spec.to_dict() if hasattr(spec, "to_dict") else spec, fmt), out, fmt, TEXT_FORMATS)
