"""Typed reading of single values from the spanned tree, each problem reported once.

Every reader returns the converted value, or None after recording a diagnostic; the
validator then goes on, so one run reports every problem in the file.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Iterable

from afford.errors import Diagnostic, Span
from afford.scene.limits import MAX_NAME_LENGTH
from afford.scene.spanned_tree import Node, Quantity

IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")
URDF_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_-]*\Z")  # a URDF's link, frame or joint name the DSL can write
# Divisors, not factors: 70 / 100 is 0.7 exactly where 70 * 0.01 is 0.7000000000000001.
LENGTH_UNITS = {"m": 1.0, "cm": 100.0, "mm": 1000.0}
ANGLE_UNITS = {"rad": 1.0, "deg": 180.0 / math.pi}


def describe(node: Node) -> str:
    """How a value looks to the person who wrote it, for 'found ...' in messages."""
    if node.kind == "map":
        return "a mapping"
    if node.kind == "seq":
        return f"a list of {len(node.value)}"
    v = node.value
    if v is None:
        return "nothing (null)"
    if isinstance(v, bool):
        return f"'{str(v).lower()}' (a boolean)"
    if isinstance(v, Quantity):
        return f"'{v.value:g} {v.unit}'"
    if isinstance(v, (int, float)):
        return f"the number {v!r}"
    text = str(v)
    return f"'{text[:40]}…'" if len(text) > 40 else f"'{text}'"


MAX_SUGGEST = 500  # choices compared for "did you mean": more, and many errors would be quadratic


def suggest(word: str, choices: Iterable[str]) -> str:
    """'; did you mean X?' for the closest of `choices` (none among more than MAX_SUGGEST)."""
    options = choices if isinstance(choices, (list, tuple)) else list(choices)
    if len(options) > MAX_SUGGEST:
        return ""
    close = difflib.get_close_matches(word, options, n=1, cutoff=0.6)
    return f"; did you mean '{close[0]}'?" if close else ""


class Reader:
    """Holds the diagnostics of one validation run and the file's unit scales."""

    def __init__(self) -> None:
        self.diagnostics: list[Diagnostic] = []
        # the file's units per SI unit (cm: 100); a plain number is divided by it
        self.length_scale = 1.0
        self.angle_scale = 1.0

    def error(self, span: Span | None, message: str) -> None:
        self.diagnostics.append(Diagnostic(span, message))

    def warn(self, span: Span | None, message: str) -> None:
        self.diagnostics.append(Diagnostic(span, message, "warning"))

    # -- mappings -------------------------------------------------------------------------

    def fields(self, node: Node, what: str, known: tuple[str, ...], required: tuple[str, ...] = ()) -> dict[str, Node] | None:
        """A mapping's fields by name; unknown, repeated and missing fields are reported."""
        if node.kind != "map":
            self.error(node.span, f"{what} must be a mapping of fields ({', '.join(known)}); found {describe(node)}")
            return None
        out: dict[str, Node] = {}
        keys: dict[str, Span] = {}
        for key, value in node.value:
            if key.kind != "scalar" or not isinstance(key.value, str):
                self.error(key.span, f"field names in {what} must be words; found {describe(key)}")
                continue
            name = key.value
            if name in keys:
                first = keys[name]
                self.error(key.span, f"field '{name}' of {what} is given twice (first at {first.line}:{first.col}); keep one")
                continue
            keys[name] = key.span
            if name not in known:
                self.error(key.span, f"unknown field '{name}' in {what}{suggest(name, known)} (fields: {', '.join(known)})")
                continue
            out[name] = value
        for name in required:
            if name not in out and name not in keys:
                self.error(node.span, f"{what} is missing the required field '{name}'")
        return out

    # -- scalars --------------------------------------------------------------------------

    def identifier(self, node: Node, what: str) -> str | None:
        v = node.value if node.kind == "scalar" else None
        if not isinstance(v, str) or isinstance(v, bool):
            self.error(node.span, f"{what} must be a name (a letter, then letters, digits or '_'); found {describe(node)}")
            return None
        if len(v) > MAX_NAME_LENGTH:
            self.error(node.span, f"{what} '{v[:20]}…' is {len(v)} characters long; at most {MAX_NAME_LENGTH}")
            return None
        if not IDENTIFIER.match(v):
            self.error(node.span, f"{what} {describe(node)} is not a valid name: use a letter, then letters, digits or '_'")
            return None
        return v

    def choice(self, node: Node, what: str, choices: tuple[str, ...]) -> str | None:
        v = node.value if node.kind == "scalar" else None
        if not isinstance(v, str) or v not in choices:
            hint = suggest(v, choices) if isinstance(v, str) else ""
            self.error(node.span, f"{what} must be one of {', '.join(choices)}; found {describe(node)}{hint}")
            return None
        return v

    def number(self, node: Node, what: str, dimension: str | None = None) -> float | None:
        """A finite number; `dimension` 'length'/'angle' applies the file's unit or the written one."""
        v = node.value if node.kind == "scalar" else None
        if isinstance(v, Quantity):
            table = LENGTH_UNITS if dimension == "length" else ANGLE_UNITS if dimension == "angle" else {}
            if v.unit not in table:
                kind = "length" if v.unit in LENGTH_UNITS else "angle"
                need = f"a {dimension}" if dimension else "a plain number"
                self.error(node.span, f"{what} is {need}; '{v.value:g} {v.unit}' is {'a' if kind == 'length' else 'an'} {kind}")
                return None
            value = v.value / table[v.unit]
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            scale = self.length_scale if dimension == "length" else self.angle_scale if dimension == "angle" else 1.0
            try:
                value = float(v) / scale
            except OverflowError:
                value = math.inf
        else:
            self.error(node.span, f"{what} must be a number; found {describe(node)}")
            return None
        if not math.isfinite(value):
            self.error(node.span, f"{what} must be a finite number; found {describe(node)}")
            return None
        return value

    def vector(self, node: Node, what: str, n: int, dimension: str | None = None) -> tuple[float, ...] | None:
        if node.kind != "seq" or len(node.value) != n:
            self.error(node.span, f"{what} must be a list of {n} numbers, e.g. [{', '.join(['0'] * n)}]; found {describe(node)}")
            return None
        items = [self.number(item, f"{what}[{i}]", dimension) for i, item in enumerate(node.value)]
        if any(x is None for x in items):
            return None
        return tuple(items)  # type: ignore[arg-type]

    def labels(self, node: Node, what: str) -> list[tuple[str, Span]] | None:
        if node.kind != "seq":
            hint = f", e.g. [{node.value}]" if node.kind == "scalar" and isinstance(node.value, str) else ""
            self.error(node.span, f"{what} must be a list of labels{hint}; found {describe(node)}")
            return None
        out = []
        for item in node.value:
            label = self.identifier(item, f"label in {what}")
            if label is not None:
                out.append((label, item.span))
        return out
