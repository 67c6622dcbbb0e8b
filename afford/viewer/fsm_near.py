"""The current state and its neighbours, large: the panel's view of a machine too big to draw
in it whole.

The current state is a big box in the current colour; above it the states that lead to it
and below it the states it leads to, each a box in its kind's colour beside the trigger of
its transition. Plain HTML that wraps in the panel's width, so it reads the same at 5 states
or 500; the whole machine is a click away (afford.viewer.panel, afford.viewer.export_panel).
Names are HTML-escaped: a compiled supervisor.json is untrusted input.
"""

from __future__ import annotations

import html
from collections.abc import Mapping
from typing import Any

from afford.viewer.fsm_picture import CURRENT
from afford.viz.labels import transition_label
from afford.viz.style import KIND_COLOURS

_BOX = "display:inline-block;border-radius:4px;padding:1px 6px;margin:1px 0;border:1px solid #999"


def _box(name: str, kind: str | None) -> str:
    return (f'<span data-state="{html.escape(name)}" style="{_BOX};'
            f'background:{KIND_COLOURS.get(kind or "", "#eee")};color:#222">{html.escape(name)}</span>')


def near_html(spec: Mapping[str, Any], current: str) -> str:
    """The neighbourhood of `current` in the spec (the dict of supervisor.json)."""
    kinds = {str(s["name"]): s.get("kind") for s in spec.get("states", [])}
    moves = spec.get("transitions", [])

    def rows(side: str, pairs: list[tuple[str, str]]) -> str:
        by_label: dict[str, list[str]] = {}  # one row per trigger: `leave` from seven actions
        for label, other in pairs:
            by_label.setdefault(label, []).append(other)
        lines = []
        for label, others in by_label.items():
            boxes = " ".join(_box(o, kinds.get(o)) for o in others)
            row = (f"{boxes} <i>{html.escape(label)}</i> ↓" if side == "from"
                   else f"↓ <i>{html.escape(label)}</i> → {boxes}")
            lines.append(f'<div class="afford-near-{side}" style="margin:1px 0 1px 12px">{row}</div>')
        return "".join(lines)

    into = [(transition_label(t), str(t["source"])) for t in moves
            if str(t["dest"]) == current and str(t["source"]) != current]
    out = [(transition_label(t), str(t["dest"])) for t in moves if str(t["source"]) == current]
    here = (f'<div data-current="1" data-state="{html.escape(current)}" style="{_BOX};display:block;'
            f'margin:3px 0;padding:4px 8px;font-size:1.25em;font-weight:bold;color:#fff;'
            f'background:{CURRENT};border:2px solid #000">{html.escape(current)}</div>')
    came = (f'<div style="color:#666">from</div>{rows("from", into)}' if into else "")
    goes = (f'<div style="color:#666">leads to</div>{rows("to", out)}' if out
            else '<div style="color:#666">leads nowhere</div>')
    return f'<div class="afford-near" style="margin:4px 0">{came}{here}{goes}</div>'
