"""The experiment's figures (matplotlib, Agg), numbered as the paper's.

fig4_confusion (both models), fig5_graph, fig6_fsm (the viz package's pictures),
fig7_task_time (boxplot), fig8/fig9 distance to the grasp point over time with and without
the fixture (one line per trial, a colour per trial, same axes), conditions (every
condition's task time), noise_sweep (task time against tracking noise).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from afford.spec.supervisor_spec import SupervisorSpec

DPI = 100
NAMES = {"fixture": "with fixture", "no_fixture": "without fixture", "wrong_goal": "wrong goal\nfirst",
         "leave_fixture": "leave funnel,\nfixture", "leave_no_fixture": "leave funnel,\nno fixture",
         "classifier_paper": "fixture by\npaper net", "classifier_default": "fixture by\ndefault model"}


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({"font.size": 9, "svg.hashsalt": "afford"})
    return plt


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=DPI, metadata={"Software": None})
    _plt().close(fig)
    return path


def confusion(models: dict, path: Path) -> Path:
    plt = _plt()
    fig, axes = plt.subplots(1, len(models), figsize=(3.4 * len(models), 3.3))
    for ax, (kind, r) in zip(np.atleast_1d(axes), models.items()):
        labels = r["confusion"]["labels"]
        m = np.array(r["confusion"]["matrix"], float)
        norm = m / np.maximum(m.sum(axis=1, keepdims=True), 1)
        ax.imshow(norm, cmap="Blues", vmin=0, vmax=1)
        for i in range(len(labels)):
            for j in range(len(labels)):
                ax.text(j, i, f"{int(m[i, j])}", ha="center", va="center",
                        color="white" if norm[i, j] > 0.5 else "black")
        ax.set_xticks(range(len(labels)), labels)
        ax.set_yticks(range(len(labels)), labels)
        ax.set_xlabel("predicted")
        ax.set_ylabel("true target")
        ax.set_title(f"{kind}: {100 * r['accuracy']:.1f} % of {r['segments']} segments")
    return _save(fig, path)


def task_time(results: dict, path: Path, limit: float) -> Path:
    plt = _plt()
    fig, ax = plt.subplots(figsize=(4.2, 3.6))
    data = [[r.time for r in results[k]] for k in ("no_fixture", "fixture")]
    ax.boxplot(data, tick_labels=["without fixture", "with fixture"], widths=0.5)
    for i, v in enumerate(data):
        x = np.full(len(v), i + 1.0) + np.linspace(-0.12, 0.12, len(v))
        ax.plot(x, v, ".", color="0.4", ms=3)
    ax.axhline(limit, color="0.7", ls=":", lw=1)
    ax.set_ylabel("task time [s]")
    ax.set_title(f"picking the lid, {len(data[0])} paired trials")
    ax.grid(axis="y", alpha=0.3)
    return _save(fig, path)


STATE_MARKS = {"ACTION": ("v", "entered ACTION"),
               "FREE_MOTION": ("x", "back to FREE_MOTION (left)"),
               "holding": ("o", "grasped")}


def _state_mark(state: str) -> str:
    if state.startswith("ACTION"):
        return "ACTION"
    if state == "FREE_MOTION":
        return "FREE_MOTION"
    return "holding"


def distance(results: list, path: Path, title: str, tmax: float) -> Path:
    """Each trial's distance trace, their median and interquartile band over the trials still
    running, and a mark where each trial entered a state (the initial one left out)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.2, 3.4))
    cmap = plt.get_cmap("tab20")
    grid = np.linspace(0.0, tmax, 200)
    traces = np.full((len(results), len(grid)), np.nan)
    used: set[str] = set()
    for i, r in enumerate(results):
        colour = cmap(i % 20)
        ax.plot(r.t, 100 * r.dist, lw=0.7, color=colour, alpha=0.55)
        if len(r.t):
            live = grid <= r.t[-1]
            traces[i, live] = np.interp(grid[live], r.t, r.dist)
        for t_in, state in list(r.entered)[1:]:
            if len(r.t) and t_in <= r.t[-1]:
                mark = _state_mark(str(state))
                used.add(mark)
                ax.plot(t_in, 100 * np.interp(t_in, r.t, r.dist), STATE_MARKS[mark][0], ms=3.5,
                        mfc="none", color=colour)
    running = np.sum(~np.isnan(traces), axis=0) >= max(1, len(results) // 2)
    if np.any(running):
        with np.errstate(all="ignore"):
            q25, q50, q75 = np.nanpercentile(traces[:, running], [25, 50, 75], axis=0)
        ax.fill_between(grid[running], 100 * q25, 100 * q75, color="0.3", alpha=0.18, lw=0,
                        label="interquartile band")
        ax.plot(grid[running], 100 * q50, color="k", lw=1.8, label="median")
    for mark in sorted(used):
        ax.plot([], [], STATE_MARKS[mark][0], mfc="none", color="0.3", label=STATE_MARKS[mark][1])
    ax.set_xlim(0, tmax)
    ax.set_ylim(0, None)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("|end effector − grasp point| [cm]")
    ax.set_title(title)
    ax.legend(fontsize=6, loc="upper right")
    ax.grid(alpha=0.3)
    return _save(fig, path)


def conditions(results: dict, path: Path, limit: float) -> Path:
    plt = _plt()
    keys = [k for k in NAMES if k in results]
    fig, ax = plt.subplots(figsize=(7.6, 3.8))
    ax.boxplot([[r.time for r in results[k]] for k in keys], tick_labels=[NAMES[k] for k in keys], widths=0.5)
    ax.axhline(limit, color="0.7", ls=":", lw=1)
    ax.set_ylabel("task time [s]")
    ax.tick_params(axis="x", labelsize=7)
    ax.grid(axis="y", alpha=0.3)
    ax.set_title("every condition (the time limit counts for a failure)")
    return _save(fig, path)


def noise_sweep(rows: list, path: Path) -> Path:
    plt = _plt()
    fig, ax = plt.subplots(figsize=(4.6, 3.4))
    s = [1000 * r["sigma_m"] for r in rows]
    for k, style in (("no_fixture", "o-"), ("fixture", "s-")):
        line, = ax.plot(s, [r[k]["mean_time_s"] for r in rows], style, label=NAMES[k] + " (mean)")
        ax.plot(s, [r[k]["median_time_s"] for r in rows], style, alpha=0.4, color=line.get_color(),
                label=NAMES[k] + " (median)")
    ax.set_xlabel("tracking noise σ per axis [mm]")
    ax.set_title("task time against the tracking noise")
    ax.set_ylabel("task time [s]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def pictures(scene_path: Path, spec: SupervisorSpec, out: Path) -> list[Path]:
    """Fig. 5 (the relations graph) and Fig. 6 (its state machine) from the viz package."""
    from afford import build_graph, load_scene
    from afford.viz import export_fsm, export_graph

    g = out / "fig5_graph.png"
    g.write_bytes(export_graph(build_graph(load_scene(scene_path)), "png"))
    f = out / "fig6_fsm.png"
    f.write_bytes(export_fsm(spec.to_dict(), "png"))
    return [g, f]
