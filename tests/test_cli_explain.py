"""`afford explain LOG --at T` as a user calls it: on simulate and session logs of the
kitchen and of scenes with stateful objects, against the library's Supervisor.explain()."""

from __future__ import annotations

from pathlib import Path

import pytest

from afford.runtime.supervisor import Supervisor
from afford.viewer.log_track import read_log
from tests.cli_in_process import afford

KITCHEN = "scenes/kitchen.yaml"
OPERATOR = "scenes/recordings/kitchen_operator.csv"


@pytest.fixture(scope="module")
def kitchen_log(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    log = tmp_path_factory.mktemp("explain") / "log.csv"
    r = afford("simulate", KITCHEN, "--operator", OPERATOR, "-o", str(log))
    assert r.returncode == 0, r.stderr
    return log, r.stdout


def library_waits(log: Path, t: float) -> list[str]:
    """The log's inputs fed by hand to a kitchen Supervisor up to t, then its explain()."""
    track = read_log(log)
    sup = Supervisor(KITCHEN)
    for k in range(track.index_at(t) + 1):
        sup.step(float(track.t[k]), track.ref[k], float(track.gripper[k]))
    return [str(w) for w in sup.explain()]


def mid_span(log: Path, state: str) -> float:
    """The middle of the first stretch of rows the log spends in `state`."""
    track = read_log(log)
    rows = [k for k, s in enumerate(track.state) if s == state]
    assert rows, f"the kitchen recording never enters {state}"
    end = next((k for k in range(rows[0], len(track)) if track.state[k] != state), len(track))
    return float(track.t[(rows[0] + end) // 2])


def test_while_the_kitchen_waits_for_the_grasp_explain_names_state_and_wait(kitchen_log) -> None:
    log, _ = kitchen_log
    t = mid_span(log, "ACTION(lid)")
    r = afford("explain", str(log), "--scene", KITCHEN, "--at", f"{t:.3f}")
    assert r.returncode == 0, r.stderr
    assert "the supervisor is in ACTION(lid)" in r.stdout
    assert "the replay agrees with the log" in r.stdout and "NOTE" not in r.stdout
    waits = library_waits(log, t)
    assert any(w.startswith("grasp [lid] -> FREE_MOTION(lid): the gripper closing within") for w in waits)
    lines = r.stdout.splitlines()
    assert lines[-len(waits):] == [f"  {w}" for w in waits]


def test_at_the_end_explain_says_what_simulate_said_it_waited_for(kitchen_log) -> None:
    log, summary = kitchen_log
    said = summary.split("waiting for:\n", 1)[1].split("\nevents:", 1)[0].splitlines()
    end = read_log(log).t[-1]
    r = afford("explain", str(log), "--scene", KITCHEN, "--at", str(end))
    assert r.returncode == 0, r.stderr
    assert "the supervisor is in FREE_MOTION " in r.stdout
    assert r.stdout.splitlines()[-len(said):] == said


def test_a_log_whose_states_were_changed_is_said_to_differ_from_the_replay(kitchen_log, tmp_path: Path) -> None:
    log, _ = kitchen_log
    t = mid_span(log, "ACTION(lid)")
    lines = log.read_text().splitlines()
    k = 1 + read_log(log).index_at(t)  # the header is line 0
    lines[k] = lines[k].replace("ACTION(lid)", "FREE_MOTION", 1)
    edited = tmp_path / "edited.csv"
    edited.write_text("\n".join(lines) + "\n")
    r = afford("explain", str(edited), "--scene", KITCHEN, "--at", f"{t:.3f}")
    assert r.returncode == 0, r.stderr
    assert f"NOTE: the replay differs from the log: from {t:.2f} s it is in ACTION(lid) where the log " \
           "says FREE_MOTION" in r.stdout


def test_refusals_exit_2_with_what_is_wrong(kitchen_log, tmp_path: Path) -> None:
    log, _ = kitchen_log
    garbled = tmp_path / "garbled.csv"
    garbled.write_bytes(b"\xff\xfe\x00garbage\n")
    cases = [
        ((str(log), "--scene", KITCHEN, "--at", "99"), "--at 99 is outside the log, which runs from 0.00 s to"),
        ((str(log), "--scene", KITCHEN, "--at", "nan"), "--at nan is outside the log"),
        ((str(log), "--scene", KITCHEN, "--at", "-0.5"), "--at -0.5 is outside the log"),
        ((str(tmp_path / "none.csv"), "--scene", KITCHEN, "--at", "1"), "cannot read the log"),
        ((str(garbled), "--scene", KITCHEN, "--at", "1"), "not a UTF-8 text file"),
        ((KITCHEN, "--scene", KITCHEN, "--at", "1"), "missing column(s) t, state"),
        ((str(log), "--scene", "scenes/drawer.yaml", "--at", "1"),
         "are not in scenes/drawer.yaml; give --scene the scene the log was made with"),
        ((str(log), "--at", "1"), "Missing option '--scene'"),
    ]
    for args, said in cases:
        r = afford("explain", *args)
        assert r.returncode == 2, (args, r.stdout, r.stderr)
        assert said in r.stderr and "Traceback" not in r.stderr, (args, r.stderr)


@pytest.mark.parametrize("states", [None, "0,lock,open"])
def test_object_states_of_a_workshop_log_replay_to_the_logged_states(tmp_path: Path, states: str | None) -> None:
    from afford.sim.log_moment import rebuild

    rec, log = tmp_path / "op.csv", tmp_path / "log.csv"
    task = "grasp key; unlock lock; grasp key; lock lock; release" if states is None else "grasp key; unlock lock"
    assert afford("operator", "scenes/workshop.afford", "--task", task, "-o", str(rec)).returncode == 0
    extra: list[str] = []
    if states is not None:
        (tmp_path / "states.csv").write_text(f"t,object,state\n{states}\n")
        extra = ["--states", str(tmp_path / "states.csv")]
    assert afford("simulate", "scenes/workshop.afford", "--operator", str(rec), "-o", str(log), *extra).returncode == 0
    track = read_log(log)
    assert track.world is not None
    sup = Supervisor("scenes/workshop.afford", dt=0.01)
    moment = rebuild(sup, track, float(track.t[-1]), "scenes/workshop.afford")
    assert moment.first_difference is None
    assert dict(sup.object_states) == track.world[-1]
    r = afford("explain", str(log), "--scene", "scenes/workshop.afford", "--at", str(track.t[-1]))
    assert r.returncode == 0 and "the replay agrees with the log" in r.stdout
    assert f"objects: lock {track.world[-1]['lock']}" in r.stdout


@pytest.mark.slow  # the session runs in real time: the recording's 11 s
def test_a_live_session_log_is_explained_like_the_simulate_log(tmp_path: Path) -> None:
    live = tmp_path / "live.csv"
    r = afford("run", KITCHEN, "--input", f"replay:{OPERATOR}", "--robot", "sim", "--dry-run", "-q", "-o", str(live))
    assert r.returncode == 0, r.stderr
    t = mid_span(live, "ACTION(lid)")
    r = afford("explain", str(live), "--scene", KITCHEN, "--at", f"{t:.3f}")
    assert r.returncode == 0, r.stderr
    assert "the supervisor is in ACTION(lid)" in r.stdout and "the replay agrees with the log" in r.stdout
    assert "grasp [lid] -> FREE_MOTION(lid): the gripper closing within" in r.stdout


def test_a_tracking_gap_in_the_log_is_replayed_as_a_gap(tmp_path: Path) -> None:
    rows = Path(OPERATOR).read_text().splitlines()
    holed = [rows[0]] + [r for r in rows[1:] if not 2.0 <= float(r.split(",")[0]) <= 2.6]
    rec, log = tmp_path / "holed.csv", tmp_path / "log.csv"
    rec.write_text("\n".join(holed) + "\n")
    assert afford("simulate", KITCHEN, "--operator", str(rec), "-o", str(log)).returncode == 0
    track = read_log(log)
    gaps = [k for k, ev in enumerate(track.events) if "gap" in ev]
    assert gaps, "the hole in the recording left no gap in the log"
    t = float(track.t[gaps[-1]])
    from afford.sim.log_moment import rebuild

    moment = rebuild(Supervisor(KITCHEN), track, t, KITCHEN)
    assert moment.first_difference is None
    assert moment.supervisor.holds == len(gaps)  # each gap row held the arm, as in the log
    end = afford("explain", str(log), "--scene", KITCHEN, "--at", str(track.t[-1]))
    assert end.returncode == 0 and "the replay agrees with the log" in end.stdout, end.stdout


def test_a_classifier_log_needs_its_intent_source_and_is_told_so(tmp_path: Path) -> None:
    log = tmp_path / "log.csv"
    assert afford("simulate", KITCHEN, "--operator", OPERATOR, "--intent", "classifier", "-q",
                  "-o", str(log)).returncode == 0
    t = mid_span(log, "ACTION(lid)")
    plain = afford("explain", str(log), "--scene", KITCHEN, "--at", f"{t:.3f}")
    assert plain.returncode == 0 and "NOTE: the replay differs from the log" in plain.stdout
    assert "give --intent classifier" in plain.stdout
    right = afford("explain", str(log), "--scene", KITCHEN, "--at", f"{t:.3f}", "--intent", "classifier")
    assert right.returncode == 0 and "the replay agrees with the log" in right.stdout, right.stdout


def test_a_physics_log_is_replayed_with_its_measured_poses(tmp_path: Path) -> None:
    log, scene = tmp_path / "log.csv", "scenes/kitchen_physics.yaml"
    r = afford("simulate", scene, "--operator", OPERATOR, "--physics", "-o", str(log))
    assert r.returncode == 0, r.stderr
    said = r.stdout.split("waiting for:\n", 1)[1].split("\nevents:", 1)[0].splitlines()
    end = afford("explain", str(log), "--scene", scene, "--at", str(read_log(log).t[-1]))
    assert end.returncode == 0 and "the replay agrees with the log" in end.stdout, end.stdout
    assert end.stdout.splitlines()[-len(said):] == said  # the distances from where the lid was measured
    lines = log.read_text().splitlines()
    qw = lines[0].split(",").index("obj.lid.qw")
    cells = lines[5].split(",")
    cells[qw] = cells[qw - 1] = cells[qw - 2] = cells[qw - 3] = "0"
    lines[5] = ",".join(cells)
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(lines) + "\n")
    r = afford("explain", str(bad), "--scene", scene, "--at", "1")
    assert r.returncode == 2 and f"{bad}:6:" in r.stderr and "has a zero quaternion" in r.stderr, r.stderr
