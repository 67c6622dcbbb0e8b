"""A rosbridge server on 127.0.0.1 that plays one Baxter arm and then lies about it, for the tests.

It speaks rosbridge's JSON protocol over a websocket (the part roslibpy uses: subscribe,
advertise, publish) and publishes /robot/joint_states at 100 Hz: the arm at its last
position command (a perfect follower, as the sim robot), both arms' names as Baxter sends
them. `lie(k, q)` turns the arm's seven positions, once the bridge has received k commands,
into the JSON text of the published positions: what a real bridge never sends (a 401-digit
integer, an arm 0.5 rad away, a joint past its limit).
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Callable

from websockets.exceptions import ConnectionClosed
from websockets.sync.server import ServerConnection, serve

JOINTS = ("s0", "s1", "e0", "e1", "w0", "w1", "w2")


def honest(_k: int, q: list[float]) -> str:
    return json.dumps(q)


class HostileBridge:
    """Use as a context manager; `port` is where it listens, `commands` what it received."""

    def __init__(self, q0: list[float], lie: Callable[[int, list[float]], str] = honest, arm: str = "left"):
        self.q = list(q0)
        self.lie = lie
        self.names = [f"{arm}_{j}" for j in JOINTS] + [f"{'right' if arm == 'left' else 'left'}_{j}" for j in JOINTS]
        self.command_topic = f"/robot/limb/{arm}/joint_command"
        self.commands: list[list[float]] = []  # as received, in order
        self.lies = 0  # states published with a lie in them
        self._server = serve(self._session, "127.0.0.1", 0)
        self.port = self._server.socket.getsockname()[1]
        self._thread = threading.Thread(target=self._server.serve_forever, daemon=True)

    def __enter__(self) -> HostileBridge:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._server.shutdown()
        self._thread.join(timeout=5)

    def _session(self, ws: ServerConnection) -> None:
        done = threading.Event()
        threading.Thread(target=self._publish, args=(ws, done), daemon=True).start()
        try:
            for raw in ws:
                msg = json.loads(raw)
                if msg.get("op") == "publish" and msg.get("topic") == self.command_topic:
                    cmd = msg["msg"]
                    if cmd.get("mode") == 1 and len(cmd.get("command", ())) == 7:
                        self.q = [float(v) for v in cmd["command"]]
                        self.commands.append(self.q)
        except ConnectionClosed:
            pass
        finally:
            done.set()

    def _publish(self, ws: ServerConnection, done: threading.Event) -> None:
        nxt = time.monotonic()
        while not done.is_set():
            q = list(self.q)
            text = self.lie(len(self.commands), q)
            self.lies += text != honest(0, q)
            other = ", 0.0" * 7
            state = (f'{{"op": "publish", "topic": "/robot/joint_states", "msg": {{"name": {json.dumps(self.names)}, '
                     f'"position": [{text[1:-1]}{other}], "velocity": [], "effort": []}}}}')
            try:
                ws.send(state)
            except ConnectionClosed:
                return
            nxt += 0.01
            time.sleep(max(0.0, nxt - time.monotonic()))
