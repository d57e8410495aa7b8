r"""A designed transition curve as a JSON-ready summary and as a text report.

:func:`summarize` collects what an engineer checks — geometry, length, the
smallest radius, the largest lateral change of acceleration :math:`z = v^3\,
d\kappa/dl` (Eq. 16) against a comfort limit, inflections and curvature
extrema, and Kobryń's power form — as plain floats, strings, lists and dicts;
:func:`format_summary` prints that summary as fixed-width text.

Summary keys (units: m, 1/m, m/s, m/s³; abscissae x in the local frame):

==========================  ===============================================================
``form``                    ``"bezier"`` or ``"bspline"``
``degree``                  int
``case``                    the paper's case letter, or ``null``
``delta``                   Δ, m
``conditions``              ``{start: {...}, end: {...}}``: the imposed quantities only, from
                            ``y`` (m), ``angle`` (degrees), ``curvature`` (1/m) with
                            ``radius`` (m or ``"inf"``), ``curvature_rate`` (1/m²);
                            ``null`` for a curve not designed from conditions
``knots``                   full clamped knot vector on [0, 1] (end knots ``degree + 1`` times)
``paper_knots``             the knot vector in the paper's notation (end knots ``degree`` times)
``control_points``          ``[[x, y], ...]``, m
``length``                  arc length, m
``min_abs_radius``          ``{x, radius, curvature}``: where \|κ\| is largest; ``radius``
                            is ``"inf"`` for a straight curve (κ = 0 everywhere)
``max_abs_z``               ``{x, z}``: where \|z\| is largest, z signed, m/s³
``speed``, ``speed_kmh``    design speed, m/s and km/h
``comfort_limit``           m/s³
``exceeds_comfort_limit``   ``abs(max_abs_z.z) > comfort_limit``
``inflections``             ``[x, ...]``
``curvature_extrema``       ``[{x, curvature, radius, kind}]``, kind ``"max"`` or ``"min"``
                            of the signed κ; ``radius`` is ``"inf"`` where κ = 0
``power_coefficients``      ``[{x_start, x_end, coefficients: [c0, ..., cn]}]`` per span:
                            :math:`y = \sum_j c_j x^j` in the local-frame x (not shifted)
==========================  ===============================================================

Infinite radii are the string ``"inf"`` — the spelling the spec files accept
for ``radius`` — so that the summary is strict JSON.

>>> from easement.conditions import Conditions, EndCondition
>>> from easement.construct import design
>>> curve = design(Conditions(100.0, EndCondition(y=0.0, angle=0.0), EndCondition(y=0.0)))
>>> s = summarize(curve, speed=20.0, comfort_limit=0.5)
>>> s["control_points"], s["min_abs_radius"]["radius"], s["exceeds_comfort_limit"]
([[0.0, 0.0], [50.0, 0.0], [100.0, 0.0]], 'inf', False)
"""

from __future__ import annotations

import math
import weakref

import numpy as np

from ..conditions import Conditions
from ..curves import TransitionCurve, search_together
from ..errors import EasementError
from ..units import ms_to_kmh
from ..validate import positive

__all__ = ["summarize", "format_summary", "analyse_together", "radius_value", "metres", "abs_radius"]


def radius_value(curvature: float):
    """The signed radius 1/κ in m as a summary gives it: ``"inf"`` where 1/κ is not a finite double (κ = 0 or
    subnormal), the spelling the spec files accept, so that a summary is strict JSON.

    >>> radius_value(-0.002), radius_value(0.0), radius_value(5e-324)
    (-500.0, 'inf', 'inf')
    """
    if curvature == 0:
        return "inf"
    radius = 1.0 / curvature
    return radius if math.isfinite(radius) else "inf"


def comfort_lines(summary: dict, where: str) -> list[str]:
    """The comfort block of a summary's text: the speed, max |z| (found ``where``) and the limit's verdict."""
    z = summary["max_abs_z"]
    verdict = "EXCEEDS" if summary["exceeds_comfort_limit"] else "PASS"
    return [
        "",
        f"Comfort at v = {summary['speed']:.4f} m/s ({summary['speed_kmh']:.1f} km/h)",
        f"  max |z| (m/s^3)     {abs(z['z']):14.4f}  at {where}  (z = {z['z']:.4f})",
        f"  limit (m/s^3)       {summary['comfort_limit']:14.4f}  {verdict}",
    ]


def _end(end) -> dict:
    out = {name: float(getattr(end, name)) for name in end.given}
    if "curvature" in out:
        out["radius"] = radius_value(out["curvature"]) if end.given_radius is None else float(end.given_radius)
    return out


#: What :func:`analyse_together` found for :func:`summarize`, per curve: ``{"curvature": (x, κ), "z": {v: (x, z)}}``.
_FOUND: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def analyse_together(curves, speeds=None) -> None:
    """Analyse many curves in one search, each result kept as the curve's own, before they are summarized.

    A curve finds its inflections, curvature extrema and the zeros of dz/dx
    once, in one root search (:func:`easement.piecewise.shape_and_z_roots`),
    the larger part of :func:`summarize`'s time, then its max |κ| and max |z|
    from them.  Here the curves of one degree and span count not analysed yet
    are stacked into one store and analysed together (as a route's transitions
    are: :func:`easement.alignment.transition.analyse_curves`), and each curve
    keeps its rows of the results, bit for bit what it finds alone (the search
    and the candidates are row by row), for one search instead of one per curve.
    ``speeds`` (m/s, one per curve) gives each curve's max |z| at its speed
    too, which :func:`summarize` at that speed takes.  A curve alone in its
    group, or in a group whose analysis fails, analyses itself when asked.

    >>> from easement.conditions import Conditions, EndCondition
    >>> from easement.construct import design
    >>> def made(r):
    ...     return design(Conditions(100.0, EndCondition(y=0.0, angle=0.0, curvature=0.0),
    ...                              EndCondition(y=2.0, angle=2.0, curvature=1 / r)))
    >>> together = [made(r) for r in (300.0, 500.0)]
    >>> analyse_together(together, speeds=[20.0, 25.0])
    >>> [summarize(c, v, 0.5) == summarize(made(r), v, 0.5) for c, r, v in zip(together, (300.0, 500.0), (20.0, 25.0))]
    [True, True]
    """
    from .. import piecewise

    curves = list(curves)
    speeds = [None] * len(curves) if speeds is None else list(speeds)
    groups: dict = {}
    for curve, speed in zip(curves, speeds):
        if not (isinstance(curve, TransitionCurve) and curve.shape_searched):  # others meet their own error
            groups.setdefault((curve.degree, curve.breakpoints.size), []).append((curve, speed))
    for members in groups.values():
        if len(members) < 2:
            continue
        try:
            pieces, found = search_together([curve for curve, _ in members])  # each curve keeps its rows
            kept = [{"curvature": xk, "z": {}} for xk in
                    zip(*(v.tolist() for v in piecewise.max_abs_curvature(pieces, extrema=found.shape.extrema)))]
            _max_abs_z(pieces, found.z_roots, [speed for _, speed in members], kept)
        except Exception:  # each curve analyses itself, and meets its own error there
            continue
        for row, (curve, _) in enumerate(members):
            _FOUND[curve] = kept[row]


def _max_abs_z(pieces, z_roots, speeds, kept) -> None:
    """Put the max |z| of each row at its speed (one batched call per speed) in ``kept[row]["z"]``."""
    from .. import piecewise
    from ..validate import speed as valid_speed

    roots, where = z_roots
    rows: dict = {}
    for row, speed in enumerate(speeds):
        try:
            speed = valid_speed(speed)
        except EasementError:  # no speed, or one the curve refuses itself: its summary says why
            continue
        if speed != 0:  # (0 and -0.0 would share a key; z = 0 is found alone at once)
            rows.setdefault(speed, []).append(row)
    for speed, members in rows.items():
        mask = np.isin(where, members)
        xz, z = piecewise.max_abs_z(pieces, speed, curves=members, z_roots=(roots[mask], where[mask]))
        for row in members:
            kept[row]["z"][speed] = (float(xz[row]), float(z[row]))


def summarize(curve: TransitionCurve, speed: float, comfort_limit: float) -> dict:
    """The JSON-ready summary of ``curve`` at ``speed`` (m/s) against ``comfort_limit`` (m/s³).

    See the module docstring for the keys.  Every number is a Python float
    (or int for ``degree``); nothing is NaN or infinite.
    """
    limit = positive("comfort_limit", comfort_limit, "m/s^3", unit_with_value=True)
    kept = _FOUND.get(curve, {"curvature": None, "z": {}})  # what analyse_together found for it
    if type(speed) is float and speed in kept["z"]:
        z_x, z = kept["z"][speed]
    else:
        z_x, z = curve.max_abs_z(speed)  # validates the speed
    k_x, k = kept["curvature"] or curve.max_abs_curvature()
    conditions = curve.conditions if isinstance(curve.conditions, Conditions) else None
    return {
        "form": curve.form,
        "degree": int(curve.degree),
        "case": None if conditions is None else conditions.case,
        "delta": float(curve.delta),
        "conditions": None if conditions is None else {
            "start": _end(conditions.start), "end": _end(conditions.end)
        },
        # float64 arrays: tolist() gives each entry's Python float, the same as float() of it, at once.
        "knots": np.asarray(curve.knots, dtype=float).tolist(),
        "paper_knots": np.asarray(curve.paper_knots, dtype=float).tolist(),
        "control_points": np.asarray(curve.control_points, dtype=float).tolist(),
        "length": float(curve.length()),
        "min_abs_radius": {"x": k_x, "radius": radius_value(k), "curvature": k},
        "max_abs_z": {"x": z_x, "z": z},
        "speed": float(speed),
        "speed_kmh": ms_to_kmh(float(speed)),
        "comfort_limit": limit,
        "exceeds_comfort_limit": bool(abs(z) > limit),
        "inflections": np.asarray(curve.inflections(), dtype=float).tolist(),
        "curvature_extrema": [
            {"x": e.x, "curvature": e.curvature, "radius": radius_value(e.curvature), "kind": e.kind}
            for e in curve.curvature_extrema()
        ],
        "power_coefficients": [
            {"x_start": a, "x_end": b, "coefficients": row}
            for a, b, row in zip(np.asarray(curve.breakpoints[:-1], dtype=float).tolist(),
                                 np.asarray(curve.breakpoints[1:], dtype=float).tolist(),
                                 np.asarray(curve.power_coefficients(), dtype=float).tolist())
        ],
    }


def metres(value) -> str:
    """A length or radius of a summary (m, or ``"inf"``) as a report prints it: four decimals, or ``inf``.

    >>> metres(-500.0), metres("inf")
    ('-500.0000', 'inf')
    """
    return "inf" if value == "inf" else f"{value:.4f}"


def abs_radius(radius):
    """The magnitude of a summary's signed radius (m, or ``"inf"``, which stays ``"inf"``).

    >>> abs_radius(-500.0), abs_radius("inf")
    (500.0, 'inf')
    """
    return radius if radius == "inf" else abs(radius)


def _knots(values) -> str:
    return " ".join(f"{t:.6g}" for t in values)


def format_summary(summary: dict) -> str:
    """Fixed-width text report of a :func:`summarize` result (ASCII, units in headers).

    >>> from easement.conditions import Conditions, EndCondition
    >>> from easement.construct import design
    >>> curve = design(Conditions(100.0, EndCondition(y=0.0, angle=0.0), EndCondition(y=0.0)))
    >>> print(format_summary(summarize(curve, 20.0, 0.5)).splitlines()[0])
    Transition curve: bezier, degree 2
    """
    s = summary
    case = f", case {s['case']}" if s.get("case") else ""
    lines = [f"Transition curve: {s['form']}, degree {s['degree']}{case}"]
    lines += [
        f"  delta (m)           {s['delta']:14.4f}",
        f"  length (m)          {s['length']:14.4f}",
        f"  knots (full)        {_knots(s['knots'])}",
        f"  knots (paper)       {_knots(s['paper_knots'])}",
    ]
    if s.get("conditions"):
        lines += ["", "Conditions"]
        for label in ("start", "end"):
            given = s["conditions"][label]
            parts = []
            if "y" in given:
                parts.append(f"y = {given['y']:.4f} m")
            if "angle" in given:
                parts.append(f"angle = {given['angle']:.6f} deg")
            if "radius" in given:
                parts.append(f"R = {metres(given['radius'])} m")
            if "curvature_rate" in given:
                rate = given["curvature_rate"]
                parts.append("smooth (dkappa/dl = 0)" if rate == 0 else f"dkappa/dl = {rate:.6e} 1/m^2")
            lines.append(f"  {label:<6}{', '.join(parts) or 'free'}")
    lines += [
        "",
        "Control points (local frame)",
        f"  {'k':>3}  {'x (m)':>14}  {'y (m)':>14}",
    ]
    lines += [f"  {k:>3}  {x:14.4f}  {y:14.4f}" for k, (x, y) in enumerate(s["control_points"])]

    r = s["min_abs_radius"]
    lines += [
        "",
        "Curvature",
        f"  min |R| (m)         {metres(abs_radius(r['radius'])):>14}  at x = {r['x']:.4f} m  "
        f"(R = {metres(r['radius'])})",
        "  inflections (x, m)  " + (", ".join(f"{x:.4f}" for x in s["inflections"]) or "none"),
    ]
    if s["curvature_extrema"]:
        lines += [
            "  extrema of signed curvature",
            f"  {'x (m)':>14}  {'kappa (1/m)':>14}  {'R (m)':>14}  kind",
        ]
        lines += [
            f"  {e['x']:14.4f}  {e['curvature']:14.6e}  {metres(e['radius']):>14}  {e['kind']}"
            for e in s["curvature_extrema"]
        ]
    else:
        lines.append("  extrema of signed curvature: none inside (0, delta)")

    lines += comfort_lines(s, f"x = {s['max_abs_z']['x']:.4f} m")
    lines += [
        "",
        "Power form (Kobryn), y = sum c_j x^j with x in m, c_j in m^(1-j)",
    ]
    for span in s["power_coefficients"]:
        lines.append(f"  x in [{span['x_start']:.4f}, {span['x_end']:.4f}] m")
        lines += [f"    c{j:<2} {c: .12e}" for j, c in enumerate(_meaningful(span))]
    return "\n".join(lines)


def _meaningful(span: dict) -> list[float]:
    r"""A span's power coefficients with those that add less than 1e-13 of the span's largest term set to 0.

    Term j contributes at most :math:`|c_j| X^j` on the span (X its largest
    \|x\|); below 1e-13 of the largest term it is rounding noise (a
    coefficient that is 0 by construction printed as -8.3e-22), and the text
    shows 0.  The JSON summary keeps every digit.
    """
    reach = max(abs(span["x_start"]), abs(span["x_end"]))
    terms = [abs(c) * reach**j for j, c in enumerate(span["coefficients"])]
    largest = max(terms, default=0.0)
    return [0.0 if t < 1e-13 * largest else c for c, t in zip(span["coefficients"], terms)]
