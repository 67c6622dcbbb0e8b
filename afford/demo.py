"""`afford demo` (and `make demo`): the main job on the paper's kitchen, end to end, saying
where everything is.

1. compile the kitchen scene into DIR/compiled/;
2. draw its affordance graph and supervisor (the paper's Figs. 5 and 6);
3. replay the bundled operator recording through supervisor, fixtures and IK, and plot it;
4. run the paper's experiment in its quick form.

The scene is data.kitchen_scene(): the checkout's when the working folder has one, else the
copy shipped in the package, so the demo runs from any folder.
"""

from __future__ import annotations

import json
import shutil
import sys
import time
from pathlib import Path

from afford.untrusted.shown_name import shown

OUT = Path("out") / "demo"


def _step(title: str) -> None:
    print(f"\n== {title}", flush=True)


def _wrote(path: Path, what: str = "") -> None:
    print(f"  wrote {shown(path)}" + (f" ({what})" if what else ""))


def compile_and_draw(scene: Path, out: Path) -> None:
    from afford.compiler import pipeline
    from afford.compiler.affordance_graph import build_graph
    from afford.viz import export_fsm, export_graph

    _step(f"compile {shown(scene)}")
    result = pipeline.compile_scene(scene, out / "compiled")
    for w in result.warnings:
        print(w, file=sys.stderr)
    for path in pipeline.write(result):
        _wrote(path)
    spec = result.spec
    counts = {k: sum(s.kind == k for s in spec.states) for k in ("action", "holding", "interaction")}
    print(f"  {len(spec.states)} states ({counts['action']} ACTION, {counts['holding']} FREE_MOTION(X), "
          f"{counts['interaction']} INTERACTION), {len(spec.transitions)} transitions")
    _step("pictures (paper Figs. 5 and 6)")
    for name, data in (("kitchen_graph.png", export_graph(build_graph(result.scene), "png")),
                       ("kitchen_fsm.png", export_fsm(spec.to_dict(), "png")),
                       ("kitchen_fsm.svg", export_fsm(spec.to_dict(), "svg"))):
        (out / name).write_bytes(data)
        _wrote(out / name)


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


def replay(scene: Path, out: Path) -> None:
    from afford.data import bundled_recording
    from afford.runtime.load import load_spec
    from afford.sim.operator_csv import read_operator
    from afford.sim.replay import simulate
    from afford.viewer.log_track import read_log
    from afford.viewer.world import World
    from afford.viz.log_plot import plot_log

    _step("replay the bundled operator recording (afford simulate)")
    log = out / "kitchen_log.csv"
    result = simulate(scene, read_operator(bundled_recording("kitchen_operator.csv")), log=log, progress=True)
    print(result.summary())
    picture = out / "kitchen_log.png"
    picture.write_bytes(plot_log(read_log(log), World(load_spec(scene)), "png"))
    _wrote(picture, "states, distance to the fixture, intention, x/y/z over time")
    print(f"  in 3D, in the browser: {_afford()} view {shown(scene)} --log {shown(log)}")
    print(f"  live, with no hardware: {_afford()} run {shown(scene)} --input viewer --robot sim --view")


def experiment(scene: Path, out: Path) -> None:
    from afford.sim.experiment.trials import run_experiment

    _step("the paper's experiment, quick form (afford experiment --quick)")
    report = run_experiment(out_dir=out / "experiment", quick=True, progress=sys.stderr.isatty(), scene=scene)
    summary = json.loads((report.parent / "summary.json").read_text())
    times, rates = summary["task_time_s"], summary["success_rate"]
    print(f"  picking the lid, {summary['trials']} paired trials: task time {times['no_fixture']['mean']:.2f} s without "
          f"the fixture, {times['fixture']['mean']:.2f} s with it (paper: 6 s -> 3 s); success "
          f"{rates['no_fixture']:.0%} / {rates['fixture']:.0%}")
    print(f"  intention: {summary['intent']['segments']} segments of 1 s, paper's network "
          f"{summary['intent']['accuracy']:.1%} correct (cross-validated)")
    print(f"  report: {shown(report)}")


def run(out: Path = OUT) -> None:
    """The whole demo, writing everything into `out` (created)."""
    from afford.data import kitchen_scene
    from afford.errors import DataError
    from afford.untrusted import cannot_write, refuse_input_as_output

    scene = kitchen_scene()
    refuse_input_as_output(out, [("scene", scene), ("scene's folder", scene.parent)])
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise DataError(cannot_write(e, "the demo's folder"), file=str(out)) from None
    t0 = time.perf_counter()
    compile_and_draw(scene, out)
    replay(scene, out)
    experiment(scene, out)
    print(f"\ndemo done in {time.perf_counter() - t0:.0f} s; everything is under {shown(out)}/")
