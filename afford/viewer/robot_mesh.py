"""The robot's meshes in the viewer: viser's ViserUrdf on the arm's URDF (example-robot-data's, or a scene's).

yourdfpy reads the URDF (`package://NAME/...` resolved against example-robot-data's share folder,
or beside the URDF) and its meshes through trimesh (pycollada for `.DAE`); ViserUrdf puts them in
the viser scene under one frame per joint and poses them for a configuration. A `.DAE` is read
once and kept in the user's cache as GLB (pycollada is slow). The teleoperated arm follows the
log's or the tick's joints; another arm of the robot rests at its home posture, every other
joint (the gripper's) at zero, or the nearest of its limits.
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

import numpy as np

from afford.errors import IKError
from afford.ik.robot import ArmModel, urdf_file
from afford.robots import arms_of, robot_data
from afford.user_cache import converted_mesh

PACKAGE = "package://"
CACHE_VERSION = "glb1"  # part of every cache key: a new way of converting never reads an old file


class RobotVisual:
    """The robot's whole-body visual model, drawn in a viser server under `root`.

    Args:
        server: the viser.ViserServer to draw in.
        arm: the teleoperated arm's model (its robot's URDF, its joints).

    Raises:
        IKError: the URDF, its meshes or trimesh's DAE reader are missing.
    """

    def __init__(self, server: Any, arm: ArmModel, root: str = "/robot"):
        from viser.extras import ViserUrdf

        self.arm = arm
        self.urdf = _urdf(str(urdf_file(arm)))
        server.scene.add_frame(root, show_axes=False)
        self.view = ViserUrdf(server, self.urdf, root_node_name=root)
        for mesh in getattr(self.view, "_meshes", ()):  # ViserUrdf takes no shadow options
            mesh.cast_shadow, mesh.receive_shadow = False, False  # ~40 shadowed meshes: a slow page
        names = list(self.view.get_actuated_joint_names())
        missing = [j for j in arm.joint_names if j not in names]
        if missing:
            raise IKError(f"the URDF's visual model has no joint {missing[0]!r}")
        self._idx = [names.index(j) for j in arm.joint_names]
        self.cfg = np.clip(np.zeros(len(names)), *_limits(self.urdf, names))
        for other in arms_of(arm.name) if arm.arm else ():
            if other != arm.arm:
                rest = robot_data(arm.name, other)
                self.cfg[[names.index(j) for j in rest.joints]] = rest.home
        self._shown: np.ndarray | None = None
        self.show(arm.home)

    def show(self, q_arm: np.ndarray) -> None:
        """Pose the meshes for the teleoperated arm's joints (nothing to do if they are still)."""
        q = np.asarray(q_arm, dtype=float)
        if self._shown is not None and np.array_equal(q, self._shown):
            return  # ViserUrdf recomputes every joint's frame: a held arm costs nothing
        self.cfg[self._idx] = q
        self.view.update_cfg(self.cfg)
        self._shown = q.copy()


def _limits(urdf: Any, names: list[str]) -> tuple[np.ndarray, np.ndarray]:
    lo, hi = np.full(len(names), -np.inf), np.full(len(names), np.inf)
    for k, name in enumerate(names):
        limit = getattr(urdf.joint_map[name], "limit", None)
        if limit is not None and limit.lower is not None and limit.upper is not None and limit.lower <= limit.upper:
            lo[k], hi[k] = limit.lower, limit.upper
    return lo, hi


@functools.lru_cache(maxsize=4)
def _urdf(path: str) -> Any:
    try:
        import yourdfpy
    except ImportError as e:
        raise IKError(f"the robot's meshes need yourdfpy ({e})") from None
    urdf = Path(path)
    try:
        return yourdfpy.URDF.load(str(urdf), build_scene_graph=True, load_meshes=True, force_mesh=True,
                                  filename_handler=functools.partial(_mesh_file, urdf=urdf))
    except (OSError, ValueError) as e:
        raise IKError(f"cannot read the robot's URDF {urdf} ({e})") from None


def _mesh_file(fname: str, urdf: Path) -> str:
    """The file yourdfpy reads for a mesh URI: a `.DAE` through its GLB copy in the cache."""
    path = _resolved(fname, urdf)
    if not path.is_file():
        raise IKError(f"the robot's mesh {fname} is not found (looked for {path})")
    if path.suffix.lower() != ".dae":
        return str(path)
    try:
        return str(converted_mesh(path, "glb", process=False, version=CACHE_VERSION))
    except ValueError as e:
        raise IKError(f"cannot load the mesh {path} ({e}); `.DAE` meshes need pycollada") from None
    except OSError:
        return str(path)  # no writable cache: yourdfpy reads the file itself, again next time


def _resolved(fname: str, urdf: Path) -> Path:
    """`package://PKG/rest`: PKG/rest in example-robot-data's share folder (PKG is its own name
    there), else rest beside the URDF's package folder; a plain name is relative to the URDF."""
    if not fname.startswith(PACKAGE):
        return urdf.parent / fname
    rest = fname[len(PACKAGE):]
    for parent in urdf.parents:
        if (parent / rest).is_file():
            return parent / rest
        pkg, _, inner = rest.partition("/")
        if parent.name == pkg and (parent / inner).is_file():
            return parent / inner
    return urdf.parent / rest
