"""Render a `Diagram` with matplotlib (Agg, no pyplot, no Graphviz) to SVG or PNG bytes.

The output is deterministic: SVG ids come from a fixed hash salt, no date or software
metadata is written, and the font is matplotlib's bundled DejaVu Sans. Text is drawn with
mathtext off, so a `$` in a name is a dollar sign.
"""

from __future__ import annotations

import io
import warnings
from typing import Any

import matplotlib
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch
from matplotlib.path import Path

from afford.viz.diagram import LEGEND_H, MARGIN, START, SWATCH, Diagram
from afford.viz.escape import display_text
from afford.viz.geometry import line_centres, measure
from afford.viz.style import BORDER_COLOUR, EDGE_COLOUR, EDGE_PT, FONT, FRAME_COLOUR

DPI = 200  # [dots/in] for PNG
MAX_PIXELS = 16000  # the longer side of a PNG at most; larger figures get a lower dpi

_RC: dict[Any, Any] = {
    "svg.hashsalt": "afford",
    "svg.fonttype": "none",  # real <text>: searchable, selectable, readable by screen readers
    "font.family": FONT,
    "text.usetex": False,
    "path.simplify": False,
}


def _text(ax, x, y, s, size, **kw):
    ax.text(x, y, display_text(s), fontsize=size, ha=kw.pop("ha", "center"), va="center",
            parse_math=False, family=FONT, **kw)


def _draw(fig: Figure, d: Diagram) -> None:
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(0, d.width)
    ax.set_ylim(0, d.height)
    ax.set_axis_off()
    for f in d.frames:
        ax.add_patch(FancyBboxPatch((f.x0, f.y0), f.x1 - f.x0, f.y1 - f.y0,
                                    boxstyle="round,pad=0,rounding_size=0.08", fc="#f6f6f6",
                                    ec=FRAME_COLOUR, lw=0.8, ls=(0, (4, 2)), zorder=0))
    for r in d.routes:
        path = Path([r.p0, r.c, r.p2], [Path.MOVETO, Path.CURVE3, Path.CURVE3])
        ax.add_patch(FancyArrowPatch(path=path, arrowstyle="-|>,head_length=0.5,head_width=0.22",
                                     mutation_scale=12, lw=0.9, color=EDGE_COLOUR, zorder=1))
    for b in d.boxes:
        x0, y0, _, _ = b.rect
        ax.add_patch(FancyBboxPatch((x0, y0), b.w, b.h, boxstyle="round,pad=0,rounding_size=0.07",
                                    fc=b.face, ec=BORDER_COLOUR, lw=b.border, zorder=2))
        for line, y in zip(b.lines, line_centres(b)):
            _text(ax, b.x, y, line.text, line.size, weight="bold" if line.bold else "normal",
                  color=line.colour, zorder=3)
    for r in d.routes:
        (x, y), (w, h) = r.label_xy, r.label_wh
        ax.add_patch(FancyBboxPatch((x - w / 2, y - h / 2), w, h, boxstyle="round,pad=0,rounding_size=0.04",
                                    fc="white", ec="none", alpha=0.92, zorder=4))
        _text(ax, x, y, r.label, EDGE_PT, style="italic", color="#222222", zorder=5)
    if d.initial is not None:
        b = next(b for b in d.boxes if b.id == d.initial)
        sx = b.rect[0] - START + 0.07
        ax.add_patch(matplotlib.patches.Circle((sx, b.y), 0.055, color="black", zorder=2))
        ax.add_patch(FancyArrowPatch((sx, b.y), (b.rect[0] - 0.02, b.y), arrowstyle="-|>,head_length=0.5,head_width=0.22",
                                     mutation_scale=12, lw=1.1, color="black", zorder=1))
    x = MARGIN
    y = d.height - MARGIN / 2 - LEGEND_H / 2
    for colour, text in d.legend:
        ax.add_patch(FancyBboxPatch((x, y - SWATCH[1] / 2), SWATCH[0], SWATCH[1], boxstyle="round,pad=0,rounding_size=0.03",
                                    fc=colour, ec=BORDER_COLOUR, lw=0.6))
        _text(ax, x + SWATCH[0] + 0.08, y, text, EDGE_PT, ha="left")
        x += SWATCH[0] + 0.08 + measure(text, EDGE_PT)[0] + 0.25


def render(d: Diagram, fmt: str, title: str | None = None) -> bytes:
    """The diagram as `svg` or `png` bytes; an SVG gets a `<title>` (title, or its boxes' names)."""
    if fmt not in ("svg", "png"):
        raise ValueError(f"render: unknown picture format {fmt!r}")
    with matplotlib.rc_context(_RC), warnings.catch_warnings():
        warnings.simplefilter("ignore")  # missing glyphs of exotic names: drawn as boxes, not fatal
        fig = Figure(figsize=(d.width, d.height))
        FigureCanvasAgg(fig)
        _draw(fig, d)
        buf = io.BytesIO()
        if fmt == "svg":
            fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": None})
        else:
            dpi = min(DPI, MAX_PIXELS / max(d.width, d.height))
            fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    data = buf.getvalue()
    if fmt == "svg":
        data = _with_title(data, title or ", ".join(b.id for b in d.boxes)[:500])
    return data


def _with_title(svg: bytes, title: str) -> bytes:
    """Insert `<title>` as the first child of the root `<svg>` element."""
    from xml.sax.saxutils import escape

    end = svg.find(b">", svg.find(b"<svg"))
    if end < 0:
        return svg
    return svg[: end + 1] + f"\n <title>{escape(title)}</title>".encode() + svg[end + 1:]
