"""easement.approximation: a design as a spline of lower degree, its ends kept, its deviation certified.

The deviation is checked against scipy's BSpline sampled densely and polished
by ``minimize_scalar``; the end conditions against the design's own position,
angle and curvature; a property test over random designs of degree 4 to 7
(random end conditions of :mod:`tests.strategies`) against dense sampling.
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from easement import design
from easement.approximation import (
    DEFAULT_TOLERANCE,
    MAX_DEGREE,
    Approximation,
    approximate,
    check_max_degree,
    check_tolerance,
    metres,
)
from easement.curves import TransitionCurve
from easement.errors import EasementError
from easement.limits import LIMITS
from easement.reference import example_conditions

from .spline_gap import curve_spline, max_gap
from .strategies import conditions

CASES = [("b", "bezier"), ("c", "bezier"), ("e", "bezier"), ("e", "bspline")]  # degrees 4, 5, 7, 4


def measured_deviation(curve: TransitionCurve, other: TransitionCurve) -> float:
    """max |y - s| over x by scipy (tests/spline_gap.py), 2001 samples per span."""
    return max_gap(curve_spline(curve), curve_spline(other), 2001)


@pytest.mark.parametrize("case, form", CASES)
@pytest.mark.parametrize("tolerance", [1e-3, 1e-4, 1e-6])
def test_cubic_within_tolerance_and_certified(case, form, tolerance):
    curve = design(example_conditions(case), form)
    a = approximate(curve, 3, tolerance)
    assert isinstance(a, Approximation) and not a.exact
    assert a.curve.degree == 3 and a.curve.form == "bspline" and a.curve.delta == curve.delta
    assert a.deviation <= tolerance
    assert a.deviation == pytest.approx(measured_deviation(curve, a.curve), abs=1e-9)
    assert abs(float(curve.y(a.x) - a.curve.y(a.x))) == pytest.approx(a.deviation, abs=1e-12)


@pytest.mark.parametrize("case, form", CASES)
def test_ends_keep_position_tangent_and_curvature(case, form):
    curve = design(example_conditions(case), form)
    a = approximate(curve, 3)
    for x in (0.0, curve.delta):
        assert float(a.curve.y(x)) == pytest.approx(float(curve.y(x)), abs=1e-12)
        assert float(a.curve.angle(x)) == pytest.approx(float(curve.angle(x)), abs=1e-10)  # degrees
        assert float(a.curve.curvature(x)) == pytest.approx(float(curve.curvature(x)), rel=1e-8, abs=1e-14)


def test_control_points_are_nonparametric():
    curve = design(example_conditions("c"), "bezier")
    a = approximate(curve, 3)
    points = a.curve.control_points
    from easement.kernels import bspline

    np.testing.assert_allclose(points[:, 0], curve.delta * bspline.greville(a.curve.knots, 3), rtol=0, atol=1e-12)
    assert np.all(np.diff(a.curve.knots) >= 0) and np.all(np.unique(a.curve.knots, return_counts=True)[1][1:-1] == 1)


@pytest.mark.parametrize("degree", [1, 2, 4])
def test_other_degrees(degree):
    curve = design(example_conditions("e"), "bezier")  # septic
    a = approximate(curve, degree, 1e-3)
    assert a.curve.degree == degree
    assert a.deviation <= 1e-3
    assert a.deviation == pytest.approx(measured_deviation(curve, a.curve), abs=1e-9)


def test_a_curve_of_lower_degree_is_exact():
    curve = design(example_conditions("c"), "bspline")  # cubic
    a = approximate(curve, 3)
    assert a.exact and a.curve is curve and a.deviation == 0.0
    assert a.describe() == "exact SPLINE of degree 3 (at most 3 asked)"
    assert approximate(curve, 7).exact


def test_describe_names_degree_deviation_and_tolerance():
    curve = design(example_conditions("c"), "bezier")
    a = approximate(curve, 3, 1e-4)
    assert a.describe() == (f"cubic approximation of the degree-5 curve, max deviation {metres(a.deviation)} m "
                            f"at x = {a.x:.3f} m (tolerance 0.0001 m)")


def test_metres():
    assert metres(4.1037e-05) == "0.000041"
    assert metres(1.23e-9) == "1.2e-09"
    assert metres(0.0) == "0"


@pytest.mark.parametrize("bad", [0, 8, -3, 3.0, True, "3", None, 10**40])
def test_bad_degree(bad):
    with pytest.raises(EasementError, match=r"^max_degree = .* must be a whole number from 1 to 7"):
        check_max_degree(bad)
    curve = design(example_conditions("c"), "bezier")
    with pytest.raises(EasementError, match="max_degree"):
        approximate(curve, bad)


@pytest.mark.parametrize("bad", [0, -1e-4, math.nan, math.inf, "0.1", True, 1e-300, 1e300])
def test_bad_tolerance(bad):
    with pytest.raises(EasementError, match=r"^tolerance = "):
        check_tolerance(bad)
    curve = design(example_conditions("c"), "bezier")
    with pytest.raises(EasementError, match=r"^spline_tolerance = "):
        approximate(curve, 3, bad, name="spline_tolerance")


def test_too_tight_a_tolerance_is_refused_with_the_deviation_reached():
    curve = design(example_conditions("e"), "bezier")
    with pytest.raises(EasementError, match=r"^tolerance = 1e-09 m is too tight for a cubic approximation of the "
                                            r"curve \(degree 7, 1030.67 m\): \d+ spans reach only .* m and more than "
                                            r"40 are not allowed; give a larger tolerance$"):
        approximate(curve, 3, 1e-9, max_spans=40)


def test_no_spans_left():
    curve = design(example_conditions("c"), "bezier")
    with pytest.raises(EasementError, match=f"use up the {LIMITS.max_approximation_spans} spans one drawing may hold"):
        approximate(curve, 3, 1e-4, max_spans=2, what="transition 9")


def test_not_a_curve():
    with pytest.raises(EasementError, match="not a TransitionCurve"):
        approximate("c", 3)


def test_defaults():
    assert DEFAULT_TOLERANCE == 1e-4 and MAX_DEGREE == 7
    assert LIMITS.max_approximation_spans < LIMITS.max_control_points  # an approximation reads back


@pytest.mark.slow  # hypothesis: about 1.1 s of CPU
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(conditions(), st.integers(4, 7), st.sampled_from(["bezier", "bspline"]),
       st.sampled_from([1e-3, 1e-4, 1e-5]))
def test_property_random_designs_of_degree_4_to_7(conds, degree, form, tolerance):
    try:
        curve = design(conds, form, degree=degree)
    except EasementError:
        assume(False)  # a degree below the conditions' minimum, or an ill-conditioned design
    assume(curve.degree >= 4)
    a = approximate(curve, 3, tolerance)
    assert a.curve.degree == 3 and a.deviation <= tolerance
    x = np.linspace(0.0, curve.delta, 4001)
    assert float(np.abs(curve.y(x) - a.curve.y(x)).max()) <= a.deviation + 1e-12 * max(1.0, curve.delta)
    for end in (0.0, curve.delta):
        assert float(a.curve.y(end)) == pytest.approx(float(curve.y(end)), abs=1e-9)
        assert float(a.curve.angle(end)) == pytest.approx(float(curve.angle(end)), abs=1e-8)
