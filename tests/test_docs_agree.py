"""Every figure that README.md and the docs both quote is the same figure in each.

Figures come from one command (`afford bench`, `afford experiment`); the text that quotes
them is written by hand, so this test reads each place and fails when two of them disagree.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

# figure -> the places that quote it: (file, pattern whose groups are the figure)
PLACES = {
    "tick p50/p99, geometric": [
        ("README.md", r"\| control tick \(tracking, intention, FSM, fixture, IK\) \| p50 (\d+) µs, p99 (\d+) µs"),
        ("docs/runtime.md", r"\| tick, geometric intention \(the default\) \| (\d+) µs \| (\d+) µs \|"),
    ],
    "tick p50/p99, classifier": [
        ("README.md", r"\| the same tick with the intention classifier \| p50 (\d+) µs, p99 (\d+) µs"),
        ("docs/runtime.md", r"\| tick, shipped classifier as the source \| (\d+) µs \| (\d+) µs \|"),
        ("docs/intent.md", r"The whole tick with the classifier is then (\d+) µs\s+p50, (\d+) µs p99"),
    ],
    "experiment --quick duration": [
        ("README.md", r"`--quick` (\d+-\d+) s"),
        ("docs/experiment.md", r"no noise sweep, (\d+-\d+) s"),
        ("docs/experiment.md", r"`--quick` (\d+-\d+) s\)"),
    ],
}


@pytest.mark.parametrize("figure", sorted(PLACES))
def test_the_docs_quote_one_figure(figure: str) -> None:
    seen = {}
    for file, pattern in PLACES[figure]:
        m = re.search(pattern, (ROOT / file).read_text(encoding="utf-8"))
        assert m is not None, f"{file}: no longer quotes {figure!r} in the expected words ({pattern})"
        seen[file] = m.groups()
    assert len(set(seen.values())) == 1, f"{figure}: the docs disagree: {seen}"
