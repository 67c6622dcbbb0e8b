"""The experiment: the success rule, the closed loop's determinism, the summary's schema, the CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from afford.cli import main as cli_main
from afford.errors import InputError
from afford.sim.experiment import protocol, stats
from afford.sim.experiment.closed_loop import Condition, run_trial
from afford.sim.experiment.params import ExperimentParams, TaskParams
from afford.sim.experiment.success import DwellMonitor, errors, first_success
from afford.sim.experiment.trials import SCENE, _scene_parts, run_experiment

POINT = np.array([0.7, -0.05, -0.01])
AXIS = np.array([0.0, 0.0, 1.0])
TASK = TaskParams(lateral_tol=0.015, height_tol=0.015, dwell=0.3, time_limit=20.0)
DT = 0.01


def path(offsets_at):
    """A trajectory at 100 Hz: offset from the grasp point given per time by a function."""
    t = np.arange(0, 5.0, DT)
    return t, np.array([POINT + offsets_at(tk) for tk in t])


# -- the success rule ----------------------------------------------------------------------

def test_success_after_the_dwell_once_inside():
    t, ee = path(lambda tk: np.array([0.005, 0.0, 0.0]) if tk >= 1.0 else np.array([0.1, 0.0, 0.1]))
    assert first_success(t, ee, POINT, AXIS, TASK) == pytest.approx(1.3)


def test_a_break_in_the_streak_restarts_the_dwell():
    def off(tk):
        if tk < 1.0 or 1.2 <= tk < 1.25:
            return np.array([0.0, 0.02, 0.0])  # 2 cm lateral: out
        return np.array([0.0, 0.01, 0.0])
    t, ee = path(off)
    assert first_success(t, ee, POINT, AXIS, TASK) == pytest.approx(1.55)


@pytest.mark.parametrize("offset", [(0.0151, 0.0, 0.0), (0.011, 0.011, 0.0), (0.0, 0.0, 0.0151),
                                    (0.0, 0.0, -0.0151)])
def test_just_outside_a_tolerance_never_succeeds(offset):
    t, ee = path(lambda tk: np.array(offset))
    assert first_success(t, ee, POINT, AXIS, TASK) is None


def test_lateral_is_measured_from_the_axis_and_height_along_it():
    axis = np.array([1.0, 0.0, 0.0])  # a grasp from the side
    lat, h = errors(POINT + np.array([0.015, 0.0, 0.005]), POINT, axis)
    assert lat[0] == pytest.approx(0.005) and h[0] == pytest.approx(0.015)
    task = TaskParams(lateral_tol=0.01, height_tol=0.02)
    t, ee = path(lambda tk: np.array([0.015, 0.0, 0.005]))
    assert first_success(t, ee, POINT, axis, task) == pytest.approx(0.3)
    assert first_success(t, ee, POINT, AXIS, task) is None  # from above it is 1.5 cm off the axis


def test_too_late_is_a_failure():
    t, ee = path(lambda tk: np.zeros(3) if tk >= 1.0 else np.array([0.1, 0.0, 0.0]))
    late = TaskParams(time_limit=1.2)
    assert first_success(t, ee, POINT, AXIS, late) is None
    assert first_success(t, ee, POINT, AXIS, TaskParams(time_limit=1.3)) == pytest.approx(1.3)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(-0.03, 0.03), st.floats(-0.03, 0.03), st.floats(-0.03, 0.03)),
                min_size=2, max_size=12),
       st.integers(1, 40), st.floats(0.0, 0.5))
def test_streaming_monitor_agrees_with_the_offline_rule(steps, hold, dwell):
    # piecewise-constant offsets, each held `hold` ticks
    offs = np.repeat(np.array(steps), hold, axis=0)
    t = np.arange(len(offs)) * DT
    ee = POINT + offs
    task = TaskParams(dwell=dwell)
    m = DwellMonitor(POINT, AXIS, task)
    got = next((float(tk) for tk, x in zip(t, ee) if m.update(float(tk), x)), None)
    want = first_success(t, ee, POINT, AXIS, task)
    assert (got is None) == (want is None)
    if want is not None:
        assert got == pytest.approx(want)


# -- statistics ------------------------------------------------------------------------------

def test_paired_statistics_see_a_real_difference_and_not_a_null_one():
    rng = np.random.default_rng(1)
    base = rng.uniform(2, 4, 30)
    s = stats.paired(base + 1.0 + rng.normal(0, 0.2, 30), base)
    assert s["wilcoxon"]["p"] < 0.001 and s["t_test"]["p"] < 0.001
    assert s["t_interval"][0] < 1.0 < s["t_interval"][1]
    assert s["bootstrap_interval"][0] < 1.0 < s["bootstrap_interval"][1]
    assert s["rank_biserial"] > 0.9 and s["cohens_dz"] > 3
    null = stats.paired(base + rng.normal(0, 0.2, 30), base)
    assert null["t_interval"][0] < 0 < null["t_interval"][1]


def test_rates_have_wilson_intervals_and_mcnemar():
    r = stats.rates([True] * 10, [True] * 4 + [False] * 6)
    assert r["a"] == 1.0 and r["b"] == 0.4 and r["discordant"] == [6, 0]
    assert r["b_ci"][0] < 0.4 < r["b_ci"][1] and r["mcnemar_p"] == pytest.approx(2 * 0.5 ** 6)


# -- the closed loop -------------------------------------------------------------------------

@pytest.fixture(scope="module")
def spec():
    return _scene_parts(SCENE)[0]


def _times(spec, seed, trials=2):
    res = protocol.run_conditions(spec, protocol.MAIN, trials, seed)
    return {k: [(r.time, r.success, r.lateral, r.corrections, r.exits) for r in v] for k, v in res.items()}


def test_same_seed_same_trials_and_another_seed_differs(spec):
    a, b = _times(spec, 3), _times(spec, 3)
    assert a == b
    assert _times(spec, 4) != a


def test_the_fixture_trial_is_the_same_operator(spec):
    """Common random numbers: until the first correction the hands coincide in both conditions."""
    point, axis, _ = protocol.task_geometry(spec)
    out = {}
    for cond in protocol.MAIN:
        sup = protocol.supervisor_for(spec, cond)
        out[cond.name] = run_trial(sup, cond, 7, 0, point, axis)
    f, n = out["fixture"], out["no_fixture"]
    k = min(len(f.dist), len(n.dist))
    # before the lid's funnel takes over (the first second) the gripper does the same
    early = f.t[:k] < 0.5
    assert np.allclose(f.dist[:k][early], n.dist[:k][early], atol=1e-6)
    assert f.success and f.lateral <= TASK.lateral_tol


def test_a_failure_runs_to_the_time_limit(spec):
    point, axis, _ = protocol.task_geometry(spec)
    impossible = ExperimentParams(task=TaskParams(lateral_tol=1e-5, height_tol=1e-5, time_limit=1.5))
    cond = Condition("no_fixture", False)
    r = run_trial(protocol.supervisor_for(spec, cond), cond, 0, 0, point, axis, impossible)
    assert not r.success and r.time == 1.5 and r.t[-1] == pytest.approx(1.5, abs=0.02)


# -- the whole run: schema, report, CLI --------------------------------------------------------

@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("exp")
    report = run_experiment(out, trials=2, seed=5, quick=True)
    return out, report


def _describe_ok(d, n):
    assert set(d) >= {"mean", "median", "values"}
    assert isinstance(d["mean"], float) and isinstance(d["median"], float)
    assert len(d["values"]) == n and all(isinstance(v, float) for v in d["values"])
    assert min(d["values"]) <= d["median"] <= max(d["values"])


@pytest.mark.slow  # the experiment's quick run: about 15 s
def test_summary_schema(quick_run):
    out, _ = quick_run
    s = json.loads((out / "summary.json").read_text())
    assert s["seed"] == 5 and s["trials"] == 2 and s["quick"] is True
    for key in ("task_time_s", "final_error_m"):
        assert set(s[key]) >= {"fixture", "no_fixture"}
        for cond in ("fixture", "no_fixture"):
            _describe_ok(s[key][cond], 2)
    for cond in ("fixture", "no_fixture"):
        assert 0.0 <= s["success_rate"][cond] <= 1.0
        assert all(0 < v <= 20.0 for v in s["task_time_s"][cond]["values"])
    it = s["intent"]
    assert it["trajectories"] == 45 and isinstance(it["segments"], int) and it["segments"] > 45
    assert 0.0 <= it["accuracy"] <= 1.0
    labels, m = it["confusion"]["labels"], it["confusion"]["matrix"]
    assert labels == ["lid", "pot", "scoop"] and len(m) == 3 and all(len(r) == 3 for r in m)
    assert sum(map(sum, m)) == it["segments"]
    assert set(it["models"]) == {"paper", "default"}
    tt = s["tests"]["task_time"]
    assert set(tt) >= {"n", "mean_difference", "t_interval", "bootstrap_interval", "ratio_of_means"}
    assert set(s["tests"]["success"]) >= {"a", "b", "a_ci", "b_ci", "mcnemar_p"}
    assert set(s["conditions"]) == {"fixture", "no_fixture", "wrong_goal", "leave_fixture",
                                    "leave_no_fixture", "classifier_paper", "classifier_default"}
    for c in s["conditions"].values():
        assert 0 <= c["wrong_first"] <= 2 and c["time_in_wrong_action_s"] >= 0.0


@pytest.mark.slow  # the experiment's quick run: about 15 s
def test_report_and_figures(quick_run):
    out, report = quick_run
    text = report.read_text()
    s = json.loads((out / "summary.json").read_text())
    assert report.name == "report.md"
    # each row of the results table shows this run's computed figures in its last column
    rows = {line.split("|")[1].strip(): line.split("|")[-2].strip() for line in text.splitlines()
            if line.startswith("| ") and line.count("|") == 4}
    T, it = s["task_time_s"], s["intent"]
    assert rows["task time without fixture, mean (median)"] == (
        f"{T['no_fixture']['mean']:.2f} s ({T['no_fixture']['median']:.2f} s)")
    assert rows["task time with fixture, mean (median)"] == f"{T['fixture']['mean']:.2f} s ({T['fixture']['median']:.2f} s)"
    assert rows["intention segments"] == str(it["segments"])
    assert rows["intention accuracy, paper's network"].startswith(f"{100 * it['accuracy']:.1f} %")
    assert rows["success rate without / with"].startswith(f"{100 * s['success_rate']['no_fixture']:.1f} %")
    for name in s["figures"]:
        p = out / name
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size < 200_000
    assert {"fig4_confusion.png", "fig5_graph.png", "fig6_fsm.png", "fig7_task_time.png",
            "fig8_distance_fixture.png", "fig9_distance_no_fixture.png"} <= set(s["figures"])


@pytest.mark.slow
def test_two_runs_with_the_same_seed_write_the_same_summary(quick_run, tmp_path):
    out, _ = quick_run
    run_experiment(tmp_path, trials=2, seed=5, quick=True)
    assert (tmp_path / "summary.json").read_bytes() == (out / "summary.json").read_bytes()
    assert (tmp_path / "report.md").read_bytes() == (out / "report.md").read_bytes()


@pytest.mark.parametrize("n", [0, 1, True, 1001, 2.5])
def test_bad_trial_counts_are_input_errors(n, tmp_path):
    with pytest.raises(InputError):
        run_experiment(tmp_path, trials=n)


@pytest.mark.parametrize("args", [["--trials", "1"], ["--trials", "x"], ["--seed", "s"], []])
def test_cli_bad_input_exits_2(args, tmp_path, capsys):
    argv = ["experiment", *args] + (["-o", str(tmp_path)] if args else [])
    with pytest.raises(SystemExit) as e:
        cli_main(argv)
    assert e.value.code == 2
    assert "Traceback" not in capsys.readouterr().err


def test_cli_help_exits_0(capsys):
    with pytest.raises(SystemExit) as e:
        cli_main(["experiment", "--help"])
    assert e.value.code == 0
    assert "--trials" in capsys.readouterr().out


def test_the_distance_figure_has_a_median_band_and_marks_the_states(monkeypatch, tmp_path):
    """Figs. 8/9 (issue 11, item 4): the median and interquartile band over the trials, and
    a mark where each trial entered a state."""
    from types import SimpleNamespace

    from matplotlib.collections import PolyCollection

    from afford.sim.experiment import figures

    t = np.linspace(0.0, 4.0, 81)
    trials = [SimpleNamespace(t=t, dist=np.maximum(0.0, 0.3 - (0.05 + 0.01 * i) * t),
                              entered=((0.0, "FREE_MOTION"), (1.0 + 0.1 * i, "ACTION(lid)"),
                                       (3.0, "FREE_MOTION(lid)")))
              for i in range(5)]
    shown = {}
    monkeypatch.setattr(figures, "_save", lambda fig, path: shown.setdefault("fig", fig) and path)
    figures.distance(trials, tmp_path / "d.png", "test", 5.0)
    ax = shown["fig"].axes[0]
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    median = lines["median"]
    x, y = median.get_xdata(), median.get_ydata()
    k = int(np.argmin(np.abs(x - 2.0)))
    at = [100 * np.interp(x[k], r.t, r.dist) for r in trials]
    assert y[k] == pytest.approx(np.median(at))
    band = [c for c in ax.collections if isinstance(c, PolyCollection)]
    assert len(band) == 1 and band[0].get_label() == "interquartile band"
    entered = [ln for ln in ax.get_lines() if ln.get_marker() == "v" and len(ln.get_xdata()) == 1]
    grasped = [ln for ln in ax.get_lines() if ln.get_marker() == "o" and len(ln.get_xdata()) == 1]
    assert sorted(float(ln.get_xdata()[0]) for ln in entered) == pytest.approx([1.0, 1.1, 1.2, 1.3, 1.4])
    assert len(grasped) == 5  # FREE_MOTION(lid): holding
    assert {"entered ACTION", "grasped"} <= set(lines)
