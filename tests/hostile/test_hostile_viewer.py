"""The live viewer's websocket against pages and processes that are not the operator's.

Each client here is a real websocket client on 127.0.0.1 that speaks viser's protocol as
viser's page does: it sends the camera message a page sends on connecting, then drags the
hand gizmo (drag start, update, end) and clicks the gripper button (the button's id read
from the scene the server sends). Only the one that presents the session's token moves the
hand target or closes the gripper; the same messages from any other client change nothing.
"""

import os
import re
import signal
import socket
import struct
import subprocess
import sys
import time

import numpy as np
import pytest

pytest.importorskip("viser", reason="viser is not installed")

import msgspec  # viser's own dependencies: msgspec, websockets, zstandard
import viser
import zstandard
from viser import _messages as vm
from websockets.exceptions import ConnectionClosed
from websockets.sync.client import connect

from afford.errors import InputError
from afford.runtime.supervisor import Supervisor
from afford.viewer.live import LiveView

EVIL = "http://evil.example"
HAND = "/operator/hand"
BUTTON = "Close the gripper"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _until(condition, timeout: float = 15.0) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if condition():
            return True
        time.sleep(0.02)
    return False


class Page:
    """A websocket client of the viewer that sends what viser's page sends."""

    def __init__(self, port: int, path: str = "/", origin: str | None = None):
        self.ws = connect(f"ws://127.0.0.1:{port}{path}", origin=origin, open_timeout=20,
                          subprotocols=[f"viser-v{viser.__version__}"], max_size=None)

    def send(self, message) -> None:
        self.ws.send(msgspec.msgpack.encode(message.as_serializable_dict()))

    def look(self) -> None:
        """The camera message a page sends first: viser counts the client connected after it."""
        self.send(vm.ViewerCameraMessage(wxyz=(1.0, 0.0, 0.0, 0.0), position=(2.0, -1.0, 1.0), fov=1.0,
                                         near=0.01, far=100.0, image_height=600, image_width=800,
                                         look_at=(0.4, 0.1, 0.1), up_direction=(0.0, 0.0, 1.0)))

    def button_id(self, timeout: float = 30.0) -> str:
        """The gripper button's id, from the scene the server sends (the page draws it from there)."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            raw = self.ws.recv(timeout=max(0.1, end - time.monotonic()))
            n, m = struct.unpack_from("<QQ", raw)
            batch = msgspec.msgpack.decode(zstandard.ZstdDecompressor().decompress(raw[16:16 + m], n))
            for msg in batch["messages"]:
                if msg.get("type") == "GuiButtonMessage" and msg["props"]["label"] == BUTTON:
                    return msg["uuid"]
        raise AssertionError("the viewer never sent its gripper button")

    def drag(self, position) -> None:
        self.send(vm.TransformControlsDragStartMessage(name=HAND))
        self.ws.send(msgspec.msgpack.encode({"type": "TransformControlsUpdateMessage", "name": HAND,
                                             "wxyz": [1.0, 0.0, 0.0, 0.0], "position": list(position),
                                             "owner": ""}))  # as the page builds it
        self.send(vm.TransformControlsDragEndMessage(name=HAND))

    def click(self, uuid: str) -> None:
        self.send(vm.GuiUpdateMessage(uuid=uuid, updates={"value": True}))

    def close(self) -> None:
        self.ws.close()


@pytest.fixture(scope="module")
def live():
    sup = Supervisor("scenes/kitchen.yaml")
    view = LiveView(sup, port=_free_port(), robot=False, hand=True, rate=30.0)
    try:
        view.port  # noqa: B018 -- waits for the viewer process to listen
        yield view
    finally:
        view.close()


def _token_path(view: LiveView) -> str:
    return view.url.split(f"ws://127.0.0.1:{view.port}", 1)[1]


def _hand(view: LiveView):
    assert _until(lambda: view.hand() is not None)
    x, grip, _drivers = view.hand()
    return x.copy(), grip


def test_the_printed_address_drives_the_hand_and_the_gripper(live):
    """The control: these messages are the ones that drive, from a client with the token."""
    x0, grip0 = _hand(live)
    page = Page(live.port, _token_path(live), origin=f"http://127.0.0.1:{live.port}")
    try:
        page.look()
        uuid = page.button_id()
        assert _until(lambda: live.drivers >= 1)
        target = x0 + np.array([0.0, 0.04, 0.02])
        page.drag(tuple(float(v) for v in target))
        page.click(uuid)
        assert _until(lambda: _hand(live)[1] != grip0 and np.allclose(_hand(live)[0], target))
        for bad in [(float("nan"), 0.0, 0.0), (0.1, 0.2), (0.1, 0.2, 0.3, 0.4), ("a", "b", "c")]:
            refused = live.refused
            page.drag(bad)  # even from the driver: the hand stays where it was
            assert _until(lambda before=refused: live.refused > before), bad
            assert np.allclose(_hand(live)[0], target), bad
    finally:
        page.close()
    assert _until(lambda: live.drivers == 0)
    live.command("hand", tuple(x0))  # back where the other tests expect it
    if _hand(live)[1] != grip0:
        live.command("click")


@pytest.mark.parametrize(("origin", "path"), [
    (None, "/"),  # a local process, no token
    ("same", "/"),  # the plain address in a browser
    ("same", "/not-the-token"),  # a guess
    (None, "/not-the-token"),
])
def test_a_client_without_the_token_watches_but_does_not_drive(live, origin, path):
    x0, grip0 = _hand(live)
    refused = live.refused
    page = Page(live.port, path, origin=f"http://127.0.0.1:{live.port}" if origin == "same" else origin)
    try:
        page.look()
        uuid = page.button_id()  # it watches: the scene and the controls reach it
        page.drag(tuple(float(v) for v in x0 + np.array([0.2, -0.2, 0.1])))
        page.click(uuid)
        _until(lambda: live.refused >= refused + 4 or _hand(live)[1] != grip0)
        time.sleep(0.2)  # a few of the viewer's readings more
        x, grip = _hand(live)
        assert np.array_equal(x, x0) and grip == grip0
        assert live.refused == refused + 4 and live.drivers == 0  # the drag's three messages, the click
    finally:
        page.close()


def test_frames_viser_cannot_read_are_dropped_and_the_client_still_watches(live):
    refused = live.refused
    page = Page(live.port, "/", origin=None)
    try:
        page.ws.send("a text frame")
        page.ws.send(b"\xc1 not msgpack")
        page.ws.send(msgspec.msgpack.encode({"type": "NoSuchMessage"}))
        page.look()
        page.button_id()
        assert _until(lambda: live.refused >= refused + 3)
    finally:
        page.close()


def test_nobody_may_share_the_viewer_beyond_this_machine():
    """viser's share tunnel (a public address) is asked for by a message any page may send.
    Without the hand (a replay's viewer) the other controls stay every page's."""
    from afford.viewer.app import Viewer
    from afford.viewer.world import World

    world = World(Supervisor("scenes/kitchen.yaml").spec)
    share = msgspec.msgpack.encode(vm.ShareUrlRequest().as_serializable_dict())
    click = msgspec.msgpack.encode(vm.GuiUpdateMessage(uuid="u", updates={}).as_serializable_dict())
    for token in ("t", None):
        viewer = Viewer(world, robot=False, port=_free_port(), token=token)
        try:
            gate = viewer.gate
            gate.drivers.add(7)  # as a client with the token
            assert not gate.allows(7, share) and not gate.allows(8, share)
            assert gate.allows(7, click) and gate.allows(8, click) == (token is None)
        finally:
            viewer.stop()


@pytest.mark.parametrize("with_token", [False, True])
def test_a_page_from_another_site_is_disconnected_before_it_sees_or_drives_anything(live, with_token):
    x0, grip0 = _hand(live)
    refused = live.refused
    page = Page(live.port, _token_path(live) if with_token else "/", origin=EVIL)
    try:
        with pytest.raises(ConnectionClosed) as closed:
            page.look()
            page.drag(tuple(float(v) for v in x0 + np.array([0.2, -0.2, 0.1])))
            page.button_id(timeout=10)
        assert closed.value.rcvd is not None and closed.value.rcvd.code == 1008
        assert _until(lambda: live.refused >= refused + 1)
        x, grip = _hand(live)
        assert np.array_equal(x, x0) and grip == grip0
    finally:
        page.close()


def _taken(port: int) -> socket.socket:
    s = socket.socket()
    s.bind(("127.0.0.1", port))
    s.listen()
    return s


def test_a_port_given_and_taken_is_refused():
    sup = Supervisor("scenes/kitchen.yaml")
    port = _free_port()
    with _taken(port):
        view = LiveView(sup, port=port, robot=False, hand=True)
        try:
            with pytest.raises(InputError, match=f"port {port} on 127.0.0.1 is taken"):
                view.url  # noqa: B018
        finally:
            view.close()


def test_view_refuses_an_explicit_port_that_is_taken():
    from cli_in_process import afford

    port = _free_port()
    with _taken(port):
        run = afford("view", "scenes/kitchen.yaml", "--no-robot", "--port", str(port))
    assert run.returncode == 2 and f"port {port} on 127.0.0.1 is taken" in run.stderr, run.stderr
    assert "Traceback" not in run.stderr


def test_the_default_port_taken_moves_to_the_next_free_one_and_says_so():
    sup = Supervisor("scenes/kitchen.yaml")
    try:
        held = _taken(8080)
    except OSError:
        held = None  # another program has it: taken all the same
    try:
        view = LiveView(sup, robot=False)
        try:
            assert view.port != 8080 and "port 8080 was taken" in view.notice
        finally:
            view.close()
    finally:
        if held is not None:
            held.close()


@pytest.mark.slow  # the CLI's start (IK, the viewer process): several seconds
def test_run_refuses_an_explicit_viewer_port_that_is_taken(tmp_path):
    port = _free_port()
    with _taken(port):
        proc = subprocess.run([sys.executable, "-m", "afford", "run", "scenes/kitchen.yaml", "--input",
                               f"viewer:{port}", "--robot", "sim", "--seconds", "1", "-q",
                               "-o", str(tmp_path / "log.csv")],
                              capture_output=True, text=True, timeout=240)
    assert proc.returncode == 2, proc.stderr
    assert f"--input viewer:{port}: port {port} on 127.0.0.1 is taken" in proc.stderr
    assert "Traceback" not in proc.stderr


def _free(port: int) -> bool:
    """Nothing listens on the port: it can be bound again (connections left in TIME_WAIT aside)."""
    with socket.socket() as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            return False
        return True


@pytest.mark.slow  # the CLI's start (IK, the viewer process): several seconds
def test_the_viewer_ends_when_run_view_is_killed(tmp_path):
    said = tmp_path / "stderr.txt"
    with open(said, "w") as err:  # a file, not a pipe: a pipe nobody reads would stall the orphan
        proc = subprocess.Popen([sys.executable, "-m", "afford", "run", "scenes/kitchen.yaml", "--input",
                                 "replay:scenes/recordings/kitchen_operator.csv", "--robot", "sim",
                                 "--view", "--seconds", "300", "-q", "-o", str(tmp_path / "log.csv")],
                                stdout=subprocess.DEVNULL, stderr=err)
    try:
        found = re.compile(r"^view: http://127\.0\.0\.1:(\d+)/", re.M)
        assert _until(lambda: found.search(said.read_text()) is not None or proc.poll() is not None,
                      timeout=180)
        m = found.search(said.read_text())
        assert m is not None, f"afford run --view printed no address: {said.read_text()}"
        port = int(m.group(1))
        assert not _free(port)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
        assert _until(lambda: _free(port), timeout=5.0), "the viewer still serves its page"
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait(timeout=10)


BUTTON_JS = "[...document.querySelectorAll('button')].find(e => e.textContent.includes('the gripper'))"


@pytest.mark.slow  # software WebGL in headless chromium on a shared machine: a minute or more
def test_in_chromium_the_printed_address_drives_and_the_plain_one_only_watches():
    from chromium_cdp import Browser, find_chromium

    if find_chromium() is None:
        pytest.skip("Debian's chromium is not installed (`apt-get install chromium`); this test "
                    "clicks the real page")
    sup = Supervisor("scenes/kitchen.yaml")
    view = LiveView(sup, port=_free_port(), robot=False, hand=True, rate=30.0)
    try:
        with Browser(view.address) as b:  # the address without the token
            assert b.wait_for(f"!!({BUTTON_JS})", 180), "the page never showed the gripper button"
            assert b.wait_for("document.body.innerText.includes('watching')", 30)
            refused = view.refused
            b.eval(f"{BUTTON_JS}.click()")
            assert _until(lambda: view.refused > refused, 30), "the click never reached the viewer"
            assert _hand(view)[1] == 0.0 and view.drivers == 0
            b.open(view.url)  # the printed address
            assert b.wait_for(f"!!({BUTTON_JS})", 180)
            assert _until(lambda: view.drivers == 1, 30)
            b.eval(f"{BUTTON_JS}.click()")
            assert _until(lambda: _hand(view)[1] == 1.0, 30), "the printed address does not drive"
            assert b.wait_for(f"{BUTTON_JS}.textContent.includes('Open the gripper')", 30)
            assert not b.eval("document.body.innerText.includes('watching')")
    finally:
        view.close()
