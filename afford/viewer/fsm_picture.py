"""The supervisor's state machine as pictures for the viewer's panel, the current state lit.

The machine is laid out by Graphviz's `dot`, top to bottom. A machine whose picture,
squeezed to the panel's width, keeps its text readable (`fits`) is drawn there whole, each
state's picture made from that one layout the first time the state is shown, then kept: a
state change swaps a cached SVG text, nothing is laid out again. A larger machine is shown
in the panel as the current state and its neighbours (afford.viewer.fsm_near), and `whole()`
is its full picture laid out again left to right (columns of states) at a readable scale, for
a box the operator opens with a click and scrolls (pans); there the current state is lit by a separate `<style>` rule (`lit_css`), so that the
big picture itself never changes and keeps where it was scrolled to.
"""

from __future__ import annotations

import re
from typing import Any

CURRENT = "#ff8c00"  # the current state's fill, as in the panel's list and the plots
PANEL_PX = 320  # the width the panel gives a picture (viser's medium control panel)
MIN_SCALE = 0.6  # squeezed below this, 11 pt state names fall under 9 px: not `fits`
WHOLE_SCALE = 0.75  # the whole machine in its scroll box: state names at about 11 px
MAX_LAID_OUT = 600  # states + transitions laid out at most (afford.viz.MAX_DRAWN's bound)
_PROLOG = re.compile(r"^.*?(?=<svg\b)", re.S)  # XML declaration, DOCTYPE, comments
_COMMENT = re.compile(r"<!--.*?-->", re.S)
_SVG_TAG = re.compile(r"<svg\b[^>]*>")
_SIZE = re.compile(r'\s(width|height)="([0-9.]+)pt"')


def lit_rule(gid: str, scope: str = "") -> str:
    """The CSS that lights the state drawn as the SVG group `gid` (inside `scope`, a selector)."""
    sel = f"{scope} #{gid}".strip()
    return (f"{sel} path,{sel} polygon{{fill:{CURRENT};stroke:#000;stroke-width:3}}"
            f"{sel} text{{fill:#fff;font-weight:bold}}")


class FsmPicture:
    """Pictures of one supervisor spec (the dict of supervisor.json, or a SupervisorSpec).

    >>> pic = FsmPicture(spec)                  # doctest: +SKIP
    >>> html = pic.svg("ACTION(lid)")           # fits: cached after the first call
    >>> big, css = pic.whole(), pic.lit_css("ACTION(lid)")   # doctest: +SKIP

    Attributes:
        names: the states in the spec's order (state K is the SVG group `fsm_state_K`).
        laid_out: the machine is within MAX_LAID_OUT and has a picture.
        fits: its picture is drawn whole in the panel (else the neighbourhood is).
        width_pt: the panel picture's natural width [pt] (0 when not laid out).
        whole_pt: the whole machine's natural (width, height) [pt] (zeros when it fits).
    """

    def __init__(self, spec: Any):
        if hasattr(spec, "to_dict"):
            spec = spec.to_dict()
        self.names = [str(s["name"]) for s in spec.get("states", [])]
        self.laid_out = len(self.names) + len(spec.get("transitions", [])) <= MAX_LAID_OUT
        self._cache: dict[str, str] = {}
        self._base, self._whole, self.width_pt, self.whole_pt = "", "", 0.0, (0.0, 0.0)
        if self.laid_out:
            svg = _render(spec, "TB")  # tall and narrow, for the panel
            self.width_pt = _size(svg)[0]
            self.fits = self.width_pt * 4 / 3 * MIN_SCALE <= PANEL_PX
            if self.fits:
                self._base = _sized(svg, 'width="100%"')
            else:  # left to right: columns of states, for a box that scrolls both ways
                wide = _render(spec, "LR")
                self.whole_pt = _size(wide)
                w, h = (v * 4 / 3 * WHOLE_SCALE for v in self.whole_pt)
                self._whole = _sized(wide, f'width="{w:.0f}px" height="{h:.0f}px"')
        else:
            self.fits = False

    def gid(self, state: str) -> str | None:
        """The SVG group id of `state` (None for a state the spec lacks)."""
        return f"fsm_state_{self.names.index(state)}" if state in self.names else None

    def svg(self, state: str) -> str:
        """The panel's picture with `state` lit, as inline SVG ("" for a machine that does
        not fit the panel)."""
        if not self.fits:
            return ""
        if state not in self._cache:
            self._cache[state] = self._make(state)
        return self._cache[state]

    def whole(self) -> str:
        """The whole machine at WHOLE_SCALE of its natural size, laid out left to right,
        nothing lit (for a box that scrolls); "" when it fits the panel or is not laid out."""
        return self._whole

    def lit_css(self, state: str, scope: str) -> str:
        """The rule that lights `state` in `whole()` shown inside `scope` ("" for no state)."""
        gid = self.gid(state)
        return lit_rule(gid, scope) if gid is not None else ""

    def _make(self, state: str) -> str:
        gid = self.gid(state)
        if gid is None:
            return self._base
        out = self._base.replace(f'<g id="{gid}" class="node">',
                                 f'<g id="{gid}" class="node" data-current="1">', 1)
        return out.replace(">", f"><style>{lit_rule(gid)}</style>", 1)  # first thing inside <svg>


def _render(spec: dict, rankdir: str) -> str:
    """The machine's SVG element laid out by dot (no prolog, no comments)."""
    from afford.viz.formats import fsm_dot
    from afford.viz.graphviz_render import dot_render

    data = dot_render(fsm_dot(spec, rankdir=rankdir, details=False, ids=True), "svg")
    return _COMMENT.sub("", _PROLOG.sub("", data.decode("utf-8"), count=1)).strip()


def _size(svg: str) -> tuple[float, float]:
    """The SVG's natural width and height [pt]."""
    tag = _SVG_TAG.match(svg)
    sizes = dict(_SIZE.findall(tag.group(0))) if tag else {}
    return float(sizes.get("width", 0)), float(sizes.get("height", 0))


def _sized(svg: str, size: str) -> str:
    """The SVG element with its width and height replaced by `size` (the viewBox keeps the aspect)."""
    tag = _SVG_TAG.match(svg)
    if tag is None:
        return svg
    head = re.sub(r'\s(width|height)="[^"]*"', "", tag.group(0)).replace("<svg", f"<svg {size}", 1)
    return head + svg[tag.end():]
