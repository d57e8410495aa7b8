r"""The polynomial twin of a transition of any family, and the two side by side.

The paper's claim is that Kobryń's polynomials serve where the clothoid (or
Bloss, Helmert, …) is used today.  :func:`design_twin` takes one transition of
a family (:class:`easement.families.Spiral`) and designs the paper's polynomial
with the same end conditions and the same arc length, in the spiral's frame;
:func:`compare` sets the two side by side (:class:`Comparison`).

The twin
--------
For a spiral from curvature κ0 to κ1 over the arc length L, turning through
τ (its actual end curvatures and deflection: for the cubic parabolas κ1 is
Eq. 16's at its end, below the nominal 1/R), the twin is the graph
:math:`y(x)`, :math:`0 \le x \le \Delta`, in the paper's local frame (x along
the tangent at the arc's end, ``alignment.transition``) with

=====  =====================================================================
case   end conditions
=====  =====================================================================
``a``  G2: start y = 0, tangent angle −τ, curvature κ0; end tangent 0,
       curvature κ1 (the paper's case a when κ0 = 0; Bézier quartic, or a
       cubic B-spline)
``d``  G3: the same and dκ/dl = 0 at both ends (case d when κ0 = 0; degree 6,
       or a quartic B-spline)
=====  =====================================================================

so its start tangent is the spiral's start tangent and its end tangent the
spiral's end tangent (the paper's shape parameter is then
:math:`C = R\tan\tau/\Delta`, about ½, reported as ``shape``).  Δ is found
so that the twin's arc length equals L: the length ℓ(Δ) is solved by Brent's
method (:func:`scipy.optimize.brentq`, ``xtol`` = 1e-13 L) and the twin is
refused unless :math:`|\ell - L| \le` ``length_tolerance`` (default 1e-9 m).
A transition from an arc to a straight (κ1 = 0) is the twin of the same
spiral run backwards (every family is point-symmetric), run forwards again:
the alignment's exit transitions are designed that way.  The twin is placed
so that it starts at the spiral's start point with its start bearing.

Side by side
------------
:func:`compare` reports, for a design speed v:

* the **largest lateral distance** between the two curves, both ways (the
  Hausdorff distance): for each point of one, the distance to the *nearest*
  point of the other (not the point at the same station).  The nearest
  point is found from a dense sample of the other curve (every 0.25 m)
  polished by Newton's method on :math:`(B(u) - P)\cdot B'(u) = 0`.  The
  distance :math:`d(s)` from the point at arc length s of one curve to the
  other curve is 1-Lipschitz in s (a distance to a set is 1-Lipschitz and
  :math:`|A'(s)| = 1`), so on a sampled interval :math:`[s_i, s_{i+1}]`
  :math:`\max d \le (d_i + d_{i+1} + s_{i+1} - s_i)/2`.  Starting from
  samples every 0.5 m, every interval whose bound exceeds the largest
  distance found plus ``tolerance`` (default 1e-6 m) is halved, until none
  is left: the result is certified to lie in [``value``, ``bound``],
  ``bound − value ≤ tolerance``;
* the classic construction's **shift** Δr (and x_M) of both, from each
  curve's actual end point and end direction (straight ↔ arc only);
* the **end-point** distance (m) and **end-bearing** difference (degrees);
* **max |z|** (m/s³) and :math:`\int z^2\,ds` (m³/s⁶, with
  :math:`\int z^2\,dt = \int z^2\,ds / v` in m²/s⁵), by quadratures with an
  error bound (:func:`squared_z_integral`);
* the **smallest radius** (m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.polynomial import Polynomial
from scipy.optimize import brentq, minimize_scalar

from . import units, validate
from .alignment.transition import transition_geometry
from .conditions import Conditions, EndCondition, preset
from .construct import FORMS, design
from .curves import TransitionCurve
from .errors import DomainError, EasementError
from .families import GraphLaw, Spiral
from .kernels import geometry
from .kernels import spiral as spiral_kernels
from .kernels.quadrature import gauss_legendre

__all__ = ["TWIN_CASES", "Twin", "design_twin", "Distance", "curve_distance", "Comparison", "compare",
           "squared_z_integral", "QuadratureResult", "signed_offsets", "ElementComparison", "compare_alignment",
           "twin_segments"]

#: The twin's end conditions by the paper's case letter: ``a`` G2, ``d`` G3 (smooth curvature).
TWIN_CASES = {"a": "G2", "d": "G3"}

#: Nodes of the Gauss–Legendre rule of each panel of :func:`squared_z_integral`.
Z_NODES = 20


def _frame_point(origin, angle: float, local: np.ndarray) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.stack([origin[0] + c * local[..., 0] - s * local[..., 1],
                     origin[1] + s * local[..., 0] + c * local[..., 1]], axis=-1)


@dataclass(frozen=True, eq=False)
class Twin:
    """The polynomial twin of a spiral, placed in map coordinates (immutable; made by :func:`design_twin`).

    Attributes
    ----------
    spiral : Spiral
        The transition it is the twin of.
    case : {'a', 'd'}
        G2 (``a``) or G3 (``d``) at both ends.
    form : {'bezier', 'bspline'}
    curve : TransitionCurve
        The polynomial in the paper's local frame (x along the arc's end tangent).
    reversed : bool
        True where the twin runs along ``curve`` backwards (from its x = Δ): an arc-to-straight transition.
    length : float
        The twin's arc length (m), equal to the spiral's within the design's ``length_tolerance``.

    Every method takes arc lengths ``s`` (m) from the twin's start, 0 to
    ``max(length, spiral.length)`` (a station beyond ``length`` by the rounding
    of the length solve is the end), any shape.
    """

    spiral: Spiral
    case: str
    form: str
    curve: TransitionCurve
    reversed: bool
    length: float
    _angle: float = field(repr=False)  # the rotation of the local frame on the map (radians)
    _anchor: tuple = field(repr=False)  # the local point placed on the spiral's start

    # ------------------------------------------------------------ evaluation
    def _x(self, s) -> tuple[np.ndarray, np.ndarray]:
        s = validate.finite_column("s", s, "m", DomainError, unit_with_value=True)
        top = max(self.length, self.spiral.length)
        outside = (s < 0.0) | (s > top)
        if np.any(outside):
            value = float(s.reshape(-1)[int(np.argmax(outside.reshape(-1)))])
            raise DomainError(f"s = {value!r} m lies outside the twin: give 0 to {top!r} m", field="s", value=value)
        flat = np.minimum(s.reshape(-1), self.length)
        station = self.length - flat if self.reversed else flat
        return s, self.curve.x_at_station(np.clip(station, 0.0, self.length))

    def position(self, s) -> np.ndarray:
        """Map coordinates (easting, northing), m, at ``s``: shape ``s.shape + (2,)``."""
        s, x = self._x(s)
        local = self.curve.point(np.atleast_1d(x)) - np.asarray(self._anchor)
        return _frame_point(self.spiral.start, self._angle, local).reshape(s.shape + (2,))

    def direction(self, s) -> np.ndarray:
        """Tangent direction (radians counter-clockwise from east, not wrapped) at ``s``."""
        s, x = self._x(s)
        out = self._angle + np.arctan(np.asarray(self.curve.derivative(np.atleast_1d(x), 1)))
        if self.reversed:
            out = out + math.pi
        return out.reshape(s.shape)[()]

    def bearing(self, s) -> np.ndarray:
        """Tangent bearing (degrees clockwise from grid north, in [0, 360)) at ``s``."""
        return units.bearing_from_direction(self.direction(s))

    def curvature(self, s) -> np.ndarray:
        """Curvature κ (1/m, positive to the left) at ``s`` (along the direction of travel)."""
        s, x = self._x(s)
        k = np.asarray(self.curve.curvature(np.atleast_1d(x)))
        return (-k if self.reversed else k).reshape(s.shape)[()]

    def curvature_rate(self, s) -> np.ndarray:
        """dκ/ds (1/m²) at ``s`` (the same run either way: κ and s change sign together)."""
        s, x = self._x(s)
        return np.asarray(self.curve.curvature_rate(np.atleast_1d(x))).reshape(s.shape)[()]

    def z(self, s, speed) -> np.ndarray:
        """Lateral change of acceleration :math:`z = v^3\\,d\\kappa/ds` (m/s³) at ``s`` for ``speed`` (m/s)."""
        v = validate.speed(speed)
        return geometry.z_from_rate(self.curvature_rate(s), v * v * v)

    @property
    def end(self) -> np.ndarray:
        """The end point (easting, northing), m."""
        return self.position(self.length)

    @property
    def shape(self) -> float | None:
        """The paper's shape parameter :math:`C = R\\tan|\\theta_0|/\\Delta` of a straight-to-arc twin, else None."""
        conditions = self.curve.conditions
        if conditions.start.curvature != 0.0 or conditions.end.curvature == 0.0:
            return None
        return abs(math.tan(conditions.start.theta) / (conditions.end.curvature * self.curve.delta))

    def classic(self) -> tuple[float, float] | None:
        """``(x_M, Δr)`` (m) of the classic construction (straight ↔ arc, else None), from the twin's actual end.

        With the spiral's nominal radius R (:attr:`Spiral.shift`'s; for the cubic parabolas it is not the
        curvature they end with), in the frame of the straight end.
        """
        conditions = self.curve.conditions
        if conditions.start.curvature != 0.0 or conditions.end.curvature == 0.0:
            return None
        nominal = self.spiral.start_curvature if self.reversed else self.spiral.end_curvature  # the spiral's R
        geometry = transition_geometry(self.curve, abs(1.0 / nominal))
        return geometry.centre_abscissa, geometry.shift


def _spiral_ends(spiral: Spiral) -> tuple[float, float, float]:
    """κ0, κ1 (the actual ones, 1/m) and the deflection τ (radians) of ``spiral``."""
    k0 = float(spiral.curvature(0.0))
    k1 = float(spiral.curvature(spiral.length))
    return k0, k1, math.radians(spiral.deflection)


def _conditions(case: str, delta: float, k0: float, k1: float, tau: float) -> Conditions:
    """The twin's conditions in the paper's frame: start angle −τ and κ0, end angle 0 and κ1 (case d: smooth)."""
    angle = -math.degrees(tau)
    if k0 == 0.0:
        return preset(case, delta, EndCondition(angle=angle), EndCondition(curvature=k1))
    rate = 0.0 if case == "d" else None
    return Conditions(delta, EndCondition(y=0.0, angle=angle, curvature=k0, curvature_rate=rate),
                      EndCondition(angle=0.0, curvature=k1, curvature_rate=rate))


def design_twin(spiral: Spiral, case: str = "a", form: str = "bezier", *,
                length_tolerance: float = 1e-9) -> Twin:
    """The paper's polynomial with ``spiral``'s end conditions and arc length, placed on its start.

    Parameters
    ----------
    spiral : Spiral
        Any family; between two different curvatures, turning less than 90°.
    case : {'a', 'd'}
        ``a``: G2 at both ends; ``d``: G3 (and dκ/dl = 0) at both ends.
    form : {'bezier', 'bspline'}
    length_tolerance : float
        m, > 0: the largest accepted difference of the twin's arc length from the spiral's.

    >>> twin = design_twin(Spiral("clothoid", 100.0, 0.0, 1 / 300))
    >>> twin.curve.degree, round(twin.curve.delta, 6), round(twin.length, 9), round(twin.shape, 6)
    (4, 99.25952, 100.0, 0.508447)
    """
    if not isinstance(spiral, Spiral):
        raise EasementError(f"spiral is a {type(spiral).__name__}, not an easement.families.Spiral", field="spiral")
    if case not in TWIN_CASES:
        raise EasementError(f"case = {case!r} is not a twin's case; give 'a' (G2 at both ends) or 'd' (G3)",
                            field="case", value=case)
    if form not in FORMS:
        raise EasementError(f"form = {form!r} is not a form; give one of {', '.join(FORMS)}", field="form",
                            value=form)
    tolerance = validate.positive("length_tolerance", length_tolerance, "m")
    k0, k1, tau = _spiral_ends(spiral)
    if k0 == k1:
        raise EasementError(f"the {spiral.family} has the same curvature {k0!r} 1/m at both ends: it is no "
                            f"transition, and has no twin", field="end_curvature", value=k1)
    if abs(tau) >= math.radians(89.0):
        raise EasementError(f"the {spiral.family} turns through {math.degrees(tau):.6g} degrees: a twin y(x) turns "
                            f"less than 89 degrees", field="length", value=spiral.length)
    reverse = k1 == 0.0  # arc → straight: the twin of the spiral run backwards (−κ0 at its arc end)
    if reverse:  # run backwards, the curve turns the other way: curvature −κ0 at its arc end, deflection −τ
        k0, k1, tau = 0.0, -k0, -tau
    length = spiral.length

    def curve(delta: float) -> TransitionCurve:
        return design(_conditions(case, delta, k0, k1, tau), form)

    def excess(delta: float) -> float:
        return curve(delta).length() - length

    # ℓ(Δ) ≥ Δ; where the tangent angle stays within |τ|, ℓ(Δ) ≤ Δ / cos τ: the bracket [L cos τ, L].
    low = length * math.cos(tau)
    while excess(low) > 0.0:
        low *= 0.5
    delta = brentq(excess, low, length, xtol=1e-13 * length, rtol=1e-15) if excess(length) > 0.0 else length
    polynomial = curve(delta)
    achieved = polynomial.length()
    if abs(achieved - length) > tolerance:
        raise EasementError(f"the twin's arc length {achieved!r} m misses the {spiral.family}'s {length!r} m by "
                            f"more than length_tolerance = {tolerance!r} m", field="length_tolerance",
                            value=tolerance)
    theta0 = float(polynomial.theta(0.0))
    if reverse:
        anchor = tuple(float(v) for v in polynomial.point(polynomial.delta))
        angle = spiral.start_direction - math.pi
    else:
        anchor = (0.0, 0.0)
        angle = spiral.start_direction - theta0
    return Twin(spiral, case, form, polynomial, reverse, achieved, angle, anchor)


# ------------------------------------------------------------------ the lateral distance
@dataclass(frozen=True)
class Distance:
    """The largest distance from the points of one curve to the other, certified by a bound.

    Attributes
    ----------
    value : float
        The largest distance found (m): a distance that is attained.
    bound : float
        An upper bound of the largest distance (m), ``bound - value <= tolerance``.
    station : float
        Where on the first curve (arc length, m) ``value`` is found.
    foot : float
        The nearest point's arc length on the other curve (m).
    evaluations : int
        Nearest-point computations made.
    """

    value: float
    bound: float
    station: float
    foot: float
    evaluations: int


def _nearest(curve, length: float, points: np.ndarray, samples: np.ndarray, sampled: np.ndarray,
             iterations: int = 12) -> tuple[np.ndarray, np.ndarray]:
    """Arc lengths (m) of the nearest points of ``curve`` to ``points`` (n, 2), and the distances.

    The nearest of the dense sample ``sampled`` (at ``samples``), then Newton's
    method on :math:`g(u) = (B(u) - P)\\cdot T(u)`, :math:`g' = 1 + (B - P)\\cdot\\kappa N`, kept in [0, L].
    """
    first = np.empty(len(points))
    first_dist = np.empty(len(points))
    for start in range(0, len(points), 1024):
        block = points[start:start + 1024]
        gaps = np.sum((block[:, None, :] - sampled[None, :, :]) ** 2, axis=-1)
        best = np.argmin(gaps, axis=1)
        first[start:start + len(block)] = samples[best]
        first_dist[start:start + len(block)] = np.sqrt(gaps[np.arange(len(block)), best])
    u = first
    for _ in range(iterations):
        b = curve.position(u)
        phi = curve.direction(u)
        k = curve.curvature(u)
        t = np.stack([np.cos(phi), np.sin(phi)], axis=-1)
        n = np.stack([-t[:, 1], t[:, 0]], axis=-1)
        gap = b - points
        g = np.sum(gap * t, axis=-1)
        dg = 1.0 + k * np.sum(gap * n, axis=-1)
        step = np.where(dg > 0.5, g / np.where(dg > 0.5, dg, 1.0), np.clip(g, -1.0, 1.0))
        u = np.clip(u - step, 0.0, length)
        if np.all(np.abs(step) <= 1e-12 * max(length, 1.0)):
            break
    dist = np.hypot(*(curve.position(u) - points).T)
    better = dist <= first_dist  # never worse than the sample (a step that left the sample's basin is not taken)
    return np.where(better, u, first), np.where(better, dist, first_dist)


def curve_distance(first, second, *, tolerance: float = 1e-6, spacing: float = 0.5,
                   sample_spacing: float = 0.25) -> Distance:
    r"""The largest distance from a point of ``first`` to the nearest point of ``second`` (m), certified.

    ``first`` and ``second`` are curves with ``length``, ``position(s)``,
    ``direction(s)`` and ``curvature(s)`` at arc lengths s (a
    :class:`~easement.families.Spiral`, a :class:`Twin`).  The distance d(s)
    is computed on samples every ``spacing`` m of ``first`` (the nearest
    points start from a sample of ``second`` every ``sample_spacing`` m and
    are polished by Newton's method), then every interval whose bound
    :math:`(d_i + d_{i+1} + \Lambda h)/2` exceeds the largest distance found by
    more than ``tolerance`` m is halved, until none is left.

    Λ bounds |d'(s)| on the interval.  Where the nearest point lies inside
    ``second``, :math:`|d'(s)| = |\sin(\varphi_A(s) - \varphi_B(u(s)))|`
    (the offset is normal to ``second``), and the angle between the tangents
    changes at most at the rate :math:`Q = K_A + K_B/(1 - K_B D)` (K the
    largest |κ| of each curve, D the largest distance; the foot moves at most
    1/(1 − K_B D) times as fast), so on an interval of width h between
    samples whose feet are both inside,
    :math:`\Lambda = \sin\min(\pi/2, (|\Delta\varphi_i| + |\Delta\varphi_{i+1}| + Qh)/2)`;
    elsewhere Λ = 1 (a distance to a set is 1-Lipschitz).  The bound assumes
    that the nearest point moves continuously between two samples whose feet
    are inside, which holds for curves much closer to each other than their
    radii of curvature (transitions and their twins: centimetres against
    hundreds of metres).

    >>> d = curve_distance(Spiral("clothoid", 100.0, 0.0, 1 / 300), Spiral("bloss", 100.0, 0.0, 1 / 300))
    >>> round(d.value, 6), d.bound - d.value <= 1e-6
    (0.55526, True)
    """
    tol = validate.positive("tolerance", tolerance, "m")
    h0 = validate.positive("spacing", spacing, "m")
    hb = validate.positive("sample_spacing", sample_spacing, "m")
    length_a, length_b = float(first.length), float(second.length)
    samples = np.linspace(0.0, length_b, max(3, math.ceil(length_b / hb) + 1))
    sampled = second.position(samples)
    k_a = 1.05 * float(np.max(np.abs(first.curvature(np.linspace(0.0, length_a, 401)))))
    k_b = 1.05 * float(np.max(np.abs(second.curvature(samples))))
    inside = 1e-9 * max(length_b, 1.0)

    def distance(s):
        foot, d = _nearest(second, length_b, first.position(s), samples, sampled)
        turn = np.abs((first.direction(s) - second.direction(foot) + math.pi) % (2.0 * math.pi) - math.pi)
        turn = np.where((foot > inside) & (foot < length_b - inside), turn, np.inf)  # inf: the foot is an end
        return foot, d, turn

    s = np.linspace(0.0, length_a, max(3, math.ceil(length_a / h0) + 1))
    foot, d, turn = distance(s)
    evaluations = s.size
    best = int(np.argmax(d))
    value, where, where_foot = float(d[best]), float(s[best]), float(foot[best])
    reach = 1.0 - k_b * (float(np.max(d)) + 1.0)
    q = k_a + k_b / reach if reach > 0.0 else math.inf
    left, right = s[:-1], s[1:]
    d_left, d_right, t_left, t_right = d[:-1], d[1:], turn[:-1], turn[1:]
    bound = value
    while left.size:
        h = right - left
        with np.errstate(invalid="ignore"):
            angle = np.minimum(0.5 * math.pi, 0.5 * (t_left + t_right + q * h))
        lipschitz = np.where(np.isfinite(angle), np.sin(angle), 1.0)
        upper = 0.5 * (d_left + d_right + lipschitz * h)
        keep = upper > value + tol
        bound = max(bound, float(np.max(upper[~keep], initial=value)))
        left, right, d_left, d_right = left[keep], right[keep], d_left[keep], d_right[keep]
        t_left, t_right = t_left[keep], t_right[keep]
        if not left.size:
            break
        middle = 0.5 * (left + right)
        foot_m, d_m, t_m = distance(middle)
        evaluations += middle.size
        i = int(np.argmax(d_m))
        if d_m[i] > value:
            value, where, where_foot = float(d_m[i]), float(middle[i]), float(foot_m[i])
        if reach > 0.0 and 1.0 - k_b * (value + 1.0) < reach:  # D grew beyond the 1 m margin: Q again
            reach = 1.0 - k_b * (value + 1.0)
            q = k_a + k_b / reach if reach > 0.0 else math.inf
        left, right = np.concatenate([left, middle]), np.concatenate([middle, right])
        d_left, d_right = np.concatenate([d_left, d_m]), np.concatenate([d_m, d_right])
        t_left, t_right = np.concatenate([t_left, t_m]), np.concatenate([t_m, t_right])
    return Distance(value, max(bound, value), where, where_foot, evaluations)


def signed_offsets(first, second, s) -> np.ndarray:
    """The offset (m) of ``second`` from ``first`` at ``first``'s arc lengths ``s``: to the nearest point,
    positive where ``second`` lies to the left of ``first``."""
    s = np.asarray(s, dtype=float)
    length_b = float(second.length)
    samples = np.linspace(0.0, length_b, max(3, math.ceil(length_b / 0.25) + 1))
    points = first.position(s)
    foot, d = _nearest(second, length_b, points, samples, second.position(samples))
    phi = first.direction(s)
    gap = second.position(foot) - points
    side = np.sign(np.cos(phi) * gap[:, 1] - np.sin(phi) * gap[:, 0])
    return side * d


# ------------------------------------------------------------------ ∫ z² ds
@dataclass(frozen=True)
class QuadratureResult:
    """An integral and the bound (same unit) of the quadrature's error; rounding not included."""

    value: float
    bound: float


def _taylor(p: Polynomial, centre: float, radius: np.ndarray) -> np.ndarray:
    """max |p| over the disc |x − centre| <= radius: the sum of the moduli of p's Taylor terms at the centre."""
    total = np.zeros_like(radius)
    q = p
    for j in range(p.degree() + 1):
        total = total + abs(q(centre)) / math.factorial(j) * radius**j
        q = q.deriv()
    return total


def _graph_integral(slope, rate, pieces, speed: float) -> QuadratureResult:
    r""":math:`\int z^2 ds = v^6 \int (d\kappa/dl)^2 \sqrt{1 + y'^2}\,dx` of a polynomial graph y(x).

    ``pieces`` is a list of ``(a, b, y)`` (a Polynomial in x on [a, b]);
    ``slope(x)`` and ``rate(x)`` evaluate y' and dκ/dl (exactly, by the
    curve's own code).  Each piece is split into panels no wider than 10 m,
    with :data:`Z_NODES` Gauss–Legendre nodes each.  The bound: on the disc
    of radius r around a panel's centre c, |y'| ≤ B1, |y''| ≤ B2, |y'''| ≤ B3 and
    |y' − y'(c)| ≤ ε (Taylor terms), so :math:`1 + y'^2` lies in the disc of radius
    :math:`\varepsilon(2|y'(c)| + \varepsilon)` around :math:`1 + y'(c)^2 > 0`; where that
    leaves :math:`\ell = 1 + y'(c)^2 - \varepsilon(2|y'(c)| + \varepsilon) > 0`, the integrand
    :math:`v^6 N^2 (1 + y'^2)^{-11/2}` with :math:`N = y'''(1 + y'^2) - 3y'y''^2`
    is analytic there (principal branch) with modulus at most
    :math:`M = v^6 (B_3(1 + B_1^2) + 3B_1B_2^2)^2 \ell^{-11/2}`; the rule
    errs by at most :math:`(h/2)(64/15) M \rho^{-2n}/(\rho^2 - 1)` for the
    Bernstein ellipse E_ρ inside the disc (semi-major axis
    :math:`(h/4)(\rho + 1/\rho) \le r`; Trefethen, ATAP, Theorem 19.3), ρ the best of a grid.
    """
    nodes, weights = gauss_legendre(Z_NODES)
    v6 = speed**6
    total, bound = 0.0, 0.0
    rho = np.geomspace(1.05, 200.0, 300)
    for a, b, y in pieces:
        count = max(1, math.ceil((b - a) / 10.0))
        h = (b - a) / count
        d1, d2, d3 = y.deriv(1), y.deriv(2), y.deriv(3)
        for j in range(count):
            lo = a + j * h
            x = lo + h * nodes
            total += h * float(weights @ (v6 * rate(x) ** 2 * np.sqrt(1.0 + slope(x) ** 2)))
            centre = lo + 0.5 * h
            r = 0.25 * h * (rho + 1.0 / rho)
            b1, b2, b3 = (_taylor(p, centre, r) for p in (d1, d2, d3))
            w = float(d1(centre))
            reach = b1 - abs(w)  # bounds |y'(z) - y'(centre)| on the disc (the Taylor terms j >= 1)
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                # 1 + y'^2 lies in the disc of radius reach (2|y'(c)| + reach) around 1 + y'(c)^2 > 0
                low = 1.0 + w * w - reach * (2.0 * abs(w) + reach)
                m = v6 * (b3 * (1.0 + b1 * b1) + 3.0 * b1 * b2 * b2) ** 2 * low ** -5.5
                error = np.where(low > 0.0, 0.5 * h * (64.0 / 15.0) * m * rho ** (-2.0 * Z_NODES) / (rho * rho - 1.0),
                                 np.inf)
            bound += float(np.nanmin(error))
    return QuadratureResult(total, bound)


def _trig(phase: float, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """max |cos| and |sin| of phase + d over |d| <= radius, by the addition theorem."""
    with np.errstate(over="ignore"):
        ch, sh = np.cosh(radius), np.sinh(radius)
    c, s = abs(math.cos(phase)), abs(math.sin(phase))
    return c * ch + s * sh, s * ch + c * sh


def _law_integral(spiral: Spiral, speed: float) -> QuadratureResult:
    r""":math:`\int_0^L z^2 ds` of a curvature law: :data:`Z_NODES` nodes on 8 equal panels (t = ½ a panel end).

    For the polynomial laws (clothoid, Bloss, Helmert on each half, the
    Viennese bend with its cant term) z² is a polynomial of degree ≤ 12 in s,
    which the rule integrates exactly: the bound is 0 (rounding aside).  For
    the cosine and sine laws z² is entire, :math:`|f'(t + d)|` is bounded on
    the disc |d| ≤ r by the addition theorem, and Trefethen's Theorem 19.3
    bounds the rule's error as in :func:`_graph_integral`.
    """
    nodes, weights = gauss_legendre(Z_NODES)
    length = spiral.length
    count = 8
    h = length / count
    v6 = speed**6
    total, bound = 0.0, 0.0
    scale = abs(spiral.end_curvature - spiral.start_curvature) / length  # |dκ/ds| = scale |f'(t)|
    rho = np.geomspace(1.05, 200.0, 300)
    for j in range(count):
        s = j * h + h * nodes
        total += h * float(weights @ (v6 * spiral.curvature_rate(s) ** 2))
        if spiral.family in ("cosine", "sine"):
            centre = (j + 0.5) / count
            r = 0.25 * h * (rho + 1.0 / rho) / length  # in t
            if spiral.family == "cosine":
                fd = 0.5 * math.pi * _trig(math.pi * centre, math.pi * r)[1]
            else:
                fd = 1.0 + _trig(2.0 * math.pi * centre, 2.0 * math.pi * r)[0]
            with np.errstate(over="ignore", invalid="ignore"):
                m = v6 * (scale * fd) ** 2
                error = 0.5 * h * (64.0 / 15.0) * m * rho ** (-2.0 * Z_NODES) / (rho * rho - 1.0)
            bound += float(np.nanmin(error))
    return QuadratureResult(total, bound)


def squared_z_integral(curve, speed: float) -> QuadratureResult:
    r""":math:`\int z^2\,ds` (m³/s⁶) over a :class:`~easement.families.Spiral` or a :class:`Twin` at ``speed`` (m/s).

    With the bound of the quadrature's error (:func:`_law_integral` for the
    curvature laws, :func:`_graph_integral` for the polynomial graphs: the
    twin, the cubic parabolas).

    >>> spiral = Spiral("bloss", 100.0, 0.0, 1 / 300)
    >>> result = squared_z_integral(spiral, 27.0)
    >>> round(result.value / (27.0**6 / (300**2 * 100)), 12), result.bound   # 6/5 of the clothoid's
    (1.2, 0.0)
    """
    v = validate.speed(speed)
    if isinstance(curve, Twin):
        c = curve.curve
        coef = c.power_coefficients()
        breaks = c.breakpoints
        pieces = [(float(breaks[i]), float(breaks[i + 1]), Polynomial(coef[i])) for i in range(coef.shape[0])
                  if breaks[i + 1] > breaks[i]]
        return _graph_integral(lambda x: c.derivative(x, 1), lambda x: c.curvature_rate(x), pieces, v)
    if not isinstance(curve, Spiral):
        raise EasementError(f"curve is a {type(curve).__name__}, not a Spiral or a Twin", field="curve")
    if isinstance(curve.law, GraphLaw):
        curve = curve.forward  # an exit is the same graph run backwards: the same z² over it
        kappa = 1.0 / curve.end_curvature
        x_end = curve.end_abscissa
        a = spiral_kernels.cubic_parabola_coefficient(kappa, curve.length if curve.law.measured_along == "curve"
                                                      else x_end)
        return _graph_integral(lambda x: spiral_kernels.cubic_parabola(x, a, 1),
                               lambda x: spiral_kernels.cubic_parabola_curvature_rate(x, a),
                               [(0.0, x_end, Polynomial([0.0, 0.0, 0.0, a]))], v)
    return _law_integral(curve, v)


def _largest(f, length: float, count: int = 2001) -> tuple[float, float]:
    """``(s, f(s))`` where |f| is largest on [0, length]: a dense sample, then Brent's method around its best."""
    s = np.linspace(0.0, length, count)
    values = np.abs(f(s))
    i = int(np.argmax(values))
    best_s, best = float(s[i]), float(values[i])
    lo, hi = float(s[max(i - 1, 0)]), float(s[min(i + 1, count - 1)])
    if 0 < i < count - 1:
        found = minimize_scalar(lambda u: -abs(float(f(np.array([u]))[0])), bounds=(lo, hi), method="bounded",
                                options={"xatol": 1e-10 * length})
        if -found.fun > best:
            best_s, best = float(found.x), float(-found.fun)
    return best_s, float(f(np.array([best_s]))[0])


# ------------------------------------------------------------------ side by side
@dataclass(frozen=True)
class Comparison:
    """A spiral and its twin side by side at a design speed (:func:`compare`); metres, degrees, m/s³.

    ``distance`` is the larger of the two one-way distances (``spiral_to_twin``,
    ``twin_to_spiral``); ``end_distance`` the distance between the end points,
    ``end_bearing_difference`` the twin's end bearing minus the spiral's
    (degrees, in (−180, 180]); per curve (``spiral``, ``twin``) the dicts of
    :meth:`_curve_figures`.
    """

    spiral: Spiral
    twin: Twin
    speed: float
    distance: float
    distance_bound: float
    spiral_to_twin: Distance
    twin_to_spiral: Distance
    end_distance: float
    end_bearing_difference: float
    figures: dict


def _curve_figures(curve, speed: float) -> dict:
    """Shift, x_M, max |z| and where, ∫z² ds with its bound, min radius and where, of a Spiral or a Twin."""
    if isinstance(curve, Twin):
        classic = curve.classic()
        z_x, z = curve.curve.max_abs_z(speed)
        k_x, k = curve.curve.max_abs_curvature()
        station = float(curve.curve.station(z_x)), float(curve.curve.station(k_x))
        if curve.reversed:
            station = (curve.length - station[0], curve.length - station[1])
            k = -k
    else:
        try:
            classic = curve.centre_abscissa, curve.shift
        except EasementError:
            classic = None
        z_s, z = _largest(lambda s: curve.z(s, speed), curve.length)
        k_s, k = _largest(curve.curvature, curve.length)
        station = (z_s, k_s)
    integral = squared_z_integral(curve, speed)
    return {
        "centre_abscissa": None if classic is None else float(classic[0]),
        "shift": None if classic is None else float(classic[1]),
        "max_abs_z": abs(float(z)), "max_abs_z_station": station[0],
        "z_squared_integral": integral.value, "z_squared_integral_bound": integral.bound,
        "z_squared_time_integral": integral.value / speed,
        "min_radius": math.inf if k == 0 else abs(1.0 / float(k)), "min_radius_station": station[1],
    }


def compare(spiral: Spiral, speed: float, case: str = "a", form: str = "bezier", *, tolerance: float = 1e-6,
            length_tolerance: float = 1e-9) -> Comparison:
    """``spiral`` and its twin (:func:`design_twin`) side by side at ``speed`` (m/s).

    ``tolerance`` (m) is the lateral distance's certification gap
    (:func:`curve_distance`), ``length_tolerance`` (m) the twin's length solve's.

    >>> c = compare(Spiral("clothoid", 100.0, 0.0, 1 / 300), 100 / 3.6)
    >>> round(c.distance, 4), round(c.figures["spiral"]["shift"], 4), round(c.figures["twin"]["shift"], 4)
    (0.01, 1.3875, 1.3775)
    """
    v = validate.speed(speed)
    twin = design_twin(spiral, case, form, length_tolerance=length_tolerance)
    one = curve_distance(spiral, twin, tolerance=tolerance)
    other = curve_distance(twin, spiral, tolerance=tolerance)
    gap = np.asarray(twin.end) - np.asarray(spiral.end)
    turn = math.degrees(float(twin.direction(twin.length)) - float(spiral.direction(spiral.length)))
    turn = (turn + 180.0) % 360.0 - 180.0
    if turn == -180.0:
        turn = 180.0
    figures = {"spiral": _curve_figures(spiral, v), "twin": _curve_figures(twin, v)}
    return Comparison(spiral, twin, v, max(one.value, other.value), max(one.bound, other.bound), one, other,
                      float(np.hypot(*gap)), turn, figures)


# ------------------------------------------------------------------ every transition of an alignment
@dataclass(frozen=True)
class ElementComparison:
    """One family transition of an alignment beside its twin: its ``index`` in the element table, and the comparison."""

    index: int
    start_station: float
    end_station: float
    start_label: str
    end_label: str
    comparison: Comparison


def compare_alignment(alignment, speed: float, case: str = "a", form: str = "bezier", *,
                      tolerance: float = 1e-6) -> tuple[ElementComparison, ...]:
    """Every transition of a family in ``alignment`` (a :class:`~easement.alignment.horizontal.HorizontalAlignment`)
    beside its twin (:func:`compare`), in the order of travel.

    The paper's own polynomial transitions have no twin to compare and are left out.

    >>> from easement.alignment import HorizontalAlignment
    >>> from easement.alignment.chain import ArcSegment, LineSegment, TransitionSegment
    >>> road = HorizontalAlignment.from_elements((0.0, 0.0), 90.0, [LineSegment(50.0),
    ...     TransitionSegment("clothoid", 100.0, end_radius=300.0), ArcSegment(300.0, 50.0)])
    >>> [(c.index, c.start_label, round(c.comparison.distance, 4)) for c in compare_alignment(road, 27.0)]
    [(1, 'TS', 0.01)]
    """
    from .alignment.elements import FamilyTransition

    out = []
    for element in alignment.elements:
        if isinstance(element.geometry, FamilyTransition):
            out.append(ElementComparison(int(element.index), float(element.start_station),
                                         float(element.end_station), element.start_label, element.end_label,
                                         compare(element.geometry.spiral, speed, case, form, tolerance=tolerance)))
    return tuple(out)


def twin_segments(segments, case: str = "a", form: str = "bezier") -> tuple[tuple, tuple[int, ...], tuple[int, ...]]:
    """The elements of an alignment by elements with each family transition replaced by its twin.

    ``segments`` are :class:`~easement.alignment.chain.LineSegment`,
    :class:`~easement.alignment.chain.ArcSegment` and
    :class:`~easement.alignment.chain.TransitionSegment` values (an
    alignment's ``segments``).  A family transition between a straight and an
    arc becomes the paper's polynomial (``family = "polynomial"``, the same
    length, radii and own start, ``case``, ``form``, and the shape C of its
    twin, for which the chain designs the twin's very curve); the rest is
    unchanged.  Returns ``(segments, replaced, kept)``: the new elements, and the
    indices of the transitions replaced and of those kept (arc to arc: the
    chain's polynomial runs between a straight and an arc).  A twin whose C lies
    outside the paper's range of monotone curvature cannot be laid out by the
    chain: :class:`~easement.errors.EasementError` naming ``element[i]``.
    """
    from .alignment.chain import TransitionSegment
    from .alignment.transition import shape_range

    out, replaced, kept = [], [], []
    for k, segment in enumerate(segments):
        if not isinstance(segment, TransitionSegment) or segment.family == "polynomial":
            out.append(segment)
            continue
        if not (math.isinf(segment.start_radius) or math.isinf(segment.end_radius)):
            out.append(segment)
            kept.append(k)
            continue
        spiral = Spiral(segment.family, segment.length, segment.start_curvature, segment.end_curvature,
                        cant=(segment.start_cant, segment.end_cant), rail_head_distance=segment.rail_head_distance,
                        centre_of_gravity_height=segment.centre_of_gravity_height)
        twin = design_twin(spiral, case, form)
        radius = abs(segment.end_radius if math.isinf(segment.start_radius) else segment.start_radius)
        low, high = shape_range(case, form, twin.curve.delta / radius)
        if not low - 1e-9 <= twin.shape <= high + 1e-9:
            raise EasementError(f"element[{k}]: the twin of the {segment.family} ({segment.length!r} m, R = "
                                f"{radius!r} m) has the shape C = {twin.shape:.6g}, outside [{low:.6g}, {high:.6g}] "
                                f"where the paper's case {case} {form} has a monotone curvature, so the alignment "
                                f"cannot take it", field=f"element[{k}]", value=twin.shape)
        out.append((TransitionSegment("polynomial", segment.length, segment.start_radius, segment.end_radius,
                                             start=segment.start, case=case, form=form, shape=twin.shape)))
        replaced.append(k)
    return tuple(out), tuple(replaced), tuple(kept)
