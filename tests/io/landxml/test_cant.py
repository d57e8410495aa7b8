"""LandXML 1.2 cant (io/landxml/cant.py): a route's CantLayout as Cant with CantStations, valid against the XSD,
read back exactly; other tools' Cant (Civil 3D-style: appliedCant in mm, curvature cw/ccw) read from its stations."""

from __future__ import annotations

import datetime
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.alignment.cant import CantLayout, CantSegment
from easement.alignment.route import Route
from easement.errors import EasementError, FormatError
from easement.io.landxml import read_alignment_landxml, write_alignment_landxml
from easement.io.landxml.alignments import read_alignments
from easement.io.landxml.cant import ROTATION_POINTS, TRANSITION_TYPES

from ..ifc.test_cant import polynomial_route, railway

xmlschema = pytest.importorskip("xmlschema")
SUBSET = Path(__file__).resolve().parents[2] / "data" / "landxml" / "landxml-1.2-subset.xsd"
WHEN = datetime.datetime(2026, 12, 17, 18, 0, 0)


@pytest.fixture(scope="module")
def schema():
    return xmlschema.XMLSchema(str(SUBSET))


@pytest.mark.parametrize("axis", ["inner_rail", "centreline"])
@pytest.mark.parametrize("entry, exit, turn", [("clothoid", "bloss", 1), ("helmert", "cosine", -1),
                                               ("sine", "viennese-bend", -1)])
def test_round_trip_is_exact_and_valid(tmp_path, schema, axis, entry, exit, turn):
    route = railway(entry, exit, axis, turn, station=-33.25, cant=0.1234567)
    path = tmp_path / "r.xml"
    write_alignment_landxml(path, route, timestamp=WHEN)
    schema.validate(str(path))
    back = read_alignment_landxml(path)
    assert back.cant.segments == route.cant.segments and back.cant.axis == axis and back.cant.rail_distance == 1.5
    # what any reader sees: the stations, appliedCant in mm, the side, the ramps' spiralType
    other = read_alignments(path)[0]
    assert other.cant.axis == axis and [s.shape for s in other.cant.segments] == [s.shape for s in
                                                                                   route.cant.segments]
    assert max(abs(a.start_cant - b.start_cant) + abs(a.end_cant - b.end_cant) + abs(a.start_station - b.start_station)
               for a, b in zip(other.cant.segments, route.cant.segments)) < 1e-12
    text = path.read_text()
    assert f'rotationPoint="{ROTATION_POINTS[axis]}"' in text and f'transitionType="{TRANSITION_TYPES[exit]}"' in text
    assert 'appliedCant="123.4567"' in text and ('curvature="cw"' in text) == (turn < 0)


def test_a_jump_is_two_stations_at_one_station(tmp_path, schema):
    route = railway()
    s = list(route.cant.segments)
    s[2] = CantSegment(s[2].start_station, s[2].length, 0.1, 0.1)
    s[3] = CantSegment(s[3].start_station, s[3].length, 0.1, 0.0, "bloss")
    route = Route(route.horizontal, route.profile, "jump", cant=CantLayout(tuple(s), 1.5, "inner_rail"))
    path = tmp_path / "j.xml"
    write_alignment_landxml(path, route, timestamp=WHEN)
    schema.validate(str(path))
    assert read_alignment_landxml(path).cant.segments == route.cant.segments
    assert [x.end_cant for x in read_alignments(path)[0].cant.segments][1:3] == [0.12, 0.1]


def test_an_edited_cant_is_refused_and_a_curvature_ramp_under_a_polynomial_too(tmp_path):
    path = tmp_path / "r.xml"
    write_alignment_landxml(path, railway(), timestamp=WHEN)
    path.write_text(path.read_text().replace('appliedCant="120.0"', 'appliedCant="121.0"', 1))
    with pytest.raises(FormatError, match="the file was edited after easement wrote it"):
        read_alignment_landxml(path)
    with pytest.raises(EasementError, match="no LandXML 1.2 spiralType states") as error:
        write_alignment_landxml(tmp_path / "p.xml", polynomial_route(), timestamp=WHEN)
    assert error.value.field == "cant.segments[1].shape" and not (tmp_path / "p.xml").exists()


OTHER = """<?xml version="1.0" encoding="UTF-8"?>
<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" version="1.2" date="2026-12-17" time="18:00:00">
  <Units><{system} linearUnit="{unit}" areaUnit="{area}" volumeUnit="{volume}" temperatureUnit="{temp}"
    pressureUnit="{pressure}" angularUnit="decimal degrees" directionUnit="decimal degrees"/></Units>
  <Alignments>
    <Alignment name="track" length="300" staStart="100">
      <CoordGeom><Line staStart="100" length="300"><Start>0 0</Start><End>300 0</End></Line></CoordGeom>
      <Cant name="track cant" gauge="{gauge}" rotationPoint="{point}" equilibriumConstant="11.8">
        <CantStation station="100" appliedCant="0" curvature="cw" speed="120" transitionType="clothoid"/>
        <SpeedStation station="150" speed="100"/>
        <CantStation station="180" appliedCant="{cant}" curvature="cw"{second}/>
        <CantStation station="300" appliedCant="{cant}" curvature="cw" transitionType="bloss"/>
        <CantStation station="400" appliedCant="0" curvature="ccw"/>
      </Cant>
    </Alignment>
  </Alignments>
</LandXML>
"""


def other(tmp_path, *, imperial=False, point="insideRail", second="", gauge=None):
    values = dict(system="Imperial", unit="foot", area="squareFoot", volume="cubicYard", temp="fahrenheit",
                  pressure="inchHG", gauge=gauge or 4.7083333, cant=4.0) if imperial else dict(
        system="Metric", unit="meter", area="squareMeter", volume="cubicMeter", temp="celsius", pressure="milliBars",
        gauge=gauge or 1.435, cant=100.0)
    path = tmp_path / "other.xml"
    path.write_text(OTHER.format(point=point, second=second, **values))
    return path


def test_another_tools_cant(tmp_path, schema):
    path = other(tmp_path)
    schema.validate(str(path))
    (reading,) = read_alignments(path)
    cant = reading.cant
    assert (cant.rail_distance, cant.axis) == (1.435, "inner_rail")
    assert [(s.start_station, s.length, s.start_cant, s.end_cant, s.shape) for s in cant.segments] == [
        (100.0, 80.0, 0.0, -0.1, "clothoid"), (180.0, 120.0, -0.1, -0.1, "constant"),
        (300.0, 100.0, -0.1, 0.0, "bloss")]
    assert reading.notes == ()


def test_another_tools_cant_in_feet_and_inches_and_what_is_noted(tmp_path):
    (reading,) = read_alignments(other(tmp_path, imperial=True, point="outsideRail", second=' transitionType="cubic"'))
    cant = reading.cant
    assert cant.rail_distance == pytest.approx(4.7083333 * 0.3048, rel=1e-15)
    assert cant.segments[0].end_cant == pytest.approx(-4.0 * 0.0254, rel=1e-15)
    assert cant.segments[1].start_station == pytest.approx(180 * 0.3048, rel=1e-15)
    assert cant.axis == "centreline" and cant.segments[1].shape == "clothoid"  # 'cubic' has no cant law here
    joined = " | ".join(reading.notes)
    assert "rotationPoint 'outsideRail' is no axis easement has" in joined
    assert "transitionType 'cubic' is no cant law easement has" in joined


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(attribute=st.sampled_from(["station", "appliedCant", "curvature", "gauge"]),
       value=st.sampled_from(["", "x", "nan", "inf", "-5", "1e400", "left", "ccw", "250"]))
def test_bad_cant_attributes_are_format_errors(tmp_path, attribute, value):
    path = other(tmp_path)
    text = path.read_text()
    if attribute == "gauge":
        text = text.replace('gauge="1.435"', f'gauge="{value}"')
    else:
        station = '<CantStation station="180" appliedCant="100.0" curvature="cw"'
        text = text.replace(station, station.replace(f'{attribute}="', f'{attribute}="{value}" x{attribute}="'), 1)
    path.write_text(text)
    try:
        (reading,) = read_alignments(path)
    except EasementError as error:
        assert error.field
        return
    assert isinstance(reading.cant, CantLayout)


SHAPES = ("constant", "clothoid", "bloss", "helmert", "cosine", "sine", "viennese-bend")


@pytest.mark.slow
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(cuts=st.lists(st.floats(5.0, 200.0), min_size=1, max_size=6),
       cants=st.lists(st.floats(-0.2, 0.2), min_size=7, max_size=7),
       shapes=st.lists(st.sampled_from(SHAPES), min_size=6, max_size=6),
       axis=st.sampled_from(["centreline", "inner_rail"]), start=st.floats(-50.0, 0.0), jump=st.booleans())
def test_any_layout_is_written_exactly_or_refused_naming_a_field(tmp_path, cuts, cants, shapes, axis, start, jump):
    """Random layouts over the railway's stations: LandXML keeps them exactly; IFC keeps them or refuses naming
    ``cant.segments[i]``; never another error."""
    from easement.io.ifc.cant import cant_layout_segments

    route = railway()
    lo, hi = route.start_station, route.end_station
    stations = [lo + start] + [lo + start + sum(cuts[:i + 1]) for i in range(len(cuts))]
    stations[-1] = max(stations[-1], hi)
    segments = []
    for i, (a, b) in enumerate(zip(stations, stations[1:])):
        d0 = cants[i] if (jump or not segments) else segments[-1].end_cant
        shape = shapes[i]
        segments.append(CantSegment(a, b - a, d0, d0 if shape == "constant" else cants[i + 1], shape))
    layout = CantLayout(tuple(segments), 1.5, axis)
    routed = Route(route.horizontal, route.profile, "fuzz", cant=layout)
    path = tmp_path / "f.xml"
    write_alignment_landxml(path, routed, timestamp=WHEN)
    assert read_alignment_landxml(path).cant.segments == layout.segments
    try:
        written = cant_layout_segments(routed)
    except EasementError as error:
        assert error.field.startswith("cant.segments[")
        return
    assert all(c.cants[1] - c.cants[0] == pytest.approx(0.0, abs=1e-12) or c.kind != "CONSTANTCANT"
               for c in written[2])
