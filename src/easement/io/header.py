"""The product name and time stamp that the STEP and IGES writers put in their headers, checked once."""

from __future__ import annotations

import datetime as _dt

from ..errors import EasementError
from ..placement import PlacedCurve, as_placed

__all__ = ["header_arguments"]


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
