"""Read a YAML scene into the spanned tree, safely: no tags that build objects, bounded size.

PyYAML's marks are 0-based; they become 1-based here, once, like lark's.
"""

from __future__ import annotations

import yaml
import yaml.constructor

from afford.errors import Diagnostic, SceneError, Span
from afford.limits import MAX_DEPTH, MAX_NODES
from afford.tree import Node, Quantity, mapping, scalar, seq

# The only tags a scene may use: the core schema's. Anything else (!!python/object, !custom)
# is refused before any construction happens.
_ALLOWED_TAGS = {
    "tag:yaml.org,2002:" + t for t in ("str", "int", "float", "bool", "null", "seq", "map")
}


def _span(filename: str, mark) -> Span:
    return Span(filename, mark.line + 1, mark.column + 1)


def _fail(filename: str, mark, message: str) -> SceneError:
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
    count = 0
    for event in yaml.parse(text, Loader=yaml.SafeLoader):
        if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
            depth += 1
            if depth > MAX_DEPTH:
                raise _fail(filename, event.start_mark, f"nested more than {MAX_DEPTH} levels deep; a scene nests at most 6")
        elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
            depth -= 1
        count += 1
        if count > MAX_NODES:
            raise _fail(filename, event.start_mark, f"more than {MAX_NODES} YAML nodes; too large for a scene")


class _Converter:
    """yaml nodes -> afford.tree nodes, counting every visit so aliases cannot explode."""

    def __init__(self, filename: str):
        self.filename = filename
        self.visits = 0
        self.constructor = yaml.constructor.SafeConstructor()

    def convert(self, node: yaml.Node, depth: int = 0) -> Node:
        self.visits += 1
        span = _span(self.filename, node.start_mark)
        if self.visits > MAX_NODES:
            raise SceneError([Diagnostic(span, f"aliases expand to more than {MAX_NODES} nodes (an alias bomb?); write the scene out plainly")])
        if depth > MAX_DEPTH:
            raise SceneError([Diagnostic(span, f"nested more than {MAX_DEPTH} levels deep (through aliases)")])
        if node.tag not in _ALLOWED_TAGS:
            if node.tag == "tag:yaml.org,2002:merge" or (isinstance(node, yaml.ScalarNode) and node.value == "<<"):
                raise SceneError([Diagnostic(span, "YAML merge keys ('<<') are not supported; write the fields out")])
            raise SceneError([Diagnostic(span, f"YAML tag '{node.tag}' is not allowed in a scene; use plain values")])
        if isinstance(node, yaml.MappingNode):
            pairs = [(self.convert(k, depth + 1), self.convert(v, depth + 1)) for k, v in node.value]
            return mapping(pairs, span)
        if isinstance(node, yaml.SequenceNode):
            return seq([self.convert(item, depth + 1) for item in node.value], span)
        value = self.constructor.construct_object(node)
        if isinstance(value, str):
            q = _quantity(value)
            if q is not None:
                return scalar(q, span)
        return scalar(value, span)


_UNITS = ("mm", "cm", "m", "deg", "rad")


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
        _check_depth(text, filename)
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as err:
        raise _yaml_error(filename, err) from None
    except RecursionError:
        raise SceneError([Diagnostic(Span(filename, 1, 1), "nested too deeply")]) from None
    if root is None:
        raise SceneError([Diagnostic(Span(filename, 1, 1), "the file is empty; a scene starts with 'afford: 1'")])
    return _Converter(filename).convert(root)
