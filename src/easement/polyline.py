r"""Polyline approximation of a transition curve within a chord tolerance.

Exporters that cannot carry the exact curve (LandXML's ``IrregularLine``, a
DXF ``LWPOLYLINE``) write a polyline whose vertices lie on the curve and whose
chord error — the largest distance between the curve and the polyline — is at
most a tolerance the user gives.  The bound used is verified, not estimated:
see :func:`chord_error_bound`.
"""

from __future__ import annotations

import math

import numpy as np

from .curves import TransitionCurve
from .errors import EasementError
from .validate import positive

__all__ = ["polyline_abscissae", "chord_error_bound", "MAX_VERTICES"]

#: Largest number of polyline vertices (a guard against a mistyped tolerance).
MAX_VERTICES = 1_000_000


def _second_derivative_bound(curve: TransitionCurve, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Upper bounds of |y''| on intervals [a, b] inside one span each (finite Taylor series at the midpoint)."""
    m = 0.5 * (a + b)
    r = 0.5 * (b - a)
    peak = np.zeros_like(m)
    for j in range(curve.degree - 1):
        peak = peak + np.abs(curve.derivative(m, 2 + j)) * r**j / math.factorial(j)
    return peak


def chord_error_bound(curve: TransitionCurve, a, b) -> np.ndarray:
    r"""A verified upper bound of the chord error of ``curve`` on the intervals ``[a, b]`` (m).

    For a chord from :math:`(a, y(a))` to :math:`(b, y(b))` the vertical gap
    :math:`e(x) = y(x) - \ell(x)` vanishes at both ends and :math:`e'' = y''`, so
    :math:`|e| \le (b-a)^2 \max|y''| / 8`; a point of the curve is no farther
    from the chord (and a point of the chord no farther from the curve) than
    :math:`|e|`.  On one polynomial span, :math:`y''` is its finite Taylor
    series about the midpoint :math:`m`, so with :math:`r = (b-a)/2`

    .. math::
       \max_{[a,b]} |y''| \le \sum_{j=0}^{n-2} |y^{(2+j)}(m)|\, r^j / j! .

    Parameters
    ----------
    curve : TransitionCurve
    a, b : array, shape ``(m,)``
        Interval ends in metres, ``a < b``, each interval inside one knot span.

    Returns
    -------
    array, shape ``(m,)``
        Bounds in metres.
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return (b - a) ** 2 * _second_derivative_bound(curve, a, b) / 8.0


#: Cells per knot span on which |y''| is bounded to place the first vertices.
_CELLS = 64
#: Share of the chord tolerance the first placement aims at (the rest absorbs the bound's slack).
_AIM = 0.9


def _equidistributed(curve: TransitionCurve, tol: float, name: str) -> tuple[np.ndarray, np.ndarray]:
    """First intervals: on each span, vertices that equidistribute ∫ sqrt(max|y''| / (8 tol)) dx."""
    lows, highs = [], []
    breaks = np.asarray(curve.breakpoints, dtype=float)
    for lo, hi in zip(breaks[:-1], breaks[1:]):
        cells = np.linspace(lo, hi, _CELLS + 1)
        cells[-1] = hi
        density = np.sqrt(_second_derivative_bound(curve, cells[:-1], cells[1:]) / (8.0 * tol))
        cumulative = np.concatenate([[0.0], np.cumsum(density * np.diff(cells))])
        count = max(1, math.ceil(cumulative[-1] / math.sqrt(_AIM)))
        if count > MAX_VERTICES:
            raise EasementError(f"{name} = {tol!r} m needs more than {MAX_VERTICES} vertices on this "
                                f"{curve.delta:g} m curve; use a larger tolerance", field=name, value=tol)
        x = np.interp(np.linspace(0.0, cumulative[-1], count + 1), cumulative, cells)
        x[0], x[-1] = lo, hi
        x = np.unique(x)
        lows.append(x[:-1])
        highs.append(x[1:])
    return np.concatenate(lows), np.concatenate(highs)


def polyline_abscissae(curve: TransitionCurve, tolerance: float, *, name: str = "tolerance") -> np.ndarray:
    """Abscissae (m) of polyline vertices whose chord error is at most ``tolerance`` (m).

    Both ends and every interior knot are vertices.  On each knot span the
    first vertices equidistribute :math:`\\int \\sqrt{\\max|y''| / (8\\,tol)}\\,dx`
    (the vertex density of an optimal polyline, with :math:`\\max|y''|` bounded on
    64 cells of the span); then every interval whose :func:`chord_error_bound`
    exceeds ``tolerance`` is split into ``ceil(sqrt(bound / tolerance))`` equal
    parts (at least two) until every bound holds.  Returns the sorted
    abscissae, ``0`` first and Δ last.  ``name`` is the option named in error
    messages (e.g. ``chord_tolerance``).

    >>> from easement import design, reference
    >>> c = design(reference.example_conditions("c"), "bspline")
    >>> x = polyline_abscissae(c, 0.01)
    >>> float(x[0]), float(x[-1]), bool(np.all(np.diff(x) > 0))
    (0.0, 559.0, True)
    """
    tol = positive(name, tolerance, "m")
    a, b = _equidistributed(curve, tol, name)
    done_a = []
    for _ in range(200):
        bound = chord_error_bound(curve, a, b)
        good = bound <= tol
        done_a.append(a[good])
        a, b, bound = a[~good], b[~good], bound[~good]
        if a.size == 0:
            break
        parts = np.maximum(2, np.ceil(np.sqrt(bound / tol))).astype(int)
        if sum(x.size for x in done_a) + int(parts.sum()) > MAX_VERTICES:
            raise EasementError(
                f"{name} = {tolerance!r} m needs more than {MAX_VERTICES} vertices on this "
                f"{curve.delta:g} m curve; use a larger tolerance", field=name, value=tolerance
            )
        index = np.concatenate([np.arange(k) for k in parts])
        lo, width, count = np.repeat(a, parts), np.repeat(b - a, parts), np.repeat(parts, parts)
        last = index + 1 == count
        a, b = lo + width * index / count, np.where(last, np.repeat(b, parts), lo + width * (index + 1) / count)
    else:  # pragma: no cover - each pass at least halves the intervals; 200 passes cannot fail
        raise EasementError(f"{name} = {tolerance!r} m: polyline refinement did not converge")
    return np.unique(np.concatenate(done_a + [[curve.delta]]))


