"""The supervisor at a time of a log, rebuilt by replaying the log's inputs up to it.

A simulate or session log records each tick's operator reference (`ref_*`, the hand as the
supervisor took it), gripper, tracking gaps (a `gap` event) and, in a simulate log, the
objects' states (`world`). Fed to a fresh supervisor of the log's scene, tick by tick, they
rebuild what the log's supervisor knew at T, its intention source's hold times included,
which the recorded columns alone do not hold; the logged `state` column checks the rebuild.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from afford.errors import DataError
from afford.runtime.sample_check import GAP
from afford.runtime.supervisor import Supervisor
from afford.sim.progress import progress_bar
from afford.untrusted.shown_name import shown
from afford.viewer.log_track import LogTrack

DEFAULT_DT = 0.01
EE_AGREES = 1e-3  # [m] the rebuilt end effector within this of the logged one agrees


@dataclass(frozen=True, eq=False)
class LogMoment:
    """The supervisor rebuilt at a log row.

    Attributes:
        supervisor: after the replayed ticks (ask it `explain()`, `snapshot()`, ...).
        index: the log row replayed last; t its time [s]; logged_state that row's `state`.
        first_difference: (time [s], rebuilt state, logged state) of the first row where the
            rebuilt state left the log's, or None when they agree on every row replayed.
        ee_gap: |rebuilt end effector − logged one| at the row [m].
    """

    supervisor: Supervisor
    index: int
    t: float
    logged_state: str
    first_difference: tuple[float, str, str] | None
    ee_gap: float


def log_period(track: LogTrack) -> float:
    """The log's control period [s]: its median tick spacing (0.01 s for a one-row log)."""
    steps = np.diff(track.t)
    steps = steps[steps > 0]
    return float(np.median(steps)) if len(steps) else DEFAULT_DT


def check_scene(track: LogTrack, sup: Supervisor, scene: str) -> None:
    """DataError unless every state and stateful object the log names is in the scene."""
    unknown = sorted(set(track.state) - set(sup.spec.by_name))
    objects = set().union(*track.world) if track.world is not None else set()
    strangers = sorted(objects - set(sup.object_states))
    if unknown or strangers:
        what = (f"states {', '.join(map(shown, unknown))}" if unknown
                else f"stateful objects {', '.join(map(shown, strangers))}")
        raise DataError(f"{what} are not in {shown(scene)}; give --scene the scene the log was made with",
                        file=track.source)


def row_at(track: LogTrack, t: float) -> int:
    """The last row at or before t; DataError when t lies outside the log's span."""
    first, last = float(track.t[0]), float(track.t[-1])
    if not (math.isfinite(t) and first - 1e-9 <= t <= last + 1e-9):
        raise DataError(f"--at {t:g} is outside the log, which runs from {first:.2f} s to {last:.2f} s; "
                        "give a time in that span", file=track.source)
    return track.index_at(t + 1e-9)


def replay_to(sup: Supervisor, track: LogTrack, index: int, progress: bool = False,
              poses: Sequence[Mapping[str, np.ndarray]] | None = None) -> LogMoment:
    """Reset `sup` and feed it the log's rows 0..index (hand, gripper, gaps, object states
    and, from a physics log, the measured poses: afford.sim.logged_poses)."""
    sup.reset()
    feed = _PoseFeed(sup, poses) if poses else None
    first_difference = None
    bar = progress_bar(index + 1, "replaying the log", progress)
    try:
        for k in range(index + 1):
            t = float(track.t[k])
            seen = _observed(sup, track, k)
            hand = GAP if any(e.lstrip("!") == "gap" for e in track.events[k]) else track.ref[k]
            r = sup.step(t, hand, float(track.gripper[k]), states=seen or None)
            if feed is not None:
                feed.tick(k)
            late = _differing(sup.object_states, track, k)
            if late:  # changed by this tick's own event in the log: seen once the event is in
                sup.observe_states(late, t)
            if first_difference is None and r.state != track.state[k]:
                first_difference = (t, r.state, track.state[k])
            bar.update(1)
    finally:
        bar.render_finish()
    return LogMoment(sup, index, float(track.t[index]), track.state[index], first_difference,
                     float(np.linalg.norm(sup.ee - track.ee[index])))


class _PoseFeed:
    """The measured poses given after each tick, as the physics replay gives them: those that
    moved, with the supervisor putting nothing down itself."""

    def __init__(self, sup: Supervisor, poses: Sequence[Mapping[str, np.ndarray]]):
        from afford.physics.feedback import nodes_of

        self.sup, self.poses = sup, poses
        sup.put_down = False
        self.nodes = nodes_of(poses[0], sup.objects)
        self.sent: dict[str, np.ndarray] = {}

    def tick(self, k: int) -> None:
        from afford.physics.feedback import MOVED

        moved: dict[str, np.ndarray] = {}
        for name, T in self.poses[k].items():
            before = self.sent.get(name)
            if before is None or np.abs(T - before).max() > MOVED:
                moved.update(dict.fromkeys(self.nodes[name], T))
                self.sent[name] = T
        if moved:
            self.sup.update_poses(moved)


def _differing(states: Mapping[str, str], track: LogTrack, k: int) -> dict[str, str]:
    if track.world is None:
        return {}
    return {obj: st for obj, st in track.world[k].items() if states.get(obj) != st}


def _observed(sup: Supervisor, track: LogTrack, k: int) -> dict[str, str]:
    """The object states the log shows changed at row k without an event of that row: seen.

    A change with an applied event on the row may be that event's declared effect; it is
    handed over after the tick instead, if the tick did not make it itself."""
    if any(not e.startswith("!") and e.split(":")[0] not in ("gap", "hold") for e in track.events[k]):
        return {}
    return _differing(sup.object_states, track, k)


def rebuild(sup: Supervisor, track: LogTrack, t: float, scene: str, progress: bool = False) -> LogMoment:
    """The supervisor at time t of the log (check_scene, row_at, replay_to with the log's
    measured poses, if it has them)."""
    from afford.sim.logged_poses import read_logged_poses

    check_scene(track, sup, scene)
    index = row_at(track, t)
    poses = read_logged_poses(track.source) if track.source else None
    if poses is not None:
        strangers = sorted(set(poses[0]) - {n.split(".")[0] for n in sup.objects})
        if strangers:
            raise DataError(f"objects {', '.join(map(shown, strangers))} are not in {shown(scene)}; give "
                            "--scene the scene the log was made with", file=track.source)
    return replay_to(sup, track, index, progress, poses)


def supervisor_for(spec: Any, track: LogTrack, arm: str | None = None, intent: Any = None) -> Supervisor:
    """A supervisor of the scene `spec` ticking at the log's period."""
    return Supervisor(spec, arm=arm, intent=intent, dt=log_period(track))
