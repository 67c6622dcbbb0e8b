"""Ask the OS to run the control loop before ordinary work, as real-time robot loops do.

On Linux with the right (root or CAP_SYS_NICE), the process gets SCHED_FIFO at a modest
priority; the threads and processes it starts afterwards inherit it (the rosbridge link
process steps one priority under it, rosbridge_link), so the loop never waits on one the
scheduler has put aside. Without the right it tries a nicer
niceness and, failing that, says it runs with ordinary scheduling. The loop sleeps most
of each period, so this costs the rest of the machine nothing but the loop's own work.
Python's thread switch interval is shortened too: a waking loop waits at most that long
for the interpreter lock (the 3D mouse's reading thread is the one that shares it).
"""

from __future__ import annotations

import os
import sys

FIFO_PRIORITY = 10  # of 1..99: above every ordinary process, below the kernel's own threads
SWITCH_INTERVAL = 2e-4  # [s] (Python's default is 5 ms, half a control period)


def make_realtime() -> str:
    """Raise this process's scheduling class as far as allowed; returns what it got."""
    sys.setswitchinterval(SWITCH_INTERVAL)
    if hasattr(os, "sched_setscheduler") and hasattr(os, "SCHED_FIFO"):
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(FIFO_PRIORITY))
            return f"SCHED_FIFO priority {FIFO_PRIORITY}"
        except (OSError, PermissionError):
            pass
    try:
        os.nice(-10)
        return "niceness -10 (SCHED_FIFO not permitted)"
    except (OSError, PermissionError, AttributeError):
        return "ordinary scheduling (no right to raise it; deadline misses are likelier on a busy machine)"


def make_ordinary() -> None:
    """Back to ordinary scheduling (after a measurement inside a longer process)."""
    sys.setswitchinterval(0.005)
    if hasattr(os, "sched_setscheduler") and hasattr(os, "SCHED_OTHER"):
        try:
            os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
        except (OSError, PermissionError):
            pass

