"""The trials of split and prune: their first guess (the chain's own heading), the arc trial, and the stall stop.

A trial changes a fitted chain's layout (a transition split at κ = 0, an arc put between two transitions, transitions
merged, an element dropped, a transition made an arc) and is refitted; its first guess is
:func:`easement.fitting.solve.trial_start`, the least squares of its heading against the chain's own.  A run stops
once it stalls (:class:`easement.fitting.solve._Progress`).
"""

import math
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from easement.fitting import model
from easement.fitting.segment import Piece
from easement.fitting.solve import (STALL_FRACTION, STALL_ITERATIONS, Chain, FitSettings, _Progress, heading_basis,
                                    initial, pieces_of, solve, trial_start)

START = np.array([431000.0, 5402000.0])


def _exact_chain(pieces, family="clothoid", direction=0.4):
    """The chain of ``pieces`` (their levels as they stand) with its own points as the survey: offsets 0, cost 0."""
    layout, x, base, normal = initial(pieces, family, START, direction)
    s = np.linspace(0.0, float(np.sum(layout.lengths(x))), 400)
    q, _, _, _ = model.evaluate(layout, x, base, normal, s)
    return Chain(layout, x, base, normal, s, np.zeros_like(s), 0.0, 0.003), q


def _offsets(layout, x, base, normal, q, s):
    return model.project(layout, x, base, normal, q, s)[1]


def _s_curve():
    """Line, a clothoid from 0 to 1/600 and one back to 0 (a curve without its arc), line."""
    k = 1 / 600.0
    return [Piece("line", 0.0, 200.0, 0.0, 0.0), Piece("transition", 200.0, 320.0, 0.0, k),
            Piece("transition", 320.0, 440.0, k, 0.0), Piece("line", 440.0, 800.0, 0.0, 0.0)]


def _turn(layout, x):
    k0, k1 = model.element_curvatures(layout, x)
    return float(np.sum(0.5 * (k0 + k1) * layout.lengths(x)))


def test_an_arc_trial_follows_the_chains_heading():
    """An arc of 60 m put between two transitions of 120 m that meet at 1/600 (shortened to 90 m): with the levels
    as they stand the trial turns 0.25 rad where the chain turns 0.2, and its points are metres off; fitted to the
    chain's heading it turns as the chain does and they are centimetres off."""
    chain, q = _exact_chain(_s_curve())
    pieces = pieces_of(chain)
    a, b = pieces[1], pieces[2]
    half = 0.25 * min(a.end - a.start, b.end - b.start)
    arc = Piece("arc", a.end - half, b.start + half, a.end_curvature, a.end_curvature)
    trial = pieces[:1] + [replace(a, end=a.end - half), arc, replace(b, start=b.start + half)] + pieces[3:]
    naive = initial(trial, "clothoid", chain.base, float(chain.x[1]))
    warm = trial_start(chain, trial)
    assert _turn(chain.layout, chain.x) == pytest.approx(0.2, rel=1e-12)
    assert _turn(naive[0], naive[1]) == pytest.approx(0.25, rel=1e-12)
    assert _turn(warm[0], warm[1]) == pytest.approx(0.2, rel=5e-3)  # 0.2006
    far = np.max(np.abs(_offsets(*naive, q, chain.station)))
    near = np.max(np.abs(_offsets(*warm, q, chain.station)))
    assert far > 10.0 and near < 0.2


def test_a_merge_trial_of_one_clothoid_is_the_chain_itself():
    """Two clothoid transitions on one ramp (0 to 1/1200 to 1/600) are one clothoid: the merged trial's first guess
    is the chain to a micrometre, its level 1/600."""
    k = 1 / 600.0
    pieces = [Piece("line", 0.0, 200.0, 0.0, 0.0), Piece("transition", 200.0, 260.0, 0.0, k / 2),
              Piece("transition", 260.0, 320.0, k / 2, k), Piece("arc", 320.0, 600.0, k, k)]
    chain, q = _exact_chain(pieces)
    merged = [pieces[0], Piece("transition", 200.0, 320.0, 0.0, 0.0), pieces[3]]  # levels unknown: 0
    layout, x, base, normal = trial_start(chain, merged)
    assert np.max(np.abs(_offsets(layout, x, base, normal, q, chain.station))) < 1e-6
    assert layout.levels(x)[0] == pytest.approx(k, rel=1e-9)


@pytest.mark.parametrize("family", ["polynomial", "cubic-parabola", "polynomial-d"])
def test_a_graph_familys_trial_starts_from_its_pieces(family):
    """A graph family's heading is a clothoid's to first order only (fitted to its own heading, a reverse curve of
    them is 0.3-0.5 m off its points): its trials start from the pieces' levels, which are the chain itself."""
    k = 1 / 600.0
    pieces = [Piece("line", 0.0, 200.0, 0.0, 0.0), Piece("transition", 200.0, 320.0, 0.0, k),
              Piece("arc", 320.0, 500.0, k, k), Piece("transition", 500.0, 620.0, k, 0.0),
              Piece("transition", 620.0, 740.0, 0.0, -k), Piece("arc", 740.0, 900.0, -k, -k),
              Piece("line", 900.0, 1100.0, 0.0, 0.0)]
    chain, q = _exact_chain(pieces, family=family)
    layout, x, base, normal = trial_start(chain, pieces_of(chain))
    assert layout.family == family
    assert np.max(np.abs(_offsets(layout, x, base, normal, q, chain.station))) < 1e-6


#: A curvature of a fitted level, 1/m: a subnormal one overflows in the spiral kernel (not a fit's concern).
_CURVATURE = st.floats(-1 / 300, 1 / 300).filter(lambda k: abs(k) >= 1e-7)


@settings(max_examples=40, deadline=None)
@given(_CURVATURE | st.just(0.0), _CURVATURE, st.floats(30.0, 200.0), st.floats(30.0, 200.0),
       st.floats(0.05, 0.95), st.floats(-math.pi, math.pi))
def test_a_trials_heading_is_the_best_its_layout_has(k1, k2, t1, t2, where, direction):
    """For any chain and any trial on its pieces (here: one transition cut in two anywhere), the first guess's heading
    is at least as close to the chain's as the pieces' own levels give, and every number is finite."""
    pieces = [Piece("line", 0.0, 100.0, 0.0, 0.0), Piece("transition", 100.0, 100.0 + t1, 0.0, k1),
              Piece("transition", 100.0 + t1, 100.0 + t1 + t2, k1, k2), Piece("arc", 100 + t1 + t2, 400 + t1 + t2,
                                                                              k2, k2)]
    chain, _ = _exact_chain(pieces, direction=direction)
    cut = 100.0 + where * t1
    own = pieces_of(chain)
    trial = own[:1] + [replace(own[1], end=cut, end_curvature=0.0), replace(own[1], start=cut, start_curvature=0.0)] \
        + own[2:]
    total = float(np.sum(chain.layout.lengths(chain.x)))
    s = np.linspace(0.0, total, 300)
    _, theta, _, _ = model.evaluate(chain.layout, chain.x, chain.base, chain.normal, s)

    def misfit(layout, x):
        lengths = layout.lengths(x)
        predicted = x[1] + heading_basis(layout, np.asarray(lengths), s) @ layout.levels(x)
        return float(np.sum((predicted - theta) ** 2))

    warm = trial_start(chain, trial)
    naive = initial(trial, "clothoid", chain.base, float(chain.x[1]))
    assert np.all(np.isfinite(warm[1]))
    assert misfit(warm[0], warm[1]) <= misfit(naive[0], naive[1]) * (1 + 1e-9) + 1e-20


def _step(progress, cost, nfev):
    progress(SimpleNamespace(cost=0.5 * cost, nfev=nfev))


def test_a_run_stops_once_it_stalls():
    """The cost falls by a tenth of the stall's limit per iteration: the run goes on while 10 iterations fall by
    more than the limit, and stops at the first that falls by less."""
    price = 0.01
    progress = _Progress(price)
    for n in range(STALL_ITERATIONS + 1):
        _step(progress, 1.0 - n * 0.2 * STALL_FRACTION * price, n + 1)  # fast: 2x the limit over 10 iterations
    with pytest.raises(StopIteration):
        for n in range(30):
            _step(progress, 0.9 - n * 0.05 * STALL_FRACTION * price, 100 + n)
    assert STALL_ITERATIONS < len(progress.costs) < 2 * STALL_ITERATIONS + 20


def _noisy_survey(pieces, count, seed):
    """``(layout, x, base, normal, q, s)``: the chain of ``pieces`` and ``count`` of its points 1 cm noisy across."""
    layout, x, base, normal = initial(pieces, "clothoid", START, 0.4)
    s = np.linspace(0.0, pieces[-1].end, count)
    q, direction, _, _ = model.evaluate(layout, x, base, normal, s)
    noise = np.random.default_rng(seed).normal(0.0, 0.01, len(s))
    return layout, x, base, normal, q + noise[:, None] * np.column_stack([-np.sin(direction), np.cos(direction)]), s


def _noisy_curve():
    """A curve's points with 1 cm of noise, and a first guess whose arc is 10 % too sharp."""
    k = 1 / 600.0
    pieces = [Piece("line", 0.0, 150.0, 0.0, 0.0), Piece("transition", 150.0, 270.0, 0.0, k),
              Piece("arc", 270.0, 400.0, k, k), Piece("transition", 400.0, 520.0, k, 0.0),
              Piece("line", 520.0, 700.0, 0.0, 0.0)]
    layout, x, base, normal, q, s = _noisy_survey(pieces, 1500, 4)
    guess = x.copy()
    guess[-1] *= 1.1
    return layout, guess, base, normal, q, s


def test_a_solve_that_converges_fast_is_the_same_with_the_stall_rule(monkeypatch):
    """The fit of a curve 1 cm noisy costs 0.143 m² (20 iterations, descending fast to its end): the stall rule
    stops it no earlier than scipy's tolerances; without the rule (a callback that never stops) it is the same."""
    import easement.fitting.solve as solve_module

    layout, x0, base, normal, q, s = _noisy_curve()
    fitted = solve(layout, x0, base, normal, q, s, 0.01, FitSettings())
    assert np.sqrt(np.mean(fitted.offset**2)) == pytest.approx(0.01, rel=0.1)
    assert fitted.cost == pytest.approx(0.1429, abs=1e-4)
    monkeypatch.setattr(solve_module, "STALL_ITERATIONS", 10**6)
    assert np.array_equal(solve(layout, x0, base, normal, q, s, 0.01, FitSettings()).x, fitted.x)


def test_prune_makes_an_arc_of_a_transition_that_hardly_turns():
    """A curve's arc fitted as a transition from 1/600 to 1/590 between its two transitions (seen at 5 cm: bloss,
    seed 3 of the random layouts): prune tries it as an arc at its mean and keeps the arc, one level fewer."""
    from easement.fitting.solve import prune

    k = 1 / 600.0
    truth = [Piece("line", 0.0, 200.0, 0.0, 0.0), Piece("transition", 200.0, 320.0, 0.0, k),
             Piece("arc", 320.0, 500.0, k, k), Piece("transition", 500.0, 620.0, k, 0.0),
             Piece("line", 620.0, 800.0, 0.0, 0.0)]
    _, _, _, _, q, s = _noisy_survey(truth, 2400, 8)
    ramp = truth[:2] + [Piece("transition", 320.0, 500.0, k, 1 / 590.0)] + truth[3:]
    layout, x, base, normal = initial(ramp, "clothoid", START, 0.4)
    chain = solve(layout, x, base, normal, q, s, 0.01, FitSettings())
    assert chain.layout.kinds[2] == "transition"
    pruned = prune(chain, q, 0.01, FitSettings())
    assert pruned.layout.kinds == ("line", "transition", "arc", "transition", "line")
    assert 1 / pruned.layout.levels(pruned.x)[0] == pytest.approx(600.0, rel=2e-3)
    assert np.max(np.abs(np.cumsum(pruned.layout.lengths(pruned.x))[:-1] - [200.0, 320.0, 500.0, 620.0])) < 1.0
