"""Action labels as written: the first of a repeated label kept (with a warning), with its span."""

from __future__ import annotations

from afford.errors import Span
from afford.scene.fields import Reader


def dedupe_actions(r: Reader, actions: list[tuple[str, Span]], where: str) -> list[str]:
    """The labels in order, each once; a repeat is a warning, not an error."""
    kept: dict[str, None] = {}  # a dict, not a list: a label is looked up once, not against all
    for label, span in actions:
        if label in kept:
            r.warn(span, f"{where}: action '{label}' is listed twice; the second is ignored")
        else:
            kept[label] = None
    return list(kept)


def spans_of(written: list[tuple[str, Span]], kept: list[str]) -> tuple[Span, ...]:
    """The span of each kept label's first mention."""
    first: dict[str, Span] = {}
    for label, span in written:
        first.setdefault(label, span)
    return tuple(first[label] for label in kept)
