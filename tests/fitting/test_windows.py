"""A long route in overlapping windows, fitted serially and on a Dask LocalCluster, and joined into one chain."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from easement.alignment import HorizontalAlignment
from easement.alignment.chain import ArcSegment, LineSegment, TransitionSegment
from easement.errors import EasementError
from easement.fitting import FitError, FitSettings, fit_points, fit_routes
from easement.fitting.curvature import Diagram
from easement.fitting.windows import EDGE_REACH, WINDOW_LENGTH, WINDOW_OVERLAP, join_floor, window_stations

from .survey import random_route, survey, transition


def _route(seed, curves):
    rng = np.random.default_rng(seed)
    truth = random_route(rng, curves=curves)
    points, stations = survey(truth, rng, spacing=2.0, noise=0.01, outliers=2)
    return truth, points, stations


@pytest.mark.slow
def test_windows_join_into_the_route():
    truth, points, stations = _route(4, 6)
    fit = fit_points(points, window_length=2000.0, scheduler="serial")
    assert any("windows fitted and joined" in n for n in fit.notes)
    alignment = _recovers(fit, truth, stations, boundaries=2.0, radii=2e-3)
    assert max(j.gap for j in alignment.joints) < 1e-9  # one chain: no gap at the joins
    good = ~fit.outliers()
    assert np.sqrt(np.mean(fit.offset[good] ** 2)) == pytest.approx(0.01, rel=0.25)


def _recovers(fit, truth, stations, boundaries, radii):
    """The fitted alignment, asserted to have the kinds of ``truth``, its boundaries within ``boundaries`` m and its
    radii within the fraction ``radii``."""
    alignment = fit.alignment()
    assert [e.kind for e in alignment.elements] == [e.kind for e in truth.elements]
    ends = np.array([e.end_station for e in alignment.elements][:-1]) + stations[0]
    assert np.max(np.abs(ends - [e.end_station for e in truth.elements][:-1])) < boundaries
    for mine, true in zip(alignment.elements, truth.elements):
        if true.kind == "arc":
            assert mine.radius == pytest.approx(true.radius, rel=radii)
    return alignment


@pytest.mark.slow
def test_the_dask_path_gives_the_serial_result():
    pytest.importorskip("dask.distributed")
    from dask.distributed import LocalCluster

    routes = [_route(5, 3)[1], _route(6, 3)[1]]
    serial = fit_routes(routes, window_length=1500.0, window_overlap=600.0, scheduler="serial")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster:
        dask = fit_routes(routes, window_length=1500.0, window_overlap=600.0, scheduler=cluster.scheduler_address)
    for a, b in zip(serial, dask):
        assert a.segments == b.segments
        assert np.array_equal(a.offset, b.offset)


def _reverse_curve_with_a_short_line():
    """Two curves of R = 500 m with a 30 m line between: windows of 1,000 m overlapping by 400 m, so that the
    overlap (600-1,000 m) holds no line or arc but that 30 m line (the arcs end at 550 m and start at 990 m)."""
    segments = [LineSegment(200.0), TransitionSegment("clothoid", 150.0, end_radius=500.0), ArcSegment(500.0, 200.0),
                TransitionSegment("clothoid", 150.0, start_radius=500.0), LineSegment(30.0),
                TransitionSegment("clothoid", 260.0, end_radius=-500.0), ArcSegment(-500.0, 200.0),
                TransitionSegment("clothoid", 150.0, start_radius=-500.0), LineSegment(240.0)]
    truth = HorizontalAlignment.from_elements((431000.0, 5402000.0), 30.0, segments)
    points, _ = survey(truth, np.random.default_rng(7), spacing=1.0, noise=0.003)
    return segments, points


def test_the_join_floor():
    assert join_floor(FitSettings(), 600.0) == 6.0  # window_overlap / 100
    assert join_floor(FitSettings(), 300.0) == 4.0  # 4 min_element_length
    assert join_floor(FitSettings(min_element_length=10.0), 400.0) == 40.0


def _by_station(diagram, settings, window_length, window_overlap):
    """The windows laid out by station alone, their edges where they fall (as :func:`prepare` laid them before it moved
    them off transitions): what an edge that cannot move gives (a run of transitions longer than EDGE_REACH)."""
    step, total = window_length - window_overlap, float(diagram.point_station[-1])
    count = math.ceil((total - window_overlap) / step)
    return [(k * step, min(k * step + window_length, total) if k < count - 1 else total) for k in range(count)]


def _fit_by_station(monkeypatch, points, settings=FitSettings()):
    from easement.fitting import windows

    with monkeypatch.context() as patch:
        patch.setattr(windows, "window_stations", _by_station)
        return fit_points(points, settings, window_length=1000.0, window_overlap=400.0, scheduler="serial")


@pytest.mark.slow
def test_windows_join_on_a_short_line_down_to_the_join_floor(monkeypatch):
    # Before e4cb717 the floor was window_overlap / 10 (40 m here): this valid route was refused.
    segments, points = _reverse_curve_with_a_short_line()
    fit = _fit_by_station(monkeypatch, points)
    assert "2 windows fitted and joined" in fit.notes
    assert _kinds(fit.segments) == _kinds(segments)
    assert fit.segments[4].length == pytest.approx(30.0, abs=1.0)
    assert max(j.gap for j in fit.alignment().joints) < 1e-9
    # A floor above the line (4 min_element_length = 40 m) refuses the join, naming window_overlap.
    with pytest.raises(FitError, match="longer than 40 m") as error:
        _fit_by_station(monkeypatch, points, FitSettings(min_element_length=10.0))
    assert error.value.field == "window_overlap"
    # fit_points moves the edges (600 m, 1,000 m: in a transition, 10 m into an arc) to the arcs' middles (450 m,
    # 1,090 m): the overlap holds both arcs, and the route the floor refused is fitted.
    fit = fit_points(points, FitSettings(min_element_length=10.0), window_length=1000.0, window_overlap=400.0,
                     scheduler="serial")
    assert "2 windows fitted and joined" in fit.notes
    assert _kinds(fit.segments) == _kinds(segments)
    assert fit.segments[4].length == pytest.approx(30.0, abs=1.0)


def _kinds(segments):
    return [type(s).__name__ for s in segments]


def test_options_are_checked():
    points = np.column_stack([np.linspace(0, 500, 200), np.zeros(200)])
    for kwargs, field in (({"window_overlap": 2000.0}, "window_overlap"), ({"order": "sideways"}, "order"),
                          ({"window_length": 1e-3, "window_overlap": 1e-4}, "window_length")):
        with pytest.raises(FitError) as error:
            fit_points(points, **kwargs)
        assert error.value.field == field
    for settings, field in ((FitSettings(family="spline"), "family"), (FitSettings(max_iterations=0), "max_iterations"),
                            (FitSettings(max_iterations=True), "max_iterations"),
                            (FitSettings(max_fit_points=99), "max_fit_points")):
        with pytest.raises(FitError) as error:
            fit_points(points, settings)
        assert error.value.field == field


def test_run_all_serially_reports_progress():
    from easement.fitting.parallel import run_all

    seen = []
    assert run_all(abs, [-1, -2, 3], "serial", lambda done, total, what: seen.append((done, total))) == [1, 2, 3]
    assert seen == [(0, 3), (1, 3), (2, 3), (3, 3)]
    assert run_all(abs, [-4], None) == [4]  # one job: no cluster


def test_a_scheduler_without_dask_is_refused(monkeypatch):
    import builtins

    from easement.errors import EasementError
    from easement.fitting import parallel

    real = builtins.__import__

    def blocked(name, *args, **kwargs):
        if name.startswith("dask"):
            raise ModuleNotFoundError(name)
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", blocked)
    assert not parallel.dask_available()
    assert parallel.run_all(abs, [-1, -2], None) == [1, 2]  # without Dask: serially
    with pytest.raises(EasementError) as error:
        parallel.run_all(abs, [-1, -2], "tcp://127.0.0.1:1")
    assert error.value.field == "scheduler" and "easement[scale]" in str(error.value)


def _turned_start_case():
    """Window 33's refit on the 100 km benchmark (benchmarks/fit.py --km 100 --spacing 0.25, 2026-12-17): its
    joint's direction 1.2 mrad off the window's own, 3.3 m at its far end (tests/data/fitting, 72 kB)."""
    import json
    from pathlib import Path

    from easement.fitting.segment import Piece
    from easement.fitting.solve import initial

    data = np.load(Path(__file__).resolve().parents[1] / "data" / "fitting" / "join_turned_start.npz")
    meta = json.loads(str(data["meta"]))
    pieces = [Piece(*p) for p in meta["pieces"]]
    layout, x0, base, normal = initial(pieces, meta["family"], np.array(meta["point"]), meta["theta"])
    fixed = dict(zip(data["fixed_keys"].tolist(), data["fixed_values"].tolist()))
    return layout, x0, base, normal, data["q"], data["guess"], float(data["noise"]), fixed


@pytest.mark.slow
def test_a_join_whose_start_is_turned_agrees_with_the_windows_own_fit():
    """One solve from a joint turned 1.2 mrad off the window's own start agrees with the window's own fit (1 cm
    noise).  Before 2026-12-18 it settled at a median offset of decimetres, the last arc 52 km long: the feet of a
    rejected trial went a lap further round the last arc and the next trial started from them (the refit was then
    done again in stages, 300 m at a time); the feet now start from the last accepted iterate's."""
    from easement.fitting.solve import FitSettings as Settings, solve
    from easement.fitting.windows import _agrees

    layout, x0, base, normal, q, guess, noise, fixed = _turned_start_case()
    once = solve(layout, x0, base, normal, q, guess, noise, Settings(), fixed)
    own = type(once)(once.layout, once.x, once.base, once.normal, guess, np.full(len(q), 0.01), 0.0, once.scale)
    assert _agrees(once, guess, own)
    assert np.max(once.station) == pytest.approx(guess[-1], abs=1.0)
    assert np.all(np.diff(once.station) > -0.5)  # the feet follow the points, no lap round an arc
    assert np.sqrt(np.mean(np.minimum(once.offset ** 2, 0.1 ** 2))) == pytest.approx(0.01, rel=0.25)


def _diagram(elements, spacing=2.5, window=40.0):
    """The exact curvature diagram of ``elements`` ((kind, length, curvature at its end), a transition running from
    the curvature before it), as :func:`easement.fitting.curvature.estimate` would give it without noise; and the
    transitions' (start, end) stations."""
    knots_s, knots_k, transitions, level, at = [0.0], [0.0], [], 0.0, 0.0
    for kind, length, curvature in elements:
        if kind == "transition":
            transitions.append((at, at + length))
        level = curvature if kind != "line" else 0.0
        at += length
        knots_s.append(at), knots_k.append(level)
        if kind != "transition":
            knots_k[-2] = level  # a line or an arc is flat: its start takes its level
    station = np.arange(0.0, at + 0.5 * spacing, spacing)
    kappa = np.interp(station, knots_s, knots_k)
    n = len(station)
    return Diagram(station, kappa, np.zeros(n), np.zeros((n, 2)), station, 0.01, window, 1e-6,
                   np.zeros(n, dtype=bool)), transitions


def _curves(rng_or_draw, count):
    """Line, then ``count`` transition-arc-transition curves with lines between (as tests/fitting/survey.py)."""
    elements = [("line", rng_or_draw(100.0, 600.0), 0.0)]
    for _ in range(count):
        k = rng_or_draw(1 / 5000.0, 1 / 150.0) * (1 if rng_or_draw(0.0, 1.0) < 0.5 else -1)
        t = rng_or_draw(30.0, 300.0)
        elements += [("transition", t, k), ("arc", rng_or_draw(100.0, 400.0), k), ("transition", t, 0.0),
                     ("line", rng_or_draw(100.0, 600.0), 0.0)]
    return elements


def _inside(x, transitions, margin=1.0):
    return any(a + margin < x < b - margin for a, b in transitions)


def _check_windows(windows, total, window_length, window_overlap):
    """The windows cover [0, total] in order, each overlap at least window_overlap, each inner edge moved only outward
    from where the station alone puts it (a start back, an end on), the route's ends unmoved, and each window ending
    before the next but one starts."""
    step = window_length - window_overlap
    assert windows[0][0] == 0.0 and windows[-1][1] == total
    for k, (lo, hi) in enumerate(windows):
        assert lo < hi
        assert lo <= k * step + 1e-9
        if k < len(windows) - 1:
            assert hi >= min(k * step + window_length, total) - 1e-9
        if k:
            assert windows[k - 1][0] < lo and windows[k - 1][1] - lo >= window_overlap - 1e-9
        if k > 1:
            assert windows[k - 2][1] <= lo
    assert len(windows) == max(1, math.ceil((total - window_overlap) / step)) if total > 1.5 * window_length else 1


def test_a_default_window_edge_inside_a_transition_moves_to_the_middle_of_the_line_beside_it():
    # Windows of 3,000 m overlapping by 600 m: window 1 starts at 2,400 m inside the 2,300-2,500 m entry transition
    # and window 0 ends at 3,000 m inside the 2,900-3,100 m exit: the start moves back to the middle of the line
    # 1,800-2,300 m seen within 600 m, the end on to the middle of the line 3,100-3,600 m.
    diagram, transitions = _diagram([("line", 2300.0, 0.0), ("transition", 200.0, -1 / 600.0),
                                     ("arc", 400.0, -1 / 600.0), ("transition", 200.0, 0.0), ("line", 1900.0, 0.0)])
    windows = window_stations(diagram, FitSettings())
    assert np.allclose(windows, [(0.0, 3350.0), (2050.0, 5000.0)], atol=2.0)
    _check_windows(windows, 5000.0, WINDOW_LENGTH, WINDOW_OVERLAP)
    # An edge on a line or arc, clear of its ends by the smoothing window, stays; so do the route's ends.
    diagram, _ = _diagram([("line", 2000.0, 0.0), ("transition", 100.0, 1 / 800.0), ("arc", 1200.0, 1 / 800.0),
                           ("transition", 100.0, 0.0), ("line", 1600.0, 0.0)])
    assert window_stations(diagram, FitSettings()) == [(0.0, 3000.0), (2400.0, 5000.0)]
    # An end 30 m before a transition (within the 40 m window) moves on past it, to the arc's middle seen.
    diagram, _ = _diagram([("line", 3030.0, 0.0), ("transition", 100.0, 1 / 800.0), ("arc", 1900.0, 1 / 800.0)])
    (lo0, hi0), (lo1, hi1) = window_stations(diagram, FitSettings())
    assert (lo0, lo1, hi1) == (0.0, 2400.0, 5030.0) and hi0 == pytest.approx(0.5 * (3130.0 + 3600.0))


def test_a_short_route_is_one_window():
    diagram, _ = _diagram([("line", 2000.0, 0.0), ("transition", 200.0, 1 / 500.0), ("arc", 2000.0, 1 / 500.0)])
    assert window_stations(diagram, FitSettings()) == [(0.0, 4200.0)]  # at most 1.5 window_length


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1), curves=st.integers(2, 7), window_length=st.floats(1000.0, 4000.0),
       window_overlap=st.floats(50.0, 600.0))
def test_windows_cover_the_route_with_their_overlaps_and_no_inner_edge_in_a_transition(seed, curves, window_length,
                                                                                        window_overlap):
    assume(window_overlap < 0.5 * window_length)
    rng = np.random.default_rng(seed)
    diagram, transitions = _diagram(_curves(rng.uniform, curves))
    total = float(diagram.point_station[-1])
    windows = window_stations(diagram, FitSettings(), window_length, window_overlap)
    _check_windows(windows, total, window_length, window_overlap)
    # Transitions <= 300 m, lines and arcs >= 100 m: within 400 m of an edge there is a line or arc to move it to,
    # unless a start is held at the end of the window before the one before.
    reach = min(max(window_overlap, EDGE_REACH), 0.5 * (window_length - window_overlap))
    if min(reach, window_length - 2.0 * window_overlap) >= 400.0:
        inner = [lo for k, (lo, _) in enumerate(windows) if k and (k < 2 or lo != windows[k - 2][1])]
        assert not any(_inside(edge, transitions) for edge in inner + [hi for _, hi in windows[:-1]])


BAD = st.one_of(st.none(), st.text(max_size=3), st.just(math.nan), st.just(math.inf), st.just(-math.inf),
                st.floats(-1e9, 0.0), st.just(True), st.lists(st.floats(), max_size=2))


@settings(max_examples=60, deadline=None)
@given(which=st.sampled_from(["window_length", "window_overlap", "settings", "diagram"]), bad=BAD)
def test_bad_window_options_are_refused_naming_their_field(which, bad):
    diagram, _ = _diagram([("line", 2000.0, 0.0), ("transition", 200.0, 1 / 500.0), ("arc", 3000.0, 1 / 500.0)])
    kwargs = {"diagram": diagram, "settings": FitSettings(), "window_length": WINDOW_LENGTH,
              "window_overlap": WINDOW_OVERLAP, which: bad}
    with pytest.raises(EasementError) as error:
        window_stations(**kwargs)
    assert error.value.field == which
    if which in ("window_length", "window_overlap"):
        assert which in str(error.value)


def test_an_overlap_of_half_the_window_is_refused_naming_it():
    diagram, _ = _diagram([("line", 5000.0, 0.0)])
    with pytest.raises(FitError, match="less than half of window_length") as error:
        window_stations(diagram, FitSettings(), 1000.0, 500.0)
    assert error.value.field == "window_overlap" and error.value.value == 500.0


def _edge_route(family):
    """A 5 km route whose default window edges (2,400 and 3,000 m) both fall inside the transitions of one curve:
    2,300-2,500 m into R = 600 m and 2,900-3,100 m out of it; 1 cm noise, a point about every metre."""
    segments = [LineSegment(800.0), transition(family, 150.0, end_radius=800.0), ArcSegment(800.0, 500.0),
                transition(family, 150.0, start_radius=800.0), LineSegment(700.0),
                transition(family, 200.0, end_radius=-600.0), ArcSegment(-600.0, 400.0),
                transition(family, 200.0, start_radius=-600.0), LineSegment(1900.0)]
    truth = HorizontalAlignment.from_elements((431000.0, 5402000.0), 30.0, segments)
    points, stations = survey(truth, np.random.default_rng(3), spacing=1.0, noise=0.01)
    return truth, points, stations


@pytest.mark.slow
@pytest.mark.parametrize("family", ["polynomial", "bloss"])
def test_a_route_whose_default_window_edges_fall_in_transitions(family):
    """Before the edges were moved off transitions (ee64f21), Bloss's fit of this route had its boundaries up to 2.2 m
    off, R = 600 m 0.064 % off and an RMS of 1.9 cm within 150 m of the edges (1 cm noise: this test failed); the
    polynomial's was within these bounds (0.24 m, 0.0024 %, 1.10 cm) in 5.7 times the CPU time.  Now: 0.13 m,
    0.007 % and 0.99 cm, and 0.09 m, 0.007 % and 0.99 cm."""
    truth, points, stations = _edge_route(family)
    fit = fit_points(points, FitSettings(family=family), scheduler="serial")
    assert "2 windows fitted and joined" in fit.notes
    _recovers(fit, truth, stations, boundaries=0.5, radii=2e-4)
    near = (np.abs(stations - 2400.0) < 150.0) | (np.abs(stations - 3000.0) < 150.0)
    assert np.sqrt(np.mean(fit.offset[near] ** 2)) < 0.0115


def test_windows_of_a_few_points_each_are_refused():
    """The windows' count is bounded by the points (MIN_WINDOW_POINTS each on average), not by the route's length:
    60 points 500 m apart (29.5 km) in windows of 100 m would be 492 windows; the shortest window_length it names
    gives 7."""
    from easement.fitting.windows import MIN_WINDOW_POINTS, prepare

    points = np.column_stack([500.0 * np.arange(60), 1e-3 * np.sin(np.arange(60))]) + [4.1e5, 5.2e6]
    with pytest.raises(FitError) as error:
        prepare(points, FitSettings(), window_length=100.0, window_overlap=40.0)
    assert error.value.field == "window_length" and f"fewer than {MIN_WINDOW_POINTS} points each" in str(error.value)
    assert "at least 4249 m" in str(error.value)  # 40 m + 29,460 m / 7 windows of 8 points
    assert len(prepare(points, FitSettings(), window_length=4249.0, window_overlap=40.0).windows) == 7
