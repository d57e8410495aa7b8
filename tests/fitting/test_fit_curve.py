"""One curve (line, transition, arc, transition, line) fitted from a synthetic survey: elements, boundaries, radius, RMS."""

import numpy as np
import pytest

from easement.alignment.chain import ArcSegment, LineSegment, TransitionSegment
from easement.fitting import FitSettings, fit_points
from easement.fitting.model import FIT_FAMILIES

from .survey import curve, survey


def _kinds(fit):
    return [type(s).__name__ for s in fit.segments]


def _boundaries(fit):
    return np.cumsum([s.length for s in fit.segments])[:-1]


@pytest.mark.slow
@pytest.mark.parametrize("family", FIT_FAMILIES)
def test_a_curve_of_every_family_is_recovered(family):
    rng = np.random.default_rng(7)
    truth = curve(family, radius=600.0, transition=120.0)
    points, stations = survey(truth, rng, noise=0.005)
    fit = fit_points(points, FitSettings(family=family))
    assert _kinds(fit) == ["LineSegment", "TransitionSegment", "ArcSegment", "TransitionSegment", "LineSegment"]
    assert fit.family == family
    # boundaries within a few metres (the fit starts at the first point's foot, at station stations[0])
    assert np.max(np.abs(_boundaries(fit) + stations[0] - [300, 420, 670, 790])) < 2.0
    assert abs(fit.segments[2].radius / 600.0 - 1) < 2e-3
    assert fit.rms == pytest.approx(0.005, rel=0.2)


@pytest.mark.slow
def test_a_clothoid_curve_at_low_noise():
    rng = np.random.default_rng(3)
    truth = curve("clothoid", radius=600.0, transition=120.0)
    points, stations = survey(truth, rng, spacing=1.0, noise=0.002)
    fit = fit_points(points)
    assert _kinds(fit) == ["LineSegment", "TransitionSegment", "ArcSegment", "TransitionSegment", "LineSegment"]
    assert np.max(np.abs(_boundaries(fit) + stations[0] - [300, 420, 670, 790])) < 1.0
    assert abs(fit.segments[2].radius / 600.0 - 1) < 1e-3
    assert fit.segments[1].end_radius == fit.segments[2].radius == fit.segments[3].start_radius  # G2 by construction
    assert fit.rms == pytest.approx(0.002, rel=0.2)
    # the fitted alignment is a valid one: its joints close to rounding and it reproduces the offsets
    alignment = fit.alignment()
    assert max(j.gap for j in alignment.joints) < 1e-9
    station, offset = alignment.station_offset(points[::50])
    assert np.allclose(offset, fit.offset[::50], atol=1e-6)


@pytest.mark.slow
def test_outliers_do_not_move_the_fit():
    rng = np.random.default_rng(11)
    truth = curve("clothoid", radius=800.0, transition=150.0, turn=-1)
    points, _ = survey(truth, rng, noise=0.01, outliers=6)
    fit = fit_points(points)
    assert _kinds(fit) == ["LineSegment", "TransitionSegment", "ArcSegment", "TransitionSegment", "LineSegment"]
    assert abs(fit.segments[2].radius / -800.0 - 1) < 3e-3
    assert int(fit.outliers().sum()) >= 6
    assert np.sqrt(np.mean(fit.offset[~fit.outliers()] ** 2)) == pytest.approx(0.01, rel=0.25)


@pytest.mark.slow
def test_a_straight_line():
    rng = np.random.default_rng(5)
    from easement.alignment import HorizontalAlignment

    truth = HorizontalAlignment.from_elements((1000.0, 2000.0), 33.0, [LineSegment(500.0)])
    points, _ = survey(truth, rng, noise=0.01)
    fit = fit_points(points)
    assert _kinds(fit) == ["LineSegment"]
    assert fit.bearing == pytest.approx(33.0, abs=0.01)
    assert fit.rms == pytest.approx(0.01, rel=0.2)


def test_a_single_arc():
    rng = np.random.default_rng(6)
    from easement.alignment import HorizontalAlignment

    truth = HorizontalAlignment.from_elements((1000.0, 2000.0), 200.0, [ArcSegment(-350.0, 400.0)])
    points, _ = survey(truth, rng, noise=0.003)
    fit = fit_points(points)
    assert _kinds(fit) == ["ArcSegment"]
    assert fit.segments[0].radius == pytest.approx(-350.0, rel=5e-4)


@pytest.mark.slow
def test_points_in_the_wrong_order():
    rng = np.random.default_rng(8)
    truth = curve("clothoid", radius=500.0, transition=100.0, tangent=200.0)
    points, _ = survey(truth, rng, spacing=2.0, noise=0.005)
    shuffled = points[rng.permutation(len(points))]
    fit = fit_points(shuffled)
    assert any("reordered" in n for n in fit.notes)
    assert _kinds(fit) == ["LineSegment", "TransitionSegment", "ArcSegment", "TransitionSegment", "LineSegment"]
    assert abs(abs(fit.segments[2].radius) / 500.0 - 1) < 2e-3


@pytest.mark.slow
def test_a_reverse_curve():
    rng = np.random.default_rng(9)
    from easement.alignment import HorizontalAlignment

    truth = HorizontalAlignment.from_elements((0.0, 0.0), 10.0, [
        LineSegment(250.0), TransitionSegment("clothoid", 100.0, end_radius=400.0), ArcSegment(400.0, 200.0),
        TransitionSegment("clothoid", 100.0, start_radius=400.0), TransitionSegment("clothoid", 90.0, end_radius=-500.0),
        ArcSegment(-500.0, 200.0), TransitionSegment("clothoid", 90.0, start_radius=-500.0), LineSegment(250.0)])
    points, stations = survey(truth, rng, noise=0.003)
    fit = fit_points(points)
    kinds = _kinds(fit)
    assert kinds.count("ArcSegment") == 2 and kinds[0] == kinds[-1] == "LineSegment"
    arcs = [s.radius for s in fit.segments if isinstance(s, ArcSegment)]
    assert arcs[0] == pytest.approx(400.0, rel=2e-3) and arcs[1] == pytest.approx(-500.0, rel=2e-3)
    assert fit.rms == pytest.approx(0.003, rel=0.25)
    assert all(isinstance(s, (LineSegment, ArcSegment, TransitionSegment)) for s in fit.segments)


def test_thinned_points_keep_the_last():
    from easement.fitting.fit import thinned

    assert np.array_equal(thinned(50, 100), np.arange(50))
    assert np.array_equal(thinned(303, 100), np.r_[np.arange(0, 301, 4), 302])
    assert np.array_equal(thinned(401, 100), np.arange(0, 401, 5))  # the last is a 5th point already


def _line_points(count, spacing=0.5):
    rng = np.random.default_rng(9)
    s = spacing * np.arange(count)
    across = rng.normal(0.0, 0.002, count)
    bearing = np.radians(25.0)  # clockwise from north
    along, normal = np.array([np.sin(bearing), np.cos(bearing)]), np.array([-np.cos(bearing), np.sin(bearing)])
    return np.array([4.1e5, 5.2e6]) + s[:, None] * along + across[:, None] * normal, s


@pytest.mark.parametrize("windows", [False, True])
def test_a_thinned_stretch_ends_at_the_last_points_foot(windows):
    """Thinned to every k-th point (max_fit_points), the least squares still takes the last point: before
    2026-12-18 a stretch whose last point was not a k-th one was fitted to end up to k − 1 spacings short of it and
    refused (seen on a 4.6 km route at 0.5 m: 0.857 m short), in one window or in the last of several."""
    points, s = _line_points(1202)  # 600.5 m: every 13th point of 1,202 for one stretch, every 6th of a window's
    options = {"window_length": 300.0, "window_overlap": 100.0} if windows else {}
    fit = fit_points(points, FitSettings(max_fit_points=100), order="input", scheduler="serial", **options)
    assert _kinds(fit) == ["LineSegment"]
    assert any("windows fitted and joined" in n for n in fit.notes) == windows
    assert sum(seg.length for seg in fit.segments) == pytest.approx(s[-1], abs=0.01)
    assert fit.station[-1] == pytest.approx(s[-1], abs=0.01)


def test_a_chain_off_its_points_is_refused():
    """A chain whose median offset from its points is more than OFFSET_TOLERANCE times their noise (plus 1 mm) is
    refused naming family, never returned: the same line moved 5 cm across (the points' noise is 2 mm)."""
    from dataclasses import replace

    from easement.fitting import curvature
    from easement.fitting.fit import OFFSET_TOLERANCE, FitError, fit_chain, result_of

    points, _ = _line_points(400)
    diagram = curvature.estimate(points)
    chain = fit_chain(points, diagram=diagram)
    assert result_of(chain, points, diagram).rms == pytest.approx(0.002, rel=0.2)
    moved = replace(chain, base=chain.base + 0.05 * chain.normal)
    assert 0.05 > OFFSET_TOLERANCE * diagram.noise + 1e-3
    with pytest.raises(FitError) as error:
        result_of(moved, points, diagram)
    assert error.value.field == "family" and "median offset from the points is 0.0499 m" in str(error.value)
