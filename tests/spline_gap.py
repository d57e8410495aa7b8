"""An independent measure of the largest vertical gap between two splines y(x), for the approximation tests.

scipy's :class:`~scipy.interpolate.BSpline` evaluates both curves densely on
every span of the union of their knots, and each local peak of the gap is
polished by :func:`scipy.optimize.minimize_scalar` (to 1e-12 in x by default).  Nothing
of easement is used, so it checks easement's exact (root-based) deviation.
"""

from __future__ import annotations

import numpy as np
import scipy.interpolate as si
import scipy.optimize as so


def max_gap(a: si.BSpline, b: si.BSpline, samples: int = 1001, xatol: float = 1e-12) -> float:
    """max over x of |a(x) − b(x)| (m), ``samples`` points per span, each local peak polished to ``xatol``."""
    breaks = np.unique(np.concatenate([a.t, b.t]))
    best = 0.0
    for lo, hi in zip(breaks[:-1], breaks[1:]):
        x = np.linspace(lo, hi, samples)
        g = np.abs(a(x) - b(x))
        best = max(best, float(g.max()))
        for i in np.flatnonzero((g[1:-1] >= g[:-2]) & (g[1:-1] >= g[2:])) + 1:
            res = so.minimize_scalar(lambda t: -abs(float(a(t) - b(t))), bounds=(x[i - 1], x[i + 1]),
                                     method="bounded", options={"xatol": xatol})
            best = max(best, -float(res.fun))
    return best


def curve_spline(curve) -> si.BSpline:
    """A :class:`~easement.curves.TransitionCurve`'s y(x) as a scipy spline in x (m)."""
    return si.BSpline(curve.delta * curve.knots, curve.ordinates, curve.degree)
