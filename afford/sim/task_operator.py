"""A scripted operator for any scene: a task ("grasp lid; cover pot; release") -> a recording.

The operator is the experiment's (afford.sim.experiment): each approach is a `LoopOperator`
(a minimum-jerk primary reach that undershoots and scatters, then corrections made from
what the operator sees of the real gripper), seen by the `Tracker` (Kinect latency, noise,
tremor, outliers, dropouts), in closed loop with a Supervisor (fixtures on, the geometric
intention) so that every step starts where the last really ended. Between approaches the
hand moves by plain minimum-jerk reaches: up out of the last place, over to the entry of
the next fixture.

A step is `VERB OBJECT` or `release`:
- a robot action on an object (`grasp lid`, `press button`, `pull drawer`): into the
  object's slot funnel, then close the gripper (grasp) or stay at the slot point (a contact
  action: the supervisor's dwell ends it);
- a held object's action on another (`cover pot`, `unlock lock`): into the target's fixture
  with the held object, then open the gripper there (the interaction is done, the object let go);
- `release`: open the gripper where the hand is (if something is held), then lift.
A stateful object is named by its object name: the step acts on the node of its current state.

The recording is what the tracker gave the supervisor, at the tracker's ~30 Hz: `afford
simulate` on it replays the same run (the replay interpolates between samples, so events
can move by a tick or two).
"""

from __future__ import annotations

import csv
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from afford.constraints import Funnel
from afford.errors import DataError, InputError
from afford.intent.operator import min_jerk
from afford.sim.experiment.operator_loop import Draws, LoopOperator
from afford.sim.experiment.params import ExperimentParams
from afford.sim.experiment.success import DwellMonitor
from afford.sim.experiment.tracker import Tracker
from afford.sim.task_refusal import refusal
from afford.untrusted.file_failure import cannot_write

MAX_STEPS = 50
MAX_STEP_TIME = 20.0  # [s] a step not done by then is reported with what the supervisor waits for
ENTRY = 0.12  # [m] where an approach starts: this far out along the funnel axis (at most depth/2)
LIFT = 0.10  # [m] the hand lifts this much after each step
SPEED = 0.35  # [m/s] mean speed of the transfer reaches
SETTLE = 0.4  # [s] a pause before each approach, as a person steadies the hand
GRIPPER_TICKS = 30  # ticks the gripper is kept at its new value before the hand moves on
LET_GO_TICKS = 3  # after opening the gripper the hand lifts at once, as people do
NOISE = ("low", "kinect")


def tracking_params(params: ExperimentParams, noise: str) -> ExperimentParams:
    """"kinect": the experiment's tracker as it is (3-10 mm noise, outliers, dropouts);
    "low" (the default): a steady tracker, 2-3 mm noise and no outliers or dropouts, so a
    scripted run shows the scene's behaviour rather than the tracker's faults."""
    if noise == "kinect":
        return params
    if noise != "low":
        raise InputError(f"noise must be one of {', '.join(NOISE)}, not {noise!r}")
    op = replace(params.operator, sigma=(0.002, 0.003), outlier_rate=0.0, dropout_rate=0.0)
    return replace(params, operator=op)


@dataclass(frozen=True)
class Step:
    verb: str
    target: str | None  # object name; None for release
    text: str
    number: int = 0  # 1 for the task's first step


def parse_task(task: str) -> list[Step]:
    """`"grasp lid; cover pot; release"` -> steps (names are checked later, against the scene)."""
    steps: list[Step] = []
    for i, part in enumerate(p.strip() for p in task.split(";")):
        if not part:
            continue
        words = part.split()
        if len(steps) >= MAX_STEPS:
            raise InputError(f"--task: more than {MAX_STEPS} steps; record a longer task in parts")
        if words == ["release"]:
            steps.append(Step("release", None, part, i + 1))
        elif len(words) == 2 and all(w.isidentifier() for w in words):
            steps.append(Step(words[0], words[1], part, i + 1))
        else:
            raise InputError(f"--task: step {i + 1} {part[:40]!r} must be 'VERB OBJECT' (grasp lid, "
                             f"cover pot, press button) or 'release'")
    if not steps:
        raise InputError("--task is empty; give steps like \"grasp lid; cover pot; release\"")
    return steps


@dataclass(frozen=True, eq=False)
class TaskRecording:
    """The recording made: rows (t, x, y, z, gripper), the states entered, the object states."""

    rows: np.ndarray
    entered: tuple[tuple[float, str], ...]
    object_states: tuple[tuple[float, str, str, str], ...]

    def write(self, path: str | Path) -> None:
        try:
            with open(path, "w", newline="", encoding="utf-8") as f:
                w = csv.writer(f)
                w.writerow(["t", "x", "y", "z", "gripper"])
                for t, x, y, z, g in self.rows:
                    w.writerow([f"{t:.4f}", f"{x:.5f}", f"{y:.5f}", f"{z:.5f}", f"{g:.0f}"])
        except OSError as e:
            raise DataError(cannot_write(e, "the recording"), file=str(path)) from None

    def write_skeleton(self, path: str | Path, arm: str = "left") -> None:
        """The same hand seen by a camera (afford.sim.recording's torso and camera model)."""
        from afford.sim.operator_csv import SKELETON_COLUMNS
        from afford.sim.recording import skeleton_rows, write_csv

        r = self.rows
        try:
            write_csv(Path(path), [*SKELETON_COLUMNS, "gripper"], skeleton_rows(r[:, 0], r[:, 1:4], r[:, 4], arm=arm))
        except OSError as e:
            raise DataError(cannot_write(e, "the recording"), file=str(path)) from None


class _Run:
    """The closed loop: hand function -> tracker -> supervisor; the world moves held objects."""

    def __init__(self, sup: Any, seed: int, params: ExperimentParams, duration: float):
        self.sup, self.p, self.seed = sup, params, seed
        self.draws = Draws(seed, 0)
        self.tracker = Tracker(self.draws.track, params.operator, duration, params.max_gap)
        self.dt = params.dt
        self.k = 0
        self.g = 0.0
        self.hand_pieces: list[tuple[float, Callable[[float], np.ndarray]]] = []
        start = sup.ee.copy()
        self.hand_pieces.append((0.0, lambda t: start))
        self.ee_log = [sup.ee.copy()]
        self.rows: list[tuple[float, float, float, float, float]] = []
        self.approaches = 0

    @property
    def t(self) -> float:
        return self.k * self.dt

    def hand(self, t: float) -> np.ndarray:
        for t0, f in reversed(self.hand_pieces):
            if t >= t0:
                return f(t)
        return self.hand_pieces[0][1](t)

    def now(self) -> np.ndarray:
        return self.hand(self.t)

    def tick(self) -> Any:
        self.k += 1
        t = self.t
        sup = self.sup
        ref = self.tracker.reference(t, self.hand)
        r = sup.step(t, ref, self.g)  # the supervisor puts a released object down where it was let go
        self.ee_log.append(r.ee.copy())
        row = (t, float(ref[0]), float(ref[1]), float(ref[2]), self.g)
        last = self.rows[-1] if self.rows else None
        # one row per new tracker sample (about 30 Hz), and one where the gripper changes
        if np.all(np.isfinite(ref)) and (last is None or last[1:] != row[1:]):
            self.rows.append(row)
        return r

    def move_to(self, goal: np.ndarray, until: Callable[[], bool] | None = None) -> None:
        """A minimum-jerk reach of the hand from where it is now to `goal`."""
        t0, p0 = self.t, self.now().copy()
        goal = np.asarray(goal, float)
        T = max(0.5, float(np.linalg.norm(goal - p0)) / SPEED)
        self.hand_pieces.append((t0, lambda t: p0 + float(min_jerk(np.array([(t - t0) / T]))[0]) * (goal - p0)))
        while self.t < t0 + T + 0.1:
            self.tick()
            if until is not None and until():
                return

    def stay(self, seconds: float, until: Callable[[], bool] | None = None) -> None:
        t0, p = self.t, self.now().copy()
        self.hand_pieces.append((t0, lambda t: p))
        while self.t < t0 + seconds:
            self.tick()
            if until is not None and until():
                return

    def approach(self, target: np.ndarray, axis: np.ndarray, done: Callable[[], bool]) -> bool:
        """The experiment's closed-loop operator from here to `target`; True once `done()`."""
        self.approaches += 1
        t0 = self.t
        op = LoopOperator(self.now().copy(), target, axis, Draws(self.seed, self.approaches), self.p,
                          self.tracker.latency)
        monitor = DwellMonitor(target, axis, self.p.task)
        self.hand_pieces.append((t0, lambda t: op.position(t - t0)))
        dt = self.dt

        def seen(a: float, b: float):
            i = max(0, min(round((a + t0) / dt), self.k))
            j = max(i + 1, min(round((b + t0) / dt) + 1, self.k + 1))
            seg = np.array(self.ee_log[i:j])
            if len(seg) < 2:
                return seg.mean(axis=0), 0.0
            h = len(seg) // 2
            return seg.mean(axis=0), float(np.linalg.norm(seg[h:].mean(axis=0) - seg[:h].mean(axis=0))) / (h * dt)

        while self.t < t0 + MAX_STEP_TIME:
            op.think(self.t - t0, seen)
            r = self.tick()
            if monitor.update(self.t - t0, r.ee) or done():
                # freeze the hand where it is now: the approach ends here
                self.stay(0.0)
                return True
        return False


def _node_of(sup: Any, obj: str) -> str:
    """The graph node of object `obj` now (its current state's, for a stateful object)."""
    nodes = [str(o["id"]) for o in sup.spec.objects if str(o.get("object")) == obj]
    if not nodes:
        names = sorted({str(o.get("object")) for o in sup.spec.objects})
        raise InputError(f"--task: no object '{obj}' in scene {sup.spec.scene}; name one of {', '.join(names)}")
    for n in nodes:
        if sup.world.current(n):
            return n
    return nodes[0]


def _fixture(sup: Any, step: Step) -> tuple[str, str, Any]:
    """The target node, the state that does the step and its fixture, or InputError."""
    node = _node_of(sup, step.target or "")
    info = sup.spec.by_name[sup.state]
    if info.target == node and info.label == step.verb and sup.constraint is not None:
        return node, sup.state, sup.constraint  # already intended (the hand came to rest in the funnel)
    dests = sup.spec.intents[sup.state]
    dest = dests.get(node)
    if dest is None or sup.spec.by_name[dest].label != step.verb:
        # the verb may belong to another state of the object: say which state it is in
        for other, d in dests.items():
            if other.partition(".")[0] == step.target and sup.spec.by_name[d].label == step.verb:
                node = other
                break
        raise refusal(sup, step.number, step.text, node)
    c = sup.candidates().get(node)
    if c is None:
        raise InputError(f"--task: '{step.text}': {node} has no fixture to approach; give a step whose target "
                         "has an approach or a region in the scene")
    return node, dest, c


def _axis(c: Any) -> np.ndarray:
    return np.asarray(c.axis, float) if isinstance(c, Funnel) else np.array([0.0, 0.0, 1.0])


def _entry(c: Any) -> np.ndarray:
    if isinstance(c, Funnel):
        return np.asarray(c.goal, float) + min(ENTRY, 0.5 * c.depth) * np.asarray(c.axis, float)
    return np.asarray(c.goal, float) + np.array([0.0, 0.0, 0.06])


def record_task(sup: Any, task: str, seed: int = 0, params: ExperimentParams | None = None,
                noise: str = "low") -> TaskRecording:
    """Run the task in closed loop on `sup` (reset here) and return the recording.

    Raises:
        InputError: a step that names an unknown object, or that the scene does not allow
            where it comes; a step that was not done in MAX_STEP_TIME (with what the
            supervisor waited for, from Supervisor.explain()).
    """
    steps = parse_task(task)
    params = tracking_params(params or ExperimentParams(), noise)
    sup.reset()
    run = _Run(sup, seed, params, duration=len(steps) * (MAX_STEP_TIME + 10.0) + 10.0)
    run.stay(0.5)
    for step in steps:
        if step.verb == "release":
            if sup.spec.by_name[sup.state].object is not None:
                run.g = 0.0
                run.stay(LET_GO_TICKS * run.dt)
            run.move_to(run.now() + np.array([0.0, 0.0, LIFT]))
            _leave_spent(run, sup)
            continue
        _do_step(run, sup, step)
    run.stay(0.5)
    return TaskRecording(np.array(run.rows), tuple(sup.entered), tuple(sup.world.changes))


def _do_step(run: _Run, sup: Any, step: Step) -> None:
    """One `VERB OBJECT` step: to the fixture's entry, the experiment's approach, then the act."""
    _, dest, c = _fixture(sup, step)
    before = len(sup.entered) - (1 if sup.state == dest else 0)
    if sup.state != dest:
        run.move_to(_entry(c))
        run.stay(SETTLE)
    contact = sup.spec.by_name[dest].contact

    def entered() -> bool:
        return any(s == dest for _, s in sup.entered[before:])

    def finished() -> bool:  # a contact action ends by itself: the supervisor left its state
        return contact and entered() and sup.state != dest

    ok = run.approach(np.asarray(c.goal, float), _axis(c), finished)
    if not ok or not entered():
        waits = "; ".join(str(w) for w in sup.explain())
        raise InputError(f"--task: '{step.text}' was not done in {MAX_STEP_TIME:.0f} s (state {sup.state}; "
                         f"waiting for: {waits})")
    if contact:
        run.stay(1.0, until=lambda: sup.state != dest)
    elif sup.spec.by_name[dest].kind == "action":
        run.g = 1.0
        run.stay(GRIPPER_TICKS * run.dt)
    else:  # an interaction: let the held object go at the goal
        run.g = 0.0
        run.stay(LET_GO_TICKS * run.dt)
    run.move_to(run.now() + LIFT * _axis(c))
    _leave_spent(run, sup)


def _leave_spent(run: _Run, sup: Any) -> None:
    """Out of the fixture of what was just let go of or pressed (the supervisor offers it
    again only then), along its axis: the way a hand withdraws."""
    spent = sup.spent
    if spent is None:
        return
    c = spent[1]
    x = run.now()
    if not c.left(x):
        if isinstance(c, Funnel):
            a = np.asarray(c.axis, float)
            out = np.asarray(c.goal, float) + (c.depth + 0.03) * a
            run.move_to(x + float((out - x) @ a) * a)
        else:
            run.move_to(x + np.array([0.0, 0.0, 0.13]))
