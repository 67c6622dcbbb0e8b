"""Files that cost more than they say: devices, pipes, links, stale folders, absurd spans and
scenes whose few kilobytes ask for quadratic work (`intent import`, `run --input replay:`,
`intent eval`, `check`, `viz fsm export`)."""

from __future__ import annotations

import contextlib
import os
import threading
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from afford.cli import cli
from afford.cli.common import run_guarded

HERE = Path(__file__).parent
KITCHEN = "scenes/kitchen.yaml"
UNTIL = ["--robot", "sim", "--seconds", "5"]  # a replay that is not refused ends: it fails, not hangs
ZERO = "/dev/zero"


def run(args: list[str], capsys) -> tuple[int, str]:
    code = run_guarded(cli, args)
    return code, capsys.readouterr().err


@contextlib.contextmanager
def unblocked(fifo: Path) -> Iterator[None]:
    """While inside: a reader that waits on `fifo` for a writer is let go within seconds (it
    then reads an empty file), so a regression fails the test instead of hanging it."""
    done = threading.Event()

    def let_go() -> None:
        while not done.wait(3.0):
            with contextlib.suppress(OSError):  # ENXIO: nobody is waiting to read
                os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))

    helper = threading.Thread(target=let_go, daemon=True)
    helper.start()
    try:
        yield
    finally:
        done.set()
        helper.join()


def _lab(tmp_path: Path, n: int = 2) -> tuple[Path, Path]:
    """A folder of `n` trial CSVs (metres, seconds) and an object table."""
    trials = tmp_path / "trials"
    trials.mkdir()
    for i in range(n):
        rows = "".join(f"{k / 10:.1f},{0.4 + 0.02 * k + 0.01 * i},0.0,0.2,{'cup' if k == 0 else ''}\n" for k in range(5))
        (trials / f"r{i}.csv").write_text("t,x,y,z,target\n" + rows)
    table = tmp_path / "objects.csv"
    table.write_text("name,x,y,z\ncup,0.7,0.1,0.0\nbowl,0.7,-0.2,0.0\n")
    return trials, table


def _import(trials: Path, table: Path, out: Path, capsys) -> tuple[int, str]:
    return run(["intent", "import", str(trials), "--objects", str(table), "-o", str(out)], capsys)


# -- what is not a regular file is refused before it is read ----------------------------------

def _hostile(tmp_path: Path, kind: str, name: str) -> Path:
    p = tmp_path / name
    if kind == "zero":
        if not os.path.exists(ZERO):
            pytest.skip(f"{ZERO} does not exist on this system")
        p.symlink_to(ZERO)
    else:
        os.mkfifo(p)
    return p


@pytest.mark.parametrize("kind", ["zero", "fifo"])
def test_a_replay_of_a_device_or_a_pipe_is_refused_before_it_is_read(tmp_path: Path, kind: str, capsys) -> None:
    rec = _hostile(tmp_path, kind, "rec.csv")
    with unblocked(rec):
        code, err = run(["run", KITCHEN, "--input", f"replay:{rec}", *UNTIL], capsys)
    assert code == 2 and "Traceback" not in err, err
    assert f"{rec}: not a regular file" in err


@pytest.mark.parametrize("kind", ["zero", "fifo"])
@pytest.mark.parametrize("which", ["trial in the folder", "trial given itself", "object table"])
def test_an_import_of_a_device_or_a_pipe_is_refused_before_it_is_read(tmp_path: Path, kind: str, which: str,
                                                                        capsys) -> None:
    trials, table = _lab(tmp_path)
    bad = _hostile(tmp_path if which == "object table" else trials, kind, "t.csv" if which == "object table" else "r9.csv")
    source = bad if which == "trial given itself" else trials
    with unblocked(bad):
        code, err = _import(source, bad if which == "object table" else table, tmp_path / "out", capsys)
    assert code == 2 and "Traceback" not in err, err
    assert f"{bad}: not a regular file" in err
    assert not (tmp_path / "out").exists()


# -- the dataset folder is written afresh, never over a source, never through a link ------------

def test_importing_two_trials_over_a_dataset_of_five_leaves_two(tmp_path: Path, capsys) -> None:
    from afford.intent.dataset import read_dataset

    out = tmp_path / "data"
    code, err = run(["intent", "dataset", "--layouts", "5", "--trials", "1", "-o", str(out)], capsys)
    assert code == 0 and len(list(out.glob("*.json"))) == 5, err
    trials, table = _lab(tmp_path)
    code, err = _import(trials, table, out, capsys)
    assert code == 0, err
    assert sorted(p.name for p in out.iterdir()) == ["trial_00000.json", "trial_00001.json"]
    assert [tr.meta["imported_from"] for tr in read_dataset(out)] == ["r0.csv", "r1.csv"]


def test_a_dataset_folder_holding_other_files_is_refused_and_kept(tmp_path: Path, capsys) -> None:
    trials, table = _lab(tmp_path)
    out = tmp_path / "data"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    (out / "trial_00000.json").write_text("old")
    code, err = _import(trials, table, out, capsys)
    assert code == 2 and "Traceback" not in err and "notes.txt" in err, err
    assert (out / "notes.txt").read_text() == "mine" and (out / "trial_00000.json").read_text() == "old"


@pytest.mark.parametrize("where", ["the trial folder", "inside the trial folder", "a trial file",
                                   "the object table"])
def test_an_output_that_is_a_source_is_refused_and_nothing_changes(tmp_path: Path, where: str, capsys) -> None:
    trials, table = _lab(tmp_path)
    out = {"the trial folder": trials, "inside the trial folder": trials / "data",
           "a trial file": trials / "r0.csv", "the object table": table}[where]
    before = {p: p.read_bytes() for p in [*trials.iterdir(), table]}
    code, err = _import(trials, table, out, capsys)
    assert code == 2 and "Traceback" not in err, err
    if out.is_file():  # -o is a folder: the option refuses a file by itself
        assert f"{out}' is a file" in err, err
    else:
        assert f"{out}: -o " in err and ("names the" in err or "lies inside" in err), err
    assert {p: p.read_bytes() for p in [*trials.iterdir(), table]} == before
    assert not (trials / "data").exists()


def test_a_trial_file_that_is_a_link_is_replaced_not_written_through(tmp_path: Path, capsys) -> None:
    trials, table = _lab(tmp_path)
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    out = tmp_path / "data"
    out.mkdir()
    (out / "trial_00000.json").symlink_to(victim)
    code, err = _import(trials, table, out, capsys)
    assert code == 0, err
    assert victim.read_text() == "precious"
    assert not (out / "trial_00000.json").is_symlink() and len(list(out.iterdir())) == 2


# -- one import's samples: arrays, bounded; read a chunk at a time as if row by row ------------

def test_the_samples_of_one_import_are_bounded_at_the_row_past_the_bound(tmp_path: Path, capsys, monkeypatch) -> None:
    from afford.intent import trial_import

    monkeypatch.setattr(trial_import, "MAX_IMPORT_SAMPLES", 7)  # two trials of 5 samples: 10
    trials, table = _lab(tmp_path)
    code, err = _import(trials, table, tmp_path / "out", capsys)
    assert code == 2 and "Traceback" not in err, err
    assert f"{trials / 'r1.csv'}:4:1: " in err and "more than 7 samples" in err, err
    assert not (tmp_path / "out").exists()


def _trial_rows(n: int, bad: int | None = None, cell: str = "") -> str:
    rows = [f"{k * 0.01:.2f},{0.4 + 0.001 * k:.4f},0.0,0.2,{'cup' if k == 0 else ''}" for k in range(n)]
    if bad is not None:
        parts = rows[bad].split(",")
        parts[1] = cell
        rows[bad] = ",".join(parts)
    return "t,x,y,z,target\n" + "\n".join(rows) + "\n"


@pytest.mark.parametrize(("cell", "what"), [("x1", "not a number"), ("nan", "not finite"),
                                            ("2000", "further than a kilometre")])
@pytest.mark.parametrize("bad", [0, 3, 4, 9])
def test_chunks_report_the_first_fault_where_a_row_by_row_reader_would(tmp_path: Path, monkeypatch, bad: int,
                                                                         cell: str, what: str) -> None:
    from afford.errors import DataError
    from afford.intent.trial_import import ImportSpec, _Samples, read_trial_csv

    monkeypatch.setattr(_Samples, "CHUNK", 4)
    path = tmp_path / "r.csv"
    objects = {"cup": np.array([0.7, 0.1, 0.0])}
    path.write_text(_trial_rows(10))
    trial, _ = read_trial_csv(path, ImportSpec(), objects)
    assert isinstance(trial.x, np.ndarray) and trial.x.shape == (10, 3)
    assert trial.t.tolist() == pytest.approx([k * 0.01 for k in range(10)])
    assert trial.x[:, 0].tolist() == pytest.approx([0.4 + 0.001 * k for k in range(10)])
    path.write_text(_trial_rows(10, bad, cell))
    with pytest.raises(DataError, match=f"r.csv:{bad + 2}:.*{what}"):
        read_trial_csv(path, ImportSpec(), objects)


def test_the_dataset_text_is_json_dumps_of_the_trial_byte_for_byte() -> None:
    import json

    from afford.intent.dataset import Trial, trial_text

    rng = np.random.default_rng(3)
    scale = rng.choice([1e-9, 1e-5, 1.0, 1e3], size=(5000, 3))
    halves = np.array([[5e-7, -5e-7, 2.5e-6], [1.5e-6, -0.0, 0.0000125]])  # where numpy's rounding differs
    trial = Trial("a", ("a", "b"), rng.normal(size=(2, 3)), np.cumsum(rng.random(5002)),
                  np.vstack([rng.normal(size=(5000, 3)) * scale, halves]), {"imported_from": "r.csv"})
    assert trial_text(trial) == json.dumps(trial.to_json(), separators=(",", ":"))


# -- a replay that would never end ------------------------------------------------------------

@pytest.mark.parametrize(("rows", "line", "what"), [
    ("0,0.65,0.2,0.15,0\n1e12,0.65,0.2,0.15,0\n", 3, "may pause at most 600 s"),
    ("".join(f"{k * 300},0.65,0.2,0.15,0\n" for k in range(25)), 15, "at most 3600 s are replayed"),
])
def test_a_replay_of_absurd_span_is_refused_at_its_row(tmp_path: Path, rows: str, line: int, what: str,
                                                        capsys) -> None:
    rec = tmp_path / "rec.csv"
    rec.write_text("t,x,y,z,gripper\n" + rows)
    code, err = run(["run", KITCHEN, "--input", f"replay:{rec}", *UNTIL], capsys)
    assert code == 2 and "Traceback" not in err, err
    assert err.startswith(f"{rec}:{line}:1: ") and what in err, err
    assert "--max-duration" not in err  # `afford run` has no such option


# -- a model file whose filter overflows ------------------------------------------------------

@pytest.mark.parametrize(("name", "field"), [("filter_sigma_1e308.json", "sigma"),
                                             ("mincost_filter_gate_1e308.json", "gate")])
def test_eval_with_a_filter_of_1e308_is_exit_2_naming_file_and_field(tmp_path: Path, name: str, field: str,
                                                                       capsys) -> None:
    data = tmp_path / "data"
    assert run(["intent", "dataset", "--layouts", "1", "--trials", "2", "-o", str(data)], capsys)[0] == 0
    model = HERE / "models" / name
    code, err = run(["intent", "eval", str(model), str(data)], capsys)
    assert code == 2 and "Traceback" not in err, err
    assert err.startswith(f"{model}: ") and f"filter field '{field}' is 1e+308" in err, err


# -- scenes whose few kilobytes ask for quadratic work -----------------------------------------

def states_times_actions(n: int) -> str:
    """One object of n states and n shared actions (each state repeats them: n² labels), ~21 KB at 1300."""
    return "\n".join([
        "afford: 1", "scene: h", "robot: {name: baxter, actions: [grasp, a]}", "objects:",
        "  - name: o", "    initial: s0", "    slots: [grasp, a]",
        "    actions: [" + ", ".join(f"b{i}" for i in range(n)) + ", a]",
        "    states: {" + ", ".join(f"s{i}: {{}}" for i in range(n)) + "}"]) + "\n"


def _no_nodes(monkeypatch) -> None:
    from afford.scene.model import SceneObject

    def refuse(self):
        raise AssertionError("graph nodes were made before the bound was checked")
    monkeypatch.setattr(SceneObject, "facets", refuse)


def test_a_scene_of_states_times_labels_is_refused_before_any_node_is_made(tmp_path: Path, capsys,
                                                                            monkeypatch) -> None:
    from afford.scene.limits import LABELS_PER_EDGE, MAX_EDGES

    scene = tmp_path / "states.yaml"
    scene.write_text(states_times_actions(1300))
    assert 20_000 < scene.stat().st_size < 22_000
    _no_nodes(monkeypatch)
    for args in (["check", str(scene)], ["viz", "fsm", "export", str(scene), "-o", str(tmp_path / "f.svg")]):
        code, err = run(args, capsys)
        assert code == 2 and "Traceback" not in err, err
        assert f"{scene}:5:11: with object 'o' the scene's graph nodes hold more than " \
               f"{LABELS_PER_EDGE * MAX_EDGES} actions and slots" in err, err
        assert "its 1300 states each repeat its 1301 actions" in err and "--max-edges N" in err
    assert not (tmp_path / "f.svg").exists()


def test_max_edges_raises_the_label_bound_with_it(tmp_path: Path, capsys) -> None:
    scene = tmp_path / "states.yaml"
    scene.write_text(states_times_actions(40))  # 2 + 40 x 43 labels; 80 + 40 x 39 edges
    assert run(["check", str(scene), "--max-edges", "2000"], capsys)[0] == 0
    code, err = run(["check", str(scene), "--max-edges", "80"], capsys)
    assert code == 2 and "more than 1600 actions and slots" in err, err


def test_a_slot_repeated_in_shared_slots_is_one_error_not_one_per_state(tmp_path: Path, capsys) -> None:
    scene = tmp_path / "twice.yaml"
    states = ", ".join(f"s{i}: {{slots: [c{i}]}}" for i in range(500))
    scene.write_text("afford: 1\nscene: h\nrobot: {name: baxter, actions: [grasp]}\nobjects:\n"
                     f"  - name: o\n    initial: s0\n    slots: [grasp, b, b]\n    states: {{{states}}}\n")
    code, err = run(["check", str(scene)], capsys)
    assert code == 2 and err.count("slot 'b' is given twice") == 1, err


def test_the_supervisor_of_many_slots_looks_each_slot_up_once(monkeypatch) -> None:
    import afford
    from afford.scene.model import Facet
    from afford.scene.reader import loads_scene

    n = 2000
    labels = ", ".join(f"s{i}" for i in range(n))
    scene, _ = loads_scene(f"afford: 1\nscene: h\nrobot: {{name: baxter, actions: [{labels}]}}\n"
                           f"objects:\n  - name: o\n    slots: [{labels}]\n", "many.yaml")
    graph = afford.build_graph(scene)

    def scan(self, label):
        raise AssertionError("a slot was searched for along all the slots of a node")
    monkeypatch.setattr(Facet, "slot", scan)
    spec = afford.compile_supervisor(graph, scene)
    names = [s.name for s in spec.states]
    assert len(names) == 2 + n and names[n] == f"ACTION(o:s{n - 1})" and names[-1] == "FREE_MOTION(o)"


def dense_long_names(n: int) -> str:
    """n objects of 60-character names, each acting on every other: ~2 KB at 9."""
    a = "a" * 60
    return "\n".join(["afford: 1", "scene: dense", "robot: {name: baxter, actions: [grasp]}", "objects:"]
                     + [f"  - {{name: {'o' * 57}{i:03d}, actions: [{a}], slots: [grasp, {a}]}}" for i in range(n)]) + "\n"


def test_a_dense_scene_of_long_names_is_drawn_whole(tmp_path: Path, capsys) -> None:
    """The 2 KB scene whose figure took the hand-written layout 22 s: Graphviz draws every state."""
    import afford

    scene = tmp_path / "long.yaml"
    scene.write_text(dense_long_names(9))  # 91 states, 180 transitions
    assert scene.stat().st_size < 2200
    out = tmp_path / "fsm.svg"
    code, err = run(["viz", "fsm", "export", str(scene), "-o", str(out)], capsys)
    assert code == 0, err
    svg = out.read_text()
    assert svg.startswith("<?xml")
    states = afford.compile_supervisor(afford.build_graph(afford.load_scene(scene)), afford.load_scene(scene)).states
    assert len(states) == 91 and all(f">{s.name}<" in svg for s in states)
