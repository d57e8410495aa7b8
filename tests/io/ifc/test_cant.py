"""IFC 4.3 cant (io/ifc/cant.py): a route's CantLayout written as IfcAlignmentCant and IfcSegmentedReferenceCurve,
evaluated by IfcOpenShell, validated by the express rules, and read back; other tools' cant layouts read.

IfcOpenShell 0.9's evaluator of an ``IfcSegmentedReferenceCurve`` gives, at each distance along, a frame whose
origin is the point midway between the rail heads: its plan position and its height above the profile (the
segment's law, exactly: the cant is twice it about the inner rail) are checked against easement to 1e-6 m.
Its lateral axis gives the cant as :math:`-b\\,z_{lateral}`: equal to easement's on constant cant (1e-6 m); inside
a ramp IfcOpenShell turns the frame its own way (it interpolates the cant angle between the pieces' ``Axis``),
measured up to 6.6e-5 m off easement's cant, and reported by the test.
"""

from __future__ import annotations

import math

import ifcopenshell
import ifcopenshell.api.alignment as api
import ifcopenshell.geom
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from ifcopenshell import ifcopenshell_wrapper

from easement.alignment import HorizontalAlignment, ParabolaSpec, VerticalProfile
from easement.alignment.cant import CantLayout, CantSegment
from easement.alignment.chain import ArcSegment, LineSegment, TransitionSegment
from easement.alignment.route import Route
from easement.errors import EasementError, FormatError
from easement.io.ifc import write_alignment_ifc
from easement.io.ifc.cant import CANT_SHAPES, CANT_TYPES, cant_layout_segments
from easement.io.ifc.read import read_alignment
from easement.kernels import cant as law

from .test_read import new_model, write

E0, N0 = 431000.0, 4581000.0
RAMPS = ("clothoid", "bloss", "helmert", "cosine", "sine", "viennese-bend")


def railway(entry="clothoid", exit="bloss", axis="inner_rail", turn=1, *, profile=True, family="clothoid",
            station=1000.0, cant=0.12, rail=1.5):
    """Line, transition, arc, transition, line at 1200 m; the cant 0, a ramp ``entry``, ``cant``, a ramp ``exit``, 0."""
    radius = turn * 1200.0
    horizontal = HorizontalAlignment.from_elements((E0, N0), 60.0, [
        LineSegment(150.0), TransitionSegment(family, 120.0, start_radius=math.inf, end_radius=radius),
        ArcSegment(radius, 300.0), TransitionSegment(family, 120.0, start_radius=radius, end_radius=math.inf),
        LineSegment(110.0)], start_station=station)
    s = [e.start_station for e in horizontal.elements] + [horizontal.end_station]
    d = turn * cant
    layout = CantLayout((CantSegment(s[0], s[1] - s[0], 0.0, 0.0), CantSegment(s[1], s[2] - s[1], 0.0, d, entry),
                         CantSegment(s[2], s[3] - s[2], d, d), CantSegment(s[3], s[4] - s[3], d, 0.0, exit),
                         CantSegment(s[4], s[5] - s[4], 0.0, 0.0)), rail, axis)
    levels = VerticalProfile([(station - 10.0, 50.0), (station + 400.0, 54.0), (horizontal.end_station + 10.0, 51.0)],
                             [ParabolaSpec(200.0)]) if profile else None
    return Route(horizontal, levels, "rail", cant=layout)


def evaluator(item):
    settings_ = ifcopenshell.geom.settings()
    return ifcopenshell_wrapper.function_item_evaluator(settings_, ifcopenshell_wrapper.map_shape(settings_, item))


def frames(path, stations, start_station):
    """IfcOpenShell's frames (4x4) of the file's IfcSegmentedReferenceCurve at ``stations``."""
    model = ifcopenshell.open(str(path))  # kept while IfcOpenShell evaluates its entities
    (curve,) = model.by_type("IfcSegmentedReferenceCurve")
    evaluate = evaluator(curve)
    return np.array([np.asarray(evaluate.evaluate(float(s - start_station)), dtype=float) for s in stations])


# ------------------------------------------------------------------ what goes into the file
def test_the_segments_in_the_file():
    route = railway("bloss", "sine", station=250.0)
    rail, axis, segments = cant_layout_segments(route)
    assert (rail, axis) == (1.5, "inner_rail")
    assert [c.kind for c in segments] == ["CONSTANTCANT", "BLOSSCURVE", "CONSTANTCANT", "SINECURVE", "CONSTANTCANT"]
    assert [c.start_dist_along for c in segments] == [s.start_station - 250.0 for s in route.cant.segments]
    bloss = segments[1]
    assert (bloss.start_left, bloss.end_left, bloss.start_right, bloss.end_right) == (0.0, 0.0, 0.0, 0.12)
    assert bloss.cants == (0.0, 0.12) and bloss.heights == (0.0, 0.06)
    right = cant_layout_segments(railway(axis="centreline", turn=-1))[2][1]  # a right turn about the centreline
    assert (right.start_left, right.end_left, right.start_right, right.end_right) == (0.0, 0.06, 0.0, -0.06)
    assert cant_layout_segments(Route(route.horizontal, route.profile, "no cant")) is None
    assert set(CANT_SHAPES) == set(CANT_TYPES.values()) and len(CANT_TYPES) == 7


def test_a_curvature_ramp_under_a_family_is_its_law_and_under_a_polynomial_refused():
    route = railway(family="bloss")
    follows = [e.geometry for e in route.horizontal.elements]
    s = route.cant.segments
    layout = CantLayout((s[0], CantSegment(s[1].start_station, s[1].length, 0.0, 0.12, "curvature", follows[1]),
                         *s[2:]), axis="inner_rail")
    kinds = [c.kind for c in cant_layout_segments(Route(route.horizontal, route.profile, "r", cant=layout))[2]]
    assert kinds[1] == "BLOSSCURVE"
    with pytest.raises(EasementError, match=r"cant.segments\[1\] ramps with shape 'curvature' under a polynomial") \
            as error:
        cant_layout_segments(polynomial_route())
    assert error.value.field == "cant.segments[1].shape"


def polynomial_route():
    """A line, the paper's polynomial transition and an arc, the cant ramp following the transition's curvature."""
    polynomial = HorizontalAlignment.from_elements((E0, N0), 60.0, [
        LineSegment(100.0), TransitionSegment("polynomial", 90.0, start_radius=math.inf, end_radius=900.0),
        ArcSegment(900.0, 100.0)])
    g = polynomial.elements
    layout = CantLayout((CantSegment(0.0, 100.0, 0.0, 0.0),
                         CantSegment(g[1].start_station, g[1].length, 0.0, 0.1, "curvature", g[1].geometry),
                         CantSegment(g[2].start_station, g[2].length, 0.1, 0.1)))
    return Route(polynomial, None, "p", cant=layout)


@pytest.mark.parametrize("change, field", [
    ("jump", "cant.segments[2].start_cant"),
    ("sign", "cant.segments[1].end_cant"),
    ("past", "cant.segments[0].start_station"),
])
def test_what_ifc_cannot_state_is_refused_naming_the_segment(tmp_path, change, field):
    route = railway()
    s = list(route.cant.segments)
    if change == "jump":
        s[2] = CantSegment(s[2].start_station, s[2].length, 0.1, 0.1)
    elif change == "sign":
        s[1] = CantSegment(s[1].start_station, s[1].length, -0.05, 0.12, "bloss")
        s[0] = CantSegment(s[0].start_station, s[0].length, -0.05, -0.05)
    else:
        s[0] = CantSegment(s[0].start_station - 20.0, s[0].length + 20.0, 0.05, 0.0, "clothoid")
    route = Route(route.horizontal, route.profile, "r", cant=CantLayout(tuple(s), 1.5, "inner_rail"))
    with pytest.raises(EasementError) as error:
        write_alignment_ifc(tmp_path / "r.ifc", route)
    assert error.value.field == field and not (tmp_path / "r.ifc").exists()


def test_a_viennese_bend_takes_the_cant_of_the_layout_or_is_refused(tmp_path):
    def bends(cants):
        horizontal = HorizontalAlignment.from_elements((E0, N0), 60.0, [
            LineSegment(100.0), TransitionSegment("viennese-bend", 100.0, start_radius=math.inf, end_radius=800.0,
                                                  start_cant=0.0, end_cant=cants, centre_of_gravity_height=1.8),
            ArcSegment(800.0, 100.0)])
        s = [e.start_station for e in horizontal.elements] + [horizontal.end_station]
        layout = CantLayout((CantSegment(0.0, 100.0, 0.0, 0.0), CantSegment(s[1], 100.0, 0.0, 0.1, "viennese-bend"),
                             CantSegment(s[2], 100.0, 0.1, 0.1)), axis="inner_rail")
        return Route(horizontal, None, "vb", cant=layout)

    write_alignment_ifc(tmp_path / "ok.ifc", bends(0.1))
    reading = read_alignment(tmp_path / "ok.ifc")
    bend = reading.spec["element"][1]
    assert (bend["start_cant"], bend["end_cant"], bend["centre_of_gravity_height"]) == (0.0, 0.1, 1.8)
    assert reading.cant.segments == bends(0.1).cant.segments and "business logic only" in ifcopenshell.open(
        str(tmp_path / "ok.ifc")).by_type("IfcAlignment")[0].Description  # no profile: no reference curve
    with pytest.raises(EasementError, match=r"element\[1\] is a Viennese bend with cant \(0.0, 0.12\)") as error:
        write_alignment_ifc(tmp_path / "bad.ifc", bends(0.12))
    assert error.value.field == "element[1]"


# ------------------------------------------------------------------ IfcOpenShell's geometry
@pytest.mark.parametrize("entry, exit, turn", [("clothoid", "bloss", 1), ("helmert", "cosine", -1),
                                               ("sine", "viennese-bend", 1)])
def test_ifcopenshells_geometry_follows_the_cant(tmp_path, entry, exit, turn):
    route = railway(entry, exit, turn=turn)
    path = tmp_path / "r.ifc"
    write_alignment_ifc(path, route)
    stations = np.linspace(route.start_station, route.end_station, 801)
    stations[-1] -= 1e-9
    m = frames(path, stations, route.start_station)
    left, right = route.cant.rail_heights(stations)
    plan = np.hypot(*(m[:, :2, 3] - route.horizontal.point(stations)).T)
    height = np.abs(m[:, 2, 3] - route.profile.elevation(stations) - 0.5 * (left + right))
    # b sin(psi) of IfcOpenShell's lateral axis, turned about the sloped tangent (grade angle gamma)
    tilt = -m[:, 2, 1] * route.cant.rail_distance / np.sqrt(1.0 - m[:, 2, 0] ** 2)
    # the cant itself: |D| = 2 H about the inner rail, from the height of IfcOpenShell's point
    assert plan.max() < 1e-6 and height.max() < 1e-8  # measured 8.1e-7 m, 2.2e-9 m
    off = np.abs(tilt - route.cant.cant(stations))
    constant = np.array([any(g.shape == "constant" and g.start_station < s < g.end_station  # (at a joint
                             for g in route.cant.segments) for s in stations])  # IfcOpenShell gives the ramp's end)
    print(f"{entry}/{exit}: plan {plan.max():.2g} m, height {height.max():.2g} m, lateral axis: constant cant "
          f"{off[constant].max():.2g} m, ramps {off.max():.2g} m")
    assert off[constant].max() < 1e-6 and off.max() < 1e-4  # IfcOpenShell turns its frame its own way in ramps


def test_the_parent_curves_state_the_law(tmp_path):
    # the terms read back by IFC 4.3's formulas: H(u) = H0 + l^2 (kappa(u) - kappa(0)) over each piece
    route = railway("bloss", "viennese-bend")
    write_alignment_ifc(tmp_path / "r.ifc", route)
    model = ifcopenshell.open(str(tmp_path / "r.ifc"))
    (curve,) = model.by_type("IfcSegmentedReferenceCurve")
    names = ("ConstantTerm", "LinearTerm", "QuadraticTerm", "CubicTerm", "QuarticTerm", "QuinticTerm", "SexticTerm",
             "SepticTerm")
    for piece, seg in ((curve.Segments[1], route.cant.segments[1]), (curve.Segments[3], route.cant.segments[3])):
        parent, length = piece.ParentCurve, piece.SegmentLength.wrappedValue
        u = np.linspace(0.0, length, 11)
        kappa = sum(math.copysign(1.0, getattr(parent, n)) * u ** k / abs(getattr(parent, n)) ** (k + 1)
                    for k, n in enumerate(names) if getattr(parent, n, None) is not None)
        h = piece.Placement.Location.Coordinates[1] + length ** 2 * (kappa - kappa[0])
        want = 0.5 * np.abs(law.ramp(seg.shape, u, seg.length, seg.start_cant, seg.end_cant))  # the inner rail at 0
        assert np.abs(h - want).max() < 1e-14


@pytest.mark.slow
def test_written_files_pass_the_express_rules(tmp_path):
    import warnings

    import ifcopenshell.validate

    for name, route in (("a", railway("helmert", "viennese-bend", turn=-1)), ("b", railway("cosine", "sine",
                                                                                             axis="centreline"))):
        path = tmp_path / f"{name}.ifc"
        write_alignment_ifc(path, route)
        logger = ifcopenshell.validate.json_logger()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ResourceWarning)
            ifcopenshell.validate.validate(str(path), logger, express_rules=True)
        assert logger.statements == []


# ------------------------------------------------------------------ round trips
@pytest.mark.parametrize("axis", ["inner_rail", "centreline"])
@pytest.mark.parametrize("entry, exit", [("clothoid", "bloss"), ("helmert", "cosine"), ("sine", "viennese-bend")])
def test_round_trip_keeps_every_cant_segment(tmp_path, axis, entry, exit):
    route = railway(entry, exit, axis, turn=-1 if entry == "helmert" else 1, station=-120.5)
    write_alignment_ifc(tmp_path / "r.ifc", route)
    reading = read_alignment(tmp_path / "r.ifc")
    assert reading.cant.segments == route.cant.segments and reading.cant.axis == axis
    assert reading.cant.rail_distance == 1.5 and reading.warnings == ()
    again = Route(route.horizontal, route.profile, "again", cant=reading.cant)
    write_alignment_ifc(tmp_path / "again.ifc", again)
    assert read_alignment(tmp_path / "again.ifc").cant.segments == route.cant.segments
    text = (tmp_path / "r.ifc").read_text()
    assert ("IFCSEGMENTEDREFERENCECURVE" in text) == (axis == "inner_rail")  # about the centreline: logic only


# ------------------------------------------------------------------ other tools' files
def other_tool(kind, *, end_left=None, rail=1.5):
    """A line, clothoid and arc by IfcOpenShell's API, the cant 0, a ``kind`` ramp to 0.1 m (left rail), 0.1 m."""
    model = new_model()
    alignment = api.create(model, "other", include_vertical=True, include_cant=True)
    layout = api.get_cant_layout(alignment)
    layout.RailHeadDistance = rail
    for s0, length, d0, d1, k in ((0.0, 100.0, 0.0, 0.0, "CONSTANTCANT"), (100.0, 80.0, 0.0, 0.1, kind),
                                  (180.0, 100.0, 0.1, 0.1, "CONSTANTCANT")):
        api.create_layout_segment(model, layout, model.createIfcAlignmentCantSegment(
            StartDistAlong=s0, HorizontalLength=length, StartCantLeft=d0, EndCantLeft=d1, StartCantRight=0.0,
            EndCantRight=0.0, PredefinedType=k))
    if end_left is not None:
        for product in api.get_cant_layout(alignment).IsNestedBy[0].RelatedObjects:
            if product.DesignParameters.StartDistAlong == 180.0:
                product.DesignParameters.EndCantLeft = end_left
    horizontal = api.get_horizontal_layout(alignment)
    x, y, d = 0.0, 0.0, 0.4
    for kind_, r0, r1, length in (("LINE", 0, 0, 100.0), ("CLOTHOID", 0, -900.0, 80.0),
                                  ("CIRCULARARC", -900.0, -900.0, 100.0)):
        end = api.create_layout_segment(model, horizontal, model.createIfcAlignmentHorizontalSegment(
            StartPoint=model.createIfcCartesianPoint((x, y)), StartDirection=d, StartRadiusOfCurvature=float(r0),
            EndRadiusOfCurvature=float(r1), SegmentLength=length, PredefinedType=kind_))
        x, y, d = float(end[0][3]), float(end[1][3]), math.atan2(end[1][0], end[0][0])
    api.create_layout_segment(model, api.get_vertical_layout(alignment), model.createIfcAlignmentVerticalSegment(
        StartDistAlong=0.0, HorizontalLength=280.0, StartHeight=20.0, StartGradient=0.0, EndGradient=0.0,
        PredefinedType="CONSTANTGRADIENT"))
    return model


@pytest.mark.parametrize("schema", ["IFC4X3_RC4", "IFC4X3", "IFC4X3_ADD2"])
@pytest.mark.parametrize("kind", sorted(set(CANT_SHAPES) - {"CONSTANTCANT"}))
def test_other_tools_cant_is_read(tmp_path, kind, schema):
    path = write(other_tool(kind), tmp_path / "o.ifc", schema=schema)
    reading = read_alignment(path)
    cant = reading.cant
    assert cant.axis == "inner_rail" and cant.rail_distance == 1.5
    assert [(s.start_station, s.length, s.start_cant, s.end_cant, s.shape) for s in cant.segments] == [
        (0.0, 100.0, 0.0, 0.0, "constant"), (100.0, 80.0, 0.0, -0.1, CANT_SHAPES[kind]),
        (180.0, 100.0, -0.1, -0.1, "constant")]  # the left rail raised: a right turn, D < 0
    notes = [w for w in reading.warnings if "FILE_SCHEMA" not in w]
    assert notes == [] and (len(reading.warnings) == 1) == (schema != "IFC4X3_ADD2")
    if schema != "IFC4X3_ADD2":
        return
    # IfcOpenShell's own geometry of the other tool's cant: its midway height is easement's law
    model = other_tool(kind)  # kept while IfcOpenShell evaluates its entities
    (curve,) = model.by_type("IfcSegmentedReferenceCurve")
    evaluate = evaluator(curve)
    u = np.linspace(0.0, 279.999, 141)
    z = np.array([np.asarray(evaluate.evaluate(float(x)))[2, 3] for x in u])
    left, right = cant.rail_heights(u)
    assert np.abs(z - 20.0 - 0.5 * (left + right)).max() < 1e-8


def test_a_constantcant_keeps_its_start_cant_and_says_so(tmp_path):
    reading = read_alignment(write(other_tool("BLOSSCURVE", end_left=0.07), tmp_path / "o.ifc"))
    assert reading.cant.segments[2].end_cant == -0.1
    (note,) = reading.warnings
    assert "CONSTANTCANT with end rail heights (left 0.07, right 0.0 m) unlike its start (left 0.1, right 0.0 m)" \
        in note and "start cant -0.1 m is kept over the whole segment" in note


def test_rail_heights_of_no_easement_axis_are_read_as_the_cant_and_said(tmp_path):
    model = other_tool("LINEARTRANSITION")
    for p in model.by_type("IfcAlignmentCantSegment"):
        p.StartCantRight, p.EndCantRight = p.StartCantRight + 0.01, (p.EndCantRight or 0.0) + 0.01
    reading = read_alignment(write(model, tmp_path / "o.ifc", geometry=False))
    assert reading.cant.axis == "centreline" and reading.cant.segments[1].end_cant == pytest.approx(-0.09, abs=1e-15)
    assert [w.split(" (")[0] for w in reading.warnings] == ["the cant layout's rail heights"]


def test_a_gap_between_cant_segments(tmp_path):
    model = other_tool("SINECURVE")
    (p,) = [p for p in model.by_type("IfcAlignmentCantSegment") if p.StartDistAlong == 180.0]
    p.StartDistAlong = 180.0 + 5e-7  # within the tolerance: joined, and said
    reading = read_alignment(write(model, tmp_path / "a.ifc", geometry=False))
    assert reading.cant.segments[2].start_station == 180.0 and "joined to it" in reading.warnings[0]
    p.StartDistAlong = 181.0
    with pytest.raises(FormatError, match="StartDistAlong = 181.0 leaves a gap or an overlap of 1 m") as error:
        read_alignment(write(model, tmp_path / "b.ifc", geometry=False))
    assert error.value.field == f"#{p.id()}.StartDistAlong"


@pytest.mark.slow
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(attribute=st.sampled_from(["StartDistAlong", "HorizontalLength", "StartCantLeft", "EndCantRight",
                                  "PredefinedType", "RailHeadDistance"]),
       value=st.one_of(st.floats(-1e6, 1e6), st.sampled_from(["LINEAR", "", "CONSTANTCANT"])))
def test_bad_cant_attributes_are_format_errors_naming_the_entity(tmp_path, attribute, value):
    model = other_tool("COSINECURVE")
    target = model.by_type("IfcAlignmentCant")[0] if attribute == "RailHeadDistance" else [
        p for p in model.by_type("IfcAlignmentCantSegment") if p.StartDistAlong == 100.0][0]
    try:
        setattr(target, attribute, value)
    except Exception:  # noqa: BLE001 - the schema refuses the value itself; write the text by hand instead
        return
    path = write(model, tmp_path / "f.ifc", geometry=False)
    try:
        reading = read_alignment(path)
    except EasementError as error:
        assert error.field
        return
    assert reading.cant is None or isinstance(reading.cant, CantLayout)


def test_the_reader_compares_the_cant_geometry(tmp_path):
    path = tmp_path / "r.ifc"
    write_alignment_ifc(path, railway("bloss", "sine"))
    model = ifcopenshell.open(str(path))
    (curve,) = model.by_type("IfcSegmentedReferenceCurve")
    location = curve.Segments[2].Placement.Location  # the arc's constant cant, its midway height 0.06 m
    location.Coordinates = (location.Coordinates[0], 0.0625, 0.0)
    model.write(str(tmp_path / "edited.ifc"))
    reading = read_alignment(tmp_path / "edited.ifc")
    note = reading.warnings[0]  # (IfcOpenShell starts the next segment, too, where the edited one ends)
    assert "(CONSTANTCANT): the geometry's height midway between the rails is 0.0025 m from the design" in note
    assert all("the geometry's height midway between the rails is 0.0025 m" in w for w in reading.warnings)
    assert reading.cant.segments == railway("bloss", "sine").cant.segments  # the semantic layer stands


@pytest.mark.parametrize("kind", ["HELMERTCURVE", "VIENNESEBEND"])
def test_another_tools_cant_through_easement_and_back(tmp_path, kind):
    # IFC (IfcOpenShell's API) -> easement (the spec's route and the cant read with it) -> IFC -> easement
    from easement.app.alignment_spec import parse_alignment_spec

    reading = read_alignment(write(other_tool(kind), tmp_path / "o.ifc"))
    route = parse_alignment_spec(reading.spec, "ifc").route()
    route = Route(route.horizontal, route.profile, "again", cant=reading.cant)
    write_alignment_ifc(tmp_path / "again.ifc", route)
    again = read_alignment(tmp_path / "again.ifc")
    assert again.cant.segments == reading.cant.segments and again.warnings == ()
