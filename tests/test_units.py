"""easement.units: the conversions and constants written once."""

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from easement import units
from easement.alignment import checks as alignment_checks
from easement.alignment import elements


def test_kmh_to_ms_is_exact():
    assert units.KMH_PER_MS == 3.6
    assert units.kmh_to_ms(3.6) == 1.0
    assert units.kmh_to_ms(36.0) == 10.0
    assert units.kmh_to_ms(0.0) == 0.0
    # 120 km/h = 100/3 m/s: the float nearest to it, as 120 / 3.6 has always given
    assert units.kmh_to_ms(120.0) == 120.0 / 3.6 == 33.333333333333336
    assert abs(Fraction(units.kmh_to_ms(120.0)) - Fraction(100, 3)) <= Fraction(np.spacing(33.3)) / 2
    assert units.ms_to_kmh(1.0) == 3.6 and units.ms_to_kmh(10.0) == 36.0


def test_conversions_take_arrays():
    out = units.kmh_to_ms(np.array([3.6, 36.0, 72.0]))
    assert out.tolist() == [1.0, 10.0, 20.0]
    assert units.ms_to_kmh(np.array([1.0, 10.0])).tolist() == [3.6, 36.0]


@given(st.floats(1e-3, 1000.0))  # speeds; subnormals lose bits in any round trip
def test_kmh_to_ms_is_the_division_by_3_6(v):
    assert units.kmh_to_ms(v) == v / 3.6  # bit for bit: the golden outputs depend on it
    assert units.ms_to_kmh(v) == v * 3.6
    assert units.ms_to_kmh(units.kmh_to_ms(v)) == pytest.approx(v, rel=4 * np.finfo(float).eps, abs=0.0)


def test_defaults():
    assert units.DEFAULT_SPEED_KMH == 120.0
    assert units.DEFAULT_SPEED == 120.0 / 3.6
    assert units.DEFAULT_COMFORT_LIMIT == 0.6
    assert units.G == 9.81
    # the design checks' defaults are these, by name
    assert alignment_checks.DEFAULT_COMFORT_LIMIT is units.DEFAULT_COMFORT_LIMIT
    assert alignment_checks.DEFAULT_GRAVITY is units.G
    criteria = alignment_checks.DesignCriteria.from_kmh(120.0, e_max=0.07, f_max=0.12)
    assert criteria.speed == units.DEFAULT_SPEED and criteria.speed_kmh == units.ms_to_kmh(units.DEFAULT_SPEED)
    # the round trip is not exact in floating point: 120 / 3.6 * 3.6 is one ulp above 120
    assert criteria.speed_kmh == 120.0 + np.spacing(120.0) == 120.00000000000001
    assert criteria.g == units.G and criteria.comfort_limit == units.DEFAULT_COMFORT_LIMIT


@pytest.mark.parametrize(("bearing", "direction"), [
    (90.0, 0.0), (0.0, np.pi / 2), (180.0, -np.pi / 2), (270.0, -np.pi), (45.0, np.pi / 4),
])
def test_bearing_and_direction(bearing, direction):
    assert units.direction_from_bearing(bearing) == pytest.approx(direction, abs=1e-15)
    assert units.bearing_from_direction(direction) == pytest.approx(bearing % 360.0, abs=1e-12)


def test_bearing_is_in_0_360():
    b = units.bearing_from_direction(np.array([np.pi / 2, np.pi / 2 + 1e-17, -3 * np.pi / 2, 5 * np.pi / 2]))
    assert b.shape == (4,) and np.all((b >= 0.0) & (b < 360.0))
    assert isinstance(units.bearing_from_direction(0.0), float)
    assert isinstance(units.direction_from_bearing(0.0), float)


def test_elements_keeps_the_old_names():
    assert elements.bearing_from_direction is units.bearing_from_direction
    assert elements.direction_from_bearing is units.direction_from_bearing
