"""Immutable array values, shared by the user-facing objects (curves, elements, stationing)."""

from __future__ import annotations

import numpy as np

__all__ = ["readonly", "frozen"]


def readonly(values) -> np.ndarray:
    """A read-only float64 copy of ``values``: what an immutable object hands out or keeps.

    >>> a = readonly([1, 2])
    >>> a.dtype, a.flags.writeable
    (dtype('float64'), False)
    """
    out = np.array(values, dtype=float, copy=True)
    out.setflags(write=False)
    return out


def frozen(array: np.ndarray) -> np.ndarray:
    """``array`` itself, made read-only (no copy): for an array just built that no one else holds.

    >>> a = np.zeros(2)
    >>> frozen(a) is a, a.flags.writeable
    (True, False)
    """
    array.setflags(write=False)
    return array
