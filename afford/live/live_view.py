"""`afford run --view`: the gripper, the references and the objects in the browser (viser).

The loop hands each tick's result over by a few float writes into memory shared with the
viewer's own process (viewer_process), which sends the newest to the browser at most 30
times a second, so the view never delays a tick. Shown: the gripper (blue), the constrained
reference the IK follows (green), the operator's reference (orange), the scene's objects
(grey) and the state. (The full Baxter model is drawn by afford's viewer, `afford view`.)
"""

from __future__ import annotations

from typing import Any

from afford.live.viewer_process import ViewerProcess

PORT = 8080


class LiveView:
    """Shows a supervisor's ticks; reuses the viewer input's process when there is one."""

    def __init__(self, sup: Any, viewer: ViewerProcess | None = None, port: int = PORT):
        self._own = viewer is None
        self.viewer = viewer or ViewerProcess(sup.ee, dict(sup.objects), list(sup.spec.by_name), port=port)
        self.url = self.viewer.url

    def update(self, r: Any) -> None:
        self.viewer.show(r)

    def close(self) -> None:
        if self._own:
            self.viewer.close()
