"""`afford run`'s ROS options: the controller topics and message types of a rosbridge robot.

The four options reach the command as one value, `ros_topics` (a RosTopics, or None when
none is given: Baxter's own topics, or the controller's defaults for any other arm).
"""

from __future__ import annotations

import functools
from typing import Any, Callable

import click

from afford.live.ros_topics import COMMAND_TYPES, DEFAULT_COMMAND, DEFAULT_STATE, POSITION, TRAJECTORY, RosTopics

_OPTIONS = (
    click.option("--state-topic", "state_topic", default=None, metavar="TOPIC",
                 help=f"rosbridge, an arm on ROS's controller topics: its sensor_msgs/JointState topic, matched by joint name "
                      f"(default {DEFAULT_STATE})."),
    click.option("--command-topic", "command_topic", default=None, metavar="TOPIC",
                 help=f"rosbridge, an arm on ROS's controller topics: the controller's command topic (default "
                      f"{DEFAULT_COMMAND[POSITION]} for {POSITION}, {DEFAULT_COMMAND[TRAJECTORY]} for "
                      f"{TRAJECTORY})."),
    click.option("--command-type", "command_type", type=click.Choice(COMMAND_TYPES, case_sensitive=False),
                 default=None, help=f"rosbridge, an arm on ROS's controller topics: {POSITION} (a position controller, the "
                                    f"chain's joint order; the default) or {TRAJECTORY} (one point one tick ahead)."),
    click.option("--ros-version", "ros_version", type=click.Choice(["1", "2"]), default=None,
                 help="rosbridge, an arm on ROS's controller topics: the robot's ROS; 2 names the types as ROS 2 does "
                      "(sensor_msgs/msg/JointState). Default 1."),
)


def ros_options(command: Callable[..., Any]) -> Callable[..., Any]:
    """Add the four options to a click command, which receives them as `ros_topics`."""

    @functools.wraps(command)
    def wrapper(*args: Any, state_topic: str | None, command_topic: str | None, command_type: str | None,
                ros_version: str | None, **kwargs: Any) -> Any:
        given = (state_topic, command_topic, command_type, ros_version)
        topics = None if given == (None,) * 4 else RosTopics(
            state=state_topic or DEFAULT_STATE, command=command_topic or "", command_type=command_type or POSITION,
            ros_version=int(ros_version or 1))
        return command(*args, ros_topics=topics, **kwargs)

    for option in reversed(_OPTIONS):
        wrapper = option(wrapper)
    return wrapper
