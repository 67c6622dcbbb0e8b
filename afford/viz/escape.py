"""Quoting names for the text formats (and so for pictures): names are data, never syntax.

Every id and label that reaches a DOT or Mermaid file goes through one of these functions,
so that a name holding quotes, backslashes, braces or newlines cannot end a string early
or start a statement.
"""

from __future__ import annotations

import unicodedata

# Characters Mermaid shows as they are; everything else becomes an entity code `#NNN;`.
_MERMAID_SAFE = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 _.,()=-×/")


def _is_control(ch: str) -> bool:
    return unicodedata.category(ch) in ("Cc", "Cf", "Zl", "Zp")


def dot_quote(text: str) -> str:
    """A DOT quoted string (with its quotes) that Graphviz reads back as `text`.

    Backslashes are doubled (so a trailing one cannot escape the closing quote), quotes are
    escaped, line breaks become `\\n` (a line break in a label), and other control
    characters are written as visible `\\xNN` / `\\uNNNN` text.
    """
    out = []
    text = text.replace("\r\n", "\n").replace("\r", "\n")
    for ch in text:
        if ch == "\\":
            out.append("\\\\")
        elif ch == '"':
            out.append('\\"')
        elif ch == "\n":
            out.append("\\n")
        elif _is_control(ch):
            out.append("\\\\" + _hex(ch))
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def mermaid_text(text: str) -> str:
    """Mermaid label text: every character outside a small safe set as `#NNN;` (decimal)."""
    return "".join(ch if ch in _MERMAID_SAFE else f"#{ord(ch)};" for ch in text)


def _hex(ch: str) -> str:
    code = ord(ch)
    return f"x{code:02x}" if code < 0x100 else f"u{code:04x}"
