r"""The figure of a survey fit: plan with the residuals exaggerated, measured vs fitted curvature, residuals.

:func:`fit_figure` draws a :class:`~easement.fitting.FitResult` in three panels:

* the plan: the fitted alignment (its elements in turn, lines grey, arcs blue,
  transitions orange) and each point moved off its foot by its signed offset
  times ``exaggeration`` (default: so that the largest residual is 0.5 % of the
  plan's extent), so that where the fit leaves the points shows;
* the curvature diagram: the estimate from the points (the smoothed
  diagram the segmentation used) and the fitted alignment's curvature, 1/m;
* the residuals (signed offsets, mm, + left) along the stations, element
  joints marked.

matplotlib (``easement[plot]``) is imported only when the figure is made
(:func:`easement.plot.require_matplotlib`); save it with :func:`easement.plot.save`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["fit_figure"]

_COLOURS = {"line": "0.45", "arc": "C0", "transition": "C1"}


def fit_figure(result, *, exaggeration: float | None = None, title: str | None = None):
    """The three panels of a fit (see the module's text); returns the matplotlib Figure."""
    from .plot import require_matplotlib

    Figure, _ = require_matplotlib()
    alignment = result.alignment()
    figure = Figure(figsize=(9.0, 10.0))
    plan, kappa, resid = figure.subplots(3, 1, gridspec_kw={"height_ratios": [2.2, 1.0, 1.0]})
    extent = float(np.max(np.ptp(result.points, axis=0)))
    largest = max(result.max_offset, 1e-6)
    scale = exaggeration if exaggeration is not None else 0.005 * extent / largest
    for element in alignment.elements:
        s = np.linspace(element.start_station, element.end_station, 200)
        xy = alignment.point(np.clip(s, alignment.start_station, alignment.end_station))
        plan.plot(xy[:, 0], xy[:, 1], color=_COLOURS[element.kind], linewidth=1.6, zorder=3)
    station = np.clip(result.station, alignment.start_station, alignment.end_station)
    foot = alignment.point(station)
    direction = np.radians(90.0 - alignment.bearing(station))
    normal = np.column_stack([-np.sin(direction), np.cos(direction)])
    moved = foot + normal * (scale * result.offset)[:, None]
    step = max(1, len(moved) // 20000)
    plan.plot(moved[::step, 0], moved[::step, 1], ".", markersize=1.5, color="C3",
              label=f"points, residuals x {scale:.3g}")
    plan.set_aspect("equal", adjustable="datalim")
    plan.set_xlabel("easting (m)")
    plan.set_ylabel("northing (m)")
    plan.legend(loc="best", fontsize=8)
    s = np.linspace(alignment.start_station, alignment.end_station, 4000)
    kappa.plot(result.diagram_station, result.diagram_curvature, color="0.6", linewidth=0.8, label="from the points")
    kappa.plot(s, alignment.curvature(s), color="C0", linewidth=1.2, label="fitted")
    kappa.set_ylabel("curvature (1/m)")
    kappa.legend(loc="best", fontsize=8)
    resid.plot(result.station[::step], 1000.0 * result.offset[::step], ".", markersize=1.5, color="C3")
    for element in alignment.elements[1:]:
        for axis in (kappa, resid):
            axis.axvline(element.start_station, color="0.85", linewidth=0.6, zorder=0)
    resid.axhline(0.0, color="0.5", linewidth=0.8)
    resid.set_ylabel("offset (mm, + left)")
    resid.set_xlabel("station (m)")
    rms = 1000.0 * result.rms
    resid.set_title(f"RMS {rms:.1f} mm, max {1000.0 * result.max_offset:.1f} mm", fontsize=9)
    if title:
        figure.suptitle(title)
    figure.tight_layout()
    return figure
