"""Immutable array values, shared by the user-facing objects (curves, elements, stationing)."""

from __future__ import annotations

import numpy as np

__all__ = ["readonly"]


def readonly(values) -> np.ndarray:
    """A read-only float64 copy of ``values``: what an immutable object hands out or keeps.

    >>> a = readonly([1, 2])
    >>> a.dtype, a.flags.writeable
    (dtype('float64'), False)
    """
    out = np.array(values, dtype=float, copy=True)
    out.setflags(write=False)
    return out
