"""Detecting grasp, release, leave and done from one tick's signals (docs/runtime.md).

The rules, per kind of state (the gripper is closed when its value is >= 0.5):
- action, ACTION(X): `grasp` when the gripper closes (open at the previous tick, closed
  now) with the end effector within `grasp_tol` of the fixture's goal; `leave` when the
  operator's reference is out of the fixture after having been in it during this state, or
  (never having entered: an intention from a classifier can come early) when it has moved
  `away_margin` farther from the goal than it was on entering the state.
  Closing the gripper farther than `grasp_tol` from the goal gives a refused `grasp` whose
  reason says how far it was.
- contact action, ACTION(X) of a robot action that does not carry (press, push, pull):
  `done` (reason "complete") once the end effector has stayed within `goal_tol` of the
  fixture's goal for `dwell` seconds: the press is held, the handle pulled to its end; the
  gripper plays no part. `leave` as for any action state.
- holding, FREE_MOTION(X): `release` when the gripper is open.
- interaction, INTERACTION(X, Y): `done` when the gripper opens (reason "complete" when the
  controlled point is at the goal within `goal_tol`, "abandoned" elsewhere: the object is let
  go either way, and the next tick's open gripper gives `release`), or when the reference
  leaves the fixture by the same rule as `leave` (reason "left"; X is still held).
- free_motion: nothing here; intentions come from the IntentSource.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from afford.constraints import Constraint

CLOSED = 0.5  # gripper value at and above which the gripper is closed


@dataclass(frozen=True)
class Event:
    """One event: its trigger, target node (intentions), why, and whether it was applied."""

    trigger: str
    target: str | None = None
    reason: str = ""
    applied: bool = True

    def __str__(self) -> str:
        s = self.trigger if self.target is None else f"{self.trigger}:{self.target}"
        return s if self.applied else f"!{s}"


@dataclass(frozen=True)
class Tolerances:
    """The event rules' thresholds [m]."""

    grasp_tol: float = 0.03
    goal_tol: float = 0.03
    away_margin: float = 0.05
    dwell: float = 0.25  # [s] a contact action is done after this long at its slot point


class EventDetector:
    """Per-state memory for the rules above: whether the fixture was entered, the entry distance."""

    def __init__(self, tol: Tolerances = Tolerances()):
        self.tol = tol
        self.enter(constraint=None, ref=None)

    def enter(self, constraint: Constraint | None, ref: np.ndarray | None) -> None:
        """Call on entering a state, with its fixture and the reference at that tick."""
        self._entered = False
        self._d0 = math.inf
        self._at_since: float | None = None
        if constraint is not None and ref is not None:
            self._entered = constraint.inside(ref)
            self._d0 = float(np.linalg.norm(ref - constraint.goal))

    def _left(self, c: Constraint, ref: np.ndarray) -> bool:
        if c.inside(ref):
            self._entered = True
            return False
        if not c.left(ref):  # a region's margin: out of the box but not yet away
            return False
        if self._entered:
            return True
        return float(np.linalg.norm(ref - c.goal)) > self._d0 + self.tol.away_margin

    def detect(self, kind: str, c: Constraint | None, ref: np.ndarray, ee: np.ndarray,
               closed: bool, was_closed: bool, t: float = 0.0) -> Event | None:
        """The event this tick gives, if any (at most one); `kind` "contact" for a contact action.

        A refused event (`applied=False`) is a diagnosis, never offered to the machine.
        """
        if kind == "action":
            if closed and not was_closed:
                if c is None or c.at_goal(ee, self.tol.grasp_tol):
                    return Event("grasp", reason="closed at the grasp point")
                d = float(np.linalg.norm(ee - c.goal))
                return Event("grasp", c.node, f"closed {d * 100:.1f} cm from the grasp point of {c.node}, "
                             f"outside its capture zone ({self.tol.grasp_tol * 100:.1f} cm)", applied=False)
            if c is not None and self._left(c, ref):
                return Event("leave", reason="left the funnel")
        elif kind == "contact":
            if c is not None and c.at_goal(ee, self.tol.goal_tol):
                if self._at_since is None:
                    self._at_since = t
                elif t - self._at_since >= self.tol.dwell - 1e-9:
                    return Event("done", reason="complete")
            else:
                self._at_since = None
            if c is not None and self._left(c, ref):
                return Event("leave", reason="left the funnel")
        elif kind == "holding":
            if not closed:
                return Event("release", reason="gripper open")
        elif kind == "interaction":
            if not closed:
                at = c is None or c.at_goal(ee, self.tol.goal_tol)
                return Event("done", reason="complete" if at else "abandoned")
            if c is not None and self._left(c, ref):
                return Event("done", reason="left")
        return None
