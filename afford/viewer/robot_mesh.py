"""Baxter's meshes in the viewer: viser's ViserUrdf on the URDF of example-robot-data.

yourdfpy reads the URDF (`package://example-robot-data/...` resolved against the package's
share folder) and its meshes through trimesh (pycollada for `.DAE`); ViserUrdf puts them in
the viser scene under one frame per joint and poses them for a configuration. A `.DAE` is
read once and kept in the user's cache as GLB (pycollada is slow). The teleoperated arm
follows the log's or the tick's joints; the other arm rests at the mirror of the IK's
neutral pose.
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

import numpy as np

from afford.errors import IKError
from afford.ik.arm import MIRROR, Q_NEUTRAL_LEFT
from afford.ik.robot import ARMS, JOINTS, find_urdf
from afford.user_cache import converted_mesh

PACKAGE = "package://"
CACHE_VERSION = "glb1"  # part of every cache key: a new way of converting never reads an old file


class BaxterVisual:
    """Baxter's whole-body visual model, drawn in a viser server under `root`.

    Args:
        server: the viser.ViserServer to draw in.
        arm: the teleoperated arm, "left" or "right".

    Raises:
        IKError: example-robot-data, its meshes or trimesh's DAE reader are missing.
    """

    def __init__(self, server: Any, arm: str = "left", root: str = "/baxter"):
        from viser.extras import ViserUrdf

        self.arm = arm
        self.urdf = _urdf()
        server.scene.add_frame(root, show_axes=False)
        self.view = ViserUrdf(server, self.urdf, root_node_name=root)
        for mesh in getattr(self.view, "_meshes", ()):  # ViserUrdf takes no shadow options
            mesh.cast_shadow, mesh.receive_shadow = False, False  # ~40 shadowed meshes: a slow page
        names = list(self.view.get_actuated_joint_names())
        self._idx = {a: [names.index(f"{a}_{j}") for j in JOINTS] for a in ARMS}
        self.cfg = np.zeros(len(names))
        other = "right" if arm == "left" else "left"
        self.cfg[self._idx[other]] = Q_NEUTRAL_LEFT * (1.0 if other == "left" else MIRROR)
        self._shown: np.ndarray | None = None
        self.show(self.cfg[self._idx[arm]])

    def show(self, q_arm: np.ndarray) -> None:
        """Pose the meshes for the teleoperated arm's 7 joints (nothing to do if they are still)."""
        q = np.asarray(q_arm, dtype=float)
        if self._shown is not None and np.array_equal(q, self._shown):
            return  # ViserUrdf recomputes every joint's frame: a held arm costs nothing
        self.cfg[self._idx[self.arm]] = q
        self.view.update_cfg(self.cfg)
        self._shown = q.copy()

    def gripper(self, q_arm: np.ndarray) -> np.ndarray:
        """The teleoperated arm's `<arm>_gripper` frame origin for the arm's joints [m, base]."""
        self.cfg[self._idx[self.arm]] = np.asarray(q_arm, dtype=float)
        self.urdf.update_cfg(self.cfg)
        self._shown = None  # the URDF's configuration moved: the next show() poses again
        return np.array(self.urdf.get_transform(f"{self.arm}_gripper")[:3, 3])


@functools.lru_cache(maxsize=1)
def _urdf() -> Any:
    try:
        import yourdfpy
    except ImportError as e:
        raise IKError(f"Baxter's meshes need yourdfpy ({e})") from None
    urdf = find_urdf()
    share = urdf.parents[4]  # .../share/example-robot-data/robots/baxter_description/urdf/x.urdf
    try:
        return yourdfpy.URDF.load(str(urdf), build_scene_graph=True, load_meshes=True, force_mesh=True,
                                  filename_handler=functools.partial(_mesh_file, share=share))
    except (OSError, ValueError) as e:
        raise IKError(f"cannot read Baxter's URDF {urdf} ({e})") from None


def _mesh_file(fname: str, share: Path) -> str:
    """The file yourdfpy reads for a mesh URI: a `.DAE` through its GLB copy in the cache."""
    path = share / fname[len(PACKAGE):] if fname.startswith(PACKAGE) else Path(fname)
    if not path.is_file():
        raise IKError(f"Baxter's mesh {fname} is not in example-robot-data ({path})")
    if path.suffix.lower() != ".dae":
        return str(path)
    try:
        return str(converted_mesh(path, "glb", process=False, version=CACHE_VERSION))
    except ValueError as e:
        raise IKError(f"cannot load the mesh {path} ({e}); `.DAE` meshes need pycollada") from None
    except OSError:
        return str(path)  # no writable cache: yourdfpy reads the file itself, again next time
