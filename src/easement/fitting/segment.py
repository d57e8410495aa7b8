r"""Segmenting a curvature diagram into lines, arcs and transitions: dynamic programming with a penalty.

The diagram κ(s) of a route is piecewise linear: 0 on lines, 1/R on arcs, a
ramp on clothoids (and an S-shaped ramp on the other families, which a line
fits well enough to find it).  :func:`classify` finds the partition of the
grid into pieces that minimises

    Σ_pieces [ SSE of the piece's least-squares line a + b s ] / σ_κ² + β · (number of pieces)

by dynamic programming over every split point (the optimal partitioning
recursion F(j) = min_i F(i) + cost(i, j) + β, each cost in O(1) from prefix
sums), with pieces at least ``min_length`` m long.  σ_κ² is the curvature
estimate's variance and β = ``penalty`` · log(n_eff) with n_eff the number of
independent estimates (the grid length over the smoothing window): a
Bayesian-information-like price of a piece, which ``penalty`` (default
:data:`DEFAULT_PENALTY`) scales — larger gives fewer elements.

Each piece is then classified (:func:`classify`): a ramp whose change b·ℓ
exceeds both :data:`MIN_CHANGE` and 4 σ_κ is a transition; otherwise its mean
is an arc's curvature, or a line's when it is below 4 σ_κ/√(ℓ/W) and
:data:`LINE_CURVATURE`.  Neighbouring pieces of one kind and level are merged,
and so are neighbouring ramps whose slopes agree within
:data:`SLOPE_TOLERANCE`; two ramps of different slopes stay two transitions
meeting at a free curvature (the S of a reverse curve without an arc between
its transitions, through κ = 0, or a curve without an arc).
A transition's ends are where its ramp meets its neighbours' levels, which
undoes most of the smoothing's rounding.  Two pieces of constant curvature
that meet without a ramp meet directly (an arc without transitions).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Piece", "classify", "DEFAULT_PENALTY", "SLOPE_TOLERANCE", "MIN_CHANGE", "LINE_CURVATURE", "MAX_NODES"]

#: The default scale of the price of a piece.
DEFAULT_PENALTY = 4.0
#: A ramp must change the curvature by at least this (1/m) to be a transition.
MIN_CHANGE = 2e-5
#: A constant piece of smaller |κ| (1/m) may be a line (R > 50 km).
LINE_CURVATURE = 2e-5
#: Two neighbouring ramps whose slopes differ by less than this fraction are one transition.
SLOPE_TOLERANCE = 0.25
#: The diagram is averaged down to at most this many nodes before the O(n²) recursion.
MAX_NODES = 1500


@dataclass(frozen=True)
class Piece:
    """One piece of the diagram: ``kind`` (line, arc, transition), ``start``, ``end`` (m), levels (1/m)."""

    kind: str
    start: float
    end: float
    start_curvature: float
    end_curvature: float


def _reduce(s: np.ndarray, k: np.ndarray, nodes: int):
    if len(s) <= nodes:
        return s, k
    block = int(math.ceil(len(s) / nodes))
    count = len(s) // block
    return (s[:count * block].reshape(count, block).mean(axis=1), k[:count * block].reshape(count, block).mean(axis=1))


def _partition(s, k, sigma, window, penalty, min_length):
    n = len(s)
    ones = np.ones(n)
    c = [np.concatenate([[0.0], np.cumsum(v)]) for v in (ones, s, s * s, k, s * k, k * k)]
    n_eff = max(2.0, (s[-1] - s[0]) / max(window, 1e-9))
    beta = penalty * math.log(n_eff) * 1.0
    # The estimates are correlated over a window: scale the SSE to independent units.
    spacing = (s[-1] - s[0]) / max(n - 1, 1)
    per_window = max(window / max(spacing, 1e-12), 1.0)
    scale = 1.0 / (sigma * sigma * per_window)
    min_nodes = max(2, int(math.ceil((min_length or 0.0) / max(spacing, 1e-12))))
    best = np.full(n + 1, np.inf)
    best[0] = 0.0
    back = np.zeros(n + 1, dtype=np.intp)
    for j in range(min_nodes, n + 1):
        i = np.arange(0, j - min_nodes + 1)
        m = c[0][j] - c[0][i]
        sx = c[1][j] - c[1][i]
        sxx = c[2][j] - c[2][i]
        sy = c[3][j] - c[3][i]
        sxy = c[4][j] - c[4][i]
        syy = c[5][j] - c[5][i]
        var = sxx - sx * sx / m
        cov = sxy - sx * sy / m
        slope = np.where(var > 1e-300, cov / np.where(var > 1e-300, var, 1.0), 0.0)
        sse = np.maximum(syy - sy * sy / m - slope * cov, 0.0)
        total = best[i] + sse * scale + beta
        pick = int(np.argmin(total))
        best[j], back[j] = total[pick], i[pick]
    cuts = [n]
    while cuts[-1] > 0:
        cuts.append(int(back[cuts[-1]]))
    cuts = cuts[::-1]
    out = []
    for i, j in zip(cuts[:-1], cuts[1:]):
        ss, kk = s[i:j], k[i:j]
        if j - i >= 2 and np.ptp(ss) > 0:
            b, a = np.polyfit(ss, kk, 1)
        else:
            a, b = float(np.mean(kk)), 0.0
        out.append((i, j, float(a), float(b)))
    return out


def _same_slope(a, b) -> bool:
    """Whether two ramps are one: slopes of one sign within :data:`SLOPE_TOLERANCE` of each other."""
    sa = (a[4] - a[3]) / max(a[2] - a[1], 1e-9)
    sb = (b[4] - b[3]) / max(b[2] - b[1], 1e-9)
    return sa * sb > 0 and abs(sa - sb) <= SLOPE_TOLERANCE * max(abs(sa), abs(sb))


def classify(s: np.ndarray, k: np.ndarray, sigma: float, window: float, *, penalty: float = DEFAULT_PENALTY,
             min_length: float | None = None) -> list[Piece]:
    """The pieces (lines, arcs, transitions) of the diagram ``(s, k)``; see the module's text."""
    s, k = _reduce(np.asarray(s, float), np.asarray(k, float), MAX_NODES)
    sigma = max(float(sigma), 1e-7)
    if min_length is None:
        min_length = 0.5 * window
    raw = _partition(s, k, sigma, window, penalty, min_length)
    pieces = []
    for i, j, a, b in raw:
        start, end = float(s[i]), float(s[j - 1]) if j < len(s) else float(s[-1])
        if j < len(s):
            end = float(0.5 * (s[j - 1] + s[j]))
        if i > 0:
            start = float(0.5 * (s[i - 1] + s[i]))
        length = max(end - start, 1e-9)
        change = b * length
        if abs(change) > max(MIN_CHANGE, 4.0 * sigma):
            pieces.append(["transition", start, end, a + b * start, a + b * end])
        else:
            mean = float(np.mean(k[i:j]))
            if abs(mean) < max(LINE_CURVATURE, 4.0 * sigma / math.sqrt(max(length / window, 1.0))):
                pieces.append(["line", start, end, 0.0, 0.0])
            else:
                pieces.append(["arc", start, end, mean, mean])
    merged = []
    for piece in pieces:
        if merged and piece[0] == merged[-1][0] and piece[0] != "transition" and \
                abs(piece[3] - merged[-1][3]) < max(MIN_CHANGE, 4.0 * sigma):
            last = merged[-1]
            w0, w1 = last[2] - last[1], piece[2] - piece[1]
            level = (last[3] * w0 + piece[3] * w1) / (w0 + w1)
            merged[-1] = [last[0], last[1], piece[2], level, level]
        elif merged and piece[0] == "transition" == merged[-1][0] and _same_slope(piece, merged[-1]):
            last = merged[-1]
            merged[-1] = ["transition", last[1], piece[2], last[3], piece[4]]
        else:
            merged.append(list(piece))
    # A transition runs between its neighbours' levels: its ends are where its ramp meets them.
    for n, piece in enumerate(merged):
        if piece[0] != "transition":
            continue
        before = merged[n - 1] if n > 0 and merged[n - 1][0] != "transition" else None
        after = merged[n + 1] if n + 1 < len(merged) and merged[n + 1][0] != "transition" else None
        k0 = before[4] if before else piece[3]
        k1 = after[3] if after else piece[4]
        slope = (piece[4] - piece[3]) / max(piece[2] - piece[1], 1e-9)
        mid_s, mid_k = 0.5 * (piece[1] + piece[2]), 0.5 * (piece[3] + piece[4])
        if abs(slope) > 0 and (k1 - k0) * slope > 0:
            a = mid_s + (k0 - mid_k) / slope
            b = mid_s + (k1 - mid_k) / slope
            a = max(a, before[1] + 1e-3 if before else float(s[0]))
            b = min(b, after[2] - 1e-3 if after else float(s[-1]))
            if b - a > 1.0:
                piece[1], piece[2] = a, b
                if before:
                    before[2] = a
                if after:
                    after[1] = b
        piece[3], piece[4] = k0, k1
    return [Piece(p[0], p[1], p[2], p[3], p[4]) for p in merged if p[2] - p[1] > 1e-6]
