"""`afford plot` without --scene draws what it can and says what the scene would add."""

from __future__ import annotations

from click.testing import CliRunner

from afford.cli import cli

KITCHEN = "scenes/kitchen.yaml"
OPERATOR = "scenes/recordings/kitchen_operator.csv"


def test_plot_without_the_scene_names_the_missing_panel(tmp_path):
    log, out = tmp_path / "log.csv", tmp_path / "log.png"
    r = CliRunner().invoke(cli, ["simulate", KITCHEN, "--operator", OPERATOR, "-o", str(log)])
    assert r.exit_code == 0, r.output
    bare = CliRunner().invoke(cli, ["plot", str(log), "-o", str(out)])
    assert bare.exit_code == 0 and out.read_bytes().startswith(b"\x89PNG")
    assert "without the distance to the active fixture: give --scene" in bare.output
    full = CliRunner().invoke(cli, ["plot", str(log), "--scene", KITCHEN, "-o", str(tmp_path / "f.png")])
    assert full.exit_code == 0 and "without the distance" not in full.output
