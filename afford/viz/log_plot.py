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


# each kind a family of colours, each state of it a shade (a kitchen has one state a kind)
KIND_MAP = {"free_motion": "Greys", "action": "Blues", "holding": "Greens", "interaction": "Oranges"}
OTHER_MAP = "tab20"


def state_colours(track: LogTrack, world: Any | None) -> dict[str, str]:
    """A colour per state: with the scene, shades of its kind's colour family (FREE_MOTION
    grey, ACTION blue, FREE_MOTION(X) green, INTERACTION orange); without it, a palette."""
    from matplotlib import colormaps
    from matplotlib.colors import to_hex

    states = track.states()
    if world is None:
        return {s: to_hex(colormaps[OTHER_MAP](i % 20)) for i, s in enumerate(states)}
    by_kind: dict[str, list[str]] = {}
    for s in states:
        info = world.spec.by_name.get(s)
        by_kind.setdefault(info.kind if info is not None else "", []).append(s)
    out = {}
    for kind, members in by_kind.items():
        cmap = colormaps[KIND_MAP.get(kind, "Purples")]
        lo, hi = (0.15, 0.3) if kind == "free_motion" else (0.3, 0.75)
        for j, s in enumerate(members):
            out[s] = to_hex(cmap(lo + (hi - lo) * (j / max(1, len(members) - 1))))
    return {s: out[s] for s in states}


def label_rows(runs: list[tuple[float, float, str]], char_width: float, rows: int = 2) -> list[int | None]:
    """For each run (start, end, name) the row its name goes in, or None: a name is centred
    on its run, may not reach past the neighbouring runs' middles, and never overlaps
    another in its row; names that fit nowhere are left to the legend."""
    ends = [-np.inf] * rows
    out: list[int | None] = []
    for k, (a, b, name) in enumerate(runs):
        mid, half = (a + b) / 2, 0.5 * char_width * (len(name) + 1)
        left_limit = (runs[k - 1][0] + runs[k - 1][1]) / 2 if k else -np.inf
        right_limit = (runs[k + 1][0] + runs[k + 1][1]) / 2 if k + 1 < len(runs) else np.inf
        row = None
        if mid - half >= left_limit and mid + half <= right_limit:
            row = next((r for r in range(rows) if ends[r] <= mid - half), None)
        if row is not None:
            ends[row] = mid + half
        out.append(row)
    return out


def plot_log(track: LogTrack, world: Any | None = None, fmt: str = "png",
             title: str | None = None) -> bytes:
    """The figure as PNG or SVG bytes."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    t = track.t
    runs = state_runs(track.state)
    colours = state_colours(track, world)
    dist = fixture_distance(track, world) if world is not None else None
    n = 4 + (dist is not None)
    fig = Figure(figsize=(12, 1.6 * n + 1.6), dpi=110, layout="constrained")
    axes = fig.subplots(n + 1, 1, sharex=True,
                        gridspec_kw={"height_ratios": [0.7] + [1.0] * n})
    band, rest = axes[0], list(axes[1:])

    spans = []
    for a, b, s in runs:
        t1 = t[b] if b < len(t) else t[-1] + (t[-1] - t[-2] if len(t) > 1 else 0.01)
        spans.append((float(t[a]), float(t1), s))
        for ax in axes:
            ax.axvspan(t[a], t1, color=colours[s], alpha=1.0 if ax is band else 0.3, lw=0)
    # a character of the band's 7-point text in seconds: the axes are about 9 of the 12 inches wide
    width_s = float(t[-1] - t[0] + 1e-9) if len(t) else 1.0
    char_s = width_s * (7 * 0.6 / 72) / 9.0
    for (start, end, s), row in zip(spans, label_rows(spans, char_s)):
        if row is not None:
            band.text((start + end) / 2, 0.72 - 0.44 * row, s, ha="center", va="center", fontsize=7,
                      transform=band.get_xaxis_transform(), clip_on=True)
    band.set_yticks([])
    band.set_ylabel("state", rotation=0, ha="right", va="center")
    outside = {"loc": "upper left", "bbox_to_anchor": (1.01, 1.0), "borderaxespad": 0.0, "fontsize": 7,
               "frameon": False}
    band.legend(handles=[Patch(color=c, label=s) for s, c in colours.items()],
                **{**outside, "bbox_to_anchor": (1.01, 1.3)})
    i = 0
    if dist is not None:
        ax = rest[i]
        ax.plot(t, dist * 1e3, color="k", lw=1.2)
        ax.set_ylabel("|ee − fixture point|\n[mm]")
        i += 1
    ax = rest[i]
    targets = sorted({k for p in track.probs for k in p})
    if targets:
        for j, name in enumerate(targets):
            ax.plot(t, [p.get(name, np.nan) for p in track.probs], lw=1.2, label=f"P({name})", color=f"C{j}")
        ax.set_ylim(-0.02, 1.02)
        ax.set_ylabel("P(intention)")
    intended = [k for k, s in enumerate(track.intent) if s]
    names = sorted({track.intent[k] for k in intended})
    colour = {name: f"C{j}" for j, name in enumerate(targets)}
    for j, name in enumerate(names):
        ks = [k for k in intended if track.intent[k] == name]
        ax.plot(t[ks], np.full(len(ks), 1.0 if targets else j), "|", ms=6,
                label=f"intended: {name}", color=colour.get(name, f"C{j + len(targets)}"))
    if not targets:
        ax.set_yticks(range(len(names)), names)
        ax.set_ylabel("intention")
    if targets or names:
        ax.legend(**outside)
    i += 1
    for axis in range(3):
        ax = rest[i + axis]
        for key, label, style in POINTS:
            ax.plot(t, getattr(track, key)[:, axis], style, lw=1.1, label=label,
                    color={"ref": "C0", "cref": "C3", "ee": "k"}[key])
        ax.set_ylabel(f"{'xyz'[axis]} [m]")
        if axis == 0:
            ax.legend(**outside)
    rest[-1].set_xlabel("time [s]")
    fig.suptitle(title or f"simulate log {track.source}", fontsize=10)
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, metadata={"Software": None} if fmt == "png" else {"Date": None})
    return buf.getvalue()
