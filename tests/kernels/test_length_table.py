"""The tabulated arc length of a parametric curve (length_table, length_at) against closed forms.

References: the arc length of the parabola y = x²/2,
l(x) = (x√(1+x²) + asinh x)/2, and polynomial integrands that a Gauss–Legendre
rule integrates exactly.
"""

import math

import numpy as np
import pytest

from easement.errors import ConvergenceWarning
from easement.kernels import quadrature as q


def parabola_length(x):
    x = np.asarray(x, dtype=float)
    return 0.5 * (x * np.sqrt(1.0 + x * x) + np.arcsinh(x))


def parabola_speed(x):
    return np.sqrt(1.0 + np.asarray(x, dtype=float) ** 2)


def test_table_of_a_polynomial_integrand_is_exact():
    # ∫ 3x² = x³: exact for any rule of 2+ nodes; one piece per span suffices, then one doubling confirms it.
    table = q.length_table(lambda x: 3.0 * x * x, [0.0, 1.0, 2.0, 4.0])
    np.testing.assert_allclose(table.cumulative, [0.0, 1.0, 8.0, 64.0], rtol=1e-15)
    assert table.pieces.tolist() == [2, 2, 2]
    np.testing.assert_allclose(table.edge_lengths, table.edges**3, rtol=1e-14, atol=1e-15)
    assert table.edges[0] == 0.0 and table.edges[-1] == 4.0 and table.edge_lengths[-1] == table.cumulative[-1]
    for array in table:
        assert not array.flags.writeable


def test_each_span_refines_on_its_own():
    # sqrt(1 + (a x)^2) is easy for small a and hard for large a: the hard span takes more
    # pieces, the easy one keeps few (before issue 10 every span took the hardest one's count).
    breaks = [0.0, 1.0, 2.0]
    speed = lambda x: np.where(x < 1.0, np.sqrt(1.0 + (0.1 * x) ** 2), np.sqrt(1.0 + (400.0 * (x - 1.0)) ** 2))  # noqa: E731
    table = q.length_table(speed, breaks)
    assert table.pieces[0] < table.pieces[1]
    exact_first = parabola_length(0.1) / 0.1
    exact_second = parabola_length(400.0) / 400.0
    assert table.cumulative[1] == pytest.approx(exact_first, rel=1e-14)
    assert table.cumulative[2] - table.cumulative[1] == pytest.approx(exact_second, rel=1e-13)
    assert table.edges.size == table.pieces.sum() + 1 and np.all(np.diff(table.edges) > 0)


def test_pieces_are_bounded():
    # A kink the rule never resolves: the work stops at max_pieces.
    with pytest.warns(ConvergenceWarning, match="at 64 pieces"):
        table = q.length_table(lambda x: np.abs(x - 1.0 / math.pi) + 1.0, [0.0, 1.0], max_pieces=64)
    assert table.pieces.tolist() == [64]
    exact = 1.0 + 0.5 * ((1.0 / math.pi) ** 2 + (1.0 - 1.0 / math.pi) ** 2)
    assert table.cumulative[-1] == pytest.approx(exact, rel=1e-5)


@pytest.fixture(scope="module")
def parabola():
    breaks = np.array([0.0, 0.7, 1.5, 3.0])
    return breaks, q.length_table(parabola_speed, breaks)


def test_length_at_is_the_closed_form(parabola):
    breaks, table = parabola
    x = np.concatenate([np.linspace(0.0, 3.0, 1001), breaks, table.edges])
    got = q.length_at(parabola_speed, breaks, table, x)
    np.testing.assert_allclose(got, parabola_length(x), rtol=2e-15, atol=2e-15)
    assert got[x == 3.0][0] == table.cumulative[-1]  # the end is the table's total exactly


def test_many_points_are_chunked_with_the_same_results(parabola, monkeypatch):
    breaks, table = parabola
    x = np.linspace(0.0, 3.0, 5000)
    stations = q.length_at(parabola_speed, breaks, table, x)
    monkeypatch.setattr(q, "CHUNK_NODES", 7 * q.NODES)  # chunks of 7 points
    np.testing.assert_array_equal(q.length_at(parabola_speed, breaks, table, x), stations)


def test_evaluations_grow_linearly_with_the_points(parabola):
    # One rule of NODES evaluations per point: a count, not a time.
    breaks, table = parabola
    seen = []

    def counted(x):
        seen.append(np.size(x))
        return parabola_speed(x)

    for n in (100, 1000):
        seen.clear()
        q.length_at(counted, breaks, table, np.linspace(0.1, 3.0, n))
        assert sum(seen) == n * q.NODES
