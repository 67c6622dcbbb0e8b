"""The bound on what a scene expands into, checked by counting before anything is built."""

from __future__ import annotations

from collections import Counter

from afford.errors import Diagnostic, SceneError, Span
from afford.scene.limits import MAX_EDGES
from afford.scene.model import Scene


def count_edges(scene: Scene, max_edges: int = MAX_EDGES) -> int:
    """The number of affordance edges of `scene`, without building the graph.

    Raises SceneError at the action that takes the count past `max_edges`: the message
    names the bound and how to raise it. Linear in the number of actions and slots.
    """
    facets = [f for obj in scene.objects for f in obj.facets()]
    accepting: Counter[str] = Counter()
    own: list[set[str]] = []
    for facet in facets:
        labels = {s.label for s in facet.slots}
        accepting.update(labels)
        own.append(labels)
    robot = scene.robot
    sources: list[tuple[tuple[str, ...], tuple[Span, ...], set[str]]] = [(robot.actions, robot.action_spans, set())]
    sources += [(f.actions, f.action_spans, o) for f, o in zip(facets, own)]
    total = 0
    for actions, spans, mine in sources:
        for i, label in enumerate(actions):
            total += accepting[label] - (label in mine)  # no edge from a node to itself
            if total > max_edges:
                span = spans[i] if i < len(spans) else Span(scene.source or "<scene>", 1, 1)
                raise SceneError([Diagnostic(span, too_many_edges(label, max_edges))])
    return total


def too_many_edges(label: str, max_edges: int) -> str:
    return (f"with the action '{label}' the scene expands into more than {max_edges} affordance edges "
            "(objects that act on many others multiply: edges grow as actions x matching slots); "
            "give fewer objects that act on each other, or, if the scene is meant to be this large, "
            f"raise the bound with --max-edges N (afford compile, check, viz; default {MAX_EDGES}, "
            "afford.scene.limits.MAX_EDGES)")
