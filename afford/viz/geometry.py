"""Boxes sized from their text, and the quadratic curves that join them; all lengths in inches.

Text is measured with matplotlib's own font machinery (the glyph outlines of the font that
will draw it), so a box always holds its text, whatever the renderer.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
from matplotlib.font_manager import FontProperties
from matplotlib.textpath import TextToPath
from numpy.typing import ArrayLike

from afford.viz.style import FONT, LINE_GAP, PAD

_TEXT = TextToPath()
Point = tuple[float, float]
BAR_END = 0.15  # [in] an edge meets a bar at least this far from its ends


@lru_cache(maxsize=4096)
def measure(text: str, size: float, bold: bool = False) -> tuple[float, float]:
    """Width and height [in] of one line of text at `size` [pt] (height: the font's line box)."""
    prop = FontProperties(family=FONT, size=size, weight="bold" if bold else "normal")
    width, _, _ = _TEXT.get_text_width_height_descent(text or " ", prop, ismath=False)
    return width / 72.0, 1.2 * size / 72.0


@dataclass(frozen=True, slots=True)
class Line:
    """One line of text in a box."""

    text: str
    size: float  # [pt]
    bold: bool = False
    colour: str = "#000000"


@dataclass(frozen=True, slots=True)
class Box:
    """A rounded box: centre (x, y) and size (w, h) [in], its lines of text top to bottom."""

    id: str
    lines: tuple[Line, ...]
    x: float
    y: float
    w: float
    h: float
    face: str
    border: float = 0.8  # [pt]
    tall: bool = False  # a bar: edges meet it level with their other end

    def at(self, x: float, y: float, h: float | None = None) -> Box:
        return replace(self, x=x, y=y, h=self.h if h is None else h, tall=self.tall or h is not None)

    def anchor(self, other: Box) -> Point:
        """Where an edge to `other` starts: the centre, or for a bar the height of `other`."""
        if not self.tall:
            return (self.x, self.y)
        lo, hi = self.y - self.h / 2 + BAR_END, self.y + self.h / 2 - BAR_END
        if other.tall:  # two bars: the lowest height both share
            return (self.x, min(max(lo, other.y - other.h / 2 + BAR_END), hi))
        return (self.x, min(max(other.y, lo), hi))

    @property
    def rect(self) -> tuple[float, float, float, float]:
        """(x0, y0, x1, y1) [in]."""
        return (self.x - self.w / 2, self.y - self.h / 2, self.x + self.w / 2, self.y + self.h / 2)


def make_box(id: str, lines: tuple[Line, ...], face: str, border: float = 0.8, min_w: float = 0.0) -> Box:
    """A box at the origin, just large enough for its lines plus padding."""
    sizes = [measure(line.text, line.size, line.bold) for line in lines]
    w = max([s[0] for s in sizes] + [min_w - 2 * PAD]) + 2 * PAD
    h = sum(s[1] for s in sizes) + LINE_GAP * (len(lines) - 1) + 2 * PAD
    return Box(id, lines, 0.0, 0.0, w, h, face, border)


def line_centres(box: Box) -> list[float]:
    """The vertical centre [in] of each line of a box, top to bottom."""
    heights = [measure(line.text, line.size, line.bold)[1] for line in box.lines]
    y = box.y + box.h / 2 - PAD
    out = []
    for h in heights:
        out.append(y - h / 2)
        y -= h + LINE_GAP
    return out




def control_point(p0: Point, p2: Point, rad: float) -> Point:
    """The control point matplotlib's `arc3,rad=` would use: bend to the right for rad > 0."""
    (x0, y0), (x2, y2) = p0, p2
    dx, dy = x2 - x0, y2 - y0
    return ((x0 + x2) / 2 + rad * dy, (y0 + y2) / 2 - rad * dx)


def bezier(p0: Point, c: Point, p2: Point, ts: ArrayLike) -> np.ndarray:
    """Points (n, 2) of the quadratic curve at parameters ts."""
    t = np.asarray(ts, dtype=float)[:, None]
    a, b, d = np.asarray(p0), np.asarray(c), np.asarray(p2)
    return (1 - t) ** 2 * a + 2 * (1 - t) * t * b + t**2 * d


def sub_curve(p0: Point, c: Point, p2: Point, t0: float, t1: float) -> tuple[Point, Point, Point]:
    """The part of the curve between t0 and t1, as a quadratic curve of its own (blossoming)."""
    a, b, d = np.asarray(p0), np.asarray(c), np.asarray(p2)
    q0 = bezier(p0, c, p2, [t0])[0]
    q2 = bezier(p0, c, p2, [t1])[0]
    qc = (1 - t0) * (1 - t1) * a + ((1 - t0) * t1 + t0 * (1 - t1)) * b + t0 * t1 * d
    return tuple(q0), tuple(qc), tuple(q2)


def inside(points: np.ndarray, rects: np.ndarray, margin: float = 0.0) -> np.ndarray:
    """(n, m) booleans: point i lies in rectangle j (rects (m, 4) of x0, y0, x1, y1)."""
    if len(rects) == 0 or len(points) == 0:
        return np.zeros((len(points), len(rects)), dtype=bool)
    px, py = points[:, 0:1], points[:, 1:2]
    return (
        (px >= rects[:, 0] - margin)
        & (px <= rects[:, 2] + margin)
        & (py >= rects[:, 1] - margin)
        & (py <= rects[:, 3] + margin)
    )


def overlaps(rect: np.ndarray, rects: np.ndarray, margin: float = 0.0) -> np.ndarray:
    """(m,) booleans: `rect` (4,) overlaps rectangle j of `rects` (m, 4)."""
    if len(rects) == 0:
        return np.zeros(0, dtype=bool)
    return (
        (rect[0] < rects[:, 2] + margin)
        & (rect[2] > rects[:, 0] - margin)
        & (rect[1] < rects[:, 3] + margin)
        & (rect[3] > rects[:, 1] - margin)
    )


def _at(p0: Point, c: Point, p2: Point, t: float) -> Point:
    u = 1.0 - t
    return (u * u * p0[0] + 2 * u * t * c[0] + t * t * p2[0], u * u * p0[1] + 2 * u * t * c[1] + t * t * p2[1])


def _in(p: Point, box: Box, margin: float) -> bool:
    return abs(p[0] - box.x) <= box.w / 2 + margin and abs(p[1] - box.y) <= box.h / 2 + margin


def clip_to_boxes(p0: Point, c: Point, p2: Point, a: Box, b: Box, margin: float) -> tuple[Point, Point, Point]:
    """The visible part of a curve from inside box a to inside box b: from a's edge to b's."""
    n = 32
    ts = [k / n for k in range(n + 1)]
    inside_a = [_in(_at(p0, c, p2, t), a, margin) for t in ts]
    inside_b = [_in(_at(p0, c, p2, t), b, margin) for t in ts]
    if all(inside_a) or all(inside_b):
        return p0, c, p2  # overlapping boxes: nothing sensible to clip
    first_out = inside_a.index(False)
    last_out = n - inside_b[::-1].index(False)
    t0 = _edge(p0, c, p2, a, margin, ts[max(first_out - 1, 0)], ts[first_out])
    t1 = _edge(p0, c, p2, b, margin, ts[min(last_out + 1, n)], ts[last_out])
    if t1 <= t0:
        return p0, c, p2
    return sub_curve(p0, c, p2, t0, t1)


def _edge(p0: Point, c: Point, p2: Point, box: Box, margin: float, t_in: float, t_out: float) -> float:
    """Bisection for the parameter where the curve crosses the box's border."""
    for _ in range(16):
        mid = (t_in + t_out) / 2
        if _in(_at(p0, c, p2, mid), box, margin):
            t_in = mid
        else:
            t_out = mid
    return t_out
