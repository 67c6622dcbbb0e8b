"""Scenes that expand past every bound: objects acting on every other (issue 8, item 2)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from strategies import scenes

from afford.bench.synthetic import synthetic_scene
from afford.cli import cli
from afford.cli.common import run_guarded
from afford.compiler.affordance_graph import build_graph
from afford.compiler.expansion_bound import count_edges
from afford.errors import InputError, SceneError
from afford.scene.limits import MAX_EDGES
from afford.scene.reader import loads_scene
from afford.viz import MAX_DRAWN, export_fsm, export_graph


def dense(n: int) -> str:
    """n objects, each acting on every other: n² edges from about 50 bytes an object."""
    lines = ["afford: 1", "scene: dense", "robot: {name: baxter, actions: [grasp]}", "objects:"]
    lines += [f"  - {{name: o{i}, actions: [a], slots: [grasp, a]}}" for i in range(n)]
    return "\n".join(lines) + "\n"


def _run(args: list[str], capsys) -> tuple[int, str]:
    code = run_guarded(cli, args)
    return code, capsys.readouterr().err


def _recording(tmp_path: Path) -> Path:
    """A few samples of the hand standing still, for `afford simulate`."""
    rec = tmp_path / "still.csv"
    rec.write_text("t,x,y,z,gripper\n" + "".join(f"{k / 100:.2f},0.6,0.3,0.2,0\n" for k in range(5)))
    return rec


def _command_line(command: list[str], scene: Path, tmp_path: Path) -> list[str]:
    if command[0] == "compile":
        return [*command, str(scene), "-o", str(tmp_path / "out")]
    if command[0] == "simulate":
        return [*command, str(scene), "--operator", str(_recording(tmp_path)), "-o", str(tmp_path / "out")]
    return [*command, str(scene)]


@pytest.mark.parametrize("command", [["compile"], ["check"], ["viz", "graph", "export", "-f", "dot", "-o", "-"],
                                     ["viz", "fsm", "export", "-f", "json", "-o", "-"], ["simulate", "-q"]])
def test_a_scene_past_the_edge_bound_is_refused_at_the_action_that_passes_it(tmp_path: Path, capsys, command) -> None:
    scene = tmp_path / "dense.yaml"
    scene.write_text(dense(120))  # 6 KB, 14 400 edges
    code, err = _run(_command_line(command, scene, tmp_path), capsys)
    assert code == 2 and "Traceback" not in err
    assert f"{scene}:" in err and f"more than {MAX_EDGES} affordance edges" in err
    assert "--max-edges N" in err and "afford.scene.limits.MAX_EDGES" in err
    assert not (tmp_path / "out").exists()


def test_the_error_points_at_the_action_that_passes_the_bound(capsys) -> None:
    with pytest.raises(SceneError) as info:
        loads_scene(dense(12), "d.yaml", max_edges=100)
    # the robot gives 12 edges, each object 11 more: the 9th object (o8, line 13) passes 100
    span = info.value.diagnostics[0].span
    assert (span.file, span.line) == ("d.yaml", 13) and dense(12).splitlines()[12][span.col - 1:].startswith("a]")


@pytest.mark.parametrize(("bound", "code"), [(143, 2), (144, 0)])
def test_max_edges_raises_or_lowers_the_bound_exactly(tmp_path: Path, capsys, bound: int, code: int) -> None:
    scene = tmp_path / "dense.yaml"
    scene.write_text(dense(12))  # 12 robot edges + 12 x 11 object edges = 144
    got, err = _run(["compile", str(scene), "-o", str(tmp_path / "out"), "--max-edges", str(bound)], capsys)
    assert got == code, err


@pytest.mark.parametrize(("bound", "code"), [(143, 2), (144, 0)])
def test_simulate_takes_max_edges_with_the_same_meaning(tmp_path: Path, capsys, bound: int, code: int) -> None:
    scene = tmp_path / "dense.yaml"
    scene.write_text(dense(12))  # 144 edges, as above
    args = _command_line(["simulate", "-q"], scene, tmp_path) + ["--max-edges", str(bound)]
    got, err = _run(args, capsys)
    assert got == code and "Traceback" not in err, err
    assert (f"more than {bound} affordance edges" in err) == (code == 2)
    assert (tmp_path / "out").is_file() == (code == 0)


def test_simulate_help_names_max_edges_like_compile() -> None:
    from click.testing import CliRunner

    words = []
    for command in ("compile", "simulate"):
        out = CliRunner().invoke(cli, [command, "--help"]).output
        words.append(" ".join(out.split("--max-edges N", 1)[1].split("[default")[0].split()))
    assert words[0].startswith("Refuse a scene that expands into more affordance edges than N")
    assert words[0] == words[1]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes(max_objects=5))
def test_the_count_is_the_graphs_edge_count(scene) -> None:
    assert count_edges(scene) == build_graph(scene).number_of_edges()


def test_the_thousand_object_benchmark_scene_is_far_inside_the_bound() -> None:
    scene, _ = loads_scene(synthetic_scene(1000), "synthetic1000.yaml")
    assert count_edges(scene) < MAX_EDGES / 4


def test_a_figure_past_the_drawing_bound_is_refused_but_text_formats_are_written(tmp_path: Path, capsys) -> None:
    scene = tmp_path / "dense.yaml"
    scene.write_text(dense(30))  # 931 boxes and arrows in the graph, ~2800 in the supervisor
    for kind in ("graph", "fsm"):
        code, err = _run(["viz", kind, "export", str(scene), "-o", str(tmp_path / f"{kind}.svg")], capsys)
        assert code == 2 and f"{scene}: the figure would have" in err and "--max-drawn N" in err, err
        assert not (tmp_path / f"{kind}.svg").exists()
        code, err = _run(["viz", kind, "export", str(scene), "-o", str(tmp_path / f"{kind}.dot")], capsys)
        assert code == 0, err


def test_the_drawing_bound_is_an_input_error_of_the_api() -> None:
    scene, _ = loads_scene(dense(30), "d.yaml")
    graph = build_graph(scene)
    with pytest.raises(InputError, match=f"more than {MAX_DRAWN} in all"):
        export_graph(graph, "png")
    with pytest.raises(InputError, match="more than 10 in all"):
        export_fsm({"states": [{"name": f"s{i}"} for i in range(11)], "transitions": []}, "svg", max_drawn=10)
