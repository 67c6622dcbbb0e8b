"""CR-only and CRLF files: comments end at the line end, positions count lines (issue 8, item 9)."""

from __future__ import annotations

from pathlib import Path

import pytest

from afford.errors import SceneError
from afford.scene.reader import load_scene, loads_scene

WORKSHOP = Path("scenes/workshop.afford").read_text()
KITCHEN = Path("scenes/kitchen.yaml").read_text()
ENDS = {"cr": "\r", "crlf": "\r\n", "lf": "\n"}


@pytest.mark.parametrize("end", ENDS.values(), ids=ENDS.keys())
@pytest.mark.parametrize(("name", "text"), [("w.afford", WORKSHOP), ("k.yaml", KITCHEN)], ids=["dsl", "yaml"])
def test_any_line_end_gives_the_same_scene(name: str, text: str, end: str) -> None:
    plain, _ = loads_scene(text, name)
    other, _ = loads_scene(text.replace("\n", end), name)
    assert other == plain


@pytest.mark.parametrize("end", ENDS.values(), ids=ENDS.keys())
def test_an_error_after_comments_points_at_its_line_and_column(end: str) -> None:
    lines = WORKSHOP.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("object key"))
    lines[at] = lines[at].replace("object key", "object 9key")
    with pytest.raises(SceneError) as info:
        loads_scene(end.join(lines) + end, "w.afford")
    span = info.value.diagnostics[0].span
    assert (span.line, span.col) == (at + 1, 8), str(info.value)


@pytest.mark.parametrize("end", ENDS.values(), ids=ENDS.keys())
def test_a_yaml_error_points_at_its_line(end: str) -> None:
    lines = KITCHEN.splitlines()
    at = next(i for i, line in enumerate(lines) if "radius: 0.08" in line)
    lines[at] = lines[at].replace("radius: 0.08", "radius: -1")
    with pytest.raises(SceneError) as info:
        loads_scene(end.join(lines) + end, "k.yaml")
    span = info.value.diagnostics[0].span
    assert span.line == at + 1 and lines[at][span.col - 1:].startswith("-1"), str(info.value)


def test_a_non_utf8_byte_in_a_cr_only_file_is_placed_right(tmp_path: Path) -> None:
    data = b"afford: 1\rscene: k\r# caf\xe9\r"
    (tmp_path / "k.yaml").write_bytes(data)
    with pytest.raises(SceneError, match=r"k.yaml:3:6: not UTF-8"):
        load_scene(tmp_path / "k.yaml")
