"""`afford bench`: one section per stage, each a module with `run(quick) -> dict` and `table(result)`.

The sections' dicts are merged into the one JSON object that INTERFACES.md describes.
"""

from __future__ import annotations

import importlib
import sys
import time
from typing import Callable

# section name -> module; each module has run(quick: bool) -> dict and table(result) -> rows
SECTIONS = {
    "compile": "afford.bench.compile_timing",
    "runtime": "afford.bench.runtime_timing",
    "ik": "afford.bench.ik_timing",
    "intent": "afford.bench.intent_timing",
    "live": "afford.bench.live_timing",
    "viewer": "afford.bench.viewer_timing",
    "physics": "afford.bench.physics_timing",
}

# keys INTERFACES.md promises, present (null when a section could not run) in every result
REQUIRED = ("tick_us", "stages_us", "ik_step_us", "pink_step_us", "compile_s", "ik_solve")


def run_all(quick: bool = False, only: tuple[str, ...] = (), report: Callable[[str], None] | None = None,
            live_seconds: float | None = None, ik_robots: tuple[str, ...] = (),
            ik_targets: int | None = None) -> dict:
    """Run every section (or `only` those), merging their figures into one dict.

    `live_seconds`: the live loop's run length (the live section's default otherwise).
    `ik_robots`, `ik_targets`: the ik section runs TRAC-IK's protocol on these arms instead."""
    result: dict = {key: None for key in REQUIRED}
    seconds: dict[str, float] = {}
    for name, module in SECTIONS.items():
        if only and name not in only:
            continue
        if report:
            report(f"bench: {name} …")
        t0 = time.perf_counter()
        section = importlib.import_module(module)
        if name == "live" and live_seconds is not None:
            result.update(section.run(quick, seconds=live_seconds))
        elif name == "ik" and ik_robots:
            result.update(section.run(quick, report, robots=ik_robots, poses=ik_targets))
        else:
            result.update(section.run(quick))
        seconds[name] = round(time.perf_counter() - t0, 2)
    result["bench_seconds"] = seconds
    result["machine"] = _machine()
    return result


def rows(result: dict, only: tuple[str, ...] = ()) -> list[tuple[str, str]]:
    out: list[tuple[str, str]] = []
    for name, module in SECTIONS.items():
        if only and name not in only:
            continue
        out.extend(importlib.import_module(module).table(result))
    return out


def _machine() -> dict:
    import os
    import platform

    return {"python": platform.python_version(), "cpus": os.cpu_count(), "platform": sys.platform,
            "processor": platform.machine()}
