"""A screenshot of a viewer page, live or exported, in headless Chromium (`afford screenshot`).

Chromium's own `--screenshot` shoots at the page's load event, before viser's client has
connected or played anything (a blank picture), and `--virtual-time-budget` never returns on
these pages: their websocket and the player's timers keep virtual time from running out.
So the page is driven over the DevTools protocol instead: opened at the size asked for,
waited on until afford's panel is on it, for an exported page put at the time asked for
(through the player's own time field, so scene, player and panel agree), given a few seconds
for software WebGL to draw the scene, cleared of viser's notifications, and shot.
"""

from __future__ import annotations

import time
import urllib.parse
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from afford.errors import InputError

if TYPE_CHECKING:
    from afford.viewer.chromium import Browser

LOOPBACK = ("127.0.0.1", "localhost")
PANEL = "document.getElementById('afford-state-name')"
PLAYER_TIME = "document.querySelector('.mantine-NumberInput-input')"  # the exported page's player
DISMISS = ("document.querySelectorAll('.mantine-Notification-root button, "
           ".mantine-Notification-closeButton').forEach(b => b.click())")


@dataclass(frozen=True)
class Shot:
    """What was shot: the file, its size [px], and what the panel showed (time text, state)."""

    path: Path
    width: int
    height: int
    time: str
    state: str


def page_url(page: str) -> str:
    """The address to open: an http address on this machine, or a file (an exported page, as
    a path or a file:// address).

    Raises:
        InputError: an address beyond the loopback, or neither an address nor a file.
    """
    parts = urllib.parse.urlsplit(page)
    if parts.scheme in ("http", "https"):
        if parts.hostname not in LOOPBACK:
            raise InputError(f"{page}: only a viewer on this machine (127.0.0.1) is shot")
        return page
    if parts.scheme == "file":  # an exported page with a fragment: FILE.html#afford-whole
        if not Path(urllib.parse.unquote(parts.path)).is_file():
            raise InputError(f"{page}: no such file")
        return page
    path = Path(page)
    if not path.is_file():
        raise InputError(f"{page}: no such file, and not an address http://127.0.0.1:PORT/")
    return path.resolve().as_uri()


def shoot(page: str, out: str | Path, width: int = 1280, height: int = 800, wait: float = 15.0,
          at: float | None = None, timeout: float = 120.0) -> Shot:
    """Screenshot `page` (a viewer's address or an exported .html) into the PNG `out`.

    wait: seconds for the scene to be drawn once the panel is there; at: an exported page's
    time [s] to pause its player at; timeout: seconds for the panel to appear.

    Raises:
        InputError: no chromium, a page that is not a viewer's, a time on a live page.
    """
    from afford.viewer.chromium import Browser, find_chromium

    url = page_url(page)
    if find_chromium() is None:
        raise InputError("chromium is not installed; on Debian: apt-get install chromium")
    with Browser("about:blank") as b:
        b.viewport(width, height)
        b.open(url)
        if not b.wait_for(f"{PANEL} !== null", timeout):
            raise InputError(f"{page}: no afford panel on the page within {timeout:g} s; is it a "
                             "viewer's address (is the viewer still running) or an exported page?")
        if at is not None:
            _seek(b, page, at)
        time.sleep(wait)
        b.eval(DISMISS)
        time.sleep(0.5)
        path = b.screenshot(out)  # then what the panel shows: a live page's moves on meanwhile
        shown = b.eval(f"[(document.getElementById('afford-t') || {{}}).textContent || '', {PANEL}.textContent]")
    return Shot(path, width, height, str(shown[0]).strip(), str(shown[1]))


def _seek(b: Browser, page: str, at: float) -> None:
    """Pause an exported page's player at `at` seconds, typed into its time field."""
    if not b.wait_for(f"{PLAYER_TIME} !== null", 60):
        raise InputError(f"{page}: --time is for an exported page (its player); this page has none")
    for _ in range(5):  # typing pauses the player; a tick already under way may move it on once
        b.eval(f"{PLAYER_TIME}.focus(); {PLAYER_TIME}.select()")
        b.call("Input.insertText", text=f"{at:g}")
        b.eval(f"{PLAYER_TIME}.blur()")
        time.sleep(0.3)
        if b.eval("(document.getElementById('afford-t') || {}).textContent") == f"{at:.2f}":
            return
