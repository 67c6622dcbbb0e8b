"""Text exports of the affordance graph and the supervisor: DOT, GraphML, JSON, Mermaid.

Every function returns UTF-8 bytes that depend only on its input (no dates, no hash
order): node order is the graph's (file order), edges keep their insertion order, and
names are quoted by `afford.viz.escape`.
"""

from __future__ import annotations

import json
from typing import Any

import networkx as nx

from afford.viz.escape import dot_quote, mermaid_text
from afford.viz.labels import KIND_ORDER, node_label, state_text, transition_label
from afford.viz.style import EDGE_COLOUR, KIND_COLOURS, KIND_LEGEND, OBJECT_COLOUR, ROBOT_COLOUR


def _jsonable(value: Any) -> Any:
    if hasattr(value, "tolist"):  # numpy arrays and scalars
        return value.tolist()
    if isinstance(value, (set, frozenset)):
        return sorted(value)
    raise TypeError(f"cannot write {type(value).__name__} as JSON")


def dump_json(data: Any) -> bytes:
    """Sorted keys, 2-space indent, a final newline."""
    text = json.dumps(data, sort_keys=True, indent=2, ensure_ascii=False, default=_jsonable)
    return (text + "\n").encode("utf-8")


def _attrs(pairs: dict[str, Any]) -> str:
    return ", ".join(f"{k}={dot_quote(str(v))}" for k, v in pairs.items() if v is not None)


def _groups(graph: nx.MultiDiGraph) -> dict[str, list[str]]:
    """Object name -> its state nodes, for stateful objects (their nodes carry a state)."""
    groups: dict[str, list[str]] = {}
    for n, a in graph.nodes(data=True):
        if a.get("state") is not None and a.get("kind") != "robot":
            groups.setdefault(str(a.get("object", n)), []).append(n)
    return groups


def _edge_key(u: Any, v: Any, k: Any, a: dict) -> str:
    return str(a.get("label", k))


# --------------------------------------------------------------------------- graph


def graph_dot(graph: nx.MultiDiGraph) -> bytes:
    """The graph for Graphviz: robot and objects as rounded boxes, one cluster per stateful object."""
    name = str(graph.graph.get("scene") or graph.graph.get("name") or "affordances")
    lines = [
        f"digraph {dot_quote(name)} {{",
        "  graph [rankdir=LR, nodesep=0.4, ranksep=0.9];",
        '  node [shape=box, style="rounded,filled", fontname="Helvetica", fontsize=11];',
        f'  edge [fontname="Helvetica", fontsize=9, color="{EDGE_COLOUR}"];',
    ]
    grouped = {n for members in _groups(graph).values() for n in members}

    def node_line(n: str, a: dict, indent: str) -> str:
        colour = ROBOT_COLOUR if a.get("kind") == "robot" else OBJECT_COLOUR
        attrs = {"label": node_label(n, a), "fillcolor": colour, "kind": a.get("kind"),
                 "object": a.get("object"), "state": a.get("state")}
        return f"{indent}{dot_quote(str(n))} [{_attrs(attrs)}];"

    for n, a in graph.nodes(data=True):
        if n not in grouped:
            lines.append(node_line(n, a, "  "))
    for i, (obj, members) in enumerate(_groups(graph).items()):
        lines.append(f"  subgraph {dot_quote(f'cluster_{i}')} {{")
        lines.append(f'    label={dot_quote(obj)}; style="rounded,dashed"; color="#999999";')
        lines.extend(node_line(n, graph.nodes[n], "    ") for n in members)
        lines.append("  }")
    for u, v, k, a in graph.edges(keys=True, data=True):
        label = _edge_key(u, v, k, a)
        lines.append(f"  {dot_quote(str(u))} -> {dot_quote(str(v))} [{_attrs({'label': label})}];")
    lines.append("}")
    return ("\n".join(lines) + "\n").encode("utf-8")


def _graphml_safe(attrs: dict) -> dict:
    """GraphML holds scalars only: lists and mappings become JSON text, None is left out."""
    out = {}
    for k, v in attrs.items():
        if v is None:
            continue
        if isinstance(v, (bool, int, float, str)):
            out[str(k)] = v
        else:
            out[str(k)] = json.dumps(v, sort_keys=True, default=_jsonable, ensure_ascii=False)
    return out


def _write_graphml(g: nx.MultiDiGraph) -> bytes:
    body = "\n".join(nx.generate_graphml(g, encoding="utf-8", prettyprint=True))
    return ("<?xml version='1.0' encoding='utf-8'?>\n" + body + "\n").encode("utf-8")


def graph_graphml(graph: nx.MultiDiGraph[str]) -> bytes:
    """GraphML through networkx; `position` becomes the JSON text `[x, y, z]`."""
    g: nx.MultiDiGraph[str] = nx.MultiDiGraph()
    for n, a in graph.nodes(data=True):
        g.add_node(str(n), **_graphml_safe(a))
    for u, v, k, a in graph.edges(keys=True, data=True):
        g.add_edge(str(u), str(v), key=str(k), **_graphml_safe(a))
    return _write_graphml(g)


def graph_json(graph: nx.MultiDiGraph) -> bytes:
    """networkx node-link data (`edges` key), edges sorted by (source, target, key)."""
    data = nx.node_link_data(graph, edges="edges")
    data["edges"].sort(key=lambda e: (str(e["source"]), str(e["target"]), str(e.get("key"))))
    return dump_json(data)


def graph_mermaid(graph: nx.MultiDiGraph) -> bytes:
    """A Mermaid flowchart, nodes as `n0, n1, ...` so that names never meet the syntax."""
    ids = {n: f"n{i}" for i, n in enumerate(graph.nodes)}
    lines = ["flowchart LR"]
    groups = _groups(graph)
    grouped = {n for members in groups.values() for n in members}
    for n, a in graph.nodes(data=True):
        if n not in grouped:
            lines.append(f'  {ids[n]}(["{mermaid_text(node_label(n, a))}"])' if a.get("kind") == "robot"
                         else f'  {ids[n]}["{mermaid_text(node_label(n, a))}"]')
    for i, (obj, members) in enumerate(groups.items()):
        lines.append(f'  subgraph g{i}["{mermaid_text(obj)}"]')
        lines.extend(f'    {ids[n]}["{mermaid_text(node_label(n, graph.nodes[n]))}"]' for n in members)
        lines.append("  end")
    for u, v, k, a in graph.edges(keys=True, data=True):
        lines.append(f'  {ids[u]} -->|"{mermaid_text(_edge_key(u, v, k, a))}"| {ids[v]}')
    return ("\n".join(lines) + "\n").encode("utf-8")


# --------------------------------------------------------------------------- supervisor


def _state_ids(spec: dict) -> dict[str, str]:
    return {str(s["name"]): f"s{i}" for i, s in enumerate(spec.get("states", []))}


def _start_name(names: set[str], name: str = "__start__") -> str:
    while name in names:  # state names are data: never let the marker take one's place
        name += "_"
    return name


def fsm_dot(spec: dict, rankdir: str = "LR", details: bool = True, ids: bool = False,
            legend: bool = False, length_unit: str = "m") -> bytes:
    """The supervisor for Graphviz: states coloured by kind, the initial one marked.

    rankdir: "LR" (the export) or "TB" (tall and narrow, for the viewer's panel); details:
    each state's fixture under its name; ids: give each state the DOT `id` `fsm_state_K`
    (K its index in the spec), which Graphviz writes on the state's SVG group; legend: a
    key to the colours of the kinds drawn (for pictures).
    """
    if rankdir not in ("LR", "TB"):
        raise ValueError(f"fsm_dot: rankdir is LR or TB, not {rankdir!r}")
    states = spec.get("states", [])
    name = str(spec.get("scene") or "supervisor")
    lines = [
        f"digraph {dot_quote(name)} {{",
        f"  graph [rankdir={rankdir}, nodesep=0.35, ranksep={'1.0' if rankdir == 'LR' else '0.45'}];",
        '  node [shape=box, style="rounded,filled", fontname="Helvetica", fontsize=11];',
        f'  edge [fontname="Helvetica", fontsize=9, color="{EDGE_COLOUR}"];',
    ]
    initial = spec.get("initial")
    start = _start_name({str(s["name"]) for s in states})
    if initial is not None:
        lines.append(f'  {dot_quote(start)} [shape=point, width=0.12, label=""];')
    for k, s in enumerate(states):
        text = str(s["name"])
        extra = state_text(s, length_unit) if details else None
        if extra:
            text += "\n" + extra
        attrs = {"label": text, "fillcolor": KIND_COLOURS.get(s.get("kind"), OBJECT_COLOUR),
                 "kind": s.get("kind"), "penwidth": "2" if s["name"] == initial else None,
                 "id": f"fsm_state_{k}" if ids else None}
        lines.append(f"  {dot_quote(str(s['name']))} [{_attrs(attrs)}];")
    if initial is not None:
        lines.append(f"  {dot_quote(start)} -> {dot_quote(str(initial))};")
    for t in spec.get("transitions", []):
        lines.append(f"  {dot_quote(str(t['source']))} -> {dot_quote(str(t['dest']))} "
                     f"[{_attrs({'label': transition_label(t), 'trigger': t.get('trigger')})}];")
    if legend:
        lines.extend(_legend(spec, _start_name({str(s["name"]) for s in states} | {start}, "__legend__")))
    lines.append("}")
    return ("\n".join(lines) + "\n").encode("utf-8")


def _legend(spec: dict, name: str) -> list[str]:
    """A key (an HTML-like table of fixed words, no names) in the last rank, below the states."""
    kinds = {s.get("kind") for s in spec.get("states", [])}
    rows = "".join(f'<tr><td bgcolor="{KIND_COLOURS[k]}" width="18" height="10"></td>'
                   f'<td align="left">{KIND_LEGEND[k]}</td></tr>' for k in KIND_ORDER if k in kinds)
    if not rows:
        return []
    return [f'  {dot_quote(name)} [shape=box, style="rounded", color="#bbbbbb", fontsize=9, margin="0.05", label=<<table border="0" cellspacing="2" '
            f'cellpadding="1">{rows}</table>>];',
            f"  {{ rank=sink; {dot_quote(name)}; }}"]


def fsm_graph(spec: dict) -> nx.MultiDiGraph:
    """The supervisor as a networkx graph: one node per state, one edge per transition."""
    g: nx.MultiDiGraph[str] = nx.MultiDiGraph(initial=spec.get("initial"))
    for s in spec.get("states", []):
        g.add_node(str(s["name"]), **{k: v for k, v in s.items() if k != "name"},
                   initial=s["name"] == spec.get("initial"))
    for i, t in enumerate(spec.get("transitions", [])):
        g.add_edge(str(t["source"]), str(t["dest"]), key=f"{i}:{transition_label(t)}",
                   **{k: v for k, v in t.items() if k not in ("source", "dest")})
    return g


def fsm_graphml(spec: dict) -> bytes:
    """GraphML of `fsm_graph(spec)`; constraints as JSON text."""
    g = fsm_graph(spec)
    safe: nx.MultiDiGraph[str] = nx.MultiDiGraph()
    for n, a in g.nodes(data=True):
        safe.add_node(n, **_graphml_safe(a))
    for u, v, k, a in g.edges(keys=True, data=True):
        safe.add_edge(u, v, key=k, **_graphml_safe(a))
    return _write_graphml(safe)


def fsm_json(spec: dict) -> bytes:
    """The spec itself, sorted keys and 2-space indent."""
    return dump_json(spec)


def fsm_mermaid(spec: dict, length_unit: str = "m") -> bytes:
    """A Mermaid state diagram; states as `s0, s1, ...` named by `state "..." as sN`."""
    ids = _state_ids(spec)
    lines = ["stateDiagram-v2", "  direction LR"]
    for s in spec.get("states", []):
        sid = ids[str(s["name"])]
        lines.append(f'  state "{mermaid_text(str(s["name"]))}" as {sid}')
        extra = state_text(s, length_unit)
        if extra:
            lines.append(f"  {sid} : {mermaid_text(extra)}")
    initial = spec.get("initial")
    if initial is not None and str(initial) in ids:
        lines.append(f"  [*] --> {ids[str(initial)]}")
    for t in spec.get("transitions", []):
        src, dst = ids.get(str(t["source"])), ids.get(str(t["dest"]))
        if src is None or dst is None:
            raise ValueError(f"transition {t!r} names a state that is not in the spec")
        lines.append(f"  {src} --> {dst} : {mermaid_text(transition_label(t))}")
    for kind in KIND_ORDER:
        members = [ids[str(s["name"])] for s in spec.get("states", []) if s.get("kind") == kind]
        if members:
            lines.append(f"  classDef {kind} fill:{KIND_COLOURS[kind]}")
            lines.append(f"  class {','.join(members)} {kind}")
    return ("\n".join(lines) + "\n").encode("utf-8")
