"""`udp://HOST:PORT`: one JSON message per datagram from any tracker script (hand_message)."""

from __future__ import annotations

import socket

from afford.errors import InputError
from afford.live.endpoint import parse_endpoint
from afford.live.hand_message import MAX_BYTES, MessageError, parse_message
from afford.live.operator_source import Sample
from afford.runtime.tracking import BaseMapping

DEFAULT_MAPPING = BaseMapping()  # the paper's torso -> base offset

DRAIN = 256  # datagrams read per poll at most: a flood cannot stall the tick


def parse_udp(spec: str) -> tuple[str, int]:
    """``udp://HOST:PORT`` -> (host, port); InputError naming what would be right."""
    return parse_endpoint(spec, "udp", "--input", "127.0.0.1:5005")


class UdpInput:
    """Listens on HOST:PORT; `poll` drains what arrived and keeps the newest good sample.

    A datagram that is too large, not a message or older than the newest (by its `t`) is
    counted in `bad` with its reason in `last_problem` and ignored.
    """

    def __init__(self, host: str, port: int, arm: str = "left", mapping: BaseMapping = DEFAULT_MAPPING):
        self.description = f"udp://{host}:{port}"
        self.arm, self.mapping = arm, mapping
        self.bad, self.last_problem, self.received = 0, "", 0
        self._newest: Sample | None = None
        try:
            self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            self._sock.bind((host, port))
        except (OSError, OverflowError) as e:
            raise InputError(f"--input {self.description}: cannot listen ({e}); "
                             "give a free port of an address of this machine") from None
        self._sock.setblocking(False)

    @property
    def port(self) -> int:
        return int(self._sock.getsockname()[1])

    def poll(self, now: float) -> Sample | None:
        for _ in range(DRAIN):
            try:
                data = self._sock.recv(MAX_BYTES + 1)
            except (BlockingIOError, InterruptedError):
                break
            except OSError as e:  # e.g. an ICMP error reported on the socket
                self._refuse(f"receive failed ({e})")
                break
            try:
                m = parse_message(data, self.arm, self.mapping)
            except MessageError as e:
                self._refuse(str(e))
                continue
            if self._newest is not None and m.t <= self._newest.t:
                self._refuse(f"t = {m.t} is not after the newest sample's {self._newest.t}")
                continue
            self.received += 1
            self._newest = Sample(m.x, m.gripper, now, m.t)
        return self._newest

    def _refuse(self, why: str) -> None:
        self.bad += 1
        self.last_problem = why

    @property
    def finished(self) -> bool:
        return False

    def close(self) -> None:
        self._sock.close()
