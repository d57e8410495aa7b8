r"""Placing a transition, designed in its local frame, in map coordinates.

A :class:`Placement` is a rigid motion given the way surveyors give it: the
map coordinates (easting, northing, metres) of the start point and the
**bearing** of the local +x axis, in degrees clockwise from grid north.  Local
+y is 90° counter-clockwise from +x, so with bearing β

.. math::
   E = E_0 + x \sin\beta - y \cos\beta, \qquad
   N = N_0 + x \cos\beta + y \sin\beta .

A rotation keeps orientation (a left turn stays a left turn) and the motion
is applied to the control points, so a placed curve is still exactly the same
NURBS with unit weights.  Map points are ``(…, 2)`` arrays of (easting, northing).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .curves import NurbsData, TransitionCurve
from .errors import EasementError
from .validate import finite

__all__ = ["Placement", "PlacedCurve", "as_placed"]




def _sin_cos_degrees(angle: float) -> tuple[float, float]:
    """sin and cos of an angle in degrees, exact at multiples of 90° (so bearing 90 is the identity)."""
    quarter, rest = divmod(angle, 90.0)
    if rest == 0.0:
        return ((0.0, 1.0), (1.0, 0.0), (0.0, -1.0), (-1.0, 0.0))[int(quarter) % 4]
    b = math.radians(angle)
    return math.sin(b), math.cos(b)


@dataclass(frozen=True)
class Placement:
    """Map position of a local frame.

    Parameters
    ----------
    easting, northing : float
        Map coordinates of the local origin (the start point), metres.
    bearing : float
        Direction of local +x, degrees clockwise from grid north (any finite
        value; it is not reduced).

    >>> p = Placement(1000.0, 2000.0, 90.0)   # local +x points east
    >>> p.to_map([10.0, 5.0]).round(9).tolist()   # local +y points north
    [1010.0, 2005.0]
    """

    easting: float = 0.0
    northing: float = 0.0
    bearing: float = 90.0

    def __post_init__(self):
        for name, unit in (("easting", "m"), ("northing", "m"), ("bearing", "degrees")):
            object.__setattr__(self, name, finite(f"place.{name}", getattr(self, name), unit))

    @property
    def axes(self) -> np.ndarray:
        """Map directions of local +x and +y as the rows of a 2 × 2 rotation matrix."""
        s, c = _sin_cos_degrees(self.bearing)
        return np.array([[s, c], [-c, s]])

    @property
    def origin(self) -> np.ndarray:
        return np.array([self.easting, self.northing])

    def to_map(self, points) -> np.ndarray:
        """Local (x, y) points → map (easting, northing), metres."""
        return np.asarray(points, dtype=float) @ self.axes + self.origin

    def to_local(self, points) -> np.ndarray:
        """Map (easting, northing) points → local (x, y), metres (inverse of :meth:`to_map`)."""
        return (np.asarray(points, dtype=float) - self.origin) @ self.axes.T

    def bearing_of(self, theta) -> np.ndarray:
        """Map bearing (degrees clockwise from north, in [0, 360)) of local tangent angles θ (radians)."""
        return np.mod(self.bearing - np.degrees(theta), 360.0)


@dataclass(frozen=True)
class PlacedCurve:
    """A transition curve with its placement on the map: what the exporters write.

    Parameters
    ----------
    curve : TransitionCurve
    placement : Placement
        Default: the identity-like placement at the origin with local +x east.
    name : str
        A name for the element in drawings and models.
    """

    curve: TransitionCurve
    placement: Placement = Placement()
    name: str = "transition"

    @property
    def control_points(self) -> np.ndarray:
        """Control points in map coordinates, ``(N + 1, 2)``, metres."""
        return self.placement.to_map(self.curve.control_points)

    def point(self, x) -> np.ndarray:
        """Map points at local abscissae ``x`` (m)."""
        return self.placement.to_map(self.curve.point(x))

    def bearing(self, x) -> np.ndarray:
        """Tangent bearing in degrees clockwise from north at local abscissae ``x`` (m)."""
        return self.placement.bearing_of(self.curve.theta(x))

    def nurbs(self) -> NurbsData:
        """The exact NURBS in map coordinates: degree, full knots on [0, 1], points, unit weights."""
        local = self.curve.nurbs()
        return NurbsData(local.degree, local.knots, self.control_points, local.weights)


def as_placed(placed) -> PlacedCurve:
    """``placed`` itself if it is a :class:`PlacedCurve`; a bare :class:`TransitionCurve`
    gets the default placement (E = x, N = y).  Anything else is an :class:`EasementError`."""
    if isinstance(placed, TransitionCurve):
        return PlacedCurve(placed)
    if not isinstance(placed, PlacedCurve):
        raise EasementError(f"placed = {placed!r} must be a PlacedCurve or a TransitionCurve")
    return placed
