"""Compile time of synthetic scenes of 10, 100 and 1000 objects, end to end from text."""

from __future__ import annotations

import time

from afford.bench.synthetic import synthetic_scene

SIZES = (10, 100, 1000)
GROWTH_SIZE = 2000  # one more size, only to see how time grows past 1000 objects


def _compile_once(text: str, name: str) -> tuple[float, int, int]:
    from afford.compiler.affordance_graph import build_graph
    from afford.compiler.emit import artefacts
    from afford.compiler.supervisor_rules import compile_supervisor
    from afford.scene.reader import loads_scene

    t0 = time.perf_counter()
    scene, _ = loads_scene(text, name)
    graph = build_graph(scene)
    spec = compile_supervisor(graph, scene)
    artefacts(scene, graph, spec)
    return time.perf_counter() - t0, graph.number_of_edges(), len(spec.states)


def run(quick: bool = False) -> dict:
    sizes = SIZES
    repeats = 1 if quick else 3
    seconds: dict[str, float] = {}
    detail: dict[str, dict] = {}
    for n in sizes:
        text = synthetic_scene(n)
        runs = [_compile_once(text, f"synthetic{n}.yaml") for _ in range(repeats)]
        best = min(r[0] for r in runs)
        seconds[str(n)] = round(best, 4)
        _, edges, states = runs[0]
        detail[str(n)] = {"edges": edges, "states": states}
    if not quick:
        text = synthetic_scene(GROWTH_SIZE)
        runs = [_compile_once(text, f"synthetic{GROWTH_SIZE}.yaml") for _ in range(repeats)]
        detail[str(GROWTH_SIZE)] = {"seconds": round(min(r[0] for r in runs), 4), "edges": runs[0][1], "states": runs[0][2]}
    # time ratio over edge ratio between consecutive sizes: <= 1 means no faster than edges
    growth = {}
    keys = [k for k in detail]
    for a, b in zip(keys, keys[1:]):
        ta = seconds[a] if a in seconds else detail[a]["seconds"]
        tb = seconds[b] if b in seconds else detail[b]["seconds"]
        growth[f"{a}->{b}"] = round((tb / ta) / (detail[b]["edges"] / detail[a]["edges"]), 2)
    return {"compile_s": seconds, "compile_detail": detail, "compile_growth_vs_edges": growth}


def table(result: dict) -> list[tuple[str, str]]:
    rows = []
    for n, d in result["compile_detail"].items():
        s = result["compile_s"].get(n, d.get("seconds"))
        rows.append((f"compile {n} objects", f"{s * 1000:.1f} ms  ({d['edges']} edges, {d['states']} states, {1e6 * s / d['edges']:.0f} µs/edge)"))
    growth = ", ".join(f"{k}: {v}" for k, v in result["compile_growth_vs_edges"].items())
    rows.append(("compile time growth / edge growth", f"{growth} (objects; <= 1 is linear in edges or better)"))
    return rows
