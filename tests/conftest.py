"""Tests run from the repository root, so scene paths read as in the README. The session's
shared fixtures: the kitchen's supervisor spec and Baxter's arm IK, each built once."""

import os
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
