"""The DSL's lark parse tree -> the front ends' spanned tree (`afford.scene.spanned_tree.Node`).

The shape is exactly what the YAML reader gives for the equivalent YAML file, so one
validator serves both. Nothing is checked here beyond syntax: repeated things stay
repeated and in written order, so the validator can report them with both positions.
"""

from __future__ import annotations

from typing import Any

from lark import Token, Tree

from afford.errors import Span
from afford.scene.spanned_tree import Node, Quantity, mapping, scalar, seq

LarkTree = Tree[Any]  # the grammar fixes each child's kind; the builder relies on it
Branch = Tree[Any] | Token  # one child: a subtree or a token

# Object body keywords -> the tree's key; `slot` and `state` gather into one entry each.
_GATHERED = {"slot": "slots", "state": "states"}
_POSE_KEYS = ("position", "rpy", "quaternion")


class _Builder:
    """Turns one lark tree into Nodes; holds the file name for spans."""

    def __init__(self, filename: str):
        self.filename = filename

    # -- spans and leaves --------------------------------------------------------------
    def at_tree(self, tree: LarkTree) -> Span:
        meta = tree.meta
        return Span(self.filename, getattr(meta, "line", 1), getattr(meta, "column", 1))

    def at_token(self, branch: Branch) -> Span:
        tok = _token(branch)
        return Span(self.filename, tok.line or 1, tok.column or 1)

    def key(self, name: str, span: Span) -> Node:
        return scalar(name, span)

    def name(self, branch: Branch) -> Node:
        return scalar(str(_token(branch)), self.at_token(branch))

    def number(self, tree: LarkTree) -> Node:
        tok, unit = tree.children
        number = _number_value(str(tok))
        value = number if unit is None else Quantity(float(number), str(unit))
        return scalar(value, self.at_token(tok))

    def vector(self, tree: LarkTree) -> Node:
        items = [self.number(c) for c in tree.children if c is not None]
        return seq(items, self.at_tree(tree))

    def labels(self, tree: LarkTree) -> Node:
        return seq([self.name(t) for t in tree.children if t is not None], self.at_tree(tree))

    def keyed(self, tree: LarkTree) -> tuple[Node, Node]:
        """A `keyword value` clause: key spanned at the keyword, value by its kind."""
        (child,) = tree.children
        span = self.at_tree(tree)
        if isinstance(child, Token) and child.type == "STRING":  # the quoted text, without its quotes
            value = scalar(str(child)[1:-1], self.at_token(child))
        elif isinstance(child, Token):
            value = self.name(child)
        elif child.data == "vector":
            value = self.vector(child)
        elif child.data == "labels":
            value = self.labels(child)
        else:
            value = self.number(child)
        return self.key(str(tree.data), span), value

    # -- blocks ------------------------------------------------------------------------
    def root(self, tree: LarkTree) -> Node:
        pairs: list[tuple[Node, Node]] = []
        objects: list[Node] = []
        objects_span = None
        for part in tree.children:
            kind = part.data
            span = self.at_tree(part)
            if kind == "afford_decl":
                (tok,) = part.children
                pairs.append((self.key("afford", span), scalar(_number_value(str(tok)), self.at_token(tok))))
            elif kind == "scene_decl":
                (tok,) = part.children
                pairs.append((self.key("scene", span), self.name(tok)))
            elif kind == "units_decl":
                units = [(self.name(k), self.name(v)) for k, v in (s.children for s in part.children)]
                pairs.append((self.key("units", span), mapping(units, span)))
            elif kind == "physics_decl":
                pairs.append((self.key("physics", span), mapping([self.keyed(c) for c in part.children], span)))
            elif kind == "robot_decl":
                pairs.append((self.key("robot", span), self.robot(part)))
            elif kind == "object_decl":
                objects_span = objects_span or span
                objects.append(self.object(part))
        # `objects` is required even when empty; an empty list is spanned at the robot.
        span = objects_span or (pairs[-1][0].span if pairs else Span(self.filename, 1, 1))
        pairs.append((self.key("objects", span), seq(objects, span)))
        return mapping(pairs, Span(self.filename, 1, 1))

    def robot(self, tree: LarkTree) -> Node:
        name_tok, *items = tree.children
        pairs = [(self.key("name", self.at_token(name_tok)), self.name(name_tok))]
        pairs += [self.keyed(item) for item in items]
        return mapping(pairs, self.at_tree(tree))

    def object(self, tree: LarkTree) -> Node:
        name_tok, *items = tree.children
        entries: list[list[Any]] = [["name", self.at_token(name_tok), self.name(name_tok)]]
        pose: list[tuple[Node, Node]] = []
        gathered: dict[str, list[Any]] = {}
        for item in items:
            kind = str(item.data)
            if kind in _POSE_KEYS:
                if not pose:
                    entries.append(["pose", self.at_tree(item), pose])
                pose.append(self.keyed(item))
            elif kind in _GATHERED:
                key = _GATHERED[kind]
                if key not in gathered:
                    gathered[key] = []
                    entries.append([key, self.at_tree(item), gathered[key]])
                gathered[key].append(self.slot(item) if kind == "slot" else self.state(item))
            elif kind == "shape":
                entries.append([kind, self.at_tree(item), self.shape(item)])
            elif kind == "fixed":  # a bare keyword: true
                entries.append([kind, self.at_tree(item), scalar(True, self.at_tree(item))])
            else:  # actions, initial, mass
                k, v = self.keyed(item)
                entries.append([kind, k.span, v])
        pairs = []
        for key, span, value in entries:
            if key == "pose":
                value = mapping(value, span)
            elif key == "slots":
                value = seq(value, span)
            elif key == "states":
                value = mapping(value, span)
            pairs.append((self.key(key, span), value))
        return mapping(pairs, self.at_tree(tree))

    def slot(self, tree: LarkTree) -> Node:
        name_tok, spec, becomes = tree.children
        if spec is None and becomes is None:
            return self.name(name_tok)
        pairs = [(self.key("name", self.at_token(name_tok)), self.name(name_tok))]
        if spec is not None:
            fields = [self.keyed(f) for f in spec.children]
            spec_span = self.at_tree(spec)
            pairs.append((self.key(str(spec.data), spec_span), mapping(fields, spec_span)))
        if becomes is not None:
            pairs.append(self.keyed(becomes))
        return mapping(pairs, self.at_tree(tree))

    def shape(self, tree: LarkTree) -> Node:
        """`shape KIND field*` -> {kind, size | radius | height | offset | file | scale}."""
        kind_tok, *fields = tree.children
        pairs = [(self.key("kind", self.at_token(kind_tok)), self.name(kind_tok))]
        pairs += [self.keyed(f) for f in fields]
        return mapping(pairs, self.at_tree(tree))

    def state(self, tree: LarkTree) -> tuple[Node, Node]:
        """`state NAME { ... }` -> (name, map of `actions` and one gathered `slots` list)."""
        name_tok, *items = tree.children
        entries: list[tuple[Node, Node | list[Node]]] = []
        slots: list[Node] = []
        for item in items:
            if item is None:
                continue
            if item.data == "slot":
                if not slots:
                    entries.append((self.key("slots", self.at_tree(item)), slots))
                slots.append(self.slot(item))
            else:
                entries.append(self.keyed(item))
        pairs = [(k, seq(v, k.span) if isinstance(v, list) else v) for k, v in entries]
        return self.name(name_tok), mapping(pairs, self.at_tree(tree))


def _number_value(text: str) -> int | float:
    """An int when written as one, else a float (overflow gives inf: the validator rejects it)."""
    if any(c in text for c in ".eE"):
        return float(text)
    try:
        return int(text)
    except ValueError:  # more digits than Python converts: not a sane number anyway
        return float(text)


def _token(branch: Branch) -> Token:
    """The token the grammar puts here (a subtree would be a grammar change this module missed)."""
    if not isinstance(branch, Token):
        raise TypeError(f"expected a token, got a {branch.data!r} subtree")
    return branch


def to_node(tree: LarkTree, filename: str) -> Node:
    """The root map node of a parsed DSL file."""
    return _Builder(filename).root(tree)
