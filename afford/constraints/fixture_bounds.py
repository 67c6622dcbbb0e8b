"""What a fixture's numbers may be: one rule for the compiler and the run time alike.

A scene compiles only if its run time accepts it, so both call these functions: the
validator (afford.scene.validate) on the scene file, the fixtures (Funnel, Region) when a
compiled spec is loaded. Bounds in metres, in the robot base frame.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

# Generated numbers are rounded to 12 decimals (afford.compiler.fixtures.DECIMALS): a length
# below 1 µm would be written as (nearly) zero; 1 km is far past any arm's reach. A
# coordinate up to 1e9 m cannot overflow when a point is added to a pose, and still has
# sub-micrometre resolution (its ulp is 1.2e-7 m).
MIN_LENGTH = 1e-6  # [m] the least radius, depth or region edge
MAX_LENGTH = 1e3  # [m] the largest radius, depth or region edge
MAX_COORDINATE = 1e9  # [m] the largest |x|, |y| or |z| of a position, point or centre


def length_problem(value: float) -> str | None:
    """None if `value` [m] may be a radius, depth or region edge; else what is wrong and what is right."""
    if not (isinstance(value, (int, float)) and math.isfinite(value)):
        return f"must be a finite length between {MIN_LENGTH:g} m and {MAX_LENGTH:g} m; found {value!r}"
    if not MIN_LENGTH <= value <= MAX_LENGTH:
        return f"must be between {MIN_LENGTH:g} m and {MAX_LENGTH:g} m; found {value:g} m"
    return None


def coordinate_problem(value: float) -> str | None:
    """None if `value` [m] may be a coordinate of a position, point or centre; else why not."""
    if not (isinstance(value, (int, float)) and math.isfinite(value)):
        return f"must be a finite coordinate within ±{MAX_COORDINATE:g} m; found {value!r}"
    if abs(value) > MAX_COORDINATE:
        return f"must be within ±{MAX_COORDINATE:g} m of the robot base; found {value:g} m"
    return None


def check_lengths(values: Iterable[float], what: str) -> None:
    """ValueError naming `what` when any of `values` [m] is not a valid fixture length."""
    for v in values:
        problem = length_problem(float(v))
        if problem:
            raise ValueError(f"{what} {problem}")
