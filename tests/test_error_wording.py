"""Errors of files that cannot be read or written say what is wrong and what would be right,
FILE: first, through the CLI as a user runs it (exit 2, no traceback)."""

from __future__ import annotations

import errno
from pathlib import Path

import pytest
from cli_in_process import afford

from afford.errors import SceneError
from afford.scene.reader import load_scene
from afford.untrusted.file_failure import cannot_read, cannot_write

ROOT = Path(__file__).resolve().parent.parent
KITCHEN = ROOT / "scenes" / "kitchen.yaml"



def still_recording(folder: Path) -> Path:
    rec = folder / "still.csv"
    rec.write_text("t,x,y,z,gripper\n" + "".join(f"{k / 100:.2f},0.6,0.3,0.2,0\n" for k in range(5)))
    return rec


def test_a_missing_recording_says_to_give_an_existing_file(tmp_path: Path) -> None:
    res = afford("simulate", str(KITCHEN), "--operator", "missing.csv", "-o", "log.csv", cwd=tmp_path)
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
    assert ("missing.csv: cannot read (No such file or directory); give the path of an existing file"
            in res.stderr), res.stderr


def test_a_log_on_a_full_disk_says_the_disk_is_full(tmp_path: Path) -> None:
    if not Path("/dev/full").exists():
        pytest.skip("/dev/full (a device that is always full) is a Linux device")
    res = afford("simulate", str(KITCHEN), "--operator", str(still_recording(tmp_path)), "-o", "/dev/full", "-q",
                 cwd=tmp_path)
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
    assert "/dev/full: cannot write the log (No space left on device); the disk is full" in res.stderr, res.stderr


def test_a_log_under_a_file_says_the_path_holds_a_file(tmp_path: Path) -> None:
    (tmp_path / "plain").write_text("")
    res = afford("simulate", str(KITCHEN), "--operator", str(still_recording(tmp_path)), "-o", "plain/log.csv",
                 cwd=tmp_path)
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
    assert "plain/log.csv: cannot write the log (" in res.stderr
    assert "a part of the path is a file, not a folder; check the path" in res.stderr, res.stderr


def test_a_scene_that_is_a_folder_says_to_give_a_file_in_it(tmp_path: Path) -> None:
    (tmp_path / "d.yaml").mkdir()  # (the CLI's click.Path refuses a folder before afford reads it)
    with pytest.raises(SceneError) as info:
        load_scene(tmp_path / "d.yaml")
    assert str(info.value) == f"{tmp_path}/d.yaml: is a folder, not a scene file; give a .yaml, .yml or .afford file in it"


def test_a_missing_spec_says_what_simulate_takes(tmp_path: Path) -> None:
    res = afford("simulate", "s.json", "--operator", str(still_recording(tmp_path)), "-o", "log.csv", cwd=tmp_path)
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
    assert "s.json: no such file; give a scene file, a supervisor.json or a generated supervisor.py" in res.stderr


def test_a_picture_with_another_suffix_says_which_suffixes_work(tmp_path: Path) -> None:
    log = tmp_path / "log.csv"
    assert afford("simulate", str(KITCHEN), "--operator", str(still_recording(tmp_path)), "-o", str(log), "-q",
                  cwd=tmp_path).returncode == 0
    res = afford("plot", str(log), "-o", "log.jpg", cwd=tmp_path)
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
    assert "give a name ending in .png or .svg" in res.stderr, res.stderr


@pytest.mark.parametrize(("code", "fix"), [(errno.EACCES, "give a file you may read"),
                                           (errno.EISDIR, "it is a folder; give a file in it"),
                                           (errno.EIO, "give a readable file")])
def test_each_read_failure_names_a_fix(code: int, fix: str) -> None:
    message = cannot_read(OSError(code, "why"), "the log")
    assert message.startswith("cannot read the log (why); ") and fix in message


@pytest.mark.parametrize(("code", "fix"), [(errno.EROFS, "give a path on a writable one"),
                                           (errno.ENOSPC, "the disk is full"),
                                           (errno.EACCES, "give a path in a folder you can write to"),
                                           (errno.EIO, "give a path in a folder you can write to")])
def test_each_write_failure_names_a_fix(code: int, fix: str) -> None:
    message = cannot_write(OSError(code, "why"))
    assert message.startswith("cannot write (why); ") and fix in message


def test_a_recording_without_a_valid_row_says_what_a_row_is(tmp_path: Path) -> None:
    (tmp_path / "r.csv").write_text("t,x,y,z,gripper\n0,a,0,0,0\n")
    res = afford("simulate", str(KITCHEN), "--operator", "r.csv", "-o", "log.csv", cwd=tmp_path)
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
    assert "r.csv: no valid row (1 bad); give at least one row of t,x,y,z,gripper under the header" in res.stderr


def test_observed_states_out_of_order_say_to_sort_them(tmp_path: Path) -> None:
    (tmp_path / "s.csv").write_text("t,object,state\n1.0,lock,open\n0.5,lock,closed\n")
    res = afford("simulate", str(ROOT / "scenes" / "locks.yaml"), "--operator", str(still_recording(tmp_path)),
                 "--states", "s.csv", "-o", "log.csv", cwd=tmp_path)
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
    assert "s.csv:3:1: t = 0.5 is before the previous row's 1.0; sort the rows by time" in res.stderr, res.stderr


def test_an_observed_pose_of_an_unknown_node_names_the_scenes_nodes() -> None:
    from afford.errors import InputError
    from afford.runtime.sample_check import checked_poses

    with pytest.raises(InputError, match=r"unknown object node 'cup' in the observed poses; the scene's nodes are "
                                         r"lid, pot"):
        checked_poses({"cup": [0, 0, 0]}, {"pot": None, "lid": None})
