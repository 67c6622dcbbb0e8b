"""`run_experiment`: the whole experiment, from the scene to `report.md`.

1. the intention study (45 reaches, 1 s segments, the paper's network and the default
   model by cross-validation; Fig. 4);
2. the relations graph and its state machine (Figs. 5, 6);
3. picking the lid with and without the fixture, N paired trials each (Figs. 7-9), the
   wrong-goal and leave-the-funnel conditions, and (not with quick) a tracking-noise sweep;
4. `summary.json` and `report.md`.
Same seed, same numbers: every draw comes from the seed; nothing depends on the clock.
"""

from __future__ import annotations

import functools
import json
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from afford.data import kitchen_scene
from afford.errors import InputError
from afford.sim.experiment import figures, intent_study, protocol, stats
from afford.sim.experiment.params import ExperimentParams
from afford.sim.progress import progress_bar
from afford.spec.supervisor_spec import SupervisorSpec
from afford.untrusted.shown_name import shown

SCENE = Path("scenes") / "kitchen.yaml"  # from the repository root, as the README runs it
DEFAULT_TRIALS, QUICK_TRIALS = 30, 6
MAX_TRIALS = 1000
PAPER = {"task_time_s": {"no_fixture": 6.0, "fixture": 3.0}, "segments": 93,
         "trajectories": 45, "intent": "a very low failure rate"}


def _round(v):
    if isinstance(v, float):
        return float(f"{v:.6g}") if np.isfinite(v) else None
    if isinstance(v, dict):
        return {k: _round(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_round(x) for x in v]
    if isinstance(v, np.generic):
        return _round(v.item())
    return v


def _condition_summary(rs, spec: SupervisorSpec) -> dict:
    return {"task_time_s": stats.describe([r.time for r in rs]),
            "success_rate": float(np.mean([r.success for r in rs])),
            "final_error_m": stats.describe([r.lateral for r in rs]),
            "final_height_error_m": stats.describe([abs(r.height) for r in rs]),
            "funnel_exits": int(sum(r.exits for r in rs)),
            "trials_with_exit": int(sum(r.exits > 0 for r in rs)),
            "corrections_mean": float(np.mean([r.corrections for r in rs])),
            "grasp_applied": int(sum(r.grasped for r in rs)),
            "time_in_wrong_action_s": float(np.mean([_wrong_time(r, spec) for r in rs])),
            "wrong_first": int(sum(_wrong_first(r, spec) for r in rs)),
            "engaged_s": stats.describe([_engaged(r, spec) for r in rs])}


def _action_target(spec: SupervisorSpec, name: str) -> str | None:
    """The target of an ACTION state; None for a state of another kind."""
    return spec.target_of(name) if spec.kind_of(name) == "action" else None


def _engaged(r, spec: SupervisorSpec) -> float:
    """When the task's ACTION state was first entered [s] (the trial's end if never)."""
    return next((t for t, name in r.entered if _action_target(spec, name) == protocol.TASK_TARGET), r.time)


def _wrong_first(r, spec: SupervisorSpec) -> bool:
    """The first ACTION state entered was another target's than the task's."""
    first = next((target for _, name in r.entered if (target := _action_target(spec, name)) is not None), None)
    return first is not None and first != protocol.TASK_TARGET


def _wrong_time(r, spec: SupervisorSpec) -> float:
    """Time spent in ACTION states of another target than the task's [s]."""
    total, entered = 0.0, list(r.entered) + [(r.time, None)]
    for (t0, name), (t1, _) in zip(entered, entered[1:]):
        target = _action_target(spec, name)
        if target is not None and target != protocol.TASK_TARGET:
            total += t1 - t0
    return total


def _scene_parts(scene: Path):
    from afford import build_graph, compile_supervisor, load_scene

    sc = load_scene(scene)
    spec = compile_supervisor(build_graph(sc), sc)
    names = [str(o["id"]) for o in spec.objects]
    positions = [o["position"] for o in spec.objects]
    return spec, names, positions


def run_experiment(out_dir, trials: int | None = None, seed: int = 0, quick: bool = False,
                   progress: bool = False, scene: str | Path | None = None) -> Path:
    """Run the experiment and write its figures, summary.json and report.md into out_dir.

    Args:
        out_dir: folder to write into (created).
        trials: paired trials per condition; default 30 (6 with quick).
        seed: the seed of every draw.
        quick: fewer trials, 2 cross-validation folds, no noise sweep (under a minute).
        progress: draw a progress bar on stderr (only when it is a terminal).
        scene: the scene (default scenes/kitchen.yaml); it needs ACTION(lid).

    Returns:
        The path of report.md.
    """
    n = trials if trials is not None else (QUICK_TRIALS if quick else DEFAULT_TRIALS)
    if not isinstance(n, int) or isinstance(n, bool) or not 2 <= n <= MAX_TRIALS:
        raise InputError(f"trials must be an integer from 2 to {MAX_TRIALS}, not {n!r}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if scene is None:
        scene = kitchen_scene()
    scene = Path(scene)
    if not scene.is_file():
        raise InputError(f"{shown(scene)}: no such scene file; give the path of a scene, or none for the bundled kitchen")
    params = ExperimentParams()
    spec, names, positions = _scene_parts(scene)
    try:
        _point, _axis, others = protocol.task_geometry(spec)
    except ValueError as e:
        raise InputError(f"{shown(scene)}: {e}") from None
    folds = 2 if quick else intent_study.FOLDS
    conds = protocol.MAIN + protocol.extra_conditions(others[0] if others else None)
    sweep = not quick
    bar = progress_bar(2 * folds + 1 + n * len(conds) + (6 * n if sweep else 0), "intention study", progress)
    tick = functools.partial(bar.update, 1)
    with bar:
        study_set = intent_study.study_trials(names, positions, _rest(spec), seed)
        study = intent_study.run_study(study_set, seed, tick, folds=folds)
        models = intent_study.train_all(study_set, seed)
        tick()
        _stage(bar, "picking the lid")
        results = protocol.run_conditions(spec, conds, n, seed, params, tick, models)
        rows = protocol.noise_sweep(spec, n, seed, params, tick) if sweep else None
        _stage(bar, "figures")
        figs = _figures(out, scene, spec, study, results, rows, params)
    summary = _summary(seed, n, quick, scene, study, results, rows, params, figs, spec)
    summary["geometry"] = _round(_geometry(spec, others[0] if others else None))
    (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n", encoding="utf-8")
    from afford.sim.experiment.experiment_report import write_report

    return write_report(out / "report.md", summary)


def _stage(bar, label: str) -> None:
    bar.label = label
    bar.render_progress()


def _rest(spec) -> np.ndarray:
    """The gripper's position at the arm's neutral posture: where every reach starts [m]."""
    from afford.ik import ArmIK
    from afford.ik.spec_arm import arm_model_of

    ik = ArmIK(robot=arm_model_of(spec))
    return np.asarray(ik.fk(ik.q_neutral)[0], float)


def _figures(out, scene, spec, study, results, rows, params) -> list[str]:
    lim = params.task.time_limit
    fix, nof = results["fixture"], results["no_fixture"]
    tmax = min(lim, max(max(r.time for r in fix), max(r.time for r in nof)) + 0.5)
    paths = [figures.confusion(study["models"], out / "fig4_confusion.png")]
    paths += figures.pictures(scene, spec, out)
    paths.append(figures.task_time(results, out / "fig7_task_time.png", lim))
    paths.append(figures.distance(fix, out / "fig8_distance_fixture.png",
                                  "with the fixture (left hand)", tmax))
    paths.append(figures.distance(nof, out / "fig9_distance_no_fixture.png",
                                  "without the fixture (left hand)", tmax))
    if len(results) > 2:
        paths.append(figures.conditions(results, out / "conditions.png", lim))
    if rows:
        paths.append(figures.noise_sweep(rows, out / "noise_sweep.png"))
    return [p.name for p in paths]


def _summary(seed, n, quick, scene, study, results, rows, params, figs, typed: SupervisorSpec) -> dict:
    fix, nof = results["fixture"], results["no_fixture"]
    t = lambda rs: [r.time for r in rs]  # noqa: E731
    paper = study["models"]["paper"]
    tests = {"task_time": stats.paired(t(nof), t(fix), seed),
             "final_error": stats.paired([r.lateral for r in nof], [r.lateral for r in fix], seed),
             "success": stats.rates([r.success for r in nof], [r.success for r in fix])}
    tests["success"]["order"] = ["no_fixture", "fixture"]
    for name, a, b in (("wrong_goal_cost", "wrong_goal", "fixture"),
                       ("leave_cost_with_fixture", "leave_fixture", "fixture"),
                       ("leave_fixture_benefit", "leave_no_fixture", "leave_fixture"),
                       ("classifier_paper_vs_geometric", "classifier_paper", "fixture"),
                       ("classifier_default_vs_geometric", "classifier_default", "fixture")):
        if a in results:
            tests[name] = stats.paired(t(results[a]), t(results[b]), seed)
    near = {k: [_first_near(r) for r in rs] for k, rs in (("fixture", fix), ("no_fixture", nof))}
    s = {
        "seed": seed, "trials": n, "quick": quick, "scene": scene.name,
        "task_time_s": {"fixture": stats.describe(t(fix)), "no_fixture": stats.describe(t(nof))},
        "final_error_m": {"fixture": stats.describe([r.lateral for r in fix]),
                          "no_fixture": stats.describe([r.lateral for r in nof])},
        "success_rate": {"fixture": float(np.mean([r.success for r in fix])),
                         "no_fixture": float(np.mean([r.success for r in nof]))},
        "time_near_s": {k: stats.describe(v) for k, v in near.items()},
        "conditions": {k: _condition_summary(rs, typed) for k, rs in results.items()},
        "intent": {"trajectories": study["trajectories"], "segments": study["segments"],
                   "segments_per_trajectory": study["segments_per_trajectory"],
                   "folds": study["folds"], "model": "paper",
                   "accuracy": paper["accuracy"], "accuracy_ci": paper["accuracy_ci"],
                   "confusion": paper["confusion"], "models": study["models"]},
        "tests": tests,
        "noise_sweep": rows,
        "paper": PAPER,
        "params": asdict(params),
        "figures": figs,
    }
    return _round(s)


def _geometry(spec: SupervisorSpec, wrong: str | None) -> dict:
    """The task's funnel and the wrong goal's: their points, radii and the distance of their axes."""
    # an action state always has a fixture (the compiler gives each a funnel)
    f: dict[str | None, Any] = {s.target: s.constraint for s in spec.states if s.kind == "action"}
    lid = f[protocol.TASK_TARGET]
    out = {"target": protocol.TASK_TARGET, "point": lid["point"], "radius": lid["radius"],
           "depth": lid["depth"], "wrong_goal": wrong}
    if wrong is not None and f.get(wrong, {}).get("type") == "funnel":
        w = f[wrong]
        d = np.subtract(w["point"], lid["point"])
        a = np.asarray(lid["axis"], float)
        out["wrong_radius"] = w["radius"]
        out["axis_distance_m"] = float(np.linalg.norm(d - (d @ a) * a))
    return out


def _first_near(r, radius: float = 0.03) -> float:
    """First time the gripper came within `radius` of the grasp point [s] (limit if never)."""
    k = np.nonzero(r.dist <= radius)[0]
    return float(r.t[k[0]]) if len(k) else float(r.time)
