"""The route-wide batched layout and checks give the figures of the per-PI path, to the last bit.

Issue 10 (a route of 10,000 PIs in seconds): the layout designs and analyses
the general transitions of all PIs in batches (``layout._general_prefill``),
evaluates the ends of every transition in one call per group of curves
(``elements.share_ends``), and the checks find max|κ| and max|z| of every
distinct curve in one search per group (``checks._Analyses.prefill``).  Each
batch runs the functions the per-curve path runs, vectorised over rows; these
tests switch the batches off (the per-PI path, which is also what runs when a
batch meets a refused design) and compare every element, key point, joint and
check figure of a random 200-PI route (``benchmarks/route_scale.py``) to
1e-12 relative — in fact they are equal.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.alignment import layout
from easement.alignment.checks import _Analyses, check_alignment
from easement.alignment.elements import Transition, _LocalEnds
from easement.alignment.transition import analyse_curves, preset_curves
from easement.app.alignment_report import route_summary
from easement.app.alignment_spec import parse_alignment_spec
from easement.errors import EasementError, LayoutError
from easement.alignment import (PI, ArcSpec, GeneralTransitionSpec, HorizontalAlignment, TransitionArcTransitionSpec,
                                TransitionSpec)

ROOT = Path(__file__).resolve().parents[2]


def _random_route(count: int, seed: int = 10) -> dict:
    spec = importlib.util.spec_from_file_location("route_scale", ROOT / "benchmarks" / "route_scale.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.random_route(count, seed)


def _summary(spec: dict) -> dict:
    parsed = parse_alignment_spec(spec)
    route = parsed.route()
    return route_summary(route, check_alignment(route, parsed.criteria))


def _per_pi(monkeypatch) -> None:
    """Switch every batch off: the layout, the ends and the checks curve by curve."""
    monkeypatch.setattr(layout, "_general_prefill", lambda pis, legs, atol: {})
    monkeypatch.setattr(layout, "share_ends", lambda memo, pairs: None)
    monkeypatch.setattr(_Analyses, "prefill", lambda self, curves: None)


def _assert_close(new, old, path="summary"):
    """Equal structure; every number equal to 1e-12 relative (strings, None and booleans exactly)."""
    if isinstance(old, dict):
        assert new.keys() == old.keys(), path
        for key in old:
            _assert_close(new[key], old[key], f"{path}.{key}")
    elif isinstance(old, list):
        assert len(new) == len(old), path
        for i, (a, b) in enumerate(zip(new, old)):
            _assert_close(a, b, f"{path}[{i}]")
    elif isinstance(old, float) and not isinstance(old, bool):
        assert isinstance(new, float), path
        assert new == pytest.approx(old, rel=1e-12, abs=0.0) or (math.isnan(new) and math.isnan(old)), path
    else:
        assert new == old, path


@pytest.mark.slow
def test_a_random_200_pi_route_batched_equals_the_per_pi_path(monkeypatch):
    spec = _random_route(200)
    kinds = {pi["type"] for pi in spec["pi"]}
    assert kinds == {"arc", "transition-arc-transition", "transition"}  # every kind of PI curve, both forms
    new = _summary(spec)
    with monkeypatch.context() as m:
        _per_pi(m)
        old = _summary(spec)
    assert len(new["elements"]) > 600 and new["checks"]["violations"]  # the ranges of violations too
    _assert_close(new, old)
    assert new == old  # in fact bit for bit


@pytest.mark.slow
def test_the_batched_analysis_is_each_curves_own():
    spec = _random_route(16, seed=3)
    route = parse_alignment_spec(spec).route()
    curves = list({id(e.geometry.curve): e.geometry.curve for e in route.horizontal.elements
                   if isinstance(e.geometry, Transition)}.values())
    assert {(c.form, c.degree) for c in curves} >= {("bezier", 4), ("bspline", 4)}
    speed = 80.0 / 3.6
    for curve, found in zip(curves, analyse_curves(curves, speed)):
        assert found.max_abs_curvature == curve.max_abs_curvature()
        assert found.max_abs_z == curve.max_abs_z(speed)
        assert found.extrema == tuple(e.x for e in curve.curvature_extrema())
        assert found.inflections == tuple(curve.inflections().tolist())
    pairs = [(c, reverse) for c in curves for reverse in (False, True)]
    for (curve, reverse), local in zip(pairs, _LocalEnds.many(pairs)):
        one = _LocalEnds.of(curve, reverse)
        assert np.array_equal(local.points, one.points)
        assert all(np.array_equal(a, b) for a, b in zip(local.derivatives, one.derivatives))
        assert (local.theta, local.curvature, local.curvature_rate) == (one.theta, one.curvature, one.curvature_rate)


def test_the_batched_designs_are_the_single_designs_and_a_refused_row_refuses_the_batch():
    rows = [(1.0, {"angle": -a}, {"y": 0.0, "angle": a}) for a in (3.0, 11.0, 27.5)]
    batch = preset_curves("e", "bezier", rows)
    for curve, (delta, start, end) in zip(batch, rows):
        one = layout.preset_curve("e", "bezier", delta, start, end)
        assert np.array_equal(curve.ordinates, one.ordinates) and curve.conditions == one.conditions
    assert preset_curves("e", "bezier", rows + [(1.0, {"angle": -95.0}, {"y": 0.0, "angle": 95.0})]) is None
    # Case a solves a linear system: not batched, so that no last bit can differ from the single design.
    assert preset_curves("a", "bezier", [(100.0, {"angle": -3.0}, {"curvature": 0.002})]) is None


def _walk(headings_deg, leg=1000.0):
    """Points ``leg`` m apart along the headings (degrees counter-clockwise from east), from the origin."""
    points = [np.zeros(2)]
    for h in headings_deg:
        points.append(points[-1] + leg * np.array([math.cos(math.radians(h)), math.sin(math.radians(h))]))
    return points


def test_a_refused_general_transition_raises_the_per_pi_error_in_pi_order():
    # Two PIs deflecting 120 degrees with t1 much shorter than t2, after a good one: the tangent at TS would make
    # more than 90 degrees with the chord TS-ST.  The first bad PI is named, as PI by PI, and no batch is made.
    good = GeneralTransitionSpec(min_radius=300.0)
    bad = GeneralTransitionSpec(t1=1.0, t2=100.0, form="bspline")
    points = _walk([0.0, 30.0, 150.0, 270.0])
    pis = [PI(*points[1], good), PI(*points[2], bad), PI(*points[3], bad)]
    with pytest.raises(LayoutError, match=r"pi\[1\].*more alike") as caught:
        HorizontalAlignment.from_pis(points[0], pis, points[4])
    assert caught.value.field == "pi[1]"
    legs = [(b - a) / np.hypot(*(b - a)) for a, b in zip(points[:-1], points[1:])]
    assert layout._general_prefill(pis, legs, 1e-10) == {}
    assert set(layout._general_prefill(pis[:1], legs[:1] + [legs[1]], 1e-10)) == {0}


@st.composite
def _small_routes(draw):
    """3-5 PIs on a walk of random legs and turns (up to 170 degrees), each a general transition (min_radius or
    t1, t2, some unlike enough to be refused), a transition-arc-transition or an arc."""
    count = draw(st.integers(3, 5))
    headings = [0.0]
    for _ in range(count):
        headings.append(headings[-1] + draw(st.sampled_from([-1.0, 1.0])) * draw(st.floats(0.5, 170.0)))
    legs = [draw(st.floats(50.0, 3000.0)) for _ in headings]
    points = [np.zeros(2)]
    for h, leg in zip(headings, legs):
        points.append(points[-1] + leg * np.array([math.cos(math.radians(h)), math.sin(math.radians(h))]))
    pis = []
    for p in points[1:-1]:
        kind = draw(st.sampled_from(["min_radius", "tangents", "tat", "arc"]))
        form = draw(st.sampled_from(["bezier", "bspline"]))
        if kind == "min_radius":
            curve = GeneralTransitionSpec(min_radius=draw(st.floats(20.0, 3000.0)), form=form)
        elif kind == "tangents":
            curve = GeneralTransitionSpec(t1=draw(st.floats(1.0, 800.0)), t2=draw(st.floats(1.0, 800.0)), form=form)
        elif kind == "tat":
            curve = TransitionArcTransitionSpec(draw(st.floats(100.0, 3000.0)),
                                                TransitionSpec(length=draw(st.floats(10.0, 200.0)), form=form))
        else:
            curve = ArcSpec(draw(st.floats(50.0, 3000.0)))
        pis.append(PI(float(p[0]), float(p[1]), curve))
    return points[0], pis, points[-1]


def _outcome(route):
    start, pis, end = route
    try:
        h = HorizontalAlignment.from_pis(start, pis, end)
    except EasementError as error:
        return ("error", type(error).__name__, str(error), error.field)
    return ([(e.kind, e.start_station, e.end_station, e.radius) for e in h.elements],
            [(k.label, k.station, tuple(k.point)) for k in h.key_points], h.joints)


@pytest.mark.slow
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_small_routes())
def test_random_small_routes_batched_equal_per_pi_or_fail_alike(route):
    # Good and bad layouts alike (tangents that overlap, angles past 90 degrees at TS, refused designs):
    # the batched layout gives the per-PI result, or the same error naming the same field.
    new = _outcome(route)
    with pytest.MonkeyPatch.context() as m:
        _per_pi(m)
        old = _outcome(route)
    assert new == old
    if new[0] == "error":
        assert new[3] is not None and new[3].startswith(("pi[", "start", "end"))
