"""The physics: building the kitchen's MuJoCo world, and how much faster than real time it runs.

Three figures on scenes/kitchen_physics.yaml with Baxter's left arm at 500 Hz physics under
100 Hz commands: the world's build time (cold: the first in this process after importing
mujoco, meshes from the cache; warm: the best of later ones), the real-time factor of the physics alone (the arm
holding still, the objects resting), and of the whole replay of the kitchen recording
(supervisor, IK and physics, as `afford simulate --physics` runs it).
"""

from __future__ import annotations

import time

BUILDS = 5
HOLD_SECONDS = 10.0  # [s] of simulated time, the arm holding its pose


def run(quick: bool = False) -> dict:
    from afford.data import bundled_recording, bundled_scene
    from afford.physics.from_scene import physics_for
    from afford.sim.operator_csv import read_operator
    from afford.sim.replay import simulate

    scene = bundled_scene("kitchen_physics.yaml")
    t0 = time.perf_counter()
    import mujoco  # noqa: F401  (its import is timed apart from the build)

    import_s = time.perf_counter() - t0
    builds = []
    for _ in range(2 if quick else BUILDS):
        t0 = time.perf_counter()
        world = physics_for(scene, "left")
        builds.append(time.perf_counter() - t0)
    arm = world.arm
    arm.reset()
    q = arm.measure().q
    steps = int((HOLD_SECONDS / (4 if quick else 1)) / arm.dt)
    t0 = time.process_time()
    for _ in range(steps):
        arm.step(q, 0.0)
    physics_cpu = time.process_time() - t0
    rec = read_operator(bundled_recording("kitchen_operator.csv"))
    t0 = time.process_time()
    result = simulate(scene, rec, physics=world)
    replay_cpu = time.process_time() - t0
    return {"physics": {
        "build_s": {"cold": round(builds[0], 4), "warm": round(min(builds[1:]), 4)},
        "import_s": round(import_s, 4),
        "rtf_physics": round(steps * arm.dt / physics_cpu, 1),
        "rtf_replay": round(result.duration / replay_cpu, 1),
        "timestep_s": arm.model.opt.timestep, "control_s": arm.dt,
        "replay_s": round(result.duration, 2),
    }}


def table(result: dict) -> list[tuple[str, str]]:
    p = result.get("physics")
    if not p:
        return [("physics", "not run")]
    return [
        ("physics world build (kitchen)", f"cold {p['build_s']['cold'] * 1000:.0f} ms, warm {p['build_s']['warm'] * 1000:.0f} ms "
                                          f"(target < 1 s; import mujoco {p['import_s'] * 1000:.0f} ms apart)"),
        ("physics real-time factor", f"{p['rtf_physics']:.1f}x physics alone, {p['rtf_replay']:.1f}x the whole replay "
                                     f"(supervisor, IK, physics; {p['replay_s']:.1f} s), {1 / p['timestep_s']:.0f} Hz physics, "
                                     f"CPU time (target >= 10x)"),
    ]
