"""An example tracker: send hand samples to `afford run --input udp://HOST:PORT` (`afford send`).

Each datagram is one JSON object (docs/live.md): ``{"t", "x", "y", "z", "gripper"}`` for a
hand in the robot base frame, or a skeleton row's columns, signed when a key is given
(udp_key). `t` is sent as the Unix time of sending. A real tracker replaces the sample
source by its own and keeps `send`.
"""

from __future__ import annotations

import csv
import io
import json
import math
import socket
import time
from collections.abc import Iterator
from pathlib import Path

from afford.errors import DataError, InputError
from afford.live.endpoint import parse_endpoint
from afford.live.udp_key import sign
from afford.sim.operator_csv import MAX_BYTES
from afford.untrusted import read_text


def replay_rows(path: str | Path) -> Iterator[dict]:
    """The rows of an operator or skeleton CSV as message dicts (every column a number), the
    file read through the recordings' size cap (a device or a FIFO is refused unread)."""
    text = read_text(path, MAX_BYTES)
    for line, row in enumerate(csv.DictReader(io.StringIO(text, newline="")), start=2):
        try:
            yield {k.strip(): float(v) for k, v in row.items()}
        except (AttributeError, TypeError, ValueError):
            raise DataError("a row whose columns are not all numbers; give an operator or skeleton "
                            "CSV (a header, then numbers)", file=str(path), line=line) from None


def circle(center: tuple[float, float, float] = (0.65, 0.20, 0.15), radius: float = 0.05,
           rate: float = 30.0, seconds: float = 10.0) -> Iterator[dict]:
    """A hand drawing a horizontal circle, gripper open."""
    for k in range(int(seconds * rate)):
        a = 2 * math.pi * 0.2 * k / rate
        yield {"t": k / rate, "x": center[0] + radius * math.cos(a) - radius,
               "y": center[1] + radius * math.sin(a), "z": center[2], "gripper": 0.0}


def open_sender(to: str) -> tuple[socket.socket, tuple]:
    """A UDP socket and the address of ``udp://HOST:PORT`` (IPv4 or IPv6)."""
    host, port = parse_endpoint(to, "udp", "--to", "127.0.0.1:5005")
    try:
        family, _, _, _, address = socket.getaddrinfo(host, port, type=socket.SOCK_DGRAM)[0]
    except (OSError, UnicodeError) as e:
        raise InputError(f"--to {to!r}: cannot resolve {host!r} ({e}); give an address or a known host name") from None
    return socket.socket(family, socket.SOCK_DGRAM), address


def send(to: str, samples: Iterator[dict], seconds: float | None = None, key: bytes | None = None) -> int:
    """Send each sample at its own time `t` (real time), stamped with the Unix time of sending
    and signed with `key` if given; returns the count sent."""
    sock, address = open_sender(to)
    start, wall, t0, n = time.monotonic(), time.time(), None, 0
    try:
        for s in samples:
            t0 = s["t"] if t0 is None else t0
            if seconds is not None and s["t"] - t0 > seconds:
                break
            delay = start + (s["t"] - t0) - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            message = json.dumps({**s, "t": round(wall + s["t"] - t0, 6)}).encode()
            try:
                sock.sendto(message if key is None else sign(message, key), address)
            except OSError as e:
                raise InputError(f"--to {to!r}: cannot send ({e}); give the address where "
                                 "`afford run --input udp://…` listens") from None
            n += 1
    finally:
        sock.close()
    return n
