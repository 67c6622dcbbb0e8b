"""One output file (`fmt -o`, `viz ... -o`): replaced atomically, or streamed into a device."""

from __future__ import annotations

import os
import re
import secrets
import stat
from collections.abc import Iterable
from pathlib import Path

from afford.errors import InputError
from afford.outputs.path_checks import refuse_empty, refuse_inputs
from afford.untrusted.file_failure import cannot_write
from afford.untrusted.shown_name import shown


def write_output_file(out: str | os.PathLike, data: bytes, inputs: Iterable[str | os.PathLike] = ()) -> Path:
    """Write `data` to `out` and return the path written.

    A regular file (new or old) is written beside itself and renamed into place, so a
    failure or a kill leaves the previous file whole; a device or a pipe that exists
    (/dev/null, /dev/stdout, a FIFO) is written into directly. A new file gets the mode the
    umask gives (0644 under umask 022), an old one keeps its mode. A link to a missing file,
    a folder, a parent that is not a folder, an input of the command, a full disk: InputError;
    a missing parent folder is created.
    """
    refuse_empty(out)
    path = Path(out)
    refuse_inputs(path, inputs)
    try:
        if path.is_symlink():
            if not path.exists():
                raise InputError(f"{shown(path)}: is a symbolic link to a missing file ({shown(os.readlink(path))}); "
                                 "give a real file name or fix the link")
            path = Path(os.path.realpath(path))
        try:
            st = path.stat()
        except FileNotFoundError:
            st = None
        if st is not None and stat.S_ISDIR(st.st_mode):
            raise InputError(f"{shown(path)}: is a folder; give a file name, e.g. {shown(path / 'out')}")
        if st is not None and not stat.S_ISREG(st.st_mode):
            _stream(path, data)
            return path
        _replace(path, data, None if st is None else stat.S_IMODE(st.st_mode))
    except OSError as err:
        raise InputError(f"{shown(path)}: {cannot_write(err)}") from None
    return path


def _stream(path: Path, data: bytes) -> None:
    fd = os.open(path, os.O_WRONLY | getattr(os, "O_CLOEXEC", 0))
    try:
        write_all(fd, data)
    finally:
        os.close(fd)


def _replace(path: Path, data: bytes, mode: int | None) -> None:
    parent = path.parent
    if parent.exists() and not parent.is_dir():
        raise InputError(f"{shown(path)}: {shown(parent)} is not a folder; give a path in a folder")
    parent.mkdir(parents=True, exist_ok=True)  # a missing folder is made, as compile makes its own
    from afford.outputs.folder_swap import remove_stale_temps

    remove_stale_temps(parent, path.name, _TEMP_FILE)
    tmp = parent / f".{path.name}.afford-{os.getpid()}-{secrets.token_hex(4)}"
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0), 0o666)  # umask applies
    try:
        try:
            write_all(fd, data)
            if mode is not None:
                os.fchmod(fd, mode)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


_TEMP_FILE = re.compile(r"\.(?P<name>.+)\.afford-(?P<pid>\d+)-[0-9a-f]{8}\Z")


def write_all(fd: int, data: bytes) -> None:
    """All of `data` to `fd` (os.write may take less than asked)."""
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]
