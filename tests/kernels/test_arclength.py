"""The one arc-length algorithm (easement.kernels.arclength) against closed forms, and its warnings.

The parabola y = x²/(2R) has the arc length (R/2)(u sqrt(1 + u²) + asinh u), u = x/R,
from its vertex: the reference for lengths, stations and their inverse.
"""

import math
import warnings

import numpy as np
import pytest

from easement import batch, design
from easement.conditions import Conditions, EndCondition
from easement.errors import ConvergenceWarning
from easement.kernels import arclength

from ..test_curves import polynomial_curve


def parabola_arc(x, r):
    """Arc length of y = x²/(2r) from 0 to x (closed form)."""
    u = x / r
    return 0.5 * r * (u * math.sqrt(1 + u * u) + math.asinh(u))


def test_parabola_length_and_stations_are_the_closed_form():
    r = 180.0
    for interior in ((), (0.3, 0.7)):
        curve = polynomial_curve([0.0, 0.0, 1 / (2 * r)], form="bspline" if interior else "bezier",
                                 interior=interior, delta=400.0)
        assert curve.length() == pytest.approx(parabola_arc(400.0, r), rel=2e-15)
        x = np.linspace(0.0, 400.0, 37)
        want = np.array([parabola_arc(v, r) for v in x])
        np.testing.assert_allclose(curve.station(x), want, rtol=2e-15, atol=1e-12)
        np.testing.assert_allclose(curve.x_at_station(curve.station(x)), x, rtol=0, atol=1e-11)


def test_a_knot_and_the_ends_come_back_exactly():
    curve = polynomial_curve([0.0, 0.0, 1 / 360.0, 1e-7], form="bspline", interior=(0.5,), delta=400.0)
    s = curve.station(np.array([0.0, 200.0, 400.0]))
    assert s[-1] == curve.length()
    assert curve.x_at_station(s).tolist() == [0.0, 200.0, 400.0]
    # One ulp off the knot's station is still the knot: the side of a jump is not left to rounding.
    assert curve.x_at_station(np.nextafter(s[1], 0.0)) == 200.0


def test_the_curve_and_the_batch_are_one_algorithm():
    curves = [polynomial_curve([0.0, 0.01, 1 / (2 * r)], delta=300.0) for r in (150.0, 900.0, 4000.0)]
    stations = np.linspace(0.0, 250.0, 11)
    assert batch.lengths(curves).tolist() == [c.length() for c in curves]
    got = batch.x_at_station(curves, stations)
    for i, c in enumerate(curves):
        assert got[i].tolist() == c.x_at_station(stations).tolist()


def _steep():
    return design(Conditions(500.0, EndCondition.make(y=0.0, angle=10.0, radius=math.inf, curvature_rate=0.0),
                             EndCondition.make(y=0.0, angle=-85.0, radius=300.0, curvature_rate=0.0)),
                  "bspline", interior_knots=[0.5])


def test_each_span_refines_on_its_own():
    curve = _steep()
    tab = curve.arc_table
    assert tab.panels.tolist() == [64, 16384]  # the steep span alone is refined
    assert tab.offsets.tolist() == [0, 64, 64 + 16384]


def test_a_table_or_an_inversion_that_stops_early_says_so():
    curve = _steep()
    tab = curve.arc_table
    with pytest.warns(ConvergenceWarning, match="4096 panels per span still differ"):
        arclength.table(tab.slope, np.zeros(tab.slope.shape[:2] + (1,)), curve.breakpoints[None], max_panels=4096)
    tab = curve.arc_table
    with pytest.warns(ConvergenceWarning, match="not within xtol"):
        arclength.invert(tab, np.zeros(3, dtype=np.intp), np.array([1e5, 1e6, 2e6]), 1e-11, max_iter=1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        arclength.invert(tab, np.zeros(3, dtype=np.intp), np.array([1e5, 1e6, 2e6]), 1e-11)
