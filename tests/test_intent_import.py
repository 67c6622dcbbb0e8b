"""`afford intent import`: per-trial CSVs and an object table -> a dataset eval can read."""

import json

import pytest

from afford.cli import main
from afford.intent.dataset import read_dataset


def main_rc(argv):
    with pytest.raises(SystemExit) as e:
        main(argv)
    return e.value.code


def _lab(tmp_path):
    """Two trials in millimetres and milliseconds, columns named the lab's way."""
    d = tmp_path / "lab"
    (d / "trials").mkdir(parents=True)
    (d / "objects.csv").write_text("name,x,y,z,trial\ncup,700,100,-50,\nbowl,700,-200,-50,\n"
                                   "jar,800,0,-50,b\n")
    (d / "trials" / "a.csv").write_text("time_ms,hx,hy,hz,goal\n0,450,0,150,cup\n50,460,10,140,\n"
                                        "100,,,,\n150,500,40,100,cup\n")
    (d / "trials" / "b.csv").write_text("time_ms,hx,hy,hz,goal\n1000,450,0,150,jar\n1050,470,0,140,jar\n")
    return d


ARGS = ["--time", "time_ms", "--time-units", "ms", "--position", "hx,hy,hz", "--target", "goal",
        "--units", "mm"]


def test_import_writes_a_dataset_in_metres_and_seconds(tmp_path, capsys):
    d = _lab(tmp_path)
    out = tmp_path / "out"
    assert main_rc(["intent", "import", str(d / "trials"), "--objects", str(d / "objects.csv"),
                    *ARGS, "-o", str(out)]) == 0
    assert "2 trials" in capsys.readouterr().out
    a, b = read_dataset(out)
    assert a.target == "cup" and a.names == ("cup", "bowl")
    assert a.t.tolist() == pytest.approx([0.0, 0.05, 0.15])  # the row without a position is skipped
    assert a.x[2].tolist() == pytest.approx([0.5, 0.04, 0.1])
    assert b.names == ("cup", "bowl", "jar") and b.objects[2].tolist() == pytest.approx([0.8, 0.0, -0.05])
    assert b.t[0] == 0.0  # each trial's clock starts at its first sample


def test_imported_dataset_evaluates_with_a_training_free_model(tmp_path, capsys):
    d = _lab(tmp_path)
    out = tmp_path / "out"
    assert main_rc(["intent", "import", str(d / "trials"), "--objects", str(d / "objects.csv"),
                    *ARGS, "-o", str(out)]) == 0
    capsys.readouterr()
    assert main_rc(["intent", "eval", "mincost", str(out), "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["trials"] == 2 and r["model"] == "mincost"


@pytest.mark.parametrize("edit, where, what", [
    (("a.csv", "time_ms,hx,hy,hz,goal\n0,450,0,150,cup\n50,4x0,10,140,\n"), "a.csv:3:2", "not a number"),
    (("a.csv", "time_ms,hx,hy,hz,goal\n0,450,0,150,cup\n0,460,0,150,\n"), "a.csv:3:1", "does not increase"),
    (("a.csv", "time_ms,hx,hy,hz,goal\n0,450,0,150,cup\n50,460,0,150,bowl\n"), "a.csv:3:5", "second target"),
    (("a.csv", "time_ms,hx,hy,hz,goal\n0,450,0,150,pan\n50,460,0,150,\n"), "a.csv", "not in the object table"),
    (("a.csv", "time,hx,hy,hz,goal\n0,450,0,150,cup\n"), "a.csv:1", "no column 'time_ms'"),
    (("../objects.csv", "name,x,y,z\ncup,1,2,3\ncup,1,2,3\n"), "objects.csv:3", "listed twice"),
])
def test_bad_input_names_file_and_line(tmp_path, capsys, edit, where, what):
    d = _lab(tmp_path)
    (d / "trials" / edit[0]).write_text(edit[1])
    rc = main_rc(["intent", "import", str(d / "trials"), "--objects", str(d / "objects.csv"),
                  *ARGS, "-o", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert rc == 2 and where in err and what in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
