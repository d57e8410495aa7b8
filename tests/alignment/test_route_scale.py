"""A 2,000-PI route: laid out, stationed, checked and summarised, against independent computations.

Issue 10: a route of thousands of PIs is real and must lay out in O(n).  Time is
measured in ``benchmarks/route_scale.py``, never asserted here; these tests
check the results against references that do not use the layout (the spec's
own numbers, scipy's adaptive quadrature of the transitions' arc length, closed
forms of arcs and lines) and bound the work that used to grow with n² (the
designs and analyses repeated per PI, the n x m arrays of the setting-out).
"""

from __future__ import annotations

import math
import tracemalloc

import numpy as np
import pytest
from scipy.integrate import quad

from easement.alignment import (
    PI,
    ArcSpec,
    DesignCriteria,
    HorizontalAlignment,
    Route,
    TransitionArcTransitionSpec,
    TransitionSpec,
    check_alignment,
)
from easement.alignment import checks as checks_module
from easement.alignment.report import route_summary
from easement.curves import TransitionCurve
from easement.errors import EasementError
from easement.limits import LIMITS

COUNT = 2000
RADII = (400.0, 500.0, 600.0, 800.0, 1000.0, 1200.0, 1500.0, 2000.0, 2500.0, 3000.0)  # m, standard radii
LENGTHS = (60.0, 80.0, 100.0, 120.0)  # m, standard transition lengths
CRITERIA = DesignCriteria.from_kmh(80.0, e_max=0.07, f_max=0.14)


def random_walk(count: int, seed: int = 2000):
    """PIs 300-2000 m apart, deflections 2-40 degrees, standard radii; one curve in eight a plain arc.

    Each curve takes at most 45 % of each leg (tangent length R tan(I/2) plus
    about half the transition), so a straight line always separates two curves.
    Returns ``(start, pis, end, arcs)``, ``arcs`` the number of plain arcs.
    """
    rng = np.random.default_rng(seed)
    legs = rng.uniform(300.0, 2000.0, count + 1)
    heading, point = 0.3, np.array([600_000.0, 4_000_000.0])
    start, pis, arcs = point.copy(), [], 0
    for i in range(count):
        point = point + legs[i] * np.array([math.cos(heading), math.sin(heading)])
        room = 0.45 * min(legs[i], legs[i + 1]) - 60.0
        deflection = min(math.radians(rng.uniform(2.0, 40.0)), 2.0 * math.atan(0.999 * room / RADII[0]))
        fits = [r for r in RADII if r * math.tan(0.5 * deflection) <= room]
        radius = float(rng.choice(fits))
        lengths = [length for length in LENGTHS if length <= 0.6 * deflection * radius]
        if rng.uniform() < 0.125 or not lengths:
            pis.append(PI(float(point[0]), float(point[1]), ArcSpec(radius)))
            arcs += 1
        else:
            entry = TransitionSpec(length=float(rng.choice(lengths)), case=str(rng.choice(["a", "d"])))
            pis.append(PI(float(point[0]), float(point[1]), TransitionArcTransitionSpec(radius, entry)))
        heading += float(rng.choice([-1.0, 1.0])) * deflection
    end = point + legs[-1] * np.array([math.cos(heading), math.sin(heading)])
    return start, pis, end, arcs


pytestmark = pytest.mark.slow  # a 2,000-PI route: about 17 s of CPU


@pytest.fixture(scope="module")
def walk():
    return random_walk(COUNT)


@pytest.fixture(scope="module")
def route(walk):
    start, pis, end, _ = walk
    return Route(HorizontalAlignment.from_pis(start, pis, end, start_station=10_000.0), name="walk")


@pytest.fixture(scope="module")
def checks(route):
    return check_alignment(route, CRITERIA)


def scipy_length(curve: TransitionCurve) -> float:
    """Arc length of y(x) by scipy's adaptive Gauss–Kronrod quadrature, span by span."""
    breaks = curve.breakpoints
    return sum(quad(lambda x: math.sqrt(1.0 + float(curve.derivative(x, 1)) ** 2), a, b,
                    epsabs=0.0, epsrel=1e-13, limit=200)[0] for a, b in zip(breaks[:-1], breaks[1:]))


def independent_length(element, lengths: dict) -> float:
    g = element.geometry
    if element.kind == "line":
        return float(np.hypot(*(g.end_point - g.start_point)))
    if element.kind == "arc":
        # R times the angle turned, from the end tangents (wrapped into (-pi, pi]).
        turned = math.remainder(g.end_direction - g.start_direction, 2.0 * math.pi)
        return abs(g.radius * turned)
    curve = g.curve
    if id(curve) not in lengths:
        lengths[id(curve)] = scipy_length(curve)
    return lengths[id(curve)]


def test_the_route_lays_out_with_every_pi(route, walk):
    start, pis, end, arcs = walk
    h = route.horizontal
    assert len(h.pis) == COUNT
    kinds = [e.kind for e in h.elements]
    # Every PI has its curve: an arc alone, or transition-arc-transition; a line between any two.
    assert kinds.count("arc") == COUNT and kinds.count("transition") == 2 * (COUNT - arcs)
    assert kinds.count("line") == COUNT + 1
    assert sorted({e.pi for e in h.elements if e.pi is not None}) == list(range(COUNT))


def test_stations_are_continuous_and_the_length_is_the_sum_of_independent_lengths(route):
    h = route.horizontal
    elements = h.elements
    assert elements[0].start_station == 10_000.0
    for a, b in zip(elements[:-1], elements[1:]):
        assert a.end_station == b.start_station  # one cumulative sum, no gaps
    lengths: dict = {}
    independent = [independent_length(e, lengths) for e in elements]
    for e, length in zip(elements, independent):
        assert e.length == pytest.approx(length, rel=1e-12, abs=1e-9), e.index
    total = math.fsum(independent)
    assert route.length == pytest.approx(total, rel=1e-12)
    assert route.end_station - route.start_station == pytest.approx(total, rel=1e-12)
    summary = route_summary(route)
    assert summary["length"] == route.length and summary["end_station"] == route.end_station
    assert len(summary["elements"]) == len(elements) and len(summary["key_points"]) == len(h.key_points)


def test_the_elements_meet_and_the_chords_sum_to_the_end_point(route, walk):
    start, _, end, _ = walk
    h = route.horizontal
    geometry = [e.geometry for e in h.elements]
    gaps = [float(np.hypot(*(b.start_point - a.end_point))) for a, b in zip(geometry[:-1], geometry[1:])]
    assert max(gaps) < 1e-6
    chords = math.fsum(float(g.end_point[0] - g.start_point[0]) for g in geometry), \
        math.fsum(float(g.end_point[1] - g.start_point[1]) for g in geometry)
    np.testing.assert_allclose(np.asarray(start) + np.asarray(chords), end, rtol=0, atol=1e-5)
    np.testing.assert_allclose(h.point(h.end_station), end, rtol=0, atol=1e-6)
    np.testing.assert_allclose(h.point(h.start_station), start, rtol=0, atol=1e-9)


def test_the_checks_against_the_spec(route, checks, walk):
    _, pis, _, arcs = walk
    radii = [pi.curve.radius for pi in pis]
    # The smallest radius is the smallest arc's, exactly; the largest lateral acceleration v^2 / R.
    assert checks.min_radius == pytest.approx(min(radii), rel=1e-12)
    assert checks.max_lateral_acceleration == pytest.approx(CRITERIA.speed**2 / min(radii), rel=1e-12)
    # A plain arc jumps in curvature at its PC and PT: exactly two continuity violations per arc.
    assert len(checks.by_check("continuity")) == 2 * arcs
    # Every radius is at least R_min (400 m > 240 m at 80 km/h): no minimum-radius violation.
    assert CRITERIA.min_radius < min(radii) and checks.by_check("minimum_radius") == ()
    # Shortt's length for each transition against the spec's own numbers.
    by_pi = {}
    for c in checks.elements:
        for s in c.stretches:
            by_pi.setdefault(c.pi, []).append(s)
    for i, pi in enumerate(pis):
        if isinstance(pi.curve, ArcSpec):
            assert i not in by_pi
            continue
        for stretch in by_pi[i]:
            assert stretch.radius == pi.curve.radius
            assert stretch.required_length == pytest.approx(CRITERIA.speed**3 / (pi.curve.radius * 0.6), rel=1e-12)
    short = sum(1 for stretches in by_pi.values() for s in stretches if s.length < s.required_length * (1 - 1e-9))
    assert len(checks.by_check("transition_length")) == short
    assert len(checks.joints) == len(route.horizontal.elements) - 1


def test_each_transition_is_designed_and_analysed_once(walk, monkeypatch):
    # The layout shares one curve between the PIs with the same transition and turn, and the
    # checks analyse each curve once: the work grows with the distinct transitions, not with n.
    start, pis, end, _ = walk
    calls = {"max_abs_z": 0, "max_abs_curvature": 0}
    for name in calls:
        original = getattr(TransitionCurve, name)

        def counted(self, *args, _original=original, _name=name, **kwargs):
            calls[_name] += 1
            return _original(self, *args, **kwargs)

        monkeypatch.setattr(TransitionCurve, name, counted)
    h = HorizontalAlignment.from_pis(start, pis[:200], (pis[200].easting, pis[200].northing))
    curves = {id(e.geometry.curve) for e in h.elements if e.kind == "transition"}
    transitions = sum(1 for e in h.elements if e.kind == "transition")
    distinct = {(pi.curve.entry, pi.curve.radius) for pi in pis[:200] if not isinstance(pi.curve, ArcSpec)}
    assert len(curves) <= 2 * 2 * len(distinct) < transitions  # (entry, exit) x (left, right turns)
    calls.update(max_abs_z=0, max_abs_curvature=0)
    # The checks analyse every distinct curve in one batched search per group (transition.analyse_curves): each
    # curve once, and none of them again one by one.
    batched = []

    def counted_batch(curves, speed=None, _original=checks_module.analyse_curves):
        curves = list(curves)
        batched.extend(id(c) for c in curves)
        return _original(curves, speed)

    monkeypatch.setattr(checks_module, "analyse_curves", counted_batch)
    check_alignment(h, CRITERIA)
    assert sorted(batched) == sorted(curves)
    assert calls["max_abs_z"] == 0 and calls["max_abs_curvature"] == 0


def test_setting_out_stations_of_a_long_route_in_bounded_memory(route):
    # Before issue 10 the key points were matched to the regular stations with a (stations x key
    # points) array: 23,000 x 14,000 doubles (2.6 GB) for this route at 100 m.
    h = route.horizontal
    tracemalloc.start()
    try:
        stations, labels = h._table_stations(100.0)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 64 * 2**20
    assert np.all(np.diff(stations) > 0)
    regular = stations[[label == "" for label in labels]]
    expected = np.arange(math.floor(h.start_station / 100.0) + 1, math.ceil(h.end_station / 100.0)) * 100.0
    keys = np.array([k.station for k in h.key_points])
    expected = expected[~np.isin(expected, keys)]  # a regular station on a key point is the key point's row
    np.testing.assert_array_equal(regular, expected)
    assert len(stations) == regular.size + len({round(k, 9) for k in keys})
    # Key point rows carry the key points' labels, in station order.
    keyed = [(float(st), label) for st, label in zip(stations, labels) if label]
    assert [label for _, label in keyed][:3] == ["POB", h.key_points[1].label, h.key_points[2].label]


def test_too_many_rows_are_refused_before_allocating(route):
    h = route.horizontal
    for interval in (h.length / (LIMITS.max_rows + 2), 1e-300, 5e-324):
        tracemalloc.start()
        try:
            with pytest.raises(EasementError) as info:
                h.setting_out(interval)
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        message = str(info.value)
        assert "\n" not in message and message.startswith("interval = ")
        assert str(LIMITS.max_rows) in message and "larger interval" in message
        assert peak < 16 * 2**20
