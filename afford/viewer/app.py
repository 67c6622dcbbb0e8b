"""The viewer: a viser server with the 3D scene and the panel, in replay or in live mode.

Replay (`Replay`) shows a simulate log with a timeline slider, play/pause and speed. Live
mode (afford.viewer.live.LiveView) runs a Viewer in its own process.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from afford.errors import InputError
from afford.ik.reach import reach_bound
from afford.ik.spec_arm import arm_model_of
from afford.viewer.camera import start_camera
from afford.viewer.drive_gate import DriveGate
from afford.viewer.panel import EVENTS_SHOWN, Panel
from afford.viewer.scene_view import TRAIL, SceneView
from afford.viewer.world import Frame, World

HOST = "127.0.0.1"  # loopback only: the viewer is for the operator's own machine
DEFAULT_PORT = 8080
SPEEDS = ("0.25", "0.5", "1", "2", "4")


class Viewer:
    """A viser server showing one scene.

    Args:
        world: the scene's World; title: a line for the panel.
        shapes: object name -> scene shape (or None); base_dir: the scene file's folder.
        arm: the teleoperated arm (of a two-armed robot); robot: draw the robot's meshes.
        host, port: where the server listens (loopback by default; a busy port is
            replaced by the next free one, see `url`, unless `exact_port`: then refused,
            InputError).
        token: the session token a page must present to drive (afford.viewer.drive_gate);
            None: no page drives. Pages from other sites are disconnected either way.
    """

    def __init__(self, world: World, title: str = "", shapes: Mapping[str, Any] | None = None,
                 base_dir: Path | None = None, arm: str = "left", robot: bool = True,
                 host: str = HOST, port: int = DEFAULT_PORT, exact_port: bool = False,
                 token: str | None = None):
        import viser

        self.world, self.title = world, title
        self.server = viser.ViserServer(host=host, port=port, verbose=False)
        if exact_port and self.server.get_port() != port:  # viser moved on to the next free port
            self.server.stop()
            raise InputError(f"port {port} on {host} is taken (another program listens there); "
                             "stop it or choose another port")
        self.gate = DriveGate(self.server, host, token)  # before anything is drawn
        self.arm_model = arm_model_of(world.spec, arm or None)  # the arm the view shows (drawn or not)
        camera = start_camera(world, reach_bound(self.arm_model))
        self.server.initial_camera.position, self.server.initial_camera.look_at = camera
        self.view = SceneView(self.server, world, shapes, base_dir, arm, self.arm_model if robot else None)
        self.state_label = self.server.scene.add_label(
            "/hud/state", "", position=(0.2, 0.0, 0.75), font_screen_scale=1.3)
        self.panel = Panel(self.server, world, title)
        self._lock = threading.Lock()  # one drawer at a time (slider callback, player thread)

    @property
    def url(self) -> str:
        return f"http://{self.server.get_host()}:{self.server.get_port()}/"

    def show(self, frame: Frame, trails: Mapping[str, Any] | None = None) -> None:
        """Draw one frame (trails: name -> points, to replace the running trails)."""
        with self._lock:
            if trails is not None:
                self.view.clear_trails()
                for name, pts in trails.items():
                    self.view._trails[name].extend(np.asarray(pts, dtype=np.float32))
            self.view.show(frame)
            aim = f"   intention {frame.intent}" if frame.intent else ""
            self.state_label.text = f"{frame.state}{aim}"  # the time is the panel's (one clock)
            self.panel.show(frame)

    def stop(self) -> None:
        self.server.stop()


class Replay:
    """A log on the viewer: timeline slider, play/pause, speed.

    Args:
        viewer: the Viewer; frames: the log's frames (World.frames).
        fps: redraws per second while playing.
    """

    def __init__(self, viewer: Viewer, frames: list[Frame], fps: float = 30.0):
        self.viewer, self.frames, self.fps = viewer, frames, fps
        self.t = np.array([f.t for f in frames])
        self._with_events = np.array([k for k, f in enumerate(frames) if f.events], dtype=int)
        self.k = 0
        gui = viewer.server.gui
        with gui.add_folder("replay"):
            self.slider = gui.add_slider("time [s]", min=float(self.t[0]), max=float(self.t[-1]),
                                         step=0.01, initial_value=float(self.t[0]))
            self.play = gui.add_checkbox("play", initial_value=False)
            self.speed = gui.add_dropdown("speed", SPEEDS, initial_value="1")
        self._setting = False
        self.slider.on_update(lambda _: None if self._setting else self.goto(self.slider.value))
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="afford-replay", daemon=True)
        self.goto(float(self.t[0]))

    def start(self) -> None:
        self._thread.start()

    def goto(self, t: float) -> None:
        """Show the last tick at or before t, the trails of the ticks before it, and its events."""
        k = max(0, int(np.searchsorted(self.t, t, side="right")) - 1)
        a = max(0, k - TRAIL + 1)
        trails = {"ref": [f.ref for f in self.frames[a:k + 1]],
                  "cref": [f.cref for f in self.frames[a:k + 1]],
                  "ee": [f.ee for f in self.frames[a:k + 1]]}
        panel = self.viewer.panel
        panel.clear_events()
        upto = int(np.searchsorted(self._with_events, k, side="right"))
        for j in self._with_events[max(0, upto - EVENTS_SHOWN):upto]:  # the last few only
            panel.note_events(self.frames[int(j)])
        self.k = k
        self.viewer.show(self.frames[k], trails)

    def _run(self) -> None:
        last = time.monotonic()
        while not self._stop.wait(1.0 / self.fps):
            now = time.monotonic()
            if self.play.value:
                t = float(self.slider.value) + (now - last) * float(self.speed.value)
                if t >= self.t[-1]:
                    t = float(self.t[-1])
                    self.play.value = False  # type: ignore[misc]  # viser's handles take values
                self.seek(t)
            last = now

    def seek(self, t: float) -> None:
        """Move the slider to t (without its callback) and show that tick."""
        t = min(max(float(t), float(self.t[0])), float(self.t[-1]))
        self._setting = True
        try:
            self.slider.value = round(t, 2)  # type: ignore[misc]
        finally:
            self._setting = False
        self.goto(t)

    def stop(self) -> None:
        self._stop.set()


def scene_shapes(scene: str | Path) -> tuple[dict[str, Any], Path]:
    """Object name -> shape of a scene file (objects without one left out), and its folder.

    Compiled artefacts (supervisor.json, supervisor.py) carry no shapes: none then.
    """
    import afford

    folder = Path(scene).resolve().parent
    if Path(scene).suffix.lower() not in (".yaml", ".yml", ".afford"):
        return {}, folder
    s = afford.load_scene(str(scene))
    shapes = {o.name: o.shape for o in s.objects if getattr(o, "shape", None) is not None}
    return shapes, folder
