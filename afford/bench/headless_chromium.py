"""The headless Chromium that the bench connects to a viewer, started below the control loop.

A child of a SCHED_FIFO process inherits it, so the browser is put back to ordinary
scheduling (`chrt -o 0`, where chrt exists) and niced like the viewer: on a shared machine
it must not take the tick's CPU. Its profile is a temporary folder, removed on stop.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile

from afford.viewer.chromium import FLAGS, find_chromium


class HeadlessChromium:
    """One browser showing `url`; `start` gives None where no chromium is installed."""

    def __init__(self, proc: subprocess.Popen, profile: str):
        self.proc, self.profile = proc, profile

    @classmethod
    def start(cls, url: str) -> HeadlessChromium | None:
        exe = find_chromium()
        if exe is None:
            return None
        profile = tempfile.mkdtemp(prefix="afford-bench-chromium-")
        ordinary = ["chrt", "-o", "0"] if shutil.which("chrt") else []
        proc = subprocess.Popen([*ordinary, "nice", "-n", "10", exe, *FLAGS, f"--user-data-dir={profile}", url],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return cls(proc, profile)

    def stop(self) -> None:
        self.proc.terminate()
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        shutil.rmtree(self.profile, ignore_errors=True)
