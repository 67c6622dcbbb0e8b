"""The live viewer's shared memory: where each field of a tick lives, and the sequence-counter
writes and reads of it (a seqlock: the counter is odd while a write is under way)."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from afford.viewer.world import World


class BlockLayout:
    """Where each field lives in the shared block of float64 (after the sequence counter); `joints`: the arm's."""

    def __init__(self, world: World, joints: int):
        self.nodes = sorted(world.nominal)
        self.states = world.states
        self.stateful = sorted(world.stateful)  # each as the index of its state in world.stateful
        n = len(self.nodes)
        sizes = [("t", 1), ("gripper", 1), ("state", 1), ("intent", 1), ("ref", 3), ("cref", 3),
                 ("ee", 3), ("q", joints), ("offset", 3), ("objects", 3 * n), ("probs", n),
                 ("world", len(self.stateful))]
        self.slices: dict[str, slice] = {}
        at = 1  # [0] is the sequence counter
        for name, size in sizes:
            self.slices[name] = slice(at, at + size)
            at += size
        self.size = at


def seq_write(buf: np.ndarray, values: Any) -> None:
    """Write values after the sequence counter at buf[0], which is odd while they are written."""
    buf[0] += 1.0  # odd: a write is under way
    buf[1:1 + len(values)] = values
    buf[0] += 1.0  # even: the values are whole


def seq_copy(buf: np.ndarray) -> np.ndarray | None:
    """One try at a whole copy of a block that seq_write writes: None while a write is under way."""
    seq = buf[0]
    if seq % 2:
        return None
    copy = buf.copy()
    return copy if buf[0] == seq else None


def seq_read(buf: np.ndarray) -> np.ndarray | None:
    """A consistent copy of the block, or None while a write is under way or before the first."""
    for _ in range(100):
        copy = seq_copy(buf)
        if copy is not None:
            return copy if copy[0] > 0 else None
        time.sleep(0.0005)
    return None
