"""The side panel of an exported page: what the live viewer's GUI panel shows, for a file.

viser's scene serializer records the scene only, not the GUI, so an exported page would
show the robot moving with no state, intention or events. This module writes, into the
page viser makes, a panel of plain HTML: the time, the supervisor state (the state machine's
picture with it lit, afford.viewer.fsm_picture), the intention and its probabilities, the
object states with why, the last events with their reasons, and a timeline of the states
over the whole log. The panel shows the first frame as written; during playback a small
script updates it, called by one RunJavascript message per recorded frame (messages the
serializer records, so they play, pause and seek with the scene).

The log is untrusted: its texts reach the page as JSON inside the script and are put in the
panel with `textContent`, never as markup; the pictures are afford's own SVG.
"""

from __future__ import annotations

import html
import json
from collections.abc import Sequence
from typing import Any

from afford.viewer.fsm_picture import CURRENT, FsmPicture
from afford.viewer.panel import EVENTS_SHOWN, KIND_COLOUR
from afford.viewer.world import Frame, World

PANEL_ID = "afford-panel"
STYLE = ("position:fixed;top:8px;right:8px;width:340px;max-height:calc(100vh - 90px);"
         "overflow:auto;z-index:1000;background:rgba(255,255,255,0.95);color:#222;"
         "font:12px/1.35 system-ui,sans-serif;border:1px solid #ccc;border-radius:6px;padding:8px")


def _json(data: Any) -> str:
    """JSON safe inside a <script>: no `</` or `<!--` can end it early."""
    return (json.dumps(data, ensure_ascii=False, separators=(",", ":"))
            .replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026"))


def _probs(f: Frame) -> str:
    top = sorted(f.probs.items(), key=lambda kv: -kv[1])[:4]
    return "  ".join(f"{n} {p:.2f}" for n, p in top)


def _objects(world: World, f: Frame) -> str:
    return "; ".join(f"{o} {f.object_states.get(o, '?')} ({f.object_why.get(o, '')})"
                     for o in world.stateful)


def panel_data(world: World, frames: Sequence[Frame], picture: FsmPicture,
               every: Sequence[Frame] | None = None) -> dict[str, Any]:
    """What the page's script needs: per recorded frame its texts, the pictures, and the
    events of `every` frame of the log (also those between two recorded ones)."""
    states = world.states
    index = {s: i for i, s in enumerate(states)}
    events = [[f.t, e, f.why[k] if k < len(f.why) else ""]
              for f in (frames if every is None else every)
              for k, e in enumerate(f.events) if e not in ("gap", "!gap")]
    return {
        "states": states,
        "svg": [picture.svg(s) for s in states],
        "frames": [[round(f.t, 3), index.get(f.state, 0), f.intent or "", _probs(f),
                    _objects(world, f)] for f in frames],
        "events": events,
        "shown": EVENTS_SHOWN,
    }


def _timeline(world: World, frames: Sequence[Frame]) -> str:
    """The states over the whole log as one bar of coloured runs, with a marker for now."""
    if not frames:
        return ""
    t0, t1 = frames[0].t, max(frames[-1].t, frames[0].t + 1e-6)
    runs, start = [], 0
    for k in range(1, len(frames) + 1):
        if k == len(frames) or frames[k].state != frames[start].state:
            runs.append((frames[start].t, frames[k].t if k < len(frames) else t1, frames[start].state))
            start = k
    parts = []
    for a, b, s in runs:
        info = world.spec.by_name.get(s)
        colour = KIND_COLOUR.get(info.kind if info else "", "#999")
        left, width = 100 * (a - t0) / (t1 - t0), max(0.3, 100 * (b - a) / (t1 - t0))
        parts.append(f'<div class="afford-run" data-state="{html.escape(s)}" title="{html.escape(s)}: '
                     f'{a:.2f}–{b:.2f} s" style="position:absolute;top:0;bottom:0;left:{left:.2f}%;'
                     f'width:{width:.2f}%;background:{colour}"></div>')
    rows = "".join(f"<div>{a:6.2f}–{b:6.2f} s {html.escape(s)}</div>" for a, b, s in runs)
    return (f'<div style="position:relative;height:14px;background:#eee;margin:2px 0">{"".join(parts)}'
            f'<div id="afford-now" style="position:absolute;top:-2px;bottom:-2px;left:0;width:2px;'
            f'background:{CURRENT}"></div></div>'
            f'<div style="display:flex;justify-content:space-between;color:#666"><span>{t0:.1f} s'
            f'</span><span>{t1:.1f} s</span></div>'
            f'<details><summary>the {len(runs)} runs</summary><div style="font-family:monospace;'
            f'font-size:11px">{rows}</div></details>')


SCRIPT = """(function(){
var D=%s, P=document.getElementById("afford-panel"), last=-1;
function $(id){return document.getElementById(id);}
window.affordShow=function(k){
  var f=D.frames[k]; if(!f||!P) return;
  var t0=D.frames[0][0], t1=D.frames[D.frames.length-1][0];
  $("afford-t").textContent=f[0].toFixed(2);
  $("afford-state-name").textContent=D.states[f[1]];
  if(f[1]!==last){$("afford-fsm").innerHTML=D.svg[f[1]];
    $("afford-fsm").setAttribute("data-current-state",D.states[f[1]]);last=f[1];}
  $("afford-intent").textContent=(f[2]||"none")+(f[3]?"  ("+f[3]+")":"");
  $("afford-objects").textContent=f[4]||"no stateful object";
  $("afford-now").style.left=(t1>t0?100*(f[0]-t0)/(t1-t0):0)+"%%";
  var ev=$("afford-events"), shown=D.events.filter(function(e){return e[0]<=f[0]+1e-9;}).slice(-D.shown).reverse();
  ev.textContent=""; if(!shown.length){ev.textContent="none yet";}
  shown.forEach(function(e){var d=document.createElement("div"), b=document.createElement("b");
    d.appendChild(document.createTextNode(e[0].toFixed(2)+" s "));b.textContent=e[1];d.appendChild(b);
    d.appendChild(document.createTextNode(" "+e[2]));ev.appendChild(d);});
};
})();"""


def panel_page(world: World, frames: Sequence[Frame], title: str, picture: FsmPicture,
               every: Sequence[Frame] | None = None) -> str:
    """The panel's HTML and script for the end of the page's body, showing the first frame.

    frames: the recorded frames (the script's `affordShow(k)` shows frames[k]); every: all
    the log's frames, for the events and the timeline (default: frames).
    """
    first = frames[0]
    data = panel_data(world, frames, picture, every)
    f0 = data["frames"][0]
    svg = picture.svg(first.state)
    fsm = svg or "".join(f"<div>{html.escape(s)}</div>" for s in world.states)
    return (
        f'<div id="{PANEL_ID}" style="{STYLE}">'
        f'<div><b>afford</b> · {html.escape(title)}</div>'
        f'<div>t = <span id="afford-t">{first.t:.2f}</span> s</div>'
        f'<div><b>state</b>: <span id="afford-state-name">{html.escape(first.state)}</span></div>'
        f'<div id="afford-fsm" data-current-state="{html.escape(first.state)}" style="margin:4px 0">'
        f'{fsm}</div>'
        f'<div><b>intention</b>: <span id="afford-intent">{html.escape(f0[2] or "none")}</span></div>'
        f'<div><b>objects</b>: <span id="afford-objects">{html.escape(f0[4] or "no stateful object")}'
        f'</span></div>'
        f'<div style="margin-top:4px"><b>states over time</b>{_timeline(world, every or frames)}</div>'
        f'<div style="margin-top:4px"><b>events</b><div id="afford-events">none yet</div></div>'
        f'</div><script>{SCRIPT % _json(data)}</script>')


def with_panel(page: str, panel: str) -> str:
    """viser's page with the panel at the end of its body."""
    end = page.rfind("</body>")
    return page + panel if end < 0 else page[:end] + panel + page[end:]
