"""Column layout of the supervisor: one column per state kind, one band of rows per object.

FREE_MOTION stands alone on the left; ACTION(X), FREE_MOTION(X) and INTERACTION(X, Y)
follow in columns, and everything about one object X shares a horizontal band, so that
an object's grasp, release and interactions read left to right.
"""

from __future__ import annotations

from afford.viz.diagram import Diagram, finish
from afford.viz.escape import display_text
from afford.viz.geometry import BAR_END, Box, Line, make_box, measure
from afford.viz.labels import KIND_ORDER, constraint_text, transition_label
from afford.viz.layout import place_and_route
from afford.viz.style import EDGE_PT, KIND_COLOURS, KIND_LEGEND, NAME_PT, OBJECT_COLOUR, SMALL_PT

ROW_GAP = 0.3  # [in] between rows
BAND_GAP = 0.18  # [in] extra between the bands of two objects
H_GAP = 0.7  # [in] between columns, beyond the widest edge label


def _column(state: dict) -> int:
    kind = state.get("kind")
    return KIND_ORDER.index(kind) if kind in KIND_ORDER else len(KIND_ORDER)


def _band_of(state: dict) -> str | None:
    """The object a state is about: the target approached, or the object held."""
    kind = state.get("kind")
    if kind == "action":
        return state.get("target")
    if kind in ("holding", "interaction"):
        return state.get("object")
    return None


def _place_band(columns: list[list[str]], top: float, row: float, h: float, ys: dict, hs: dict) -> float:
    """Place one object's states below `top` [in]; return the band's lowest edge [in].

    ACTION(X) rows first; FREE_MOTION(X) is a bar from the first action row down to a lane
    half a row under the last one, where its release edge runs beneath the actions; the
    interactions are stacked level with that bar.
    """
    actions, holding, inter = columns[1], columns[2], columns[3]
    y0 = top - h / 2  # centre of the first row
    for i, name in enumerate(actions):
        ys[name] = y0 - i * row
    lane = y0 - (max(len(actions), 1) - 0.5) * row
    lowest = y0 - (max(len(actions), 1) - 1) * row - h / 2
    if len(holding) == 1:
        bar_top, bar_bottom = top, lane - BAR_END
        need = (len(inter) - 1) * row + h
        bar_bottom = min(bar_bottom, bar_top - need)
        ys[holding[0]], hs[holding[0]] = (bar_top + bar_bottom) / 2, bar_top - bar_bottom
        centre, lowest = ys[holding[0]], min(lowest, bar_bottom)
    else:
        for i, name in enumerate(holding):
            ys[name] = y0 - i * row
        centre = y0 - (max(len(holding), len(actions), 1) - 1) * row / 2
    for i, name in enumerate(inter):
        ys[name] = centre + ((len(inter) - 1) / 2 - i) * row
        lowest = min(lowest, ys[name] - h / 2)
    for i, name in enumerate(columns[4]):
        ys[name] = y0 - i * row
        lowest = min(lowest, ys[name] - h / 2)
    return lowest


def fsm_diagram(spec: dict) -> Diagram:
    """The figure of a supervisor spec (the dict of supervisor.json)."""
    states = list(spec.get("states", []))
    initial = spec.get("initial")
    base: dict[str, Box] = {}
    for s in states:
        name = str(s["name"])
        lines = [Line(display_text(name), NAME_PT, bold=True)]
        extra = constraint_text(s.get("constraint"))
        if extra:
            lines.append(Line(display_text(extra), SMALL_PT, colour="#404040"))
        base[name] = make_box(name, tuple(lines), KIND_COLOURS.get(s.get("kind"), OBJECT_COLOUR),
                              border=1.6 if s["name"] == initial else 0.8, min_w=0.8)
    n_cols = len(KIND_ORDER) + 1
    bands: dict[str | None, list[list[str]]] = {}
    loose: dict[int, list[str]] = {}  # states of no object, per column (FREE_MOTION)
    for s in states:
        band, col = _band_of(s), _column(s)
        if band is None:
            loose.setdefault(col, []).append(str(s["name"]))
        else:
            bands.setdefault(str(band), [[] for _ in range(n_cols)])[col].append(str(s["name"]))
    pitch = max((b.h for b in base.values()), default=0.3) + ROW_GAP
    edges = [(str(t["source"]), str(t["dest"]), display_text(transition_label(t)))
             for t in spec.get("transitions", [])]
    label_w = max((measure(e[2], EDGE_PT)[0] for e in edges), default=0.0)
    used = sorted({_column(s) for s in states})
    col_w = {c: max(base[str(s["name"])].w for s in states if _column(s) == c) for c in used}

    h_max = max((b.h for b in base.values()), default=0.3)

    def build(scale: float):
        ys: dict[str, float]
        hs: dict[str, float]
        row, ys, hs, top = pitch * scale, {}, {}, 0.0
        for columns in bands.values():
            top = _place_band(columns, top, row, h_max, ys, hs) - (BAND_GAP * scale + h_max / 2)
        bottom = top + BAND_GAP * scale + h_max / 2
        free = [m for c, ms in loose.items() for m in ms]
        if len(free) == 1 and bands:  # the lone FREE_MOTION: a bar as tall as all bands
            ys[free[0]], hs[free[0]] = (h_max / 2 + bottom) / 2, h_max / 2 - bottom
        else:
            for members in loose.values():
                for i, name in enumerate(members):
                    ys[name] = (h_max / 2 + bottom) / 2 + ((len(members) - 1) / 2 - i) * row
        xs, x = {}, 0.0
        for c in used:
            xs[c] = x + col_w[c] / 2
            x += col_w[c] + (label_w + H_GAP) * scale
        boxes = {}
        for s in states:
            name = str(s["name"])
            boxes[name] = base[name].at(xs[_column(s)], ys[name], hs.get(name))
        return boxes, []

    boxes, _, routes = place_and_route(build, edges)
    kinds = {s.get("kind") for s in states}
    legend = tuple((KIND_COLOURS[k], KIND_LEGEND[k]) for k in KIND_ORDER if k in kinds)
    start = str(initial) if initial is not None and str(initial) in boxes else None
    return finish([boxes[str(s["name"])] for s in states], routes, [], legend, start)
