"""`afford viz graph export` and `afford viz fsm export`: the graph or the supervisor, as data or a figure."""

from __future__ import annotations

import contextlib
import sys
from pathlib import Path
from typing import Any

import click

from afford.cli.common import SuggestingGroup, max_edges_option
from afford.errors import InputError
from afford.untrusted.shown_name import shown
from afford.viz import FSM_FORMATS, GRAPH_FORMATS, LAYOUTS, MAX_DRAWN, TEXT_FORMATS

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


def _write(data: bytes, out: str, fmt: str, text_formats: tuple[str, ...], scene: str) -> None:
    from afford.outputs import write_output_file

    if out == "-":
        if fmt not in text_formats and sys.stdout.isatty():
            raise click.UsageError(f"{fmt} is binary: write it to a file with -o FILE, not to a terminal")
        stream: Any = getattr(sys.stdout, "buffer", sys.stdout)
        stream.write(data)
        stream.flush()
        return
    write_output_file(out, data, [scene])
    click.echo(out, err=True)


@contextlib.contextmanager
def _about(scene: str):
    """An InputError of the export names the scene it is about: FILE: what is wrong."""
    try:
        yield
    except InputError as err:
        raise InputError(f"{shown(scene)}: {err}") from None


def _refuse(out: str, scene: str) -> None:
    """Before the work: an empty -o, or -o naming the scene, is refused."""
    from afford.outputs import refuse_empty, refuse_inputs

    refuse_empty(out)
    if out != "-":
        refuse_inputs(out, [scene])


def _options(valid: tuple[str, ...]):
    def wrap(f):
        f = click.option("-o", "--output", "out", required=True, metavar="FILE",
                         help="Output file, or - for stdout.")(f)
        f = click.option("--format", "-f", "fmt", metavar="FMT", default=None,
                         help=f"One of: {', '.join(valid)}. Default: from the suffix of -o.")(f)
        f = click.option("--layout", type=click.Choice(LAYOUTS), default="auto", show_default=True,
                         help="Kept for old scripts: every picture is laid out by Graphviz's dot "
                              "(bundled with afford's pygraphviz), whichever is given.")(f)
        f = click.argument("scene", type=click.Path(exists=True, dir_okay=False))(f)
        f = click.option("--max-drawn", type=click.IntRange(min=0), default=MAX_DRAWN, show_default=True, metavar="N",
                         help="Refuse to draw an svg or png of more than N boxes and arrows.")(f)
        return max_edges_option(f)
    return wrap


@click.group("viz", cls=SuggestingGroup)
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
def graph_export(scene: str, fmt: str | None, out: str, layout: str, max_edges: int, max_drawn: int) -> None:
    """Write the affordance graph of SCENE: dot, graphml, json (node-link), mermaid, svg or png.

    Pictures are laid out by Graphviz's dot (readable at ten objects and more; SVG with a
    <title> per node and edge): the robot on the left, objects in ranks by their distance from
    it, a stateful object's states framed together.
    """
    import afford
    from afford.viz import export_graph

    _refuse(out, scene)
    fmt = _resolve_format(fmt, out, GRAPH_FORMATS)
    graph = afford.build_graph(afford.load_scene(scene, max_edges), max_edges)
    with _about(scene):
        data = export_graph(graph, fmt, layout=layout, max_drawn=max_drawn)
    _write(data, out, fmt, TEXT_FORMATS, scene)


@fsm_group.command("export")
@_options(FSM_FORMATS)
def fsm_export(scene: str, fmt: str | None, out: str, layout: str, max_edges: int, max_drawn: int) -> None:
    """Write the supervisor of SCENE: dot, graphml, json (supervisor.json), mermaid, svg or png.

    Pictures are laid out by Graphviz's dot, left to right as a run goes (FREE_MOTION,
    ACTION(X), FREE_MOTION(X), INTERACTION(X, Y)), each state coloured by its kind (a legend
    says which) with its constraint under its name (lengths in the scene's units; also what a
    state-changing action makes its object become), the initial state marked.
    """
    import afford
    from afford.viz import export_fsm

    _refuse(out, scene)
    fmt = _resolve_format(fmt, out, FSM_FORMATS)
    scene_model = afford.load_scene(scene, max_edges)
    spec = afford.compile_supervisor(afford.build_graph(scene_model, max_edges), scene_model)
    with _about(scene):
        data = export_fsm(spec.to_dict() if hasattr(spec, "to_dict") else spec, fmt, layout=layout, max_drawn=max_drawn,
                          length_unit=scene_model.length_unit)
    _write(data, out, fmt, TEXT_FORMATS, scene)
