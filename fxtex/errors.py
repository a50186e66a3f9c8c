"""Exception hierarchy. Every error that bad input can cause derives from FxtexError; the CLI turns
these into a one-line message and exit status ``exit_status`` (2: bad input), never a traceback."""
from __future__ import annotations

import errno
import os
import shutil
from pathlib import Path

#: OS errors that the same call cannot get past by trying again: a full disk or quota, no
#: permission, a read-only filesystem. The farm does not retry a chunk that failed with one.
PERMANENT_ERRNOS = frozenset({errno.ENOSPC, errno.EDQUOT, errno.EACCES, errno.EPERM, errno.EROFS, errno.ENOTDIR,
                              errno.EISDIR, errno.ENAMETOOLONG})


class FxtexError(Exception):
    """Base class of all fxtex errors."""

    #: the CLI's exit status for it: 2 = bad input (cli.EXIT_BAD_INPUT)
    exit_status = 2


class SceneError(FxtexError, ValueError):
    """Bad scene input: the message names the file (and line, where there is one)."""


class GLError(FxtexError, RuntimeError):
    """No usable OpenGL context, or a shader that does not compile (the message says which)."""


class OutputError(FxtexError, OSError):
    """The output folder cannot be written as asked (exists without --overwrite, ...)."""


class WriteError(OutputError):
    """Writing the output failed for a reason of the machine, not of the input (disk full, quota,
    permission taken away, read-only filesystem): exit status 1; the message names the file."""

    exit_status = 1


def os_errno(exc: BaseException) -> int | None:
    """The errno of ``exc`` or of the OSError it was raised from (OutputError wraps them)."""
    while exc is not None:
        if isinstance(exc, OSError) and exc.errno is not None:
            return exc.errno
        exc = exc.__cause__ or exc.__context__
    return None


def is_permanent(exc: BaseException) -> bool:
    """Trying again cannot succeed: bad input (SceneError), or an OS error of PERMANENT_ERRNOS."""
    return isinstance(exc, SceneError) or os_errno(exc) in PERMANENT_ERRNOS


def write_error(path, exc: OSError, what: str = "cannot write") -> OutputError:
    """The one-line error of an OSError while writing ``path``: WriteError (exit 1) for a
    permanent machine condition (with the free space when the disk is full), else OutputError."""
    code = os_errno(exc)
    reason = os.strerror(code) if code else str(exc)
    if code in (errno.ENOSPC, errno.EDQUOT):
        reason += _free_space(path)
    cls = WriteError if code in PERMANENT_ERRNOS else OutputError
    return cls(f"{path}: {what}: {reason}")



def permanent_error(exc: BaseException, path) -> FxtexError:
    """The error to stop a run with when ``exc`` is_permanent: bad input as it is; an OS error as
    a WriteError (exit 1) naming the file (``exc``'s, else ``path``) and, for a full disk, the free
    space there."""
    if isinstance(exc, (SceneError, WriteError)):
        return exc
    code = os_errno(exc)
    if isinstance(exc, OutputError):
        message = str(exc)
    else:
        message = f"{getattr(exc, 'filename', None) or path}: cannot write: {os.strerror(code) if code else exc}"
    if code in (errno.ENOSPC, errno.EDQUOT):
        message += _free_space(getattr(exc, "filename", None) or path)
    return WriteError(message)


def _free_space(path) -> str:
    try:
        p = Path(path)
        while not p.exists() and p != p.parent:
            p = p.parent
        return f" ({shutil.disk_usage(p).free / 1e6:.1f} MB free there)"
    except OSError:
        return ""


def create_error(path, exc: OSError) -> OutputError:
    """The one-line error of failing to create the output folder ``path``: a full disk is a
    WriteError (exit 1); anything else (no such parent, not a folder, no permission) a bad -o:
    OutputError (exit 2)."""
    if os_errno(exc) in (errno.ENOSPC, errno.EDQUOT):
        return write_error(path, exc, "cannot create the output folder")
    why = "is not a folder" if isinstance(exc, FileExistsError) else f"cannot create the output folder: {exc.strerror or exc}"
    return OutputError(f"{path}: {why}")
