"""`viewer[:PORT]`: a hand target to drag and a gripper button in the browser (viser).

Open http://127.0.0.1:PORT (default 8080): the gizmo is the operator's hand in the robot
base frame (x forward, y left, z up [m]), starting where the gripper is; the button opens
and closes the gripper. While no browser is connected the samples age and the loop holds
the arm, so closing the tab is a safe stop. The server listens on the loopback address
only. The same server also shows the arm when `--view` is given (live_view).
"""

from __future__ import annotations

import threading
from typing import Any

import numpy as np

from afford.errors import InputError
from afford.live.operator_source import Sample
from afford.live.realtime import demote_thread

HOST = "127.0.0.1"


def start_server(port: int) -> Any:
    """A viser server on the loopback address, or InputError naming the port."""
    try:
        import viser
    except ImportError:
        raise InputError("the viewer needs viser: pip install viser") from None
    before = set(threading.enumerate())
    try:
        server = viser.ViserServer(host=HOST, port=port, verbose=False)
    except OSError as e:
        raise InputError(f"cannot serve the viewer on {HOST}:{port} ({e}); give another port, "
                         "e.g. --input viewer:8090") from None
    for t in set(threading.enumerate()) - before:  # the server's threads never preempt the loop
        demote_thread(t.native_id)
    return server


class ViewerInput:
    """The gizmo's position and the button's state, fresh while a browser is connected."""

    def __init__(self, start: np.ndarray | None = None, port: int = 8080, server: Any = None):
        self.server = server or start_server(port)
        self.url = f"http://{HOST}:{self.server.get_port()}"
        self.description = f"viewer ({self.url})"
        self.bad, self.last_problem = 0, ""
        x0 = np.array(start if start is not None else (0.65, 0.2, 0.15), dtype=float)
        self._lock = threading.Lock()
        self._clients = 0
        self._gripper = 0.0
        self._last: Sample | None = None
        self.hand = self.server.scene.add_transform_controls(
            "/operator/hand", scale=0.15, disable_rotations=True, position=tuple(x0))
        self.button = self.server.gui.add_button("Close the gripper")
        self.button.on_click(self._toggle)
        self.server.on_client_connect(lambda _c: self._count(+1))
        self.server.on_client_disconnect(lambda _c: self._count(-1))

    def _count(self, d: int) -> None:
        with self._lock:
            self._clients = max(0, self._clients + d)

    def _toggle(self, _event: Any) -> None:
        self._gripper = 1.0 - self._gripper
        self.button.label = "Open the gripper" if self._gripper else "Close the gripper"

    def poll(self, now: float) -> Sample | None:
        if self._clients:
            x = np.asarray(self.hand.position, dtype=float)
            if x.shape == (3,) and np.all(np.isfinite(x)):
                self._last = Sample(x.copy(), self._gripper, now)
            else:
                self.bad += 1
                self.last_problem = "the viewer gave a non-finite hand position"
        return self._last

    @property
    def finished(self) -> bool:
        return False

    def close(self) -> None:
        self.server.stop()
