"""The live loop: operator input -> Supervisor -> robot, at 100 Hz on absolute deadlines.

One concept per module: `hand_message` (the UDP message), `udp_key` (its signature),
`live_types` (the input and robot interfaces, their samples and states), `udp_input`,
`replay_input`, `viewer_input`, `spacemouse_input`, `sim_robot` (the kinematic `sim`
robot), `rosbridge_robot`, `deadline_clock`, `loop_stats`, `session_log`, `live_loop`
(the loop itself) and `udp_sender` (an example tracker, `afford send`). The command is
`afford run` (afford/cli/cmd_run.py), whose options pick an input and a robot
(afford/cli/live_endpoints.py).
"""
