"""Read a YAML scene into the spanned tree, safely: no tags that build objects, bounded size.

PyYAML's marks are 0-based; they become 1-based here, once, like lark's.
"""

from __future__ import annotations

import re
from typing import Any

import yaml
import yaml.constructor

from afford.errors import Diagnostic, SceneError, Span
from afford.scene.limits import MAX_ALIAS_NODES, MAX_DEPTH, MAX_NODES
from afford.scene.spanned_tree import Node, Quantity

# libyaml's loader when present (much faster on large scenes), the same safe semantics.
_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

# The only tags a scene may use: the core schema's. Anything else (!!python/object, !custom)
# is refused before any construction happens.
_ALLOWED_TAGS = {
    "tag:yaml.org,2002:" + t for t in ("str", "int", "float", "bool", "null", "seq", "map")
}


def _span(filename: str, mark: Any) -> Span:  # a yaml Mark (pure-Python or libyaml's)
    return Span(filename, mark.line + 1, mark.column + 1)


def _fail(filename: str, mark: Any, message: str) -> SceneError:
    span = _span(filename, mark) if mark is not None else Span(filename, 1, 1)
    return SceneError([Diagnostic(span, message)])


def _yaml_error(filename: str, err: yaml.YAMLError) -> SceneError:
    mark = getattr(err, "problem_mark", None) or getattr(err, "context_mark", None)
    problem = getattr(err, "problem", None) or str(err)
    context = getattr(err, "context", None)
    message = f"YAML syntax: {problem}" + (f" ({context})" if context else "")
    return _fail(filename, mark, message)


def _check_depth(text: str, filename: str) -> None:
    """Walk the event stream (iterative, cheap) to bound nesting before composing (recursive)."""
    depth = 0
    for count, event in enumerate(yaml.parse(text, Loader=_LOADER), start=1):
        if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
            depth += 1
            if depth > MAX_DEPTH:
                raise _fail(filename, event.start_mark, f"nested more than {MAX_DEPTH} levels deep; a scene nests at most 6")
        elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
            depth -= 1
        if count > MAX_NODES:
            raise _fail(filename, event.start_mark, f"more than {MAX_NODES} YAML nodes; too large for a scene")


class _Converter:
    """yaml nodes -> afford.scene.spanned_tree nodes, counting every visit so aliases cannot explode."""

    def __init__(self, filename: str):
        self.filename = filename
        self.visits = 0  # nodes made, aliases expanded: bounded by MAX_NODES
        self.seen: set[int] = set()
        self.repeats = 0  # visits of a node already converted: only aliases do that
        self.constructor = yaml.constructor.SafeConstructor()

    def convert(self, node: yaml.Node, depth: int = 0) -> Node:
        self.visits += 1
        mark = node.start_mark
        span = Span(self.filename, mark.line + 1, mark.column + 1)
        if id(node) in self.seen:
            self.repeats += 1
            if self.repeats > MAX_ALIAS_NODES:
                raise SceneError([Diagnostic(span, f"aliases expand to more than {MAX_ALIAS_NODES} extra nodes (an alias bomb?); write the scene out plainly")])
        else:
            self.seen.add(id(node))
        if self.visits > MAX_NODES:
            raise SceneError([Diagnostic(span, f"more than {MAX_NODES} values; a scene may hold at most {MAX_NODES}")])
        if depth > MAX_DEPTH:
            raise SceneError([Diagnostic(span, f"nested more than {MAX_DEPTH} levels deep; a scene nests at most 6")])
        if node.tag not in _ALLOWED_TAGS:
            if node.tag == "tag:yaml.org,2002:merge" or (isinstance(node, yaml.ScalarNode) and node.value == "<<"):
                raise SceneError([Diagnostic(span, "YAML merge keys ('<<') are not supported; write the fields out")])
            raise SceneError([Diagnostic(span, f"YAML tag '{node.tag}' is not allowed in a scene; use plain values")])
        if isinstance(node, yaml.MappingNode):
            down = depth + 1
            return Node("map", tuple((self.convert(k, down), self.convert(v, down)) for k, v in node.value), span)
        if isinstance(node, yaml.SequenceNode):
            down = depth + 1
            return Node("seq", tuple(self.convert(item, down) for item in node.value), span)
        if not isinstance(node, yaml.ScalarNode):  # composed from safe events: no other kind
            raise SceneError([Diagnostic(span, "a YAML node that is neither a map, a list nor a value; use plain maps, lists and values")])
        value = self._scalar(node)
        if isinstance(value, str) and value[-1:] in _UNIT_ENDINGS:
            q = _quantity(value)
            if q is not None:
                return Node("scalar", q, span)
        return Node("scalar", value, span)

    def _scalar(self, node: yaml.ScalarNode) -> Any:
        """The scalar's value by its resolved tag; plain forms fast, YAML's odd forms by the safe constructor."""
        tag = node.tag[18:]
        if tag == "str":
            if not node.style and _YAML12_FLOAT.match(node.value):  # plain (unquoted): style None or ""
                return float(node.value)  # YAML 1.1 wants "1.0e-3"; 1e-3 is a number to any reader
            return node.value
        if tag in ("int", "float") and len(node.value) > 100:
            mark = node.start_mark
            raise SceneError([Diagnostic(Span(self.filename, mark.line + 1, mark.column + 1),
                                         f"a number of {len(node.value)} characters is not a coordinate; write it plainly")])
        try:
            if tag == "int":
                return int(node.value)
            if tag == "float":
                return float(node.value)
        except ValueError:
            pass
        try:
            return self.constructor.construct_object(node)
        except (ValueError, OverflowError, yaml.YAMLError) as err:
            mark = node.start_mark
            raise SceneError([Diagnostic(Span(self.filename, mark.line + 1, mark.column + 1),
                                         f"cannot read the value {node.value[:30]!r}: {err}; write a plain number or a quoted text")]) from None


# YAML 1.2's float (core schema): PyYAML reads YAML 1.1, where 1e-3 and 1.5e3 (no dot, or no
# sign after the e) are strings; to a person, and to YAML 1.2, they are numbers
_YAML12_FLOAT = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?\Z")
_UNITS = ("mm", "cm", "m", "deg", "rad")
_UNIT_ENDINGS = ("m", "g", "d")


def _quantity(text: str) -> Quantity | None:
    """`"8 cm"` in a YAML file means what `8 cm` means in the DSL."""
    parts = text.strip().split()
    if len(parts) != 2 or parts[1] not in _UNITS:
        return None
    try:
        return Quantity(float(parts[0]), parts[1])
    except ValueError:
        return None


def parse_yaml(text: str, filename: str) -> Node:
    """Parse YAML text into the spanned tree; raise SceneError on any problem."""
    try:
        root = yaml.compose(text, Loader=_LOADER)
    except yaml.YAMLError as err:
        raise _yaml_error(filename, err) from None
    except RecursionError:
        # Composing recurses; walk the (iterative) event stream to say where it got too deep.
        try:
            _check_depth(text, filename)
        except yaml.YAMLError as err:
            raise _yaml_error(filename, err) from None
        raise SceneError([Diagnostic(Span(filename, 1, 1), f"nested more than {MAX_DEPTH} levels deep; a scene nests at most 6")]) from None
    if root is None:
        raise SceneError([Diagnostic(Span(filename, 1, 1), "the file is empty; a scene starts with 'afford: 1'")])
    return _Converter(filename).convert(root)
