"""JSON from files afford did not write: a size cap that holds whatever the file is, bounded
nesting, no NaN or Infinity, no integers of thousands of digits.

`read_bounded` reads at most cap + 1 bytes (st_size is not trusted: /dev/zero reports 0);
`parse_json` refuses what Python's json would turn into a RecursionError, a ValueError from
the int-digits limit, or a NaN that later reaches arithmetic. Every refusal is a DataError
naming the file (and the line and column when the decoder knows them).
"""

from __future__ import annotations

import json
import math
import os
import stat
from pathlib import Path
from typing import Any

from afford.errors import DataError

MAX_DEPTH = 64  # afford's JSON files nest at most 6 deep
MAX_INT_DIGITS = 30  # an integer longer than this is not a count or an index


def read_bounded(path: str | Path, cap: int) -> bytes:
    """The bytes of a regular file of at most `cap` bytes; DataError otherwise."""
    p = Path(path)
    try:
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as e:
        raise DataError(f"cannot read ({e.strerror or e})", file=str(p)) from None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise DataError("not a regular file", file=str(p))
        chunks, total = [], 0
        while total <= cap:
            b = os.read(fd, min(1 << 20, cap + 1 - total))
            if not b:
                break
            chunks.append(b)
            total += len(b)
    except OSError as e:
        raise DataError(f"cannot read ({e.strerror or e})", file=str(p)) from None
    finally:
        os.close(fd)
    if total > cap:
        raise DataError(f"file larger than {cap} bytes", file=str(p))
    return b"".join(chunks)


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name}: a non-finite number is not valid JSON")


def _float(text: str) -> float:
    v = float(text)
    if not math.isfinite(v):
        raise ValueError(f"{text[:20]} overflows to infinity")
    return v


def _int(text: str) -> int:
    if len(text.lstrip("-")) > MAX_INT_DIGITS:
        raise ValueError(f"an integer of {len(text)} digits")
    return int(text)


def _too_deep(value: Any, limit: int) -> bool:
    """Whether decoded JSON nests more than `limit` containers deep (iterative: no recursion)."""
    stack = [(value, 1)]
    while stack:
        v, d = stack.pop()
        if isinstance(v, dict):
            v = list(v.values())
        if isinstance(v, list):
            if d > limit:
                return True
            stack.extend((c, d + 1) for c in v if isinstance(c, (list, dict)))
    return False


def parse_json(text: str, source: str, max_depth: int = MAX_DEPTH) -> Any:
    """Decode JSON text from an untrusted file; DataError with its place on anything odd."""
    try:
        data = json.loads(text, parse_constant=_no_constant, parse_int=_int, parse_float=_float)
    except json.JSONDecodeError as e:
        raise DataError(f"invalid JSON: {e.msg}", file=source, line=e.lineno, col=e.colno) from None
    except RecursionError:
        data = None
        deep = True
    except ValueError as e:
        raise DataError(f"invalid JSON: {e}", file=source) from None
    else:
        deep = _too_deep(data, max_depth)
    if deep:
        raise DataError(f"nested deeper than {max_depth}; afford's files nest a few levels", file=source)
    return data


def read_json(path: str | Path, cap: int, max_depth: int = MAX_DEPTH) -> Any:
    """`parse_json` of a file read with `read_bounded`, decoded as UTF-8."""
    raw = read_bounded(path, cap)
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise DataError(f"not UTF-8 text (byte {e.start})", file=str(path)) from None
    return parse_json(text, str(path), max_depth)
