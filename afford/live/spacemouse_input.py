"""`spacemouse`: a 3D mouse (3Dconnexion, through the optional `pyspacemouse`) moves the hand.

The puck's translation is a velocity: full deflection moves the hand SPEED [m/s] along the
robot base axes (x forward, y left, z up), from where the gripper is at the start and kept
inside REACH [m] of it. The first button toggles the gripper. The device is read on its
own thread at RATE, so an HID read never lands in a control tick; a device that stops
answering stops the samples, and the loop holds.

pyspacemouse needs the hidapi library and read access to the device (a udev rule on Linux):
`pip install 'afford[spacemouse]'`.
"""

from __future__ import annotations

import importlib
import threading
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from afford.errors import InputError
from afford.live.live_types import Sample

SPEED = 0.15  # [m/s] at full deflection
REACH = 0.4  # [m] from the start position, per axis
RATE = 100.0  # [Hz] device reads
DEADBAND = 0.05  # of full deflection: a resting puck does not drift


def _open_device() -> Any:
    try:
        # an optional, untyped package: imported by name, so mypy needs neither it nor stubs
        pyspacemouse: Any = importlib.import_module("pyspacemouse")
    except ImportError:
        raise InputError("--input spacemouse needs pyspacemouse: pip install 'afford[spacemouse]'") from None
    try:
        return pyspacemouse.open()
    except Exception as e:
        raise InputError(f"--input spacemouse: no 3D mouse could be opened ({e}); is one plugged in "
                         "and readable (udev rule)?") from None


class SpaceMouseInput:
    """Integrates the puck's deflection into a hand position; `open_device` is for tests."""

    description = "spacemouse"

    def __init__(self, start: np.ndarray | None = None, open_device: Callable[[], Any] = _open_device):
        self.bad, self.last_problem = 0, ""
        self._origin = np.array(start if start is not None else (0.65, 0.2, 0.15), dtype=float)
        self._x = self._origin.copy()
        self._gripper, self._pressed = 0.0, False
        self._newest: Sample | None = None
        self._dev = open_device()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._read_loop, name="spacemouse", daemon=True)
        self._thread.start()

    def _read_loop(self) -> None:
        last = time.monotonic()
        while not self._stop.wait(1.0 / RATE):
            try:
                s = self._dev.read()
            except Exception as e:
                self.bad += 1
                self.last_problem = f"the 3D mouse stopped answering ({e})"
                return
            now = time.monotonic()
            self.advance(s, now - last, now)
            last = now

    def advance(self, state: Any, dt: float, now: float) -> None:
        """One device reading: move the hand by its deflection over dt [s], the button toggles."""
        v = np.array([float(state.x), float(state.y), float(state.z)])
        if not np.all(np.isfinite(v)):
            self.bad += 1
            self.last_problem = "the 3D mouse gave a non-finite reading"
            return
        v = np.clip(v, -1.0, 1.0)
        v[np.abs(v) < DEADBAND] = 0.0
        self._x = np.clip(self._x + SPEED * v * min(dt, 0.1), self._origin - REACH, self._origin + REACH)
        buttons = list(getattr(state, "buttons", []) or [])
        pressed = bool(buttons and buttons[0])
        if pressed and not self._pressed:
            self._gripper = 1.0 - self._gripper
        self._pressed = pressed
        self._newest = Sample(self._x.copy(), self._gripper, now)

    def poll(self, now: float) -> Sample | None:
        return self._newest

    @property
    def finished(self) -> bool:
        return False

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=1.0)
        try:
            self._dev.close()
        except Exception:
            pass
