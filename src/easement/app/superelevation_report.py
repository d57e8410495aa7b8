r"""The superelevation of a route in its summary: the layout, the limits and the largest figures, as JSON and text.

:func:`superelevation_summary` is the ``superelevation`` key of
:func:`~easement.app.alignment_report.route_summary` (only for a route with a
superelevation layout), :func:`format_superelevation_summary` its lines in the
text report.  Slopes are in percent, as at every user-facing edge; stations
in m.  Keys:

``axis``, ``half_width``, ``rule_set``
    The layout's (``half_width`` in m).
``limits``
    ``{f_max, max_relative_gradient_percent}`` at the design speed, the rule
    set's or the user's; ``null`` without a speed (or outside the rule set's table).
``segments``
    ``[{start_station, end_station, length, start_left_percent, end_left_percent,
    start_right_percent, end_right_percent, shape}]``.
``max_e_percent``, ``max_relative_gradient_percent``, ``max_side_friction``
    The largest abs(e), edge gradient against the axis and side-friction demand
    (``null`` without a speed), each with its ``…_station``
    (:func:`~easement.alignment.superelevation_checks.superelevation_figures`).

The violations themselves are in the checks' (:func:`~easement.alignment.checks.check_alignment`).
"""

from __future__ import annotations

from ..alignment.stationing import format_station
from ..alignment.superelevation_checks import superelevation_figures
from ..errors import EasementError
from ..units import G, ms_to_kmh

__all__ = ["superelevation_summary", "format_superelevation_summary"]


def superelevation_summary(route, criteria=None) -> dict:
    """The JSON-ready ``superelevation`` summary of a route with a superelevation layout (the module's keys).

    ``criteria``: the design checks' :class:`~easement.alignment.checks.DesignCriteria` (speed and g), or
    ``None`` (no limits, no side friction).
    """
    layout = route.superelevation
    speed = None if criteria is None else criteria.speed
    gravity = G if criteria is None else criteria.g
    limits = None
    if speed is not None:
        kmh = ms_to_kmh(speed)
        try:
            limits = {"f_max": layout.criteria.side_friction_limit(kmh),
                      "max_relative_gradient_percent": 100.0 * layout.criteria.relative_gradient_limit(kmh)}
        except EasementError:  # a speed outside the rule set's table: the checks say so
            limits = None
    figures = superelevation_figures(route, speed, gravity)
    return {
        "axis": layout.axis,
        "half_width": layout.half_width,
        "rule_set": layout.criteria.rules,
        "limits": limits,
        "segments": [{"start_station": s.start_station, "end_station": s.end_station, "length": s.length,
                      "start_left_percent": 100.0 * s.start_left, "end_left_percent": 100.0 * s.end_left,
                      "start_right_percent": 100.0 * s.start_right, "end_right_percent": 100.0 * s.end_right,
                      "shape": s.shape}
                     for s in layout.segments],
        "max_e_percent": 100.0 * figures["max_e"], "max_e_station": figures["max_e_station"],
        "max_relative_gradient_percent": 100.0 * figures["max_relative_gradient"],
        "max_relative_gradient_station": figures["max_relative_gradient_station"],
        "max_side_friction": figures["max_side_friction"],
        "max_side_friction_station": figures["max_side_friction_station"],
    }


def format_superelevation_summary(summary: dict) -> list[str]:
    """The text lines of a :func:`superelevation_summary`: the segments, then the largest figures and limits."""
    lines = ["", f"Superelevation (axis {summary['axis']}, half width {summary['half_width']:g} m, "
                 f"rule set {summary['rule_set']})",
             "    #        start          end   length (m)  shape        left (%)          right (%)"]
    for i, s in enumerate(summary["segments"]):
        lines.append(f"  {i:3d}  {format_station(s['start_station']):>11}  {format_station(s['end_station']):>11}"
                     f"  {s['length']:11.3f}  {s['shape']:<10}  {s['start_left_percent']:6.2f} to "
                     f"{s['end_left_percent']:6.2f}  {s['start_right_percent']:6.2f} to {s['end_right_percent']:6.2f}")
    limits = summary["limits"] or {}
    gradient = limits.get("max_relative_gradient_percent")
    lines += ["", f"  max |e| = {summary['max_e_percent']:.3f} % at {format_station(summary['max_e_station'])}",
              f"  max relative gradient = {summary['max_relative_gradient_percent']:.4f} % at "
              f"{format_station(summary['max_relative_gradient_station'])}"
              + ("" if gradient is None else f" (limit {gradient:.4g} %)")]
    if summary["max_side_friction"] is not None:
        f_max = limits.get("f_max")
        lines.append(f"  max side friction f = {summary['max_side_friction']:.6f} at "
                     f"{format_station(summary['max_side_friction_station'])}"
                     + ("" if f_max is None else f" (limit {f_max:g})"))
    return lines
