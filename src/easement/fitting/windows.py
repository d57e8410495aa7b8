r"""Fitting a whole route: ordering, one stretch or overlapping windows fitted in parallel and joined.

:func:`fit_points` orders the points (:mod:`~easement.fitting.order`), drops
repeats, estimates the curvature diagram of the whole route once (O(n):
:mod:`~easement.fitting.curvature`), and then

* fits a route of at most 1.5 ``window_length`` m (chord length) as one
  stretch (:func:`~easement.fitting.fit.fit_chain`);
* splits a longer one into windows of ``window_length`` m (default
  :data:`WINDOW_LENGTH`) that overlap by ``window_overlap`` m (default
  :data:`WINDOW_OVERLAP`), each inner window edge moved off any transition
  (:func:`window_stations`), and fits every window on its own — the
  segmentation and the least squares, the costly part — serially or on Dask
  (:mod:`~easement.fitting.parallel`).

**Joining.** Window k − 1's chain is cut inside the overlap with window k, at
the middle of the longest stretch of one line or arc there (an element both
windows see whole).  Window k is then fitted again with its chain starting at
that point of the chain before it, in its direction, on the same line or arc
(the same curvature, fixed), from its own solution as the first guess (a few
iterations: the two agree within the noise there; a join whose refit does not
agree with the window's own fit is refused).  The joined chain is one
start point and bearing followed by every element, so the result is one
valid alignment, G1 everywhere and G2 at every transition, with no gap.  Each
join takes the one before it, so a route's joins run one after the other, each a
task of its own (:func:`_joined`) that starts as soon as its window is fitted;
a join costs about a quarter of a window's fit (a least squares from a close
first guess).  This assumes that every overlap holds a line or
an arc longer than :func:`join_floor` (``window_overlap`` / 100, at least 4
``min_element_length``: 6 m by default) — the longest one there is taken, however
short: a window boundary inside a run of short elements (an S-curve of
transitions with short lines between) is joined on one of those short lines, so
a valid route is not refused; only an overlap with no line or arc that long
at all ends in an error naming ``window_overlap``.

:func:`fit_routes` fits many routes (a network) in one session
(:func:`easement.fitting.parallel.session`): every window of every route, and
every route's chain of joins, are tasks of one pool, so on a cluster the joins
of one route run beside the windows and joins of the others, on the workers,
not on the caller's process.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import EasementError
from . import curvature
from .fit import FAMILY_CHOICES, FitError, FitResult, fit_chain, result_of, thinned
from .model import ARC, LINE, TRANSITION, element_curvatures, evaluate
from .order import drop_repeats, route_order
from .parallel import session
from .points import SurveyPoints
from .segment import Piece, classify
from .solve import Chain, FitSettings, initial, pieces_of, solve

__all__ = ["fit_points", "fit_routes", "prepare", "window_stations", "WINDOW_LENGTH", "WINDOW_OVERLAP", "EDGE_REACH",
           "ORDERS"]

#: Default window length and overlap, m.
WINDOW_LENGTH = 3000.0
WINDOW_OVERLAP = 600.0
#: The shortest window_length a fit takes, m, and the fewest points a window holds on average.
MIN_WINDOW_LENGTH = 100.0
MIN_WINDOW_POINTS = 8
#: How far (m) either side of a window edge the diagram is segmented to move the edge off a transition (at least
#: ``window_overlap``, at most half the step between windows; :func:`window_stations`): the longest transition of a
#: survey, 300 m, and the line or arc beyond it.
EDGE_REACH = 600.0
#: How points are ordered: ``auto`` (station column, else the file's order if it walks the route, else
#: along the spanning tree), ``input`` (as given), ``station``, ``route`` (always the spanning tree).
ORDERS = ("auto", "input", "station", "route")


def _check(settings: FitSettings, order: str, window_length: float, window_overlap: float) -> None:
    from ..validate import positive

    if not isinstance(settings, FitSettings):
        raise FitError(f"settings = {settings!r} must be a FitSettings", field="settings")
    if settings.family not in FAMILY_CHOICES:
        raise FitError(f"family = {settings.family!r} is not a family a fit takes; valid: "
                       f"{', '.join(FAMILY_CHOICES)}", field="family", value=settings.family)
    for name in ("min_radius", "min_transition_length", "min_element_length", "penalty"):
        positive(name, getattr(settings, name), "")
    for name, least in (("max_fit_points", 100), ("max_iterations", 10)):
        value = getattr(settings, name)
        if isinstance(value, bool) or not isinstance(value, int) or value < least:
            raise FitError(f"{name} = {value!r} must be a whole number >= {least}", field=name, value=value)
    if settings.window is not None:
        positive("window", settings.window, "m")
    if settings.loss not in ("linear", "soft_l1", "huber", "cauchy", "arctan"):
        raise FitError(f"loss = {settings.loss!r}; valid: linear, soft_l1, huber, cauchy, arctan", field="loss",
                       value=settings.loss)
    if order not in ORDERS:
        raise FitError(f"order = {order!r}; valid: {', '.join(ORDERS)}", field="order", value=order)
    positive("window_length", window_length, "m")
    if not window_length >= MIN_WINDOW_LENGTH:  # a window holds a few elements; the windows are few beside the points
        raise FitError(f"window_length = {window_length!r} m is too short (valid: at least {MIN_WINDOW_LENGTH:g} m)",
                       field="window_length", value=window_length)
    positive("window_overlap", window_overlap, "m")
    if window_overlap >= window_length / 2:
        raise FitError(f"window_overlap = {window_overlap!r} m must be less than half of window_length = "
                       f"{window_length!r} m", field="window_overlap", value=window_overlap)


@dataclass(frozen=True, eq=False)
class _Route:
    q: np.ndarray
    diagram: curvature.Diagram
    windows: list  # (first, last) point indices
    notes: tuple


def prepare(points, settings: FitSettings, order: str = "auto", window_length: float = WINDOW_LENGTH,
            window_overlap: float = WINDOW_OVERLAP) -> _Route:
    """Order, clean, estimate the diagram and cut the windows of one route (:func:`window_stations`)."""
    _check(settings, order, window_length, window_overlap)
    survey = points if isinstance(points, SurveyPoints) else SurveyPoints(np.asarray(points, dtype=float))
    xy, notes = np.asarray(survey.xy), []
    if order == "station" and survey.station is None:
        raise FitError(f"{survey.source}: order = 'station' but the points have no station column",
                       field="order", value=order)
    if order == "input":
        index = np.arange(len(xy))
    elif order == "route":
        index = route_order(xy, force=True)
    else:
        index = route_order(xy, survey.station)
    if not np.array_equal(index, np.arange(len(xy))):
        how = "by their station column" if survey.station is not None else "along their spanning tree"
        notes.append(f"points reordered {how} ({int(np.sum(index != np.arange(len(xy))))} moved)")
    xy = xy[index]
    keep = drop_repeats(xy)
    if not keep.all():
        notes.append(f"{int(np.sum(~keep))} repeated point(s) dropped")
    q = xy[keep]
    if len(q) < 8:
        raise FitError(f"{survey.source}: {len(q)} distinct points; a fit needs at least 8", field="points",
                       value=len(q))
    diagram = curvature.estimate(q, window=settings.window)
    if diagram.outliers.any():
        notes.append(f"{int(diagram.outliers.sum())} outlier(s) left out of the curvature diagram")
    s = diagram.point_station
    windows = [(int(np.searchsorted(s, lo)), int(np.searchsorted(s, hi, side="right")))
               for lo, hi in window_stations(diagram, settings, window_length, window_overlap)]
    return _Route(q, diagram, windows, tuple(notes))


def window_stations(diagram: curvature.Diagram, settings: FitSettings, window_length: float = WINDOW_LENGTH,
                    window_overlap: float = WINDOW_OVERLAP) -> list[tuple[float, float]]:
    """``[(start, end), ...]``: the windows of a route (stations of its curvature diagram, m), each inner edge off a
    transition.

    The windows are first laid out by station alone, ``window_length`` long and ``window_overlap`` apart from the end
    of one to the start of the next; a route of at most 1.5 ``window_length`` is one window.  Each inner edge (a
    window's start but the first's, its end but the last's: the route's own ends are no window edges) is then moved
    by :func:`_clear_edge` off any transition it falls in, looking :data:`EDGE_REACH` m either side (at least
    ``window_overlap``, at most half the step between windows, and an end at most ``window_length`` − 2
    ``window_overlap``) — a window's start only back, its end only on, so that every overlap stays at least
    ``window_overlap`` and the windows still cover the whole route; a start goes back no further than the end of
    the window before the one before (a join reaches only the window after it).

    Why: a window that opens or closes inside a transition has a part of it as its first or last element, fitted as
    an element of the family between a free curvature and its neighbour's.  For a graph family (the paper's
    polynomials, the cubic parabolas) that free end is held at κ = 0 where the other is an arc's, so the part is
    fitted as a whole transition from a straight, and for a curvature law other than the clothoid a part of a
    transition is no transition of that law between its end curvatures either (only the clothoid's part is exact).
    It is measurable: a 5 km Bloss route whose default edges (2,400 and 3,000 m) fall in the middle of the two
    200 m transitions of one curve (1 cm noise) was fitted with its boundaries up to 2.2 m off, that curve's radius
    0.064 % off and an RMS of 1.9 cm within 150 m of the edges; with the edges moved, 0.13 m, 0.007 % and 0.99 cm
    (tests/fitting/test_windows.py; more figures in docs/fitting.md, "Window edges").

    >>> import numpy as np
    >>> from easement.fitting.curvature import Diagram
    >>> from easement.fitting.solve import FitSettings
    >>> station = np.arange(0.0, 5000.5, 2.5)  # a line, a transition 2,300-2,500 m to R = 500 m, an arc
    >>> kappa = np.clip((station - 2300.0) / 200.0, 0.0, 1.0) / 500.0
    >>> diagram = Diagram(station, kappa, np.zeros_like(station), np.zeros((len(station), 2)), station, 0.01,
    ...                   40.0, 1e-6, np.zeros(len(station), dtype=bool))
    >>> [(round(a, 3), round(b, 3)) for a, b in window_stations(diagram, FitSettings())]  # 2,400 m moved back
    [(0.0, 3000.0), (2050.0, 5000.0)]
    """
    _check(settings, "auto", window_length, window_overlap)
    if not isinstance(diagram, curvature.Diagram):
        raise FitError(f"diagram = {diagram!r} must be a curvature.Diagram (easement.fitting.curvature.estimate)",
                       field="diagram")
    total = float(diagram.point_station[-1])
    if total <= 1.5 * window_length:
        return [(0.0, total)]
    step = window_length - window_overlap
    count = int(math.ceil((total - window_overlap) / step))
    allowed = max(len(diagram.point_station) // MIN_WINDOW_POINTS, 1)
    if count > allowed:  # bounded work: no more windows than the points fill
        shortest = window_overlap + (total - window_overlap) / allowed
        raise FitError(f"window_length = {window_length!r} m cuts the {total:.6g} m of {len(diagram.point_station)} "
                       f"points into {count} windows, fewer than {MIN_WINDOW_POINTS} points each (valid: a "
                       f"window_length of at least {math.ceil(shortest):g} m with this window_overlap)",
                       field="window_length", value=window_length)
    reach = min(max(window_overlap, EDGE_REACH), 0.5 * step)  # each window starts after the one before
    out = []
    for k in range(count):
        lo, hi = k * step, min(k * step + window_length, total) if k < count - 1 else total
        if k > 0:
            lo = _clear_edge(diagram, settings, lo, -1, reach)
            if k > 1:  # window k - 2 ends before window k starts: a join reaches only the window after it
                lo = max(lo, out[k - 2][1])
        if k < count - 1:  # an end stays before where window k + 2 starts by station
            hi = _clear_edge(diagram, settings, hi, +1, min(reach, window_length - 2.0 * window_overlap))
        out.append((lo, hi))
    return out


def _clear_edge(diagram: curvature.Diagram, settings: FitSettings, edge: float, direction: int,
                reach: float) -> float:
    """Where a window edge at station ``edge`` (m) goes so that it is off every transition.

    The curvature diagram within ``reach`` m of the edge is segmented as a window's fit segments it
    (:func:`~easement.fitting.segment.classify`, with ``settings.penalty``).  An edge on a line or an arc, at least
    the smoothing window W from its ends (where the diagram is rounded over W), stays.  Otherwise it moves to the
    middle of the nearest line or arc in ``direction`` (−1: back, for a window's start; +1: on, for its end) — of the
    part of it within ``reach``, and of one at least 2 W long where there is one — so that the window ends on an
    element it sees whole enough to fit.  With no line or arc there (a run of transitions longer than ``reach``) the
    edge stays.
    """
    s, k = diagram.station, diagram.curvature
    near = (s >= edge - reach) & (s <= edge + reach)
    if np.count_nonzero(near) < 8:
        return edge
    pieces = classify(s[near], k[near], diagram.curvature_noise, diagram.window, penalty=settings.penalty)
    flat = [p for p in pieces if p.kind != TRANSITION]
    margin = diagram.window
    if any(p.start + margin <= edge <= p.end - margin for p in flat):
        return edge
    ahead = [p for p in flat if direction * (0.5 * (p.start + p.end) - edge) >= 0.0]
    whole = [p for p in ahead if p.end - p.start >= 2.0 * margin] or ahead
    if not whole:
        return edge
    middle = [0.5 * (p.start + p.end) for p in whole]
    return float(min(middle, key=lambda m: abs(m - edge)))


def _fit_window(job) -> Chain:
    """One window's chain (a Dask task: a pure function of its arguments)."""
    q, diagram, settings = job
    return fit_chain(q, settings, diagram=diagram)


def _cut(chain: Chain, lo: float, hi: float):
    """``(element, station)``: the middle of the longest line or arc stretch of ``chain`` within [lo, hi]."""
    pieces = pieces_of(chain)
    best, where = 0.0, None
    for i, piece in enumerate(pieces):
        if piece.kind == TRANSITION:
            continue
        a, b = max(piece.start, lo), min(piece.end, hi)
        if b - a > best:
            best, where = b - a, (i, 0.5 * (a + b))
    return best, where


def join_floor(settings: FitSettings, window_overlap: float) -> float:
    """The shortest line or arc stretch two windows are joined on, m: ``window_overlap`` / 100, at least
    4 ``min_element_length`` (so that each half of the cut element stays above the bound)."""
    return max(window_overlap / 100.0, 4.0 * settings.min_element_length)


@dataclass(frozen=True, eq=False)
class _Joined:
    """A route joined up to one of its windows: the pieces kept before that window's chain, the chain (refitted from
    its joint with the one before; its stations over points ``first`` .. ``last`` − 1 of the route), and the route's
    start point and direction."""

    pieces: tuple
    chain: Chain
    first: int
    last: int
    start: np.ndarray
    theta: float


def _opened(route: _Route, chain: Chain) -> _Joined:
    """The route joined up to its first window: that window's own chain."""
    first, last = route.windows[0]
    return _Joined((), chain, first, last, chain.base + chain.x[0] * chain.normal, float(chain.x[1]))


def _joined(route: _Route, joined: _Joined, k: int, nxt: Chain, settings: FitSettings,
            window_overlap: float) -> _Joined:
    """The route joined up to window ``k`` (its own chain ``nxt``) from the route joined up to window k − 1 (see the
    module's text; a task of its own: the joins of one route follow each other, those of several run side by side)."""
    q, s = route.q, route.diagram.point_station
    prev, prev_first, last = joined.chain, joined.first, joined.last
    a, b = route.windows[k]
    # The overlap in prev's stations: points a .. last-1 of the previous window.
    s_prev_points = prev.station[a - prev_first:last - prev_first]
    lo, hi = float(np.min(s_prev_points)), float(np.max(s_prev_points))
    size, where = _cut(prev, lo + 0.05 * (hi - lo), hi - 0.05 * (hi - lo))
    if where is None or size < join_floor(settings, window_overlap):
        raise FitError(f"window {k}: its overlap with window {k - 1} holds no line or arc longer than "
                       f"{join_floor(settings, window_overlap):g} m (the larger of window_overlap / 100 and "
                       f"4 min_element_length) to join them on; raise window_overlap",
                       field="window_overlap", value=window_overlap)
    element, cut = where
    pose_p, pose_d, _, _ = evaluate(prev.layout, prev.x, prev.base, prev.normal, np.array([cut]))
    previous = pieces_of(prev)
    kept = previous[:element] + [replace(previous[element], end=cut)]
    # Window k from the cut on: its pieces after its own foot of the cut point.
    cut_point = pose_p[0]
    s_next, _, _, _, _ = nxt.project(cut_point[None, :], np.array([np.interp(cut, prev.station, s[prev_first:last])
                                                                     - (s[a] - nxt.station[0])]))
    s_next = float(s_next[0])
    following = [p for p in pieces_of(nxt) if p.end > s_next]
    head = following[0]
    level = previous[element].start_curvature
    following[0] = Piece(previous[element].kind, s_next, head.end if head.kind == previous[element].kind
                         else max(head.end, s_next + settings.min_element_length), level, level)
    if head.kind != previous[element].kind and len(following) > 1 and following[1].kind == TRANSITION:
        following[1] = replace(following[1], start_curvature=level)
    following = [replace(p, start=p.start - s_next, end=p.end - s_next) for p in following]
    layout, x0, base, normal = initial(following, nxt.layout.family, cut_point, float(pose_d[0]))
    fixed = {0: 0.0, 1: float(pose_d[0])}
    if following[0].kind == ARC:
        fixed[2 + layout.size + layout.start_level[0]] = level
    # Window k's points from the cut on.
    guess = nxt.station - s_next
    keep = guess >= 0.0
    index = np.arange(a, b)[keep]
    index = index[thinned(len(index), settings.max_fit_points)]  # as in fit_chain
    keep = np.isin(np.arange(a, b), index)
    refit = solve(layout, x0, base, normal, q[index], guess[keep], route.diagram.noise, settings, fixed)
    if not _agrees(refit, guess[keep], nxt):
        raise FitError(f"window {k}: fitted again from its joint with window {k - 1}, it does not converge "
                       f"(median offset {np.median(np.abs(refit.offset)):.3g} m against its own fit's "
                       f"{np.median(np.abs(nxt.offset)):.3g} m); try another window_overlap",
                       field="window_overlap", value=window_overlap)
    # The refit's stations over points index[0] .. b-1, stored densely.
    dense = np.interp(np.arange(int(index[0]), b), index, refit.station)
    chain = Chain(refit.layout, refit.x, refit.base, refit.normal, dense, np.zeros_like(dense), refit.cost,
                  refit.scale)
    return _Joined(joined.pieces + tuple(kept), chain, int(index[0]), b, joined.start, joined.theta)


def _agrees(chain: Chain, guess: np.ndarray, own: Chain) -> bool:
    """Whether a window's refitted chain agrees with its own fit: its median offset at most 3 times the own fit's
    (at least 1 mm more) and its last foot within 10 m of the guessed one (the feet did not wander round an arc)."""
    near = np.median(np.abs(chain.offset)) <= 3.0 * np.median(np.abs(own.offset)) + 1e-3
    return bool(near and abs(float(np.max(chain.station)) - float(guess[-1])) <= 10.0)


def _merge_joints(pieces: list[Piece]) -> list[Piece]:
    """Join the two halves of each cut element (same kind and curvature) back into one piece."""
    out: list[Piece] = []
    for piece in pieces:
        if out and piece.kind == out[-1].kind and piece.kind != TRANSITION and \
                piece.start_curvature == out[-1].start_curvature:
            out[-1] = replace(out[-1], end=out[-1].end + (piece.end - piece.start))
        else:
            shift = out[-1].end - piece.start if out else -piece.start
            out.append(replace(piece, start=piece.start + shift, end=piece.end + shift))
    return out


def _finish(route: _Route, joined) -> FitResult:
    """The route's :class:`FitResult`: of its one window's chain, or of the route joined up to its last window."""
    if isinstance(joined, Chain):
        return result_of(joined, route.q, route.diagram, route.notes)
    pieces = _merge_joints(list(joined.pieces) + pieces_of(joined.chain))
    family = joined.chain.layout.family
    layout, x, base, normal = initial(pieces, family, joined.start, joined.theta)
    # Keep the exact levels (initial takes them from the pieces): the chain is the joined one.
    guess = route.diagram.point_station - route.diagram.point_station[0]
    s, e, _, _, _ = Chain(layout, x, base, normal, guess, guess, 0.0, 1.0).project(route.q, guess)
    whole = Chain(layout, x, base, normal, s, e, float(np.sum(e**2)), joined.chain.scale)
    return result_of(whole, route.q, route.diagram, route.notes + (f"{len(route.windows)} windows fitted and joined",))


def fit_routes(routes, settings: FitSettings = FitSettings(), *, order: str = "auto",
               window_length: float = WINDOW_LENGTH, window_overlap: float = WINDOW_OVERLAP, scheduler=None,
               progress=None) -> list[FitResult]:
    """Fit several routes (each an (n, 2) array or :class:`SurveyPoints`); every window of all goes to one pool."""
    _check(settings, order, window_length, window_overlap)
    prepared = [prepare(r, settings, order, window_length, window_overlap) for r in routes]
    tasks = sum(len(route.windows) for route in prepared)  # one window in all: no cluster
    with session(scheduler, tasks) as run:
        results = []
        for route in prepared:
            chains = [run.submit(_fit_window, run.share((route.q[first:last], curvature.part(route.diagram, first,
                                                                                             last), settings)),
                                 what="fitting windows") for first, last in route.windows]
            shared = run.share(route)
            joined = chains[0] if len(chains) == 1 else run.submit(_opened, shared, chains[0], what="joining windows")
            for k in range(1, len(chains)):
                joined = run.submit(_joined, shared, joined, k, chains[k], settings, window_overlap,
                                    what="joining windows")
            results.append(run.submit(_finish, shared, joined, what="joining windows"))
        return run.gather(results, progress)


def fit_points(points, settings: FitSettings = FitSettings(), *, order: str = "auto",
               window_length: float = WINDOW_LENGTH, window_overlap: float = WINDOW_OVERLAP, scheduler=None,
               progress=None) -> FitResult:
    """Fit one route's survey points: see the module's text and docs/fitting.md.

    Parameters
    ----------
    points : SurveyPoints or (n, 2) array_like
        Easting, northing in m.
    settings : FitSettings
        Family, bounds, penalty, loss, smoothing window.
    order : str
        One of :data:`ORDERS`.
    window_length, window_overlap : float
        m; a route longer than 1.5 ``window_length`` is fitted in windows.
    scheduler : None, "serial" or str
        Where the windows and joins run (:func:`easement.fitting.parallel.session`).
    progress : callable, optional
        ``progress(done, total, what)``.
    """
    return fit_routes([points], settings, order=order, window_length=window_length, window_overlap=window_overlap,
                      scheduler=scheduler, progress=progress)[0]
