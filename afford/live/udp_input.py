"""`udp://HOST:PORT`: one JSON message per datagram from a tracker (hand_message), from one
source at a time, optionally signed with a shared key (udp_key).

Every datagram is untrusted and checked cheapest first, so that a flood costs the 100 Hz
loop little: its size, its source (the first source that sends a good message is pinned),
the source's rate, the signature, the message's first byte, then the JSON and its values,
then its time `t` against the source's clock. A poll reads for at most READ_BUDGET seconds.
"""

from __future__ import annotations

import ipaddress
import math
import socket
import time

from afford.errors import InputError
from afford.live.endpoint import parse_endpoint
from afford.live.hand_message import MAX_BYTES, MessageError, parse_message
from afford.live.live_types import Sample
from afford.live.udp_key import TAG_BYTES, looks_signed, signed_message
from afford.runtime.tracking import DEFAULT_MAPPING, BaseMapping

DRAIN = 256  # datagrams read per poll at most: a flood cannot stall the tick
READ_BUDGET = 0.0005  # [s] of reading per poll, then one datagram more at most (a parse: <= 0.5 ms)
RATE = 500  # datagrams a second from one source (a tracker sends 30 to 240) ...
BURST = 50  # ... of which this many at once (a tracker's backlog after a pause)
MAX_SOURCES = 64  # sources whose rate is kept; more, and every count starts again
AHEAD = 1.0  # [s] a sample's t may run ahead of the source's clock as first seen
MAX_SKEW = 30.0  # [s] signed messages: t is the sender's Unix time, this close to ours
RESYNC_AFTER = 0.25  # [s] without a good sample: the input is stale (the loop's stale_after)


def parse_udp(spec: str) -> tuple[str, int]:
    """``udp://HOST:PORT`` -> (host, port); InputError naming what would be right."""
    return parse_endpoint(spec, "udp", "--input", "127.0.0.1:5005")


def is_loopback(host: str) -> bool:
    """Whether every address `host` names is this machine's loopback (127.0.0.0/8, ::1)."""
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        pass
    try:
        infos = socket.getaddrinfo(host, None, type=socket.SOCK_DGRAM)
    except (OSError, UnicodeError):
        return False
    return bool(infos) and all(ipaddress.ip_address(i[4][0]).is_loopback for i in infos)


def shown_address(host: str, port: int) -> str:
    return f"[{host}]:{port}" if ":" in host else f"{host}:{port}"


class _RateLimit:
    """A token bucket per source: RATE datagrams a second, BURST at once."""

    def __init__(self) -> None:
        self.buckets: dict[tuple, tuple[float, float]] = {}  # source -> (tokens, at)

    def allows(self, source: tuple, now: float) -> bool:
        got = self.buckets.get(source)
        if got is None and len(self.buckets) >= MAX_SOURCES:
            self.buckets.clear()
        tokens, at = got if got is not None else (BURST, now)
        tokens = min(BURST, tokens + (now - at) * RATE)
        self.buckets[source] = (tokens - 1.0, now) if tokens >= 1.0 else (tokens, now)
        return tokens >= 1.0


class UdpInput:
    """Listens on HOST:PORT; `poll` drains what arrived and keeps the newest good sample.

    The first source (address and port) to send a good message is pinned: datagrams from
    any other are refused. Once the input is stale (no good sample for `resync_after`), a
    new port of the pinned host may take over (a restarted tracker) and the source's clock
    is synchronised again; another host never takes over. A sample is refused if its t is
    not after the newest's or more than AHEAD seconds ahead of the source's clock as first
    seen. With a `key`, datagrams must be signed, t is the sender's Unix time (within
    MAX_SKEW of this machine's) and t only ever increases in a session (no replay), even
    across a restart of the tracker. Each refusal is counted in `bad`, its reason in
    `last_problem`.
    """

    def __init__(self, host: str, port: int, arm: str = "left", mapping: BaseMapping = DEFAULT_MAPPING,
                 key: bytes | None = None, resync_after: float = RESYNC_AFTER):
        self.arm, self.mapping, self.key, self.resync_after = arm, mapping, key, resync_after
        self.bad, self.last_problem, self.received = 0, "", 0
        self._newest: Sample | None = None
        self._pinned: tuple | None = None
        self._offset: float | None = None  # the source's clock minus the arrival clock [s]
        self._floor = -math.inf  # t must pass this: the newest t (with a key: the session's)
        self._rate = _RateLimit()
        self._limit = MAX_BYTES + (TAG_BYTES if key else 0)
        want = shown_address(host, port)
        try:
            family, _, _, _, address = socket.getaddrinfo(host, port, type=socket.SOCK_DGRAM)[0]
            self._sock = socket.socket(family, socket.SOCK_DGRAM)
            self._sock.bind(address)
        except (OSError, OverflowError, UnicodeError) as e:
            raise InputError(f"--input udp://{want}: cannot listen ({e}); "
                             "give a free port of an address of this machine") from None
        self._sock.setblocking(False)
        bound = self._sock.getsockname()
        self.description = f"udp://{shown_address(host, int(bound[1]))}" + (" (signed)" if key else "")
        self.warning = "" if is_loopback(host) else (
            f"{self.description} takes datagrams from the network: whoever can reach the port "
            + ("and holds the key drives the arm" if key else
               "drives the arm (no --key: any sender, and a sender's address can be forged)"))

    @property
    def port(self) -> int:
        return int(self._sock.getsockname()[1])

    def poll(self, now: float) -> Sample | None:
        end = time.perf_counter() + READ_BUDGET
        for _ in range(DRAIN):
            try:
                data, source = self._sock.recvfrom(self._limit + 1)
            except (BlockingIOError, InterruptedError):
                break
            except OSError as e:  # e.g. an ICMP error reported on the socket
                self._refuse(f"receive failed ({e})")
                break
            try:
                self._take(data, source[:2], now)
            except MessageError as e:
                self._refuse(str(e))
            if time.perf_counter() > end:
                break
        return self._newest

    def _take(self, data: bytes, source: tuple, now: float) -> None:
        """Keep the datagram's sample as the newest, or raise MessageError saying why not."""
        if len(data) > self._limit:
            raise MessageError(f"{len(data)} bytes, more than {self._limit}")
        stale = self._newest is None or now - self._newest.received > self.resync_after
        pinned = self._pinned
        if pinned is not None and source != pinned and not (stale and source[0] == pinned[0]):
            raise MessageError(f"from {shown_address(*source)}: this input follows "
                               f"{shown_address(*pinned)}, the first source")
        if not self._rate.allows(source, now):
            raise MessageError(f"more than {RATE} datagrams a second from {shown_address(*source)}")
        if self.key is not None:
            data = signed_message(data, self.key)
        elif looks_signed(data):
            raise MessageError("signed, but this input has no key: give `afford run` --key FILE")
        m = parse_message(data, self.arm, self.mapping)
        if self.key is not None and abs(m.t - time.time()) > MAX_SKEW:
            raise MessageError(f"t = {m.t:.3f} is {m.t - time.time():+.0f} s from this machine's clock; "
                               "a signed message's t is the sender's Unix time (synchronise the clocks)")
        offset = None if stale else self._offset
        floor = self._floor if (self.key is not None or not stale) else -math.inf
        if m.t <= floor:
            raise MessageError(f"t = {m.t} is not after the newest sample's {floor}")
        if offset is not None and m.t - now - offset > AHEAD:
            raise MessageError(f"t = {m.t} is {m.t - now - offset:.3g} s ahead of the source's clock")
        self._pinned, self._floor = source, m.t
        self._offset = m.t - now if offset is None else offset
        self.received += 1
        self._newest = Sample(m.x, m.gripper, now, m.t)

    def _refuse(self, why: str) -> None:
        self.bad += 1
        self.last_problem = why

    @property
    def finished(self) -> bool:
        return False

    def close(self) -> None:
        self._sock.close()
