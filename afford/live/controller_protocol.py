"""ROS's usual controller topics, for the rosbridge link (any arm but Baxter).

The state from a `sensor_msgs/JointState` topic (default /joint_states, matched by joint
name: a driver publishes its joints in its own order, with others such as the fingers); the
command once per tick either to a position controller (ros_control's
JointGroupPositionController: `std_msgs/Float64MultiArray`, one value per joint in the
chain's order) or to a trajectory controller (`trajectory_msgs/JointTrajectory`: the chain's
joint names and one point, reached one loop period ahead; each new trajectory replaces the
one before). Both controllers hold their last command when commands stop, so the arm holds
where the link's last command put it. The gripper has no usual topic (Franka's is an action
server), so it is not driven here.
"""

from __future__ import annotations

from typing import Any, Callable

from afford.live.ros_topics import POSITION, RosTopics

Topic = Callable[..., Any]  # (name, type, **options) -> a roslibpy Topic on the link's connection


def trajectory_message(names: tuple[str, ...], q: list[float], ahead: float, ros_version: int) -> dict[str, Any]:
    """A JointTrajectory of one point at `q`, `ahead` [s] from its receipt (its header's stamp is
    left at zero: the controller starts it when it arrives)."""
    ns = round(ahead * 1e9)
    stamp = {"sec": ns // 10**9, "nanosec": ns % 10**9} if ros_version == 2 else {"secs": ns // 10**9, "nsecs": ns % 10**9}
    return {"joint_names": list(names), "points": [{"positions": q, "velocities": [], "accelerations": [],
                                                    "effort": [], "time_from_start": stamp}]}


class ControllerProtocol:
    """An arm on a position or trajectory controller: `names` its joints, base to tool."""

    def __init__(self, names: tuple[str, ...], topics: RosTopics, *, period: float):
        self.names, self.topics, self.period = names, topics, float(period)
        self.state_topic = topics.state
        self.state_type = topics.type_name("JointState")
        self._cmd: Any = None

    def listen(self, topic: Topic) -> None:
        """Nothing besides the joint states."""

    def missing(self, wait: float) -> str:
        """Why the link fails when no usable joint state came within `wait` [s]."""
        t = self.topics
        return (f"no {t.state} ({self.state_type}) with the arm's joints ({', '.join(self.names)}) within "
                f"{wait:.0f} s; is the robot up, and are these its topic (--state-topic) and its ROS "
                f"(--ros-version {t.ros_version})?")

    def advertise(self, topic: Topic) -> None:
        """Announce the command topic (a short queue, as for Baxter: rosbridge drops with 1)."""
        t = self.topics
        self._cmd = topic(t.command_topic, t.type_name(t.command_type), queue_size=10)
        self._cmd.advertise()

    def command(self, q: list[float]) -> None:
        t = self.topics
        if t.command_type == POSITION:
            self._cmd.publish({"layout": {"dim": [], "data_offset": 0}, "data": q})
        else:
            self._cmd.publish(trajectory_message(self.names, q, self.period, t.ros_version))

    def gripper(self, closed: bool) -> None:
        """No gripper on these topics."""
