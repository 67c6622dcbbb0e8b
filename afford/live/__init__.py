"""The live loop: operator input -> Supervisor -> robot, at 100 Hz on absolute deadlines.

One concept per module: `hand_message` (the UDP message), `udp_key` (its signature),
`operator_source` (the input interface and its factory), `udp_input`, `replay_input`,
`viewer_input`, `robot_link` (the Robot interface, the kinematic `sim` robot and the
factory), `rosbridge_robot`, `deadline_clock`, `loop_stats`, `session_log`, `live_loop`
(the loop itself) and `udp_sender` (an example tracker, `afford send`). The command is
`afford run` (afford/cli/cmd_run.py).
"""
