"""A robot's URDF is untrusted input: bounded, read safely, refused with a message, never a traceback."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from afford.errors import InputError
from afford.ik.robot import MAX_URDF_BYTES, load_urdf_arm

LINK = '<link name="l{i}"/>'
JOINT = ('<joint name="j{i}" type="revolute"><parent link="l{p}"/><child link="l{i}"/><axis xyz="0 0 1"/>'
         '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')


def _chain(n: int) -> str:
    body = LINK.format(i=0) + "".join(LINK.format(i=i) + JOINT.format(i=i, p=i - 1) for i in range(1, n + 1))
    return f'<robot name="long">{body}</robot>'


def test_a_urdf_past_the_size_cap_is_refused(tmp_path: Path):
    path = tmp_path / "big.urdf"
    with path.open("wb") as f:
        f.write(b"<robot name='big'>")
        f.truncate(MAX_URDF_BYTES + 1)  # sparse: costs nothing on disk
    with pytest.raises(InputError, match=f"larger than {MAX_URDF_BYTES} bytes"):
        load_urdf_arm(path, "tool")


def test_a_pipe_in_place_of_the_urdf_is_refused_without_blocking(tmp_path: Path):
    path = tmp_path / "pipe.urdf"
    os.mkfifo(path)
    with pytest.raises(InputError, match="not a regular file"):
        load_urdf_arm(path, "tool")


@pytest.mark.parametrize("content, message", [
    (b"\xff\xfe<robot/>", "not UTF-8"),
    (b"garbage", "not a URDF pinocchio can read"),
    (b"", "not a URDF pinocchio can read"),
])
def test_a_file_that_is_not_a_urdf_is_refused(tmp_path: Path, content: bytes, message: str):
    path = tmp_path / "bad.urdf"
    path.write_bytes(content)
    with pytest.raises(InputError, match=message):
        load_urdf_arm(path, "l1")


def test_entities_are_not_expanded(tmp_path: Path):
    lol = "".join(f'<!ENTITY l{k} "{f"&l{k - 1};" * 10 if k else "lol"}">' for k in range(9))
    path = tmp_path / "lol.urdf"
    path.write_text(f'<?xml version="1.0"?><!DOCTYPE r [{lol}]>' + _chain(2).replace('name="long"', 'name="&l8;"'))
    assert load_urdf_arm(path, "l2").model.name == "&l8;"  # kept literal: no billion laughs


def test_an_arm_of_too_many_joints_or_none_is_refused(tmp_path: Path):
    path = tmp_path / "long.urdf"
    path.write_text(_chain(40))
    with pytest.raises(InputError, match="1 to 32 joints before its tool, not 40"):
        load_urdf_arm(path, "l40")
    with pytest.raises(InputError, match="not 0"):
        load_urdf_arm(path, "l0")
    assert load_urdf_arm(path, "l40", joints=[f"j{i}" for i in range(35, 41)]).n == 6  # a reduced model
