r"""The joint nonlinear least squares of a whole element chain over its survey points.

From the pieces of the segmentation (:mod:`easement.fitting.segment`),
:func:`initial` builds the :class:`~easement.fitting.model.Layout` and the
starting parameters: the start point from the smoothed path, each piece's
length, and the start direction and curvature levels that fit the smoothed
path's heading best (linear least squares: the heading is linear in them).  :func:`solve` then minimises

    Σ_i ρ( e_i(x)² / f² ) f²,      e_i the signed offset of point i from the chain,

with ``scipy.optimize.least_squares`` (trust-region reflective, the
Jacobian of :func:`easement.fitting.model.jacobian`, ``x_scale="jac"``):
ρ is the ``loss`` (default ``"soft_l1"``, robust: an outlier of 10 f weighs
like one of about 4.5 f; ``"linear"`` is plain least squares) and ``f``
(``f_scale``) is 3 σ, σ the noise estimated from the points.  The bounds hold
every transition at least ``min_transition_length`` long, every line and arc
at least ``min_element_length`` (and none longer than twice the stretch), and every curvature level within
±1/``min_radius``.  A last line or arc continues itself past its end, so its
length moves no offset: it is no parameter, and is set after the solve so that
the chain ends at the last point's foot (a last transition's length is fitted).

:func:`prune` then tries to drop each element that sits on its length bound
(an arc squeezed between two transitions, a transition where the route has a
direct arc joint, a piece the segmentation split too finely), to merge
transitions that are one, and to make a line of a transition whose curvature
is a line's at both ends (below :data:`~easement.fitting.segment.LINE_CURVATURE`:
a line the segmentation took for a ramp through κ = 0 between two curves): the smaller
chain is refitted, and kept when its cost is at most the old one plus the
price of the parameters it drops (``penalty`` · log n · f² a parameter; the
same BIC-like rule as the segmentation).  :func:`split` does the reverse
for a transition whose curvature runs through 0 (a reverse curve's S): two
transitions meeting at a free curvature, and for two transitions meeting at
a curvature (a curve the segmentation saw without its arc): an arc between
them, and for an arc that meets a line directly: a transition between them
(one the segmentation did not see: a flat curve's at 5 cm); each kept when
the cost falls by more than the price of two parameters.

A trial starts from :func:`trial_start`: the chain's own start point, its
pieces' lengths, and the start direction and levels that fit the chain's own
heading best (the heading least squares of :func:`initial`, against the chain
rather than the diagram), so that it begins where the chain is and not where
its changed levels would turn it.  Every run stops once it stalls (the cost
down by less than :data:`STALL_FRACTION` of a parameter's price over
:data:`STALL_ITERATIONS` iterations).  :func:`prune` also tries a transition
whose curvature hardly changes (:data:`ARC_CHANGE`) as an arc at its mean (a
curve's arc that the segmentation saw as a ramp between two transitions).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import EasementError
from .model import ARC, LAW_FAMILIES, LINE, TRANSITION, Layout, evaluate, jacobian, project
from .parallel import one_blas_thread
from .segment import LINE_CURVATURE, Piece

__all__ = ["Chain", "FitSettings", "initial", "heading_basis", "solve", "prune", "split", "pieces_of", "trial_start",
           "parameter_price", "DEFAULT_LOSS"]

DEFAULT_LOSS = "soft_l1"


@dataclass(frozen=True)
class FitSettings:
    """The options of a fit (the command line's flags; see docs/fitting.md).

    ``family``: a key of :data:`easement.fitting.model.FIT_FAMILIES` or ``"best"``;
    ``min_radius``, ``min_transition_length``, ``min_element_length``: bounds (m);
    ``penalty``: the price of a piece or parameter (segmentation and pruning);
    ``loss``: a ``least_squares`` loss; ``window``: the smoothing window (m, None: from the noise);
    ``max_iterations``: function evaluations of one least-squares run; ``max_fit_points``: the most points of one
    stretch the least squares takes (every k-th point beyond).
    """

    family: str = "clothoid"
    min_radius: float = 50.0
    min_transition_length: float = 10.0
    min_element_length: float = 1.0
    penalty: float = 4.0
    loss: str = DEFAULT_LOSS
    window: float | None = None
    max_iterations: int = 200
    max_fit_points: int = 4000


@dataclass(frozen=True, eq=False)
class Chain:
    """A fitted chain: its layout, parameters, frame, and the points' feet and offsets."""

    layout: Layout
    x: np.ndarray
    base: np.ndarray
    normal: np.ndarray
    station: np.ndarray  # each point's foot (chain station, m)
    offset: np.ndarray  # each point's signed offset (m, + left)
    cost: float  # the robust cost (m²)
    scale: float  # f (m)

    def project(self, q: np.ndarray, s: np.ndarray):
        return project(self.layout, self.x, self.base, self.normal, q, s)


def _levels(pieces: list[Piece]):
    """start_level, end_level, level_kind and initial level values of the pieces."""
    start, end, kinds, values = [], [], [], []
    current = -1  # the level the next element starts with
    for n, piece in enumerate(pieces):
        if piece.kind == LINE:
            start.append(-1), end.append(-1)
            current = -1
        elif piece.kind == ARC:
            kinds.append(ARC), values.append(piece.start_curvature)
            start.append(len(values) - 1), end.append(len(values) - 1)
            current = len(values) - 1
        else:
            if n == 0:  # an open start: its own level
                kinds.append("apex"), values.append(piece.start_curvature)
                current = len(values) - 1
            start.append(current)
            after = pieces[n + 1] if n + 1 < len(pieces) else None
            if after is None or after.kind == TRANSITION:
                kinds.append("apex"), values.append(piece.end_curvature)
                end.append(len(values) - 1)
                current = len(values) - 1
            elif after.kind == LINE:
                end.append(-1)
            else:
                end.append(len(values))  # the arc after it, appended next
    return tuple(start), tuple(end), tuple(kinds), values


def heading_basis(layout: Layout, lengths: np.ndarray, s: np.ndarray) -> np.ndarray:
    """The chain's heading at stations ``s`` is ``θ0 + B @ levels``: ``B`` (len(s), levels), for given lengths.

    θ is linear in the levels: a line turns by 0, an arc by κL, a transition by
    κ0 (s − L F(t)) + κ1 L F(t) up to s (F = ∫ f, t = s/L; all of it: (κ0 + κ1) L/2).
    """
    from ..kernels.spiral import law

    starts = np.concatenate([[0.0], np.cumsum(lengths)])
    basis = np.zeros((len(s), len(layout.level_kind) + 1))  # the last column collects level -1 (zero): dropped
    where = np.clip(np.searchsorted(starts, s, side="right") - 1, 0, layout.size - 1)
    for i, kind in enumerate(layout.kinds):
        length = float(lengths[i])
        local = np.clip(s - starts[i], 0.0, length)
        local = np.where(where > i, length, np.where(where == i, local, 0.0))
        a, b = layout.start_level[i], layout.end_level[i]
        if kind == ARC:
            basis[:, a] += local
        elif kind == TRANSITION:
            part = length * law(layout.family, local / length, -1)
            basis[:, a] += local - part
            basis[:, b] += part
    return basis[:, :-1]


def initial(pieces: list[Piece], family: str, start_point: np.ndarray, start_direction: float,
            heading: tuple | None = None):
    """``(layout, x0, base, normal)`` of the chain of ``pieces`` starting at ``start_point`` (m) in ``start_direction``.

    With ``heading = (s, θ)`` (a diagram's stations and headings), the start
    direction and the levels are the linear least squares of the chain's
    heading against θ for the pieces' lengths (:func:`heading_basis`): a
    first guess whose heading follows the route's over the whole stretch, so
    its positions do not drift away from the points.
    """
    start, end, kinds, values = _levels(pieces)
    layout = Layout(tuple(p.kind for p in pieces), family, start, end, kinds)
    lengths = [p.end - p.start for p in pieces]
    if heading is not None and values:
        s, theta = (np.asarray(v, dtype=float) for v in heading)
        matrix = np.column_stack([np.ones(len(s)), heading_basis(layout, np.asarray(lengths), s)])
        solution = np.linalg.lstsq(matrix, theta, rcond=None)[0]
        if np.all(np.isfinite(solution)):
            start_direction, values = float(solution[0]), list(solution[1:])
    x0 = np.concatenate([[0.0, start_direction], lengths, values])
    normal = np.array([-math.sin(start_direction), math.cos(start_direction)])
    return layout, x0, np.asarray(start_point, dtype=float), normal


def _bounds(layout: Layout, settings: FitSettings, fixed: dict, span: float):
    count = layout.parameter_count
    lo, hi = np.full(count, -np.inf), np.full(count, np.inf)
    for i, kind in enumerate(layout.kinds):
        lo[2 + i] = settings.min_transition_length if kind == TRANSITION else settings.min_element_length
        hi[2 + i] = span
    limit = 1.0 / settings.min_radius
    base = 2 + layout.size
    lo[base:], hi[base:] = -limit, limit
    free = np.array([j not in fixed for j in range(count)])
    return lo, hi, free


def parameter_price(settings: FitSettings, count: int, scale: float) -> float:
    """The price of one parameter (m²): ``penalty`` · log n · f² / 9 for n points and f = ``scale`` = 3σ (m): what a
    change of the model must gain (or may lose) per parameter it adds (drops), as the segmentation prices a piece."""
    return settings.penalty * math.log(max(count, 2)) * scale**2 / 9.0


#: A least-squares run stops once its cost has fallen by less than :data:`STALL_FRACTION` of the price of one
#: parameter (:func:`parameter_price`) over its last :data:`STALL_ITERATIONS` iterations (a crawl along a nearly
#: flat valley: no choice of the model turns on what is left).
STALL_ITERATIONS = 10
STALL_FRACTION = 0.01


class _Progress:
    """The callback of one least-squares run: its cost at every iteration, and a stop once it stalls
    (:data:`STALL_ITERATIONS`)."""

    def __init__(self, price: float):
        self.price = price
        self.costs: list[float] = []

    def __call__(self, intermediate_result):
        cost = 2.0 * float(intermediate_result.cost)  # the chain's cost: least_squares' is half of it
        self.costs.append(cost)
        costs = self.costs
        if len(costs) > STALL_ITERATIONS and costs[-1 - STALL_ITERATIONS] - cost < STALL_FRACTION * self.price:
            raise StopIteration


def solve(layout: Layout, x0: np.ndarray, base: np.ndarray, normal: np.ndarray, q: np.ndarray, s0: np.ndarray,
          sigma: float, settings: FitSettings, fixed: dict | None = None) -> Chain:
    """The least-squares chain (see the module's text); ``fixed`` maps parameter indices to values kept.

    The run stops at ``settings.max_iterations`` evaluations, at scipy's tolerances, or once it stalls
    (:data:`STALL_ITERATIONS`).
    """
    from scipy.optimize import least_squares

    fixed = dict(fixed or {})
    if layout.kinds[-1] != TRANSITION:  # a last line or arc extends itself: its length moves no offset (set below)
        fixed.setdefault(1 + layout.size, float(x0[1 + layout.size]))
    span = 2.0 * float(np.sum(layout.lengths(np.asarray(x0)))) + 100.0  # no element longer than twice the stretch
    lo, hi, free = _bounds(layout, settings, fixed, span)
    x = np.array(x0, dtype=float)
    for j, v in fixed.items():
        x[j] = v
    margin = 1e-9 * np.maximum(1.0, np.abs(np.where(np.isfinite(lo), lo, 0.0)))
    x = np.where(free, np.minimum(np.maximum(x, lo + margin), hi - margin), x)
    scale = 3.0 * max(sigma, 1e-4)
    # Newton's method for the feet starts from the feet of the last accepted iterate (the least squares takes the
    # Jacobian there, and only there), not from those of the last trial: a rejected trial with a wild curvature can
    # leave the far points' feet a lap further round the last arc, which continues itself past its end (the same
    # points, so the same offsets), and the least squares then settles there with a Jacobian of the wrong lap (seen:
    # the last arc 52 km long, a median offset of decimetres; tests/fitting/test_windows.py).  The chain returned is
    # projected from the feet of its own evaluation.
    state = {"s": np.asarray(s0, dtype=float).copy()}
    state["accepted"] = state["s"]
    feet: dict = {}  # the feet of the last few evaluations, by their parameters

    def full(z):
        y = x.copy()
        y[free] = z
        return y

    def residual(z):
        y = full(z)
        try:
            s, e, points, direction, where = project(layout, y, base, normal, q, state["accepted"])
        except EasementError as error:  # a graph transition its family cannot design (model._forward_graph)
            if error.field != "family" or "at" not in state:
                raise  # the first guess itself: the caller passes the family or the trial over
            return np.full(len(q), np.inf)  # a trial step: the least squares steps back from it
        state.update(s=s, at=z.copy(), points=points, direction=direction, where=where)
        feet[z.tobytes()] = s
        while len(feet) > 4:
            del feet[next(iter(feet))]
        return e

    def jac(z):
        if "at" not in state or not np.array_equal(state["at"], z):
            residual(z)
        state["accepted"] = state["s"]
        y = full(z)
        return jacobian(layout, y, base, normal, state["s"], state["points"], state["direction"],
                        state["where"])[:, free]

    z0 = x[free]
    progress = _Progress(parameter_price(settings, len(q), scale))
    with one_blas_thread():  # the SVD of a tall, thin Jacobian: threads cost more CPU than they save
        result = least_squares(residual, z0, jac=jac, bounds=(lo[free], hi[free]), loss=settings.loss,
                               f_scale=scale, x_scale="jac", max_nfev=settings.max_iterations, method="trf",
                               ftol=1e-12, xtol=1e-10, gtol=1e-12, callback=progress)
    y = full(result.x)
    s, e, _, _, _ = project(layout, y, base, normal, q, feet.get(np.asarray(result.x).tobytes(), state["accepted"]))
    # The chain ends at the last point's foot: a last line or arc is cut or extended to it (a transition's length
    # is fitted).
    lengths = y[2:2 + layout.size]
    end = float(np.max(s))
    total = float(np.sum(lengths))
    if layout.kinds[-1] != TRANSITION:
        lengths[-1] = max(lengths[-1] + (end - total), settings.min_element_length)
    elif total - end > 0.5 and 1 + layout.size not in fixed:  # a last transition past the last foot: fix its length
        reach = max(float(lengths[-1]) + (end - total), settings.min_transition_length)
        return solve(layout, y, base, normal, q, s, sigma, settings, {**fixed, 1 + layout.size: reach})
    return Chain(layout, y, base, normal, s, e, float(2.0 * result.cost), scale)


def _trial(layout: Layout, x0: np.ndarray, base: np.ndarray, normal: np.ndarray, q: np.ndarray, s0: np.ndarray,
           sigma: float, settings: FitSettings) -> Chain | None:
    """A trial of :func:`split` or :func:`prune` solved, or None where its first guess holds a graph transition its
    family cannot design (:func:`solve` raises an error naming ``family``): such a trial is passed over."""
    try:
        return solve(layout, x0, base, normal, q, s0, sigma, settings)
    except EasementError as error:
        if error.field != "family":
            raise
        return None


def _drop(pieces: list[Piece], n: int) -> list[Piece] | None:
    """The pieces without piece ``n``, its length given to its neighbours; None if that is no valid chain."""
    if len(pieces) < 2:
        return None
    out = list(pieces)
    gone = out.pop(n)
    if n > 0 and n < len(out) + 0:
        before, after = out[n - 1], out[n] if n < len(out) else None
        half = 0.5 * (gone.end - gone.start)
        out[n - 1] = replace(before, end=before.end + half)
        if after is not None:
            out[n] = replace(after, start=after.start - half)
        else:
            out[n - 1] = replace(before, end=gone.end)
    elif n == 0:
        out[0] = replace(out[0], start=gone.start)
    else:
        out[-1] = replace(out[-1], end=gone.end)
    return _merge_alike(out)


def _merge_alike(pieces: list[Piece]) -> list[Piece]:
    """Neighbours of one kind joined: two lines; two arcs of a similar level (their length-weighted level)."""
    merged = []
    for piece in pieces:
        if merged and piece.kind == merged[-1].kind == LINE:
            merged[-1] = replace(merged[-1], end=piece.end)
        elif merged and piece.kind == merged[-1].kind == ARC and \
                piece.start_curvature * merged[-1].start_curvature > 0:
            last = merged[-1]
            w0, w1 = last.end - last.start, piece.end - piece.start
            level = (last.start_curvature * w0 + piece.start_curvature * w1) / (w0 + w1)
            merged[-1] = Piece(ARC, last.start, piece.end, level, level)
        else:
            merged.append(piece)
    return merged


def pieces_of(chain: Chain) -> list[Piece]:
    """The chain as pieces (kind, stations, curvatures): what :func:`initial` takes back."""
    from .model import element_curvatures

    lengths = chain.layout.lengths(chain.x)
    starts = np.concatenate([[0.0], np.cumsum(lengths)])
    k0, k1 = element_curvatures(chain.layout, chain.x)
    return [Piece(kind, float(starts[i]), float(starts[i + 1]), float(k0[i]), float(k1[i]))
            for i, kind in enumerate(chain.layout.kinds)]


#: The stations of a chain's own heading that a trial's first guess is fitted to (:func:`trial_start`) are this far
#: apart (m), at most :data:`HEADING_NODES` of them.
HEADING_SPACING = 2.0
HEADING_NODES = 4000


def trial_start(chain: Chain, pieces: list[Piece]):
    """``(layout, x0, base, normal)`` of a trial of :func:`split` or :func:`prune`: the chain of ``pieces`` from
    ``chain``'s start point, its start direction and levels the least squares of its heading against ``chain``'s own
    (:func:`initial` with ``heading=``).

    The trial's pieces are the chain's own but where the trial changes them, so the chain's heading is what the trial
    must follow: taking the pieces' levels as they stand (an arc put between two transitions shortens them and so
    turns the chain less; a transition merged from several turns otherwise than they did) left the heading off by
    milliradians, the points kilometres on metres off, and the least squares then ran to its limit of evaluations or
    stopped in a worse minimum.  A graph family's trial starts from its pieces as they stand: the heading least
    squares takes its transitions' heading as a clothoid's, which is right to first order only (a graph chain fitted
    to its own heading so is 0.3-0.5 m off its points; its own levels are not).
    """
    start = chain.base + chain.x[0] * chain.normal
    if chain.layout.family not in LAW_FAMILIES:  # a graph's heading is a clothoid's to first order only: its pieces'
        return initial(pieces, chain.layout.family, start, float(chain.x[1]))  # own levels follow it closer
    total = float(np.sum(chain.layout.lengths(chain.x)))
    s = np.linspace(0.0, total, int(min(HEADING_NODES, max(2, math.ceil(total / HEADING_SPACING) + 1))))
    _, direction, _, _ = evaluate(chain.layout, chain.x, chain.base, chain.normal, s)
    return initial(pieces, chain.layout.family, start, float(chain.x[1]), (s, direction))


def split(chain: Chain, q: np.ndarray, sigma: float, settings: FitSettings) -> Chain:
    """Split each transition through κ = 0 in two meeting at a free curvature, put an arc between two transitions
    meeting at a curvature, and a transition between an arc and a line that meet directly (a transition the
    segmentation did not see: a flat curve's at 5 cm noise), where the cost pays for it."""
    price = parameter_price(settings, len(q), chain.scale)
    for _ in range(chain.layout.size):
        pieces = pieces_of(chain)
        best, trials = None, []
        for n, piece in enumerate(pieces):
            if piece.kind != TRANSITION or piece.start_curvature * piece.end_curvature >= 0:
                continue
            at = piece.start + (piece.end - piece.start) * piece.start_curvature / (piece.start_curvature
                                                                                    - piece.end_curvature)
            if min(at - piece.start, piece.end - at) < settings.min_transition_length:
                continue
            trials.append(pieces[:n] + [replace(piece, end=at, end_curvature=0.0),
                                        replace(piece, start=at, start_curvature=0.0)] + pieces[n + 1:])
        for n in range(len(pieces) - 1):  # two transitions meeting at a curvature of one sign: an arc between?
            a, b = pieces[n], pieces[n + 1]
            if a.kind == b.kind == TRANSITION and a.end_curvature != 0.0 and a.start_curvature * a.end_curvature >= 0 \
                    and b.start_curvature * b.end_curvature >= 0:
                half = 0.25 * min(a.end - a.start, b.end - b.start)
                arc = Piece(ARC, a.end - half, b.start + half, a.end_curvature, a.end_curvature)
                trials.append(pieces[:n] + [replace(a, end=a.end - half), arc, replace(b, start=b.start + half)]
                              + pieces[n + 2:])
            elif {a.kind, b.kind} == {ARC, LINE}:  # an arc that meets a line directly: a transition between them?
                half = 0.25 * min(a.end - a.start, b.end - b.start)
                if 2.0 * half >= settings.min_transition_length:
                    ramp = Piece(TRANSITION, a.end - half, b.start + half, a.end_curvature, b.start_curvature)
                    trials.append(pieces[:n] + [replace(a, end=a.end - half), ramp,
                                                replace(b, start=b.start + half)] + pieces[n + 2:])
        for trial_pieces in trials:
            layout, x0, base, normal = trial_start(chain, trial_pieces)
            trial = _trial(layout, x0, base, normal, q, chain.station, sigma, settings)
            if trial is None:
                continue
            if trial.cost < chain.cost - 2 * price and (best is None or trial.cost < best.cost):
                best = trial
        if best is None:
            return chain
        chain = best
    return chain


#: :func:`prune` tries a transition whose curvature changes by less than this fraction of its larger end (both ends
#: of one sign, not both a line's: :data:`~easement.fitting.segment.LINE_CURVATURE`) as an arc.
ARC_CHANGE = 0.5


def prune(chain: Chain, q: np.ndarray, sigma: float, settings: FitSettings, rounds: int = 6) -> Chain:
    """Drop elements on their length bound, merge transitions that are one, make an arc of a transition whose
    curvature hardly changes and a line of one whose curvature is a line's, while the cost allows."""
    price = parameter_price(settings, len(q), chain.scale)
    for _ in range(rounds):
        lengths = chain.layout.lengths(chain.x)
        bound = [settings.min_transition_length if k == TRANSITION else settings.min_element_length
                 for k in chain.layout.kinds]
        current = pieces_of(chain)
        trials = [_drop(current, i) for i in range(chain.layout.size) if lengths[i] <= bound[i] * 1.05 + 0.05]
        for n, piece in enumerate(current):  # a transition whose curvature is a line's at both ends: a line
            if piece.kind == TRANSITION and max(abs(piece.start_curvature), abs(piece.end_curvature)) < LINE_CURVATURE:
                trials.append(_merge_alike(current[:n] + [Piece(LINE, piece.start, piece.end, 0.0, 0.0)]
                                           + current[n + 1:]))
        for n, piece in enumerate(current):  # a transition whose curvature hardly changes: an arc at its mean
            k0, k1 = piece.start_curvature, piece.end_curvature
            if piece.kind == TRANSITION and k0 * k1 > 0 and abs(k1 - k0) < ARC_CHANGE * max(abs(k0), abs(k1)) and \
                    max(abs(k0), abs(k1)) >= LINE_CURVATURE:  # (a line's curvature: tried as a line below)
                level = 0.5 * (k0 + k1)
                trials.append(_merge_alike(current[:n] + [Piece(ARC, piece.start, piece.end, level, level)]
                                           + current[n + 1:]))
        for n in range(len(current) - 1):  # transitions that are one: the curvature monotone through them all
            for m in range(n + 1, len(current)):
                a, b = current[m - 1], current[m]
                if not (a.kind == b.kind == TRANSITION and (a.end_curvature - a.start_curvature) *
                        (b.end_curvature - b.start_curvature) > 0):
                    break
                first = current[n]
                trials.append(current[:n] + [Piece(TRANSITION, first.start, b.end, first.start_curvature,
                                                   b.end_curvature)] + current[m + 1:])
        if not trials:
            return chain
        improved = None
        for pieces in trials:
            if not pieces:
                continue
            layout, x0, base, normal = trial_start(chain, pieces)
            dropped = chain.layout.parameter_count - layout.parameter_count
            trial = _trial(layout, x0, base, normal, q, chain.station, sigma, settings)
            if trial is None:
                continue
            if trial.cost <= chain.cost + max(dropped, 1) * price and (improved is None or trial.cost < improved.cost):
                improved = trial
        if improved is None:
            return chain
        chain = improved
    return chain
