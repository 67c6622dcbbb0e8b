"""The textual DSL: text -> the same spanned tree as the YAML reader, and worded errors."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from afford.errors import SceneError
from afford.scene.dsl_parser import grammar_text, parse_tree, parser
from afford.scene.limits import MAX_FILE_BYTES
from afford.scene.reader import loads_scene
from afford.scene.spanned_tree import Node, Quantity
from afford.scene.yaml_reader import parse_yaml

INVALID = sorted((Path(__file__).parent / "dsl_invalid").glob("*.afford"))

EXAMPLE = """\
afford 1
scene kitchen
units length m, angle rad        # optional

robot baxter { arm left  actions grasp }

object pot at (0.80, 0.25, -0.05) {
  slot cover
  slot fill region center (0, 0, 10 cm) size (12 cm, 12 cm, 8 cm)
}
object lid at (0.70, -0.05, -0.05) rpy (0, 0, 90 deg) {
  actions cover
  slot grasp approach point (0, 0, 2 cm) axis (0, 0, 1) radius 10 cm depth 40 cm
}
object lock at (0.6, -0.3, 0) {
  initial closed
  state closed { slot unlock }
  state open   { slot lock }
}
"""

# SCENE-FORMAT.md's YAML example, and the same scene in the DSL.
SPEC_YAML = """\
afford: 1
scene: kitchen
robot:
  name: baxter
  arm: left
  actions: [grasp]
objects:
  - name: pot
    pose: {position: [0.80, 0.25, -0.05]}
    slots:
      - cover
      - name: fill
        region: {center: [0, 0, 0.10], size: [0.12, 0.12, 0.08]}
  - name: lid
    pose: {position: [0.70, -0.05, -0.05], rpy: [0, 0, 0]}
    actions: [cover]
    slots:
      - name: grasp
        approach: {point: [0, 0, 0.02], axis: [0, 0, 1], radius: 0.10, depth: 0.40}
  - name: scoop
    pose: {position: [0.65, 0.35, -0.05]}
    actions: [fill]
    slots: [grasp]
  - name: lock
    pose: {position: [0.60, -0.30, 0.00]}
    initial: closed
    states:
      closed: {slots: [unlock]}
      open:   {slots: [lock]}
"""
SPEC_DSL = """\
afford 1
scene kitchen
robot baxter { arm left actions [grasp] }
object pot at (0.80, 0.25, -0.05) {
  slot cover
  slot fill region center (0, 0, 0.10) size (0.12, 0.12, 0.08)
}
object lid at (0.70, -0.05, -0.05) rpy (0, 0, 0) {
  actions [cover]
  slot grasp approach point (0, 0, 0.02) axis (0, 0, 1) radius 0.10 depth 0.40
}
object scoop at (0.65, 0.35, -0.05) { actions [fill] slot grasp }
object lock at (0.60, -0.30, 0.00) {
  initial closed
  state closed { slot unlock }
  state open   { slot lock }
}
"""


def plain(node: Node):
    """The tree without spans: maps as lists of pairs (order and repeats kept)."""
    if node.kind == "map":
        return [(k.value, plain(v)) for k, v in node.value]
    if node.kind == "seq":
        return [plain(v) for v in node.value]
    return node.value


def where(text: str, needle: str, nth: int = 0) -> tuple[int, int]:
    """1-based line and column of the nth occurrence of needle in text."""
    pos = [m.start() for m in re.finditer(re.escape(needle), text)][nth]
    return text.count("\n", 0, pos) + 1, pos - (text.rfind("\n", 0, pos) + 1) + 1


def field(node: Node, *path):
    for step in path:
        node = node.value[step] if isinstance(step, int) else dict((k.value, v) for k, v in node.value)[step]
    return node


def test_example_gives_the_expected_tree():
    tree = parse_tree(EXAMPLE, "kitchen.afford")
    cm = lambda v: Quantity(float(v), "cm")  # noqa: E731
    assert plain(tree) == [
        ("afford", 1),
        ("scene", "kitchen"),
        ("units", [("length", "m"), ("angle", "rad")]),
        ("robot", [("name", "baxter"), ("arm", "left"), ("actions", ["grasp"])]),
        ("objects", [
            [("name", "pot"), ("pose", [("position", [0.8, 0.25, -0.05])]),
             ("slots", ["cover", [("name", "fill"), ("region", [("center", [0, 0, cm(10)]), ("size", [cm(12), cm(12), cm(8)])])]])],
            [("name", "lid"),
             ("pose", [("position", [0.7, -0.05, -0.05]), ("rpy", [0, 0, Quantity(90.0, "deg")])]),
             ("actions", ["cover"]),
             ("slots", [[("name", "grasp"), ("approach", [
                 ("point", [0, 0, cm(2)]), ("axis", [0, 0, 1]), ("radius", cm(10)), ("depth", cm(40))])]])],
            [("name", "lock"), ("pose", [("position", [0.6, -0.3, 0])]), ("initial", "closed"),
             ("states", [("closed", [("slots", ["unlock"])]), ("open", [("slots", ["lock"])])])],
        ]),
    ]


def test_spans_point_at_what_is_written():
    tree = parse_tree(EXAMPLE, "kitchen.afford")
    lid = field(tree, "objects", 1)
    name = field(lid, "name")
    assert (name.span.file, name.span.line, name.span.col) == ("kitchen.afford", *where(EXAMPLE, "lid"))
    radius = field(lid, "slots", 0, "approach", "radius")
    assert (radius.span.line, radius.span.col) == where(EXAMPLE, "10 cm", 1)
    # A key is spanned at its keyword, a state's name where it is written.
    states = field(tree, "objects", 2, "states")
    open_key = states.value[1][0]
    assert (open_key.value, open_key.span.line, open_key.span.col) == ("open", *where(EXAMPLE, "open"))
    assert (states.value[0][0].span.line, states.value[0][0].span.col) == where(EXAMPLE, "closed {")


def test_same_tree_as_the_yaml_reader():
    assert plain(parse_tree(SPEC_DSL, "k.afford")) == plain(parse_yaml(SPEC_YAML, "k.yaml"))


def test_same_model_as_the_yaml_example():
    assert loads_scene(SPEC_DSL, "k.afford")[0] == loads_scene(SPEC_YAML, "k.yaml")[0]


@pytest.mark.parametrize(
    "written, value, unit",
    [("8 cm", 8.0, "cm"), ("0.1 m", 0.1, "m"), ("30 deg", 30.0, "deg"), ("0.5 rad", 0.5, "rad"),
     ("5 mm", 5.0, "mm"), ("10cm", 10.0, "cm"), ("-2.5e1 mm", -25.0, "mm")],
)
def test_numbers_with_units_become_quantities(written, value, unit):
    text = f"afford 1 scene s robot r {{ actions a }} object o at ({written}, 0, 0) {{}}"
    x = field(parse_tree(text, "u.afford"), "objects", 0, "pose", "position", 0)
    assert x.value == Quantity(value, unit) and type(x.value.value) is float


@pytest.mark.parametrize("written, value", [("1", 1), ("+4", 4), ("-0", 0), ("1.0", 1.0), (".5", 0.5), ("-2e-3", -0.002), ("1.", 1.0)])
def test_plain_numbers_keep_int_or_float(written, value):
    text = f"afford 1 scene s robot r {{ actions a }} object o at ({written}) {{}}"
    x = field(parse_tree(text, "n.afford"), "objects", 0, "pose", "position", 0).value
    assert x == value and type(x) is type(value)


def test_huge_numbers_reach_the_validator_as_non_finite():
    text = f"afford 1 scene s robot r {{ actions a }} object o at ({'9' * 5000}, 1e999, 0) {{}}"
    with pytest.raises(SceneError) as err:
        loads_scene(text, "big.afford")
    assert "finite" in str(err.value) and "big.afford:1:" in str(err.value)


def test_keywords_are_names_where_a_name_is_expected():
    text = "afford 1 scene scene robot robot { actions [slot, state] } object slot { actions [state] slot approach approach radius 1 state m }"
    tree = parse_tree(text, "k.afford")
    assert plain(tree) == [
        ("afford", 1), ("scene", "scene"), ("robot", [("name", "robot"), ("actions", ["slot", "state"])]),
        ("objects", [[("name", "slot"), ("actions", ["state"]),
                      ("slots", [[("name", "approach"), ("approach", [("radius", 1)])]]),
                      ("states", [("m", [])])]]),
    ]


def test_actions_forms_and_empty_parts():
    text = "afford 1 scene s robot r { actions a, b } object o { actions [] slot x approach slot y region state z }"
    obj = plain(field(parse_tree(text, "f.afford"), "objects", 0))
    assert plain(field(parse_tree(text, "f.afford"), "robot", "actions")) == ["a", "b"]
    assert obj == [("name", "o"), ("actions", []), ("slots", [[("name", "x"), ("approach", [])], [("name", "y"), ("region", [])]]),
                   ("states", [("z", [])])]


def test_no_objects_gives_an_empty_list():
    tree = parse_tree("afford 1\nscene s\nrobot r { actions a }\n", "e.afford")
    assert plain(field(tree, "objects")) == []
    assert loads_scene("afford 1 scene s robot baxter { actions a }", "e.afford")[0].objects == ()


def test_repeats_stay_repeated_for_the_validator():
    text = "afford 1\nscene s\nrobot baxter { actions a }\nobject lid {}\nobject pot {}\nobject lid { actions a actions b }\n"
    tree = parse_tree(text, "d.afford")
    assert [plain(field(o, "name")) for o in field(tree, "objects").value] == ["lid", "pot", "lid"]
    assert [k.value for k, _ in field(tree, "objects", 2).value] == ["name", "actions", "actions"]
    with pytest.raises(SceneError) as err:
        loads_scene(text, "d.afford")
    message = str(err.value)
    first, second = where(text, "actions a", 1), where(text, "actions b")
    assert f"d.afford:{second[0]}:{second[1]}: field 'actions'" in message
    assert f"given twice (first at {first[0]}:{first[1]})" in message
    lid1, lid2 = where(text, "lid"), where(text, "lid", 1)
    assert f"d.afford:{lid2[0]}:{lid2[1]}: object 'lid' is defined twice (first at {lid1[0]}:{lid1[1]})" in message


def test_validator_messages_carry_dsl_positions():
    text = "afford 1\nscene s\nrobot baxter { actions grasp }\nobject o {\n  slot grasp approach radius -3 cm\n}\n"
    with pytest.raises(SceneError) as err:
        loads_scene(text, "v.afford")
    (error,) = [d for d in err.value.diagnostics if d.severity == "error"]
    assert (error.span.line, error.span.col) == where(text, "-3 cm") and "radius" in error.message


def test_comments_tabs_and_crlf_do_not_matter():
    messy = "# head\r\nafford 1\t# v\r\nscene   kitchen#x\r\nrobot baxter{arm left actions grasp}# r\r\n"
    clean = "afford 1 scene kitchen robot baxter { arm left actions grasp }"
    assert plain(parse_tree(messy, "m.afford")) == plain(parse_tree(clean, "c.afford"))


def test_too_large_is_rejected_before_parsing():
    with pytest.raises(SceneError) as err:
        parse_tree("#" * (MAX_FILE_BYTES + 1), "big.afford")
    assert err.value.span.line == 1 and "too large" in str(err.value)
    # Multi-byte characters count as bytes.
    with pytest.raises(SceneError):
        parse_tree("#" + "é" * (MAX_FILE_BYTES // 2 + 1), "big.afford")


def test_grammar_ships_with_the_package_and_parser_is_cached():
    from importlib.resources import files

    assert (files("afford.grammar") / "afford.lark").read_text(encoding="utf-8") == grammar_text()
    assert parser() is parser()


@pytest.mark.parametrize("path", INVALID, ids=[p.stem for p in INVALID])
def test_invalid_files_give_the_expected_message(path):
    text = path.read_text(encoding="utf-8")
    m = re.match(r"# expect: (\d+):(\d+) (.+)\n", text)
    assert m, f"{path.name} must start with '# expect: LINE:COL message'"
    with pytest.raises(SceneError) as err:
        parse_tree(text, path.name)
    (diag,) = err.value.diagnostics
    assert (diag.span.file, diag.span.line, diag.span.col) == (path.name, int(m[1]), int(m[2]))
    assert m[3] in diag.message


def test_the_corpus_is_not_empty():
    assert len(INVALID) >= 15


def _only_scene_errors(text: str) -> None:
    try:
        parse_tree(text, "fuzz.afford")
    except SceneError as err:
        assert err.diagnostics and all(d.span and d.span.line >= 1 and d.span.col >= 1 for d in err.diagnostics)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.text(max_size=200))
def test_garbage_gives_only_scene_errors(text):
    _only_scene_errors(text)


@settings(max_examples=150, deadline=None)
@given(st.text(alphabet="afordscenbtijxyz0123456789.-+e (){}[],#\n\t:", max_size=120))
def test_near_dsl_garbage_gives_only_scene_errors(text):
    _only_scene_errors("afford 1 scene s " + text)


_PIECES = ["(", ")", "{", "}", "[", "]", ",", " ", "\n", "cm", "1", "-", ".", "e", "slot", "state", "x", "#", '"', "\x00", "é"]


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.integers(0, len(EXAMPLE)), st.integers(0, 5), st.sampled_from(_PIECES)), min_size=1, max_size=6))
def test_mutated_example_gives_a_tree_or_a_scene_error(edits):
    text = EXAMPLE
    for pos, cut, piece in edits:
        pos = min(pos, len(text))
        text = text[:pos] + piece + text[pos + cut:]
    _only_scene_errors(text)
