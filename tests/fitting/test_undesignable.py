"""A graph transition its family cannot design (model._forward_graph raises an error naming ``family``) in the middle
of a fit: a least-squares trial step is stepped back from, a split or prune trial is passed over, and with
``family="best"`` such a family is passed over; only a first guess the family cannot design ends in that error.

A least-squares trial of the paper's polynomials once drove Δ to 101,780 m at R = 487 m (the fuzz of
tests/fitting/test_graph_families.py), and the error stopped the whole fit, every other family of "best" with it.
"""

import numpy as np
import pytest

from easement.alignment.chain import ArcSegment, LineSegment, TransitionSegment
from easement.errors import EasementError
from easement.fitting import FitSettings, fit_points, solve as solve_module
from easement.fitting.segment import Piece
from easement.fitting.solve import initial, solve

from .survey import curve, survey


def _undesignable(after: int, times: int = 1):
    """A stand-in for model.project that raises the family's error on calls after..after+times-1 (counting from 0)."""
    real, calls = solve_module.project, []

    def project(*args, **kwargs):
        calls.append(1)
        if after <= len(calls) - 1 < after + times:
            raise EasementError("family = 'polynomial': its transition cannot be designed", field="family",
                                value="polynomial")
        return real(*args, **kwargs)

    return project, calls


def _arc_points():
    from easement.alignment import HorizontalAlignment

    road = HorizontalAlignment.from_elements((0.0, 0.0), 90.0, [LineSegment(100.0), ArcSegment(400.0, 80.0)])
    rng = np.random.default_rng(4)
    s = np.sort(rng.uniform(0.0, road.length, 300))
    return road.point(s) + rng.normal(0.0, 0.002, (300, 2)), s


def _solve(points, s):
    layout, x0, base, normal = initial([Piece("line", 0.0, 95.0, 0.0, 0.0), Piece("arc", 95.0, 180.0, 0.002, 0.002)],
                                       "clothoid", points[0], 0.01)
    return solve(layout, x0, base, normal, points, s, 0.002, FitSettings())


def test_a_trial_step_the_family_cannot_design_is_stepped_back_from(monkeypatch):
    points, s = _arc_points()
    plain = _solve(points, s)
    project, calls = _undesignable(after=2)  # the first trial step after the first guess and its Jacobian
    monkeypatch.setattr(solve_module, "project", project)
    stepped = _solve(points, s)
    assert len(calls) > 3
    assert stepped.cost == pytest.approx(plain.cost, rel=1e-6)
    assert 1.0 / stepped.x[-1] == pytest.approx(1.0 / plain.x[-1], rel=1e-6) == pytest.approx(400.0, rel=1e-3)


def test_a_first_guess_the_family_cannot_design_names_the_family(monkeypatch):
    points, s = _arc_points()
    project, _ = _undesignable(after=0)
    monkeypatch.setattr(solve_module, "project", project)
    with pytest.raises(EasementError) as error:
        _solve(points, s)
    assert error.value.field == "family"


@pytest.mark.slow
def test_best_passes_over_a_family_that_cannot_be_designed(monkeypatch):
    """Every design of the paper's polynomials refused: "best" fits with the others (the clothoid's curve is
    recovered), and the polynomial alone is refused naming family."""
    from easement.fitting import model

    real = model._forward_graph

    def refuse(family, delta, curvature):
        if family.startswith("polynomial"):
            raise EasementError(f"family = {family!r}: cannot be designed", field="family", value=family)
        return real(family, delta, curvature)

    monkeypatch.setattr(model, "_forward_graph", refuse)
    rng = np.random.default_rng(7)
    truth = curve("clothoid", radius=600.0, transition=120.0)
    points, _ = survey(truth, rng, spacing=2.0, noise=0.005)
    fit = fit_points(points, FitSettings(family="best"))
    assert not fit.family.startswith("polynomial")
    assert [type(x) for x in fit.segments] == [LineSegment, TransitionSegment, ArcSegment, TransitionSegment,
                                               LineSegment]
    with pytest.raises(EasementError) as error:
        fit_points(points, FitSettings(family="polynomial"))
    assert error.value.field == "family"
