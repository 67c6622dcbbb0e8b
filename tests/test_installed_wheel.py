"""The wheel, installed into a fresh venv, runs the main jobs from a folder outside the checkout.

This is what a new user does: `pip install afford-*.whl`, then the commands of the README from
wherever they are. Everything the commands need (grammar, shipped model, the kitchen scene and
its recordings) must come from the installed package, never from the repository.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import venv
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

def _packages_in_tree() -> set[str]:
    return {str(p.parent.relative_to(ROOT)).replace(os.sep, ".") for p in (ROOT / "afford").rglob("*.py")
            if "__pycache__" not in p.parts}


def test_every_code_folder_is_a_listed_package() -> None:  # (no wheel: in the default suite)
    import tomllib

    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    missing = _packages_in_tree() - listed
    assert not missing, f"folders of code not in pyproject.toml's packages: {sorted(missing)}"
    for pkg in _packages_in_tree():
        assert (ROOT / pkg.replace(".", os.sep) / "__init__.py").is_file(), f"{pkg} has no __init__.py"


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory, built_wheel: Path) -> Path:
    """A fresh venv with the wheel (and its dependencies) installed; returns its bin folder."""
    base = tmp_path_factory.mktemp("wheel")
    wheel = built_wheel
    names = set(zipfile.ZipFile(wheel).namelist())
    for data in ("afford/grammar/afford.lark", "afford/data/intent_default.json", "afford/scenes/kitchen.yaml",
                 "afford/scenes/recordings/kitchen_operator.csv", "afford/sim/__init__.py"):
        assert data in names, data
    assert not any(n.startswith(("tests/", "generated/", "studies/")) for n in names)  # studies are not shipped
    env_dir = base / "venv"
    venv.create(env_dir, with_pip=True)
    bin_dir = env_dir / "bin"
    install = subprocess.run([str(bin_dir / "python"), "-m", "pip", "install", "-q", str(wheel)],
                             capture_output=True, text=True, cwd=base)
    assert install.returncode == 0, install.stderr
    return bin_dir


def _run(bin_dir: Path, cwd: Path, *args: str, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["MPLBACKEND"] = "Agg"
    out = subprocess.run([str(bin_dir / "afford"), *args], cwd=cwd, env=env, capture_output=True, text=True,
                         timeout=timeout)
    assert out.returncode == 0, f"afford {' '.join(args)}:\n{out.stdout}\n{out.stderr}"
    assert "Traceback" not in out.stderr
    return out


@pytest.mark.slow  # a venv with the wheel and its dependencies installed: minutes
def test_the_installed_commands_run_from_another_folder(installed: Path, tmp_path: Path) -> None:
    work = tmp_path / "elsewhere"
    work.mkdir()
    (work / "afford").mkdir()  # a folder named like the package must not shadow it
    shutil.copy(ROOT / "scenes" / "kitchen.yaml", work / "kitchen.yaml")
    shutil.copy(ROOT / "scenes" / "recordings" / "kitchen_operator.csv", work / "op.csv")

    _run(installed, work, "compile", "kitchen.yaml", "-o", "out")
    assert json.loads((work / "out" / "supervisor.json").read_text())["initial"] == "FREE_MOTION"
    # pictures by the Graphviz inside pygraphviz's wheel: the golden bytes, in any install
    _run(installed, work, "viz", "graph", "export", "kitchen.yaml", "-o", "graph.svg")
    assert (work / "graph.svg").read_bytes() == (ROOT / "tests/data/pictures/kitchen-graph.svg").read_bytes()
    _run(installed, work, "viz", "fsm", "export", "kitchen.yaml", "-o", "fsm.png")
    assert (work / "fsm.png").read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    _run(installed, work, "simulate", "kitchen.yaml", "--operator", "op.csv", "-o", "log.csv")
    assert (work / "log.csv").read_text().count("\n") > 100
    _run(installed, work, "intent", "dataset", "--layouts", "3", "--trials", "3", "-o", "data")
    ev = json.loads(_run(installed, work, "intent", "eval", "default", "data", "--json").stdout)
    assert 0.0 <= ev["accuracy"] <= 1.0
    _run(installed, work, "experiment", "--quick", "-o", "exp")
    assert (work / "exp" / "summary.json").is_file()
    _run(installed, work, "demo", "-o", "demo")  # the bundled kitchen and its recording
    assert (work / "demo" / "kitchen_log.png").is_file() and (work / "demo" / "experiment" / "report.md").is_file()
    listed = dict(line.split() for line in _run(installed, work, "scenes").stdout.splitlines())
    assert str(installed.parent) in listed["kitchen.yaml"] and Path(listed["recordings/kitchen_operator.csv"]).is_file()
    _run(installed, work, "scenes", "--copy", "mine")
    assert (work / "mine" / "workshop.afford").read_bytes() == (ROOT / "scenes" / "workshop.afford").read_bytes()
    bench = json.loads(_run(installed, work, "bench", "--quick", "--json", "--only", "compile", "--only",
                            "runtime").stdout)
    assert bench["tick_us"]["p50"] > 0
    # the module form too, with the package-named folder in the working directory
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    out = subprocess.run([str(installed / "python"), "-m", "afford", "intent", "eval", "default", "data"],
                         cwd=work, env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    # the README's library example, as written, from this folder
    library = (ROOT / "README.md").read_text().split("## The library in ten lines", 1)[1].split("```python\n")[1]
    out = subprocess.run([str(installed / "python"), "-c", library.split("```")[0]], cwd=work, env=env,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0 and "FREE_MOTION" in out.stdout, out.stderr
