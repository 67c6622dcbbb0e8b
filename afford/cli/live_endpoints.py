"""`--input` and `--robot` of `afford run`: the text of each option -> the live loop's input or robot.

The factories import each adapter only when it is named, so that `afford run --robot sim`
loads neither roslibpy nor viser.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from afford.errors import InputError
from afford.live.live_types import OperatorInput, Robot
from afford.live.ros_topics import RosTopics
from afford.runtime.tracking import DEFAULT_MAPPING, BaseMapping

INPUTS_HELP = "udp://HOST:PORT, replay:FILE.csv, viewer or spacemouse"
ROBOTS_HELP = "sim, mujoco or rosbridge://HOST:PORT"


def open_input(spec: str, arm: str = "left", mapping: BaseMapping = DEFAULT_MAPPING,
               start: np.ndarray | None = None, supervisor: Any = None,
               scene: str | Path | None = None, key: str | Path | None = None,
               allow_remote: bool = False, stale_after: float = 0.25) -> OperatorInput:
    """The input that `spec` names; InputError (exit 2) for a bad one.

    `start` is where the arm's gripper is now [m, base]: the viewer's target and the 3D
    mouse start there, so that the arm does not jump. The viewer shows the running
    `supervisor` (needed for `viewer`) and the shapes of the `scene` file, if given.
    A UDP input listens beyond this machine's loopback only with `allow_remote`, takes only
    datagrams signed with the key in the file `key` if one is given, and lets a restarted
    tracker in once it has been stale for `stale_after` [s] (the loop's).
    """
    check_input(spec, key, allow_remote)
    if spec.startswith("udp://"):
        from afford.live.udp_input import UdpInput, parse_udp
        from afford.live.udp_key import read_key

        host, port = parse_udp(spec)
        return UdpInput(host, port, arm=arm, mapping=mapping, key=None if key is None else read_key(key),
                        resync_after=stale_after)
    if spec.startswith("replay:"):
        from afford.live.replay_input import ReplayInput

        return ReplayInput(spec[len("replay:"):], arm=arm, mapping=mapping)
    if spec == "viewer" or spec.startswith("viewer:"):
        asked = None if spec == "viewer" else _port(spec, "viewer", 8080)  # none: it may move
        from afford.live.viewer_input import ViewerInput

        if supervisor is None:
            raise InputError("--input viewer: the viewer shows the running supervisor; "
                             "give open_input(..., supervisor=sup)")
        return ViewerInput(supervisor, scene=scene, port=asked, start=start)
    if spec == "spacemouse":
        from afford.live.spacemouse_input import SpaceMouseInput

        return SpaceMouseInput(start=start)
    raise InputError(f"--input {spec!r}: unknown input; give {INPUTS_HELP}")


def check_input(spec: str, key: str | Path | None = None, allow_remote: bool = False) -> None:
    """Refuse, before anything starts, a UDP input open to the network without `allow_remote`
    and a key or `allow_remote` given to another input (InputError, exit 2)."""
    if not spec.startswith("udp://"):
        if key is not None or allow_remote:
            raise InputError(f"--input {spec!r}: --key and --allow-remote are for --input udp://HOST:PORT")
        return
    from afford.live.udp_input import is_loopback, parse_udp

    host, _port = parse_udp(spec)
    if not allow_remote and not is_loopback(host):
        raise InputError(f"--input {spec!r} listens beyond this machine: whoever can reach the port "
                         "would drive the arm; give udp://127.0.0.1:PORT for a tracker on this machine, "
                         "or add --allow-remote (and --key FILE, docs/live.md) for one on the network")


def _port(spec: str, name: str, default: int) -> int:
    rest = spec[len(name):]
    if not rest:
        return default
    try:
        port = int(rest[1:])
    except ValueError:
        port = -1
    if not 0 < port < 65536:
        raise InputError(f"--input {spec!r}: the port must be a number 1..65535, e.g. {name}:{default}")
    return port


def check_robot(spec: str, topics: RosTopics | None) -> None:
    """Refuse, before anything starts, ROS topics given to a robot that is not reached through ROS."""
    if topics is not None and not spec.startswith("rosbridge://"):
        raise InputError(f"--robot {spec!r}: --state-topic, --command-topic, --command-type and --ros-version "
                         "are for --robot rosbridge://HOST:PORT")


def open_robot(spec: str, arm: str, q_start: np.ndarray, *, send: bool = True,
               speed_ratio: float = 0.3, command_timeout: float = 0.2,
               connect_timeout: float = 5.0, scene: Any = None, model: Any = None,
               topics: RosTopics | None = None, period: float = 0.01) -> Robot:
    """The robot that `spec` names, connected and (unless `send` is False) enabled.

    `q_start` is the sim and mujoco robots' start pose; a real robot starts where it is.
    `scene`: the scene file, which the mujoco robot builds its world from. `model`: the arm's
    ArmModel (default the default robot's `arm`), whose robot's data file says which ROS messages drive it
    through rosbridge; `topics`: the user's ROS options; `period`: the loop's [s].
    """
    check_robot(spec, topics)
    if spec == "sim":
        from afford.live.sim_robot import SimRobot

        return SimRobot(q_start)
    if spec == "mujoco":
        from afford.physics.live_robot import MujocoRobot

        return MujocoRobot(scene, arm, q_start)
    if spec.startswith("rosbridge://"):
        from afford.live.ros_topics import RosArm, ros_arm
        from afford.live.rosbridge_robot import RosbridgeRobot, parse_rosbridge
        host, port = parse_rosbridge(spec)
        target = (RosArm.of_default_robot(arm, topics) if model is None
                  else ros_arm(model.name, model.arm, model.joint_names, topics))
        return RosbridgeRobot(host, port, target, send=send, speed_ratio=speed_ratio, command_timeout=command_timeout,
                              connect_timeout=connect_timeout, period=period)
    raise InputError(f"--robot {spec!r}: unknown robot; give {ROBOTS_HELP}")
