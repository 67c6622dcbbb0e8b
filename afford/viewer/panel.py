"""The viewer's side panel: the supervisor's state machine with the current state marked, the
intention probabilities, the object states, and the last events with their reasons.

Everything shown comes from the scene's identifiers (checked by the validator) or from the
log; it is still HTML-escaped, since a log is untrusted input.
"""

from __future__ import annotations

import html
from collections import deque
from typing import Any

from afford.viewer.fsm_near import near_html
from afford.viewer.fsm_picture import CURRENT, FsmPicture
from afford.viewer.world import Frame, World

EVENTS_SHOWN = 8
BLOCK = "font-size:0.85em;padding:0 0.75em"  # viser's HTML elements have no margin of their own
KIND_COLOUR = {"free_motion": "#9e9e9e", "action": "#1e78ff", "holding": "#2ca02c",
               "interaction": "#d62728"}


def fsm_html(world: World, current: str, picture: FsmPicture | None = None) -> str:
    """The state machine with the current state lit, and where it can go from here.

    A drawing (states as boxes, transitions as arrows with their triggers) when `picture`
    fits the panel; for a larger machine the current state and its neighbours, large
    (afford.viewer.fsm_near; the whole machine is `whole_html`); without a picture the
    states as a list.
    """
    head = (f'<div id="afford-state" style="{BLOCK}">'
            f'<b>state</b>: <span id="afford-state-name">{html.escape(current)}</span>')
    if picture is not None and not picture.fits:  # the neighbourhood says where it goes
        return f"{head}{fsm_div(current, near_html(world.spec.to_dict(), current))}</div>"
    body = (fsm_div(current, picture.svg(current)) if picture is not None
            else state_list_html(world, current))
    out = [t for t in world.spec.transitions if t.source == current]
    nxt = ", ".join(f"{html.escape(t.trigger)}{':' + html.escape(t.target) if t.target else ''} → "
                    f"{html.escape(t.dest)}" for t in out) or "none"
    return f'{head}{body}<div style="color:#666">next: {nxt}</div></div>'


def fsm_div(current: str, inner: str) -> str:
    """The element the state machine's view is in (`afford-fsm`, naming the current state)."""
    return (f'<div id="afford-fsm" data-current-state="{html.escape(current)}" '
            f'style="margin:4px 0">{inner}</div>')


WHOLE_ID = "afford-whole"
# over the 3D view, beside the panel: the whole machine wants more room than the panel has
WHOLE_BOX = ("overflow:auto;position:fixed;left:12px;top:12px;right:{right}px;bottom:64px;z-index:1000;"
             "background:#fff;border:1px solid #bbb;border-radius:6px;box-shadow:0 2px 12px rgba(0,0,0,.25)")


def whole_html(world: World, picture: FsmPicture, right: int = 350) -> str:
    """The whole machine for a box that scrolls (pans): its picture, or past the picture's
    bound the list of its states, nothing lit (`whole_lit_html` lights the current one); a
    box fixed over the 3D view, `right` pixels from the window's right edge (the panel's room)."""
    inner = picture.whole() or state_list_html(world, None)
    return f'<div id="{WHOLE_ID}" style="{WHOLE_BOX.format(right=right)}">{inner}</div>'


def whole_lit_html(world: World, current: str, picture: FsmPicture) -> str:
    """The style rule that lights `current` in `whole_html` (a separate element, so that the
    whole machine is not redrawn, nor its scrolling undone, when the state changes)."""
    if picture.whole():
        css = picture.lit_css(current, f"#{WHOLE_ID}")
    elif current in world.spec.by_name:
        k = list(world.spec.by_name).index(current)
        css = f'#{WHOLE_ID} #afford-list-{k}{{background:{CURRENT};color:#fff;font-weight:bold}}'
    else:
        css = ""
    return f"<style>{css}</style>"


def state_list_html(world: World, current: str | None) -> str:
    """The states as a list, the current one lit (None: none)."""
    rows = []
    for k, (name, s) in enumerate(world.spec.by_name.items()):
        on = name == current
        style = (f"background:{CURRENT};color:#fff;font-weight:bold" if on
                 else f"border-left:4px solid {KIND_COLOUR.get(s.kind, '#999')}")
        mark = ' data-current="1"' if on else ""
        rows.append(f'<tr><td id="afford-list-{k}" style="{style};padding:1px 6px" '
                    f'data-state="{html.escape(name)}"{mark}>{html.escape(name)}</td></tr>')
    return f'<table style="border-collapse:collapse;margin:4px 0">{"".join(rows)}</table>'


def probs_html(frame: Frame) -> str:
    """Bars of the intention probabilities, the intended target named."""
    if not frame.probs:
        who = html.escape(frame.intent) if frame.intent else "none"
        return (f'<div style="{BLOCK}"><b>intention</b>: {who}'
                '<div style="color:#666">(this source gives no probabilities)</div></div>')
    bars = []
    for name, p in sorted(frame.probs.items(), key=lambda kv: -kv[1]):
        w = max(0.0, min(1.0, p)) * 100
        colour = CURRENT if name == frame.intent else "#1e78ff"
        bars.append(f'<div>{html.escape(name)} {p:.2f}<div style="background:#eee;height:6px">'
                    f'<div style="width:{w:.0f}%;background:{colour};height:6px"></div></div></div>')
    who = html.escape(frame.intent) if frame.intent else "none"
    return f'<div style="{BLOCK}"><b>intention</b>: {who}{"".join(bars)}</div>'


def objects_html(world: World, frame: Frame) -> str:
    """Each object: where it is, whether it is held, and for a stateful object the state it
    is in now (the run time's, from the log or the live supervisor) and why."""
    held = world.held(frame.state)
    held_obj = world.object_of.get(held) if held else None
    rows = []
    for obj in world.objects():
        nodes = [n for n, o in world.object_of.items() if o == obj]
        p = frame.objects.get(nodes[0])
        where = "" if p is None else f"({p[0]:.2f}, {p[1]:.2f}, {p[2]:.2f})"
        state = ""
        if obj in world.stateful:
            now = frame.object_states.get(obj)
            why = frame.object_why.get(obj, "")
            state = (f' · <span data-object-state="{html.escape(obj)}"><b>{html.escape(now)}</b></span>'
                     + (f' <span style="color:#666">({html.escape(why)})</span>' if why else "")
                     if now else " · state unknown")
        tag = " · <b>held</b>" if obj == held_obj else ""
        rows.append(f"<div>{html.escape(obj)} {where}{state}{tag}</div>")
    return f'<div style="{BLOCK}"><b>objects</b>{"".join(rows)}</div>'


class Panel:
    """The GUI panel of one viewer; `show(frame)` refreshes it (from the viewer's thread)."""

    def __init__(self, server: Any, world: World, title: str):
        self.world = world
        self.picture = FsmPicture(world.spec.to_dict())  # laid out once; a picture per state, cached
        gui = server.gui
        gui.add_markdown(f"**afford** · {html.escape(title)}")
        self._time = gui.add_html("")
        self._fsm = gui.add_html("")
        self._whole_lit = None
        if not self.picture.fits:  # the panel shows the neighbourhood; the whole machine a click away
            with gui.add_folder(f"the whole machine ({len(world.states)} states)", expand_by_default=False):
                gui.add_html(whole_html(world, self.picture))
                self._whole_lit = gui.add_html("")
        self._probs = gui.add_html("")
        self._objects = gui.add_html("")
        self._events_html = gui.add_html("")
        self._events: deque[tuple[float, str, str]] = deque(maxlen=EVENTS_SHOWN)
        self._last_state: str | None = None

    def note_events(self, frame: Frame) -> None:
        """Remember this frame's events (call for every frame, also the ones not shown)."""
        for k, e in enumerate(frame.events):
            why = frame.why[k] if k < len(frame.why) else ""
            if e != "gap" and e != "!gap":
                self._events.append((frame.t, e, why))

    def clear_events(self) -> None:
        self._events.clear()

    def show(self, frame: Frame) -> None:
        self._time.content = (f'<div style="{BLOCK}">t = <span id="afford-t">{frame.t:.2f}</span> s · gripper '
                              f'{"closed" if frame.gripper >= 0.5 else "open"}</div>')
        if frame.state != self._last_state:
            self._fsm.content = fsm_html(self.world, frame.state, self.picture)
            if self._whole_lit is not None:
                self._whole_lit.content = whole_lit_html(self.world, frame.state, self.picture)
            self._last_state = frame.state
        self._probs.content = probs_html(frame)
        self._objects.content = objects_html(self.world, frame)
        rows = "".join(f"<div>{t:6.2f} s <b>{html.escape(e)}</b> {html.escape(w)}</div>"
                       for t, e, w in reversed(self._events)) or "<div>none yet</div>"
        self._events_html.content = f'<div style="{BLOCK}"><b>events</b>{rows}</div>'
