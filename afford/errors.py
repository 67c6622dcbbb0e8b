"""The project's exception types: bad input carries file, line and column."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple


class Span(NamedTuple):
    """A 1-based position in a source file (a tuple: cheap to make by the ten thousand)."""

    file: str
    line: int
    col: int

    def __str__(self) -> str:
        from afford.untrusted.shown_name import shown  # (afford.untrusted imports this module)

        return f"{shown(self.file)}:{self.line}:{self.col}"


class AffordError(Exception):
    """Root of every error afford raises on purpose."""


class InputError(AffordError):
    """Bad input from the user: the CLI exits 2."""


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """One problem (or warning) at a place in a file."""

    span: Span | None
    message: str
    severity: str = "error"

    def __str__(self) -> str:
        where = f"{self.span}: " if self.span else ""
        tag = "warning: " if self.severity == "warning" else ""
        return f"{where}{tag}{self.message}"


class SceneError(InputError):
    """A scene file that breaks the format: one diagnostic per problem, all at once."""

    def __init__(self, diagnostics: list[Diagnostic]):
        self.diagnostics = tuple(diagnostics)
        super().__init__("\n".join(str(d) for d in self.diagnostics))

    @property
    def span(self) -> Span | None:
        return self.diagnostics[0].span if self.diagnostics else None


class DataError(InputError):
    """A bad data file (operator CSV, dataset, model): a one-line message with its place."""

    def __init__(self, message: str, file: str | None = None, line: int | None = None, col: int | None = None):
        from afford.untrusted.shown_name import shown  # (afford.untrusted imports this module)

        self.file, self.line, self.col, self.message = file, line, col, message
        where = ""
        if file is not None:
            file = shown(file)  # a name with ESC, CR or newline cannot rewrite the terminal
            where = f"{file}:{line}:{col or 1}: " if line is not None else f"{file}: "
        super().__init__(where + message)


class CheckFailed(AffordError):
    """`afford compile --check`: the folder is not what compiling would give."""


class IKError(AffordError):
    """The inverse kinematics could not produce a safe command."""
