"""The exit cubic parabola: the graph y = x^3/(6RL) travelled from its arc end back onto the straight."""

import math

import numpy as np
import pytest

from easement.alignment import PI, HorizontalAlignment
from easement.alignment.chain import ArcSegment, LineSegment, TransitionSegment
from easement.alignment.elements import FamilyTransition
from easement.alignment.specs import FamilyTransitionSpec, TransitionArcTransitionSpec
from easement.errors import EasementError
from easement.families import Spiral

FAMILIES = ["cubic-parabola", "cubic-parabola-tangent"]


def wrap(a):
    return (np.asarray(a) + math.pi) % (2 * math.pi) - math.pi


@pytest.mark.parametrize("family", FAMILIES)
@pytest.mark.parametrize("radius", [300.0, -300.0, 2500.0])
def test_the_exit_is_the_entry_travelled_backwards(family, radius):
    forward = Spiral(family, 120.0, 0.0, 1 / radius, start=(1000.0, 2000.0), start_bearing=37.0)
    back = Spiral(family, 120.0, -1 / radius, 0.0, start=tuple(forward.end),
                  start_bearing=(float(forward.bearing(120.0)) + 180.0) % 360.0)
    s = np.linspace(0.0, 120.0, 241)
    assert back.reversed and not forward.reversed
    assert np.abs(back.position(s) - forward.position(120.0 - s)).max() <= 1e-12
    assert np.abs(wrap(back.direction(s) - forward.direction(120.0 - s) - math.pi)).max() <= 1e-14
    assert np.array_equal(back.curvature(s), -forward.curvature(120.0 - s))
    assert np.array_equal(back.curvature_rate(s), forward.curvature_rate(120.0 - s))
    element = FamilyTransition(back)
    # Its curvature at the arc end is the forward curve's end curvature (below the nominal 1/R), then 0 at the line.
    assert element.start_curvature == -float(forward.curvature(120.0))
    assert 0.9 < element.start_curvature * -radius < 1.0 and element.end_curvature == 0.0
    assert np.abs(back.forward.position(s) - forward.position(s)).max() <= 1e-12
    assert (back.shift, back.centre_abscissa) == (forward.shift, forward.centre_abscissa)
    assert back.quadrature_bound() == 0.0


def test_a_cubic_parabola_between_two_arcs_is_refused():
    with pytest.raises(EasementError, match="runs between a straight and an arc") as caught:
        Spiral("cubic-parabola", 100.0, 1 / 300, 1 / 500)
    assert caught.value.field == "start_curvature"
    with pytest.raises(EasementError, match="runs between a straight and an arc") as caught:
        TransitionSegment("cubic-parabola", 100.0, start_radius=300.0, end_radius=500.0)
    assert caught.value.field == "start_radius"


def _layout(entry, exit_, radius=300.0, deflection=45.0, turn=1):
    a = math.radians(20.0)
    b = a + turn * math.radians(deflection)
    u_in, u_out = np.array([math.cos(a), math.sin(a)]), np.array([math.cos(b), math.sin(b)])
    start = np.array([1000.0, 2000.0])
    pi = start + 1500.0 * u_in
    spec = TransitionArcTransitionSpec(radius, entry, exit_)
    h = HorizontalAlignment.from_pis(start, [PI(float(pi[0]), float(pi[1]), spec)], pi + 1500.0 * u_out)
    return h, pi, u_out


@pytest.mark.parametrize("family", FAMILIES)
@pytest.mark.parametrize("turn", [1, -1])
def test_a_pi_lays_out_an_exit_cubic_parabola(family, turn):
    h, pi, u_out = _layout(FamilyTransitionSpec("clothoid", 80.0), FamilyTransitionSpec(family, 100.0), turn=turn)
    last = h.elements[3].geometry
    assert isinstance(last, FamilyTransition) and last.spiral.reversed and last.family == family
    d = last.end_point - pi
    assert abs(u_out[0] * d[1] - u_out[1] * d[0]) <= 1e-9  # ST on the exit tangent
    assert abs(wrap(last.end_direction - math.atan2(u_out[1], u_out[0]))) <= 1e-12
    assert last.end_curvature == 0.0 and 0.9 < last.start_curvature * turn * 300.0 < 1.0
    cs = next(j for j in h.joints if j.label == "CS")
    assert cs.continuity == "G1" and cs.gap <= 1e-9 and abs(cs.direction_jump) <= 1e-12


def test_an_alignment_by_elements_takes_the_exit_cubic_parabola():
    h = HorizontalAlignment.from_elements((0.0, 0.0), 90.0, [
        LineSegment(50.0), TransitionSegment("cubic-parabola", 100.0, end_radius=300.0), ArcSegment(300.0, 40.0),
        TransitionSegment("cubic-parabola", 100.0, start_radius=300.0), LineSegment(50.0)])
    entry, exit_ = h.elements[1].geometry, h.elements[3].geometry
    assert exit_.spiral.reversed and exit_.end_curvature == 0.0
    assert exit_.start_curvature == pytest.approx(entry.end_curvature, abs=1e-15)
    # The arc joins both parabolas G1 (their ends are below 1/R); the straight after the exit G2.
    assert max(j.gap for j in h.joints) <= 1e-9 and max(abs(j.direction_jump) for j in h.joints) <= 1e-12


def test_the_ifc_export_writes_the_exit_as_the_negative_branch_of_its_cubic():
    # Was a refusal; the exit is the forward graph's own cubic for x in [-X, 0] (tests/io/ifc/test_route_families.py
    # writes, validates and evaluates it with IfcOpenShell)
    from easement.io.ifc.route import family_segments

    exit_ = Spiral("cubic-parabola", 100.0, 1 / 300, 0.0)
    ((entry,), (seg,)) = family_segments(exit_.forward), family_segments(exit_)
    assert seg.terms == entry.terms and (seg.segment_start, seg.length) == (-100.0, 100.0)
    assert entry.terms["CoefficientsY"][3] < 0.0  # the forward graph turns right, the exit from the left arc left


def _road():
    from easement.alignment.route import Route

    return Route(HorizontalAlignment.from_elements((0.0, 0.0), 90.0, [
        LineSegment(50.0), TransitionSegment("cubic-parabola", 100.0, end_radius=-300.0), ArcSegment(-300.0, 40.0),
        TransitionSegment("cubic-parabola", 100.0, start_radius=-300.0), LineSegment(50.0)]), None, "road")


def test_the_ifc_file_export_writes_the_exit_and_reads_it_back(tmp_path):
    from easement.app.alignment_spec import parse_alignment_spec
    from easement.io.ifc.read import read_alignments
    from easement.io.ifc.route import write_alignment_ifc

    route = _road()
    write_alignment_ifc(tmp_path / "road.ifc", route)
    (found,) = read_alignments(tmp_path / "road.ifc")
    assert found.warnings == () and found.geometry  # IfcOpenShell's geometry agrees with the design parameters
    back = parse_alignment_spec(found.spec, "road.ifc").route().horizontal
    s = np.linspace(route.horizontal.start_station, route.horizontal.end_station, 401)
    assert np.abs(back.point(s) - route.horizontal.point(s)).max() <= 1e-9
    assert back.geometry[3].spiral.reversed


def test_landxml_writes_the_exit_and_reads_it_back(tmp_path):
    from easement.io.landxml import read_alignment_landxml, write_alignment_landxml

    route = _road()
    write_alignment_landxml(tmp_path / "road.xml", route)
    back = read_alignment_landxml(tmp_path / "road.xml").horizontal
    exit_, again = route.horizontal.geometry[3], back.geometry[3]
    assert isinstance(again, FamilyTransition) and again.spiral.reversed
    s = np.linspace(0.0, exit_.length, 51)
    assert np.abs(again.point(s) - exit_.point(s)).max() <= 1e-9


def test_the_exit_compares_like_the_entry_run_the_other_way():
    from easement.twin import compare, squared_z_integral

    exit_ = Spiral("cubic-parabola", 100.0, 1 / 300, 0.0)
    assert squared_z_integral(exit_, 27.0).value == squared_z_integral(exit_.forward, 27.0).value
    assert compare(exit_, 27.0).distance == pytest.approx(compare(exit_.forward, 27.0).distance, abs=1e-9)


def test_an_exit_cubic_parabola_is_written_to_dxf_as_its_exact_cubic_reversed(tmp_path):
    # The DXF route writer approximates each family transition (approximation.approximate_curve): an exit cubic
    # parabola, run from its arc back onto the straight, is its forward graph's Bezier cubic with the control
    # points in reverse order, exact, starting where the exit starts.
    from easement.approximation import approximate_curve
    from easement.families import Spiral

    exit_ = Spiral("cubic-parabola", 100.0, 1 / 300, 0.0, start=(431000.0, 4581000.0), start_bearing=30.0)
    spline = approximate_curve(exit_)
    forward = approximate_curve(exit_.forward)
    assert spline.exact and spline.control_points.shape == (4, 2)
    np.testing.assert_array_equal(spline.control_points, forward.control_points[::-1])
    assert np.hypot(*(spline.control_points[0] - exit_.position([0.0])[0])) < 1e-9
    assert np.hypot(*(spline.control_points[-1] - exit_.position([exit_.length])[0])) < 1e-9
