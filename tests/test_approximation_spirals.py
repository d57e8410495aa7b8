"""easement.approximation.approximate_curve: every transition family as a B-spline, its distance certified.

References, independent of the certificate under test: the distance between
the B-spline and the curve by brute force — 100,000 samples of each, every
one refined to its nearest point on the other curve by Newton's method (the
curve through the public Spiral API, the B-spline through scipy's
``BSpline``); the end position, tangent and curvature against the Spiral's
own; the law bounds against dense sampling of the laws (and a finite
difference for the fourth derivative); the polynomial curves (the cubic
parabolas, a TransitionCurve) against their own exact Bézier form.  The table
of control-point counts in docs/families.md is recomputed.
"""

import math
import re
from pathlib import Path

import numpy as np
import pytest
import scipy.interpolate as si

from easement import design
from easement.approximation import (
    MAX_CONTROL_POINTS,
    CurveApproximation,
    _spiral_source,
    approximate_curve,
)
from easement.errors import EasementError
from easement.kernels.spiral import LAW_BREAKS, LAW_DERIVATIVE_BOUNDS
from easement.families import FAMILIES, Spiral
from easement.kernels import approximate as ap
from easement.kernels import bspline
from easement.kernels import spiral as ks
from easement.reference import example_conditions

LAWS = ks.FAMILY_NAMES
START = (512_345.678, 5_401_234.567)
#: The rounding of points at these map coordinates (16 units in the last place of 5.4e6 m, 1.5e-8 m): the
#: certificate holds in the start's frame; the placed points and the brute force itself round at this size.
MAP_ROUNDING = 16 * float(np.spacing(max(START)))

#: (length m, start curvature, end curvature 1/m): short and tight, right, long and flat, arc to straight,
#: compound arc to arc, a 1 km clothoid to R 150 m (it turns through 190 degrees).
GEOMETRIES = [
    (30.0, 0.0, 1 / 150),
    (100.0, 0.0, -1 / 300),
    (1000.0, 0.0, 1 / 5000),
    (250.0, -1 / 1000, 0.0),
    (80.0, 1 / 300, 1 / 150),
    (1000.0, 0.0, -1 / 150),
]


def spiral(family, length, k0, k1, **kw):
    return Spiral(family, length, k0, k1, start=START, start_bearing=57.3, **kw)


def cases():
    for family in LAWS:
        for geometry in GEOMETRIES:
            yield family, geometry
    for family in ("cubic-parabola", "cubic-parabola-tangent"):
        for length, k0, k1 in GEOMETRIES:
            if k0 == 0.0 and abs(k1 * length) < 1.0:  # from a straight, and within the parabola's use
                yield family, (length, k0, k1)


def unit(angle):
    return np.array([math.cos(angle), math.sin(angle)])


def end_frame(a: CurveApproximation):
    """Start and end tangents and curvatures of the B-spline, by scipy."""
    spline = si.BSpline(a.knots, a.control_points, a.degree)
    lo, hi = a.knots[0], a.knots[-1]
    out = []
    for t in (lo, hi):
        d1, d2 = spline(t, nu=1), spline(t, nu=2)
        out.append((d1 / np.linalg.norm(d1), (d1[0] * d2[1] - d1[1] * d2[0]) / np.linalg.norm(d1) ** 3))
    return out


# --------------------------------------------------------------- every family
@pytest.mark.parametrize("tolerance", [1e-3, 1e-4, 1e-5])
@pytest.mark.parametrize("family, geometry", list(cases()))
@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_every_family_within_tolerance_with_g1_ends(family, geometry, tolerance):
    s = spiral(family, *geometry)
    a = approximate_curve(s, 3, tolerance)
    assert isinstance(a, CurveApproximation) and a.degree == 3 and a.ends == 1
    assert 0.0 <= a.sampled <= a.deviation <= tolerance
    assert 4 <= a.control_point_count <= MAX_CONTROL_POINTS and a.spans == a.control_point_count - 3
    assert a.knots.size == a.control_point_count + 4 and np.all(np.diff(a.knots) >= 0.0)
    graph = family.startswith("cubic")
    assert a.parameter == ("abscissa" if graph else "arc length")
    assert a.knots[-1] == pytest.approx(s.end_abscissa if graph else s.length, rel=1e-15)
    # The ends: position exact, tangent exact (G1): a chain of elements stays G1 in CAD.
    np.testing.assert_allclose(a.control_points[0], s.position(0.0), rtol=0, atol=1e-9)
    np.testing.assert_allclose(a.control_points[-1], s.end, rtol=0, atol=1e-9)
    # (to the rounding of map coordinates of 5e6 m over a control polygon's first leg of a few m: 1e-16 x 5e6 / 2)
    (t0, _), (t1, _) = end_frame(a)
    np.testing.assert_allclose(t0, unit(s.start_direction), rtol=0, atol=1e-9)
    np.testing.assert_allclose(t1, unit(float(s.direction(s.length))), rtol=0, atol=1e-9)


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_viennese_bend_with_its_cant_term():
    s = spiral("viennese-bend", 120.0, 0.0, 1 / 400, cant=(0.0, 0.16), rail_head_distance=1.5,
               centre_of_gravity_height=1.8)
    assert s.cant_term != 0.0
    a = approximate_curve(s)
    assert a.deviation <= 1e-4
    assert brute_force_distance(s, a) <= a.deviation + MAP_ROUNDING


@pytest.mark.parametrize("family", LAWS)
def test_g2_ends_keep_the_curvature_too(family):
    s = Spiral(family, 100.0, 1 / 900, -1 / 300, start_bearing=57.3)  # at the origin: curvature from the control
    # points' second differences loses 1e-7 of itself to the rounding of map coordinates of 5e6 m
    g1, g2 = approximate_curve(s), approximate_curve(s, ends=2)
    assert g2.ends == 2 and g2.deviation <= 1e-4
    (_, k0), (_, k1) = end_frame(g2)
    assert k0 == pytest.approx(1 / 900, rel=1e-9) and k1 == pytest.approx(-1 / 300, rel=1e-9)
    assert g2.control_point_count >= g1.control_point_count


@pytest.mark.parametrize("degree", [2, 4, 5])
def test_other_degrees(degree):
    s = spiral("bloss", 100.0, 0.0, 1 / 300)
    a = approximate_curve(s, degree, 1e-4)
    assert a.degree == degree and a.deviation <= 1e-4
    assert brute_force_distance(s, a) <= a.deviation + MAP_ROUNDING


# -------------------------------------------------- the certificate, by brute force
def brute_force_distance(s: Spiral, a: CurveApproximation, count: int = 100_000) -> float:
    """The Hausdorff distance: 100k samples of each curve, each refined to its nearest point on the other."""
    spline = si.BSpline(a.knots, a.control_points, a.degree)
    d1, d2 = spline.derivative(1), spline.derivative(2)
    lo, hi = float(a.knots[0]), float(a.knots[-1])
    u = np.linspace(lo, hi, count)
    if a.parameter == "abscissa":  # the graphs: start from the arc length of each abscissa
        sigma = np.interp(u, spline_abscissa(s, 4001), np.linspace(0.0, s.length, 4001))
    else:
        sigma = u.copy()
    points = spline(u)
    for _ in range(6):  # B-spline -> curve: nearest point on the Spiral
        c, phi, k = s.position(sigma), s.direction(sigma), s.curvature(sigma)
        t = np.stack([np.cos(phi), np.sin(phi)], axis=1)
        n = np.stack([-t[:, 1], t[:, 0]], axis=1)
        d = points - c
        sigma = np.clip(sigma + (d * t).sum(1) / (1.0 - k * (d * n).sum(1)), 0.0, s.length)
    forward = np.linalg.norm(points - s.position(sigma), axis=1).max()
    stations = np.linspace(0.0, s.length, count)
    curve = s.position(stations)
    w = np.interp(stations, np.linspace(0.0, s.length, 4001), spline_parameter(s, a, 4001))
    for _ in range(6):  # curve -> B-spline: nearest point on the B-spline
        d = spline(w) - curve
        first, second = d1(w), d2(w)
        w = np.clip(w - (d * first).sum(1) / ((first * first).sum(1) + (d * second).sum(1)), lo, hi)
    backward = np.linalg.norm(spline(w) - curve, axis=1).max()
    return float(max(forward, backward))


def spline_abscissa(s: Spiral, count: int) -> np.ndarray:
    """The abscissa along the start tangent of ``count`` equal stations of a Spiral."""
    local = s.position(np.linspace(0.0, s.length, count)) - np.asarray(s.start)
    return local @ unit(s.start_direction)


def spline_parameter(s: Spiral, a: CurveApproximation, count: int) -> np.ndarray:
    """A first guess of the B-spline parameter at ``count`` equal stations."""
    return spline_abscissa(s, count) if a.parameter == "abscissa" else np.linspace(0.0, s.length, count)


BRUTE = [(family, geometry, tolerance) for family in LAWS + ("cubic-parabola",)
         for geometry, tolerance in [((100.0, 0.0, 1 / 300), 1e-4), ((80.0, 1 / 300, 1 / 150), 1e-5)]
         if not (family.startswith("cubic") and geometry[1])]
BRUTE += [("clothoid", (1000.0, 0.0, -1 / 150), 1e-4), ("helmert", (30.0, 0.0, 1 / 150), 1e-3),
          ("sine", (1000.0, 0.0, 1 / 5000), 1e-5)]


@pytest.mark.parametrize("family, geometry, tolerance", BRUTE)
@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_certified_deviation_holds_and_is_tight_against_brute_force(family, geometry, tolerance):
    s = spiral(family, *geometry)
    a = approximate_curve(s, 3, tolerance)
    measured = brute_force_distance(s, a)
    assert measured <= a.deviation + MAP_ROUNDING  # it holds
    assert a.deviation <= 1.1 * measured  # and it is not pessimistic: within 10 % (measured: 0.5-3.5 %)
    if a.parameter == "arc length":
        assert a.sampled <= measured * (1 + 1e-6) + MAP_ROUNDING


@pytest.mark.parametrize("family", ["bloss", "viennese-bend", "clothoid"])
@pytest.mark.parametrize("spans", [1, 3])
@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_certify_planar_bounds_a_coarse_fit(family, spans):
    """Far from the tolerance (mm to m), the bound still holds and stays close."""
    s = spiral(family, 200.0, 0.0, 1 / 250)
    derivatives, fourth_bound, breaks, error = _spiral_source(s)
    knots = np.concatenate([np.zeros(4), np.linspace(0.0, 200.0, spans + 1)[1:-1], np.full(4, 200.0)])
    ends = derivatives(np.array([0.0, 200.0]))
    left, right = np.stack([ends[0][0], ends[1][0]]), np.stack([ends[0][1], ends[1][1]])
    local = ap.fit(lambda t: derivatives(t)[0], left, right, knots, 3, np.unique(knots), 8)
    _, bound, _, sampled = ap.certify_planar(derivatives, fourth_bound, knots, 3, local, breaks, error, 1e-3)
    phi = s.start_direction
    rotation = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])
    placed = CurveApproximation(3, knots, np.asarray(START) + local @ rotation.T, "arc length", 1.0,
                                float(bound.max()), float(sampled.max()), 0.0, False, family, 1)
    measured = brute_force_distance(s, placed)
    assert measured > 1e-4
    assert measured <= bound.max() + MAP_ROUNDING and bound.max() <= 1.1 * measured


# ------------------------------------------------------------ polynomial curves
@pytest.mark.parametrize("family", ["cubic-parabola", "cubic-parabola-tangent"])
@pytest.mark.parametrize("degree", [3, 5])
def test_the_cubic_parabola_is_reproduced_exactly(family, degree):
    s = spiral(family, 100.0, 0.0, -1 / 300)
    a = approximate_curve(s, degree)
    assert a.exact and a.degree == 3 and a.control_point_count == 4 and a.deviation == 0.0
    x = s.end_abscissa
    rise = float((s.end - np.asarray(START)) @ unit(s.start_direction + math.pi / 2))  # a X³, signed
    phi = s.start_direction
    local = np.array([[0.0, 0.0], [x / 3, 0.0], [2 * x / 3, 0.0], [x, rise]])
    expected = np.asarray(START) + local @ np.array([[math.cos(phi), math.sin(phi)], [-math.sin(phi), math.cos(phi)]])
    np.testing.assert_allclose(a.control_points, expected, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(a.knots, x * bspline.clamped(3))
    stations = np.linspace(0.0, s.length, 501)
    along = (s.position(stations) - np.asarray(START)) @ unit(phi)
    np.testing.assert_allclose(a.point(along), s.position(stations), rtol=0, atol=MAP_ROUNDING)
    assert a.describe() == f"exact B-spline of the {family} (degree 3, 4 control points)"


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_the_cubic_parabola_at_a_lower_degree_is_fitted_as_a_graph():
    s = spiral("cubic-parabola", 100.0, 0.0, 1 / 300)
    a = approximate_curve(s, 2, 1e-4)
    assert not a.exact and a.degree == 2 and a.parameter == "abscissa"
    assert a.deviation == a.sampled and a.deviation <= 1e-4  # the vertical gap, found exactly
    assert brute_force_distance(s, a) <= a.deviation + MAP_ROUNDING


@pytest.mark.parametrize("case, form", [("c", "bezier"), ("e", "bspline"), ("b", "bezier")])
def test_a_transition_curve_at_its_own_degree_is_itself(case, form):
    curve = design(example_conditions(case), form)
    a = approximate_curve(curve, curve.degree)
    assert a.exact and a.deviation == 0.0 and a.degree == curve.degree
    np.testing.assert_array_equal(a.knots, curve.delta * curve.knots)
    np.testing.assert_array_equal(a.control_points, curve.control_points)
    x = np.linspace(0.0, curve.delta, 777)
    np.testing.assert_allclose(a.point(x)[:, 1], curve.y(x), rtol=0, atol=1e-12 * max(1.0, curve.delta))
    np.testing.assert_allclose(a.point(x)[:, 0], x, rtol=0, atol=1e-12 * curve.delta)


def test_a_transition_curve_of_higher_degree_is_fitted_as_a_graph():
    curve = design(example_conditions("c"), "bezier")  # quintic
    a = approximate_curve(curve, 3, 1e-4)
    assert a.degree == 3 and not a.exact and a.deviation <= 1e-4
    x = np.linspace(0.0, curve.delta, 20001)
    np.testing.assert_allclose(a.point(x)[:, 0], x, rtol=0, atol=1e-9)
    assert np.abs(a.point(x)[:, 1] - curve.y(x)).max() <= a.deviation + 1e-12
    (t0, _), (t1, _) = end_frame(a)  # G1: the slopes at both ends
    assert t0[1] / t0[0] == pytest.approx(float(curve.derivative(0.0, 1)), abs=1e-12)
    assert t1[1] / t1[0] == pytest.approx(float(curve.derivative(curve.delta, 1)), abs=1e-12)


@pytest.mark.parametrize("case", ["c", "e"])
def test_the_planar_engine_reproduces_a_polynomial_curve_at_its_degree(case):
    """approximate_planar on (x, y(x)) of a Bézier transition, at its own degree: the curve to rounding."""
    curve = design(example_conditions(case), "bezier")
    p, delta = curve.degree, curve.delta

    def derivatives(x):
        ones, zeros = np.ones_like(x), np.zeros_like(x)
        return (np.stack([x, curve.y(x)], 1), np.stack([ones, curve.derivative(x, 1)], 1),
                np.stack([zeros, curve.derivative(x, 2)], 1))

    top = max(abs(float(curve.derivative(0.0, 4))), abs(float(curve.derivative(delta, 4))))
    # y'''' of a quintic is linear: its largest modulus is at an end; of the septic bounded by its samples x 2
    if p > 5:
        top = 2.0 * float(np.abs(curve.derivative(np.linspace(0.0, delta, 2001), 4)).max())
    knots, coef, deviation, _, _, ok = ap.approximate_planar(derivatives, lambda a, b: np.full(np.shape(a), top),
                                                             0.0, delta, p, 1e-9, 50, orders=1)
    assert ok and knots.size == 2 * (p + 1)  # one span: the Bézier form itself
    np.testing.assert_allclose(coef, curve.control_points, rtol=0, atol=1e-9 * max(1.0, delta))
    assert deviation <= 1e-9
    fit_knots, fit, gap, _, ok = ap.approximate(bspline.clamped(p), p, curve.ordinates, p, 1e-12, 10,
                                                fewest=True)
    assert ok and gap <= 1e-12 and fit_knots.size == 2 * (p + 1)


# -------------------------------------------------------------------- limits
@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_a_tolerance_beyond_the_cap_is_refused_naming_the_tolerance():
    s = spiral("clothoid", 1000.0, 0.0, 1 / 150)
    with pytest.raises(EasementError, match=r"^spline_tolerance = 1e-08 m is too tight for a cubic B-spline of the "
                                            r"transition of element 3 \(clothoid, 1000 m\): \d+ control points reach "
                                            r"only .* m and more than 12 are not allowed; give a larger tolerance$") \
            as info:
        approximate_curve(s, 3, 1e-8, max_control_points=12, name="spline_tolerance",
                          what="the transition of element 3")
    assert info.value.field == "spline_tolerance" and info.value.value == 1e-8


def test_a_tolerance_below_the_accuracy_of_the_positions_is_refused():
    with pytest.raises(EasementError, match=r"^tolerance = 1e-11 m is too tight for the curve \(bloss, 100 m\): its "
                                            r"positions are certain to .* m only") as info:
        approximate_curve(spiral("bloss", 100.0, 0.0, 1 / 300), 3, 1e-11)
    assert info.value.field == "tolerance"


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_tight_tolerances_are_met_within_the_cap():
    a = approximate_curve(spiral("viennese-bend", 1000.0, 0.0, -1 / 150), 3, 1e-7)
    assert a.deviation <= 1e-7 and a.control_point_count <= MAX_CONTROL_POINTS


@pytest.mark.parametrize("degree", [0, 8, True, 3.0, "3"])
def test_bad_degree(degree):
    with pytest.raises(EasementError, match=r"^degree = .* must be a whole number from 1 to 7"):
        approximate_curve(spiral("bloss", 100.0, 0.0, 1 / 300), degree)


@pytest.mark.parametrize("ends", [-1, 3, 1.0, True])
def test_bad_ends(ends):
    with pytest.raises(EasementError, match=r"^ends = .* must be a whole number from 0 to 2") as info:
        approximate_curve(spiral("bloss", 100.0, 0.0, 1 / 300), ends=ends)
    assert info.value.field == "ends"


@pytest.mark.parametrize("tolerance", [0, -1e-4, math.nan, math.inf, "0.1"])
def test_bad_tolerance(tolerance):
    with pytest.raises(EasementError, match=r"^tolerance = "):
        approximate_curve(spiral("bloss", 100.0, 0.0, 1 / 300), 3, tolerance)


def test_too_few_control_points_allowed():
    with pytest.raises(EasementError, match=r"^max_control_points = 3 must be at least 4 for a cubic B-spline "
                                            r"matching the position and tangent \(G1\) at both ends$"):
        approximate_curve(spiral("bloss", 100.0, 0.0, 1 / 300), max_control_points=3)


def test_not_a_curve():
    with pytest.raises(EasementError, match="not a TransitionCurve or a Spiral"):
        approximate_curve("clothoid")


def test_describe():
    a = approximate_curve(spiral("bloss", 100.0, 0.0, 1 / 300))
    assert re.fullmatch(r"cubic B-spline of the bloss, \d+ control points, max deviation 0\.0000\d\d m "
                        r"\(certified; tolerance 0\.0001 m\)", a.describe())
    assert not a.knots.flags.writeable and not a.control_points.flags.writeable


# ---------------------------------------------------------------- law bounds
def test_law_bounds_cover_every_family_and_are_the_maxima():
    # their home is kernels.spiral, beside the laws; approximation keeps the old names (the same objects)
    import easement.approximation as approximation

    assert approximation.LAW_DERIVATIVE_BOUNDS is LAW_DERIVATIVE_BOUNDS and approximation.LAW_BREAKS is LAW_BREAKS
    assert set(LAW_DERIVATIVE_BOUNDS) == set(LAWS)
    t = np.linspace(0.0, 1.0, 200_001)
    for family in LAWS:
        bounds = LAW_DERIVATIVE_BOUNDS[family]
        for k in (1, 2, 3):
            sampled = float(np.abs(ks.law(family, t, k)).max())
            if family == "helmert" and k == 3:
                sampled = 0.0  # f'' is piecewise constant: f''' = 0 on each half
            assert sampled <= bounds[k - 1] * (1 + 1e-12) and sampled >= 0.9999 * bounds[k - 1], (family, k)
        h = 1e-5
        inner = np.linspace(h, 1.0 - h, 20_001)
        inner = inner[np.abs(inner - 0.5) > 2 * h]  # Helmert's branch change
        fourth = (ks.law(family, inner + h, 3) - ks.law(family, inner - h, 3)) / (2 * h)
        sampled = float(np.abs(fourth).max())
        assert sampled <= bounds[3] * (1 + 1e-6) + 1e-6 and sampled >= 0.999 * bounds[3], family


# ------------------------------------------------------------- the docs' table
@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_the_table_of_control_points_in_the_docs():
    text = (Path(__file__).parents[1] / "docs" / "families.md").read_text(encoding="utf-8")
    section = text[text.index("## Writing a family as a B-spline"):]
    rows = re.findall(r"^\| `([a-z-]+)` \| (\d+) \| (\d+) \| (\d+) \|", section, flags=re.M)
    assert {row[0] for row in rows} == set(FAMILIES)
    for family, *counts in rows:
        s = Spiral(family, 100.0, 0.0, 1 / 300)
        got = [approximate_curve(s, 3, tolerance).control_point_count for tolerance in (1e-3, 1e-4, 1e-5)]
        assert got == [int(c) for c in counts], family
