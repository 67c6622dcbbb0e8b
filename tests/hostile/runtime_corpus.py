"""The run-time half of the hostile corpus (issue 8), written by `python tests/hostile/runtime_corpus.py`.

specs/: supervisor.json and supervisor.py files that `afford simulate` must refuse (exit 2,
FILE: what is wrong), each a small edit of the compiled kitchen; recordings/: operator CSVs
whose rows are bad or whose span is absurd; models/ and datasets/: intent model files and
dataset folders that loading must refuse. Deterministic: the test checks the files on disk
are what this writes.
"""

from __future__ import annotations

import copy
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

HERE = Path(__file__).parent
KITCHEN = Path(__file__).parents[2] / "generated" / "kitchen" / "supervisor.json"

Edit = Callable[[dict], Any]


def _state(d: dict, name: str) -> dict:
    return next(s for s in d["states"] if s["name"] == name)


def _c(name: str) -> Callable[[dict], dict]:
    return lambda d: _state(d, name)["constraint"]


FUNNEL, REGION = _c("ACTION(lid)"), _c("INTERACTION(scoop, pot)")


def _set(get: Callable[[dict], dict], key: str, value: Any) -> Edit:
    def edit(d: dict) -> None:
        get(d)[key] = value
    return edit


def _drop(get: Callable[[dict], dict], key: str) -> Edit:
    def edit(d: dict) -> None:
        del get(d)[key]
    return edit


def _top(key: str, value: Any) -> Edit:
    def edit(d: dict) -> None:
        d[key] = value
    return edit


def _deep(n: int) -> Any:
    v: Any = 0
    for _ in range(n):
        v = [v]
    return v


# name -> an edit of the kitchen spec (returns a replacement when the whole value changes)
SPEC_EDITS: dict[str, Edit] = {
    "funnel_missing_point": _drop(FUNNEL, "point"),
    "funnel_missing_axis": _drop(FUNNEL, "axis"),
    "funnel_point_text": _set(FUNNEL, "point", "0.7 -0.05 0"),
    "funnel_point_two": _set(FUNNEL, "point", [0.7, -0.05]),
    "funnel_point_bool": _set(FUNNEL, "point", [True, 0.0, 0.0]),
    "funnel_point_far": _set(FUNNEL, "point", [1e200, 0.0, 0.0]),
    "funnel_axis_zero": _set(FUNNEL, "axis", [0.0, 0.0, 0.0]),
    "funnel_radius_zero": _set(FUNNEL, "radius", 0),
    "funnel_radius_tiny": _set(FUNNEL, "radius", 1e-13),
    "funnel_radius_huge": _set(FUNNEL, "radius", 1e308),
    "funnel_radius_text": _set(FUNNEL, "radius", "0.1"),
    "funnel_depth_negative": _set(FUNNEL, "depth", -0.4),
    "funnel_frame_sheared": _set(FUNNEL, "frame", [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]),
    "funnel_frame_not_axis": _set(FUNNEL, "frame", [[1, 0, 0], [0, 0, -1], [0, 1, 0]]),
    "funnel_local_text": _set(FUNNEL, "local", "up"),
    "funnel_unknown_field": _set(FUNNEL, "exec", "import os"),
    "region_missing_center": _drop(REGION, "center"),
    "region_size_negative": _set(REGION, "size", [0.12, -0.12, 0.08]),
    "region_rotation_zero": _set(REGION, "rotation", [[0, 0, 0], [0, 0, 0], [0, 0, 0]]),
    "constraint_unknown_type": _set(FUNNEL, "type", "cone"),
    "constraint_a_list": lambda d: _state(d, "ACTION(lid)").__setitem__("constraint", [1, 2]),
    "state_name_number": lambda d: _state(d, "ACTION(lid)").__setitem__("name", 7),
    "state_kind_unknown": lambda d: _state(d, "ACTION(lid)").__setitem__("kind", "dance"),
    "state_a_string": lambda d: d["states"].append("FREE_MOTION"),
    "state_twice": lambda d: d["states"].append(copy.deepcopy(d["states"][0])),
    "states_an_object": _top("states", {"FREE_MOTION": {}}),
    "initial_unknown": _top("initial", "NOWHERE"),
    "initial_list": _top("initial", ["FREE_MOTION"]),
    "transition_lacks_dest": lambda d: d["transitions"][0].pop("dest"),
    "transition_unknown_state": lambda d: d["transitions"][0].__setitem__("dest", "NOWHERE"),
    "transition_trigger_number": lambda d: d["transitions"][0].__setitem__("trigger", 3),
    "transition_intend_no_target": lambda d: d["transitions"][0].pop("target"),
    "object_position_missing": lambda d: d["objects"][0].pop("position"),
    "object_rotation_sheared": lambda d: d["objects"][0].__setitem__("rotation", [[2, 0, 0], [0, 1, 0], [0, 0, 1]]),
    "arm_unknown": _top("arm", "middle"),
    "format_two": _top("format", 2),
    "label_deep": _set(FUNNEL, "label", _deep(200)),
}

# written as text: what json.dumps cannot produce
SPEC_TEXTS: dict[str, Callable[[str], str]] = {
    "object_position_nan": lambda s: s.replace('"position": [0.7, -0.05, -0.05]', '"position": [NaN, -0.05, -0.05]', 1),
    "funnel_point_infinity": lambda s: s.replace('"point": [0.7, -0.05, -0.01]', '"point": [Infinity, -0.05, -0.01]', 1),
    "funnel_radius_1e400": lambda s: s.replace('"radius": 0.1', '"radius": 1e400', 1),
    "format_5000_digits": lambda s: s.replace('"format": 1', '"format": 1' + "0" * 5000, 1),
    "position_5000_digits": lambda s: s.replace('"position": [0.7, -0.05, -0.05]', '"position": [7' + "0" * 5000 + ", 0, 0]", 1),
    "nested_20000": lambda s: s.replace('"label": "grasp"', '"label": ' + "[" * 20_000 + "]" * 20_000, 1),
    "truncated": lambda s: s[: len(s) // 2],
    "top_level_list": lambda s: "[" + s + "]",
    "empty": lambda s: "",
}

SPEC_MODULES: dict[str, str] = {
    "syntax_error.py": "SPEC = json.loads('{}'\ndef (:\n",
    "raises_systemexit.py": "raise SystemExit(0)\n",
    "raises_error.py": "import json\nraise RuntimeError('boom')\nSPEC = json.loads('{}')\n",
    "side_effect.py": "import pathlib\npathlib.Path('PWNED').touch()\nSPEC = {'states': []}\n",
    "no_spec.py": "import json\nX = 1\n",
    "spec_not_json.py": "import json\nSPEC = json.loads(open('/etc/hostname').read())\n",
    "spec_nan.py": "import json\nSPEC = json.loads('{\"states\": [], \"initial\": NaN}')\n",
}

RECORDINGS: dict[str, str] = {
    # finite but absurd hands: bad rows, the rest replays and the log is whole
    "hand_1e155.csv": "t,x,y,z,gripper\n0.0,0.65,0.2,0.15,0\n0.03,1e155,0.2,0.15,0\n0.07,0.65,-1e200,0.15,0\n0.1,0.65,0.2,0.15,0\n",
    "time_1e300_row.csv": "t,x,y,z,gripper\n0.0,0.65,0.2,0.15,0\n1e300,0.65,0.2,0.15,0\n",
    # spans that would be millions of ticks: refused
    "gap_1e4.csv": "t,x,y,z,gripper\n0,0.65,0.2,0.15,0\n10000,0.65,0.2,0.15,0\n",
    "gap_1e7.csv": "t,x,y,z,gripper\n0,0.65,0.2,0.15,0\n10000000,0.65,0.2,0.15,0\n",
    "long_2h.csv": "t,x,y,z,gripper\n" + "".join(f"{k * 300},0.65,0.2,0.15,0\n" for k in range(25)),
}

MODELS: dict[str, str] = {
    "hidden_infinity.json": None,  # type: ignore[dict-item]  # filled from the shipped model below
    "hidden_1e12.json": None,  # type: ignore[dict-item]
    "hidden_5000_digits.json": None,  # type: ignore[dict-item]
    "nested_20000.json": '{"kind": "default", "format": 1, "mu": ' + "[" * 20_000 + "]" * 20_000 + "}",
    "paper_n_huge.json": '{"kind": "paper", "format": 1, "n_objects": 1' + "0" * 5000 + "}",
    "paper_n_1e9.json": '{"kind": "paper", "format": 1, "n_objects": 1000000000, "mu": [], "sd": []}',
    "mincost_beta_nan.json": '{"kind": "mincost", "format": 1, "beta": NaN}',
    "temperature_1e400.json": None,  # type: ignore[dict-item]
    # finite, but their squares are not: the filter's arithmetic overflowed
    "filter_sigma_1e308.json": None,  # type: ignore[dict-item]
    "mincost_filter_gate_1e308.json": '{"kind": "mincost", "format": 1, "beta": 20.0, "filter": {"gate": 1e308}}',
}

TRIAL = '{"target": "a", "objects": {"a": [0.5, 0.1, 0.0], "b": [0.6, -0.1, 0.0]}, "t": [0, 0.1], "x": [[0.5, 0.0, 0.2], X]}'
DATASETS: dict[str, str] = {
    "huge_integer": TRIAL.replace("X", "[1" + "0" * 5000 + ", 0, 0]"),
    "nested_20000": TRIAL.replace("X", "[" * 20_000 + "]" * 20_000),
    "time_nan": TRIAL.replace('"t": [0, 0.1]', '"t": [0, NaN]').replace("X", "[0.5, 0.0, 0.2]"),
}


def _default_model_text() -> str:
    """A `default` model file (issue 13's shipped one, kept as a golden copy): its fields
    are the ones the corpus breaks."""
    return (Path(__file__).parents[1] / "data" / "intent_default_fit.json").read_text(encoding="utf-8")


def corpus() -> dict[str, str]:
    """Relative path -> file text of the whole run-time corpus."""
    out: dict[str, str] = {}
    base = json.loads(KITCHEN.read_text(encoding="utf-8"))
    for name, edit in SPEC_EDITS.items():
        d = copy.deepcopy(base)
        edit(d)
        out[f"specs/{name}.json"] = json.dumps(d, sort_keys=True) + "\n"
    text = json.dumps(base, sort_keys=True, separators=(", ", ": "))
    for name, change in SPEC_TEXTS.items():
        changed = change(text)
        assert changed != text or name == "empty", name
        out[f"specs/{name}.json"] = changed
    for name, src in SPEC_MODULES.items():
        out[f"specs/{name}"] = src
    for name, src in RECORDINGS.items():
        out[f"recordings/{name}"] = src
    model = _default_model_text()
    hidden = '"hidden":' + str(json.loads(model)["hidden"])
    assert hidden in model
    filled = {
        "hidden_infinity.json": model.replace(hidden, '"hidden": Infinity'),
        "hidden_1e12.json": model.replace(hidden, '"hidden": 1000000000000'),
        "hidden_5000_digits.json": model.replace(hidden, '"hidden": 1' + "0" * 5000),
        "temperature_1e400.json": model.replace('"temperature":', '"temperature":1e400,"x":'),
        "filter_sigma_1e308.json": model.replace('"sigma":0.008', '"sigma":1e308'),
    }
    assert filled["filter_sigma_1e308.json"] != model
    for name, src in MODELS.items():
        out[f"models/{name}"] = filled.get(name, src)
    for name, src in DATASETS.items():
        out[f"datasets/{name}/trial_00000.json"] = src
    return out


def main() -> None:
    for rel, text in corpus().items():
        p = HERE / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text, encoding="utf-8")


if __name__ == "__main__":
    main()
