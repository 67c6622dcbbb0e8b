"""An output path must not be one of the command's inputs: `-o` never overwrites what is read."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from afford.errors import DataError


def _same(a: Path, b: Path) -> bool:
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)  # hard links, symlinks, ./x and x
    except OSError:
        pass
    return os.path.realpath(a) == os.path.realpath(b)


def refuse_input_as_output(out: str | Path, inputs: Iterable[tuple[str, str | Path | None]],
                           option: str = "-o") -> None:
    """DataError naming `out` if it is (or, for a folder input, lies inside) an input.

    Args:
        out: the path the command would write.
        inputs: (what, path) of every file or folder the command reads; None entries are skipped.
        option: the option that named `out`, for the message.
    """
    o = Path(out)
    for what, path in inputs:
        if path is None:
            continue
        p = Path(path)
        if _same(o, p):
            raise DataError(f"{option} names the {what} this command reads; give another path",
                            file=str(o))
        if p.is_dir() and os.path.realpath(o).startswith(os.path.realpath(p) + os.sep) and what.endswith("folder"):
            raise DataError(f"{option} lies inside the {what} this command reads; give a path outside it",
                            file=str(o))
