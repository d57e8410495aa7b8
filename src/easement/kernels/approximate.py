r"""Lower-degree spline approximation of a scalar spline, with its maximum deviation found exactly.

A nonparametric transition :math:`y(t)` of degree :math:`p` on :math:`t \in [0, 1]`
(full clamped knots, coefficients at the Greville abscissae, so that
:math:`x = \Delta t`) is approximated by a spline :math:`s(t)` of a lower
degree :math:`q` on the same domain.  Both are graphs over the same x, so
their difference is the **vertical** gap

.. math:: e(t) = y(t) - s(t),

a piecewise polynomial of degree :math:`\max(p, q)` on the union of the two
knot sets.  Its maximum :math:`\max |e|` is found exactly (to rounding) by
:func:`max_difference`: on every span of the union, at the span's ends and at
the real roots of :math:`e'` inside it.  The Euclidean distance from a point of
one graph to the other graph is at most the vertical one, so
:math:`\max|e|` bounds the Hausdorff distance between the two curves.

:func:`least_squares` fits :math:`s` on a given knot vector: the minimiser of
:math:`\int_0^1 (y - s)^2\,dt` among the splines of degree :math:`q` on those
knots whose derivatives of orders :math:`0 … r` equal those of :math:`y` at
both ends (:math:`r = \min(2, q - 1)`: position; tangent from degree 2;
curvature too from degree 3 — for a graph :math:`y(x)` the curvature
:math:`y''/(1 + y'^2)^{3/2}` follows from :math:`y'` and :math:`y''`).  Simple
interior knots keep :math:`s` :math:`C^{q-1}` (a cubic is :math:`C^2`).  The
end coefficients follow from the end derivatives (a triangular system); the
free ones solve the normal equations, a banded symmetric positive definite
system (the Gram matrix of the B-splines, assembled with Gauss–Legendre rules
exact for the integrands), by a banded Cholesky factorisation after diagonal
scaling.  :func:`approximate` refines the knots of :math:`s` where
:math:`|e|` exceeds the tolerance until it holds everywhere, or until a cap
on the spans or the rounds is reached.

The least-squares spline projector is bounded in the maximum norm
independently of the knots (Shadrin, *Acta Math.* 187, 2001; here a few end
coefficients are fixed as well, which changes the fit near the ends only),
so the error of the fit follows the best approximation error,
:math:`O(h^{q+1})` on spans of width :math:`h`; that is why a span of error
:math:`E` is split into :math:`\lceil (2E/\text{tol})^{1/(q+1)} \rceil`
equal parts (2 to 8).  Nothing here relies on that rate for correctness:
the deviation of every fit is measured, never predicted.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from . import bspline
from .quadrature import gauss_legendre

__all__ = ["end_orders", "end_derivatives", "least_squares", "max_difference", "approximate", "MAX_ROUNDS"]

#: Refinement rounds of :func:`approximate` before it gives up (each round splits every span that fails).
MAX_ROUNDS = 64
# The spans fitted in all rounds together stay below this many times ``max_spans``: bounded work.
_WORK = 4

# A polynomial coefficient of e' below this share of the largest one counts as zero for root finding.
_NEGLIGIBLE = 1e-13


def end_orders(degree: int) -> int:
    """The highest derivative order r matched at both ends by a fit of ``degree``: ``min(2, degree - 1)``.

    >>> [end_orders(q) for q in (1, 2, 3, 5)]
    [0, 1, 2, 2]
    """
    return min(2, int(degree) - 1)


def end_derivatives(knots, degree: int, coef, orders: int) -> tuple[np.ndarray, np.ndarray]:
    """Derivatives :math:`d^k y/dt^k`, k = 0 … ``orders``, at the first and the last knot.

    A clamped spline takes its first coefficient at the first knot and its
    last at the last one; so does each derivative spline
    (:func:`easement.kernels.bspline.derivative`).

    >>> left, right = end_derivatives(bspline.clamped(2), 2, [0.0, 0.5, 2.0], 2)
    >>> left.tolist(), right.tolist()
    ([0.0, 1.0, 2.0], [2.0, 3.0, 2.0])
    """
    u, p, c = np.asarray(knots, dtype=float), int(degree), np.asarray(coef, dtype=float)
    left, right = [c[0]], [c[-1]]
    for _ in range(orders):
        u, p, c = bspline.derivative(u, p, c)
        left.append(c[0])
        right.append(c[-1])
    return np.array(left), np.array(right)


def _end_maps(knots: np.ndarray, degree: int, orders: int) -> tuple[np.ndarray, np.ndarray]:
    """Matrices ``(orders + 1, orders + 1)``: end coefficients → end derivatives of orders 0 … r."""
    count = knots.size - degree - 1
    r = orders
    unit_left = np.zeros((count, r + 1))
    unit_left[np.arange(r + 1), np.arange(r + 1)] = 1.0
    unit_right = np.zeros((count, r + 1))
    unit_right[count - 1 - r + np.arange(r + 1), np.arange(r + 1)] = 1.0
    return end_derivatives(knots, degree, unit_left, r)[0], end_derivatives(knots, degree, unit_right, r)[1]


def _lower(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Forward substitution for a lower triangular system."""
    out = np.zeros(rhs.size)
    for k in range(rhs.size):
        out[k] = (rhs[k] - matrix[k, :k] @ out[:k]) / matrix[k, k]
    return out


def _band_matvec(band: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``A @ x`` for symmetric ``A`` stored as ``band[i, d] = A[i, i + d]``."""
    out = band[:, 0] * x
    for d in range(1, band.shape[1]):
        out[:-d] += band[:-d, d] * x[d:]
        out[d:] += band[:-d, d] * x[:-d]
    return out


def _solve_band(band: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve ``A x = rhs`` for symmetric positive definite banded ``A`` (``band[i, d] = A[i, i + d]``).

    Diagonal scaling, then the banded Cholesky factorisation :math:`A = R^T R`
    (Golub & Van Loan, *Matrix Computations*, Alg. 4.3.5) and two triangular
    solves; :math:`O(n w^2)` for half-bandwidth w.
    """
    n, w1 = band.shape
    w = w1 - 1
    if not np.all(band[:, 0] > 0.0):
        raise FloatingPointError("the normal equations are not positive definite")
    scale = 1.0 / np.sqrt(band[:, 0])
    padded = np.concatenate([scale, np.zeros(w)])
    a = (band * scale[:, None] * np.lib.stride_tricks.sliding_window_view(padded, w1)[:n]).tolist()
    b = (rhs * scale).tolist()
    r = [[0.0] * w1 for _ in range(n)]
    for i in range(n):
        diag = a[i][0]
        for k in range(max(0, i - w), i):
            diag -= r[k][i - k] ** 2
        if not diag > 0.0:
            raise FloatingPointError("the normal equations are not positive definite")
        rii = math.sqrt(diag)
        r[i][0] = rii
        for d in range(1, min(w, n - 1 - i) + 1):
            j = i + d
            value = a[i][d]
            for k in range(max(0, j - w), i):
                value -= r[k][i - k] * r[k][j - k]
            r[i][d] = value / rii
    z = [0.0] * n
    for i in range(n):  # R^T z = b
        value = b[i]
        for k in range(max(0, i - w), i):
            value -= r[k][i - k] * z[k]
        z[i] = value / r[i][0]
    x = [0.0] * n
    for i in range(n - 1, -1, -1):  # R x = z
        value = z[i]
        for d in range(1, min(w, n - 1 - i) + 1):
            value -= r[i][d] * x[i + d]
        x[i] = value / r[i][0]
    return np.array(x) * scale


def _union_breaks(*knot_vectors) -> np.ndarray:
    return np.unique(np.concatenate([np.asarray(u, dtype=float) for u in knot_vectors]))


def least_squares(knots, degree: int, coef, fit_knots, fit_degree: int) -> np.ndarray:
    r"""Coefficients of the least-squares fit of degree ``fit_degree`` on ``fit_knots``, ends matched.

    Minimises :math:`\int (y - s)^2\,dt` over the splines ``s`` of
    ``fit_degree`` on the full clamped ``fit_knots`` (same first and last knot
    as ``knots``) whose derivatives of orders 0 … :func:`end_orders` equal
    those of ``y`` at both ends.

    Parameters
    ----------
    knots : array, shape ``(N + p + 2,)``
        Full clamped knots of ``y``.
    degree : int
        p, the degree of ``y``.
    coef : array, shape ``(N + 1,)``
        Coefficients of ``y``.
    fit_knots : array, shape ``(M + q + 2,)``
        Full clamped knots of ``s``; ``M + 1 >= 2 (r + 1)`` coefficients.
    fit_degree : int
        q.

    Returns
    -------
    array, shape ``(M + 1,)``
    """
    u, p, c = np.asarray(knots, dtype=float), int(degree), np.asarray(coef, dtype=float)
    v, q = np.asarray(fit_knots, dtype=float), int(fit_degree)
    count = v.size - q - 1
    r = end_orders(q)
    if count < 2 * (r + 1):
        raise ValueError(f"a fit of degree {q} matching {r + 1} derivatives at each end needs at least "
                         f"{2 * (r + 1)} coefficients, got {count}")
    map_left, map_right = _end_maps(v, q, r)
    want_left, want_right = end_derivatives(u, p, c, r)
    fixed = np.zeros(count)
    fixed[: r + 1] = _lower(map_left, want_left)  # c_0 = y(0) exactly
    fixed[count - 1 - r:] = _lower(map_right[:, ::-1], want_right)[::-1]  # c_N = y(1) exactly
    free = count - 2 * (r + 1)
    if free == 0:
        return fixed

    # Normal equations on the union of both knot sets: Gauss-Legendre exact for degree p + q.
    breaks = _union_breaks(u, v)
    lo, width = breaks[:-1], np.diff(breaks)
    nodes, weights = gauss_legendre((p + q) // 2 + 1)
    t = (lo[:, None] + width[:, None] * nodes).reshape(-1)
    w = (width[:, None] * weights).reshape(-1)
    span = bspline.find_span(v, q, t)
    basis = bspline._basis_nonzero(v, q, span, t)  # (m, q + 1): N_{span - q + a}(t)
    values = bspline.evaluate(u, p, c, t)
    band = np.zeros((count, q + 1))
    rhs = np.zeros(count)
    for a in range(q + 1):
        row = span - q + a
        np.add.at(rhs, row, w * basis[:, a] * values)
        for b in range(a, q + 1):
            np.add.at(band, (row, np.full(row.size, b - a)), w * basis[:, a] * basis[:, b])
    rhs = rhs - _band_matvec(band, fixed)
    inner = slice(r + 1, count - 1 - r)
    sub = band[inner].copy()
    for d in range(1, q + 1):  # couplings beyond the last free coefficient belong to the fixed ones
        sub[max(0, free - d):, d] = 0.0
    out = fixed.copy()
    out[inner] = _solve_band(sub, rhs[inner])
    return out


@lru_cache(maxsize=16)
def _chebyshev_fit(degree: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Chebyshev nodes on [-1, 1]; the matrices from values there to monomial and to Chebyshev coefficients."""
    k = np.arange(degree + 1)
    nodes = np.cos(np.pi * (k + 0.5) / (degree + 1))
    to_power = np.linalg.inv(np.vander(nodes, degree + 1, increasing=True))
    to_chebyshev = np.linalg.inv(np.polynomial.chebyshev.chebvander(nodes, degree))
    for array in (nodes, to_power, to_chebyshev):
        array.setflags(write=False)
    return nodes, to_power, to_chebyshev


def _real_roots_in(coef: np.ndarray) -> np.ndarray:
    """Per row of monomial coefficients (increasing powers): the real parts of its roots, clipped to [-1, 1].

    Returns an array ``(rows, degree)``, padded with -1 (a span end, which is a
    candidate anyway).  Rows are grouped by their degree once negligible
    leading coefficients are dropped; each group's companion matrices go to
    one batched eigenvalue call.  Real parts of complex roots are kept too: a
    candidate point more never hides a maximum, and a double root computed as
    a complex pair is not lost.
    """
    rows, top = coef.shape[0], coef.shape[1] - 1
    out = np.full((rows, top), -1.0)
    size = np.abs(coef).max(axis=1)
    significant = np.abs(coef) > _NEGLIGIBLE * size[:, None]
    degree = np.where(significant.any(axis=1), top - np.argmax(significant[:, ::-1], axis=1), 0)
    for d in range(1, top + 1):
        pick = np.flatnonzero(degree == d)
        if pick.size == 0:
            continue
        c = coef[pick, : d + 1]
        companion = np.zeros((pick.size, d, d))
        if d > 1:
            companion[:, np.arange(1, d), np.arange(d - 1)] = 1.0
        companion[:, :, -1] = -c[:, :d] / c[:, d:]
        out[pick, :d] = np.clip(np.linalg.eigvals(companion).real, -1.0, 1.0)
    return out


def max_difference(knots, degree: int, coef, other_knots, other_degree: int, other_coef, floor: float = 0.0):
    r"""The maximum of :math:`|a(t) - b(t)|` over the domain of two scalar splines, found exactly.

    On each span of the union of both knot sets :math:`e = a - b` is one
    polynomial of degree :math:`P = \max(p_a, p_b)`, known from its values at
    the :math:`P + 1` Chebyshev nodes of the span (centred variable
    :math:`v \in [-1, 1]`).  Its maximum is taken over the span's ends and the
    real roots of :math:`e'` (companion-matrix eigenvalues of its monomial
    form), with :math:`|e|` evaluated there by de Boor's algorithm on both
    splines.  The roots are sought only on spans whose bound
    :math:`\sum_k |c_k| \ge \max|e|` (:math:`c_k` its Chebyshev coefficients,
    :math:`|T_k| \le 1`) exceeds ``floor`` or the largest value sampled
    anywhere: no other span can exceed ``floor``, nor hold the maximum.

    Parameters
    ----------
    knots, degree, coef : the spline a (full clamped knots)
    other_knots, other_degree, other_coef : the spline b, on the same domain
    floor : float
        Spans that cannot exceed it nor hold the overall maximum are not
        resolved (see ``peak``); 0 resolves every span.

    Returns
    -------
    breaks : array, shape ``(S + 1,)``
        The union of the distinct knots.
    peak : array, shape ``(S,)``
        :math:`\max|e|` on each span, in the units of the coefficients: exact
        on every span whose maximum may exceed ``floor``, or the overall
        maximum; on the others the largest value sampled, a lower bound of a
        maximum that exceeds neither.  ``peak.max()`` is always the exact
        overall maximum.
    where : array, shape ``(S,)``
        A parameter t in each span at which ``peak`` is reached.
    """
    u, p, c = np.asarray(knots, dtype=float), int(degree), np.asarray(coef, dtype=float)
    v, q, d = np.asarray(other_knots, dtype=float), int(other_degree), np.asarray(other_coef, dtype=float)
    breaks = _union_breaks(u, v)
    lo, hi = breaks[:-1], breaks[1:]
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    big = max(p, q)

    def gap(t):
        return bspline.evaluate(u, p, c, t) - bspline.evaluate(v, q, d, t)

    nodes, to_power, to_chebyshev = _chebyshev_fit(big)
    inner = mid[:, None] + half[:, None] * nodes
    t = np.concatenate([lo[:, None], hi[:, None], inner], axis=1)
    sampled = gap(t.reshape(-1)).reshape(t.shape)
    size, signed = np.abs(sampled), sampled[:, 2:]
    bound = np.abs(signed @ to_chebyshev.T).sum(axis=1)
    open_ = np.flatnonzero(bound > min(floor, float(size.max())))
    if open_.size and big > 1:
        slope = (signed[open_] @ to_power.T)[:, 1:] * np.arange(1, big + 1)
        roots = _real_roots_in(slope)
        at = np.clip(mid[open_, None] + half[open_, None] * roots, lo[open_, None], hi[open_, None])
        found = np.abs(gap(at.reshape(-1))).reshape(at.shape)
        t = np.concatenate([t, np.repeat(lo[:, None], roots.shape[1], axis=1)], axis=1)
        size = np.concatenate([size, np.zeros((size.shape[0], roots.shape[1]))], axis=1)
        t[open_, -roots.shape[1]:] = at
        size[open_, -roots.shape[1]:] = found
    best = np.argmax(size, axis=1)
    rows = np.arange(mid.size)
    return breaks, size[rows, best], t[rows, best]


def approximate(knots, degree: int, coef, fit_degree: int, tolerance: float, max_spans: int):
    """A spline of ``fit_degree`` within ``tolerance`` of the spline ``y`` everywhere, ends matched.

    Starts from the distinct knots of ``y`` (split evenly until there are
    enough coefficients for the end conditions), fits by
    :func:`least_squares`, finds the deviation by :func:`max_difference`, and
    splits every span whose deviation exceeds ``tolerance`` into
    :math:`\\lceil (2E/\\text{tol})^{1/(q+1)} \\rceil` equal parts (2 to 8),
    until the deviation holds everywhere.  A round that does not halve the
    deviation also splits the spans beyond half the tolerance (a few spans
    just above it, whose neighbours are close, would otherwise take a round
    each).  The work is bounded: at most ``max_spans`` spans, at most
    :data:`MAX_ROUNDS` rounds, and at most 4 ``max_spans`` spans fitted in
    all rounds together.

    Parameters
    ----------
    knots, degree, coef : the spline y (full clamped knots, ``degree > fit_degree``)
    fit_degree : int
        q >= 1.
    tolerance : float
        Largest deviation allowed, in the units of ``coef``, > 0.
    max_spans : int
        Most knot spans of the result.

    Returns
    -------
    fit_knots : array
        Full clamped knots of the result (simple interior knots).
    fit_coef : array
    deviation : float
        :math:`\\max|y - s|`, in the units of ``coef``.
    where : float
        A parameter at which it is reached.
    converged : bool
        False if a bound on the work (spans, rounds, spans fitted in all
        rounds) or the resolution of the parameter was reached first; the other values are
        then those of the last fit.
    """
    u, p, c = np.asarray(knots, dtype=float), int(degree), np.asarray(coef, dtype=float)
    q = int(fit_degree)
    lo, hi = float(u[0]), float(u[-1])
    r = end_orders(q)
    interior = np.unique(u[p + 1 : -(p + 1)])
    need = max(1, 2 * (r + 1) - q)  # spans for 2 (r + 1) coefficients
    while interior.size + 1 < need:
        edges = np.concatenate([[lo], interior, [hi]])
        widest = int(np.argmax(np.diff(edges)))
        interior = np.sort(np.append(interior, 0.5 * (edges[widest] + edges[widest + 1])))
    smallest = 64 * np.spacing(max(abs(lo), abs(hi), 1.0))
    fit_knots = fit = None
    deviation, where = math.inf, lo
    work = 0
    for _ in range(MAX_ROUNDS):
        fit_knots = np.concatenate([np.full(q + 1, lo), interior, np.full(q + 1, hi)])
        work += interior.size + 1
        fit = least_squares(u, p, c, fit_knots, q)
        previous = deviation
        _, peak, at = max_difference(u, p, c, fit_knots, q, fit, floor=0.5 * tolerance)
        worst = int(np.argmax(peak))
        deviation, where = float(peak[worst]), float(at[worst])
        if deviation <= tolerance:
            return fit_knots, fit, deviation, where, True
        # Deviation per span of the fit: each union span lies in one span of the fit.
        edges = np.concatenate([[lo], interior, [hi]])
        union = _union_breaks(u, fit_knots)
        owner = np.searchsorted(edges, 0.5 * (union[:-1] + union[1:]), side="right") - 1
        per_span = np.zeros(edges.size - 1)
        np.maximum.at(per_span, owner, peak)
        # Split the spans beyond the tolerance; when the last round did not halve the deviation (a few
        # spans left just above it, their neighbours close), those beyond half of it too.
        stalled = deviation > 0.5 * previous
        bad = np.flatnonzero(per_span > (0.5 if stalled else 1.0) * tolerance)
        parts = np.clip(np.ceil((2.0 * per_span[bad] / tolerance) ** (1.0 / (q + 1))), 2, 8).astype(int)
        spans = edges.size - 1 + int((parts - 1).sum())
        if spans > max_spans or work + spans > _WORK * max_spans:
            break
        new = [edges[k] + (edges[k + 1] - edges[k]) * np.arange(1, m) / m for k, m in zip(bad, parts)]
        candidate = np.unique(np.concatenate([interior, *new]))
        if np.min(np.diff(np.concatenate([[lo], candidate, [hi]]))) < smallest:
            break
        interior = candidate
    return fit_knots, fit, deviation, where, False
