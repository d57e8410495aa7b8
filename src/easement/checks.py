"""Validation of user-facing numbers, shared by every module that takes options."""

from __future__ import annotations

import math
import numbers

from .errors import EasementError

__all__ = ["finite", "positive"]


def finite(name: str, value, unit: str, error: type[EasementError] = EasementError) -> float:
    """``value`` as a float if it converts to a finite number, else ``error`` naming ``name``.

    >>> finite("start.angle", "12.5", "degrees")
    12.5
    >>> finite("start.angle", float("nan"), "degrees")
    Traceback (most recent call last):
    ...
    easement.errors.EasementError: start.angle = nan must be a finite number in degrees
    """
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise error(f"{name} = {value!r} is not a number; give a finite number in {unit}") from None
    except OverflowError:  # an integer beyond the float range
        raise error(f"{name} = an integer of {len(str(abs(value)))} digits is too large; "
                    f"give a finite number in {unit}") from None
    if not math.isfinite(number):
        raise error(f"{name} = {value!r} must be a finite number in {unit}")
    return number


def positive(name: str, value, unit: str) -> float:
    """``value`` as a float if it is a finite number > 0, else an :class:`EasementError` naming ``name``.

    Only real numbers are accepted: not strings (``"0.1"``), not booleans
    (``True`` is not a length).

    >>> positive("interval", 10, "m")
    10.0
    >>> positive("interval", -1, "m")
    Traceback (most recent call last):
    ...
    easement.errors.EasementError: interval = -1 must be a finite number > 0 in m
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise EasementError(f"{name} = {value!r} is not a number; give a finite number > 0 in {unit}")
    try:
        number = float(value)
    except OverflowError:  # an integer beyond the float range
        raise EasementError(f"{name} = an integer of {len(str(abs(value)))} digits is too large; "
                            f"give a finite number > 0 in {unit}") from None
    if not math.isfinite(number) or number <= 0:
        raise EasementError(f"{name} = {value!r} must be a finite number > 0 in {unit}")
    return number
