"""A B-spline (or NURBS) curve as a value: what a reader hands on, what recognition and analysis take.

:class:`SplineData` is core data (:mod:`easement.recognize` and
:mod:`easement.parametric` take it, every reader of :mod:`easement.io`
returns it); ``easement.io.nurbs.SplineData`` is the same class, by its
former home.

>>> SplineData(2, [0, 0, 0, 10, 10, 10], [[0, 0], [5, 1], [10, 0]]).rational
False
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import EasementError
from .kernels import bspline
from .limits import LIMITS, Limits, over_limit

__all__ = ["SplineData"]


def _length(value) -> int | None:
    """``len(value)``, or None for something without a length (left to the full checks)."""
    try:
        return len(value)
    except TypeError:
        return None


@dataclass(frozen=True, eq=False)
class SplineData:
    """A B-spline curve read from a file, in metres.

    Parameters
    ----------
    degree : int
        At most ``limits.max_degree``.
    knots : array
        Full (clamped) knot vector, on whatever domain the file uses; at most
        ``limits.max_knots`` knots (with their multiplicities).
    control_points : array, shape ``(N + 1, 2)`` or ``(N + 1, 3)``
        Metres (readers convert from the file's units); at most
        ``limits.max_control_points`` points.
    weights : array or None
        ``None`` (or all equal) for a polynomial spline.
    source : str
        Where it came from, for messages and reports (file, entity, handle).
    limits : Limits
        The bounds the degree and counts are checked against (before any
        array is built), :data:`easement.limits.LIMITS` unless the reader was
        given others; not part of the curve.
    """

    degree: int
    knots: np.ndarray
    control_points: np.ndarray
    weights: np.ndarray | None = None
    source: str = ""
    limits: Limits = field(default=LIMITS, repr=False)

    def __post_init__(self):
        where = self.source or "spline"
        limits = self.limits
        degree = self.degree
        if not isinstance(degree, bool) and isinstance(degree, (int, np.integer)) and degree > limits.max_degree:
            raise EasementError(f"{where}: degree {degree} is " + over_limit("max_degree", limits))
        for what, value, bound in (("knots", self.knots, "max_knots"),
                                   ("control points", self.control_points, "max_control_points")):
            count = _length(value)
            if count is not None and count > getattr(limits, bound):
                raise EasementError(f"{where}: {count} {what}, " + over_limit(bound, limits))
        knots = bspline.validate(self.knots, self.degree)
        points = np.asarray(self.control_points, dtype=float)
        count = knots.size - self.degree - 1
        if points.ndim != 2 or points.shape[0] != count or points.shape[1] not in (2, 3):
            raise EasementError(
                f"{where}: {count} control points of 2 or 3 coordinates expected "
                f"for degree {self.degree} with {knots.size} knots, got shape {points.shape}"
            )
        if not np.all(np.isfinite(points)):
            raise EasementError(f"{where}: control points must be finite")
        weights = None if self.weights is None else np.asarray(self.weights, dtype=float)
        if weights is not None and (weights.shape != (count,) or not np.all(weights > 0)):
            raise EasementError(f"{where}: weights must be {count} positive numbers")
        object.__setattr__(self, "knots", knots)
        object.__setattr__(self, "control_points", points)
        object.__setattr__(self, "weights", weights)

    @property
    def rational(self) -> bool:
        """True if the weights are not all equal (a true NURBS, not a polynomial spline)."""
        return self.weights is not None and not np.allclose(self.weights, self.weights[0], rtol=1e-14, atol=0)
