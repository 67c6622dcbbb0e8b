"""Bench section "viewer": the 100 Hz tick with the 3D viewer attached, and without.

The kitchen operator recording is stepped at its real pace (one tick every 10 ms, as the
live loop does), three times: without a viewer; with a LiveView publishing every tick but
no browser; and with headless Debian Chromium connected to it and drawing (when chromium
is installed). Each tick is the Supervisor's step plus `publish`; the viewer's process
redraws at 20 Hz meanwhile, so what it costs the tick shows up here.
"""

from __future__ import annotations

import time
from pathlib import Path
from time import perf_counter_ns

import numpy as np

from afford.bench.headless_chromium import HeadlessChromium
from afford.runtime.supervisor import Supervisor
from afford.sim.operator_csv import read_operator, resample

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "scenes" / "kitchen.yaml"
OPERATOR = ROOT / "scenes" / "recordings" / "kitchen_operator.csv"
PORT = 8271



def _pct(values_ns: list[int]) -> dict[str, float]:
    a = np.asarray(values_ns, dtype=float) / 1e3
    return {"p50": round(float(np.percentile(a, 50)), 2), "p99": round(float(np.percentile(a, 99)), 2)}


def _paced(sup: Supervisor, stream, n: int, live=None) -> list[int]:
    sup.reset()
    out = []
    start = time.perf_counter()
    for k in range(n):
        wait = start + k * sup.dt - time.perf_counter()
        if wait > 0:
            time.sleep(wait)
        t0 = perf_counter_ns()
        r = sup.step(float(stream.t[k]), stream.x[k], float(stream.gripper[k]))
        if live is not None:
            live.publish(r, float(stream.t[k]), float(stream.gripper[k]))
        out.append(perf_counter_ns() - t0)
    return out


def run(quick: bool = False) -> dict:
    from afford.viewer import LiveView

    stream = resample(read_operator(OPERATOR))
    n = min(len(stream.t), 400 if quick else len(stream.t))
    sup = Supervisor(SCENE)
    result: dict = {"viewer_tick_us": {"none": _pct(_paced(sup, stream, n))}}
    live = LiveView(sup, scene=SCENE, port=PORT)
    try:
        _ = live.url  # the viewer process has started and loaded the meshes: it only draws now
        result["viewer_tick_us"]["viewer, no browser"] = _pct(_paced(sup, stream, n, live))
        browser = HeadlessChromium.start(live.url)
        if browser is None:
            result["viewer_tick_us"]["viewer + chromium"] = None
        else:
            try:
                connected = live.wait_for_browser(90.0)
                time.sleep(5.0)  # the page loads its scripts and the scene before it only redraws
                drawn0 = live.drawn
                ticks = _paced(sup, stream, n, live)
                result["viewer_tick_us"]["viewer + chromium"] = _pct(ticks) if connected else None
                result["viewer_frames_drawn"] = live.drawn - drawn0
            finally:
                browser.stop()
    finally:
        live.close()
    result["viewer_ticks"] = n
    return result


def table(result: dict) -> list[tuple[str, str]]:
    rows = []
    for name, v in (result.get("viewer_tick_us") or {}).items():
        rows.append((f"tick at 100 Hz, {name}",
                     "not run (no chromium)" if v is None else
                     f"p50 {v['p50']:.1f} µs, p99 {v['p99']:.1f} µs"))
    if "viewer_frames_drawn" in result:
        rows.append(("  viewer frames drawn meanwhile", str(result["viewer_frames_drawn"])))
    return rows
