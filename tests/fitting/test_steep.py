"""Steep curves (issue 14's envelope at its sharp end: R = 150-300 m with transitions of 100-300 m, Δ/R up to 2).

Until 2026-12-18 the graph family polynomial-d was returned far from its points on such curves, for two reasons in
the joint least squares.  A foot left by a rejected trial step at a far stationary point of the distance stayed
there, its point weighing nothing under the robust loss (R = 150 m, transitions of 150 m, 0.5 mm: boundaries 13.6 m
off, R 3 % off, one offset of 426 m; fixed in solve by 07d55fa, the feet of the last accepted iterate).  And the
first guess's heading least squares took a steep graph transition's turn atan(CΔ/R) as a clothoid's L/(2R)
(0.55 against 0.67 rad at Δ/R = 1.2), which moved its level and start heading so far (R 159 m for 150 m, 1.1°) that
200 evaluations did not reach the points (transitions of 200 m at R = 150 m: boundaries 45 m off, RMS 0.98 m); a graph
family now starts from its pieces' levels and the diagram's start heading, as its trials do (fit.fit_chain).
The clothoid was recovered on every curve of the grid before and after (kinds, boundaries to 4.1 cm, R to 4.1e-5).
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.errors import EasementError
from easement.fitting import FitSettings, fit_points

from .survey import curve, survey


def _fit(family, radius, transition, noise, seed):
    truth = curve(family, radius=radius, transition=transition)
    points, stations = survey(truth, np.random.default_rng(seed), spacing=0.5, noise=noise)
    fit = fit_points(points, FitSettings(family=family), scheduler="serial")
    return truth, stations, fit


def _assert_recovered(truth, stations, fit, radius, noise):
    assert [type(s).__name__ for s in fit.segments] == [type(s).__name__ for s in truth.segments]
    true_boundaries = np.array([e.start_station for e in truth.elements[1:]])
    boundaries = np.cumsum([s.length for s in fit.segments])[:-1] + stations[0]
    assert np.max(np.abs(boundaries - true_boundaries)) < 1.0
    assert abs(abs(fit.segments[2].radius) / radius - 1.0) < 2e-3
    assert fit.rms == pytest.approx(noise, rel=0.15)
    assert fit.max_offset < 6.0 * noise


@pytest.mark.slow
@pytest.mark.parametrize("noise", [0.0005, 0.003])
def test_a_steep_clothoid_curve_is_recovered(noise):
    """Δ/R = 1 (R = 150 m, transitions of 150 m): line, transition, arc, transition, line."""
    truth, stations, fit = _fit("clothoid", 150.0, 150.0, noise, 1)
    _assert_recovered(truth, stations, fit, 150.0, noise)


@pytest.mark.slow
@pytest.mark.parametrize("transition, noise", [(150.0, 0.0005), (200.0, 0.0005), (150.0, 0.003)])
def test_a_steep_polynomial_d_curve_is_recovered(transition, noise):
    """Δ/R = 1 and 1.33 at R = 150 m: before, the fit was returned with boundaries 13-45 m off and an RMS of metres."""
    truth, stations, fit = _fit("polynomial-d", 150.0, transition, noise, 1)
    assert fit.family == "polynomial-d"
    _assert_recovered(truth, stations, fit, 150.0, noise)


@pytest.mark.slow
@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(["clothoid", "polynomial-d"]), st.floats(150.0, 300.0), st.floats(100.0, 300.0),
       st.floats(0.0005, 0.01), st.integers(0, 2**32 - 1))
def test_fuzz_steep_curves(family, radius, transition, noise, seed):
    """Any steep curve of the envelope: recovered to a few noise widths, or refused with an EasementError naming its
    field, never returned far from its own points."""
    try:
        truth, stations, fit = _fit(family, radius, transition, noise, seed)
    except EasementError as error:
        assert error.field
        return
    assert fit.rms < 1.5 * noise
    assert [type(s).__name__ for s in fit.segments] == [type(s).__name__ for s in truth.segments]
