"""`afford simulate --physics`: the kitchen's recording replayed in MuJoCo, grasps by contact only."""

from __future__ import annotations

import csv
from pathlib import Path

from afford.cli import cli
from afford.cli.common import run_guarded

OPERATOR = "scenes/recordings/kitchen_operator.csv"
SCENE = "scenes/kitchen_physics.yaml"
POT = (0.80, 0.25, -0.05 + 0.12)  # the pot's top, where the lid is put


def _replay(tmp_path, recording=OPERATOR, quiet=True):
    log = tmp_path / "log.csv"
    code = run_guarded(cli, ["simulate", SCENE, "--operator", str(recording), "--physics", *(["-q"] if quiet else []),
                             "-o", str(log)])
    assert code == 0
    return list(csv.DictReader(log.open()))


def test_the_lid_is_carried_by_the_fingers_onto_the_pot_and_the_log_has_its_measured_pose(tmp_path, capsys):
    rows = _replay(tmp_path, quiet=False)
    out = capsys.readouterr().out
    assert "measured at the end (physics): lid at (" in out
    assert {f"obj.lid.{f}" for f in ("x", "y", "z", "qx", "qy", "qz", "qw")} <= set(rows[0])
    assert "INTERACTION(lid, pot)" in {r["state"] for r in rows}
    end = {k: float(v) for k, v in rows[-1].items() if k.startswith("obj.lid.")}
    assert abs(end["obj.lid.z"] - POT[2]) < 0.005  # resting on the pot's top
    assert abs(end["obj.lid.x"] - POT[0]) < 0.03 and abs(end["obj.lid.y"] - POT[1]) < 0.03
    assert abs(end["obj.lid.qw"]) > 0.9 and abs(end["obj.lid.qx"]) < 0.05  # upright, turned at most about z
    scoop = {float(r["obj.scoop.z"]) for r in rows}
    assert max(scoop) - min(scoop) < 0.002  # nobody touched it


def test_with_the_gripper_never_closed_the_lid_stays_where_it_was(tmp_path):
    lines = Path(OPERATOR).read_text().splitlines()
    head, body = lines[0], lines[1:]
    opened = [",".join(line.split(",")[:4] + ["0"]) for line in body]
    rec = tmp_path / "open.csv"
    rec.write_text("\n".join([head, *opened]) + "\n")
    rows = _replay(tmp_path, rec)
    z = [float(r["obj.lid.z"]) for r in rows]
    assert max(z) - min(z) < 0.005
    assert "FREE_MOTION(lid)" not in {r["state"] for r in rows}


def test_physics_needs_the_scene_file_and_says_so(tmp_path, capsys):
    code = run_guarded(cli, ["simulate", "generated/kitchen_physics/supervisor.json", "--operator", OPERATOR,
                             "--physics", "-o", str(tmp_path / "l.csv")])
    err = capsys.readouterr().err
    assert code == 2 and "the physics needs the scene file" in err and "Traceback" not in err
