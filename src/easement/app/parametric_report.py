r"""The summary of a general (also rational) planar B-spline read from a file: a JSON-ready dict and text.

What ``easement analyze`` prints for a curve that is not the graph of a
polynomial in any frame (:class:`~easement.parametric.ParametricCurve`); the
units, radii and the comfort block are those of the transition's summary
(:mod:`easement.app.design_report`).
"""

from __future__ import annotations

import math

from ..errors import EasementError
from ..parametric import ParametricCurve
from ..units import ms_to_kmh
from ..validate import positive, speed as _speed_value
from .design_report import abs_radius, comfort_lines, metres, radius_value

__all__ = ["summarize_parametric", "format_parametric"]


def summarize_parametric(curve: ParametricCurve, speed: float, comfort_limit: float) -> dict:
    """The JSON-ready summary of a parametric curve at ``speed`` (m/s) against ``comfort_limit`` (m/s³).

    Keys (units m, 1/m, degrees, m/s, m/s³; ``t`` is the parameter normalised
    to [0, 1], ``station`` the arc length from the start, ``point`` the map
    point ``[easting, northing]``):

    ``kind`` (``"parametric"``), ``source``, ``degree``, ``rational``,
    ``knots`` (normalised full vector), ``weights``, ``control_points``
    (``[[E, N], ...]``), ``length``, ``start`` and ``end`` (``{point, bearing,
    curvature, radius}``), ``min_abs_radius`` (``{t, station, point, radius,
    curvature}``), ``max_abs_z`` (``{t, station, point, z}``), ``speed``,
    ``speed_kmh``, ``comfort_limit``, ``exceeds_comfort_limit``,
    ``inflections`` (``[{t, station, point}]``), ``curvature_extrema``
    (``[{t, station, point, curvature, radius, kind}]``), ``tangent_breaks``
    (``[{t, station, point, angle}]``: corners at knots, degrees counter-clockwise,
    see :meth:`ParametricCurve.tangent_breaks`).  Infinite radii are
    the string ``"inf"``; every other number is a finite float.
    """
    if not isinstance(curve, ParametricCurve):
        raise EasementError(f"summarize_parametric() needs a ParametricCurve, got {type(curve).__name__}")
    limit = positive("comfort_limit", comfort_limit, "m/s^3", unit_with_value=True)
    v = _speed_value(speed)
    z_t, z = curve.max_abs_z(v)
    k_t, k = curve.max_abs_curvature()

    def where(t) -> dict:
        e, n = curve.point(t)
        return {"t": float(t), "station": float(curve.station(t)), "point": [float(e), float(n)]}

    def end(t) -> dict:
        e, n = curve.point(t)
        kappa = float(curve.curvature(t))
        return {"point": [float(e), float(n)], "bearing": float(curve.bearing(t)),
                "curvature": kappa, "radius": radius_value(kappa)}

    summary = {
        "kind": "parametric",
        "source": curve.source,
        "degree": curve.degree,
        "rational": bool(curve.rational),
        "knots": [float(t) for t in curve.knots],
        "weights": [float(w) for w in curve.weights],
        "control_points": [[float(e), float(n)] for e, n in curve.control_points],
        "length": curve.length(),
        "start": end(0.0),
        "end": end(1.0),
        "min_abs_radius": {**where(k_t), "radius": radius_value(k), "curvature": k},
        "max_abs_z": {**where(z_t), "z": z},
        "speed": v,
        "speed_kmh": ms_to_kmh(v),
        "comfort_limit": limit,
        "exceeds_comfort_limit": bool(abs(z) > limit),
        "inflections": [where(t) for t in curve.inflections()],
        "curvature_extrema": [
            {**where(e.t), "curvature": e.curvature, "radius": radius_value(e.curvature), "kind": e.kind}
            for e in curve.curvature_extrema()
        ],
        "tangent_breaks": [{**where(t), "angle": angle} for t, angle in curve.tangent_breaks()],
    }
    numbers = [summary["length"], k, z] + [x for x in summary["start"].values() if isinstance(x, float)]
    if not all(math.isfinite(x) for x in numbers):
        raise EasementError(f"{curve.source}: the analysis gave a non-finite value; is the curve regular?")
    return summary


def _at(item) -> str:
    e, n = item["point"]
    return f"s = {item['station']:.4f} m (t = {item['t']:.6f}; E {e:.4f}, N {n:.4f})"


def format_parametric(summary: dict) -> str:
    """Fixed-width text report of a :func:`summarize_parametric` result (ASCII, units in headers).

    >>> import math
    >>> from easement.nurbs import SplineData
    >>> arc = SplineData(2, [0, 0, 0, 1, 1, 1], [[100, 0], [100, 100], [0, 100]], [1, math.sqrt(0.5), 1])
    >>> text = format_parametric(summarize_parametric(ParametricCurve(arc), 20.0, 0.5))
    >>> print(text.splitlines()[0])
    Parametric curve: rational B-spline (NURBS), degree 2, 1 span
    """
    s = summary
    spans = sum(1 for a, b in zip(s["knots"][:-1], s["knots"][1:]) if b > a)
    kind = "rational B-spline (NURBS)" if s["rational"] else "polynomial B-spline"
    lines = [
        f"Parametric curve: {kind}, degree {s['degree']}, {spans} span{'s' if spans != 1 else ''}",
        f"  length (m)          {s['length']:14.4f}",
        "  knots (normalised)  " + " ".join(f"{t:.6g}" for t in s["knots"]),
        "",
        "Control points (map)",
        f"  {'k':>3}  {'easting (m)':>16}  {'northing (m)':>16}  {'weight':>10}",
    ]
    lines += [
        f"  {k:>3}  {e:16.4f}  {n:16.4f}  {w:10.6g}"
        for k, ((e, n), w) in enumerate(zip(s["control_points"], s["weights"]))
    ]
    lines += ["", "Ends"]
    for label in ("start", "end"):
        e = s[label]
        lines.append(f"  {label:<6}E {e['point'][0]:.4f}, N {e['point'][1]:.4f}, bearing {e['bearing']:.6f} deg, "
                     f"R = {metres(e['radius'])} m")
    r = s["min_abs_radius"]
    lines += [
        "",
        "Curvature (kappa > 0 turning left)",
        f"  min |R| (m)         {metres(abs_radius(r['radius'])):>14}  at {_at(r)}  (R = {metres(r['radius'])})",
        "  inflections         " + ("; ".join(_at(i) for i in s["inflections"]) or "none"),
    ]
    if s["curvature_extrema"]:
        lines += ["  extrema of signed curvature",
                  f"  {'s (m)':>14}  {'kappa (1/m)':>14}  {'R (m)':>14}  kind"]
        lines += [f"  {e['station']:14.4f}  {e['curvature']:14.6e}  {metres(e['radius']):>14}  {e['kind']}"
                  for e in s["curvature_extrema"]]
    else:
        lines.append("  extrema of signed curvature: none inside the curve")
    for b in s.get("tangent_breaks", []):
        lines.append(f"  CORNER: the tangent turns {b['angle']:+.6f} deg at {_at(b)}")
    lines += comfort_lines(s, _at(s["max_abs_z"]))
    return "\n".join(lines)
