"""`afford bench`."""

from __future__ import annotations

import json
import sys

import click


@click.command("bench")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object (INTERFACES.md 'Benchmark') on stdout.")
@click.option("--quick", is_flag=True, help="Fewer repetitions and targets: a rough figure in seconds.")
@click.option("--only", multiple=True, help="Run only these sections (repeatable): compile, runtime, ik, intent, live, viewer, physics.")
@click.option("--live-seconds", type=click.FloatRange(1.0, 3600.0), default=None, metavar="S",
              help="Seconds of live loop with sim and with rosbridge (default 30; the viewer runs half as long, "
                   "each UDP flood a third): 100 gives the 10 000 ticks the deadline-miss target is counted over.")
@click.option("--robot", "robots", multiple=True, metavar="NAME",
              help="The ik section runs TRAC-IK's protocol (random reachable poses, full pose to 1e-5 m and rad, "
                   "5 ms, seeded from mid range) on this known arm instead (repeatable).")
@click.option("--targets", type=click.IntRange(1, 1_000_000), default=None, metavar="N",
              help="Poses per arm for --robot (default 10000; 200 with --quick).")
def bench_command(as_json: bool, quick: bool, only: tuple[str, ...], live_seconds: float | None,
                  robots: tuple[str, ...], targets: int | None) -> None:
    """Measure compile time, the control tick and its stages, the IK step and solve, intention, physics.

    Times are wall-clock on this machine: run it on a quiet machine. Targets (the project's brief):
    tick p50 <= 100 µs and p99 <= 1 ms; IK step <= 0.2x a pink step; 1000 objects compile
    in < 2 s; full-pose random-target IK success >= 99.8 % at <= 0.5 ms mean; the kitchen's physics
    world built in < 1 s and run >= 10x faster than real time at 500 Hz.
    """
    from afford.bench import SECTIONS, rows, run_all

    unknown = [name for name in only if name not in SECTIONS]
    if unknown:
        raise click.BadParameter(f"unknown section {unknown[0]!r}; sections: {', '.join(SECTIONS)}", param_hint="--only")
    from afford.robots import known_robots

    bad = [name for name in robots if name not in known_robots()]
    if bad:
        raise click.BadParameter(f"unknown robot {bad[0]!r}; known robots: {', '.join(known_robots())}", param_hint="--robot")
    if targets is not None and not robots:
        raise click.BadParameter("--targets sets the poses of --robot's protocol: give --robot NAME too", param_hint="--targets")
    report = (lambda msg: click.echo(msg, err=True)) if sys.stderr.isatty() else None
    result = run_all(quick=quick, only=only, report=report, live_seconds=live_seconds, ik_robots=robots,
                     ik_targets=targets)
    if as_json:
        click.echo(json.dumps(result, indent=2, sort_keys=True, default=float))
        return
    table = rows(result, only)
    width = max((len(label) for label, _ in table), default=10)
    for label, value in table:
        click.echo(f"{label:<{width}}  {value}")
