r"""One transition of a transition–arc–transition curve, in the paper's local frame.

:func:`design_transition` designs the polynomial transition of a
:class:`~easement.alignment.specs.TransitionSpec` from a line to an arc of
radius R; :func:`transition_geometry` gives the circle at its end (shift and
centre abscissa) from the curve's actual end point and angle, which is what
:mod:`~easement.alignment.layout` needs for the tangent lengths at a PI;
:func:`shape_range` is the range of the shape parameter C in which the
curvature grows monotonically.  A transition of a family
(:class:`~easement.alignment.specs.FamilyTransitionSpec`) is
:func:`family_transition` (an :class:`easement.families.Spiral` in its local
frame) and :func:`family_geometry` (its end circle, from the spiral's actual
end point and direction, by the same construction).  Nothing here knows map
coordinates: the curve is solved in the canonical frame and placed by the
layout.

Local frame and end circle
--------------------------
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

(k the abscissa of the shifted centre, p the shift).  The layout turns the
entry's and exit's (k, d) into tangent lengths (:mod:`~easement.alignment.layout`).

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
from typing import NamedTuple

import numpy as np

from .. import piecewise
from ..conditions import EndCondition, preset
from ..construct import FORMS, design
from ..curves import TransitionCurve, stack_pieces
from ..errors import EasementError, LayoutError
from ..validate import finite, positive
from .specs import TRANSITION_CASES, FamilyTransitionSpec, TransitionSpec, one_of

__all__ = ["TransitionGeometry", "shape_range", "design_transition", "transition_geometry", "preset_curve",
           "family_transition", "family_geometry", "CurveAnalysis", "analyse_curves", "preset_curves"]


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



def _fraction(value: float) -> str:
    for den in (2, 3, 4, 5, 9, 20):
        num = round(value * den)
        if abs(value - num / den) < 1e-15:
            return f"{num}/{den}"
    return f"{value:.6g}"


def preset_curve(case: str, form: str, delta: float, start: dict, end: dict) -> TransitionCurve:
    """The paper's case ``case`` over ``delta`` m, with the :class:`~easement.conditions.EndCondition` keywords
    ``start`` and ``end`` that the layout computed.

    An error names no key of the curve's own (``start.angle``): the caller
    puts it under the spec's key (``entry``, ``pi[1]``).
    """
    try:
        return design(preset(case, delta, EndCondition(**start), EndCondition(**end)), form)
    except EasementError as error:
        raise error.with_field(None) from None


def preset_curves(case: str, form: str, rows) -> list[TransitionCurve] | None:
    """:func:`preset_curve` of every ``(delta, start, end)`` in ``rows``, designed in one batch, or ``None``.

    :func:`easement.batch.design` designs the rows of each pattern at once;
    where both ends take the paper's closed forms (Eqs. 5–10 / 12–15: case e,
    for one) row i is bit for bit :func:`preset_curve` of row i, the same
    formulas vectorised over rows.  ``None`` if a pattern needs the general
    solver (whose factored matrix may round the last bit otherwise) or if any
    row is refused: the caller then designs row by row, so that the first
    refused row raises its own error, with its key.
    """
    from .. import batch
    from ..construct import plan

    try:
        conditions = [preset(case, delta, EndCondition(**start), EndCondition(**end)) for delta, start, end in rows]
        patterns = {}
        for c in conditions:  # which quantities each end imposes, and which are 0: what decides the plan
            patterns.setdefault(tuple((v != v, v == 0) for v in c.start.values() + c.end.values()), c)
        if any(plan(c, form, None, None, "auto").route != "closed" for c in patterns.values()):
            return None
        designed = batch.design(conditions, form)
    except EasementError:
        return None
    if designed.failed.any():
        return None
    # Each curve as preset_curve makes it (design's TransitionCurve of its Conditions), from the batch's rows:
    # BatchDesign.curve would rebuild every row's Conditions from its columns, and these are at hand.
    knots = designed.knots
    return [TransitionCurve(form, int(designed.degree[i]), c.delta, knots[i][~np.isnan(knots[i])],
                            designed.ordinates[i, :int(designed.count[i])], c) for i, c in enumerate(conditions)]


class CurveAnalysis(NamedTuple):
    """What :func:`analyse_curves` finds on one transition curve (abscissae in m, local frame).

    ``inflections`` and ``extrema`` are the abscissae of
    :meth:`~easement.curves.TransitionCurve.inflections` and of
    :meth:`~easement.curves.TransitionCurve.curvature_extrema`, in their
    order; ``max_abs_curvature`` is ``(x, κ)`` and ``max_abs_z`` ``(x, z)``
    (``None`` without a speed), the curve's methods' results.
    """

    inflections: tuple
    extrema: tuple
    max_abs_curvature: tuple
    max_abs_z: tuple | None


#: Curves analysed per batched search (:func:`analyse_curves`): bounds its memory on very long routes.
ANALYSIS_CHUNK = 2048


def analyse_curves(curves, speed: float | None = None) -> list[CurveAnalysis]:
    """The shape analysis of many transition curves: one batched search per degree and span count.

    The curves of one degree and span count are stacked into one
    :class:`~easement.piecewise.Pieces` (:data:`ANALYSIS_CHUNK` at a time) and
    analysed by :func:`easement.piecewise.shape` (with a ``speed``, m/s:
    :func:`~easement.piecewise.shape_and_z_roots` and
    :func:`~easement.piecewise.max_abs_z`) and
    :func:`~easement.piecewise.max_abs_curvature`: the functions each curve's own
    methods call on its one-row store, vectorised over rows, so every figure
    is bit for bit the curve's own (``tests/alignment/test_route_scale.py``),
    for a few searches instead of one per curve.  A route's layout and its
    checks analyse thousands of curves this way.

    >>> from easement.alignment import TransitionSpec
    >>> curves = [design_transition(TransitionSpec(length=80.0), r) for r in (400.0, 600.0)]
    >>> [a.max_abs_curvature == c.max_abs_curvature() for a, c in zip(analyse_curves(curves), curves)]
    [True, True]
    """
    curves = list(curves)
    out: list = [None] * len(curves)
    groups: dict = {}
    for i, curve in enumerate(curves):
        groups.setdefault((curve.degree, curve.breakpoints.size), []).append(i)
    for members in groups.values():
        for c0 in range(0, len(members), ANALYSIS_CHUNK):
            part = members[c0:c0 + ANALYSIS_CHUNK]
            pieces = stack_pieces([curves[i] for i in part])
            if speed is None:
                shape, (xz, z) = piecewise.shape(pieces), (None, None)
            else:  # the shape and the zeros of dz/dx in one search, as each curve finds them
                found = piecewise.shape_and_z_roots(pieces)
                shape, (xz, z) = found.shape, piecewise.max_abs_z(pieces, speed, z_roots=found.z_roots)
            xk, k = piecewise.max_abs_curvature(pieces, extrema=shape.extrema)
            flex_x, flex_c = shape.inflections
            ext_x, ext_c = shape.extrema[0], shape.extrema[3]
            flex = _split(flex_x, flex_c, len(part))
            ext = _split(ext_x, ext_c, len(part))
            for row, i in enumerate(part):
                out[i] = CurveAnalysis(flex[row], ext[row], (float(xk[row]), float(k[row])),
                                       None if xz is None else (float(xz[row]), float(z[row])))
    return out


def _split(x: np.ndarray, rows: np.ndarray, count: int) -> list[tuple]:
    """The entries ``x`` of each row 0 … count − 1 (``rows[k]`` the row of ``x[k]``), in their order."""
    order = np.argsort(rows, kind="stable")
    bounds = np.searchsorted(rows[order], np.arange(count + 1))
    xs = x[order].tolist()
    return [tuple(xs[bounds[r]:bounds[r + 1]]) for r in range(count)]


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
    one_of("case", case, TRANSITION_CASES)
    one_of("form", form, FORMS)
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
    return preset_curve(case, form, delta, {"angle": math.degrees(theta0)}, {"curvature": turn / radius})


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


def _radius_and_turn(radius, turn) -> float:
    """The arc's radius (m, > 0), checked with the turn (+1 left, -1 right) of a transition to it."""
    radius = positive("radius", radius, "m")
    if turn not in (1, -1):
        raise EasementError(f"turn = {turn!r} must be +1 (left) or -1 (right)", field="turn", value=turn)
    return radius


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
    radius = _radius_and_turn(radius, turn)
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



# ------------------------------------------------------------ transition families
def family_transition(spec: FamilyTransitionSpec, radius: float, turn: int = 1, *, exit: bool = False,
                      where: str = "transition"):
    r"""The transition of a family of ``spec`` between a line and an arc of ``radius`` m, in its local frame.

    An :class:`easement.families.Spiral` of arc length ``spec.length`` that
    starts at the origin heading east (bearing 90°) and runs, in the direction
    of travel, from the line (κ = 0) to the arc (κ = turn/R) for an entry, or
    from the arc (κ = turn/R) to the line (κ = 0) for an ``exit`` (``turn`` =
    +1 for a left turn, −1 for a right one, the route's both times).  The
    Viennese bend's cant runs 0 → D on an entry and D → 0 on an exit, D =
    turn · ``spec.cant`` (it banks the curve).

    The cubic parabolas are graphs off their straight's tangent: an exit is the
    graph travelled backwards, from the arc onto the straight
    (:class:`easement.families.Spiral` with κ0 = ±1/R, κ1 = 0).
    ``where`` prefixes error messages.

    >>> spiral = family_transition(FamilyTransitionSpec("clothoid", 100.0), 300.0)
    >>> spiral.end_curvature * 300.0, round(spiral.deflection, 9)
    (1.0, 9.549296586)
    """
    from ..families import Spiral

    if not isinstance(spec, FamilyTransitionSpec):
        raise EasementError(f"spec is a {type(spec).__name__}, not a FamilyTransitionSpec", field="spec")
    radius = _radius_and_turn(radius, turn)
    arc, cant = turn / radius, turn * spec.cant  # the cant banks the curve: its sign is the turn's
    curvatures, cant = ((arc, 0.0), (cant, 0.0)) if exit else ((0.0, arc), (0.0, cant))
    try:  # Spiral refuses, before any position is computed, a length or a turning no quadrature can hold
        spiral = Spiral(spec.family, spec.length, *curvatures, start=(0.0, 0.0), start_bearing=90.0, cant=cant,
                        rail_head_distance=spec.rail_head_distance,
                        centre_of_gravity_height=spec.centre_of_gravity_height)
    except EasementError as error:
        raise type(error)(f"{where}: {error}", field=error.field, value=error.value) from None
    return spiral


def family_geometry(spiral, radius: float, *, exit: bool = False) -> TransitionGeometry:
    r"""Shift and centre abscissa of the circle of ``radius`` m at the arc end of a :func:`family_transition`.

    From the spiral's actual end points and directions (its family's kernel:
    Fresnel integrals, a bounded quadrature or a closed form; no series), in
    the frame of the line at its straight end (origin there, x along the line
    towards the arc, y to the left; for an ``exit`` that is the forward
    tangent run backwards from ST), as :class:`TransitionGeometry`.  With the
    spiral starting at the origin heading east, end point P and end direction
    φ, the arc's centre is the point R from the arc end of the spiral, to the
    side it turns (σ the sign of the arc's curvature):

    .. math::
       C = P + \sigma R\,(-\sin\varphi, \cos\varphi) \text{ (entry)}, \qquad C = (0, \sigma R) \text{ (exit)},

    and for an exit, with :math:`a = -(\cos\varphi, \sin\varphi)` the line run
    backwards and :math:`n = (\sin\varphi, -\cos\varphi)` its left normal,

    .. math:: k = (C - P)\cdot a, \qquad p = |(C - P)\cdot n| - R,

    (for an entry simply :math:`k = C_x`, :math:`p = |C_y| - R`).  For a
    clothoid these are the classic :math:`x_M` and :math:`\Delta r`
    (:attr:`easement.families.Spiral.centre_abscissa`, :attr:`~easement.families.Spiral.shift`).

    >>> spec = FamilyTransitionSpec("clothoid", 100.0)
    >>> g = family_geometry(family_transition(spec, 300.0), 300.0)
    >>> round(g.centre_abscissa, 6), round(g.shift, 6)
    (49.953739, 1.387512)
    >>> h = family_geometry(family_transition(spec, 300.0, exit=True), 300.0, exit=True)
    >>> round(h.centre_abscissa, 6), round(h.shift, 6)
    (49.953739, 1.387512)
    """
    radius = positive("radius", radius, "m")
    arc = spiral.start_curvature if exit else spiral.end_curvature
    if arc == 0.0:
        raise EasementError("the transition does not end on an arc: its curvature at the arc end is 0",
                            field="spiral")
    sigma = 1.0 if arc > 0 else -1.0
    end = spiral.end
    px, py = float(end[0]) - spiral.start[0], float(end[1]) - spiral.start[1]
    phi = float(spiral.direction(spiral.length)) - spiral.start_direction
    if not exit:
        cx, cy = px - sigma * radius * math.sin(phi), py + sigma * radius * math.cos(phi)
        return TransitionGeometry(px, py, abs(phi), cx, abs(cy) - radius)
    c, s = math.cos(phi), math.sin(phi)
    # CS (the origin) and the centre (0, σR), from ST along a = −(c, s) and its left normal n = (s, −c).
    wx, wy = -px, -py
    k = -(wx * c + (sigma * radius + wy) * s)
    across = wx * s - (sigma * radius + wy) * c
    return TransitionGeometry(-(wx * c + wy * s), wx * s - wy * c, abs(phi), k, abs(across) - radius)
