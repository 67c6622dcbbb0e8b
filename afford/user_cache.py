"""The user's cache folder for afford: files that can be made again, kept to save time."""

from __future__ import annotations

import os
from pathlib import Path


def user_cache(*parts: str) -> Path:
    """`$XDG_CACHE_HOME/afford/...` (`~/.cache/afford/...` without it); not created here."""
    root = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return root.joinpath("afford", *parts)
