"""An output folder replaced as a whole: readers see the old set of files or the new, never a mix.

The new files go into a sibling folder `.NAME.afford-new-PID-XXXX`, which then takes the
place of NAME in one step (renameat2 RENAME_EXCHANGE where the system has it; otherwise
two renames, with NAME briefly absent but never mixed). Temporary folders left by a
killed run (their PID no longer lives) are removed by the next run.
"""

from __future__ import annotations

import ctypes
import errno
import os
import re
import secrets
import shutil
import stat
from collections.abc import Iterable, Mapping
from pathlib import Path

from afford.errors import InputError
from afford.outputs.file_write import write_all
from afford.outputs.path_checks import inside_or_equal, refuse_empty
from afford.untrusted.file_failure import cannot_write
from afford.untrusted.shown_name import shown

# what a folder may hold besides the artefacts and still be replaced: Python's cache of an
# imported supervisor.py, and the per-file temporaries of afford before whole-folder writes
DERIVED = re.compile(r"__pycache__\Z|\.(graph\.json|graph\.dot|supervisor\.json|supervisor\.py)\.\w+\Z")
_TEMP = re.compile(r"\.(?P<name>.+)\.afford-(new|old)-(?P<pid>\d+)-[0-9a-f]+\Z")


def replace_folder(out_dir: str | os.PathLike, files: Mapping[str, str], owned: Iterable[str] = ()) -> list[Path]:
    """Make `out_dir` hold exactly `files` (name -> text, written as UTF-8 with LF).

    `owned` names what an existing folder may hold and still be replaced (the artefacts);
    anything else in it (a scene, someone's notes) makes this refuse rather than delete it.
    Returns the paths written, in the order of `files`. InputError for every path problem.
    Each text is taken from `files` as its file is written (a lazy mapping holds one at a time).
    """
    refuse_empty(out_dir)
    out = Path(os.path.abspath(out_dir))
    allowed = set(owned) | set(files)
    try:
        _check_target(out, Path(out_dir), allowed)
        parent = out.parent
        parent.mkdir(parents=True, exist_ok=True)
        remove_stale_temps(parent, out.name)
        tmp = parent / f".{out.name}.afford-new-{os.getpid()}-{secrets.token_hex(4)}"
        os.mkdir(tmp, 0o777)  # the umask gives the mode, as for any new folder
        try:
            for name, text in files.items():
                _write_new(tmp / name, text.encode("utf-8"))
            _swap_in(tmp, out)
        finally:
            if os.path.lexists(tmp):
                shutil.rmtree(tmp, ignore_errors=True)
    except InputError:
        raise
    except OSError as err:
        raise InputError(f"{shown(Path(out_dir))}: {cannot_write(err, f'the output folder (in {shown(out.parent)})')}") from None
    return [Path(out_dir) / name for name in files]


def _check_target(out: Path, given: Path, allowed: set[str]) -> None:
    name = shown(given)
    if out.parent == out:
        raise InputError(f"{name}: the root folder cannot be an output folder; give a sub-folder")
    if inside_or_equal(Path(os.path.realpath(out)), Path(os.path.realpath(os.getcwd()))):
        raise InputError(f"{name}: is the working folder (or holds it); afford replaces its output folder "
                         "as a whole: give a sub-folder, e.g. -o out")
    try:
        st = os.lstat(out)
    except FileNotFoundError:
        return
    if stat.S_ISLNK(st.st_mode):
        raise InputError(f"{name}: is a symbolic link (to {shown(os.readlink(out))}); afford does not write through "
                         "links out of the output folder: remove the link, or give the folder it points to")
    if not stat.S_ISDIR(st.st_mode):
        raise InputError(f"{name}: exists and is not a folder; give a folder name")
    foreign = sorted(n for n in os.listdir(out) if n not in allowed and not DERIVED.match(n))
    if foreign:
        listed = ", ".join(shown(n) for n in foreign[:5]) + (", ..." if len(foreign) > 5 else "")
        raise InputError(f"{name}: holds files afford did not write ({listed}); the output folder is replaced "
                         "as a whole, so give a new or empty folder, or move them out")


def _write_new(path: Path, data: bytes) -> None:
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0), 0o666)
    try:
        write_all(fd, data)
    finally:
        os.close(fd)


def _swap_in(new: Path, out: Path) -> None:
    """Put folder `new` at `out`; afterwards `new` holds the old folder (or nothing)."""
    if not os.path.lexists(out):
        try:
            os.rename(new, out)
            return
        except OSError as err:  # created meanwhile by someone else: swap with it
            if err.errno not in (errno.EEXIST, errno.ENOTEMPTY):
                raise
    if _exchange(new, out):
        return
    old = out.parent / f".{out.name}.afford-old-{os.getpid()}-{secrets.token_hex(4)}"
    os.rename(out, old)
    os.rename(new, out)
    shutil.rmtree(old, ignore_errors=True)


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths atomically (Linux renameat2); False where the system cannot."""
    try:
        renameat2 = ctypes.CDLL(None, use_errno=True).renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    if renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    code = ctypes.get_errno()
    if code in (errno.EINVAL, errno.ENOSYS, errno.EOPNOTSUPP, errno.ENOTSUP):
        return False
    raise OSError(code, os.strerror(code), str(b))


def remove_stale_temps(parent: Path, name: str, pattern: re.Pattern[str] = _TEMP) -> None:
    """Delete the temporaries (folders or files) of `name` whose writer is dead (killed mid-write)."""
    try:
        entries = os.listdir(parent)
    except OSError:
        return
    for entry in entries:
        m = pattern.match(entry)
        if m is None or m["name"] != name or process_alive(int(m["pid"])):
            continue
        path = parent / entry
        try:
            if os.path.islink(path) or not os.path.isdir(path):
                path.unlink(missing_ok=True)
            else:
                shutil.rmtree(path, ignore_errors=True)
        except OSError:
            pass  # not ours to remove after all: leave it


def process_alive(pid: int) -> bool:
    """Whether a run that named a temporary after `pid` may still be writing it."""
    if pid == os.getpid():
        return False  # our own leftovers from an earlier call in this process
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # someone else's live process
    except OverflowError:
        return False
    return True
