r"""Reading an input file in bounded time and memory: regular files only, of a bounded size.

Every reader of easement — spec files (:func:`easement.io.mapping.read_mapping`),
design JSON, DXF, STEP, IGES and LandXML — takes its file's bytes from
:func:`read_bytes`, which

* opens the file without blocking (``O_NONBLOCK``): opening a named pipe
  (FIFO) for reading would otherwise wait for a writer forever;
* accepts a **regular file** only, judged on the open file (:func:`os.fstat`),
  so that a symbolic link counts as what it points to and a file swapped
  after a check cannot slip through: a folder, a FIFO, a device such as
  ``/dev/zero`` and a socket are refused with one line that says what the
  path is;
* refuses a file larger than :attr:`Limits.max_file_bytes
  <easement.limits.Limits.max_file_bytes>` (64 MiB) before it reads a byte;
* reads at most ``max_file_bytes + 1`` bytes, so that a file which grows
  while it is read, or which reports a wrong size (as those of ``/proc`` do),
  cannot take more memory than the limit either.

A problem is the caller's error class (:class:`~easement.errors.FormatError`
for the curve readers, :class:`~easement.errors.SpecError` for spec files)
with a one-line message that names the file.  :func:`over_limit` words a
refused count the same way in every reader: which limit, its value, and how
to raise it (``limits=`` of the reader or of
:func:`easement.io.read.read_spline`).

>>> import tempfile, pathlib
>>> path = pathlib.Path(tempfile.mkdtemp()) / "a.step"
>>> _ = path.write_bytes(b"ISO-10303-21;")
>>> read_bytes(path, what="STEP file")
b'ISO-10303-21;'
>>> from dataclasses import replace
>>> read_bytes(path, what="STEP file", limits=replace(LIMITS, max_file_bytes=8))  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
easement.errors.FormatError: STEP file '...a.step' is 13 bytes, more than the limit max_file_bytes = 8 bytes ...
"""

from __future__ import annotations

import os
import stat

from ..errors import EasementError, FormatError
from ..limits import LIMITS, Limits, over_limit  # noqa: F401  (over_limit: the readers import it from here)
from .atomic import file_path

__all__ = ["read_bytes", "over_limit"]

#: Bytes asked of the system per read once the reported size is exhausted (a file that grew, or /proc).
_CHUNK = 1 << 20

# Not blocking on a FIFO, not taking a terminal as the controlling one, binary on Windows.
_FLAGS = (os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
          | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_BINARY", 0))


def _kind(mode: int) -> str | None:
    """What a file that is not a regular file is, in words; None for a regular file."""
    if stat.S_ISREG(mode):
        return None
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a named pipe (FIFO)"
    if stat.S_ISCHR(mode):
        return "a character device (such as /dev/zero)"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def _check_kind(mode: int, name: str, what: str, error: type[EasementError]) -> None:
    kind = _kind(mode)
    if kind == "a folder":
        raise error(f"{what} {name!r} is a folder, not a file")
    if kind is not None:
        raise error(f"{what} {name!r} is {kind}, not a regular file; easement reads regular files only")


def read_bytes(path, *, what: str = "file", limits: Limits = LIMITS,
               error: type[EasementError] = FormatError) -> bytes:
    """The contents of the regular file ``path``, at most ``limits.max_file_bytes`` bytes.

    Parameters
    ----------
    path : str or os.PathLike
        The file; a symbolic link is followed and judged by its target.
    what : str
        What the file is, for messages (``"STEP file"``, ``"spec file"``).
    limits : Limits
        ``max_file_bytes`` is the largest size read, in bytes.
    error : type
        The :class:`~easement.errors.EasementError` subclass raised.

    Returns
    -------
    bytes
        The whole file.

    Raises
    ------
    EasementError
        ``error``, with a one-line message naming the file, if ``path`` is not
        a path, does not exist, is not a regular file (a folder, a FIFO, a
        device, a socket), cannot be opened or read, or is larger than
        ``limits.max_file_bytes`` (before reading it, or when it grows past the
        limit while it is read).
    """
    try:
        name = file_path(path)
    except EasementError as problem:
        raise error(str(problem)) from None
    try:
        fd = os.open(name, _FLAGS)
    except FileNotFoundError:
        raise error(f"{what} {name!r} does not exist") from None
    except OSError as problem:  # a socket (ENXIO), a folder on Windows, no permission
        try:
            _check_kind(os.stat(name).st_mode, name, what, error)
        except OSError:
            pass
        raise error(f"cannot read {what} {name!r}: {problem.strerror or problem}") from None
    try:
        info = os.fstat(fd)
        _check_kind(info.st_mode, name, what, error)
        limit = limits.max_file_bytes
        if info.st_size > limit:
            raise error(f"{what} {name!r} is {info.st_size} bytes, " + over_limit("max_file_bytes", limits, " bytes"))
        parts, total = [], 0
        size = info.st_size + 1  # one byte more than reported: a file that grew shows it
        while total <= limit:
            chunk = os.read(fd, min(size if not parts else _CHUNK, limit + 1 - total))
            if not chunk:
                break
            parts.append(chunk)
            total += len(chunk)
        if total > limit:
            raise error(f"{what} {name!r} grew while it was read to "
                        + over_limit("max_file_bytes", limits, " bytes"))
    except OSError as problem:
        raise error(f"cannot read {what} {name!r}: {problem.strerror or problem}") from None
    finally:
        os.close(fd)
    return parts[0] if len(parts) == 1 else b"".join(parts)
