"""The bundled demo recordings, made here so they can be regenerated (deterministic).

`python -m studies.kitchen_recording` rewrites scenes/recordings/kitchen_operator.csv and
kitchen_skeleton.csv from scenes/kitchen.yaml. The operator: minimum-jerk reaches between
waypoints (Flash & Hogan 1985) with pauses, a little hand noise (0.5 mm, independent per
sample) and a faint 9 Hz physiological tremor (0.3 mm), sampled at 30 Hz like the paper's
Kinect. The task: reach the lid from above and grasp it a little off its axis, lift it,
carry it over the pot, lower it onto the pot and let go, then retreat. Replayed, it visits
FREE_MOTION -> ACTION(lid) -> FREE_MOTION(lid) -> INTERACTION(lid, pot) -> FREE_MOTION(lid)
-> FREE_MOTION. The skeleton file is the same hand seen by afford.sim.recording's camera.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from afford.intent.operator import min_jerk
from afford.sim.recording import skeleton_rows, write_csv
from afford.spec.supervisor_spec import SupervisorSpec

RATE = 30.0  # [Hz] the Kinect's
START = np.array([0.65, 0.20, 0.15])  # [m] near the IK's neutral end-effector position
SEED = 20140601


def _fixture_point(spec: SupervisorSpec, kind: str, target: str, held: str | None = None) -> np.ndarray:
    """The fixture point of the state of this kind, target (and held object)."""
    state = next(s for s in spec.states if s.kind == kind and s.target == target and s.object == held)
    assert state.constraint is not None, state.name
    return np.array(state.constraint["point"], float)


def kitchen_plan(spec: SupervisorSpec) -> list[tuple[np.ndarray, float, float]]:
    """Waypoints (hand position [m], duration of the move to it [s], gripper) for the task."""
    objects = {o["id"]: np.array(o["position"]) for o in spec.objects}
    grasp = _fixture_point(spec, "action", "lid")
    cover = _fixture_point(spec, "interaction", "pot", held="lid")
    held = grasp - objects["lid"]  # the lid's origin sits this far under the gripper
    cover_g = cover + held  # where the gripper is when the lid's origin is on the cover point
    return [
        (START, 0.5, 0.0),
        (grasp + [0.03, 0.02, 0.28], 1.2, 0.0),  # over the lid, a little off its axis
        (grasp + [0.015, -0.01, 0.0], 1.1, 0.0),  # down to it, missing the axis by 1.8 cm
        (grasp + [0.015, -0.01, 0.0], 0.4, 0.0),
        (grasp + [0.015, -0.01, 0.0], 0.4, 1.0),  # close the gripper
        (grasp + [0.01, 0.0, 0.22], 0.9, 1.0),  # lift
        (cover_g + [-0.02, 0.015, 0.20], 1.5, 1.0),  # carry it over the pot
        (cover_g + [0.01, -0.012, 0.0], 1.1, 1.0),  # lower it onto the pot
        (cover_g + [0.01, -0.012, 0.0], 0.4, 1.0),
        (cover_g + [0.01, -0.012, 0.0], 0.4, 0.0),  # let go
        (cover_g + [0.0, 0.0, 0.25], 0.9, 0.0),  # retreat up
        (START + [0.0, 0.0, 0.21], 1.0, 0.0),  # back, staying high (out of the lid's funnel)
        (START, 0.8, 0.0),  # and down
        (START, 0.5, 0.0),
    ]


def operator_samples(plan, rate: float = RATE, seed: int = SEED):
    """(t (N,), x (N, 3), gripper (N,)) at `rate` from a plan of waypoints."""
    rng = np.random.default_rng(seed)
    duration = sum(d for _, d, _ in plan)
    t = np.arange(0.0, duration + 1e-9, 1.0 / rate)
    x = np.zeros((len(t), 3))
    g = np.zeros(len(t))
    t0, prev = 0.0, np.asarray(plan[0][0], dtype=float)
    for i, (target, dur, grip) in enumerate(plan):  # the first leg is a rest at its point
        sel = (t >= t0) & (t < t0 + dur) if i < len(plan) - 1 else (t >= t0)
        goal = np.asarray(target, dtype=float)
        x[sel] = prev + (goal - prev) * min_jerk((t[sel] - t0) / dur)[:, None]
        g[sel] = grip
        t0, prev = t0 + dur, goal
    phase = rng.uniform(0, 2 * math.pi, 3)
    tremor = 0.0003 * np.sin(2 * math.pi * 9.0 * t[:, None] + phase)
    x = x + tremor + rng.normal(0.0, 0.0005, x.shape)
    return t, x, g


def main(out: str = "scenes/recordings", scene: str = "scenes/kitchen.yaml") -> None:
    from afford.runtime.load import load_spec
    from afford.sim.operator_csv import OPERATOR_COLUMNS, SKELETON_COLUMNS

    t, x, g = operator_samples(kitchen_plan(SupervisorSpec.from_dict(load_spec(scene))))
    write_csv(Path(out) / "kitchen_operator.csv", list(OPERATOR_COLUMNS),
              [[t[k], *x[k], g[k]] for k in range(len(t))])
    write_csv(Path(out) / "kitchen_skeleton.csv", list(SKELETON_COLUMNS) + ["gripper"],
              skeleton_rows(t, x, g))


if __name__ == "__main__":
    main()
