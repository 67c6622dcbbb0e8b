"""`afford simulate`: recordings in, the replay on the Baxter IK, the log, the CLI."""

import csv
import io
import math
from pathlib import Path

import numpy as np
import pytest

from afford.cli import cli
from afford.cli.common import run_guarded
from afford.errors import DataError
from afford.sim.operator_csv import Recording, read_operator, read_skeleton, resample
from afford.sim.replay import simulate
from afford.sim.replay_log import log_columns

OPERATOR = "scenes/recordings/kitchen_operator.csv"
SKELETON = "scenes/recordings/kitchen_skeleton.csv"
KITCHEN = "scenes/kitchen.yaml"
TASK = ["FREE_MOTION", "ACTION(lid)", "FREE_MOTION(lid)", "INTERACTION(lid, pot)",
        "FREE_MOTION(lid)", "FREE_MOTION"]


def write(tmp_path, text, name="rec.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_bad_rows_are_reported_by_line_and_skipped(tmp_path):
    p = write(tmp_path, "t,x,y,z,gripper\n0,0.6,0.2,0.1,0\n0.1,0.6,nan,0.1,0\n0.05,0.6,0.2,0.1,0\n"
                        "0.03,0.6,0.2,0.1,0\n0.2,x,0.2,0.1,0\n0.3,0.6,0.2\n0.4,0.6,0.2,0.1,1.5\n"
                        "0.5,0.6,0.2,0.1,1\n")
    rec = read_operator(p)
    assert list(rec.lines) == [2, 4, 9]
    assert [line for line, _ in rec.bad] == [3, 5, 6, 7, 8]
    assert "not finite" in rec.bad[0][1] and "not after" in rec.bad[1][1]
    assert np.all(np.diff(rec.t) > 0)


@pytest.mark.parametrize("text, where", [
    ("", "empty"), ("t,x,y,gripper\n0,0,0,0\n", "rec.csv:1:1: header lacks column(s) z"),
    ("t,x,y,z,gripper\n0,a,0,0,0\n", "no valid row (1 bad)"),
])
def test_unusable_files_are_data_errors(tmp_path, text, where):
    with pytest.raises(DataError, match=".*".join(map(__import__("re").escape, where.split("(")))):
        read_operator(write(tmp_path, text))


def test_resample_interpolates_positions_holds_the_gripper_and_finds_gaps():
    rec = Recording(np.array([0.0, 0.03, 0.06, 0.5, 0.53]),
                    np.array([[0, 0, 0], [0.03, 0, 0], [0.06, 0, 0], [0.5, 0, 0], [0.53, 0, 0.0]]),
                    np.array([0.0, 1.0, 1.0, 0.0, 0.0]), np.arange(5))
    s = resample(rec, dt=0.01, max_gap=0.1)
    assert np.allclose(s.x[:6, 0], s.t[:6])  # linear: x = t here
    assert list(s.gripper[:5]) == [0, 0, 0, 1, 1]
    assert s.valid[:6].all() and not s.valid[7:50].any() and s.valid[-1]


def test_skeleton_gives_back_the_operator_hand():
    op, sk = read_operator(OPERATOR), read_skeleton(SKELETON, arm="left")
    assert not sk.bad and np.allclose(sk.t, op.t)
    assert np.abs(sk.x - op.x).max() < 1e-4  # 5-decimal rounding of the camera coordinates
    right = read_skeleton(SKELETON, arm="right")  # the other hand hangs at the side
    assert np.abs(right.x - op.x).max() > 0.1


@pytest.fixture(scope="module")
def kitchen_run(tmp_path_factory):
    log = tmp_path_factory.mktemp("sim") / "log.csv"
    return simulate(KITCHEN, read_operator(OPERATOR), log=log, keep_trace=True), log


def test_the_kitchen_replay_meets_its_targets(kitchen_run):
    result, _ = kitchen_run
    assert [s for _, s in result.entered] == TASK
    assert result.err_median <= 0.002 and result.err_p95 <= 0.020
    assert result.limit_violations == 0 and result.refused == 0 and result.holds == 0
    text = result.summary()
    assert "INTERACTION(lid, pot)" in text and "violations: 0" in text and "log:" in text


def test_the_log_is_complete_and_finite(kitchen_run):
    result, log = kitchen_run
    with open(log, newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == [*log_columns(7), "world"] and len(rows) == result.ticks
    assert {r["world"] for r in rows} == {""}  # the kitchen has no stateful object
    numeric = [c for c in log_columns(7) if c not in ("state", "intent", "event", "why", "probs")]
    assert all(math.isfinite(float(r[c])) for r in rows for c in numeric)
    assert {r["state"] for r in rows} == set(TASK)
    events = [r["event"] for r in rows if r["event"]]
    assert events == ["intend:lid", "grasp", "intend:pot", "done", "release"]
    assert all(float(r["qd_frac"]) <= 1.0 + 1e-6 for r in rows)


def test_the_fixture_pulls_the_gripper_onto_the_axis(kitchen_run):
    result, _ = kitchen_run
    tr = result.trace
    states = np.array(tr["states"])[tr["state"]]
    grasp = np.flatnonzero(states == "FREE_MOTION(lid)")[0] - 1  # the last tick in ACTION(lid)
    assert np.linalg.norm(tr["ee"][grasp, :2] - [0.70, -0.05]) < 0.003  # the operator missed by 1.8 cm
    assert np.linalg.norm(tr["ref"][grasp, :2] - [0.70, -0.05]) > 0.015


def test_without_fixtures_the_reference_passes_through(tmp_path):
    result = simulate(KITCHEN, read_operator(OPERATOR), fixtures=False, keep_trace=True)
    assert np.array_equal(result.trace["ref"], result.trace["cref"])
    assert result.limit_violations == 0


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


@pytest.mark.parametrize("terminal", [False, True])
def test_the_progress_bar_is_drawn_on_a_terminal_only(monkeypatch, terminal):
    err = _Terminal() if terminal else io.StringIO()
    monkeypatch.setattr("sys.stderr", err)
    simulate(KITCHEN, read_operator(OPERATOR), progress=True)
    if terminal:  # click's bar, ending full
        assert "simulating" in err.getvalue() and "100%" in err.getvalue() and "\r" in err.getvalue()
    else:  # a log or a pipe gets nothing at all
        assert err.getvalue() == ""


def test_a_gap_holds_the_robot(tmp_path):
    lines = Path(OPERATOR).read_text().splitlines()
    cut = "\n".join(lines[:60] + lines[75:]) + "\n"  # half a second missing
    result = simulate(KITCHEN, read_operator(write(tmp_path, cut)), keep_trace=True)
    assert result.gaps > 30 and result.limit_violations == 0
    tr = result.trace
    held = np.flatnonzero(np.all(np.diff(tr["q"], axis=0) == 0, axis=1))
    assert len(held) >= result.gaps - 1
    assert np.all(np.isfinite(tr["cref"])) and np.all(np.isfinite(tr["q"]))


def test_cli_replays_and_reports(tmp_path, capsys):
    log = tmp_path / "log.csv"
    bad = write(tmp_path, Path(SKELETON).read_text().replace("\n3.0000,", "\n3.0000,nan_", 1), "sk.csv")
    code = run_guarded(cli, ["simulate", KITCHEN, "--skeleton", str(bad), "-o", str(log)])
    out, err = capsys.readouterr()
    assert code == 0 and log.is_file()
    assert "sk.csv:" in err and "skipped" in err and "bad rows skipped: 1" in out
    assert "INTERACTION(lid, pot)" in out


@pytest.mark.parametrize("args", [
    ["--operator", "missing.csv"], ["--operator", OPERATOR, "--skeleton", SKELETON], [],
    ["--operator", OPERATOR, "--offset", "0", "0", "0"],
])
def test_cli_bad_input_exits_2_without_traceback(tmp_path, capsys, args):
    code = run_guarded(cli, ["simulate", KITCHEN, *args, "-o", str(tmp_path / "l.csv")])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err


def test_unreachable_references_never_break_a_limit():
    from afford.runtime import Supervisor

    sup = Supervisor(KITCHEN)
    ik, q = sup.ik, sup.q.copy()
    for k, hand in enumerate([[3.0, 3.0, 3.0]] * 40 + [[-1.0, 0.0, -2.0]] * 40 + [[0.7, -0.05, -0.01]] * 40):
        r = sup.step(k * 0.01, hand, 0)
        assert np.all(np.isfinite(r.q)) and np.all(r.q >= ik.lower - 1e-9) and np.all(r.q <= ik.upper + 1e-9)
        assert np.all(np.abs(r.q - q) <= ik.vmax * 0.01 * (1 + 1e-6) + 1e-9)
        q = r.q


def test_a_spreadsheet_bom_is_accepted(tmp_path):
    p = tmp_path / "bom.csv"
    p.write_bytes("\ufefft,x,y,z,gripper\n0,0.6,0.2,0.1,0\n".encode("utf-8"))
    assert len(read_operator(p)) == 1


def test_constraint_rows_in_the_qp_keep_the_same_task_and_limits():
    """use_rows=True: the state's fixture also enters the QP as linear rows on the gripper."""
    from afford.runtime.supervisor import Supervisor

    sup = Supervisor(KITCHEN, use_rows=True)
    step, with_rows = sup.ik.step, []

    def counting_step(q, p_target, R_target=None, dt=0.01, rows=None, axis=None):
        with_rows.append(rows is not None)
        return step(q, p_target, R_target=R_target, dt=dt, rows=rows, axis=axis)

    sup.ik.step = counting_step
    result = simulate(KITCHEN, read_operator(OPERATOR), supervisor=sup)
    assert sum(with_rows) > 100  # the fixture states did hand their rows to the QP
    assert [s for _, s in result.entered] == TASK
    assert result.limit_violations == 0 and result.holds == 0
    assert result.err_median <= 0.002 and result.err_p95 <= 0.020
    assert sup.ik.stats.fallbacks == 0
