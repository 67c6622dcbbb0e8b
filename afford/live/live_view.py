"""`afford run --view`: the gripper, the references and the objects in the browser (viser).

The loop hands each tick's result over by one assignment; a thread of the view sends the
newest to the browser at most RATE times a second, so the view never delays a tick. Shown:
the gripper (blue), the constrained reference the IK follows (green), the operator's
reference (orange), the scene's objects (grey) and the state with the live figures.
(The full Baxter model is drawn by afford's viewer, `afford view`.)
"""

from __future__ import annotations

import threading
from typing import Any

from afford.live.realtime import demote_thread
from afford.live.viewer_input import HOST, start_server

RATE = 30.0  # [Hz] browser updates
PORT = 8080


class LiveView:
    def __init__(self, sup: Any, server: Any = None, port: int = PORT):
        self._own = server is None
        self.server = server or start_server(port)
        self.url = f"http://{HOST}:{self.server.get_port()}"
        scene = self.server.scene
        for node, p in sup.objects.items():
            scene.add_box(f"/objects/{node}", color=(150, 150, 150), dimensions=(0.06, 0.06, 0.06),
                          position=tuple(float(v) for v in p))
            scene.add_label(f"/objects/{node}/name", node, position=(0.0, 0.0, 0.06))
        self._ee = scene.add_icosphere("/arm/gripper", radius=0.02, color=(40, 90, 230), position=tuple(sup.ee))
        self._cref = scene.add_icosphere("/arm/constrained", radius=0.012, color=(40, 180, 60), position=tuple(sup.ee))
        self._ref = scene.add_icosphere("/arm/reference", radius=0.01, color=(240, 140, 30), position=tuple(sup.ee))
        self._text = self.server.gui.add_markdown(f"**{sup.state}**")
        self._latest: Any = None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._push, name="live-view", daemon=True)
        self._thread.start()

    def update(self, r: Any) -> None:
        """Called by the loop every tick: keep the newest result (one assignment)."""
        self._latest = r

    def _push(self) -> None:
        demote_thread()  # ordinary scheduling: the browser waits, the loop does not
        shown = None
        while not self._stop.wait(1.0 / RATE):
            r = self._latest
            if r is None or r is shown:
                continue
            shown = r
            with self.server.atomic():
                self._ee.position = tuple(float(v) for v in r.ee)
                self._cref.position = tuple(float(v) for v in r.constrained)
                self._ref.position = tuple(float(v) for v in r.reference)
            self._text.content = f"**{r.state}**" + (" — holding" if r.hold else "")

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=1.0)
        if self._own:
            self.server.stop()
