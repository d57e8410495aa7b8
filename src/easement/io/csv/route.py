r"""The setting-out table of a whole route, as rows or as a CSV file (:mod:`easement.io.csv`).

A row for every whole multiple of ``interval`` metres of station strictly
between the start and end of the route (round chainages), and one for every
key point: the horizontal ones (``POB``, ``TS``, ``SC``, ``CS``, ``ST``,
``PC``, ``PT``, ``E``, ``I``, ``POE``) and, with a profile, the vertical
ones (``BVC``, ``VPI``, ``EVC``, ``HIGH``, ``LOW``), as
:meth:`~easement.alignment.route.Route.key_stations` lists them: key points
within 1e-9 m are one row with their labels joined by ``/``, and a regular
station on a key point is that key point's row.

Columns (units in the names):

=============================== =====================================================
``station_m``                   station, m
``station``                     the same as text ``km+mmm.mmm``
``label``                       key point labels joined by ``/``, or empty
``easting_m``, ``northing_m``   the point on the alignment, m
``bearing_deg``                 tangent bearing, degrees clockwise from grid north, [0, 360)
``curvature_per_m``             signed curvature, 1/m (positive turning left); at a
                                joint, that of the element starting there
``radius_m``                    signed radius 1/κ, m; ``inf`` on a line
``elevation_m``                 elevation on the profile, m (only with a profile)
``grade_percent``               grade, % (only with a profile; at a grade break,
                                that of the grade starting there)
``superelevation_percent``      e = (z_r - z_l)/(2w), %, positive raising the right edge
                                (only with a superelevation layout; at a joint of
                                its segments, the later one's)
``left_slope_percent``,         each side's cross slope, %, the rise going outwards
``right_slope_percent``         from the axis (normal crown: both -2); with a layout
``cant_m``                      cant, m, signed: right rail minus left rail, + in a left
                                turn (only with a cant layout, docs/cant.md)
``cant_deficiency_m``           cant deficiency at ``speed``, m: + deficiency, − excess
                                (only with a cant layout and a speed)
``offset_left_3.5_easting_m``,  the point 3.5 m left of the alignment (one pair of
``offset_left_3.5_northing_m``  columns per offset, in the order given; ``right``
                                for negative offsets, ``centre`` for 0)
=============================== =====================================================

In the file, lengths, coordinates and elevations have 6 decimals (µm),
bearings 8 decimals of a degree, grades 8 decimals of a percent, curvature
and radius 9 significant digits; :func:`alignment_setting_out_rows` gives
the full doubles.  The file is UTF-8 RFC 4180 CSV (CRLF line ends) with one
header row, written atomically.
"""

from __future__ import annotations

import os

import numpy as np

from ...alignment.cant import cant_quantities
from ...alignment.stationing import format_station, table_stations
from ...errors import EasementError
from ...validate import finite_column, positive
from ..alignment_export import route_parts
from .table import point_columns, write_table

__all__ = ["alignment_setting_out_rows", "write_alignment_csv", "offset_columns", "COLUMNS", "PROFILE_COLUMNS",
           "SUPERELEVATION_COLUMNS", "CANT_COLUMNS"]

#: Columns of every table, in order.
COLUMNS = ("station_m", "station", "label", "easting_m", "northing_m", "bearing_deg", "curvature_per_m", "radius_m")
#: Columns added after the superelevation's with a cant layout (the deficiency only with a speed).
CANT_COLUMNS = ("cant_m", "cant_deficiency_m")
#: Columns added after them when the route has a profile.
PROFILE_COLUMNS = ("elevation_m", "grade_percent")
#: Columns added after those when the route has a superelevation layout (issue 13).
SUPERELEVATION_COLUMNS = ("superelevation_percent", "left_slope_percent", "right_slope_percent")


def _offsets(offsets) -> np.ndarray:
    """The offsets (m, left +, right -) as a float array: a sequence of distinct finite numbers."""
    given = None
    if not isinstance(offsets, (str, bytes)) and hasattr(offsets, "__iter__"):
        given = list(offsets)
    if given is None or any(isinstance(value, (list, tuple, np.ndarray)) for value in given):
        raise EasementError(f"offsets = {offsets!r} must be a sequence of offsets in m (left +, right -)",
                            field="offsets", value=offsets)
    values = finite_column("offsets", given, "m (left +, right -)")
    for i, value in enumerate(values):
        if value in values[:i]:
            raise EasementError(f"offsets[{i}] = {given[i]!r} is given twice; each offset is one pair of columns",
                                field=f"offsets[{i}]", value=given[i])
    return values


def _side(offset: float) -> str:
    if offset == 0.0:
        return "centre_0.0"
    return f"{'left' if offset > 0 else 'right'}_{abs(offset)!r}"


def offset_columns(offset: float) -> tuple[str, str]:
    """The column names of an offset (m, left +): ``('offset_left_3.5_easting_m', 'offset_left_3.5_northing_m')``.

    >>> offset_columns(-3.5), offset_columns(0)
    (('offset_right_3.5_easting_m', 'offset_right_3.5_northing_m'), ('offset_centre_0.0_easting_m', 'offset_centre_0.0_northing_m'))
    """
    side = _side(float(offset))
    return f"offset_{side}_easting_m", f"offset_{side}_northing_m"


def _stations(route, interval: float) -> tuple[np.ndarray, list[str]]:
    """Sorted stations of the table and their labels: the key stations, then the regular ones between them."""
    keys = [(k.station, k.label) for k in route.key_stations()]  # coinciding ones are already one
    # at most LIMITS.max_rows regular stations, checked before allocating
    stations, labels, _, _ = table_stations(keys, route.horizontal.regular_stations(interval))
    return stations, labels


def alignment_setting_out_rows(route, *, interval: float = 20.0, offsets=(),
                               speed: float | None = None) -> list[dict]:
    """The setting-out table of a route as a list of rows (dicts keyed by the column names).

    Parameters
    ----------
    route : Route
        ``horizontal``, ``profile`` (or ``None``), ``name`` and ``key_stations()``
        (:class:`~easement.alignment.route.Route`).
    interval : float
        Spacing of the regular stations, m, > 0.
    offsets : sequence of float
        Offsets in m (left of the direction of travel +, right −), e.g. lane
        and shoulder edges: each adds a pair of columns (:func:`offset_columns`).
    speed : float, optional
        m/s, > 0: the design speed of ``cant_deficiency_m`` (a route with a cant layout).

    Returns
    -------
    list of dict
        Sorted by station; ``station`` and ``label`` are strings, every other
        value a float (``radius_m`` is ``math.inf`` on a line).
    """
    horizontal, profile, _ = route_parts(route)
    interval = positive("interval", interval, "m")
    offsets = _offsets(offsets)
    stations, labels = _stations(route, interval)
    points = horizontal.point(stations)
    bearing = np.atleast_1d(horizontal.bearing(stations))
    kappa = np.atleast_1d(horizontal.curvature(stations))
    if profile is not None:
        elevation = np.atleast_1d(profile.elevation(stations))
        grade = np.atleast_1d(profile.grade_percent(stations))
    layout = route.superelevation
    if layout is not None:
        slopes = dict(zip(SUPERELEVATION_COLUMNS, (100.0 * layout.e(stations), 100.0 * layout.left_slope(stations),
                                                   100.0 * layout.right_slope(stations))))
    cant = _cant_columns(route, stations, speed)
    off = horizontal.offset_point(stations[:, None], offsets[None, :]) if offsets.size else None
    names = [offset_columns(o) for o in offsets]
    rows = []
    for i, station in enumerate(stations):
        row = {"station_m": float(station), "station": format_station(float(station)), "label": labels[i],
               **point_columns(points[i, 0], points[i, 1], bearing[i], kappa[i])}
        if profile is not None:
            row["elevation_m"] = float(elevation[i])
            row["grade_percent"] = float(grade[i])
        if layout is not None:
            row.update((name, float(values[i])) for name, values in slopes.items())
        row.update((name, float(values[i])) for name, values in cant.items())
        for j, (east, north) in enumerate(names):
            row[east] = float(off[i, j, 0])
            row[north] = float(off[i, j, 1])
        rows.append(row)
    return rows


def _cant_columns(route, stations, speed) -> dict:
    """``cant_m`` (and ``cant_deficiency_m`` with a speed) at the stations, for a route with a cant layout."""
    if speed is not None:
        speed = positive("speed", speed, "m/s")
    if route.cant is None:
        return {}
    columns = {"cant_m": route.cant.cant(stations)}
    if speed is not None:
        columns["cant_deficiency_m"] = cant_quantities(route, stations, speed).cant_deficiency
    return columns


def write_alignment_csv(path: str | os.PathLike, route, *, interval: float = 20.0, offsets=(),
                        speed: float | None = None) -> None:
    """Write the setting-out table of a route to a CSV file, atomically.

    The parameters are those of :func:`alignment_setting_out_rows`; the
    columns are :data:`COLUMNS`, then :data:`PROFILE_COLUMNS` with a profile,
    :data:`SUPERELEVATION_COLUMNS` with a superelevation layout, :data:`CANT_COLUMNS` with a cant
    layout, then the offset columns.
    """
    rows = alignment_setting_out_rows(route, interval=interval, offsets=offsets, speed=speed)
    write_table(path, list(rows[0]), rows)
