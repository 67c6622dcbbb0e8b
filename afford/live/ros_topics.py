"""Which ROS messages drive an arm through rosbridge: Baxter's own, or ROS's usual controller topics.

The robot's data file says which (`ros: baxter`; any other robot, or a scene's URDF, takes
the controller's). The controller's protocol reads `sensor_msgs/JointState` (matched by
joint name) and commands either a position controller (`std_msgs/Float64MultiArray`, the
chain's joint order) or a trajectory controller (`trajectory_msgs/JointTrajectory`, one
point one period ahead); the topics and ROS 2's type names (`sensor_msgs/msg/JointState`)
are the user's to set. Built in the loop's process and handed to the link process as JSON.
"""

from __future__ import annotations

import re
from dataclasses import asdict, dataclass, field
from typing import Any

from afford.errors import InputError
from afford.robots import ROS_PROTOCOLS

BAXTER, CONTROLLER = ROS_PROTOCOLS
POSITION, TRAJECTORY = "Float64MultiArray", "JointTrajectory"
COMMAND_TYPES = (POSITION, TRAJECTORY)
PACKAGES = {"JointState": "sensor_msgs", POSITION: "std_msgs", TRAJECTORY: "trajectory_msgs"}
DEFAULT_STATE = "/joint_states"
DEFAULT_COMMAND = {POSITION: "/joint_group_position_controller/command",
                   TRAJECTORY: "/joint_trajectory_controller/command"}
ROS_VERSIONS = (1, 2)
MAX_TOPIC = 256  # characters: a topic name is a path of a few words
# a ROS graph name: words of letters, digits and underscores, each starting with a letter
_TOPIC = re.compile(r"/?[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)*")


def check_topic(option: str, name: str) -> str:
    """`name` if it is a ROS topic name, else InputError (exit 2) naming `option`."""
    if len(name) > MAX_TOPIC or not _TOPIC.fullmatch(name):
        raise InputError(f"{option} {name[:80]!r}: not a ROS topic name (words of letters, digits and _ "
                         "separated by /, e.g. /joint_states)")
    return name


@dataclass(frozen=True)
class RosTopics:
    """The controller protocol's topics and message types (`afford run`'s ROS options)."""

    state: str = DEFAULT_STATE
    command: str = ""  # "" for the default of the command type
    command_type: str = POSITION
    ros_version: int = 1

    def __post_init__(self) -> None:
        if self.command_type not in COMMAND_TYPES:
            raise InputError(f"--command-type {self.command_type!r}: give {' or '.join(COMMAND_TYPES)}")
        if self.ros_version not in ROS_VERSIONS:
            raise InputError(f"--ros-version {self.ros_version!r}: give 1 or 2")
        check_topic("--state-topic", self.state)
        if self.command:
            check_topic("--command-topic", self.command)

    @property
    def command_topic(self) -> str:
        return self.command or DEFAULT_COMMAND[self.command_type]

    def type_name(self, kind: str) -> str:
        """The rosbridge type name of message `kind` ("JointState", ...): ROS 2 puts msg/ between."""
        return f"{PACKAGES[kind]}/{'msg/' if self.ros_version == 2 else ''}{kind}"


@dataclass(frozen=True)
class RosArm:
    """What the link drives: the protocol, the arm's joint names (base to tool) and, for the
    controller's protocol, its topics; `arm` the arm of a two-armed robot ("left", "right")."""

    protocol: str
    joints: tuple[str, ...]
    arm: str = ""
    topics: RosTopics = field(default_factory=RosTopics)

    @classmethod
    def of_default_robot(cls, arm: str, topics: RosTopics | None = None) -> RosArm:
        """The default robot's `arm` (afford.robots.DEFAULT_ROBOT), on the messages its data file names."""
        from afford.robots import DEFAULT_ROBOT, robot_data

        return ros_arm(DEFAULT_ROBOT, arm, robot_data(DEFAULT_ROBOT, arm).joints, topics)

    @property
    def has_speed_ratio(self) -> bool:
        """Whether the robot follows at a speed ratio it is sent (its own messages), not as a
        controller tracks its commands."""
        return self.protocol == BAXTER

    def to_json(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_json(cls, doc: dict[str, Any]) -> RosArm:
        return cls(str(doc["protocol"]), tuple(str(j) for j in doc["joints"]), str(doc["arm"]),
                   RosTopics(**doc["topics"]))


def protocol_of(arm: RosArm, *, speed_ratio: float, command_timeout: float, period: float) -> Any:
    """What the link process says to the arm: the protocol object of its messages."""
    if arm.protocol == BAXTER:
        from afford.live.baxter_protocol import BaxterProtocol

        return BaxterProtocol(arm.arm, arm.joints, speed_ratio=speed_ratio, command_timeout=command_timeout)
    from afford.live.controller_protocol import ControllerProtocol

    return ControllerProtocol(arm.joints, arm.topics, period=period)


def ros_arm(robot: str, arm: str, joints: tuple[str, ...], topics: RosTopics | None = None) -> RosArm:
    """The RosArm of a scene's robot: a known robot's data file names its protocol (controller
    by default, and for a robot given by its URDF). `topics` (the user's options) are refused
    for Baxter, whose topics are its own."""
    from afford.robots import known_robots, robot_data

    protocol = robot_data(robot, arm or None).ros if robot in known_robots() else CONTROLLER
    if protocol == BAXTER:
        if topics is not None:
            raise InputError(f"--state-topic, --command-topic, --command-type and --ros-version are for robots "
                             f"on ROS's controller topics; {robot} is driven through its own (docs/live.md)")
        return RosArm(BAXTER, joints, arm=arm)
    return RosArm(CONTROLLER, joints, topics=topics or RosTopics())
