"""`SCHEME://HOST:PORT` in an option (`--input udp://…`, `--robot rosbridge://…`) -> (host, port)."""

from __future__ import annotations

from urllib.parse import urlsplit

from afford.errors import InputError


def parse_endpoint(spec: str, scheme: str, option: str, example: str) -> tuple[str, int]:
    """(host, port) of ``scheme://HOST:PORT``; InputError naming what would be right."""
    try:
        u = urlsplit(spec)
        host, port = u.hostname, u.port
    except ValueError:
        host, port = None, None
    if u.scheme != scheme or not host or port is None or u.path not in ("", "/"):
        raise InputError(f"{option} {spec!r}: expected {scheme}://HOST:PORT, e.g. {scheme}://{example}")
    return host, port
