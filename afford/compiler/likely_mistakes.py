"""Warnings for scenes that are valid but probably wrong: an object out of reach, funnels that
overlap, a state change that leaves the hand inside another funnel.

The funnels are placed in the base frame as the compiler places them (fixtures.funnel_spec)
and tested with the run time's own `Funnel.inside`, so a warning says what a run would do.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from afford.compiler.affordance_graph import facets
from afford.compiler.fixtures import funnel_spec
from afford.constraints.funnel import Funnel as PlacedFunnel
from afford.errors import Diagnostic, Span
from afford.robots import reach_of
from afford.scene.model import Facet, Region, Scene, SceneObject, Slot
from afford.scene.model import Funnel as SlotFunnel

MAX_PAIRED_FUNNELS = 400  # beyond this many funnels the pairwise overlap test is skipped
SAMPLES_ALONG = 9  # points along a funnel's axis, mouth to tip, tested against the other funnel
SAMPLES_AROUND = 8  # points on the rim at each of them


@dataclass(frozen=True)
class _Placed:
    obj: SceneObject
    state: str | None
    slot: Slot
    funnel: PlacedFunnel

    @property
    def span(self) -> Span | None:
        return self.slot.fixture_span or self.slot.span

    @property
    def name(self) -> str:
        where = f"{self.obj.name}.{self.state}" if self.state else self.obj.name
        return f"'{self.slot.label}' of {where}"


def likely_mistakes(scene: Scene) -> list[Diagnostic]:
    """The scene's likely mistakes as warnings: out of reach, then overlaps, then state changes."""
    out = _beyond_reach(scene)
    placed = _placed_funnels(scene)
    out += _overlaps(placed)
    out += _caught_after_change(scene, placed)
    return out


def _beyond_reach(scene: Scene) -> list[Diagnostic]:
    reach = None if scene.robot.urdf is not None else reach_of(scene.robot.name)  # an own URDF: unknown
    if reach is None:
        return []
    hint = " (`units: {length: cm}`)" if scene.length_unit == "m" else ""
    out = []
    for obj in scene.objects:
        d = math.dist(obj.pose.position, (0.0, 0.0, 0.0))
        if d > reach:
            out.append(Diagnostic(obj.pose.span or obj.span, f"object '{obj.name}' is beyond the robot's reach "
                                  f"({d:.3g} m from the base; reach about {reach:.2f} m): are its units right?{hint}",
                                  "warning"))
    return out


def _place(obj: SceneObject, facet: Facet, slot: Slot) -> PlacedFunnel:
    spec = funnel_spec(facet.id, slot.label, slot.approach or SlotFunnel(), obj.pose)
    return PlacedFunnel(point=np.array(spec["point"]), frame=np.array(spec["frame"]), radius=spec["radius"],
                        depth=spec["depth"], node=facet.id, label=slot.label)


def _goal(obj: SceneObject, facet: Facet, slot: Slot) -> np.ndarray:
    """Where the hand is when the slot's action completes: its funnel's tip or its region's centre."""
    c = slot.constraint
    if isinstance(c, Region):
        centre: np.ndarray = np.asarray(obj.pose.position) + obj.pose.rotation() @ np.asarray(c.center)
        return centre
    return _place(obj, facet, slot).point


def _placed_funnels(scene: Scene) -> list[_Placed]:
    by_name = {o.name: o for o in scene.objects}
    out = []
    for facet in facets(scene):
        obj = by_name[facet.object]
        for slot in facet.slots:
            if slot.region is None:
                out.append(_Placed(obj, facet.state, slot, _place(obj, facet, slot)))
    return out


def _samples(f: PlacedFunnel) -> np.ndarray:
    """Points of the funnel's cylinder of approach, goal to depth, on the axis and rim (N x 3)."""
    turns = np.linspace(0.0, 2.0 * math.pi, SAMPLES_AROUND, endpoint=False)
    rim = np.outer(np.cos(turns), f.frame[:, 0]) + np.outer(np.sin(turns), f.frame[:, 1])
    ring = np.vstack([np.zeros(3), f.radius * rim])
    along = np.outer(np.linspace(0.0, f.depth, SAMPLES_ALONG), f.axis) + f.point
    out: np.ndarray = (along[:, None, :] + ring[None, :, :]).reshape(-1, 3)
    return out


def _any_in_front(f: PlacedFunnel, xs: np.ndarray) -> bool:
    """Any of `xs` inside `f` (Funnel.inside's test, for many points at once) and not behind its
    goal: where an approach through its mouth puts the hand."""
    a = (xs - f.point) @ f.frame
    lateral = a[:, 0] ** 2 + a[:, 1] ** 2 <= f.radius * f.radius
    return bool(np.any(lateral & (a[:, 2] <= f.depth) & (a[:, 2] >= 0.0)))


def _at(s: Span | None) -> str:
    return f" (line {s.line}:{s.col})" if s else ""


def _overlaps(placed: list[_Placed]) -> list[Diagnostic]:
    if len(placed) > MAX_PAIRED_FUNNELS:
        return [Diagnostic(placed[MAX_PAIRED_FUNNELS].span, f"{len(placed)} funnels: the test for overlapping "
                                                            f"funnels is skipped beyond {MAX_PAIRED_FUNNELS}", "warning")]
    if len(placed) < 2:
        return []
    # each funnel's cylinder lies in a ball about its middle: two balls apart, no sampling
    middles = np.array([p.funnel.point + 0.5 * p.funnel.depth * p.funnel.axis for p in placed])
    balls = np.array([math.hypot(p.funnel.radius, 0.5 * p.funnel.depth) for p in placed])
    near = np.linalg.norm(middles[:, None, :] - middles[None, :, :], axis=2) <= balls[:, None] + balls[None, :]
    samples = [_samples(p.funnel) for p in placed]
    out = []
    for i, b in enumerate(placed):
        for j in np.flatnonzero(near[i, :i]):
            a = placed[j]
            if a.obj is b.obj and a.state != b.state:
                continue  # two states of one object (or a shared slot in each) are never offered together
            if _any_in_front(b.funnel, samples[j]) or _any_in_front(a.funnel, samples[i]):
                out.append(Diagnostic(b.span, f"the funnel of {b.name} overlaps the funnel of {a.name}{_at(a.span)}: "
                                              "the hand can be inside both; move one or narrow it", "warning"))
                break
    return out


def _caught_after_change(scene: Scene, placed: list[_Placed]) -> list[Diagnostic]:
    out = []
    for obj in scene.objects:
        for state in obj.states:
            for slot in obj.slots + state.slots:
                if slot.becomes is None or slot.becomes == state.name:
                    continue
                facet = next(f for f in obj.facets() if f.state == state.name)
                goal = _goal(obj, facet, slot)
                for p in placed:
                    if p.obj is obj and p.state == slot.becomes and p.slot is not slot and p.funnel.inside(goal):
                        out.append(Diagnostic(p.span, f"after '{slot.label}'{_at(slot.span)} makes '{obj.name}' "
                                                      f"'{slot.becomes}', the hand at its goal is inside the funnel of "
                                                      f"{p.name}, which catches it at once; move that funnel or shorten it",
                                              "warning"))
    return out
