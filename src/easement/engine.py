r"""The evaluation and analysis engine over many curves of one form, degree and knot vector.

:class:`CurveBatch` holds ``C`` curves that share degree and knots; the functions
below evaluate y, y', y'', y''', θ, κ, R, dκ/dl and z at many points
(:func:`evaluate`), integrate arc length and invert it (:func:`lengths`,
:func:`station`, :func:`x_at_station`, :func:`point_at_station`) and find where
|z| and |κ| are largest (:func:`max_abs_z`, :func:`max_abs_curvature`,
:func:`min_abs_radius`, :func:`analyze`).  :mod:`easement.batch` re-exports
them next to the batch design.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from . import piecewise
from .curves import TransitionCurve
from .errors import DomainError, EasementError
from .kernels import arclength, bspline, compiled, fast, geometry
from .validate import positive, positive_column
from .validate import speed as _speed  # a finite speed >= 0 in m/s
from .validate import whole as _whole_number  # "whole" names a local here
from .values import frozen

__all__ = [
    "QUANTITIES",
    "DEFAULT_CHUNK",
    "ENGINES",
    "CurveBatch",
    "Analysis",
    "evaluate",
    "lengths",
    "station",
    "x_at_station",
    "point_at_station",
    "max_abs_z",
    "max_abs_curvature",
    "min_abs_radius",
    "analyze",
]

#: Points (times curves) evaluated per chunk: the scratch arrays of one chunk
#: (about ``(degree + 8) * DEFAULT_CHUNK`` doubles) stay in the L2 cache.
DEFAULT_CHUNK = 8192
#: What :func:`evaluate` computes (``dy``, ``d2y``, ``d3y`` are d^j y/dx^j).
QUANTITIES = ("y", "dy", "d2y", "d3y", "theta", "angle", "curvature", "radius", "curvature_rate", "z")
#: Evaluation engines of :func:`evaluate`: numpy (the default and the reference) and the optional compiled kernel.
ENGINES = ("numpy", "numba")


# =====================================================================
# Curves that share degree and knots
# =====================================================================
@dataclass(frozen=True, eq=False)
class CurveBatch:
    """``C`` transition curves of one form, degree and knot vector (their Δ and ordinates vary).

    Parameters
    ----------
    form : {'bezier', 'bspline'}
    degree : int
    knots : array, shape ``(K,)``
        Full clamped knot vector on [0, 1], shared by all curves.
    delta : array, shape ``(C,)``
        Δ of each curve in metres.
    ordinates : array, shape ``(C, N + 1)``
        Bézier or de Boor ordinates in metres, one row per curve.

    The same checks as :class:`~easement.curves.TransitionCurve` apply (the
    first curve is built as one to check form, degree, knots and shape).
    """

    form: str
    degree: int
    knots: np.ndarray
    delta: np.ndarray
    ordinates: np.ndarray

    def __post_init__(self):
        delta = positive_column("delta", self.delta, "m", unit_with_value=True).reshape(-1)
        ordinates = np.array(self.ordinates, dtype=float)
        if ordinates.ndim != 2 or ordinates.shape[0] != delta.size or delta.size == 0:
            raise EasementError(
                f"ordinates must have shape (C, N + 1) with one row per delta ({delta.size} given), "
                f"got shape {ordinates.shape}"
            )
        first = TransitionCurve(self.form, self.degree, float(delta[0]), self.knots, ordinates[0])
        bad = ~np.isfinite(ordinates).all(axis=1)
        if bad.any():
            i = int(np.argmax(bad))
            raise EasementError(f"ordinates[{i}] must be finite, got {ordinates[i].tolist()}")
        object.__setattr__(self, "degree", first.degree)
        object.__setattr__(self, "knots", first.knots)
        object.__setattr__(self, "delta", frozen(delta))
        object.__setattr__(self, "ordinates", frozen(ordinates))
        self._prepare(None)

    @classmethod
    def from_checked(cls, form, degree, knots, delta, ordinates, segments=None, centred=None) -> "CurveBatch":
        """A batch of values already checked (a designed batch's rows, or TransitionCurves): nothing is validated.

        ``knots`` is the read-only clamped knot vector of ``degree``, ``delta`` ``(C,)`` and ``ordinates``
        ``(C, N + 1)`` in m; ``segments`` (optional) the Bézier ordinates ``(C, S, degree + 1)`` of each span
        and ``centred`` the centred coefficients ``(C, R, S, degree + 1)`` of d^r y/dx^r
        (:attr:`TransitionCurve.centred_coefficients <easement.curves.TransitionCurve.centred_coefficients>`),
        when the caller has them.  The fast path of :meth:`from_curves` and :meth:`BatchDesign.batches
        <easement.batch.BatchDesign.batches>`, like scipy's ``BSpline.construct_fast``: values that were not
        checked give wrong numbers, not an error; build a batch of unchecked values with the constructor.
        """
        self = object.__new__(cls)
        for name, value in (("form", form), ("degree", int(degree)), ("knots", knots),
                            ("delta", np.asarray(delta, dtype=float)), ("ordinates", np.asarray(ordinates, dtype=float))):
            object.__setattr__(self, name, value)
        self._prepare(segments)
        if centred is not None:
            self._cache[centred.shape[1] - 1] = centred
        return self

    def _prepare(self, segments) -> None:
        p = self.degree
        if self.knots.size == 2 * (p + 1):
            breaks, transfer = np.array([0.0, 1.0]), None
        else:
            eye = np.eye(self.knots.size - p - 1)
            breaks, transfer = bspline.to_bezier(self.knots, p, eye)  # (S, p + 1, N + 1)
        object.__setattr__(self, "_breaks", frozen(breaks))
        object.__setattr__(self, "_transfer", transfer)
        object.__setattr__(self, "_segments", segments)
        object.__setattr__(self, "_cache", {})

    @classmethod
    def from_curves(cls, curves: Sequence[TransitionCurve]) -> "CurveBatch":
        """Curves of one form, degree and knot vector as a batch (their Δ may differ)."""
        curves = list(curves)
        if not curves or not all(isinstance(c, TransitionCurve) for c in curves):
            raise EasementError("from_curves needs a non-empty sequence of TransitionCurve objects")
        c0 = curves[0]
        for i, c in enumerate(curves):
            if c.form != c0.form or c.degree != c0.degree or not np.array_equal(c.knots, c0.knots):
                raise EasementError(
                    f"curve {i} has form {c.form!r}, degree {c.degree}, knots {c.knots.tolist()}, but curve 0 has "
                    f"{c0.form!r}, {c0.degree}, {c0.knots.tolist()}; a CurveBatch shares them "
                    "(pass the sequence to the batch functions directly to have it grouped)"
                )
        segments = np.concatenate([c.pieces.by_order[0] for c in curves])  # each (1, S, p + 1)
        return cls.from_checked(c0.form, c0.degree, c0.knots, [c.delta for c in curves],
                            np.stack([c.ordinates for c in curves]), segments)

    def __len__(self) -> int:
        return int(self.delta.size)

    @property
    def spans(self) -> int:
        """Number of polynomial spans (distinct knot intervals)."""
        return int(self._breaks.size - 1)

    def curve(self, i: int) -> TransitionCurve:
        """Curve ``i`` as a :class:`~easement.curves.TransitionCurve`."""
        return TransitionCurve(self.form, self.degree, float(self.delta[i]), self.knots, self.ordinates[i])

    # ------------------------------------------------------------ internals
    def _span_geometry(self, c0: int, c1: int):
        """Metres: breaks ``(cb, S + 1)``, widths, midpoints and 2/width of each span of curves c0:c1."""
        whole = c0 == 0 and c1 == len(self) and len(self) <= 4096
        if whole and "geometry" in self._cache:
            return self._cache["geometry"]
        xb = self.delta[c0:c1, None] * self._breaks[None, :]
        widths = xb[:, 1:] - xb[:, :-1]
        mids = 0.5 * (xb[:, :-1] + xb[:, 1:])
        out = xb, widths, mids, 2.0 / widths
        if whole:
            self._cache["geometry"] = tuple(frozen(a) for a in out)
        return out

    def _segments_of(self, c0: int, c1: int) -> np.ndarray:
        """Bézier ordinates ``(cb, S, p + 1)`` of each span of curves c0:c1 (knot insertion, or kept)."""
        if self._segments is not None:
            return self._segments[c0:c1]
        if self._transfer is None:
            return self.ordinates[c0:c1, None, :]
        return np.einsum("skn,cn->csk", self._transfer, self.ordinates[c0:c1])

    def _pieces(self, c0: int, c1: int) -> piecewise.Pieces:
        """Curves c0:c1 as the piecewise store of :mod:`easement.piecewise` (Bézier coefficients per order)."""
        segments = self._segments_of(c0, c1)
        xb, widths, _, _ = self._span_geometry(c0, c1)
        per_order = [segments]
        for j in range(1, self.degree + 1):
            per_order.append(np.diff(per_order[-1], axis=2) * (self.degree - j + 1) / widths[:, :, None])
        return piecewise.Pieces(self.degree, xb, widths, tuple(per_order))

    def _centred(self, c0: int, c1: int, max_order: int) -> np.ndarray:
        """Centred coefficients ``(cb, R, S, p + 1)`` of d^r y/dx^r, r = 0..max_order, curves c0:c1.

        Kept (read-only) for small batches taken whole, which are evaluated again and again.
        """
        whole = c0 == 0 and c1 == len(self) and len(self) <= 4096
        if whole:
            for order, coef in self._cache.items():
                if isinstance(order, int) and order >= max_order:
                    return coef[:, : max_order + 1]
        segments = self._segments_of(c0, c1)
        _, widths, _, _ = self._span_geometry(c0, c1)
        coef = fast.centred_derivatives(segments, widths, max(max_order, 3) if whole else max_order)
        if whole:
            self._cache[coef.shape[1] - 1] = frozen(coef)
            return coef[:, : max_order + 1]
        return coef


class _Grouped(NamedTuple):
    """Curves already grouped by :func:`_as_groups` (passed on between the functions of one call)."""

    size: int
    single: bool
    groups: list


def _as_groups(curves):
    """``(size, single, [(rows, CurveBatch), ...])`` for any of the accepted kinds of ``curves``."""
    if isinstance(curves, _Grouped):
        return curves
    if isinstance(curves, TransitionCurve):
        batch = CurveBatch.from_checked(curves.form, curves.degree, curves.knots, [curves.delta],
                                    curves.ordinates[None, :], curves.pieces.by_order[0],
                                    curves.centred_coefficients[None])
        if curves.arc_table_built:  # the curve's own arc-length table, already built: the same one
            batch._cache[("arc", arclength.NODES, arclength.RTOL)] = curves.arc_table
        return _Grouped(1, True, [(slice(0, 1), batch)])
    if isinstance(curves, CurveBatch):
        return _Grouped(len(curves), False, [(slice(0, len(curves)), curves)])
    if callable(getattr(curves, "batches", None)):  # a BatchDesign: its rows grouped by degree and knots
        return _Grouped(len(curves), False, curves.batches())
    if isinstance(curves, Sequence) and curves and all(isinstance(c, TransitionCurve) for c in curves):
        groups: dict[tuple, list[int]] = {}
        for i, c in enumerate(curves):
            groups.setdefault((c.form, c.degree, c.knots.tobytes()), []).append(i)
        out = []
        for rows in groups.values():
            idx = np.array(rows)
            batch = CurveBatch.from_curves([curves[i] for i in rows])
            out.append((slice(idx[0], idx[-1] + 1) if idx.size == idx[-1] - idx[0] + 1 else idx, batch))
        return _Grouped(len(curves), False, out)
    raise EasementError(
        f"curves = {type(curves).__name__} is not a TransitionCurve, a sequence of them, a CurveBatch or a BatchDesign"
    )


# =====================================================================
# Evaluation
# =====================================================================
def _check_quantities(quantities, speed):
    if isinstance(quantities, str):
        quantities = (quantities,)
    quantities = tuple(quantities)
    if not quantities:
        raise EasementError(f"quantities is empty; give some of {', '.join(QUANTITIES)}")
    for q in quantities:
        if q not in QUANTITIES:
            close = difflib.get_close_matches(str(q), QUANTITIES, n=1)
            hint = f"did you mean {close[0]!r}?" if close else f"valid: {', '.join(QUANTITIES)}"
            raise EasementError(f"quantity {q!r} is not known; {hint}")
    if len(set(quantities)) != len(quantities):
        raise EasementError(f"quantities = {quantities} names a quantity twice")
    if "z" in quantities:
        if speed is None:
            raise EasementError("quantity 'z' needs speed (m/s): z = v³ dκ/dl")
        speed = _speed(speed)
    elif speed is not None:
        speed = _speed(speed)
    return quantities, speed


def _points(curves_size: int, single: bool, x, t):
    """``(points, is_t, result_shape)``: points ``(P,)`` shared or ``(C, P)`` per curve."""
    if (x is None) == (t is None):
        raise EasementError("give either x (abscissae in m) or t (parameters in [0, 1]), not both or neither")
    name = "x" if t is None else "t"
    try:
        pts = np.asarray(x if t is None else t, dtype=float)
    except (TypeError, ValueError):
        raise EasementError(f"{name} must be numbers ({'metres' if t is None else 'in [0, 1]'})") from None
    if single:
        return pts.reshape(-1), t is not None, pts.shape
    if pts.ndim == 1:
        return pts, t is not None, (curves_size, pts.size)
    if pts.ndim == 2 and pts.shape[0] == curves_size:
        return pts, t is not None, pts.shape
    raise EasementError(
        f"{name} has shape {pts.shape}; give {name} of shape (P,) for every curve or ({curves_size}, P), one row per curve"
    )


def _deltas(size: int, groups) -> np.ndarray:
    """Δ of every row (NaN for rows outside the groups: failed designs)."""
    delta = np.full(size, np.nan)
    for rows, batch in groups:
        delta[rows] = batch.delta
    return delta


def _check_domain(pts, is_t, groups, single, size):
    """DomainError (naming the curve) if a point is not finite or lies outside its curve's domain."""
    name = "t" if is_t else "x"
    if pts.size == 0:
        return
    if single or is_t:  # the usual case in two reductions (NaN fails both comparisons)
        lo, hi = pts.min(), pts.max()
        if lo >= 0 and hi <= (1.0 if is_t else groups[0][1].delta[0]) and math.isfinite(hi):
            return
    if not np.isfinite(pts).all():
        raise DomainError(f"{name} must be finite numbers" + ("" if is_t else " in metres"))
    lo = float(pts.min())
    if lo < 0:
        raise DomainError(f"{name} = {lo!r}{'' if is_t else ' m'} is below the start of the domain (0)")
    if is_t:
        hi = float(pts.max())
        if hi > 1.0:
            raise DomainError(f"t = {hi!r} is outside [0, 1]")
        return
    delta = _deltas(size, groups)
    hi = pts.max(axis=-1)
    over = hi > delta
    if np.any(over):
        i = int(np.argmax(over))
        value = float(np.broadcast_to(hi, delta.shape)[i])
        where = "" if single else f" of curve {i}"
        raise DomainError(f"x = {value!r} m is outside the domain [0, {float(delta[i])!r}] m{where}")


def _runs(xs: np.ndarray, interior: np.ndarray):
    """Runs of points per span: ``[(span, selection), ...]`` (slices if ``xs`` is sorted)."""
    if interior.size == 0:
        return [(0, slice(0, xs.size))]
    if xs.size < 2 or bool((xs[1:] >= xs[:-1]).all()):
        cuts = np.concatenate([[0], np.searchsorted(xs, interior, side="left"), [xs.size]])
        return [(s, slice(int(cuts[s]), int(cuts[s + 1]))) for s in range(interior.size + 1) if cuts[s + 1] > cuts[s]]
    span = np.searchsorted(interior, xs, side="right")
    return [(s, np.flatnonzero(span == s)) for s in range(interior.size + 1) if np.any(span == s)]


class _Scratch:
    """Chunk-sized work arrays, allocated once per call."""

    def __init__(self, rows: int, width: int, powers: int, chunk: int):
        self.derivs = np.empty(rows * chunk)
        self.powers = np.empty((powers, width))
        self.powers[0] = 1.0  # v**0; the other rows are filled per run
        self.w, self.s, self.a, self.b = (np.empty(chunk) for _ in range(4))

    def take(self, name: str, shape) -> np.ndarray:
        return getattr(self, name)[: math.prod(shape)].reshape(shape)


def _derivatives_shared(coef_s, orders_count, xs, runs, mids, inv, scratch, nb):
    """Derivative block ``(R, nb, m)`` for points shared by the ``nb`` curves (one matrix product per run)."""
    m = xs.size
    d = scratch.take("derivs", (orders_count * nb, m))
    for s, sel in runs:
        powers = _powers(xs[sel], mids[s], inv[s], scratch, coef_s.shape[-1])
        if isinstance(sel, slice):
            fast.evaluate_shared(coef_s[s], powers, d[:, sel])
        else:
            d[:, sel] = coef_s[s] @ powers
    return d.reshape(orders_count, nb, m)


def _powers(part, mid, inv, scratch, count):
    """Powers ``(count, k)`` of v = (x − x_m)·(2/w) in the scratch rows (row 0 holds the ones)."""
    k = part.size
    powers = scratch.powers[:count, :k]
    if count > 1:
        np.subtract(part, mid, out=powers[1])
        powers[1] *= inv
        for j in range(2, count):
            np.multiply(powers[j - 1], powers[1], out=powers[j])
    return powers


def _derivatives_each(coef, count, pts, is_t, batch, c0, c1, scratch):
    """Derivative block ``(count, nb, m)`` for points that differ per curve (Horner, coefficients per point).

    ``coef`` ``(nb, count, S, d + 1)`` holds one polynomial per row of the block.
    """
    nb, m = pts.shape
    s_count = batch.spans
    if is_t:
        tb = batch._breaks
        span = np.zeros(pts.shape, dtype=np.intp)
        for k in range(1, s_count):
            span += pts >= tb[k]
        mids = np.broadcast_to(0.5 * (tb[:-1] + tb[1:]), (nb, s_count))
        inv = np.broadcast_to(2.0 / np.diff(tb), (nb, s_count))
    else:
        xb, _, mids, inv = batch._span_geometry(c0, c1)
        span = np.zeros(pts.shape, dtype=np.intp)
        for k in range(1, s_count):
            span += pts >= xb[:, k : k + 1]
    if s_count == 1:
        v = (pts - mids[:, :1]) * inv[:, :1]
    else:
        v = (pts - np.take_along_axis(mids, span, 1)) * np.take_along_axis(inv, span, 1)
    d = scratch.take("derivs", (count, nb, m))
    for i in range(count):
        c = coef[:, i]  # (nb, S, p + 1)
        if s_count == 1:
            rows = np.moveaxis(c[:, 0, :, None], 1, 0)  # (p + 1, nb, 1)
        else:
            rows = np.stack([np.take_along_axis(c[:, :, j], span, 1) for j in range(c.shape[-1])])
        fast.horner_rows(rows, v, d[i])
    return d


_DERIVATIVE_NAMES = ("y", "dy", "d2y", "d3y")


def _geometry(d, orders, quantities, v3, dests):
    """Fill ``dests[q]`` (each ``(nb, m)``) from the derivative block ``d`` (one row per entry of ``orders``),
    by :mod:`easement.kernels.geometry`'s formulas (Eq. 16), the slope factor and dκ/dl computed once."""
    at = {r: d[i] for i, r in enumerate(orders)}
    w = rate = None
    for q in quantities:
        dest = dests[q]
        if q in _DERIVATIVE_NAMES:
            if dest is not at[_DERIVATIVE_NAMES.index(q)]:
                np.copyto(dest, at[_DERIVATIVE_NAMES.index(q)])
            continue
        if q in ("theta", "angle"):
            np.arctan(at[1], out=dest)
            if q == "angle":
                np.degrees(dest, out=dest)
            continue
        if w is None:
            w = geometry.slope_factor(at[1])
        if q == "curvature":
            dest[...] = geometry.curvature_from(at[2], w)
        elif q == "radius":
            with np.errstate(divide="ignore"):
                dest[...] = geometry.radius_formula(geometry.curvature_from(at[2], w))
        else:
            if rate is None:
                rate = geometry.curvature_rate_from(geometry.rate_numerator_from(at[1], at[2], at[3], w), w)
            if q == "curvature_rate":
                dest[...] = rate
            else:
                dest[...] = geometry.z_from_rate(rate, v3)


def _evaluate_group(batch: CurveBatch, pts, is_t, quantities, v3, outs, rows, chunk):
    """Evaluate one group into ``outs[q][rows]`` (``rows`` a slice or indices into the output's first axis)."""
    cg = len(batch)
    n_pts = pts.shape[-1]
    orders = sorted({r for q in quantities for r in compiled.QUANTITY_ORDERS[q]})
    p = batch.degree
    top = p - orders[0]  # highest power with a non-zero coefficient
    shared = pts.ndim == 1 and (is_t or cg == 1)
    if n_pts >= chunk:
        nb, m = 1, chunk
    else:
        nb, m = max(1, chunk // max(n_pts, 1)), n_pts
    nb = min(nb, cg)
    direct = isinstance(rows, slice)
    temps = {} if direct else {q: np.empty(nb * m) for q in quantities}
    if shared:
        if is_t:
            brk = batch._breaks
            mids_t, inv_t = 0.5 * (brk[:-1] + brk[1:]), 2.0 / np.diff(brk)
        else:
            xb, _, mids_x, inv_x = batch._span_geometry(0, 1)
            brk, mids_t, inv_t = xb[0], mids_x[0], inv_x[0]
        interior = brk[1:-1]
    single_q = len(quantities) == 1 and quantities[0] in ("y", "dy", "d2y", "d3y") and direct
    keys = orders
    scratch = _Scratch(len(keys), m, top + 1, max(nb * m, 1))
    for c0 in range(0, cg, nb):
        c1 = min(c0 + nb, cg)
        coef = batch._centred(c0, c1, orders[-1])[..., : top + 1]  # (cb, R, S, top + 1)
        cb = c1 - c0
        coef = coef[:, orders]
        if shared:
            coef_s = np.ascontiguousarray(coef.transpose(2, 1, 0, 3)).reshape(batch.spans, len(keys) * cb, top + 1)
        for p0 in range(0, n_pts, m):
            p1 = min(p0 + m, n_pts)
            mm = p1 - p0
            if direct:
                dests = {q: outs[q][rows.start + c0 : rows.start + c1, p0:p1] for q in quantities}
            else:
                dests = {q: temps[q][: cb * mm].reshape(cb, mm) for q in quantities}
            if shared:
                xs = pts[p0:p1]
                runs = _runs(xs, interior)
                if single_q and cb * mm <= scratch.derivs.size:
                    d = dests[quantities[0]]
                    for s, sel in runs:
                        powers = _powers(xs[sel], mids_t[s], inv_t[s], scratch, top + 1)
                        if isinstance(sel, slice):
                            fast.evaluate_shared(coef_s[s], powers, d[:, sel])
                        else:
                            d[:, sel] = coef_s[s] @ powers
                    continue
                d = _derivatives_shared(coef_s, len(keys), xs, runs, mids_t, inv_t, scratch, cb)
            else:
                block = pts[c0:c1, p0:p1] if pts.ndim == 2 else np.broadcast_to(pts[p0:p1], (cb, mm))
                d = _derivatives_each(coef, len(keys), block, is_t, batch, c0, c1, scratch)
            _geometry(d, keys, quantities, v3, dests)
            if not direct:
                target = rows[c0:c1]
                for q in quantities:
                    outs[q][target, p0:p1] = dests[q]


#: Curves per block of the compiled engine (their coefficients are a few kB each).
_COMPILED_BLOCK = 4096


def _evaluate_compiled(batch: CurveBatch, pts, is_t, quantities, v3, outs, rows, whole):
    """Evaluate one group with the compiled kernel into ``outs[q][rows]`` (through ``whole``, the
    ``(Q, C, P)`` block of the outputs, where it is one)."""
    cg = len(batch)
    names = list(quantities)
    for c0 in range(0, cg, _COMPILED_BLOCK):
        c1 = min(c0 + _COMPILED_BLOCK, cg)
        cb = c1 - c0
        coef = batch._centred(c0, c1, min(3, batch.degree))
        if is_t:
            brk = batch._breaks
            breaks = np.broadcast_to(brk, (cb, brk.size))
            mids = np.broadcast_to(0.5 * (brk[:-1] + brk[1:]), (cb, brk.size - 1))
            inv = np.broadcast_to(2.0 / np.diff(brk), (cb, brk.size - 1))
        else:
            breaks, _, mids, inv = batch._span_geometry(c0, c1)
        block_pts = pts[None, :] if pts.ndim == 1 else pts[c0:c1]
        target = None
        if whole is not None and isinstance(rows, slice):
            target = whole[:, rows.start + c0 : rows.start + c1, :]
        if target is None:
            tmp = np.empty((len(names), cb, block_pts.shape[-1]))
            compiled.evaluate_into(coef, breaks, mids, inv, block_pts, names, 0.0 if v3 is None else v3, tmp)
            where = rows[c0:c1] if not isinstance(rows, slice) else slice(rows.start + c0, rows.start + c1)
            for i, q in enumerate(names):
                outs[q][where] = tmp[i]
        else:
            compiled.evaluate_into(coef, breaks, mids, inv, block_pts, names, 0.0 if v3 is None else v3, target)


def _outputs(quantities, shape, out, single, block: bool = False):
    """``(outs, results, whole)``: output arrays ``(C, P)`` for each quantity (the caller's ``out`` arrays
    where given, else new ones), the same in the result's shape, and — with ``block`` and no ``out`` —
    the ``(Q, C, P)`` block whose rows the new arrays are (which the compiled engine writes in one call),
    else None."""
    flat_shape = (1, int(np.prod(shape))) if single else shape
    outs, results = {}, {}
    if block and not out:
        whole = np.empty((len(quantities),) + tuple(flat_shape))
        for i, q in enumerate(quantities):
            outs[q] = whole[i]
            results[q] = whole[i].reshape(shape)
        return outs, results, whole
    out = {} if out is None else out
    if not isinstance(out, Mapping):
        raise EasementError("out must be a mapping of quantity name -> array")
    for name in out:
        if name not in quantities:
            raise EasementError(f"out has an array for {name!r}, which is not among the quantities {quantities}")
    for q in quantities:
        if q in out:
            a = out[q]
            if not (isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == tuple(shape)
                    and a.flags.writeable and a.flags.c_contiguous):
                raise EasementError(
                    f"out[{q!r}] must be a writeable C-contiguous float64 array of shape {tuple(shape)}, got "
                    + (f"{a.dtype} {a.shape}" if isinstance(a, np.ndarray) else type(a).__name__)
                )
            results[q] = a
        else:
            results[q] = np.empty(shape)
        outs[q] = results[q].reshape(flat_shape)
    return outs, results, None


def evaluate(curves, x=None, *, t=None, quantities=("y",), speed: float | None = None, out=None,
             chunk: int = DEFAULT_CHUNK, engine: str = "numpy") -> dict[str, np.ndarray]:
    r"""Evaluate quantities of many curves at many points in one call.

    Parameters
    ----------
    curves : TransitionCurve, sequence of TransitionCurve, CurveBatch or BatchDesign
    x : array, optional
        Abscissae in metres: shape ``(P,)`` (the same for every curve; each
        must lie in [0, Δ] of every curve) or ``(C, P)`` (one row per curve).
        For a single curve, any shape.
    t : array, optional
        Parameters t = x/Δ in [0, 1] instead of ``x``, shape ``(P,)`` or ``(C, P)``.
    quantities : sequence of str
        Any of :data:`QUANTITIES`: ``y`` (m), ``dy``, ``d2y``, ``d3y``
        (:math:`d^jy/dx^j`, m^(1-j)), ``theta`` (rad), ``angle`` (degrees),
        ``curvature`` (1/m), ``radius`` (m, ``inf`` where κ = 0),
        ``curvature_rate`` (dκ/dl, 1/m², Eq. 16) and ``z`` (m/s³, needs ``speed``).
    speed : float, optional
        v in m/s, for ``z`` = v³ dκ/dl.
    out : mapping of quantity → array, optional
        Arrays to write into (float64, C-contiguous, of the result's shape); no
        new output array is allocated for them.
    chunk : int
        Points × curves per chunk; the work arrays hold about
        ``(degree + 8) * chunk`` doubles whatever the input size.
    engine : {'numpy', 'numba'}
        ``'numpy'`` (default, the reference) evaluates in passes over chunks;
        ``'numba'`` runs the compiled one-pass kernel of
        :mod:`easement.kernels.compiled` (optional extra ``fast``), which agrees
        with it to 1e-12 relative and needs no work arrays at all.

    Returns
    -------
    dict of quantity → array
        Shape ``(C, P)`` (``x.shape`` for a single curve).  Rows of a
        :class:`BatchDesign` that failed are NaN.

    Notes
    -----
    At an interior knot the span to the right is used (the left one at x = Δ),
    as in :class:`~easement.curves.TransitionCurve`.  Each span is evaluated in
    its centred monomial form (:mod:`easement.kernels.fast`): powers of
    :math:`v = (x - x_m)/h` once per chunk, then one matrix product gives every
    derivative of every curve that shares the points.
    """
    chunk = _whole_number("chunk", chunk, 1)
    if engine not in ENGINES:
        raise EasementError(f"engine = {engine!r} is not known; valid engines: {', '.join(map(repr, ENGINES))}")
    if engine == "numba" and not compiled.available():
        raise EasementError("engine = 'numba' needs numba, which is not installed: pip install 'easement[fast]'")
    quantities, v = _check_quantities(quantities, speed)
    size, single, groups = _as_groups(curves)
    pts, is_t, shape = _points(size, single, x, t)
    _check_domain(pts, is_t, groups, single, size)
    outs, results, whole = _outputs(quantities, shape, out, single, block=engine == "numba")
    v3 = None if v is None else v**3
    covered = np.zeros(size, dtype=bool)
    for rows, batch in groups:
        group_pts = pts if pts.ndim == 1 else pts[rows]
        if pts.shape[-1] and engine == "numba":
            _evaluate_compiled(batch, group_pts, is_t, quantities, v3, outs, rows, whole)
        elif pts.shape[-1]:
            _evaluate_group(batch, group_pts, is_t, quantities, v3, outs, rows, chunk)
        covered[rows] = True
    if not covered.all():
        for q in quantities:
            outs[q][~covered] = np.nan
    return results


def _per_row(values: np.ndarray, single: bool):
    """A ``(C,)`` result, or a float for a single curve."""
    return float(values[0]) if single else values


# =====================================================================
# Arc length and stationing
# =====================================================================
def _arc_table(batch: "CurveBatch", c0: int, c1: int, nodes: int, rtol: float = arclength.RTOL) -> arclength.Table:
    """The arc-length table (:func:`easement.kernels.arclength.table`) of curves c0:c1 of a batch.

    Kept for a small batch taken whole, as its centred coefficients are, so that the lengths and the
    stations of one call (and a TransitionCurve's own table, see :func:`_as_groups`) are built once.
    """
    whole = c0 == 0 and c1 == len(batch) and len(batch) <= 4096
    key = ("arc", nodes, rtol)
    if whole and key in batch._cache:
        return batch._cache[key]
    p = batch.degree
    coef = batch._centred(c0, c1, 2)
    slope, second = coef[:, 1, :, :p], coef[:, 2, :, : max(p - 1, 1)]
    table = arclength.table(slope, second, batch._span_geometry(c0, c1)[0], nodes, rtol)
    if whole:
        batch._cache[key] = table
    return table


def lengths(curves, rtol: float = arclength.RTOL, nodes: int = arclength.NODES, chunk: int = DEFAULT_CHUNK):
    r"""Arc lengths :math:`\int_0^\Delta \sqrt{1 + y'^2}\,dx` in metres, shape ``(C,)`` (a float for one curve).

    The last station of each curve's arc-length table (:mod:`easement.kernels.arclength`:
    Gauss–Legendre on panels on which ``nodes`` and ``2 * nodes`` nodes agree to
    ``rtol``); NaN for failed rows of a :class:`BatchDesign`.  The same algorithm
    as :meth:`TransitionCurve.length <easement.curves.TransitionCurve.length>`.
    """
    size, single, groups = _as_groups(curves)
    out = np.full(size, np.nan)
    for rows, batch in groups:
        step = max(1, chunk // max(1, batch.spans * nodes * 4))
        values = np.empty(len(batch))
        for c0 in range(0, len(batch), step):
            c1 = min(c0 + step, len(batch))
            values[c0:c1] = _arc_table(batch, c0, c1, nodes, rtol).lengths
        out[rows] = values
    return _per_row(out, single)


def _station_groups(curves, values, name):
    size, single, groups = _as_groups(curves)
    try:
        pts = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise EasementError(f"{name} must be numbers in metres") from None
    shape = pts.shape if single else None
    if single:
        pts = pts.reshape(1, -1)
    elif pts.ndim == 1:
        pts = np.broadcast_to(pts, (size, pts.size))
        shape = pts.shape
    elif pts.ndim == 2 and pts.shape[0] == size:
        shape = pts.shape
    else:
        raise EasementError(f"{name} has shape {pts.shape}; give shape (P,) for every curve or ({size}, P)")
    if not np.isfinite(pts).all():
        raise DomainError(f"{name} must be finite numbers in metres")
    return size, single, groups, pts, shape


def station(curves, x, nodes: int = arclength.NODES, chunk: int = DEFAULT_CHUNK):
    """Arc length (m) from the start to abscissae ``x`` (m); shapes as in :func:`evaluate` with ``x``."""
    size, single, groups, pts, shape = _station_groups(curves, x, "x")
    _check_domain(pts[0] if single else pts, False, groups, single, size)
    out = np.full(pts.shape, np.nan)
    for rows, batch in groups:
        _by_blocks(batch, rows, pts, out, chunk, nodes, lambda table, r, v: arclength.stations(table, r, v, nodes))
    return out.reshape(shape)[()] if single else out


def _by_blocks(batch, rows, pts, out, chunk, nodes, work):
    """Apply ``work(table, row, values)`` over blocks of curves and chunks of their points."""
    group = pts[rows]
    n_pts = group.shape[1]
    step = max(1, chunk // max(n_pts, 1))
    target_rows = np.arange(out.shape[0])[rows]
    for c0 in range(0, len(batch), step):
        c1 = min(c0 + step, len(batch))
        table = _arc_table(batch, c0, c1, nodes)
        block = group[c0:c1]
        row = np.repeat(np.arange(c1 - c0), n_pts)
        flat = block.reshape(-1)
        result = np.empty(flat.size)
        for p0 in range(0, flat.size, chunk):
            p1 = min(p0 + chunk, flat.size)
            result[p0:p1] = work(table, row[p0:p1], flat[p0:p1])
        out[target_rows[c0:c1]] = result.reshape(block.shape)


def x_at_station(curves, stations, xtol: float = arclength.XTOL, nodes: int = arclength.NODES,
                 chunk: int = DEFAULT_CHUNK):
    r"""Abscissae (m) at arc lengths ``stations`` (m) from the start: the inverse of :func:`station`.

    Parameters
    ----------
    curves : TransitionCurve, sequence, CurveBatch or BatchDesign
    stations : array
        Shape ``(P,)`` (every curve) or ``(C, P)``; for a single curve any shape.
        Each must lie in [0, length] of its curve.
    xtol : float
        Accuracy in metres of the abscissae (the arc length itself is known to
        about 1e-14 relative).
    nodes : int
        Gauss–Legendre nodes for the arc length from a panel edge.

    Notes
    -----
    A table of panel edges (arc length by Gauss–Legendre on panels on which
    ``nodes`` and ``2 * nodes`` nodes agree to 1e-14) brackets each station;
    cubic Hermite interpolation of x(s) in the bracket starts a Newton iteration
    :math:`x \leftarrow x - (s(x) - s^*)/\sqrt{1 + y'^2}` that falls back to
    bisection whenever a step would leave the bracket.  It stops when the step
    is below ``xtol`` and Newton's error bound :math:`2 \max|y''|\, d^2` for a
    step of size d is too.
    """
    xtol = positive("xtol", xtol, "m", unit_with_value=True)
    size, single, groups, pts, shape = _station_groups(curves, stations, "station")
    total = np.atleast_1d(lengths(curves))
    over = pts > total[:, None] * (1.0 + 4 * np.finfo(float).eps)
    under = pts < 0
    if np.any(over | under):
        i, j = np.argwhere(over | under)[0]
        where = "" if single else f" of curve {i}"
        raise DomainError(f"station = {float(pts[i, j])!r} m is outside the curve's length [0, {float(total[i])!r}] m{where}")
    out = np.full(pts.shape, np.nan)
    for rows, batch in groups:
        def work(table, row, values):
            return arclength.invert(table, row, values, xtol, nodes)
        _by_blocks(batch, rows, pts, out, chunk, nodes, work)
    return out.reshape(shape)[()] if single else out


def point_at_station(curves, stations, xtol: float = arclength.XTOL, nodes: int = arclength.NODES,
                     chunk: int = DEFAULT_CHUNK):
    """Points ``(…, 2)`` (x, y in metres) at arc lengths ``stations`` (m) from the start."""
    x = np.asarray(x_at_station(curves, stations, xtol, nodes, chunk))
    size, single, groups = _as_groups(curves)
    if single:
        y = evaluate(curves, x, quantities=("y",), chunk=chunk)["y"]
    else:
        y = np.full(x.shape, np.nan)
        ok = ~np.isnan(x).any(axis=1)
        y_ok = evaluate(curves, np.where(np.isnan(x), 0.0, x), quantities=("y",), chunk=chunk)["y"]
        y[ok] = y_ok[ok]
    return np.stack([x, y], axis=-1)


# =====================================================================
# Where |z| and |κ| are largest
# =====================================================================
# The shape analysis runs on the piecewise store, block by block: the one algorithm of easement.piecewise,
# which the single curve runs too (a TransitionCurve is its one-row case).
#: Curves whose store is built at once by the extrema functions (a few kB each).
EXTREMA_BLOCK = 1024


def _extremes(curves, name: str, speed=None):
    """``single, (x, value)`` at the largest |κ| (``name`` "curvature") or |z| ("z") of each curve, ``(C,)``."""
    size, single, groups = _as_groups(curves)
    x_out, v_out = np.full(size, np.nan), np.full(size, np.nan)
    for rows, batch in groups:
        targets = np.arange(size)[rows]
        for c0 in range(0, len(batch), EXTREMA_BLOCK):
            c1 = min(c0 + EXTREMA_BLOCK, len(batch))
            pieces = batch._pieces(c0, c1)
            if name == "z":
                x, v = piecewise.max_abs_z(pieces, speed)
            else:
                x, v = piecewise.max_abs_curvature(pieces)
            x_out[targets[c0:c1]], v_out[targets[c0:c1]] = x, v
    return single, (x_out, v_out)


def max_abs_z(curves, speed: float, chunk: int = DEFAULT_CHUNK):
    """``(x, z)``: where |z| (m/s³) is largest at speed v (m/s), and the signed z there.

    Arrays ``(C,)`` (floats for a single curve), NaN for failed rows; the same
    algorithm as :meth:`TransitionCurve.max_abs_z <easement.curves.TransitionCurve.max_abs_z>`
    (:func:`easement.piecewise.max_abs_z`).  ``chunk`` is accepted for compatibility.
    """
    single, (x, z) = _extremes(curves, "z", _speed(speed))
    return _per_row(x, single), _per_row(z, single)


def max_abs_curvature(curves, chunk: int = DEFAULT_CHUNK):
    """``(x, κ)``: where |κ| (1/m) is largest, and the signed κ there (arrays ``(C,)`` or floats;
    :func:`easement.piecewise.max_abs_curvature`)."""
    single, (x, k) = _extremes(curves, "curvature")
    return _per_row(x, single), _per_row(k, single)


def min_abs_radius(curves, chunk: int = DEFAULT_CHUNK):
    """``(x, R)``: where |R| (m) is smallest, and the signed radius R = 1/κ there (``inf`` for a straight curve)."""
    x, k = max_abs_curvature(curves, chunk)
    return x, geometry.radius(k)


class Analysis(NamedTuple):
    """What :func:`analyze` returns: values at the points, and per-curve figures.

    ``values`` maps each quantity to an array ``(C, P)`` (``x.shape`` for a
    single curve); ``length`` is in metres, ``max_abs_z`` is ``(x, z)`` (m,
    m/s³), ``max_abs_curvature`` is ``(x, κ)`` (m, 1/m) and ``min_abs_radius``
    is ``(x, R)`` (m, m).
    """

    values: dict
    length: object
    max_abs_z: tuple
    max_abs_curvature: tuple
    min_abs_radius: tuple


def analyze(curves, x=None, *, t=None, speed: float, quantities=QUANTITIES, chunk: int = DEFAULT_CHUNK) -> Analysis:
    """Everything a design check needs in one call: :func:`evaluate`, :func:`lengths` and the extremes.

    >>> from easement.reference import example_conditions
    >>> from easement import design as design_one
    >>> curve = design_one(example_conditions("c"))
    >>> a = analyze(curve, t=np.linspace(0, 1, 200), speed=120 / 3.6)
    >>> a.values["curvature"].shape, round(a.length, 3)
    ((200,), 565.395)
    """
    if t is not None and isinstance(curves, TransitionCurve):
        x, t = np.asarray(t, dtype=float) * curves.delta, None
    curves = _as_groups(curves)
    values = evaluate(curves, x, t=t, quantities=quantities, speed=speed, chunk=chunk)
    zx, zv = max_abs_z(curves, speed)
    kx, kv = max_abs_curvature(curves)
    return Analysis(values, lengths(curves, chunk=chunk), (zx, zv), (kx, kv), (kx, geometry.radius(kv)))
