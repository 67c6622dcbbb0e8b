"""`make demo`: the main job on the bundled paper scene, end to end, saying where everything is.

1. compile scenes/kitchen.yaml into generated/kitchen/;
2. draw its affordance graph and supervisor (the paper's Figs. 5 and 6);
3. replay the bundled operator recording through supervisor, fixtures and IK, and plot it;
4. run the paper's experiment in its quick form, when that command is installed.
"""

from __future__ import annotations

import importlib.util
import json
import shutil
import sys
import time
from pathlib import Path

SCENE = Path("scenes/kitchen.yaml")
OUT = Path("out/demo")


def _step(title: str) -> None:
    print(f"\n== {title}", flush=True)


def compile_and_draw() -> None:
    from afford.compiler import pipeline
    from afford.viz import export_fsm, export_graph

    _step(f"compile {SCENE}")
    result = pipeline.compile_scene(SCENE)
    for w in result.warnings:
        print(w, file=sys.stderr)
    for path in pipeline.write(result):
        print(f"  wrote {path}")
    spec = result.spec
    counts = {k: sum(s.kind == k for s in spec.states) for k in ("action", "holding", "interaction")}
    print(f"  {len(spec.states)} states ({counts['action']} ACTION, {counts['holding']} FREE_MOTION(X), "
          f"{counts['interaction']} INTERACTION), {len(spec.transitions)} transitions")
    _step("pictures (paper Figs. 5 and 6)")
    OUT.mkdir(parents=True, exist_ok=True)
    from afford.compiler.affordance_graph import build_graph

    for name, data in (("kitchen_graph.png", export_graph(build_graph(result.scene), "png")),
                       ("kitchen_fsm.png", export_fsm(spec.to_dict(), "png")),
                       ("kitchen_fsm.svg", export_fsm(spec.to_dict(), "svg"))):
        (OUT / name).write_bytes(data)
        print(f"  wrote {OUT / name}")


def _afford() -> str:
    """How to call afford from here: `afford` if the shell finds this one, else its path."""
    here = Path(sys.executable).parent / "afford"
    found = shutil.which("afford")
    if found and Path(found).resolve() == here.resolve():
        return "afford"
    if not here.exists():
        return "afford"
    try:
        return str(here.relative_to(Path.cwd()))
    except ValueError:
        return str(here)


def replay() -> None:
    _step("replay the bundled operator recording (afford simulate)")
    from afford.sim.demo_replay import run_demo

    log = OUT / "kitchen_log.csv"
    result = run_demo(log)
    print(result.summary())
    from afford.runtime.load import load_spec
    from afford.viewer.log_track import read_log
    from afford.viewer.world import World
    from afford.viz.log_plot import plot_log

    picture = OUT / "kitchen_log.png"
    picture.write_bytes(plot_log(read_log(log), World(load_spec(SCENE)), "png"))
    print(f"  wrote {picture} (states, distance to the fixture, intention, x/y/z over time)")
    print(f"  in 3D, in the browser: {_afford()} view {SCENE} --log {log}")
    print(f"  live, with no hardware: {_afford()} run {SCENE} --input viewer --robot sim --view")


def experiment() -> None:
    if importlib.util.find_spec("afford.sim.experiment") is None:
        return
    _step("the paper's experiment, quick form (afford experiment --quick)")
    from afford.sim.experiment.trials import run_experiment

    report = run_experiment(out_dir=OUT / "experiment", quick=True, progress=sys.stderr.isatty())
    summary = json.loads((report.parent / "summary.json").read_text())
    times, rates = summary["task_time_s"], summary["success_rate"]
    print(f"  picking the lid, {summary['trials']} paired trials: task time {times['no_fixture']['mean']:.2f} s without "
          f"the fixture, {times['fixture']['mean']:.2f} s with it (paper: 6 s -> 3 s); success "
          f"{rates['no_fixture']:.0%} / {rates['fixture']:.0%}")
    print(f"  intention: {summary['intent']['segments']} segments of 1 s, paper's network "
          f"{summary['intent']['accuracy']:.1%} correct (cross-validated)")
    print(f"  report: {report}")


def main() -> None:
    t0 = time.perf_counter()
    compile_and_draw()
    replay()
    experiment()
    print(f"\ndemo done in {time.perf_counter() - t0:.0f} s; everything is under {OUT}/ and generated/kitchen/")


if __name__ == "__main__":
    main()
