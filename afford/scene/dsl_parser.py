"""The textual scene DSL (`*.afford`): text -> the front ends' spanned tree.

The DSL builds no scene model: it produces the same `afford.scene.spanned_tree.Node` tree that the YAML
reader produces for the equivalent YAML file, and `afford.scene.validate` turns either into the
model, so both syntaxes get the same checks and the same messages. The grammar is
`grammar/afford.lark`, shipped as the package `afford.grammar`.

>>> tree = parse_tree("afford 1 scene s robot r { actions grasp }", "s.afford")
>>> [k.value for k, _ in tree.value]
['afford', 'scene', 'robot', 'objects']
"""

from __future__ import annotations

import functools
from collections.abc import Iterator
from pathlib import Path

import lark

from afford.errors import Diagnostic, SceneError, Span
from afford.scene.dsl_errors import syntax_error
from afford.scene.dsl_tree import to_node
from afford.scene.limits import MAX_FILE_BYTES
from afford.scene.spanned_tree import Node
from afford.user_cache import user_cache

GRAMMAR_FILE = "afford.lark"


def grammar_text() -> str:
    """The grammar's source, from the installed package or else a source checkout."""
    try:
        from importlib.resources import files

        return (files("afford.grammar") / GRAMMAR_FILE).read_text(encoding="utf-8")
    except (ImportError, FileNotFoundError, OSError):
        import afford

        path = Path(afford.__file__).resolve().parent.parent / "grammar" / GRAMMAR_FILE
        return path.read_text(encoding="utf-8")


class _WholeWords(lark.lark.PostLex):
    """Lets every contextual lexer state read a NAME, so a keyword never matches a prefix.

    Without it, where a keyword fits but a name does not, `slots` would lex as the keyword
    `slot` and then the name `s`. With it, `slots` is one NAME and the parser reports it.
    """

    always_accept = ("NAME",)

    def process(self, stream: Iterator[lark.Token]) -> Iterator[lark.Token]:
        return stream


def build_parser(strict: bool = False, cache: str | bool = False) -> lark.Lark:
    """The LALR parser of the grammar.

    `strict` also proves that no two terminals' patterns can match the same text (lark's
    regex collision check, through interegular): seconds of work that give the same parser,
    so the tests do it once and the product does not (`parser`). `cache` is lark's: a file
    holding the analysed grammar, rebuilt when the grammar or lark changes.
    """
    return lark.Lark(
        grammar_text(),
        parser="lalr",
        lexer="contextual",
        strict=strict,
        cache=cache,
        propagate_positions=True,
        maybe_placeholders=True,
        postlex=_WholeWords(),
    )


@functools.lru_cache(maxsize=1)
def parser() -> lark.Lark:
    """The LALR parser, built once per process, from the user's cache when it holds it.

    The cache is the user's own folder (afford.user_cache), never a shared temporary one:
    lark keeps its analysis as a pickle, which must come from nobody else. Without a
    writable cache the parser is built each time.
    """
    folder = user_cache("lark")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return build_parser()
    return build_parser(cache=str(folder / f"afford-dsl-lark-{lark.__version__}.pickle"))


def _too_large(text: str) -> bool:
    # Cheap bounds first: a character is 1 to 4 bytes in UTF-8.
    if len(text) > MAX_FILE_BYTES:
        return True
    if len(text) * 4 <= MAX_FILE_BYTES:
        return False
    return len(text.encode("utf-8", "surrogatepass")) > MAX_FILE_BYTES


def one_line_end(text: str) -> str:
    """CRLF and a lone CR (old Mac files) become LF: a comment ends at any of them, and
    lines and columns count as an editor shows them."""
    return text.replace("\r\n", "\n").replace("\r", "\n") if "\r" in text else text


def parse_tree(text: str, filename: str) -> Node:
    """Parse DSL text into the spanned tree that `afford.scene.validate.build_scene` reads.

    Args:
        text: the whole file's text.
        filename: the name used in every span and message.

    Returns:
        The root map node (`afford`, `scene`, optional `units`, `robot`, `objects`).

    Raises:
        SceneError: the text is too large or is not DSL syntax; one diagnostic, with the
            line and column, what was found and what was expected.
    """
    if _too_large(text):
        raise SceneError(
            [Diagnostic(Span(filename, 1, 1), f"file is too large (at most {MAX_FILE_BYTES} bytes)")]
        )
    text = one_line_end(text)
    try:
        lark_tree = parser().parse(text)
    except lark.exceptions.UnexpectedInput as exc:
        raise SceneError([syntax_error(exc, text, filename)]) from None
    except lark.exceptions.LarkError as exc:  # never leak lark's own types
        raise SceneError([Diagnostic(Span(filename, 1, 1), f"cannot parse: {type(exc).__name__}; check the syntax (docs/spec/SCENE-FORMAT.md)")]) from None
    return to_node(lark_tree, filename)
