"""`afford demo` (what `make demo` runs), as a new user runs it: from a folder without the
checkout's scenes/ it takes the bundled kitchen, writes everything into its folder, says
where, and the commands it suggests name the afford that ran it and a scene that exists."""

from __future__ import annotations

from pathlib import Path

import pytest

from afford.cli import cli
from afford.cli.common import run_guarded


def run(args: list[str], capsys) -> tuple[int, str, str]:
    code = run_guarded(cli, args)
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.slow  # the whole demo with the experiment's quick form: 20 s or more
def test_the_demo_runs_from_any_folder_and_writes_what_it_says(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(["demo", "-o", "results"], capsys)
    assert code == 0, err[-3000:]
    wrote = [line.split("wrote ", 1)[1].split(" (")[0] for line in out.splitlines() if "wrote " in line]
    assert len(wrote) >= 8 and all((tmp_path / w).is_file() for w in wrote), wrote
    assert all(w.startswith("results/") for w in wrote)
    assert (tmp_path / "results/kitchen_log.png").read_bytes().startswith(b"\x89PNG")
    assert (tmp_path / "results/compiled/supervisor.json").is_file()
    assert (tmp_path / "results/experiment/report.md").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results"]  # nothing outside its folder
    view = next(line for line in out.splitlines() if "in 3D, in the browser:" in line)
    exe, rest = view.split(": ", 1)[1].split(" view ")
    assert exe == "afford" or Path(exe).exists()
    assert Path(rest.split(" --log ")[0]).is_file()  # the bundled scene, wherever it is installed
    assert "demo done" in out and "Traceback" not in err


def test_the_demo_refuses_a_file_for_its_folder(tmp_path, capsys):
    (tmp_path / "f").write_text("x")
    code, _, err = run(["demo", "-o", str(tmp_path / "f")], capsys)
    assert code == 2 and "is a file" in err and "Traceback" not in err


def test_the_demo_does_not_write_into_the_scenes_folder(capsys):
    code, _, err = run(["demo", "-o", "scenes/demo"], capsys)
    assert code == 2 and "inside the scene's folder" in err and not Path("scenes/demo").exists()
