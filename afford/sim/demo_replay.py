"""The kitchen demo: the bundled operator recording replayed end to end (for `make demo`).

`python -m afford.sim.demo_replay [LOG]` prints the summary (states entered with their times,
tracking error, limit violations) and where the log is.
"""

from __future__ import annotations

import sys
from pathlib import Path

from afford.data import bundled_recording, bundled_scene
from afford.sim.operator_csv import read_operator
from afford.sim.replay import SimResult, simulate

SCENE = bundled_scene()
OPERATOR = bundled_recording("kitchen_operator.csv")
LOG = Path("generated") / "kitchen" / "demo_log.csv"


def run_demo(log: str | Path = LOG, fixtures: bool = True) -> SimResult:
    """Replay the bundled kitchen recording; the log goes to `log`."""
    return simulate(SCENE, read_operator(OPERATOR), log=log, fixtures=fixtures, progress=True)


def main(argv: list[str] | None = None) -> None:
    args = sys.argv[1:] if argv is None else argv
    print(run_demo(args[0] if args else LOG).summary())


if __name__ == "__main__":
    main()
