"""One algorithm for the shape of one curve and of many (easement.piecewise).

The single curve is the one-row case of the store the batch uses, so the two
give the same answer to the last bit: the review found them 1.7e-7 m apart on
where max |z| is, with two algorithms.  The root finder is checked on
polynomials with known roots, the hints' real roots against numpy.roots, and
the extrema against dense sampling.
"""

import numpy as np
import pytest

from easement import batch, design, piecewise
from easement.kernels.roots import sign_change_roots
from easement.conditions import Conditions, EndCondition, preset
from easement.reference import EXAMPLE_CASES, example_conditions


def test_roots_of_many_intervals_at_once_are_the_known_ones():
    # (x − 0.3)(x − 0.31)(x − 2.5) on (0, 1) and on (2, 3); x² − 0.25 (a root at 0.5) on (0, 1); x² + 1 none.
    funcs = [lambda x: (x - 0.3) * (x - 0.31) * (x - 2.5), lambda x: (x - 0.3) * (x - 0.31) * (x - 2.5),
             lambda x: x * x - 0.25, lambda x: x * x + 1.0]

    def f(ids, x):
        return np.choose(ids, [g(x) for g in funcs])

    # A hint at each close root (as the polynomial roots give them) separates the pair 0.01 apart.
    roots, before, ids = sign_change_roots(f, [0, 2, 0, 0], [1, 3, 1, 1], [0.3, 0.31], [0, 0], samples=8)
    assert ids.tolist() == [0, 0, 1, 2]
    assert roots == pytest.approx([0.3, 0.31, 2.5, 0.5], abs=1e-15)
    assert before.tolist() == [-1.0, 1.0, -1.0, -1.0]


def test_real_unit_roots_are_numpy_roots():
    rng = np.random.default_rng(2)
    coef = rng.normal(size=(40, 7))
    coef[5, 4:] = 0.0  # a lower degree row
    coef[6] = 0.0      # a zero row has no roots
    got, rows = piecewise._real_unit_roots(coef)
    for k in range(40):
        c = coef[k][: np.flatnonzero(coef[k])[-1] + 1] if coef[k].any() else coef[k][:1]
        want = np.roots(c[::-1]) if c.size > 1 else np.zeros(0)
        want = np.sort(want[(np.abs(want.imag) < 1e-6) & (want.real > 0) & (want.real < 1)].real)
        assert np.sort(got[rows == k]) == pytest.approx(want, abs=1e-12)


def _paper_curves():
    return [design(example_conditions(case), form) for case in EXAMPLE_CASES for form in ("bezier", "bspline")]


def test_a_batch_and_its_curves_agree_to_the_last_bit():
    curves = _paper_curves()
    zx, zv = batch.max_abs_z(curves, 120 / 3.6)
    kx, kv = batch.max_abs_curvature(curves)
    for i, curve in enumerate(curves):
        assert (zx[i], zv[i]) == curve.max_abs_z(120 / 3.6)
        assert (kx[i], kv[i]) == curve.max_abs_curvature()


def test_shape_of_a_batch_is_each_curves_shape():
    curves = [c for c in _paper_curves() if c.form == "bezier" and c.degree == 5]
    pieces = piecewise.Pieces(5, np.concatenate([c.pieces.breaks for c in curves]),
                              np.concatenate([c.pieces.widths for c in curves]),
                              tuple(np.concatenate([c.pieces.by_order[j] for c in curves]) for j in range(6)))
    found = piecewise.shape(pieces)
    for i, curve in enumerate(curves):
        assert found.inflections[0][found.inflections[1] == i].tolist() == curve.inflections().tolist()
        assert found.extrema[0][found.extrema[3] == i].tolist() == [e.x for e in curve.curvature_extrema()]


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_max_abs_z_against_dense_sampling():
    c = Conditions(1229.0, EndCondition(y=50.0),
                   EndCondition(y=0.0, angle=-9.0, curvature=0.01, curvature_rate=1.985890354718233e-05))
    curve = design(c, "bezier")
    x, z = curve.max_abs_z(30.0)
    dense = np.linspace(0, curve.delta, 2_000_001)
    values = curve.z(dense, 30.0)
    i = int(np.argmax(np.abs(values)))
    assert abs(z) >= np.abs(values).max() and z == pytest.approx(values[i], rel=1e-9)
    assert x == pytest.approx(dense[i], abs=2 * curve.delta / 2_000_000)


def test_evaluate_orders_is_evaluate_order_by_order():
    # One pass for several derivative orders gives each order's own evaluation bit for bit, on a
    # B-spline (a span search, both sides of its knots) and on two Béziers of case e (gathers by row).
    spline = design(example_conditions("c"), "bspline", interior_knots=[0.3, 0.7])
    curves = [design(preset("e", delta, EndCondition(angle=25.0), EndCondition(y=0.0, angle=-30.0)))
              for delta in (1030.67, 640.0)]
    two = piecewise.Pieces(curves[0].degree, np.concatenate([c.pieces.breaks for c in curves]),
                           np.concatenate([c.pieces.widths for c in curves]),
                           tuple(np.concatenate([c.pieces.by_order[j] for c in curves])
                                 for j in range(curves[0].degree + 1)))
    d = spline.delta
    for pieces, rows, x in (
        (spline.pieces, np.zeros(5, dtype=int), np.array([0.0, 0.3 * d, 0.5 * d, 0.7 * d, d])),
        (two, np.array([0, 1, 1, 0]), np.array([0.1, 0.0, 1.0, 0.5]) * curves[0].delta),
    ):
        for side in ("right", "left"):
            got = piecewise.evaluate_orders(pieces, rows, x, (1, 2, 3, 4, 9), side)
            for j in (1, 2, 3, 4, 9):
                assert np.array_equal(got[j], piecewise.evaluate(pieces, rows, x, j, side))


def _stacked(curves) -> piecewise.Pieces:
    return piecewise.Pieces(curves[0].degree, np.concatenate([c.pieces.breaks for c in curves]),
                            np.concatenate([c.pieces.widths for c in curves]),
                            tuple(np.concatenate([c.pieces.by_order[j] for c in curves])
                                  for j in range(curves[0].degree + 1)))


def _splines():
    # B-splines of several spans and degrees (knots on the spans' ends, dz/dx's zeros per span) and Béziers.
    c = example_conditions("c")
    return ([design(c, "bspline", degree=p, interior_knots=knots)
             for p, knots in ((2, [0.25, 0.5, 0.75]), (3, [0.3, 0.7]), (4, [0.5]))] + _paper_curves())


def test_one_search_finds_what_the_separate_searches_find_bit_for_bit():
    # shape_and_z_roots is shape() and max_abs_z's zeros of dz/dx in one search: the same bits, for one
    # curve and for a batch of curves of one degree and span count (the speed only scales z).
    for curve in _splines():
        found = piecewise.shape_and_z_roots(curve.pieces)
        alone = piecewise.shape(curve.pieces)
        for got, want in zip(found.shape.inflections + found.shape.extrema, alone.inflections + alone.extrema):
            assert np.array_equal(got, want)
        for speed in (10.0, 120 / 3.6):
            want = piecewise.max_abs_z(curve.pieces, speed)
            got = piecewise.max_abs_z(curve.pieces, speed, z_roots=found.z_roots)
            assert np.array_equal(got, want)
            assert (got[0][0], got[1][0]) == curve.max_abs_z(speed)
    curves = [design(preset("e", delta, EndCondition(angle=25.0), EndCondition(y=0.0, angle=-30.0)))
              for delta in (1030.67, 640.0, 800.0)]
    pieces = _stacked(curves)
    found = piecewise.shape_and_z_roots(pieces, curves=[2, 0])
    for i in (0, 2):
        alone = piecewise.shape(pieces, curves=[i])
        assert found.shape.inflections[0][found.shape.inflections[1] == i].tolist() == alone.inflections[0].tolist()
        assert found.shape.extrema[0][found.shape.extrema[3] == i].tolist() == alone.extrema[0].tolist()
    got = piecewise.max_abs_z(pieces, 20.0, curves=[2, 0], z_roots=found.z_roots)
    want = piecewise.max_abs_z(pieces, 20.0, curves=[2, 0])
    assert np.array_equal(got[0], want[0], equal_nan=True) and np.array_equal(got[1], want[1], equal_nan=True)


def test_z_roots_are_zeros_of_dz_dx_on_their_spans():
    # Each z root brackets a sign change of dz/dx's numerator between adjacent doubles (or is an exact zero).
    for curve in _splines():
        x, c = piecewise.shape_and_z_roots(curve.pieces).z_roots
        assert np.all(c == 0) and np.all((x > 0) & (x < curve.delta))
        rows = np.zeros(x.size, dtype=int)
        below = piecewise._values(curve.pieces, "dz", rows, np.nextafter(x, -np.inf))
        above = piecewise._values(curve.pieces, "dz", rows, np.nextafter(x, np.inf))
        at = piecewise._values(curve.pieces, "dz", rows, x)
        assert np.all((np.sign(below) != np.sign(above)) | (at == 0) | (np.sign(at) != np.sign(below))
                      | (np.sign(at) != np.sign(above)))


def test_sample_counts_per_interval_give_each_interval_its_own_search():
    # One call with a sample count per interval finds, bit for bit, what one call per count finds.
    funcs = [lambda x: np.sin(7.0 * x) - 0.2, lambda x: (x - 0.3) * (x - 0.33) * (x + 1.0), lambda x: np.cos(3.0 * x)]

    def f(ids, x):
        return np.choose(ids, [g(x) for g in funcs])

    a, b, counts = np.array([0.0, 0.0, 1.0]), np.array([2.0, 1.0, 4.0]), np.array([40, 8, 40])
    roots, before, ids = sign_change_roots(f, a, b, [0.3], [1], samples=counts)
    for k in range(3):
        alone = sign_change_roots(lambda i, x: funcs[k](x), a[k:k + 1], b[k:k + 1], [0.3] if k == 1 else (),
                                  [0] if k == 1 else None, samples=int(counts[k]))
        assert roots[ids == k].tolist() == alone[0].tolist() and before[ids == k].tolist() == alone[1].tolist()


def test_a_root_at_an_accurate_hint_is_found_in_a_few_steps(monkeypatch):
    # Case e's B-spline: an extremum's hint is its root to rounding, so false position lands on the hint;
    # a step of a few ULPs inside brackets the root, where halving the sampling's bracket took 45 evaluations.
    curve = design(example_conditions("e"), "bspline")
    calls = []

    def counted(f, *args):
        return sign_change_roots(lambda ids, x: calls.append(x.size) or f(ids, x), *args)

    monkeypatch.setattr(piecewise, "sign_change_roots", counted)
    found = piecewise.shape_and_z_roots(curve.pieces)
    assert len(calls) <= 8
    assert found.shape.extrema[0].tolist() == [e.x for e in curve.curvature_extrema()]
