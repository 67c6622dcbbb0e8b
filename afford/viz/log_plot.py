"""A simulate log as one figure: state bands over time, distance to the active fixture's
point, intention probabilities, and the x-y-z trajectories of reference, constrained
reference and end effector (`afford plot LOG.csv -o FILE.png`).

The distance is |ee − goal| of the state's fixture as the replay placed it (a held object
moves with the gripper and stays where released, afford.viewer.world); without the scene,
the plot leaves that panel out.
"""

from __future__ import annotations

import io
from typing import Any

import numpy as np

from afford.viewer.log_track import LogTrack

KIND_COLOUR = {"free_motion": "#d9d9d9", "action": "#9ecae1", "holding": "#a1d99b",
               "interaction": "#fc9272"}
PALETTE = ("#9ecae1", "#a1d99b", "#fc9272", "#fdd0a2", "#bcbddc", "#c7e9c0", "#fdae6b")
POINTS = (("ref", "operator reference", ":"), ("cref", "constrained reference", "--"),
          ("ee", "end effector", "-"))


def state_runs(states: tuple[str, ...] | list[str]) -> list[tuple[int, int, str]]:
    """Runs of one state: (first index, last index + 1, state)."""
    runs, start = [], 0
    for k in range(1, len(states) + 1):
        if k == len(states) or states[k] != states[start]:
            runs.append((start, k, states[start]))
            start = k
    return runs


def fixture_distance(track: LogTrack, world: Any) -> np.ndarray:
    """|ee − the active fixture's point| per tick [m]; NaN where the state has no fixture."""
    out = np.full(len(track), np.nan)
    for k, f in enumerate(world.frames(track)):
        c = world.active_fixture(f) if f.state in world.spec.by_name else None
        if c is not None:
            out[k] = float(np.linalg.norm(f.ee - c.goal))
    return out


def _colours(track: LogTrack, world: Any | None) -> dict[str, str]:
    if world is not None:
        return {s: KIND_COLOUR.get(world.spec.by_name[s].kind, "#eeeeee")
                if s in world.spec.by_name else "#eeeeee" for s in track.states()}
    return {s: PALETTE[i % len(PALETTE)] for i, s in enumerate(track.states())}


def plot_log(track: LogTrack, world: Any | None = None, fmt: str = "png",
             title: str | None = None) -> bytes:
    """The figure as PNG or SVG bytes."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    t = track.t
    runs = state_runs(track.state)
    colours = _colours(track, world)
    dist = fixture_distance(track, world) if world is not None else None
    n = 4 + (dist is not None)
    fig = Figure(figsize=(10, 1.6 * n + 1.4), dpi=110)
    axes = fig.subplots(n + 1, 1, sharex=True,
                        gridspec_kw={"height_ratios": [0.5] + [1.0] * n})
    band, rest = axes[0], list(axes[1:])

    for a, b, s in runs:
        t1 = t[b] if b < len(t) else t[-1] + (t[-1] - t[-2] if len(t) > 1 else 0.01)
        for ax in axes:
            ax.axvspan(t[a], t1, color=colours[s], alpha=0.9 if ax is band else 0.25, lw=0)
        if t1 - t[a] > 0.06 * (t[-1] - t[0] + 1e-9):
            band.text((t[a] + t1) / 2, 0.5, s, ha="center", va="center", fontsize=7,
                      transform=band.get_xaxis_transform(), clip_on=True)
    band.set_yticks([])
    band.set_ylabel("state", rotation=0, ha="right", va="center")
    band.legend(handles=[Patch(color=c, label=s) for s, c in colours.items()], fontsize=7,
                ncol=min(4, len(colours)), loc="lower left", bbox_to_anchor=(0, 1.02),
                frameon=False)
    i = 0
    if dist is not None:
        ax = rest[i]
        ax.plot(t, dist * 1e3, color="k", lw=1.2)
        ax.set_ylabel("|ee − fixture point|\n[mm]")
        i += 1
    ax = rest[i]
    targets = sorted({k for p in track.probs for k in p})
    if targets:
        for name in targets:
            ax.plot(t, [p.get(name, np.nan) for p in track.probs], lw=1.2, label=name)
        ax.set_ylim(-0.02, 1.02)
        ax.set_ylabel("P(intention)")
    intended = [k for k, s in enumerate(track.intent) if s]
    names = sorted({track.intent[k] for k in intended})
    for j, name in enumerate(names):
        ks = [k for k in intended if track.intent[k] == name]
        ax.plot(t[ks], np.full(len(ks), 1.0 if targets else j), "|", ms=6,
                label=f"intended: {name}", color=f"C{j + len(targets)}")
    if not targets:
        ax.set_yticks(range(len(names)), names)
        ax.set_ylabel("intention")
    if targets or names:
        ax.legend(fontsize=7, loc="upper right", ncol=2)
    i += 1
    for axis in range(3):
        ax = rest[i + axis]
        for key, label, style in POINTS:
            ax.plot(t, getattr(track, key)[:, axis], style, lw=1.1, label=label,
                    color={"ref": "C0", "cref": "C3", "ee": "k"}[key])
        ax.set_ylabel(f"{'xyz'[axis]} [m]")
        if axis == 0:
            ax.legend(fontsize=7, ncol=3, loc="upper right")
    rest[-1].set_xlabel("time [s]")
    fig.suptitle(title or f"simulate log {track.source}", fontsize=10)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, metadata={"Software": None} if fmt == "png" else {"Date": None})
    return buf.getvalue()
