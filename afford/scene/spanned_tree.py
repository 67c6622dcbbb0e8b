"""The front ends' common output: a tree of mappings, lists and scalars, each with its span.

Both the YAML reader and the DSL parser produce this tree; one validator (`afford.scene.validate`)
turns it into the scene model, so both syntaxes get the same checks and the same messages.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

from afford.errors import Span

Scalar = str | int | float | bool | None


@dataclass(frozen=True, slots=True)
class Quantity:
    """A number written with a unit (`8 cm`, `30 deg`): converted by the validator."""

    value: float
    unit: str


class Node(NamedTuple):
    """One node of a scene document (a tuple, so large files convert quickly).

    kind is "map" (value: tuple of (key Node, value Node)), "seq" (value: tuple of Node)
    or "scalar" (value: a Python scalar or a Quantity).
    """

    kind: str
    value: Any  # by kind: pairs, nodes, or a Scalar | Quantity (the kind says which)
    span: Span

    def is_map(self) -> bool:
        return self.kind == "map"

    def is_seq(self) -> bool:
        return self.kind == "seq"

    def is_scalar(self) -> bool:
        return self.kind == "scalar"


def scalar(value: Scalar | Quantity, span: Span) -> Node:
    return Node("scalar", value, span)


def seq(items: list[Node] | tuple[Node, ...], span: Span) -> Node:
    return Node("seq", tuple(items), span)


def mapping(pairs: list[tuple[Node, Node]] | tuple[tuple[Node, Node], ...], span: Span) -> Node:
    return Node("map", tuple(pairs), span)
