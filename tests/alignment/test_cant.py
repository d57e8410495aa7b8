"""The cant value types (easement.alignment.cant): closed forms, conventions, errors naming the field."""

import numpy as np
import pytest

from easement.alignment.cant import CANT_SHAPES, CantLayout, CantSegment
from easement.errors import DomainError, EasementError
from easement.kernels import spiral


def _layout(shape="clothoid", axis="centreline"):
    return CantLayout((CantSegment(0.0, 100.0, 0.0, 0.0), CantSegment(100.0, 80.0, 0.0, 0.12, shape),
                       CantSegment(180.0, 200.0, 0.12, 0.12), CantSegment(380.0, 80.0, 0.12, 0.0, shape),
                       CantSegment(460.0, 40.0, 0.0, 0.0)), axis=axis)


def test_constant_cant_and_the_linear_ramp_in_closed_form():
    layout = _layout()
    s = np.linspace(100.0, 180.0, 81)
    np.testing.assert_allclose(layout.cant(s), 0.12 * (s - 100.0) / 80.0, rtol=0, atol=1e-16)
    np.testing.assert_allclose(layout.cant_gradient(s[:-1]), 0.0015, rtol=0, atol=1e-18)
    assert layout.cant(250.0) == 0.12 and layout.cant_gradient(250.0) == 0.0
    exit_ramp = np.linspace(380.0, 460.0, 9)
    np.testing.assert_allclose(layout.cant(exit_ramp), 0.12 * (460.0 - exit_ramp) / 80.0, rtol=0, atol=1e-16)
    assert layout.start_station == 0.0 and layout.end_station == 500.0


@pytest.mark.parametrize("shape", spiral.FAMILY_NAMES)
def test_every_family_ramp_is_its_law_and_its_gradient_integrates_to_the_cant(shape):
    layout = _layout(shape)
    s = np.linspace(100.0, 180.0, 2001)
    np.testing.assert_allclose(layout.cant(s), 0.12 * spiral.law(shape, (s - 100.0) / 80.0), atol=1e-15)
    s = s[:-1]  # at 180 m the next (constant) segment holds
    gradient = layout.cant_gradient(s)
    trapezoid = np.concatenate(([0.0], np.cumsum(0.5 * (gradient[1:] + gradient[:-1]) * np.diff(s))))
    np.testing.assert_allclose(trapezoid, layout.cant(s), atol=1e-7)  # an independent integration of dD/ds


def test_rail_heights_follow_the_axis_and_keep_right_minus_left():
    for axis in ("centreline", "inner_rail"):
        layout = _layout(axis=axis)
        s = np.array([50.0, 140.0, 250.0])
        left, right = layout.rail_heights(s)
        np.testing.assert_allclose(right - left, layout.cant(s), atol=1e-16)
    left, right = _layout(axis="inner_rail").rail_heights([250.0])
    assert left.tolist() == [0.0] and right.tolist() == [0.12]
    right_turn = CantLayout((CantSegment(0.0, 10.0, -0.1, -0.1),), axis="inner_rail")
    assert [h.tolist() for h in right_turn.rail_heights([5.0])] == [[0.1], [0.0]]
    assert [h.tolist() for h in CantLayout((CantSegment(0.0, 10.0, -0.1, -0.1),)).rail_heights([5.0])] == [[0.05],
                                                                                                         [-0.05]]


def test_rail_offsets_keep_the_head_distance():
    for axis in ("centreline", "inner_rail"):
        layout = _layout(axis=axis)
        s = np.linspace(0.0, 500.0, 11)
        (left, right), (hl, hr) = layout.rail_offsets(s), layout.rail_heights(s)
        np.testing.assert_allclose(np.hypot(left - right, hr - hl), 1.5, rtol=0, atol=1e-15)
    left, right = _layout(axis="inner_rail").rail_offsets([250.0])
    assert left[0] == 0.75 and right[0] == pytest.approx(0.75 - np.sqrt(1.5**2 - 0.12**2), abs=1e-15)


def test_a_junction_takes_the_later_segment_and_stations_keep_their_shape():
    layout = CantLayout((CantSegment(0.0, 10.0, 0.0, 0.0), CantSegment(10.0, 10.0, 0.05, 0.05)))
    assert layout.cant(10.0) == 0.05 and layout.cant([[0.0, 20.0]]).shape == (1, 2)


@pytest.mark.parametrize("make, field", [
    (lambda: CantSegment(0.0, 0.0, 0.0, 0.0), "length"),
    (lambda: CantSegment(float("nan"), 1.0, 0.0, 0.0), "start_station"),
    (lambda: CantSegment(0.0, 1.0, 0.0, "x"), "end_cant"),
    (lambda: CantSegment(0.0, 1.0, 0.0, 0.1), "end_cant"),
    (lambda: CantSegment(0.0, 1.0, 0.0, 0.1, "cubic-parabola"), "shape"),
    (lambda: CantSegment(0.0, 1.0, 0.0, 0.1, "curvature"), "follows"),
    (lambda: CantSegment(0.0, 1.0, 0.0, 0.1, "clothoid", follows=object()), "follows"),
    (lambda: CantLayout(()), "segments"),
    (lambda: CantLayout((1.0,)), "segments[0]"),
    (lambda: CantLayout((CantSegment(0.0, 1.0, 0.0, 0.0), CantSegment(2.0, 1.0, 0.0, 0.0))),
     "segments[1].start_station"),
    (lambda: CantLayout((CantSegment(0.0, 1.0, 0.0, 0.0),), rail_distance=0.0), "rail_distance"),
    (lambda: CantLayout((CantSegment(0.0, 1.0, 0.0, 0.0),), axis="outer_rail"), "axis"),
])
def test_bad_values_name_their_field(make, field):
    with pytest.raises(EasementError) as caught:
        make()
    assert caught.value.field == field


def test_stations_outside_the_layout_are_a_domain_error():
    with pytest.raises(DomainError) as caught:
        _layout().cant([0.0, 500.1])
    assert caught.value.field == "stations[1]"
    assert "curvature" in CANT_SHAPES and "constant" in CANT_SHAPES


def test_a_route_carries_a_cant_layout_that_covers_it():
    from easement.alignment import PI, ArcSpec, HorizontalAlignment, Route

    h = HorizontalAlignment.from_pis((0.0, 0.0), [PI(500.0, 0.0, ArcSpec(300.0))], (800.0, 400.0))
    whole = CantLayout((CantSegment(0.0, h.end_station, 0.0, 0.0),))
    assert Route(h, cant=whole).cant is whole and Route(h).cant is None
    with pytest.raises(EasementError) as caught:
        Route(h, cant=CantLayout((CantSegment(0.0, 900.0, 0.0, 0.0),)))
    assert caught.value.field == "cant.segments"
    with pytest.raises(EasementError) as caught:
        Route(h, cant="0.1")
    assert caught.value.field == "cant"


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

_any = st.one_of(st.none(), st.booleans(), st.integers(-3, 3), st.floats(allow_nan=True, allow_infinity=True),
                 st.text(max_size=4), st.sampled_from(["clothoid", "bloss", "curvature", "constant", "inner_rail"]),
                 st.lists(st.floats(-1, 1), max_size=2))


@settings(max_examples=300)
@given(args=st.lists(_any, min_size=4, max_size=6), axis=_any, rail=_any)
def test_random_values_are_refused_with_a_field_or_accepted(args, axis, rail):
    from easement.alignment.cant import CurveCant, Train
    from easement.alignment.cant_checks import CantLimits

    for make in (lambda: CantSegment(*args[:5]), lambda: CantLayout((CantSegment(0.0, 1.0, 0.0, 0.0),), rail, axis),
                 lambda: CurveCant(*args[:4]), lambda: Train(*args[:3]), lambda: CantLimits(max_cant=args[0]),
                 lambda: CantLayout(args)):
        try:
            make()
        except EasementError as error:
            assert error.field, error


@pytest.mark.parametrize("profile", [True, None, 5, "xy", {"a": 1}])
def test_a_train_profile_that_is_no_sequence_names_its_field(profile):
    from easement.alignment.cant import Train

    with pytest.raises(EasementError) as caught:
        Train("x", 10.0, profile)
    assert caught.value.field in ("profile", "profile[0]")
