"""A non-editable install carries the grammar and the data files, and works from any folder."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.slow
def test_wheel_ships_the_grammar_and_runs_from_elsewhere(tmp_path: Path, built_wheel: Path) -> None:
    target, wheel = tmp_path / "site", built_wheel
    names = zipfile.ZipFile(wheel).namelist()
    assert "afford/grammar/afford.lark" in names
    assert {f"afford/robots/{r}.yaml" for r in ("baxter", "panda", "ur5", "kinova")} <= set(names)
    assert not any(n.startswith(("tests/", "scenes/", "generated/", "studies/")) for n in names)
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(target), str(wheel)],
                   check=True, capture_output=True)
    scene = tmp_path / "w.afford"
    scene.write_text((ROOT / "scenes" / "workshop.afford").read_text())
    env = {**os.environ, "PYTHONPATH": str(target)}
    code = "import afford, sys; s = afford.load_scene(sys.argv[1]); print(afford.__file__, s.name)"
    out = subprocess.run([sys.executable, "-c", code, str(scene)], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    path, name = out.stdout.split()
    assert path.startswith(str(target)) and name == "workshop"
