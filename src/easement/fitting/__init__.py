r"""Survey points → a design alignment: lines, arcs and transitions fitted to measured points.

``easement fit POINTS`` and :func:`fit_points` in Python (docs/fitting.md):

>>> import numpy as np
>>> from easement.alignment import HorizontalAlignment
>>> from easement.alignment.chain import ArcSegment, LineSegment
>>> road = HorizontalAlignment.from_elements((0.0, 0.0), 90.0, [LineSegment(200.0), ArcSegment(400.0, 150.0),
...                                                              LineSegment(200.0)])
>>> points = road.point(np.linspace(0.0, road.length, 600))
>>> fit = fit_points(points)
>>> [type(s).__name__ for s in fit.segments], round(fit.segments[1].radius, 1)
(['LineSegment', 'ArcSegment', 'LineSegment'], 400.0)

The package's modules, each small and pure (arrays in, arrays out):
:mod:`~easement.fitting.points` (reading), :mod:`~easement.fitting.order`
(route order, repeats), :mod:`~easement.fitting.curvature` (the curvature
diagram and the noise), :mod:`~easement.fitting.segment` (lines, arcs,
transitions by dynamic programming), :mod:`~easement.fitting.model` (the
element chain as a parameter vector), :mod:`~easement.fitting.solve` (the
joint least squares), :mod:`~easement.fitting.fit` (one stretch),
:mod:`~easement.fitting.windows` (long routes in overlapping windows, joined)
and :mod:`~easement.fitting.parallel` (serially, or on Dask).
"""

from __future__ import annotations

from .fit import FAMILY_CHOICES, FitError, FitResult
from .points import MAX_POINTS, SurveyPoints, read_points
from .solve import FitSettings
from .windows import fit_points, fit_routes

__all__ = ["fit_points", "fit_routes", "read_points", "SurveyPoints", "FitSettings", "FitResult", "FitError",
           "FAMILY_CHOICES", "MAX_POINTS"]
