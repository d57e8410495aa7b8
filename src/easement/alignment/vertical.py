r"""Vertical alignment (profile): grades between vertical PIs joined by vertical curves.

A profile is the elevation :math:`z(s)` over the stations :math:`s` (m) of the
horizontal alignment.  It is given the way designers give it: vertical PIs
(VPIs), each a (station, elevation) pair in metres, joined by straight grades

.. math:: g_j = \frac{z_{j+1} - z_j}{s_{j+1} - s_j}

and, at each interior VPI, optionally a vertical curve between the grade in,
:math:`g_1`, and the grade out, :math:`g_2`, with the algebraic grade difference
:math:`A = g_2 - g_1` (positive: a sag, negative: a crest).  Grades are
**fractions** inside easement (0.03 is 3 %); methods and attributes named
``*_percent`` give them in percent, and the K value is in m per % of A.

A vertical curve starts on the grade in at the BVC (begin of vertical curve,
also called PVC), :math:`l_1` before the VPI, and ends on the grade out at the
EVC (end, also PVT), :math:`l_2` after it; :math:`L = l_1 + l_2`.  In the local
frame of the curve, :math:`x = s - s_\mathrm{BVC}` and :math:`y = z -
z_\mathrm{BVC}` (the datum is the elevation of the BVC), the curve is the graph
:math:`y(x)`, :math:`x \in [0, L]`, of a nonparametric Bézier or B-spline curve,
the object of the paper (Sánchez-Reyes & Chacón 2018), built by
:func:`easement.construct.design` from endpoint conditions:

* :class:`ParabolaSpec` — the classic symmetric parabola, :math:`l_1 = l_2 = L/2`:

  .. math:: y(x) = g_1 x + \frac{A}{2L} x^2 ,

  the nonparametric quadratic Bézier curve whose control polygon is BVC–VPI–EVC
  (conditions :math:`y_0 = 0`, :math:`\theta_0 = \arctan g_1`, :math:`y_2 = (g_1 + g_2) L/2`;
  Eqs. 5–6 put :math:`y_1` on the grade in at :math:`x = L/2`, the VPI).  Its rate of
  change of grade is constant, :math:`y'' = A/L`; :math:`K = L / |100 A|` (m per %)
  and the radius of the crest or sag is :math:`R = 1/y'' = 100 K` (signed here:
  positive for a sag);
* :class:`PolynomialSpec` — Kobryń's polynomial transition between the two grade
  lines: positions and tangents fixed at BVC and EVC, zero curvature there (G2 to
  the grades: a Bézier quintic, or a cubic B-spline with two interior knots) and,
  with ``smooth=True``, also :math:`d\kappa/dl = 0` (G3: a Bézier septic, the
  paper's case e, or a quartic B-spline with three interior knots), Eqs. 5–8 and
  12–15.  Its vertical curvature grows from zero and returns to zero, so a vehicle
  feels no jump of vertical acceleration at the BVC and EVC (a parabola has one).
  Asymmetric lengths :math:`l_1 \ne l_2` are allowed within the range that keeps
  the curvature of one sign (see :class:`PolynomialSpec`).

Vertical curvature is the curvature of the graph in the station–elevation plane,
:math:`\kappa = z'' / (1 + z'^2)^{3/2}` (1/m, positive for a sag, Eq. 16's
conventions), which at road grades is nearly :math:`z''`; the engineering radius
and K use :math:`z''` itself, as the standards do.

Where a quantity jumps (the curvature at the BVC/EVC of a parabola, the grade at a
VPI without a curve) the value of the element that *starts* at that station is
returned, except at the end of the profile.  All evaluation methods take a scalar
or an array of stations and run the same vectorized code for both.

>>> p = VerticalProfile([(0, 100), (200, 106), (400, 102)], [ParabolaSpec(120)])
>>> c = p.curves[0]
>>> (round(c.bvc, 6), round(c.evc, 6), round(c.k, 6), round(c.radius, 6))
(140.0, 260.0, 24.0, -2400.0)
>>> [(k.name, round(k.station, 6)) for k in c.key_points]
[('BVC', 140.0), ('VPI', 200.0), ('HIGH', 212.0), ('EVC', 260.0)]
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from functools import cached_property
from typing import ClassVar, NamedTuple

import numpy as np
from numpy.polynomial import polynomial

from .. import analysis, construct, piecewise
from ..conditions import Conditions, EndCondition
from ..construct import design, layout
from ..curves import TransitionCurve, stack_pieces
from ..errors import DomainError, EasementError
from ..kernels import bernstein, bspline
from ..kernels.roots import sign_change_roots
from ..validate import nonnegative, positive
from ..values import readonly

__all__ = [
    "ParabolaSpec",
    "PolynomialSpec",
    "VerticalCurve",
    "VerticalProfile",
    "ProfileElement",
    "ProfileKeyPoint",
    "route_points",
]


def _angle(grade: float) -> float:
    """Tangent angle in degrees of a grade (a fraction): atan g."""
    return math.degrees(math.atan(grade))


class ProfileKeyPoint(NamedTuple):
    """A named point of the profile.

    ``name`` is ``START``, ``END``, ``BVC`` (begin of vertical curve, PVC),
    ``EVC`` (end, PVT), ``VPI``, ``HIGH`` (crest) or ``LOW`` (sag); ``station`` and
    ``elevation`` are in metres, the elevation *on the profile* (at a VPI with a
    curve this is the VPI's elevation plus the curve's middle ordinate); ``vpi``
    is the index of the VPI it belongs to (0-based).
    """

    name: str
    station: float
    elevation: float
    vpi: int


@dataclass(frozen=True)
class ParabolaSpec:
    """A symmetric parabolic vertical curve of horizontal length ``length`` (m), centred on its VPI.

    >>> ParabolaSpec(200).before, ParabolaSpec(200).after
    (100.0, 100.0)
    """

    length: float
    kind: ClassVar[str] = "parabola"

    def __post_init__(self):
        object.__setattr__(self, "length", positive("ParabolaSpec.length", self.length, "m", field="length"))

    @property
    def before(self) -> float:
        """:math:`l_1 = L/2`, metres from the BVC to the VPI."""
        return self.length / 2.0

    @property
    def after(self) -> float:
        """:math:`l_2 = L/2`, metres from the VPI to the EVC."""
        return self.length / 2.0

    @property
    def degree(self) -> int:
        """2: the parabola is a nonparametric quadratic Bézier curve."""
        return 2

    def conditions(self, grade_in: float, grade_out: float) -> Conditions:
        r"""Endpoint conditions in the local frame: :math:`y_0 = 0`, :math:`\theta_0 = \arctan g_1`,
        :math:`y_2 = (g_1 + g_2) L / 2`; three conditions, degree 2.

        The end grade :math:`g_2` follows: the control point :math:`y_1` is the VPI.
        """
        end_y = grade_in * self.before + grade_out * self.after
        return Conditions(self.length, EndCondition(y=0.0, angle=_angle(grade_in)), EndCondition(y=end_y))

    def _design_options(self) -> tuple:
        """``(form, degree, interior_knots)`` of :func:`~easement.construct.design` for this spec."""
        return "bezier", None, None

    def curve(self, grade_in: float, grade_out: float) -> TransitionCurve:
        """The parabola as a :class:`~easement.curves.TransitionCurve` (local frame, m)."""
        return design(self.conditions(grade_in, grade_out), *self._design_options())


@dataclass(frozen=True)
class PolynomialSpec:
    r"""A polynomial vertical curve: G2 (or G3) joins to both grade lines, built by ``design``.

    Parameters
    ----------
    length : float
        :math:`L`, horizontal length from BVC to EVC, metres (> 0).
    smooth : bool
        ``False``: zero curvature at both ends (G2), 6 conditions: a Bézier
        quintic or a cubic B-spline with 2 interior knots.  ``True``: also
        :math:`d\kappa/dl = 0` at both ends (G3, the paper's case e), 8
        conditions: a Bézier septic or a quartic B-spline with 3 interior knots.
    form : {'bezier', 'bspline'}
    interior_knots : sequence of float, optional
        B-spline only: exactly 2 (G2) or 3 (G3) knots strictly inside (0, 1);
        default evenly spaced (Table 2).
    before : float, optional
        :math:`l_1`, metres from the BVC to the VPI; default :math:`L/2`.

    Notes
    -----
    The conditions put the first 3 (G3: 4) control points on the grade in and
    the last 3 (4) on the grade out (Eqs. 8, 15).  The second derivative is then
    a spline whose only non-zero coefficients are proportional to
    :math:`A\,(\xi_b - l_1)` and :math:`A\,(l_1 - \xi_a)`, where :math:`\xi_a`
    is the abscissa of the last control point on the grade in and
    :math:`\xi_b` that of the first on the grade out.  Each of those two
    coefficients alone governs an end span, so the vertical curvature keeps
    one sign along the whole curve (one high or low point, the grade monotone)
    **if and only if** :math:`\xi_a \le l_1 \le \xi_b`: for :math:`l_1 / L`,
    [2/5, 3/5] (Bézier quintic), [3/7, 4/7] (septic), [1/3, 2/3] (cubic
    B-spline), [3/8, 5/8] (quartic B-spline), with evenly spaced knots.  Other
    values of ``before`` are refused with the range (:attr:`before_range`).

    >>> PolynomialSpec(200).degree, PolynomialSpec(200, smooth=True).degree
    (5, 7)
    >>> PolynomialSpec(200, form="bspline").interior_knots
    (0.3333333333333333, 0.6666666666666666)
    >>> PolynomialSpec(200, smooth=True, form="bspline").before_range
    (75.0, 125.0)
    """

    length: float
    smooth: bool = False
    form: str = "bezier"
    interior_knots: tuple[float, ...] | None = None
    before: float | None = None
    kind: ClassVar[str] = "polynomial"

    def __post_init__(self):
        length = positive("PolynomialSpec.length", self.length, "m", field="length")
        object.__setattr__(self, "length", length)
        if not isinstance(self.smooth, (bool, np.bool_)):
            raise EasementError(f"PolynomialSpec.smooth = {self.smooth!r} must be True (G3) or False (G2)",
                                field="smooth", value=self.smooth)
        object.__setattr__(self, "smooth", bool(self.smooth))
        if self.form not in ("bezier", "bspline"):
            raise EasementError(f"PolynomialSpec.form = {self.form!r} is not known; valid forms: 'bezier', 'bspline'",
                                field="form", value=self.form)
        degree = None
        if self.form == "bspline":
            degree = 4 if self.smooth else 3
            count = 3 if self.smooth else 2
            if self.interior_knots is not None:
                try:
                    knots = tuple(float(k) for k in np.asarray(self.interior_knots, dtype=float).reshape(-1))
                except (TypeError, ValueError):
                    raise EasementError(
                        f"PolynomialSpec.interior_knots = {self.interior_knots!r} must be numbers strictly inside (0, 1)",
                        field="interior_knots", value=self.interior_knots
                    ) from None
                if len(knots) != count:
                    raise EasementError(
                        f"PolynomialSpec.interior_knots = {list(knots)}: a {'G3' if self.smooth else 'G2'} vertical "
                        f"curve is a {'quartic' if self.smooth else 'cubic'} B-spline with exactly {count} interior knots",
                        field="interior_knots", value=list(knots)
                    )
                object.__setattr__(self, "interior_knots", knots)
        elif self.interior_knots is not None:
            raise EasementError(
                f"PolynomialSpec.interior_knots = {self.interior_knots!r} is for form = 'bspline'; a Bézier curve has none",
                field="interior_knots", value=self.interior_knots
            )
        try:
            p, knots, xi = _polynomial_layout(self.smooth, self.form, degree, self.interior_knots)
        except EasementError as error:  # the knots (spacing, range): the only input layout() checks here
            raise error.at("interior_knots") if error.field is None else error from None
        if self.form == "bspline":
            object.__setattr__(self, "interior_knots", tuple(float(k) for k in knots[p + 1 : -(p + 1)]))
        object.__setattr__(self, "_degree", p)
        object.__setattr__(self, "_knots", knots)
        object.__setattr__(self, "_greville", xi)
        before = (length / 2.0 if self.before is None
                  else positive("PolynomialSpec.before", self.before, "m", field="before"))
        lo, hi = self._range(length)
        if not lo <= before <= hi:
            raise EasementError(
                f"PolynomialSpec.before = {before:g} m is {before / length:.4g} of length = {length:g} m; for a "
                f"{self.form} of degree {p} ({'G3' if self.smooth else 'G2'}) the VPI must lie between its last "
                f"control point on the grade in and its first on the grade out: before in [{lo:.6g}, {hi:.6g}] m "
                f"({lo / length:.4g} to {hi / length:.4g} of the length), else the vertical curvature changes sign",
                field="before", value=before
            )
        object.__setattr__(self, "before", before)

    def _unit_conditions(self, delta: float = 1.0, grade_in: float = 0.0, grade_out: float = 0.0, end_y: float = 0.0):
        return _polynomial_conditions(self.smooth, delta, grade_in, grade_out, end_y)

    def _range(self, length: float) -> tuple[float, float]:
        xi = self._greville
        r = 3 if self.smooth else 2
        return float(xi[r] * length), float(xi[xi.size - 1 - r] * length)

    @property
    def after(self) -> float:
        """:math:`l_2 = L - l_1`, metres from the VPI to the EVC."""
        return self.length - self.before

    @property
    def degree(self) -> int:
        """Degree of the curve: Bézier 5 (G2) or 7 (G3); B-spline 3 (G2) or 4 (G3)."""
        return self._degree

    @property
    def knots(self) -> np.ndarray:
        """Full clamped knot vector on [0, 1] of the curve."""
        return self._knots.copy()

    @property
    def before_range(self) -> tuple[float, float]:
        """The allowed ``before`` (m): where the curvature keeps one sign (see the class notes)."""
        return self._range(self.length)

    def conditions(self, grade_in: float, grade_out: float) -> Conditions:
        r"""Endpoint conditions in the local frame (x from the BVC, y from the BVC's elevation).

        Start: :math:`y = 0`, :math:`\theta = \arctan g_1`, :math:`\kappa = 0`
        (and :math:`d\kappa/dl = 0` if smooth); end: :math:`y = g_1 l_1 + g_2 l_2`,
        :math:`\theta = \arctan g_2`, :math:`\kappa = 0` (and :math:`d\kappa/dl = 0`).
        """
        end_y = grade_in * self.before + grade_out * self.after
        return self._unit_conditions(self.length, grade_in, grade_out, end_y)

    def _design_options(self) -> tuple:
        """``(form, degree, interior_knots)`` of :func:`~easement.construct.design` for this spec."""
        return self.form, self._degree, None if self.form == "bezier" else self.interior_knots

    def curve(self, grade_in: float, grade_out: float) -> TransitionCurve:
        """The vertical curve as a :class:`~easement.curves.TransitionCurve` (local frame, m)."""
        return design(self.conditions(grade_in, grade_out), *self._design_options())


def _polynomial_conditions(smooth: bool, delta: float = 1.0, grade_in: float = 0.0, grade_out: float = 0.0,
                           end_y: float = 0.0) -> Conditions:
    """The endpoint conditions of a :class:`PolynomialSpec` (see :meth:`PolynomialSpec.conditions`)."""
    rate = 0.0 if smooth else None
    return Conditions(
        delta,
        EndCondition(y=0.0, angle=_angle(grade_in), curvature=0.0, curvature_rate=rate),
        EndCondition(y=end_y, angle=_angle(grade_out), curvature=0.0, curvature_rate=rate),
    )


@functools.lru_cache(maxsize=256)
def _polynomial_layout(smooth: bool, form: str, degree, interior_knots) -> tuple:
    """``(degree, knots, greville abscissae)`` of a :class:`PolynomialSpec`, read-only arrays on [0, 1].

    They depend on the options alone, not on the length: computed once per
    options (:func:`easement.construct.layout` of the unit conditions).  A
    refused layout raises, and is not kept.
    """
    p, knots = layout(_polynomial_conditions(smooth), form, degree, interior_knots)
    knots = np.array(knots, dtype=float)
    knots.setflags(write=False)
    xi = np.array(bspline.greville(knots, p), dtype=float)
    xi.setflags(write=False)
    return p, knots, xi


@dataclass(frozen=True, eq=False)
class VerticalCurve:
    """One vertical curve of a profile, at interior VPI ``vpi``; built by :class:`VerticalProfile`.

    Parameters
    ----------
    vpi : int
        Index of its VPI in the profile (0-based).
    station, elevation : float
        The VPI, metres.
    grade_in, grade_out : float
        :math:`g_1`, :math:`g_2` as fractions.
    spec : ParabolaSpec or PolynomialSpec

    Attributes
    ----------
    curve : TransitionCurve
        The curve in its local frame: elevation(s) = ``datum + curve.y(s - bvc)``.
    """

    vpi: int
    station: float
    elevation: float
    grade_in: float
    grade_out: float
    spec: ParabolaSpec | PolynomialSpec

    def __post_init__(self):
        if self.grade_out == self.grade_in:
            raise EasementError(
                f"VPI {self.vpi} (station {self.station:g} m): the grade does not change "
                f"({100 * self.grade_in:g} % in and out), so a vertical curve there is a straight line; give no curve",
                field=f"profile.vpi[{self.vpi}].curve"
            )
        try:
            curve = self.spec.curve(self.grade_in, self.grade_out)
        except EasementError as error:  # the design of computed conditions: it names the VPI, not its own keys
            raise error.with_field(f"profile.vpi[{self.vpi}]") from None
        object.__setattr__(self, "curve", curve)

    @classmethod
    def _designed(cls, vpi: int, station: float, elevation: float, grade_in: float, grade_out: float, spec,
                  curve: TransitionCurve) -> VerticalCurve:
        """The curve with its design already made (``spec.curve(grade_in, grade_out)``, by :func:`_design_curves`).

        For :class:`VerticalProfile`, which has refused a grade change of 0 already.
        """
        self = object.__new__(cls)
        for name, value in (("vpi", vpi), ("station", station), ("elevation", elevation), ("grade_in", grade_in),
                            ("grade_out", grade_out), ("spec", spec), ("curve", curve)):
            object.__setattr__(self, name, value)
        return self

    # ------------------------------------------------------------ geometry
    @property
    def kind(self) -> str:
        """``'parabola'`` or ``'polynomial'``."""
        return self.spec.kind

    @property
    def length(self) -> float:
        """:math:`L`, horizontal length in metres."""
        return self.spec.length

    @property
    def before(self) -> float:
        """:math:`l_1`, metres from the BVC to the VPI."""
        return self.spec.before

    @property
    def after(self) -> float:
        """:math:`l_2`, metres from the VPI to the EVC."""
        return self.spec.after

    @property
    def bvc(self) -> float:
        """Station of the BVC (PVC), metres."""
        return self.station - self.before

    @property
    def evc(self) -> float:
        """Station of the EVC (PVT), metres."""
        return self.station + self.after

    @property
    def datum(self) -> float:
        """Elevation of the BVC (m): the local y = 0 of :attr:`curve`."""
        return self.elevation - self.grade_in * self.before

    @property
    def bvc_elevation(self) -> float:
        """Elevation of the BVC on the grade in, metres."""
        return self.datum

    @property
    def evc_elevation(self) -> float:
        """Elevation of the EVC on the grade out, metres."""
        return self.elevation + self.grade_out * self.after

    @property
    def grade_change(self) -> float:
        """:math:`A = g_2 - g_1` as a fraction (positive: sag, negative: crest)."""
        return self.grade_out - self.grade_in

    @property
    def grade_change_percent(self) -> float:
        """:math:`A` in percent."""
        return 100.0 * self.grade_change

    @property
    def is_crest(self) -> bool:
        """True for a crest (A < 0), False for a sag (A > 0)."""
        return self.grade_change < 0

    @property
    def k(self) -> float:
        """:math:`K = L / |A|` in m per % of grade change (the length per percent)."""
        return self.length / abs(self.grade_change_percent)

    @cached_property
    def _sharpest(self) -> tuple[float, float]:
        """``(x, y'')`` where |y''| is largest: span ends and the zeros of y''' on each span (:func:`_sharpest_of`)."""
        return _sharpest_of([self.curve])[0]

    @property
    def radius(self) -> float:
        r"""The smallest engineering radius :math:`1/z''` over the curve, metres, signed (+ sag).

        For a parabola :math:`z''` is constant and this is :math:`\pm 100 K`.  A
        polynomial curve of the same length is sharper in its middle: for a
        symmetric one :math:`100 K / |R|` is 1.5 (Bézier and cubic B-spline, G2),
        1.875 (Bézier, G3) or 2 (quartic B-spline, G3).
        """
        return 1.0 / self._sharpest[1]

    @property
    def sharpest_station(self) -> float:
        """Station (m) where :attr:`radius` is reached (for a parabola, the BVC: it is constant)."""
        return self.bvc + self._sharpest[0]

    @property
    def middle_ordinate(self) -> float:
        """Elevation of the curve at the VPI's station minus the VPI's elevation, m (parabola: A L / 8)."""
        return float(self._eval(np.array([self.station]), 0)[0]) - self.elevation

    @cached_property
    def turning_point(self) -> ProfileKeyPoint | None:
        """The high point of a crest or low point of a sag, where the grade is 0, if it lies on [BVC, EVC].

        The grade is monotone along the curve (the curvature keeps one sign), so
        there is at most one; it exists when :math:`g_1 g_2 \\le 0`.  Located to
        full double precision by bisection on the grade.
        """
        g1, g2 = self.grade_in, self.grade_out
        if g1 * g2 > 0:
            return None
        name = "HIGH" if self.is_crest else "LOW"
        if g1 == 0.0:
            return ProfileKeyPoint(name, self.bvc, self.bvc_elevation, self.vpi)
        if g2 == 0.0:
            return ProfileKeyPoint(name, self.evc, self.evc_elevation, self.vpi)
        return self._turning_at(float(_grade_zeros([self.curve])[0]))

    @property
    def _searches_turning(self) -> bool:
        """True if :attr:`turning_point` needs the root search of the grade (``g1 g2 < 0``)."""
        return self.grade_in * self.grade_out < 0

    def _turning_at(self, x: float) -> ProfileKeyPoint:
        """The high or low point at local abscissa ``x`` (m from the BVC), the root of the grade."""
        return _turning_points([self], [x])[0]

    @property
    def key_points(self) -> tuple[ProfileKeyPoint, ...]:
        """BVC, VPI, EVC and the high/low point (if any), sorted by station."""
        return self._key_points(_elevations([self], [self.station])[0])

    def _key_points(self, curve_at_vpi: float) -> tuple[ProfileKeyPoint, ...]:
        """:attr:`key_points`, given the curve's elevation at the VPI's station (m)."""
        points = [
            ProfileKeyPoint("BVC", self.bvc, self.bvc_elevation, self.vpi),
            ProfileKeyPoint("VPI", self.station, self.elevation + (curve_at_vpi - self.elevation), self.vpi),
            ProfileKeyPoint("EVC", self.evc, self.evc_elevation, self.vpi),
        ]
        if self.turning_point is not None:
            points.append(self.turning_point)
        return tuple(sorted(points, key=lambda p: p.station))

    def _eval(self, stations: np.ndarray, order: int) -> np.ndarray:
        """d^order z / ds^order at stations on [BVC, EVC] (already checked)."""
        # The stations lie on [bvc, evc]; clip only the rounding of s - bvc at the ends.
        x = np.clip(stations - self.bvc, 0.0, self.curve.delta)
        # The curve's own evaluation (TransitionCurve.derivative) without its domain check: x is on [0, Δ].
        flat = x.reshape(-1)
        values = piecewise.evaluate(self.curve.pieces, np.zeros(flat.size, dtype=np.intp), flat, order).reshape(x.shape)
        return values + self.datum if order == 0 else values


class ProfileElement(NamedTuple):
    """One element of the profile between two stations.

    ``kind`` is ``'grade'`` (a straight grade), ``'parabola'`` or
    ``'polynomial'``; ``start``, ``end`` are stations and ``elevation_start``
    the elevation at ``start`` (m); ``grade_start``, ``grade_end`` fractions;
    ``vpi`` the index of the VPI of a curve, or, for a grade, of the VPI that
    begins its grade line; ``curve`` the :class:`VerticalCurve` or ``None``.
    """

    kind: str
    start: float
    end: float
    elevation_start: float
    grade_start: float
    grade_end: float
    vpi: int
    curve: VerticalCurve | None

    @property
    def length(self) -> float:
        """Horizontal length in metres."""
        return self.end - self.start


def _vpi_array(vpis) -> np.ndarray:
    try:
        a = np.array(vpis, dtype=float)
    except (TypeError, ValueError):
        raise EasementError(
            f"vpis = {vpis!r} must be (station, elevation) pairs in metres, shape (k, 2) with k >= 2",
            field="profile.vpi"
        ) from None
    if a.ndim != 2 or a.shape[1] != 2 or a.shape[0] < 2:
        raise EasementError(
            f"vpis must be (station, elevation) pairs in metres, shape (k, 2) with k >= 2; got shape {a.shape}",
            field="profile.vpi"
        )
    bad = np.flatnonzero(~np.all(np.isfinite(a), axis=1))
    if bad.size:
        raise EasementError(f"VPI {bad[0]} = {a[bad[0]].tolist()} must be a finite (station, elevation) in metres",
                            field=f"profile.vpi[{bad[0]}]")
    steps = np.flatnonzero(np.diff(a[:, 0]) <= 0)
    if steps.size:
        i = int(steps[0]) + 1
        raise EasementError(
            f"VPI {i} (station {a[i, 0]:g} m) is not after VPI {i - 1} (station {a[i - 1, 0]:g} m); "
            "VPI stations must strictly increase", field=f"profile.vpi[{i}].station", value=float(a[i, 0])
        )
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class VerticalProfile:
    """A vertical alignment: VPIs joined by grades and vertical curves.

    Parameters
    ----------
    vpis : array_like, shape (k, 2)
        (station, elevation) of each VPI, metres, stations strictly increasing,
        k >= 2.  The first and last VPIs are the ends of the profile.
    specs : sequence of ParabolaSpec, PolynomialSpec or None, optional
        One per interior VPI (VPI 1 … k − 2): its vertical curve, or ``None``
        for a bare grade break.  Default: no curves.
    tolerance : float
        Metres by which the lengths of two neighbouring curves (or of a curve and
        the start or end of the profile) may exceed the VPI spacing, for
        rounding of decimal inputs; beyond it the curves overlap.  Default 1e-9.
    grade_tolerance : float
        A curve at a VPI whose grade change :math:`|A|` (a fraction) is at most
        this is refused: the VPI does not change the grade, and the curve would
        be a straight line with an infinite K.  Give ``None`` there instead (or
        drop the VPI).  Default 1e-12.

    Attributes
    ----------
    curves : tuple of VerticalCurve
        The vertical curves, in station order (``VerticalCurve.vpi`` is the VPI).
    elements : tuple of ProfileElement
        Grades and curves tiling [start, end] without gaps, in station order.

    Raises
    ------
    EasementError
        Naming the VPI (0-based index and station): stations not strictly
        increasing, overlapping curves, a curve with no grade change, a spec that
        is not a spec; :class:`~easement.errors.DomainError` for stations outside
        the profile when evaluating.
    """

    vpis: np.ndarray
    specs: tuple | None = None
    tolerance: float = 1e-9
    grade_tolerance: float = 1e-12

    def __post_init__(self):
        a = _vpi_array(self.vpis)
        object.__setattr__(self, "vpis", a)
        k = a.shape[0]
        for name in ("tolerance", "grade_tolerance"):
            object.__setattr__(self, name, nonnegative(name, getattr(self, name), None))
        specs = self._spec_tuple(self.specs, k)
        object.__setattr__(self, "specs", specs)
        s, e = a[:, 0], a[:, 1]
        grades = np.diff(e) / np.diff(s)
        grades.setflags(write=False)
        object.__setattr__(self, "_grades", grades)

        curves: dict[int, VerticalCurve] = {}
        wanted = [i for i, spec in enumerate(specs, start=1)
                  if spec is not None and abs(grades[i] - grades[i - 1]) > self.grade_tolerance]
        designed = dict(zip(wanted, _design_curves([(specs[i - 1], float(grades[i - 1]), float(grades[i]))
                                                    for i in wanted])))
        for i, spec in enumerate(specs, start=1):
            if spec is None:
                continue
            change = grades[i] - grades[i - 1]
            if abs(change) <= self.grade_tolerance:
                raise EasementError(
                    f"VPI {i} (station {s[i]:g} m): the grade does not change ({100 * grades[i - 1]:.6g} % in, "
                    f"{100 * grades[i]:.6g} % out, |A| = {abs(change):.3g} <= grade_tolerance = "
                    f"{self.grade_tolerance:g}), so a vertical curve there is a straight line; give None for this VPI",
                    field=f"profile.vpi[{i}].curve"
                )
            if designed.get(i) is not None:
                curves[i] = VerticalCurve._designed(i, float(s[i]), float(e[i]), float(grades[i - 1]),
                                                    float(grades[i]), spec, designed[i])
            else:  # its own design, which raises what it raises
                curves[i] = VerticalCurve(i, float(s[i]), float(e[i]), float(grades[i - 1]), float(grades[i]), spec)
        self._check_spacing(curves, s)
        object.__setattr__(self, "curves", tuple(curves[i] for i in sorted(curves)))
        object.__setattr__(self, "elements", self._build_elements(curves, s, e, grades))
        starts = np.array([el.start for el in self.elements])
        starts.setflags(write=False)
        object.__setattr__(self, "_starts", starts)

    @staticmethod
    def _spec_tuple(specs, k: int) -> tuple:
        if specs is None:
            return (None,) * (k - 2)
        if isinstance(specs, (str, bytes, ParabolaSpec, PolynomialSpec)) or not hasattr(specs, "__len__"):
            raise EasementError(
                f"specs = {specs!r} must be a sequence with one ParabolaSpec, PolynomialSpec or None per interior VPI",
                field="specs"
            )
        specs = tuple(specs)
        if len(specs) != k - 2:
            raise EasementError(
                f"specs has {len(specs)} entries, but {k} VPIs have {k - 2} interior VPIs (VPI 1 to {k - 2}); "
                "give one ParabolaSpec, PolynomialSpec or None for each", field="specs"
            )
        for i, spec in enumerate(specs, start=1):
            if spec is not None and not isinstance(spec, (ParabolaSpec, PolynomialSpec)):
                raise EasementError(
                    f"VPI {i}: specs[{i - 1}] = {spec!r} is not a vertical curve; give ParabolaSpec(length), "
                    "PolynomialSpec(length, ...) or None", field=f"profile.vpi[{i}].curve"
                )
        return specs

    def _check_spacing(self, curves: dict, s: np.ndarray) -> None:
        last = s.size - 1
        for j in range(last):
            after = curves[j].after if j in curves else 0.0
            before = curves[j + 1].before if j + 1 in curves else 0.0
            spacing = float(s[j + 1] - s[j])
            if after + before <= spacing + self.tolerance:
                continue
            if j == 0:
                raise EasementError(
                    f"VPI 1 (station {s[1]:g} m): its vertical curve starts {before:g} m before the VPI, before the "
                    f"start of the profile at VPI 0 (station {s[0]:g} m, {spacing:g} m away); shorten it",
                    field="profile.vpi[1].length"
                )
            if j + 1 == last:
                raise EasementError(
                    f"VPI {j} (station {s[j]:g} m): its vertical curve ends {after:g} m after the VPI, after the end "
                    f"of the profile at VPI {last} (station {s[last]:g} m, {spacing:g} m away); shorten it",
                    field=f"profile.vpi[{j}].length"
                )
            raise EasementError(
                f"VPI {j} (station {s[j]:g} m) and VPI {j + 1} (station {s[j + 1]:g} m): the vertical curves "
                f"overlap: {after:g} m after VPI {j} + {before:g} m before VPI {j + 1} = {after + before:g} m "
                f"exceeds their spacing of {spacing:g} m; shorten them", field=f"profile.vpi[{j}].length"
            )

    @staticmethod
    def _build_elements(curves: dict, s, e, grades) -> tuple[ProfileElement, ...]:
        out: list[ProfileElement] = []
        cursor = float(s[0])
        for i in range(1, s.size):
            j = i - 1  # the grade line from VPI j to VPI i
            curve = curves.get(i)
            stop = curve.bvc if curve is not None else float(s[i])
            if stop > cursor:
                g = float(grades[j])
                out.append(ProfileElement("grade", cursor, stop, float(e[j] + g * (cursor - s[j])), g, g, j, None))
            if curve is not None:
                out.append(ProfileElement(curve.kind, curve.bvc, curve.evc, curve.bvc_elevation,
                                          curve.grade_in, curve.grade_out, i, curve))
                cursor = curve.evc
            else:
                cursor = max(cursor, float(s[i]))
        return tuple(out)

    # ------------------------------------------------------------------ data
    @property
    def stations(self) -> np.ndarray:
        """VPI stations ``(k,)``, metres."""
        return self.vpis[:, 0]

    @property
    def elevations(self) -> np.ndarray:
        """VPI elevations ``(k,)``, metres."""
        return self.vpis[:, 1]

    @property
    def grades(self) -> np.ndarray:
        """Grades ``(k - 1,)`` between consecutive VPIs, fractions."""
        return self._grades

    @property
    def grades_percent(self) -> np.ndarray:
        """Grades ``(k - 1,)`` in percent."""
        return 100.0 * self._grades

    @property
    def grade_changes(self) -> np.ndarray:
        """:math:`A = g_{i} - g_{i-1}` at the interior VPIs, ``(k - 2,)``, fractions."""
        return np.diff(self._grades)

    @property
    def start(self) -> float:
        """First station of the profile (VPI 0), metres."""
        return float(self.vpis[0, 0])

    @property
    def end(self) -> float:
        """Last station of the profile, metres."""
        return float(self.vpis[-1, 0])

    def key_points(self) -> tuple[ProfileKeyPoint, ...]:
        """START, every curve's BVC / VPI / EVC / HIGH or LOW, bare VPIs, END; sorted by station."""
        points = [ProfileKeyPoint("START", self.start, float(self.vpis[0, 1]), 0)]
        self._find_turning_points()
        by_vpi = {c.vpi: (c, z) for c, z in zip(self.curves, _elevations(self.curves, [c.station for c in self.curves]))}
        for i in range(1, self.vpis.shape[0] - 1):
            if i in by_vpi:
                curve, z = by_vpi[i]
                points.extend(curve._key_points(z))  # each curve's key_points, its elevations found together
            else:
                points.append(ProfileKeyPoint("VPI", float(self.vpis[i, 0]), float(self.vpis[i, 1]), i))
        last = self.vpis.shape[0] - 1
        points.append(ProfileKeyPoint("END", self.end, float(self.vpis[last, 1]), last))
        return tuple(sorted(points, key=lambda p: p.station))

    def radii(self) -> np.ndarray:
        """Each curve's :attr:`VerticalCurve.radius` (m, signed, + sag), in curve order, from one batched search.

        The curves' own figures, bit for bit (:func:`_sharpest_of`); each curve
        keeps its own (``curve.radius`` then costs nothing).

        >>> p = VerticalProfile([(0, 100), (200, 104), (400, 100)], [ParabolaSpec(100.0)])
        >>> p.radii().round(6).tolist(), round(p.curves[0].radius, 6)
        ([-2500.0], -2500.0)
        """
        pending = [c for c in self.curves if "_sharpest" not in c.__dict__]
        for c, found in zip(pending, _sharpest_of([c.curve for c in pending])):
            c.__dict__["_sharpest"] = found
        return readonly(np.array([c.radius for c in self.curves], dtype=float))

    def _find_turning_points(self) -> None:
        """Every curve's :attr:`VerticalCurve.turning_point` not yet known, from one batched root search.

        Bit for bit the curve's own search (:func:`_grade_zeros` runs each curve as if alone).
        """
        pending = [c for c in self.curves if "turning_point" not in c.__dict__ and c._searches_turning]
        for c, point in zip(pending, _turning_points(pending, _grade_zeros([c.curve for c in pending]).tolist())):
            c.__dict__["turning_point"] = point

    # ------------------------------------------------------------ evaluation
    def _stations(self, station) -> np.ndarray:
        try:
            s = np.asarray(station, dtype=float)
        except (TypeError, ValueError):
            raise DomainError(f"station = {station!r} must be numbers in metres", field="station") from None
        if not np.all(np.isfinite(s)):
            raise DomainError(f"station must be finite numbers in metres, got {s.tolist()}", field="station")
        if s.size and (s.min() < self.start or s.max() > self.end):
            bad = s.min() if s.min() < self.start else s.max()
            raise DomainError(
                f"station = {float(bad)!r} m is outside the profile [{self.start!r}, {self.end!r}] m",
                field="station", value=float(bad)
            )
        return s

    def _eval(self, flat: np.ndarray, order: int) -> np.ndarray:
        """d^order z / ds^order at checked stations ``(m,)``; at a joint, the element starting there."""
        index = np.clip(np.searchsorted(self._starts, flat, side="right") - 1, 0, len(self.elements) - 1)
        out = np.empty(flat.shape)
        # Stations grouped by element (sorted runs): O(m log m + elements hit), not m per element.
        order_by = np.argsort(index, kind="stable")
        runs = np.split(order_by, np.flatnonzero(np.diff(index[order_by])) + 1) if flat.size else ()
        for mask in runs:
            element = self.elements[int(index[mask[0]])]
            if element.curve is not None:
                out[mask] = element.curve._eval(flat[mask], order)
            elif order == 0:
                j = element.vpi
                out[mask] = self.vpis[j, 1] + element.grade_start * (flat[mask] - self.vpis[j, 0])
            else:
                out[mask] = element.grade_start if order == 1 else 0.0
        return out

    def _apply(self, station, formula, orders):
        """``formula(*derivatives)`` at stations: always on a flat array, so scalars and arrays agree bit for bit."""
        s = self._stations(station)
        flat = s.reshape(-1)
        return formula(*(self._eval(flat, j) for j in orders)).reshape(s.shape)[()]

    def elevation(self, station):
        """Elevation (m) at stations (m); scalar in, scalar out, any shape kept."""
        return self._apply(station, lambda z: z, (0,))

    def grade(self, station):
        """Grade dz/ds at stations (m), as a fraction."""
        return self._apply(station, lambda g: g, (1,))

    def grade_percent(self, station):
        """Grade at stations (m), in percent."""
        return self._apply(station, lambda g: 100.0 * g, (1,))

    def vertical_curvature(self, station):
        r"""Vertical curvature :math:`z''/(1+z'^2)^{3/2}` in 1/m at stations (m), positive in a sag."""
        return self._apply(station, analysis.curvature, (1, 2))

    def vertical_curvature_rate(self, station):
        r"""dκ/dl of the vertical curvature along the profile's arc length, 1/m² (Eq. 16)."""
        return self._apply(station, analysis.curvature_rate, (1, 2, 3))


def _design_curves(items) -> list:
    """``spec.curve(grade_in, grade_out)`` of each ``(spec, grade_in, grade_out)``, designed in batches.

    The curves of one plan (:func:`easement.construct.plan`: one pattern of
    conditions and options) are the rows of one
    :func:`easement.construct.design_rows` call, whose arithmetic is row by row:
    each curve is the one :func:`~easement.construct.design` gives, bit for
    bit.  If any batch is refused, every curve is ``None`` and each is then
    designed alone (which raises its own error, naming its VPI).
    """
    try:
        conditions = [spec.conditions(g1, g2) for spec, g1, g2 in items]
        options = [spec._design_options() for spec, _, _ in items]
        groups: dict[int, tuple] = {}
        for n, (c, o) in enumerate(zip(conditions, options)):
            recipe = construct.plan(c, *o)
            groups.setdefault(id(recipe), (recipe, o[0], []))[2].append(n)
        out: list = [None] * len(items)
        for recipe, form, rows in groups.values():
            for n, curve in zip(rows, construct.design_group(recipe, form, [conditions[n] for n in rows])):
                out[n] = curve
        return out
    except EasementError:
        return [None] * len(items)


def _third_roots(thirds: np.ndarray) -> list:
    """The real roots in [0, 1] of each column of ``thirds`` ``(p - 2, m)``, power coefficients of y''' on a span.

    Round-off leaves a tiny leading coefficient where y''' is of lower degree (a
    symmetric quintic's y''' is linear): it is dropped (trimmed as
    :func:`numpy.polynomial.polyutils.trimcoef` does, at 1e-12 of the column's
    largest), or the companion matrix loses the real root.  Columns of one
    trimmed length share one :func:`numpy.linalg.eigvals` call on their
    companion matrices (built and sorted as
    :func:`numpy.polynomial.polynomial.polyroots` builds and sorts one); a
    column of zeros has no roots: ``None``.
    """
    magnitude = np.abs(thirds)
    large = magnitude > 1e-12 * np.max(magnitude, axis=0)
    # The length up to the last coefficient above the tolerance (0: none is, the zero polynomial).
    sizes = np.where(large.any(axis=0), thirds.shape[0] - np.argmax(large[::-1], axis=0), 0)
    out: list = [None] * thirds.shape[1]
    for size in np.unique(sizes).tolist():
        if size == 0:
            continue
        columns = np.flatnonzero(sizes == size)
        c = thirds[:size, columns].T
        if size == 1:
            roots = np.empty((columns.size, 0))
        elif size == 2:
            roots = -c[:, :1] / c[:, 1:]
        else:
            n = size - 1
            companion = np.zeros((columns.size, n, n))
            companion[:, np.arange(1, n), np.arange(n - 1)] = 1.0
            companion[:, :, -1] -= c[:, :-1] / c[:, -1:]
            roots = np.linalg.eigvals(companion)
            roots.sort(axis=-1)
        for k, r in zip(columns.tolist(), roots):
            r = r[np.abs(r.imag) < 1e-9].real
            out[k] = r[(r >= 0) & (r <= 1)]
    return out


def _elevations(curves, stations) -> list:
    """The elevation (m) of each of ``curves`` (:class:`VerticalCurve`) at its station of ``stations`` (on
    [BVC, EVC]), as floats: :meth:`VerticalCurve._eval` of each, in one evaluation per group of curves of one
    degree and span count (the stacked stores; the same arithmetic, element by element)."""
    out: list = [None] * len(curves)
    groups: dict[tuple, list[int]] = {}
    for i, c in enumerate(curves):
        groups.setdefault((c.curve.degree, c.curve.breakpoints.size), []).append(i)
    for which in groups.values():
        members = [curves[i] for i in which]
        x = np.clip(np.array([stations[i] for i in which]) - np.array([c.bvc for c in members]), 0.0,
                    np.array([c.curve.delta for c in members]))
        rows = np.arange(len(members))
        z = (piecewise.evaluate(stack_pieces([c.curve for c in members]), rows, x, 0)
             + np.array([c.datum for c in members]))
        for i, value in zip(which, z.tolist()):
            out[i] = value
    return out


def _turning_points(curves, xs) -> list:
    """The high or low point of each of ``curves`` at its local abscissa of ``xs`` (m from the BVC, the root of
    its grade), the elevations in one batch (:func:`_elevations`)."""
    stations = [min(max(c.bvc + x, c.bvc), c.evc) for c, x in zip(curves, xs)]
    return [ProfileKeyPoint("HIGH" if c.is_crest else "LOW", s, z, c.vpi)
            for c, s, z in zip(curves, stations, _elevations(curves, stations))]


def _sharpest_of(curves) -> list:
    """``(x, y'')`` where |y''| is largest on each of ``curves`` (:class:`~easement.curves.TransitionCurve`).

    The candidates are the span ends and, for a degree of 3 or more, the zeros
    of y''' inside each span (:func:`_third_roots` of the power form of every
    span of every curve of one degree and span count at once: to_power and
    polyder work coefficient by coefficient); y'' at all of them is one
    :func:`easement.piecewise.evaluate` of the curves' stacked stores.  A
    parabola's third derivative is 0: no candidates inside.  Each curve's
    figures are those of its own search (the first largest candidate in the
    order: the span ends, then the roots span by span).
    """
    out: list = [None] * len(curves)
    groups: dict[tuple, list[int]] = {}
    for i, c in enumerate(curves):
        groups.setdefault((c.degree, c.breakpoints.size), []).append(i)
    for (degree, size), which in groups.items():
        members = [curves[i] for i in which]
        spans = size - 1
        candidates = [[c.breakpoints] for c in members]
        if degree >= 3:
            power = bernstein.to_power(np.concatenate([c.pieces.by_order[0][0].T for c in members], axis=1))
            roots = _third_roots(polynomial.polyder(power, 3))
            for n, c in enumerate(members):
                breaks = c.pieces.breaks[0]
                for s in range(spans):
                    r = roots[n * spans + s]
                    if r is not None:
                        candidates[n].append(breaks[s] + (breaks[s + 1] - breaks[s]) * r)
        x = [np.concatenate(parts) for parts in candidates]
        counts = [v.size for v in x]
        rows = np.repeat(np.arange(len(members)), counts)
        second = piecewise.evaluate(stack_pieces(members), rows, np.concatenate(x), 2)
        start = 0
        for i, v, count in zip(which, x, counts):
            here = second[start:start + count]
            k = int(np.argmax(np.abs(here)))
            out[i] = (float(v[k]), float(here[k]))
            start += count
    return out


def _grade_zeros(curves) -> np.ndarray:
    """The first zero of y' inside (0, Δ) of each curve (local frame, m), one sign-change search for all.

    Curves of one degree and span count share one store
    (:class:`~easement.piecewise.Pieces`) and one call of
    :func:`easement.kernels.roots.sign_change_roots`, which treats each interval
    as if it were alone (its own samples, 16 per span and unit of degree, its
    breakpoints as hints, no margin): each curve's result is that of its own
    search, bit for bit, in O(curves) numpy work, not one Python search per curve.
    """
    out = np.full(len(curves), np.nan)
    groups: dict[tuple, list[int]] = {}
    for i, c in enumerate(curves):
        groups.setdefault((c.degree, c.breakpoints.size), []).append(i)
    for (degree, breaks), which in groups.items():
        pieces = stack_pieces([curves[i] for i in which])
        hints = np.concatenate([curves[i].breakpoints for i in which])
        hint_ids = np.repeat(np.arange(len(which)), breaks)
        deltas = np.array([curves[i].delta for i in which], dtype=float)
        roots, _, ids = sign_change_roots(lambda k, x: piecewise.evaluate(pieces, k, x, 1), np.zeros(len(which)),
                                          deltas, hints, hint_ids, 16 * degree * breaks, 0.0)
        first = np.flatnonzero(np.r_[True, ids[1:] != ids[:-1]]) if ids.size else np.empty(0, dtype=int)
        out[np.asarray(which)[ids[first]]] = roots[first]
    return out


def route_points(horizontal, profile: VerticalProfile, stations) -> np.ndarray:
    """3D points (easting, northing, elevation) of a route, metres.

    Parameters
    ----------
    horizontal : object
        Anything with ``point(stations) -> (m, 2)`` (easting, northing) for an
        array of ``m`` stations, such as a horizontal alignment.
    profile : VerticalProfile
    stations : float or array_like, shape (m,)
        Stations in metres, inside the profile.

    Returns
    -------
    ndarray, shape ``stations.shape + (3,)``

    >>> class Straight:                       # a stand-in: due east from (1000, 2000)
    ...     def point(self, s):
    ...         s = np.asarray(s, dtype=float)
    ...         return np.stack([1000 + s, np.full_like(s, 2000.0)], axis=-1)
    >>> p = VerticalProfile([(0, 50), (100, 52)])
    >>> route_points(Straight(), p, [0, 50]).tolist()
    [[1000.0, 2000.0, 50.0], [1050.0, 2000.0, 51.0]]
    """
    if not isinstance(profile, VerticalProfile):
        raise EasementError(f"profile = {profile!r} is not a VerticalProfile")
    s = profile._stations(stations)
    z = profile._eval(s.reshape(-1), 0)
    point = getattr(horizontal, "point", None)
    if not callable(point):
        raise EasementError(
            f"horizontal = {horizontal!r} has no point(stations) method giving (m, 2) easting, northing"
        )
    xy = np.asarray(point(s.reshape(-1)), dtype=float)
    if xy.shape != (z.size, 2):
        raise EasementError(
            f"horizontal.point returned shape {xy.shape} for {z.size} stations; it must return ({z.size}, 2)"
        )
    return np.column_stack([xy, z]).reshape(s.shape + (3,))
