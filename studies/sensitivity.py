"""The sensitivity table of docs/experiment.md: the main comparison under changed assumptions.

`python -m studies.sensitivity [TRIALS] [SEED]` prints it as Markdown (about a
minute for 30 trials). Each variant changes one assumed number of params.py; the operator's
draws stay the same (common random numbers), so the rows differ only by that number.
"""

from __future__ import annotations

import sys
from dataclasses import replace

import numpy as np

from afford.data import bundled_scene
from afford.sim.experiment import protocol
from afford.sim.experiment.params import ExperimentParams
from afford.spec.supervisor_spec import SupervisorSpec


def variants(base: ExperimentParams = ExperimentParams()) -> dict[str, ExperimentParams]:
    return {
        "as in params.py": base,
        "look window 0.3 s": replace(base, loop=replace(base.loop, window=0.3)),
        "criterion 1.0 × tolerance": replace(base, loop=replace(base.loop, criterion=1.0)),
        "tolerances 20 mm": replace(base, task=replace(base.task, lateral_tol=0.02, height_tol=0.02)),
        "no outliers, no dropouts": replace(base, operator=replace(base.operator, outlier_rate=0.0,
                                                                   dropout_rate=0.0)),
    }


def table(spec: SupervisorSpec, trials: int = 30, seed: int = 0) -> list[str]:
    rows = ["| variant | with (mean / median) | without (mean / median) | ratio of means | success without |",
            "|---|---|---|---|---|"]
    for name, p in variants().items():
        r = protocol.run_conditions(spec, protocol.MAIN, trials, seed, p)
        f = np.array([x.time for x in r["fixture"]])
        n = np.array([x.time for x in r["no_fixture"]])
        ok = np.mean([x.success for x in r["no_fixture"]])
        rows.append(f"| {name} | {f.mean():.2f} / {np.median(f):.2f} s | {n.mean():.2f} / "
                    f"{np.median(n):.2f} s | {n.mean() / f.mean():.2f} | {100 * ok:.0f} % |")
    return rows


def main(argv: list[str] | None = None) -> None:
    from afford import build_graph, compile_supervisor, load_scene

    args = sys.argv[1:] if argv is None else argv
    trials = int(args[0]) if args else 30
    seed = int(args[1]) if len(args) > 1 else 0
    scene = load_scene(bundled_scene())
    print("\n".join(table(compile_supervisor(build_graph(scene), scene), trials, seed)))


if __name__ == "__main__":
    main()
