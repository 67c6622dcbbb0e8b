"""Hostile datagrams at `afford run --input udp://…`: huge integers, times that lock the operator
out, a second sender taking over, floods, forged and replayed signatures, port 0 and IPv6.
Real sockets on the loopback only; each case failed before its fix (a traceback, the arm
driven by another sender, the operator locked out for the session, the loop at half its ticks,
the banner showing `:0`)."""

from __future__ import annotations

import csv
import json
import math
import os
import re
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from afford.cli import cli
from afford.cli.common import run_guarded
from afford.live import udp_input
from afford.live.hand_message import MAX_BYTES
from afford.live.udp_input import AHEAD, BURST, RATE, UdpInput, is_loopback
from afford.live.udp_key import sign

KITCHEN = "scenes/kitchen.yaml"
OPERATOR = "scenes/recordings/kitchen_operator.csv"
EXE = str(Path(sys.executable).parent / "afford")
KEY = b"0123456789abcdef0123456789abcdef"


def message(t: float, x: float = 0.6, **over: object) -> bytes:
    return json.dumps({"t": t, "x": x, "y": 0.2, "z": 0.1, "gripper": 0, **over}).encode()


def sender(family: int = socket.AF_INET, host: str = "127.0.0.1") -> socket.socket:
    s = socket.socket(family, socket.SOCK_DGRAM)
    s.bind((host, 0))
    return s


def poll_until(inp: UdpInput, now: float, count: int) -> None:
    """Poll at `now` until `count` datagrams in all were taken or refused (loopback is quick)."""
    end = time.monotonic() + 5.0
    while inp.received + inp.bad < count and time.monotonic() < end:
        inp.poll(now)
        time.sleep(0.001)
    assert inp.received + inp.bad >= count, (inp.received, inp.bad, inp.last_problem)


@pytest.fixture
def inp():
    u = UdpInput("127.0.0.1", 0)
    yield u
    u.close()


@pytest.fixture
def key_file(tmp_path):
    p = tmp_path / "afford.key"
    p.write_bytes(KEY + b"\n")
    return p


# -- values: huge integers, bounds, time ---------------------------------------------------

@pytest.mark.parametrize("field", ["t", "x"])
def test_a_401_digit_integer_is_a_bad_message_and_the_input_goes_on(inp, field):
    a = sender()
    big = json.loads(message(1.0))
    big[field] = "BIG"
    data = json.dumps(big).replace('"BIG"', "9" * 401).encode()
    assert 400 < len(data) < 500
    a.sendto(data, ("127.0.0.1", inp.port))
    a.sendto(message(2.0), ("127.0.0.1", inp.port))
    poll_until(inp, 10.0, 2)
    assert inp.bad == 1 and "401 digits" in inp.last_problem
    assert inp.poll(10.0).t == 2.0


@pytest.mark.parametrize("over, why", [
    ({"t": 1e300}, "t = 1e+300 is beyond"),
    ({"x": 1e5}, "x = 1e+05 is beyond"),
    ({"z": -1e308}, "beyond"),
])
def test_values_out_of_range_are_bad_messages(inp, over, why):
    a = sender()
    a.sendto(message(**{"t": 1.0, **over}), ("127.0.0.1", inp.port))
    a.sendto(message(2.0), ("127.0.0.1", inp.port))
    poll_until(inp, 10.0, 2)
    assert inp.bad == 1 and why in inp.last_problem and inp.poll(10.0).t == 2.0


@pytest.mark.parametrize("data, why", [
    (b'{"t": [' + b",".join([b"1e5"] * 990) + b"]}", "not a flat object"),
    (("{" + ",".join(f'"k{i}": 1' for i in range(400)) + "}").encode(), "not a flat object"),
    (b'{"t": ' + b"[" * 1900 + b"]" * 1900 + b"}", "not a flat object"),
    (("{" + ",".join(f'"k{i}": 0.{"1" * 120}' for i in range(30)) + "}").encode(), "a number of 122 characters"),
])
def test_datagrams_costly_to_parse_are_refused_before_parsing(inp, data, why):
    a = sender()
    assert len(data) <= MAX_BYTES
    a.sendto(data, ("127.0.0.1", inp.port))
    a.sendto(message(2.0), ("127.0.0.1", inp.port))
    poll_until(inp, 10.0, 2)
    assert inp.bad == 1 and why in inp.last_problem and inp.poll(10.0).t == 2.0


def test_a_key_with_terminal_escapes_is_reported_escaped_and_cut(inp):
    a = sender()
    a.sendto(message(1.0, **{"\x1bc\x1b]0;pwned\x07" + "k" * 3000: 1}), ("127.0.0.1", inp.port))
    poll_until(inp, 10.0, 1)
    assert "unknown: \\x1bc\\x1b]0;pwned\\x07kk" in inp.last_problem and "\x1b" not in inp.last_problem
    assert len(inp.last_problem) < 300


def test_a_sample_far_ahead_of_the_source_clock_is_refused_and_cannot_lock_the_operator_out(inp):
    a = sender()
    to = ("127.0.0.1", inp.port)
    a.sendto(message(100.0), to)
    poll_until(inp, 10.0, 1)
    a.sendto(message(100.0 + 0.01 + AHEAD + 1e6), to)  # a million seconds ahead of the tracker's clock
    a.sendto(message(100.01), to)
    poll_until(inp, 10.01, 3)
    assert inp.bad == 1 and "ahead of the source's clock" in inp.last_problem
    assert inp.poll(10.01).t == 100.01  # the operator still drives


def test_after_the_input_goes_stale_a_restarted_clock_is_followed_again(inp):
    a = sender()
    to = ("127.0.0.1", inp.port)
    a.sendto(message(100.0), to)
    a.sendto(message(5.0), to)  # older: refused while the input is fresh
    poll_until(inp, 10.0, 2)
    assert inp.bad == 1 and "not after" in inp.last_problem
    a.sendto(message(5.0), to)  # the tracker restarted its clock; the input went stale meanwhile
    poll_until(inp, 10.0 + inp.resync_after + 0.01, 3)
    assert inp.bad == 1 and inp.poll(10.3).t == 5.0


# -- sources: pinning, a restarted tracker ---------------------------------------------------

def test_a_second_sender_with_a_later_t_does_not_take_over(inp):
    tracker, intruder = sender(), sender()
    to = ("127.0.0.1", inp.port)
    tracker.sendto(message(1.0, x=0.6), to)
    poll_until(inp, 10.0, 1)
    intruder.sendto(message(1e6, x=0.7, gripper=1), to)
    tracker.sendto(message(1.1, x=0.61), to)
    poll_until(inp, 10.01, 3)
    s = inp.poll(10.01)
    assert inp.bad == 1 and "follows 127.0.0.1" in inp.last_problem
    assert s.t == 1.1 and s.x[0] == 0.61 and s.gripper == 0.0


def test_a_restarted_tracker_on_a_new_port_takes_over_only_once_the_input_is_stale(inp):
    old, new = sender(), sender()
    to = ("127.0.0.1", inp.port)
    old.sendto(message(1.0), to)
    poll_until(inp, 10.0, 1)
    new.sendto(message(0.0, x=0.62), to)
    poll_until(inp, 10.1, 2)  # the old one is still fresh: refused
    assert inp.bad == 1 and inp.poll(10.1).t == 1.0
    new.sendto(message(0.03, x=0.62), to)
    poll_until(inp, 10.0 + inp.resync_after + 0.01, 3)
    assert inp.bad == 1 and inp.poll(10.3).x[0] == 0.62
    old.sendto(message(2.0), to)  # now the old port is the stranger
    poll_until(inp, 10.31, 4)
    assert inp.bad == 2 and inp.poll(10.31).x[0] == 0.62


# -- a flood ---------------------------------------------------------------------------------

def test_a_flood_from_another_source_is_refused_without_being_parsed(inp, monkeypatch):
    parsed = []
    real = udp_input.parse_message
    monkeypatch.setattr(udp_input, "parse_message", lambda data, *a: parsed.append(1) or real(data, *a))
    tracker, flood = sender(), sender()
    to = ("127.0.0.1", inp.port)
    tracker.sendto(message(1.0), to)
    poll_until(inp, 10.0, 1)
    junk = message(5.0, pad="a" * (MAX_BYTES - 90))
    assert MAX_BYTES - 100 < len(junk) <= MAX_BYTES
    for k in range(4):  # in batches the socket's buffer holds (it drops the rest of a flood)
        for _ in range(10):
            flood.sendto(junk, to)
        poll_until(inp, 10.0, 1 + 10 * (k + 1))
    tracker.sendto(message(1.1), to)
    poll_until(inp, 10.01, 42)
    assert inp.bad == 40 and len(parsed) == 2 and inp.poll(10.01).t == 1.1


def test_one_source_is_parsed_at_most_rate_times_a_second(inp):
    a = sender()
    to = ("127.0.0.1", inp.port)
    n = 0

    def batch(now: float, count: int) -> None:
        nonlocal n
        for _ in range(count):
            n += 1
            a.sendto(message(1.0 + 0.0001 * n), to)
        poll_until(inp, now, n)

    batch(10.0, 2 * BURST)  # a burst: BURST of it parsed
    assert inp.received == BURST and inp.bad == BURST and "datagrams a second" in inp.last_problem
    batch(10.0625, 100)  # 62.5 ms later: RATE x 62.5 ms more
    assert inp.received == BURST + int(RATE * 0.0625)
    batch(12.0, 10)  # a quiet source is not held back
    assert inp.received == BURST + int(RATE * 0.0625) + 10


def test_a_poll_stops_reading_when_its_time_budget_is_spent(inp, monkeypatch):
    class Clock:
        now = 0.0

        def perf_counter(self):
            self.now += 0.6 * udp_input.READ_BUDGET  # each datagram costs 0.6 budgets
            return self.now

        time = staticmethod(time.time)

    a = sender()
    for k in range(10):
        a.sendto(message(1.0 + 0.01 * k), ("127.0.0.1", inp.port))
    time.sleep(0.05)
    monkeypatch.setattr(udp_input, "time", Clock())
    inp.poll(10.0)
    assert inp.received == 2  # the rest wait in the socket for the next tick
    monkeypatch.undo()
    poll_until(inp, 10.01, 10)
    assert inp.received == 10


# -- signed datagrams --------------------------------------------------------------------------

def flip_last(data: bytes) -> bytes:
    return data[:-1] + (b"0" if data[-1:] != b"0" else b"1")


def test_with_a_key_only_signed_fresh_datagrams_from_the_pinned_source_count():
    inp = UdpInput("127.0.0.1", 0, key=KEY)
    try:
        a = sender()
        to = ("127.0.0.1", inp.port)
        now = time.time()
        cases = [(message(now), "not signed"),
                 (sign(message(now), b"another key of 32 bytes ........"), "bad signature"),
                 (flip_last(sign(message(now), KEY)), "bad signature"),
                 (sign(message(5.0), KEY), "from this machine's clock")]  # t is not Unix time
        for k, (data, why) in enumerate(cases):
            a.sendto(data, to)
            poll_until(inp, 10.0, k + 1)
            assert inp.bad == k + 1 and why in inp.last_problem
        good = sign(message(now + 0.01), KEY)
        a.sendto(good, to)
        poll_until(inp, 10.0, len(cases) + 1)
        assert inp.received == 1
        a.sendto(good, to)  # a replay, fresh or after the input went stale
        poll_until(inp, 10.01, len(cases) + 2)
        a.sendto(good, to)
        poll_until(inp, 11.0, len(cases) + 3)
        assert inp.received == 1 and "not after" in inp.last_problem
        assert "signed" in inp.description
    finally:
        inp.close()


def test_afford_send_with_a_key_drives_a_keyed_input(key_file, capsys):
    inp = UdpInput("127.0.0.1", 0, key=KEY)
    try:
        code = run_guarded(cli, ["send", "--to", f"udp://127.0.0.1:{inp.port}", "--circle", "--seconds", "0.31",
                                 "--key", str(key_file)])
        assert code == 0 and "(signed)" in capsys.readouterr().out
        poll_until(inp, 10.0, 10)
        assert inp.bad == 0 and inp.received == 10  # 0.3 s at 30 Hz
    finally:
        inp.close()


def test_afford_send_reads_its_recording_through_the_size_cap(tmp_path, capsys):
    fifo = tmp_path / "rec.csv"
    os.mkfifo(fifo)  # nobody writes it: an unbounded open would wait for ever
    code = run_guarded(cli, ["send", "--to", "udp://127.0.0.1:9", "--replay", str(fifo)])
    err = capsys.readouterr().err
    assert code == 2 and "not a regular file" in err and "Traceback" not in err
    rec = tmp_path / "op.csv"
    rec.write_text("t,x,y,z,gripper\n" + "".join(f"{k / 30:.4f},0.6,0.2,0.15,0\n" for k in range(6)))
    inp = UdpInput("127.0.0.1", 0)
    try:
        assert run_guarded(cli, ["send", "--to", f"udp://127.0.0.1:{inp.port}", "--replay", str(rec)]) == 0
        poll_until(inp, 10.0, 6)
        assert inp.bad == 0 and inp.received == 6
    finally:
        inp.close()


@pytest.mark.parametrize("content, why", [(b"short\n", "a key of 5 bytes"), (b"", "a key of 0 bytes")])
def test_a_short_key_file_is_refused_with_how_to_make_one(tmp_path, capsys, content, why):
    p = tmp_path / "k"
    p.write_bytes(content)
    code = run_guarded(cli, ["send", "--to", "udp://127.0.0.1:9", "--circle", "--key", str(p)])
    err = capsys.readouterr().err
    assert code == 2 and why in err and "secrets.token_hex" in err


# -- where it listens ----------------------------------------------------------------------------

def test_the_bound_port_is_shown_for_port_0(inp):
    assert inp.port > 0 and inp.description == f"udp://127.0.0.1:{inp.port}"


def ipv6_loopback() -> bool:
    try:
        with socket.socket(socket.AF_INET6, socket.SOCK_DGRAM) as s:
            s.bind(("::1", 0))
        return True
    except OSError:
        return False


@pytest.mark.skipif(not ipv6_loopback(), reason="this machine has no IPv6 loopback (::1)")
def test_an_ipv6_loopback_input_receives(capsys):
    inp = UdpInput("::1", 0)
    try:
        assert inp.description == f"udp://[::1]:{inp.port}" and inp.warning == ""
        code = run_guarded(cli, ["send", "--to", f"udp://[::1]:{inp.port}", "--circle", "--seconds", "0.11"])
        assert code == 0
        poll_until(inp, 10.0, 4)
        assert inp.received == 4 and inp.bad == 0
    finally:
        inp.close()


@pytest.mark.parametrize("host, loopback", [("127.0.0.1", True), ("127.1.2.3", True), ("::1", True),
                                            ("localhost", True), ("0.0.0.0", False), ("::", False),
                                            ("192.168.1.20", False)])
def test_only_loopback_addresses_count_as_this_machine(host, loopback):
    assert is_loopback(host) is loopback


@pytest.mark.parametrize("args, why", [
    (["--input", "udp://0.0.0.0:5005"], "--allow-remote"),
    (["--input", "udp://[::]:5005"], "--allow-remote"),
    (["--input", f"replay:{OPERATOR}", "--key", "afford.key"], "are for --input udp://"),
])
def test_listening_beyond_loopback_needs_allow_remote(tmp_path, capsys, args, why):
    code = run_guarded(cli, ["run", KITCHEN, *args, "--robot", "sim", "--no-realtime", "--seconds", "0.1",
                             "-o", str(tmp_path / "l.csv")])
    err = capsys.readouterr().err
    assert code == 2 and why in err and "Traceback" not in err and not (tmp_path / "l.csv").exists()


def test_no_example_listens_on_the_network_without_allow_remote():
    from afford.cli.cmd_run import run_command

    texts = {"README.md": Path("README.md").read_text(), "docs/live.md": Path("docs/live.md").read_text(),
             "afford run --help": run_command.help or ""}
    for name, text in texts.items():
        flat = " ".join(text.split())  # (a command may wrap)
        for cmd in re.findall(r"afford run (?:(?!afford )[^`])*?--input udp://(?:0\.0\.0\.0|\[::\])[^`]*?(?=`|afford |$)", flat):
            assert "--allow-remote" in cmd and "--key" in cmd, f"{name}: {cmd}"
        assert "python -m afford.live.udp_sender" not in text, name


# -- the CLI as a user runs it ---------------------------------------------------------------------

class Session:
    """`afford run … --input udp://127.0.0.1:0` in a process of its own; the port from its banner."""

    def __init__(self, tmp_path: Path, seconds: float, *args: str):
        self.log = tmp_path / "live.csv"
        self.proc = subprocess.Popen([EXE, "run", KITCHEN, "--input", "udp://127.0.0.1:0", "--robot", "sim",
                                      "--seconds", str(seconds), "-q", "-o", str(self.log), *args],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        assert self.proc.stderr is not None
        self.err = []
        for line in self.proc.stderr:
            self.err.append(line)
            m = re.search(r"udp://127\.0\.0\.1:(\d+) ->", line)
            if m:
                self.port = int(m.group(1))
                break
        else:
            raise AssertionError("".join(self.err))
        self._drain = threading.Thread(target=lambda: self.err.extend(self.proc.stderr or ()), daemon=True)
        self._drain.start()

    def wait(self) -> tuple[int, str, str]:
        out = self.proc.communicate(timeout=120)[0]
        self._drain.join(10)
        return self.proc.returncode, out, "".join(self.err)

    def rows(self) -> list[dict]:
        with open(self.log) as f:
            return list(csv.DictReader(f))


def operator_rows(loops: int) -> list[tuple[float, np.ndarray, float]]:
    """The kitchen recording, `loops` times over (it starts and ends at the same rest pose)."""
    a = np.loadtxt(OPERATOR, delimiter=",", skiprows=1)
    span = a[-1, 0] + 1 / 30
    return [(k * span + r[0], r[1:4], r[4]) for k in range(loops) for r in a]


def followed(rows: list[dict], sent: np.ndarray) -> bool:
    """Every reference of these fresh rows is one of the sent hands (to the log's 6 decimals)."""
    ref = np.array([[float(r[f"ref_{a}"]) for a in "xyz"] for r in rows])
    return bool(np.abs(ref[:, None, :] - sent[None]).max(axis=2).min(axis=1).max() < 2e-6)


@pytest.mark.slow  # afford in a process of its own for a few seconds
def test_the_cli_shows_the_bound_port_and_survives_huge_numbers(tmp_path):
    run = Session(tmp_path, 4.0)
    a = sender()
    to = ("127.0.0.1", run.port)
    a.sendto(message(0.0).replace(b'"x": 0.6', b'"x": ' + b"9" * 401), to)
    a.sendto(message(1e300), to)
    sent = []
    for t, x, g in operator_rows(1)[:60]:
        a.sendto(message(t, x=float(x[0]), y=float(x[1]), z=float(x[2]), gripper=g), to)
        sent.append(x)
        time.sleep(1 / 30)
    code, out, err = run.wait()
    assert code == 0 and "ended: time limit" in out and "Traceback" not in err and "internal error" not in err, err
    assert "refused" in err
    live = [r for r in run.rows() if r["stale"] == "0"]
    assert len(live) > 100 and followed(live, np.array(sent))


def hostile_datagrams(t: float) -> list[bytes]:
    """One round of what an attacker or a broken tracker sends, its times about `t`."""
    return [message(t).replace(b'"t": ' + str(t).encode(), b'"t": ' + b"9" * 401),
            message(1e300), message(t + 1e6), message(t, x=math.nan), message(t, x=1e200), message(t, gripper=7),
            b'{"t": ' + b"[" * 1500 + b"]" * 1500 + b"}", b"\xff" * 3000, b"[1, 2]", b"not json",
            sign(message(t), KEY), message(t + 0.5, pad="a" * (MAX_BYTES - 100)), b"{" * (MAX_BYTES + 200)]


def second_loopback() -> bool:
    try:
        sender(host=OTHER_HOST).close()
        return True
    except OSError:
        return False


OTHER_HOST = "127.0.0.2"  # another source address of the loopback: "another machine", safely
NO_SECOND_LOOPBACK = "the loopback takes no second address (127.0.0.2) here"


@pytest.mark.skipif(not second_loopback(), reason=NO_SECOND_LOOPBACK)
def test_another_host_never_takes_over_even_when_the_input_is_stale(inp):
    tracker, intruder = sender(), sender(host=OTHER_HOST)
    to = ("127.0.0.1", inp.port)
    tracker.sendto(message(1.0), to)
    poll_until(inp, 10.0, 1)
    intruder.sendto(message(2.0, x=0.7), to)
    poll_until(inp, 20.0, 2)  # long stale
    assert inp.bad == 1 and "127.0.0.2" in inp.last_problem and inp.poll(20.0).x[0] == 0.6


@pytest.mark.slow  # 24 s of a live session under hostile datagrams
@pytest.mark.skipif(not second_loopback(), reason=NO_SECOND_LOOPBACK)
def test_a_live_session_under_mixed_hostile_datagrams_holds_safely_and_still_follows_the_tracker(tmp_path):
    run = Session(tmp_path, 24.0)
    tracker, strangers = sender(), [sender(host=OTHER_HOST) for _ in range(3)]
    to = ("127.0.0.1", run.port)
    rng = np.random.default_rng(3)
    sent, at_the_end = [], []
    start = time.monotonic()
    for k, (t, x, g) in enumerate(operator_rows(2)):
        elapsed = time.monotonic() - start
        if elapsed > 22.0:
            break
        tracker.sendto(message(t, x=float(x[0]), y=float(x[1]), z=float(x[2]), gripper=g), to)
        sent.append(x)
        if elapsed > 20.5:
            at_the_end.append(x)
        if elapsed < 20.0:  # the last two seconds: the tracker alone
            for data in hostile_datagrams(t):  # from the tracker's own socket too (a broken tracker)
                (tracker if rng.random() < 0.3 else strangers[k % 3]).sendto(data, to)
            strangers[k % 3].sendto(message(t + 100.0, x=0.7, gripper=1), to)  # a takeover
            for _ in range(20):  # a flood of big ones, 600 a second
                strangers[(k + 1) % 3].sendto(message(t + 1.0, pad="b" * (MAX_BYTES - 100)), to)
        time.sleep(max(0.0, start + (k + 1) / 30 - time.monotonic()))
    code, out, err = run.wait()
    assert code == 0 and "Traceback" not in err and "internal error" not in err, err
    assert "limit violations: 0" in out and "ended: time limit" in out
    refused = re.search(r"input refused: (\d+)", out)
    assert refused and int(refused.group(1)) > 1000, out  # the hostile datagrams did arrive
    rows = run.rows()
    q = np.array([[float(r[f"q{i}"]) for i in range(7)] for r in rows])
    assert np.isfinite(q).all() and max(float(r["qd_frac"]) for r in rows) <= 1.0 + 1e-6
    live = [r for r in rows if r["stale"] == "0"]
    assert followed(live, np.array(sent))  # nothing but the tracker's samples ever drove the arm
    end = [r for r in live if float(r["t"]) > float(live[-1]["t"]) - 1.0]
    assert len(end) > 50 and followed(end, np.array(at_the_end))  # and at the end it still does


@pytest.mark.slow  # builds the IK and runs the loop for a moment, in this process
@pytest.mark.parametrize("key, says", [(False, "any sender, and a sender's address can be forged"),
                                       (True, "holds the key drives the arm")])
def test_an_input_open_to_the_network_warns(tmp_path, capsys, monkeypatch, key_file, key, says):
    # (tests listen on the loopback only: here the loopback plays an address of the network)
    monkeypatch.setattr(udp_input, "is_loopback", lambda host: False)
    args = ["run", KITCHEN, "--input", "udp://127.0.0.1:0", "--robot", "sim", "--no-realtime", "-q",
            "--seconds", "0.2", "-o", str(tmp_path / "l.csv")]
    assert run_guarded(cli, args) == 2  # without --allow-remote
    assert "--allow-remote" in capsys.readouterr().err
    code = run_guarded(cli, [*args, "--allow-remote", *(["--key", str(key_file)] if key else [])])
    err = capsys.readouterr().err
    assert code == 0 and "warning: udp://127.0.0.1:" in err and says in err, err
