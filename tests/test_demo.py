"""`make demo`'s job (python -m afford.demo), as a new user runs it: everything it says it
wrote is there, and the commands it suggests name the afford that ran it."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow  # the whole demo with the experiment's quick form: about a minute
def test_the_demo_writes_what_it_says(tmp_path):
    (tmp_path / "scenes").symlink_to(ROOT / "scenes")
    run = subprocess.run([sys.executable, "-m", "afford.demo"], cwd=tmp_path, capture_output=True, text=True,
                         timeout=900, check=False, env={**os.environ, "MPLBACKEND": "Agg"})
    assert run.returncode == 0, run.stderr[-3000:]
    out = run.stdout
    wrote = [line.split("wrote ", 1)[1].split(" (")[0] for line in out.splitlines() if "wrote " in line]
    assert len(wrote) >= 8 and all((tmp_path / w).is_file() for w in wrote), wrote
    assert (tmp_path / "out/demo/kitchen_log.png").read_bytes().startswith(b"\x89PNG")
    assert (tmp_path / "generated/kitchen/supervisor.json").is_file()
    assert (tmp_path / "out/demo/experiment/report.md").is_file()
    view = next(line for line in out.splitlines() if "in 3D, in the browser:" in line)
    exe = view.split(": ", 1)[1].split(" view ")[0]
    assert exe == "afford" or Path(tmp_path, exe).exists() or Path(exe).exists()
    assert "demo done" in out and "Traceback" not in run.stderr
