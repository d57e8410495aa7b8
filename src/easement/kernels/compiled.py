r"""An optional compiled evaluation kernel (numba), for :func:`easement.batch.evaluate` with ``engine="numba"``.

numpy evaluates a batch in passes over chunk-sized arrays, about twenty per
chunk for curvature and z; this kernel makes one pass, point by point, with
everything in registers, as a C loop would.  It evaluates the same centred
monomial form per span (:mod:`easement.kernels.fast`) with the same formulas
(Eq. 16, :mod:`easement.kernels.geometry`, compiled from those functions), so it agrees with the numpy path to a few ULPs of each quantity's
scale; the numpy path stays the default and the reference, and the tests hold
the two together to 1e-12 relative.

The kernel is generated for each degree, set of quantities and span count
(one span, or several): Horner's rule is unrolled and only the derivatives the
quantities need are evaluated, so that for a Bézier curve the loop over the
points is straight-line code that LLVM vectorizes.  Each variant is compiled
on first use (about a second) and kept for the process.  numba is an optional
extra: ``pip install 'easement[fast]'``.
"""

from __future__ import annotations

import importlib.util
import types
from functools import lru_cache

import numpy as np

from ..errors import EasementError
from . import geometry

__all__ = ["QUANTITY_ORDERS", "EXPRESSIONS", "available", "formulas", "kernel_source", "evaluate_into"]

#: Quantity → the derivative orders it needs (both engines of :func:`easement.batch.evaluate` use this table).
QUANTITY_ORDERS = {"y": (0,), "dy": (1,), "d2y": (2,), "d3y": (3,), "theta": (1,), "angle": (1,),
                   "curvature": (1, 2), "radius": (1, 2), "curvature_rate": (1, 2, 3), "z": (1, 2, 3)}

#: Quantity → its expression in the generated loop: calls of :mod:`easement.kernels.geometry`'s formulas
#: (compiled by numba from those very functions) on the derivatives d0 … d3 at the point.
EXPRESSIONS = {
    "y": "d0", "dy": "d1", "d2y": "d2", "d3y": "d3",
    "theta": "math.atan(d1)",
    "angle": "math.atan(d1) * DEGREES",
    "curvature": "curvature(d1, d2)",
    "radius": "radius_formula(curvature(d1, d2))",
    "curvature_rate": "curvature_rate(d1, d2, d3)",
    "z": "z(d1, d2, d3, v3)",
}

_KERNELS: dict = {}


def available() -> bool:
    """True if numba can be imported."""
    return importlib.util.find_spec("numba") is not None


def kernel_source(quantities, degree: int, one_span: bool) -> str:
    """Python source of the kernel for ``quantities`` of curves of ``degree`` (one span, or several).

    The function it defines is ``kernel(coef, breaks, mids, inv, pts, shared, v3, out)`` with the arguments
    of :func:`evaluate_into` (``shared``: one row of points for every curve).
    """
    orders = sorted({r for q in quantities for r in QUANTITY_ORDERS[q]})

    def horner(r: int, span: str) -> str:
        top = degree - r  # d^r y / dx^r has degree - r in v
        if top < 0:
            return "0.0"
        text = f"coef[c, {r}, {span}, {top}]"
        for k in range(top - 1, -1, -1):
            text = f"({text} * v + coef[c, {r}, {span}, {k}])"
        return text

    lines = [
        "def kernel(coef, breaks, mids, inv, pts, shared, v3, out):",
        "    n_curves = coef.shape[0]",
        "    n_spans = coef.shape[2]",
        "    n_pts = pts.shape[1]",
        "    for c in range(n_curves):",
        "        row = 0 if shared else c",
    ]
    if one_span:
        lines += ["        m = mids[c, 0]", "        h = inv[c, 0]", "        for j in range(n_pts):",
                  "            v = (pts[row, j] - m) * h"]
        span = "0"
    else:
        lines += ["        for j in range(n_pts):", "            x = pts[row, j]", "            s = 0",
                  "            while s < n_spans - 1 and x >= breaks[c, s + 1]:", "                s += 1",
                  "            v = (x - mids[c, s]) * inv[c, s]"]
        span = "s"
    lines += [f"            d{r} = {horner(r, span)}" for r in orders]
    lines += [f"            out[{i}, c, j] = {EXPRESSIONS[q]}" for i, q in enumerate(quantities)]
    return "\n".join(lines) + "\n"


@lru_cache(maxsize=1)
def formulas(numba) -> dict:
    """:mod:`~easement.kernels.geometry`'s formulas compiled by ``numba`` (inlined into the loop), by name.

    Built once per process (every generated kernel shares them; do not change the dict).  Each function is rebuilt from its own code object with the compiled
    formulas as its globals, so that a formula calling another (κ's rate calls
    the slope factor) calls the compiled one.
    """
    namespace: dict = {"np": np}
    for name in geometry.FORMULAS:
        python = getattr(geometry, name)
        function = types.FunctionType(python.__code__, namespace, name, python.__defaults__)
        namespace[name] = numba.njit(inline="always", error_model="numpy")(function)
    return namespace


def _kernel(quantities: tuple, degree: int, one_span: bool):
    key = (quantities, degree, one_span)
    if key not in _KERNELS:
        import math

        import numba

        namespace = {"math": math, "DEGREES": 180.0 / math.pi, **formulas(numba)}
        exec(compile(kernel_source(quantities, degree, one_span), f"<easement kernel {key}>", "exec"), namespace)
        _KERNELS[key] = numba.njit(cache=False, nogil=True, error_model="numpy")(namespace["kernel"])
    return _KERNELS[key]


def evaluate_into(coef: np.ndarray, breaks: np.ndarray, mids: np.ndarray, inv: np.ndarray, pts: np.ndarray,
                  quantities, v3: float, out: np.ndarray) -> np.ndarray:
    """Evaluate ``quantities`` of ``C`` curves at points into ``out`` ``(Q, C, P)``.

    Parameters
    ----------
    coef : ndarray, shape (C, R, S, p + 1)
        Centred monomial coefficients of d^r y / dx^r per span, r = 0 … R − 1
        (R > the highest order the quantities need, or R = p + 1).
    breaks : ndarray, shape (C, S + 1)
        Span ends in the points' coordinate (x in m, or t).  At an interior
        knot the span to the right is used, as in the numpy path.
    mids, inv : ndarray, shape (C, S)
        Span midpoints and 2 / width, in the same coordinate.
    pts : ndarray, shape (1, P) or (C, P)
        The points: one row shared by every curve, or one row per curve.
    quantities : sequence of str
        Keys of :data:`QUANTITY_ORDERS`.
    v3 : float
        v³ (m³/s³) for ``z``; ignored otherwise.
    out : ndarray, shape (Q, C, P)
        Written in place and returned.
    """
    if not available():
        raise EasementError("engine = 'numba' needs numba, which is not installed: pip install 'easement[fast]'")
    degree = coef.shape[-1] - 1
    kernel = _kernel(tuple(quantities), degree, coef.shape[2] == 1)
    kernel(np.ascontiguousarray(coef, dtype=float), np.ascontiguousarray(breaks, dtype=float),
           np.ascontiguousarray(mids, dtype=float), np.ascontiguousarray(inv, dtype=float),
           np.ascontiguousarray(pts, dtype=float), pts.shape[0] == 1, float(v3), out)
    return out
