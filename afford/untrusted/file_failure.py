"""An operating-system failure to read or write a file, said as what is wrong and what would work.

"cannot read (Permission denied)" leaves the user to guess the fix; these messages name it
for the common causes (errno), and a general one otherwise.
"""

from __future__ import annotations

import errno

_READ_FIX = {
    errno.ENOENT: "give the path of an existing file",
    errno.EACCES: "give a file you may read (check its permissions)",
    errno.EPERM: "give a file you may read (check its permissions)",
    errno.EISDIR: "it is a folder; give a file in it",
    errno.ENOTDIR: "a part of the path is not a folder; check the path",
    errno.ELOOP: "it is a loop of symbolic links; give the file itself",
    errno.ENAMETOOLONG: "give a shorter path",
}
_WRITE_FIX = {
    errno.ENOENT: "its folder does not exist; create the folder first or give another path",
    errno.EACCES: "give a path in a folder you can write to",
    errno.EPERM: "give a path in a folder you can write to",
    errno.EROFS: "the file system is read-only; give a path on a writable one",
    errno.ENOSPC: "the disk is full; free some space or give a path on another disk",
    errno.EDQUOT: "the disk quota is used up; free some space or give a path on another disk",
    errno.EFBIG: "the file would be too large for this file system; give a path on another one",
    errno.EISDIR: "it is a folder; give a file name",
    errno.ENOTDIR: "a part of the path is not a folder; check the path",
    errno.EEXIST: "a part of the path is a file, not a folder; check the path",
    errno.ENAMETOOLONG: "give a shorter path",
}


def _reason(err: OSError) -> str:
    return err.strerror or str(err)


def cannot_read(err: OSError, what: str = "") -> str:
    """'cannot read[ WHAT] (REASON); FIX', e.g. '... (Permission denied); give a file you may read ...'."""
    fix = _READ_FIX.get(err.errno or 0, "give a readable file")
    return f"cannot read{' ' + what if what else ''} ({_reason(err)}); {fix}"


def cannot_write(err: OSError, what: str = "") -> str:
    """'cannot write[ WHAT] (REASON); FIX', e.g. '... (No space left on device); the disk is full; ...'."""
    fix = _WRITE_FIX.get(err.errno or 0, "give a path in a folder you can write to")
    return f"cannot write{' ' + what if what else ''} ({_reason(err)}); {fix}"
