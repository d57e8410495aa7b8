"""Synthetic surveys of known random layouts (families other than the clothoid) and noise up to 5 cm with outliers.

The issue's acceptance figures: the fit recovers the number and kinds of the elements, the element
boundaries within a few metres, the radii within a fraction of a percent at low noise, an RMS
residual close to the noise, up to 5 cm (the issue's upper end, ``test_five_centimetres_*``).  Until
2026-12-17 the kinds did not hold at 5 cm (a short flat arc of R about 6.6 km and a last transition too many): the
curvature diagram was 3.4 times noisier than the segmentation assumed (``test_the_diagram_is_as_noisy_as_it_says``).
"""

import functools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from easement.alignment import HorizontalAlignment
from easement.alignment.chain import ArcSegment, LineSegment
from easement.fitting import FitSettings, curvature, fit_points
from easement.fitting.fit import FitError, fit_chain, result_of
from easement.fitting.solve import Chain

from .survey import curve, random_route, survey

KIND = {"line": "LineSegment", "arc": "ArcSegment", "transition": "TransitionSegment"}


def _kinds(fit):
    return [type(s).__name__ for s in fit.segments]


def _boundaries(segments):
    return np.cumsum([s.length for s in segments])[:-1]


def _inliers_rms(fit):
    return float(np.sqrt(np.mean(fit.offset[~fit.outliers()] ** 2)))


def _true_kinds(truth):
    return [KIND[e.kind] for e in truth.elements]


def _true_radii(truth):
    return [e.geometry.radius for e in truth.elements if e.kind == "arc"]


@functools.cache
def _random_layout_fit(family: str, seed: int):
    """A random two-curve layout of ``family``, its survey (1 m, 3 mm, 3 outliers) and its fit: fitted once for
    the tests that look at it (the sine layout's fit costs minutes of CPU)."""
    rng = np.random.default_rng(seed)
    truth = random_route(rng, family, curves=2)
    points, stations = survey(truth, rng, spacing=1.0, noise=0.003, outliers=3)
    return truth, stations, fit_points(points, FitSettings(family=family))


@pytest.mark.slow
@pytest.mark.parametrize("family,seed", [("bloss", 1), ("cosine", 2), ("sine", 3), ("helmert", 4)])
def test_a_random_layout_of_each_family_is_recovered(family, seed):
    truth, stations, fit = _random_layout_fit(family, seed)
    assert _kinds(fit) == _true_kinds(truth)
    assert fit.family == family
    true_boundaries = np.array([e.start_station for e in truth.elements[1:]])
    assert np.max(np.abs(_boundaries(fit.segments) + stations[0] - true_boundaries)) < 3.0
    arcs = [s.radius for s in fit.segments if isinstance(s, ArcSegment)]
    assert np.max(np.abs(np.array(arcs) / _true_radii(truth) - 1)) < 5e-3
    assert int(fit.outliers().sum()) >= 3
    assert _inliers_rms(fit) == pytest.approx(0.003, rel=0.25)


def _five_centimetres():
    rng = np.random.default_rng(21)
    truth = curve("clothoid", radius=600.0, transition=120.0)
    points, stations = survey(truth, rng, spacing=0.5, noise=0.05, outliers=4)
    return fit_points(points), stations


@pytest.fixture(scope="module")
def five_centimetres():
    return _five_centimetres()


@pytest.mark.slow
def test_five_centimetres_radius_boundaries_and_rms_hold(five_centimetres):
    """At σ = 5 cm every 0.5 m with 4 gross outliers: the arc's radius within 0.1 %, three of the four boundaries
    within 1 m, the RMS of the inliers within 20 % of σ; the outliers are found."""
    fit, stations = five_centimetres
    arcs = [s.radius for s in fit.segments if isinstance(s, ArcSegment)]
    assert min(abs(r / 600.0 - 1) for r in arcs) < 1e-3
    found = _boundaries(fit.segments) + stations[0]
    for boundary in (420.0, 670.0, 790.0):
        assert np.min(np.abs(found - boundary)) < 1.0
    assert int(fit.outliers().sum()) >= 4
    assert _inliers_rms(fit) == pytest.approx(0.05, rel=0.2)


@pytest.mark.slow
def test_five_centimetres_kinds(five_centimetres):
    # seen 2026-12-17: line, arc (R 6,608 m, 8.8 m), transition, arc, transition, line, transition (11.5 m)
    fit, stations = five_centimetres
    assert _kinds(fit) == ["LineSegment", "TransitionSegment", "ArcSegment", "TransitionSegment", "LineSegment"]
    assert np.max(np.abs(_boundaries(fit.segments) + stations[0] - [300, 420, 670, 790])) < 1.0


@pytest.mark.slow
@pytest.mark.parametrize("family,seed", [("bloss", 3), ("helmert", 8)])
def test_five_centimetres_random_layouts_that_were_wrong(family, seed):
    """Random two-curve layouts every 0.5 m at 5 cm with 4 outliers, each wrong until 2026-12-18:

    * Bloss, seed 3: the first curve's arc was fitted as a transition from R = 1/κ0 to a radius a little off it
      between its two transitions (LTTTL for LTATL); prune now tries such a transition as an arc at its mean, and
      the price keeps it;
    * Helmert, seed 8: the first curve is flat (R = 4,782 m, transitions of 243 m, a shift of 0.5 m), its exit
      transition was not segmented and the arc met the line directly (LTALTATL for LTATLTATL, an RMS of 12 cm at a
      noise of 4.5 cm); split now tries a transition where an arc meets a line, and the cost pays for it.
    """
    rng = np.random.default_rng(seed)
    truth = random_route(rng, family, curves=2)
    points, stations = survey(truth, rng, spacing=0.5, noise=0.05, outliers=4)
    fit = fit_points(points, FitSettings(family=family))
    assert _kinds(fit) == _true_kinds(truth)
    true_boundaries = np.array([e.start_station for e in truth.elements[1:]])
    assert np.max(np.abs(_boundaries(fit.segments) + stations[0] - true_boundaries)) < 4.0
    arcs = [s.radius for s in fit.segments if isinstance(s, ArcSegment)]
    assert np.max(np.abs(np.array(arcs) / _true_radii(truth) - 1)) < 1e-2
    assert _inliers_rms(fit) == pytest.approx(0.05, rel=0.2)


@pytest.mark.parametrize("noise", [0.003, 0.02, 0.05])
def test_the_diagram_is_as_noisy_as_it_says(noise):
    """The diagram's κ scatters about the truth by its ``curvature_noise`` σ_κ (which the segmentation's price of a
    piece is scaled to), within 25 %: it was 1.4, 2.0 and 3.4 times σ_κ when the resampling took the polyline at
    the grid nodes only (at 5 cm every 0.5 m, h = 5 m: about 2 of every 10 points)."""
    rng = np.random.default_rng(21)
    truth = curve("clothoid", radius=600.0, transition=120.0)
    points, stations = survey(truth, rng, spacing=0.5, noise=noise, outliers=4)
    diagram = curvature.estimate(points)
    s = diagram.station + stations[0]
    k_true = np.interp(s, [0, 300, 420, 670, 790, 1090], [0, 0, 1 / 600, 1 / 600, 0, 0])
    far = np.min(np.abs(s[:, None] - np.array([0, 300, 420, 670, 790, 1090])), axis=1) > diagram.window
    assert np.std(diagram.curvature[far] - k_true[far]) == pytest.approx(diagram.curvature_noise, rel=0.25)


@given(st.lists(st.floats(0.01, 10.0), min_size=1, max_size=30), st.floats(0.01, 20.0), st.floats(-5, 5),
       st.floats(-5, 5))
@settings(max_examples=60, deadline=None)
def test_the_grid_means_of_a_straight_polyline_are_its_values(steps, h, a, b):
    from easement.fitting.curvature import _box_means

    c = np.concatenate([[0.0], np.cumsum(steps)])
    grid = np.linspace(0.0, c[-1], 17)
    assert np.allclose(_box_means(grid, h, c, a + b * c), a + b * grid, atol=1e-9 * (1 + c[-1]) * (1 + abs(b)))


@pytest.mark.slow
def test_two_centimetres_kinds_and_boundaries():
    rng = np.random.default_rng(21)
    truth = curve("clothoid", radius=600.0, transition=120.0)
    points, stations = survey(truth, rng, spacing=0.5, noise=0.02, outliers=4)
    fit = fit_points(points)
    assert _kinds(fit) == ["LineSegment", "TransitionSegment", "ArcSegment", "TransitionSegment", "LineSegment"]
    assert np.max(np.abs(_boundaries(fit.segments) + stations[0] - [300, 420, 670, 790])) < 1.0
    assert abs(fit.segments[2].radius / 600.0 - 1) < 1e-3
    assert _inliers_rms(fit) == pytest.approx(0.02, rel=0.2)


@pytest.mark.slow
@pytest.mark.parametrize("family,seed", [("cosine", 2), ("sine", 3)])
def test_the_chain_reaches_the_last_point(family, seed):
    _, stations, fit = _random_layout_fit(family, seed)
    assert sum(s.length for s in fit.segments) == pytest.approx(stations[-1] - stations[0], abs=1.0)


@pytest.mark.slow
@pytest.mark.parametrize("segments,spacing,seed", [
    ([ArcSegment(600.0, 300.0)], 0.5, 2),
    ([LineSegment(200.0), ArcSegment(-700.0, 150.0), LineSegment(200.0)], 2.0, 2),
    ([ArcSegment(-350.0, 400.0)], 1.0, 2)])
def test_a_last_line_or_arc_ends_at_the_last_point(segments, spacing, seed):
    # seen 2026-12-17: the last element fitted as 4.49 m, 6.87 m and 8,880 m (refused: "arc turns 1488.8 degrees")
    rng = np.random.default_rng(seed)
    truth = HorizontalAlignment.from_elements((431000.0, 5402000.0), 30.0, segments)
    points, stations = survey(truth, rng, spacing=spacing, noise=0.003)
    fit = fit_points(points)
    assert _kinds(fit) == [type(s).__name__ for s in segments]
    assert sum(s.length for s in fit.segments) == pytest.approx(stations[-1] - stations[0], abs=0.1)
    assert fit.segments[-1].length == pytest.approx(segments[-1].length - (truth.length - stations[-1]), abs=1.0)
    assert fit.station[0] == pytest.approx(0.0, abs=1e-6)


def test_a_chain_that_stops_short_of_the_last_point_is_refused():
    rng = np.random.default_rng(5)
    points, _ = survey(HorizontalAlignment.from_elements((0.0, 0.0), 30.0, [LineSegment(120.0)]), rng, 1.0, 0.003)
    diagram = curvature.estimate(points)
    chain = fit_chain(points, diagram=diagram)
    assert result_of(chain, points, diagram).segments[0].length == pytest.approx(chain.station.max(), abs=0.5)
    for change in (-2.0, 2.0):
        x = chain.x.copy()
        x[2] += change
        short = Chain(chain.layout, x, chain.base, chain.normal, chain.station, chain.offset, chain.cost, chain.scale)
        with pytest.raises(FitError, match="end is 2.000 m") as error:
            result_of(short, points, diagram)
        assert error.value.field == "points"


@pytest.mark.slow
def test_a_transition_that_is_a_line_at_both_ends_is_pruned_to_a_line():
    # seen 2026-12-17 at 5 cm (bloss, seed 3 of the random layouts): the line between two curves fitted as a
    # transition from R = 1,505 km to R = -2,768 km, between two transitions meeting it at those curvatures
    from easement.alignment.chain import TransitionSegment
    from easement.fitting.segment import Piece
    from easement.fitting.solve import initial, prune, solve

    segments = [LineSegment(200.0), TransitionSegment("clothoid", 100.0, end_radius=500.0), ArcSegment(500.0, 150.0),
                TransitionSegment("clothoid", 100.0, start_radius=500.0), LineSegment(200.0),
                TransitionSegment("clothoid", 100.0, end_radius=-600.0), ArcSegment(-600.0, 150.0),
                TransitionSegment("clothoid", 100.0, start_radius=-600.0), LineSegment(200.0)]
    truth = HorizontalAlignment.from_elements((431000.0, 5402000.0), 30.0, segments)
    points, stations = survey(truth, np.random.default_rng(3), spacing=1.0, noise=0.003)
    diagram = curvature.estimate(points)
    ends = np.cumsum([0.0] + [s.length for s in segments]) - stations[0]
    levels = [(0, 0), (0, 1 / 500), (1 / 500, 1 / 500), (1 / 500, 6e-7), (6e-7, -4e-7), (-4e-7, -1 / 600),
              (-1 / 600, -1 / 600), (-1 / 600, 0), (0, 0)]
    kinds = ["line", "transition", "arc", "transition", "transition", "transition", "arc", "transition", "line"]
    pieces = [Piece(kind, max(float(a), 0.0), float(b), k0, k1)
              for kind, a, b, (k0, k1) in zip(kinds, ends[:-1], ends[1:], levels)]
    layout, x0, base, normal = initial(pieces, "clothoid", diagram.point[0], float(diagram.heading[0]),
                                       (diagram.station, diagram.heading))
    settings = FitSettings()
    chain = solve(layout, x0, base, normal, points, diagram.point_station, diagram.noise, settings)
    assert chain.layout.kinds[4] == "transition"
    pruned = prune(chain, points, diagram.noise, settings)
    assert pruned.layout.kinds == tuple(k for k in kinds[:4] + ["line"] + kinds[5:])
    lengths = pruned.layout.lengths(pruned.x)
    assert lengths[4] == pytest.approx(200.0, abs=1.0)
