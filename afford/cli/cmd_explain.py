"""`afford explain`: why a log's supervisor was waiting at a time T, in words."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import click

from afford.cli.common import intent_source
from afford.untrusted import shown

if TYPE_CHECKING:
    from afford.sim.log_moment import LogMoment


@click.command("explain")
@click.argument("log", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--at", "at", required=True, type=float, metavar="SECONDS",
              help="The time in the log [s] (its `t` column): the last tick at or before it is explained.")
@click.option("--scene", "scene", required=True, type=click.Path(dir_okay=False, path_type=Path),
              help="The scene the log was made with (a scene file or compiled artefacts).")
@click.option("--arm", type=click.Choice(["left", "right"]),
              help="The arm the log drove, if not the scene's (simulate --arm).")
@click.option("--intent", "intent", default="geometric", show_default=True, metavar="SOURCE",
              help="The intention source the log was made with: 'geometric', 'classifier', "
                   "'mincost' or a model file (simulate --intent).")
def explain_command(log: Path, at: float, scene: Path, arm: str | None, intent: str) -> None:
    """Say what the supervisor of LOG was doing at time --at, and what it waited for.

    LOG is a log of `afford simulate` or of a session (`afford run -o`). The log's inputs
    (the operator reference, the gripper, tracking gaps, the objects' states, a physics log's
    measured object poses) are replayed up to --at through a supervisor of --scene; the
    rebuilt state is checked against the log's `state` column, and any difference is said. Then: the state, the end effector
    and the gripper, and each way out of the state with what it waits for (the library's
    `Supervisor.explain()`, docs/runtime.md "Why nothing happens").

    \b
    Exit codes: 0 done, 2 bad input (log, scene, a time outside the log), 1 internal fault.
    \b
    Examples:
      afford simulate scenes/kitchen.yaml --operator scenes/recordings/kitchen_operator.csv -o log.csv
      afford explain log.csv --scene scenes/kitchen.yaml --at 2.5
      afford run scenes/kitchen.yaml --input replay:scenes/recordings/kitchen_operator.csv \\
          --robot sim --dry-run -q -o live.csv
      afford explain live.csv --scene scenes/kitchen.yaml --at 5
    """
    from afford.runtime.load import load_spec
    from afford.sim.log_moment import rebuild, supervisor_for
    from afford.spec.supervisor_spec import parse_spec
    from afford.viewer.log_track import read_log

    track = read_log(log)
    spec = load_spec(scene)
    parse_spec(spec, str(scene))  # every field checked, errors named by the file
    source = intent_source(intent)
    sup = supervisor_for(spec, track, arm=arm, intent=source)
    moment = rebuild(sup, track, at, str(scene), progress=True)
    lines = describe(moment, shown(log))
    if moment.first_difference is not None and intent == "geometric" and any(track.probs):
        lines.insert(2, "  the log has an intention classifier's probabilities: give --intent classifier "
                        "(or the model file it was made with)")
    click.echo("\n".join(lines))


def describe(moment: LogMoment, log: str) -> list[str]:
    """The lines `afford explain` prints for a LogMoment."""
    sup = moment.supervisor
    now = sup.snapshot()
    info = sup.spec.by_name[now.state]
    out = [f"{log} at {moment.t:.2f} s (row {moment.index + 2}): the supervisor is in {now.state} "
           f"({info.kind.replace('_', ' ')}{f' on {info.target}' if info.target else ''})"]
    if moment.first_difference is None:
        out.append(f"  the log's state there is {moment.logged_state} too: the replay agrees with the log")
    else:
        t, ours, theirs = moment.first_difference
        out.append(f"  NOTE: the replay differs from the log: from {t:.2f} s it is in {ours} where the log "
                   f"says {theirs} (at {moment.t:.2f} s the log says {moment.logged_state}); is --scene, "
                   "--arm or --intent not the log's?")
    if moment.ee_gap > 1e-3:
        out.append(f"  NOTE: the rebuilt end effector is {moment.ee_gap * 100:.1f} cm from the logged one")
    x, y, z = now.ee
    out.append(f"  end effector at ({x:.3f}, {y:.3f}, {z:.3f}) m; gripper {'closed' if now.closed else 'open'}; "
               f"intended: {now.intent or 'none'}")
    if sup.object_states:
        out.append("  objects: " + ", ".join(f"{o} {s}" for o, s in sup.object_states.items()))
    waits = sup.explain()
    out.append(f"ways out of {now.state} and what each waits for:" if waits else
               f"no way out of {now.state}: it is a final state")
    out += [f"  {w}" for w in waits]
    return out
