"""Atomic file output: write to a temporary file beside the target, then rename.

No command leaves a half-written file behind: if anything fails before the
rename, the temporary file is removed and the target is untouched.
"""

from __future__ import annotations

import contextlib
import os
import secrets
from pathlib import Path

from ..errors import EasementError

__all__ = ["atomic_path", "write_text", "write_bytes", "file_path"]


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path in the target's folder; rename it onto ``path`` on success.

    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> with atomic_path(folder / "a.txt") as tmp:
    ...     _ = tmp.write_text("hello")
    >>> (folder / "a.txt").read_text(), sorted(p.name for p in folder.iterdir())
    ('hello', ['a.txt'])
    """
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise EasementError(f"cannot write {str(target)!r}: folder {str(folder)!r} does not exist")
    # O_EXCL on a random name, mode 0666 filtered by the umask as for any new file.
    while True:
        tmp = folder / f".{target.name}.{secrets.token_hex(6)}.tmp"
        try:
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
            break
        except FileExistsError:
            continue
    try:
        yield tmp
        os.replace(tmp, target)
    finally:
        if tmp.exists():
            tmp.unlink()


def write_text(path, text: str, encoding: str = "utf-8") -> None:
    """Write ``text`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding=encoding)


def write_bytes(path, data: bytes, *, what: str | None = None) -> None:
    """Write ``data`` to ``path`` atomically.

    With ``what`` (the format's name, ``"STEP"``), an :class:`OSError` becomes an
    :class:`EasementError` "cannot write STEP file 'path': reason"; the target is
    then untouched.
    """
    try:
        with atomic_path(path) as tmp:
            tmp.write_bytes(data)
    except OSError as err:
        if what is None:
            raise
        raise EasementError(f"cannot write {what} file {os.fspath(path)!r}: {err.strerror or err}") from None


def file_path(path) -> str:
    """``path`` as a string, or an :class:`EasementError` if it is not a file path."""
    try:
        return os.fspath(path)
    except TypeError:
        raise EasementError(f"path = {path!r} must be a file path (str or os.PathLike)") from None
