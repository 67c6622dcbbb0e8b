"""The side panel of an exported page: what the live viewer's GUI panel shows, for a file.

viser's scene serializer records the scene only, not the GUI, so an exported page would
show the robot moving with no state, intention or events. This module writes, into the
page viser makes, a panel of plain HTML: the time, the supervisor state (the state machine's
picture with it lit, afford.viewer.fsm_picture), the intention and its probabilities, the
object states with why, the last events with their reasons, and a timeline of the states
over the whole log. The panel shows the first frame as written; during playback a small
script updates it from the player's own clock (its timeline slider), so the panel's time,
state and events are those of the moment the player shows, as it plays, pauses, loops or is
dragged: one clock for the page. (The scene's label names the state, not the time.) A
machine too big for the panel's picture shows there as its current state and neighbours,
with the whole machine in a box that opens with a click, scrolls and zooms.

The log is untrusted: its texts reach the page as JSON inside the script and are put in the
panel with `textContent`, never as markup; the pictures and the neighbourhoods are afford's own
markup, their names escaped.
"""

from __future__ import annotations

import html
import json
from collections.abc import Sequence
from typing import Any

from afford.viewer.fsm_near import near_html
from afford.viewer.fsm_picture import CURRENT, FsmPicture
from afford.viewer.panel import EVENTS_SHOWN, KIND_COLOUR, WHOLE_ID, whole_html, whole_lit_html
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
               every: Sequence[Frame] | None = None, origin: float = 0.0) -> dict[str, Any]:
    """What the page's script needs: per recorded frame its texts, per state its view (the
    picture lit, or its neighbourhood and the rule lighting it in the whole machine), and
    the events of `every` frame of the log (also those between two recorded ones)."""
    states = world.states
    index = {s: i for i, s in enumerate(states)}
    events = [[f.t, e, f.why[k] if k < len(f.why) else ""]
              for f in (frames if every is None else every)
              for k, e in enumerate(f.events) if e not in ("gap", "!gap")]
    spec = world.spec.to_dict()
    return {
        "states": states,
        "view": [picture.svg(s) or near_html(spec, s) for s in states],
        "lit": [] if picture.fits else [whole_lit_html(world, s, picture) for s in states],
        "frames": [[round(f.t, 3), index.get(f.state, 0), f.intent or "", _probs(f),
                    _objects(world, f)] for f in frames],
        "events": events,
        "shown": EVENTS_SHOWN,
        "origin": origin,  # the log's time at the player's 0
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
var D=%s, P=document.getElementById("afford-panel"), last=-1, shownK=-1;
function $(id){return document.getElementById(id);}
function player(){var s=document.querySelector('[role="slider"][aria-valuenow]');
  return s?parseFloat(s.getAttribute("aria-valuenow")):NaN;}
function frameAt(t){var lo=0,hi=D.frames.length-1;
  while(lo<hi){var m=(lo+hi+1)>>1; if(D.frames[m][0]<=t+1e-9){lo=m;}else{hi=m-1;}} return lo;}
function scrollToLit(){var box=$("%s"); if(!box||!box.getClientRects().length) return;
  var g=box.querySelector("#fsm_state_"+last)||box.querySelector("#afford-list-"+last); if(!g) return;
  var a=g.getBoundingClientRect(), b=box.getBoundingClientRect();
  box.scrollLeft+=a.left+a.width/2-b.left-b.width/2; box.scrollTop+=a.top+a.height/2-b.top-b.height/2;}
function show(t){
  var k=frameAt(t), f=D.frames[k]; if(!f||!P) return;
  var t0=D.frames[0][0], t1=D.frames[D.frames.length-1][0];
  $("afford-t").textContent=t.toFixed(2);
  $("afford-now").style.left=(t1>t0?Math.min(100,100*(t-t0)/(t1-t0)):0)+"%%";
  if(k===shownK) return; shownK=k;
  $("afford-state-name").textContent=D.states[f[1]];
  if(f[1]!==last){$("afford-fsm").innerHTML=D.view[f[1]];
    $("afford-fsm").setAttribute("data-current-state",D.states[f[1]]);last=f[1];
    if(D.lit.length){$("afford-whole-lit").innerHTML=D.lit[f[1]]; scrollToLit();}}
  $("afford-intent").textContent=(f[2]||"none")+(f[3]?"  ("+f[3]+")":"");
  $("afford-objects").textContent=f[4]||"no stateful object";
  var ev=$("afford-events"), shown=D.events.filter(function(e){return e[0]<=f[0]+1e-9;}).slice(-D.shown).reverse();
  ev.textContent=""; if(!shown.length){ev.textContent="none yet";}
  shown.forEach(function(e){var d=document.createElement("div"), b=document.createElement("b");
    d.appendChild(document.createTextNode(e[0].toFixed(2)+" s "));b.textContent=e[1];d.appendChild(b);
    d.appendChild(document.createTextNode(" "+e[2]));ev.appendChild(d);});
}
var box=$("afford-whole-box"); if(box){box.addEventListener("toggle",scrollToLit);}
document.querySelectorAll("[data-afford-zoom]").forEach(function(b){b.addEventListener("click",function(){
  var svg=$("%s").querySelector("svg"); if(!svg) return; var z=parseFloat(b.getAttribute("data-afford-zoom"));
  var w=parseFloat(svg.getAttribute("width")), h=parseFloat(svg.getAttribute("height"));
  svg.setAttribute("width",(w*z).toFixed(0)+"px"); svg.setAttribute("height",(h*z).toFixed(0)+"px"); scrollToLit();});});
// one clock: the panel follows the player's own (its timeline slider), as it plays, pauses or
// is dragged, in the same task that moves the slider
function tick(){var t=player(); if(isFinite(t)) show(D.origin+t);}
new MutationObserver(tick).observe(document.body,{subtree:true,attributes:true,attributeFilter:["aria-valuenow"]});
setInterval(tick, 500);
})();"""


def panel_page(world: World, frames: Sequence[Frame], title: str, picture: FsmPicture,
               every: Sequence[Frame] | None = None, origin: float = 0.0) -> str:
    """The panel's HTML and script for the end of the page's body, showing the first frame.

    frames: the recorded frames (the script shows the last one at or before the player's
    time); every: all the log's frames, for the events and the timeline (default: frames);
    origin: the log's time at the player's time 0.
    """
    first = frames[0]
    data = panel_data(world, frames, picture, every, origin)
    f0 = data["frames"][0]
    view = data["view"][world.states.index(first.state)] if first.state in world.states else ""
    return (
        f'<div id="{PANEL_ID}" style="{STYLE}">'
        f'<div><b>afford</b> · {html.escape(title)}</div>'
        f'<div>t = <span id="afford-t">{first.t:.2f}</span> s</div>'
        f'<div><b>state</b>: <span id="afford-state-name">{html.escape(first.state)}</span></div>'
        f'<div id="afford-fsm" data-current-state="{html.escape(first.state)}" style="margin:4px 0">'
        f'{view}</div>{"" if picture.fits else _whole(world, picture, first.state)}'
        f'<div><b>intention</b>: <span id="afford-intent">{html.escape(f0[2] or "none")}</span></div>'
        f'<div><b>objects</b>: <span id="afford-objects">{html.escape(f0[4] or "no stateful object")}'
        f'</span></div>'
        f'<div style="margin-top:4px"><b>states over time</b>{_timeline(world, every or frames)}</div>'
        f'<div style="margin-top:4px"><b>events</b><div id="afford-events">none yet</div></div>'
        f'</div><script>{SCRIPT % (_json(data), WHOLE_ID, WHOLE_ID)}</script>')


def _whole(world: World, picture: FsmPicture, current: str) -> str:
    """The whole machine, a click away: a box to scroll, with buttons to zoom."""
    zoom = "".join(f'<button type="button" data-afford-zoom="{z}" style="margin-right:4px">{label}</button>'
                   for z, label in (("1.25", "zoom in"), ("0.8", "zoom out")))
    return (f'<details id="afford-whole-box" style="margin:4px 0"><summary>the whole machine '
            f'({len(world.states)} states)</summary><div style="margin:2px 0">{zoom}</div>'
            f'{whole_html(world, picture, right=360)}<div id="afford-whole-lit">'
            f'{whole_lit_html(world, current, picture)}</div></details>')


def with_panel(page: str, panel: str) -> str:
    """viser's page with the panel at the end of its body."""
    end = page.rfind("</body>")
    return page + panel if end < 0 else page[:end] + panel + page[end:]
