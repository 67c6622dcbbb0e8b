"""Exports of the affordance graph and of the supervisor, as data or as a figure.

>>> data = export_graph(graph, "dot")        # doctest: +SKIP
>>> png = export_fsm(spec, "png")            # doctest: +SKIP

Text formats: `dot` (Graphviz), `graphml`, `json`, `mermaid`; pictures: `svg`, `png`
laid out and drawn by Graphviz (bundled with pygraphviz, a dependency). Every export is
deterministic: the same input gives the same bytes (for pictures: with the same pygraphviz).
"""

from __future__ import annotations

from typing import Any

import networkx as nx

from afford.errors import InputError
from afford.viz import formats

GRAPH_FORMATS = ("dot", "graphml", "json", "mermaid", "svg", "png")
FSM_FORMATS = ("dot", "graphml", "json", "mermaid", "svg", "png")
TEXT_FORMATS = ("dot", "graphml", "json", "mermaid", "svg")

__all__ = ["FSM_FORMATS", "GRAPH_FORMATS", "LAYOUTS", "MAX_DRAWN", "TEXT_FORMATS", "export_fsm", "export_graph"]


class FormatError(InputError):
    """An export format afford does not write."""


# Beyond a few hundred boxes and arrows nobody can read a figure, and dot's layout time grows
# faster than the graph. Text formats have no such bound.
MAX_DRAWN = 600  # boxes + arrows of one svg/png figure; raise with --max-drawn N


def _check_drawable(boxes: int, arrows: int, max_drawn: int) -> None:
    if boxes + arrows > max_drawn:
        raise InputError(
            f"the figure would have {boxes} boxes and {arrows} arrows, more than {max_drawn} in all; "
            "a larger figure is unreadable and takes minutes to draw: export dot, graphml, json or "
            f"mermaid instead, or raise the bound with --max-drawn N (default {MAX_DRAWN})")


def _check_format(fmt: str, valid: tuple[str, ...]) -> str:
    fmt = str(fmt).lower()
    if fmt not in valid:
        raise FormatError(f"unknown format {fmt!r}; valid formats: {', '.join(valid)}")
    return fmt


# Every layout is Graphviz's dot now that pygraphviz brings it: "auto" and "builtin" (once
# afford's own drawing, used without Graphviz) are kept so that scripts naming them still run.
LAYOUTS = ("auto", "dot", "builtin")


def _picture(dot: bytes, fmt: str, layout: str) -> bytes:
    """The picture of a DOT text, laid out by Graphviz's dot."""
    if layout not in LAYOUTS:
        raise InputError(f"unknown layout {layout!r}; one of {', '.join(LAYOUTS)}")
    from afford.viz.graphviz_render import dot_render

    return dot_render(dot, fmt)


def export_graph(graph: nx.MultiDiGraph, fmt: str, layout: str = "auto", max_drawn: int = MAX_DRAWN) -> bytes:
    """The affordance graph in format `fmt` (one of GRAPH_FORMATS) as bytes.

    A figure (svg, png) of more than `max_drawn` boxes and arrows is an InputError.
    """
    fmt = _check_format(fmt, GRAPH_FORMATS)
    if fmt in ("svg", "png"):
        _check_drawable(graph.number_of_nodes(), graph.number_of_edges(), max_drawn)
        return _picture(formats.graph_dot(graph), fmt, layout)
    return {"dot": formats.graph_dot, "graphml": formats.graph_graphml, "json": formats.graph_json,
            "mermaid": formats.graph_mermaid}[fmt](graph)


def check_spec(spec: Any) -> dict:
    """The spec if it has the shape of supervisor.json (as far as drawing needs); InputError otherwise."""
    if hasattr(spec, "to_dict"):
        spec = spec.to_dict()
    if not isinstance(spec, dict):
        raise InputError(f"a supervisor spec is a dict, not {type(spec).__name__}")
    names = set()
    for i, s in enumerate(spec.get("states", [])):
        if not isinstance(s, dict) or "name" not in s:
            raise InputError(f"supervisor state {i} has no name")
        if str(s["name"]) in names:
            raise InputError(f"supervisor state {s['name']!r} is defined twice")
        names.add(str(s["name"]))
    for i, t in enumerate(spec.get("transitions", [])):
        for end in ("source", "dest"):
            if not isinstance(t, dict) or str(t.get(end)) not in names:
                raise InputError(f"supervisor transition {i}: {end} is not a state")
    if spec.get("initial") is not None and str(spec["initial"]) not in names:
        raise InputError(f"supervisor initial state {spec['initial']!r} is not a state")
    return spec


def export_fsm(spec: dict, fmt: str, layout: str = "auto", max_drawn: int = MAX_DRAWN,
               length_unit: str = "m") -> bytes:
    """The supervisor (the dict of supervisor.json, or an object with `to_dict()`) in format `fmt`.

    Lengths in the states' labels are in `length_unit` (the scene's: m, cm or mm).

    A figure (svg, png) of more than `max_drawn` states and transitions is an InputError.
    """
    fmt = _check_format(fmt, FSM_FORMATS)
    spec = check_spec(spec)
    if fmt in ("svg", "png"):
        _check_drawable(len(spec.get("states", [])), len(spec.get("transitions", [])), max_drawn)
        return _picture(formats.fsm_dot(spec, legend=True, length_unit=length_unit), fmt, layout)
    if fmt == "dot":
        return formats.fsm_dot(spec, length_unit=length_unit)
    if fmt == "mermaid":
        return formats.fsm_mermaid(spec, length_unit=length_unit)
    return {"graphml": formats.fsm_graphml, "json": formats.fsm_json}[fmt](spec)
