"""A short description of a bad value for an error message: never a megabyte of it, and never
repr() of an integer of thousands of digits (which itself raises ValueError)."""

from __future__ import annotations

from typing import Any


def describe(v: Any, width: int = 40) -> str:
    """`repr(v)` cut to `width` characters; containers and huge integers by their size."""
    if isinstance(v, dict):
        return f"an object of {len(v)} fields"
    if isinstance(v, (list, tuple)):
        return f"a list of {len(v)}"
    if isinstance(v, int) and not isinstance(v, bool) and abs(v) > 10 ** 20:
        return "an integer of more than 20 digits"
    s = repr(v)
    return s if len(s) <= width else s[: width - 3] + "..."
