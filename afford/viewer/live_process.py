"""The live viewer's own process: it reads the newest tick from the shared block and draws it
at most `rate` times a second, and ends with the process that started it."""

from __future__ import annotations

import math
import multiprocessing as mp
import os
import queue
import threading

import numpy as np

from afford.errors import InputError
from afford.viewer.app import DEFAULT_PORT
from afford.viewer.live_block import BlockLayout, seq_read, seq_write
from afford.viewer.world import Frame, World


def frame_of(world: World, L: BlockLayout, a: np.ndarray, why: dict[str, str] | None = None) -> Frame:
    s = L.slices
    state = L.states[int(a[s["state"]][0])] if a[s["state"]][0] >= 0 else world.spec.initial
    k = int(a[s["intent"]][0])
    objects = {n: a[s["objects"]][3 * i:3 * i + 3].copy() for i, n in enumerate(L.nodes)}
    offset = a[s["offset"]].copy()
    held = world.held(state)
    if held is not None:  # the held object rides with the gripper
        for node, obj in world.object_of.items():
            if obj == world.object_of.get(held):
                objects[node] = a[s["ee"]] - offset
    probs = {n: float(p) for n, p in zip(L.nodes, a[s["probs"]]) if math.isfinite(p)}
    states = {}
    for obj, v in zip(L.stateful, a[s["world"]]):
        if math.isfinite(v) and 0 <= int(v) < len(world.stateful[obj]):
            states[obj] = world.stateful[obj][int(v)]
    return Frame(t=float(a[s["t"]][0]), state=state, ref=a[s["ref"]].copy(),
                 cref=a[s["cref"]].copy(), ee=a[s["ee"]].copy(), q=a[s["q"]].copy(),
                 gripper=float(a[s["gripper"]][0]), intent=L.nodes[k] if k >= 0 else None,
                 probs=probs, objects=objects, held_offset=offset, object_states=states,
                 object_why={o: (why or {}).get(o, "initial") for o in states})


def _end_with_parent() -> None:
    """End this process as soon as the process that started it is gone, however it went (a
    daemon process is ended only by a parent that exits normally)."""
    parent = mp.parent_process()
    if parent is None:
        return

    def watch() -> None:
        from multiprocessing.connection import wait

        wait([parent.sentinel])
        os._exit(0)  # nobody is left to stop the viewer: free its port at once

    threading.Thread(target=watch, name="afford-viewer-parent", daemon=True).start()


def serve(spec, arm, joints, scene, rate, host, port, token, robot, block, events, changes, shown,
           shown_world, drawn, clients, drivers, refused, url, stop, hand_start, hand_block,
           commands, applied):
    """The viewer process: draw the latest tick at most `rate` times a second until stopped."""
    import sys

    from afford.viewer.app import Viewer, scene_shapes
    from afford.viewer.hand_controls import HandControls

    _end_with_parent()
    # viser's banner and "Server stopped": the parent prints the address itself, and its
    # stdout may be a JSON report
    sys.stdout = open(os.devnull, "w")  # noqa: SIM115 -- for the process's life
    if hasattr(os, "sched_setscheduler"):
        try:  # a child inherits the loop's SCHED_FIFO: the viewer must never preempt the loop
            os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
        except OSError:
            pass
    try:
        os.nice(10)  # below the control loop: on a busy machine the tick gets the CPU first
    except OSError:
        pass

    world = World(spec)
    L = BlockLayout(world, joints)
    shapes, base = scene_shapes(scene) if scene is not None else ({}, None)
    try:
        viewer = Viewer(world, f"live · {spec.scene}", shapes, base, arm, robot, host,
                        DEFAULT_PORT if port is None else port, exact_port=port is not None, token=token)
    except InputError as refusal:
        url.put(("refused", str(refusal)))
        return
    controls = None if hand_start is None else HandControls(viewer.server, viewer.gate, hand_start)
    url.put(("listening", viewer.server.get_port()))
    buf = np.frombuffer(block, dtype=np.float64)
    hand = np.frombuffer(hand_block, dtype=np.float64)
    last_seq = None
    reasons: dict[str, str] = {}  # stateful object -> why it is in its state
    try:
        while not stop.wait(1.0 / rate):
            clients.value = len(viewer.server.get_clients())
            drivers.value, refused.value = len(viewer.gate.drivers), viewer.gate.refused
            if controls is not None:
                while True:  # a drag or a click from a script or a test, as a driving page's
                    try:
                        msg = commands.get_nowait()
                    except queue.Empty:
                        break
                    if msg[0] == "hand":
                        controls.move(msg[1])
                    elif msg[0] == "click":
                        controls.toggle()
                    applied.value += 1
                seq_write(hand, [*controls.position, controls.grip])
            while True:
                try:
                    ct, obj, _st, reason = changes.get_nowait()
                except queue.Empty:
                    break
                reasons[str(obj)] = f"{reason} at {float(ct):.2f} s"
                last_seq = None  # redraw: the panel's reasons changed
            while True:
                try:
                    t, e, why = events.get_nowait()
                except queue.Empty:
                    break
                viewer.panel.note_events(Frame(t, "", *(np.zeros(3),) * 3, np.zeros(7),
                                               events=(e,), why=(why,)))
            a = seq_read(buf)
            if a is None or a[0] == last_seq:
                continue
            last_seq = a[0]
            f = frame_of(world, L, a, reasons)
            viewer.show(f)
            shown.value = L.states.index(f.state)
            for i, obj in enumerate(L.stateful):
                st = f.object_states.get(obj)
                shown_world[i] = world.stateful[obj].index(st) if st is not None else -1
            drawn.value += 1
    finally:
        viewer.stop()
