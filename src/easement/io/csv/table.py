r"""What the setting-out CSV of one transition (:mod:`.curve`) and of a route (:mod:`.route`) share.

The package's internal API: the columns every table has and how a row of
them is made (:func:`point_columns`), the text of each column
(:func:`formatter`: lengths, coordinates and elevations with 6 decimals,
bearings and grades with 8, curvature, radius and z with 9 significant
digits) and the file (:func:`write_table`: UTF-8, RFC 4180 with CRLF line
ends, one header row, written atomically).  Which stations a table has —
the key points, coinciding ones joined, and the regular stations off them —
is :func:`easement.alignment.stationing.merge_key_points` and
:func:`~easement.alignment.stationing.table_stations`, the one rule of both.

>>> point_columns(10.0, 20.0, 90.0, 0.0)
{'easting_m': 10.0, 'northing_m': 20.0, 'bearing_deg': 90.0, 'curvature_per_m': 0.0, 'radius_m': inf}
>>> [formatter(c)(v) for c, v in (("station_m", 1.0), ("bearing_deg", -0.0), ("radius_m", -math.inf))]
['1.000000', '0.00000000', '-inf']
"""

from __future__ import annotations

import csv
import io
import math

from ..atomic import write_bytes

__all__ = ["POINT_COLUMNS", "point_columns", "fixed", "significant", "formatter", "write_table"]

#: The columns of a point on the curve that every table has, in order.
POINT_COLUMNS = ("easting_m", "northing_m", "bearing_deg", "curvature_per_m", "radius_m")


def point_columns(easting: float, northing: float, bearing: float, curvature: float) -> dict:
    """The :data:`POINT_COLUMNS` of one row: map point (m), bearing (degrees), curvature (1/m) and radius 1/κ (m,
    ``inf`` where κ = 0)."""
    curvature = float(curvature)
    return {"easting_m": float(easting), "northing_m": float(northing), "bearing_deg": float(bearing),
            "curvature_per_m": curvature, "radius_m": math.inf if curvature == 0 else 1.0 / curvature}


def fixed(value: float, decimals: int) -> str:
    """``value`` with ``decimals`` decimals, without the sign of a negative zero."""
    text = f"{value:.{decimals}f}"
    return text[1:] if text.startswith("-") and not text.strip("-0.") else text


def significant(value: float) -> str:
    """``value`` with 9 significant digits; ``inf``/``-inf`` for the infinities."""
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return f"{value:.9g}"


def _fixed6(value: float) -> str:
    return fixed(value, 6)


def _fixed8(value: float) -> str:
    return fixed(value, 8)


_TEXT = {"station": str, "label": str, "curvature_per_m": significant, "radius_m": significant,
         "z_m_per_s3": significant, "bearing_deg": _fixed8, "grade_percent": _fixed8}


def formatter(column: str):
    """The function that writes a value of ``column`` as text (6 decimals unless the column says otherwise)."""
    return _TEXT.get(column, _fixed6)


def write_table(path, columns, rows) -> None:
    """Write ``rows`` (dicts with every one of ``columns``) as a CSV file of those columns, atomically."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\r\n")
    writer.writerow(columns)
    cells = [list(map(formatter(c), [row[c] for row in rows])) for c in columns]  # one formatter per column
    writer.writerows(zip(*cells))
    write_bytes(path, buffer.getvalue().encode("utf-8"))
