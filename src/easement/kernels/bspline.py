r"""B-spline kernels: knot vectors, Greville abscissae, de Boor evaluation.

Two knot notations are in use and both are supported:

* the **paper's** (Farin 2002, Eq. 11): end knots of multiplicity ``n`` (the
  degree), ``{0 = t_0 = … = t_{n-1}, …, t_{K-n+1} = … = t_K = 1}``;
* the **full** clamped vector of most software (de Boor, The NURBS Book,
  DXF, STEP, IGES): end knots of multiplicity ``n + 1``.

The full vector is the paper's with one more 0 in front and one more 1 at the
back.  Every kernel here takes the *full* vector.  A spline of degree ``p``
with full knots ``u`` (length ``N + p + 2``) has ``N + 1`` coefficients,
degree axis first as in :mod:`easement.kernels.bernstein`.
"""

from __future__ import annotations

import numpy as np

from ..errors import KnotError

__all__ = [
    "full_from_paper",
    "paper_from_full",
    "clamped",
    "validate",
    "greville",
    "find_span",
    "basis_matrix",
    "evaluate",
    "derivative",
    "insert_knot",
    "to_bezier",
]


def full_from_paper(knots) -> np.ndarray:
    """Full clamped knot vector from the paper's notation (one more end knot each side).

    >>> full_from_paper([0, 0, 0, 0.5, 1, 1, 1]).tolist()
    [0.0, 0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0, 1.0]
    """
    t = np.asarray(knots, dtype=float)
    return np.concatenate([t[:1], t, t[-1:]])


def paper_from_full(knots) -> np.ndarray:
    """The paper's knot notation from a full clamped vector (drop one end knot each side).

    >>> paper_from_full([0, 0, 0, 0, 1, 1, 1, 1]).tolist()
    [0.0, 0.0, 0.0, 1.0, 1.0, 1.0]
    """
    return np.asarray(knots, dtype=float)[1:-1].copy()


def clamped(degree: int, interior=()) -> np.ndarray:
    """Full clamped knot vector on [0, 1] with the given interior knots.

    >>> clamped(2, [0.5]).tolist()
    [0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0]
    """
    inner = np.asarray(interior, dtype=float).reshape(-1)
    return np.concatenate([np.zeros(degree + 1), inner, np.ones(degree + 1)])


def validate(knots, degree: int) -> np.ndarray:
    """Check that ``knots`` is a valid full clamped knot vector of ``degree``.

    Returns the knots as a float array.  Raises :class:`~easement.errors.KnotError`
    with a message that says what is wrong and what would be valid.
    """
    if isinstance(degree, bool) or not isinstance(degree, (int, np.integer)) or degree < 1:
        raise KnotError(f"degree must be an integer >= 1, got {degree!r}")
    u = np.asarray(knots, dtype=float)
    if u.ndim != 1:
        raise KnotError(f"knots must be a flat sequence, got shape {u.shape}")
    if not np.all(np.isfinite(u)):
        raise KnotError(f"knots must be finite numbers (no NaN or inf), got {u.tolist()}")
    need = 2 * (degree + 1)
    if u.size < need:
        raise KnotError(
            f"a clamped knot vector of degree {degree} needs at least {need} knots, "
            f"got {u.size}"
        )
    if np.any(np.diff(u) < 0):
        raise KnotError(f"knots must be in non-decreasing order, got {u.tolist()}")
    p = degree
    if not (np.all(u[: p + 1] == u[0]) and np.all(u[-(p + 1) :] == u[-1])):
        raise KnotError(
            f"a clamped knot vector of degree {p} repeats its first and last knot "
            f"{p + 1} times, got {u.tolist()}"
        )
    if not u[0] < u[-1]:
        raise KnotError(f"knot domain is empty: first knot {u[0]} equals last knot {u[-1]}")
    inner = u[p + 1 : -(p + 1)]
    if inner.size and (inner[0] <= u[0] or inner[-1] >= u[-1]):
        raise KnotError(
            f"interior knots must lie strictly inside ({u[0]}, {u[-1]}), got {inner.tolist()}"
        )
    values, counts = np.unique(inner, return_counts=True)
    if np.any(counts > p):
        bad = values[counts > p]
        raise KnotError(
            f"interior knot {bad[0]} repeats {counts[counts > p][0]} times; at most {p} "
            f"(the degree) keeps the spline continuous"
        )
    return u


def greville(knots, degree: int) -> np.ndarray:
    r"""Greville abscissae :math:`\xi_k = (u_{k+1} + … + u_{k+p}) / p` (Eq. 12).

    In the paper's notation this is :math:`(t_k + … + t_{k+n-1})/n`.  Placing the
    de Boor points over these abscissae makes the spline nonparametric,
    :math:`x(t) = \Delta t`, by the linear precision of B-splines.

    >>> bool(np.allclose(greville(clamped(3, [1/3, 2/3]), 3), [0, 1/9, 1/3, 2/3, 8/9, 1]))
    True
    """
    u = np.asarray(knots, dtype=float)
    p = degree
    count = u.size - p - 1
    window = np.lib.stride_tricks.sliding_window_view(u[1:-1], p)
    return window[:count].mean(axis=1)


def find_span(knots, degree: int, t) -> np.ndarray:
    """Index ``i`` of the knot span ``[u_i, u_{i+1})`` that holds each ``t``.

    The last knot belongs to the last non-empty span, so ``t = 1`` is valid.
    Values outside the domain are clamped to the first or last span.
    """
    u = np.asarray(knots, dtype=float)
    t = np.asarray(t, dtype=float)
    last = u.size - degree - 2
    i = np.searchsorted(u, t, side="right") - 1
    return np.clip(i, degree, last)


def _basis_nonzero(u: np.ndarray, p: int, span: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The ``p + 1`` non-zero basis values at each ``t`` (The NURBS Book, A2.2), vectorized."""
    m = t.size
    out = np.zeros((m, p + 1))
    out[:, 0] = 1.0
    left = np.zeros((m, p + 1))
    right = np.zeros((m, p + 1))
    for j in range(1, p + 1):
        left[:, j] = t - u[span + 1 - j]
        right[:, j] = u[span + j] - t
        saved = np.zeros(m)
        for r in range(j):
            denom = right[:, r + 1] + left[:, j - r]
            temp = np.divide(out[:, r], denom, out=np.zeros(m), where=denom != 0)
            out[:, r] = saved + right[:, r + 1] * temp
            saved = left[:, j - r] * temp
        out[:, j] = saved
    return out


def basis_matrix(knots, degree: int, t) -> np.ndarray:
    """All B-spline basis values :math:`N_{i,p}(t)` as an ``(m, N + 1)`` array."""
    u = np.asarray(knots, dtype=float)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    span = find_span(u, degree, t)
    vals = _basis_nonzero(u, degree, span, t)
    out = np.zeros((t.size, u.size - degree - 1))
    cols = span[:, None] - degree + np.arange(degree + 1)
    np.put_along_axis(out, cols, vals, axis=1)
    return out


def evaluate(knots, degree: int, coef, t) -> np.ndarray:
    """Evaluate a spline by de Boor's algorithm (The NURBS Book, A3.1 / §3.2).

    Parameters
    ----------
    knots : array, shape ``(N + p + 2,)``, full clamped vector
    degree : int
    coef : array, shape ``(N + 1,)`` or ``(N + 1, d)``
    t : float or array, shape ``(m,)``

    Returns
    -------
    array, shape ``t.shape`` or ``t.shape + (d,)``
    """
    u = np.asarray(knots, dtype=float)
    c = np.asarray(coef, dtype=float)
    t = np.asarray(t, dtype=float)
    flat = t.reshape(-1)
    p = degree
    span = find_span(u, p, flat)
    idx = span[:, None] - p + np.arange(p + 1)
    d = c[idx]  # (m, p + 1, ...)
    extra = (1,) * (c.ndim - 1)
    for r in range(1, p + 1):
        for j in range(p, r - 1, -1):
            i = span - p + j
            lo = u[i]
            hi = u[i + 1 + p - r]
            denom = hi - lo
            alpha = np.divide(flat - lo, denom, out=np.zeros_like(flat), where=denom != 0)
            alpha = alpha.reshape(alpha.shape + extra)
            d[:, j] = (1.0 - alpha) * d[:, j - 1] + alpha * d[:, j]
    return d[:, p].reshape(t.shape + c.shape[1:])


def derivative(knots, degree: int, coef) -> tuple[np.ndarray, int, np.ndarray]:
    r"""The derivative spline: knots, degree ``p - 1`` and coefficients.

    .. math:: q_i = p \, \frac{c_{i+1} - c_i}{u_{i+p+1} - u_{i+1}}

    (The NURBS Book, Eq. 3.4).  The derivative of a degree-0 spline is zero.
    """
    u = np.asarray(knots, dtype=float)
    c = np.asarray(coef, dtype=float)
    p = degree
    if p == 0:
        return u, 0, np.zeros_like(c)
    denom = (u[p + 1 : -1] - u[1 : -(p + 1)]).reshape((-1,) + (1,) * (c.ndim - 1))
    diff = np.diff(c, axis=0)
    q = np.divide(p * diff, denom, out=np.zeros_like(diff), where=denom != 0)
    return u[1:-1].copy(), p - 1, q


def insert_knot(knots, degree: int, coef, value: float, times: int = 1):
    """Insert ``value`` into the knot vector ``times`` times (Boehm's algorithm).

    Returns the new ``(knots, coef)``; the spline is unchanged.
    """
    u = np.asarray(knots, dtype=float)
    c = np.asarray(coef, dtype=float)
    p = degree
    for _ in range(times):
        k = int(find_span(u, p, value))
        new = np.empty((c.shape[0] + 1,) + c.shape[1:])
        new[: k - p + 1] = c[: k - p + 1]
        new[k + 1 :] = c[k:]
        for i in range(k - p + 1, k + 1):
            a = (value - u[i]) / (u[i + p] - u[i])
            new[i] = a * c[i] + (1.0 - a) * c[i - 1]
        u = np.insert(u, k + 1, value)
        c = new
    return u, c


def to_bezier(knots, degree: int, coef) -> tuple[np.ndarray, np.ndarray]:
    """Split a spline into its Bézier segments (The NURBS Book, A5.6, DecomposeCurve).

    One pass over the knots: each interior knot is raised to multiplicity
    ``p`` by knot insertion confined to the segment it closes, so the work is
    :math:`O(S p^2)` for S segments (inserting them one by one into the whole
    spline would be :math:`O(S^2)`).

    Returns
    -------
    breaks : array, shape ``(S + 1,)``
        The distinct knots, from the first to the last.
    segments : array, shape ``(S, p + 1)`` or ``(S, p + 1, d)``
        Bézier coefficients of each polynomial piece over its own local [0, 1].
    """
    u = np.asarray(knots, dtype=float)
    c = np.asarray(coef, dtype=float)
    p = degree
    m = u.size - 1
    inner = np.unique(u[p + 1 : -(p + 1)])
    breaks = np.concatenate([u[:1], inner, u[-1:]])
    segments = np.empty((breaks.size - 1, p + 1) + c.shape[1:])
    segments[0] = c[: p + 1]
    a, b, nb = p, p + 1, 0
    while b < m:
        i = b
        while b < m and u[b + 1] == u[b]:
            b += 1
        mult = b - i + 1
        if mult < p:
            numer = u[b] - u[a]
            alphas = [numer / (u[a + j] - u[a]) for j in range(mult + 1, p + 1)]  # alphas[j - mult - 1]
            r = p - mult
            for j in range(1, r + 1):
                save, first = r - j, mult + j
                for k in range(p, first - 1, -1):
                    alpha = alphas[k - first]
                    segments[nb, k] = alpha * segments[nb, k] + (1.0 - alpha) * segments[nb, k - 1]
                if b < m:
                    segments[nb + 1, save] = segments[nb, p]
        nb += 1
        if b < m:
            segments[nb, p - mult :] = c[b - mult : b + 1]
            a, b = b, b + 1
    return breaks, segments
