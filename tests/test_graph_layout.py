"""Graph pictures: Graphviz's dot layout where it is installed (readable at ten objects), the
matplotlib drawing as the fallback, and SVGs with real <text> and <title> elements."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import pytest
import viz_samples as samples

from afford.errors import InputError
from afford.viz import export_fsm, export_graph
from afford.viz.graphviz_render import have_dot

SVG = "{http://www.w3.org/2000/svg}"


def ten_objects():
    tools = [("ladle", ["pour", "stir"]), ("spoon", ["stir", "fill"]), ("lid", ["cover"]),
             ("cup", ["pour", "fill"]), ("knife", ["cut"])]
    targets = [("pot", ["cover", "stir", "fill", "pour"]), ("pan", ["stir", "cover"]),
               ("board", ["cut"]), ("bowl", ["fill", "pour", "stir"]), ("plate", ["cut"])]
    objects = [{"name": n, "actions": a, "slots": ["grasp"]} for n, a in tools]
    objects += [{"name": n, "slots": s} for n, s in targets]
    return samples.make_graph("baxter", ["grasp"], objects, scene="ten")


def _boxes(root) -> dict[str, tuple[float, float, float, float]]:
    out = {}
    for g in root.iter(f"{SVG}g"):
        if g.get("class") != "node":
            continue
        title = g.find(f"{SVG}title").text
        shape = g.find(f"{SVG}path")
        coords = shape.get("d") if shape is not None else g.find(f"{SVG}polygon").get("points")
        pts = [tuple(map(float, p.split(","))) for p in re.findall(r"-?[\d.]+,-?[\d.]+", coords)]
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        out[title] = (min(xs), min(ys), max(xs), max(ys))
    return out


@pytest.mark.skipif(not have_dot(), reason="Graphviz's dot is not installed (Debian package "
                    "graphviz; `make test` installs it as root); the fallback is tested below")
def test_ten_objects_laid_out_by_dot_are_readable():
    graph = ten_objects()
    root = ET.fromstring(export_graph(graph, "svg", layout="dot"))
    boxes = _boxes(root)
    assert set(boxes) == set(graph.nodes)  # one <title> per node
    names = list(boxes.values())
    for i, a in enumerate(names):  # no two boxes overlap
        for b in names[i + 1:]:
            assert a[2] <= b[0] or b[2] <= a[0] or a[3] <= b[1] or b[3] <= a[1]
    texts = {t.text for t in root.iter(f"{SVG}text")}
    assert {"pot", "ladle", "baxter", "stir", "grasp"} <= texts  # real text, labels included
    edges = [g for g in root.iter(f"{SVG}g") if g.get("class") == "edge"]
    assert len(edges) == graph.number_of_edges()
    assert export_graph(graph, "png", layout="dot").startswith(b"\x89PNG")


def test_the_builtin_drawing_has_real_text_and_a_title():
    for data in (export_graph(ten_objects(), "svg", layout="builtin"),
                 export_fsm(samples.kitchen_spec(), "svg", layout="builtin")):
        root = ET.fromstring(data)
        assert root.find(f"{SVG}title") is not None and root.find(f"{SVG}title").text
        assert any(t.text and t.text.strip() for t in root.iter(f"{SVG}text"))


def test_without_dot_auto_falls_back_and_dot_says_what_to_install(monkeypatch):
    import afford.viz.graphviz_render as gr

    monkeypatch.setattr(gr.shutil, "which", lambda name: None)
    assert export_graph(ten_objects(), "svg") == export_graph(ten_objects(), "svg", layout="builtin")
    with pytest.raises(InputError, match="apt-get install graphviz"):
        export_graph(ten_objects(), "svg", layout="dot")
