"""Which conic plugin for the tick's QP: time and correctness, one subprocess per plugin.

A design study, not part of `afford bench` (it takes a minute, and a plugin may crash the
process: hpipm does): `python -m studies.ik_solvers [--problems N]`, from the repository
root, prints a JSON table that docs/ik.md records. Per plugin, over the same random ticks
(random q inside the limits, near and far targets, dt 0.01 s): the full tick's time (and,
apart, the tick's time while tracking a slow circle, the common case: few bounds active),
the largest bound violation, the largest KKT residual (the certificate the tick checks),
the largest distance of dq from an exact reference (bounded-variable least squares,
scipy's BVLS, an active-set method that is exact for this box QP), and the ticks the
certificate would send to the fallback.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]  # where `python -m studies.…` finds the package
PLUGINS = ("daqp", "qpoases", "osqp", "proxqp", "hpipm", "qrqp", "piqp", "highs")


def _problems(ik, n: int, seed: int = 11):
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        q = rng.uniform(ik.lower, ik.upper)
        p, _ = ik.fk(q)
        scale = (0.003, 0.03, 0.3)[k % 3]  # inside a tick, a few ticks away, far
        out.append((q, p + rng.normal(size=3) * scale))
    return out


def _reference(prep_out) -> np.ndarray:
    """The exact box-QP minimiser: ½xᵀHx + gᵀx = ½|Lᵀx + L⁻¹g|² + c, solved by BVLS."""
    from scipy.optimize import lsq_linear

    H, g, lbx, ubx = (np.array(prep_out[i].full()) for i in (0, 1, 4, 5))
    L = np.linalg.cholesky(H)
    y = np.linalg.solve(L, g.ravel())
    res = lsq_linear(L.T, -y, bounds=(lbx.ravel(), ubx.ravel()), method="bvls", tol=1e-15)
    return res.x


def measure(plugin: str, n: int) -> dict:
    """Run in the plugin's own process: time and errors over n ticks without rows."""
    import casadi as ca

    from afford.ik import ArmIK

    ik = ArmIK("left", solver=plugin)
    qp = ik._qp(0)
    times, viol, kkt, dist, rejected = [], 0.0, 0.0, 0.0, 0
    for q, target in _problems(ik, n):
        t0 = time.perf_counter()
        ik.step(q, target)
        times.append(time.perf_counter() - t0)
        v, _, r = qp.check.tolist()
        viol, kkt = max(viol, v), max(kkt, r)
        rejected += not (v <= 1e-9 and r <= 1e-8)
        args = [ca.DM(qp.prep.sparsity_in(i), a) for i, a in enumerate(qp.inputs.values())]
        ref = _reference(qp.prep(*args))
        dist = max(dist, float(np.abs(qp.x[:7] - ref).max()))
    us = np.array(times) * 1e6
    from afford.bench.ik_timing import time_steps

    track_wall, _ = time_steps(ik, 2000)  # the realistic tick: tracking a slow circle at 100 Hz
    return {"plugin": plugin, "tracking_tick_p50_us": track_wall["p50"], "tracking_tick_p99_us": track_wall["p99"],
            "tick_p50_us": round(float(np.percentile(us, 50)), 1),
            "tick_p99_us": round(float(np.percentile(us, 99)), 1), "max_bound_violation": viol,
            "max_kkt_residual": kkt, "max_dq_error_vs_bvls": dist, "rejected_ticks": rejected,
            "ticks": n}


def main(argv=None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    n = int(args[args.index("--problems") + 1]) if "--problems" in args else 300
    if "--one" in args:
        plugin = args[args.index("--one") + 1]
        out = os.dup(1)
        os.dup2(2, 1)  # qpOASES prints its banner on stdout: keep stdout for the JSON line
        try:
            result = measure(plugin, n)
        finally:
            os.dup2(out, 1)
        print(json.dumps(result))
        return 0
    rows = []
    for plugin in PLUGINS:
        proc = subprocess.run([sys.executable, "-m", "studies.ik_solvers", "--one", plugin,
                               "--problems", str(n)], capture_output=True, text=True, timeout=600, cwd=ROOT)
        if proc.returncode == 0 and proc.stdout.strip():
            rows.append(json.loads(proc.stdout.strip().splitlines()[-1]))
        else:
            tail = (proc.stderr.strip().splitlines() or [""])[-1][:200]
            rows.append({"plugin": plugin, "failed": f"exit {proc.returncode}: {tail}"})
        print(json.dumps(rows[-1]), file=sys.stderr)
    print(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
