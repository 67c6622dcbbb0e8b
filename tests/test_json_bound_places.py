"""A JSON file past a bound (nesting, NaN, a huge integer, an overflowing number, the size cap)
is refused with FILE:LINE:COL of the offending token: specs, models and datasets, through the CLI."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from cli_in_process import afford

from afford.errors import DataError
from afford.untrusted import MAX_DEPTH, parse_json, read_bounded

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "generated" / "kitchen" / "supervisor.json"
MODEL = ROOT / "afford" / "data" / "intent_default.json"
KITCHEN = ROOT / "scenes" / "kitchen.yaml"
RECORDING = ROOT / "scenes" / "recordings" / "kitchen_operator.csv"



def place(text: str, needle: str) -> str:
    """LINE:COL (1-based) of the first `needle` in `text`."""
    at = text.index(needle)
    return f"{text.count(chr(10), 0, at) + 1}:{at - text.rfind(chr(10), 0, at)}"


# (name, how the spec's text is spoiled, the token the error must point at, words of the message)
SPOILED = [
    ("nan", lambda s: s.replace('"format": 1', '"format": NaN', 1), "NaN", "a non-finite number"),
    ("infinity", lambda s: s.replace('"format": 1', '"format": -Infinity', 1), "-Infinity", "a non-finite number"),
    ("big_integer", lambda s: s.replace('"format": 1', '"format": 1' + "0" * 40, 1), "1" + "0" * 40,
     "an integer of 41 digits"),
    ("overflow", lambda s: s.replace('"format": 1', '"format": 1e999', 1), "1e999", "overflows to infinity"),
    ("deep", lambda s: s.replace('"initial_states": {}', '"initial_states": ' + "[" * 70 + "]" * 70, 1),
     "[" * (70 - MAX_DEPTH + 2), f"nested deeper than {MAX_DEPTH}"),
]


@pytest.mark.parametrize(("name", "spoil", "token", "words"), SPOILED, ids=[s[0] for s in SPOILED])
def test_a_spoiled_spec_is_refused_at_its_token(tmp_path: Path, name: str, spoil, token: str, words: str) -> None:
    text = spoil(SPEC.read_text())
    (tmp_path / "s.json").write_text(text)
    res = afford("simulate", "s.json", "--operator", str(RECORDING), "-o", "log.csv", cwd=tmp_path)
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
    if name == "deep":  # the first bracket past the bound: depth 1 is the spec's own object
        at = text.index("[" * 70) + MAX_DEPTH - 1
        where = f"{text.count(chr(10), 0, at) + 1}:{at - text.rfind(chr(10), 0, at)}"
    else:
        where = place(text, token)
    assert f"s.json:{where}: " in res.stderr and words in res.stderr, (where, res.stderr)


def test_a_model_with_nan_is_refused_at_its_token(tmp_path: Path) -> None:
    data = json.loads(MODEL.read_text())
    text = json.dumps(data, indent=1).replace('"beta0": ', '"beta0": NaN, "was": ', 1)
    (tmp_path / "m.json").write_text(text)
    res = afford("simulate", str(KITCHEN), "--operator", str(RECORDING), "--intent", "m.json", "-o", "log.csv",
                 cwd=tmp_path)
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
    assert f"m.json:{place(text, 'NaN')}: invalid JSON: NaN" in res.stderr, res.stderr


def test_a_dataset_trial_with_a_huge_integer_is_refused_at_its_token(tmp_path: Path) -> None:
    data = tmp_path / "data"
    data.mkdir()
    text = '{\n  "target": "lid",\n  "t": [0, ' + "9" * 31 + '],\n  "x": []\n}\n'
    (data / "t0.json").write_text(text)
    res = afford("intent", "train", str(data), "-o", "m.json", cwd=tmp_path)
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
    assert "t0.json:3:12: invalid JSON: an integer of 31 digits" in res.stderr, res.stderr


def test_the_size_cap_points_at_the_first_byte_past_it(tmp_path: Path) -> None:
    (tmp_path / "f.json").write_text('{"a":\n [1, 2, 3]}')
    with pytest.raises(DataError, match=r"f\.json:2:5: file larger than 10 bytes"):
        read_bounded(tmp_path / "f.json", 10)


def test_a_bracket_inside_a_string_does_not_count() -> None:
    text = '{"s": "[[[[\\"[[[[", "n":\n  [NaN]}'
    with pytest.raises(DataError, match=r"x\.json:2:4: invalid JSON: NaN"):
        parse_json(text, "x.json", max_depth=3)
