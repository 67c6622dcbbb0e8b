"""JSON from files afford did not write: a size cap that holds whatever the file is, bounded
nesting, no NaN or Infinity, no integers of thousands of digits.

`read_bounded` reads at most cap + 1 bytes (st_size is not trusted: /dev/zero reports 0);
`parse_json` refuses what Python's json would turn into a RecursionError, a ValueError from
the int-digits limit, or a NaN that later reaches arithmetic. Every refusal is a DataError
naming the file, the line and the column of the offending token (for the size cap:
the first byte past it).
"""

from __future__ import annotations

import json
import math
import os
import re
import stat
from pathlib import Path
from typing import Any

from afford.errors import DataError
from afford.untrusted.file_failure import cannot_read

MAX_DEPTH = 64  # afford's JSON files nest at most 6 deep
MAX_INT_DIGITS = 30  # an integer longer than this is not a count or an index


def read_bounded(path: str | Path, cap: int) -> bytes:
    """The bytes of a regular file of at most `cap` bytes; DataError otherwise."""
    p = Path(path)
    try:
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as e:
        raise DataError(cannot_read(e), file=str(p)) from None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise DataError("not a regular file (a folder, a device or a pipe); give a file", file=str(p))
        chunks, total = [], 0
        while total <= cap:
            b = os.read(fd, min(1 << 20, cap + 1 - total))
            if not b:
                break
            chunks.append(b)
            total += len(b)
    except OSError as e:
        raise DataError(cannot_read(e), file=str(p)) from None
    finally:
        os.close(fd)
    data = b"".join(chunks)
    if total > cap:  # the place of the first byte past the cap (the column in bytes)
        line = data.count(b"\n", 0, cap) + 1
        col = cap - (data.rfind(b"\n", 0, cap) + 1) + 1
        raise DataError(f"file larger than {cap} bytes (this byte is past the cap); give a file of at most "
                        f"{cap} bytes", file=str(p), line=line, col=col)
    return data


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name}: a non-finite number is not valid JSON; write a finite number")


def _float(text: str) -> float:
    v = float(text)
    if not math.isfinite(v):
        raise ValueError(f"{text[:20]} overflows to infinity; write a number below 1.8e308")
    return v


def _int(text: str) -> int:
    if len(text.lstrip("-")) > MAX_INT_DIGITS:
        raise ValueError(f"an integer of {len(text.lstrip('-'))} digits; afford's files hold integers "
                         f"of at most {MAX_INT_DIGITS} digits")
    return int(text)


# The tokens of JSON text that matter for finding a bound's place: strings (skipped whole),
# brackets (depth), numbers and the bare words NaN, Infinity, -Infinity.
_TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"?|[\[{]|[\]}]|-?Infinity|NaN|-?\d+(?:\.\d+)?(?:[eE][+-]?\d+)?')


def _first_offence(text: str, max_depth: int) -> int | None:
    """The offset of the first token that passes a bound (depth, NaN, big integer, overflow)."""
    depth = 0
    for m in _TOKEN.finditer(text):
        tok = m.group()
        c = tok[0]
        if c == '"':
            continue
        if c in "[{":
            depth += 1
            if depth > max_depth:
                return m.start()
        elif c in "]}":
            depth -= 1
        elif tok.lstrip("-")[0] in "IN":
            return m.start()
        else:
            try:
                (_int if tok.lstrip("-").isdigit() else _float)(tok)
            except ValueError:
                return m.start()
    return None


def _place(text: str, max_depth: int) -> tuple[int | None, int | None]:
    """(line, column), 1-based, of the first token past a bound; (None, None) if not found."""
    at = _first_offence(text, max_depth)
    if at is None:
        return None, None
    line = text.count("\n", 0, at) + 1
    return line, at - (text.rfind("\n", 0, at) + 1) + 1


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
        line, col = _place(text, max_depth)
        raise DataError(f"invalid JSON: {e}", file=source, line=line, col=col) from None
    else:
        deep = _too_deep(data, max_depth)
    if deep:
        line, col = _place(text, max_depth)
        raise DataError(f"nested deeper than {max_depth}; afford's files nest a few levels, so "
                        "give the file afford wrote", file=source, line=line, col=col)
    return data


def read_text(path: str | Path, cap: int) -> str:
    """A file read with `read_bounded`, decoded as UTF-8 (a leading BOM dropped)."""
    raw = read_bounded(path, cap)
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise DataError(f"not UTF-8 text (byte {e.start}); save it as UTF-8", file=str(path)) from None


def read_json(path: str | Path, cap: int, max_depth: int = MAX_DEPTH) -> Any:
    """`parse_json` of a file read with `read_text`."""
    return parse_json(read_text(path, cap), str(path), max_depth)
