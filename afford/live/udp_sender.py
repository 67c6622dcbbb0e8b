"""An example tracker script: send the hand to `afford run --input udp://HOST:PORT`.

    python -m afford.live.udp_sender --to udp://127.0.0.1:5005 --replay scenes/recordings/kitchen_operator.csv
    python -m afford.live.udp_sender --to udp://127.0.0.1:5005 --circle   # a 5 cm circle, no file needed

Each datagram is one JSON object (docs/live.md): ``{"t", "x", "y", "z", "gripper"}`` for a
hand in the robot base frame, or a skeleton row's columns. A real tracker replaces the
sample source below by its own and keeps the three lines that send.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import socket
import time
from collections.abc import Iterator
from urllib.parse import urlsplit


def replay_rows(path: str) -> Iterator[dict]:
    """The rows of an operator or skeleton CSV as message dicts (every column a number)."""
    with open(path, newline="", encoding="utf-8-sig") as f:
        for row in csv.DictReader(f):
            yield {k.strip(): float(v) for k, v in row.items()}


def circle(center: tuple[float, float, float] = (0.65, 0.20, 0.15), radius: float = 0.05,
           rate: float = 30.0, seconds: float = 10.0) -> Iterator[dict]:
    """A hand drawing a horizontal circle, gripper open."""
    for k in range(int(seconds * rate)):
        a = 2 * math.pi * 0.2 * k / rate
        yield {"t": k / rate, "x": center[0] + radius * math.cos(a) - radius,
               "y": center[1] + radius * math.sin(a), "z": center[2], "gripper": 0.0}


def send(to: str, samples: Iterator[dict], seconds: float | None = None) -> int:
    """Send each sample at its own time `t` (real time); returns the count sent."""
    u = urlsplit(to)
    if u.scheme != "udp" or not u.hostname or not u.port:
        raise SystemExit(f"--to {to!r}: expected udp://HOST:PORT")
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    start, t0, n = time.monotonic(), None, 0
    for s in samples:
        t0 = s["t"] if t0 is None else t0
        if seconds is not None and s["t"] - t0 > seconds:
            break
        delay = start + (s["t"] - t0) - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        sock.sendto(json.dumps(s).encode(), (u.hostname, u.port))
        n += 1
    sock.close()
    return n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--to", required=True, help="udp://HOST:PORT of `afford run --input`")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--replay", metavar="FILE.csv", help="send an operator or skeleton recording")
    g.add_argument("--circle", action="store_true", help="send a hand drawing a circle")
    ap.add_argument("--seconds", type=float, default=None, help="stop after this long")
    a = ap.parse_args()
    n = send(a.to, replay_rows(a.replay) if a.replay else circle(), a.seconds)
    print(f"sent {n} samples to {a.to}")


if __name__ == "__main__":
    main()
