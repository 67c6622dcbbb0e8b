"""Baxter's visual meshes, posed by joint values: the URDF and `.DAE` files of example-robot-data.

The URDF's `<visual>` elements are read here (link, origin, mesh or primitive, colour), with
`package://example-robot-data/...` resolved against the package's share folder; trimesh
(with pycollada for `.DAE`) loads each mesh once; pinocchio's forward kinematics of the
whole body places every link for a configuration. (pinocchio's own geometry reader would
build collision structures for every mesh first, ten times slower.) The teleoperated arm is
driven by the log's or the tick's joints; the other arm rests at the mirror of the IK's
neutral pose.
"""

from __future__ import annotations

import functools
import hashlib
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from afford.errors import IKError
from afford.ik.arm import MIRROR, Q_NEUTRAL_LEFT
from afford.ik.robot import ARMS, JOINTS, find_urdf
from afford.scene.model import rpy_matrix

PACKAGE = "package://"
DEFAULT_RGBA = (0.25, 0.25, 0.25, 1.0)  # parts the URDF gives no colour (the pedestal)


@dataclass(frozen=True, eq=False)
class VisualPart:
    """One visual element: its name, trimesh mesh, link frame id and origin in the link (4x4)."""

    name: str
    mesh: object  # trimesh.Trimesh
    frame: int
    origin: np.ndarray


class BaxterVisual:
    """Baxter's whole-body visual model.

    Args:
        arm: the teleoperated arm, "left" or "right".

    Raises:
        IKError: example-robot-data, its meshes or trimesh's DAE reader are missing.
    """

    def __init__(self, arm: str = "left"):
        self.arm = arm
        self.model = _model()
        self.data = self.model.createData()
        self.parts = _parts()
        self._idx = {a: [self.model.idx_qs[self.model.getJointId(f"{a}_{j}")] for j in JOINTS]
                     for a in ARMS}
        self.q = pin.neutral(self.model)
        other = "right" if arm == "left" else "left"
        self.q[self._idx[other]] = Q_NEUTRAL_LEFT * (1.0 if other == "left" else MIRROR)
        self._gripper = self.model.getFrameId(f"{arm}_gripper")

    def poses(self, q_arm: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
        """Each part's (position (3,), wxyz (4,)) in the base frame for the arm's 7 joints."""
        self.q[self._idx[self.arm]] = np.asarray(q_arm, dtype=float)
        pin.framesForwardKinematics(self.model, self.data, self.q)
        out = []
        for part in self.parts:
            m = self.data.oMf[part.frame].homogeneous @ part.origin
            quat = pin.Quaternion(m[:3, :3])
            out.append((m[:3, 3].copy(), np.array([quat.w, quat.x, quat.y, quat.z])))
        return out

    def gripper(self, q_arm: np.ndarray) -> np.ndarray:
        """The teleoperated arm's `<arm>_gripper` frame origin for the arm's joints [m, base]."""
        self.q[self._idx[self.arm]] = np.asarray(q_arm, dtype=float)
        pin.framesForwardKinematics(self.model, self.data, self.q)
        return np.array(self.data.oMf[self._gripper].translation)


@functools.lru_cache(maxsize=1)
def _model() -> pin.Model:
    return pin.buildModelFromUrdf(str(find_urdf()))


@functools.lru_cache(maxsize=1)
def _parts() -> tuple[VisualPart, ...]:
    urdf = find_urdf()
    share = urdf.parents[4]  # .../share/example-robot-data/robots/baxter_description/urdf/x.urdf
    model = _model()
    try:
        root = ET.parse(urdf).getroot()
    except (OSError, ET.ParseError) as e:
        raise IKError(f"cannot read Baxter's URDF {urdf} ({e})") from None
    colours = {m.get("name"): _rgba(m) for m in root.iter("material") if m.find("color") is not None}
    parts = []
    for link in root.iter("link"):
        name = link.get("name", "")
        if not model.existFrame(name):
            continue
        for k, vis in enumerate(link.findall("visual")):
            mesh = _geometry(vis.find("geometry"), share)
            if mesh is None:
                continue
            mat = vis.find("material")
            rgba = None
            if mat is not None:
                rgba = _rgba(mat) if mat.find("color") is not None else colours.get(mat.get("name"))
            if rgba is None:
                rgba = DEFAULT_RGBA
            mesh.visual.face_colors = (np.asarray(rgba) * 255).astype(np.uint8)
            parts.append(VisualPart(f"{name}_{k}", mesh, model.getFrameId(name), _origin(vis)))
    return tuple(parts)


def _rgba(material: ET.Element) -> tuple[float, ...] | None:
    c = material.find("color")
    try:
        v = tuple(float(x) for x in (c.get("rgba") or "").split()) if c is not None else ()
    except ValueError:
        return None
    return v if len(v) == 4 else None


def _origin(vis: ET.Element) -> np.ndarray:
    o = vis.find("origin")
    m = np.eye(4)
    if o is not None:
        m[:3, 3] = [float(x) for x in o.get("xyz", "0 0 0").split()]
        r, p, y = (float(x) for x in o.get("rpy", "0 0 0").split())
        m[:3, :3] = rpy_matrix((r, p, y))
    return m


def _geometry(geom: ET.Element | None, share: Path):
    import trimesh

    if geom is None:
        return None
    mesh_el = geom.find("mesh")
    if mesh_el is not None:
        uri = mesh_el.get("filename", "")
        path = share / uri[len(PACKAGE):] if uri.startswith(PACKAGE) else Path(uri)
        if not path.is_file():
            raise IKError(f"Baxter's mesh {uri} is not in example-robot-data ({path})")
        mesh = _load(str(path)).copy()  # left and right arms share files: read each once
        scale = mesh_el.get("scale")
        if scale:
            mesh.apply_scale([float(x) for x in scale.split()])
        return mesh
    box, cyl, sph = geom.find("box"), geom.find("cylinder"), geom.find("sphere")
    if box is not None:
        return trimesh.creation.box(extents=[float(x) for x in box.get("size", "0 0 0").split()])
    if cyl is not None:
        return trimesh.creation.cylinder(radius=float(cyl.get("radius", 0)),
                                         height=float(cyl.get("length", 0)))
    if sph is not None:
        return trimesh.creation.icosphere(radius=float(sph.get("radius", 0)), subdivisions=2)
    return None


@functools.lru_cache(maxsize=64)
def _load(path: str):
    """A mesh file's triangles; kept in the user's cache after the first read (pycollada is slow)."""
    import trimesh

    cached = _cache_file(path)
    if cached is not None and cached.is_file():
        try:
            with np.load(cached) as z:
                return trimesh.Trimesh(z["v"], z["f"], process=False)
        except (OSError, ValueError, KeyError):
            pass  # a damaged cache entry: read the mesh again
    try:
        mesh: Any = trimesh.load(path, force="mesh", process=False)
    except Exception as e:
        raise IKError(f"cannot load the mesh {path} ({type(e).__name__}: {e}); "
                      "`.DAE` meshes need pycollada") from None
    if cached is not None:
        try:
            cached.parent.mkdir(parents=True, exist_ok=True)
            tmp = cached.with_suffix(f".{os.getpid()}.tmp.npz")
            np.savez(tmp, v=np.asarray(mesh.vertices, np.float32), f=np.asarray(mesh.faces, np.int32))
            os.replace(tmp, cached)
        except OSError:
            pass  # no writable cache: read the file again next time
    return mesh


def _cache_file(path: str) -> Path | None:
    try:
        st = os.stat(path)
    except OSError:
        return None
    key = hashlib.sha256(f"{path}|{st.st_size}|{st.st_mtime_ns}".encode()).hexdigest()
    root = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return root / "afford" / "meshes" / f"{key[:32]}.npz"
