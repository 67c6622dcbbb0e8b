"""Pause Python's cyclic garbage collector while building large acyclic structures.

A 1000-object scene makes ~10^5 small tuples; each collection then walks them all, which
made compile time grow faster than the scene. The trees built here hold no cycles, so
reference counting frees them and nothing is lost by pausing.
"""

from __future__ import annotations

import gc
from contextlib import contextmanager
from typing import Iterator


@contextmanager
def gc_paused() -> Iterator[None]:
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()
