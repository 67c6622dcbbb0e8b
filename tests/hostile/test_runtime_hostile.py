"""Hostile input at run time (issue 8): the supervisor fed anything, compiled specs, recordings,
logs, intent models and datasets. Each case failed before its fix (a traceback, a silent
overwrite, a log lost, intention disabled for the rest of a run)."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest
import runtime_corpus
import test_runtime  # tests/: its PointIK

import afford
from afford.cli import cli
from afford.cli.common import run_guarded
from afford.errors import DataError, InputError
from afford.runtime import GeometricIntent, Supervisor
from afford.runtime.sample_check import WORKSPACE

HERE = Path(__file__).parent
KITCHEN_JSON = "generated/kitchen/supervisor.json"
OPERATOR = "scenes/recordings/kitchen_operator.csv"


class PointIK(test_runtime.PointIK):
    """tests/test_runtime.py's point arm (joints 0-2 are x, y, z), with ArmIK's box: a joint
    beyond its limits is driven back towards them at full speed."""

    def step(self, q, p_target, R_target=None, dt=0.01, rows=None, axis=None):
        q = np.array(q, dtype=float)
        vdt = self.vmax * dt
        lo, hi = np.clip(self.lower - q, -vdt, vdt), np.clip(self.upper - q, -vdt, vdt)
        dq = np.zeros(7)
        dq[:3] = np.asarray(p_target) - q[:3]
        return q + np.clip(dq, lo, hi)


def run(args: list[str], capsys) -> tuple[int, str, str]:
    code = run_guarded(cli, args)
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture(scope="module")
def kitchen() -> dict:
    return json.loads(Path(KITCHEN_JSON).read_text(encoding="utf-8"))


@pytest.fixture()
def sup(kitchen) -> Supervisor:
    return Supervisor(kitchen, ik=PointIK())


# -- the corpus on disk is what the generator writes --------------------------------------

def test_the_corpus_files_are_what_the_generator_writes() -> None:
    for rel, text in runtime_corpus.corpus().items():
        assert (HERE / rel).read_text(encoding="utf-8") == text, f"{rel}: run python tests/hostile/runtime_corpus.py"


# -- step(): a bad sample holds, and changes nothing ---------------------------------------

class Weird:
    def __float__(self):
        raise ValueError("no")


BAD_HANDS = ["abc", b"xyz", ["a", 0, 0], [1j, 0, 0], [10 ** 400, 0, 0], [[1, 2], 3, 4], object(), None,
             {"x": 1}, [Weird(), 0, 0], [1e155, 0.2, 0.2], [0.6, -1e200, 0.2], [WORKSPACE[0][1] + 0.01, 0, 0],
             np.array(["1", "2", "3"]), [math.nan, 0, 0], [0.6, 0.1], np.zeros((3, 1))]
BAD_GRIPPERS = ["x", "0.5", object(), [1], 10 ** 400, -0.5, 1.5, math.nan, math.inf, None, Weird(), 1j]
BAD_TIMES = [math.inf, -math.inf, math.nan, "now", None, 1e300, -1e300, object(), [0.0], 10 ** 400]


@pytest.mark.parametrize("hand", BAD_HANDS, ids=repr)
def test_a_hand_that_is_not_three_plausible_numbers_holds(sup, hand) -> None:
    good = sup.step(0.0, [0.6, 0.1, 0.2], 0)
    r = sup.step(0.01, hand, 0)
    assert r.hold and np.array_equal(r.q, good.q) and r.state == good.state
    assert np.all(np.isfinite(r.reference)) and np.all(np.isfinite(r.constrained))


@pytest.mark.parametrize("g", BAD_GRIPPERS, ids=repr)
def test_a_gripper_that_is_not_a_number_in_0_1_holds(sup, g) -> None:
    good = sup.step(0.0, [0.6, 0.1, 0.2], 0)
    r = sup.step(0.01, [0.6, 0.1, 0.2], g)
    assert r.hold and np.array_equal(r.q, good.q)


@pytest.mark.parametrize("t", BAD_TIMES, ids=repr)
def test_a_bad_time_is_a_bad_sample(sup, t) -> None:
    good = sup.step(0.0, [0.6, 0.1, 0.2], 0)
    r = sup.step(t, [0.6, 0.1, 0.2], 0)
    assert r.hold and np.array_equal(r.q, good.q)


@pytest.mark.parametrize("intent", [["lid"], {"lid"}, 3, object()], ids=repr)
def test_an_intent_override_that_is_not_a_name_holds(sup, intent) -> None:
    r = sup.step(0.0, [0.6, 0.1, 0.2], 0, intent=intent)
    assert r.hold and r.state == "FREE_MOTION"


def _reach_into_lid(sup: Supervisor, t0: float) -> float | None:
    """Down the lid's funnel at 0.2 m/s from 0.3 m above its grasp point: when ACTION(lid) starts."""
    for k in range(200):
        t = t0 + 0.01 * k
        r = sup.step(t, [0.70, -0.05, 0.30 - 0.002 * k], 0)
        if r.state == "ACTION(lid)":
            return t
    return None


@pytest.mark.parametrize("bad_t, bad_hand", [(math.inf, [0.7, -0.05, 0.3]), (1e300, [0.7, -0.05, 0.3]),
                                             (0.5, [0.7, -0.05, 1e200]), (0.5, [0.7, -0.05, -1e200]),
                                             (0.5, [1e200, -0.05, 0.3]), (0.5, [0.7, -0.05, 9.9])])
def test_one_wild_sample_does_not_disable_intention(kitchen, bad_t, bad_hand) -> None:
    # Before: t = inf froze the velocity filter for good; a hand at 1e200 m up the lid's axis
    # made it ~1e202 m/s, decaying for ~48 s, so nothing could be engaged; one at -1e200
    # engaged the lid while the hand rested. The hand rests in the lid's funnel, then reaches.
    sup = Supervisor(kitchen, ik=PointIK(), intent=None)
    assert isinstance(sup.intent_source, GeometricIntent)
    for k in range(50):
        sup.step(0.01 * k, [0.70, -0.05, 0.30], 0)
    sup.step(bad_t, bad_hand, 0)
    for k in range(51, 60):  # a tenth of a second at rest after it
        r = sup.step(0.01 * k, [0.70, -0.05, 0.30], 0)
    assert r.state == "FREE_MOTION", "a resting hand engaged the lid"
    t = _reach_into_lid(sup, 0.6)
    assert t is not None and t < 1.0, "intention did not recover within 0.4 s"


def test_a_hand_at_1e155_with_the_classifier_holds(kitchen) -> None:
    from afford.intent.classifier_source import ClassifierIntent

    sup = Supervisor(kitchen, ik=PointIK(), intent=ClassifierIntent())
    sup.step(0.0, [0.6, 0.1, 0.2], 0)
    for k, hand in enumerate(([1e155, 0, 0], [0, -1e200, 0], [1e300, 1e300, 1e300])):
        assert sup.step(0.04 * (k + 1), hand, 0).hold
    r = sup.step(0.2, [0.6, 0.1, 0.2], 0)
    assert not r.hold and np.all(np.isfinite(r.q))


# -- update_poses: all or nothing, InputError ---------------------------------------------

ZERO = np.zeros((4, 4))
SHEARED = np.array([[1, 0.5, 0, 0.8], [0, 1, 0, 0.25], [0, 0, 1, -0.05], [0, 0, 0, 1.0]])
BAD_POSES = [ZERO, SHEARED, np.diag([1, 1, -1, 1.0]), "0.6 0 0", ["a", "b", "c"], [1, 2], None,
             [math.nan, 0, 0], [1e200, 0, 0], np.vstack([np.eye(4)[:3], [1, 0, 0, 1]]), object(),
             [10 ** 400, 0, 0]]


@pytest.mark.parametrize("pose", BAD_POSES, ids=lambda p: repr(p)[:30])
def test_a_bad_pose_is_an_input_error_and_changes_nothing(sup, pose) -> None:
    before = {k: v.copy() for k, v in sup.objects.items()}
    fixture = sup.constraint
    sup.step(0.0, [0.6, 0.1, 0.2], 0, intent="pot")  # a state whose fixture sits on pot
    fixture = sup.constraint
    with pytest.raises(InputError):
        sup.update_poses({"lid": [0.6, 0.0, 0.0], "pot": pose})  # lid first: must not move either
    assert all(np.array_equal(sup.objects[k], before[k]) for k in before)
    assert sup.constraint is fixture or np.array_equal(sup.constraint.goal, fixture.goal)
    with pytest.raises(InputError):
        sup.step(0.01, [0.6, 0.1, 0.2], 0, poses={"lid": [0.6, 0.0, 0.0], "pot": pose})
    assert all(np.array_equal(sup.objects[k], before[k]) for k in before)


def test_poses_that_are_not_a_mapping_or_name_no_node_are_input_errors(sup) -> None:
    for poses in ([("lid", [0.6, 0, 0])], "lid", {3: [0.6, 0, 0]}, {"ghost": [0.6, 0, 0]}):
        with pytest.raises(InputError):
            sup.step(0.0, [0.6, 0.1, 0.2], 0, poses=poses)


def test_a_good_pose_after_a_bad_one_still_applies(sup) -> None:
    with pytest.raises(InputError):
        sup.update_poses({"lid": ZERO})
    sup.update_poses({"lid": [0.6, 0.0, 0.0]})
    assert np.allclose(sup.objects["lid"], [0.6, 0.0, 0.0])


# -- q0 beyond a joint limit: motion back towards the range is allowed ----------------------

def test_a_q0_beyond_a_limit_moves_back_into_the_range(kitchen) -> None:
    q0 = PointIK.q_neutral.copy()
    q0[4] = 5.0 + 0.5  # 0.5 rad beyond the upper limit: 25 ticks of vmax·dt
    sup = Supervisor(kitchen, ik=PointIK(), q0=q0)
    qs = [sup.step(0.01 * k, [0.6, 0.1, 0.2], 0).q[4] for k in range(40)]
    assert sup.holds == 0, "before: every command was held outside the limit for ever"
    assert all(b <= a + 1e-12 for a, b in itertools.pairwise(qs)), "never further out"
    assert qs[-1] <= 5.0


def test_a_command_further_beyond_the_limit_is_still_refused(kitchen) -> None:
    class Outward(PointIK):
        def step(self, q, *a, **k):
            q = np.array(q, dtype=float)
            q[4] += 0.001
            return q

    q0 = PointIK.q_neutral.copy()
    q0[4] = 5.5
    sup = Supervisor(kitchen, ik=Outward(), q0=q0)
    r = sup.step(0.0, [0.6, 0.1, 0.2], 0)
    assert r.q[4] == 5.5 and sup.holds == 1


@pytest.mark.parametrize("q0", [[0.0] * 6, [math.nan] * 7, ["a"] * 7, [1e9] * 7], ids=repr)
def test_a_bad_q0_is_an_input_error(kitchen, q0) -> None:
    with pytest.raises(InputError):
        Supervisor(kitchen, ik=PointIK(), q0=q0)


# -- compiled specs given to simulate --------------------------------------------------------

SPECS = sorted(p.name for p in (HERE / "specs").iterdir())


@pytest.mark.parametrize("name", SPECS)
def test_simulate_refuses_a_hostile_spec_with_its_file_name(name, tmp_path, capsys, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)  # side_effect.py would touch PWNED here if it ran
    spec = HERE / "specs" / name
    log = tmp_path / "log.csv"
    code, _out, err = run(["simulate", str(spec), "--operator", str(Path(afford.__file__).parents[1] / OPERATOR),
                          "-o", str(log)], capsys)
    assert code == 2, err
    assert err.startswith(f"{spec}:"), err
    assert "Traceback" not in err and len(err) < 600
    assert not log.exists() and not (tmp_path / "PWNED").exists()


def test_a_nan_object_position_is_refused_before_any_tick(kitchen) -> None:
    bad = json.loads(json.dumps(kitchen))
    bad["objects"][1]["position"] = [math.nan, 0.0, 0.0]
    with pytest.raises(DataError, match=r"objects\[1\]\.position\[0\]"):
        Supervisor(bad, ik=PointIK())


def test_the_generated_module_is_still_read(tmp_path, capsys) -> None:
    code, out, err = run(["simulate", "generated/kitchen/supervisor.py", "--operator", OPERATOR,
                          "-o", str(tmp_path / "log.csv")], capsys)
    assert code == 0, err
    assert "ACTION(lid)" in out


def test_every_shipped_scene_passes_the_spec_check() -> None:
    from afford.spec.supervisor_spec import parse_spec

    for p in sorted(Path("generated").glob("*/supervisor.json")):
        parse_spec(json.loads(p.read_text(encoding="utf-8")), str(p))
    for p in sorted(Path("scenes").glob("*.yaml")):
        scene = afford.load_scene(str(p))
        parse_spec(afford.compile_supervisor(afford.build_graph(scene), scene).to_dict(), str(p))


# -- recordings ------------------------------------------------------------------------------

@pytest.mark.parametrize("name, line", [("gap_1e4.csv", 3), ("gap_1e7.csv", 3), ("long_2h.csv", 15)])
def test_a_recording_of_absurd_span_is_refused_at_its_row(name, line, tmp_path, capsys) -> None:
    rec = HERE / "recordings" / name
    code, _out, err = run(["simulate", KITCHEN_JSON, "--operator", str(rec), "-o", str(tmp_path / "log.csv")], capsys)
    assert code == 2, err
    assert err.startswith(f"{rec}:{line}:1: "), err
    assert not (tmp_path / "log.csv").exists()


def test_max_duration_raises_the_bound(tmp_path, capsys) -> None:
    rec = tmp_path / "r.csv"
    rec.write_text("t,x,y,z,gripper\n0,0.65,0.2,0.15,0\n5,0.65,0.2,0.15,0\n", encoding="utf-8")
    code, _, err = run(["simulate", KITCHEN_JSON, "--operator", str(rec), "--max-duration", "2",
                        "-o", str(tmp_path / "log.csv")], capsys)
    assert code == 2 and "at most 2 s are replayed" in err and "--max-duration" in err


@pytest.mark.parametrize("name, bad_lines", [("hand_1e155.csv", [3, 4]), ("time_1e300_row.csv", [3])])
def test_absurd_rows_are_bad_rows_and_the_log_is_whole(name, bad_lines, tmp_path, capsys) -> None:
    rec = HERE / "recordings" / name
    log = tmp_path / "log.csv"
    code, _out, err = run(["simulate", KITCHEN_JSON, "--operator", str(rec), "-o", str(log)], capsys)
    assert code == 0, err
    assert [int(s.split(":")[1]) for s in err.splitlines() if "skipped" in s] == bad_lines
    rows = log.read_text(encoding="utf-8").splitlines()
    assert len(rows) > 1 and all("nan" not in r and "inf" not in r for r in rows)


def test_a_failed_replay_leaves_the_earlier_log_as_it_was(kitchen, tmp_path) -> None:
    from afford.sim.operator_csv import read_operator
    from afford.sim.replay import simulate

    class Failing(PointIK):
        calls = 0

        def step(self, *a, **k):
            Failing.calls += 1
            if Failing.calls > 50:
                raise RuntimeError("the IK fell over")
            return super().step(*a, **k)

    log = tmp_path / "log.csv"
    log.write_text("the earlier log\n", encoding="utf-8")
    with pytest.raises(RuntimeError):
        simulate(kitchen, read_operator(OPERATOR), log=log, ik=Failing())
    assert log.read_text(encoding="utf-8") == "the earlier log\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["log.csv"], "no partial file left behind"
    simulate(kitchen, read_operator(OPERATOR), log=log, ik=PointIK())
    assert log.read_text(encoding="utf-8").startswith("t,state,")


# -- -o naming an input ----------------------------------------------------------------------

def _copy(src: str, dst: Path) -> Path:
    dst.write_bytes(Path(src).read_bytes())
    return dst


@pytest.mark.parametrize("which", ["scene", "recording", "recording-via-symlink", "model"])
def test_simulate_refuses_to_write_its_log_over_an_input(which, tmp_path, capsys) -> None:
    scene = _copy(KITCHEN_JSON, tmp_path / "supervisor.json")
    rec = _copy(OPERATOR, tmp_path / "rec.csv")
    model = _copy("afford/data/intent_default.json", tmp_path / "model.json")
    args = ["simulate", str(scene), "--operator", str(rec)]
    out = {"scene": scene, "recording": rec, "model": model}.get(which)
    if which == "recording-via-symlink":
        out = tmp_path / "link.csv"
        out.symlink_to(rec)
    if which == "model":
        args += ["--intent", str(model)]
    before = {p: p.read_bytes() for p in (scene, rec, model)}
    code, _, err = run(args + ["-o", str(out)], capsys)
    assert code == 2 and "names the" in err, err
    assert all(p.read_bytes() == b for p, b in before.items())


def test_intent_commands_refuse_outputs_over_their_inputs(tmp_path, capsys) -> None:
    from afford.intent.dataset import Trial, write_dataset

    ds = tmp_path / "ds"
    trial = Trial("a", ("a", "b"), np.array([[0.5, 0.1, 0.0], [0.6, -0.1, 0.0]]),
                  np.array([0.0, 0.1]), np.array([[0.5, 0.0, 0.2], [0.5, 0.05, 0.15]]))
    write_dataset(ds, [trial])
    model = _copy("afford/data/intent_default.json", tmp_path / "model.json")
    first = ds / "trial_00000.json"
    before = first.read_bytes(), model.read_bytes()
    for args in (["intent", "train", str(ds), "-o", str(first)],
                 ["intent", "eval", str(model), str(ds), "--plot", str(model)],
                 ["intent", "eval", str(model), str(ds), "--confusion", str(first)],
                 ["intent", "plot", str(ds), str(model), "-o", str(model)]):
        code, _, err = run(args, capsys)
        assert code == 2 and ("names the" in err or "lies inside" in err), (args, err)
    assert (first.read_bytes(), model.read_bytes()) == before


def test_experiment_refuses_to_write_into_the_scene_folder(capsys) -> None:
    code, _, err = run(["experiment", "--quick", "-o", "scenes"], capsys)
    assert code == 2 and "scene" in err, err


# -- intent models and datasets ---------------------------------------------------------------

MODELS = sorted(p.name for p in (HERE / "models").iterdir())
DATASETS = sorted(p.name for p in (HERE / "datasets").iterdir())


@pytest.mark.parametrize("name", MODELS)
def test_a_hostile_model_file_is_a_data_error(name, tmp_path, capsys) -> None:
    from afford.intent.models import load_model

    path = HERE / "models" / name
    with pytest.raises(DataError) as e:
        load_model(path)
    assert str(e.value).startswith(str(path)) and len(str(e.value)) < 400
    code, _, err = run(["simulate", KITCHEN_JSON, "--operator", OPERATOR, "--intent", str(path),
                        "-o", str(tmp_path / "log.csv")], capsys)
    assert code == 2 and "Traceback" not in err, err


@pytest.mark.parametrize("name", DATASETS)
def test_a_hostile_dataset_is_a_data_error(name, capsys) -> None:
    folder = HERE / "datasets" / name
    code, _, err = run(["intent", "eval", "default", str(folder)], capsys)
    assert code == 2 and err.startswith(f"{folder}/trial_00000.json"), err


def test_a_paper_model_on_one_object_is_refused_not_written(tmp_path, capsys) -> None:
    from afford.intent.dataset import Trial, write_dataset

    t = np.linspace(0.0, 2.0, 61)
    x = np.column_stack([0.5 + 0.1 * t, 0.0 * t, 0.3 - 0.1 * t])
    write_dataset(tmp_path / "ds", [Trial("a", ("a",), np.array([[0.7, 0.0, 0.1]]), t, x)] * 4)
    out = tmp_path / "paper.json"
    code, _, err = run(["intent", "train", str(tmp_path / "ds"), "--model", "paper", "-o", str(out)], capsys)
    assert code == 2 and "at least 2 objects" in err, err
    assert not out.exists()


@pytest.mark.parametrize("dt", [0.0, -0.01, math.nan, math.inf, "0.01", 1e9])
def test_a_bad_control_period_is_an_input_error(kitchen, dt) -> None:
    with pytest.raises(InputError):
        Supervisor(kitchen, ik=PointIK(), dt=dt)


def test_a_log_to_dev_null_or_through_a_symlink_writes_through(kitchen, tmp_path) -> None:
    from afford.sim.operator_csv import read_operator
    from afford.sim.replay import simulate

    rec = read_operator(OPERATOR)
    simulate(kitchen, rec, log="/dev/null", ik=PointIK())
    assert Path("/dev/null").is_char_device(), "the device must not be replaced by a file"
    target = tmp_path / "real.csv"
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    simulate(kitchen, rec, log=link, ik=PointIK())
    assert link.is_symlink() and target.read_text(encoding="utf-8").startswith("t,state,")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.csv", "real.csv"]
