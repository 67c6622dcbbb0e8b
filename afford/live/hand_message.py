"""The live input message: one JSON object per UDP datagram (docs/live.md "The message").

Two shapes, told apart by their keys:

- the hand, already in the robot base frame [m]: ``{"t": 1.25, "x": 0.65, "y": 0.2,
  "z": 0.15, "gripper": 0}``;
- a skeleton in the camera frame [m], the columns of the skeleton CSV: ``t``, ``ls_x``
  ... ``rhand_z`` and optionally ``gripper`` (open when absent); the torso frame is
  estimated as `afford simulate --skeleton` does.

A message is untrusted: at most MAX_BYTES, UTF-8 JSON, a flat object (its first byte
``{``, no other ``{``, no ``[``, fewer than MAX_FIELDS commas; checked before parsing, so
that parsing any datagram costs about what a message costs) with exactly the keys of one
shape, every value a finite number in range (``t`` in [0, MAX_TIME], coordinates within
±MAX_HAND [m], ``gripper`` in [0, 1]; no integer of more than MAX_INT_DIGITS digits, no
number of more than MAX_NUMBER characters). Anything else is refused with a reason and
changes nothing (the loop then holds when samples stop).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np

from afford.runtime.sample_check import MAX_TIME
from afford.runtime.tracking import DEFAULT_MAPPING, BaseMapping, hand_in_base
from afford.untrusted import MAX_INT_DIGITS, shown

MAX_BYTES = 4096  # a skeleton message is ~600 bytes
# [m] per coordinate: a tracker's camera or base frame spans metres; the supervisor then
# holds on a hand outside its workspace (runtime.sample_check)
MAX_HAND = 10.0
MAX_FIELDS = 32  # a skeleton message has 20; the count bounds what parsing a datagram costs
MAX_NUMBER = 40  # characters of a number: a measurement needs 17 digits, converting hundreds is slow
HAND_KEYS = frozenset(("t", "x", "y", "z", "gripper"))
JOINTS = ("ls", "rs", "neck", "torso", "lhand", "rhand")  # the skeleton CSV's joints
SKELETON_KEYS = frozenset(("t",) + tuple(f"{j}_{a}" for j in JOINTS for a in "xyz"))
EXAMPLE = '{"t": 0.0, "x": 0.6, "y": 0.2, "z": 0.1, "gripper": 0}'


class MessageError(ValueError):
    """A message the loop does not understand: the reason, for the operator.

    Internal to the live inputs: the UDP input catches it and counts the datagram as refused,
    so it never reaches a caller.
    """


@dataclass(frozen=True, eq=False)
class HandSample:
    """One operator sample: source time [s], hand in the base frame (3,) [m], gripper 0..1."""

    t: float
    x: np.ndarray
    gripper: float


def _int(text: str) -> int:
    """json's integers, refused before Python converts thousands of digits."""
    if len(text.lstrip("-")) > MAX_INT_DIGITS:
        raise MessageError(f"an integer of {len(text.lstrip('-'))} digits; send numbers such as 0.65")
    return int(text)


def _float(text: str) -> float:
    """json's other numbers, refused before Python converts a long one."""
    if len(text) > MAX_NUMBER:
        raise MessageError(f"a number of {len(text)} characters; send numbers such as 0.65")
    return float(text)


def _number(d: dict, key: str, bound: float) -> float:
    """d[key] as a float within ±bound; MessageError for anything else."""
    v = d[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise MessageError(f"{key} must be a number, not {type(v).__name__}")
    f = float(v)  # (integers are at most MAX_INT_DIGITS long: no OverflowError)
    if not math.isfinite(f):
        raise MessageError(f"{key} is not finite")
    if abs(f) > bound:
        raise MessageError(f"{key} = {f:.3g} is beyond ±{bound:g}")
    return f


def _coordinate(d: dict, key: str) -> float:
    return _number(d, key, MAX_HAND)


def parse_message(data: bytes, arm: str = "left", mapping: BaseMapping = DEFAULT_MAPPING) -> HandSample:
    """A datagram -> HandSample, or MessageError saying what is wrong and what would be right."""
    if len(data) > MAX_BYTES:
        raise MessageError(f"{len(data)} bytes, more than {MAX_BYTES}")
    if data[:1] != b"{" and data.lstrip()[:1] != b"{":  # before any decoding: the cheapest refusal
        raise MessageError(f"starts with {data[:1]!r}, not with {{: expected an object like {EXAMPLE}")
    if data.count(b",") >= MAX_FIELDS or data.count(b"{") != 1 or b"[" in data:
        raise MessageError(f"not a flat object of at most {MAX_FIELDS} numbers: expected an object like {EXAMPLE}")
    try:
        obj = json.loads(data.decode("utf-8"), parse_int=_int, parse_float=_float)
    except UnicodeDecodeError:
        raise MessageError("not UTF-8 text") from None
    except MessageError:
        raise
    except (ValueError, RecursionError):
        raise MessageError(f"not JSON; send one object like {EXAMPLE}") from None
    if not isinstance(obj, dict):
        raise MessageError(f"a JSON {type(obj).__name__}, expected an object with t, x, y, z, gripper")
    keys = set(obj)
    if keys == HAND_KEYS:
        t = _number(obj, "t", MAX_TIME)
        hand = np.array([_coordinate(obj, k) for k in "xyz"])
        g = _number(obj, "gripper", math.inf)
    elif keys - {"gripper"} == SKELETON_KEYS:
        t = _number(obj, "t", MAX_TIME)
        g = _number(obj, "gripper", math.inf) if "gripper" in keys else 0.0
        side = "lhand" if arm == "left" else "rhand"
        p = [tuple(_coordinate(obj, f"{j}_{a}") for a in "xyz") for j in ("ls", "rs", "neck", "torso", side)]
        got = hand_in_base(p[0], p[1], p[2], p[3], p[4], mapping)
        if got is None:
            raise MessageError("the skeleton gives no torso frame (shoulders or neck and torso coincide)")
        hand = np.asarray(got, dtype=float)
    else:
        extra = [shown(k[:40]) for k in sorted(k for k in keys if k not in HAND_KEYS | SKELETON_KEYS)[:3]]
        missing = sorted(HAND_KEYS - keys) if keys & {"x", "y", "z"} else sorted(SKELETON_KEYS - keys)[:3]
        raise MessageError("keys do not make a hand (t, x, y, z, gripper) or a skeleton message"
                           + (f"; unknown: {', '.join(extra)}" if extra else "")
                           + (f"; missing: {', '.join(missing)}" if missing else ""))
    if t < 0:
        raise MessageError(f"t = {t} is negative")
    if not 0.0 <= g <= 1.0:
        raise MessageError(f"gripper = {g} is outside [0, 1]")
    return HandSample(t, hand, g)
