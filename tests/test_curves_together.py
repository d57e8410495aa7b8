"""curves.stack_pieces and curves.search_together: many curves as one store, and one shape search for all.

Each row of the stacked store is its curve's own numbers, and each curve's shape search found together is bit
for bit the one it finds alone: against fresh copies of the same curves, and against closed forms.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from easement import piecewise
from easement.conditions import Conditions, EndCondition
from easement.construct import design
from easement.curves import TransitionCurve, search_together, stack_pieces
from easement.errors import EasementError
from easement.kernels import bspline
from easement.reference import example_conditions

from .test_curves import polynomial_curve

# y = x³/3000 − x²/20 + x/2 on [0, 200]: y'' = x/500 − 1/10 is 0 at x = 50, the one inflection.
CUBIC = (0.0, 0.5, -0.05, 1.0 / 3000.0)
INFLECTION = 50.0


def _g2(delta: float, radius: float) -> TransitionCurve:
    """The paper's case c: a Bézier quintic from a straight into an arc of ``radius`` (m), ``delta`` m long."""
    return design(Conditions(delta, EndCondition(y=0.0, angle=0.0, curvature=0.0),
                             EndCondition(y=2.0, angle=2.0, curvature=1 / radius)))


def _copy(curve: TransitionCurve) -> TransitionCurve:
    """The same curve, its shape not searched yet."""
    return TransitionCurve(curve.form, curve.degree, curve.delta, curve.knots, curve.ordinates, curve.conditions)


def _groups():
    """Curves of one degree and span count each: Béziers of the paper's case c, cubic B-splines of case c, cubics."""
    c = example_conditions("c")
    yield [_g2(d, r) for d, r in ((80.0, 300.0), (100.0, 500.0), (150.0, 1200.0))]
    yield [design(c, "bspline", degree=3, interior_knots=k) for k in ([0.3, 0.7], [0.5, 0.6], [0.2, 0.9])]
    yield [polynomial_curve(CUBIC), polynomial_curve(CUBIC, delta=120.0), polynomial_curve((0.0, 0.0, 1e-3, -1e-6))]


def _same_search(got: piecewise.Found, want: piecewise.Found) -> None:
    for a, b in zip(got.shape.inflections + got.shape.extrema + got.z_roots,
                    want.shape.inflections + want.shape.extrema + want.z_roots):
        assert a.dtype == b.dtype and a.tolist() == b.tolist()


@pytest.mark.parametrize("group", list(_groups()), ids=["bezier5", "bspline3", "cubic"])
def test_each_row_of_the_stack_is_its_curve_bit_for_bit(group):
    pieces = stack_pieces(group)
    assert pieces.size == len(group) and pieces.degree == group[0].degree
    for row, curve in enumerate(group):
        own = curve.pieces
        assert pieces.breaks[row].tolist() == own.breaks[0].tolist()
        assert pieces.widths[row].tolist() == own.widths[0].tolist()
        for got, want in zip(pieces.by_order, own.by_order, strict=True):
            assert got[row].tolist() == want[0].tolist()
        x = np.linspace(0.0, curve.delta, 11)
        for order in range(curve.degree + 1):
            got = piecewise.evaluate(pieces, np.full(x.size, row), x, order)
            assert got.tolist() == np.asarray(curve.derivative(x, order)).tolist()
    # A curve's store is itself stacked once: the same numbers.
    alone = stack_pieces(group[:1])
    assert alone.breaks.tolist() == group[0].pieces.breaks.tolist()


def test_the_stack_has_the_curves_end_abscissae_and_values():
    a, b = _g2(80.0, 400.0), _g2(100.0, 400.0)
    both = stack_pieces(iter([a, b]))  # any iterable, read once
    assert both.breaks[:, 0].tolist() == [0.0, 0.0] and both.breaks[:, -1].tolist() == [80.0, 100.0]
    # y(Δ) = 2 m and y'(Δ) = tan 2°, the conditions at the end, at both rows.
    end = np.array([80.0, 100.0])
    assert piecewise.evaluate(both, np.array([0, 1]), end, 0) == pytest.approx([2.0, 2.0], abs=1e-12)
    assert piecewise.evaluate(both, np.array([0, 1]), end, 1) == pytest.approx([np.tan(np.radians(2.0))] * 2,
                                                                               rel=1e-12)


@pytest.mark.parametrize("group", list(_groups()), ids=["bezier5", "bspline3", "cubic"])
def test_search_together_is_each_curves_own_search_bit_for_bit(group):
    alone = [_copy(c) for c in group]
    assert not any(c.shape_searched for c in group)
    pieces, found = search_together(group)
    assert all(c.shape_searched for c in group) and not any(c.shape_searched for c in alone)
    _same_search(found, piecewise.shape_and_z_roots(stack_pieces(alone)))
    for curve, own in zip(group, alone):
        _same_search(curve.shape_search, own.shape_search)
        assert curve.inflections().tolist() == own.inflections().tolist()
        assert curve.curvature_extrema() == own.curvature_extrema()
        assert curve.max_abs_curvature() == own.max_abs_curvature()
        for speed in (0.0, 20.0, 120 / 3.6):
            assert curve.max_abs_z(speed) == own.max_abs_z(speed)
    # The batched max |κ| and max |z| on what search_together gives are each curve's own.
    xk, k = piecewise.max_abs_curvature(pieces, extrema=found.shape.extrema)
    xz, z = piecewise.max_abs_z(pieces, 25.0, z_roots=found.z_roots)
    for row, own in enumerate(alone):
        assert (float(xk[row]), float(k[row])) == own.max_abs_curvature()
        assert (float(xz[row]), float(z[row])) == own.max_abs_z(25.0)


def test_search_together_finds_the_closed_form_inflection():
    # The cubic's one inflection, x = 50 m on either Δ, to a few ulps; the parabola-like quadratic term
    # of the third curve (y'' = 2e-3 − 6e-6 x) changes sign at x = 1000/3 m, beyond its Δ = 200 m: none.
    group = [polynomial_curve(CUBIC), polynomial_curve(CUBIC, delta=120.0), polynomial_curve((0.0, 0.0, 1e-3, -1e-6))]
    search_together(group)
    for curve in group[:2]:
        (x,) = curve.inflections()
        assert abs(x - INFLECTION) <= 8 * np.spacing(INFLECTION)
        assert curve.shape_search.shape.inflections[1].tolist() == [0]  # rows are the curve's own: 0
    assert group[2].inflections().size == 0
    # The extrema of κ found together are where dκ/dl = 0 and hold κ there, on each side of the inflection.
    extrema = group[0].curvature_extrema()
    assert len(extrema) == 2 and extrema[0].x < INFLECTION < extrema[1].x
    for e in extrema:
        assert abs(group[0].curvature_rate(e.x)) < 1e-12 and e.curvature == pytest.approx(group[0].curvature(e.x))


def test_a_curve_searched_already_keeps_its_search():
    a, b = _g2(80.0, 300.0), _g2(90.0, 350.0)
    kept = a.shape_search
    assert a.shape_searched and not b.shape_searched
    search_together([a, b])
    assert a.shape_search is kept and b.shape_searched
    _same_search(b.shape_search, _copy(b).shape_search)


def test_bad_input_names_the_field():
    bezier, quartic = _g2(80.0, 300.0), polynomial_curve(CUBIC, elevate=1)
    two, three = (polynomial_curve(CUBIC, form="bspline", interior=knots) for knots in ([0.5], [0.3, 0.6]))
    cases = [
        ([], "curves"),
        (None, "curves"),
        (3.5, "curves"),
        ("curves", "curves"),
        ([bezier, 3], "curves[1]"),
        ([None], "curves[0]"),
        ([bezier, quartic], "curves[1]"),  # degree 5, then 4
        ([two, two, three], "curves[2]"),  # degree 3 each, 2 spans, then 3
    ]
    assert bezier.degree != quartic.degree
    for value, field in cases:
        for function in (stack_pieces, search_together):
            with pytest.raises(EasementError) as error:
                function(value)
            assert error.value.field == field, (value, str(error.value))
    with pytest.raises(EasementError, match="degree 4 with 1 spans; .* degree 5 and 1 spans") as error:
        stack_pieces([bezier, quartic])
    assert error.value.value is quartic
    # A store that is not a TransitionCurve's stacks, but keeps no search.
    with pytest.raises(EasementError, match="not a TransitionCurve") as error:
        search_together([bezier, _Store(bezier.pieces)])
    assert error.value.field == "curves[1]"
    assert stack_pieces([bezier, _Store(bezier.pieces)]).size == 2


class _Store:
    """Anything with a store (as an alignment's vertical curve has its curve's)."""

    def __init__(self, pieces):
        self.pieces = pieces


@st.composite
def _curve(draw):
    degree = draw(st.integers(2, 5))
    form = draw(st.sampled_from(["bezier", "bspline"]))
    interior = [] if form == "bezier" else sorted(draw(st.sets(st.sampled_from([0.2, 0.35, 0.5, 0.8]), max_size=2)))
    knots = bspline.clamped(degree, interior) if interior else bspline.clamped(degree)
    count = knots.size - degree - 1
    ordinates = draw(st.lists(st.floats(-5.0, 5.0), min_size=count, max_size=count))
    return TransitionCurve(form, degree, draw(st.floats(10.0, 500.0)), knots, np.array(ordinates))


@settings(max_examples=40)
@given(st.lists(_curve(), min_size=1, max_size=4))
def test_fuzz_search_together_alone_or_refused(curves):
    # Random curves: stacked and searched when they share degree and span count (each then bit for bit its own
    # search), else refused naming the first entry that differs.
    alone = [_copy(c) for c in curves]
    key = (curves[0].degree, curves[0].breakpoints.size)
    differs = [i for i, c in enumerate(curves) if (c.degree, c.breakpoints.size) != key]
    try:
        search_together(curves)
    except EasementError as error:
        assert differs and error.field == f"curves[{differs[0]}]"
        return
    assert not differs
    for curve, own in zip(curves, alone):
        _same_search(curve.shape_search, own.shape_search)
        assert curve.max_abs_z(20.0) == own.max_abs_z(20.0)


@settings(max_examples=60)
@given(st.one_of(st.none(), st.integers(), st.floats(), st.text(max_size=3),
                 st.lists(st.one_of(st.none(), st.integers(), st.floats(), st.text(max_size=3),
                                    st.sampled_from([polynomial_curve(CUBIC)])), max_size=3)))
def test_fuzz_bad_input_ends_in_an_error_with_a_field(value):
    for function in (stack_pieces, search_together):
        try:
            function(value)
        except EasementError as error:
            assert error.field is not None and (error.field == "curves" or error.field.startswith("curves["))
