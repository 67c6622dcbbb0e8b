"""`afford bench` section "ik": the differential-IK tick, pink beside it, full solves, tracking.

Keys: ik_step_us {p50, p99} (and ik_step_cpu_us, thread CPU time); pink_step_us {p50, p99}
or null (null when qpsolvers has no solver; pink_build_us then times pink's work up to the
solver call, a lower bound on its step);
pink_ratio; ik_solve {position, pose, pose_50ms} over random reachable targets; ik_tracking on a
pick-and-place at 100 Hz; trac_ik_reference, TRAC-IK's published figures for that arm. With
`--robot NAME`: ik_robots {NAME: {pose, ik_step_us, trac_ik_reference}} (afford.bench.ik_protocol).
"""

from __future__ import annotations

import time
import warnings

import numpy as np

from afford.ik import ArmIK
from afford.robots import DEFAULT_ROBOT

TRAC_IK = {"pose_success": 0.9983, "mean_ms": 0.37}  # Beeson & Ames 2015, C++, on the default robot's arm
PINK_SOLVERS = ("daqp", "proxqp")


def _percentiles(samples_s) -> dict:
    us = np.asarray(samples_s) * 1e6
    return {"p50": round(float(np.percentile(us, 50)), 2), "p99": round(float(np.percentile(us, 99)), 2)}


def _circle(ik: ArmIK, n: int) -> np.ndarray:
    """A 5 cm circle in front of the neutral posture at 0.5 Hz, sampled at 100 Hz."""
    p0, _ = ik.fk(ik.q_neutral)
    t = np.arange(n) * 0.01
    return p0 + 0.05 * np.column_stack([np.cos(np.pi * t) - 1, np.sin(np.pi * t), 0 * t])


def time_steps(ik: ArmIK, n: int) -> tuple[dict, dict]:
    """Time n ticks along `_circle` (q fed back, as in the loop): wall clock and thread CPU.

    The CPU time leaves out the time the thread waits for a core, so it varies less with the
    machine's load than the wall clock (which is what a control loop lives by).
    """
    refs = _circle(ik, n)
    q, wall, cpu = ik.q_neutral.copy(), np.empty(n), np.empty(n)
    clock, tclock = time.perf_counter, time.thread_time
    for i, ref in enumerate(refs):
        c0, t0 = tclock(), clock()
        q = ik.step(q, ref)
        wall[i], cpu[i] = clock() - t0, tclock() - c0
    return _percentiles(wall), _percentiles(cpu)


def time_pink(ik: ArmIK, n: int) -> tuple[dict | None, dict | None, str]:
    """A pink step on the same reduced model (FrameTask on the gripper + PostureTask).

    Returns (step timing or None, build-only timing or None, a note).
    """
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # qpsolvers warns on import when it has no solver
            import pink
            import qpsolvers
            from pink.tasks import FrameTask, PostureTask
    except ImportError:
        return None, None, "pin-pink is not installed"
    model = ik.model.model
    solver = next((s for s in PINK_SOLVERS if s in qpsolvers.available_solvers), None)
    config = pink.Configuration(model, model.createData(), ik.q_neutral.copy())
    frame = FrameTask(ik.model.tool_frame, position_cost=1.0, orientation_cost=1e-3)
    posture = PostureTask(cost=1e-4)
    posture.set_target(0.5 * (ik.lower + ik.upper))
    frame.set_target(config.get_transform_frame_to_world(ik.model.tool_frame))
    tasks = [frame, posture]
    refs = _circle(ik, n)
    target = frame.transform_target_to_world.copy()
    build, step = np.empty(n), np.empty(n)
    q = ik.q_neutral.copy()
    clock = time.perf_counter
    for i, ref in enumerate(refs):
        target.translation = ref
        frame.set_target(target)
        t0 = clock()
        config.update(q)
        pink.build_ik(config, tasks, 0.01)
        build[i] = clock() - t0
        if solver:
            t0 = clock()
            config.update(q)
            v = pink.solve_ik(config, tasks, 0.01, solver=solver)
            step[i] = clock() - t0
            q = q + v * 0.01
    note = f"pink with qpsolvers' {solver}" if solver else (
        f"qpsolvers has no QP solver installed ({', '.join(PINK_SOLVERS)} wanted): pink's step "
        "cannot run; pink_build_us times its work up to the solver call")
    return (_percentiles(step) if solver else None), _percentiles(build), note


def random_targets(ik: ArmIK, n: int, seed: int = 7) -> list[tuple[np.ndarray, np.ndarray]]:
    """Poses of random joint vectors drawn uniformly inside the limits (so all reachable)."""
    rng = np.random.default_rng(seed)
    lo, hi = ik.model.sample_range()
    return [ik.fk(q) for q in rng.uniform(lo, hi, size=(n, ik.n))]


def time_solves(ik: ArmIK, targets, pose: bool, progress=None, timeout: float = 0.005) -> dict:
    """Solve every target from q_neutral (restarts as solve_ik does them, until `timeout` [s])."""
    ok, iters, restarts, times, cpu = 0, 0, 0, [], []
    for k, (p, R) in enumerate(targets):
        c0, t0 = time.thread_time(), time.perf_counter()
        res = ik.solve(p, R if pose else None, timeout=timeout)
        times.append(time.perf_counter() - t0)
        cpu.append(time.thread_time() - c0)
        ok += res.success
        iters += res.iterations
        restarts += res.restarts
        if progress and k % 100 == 0:
            progress(f"ik solve ({'pose' if pose else 'position'}) {k}/{len(targets)}")
    n = len(targets)
    out = {"success": round(ok / n, 4), "mean_ms": round(1e3 * float(np.mean(times)), 4),
           "mean_cpu_ms": round(1e3 * float(np.mean(cpu)), 4), "timeout_ms": 1e3 * timeout,
           "p99_ms": round(1e3 * float(np.percentile(times, 99)), 4),
           "mean_iterations": round(iters / n, 2), "targets": n}
    if pose:
        out["restarts"] = round(restarts / n, 3)
    return out


def pick_and_place(ik: ArmIK, dt: float = 0.01) -> np.ndarray:
    """Reference path: above the pick, down, up, across, down, up; 1 s minimum-jerk segments."""
    s = 1.0 if ik.arm == "left" else -1.0
    pick, place, up = np.array([0.7, 0.3 * s, -0.05]), np.array([0.65, 0.0, -0.05]), np.array([0, 0, 0.2])
    way = [ik.fk(ik.q_neutral)[0], pick + up, pick, pick + up, place + up, place, place + up]
    u = np.linspace(0.0, 1.0, int(round(1.0 / dt)))[:, None]
    blend = 10 * u**3 - 15 * u**4 + 6 * u**5
    return np.vstack([a + (b - a) * blend for a, b in zip(way, way[1:])])


def tracking(ik: ArmIK, dt: float = 0.01) -> dict:
    """Follow `pick_and_place` tick by tick: error percentiles and limit checks."""
    q, errors, limit_hits, speed = ik.q_neutral.copy(), [], 0, 0.0
    for ref in pick_and_place(ik, dt):
        q_next = ik.step(q, ref, dt=dt)
        limit_hits += int(np.any(q_next < ik.lower - 1e-12) or np.any(q_next > ik.upper + 1e-12))
        speed = max(speed, float(np.max(np.abs(q_next - q) / (ik.vmax * dt))))
        q = q_next
        errors.append(float(np.linalg.norm(ik.fk(q)[0] - ref)))
    e = np.array(errors) * 1e3
    return {"median_mm": round(float(np.median(e)), 4), "p95_mm": round(float(np.percentile(e, 95)), 4),
            "max_mm": round(float(e.max()), 4), "ticks": len(e), "limit_violations": limit_hits,
            "max_speed_fraction": round(speed, 4)}


def run(quick: bool = False, progress=None, robots: tuple[str, ...] = (), poses: int | None = None) -> dict:
    """The section's figures; quick: fewer ticks and 100 instead of 1000 solve targets.

    robots: run TRAC-IK's protocol on these known arms instead (afford.bench.ik_protocol), poses per arm.
    """
    if robots:
        from afford.bench.ik_protocol import run_robots

        return run_robots(robots, quick, poses, progress)
    ik = ArmIK("left")
    n_ticks, n_targets = (2000, 100) if quick else (20000, 1000)
    step, step_cpu = time_steps(ik, n_ticks)
    pink_step, pink_build, note = time_pink(ik, max(n_ticks // 4, 500))
    targets = random_targets(ik, n_targets)
    ik.solve(*targets[0])  # builds the solve's CasADi function and seeds outside the timing
    result = {
        "ik_step_us": step,
        "ik_step_cpu_us": step_cpu,
        "pink_step_us": pink_step,
        "pink_ratio": round(step["p50"] / pink_step["p50"], 4) if pink_step else None,
        "pink_build_us": pink_build,
        "pink_note": note,
        "ik_solve": {"position": time_solves(ik, targets, False, progress),
                     "pose": time_solves(ik, targets, True, progress),
                     # the same without the 5 ms cut: what the method finds, whatever the load
                     "pose_50ms": time_solves(ik, targets, True, progress, timeout=0.05)},
        "ik_tracking": tracking(ik),
        "trac_ik_reference": dict(TRAC_IK),
        "ik_fallbacks": ik.stats.fallbacks,
    }
    if pink_build and not pink_step:
        result["pink_build_ratio"] = round(step["p50"] / pink_build["p50"], 4)
    return result


def table(result: dict) -> list[tuple[str, str]]:
    """Rows for the human-readable table."""
    if "ik_robots" in result:
        from afford.bench import ik_protocol

        return ik_protocol.table(result)
    s, pink = result["ik_step_us"], result.get("pink_step_us")
    rows = [("IK step (QP tick) p50 / p99", f"{s['p50']:.1f} / {s['p99']:.1f} µs")]
    if pink:
        rows.append(("pink step p50 / p99", f"{pink['p50']:.1f} / {pink['p99']:.1f} µs"))
        rows.append(("IK step / pink step", f"{result['pink_ratio']:.3f}"))
    else:
        rows.append(("pink step", "n/a: " + result.get("pink_note", "")))
        if result.get("pink_build_us"):
            b = result["pink_build_us"]
            rows.append(("pink build_ik only p50 / p99", f"{b['p50']:.1f} / {b['p99']:.1f} µs"))
            rows.append(("IK step / pink build_ik (upper bound on the ratio)",
                         f"{result['pink_build_ratio']:.3f}"))
    c = result["ik_step_cpu_us"]
    rows.append(("IK step thread CPU p50 / p99", f"{c['p50']:.1f} / {c['p99']:.1f} µs"))
    for mode in ("position", "pose", "pose_50ms"):
        r = result["ik_solve"][mode]
        extra = f", {r['restarts']:.2f} restarts" if "restarts" in r else ""
        rows.append((f"IK solve {mode} ({r['targets']} targets, {r['timeout_ms']:g} ms cut)",
                     f"{100 * r['success']:.2f} % in {r['mean_ms']:.3f} ms mean "
                     f"({r['mean_cpu_ms']:.3f} CPU), {r['mean_iterations']:.1f} iterations{extra}"))
    t, ref = result["ik_tracking"], result["trac_ik_reference"]
    rows.append((f"TRAC-IK {DEFAULT_ROBOT} (published, C++)", f"{100 * ref['pose_success']:.2f} % in {ref['mean_ms']} ms"))
    rows.append(("tracking pick-and-place median / p95", f"{t['median_mm']:.3f} / {t['p95_mm']:.3f} mm"))
    rows.append(("tracking limit violations / max speed",
                 f"{t['limit_violations']} / {100 * t['max_speed_fraction']:.1f} % of vmax"))
    return rows
