r"""Arc length of polynomial graphs, and its inverse, for many curves at once.

The one arc-length algorithm of easement: a :class:`~easement.curves.TransitionCurve`
(one row) and an :class:`~easement.engine.CurveBatch` (many) both tabulate it
with :func:`table` and answer length, station and station → x from that table.

Each span is cut into ``K`` equal panels, ``K`` = 4, 8, … doubled (span by
span) until the ``nodes``-point and the ``2·nodes``-point Gauss–Legendre rules
agree to ``rtol`` times the span's length (the differences summed over its panels); the table keeps, at every panel edge, x, the arc
length s (by the finer rule) and ds/dx = √(1 + y'²).  Then

* the length of a curve is the table's last s;
* the station of an abscissa is the s of the panel edge before it plus one
  ``nodes``-point rule over the rest of the panel (:func:`stations`);
* the abscissa of a station starts from cubic Hermite interpolation of x(s) on
  its panel (dx/ds = 1/f at both edges) and is refined by Newton's method
  :math:`x \leftarrow x - (s(x) - s^*)/\sqrt{1 + y'^2}`, bracketed by the panel
  (a step leaving the bracket is a bisection), to ``xtol`` metres
  (:func:`invert`).

The slope y' comes from the centred monomial coefficients of each span
(:mod:`easement.kernels.fast`), evaluated by Horner's rule; sums over quadrature
nodes are numpy sums along the last axis, whose order does not depend on how
many points are asked, so a scalar and an array give the same bits.  A table
that reaches ``max_panels`` or an inversion that reaches ``max_iter`` without
meeting its tolerance says so with a :class:`~easement.errors.ConvergenceWarning`.
"""

from __future__ import annotations

import warnings
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from ..errors import ConvergenceWarning
from . import fast

__all__ = ["Table", "table", "panel_integrals", "stations", "invert", "NODES", "RTOL", "MAX_PANELS", "MAX_ITER",
           "XTOL"]

#: Gauss–Legendre nodes of the rule from a panel edge (the table checks it against twice as many).
NODES = 8
#: Relative agreement of the two rules on every panel at which a table stops refining.
RTOL = 1e-14
#: Panels per span at most: beyond, the table keeps the finest and warns.
MAX_PANELS = 16384
#: Newton steps per station at most: beyond, the inversion keeps its best and warns.
MAX_ITER = 100
#: Quadrature nodes evaluated at once (a few MB of scratch, whatever the panels).
CHUNK_NODES = 1 << 18
#: Default accuracy (m) of an abscissa found from a station, for one curve and for a batch.
XTOL = 1e-11


class Table(NamedTuple):
    """Arc-length table of ``C`` curves: panel edges in x (m) and in s (m), per curve.

    Attributes
    ----------
    x, s, f : ndarray, shape (C, E)
        Panel edges (m), arc length there (m) and ds/dx = √(1 + y'²); E = S·K + 1.
    panels : ndarray of int, shape (S,)
        Panels of each span (the same for every curve of the table).
    offsets : ndarray of int, shape (S + 1,)
        Index of each span's first panel edge: span s has edges ``offsets[s] … offsets[s + 1]``.
    slope : ndarray, shape (C, S, p)
        Centred monomial coefficients of y' per span.
    mids, inv : ndarray, shape (C, S)
        Span midpoints (m) and 2 / width (1/m).
    bound : ndarray, shape (C, S)
        An upper bound of |y''| on each span (Newton's error bound).
    """

    x: np.ndarray
    s: np.ndarray
    f: np.ndarray
    panels: np.ndarray
    offsets: np.ndarray
    slope: np.ndarray
    mids: np.ndarray
    inv: np.ndarray
    bound: np.ndarray

    @property
    def lengths(self) -> np.ndarray:
        """The arc length of each curve (m), ``(C,)``."""
        return self.s[:, -1]


@lru_cache(maxsize=256)
def _panel_rule(panels: int, nodes: int, degree: int):
    """Powers ``(degree + 1, panels * nodes)`` of the nodes (span-local v) and the weights of the
    ``nodes``-point Gauss–Legendre rule on ``panels`` equal panels of [−1, 1] (cached, read-only)."""
    g, w = fast.gauss_legendre_centred(nodes)
    v = (-1.0 + (2.0 * np.arange(panels)[:, None] + 1.0 + g[None, :]) / panels).reshape(-1)
    powers = fast.powers_into(v, np.empty((degree + 1, v.size)))
    weights = np.tile(w, panels) / panels
    powers.setflags(write=False)
    weights.setflags(write=False)
    return powers, weights


def panel_integrals(slope: np.ndarray, half: np.ndarray, panels: int, nodes: int) -> np.ndarray:
    r""":math:`\int \sqrt{1 + y'^2}\,dx` over each of ``panels`` equal panels of each span.

    ``slope`` ``(n, S, p)`` holds the centred coefficients of y' per span,
    ``half`` ``(n, S)`` the half-widths (m).  Returns ``(n, S, panels)`` metres.
    """
    n, s_count, p = slope.shape
    powers, w = _panel_rule(panels, nodes, p - 1)
    rows = slope.reshape(n * s_count, p)
    out = np.empty((n * s_count, panels))
    step = max(1, CHUNK_NODES // (panels * nodes))  # bounded scratch, however many panels
    for r0 in range(0, rows.shape[0], step):
        d1 = rows[r0 : r0 + step] @ powers
        np.multiply(d1, d1, out=d1)
        d1 += 1.0
        np.sqrt(d1, out=d1)
        d1 *= w
        out[r0 : r0 + step] = d1.reshape(-1, panels, nodes).sum(axis=-1)
    return out.reshape(n, s_count, panels) * half[:, :, None]


def table(slope: np.ndarray, second: np.ndarray, breaks: np.ndarray, nodes: int = NODES, rtol: float = RTOL,
          max_panels: int = MAX_PANELS) -> Table:
    """The arc-length table of curves given by the centred coefficients of y' and y'' per span.

    Each span doubles its panels on its own (a hard span does not refine the
    easy ones), the same count for every curve of the call.

    Parameters
    ----------
    slope : ndarray, shape (C, S, p)
        Centred monomial coefficients of y' on each span (in v ∈ [−1, 1]).
    second : ndarray, shape (C, S, q)
        The same for y'' (for Newton's error bound).
    breaks : ndarray, shape (C, S + 1)
        Span ends in metres.
    """
    widths = breaks[:, 1:] - breaks[:, :-1]
    half = 0.5 * widths
    mids = 0.5 * (breaks[:, :-1] + breaks[:, 1:])
    inv = 2.0 / widths
    cb, s_count, p = slope.shape
    per_span = [None] * s_count
    panels = np.full(s_count, 4, dtype=np.intp)
    active = np.arange(s_count)
    while active.size:
        k = int(panels[active[0]])
        low = panel_integrals(slope[:, active], half[:, active], k, nodes)
        high = panel_integrals(slope[:, active], half[:, active], k, 2 * nodes)
        # The two rules agree to rtol of the span's length, summed over its panels (a panel where |y'|
        # is huge on either side of a zero holds a kink of the integrand: it is held to the span's scale).
        gap = np.abs(low - high).sum(axis=2) / np.maximum(high.sum(axis=2), 1e-300)  # (C, spans)
        done = np.all(gap <= rtol, axis=0)
        if k >= max_panels and not done.all():
            worst = float(np.max(gap))
            warnings.warn(f"arc length: {k} panels per span still differ by {worst:.2g} relative (tolerance "
                          f"{rtol:g}); the finer rule is kept", ConvergenceWarning, stacklevel=3)
            done[:] = True
        for j in np.flatnonzero(done):
            per_span[active[j]] = high[:, j]
        active = active[~done]
        panels[active] *= 2
    offsets = np.concatenate([[0], np.cumsum(panels)])
    x_parts, f_parts = [], []
    for s in range(s_count):
        edges_v = -1.0 + 2.0 * np.arange(panels[s] + 1) / panels[s]
        x = mids[:, s, None] + half[:, s, None] * edges_v[None, :]
        x[:, 0], x[:, -1] = breaks[:, s], breaks[:, s + 1]
        d1 = slope[:, s] @ fast.powers_into(edges_v, np.empty((p, edges_v.size)))
        x_parts.append(x[:, :-1])
        f_parts.append(np.sqrt(1.0 + d1 * d1)[:, :-1])
        if s == s_count - 1:
            x_parts.append(x[:, -1:])
            f_parts.append(np.sqrt(1.0 + d1 * d1)[:, -1:])
    s_edges = np.concatenate([np.zeros((cb, 1)), np.cumsum(np.concatenate(per_span, axis=1), axis=1)], axis=1)
    bound = np.abs(second).sum(axis=-1)
    for a in (offsets, panels):
        a.setflags(write=False)
    return Table(np.concatenate(x_parts, axis=1), s_edges, np.concatenate(f_parts, axis=1), panels, offsets,
                 slope, mids, inv, bound)


def _slope_at(tab: Table, row, span, xs) -> np.ndarray:
    """y' at abscissae ``xs`` ``(M, …)`` of curve rows ``row`` and spans ``span`` ``(M,)`` (Horner)."""
    extra = (1,) * (xs.ndim - 1)
    if tab.slope.shape[0] == 1 and tab.slope.shape[1] == 1:  # one curve of one span: no gathers
        coef = tab.slope[0, 0].reshape((-1, 1) + extra)
        v = (xs - tab.mids[0, 0]) * tab.inv[0, 0]
    else:
        coef = np.moveaxis(tab.slope[row, span], -1, 0).reshape((tab.slope.shape[-1], -1) + extra)
        v = (xs - tab.mids[row, span].reshape((-1,) + extra)) * tab.inv[row, span].reshape((-1,) + extra)
    return fast.horner_rows(coef, v, np.empty(v.shape))


def _arc_from_edge(tab: Table, row, span, a, x, nodes: int) -> np.ndarray:
    r""":math:`\int_a^x \sqrt{1 + y'^2}` for each point (``nodes``-point Gauss–Legendre on [a, x])."""
    g, w = fast.gauss_legendre_centred(nodes)
    half = 0.5 * (x - a)
    xs = (a + half)[:, None] + half[:, None] * g[None, :]
    d1 = _slope_at(tab, row, span, xs)
    np.multiply(d1, d1, out=d1)
    d1 += 1.0
    np.sqrt(d1, out=d1)
    d1 *= w
    return half * d1.sum(axis=-1)


def _locate(row, values, edges) -> np.ndarray:
    """Panel index k (``edges[row, k] <= value < edges[row, k + 1]``) of each value, per row (exact)."""
    count = edges.shape[1] - 1
    if edges.shape[0] == 1:
        k = np.searchsorted(edges[0], values, side="right") - 1
        return np.clip(k, 0, count - 1)
    lo = np.zeros(values.size, dtype=np.intp)
    hi = np.full(values.size, count, dtype=np.intp)
    while np.any(hi - lo > 1):  # bisection over each row's edges: log2(E) vectorised steps
        mid = (lo + hi) // 2
        right = edges[row, mid] <= values
        lo = np.where(right, mid, lo)
        hi = np.where(right, hi, mid)
    return np.minimum(lo, count - 1)


def _span_of(tab: Table, k: np.ndarray) -> np.ndarray:
    return np.searchsorted(tab.offsets, k, side="right") - 1


def stations(tab: Table, row, x, nodes: int = NODES) -> np.ndarray:
    """Arc length (m) from the start of curve ``row[j]`` to abscissa ``x[j]`` (m), flat arrays.

    On a panel edge, the table's own value (so the station of Δ is the length).
    """
    k = _locate(row, x, tab.x)
    inside = tab.s[row, k] + _arc_from_edge(tab, row, _span_of(tab, k), tab.x[row, k], x, nodes)
    return np.where(x >= tab.x[row, k + 1], tab.s[row, k + 1], inside)


def invert(tab: Table, row, targets, xtol: float, nodes: int = NODES, max_iter: int = MAX_ITER) -> np.ndarray:
    """Abscissae (m) at arc length ``targets`` (m) of curve ``row[j]``: Hermite start, bracketed Newton, to ``xtol`` m.

    Stops when the step is below ``xtol`` and Newton's error bound
    :math:`2 \\max|y''|\\, d^2` for a step of size d is too.  A result within
    ``xtol`` of a span end (a knot, or 0 or Δ) is that end exactly.
    """
    targets = np.minimum(targets, tab.s[row, -1])
    k = _locate(row, targets, tab.s)
    span = _span_of(tab, k)
    edge = tab.x[row, k]
    lo, hi = edge.copy(), tab.x[row, k + 1].copy()
    s_lo, s_hi = tab.s[row, k], tab.s[row, k + 1]
    f_lo, f_hi = tab.f[row, k], tab.f[row, k + 1]
    # Cubic Hermite interpolation of the inverse x(s) on the panel: dx/ds = 1/f at both edges.
    h = s_hi - s_lo
    tau = np.divide(targets - s_lo, h, out=np.zeros_like(h), where=h > 0)
    t2, t3 = tau * tau, tau * tau * tau
    x = ((2 * t3 - 3 * t2 + 1) * lo + (t3 - 2 * t2 + tau) * h / f_lo
         + (-2 * t3 + 3 * t2) * hi + (t3 - t2) * h / f_hi)
    x = np.clip(x, lo, hi)
    bound = tab.bound[row, span]
    active = np.arange(targets.size)
    for _ in range(max_iter):
        if active.size == 0:
            break
        xa, ra, sa = x[active], row[active], span[active]
        g = s_lo[active] + _arc_from_edge(tab, ra, sa, edge[active], xa, nodes) - targets[active]
        d1 = _slope_at(tab, ra, sa, xa)
        step = g / np.sqrt(1.0 + d1 * d1)
        below = g < 0
        lo[active] = np.where(below, xa, lo[active])
        hi[active] = np.where(below, hi[active], xa)
        new = xa - step
        outside = (new < lo[active]) | (new > hi[active])
        new = np.where(outside, 0.5 * (lo[active] + hi[active]), new)
        x[active] = new
        # Newton's error after a step of size d is at most (max|f'| / 2 min f)(d + e)² <= 2 max|y''| d².
        done = ((np.abs(step) <= xtol) & (2.0 * bound[active] * step * step <= xtol) & ~outside) | \
               (hi[active] - lo[active] <= xtol)
        active = active[~done]
    # A station within xtol of a span end (a knot) is that end, exactly: the side of a knot where a
    # quantity jumps must not be left to rounding.
    for edge_index in (tab.offsets[span], tab.offsets[span + 1]):
        knot = tab.x[row, edge_index]
        x = np.where(np.abs(x - knot) <= xtol, knot, x)
    if active.size:
        warnings.warn(f"station -> x: {active.size} stations not within xtol = {xtol:g} m after {max_iter} "
                      "Newton steps; the best estimates are kept", ConvergenceWarning, stacklevel=3)
    return x
