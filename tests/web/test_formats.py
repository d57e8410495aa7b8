"""``GET /api/formats``: the export registry (easement.io.formats) as the web serves it, and every format it
lists as available exporting through ``POST /api/export/design|alignment``.

The files are checked by what their formats' own specifications put at the start (the DXF section
marker, the STEP and IFC ``ISO-10303-21;`` header, IGES's ``S`` in column 73, the PNG signature, the
PDF header, an SVG root, LandXML's root element, the CSV header), by JSON parsing, and by the zip a
route's DXF with a profile drawing becomes.
"""

from __future__ import annotations

import io
import json
import sys
import tomllib
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import replace
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from easement.io.formats import FORMATS, KINDS, formats
from easement.limits import LIMITS
from easement.web import service
from easement.web.app import create_app

ROAD = tomllib.loads((Path(__file__).resolve().parents[2] / "examples" / "road_100kmh.toml").read_text("utf-8"))
CASE_C = {"case": "c", "delta": 559.0, "start": {"angle": 18.43494882292201, "radius": -995.0},
          "end": {"y": 0.0, "angle": 0.0, "radius": 497.5}}
KEYS = ["name", "kind", "suffixes", "media_type", "label", "extra", "available"]


@pytest.fixture(scope="module")
def client():
    # A route's figure (svg, png, pdf) takes about 1.3 s of CPU in a worker: on a loaded 2-core machine (load 13)
    # more than the default limit of 10 s of wall-clock time.  These tests check the files, not the limit
    # (tests/web/test_errors.py and test_workers.py do): a limit no loaded machine reaches.
    with TestClient(create_app(replace(LIMITS, max_request_seconds=600.0))) as c:
        yield c


def _looks_like(name: str, data: bytes) -> None:
    """``data`` starts as a file of format ``name`` must."""
    if name == "dxf":
        assert data.lstrip().startswith(b"0") and b"SECTION" in data[:64] and data.rstrip().endswith(b"EOF")
    elif name in ("step", "ifc"):
        assert data.startswith(b"ISO-10303-21;") and data.rstrip().endswith(b"END-ISO-10303-21;")
    elif name == "iges":
        assert data[72:73] == b"S"
    elif name == "landxml":
        assert ET.fromstring(data).tag.endswith("LandXML")
    elif name == "csv":
        assert data.split(b"\n", 1)[0].count(b",") >= 3
    elif name == "json":
        assert isinstance(json.loads(data), dict)
    elif name == "svg":
        assert ET.fromstring(data).tag == "{http://www.w3.org/2000/svg}svg"
    elif name == "png":
        assert data.startswith(b"\x89PNG\r\n\x1a\n")
    elif name == "pdf":
        assert data.startswith(b"%PDF-")
    else:  # pragma: no cover - a new format needs its check here
        raise AssertionError(f"no check for {name}")


def test_formats_are_the_registry(client):
    response = client.get("/api/formats")
    assert response.status_code == 200
    entries = response.json()
    assert entries == [f.as_dict() for f in FORMATS]
    assert [list(e) for e in entries] == [KEYS] * len(FORMATS)
    for entry, fmt in zip(entries, FORMATS):
        assert entry["kind"] in KINDS and entry["suffixes"] == list(fmt.suffixes)
        assert entry["available"] is fmt.available()
    # The curve's and the route's names are the web's format lists.
    assert [e["name"] for e in entries if e["kind"] == "curve"] == list(service.DESIGN_EXPORTS)
    assert [e["name"] for e in entries if e["kind"] == "route"] == list(service.ALIGNMENT_EXPORTS)
    assert {(e["name"], e["kind"]) for e in entries} == {(f.name, f.kind) for f in FORMATS}  # one entry each


def test_the_schema_lists_the_registry(client):
    schema = client.get("/openapi.json").json()["components"]["schemas"]
    assert schema["DesignExportRequest"]["properties"]["format"]["enum"] == [f.name for f in formats("curve")]
    assert schema["AlignmentExportRequest"]["properties"]["format"]["enum"] == [f.name for f in formats("route")]


@pytest.mark.parametrize("fmt", [f for f in FORMATS if f.available()], ids=lambda f: f"{f.kind}-{f.name}")
@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_every_available_format_exports(client, fmt):
    if fmt.kind == "curve":
        body, url, stem = {"spec": CASE_C, "format": fmt.name, "name": "case c"}, "/api/export/design", "case_c"
    else:
        body, url, stem = {"spec": ROAD, "format": fmt.name}, "/api/export/alignment", "Road_at_100_km_h"
    response = client.post(url, json=body)
    assert response.status_code == 200, response.text
    disposition = response.headers["content-disposition"]
    media = response.headers["content-type"].split(";")[0]
    if fmt.kind == "route" and fmt.name == "dxf":  # the road has a profile: plan and profile drawing in a zip
        assert disposition == f'attachment; filename="{stem}{fmt.suffix}.zip"' and media == "application/zip"
        with zipfile.ZipFile(io.BytesIO(response.content)) as archive:
            assert sorted(archive.namelist()) == [f"{stem}.dxf", f"{stem}_profile.dxf"]
            for member in archive.namelist():
                _looks_like("dxf", archive.read(member))
        return
    assert disposition == f'attachment; filename="{stem}{fmt.suffix}"'
    assert media == fmt.media_type
    _looks_like(fmt.name, response.content)


def test_route_summary_is_the_command_lines(client):
    from easement.alignment.checks import check_alignment
    from easement.alignment.report import route_summary
    from easement.alignment.spec import parse_alignment_spec

    response = client.post("/api/export/alignment", json={"spec": ROAD, "format": "json"})
    assert response.status_code == 200, response.text
    spec = parse_alignment_spec(ROAD)
    route = spec.route()
    expected = json.dumps(route_summary(route, check_alignment(route, spec.criteria)), indent=2, allow_nan=False)
    assert response.content.decode("utf-8") == expected + "\n"


def test_a_missing_library_is_unavailable_and_501(monkeypatch):
    monkeypatch.setitem(sys.modules, "ezdxf", None)  # as if ezdxf were not installed
    with TestClient(create_app()) as small:
        entries = small.get("/api/formats").json()
        assert [e["available"] for e in entries if e["name"] == "dxf"] == [False, False]
        assert all(e["available"] for e in entries if e["extra"] is None)
        response = small.post("/api/export/design", json={"spec": CASE_C, "format": "dxf"})
        assert response.status_code == 501
        assert response.json()["message"] == ("dxf export needs ezdxf, which is not installed on this server: "
                                              "pip install 'easement[dxf]'")
