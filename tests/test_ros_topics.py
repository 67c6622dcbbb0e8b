"""Which ROS messages drive an arm through rosbridge (afford/live/ros_topics.py and the two
protocols), and `afford run`'s ROS options, without a ROS: the messages as the link would
publish them, the joint states as a driver sends them, the refusals of the command line.
The real ROS 1 master and rosbridge are in tests/test_live_ros_panda.py (slow)."""

import math

import numpy as np
import pytest
from cli_in_process import afford

from afford.errors import InputError
from afford.ik.robot import load_arm
from afford.live.baxter_protocol import BaxterProtocol
from afford.live.controller_protocol import ControllerProtocol, trajectory_message
from afford.live.link_block import COMMAND, close_frame, command_frame, new_block, open_block
from afford.live.ros_topics import BAXTER, CONTROLLER, POSITION, TRAJECTORY, RosArm, RosTopics, ros_arm
from afford.live.rosbridge_link import arm_positions, link_settings
from afford.robots import MAX_ARM_JOINTS, known_robots, robot_data

KITCHEN = "scenes/kitchen.yaml"
OPERATOR = "scenes/recordings/kitchen_operator.csv"
PANDA = ("panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4", "panda_joint5", "panda_joint6", "panda_joint7")


class Published:
    """A stand-in for roslibpy's Topic: records what is advertised and published."""

    made: list["Published"] = []

    def __init__(self, name, kind, **options):
        self.name, self.kind, self.options, self.sent, self.advertised = name, kind, options, [], False
        Published.made.append(self)

    def advertise(self):
        self.advertised = True

    def publish(self, msg):
        self.sent.append(msg)

    def subscribe(self, callback):
        self.callback = callback


@pytest.fixture
def published():
    Published.made = []
    return Published


def test_type_names_are_ros_1s_or_ros_2s():
    assert RosTopics().type_name("JointState") == "sensor_msgs/JointState"
    assert RosTopics(ros_version=2).type_name("JointState") == "sensor_msgs/msg/JointState"
    assert RosTopics(ros_version=2).type_name(POSITION) == "std_msgs/msg/Float64MultiArray"
    assert RosTopics().type_name(TRAJECTORY) == "trajectory_msgs/JointTrajectory"


def test_the_command_topic_defaults_to_its_controllers_and_the_users_wins():
    assert RosTopics().command_topic == "/joint_group_position_controller/command"
    assert RosTopics(command_type=TRAJECTORY).command_topic == "/joint_trajectory_controller/command"
    assert RosTopics(command="/arm/cmd", command_type=TRAJECTORY).command_topic == "/arm/cmd"


@pytest.mark.parametrize("name", ["", "/", "joint states", "/a//b", "/a/", "/1abc", "/a/b-c", "~x", "/a\n",
                                  "/" + "a" * 300])
def test_what_is_not_a_topic_name_is_refused_naming_the_option(name):
    with pytest.raises(InputError, match="--state-topic .*not a ROS topic name"):
        RosTopics(state=name)
    with pytest.raises(InputError, match="--command-topic .*not a ROS topic name"):
        RosTopics(command=name or "x y")


@pytest.mark.parametrize("name", ["/joint_states", "joint_states", "/franka_state_controller/joint_states",
                                  "/scaled_pos_joint_traj_controller/command", "/A1/b_2"])
def test_topic_names_as_drivers_use_them_are_taken(name):
    assert RosTopics(state=name).state == name


def test_baxter_keeps_its_own_messages_and_every_other_robot_is_on_the_controllers():
    assert robot_data("baxter", "left").ros == BAXTER
    assert {robot_data(r).ros for r in known_robots() if r != "baxter"} == {CONTROLLER}
    baxter = ros_arm("baxter", "right", robot_data("baxter", "right").joints)
    assert baxter.protocol == BAXTER and baxter.arm == "right" and baxter.joints[0] == "right_s0"
    for robot in ("panda", "ur5", "so101"):
        model = load_arm(None, robot)
        arm = ros_arm(robot, "", model.joint_names)
        assert arm.protocol == CONTROLLER and arm.joints == model.joint_names and arm.topics == RosTopics()
    assert ros_arm("/some/arm.urdf", "", ("j1", "j2")).protocol == CONTROLLER  # a scene's own URDF
    with pytest.raises(InputError, match="baxter is driven through its own"):
        ros_arm("baxter", "left", baxter.joints, RosTopics())


def test_the_link_process_gets_the_arm_as_it_was_given():
    import json

    arm = ros_arm("panda", "", PANDA, RosTopics(state="/s", command="/c", command_type=TRAJECTORY, ros_version=2))
    doc = json.loads(link_settings("127.0.0.1", 9090, arm, send=True, speed_ratio=0.3, command_timeout=0.2,
                                   connect_timeout=5.0, state_wait=5.0, period=0.01))
    assert RosArm.from_json(doc["arm"]) == arm and doc["period"] == 0.01


def test_a_position_controller_gets_one_value_per_joint_in_the_chains_order(published):
    p = ControllerProtocol(PANDA, RosTopics(ros_version=2), period=0.01)
    p.advertise(published)
    (topic,) = published.made
    assert (topic.name, topic.kind, topic.advertised) == ("/joint_group_position_controller/command",
                                                          "std_msgs/msg/Float64MultiArray", True)
    p.command([0.1 * i for i in range(7)])
    p.gripper(True)  # no gripper on these topics: nothing is sent
    assert topic.sent == [{"layout": {"dim": [], "data_offset": 0}, "data": [0.1 * i for i in range(7)]}]


def test_a_trajectory_controller_gets_the_joint_names_and_one_point_one_period_ahead(published):
    p = ControllerProtocol(PANDA, RosTopics(command_type=TRAJECTORY), period=0.01)
    p.advertise(published)
    p.command([0.5] * 7)
    (msg,) = published.made[0].sent
    assert published.made[0].kind == "trajectory_msgs/JointTrajectory"
    assert msg["joint_names"] == list(PANDA) and "header" not in msg  # stamp zero: start on arrival
    (point,) = msg["points"]
    assert point["positions"] == [0.5] * 7 and point["time_from_start"] == {"secs": 0, "nsecs": 10_000_000}
    ros2 = trajectory_message(PANDA, [0.5] * 7, 1.25, 2)["points"][0]["time_from_start"]
    assert ros2 == {"sec": 1, "nanosec": 250_000_000}  # builtin_interfaces/Duration's fields


def test_baxter_gets_its_joint_command_its_settings_and_its_gripper(published):
    names = robot_data("baxter", "left").joints
    p = BaxterProtocol("left", names, speed_ratio=0.5, command_timeout=0.2)
    p.listen(published)
    p.advertise(published)
    by_name = {t.name: t for t in published.made}
    assert by_name["/robot/limb/left/set_speed_ratio"].sent == [{"data": 0.5}]
    assert by_name["/robot/set_super_enable"].sent == [{"data": True}]
    by_name["/robot/end_effector/left_gripper/state"].callback({"id": 131073})
    p.command([0.0] * 7)
    p.gripper(True)
    assert by_name["/robot/limb/left/joint_command"].sent == [{"mode": 1, "command": [0.0] * 7, "names": names}]
    (grip,) = by_name["/robot/end_effector/left_gripper/command"].sent
    assert grip["id"] == 131073 and grip["args"] == '{"position": 0.0}' and grip["sequence"] == 1


def test_a_drivers_joint_states_are_read_by_name_among_the_fingers():
    names = ["panda_finger_joint2", *reversed(PANDA[3:]), "panda_finger_joint1", *PANDA[:3]]
    values = {n: float(i) for i, n in enumerate(names)}
    msg = {"name": names, "position": [values[n] for n in names]}
    assert list(arm_positions(msg, PANDA, {})) == [values[n] for n in PANDA]
    for bad in ({"name": [n for n in names if n != "panda_joint4"], "position": [0.0] * 8},  # a joint missing
                {"name": names, "position": [math.nan if n == "panda_joint1" else 0.0 for n in names]}):
        assert arm_positions(bad, PANDA, {}) is None


@pytest.mark.parametrize("n", [5, 6, MAX_ARM_JOINTS])
def test_the_shared_block_and_the_frames_fit_any_arm(n):
    mine, fd = new_block(n)
    theirs = open_block(fd, n)
    theirs.write_state(np.arange(float(n)), 3.0)
    theirs.set_failed("a reason")
    assert mine.read_state() == (2.0, 3.0, list(np.arange(float(n)))) and mine.text() == "a reason"
    frame = command_frame(n)
    assert frame.size == 8 * (n + 2) and frame.unpack(close_frame(n))[0] != COMMAND


def test_an_arm_of_more_joints_than_any_is_refused():
    with pytest.raises(ValueError, match="1 to 32 joints"):
        new_block(MAX_ARM_JOINTS + 1)


# -- the command line ------------------------------------------------------------------------

@pytest.mark.parametrize("args, why", [
    (["--robot", "sim", "--state-topic", "/joint_states"], "are for --robot rosbridge://HOST:PORT"),
    (["--robot", "mujoco", "--ros-version", "2"], "are for --robot rosbridge://HOST:PORT"),
    (["--robot", "rosbridge://127.0.0.1:1", "--state-topic", "joint states"], "--state-topic 'joint states': not a ROS topic name"),
    (["--robot", "rosbridge://127.0.0.1:1", "--command-type", "JointCommand"], "'JointCommand' is not one of"),
    (["--robot", "rosbridge://127.0.0.1:1", "--command-type", "jointtrajectory"], "baxter is driven through its own"),
])
def test_ros_options_that_cannot_apply_exit_2_saying_why(args, why, tmp_path):
    res = afford("run", KITCHEN, "--input", f"replay:{OPERATOR}", "--no-realtime", *args, "-o", str(tmp_path / "l.csv"))
    assert res.returncode == 2 and why in res.stderr and "Traceback" not in res.stderr, res.stderr
    assert not (tmp_path / "l.csv").exists()


def test_run_lists_the_ros_options():
    res = afford("run", "--help")
    assert res.returncode == 0
    for option in ("--state-topic", "--command-topic", "--command-type", "--ros-version", "sensor_msgs/msg/JointState"):
        assert option in res.stdout
