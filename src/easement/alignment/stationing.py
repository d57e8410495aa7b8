r"""Stationing: a chain of alignment elements measured by arc length, and station text ``km+mmm.mmm``.

A **station** (chainage) is the arc length along the alignment from its start
plus the start station the user gives (default 0), in metres.  A
:class:`StationedPath` is an immutable chain of
:mod:`~easement.alignment.elements` joined end to end, and answers, vectorized
over stations (any shape ``(…)``; a scalar runs through the same code):

* ``point(station)`` → ``(…, 2)`` map points (easting, northing), m;
* ``direction(station)`` (radians counter-clockwise from east),
  ``bearing(station)`` (degrees clockwise from grid north, [0, 360)),
  ``curvature(station)`` (1/m, positive turning left),
  ``curvature_rate(station)`` (dκ/ds, 1/m²);
* ``offset_point(station, offset)``: the point ``offset`` metres off the
  alignment along the normal, **positive to the left** of the direction of
  travel, negative to the right;
* ``station_offset(points)`` → ``(station, offset)``: the nearest point of
  the alignment to each map point (closed forms on lines and arcs,
  safeguarded Newton on transitions) and the signed offset (left +).

At a joint (a station where one element ends and the next begins) the values
are those of the element that **starts** there (at the end station, of the
last element): curvature and its rate may jump at a joint, points and
directions do not.

Station text is written ``km+mmm.mmm``: :func:`format_station` and
:func:`parse_station`.

>>> format_station(1234.5678), format_station(-12.3456), format_station(999.9996)
('1+234.568', '-0+012.346', '1+000.000')
>>> parse_station("1+234.568"), parse_station("-0+012.5")
(1234.568, -12.5)
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import numpy as np

from ..errors import DomainError, EasementError
from ..limits import LIMITS, Limits, shown
from ..validate import finite, finite_column, positive, whole
from ..values import readonly
from .elements import Element, bearing_from_direction

__all__ = [
    "StationedPath",
    "SettingOutRow",
    "format_station",
    "parse_station",
    "COINCIDENT",
    "merge_key_points",
    "table_stations",
    "round_stations",
]

#: Stations closer than this (m) are one setting-out row (of a route and of a single transition alike).
COINCIDENT = 1e-9

_STATION = re.compile(r"^\s*([+-]?)(\d+)\+(\d{3})(\.\d*)?\s*$")
_PLAIN = re.compile(r"^\s*[+-]?(\d+(\.\d*)?|\.\d+)\s*$")


def format_station(station: float, decimals: int = 3) -> str:
    """Station text ``km+mmm.mmm`` of a station in metres, rounded to ``decimals`` decimals of a metre.

    The value is rounded first, so 999.9996 m is ``1+000.000``.  A negative
    station (before the station origin) carries a leading minus sign on the
    whole text: -12.3456 m is ``-0+012.346``; a value that rounds to zero has
    no sign.

    >>> format_station(0.0), format_station(120.0, 0), format_station(-1234.5, 1)
    ('0+000.000', '0+120', '-1+234.5')
    """
    # A finite float and a whole number of decimals in range (every call of a route's report) skip the checks.
    if not (type(station) is float and -math.inf < station < math.inf and type(decimals) is int
            and 0 <= decimals <= 9):
        station = finite("station", station, "m")
        decimals = whole("decimals", decimals, 0, 9)
    text = f"{abs(station):.{decimals}f}"
    integral, _, fraction = text.partition(".")
    km, metres = divmod(int(integral), 1000)
    sign = "-" if station < 0 and text.strip("0.") else ""
    return f"{sign}{km}+{metres:03d}" + (f".{fraction}" if decimals else "")


def parse_station(text: str) -> float:
    """Station in metres of a text ``km+mmm.mmm`` (or a plain number of metres).

    The part after ``+`` has exactly three digits before an optional decimal
    point; a leading ``-`` makes the whole station negative (as
    :func:`format_station` writes it).

    >>> parse_station("12+000"), parse_station(" 0+005.25 "), parse_station("1500.5")
    (12000.0, 5.25, 1500.5)
    """
    if not isinstance(text, str):
        raise EasementError(f"station text = {text!r} must be a string like '1+234.567'")
    match = _STATION.match(text)
    if match:
        sign, km, metres, fraction = match.groups()
        value = int(km) * 1000 + float(metres + (fraction or ""))
        return -value if sign == "-" else value
    if _PLAIN.match(text):
        return float(text)
    raise EasementError(
        f"station text = {text!r} is not a station; write km+mmm.mmm (three digits after '+', "
        "for example '1+234.567' or '-0+012.5') or a number of metres"
    )


class SettingOutRow(NamedTuple):
    """One row of a setting-out table.

    Attributes
    ----------
    station : float
        m.
    label : str
        Key point labels joined with ``/`` (``TS``, ``SC``, ``E``, …), or ``""``
        for a regular station.
    easting, northing : float
        Map coordinates on the alignment, m.
    bearing : float
        Tangent bearing, degrees clockwise from grid north, [0, 360).
    curvature : float
        Signed curvature, 1/m (positive turning left); at a joint, that of the
        element starting there.
    radius : float
        Signed radius 1/κ, m; ``inf`` where κ = 0.
    offset_points : ndarray, shape ``(k, 2)``
        Map points at the requested offsets (left +), in their order, m.
    """

    station: float
    label: str
    easting: float
    northing: float
    bearing: float
    curvature: float
    radius: float
    offset_points: np.ndarray


def merge_key_points(entries, rank=None) -> list[tuple[float, str]]:
    """Key points ``(station, label)`` as the rows of a setting-out table: coinciding ones are one.

    ``entries`` are in order of station.  A point within :data:`COINCIDENT`
    of the first station of the row before it joins that row (a label once);
    a row's labels are joined by ``/``, in the order met or, with ``rank``
    (label → number), in that order.  The one rule for a route
    (:meth:`HorizontalAlignment.setting_out`) and for a single transition
    (:func:`easement.io.setting_out.setting_out_rows`).

    >>> merge_key_points([(0.0, "POB"), (10.0, "KNOT"), (10.0 + 1e-12, "E"), (20.0, "POE")],
    ...                  rank={"POB": 0, "I": 1, "E": 2, "KNOT": 3, "POE": 4})
    [(0.0, 'POB'), (10.0, 'E/KNOT'), (20.0, 'POE')]
    """
    merged: list[list] = []
    for station, label in entries:
        if merged and station - merged[-1][0] <= COINCIDENT:
            if label not in merged[-1][1]:
                merged[-1][1].append(label)
        else:
            merged.append([station, [label]])
    if rank is not None:
        for m in merged:
            m[1].sort(key=rank.__getitem__)
    return [(station, "/".join(labels)) for station, labels in merged]


def table_stations(keys, regular: np.ndarray) -> tuple[np.ndarray, list[str], np.ndarray, np.ndarray]:
    """The stations of a setting-out table: the key points ``keys`` and the ``regular`` stations off them.

    ``keys`` are ``(station, label)`` rows, one per key station (as
    :func:`merge_key_points` gives them); a regular station within
    :data:`COINCIDENT` of one of them is that key point's row and is left out.

    Returns
    -------
    stations : ndarray
        Sorted (stable: a key point before a regular station at the same station).
    labels : list of str
        The rows' labels, ``""`` for a regular station.
    order : ndarray of int
        ``stations = concatenate([key stations, kept])[order]``, to put
        values computed for the key points and the kept stations in the table's order.
    kept : ndarray
        The regular stations kept, in their order.
    """
    key_stations = np.array([k[0] for k in keys], dtype=float)
    regular = np.asarray(regular, dtype=float)
    if regular.size and key_stations.size:
        # The key stations on either side of each regular one (sorted): O((m + k) log k), not an m x k array.
        ordered = np.sort(key_stations)
        at = np.searchsorted(ordered, regular)
        near = np.zeros(regular.shape, dtype=bool)
        for side in (at - 1, at):
            inside = (side >= 0) & (side < ordered.size)
            near[inside] |= np.abs(regular[inside] - ordered[side[inside]]) <= COINCIDENT
        regular = regular[~near]
    stations = np.concatenate([key_stations, regular])
    labels = [k[1] for k in keys] + [""] * regular.size
    order = np.argsort(stations, kind="stable")
    return stations[order], [labels[i] for i in order.tolist()], order, regular


@dataclass(frozen=True, eq=False, repr=False)
class StationedPath:
    """A chain of elements joined end to end, stationed by arc length from ``start_station``.

    Parameters
    ----------
    geometry : sequence of Element
        The elements in the direction of travel; each should start where the
        previous one ends (a layout such as
        :meth:`~easement.alignment.horizontal.HorizontalAlignment.from_pis`
        makes sure of it; this class does not re-check).
    start_station : float
        Station of the start point, m (default 0).

    >>> from easement.alignment.elements import Line
    >>> path = StationedPath((Line((0.0, 0.0), 0.0, 100.0), Line((100.0, 0.0), np.pi / 2, 50.0)), 1000.0)
    >>> path.end_station, path.point(1120.0).tolist()
    (1150.0, [100.0, 20.0])
    >>> [float(v) for v in path.station_offset([[40.0, 3.0], [101.0, 30.0]])[1]]
    [3.0, -1.0]
    """

    geometry: tuple
    start_station: float = 0.0

    def __post_init__(self):
        geometry = tuple(self.geometry)
        if not geometry:
            raise EasementError("a stationed path needs at least one element")
        for i, element in enumerate(geometry):
            if not isinstance(element, Element):
                raise EasementError(f"geometry[{i}] is a {type(element).__name__}, not an alignment element")
        object.__setattr__(self, "geometry", geometry)
        object.__setattr__(self, "start_station", finite("start_station", self.start_station, "m"))

    def __repr__(self) -> str:
        kinds = ", ".join(e.kind for e in self.geometry)
        return f"StationedPath([{kinds}], {format_station(self.start_station)} to {format_station(self.end_station)})"

    # -------------------------------------------------------------- lengths
    @cached_property
    def element_lengths(self) -> np.ndarray:
        """Lengths of the elements, ``(n,)``, m."""
        return readonly(np.array([e.length for e in self.geometry], dtype=float))

    @cached_property
    def element_stations(self) -> np.ndarray:
        """Stations of the element starts and of the end, ``(n + 1,)``, m."""
        return readonly(self.start_station + np.concatenate([[0.0], np.cumsum(self.element_lengths)]))

    @cached_property
    def length(self) -> float:
        """Total arc length, m (the sum of the element lengths)."""
        return float(sum(self.element_lengths.tolist()))

    @property
    def end_station(self) -> float:
        """Station of the end point, m."""
        return float(self.element_stations[-1])

    # ------------------------------------------------------------- locating
    def _stations(self, station) -> np.ndarray:
        st = finite_column("station", station, "m", DomainError)  # station[i] named; a str or bool is no station
        lo, hi = self.start_station, self.end_station
        if st.size and (st.min() < lo or st.max() > hi):
            bad = st.min() if st.min() < lo else st.max()
            raise DomainError(
                f"station = {float(bad)!r} m ({format_station(float(bad))}) is outside the alignment "
                f"[{lo!r}, {hi!r}] m ({format_station(lo)} to {format_station(hi)})"
            )
        return st

    def locate(self, station):
        """Element index and local arc length of each station.

        At a joint, the element that starts there; at the end station, the last
        element.  Returns ``(index, s)``: integer and float arrays of the
        stations' shape (s in m).
        """
        st = self._stations(station)
        return self._locate(st)

    def _locate(self, st: np.ndarray):
        starts = self.element_stations
        index = np.clip(np.searchsorted(starts, st, side="right") - 1, 0, len(self.geometry) - 1)
        s = np.clip(st - starts[index], 0.0, self.element_lengths[index])
        return index, s

    def _evaluate(self, station, method: str, trailing: tuple = ()) -> np.ndarray:
        st = self._stations(station)
        index, s = self._locate(st)
        flat_index, flat_s = index.reshape(-1), s.reshape(-1)
        out = np.empty((flat_index.size,) + trailing)
        # One call per element that holds stations, on its run of the stations sorted by element:
        # O(m log m + elements hit) for m stations, never m times the number of elements.
        order = np.argsort(flat_index, kind="stable")
        sorted_index = flat_index[order]
        cuts = np.flatnonzero(np.diff(sorted_index)) + 1
        for run in np.split(order, cuts) if order.size else ():
            out[run] = getattr(self.geometry[int(flat_index[run[0]])], method)(flat_s[run])
        return out.reshape(st.shape + trailing)

    # ------------------------------------------------------ station queries
    def point(self, station) -> np.ndarray:
        """Map points ``(…, 2)`` (easting, northing, m) at ``station`` (m)."""
        return self._evaluate(station, "point", (2,))

    def direction(self, station):
        """Tangent direction at ``station``, radians counter-clockwise from east, in (−π, π]."""
        phi = self._evaluate(station, "direction")
        return (np.pi - np.mod(np.pi - phi, 2.0 * np.pi))[()]

    def bearing(self, station):
        """Tangent bearing at ``station``, degrees clockwise from grid north, in [0, 360)."""
        return bearing_from_direction(self._evaluate(station, "direction"))

    def curvature(self, station):
        """Signed curvature at ``station``, 1/m (positive where the alignment turns left)."""
        return self._evaluate(station, "curvature")[()]

    def radius(self, station):
        """Signed radius 1/κ at ``station``, m (``inf`` where κ = 0)."""
        k = np.asarray(self.curvature(station))
        with np.errstate(divide="ignore"):
            return np.where(k == 0, np.inf, 1.0 / np.where(k == 0, 1.0, k))[()]

    def curvature_rate(self, station):
        """dκ/ds at ``station``, 1/m² (along the direction of travel)."""
        return self._evaluate(station, "curvature_rate")[()]

    def offset_point(self, station, offset) -> np.ndarray:
        """Map points ``offset`` m off the alignment at ``station`` (m): left of the direction of travel +, right −.

        ``station`` and ``offset`` broadcast against each other; the result has
        their broadcast shape plus ``(2,)``.
        """
        off = finite_column("offset", offset, "m (left +, right -)")
        st = self._stations(station)
        st, off = np.broadcast_arrays(st, off)
        p = self.point(st)
        phi = self._evaluate(st, "direction")
        normal = np.stack([-np.sin(phi), np.cos(phi)], axis=-1)
        return p + off[..., None] * normal

    def station_offset(self, points):
        """Station and signed offset of the nearest point of the alignment to each map point.

        Parameters
        ----------
        points : array, shape ``(2,)`` or ``(…, 2)``
            (easting, northing), m.

        Returns
        -------
        station, offset : arrays, shape ``(…)``
            Station of the nearest point (m) and the offset (m, left +, right −):
            the component of ``point − foot`` along the left normal there.  For
            a point whose nearest point is not an end of the alignment that is
            ± its distance; a point beyond an end gets the end station and its
            offset from the end tangent.

        Notes
        -----
        Each element finds its nearest point (lines and arcs in closed form,
        transitions by a safeguarded Newton iteration on the stationarity
        condition from the best of 16 samples per polynomial span, to 1e-13 of
        Δ); the nearest of them wins (the earlier element on a tie).  On a
        transition the result is the global nearest point for every point
        within the curve's radius of curvature of it, which is what setting
        out needs; the tests check 1e-6 m round trips.
        """
        p = finite_column("points", points, "m")
        if p.shape[-1:] != (2,):
            raise EasementError(f"points must be finite (easting, northing) pairs of shape (2,) or (m, 2), got shape "
                                f"{p.shape}", field="points", value=points)
        shape = p.shape[:-1]
        flat = p.reshape(-1, 2)
        best = np.full(len(flat), np.inf)
        station = np.zeros(len(flat))
        offset = np.zeros(len(flat))
        for i, element in enumerate(self.geometry):
            s, foot, phi = element.project(flat)
            d = flat - foot
            dist = np.hypot(d[:, 0], d[:, 1])
            better = dist < best
            best = np.where(better, dist, best)
            station = np.where(better, self.element_stations[i] + s, station)
            offset = np.where(better, -np.sin(phi) * d[:, 0] + np.cos(phi) * d[:, 1], offset)
        station = np.clip(station, self.start_station, self.end_station)
        return station.reshape(shape)[()], offset.reshape(shape)[()]

    # ----------------------------------------------------- regular stations
    def regular_stations(self, interval: float, limits: Limits = LIMITS) -> np.ndarray:
        """Every whole multiple of ``interval`` (m, > 0) strictly between the start and end stations.

        Round chainages, as set out in the field: with ``start_station = 1003.2``
        and ``interval = 10`` they are 1010, 1020, …  More than
        ``limits.max_rows`` of them is an error, raised before anything is
        allocated.
        """
        return round_stations(self.start_station, self.end_station, interval, limits)


def round_stations(start: float, end: float, interval: float, limits: Limits = LIMITS) -> np.ndarray:
    """Every whole multiple of ``interval`` (m, > 0) strictly between stations ``start`` and ``end`` (m).

    The one rule of a setting-out table's regular rows, for a route
    (:meth:`StationedPath.regular_stations`) and a single transition
    (:func:`easement.io.csv.curve.setting_out_rows`).  Points within
    :data:`COINCIDENT` of an end are left to the end's row.  The count is
    checked in floating point before anything is allocated, so that no
    interval, however small, makes a huge integer or array: more than
    ``limits.max_rows`` is an :class:`~easement.errors.EasementError` at
    ``interval``.

    >>> round_stations(1003.2, 1041.0, 10.0).tolist()
    [1010.0, 1020.0, 1030.0, 1040.0]
    """
    interval = positive("interval", interval, "m")
    length = end - start
    estimate = length / interval

    def too_many(count: str) -> EasementError:
        return EasementError(
            f"interval = {shown(interval)} m gives {count} stations on {length:.3f} m; at most "
            f"{limits.max_rows} rows are allowed (max_rows): use a larger interval, at least "
            f"{length / limits.max_rows:.6g} m", field="interval", value=interval
        )

    if not estimate <= limits.max_rows + 1:
        raise too_many(f"about {estimate:.6g}" if math.isfinite(estimate) else "too many")
    ends = (start / interval, end / interval)
    if not all(math.isfinite(e) for e in ends):
        raise EasementError(f"interval = {shown(interval)} m is too small for stations of "
                            f"{shown(max(abs(start), abs(end)))} m; at most "
                            f"{limits.max_rows} rows are allowed (max_rows): use a larger interval",
                            field="interval", value=interval)
    first, last = math.floor(ends[0]) + 1, math.ceil(ends[1]) - 1
    if last - first + 1 > limits.max_rows:
        raise too_many(f"{last - first + 1}")
    values = (float(first) + np.arange(max(0, last - first + 1), dtype=float)) * interval
    return values[(values > start + COINCIDENT) & (values < end - COINCIDENT)]
