"""The 3D browser viewer (viser): the robot, the objects, the fixtures, replay and live.

Replay: `afford view SCENE --log LOG.csv` (afford.cli.cmd_view) builds a `World` from the
compiled supervisor, turns the log into `Frame`s (`World.frames`) and plays them on a
`Viewer` with a `Replay` (timeline slider, play/pause, speed). `--export FILE.html|.viser`
writes them through viser's scene serializer (afford.viewer.export).

Live, for a control loop (`afford run --view`)::

    from afford.viewer import LiveView
    live = LiveView(supervisor, scene="scenes/kitchen.yaml", rate=20)  # 8080 or the next free port
    print("viewer at", live.url)
    while running:                       # the 100 Hz control thread
        r = supervisor.step(t, hand, gripper, poses)
        live.publish(r, t, gripper)      # non-blocking: stores the tick, never draws
    live.close()

`LiveView.publish(result, t=None, gripper=0.0)` copies the tick (its state, the three
points, the joints, the intention) and the supervisor's object positions, held offset and
intention probabilities (`supervisor.intent_source.probs`, when the source has them) into
shared memory under a sequence counter, queues the tick's events (bounded, never waiting),
and returns in a few microseconds. The viewer runs in its own process (afford.viewer.live_process, fed through afford.viewer.live_block),
which redraws the latest tick at most `rate` times a second: its drawing never holds the
control loop's GIL, and a fault there never reaches the control loop. `live.url` is the
address (it waits for the viewer process to listen), `live.drawn` the frames drawn,
`live.shown_state` the state last drawn, `live.close()` stops it. The server listens on the
loopback address only, disconnects pages from other sites, and with `hand=True` lets only
the page opened at `live.url` (it carries a token of the session) drive the hand
(afford.viewer.drive_gate); its process ends with the one that started it. `afford bench
--only viewer` measures the tick at 100 Hz without a viewer, with one, and with headless
Chromium connected to it.
"""

from __future__ import annotations

from afford.viewer.app import Replay, Viewer
from afford.viewer.live import LiveView
from afford.viewer.world import Frame, World, frame_from_step

__all__ = ["Frame", "LiveView", "Replay", "Viewer", "World", "frame_from_step"]
