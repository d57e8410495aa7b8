r"""Differential geometry of a graph :math:`y(x)`: pure functions of derivative arrays.

All inputs are derivatives with respect to x (metres), as numpy arrays of one
shape; outputs have the same shape.

.. math::
   \theta = \arctan y', \qquad
   \kappa = \frac{y''}{(1 + y'^2)^{3/2}}, \qquad
   \frac{d\kappa}{dl} = \frac{y''' (1 + y'^2) - 3 y' y''^2}{(1 + y'^2)^{3}}, \qquad
   z = v^3 \frac{d\kappa}{dl}  \quad \text{(Eq. 16)}

The root-finding helpers locate sign changes of such functions on each
polynomial span to full double precision.
"""

from __future__ import annotations

import functools

import numpy as np

__all__ = [
    "curvature",
    "curvature_rate",
    "curvature_rate_numerator",
    "z",
    "unit_normal",
    "comb_tips",
    "sign_change_roots",
]


def _flat(func):
    """Evaluate on flat 1-d arrays and restore the shape.

    numpy's ``**`` on 0-d arrays and on arrays may round differently in the
    last bit; computing on 1-d arrays keeps scalar and array results identical.
    """

    @functools.wraps(func)
    def wrapper(*arrays, **kwargs):
        arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in arrays))
        shape = arrays[0].shape
        out = func(*(a.reshape(-1) for a in arrays), **kwargs)
        return out.reshape(shape + out.shape[1:])

    return wrapper


@_flat
def curvature(d1, d2):
    """Signed curvature κ in 1/m from y' and y''."""
    d1 = np.asarray(d1, dtype=float)
    return np.asarray(d2, dtype=float) / (1.0 + d1 * d1) ** 1.5


@_flat
def curvature_rate_numerator(d1, d2, d3):
    """:math:`y'''(1+y'^2) - 3 y' y''^2`: same sign and zeros as dκ/dl (a polynomial in x)."""
    d1 = np.asarray(d1, dtype=float)
    d2 = np.asarray(d2, dtype=float)
    return np.asarray(d3, dtype=float) * (1.0 + d1 * d1) - 3.0 * d1 * d2 * d2


@_flat
def curvature_rate(d1, d2, d3):
    """dκ/dl in 1/m² from y', y'', y''' (Eq. 16)."""
    d1 = np.asarray(d1, dtype=float)
    return curvature_rate_numerator(d1, d2, d3) / (1.0 + d1 * d1) ** 3


def z(d1, d2, d3, speed):
    """Lateral change of acceleration :math:`z = v^3\\, d\\kappa/dl` in m/s³ (Eq. 16).

    ``speed`` is v in m/s (constant along the curve).
    """
    return float(speed) ** 3 * curvature_rate(d1, d2, d3)


@_flat
def unit_normal(d1):
    """Left unit normal (−sin θ, cos θ), shape ``d1.shape + (2,)``: towards +y of the tangent."""
    d1 = np.asarray(d1, dtype=float)
    w = np.sqrt(1.0 + d1 * d1)
    return np.stack([-d1 / w, 1.0 / w], axis=-1)


def comb_tips(points, d1, kappa, scale):
    """Tips of the curvature comb: ``points − scale · κ · normal``.

    The teeth stand on the convex side, away from the centre of curvature, as
    CAD systems draw them; ``scale`` is in m² (metres of tooth per 1/m).
    """
    kappa = np.asarray(kappa, dtype=float)
    return np.asarray(points, dtype=float) - scale * kappa[..., None] * unit_normal(d1)


def sign_change_roots(f, a: float, b: float, hints=(), samples: int = 32, margin: float = 1e-7):
    """Points in (a, b) where the vectorized function ``f`` changes sign.

    ``f`` is sampled at ``samples`` evenly spaced interior points, at
    ``margin · (b − a)`` from each end, and at the ``hints`` (for example
    approximate polynomial roots, which separate close pairs of roots); each
    sign change is refined by bisection until the bracket cannot shrink in
    double precision.  The ends themselves are excluded: conditions imposed
    there make ``f`` vanish at the ends, and its sign there is rounding noise.
    Zeros without a sign change (double roots) are not returned.

    Returns
    -------
    roots : array, sorted
    before : array of ±1, the sign of ``f`` just before each root
    """
    edge = margin * (b - a)
    lo_end, hi_end = a + edge, b - edge
    hints = np.asarray([h for h in np.ravel(hints) if lo_end < h < hi_end], dtype=float)
    grid = np.unique(np.concatenate([np.linspace(lo_end, hi_end, samples + 1), hints]))
    values = np.asarray(f(grid), dtype=float)
    sign = np.sign(values)
    nz = np.flatnonzero(sign != 0)
    i, j = nz[:-1], nz[1:]
    change = sign[i] != sign[j]
    i, j = i[change], j[change]
    before = sign[i]
    # Exact zeros at the samples between a change: the root is the middle of those zeros.
    zeros = j > i + 1
    roots = np.where(zeros, 0.5 * (grid[np.minimum(i + 1, grid.size - 1)] + grid[np.maximum(j - 1, 0)]), 0.0)
    # Every other bracket refined at once by the Illinois method (false position that halves the
    # value kept twice, so both ends converge, superlinearly), until the bracket is a few ULPs wide
    # or f is exactly zero; then bisection to adjacent doubles.
    lo, hi = grid[i].copy(), grid[j].copy()
    flo, fhi = values[i].astype(float), values[j].astype(float)
    side = np.zeros(lo.size, dtype=int)  # which end moved last: -1 lo, +1 hi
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
        c = np.where(np.isfinite(c) & (c > a_) & (c < b_), c, mid)
        fc = np.asarray(f(c), dtype=float)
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
        fm = np.asarray(f(mid[k]), dtype=float)
        hit = fm == 0
        lo[k[hit]] = hi[k[hit]] = mid[k[hit]]
        left = ~hit & (np.sign(fm) == np.sign(flo[k]))
        lo[k[left]] = mid[k[left]]
        right = ~hit & ~left
        hi[k[right]] = mid[k[right]]
    roots = np.where(zeros, roots, 0.5 * (lo + hi))
    return roots.astype(float), before.astype(float)
