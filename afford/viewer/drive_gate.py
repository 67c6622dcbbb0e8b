"""Who may drive a viewer: each websocket client's Origin and session token, read at its handshake.

A page from another site (a foreign `Origin`) is disconnected before it is sent anything.
A client that presents the session's token, as the websocket path that the printed address
makes viser's page connect to, may drive the operator's hand; every other client watches:
of its messages only its camera's reach viser, the rest are dropped and counted. Nobody
may ask viser to share the viewer beyond this machine (its share tunnel).
viser has no public hook on the handshake nor on a client's messages: the request is read
from its websocket server's table of open connections (`WebsockServer._live_connections`)
and the client's connection's `recv` is wrapped before viser reads from it; a viser
without that table is refused at start, so that nobody drives unchecked.
"""

from __future__ import annotations

import hmac
import secrets
from typing import Any

import numpy as np

FOREIGN_ORIGIN = 1008  # websocket close code: policy violation
TOKEN_BYTES = 16  # 128 random bits: not to be guessed by a local process or a web page
WATCHING = frozenset({"ViewerCameraMessage"})  # what a watching page sends that viser may read
NOBODY = frozenset({"ShareUrlRequest", "ShareUrlDisconnect"})  # the viewer stays on this machine
POSE = {"position": 3, "wxyz": 4}  # a gizmo drag's numbers, which viser applies unchecked


def finite_pose(message: Any) -> bool:
    """A gizmo drag's position and orientation: 3 and 4 finite numbers."""
    for field, n in POSE.items():
        try:
            v = np.asarray(getattr(message, field), dtype=float)
        except (TypeError, ValueError):
            return False
        if v.shape != (n,) or not np.all(np.isfinite(v)):
            return False
    return True


def new_token() -> str:
    """A fresh session token (URL-safe characters only)."""
    return secrets.token_urlsafe(TOKEN_BYTES)


def drive_url(host: str, port: int, token: str) -> str:
    """The page's address that drives: viser's page connects its websocket to the address in
    its `websocket` query parameter, whose path carries the token to the handshake."""
    return f"http://{host}:{port}/?websocket=ws://{host}:{port}/{token}"


class DriveGate:
    """Checks every client of a viser server as it connects.

    Args:
        server: the viser.ViserServer, already listening.
        host: the address it serves (its Origin, and localhost's, are the page's own).
        token: the session's token; None: a viewer without the hand (a replay's, or `--view`
            alone), whose other controls (the replay's slider) any page of the right Origin uses.
    """

    def __init__(self, server: Any, host: str, token: str | None):
        port = server.get_port()
        self._origins = {f"http://{host}:{port}", f"http://localhost:{port}"}
        self._path = None if token is None else f"/{token}".encode()
        self.drivers: set[int] = set()  # client ids that presented the token
        self.refused = 0  # connections from a foreign Origin, and drive messages ignored
        websock = getattr(server, "_websock_server", None)
        self._connections = getattr(websock, "_live_connections", None)
        from viser.infra import Message

        self._decode = Message.deserialize
        if websock is None or not isinstance(self._connections, dict):
            raise RuntimeError("this viser does not show afford its clients' handshakes "
                               "(viser.infra.WebsockServer._live_connections); install viser 1.1")
        websock.on_client_connect(self._admit)
        websock.on_client_disconnect(self._leave)
        websock.disconnect_all_clients()  # any that came before the check: they reconnect through it

    def may_drive(self, client_id: int | None) -> bool:
        return client_id in self.drivers

    def refuse(self) -> None:
        """Count a drive message from a client that may only watch (the caller ignores it)."""
        self.refused += 1

    def allows(self, client_id: int, raw: Any) -> bool:
        """Whether viser may read this message of this client (a websocket frame)."""
        try:
            message = self._decode(raw) if isinstance(raw, bytes) else None
        except Exception:  # anything viser cannot read (it would end the connection): dropped
            message = None
        kind = type(message).__name__
        if message is None or kind in NOBODY:
            return False
        if kind == "TransformControlsUpdateMessage" and not finite_pose(message):
            return False
        return kind in WATCHING or self._path is None or self.may_drive(client_id)

    def _screen(self, ws: Any, client_id: int) -> None:
        """Drop the messages this client may not send before viser reads them."""
        recv = ws.recv

        async def screened(*args: Any, **kwargs: Any) -> Any:
            while True:
                raw = await recv(*args, **kwargs)
                if self.allows(client_id, raw):
                    return raw
                self.refuse()

        ws.recv = screened

    async def _admit(self, client: Any) -> None:
        ws = self._connections.get(client.client_id) if self._connections is not None else None
        request = getattr(ws, "request", None)
        if ws is None or request is None:
            return  # no handshake to read: the client watches
        origin = request.headers.get("Origin")
        if origin is not None and origin not in self._origins:
            self.refused += 1
            await ws.close(FOREIGN_ORIGIN, "afford: a page from another site may not use this viewer")
            return
        path = request.path.encode("utf-8", "surrogateescape")
        if self._path is not None and hmac.compare_digest(path, self._path):
            self.drivers.add(client.client_id)
        self._screen(ws, client.client_id)

    def _leave(self, client: Any) -> None:
        self.drivers.discard(client.client_id)
