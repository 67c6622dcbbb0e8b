"""Bench helper: a tracker and a flood of 4 KB hostile datagrams at one UDP input, sent from a
process of its own (`python -c`), so that the loop measured shares no CPU time slice with it."""

from __future__ import annotations

import csv
import json
import socket
import time
from pathlib import Path

OPERATOR = Path(__file__).resolve().parents[2] / "scenes" / "recordings" / "kitchen_operator.csv"
PERIOD = 0.01  # [s] the flood goes out in bursts this far apart


def hostile_datagrams(size: int = 4000) -> tuple[bytes, bytes]:
    """Two JSON objects of about `size` bytes: a list of numbers (the costliest to parse,
    which the input refuses before parsing) and a flat object that passes those checks and
    must be parsed to be refused (an unknown key holding a long string)."""
    numbers = b'{"t": [' + b",".join([b"1e5"] * ((size - 9) // 4)) + b"]}"
    head = {"t": 1.0, "x": 0.6, "y": 0.2, "z": 0.1, "gripper": 0, "pad": ""}
    return numbers, json.dumps({**head, "pad": "a" * (size - len(json.dumps(head)))}).encode()


def flood(port: int, seconds: float, rate: float = 2500.0, from_tracker: bool = False) -> None:
    """For `seconds`: the kitchen recording (looped) at 30 Hz from one socket, and `rate`
    hostile datagrams a second (the two of hostile_datagrams in turn) from another (or, `from_tracker`, from the tracker's own
    socket, as a sender forging its address would); prints the counts sent."""
    with open(OPERATOR, newline="") as f:
        rows = [[float(v) for v in r] for r in list(csv.reader(f))[1:]]
    to = ("127.0.0.1", port)
    tracker = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    stranger = tracker if from_tracker else socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    junk, per_burst = hostile_datagrams(), max(1, round(rate * PERIOD))
    start = time.monotonic()
    wall = time.time()
    sent = junk_sent = k = bursts = 0
    while (now := time.monotonic()) - start < seconds:
        while k / 30.0 <= now - start:  # the tracker's samples due by now
            _t, x, y, z, g = rows[k % len(rows)]
            tracker.sendto(json.dumps({"t": wall + k / 30.0, "x": x, "y": y, "z": z, "gripper": g}).encode(), to)
            sent, k = sent + 1, k + 1
        if bursts * PERIOD <= now - start:
            for _ in range(per_burst):
                try:
                    stranger.sendto(junk[junk_sent % 2], to)
                    junk_sent += 1
                except OSError:  # (the receiver's buffer full: the kernel refuses, the flood goes on)
                    pass
            bursts += 1
        time.sleep(0.001)
    print(f"{sent} {junk_sent} {time.monotonic() - start:.3f}")
