"""End to end as a user would: `afford operator` writes a recording, `afford simulate` replays
it on the real Baxter IK, and the states entered, the object states and the events are checked."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from afford.cli import cli
from afford.cli.common import run_guarded


def afford_cli(args: list[str], capsys) -> tuple[int, str, str]:
    code = run_guarded(cli, args)
    out = capsys.readouterr()
    return code, out.out, out.err


def states_entered(summary: str) -> list[str]:
    lines = summary.split("states entered:\n", 1)[1].splitlines()
    out = []
    for line in lines:
        if not line.startswith("  ") or " s  " not in line:
            break
        out.append(line.split(" s  ", 1)[1])
    return out


def operator_then_simulate(scene: str, task: str, tmp_path: Path, capsys, *extra: str):
    rec, log, events = tmp_path / "op.csv", tmp_path / "log.csv", tmp_path / "events.jsonl"
    code, out, err = afford_cli(["operator", scene, "--task", task, "-o", str(rec)], capsys)
    assert code == 0, err
    code, out, err = afford_cli(["simulate", scene, "--operator", str(rec), "-o", str(log),
                                 "--events", str(events), *extra], capsys)
    assert code == 0, err
    return out, [json.loads(line) for line in events.read_text().splitlines()]


def test_key_and_lock_cycle_unlock_then_lock_again(tmp_path: Path, capsys) -> None:
    out, events = operator_then_simulate(
        "scenes/workshop.afford", "grasp key; unlock lock; grasp key; lock lock; release", tmp_path, capsys)
    assert states_entered(out) == [
        "FREE_MOTION", "ACTION(key)", "FREE_MOTION(key)", "INTERACTION(key, lock.closed)", "FREE_MOTION(key)",
        "FREE_MOTION", "ACTION(key)", "FREE_MOTION(key)", "INTERACTION(key, lock.open)", "FREE_MOTION(key)",
        "FREE_MOTION"]
    changes = [(e["object"], e["state"], e["reason"]) for e in events if e["trigger"] == "state"]
    assert changes == [("lock", "open", "unlock done"), ("lock", "closed", "lock done")]
    assert "object states: lock closed at the end" in out
    assert "events: intend 4, grasp 2, done 2, release 2" in out
    assert all(e["applied"] for e in events)


def test_drawer_pulled_open_cup_put_in_pushed_shut(tmp_path: Path, capsys) -> None:
    out, events = operator_then_simulate(
        "scenes/drawer.yaml", "pull drawer; grasp cup; put_in drawer; push drawer", tmp_path, capsys)
    entered = states_entered(out)
    assert "FREE_MOTION(drawer.closed)" not in entered and "FREE_MOTION(drawer.open)" not in entered
    pull, put_in, push = (entered.index(s) for s in
                          ("ACTION(drawer.closed)", "INTERACTION(cup, drawer.open)", "ACTION(drawer.open)"))
    assert pull < put_in < push and entered[pull + 1] == "FREE_MOTION" and entered[push + 1] == "FREE_MOTION"
    changes = [(e["object"], e["state"]) for e in events if e["trigger"] == "state"]
    assert changes == [("drawer", "open"), ("drawer", "closed")]
    dones = [e for e in events if e["trigger"] == "done"]
    assert [d["state"] for d in dones] == ["ACTION(drawer.closed)", "INTERACTION(cup, drawer.open)",
                                          "ACTION(drawer.open)"]


def test_button_pressed_twice_carries_nothing(tmp_path: Path, capsys) -> None:
    out, events = operator_then_simulate("scenes/button.afford", "press button; press button", tmp_path, capsys)
    assert states_entered(out) == ["FREE_MOTION", "ACTION(button)", "FREE_MOTION", "ACTION(button)", "FREE_MOTION"]
    assert [e["reason"] for e in events if e["trigger"] == "done"] == ["complete", "complete"]


def test_an_observed_state_given_to_simulate_changes_what_is_offered(tmp_path: Path, capsys) -> None:
    states = tmp_path / "states.csv"
    states.write_text("t,object,state\n0,lock,open\n")
    out, events = operator_then_simulate("scenes/workshop.afford", "grasp key; unlock lock", tmp_path, capsys,
                                         "--states", str(states))
    entered = states_entered(out)
    assert "INTERACTION(key, lock.closed)" not in entered  # the lock was seen open: no unlocking
    first = events[0]
    assert first.pop("t") <= 0.02  # at the first tick
    assert first == {"trigger": "state", "object": "lock", "state": "open", "reason": "observed", "applied": True}


def test_operator_errors_say_what_is_possible(tmp_path: Path, capsys) -> None:
    code, _, err = afford_cli(["operator", "scenes/drawer.yaml", "--task", "push drawer", "-o",
                               str(tmp_path / "x.csv")], capsys)
    assert code == 2 and "step 1 'push drawer' is not possible from FREE_MOTION (the initial state; " \
                         "drawer is closed, not open)" in err
    assert "Steps possible here: grasp cup, pull drawer." in err and "Traceback" not in err
    code, _, err = afford_cli(["operator", "scenes/drawer.yaml", "--task", "grasp cup; pull drawer", "-o",
                               str(tmp_path / "x.csv")], capsys)
    assert code == 2 and "step 2 'pull drawer' is not possible from FREE_MOTION(cup) (entered at " in err
    assert "from ACTION(cup): cup was grasped" in err and "Steps possible here: release." in err
    code, _, err = afford_cli(["operator", "scenes/kitchen.yaml", "--task", "grasp pan", "-o",
                               str(tmp_path / "x.csv")], capsys)
    assert code == 2 and "no object 'pan' in scene kitchen; name one of lid, pot, scoop" in err


@pytest.mark.parametrize("skeleton", [False, True])
def test_kitchen_task_replays_like_the_paper(tmp_path: Path, capsys, skeleton: bool) -> None:
    rec, log = tmp_path / "op.csv", tmp_path / "log.csv"
    args = ["operator", "scenes/kitchen.yaml", "--task", "grasp lid; cover pot; release", "-o", str(rec)]
    code, _, err = afford_cli(args + (["--skeleton"] if skeleton else []), capsys)
    assert code == 0, err
    code, out, err = afford_cli(["simulate", "scenes/kitchen.yaml", "--skeleton" if skeleton else "--operator",
                                 str(rec), "-o", str(log)], capsys)
    assert code == 0, err
    assert states_entered(out) == ["FREE_MOTION", "ACTION(lid)", "FREE_MOTION(lid)", "INTERACTION(lid, pot)",
                                   "FREE_MOTION(lid)", "FREE_MOTION"]


def test_a_step_refused_in_a_contact_action_names_its_cause_and_its_real_ways_out() -> None:
    import afford
    from afford.runtime import Event
    from afford.sim.task_operator import _fixture, parse_task

    sup = afford.Supervisor.from_scene("scenes/drawer.yaml")
    sup.step(0.0, [0.6, 0.1, 0.2], 0.0)
    assert sup.fire(Event("intend", "drawer.closed"), 0.5).applied  # the hand came to rest at the handle
    with pytest.raises(afford.InputError) as err:
        _fixture(sup, parse_task("pull drawer; grasp cup")[1])
    text = str(err.value)
    assert "step 2 'grasp cup' is not possible from ACTION(drawer.closed) (entered at 0.50 s from FREE_MOTION: " \
           "the hand stayed in the approach of pull drawer" in text
    assert "Steps possible here: pull drawer." in text and "release" not in text  # no gripper to open here
    assert "done -> FREE_MOTION (the end effector staying within" in text and "leave -> FREE_MOTION" in text
