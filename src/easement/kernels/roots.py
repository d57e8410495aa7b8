r"""Sign changes of vectorised functions on many intervals at once, to adjacent doubles.

The one root finder of easement: the shape analysis of curves
(:mod:`easement.piecewise`), the alignment's checks and the vertical profile's
searches call it, directly or through
:func:`easement.analysis.sign_change_roots` (one interval).
"""

from __future__ import annotations

import numpy as np

__all__ = ["sign_change_roots"]


def sign_change_roots(f, a, b, hints=(), hint_ids=None, samples=32, margin: float = 1e-7):
    """Where ``f`` changes sign inside each interval ``(a[k], b[k])``, for many intervals at once.

    ``f(ids, x)`` evaluates interval ``ids[j]``'s function at ``x[j]``.  Each
    interval is sampled at ``samples`` evenly spaced points (an int, or an array
    of one count per interval: searches of different resolutions in one call), at ``margin · (b − a)``
    from its ends, and at its ``hints`` (``hint_ids`` names each hint's interval;
    approximate polynomial roots, which separate close pairs of roots).  Every
    sign change is refined by the Illinois method (false position that halves the
    value kept twice, so both ends converge; where a step would land on an end,
    as it does next to an accurate hint, it goes 4 ULPs inside instead, once,
    then halves) until its bracket is a few ULPs wide, then by bisection to
    adjacent doubles.  The ends are excluded:
    conditions imposed there make ``f`` vanish, and its sign there is rounding
    noise; zeros without a sign change (double roots) are not returned.

    Returns
    -------
    roots : ndarray
        Sorted within each interval, intervals in order.
    before : ndarray of ±1
        The sign of ``f`` just before each root.
    ids : ndarray of int
        The interval of each root.
    """
    a = np.atleast_1d(np.asarray(a, dtype=float))
    b = np.atleast_1d(np.asarray(b, dtype=float))
    count = a.size
    edge = margin * (b - a)
    lo_end, hi_end = a + edge, b - edge
    hints = np.asarray(hints, dtype=float).reshape(-1)
    hint_ids = np.zeros(hints.size, dtype=int) if hint_ids is None else np.asarray(hint_ids, dtype=int).reshape(-1)
    inside = (hints > lo_end[hint_ids]) & (hints < hi_end[hint_ids])
    # Midway between two hints of one interval, too: a hint is a root, where f's sign is rounding noise,
    # so two close roots are only told apart by a sample between them.
    hints, hint_ids = hints[inside], hint_ids[inside]
    by = np.lexsort((hints, hint_ids))
    hints, hint_ids = hints[by], hint_ids[by]
    pair = hint_ids[1:] == hint_ids[:-1]
    hints = np.concatenate([hints, 0.5 * (hints[1:] + hints[:-1])[pair]])
    hint_ids = np.concatenate([hint_ids, hint_ids[1:][pair]])
    inside = np.ones(hints.size, dtype=bool)
    grids, grid_ids = [], []
    counts = np.broadcast_to(np.asarray(samples, dtype=int), (count,))
    for n in np.unique(counts):  # one grid per sample count: each interval's points as if it were alone
        which = np.flatnonzero(counts == n)
        grids.append(np.linspace(lo_end[which], hi_end[which], n + 1, axis=-1).reshape(-1))
        grid_ids.append(np.repeat(which, n + 1))
    xs = np.concatenate(grids + [hints[inside]])
    ids = np.concatenate(grid_ids + [hint_ids[inside]])
    order = np.lexsort((xs, ids))
    xs, ids = xs[order], ids[order]
    keep = np.ones(xs.size, dtype=bool)
    keep[1:] = (xs[1:] != xs[:-1]) | (ids[1:] != ids[:-1])
    xs, ids = xs[keep], ids[keep]
    values = np.asarray(f(ids, xs), dtype=float)
    sign = np.sign(values)
    nz = np.flatnonzero(sign != 0)
    i, j = nz[:-1], nz[1:]
    change = (sign[i] != sign[j]) & (ids[i] == ids[j])
    i, j = i[change], j[change]
    before, where = sign[i], ids[i]
    # Exact zeros at the samples between a change: the root is the middle of those zeros.
    zeros = j > i + 1
    roots = np.where(zeros, 0.5 * (xs[np.minimum(i + 1, xs.size - 1)] + xs[np.maximum(j - 1, 0)]), 0.0)
    lo, hi = xs[i].copy(), xs[j].copy()
    flo, fhi = values[i].astype(float), values[j].astype(float)
    side = np.zeros(lo.size, dtype=int)  # which end moved last: -1 lo, +1 hi
    nudged = np.zeros(lo.size, dtype=bool)  # the last step was a few ULPs from an end (see below)
    active = ~zeros
    for _ in range(200):
        active &= (hi - lo) > 4.0 * np.spacing(np.maximum(np.abs(lo), np.abs(hi)))
        if not np.any(active):
            break
        k = np.flatnonzero(active)
        a_, b_, fa, fb = lo[k], hi[k], flo[k], fhi[k]
        with np.errstate(divide="ignore", invalid="ignore"):
            c = (a_ * fb - b_ * fa) / (fb - fa)
        mid = 0.5 * (a_ + b_)
        # False position lands on an end whose value is rounding-small next to the other's (an end at an accurate
        # hint): the root is a few ULPs inside, so step that far in, not to the middle (bisection from a bracket as
        # wide as the sampling's would take some 40 halvings); after such a step that did not bracket, bisect.
        inside = np.isfinite(c) & (c > a_) & (c < b_)
        step = 4.0 * np.spacing(np.maximum(np.abs(a_), np.abs(b_)))
        nudge = ~inside & ~nudged[k] & (b_ - a_ > 2.0 * step)
        c = np.where(inside, c, np.where(nudge, np.where(np.abs(fa) <= np.abs(fb), a_ + step, b_ - step), mid))
        nudged[k] = nudge
        fc = np.asarray(f(where[k], c), dtype=float)
        hit = fc == 0
        lo[k[hit]] = hi[k[hit]] = c[hit]
        active[k[hit]] = False
        same_as_lo = ~hit & (np.sign(fc) == np.sign(fa))
        # c replaces lo: if lo moved last time too, halve the kept value at hi (Illinois).
        kk = k[same_as_lo]
        fhi[kk] = np.where(side[kk] == -1, 0.5 * fhi[kk], fhi[kk])
        lo[kk], flo[kk], side[kk] = c[same_as_lo], fc[same_as_lo], -1
        other = ~hit & ~same_as_lo
        kk = k[other]
        flo[kk] = np.where(side[kk] == 1, 0.5 * flo[kk], flo[kk])
        hi[kk], fhi[kk], side[kk] = c[other], fc[other], 1
    # Then bisection down to adjacent doubles (a few steps), as the root of a jump (a sign change
    # at a knot) lies at the bracket's end.
    active = ~zeros & (lo < hi)
    while True:
        mid = 0.5 * (lo + hi)
        active &= (mid > lo) & (mid < hi)
        if not np.any(active):
            break
        k = np.flatnonzero(active)
        fm = np.asarray(f(where[k], mid[k]), dtype=float)
        hit = fm == 0
        lo[k[hit]] = hi[k[hit]] = mid[k[hit]]
        left = ~hit & (np.sign(fm) == np.sign(flo[k]))
        lo[k[left]] = mid[k[left]]
        right = ~hit & ~left
        hi[k[right]] = mid[k[right]]
    roots = np.where(zeros, roots, 0.5 * (lo + hi))
    return roots.astype(float), before.astype(float), where
