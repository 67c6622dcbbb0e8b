"""afford.viz and `afford viz`: every export format, determinism, hostile names, what a picture shows."""

from __future__ import annotations

import html
import io
import json
import re
import xml.etree.ElementTree as ET
from collections import Counter
from functools import cache
from pathlib import Path
from types import SimpleNamespace

import networkx as nx
import pytest
import viz_samples as samples
from cli_in_process import afford
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st

from afford.errors import InputError
from afford.viz import FSM_FORMATS, GRAPH_FORMATS, export_fsm, export_graph
from afford.viz.escape import dot_quote, mermaid_text
from afford.viz.labels import constraint_text, node_label, number, transition_label

ROOT = Path(__file__).resolve().parents[1]
HOSTILE = ['say "hi"', "back\\slash\\", "{brace}", "two\nlines", "a -> b; c [d]", "$x^$ <b>&amp;", "#1; %%", "\\"]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


# --------------------------------------------------------------------------- inputs


def hostile_graph() -> nx.MultiDiGraph:
    """Node ids and labels made of DOT and Mermaid syntax; a stateful node among them."""
    g = nx.MultiDiGraph()
    g.add_node("robot", kind="robot", object="robot", state=None, position=[0.0, 0.0, 0.0])
    for i, name in enumerate(HOSTILE):
        g.add_node(name, kind="object", object=name, state=None, position=[0.5, 0.1 * i, 0.0])
        g.add_edge("robot", name, key=name, label=name)
    g.add_node('box."s', kind="object", object="box", state='"s', position=[0.5, 0.0, 0.0])
    g.add_edge(HOSTILE[0], 'box."s', key="}{", label="}{")
    return g


def hostile_spec() -> dict:
    spec = samples.kitchen_spec()
    rename = {s["name"]: f'{s["name"]} "{i}" \\ {{x}}\n;' for i, s in enumerate(spec["states"])}
    for s in spec["states"]:
        s["name"] = rename[s["name"]]
    for t in spec["transitions"]:
        t["source"], t["dest"] = rename[t["source"]], rename[t["dest"]]
        t["trigger"] = t["trigger"] + ' "q" -->'
    spec["initial"] = rename[spec["initial"]]
    return spec


GRAPHS = {"kitchen": samples.kitchen, "lock": samples.lock_scene, "twenty": samples.twenty, "hostile": hostile_graph}
SPECS = {"kitchen": samples.kitchen_spec, "lock": samples.lock_spec,
         "thirty": samples.thirty_spec, "hostile": hostile_spec}


@cache
def graph_bytes(name: str, fmt: str) -> bytes:
    return export_graph(GRAPHS[name](), fmt)


@cache
def fsm_bytes(name: str, fmt: str) -> bytes:
    return export_fsm(SPECS[name](), fmt)


# --------------------------------------------------------------------------- a small DOT reader


def dot_tokens(text: str) -> list[tuple[str, str]]:
    """Tokens of a DOT file; quoted strings unescaped. Fails on anything unterminated or stray."""
    out, i = [], 0
    while i < len(text):
        c = text[i]
        if c.isspace():
            i += 1
        elif c == '"':
            j, buf = i + 1, []
            while True:
                assert j < len(text), "unterminated string"
                ch = text[j]
                assert ch != "\n", "raw line break inside a string"
                if ch == "\\":
                    nxt = text[j + 1]
                    buf.append({'"': '"', "\\": "\\", "n": "\n"}.get(nxt, "\\" + nxt))
                    j += 2
                    continue
                if ch == '"':
                    break
                buf.append(ch)
                j += 1
            out.append(("str", "".join(buf)))
            i = j + 1
        elif text.startswith("->", i):
            out.append(("op", "->"))
            i += 2
        elif c in "{}[];,=":
            out.append(("op", c))
            i += 1
        else:
            j = i
            while j < len(text) and (text[j].isalnum() or text[j] in "_.#"):
                j += 1
            assert j > i, f"unexpected character {c!r}"
            out.append(("id", text[i:j]))
            i = j
    return out


def read_dot(text: str) -> tuple[set[str], Counter]:
    """Declared node ids and the multiset of (source, target, label) edges; checks nesting."""
    tokens = dot_tokens(text)
    depth = 0
    for kind, tok in tokens:
        if (kind, tok) == ("op", "{"):
            depth += 1
        elif (kind, tok) == ("op", "}"):
            depth -= 1
            assert depth >= 0, "unbalanced braces"
    assert depth == 0, "unbalanced braces"
    nodes, edges, i = set(), Counter(), 0
    while i < len(tokens):
        kind, tok = tokens[i]
        if kind == "str" and i + 1 < len(tokens) and tokens[i + 1] == ("op", "["):
            prev = tokens[i - 1] if i else ("op", ";")
            attrs, j = _attrs(tokens, i + 1)
            if prev == ("op", "->"):
                edges[(tokens[i - 2][1], tok, attrs.get("label"))] += 1
            elif prev[0] == "op" and prev[1] in ";{}" and "shape" not in attrs:
                nodes.add(tok)
            i = j
        else:
            i += 1
    return nodes, edges


def _attrs(tokens, i):
    assert tokens[i] == ("op", "[")
    attrs, i = {}, i + 1
    while tokens[i] != ("op", "]"):
        if tokens[i] == ("op", ","):
            i += 1
            continue
        key, eq, value = tokens[i], tokens[i + 1], tokens[i + 2]
        assert eq == ("op", "="), f"expected = after {key}"
        attrs[key[1]] = value[1]
        i += 3
    return attrs, i + 1


# --------------------------------------------------------------------------- text formats


@pytest.mark.parametrize("name", GRAPHS)
def test_graph_dot_declares_every_node_and_edge(name):
    g = GRAPHS[name]()
    nodes, edges = read_dot(graph_bytes(name, "dot").decode())
    assert nodes == set(g.nodes)
    assert edges == Counter((u, v, a["label"]) for u, v, a in g.edges(data=True))


@pytest.mark.parametrize("name", SPECS)
def test_fsm_dot_declares_every_state_and_transition(name):
    spec = SPECS[name]()
    nodes, edges = read_dot(fsm_bytes(name, "dot").decode())
    assert nodes == {s["name"] for s in spec["states"]}
    expected = Counter((t["source"], t["dest"], transition_label(t)) for t in spec["transitions"])
    got = Counter({k: n for k, n in edges.items() if k[2] is not None})
    assert got == expected


@pytest.mark.parametrize("name", GRAPHS)
def test_graph_graphml_reads_back(name):
    g = GRAPHS[name]()
    back = nx.read_graphml(io.BytesIO(graph_bytes(name, "graphml")), force_multigraph=True)
    assert list(back.nodes) == list(g.nodes)
    assert Counter((u, v, a["label"]) for u, v, a in back.edges(data=True)) == \
        Counter((u, v, a["label"]) for u, v, a in g.edges(data=True))
    for n, a in g.nodes(data=True):
        assert json.loads(back.nodes[n]["position"]) == a["position"]
        assert back.nodes[n].get("state") == a["state"]  # None is left out, read back as absent


def test_fsm_graphml_reads_back():
    spec = samples.kitchen_spec()
    back = nx.read_graphml(io.BytesIO(fsm_bytes("kitchen", "graphml")), force_multigraph=True)
    assert list(back.nodes) == [s["name"] for s in spec["states"]]
    assert back.number_of_edges() == len(spec["transitions"])
    for s in spec["states"]:
        got = back.nodes[s["name"]].get("constraint")
        assert (json.loads(got) if got is not None else None) == s["constraint"]


@pytest.mark.parametrize("name", GRAPHS)
def test_graph_json_is_node_link_of_the_input(name):
    g = GRAPHS[name]()
    data = json.loads(graph_bytes(name, "json"))
    back = nx.node_link_graph(data, edges="edges")
    assert list(back.nodes(data=True)) == list(g.nodes(data=True))
    assert sorted(back.edges(keys=True, data=True)) == sorted(g.edges(keys=True, data=True))
    edges = [(e["source"], e["target"], e["key"]) for e in data["edges"]]
    assert edges == sorted(edges)


@pytest.mark.parametrize("name", SPECS)
def test_fsm_json_is_the_spec(name):
    text = fsm_bytes(name, "json").decode()
    assert json.loads(text) == SPECS[name]()
    assert text.startswith('{\n  "')  # two-space indent


def _mermaid_labels(text: str) -> list[str]:
    return re.findall(r'"([^"]*)"', text)


def _unentity(s: str) -> str:
    return re.sub(r"#(\d+);", lambda m: chr(int(m.group(1))), s)


@pytest.mark.parametrize("name", ["kitchen", "hostile"])
def test_graph_mermaid_lines_keep_their_shape(name):
    g = GRAPHS[name]()
    text = graph_bytes(name, "mermaid").decode()
    lines = text.splitlines()
    assert lines[0] == "flowchart LR"
    shapes = [r'n\d+\(\["[^"\n]*"\]\)', r'n\d+\["[^"\n]*"\]', r'subgraph g\d+\["[^"\n]*"\]', "end",
              r'n\d+ -->\|"[^"\n]*"\| n\d+']
    for line in lines[1:]:
        assert any(re.fullmatch(p, line.strip()) for p in shapes), line
    labels = {_unentity(s) for s in _mermaid_labels(text)}
    assert {a["label"] for _, _, a in g.edges(data=True)} <= labels


def test_fsm_mermaid_lines_keep_their_shape():
    spec = hostile_spec()
    text = fsm_bytes("hostile", "mermaid").decode()
    shapes = [r'state "[^"\n]*" as s\d+', r"s\d+ : [A-Za-z0-9 _.,()=×/#;-]*", r"\[\*\] --> s\d+",
              r"s\d+ --> s\d+ : [A-Za-z0-9 _.,()=×/#;-]*", r"classDef \w+ fill:#[0-9a-f]{6}",
              r"class s\d+(,s\d+)* \w+", "direction LR"]
    for line in text.splitlines()[1:]:
        assert any(re.fullmatch(p, line.strip()) for p in shapes), line
    names = [_unentity(s) for s in re.findall(r'state "([^"]*)"', text)]
    assert names == [s["name"] for s in spec["states"]]


# --------------------------------------------------------------------------- pictures


def _png_size(data: bytes) -> tuple[int, int]:
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


@pytest.mark.parametrize("kind,name", [("graph", "kitchen"), ("graph", "hostile"), ("fsm", "kitchen"), ("fsm", "hostile")])
def test_pictures_are_png_and_svg(kind, name):
    get = graph_bytes if kind == "graph" else fsm_bytes
    png = get(name, "png")
    assert png.startswith(PNG_SIGNATURE)
    w, h = _png_size(png)
    assert 300 <= w <= 16000 and 100 <= h <= 16000
    root = ET.fromstring(get(name, "svg"))
    assert root.tag.endswith("svg")


def test_figure_grows_with_the_number_of_states():
    small = _png_size(fsm_bytes("kitchen", "png"))
    large = _png_size(fsm_bytes("thirty", "png"))
    assert large[1] > 3 * small[1]


@pytest.mark.parametrize("fmt", GRAPH_FORMATS)
def test_graph_export_is_deterministic(fmt):
    assert export_graph(samples.lock_scene(), fmt) == graph_bytes("lock", fmt)


@pytest.mark.parametrize("fmt", FSM_FORMATS)
def test_fsm_export_is_deterministic(fmt):
    assert export_fsm(SPECS["lock"](), fmt) == fsm_bytes("lock", fmt)


def test_svg_has_no_date():
    assert b"<dc:date>" not in fsm_bytes("kitchen", "svg")


# --------------------------------------------------------------------------- what a picture shows

SVG = "{http://www.w3.org/2000/svg}"


def svg_shapes(data: bytes) -> tuple[Counter, Counter, Counter]:
    """The multisets of node titles, edge titles and the texts drawn in a Graphviz SVG (as a
    reader sees them: XML entities and DOT escapes undone)."""
    root = ET.fromstring(data)
    titles: dict[str, Counter] = {"node": Counter(), "edge": Counter()}
    for g in root.iter(f"{SVG}g"):
        if g.get("class") in titles:
            titles[g.get("class")][g.find(f"{SVG}title").text] += 1
    texts = Counter(t.text for t in root.iter(f"{SVG}text") if t.text)
    return titles["node"], titles["edge"], texts


def _lines(label: str) -> list[str]:
    """A label's lines as drawn; Graphviz reads an XML entity in a name (`&amp;`) as its character."""
    return html.unescape(label).replace("\r\n", "\n").split("\n")


def _title(name: str) -> str:
    """A node's <title>: Graphviz keeps its name as the DOT file spells it, but for `\\"`."""
    spelt = dot_quote(name)[1:-1]
    return html.unescape(re.sub(r'\\(["\\])', lambda m: m.group(0) if m.group(1) == "\\" else '"', spelt))


@pytest.mark.parametrize("name", GRAPHS)
def test_graph_svg_draws_every_node_and_edge_with_its_words(name):
    g = GRAPHS[name]()
    nodes, edges, texts = svg_shapes(graph_bytes(name, "svg"))
    assert nodes == Counter(_title(str(n)) for n in g.nodes)
    assert sum(edges.values()) == g.number_of_edges()
    want = Counter(line for n, a in g.nodes(data=True) for line in _lines(node_label(n, a)))
    want += Counter(line for _, _, a in g.edges(data=True) for line in _lines(str(a["label"])))
    assert not want - texts  # every name and label, once per box or arrow, as written


@pytest.mark.parametrize("name", SPECS)
def test_fsm_svg_draws_every_state_and_transition_with_its_words(name):
    spec = SPECS[name]()
    nodes, edges, texts = svg_shapes(fsm_bytes(name, "svg"))
    assert set(nodes) >= {_title(s["name"]) for s in spec["states"]}
    assert sum(edges.values()) == len(spec["transitions"]) + (spec.get("initial") is not None)
    want = Counter(line for s in spec["states"] for line in _lines(s["name"]))
    want += Counter(constraint_text(s["constraint"]) for s in spec["states"] if s.get("constraint"))
    want += Counter(line for t in spec["transitions"] for line in _lines(transition_label(t)))
    assert not want - texts
    kinds = {s["kind"] for s in spec["states"]}  # the legend names each kind drawn
    from afford.viz.style import KIND_LEGEND

    assert all(texts[KIND_LEGEND[k]] == 1 for k in kinds)


def _box(g) -> tuple[float, float, float, float]:
    dot = g.find(f"{SVG}ellipse")  # the start mark
    if dot is not None:
        (cx, cy, rx, ry) = (float(dot.get(k)) for k in ("cx", "cy", "rx", "ry"))
        return cx - rx, cy - ry, cx + rx, cy + ry
    shape = g.find(f"{SVG}path")
    coords = shape.get("d") if shape is not None else g.find(f"{SVG}polygon").get("points")
    pts = [tuple(map(float, p.split(","))) for p in re.findall(r"-?[\d.]+,-?[\d.]+", coords)]
    return min(p[0] for p in pts), min(p[1] for p in pts), max(p[0] for p in pts), max(p[1] for p in pts)


@pytest.mark.parametrize("kind,name", [("graph", n) for n in GRAPHS] + [("fsm", n) for n in SPECS])
def test_no_two_boxes_overlap(kind, name):
    root = ET.fromstring((graph_bytes if kind == "graph" else fsm_bytes)(name, "svg"))
    boxes = [_box(g) for g in root.iter(f"{SVG}g") if g.get("class") == "node"]
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            assert a[2] <= b[0] or b[2] <= a[0] or a[3] <= b[1] or b[3] <= a[1]


def test_graph_picture_puts_the_robot_left_and_frames_states():
    root = ET.fromstring(graph_bytes("lock", "svg"))
    x = {g.find(f"{SVG}title").text: _box(g)[0] for g in root.iter(f"{SVG}g") if g.get("class") == "node"}
    assert x["baxter"] == min(x.values())
    assert x["baxter"] < x["lid"] < x["pot"] and x["key"] < x["lock.closed"]
    frames = {g.find(f"{SVG}title").text: _box(g) for g in root.iter(f"{SVG}g") if g.get("class") == "cluster"}
    labels = {" ".join(t.text for t in g.iter(f"{SVG}text")) for g in root.iter(f"{SVG}g") if g.get("class") == "cluster"}
    assert len(frames) == 2 and labels == {"lock", "drawer"}


def test_the_initial_state_is_marked_and_states_run_left_to_right():
    root = ET.fromstring(fsm_bytes("kitchen", "svg"))
    groups = {g.find(f"{SVG}title").text: g for g in root.iter(f"{SVG}g") if g.get("class") == "node"}
    x = {name: _box(g)[0] for name, g in groups.items()}
    assert x["FREE_MOTION"] < x["ACTION(lid)"] < x["FREE_MOTION(lid)"] < x["INTERACTION(lid, pot)"]
    widths = {name: g.find(f"{SVG}path").get("stroke-width") for name, g in groups.items() if g.find(f"{SVG}path") is not None}
    assert widths["FREE_MOTION"] == "2" and widths["ACTION(lid)"] is None
    start = [g for g in root.iter(f"{SVG}g") if g.get("class") == "edge" and "FREE_MOTION" in g.find(f"{SVG}title").text
             and g.find(f"{SVG}title").text.startswith("__start__")]
    assert len(start) == 1  # an arrow from the start mark


# --------------------------------------------------------------------------- escaping, labels, errors


_text = st.text(st.characters(blacklist_categories=("Cc", "Cs", "Cf", "Zl", "Zp")) | st.sampled_from('"\\\n{}[];'))


@settings(max_examples=200, deadline=None)
@given(_text)
def test_dot_quote_reads_back_as_one_string(s):
    assert dot_tokens(dot_quote(s)) == [("str", s.replace("\r\n", "\n").replace("\r", "\n"))]


@settings(max_examples=200, deadline=None)
@given(st.text())
def test_dot_quote_is_one_token_even_with_control_characters(s):
    tokens = dot_tokens(dot_quote(s))
    assert len(tokens) == 1 and tokens[0][0] == "str"


@settings(max_examples=200, deadline=None)
@given(st.text())
def test_mermaid_text_is_safe_and_reversible(s):
    out = mermaid_text(s)
    assert re.fullmatch(r"[A-Za-z0-9 _.,()=×/#;-]*", out)
    assert _unentity(out) == s


def test_labels():
    assert number(0.1) == "0.10" and number(0.125) == "0.125" and number(0.004) == "0.004"
    assert constraint_text({"type": "region", "size": [0.03, 0.04, 0.03]}) == "region 0.03×0.04×0.03"
    assert constraint_text(None) is None


def test_unknown_format_and_bad_spec_are_input_errors():
    with pytest.raises(InputError, match="valid formats: dot, graphml"):
        export_graph(samples.kitchen(), "pdf")
    spec = samples.kitchen_spec()
    spec["transitions"].append({"trigger": "x", "source": "FREE_MOTION", "dest": "NOWHERE"})
    with pytest.raises(InputError, match="dest is not a state"):
        export_fsm(spec, "dot")


# --------------------------------------------------------------------------- command line


def _cli():
    from afford.cli import cli

    return cli


def test_cli_exports_real_scenes(tmp_path):
    runner = CliRunner()
    out = tmp_path / "fsm.png"
    r = runner.invoke(_cli(), ["viz", "fsm", "export", str(ROOT / "scenes/kitchen.yaml"), "-o", str(out)])
    assert r.exit_code == 0, r.output
    assert out.read_bytes().startswith(PNG_SIGNATURE)
    assert str(out) in r.stderr
    r = runner.invoke(_cli(), ["viz", "graph", "export", str(ROOT / "scenes/kitchen.yaml"), "-f", "json", "-o", "-"])
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert {n["id"] for n in data["nodes"]} >= {"baxter", "lid", "scoop", "pot"}
    r = runner.invoke(_cli(), ["viz", "fsm", "export", str(ROOT / "scenes/kitchen.yaml"), "-f", "dot", "-o", "-"])
    assert r.exit_code == 0
    assert '"INTERACTION(lid, pot)"' in r.stdout


@pytest.mark.parametrize("args,message", [
    (["-f", "pdf", "-o", "x.pdf"], "is not one of: dot, graphml"),
    (["-o", "x.unknown"], "cannot tell the format"),
    (["-o", "-"], "needs --format"),
])
def test_cli_format_errors_exit_2(args, message, tmp_path):
    r = CliRunner().invoke(_cli(), ["viz", "graph", "export", str(ROOT / "scenes/kitchen.yaml"), *args])
    assert r.exit_code == 2
    assert message in r.output


def test_cli_missing_scene_exits_2_without_traceback(tmp_path):
    proc = afford("viz", "fsm", "export", str(tmp_path / "nope.yaml"), "-o", str(tmp_path / "x.svg"), cwd=tmp_path)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and "nope.yaml" in proc.stderr
    assert not (tmp_path / "x.svg").exists()


def test_cli_invalid_scene_exits_2_with_its_place(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("afford: 1\nscene: bad\nrobot: {name: baxter, actions: [grasp]}\nobjects:\n  - name: 1lid\n")
    proc = afford("viz", "graph", "export", str(bad), "-o", str(tmp_path / "g.dot"), cwd=tmp_path)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and "bad.yaml:5:" in proc.stderr
    assert not (tmp_path / "g.dot").exists()


def test_the_fsm_exports_say_what_a_contact_action_makes_its_object_become() -> None:
    from afford.runtime.load import load_spec
    from afford.viz import export_fsm

    spec = load_spec("scenes/drawer.yaml")
    dot = export_fsm(spec, "dot").decode()
    assert 'ACTION(drawer.closed)\\nfunnel r=0.05 d=0.30, drawer becomes open"' in dot
    assert "drawer becomes closed" in export_fsm(spec, "mermaid").decode()
    assert "becomes" not in export_fsm(load_spec("scenes/kitchen.yaml"), "dot").decode()


def test_the_log_plot_gives_each_state_its_own_colour_in_its_kinds_family() -> None:
    from matplotlib.colors import to_rgb

    from afford.runtime.load import load_spec
    from afford.viewer.world import World
    from afford.viz.log_plot import state_colours

    world = World(load_spec("scenes/lab.yaml"))
    track = SimpleNamespace(states=lambda: list(world.states))
    colours = state_colours(track, world)
    assert len(world.states) >= 10 and len(set(colours.values())) == len(colours)  # one per state
    for name, colour in colours.items():
        r, g, b = to_rgb(colour)
        kind = world.spec.by_name[name].kind
        if kind == "action":
            assert b > r and b > g, (name, colour)  # blues
        elif kind == "holding":
            assert g > r and g > b, (name, colour)  # greens


def test_the_log_plots_state_names_never_overlap_nor_spill_past_their_neighbours() -> None:
    from afford.viz.log_plot import label_rows

    runs = [(0.0, 1.0, "FREE_MOTION"), (1.0, 1.2, "ACTION(bottle)"), (1.2, 1.4, "FREE_MOTION(bottle)"),
            (1.4, 4.0, "INTERACTION(bottle, beaker)"), (4.0, 4.1, "ACTION(sponge)"), (4.1, 4.2, "FREE_MOTION(sponge)"),
            (4.2, 9.0, "FREE_MOTION")]
    char = 0.05
    rows = label_rows(runs, char)
    placed = [(r, (a + b) / 2 - 0.5 * char * (len(s) + 1), (a + b) / 2 + 0.5 * char * (len(s) + 1))
              for (a, b, s), r in zip(runs, rows) if r is not None]
    assert rows[3] is not None and rows[-1] is not None and rows[4] is None  # a 0.1 s run is left to the legend
    for i, (row, lo, hi) in enumerate(placed):
        assert all(row != r2 or hi <= lo2 or hi2 <= lo for r2, lo2, hi2 in placed[i + 1:])
    for k, ((a, b, _), row) in enumerate(zip(runs, rows)):
        if row is not None and k + 1 < len(runs):
            assert (a + b) / 2 + 0.5 * char * (len(runs[k][2]) + 1) <= sum(runs[k + 1][:2]) / 2


def test_the_fsm_labels_are_in_the_scenes_units(tmp_path) -> None:
    from afford.cli import cli
    from afford.cli.common import run_guarded

    out = tmp_path / "fsm.dot"
    assert run_guarded(cli, ["viz", "fsm", "export", "scenes/drawer.yaml", "--format", "dot", "-o", str(out)]) == 0
    assert "funnel r=5 cm d=30 cm, drawer becomes open" in out.read_text()  # the author's 5 cm, not 0.05
    assert run_guarded(cli, ["viz", "fsm", "export", "scenes/workshop.afford", "--format", "mermaid", "-o",
                             str(out)]) == 0
    assert "region 3×4×3 cm, lock becomes open" in out.read_text()
    assert run_guarded(cli, ["viz", "fsm", "export", "scenes/kitchen.yaml", "--format", "dot", "-o", str(out)]) == 0
    assert "funnel r=0.10 d=0.40" in out.read_text()  # a scene in metres
