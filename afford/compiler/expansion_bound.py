"""The bound on what a scene expands into, checked by counting before anything is built."""

from __future__ import annotations

from collections import Counter

from afford.errors import Diagnostic, SceneError, Span
from afford.scene.limits import LABELS_PER_EDGE, MAX_EDGES
from afford.scene.model import Scene, SceneObject


def count_edges(scene: Scene, max_edges: int = MAX_EDGES) -> int:
    """The number of affordance edges of `scene`, without building the graph.

    Raises SceneError at the action that takes the count past `max_edges`: the message
    names the bound and how to raise it. Linear in the number of actions and slots, which
    `count_node_labels` bounds first.
    """
    count_node_labels(scene, LABELS_PER_EDGE * max_edges)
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


def count_node_labels(scene: Scene, max_labels: int) -> int:
    """The actions and slots of every graph node, counted from the objects before any node is
    made: each state of an object repeats the object's shared actions and slots, so a few
    kilobytes of states and labels can ask for millions. SceneError at the object that takes
    the count past `max_labels`."""
    total = len(scene.robot.actions)
    for obj in scene.objects:
        shared = len(obj.actions) + len(obj.slots)
        total += sum(shared + len(s.actions) + len(s.slots) for s in obj.states) if obj.states else shared
        if total > max_labels:
            span = obj.span or Span(scene.source or "<scene>", 1, 1)
            raise SceneError([Diagnostic(span, too_many_labels(obj, max_labels))])
    return total


def too_many_labels(obj: SceneObject, max_labels: int) -> str:
    states = (f" (its {len(obj.states)} states each repeat its {len(obj.actions)} actions and "
              f"{len(obj.slots)} slots)") if obj.states else ""
    return (f"with object '{obj.name}' the scene's graph nodes hold more than {max_labels} actions and slots "
            f"in all{states}; give fewer states or labels, or, if the scene is meant to be this large, raise "
            f"the bound with --max-edges N (it allows {LABELS_PER_EDGE} actions and slots per edge; "
            "afford.scene.limits.LABELS_PER_EDGE)")
