"""The command line: exit codes 0 / 2 / 3 / 1, messages with positions, never a traceback for input."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from cli_in_process import afford

from afford.cli import COMMANDS, cli
from afford.cli.common import run_guarded


def run(args: list[str], capsys) -> tuple[int, str, str]:
    code = run_guarded(cli, args)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_compile_writes_the_four_artefacts(tmp_path: Path, capsys) -> None:
    code, out, err = run(["compile", "scenes/kitchen.yaml", "-o", str(tmp_path)], capsys)
    assert code == 0, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["graph.dot", "graph.json", "supervisor.json", "supervisor.py"]
    assert "7 states, 12 transitions" in out


def test_invalid_scene_exits_2_writes_nothing_and_shows_no_traceback(tmp_path: Path, capsys) -> None:
    out_dir = tmp_path / "out"
    code, _, err = run(["compile", "tests/invalid/zero_axis.yaml", "-o", str(out_dir)], capsys)
    assert code == 2
    assert "tests/invalid/zero_axis.yaml:11:26: " in err and "Traceback" not in err
    assert not out_dir.exists()


@pytest.mark.parametrize("args", [["compile", "no/such/file.yaml"], ["check", "README.md"], ["compile"],
                                  ["fmt", "scenes/kitchen.yaml", "--to", "json"], ["nosuchcommand"]])
def test_usage_and_missing_files_exit_2(args: list[str], capsys) -> None:
    code, _, err = run(args, capsys)
    assert code == 2
    assert "Traceback" not in err and err.strip()


def test_check_stale_folder_exits_3_with_a_diff(tmp_path: Path, capsys) -> None:
    assert run(["compile", "scenes/kitchen.yaml", "-o", str(tmp_path)], capsys)[0] == 0
    (tmp_path / "graph.dot").write_text("digraph {}\n")
    code, _, err = run(["compile", "--check", "scenes/kitchen.yaml", "-o", str(tmp_path)], capsys)
    assert code == 3
    assert "+++" in err and "is not current" in err
    assert (tmp_path / "graph.dot").read_text() == "digraph {}\n"  # --check writes nothing


def test_internal_fault_exits_1(monkeypatch, capsys) -> None:
    import afford.compiler.pipeline

    def broken(*_a, **_k):
        raise RuntimeError("boom")

    monkeypatch.setattr(afford.compiler.pipeline, "compile_scene", broken)
    code, _, err = run(["compile", "scenes/kitchen.yaml"], capsys)
    assert code == 1 and "internal error: RuntimeError: boom" in err


def test_check_many_files_reports_each(capsys) -> None:
    code, out, err = run(["check", "scenes/kitchen.yaml", "tests/invalid/arm.yaml", "scenes/locks.yaml"], capsys)
    assert code == 2
    assert "scenes/kitchen.yaml: OK" in out and "scenes/locks.yaml: OK" in out
    assert "tests/invalid/arm.yaml:5:8:" in err and "1 error in 1 file" in err


def test_fmt_converts_both_ways(tmp_path: Path, capsys) -> None:
    code, text, _ = run(["fmt", "scenes/kitchen.yaml", "--to", "afford"], capsys)
    assert code == 0 and text.startswith("afford 1")
    (tmp_path / "k.afford").write_text(text)
    code, back, _ = run(["fmt", str(tmp_path / "k.afford"), "--to", "yaml"], capsys)
    assert code == 0
    from afford.scene.reader import load_scene, loads_scene

    assert loads_scene(back, "k.yaml")[0] == load_scene("scenes/kitchen.yaml")


def test_schema_is_json_and_accepts_the_shipped_scenes(capsys) -> None:
    import jsonschema
    import yaml

    _code, text, _ = run(["schema"], capsys)
    schema = json.loads(text)
    jsonschema.Draft202012Validator.check_schema(schema)
    for path in Path("scenes").glob("*.yaml"):
        jsonschema.validate(yaml.safe_load(path.read_text()), schema)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(yaml.safe_load(Path("tests/invalid/arm.yaml").read_text()), schema)


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_command_has_help(name: str, capsys) -> None:
    code, out, _ = run([name, "--help"], capsys)
    assert code == 0 and "Usage: afford" in out and len(out.splitlines()) > 4


def test_console_script_from_another_folder(tmp_path: Path) -> None:
    exe = shutil.which("afford", path=str(Path(sys.executable).parent))
    assert exe, "the afford console script is installed beside the interpreter"
    scene = Path("scenes/kitchen.yaml").resolve()
    res = subprocess.run([exe, "compile", str(scene), "-o", "out"], cwd=tmp_path, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "out" / "supervisor.py").exists()
    res = subprocess.run([exe, "check", "nope.yaml"], cwd=tmp_path, capture_output=True, text=True)
    assert res.returncode == 2 and "Traceback" not in res.stderr


@pytest.mark.parametrize("args, suggestion", [(["compil"], "'compile'"), (["viz", "grph"], "'graph'"),
                                              (["intent", "evl"], "'eval'"), (["simulate", "--operater", "x"], "--operator")])
def test_a_misspelt_command_or_option_gets_the_nearest_names(args, suggestion):
    import contextlib
    import io

    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        code = run_guarded(cli, args)
    assert code == 2 and suggestion in err.getvalue()


def test_every_closing_error_line_has_one_form(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("afford: 1\nscene: x\n")
    for args in (["check", str(bad)], ["compile", str(bad), "-o", str(tmp_path / "o")]):
        out = afford(*args)
        assert out.returncode == 2
        assert out.stderr.splitlines()[-1] == "2 errors in 1 file; nothing written"
        assert all(line.startswith(str(bad) + ":1:1: ") for line in out.stderr.splitlines()[:-1])


def test_scenes_lists_the_shipped_files_and_their_paths_load_from_any_folder(tmp_path, monkeypatch, capsys) -> None:
    import afford

    monkeypatch.chdir(tmp_path)
    code, out, _ = run(["scenes"], capsys)
    rows = dict(line.split() for line in out.splitlines())
    assert code == 0 and {"kitchen.yaml", "workshop.afford", "recordings/kitchen_operator.csv"} <= set(rows)
    assert all(Path(path).is_absolute() and Path(path).is_file() for path in rows.values())
    assert afford.load_scene(afford.bundled_scene("workshop.afford")).name
    assert str(afford.bundled_recording("kitchen_operator.csv")) == rows["recordings/kitchen_operator.csv"]
    with pytest.raises(afford.InputError, match="kitchen.yaml"):  # the message names the real ones
        afford.bundled_scene("../kitchen.yaml")


def test_scenes_copy_creates_the_folder_and_refuses_to_replace_an_edited_file(tmp_path, capsys) -> None:
    out = tmp_path / "new" / "mine"
    code, printed, _ = run(["scenes", "--copy", str(out)], capsys)
    assert code == 0 and (out / "kitchen.yaml").read_bytes() == Path("scenes/kitchen.yaml").read_bytes()
    assert (out / "recordings" / "kitchen_skeleton.csv").is_file() and printed.count("wrote ") >= 8
    code, printed, _ = run(["scenes", "--copy", str(out)], capsys)
    assert code == 0 and "nothing written" in printed  # the same bytes again: left alone
    (out / "lab.yaml").write_text("my edit")
    (out / "drawer.yaml").unlink()
    code, _, err = run(["scenes", "--copy", str(out)], capsys)
    assert code == 2 and "lab.yaml" in err and "--force" in err and "Traceback" not in err
    assert (out / "lab.yaml").read_text() == "my edit" and not (out / "drawer.yaml").exists()  # nothing copied
    code, printed, _ = run(["scenes", "--copy", str(out), "--force"], capsys)
    assert code == 0 and (out / "lab.yaml").read_bytes() == Path("scenes/lab.yaml").read_bytes()
    assert (out / "drawer.yaml").is_file() and printed.count("wrote ") == 2


def test_scenes_copy_onto_a_file_exits_2(tmp_path, capsys) -> None:
    (tmp_path / "f").write_text("x")
    code, _, err = run(["scenes", "--copy", str(tmp_path / "f")], capsys)
    assert code == 2 and "Traceback" not in err


@pytest.mark.parametrize("args", [["viz", "fsm", "export", "scenes/drawer.yaml", "--format", "json", "-o"],
                                  ["fmt", "scenes/drawer.yaml", "-o"],
                                  ["compile", "scenes/drawer.yaml", "-o"]])
def test_a_missing_output_folder_is_made_by_every_command(args, tmp_path, capsys) -> None:
    out = tmp_path / "new" / "deeper" / ("out" if args[0] == "compile" else "out.txt")
    code, _, err = run([*args, str(out)], capsys)
    assert code == 0 and out.exists(), err
    (tmp_path / "file").write_text("x")
    code, _, err = run([*args, str(tmp_path / "file" / "out.txt")], capsys)
    assert code == 2 and "Traceback" not in err and "file" in err
