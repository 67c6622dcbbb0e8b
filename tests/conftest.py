"""Tests run from the repository root, so scene paths read as in the README. The session's
shared fixtures: the kitchen's supervisor spec, Baxter's arm IK and the wheel, each built once."""

import os
import subprocess
import sys
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parent.parent
os.chdir(ROOT)
sys.path.insert(0, str(Path(__file__).parent))  # tests/strategies.py, tests/cli_in_process.py


@pytest.fixture(scope="session")
def kitchen_spec() -> dict:
    """scenes/kitchen.yaml compiled to its supervisor spec (tests read it, never change it)."""
    from afford.runtime.load import load_spec

    return load_spec("scenes/kitchen.yaml")


@pytest.fixture(scope="session")
def left_ik():
    """ArmIK("left"): a step depends only on its arguments, so one serves every test (its
    counters, ik.stats, only grow: compare them before and after)."""
    from afford.ik import ArmIK

    return ArmIK("left")


@pytest.fixture(scope="session")
def right_ik():
    from afford.ik import ArmIK

    return ArmIK("right")


@pytest.fixture(scope="session")
def built_wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """afford's wheel, built once (`pip wheel --no-deps`) for the packaging tests (slow)."""
    wheels = tmp_path_factory.mktemp("wheels")
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-w", str(wheels), str(ROOT)],
                           capture_output=True, text=True, cwd=wheels)
    assert build.returncode == 0, build.stderr
    assert "warning" not in build.stderr.lower().replace("location 'file", ""), build.stderr
    return next(wheels.glob("afford-*.whl"))
