r"""Survey points → alignment: the steps of one fit, and its result.

:func:`fit_chain` fits one stretch of ordered points (the whole of a short
route, or one window of a long one, :mod:`easement.fitting.windows`): the
curvature diagram (:mod:`~easement.fitting.curvature`), its segmentation
(:mod:`~easement.fitting.segment`), the joint least squares (on at most
``max_fit_points`` of the points, every k-th, where there are more: a window
of 3 km at 0.25 m has 12,000, and 4,000 fix its dozen elements as well within
the noise; every point's offset is then taken on the fitted chain), the splitting of
transitions through κ = 0 and the pruning (:mod:`~easement.fitting.solve`); with ``family="best"`` once per family of
:data:`~easement.fitting.model.FIT_FAMILIES`, keeping the one of least cost
unless an earlier family of that tuple (the clothoid first) is within
:data:`FAMILY_TOLERANCE` of it.  The cost compared is the robust cost plus
the price of the chain's parameters (``penalty`` · log n · f² each, the
pruning's price): a family that needs more elements for the same points
(a clothoid fitted to a G3 transition takes three transitions for it) pays for
them, and a near tie goes to the more common family.

A graph family (:data:`~easement.fitting.model.GRAPH_FAMILIES`: the paper's
polynomials, the cubic parabolas) starts from the clothoid's layout of its
pieces' levels and the diagram's start heading (not the heading least squares:
it takes a graph transition's turn, atan(CΔ/R), for a clothoid's, L/(2R), and
on a steep curve moved the levels too far for the least squares to come back
within its evaluations), with every transition of
the segmentation through κ = 0 split there (its transitions run between a
straight and an arc); a fitted chain that still holds a transition between two
curvatures (a compound curve) is refused for that family
(:func:`~easement.fitting.model.graph_fault`): a :class:`FitError` naming
``family``, and with ``"best"`` the family is passed over.

:class:`FitResult` holds the fitted alignment as element descriptions
(:class:`~easement.alignment.chain.LineSegment`, ``ArcSegment``,
``TransitionSegment``) from a start point and bearing — what
:meth:`HorizontalAlignment.from_elements
<easement.alignment.horizontal.HorizontalAlignment.from_elements>` takes —,
each point's station and signed offset (+ left), and the residuals.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import EasementError
from ..values import readonly
from . import curvature
from .model import (ARC, FIT_FAMILIES, GRAPH_FAMILIES, LAW_FAMILIES, LINE, TRANSITION, arc_lengths, arc_stations,
                    element_curvatures, evaluate, graph_fault, zero_levels)
from .segment import classify
from .solve import Chain, FitSettings, initial, parameter_price, pieces_of, prune, solve, split

__all__ = ["FitResult", "FitError", "fit_chain", "thinned", "result_of", "FAMILY_TOLERANCE", "FAMILY_CHOICES",
           "END_TOLERANCE", "OFFSET_TOLERANCE"]

#: "best" keeps an earlier family unless a later one lowers the priced cost by more than this fraction.
FAMILY_TOLERANCE = 0.02
#: A fitted chain starts and ends within this distance (m) of the first and last points' feet, or is refused.
END_TOLERANCE = 0.5
#: A fitted chain's median |offset| from its points is at most this many times their noise σ (plus 1 mm), or refused.
OFFSET_TOLERANCE = 3.0
#: The ``family`` values a fit takes.
FAMILY_CHOICES = FIT_FAMILIES + ("best",)


class FitError(EasementError):
    """A fit that cannot be made (too few points, no element in a window overlap, a bad option)."""


@dataclass(frozen=True, eq=False)
class FitResult:
    """A fitted alignment and its residuals.

    Attributes
    ----------
    start : (float, float)
        Start point (easting, northing), m.
    bearing : float
        Start bearing, degrees clockwise from grid north.
    segments : tuple
        ``LineSegment``, ``ArcSegment``, ``TransitionSegment`` in order.
    family : str
        The transitions' family.
    points : (n, 2) ndarray
        The survey points in route order (repeats dropped).
    station, offset : (n,) ndarray
        Each point's station (m from the start) and signed offset (m, + left).
    element : (n,) ndarray
        The index of the element each point's foot lies on.
    noise : float
        The noise σ estimated from the points, m.
    window : float
        The smoothing window of the curvature diagram, m.
    diagram_station, diagram_curvature : ndarray
        The estimated curvature diagram (for the figure).
    notes : tuple of str
        What the fit did that a user should know (reordered points, repeats dropped, outliers).
    """

    start: tuple
    bearing: float
    segments: tuple
    family: str
    points: np.ndarray
    station: np.ndarray
    offset: np.ndarray
    element: np.ndarray
    noise: float
    window: float
    diagram_station: np.ndarray
    diagram_curvature: np.ndarray
    notes: tuple = ()

    def alignment(self, start_station: float = 0.0):
        """The fitted :class:`~easement.alignment.horizontal.HorizontalAlignment`."""
        from ..alignment.horizontal import HorizontalAlignment

        return HorizontalAlignment.from_elements(self.start, self.bearing, self.segments, start_station)

    @property
    def rms(self) -> float:
        """The RMS of the offsets, m."""
        return float(np.sqrt(np.mean(self.offset**2)))

    @property
    def max_offset(self) -> float:
        """The largest |offset|, m."""
        return float(np.max(np.abs(self.offset)))

    def element_residuals(self) -> list[dict]:
        """Per element: ``index``, ``points``, ``rms`` and ``max`` of the offsets of the points on it (m)."""
        out = []
        for i in range(len(self.segments)):
            e = self.offset[self.element == i]
            out.append({"index": i, "points": int(e.size), "rms": float(np.sqrt(np.mean(e**2))) if e.size else None,
                        "max": float(np.max(np.abs(e))) if e.size else None})
        return out

    def outliers(self, sigmas: float = 6.0) -> np.ndarray:
        """Points whose |offset| exceeds ``sigmas`` times the robust scale of the offsets (1.4826 MAD)."""
        scale = 1.4826 * float(np.median(np.abs(self.offset - np.median(self.offset))))
        return np.abs(self.offset) > sigmas * max(scale, 1e-4)


def _pieces(diagram, settings: FitSettings):
    pieces = classify(diagram.station, diagram.curvature, diagram.curvature_noise, diagram.window,
                      penalty=settings.penalty)
    if not pieces:
        raise FitError("the curvature diagram gave no element", field="points")
    pieces[0] = replace(pieces[0], start=0.0)
    pieces[-1] = replace(pieces[-1], end=float(diagram.station[-1]))
    return pieces


def _graph_pieces(pieces: list) -> list:
    """The segmentation's pieces as a graph family takes them: consecutive transitions whose curvature runs one way
    through a nonzero joint merged into one, then every transition whose curvature changes sign split where it
    passes 0 (each of a graph family's transitions runs between a straight and an arc)."""
    merged = []
    for piece in pieces:
        last = merged[-1] if merged else None
        if last is not None and piece.kind == last.kind == TRANSITION and last.end_curvature != 0.0 and \
                (last.end_curvature - last.start_curvature) * (piece.end_curvature - piece.start_curvature) > 0:
            merged[-1] = replace(last, end=piece.end, end_curvature=piece.end_curvature)
        else:
            merged.append(piece)
    out = []
    for piece in merged:
        k0, k1 = piece.start_curvature, piece.end_curvature
        if piece.kind == TRANSITION and k0 * k1 < 0.0:
            at = piece.start + (piece.end - piece.start) * k0 / (k0 - k1)
            out += [replace(piece, end=at, end_curvature=0.0), replace(piece, start=at, start_curvature=0.0)]
        else:
            out.append(piece)
    return out


def _straighten(chain: Chain, q: np.ndarray, sigma: float, settings: FitSettings) -> Chain:
    """A graph family's chain with each transition between two levels held at 0 (a straight) fitted again as a line,
    merged with the lines beside it; the chain itself where there is none."""
    pieces = pieces_of(chain)
    if not any(p.kind == TRANSITION and p.start_curvature == p.end_curvature == 0.0 for p in pieces):
        return chain
    lines = []
    for piece in pieces:
        if piece.kind == TRANSITION and piece.start_curvature == piece.end_curvature == 0.0:
            piece = replace(piece, kind=LINE)
        if lines and piece.kind == lines[-1].kind == LINE:
            lines[-1] = replace(lines[-1], end=piece.end)
        else:
            lines.append(piece)
    start = chain.base + chain.x[0] * chain.normal
    layout, x0, base, normal = initial(lines, chain.layout.family, start, float(chain.x[1]))
    return solve(layout, x0, base, normal, q, chain.station, sigma, settings)


def _score(chain: Chain, count: int, settings: FitSettings) -> float:
    """The cost with the price of its parameters (those that move the chain), as :func:`~.solve.prune` prices them:
    "best" compares chains of different families, which may have found different numbers of elements."""
    price = parameter_price(settings, count, chain.scale)
    return chain.cost + price * (chain.layout.parameter_count - len(zero_levels(chain.layout)))


def thinned(count: int, most: int) -> np.ndarray:
    """The indices of the points of a stretch of ``count`` the least squares takes: all of them up to ``most``,
    else every k-th (k = ⌈count / most⌉) and the last (the chain ends at the last point's foot: without it, it
    would stop up to k − 1 point spacings short, and be refused)."""
    every = max(1, int(np.ceil(count / most)))
    index = np.arange(0, count, every)
    return index if count == 0 or index[-1] == count - 1 else np.append(index, count - 1)


def fit_chain(q: np.ndarray, settings: FitSettings = FitSettings(), *, diagram=None) -> Chain:
    """The fitted chain of ordered points ``q`` (n, 2) (see the module's text)."""
    diagram = curvature.estimate(q, window=settings.window) if diagram is None else diagram
    pieces = _pieces(diagram, settings)
    chosen = thinned(len(q), settings.max_fit_points)
    q_all, s_all = q, diagram.point_station
    q, s0 = q[chosen], diagram.point_station[chosen]
    families = FIT_FAMILIES if settings.family == "best" else (settings.family,)
    if not any(p.kind == TRANSITION for p in pieces):
        families = families[:1]
    best, best_score, refused = None, math.inf, None
    for family in families:
        graph = family in GRAPH_FAMILIES
        # A graph family starts from its pieces' levels and the diagram's start heading, as its trials do
        # (solve.trial_start): the heading least squares takes a graph transition's heading as a clothoid's, which
        # turns by L/(2R) where a steep graph turns by atan(CΔ/R) (0.67 against 0.55 rad at Δ/R = 1.2), and moved
        # the level and the start heading so far (R 159 m for 150 m, 1.1°) that 200 evaluations did not reach the
        # points (R = 150 m, transitions of 200 m: RMS 0.98 m, boundaries 45 m off); from the pieces, to the noise.
        layout, x0, base, normal = initial(_graph_pieces(pieces) if graph else pieces, "clothoid" if graph else family,
                                           diagram.point[0], float(diagram.heading[0]),
                                           None if graph else (diagram.station, diagram.heading))
        layout = replace(layout, family=family)
        try:
            chain = solve(layout, x0, base, normal, q, s0, diagram.noise, settings)
            chain = prune(split(chain, q, diagram.noise, settings), q, diagram.noise, settings)
            if graph:
                chain = _straighten(chain, q, diagram.noise, settings)
        except EasementError as error:  # a graph transition the family cannot design (model._forward_graph)
            if error.field != "family":
                raise
            refused = refused or error  # with "best", the family is passed over
            continue
        fault = graph_fault(chain.layout, chain.x)
        if fault is not None:
            refused = refused or FitError(f"family = {family!r}: {fault}; fit it with a curvature law (valid: "
                                          f"{', '.join(LAW_FAMILIES)} or best)", field="family", value=family)
            continue
        score = _score(chain, len(q), settings)
        if best is None or score < best_score - FAMILY_TOLERANCE * abs(best_score):
            best, best_score = chain, score
    if best is None:
        raise refused
    if len(chosen) < len(q_all):  # every point's foot and offset on the chain fitted to the thinned points
        s, e, _, _, _ = best.project(q_all, np.interp(s_all, s0, best.station))
        best = Chain(best.layout, best.x, best.base, best.normal, s, e, best.cost, best.scale)
    return best


def _segments(chain: Chain):
    """The chain's element descriptions; a graph transition by its arc length, with its family, case and form."""
    from ..alignment.chain import ArcSegment, LineSegment, TransitionSegment

    lengths = arc_lengths(chain.layout, chain.x)
    k0, k1 = element_curvatures(chain.layout, chain.x)
    graph = GRAPH_FAMILIES.get(chain.layout.family)
    family, options = (chain.layout.family, {}) if graph is None else (graph.family, graph.options)
    out = []
    for i, kind in enumerate(chain.layout.kinds):
        length = float(lengths[i])
        if kind == LINE or (kind == TRANSITION and k0[i] == k1[i] == 0.0):  # a graph's transition between two
            out.append(LineSegment(length))  # levels held at 0 is a straight
        elif kind == ARC:
            out.append(ArcSegment(1.0 / float(k0[i]), length))
        else:
            radius = [math.inf if k == 0.0 else 1.0 / float(k) for k in (k0[i], k1[i])]
            out.append(TransitionSegment(family, length, start_radius=radius[0], end_radius=radius[1], **options))
    return tuple(out)


def _check_ends(chain: Chain, s: np.ndarray) -> None:
    """Refuse a chain that does not start at the first point's foot and end at the last's (within END_TOLERANCE)."""
    total = float(np.sum(chain.layout.lengths(chain.x)))
    first, last = float(np.min(s)), float(np.max(s))
    for name, point, gap in (("start", "first", first), ("end", "last", total - last)):
        if not abs(gap) <= END_TOLERANCE:  # gap > 0: the chain runs on beyond the point's foot; < 0: it stops short
            side = "beyond" if gap > 0 else "short of"
            raise FitError(f"the fitted chain's {name} is {abs(gap):.3f} m {side} the {point} point's foot "
                           f"(valid: within {END_TOLERANCE} m of it)", field="points")


def _check_offsets(offset: np.ndarray, noise: float, family: str) -> None:
    """Refuse a chain that does not lie on its points: a median |offset| above :data:`OFFSET_TOLERANCE` times the
    points' noise σ (plus 1 mm).  A chain fitted to its points has a median |offset| of about 0.67 σ (of a Gaussian),
    and more only by what the family cannot follow; one that stalled away from them (seen, before 2026-12-18: a
    steep case-d curve fitted at an RMS of metres, and returned) is no answer."""
    median = float(np.median(np.abs(offset)))
    if not median <= OFFSET_TOLERANCE * noise + 1e-3:
        raise FitError(f"family = {family!r}: the fitted chain's median offset from the points is {median:.3g} m, "
                       f"{median / max(noise, 1e-12):.3g} times their noise of {noise:.3g} m (valid: at most "
                       f"{OFFSET_TOLERANCE:g} times it, plus 1 mm): the fit did not settle on the points; try another "
                       f"family, --penalty or --window-length", field="family", value=family)


def result_of(chain: Chain, q: np.ndarray, diagram, notes=()) -> FitResult:
    """The :class:`FitResult` of a chain over its points (the start moved back to the first point's foot)."""
    from ..units import bearing_from_direction

    x = chain.x.copy()
    station = chain.station.copy()
    first = float(np.min(station))
    if first != 0.0 and chain.layout.kinds[0] != TRANSITION:  # a line or arc begins at the first point's foot
        point, direction, _, _ = evaluate(chain.layout, x, chain.base, chain.normal, np.array([first]))
        x[2] -= first
        base, x[0], x[1] = point[0], 0.0, float(direction[0])
        station -= first
    else:
        base, x[0] = chain.base + x[0] * chain.normal, 0.0
    from .model import Layout  # noqa: F401  (the layout is kept)

    fitted = Chain(chain.layout, x, np.asarray(base), np.array([-math.sin(x[1]), math.cos(x[1])]), station,
                   chain.offset, chain.cost, chain.scale)
    if x[2] <= 0.0:
        raise FitError("the fitted chain's first element has no length left", field="points")
    s, e, _, _, where = fitted.project(q, station)
    _check_ends(fitted, s)
    _check_offsets(e, float(diagram.noise), chain.layout.family)
    bearing = float(bearing_from_direction(x[1]))
    s = arc_stations(fitted.layout, fitted.x, s)  # the model's stations as the alignment's (graph transitions)
    return FitResult((float(base[0]), float(base[1])), bearing, _segments(fitted), chain.layout.family,
                     readonly(q), readonly(s), readonly(e), readonly(where), float(diagram.noise),
                     float(diagram.window), readonly(diagram.station), readonly(diagram.curvature), tuple(notes))
