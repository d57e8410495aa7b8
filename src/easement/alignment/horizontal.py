r"""Horizontal alignments laid out from intersection points (PIs), with the paper's transitions.

A designer gives a start point, the PIs (easting, northing, m) and an end
point; the tangents between them are straight lines, and at each PI one curve
turns from the incoming tangent to the outgoing one:

* :class:`ArcSpec` — a circular arc of radius R, tangent to both lines
  (tangent length :math:`T = R\tan(I/2)`, I the deflection);
* :class:`TransitionArcTransitionSpec` — a circular arc between two
  polynomial transitions (:class:`TransitionSpec`: the paper's case a,
  G2 at both ends, or case d, G3 "smooth curvature" at both ends), each given
  by its length Δ along the arc's end tangent (or its arc length) and Kobryń's
  shape parameter :math:`C = R\tan\theta_0/\Delta`;
* :class:`GeneralTransitionSpec` — Kobryń's general transition (the paper's
  case e, G3 to both lines) with no arc, given by its two tangent lengths or by
  the minimum radius wanted.

:meth:`HorizontalAlignment.from_pis` lays the curves out, checks that the
layout is possible (an impossible one is a :class:`LayoutError` naming the
PI) and returns an immutable :class:`HorizontalAlignment`: the elements in
the direction of travel (:mod:`~easement.alignment.elements`), stationed by
arc length (:class:`~easement.alignment.stationing.StationedPath`), with its
element table, key points, joints and setting-out.

Conventions: map coordinates (easting, northing) in metres; bearings in
degrees clockwise from grid north at the user-facing edge, directions in
radians counter-clockwise from east inside; signed curvature positive for a
left (counter-clockwise) turn.

Transition–arc–transition layout
--------------------------------
Each transition is designed in the paper's local frame (x along the arc's end
tangent, start at the origin on the line, end at x = Δ on the arc):
:math:`\tan\theta_0 = -\sigma C\Delta/R` with σ = +1 for a left turn and −1
for a right one, :math:`\kappa_0 = 0` (and smooth curvature for case d), end
tangent :math:`\theta_n = 0` and curvature :math:`\kappa_n = \sigma/R`.  From
the **actual** end point and end angle of that polynomial (no clothoid
formulas), in the frame of the line (origin TS, x along the line), with end
point (X, Y) and turned angle τ, the circle of radius R tangent at the end has
its centre at

.. math::
   k = X - \sigma R\sin\tau, \qquad d = |Y + \sigma R\cos\tau| = R + p,

(k the abscissa of the shifted centre, p the shift).  With the entry's
(k₁, d₁), the exit's (k₂, d₂) and the deflection I (unsigned), the centre lies
d₁ from the back tangent and d₂ from the forward tangent, which gives the
tangent lengths from the PI

.. math::
   T_1 = k_1 + \frac{d_2 - d_1\cos I}{\sin I}, \qquad
   T_2 = k_2 + \frac{d_1 - d_2\cos I}{\sin I}

(:math:`T = k + (R + p)\tan(I/2)` when both are alike) and the arc's angle
:math:`\alpha = I - \tau_1 - \tau_2`, which must be positive.  The exit
transition is the same kind of curve designed from the forward tangent
backwards and travelled in reverse
(:class:`~easement.alignment.elements.Transition` with ``reverse=True``).

Monotone curvature and the shape parameter
------------------------------------------
The designed shape depends only on C and λ = Δ/R (scale x and y by Δ).  The
curvature grows monotonically from 0 to 1/R along the transition exactly for

=====  ===========  ==================================
case   form         C
=====  ===========  ==================================
a      bezier       [1/3, 2/3]        (Kobryń)
a      bspline      [1/4, 3/4]
d      bezier       [2/5, 3/5 + λ²/20]
d      bspline      [1/3, 2/3 + λ²/9]
=====  ===========  ==================================

(:func:`shape_range`; derivation in ``docs/alignment.md``).  Values outside are
refused with a message that gives the range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ..conditions import EndCondition, preset
from ..construct import FORMS, design
from ..curves import TransitionCurve
from ..errors import EasementError, LayoutError
from ..placement import PlacedCurve, Placement
from ..validate import finite, positive
from .elements import CircularArc, Element, Line, Transition, _refield
from .stationing import SettingOutRow, StationedPath, format_station, merge_key_points, table_stations

__all__ = [
    "LayoutError",
    "ArcSpec",
    "TransitionSpec",
    "TransitionArcTransitionSpec",
    "GeneralTransitionSpec",
    "PI",
    "HorizontalAlignment",
    "AlignmentElement",
    "KeyPoint",
    "Joint",
    "TransitionGeometry",
    "shape_range",
    "design_transition",
    "transition_geometry",
    "TRANSITION_CASES",
    "LENGTH_KINDS",
    "DEFAULT_SHAPE",
]

#: The paper's cases a transition of a transition–arc–transition curve may be.
TRANSITION_CASES = ("a", "d")
#: How a transition's length is given: Δ along the arc's end tangent, or the arc length.
LENGTH_KINDS = ("delta", "arc")
#: Kobryń's shape parameter C by default (the clothoid-like shape).
DEFAULT_SHAPE = 0.5

#: Geometric continuity (order) each kind of curve end promises to its neighbour.
_ORDER = {"a": 2, "d": 3, "e": 3, "arc": 1, "line": 3}


# --------------------------------------------------------------- checking
def _choice(name: str, value, valid, field: str | None = None) -> str:
    if value not in valid:
        raise EasementError(f"{name} = {value!r} is not known; valid: {', '.join(repr(v) for v in valid)}",
                            field=name if field is None else field, value=value)
    return value


def _fraction(value: float) -> str:
    for den in (2, 3, 4, 5, 9, 20):
        num = round(value * den)
        if abs(value - num / den) < 1e-15:
            return f"{num}/{den}"
    return f"{value:.6g}"


# ------------------------------------------------------------------ specs
@dataclass(frozen=True)
class ArcSpec:
    """A circular arc of ``radius`` m (> 0) tangent to both lines at a PI; no transitions.

    The turn direction comes from the PIs.
    """

    radius: float

    def __post_init__(self):
        object.__setattr__(self, "radius", positive("radius", self.radius, "m"))


@dataclass(frozen=True, kw_only=True)
class TransitionSpec:
    """One polynomial transition between a line and the arc of a transition–arc–transition curve.

    Parameters
    ----------
    length : float
        m, > 0: Δ along the arc's end tangent (``length_kind='delta'``), or the
        transition's arc length (``length_kind='arc'``, Δ is then solved for).
    case : {'a', 'd'}
        The paper's case a (G2 at both ends: Bézier quartic or cubic B-spline)
        or case d (smooth curvature, G3, at both ends: Bézier sextic or
        quartic B-spline).
    length_kind : {'delta', 'arc'}
    shape : float
        Kobryń's shape parameter :math:`C = R\\tan\\theta_0/\\Delta`, default 1/2;
        it must lie in :func:`shape_range` (checked at layout, where Δ/R is known).
    form : {'bezier', 'bspline'}
    """

    length: float
    case: str = "a"
    length_kind: str = "delta"
    shape: float = DEFAULT_SHAPE
    form: str = "bezier"

    def __post_init__(self):
        object.__setattr__(self, "length", positive("transition length", self.length, "m", field="length"))
        _choice("transition case", self.case, TRANSITION_CASES, "case")
        _choice("transition length_kind", self.length_kind, LENGTH_KINDS, "length_kind")
        object.__setattr__(self, "shape", positive("transition shape", self.shape, "(dimensionless C)", field="shape"))
        _choice("transition form", self.form, FORMS, "form")


@dataclass(frozen=True)
class TransitionArcTransitionSpec:
    """A circular arc of ``radius`` m between an ``entry`` and an ``exit`` transition (default: like the entry)."""

    radius: float
    entry: TransitionSpec
    exit: TransitionSpec | None = None

    def __post_init__(self):
        object.__setattr__(self, "radius", positive("radius", self.radius, "m"))
        for name in ("entry", "exit"):
            value = getattr(self, name)
            if value is None and name == "exit":
                continue
            if not isinstance(value, TransitionSpec):
                raise EasementError(f"{name} is a {type(value).__name__}, not a TransitionSpec", field=name)
        if self.exit is None:
            object.__setattr__(self, "exit", self.entry)


@dataclass(frozen=True, kw_only=True)
class GeneralTransitionSpec:
    """Kobryń's general transition between the two tangents, no arc: the paper's case e (G3 to both lines).

    Give both tangent lengths ``t1`` (PI to TS) and ``t2`` (PI to ST), in m,
    or ``min_radius`` (m) alone: then T1 = T2, solved so that the smallest
    radius along the curve is ``min_radius`` (see
    :meth:`HorizontalAlignment.from_pis`).  ``form``: ``'bezier'`` (septic) or
    ``'bspline'`` (quartic, three interior knots).
    """

    t1: float | None = None
    t2: float | None = None
    min_radius: float | None = None
    form: str = "bezier"

    def __post_init__(self):
        given = [n for n in ("t1", "t2", "min_radius") if getattr(self, n) is not None]
        if given not in (["t1", "t2"], ["min_radius"]):
            raise EasementError(
                f"a general transition needs t1 and t2 (tangent lengths, m) or min_radius (m) alone; "
                f"got {', '.join(given) or 'none of them'}"
            )
        for name in given:
            object.__setattr__(self, name, positive(name, getattr(self, name), "m"))
        _choice("general transition form", self.form, FORMS, "form")


CurveSpec = ArcSpec | TransitionArcTransitionSpec | GeneralTransitionSpec


class PI(NamedTuple):
    """An intersection point of two tangents: map coordinates (m) and the curve laid out there."""

    easting: float
    northing: float
    curve: CurveSpec


# -------------------------------------------------------------- records
class AlignmentElement(NamedTuple):
    """One row of the element table.

    Attributes
    ----------
    index : int
        Position along the alignment, from 0.
    kind : str
        ``'line'``, ``'arc'`` or ``'transition'``.
    start_station, end_station, length : float
        m.
    radius : float
        Signed radius, m (positive: turning left): ``inf`` for a line; the arc's
        radius for an arc and for the transitions next to it; the smallest
        radius along a general transition.
    pi : int or None
        Index into ``pis`` of the PI the element belongs to (``None`` for lines).
    start_label, end_label : str
        Key point names at its ends (``POB``, ``TS``, ``SC``, ``CS``, ``ST``,
        ``PC``, ``PT``, ``POE``).
    geometry : Element
        The element itself (:class:`~easement.alignment.elements.Line`,
        :class:`~easement.alignment.elements.CircularArc` or
        :class:`~easement.alignment.elements.Transition`).
    """

    index: int
    kind: str
    start_station: float
    end_station: float
    length: float
    radius: float
    pi: int | None
    start_label: str
    end_label: str
    geometry: Element


class KeyPoint(NamedTuple):
    """A named point of the alignment: label, station (m), map point ``(2,)`` (m), PI index or ``None``."""

    label: str
    station: float
    point: np.ndarray
    pi: int | None


class Joint(NamedTuple):
    """Where element ``index`` ends and element ``index + 1`` begins.

    Attributes
    ----------
    index : int
    station : float
        m.
    label : str
        Key point name(s) there (``'TS'``, ``'ST/TS'`` where two curves meet
        without a tangent between them).
    continuity : str
        The geometric continuity the layout promises: ``'G1'`` (point and
        tangent), ``'G2'`` (and curvature) or ``'G3'`` (and curvature rate).
    gap : float
        Distance between the end of one element and the start of the next, m.
    direction_jump, curvature_jump, curvature_rate_jump : float
        Next minus previous: radians (in (−π, π]), 1/m, 1/m².
    """

    index: int
    station: float
    label: str
    continuity: str
    gap: float
    direction_jump: float
    curvature_jump: float
    curvature_rate_jump: float


class TransitionGeometry(NamedTuple):
    """Where the circle of a transition's end lies, from the curve's actual end point and angle.

    In the frame of the line the transition starts on (origin at its start,
    x along the start tangent, y to the left), metres and radians:
    ``end_x``, ``end_y`` the end point, ``angle`` the angle turned τ (> 0),
    ``centre_abscissa`` k the abscissa of the circle's centre, ``shift`` p =
    (distance of the centre from the line) − R.
    """

    end_x: float
    end_y: float
    angle: float
    centre_abscissa: float
    shift: float


# ------------------------------------------------------- transition shape
def shape_range(case: str, form: str, delta_over_radius: float = 0.0) -> tuple[float, float]:
    r"""The shape parameters C for which the curvature of a transition grows monotonically.

    Exact bounds (derivation in ``docs/alignment.md``): for case a the range
    does not depend on λ = Δ/R; for case d the upper bound grows with λ²
    (the exact curvature :math:`y''/(1+y'^2)^{3/2}` gains on :math:`y''` where
    the tangent flattens towards the arc).

    Parameters
    ----------
    case : {'a', 'd'}
    form : {'bezier', 'bspline'}
    delta_over_radius : float
        λ = Δ/R ≥ 0.

    Returns
    -------
    (lo, hi) : tuple of float

    >>> shape_range("a", "bezier"), shape_range("d", "bezier", 0.2)
    ((0.3333333333333333, 0.6666666666666666), (0.4, 0.602))
    """
    _choice("case", case, TRANSITION_CASES)
    _choice("form", form, FORMS)
    lam = finite("delta_over_radius", delta_over_radius, "(dimensionless Δ/R)")
    if lam < 0:
        raise EasementError(f"delta_over_radius = {delta_over_radius!r} must be >= 0", field="delta_over_radius",
                            value=delta_over_radius)
    if case == "a":
        return (1 / 3, 2 / 3) if form == "bezier" else (1 / 4, 3 / 4)
    if form == "bezier":
        return 2 / 5, 3 / 5 + lam * lam / 20
    return 1 / 3, 2 / 3 + lam * lam / 9


def _range_text(case: str, form: str, lam: float) -> str:
    lo, hi = shape_range(case, form, lam)
    rule = {
        ("a", "bezier"): "", ("a", "bspline"): "",
        ("d", "bezier"): " = 3/5 + (Δ/R)²/20", ("d", "bspline"): " = 2/3 + (Δ/R)²/9",
    }[(case, form)]
    where = f" with Δ/R = {lam:.6g}" if case == "d" else ""
    return f"[{_fraction(lo)}, {hi:.6g}{rule}] for case {case} {form}{where}"


def _paper_curve(case: str, form: str, delta: float, shape: float, radius: float, turn: int) -> TransitionCurve:
    """The paper's case a/d curve, line (x = 0) to arc (x = Δ), turning ``turn`` (+1 left, −1 right)."""
    theta0 = -turn * math.atan(shape * delta / radius)
    try:
        conditions = preset(case, delta, EndCondition(angle=math.degrees(theta0)), EndCondition(curvature=turn / radius))
        return design(conditions, form)
    except EasementError as error:
        raise _refield(error) from None


def _solve_increasing(f, lo: float, hi: float, flo: float, fhi: float, xtol: float, max_iter: int = 100) -> float:
    """Root of an increasing f on [lo, hi] with f(lo) ≤ 0 ≤ f(hi): Illinois (modified regula falsi)."""
    side = 0
    x = lo
    for _ in range(max_iter):
        x = hi - fhi * (hi - lo) / (fhi - flo) if fhi != flo else 0.5 * (lo + hi)
        if not lo < x < hi:
            x = 0.5 * (lo + hi)
        fx = f(x)
        if fx == 0 or hi - lo <= xtol:
            return x
        if fx < 0:
            lo, flo = x, fx
            if side == -1:
                fhi *= 0.5
            side = -1
        else:
            hi, fhi = x, fx
            if side == 1:
                flo *= 0.5
            side = 1
        if hi - lo <= xtol:
            break
    return x


def design_transition(spec: TransitionSpec, radius: float, turn: int = 1, *,
                      shape_tolerance: float = 1e-9, where: str = "transition") -> TransitionCurve:
    r"""The paper's transition of ``spec`` from a line to an arc of ``radius`` m, in its local frame.

    The curve starts at the origin on the line with :math:`\tan\theta_0 =
    -\text{turn}\cdot C\Delta/R` and ends at x = Δ with a horizontal tangent and
    curvature turn/R (``turn`` = +1 for a left turn, −1 for a right one).

    With ``length_kind='arc'`` the arc length ℓ(Δ) = Δ·f(C, Δ/R) is increasing
    in Δ; Δ is found on the bracket :math:`[\Delta_{lo}, \ell]` (ℓ ≥ Δ, and
    :math:`\ell \le \Delta\sqrt{1 + (C\Delta/R)^2}` since |y'| ≤ |tan θ0| on a
    transition of monotone curvature) by the Illinois method to 1e-13 ℓ.

    ``shape_tolerance`` (dimensionless): a C at most this far outside
    :func:`shape_range` is accepted (so that a decimal 0.333333333 stands for
    1/3).  ``where`` prefixes error messages.

    >>> curve = design_transition(TransitionSpec(length=120.0, length_kind="arc"), 600.0)
    >>> round(curve.length(), 9), round(float(curve.curvature(curve.delta)) * 600.0, 12)
    (120.0, 1.0)
    """
    if not isinstance(spec, TransitionSpec):
        raise EasementError(f"spec is a {type(spec).__name__}, not a TransitionSpec", field="spec")
    radius = positive("radius", radius, "m")
    if turn not in (1, -1):
        raise EasementError(f"turn = {turn!r} must be +1 (left) or -1 (right)", field="turn", value=turn)
    tol = finite("shape_tolerance", shape_tolerance, "(dimensionless C)")
    c = spec.shape
    lo, _ = shape_range(spec.case, spec.form, 0.0)
    if c < lo - tol or (spec.case == "a" and c > shape_range(spec.case, spec.form)[1] + tol):
        raise LayoutError(
            f"{where}: shape C = {c!r} is outside the range where the curvature grows monotonically, "
            f"C in {_range_text(spec.case, spec.form, spec.length / radius)}", field="shape", value=c
        )
    if spec.length_kind == "delta":
        delta = spec.length
    else:
        target = spec.length

        def excess(d):
            return _paper_curve(spec.case, spec.form, d, c, radius, turn).length() - target

        # Δ_lo: the largest Δ with Δ sqrt(1 + (CΔ/R)²) <= ℓ (a quadratic in Δ²).
        q = (c * target / radius) ** 2
        d_lo = target * math.sqrt(2.0 / (1.0 + math.sqrt(1.0 + 4.0 * q)))
        f_lo = excess(d_lo)
        while f_lo > 0:  # only if the bound fails (it cannot in the monotone range)
            d_lo *= 0.5
            f_lo = excess(d_lo)
        f_hi = excess(target)
        delta = target if f_hi <= 0 else _solve_increasing(excess, d_lo, target, f_lo, f_hi, 1e-13 * target)
    lam = delta / radius
    lo, hi = shape_range(spec.case, spec.form, lam)
    if not lo - tol <= c <= hi + tol:
        raise LayoutError(
            f"{where}: shape C = {c!r} is outside the range where the curvature grows monotonically, "
            f"C in {_range_text(spec.case, spec.form, lam)}", field="shape", value=c
        )
    return _paper_curve(spec.case, spec.form, delta, c, radius, turn)


def transition_geometry(curve: TransitionCurve, radius: float) -> TransitionGeometry:
    r"""Shift and centre abscissa of the circle of ``radius`` m at the end of a line-to-arc transition.

    From the curve's actual start point and tangent (the line), end point and
    end tangent, rotated into the frame of the line (see
    :class:`TransitionGeometry`): with σ the sign of the end curvature and τ
    the angle turned,

    .. math:: k = X - \sigma R \sin\tau,\qquad p = |Y + \sigma R\cos\tau| - R .

    >>> from easement import preset, EndCondition, design
    >>> c = design(preset("a", 100.0, EndCondition(angle=-math.degrees(math.atan(0.1))), EndCondition(curvature=1 / 500)))
    >>> g = transition_geometry(c, 500.0)
    >>> round(g.centre_abscissa, 6), round(g.shift, 6)
    (50.415218, 0.835386)
    """
    radius = positive("radius", radius, "m")
    x0, y0 = (float(v) for v in curve.point(0.0))
    xe, ye = (float(v) for v in curve.point(curve.delta))
    ts = float(curve.theta(0.0))
    te = float(curve.theta(curve.delta))
    ke = float(curve.curvature(curve.delta))
    if ke == 0:
        raise EasementError("the transition ends with zero curvature; it does not end on an arc")
    sigma = 1.0 if ke > 0 else -1.0
    cs, sn = math.cos(ts), math.sin(ts)
    X = cs * (xe - x0) + sn * (ye - y0)
    Y = -sn * (xe - x0) + cs * (ye - y0)
    tau = te - ts
    k = X - sigma * radius * math.sin(tau)
    yc = Y + sigma * radius * math.cos(tau)
    return TransitionGeometry(X, Y, abs(tau), k, abs(yc) - radius)


# ---------------------------------------------------------------- layout
def _unit(v: np.ndarray) -> np.ndarray:
    return v / math.hypot(v[0], v[1])


def _angle(u: np.ndarray) -> float:
    return math.atan2(u[1], u[0])


def _bearing(u: np.ndarray) -> float:
    """Bearing in degrees clockwise from north of a map direction vector."""
    return math.degrees(math.atan2(u[0], u[1]))


def _wrap(a: float) -> float:
    return math.pi - math.fmod(math.pi - a + 4.0 * math.pi, 2.0 * math.pi)


class _Piece(NamedTuple):
    geometry: Element
    kind: str
    radius: float
    start_label: str
    end_label: str
    orders: tuple[int, int]
    extra: tuple  # ((label, local s), …) interior key points


class _Plan(NamedTuple):
    t_in: float
    t_out: float
    build: object  # callable () -> list[_Piece]
    hint: str  # what to change if the tangents do not fit
    scalable: str | None  # name of the parameter T is proportional to (for the largest value that fits)
    scale_value: float


def _where(i: int, pi: PI) -> str:
    return f"pi[{i}] (E {pi.easting:.3f} m, N {pi.northing:.3f} m)"


def _plan_arc(spec: ArcSpec, where, pi_xy, u_in, u_out, turn, deflection) -> _Plan:
    r = spec.radius
    t = r * math.tan(0.5 * deflection)

    def build():
        pc = pi_xy - t * u_in
        arc = CircularArc(pc, _angle(u_in), turn / r, r * deflection)
        return [_Piece(arc, "arc", turn * r, "PC", "PT", (_ORDER["arc"], _ORDER["arc"]), ())]

    return _Plan(t, t, build, f"use a smaller radius than {r:g} m", "radius", r)


def _designed(designs: dict, spec: TransitionSpec, radius: float, turn: int, shape_tolerance: float, where: str):
    """``(curve, geometry)`` of a transition, designed once per layout for each set of parameters.

    Long routes repeat their transitions (standard radii and lengths): the
    curve, immutable, is shared by every element that has the same spec,
    radius and turn, and so are the analyses it caches.
    """
    key = (spec, radius, turn, shape_tolerance)
    if key not in designs:
        curve = design_transition(spec, radius, turn, shape_tolerance=shape_tolerance, where=where)
        designs[key] = (curve, transition_geometry(curve, radius))
    return designs[key]


def _plan_tat(spec: TransitionArcTransitionSpec, where, pi_xy, u_in, u_out, turn, deflection, shape_tolerance,
              designs: dict) -> _Plan:
    r = spec.radius
    try:
        entry, g1 = _designed(designs, spec.entry, r, turn, shape_tolerance, f"{where} entry transition")
    except EasementError as error:
        raise error.at("entry") from None
    try:
        exit_, g2 = _designed(designs, spec.exit, r, -turn, shape_tolerance, f"{where} exit transition")
    except EasementError as error:  # an exit left out is the entry's: the spec's key is the entry's then
        raise error.at("exit" if spec.exit is not spec.entry else "entry") from None
    arc_angle = deflection - g1.angle - g2.angle
    if arc_angle <= 0:
        raise LayoutError(
            f"{where}: the transitions turn {math.degrees(g1.angle):.6g} + {math.degrees(g2.angle):.6g} degrees "
            f"but the deflection is only {math.degrees(deflection):.6g} degrees: the arc angle would be "
            f"{math.degrees(arc_angle):.6g} degrees; use shorter transitions, a larger radius, or a general "
            f"transition (no arc)"
        )
    d1, d2 = r + g1.shift, r + g2.shift
    sin_i, cos_i = math.sin(deflection), math.cos(deflection)
    # With a positive arc angle the curve TS–ST turns one way by less than 180 degrees, so the
    # tangents at its ends meet ahead of TS and behind ST: both tangent lengths are positive.
    t1 = g1.centre_abscissa + (d2 - d1 * cos_i) / sin_i
    t2 = g2.centre_abscissa + (d1 - d2 * cos_i) / sin_i

    def build():
        ts = pi_xy - t1 * u_in
        st = pi_xy + t2 * u_out
        p_in = Placement(float(ts[0]), float(ts[1]), _bearing(u_in) + math.degrees(float(entry.theta(0.0))))
        p_out = Placement(float(st[0]), float(st[1]), _bearing(-u_out) + math.degrees(float(exit_.theta(0.0))))
        first = Transition(PlacedCurve(entry, p_in, "entry transition"), False)
        last = Transition(PlacedCurve(exit_, p_out, "exit transition"), True)
        arc = CircularArc(first.end_point, first.end_direction, turn / r, r * arc_angle)
        o1, o2 = _ORDER[spec.entry.case], _ORDER[spec.exit.case]
        return [
            _Piece(first, "transition", turn * r, "TS", "SC", (o1, o1), ()),
            _Piece(arc, "arc", turn * r, "SC", "CS", (o1, o2), ()),
            _Piece(last, "transition", turn * r, "CS", "ST", (o2, o2), ()),
        ]

    return _Plan(t1, t2, build, f"use a smaller radius than {r:g} m or shorter transitions", None, 0.0)


def _general_curve(form: str, delta: float, theta0: float, theta_n: float) -> TransitionCurve:
    try:
        conditions = preset("e", delta, EndCondition(angle=math.degrees(theta0)),
                            EndCondition(y=0.0, angle=math.degrees(theta_n)))
        return design(conditions, form)
    except EasementError as error:
        raise _refield(error) from None


def _plan_general(spec: GeneralTransitionSpec, where, pi_xy, u_in, u_out, turn, deflection) -> _Plan:
    if spec.min_radius is not None:
        # Symmetric: in the chord frame θ0 = −σI/2, θn = σI/2, and the curve is homothetic in Δ
        # (every ordinate is proportional to Δ), so its curvature is κ̂/Δ with κ̂ that of Δ = 1 m.
        unit = _general_curve(spec.form, 1.0, -turn * 0.5 * deflection, turn * 0.5 * deflection)
        peak = abs(unit.max_abs_curvature()[1])
        delta = spec.min_radius * peak
        t1 = t2 = delta / (2.0 * math.cos(0.5 * deflection))
        hint, scalable, value = f"use a smaller min_radius than {spec.min_radius:g} m", "min_radius", spec.min_radius
    else:
        t1, t2 = spec.t1, spec.t2
        hint, scalable, value = "use shorter tangent lengths t1, t2", None, 0.0
    chord = t1 * u_in + t2 * u_out
    psi = _angle(chord)
    theta0 = _wrap(_angle(u_in) - psi)
    theta_n = _wrap(_angle(u_out) - psi)
    for name, angle in (("TS", theta0), ("ST", theta_n)):
        if not abs(angle) < 0.5 * math.pi:
            raise LayoutError(
                f"{where}: with t1 = {t1:.6g} m and t2 = {t2:.6g} m the tangent at {name} makes "
                f"{math.degrees(abs(angle)):.6g} degrees with the chord TS-ST; a transition y(x) over the chord "
                f"needs both angles below 90 degrees: make t1 and t2 more alike"
            )
    delta = math.hypot(chord[0], chord[1])
    curve = _general_curve(spec.form, delta, theta0, theta_n)

    def build():
        ts = pi_xy - t1 * u_in
        placed = PlacedCurve(curve, Placement(float(ts[0]), float(ts[1]), _bearing(chord)), "general transition")
        element = Transition(placed, False)
        extra = [("E", float(curve.station(e.x))) for e in curve.curvature_extrema()]
        extra += [("I", float(curve.station(x))) for x in curve.inflections()]
        extra.sort(key=lambda item: item[1])
        peak = curve.max_abs_curvature()[1]
        return [_Piece(element, "transition", 1.0 / peak, "TS", "ST", (_ORDER["e"], _ORDER["e"]), tuple(extra))]

    return _Plan(t1, t2, build, hint, scalable, value)


def _as_pi(i: int, item) -> PI:
    if isinstance(item, PI):
        pi = item
    else:
        try:
            e, n, curve = item
        except (TypeError, ValueError):
            raise EasementError(
                f"pi[{i}] = {item!r} must be a PI(easting, northing, curve) or an (easting, northing, curve) triple",
                field=f"pi[{i}]"
            ) from None
        pi = PI(e, n, curve)
    e = finite(f"pi[{i}].easting", pi.easting, "m")
    n = finite(f"pi[{i}].northing", pi.northing, "m")
    if not isinstance(pi.curve, (ArcSpec, TransitionArcTransitionSpec, GeneralTransitionSpec)):
        raise EasementError(
            f"pi[{i}].curve is a {type(pi.curve).__name__}; give an ArcSpec, a TransitionArcTransitionSpec "
            f"or a GeneralTransitionSpec", field=f"pi[{i}]"
        )
    return PI(e, n, pi.curve)


def _as_point(name: str, value) -> np.ndarray:
    try:
        e, n = value
    except (TypeError, ValueError):
        raise EasementError(f"{name} = {value!r} must be an (easting, northing) pair in m", field=name) from None
    return np.array([finite(f"{name} easting", e, "m", field=f"{name}.easting"),
                     finite(f"{name} northing", n, "m", field=f"{name}.northing")])


def _largest(plan: _Plan, available: float, t: float) -> str:
    if plan.scalable is None or t <= 0:
        return ""
    return f" (the largest {plan.scalable} that fits is {plan.scale_value * available / t:.6g} m)"


@dataclass(frozen=True, eq=False, kw_only=True, repr=False)
class HorizontalAlignment(StationedPath):
    """A horizontal alignment: elements in the direction of travel, stationed, with its design data.

    Build it with :meth:`from_pis`.  Besides the station queries of
    :class:`~easement.alignment.stationing.StationedPath` (``point``,
    ``direction``, ``bearing``, ``curvature``, ``radius``, ``curvature_rate``,
    ``offset_point``, ``station_offset``, ``locate``) it has:

    Attributes
    ----------
    start, end : ndarray, shape (2,)
        Start and end points (m).
    pis : tuple of PI
        The PIs as given (validated).
    elements : tuple of AlignmentElement
        The element table.
    joints : tuple of Joint
        One per pair of consecutive elements.
    key_points : tuple of KeyPoint
        POB, then per PI its TS/SC/CS/ST, PC/PT or TS/E/I/ST, then POE, in
        station order.
    """

    start: np.ndarray
    end: np.ndarray
    pis: tuple
    elements: tuple
    joints: tuple
    key_points: tuple

    # ------------------------------------------------------------ layout
    @classmethod
    def from_pis(cls, start, pis, end, start_station: float = 0.0, *, tolerance: float = 1e-9,
                 angle_tolerance: float = 1e-10, shape_tolerance: float = 1e-9) -> HorizontalAlignment:
        r"""Lay out the alignment from its start point, PIs and end point.

        Parameters
        ----------
        start, end : (easting, northing)
            m.
        pis : sequence of PI or (easting, northing, curve) triples
            ``curve`` is an :class:`ArcSpec`, a :class:`TransitionArcTransitionSpec`
            or a :class:`GeneralTransitionSpec`.  May be empty (one straight line).
        start_station : float
            Station of the start point, m.
        tolerance : float
            m: consecutive points closer than this are coincident (an error); a
            tangent between two curves shorter than this is left out (the curves
            meet directly) and one overlapping by more is an error.
        angle_tolerance : float
            rad: a deflection within this of 0 or of 180 degrees is an error.
        shape_tolerance : float
            How far (dimensionless) a transition's C may lie outside
            :func:`shape_range`.

        Notes
        -----
        * **Arc**: :math:`T = R\tan(I/2)`, arc length :math:`RI`.
        * **Transition–arc–transition**: see the module notes (shift and
          centre abscissa from the actual polynomial, asymmetric tangent lengths).
        * **General transition** (case e) over the chord TS–ST: the local frame
          has x along the chord, so :math:`\theta_0`, :math:`\theta_n` are the
          angles of the two tangents to it and :math:`y_n = 0`.  Given
          ``min_radius``, T1 = T2 = T and the chord is :math:`2T\cos(I/2)`; the
          case e ordinates are all proportional to Δ at fixed angles, so the
          curve is homothetic and its smallest radius is exactly proportional
          to Δ: one design at Δ = 1 m gives :math:`\hat\kappa_{max}`, and
          :math:`\Delta = R_{min}\hat\kappa_{max}` (no iteration needed).

        Raises
        ------
        LayoutError
            If a layout is impossible: coincident points, a deflection of 0 or
            180 degrees, curves overlapping between two PIs (tangent lengths
            longer than the tangent), a radius too large for the deflection
            (tangent longer than the distance to the start or end), transitions
            turning more than the deflection (negative arc angle), a shape C
            out of range.  The message names the PI by index and coordinates.

        >>> a = HorizontalAlignment.from_pis((0.0, 0.0), [(500.0, 0.0, ArcSpec(300.0))], (800.0, 400.0))
        >>> [(e.kind, round(e.length, 3)) for e in a.elements]
        [('line', 350.0), ('arc', 278.189), ('line', 350.0)]
        >>> [(k.label, format_station(k.station)) for k in a.key_points]
        [('POB', '0+000.000'), ('PC', '0+350.000'), ('PT', '0+628.189'), ('POE', '0+978.189')]
        """
        tol = positive("tolerance", tolerance, "m")
        atol = positive("angle_tolerance", angle_tolerance, "rad")
        stol = finite("shape_tolerance", shape_tolerance, "(dimensionless C)")
        p0 = _as_point("start", start)
        p1 = _as_point("end", end)
        try:
            items = list(pis)
        except TypeError:
            raise EasementError(f"pis = {pis!r} must be a sequence of PIs", field="pi") from None
        pis = tuple(_as_pi(i, item) for i, item in enumerate(items))
        points = [p0] + [np.array([pi.easting, pi.northing]) for pi in pis] + [p1]
        names = ["the start point"] + [_where(i, pi) for i, pi in enumerate(pis)] + ["the end point"]
        fields = ["start"] + [f"pi[{i}]" for i in range(len(pis))] + ["end"]  # the same points, as spec paths

        legs, lengths = [], []
        for j in range(len(points) - 1):
            v = points[j + 1] - points[j]
            length = math.hypot(v[0], v[1])
            if length <= tol:
                raise LayoutError(
                    f"{names[j]} and {names[j + 1]} coincide ({length:.3g} m apart); consecutive points must be "
                    f"more than {tol:g} m apart", field=fields[j + 1] if j == 0 else fields[j]
                )
            legs.append(v / length)
            lengths.append(length)

        plans, designs = [], {}
        for i, pi in enumerate(pis):
            where = names[i + 1]
            u_in, u_out = legs[i], legs[i + 1]
            cross = u_in[0] * u_out[1] - u_in[1] * u_out[0]
            dot = u_in[0] * u_out[0] + u_in[1] * u_out[1]
            signed = math.atan2(cross, dot)
            deflection = abs(signed)
            if deflection <= atol:
                raise LayoutError(
                    f"{where}: the deflection is 0 degrees (the tangents are in line); leave out this PI or move it",
                    field=fields[i + 1]
                )
            if math.pi - deflection <= atol:
                raise LayoutError(
                    f"{where}: the deflection is 180 degrees (the route turns back on itself); a curve needs a "
                    f"deflection strictly between 0 and 180 degrees", field=fields[i + 1]
                )
            turn = 1 if signed > 0 else -1
            xy = points[i + 1]
            spec = pi.curve
            try:  # the plans name the key of the curve at fault (entry.shape), or none: the PI's
                if isinstance(spec, ArcSpec):
                    plan = _plan_arc(spec, where, xy, u_in, u_out, turn, deflection)
                elif isinstance(spec, TransitionArcTransitionSpec):
                    plan = _plan_tat(spec, where, xy, u_in, u_out, turn, deflection, stol, designs)
                else:
                    plan = _plan_general(spec, where, xy, u_in, u_out, turn, deflection)
            except EasementError as error:
                raise error.at(fields[i + 1]) from None
            plans.append((plan, turn, deflection))

        runs = []
        for j, length in enumerate(lengths):
            before = plans[j - 1][0] if j >= 1 else None
            after = plans[j][0] if j < len(plans) else None
            t_out = before.t_out if before else 0.0
            t_in = after.t_in if after else 0.0
            run = length - t_out - t_in
            if run < -tol:
                if before and after:
                    raise LayoutError(
                        f"{names[j]} and {names[j + 1]}: the curves overlap: tangent lengths {t_out:.6g} m + "
                        f"{t_in:.6g} m = {t_out + t_in:.6g} m exceed the {length:.6g} m between the PIs; "
                        f"{before.hint} at pi[{j - 1}] or {after.hint} at pi[{j}]", field=fields[j]
                    )
                # Only one PI on this leg: the first (from the start point) or the last (to the end point).
                plan, t, side = (after, t_in, "start point") if after else (before, t_out, "end point")
                i = j if after else j - 1
                kind = "radius" if isinstance(pis[i].curve, ArcSpec) else "curve"
                # The key to change: the radius (min_radius), else the tangent length on this side (t1 or t2).
                key = plan.scalable or ("radius" if not isinstance(pis[i].curve, GeneralTransitionSpec)
                                        else "t1" if after else "t2")
                raise LayoutError(
                    f"{names[i + 1]}: the {kind} is too large for the deflection "
                    f"{math.degrees(plans[i][2]):.6g} degrees: its tangent length {t:.6g} m exceeds the "
                    f"{length:.6g} m to the {side}; {plan.hint}{_largest(plan, length, t)}",
                    field=f"{fields[i + 1]}.{key}"
                )
            runs.append(run)

        # Assemble the pieces in the direction of travel.
        pieces: list[tuple[_Piece, int | None]] = []
        for j, run in enumerate(runs):
            if run > tol:
                t_out = plans[j - 1][0].t_out if j >= 1 else 0.0
                line = Line(points[j] + t_out * legs[j], _angle(legs[j]), run)
                pieces.append((_Piece(line, "line", math.inf, "", "", (_ORDER["line"],) * 2, ()), None))
            if j < len(plans):
                pieces += [(piece, j) for piece in plans[j][0].build()]
        return cls._assemble(pieces, p0, p1, pis, start_station)

    @classmethod
    def _assemble(cls, pieces, p0, p1, pis, start_station) -> HorizontalAlignment:
        start_station = finite("start_station", start_station, "m")
        geometry = tuple(piece.geometry for piece, _ in pieces)
        stations = start_station + np.concatenate([[0.0], np.cumsum([g.length for g in geometry])])
        n = len(pieces)
        labels = []
        for k, (piece, _) in enumerate(pieces):
            start_label = piece.start_label or (pieces[k - 1][0].end_label if k else "POB")
            end_label = piece.end_label or (pieces[k + 1][0].start_label if k + 1 < n else "POE")
            labels.append((start_label, end_label))
        elements = tuple(
            AlignmentElement(k, piece.kind, float(stations[k]), float(stations[k + 1]), piece.geometry.length,
                             float(piece.radius), pi, labels[k][0], labels[k][1], piece.geometry)
            for k, (piece, pi) in enumerate(pieces)
        )
        joints = []
        for k in range(n - 1):
            a, b = pieces[k][0], pieces[k + 1][0]
            ga, gb = a.geometry, b.geometry
            # "TS" after a line; "ST/TS" where two curves meet without a tangent between them.
            label = "/".join(dict.fromkeys([labels[k][1], labels[k + 1][0]]))
            joints.append(Joint(
                k, float(stations[k + 1]), label, f"G{min(a.orders[1], b.orders[0])}",
                float(np.hypot(*(gb.start_point - ga.end_point))),
                _wrap(gb.start_direction - ga.end_direction),
                gb.start_curvature - ga.end_curvature,
                gb.start_curvature_rate - ga.end_curvature_rate,
            ))
        key = [KeyPoint("POB", float(stations[0]), _freeze(geometry[0].start_point), None)]
        for k, (piece, pi) in enumerate(pieces):
            if piece.kind == "line":
                continue
            g = piece.geometry
            if not key or key[-1].label != piece.start_label or key[-1].pi != pi:
                key.append(KeyPoint(piece.start_label, float(stations[k]), _freeze(g.start_point), pi))
            for label, s in piece.extra:
                key.append(KeyPoint(label, float(stations[k] + s), _freeze(g.point(s)), pi))
            key.append(KeyPoint(piece.end_label, float(stations[k + 1]), _freeze(g.end_point), pi))
        key.append(KeyPoint("POE", float(stations[-1]), _freeze(geometry[-1].end_point), None))
        return cls(geometry, start_station, start=_freeze(p0), end=_freeze(p1), pis=tuple(pis),
                   elements=elements, joints=tuple(joints), key_points=tuple(key))

    def __repr__(self) -> str:
        return (f"HorizontalAlignment({len(self.pis)} PIs, {len(self.elements)} elements, "
                f"{format_station(self.start_station)} to {format_station(self.end_station)})")

    # -------------------------------------------------------- setting out
    def _table_stations(self, interval: float) -> tuple[np.ndarray, list[str]]:
        keys = merge_key_points((k.station, k.label) for k in self.key_points)
        stations, labels, _, _ = table_stations(keys, self.regular_stations(interval))
        return stations, labels

    def setting_out(self, interval: float, offsets=()) -> list[SettingOutRow]:
        """The setting-out table: every ``interval`` m of round station plus the key points.

        Parameters
        ----------
        interval : float
            Spacing of the regular stations (whole multiples of it), m, > 0.
        offsets : sequence of float
            Offsets (m, left +, right −) whose points each row also gives, e.g.
            lane and shoulder edges.

        Returns
        -------
        list of SettingOutRow
            Sorted by station; key points closer than 1e-9 m are one row with
            their labels joined by ``/``, and a regular station on a key point
            takes the key point's row.
        """
        offsets = np.array([finite(f"offsets[{i}]", o, "m") for i, o in enumerate(offsets)])
        stations, labels = self._table_stations(interval)
        points = self.point(stations)
        bearing = np.atleast_1d(self.bearing(stations))
        kappa = np.atleast_1d(self.curvature(stations))
        if offsets.size:
            off = self.offset_point(stations[:, None], offsets[None, :])
        else:
            off = np.zeros((stations.size, 0, 2))
        rows = []
        for i, station in enumerate(stations):
            o = np.array(off[i])
            o.setflags(write=False)
            rows.append(SettingOutRow(
                float(station), labels[i], float(points[i, 0]), float(points[i, 1]), float(bearing[i]),
                float(kappa[i]), math.inf if kappa[i] == 0 else 1.0 / float(kappa[i]), o,
            ))
        return rows

    def offset_line(self, offset: float, interval: float) -> np.ndarray:
        """Points ``(m, 2)`` of the line ``offset`` m off the alignment (left +), at the setting-out stations.

        The stations are those of :meth:`setting_out` (every ``interval`` m plus
        the key points), so the offset line has a vertex at every key point.
        An offset that reaches a centre of curvature on its side (|offset| ≥ the
        radius there) would make the line loop and is an error.
        """
        offset = finite("offset", offset, "m")
        for e in self.elements:
            kmin, kmax = e.geometry.curvature_range()
            if max(offset * kmin, offset * kmax) >= 1.0:
                side = "left" if offset > 0 else "right"
                radius = 1.0 / max(abs(kmin), abs(kmax))
                pi = "" if e.pi is None else f" at pi[{e.pi}]"
                raise EasementError(
                    f"offset = {offset!r} m ({side}) reaches the centre of curvature of element {e.index} "
                    f"({e.kind}{pi}, radius {radius:.6g} m, stations {format_station(e.start_station)} to "
                    f"{format_station(e.end_station)}): the offset line would loop; |offset| must be below the "
                    f"radius on its side", field="offset", value=offset
                )
        stations, _ = self._table_stations(interval)
        return self.offset_point(stations, offset)


def _freeze(a) -> np.ndarray:
    out = np.array(a, dtype=float, copy=True)
    out.setflags(write=False)
    return out
