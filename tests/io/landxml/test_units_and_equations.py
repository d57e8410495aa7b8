"""LandXML of other tools in imperial units, with station equations and directions (issue 12).

The files are written here by hand from a layout computed in feet by
``tests/data/landxml/make_other_tools.py``'s walker (scipy quadrature of the
curvature laws, not easement's code: the geometry is the same in any unit),
validated against the LandXML 1.2 subset schema (which restates the official
``Units/Imperial`` and ``StaEquation``), and read: every point must come back
as the file's number times the foot's length in metres (US survey foot
1200/3937 m, international foot 0.3048 m), to 1e-6 m.
"""

from __future__ import annotations

import importlib.util
import math
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.app.alignment_spec import parse_alignment_spec
from easement.errors import EasementError, FormatError
from easement.io.landxml.alignments import DIRECTION_TOLERANCE, LINEAR_UNITS, _dms_degrees, read_alignments

DATA = Path(__file__).resolve().parents[2] / "data" / "landxml"
US_FOOT = 1200.0 / 3937.0
_spec = importlib.util.spec_from_file_location("make_other_tools", DATA / "make_other_tools.py")
make = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(make)

IMPERIAL = ('<Imperial areaUnit="squareFoot" linearUnit="{unit}" volumeUnit="cubicYard" temperatureUnit="fahrenheit" '
            'pressureUnit="inchHG" angularUnit="{angles}" directionUnit="{angles}"/>')


def layout():
    """A road in feet: line, clothoid, arc, Bloss, line; stations from 10000 ft."""
    w = make.Walker((1_400_000.0, 15_000_000.0), math.radians(20.0), 10000.0)
    w.line(300.0)
    w.spiral("clothoid", math.inf, 1000.0, 250.0)
    w.arc(1000.0, 400.0)
    w.spiral("bloss", 1000.0, math.inf, 250.0)
    w.line(200.0)
    return w


def dms(degrees: float) -> str:
    """Decimal degrees as LandXML's 'decimal dd.mm.ss' text, seconds to 1e-6."""
    total = round(degrees * 3600.0 * 1e6)
    d, rest = divmod(total, 3600 * 10**6)
    m, s = divmod(rest, 60 * 10**6)
    return f"{d}.{m:02d}{s // 10**6:02d}{s % 10**6:06d}"


def document(rows, length, *, unit="USSurveyFoot", angles="decimal degrees", system=None, equations="",
             profile=True):
    units = IMPERIAL.format(unit=unit, angles=angles) if system is None else system
    pvis = ('<Profile><ProfAlign name="design"><PVI>10000.0 500.0</PVI><ParaCurve length="300.0">10600.0 512.0'
            '</ParaCurve><PVI>11400.0 504.0</PVI></ProfAlign></Profile>') if profile else ""
    return (f'<?xml version="1.0" encoding="UTF-8"?>\n<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" '
            f'version="1.2" date="2026-12-17" time="12:00:00"><Units>{units}</Units>'
            f'<Application name="Autodesk Civil 3D" version="2024"/><Alignments>'
            f'<Alignment name="US 101" length="{length!r}" staStart="10000.0"><CoordGeom>{"".join(rows)}</CoordGeom>'
            f"{pvis}{equations}</Alignment></Alignments></LandXML>\n")


def write(tmp_path, text, name="us.xml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def schema():
    xmlschema = pytest.importorskip("xmlschema")
    return xmlschema.XMLSchema(str(DATA / "landxml-1.2-subset.xsd"))


def ends_in_feet(rows):
    out = []
    for row in rows:
        n, e = (float(v) for v in re.search(r"<End>([^<]*)</End>", row).group(1).split())
        out.append((e, n))
    return np.array(out)


@pytest.mark.parametrize("unit", ["USSurveyFoot", "foot"])
def test_feet_are_converted_exactly(tmp_path, schema, unit):
    w = layout()
    path = write(tmp_path, document(w.rows, w.station - 10000.0, unit=unit))
    schema.validate(str(path))
    (found,) = read_alignments(path)
    factor = LINEAR_UNITS["Imperial"][unit]
    assert factor == (US_FOOT if unit == "USSurveyFoot" else 0.3048)
    assert found.spec["start_station"] == 10000.0 * factor
    assert found.spec["element"][2]["radius"] == 1000.0 * factor
    assert found.spec["element"][1]["length"] == 250.0 * factor
    assert len(found.notes) == 1 and f"lengths in {unit} (Units/Imperial) converted to metres, x {factor!r} m" \
        in found.notes[0]
    route = parse_alignment_spec(found.spec, "us.xml").route()
    ends = np.array([g.end_point for g in route.horizontal.geometry])
    assert np.abs(ends - ends_in_feet(w.rows) * factor).max() < 1e-6
    assert route.profile.stations.tolist() == [10000.0 * factor, 10600.0 * factor, 11400.0 * factor]
    assert float(route.profile.elevation(10000.0 * factor)) == pytest.approx(500.0 * factor, abs=1e-9)


def test_directions_in_every_angular_unit(tmp_path, schema):
    w = layout()
    deg = [re.sub(r'(dir(?:Start|End)?|delta)="([^"]*)"', lambda m: f'{m.group(1)}="{dms(float(m.group(2)))}"', r)
           for r in w.rows]
    rad = [re.sub(r'(dir(?:Start|End)?|delta)="([^"]*)"',
                  lambda m: f'{m.group(1)}="{math.radians(float(m.group(2)))!r}"', r) for r in w.rows]
    grads = [re.sub(r'(dir(?:Start|End)?|delta)="([^"]*)"',
                    lambda m: f'{m.group(1)}="{float(m.group(2)) * 400.0 / 360.0!r}"', r) for r in w.rows]
    # counter-clockwise from east in radians, as some tools write them
    east = [re.sub(r'(dir(?:Start|End)?)="([^"]*)"',
                   lambda m: f'{m.group(1)}="{math.pi / 2 - float(m.group(2))!r}"', r) for r in rad]
    for rows, angles in ((deg, "decimal dd.mm.ss"), (rad, "radians"), (grads, "grads"), (east, "radians")):
        path = write(tmp_path, document(rows, w.station - 10000.0, angles=angles))
        schema.validate(str(path))
        (found,) = read_alignments(path)
        assert len(found.notes) == 1, (angles, found.notes)  # the unit conversion, no direction disagreement
    # a dirEnd 0.01 degrees off, a delta 0.01 degrees off: noted, naming the element and the attribute
    rows = list(w.rows)
    rows[1] = re.sub(r'dirEnd="([^"]*)"', lambda m: f'dirEnd="{float(m.group(1)) + 0.01!r}"', rows[1])
    rows[2] = re.sub(r'delta="([^"]*)"', lambda m: f'delta="{float(m.group(1)) - 0.01!r}"', rows[2])
    (found,) = read_alignments(write(tmp_path, document(rows, w.station - 10000.0)))
    assert len(found.notes) == 3
    assert "CoordGeom element 1 <Spiral>: attribute dirEnd is 0.01° from the direction its points give" in found.notes[1]
    assert "CoordGeom element 2 <Curve>: attribute delta is 0.01° from the angle length / radius sweeps" in found.notes[2]
    assert math.radians(0.01) > DIRECTION_TOLERANCE


def test_dms_degrees():
    assert _dms_degrees("45.3025") == pytest.approx(45 + 30 / 60 + 25 / 3600, abs=1e-14)
    assert _dms_degrees("359.595999") == pytest.approx(359 + 59 / 60 + 59.99 / 3600, abs=1e-14)
    assert _dms_degrees("7") == 7.0 and _dms_degrees("-7.3") == -7.5
    for bad in ("45.6000", "45.0060", "x", "4.5.6", "", "1e3"):
        with pytest.raises(ValueError):
            _dms_degrees(bad)


def test_station_equations(tmp_path, schema):
    w = layout()
    # An equation at 10500 ft (in the clothoid): 10500 back = 11000 ahead; the next elements' staStart are
    # written as the stations with the equation applied, as Civil 3D shows them.
    rows = [re.sub(r'staStart="([^"]*)"', lambda m: f'staStart="{float(m.group(1)) + (500.0 if float(m.group(1)) > 10500 else 0.0)!r}"',
                   r) for r in w.rows]
    equation = '<StaEquation staInternal="10500.0" staBack="10500.0" staAhead="11000.0" desc="equation 1"/>'
    path = write(tmp_path, document(rows, w.station - 10000.0, equations=equation))
    schema.validate(str(path))
    (found,) = read_alignments(path)
    f = US_FOOT
    assert len(found.notes) == 2 and "staStart" not in found.notes[0]
    assert (f"1 station equations ({10500.0 * f!r} back = {11000.0 * f!r} ahead at {10500.0 * f!r} m): easement "
            "stations the alignment continuously from staStart") in found.notes[1]
    # the continuous stations stay right too; a staStart matching neither is noted
    (plain,) = read_alignments(write(tmp_path, document(w.rows, w.station - 10000.0, equations=equation)))
    assert len(plain.notes) == 2
    rows[3] = rows[3].replace('staStart="', 'staStart="1', 1)
    (off,) = read_alignments(write(tmp_path, document(rows, w.station - 10000.0, equations=equation)))
    assert any("CoordGeom element 3 <Spiral>: staStart = " in n and "with the station equations" in n for n in off.notes)
    # staBack that does not follow; a decreasing station; an equation outside the alignment; out of order
    bad_back = equation.replace('staBack="10500.0"', 'staBack="10400.0"')
    (noted,) = read_alignments(write(tmp_path, document(w.rows, w.station - 10000.0, equations=bad_back)))
    assert any(f"StaEquation 0: staBack = {10400.0 * f!r} m, but the stations before it reach" in n for n in noted.notes)
    for text, words in ((equation.replace("/>", ' staIncrement="decreasing"/>'), "staIncrement = 'decreasing'"),
                        (equation.replace('staInternal="10500.0"', 'staInternal="20000.0"'), "outside the alignment"),
                        (equation + equation, "must be after the previous equation's")):
        with pytest.raises(FormatError, match=words):
            read_alignments(write(tmp_path, document(w.rows, w.station - 10000.0, equations=text)))


def test_metric_units_and_refusals(tmp_path):
    w = make.Walker((431000.0, 4581000.0), math.radians(30.0), 10000.0)
    w.line(300.0)
    w.arc(-800.0, 200.0)
    metric = ('<Metric areaUnit="squareMeter" linearUnit="{}" volumeUnit="cubicMeter" temperatureUnit="celsius" '
              'pressureUnit="milliBars" angularUnit="decimal degrees" directionUnit="decimal degrees"/>')
    for unit, factor in (("millimeter", 0.001), ("kilometer", 1000.0), ("meter", 1.0)):
        path = write(tmp_path, document(w.rows, w.station - 10000.0, system=metric.format(unit), profile=False))
        (found,) = read_alignments(path)
        assert found.spec["element"][1]["radius"] == -800.0 * factor
        assert len(found.notes) == (0 if unit == "meter" else 1)
    for system, words in ((IMPERIAL.format(unit="meter", angles="radians"), "Units/Imperial linearUnit = 'meter'"),
                          (IMPERIAL.format(unit="foot", angles="degrees"), "angularUnit = 'degrees'"),
                          ("", "0 Units/Metric or Units/Imperial")):
        with pytest.raises(FormatError, match=words):
            read_alignments(write(tmp_path, document(w.rows, 500.0, system=system)))


_NAMES = st.sampled_from(["dir", "dirStart", "dirEnd", "delta", "staStart", "length", "radius", "staAhead",
                          "staInternal", "staBack", "staIncrement", "linearUnit", "angularUnit", "directionUnit"])
_TEXTS = st.sampled_from(["", "x", "-1", "0", "INF", "NaN", "1e400", "12.6099", "45.3025", "foot", "mile",
                          "grads", "decimal dd.mm.ss", "decreasing", " 7 "])


@pytest.mark.slow
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(edits=st.lists(st.tuples(_NAMES, _TEXTS, st.integers(0, 5)), min_size=1, max_size=4))
def test_fuzz_attributes(tmp_path, edits):
    w = layout()
    text = document(w.rows, w.station - 10000.0,
                    equations='<StaEquation staInternal="10500.0" staBack="10500.0" staAhead="11000.0"/>')
    for name, value, k in edits:
        hits = [m for m in re.finditer(rf' {name}="[^"]*"', text)]
        if hits:
            m = hits[k % len(hits)]
            text = text[:m.start()] + f' {name}="{value}"' + text[m.end():]
    try:
        read_alignments(write(tmp_path, text))
    except EasementError as error:
        assert str(error).startswith(str(tmp_path))
