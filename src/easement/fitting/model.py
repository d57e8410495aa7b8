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
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..kernels import spiral

__all__ = ["Layout", "evaluate", "project", "jacobian", "poses", "element_curvatures", "LINE", "ARC", "TRANSITION",
           "FIT_FAMILIES"]

LINE, ARC, TRANSITION = "line", "arc", "transition"
#: The families a fit can use: every curvature law of :mod:`easement.kernels.spiral`.
FIT_FAMILIES = spiral.FAMILY_NAMES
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


def element_curvatures(layout: Layout, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(k0, k1)``: each element's start and end curvature, 1/m."""
    levels = np.concatenate([layout.levels(x), [0.0]])  # index -1 is 0
    return levels[np.asarray(layout.start_level)], levels[np.asarray(layout.end_level)]


def _local(kind: str, family: str, s: np.ndarray, length: float, k0: float, k1: float):
    """x, y, θ, κ at local arc lengths ``s`` of one element in its start frame (extrapolated beyond its ends)."""
    s = np.asarray(s, dtype=float)
    if kind == LINE:
        zero = np.zeros_like(s)
        return s, zero, zero, zero
    if kind == ARC:
        k = k0
        x = s * np.sinc(k * s / math.pi)
        y = s * np.sin(0.5 * k * s) * np.sinc(k * s / (2.0 * math.pi))
        return x, y, k * s, np.full_like(s, k)
    inside = np.clip(s, 0.0, length)
    if k0 == k1:
        x, y = inside.copy(), np.zeros_like(inside)  # a degenerate transition: the law of a straight
        theta = k0 * inside
        if k0:
            x, y, _, _ = _local(ARC, family, inside, length, k0, k0)
    else:
        x, y = spiral.position(family, inside, length, k0, k1)
        theta = spiral.heading(family, inside, length, k0, k1)
    kappa = spiral.curvature(family, inside, length, k0, k1)
    beyond = s - inside  # tangent extrapolation past the ends (points beyond the chain)
    x = x + beyond * np.cos(theta)
    y = y + beyond * np.sin(theta)
    return x, y, theta, kappa


def _turn(kind: str, length: float, k0: float, k1: float) -> float:
    return 0.0 if kind == LINE else k0 * length if kind == ARC else 0.5 * (k0 + k1) * length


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
        theta[i + 1] = theta[i] + _turn(kind, length, k0[i], k1[i])
        if derivatives:
            r = p[i + 1] - p[i]
            dp[i + 1] = dp[i] + np.outer((-r[1], r[0]), dth[i])
            dth[i + 1] = dth[i]
            for column, step, moved in _own(layout, i, length, k0[i], k1[i]):
                e = _local(kind, layout.family, np.array([moved[0]]), *moved)
                dl = (np.array([e[0][0], e[1][0]]) - local) / step
                dp[i + 1, :, column] += (c * dl[0] - s * dl[1], s * dl[0] + c * dl[1])
                dth[i + 1, column] += (_turn(kind, *moved) - _turn(kind, length, k0[i], k1[i])) / step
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
    p, theta, starts = pose if pose is not None else poses(layout, x, base, normal)
    lengths = layout.lengths(x)
    k0, k1 = element_curvatures(layout, x)
    s = np.asarray(s, dtype=float)
    where = _locate(starts, s)
    points = np.empty((len(s), 2))
    direction = np.empty(len(s))
    curvature = np.empty(len(s))
    for i, sel in _groups(where):
        lx, ly, lt, lk = _local(layout.kinds[i], layout.family, s[sel] - starts[i], float(lengths[i]), k0[i], k1[i])
        c, sn = math.cos(theta[i]), math.sin(theta[i])
        points[sel, 0] = p[i, 0] + c * lx - sn * ly
        points[sel, 1] = p[i, 1] + sn * lx + c * ly
        direction[sel] = theta[i] + lt
        curvature[sel] = lk
    return points, direction, curvature, where


def project(layout: Layout, x: np.ndarray, base: np.ndarray, normal: np.ndarray, q: np.ndarray, s: np.ndarray,
            iterations: int = 4):
    """``(s, offset, points, direction, element)``: foot stations and signed offsets (+ left) of ``q`` from ``s``."""
    pose = poses(layout, x, base, normal)
    s = np.asarray(s, dtype=float).copy()
    for _ in range(iterations):
        points, direction, curvature, _ = evaluate(layout, x, base, normal, s, pose)
        r = q - points
        t = np.column_stack([np.cos(direction), np.sin(direction)])
        along = np.einsum("ij,ij->i", r, t)
        across = r[:, 1] * t[:, 0] - r[:, 0] * t[:, 1]
        step = along / np.maximum(1.0 - curvature * across, 0.2)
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
        lx, ly, _, _ = _local(kind, layout.family, local_s, length, k0[i], k1[i])
        c, sn = math.cos(theta[i]), math.sin(theta[i])
        for column, step, moved in _own(layout, i, length, k0[i], k1[i]):
            if kind == ARC and column == 2 + i:
                continue  # an arc's points at fixed local s do not move with its length (a line's neither)
            mx, my, _, _ = _local(kind, layout.family, local_s, *moved)
            dx, dy = (mx - lx) / step, (my - ly) / step
            gx, gy = c * dx - sn * dy, sn * dx + c * dy
            out[sel, column] -= nx[sel] * gx + ny[sel] * gy
    return out
