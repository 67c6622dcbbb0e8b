"""The viewer's tests drive Chromium with afford's own DevTools client."""

from afford.viewer.chromium import Browser, find_chromium

__all__ = ["Browser", "find_chromium"]
