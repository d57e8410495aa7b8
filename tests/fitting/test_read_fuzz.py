"""Fuzzing the DXF and LandXML survey readers through ``easement fit`` in-process: exit 0, or 2 with one line.

DXF files are written by ezdxf (LWPOLYLINE, 2D/3D POLYLINE and POINT entities on random layers, with
finite, huge, tiny and non-finite coordinates), then mutated at the byte level (cut, a line replaced, a
line repeated); LandXML files hold ``CgPoints`` and ``IrregularLine`` point lists of random words and
are mutated the same way.  A RuntimeWarning (numpy's overflow) is an error here, as a traceback is.
"""

import io
import warnings

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.cli import main

ezdxf = pytest.importorskip("ezdxf")

NUMBERS = st.one_of(
    st.floats(-300.0, 300.0).map(lambda d: d),  # near the origin below: a small route
    st.sampled_from([0.0, 1e308, -1e308, 1e-320, float("nan"), float("inf"), 180.0, 90.0]),
)
ORIGIN = (431000.0, 5402000.0)


def _coordinate(value, axis):
    return ORIGIN[axis] + value if abs(value) <= 300.0 else value


POINT = st.tuples(NUMBERS, NUMBERS, NUMBERS).map(lambda p: (_coordinate(p[0], 0), _coordinate(p[1], 1), p[2]))
ENTITY = st.tuples(st.sampled_from(["LWPOLYLINE", "POLYLINE2D", "POLYLINE3D", "POINT"]),
                   st.lists(POINT, min_size=1, max_size=8), st.sampled_from(["0", "survey", "other"]))


def _mutate(data: bytes, how, where, text: bytes) -> bytes:
    lines = data.split(b"\n")
    k = int(where * len(lines)) % max(len(lines), 1)
    if how == "cut":
        return data[:int(where * len(data))]
    if how == "replace":
        lines[k] = text
    elif how == "repeat":
        lines[k:k] = lines[k:k + 6]
    return b"\n".join(lines)


MUTATION = st.tuples(st.sampled_from(["none", "none", "cut", "replace", "repeat"]), st.floats(0.0, 1.0),
                     st.binary(max_size=12) | st.sampled_from([b"nan", b"1e999", b"-1", b"LWPOLYLINE", b"0", b"10",
                                                                b"EOF", b"SECTION", b"ENDSEC", b"</CgPoints>"]))


def _run(path, capsys, *extra):
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        status = main(["fit", str(path), "--scheduler", "serial", *extra])
    out, err = capsys.readouterr()
    assert status in (0, 2), (status, err)
    if status == 2:
        assert err.startswith("easement: error:") and err.count("\n") == 1, err
        assert "Traceback" not in err
    else:
        assert "Traceback" not in err and "Warning" not in err, err
    return status, err


def _dxf_bytes(entities) -> bytes:
    doc = ezdxf.new()
    msp = doc.modelspace()
    for kind, points, layer in entities:
        attribs = {"layer": layer}
        if kind == "LWPOLYLINE":
            msp.add_lwpolyline([p[:2] for p in points], dxfattribs=attribs)
        elif kind == "POLYLINE2D":
            msp.add_polyline2d([p[:2] for p in points], dxfattribs=attribs)
        elif kind == "POLYLINE3D":
            msp.add_polyline3d(points, dxfattribs=attribs)
        else:
            for p in points:
                msp.add_point(p, dxfattribs=attribs)
    stream = io.StringIO()
    doc.write(stream)
    return stream.getvalue().encode("utf-8")


@pytest.mark.slow
@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(ENTITY, max_size=4), MUTATION, st.sampled_from([None, "survey", "missing"]))
def test_fuzz_dxf_through_the_command(tmp_path, capsys, entities, mutation, layer):
    try:
        data = _dxf_bytes(entities)
    except (ValueError, TypeError, OverflowError):  # ezdxf refuses to write it: nothing to read
        return
    path = tmp_path / "fuzz.dxf"
    path.write_bytes(_mutate(data, *mutation))
    _run(path, capsys, *(["--layer", layer] if layer else []))


WORD = st.one_of(NUMBERS.map(repr), st.text(alphabet="0123456789.-eE+naif", max_size=6))


def _northing_easting(words):
    # every first and second number near the origin (northing, easting) so that some files are a route
    out = []
    for i, w in enumerate(words):
        try:
            v = float(w)
        except ValueError:
            out.append(w)
            continue
        out.append(repr(_coordinate(v, 1 - i % 2)) if abs(v) <= 300.0 and i % 3 < 2 else w)
    return out


def _landxml(points, lines, namespace, units) -> bytes:
    ns = ' xmlns="http://www.landxml.org/schema/LandXML-1.2" version="1.2"' if namespace else ""
    unit = '<Units><Metric linearUnit="meter"/></Units>' if units else '<Units><Imperial linearUnit="foot"/></Units>'
    cg = "".join(f"<CgPoint name=\"{k}\">{' '.join(_northing_easting(p))}</CgPoint>" for k, p in enumerate(points))
    irregular = "".join(f"<IrregularLine><{tag}>{' '.join(_northing_easting(w))}</{tag}></IrregularLine>"
                        for tag, w in lines)
    return (f'<?xml version="1.0"?><LandXML{ns}>{unit}<CgPoints>{cg}</CgPoints>'
            f'<PlanFeatures><PlanFeature name="f">{irregular}</PlanFeature></PlanFeatures></LandXML>').encode()


@pytest.mark.slow
@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.lists(WORD, min_size=0, max_size=4), max_size=8),
       st.lists(st.tuples(st.sampled_from(["PntList2D", "PntList3D"]), st.lists(WORD, max_size=24)), max_size=2),
       st.booleans() | st.just(True), st.booleans() | st.just(True), MUTATION)
def test_fuzz_landxml_through_the_command(tmp_path, capsys, points, lines, namespace, units, mutation):
    path = tmp_path / "fuzz.xml"
    path.write_bytes(_mutate(_landxml(points, lines, namespace, units), *mutation))
    _run(path, capsys)
