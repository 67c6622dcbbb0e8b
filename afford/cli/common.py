"""What every command shares: the exit-code policy and message printing."""

from __future__ import annotations

import difflib
import traceback
from typing import Any

import click

from afford.errors import AffordError, CheckFailed, InputError, SceneError
from afford.untrusted.shown_name import terminal_safe

EXIT_OK, EXIT_FAULT, EXIT_INPUT, EXIT_STALE = 0, 1, 2, 3


def count_line(errors: int, files: int, written: bool = False) -> str:
    """The closing line of a run that found errors: the same words for every command."""
    line = f"{errors} error{'s' if errors != 1 else ''} in {files} file{'s' if files != 1 else ''}"
    return line if written else f"{line}; nothing written"


class SuggestingGroup(click.Group):
    """A click group that answers a misspelt subcommand with the nearest names."""

    def resolve_command(self, ctx: click.Context, args: list[str]):
        name = args[0] if args else None
        if name is not None and not name.startswith("-") and self.get_command(ctx, name) is None:
            known = self.list_commands(ctx)
            close = difflib.get_close_matches(name, known, n=3, cutoff=0.5)
            hint = (f"did you mean {' or '.join(repr(c) for c in close)}?" if close
                    else f"the commands are {', '.join(known)}")
            ctx.fail(f"No such command {name!r}; {hint}")
        return super().resolve_command(ctx, args)


def max_edges_option(f):
    """`--max-edges N`: how many affordance edges a scene may expand into."""
    from afford.scene.limits import MAX_EDGES

    return click.option("--max-edges", type=click.IntRange(min=0), default=MAX_EDGES, show_default=True, metavar="N",
                        help="Refuse a scene that expands into more affordance edges than N "
                             "(each gives up to one state and ~2 KB of output).")(f)


def intent_source(intent: str) -> Any:
    """The `--intent` option's intention source: None for `geometric` (the supervisor's own),
    else the shipped classifier (`classifier`) or a model file."""
    if intent == "geometric":
        return None
    from afford.intent.classifier_source import ClassifierIntent

    return ClassifierIntent(None if intent == "classifier" else intent)


def print_warnings(diagnostics) -> None:
    for d in diagnostics:
        click.echo(terminal_safe(str(d)), err=True)


def run_guarded(cli: click.Command, argv: list[str] | None) -> int:
    """Run the click app; map afford's errors to exit codes and never show a traceback for input."""
    try:
        code = cli.main(args=argv, prog_name="afford", standalone_mode=False)
        if isinstance(code, int) and code:  # ctx.exit(N) without standalone mode returns N
            return code
    except click.exceptions.Exit as e:
        return e.exit_code
    except click.Abort:
        click.echo("aborted", err=True)
        return EXIT_FAULT
    except click.ClickException as e:  # usage errors: bad option, missing file
        e.message = terminal_safe(e.message)  # type: ignore[misc]  # click's own, set before show()
        e.show()
        return EXIT_INPUT
    except SceneError as e:
        for d in e.diagnostics:
            click.echo(terminal_safe(str(d)), err=True)
        n = sum(1 for d in e.diagnostics if d.severity == "error")
        click.echo(count_line(n, 1), err=True)
        return EXIT_INPUT
    except CheckFailed as e:
        click.echo(terminal_safe(str(e)), err=True)
        return EXIT_STALE
    except InputError as e:
        click.echo(terminal_safe(str(e)), err=True)
        return EXIT_INPUT
    except BrokenPipeError:
        return EXIT_OK
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        return 130
    except (AffordError, Exception) as e:  # an internal fault: say so, with the trace
        traceback.print_exc()
        click.echo(terminal_safe(f"internal error: {type(e).__name__}: {e}"), err=True)
        return EXIT_FAULT
    return EXIT_OK
