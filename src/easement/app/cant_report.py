r"""The cant of a route in its summary: the layout, the limits and each train's largest figures, as JSON and text.

:func:`cant_summary` is the ``cant`` key of
:func:`~easement.app.alignment_report.route_summary` (only for a route with
a cant layout), :func:`format_cant_summary` its lines in the text report.
Keys (SI units: m, m/m, m/s, m/s², m/s³; stations in m):

``rail_distance``, ``axis``, ``rule_set``
    The layout's and the checks'.
``limits``
    ``{max_cant, ..., min_ramp_length}`` (:data:`~easement.alignment.cant_checks.LIMIT_KEYS`),
    ``null`` where not checked.
``segments``
    ``[{start_station, end_station, length, start_cant, end_cant, shape}]``.
``max_cant``, ``max_cant_gradient``
    The largest |D| and |dD/ds|.
``trains``
    ``[{name, speed, speed_kmh, max_cant_deficiency, max_cant_excess, max_cant_rate,
    max_cant_deficiency_rate, max_lateral_acceleration, max_lateral_acceleration_rate}]``:
    the design speed first (``"design"``), then the spec's trains.

The violations themselves are in the checks' (:func:`~easement.alignment.checks.check_alignment`).
"""

from __future__ import annotations

from ..alignment.cant_checks import LIMIT_KEYS, CantCriteria, cant_figures
from ..alignment.stationing import format_station
from ..units import ms_to_kmh

__all__ = ["cant_summary", "format_cant_summary"]


def cant_summary(route, criteria: CantCriteria | None = None, speed: float | None = None) -> dict:
    """The JSON-ready ``cant`` summary of a route with a cant layout (the module's keys).

    ``criteria`` (default: no limits, no trains) and ``speed``, the design speed in m/s (``None``: only
    the criteria's trains).
    """
    criteria = CantCriteria() if criteria is None else criteria
    layout = route.cant
    figures = cant_figures(route, criteria, speed)
    for train in figures["trains"]:
        train["speed_kmh"] = ms_to_kmh(train["speed"])
    return {
        "rail_distance": layout.rail_distance,
        "axis": layout.axis,
        "rule_set": criteria.limits.rule_set,
        "limits": {key: getattr(criteria.limits, key) for key in LIMIT_KEYS},
        "segments": [{"start_station": s.start_station, "end_station": s.end_station, "length": s.length,
                      "start_cant": s.start_cant, "end_cant": s.end_cant, "shape": s.shape}
                     for s in layout.segments],
        **figures,
    }


def format_cant_summary(summary: dict) -> list[str]:
    """The text lines of a :func:`cant_summary`: the ramps and constant stretches, then each train's figures (mm)."""
    lines = ["", f"Cant (rail distance {summary['rail_distance']:g} m, axis {summary['axis']}, "
                 f"rule set {summary['rule_set']})",
             "    #        start          end   length (m)  shape            D start (mm)  D end (mm)"]
    for i, s in enumerate(summary["segments"]):
        lines.append(f"  {i:3d}  {format_station(s['start_station']):>11}  {format_station(s['end_station']):>11}"
                     f"  {s['length']:11.3f}  {s['shape']:<15}  {1e3 * s['start_cant']:12.1f}  "
                     f"{1e3 * s['end_cant']:10.1f}")
    lines += ["", f"  max |D| = {1e3 * summary['max_cant']:.1f} mm, max |dD/ds| = "
                  f"{1e3 * summary['max_cant_gradient']:.3f} mm/m",
              "  train               km/h   I (mm)   E (mm)  dD/dt (mm/s)  dI/dt (mm/s)  a_q (m/s^2)  "
              "da_q/dt (m/s^3)"]
    for t in summary["trains"]:
        lines.append(f"  {t['name'][:16]:<16}  {t['speed_kmh']:6.1f}  {1e3 * t['max_cant_deficiency']:7.1f}  "
                     f"{1e3 * t['max_cant_excess']:7.1f}  {1e3 * t['max_cant_rate']:12.1f}  "
                     f"{1e3 * t['max_cant_deficiency_rate']:12.1f}  {t['max_lateral_acceleration']:11.4f}  "
                     f"{t['max_lateral_acceleration_rate']:15.4f}")
    return lines
