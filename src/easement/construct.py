r"""Construction of nonparametric Bézier and B-spline transitions from endpoint conditions.

Two routes lead to the same curve:

* the paper's **closed forms** — Eqs. 5–10 for Bézier ordinates, Eqs. 12–15 for
  de Boor ordinates — applied at each end and, at the end point, to the mirror
  image x → Δ − x (replace {y0, θ0, κ0} by {yn, −θn, κn}; the paper's printed
  "180° − θn" flips the sign of the curvature term, see docs/equations.md);
* a **general solver** for any consistent condition set: every condition is a
  linear equation on a derivative of y at an end, and the derivative of a
  B-spline at an end is a linear combination of its ordinates, so the
  ordinates solve one square linear system.

:func:`design` uses the closed form where it applies (every end's conditions a
prefix y, θ, κ[, dκ/dl] of what fixes its first ordinates) and the general
solver otherwise (for example case a, whose end position is free).
"""

from __future__ import annotations

import math
from types import MappingProxyType

import numpy as np

from . import analysis
from .conditions import Conditions, EndCondition
from .curves import TransitionCurve
from .errors import ConditionError, DegreeError, EasementError, KnotError
from .kernels import bspline
from .limits import LIMITS

__all__ = [
    "design", "layout", "verify", "end_errors", "closed_form_bezier", "closed_form_bspline", "closed_form_end", "solve_general",
    "FORMS", "CONDITION_RTOL", "MIN_KNOT_SPACING",
]

FORMS = ("bezier", "bspline")

#: Relative tolerances to which every design meets each kind of end condition (:func:`verify`); a
#: condition on a higher derivative is held less tightly, as double precision loses digits with each order.
CONDITION_RTOL = MappingProxyType({"y": 1e-9, "angle": 1e-9, "curvature": 1e-7, "curvature_rate": 1e-5})
#: Smallest distance between interior knots, and from a knot to 0 or 1 (knots are fractions of Δ).
MIN_KNOT_SPACING = 1e-9


def _check_form(form: str) -> str:
    if form not in FORMS:
        raise EasementError(f"form = {form!r} is not known; valid forms: 'bezier', 'bspline'")
    return form


def _check_interior(interior_knots) -> np.ndarray:
    try:
        inner = np.asarray(interior_knots, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise KnotError(f"interior_knots = {interior_knots!r} must be a list of numbers in (0, 1)") from None
    if not np.all(np.isfinite(inner)):
        raise KnotError(f"interior_knots = {inner.tolist()} must be finite numbers strictly inside (0, 1)")
    if np.any((inner <= 0) | (inner >= 1)):
        raise KnotError(f"interior_knots = {inner.tolist()} must lie strictly inside (0, 1)")
    if np.any(np.diff(inner) <= 0):
        raise KnotError(f"interior_knots = {inner.tolist()} must be strictly increasing")
    gaps = np.diff(np.concatenate([[0.0], inner, [1.0]]))
    if np.any(gaps < MIN_KNOT_SPACING):
        raise KnotError(f"interior_knots = {inner.tolist()} has knots closer than {MIN_KNOT_SPACING:g} to each other "
                        f"or to 0 and 1 (knots are fractions of delta); spread them out")
    return inner


def layout(conditions: Conditions, form: str = "bezier", degree: int | None = None, interior_knots=None):
    """Degree and full knot vector for ``form`` that match the number of conditions.

    Returns ``(degree, knots)``.  The default is the minimal degree of Table 2;
    B-spline interior knots default to evenly spaced, as in the paper.  A
    mismatch is a :class:`DegreeError` that says which degree (or knot count)
    would fit.
    """
    _check_form(form)
    m = conditions.count()
    if degree is not None and (not isinstance(degree, (int, np.integer)) or isinstance(degree, bool) or degree < 1):
        raise DegreeError(f"degree = {degree!r} must be a whole number >= 1")
    if form == "bezier":
        if interior_knots is not None and len(np.atleast_1d(interior_knots)):
            raise KnotError("interior_knots are for form = 'bspline'; a Bézier curve has none")
        n = m - 1 if degree is None else int(degree)
        if n + 1 != m:
            raise DegreeError(
                f"degree = {n}: a Bézier curve of degree {n} has {n + 1} ordinates, but the "
                f"conditions fix {m}; use degree = {m - 1} (or change the conditions)"
            )
        if n < 1:
            raise DegreeError(f"{m} condition(s) give degree {n}; give at least two conditions")
        return n, bspline.clamped(n)
    if interior_knots is not None:
        inner = _check_interior(interior_knots)
        fit = m - 1 - inner.size
        if degree is None:
            if fit < 1:
                raise DegreeError(
                    f"{inner.size} interior knots leave degree {fit} for {m} conditions; "
                    f"use at most {m - 2} interior knots"
                )
            degree = fit
        elif int(degree) != fit:
            raise DegreeError(
                f"degree = {degree} with {inner.size} interior knots has {int(degree) + inner.size + 1} "
                f"de Boor ordinates, but the conditions fix {m}; with these knots use degree = {fit}"
                + (f", or with degree {degree} give {m - int(degree) - 1} interior knots" if m - int(degree) - 1 >= 0 else "")
            )
    else:
        if degree is None:
            degree, count = conditions.bspline_layout()
        else:
            count = m - int(degree) - 1
            if count < 0:
                raise DegreeError(
                    f"degree = {degree} needs at least {int(degree) + 1} conditions, but {m} are given; "
                    f"use degree <= {m - 1}"
                )
        inner = np.arange(1, count + 1) / (count + 1)
    if degree < 1:
        raise DegreeError(f"{m} condition(s) give degree {degree}; give at least two conditions")
    return int(degree), bspline.clamped(int(degree), inner)


def _prefix_count(end: EndCondition) -> int | None:
    """How many leading ordinates the end fixes by itself: r + 1 if exactly orders 0..r are imposed, else None."""
    orders = sorted(end.derivatives())
    return len(orders) if orders == list(range(len(orders))) else None


def closed_form_bezier(conditions: Conditions, degree: int) -> np.ndarray | None:
    r"""Bézier ordinates from the paper's closed forms, or ``None`` where they do not apply.

    At the start (Eqs. 5–8):

    .. math::
       y_0 &= y(0)                                                   &\text{(5)}\\
       y_1 &= y_0 + \tfrac{\Delta}{n}\tan\theta_0                    &\text{(6)}\\
       y_2 &= y_0 + \tfrac{2\Delta}{n}\tan\theta_0 + h/\cos\theta_0,\quad
       h = \frac{\kappa_0 \Delta^2}{n(n-1)\cos^2\theta_0}            &\text{(7)}

    and, for a condition on dκ/dl, the forward-difference rule behind Eqs. 9–10,
    :math:`y_3 = 3y_2 - 3y_1 + y_0 + y'''(0)\,\Delta^3 / (n(n-1)(n-2))`; with
    κ0 = 0 and smooth curvature it gives Eq. 8 with r = 3 (four aligned points),
    and at a horizontal end Eq. 10.  The end uses the mirror image.
    """
    n = degree
    c0 = _prefix_count(conditions.start)
    c1 = _prefix_count(conditions.end)
    if c0 is None or c1 is None or c0 + c1 != n + 1:
        return None
    delta = conditions.delta
    y = np.empty(n + 1)
    y[:c0] = _bezier_start(conditions.start, n, delta)
    y[n + 1 - c1 :] = _bezier_start(conditions.mirrored().start, n, delta)[::-1]
    return y


def _bezier_start(end: EndCondition, n: int, delta: float) -> np.ndarray:
    d = end.derivatives()
    if not d:
        return np.empty(0)
    out = [d[0]]  # Eq. 5
    if 1 in d:
        out.append(d[0] + delta / n * math.tan(end.theta))  # Eq. 6
    if 2 in d:
        c = math.cos(end.theta)
        h = end.curvature * delta**2 / (n * (n - 1) * c**2)  # Eq. 7
        out.append(d[0] + 2 * delta / n * math.tan(end.theta) + h / c)
    if 3 in d:
        third = d[3] * delta**3 / (n * (n - 1) * (n - 2))
        out.append(3 * out[2] - 3 * out[1] + out[0] + third)  # Eqs. 8-10
    return np.array(out)


def closed_form_bspline(conditions: Conditions, degree: int, knots) -> np.ndarray | None:
    r"""De Boor ordinates from the paper's closed forms (Eqs. 12–15), or ``None``.

    .. math::
       d_0 &= y_0, \qquad d_1 = y_0 + \xi_1 \tan\theta_0,\quad \xi_1 = \Delta t_n / n   &\text{(13)}\\
       d_2 &= y_0 + \xi_2 \tan\theta_0 + h/\cos\theta_0,\quad
       h = \frac{t_n t_{n+1} \kappa_0 \Delta^2}{n(n-1)\cos^2\theta_0}               &\text{(14)}\\
       d_k &= y_0 + \xi_k \tan\theta_0,\ k \le r \ \text{(G}^r\text{ contact with a line)} &\text{(15)}

    (:math:`t_n, t_{n+1}` in the paper's notation are the first two knots after
    the end knots.)  A dκ/dl condition has a closed form here only as Eq. 15
    (κ = 0 and smooth curvature); other such sets go to :func:`solve_general`.
    """
    u = np.asarray(knots, dtype=float)
    p = degree
    count = u.size - p - 1
    c0 = _prefix_count(conditions.start)
    c1 = _prefix_count(conditions.end)
    if c0 is None or c1 is None or c0 + c1 != count or max(c0, c1) > p + 1:
        return None
    start = _bspline_start(conditions.start, p, u, conditions.delta)
    mirrored_knots = 1.0 - u[::-1]
    end = _bspline_start(conditions.mirrored().start, p, mirrored_knots, conditions.delta)
    if start is None or end is None:
        return None
    d = np.empty(count)
    d[:c0] = start
    d[count - c1 :] = end[::-1]
    return d


def _bspline_start(end: EndCondition, p: int, u: np.ndarray, delta: float) -> np.ndarray | None:
    d = end.derivatives()
    if not d:
        return np.empty(0)
    xi = delta * bspline.greville(u, p)  # Eq. 12
    y0 = d[0]
    out = [y0]
    if 1 in d:
        out.append(y0 + xi[1] * math.tan(end.theta))  # Eq. 13
    if 2 in d:
        c = math.cos(end.theta)
        tn, tn1 = u[p + 1], u[p + 2]
        h = tn * tn1 * end.curvature * delta**2 / (p * (p - 1) * c**2)  # Eq. 14
        out.append(y0 + xi[2] * math.tan(end.theta) + h / c)
    if 3 in d:
        if not (end.curvature == 0 and end.curvature_rate == 0):
            return None
        out.append(y0 + xi[3] * math.tan(end.theta))  # Eq. 15, r = 3
    return np.array(out)


def _end_rows(knots: np.ndarray, degree: int, orders, at: float) -> np.ndarray:
    """Rows of the linear maps ordinates → d^j y/dt^j at parameter ``at``, for each order j."""
    count = knots.size - degree - 1
    rows = []
    for j in orders:
        u, p, c = knots, degree, np.eye(count)
        for _ in range(j):
            u, p, c = bspline.derivative(u, p, c)
        rows.append(bspline.evaluate(u, p, c, at) if j <= degree else np.zeros(count))
    return np.array(rows).reshape(len(rows), count)


def closed_form_end(conditions: Conditions, form: str, degree: int, knots) -> tuple[str, np.ndarray] | None:
    """The ordinates one end fixes by itself through the closed forms, or ``None``.

    Where the whole closed form does not apply (for example case a, whose end
    position is free), one end's conditions may still be a prefix y, θ, κ[, dκ/dl]:
    its leading ordinates then follow from Eqs. 5–8 (Bézier) or 13–15 (B-spline)
    exactly, and only the rest needs the solver.  Returns ``("start", values)``
    or ``("end", values)`` (values in order from that end's side), preferring
    the end that fixes more ordinates.
    """
    u = np.asarray(knots, dtype=float)
    count = u.size - degree - 1
    best = None
    for side, end, side_knots in (("start", conditions.start, u), ("end", conditions.mirrored().start, 1.0 - u[::-1])):
        c = _prefix_count(end)
        if not c or c >= count or c > degree + 1:
            continue
        if form == "bezier":
            values = _bezier_start(end, degree, conditions.delta)
        else:
            values = _bspline_start(end, degree, side_knots, conditions.delta)
        if values is not None and (best is None or values.size > best[1].size):
            best = (side, values)
    return best


def solve_general(conditions: Conditions, degree: int, knots, fixed: tuple[str, np.ndarray] | None = None) -> np.ndarray:
    r"""Ordinates meeting every condition, by one square linear solve.

    Each condition is :math:`y^{(j)}(x_e) = v`, with :math:`x_e \in \{0, \Delta\}`
    and :math:`v` from :meth:`EndCondition.derivatives`.  Since
    :math:`d^j y/dx^j = \Delta^{-j} d^j y/dt^j` and the t-derivative at an end
    is linear in the ordinates, the conditions form :math:`A\,d = b`, scaled
    in t so that the matrix entries are of order :math:`n^j`.

    ``fixed`` (from :func:`closed_form_end`) gives the ordinates one end fixes
    in closed form; that end's conditions are then met exactly and only the
    other end's are solved for the remaining ordinates.

    Raises :class:`ConditionError` if the system is singular (the conditions do
    not fix the curve) and :class:`DegreeError` if it is not square.
    """
    u = np.asarray(knots, dtype=float)
    count = u.size - degree - 1
    m = conditions.count()
    if m != count:
        raise DegreeError(f"{m} conditions cannot fix {count} ordinates; they must be equal")
    known = np.full(count, np.nan)
    if fixed is not None:
        side, values = fixed
        if side == "start":
            known[: values.size] = values
        else:
            known[count - values.size :] = values[::-1]
    rows, rhs = [], []
    for side, end, at in (("start", conditions.start, 0.0), ("end", conditions.end, 1.0)):
        if fixed is not None and fixed[0] == side:
            continue  # met exactly by the closed-form ordinates
        d = end.derivatives()
        orders = sorted(d)
        rows.append(_end_rows(u, degree, orders, at))
        rhs.extend(d[j] * conditions.delta**j for j in orders)
    a = np.vstack(rows)
    b = np.array(rhs)
    free = np.isnan(known)
    if not free.all():
        b = b - a[:, ~free] @ known[~free]
        a = a[:, free]
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise ConditionError(
            f"the conditions give end derivatives beyond double precision at delta = {conditions.delta:g} m "
            "(an angle too close to 90 degrees, or a curvature or rate too large for this length); "
            "give values of a real road or railway"
        )
    rank = np.linalg.matrix_rank(a)
    if a.shape[0] != a.shape[1] or rank < a.shape[1]:
        raise ConditionError(
            f"the {m} conditions do not fix the curve of degree {degree} (rank {rank} < {a.shape[1]}): "
            "some conditions repeat what others already fix; try other conditions, a higher degree "
            "with more conditions, or interior knots further from the ends"
        )
    known[free] = np.linalg.solve(a, b)
    return known


def _show(name: str, value: float) -> str:
    if name == "angle":
        return f"{math.degrees(value):.10g} degrees"
    unit = {"y": "m", "curvature": "1/m", "curvature_rate": "1/m^2"}[name]
    return f"{value:.6g} {unit}"


def end_errors(derivatives, want: dict, size, rtol=CONDITION_RTOL) -> dict:
    r"""Relative errors of curves' ends against their conditions, vectorised over rows: :func:`verify`'s rule.

    Parameters
    ----------
    derivatives : array, shape ``(4, R)``
        :math:`d^j y/dx^j`, j = 0..3, at that end (m, 1, 1/m, 1/m²), for ``R`` curves.
    want : dict
        ``{"y": m, "angle": rad, "curvature": 1/m, "curvature_rate": 1/m²}``, each an
        array ``(R,)`` (NaN where the quantity is free at that row) or absent.
    size : array, shape ``(R,)``
        The curves' sizes :math:`L = \max(\Delta, \max_k |y_k|)` in metres.
    rtol : mapping
        Relative tolerance per quantity (:data:`CONDITION_RTOL`).

    Returns
    -------
    dict
        ``{name: (errors, tolerance, values)}`` for each quantity in ``want``: the
        relative errors, shape ``(R,)`` (NaN where the quantity is free), its
        tolerance, and the curves' own values there.
    """
    d0, d1, d2, d3 = np.asarray(derivatives, dtype=float)
    size = np.asarray(size, dtype=float)
    with np.errstate(all="ignore"):
        got = {
            "y": d0,
            "angle": np.arctan(d1),
            "curvature": analysis.curvature(d1, d2),
            "curvature_rate": analysis.curvature_rate(d1, d2, d3),
        }
        natural = {"y": size, "angle": np.ones_like(size), "curvature": 1.0 / size, "curvature_rate": size**-2.0}
        out = {}
        for name, value in want.items():
            value = np.asarray(value, dtype=float)
            if name in ("y", "angle"):
                reference = np.maximum(np.abs(value), natural[name])
            else:
                reference = np.where(value == 0, natural[name], np.abs(value))
            out[name] = (np.abs(got[name] - value) / reference, rtol[name], got[name])
    return out


def _check_ordinates(y: np.ndarray, conditions: Conditions) -> float:
    """The largest |ordinate| (m), if every ordinate is finite and within easement's range; else the reason."""
    largest = float(np.max(np.abs(y))) if y.size else 0.0
    if not np.all(np.isfinite(y)) or largest > LIMITS.max_magnitude:
        steep = [(abs(math.tan(end.theta)), label, end.angle) for label, end in
                 (("start", conditions.start), ("end", conditions.end)) if end.angle is not None]
        why = "a curvature too large for this delta, or positions far larger than delta"
        if steep and max(steep)[0] * conditions.delta > LIMITS.max_magnitude:
            slope, label, angle = max(steep)
            why = f"{label}.angle = {angle!r} degrees, a slope of {slope:.3g}, is too steep for this delta"
        raise ConditionError(
            f"the design's control ordinates reach {largest:.3g} m, beyond easement's range of numbers "
            f"({LIMITS.max_magnitude:g} m): the conditions are ill-conditioned at delta = {conditions.delta:g} m "
            f"({why}); give values of a real road or railway"
        )
    return largest


def verify(curve: TransitionCurve, conditions: Conditions, rtol=CONDITION_RTOL) -> None:
    r"""Refuse a designed curve that does not meet each of its end conditions to its relative tolerance.

    ``rtol`` maps each kind of condition to its relative tolerance
    :math:`r` (:data:`CONDITION_RTOL`: 1e-9 for positions and angles, 1e-7
    for curvatures, 1e-5 for curvature rates).  Every condition is checked on
    the curve itself, at x = 0 (the first span) and x = Δ (the last).  A
    condition with a value is met relative to that value; a zero (a horizontal
    tangent, zero curvature, smooth curvature) relative to the curve's own
    size :math:`L = \max(\Delta, \max_k |y_k|)` in metres (:func:`end_errors`):

    * position: :math:`|y - y_e| \le r \max(|y_e|, L)`;
    * tangent angle: :math:`|\theta - \theta_e| \le r \max(|\theta_e|, 1)` (radians);
    * curvature: :math:`|\kappa - \kappa_e| \le r |\kappa_e|`, or :math:`r / L` for :math:`\kappa_e = 0`;
    * curvature rate: :math:`|\dot\kappa - \dot\kappa_e| \le r |\dot\kappa_e|`, or :math:`r / L^2` for zero.

    The control ordinates must also be finite and within easement's range of
    numbers (:data:`easement.limits.LIMITS`).  A design that fails is
    ill-conditioned at its scale (a Δ of a micrometre with a radius of a
    kilometre, ordinates far larger than Δ, an angle near 90°): double
    precision cannot hold its conditions, and the :class:`ConditionError`
    names the condition, what the curve has there and why, instead of
    returning a curve that is wrong.

    >>> from easement.conditions import EndCondition
    >>> c = Conditions(100.0, EndCondition(y=0.0, angle=0.0, curvature=0.0), EndCondition(y=1.0))
    >>> verify(design(c), c) is None
    True
    """
    largest = _check_ordinates(curve.ordinates, conditions)
    size = np.array([max(conditions.delta, largest)])
    for label, end, x, side in (("start", conditions.start, 0.0, "right"), ("end", conditions.end, curve.delta, "left")):
        if not end.given:
            continue
        d = np.array([[curve.derivative(x, j, side)] for j in range(4)], dtype=float)
        want = {"y": end.y, "angle": end.theta, "curvature": end.curvature, "curvature_rate": end.curvature_rate}
        want = {name: np.array([value]) for name, value in want.items() if value is not None}
        for name, (error, tolerance, got) in end_errors(d, want, size, rtol).items():
            if not error[0] <= tolerance:  # also NaN
                raise ConditionError(
                    f"the design misses {label}.{name}: the curve has {_show(name, float(got[0]))} instead of "
                    f"{_show(name, float(want[name][0]))} (relative error {error[0]:.2g} > {tolerance:g}); the "
                    f"conditions are ill-conditioned at this scale (delta = {conditions.delta:g} m, ordinates up to "
                    f"{largest:.3g} m), so double precision cannot hold them: give lengths, positions and radii of "
                    "a real road or railway, or other conditions"
                )


def design(
    conditions: Conditions,
    form: str = "bezier",
    degree: int | None = None,
    interior_knots=None,
    method: str = "auto",
) -> TransitionCurve:
    """Design the transition curve that meets ``conditions``.

    Parameters
    ----------
    conditions : Conditions
    form : {'bezier', 'bspline'}
    degree : int, optional
        Default: the minimal degree of Table 2.
    interior_knots : sequence of float, optional
        B-spline only; strictly increasing, strictly inside (0, 1).  Default:
        evenly spaced, as many as the conditions need.
    method : {'auto', 'closed', 'general'}
        ``auto`` uses the closed forms where they apply and the general solver
        elsewhere (with the ordinates one end fixes in closed form, if any:
        :func:`closed_form_end`); ``closed`` raises if they do not apply; ``general`` always
        uses the solver.

    Raises
    ------
    ConditionError
        Also for a design that does not meet its own conditions to
        :data:`CONDITION_RTOL` (:func:`verify`): an ill-conditioned one is
        refused, never returned.

    >>> from easement.conditions import EndCondition, Conditions
    >>> c = Conditions(500.0, EndCondition.make(y=0, angle=45, radius=-1000), EndCondition.make(y=250, angle=26.56505117707799))
    >>> (design(c).ordinates / 500).round(4).tolist()
    [0.0, 0.25, 0.3821, 0.375, 0.5]
    """
    if method not in ("auto", "closed", "general"):
        raise EasementError(f"method = {method!r} is not known; valid: 'auto', 'closed', 'general'")
    p, knots = layout(conditions, form, degree, interior_knots)
    ordinates = None
    if method != "general":
        if form == "bezier":
            ordinates = closed_form_bezier(conditions, p)
        else:
            ordinates = closed_form_bspline(conditions, p, knots)
        if ordinates is None and method == "closed":
            raise ConditionError(
                "the paper's closed forms do not apply to these conditions "
                f"(start: {', '.join(conditions.start.given) or 'none'}; end: {', '.join(conditions.end.given) or 'none'}); "
                "use method = 'general'"
            )
    if ordinates is None:
        fixed = closed_form_end(conditions, form, p, knots) if method == "auto" else None
        ordinates = solve_general(conditions, p, knots, fixed)
    _check_ordinates(np.asarray(ordinates, dtype=float), conditions)  # before the curve's own arithmetic
    curve = TransitionCurve(form=form, degree=p, delta=conditions.delta, knots=knots,
                            ordinates=ordinates, conditions=conditions)
    verify(curve, conditions)
    return curve
