"""A user-given name (file, scene, object) as it may appear on a terminal: control characters
escaped repr-style (\\x1b, \\r, \\n), bytes that are not UTF-8 as \\xNN.

A file named with ESC sequences, printed raw in an error message or a progress line, would
rewrite the user's terminal (colours, the title, a cleared screen, a faked line); a lone
byte that is not UTF-8 (Python keeps it as a surrogate escape) would make printing to a
UTF-8 stdout fail. Every message that prints a name the user or a file gave goes through
`shown`; `terminal_safe` is the last pass over a whole message, keeping its own newlines.
"""

from __future__ import annotations

import os

_ESCAPE_BYTES = range(0xDC80, 0xDD00)  # os.fsdecode's surrogate escapes of bytes 0x80..0xff


def _escaped(ch: str) -> str:
    o = ord(ch)
    if o in _ESCAPE_BYTES:
        return f"\\x{o - 0xDC00:02x}"
    if ch.isprintable() or ch == " ":
        return ch
    return repr(ch)[1:-1]  # '\x1b', '\r', '\n', '\u202e' (a bidirectional override), ...


def shown(name: str | bytes | os.PathLike[str] | os.PathLike[bytes]) -> str:
    """`name` with every control, format or non-UTF-8 character escaped; plain names unchanged."""
    text = os.fsdecode(name) if not isinstance(name, str) else name
    if text.isprintable():
        return text
    return "".join(_escaped(ch) for ch in text)


def terminal_safe(message: str) -> str:
    """A whole message, escaped like `shown` except its line breaks (one diagnostic a line)."""
    if message.isprintable():
        return message
    return "\n".join(shown(line) for line in message.split("\n"))
