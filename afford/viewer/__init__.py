"""The 3D browser viewer (viser): Baxter, the objects, the fixtures, replay and live.

Replay: `afford view SCENE --log LOG.csv` (afford.cli.cmd_view) builds a `World` from the
compiled supervisor, turns the log into `Frame`s (`World.frames`) and plays them on a
`Viewer` with a `Replay` (timeline slider, play/pause, speed). `--export FILE.html|.viser`
writes them through viser's scene serializer (afford.viewer.export).

Live, for a control loop (`afford run --view`)::

    from afford.viewer import LiveView
    live = LiveView(supervisor, scene="scenes/kitchen.yaml", rate=20, port=8080)
    print("viewer at", live.url)
    while running:                       # the 100 Hz control thread
        r = supervisor.step(t, hand, gripper, poses)
        live.publish(r, t, gripper)      # non-blocking: stores the tick, never draws
    live.close()

`LiveView.publish(result, t=None, gripper=0.0)` keeps a reference to the latest StepResult
(and, in a bounded queue, those with events, so no event is missed between redraws) and
returns in about a microsecond. The viewer's own daemon thread redraws at most `rate` times
a second from the latest tick, reading the supervisor's object positions, held offset and
intention probabilities (`supervisor.intent_source.probs`, when the source has them); a
fault while drawing is dropped there and never reaches the control thread. The server
listens on the loopback address only.
"""

from __future__ import annotations

from afford.viewer.app import LiveView, Replay, Viewer
from afford.viewer.world import Frame, World, frame_from_step

__all__ = ["Frame", "LiveView", "Replay", "Viewer", "World", "frame_from_step"]
