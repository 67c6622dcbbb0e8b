"""`viewer[:PORT]`: a hand target to drag and a gripper button in the browser (viser).

Open http://127.0.0.1:PORT (default 8080): the gizmo is the operator's hand in the robot
base frame (x forward, y left, z up [m]), starting where the gripper is; the button opens
and closes the gripper. While no browser is connected the samples age and the loop holds
the arm, so closing the tab is a safe stop. The server runs in its own process
(viewer_process) on the loopback address only; `--view` shows the arm on the same page.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from afford.live.operator_source import Sample
from afford.live.viewer_process import ViewerProcess


class ViewerInput:
    """The gizmo's position and the button's state, fresh while a browser is connected."""

    def __init__(self, start: np.ndarray | None = None, port: int = 8080, objects: dict | None = None,
                 states: list | None = None):
        x0 = np.array(start if start is not None else (0.65, 0.2, 0.15), dtype=float)
        self.viewer = ViewerProcess(x0, objects or {}, states or [], port=port, hand=True)
        self.url = self.viewer.url
        self.description = f"viewer ({self.url})"
        self.bad, self.last_problem = 0, ""
        self._last: Sample | None = None

    def poll(self, now: float) -> Sample | None:
        h = self.viewer.hand()
        if h is not None and h[2] > 0:
            x, g, _ = h
            if np.all(np.isfinite(x)) and 0.0 <= g <= 1.0:
                self._last = Sample(x, g, now)
            else:
                self.bad += 1
                self.last_problem = "the viewer gave a non-finite hand position"
        return self._last

    @property
    def finished(self) -> bool:
        return not self.viewer.alive and self._last is None

    def close(self) -> None:
        self.viewer.close()

    def show(self, r: Any) -> None:
        self.viewer.show(r)
