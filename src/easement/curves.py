r"""Immutable nonparametric transition curves (Bézier or B-spline) in their local frame.

A :class:`TransitionCurve` is the graph :math:`y(x)`, :math:`x \in [0, \Delta]`,
of a polynomial spline with parameter :math:`t = x / \Delta`.  Its de Boor
points stand over the Greville abscissae (Eq. 12), which for a Bézier curve
(no interior knots) are the evenly spaced :math:`x_k = k\Delta/n` (Eq. 2), so the
curve is the same object in both forms: a Bézier curve is the B-spline with
knots ``[0]*(n+1) + [1]*(n+1)``.

Evaluation goes through the curve's Bézier segments (one per knot span),
evaluated by de Casteljau's algorithm; every method takes a scalar or an
array of abscissae in metres and runs the same vectorized code for both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import numpy as np
from numpy.polynomial import Polynomial

from . import analysis, piecewise
from .errors import DomainError, EasementError
from .limits import LIMITS, check_magnitude
from .kernels import arclength, bernstein, bspline, fast, geometry
from .validate import speed as _speed  # a finite speed >= 0 in m/s
from .values import readonly

__all__ = ["TransitionCurve", "Segment", "NurbsData", "CurvatureExtremum", "stack_pieces", "search_together"]


class Segment(NamedTuple):
    """One polynomial piece: a nonparametric Bézier curve over ``[x_start, x_end]`` (m)."""

    x_start: float
    x_end: float
    ordinates: np.ndarray


class NurbsData(NamedTuple):
    """What a NURBS exporter needs: degree, full knot vector on [0, 1], points (m), unit weights."""

    degree: int
    knots: np.ndarray
    control_points: np.ndarray
    weights: np.ndarray


class CurvatureExtremum(NamedTuple):
    """A local extremum of the signed curvature inside the curve."""

    x: float
    curvature: float
    kind: str  # "max" or "min" of the signed curvature κ


def _trimmed(c: np.ndarray) -> np.ndarray:
    """``c`` without its trailing zeros, at least one entry kept (numpy.polynomial's ``trimseq``)."""
    n = c.size
    while n > 1 and c[n - 1] == 0:
        n -= 1
    return c[:n]


def _composed(a: np.ndarray, p: float, q: float) -> np.ndarray:
    r"""The coefficients of :math:`\sum_j a_j t^j` with :math:`t = p + q x`, as monomials in x.

    ``Polynomial(a)(Polynomial([p, q])).coef``, step by step as numpy's
    Polynomial arithmetic takes them (Horner's rule: one convolution with
    :math:`p + q x` and one addition per coefficient, trailing zeros
    trimmed after each), so bit for bit its result, signed zeros included
    (``tests/test_curves.py``), without the cost of its objects.
    """
    x = _trimmed(np.array([p + 0.0, q]))  # Polynomial.__call__ maps its argument: 0.0 + 1.0 * (p + q x)
    c = _trimmed(np.convolve(x, np.zeros(1))).copy()  # polyval: c = a[-1] + x * 0
    c[0] = c[0] + a[-1]
    for i in range(2, a.size + 1):  # c = a[-i] + c * x
        c = _trimmed(np.convolve(_trimmed(c), x)).copy()
        c[0] = c[0] + a[-i]
        c = _trimmed(c)
    return _trimmed(c)


@dataclass(frozen=True, eq=False)
class TransitionCurve:
    """A nonparametric Bézier or B-spline transition curve.

    Parameters
    ----------
    form : {'bezier', 'bspline'}
    degree : int
    delta : float
        Δ, the abscissa of the end point, in metres.
    knots : array
        Full clamped knot vector on [0, 1] (end knots repeated ``degree + 1``
        times); see :attr:`paper_knots` for the paper's notation.
    ordinates : array
        The Bézier ordinates :math:`y_k` or de Boor ordinates :math:`d_k`, in metres.
    conditions : Conditions, optional
        The endpoint conditions it was designed from, if any.
    """

    form: str
    degree: int
    delta: float
    knots: np.ndarray
    ordinates: np.ndarray
    conditions: object = None

    def __post_init__(self):
        if self.form not in ("bezier", "bspline"):
            raise EasementError(f"form = {self.form!r} is not known; valid forms: 'bezier', 'bspline'")
        knots = bspline.validate(self.knots, self.degree)
        if knots[0] != 0.0 or knots[-1] != 1.0:
            raise EasementError(f"knots must run from 0 to 1, got {knots[0]} to {knots[-1]}")
        if self.form == "bezier" and knots.size != 2 * (self.degree + 1):
            raise EasementError("a Bézier curve has no interior knots; use form = 'bspline'")
        ordinates = np.asarray(self.ordinates, dtype=float)
        count = knots.size - self.degree - 1
        if ordinates.shape != (count,):
            raise EasementError(
                f"ordinates must be {count} numbers for degree {self.degree} with these knots, "
                f"got shape {ordinates.shape}"
            )
        if not np.all(np.isfinite(ordinates)):
            raise EasementError(f"ordinates must be finite, got {ordinates.tolist()[:8]}")
        if not (np.isfinite(self.delta) and self.delta > 0):
            raise EasementError(f"delta = {self.delta!r} m must be a finite number > 0")
        # Within easement's range of numbers (easement.limits): beyond it the hodograph overflows.
        check_magnitude("delta", float(self.delta), LIMITS)
        largest = float(np.max(np.abs(ordinates))) if ordinates.size else 0.0
        if largest > LIMITS.max_magnitude:
            raise EasementError(f"ordinates reach {largest:.3g} m, beyond easement's range of numbers "
                                f"({LIMITS.max_magnitude:g} m)")
        object.__setattr__(self, "delta", float(self.delta))
        object.__setattr__(self, "degree", int(self.degree))
        object.__setattr__(self, "knots", readonly(knots))
        object.__setattr__(self, "ordinates", readonly(ordinates))
        breaks, segments = bspline.to_bezier(knots, self.degree, ordinates)
        x_breaks = self.delta * breaks
        widths = np.diff(x_breaks)
        # Bézier coefficients of d^j y / dx^j on each span, j = 0..degree.
        per_order = [segments]
        for j in range(1, self.degree + 1):
            per_order.append(np.diff(per_order[-1], axis=1) * (self.degree - j + 1) / widths[:, None])
        object.__setattr__(self, "_breaks", readonly(x_breaks))
        object.__setattr__(self, "_widths", readonly(widths))
        object.__setattr__(self, "_by_order", tuple(readonly(c) for c in per_order))
        # The curve as the one-row case of the store every analysis runs on (easement.piecewise).
        object.__setattr__(self, "_pieces", piecewise.Pieces(self.degree, self._breaks[None], widths[None],
                                                              tuple(c[None] for c in self._by_order)))

    # ------------------------------------------------------------------ data
    @property
    def abscissae(self) -> np.ndarray:
        """Abscissae of the control points in metres: :math:`\\Delta\\,\\xi_k` (Eqs. 2, 12)."""
        return readonly(self.delta * bspline.greville(self.knots, self.degree))

    @property
    def control_points(self) -> np.ndarray:
        """Control points ``(N + 1, 2)`` in metres, local frame."""
        return readonly(np.column_stack([self.abscissae, self.ordinates]))

    @property
    def paper_knots(self) -> np.ndarray:
        """The knot vector in the paper's notation (end knots of multiplicity ``degree``)."""
        return readonly(bspline.paper_from_full(self.knots))

    @property
    def interior_knots(self) -> np.ndarray:
        """The interior knots in (0, 1)."""
        return readonly(self.knots[self.degree + 1 : -(self.degree + 1)])

    @property
    def breakpoints(self) -> np.ndarray:
        """Abscissae of the span ends in metres: 0, the interior knots · Δ, Δ."""
        return self._breaks

    @property
    def pieces(self) -> piecewise.Pieces:
        """The curve as the one-row piecewise store (:class:`easement.piecewise.Pieces`): the Bézier
        coefficients of d^j y/dx^j on each span, j = 0 … degree, that every analysis runs on."""
        return self._pieces

    @property
    def arc_table(self) -> arclength.Table:
        """The arc-length table (:class:`easement.kernels.arclength.Table`, built once) that
        :meth:`length`, :meth:`station` and :meth:`x_at_station` read."""
        return self._arc

    @property
    def arc_table_built(self) -> bool:
        """Whether :attr:`arc_table` has been built (reading this builds nothing): a batch of this one curve
        (:mod:`easement.engine`) takes it over instead of building it again."""
        return "_arc" in vars(self)

    # ------------------------------------------------------------ evaluation
    def _domain(self, x, name: str = "x") -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if not np.all(np.isfinite(x)):
            raise DomainError(f"{name} must be finite numbers in metres")
        if x.size and (x.min() < 0.0 or x.max() > self.delta):
            bad = x.min() if x.min() < 0.0 else x.max()
            raise DomainError(f"{name} = {float(bad)!r} m is outside the curve's domain [0, {self.delta!r}] m")
        return x

    def _eval(self, x: np.ndarray, order: int, side: str = "right") -> np.ndarray:
        """d^order y/dx^order at x (already checked); at a knot, the span to the ``side``."""
        flat = x.reshape(-1)
        return piecewise.evaluate(self._pieces, np.zeros(flat.size, dtype=np.intp), flat, order, side).reshape(x.shape)

    def derivative(self, x, order: int = 0, side: str = "right"):
        """:math:`d^j y / dx^j` at abscissae ``x`` (m); units m^(1-j).

        At an interior knot where the derivative jumps (order ≥ degree for simple
        knots), ``side`` says which one-sided limit: the span to the ``"right"``
        (default; at x = Δ the last span) or to the ``"left"`` (at x = 0 the first).
        """
        if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or order < 0:
            raise EasementError(f"order = {order!r} must be a whole number >= 0")
        return self._eval(self._domain(x), int(order), _side(side))[()]

    def y(self, x):
        """Ordinate y(x) in metres (Eq. 3)."""
        return self.derivative(x, 0)

    def point(self, x) -> np.ndarray:
        """Points ``(…, 2)`` on the curve at abscissae ``x``, in metres."""
        x = self._domain(x)
        return np.stack([x, self._eval(x, 0)], axis=-1)

    def _d123(self, x, side="right"):
        return self._eval(x, 1, side), self._eval(x, 2, side), self._eval(x, 3, side)

    def theta(self, x):
        """Tangent angle in radians, counter-clockwise from +x."""
        return np.arctan(self._eval(self._domain(x), 1))[()]

    def angle(self, x):
        """Tangent angle in degrees, counter-clockwise from +x, in (−90, 90)."""
        return np.degrees(self.theta(x))

    def curvature(self, x, side: str = "right"):
        """Signed curvature κ in 1/m (positive where the graph is convex); ``side`` as in :meth:`derivative`."""
        x, side = self._domain(x), _side(side)
        return analysis.curvature(self._eval(x, 1, side), self._eval(x, 2, side))[()]

    def radius(self, x):
        """Signed radius of curvature R = 1/κ in metres (``inf`` where κ = 0)."""
        return geometry.radius(self.curvature(x))

    def curvature_rate(self, x, side: str = "right"):
        """dκ/dl in 1/m² (Eq. 16); at an interior knot where it jumps, the one-sided limit ``side``."""
        return analysis.curvature_rate(*self._d123(self._domain(x), _side(side)))[()]

    def z(self, x, speed: float, side: str = "right"):
        """Lateral change of acceleration :math:`z = v^3\\, d\\kappa/dl` in m/s³ at speed v (m/s), Eq. 16.

        z jumps at the knots of a cubic spline (the paper, Figs. 5–6): ``side``
        picks the one-sided limit there, as in :meth:`derivative`.
        """
        return analysis.z(*self._d123(self._domain(x), _side(side)), _speed(speed))[()]

    def comb(self, x=None, scale: float | None = None, count: int = 200):
        """Curvature comb: ``(base, tips)``, two ``(m, 2)`` arrays in metres.

        Parameters
        ----------
        x : array, optional
            Abscissae of the teeth (m); default ``count`` evenly spaced.
        scale : float, optional
            Tooth length per unit curvature, in m² (a tooth is ``scale · |κ|`` m
            long).  Default: the longest tooth is Δ/5.
        """
        x = np.linspace(0.0, self.delta, count) if x is None else self._domain(x)
        d1 = self._eval(x, 1)
        k = analysis.curvature(d1, self._eval(x, 2))
        if scale is None:
            peak = np.max(np.abs(k)) if k.size else 0.0
            scale = 0.0 if peak == 0 else 0.2 * self.delta / peak
        base = np.stack([x, self._eval(x, 0)], axis=-1)
        return base, analysis.comb_tips(base, d1, k, scale)

    # ------------------------------------------------------- shape analysis
    # One algorithm for the single curve and the batch: easement.piecewise on the one-row store.
    def _power_local(self, s: int, order: int) -> Polynomial:
        """d^order y/dx^order on span s as a polynomial in the span's local u ∈ [0, 1]."""
        if order > self.degree:
            return Polynomial([0.0])
        return Polynomial(bernstein.to_power(self._by_order[order][s]))

    def inflections(self) -> np.ndarray:
        """Abscissae (m) of the inflection points: sign changes of κ, ends excluded
        (:func:`easement.piecewise.inflections`)."""
        return self._shape.inflections[0]

    def curvature_extrema(self) -> list[CurvatureExtremum]:
        """Local extrema of the signed curvature κ inside (0, Δ).

        They are the sign changes of dκ/dl, found through its numerator
        :math:`y'''(1+y'^2) - 3y'y''^2` (a polynomial on each span;
        :func:`easement.piecewise.curvature_extrema`).  For a cubic spline,
        dκ/dl jumps at the knots and an extremum may sit exactly on a knot.
        """

        return list(self._extrema)

    @cached_property
    def shape_search(self) -> piecewise.Found:
        """The inflections, curvature extrema and zeros of dz/dx of the curve, found once, in one search.

        :func:`easement.piecewise.shape_and_z_roots` of the one-row store
        (:attr:`pieces`; the curve is immutable, so it is kept): every row
        index in it is 0.  :meth:`inflections`, :meth:`curvature_extrema`,
        :meth:`max_abs_curvature` and :meth:`max_abs_z` read it;
        :func:`search_together` finds it for many curves in one search.
        """
        return piecewise.shape_and_z_roots(self._pieces)

    @property
    def shape_searched(self) -> bool:
        """Whether :attr:`shape_search` has been found (by this curve, or by :func:`search_together`)."""
        return "shape_search" in vars(self)

    @property
    def _shape(self) -> piecewise.Shape:
        return self.shape_search.shape

    @cached_property
    def _extrema(self) -> tuple[CurvatureExtremum, ...]:
        """The curvature extrema, found once (the curve is immutable)."""
        x, kappa, before, _ = self._shape.extrema
        return tuple(CurvatureExtremum(float(r), float(k), "max" if sign > 0 else "min")
                     for r, k, sign in zip(x, kappa, before))

    def max_abs_curvature(self) -> tuple[float, float]:
        """``(x, κ)`` where |κ| is largest.

        Candidates: the ends, the interior extrema, and both one-sided limits at
        every interior knot (κ jumps there on a degree-2 B-spline, which is only C¹;
        :func:`easement.piecewise.max_abs_curvature`).
        """
        x, k = piecewise.max_abs_curvature(self._pieces, extrema=self._shape.extrema)
        return float(x[0]), float(k[0])

    def max_abs_z(self, speed: float) -> tuple[float, float]:
        """``(x, z)`` where |z| (m/s³) is largest at speed v (m/s).

        Candidates: both one-sided limits at every span end and the interior
        zeros of dz/dx, whose numerator
        :math:`N'(1+y'^2) - 6y'y''N` with :math:`N = y'''(1+y'^2) - 3y'y''^2`
        is again a polynomial on each span (:func:`easement.piecewise.max_abs_z`).
        """
        x, z = piecewise.max_abs_z(self._pieces, _speed(speed), z_roots=self.shape_search.z_roots)
        return float(x[0]), float(z[0])

    @cached_property
    def centred_coefficients(self) -> np.ndarray:
        """Centred monomial coefficients of d^r y/dx^r, r = 0..max(degree, 3), per span, shape
        ``(R, S, degree + 1)`` (:func:`easement.kernels.fast.centred_derivatives`): the slope of the
        arc-length table (:attr:`arc_table`), and the form the engine evaluates densely.

        >>> from easement.conditions import Conditions, EndCondition
        >>> from easement.construct import design
        >>> curve = design(Conditions(100.0, EndCondition(y=0.0, angle=0.0, curvature=0.0),
        ...                           EndCondition(y=2.0, angle=2.0, curvature=1 / 400)))
        >>> curve.centred_coefficients.shape  # degree 5, one span: d^r y/dx^r for r = 0..5
        (6, 1, 6)
        >>> bool(np.isclose(curve.centred_coefficients[0, 0, 0], curve.y(50.0)))  # y at the span's middle
        True
        >>> curve.arc_table_built, curve.length() > 100.0, curve.arc_table_built
        (False, True, True)
        """
        coef = fast.centred_derivatives(self._by_order[0], self._widths, max(self.degree, 3))
        coef.setflags(write=False)
        return coef

    # --------------------------------------------------- length & stationing
    @cached_property
    def _arc(self):
        """The arc-length table of the curve (:mod:`easement.kernels.arclength`), built once: one row of
        the table a batch builds, so the curve and the batch give the same lengths and stations."""
        coef = self.centred_coefficients
        p = self.degree
        return arclength.table(coef[1, :, :p][None], coef[2, :, : max(p - 1, 1)][None], self._breaks[None])

    def length(self) -> float:
        r"""Arc length :math:`\int_0^\Delta \sqrt{1+y'^2}\,dx` in metres.

        Gauss–Legendre on equal panels of each span, doubled until the 8- and
        16-node rules agree to 1e-14 relative on every panel
        (:func:`easement.kernels.arclength.table`, computed once: the curve is immutable).
        """
        return float(self._arc.lengths[0])

    def station(self, x):
        """Arc length from the start to abscissa ``x`` (m).

        The tabulated length at the panel edge before x plus one Gauss–Legendre
        rule over the rest of the panel: O(1) per abscissa
        (:func:`easement.kernels.arclength.stations`).
        """
        x = self._domain(x)
        flat = x.reshape(-1)
        return arclength.stations(self._arc, np.zeros(flat.size, dtype=np.intp), flat).reshape(x.shape)[()]

    def x_at_station(self, station, xtol: float = arclength.XTOL):
        """Abscissa (m) at arc length ``station`` (m) from the start; inverse of :meth:`station`.

        Every station is bracketed by a panel of the arc-length table, started
        by cubic Hermite interpolation and found by Newton's method safeguarded
        by bisection (:func:`easement.kernels.arclength.invert`) to ``xtol``
        metres: O(1) work and memory per station, so a setting-out table of n
        rows costs O(n), however long the curve.
        """
        s = np.asarray(station, dtype=float)
        total = self.length()
        flat = s.reshape(-1)
        bad = ~np.isfinite(flat) | (flat < 0) | (flat > total)
        if bad.any():
            raise DomainError(f"station = {float(flat[bad][0])!r} m is outside the curve's length [0, {total!r}] m")
        x = arclength.invert(self._arc, np.zeros(flat.size, dtype=np.intp), flat, xtol)
        return np.clip(x, 0.0, self.delta).reshape(s.shape)[()]

    def point_at_station(self, station) -> np.ndarray:
        """Points ``(…, 2)`` at arc length ``station`` (m) from the start."""
        return self.point(self.x_at_station(station))

    # ------------------------------------------------ points and inversion
    def _points(self, points) -> np.ndarray:
        p = np.asarray(points, dtype=float)
        if p.shape[-1:] != (2,):
            raise EasementError(f"points must have shape (2,) or (m, 2), got {p.shape}")
        return p

    def classify(self, points, tolerance: float = 1e-9):
        """Point membership by the implicit form y − y(x) = 0: +1 above, 0 on, −1 below.

        ``tolerance`` is a vertical distance in metres.  Abscissae outside
        [0, Δ] are an error.
        """
        p = self._points(points)
        gap = p[..., 1] - self._eval(self._domain(p[..., 0], "point x"), 0)
        return np.where(gap > tolerance, 1, np.where(gap < -tolerance, -1, 0))[()]

    def parameter(self, points, tolerance: float = 1e-6):
        """Curve parameter t = x/Δ of points on the curve (the nonparametric inversion).

        A point farther than ``tolerance`` metres (vertically) from the curve is an error.
        """
        p = self._points(points)
        x = self._domain(p[..., 0], "point x")
        gap = np.abs(p[..., 1] - self._eval(x, 0))
        if np.any(gap > tolerance):
            i = int(np.argmax(gap))
            raise DomainError(
                f"point {p.reshape(-1, 2)[i].tolist()} is {gap.reshape(-1)[i]:.3g} m from the curve "
                f"(tolerance {tolerance:g} m); only points on the curve have a parameter"
            )
        return (x / self.delta)[()]

    def nearest(self, points):
        """Nearest points on the curve: ``(x, distance)`` for each query point (m).

        Solves :math:`(x - p_x) + (y(x) - p_y)\\,y'(x) = 0` on every span (a
        polynomial; roots polished by Newton) and compares with the end points.
        """
        p = self._points(points)
        flat = p.reshape(-1, 2)
        xs = np.empty(len(flat))
        for i, (px, py) in enumerate(flat):
            cands = [0.0, self.delta]
            for s in range(self._widths.size):
                a, w = self._breaks[s], self._widths[s]
                y0, y1 = self._power_local(s, 0), self._power_local(s, 1)
                g = Polynomial([a - px, w]) + (y0 - py) * y1
                r = g.roots()
                r = r[np.abs(r.imag) < 1e-6].real
                cands.extend(a + w * r[(r >= 0) & (r <= 1)])
            c = np.clip(np.array(cands), 0.0, self.delta)
            for _ in range(3):  # Newton polish of the stationarity condition
                d0, d1, d2 = (self._eval(c, j) for j in (0, 1, 2))
                f = (c - px) + (d0 - py) * d1
                df = 1.0 + d1 * d1 + (d0 - py) * d2
                step = np.divide(f, df, out=np.zeros_like(f), where=df > 0)
                c = np.clip(c - step, 0.0, self.delta)
            dist = np.hypot(c - px, self._eval(c, 0) - py)
            xs[i] = c[int(np.argmin(dist))]
        dist = np.hypot(xs - flat[:, 0], self._eval(xs, 0) - flat[:, 1])
        shape = p.shape[:-1]
        return xs.reshape(shape)[()], dist.reshape(shape)[()]

    # ----------------------------------------------------------- conversion
    def segments(self) -> list[Segment]:
        """The polynomial pieces as nonparametric Bézier segments (knot insertion)."""
        return [
            Segment(float(self._breaks[s]), float(self._breaks[s + 1]), self._by_order[0][s])
            for s in range(self._widths.size)
        ]

    def power_coefficients(self) -> np.ndarray:
        r"""Monomial coefficients in x, Kobryń's form: :math:`y = \sum_j c_j x^j` on each span.

        Returns an ``(S, degree + 1)`` array; row s holds :math:`c_0 … c_n` (units
        m^(1-j)) valid on span s, in the global local-frame x (not shifted per span).
        On the first span :math:`c_j = y^{(j)}(0) / j!`: where the start's
        conditions fix a derivative (:meth:`~easement.conditions.EndCondition.derivatives`),
        that coefficient is the condition's value exactly, not its rounding
        through the Bernstein form (a given y0 = 0 is 0, not -8.3e-22).
        """
        rows = np.zeros((self._widths.size, self.degree + 1))  # the trimmed high terms stay 0
        for s in range(self._widths.size):
            coef = _composed(bernstein.to_power(self._by_order[0][s]), -self._breaks[s] / self._widths[s],
                             1.0 / self._widths[s])
            rows[s, :coef.size] = coef
        start = getattr(self.conditions, "start", None)
        if start is not None:
            for j, value in start.derivatives().items():
                if j <= self.degree:
                    rows[0, j] = value / math.factorial(j)
        return readonly(rows)

    def nurbs(self) -> NurbsData:
        """Degree, full knot vector on [0, 1], control points (m) and unit weights."""
        count = self.ordinates.size
        return NurbsData(self.degree, self.knots, self.control_points, readonly(np.ones(count)))


def stack_pieces(curves) -> piecewise.Pieces:
    """The stores (:attr:`TransitionCurve.pieces`) of ``curves`` stacked as one :class:`~easement.piecewise.Pieces`.

    Parameters
    ----------
    curves : sequence of TransitionCurve
        At least one curve, all of one degree and span count (the store's
        arrays are rectangular).  Anything with a ``pieces`` store of one
        degree and span count stacks, one-row or not.

    Returns
    -------
    Pieces
        Row ``i`` is ``curves[i]``: its span ends (m), widths (m) and Bézier
        coefficients of d^j y/dx^j, the very numbers of its own store, so that
        a batched :mod:`easement.piecewise` function gives each row the bits
        it gives the curve alone (its arithmetic is row by row).

    Raises
    ------
    EasementError
        ``field`` ``"curves"`` when there are none, ``"curves[i]"`` for an
        entry that is no curve or differs in degree or span count from ``curves[0]``.

    >>> from easement.conditions import Conditions, EndCondition
    >>> from easement.construct import design
    >>> a, b = (design(Conditions(d, EndCondition(y=0.0, angle=0.0, curvature=0.0),
    ...                           EndCondition(y=2.0, angle=2.0, curvature=1 / 400))) for d in (80.0, 100.0))
    >>> both = stack_pieces([a, b])
    >>> both.size, both.breaks[:, -1].tolist()
    (2, [80.0, 100.0])
    >>> float(piecewise.evaluate(both, np.array([1]), np.array([50.0]), 0)[0]) == float(b.y(50.0))
    True
    """
    stores = []
    for i, curve in enumerate(_listed(curves)):
        store = getattr(curve, "pieces", None)
        if not isinstance(store, piecewise.Pieces):
            raise EasementError(f"curves[{i}] is a {type(curve).__name__}, not a transition curve "
                                "(it has no piecewise store)", field=f"curves[{i}]", value=curve)
        if stores and (store.degree, store.breaks.shape[1]) != (stores[0].degree, stores[0].breaks.shape[1]):
            raise EasementError(
                f"curves[{i}] is of degree {store.degree} with {store.breaks.shape[1] - 1} spans; "
                f"curves stacked must all be of curves[0]'s degree {stores[0].degree} and "
                f"{stores[0].breaks.shape[1] - 1} spans", field=f"curves[{i}]", value=curve)
        stores.append(store)
    if not stores:
        raise EasementError("curves = [] must hold at least one transition curve", field="curves", value=[])
    return piecewise.Pieces(stores[0].degree, np.concatenate([p.breaks for p in stores]),
                            np.concatenate([p.widths for p in stores]),
                            tuple(np.concatenate([p.by_order[j] for p in stores])
                                  for j in range(len(stores[0].by_order))))


def search_together(curves) -> tuple[piecewise.Pieces, piecewise.Found]:
    """The shape search of many curves in one: ``(pieces, found)``; each curve keeps its own rows of it.

    ``pieces`` is :func:`stack_pieces` of ``curves`` (one degree and span
    count) and ``found`` :func:`easement.piecewise.shape_and_z_roots` of it,
    rows numbered as ``curves``: pass them on to the batched
    :func:`~easement.piecewise.max_abs_curvature` and
    :func:`~easement.piecewise.max_abs_z`.  Each curve whose search is not
    found yet (:attr:`~TransitionCurve.shape_searched`) keeps its rows of
    ``found`` as its own search: bit for bit what it finds alone (the search
    and its candidates are row by row), for one search instead of one per curve.

    Raises
    ------
    EasementError
        As :func:`stack_pieces`, and ``field`` ``"curves[i]"`` for an entry
        that is not a :class:`TransitionCurve` (only those keep a search).

    >>> from easement.conditions import EndCondition, preset
    >>> from easement.construct import design
    >>> ends = [(EndCondition(angle=-a), EndCondition(curvature=1 / r)) for a, r in ((4.0, 400.0), (3.0, 600.0))]
    >>> together, alone = ([design(preset("a", 80.0, *end)) for end in ends] for _ in range(2))
    >>> pieces, found = search_together(together)
    >>> pieces.size, [c.shape_searched for c in together], [c.shape_searched for c in alone]
    (2, [True, True], [False, False])
    >>> [c.max_abs_z(20.0) == own.max_abs_z(20.0) for c, own in zip(together, alone)]
    [True, True]
    """
    curves = _listed(curves)
    pieces = stack_pieces(curves)
    for i, curve in enumerate(curves):
        if not isinstance(curve, TransitionCurve):
            raise EasementError(f"curves[{i}] is a {type(curve).__name__}, not a TransitionCurve: only those "
                                "keep a shape search", field=f"curves[{i}]", value=curve)
    found = piecewise.shape_and_z_roots(pieces)
    (flex, flex_row), (ext, kappa, before, ext_row) = found.shape
    dz, dz_row = found.z_roots
    for row, curve in enumerate(curves):
        if curve.shape_searched:
            continue
        f, e, z = flex_row == row, ext_row == row, dz_row == row
        vars(curve)["shape_search"] = piecewise.Found(  # where cached_property keeps its value
            piecewise.Shape((flex[f], np.zeros_like(flex_row[f])),
                            (ext[e], kappa[e], before[e], np.zeros_like(ext_row[e]))),
            (dz[z], np.zeros_like(dz_row[z])))
    return pieces, found


def _listed(curves) -> list:
    """``curves`` as a list (a generator is read once), or the EasementError of :func:`stack_pieces`."""
    if isinstance(curves, (str, bytes)) or not hasattr(curves, "__iter__"):
        raise EasementError(f"curves = {curves!r} must be a sequence of transition curves", field="curves",
                            value=curves)
    return list(curves)


def _side(side) -> str:
    if side not in ("right", "left"):
        raise EasementError(f"side = {side!r} is not known; valid: 'right' (the span after a knot), 'left' (before)")
    return side
