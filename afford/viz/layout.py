"""Layered layout of the affordance graph: the robot on the left, objects by distance from it.

Objects form units (a plain object is one box; a stateful object is a framed stack of its
state boxes). A unit's layer is the fewest edges from the robot to any of its nodes; nodes
the robot cannot reach sit one layer before what they act on, and an object acted on by
another of its own layer moves one layer right (so that edges run left to right, like the
pot right of lid and scoop). Inside a layer, units are ordered by the mean height of their
neighbours (a few barycentre sweeps, ties in file order).
"""

from __future__ import annotations

from typing import Callable

import networkx as nx

from afford.viz.diagram import Diagram, Frame, finish
from afford.viz.escape import display_text
from afford.viz.geometry import Box, Line, make_box, measure
from afford.viz.labels import node_label
from afford.viz.route import Route, conflicts, crossings, route
from afford.viz.style import EDGE_PT, NAME_PT, OBJECT_COLOUR, ROBOT_COLOUR

STACK_GAP = 0.12  # [in] between the state boxes of one object
FRAME_PAD = 0.09  # [in] between a frame and its boxes
V_GAP = 0.32  # [in] between units of a layer
H_GAP = 0.8  # [in] between layers, beyond the widest edge label
SCALES = (1.0, 1.35, 1.8, 2.4)  # spacing tried in turn until no label overlaps
MAX_SEARCH = 100  # edges; beyond this the label search is skipped (it is quadratic in the edges)
MAX_PUSHES = 40  # passes that move acted-on objects right; cycles never settle, so stop


def place_and_route(build: Callable[[float], tuple[dict[str, Box], list[Frame]]],
                    edges: list[tuple[str, str, str]]) -> tuple[dict[str, Box], list[Frame], list[Route]]:
    """Lay out with growing spacing until labels overlap nothing and no curve crosses a label
    or a box; when no spacing achieves it, the one with the fewest such faults."""
    search = len(edges) <= MAX_SEARCH
    if not search:  # a large graph: one pass, widest spacing, no scoring (it is quadratic)
        boxes, frames = build(SCALES[-1])
        return boxes, frames, route(boxes, edges, search=False)
    best = None
    for scale in SCALES:
        boxes, frames = build(scale)
        routes = route(boxes, edges, search=search)
        score = 100 * conflicts(boxes, routes) + crossings(boxes, routes)
        if best is None or score < best[0]:
            best = (score, boxes, frames, routes)
        if score == 0:
            break
    assert best is not None  # the loop runs at least once
    return best[1], best[2], best[3]


def _roots(graph: nx.MultiDiGraph) -> list:
    robots = [n for n, a in graph.nodes(data=True) if a.get("kind") == "robot"]
    return robots or [n for n in graph.nodes if graph.in_degree(n) == 0] or list(graph.nodes)[:1]


def node_layers(graph: nx.MultiDiGraph) -> dict:
    """Node -> layer index (0 for the robot)."""
    layer: dict = {}
    for r in _roots(graph):
        for n, d in nx.single_source_shortest_path_length(graph, r).items():
            layer[n] = min(d, layer.get(n, d))
    changed = True
    while changed:  # place the unreachable next to what they touch
        changed = False
        for n in graph.nodes:
            if n in layer:
                continue
            succ = [layer[s] for s in graph.successors(n) if s in layer]
            pred = [layer[p] for p in graph.predecessors(n) if p in layer]
            if succ:
                layer[n] = max(1, min(succ) - 1)
            elif pred:
                layer[n] = max(pred) + 1
            else:
                continue
            changed = True
    last = max(layer.values(), default=0)
    for n in graph.nodes:
        layer.setdefault(n, last + 1)
    return layer


def _units(graph: nx.MultiDiGraph) -> dict[str, list]:
    """Unit key -> its nodes: one unit per object (all its states), one for each other node."""
    units: dict[str, list] = {}
    for n, a in graph.nodes(data=True):
        key = f"object:{a['object']}" if a.get("state") is not None and a.get("object") is not None else f"node:{n}"
        units.setdefault(key, []).append(n)
    return units


def graph_diagram(graph: nx.MultiDiGraph) -> Diagram:
    """The figure of an affordance graph."""
    node_ids = {n: str(n) for n in graph.nodes}
    base: dict[str, Box] = {}
    for n, a in graph.nodes(data=True):
        robot = a.get("kind") == "robot"
        line = Line(display_text(node_label(n, a)), NAME_PT + (0.5 if robot else 0.0), bold=robot)
        base[node_ids[n]] = make_box(node_ids[n], (line,), ROBOT_COLOUR if robot else OBJECT_COLOUR,
                                     border=1.1 if robot else 0.8, min_w=0.6)
    units = _units(graph)
    layer_of = node_layers(graph)
    unit_layer = {k: min(layer_of[n] for n in ns) for k, ns in units.items()}
    unit_of = {n: k for k, ns in units.items() for n in ns}
    for _ in range(min(len(units), MAX_PUSHES)):  # what an object acts on goes right of it, not below it
        pushed = False
        for u, v in graph.edges():
            ku, kv = unit_of[u], unit_of[v]
            if ku != kv and unit_layer[ku] == unit_layer[kv] and unit_layer[kv] > 0:
                unit_layer[kv] += 1
                pushed = True
        if not pushed:
            break
    n_layers = max(unit_layer.values(), default=0) + 1
    layers = [[k for k in units if unit_layer[k] == i] for i in range(n_layers)]
    layers = [ly for ly in layers if ly]
    nbrs: dict[str, set[str]] = {k: set() for k in units}
    for u, v in graph.edges():
        if unit_of[u] != unit_of[v]:
            nbrs[unit_of[u]].add(unit_of[v])
            nbrs[unit_of[v]].add(unit_of[u])
    framed = {k for k, ns in units.items() if k.startswith("object:")}
    size = {}
    for k, ns in units.items():
        w = max(base[node_ids[n]].w for n in ns)
        h = sum(base[node_ids[n]].h for n in ns) + STACK_GAP * (len(ns) - 1)
        pad = 2 * FRAME_PAD if k in framed else 0.0
        size[k] = (w + pad, h + pad)
    edges = [(node_ids[u], node_ids[v], display_text(str(a.get("label", k))))
             for u, v, k, a in graph.edges(keys=True, data=True)]
    label_w = max((measure(e[2], EDGE_PT)[0] for e in edges), default=0.0)

    def centres(order: list[list[str]], scale: float) -> dict[str, float]:
        ys = {}
        for ly in order:
            total = sum(size[k][1] for k in ly) + V_GAP * scale * (len(ly) - 1)
            y = total / 2
            for k in ly:
                ys[k] = y - size[k][1] / 2
                y -= size[k][1] + V_GAP * scale
        return ys

    order = [list(ly) for ly in layers]
    for sweep in range(4):  # barycentre ordering, alternating directions
        ys = centres(order, 1.0)
        idx = range(1, len(order)) if sweep % 2 == 0 else range(len(order) - 2, -1, -1)
        for i in idx:
            here = set(order[i])

            def key(k, here=here, ys=ys):
                near = [ys[m] for m in nbrs[k] if m not in here]
                return -(sum(near) / len(near)) if near else -ys[k]
            order[i] = sorted(order[i], key=key)

    def build(scale: float) -> tuple[dict[str, Box], list[Frame]]:
        ys = centres(order, scale)
        boxes, frames, x = {}, [], 0.0
        for ly in order:
            col_w = max(size[k][0] for k in ly)
            cx = x + col_w / 2
            for k in ly:
                w, h = size[k]
                top = ys[k] + h / 2 - (FRAME_PAD if k in framed else 0.0)
                for n in units[k]:
                    b = base[node_ids[n]]
                    boxes[b.id] = b.at(cx, top - b.h / 2)
                    top -= b.h + STACK_GAP
                if k in framed:
                    frames.append(Frame(cx - w / 2, ys[k] - h / 2, cx + w / 2, ys[k] + h / 2))
            x += col_w + (label_w + H_GAP) * scale
        return boxes, frames

    boxes, frames, routes = place_and_route(build, edges)
    ordered = [boxes[node_ids[n]] for n in graph.nodes]
    return finish(ordered, routes, frames)
