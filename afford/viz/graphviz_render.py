"""Pictures laid out by Graphviz's `dot` (Debian's `graphviz` package), when it is installed.

`dot` keeps a 10-object affordance graph readable: ranks left to right, edges routed around
the boxes, labels beside their edges, and its SVG has real `<text>` and a `<title>` per node
and edge. Without it the exports fall back to the matplotlib drawing (afford.viz.draw).
"""

from __future__ import annotations

import shutil
import subprocess

TIMEOUT_S = 60.0
PNG_DPI = 144


def have_dot() -> bool:
    return shutil.which("dot") is not None


def dot_render(dot: bytes, fmt: str) -> bytes | None:
    """`dot -T<fmt>` of a DOT text, or None when dot is absent or fails (the caller falls back)."""
    exe = shutil.which("dot")
    if exe is None or fmt not in ("svg", "png"):
        return None
    args = [exe, f"-T{fmt}"] + ([f"-Gdpi={PNG_DPI}"] if fmt == "png" else [])
    try:
        run = subprocess.run(args, input=dot, capture_output=True, timeout=TIMEOUT_S, check=False)
    except (OSError, subprocess.TimeoutExpired):
        return None
    if run.returncode != 0 or not run.stdout:
        return None
    return run.stdout
