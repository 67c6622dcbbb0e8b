"""Checks shared by every command that writes: no empty path, never over an input."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from afford.errors import InputError
from afford.untrusted.shown_name import shown


def refuse_empty(raw: str | os.PathLike | None, option: str = "-o") -> None:
    """`-o ''` would mean the working folder (Path('') is '.'): refuse it."""
    if raw is not None and str(raw) == "":
        raise InputError(f"{option} '': the output path is empty; give a file or folder name")


def same_file(a: str | os.PathLike, b: str | os.PathLike) -> bool:
    """True when both name one file (through links, hard links and `..`); False if either is missing."""
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def refuse_inputs(out: str | os.PathLike, inputs: Iterable[str | os.PathLike]) -> None:
    """InputError when the output path is one of the inputs: writing would destroy it."""
    for source in inputs:
        if same_file(out, source):
            raise InputError(f"{shown(out)}: this is the input {shown(source)}; writing there would overwrite it; "
                             "give another output path")


def current_umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def inside_or_equal(folder: Path, path: Path) -> bool:
    """True when `path` is `folder` or lies under it (both absolute, links resolved)."""
    return path == folder or folder in path.parents
