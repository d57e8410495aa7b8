r"""A transition curve as a spline of lower degree (a cubic for CAD programs), within a certified tolerance.

Some CAD programs (LibreCAD, and others limited to cubic splines) drop every
DXF ``SPLINE`` of degree 4 to 7 without a word, so that a quintic transition
is missing from the drawing.  :func:`approximate` replaces such a curve by a
**nonparametric** B-spline of degree ``max_degree`` — again a graph
:math:`s(x)` with its control points over the Greville abscissae, so that the
exported parameter is still x in metres — whose vertical gap
:math:`e(x) = y(x) - s(x)` is at most ``tolerance`` metres everywhere:

* the gap is found exactly, not sampled: :math:`e` is a piecewise polynomial
  on the union of both knot sets, and its maximum is taken over the ends of
  every span and the real roots of :math:`e'` in it
  (:func:`easement.kernels.approximate.max_difference`);
* the distance from a point of either curve to the other curve is at most the
  vertical gap there, so :attr:`Approximation.deviation` bounds the
  (Hausdorff) distance between the design and what is written;
* the ends keep the design's position, tangent and — from degree 3 —
  curvature exactly, so the joins with the lines and arcs of a route stay
  G2 (:math:`d\kappa/dl`, and hence z, is not matched: a cubic's jumps at
  its knots);
* simple interior knots: a cubic is :math:`C^2`; the knots are refined where
  the gap is largest until the tolerance holds
  (:func:`easement.kernels.approximate.approximate`: least squares with the
  ends fixed), at most :attr:`easement.limits.Limits.max_approximation_spans`
  spans, beyond which the tolerance is refused as too tight.

A curve whose degree is already at most ``max_degree`` is returned as it is
(:attr:`Approximation.exact`).

>>> from easement import design, reference
>>> quintic = design(reference.example_conditions("c"), "bezier")
>>> a = approximate(quintic, 3, 1e-4)
>>> a.curve.degree, a.deviation <= 1e-4, bool(a.curve.ordinates[0] == quintic.ordinates[0])
(3, True, True)
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass

import numpy as np

from .checks import positive
from .curves import TransitionCurve
from .errors import EasementError
from .kernels import approximate as kernel
from .limits import LIMITS, check_magnitude, shown

__all__ = ["Approximation", "approximate", "check_max_degree", "check_tolerance", "DEFAULT_TOLERANCE",
           "MAX_DEGREE", "DEGREE_NAMES", "metres"]

#: Default largest deviation of an approximation, m (0.1 mm).
DEFAULT_TOLERANCE = 1e-4
#: Largest ``max_degree`` accepted (the paper's transitions have degree ≤ 7).
MAX_DEGREE = 7
#: Names of the degrees, for messages.
DEGREE_NAMES = {1: "linear", 2: "quadratic", 3: "cubic", 4: "quartic", 5: "quintic", 6: "sextic", 7: "septic"}


def _degree_name(degree: int) -> str:
    return DEGREE_NAMES.get(degree, f"degree-{degree}")


def metres(value: float) -> str:
    """A small length for a message: two significant digits, positional down to 1e-6 (``0.000041``).

    >>> metres(4.1037e-05), metres(0.1), metres(0.0), metres(9.93e-13)
    ('0.000041', '0.10', '0', '9.9e-13')
    """
    if value == 0:
        return "0"
    if abs(value) < 1e-6:
        return f"{value:.2g}"
    return np.format_float_positional(value, precision=2, unique=False, fractional=False, trim="k")


def check_max_degree(value, name: str = "max_degree") -> int:
    """``value`` as an int if it is a whole number from 1 to :data:`MAX_DEGREE`, else an :class:`EasementError`."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not 1 <= value <= MAX_DEGREE:
        raise EasementError(f"{name} = {shown(value)} must be a whole number from 1 to {MAX_DEGREE} "
                            "(3 for CAD programs limited to cubic splines)")
    return int(value)


def check_tolerance(value, name: str = "tolerance") -> float:
    """``value`` as a float if it is a finite number > 0 (m) within easement's range, else an :class:`EasementError`."""
    number = positive(name, value, "m")
    check_magnitude(name, number)
    return number


@dataclass(frozen=True)
class Approximation:
    """A curve as written in place of a design, and how far it is from it.

    Parameters
    ----------
    curve : TransitionCurve
        What is written: the design itself (``exact``) or its approximation
        of degree ``max_degree`` (form ``"bspline"``, same Δ).
    design_degree : int
        The degree of the design.
    max_degree : int
        The largest degree asked for.
    tolerance : float
        The deviation allowed, m.
    deviation : float
        The certified maximum of the vertical gap :math:`|y(x) - s(x)|`, m
        (0 when ``exact``); a bound on the distance between the two curves.
    x : float
        m: an abscissa at which the deviation is reached.
    """

    curve: TransitionCurve
    design_degree: int
    max_degree: int
    tolerance: float
    deviation: float
    x: float

    @property
    def exact(self) -> bool:
        """True if the design itself is written (its degree is at most ``max_degree``)."""
        return self.design_degree <= self.max_degree

    def describe(self) -> str:
        """One line for a report: ``cubic approximation, max deviation 0.000041 m (tolerance 0.0001 m)``."""
        if self.exact:
            return f"exact SPLINE of degree {self.design_degree} (at most {self.max_degree} asked)"
        return (f"{_degree_name(self.curve.degree)} approximation of the degree-{self.design_degree} curve, "
                f"max deviation {metres(self.deviation)} m at x = {self.x:.3f} m "
                f"(tolerance {self.tolerance:g} m)")


def approximate(curve: TransitionCurve, max_degree: int, tolerance: float = DEFAULT_TOLERANCE, *,
                max_spans: int | None = None, name: str = "tolerance",
                what: str = "the curve") -> Approximation:
    """The curve as a nonparametric spline of degree at most ``max_degree``, within ``tolerance`` m.

    Parameters
    ----------
    curve : TransitionCurve
    max_degree : int
        1 to :data:`MAX_DEGREE`; a curve of this degree or lower is returned exactly.
    tolerance : float
        m, > 0: the largest vertical gap (and so distance) allowed between the
        design and the approximation.  Default 1e-4 m (0.1 mm).
    max_spans : int, optional
        Most knot spans of the approximation; default
        :attr:`~easement.limits.Limits.max_approximation_spans`.
    name : str
        The option named in messages (``spline_tolerance`` for the DXF writers).
    what : str
        The curve named in messages (``transition 2`` in a route).

    Returns
    -------
    Approximation

    Raises
    ------
    EasementError
        A degree that is not 1 … 7, a tolerance that is not a finite number
        > 0, or a tolerance too tight to reach within ``max_spans`` spans (the
        message gives the deviation reached).
    """
    if not isinstance(curve, TransitionCurve):
        raise EasementError(f"curve is a {type(curve).__name__}, not a TransitionCurve")
    q = check_max_degree(max_degree, "max_degree")
    tol = check_tolerance(tolerance, name)
    cap = LIMITS.max_approximation_spans if max_spans is None else int(max_spans)
    p = curve.degree
    if p <= q:
        return Approximation(curve, p, q, tol, 0.0, 0.0)
    minimum = max(1, 2 * (kernel.end_orders(q) + 1) - q)
    if cap < minimum:
        raise EasementError(f"{name} = {tol:g} m is too tight: the approximations before {what} use up the "
                            f"{LIMITS.max_approximation_spans} spans one drawing may hold; give a larger tolerance")
    knots, coef, deviation, t, converged = kernel.approximate(curve.knots, p, curve.ordinates, q, tol, cap)
    spans = knots.size - 2 * (q + 1) + 1
    if not converged:
        raise EasementError(
            f"{name} = {tol:g} m is too tight for a {_degree_name(q)} approximation of {what} "
            f"(degree {p}, {curve.delta:g} m): {spans} spans reach only {metres(deviation)} m and more than "
            f"{cap} are not allowed; give a larger tolerance")
    approx = TransitionCurve("bspline", q, curve.delta, knots, coef)
    return Approximation(approx, p, q, tol, deviation, float(curve.delta * t))
