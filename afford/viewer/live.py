"""Live mode: a running Supervisor on the viewer, drawn by another process.

The control loop's only call is `LiveView.publish(result, t, gripper)`: it writes the tick
into a block of shared memory under a sequence counter (a seqlock: the counter is odd while
a write is under way) and returns, a few microseconds, no lock, no pickling. Events, which
are rare, go through a bounded queue so none is lost between redraws. The viewer process
(viser, pinocchio's forward kinematics for the meshes, the panel) reads the latest tick at
most `rate` times a second. Because it is a separate process, its drawing never holds the
control loop's GIL: a viewer thread inside the control process would stall the tick for
the interpreter's switch interval (5 ms) whenever it draws. The viewer process ends with the
process that started it, even one killed without a chance to stop it.
"""

from __future__ import annotations

import math
import multiprocessing as mp
import queue
import time
from pathlib import Path
from typing import Any

import numpy as np

from afford.errors import InputError
from afford.viewer.app import DEFAULT_PORT
from afford.viewer.drive_gate import drive_url, new_token
from afford.viewer.live_block import BlockLayout, seq_copy, seq_write
from afford.viewer.live_process import serve
from afford.viewer.world import World

HOST = "127.0.0.1"
START_TIMEOUT = 120.0  # [s] for the viewer process to listen (loading the robot's meshes on a busy machine)
EVENTS_QUEUED = 256  # events waiting for the viewer at most; beyond, the oldest are dropped
CHANGES_QUEUED = 64  # object state changes (with why) waiting for the viewer at most


def _shared_count(name: str, doc: str) -> property:
    """A read-only property: the integer in the shared value `name` of the viewer process."""
    return property(lambda self: int(getattr(self, name).value), doc=doc)


class LiveView:
    """The viewer of a running Supervisor (the live loop's `afford run --view`).

    >>> live = LiveView(sup, scene="scenes/kitchen.yaml")        # doctest: +SKIP
    >>> r = sup.step(t, hand, gripper); live.publish(r, t, gripper)   # doctest: +SKIP
    >>> live.close()                                             # doctest: +SKIP

    Args:
        supervisor: the running afford.Supervisor; its spec, object positions, held offset,
            object states (`object_states`, and `world.changes` for why they changed) and
            intention probabilities (`intent_source.probs`, when the source has them) are
            read by `publish`, in the control thread.
        scene: the scene file, for the objects' shapes (optional).
        rate: redraws per second, at most.
        host, port: where the viewer listens (loopback). A port given and taken is refused
            (`url` raises InputError); none given: 8080, or the next free one if taken.
        robot: draw the robot's meshes.
        hand: add the operator's hand target (a gizmo to drag, starting at `start`, by
            default the gripper) and a gripper button, read back by `hand()`: the
            `afford run --input viewer` input. Only a page opened at `url`, which carries
            a token of this session, drives them; other pages on the same address watch.
    """

    def __init__(self, supervisor: Any, scene: str | Path | None = None, rate: float = 20.0,
                 host: str = HOST, port: int | None = None, robot: bool = True, hand: bool = False,
                 start: np.ndarray | None = None):
        self.sup = supervisor
        self.world = World(supervisor.spec)
        self.layout = BlockLayout(self.world, len(supervisor.q))
        ctx = mp.get_context("spawn")  # no fork of a process that may hold threads and locks
        self._block = ctx.Array("d", self.layout.size, lock=False)
        self._buf = np.frombuffer(self._block, dtype=np.float64)
        self._buf[:] = math.nan
        self._buf[0] = 0.0
        self._row = np.zeros(self.layout.size - 1)
        self._events: Any = ctx.Queue(EVENTS_QUEUED)
        self._changes: Any = ctx.Queue(CHANGES_QUEUED)
        self._changes_sent = 0
        self._shown = ctx.Value("i", -1, lock=False)  # state index last drawn (for tests)
        self._shown_world = ctx.Array("i", [-1] * max(1, len(self.layout.stateful)), lock=False)
        self._drawn = ctx.Value("l", 0, lock=False)
        self._clients = ctx.Value("i", 0, lock=False)  # browsers connected
        self._drivers = ctx.Value("i", 0, lock=False)  # of them, the ones that drive the hand
        self._refused = ctx.Value("l", 0, lock=False)  # foreign pages and watchers' drive messages
        self._token = new_token() if hand else None
        self._host, self._asked_port = host, port
        self._url: Any = ctx.Queue(1)
        self._stop = ctx.Event()
        # the browser's side, written by the viewer process under its own sequence counter:
        # [seq, hand x, y, z, gripper]
        x0 = np.asarray(supervisor.ee if start is None else start, dtype=float)
        self._hand_block = ctx.Array("d", [0.0, *(float(v) for v in x0), 0.0], lock=False)
        self._hand = np.frombuffer(self._hand_block, dtype=np.float64)
        self._commands: Any = ctx.Queue(8)
        self._applied = ctx.Value("l", 0, lock=False)
        self._node_index = {n: i for i, n in enumerate(self.layout.nodes)}
        self._state_index = {s: i for i, s in enumerate(self.layout.states)}
        self._world_index = {o: {st: i for i, st in enumerate(self.world.stateful[o])}
                             for o in self.layout.stateful}
        self._proc = ctx.Process(
            target=serve, name="afford-live-view", daemon=True,
            args=(supervisor.spec, supervisor.arm, len(supervisor.q), None if scene is None else str(scene), rate,
                  host, port, self._token, robot, self._block, self._events, self._changes, self._shown,
                  self._shown_world, self._drawn,
                  self._clients, self._drivers, self._refused, self._url, self._stop,
                  (tuple(float(v) for v in x0) if hand else None), self._hand_block, self._commands,
                  self._applied))
        self._proc.start()
        self._port: int | None = None
        self._refusal = ""  # why the viewer process did not listen

    @property
    def port(self) -> int:
        """The port the viewer listens on (waits for the viewer process to listen); InputError
        if the port asked for is taken."""
        end = time.monotonic() + START_TIMEOUT
        while self._port is None:
            if self._refusal:
                raise InputError(self._refusal)
            try:
                said = self._url.get(timeout=0.2)
            except queue.Empty:
                if not self._proc.is_alive() or time.monotonic() > end:
                    raise RuntimeError("the viewer process did not start") from None
                continue
            if said[0] == "refused":
                self._refusal = str(said[1])
            else:
                self._port = int(said[1])
        return self._port

    @property
    def address(self) -> str:
        """The viewer's address: a page opened here watches."""
        return f"http://{self._host}:{self.port}/"

    @property
    def url(self) -> str:
        """The page to open: with the hand, the address that drives it (it carries the
        session's token: only for the operator's eyes); without, `address`."""
        return self.address if self._token is None else drive_url(self._host, self.port, self._token)

    @property
    def notice(self) -> str:
        """What to say beside `url`: that it drives (keep it to yourself), that the default
        port was taken and the viewer took the next free one; "" for nothing."""
        said = ["only this address drives the hand; other pages watch"] if self._token else []
        if self._asked_port is None and self.port != DEFAULT_PORT:
            said.append(f"port {DEFAULT_PORT} was taken: the next free one")
        return "; ".join(said)

    drawn = _shared_count("_drawn", "Frames the viewer has drawn.")
    clients = _shared_count("_clients", "Browsers connected to the viewer.")
    drivers = _shared_count("_drivers", "Browsers connected that drive the hand (opened at `url`, "
                                        "with the token).")
    refused = _shared_count("_refused", "Pages from other sites disconnected, and drive messages "
                                        "from watching pages ignored.")

    @property
    def shown_state(self) -> str | None:
        """The supervisor state in the last frame drawn."""
        k = int(self._shown.value)
        return self.layout.states[k] if 0 <= k < len(self.layout.states) else None

    @property
    def shown_object_states(self) -> dict[str, str]:
        """The object states in the last frame drawn (stateful object -> state)."""
        out = {}
        for i, obj in enumerate(self.layout.stateful):
            k = int(self._shown_world[i])
            if 0 <= k < len(self.world.stateful[obj]):
                out[obj] = self.world.stateful[obj][k]
        return out

    @property
    def alive(self) -> bool:
        """The viewer process runs."""
        return self._proc.is_alive()

    def wait_for_browser(self, timeout: float) -> bool:
        """True once a browser is connected, within `timeout` seconds (tests, the bench)."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if self.clients > 0:
                return True
            time.sleep(0.1)
        return False

    def hand(self) -> tuple[np.ndarray, float, int] | None:
        """(hand target (3,) [m, base], gripper 0/1, browsers connected that drive) from the
        viewer's hand gizmo and button, or None while the viewer process is writing them."""
        h = seq_copy(self._hand)
        return None if h is None else (h[1:4], float(h[4]), self.drivers)

    def command(self, *msg: Any) -> None:
        """("hand", (x, y, z)) moves the hand target as a drag does; ("click",) presses the
        gripper button as a click does (tests, scripts). Returns once the viewer applied it."""
        done = int(self._applied.value)
        self._commands.put(msg, timeout=5.0)
        end = time.monotonic() + 10.0
        while int(self._applied.value) <= done:
            if time.monotonic() > end or not self._proc.is_alive():
                raise RuntimeError("the viewer process did not apply the command")
            time.sleep(0.01)

    def publish(self, result: Any, t: float | None = None, gripper: float = 0.0) -> None:
        """Hand one tick's StepResult to the viewer; never blocks, never draws."""
        sup, L, row = self.sup, self.layout, self._row
        when = time.monotonic() if t is None else float(t)
        s = L.slices
        row[0], row[1] = when, gripper
        row[2] = self._state_index.get(result.state, -1)
        row[3] = self._node_index.get(result.intent, -1) if result.intent else -1
        row[s["ref"].start - 1:s["ref"].stop - 1] = result.reference
        row[s["cref"].start - 1:s["cref"].stop - 1] = result.constrained
        row[s["ee"].start - 1:s["ee"].stop - 1] = result.ee
        row[s["q"].start - 1:s["q"].stop - 1] = result.q
        row[s["offset"].start - 1:s["offset"].stop - 1] = sup.held_offset
        o = s["objects"].start - 1
        objects = sup.objects
        for i, node in enumerate(L.nodes):
            p = objects.get(node)
            if p is not None:
                row[o + 3 * i:o + 3 * i + 3] = p
        probs = getattr(sup.intent_source, "probs", None)
        p0 = s["probs"].start - 1
        for i, node in enumerate(L.nodes):
            row[p0 + i] = probs.get(node, math.nan) if probs else math.nan
        w0, now_states = s["world"].start - 1, sup.object_states
        for i, obj in enumerate(L.stateful):
            row[w0 + i] = self._world_index[obj].get(now_states.get(obj, ""), -1)
        changes = sup.world.changes
        if self._changes_sent > len(changes):  # the supervisor was reset
            self._changes_sent = 0
        while self._changes_sent < len(changes):  # rare: an effect or an observation
            try:
                self._changes.put_nowait(changes[self._changes_sent])
            except queue.Full:
                pass  # the panel misses why; the state itself is in the block
            self._changes_sent += 1
        seq_write(self._buf, row)
        if result.events:
            for e in result.events:
                try:
                    self._events.put_nowait((when, str(e), e.reason))
                except queue.Full:
                    pass  # the viewer is far behind: the panel misses an event, the loop does not wait

    def close(self) -> None:
        """Stop the viewer process."""
        self._stop.set()
        self._proc.join(timeout=10)
        if self._proc.is_alive():
            self._proc.terminate()
            self._proc.join(timeout=5)
