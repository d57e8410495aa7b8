"""Atomic file output: write into a private staging folder beside the target, then rename.

No command leaves a half-written file behind: if anything fails before the
rename, the staged file is removed and the target is untouched.  Nor does a
process that is killed (``kill -9``, a power cut) leave litter that outlives
it for long:

* Every write is staged in a hidden folder ``.easement-export-<pid>-<random>``
  beside its target (:func:`staging_folder`).  While the write runs, the
  process holds an exclusive lock on the file ``.owner`` inside it
  (``flock`` on POSIX, ``msvcrt.locking`` on Windows); the operating system
  releases that lock when the process ends, however it ends.
* Before it stages anything, every write removes the staging folders in the
  target's folder that **no live process owns** (:func:`remove_stale`): one
  whose ``.owner`` lock can be taken (its owner is gone), and one without a
  lock that can be tested (left by an older easement, or by a process killed
  between creating the folder and locking it) whose owner pid, if its name
  gives one, is not alive on this machine and which is older than
  :data:`STALE_SECONDS`.  A folder whose lock is held is never removed.

So a kill leaves at most the folder of the export it interrupted, with
its partial files, and the next export into that folder removes it; a
target is never partial, since it is only ever replaced by a rename
(``os.replace``, atomic per file).
"""

from __future__ import annotations

import contextlib
import os
import re
import secrets
import shutil
import time
from pathlib import Path

from ..errors import EasementError

__all__ = ["atomic_path", "write_text", "write_bytes", "file_path", "staging_folder", "remove_stale",
           "STAGING_PREFIX", "STALE_SECONDS"]

#: The name of every staging folder starts with this (hidden on POSIX).
STAGING_PREFIX = ".easement-export-"
#: Age (s) after which a staging folder without a testable owner lock counts as abandoned.
STALE_SECONDS = 10.0
#: The lock file inside a staging folder.
_OWNER = ".owner"
_PID = re.compile(re.escape(STAGING_PREFIX) + r"(\d+)-")

try:  # POSIX
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None
    import msvcrt


def _lock(fd: int) -> bool:
    """Take the exclusive lock of ``fd`` without waiting: True if taken, False if another process holds it.

    Raises :class:`OSError` if the file system cannot lock at all.
    """
    try:
        if fcntl is not None:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        else:  # pragma: no cover - Windows: one byte of a file nobody writes
            msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)
    except (BlockingIOError, PermissionError):
        return False
    except OSError as error:
        if fcntl is None and error.errno in (13, 36):  # pragma: no cover - EACCES, EDEADLOCK: held
            return False
        raise
    return True


def _alive(pid: int) -> bool | None:
    """Whether process ``pid`` runs on this machine; None where that cannot be asked safely."""
    if os.name != "posix":  # pragma: no cover - os.kill(pid, 0) would terminate it on Windows
        return None
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # EPERM: it runs, as another user
        return True
    return True


def _owned(folder: Path) -> bool | None:
    """True if a live process holds ``folder``'s lock, False if none does, None if it cannot be told."""
    try:
        fd = os.open(folder / _OWNER, os.O_RDONLY | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_BINARY", 0))
    except OSError:
        return None
    try:
        return not _lock(fd)
    except OSError:
        return None
    finally:
        os.close(fd)  # closing releases a lock this process took


def remove_stale(folder: str | os.PathLike) -> list[Path]:
    """Remove the staging folders in ``folder`` that no live process owns; return those removed.

    The rule is the module's: a held ``.owner`` lock keeps a folder; a lock
    that can be taken removes it; without a testable lock, a folder older
    than :data:`STALE_SECONDS` whose owner pid (from its name) is not alive
    here is removed.  Errors (a folder removed meanwhile by another export,
    one that cannot be listed) are ignored: cleaning never fails a write.
    """
    removed = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    now = time.time()
    for entry in entries:
        if not entry.name.startswith(STAGING_PREFIX):
            continue
        try:
            if not entry.is_dir(follow_symlinks=False):
                continue
            path = Path(entry.path)
            owned = _owned(path)
            if owned is None:
                match = _PID.match(entry.name)
                if match and _alive(int(match.group(1))) is not False:
                    continue
                if now - entry.stat(follow_symlinks=False).st_mtime < STALE_SECONDS:
                    continue
            elif owned:
                continue
        except OSError:
            continue
        shutil.rmtree(path, ignore_errors=True)
        if not path.exists():
            removed.append(path)
    return removed


@contextlib.contextmanager
def staging_folder(folder: str | os.PathLike):
    """Yield a new, locked staging folder in ``folder``; remove it and everything in it on exit.

    Stale staging folders of ``folder`` are removed first (:func:`remove_stale`).
    The folder is ``.easement-export-<pid>-<random>``, mode 0700; the lock on
    its ``.owner`` file is held until the folder is removed.
    """
    folder = Path(folder)
    remove_stale(folder)
    while True:
        path = folder / f"{STAGING_PREFIX}{os.getpid()}-{secrets.token_hex(6)}"
        try:
            os.mkdir(path, 0o700)
            break
        except FileExistsError:
            continue
    fd = None
    try:
        fd = os.open(path / _OWNER, os.O_RDWR | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0)
                     | getattr(os, "O_BINARY", 0), 0o600)
        try:
            _lock(fd)
        except OSError:  # a file system without locks: the pid in the name and the age decide
            pass
        yield path
    finally:
        shutil.rmtree(path, ignore_errors=True)
        if fd is not None:
            os.close(fd)


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path with the target's name in a staging folder; rename it onto ``path`` on success.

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
    with staging_folder(folder) as staging:
        tmp = staging / target.name
        # O_EXCL, mode 0666 filtered by the umask as for any new file.
        os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        yield tmp
        os.replace(tmp, target)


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
