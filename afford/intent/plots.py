"""Figures of evaluation results (matplotlib, Agg): accuracy against time, confusion matrix."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def accuracy_curve(results: Sequence[dict], out: str | Path, title: str | None = None) -> None:
    """Accuracy against time since onset, one line (with its 95 % Wilson band) per result."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.0, 3.8), dpi=100)
    for r in results:
        c = r["curve"]
        label = r.get("label") or f"{r['model']} ({Path(str(r.get('model_file', ''))).stem})"
        line, = ax.plot(c["t"], c["accuracy"], label=label, lw=1.8)
        lo = [v[0] for v in c["ci"]]
        hi = [v[1] for v in c["ci"]]
        ax.fill_between(c["t"], lo, hi, color=line.get_color(), alpha=0.15, lw=0)
    n = results[0]["trials"] if results else 0
    k = max((len(r["confusion"]["labels"]) for r in results), default=0)
    ax.axhline(1.0 / max(k, 1), color="0.6", ls=":", lw=1)
    ax.set_xlabel("time since detected onset [s]")
    ax.set_ylabel("accuracy")
    ax.set_ylim(0, 1.02)
    ax.set_xlim(0, 1.5)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title(title or f"intention accuracy ({n} trials, 95 % Wilson bands)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def confusion(result: dict, out: str | Path) -> None:
    """The confusion matrix, row-normalised colours, counts written in the cells."""
    import numpy as np

    plt = _plt()
    labels = result["confusion"]["labels"]
    m = np.array(result["confusion"]["matrix"], float)
    norm = m / np.maximum(m.sum(axis=1, keepdims=True), 1)
    size = 2.5 + 0.45 * len(labels)
    fig, ax = plt.subplots(figsize=(size, size), dpi=100)
    ax.imshow(norm, cmap="Blues", vmin=0, vmax=1)
    ax.set_xticks(range(len(labels)), labels, rotation=45, ha="right", fontsize=8)
    ax.set_yticks(range(len(labels)), labels, fontsize=8)
    if len(labels) <= 15:
        for i in range(len(labels)):
            for j in range(len(labels)):
                ax.text(j, i, f"{int(m[i, j])}", ha="center", va="center", fontsize=7,
                        color="white" if norm[i, j] > 0.5 else "black")
    ax.set_xlabel("predicted")
    ax.set_ylabel("true target")
    ax.set_title(f"{result['model']}: confusion", fontsize=10)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
