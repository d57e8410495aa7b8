"""What the STEP and IGES writers share: the product name and time stamp of their headers, checked once, and
the atomic write of the file's text (:func:`write_cad_file`)."""

from __future__ import annotations

import datetime as _dt
from pathlib import Path

from ..errors import EasementError
from ..placement import PlacedCurve, as_placed
from .atomic import file_path, write_bytes

__all__ = ["header_arguments", "write_cad_file"]


def header_arguments(placed, name, timestamp, *, default_time) -> tuple[PlacedCurve, str, _dt.datetime]:
    """``(placed, name, timestamp)`` for a CAD writer, checked.

    ``placed`` is a :class:`~easement.placement.PlacedCurve` or a curve (placed
    at the identity); ``name`` a non-empty string (default ``placed.name``);
    ``timestamp`` a :class:`datetime.datetime` (default ``default_time()``, the
    format's own notion of now).

    >>> header_arguments(None, "x", None, default_time=_dt.datetime.now)
    Traceback (most recent call last):
    ...
    easement.errors.EasementError: placed = None must be a PlacedCurve or a TransitionCurve
    """
    placed = as_placed(placed)
    name = placed.name if name is None else name
    if not isinstance(name, str) or not name.strip():
        raise EasementError(f"name = {name!r} must be a non-empty string")
    if timestamp is None:
        timestamp = default_time()
    elif not isinstance(timestamp, _dt.datetime):
        raise EasementError(f"timestamp = {timestamp!r} must be a datetime.datetime")
    return placed, name, timestamp


def write_cad_file(path, placed, text, what: str, *, name: str | None = None,
                   timestamp: _dt.datetime | None = None) -> None:
    """Write ``text(placed, name=, filename=, timestamp=)`` (an ASCII file's text) to ``path``, atomically.

    ``filename`` is the target's name, for the header; ``what`` (``"STEP"``,
    ``"IGES"``) names the format in messages.  A bad path or argument is an
    :class:`EasementError`, and the target is then untouched.
    """
    target = file_path(path)
    content = text(placed, name=name, filename=Path(target).name, timestamp=timestamp)
    write_bytes(target, content.encode("ascii"), what=what)
