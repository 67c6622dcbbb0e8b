"""Compile time of synthetic scenes of 10, 100 and 1000 objects, end to end from text."""

from __future__ import annotations

import time

from afford.bench.synthetic import synthetic_scene

SIZES = (10, 100, 1000)


def _compile_once(text: str, name: str) -> tuple[float, int, int]:
    from afford.emit import artefacts
    from afford.fsm import compile_supervisor
    from afford.graph import build_graph
    from afford.source import loads_scene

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
        detail[str(n)] = {"edges": edges, "states": states, "us_per_edge": round(1e6 * best / max(edges, 1), 1)}
    # time ratio over edge ratio between the two largest sizes: <= 1 means no faster than edges
    a, b = str(sizes[-2]), str(sizes[-1])
    growth = (seconds[b] / seconds[a]) / (detail[b]["edges"] / detail[a]["edges"])
    return {"compile_s": seconds, "compile_detail": detail, "compile_growth_vs_edges": round(growth, 2)}


def table(result: dict) -> list[tuple[str, str]]:
    rows = []
    for n, s in result["compile_s"].items():
        d = result["compile_detail"][n]
        rows.append((f"compile {n} objects", f"{s * 1000:.1f} ms  ({d['edges']} edges, {d['states']} states, {d['us_per_edge']} µs/edge)"))
    rows.append(("compile time growth / edge growth", f"{result['compile_growth_vs_edges']} (100 -> 1000 objects; <= 1 is linear or better)"))
    return rows
