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

:func:`approximate_curve` does the same for any planar curve a format must
carry as a B-spline — a :class:`~easement.curves.TransitionCurve` or a
transition of any family (:class:`~easement.families.Spiral`: a clothoid or a
Bloss curve is no polynomial): the fewest control points it finds for a
B-spline of a chosen degree within a tolerance, G1 at the ends, with the
distance certified and reported (:class:`CurveApproximation`).  The fit and
the knot refinement are the same (:mod:`easement.kernels.approximate`).

>>> from easement import design, reference
>>> quintic = design(reference.example_conditions("c"), "bezier")
>>> a = approximate(quintic, 3, 1e-4)
>>> a.curve.degree, a.deviation <= 1e-4, bool(a.curve.ordinates[0] == quintic.ordinates[0])
(3, True, True)
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass

import numpy as np

from . import validate
from .checks import positive
from .curves import TransitionCurve
from .errors import EasementError
from .kernels import approximate as kernel
from .kernels import bspline
from .kernels import spiral as kernel_spiral
from .limits import LIMITS, check_magnitude, shown
from .values import readonly

__all__ = ["Approximation", "approximate", "check_max_degree", "check_tolerance", "DEFAULT_TOLERANCE",
           "MAX_DEGREE", "DEGREE_NAMES", "metres", "CurveApproximation", "approximate_curve", "MAX_CONTROL_POINTS",
           "ROUNDING_ALLOWANCE", "LAW_DERIVATIVE_BOUNDS", "LAW_BREAKS"]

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


# ------------------------------------------------------------- any planar curve
#: Most control points of :func:`approximate_curve`; a tolerance that needs more is refused as too tight.
MAX_CONTROL_POINTS = 1000

#: What :func:`approximate_curve` adds to the certified deviation of a curvature-law family for the rounding of
#: its positions (m): they are accurate to 1e-12 m up to 1 km (:mod:`easement.kernels.spiral`), with a margin.
ROUNDING_ALLOWANCE = 1e-10

#: The bounds of each curvature law's derivatives and where a law has fewer than four continuous ones: their
#: home is :mod:`easement.kernels.spiral`, beside the laws (the same objects, under their old names here).
LAW_DERIVATIVE_BOUNDS = kernel_spiral.LAW_DERIVATIVE_BOUNDS
LAW_BREAKS = kernel_spiral.LAW_BREAKS

_ENDS = {0: "position", 1: "position and tangent (G1)", 2: "position, tangent and curvature (G2)"}


@dataclass(frozen=True)
class CurveApproximation:
    """A planar B-spline written in place of a curve, with its certified deviation.

    Parameters
    ----------
    degree : int
        The B-spline's degree.
    knots : array, shape ``(n + degree + 1,)``
        Full clamped knots, in m of the parameter (read-only).
    control_points : array, shape ``(n, 2)``
        m: map coordinates for a :class:`~easement.families.Spiral`, the
        curve's local frame for a :class:`~easement.curves.TransitionCurve` (read-only).
    parameter : str
        What the knots measure: ``"arc length"`` (s, the curvature-law
        families) or ``"abscissa"`` (x along the start tangent: a
        :class:`~easement.curves.TransitionCurve`, the cubic parabolas).
    tolerance : float
        The deviation allowed, m.
    deviation : float
        m: the certified upper bound of the distance between the curve and the
        B-spline (0 when ``exact``).
    sampled : float
        m: the largest deviation met at the samples (a lower bound of the
        parametric deviation; equal to ``deviation`` where it is found exactly).
    at : float
        m of the parameter: where ``sampled`` is met.
    exact : bool
        True if the curve itself is written (a polynomial of degree at most ``degree``).
    source : str
        The curve, for messages: its family, or ``degree-5 curve``.
    ends : int
        The highest derivative matched at both ends (1: G1).
    """

    degree: int
    knots: np.ndarray
    control_points: np.ndarray
    parameter: str
    tolerance: float
    deviation: float
    sampled: float
    at: float
    exact: bool
    source: str
    ends: int

    def __post_init__(self):
        object.__setattr__(self, "knots", readonly(self.knots))
        object.__setattr__(self, "control_points", readonly(self.control_points))

    @property
    def control_point_count(self) -> int:
        """The number of control points."""
        return int(self.control_points.shape[0])

    @property
    def spans(self) -> int:
        """The number of knot spans (``control_point_count - degree``)."""
        return self.control_point_count - self.degree

    def point(self, t) -> np.ndarray:
        """Points of the B-spline ``t.shape + (2,)`` at parameters ``t`` (m, in the knots' range)."""
        return bspline.evaluate(self.knots, self.degree, self.control_points, np.asarray(t, dtype=float))

    def describe(self) -> str:
        """One line: ``cubic B-spline of the clothoid, 6 control points, max deviation 0.000046 m (certified; tolerance 0.0001 m)``."""
        if self.exact:
            return (f"exact B-spline of the {self.source} (degree {self.degree}, {self.control_point_count} "
                    "control points)")
        return (f"{_degree_name(self.degree)} B-spline of the {self.source}, {self.control_point_count} control "
                f"points, max deviation {metres(self.deviation)} m (certified; tolerance {self.tolerance:g} m)")


def _spiral_source(spiral):
    """``(derivatives, fourth_bound, breaks, error)`` of a curvature-law Spiral in its start's frame (see below)."""
    family, length = spiral.family, spiral.length
    k0, k1, c = spiral.start_curvature, spiral.end_curvature, spiral.cant_term
    args = (length, k0, k1, c)

    def derivatives(s):
        x, y = kernel_spiral.position(family, s, *args)
        theta = kernel_spiral.heading(family, s, *args)
        kappa = kernel_spiral.curvature(family, s, *args)
        cos, sin = np.cos(theta), np.sin(theta)
        return np.stack([x, y], axis=1), np.stack([cos, sin], axis=1), np.stack([-kappa * sin, kappa * cos], axis=1)

    f1, f2, f3, f4 = kernel_spiral.LAW_DERIVATIVE_BOUNDS[family]
    change, cant = abs(k1 - k0), abs(c)
    k_max = max(abs(k0), abs(k1)) + cant / length**2 * f2
    rate_max = change / length * f1 + cant / length**3 * f3
    second_max = change / length**2 * f2 + cant / length**4 * f4
    bound = second_max + k_max**3 + 3.0 * k_max * rate_max  # |C''''| <= |κ''| + |κ|³ + 3|κ||κ'|

    def fourth_bound(a, b):
        return np.full(np.shape(a), bound)

    breaks = length * np.asarray(kernel_spiral.LAW_BREAKS.get(family, ()), dtype=float)
    return derivatives, fourth_bound, breaks, spiral.quadrature_bound() + ROUNDING_ALLOWANCE


def _place(spiral, points: np.ndarray) -> np.ndarray:
    """Points ``(n, 2)`` of a Spiral's start frame in map coordinates (a rigid motion: a B-spline's control points map alike)."""
    phi = spiral.start_direction
    c, s = math.cos(phi), math.sin(phi)
    return np.column_stack([spiral.start[0] + c * points[:, 0] - s * points[:, 1],
                            spiral.start[1] + s * points[:, 0] + c * points[:, 1]])


def _graph(knots, degree, ordinates, delta, q, r, tol, cap, source, name, what, length):
    """The nonparametric path of :func:`approximate_curve`: a graph y(x), x = Δt, of a spline of ``degree``."""
    knots, ordinates = np.asarray(knots, dtype=float), np.asarray(ordinates, dtype=float)
    if degree <= q:
        points = np.column_stack([delta * bspline.greville(knots, degree), ordinates])
        return CurveApproximation(degree, delta * knots, points, "abscissa", tol, 0.0, 0.0, 0.0, True, source, r)
    fit_knots, coef, deviation, t, converged = kernel.approximate(knots, degree, ordinates, q, tol, cap - q,
                                                                  orders=r, fewest=True)
    if not converged:
        _too_tight(name, tol, q, what, source, length, coef.shape[0], deviation, cap)
    points = np.column_stack([delta * bspline.greville(fit_knots, q), coef])
    return CurveApproximation(q, delta * fit_knots, points, "abscissa", tol, deviation, deviation, delta * t, False,
                              source, r)


def _too_tight(name, tol, q, what, source, length, count, deviation, cap):
    raise EasementError(
        f"{name} = {tol:g} m is too tight for a {_degree_name(q)} B-spline of {what} ({source}, {length:g} m): "
        f"{count} control points reach only {metres(deviation)} m and more than {cap} are not allowed; give a "
        "larger tolerance", field=name, value=tol)


def approximate_curve(curve, degree: int = 3, tolerance: float = DEFAULT_TOLERANCE, *, ends: int = 1,
                      max_control_points: int | None = None, name: str = "tolerance",
                      what: str = "the curve") -> CurveApproximation:
    r"""The fewest-control-point B-spline of ``degree`` found within ``tolerance`` m of a planar curve, certified.

    For the writers of formats that carry exact NURBS (DXF, STEP, IGES): a
    clothoid or a Bloss curve is not a polynomial, so it is written as a
    B-spline whose distance from the curve is certified to be at most
    ``tolerance``; a polynomial curve of degree at most ``degree`` is written
    exactly (``exact``).

    The curve is a :class:`~easement.curves.TransitionCurve` or a
    :class:`~easement.families.Spiral`, parametrised by the parameter that
    makes it simplest:

    * a curvature-law family (clothoid, Bloss, Helmert, cosine, sine,
      Viennese bend) by its arc length s in [0, L], its natural parameter,
      in its start's frame (origin at the start, x along the start tangent);
      the control points are then placed in map coordinates (a rigid motion,
      under which a B-spline is the B-spline of the moved control points);
    * a graph y(x) (a TransitionCurve, the cubic parabolas) by x, in which it
      is a polynomial: a TransitionCurve of degree at most ``degree`` and the
      cubic parabola from degree 3 (four control points) are reproduced
      exactly; one of a higher degree is fitted as a graph again (x stays
      the parameter), as :func:`approximate` does.

    **Fit.**  The least-squares B-spline of ``degree`` on the current knots
    (:func:`easement.kernels.approximate.fit`, the same fit as
    :func:`approximate`'s), with position and derivative — the tangent —
    matched exactly at both ends (``ends = 1``: G1, so a chain of elements
    stays G1 in CAD; 2 matches the curvature too, G2; 0 the position only;
    at most ``degree - 1``).  Knots are added where the deviation is largest
    (every span beyond the tolerance is halved) until the tolerance holds,
    then the search for fewer spans removes every knot the tolerance can
    spare and tries knots that equidistribute the error, and equal spans,
    with fewer spans (:func:`easement.kernels.approximate._fewer`): the
    fewest control points *found*, typically at or below equal spans.

    **Certificate.**  For a graph the vertical gap is a piecewise polynomial
    whose maximum is found exactly (:func:`approximate`); the distance between
    the curves is at most that gap.  For a curvature-law family, C(s) the
    curve and S(t) the B-spline (:func:`easement.kernels.approximate.certify_planar`):
    S is sampled densely (every knot a sample; at least 16 steps a span), the
    foot point :math:`\sigma_i` of each sample :math:`S(t_i)` on C is found
    by Newton's method, and σ(t) is the piecewise linear function through
    them, from 0 to L.  With :math:`g(t) = S(t) - C(\sigma(t))`, every point
    of S and every point of C (σ is onto [0, L]) lies within :math:`\max|g|` of
    the other curve, and on each step of width h

    .. math::
       \max|g| \le \max(|g_i|, |g_{i+1}|)
         + \frac{h^2}{8}\Big(\max(|g''_i|, |g''_{i+1}|) + \frac{h^2}{8}\,(M_S + \sigma'^4 M_C)\Big) + \varepsilon,

    the interpolation bound :math:`|g - \ell| \le \tfrac{h^2}{8}\max|g''|`
    applied to g and then to :math:`g'' = S'' - \sigma'^2 C''(\sigma)`; σ' is
    the step's slope.  :math:`|g_i|` is the distance from :math:`S(t_i)` to
    C; :math:`C'' = \kappa N` is known in closed form and :math:`S''` exactly.
    With s the arc length, :math:`C' = T`, :math:`C''' = \kappa' N - \kappa^2 T`
    and :math:`C'''' = (\kappa'' - \kappa^3) N - 3\kappa\kappa' T`, so
    :math:`M_C = \max|\kappa''| + \max|\kappa|^3 + 3\max|\kappa|\max|\kappa'|`,
    from the law :math:`\kappa = \kappa_0 + \Delta\kappa f(s/L) - (c/L^2) f''(s/L)`
    and the bounds of :math:`|f^{(k)}|` (:data:`easement.kernels.spiral.LAW_DERIVATIVE_BOUNDS`: f is
    monotone from 0 to 1, so :math:`|\kappa| \le \max(|\kappa_0|, |\kappa_1|) + |c|/L^2 \max|f''|`,
    :math:`|\kappa'| \le |\Delta\kappa|/L \max|f'| + |c|/L^3 \max|f'''|`,
    :math:`|\kappa''| \le |\Delta\kappa|/L^2 \max|f''| + |c|/L^4 \max|f''''|`;
    the Viennese bend's, with :math:`u = 1 - 2t`, :math:`w = t(1-t) = (1 - u^2)/4`:
    :math:`f' = 140 w^3 \le 140/64`, :math:`f'' = 420 w^2 u` at most
    :math:`420 \cdot 0.64/(16\sqrt5)` at :math:`u^2 = 1/5`,
    :math:`f''' = 840\,w(1 - 5w)` at most 52.5 at w = ¼,
    :math:`f'''' = 840\,u(2.5u^2 - 1.5)` at most 840 at u = ±1; Helmert's
    κ' is continuous and piecewise linear, so C''' is Lipschitz and the bound
    holds across L/2).  :math:`M_S` bounds :math:`|S''''|` by the Bézier
    coefficients of the fourth derivative (0 up to degree 3).  ε is the bound
    on the quadrature of the positions
    (:meth:`~easement.families.Spiral.quadrature_bound`) plus
    :data:`ROUNDING_ALLOWANCE`.  A step whose second term exceeds a 32nd of
    the tolerance is sampled more densely, so the bound is within about 3 %
    of the largest distance found at the samples
    (tests/test_approximation_spirals.py measures it against 100,000 samples
    refined to their nearest points).  The certificate holds in the start's
    frame; the map coordinates of the control points carry the rounding of
    any map coordinate (about 1e-16 of their size).  The B-spline's
    parameter follows the arc length only roughly (the search keeps the knots
    that hold the distance, not the parametrisation).

    Parameters
    ----------
    curve : TransitionCurve or Spiral
    degree : int
        1 to :data:`MAX_DEGREE` (default 3, cubic): the B-spline's degree (a
        polynomial curve of a lower degree keeps its own).
    tolerance : float
        m, > 0: the largest certified deviation allowed (default 1e-4 m, 0.1 mm).
    ends : int
        0, 1 (default) or 2: the derivatives matched at both ends (see above).
    max_control_points : int, optional
        The cap on control points (default :data:`MAX_CONTROL_POINTS`).
    name : str
        The option named in messages (``spline_tolerance`` for the DXF writers).
    what : str
        The curve named in messages (``the transition of element 3``).

    Returns
    -------
    CurveApproximation
        With the certified ``deviation``, the ``control_point_count`` and the ``knots``.

    Raises
    ------
    EasementError
        A degree that is not 1 … 7, ends not 0 … 2, a tolerance that is not a
        finite number > 0, or (naming ``tolerance``, i.e. ``name``) one that
        cannot be met within ``max_control_points``.

    >>> from easement.families import Spiral
    >>> a = approximate_curve(Spiral("clothoid", 100.0, 0.0, 1 / 300))
    >>> a.degree, a.control_point_count, a.deviation <= 1e-4, a.parameter
    (3, 6, True, 'arc length')
    >>> approximate_curve(Spiral("cubic-parabola", 100.0, 0.0, 1 / 300)).describe()
    'exact B-spline of the cubic-parabola (degree 3, 4 control points)'
    """
    from .families import GraphLaw, Spiral

    q = check_max_degree(degree, "degree")
    r = validate.whole("ends", ends, 0, 2)
    tol = check_tolerance(tolerance, name)
    cap = MAX_CONTROL_POINTS if max_control_points is None else validate.whole("max_control_points",
                                                                               max_control_points, 2)
    r = min(r, q - 1)
    minimum = kernel.minimum_spans(q, r) + q
    if cap < minimum:
        raise EasementError(f"max_control_points = {cap} must be at least {minimum} for a {_degree_name(q)} "
                            f"B-spline matching the {_ENDS[r]} at both ends", field="max_control_points",
                            value=cap)
    if isinstance(curve, TransitionCurve):
        return _graph(curve.knots, curve.degree, curve.ordinates, curve.delta, q, r, tol, cap,
                      f"degree-{curve.degree} curve", name, what, curve.delta)
    if not isinstance(curve, Spiral):
        raise EasementError(f"curve is a {type(curve).__name__}, not a TransitionCurve or a Spiral")
    if curve.reversed:  # an exit cubic parabola: the spline of its graph run forwards, then reversed
        forward = approximate_curve(curve.forward, degree, tolerance, ends=ends, max_control_points=max_control_points,
                                    name=name, what=what)
        end = forward.knots[0] + forward.knots[-1]
        return dataclasses.replace(forward, knots=end - forward.knots[::-1],
                                   control_points=forward.control_points[::-1].copy(), at=end - forward.at)
    if isinstance(curve.law, GraphLaw):  # y = a x³ on [0, X]: the Bézier cubic with ordinates 0, 0, 0, a X³
        x_end = curve.end_abscissa
        along = curve.length if curve.law.measured_along == "curve" else x_end
        rise = kernel_spiral.cubic_parabola_coefficient(1.0 / curve.end_curvature, along) * x_end**3
        local = _graph(bspline.clamped(3), 3, [0.0, 0.0, 0.0, rise], x_end, q, r, tol, cap, curve.family, name, what,
                       curve.length)
        return dataclasses.replace(local, control_points=_place(curve, local.control_points))
    derivatives, fourth_bound, breaks, error = _spiral_source(curve)
    if tol <= 2.0 * error:
        raise EasementError(f"{name} = {tol:g} m is too tight for {what} ({curve.family}, {curve.length:g} m): its "
                            f"positions are certain to {metres(error)} m only; give a tolerance above "
                            f"{metres(2.0 * error)} m", field=name, value=tol)
    knots, coef, deviation, at, sampled, converged = kernel.approximate_planar(
        derivatives, fourth_bound, 0.0, curve.length, q, tol, cap - q, orders=r, breaks=breaks, error=error)
    if not converged:
        _too_tight(name, tol, q, what, curve.family, curve.length, coef.shape[0], deviation, cap)
    return CurveApproximation(q, knots, _place(curve, coef), "arc length", tol, deviation, sampled, at, False,
                              curve.family, r)
