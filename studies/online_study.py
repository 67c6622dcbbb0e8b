"""Learning in the session (`afford intent eval --online`) on two kinds of simulated session.

    python -m studies.online_study DIR

Writes two datasets into DIR and scores each prequentially with `afford intent eval
--online` against `mincost` scored as it is: `stop20`, 400 reaches of two operators who stop
20 cm above the object (where there is something to learn), and `plain`, 400 reaches of the
default operator (where `mincost` already reads the reach). The tables are in docs/intent.md
("Labels for free").
"""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace
from pathlib import Path

from afford.intent.dataset import write_dataset
from afford.intent.layouts import simulate_trials
from afford.intent.operator import OPERATORS, with_ranges


def session(folder: Path, approach_height: tuple[float, float], seed: int) -> Path:
    op = with_ranges(OPERATORS["default"], approach_height=approach_height)
    trials = simulate_trials(100, 4, seed=seed, operator=op)
    trials = [replace(t, meta={**t.meta, "operator": f"op{i % 2}", "start": float(i)}) for i, t in enumerate(trials)]
    write_dataset(folder, trials)
    return folder


def main(out: Path) -> None:
    for name, height, seed in (("stop20", (0.2, 0.2), 21), ("plain", (0.0, 0.04), 22)):
        ds = session(out / name, height, seed)
        print(f"== {name}")
        subprocess.run([sys.executable, "-m", "afford", "intent", "eval", "mincost", str(ds), "--online",
                        "--every", "50", "--against", "mincost"], check=True)


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out/online_study"))
