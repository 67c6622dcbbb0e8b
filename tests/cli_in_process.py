"""`afford ARGS` run in this process as from the folder `cwd`: the exit code, stdout and stderr
of the command line (afford.cli.main's run_guarded), without starting an interpreter for it.

For the tests of what the CLI says and writes; the console script itself, signals, kills and
raw bytes on a terminal are tested in real processes (tests/test_cli.py, test_untrusted_names.py).
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

from click.testing import CliRunner


def afford(*args: str, cwd: str | Path | None = None, umask: int | None = None) -> subprocess.CompletedProcess[str]:
    """Run the CLI with `args` in `cwd` (and under `umask`), restoring both afterwards."""
    from afford.cli import cli
    from afford.cli.common import run_guarded

    here = os.getcwd()
    old_mask = os.umask(umask) if umask is not None else None
    try:
        if cwd is not None:
            os.chdir(cwd)
        with CliRunner().isolation() as (out, err, _both):
            try:
                code = run_guarded(cli, list(args))
            except SystemExit as e:  # (as the interpreter would turn it into an exit code)
                code = e.code if isinstance(e.code, int) else 1
        return subprocess.CompletedProcess(["afford", *args], code, out.getvalue().decode(errors="replace"),
                                           err.getvalue().decode(errors="replace"))
    finally:
        os.chdir(here)
        if old_mask is not None:
            os.umask(old_mask)
