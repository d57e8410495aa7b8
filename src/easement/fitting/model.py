r"""The fitted alignment as a parameter vector: an element chain whose construction gives G1 and G2.

A :class:`Layout` fixes the elements' kinds (``line``, ``arc``,
``transition``) and the transitions' family; a parameter vector then gives

* ``u``: the start point's offset (m) along the normal of the initial start
  direction from ``base`` (the start slides across the route, not along it);
* ``theta``: the start direction (radians counter-clockwise from east);
* one length per element (m);
* the curvature *levels* (1/m): one per arc, and one where two transitions meet
  or a transition opens the chain.  A line's curvature is 0; a transition runs
  from the level of the element before it to the level of the one after.

Each element starts where the one before ends, in its end direction (G1 at
every joint by construction), and a transition starts and ends with its
neighbours' curvatures (G2 at both its ends by construction): whatever the
parameters, the chain is a valid alignment.  An arc that meets a line or
another arc directly is G1 there, as designed.

:func:`evaluate` gives points, directions and curvatures at stations;
:func:`project` the foot station and signed offset (+ left) of survey points
(Newton's method on (q − P(s))·T(s) = 0 from a guess, at most ``iterations`` steps, until no foot moves
by more than 1e-9 m);
:func:`jacobian` the derivative of the offsets with respect to the parameters
at fixed foot stations — exact to first order, since the foot moves along
the tangent and the offset is measured along the normal: ∂e/∂p = −N·∂P/∂p.
∂P/∂p propagates along the chain: an element's start pose (P_j, θ_j) moves
with the parameters of every element before it,
dP_{j+1} = dP_j + dθ_j J (P_{j+1} − P_j) + R(θ_j) ∂ℓ_j, dθ_{j+1} = dθ_j + ∂Δθ_j
(J the quarter turn, ℓ_j the element's end in its own frame, differentiated
in its own length and levels by forward differences).

Transitions follow :mod:`easement.kernels.spiral` (every curvature-law
family: positions to 1e-9 m).  The kernels here are pure functions of arrays.

**The graph families** (:data:`GRAPH_FAMILIES`: the paper's polynomials of
case a, a Bézier quartic, and case d, a Bézier sextic and the quartic
B-spline of three spans, all with Kobryń's C = 1/2; the two cubic parabolas)
are graphs y(x) over a tangent, not
curvature laws: the paper's over the *arc's* end tangent (from x = 0 on the
straight, sloping by tan θ0 = −CΔ/R, to x = Δ with slope 0 and κ = 1/R;
:func:`easement.alignment.transition.design_transition` with
``length_kind="delta"``), the cubic parabola y = a x³ over the *straight's*
tangent.  Their element parameter is therefore not the arc length but the
abscissa: the element's "length" is Δ (its tangent length, m), and a chain
station inside it is its start's plus x (an entry, from the straight) or
plus Δ − x (an exit, the same graph of curvature −κ travelled backwards from
the arc), so that y(x) is evaluated directly, with no arc length to invert.
Such a station runs |dP/dx| = √(1 + y′²) times as fast as the arc length (the
*speed*, 1 for every other element): Newton's step for a foot is
(q − P)·T / (speed · (1 − κ·offset)), and :func:`arc_stations` and
:func:`arc_lengths` turn stations and lengths into arc lengths for the result.
A graph transition runs between a straight and an arc: of its two levels one
must be 0, so a level between two transitions is held at 0 (a reverse curve's
S; :func:`zero_levels`) unless both of those transitions come from lines (a
curve without its arc: then it is their common 1/R); a graph transition
whose ends are both curvatures (arc to arc) is no member of its family and is
laid out as a clothoid, which :func:`graph_fault` reports so that the fit
can refuse it.  The cubic parabolas take the arc's curvature as their
nominal 1/R and end, as :mod:`easement.families` defines them, with a
curvature a little below it (the chain is G2 only to first order there).

Case a's two forms are one curve at the fit's C = 1/2, so case a has one
family: its five conditions y(0) = 0, y′(0) = −CΔ/R, y″(0) = 0, y′(Δ) = 0,
y″(Δ) = 1/R are met by the cubic y = (x³/Δ − 3Δx)/(6R) exactly when C = 1/2
(y′(0) = −Δ/(2R)); a cubic lies in the space of the quartic Bézier and in that
of the cubic B-spline with a knot at Δ/2, each of which the five conditions
fix uniquely, so both forms are that cubic (for another C they differ:
tests/fitting/test_graph_families.py checks both).  Case d's quartic
B-spline (knots at Δ/3, 2Δ/3) and its Bézier sextic are different curves
(4.6 cm apart at Δ = 100 m, R = 400 m).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from ..kernels import spiral

__all__ = ["Layout", "evaluate", "project", "jacobian", "poses", "element_curvatures", "LINE", "ARC", "TRANSITION",
           "FIT_FAMILIES", "LAW_FAMILIES", "GRAPH_FAMILIES", "zero_levels", "arc_lengths", "arc_stations",
           "graph_fault", "GraphFamily"]

LINE, ARC, TRANSITION = "line", "arc", "transition"
#: The curvature laws of :mod:`easement.kernels.spiral`: elements parametrised by their arc length.
LAW_FAMILIES = spiral.FAMILY_NAMES


class GraphFamily(NamedTuple):
    """The :class:`~easement.alignment.chain.TransitionSegment` a graph family's transitions are written as.

    ``family`` its family; ``case`` and ``form`` the paper's case (``"a"``, ``"d"``) and form (``"bezier"``,
    ``"bspline"``), None for the cubic parabolas.
    """

    family: str
    case: str | None = None
    form: str | None = None

    @property
    def options(self) -> dict:
        """The keywords of its :class:`~easement.alignment.chain.TransitionSegment` beside ``family``: ``case``
        and ``form`` for the paper's polynomials, none for the cubic parabolas.

        >>> GRAPH_FAMILIES["polynomial-d-bspline"].options, GRAPH_FAMILIES["cubic-parabola"].options
        ({'case': 'd', 'form': 'bspline'}, {})
        """
        return {key: value for key, value in (("case", self.case), ("form", self.form)) if value is not None}


#: The graph families a fit can use, by name: the :class:`GraphFamily` (family, case, form) of the
#: :class:`~easement.alignment.chain.TransitionSegment` they are written as, all the paper's with Kobryń's C = 1/2.
#: Case a has no B-spline family of its own: at C = 1/2 its Bézier quartic and its cubic B-spline are one curve,
#: the cubic y = (x³/Δ − 3Δx)/(6R) (see the module's text), while case d's two forms differ.
GRAPH_FAMILIES = MappingProxyType({
    "polynomial": GraphFamily("polynomial", "a", "bezier"),  # the paper's case a: G2, a Bezier quartic
    "polynomial-d": GraphFamily("polynomial", "d", "bezier"),  # the paper's case d: G3, a Bezier sextic
    "polynomial-d-bspline": GraphFamily("polynomial", "d", "bspline"),  # case d: G3, a quartic B-spline, 3 spans
    "cubic-parabola": GraphFamily("cubic-parabola"),
    "cubic-parabola-tangent": GraphFamily("cubic-parabola-tangent"),
})
#: The families a fit can use: the curvature laws, then the graphs (the order "best" prefers in a near tie).
FIT_FAMILIES = LAW_FAMILIES + tuple(GRAPH_FAMILIES)
_LENGTH_STEP = 1e-6
_LEVEL_STEP = 1e-9
#: Newton's method for the feet stops once no foot moves by more than this (m).
_FOOT_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Layout:
    """The structure of a fitted chain: kinds, family, and which level each element's ends take.

    ``start_level[i]``/``end_level[i]`` index the levels (−1: curvature 0);
    ``level_kind[k]`` is ``"arc"`` or ``"apex"`` (between two transitions or at an open end).
    """

    kinds: tuple
    family: str
    start_level: tuple
    end_level: tuple
    level_kind: tuple

    @property
    def size(self) -> int:
        return len(self.kinds)

    @property
    def parameter_count(self) -> int:
        return 2 + self.size + len(self.level_kind)

    def lengths(self, x: np.ndarray) -> np.ndarray:
        return np.asarray(x[2:2 + self.size])

    def levels(self, x: np.ndarray) -> np.ndarray:
        return np.asarray(x[2 + self.size:])


@functools.lru_cache(maxsize=256)
def zero_levels(layout: Layout) -> frozenset:
    """The levels a graph family holds at 0: every ``"apex"`` level one of whose transitions has a curvature at its
    other end (see the module's text); none for a curvature law."""
    if layout.family not in GRAPH_FAMILIES:
        return frozenset()
    zero = set()
    for i, kind in enumerate(layout.kinds):
        a, b = layout.start_level[i], layout.end_level[i]
        if kind != TRANSITION:
            continue
        for level, other in ((a, b), (b, a)):
            if level >= 0 and layout.level_kind[level] == "apex" and other != -1:
                zero.add(level)
    return frozenset(zero)


def element_curvatures(layout: Layout, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(k0, k1)``: each element's start and end curvature, 1/m (a graph family's :func:`zero_levels` at 0)."""
    levels = np.concatenate([layout.levels(x), [0.0]])  # index -1 is 0
    zero = zero_levels(layout)
    if zero:
        levels[sorted(zero)] = 0.0
    return levels[np.asarray(layout.start_level)], levels[np.asarray(layout.end_level)]


def _is_graph(family: str, kind: str, k0: float, k1: float) -> bool:
    """Whether the element is a graph transition between a straight and an arc (evaluated by its abscissa)."""
    return kind == TRANSITION and family in GRAPH_FAMILIES and (k0 == 0.0) != (k1 == 0.0)


def _curve_coefficient(delta: float, curvature: float) -> float:
    """a of the ``cubic-parabola`` y = a x³ = κx³/(6L) ending at x = ``delta`` (m), L its arc length there.

    L = ℓ(Δ; a(L)) is a fixed point that contracts fast (ℓ grows with a only by the square of the slope).
    """
    radius = 1.0 / curvature
    length = delta
    for _ in range(60):
        new = float(spiral.cubic_parabola_length(np.array([delta]), spiral.cubic_parabola_coefficient(radius,
                                                                                                     length))[0])
        if abs(new - length) <= 4e-16 * delta:
            break
        length = new
    return spiral.cubic_parabola_coefficient(radius, length)


@functools.lru_cache(maxsize=1024)
def _forward_graph(family: str, delta: float, curvature: float):
    """``(derivative(x, order), arc_length(x))`` of the graph of ``family`` over x in [0, ``delta``] whose curvature
    at the arc end is ``curvature`` (signed, nominal for the cubic parabolas), in the frame of its tangent."""
    name, case, form = GRAPH_FAMILIES[family]
    if name == "polynomial":
        from ..alignment.specs import TransitionSpec
        from ..alignment.transition import design_transition
        from ..errors import EasementError

        try:
            curve = design_transition(TransitionSpec(length=delta, case=case, length_kind="delta", form=form),
                                      1.0 / abs(curvature), 1 if curvature > 0 else -1)
        except EasementError as error:  # a Δ/R no road has (one least-squares trial drove Δ to 101,780 m at R = 487 m)
            raise EasementError(
                f"family = {family!r}: its transition of Δ = {delta:.6g} m to R = {1.0 / curvature:.6g} m cannot be "
                f"designed ({error}); the points do not fix this family's transitions: fit them with a curvature law "
                f"(valid: {', '.join(LAW_FAMILIES)})", field="family", value=family) from None
        return curve.derivative, curve.station
    if name == "cubic-parabola-tangent":
        a = spiral.cubic_parabola_coefficient(1.0 / curvature, delta)
    else:
        a = _curve_coefficient(delta, curvature)
    return (lambda x, order: spiral.cubic_parabola(x, a, order)), (lambda x: spiral.cubic_parabola_length(x, a))


def _graph_local(family: str, u: np.ndarray, delta: float, k0: float, k1: float):
    """x, y, θ, κ and speed at abscissa stations ``u`` in [0, Δ] of a graph transition, in its start frame."""
    entry = k0 == 0.0
    derivative, _ = _forward_graph(family, float(delta), float(k1 if entry else -k0))
    gx = u if entry else delta - u
    gy, slope, bend = derivative(gx, 0), derivative(gx, 1), derivative(gx, 2)
    phi = np.arctan(slope)
    speed = np.sqrt(1.0 + slope * slope)
    kappa = bend / (speed * speed * speed)
    if entry:  # from the graph's start, along its tangent there
        x0, y0, phi0 = 0.0, 0.0, math.atan(float(derivative(np.array([0.0]), 1)[0]))
        turn = phi0
    else:  # from its end at the arc, backwards: direction phi(Δ) + π, the curvature's sign flipped
        end = np.array([float(delta)])
        x0, y0 = float(delta), float(derivative(end, 0)[0])
        phi0 = math.atan(float(derivative(end, 1)[0]))
        turn, kappa = phi0 + math.pi, -kappa
    c, d = math.cos(turn), math.sin(turn)
    dx, dy = gx - x0, gy - y0
    return c * dx + d * dy, -d * dx + c * dy, phi - phi0, kappa, speed


def _local(kind: str, family: str, s: np.ndarray, length: float, k0: float, k1: float):
    """x, y, θ, κ and speed |dP/ds| at local stations ``s`` of one element in its start frame (extrapolated beyond
    its ends): ``s`` is the arc length (speed 1), or a graph transition's abscissa (see the module's text)."""
    s = np.asarray(s, dtype=float)
    if kind == LINE:
        zero = np.zeros_like(s)
        return s, zero, zero, zero, np.ones_like(s)
    if kind == ARC:
        k = k0
        x = s * np.sinc(k * s / math.pi)
        y = s * np.sin(0.5 * k * s) * np.sinc(k * s / (2.0 * math.pi))
        return x, y, k * s, np.full_like(s, k), np.ones_like(s)
    inside = np.clip(s, 0.0, length)
    speed = None
    law = family if family in LAW_FAMILIES else "clothoid"  # a graph family's arc-to-arc stand-in (graph_fault)
    if k0 == k1:
        x, y = inside.copy(), np.zeros_like(inside)  # a degenerate transition: the law of a straight
        theta = k0 * inside
        if k0:
            x, y, _, _, _ = _local(ARC, family, inside, length, k0, k0)
    elif _is_graph(family, kind, k0, k1):
        x, y, theta, kappa, speed = _graph_local(family, inside, length, k0, k1)
    else:
        x, y = spiral.position(law, inside, length, k0, k1)
        theta = spiral.heading(law, inside, length, k0, k1)
    if speed is None:
        kappa = spiral.curvature(law, inside, length, k0, k1)
    beyond = s - inside  # tangent extrapolation past the ends (points beyond the chain)
    x = x + beyond * np.cos(theta)
    y = y + beyond * np.sin(theta)
    speed = np.ones_like(s) if speed is None else np.where(beyond == 0.0, speed, 1.0)
    return x, y, theta, kappa, speed


def _turn(kind: str, length: float, k0: float, k1: float, family: str, end) -> float:
    """The element's change of direction: in closed form, or a graph transition's heading at its ``end``."""
    if _is_graph(family, kind, k0, k1):
        return float(end[2][0])
    return 0.0 if kind == LINE else k0 * length if kind == ARC else 0.5 * (k0 + k1) * length


def arc_lengths(layout: Layout, x: np.ndarray) -> np.ndarray:
    """Each element's arc length (m): its length parameter, or a graph transition's arc length to its Δ."""
    lengths = np.array(layout.lengths(x), dtype=float)
    k0, k1 = element_curvatures(layout, x)
    for i, kind in enumerate(layout.kinds):
        if _is_graph(layout.family, kind, k0[i], k1[i]):
            _, arc = _forward_graph(layout.family, float(lengths[i]), float(k1[i] if k0[i] == 0.0 else -k0[i]))
            lengths[i] = float(arc(np.array([lengths[i]]))[0])
    return lengths


def arc_stations(layout: Layout, x: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Chain stations ``s`` (m, the model's) as arc lengths from the chain's start (m); the same for a chain
    without graph transitions, and beyond the chain's ends (extrapolated along its end tangents)."""
    s = np.asarray(s, dtype=float)
    lengths = layout.lengths(x)
    k0, k1 = element_curvatures(layout, x)
    if not any(_is_graph(layout.family, kind, k0[i], k1[i]) for i, kind in enumerate(layout.kinds)):
        return s.copy()
    starts = np.concatenate([[0.0], np.cumsum(lengths)])
    arcs = arc_lengths(layout, x)
    arc_starts = np.concatenate([[0.0], np.cumsum(arcs)])
    where = _locate(starts, s)
    out = np.empty(len(s))
    for i, sel in _groups(where):
        u = s[sel] - starts[i]
        if _is_graph(layout.family, layout.kinds[i], k0[i], k1[i]):
            delta = float(lengths[i])
            inside = np.clip(u, 0.0, delta)
            entry = k0[i] == 0.0
            _, arc = _forward_graph(layout.family, delta, float(k1[i] if entry else -k0[i]))
            local = arc(inside) if entry else arcs[i] - arc(delta - inside)
            u = local + (u - inside)
        out[sel] = arc_starts[i] + u
    return out


def graph_fault(layout: Layout, x: np.ndarray) -> str | None:
    """Why the chain is no valid chain of its graph family (a transition between two curvatures), or None."""
    if layout.family not in GRAPH_FAMILIES:
        return None
    k0, k1 = element_curvatures(layout, x)
    for i, kind in enumerate(layout.kinds):
        if kind == TRANSITION and k0[i] != 0.0 and k1[i] != 0.0:
            return (f"element {i} is a transition from R = {1 / k0[i]:.6g} m to R = {1 / k1[i]:.6g} m, but the "
                    f"{layout.family} runs between a straight and an arc")
    return None


def poses(layout: Layout, x: np.ndarray, base: np.ndarray, normal: np.ndarray, derivatives: bool = False):
    """Start pose of every element and the chain's end: ``(P (m+1, 2), theta (m+1,), starts (m+1,))``.

    With ``derivatives``, also ``dP (m+1, 2, p)`` and ``dtheta (m+1, p)`` with respect to the parameters.
    """
    m = layout.size
    lengths = layout.lengths(x)
    k0, k1 = element_curvatures(layout, x)
    p = np.empty((m + 1, 2))
    theta = np.empty(m + 1)
    p[0] = base + x[0] * normal
    theta[0] = x[1]
    count = layout.parameter_count
    if derivatives:
        dp = np.zeros((m + 1, 2, count))
        dth = np.zeros((m + 1, count))
        dp[0, :, 0] = normal
        dth[0, 1] = 1.0
    for i, kind in enumerate(layout.kinds):
        length = float(lengths[i])
        end = _local(kind, layout.family, np.array([length]), length, k0[i], k1[i])
        c, s = math.cos(theta[i]), math.sin(theta[i])
        local = np.array([end[0][0], end[1][0]])
        p[i + 1] = p[i] + (c * local[0] - s * local[1], s * local[0] + c * local[1])
        turn = _turn(kind, length, k0[i], k1[i], layout.family, end)
        theta[i + 1] = theta[i] + turn
        if derivatives:
            r = p[i + 1] - p[i]
            dp[i + 1] = dp[i] + np.outer((-r[1], r[0]), dth[i])
            dth[i + 1] = dth[i]
            for column, step, moved in _own(layout, i, length, k0[i], k1[i]):
                e = _local(kind, layout.family, np.array([moved[0]]), *moved)
                dl = (np.array([e[0][0], e[1][0]]) - local) / step
                dp[i + 1, :, column] += (c * dl[0] - s * dl[1], s * dl[0] + c * dl[1])
                dth[i + 1, column] += (_turn(kind, *moved, layout.family, e) - turn) / step
    starts = np.concatenate([[0.0], np.cumsum(lengths)])
    if derivatives:
        return p, theta, starts, dp, dth
    return p, theta, starts


def _own(layout: Layout, i: int, length: float, k0: float, k1: float):
    """The parameters of element ``i``'s own shape: ``(column, step, (length, k0, k1) moved)``."""
    kind = layout.kinds[i]
    step = _LENGTH_STEP * max(length, 1.0)
    out = [(2 + i, step, (length + step, k0, k1))]
    a, b = layout.start_level[i], layout.end_level[i]
    zero = zero_levels(layout)  # a graph family's levels held at 0 move nothing
    a, b = (-1 if a in zero else a), (-1 if b in zero else b)
    base = 2 + layout.size
    if kind == ARC:
        out.append((base + a, _LEVEL_STEP, (length, k0 + _LEVEL_STEP, k1 + _LEVEL_STEP)))
    elif kind == TRANSITION:
        if a >= 0:
            out.append((base + a, _LEVEL_STEP, (length, k0 + _LEVEL_STEP, k1 + (_LEVEL_STEP if b == a else 0.0))))
        if b >= 0 and b != a:
            out.append((base + b, _LEVEL_STEP, (length, k0, k1 + _LEVEL_STEP)))
    return out


def _locate(starts: np.ndarray, s: np.ndarray) -> np.ndarray:
    return np.clip(np.searchsorted(starts, s, side="right") - 1, 0, len(starts) - 2)


def _groups(where: np.ndarray):
    """``(element, indices)`` for each element that has points (one stable sort, not a mask per element)."""
    order = np.argsort(where, kind="stable")
    sorted_where = where[order]
    cuts = np.flatnonzero(np.diff(sorted_where)) + 1
    for part in np.split(order, cuts):
        if part.size:
            yield int(where[part[0]]), part


def evaluate(layout: Layout, x: np.ndarray, base: np.ndarray, normal: np.ndarray, s: np.ndarray, pose=None):
    """Points ``(n, 2)``, directions ``(n,)``, curvatures ``(n,)`` and element indices at chain stations ``s``."""
    return _evaluate(layout, x, base, normal, s, pose)[:4]


def _evaluate(layout: Layout, x: np.ndarray, base: np.ndarray, normal: np.ndarray, s: np.ndarray, pose=None):
    """:func:`evaluate`, and the speed |dP/ds| (n,) at ``s`` (1 but on a graph transition)."""
    p, theta, starts = pose if pose is not None else poses(layout, x, base, normal)
    lengths = layout.lengths(x)
    k0, k1 = element_curvatures(layout, x)
    s = np.asarray(s, dtype=float)
    where = _locate(starts, s)
    points = np.empty((len(s), 2))
    direction = np.empty(len(s))
    curvature = np.empty(len(s))
    speed = np.empty(len(s))
    for i, sel in _groups(where):
        lx, ly, lt, lk, lv = _local(layout.kinds[i], layout.family, s[sel] - starts[i], float(lengths[i]), k0[i],
                                    k1[i])
        c, sn = math.cos(theta[i]), math.sin(theta[i])
        points[sel, 0] = p[i, 0] + c * lx - sn * ly
        points[sel, 1] = p[i, 1] + sn * lx + c * ly
        direction[sel] = theta[i] + lt
        curvature[sel] = lk
        speed[sel] = lv
    return points, direction, curvature, where, speed


def project(layout: Layout, x: np.ndarray, base: np.ndarray, normal: np.ndarray, q: np.ndarray, s: np.ndarray,
            iterations: int = 4):
    """``(s, offset, points, direction, element)``: foot stations and signed offsets (+ left) of ``q`` from ``s``."""
    pose = poses(layout, x, base, normal)
    s = np.asarray(s, dtype=float).copy()
    for _ in range(iterations):
        points, direction, curvature, _, speed = _evaluate(layout, x, base, normal, s, pose)
        r = q - points
        t = np.column_stack([np.cos(direction), np.sin(direction)])
        along = np.einsum("ij,ij->i", r, t)
        across = r[:, 1] * t[:, 0] - r[:, 0] * t[:, 1]
        step = along / (speed * np.maximum(1.0 - curvature * across, 0.2))  # speed 1: the arc-length step
        s += step
        if not step.size or float(np.max(np.abs(step))) <= _FOOT_TOLERANCE:
            break  # converged (the least squares starts each call from the feet before: mostly one step)
    points, direction, curvature, where = evaluate(layout, x, base, normal, s, pose)
    r = q - points
    offset = r[:, 1] * np.cos(direction) - r[:, 0] * np.sin(direction)
    return s, offset, points, direction, where


def jacobian(layout: Layout, x: np.ndarray, base: np.ndarray, normal: np.ndarray, s: np.ndarray,
             points: np.ndarray, direction: np.ndarray, where: np.ndarray) -> np.ndarray:
    """∂offset/∂x (n, p) at fixed foot stations ``s`` (see the module's text)."""
    p, theta, starts, dp, dth = poses(layout, x, base, normal, derivatives=True)
    lengths = layout.lengths(x)
    k0, k1 = element_curvatures(layout, x)
    nx, ny = -np.sin(direction), np.cos(direction)
    tx, ty = np.cos(direction), np.sin(direction)
    a = dp[where]  # (n, 2, p)
    b = dth[where]  # (n, p)
    r = points - p[where]
    along = tx * r[:, 0] + ty * r[:, 1]
    out = -(nx[:, None] * a[:, 0] + ny[:, None] * a[:, 1]) - b * along[:, None]
    for i, sel in _groups(where):
        kind = layout.kinds[i]
        if kind == LINE:
            continue
        local_s = s[sel] - starts[i]
        length = float(lengths[i])
        lx, ly, _, _, _ = _local(kind, layout.family, local_s, length, k0[i], k1[i])
        c, sn = math.cos(theta[i]), math.sin(theta[i])
        for column, step, moved in _own(layout, i, length, k0[i], k1[i]):
            if kind == ARC and column == 2 + i:
                continue  # an arc's points at fixed local s do not move with its length (a line's neither)
            mx, my, _, _, _ = _local(kind, layout.family, local_s, *moved)
            dx, dy = (mx - lx) / step, (my - ly) / step
            gx, gy = c * dx - sn * dy, sn * dx + c * dy
            out[sel, column] -= nx[sel] * gx + ny[sel] * gy
    return out
