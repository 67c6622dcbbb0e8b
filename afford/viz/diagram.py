"""A laid-out figure: boxes, routed edges, frames and a legend, in inches from the lower left."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from afford.viz.geometry import Box, measure
from afford.viz.route import Route
from afford.viz.style import EDGE_PT

MARGIN = 0.25  # [in] around everything
LEGEND_H = 0.35  # [in] the legend's row, above the figure
START = 0.42  # [in] room left of the initial state for its marker
SWATCH = (0.22, 0.14)  # [in] a legend swatch


@dataclass(frozen=True, slots=True)
class Frame:
    """A light frame around a group of boxes (the states of one object)."""

    x0: float
    y0: float
    x1: float
    y1: float


@dataclass(frozen=True, slots=True)
class Diagram:
    """Everything `afford.viz.draw.render` draws; width and height [in]."""

    boxes: tuple[Box, ...]
    routes: tuple[Route, ...]
    frames: tuple[Frame, ...]
    legend: tuple[tuple[str, str], ...]  # (colour, text)
    initial: str | None
    width: float
    height: float


def legend_width(legend: tuple[tuple[str, str], ...]) -> float:
    """Width [in] of the legend row."""
    return sum(SWATCH[0] + 0.08 + measure(text, EDGE_PT)[0] + 0.25 for _, text in legend)


def finish(boxes: list[Box], routes: list[Route], frames: list[Frame],
           legend: tuple[tuple[str, str], ...] = (), initial: str | None = None) -> Diagram:
    """Shift the laid-out parts so that all of them sit inside the figure with a margin."""
    rects = [b.rect for b in boxes] + [r.label_rect for r in routes] + [(f.x0, f.y0, f.x1, f.y1) for f in frames]
    pts = [r.points() for r in routes]
    if initial is not None:
        b = next(b for b in boxes if b.id == initial)
        rects.append((b.rect[0] - START, b.y - 0.1, b.rect[0], b.y + 0.1))
    xs = [x for r in rects for x in (r[0], r[2])] + [float(p[:, 0].min()) for p in pts] + [float(p[:, 0].max()) for p in pts]
    ys = [y for r in rects for y in (r[1], r[3])] + [float(p[:, 1].min()) for p in pts] + [float(p[:, 1].max()) for p in pts]
    if not xs:
        xs, ys = [0.0, 1.0], [0.0, 0.5]
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    dx, dy = MARGIN - x0, MARGIN - y0
    width = max(x1 - x0, legend_width(legend)) + 2 * MARGIN
    height = (y1 - y0) + 2 * MARGIN + (LEGEND_H if legend else 0.0)
    if legend and legend_width(legend) > x1 - x0:
        dx += (legend_width(legend) - (x1 - x0)) / 2  # centre the drawing under a wider legend

    def move(p):
        return (p[0] + dx, p[1] + dy)

    boxes = [b.at(b.x + dx, b.y + dy) for b in boxes]
    routes = [replace(r, p0=move(r.p0), c=move(r.c), p2=move(r.p2), label_xy=move(r.label_xy)) for r in routes]
    frames = [Frame(f.x0 + dx, f.y0 + dy, f.x1 + dx, f.y1 + dy) for f in frames]
    return Diagram(tuple(boxes), tuple(routes), tuple(frames), tuple(legend), initial,
                   float(np.round(width, 6)), float(np.round(height, 6)))
