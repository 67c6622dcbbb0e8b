"""Hostile and random YAML: only SceneError (with a position) ever comes out."""

from __future__ import annotations

from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from afford.errors import SceneError
from afford.scene.reader import loads_scene

KITCHEN = Path("scenes/kitchen.yaml").read_text()
PROFILE = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
SNIPPETS = ["9" * 5000, "1e400", "-.inf", ".nan", "!!binary aGk=", "!!timestamp 2001-12-14", "~", "[]", "{}",
            "&a [*a]", "*nope", "? [a]\n: b", "'\\x00'", "\t", "{a: 1, a: 2}", "!!set {a}", "0x1F", "0o17",
            "1_000", "190:20:30", "yes", "<<: {}", "\ufeff", "%YAML 1.1\n---", "--- a\n--- b"]


def only_scene_errors(text: str, name: str = "fuzz.yaml") -> None:
    try:
        loads_scene(text, name)
    except SceneError as err:
        assert err.diagnostics
        for d in err.diagnostics:
            if d.span is not None:
                assert d.span.line >= 1 and d.span.col >= 1


@PROFILE
@given(st.text(max_size=300))
def test_random_text(text: str) -> None:
    only_scene_errors(text)


@PROFILE
@given(st.integers(0, len(KITCHEN)), st.integers(0, 40), st.sampled_from(SNIPPETS + [": ", "- ", "\n  ", "]", "{"]))
def test_mutated_kitchen(at: int, cut: int, insert: str) -> None:
    only_scene_errors(KITCHEN[:at] + insert + KITCHEN[at + cut:])


def test_every_hostile_value_in_every_numeric_place() -> None:
    places = ["0.80", "0.10", "0.40", "[0, 0, 1]", "grasp", "pot", "left", "1"]
    for place in places:
        for snippet in SNIPPETS:
            only_scene_errors(KITCHEN.replace(place, snippet, 1))
