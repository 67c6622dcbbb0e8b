"""Lark's syntax exceptions -> one Diagnostic in words people know.

`expected a number or ')', found 'x'`: lark's terminal names (RPAR, NAME, $END) are
mapped to what is written, and the position of a premature end is the end of the file.
"""

from __future__ import annotations

import copy
import difflib
from collections.abc import Collection, Iterable
from typing import Any

import lark

from afford.errors import Diagnostic, Span

# Terminals that are patterns rather than literal text.
_WORDS = {
    "NAME": "a name",
    "NUMBER": "a number",
    "STRING": 'a quoted file name ("pot.stl")',
    "UNIT": "a unit (m, cm, mm, deg or rad)",  # stands for every unit terminal
    "$END": "the end of the file",
}
_UNITS = {"MM", "CM", "METRE", "DEG", "RAD"}
_HINTS = {
    '"': "names and labels are written without quotes",
    "'": "names and labels are written without quotes",
    ":": "write a keyword and its value with a space between, e.g. `arm left`",
    "=": "write a keyword and its value with a space between, e.g. `arm left`",
}
_MAX_SHOWN = 24  # characters of a found token shown in a message


def _show(text: str) -> str:
    """Quote a piece of the input, escaping anything unprintable, and cut it short."""
    cut = text[:_MAX_SHOWN]
    shown = "".join(c if c.isprintable() else f"\\u{ord(c):04x}" for c in cut)
    return f"'{shown}'" + ("..." if len(text) > _MAX_SHOWN else "")


def _literal(name: str) -> str | None:
    """The literal text of a string terminal (`'slot'`, `')'`), or None for a pattern."""
    for term in lark_terminals():
        if term.name == name and term.pattern.type == "str":
            return str(term.pattern.value)
    return None


def lark_terminals() -> Collection[Any]:
    from afford.scene.dsl_parser import parser

    return parser().terminals


def describe_expected(expected: Iterable[str]) -> str:
    """`a number, ',' or ')'`: the words first, then literals in a stable order."""
    words: list[str] = []
    literals: list[str] = []
    names = set(expected)
    if names & _UNITS:
        names = (names - _UNITS) | {"UNIT"}
    for name in names:
        if name in _WORDS:
            words.append(_WORDS[name])
        else:
            text = _literal(name)
            if text is not None:
                literals.append(text)
    # Keywords alphabetically, then punctuation, so messages do not change between runs.
    literals.sort(key=lambda t: (not t[0].isalpha(), t))
    parts = sorted(words, key=list(_WORDS.values()).index) + [f"'{t}'" for t in literals]
    if not parts:
        return "nothing more"
    if len(parts) == 1:
        return parts[0]
    return ", ".join(parts[:-1]) + " or " + parts[-1]


def accepted(exc: lark.exceptions.UnexpectedInput) -> set[str]:
    """The terminals that really can come next.

    LALR merges look-aheads of states with the same core, so the raw `expected` set of an
    error can name terminals that only fit another context (`'arm'` inside an object).
    Feeding each candidate to a copy of the parser state keeps those that it accepts.
    """
    raw = set(getattr(exc, "expected", None) or getattr(exc, "allowed", None) or ())
    state = getattr(exc, "state", None)
    if state is None or not hasattr(state, "parse_conf"):
        return raw
    try:
        conf = copy.copy(state.parse_conf)
        conf.callbacks = {}  # no tree building while probing
        good = set()
        for name in state.parse_conf.parse_table.states[state.position]:
            if not name.isupper():
                continue  # a rule, not a terminal
            probe = state.copy(deepcopy_values=False)
            probe.parse_conf = conf
            try:
                probe.feed_token(lark.Token(name, ""), name == "$END")
            except lark.exceptions.UnexpectedToken:
                continue
            good.add(name)
        return good or raw
    except Exception:  # probing is best effort: the raw set is still a fair message
        return raw


def _did_you_mean(word: str, names: Iterable[str]) -> str:
    """`; did you mean 'center'?` when a misspelt keyword is close to one that fits."""
    keywords = [t for t in (_literal(n) for n in names) if t and t.isalpha()]
    close = difflib.get_close_matches(word, keywords, n=1, cutoff=0.75) if word.isalpha() else []
    return f"; did you mean '{close[0]}'?" if close else ""


def _end_of(text: str) -> tuple[int, int]:
    line = text.count("\n") + 1
    return line, len(text) - (text.rfind("\n") + 1) + 1


def syntax_error(exc: lark.exceptions.UnexpectedInput, text: str, filename: str) -> Diagnostic:
    """One diagnostic for a lark syntax error, placed where the problem is written."""
    if isinstance(exc, lark.exceptions.UnexpectedToken):
        tok = exc.token
        expected = describe_expected(accepted(exc))
        if tok.type == "$END":
            # Just after the last token, where the missing text belongs.
            line, col = getattr(tok, "end_line", None), getattr(tok, "end_column", None)
            if not line or not col:
                line, col = _end_of(text)
            return Diagnostic(Span(filename, line, col), f"expected {expected}, found the end of the file")
        if tok.type == "STRING":  # quotes only belong to a shape's file name
            hint = _HINTS['"']
            return Diagnostic(Span(filename, exc.line, exc.column),
                              f"unexpected character '\"', expected {expected} ({hint})")
        message = f"expected {expected}, found {_show(str(tok))}{_did_you_mean(str(tok), accepted(exc))}"
        return Diagnostic(Span(filename, exc.line, exc.column), message)
    if isinstance(exc, lark.exceptions.UnexpectedCharacters):
        pos = exc.pos_in_stream
        char = text[pos] if pos is not None and 0 <= pos < len(text) else exc.char
        allowed = {a for a in accepted(exc) if not a.startswith("__") and a != "COMMENT"}
        message = f"unexpected character {_show(char)}"
        if allowed:
            message += f", expected {describe_expected(allowed)}"
        char_hint = _HINTS.get(char)
        if char_hint:
            message += f" ({char_hint})"
        return Diagnostic(Span(filename, exc.line, exc.column), message)
    line, col = _end_of(text)
    expected = describe_expected(accepted(exc))
    return Diagnostic(Span(filename, line, col), f"expected {expected}, found the end of the file")
