"""Where results go: odd -o paths, inputs as outputs, umask, links, kills (issue 8, items 4 and 8)."""

from __future__ import annotations

import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import pytest
from cli_in_process import afford

from afford.compiler.emit import ARTEFACTS

ROOT = Path.cwd()
IS_ROOT = hasattr(os, "geteuid") and os.geteuid() == 0


def _afford(args: list[str], cwd: Path, umask: int | None = None) -> subprocess.CompletedProcess:
    return afford(*args, cwd=cwd, umask=umask)  # in process; the kills below need real ones


@pytest.fixture
def work(tmp_path: Path) -> Path:
    shutil.copy(ROOT / "scenes/kitchen.yaml", tmp_path / "k.yaml")
    shutil.copy(ROOT / "scenes/lab.yaml", tmp_path / "lab.yaml")
    (tmp_path / "dangling").symlink_to("nowhere")
    return tmp_path


def _unwritable(work: Path) -> Path:
    """A folder no one may write in: a mode 555 folder, or /proc for root (who ignores modes)."""
    if IS_ROOT:
        return Path("/proc")
    ro = work / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    return ro


BAD_OUTPUTS = {
    # command and -o -> what the message must say
    "compile-dangling": (["compile", "k.yaml", "-o", "dangling"], "dangling: is a symbolic link"),
    "compile-devnull": (["compile", "k.yaml", "-o", "/dev/null"], "/dev/null: exists and is not a folder"),
    "compile-empty": (["compile", "k.yaml", "-o", ""], "-o '': the output path is empty"),
    "compile-cwd": (["compile", "k.yaml", "-o", "."], ".: is the working folder"),
    "compile-scene": (["compile", "k.yaml", "-o", "k.yaml"], "k.yaml: exists and is not a folder"),
    "compile-full": (["compile", "k.yaml", "-o", "/dev/full"], "/dev/full: exists and is not a folder"),
    "compile-unwritable": (["compile", "k.yaml", "-o", "{ro}/out"], "{ro}/out: cannot write the output folder"),
    "fmt-dangling": (["fmt", "k.yaml", "-o", "dangling"], "dangling: is a symbolic link to a missing file"),
    "fmt-parent-file": (["fmt", "k.yaml", "-o", "k.yaml/x.yaml"], "k.yaml/x.yaml: cannot write (Not a directory); a part of the path is not a folder"),
    "fmt-unwritable-new-dir": (["fmt", "k.yaml", "-o", "{ro}/new/x.yaml"], "{ro}/new/x.yaml: cannot write"),
    "fmt-full": (["fmt", "k.yaml", "-o", "/dev/full"], "/dev/full: cannot write (No space left on device)"),
    "fmt-empty": (["fmt", "k.yaml", "-o", ""], "-o '': the output path is empty"),
    "fmt-scene": (["fmt", "k.yaml", "-o", "./k.yaml"], "./k.yaml: this is the input k.yaml"),
    "fmt-unwritable": (["fmt", "k.yaml", "-o", "{ro}/x.yaml"], "{ro}/x.yaml: cannot write"),
    "fmt-folder": (["fmt", "k.yaml", "-o", "."], ".: is a folder"),
    "viz-dangling": (["viz", "graph", "export", "k.yaml", "-f", "dot", "-o", "dangling"], "is a symbolic link to a missing file"),
    "viz-full": (["viz", "fsm", "export", "k.yaml", "-f", "dot", "-o", "/dev/full"], "No space left on device"),
    "viz-empty": (["viz", "fsm", "export", "k.yaml", "-f", "dot", "-o", ""], "-o '': the output path is empty"),
    "viz-scene": (["viz", "graph", "export", "k.yaml", "-f", "dot", "-o", "k.yaml"], "k.yaml: this is the input k.yaml"),
    "viz-unwritable": (["viz", "graph", "export", "k.yaml", "-o", "{ro}/g.dot"], "{ro}/g.dot: cannot write"),
}


@pytest.mark.parametrize("case", BAD_OUTPUTS.values(), ids=BAD_OUTPUTS.keys())
def test_a_bad_output_path_is_a_clear_error_and_writes_nothing(work: Path, case) -> None:
    args, message = case
    ro = str(_unwritable(work)) if any("{ro}" in a for a in args) else ""
    args = [a.replace("{ro}", ro) for a in args]
    before = sorted(os.listdir(work))
    scene_bytes = (work / "k.yaml").read_bytes()
    res = _afford(args, work)
    assert res.returncode == 2, (res.stdout, res.stderr)
    assert message.replace("{ro}", ro) in res.stderr and "Traceback" not in res.stderr, res.stderr
    assert sorted(os.listdir(work)) == before and (work / "k.yaml").read_bytes() == scene_bytes
    assert not os.path.lexists("nowhere") and not (work / "nowhere").exists()


@pytest.mark.parametrize("mask", [0o022, 0o027])
def test_outputs_get_the_mode_the_umask_gives(work: Path, mask: int) -> None:
    for args in (["compile", "k.yaml", "-o", "out"], ["fmt", "k.yaml", "-o", "f.yaml"],
                 ["viz", "graph", "export", "k.yaml", "-o", "g.dot"]):
        assert _afford(args, work, umask=mask).returncode == 0
    assert stat.S_IMODE((work / "out").stat().st_mode) == 0o777 & ~mask
    for f in [work / "out" / a for a in ARTEFACTS] + [work / "f.yaml", work / "g.dot"]:
        assert stat.S_IMODE(f.stat().st_mode) == 0o666 & ~mask, f


def test_fmt_keeps_the_mode_of_a_file_it_replaces(work: Path) -> None:
    (work / "f.yaml").write_text("old")
    (work / "f.yaml").chmod(0o600)
    assert _afford(["fmt", "k.yaml", "-o", "f.yaml"], work).returncode == 0
    assert stat.S_IMODE((work / "f.yaml").stat().st_mode) == 0o600 and "scene: kitchen" in (work / "f.yaml").read_text()


def test_a_link_at_generated_scene_is_not_followed(work: Path) -> None:
    elsewhere = work / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "precious.txt").write_text("keep")
    (work / "generated").mkdir()
    (work / "generated" / "kitchen").symlink_to(elsewhere)
    res = _afford(["compile", "k.yaml"], work)
    assert res.returncode == 2 and "generated/kitchen: is a symbolic link" in res.stderr, res.stderr
    assert os.listdir(elsewhere) == ["precious.txt"] and (work / "generated" / "kitchen").is_symlink()


def test_a_folder_holding_other_files_is_not_replaced(work: Path) -> None:
    out = work / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    shutil.copy(work / "k.yaml", out / "k.yaml")
    res = _afford(["compile", "out/k.yaml", "-o", "out"], work)
    assert res.returncode == 2 and "out: holds files afford did not write (k.yaml, notes.txt)" in res.stderr
    assert sorted(os.listdir(out)) == ["k.yaml", "notes.txt"]


def test_a_folder_of_old_artefacts_and_temp_files_is_replaced_whole(work: Path) -> None:
    out = work / "out"
    assert _afford(["compile", "lab.yaml", "-o", "out"], work).returncode == 0
    (out / ".supervisor.json.abc123").write_text("a temp file of the per-file writer")
    (out / "__pycache__").mkdir()
    assert _afford(["compile", "k.yaml", "-o", "out"], work).returncode == 0
    assert sorted(os.listdir(out)) == sorted(ARTEFACTS)
    assert '"scene": "kitchen"' in (out / "supervisor.json").read_text()
    assert [n for n in os.listdir(work) if n.startswith(".out.")] == []


# A kill -9 at each step of writing the folder: after k of the 4 files, or after the swap.
KILLER = """
import os, signal, sys
import afford.outputs.folder_swap as fs
step, count = int(sys.argv[1]), [0]
write_new, swap_in = fs._write_new, fs._swap_in
def write(path, data):
    if count[0] == step:
        os.kill(os.getpid(), signal.SIGKILL)
    count[0] += 1
    write_new(path, data)
def swap(new, out):
    swap_in(new, out)
    os.kill(os.getpid(), signal.SIGKILL)
fs._write_new, fs._swap_in = write, swap
if sys.argv[2] == "fallback":
    fs._exchange = lambda a, b: False
from afford.cli import cli
from afford.cli.common import run_guarded
sys.exit(run_guarded(cli, sys.argv[3:]))
"""


@pytest.mark.parametrize("swap", ["exchange", "fallback"])
@pytest.mark.parametrize("step", [0, 1, 2, 3, 4])
def test_a_kill_mid_write_leaves_the_old_folder_or_the_new_never_a_mix(work: Path, step: int, swap: str) -> None:
    out = work / "out"
    assert _afford(["compile", "k.yaml", "-o", "out"], work).returncode == 0
    old = {a: (out / a).read_bytes() for a in ARTEFACTS}
    res = subprocess.run([sys.executable, "-c", KILLER, str(step), swap, "compile", "lab.yaml", "-o", "out"],
                         cwd=work, capture_output=True, check=False, text=True, timeout=120)
    assert res.returncode == -9, res.stderr
    now = {a: (out / a).read_bytes() for a in os.listdir(out)}
    if step < 4:
        assert now == old  # killed before the swap: the old folder, whole
    else:
        assert set(now) == set(ARTEFACTS) and all(b'"lab"' in now[a] or b"lab" in now[a] for a in now)
        assert now["supervisor.json"] != old["supervisor.json"]
    if step < 4 or swap == "exchange":  # the killed run's temp folder (new files, or the old after a swap)
        assert any(n.startswith(".out.afford-") for n in os.listdir(work))
    assert _afford(["compile", "lab.yaml", "-o", "out"], work).returncode == 0
    assert [n for n in os.listdir(work) if n.startswith(".out.")] == []  # cleaned by the next run
    assert sorted(os.listdir(out)) == sorted(ARTEFACTS)


def test_the_fallback_swap_replaces_a_folder(work: Path, monkeypatch) -> None:
    import afford.outputs.folder_swap as fs

    monkeypatch.chdir(work)
    monkeypatch.setattr(fs, "_exchange", lambda a, b: False)
    fs.replace_folder("out", {"a.txt": "1"})
    fs.replace_folder("out", {"a.txt": "2", "b.txt": "3"}, owned=["a.txt"])
    assert (work / "out" / "a.txt").read_text() == "2" and sorted(os.listdir(work / "out")) == ["a.txt", "b.txt"]
    assert [n for n in os.listdir(work) if n.startswith(".out.")] == []


# compile --check: bytes, not text; unreadable artefacts are exit 2, stale ones exit 3

@pytest.fixture
def compiled(work: Path) -> Path:
    assert _afford(["compile", "k.yaml", "-o", "out"], work).returncode == 0
    assert _afford(["compile", "--check", "k.yaml", "-o", "out"], work).returncode == 0
    return work / "out"


def test_check_calls_crlf_artefacts_stale(compiled: Path) -> None:
    f = compiled / "supervisor.py"
    f.write_bytes(f.read_bytes().replace(b"\n", b"\r\n"))
    res = _afford(["compile", "--check", "k.yaml", "-o", "out"], compiled.parent)
    assert res.returncode == 3 and "out/supervisor.py: has CRLF line ends; afford writes LF" in res.stderr, res.stderr


def test_check_calls_a_non_utf8_artefact_stale(compiled: Path) -> None:
    (compiled / "graph.json").write_bytes(b"\xff\xfe{}")
    res = _afford(["compile", "--check", "k.yaml", "-o", "out"], compiled.parent)
    assert res.returncode == 3 and "out/graph.json: is not UTF-8" in res.stderr and "Traceback" not in res.stderr


def test_check_reads_no_more_of_an_endless_artefact_than_it_needs(compiled: Path) -> None:
    (compiled / "graph.dot").unlink()
    (compiled / "graph.dot").symlink_to("/dev/zero")
    res = _afford(["compile", "--check", "k.yaml", "-o", "out"], compiled.parent)
    assert res.returncode == 2 and "out/graph.dot: is not a regular file" in res.stderr, res.stderr


def test_check_on_a_folder_artefact_is_exit_2(compiled: Path) -> None:
    (compiled / "supervisor.json").unlink()
    (compiled / "supervisor.json").mkdir()
    res = _afford(["compile", "--check", "k.yaml", "-o", "out"], compiled.parent)
    assert res.returncode == 2 and "out/supervisor.json: is a folder, not an artefact" in res.stderr, res.stderr


@pytest.mark.skipif(IS_ROOT, reason="root reads a mode-000 file anyway; the unreadable case needs a normal user")
def test_check_on_an_unreadable_artefact_is_exit_2(compiled: Path) -> None:
    (compiled / "supervisor.py").chmod(0)
    res = _afford(["compile", "--check", "k.yaml", "-o", "out"], compiled.parent)
    assert res.returncode == 2 and "out/supervisor.py: cannot read (Permission denied)" in res.stderr, res.stderr


def test_check_of_a_longer_artefact_is_stale(compiled: Path) -> None:
    with open(compiled / "graph.json", "ab") as f:
        f.write(b" " * 10_000_000)
    res = _afford(["compile", "--check", "k.yaml", "-o", "out"], compiled.parent)
    assert res.returncode == 3 and "out/graph.json: is longer than the compiled artefact" in res.stderr


def test_fmt_removes_the_temporary_file_of_a_killed_run(work: Path) -> None:
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, check=False,
                          text=True).stdout.strip()
    stale = work / f".f.yaml.afford-{dead}-0123abcd"
    stale.write_text("half a scene")
    assert _afford(["fmt", "k.yaml", "-o", "f.yaml"], work).returncode == 0
    assert not stale.exists() and "scene: kitchen" in (work / "f.yaml").read_text()
