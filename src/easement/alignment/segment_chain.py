r"""A contiguous chain of segments along the stations: its checks and its evaluation, for the cross-fall layouts.

The superelevation layout (:class:`~easement.alignment.superelevation.SuperelevationLayout`)
and the railway's cant layout are chains of segments, each with a
``start_station``, an ``end_station`` and a value over its length.  This
module holds what such a chain needs once: the checks that the segments are
of their type and contiguous (within
:data:`~easement.alignment.stationing.COINCIDENT`, 1e-9 m), that stations lie
inside the chain, and the evaluation of one function per segment at the
stations it holds (at a joint the later segment's, as stationing's joints do).

>>> from collections import namedtuple
>>> Seg = namedtuple("Seg", "start_station end_station value")
>>> chain = contiguous([Seg(0.0, 1.0, 2.0), Seg(1.0, 3.0, 5.0)], Seg, "layout")
>>> evaluate(chain, inside([0.5, 1.0, 3.0], chain, "layout"), lambda seg, local: seg.value + 0 * local).tolist()
[2.0, 5.0, 5.0]
"""

from __future__ import annotations

import numpy as np

from ..errors import DomainError, EasementError
from ..validate import finite_column
from .stationing import COINCIDENT, format_station

__all__ = ["Chain", "choice", "contiguous", "inside", "evaluate"]


class Chain:
    """What a layout of contiguous ``segments`` (each with ``start_station`` and ``end_station``) has for its ends.

    A mixin of the cross-fall layouts (``CantLayout``, ``SuperelevationLayout``),
    whose ``segments`` :func:`contiguous` has checked.
    """

    __slots__ = ()

    @property
    def start_station(self) -> float:
        """Station where the layout starts (its first segment's start), m."""
        return self.segments[0].start_station

    @property
    def end_station(self) -> float:
        """Station where the layout ends (its last segment's end), m."""
        return self.segments[-1].end_station


def choice(value, valid: tuple, name: str = "axis", what: str = "an axis of rotation") -> str:
    """``value`` if it is one of ``valid``, else an :class:`EasementError` naming ``name`` and the valid ones."""
    if not isinstance(value, str) or value not in valid:
        raise EasementError(f"{name} = {value!r} is not {what}; give one of "
                            f"{', '.join(repr(a) for a in valid)}", field=name, value=value)
    return value


def contiguous(segments, kind: type, what: str) -> tuple:
    """``segments`` as a tuple, checked: a non-empty list or tuple of ``kind``, each starting where the previous ends.

    ``what`` names the chain in messages; errors name ``segments`` or ``segments[i].start_station``.
    """
    chain = tuple(segments) if isinstance(segments, (list, tuple)) else None
    if not chain:
        raise EasementError(f"segments = {segments!r} must be a non-empty sequence of {kind.__name__}",
                            field="segments", value=segments)
    for i, seg in enumerate(chain):
        if not isinstance(seg, kind):
            raise EasementError(f"segments[{i}] is a {type(seg).__name__}; give a {kind.__name__}",
                                field=f"segments[{i}]", value=seg)
        if i and abs(seg.start_station - chain[i - 1].end_station) > COINCIDENT:
            raise EasementError(
                f"segments[{i}].start_station = {seg.start_station!r} m does not continue segments[{i - 1}], "
                f"which ends at {chain[i - 1].end_station!r} m; the segments of the {what} are contiguous, in "
                "station order", field=f"segments[{i}].start_station", value=seg.start_station)
    return chain


def inside(stations, chain: tuple, what: str) -> np.ndarray:
    """``stations`` (m, any shape) as floats, each within 1e-9 m of the chain, else a :class:`DomainError`."""
    st = finite_column("stations", stations, "m", DomainError)
    lo, hi = chain[0].start_station, chain[-1].end_station
    outside = (st < lo - COINCIDENT) | (st > hi + COINCIDENT)
    if np.any(outside):
        i = int(np.argmax(outside.reshape(-1)))
        bad = float(st.reshape(-1)[i])
        raise DomainError(f"stations[{i}] = {bad!r} m lies outside the {what}, {format_station(lo)} to "
                          f"{format_station(hi)}", field=f"stations[{i}]", value=bad)
    return st


def evaluate(chain: tuple, stations: np.ndarray, one) -> np.ndarray:
    """``one(segment, local)`` at the checked ``stations`` (:func:`inside`), ``local`` the distances (m) from the
    start of the segment holding each station, clipped to [0, its length]; the result has the stations' shape."""
    starts = np.array([seg.start_station for seg in chain])
    flat = stations.reshape(-1)
    index = np.clip(np.searchsorted(starts, flat, side="right") - 1, 0, len(chain) - 1)
    out = np.empty_like(flat)
    for i in np.unique(index):
        seg = chain[i]
        mask = index == i
        out[mask] = one(seg, np.clip(flat[mask] - seg.start_station, 0.0, seg.end_station - seg.start_station))
    return out.reshape(stations.shape)
