"""The 3D scene in viser: the robot, the objects, every slot's fixture, the three points and trails.

`SceneView.show(frame)` poses everything for one `Frame`; it is called from the viewer's own
thread (replay or live), never from the control loop. Names in the scene tree are built from
the scene's identifiers, which the validator restricts to `[A-Za-z][A-Za-z0-9_]*`.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from afford.constraints import Funnel, Region
from afford.viewer.fixture_mesh import (
    funnel_outline,
    funnel_surface,
    region_box,
    rotation_wxyz,
)
from afford.viewer.world import Frame, World

if TYPE_CHECKING:
    from afford.ik.robot import ArmModel

ACTIVE = (255, 140, 0)  # the fixture that is on
FAINT = (120, 150, 200)  # the others
REF, CREF, EE = (30, 120, 255), (230, 40, 40), (20, 170, 60)
OBJECT = (150, 110, 80)
TRAIL = 300  # points kept per trail (3 s at 100 Hz)
POINT_R = 0.012


class SceneView:
    """Everything drawn in the 3D view of one scene.

    Args:
        server: a viser.ViserServer.
        world: the scene's World.
        shapes: object name -> shape mapping (scene `shape` field) or None; a frame triad
            is drawn for an object without one.
        base_dir: the folder mesh shapes are relative to (the scene file's).
        arm: the teleoperated arm.
        robot: the arm whose robot's meshes are drawn (None: only the points, for tests of the rest).
    """

    def __init__(self, server: Any, world: World, shapes: Mapping[str, Any] | None = None,
                 base_dir: Path | None = None, arm: str = "left", robot: ArmModel | None = None):
        self.server, self.world, self.arm = server, world, arm
        sc = server.scene
        sc.set_up_direction("+z")
        sc.add_grid("/ground", width=2.0, height=2.0, cell_size=0.1, position=_ground(world))
        sc.add_frame("/base", axes_length=0.15, axes_radius=0.004)
        self.robot = None
        if robot is not None:
            from afford.viewer.robot_mesh import RobotVisual

            self.robot = RobotVisual(server, robot)
        self._mark = sc.add_icosphere("/teleop/marker", radius=0.03, color=ACTIVE, opacity=0.35)
        self._mark_label = sc.add_label("/teleop/marker/label", f"teleoperated: {arm} arm" if arm else "tool")
        self._objects: dict[str, Any] = {}
        for obj in world.objects():
            shape = (shapes or {}).get(obj)
            self._objects[obj] = self._add_object(obj, shape, base_dir)
        self._fixtures: dict[str, tuple[Any, ...]] = {}
        self._placed: dict[str, Any] = {}
        self._points = {name: sc.add_icosphere(f"/points/{name}", radius=POINT_R, color=color)
                        for name, color in (("ref", REF), ("cref", CREF), ("ee", EE))}
        self._trails: dict[str, deque[np.ndarray]] = {name: deque(maxlen=TRAIL) for name in self._points}
        self._trail_nodes: dict[str, Any] = {}

    # -- building --------------------------------------------------------------------------

    def _add_object(self, obj: str, shape: Any, base_dir: Path | None) -> Any:
        from afford.viewer.object_shapes import add_shape

        sc = self.server.scene
        root = sc.add_frame(f"/objects/{obj}", show_axes=shape is None, axes_length=0.08,
                            axes_radius=0.003)
        if shape is not None:
            add_shape(sc, f"/objects/{obj}/shape", shape, base_dir, OBJECT)
        sc.add_label(f"/objects/{obj}/label", obj, position=(0.0, 0.0, 0.06))
        return root

    def _draw_fixture(self, key: str, c: Any, active: bool) -> tuple[Any, ...]:
        sc = self.server.scene
        color, opacity = (ACTIVE, 0.55) if active else (FAINT, 0.15)
        name = f"/fixtures/{_safe(key)}"
        if isinstance(c, Funnel):
            v, f = funnel_surface(c)
            surf = sc.add_mesh_simple(f"{name}/surface", v, f, color=color, opacity=opacity,
                                      side="double")
            line = sc.add_line_segments(f"{name}/outline", funnel_outline(c), colors=color,
                                        thickness=3.0 if active else 1.5, thickness_units="screen")
            return surf, line
        if isinstance(c, Region):
            center, wxyz, size = region_box(c)
            box = sc.add_box(f"{name}/box", color=color, dimensions=tuple(size), position=center,
                             wxyz=wxyz, opacity=opacity)
            edges = sc.add_box(f"{name}/edges", color=color, dimensions=tuple(size),
                               position=center, wxyz=wxyz, wireframe=True)
            return box, edges
        return ()

    # -- one frame ------------------------------------------------------------------------

    def show(self, frame: Frame) -> None:
        """Pose everything for one frame."""
        with self.server.atomic():
            if self.robot is not None:
                self.robot.show(frame.q)
            self._mark.position = frame.ee
            for obj, handle in self._objects.items():
                node = next((n for n, o in self.world.object_of.items() if o == obj), None)
                if node is not None and node in frame.objects:
                    pose = self.world.nominal[node]
                    handle.position, handle.wxyz = frame.objects[node], rotation_wxyz(pose[:3, :3])
            self._show_fixtures(frame)
            for name, p in (("ref", frame.ref), ("cref", frame.cref), ("ee", frame.ee)):
                self._points[name].position = p
                trail = self._trails[name]
                if not trail or np.linalg.norm(trail[-1] - p) > 1e-4:
                    trail.append(np.array(p, dtype=np.float32))
                self._draw_trail(name)

    def clear_trails(self) -> None:
        """Forget the trails (on a jump of the replay's timeline)."""
        for trail in self._trails.values():
            trail.clear()

    def _show_fixtures(self, frame: Frame) -> None:
        # redrawn only when a fixture moved with its object or was switched on or off
        active = self.world.slot_of_state.get(frame.state)
        for key in self.world.slots:
            c = self.world.fixture(key, frame.objects)
            now = (tuple(np.round(c.goal, 4)), key == active)
            if self._placed.get(key) == now:
                continue
            for handle in self._fixtures.pop(key, ()):
                handle.remove()
            self._fixtures[key] = self._draw_fixture(key, c, key == active)
            self._placed[key] = now

    def _draw_trail(self, name: str) -> None:
        trail = self._trails[name]
        if len(trail) < 2:
            return
        pts = np.asarray(trail, dtype=np.float32)
        segs = np.stack([pts[:-1], pts[1:]], axis=1)
        color = {"ref": REF, "cref": CREF, "ee": EE}[name]
        handle = self._trail_nodes.get(name)
        if handle is not None:
            handle.points = segs
        else:
            self._trail_nodes[name] = self.server.scene.add_line_segments(
                f"/trails/{name}", segs, colors=color, thickness=2.0, thickness_units="screen")


def _safe(name: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in name)


def _ground(world: World) -> tuple[float, float, float]:
    """Under the objects, 5 cm below the lowest: where the table is (the base, without objects)."""
    points = np.array([pose[:3, 3] for pose in world.nominal.values()]) if world.nominal else np.zeros((1, 3))
    x, y = points[:, :2].mean(axis=0)
    return float(x), float(y), float(points[:, 2].min() - (0.05 if world.nominal else 0.0))
