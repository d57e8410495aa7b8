r"""Setting-out tables: stations along a placed transition curve, as rows or CSV.

A setting-out table lists points of the curve by **station** (chainage): the
arc length from the start plus ``start_station``, in metres.  It holds

* the **regular stations**, every whole multiple of ``interval`` strictly
  between the start and end stations (round chainages, as set out in the
  field: with ``start_station = 1003.2`` and ``interval = 10`` they are 1010,
  1020, …), found with :meth:`~easement.curves.TransitionCurve.x_at_station`;
* the **key points**, labelled: ``START`` (x = 0), ``I`` (inflections),
  ``E`` (interior extrema of the signed curvature), ``KNOT`` (interior knots
  of a B-spline) and ``END`` (x = Δ), each at its exact abscissa.

Rows are sorted by station.  Points closer than :data:`COINCIDENT` (1e-9 m of
station) are one row: a regular station on a key point takes the key
point's label, and coinciding key points join their labels with ``/`` (for
example ``E/KNOT``, a curvature extremum on a knot of a cubic spline).

Columns (units in the names):

=================== ==========================================================
``station_m``       station, m
``label``           ``START``, ``I``, ``E``, ``KNOT``, ``END`` or empty
``x_m``, ``y_m``    local coordinates, m
``easting_m``,      map coordinates, m (:meth:`~easement.placement.Placement.to_map`)
``northing_m``
``bearing_deg``     tangent direction, degrees clockwise from grid north, [0, 360)
``curvature_per_m`` signed curvature κ, 1/m (positive: the curve turns left,
                    counter-clockwise, seen in the direction of travel)
``radius_m``        signed radius 1/κ, m; ``inf`` where κ = 0 (at an ``I`` row
                    κ is 0 exactly, by definition)
``z_m_per_s3``      lateral change of acceleration z = v³ dκ/dl (Eq. 16) at the
                    speed v, m/s³; only with a speed.  At an interior knot,
                    where z of a cubic spline jumps, the value just after it.
=================== ==========================================================

In the CSV file lengths and coordinates have 6 decimals (µm), bearings 8
decimals of a degree and curvature, radius and z 9 significant digits; the
rows of :func:`setting_out_rows` carry the full doubles.

>>> from easement.conditions import Conditions, EndCondition
>>> from easement.construct import design
>>> from easement.placement import PlacedCurve
>>> curve = design(Conditions(30.0, EndCondition(y=0.0, angle=0.0, curvature=0.0), EndCondition(y=1.0)))
>>> rows = setting_out_rows(PlacedCurve(curve), interval=10.0)
>>> [(round(r["station_m"], 3), r["label"]) for r in rows]
[(0.0, 'START'), (10.0, ''), (20.0, ''), (30.0, ''), (30.03, 'END')]
"""

from __future__ import annotations

import csv
import io
import math
import numbers
import os

import numpy as np

from ..errors import EasementError
from ..limits import LIMITS, Limits, shown
from ..placement import PlacedCurve
from .atomic import write_bytes

__all__ = ["setting_out_rows", "write_csv", "COLUMNS", "LABELS", "COINCIDENT"]

#: CSV columns in order (``z_m_per_s3`` only with a speed).
COLUMNS = ("station_m", "label", "x_m", "y_m", "easting_m", "northing_m", "bearing_deg",
           "curvature_per_m", "radius_m", "z_m_per_s3")
#: Key point labels, in the order they are joined when points coincide.
LABELS = ("START", "I", "E", "KNOT", "END")
#: Stations closer than this (m) are one row.
COINCIDENT = 1e-9


def _finite(name: str, value, unit: str, positive: bool) -> float:
    number = float(value) if isinstance(value, numbers.Real) else math.nan
    if isinstance(value, bool) or not math.isfinite(number) or (positive and number <= 0):
        need = "a finite number > 0" if positive else "a finite number"
        raise EasementError(f"{name} = {value!r} must be {need} in {unit}")
    return number


def _key_points(placed: PlacedCurve) -> list[tuple[float, str]]:
    curve = placed.curve
    points = [(0.0, "START")]
    points += [(float(x), "I") for x in curve.inflections()]
    points += [(float(e.x), "E") for e in curve.curvature_extrema()]
    points += [(float(x), "KNOT") for x in curve.breakpoints[1:-1]]
    points.append((float(curve.delta), "END"))
    return points


def _regular_stations(interval: float, start: float, length: float, limits: Limits) -> np.ndarray:
    """Regular stations (m from the start point) strictly inside (0, length): every whole multiple of ``interval``.

    The count is checked before anything is allocated (in floating point, so
    that no interval, however small, makes a huge integer or array).
    """
    estimate = length / interval
    if not math.isfinite(start / interval):
        raise EasementError(f"start_station = {shown(start)} m is too far from 0 for interval = {shown(interval)} m: "
                            f"give stations and intervals of a real route")
    first = last = 0
    if estimate <= limits.max_rows + 1:
        first = math.floor(start / interval) + 1
        last = math.ceil((start + length) / interval) - 1
    if estimate > limits.max_rows + 1 or last - first + 1 > limits.max_rows:
        count = (f"{last - first + 1}" if estimate <= limits.max_rows + 1
                 else f"about {estimate:.6g}" if math.isfinite(estimate) else "too many")
        raise EasementError(
            f"interval = {shown(interval)} m gives {count} stations on {length:.3f} m; at most {limits.max_rows} "
            f"rows are written (max_rows): use a larger interval, at least {length / limits.max_rows:.6g} m"
        )
    count = max(0, last - first + 1)
    regular = (float(first) + np.arange(count, dtype=float)) * interval - start
    return regular[(regular > COINCIDENT) & (regular < length - COINCIDENT)]


def setting_out_rows(placed: PlacedCurve, *, interval: float = 10.0, speed: float | None = None,
                     start_station: float = 0.0, limits: Limits = LIMITS) -> list[dict]:
    """The setting-out table of ``placed`` as a list of rows (dicts keyed by :data:`COLUMNS`).

    Parameters
    ----------
    placed : PlacedCurve
    interval : float
        Spacing of the regular stations, m, finite and > 0.
    speed : float, optional
        Design speed v in m/s (> 0) for the ``z_m_per_s3`` column; without it
        the rows have no ``z_m_per_s3`` key.
    start_station : float
        Station of the start point, m (finite).
    limits : Limits
        ``limits.max_rows`` bounds the regular stations (an interval too small
        for the curve's length is refused before any row is made).

    Returns
    -------
    list of dict
        One dict per row, sorted by station: ``label`` a string, every other
        value a float (``radius_m`` is ``math.inf`` where κ = 0).

    Notes
    -----
    The abscissae of all regular stations come from one vectorized inversion
    of the arc length (:meth:`~easement.curves.TransitionCurve.x_at_station`):
    time and memory are O(rows + spans), whatever the curve's length.
    """
    if not isinstance(placed, PlacedCurve):
        raise EasementError(f"placed is a {type(placed).__name__}, not a PlacedCurve")
    interval = _finite("interval", interval, "m", positive=True)
    start = _finite("start_station", start_station, "m", positive=False)
    if speed is not None:
        speed = _finite("speed", speed, "m/s", positive=True)
    curve = placed.curve
    length = curve.length()
    regular = _regular_stations(interval, start, length, limits)

    # Key points (a handful): coinciding ones are one entry with their labels joined.
    order = {label: i for i, label in enumerate(LABELS + ("",))}
    key = _key_points(placed)
    key_x = np.array([x for x, _ in key])
    key_s = np.atleast_1d(curve.station(key_x)).tolist()
    merged: list[list] = []  # [station, x, labels]
    entries = sorted(zip(key_s, key_x.tolist(), [label for _, label in key]), key=lambda e: (e[0], order[e[2]]))
    for s, x, label in entries:
        if merged and s - merged[-1][0] <= COINCIDENT:
            if label not in merged[-1][2]:
                merged[-1][2].append(label)
        else:
            merged.append([s, x, [label]])
    key_s = np.array([m[0] for m in merged])
    # A regular station on a key point is that key point's row.
    at = np.searchsorted(key_s, regular)
    near = np.zeros(regular.shape, dtype=bool)
    for side in (at - 1, at):
        inside = (side >= 0) & (side < key_s.size)
        near[inside] |= np.abs(regular[inside] - key_s[side[inside]]) <= COINCIDENT
    regular = regular[~near]
    regular_x = np.atleast_1d(curve.x_at_station(regular)) if regular.size else np.empty(0)

    stations = np.concatenate([key_s, regular])
    x = np.concatenate([np.array([m[1] for m in merged]), regular_x])
    labels = ["/".join(sorted(m[2], key=order.__getitem__)) for m in merged] + [""] * regular.size
    sequence = np.argsort(stations, kind="stable")
    local = curve.point(x)
    mapped = placed.placement.to_map(local)
    bearing = np.atleast_1d(placed.bearing(x))
    kappa = np.atleast_1d(curve.curvature(x))
    # An inflection is where κ = 0 by definition: report it exactly (not 5e-20 1/m, a radius of 1.9e19 m).
    kappa[[i for i, label in enumerate(labels) if "I" in label.split("/")]] = 0.0
    z = None if speed is None else np.atleast_1d(curve.z(x, speed))
    columns = {
        "station_m": (start + stations).tolist(), "x_m": local[:, 0].tolist(), "y_m": local[:, 1].tolist(),
        "easting_m": mapped[:, 0].tolist(), "northing_m": mapped[:, 1].tolist(), "bearing_deg": bearing.tolist(),
        "curvature_per_m": kappa.tolist(),
    }
    with np.errstate(divide="ignore"):
        columns["radius_m"] = np.where(kappa == 0, math.inf, 1.0 / np.where(kappa == 0, 1.0, kappa)).tolist()
    if z is not None:
        columns["z_m_per_s3"] = z.tolist()
    rows = []
    for i in sequence.tolist():
        row = {"station_m": columns["station_m"][i], "label": labels[i]}
        row.update((name, values[i]) for name, values in columns.items())
        rows.append(row)
    return rows


def _fixed(value: float, decimals: int) -> str:
    text = f"{value:.{decimals}f}"
    return text[1:] if text.startswith("-") and not text.strip("-0.") else text


def _significant(value: float) -> str:
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return f"{value:.9g}"


_FORMATS = {
    "station_m": lambda v: _fixed(v, 6), "x_m": lambda v: _fixed(v, 6), "y_m": lambda v: _fixed(v, 6),
    "easting_m": lambda v: _fixed(v, 6), "northing_m": lambda v: _fixed(v, 6),
    "bearing_deg": lambda v: _fixed(v, 8), "curvature_per_m": _significant, "radius_m": _significant,
    "z_m_per_s3": _significant, "label": str,
}


def write_csv(path: str | os.PathLike, placed: PlacedCurve, *, interval: float = 10.0,
              speed: float | None = None, start_station: float = 0.0, limits: Limits = LIMITS) -> None:
    """Write the setting-out table of ``placed`` to a CSV file, atomically.

    The parameters are those of :func:`setting_out_rows`.  The file is UTF-8,
    comma-separated with CRLF line ends (RFC 4180), one header row of the
    column names (:data:`COLUMNS`, without ``z_m_per_s3`` when ``speed`` is
    ``None``) and one row per station.
    """
    rows = setting_out_rows(placed, interval=interval, speed=speed, start_station=start_station, limits=limits)
    columns = [c for c in COLUMNS if speed is not None or c != "z_m_per_s3"]
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\r\n")
    writer.writerow(columns)
    cells = [[_FORMATS[c](row[c]) for row in rows] for c in columns]  # column by column: one formatter per list
    writer.writerows(zip(*cells))
    write_bytes(path, buffer.getvalue().encode("utf-8"))
