"""The plausible range of one operator sample, shared by the library and the CLI's readers.

`Supervisor.step` holds the arm on a sample outside it (as on a tracking gap), and
`afford simulate` skips such rows of a recording as bad: the same test, the same words.
"""

from __future__ import annotations

from numbers import Real
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from collections.abc import Sequence

    import numpy as np

# A box around Baxter's reach, base frame [m]: a hand mapped outside it is a tracking or
# mapping fault (a wrong offset, a lost skeleton), never a place the operator means.
WORKSPACE = ((-0.5, 1.5), (-1.5, 1.5), (-1.0, 1.5))


def gripper_problem(g: float) -> str | None:
    """What is wrong with a gripper value (0 open .. 1 closed), or None."""
    if not 0.0 <= g <= 1.0:
        return f"gripper = {g} is outside [0, 1]"
    return None


def hand_problem(x: tuple[float, float, float] | list[float]) -> str | None:
    """What is wrong with a hand position [m, base], or None."""
    for v, (lo, hi), axis in zip(x, WORKSPACE, "xyz"):
        if not lo <= v <= hi:
            return (f"hand {axis} = {v:g} m is outside the workspace "
                    f"({', '.join(f'{a} {lo:g}..{hi:g}' for a, (lo, hi) in zip('xyz', WORKSPACE))} m)")
    return None


def sample_problem(x: Sequence[float] | np.ndarray, g: float) -> str | None:
    """The first problem of a finite sample (hand (3,), gripper), or None."""
    return gripper_problem(g) or hand_problem((float(x[0]), float(x[1]), float(x[2])))


def bad_sample_reason(x: np.ndarray | None, gripper: Any) -> str:
    """The readers' words for a readable sample out of range (a gripper of 2.0), else "bad sample"."""
    if x is not None and isinstance(gripper, Real) and not isinstance(gripper, bool):
        try:
            problem = sample_problem(x, float(gripper))
        except (TypeError, ValueError, OverflowError):
            problem = None
        if problem is not None:
            return problem
    return "bad sample"
