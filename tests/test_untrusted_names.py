"""A file name with terminal control characters is printed escaped, never raw (afford.untrusted.
shown_name): ESC, CR, a newline and a byte that is not UTF-8, through the CLI as a user runs it."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from afford.untrusted.shown_name import shown, terminal_safe

ROOT = Path(__file__).resolve().parent.parent
KITCHEN = ROOT / "scenes" / "kitchen.yaml"
HOSTILE = b"bad\x1b[31m\x1b]0;owned\x07\r\nfake\xff"  # colour, a window title, CR, a newline, not UTF-8
ESCAPED = rb"bad\x1b[31m\x1b]0;owned\x07\r\nfake\xff"


def afford(*args: bytes, cwd: Path) -> subprocess.CompletedProcess[bytes]:
    env = {**os.environ, "PYTHONIOENCODING": "utf-8"}
    return subprocess.run([sys.executable.encode(), b"-m", b"afford", *args], cwd=cwd, capture_output=True,
                          timeout=300, env=env)


def assert_escaped(res: subprocess.CompletedProcess[bytes], stream: str) -> None:
    out = getattr(res, stream)
    assert b"Traceback" not in res.stderr, res.stderr
    assert ESCAPED in out, out
    for raw in (b"\x1b", b"\r", b"\x07", b"\xff"):
        assert raw not in res.stdout + res.stderr, (raw, res.stdout, res.stderr)


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    if sys.platform == "darwin":
        pytest.skip("macOS file systems refuse names that are not UTF-8")
    return tmp_path


def test_an_invalid_scene_with_a_hostile_name_is_reported_escaped(folder: Path) -> None:
    (folder / os.fsdecode(HOSTILE + b".yaml")).write_text("afford: 2\n")
    res = afford(b"check", HOSTILE + b".yaml", cwd=folder)
    assert res.returncode == 2
    assert_escaped(res, "stderr")
    assert ESCAPED + b".yaml:1:" in res.stderr


def test_a_valid_scene_with_a_hostile_name_prints_its_progress_escaped(folder: Path) -> None:
    shutil.copy(KITCHEN, folder / os.fsdecode(HOSTILE + b".yaml"))
    res = afford(b"check", HOSTILE + b".yaml", cwd=folder)
    assert res.returncode == 0, res.stderr
    assert_escaped(res, "stdout")
    res = afford(b"compile", HOSTILE + b".yaml", b"-o", HOSTILE + b"-out", cwd=folder)
    assert res.returncode == 0, res.stderr
    assert_escaped(res, "stdout")


def test_a_missing_recording_with_a_hostile_name_is_reported_escaped(folder: Path) -> None:
    res = afford(b"simulate", str(KITCHEN).encode(), b"--operator", HOSTILE + b".csv", b"-o", b"log.csv", cwd=folder)
    assert res.returncode == 2
    assert_escaped(res, "stderr")
    assert ESCAPED + b".csv: cannot read (No such file or directory)" in res.stderr


def test_shown_leaves_plain_names_alone_and_escapes_the_rest() -> None:
    assert shown("scenes/kitchen.yaml") == "scenes/kitchen.yaml"
    assert shown("caf\u00e9 plan.yaml") == "caf\u00e9 plan.yaml"
    assert shown(os.fsdecode(HOSTILE)) == ESCAPED.decode()
    assert shown(HOSTILE) == ESCAPED.decode()
    assert shown("a\u202eb") == "a\\u202eb"  # a bidirectional override reorders what follows
    assert terminal_safe("x\x1b[2J\ny") == "x\\x1b[2J\ny"


def test_simulate_names_a_hostile_recording_and_log_escaped_in_its_summary(folder: Path) -> None:
    rec = HOSTILE + b".csv"
    (folder / os.fsdecode(rec)).write_text("t,x,y,z,gripper\n" + "".join(f"{k / 100:.2f},0.6,0.3,0.2,0\n"
                                                                         for k in range(5)))
    res = afford(b"simulate", str(KITCHEN).encode(), b"--operator", rec, b"-o", HOSTILE + b"-log.csv", cwd=folder)
    assert res.returncode == 0, res.stderr
    assert_escaped(res, "stdout")
    assert b"from " + ESCAPED + b".csv" in res.stdout and b"log: " + ESCAPED + b"-log.csv" in res.stdout
