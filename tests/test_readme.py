"""The README's code runs as written, and its commands exist."""

from __future__ import annotations

import re
from pathlib import Path

README = Path("README.md").read_text()


def test_python_blocks_run_from_any_folder(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)  # a newcomer's folder, without the checkout's scenes/
    blocks = re.findall(r"```python\n(.*?)```", README, flags=re.S)
    assert blocks
    for code in blocks:
        exec(compile(code, "README.md", "exec"), {})


def test_quick_start_is_the_two_commands() -> None:
    quick = README.split("## Quick start", 1)[1].split("```")[1]
    assert quick.split() == ["make", "demo", "make", "test"]


def test_every_command_in_the_table_exists() -> None:
    from afford.cli import COMMANDS

    named = set(re.findall(r"^\| `afford (\w+)", README, flags=re.M))
    assert named and named <= set(COMMANDS)
