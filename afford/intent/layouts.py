"""Scene layouts for simulated datasets, and the trials an operator makes in them.

Robot base frame of PAPER.md: objects on a table around x 0.55-0.85, y −0.35..0.35,
z −0.05; the hand rests in front of the robot around x 0.4-0.5, z 0.1-0.2; every object
0.25-0.45 m from the hand's rest (brief). A fraction `hard` of layouts places one object
nearly behind another along the line of sight from the hand (within 10°), the case where
only the reach's extent, not its direction, tells them apart.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afford.intent.dataset import Trial
from afford.intent.operator import OPERATORS, OperatorParams, observe, plan_reach

NAMES = ("pot", "lid", "scoop", "cup", "bowl", "spoon", "jar", "pan", "knife", "plate",
         "box", "can")
DIST = (0.25, 0.45)  # [m] object distance from the hand's rest (brief)
MIN_SEPARATION = 0.08  # [m] between objects: they are solid things a few cm across


@dataclass(frozen=True)
class Space:
    """Where layouts put things [m]: object distance from the rest, and the boxes; the
    least distance between objects, and (if set) the space's own fraction of layouts with
    one object nearly behind another (else the caller's `hard`)."""

    dist: tuple[float, float] = DIST
    objects: tuple = ((0.55, 0.85), (-0.35, 0.35), (-0.06, -0.04))
    rest: tuple = ((0.40, 0.50), (-0.10, 0.10), (0.10, 0.20))
    separation: float = MIN_SEPARATION
    hard: float | None = None


# SPACES["wide"]: nearer and further objects, a wider table and shelves, for the shipped
# model's training (people do not all reach as far as this project's brief says).
# SPACES["desk"]: a desk task like the real reaches recorded on a desk (objects spread over
# it, a hand reach or so apart, none placed behind another): for evaluation beside the hard
# spaces.
SPACES = {
    "default": Space(),
    "wide": Space((0.15, 0.65), ((0.35, 1.05), (-0.6, 0.6), (-0.15, 0.15)),
                  ((0.30, 0.55), (-0.2, 0.2), (0.0, 0.3))),
    "desk": Space((0.25, 0.65), ((0.55, 1.00), (-0.55, 0.55), (-0.06, -0.04)),
                  ((0.35, 0.45), (-0.10, 0.10), (0.10, 0.20)), separation=0.22, hard=0.0),
}


@dataclass(frozen=True)
class Layout:
    """A hand rest point and named objects [m]."""

    rest: np.ndarray
    names: tuple[str, ...]
    objects: np.ndarray


def _in_range(rest, p, dist=DIST) -> bool:
    return dist[0] <= float(np.linalg.norm(p - rest)) <= dist[1]


def _draw(rng, box) -> np.ndarray:
    return np.array([rng.uniform(*r) for r in box])


def sample_layout(rng: np.random.Generator, n: int, hard: float = 0.2,
                  space: Space | None = None) -> Layout:
    """Draw a layout of n objects (rejection sampling; names from NAMES, then o12, o13, ...)."""
    sp = space or Space()
    hard = sp.hard if sp.hard is not None else hard
    names = tuple(NAMES[i] if i < len(NAMES) else f"o{i}" for i in range(n))
    for _ in range(1000):
        rest = _draw(rng, sp.rest)
        objs: list[np.ndarray] = []
        if n >= 2 and rng.uniform() < hard:
            pair = _behind_pair(rng, rest, sp.dist)
            if pair is not None:
                objs.extend(pair)
        tries = 0
        while len(objs) < n and tries < 500:
            tries += 1
            p = _draw(rng, sp.objects)
            if _in_range(rest, p, sp.dist) and all(np.linalg.norm(p - q) >= sp.separation for q in objs):
                objs.append(p)
        if len(objs) == n:
            order = rng.permutation(n)
            return Layout(rest, names, np.array([objs[i] for i in order]))
    raise ValueError(f"cannot place {n} objects with the layout constraints")


def _behind_pair(rng, rest, dist=DIST):
    """Two objects nearly on one ray from the rest point, 0.08+ m apart along it."""
    for _ in range(100):
        near = np.array([rng.uniform(0.55, 0.75), rng.uniform(-0.3, 0.3), -0.05])
        r0 = float(np.linalg.norm(near - rest))
        if not dist[0] <= r0 <= dist[1] - MIN_SEPARATION:
            continue
        u = (near - rest) / r0
        r1 = rng.uniform(r0 + MIN_SEPARATION, dist[1])
        jitter = rng.normal(0.0, 1.0, 3)
        jitter -= (jitter @ u) * u
        jitter *= np.tan(np.radians(rng.uniform(0, 10))) * r1 / max(np.linalg.norm(jitter), 1e-9)
        far = rest + r1 * u + jitter
        if -0.20 <= far[2] <= 0.05 and _in_range(rest, far, dist):
            return [near, far]
    return None


def reach_tasks(rng: np.random.Generator, layouts: int, trials: int, n_objects, hard: float, sp: Space,
                op: OperatorParams):
    """(layout index, layout, target index, start, goal) of every reach, drawn from `rng` in
    the order the datasets have always used: targets cycle through each layout's objects."""
    for li in range(layouts):
        n = n_objects if isinstance(n_objects, int) else int(rng.integers(n_objects[0], n_objects[1] + 1))
        lay = sample_layout(rng, n, hard, sp)
        first = int(rng.integers(n))
        for k in range(trials):
            i = (first + k) % n
            start = lay.rest + rng.normal(0.0, 0.01, 3)  # the rest is never quite the same
            goal = lay.objects[i] + np.array([0, 0, rng.uniform(*op.approach_height)])
            goal = goal + rng.normal(0.0, op.endpoint, 3)
            yield li, lay, i, start, goal


def simulate_trials(layouts: int, trials: int, seed: int, n_objects=3,
                    operator: OperatorParams | str = "default", hard: float = 0.2,
                    space: Space | str = "default") -> list[Trial]:
    """`layouts` layouts x `trials` reaches each; targets cycle through the objects.

    Args:
        n_objects: objects per layout: an int, or (lo, hi) drawn per layout.
        operator: an OperatorParams or the name of a preset in OPERATORS.
        space: a Space or the name of one in SPACES.
    """
    sp = SPACES[space] if isinstance(space, str) else space
    op = OPERATORS[operator] if isinstance(operator, str) else operator
    rng = np.random.default_rng(seed)
    out = []
    for li, lay, i, start, goal in reach_tasks(rng, layouts, trials, n_objects, hard, sp, op):
        reach = plan_reach(rng, start, goal, op)
        t, x, info = observe(rng, reach, op)
        meta = {"layout": li, "onset": round(reach.onset + info["latency"], 4),
                "duration": round(reach.duration, 4), "sigma": round(info["sigma"], 5),
                "corrected": bool(reach.sub_duration > 0)}
        out.append(Trial(lay.names[i], lay.names, lay.objects.copy(), t, x, meta))
    return out
