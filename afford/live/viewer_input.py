"""`viewer[:PORT]`: a hand target to drag and a gripper button in afford's 3D viewer.

Open the address `afford run` prints (on 127.0.0.1:PORT; without a port 8080, or the next
free one if taken): the gizmo is the operator's hand in the robot base frame (x forward,
y left, z up [m]), starting where the gripper is; the button opens and closes the gripper.
The address carries a token of the session: only a page opened with it drives, any other
page on the port only watches, and a page from another site is disconnected. While no
driving page is connected the samples age and the loop holds the arm, so closing the tab is
a safe stop. The page is afford's viewer of the running supervisor (the robot, objects,
fixtures, the panel: afford.viewer.live), served by its own process on the loopback address
only; `--view` draws the loop's ticks on the same page.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from afford.errors import InputError
from afford.live.live_types import Sample

RATE = 30.0  # [Hz] the viewer's redraws and hand readings (a tracker's rate)


class ViewerInput:
    """The gizmo's position and the button's state, fresh while a driving page is connected.

    `port`: None for 8080 or the next free one; a port given and taken is refused (InputError).
    """

    def __init__(self, supervisor: Any, scene: str | Path | None = None, port: int | None = None,
                 start: np.ndarray | None = None):
        from afford.viewer.live import LiveView

        self.viewer = LiveView(supervisor, scene=scene, port=port, hand=True, start=start, rate=RATE)
        try:
            self.url = self.viewer.url  # with the session's token: printed, never logged
        except InputError as e:
            self.viewer.close()
            raise InputError(f"--input viewer:{port}: {e}; or give `viewer` alone "
                             "(8080, or the next free port)") from None
        self.description = f"viewer ({self.viewer.address})"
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
