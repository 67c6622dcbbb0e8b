"""No module outside the robot data names Baxter or any known robot's joints in its code.

Read with `ast`: identifiers and string constants (docstrings and comments may say where a
figure comes from) of every module of the package but the robot data files themselves
(afford/robots/) and the two that implement a robot's own messages and map the data files'
`ros:` names onto them (afford/live/baxter_protocol.py, afford/live/ros_topics.py).
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from afford.robots import known_robots, robot_data

PACKAGE = Path(__file__).resolve().parents[1] / "afford"
OWN_MESSAGES = {"live/baxter_protocol.py", "live/ros_topics.py"}


def _joint_names() -> set[str]:
    """Every known robot's arm and gripper joints that are names of their own (not a plain word
    such as SO-100's `gripper`)."""
    names: set[str] = set()
    for robot in known_robots():
        for arm in robot_data(robot).arms or (None,):
            data = robot_data(robot, arm)
            names |= {j for j in (*data.joints, *data.gripper) if re.search(r"[\d_]", j)}
    return names


def _code_words(tree: ast.AST) -> list[tuple[int, str]]:
    docs = {id(n.body[0].value) for n in ast.walk(tree)
            if isinstance(n, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))
            and n.body and isinstance(n.body[0], ast.Expr) and isinstance(n.body[0].value, ast.Constant)}
    out: list[tuple[int, str]] = []
    for n in ast.walk(tree):
        if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docs:
            out.append((n.lineno, n.value))
        elif isinstance(n, ast.Name):
            out.append((n.lineno, n.id))
        elif isinstance(n, ast.Attribute):
            out.append((n.lineno, n.attr))
        elif isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            out.append((n.lineno, n.name))
    return out


MODULES = sorted(p for p in PACKAGE.rglob("*.py")
                 if p.relative_to(PACKAGE).parts[0] != "robots" and p.relative_to(PACKAGE).as_posix() not in OWN_MESSAGES)


@pytest.mark.parametrize("module", MODULES, ids=lambda p: p.relative_to(PACKAGE).as_posix())
def test_the_module_names_no_robot_and_none_of_its_joints(module: Path):
    joints = _joint_names()
    words = _code_words(ast.parse(module.read_text(encoding="utf-8")))
    found = [(line, word) for line, word in words
             if "baxter" in word.lower() or any(j in re.split(r"[^\w{}]+", word) for j in joints)]
    assert not found, found
