"""Virtual fixtures as code: the approach funnel and the region lock (PAPER.md §3).

`from_spec(d)` builds one from a compiled supervisor state's `constraint` dict
(docs/artefacts.md): `{"type": "funnel", ...}` or `{"type": "region", ...}`.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from afford.constraints.constraint_protocol import Constraint, as_pose, complete_frame
from afford.constraints.funnel import Funnel, alpha_paper, alpha_rim
from afford.constraints.region import Region

__all__ = ["Constraint", "Funnel", "Region", "from_spec", "as_pose", "complete_frame",
           "alpha_paper", "alpha_rim"]


def from_spec(d: Mapping[str, Any], law: str = "paper") -> Constraint:
    """A constraint from its compiled dict (base frame, with `local` parts).

    Args:
        d: the state's `constraint` dict.
        law: the funnel law, "paper" (default) or "rim".

    Raises:
        ValueError: an unknown type or a malformed field (the message names it).
    """
    kind = d.get("type")
    local = d.get("local") or {}
    if kind == "funnel":
        frame = d.get("frame")
        if frame is None:
            frame = complete_frame(np.asarray(d["axis"], dtype=float))
        return Funnel(
            point=d["point"], frame=frame, radius=float(d.get("radius", 0.10)),
            depth=float(d.get("depth", 0.40)), node=str(d.get("node", "")), label=d.get("label"),
            local_point=_opt(local.get("point")), local_axis=_opt(local.get("axis")), law=law,
        )
    if kind == "region":
        return Region(
            center=d["center"], rotation=d.get("rotation", np.eye(3)), size=d["size"],
            node=str(d.get("node", "")), label=d.get("label"),
            local_center=_opt(local.get("center")),
        )
    raise ValueError(f"unknown constraint type {kind!r}; expected 'funnel' or 'region'")


def _opt(v: Any) -> np.ndarray | None:
    return None if v is None else np.asarray(v, dtype=float)
