"""Gauss–Legendre quadrature and monotone inversion against closed forms."""

from math import factorial, sqrt

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from easement.kernels import quadrature as q

EPS = np.finfo(float).eps
settings_fast = settings(max_examples=60, deadline=None)


# ---------------------------------------------------------------------------
# gauss_legendre
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("count", [1, 2, 3, 5, 8, 13, 20, 32, 50])
def test_rule_shape_order_and_weights_sum_to_one(count):
    nodes, weights = q.gauss_legendre(count)
    assert nodes.shape == weights.shape == (count,)
    assert np.all((nodes > 0) & (nodes < 1)) and np.all(np.diff(nodes) > 0)
    assert np.all(weights > 0)
    assert abs(weights.sum() - 1.0) <= count * EPS
    # Symmetric about 1/2.
    np.testing.assert_allclose(nodes + nodes[::-1], 1.0, rtol=0, atol=2 * EPS)
    np.testing.assert_allclose(weights, weights[::-1], rtol=4 * EPS, atol=0)


def test_small_rules_closed_forms():
    nodes, weights = q.gauss_legendre(1)
    assert nodes.tolist() == [0.5] and weights.tolist() == [1.0]
    nodes, weights = q.gauss_legendre(2)
    half = 0.5 / sqrt(3)
    np.testing.assert_allclose(nodes, [0.5 - half, 0.5 + half], rtol=2 * EPS)
    np.testing.assert_allclose(weights, [0.5, 0.5], rtol=2 * EPS)
    nodes, weights = q.gauss_legendre(3)
    half = 0.5 * sqrt(0.6)
    np.testing.assert_allclose(nodes, [0.5 - half, 0.5, 0.5 + half], rtol=2 * EPS)
    np.testing.assert_allclose(weights, [5 / 18, 4 / 9, 5 / 18], rtol=2 * EPS)


@pytest.mark.parametrize("count", range(1, 31))
def test_rule_is_exact_up_to_degree_2n_minus_1(count):
    nodes, weights = q.gauss_legendre(count)
    for j in range(2 * count):
        # ∫_0^1 x^j dx = 1 / (j + 1).  The nodes and weights themselves carry
        # absolute errors of a few ulps (numpy's leggauss), which pass into the
        # sum unamplified: sum_k w_k j x_k^(j-1) dx_k ~ dx.
        assert abs(weights @ nodes**j - 1.0 / (j + 1)) <= count * EPS


@pytest.mark.parametrize("count", range(1, 9))
def test_rule_error_at_degree_2n(count):
    # Gauss–Legendre on [0, 1]: E(f) = f^(2n)(ξ) (n!)^4 / ((2n + 1) ((2n)!)^3),
    # so for f = x^(2n) the error is exactly (n!)^4 / ((2n + 1) ((2n)!)^2) > 0.
    nodes, weights = q.gauss_legendre(count)
    n = count
    want = factorial(n) ** 4 / ((2 * n + 1) * factorial(2 * n) ** 2)
    got = 1.0 / (2 * n + 1) - weights @ nodes ** (2 * n)
    assert abs(got - want) <= 4 * count * EPS


def test_rule_is_cached_and_read_only():
    nodes, weights = q.gauss_legendre(7)
    again = q.gauss_legendre(7)
    assert again[0] is nodes and again[1] is weights
    assert not nodes.flags.writeable and not weights.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        nodes[0] = 0.0
    with pytest.raises(ValueError, match="read-only"):
        weights += 1.0


def test_docstring_values():
    nodes, weights = q.gauss_legendre(3)
    assert round(float(weights.sum()), 15) == 1.0
    assert abs(weights @ nodes**5 - 1 / 6) <= 4 * EPS


# ---------------------------------------------------------------------------
# integrate
# ---------------------------------------------------------------------------


@st.composite
def polynomials(draw, max_degree=39):
    degree = draw(st.integers(0, max_degree))
    coef = draw(st.lists(st.floats(-10, 10), min_size=degree + 1, max_size=degree + 1))
    return np.array(coef)


@settings_fast
@given(polynomials(), st.lists(st.tuples(st.floats(-2, 2), st.floats(-2, 2)), min_size=1, max_size=5))
def test_integrate_is_exact_for_polynomials_of_degree_up_to_2n_minus_1(coef, intervals):
    poly = np.polynomial.Polynomial(coef)
    count = max(1, (len(coef) + 1) // 2)  # 2 count - 1 >= degree
    a = np.array([x for x, _ in intervals])
    b = np.array([y for _, y in intervals])
    got = q.integrate(poly, a, b, count=count)
    assert got.shape == a.shape
    anti = poly.integ()
    want = anti(b) - anti(a)
    # Error scale: the integral of |p| bounded by that of sum |c_j| |x|^j.
    absanti = np.polynomial.Polynomial(np.abs(coef)).integ()
    scale = np.abs(absanti(np.abs(b)) * np.sign(b) - absanti(np.abs(a)) * np.sign(a))
    scale = np.maximum(scale, absanti(np.maximum(np.abs(a), np.abs(b))))
    assert np.all(np.abs(got - want) <= 8 * len(coef) * EPS * scale + 1e-300)


def test_integrate_reversed_and_zero_width_intervals():
    f = np.exp
    got = q.integrate(f, np.array([0.0, 1.0, 0.3]), np.array([1.0, 0.0, 0.3]))
    e1 = np.e - 1.0
    np.testing.assert_allclose(got[:2], [e1, -e1], rtol=2 * EPS)
    assert got[2] == 0.0


@pytest.mark.parametrize("pieces", [1, 2, 3, 8])
def test_integrate_pieces_is_a_composite_rule(pieces):
    # |x - k/pieces| kinks sit on piece boundaries; one node per piece is then
    # exact for this piecewise linear integrand.
    f = lambda x: np.abs(x * pieces - np.floor(x * pieces) - 0.5)  # noqa: E731
    got = q.integrate(f, np.array([0.0]), np.array([1.0]), count=1, pieces=pieces)
    assert got.tolist() == [0.0]  # midpoint rule hits the zeros of the saw
    g = lambda x: np.abs(x - 0.5)  # noqa: E731
    if pieces % 2 == 0:
        assert abs(q.integrate(g, np.array([0.0]), np.array([1.0]), count=1, pieces=pieces)[0] - 0.25) <= 2 * EPS
    # And composite = sum of the rule on each piece.
    a, b = np.array([0.2]), np.array([1.7])
    edges = np.linspace(a[0], b[0], pieces + 1)
    parts = sum(q.integrate(np.cos, edges[i : i + 1], edges[i + 1 : i + 2], count=5)[0] for i in range(pieces))
    whole = q.integrate(np.cos, a, b, count=5, pieces=pieces)[0]
    assert abs(whole - parts) <= 8 * EPS


def test_integrate_scalar_ends():
    got = q.integrate(lambda x: x**3, 0.0, 2.0, count=2)
    assert np.ndim(got) == 0 and abs(got - 4.0) <= 4 * EPS
