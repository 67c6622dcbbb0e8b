"""The supervisor's state machine as a picture for the viewer's panel, the current state lit.

The machine is laid out once (Graphviz's `dot`, top to bottom so that it fits a narrow
panel) and each state's picture is made from that one layout the first time the state is
shown, then kept: a state change swaps a cached SVG text, nothing is laid out again. The
pictures differ only in one `<style>` rule and one attribute.

Past MAX_DRAWN_STATES states a drawing squeezed to the panel's width is unreadable: the
panel lists the states instead (afford.viewer.panel), and `afford viz fsm export` draws the
full machine.
"""

from __future__ import annotations

import re
from typing import Any

CURRENT = "#ff8c00"  # the current state's fill, as in the panel's list and the plots
MAX_DRAWN_STATES = 12  # beyond: a list (at 330 px the boxes' text falls under ~7 px)
_PROLOG = re.compile(r"^.*?(?=<svg\b)", re.S)  # XML declaration, DOCTYPE, comments
_COMMENT = re.compile(r"<!--.*?-->", re.S)
_SVG_TAG = re.compile(r"<svg\b[^>]*>")
_SIZE = re.compile(r'\s(width|height)="[^"]*"')


class FsmPicture:
    """Per-state SVG pictures of one supervisor spec (the dict of supervisor.json, or a
    SupervisorSpec).

    >>> pic = FsmPicture(spec)                  # doctest: +SKIP
    >>> html = pic.svg("ACTION(lid)")           # cached after the first call
    """

    def __init__(self, spec: Any):
        if hasattr(spec, "to_dict"):
            spec = spec.to_dict()
        self.names = [str(s["name"]) for s in spec.get("states", [])]
        self.drawn = len(self.names) <= MAX_DRAWN_STATES
        self._cache: dict[str, str] = {}
        self._base = ""
        if self.drawn:
            from afford.viz.formats import fsm_dot
            from afford.viz.graphviz_render import dot_render

            data = dot_render(fsm_dot(spec, rankdir="TB", details=False, ids=True), "svg")
            self._base = _inline(data.decode("utf-8"))

    def svg(self, state: str) -> str:
        """The picture with `state` lit, as inline SVG (empty for a machine past the bound)."""
        if not self.drawn:
            return ""
        if state not in self._cache:
            self._cache[state] = self._make(state)
        return self._cache[state]

    def _make(self, state: str) -> str:
        if state not in self.names:
            return self._base
        gid = f"fsm_state_{self.names.index(state)}"
        lit = (f"<style>#{gid} path,#{gid} polygon{{fill:{CURRENT};stroke:#000;stroke-width:3}}"
               f"#{gid} text{{fill:#fff;font-weight:bold}}</style>")
        out = self._base.replace(f'<g id="{gid}" class="node">',
                                 f'<g id="{gid}" class="node" data-current="1">', 1)
        return out.replace(">", ">" + lit, 1)  # first thing inside <svg>


def _inline(svg: str) -> str:
    """An SVG document as an element for an HTML page: no prolog, as wide as its container."""
    svg = _COMMENT.sub("", _PROLOG.sub("", svg, count=1)).strip()
    tag = _SVG_TAG.match(svg)
    if tag is None:
        return svg
    head = _SIZE.sub("", tag.group(0)).replace("<svg", '<svg width="100%"', 1)  # the viewBox keeps the aspect
    return head + svg[tag.end():]
