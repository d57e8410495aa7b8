"""Alignment elements: closed forms, finite differences of the elements' own points, brute-force nearest points."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize_scalar

from easement import EndCondition, design, preset
from easement.alignment.elements import (
    CircularArc,
    Line,
    Transition,
    bearing_from_direction,
    direction_from_bearing,
    reversed_curve,
    share_ends,
    sharing_ends,
)
from easement.errors import DomainError, EasementError
from easement.placement import PlacedCurve, Placement
from easement.validate import finite, finite_column, positive
from easement.values import readonly


def paper_curve(case="a", form="bezier", delta=100.0, radius=400.0, shape=0.5, turn=1):
    theta0 = -turn * math.degrees(math.atan(shape * delta / radius))
    return design(preset(case, delta, EndCondition(angle=theta0), EndCondition(curvature=turn / radius)), form)


def general_curve(form="bezier"):
    return design(preset("e", 300.0, EndCondition(angle=25.0), EndCondition(y=0.0, angle=-30.0)), form)


def unwrap_diff(a, b):
    return (np.asarray(a) - np.asarray(b) + np.pi) % (2 * np.pi) - np.pi


# ------------------------------------------------------------------ bearings
def test_bearing_and_direction_conventions():
    assert bearing_from_direction(0.0) == 90.0  # east
    assert bearing_from_direction(np.pi / 2) == 0.0  # north
    assert bearing_from_direction(np.pi) == 270.0  # west
    assert bearing_from_direction(-np.pi / 2) == 180.0  # south
    b = np.array([0.0, 45.0, 135.0, 359.5])
    assert np.allclose(bearing_from_direction(direction_from_bearing(b)), b, atol=1e-12)
    # never 360 for a direction a hair below north
    assert 0.0 <= bearing_from_direction(np.pi / 2 + 1e-17) < 360.0


# ---------------------------------------------------------------------- line
def test_line_closed_forms():
    line = Line((1000.0, 2000.0), math.radians(30.0), 80.0)
    s = np.array([0.0, 10.0, 80.0])
    p = line.point(s)
    assert np.allclose(p[:, 0], 1000.0 + s * math.cos(math.radians(30)), rtol=0, atol=1e-12)
    assert np.allclose(p[:, 1], 2000.0 + s * math.sin(math.radians(30)), rtol=0, atol=1e-12)
    assert line.end_bearing == pytest.approx(60.0, abs=1e-12)
    assert np.all(line.curvature(s) == 0) and np.all(line.curvature_rate(s) == 0)
    # projection: left of an east-north-east line, beyond both ends
    q = np.array([[1000.0, 2010.0], [900.0, 2000.0], [1200.0, 2100.0]])
    ss, _, phi = line.project(q)
    assert ss[0] == pytest.approx(5.0, abs=1e-12)  # (0, 10)·(cos30, sin30)
    assert ss[1] == 0.0 and ss[2] == 80.0
    assert np.allclose(phi, math.radians(30.0))


def test_line_validation():
    with pytest.raises(EasementError, match="line length = -1.0 must be a finite number > 0 in m"):
        Line((0.0, 0.0), 0.0, -1.0)
    with pytest.raises(EasementError, match=r"line start = \(0.0,\) must be an \(easting, northing\) pair"):
        Line((0.0,), 0.0, 1.0)
    with pytest.raises(DomainError, match=r"s = 11.0 m is outside the line's length \[0, 10.0\] m"):
        Line((0.0, 0.0), 0.0, 10.0).point(11.0)


# ----------------------------------------------------------------------- arc
@pytest.mark.parametrize("kappa", [1 / 250.0, -1 / 250.0])
def test_arc_against_its_centre(kappa):
    arc = CircularArc((5000.0, 7000.0), 0.7, kappa, 300.0)
    s = np.linspace(0.0, 300.0, 31)
    p = arc.point(s)
    c = arc.center
    assert np.allclose(np.hypot(*(p - c).T), abs(1 / kappa), rtol=0, atol=1e-10)
    # the tangent is perpendicular to the radius and turns towards the centre
    phi = arc.direction(s)
    t = np.stack([np.cos(phi), np.sin(phi)], axis=-1)
    assert np.allclose(np.sum(t * (p - c), axis=1), 0.0, atol=1e-9)
    left = np.stack([-np.sin(phi), np.cos(phi)], axis=-1)
    assert np.all(np.sign(np.sum(left * (c - p), axis=1)) == np.sign(kappa))
    # independent closed form: angle from the centre
    a0 = math.atan2(*(arc.start_point - c)[::-1])
    expected = c + abs(1 / kappa) * np.stack([np.cos(a0 + kappa * s), np.sin(a0 + kappa * s)], axis=-1)
    assert np.allclose(p, expected, rtol=0, atol=1e-9)
    assert arc.end_direction == pytest.approx(0.7 + kappa * 300.0, abs=1e-15)
    assert arc.radius == pytest.approx(1 / kappa)


def test_arc_chord_form_for_huge_radius():
    arc = CircularArc((0.0, 0.0), 0.0, 1e-9, 100.0)  # R = 10⁶ km: practically a line
    p = arc.point(100.0)
    assert p[0] == pytest.approx(100.0, abs=1e-12)
    assert p[1] == pytest.approx(0.5 * 1e-9 * 100.0**2, rel=1e-9)


@pytest.mark.slow  # 2 cases: about 2 s of CPU
@pytest.mark.parametrize("kappa", [1 / 100.0, -1 / 100.0])
def test_arc_project_matches_brute_force(kappa):
    arc = CircularArc((0.0, 0.0), 0.3, kappa, 220.0)  # 126 degrees
    rng = np.random.default_rng(7)
    q = arc.center + rng.uniform(-250, 250, size=(200, 2))
    _, foot, _ = arc.project(q)
    dense = np.linspace(0.0, 220.0, 220001)
    pts = arc.point(dense)
    for i in range(len(q)):
        d = np.hypot(*(pts - q[i]).T)
        best = d.min()
        assert np.hypot(*(foot[i] - q[i])) <= best + 1e-9
        assert abs(np.hypot(*(foot[i] - q[i])) - best) < 1e-6


def test_arc_validation():
    with pytest.raises(EasementError, match="arc curvature = 0 1/m is a straight line"):
        CircularArc((0.0, 0.0), 0.0, 0.0, 10.0)
    with pytest.raises(EasementError, match="an arc turns at most 360 degrees"):
        CircularArc((0.0, 0.0), 0.0, 0.01, 700.0)


# ---------------------------------------------------------------- transition
PLACEMENT = Placement(431250.5, 4581000.25, 63.5)


def transition_cases():
    for case in ("a", "d"):
        for form in ("bezier", "bspline"):
            for turn in (1, -1):
                for reverse in (False, True):
                    yield case, form, turn, reverse


@pytest.mark.parametrize("case, form, turn, reverse", list(transition_cases()))
def test_transition_derivatives_by_finite_differences(case, form, turn, reverse):
    """direction = d(point)/ds, curvature = d(direction)/ds, rate = d(curvature)/ds, from the element's own values."""
    curve = paper_curve(case, form, turn=turn)
    t = Transition(PlacedCurve(curve, Placement(1000.0, 2000.0, 63.5)), reverse)
    h = 1e-3
    s = np.linspace(0.01, t.length - 0.01, 9)
    dp = (t.point(s + h) - t.point(s - h)) / (2 * h)
    assert np.allclose(np.arctan2(dp[:, 1], dp[:, 0]), np.mod(t.direction(s) + np.pi, 2 * np.pi) - np.pi, atol=1e-8)
    assert np.allclose(np.hypot(dp[:, 0], dp[:, 1]), 1.0, atol=1e-8)  # s is arc length
    dk = (t.direction(s + h) - t.direction(s - h)) / (2 * h)
    assert np.allclose(dk, t.curvature(s), rtol=0, atol=1e-10)
    dr = (t.curvature(s + h) - t.curvature(s - h)) / (2 * h)
    assert np.allclose(dr, t.curvature_rate(s), rtol=0, atol=1e-11)
    # The curvature grows from 0 (line) to the arc's when travelled forward; reversed, it falls to 0.
    # (Case a comes from the general linear solver: its zero end curvature is zero to ~1e-18 1/m.)
    near = {"rel": 1e-13, "abs": 1e-15 / 400.0}
    ends = (t.start_curvature, t.end_curvature)
    assert ends == ((pytest.approx(0.0, **near), pytest.approx(turn / 400.0, **near)) if not reverse
                    else (pytest.approx(-turn / 400.0, **near), pytest.approx(0.0, **near)))


_END_FIGURES = ("start_point", "end_point", "start_direction", "end_direction", "start_curvature", "end_curvature",
                "start_curvature_rate", "end_curvature_rate")


def _end_figures(element) -> list:
    return [np.asarray(getattr(element, name)).tolist() for name in _END_FIGURES]


def test_shared_ends_are_each_elements_own_bit_for_bit():
    # Curves of two degrees and span counts, each in both directions and asked for twice: one memo entry per curve
    # and direction, found together; every element placed with them has the figures it finds alone, to the bit.
    curves = [paper_curve("a", "bezier", delta=d, radius=r) for d, r in ((80.0, 400.0), (120.0, 350.0))]
    curves += [paper_curve("a", "bspline", delta=100.0, radius=500.0), general_curve("bspline")]
    memo = {}
    pairs = [(c, reverse) for c in curves for reverse in (False, True)]
    share_ends(memo, pairs + pairs[:3])
    assert sorted(memo) == sorted((id(c), reverse) for c, reverse in pairs)
    kept = dict(memo)
    share_ends(memo, pairs)  # found already: kept as they are
    assert all(memo[key][1] is kept[key][1] for key in kept)
    for curve, reverse in pairs:
        for placement in (PLACEMENT, Placement(0.0, 0.0, 90.0)):
            alone = Transition(PlacedCurve(curve, placement), reverse)
            shared = Transition(PlacedCurve(curve, placement), reverse)
            assert sharing_ends(shared, memo) is shared
            assert _end_figures(shared) == _end_figures(alone)
    # Real values: case a forward from the origin due east (bearing 90°): it starts there, on the line (κ = 0),
    # and ends on the 400 m arc (κ = 1/400 1/m, the left turn of paper_curve).
    east = sharing_ends(Transition(PlacedCurve(curves[0], Placement(0.0, 0.0, 90.0)), False), memo)
    assert east.start_point.tolist() == [0.0, 0.0]
    assert east.start_curvature == pytest.approx(0.0, abs=1e-15) and east.end_curvature == pytest.approx(1 / 400.0)


def test_sharing_ends_puts_an_elements_ends_in_the_memo():
    curve = paper_curve("a", "bezier", delta=90.0, radius=450.0)
    memo = {}
    first = sharing_ends(Transition(PlacedCurve(curve, PLACEMENT), True), memo)
    assert list(memo) == [(id(curve), True)] and memo[(id(curve), True)][0] is curve
    second = sharing_ends(Transition(PlacedCurve(curve, Placement(10.0, 20.0, 0.0)), True), memo)
    assert second.end_curvature == first.end_curvature and list(memo) == [(id(curve), True)]
    assert _end_figures(second) == _end_figures(Transition(PlacedCurve(curve, Placement(10.0, 20.0, 0.0)), True))


@pytest.mark.parametrize("form", ["bezier", "bspline"])
def test_reverse_and_forward_agree(form):
    curve = paper_curve("a", form, delta=120.0, radius=350.0, shape=0.45, turn=-1)
    rev = Transition(PlacedCurve(curve, PLACEMENT), True)
    fwd = rev.forward()
    assert not fwd.reverse and fwd.forward() is fwd
    assert fwd.length == pytest.approx(rev.length, rel=1e-14)
    s = np.linspace(0.0, rev.length, 41)
    assert np.abs(rev.point(s) - fwd.point(s)).max() < 1e-9
    assert np.abs(unwrap_diff(rev.direction(s), fwd.direction(s))).max() < 1e-12
    assert np.abs(rev.curvature(s) - fwd.curvature(s)).max() < 1e-15
    assert np.abs(rev.curvature_rate(s) - fwd.curvature_rate(s)).max() < 1e-15
    assert np.abs(fwd.start_point - rev.start_point).max() < 1e-9
    # at the interior knot of the cubic spline, the rate is the one after the point in the direction of travel
    if form == "bspline":
        s_knot = rev.length - curve.station(60.0)
        right_after = rev.curvature_rate(s_knot + 1e-7)
        assert rev.curvature_rate(s_knot) == pytest.approx(right_after, rel=1e-6)
        assert fwd.curvature_rate(s_knot) == pytest.approx(right_after, rel=1e-6)


@pytest.mark.parametrize("form", ["bezier", "bspline"])
@pytest.mark.parametrize("which", ["a", "d", "e"])
def test_reversed_curve_is_exact(form, which):
    curve = general_curve(form) if which == "e" else paper_curve(which, form, turn=-1)
    r = reversed_curve(curve)
    x = np.linspace(0.0, curve.delta, 25)
    end = curve.point(curve.delta)
    # y'(x') = y(Δ) - y(Δ - x'), exactly the same points, turned by 180 degrees about the end
    assert np.allclose(r.y(x), end[1] - curve.y(curve.delta - x), rtol=0, atol=1e-12)
    assert np.allclose(r.curvature(x), -curve.curvature(curve.delta - x), rtol=0, atol=1e-16)
    assert np.allclose(r.curvature_rate(x[1:-1]), curve.curvature_rate(curve.delta - x[1:-1]), rtol=1e-9, atol=1e-18)
    assert r.length() == pytest.approx(curve.length(), rel=1e-14)
    assert np.allclose(reversed_curve(r).ordinates, curve.ordinates - curve.ordinates[0], rtol=0, atol=1e-12)
    # the reversed conditions design the reversed curve again
    again = design(r.conditions, form)
    assert np.allclose(again.ordinates, r.ordinates, rtol=0, atol=1e-10)


@pytest.mark.parametrize("reverse", [False, True])
@pytest.mark.parametrize("form", ["bezier", "bspline"])
def test_transition_project_matches_brute_force(reverse, form):
    curve = general_curve(form)
    t = Transition(PlacedCurve(curve, PLACEMENT), reverse)
    rng = np.random.default_rng(11)
    s_true = rng.uniform(0.0, t.length, 60)
    off = rng.uniform(-40.0, 40.0, 60)
    phi = t.direction(s_true)
    q = t.point(s_true) + off[:, None] * np.stack([-np.sin(phi), np.cos(phi)], axis=-1)
    s, foot, direction = t.project(q)
    local = PLACEMENT.to_local(q)
    for i in range(len(q)):
        px, py = local[i]

        def squared(x, px=px, py=py):
            return (x - px) ** 2 + (curve.y(x) - py) ** 2

        res = minimize_scalar(squared, bounds=(0.0, curve.delta), method="bounded", options={"xatol": 1e-10})
        best = math.sqrt(min(res.fun, squared(0.0), squared(curve.delta)))
        assert np.hypot(*(foot[i] - q[i])) <= best + 1e-9
    # points built on the normal at s come back to s (offsets well inside the radii of curvature)
    assert np.abs(s - s_true).max() < 1e-7
    assert np.abs(unwrap_diff(direction, phi)).max() < 1e-10


def test_transition_project_beyond_the_ends():
    t = Transition(PlacedCurve(paper_curve(), Placement(0.0, 0.0, 90.0)))
    s, foot, _ = t.project([[-50.0, 3.0], [t.end_point[0] + 30.0, t.end_point[1] + 20.0]])
    assert s[0] == 0.0 and s[1] == pytest.approx(t.length)
    assert np.allclose(foot[0], t.start_point)


def test_transition_curvature_range_and_validation():
    t = Transition(PlacedCurve(general_curve(), PLACEMENT))
    lo, hi = t.curvature_range()
    samples = t.curvature(np.linspace(0.0, t.length, 2001))
    assert lo <= samples.min() + 1e-15 and hi >= samples.max() - 1e-15
    assert lo == pytest.approx(samples.min(), rel=1e-6)
    with pytest.raises(EasementError, match="placed is a TransitionCurve, not a PlacedCurve"):
        Transition(general_curve())
    with pytest.raises(EasementError, match="reverse = 1 must be True or False"):
        Transition(PlacedCurve(general_curve()), 1)
    with pytest.raises(DomainError, match="outside the transition's length"):
        t.point(-1.0)
    with pytest.raises(EasementError, match="curve is a str, not a TransitionCurve"):
        reversed_curve("curve")


# ------------------------------------------------- fast paths of issue 10
_ANY = (st.floats(-1e12, 1e12) | st.integers(-10**6, 10**6) | st.floats(-1e6, 1e6).map(np.float64)
        | st.sampled_from([0.0, -0.0, math.nan, math.inf, "1.0", None, True]))


def _checked(check, *args):
    """``check(*args)``, or the field of the EasementError it raises."""
    try:
        return check(*args)
    except EasementError as error:
        return ("error", error.field)


@settings(max_examples=150, deadline=None)
@given(st.tuples(_ANY, _ANY) | st.just(np.array([431250.5, -0.0])), _ANY, _ANY, _ANY)
def test_line_and_arc_of_any_values_are_the_checked_ones(start, direction, curvature, length):
    # Issue 10: a Line or CircularArc of plain floats skips the checks (which would return them unchanged), and
    # its ends are Python-float arithmetic: the same values, and bad input still names its field.
    def line_reference(start, direction, length):
        return (finite_column("line start", np.asarray(start, dtype=object) if not isinstance(start, np.ndarray)
                              else start, "m", field="start").tolist(),
                finite("line direction", direction, "radians", field="direction_rad"),
                positive("line length", length, "m", field="length"))

    try:
        line = Line(np.asarray(start, dtype=float) if isinstance(start, np.ndarray) else start, direction, length)
    except EasementError as error:
        assert _checked(line_reference, start, direction, length) == ("error", error.field)
    else:
        assert (line.start.tolist(), line.direction_rad, line.length) == line_reference(start, direction, length)
        assert not line.start.flags.writeable
        for s, end in ((0.0, line.start_point), (line.length, line.end_point)):
            assert end.tobytes() == readonly(line._point(np.array(s))).tobytes()
        assert (line.start_direction, line.end_direction) == (float(line._direction(np.array(0.0))),) * 2
        assert line.start_curvature == line.end_curvature == line.start_curvature_rate == 0.0
    def arc_reference(start, direction, curvature, length):
        out = (finite_column("arc start", np.asarray(start, dtype=object) if not isinstance(start, np.ndarray)
                             else start, "m", field="start").tolist(),
               finite("arc direction", direction, "radians", field="direction_rad"),
               finite("arc curvature", curvature, "1/m", field="curvature_per_m"))
        if out[2] == 0.0:
            raise EasementError("a straight line")
        length = positive("arc length", length, "m", field="length")
        if abs(out[2]) * length > 2.0 * math.pi:
            raise EasementError("more than 360 degrees")
        return out + (length,)

    try:
        arc = CircularArc(np.asarray(start, dtype=float) if isinstance(start, np.ndarray) else start, direction,
                          curvature, length)
    except EasementError as error:
        assert _checked(arc_reference, start, direction, curvature, length) == ("error", error.field)
    else:
        assert (arc.start.tolist(), arc.direction_rad, arc.curvature_per_m, arc.length) == \
            arc_reference(start, direction, curvature, length)
        for s, d in ((0.0, arc.start_direction), (arc.length, arc.end_direction)):
            assert d == float(arc._direction(np.array(s)))
        assert arc.start_curvature == arc.end_curvature == float(arc._curvature(np.array(0.0)))


@pytest.mark.parametrize("reverse", [False, True])
def test_transition_answers_one_set_of_stations_after_another(reverse):
    # Issue 10: a transition keeps the abscissae of its last stations for the next question at the same ones
    # (setting-out tables ask for points, bearings and curvatures in turn); other stations are found anew.
    curve = paper_curve("d", "bspline")
    t = Transition(PlacedCurve(curve, PLACEMENT), reverse)
    s1, s2 = np.linspace(0.0, t.length, 37), np.array([0.25, 0.5]) * t.length
    asked = [t.point(s1), t.direction(s2), t.curvature(s1), t.point(s2), t.direction(s1), t.abscissa(s2[::-1])]
    fresh = [Transition(PlacedCurve(curve, PLACEMENT), reverse) for _ in range(6)]
    expected = [fresh[0].point(s1), fresh[1].direction(s2), fresh[2].curvature(s1), fresh[3].point(s2),
                fresh[4].direction(s1), fresh[5].abscissa(s2[::-1])]
    for a, b in zip(asked, expected):
        assert np.asarray(a).tobytes() == np.asarray(b).tobytes()
    x = t.abscissa(s1)
    x[0] = -1.0  # what a caller does with its array is not the memo's
    assert t.abscissa(s1)[0] == fresh[0].abscissa(s1)[0]
