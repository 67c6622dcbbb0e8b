"""`afford bench --only ik --robot NAME`: full-pose IK on TRAC-IK's protocol, on any known arm.

Random joint vectors drawn uniformly inside the limits (a continuous joint in [-pi, pi]) give
reachable tool poses; each is solved for the full pose to 1e-5 m and 1e-5 rad within a 5 ms
budget, seeded from the middle of the joints' ranges. Beside it: TRAC-IK v1.4.6's published
figures (C++) for the arms it reports, and the tick's time on that arm.
"""

from __future__ import annotations

import time
from typing import Callable

import numpy as np

from afford.ik import ArmIK
from afford.robots import arms_of, trac_ik_of

TARGETS = 10_000
QUICK_TARGETS = 200
TOLERANCE = 1e-5  # [m] and [rad]
BUDGET = 0.005  # [s]


def protocol(ik: ArmIK, n: int, seed: int = 7, progress: Callable[[str], None] | None = None) -> dict:
    """Solve n random reachable poses from mid range: success rate and mean wall / CPU time."""
    lo, hi = ik.model.sample_range()
    rng = np.random.default_rng(seed)
    targets = [ik.fk(q) for q in rng.uniform(lo, hi, size=(n, ik.n))]
    mid = ik.model.mid_range()
    ik.solve(*targets[0], q0=mid)  # builds the solve's CasADi function and seeds outside the timing
    ok, iters, wall, cpu = 0, 0, np.empty(n), np.empty(n)
    for k, (p, R) in enumerate(targets):
        c0, t0 = time.thread_time(), time.perf_counter()
        res = ik.solve(p, R, q0=mid, tol=TOLERANCE, rot_tol=TOLERANCE, timeout=BUDGET)
        wall[k], cpu[k] = time.perf_counter() - t0, time.thread_time() - c0
        ok += res.success
        iters += res.iterations
        if progress and k % 1000 == 0:
            progress(f"ik protocol {ik.model.name} {k}/{n}")
    return {"success": round(ok / n, 5), "mean_ms": round(1e3 * float(wall.mean()), 4),
            "mean_cpu_ms": round(1e3 * float(cpu.mean()), 4), "median_ms": round(1e3 * float(np.median(wall)), 4),
            "mean_iterations": round(iters / n, 2), "targets": n, "joints": ik.n,
            "tolerance": TOLERANCE, "budget_ms": 1e3 * BUDGET}


def run_robots(robots: tuple[str, ...], quick: bool = False, targets: int | None = None,
               progress: Callable[[str], None] | None = None) -> dict:
    """The protocol on each named robot (its first arm on a two-armed one)."""
    from afford.bench.ik_timing import time_steps

    n = targets or (QUICK_TARGETS if quick else TARGETS)
    out: dict = {}
    for name in robots:
        arms = arms_of(name)
        ik = ArmIK(arms[0] if arms else "left", robot=name)
        step, step_cpu = time_steps(ik, 500 if quick else 5000)
        entry = {"pose": protocol(ik, n, progress=progress), "ik_step_us": step, "ik_step_cpu_us": step_cpu}
        published = trac_ik_of(name)  # the robot's data file: TRAC-IK v1.4.6's figures
        if published is not None:
            entry["trac_ik_reference"] = {"pose_success": published["success"], "mean_ms": published["mean_ms"],
                                          "arm": published["arm"]}
        out[name] = entry
    return {"ik_robots": out}


def table(result: dict) -> list[tuple[str, str]]:
    rows = []
    for name, r in result.get("ik_robots", {}).items():
        p, s = r["pose"], r["ik_step_us"]
        rows.append((f"IK {name} ({p['joints']} joints) full pose, {p['targets']} targets, {p['budget_ms']:g} ms",
                     f"{100 * p['success']:.2f} % in {p['mean_ms']:.3f} ms mean ({p['mean_cpu_ms']:.3f} CPU, "
                     f"median {p['median_ms']:.3f}), {p['mean_iterations']:.1f} iterations"))
        rows.append((f"IK {name} tick p50 / p99", f"{s['p50']:.1f} / {s['p99']:.1f} µs"))
        ref = r.get("trac_ik_reference")
        if ref:
            rows.append((f"TRAC-IK {ref['arm']} (published, C++)", f"{100 * ref['pose_success']:.2f} % in {ref['mean_ms']} ms"))
    return rows
