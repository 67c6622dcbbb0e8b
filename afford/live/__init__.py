"""The live loop: operator input -> Supervisor -> robot, at 100 Hz on absolute deadlines.

One concept per module: `hand_message` (the UDP message), `udp_key` (its signature),
`live_types` (the input and robot interfaces, their samples and states), `udp_input`,
`replay_input`, `viewer_input`, `spacemouse_input`, `sim_robot` (the kinematic `sim`
robot), `rosbridge_robot` (an arm through rosbridge; its connection in a process of its
own, `rosbridge_link`, sharing `link_block`; the messages `ros_topics` picks, `baxter_protocol`
or `controller_protocol`), `deadline_clock`, `loop_stats`, `session_log`, `live_loop`
(the loop itself) and `udp_sender` (an example tracker, `afford send`). The command is
`afford run` (afford/cli/cmd_run.py), whose options pick an input and a robot
(afford/cli/live_endpoints.py; the ROS options afford/cli/ros_options.py).
"""
