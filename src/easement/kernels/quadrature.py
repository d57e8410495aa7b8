r"""Gauss–Legendre quadrature, and the arc length of a parametric curve.

Used for the arc length :math:`l(t) = \int |\mathbf r'(t)|\, dt` of a
:class:`~easement.parametric.ParametricCurve` (a rational spline read from a
file): the integrand is smooth on each span, so Gauss–Legendre per span (split
into equal pieces until two successive estimates agree) reaches round-off level
quickly.  :func:`length_table` keeps the length at every piece end, so that
:func:`length_at` costs one Gauss–Legendre rule per point, O(1) whatever the
curve's length, in chunks of :data:`CHUNK_NODES` nodes (bounded memory).  The
graphs y(x) of easement's own transitions use :mod:`easement.kernels.arclength`.
"""

from __future__ import annotations

import warnings
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from ..errors import ConvergenceWarning

__all__ = ["gauss_legendre", "integrate", "LengthTable", "length_table", "length_at", "NODES", "CHUNK_NODES"]


@lru_cache(maxsize=64)
def gauss_legendre(count: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights of the ``count``-point Gauss–Legendre rule on [0, 1].

    The arrays are cached and read-only.

    >>> nodes, weights = gauss_legendre(3)
    >>> round(float(weights.sum()), 15), round(float(weights @ nodes**5), 15)
    (1.0, 0.166666666666667)
    """
    x, w = np.polynomial.legendre.leggauss(count)
    nodes, weights = 0.5 * (x + 1.0), 0.5 * w
    nodes.setflags(write=False)
    weights.setflags(write=False)
    return nodes, weights


def integrate(f, a, b, count: int = 20, pieces: int = 1) -> np.ndarray:
    """Integrate ``f`` over each interval ``[a_i, b_i]`` with a composite rule.

    Parameters
    ----------
    f : callable
        Vectorized: takes an array of abscissae, returns values of the same shape.
    a, b : arrays, shape ``(k,)``
        Interval ends (``b < a`` gives a negative integral).
    count : int
        Gauss–Legendre nodes per piece.
    pieces : int
        Equal pieces each interval is split into.
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    nodes, weights = gauss_legendre(count)
    frac = (np.arange(pieces)[:, None] + nodes[None, :]).reshape(-1) / pieces
    w = np.tile(weights, pieces) / pieces
    width = b - a
    x = a[..., None] + width[..., None] * frac
    return width * (f(x) * w).sum(axis=-1)


class LengthTable(NamedTuple):
    """The arc length of a piecewise-smooth curve, tabulated once (:func:`length_table`).

    Attributes
    ----------
    cumulative : ndarray, shape ``(S + 1,)``
        Length (m) from ``breaks[0]`` to each span end ``breaks[i]``.
    pieces : ndarray of int, shape ``(S,)``
        Equal Gauss–Legendre pieces each span needed (a power of 2).
    edges : ndarray, shape ``(P + 1,)``
        Parameters of the piece ends, increasing, from ``breaks[0]`` to
        ``breaks[-1]`` (P = ``pieces.sum()``).
    edge_lengths : ndarray, shape ``(P + 1,)``
        Length (m) from ``breaks[0]`` to each piece end, non-decreasing.
    """

    cumulative: np.ndarray
    pieces: np.ndarray
    edges: np.ndarray
    edge_lengths: np.ndarray


#: Gauss–Legendre nodes per piece of the arc-length rule.
NODES = 20
#: Quadrature nodes evaluated at once by the table and the station functions (bounded memory:
#: a few MB of scratch for the integrand, whatever the number of stations).
CHUNK_NODES = 1 << 15


def _piece_integrals(f, a, b, count: int, pieces: int) -> np.ndarray:
    """``(k, pieces)`` integrals of ``f`` over the equal pieces of each ``[a_i, b_i]``, in bounded chunks."""
    nodes, weights = gauss_legendre(count)
    out = np.empty((a.size, pieces))
    rows = max(1, CHUNK_NODES // (count * pieces))
    lefts = np.arange(pieces) / pieces
    for r0 in range(0, a.size, rows):
        r1 = min(r0 + rows, a.size)
        width = (b[r0:r1] - a[r0:r1]) / pieces
        x = (a[r0:r1, None, None] + (b[r0:r1] - a[r0:r1])[:, None, None] * lefts[None, :, None]
             + width[:, None, None] * nodes[None, None, :])
        out[r0:r1] = width[:, None] * (f(x) @ weights)
    return out


def length_table(speed, breaks, rtol: float = 1e-14, count: int = NODES, max_pieces: int = 4096) -> LengthTable:
    r"""Arc length of a piecewise-smooth curve, tabulated at the ends of Gauss–Legendre pieces.

    ``speed`` is the vectorized integrand (:math:`|r'|`, or :math:`\sqrt{1 + y'^2}` for a
    graph) and ``breaks`` the span ends, increasing.  Each span is split into
    1, 2, 4, … equal pieces, ``count`` nodes each, until two successive
    estimates of its length agree to ``rtol`` relative (at most ``max_pieces``
    pieces: the work is bounded, ``count · max_pieces`` evaluations per span
    at the last doubling); the finer estimate is kept.  Each span doubles on
    its own, so a hard span does not refine the easy ones.

    Returns a :class:`LengthTable` (read-only arrays), from which
    :func:`length_at` works piece by piece: one
    ``count``-node rule per station, whatever the length of the span.

    >>> table = length_table(lambda x: 2.0 * x, [0.0, 1.0, 3.0])   # ∫ 2x dx = x²
    >>> table.cumulative.tolist(), table.pieces.tolist()
    ([0.0, 1.0, 9.0], [2, 2])
    >>> table.edges.tolist(), table.edge_lengths.tolist()
    ([0.0, 0.5, 1.0, 2.0, 3.0], [0.0, 0.25, 1.0, 4.0, 9.0])
    """
    breaks = np.asarray(breaks, dtype=float)
    a, b = breaks[:-1], breaks[1:]
    spans = a.size
    pieces = np.ones(spans, dtype=np.int64)
    parts = {1: (np.arange(spans), _piece_integrals(speed, a, b, count, 1))}
    values = parts[1][1][:, 0].copy()
    active, level = np.arange(spans), 1
    while active.size and level < max_pieces:
        level *= 2
        cur = _piece_integrals(speed, a[active], b[active], count, level)
        total = cur.sum(axis=1)
        done = np.abs(total - values[active]) <= rtol * np.maximum(np.abs(total), 1e-300)
        values[active], pieces[active] = total, level
        parts[level] = (active, cur)
        active = active[~done]
    if active.size:
        warnings.warn(f"arc length: {active.size} span(s) still change by more than rtol = {rtol:g} at "
                      f"{max_pieces} pieces; the finer estimate is kept", ConvergenceWarning, stacklevel=2)
    # Keep each span's pieces at its final level.
    offsets = np.concatenate([[0], np.cumsum(pieces)])
    cumulative = np.concatenate([[0.0], np.cumsum(values)])
    edges = np.empty(offsets[-1] + 1)
    lengths = np.empty(offsets[-1] + 1)
    for level, (rows, integrals) in parts.items():
        keep = pieces[rows] == level
        rows, integrals = rows[keep], integrals[keep]
        where = offsets[rows][:, None] + np.arange(level)[None, :]
        edges[where] = a[rows][:, None] + (b[rows] - a[rows])[:, None] * (np.arange(level) / level)[None, :]
        within = np.concatenate([np.zeros((rows.size, 1)), np.cumsum(integrals[:, :-1], axis=1)], axis=1)
        lengths[where] = cumulative[rows][:, None] + within
    edges[-1], lengths[-1] = breaks[-1], cumulative[-1]
    lengths = np.maximum.accumulate(lengths)  # round-off must not make the table decrease
    for array in (cumulative, pieces, edges, lengths):
        array.setflags(write=False)
    return LengthTable(cumulative, pieces, edges, lengths)


def _chunks(size: int, count: int):
    step = max(1, CHUNK_NODES // count)
    for c0 in range(0, size, step):
        yield slice(c0, min(c0 + step, size))


def length_at(speed, breaks, table: LengthTable, t, count: int = NODES) -> np.ndarray:
    """Arc length from ``breaks[0]`` to each ``t`` (flat array inside the breaks).

    The tabulated length at the piece end before ``t`` plus one ``count``-node
    Gauss–Legendre rule over the rest of the piece (shorter than a piece, so
    as accurate as the table): O(count) work per ``t``, in bounded chunks.
    ``breaks`` are the span ends the table was made on.
    """
    t = np.asarray(t, dtype=float)
    edges, lengths = table.edges, table.edge_lengths
    out = np.empty(t.shape)
    for part in _chunks(t.size, count):
        tp = t[part]
        k = np.clip(np.searchsorted(edges, tp, side="right") - 1, 0, edges.size - 2)
        inside = lengths[k] + integrate(speed, edges[k], tp, count, 1)
        out[part] = np.where(tp >= edges[k + 1], lengths[k + 1], inside)  # the last end: the table's total
    return out
