"""Curved edges with their labels, placed so that labels overlap neither boxes nor each other.

Each edge is a quadratic curve from box centre to box centre (the `arc3` curve of
matplotlib), cut at the boxes' borders; its label sits on the curve. Edges between the same
two boxes form a group that bends apart (back-and-forth edges fall on opposite sides).
A greedy search then tries, per group, a few extra bends and, per edge, a few label
positions along the curve, and keeps the cheapest: a label on a box or on another label
costs most, a curve through a box or under a label less, a departure from the plain
choice a little.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afford.viz.geometry import Box, Point, bezier, clip_to_boxes, control_point, inside, measure, overlaps
from afford.viz.style import EDGE_PT

LABEL_PAD = 0.035  # [in] white margin around an edge label
ARROW_GAP = 0.03  # [in] between an arrow tip and the box it points at

_DELTAS = (0.0, 0.12, -0.12, 0.25, -0.25, 0.4, -0.4)
_TS = (0.5, 0.4, 0.6, 0.3, 0.7, 0.22, 0.78)
_SAMPLES = np.linspace(0.0, 1.0, 24)
_HARD = 100.0  # a label on a box or on a label


@dataclass(frozen=True, slots=True)
class Route:
    """One drawn edge: its visible curve (start, control, end [in]) and its label's place."""

    source: str
    target: str
    label: str
    p0: Point
    c: Point
    p2: Point
    label_xy: Point
    label_wh: tuple[float, float]

    @property
    def label_rect(self) -> tuple[float, float, float, float]:
        (x, y), (w, h) = self.label_xy, self.label_wh
        return (x - w / 2, y - h / 2, x + w / 2, y + h / 2)

    def points(self, n: int = 24) -> np.ndarray:
        return bezier(self.p0, self.c, self.p2, np.linspace(0.0, 1.0, n))


@dataclass
class _Placed:
    labels: list
    curves: list  # point arrays of placed curves

    def label_array(self) -> np.ndarray:
        return np.array(self.labels, dtype=float).reshape(-1, 4)


def _groups(edges: list[tuple[str, str, str]]) -> list[list[int]]:
    """Indices of edges joining the same two boxes, in order of first appearance."""
    order: dict[frozenset, list[int]] = {}
    for i, (u, v, _) in enumerate(edges):
        order.setdefault(frozenset((u, v)), []).append(i)
    return list(order.values())


def _slots(n: int, rad: float, spread: float) -> list[float]:
    if n == 1:
        return [rad]
    return [(i - (n - 1) / 2) * spread for i in range(n)]


def _ports(boxes: dict[str, Box], edges: list[tuple[str, str, str]]) -> dict[tuple[int, str], float]:
    """(edge index, box id) -> vertical offset [in] of the edge's end on that box.

    The boxes joined to one side of a box get their own points on the middle part of that
    side, in the order of their heights, so that arrowheads do not pile up; the edges of
    one pair of boxes share a point (their bends keep them apart).
    """
    sides: dict[tuple[str, int], dict[str, float]] = {}
    for u, v, _ in edges:
        for me, other in ((u, v), (v, u)):
            a, b = boxes[me], boxes[other]
            if a.tall or abs(b.x - a.x) < 1e-9:
                continue
            sides.setdefault((me, 1 if b.x > a.x else -1), {})[other] = b.y
    offset = {}
    for (me, _side), others in sides.items():
        order = sorted(others, key=lambda o: (-others[o], o))
        n, h = len(order), boxes[me].h
        for k, other in enumerate(order):
            offset[(me, other)] = 0.0 if n == 1 else 0.3 * h * (1 - 2 * k / (n - 1))
    return {(i, me): offset.get((me, other), 0.0)
            for i, (u, v, _) in enumerate(edges) for me, other in ((u, v), (v, u))}


def route(boxes: dict[str, Box], edges: list[tuple[str, str, str]], rad: float = 0.12,
          spread: float = 0.3, search: bool = True) -> list[Route]:
    """Routes for `edges` (source, target, label), in the same order."""
    ports = _ports(boxes, edges)
    rects = np.array([b.rect for b in boxes.values()], dtype=float).reshape(-1, 4)
    ids = list(boxes)
    placed = _Placed([], [])
    routes: list[Route | None] = [None] * len(edges)
    deltas = _DELTAS if search else (0.0,)
    ts = _TS if search else (0.5,)
    for group in _groups(edges):
        if not search:  # a large figure: the plain choice, in time linear in the edges
            for i, plain in zip(group, _plain_group(boxes, edges, group, rad, spread, ports)):
                routes[i] = plain
            continue
        first_u, first_v, _ = edges[group[0]]
        bar = boxes[first_u].tall or boxes[first_v].tall  # level edges: straight when alone
        slots = _slots(len(group), 0.0 if bar else rad, spread)
        a, b = boxes[first_u], boxes[first_v]
        stacked = not bar and abs(a.x - b.x) < 1e-6
        if stacked:  # one above the other: from side to side, bulging out beside them
            dist = max(abs(a.y - b.y), 1e-6)
            lw = max(measure(edges[i][2], EDGE_PT)[0] for i in group)
            need = (lw + 0.4) / dist
            slots = [need * (1 + 0.6 * (k // 2)) * (1 if k % 2 == 0 else -1) for k in range(len(group))]
        best = None
        for delta in deltas:
            trial = _Placed(list(placed.labels), list(placed.curves))
            cost, chosen = 0.0, []
            for slot, i in zip(slots, group):
                u, v, label = edges[i]
                r = (slot + delta) if u == first_u else -(slot + delta)
                if stacked:
                    side = 1.0 if r * (boxes[v].y - boxes[u].y) > 0 else -1.0
                    offsets = ((side * boxes[u].w / 2, 0.0), (side * boxes[v].w / 2, 0.0))
                else:
                    offsets = ((0.0, ports.get((i, u), 0.0)), (0.0, ports.get((i, v), 0.0)))
                c, route_i = _best_label(boxes, ids, rects, trial, u, v, label, r, ts, offsets)
                cost += c + 1.5 * abs(delta)
                chosen.append(route_i)
                trial.labels.append(route_i.label_rect)
                trial.curves.append(route_i.points())
            if best is None or cost < best[0] - 1e-9:
                best = (cost, chosen)
            if cost < 1e-9:
                break
        assert best is not None  # deltas is never empty
        for i, chosen_route in zip(group, best[1]):
            routes[i] = chosen_route
            placed.labels.append(chosen_route.label_rect)
            placed.curves.append(chosen_route.points())
    return routes  # type: ignore[return-value]


def _plain_group(boxes: dict[str, Box], edges: list[tuple[str, str, str]], group: list[int], rad: float,
                 spread: float, ports: dict[tuple[int, str], float]) -> list[Route]:
    """The group's edges with their plain bends and labels at mid-curve: no search, no costs."""
    first_u, first_v, _ = edges[group[0]]
    bar = boxes[first_u].tall or boxes[first_v].tall
    out = []
    for slot, i in zip(_slots(len(group), 0.0 if bar else rad, spread), group):
        u, v, label = edges[i]
        r = slot if u == first_u else -slot
        a, b = boxes[u], boxes[v]
        pa, pb = a.anchor(b), b.anchor(a)
        pa, pb = (pa[0], pa[1] + ports.get((i, u), 0.0)), (pb[0], pb[1] + ports.get((i, v), 0.0))
        p0, c, p2 = clip_to_boxes(pa, control_point(pa, pb, r), pb, a, b, ARROW_GAP)
        w, h = measure(label, EDGE_PT)
        x, y = bezier(p0, c, p2, [0.5])[0]
        out.append(Route(u, v, label, p0, c, p2, (float(x), float(y)), (w + 2 * LABEL_PAD, h + 0.5 * LABEL_PAD)))
    return out


def _best_label(boxes, ids, rects, placed: _Placed, u, v, label, rad, ts, offsets) -> tuple[float, Route]:
    a, b = boxes[u], boxes[v]
    pa, pb = a.anchor(b), b.anchor(a)
    (dxa, dya), (dxb, dyb) = offsets
    pa, pb = (pa[0] + dxa, pa[1] + dya), (pb[0] + dxb, pb[1] + dyb)
    p0, c, p2 = clip_to_boxes(pa, control_point(pa, pb, rad), pb, a, b, ARROW_GAP)
    pts = bezier(p0, c, p2, _SAMPLES)
    others = np.array([j for j, n in enumerate(ids) if n not in (u, v)], dtype=int)
    curve_cost = 5.0 * float(inside(pts[1:-1], rects[others], 0.03).sum()) if len(others) else 0.0
    labels = placed.label_array()
    curve_cost += 3.0 * float(inside(pts[1:-1], labels, 0.0).sum())
    w, h = measure(label, EDGE_PT)
    wh = (w + 2 * LABEL_PAD, h + 0.5 * LABEL_PAD)
    curves = np.concatenate(placed.curves) if placed.curves else np.zeros((0, 2))
    best = None
    for t in ts:
        x, y = bezier(p0, c, p2, [t])[0]
        rect = np.array([x - wh[0] / 2, y - wh[1] / 2, x + wh[0] / 2, y + wh[1] / 2])
        cost = curve_cost + abs(t - 0.5)
        cost += _HARD * float(overlaps(rect, rects, 0.02).sum())
        cost += _HARD * float(overlaps(rect, labels, 0.01).sum())
        cost += 3.0 * float(inside(curves, rect[None, :], 0.0).sum())
        if best is None or cost < best[0] - 1e-9:
            best = (cost, Route(u, v, label, p0, c, p2, (float(x), float(y)), wh))
    assert best is not None  # ts is never empty
    return best


def conflicts(boxes: dict[str, Box], routes: list[Route]) -> int:
    """How many pairs (label, box) or (label, label) overlap: zero for a readable figure."""
    rects = np.array([b.rect for b in boxes.values()], dtype=float).reshape(-1, 4)
    labels = np.array([r.label_rect for r in routes], dtype=float).reshape(-1, 4)
    n = 0
    for i, rect in enumerate(labels):
        n += int(overlaps(rect, rects).sum())
        n += int(overlaps(rect, labels[i + 1:]).sum())
    return n


def crossings(boxes: dict[str, Box], routes: list[Route]) -> int:
    """How many (curve, label of another edge) and (curve, box not its own) pairs meet."""
    ids = list(boxes)
    rects = np.array([b.rect for b in boxes.values()], dtype=float).reshape(-1, 4)
    labels = np.array([r.label_rect for r in routes], dtype=float).reshape(-1, 4)
    n = 0
    for i, r in enumerate(routes):
        pts = r.points(48)[2:-2]
        hit_labels = np.asarray(inside(pts, labels, 0.0).any(axis=0))
        hit_labels[i] = False
        hit_boxes = np.asarray(inside(pts, rects, 0.0).any(axis=0))
        for j, name in enumerate(ids):
            if name in (r.source, r.target):
                hit_boxes[j] = False
        n += int(hit_labels.sum()) + int(hit_boxes.sum())
    return n
