"""IFC 4.3 alignments written by another tool (IfcOpenShell's own alignment API), read by easement.

Every file here is made by ``ifcopenshell.api.alignment`` (``create``,
``create_layout_segment``: IfcOpenShell computes each segment's end and maps
its design parameters to geometry), for every horizontal ``PredefinedType``,
left and right turns, with and without the geometry layer; the vertical
layer for every vertical type; headers of the three IFC 4.3 releases; several
alignments in a file.  The mapping easement reads is compared with what was
written, number for number; the geometry IfcOpenShell made is compared, by
the reader itself, with the design parameters evaluated by easement's
families (an independent implementation: easement's curvature laws are tested
against ``solve_ivp`` in tests/kernels/test_spiral.py).  easement's own route
files read back keep every element.
"""

from __future__ import annotations

import math
import sys

import ifcopenshell
import ifcopenshell.api.alignment as api
import ifcopenshell.guid
import numpy as np
import pytest

from easement import units
from easement.app.alignment_spec import parse_alignment_spec, parse_profile
from easement.errors import EasementError, FormatError
from easement.io.ifc import write_alignment_ifc
from easement.io.ifc.read import HORIZONTAL_FAMILIES, SCHEMAS, _evaluator, read_alignment, read_alignments

from ..alignment_cases import clipped, plain, road

TRANSITIONS = ("CLOTHOID", "CUBIC", "HELMERTCURVE", "BLOSSCURVE", "COSINECURVE", "SINECURVE", "VIENNESEBEND")


# --------------------------------------------------------- files of another tool
def new_model():
    model = ifcopenshell.file(schema="IFC4X3_ADD2")
    project = model.createIfcProject(ifcopenshell.guid.new(), Name="another tool")
    project.UnitsInContext = model.createIfcUnitAssignment((
        model.create_entity("IfcSIUnit", UnitType="LENGTHUNIT", Name="METRE"),
        model.create_entity("IfcSIUnit", UnitType="PLANEANGLEUNIT", Name="RADIAN")))
    return model


def add_alignment(model, name, segments, *, start=(431000.0, 4581000.0), direction=0.3, vertical=None, cant=None):
    """An IfcAlignment by IfcOpenShell's API; ``segments``: (type, R0, R1, L[, gravity height]) in IFC's terms.

    Returns the alignment and the IfcAlignmentHorizontalSegment entities written, in order.
    """
    alignment = api.create(model, name, include_vertical=vertical is not None or cant is not None,
                           include_cant=cant is not None)
    if cant is not None:  # before the horizontal layout: the Viennese bend's geometry depends on it
        layout = api.get_cant_layout(alignment)
        layout.RailHeadDistance = cant[0]
        for s0, length, d0, d1 in cant[1]:
            api.create_layout_segment(model, layout, model.createIfcAlignmentCantSegment(
                StartDistAlong=s0, HorizontalLength=length, StartCantLeft=max(-d0, 0.0), EndCantLeft=max(-d1, 0.0),
                StartCantRight=max(d0, 0.0), EndCantRight=max(d1, 0.0),  # the inner rail at the profile
                PredefinedType="CONSTANTCANT" if d0 == d1 else "VIENNESEBEND"))
    layout = api.get_horizontal_layout(alignment)
    (x, y), d = start, direction
    written = []
    for kind, r0, r1, length, *gravity in segments:
        params = model.createIfcAlignmentHorizontalSegment(
            StartPoint=model.createIfcCartesianPoint((x, y)), StartDirection=d, StartRadiusOfCurvature=float(r0),
            EndRadiusOfCurvature=float(r1), SegmentLength=float(length), PredefinedType=kind,
            GravityCenterLineHeight=gravity[0] if gravity else None)
        written.append(params)
        end = api.create_layout_segment(model, layout, params)  # IfcOpenShell's end of the segment
        x, y, d = float(end[0][3]), float(end[1][3]), math.atan2(end[1][0], end[0][0])
    for kind, s0, length, z0, g0, g1, radius in vertical or ():
        api.create_layout_segment(model, api.get_vertical_layout(alignment), model.createIfcAlignmentVerticalSegment(
            StartDistAlong=s0, HorizontalLength=length, StartHeight=z0, StartGradient=g0, EndGradient=g1,
            RadiusOfCurvature=radius, PredefinedType=kind))
    return alignment, written


def curve(kind, radius):
    """Line, transition, arc, transition, line (a Viennese bend with its cant and centre of gravity height)."""
    extra = (1.8,) if kind == "VIENNESEBEND" else ()
    return [("LINE", 0, 0, 100.0), (kind, 0, radius, 80.0, *extra), ("CIRCULARARC", radius, radius, 50.0),
            (kind, radius, 0, 80.0, *extra), ("LINE", 0, 0, 50.0)]


def cant(radius):
    d = math.copysign(0.1, radius)
    return (1.5, [(0.0, 100.0, 0.0, 0.0), (100.0, 80.0, 0.0, d), (180.0, 50.0, d, d), (230.0, 80.0, d, 0.0),
                  (310.0, 50.0, 0.0, 0.0)])


def grades(end):
    """A profile of every vertical type but the clothoid, from 0 to ``end`` m along."""
    return [("CONSTANTGRADIENT", 0.0, 100.0, 100.0, 0.02, 0.02, None),
            ("PARABOLICARC", 100.0, 80.0, 102.0, 0.02, -0.01, 80.0 / -0.03),
            ("CONSTANTGRADIENT", 180.0, 60.0, 102.4, -0.01, -0.01, None),
            ("CIRCULARARC", 240.0, 60.0, 101.8, -0.01, 0.015, None),
            ("CONSTANTGRADIENT", 300.0, end - 300.0, None, 0.015, 0.015, None)]


def write(model, path, *, geometry=True, schema="IFC4X3_ADD2"):
    if not geometry:
        for alignment in model.by_type("IfcAlignment"):
            alignment.Representation = None
    text = model.to_string()
    if schema != "IFC4X3_ADD2":
        text = text.replace("FILE_SCHEMA(('IFC4X3_ADD2'))", f"FILE_SCHEMA(('{schema}'))")
    path.write_text(text)
    return path


def radius(r):
    return math.inf if r == 0 else float(r)


def expected_element(params, along_cant=None):
    """The element spec of what IfcOpenShell was given (``params``: the IfcAlignmentHorizontalSegment)."""
    kind = params.PredefinedType
    start = {"easting": params.StartPoint.Coordinates[0], "northing": params.StartPoint.Coordinates[1],
             "bearing": float(units.bearing_from_direction(params.StartDirection))}
    if kind == "LINE":
        return {"type": "line", "length": params.SegmentLength, "start": start}
    if kind == "CIRCULARARC":
        return {"type": "arc", "radius": params.StartRadiusOfCurvature, "length": params.SegmentLength,
                "start": start}
    out = {"type": "transition", "family": HORIZONTAL_FAMILIES[kind],
           "start_radius": radius(params.StartRadiusOfCurvature), "end_radius": radius(params.EndRadiusOfCurvature),
           "length": params.SegmentLength, "start": start}
    if along_cant is not None:
        out.update(along_cant)
    return out


# ------------------------------------------------------------ every type, both turns
@pytest.mark.parametrize("turn", [1, -1], ids=["left", "right"])
@pytest.mark.parametrize("kind", TRANSITIONS)
def test_every_horizontal_type(tmp_path, kind, turn):
    r = 300.0 * turn
    model = new_model()
    _, written = add_alignment(model, "A", curve(kind, r), cant=cant(r) if kind == "VIENNESEBEND" else None)
    path = write(model, tmp_path / "a.ifc")
    reading = read_alignment(path)
    assert reading.name == "A" and reading.geometry
    spec = reading.spec
    assert spec["start_station"] == 0.0
    assert spec["start"] == expected_element(written[0])["start"]
    d = math.copysign(0.1, r)
    cants = [None, {"start_cant": 0.0, "end_cant": d}, None, {"start_cant": d, "end_cant": 0.0}, None]
    for element, params, c in zip(spec["element"], written, cants):
        if kind == "VIENNESEBEND" and c is not None:
            c = {**c, "rail_head_distance": 1.5, "centre_of_gravity_height": 1.8}
        else:
            c = None
        assert element == expected_element(params, c)
    assert len(spec["element"]) == len(written)  # the zero-length closing segment is not an element
    # IfcOpenShell's geometry against easement's evaluation of the design parameters, at 5 points a segment:
    if kind == "HELMERTCURVE":
        # IfcOpenShell's two IfcSecondOrderPolynomialSpiral halves of a Helmert curve miss the law: measured
        # 9.3e-5 m at the end of the entry, 6.4e-3 m at the end of the exit (arc to straight)
        assert [w.split(":")[0] for w in reading.warnings if " m from " in w] == [
            "horizontal segment 1 (#%d IfcAlignmentHorizontalSegment, HELMERTCURVE)" % written[1].id(),
            "horizontal segment 3 (#%d IfcAlignmentHorizontalSegment, HELMERTCURVE)" % written[3].id()]
        gaps = [float(w.split("the geometry is ")[1].split(" m")[0]) for w in reading.warnings if " m from " in w]
        assert 5e-5 < gaps[0] < 2e-4 and 1e-3 < gaps[1] < 1e-2
    else:
        assert reading.warnings == ()  # within 1e-6 m and 1e-6 rad (measured: 4.8e-7 m at most)


def test_measured_agreement_with_ifcopenshells_geometry(tmp_path):
    # What "within 1e-6 m" rests on: the largest gap of IfcOpenShell's geometry from easement's evaluation
    # of the same design parameters over every family but Helmert is 2e-7 to 5e-7 m (at the segment ends).
    model = new_model()
    add_alignment(model, "A", curve("BLOSSCURVE", -300.0))
    reading = read_alignment(write(model, tmp_path / "a.ifc"), tolerance=1e-7)
    gaps = [float(w.split("the geometry is ")[1].split(" m")[0]) for w in reading.warnings if " m from " in w]
    assert len(gaps) == 2 and all(2e-7 < g < 1e-6 for g in gaps)


@pytest.mark.parametrize("kind", TRANSITIONS)
def test_semantic_layer_only(tmp_path, kind):
    model = new_model()
    _, written = add_alignment(model, "A", curve(kind, -450.0), cant=cant(-450.0) if kind == "VIENNESEBEND" else None)
    with_geometry = read_alignment(write(model, tmp_path / "a.ifc"))
    reading = read_alignment(write(model, tmp_path / "b.ifc", geometry=False))
    assert not reading.geometry and reading.warnings == ()
    assert reading.spec == with_geometry.spec


def test_viennese_bend_without_cant(tmp_path):
    # GravityCenterLineHeight without a cant layout (here removed after IfcOpenShell made the geometry with
    # one): easement takes cant 0, says so, and reports that the geometry (with the cant term) disagrees.
    model = new_model()
    alignment, written = add_alignment(model, "A", curve("VIENNESEBEND", 500.0), cant=cant(500.0))
    for rel in alignment.IsNestedBy:
        rel.RelatedObjects = tuple(o for o in rel.RelatedObjects if not o.is_a("IfcAlignmentCant"))
    reading = read_alignment(write(model, tmp_path / "a.ifc"))
    bend = reading.spec["element"][1]
    assert (bend["start_cant"], bend["end_cant"], bend["centre_of_gravity_height"]) == (0.0, 0.0, 1.8)
    assert [w for w in reading.warnings if "cant 0 taken" in w][0].startswith(
        f"horizontal segment 1 (#{written[1].id()} IfcAlignmentHorizontalSegment)")
    assert [w for w in reading.warnings if f"#{written[1].id()}" in w and " m from " in w]


def test_arc_to_arc_transitions(tmp_path):
    # A compound curve: clothoid and Bloss from R = 300 m to R = 600 m, and a reverse curve through a sine.
    model = new_model()
    _, written = add_alignment(model, "A", [("CIRCULARARC", 300, 300, 40.0), ("CLOTHOID", 300, 600, 60.0),
                                            ("CIRCULARARC", 600, 600, 40.0), ("BLOSSCURVE", 600, 300, 60.0),
                                            ("SINECURVE", 300, -400, 90.0), ("CIRCULARARC", -400, -400, 30.0)])
    reading = read_alignment(write(model, tmp_path / "a.ifc"))
    assert [e for e in reading.spec["element"]] == [expected_element(p) for p in written]
    assert reading.warnings == ()


# -------------------------------------------------------------------- vertical
def test_vertical_layer(tmp_path):
    model = new_model()
    segments = [("LINE", 0, 0, 200.0), ("CLOTHOID", 0, 400, 60.0), ("CIRCULARARC", 400, 400, 100.0),
                ("CLOTHOID", 400, 0, 60.0), ("LINE", 0, 0, 100.0)]
    levels = grades(520.0)
    a0, a1 = math.atan(-0.01), math.atan(0.015)
    r = 60.0 / (math.sin(a1) - math.sin(a0))
    circle_end = 101.8 - r * (math.cos(a1) - math.cos(a0))
    levels[-1] = levels[-1][:3] + (circle_end,) + levels[-1][4:]
    alignment, _ = add_alignment(model, "A", segments, vertical=levels)
    api.add_stationing_referent(model, "1+250", alignment, 0.0, 1250.0)
    reading = read_alignment(write(model, tmp_path / "a.ifc"))
    start = reading.spec["start_station"]
    assert start == 1250.0
    vpis = reading.spec["profile"]["vpi"]
    # exact: the start, the parabola at its middle (where its tangents meet), the end
    assert vpis[0] == {"station": start, "elevation": 100.0}
    assert vpis[1] == {"station": start + 140.0, "elevation": pytest.approx(102.8, abs=1e-12), "curve": "parabola",
                       "length": 80.0}
    assert vpis[-1] == {"station": start + 520.0, "elevation": pytest.approx(circle_end + 0.015 * 220.0, abs=1e-12)}
    # the circular arc: the parabola of its length and grades, centred where its end tangents meet
    s_i = 240.0 + (circle_end - 101.8 - 0.015 * 60.0) / (-0.01 - 0.015)
    assert vpis[2]["curve"] == "parabola" and vpis[2]["length"] == 60.0
    assert vpis[2]["station"] == pytest.approx(start + s_i, abs=1e-9)
    assert vpis[2]["elevation"] == pytest.approx(101.8 - 0.01 * (s_i - 240.0), abs=1e-9)
    (note,) = [w for w in reading.warnings if "no VPI form" in w]
    assert note.startswith("vertical segment 3 (#") and "CIRCULARARC" in note
    # the height difference reported is the largest over the span, here near the middle: for a circle of
    # radius r against the parabola of the same grades, (L²/8)(1/r) minus the parabola's sagitta, about 1e-7 m
    difference = float(note.split("largest height difference ")[1].split(" m")[0])
    # independently: the circle through the start with tangent angle atan(-0.01), centre above it, against the
    # parabola of grades -0.01 and 0.015 over 60 m centred at s_i
    centre = (240.0 - r * math.sin(a0), 101.8 + r * math.cos(a0))
    u = np.linspace(240.0, 300.0, 2001)
    circle = centre[1] - np.sqrt(r * r - (u - centre[0]) ** 2)
    bvc = s_i - 30.0
    t = u - bvc
    z_bvc = 101.8 - 0.01 * (bvc - 240.0)
    parabola = np.where(t < 0.0, 101.8 - 0.01 * (u - 240.0), z_bvc - 0.01 * t + 0.025 / 120.0 * t * t)
    parabola = np.where(t > 60.0, z_bvc - 0.01 * 60.0 + 0.025 / 120.0 * 3600.0 + 0.015 * (t - 60.0), parabola)
    assert difference == pytest.approx(np.abs(parabola - circle).max(), rel=1e-2)
    assert 1e-8 < difference < 1e-5
    profile = parse_profile(reading.spec["profile"])  # easement's own profile parser takes it
    assert profile.start == start and profile.end == start + 520.0
    assert [c.kind for c in profile.curves] == ["parabola", "parabola"]
    # the geometry IfcOpenShell made of every segment agrees with the design parameters
    assert not [w for w in reading.warnings if "height is" in w]


def test_vertical_clothoid_without_geometry(tmp_path):
    # IfcOpenShell cannot map a vertical CLOTHOID to geometry; semantic layer only.  The next segment's start
    # height is where it ends; the height difference is unknown, and the warning says so.
    model = new_model()
    alignment = api.create(model, "A", include_vertical=True, include_geometry=False)
    h, v = api.get_horizontal_layout(alignment), api.get_vertical_layout(alignment)
    api.create_layout_segment(model, h, model.createIfcAlignmentHorizontalSegment(
        StartPoint=model.createIfcCartesianPoint((0.0, 0.0)), StartDirection=0.0, StartRadiusOfCurvature=0.0,
        EndRadiusOfCurvature=0.0, SegmentLength=300.0, PredefinedType="LINE"))
    segments = []  # by create_entity: IfcOpenShell's API maps every segment it adds, and has no vertical clothoid
    for kind, s0, length, z0, g0, g1 in [("CONSTANTGRADIENT", 0.0, 100.0, 10.0, 0.01, 0.01),
                                         ("CLOTHOID", 100.0, 50.0, 11.0, 0.01, 0.03),
                                         ("CONSTANTGRADIENT", 150.0, 150.0, 12.0, 0.03, 0.03),
                                         ("CONSTANTGRADIENT", 300.0, 0.0, 16.5, 0.03, 0.03)]:
        segments.append(model.create_entity("IfcAlignmentSegment", GlobalId=ifcopenshell.guid.new(),
                                            DesignParameters=model.createIfcAlignmentVerticalSegment(
            StartDistAlong=s0, HorizontalLength=length, StartHeight=z0, StartGradient=g0, EndGradient=g1,
            RadiusOfCurvature=2500.0 if kind == "CLOTHOID" else None, PredefinedType=kind)))
    v.IsNestedBy[0].RelatedObjects = tuple(segments)
    reading = read_alignment(write(model, tmp_path / "a.ifc"))
    assert not reading.geometry
    vpis = reading.spec["profile"]["vpi"]
    s_i = 100.0 + (12.0 - 11.0 - 0.03 * 50.0) / (0.01 - 0.03)
    assert vpis[1] == {"station": pytest.approx(s_i), "elevation": pytest.approx(11.0 + 0.01 * (s_i - 100.0)),
                       "curve": "parabola", "length": 50.0}
    (note,) = reading.warnings
    assert "CLOTHOID has no VPI form" in note and "the height difference is unknown" in note


# ------------------------------------------------------------ headers, names
@pytest.mark.parametrize("schema", SCHEMAS)
def test_schema_headers(tmp_path, schema):
    model = new_model()
    add_alignment(model, "A", curve("CLOTHOID", 300.0))
    reading = read_alignment(write(model, tmp_path / "a.ifc", schema=schema))
    reference = read_alignment(write(model, tmp_path / "b.ifc"))
    assert reading.spec == reference.spec
    if schema == "IFC4X3_ADD2":
        assert reading.warnings == ()
    else:
        assert reading.warnings == (f"header FILE_SCHEMA {schema!r} read as 'IFC4X3_ADD2' (ifcopenshell opens "
                                    "ADD2 only; the alignment entities read alike)",)


def test_other_schemas_are_refused(tmp_path):
    model = ifcopenshell.file(schema="IFC4")
    model.createIfcProject(ifcopenshell.guid.new())
    path = tmp_path / "a.ifc"
    model.write(str(path))
    with pytest.raises(FormatError, match=r"is an IFC4 file; easement reads IFC 4.3 alignments, headers IFC4X3_RC4"):
        read_alignments(path)


def test_several_alignments(tmp_path):
    model = new_model()
    add_alignment(model, "north", curve("CLOTHOID", 300.0))
    add_alignment(model, "south", curve("SINECURVE", -500.0), start=(0.0, 0.0), direction=-1.0)
    path = write(model, tmp_path / "a.ifc")
    both = read_alignments(path)
    assert [r.name for r in both] == ["north", "south"]
    assert both[1].spec["element"][1]["family"] == "sine" and both[1].spec["start"]["easting"] == 0.0
    (south,) = read_alignments(path, "south")
    assert south.spec == both[1].spec == read_alignment(path, "south").spec
    with pytest.raises(FormatError, match=r"no IfcAlignment is named 'east'; the file has 'north', 'south'") as error:
        read_alignments(path, "east")
    assert error.value.field == "name"
    with pytest.raises(FormatError, match=r"the file has 2 alignments \('north', 'south'\); choose one by name"):
        read_alignment(path)


# ----------------------------------------------------------------- disagreements
def test_geometry_disagreeing_with_the_design_parameters(tmp_path):
    # Another tool's file whose design parameters were edited after the geometry was made: the arc's
    # start point moved 2 mm east, its length 1 cm longer.
    model = new_model()
    _, written = add_alignment(model, "A", curve("CLOTHOID", 300.0))
    arc = written[2]
    x, y = arc.StartPoint.Coordinates
    arc.StartPoint = model.createIfcCartesianPoint((x + 0.002, y))
    arc.SegmentLength = 50.01
    reading = read_alignment(write(model, tmp_path / "a.ifc"))
    assert reading.spec["element"][2]["start"]["easting"] == x + 0.002  # the design parameters, as they are
    problems = [w for w in reading.warnings if f"#{arc.id()}" in w]
    assert problems and "the geometry is 0.002 m from the design parameters at 0 m along it" in problems[0]
    assert [w for w in reading.warnings if w.startswith("the geometry #")][0].endswith(
        "(difference -0.01 m, tolerance 1e-06 m)")
    # a looser tolerance hides the first, not the second
    loose = read_alignment(tmp_path / "a.ifc", tolerance=0.05, angle_tolerance=1.0)
    assert loose.warnings == ()


def test_errors_name_the_entity_and_attribute(tmp_path):
    model = new_model()
    _, written = add_alignment(model, "A", curve("CLOTHOID", 300.0))
    path = write(model, tmp_path / "a.ifc")
    text = path.read_text()
    target = f"#{written[1].id()}=IFCALIGNMENTHORIZONTALSEGMENT("
    line = next(t for t in text.splitlines() if t.startswith(target))
    fields = line[len(target):-2].split(",")
    fields[6] = "-80."  # SegmentLength
    (tmp_path / "b.ifc").write_text(text.replace(line, target + ",".join(fields) + ");"))
    with pytest.raises(FormatError) as error:
        read_alignments(tmp_path / "b.ifc")
    assert f"#{written[1].id()} IfcAlignmentHorizontalSegment.SegmentLength = -80.0 must be a finite number >= 0" \
        in str(error.value)
    assert error.value.field == f"#{written[1].id()}.SegmentLength" and error.value.value == -80.0
    for what, options, field in ((0.0, {"tolerance": 0.0}, "tolerance"), (1, {"samples": 1}, "samples"),
                                 (math.nan, {"angle_tolerance": math.nan}, "angle_tolerance")):
        with pytest.raises(EasementError) as error:
            read_alignments(path, **options)
        assert error.value.field == field


def test_not_an_ifc_file(tmp_path):
    (tmp_path / "a.ifc").write_text("not a step file")
    with pytest.raises(FormatError, match="is not an IFC-SPF file"):
        read_alignments(tmp_path / "a.ifc")
    with pytest.raises(FormatError, match="does not exist"):
        read_alignments(tmp_path / "missing.ifc")
    with pytest.raises(FormatError, match="is a folder"):
        read_alignments(tmp_path)
    model = new_model()
    path = write(model, tmp_path / "b.ifc")
    with pytest.raises(FormatError, match="the file has no IfcAlignment"):
        read_alignments(path)


def test_missing_ifcopenshell(tmp_path, monkeypatch):
    model = new_model()
    add_alignment(model, "A", curve("CLOTHOID", 300.0))
    path = write(model, tmp_path / "a.ifc")
    monkeypatch.setitem(sys.modules, "ifcopenshell", None)
    with pytest.raises(FormatError, match=r"needs ifcopenshell: pip install 'easement\[ifc\]'"):
        read_alignments(path)


# ------------------------------------------------------- easement's own files
@pytest.mark.parametrize("make", [road, plain, clipped], ids=["road", "plain", "clipped"])
def test_easements_own_route_files_keep_every_element(tmp_path, make):
    route = make()
    path = tmp_path / "route.ifc"
    write_alignment_ifc(path, route)
    reading = read_alignment(path)
    h = route.horizontal
    spec = reading.spec
    assert reading.name == route.name and spec["start_station"] == h.start_station
    assert len(spec["element"]) == len(h.elements)
    for element, row in zip(spec["element"], h.elements):
        g = row.geometry
        assert element["type"] == row.kind
        assert element["length"] == pytest.approx(row.length, rel=1e-12)
        start = element["start"]
        assert np.hypot(start["easting"] - g.start_point[0], start["northing"] - g.start_point[1]) <= 1e-9
        if row.kind == "arc":
            assert element["radius"] == pytest.approx(1.0 / g.curvature_per_m, rel=1e-12)
        if row.kind == "transition":
            assert element["family"] == "polynomial"
            curve = g.curve
            assert element["form"] == curve.form
    # the profile: the same VPIs and curves over the stations of the horizontal alignment
    if route.profile is None:
        assert "profile" not in spec
    else:
        profile = parse_profile(spec["profile"])
        stations = np.linspace(h.start_station, h.end_station, 401)
        np.testing.assert_allclose(profile.elevation(stations), route.profile.elevation(stations), rtol=0,
                                   atol=1e-9 if make is not clipped else 0.03)
    # the geometry is easement's exact curves: no disagreement but what the file says of itself
    assert not [w for w in reading.warnings if " from the design parameters" in w or "height is" in w]


def test_easements_transitions_keep_case_form_and_shape(tmp_path):
    route = road()
    write_alignment_ifc(tmp_path / "road.ifc", route)
    elements = read_alignment(tmp_path / "road.ifc").spec["element"]
    transitions = [e for e in elements if e["type"] == "transition"]
    # road(): a case d B-spline entry and a case a Bezier exit with C = 0.45; a case e B-spline; a symmetric
    # case a Bezier pair with C = 1/2; a case e Bezier from tangent lengths 250 m and 300 m
    assert [(t["case"], t["form"]) for t in transitions] == [
        ("d", "bspline"), ("a", "bezier"), ("e", "bspline"), ("a", "bezier"), ("a", "bezier"), ("e", "bezier")]
    assert transitions[1]["shape"] == pytest.approx(0.45, abs=1e-12)
    assert transitions[3]["shape"] == pytest.approx(0.5, abs=1e-12) == transitions[4]["shape"]
    assert (transitions[5]["t1"], transitions[5]["t2"]) == (pytest.approx(250.0, abs=1e-9),
                                                            pytest.approx(300.0, abs=1e-9))
    assert transitions[1]["start_radius"] == pytest.approx(-420.0, rel=1e-12)  # a right turn
    assert transitions[1]["end_radius"] == math.inf


# ------------------------------------------- through the builder (app.element_spec)
DESIGN = {"speed_kmh": 100, "e_max": 0.07, "f_max": 0.12}  # not in IFC files: a design spec's keys


def built(reading):
    """The route easement builds from the mapping read (HorizontalAlignment.from_elements), with design keys."""
    return parse_alignment_spec({**reading.spec, **DESIGN}, "ifc").route()


@pytest.mark.parametrize("turn", [1, -1], ids=["left", "right"])
@pytest.mark.parametrize("kind", TRANSITIONS)
def test_built_alignment_follows_ifcopenshells_geometry(tmp_path, kind, turn):
    # The alignment easement builds from the file, against IfcOpenShell's evaluation of its geometry at
    # 21 points of every segment: within 1e-6 m (measured: 4.8e-7 m at most), but for IfcOpenShell's Helmert
    # curves (9.3e-5 m and 6.4e-3 m, the builder's joints report those gaps).
    r = 300.0 * turn
    model = new_model()
    alignment, written = add_alignment(model, "A", curve(kind, r), cant=cant(r) if kind == "VIENNESEBEND" else None)
    path = write(model, tmp_path / "a.ifc")
    h = built(read_alignment(path)).horizontal
    composite = alignment.Representation.Representations[0].Items[0]  # the plan (FootPrint with a profile)
    assert composite.is_a() == "IfcCompositeCurve"
    total, evaluate = _evaluator(ifcopenshell, composite)
    assert total == pytest.approx(h.length, abs=1e-9)
    along = 0.0
    worst = []
    for params in written:
        u = along + np.linspace(0.0, params.SegmentLength * (1 - 1e-12), 21)
        theirs = np.array([np.asarray(evaluate.evaluate(float(x)), dtype=float)[:2, 3] for x in u])
        worst.append(float(np.hypot(*(theirs - h.point(h.start_station + u)).T).max()))
        along += params.SegmentLength
    if kind == "HELMERTCURVE":
        assert max(worst[:1] + worst[2:3] + worst[4:]) <= 1e-6
        assert 5e-5 < worst[1] < 2e-4 and 1e-3 < worst[3] < 1e-2
        gaps = [j.gap for j in h.joints]
        assert gaps[1] == pytest.approx(worst[1], rel=0.05) and gaps[3] == pytest.approx(worst[3], rel=0.05)
    else:
        assert max(worst) <= 1e-6


@pytest.mark.parametrize("make", [plain, clipped], ids=["plain", "clipped"])
def test_easements_own_files_build_the_same_route(tmp_path, make):
    # IFC -> easement: the route built from easement's own file is the route written (elements of case a
    # and d; road() has the paper's case e transitions, which the element spec does not state).
    route = make()
    write_alignment_ifc(tmp_path / "route.ifc", route)
    back = built(read_alignment(tmp_path / "route.ifc"))
    h, g = route.horizontal, back.horizontal
    assert [e.kind for e in g.elements] == [e.kind for e in h.elements]
    assert g.end_station == pytest.approx(h.end_station, abs=1e-9)
    s = np.linspace(h.start_station, h.end_station, 2001)
    assert np.hypot(*(h.point(s) - g.point(s)).T).max() <= 1e-9
    assert max(j.gap for j in g.joints) <= 1e-8
    if route.profile is not None:  # clipped(): its last vertical curve is cut in the file (a warning says how much)
        assert np.abs(route.profile.elevation(s) - back.profile.elevation(s)).max() <= 0.03


def test_load_alignment_spec_reads_ifc(tmp_path):
    # The hook: app.alignment_spec.FILE_READERS[".ifc"] (the reader's warnings become AlignmentSpec.notes).
    from easement.app.alignment_spec import load_alignment_spec

    model = new_model()
    add_alignment(model, "north", curve("COSINECURVE", 300.0))
    add_alignment(model, "south", curve("HELMERTCURVE", -300.0), start=(0.0, 0.0))
    path = write(model, tmp_path / "two.ifc")
    with pytest.raises(FormatError, match=r"the file has 2 alignments \('north', 'south'\); choose one by name"):
        load_alignment_spec(path)
    spec = load_alignment_spec(path, "north")
    assert spec.notes == () and [e.kind for e in spec.route().horizontal.elements] == [
        "line", "transition", "arc", "transition", "line"]
    from easement.io.ifc.read import alignment_mapping

    mapping, notes = alignment_mapping(path, "south")
    assert mapping == read_alignment(path, "south").spec and notes and all("HELMERTCURVE" in n for n in notes)
    assert load_alignment_spec(path, "south").notes == notes


def test_command_line(tmp_path, capsys):
    from easement.cli import main

    model = new_model()
    add_alignment(model, "B1234", curve("HELMERTCURVE", -300.0))
    path = write(model, tmp_path / "b.ifc")
    assert main(["alignment", str(path), "--interval", "10", "--export", str(tmp_path / "b.csv")]) == 0
    out, err = capsys.readouterr()
    assert "B1234" in out and err.count("HELMERTCURVE") == 4  # two geometry gaps and two tangent turns
    rows = (tmp_path / "b.csv").read_text().splitlines()
    assert len(rows) > 36
    add_alignment(model, "B5678", curve("COSINECURVE", 500.0), start=(0.0, 0.0))
    write(model, path)
    assert main(["alignment", str(path), "--name", "B5678", "--json"]) == 0
    out, err = capsys.readouterr()
    assert '"B5678"' in out and err == ""


def test_millimetres_and_degrees(tmp_path):
    # A file in millimetres and degrees (IfcConversionBasedUnit): read in metres and bearings; IfcOpenShell's
    # geometry (which it evaluates in SI units) agrees.  IfcOpenShell's API returns the segment ends in
    # metres and radians, turned here into the file's units for the next StartPoint and StartDirection.
    model = ifcopenshell.file(schema="IFC4X3_ADD2")
    project = model.createIfcProject(ifcopenshell.guid.new(), Name="another tool")
    radian = model.create_entity("IfcSIUnit", UnitType="PLANEANGLEUNIT", Name="RADIAN")
    degree = model.create_entity(
        "IfcConversionBasedUnit", Dimensions=model.create_entity("IfcDimensionalExponents", 0, 0, 0, 0, 0, 0, 0),
        UnitType="PLANEANGLEUNIT", Name="degree", ConversionFactor=model.create_entity(
            "IfcMeasureWithUnit", ValueComponent=model.create_entity("IfcPlaneAngleMeasure", math.pi / 180.0),
            UnitComponent=radian))
    project.UnitsInContext = model.createIfcUnitAssignment((
        model.create_entity("IfcSIUnit", UnitType="LENGTHUNIT", Name="METRE", Prefix="MILLI"), degree))
    layout = api.get_horizontal_layout(api.create(model, "mm"))
    x, y, d = 431000000.0, 4581000000.0, 17.0
    for kind, r0, r1, length in [("LINE", 0, 0, 100000.0), ("CLOTHOID", 0, 300000.0, 80000.0),
                                 ("CIRCULARARC", 300000.0, 300000.0, 50000.0), ("BLOSSCURVE", 300000.0, 0, 60000.0)]:
        end = api.create_layout_segment(model, layout, model.createIfcAlignmentHorizontalSegment(
            StartPoint=model.createIfcCartesianPoint((x, y)), StartDirection=d, StartRadiusOfCurvature=float(r0),
            EndRadiusOfCurvature=float(r1), SegmentLength=length, PredefinedType=kind))
        x, y, d = 1000.0 * end[0][3], 1000.0 * end[1][3], math.degrees(math.atan2(end[1][0], end[0][0]))
    reading = read_alignment(write(model, tmp_path / "mm.ifc"))
    elements = reading.spec["element"]
    assert reading.spec["start"] == {"easting": 431000.0, "northing": 4581000.0, "bearing": 73.0}
    assert [(e["type"], e["length"]) for e in elements] == [("line", 100.0), ("transition", 80.0), ("arc", 50.0),
                                                             ("transition", 60.0)]
    assert elements[1]["end_radius"] == 300.0 and elements[2]["radius"] == 300.0
    assert elements[3]["start"]["easting"] == pytest.approx(431214.465, abs=1e-3)
    assert reading.warnings == () and reading.geometry


def test_alignments_without_a_horizontal_layout(tmp_path):
    # An IfcAlignment with no layout of its own (a child alignment reusing its parent's, or an empty one): left
    # out of "all"; chosen by name, an error naming it.
    model = new_model()
    add_alignment(model, "main", curve("CLOTHOID", 300.0))
    empty = model.create_entity("IfcAlignment", GlobalId=ifcopenshell.guid.new(), Name="child")
    path = write(model, tmp_path / "a.ifc")
    assert [r.name for r in read_alignments(path)] == ["main"]
    with pytest.raises(FormatError, match=rf"#{empty.id()} IfcAlignment.IsNestedBy = None nests no "
                                          "IfcAlignmentHorizontal"):
        read_alignments(path, "child")


def test_vertical_geometry_disagreeing(tmp_path):
    # The parabola's start height edited 1 cm up after IfcOpenShell made the gradient curve.
    model = new_model()
    alignment, _ = add_alignment(model, "A", curve("CLOTHOID", 300.0), vertical=grades(360.0)[:3] + [
        ("CONSTANTGRADIENT", 240.0, 120.0, 101.8, -0.01, -0.01, None)])
    (parabola,) = [p for p in model.by_type("IfcAlignmentVerticalSegment") if p.PredefinedType == "PARABOLICARC"]
    parabola.StartHeight = 102.01
    reading = read_alignment(write(model, tmp_path / "a.ifc"))
    (problem,) = [w for w in reading.warnings if "height is" in w]
    assert problem.startswith(f"vertical segment 1 (#{parabola.id()} IfcAlignmentVerticalSegment, PARABOLICARC): the "
                              "geometry's height is 0.01 m from the design parameters' at 0 m along it")


def close(a, b, path="spec"):
    """The largest difference of the numbers of two mappings of the same keys, lists and strings (m, degrees)."""
    if isinstance(a, dict):
        assert a.keys() == b.keys(), path
        return max([close(a[k], b[k], f"{path}.{k}") for k in a] or [0.0])
    if isinstance(a, list):
        assert len(a) == len(b), path
        return max([close(x, y, f"{path}[{i}]") for i, (x, y) in enumerate(zip(a, b))] or [0.0])
    if isinstance(a, float) and not (a == b):
        return abs(a - b)
    assert a == b, path
    return 0.0


@pytest.mark.parametrize("make", [plain, clipped], ids=["plain", "clipped"])
def test_ifc_to_easement_to_ifc(tmp_path, make):
    # easement's IFC -> the spec read -> the route built -> IFC again -> read: the same elements and numbers
    # (clipped(): the first reading turns the cut polynomial vertical curve into a parabola, which the second
    # file cuts again where the alignment ends: the same heights, a VPI elsewhere).
    route = make()
    write_alignment_ifc(tmp_path / "1.ifc", route)
    first = read_alignment(tmp_path / "1.ifc")
    write_alignment_ifc(tmp_path / "2.ifc", built(first))
    second = read_alignment(tmp_path / "2.ifc")
    assert close(first.spec["element"], second.spec["element"]) <= 1e-9
    if route.profile is None:
        assert close(first.spec, second.spec) <= 1e-9 and second.warnings == ()
    else:
        h = route.horizontal
        s = np.linspace(h.start_station, h.end_station, 401)
        np.testing.assert_allclose(parse_profile(first.spec["profile"]).elevation(s),
                                   parse_profile(second.spec["profile"]).elevation(s), rtol=0, atol=1e-9)
