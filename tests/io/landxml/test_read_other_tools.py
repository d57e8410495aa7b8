"""LandXML 1.2 alignments of other tools (Civil 3D-style files) read as element-wise specs.

The main file is ``tests/data/landxml/other-tools.xml``, written once by
``tests/data/landxml/make_other_tools.py`` with coordinates computed independently of
easement (plain trigonometry for lines and arcs, scipy.integrate.quad of the curvature
laws for spirals, rounded to 1e-10 m): every spiType easement reads, left and right,
INF radii, a compound spiral, two alignments, a profile with PVI, ParaCurve,
UnsymParaCurve and CircCurve.  Small variants are written by the tests themselves.
"""

from __future__ import annotations

import datetime
import math
import random
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from easement.errors import EasementError, FormatError
from easement.io.landxml import NAMESPACE, read_alignment_landxml, write_alignment_landxml
from easement.io.landxml.alignments import SPIRAL_KINDS, SPIRAL_TYPES, alignment_mapping, read_alignments
from easement.io.landxml.route import SPI_TYPES

DATA = Path(__file__).resolve().parents[2] / "data" / "landxml"
FILE = DATA / "other-tools.xml"
SUBSET = DATA / "landxml-1.2-subset.xsd"
WHEN = datetime.datetime(2026, 12, 17, 12, 0, 0)
INF = math.inf


def q(tag):
    return f"{{{NAMESPACE}}}{tag}"


def en(text):
    """LandXML "northing easting [elevation]" -> (easting, northing)."""
    north, east = (float(t) for t in text.split()[:2])
    return np.array([east, north])


@pytest.fixture(scope="module")
def read():
    return {a.name: a for a in read_alignments(FILE)}


def file_elements(name):
    root = ET.parse(FILE).getroot()
    alignment = next(a for a in root.iter(q("Alignment")) if a.get("name") == name)
    return list(alignment.find(q("CoordGeom")))


def segments(spec):
    """The element descriptions of HorizontalAlignment.from_elements for a mapping's elements."""
    from easement.alignment.chain import ArcSegment, LineSegment, SegmentStart, TransitionSegment

    out = []
    for e in spec["element"]:
        start = SegmentStart(**e["start"])
        if e["type"] == "line":
            out.append(LineSegment(e["length"], start=start))
        elif e["type"] == "arc":
            out.append(ArcSegment(e["radius"], e["length"], start=start))
        else:
            out.append(TransitionSegment(e["family"], e["length"], e["start_radius"], e["end_radius"], start=start))
    return out


def build(spec):
    from easement.alignment import HorizontalAlignment

    s = spec["start"]
    return HorizontalAlignment.from_elements((s["easting"], s["northing"]), s["bearing"], segments(spec),
                                             spec["start_station"])


# ------------------------------------------------------------ the mapping
def test_every_alignment_is_read_in_file_order(read):
    assert list(read) == ["Main road", "Ramp B"]
    assert [a.name for a in read_alignments(FILE)] == ["Main road", "Ramp B"]


def test_the_mapping_of_the_main_road(read):
    spec = read["Main road"].spec
    assert set(spec) == {"name", "start_station", "start", "element", "profile"}
    assert spec["name"] == "Main road" and spec["start_station"] == 1000.0
    kinds = [(e["type"], e.get("family")) for e in spec["element"]]
    assert kinds == [("line", None), ("transition", "clothoid"), ("arc", None), ("transition", "bloss"),
                     ("line", None), ("transition", "helmert"), ("arc", None), ("transition", "cosine"),
                     ("arc", None), ("transition", "sine"), ("line", None), ("transition", "viennese-bend"),
                     ("arc", None), ("transition", "clothoid"), ("line", None), ("transition", "cubic-parabola"),
                     ("arc", None)]
    radii = [(e["start_radius"], e["end_radius"]) for e in spec["element"] if e["type"] == "transition"]
    assert radii == [(INF, 300.0), (300.0, INF), (INF, -400.0), (-400.0, -250.0), (-250.0, INF), (INF, 500.0),
                     (500.0, INF), (INF, -600.0)]
    assert [e["radius"] for e in spec["element"] if e["type"] == "arc"] == [300.0, -400.0, -250.0, 500.0, -600.0]
    lengths = [e["length"] for e in spec["element"]]
    assert np.allclose(lengths, [100, 80, 120, 80, 60, 70, 90, 50, 40, 60, 50, 60, 50, 60, 40, 50, 30], rtol=0,
                       atol=1e-9)
    # The first line runs at azimuth 60 degrees (the generator's 30 degrees counter-clockwise from east).
    assert spec["start"] == {"easting": 431000.0, "northing": 4581000.0, "bearing": pytest.approx(60.0, abs=1e-9)}
    for e in spec["element"]:
        assert set(e["start"]) == {"easting", "northing", "bearing"}
        assert all(type(v) is float for v in e["start"].values())


def test_each_element_starts_at_its_files_start_point(read):
    """Northing-easting order: the mapping's (easting, northing) is the file's Start text reversed."""
    for name, alignment in read.items():
        for e, node in zip(alignment.spec["element"], file_elements(name)):
            assert [e["start"]["easting"], e["start"]["northing"]] == en(node.find(q("Start")).text).tolist()


def test_bearings_agree_with_the_files_azimuths(read):
    """dir/dirStart (decimal degrees, azimuths: Civil 3D's convention) are not read, but agree."""
    for e, node in zip(read["Main road"].spec["element"], file_elements("Main road")):
        azimuth = float(node.get("dir") or node.get("dirStart"))
        assert abs((e["start"]["bearing"] - azimuth + 180.0) % 360.0 - 180.0) < 1e-8


def test_a_curve_from_start_pi_and_end_only(tmp_path):
    """Without Center, radius and length: the direction from PI, the radius from the tangent, the length from End."""
    text = FILE.read_text(encoding="utf-8")
    node = re.search(r'<Curve rot="cw"[^>]*staStart="45\.0+"[^>]*>.*?</Curve>', text).group(0)
    start, end, pi = (re.search(f"<{t}>([^<]*)</{t}>", node).group(1) for t in ("Start", "End", "PI"))
    bare = f'<Curve rot="cw"><Start>{start}</Start><PI>{pi}</PI><End>{end}</End></Curve>'
    path = tmp_path / "bare.xml"
    path.write_text(text.replace(node, bare), encoding="utf-8")
    spec, notes = alignment_mapping(path, "Ramp B")
    arc = spec["element"][1]
    assert arc["type"] == "arc" and arc["radius"] == pytest.approx(-150.0, abs=1e-6)
    assert arc["length"] == pytest.approx(60.0, abs=1e-6)
    assert arc["start"]["bearing"] == pytest.approx(110.0, abs=1e-8)
    assert notes == ()


def test_one_alignment_by_name(read):
    spec, notes = alignment_mapping(FILE, "Ramp B")
    assert spec == read["Ramp B"].spec and notes == ()
    assert "profile" not in spec
    with pytest.raises(FormatError, match=r"2 alignments \('Main road', 'Ramp B'\); give the name of one"):
        alignment_mapping(FILE)
    with pytest.raises(FormatError, match=r"no Alignment named 'Ramp C'; the file holds 'Main road', 'Ramp B'"):
        alignment_mapping(FILE, "Ramp C")


# ----------------------------------------------------------- spiral types
def test_spiral_types_are_the_schemas_enumeration():
    """SPIRAL_KINDS is LandXML 1.2's spiralType enumeration, as the XSD in tests/data states it."""
    schema = ET.parse(SUBSET).getroot()
    xs = "{http://www.w3.org/2001/XMLSchema}"
    kind = next(t for t in schema.iter(f"{xs}simpleType") if t.get("name") == "spiralKind")
    assert [e.get("value") for e in kind.iter(f"{xs}enumeration")] == list(SPIRAL_KINDS)
    assert set(SPIRAL_TYPES) <= set(SPIRAL_KINDS)
    from easement.families import FAMILIES

    assert set(SPIRAL_TYPES.values()) <= set(FAMILIES)
    assert SPIRAL_TYPES["biquadratic"] == "helmert"  # Schramm's / Helmert's curvature law
    assert {SPIRAL_TYPES[k]: k for k in SPIRAL_TYPES} == SPI_TYPES  # the writer's is the inverse


@pytest.mark.parametrize("kind", sorted(set(SPIRAL_KINDS) - set(SPIRAL_TYPES)))
def test_spiral_types_without_a_family_are_refused(tmp_path, kind):
    path = tmp_path / "t.xml"
    path.write_text(FILE.read_text(encoding="utf-8").replace('spiType="bloss"', f'spiType="{kind}"'),
                    encoding="utf-8")
    with pytest.raises(FormatError, match=rf"Alignment 'Main road': CoordGeom element 3 <Spiral>: attribute "
                                          rf"spiType = '{kind}' has no easement family"):
        read_alignments(path)


def test_an_unknown_spiral_type_lists_the_schemas(tmp_path):
    path = tmp_path / "t.xml"
    path.write_text(FILE.read_text(encoding="utf-8").replace('spiType="bloss"', 'spiType="euler"'), encoding="utf-8")
    with pytest.raises(FormatError, match=r"spiType = 'euler' is not LandXML 1.2's; valid: biquadratic, bloss, "):
        read_alignments(path)


# ------------------------------------------------- end points, independently
def test_family_ends_match_the_files_end_points(read):
    """Each Curve's and Spiral's end, from the mapping by easement.families, is the file's End to 1e-6 m."""
    from easement.families import Spiral

    worst = 0.0
    for e, node in zip(read["Main road"].spec["element"], file_elements("Main road")):
        if e["type"] != "transition":
            continue
        k = [0.0 if math.isinf(r) else 1.0 / r for r in (e["start_radius"], e["end_radius"])]
        s = e["start"]
        end = Spiral(e["family"], e["length"], *k, start=(s["easting"], s["northing"]), start_bearing=s["bearing"]).end
        worst = max(worst, float(np.hypot(*(end - en(node.find(q("End")).text)))))
    assert worst < 1e-6


def test_the_built_alignment_ends_where_the_file_says(read):
    """HorizontalAlignment.from_elements of the mapping: every element's end is the file's End to 1e-6 m."""
    for name, alignment in read.items():
        built = build(alignment.spec)
        ends = [en(node.find(q("End")).text) for node in file_elements(name)]
        gaps = [float(np.hypot(*(g.end_point - end))) for g, end in zip(built.geometry, ends)]
        assert len(gaps) == len(ends) and max(gaps) < 1e-6, (name, max(gaps))
        assert max(j.gap for j in built.joints) < 1e-6
        assert built.start_station == alignment.spec["start_station"]
        assert built.length == pytest.approx(sum(e["length"] for e in alignment.spec["element"]), abs=1e-9)


def test_an_edited_end_is_noted(tmp_path):
    text = FILE.read_text(encoding="utf-8")
    node = re.search(r'<Spiral spiType="cosine".*?</Spiral>', text).group(0)
    end = re.search(r"<End>([^<]*)</End>", node).group(1)
    north, east = (float(t) for t in end.split())
    path = tmp_path / "t.xml"
    path.write_text(text.replace(node, node.replace(end, f"{north + 0.05:.10f} {east:.10f}")), encoding="utf-8")
    notes = read_alignments(path)[0].notes
    assert any(re.search(r"CoordGeom element 7 <Spiral>: <End> is 0\.05\d* m from the end its attributes give", n)
               for n in notes), notes


def test_a_gap_and_a_station_jump_are_kept_for_the_builder(tmp_path):
    """An element that does not start where the previous one ends keeps its own start; staStart is checked."""
    text = FILE.read_text(encoding="utf-8")
    node = re.search(r'<Line staStart="1380\.0+".*?</Line>', text).group(0)
    start = re.search(r"<Start>([^<]*)</Start>", node).group(1)
    north, east = (float(t) for t in start.split())
    moved = node.replace(f"<Start>{start}</Start>", f"<Start>{north:.10f} {east + 0.2:.10f}</Start>")
    moved = moved.replace('staStart="1380.0000000000"', 'staStart="1390.0"')
    path = tmp_path / "t.xml"
    path.write_text(text.replace(node, moved), encoding="utf-8")
    found = read_alignments(path)[0]
    assert found.spec["element"][4]["start"]["easting"] == pytest.approx(east + 0.2, abs=1e-9)
    assert any("element 4 <Line>: staStart = 1390.0 m, but the elements before it end at station 1380.0" in n
               for n in found.notes)
    built = build(found.spec)
    joint = max(built.joints, key=lambda j: j.gap)
    assert joint.gap == pytest.approx(0.2, abs=2e-3) and joint.station == pytest.approx(1380.0, abs=1e-9)


# ---------------------------------------------------------------- profile
def _tangent_elevation(s, vpi, g1, g2):
    return np.where(s < vpi[0], vpi[1] + g1 * (s - vpi[0]), vpi[1] + g2 * (s - vpi[0]))


def _offset_curve(s, vpi, g1, g2, l1, l2):
    """Textbook vertical curve: tangent elevation plus e (x/l)^2 from each end, e = A l1 l2 / (2 (l1 + l2))."""
    e = (g2 - g1) * l1 * l2 / (2.0 * (l1 + l2))
    x1 = np.clip(s - (vpi[0] - l1), 0.0, l1)
    x2 = np.clip(vpi[0] + l2 - s, 0.0, l2)
    offset = np.where(s < vpi[0], e * (x1 / l1) ** 2, e * (x2 / l2) ** 2)
    return _tangent_elevation(s, vpi, g1, g2) + offset


def _circle_curve(s, vpi, g1, g2, radius):
    """The circle at distance R from both grade lines (its centre solved from the two lines' equations)."""
    # Line j: g_j s - z + c_j = 0; a sag's centre lies above both (signed distance -R), a crest's below (+R).
    side = 1.0 if g2 > g1 else -1.0
    c = [vpi[1] - g * vpi[0] for g in (g1, g2)]
    rhs = [-side * radius * math.hypot(g, 1.0) - cj for g, cj in zip((g1, g2), c)]
    cs, cz = np.linalg.solve(np.array([[g1, -1.0], [g2, -1.0]]), np.array(rhs))
    feet = [cs - g * (g * cs - cz + cj) / (g * g + 1.0) for g, cj in zip((g1, g2), c)]
    inside = cz - side * np.sqrt(np.maximum(radius ** 2 - (s - cs) ** 2, 0.0))
    return np.where((s > feet[0]) & (s < feet[1]), inside, _tangent_elevation(s, vpi, g1, g2)), feet


def test_the_profile_mapping(read):
    vpis = read["Main road"].spec["profile"]["vpi"]
    assert [(v["station"], v["elevation"]) for v in vpis] == [(1000.0, 100.0), (1200.0, 104.0), (1400.0, 101.0),
                                                              (1650.0, 106.0), (2200.0, 103.0)]
    assert [v.get("curve") for v in vpis] == [None, "parabola", "parabola", "parabola", None]
    # ParaCurve: exact; UnsymParaCurve 60 + 100 m: the parabola of 160 m; CircCurve: its length attribute.
    g3, g4 = 5.0 / 250.0, -3.0 / 550.0
    assert [v.get("length") for v in vpis] == [None, 80.0, 160.0,
                                                pytest.approx(3000.0 * abs(math.atan(g4) - math.atan(g3)), abs=1e-9),
                                                None]


def test_approximate_vertical_curves_are_noted_with_the_height_difference(read):
    notes = read["Main road"].notes
    unsym = next(n for n in notes if "<UnsymParaCurve>" in n)
    circ = next(n for n in notes if "<CircCurve>" in n)
    assert "asymmetric parabola (60.0 m in, 100.0 m out)" in unsym and "symmetric parabola of length 160.0 m" in unsym
    assert "circular vertical curve (R = 3000.0 m)" in circ
    # The differences, recomputed here from the textbook forms of the three curves.
    g1, g2, g3 = -3.0 / 200.0, 5.0 / 250.0, -3.0 / 550.0
    s = np.linspace(1300.0, 1500.0, 200001)
    want = np.max(np.abs(_offset_curve(s, (1400.0, 101.0), g1, g2, 60.0, 100.0)
                         - _offset_curve(s, (1400.0, 101.0), g1, g2, 80.0, 80.0)))
    got = float(re.search(r"differs from it by up to ([0-9.e+-]+) m", unsym).group(1))
    assert got == pytest.approx(want, rel=1e-5)
    length = 3000.0 * abs(math.atan(g3) - math.atan(g2))
    s = np.linspace(1600.0, 1700.0, 200001)
    exact, feet = _circle_curve(s, (1650.0, 106.0), g2, g3, 3000.0)
    want = np.max(np.abs(exact - _offset_curve(s, (1650.0, 106.0), g2, g3, length / 2, length / 2)))
    got = float(re.search(r"differs from it by up to ([0-9.e+-]+) m", circ).group(1))
    assert got == pytest.approx(want, rel=1e-3) and 1e-6 < want < 1e-4
    assert feet[1] - feet[0] == pytest.approx(length, rel=1e-3)
    # The weinerBogen's missing cant is said too; nothing else.
    assert len(notes) == 3 and any("weinerBogen read as the Viennese bend's plain law" in n for n in notes)


def test_pvis_at_a_circular_curves_tangent_points(tmp_path):
    """Tools that write a CircCurve's tangent points as PVIs: the one the parabola reaches past is left out."""
    from easement.app.alignment_spec import parse_alignment_spec

    g1, g2, radius, sv, zv = -0.02, 0.08, 1000.0, 1206.336, 104.585
    t1, t2 = math.atan(g1), math.atan(g2)
    tangent = radius * math.tan((t2 - t1) / 2)
    s1, s2 = sv - tangent * math.cos(t1), sv + tangent * math.cos(t2)
    length = radius * (t2 - t1)
    assert s2 - sv < length / 2 < sv - s1  # the parabola reaches past the second tangent point only
    rows = [(1000.0, zv + g1 * (1000.0 - sv)), (s1, zv + g1 * (s1 - sv)), None, (s2, zv + g2 * (s2 - sv)),
            (1400.0, zv + g2 * (1400.0 - sv)), (2200.0, zv + g2 * (1400.0 - sv))]
    pvis = "".join(f"<PVI>{a:.6f} {b:.6f}</PVI>" if a else
                   f'<CircCurve length="{length:.6f}" radius="{radius}">{sv} {zv}</CircCurve>'
                   for a, b in (r if r else (None, None) for r in rows))
    text = re.sub(r'<ProfAlign name="Main road - design">.*?</ProfAlign>', f'<ProfAlign name="p">{pvis}</ProfAlign>',
                  FILE.read_text(encoding="utf-8"), flags=re.S)
    path = tmp_path / "t.xml"
    path.write_text(text, encoding="utf-8")
    found = read_alignments(path)[0]
    stations = [v["station"] for v in found.spec["profile"]["vpi"]]
    assert stations == [1000.0, round(s1, 6), sv, 1400.0, 2200.0]
    assert any(f"element 3 <PVI>: station {round(s2, 6)!r} m lies on the grade" in n and "left out" in n
               for n in found.notes)
    profile = parse_alignment_spec(found.spec, str(path)).route().profile
    assert profile.curves[0].length == pytest.approx(length, abs=1e-6)


def test_a_symmetric_unsym_para_curve_is_exact(tmp_path):
    path = tmp_path / "t.xml"
    path.write_text(FILE.read_text(encoding="utf-8").replace('lengthIn="60.0" lengthOut="100.0"',
                                                             'lengthIn="80.0" lengthOut="80.0"'), encoding="utf-8")
    found = read_alignments(path)[0]
    assert found.spec["profile"]["vpi"][2]["length"] == 160.0
    assert not any("<UnsymParaCurve>" in n for n in found.notes)


# -------------------------------------------------------------- round trip
def _route(spec):
    from easement.alignment.route import Route

    return Route(build(spec), None, spec["name"])


def _compare(a, b):
    assert a["name"] == b["name"] and a["start_station"] == pytest.approx(b["start_station"], abs=1e-9)
    assert len(a["element"]) == len(b["element"])
    for x, y in zip(a["element"], b["element"]):
        assert x["type"] == y["type"] and x.get("family") == y.get("family")
        for key in ("length", "radius", "start_radius", "end_radius"):
            if key in x:
                assert x[key] == pytest.approx(y[key], rel=1e-9, abs=1e-9), key
        for key in ("easting", "northing"):
            assert x["start"][key] == pytest.approx(y["start"][key], abs=1e-6)
        assert abs((x["start"]["bearing"] - y["start"]["bearing"] + 180.0) % 360.0 - 180.0) < 1e-7


def test_round_trip_landxml_easement_landxml(read, tmp_path):
    """The file -> mapping -> alignment -> easement's LandXML -> mapping: every element kept, valid against the XSD."""
    xmlschema = pytest.importorskip("xmlschema")
    schema = xmlschema.XMLSchema(str(SUBSET))
    assert not list(schema.iter_errors(str(FILE)))
    for name, first in read.items():
        route = _route(first.spec)
        path = tmp_path / f"{name}.xml"
        write_alignment_landxml(path, route, timestamp=WHEN)
        assert [f"{e.path}: {e.reason}" for e in schema.iter_errors(str(path))] == []
        tags = [n.tag.split("}")[1] for n in ET.parse(path).getroot().find(f".//{q('CoordGeom')}")]
        assert tags == [n.tag.split("}")[1] for n in file_elements(name)]
        again = read_alignments(path)[0]
        _compare(first.spec, again.spec)
        exact = read_alignment_landxml(path)
        kinds = [type(g).__name__ for g in route.horizontal.geometry]
        assert [type(g).__name__ for g in exact.horizontal.geometry] == kinds
        assert all(np.array_equal(g.end_point, h.end_point) for g, h in zip(exact.horizontal.geometry,
                                                                            route.horizontal.geometry))


def test_written_spirals_carry_their_spi_type(read, tmp_path):
    path = tmp_path / "road.xml"
    write_alignment_landxml(path, _route(read["Main road"].spec), timestamp=WHEN)
    kinds = [n.get("spiType") for n in ET.parse(path).getroot().iter(q("Spiral"))]
    assert kinds == ["clothoid", "bloss", "biquadratic", "cosine", "sinusoid", "weinerBogen", "clothoid",
                     "cubicParabola"]
    node = next(ET.parse(path).getroot().iter(q("Spiral")))
    assert (node.get("rot"), node.get("radiusStart"), node.get("radiusEnd")) == ("ccw", "INF", "300.0")


@pytest.mark.parametrize("segment, why", [
    ("cubic-parabola-tangent", "LandXML 1.2 has no spiType for it"),
    ("reverse", "it turns both ways"),
    ("cant", "its curvature carries the cant and centre-of-gravity term"),
])
def test_spirals_landxml_cannot_carry_are_refused(tmp_path, segment, why):
    from easement.alignment import HorizontalAlignment
    from easement.alignment.chain import LineSegment, TransitionSegment
    from easement.alignment.route import Route

    transition = {
        "cubic-parabola-tangent": TransitionSegment("cubic-parabola-tangent", 50.0, end_radius=300.0),
        "reverse": TransitionSegment("clothoid", 50.0, start_radius=300.0, end_radius=-300.0),
        "cant": TransitionSegment("viennese-bend", 50.0, end_radius=300.0, end_cant=0.1, centre_of_gravity_height=1.8),
    }[segment]
    route = Route(HorizontalAlignment.from_elements((0.0, 0.0), 90.0, [LineSegment(20.0), transition]), None, "r")
    with pytest.raises(EasementError, match=rf"element\[1\] is a .* transition, which the LandXML export cannot "
                                            rf"write: {why}"):
        write_alignment_landxml(tmp_path / "r.xml", route, timestamp=WHEN)
    assert not (tmp_path / "r.xml").exists()


# ------------------------------------------------------------------ errors
@pytest.mark.parametrize("old, new, message", [
    ('radiusEnd="300.0000000000"', 'radiusEnd="x"', r"element 1 <Spiral>: attribute radiusEnd = 'x' is not a number"),
    ('radiusEnd="300.0000000000"', 'radiusEnd="0"', r"element 1 <Spiral>: attribute radiusEnd = '0' must be a "
                                                    r"number > 0"),
    ('radiusEnd="300.0000000000"', 'radiusEnd="NaN"', r"attribute radiusEnd = 'NaN' must be a finite number or INF"),
    ('rot="ccw" staStart="1100', 'rot="left" staStart="1100', r"element 1 <Spiral>: attribute rot = 'left'; give "
                                                              r"'cw'"),
    ('length="80.0000000000" radiusStart="INF"', 'radiusStart="INF"', r"element 1 <Spiral>: missing attribute length"),
    ('<Line staStart="1000.0000000000"', '<IrregularLine staStart="1000.0000000000"', None),
    ("<Start>4581000.0000000000 431000.0000000000</Start>", "<Start>4581000.0</Start>",
     r"element 0 <Line>: <Start> = '4581000.0' must be 'northing easting'"),
    ("<Start>4581000.0000000000 431000.0000000000</Start>", '<Start pntRef="P1"/>',
     r"element 0 <Line>: <Start> refers to point 'P1' \(pntRef\)"),
    ('<ParaCurve length="80.0">', '<ParaCurve>', r"element 1 <ParaCurve>: missing attribute length"),
    ('lengthIn="60.0"', 'lengthIn="-60.0"', r"element 2 <UnsymParaCurve>: attribute lengthIn = '-60.0' must be a "
                                            r"number > 0"),
    ('radius="-3000.0"', 'radius="0.0"', r"element 3 <CircCurve>: attribute radius = '0.0' must be a nonzero"),
    ("<PVI>1000.0000000000 100.0000000000</PVI>", '<ParaCurve length="10">1000.0 100.0</ParaCurve>',
     r"element 0 <ParaCurve>: a profile starts at a PVI"),
    ("<PVI>2200.0000000000 103.0000000000</PVI>", "<PVI>1600.0 103.0</PVI>",
     r"element 4 <PVI>: station 1600.0 m must be after the previous one, 1650.0 m"),
])
def test_bad_values_name_the_element_and_attribute(tmp_path, old, new, message):
    text = FILE.read_text(encoding="utf-8")
    assert old in text
    if new.startswith("<IrregularLine"):
        text = re.sub(r'<Line staStart="1000\.0+"(.*?)</Line>', r'<IrregularLine staStart="1000.0"\1</IrregularLine>',
                      text, count=1)
        message = r"element 0 <IrregularLine>: not a plan element easement reads .*read_alignment_landxml"
    else:
        text = text.replace(old, new, 1)
    path = tmp_path / "bad.xml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(FormatError, match=message):
        read_alignments(path)


def test_entities_are_bounded(tmp_path):
    """The checked parse (io.landxml.document.parse_file): expat refuses an entity bomb and external entities."""
    head = '<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2"><Units><Metric linearUnit="meter"/></Units>'
    entities = "".join(f'<!ENTITY a{i + 1} "{f"&a{i};" * 10}">' for i in range(9))
    path = tmp_path / "bomb.xml"
    path.write_text(f'<!DOCTYPE x [<!ENTITY a0 "lol">{entities}]>{head}<Alignments><Alignment name="&a9;"/>'
                    "</Alignments></LandXML>", encoding="utf-8")
    with pytest.raises(FormatError, match="malformed XML: limit on input amplification"):
        read_alignments(path)
    path.write_text(f'<!DOCTYPE x [<!ENTITY e SYSTEM "file:///etc/passwd">]>{head}<Alignments><Alignment '
                    'name="&e;"/></Alignments></LandXML>', encoding="utf-8")
    with pytest.raises(FormatError, match="malformed XML: reference to external entity"):
        read_alignments(path)


def test_limits(tmp_path):
    from dataclasses import replace

    from easement.limits import LIMITS

    with pytest.raises(FormatError, match=r"CoordGeom has 17 elements, more than the limit max_pis = 16"):
        read_alignments(FILE, limits=replace(LIMITS, max_pis=16))
    with pytest.raises(FormatError, match=r"5 PVIs and vertical curves, more than the limit max_vpis = 4"):
        read_alignments(FILE, limits=replace(LIMITS, max_vpis=4))
    with pytest.raises(FormatError, match=r"more than the limit max_file_bytes = 1000 bytes"):
        read_alignments(FILE, limits=replace(LIMITS, max_file_bytes=1000))


@pytest.mark.slow
def test_many_on_grade_pvis_are_left_out_in_one_pass(tmp_path):
    """20,000 PVIs on the grades inside one long vertical curve: read in well under a second."""
    import time

    inner = "".join(f"<PVI>{1000.0 + 0.05 * i:.6f} {100.0 - 0.01 * 0.05 * i:.6f}</PVI>" for i in range(1, 10000))
    inner += '<ParaCurve length="1000.0">1500.0 95.0</ParaCurve>'
    inner += "".join(f"<PVI>{1500.0 + 0.05 * i:.6f} {95.0 + 0.01 * 0.05 * i:.6f}</PVI>" for i in range(1, 9990))
    pvis = f"<PVI>1000.0 100.0</PVI>{inner}<PVI>2200.0 102.0</PVI>"
    text = re.sub(r'<ProfAlign name="Main road - design">.*?</ProfAlign>', f'<ProfAlign name="p">{pvis}</ProfAlign>',
                  FILE.read_text(encoding="utf-8"), flags=re.S)
    path = tmp_path / "t.xml"
    path.write_text(text, encoding="utf-8")
    began = time.process_time()
    found = read_alignments(path)[0]
    assert time.process_time() - began < 2.0
    assert [v["station"] for v in found.spec["profile"]["vpi"]][:2] == [1000.0, 1500.0]
    assert sum("lies on the grade" in n for n in found.notes) == 19988


def test_station_equations_are_noted(tmp_path):
    # No staInternal (the schema requires it): placed where the stations reach staBack, noted (issue 12)
    path = tmp_path / "t.xml"
    path.write_text(FILE.read_text(encoding="utf-8").replace(
        "<CoordGeom>", '<StaEquation staAhead="2000.0" staBack="1500.0"/><CoordGeom>', 1), encoding="utf-8")
    notes = read_alignments(path)[0].notes
    assert any("StaEquation 0: no staInternal; placed where the stations reach staBack = 1500.0 m, at 1500.0 m" in n
               for n in notes)
    assert any("1 station equations (1500.0 back = 2000.0 ahead at 1500.0 m): easement stations the alignment "
               "continuously from staStart" in n for n in notes)


def test_not_landxml_or_nothing_to_read(tmp_path):
    path = tmp_path / "t.xml"
    path.write_text('<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" version="1.2"><Units><Metric '
                    'linearUnit="meter"/></Units></LandXML>', encoding="utf-8")
    with pytest.raises(FormatError, match="no Alignments/Alignment element"):
        read_alignments(path)
    path.write_text(FILE.read_text(encoding="utf-8").replace('linearUnit="meter"', 'linearUnit="foot"'),
                    encoding="utf-8")
    with pytest.raises(FormatError, match="Units/Metric linearUnit = 'foot' is not one of LandXML 1.2's metric"):
        read_alignments(path)
    with pytest.raises(FormatError, match="is a folder"):
        read_alignments(tmp_path)


# -------------------------------------------------------------------- fuzz
_ATTRIBUTES = ("length", "radius", "radiusStart", "radiusEnd", "rot", "spiType", "staStart", "lengthIn", "lengthOut")
_VALUES = ("", "x", "-1", "0", "INF", "-INF", "NaN", "1e400", "cw", "ccw", "clothoid", "1 2", "  5  ", "\u00e9")


def _mutations(seed: int, count: int):
    """Byte edits and attribute edits of the main file: each is a FormatError or reads (never a traceback)."""
    rng = random.Random(seed)
    text = FILE.read_text(encoding="utf-8")
    data = text.encode("utf-8")
    for _ in range(count):
        if rng.random() < 0.5:
            b = bytearray(data)
            for _ in range(rng.randint(1, 4)):
                i = rng.randrange(len(b))
                op = rng.random()
                if op < 0.4:
                    b[i] = rng.randrange(256)
                elif op < 0.7:
                    del b[i:i + rng.randint(1, 20)]
                else:
                    b[i:i] = bytes(rng.randrange(32, 127) for _ in range(rng.randint(1, 6)))
            yield bytes(b)
        else:
            attribute = rng.choice(_ATTRIBUTES)
            spots = [m.start(1) for m in re.finditer(rf'\b{attribute}="([^"]*)"', text)]
            if not spots:
                continue
            i = rng.choice(spots)
            j = text.index('"', i)
            yield (text[:i] + rng.choice(_VALUES) + text[j:]).encode("utf-8")


def _read_mutated(tmp_path, data: bytes):
    path = tmp_path / "m.xml"
    path.write_bytes(data)
    try:
        found = read_alignments(path)
    except FormatError as error:
        text = str(error)
        assert text.startswith(str(path)) and "\n" not in text, text
        return None
    from easement.app.alignment_spec import parse_alignment_spec

    for alignment in found:
        assert isinstance(alignment.spec, dict)
        for e in alignment.spec["element"]:
            assert e["length"] > 0 and all(math.isfinite(v) for v in e["start"].values())
        try:  # and on through the spec parser and the builder: an EasementError at most
            parse_alignment_spec(alignment.spec, str(path)).route()
        except EasementError:
            pass
    return found


def test_mutated_files_are_format_errors_or_read(tmp_path):
    results = [_read_mutated(tmp_path, data) for data in _mutations(12, 120)]
    assert any(r is None for r in results) and any(r is not None for r in results)


@pytest.mark.slow
def test_mutated_files_many(tmp_path):
    for data in _mutations(2026, 1500):
        _read_mutated(tmp_path, data)


def test_attribute_errors_name_the_attribute(tmp_path):
    """Every mutated attribute that makes the file unreadable names that attribute or its element."""
    text = FILE.read_text(encoding="utf-8")
    for attribute in ("length", "radius", "radiusStart", "radiusEnd", "rot", "spiType", "lengthIn", "lengthOut"):
        for value in ("x", "NaN", "-INF" if attribute != "rot" else "up"):
            m = re.search(rf'\b{attribute}="([^"]*)"', text)
            path = tmp_path / "a.xml"
            path.write_text(text[:m.start(1)] + value + text[m.end(1):], encoding="utf-8")
            try:
                read_alignments(path)
            except FormatError as error:
                assert f"attribute {attribute}" in str(error), (attribute, value, str(error))


# ------------------------------------------------------------ the command
def test_load_alignment_spec_builds_the_file(read):
    """easement's spec loader reads the .xml through this reader and W1's element-wise spec builder."""
    from easement.app.alignment_spec import load_alignment_spec

    spec = load_alignment_spec(FILE, "Main road")
    assert spec.notes == read["Main road"].notes and spec.name == "Main road"
    route = spec.route()
    ends = [en(node.find(q("End")).text) for node in file_elements("Main road")]
    assert max(float(np.hypot(*(g.end_point - e))) for g, e in zip(route.horizontal.geometry, ends)) < 1e-6
    assert route.profile is not None and route.profile.stations.tolist() == [1000.0, 1200.0, 1400.0, 1650.0, 2200.0]
    with pytest.raises(FormatError, match="give the name of one"):
        load_alignment_spec(FILE)


def test_easement_alignment_reads_a_landxml_file(capsys):
    from easement.cli import main

    assert main(["alignment", str(FILE), "--name", "Ramp B", "--json"]) == 0
    out = capsys.readouterr()
    assert '"Ramp B"' in out.out and out.err == ""
    assert main(["alignment", str(FILE), "--name", "Main road"]) == 0
    out = capsys.readouterr()
    warnings = [line for line in out.err.splitlines() if line.startswith("easement: warning: ")]
    assert len(warnings) == 3 and "<CircCurve>" in warnings[2] and "Alignment: Main road" in out.out
    # Without --name: every alignment of the file, one summary after another (issue 12)
    assert main(["alignment", str(FILE)]) == 0
    out = capsys.readouterr()
    assert out.out.count("Alignment: ") == 2 and out.out.index("Alignment: Main road") < out.out.index(
        "Alignment: Ramp B")
    assert len([line for line in out.err.splitlines() if line.startswith("easement: warning: ")]) == 3
    assert main(["alignment", str(FILE), "--name", "Ramp C"]) == 2
    assert "no Alignment named 'Ramp C'; the file holds 'Main road', 'Ramp B'" in capsys.readouterr().err


def test_name_is_for_other_tools_files_only(capsys):
    from easement.cli import main

    assert main(["alignment", "examples/tutorial.toml", "--name", "x"]) == 2
    assert "name = 'x' chooses an alignment of a .xml" in capsys.readouterr().err


# ------------------------------------------------------- property: any route
def _random_route(draw):
    from hypothesis import strategies as st

    from easement.alignment import HorizontalAlignment
    from easement.alignment.chain import ArcSegment, LineSegment, TransitionSegment
    from easement.alignment.route import Route

    families = ["clothoid", "bloss", "helmert", "cosine", "sine", "viennese-bend"]
    segments = [LineSegment(draw(st.floats(10.0, 200.0)))]
    for _ in range(draw(st.integers(1, 3))):
        r = draw(st.floats(150.0, 2000.0)) * draw(st.sampled_from([1.0, -1.0]))
        family = draw(st.sampled_from(families + ["cubic-parabola"]))
        segments.append(TransitionSegment(family, draw(st.floats(20.0, 120.0)), end_radius=r))
        segments.append(ArcSegment(r, draw(st.floats(5.0, 150.0))))
        segments.append(TransitionSegment(draw(st.sampled_from(families)), draw(st.floats(20.0, 120.0)),
                                          start_radius=r))
        segments.append(LineSegment(draw(st.floats(1.0, 100.0))))
    start = (draw(st.floats(-1e6, 1e6)), draw(st.floats(-1e6, 1e6)))
    horizontal = HorizontalAlignment.from_elements(start, draw(st.floats(0.0, 359.9)), segments,
                                                   draw(st.floats(-1000.0, 10000.0)))
    return Route(horizontal, None, "random"), segments


@pytest.mark.slow
def test_any_route_by_elements_survives_easements_landxml(tmp_path):
    """hypothesis: a route of random families, left and right, written by easement and read as another tool's."""
    from hypothesis import given, settings
    from hypothesis import strategies as st

    @settings(max_examples=25, deadline=None)
    @given(st.data())
    def check(data):
        route, segments = _random_route(data.draw)
        path = tmp_path / "r.xml"
        write_alignment_landxml(path, route, timestamp=WHEN)
        found = read_alignments(path)[0]
        assert [n for n in found.notes if "weinerBogen" not in n] == []
        elements = found.spec["element"]
        assert len(elements) == len(segments)
        for e, seg, g in zip(elements, segments, route.horizontal.geometry):
            assert e["length"] == pytest.approx(seg.length, rel=1e-12, abs=1e-9)
            if e["type"] == "arc":
                assert e["radius"] == pytest.approx(seg.radius, rel=1e-9)
            elif e["type"] == "transition":
                assert e["family"] == seg.family
                assert (e["start_radius"], e["end_radius"]) == pytest.approx((seg.start_radius, seg.end_radius),
                                                                             rel=1e-12)
            assert [e["start"]["easting"], e["start"]["northing"]] == pytest.approx(g.start_point.tolist(), abs=1e-9)
        rebuilt = build(found.spec)
        gaps = [float(np.hypot(*(a.end_point - b.end_point))) for a, b in zip(rebuilt.geometry,
                                                                              route.horizontal.geometry)]
        assert max(gaps) < 1e-6

    check()
