"""Progress bars on stderr (click's), drawn only when asked for and stderr is a terminal."""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING

import click

if TYPE_CHECKING:
    from click._termui_impl import ProgressBar


def progress_bar(total: int, label: str, enabled: bool = True) -> ProgressBar[int]:
    """A bar of `total` steps: `update(n)` after work, `label = ...` for a new stage,
    `render_finish()` at the end. Hidden (it prints nothing) unless `enabled` and stderr is
    a terminal, so that logs and pipes get no carriage returns."""
    shown = enabled and sys.stderr.isatty()
    return click.progressbar(length=max(1, int(total)), label=label, file=sys.stderr, hidden=not shown,
                             show_percent=True, show_eta=True, update_min_steps=max(1, int(total) // 200))
