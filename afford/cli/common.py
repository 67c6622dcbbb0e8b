"""What every command shares: the exit-code policy and message printing."""

from __future__ import annotations

import traceback

import click

from afford.errors import AffordError, CheckFailed, InputError, SceneError

EXIT_OK, EXIT_FAULT, EXIT_INPUT, EXIT_STALE = 0, 1, 2, 3


def print_warnings(diagnostics) -> None:
    for d in diagnostics:
        click.echo(str(d), err=True)


def run_guarded(cli: click.Command, argv: list[str] | None) -> int:
    """Run the click app; map afford's errors to exit codes and never show a traceback for input."""
    try:
        cli.main(args=argv, prog_name="afford", standalone_mode=False)
    except click.exceptions.Exit as e:
        return e.exit_code
    except click.Abort:
        click.echo("aborted", err=True)
        return EXIT_FAULT
    except click.ClickException as e:  # usage errors: bad option, missing file
        e.show()
        return EXIT_INPUT
    except SceneError as e:
        for d in e.diagnostics:
            click.echo(str(d), err=True)
        n = sum(1 for d in e.diagnostics if d.severity == "error")
        click.echo(f"{n} error{'s' if n != 1 else ''}; nothing written", err=True)
        return EXIT_INPUT
    except CheckFailed as e:
        click.echo(str(e), err=True)
        return EXIT_STALE
    except InputError as e:
        click.echo(f"error: {e}", err=True)
        return EXIT_INPUT
    except BrokenPipeError:
        return EXIT_OK
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        return 130
    except (AffordError, Exception) as e:  # an internal fault: say so, with the trace
        traceback.print_exc()
        click.echo(f"internal error: {type(e).__name__}: {e}", err=True)
        return EXIT_FAULT
    return EXIT_OK
