"""`afford demo`: the main job on the paper's kitchen, end to end (what `make demo` runs)."""

from __future__ import annotations

from pathlib import Path

import click

from afford.demo import OUT


@click.command("demo")
@click.option("-o", "--out", "out", default=OUT, show_default=True, metavar="DIR",
              type=click.Path(file_okay=False, path_type=Path), help="Folder for everything the demo writes.")
def demo_command(out: Path) -> None:
    """Compile the paper's kitchen, draw it, replay a recording on it, run the experiment.

    \b
    1. compile the kitchen into DIR/compiled/ (graph, supervisor);
    2. draw its affordance graph and state machine (the paper's Figs. 5 and 6);
    3. replay the bundled operator recording through supervisor, fixtures and IK,
       and plot it (DIR/kitchen_log.png);
    4. the paper's experiment in its quick form (DIR/experiment/).
    \b
    The scene is scenes/kitchen.yaml when the working folder has one (a checkout),
    else the one shipped with afford: it runs from any folder. At the end it prints
    where each result is and the commands that show the replay in 3D and drive the
    simulated arm live. Exit codes: 0 done, 2 bad input (DIR is a file, or
    lies inside the scene's folder), 1 internal fault.
    \b
    Example:
      afford demo -o /tmp/afford-demo
    """
    from afford.demo import run

    run(out)
