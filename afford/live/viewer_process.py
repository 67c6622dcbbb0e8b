"""The viewer's own process: viser serves the browser there, so the loop shares no lock with it.

A viser server in the loop's process holds the interpreter lock while it serialises and
sends; a loop waking at its deadline then waits for it (measured: most ticks late with a
browser connected). Here the server runs in a child process at ordinary scheduling, and the
two sides share a small block of floats: the loop writes each tick's gripper, references
and state; the child writes the dragged hand, the gripper button and the browser count.
Each side's fields are guarded by a sequence number (odd while writing), so no read is torn.
"""

from __future__ import annotations

import logging
import multiprocessing as mp
import os
import sys
import time
from typing import Any

import numpy as np

from afford.errors import InputError

HOST = "127.0.0.1"
RATE = 30.0  # [Hz] browser updates
# the shared block: the child's fields, then the loop's
H_SEQ, H_X, H_GRIP, H_CLIENTS = 0, 1, 4, 5
T_SEQ, T_EE, T_CREF, T_REF, T_HOLD, T_STATE = 6, 7, 10, 13, 16, 17
SIZE = 18
START_TIMEOUT = 60.0  # [s] importing viser and binding the port


def _child(shared: Any, conn: Any, port: int, start: tuple, objects: dict, states: list, hand: bool) -> None:
    if hasattr(os, "sched_setscheduler"):
        try:  # the parent may run SCHED_FIFO; the viewer must never preempt it
            os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
        except OSError:
            pass
    # the parent's terminal is the loop's: no banner, no handshake tracebacks of probing browsers
    sys.stdout = open(os.devnull, "w")  # noqa: SIM115 -- for the child's whole life
    logging.getLogger("websockets").setLevel(logging.CRITICAL)
    try:
        import viser

        server = viser.ViserServer(host=HOST, port=port, verbose=False)
    except Exception as e:
        conn.send(("error", f"{type(e).__name__}: {e}"))
        return
    conn.send(("ok", server.get_port()))
    scene = server.scene
    for node, p in objects.items():
        scene.add_box(f"/objects/{node}", color=(150, 150, 150), dimensions=(0.06, 0.06, 0.06), position=p)
        scene.add_label(f"/objects/{node}/name", node, position=(0.0, 0.0, 0.06))
    ee = scene.add_icosphere("/arm/gripper", radius=0.02, color=(40, 90, 230), position=start)
    cref = scene.add_icosphere("/arm/constrained", radius=0.012, color=(40, 180, 60), position=start)
    ref = scene.add_icosphere("/arm/reference", radius=0.01, color=(240, 140, 30), position=start)
    text = server.gui.add_markdown("")
    grip = {"closed": 0.0}
    gizmo: Any = None
    button: Any = None

    def toggle(_event: Any = None) -> None:
        grip["closed"] = 1.0 - grip["closed"]
        button.label = "Open the gripper" if grip["closed"] else "Close the gripper"

    if hand:
        gizmo = scene.add_transform_controls("/operator/hand", scale=0.15, disable_rotations=True, position=start)
        button = server.gui.add_button("Close the gripper")
        button.on_click(toggle)

    seen = -1.0
    while True:
        if conn.poll(1.0 / RATE):
            msg = conn.recv()
            if msg == "stop":
                break
            if msg[0] == "hand" and gizmo is not None:  # the server side of a drag (tests, scripts)
                gizmo.position = msg[1]
            elif msg[0] == "click" and button is not None:
                toggle()
            conn.send("done")
        s = shared[H_SEQ]
        shared[H_SEQ] = s + 1  # odd: writing
        if gizmo is not None:
            shared[H_X:H_X + 3] = [float(v) for v in gizmo.position]
        shared[H_GRIP] = grip["closed"]
        shared[H_CLIENTS] = float(len(server.get_clients()))
        shared[H_SEQ] = s + 2
        t = shared[T_SEQ]
        if t != seen and int(t) % 2 == 0:
            vals = shared[T_EE:SIZE]
            if shared[T_SEQ] == t:
                seen = t
                with server.atomic():
                    ee.position, cref.position, ref.position = tuple(vals[0:3]), tuple(vals[3:6]), tuple(vals[6:9])
                k = int(vals[10])
                text.content = f"**{states[k] if 0 <= k < len(states) else '?'}**" + (" — holding" if vals[9] else "")
    server.stop()


class ViewerProcess:
    """Starts the child and waits until it serves; `hand=True` adds the gizmo and the button."""

    def __init__(self, start: np.ndarray, objects: dict, states: list, port: int = 8080, hand: bool = False):
        ctx = mp.get_context("spawn")  # a fresh interpreter: no copy of the loop's threads or locks
        self.shared = ctx.Array("d", SIZE, lock=False)
        self.shared[H_X:H_X + 3] = [float(v) for v in start]
        self._states = {name: i for i, name in enumerate(states)}
        self._conn, child = ctx.Pipe()
        start_t = tuple(float(v) for v in start)
        objs = {str(k): tuple(float(v) for v in p) for k, p in objects.items()}
        self._proc = ctx.Process(target=_child, args=(self.shared, child, port, start_t, objs, list(states), hand),
                                 name="afford-viewer", daemon=True)
        self._proc.start()
        if not self._conn.poll(START_TIMEOUT):
            self.close()
            raise InputError(f"the viewer did not start within {START_TIMEOUT:.0f} s")
        status, value = self._conn.recv()
        if status != "ok":
            self.close()
            raise InputError(f"cannot serve the viewer on {HOST}:{port} ({value}); give another port, "
                             "e.g. --input viewer:8090")
        self.url = f"http://{HOST}:{value}"
        self._seq = 0.0

    def hand(self) -> tuple[np.ndarray, float, int] | None:
        """(hand (3,), gripper, browsers connected), or None while the child is writing."""
        sh = self.shared
        s = sh[H_SEQ]
        if int(s) % 2:
            return None
        x = np.array(sh[H_X:H_X + 3])
        g, n = sh[H_GRIP], int(sh[H_CLIENTS])
        return (x, g, n) if sh[H_SEQ] == s else None

    def show(self, r: Any) -> None:
        """One tick's result for the browser (a few float writes)."""
        sh = self.shared
        self._seq += 1
        sh[T_SEQ] = self._seq  # odd: writing
        sh[T_EE:T_REF + 3] = [*r.ee, *r.constrained, *r.reference]
        sh[T_HOLD] = 1.0 if r.hold else 0.0
        sh[T_STATE] = float(self._states.get(r.state, -1))
        self._seq += 1
        sh[T_SEQ] = self._seq

    def command(self, *msg: Any) -> None:
        """("hand", (x, y, z)) moves the target as a drag does; ("click",) presses the button."""
        self._conn.send(msg)
        if not self._conn.poll(5.0):
            raise RuntimeError("the viewer process did not answer")
        self._conn.recv()

    @property
    def alive(self) -> bool:
        return self._proc.is_alive()

    def close(self) -> None:
        if self._proc.is_alive():
            try:
                self._conn.send("stop")
            except OSError:
                pass
            self._proc.join(timeout=5.0)
        if self._proc.is_alive():
            self._proc.terminate()
            self._proc.join(timeout=5.0)


def wait_for_browser(view: ViewerProcess, timeout: float) -> bool:
    """True once a browser is connected (for tests and the bench)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        h = view.hand()
        if h is not None and h[2] > 0:
            return True
        time.sleep(0.1)
    return False
