"""DXF drawings of whole routes (plan and profile), read back with ezdxf and evaluated with ezdxf's math.

Map coordinates of 4.58e6 m make 1e-9 m impossible for points ezdxf
evaluates (one ULP there is 0.93e-9 m): the file's data are compared
exactly with the route's (end points, centres, radii, angles, knots, control
points), and the points ezdxf evaluates from them to a few ULPs of the
coordinates, as in ``tests/io/dxf/test_curve.py``.
"""

from __future__ import annotations

import math
import sys

import ezdxf
import numpy as np
import pytest
import scipy.interpolate as si

from easement.alignment.stationing import format_station
from easement.errors import EasementError
from easement.io import dxf
from easement.io.dxf import route as alignment_dxf  # the module itself: the tests patch it
from easement.io.alignment_dxf import (
    EXAGGERATION_PROPERTY,
    PLAN_LAYERS,
    PROFILE_LAYERS,
    arc_angles,
    profile_drawing_path,
    write_alignment_dxf,
)

from ...spline_gap import curve_spline, max_gap
from ..alignment_cases import clipped, plain, road

ULPS = 8 * float(np.spacing(4.6e6))  # a few ULPs of a northing of 4.6e6 m
ELEMENT_LAYERS = ("ALIGNMENT_LINE", "ALIGNMENT_ARC", "ALIGNMENT_TRANSITION")
EXAGGERATION = 10.0


@pytest.fixture(scope="module")
def drawings(tmp_path_factory):
    folder = tmp_path_factory.mktemp("alignment_dxf")
    out = {}
    for key, make in (("road", road), ("plain", plain)):
        route = make()
        written = write_alignment_dxf(folder / f"{key}.dxf", route, station_interval=100.0,
                                      vertical_exaggeration=EXAGGERATION)
        out[key] = (route, written)
    return out


@pytest.fixture(params=["road", "plain"])
def plan(request, drawings):
    route, written = drawings[request.param]
    return route, ezdxf.readfile(written[0])


def elements_of(doc):
    return [e for e in doc.modelspace() if e.dxf.layer in ELEMENT_LAYERS]


# ------------------------------------------------------------------ files
def test_files_written(drawings):
    _, written = drawings["road"]
    assert [p.name for p in written] == ["road.dxf", "road_profile.dxf"]
    assert profile_drawing_path(written[0]) == written[1]
    _, written = drawings["plain"]
    assert [p.name for p in written] == ["plain.dxf"]  # no profile, no profile drawing
    assert sorted(p.name for p in written[0].parent.iterdir()) == ["plain.dxf", "road.dxf", "road_profile.dxf"]


def test_header_units_layers_and_audit(drawings):
    for route, written in drawings.values():
        for path, layers in zip(written, (PLAN_LAYERS, PROFILE_LAYERS)):
            doc = ezdxf.readfile(path)
            assert doc.dxfversion == "AC1027"
            assert (doc.header["$INSUNITS"], doc.header["$MEASUREMENT"], doc.header["$LUNITS"]) == (6, 1, 2)
            auditor = doc.audit()
            assert not auditor.has_errors and not auditor.has_fixes
            used = {e.dxf.layer for e in doc.modelspace()}
            assert used <= set(layers)
            for name in used:
                assert doc.layers.get(name).color == layers[name]
            assert doc.header.custom_vars.get("easement_route") == route.name


# ------------------------------------------------------------------- plan
def test_one_entity_per_element_in_the_direction_of_travel(plan):
    route, doc = plan
    entities = elements_of(doc)
    rows = route.horizontal.elements
    assert [e.dxftype() for e in entities] == [{"line": "LINE", "arc": "ARC", "transition": "SPLINE"}[r.kind]
                                              for r in rows]
    assert [e.dxf.layer for e in entities] == [f"ALIGNMENT_{r.kind.upper()}" for r in rows]


def test_lines_exactly(plan):
    route, doc = plan
    for e, row in zip(elements_of(doc), route.horizontal.elements):
        if row.kind == "line":
            g = row.geometry
            assert tuple(e.dxf.start) == (*g.start_point, 0.0) and tuple(e.dxf.end) == (*g.end_point, 0.0)


def test_arcs_exactly_and_evaluated(plan):
    route, doc = plan
    found = 0
    for e, row in zip(elements_of(doc), route.horizontal.elements):
        if row.kind != "arc":
            continue
        found += 1
        g = row.geometry
        np.testing.assert_array_equal(np.array(e.dxf.center)[:2], g.center)
        assert e.dxf.radius == abs(g.radius)
        assert (e.dxf.start_angle, e.dxf.end_angle) == arc_angles(g)
        # A DXF ARC runs counter-clockwise: a right turn is drawn from its end point.
        tool = e.construction_tool()
        first, last = (g.start_point, g.end_point) if g.curvature_per_m > 0 else (g.end_point, g.start_point)
        assert np.hypot(*(np.array(tool.start_point)[:2] - first)) <= ULPS
        assert np.hypot(*(np.array(tool.end_point)[:2] - last)) <= ULPS
        s = np.linspace(0.0, g.length, 101)
        t = s / g.length if g.curvature_per_m > 0 else 1.0 - s / g.length
        sweep = (e.dxf.end_angle - e.dxf.start_angle) % 360.0
        assert sweep == pytest.approx(math.degrees(abs(g.curvature_per_m) * g.length), abs=1e-9)
        points = np.array([tuple(v)[:2] for v in tool.vertices(e.dxf.start_angle + sweep * t)])
        assert np.hypot(*(points - g.point(s)).T).max() <= ULPS
    assert found >= 1


def test_transitions_exactly_and_evaluated(plan):
    route, doc = plan
    found = 0
    for e, row in zip(elements_of(doc), route.horizontal.elements):
        if row.kind != "transition":
            continue
        found += 1
        g = row.geometry
        forward = g.forward()
        nurbs = forward.placed.nurbs()
        assert e.dxf.degree == nurbs.degree
        assert np.array_equal(np.array(e.knots), forward.curve.delta * nurbs.knots)  # parameter = local x, m
        points = np.array(e.control_points)
        np.testing.assert_array_equal(points[:, :2], nurbs.control_points)
        assert np.all(points[:, 2] == 0.0) and len(e.weights) == 0 and e.fit_point_count() == 0
        # In the direction of travel: from the element's start point to its end point.
        assert np.hypot(*(points[0, :2] - g.start_point)) <= ULPS
        assert np.hypot(*(points[-1, :2] - g.end_point)) <= ULPS
        s = np.linspace(0.0, g.length, 101)
        tool = e.construction_tool()
        # The forward element's length may differ from the element's in the last ulp (the reversed curve).
        along = np.minimum(s, forward.length)
        evaluated = np.array([tuple(tool.point(float(x)))[:2] for x in forward.abscissa(along)])
        assert np.hypot(*(evaluated - g.point(s)).T).max() <= ULPS
    assert found >= 2
    reversed_exits = [r for r in route.horizontal.elements if r.kind == "transition" and r.geometry.reverse]
    assert reversed_exits  # the exit transitions were drawn through forward()


def test_key_point_labels(plan):
    route, doc = plan
    texts = [e for e in doc.modelspace() if e.dxf.layer == "ALIGNMENT_KEY_POINTS"]
    keys = route.horizontal.key_points
    assert [t.dxf.text for t in texts] == [f"{k.label} {format_station(k.station)}" for k in keys]
    for t, k in zip(texts, keys):
        station, offset = route.horizontal.station_offset(np.array(t.dxf.insert)[:2])
        assert station == pytest.approx(k.station, abs=1e-6) and offset == pytest.approx(6.0, abs=1e-6)


def test_station_ticks(plan):
    route, doc = plan
    h = route.horizontal
    ticks = [e for e in doc.modelspace() if e.dxf.layer == "ALIGNMENT_STATIONS" and e.dxftype() == "LINE"]
    labels = [e.dxf.text for e in doc.modelspace() if e.dxf.layer == "ALIGNMENT_STATIONS" and e.dxftype() == "TEXT"]
    stations = sorted({*h.regular_stations(100.0).tolist(), *(k.station for k in h.key_points)})
    assert len(ticks) == len(stations) and labels == [format_station(s) for s in stations]
    for tick, station in zip(ticks, stations):
        a, b = np.array(tick.dxf.start)[:2], np.array(tick.dxf.end)[:2]
        middle = 0.5 * (a + b)
        assert np.hypot(*(middle - h.point(station))) <= 1e-6
        assert np.hypot(*(b - a)) == pytest.approx(4.0, abs=1e-9)
        phi = float(h.direction(station))
        assert abs((b - a) @ np.array([math.cos(phi), math.sin(phi)])) <= 1e-6  # across the alignment


def test_arc_angles_closed_forms():
    from easement.alignment.elements import CircularArc

    # Left quarter circle heading north from (0, 0): centre (-100, 0), from 0° to 90°.
    arc = CircularArc((0.0, 0.0), math.pi / 2, 1 / 100.0, 50 * math.pi)
    assert arc_angles(arc) == (0.0, 90.0)
    # Right quarter circle heading north: centre (100, 0), drawn from its end (90°) to its start (180°).
    arc = CircularArc((0.0, 0.0), math.pi / 2, -1 / 100.0, 50 * math.pi)
    assert arc_angles(arc) == pytest.approx((90.0, 180.0), abs=1e-12)


# ---------------------------------------------------------------- profile
@pytest.fixture(scope="module")
def profile_doc(drawings):
    route, written = drawings["road"]
    return route, ezdxf.readfile(written[1])


def test_profile_entities(profile_doc):
    route, doc = profile_doc
    profile = route.profile
    entities = [e for e in doc.modelspace() if e.dxf.layer in ("PROFILE_GRADE", "PROFILE_PARABOLA",
                                                               "PROFILE_POLYNOMIAL")]
    layer = {"grade": "PROFILE_GRADE", "parabola": "PROFILE_PARABOLA", "polynomial": "PROFILE_POLYNOMIAL"}
    assert [e.dxf.layer for e in entities] == [layer[el.kind] for el in profile.elements]
    for e, element in zip(entities, profile.elements):
        s = np.linspace(element.start, element.end, 61)
        z = profile.elevation(np.minimum(s, np.nextafter(element.end, -np.inf)))
        z[-1] = element.elevation_start + element.grade_start * element.length if element.curve is None else \
            element.curve.evc_elevation
        if element.curve is None:
            assert e.dxftype() == "LINE"
            assert tuple(e.dxf.start)[:2] == (element.start, element.elevation_start * EXAGGERATION)
            a, b = np.array(e.dxf.start)[:2], np.array(e.dxf.end)[:2]
            points = a + ((s - element.start) / element.length)[:, None] * (b - a)
        else:
            curve = element.curve.curve
            assert e.dxftype() == "SPLINE" and e.dxf.degree == curve.degree
            assert np.array_equal(np.array(e.knots), curve.delta * curve.knots)  # parameter: metres from the BVC
            control = np.array(e.control_points)[:, :2]
            local = curve.control_points
            np.testing.assert_array_equal(control[:, 0], element.start + local[:, 0])
            np.testing.assert_array_equal(control[:, 1], (element.curve.datum + local[:, 1]) * EXAGGERATION)
            tool = e.construction_tool()
            points = np.array([tuple(tool.point(float(x)))[:2] for x in s - element.start])
        np.testing.assert_allclose(points[:, 0], s, rtol=0, atol=1e-9)
        np.testing.assert_allclose(points[:, 1], z * EXAGGERATION, rtol=0, atol=1e-9 * EXAGGERATION)


def test_parabola_control_polygon_is_bvc_vpi_evc(profile_doc):
    route, doc = profile_doc
    (spline,) = [e for e in doc.modelspace() if e.dxf.layer == "PROFILE_PARABOLA"]
    (curve,) = [c for c in route.profile.curves if c.kind == "parabola"]
    control = np.array(spline.control_points)[:, :2]
    expected = [(curve.bvc, curve.bvc_elevation), (curve.station, curve.elevation), (curve.evc, curve.evc_elevation)]
    np.testing.assert_allclose(control, np.array(expected) * [1.0, EXAGGERATION], rtol=1e-15, atol=1e-9)


def test_profile_states_its_exaggeration(profile_doc):
    route, doc = profile_doc
    assert doc.header.custom_vars.get(EXAGGERATION_PROPERTY) == "10.0"
    (note,) = [e for e in doc.modelspace() if e.dxf.layer == "PROFILE_NOTE"]
    assert "vertical exaggeration 10.0:1" in note.dxf.text and "x = station (m)" in note.dxf.text
    (polygon,) = [e for e in doc.modelspace() if e.dxf.layer == "PROFILE_VPI"]
    np.testing.assert_array_equal(np.array(polygon.get_points("xy")), route.profile.vpis * [1.0, EXAGGERATION])
    labels = [e.dxf.text for e in doc.modelspace() if e.dxf.layer == "PROFILE_LABELS"]
    assert labels == [f"{k.name} {format_station(k.station)} z = {k.elevation:.3f} m"
                      for k in route.profile.key_points()]


def test_true_scale_by_default(tmp_path):
    written = write_alignment_dxf(tmp_path / "c.dxf", clipped(), key_points=False, profile=True)
    doc = ezdxf.readfile(written[1])
    assert doc.header.custom_vars.get(EXAGGERATION_PROPERTY) == "1.0"
    (grade, *_) = [e for e in doc.modelspace() if e.dxf.layer == "PROFILE_GRADE"]
    assert tuple(grade.dxf.start)[:2] == (100.0, 50.0)
    assert not [e for e in doc.modelspace() if e.dxf.layer in ("PROFILE_LABELS", "ALIGNMENT_KEY_POINTS")]
    only_plan = write_alignment_dxf(tmp_path / "d.dxf", clipped(), profile=False)
    assert [p.name for p in only_plan] == ["d.dxf"]


# ----------------------------------------------------------------- errors
@pytest.mark.parametrize("kwargs, field", [
    ({"station_interval": 0.0}, "station_interval"), ({"tick_length": -1.0}, "tick_length"),
    ({"text_height": float("nan")}, "text_height"), ({"vertical_exaggeration": 0.0}, "vertical_exaggeration"),
    ({"key_points": "yes"}, "key_points"), ({"profile": 1}, "profile"),
])
def test_bad_arguments(tmp_path, kwargs, field):
    with pytest.raises(EasementError, match=f"^{field} = "):
        write_alignment_dxf(tmp_path / "x.dxf", road(), **kwargs)
    assert list(tmp_path.iterdir()) == []


def test_bad_path_and_route(tmp_path):
    with pytest.raises(EasementError, match="must end in .dxf"):
        write_alignment_dxf(tmp_path / "x.dwg", road())
    with pytest.raises(EasementError, match="not a route"):
        write_alignment_dxf(tmp_path / "x.dxf", object())
    with pytest.raises(EasementError, match="does not exist"):
        write_alignment_dxf(tmp_path / "no" / "x.dxf", road())
    assert list(tmp_path.iterdir()) == []


def test_missing_ezdxf(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "ezdxf", None)
    with pytest.raises(EasementError, match=r"pip install 'easement\[dxf\]'"):
        write_alignment_dxf(tmp_path / "x.dxf", road())
    assert list(tmp_path.iterdir()) == []


def test_plan_and_profile_all_or_nothing(tmp_path, monkeypatch):
    (tmp_path / "x.dxf").write_text("old plan")
    real = dxf.save_drawing
    calls = []

    def second_fails(ezdxf_module, doc, name):
        calls.append(name)
        if len(calls) == 2:
            raise EasementError(f"cannot write DXF file {name!r}: No space left on device")
        real(ezdxf_module, doc, name)

    monkeypatch.setattr(alignment_dxf, "save_drawing", second_fails)
    with pytest.raises(EasementError, match="No space left on device"):
        write_alignment_dxf(tmp_path / "x.dxf", road())
    assert len(calls) == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.dxf"]
    assert (tmp_path / "x.dxf").read_text() == "old plan"


# ------------------------------------------------ for CAD programs limited to cubics
CUBIC_TOLERANCE = 1e-4  # m, the default
POLYLINE = 0.01  # m


@pytest.fixture(scope="module")
def cubic(tmp_path_factory):
    """The road with every spline of degree > 3 as a cubic, and a polyline of the plan."""
    folder = tmp_path_factory.mktemp("alignment_dxf_cubic")
    route = road()
    written = write_alignment_dxf(folder / "road.dxf", route, station_interval=100.0,
                                  vertical_exaggeration=EXAGGERATION, max_degree=3, polyline_tolerance=POLYLINE)
    return route, [ezdxf.readfile(p) for p in written], written


def gap_by_scipy(design_curve, knots, ordinates, degree):
    """max |y(x) - s(x)| by scipy (tests/spline_gap.py)."""
    return max_gap(curve_spline(design_curve), si.BSpline(knots, ordinates, degree), 401)


def test_cubic_route_has_no_spline_above_degree_3(cubic):
    route, docs, _ = cubic
    degrees = [e.dxf.degree for doc in docs for e in doc.modelspace().query("SPLINE")]
    assert degrees and max(degrees) <= 3
    # ... where the exact drawing has quartic to septic transitions and vertical curves.
    exact = [r.geometry.curve.degree for r in route.horizontal.elements if r.kind == "transition"]
    exact += [e.curve.curve.degree for e in route.profile.elements if e.curve is not None]
    assert max(exact) == 7 and len(degrees) == len(exact)
    for doc in docs:
        assert (doc.header["$INSUNITS"], doc.header["$MEASUREMENT"], doc.header["$LUNITS"]) == (6, 1, 2)
        auditor = doc.audit()
        assert not auditor.has_errors and not auditor.has_fixes


def test_cubic_route_lines_and_arcs_unchanged(cubic, drawings):
    _, docs, _ = cubic
    _, written = drawings["road"]
    exact = ezdxf.readfile(written[0])

    def lines_and_arcs(doc):
        out = []
        for e in doc.modelspace():
            if e.dxftype() == "LINE" and e.dxf.layer == "ALIGNMENT_LINE":
                out.append(("LINE", tuple(e.dxf.start), tuple(e.dxf.end)))
            elif e.dxftype() == "ARC":
                out.append(("ARC", tuple(e.dxf.center), e.dxf.radius, e.dxf.start_angle, e.dxf.end_angle))
        return out

    assert lines_and_arcs(docs[0]) == lines_and_arcs(exact) and lines_and_arcs(exact)


def test_cubic_route_transitions_within_the_tolerance(cubic):
    route, docs, _ = cubic
    splines = [e for e in elements_of(docs[0]) if e.dxftype() == "SPLINE"]
    rows = [r for r in route.horizontal.elements if r.kind == "transition"]
    assert len(splines) == len(rows)
    deviations = []
    for e, row in zip(splines, rows):
        forward = row.geometry.forward()
        curve, placement = forward.placed.curve, forward.placed.placement
        points = np.array([tuple(p)[:2] for p in e.control_points])
        exact = forward.placed.nurbs().control_points
        # The ends are the design's, exactly: the joins with the lines and arcs are untouched.
        np.testing.assert_array_equal(points[[0, -1]], exact[[0, -1]])
        tags = [t.value for t in e.get_xdata(dxf.XDATA_APPID)]
        assert tags[:3] == ["approximation", curve.degree, CUBIC_TOLERANCE]
        local = placement.to_local(points)
        knots = np.array(e.knots)
        assert knots[0] == 0.0 and knots[-1] == curve.delta
        measured = gap_by_scipy(curve, knots, local[:, 1], 3)
        # Map coordinates of 4.6e6 m carry ~1e-9 m of rounding into the local ordinates.
        assert measured <= CUBIC_TOLERANCE + 1e-8
        assert tags[3] == pytest.approx(measured, abs=1e-8)
        assert tags[3] <= CUBIC_TOLERANCE
        deviations.append(tags[3])
    props = dict(docs[0].header.custom_vars.properties)
    assert float(props["easement_spline_deviation"]) == max(deviations)
    assert props["easement_spline_max_degree"] == "3" and float(props["easement_spline_tolerance"]) == 1e-4
    notes = [t for t in docs[0].modelspace().query("TEXT") if t.dxf.layer == "ALIGNMENT_NOTE"]
    assert [t.dxf.text for t in notes] == [props["easement_spline_note"]]
    from easement.approximation import metres

    assert props["easement_spline_note"] == (f"{len(rows)} of {len(rows)} transitions as cubic approximations, "
                                             f"max deviation {metres(max(deviations))} m (tolerance 0.0001 m)")


def test_cubic_route_vertical_curves_within_the_tolerance(cubic):
    route, docs, _ = cubic
    profile_doc = docs[1]
    splines = [e for e in profile_doc.modelspace().query("SPLINE")]
    curves = [e.curve for e in route.profile.elements if e.curve is not None]
    assert len(splines) == len(curves)
    for e, vc in zip(splines, curves):
        points = np.array([tuple(p)[:2] for p in e.control_points])
        local = np.column_stack([points[:, 0] - vc.bvc, points[:, 1] / EXAGGERATION - vc.datum])
        if vc.curve.degree <= 3:  # the parabola: exact, no XDATA
            assert not e.has_xdata(dxf.XDATA_APPID) and e.dxf.degree == vc.curve.degree
            continue
        tags = [t.value for t in e.get_xdata(dxf.XDATA_APPID)]
        measured = gap_by_scipy(vc.curve, np.array(e.knots), local[:, 1], 3)
        assert tags[3] <= CUBIC_TOLERANCE and measured <= CUBIC_TOLERANCE + 1e-9
        assert tags[3] == pytest.approx(measured, abs=1e-9)
    assert dxf.approximation_note(cubic[2][1]).startswith("2 of 3 vertical curves as cubic approximations")


def test_route_polyline_within_the_tolerance(cubic):
    route, docs, _ = cubic
    (line,) = [e for e in docs[0].modelspace().query("LWPOLYLINE") if e.dxf.layer == "ALIGNMENT_POLYLINE"]
    assert docs[0].layers.get("ALIGNMENT_POLYLINE").color == 5
    vertices = np.array(line.get_points("xy"))
    h = route.horizontal
    np.testing.assert_array_equal(vertices[0], h.elements[0].geometry.start_point)
    assert np.hypot(*(vertices[-1] - h.elements[-1].geometry.end_point)) <= ULPS
    # Every vertex is a point of the alignment (its nearest element point is itself).
    nearest = np.min([np.hypot(*(r.geometry.project(vertices)[1] - vertices).T) for r in h.elements], axis=0)
    assert nearest.max() <= 1e-6
    # The alignment is nowhere farther than the tolerance from the polyline: 0.5 m samples, each to its
    # nearest segment.
    stations = np.linspace(h.start_station, h.end_station, int(h.length / 0.5) + 1)
    samples = h.point(stations)
    a, b = vertices[:-1], vertices[1:]
    worst = 0.0
    for chunk in np.array_split(samples, 20):
        d = b - a
        t = np.clip(((chunk[:, None, :] - a) * d).sum(-1) / (d * d).sum(-1), 0.0, 1.0)
        dist = np.hypot(*(chunk[:, None, :] - (a + t[..., None] * d)).transpose(2, 0, 1)).min(axis=1)
        worst = max(worst, float(dist.max()))
    assert worst <= POLYLINE
    assert worst > POLYLINE / 10  # not a needlessly fine polyline


def test_arc_chords_closed_form():
    from easement.alignment.elements import CircularArc

    arc = CircularArc((0.0, 0.0), 0.0, 1 / 500.0, 300.0)  # R = 500 m, 300 m long
    n = alignment_dxf._arc_chords(arc, 0.01)
    sagitta = lambda k: 500.0 * (1 - math.cos(300.0 / (2 * k * 500.0)))  # noqa: E731
    assert sagitta(n) <= 0.01 < sagitta(n - 1)
    # A tolerance beyond R: chords of at most a half circle (sagitta <= R), 2 rad in one, 4 rad in two.
    assert alignment_dxf._arc_chords(CircularArc((0.0, 0.0), 0.0, 1 / 5.0, 10.0), 50.0) == 1
    assert alignment_dxf._arc_chords(CircularArc((0.0, 0.0), 0.0, 1 / 5.0, 20.0), 50.0) == 2


def test_polyline_vertex_cap(monkeypatch):
    monkeypatch.setattr(alignment_dxf, "MAX_VERTICES", 50)
    with pytest.raises(EasementError, match=r"^polyline_tolerance = 0.001 m needs more than 50 vertices on this "
                                            r"alignment; use a larger tolerance$"):
        alignment_dxf.alignment_polyline(road().horizontal, 0.001)


def test_exact_route_with_max_degree_7(tmp_path):
    written = write_alignment_dxf(tmp_path / "r.dxf", plain(), max_degree=7)
    doc = ezdxf.readfile(written[0])
    assert not doc.modelspace().query("TEXT[layer=='ALIGNMENT_NOTE']")
    assert dxf.approximation_note(written[0]) == "exact SPLINEs: every one of the 2 transitions has degree 7 or less"
    assert all(not e.has_xdata(dxf.XDATA_APPID) for e in doc.modelspace().query("SPLINE"))


def test_route_span_budget_is_shared(tmp_path, monkeypatch):
    import dataclasses

    from easement import limits

    monkeypatch.setattr(alignment_dxf, "LIMITS", dataclasses.replace(limits.LIMITS, max_approximation_spans=25))
    with pytest.raises(EasementError, match=r"^spline_tolerance = 0.0001 m is too tight"):
        write_alignment_dxf(tmp_path / "r.dxf", road(), max_degree=3)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("kwargs, message", [
    ({"max_degree": 0}, r"^max_degree = 0 must be a whole number from 1 to 7"),
    ({"max_degree": 3, "spline_tolerance": -1.0}, r"^spline_tolerance = -1.0 must be a finite number > 0 in m$"),
    ({"spline_tolerance": 0.01}, r"^spline_tolerance = 0.01 m applies only with max_degree"),
    ({"polyline_tolerance": 0.0}, r"^polyline_tolerance = 0.0 must be a finite number > 0 in m$"),
])
def test_bad_approximation_arguments(tmp_path, kwargs, message):
    with pytest.raises(EasementError, match=message):
        write_alignment_dxf(tmp_path / "x.dxf", road(), **kwargs)
    assert list(tmp_path.iterdir()) == []


RAILWAY = __import__("pathlib").Path(__file__).parents[3] / "examples" / "railway.toml"


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_cli_alignment_cubic_dxf_reports_each_drawing(tmp_path, capsys):
    from easement.cli import main

    target = tmp_path / "r.dxf"
    code = main(["alignment", str(RAILWAY), "--export", str(target), "--export", str(tmp_path / "r.csv"),
                 "--dxf-max-degree", "3", "--dxf-polyline-tolerance", "0.01"])
    out, err = capsys.readouterr()
    assert code == 0 and out
    profile = tmp_path / "r_profile.dxf"
    # one line per drawing (issue 12): how many SPLINEs approximate the design, the certified max deviation
    assert err == f"{target}: {dxf.spline_report(target)}\n{profile}: {dxf.spline_report(profile)}\n"
    assert "4 of 4 SPLINEs are approximations (4 above the maximum degree), certified max deviation" in err
    assert "r_profile.dxf: 1 of 2 SPLINEs are approximations (1 above the maximum degree)" in err
    assert "transitions as cubic approximations, max deviation" in dxf.approximation_note(target)
    for path in (target, profile):
        doc = ezdxf.readfile(path)
        assert max(e.dxf.degree for e in doc.modelspace().query("SPLINE")) == 3
        assert doc.header["$INSUNITS"] == 6
        deviations = [e.get_xdata(dxf.XDATA_APPID)[3].value for e in doc.modelspace().query("SPLINE")
                      if e.has_xdata(dxf.XDATA_APPID)]
        assert deviations and max(deviations) <= 1e-4
    plan = ezdxf.readfile(target)
    assert len([e for e in plan.modelspace().query("LWPOLYLINE") if e.dxf.layer == "ALIGNMENT_POLYLINE"]) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.csv", "r.dxf", "r_profile.dxf"]


@pytest.mark.parametrize("argv, message", [
    (["--export", "{tmp}/r.csv", "--dxf-max-degree", "3"],
     "easement: error: --dxf-max-degree applies to .dxf exports only, and no such --export PATH is given\n"),
    (["--dxf-polyline-tolerance", "0.01"],
     "easement: error: --dxf-polyline-tolerance applies to .dxf exports only, and no such --export PATH is given\n"),
    (["--export", "{tmp}/r.dxf", "--dxf-spline-tolerance", "0.001"],
     "easement: error: spline_tolerance = 0.001 m applies only with max_degree (--dxf-max-degree), which is not "
     "given, or to the B-splines of family transitions (clothoid, bloss, ...), which the drawing has none of\n"),
])
def test_cli_alignment_bad_dxf_options(tmp_path, capsys, argv, message):
    from easement.cli import main

    code = main(["alignment", str(RAILWAY), *[a.format(tmp=tmp_path) for a in argv]])
    out, err = capsys.readouterr()
    assert (code, out, err) == (2, "", message)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("flag, value", [("--dxf-max-degree", "8"), ("--dxf-max-degree", "three"),
                                         ("--dxf-spline-tolerance", "0"), ("--dxf-polyline-tolerance", "nan")])
def test_cli_alignment_dxf_option_values_are_usage_errors(tmp_path, capsys, flag, value):
    from easement.cli import main

    code = main(["alignment", str(RAILWAY), "--export", str(tmp_path / "r.dxf"), flag, value])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and "usage: easement alignment" in err and flag in err.splitlines()[-1]
    assert list(tmp_path.iterdir()) == []
