"""`afford experiment --physics`: the lid picked and put on the pot in MuJoCo, with and without
the fixture, N paired trials each, in parallel over `jobs` processes (joblib).

Every trial resets its supervisor and its world and draws from (seed, trial) alone, so the
numbers do not depend on how the trials are spread over processes: `-j 1` and `-j 4` write
the same summary. Each process builds its supervisor and world once per condition.
"""

from __future__ import annotations

import functools
import json
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from afford.errors import InputError
from afford.sim.experiment import figures, protocol, stats
from afford.sim.experiment.closed_loop import Condition
from afford.sim.experiment.params import PlaceParams
from afford.sim.experiment.place_trial import PlaceResult, place_geometry, run_place_trial
from afford.sim.experiment.trials import DEFAULT_TRIALS, MAX_TRIALS, QUICK_TRIALS, _round
from afford.sim.progress import progress_bar
from afford.untrusted.shown_name import shown

SCENE = "kitchen_physics.yaml"
MAX_JOBS = 64


def physics_scene(robot: str | None = None) -> Path:
    """scenes/kitchen_physics.yaml (the paper's robot's) or kitchen_physics_ROBOT.yaml of the working
    folder when it has one, else the bundled copy; InputError when none ships for that robot."""
    from afford.data import bundled_scene
    from afford.robots import DEFAULT_ROBOT

    name = SCENE if robot in (None, DEFAULT_ROBOT) else f"kitchen_physics_{robot}.yaml"
    local = Path("scenes") / name
    return local if local.is_file() else bundled_scene(name)


@functools.cache
def _rig(scene: str, cond: Condition) -> tuple[Any, Any, Any]:
    """This process's supervisor, physics world and task geometry for one condition."""
    from afford import build_graph, compile_supervisor, load_scene
    from afford.physics.from_scene import physics_for

    sc = load_scene(scene)
    spec = compile_supervisor(build_graph(sc), sc)
    sup = protocol.supervisor_for(spec, cond)
    return sup, physics_for(Path(scene), sup.arm, sup.dt), place_geometry(spec, protocol.TASK_TARGET)


def one_trial(scene: str, cond: Condition, seed: int, trial: int) -> PlaceResult:
    """Trial `trial` of `cond` (what a worker runs)."""
    sup, world, geo = _rig(scene, cond)
    return run_place_trial(sup, world, cond, seed, trial, geo)


def run_trials(scene: Path, trials: int, seed: int, jobs: int = 1,
               tick: Any = None) -> dict[str, list[PlaceResult]]:
    """Both conditions' trials (fixture, no_fixture), in trial order; `tick()` after each trial."""
    from joblib import Parallel, delayed

    work = [(cond, i) for cond in protocol.MAIN for i in range(trials)]
    run = Parallel(n_jobs=jobs, return_as="generator")
    out: dict[str, list[PlaceResult]] = {cond.name: [] for cond in protocol.MAIN}
    for r in run(delayed(one_trial)(str(scene), cond, seed, i) for cond, i in work):
        out[r.condition].append(r)
        if tick is not None:
            tick()
    return out


def run_physics_experiment(out_dir: str | Path, trials: int | None = None, seed: int = 0, quick: bool = False,
                           jobs: int = 1, progress: bool = False, scene: str | Path | None = None) -> Path:
    """Run the pick-and-place trials and write summary.json, report.md and the task-time figure.

    Args:
        out_dir: folder to write into (created).
        trials: paired trials per condition; default 30 (6 with quick).
        seed: the seed of every draw; jobs: worker processes (1: this one).
        progress: draw a progress bar on stderr (only when it is a terminal).
        scene: a physics-ready scene (default kitchen_physics.yaml) with ACTION(lid) and an
            INTERACTION(lid, ...) funnel.

    Returns:
        The path of report.md. Raises InputError on bad arguments or a scene without the task.
    """
    n = trials if trials is not None else (QUICK_TRIALS if quick else DEFAULT_TRIALS)
    if not isinstance(n, int) or isinstance(n, bool) or not 2 <= n <= MAX_TRIALS:
        raise InputError(f"trials must be an integer from 2 to {MAX_TRIALS}, not {n!r}")
    if not isinstance(jobs, int) or isinstance(jobs, bool) or not 1 <= jobs <= MAX_JOBS:
        raise InputError(f"jobs must be an integer from 1 to {MAX_JOBS}, not {jobs!r}")
    path = Path(scene) if scene is not None else physics_scene()
    if not path.is_file():
        raise InputError(f"{shown(path)}: no such scene file")
    _check_scene(path)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    bar = progress_bar(n * len(protocol.MAIN), "pick and place (physics)", progress)
    with bar:
        results = run_trials(path, n, seed, jobs, functools.partial(bar.update, 1))
    place = PlaceParams()
    fig = figures.task_time(results, out / "task_time.png", place.time_limit)
    summary = _round(summary_of(results, seed, n, quick, path, place) | {"figures": [fig.name]})
    (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n", encoding="utf-8")
    report = out / "report.md"
    report.write_text(report_text(summary), encoding="utf-8")
    return report


def _check_scene(path: Path) -> None:
    from afford import build_graph, compile_supervisor, load_scene

    sc = load_scene(path)
    try:
        place_geometry(compile_supervisor(build_graph(sc), sc), protocol.TASK_TARGET)
    except ValueError as e:
        raise InputError(f"{shown(path)}: {e}") from None
    if not any(o.name == protocol.TASK_TARGET and o.shape is not None and not o.fixed for o in sc.objects):
        raise InputError(f"{shown(path)}: the {protocol.TASK_TARGET} needs a shape (and no `fixed`) to be "
                         "picked in the physics")


def summary_of(results: dict[str, list[PlaceResult]], seed: int, n: int, quick: bool, scene: Path,
               place: PlaceParams) -> dict:
    """The summary.json of a run: per condition, the paired tests, every trial."""
    fix, nof = results["fixture"], results["no_fixture"]
    times = lambda rs: [r.time for r in rs]  # noqa: E731
    tests = {"task_time": stats.paired(times(nof), times(fix), seed),
             "success": stats.rates([r.success for r in nof], [r.success for r in fix])}
    tests["success"]["order"] = ["no_fixture", "fixture"]
    return {"seed": seed, "trials": n, "quick": quick, "scene": scene.name, "physics": True,
            "conditions": {k: _condition(rs) for k, rs in results.items()},
            "tests": tests, "place": asdict(place),
            "trial_results": {k: [_row(r) for r in rs] for k, rs in results.items()}}


def _condition(rs: list[PlaceResult]) -> dict:
    on = [r for r in rs if r.success]
    return {"success_rate": float(np.mean([r.success for r in rs])),
            "task_time_s": stats.describe([r.time for r in rs]),
            "task_time_successes_s": stats.describe([r.time for r in on]) if on else None,
            "picked": sum(r.picked is not None for r in rs), "grasped": sum(r.grasped for r in rs),
            "carried": sum(r.carried for r in rs), "released": sum(r.released for r in rs),
            "final_lateral_m": stats.describe([min(r.lateral, 10.0) for r in rs]),
            "final_tilt_deg": stats.describe([r.tilt for r in rs])}


def _row(r: PlaceResult) -> dict:
    return {"trial": r.trial, "success": r.success, "time_s": r.time, "picked_s": r.picked,
            "grasped": r.grasped, "carried": r.carried, "released": r.released,
            "lateral_m": min(r.lateral, 10.0), "height_m": max(-10.0, min(r.height, 10.0)), "tilt_deg": r.tilt}


def report_text(s: dict) -> str:
    """report.md: success and task time with and without the fixture, from the summary."""
    c, tt, sr = s["conditions"], s["tests"]["task_time"], s["tests"]["success"]
    p = s["place"]
    lines = [f"# Pick and place with real grasps (physics), seed {s['seed']}, {s['trials']} paired trials", "",
             f"Scene {s['scene']}: the lid is picked, carried over the pot and let go; a trial succeeds when "
             f"the settled lid, as MuJoCo measures it, is upright (within {p['tilt_tol']:g}°), within "
             f"{100 * p['lateral_tol']:g} cm of the pot's centre and {100 * p['height_tol']:g} cm of its top, "
             f"released by {p['time_limit']:g} s. The grasp holds only by friction.", "",
             "| | with the fixture | without |", "|---|---|---|"]
    row = lambda label, f: lines.append(f"| {label} | {f(c['fixture'])} | {f(c['no_fixture'])} |")  # noqa: E731
    row("success", lambda x: f"{100 * x['success_rate']:.0f} %")
    row("task time, mean (failures at the limit)", lambda x: f"{x['task_time_s']['mean']:.2f} s")
    row("task time, median", lambda x: f"{x['task_time_s']['median']:.2f} s")
    row("closed on the lid / grasp applied / carried / released",
        lambda x: f"{x['picked']} / {x['grasped']} / {x['carried']} / {x['released']}")
    row("settled lid from the pot's centre, median", lambda x: f"{100 * x['final_lateral_m']['median']:.1f} cm")
    lines += ["", f"Success without vs with: exact McNemar p = {sr['mcnemar_p']:.4f} "
              f"(discordant pairs {sr['discordant'][0]} / {sr['discordant'][1]})."]
    if "ratio_of_means" in tt:
        lines.append(f"Task time without / with: ratio of means {tt['ratio_of_means']:.2f} "
                     f"(95 % bootstrap interval {tt['ratio_interval'][0]:.2f}-{tt['ratio_interval'][1]:.2f})"
                     + (f", Wilcoxon p = {tt['wilcoxon']['p']:.4f}." if "wilcoxon" in tt else "."))
    lines += ["", "Every trial is in summary.json (`trial_results`); the figure is " + ", ".join(s["figures"]) + "."]
    return "\n".join(lines) + "\n"
