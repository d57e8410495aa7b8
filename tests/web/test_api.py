"""The web API (easement.web.app) through FastAPI's test client: values, files, errors and limits.

Reference values come from outside the web layer: the paper's Table 4
(``data/paper.json`` through :mod:`easement.reference`), the core's
:func:`easement.construct.design` and :class:`~easement.curves.TransitionCurve`,
the command line's ``easement alignment --json`` output, and the files read
back with third-party readers (ezdxf, ifcopenshell) or easement's own.
"""

from __future__ import annotations

import copy
import csv
import importlib.util
import io
import itertools
import json
import math
import re
import tomllib
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import asdict, replace
from fractions import Fraction
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.alignment import spec as alignment_spec
from easement.alignment.checks import check_alignment
from easement.alignment.report import route_summary
from easement.alignment.spec import load_alignment_spec
from easement.cli import main
from easement.construct import design
from easement.io import spec as design_spec
from easement.io.alignment_csv import COLUMNS, PROFILE_COLUMNS
from easement.io.alignment_dxf import PLAN_LAYERS, PROFILE_LAYERS
from easement.io.alignment_landxml import read_alignment_landxml
from easement.io.read import read_spline
from easement.io.spec import parse_spec
from easement.placement import Placement
from easement.reference import example_conditions, load, parse_entry
from easement.report import summarize
from easement.web import app as web_app
from easement.web import service
from easement.web.app import create_app
from easement.limits import LIMITS, Limits
from easement.web.service import ALIGNMENT_EXPORTS, DESIGN_EXPORTS
from ..spec_paths import DELETE, set_at

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ROAD_PATH = EXAMPLES / "road_100kmh.toml"
ROAD = tomllib.loads(ROAD_PATH.read_text("utf-8"))
ROAD_STEM = "Road_at_100_km_h"
PAPER = load()["examples"]
PNG = b"\x89PNG\r\n\x1a\n"
SVG = "{http://www.w3.org/2000/svg}svg"
STATIC = resources.files("easement.web").joinpath("static")


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app()) as c:
        yield c


@pytest.fixture(scope="module")
def patient():
    """A server whose requests may take 600 s, for the figures: matplotlib in a worker takes seconds of wall-clock
    time on a loaded machine (a transition's svg 6.2 s at load 13, a route's 10 s at load 10), near or above the
    default limit of 10 s.  These tests check the files; the limit is test_errors.py's and test_workers.py's."""
    with TestClient(create_app(replace(LIMITS, max_request_seconds=600.0))) as c:
        yield c


def post(client, url, body, status=200):
    response = client.post(url, json=body)
    assert response.status_code == status, response.text
    return response


def ok(client, url, body):
    return post(client, url, body).json()


def error(client, url, body, status=422):
    answer = post(client, url, body, status).json()
    assert set(answer) == {"detail", "message", "field"}
    assert answer["detail"] and answer["detail"][0]["loc"][0] == "body"
    if answer["detail"][0].get("type") == "value_error":  # easement's message, without the file-name prefix
        assert not answer["message"].startswith("spec:")
    return answer


@pytest.fixture(scope="module")
def cases(client):
    response = client.get("/api/cases")
    assert response.status_code == 200
    return response.json()


@pytest.fixture(scope="module")
def case_c(cases):
    return cases["c"]["spec"]


def core_curve(spec):
    """The curve the command line designs from a spec mapping: (parsed spec, curve)."""
    parsed = parse_spec(spec)
    return parsed, parsed.design()


def close(a, b, rtol=1e-12, atol=0.0):
    return np.allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), rtol=rtol, atol=atol)


def download_name(response) -> str:
    match = re.fullmatch(r'attachment; filename="([^"/\\]+)"', response.headers["content-disposition"])
    assert match, response.headers["content-disposition"]
    return match[1]


# =================================================================== design
def test_case_c_bezier_is_table4(client, case_c):
    view = ok(client, "/api/design", {"spec": case_c, "samples": 50})
    assert view["compare_error"] is None and len(view["designs"]) == 1
    d = view["designs"][0]
    printed = PAPER["c"]["bezier"]
    delta = PAPER["c"]["delta"]
    assert (d["form"], d["degree"], d["case"], d["delta"]) == ("bezier", printed["degree"], "c", delta)
    points = np.array(d["control_points"])
    assert len(points) == printed["degree"] + 1
    for y, text in zip(points[:, 1] / delta, printed["ordinates"], strict=True):
        assert parse_entry(text).agrees(y), (text, y)
    assert close(points[:, 0], np.arange(6) * delta / 5)
    # The same as the core designs from the paper's own conditions (Table 3), to 1e-12 of delta.
    curve = design(example_conditions("c"), "bezier")
    assert close(points, curve.control_points, rtol=0, atol=1e-12 * delta)
    assert d["knots"] == [0.0] * 6 + [1.0] * 6
    # The spec as the server understood it: the case's fixed start.y = 0 is filled in.
    assert view["spec"]["start"]["y"] == 0.0 and view["spec"]["case"] == "c" and view["spec"]["form"] == "bezier"


def test_compare_gives_the_table4_bspline_with_its_knots(client, case_c):
    view = ok(client, "/api/design", {"spec": case_c, "samples": 50, "compare": True})
    assert view["compare_error"] is None
    bezier, bspline = view["designs"]
    assert bezier["form"] == "bezier" and bspline["form"] == "bspline"
    printed = PAPER["c"]["bspline"]
    delta = PAPER["c"]["delta"]
    assert bspline["degree"] == printed["degree"] == 3
    assert bspline["paper_knots"] == pytest.approx([float(Fraction(t)) for t in printed["paper_knots"]], abs=1e-15)
    assert bspline["knots"] == pytest.approx([0, 0, 0, 0, 1 / 3, 2 / 3, 1, 1, 1, 1], abs=1e-15)
    assert bspline["breakpoints"] == pytest.approx([0, delta / 3, 2 * delta / 3, delta], rel=1e-15)
    points = np.array(bspline["control_points"])
    for y, text in zip(points[:, 1] / delta, printed["ordinates"], strict=True):
        assert parse_entry(text).agrees(y), (text, y)
    for x, text in zip(points[:, 0] / delta, printed["abscissae"], strict=True):
        assert parse_entry(text).agrees(x), (text, x)
    curve = design(example_conditions("c"), "bspline")
    assert close(points, curve.control_points, rtol=0, atol=1e-12 * delta)
    # A B-spline spec compares with the Bézier at its minimal degree.
    spec = {**case_c, "form": "bspline"}
    view = ok(client, "/api/design", {"spec": spec, "samples": 10, "compare": True})
    assert [d["form"] for d in view["designs"]] == ["bspline", "bezier"]
    assert view["designs"][1]["control_points"] == bezier["control_points"]


def test_compare_reports_an_impossible_other_form(case_c):
    # Below the Bézier's degree 5 the cubic B-spline still designs: the Bézier's error is reported, not raised.
    with TestClient(create_app(Limits(max_degree=4))) as small:
        view = ok(small, "/api/design", {"spec": {**case_c, "form": "bspline"}, "samples": 10, "compare": True})
    assert [d["form"] for d in view["designs"]] == ["bspline"]
    assert view["compare_error"] == "the conditions need degree 5, above this server's limit of 4"


def test_bezier_samples_are_evenly_spaced_and_on_the_curve(client, case_c):
    d = ok(client, "/api/design", {"spec": case_c, "samples": 37})["designs"][0]
    _, curve = core_curve(case_c)
    s = d["samples"]
    assert set(s) == {"x", "y", "station", "curvature", "curvature_rate", "z", "comb"}
    assert all(len(values) == 37 for values in s.values())
    x = np.array(s["x"])
    assert close(x, np.linspace(0.0, curve.delta, 37), rtol=0, atol=1e-12 * curve.delta)
    assert close(s["y"], curve.y(x), atol=1e-9)
    assert close(s["station"], curve.station(x), atol=1e-9)
    assert s["station"][-1] == pytest.approx(curve.length(), rel=1e-14)
    v = d["speed"]
    assert close(s["curvature"], curve.curvature(x), atol=1e-15)
    assert close(s["z"], curve.z(x, v), atol=1e-12)


def test_bspline_samples_hold_both_sides_of_every_knot(client, case_c):
    spec = {**case_c, "form": "bspline"}
    d = ok(client, "/api/design", {"spec": spec, "samples": 50})["designs"][0]
    _, curve = core_curve(spec)
    x = np.array(d["samples"]["x"])
    breaks = curve.breakpoints
    spans = len(breaks) - 1
    assert spans == 3
    assert 50 <= len(x) <= 50 + 2 * spans
    assert np.all(np.diff(x) >= 0) and x[0] == 0.0 and x[-1] == curve.delta
    for a, b in itertools.pairwise(breaks):
        inside = np.unique(x[(x >= a) & (x <= b)])
        assert inside[0] == a and inside[-1] == b
        assert close(np.diff(inside), (b - a) / (len(inside) - 1), rtol=1e-9)
    v = d["speed"]
    z, rate, kappa = (np.array(d["samples"][k]) for k in ("z", "curvature_rate", "curvature"))
    scale = np.max(np.abs(z))
    for knot in breaks[1:-1]:
        (i, j) = np.flatnonzero(x == knot)  # the knot is sampled twice: its left, then its right limit
        assert j == i + 1
        left, right = curve.z(knot, v, side="left"), curve.z(knot, v, side="right")
        assert z[i] == pytest.approx(left, rel=1e-12) and z[j] == pytest.approx(right, rel=1e-12)
        assert abs(left - right) > 0.01 * scale  # z of a cubic spline jumps at its knots
        assert rate[i] == pytest.approx(curve.curvature_rate(knot, side="left"), rel=1e-12)
        assert rate[j] == pytest.approx(curve.curvature_rate(knot, side="right"), rel=1e-12)
        assert kappa[i] == pytest.approx(kappa[j], rel=1e-9)  # curvature is continuous (C2)
    # Away from the knots the values are the plain (right-sided) ones.
    plain = ~np.isin(x, breaks[1:-1])
    assert close(z[plain], curve.z(x[plain], v), atol=1e-12)


def test_design_summary_is_the_reports(client, case_c):
    d = ok(client, "/api/design", {"spec": case_c, "samples": 20})["designs"][0]
    parsed, curve = core_curve(case_c)
    summary = json.loads(json.dumps(summarize(curve, parsed.speed, parsed.comfort_limit)))
    for key, value in summary.items():
        assert d[key] == value, key
    assert d["max_abs_z"] == summary["max_abs_z"]
    marks = d["marks"]
    assert marks["max_abs_z"]["x"] == summary["max_abs_z"]["x"] and marks["max_abs_z"]["z"] == summary["max_abs_z"]["z"]
    assert marks["max_abs_z"]["y"] == pytest.approx(curve.y(summary["max_abs_z"]["x"]), abs=1e-12)
    assert [m["x"] for m in marks["inflections"]] == summary["inflections"]
    assert [m["y"] for m in marks["inflections"]] == pytest.approx(
        [float(curve.y(x)) for x in summary["inflections"]], abs=1e-9)
    assert [m["x"] for m in marks["curvature_extrema"]] == [e["x"] for e in summary["curvature_extrema"]]
    start, end = d["ends"]
    assert (start["x"], end["x"]) == (0.0, curve.delta)
    assert start["angle"] == pytest.approx(math.degrees(math.atan(1 / 3)), rel=1e-12)
    assert end["angle"] == pytest.approx(0.0, abs=1e-12) and end["y"] == pytest.approx(0.0, abs=1e-9)
    assert d["speed_kmh"] == pytest.approx(120.0, rel=1e-15) and d["comfort_limit"] == 0.6


def test_comb_teeth_are_normal_with_length_abs_kappa(client, case_c):
    for form in ("bezier", "bspline"):
        spec = {**case_c, "form": form}
        d = ok(client, "/api/design", {"spec": spec, "samples": 60})["designs"][0]
        _, curve = core_curve(spec)
        x = np.array(d["samples"]["x"])
        teeth = np.array(d["samples"]["comb"])
        kappa = np.array(d["samples"]["curvature"])
        slope = np.asarray(curve.derivative(x, 1))
        tangent = np.stack([np.ones_like(slope), slope], axis=1) / np.hypot(1.0, slope)[:, None]
        normal = np.stack([-tangent[:, 1], tangent[:, 0]], axis=1)  # the left normal
        # The teeth are tip - point: rounded to the spacing of the points' coordinates (up to delta).
        ulps = 4 * np.spacing(curve.delta)
        assert np.max(np.abs(kappa)) > 1e3 * ulps
        assert np.all(np.abs(np.sum(teeth * tangent, axis=1)) <= ulps)
        assert close(np.hypot(teeth[:, 0], teeth[:, 1]), np.abs(kappa), rtol=0, atol=ulps)
        # Teeth stand on the convex side, away from the centre of curvature: tooth = -kappa * normal.
        assert close(teeth, -kappa[:, None] * normal, rtol=0, atol=ulps)


def test_design_with_a_straight_end_reports_infinite_radius(client, cases):
    d = ok(client, "/api/design", {"spec": cases["a"]["spec"], "samples": 5})["designs"][0]
    assert d["conditions"]["start"]["curvature"] == 0.0 and d["conditions"]["start"]["radius"] == "inf"
    assert d["samples"]["curvature"][0] == pytest.approx(0.0, abs=1e-15)


# ================================================================= analysis
def test_analysis_at_abscissae_is_the_curves(client, case_c):
    parsed, curve = core_curve(case_c)
    x = [0.0, 50.0, 186.5, 300.25, curve.delta]
    a = ok(client, "/api/analysis", {"spec": case_c, "x": x})
    assert a["x"] == x
    assert close(a["station"], curve.station(x), atol=1e-9)
    assert close(a["y"], curve.y(x), atol=1e-9)
    assert close(a["slope"], curve.derivative(x, 1), atol=1e-13)
    assert close(a["angle"], curve.angle(x), atol=1e-11)
    assert close(a["curvature"], curve.curvature(x), atol=1e-16)
    assert close(a["radius"], curve.radius(x), rtol=1e-12)
    assert close(a["curvature_rate"], curve.curvature_rate(x), atol=1e-18)
    assert close(a["z"], curve.z(x, parsed.speed), atol=1e-13)
    assert a["angle"][0] == pytest.approx(math.degrees(math.atan(1 / 3)), rel=1e-12)
    assert a["radius"][0] == pytest.approx(-995.0, rel=1e-12) and a["radius"][-1] == pytest.approx(497.5, rel=1e-12)
    assert a["summary"]["max_abs_z"] == ok(client, "/api/design", {"spec": case_c, "samples": 2})["designs"][0][
        "max_abs_z"]


def test_analysis_at_stations_agrees_with_abscissae(client, case_c):
    _, curve = core_curve(case_c)
    length = curve.length()
    stations = [0.0, 100.0, 333.3, length]
    a = ok(client, "/api/analysis", {"spec": case_c, "stations": stations})
    assert a["station"] == stations
    assert close(a["x"], curve.x_at_station(stations), rtol=0, atol=1e-9)
    assert close(curve.station(a["x"]), stations, rtol=0, atol=1e-8)
    b = ok(client, "/api/analysis", {"spec": case_c, "x": a["x"]})
    assert close(b["station"], stations, rtol=0, atol=1e-8)
    for key in ("y", "slope", "angle", "curvature", "curvature_rate", "z"):
        assert close(b[key], a[key], rtol=1e-12, atol=1e-15), key


def test_analysis_radius_of_a_straight_point_is_inf(client, cases):
    a = ok(client, "/api/analysis", {"spec": cases["a"]["spec"], "x": [0.0, 50.0]})
    assert a["radius"][0] == "inf" and isinstance(a["radius"][1], float)


@pytest.mark.parametrize("body, field, words", [
    ({"x": [-1.0]}, "x", ["x = -1 m", "[0, 559] m"]),
    ({"x": [100.0, 559.5]}, "x", ["x = 559.5 m", "[0, 559] m"]),
    ({"stations": [-0.5]}, "stations", ["stations = -0.5 m", "[0, 565.39"]),
    ({"stations": [1000.0]}, "stations", ["stations = 1000 m"]),
    ({"x": [1.0], "stations": [1.0]}, "x", ["exactly one of x", "stations"]),
    ({}, "x", ["exactly one of x", "stations"]),
    ({"x": []}, "x", ["x has 0 points; give 1 to 10000"]),
])
def test_analysis_bad_points(client, case_c, body, field, words):
    answer = error(client, "/api/analysis", {"spec": case_c, **body})
    assert answer["field"] == field
    assert answer["detail"][0]["loc"] == ["body", field]
    for word in words:
        assert word in answer["message"], answer["message"]


def test_analysis_point_limit():
    with TestClient(create_app(Limits(max_points=3))) as small:
        spec = service.case_specs()["c"]["spec"]
        assert len(ok(small, "/api/analysis", {"spec": spec, "x": [0, 1, 2]})["x"]) == 3
        for field in ("x", "stations"):
            answer = error(small, "/api/analysis", {"spec": spec, field: [0, 1, 2, 3]})
            assert answer["field"] == field and answer["message"] == f"{field} has 4 points; give 1 to 3"


def test_analysis_wrong_types(client, case_c):
    answer = error(client, "/api/analysis", {"spec": case_c, "x": ["a"]})
    assert answer["field"] == "x[0]" and answer["detail"][0]["loc"] == ["body", "x", 0]  # a spec path's spelling
    assert answer["message"].startswith("x[0]: ")
    answer = error(client, "/api/analysis", {"spec": case_c, "x": 5})
    assert answer["field"] == "x"


# ================================================================ alignment
def test_alignment_is_the_command_lines_summary_plus_a_drawing(client, capsys):
    assert main(["alignment", str(ROAD_PATH), "--json", "--interval", "100"]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    cli = json.loads(out)
    view = ok(client, "/api/alignment", {"spec": ROAD, "samples": 8, "interval": 100})
    drawing = view.pop("drawing")
    assert view == cli
    assert view["setting_out"] and view["checks"]["passed"] is True
    # The drawing: one entry per element, contiguous in station, on the route.
    route = load_alignment_spec(ROAD_PATH).route()
    elements = drawing["elements"]
    assert [e["index"] for e in elements] == [e["index"] for e in view["elements"]]
    for e, summary in zip(elements, view["elements"], strict=True):
        general = summary["pi"] == 1 and summary["kind"] == "transition"
        assert e["kind"] == ("general transition" if general else summary["kind"])
        assert e["pi"] == summary["pi"]
        assert e["stations"][0] == pytest.approx(summary["start_station"], abs=1e-9)
        assert e["stations"][-1] == pytest.approx(summary["end_station"], abs=1e-9)
        assert np.all(np.diff(e["stations"]) > 0)
        assert len(e["points"]) == len(e["stations"]) == len(e["curvature"]) == len(e["z"])
        assert close(e["points"], route.horizontal.point(np.array(e["stations"])), rtol=0, atol=1e-6)
        if e["kind"] == "line":
            assert e["curvature"] == [0.0] * len(e["curvature"]) and e["z"] == [0.0] * len(e["z"])
        if e["kind"] == "arc":
            assert close(e["curvature"], 1.0 / summary["radius"], rtol=1e-12)
            assert close(e["z"], 0.0, atol=1e-12)
    for before, after in itertools.pairwise(elements):
        assert after["stations"][0] == pytest.approx(before["stations"][-1], abs=1e-9)
    assert elements[0]["stations"][0] == view["start_station"] == 1000.0
    assert elements[-1]["stations"][-1] == pytest.approx(view["end_station"], abs=1e-9)
    # PI 0 turns right (negative curvature) at R = 650 m, PI 2 at R = 750 m.
    arcs = [e for e in elements if e["kind"] == "arc"]
    assert [round(1.0 / e["curvature"][0], 9) for e in arcs] == [-650.0, -750.0]
    assert drawing["pis"] == [[431000.0, 4581000.0]] + [[p["easting"], p["northing"]] for p in ROAD["pi"]] + [
        [435200.0, 4581500.0]]
    profile = drawing["profile"]
    assert len(profile["stations"]) == len(profile["elevations"]) == 400
    assert profile["stations"][0] == 1000.0 and profile["elevations"][0] == pytest.approx(100.0, abs=1e-9)
    assert close(profile["elevations"], route.elevation(np.array(profile["stations"])), atol=1e-9)


def test_alignment_samples_per_transition_span(client):
    few = ok(client, "/api/alignment", {"spec": ROAD, "samples": 2})["drawing"]["elements"]
    many = ok(client, "/api/alignment", {"spec": ROAD, "samples": 40})["drawing"]["elements"]
    for a, b in zip(few, many):
        if a["kind"] == "line":
            assert len(a["stations"]) == len(b["stations"]) == 2
        if "transition" in a["kind"]:
            assert len(b["stations"]) > len(a["stations"])
    assert "setting_out" not in ok(client, "/api/alignment", {"spec": ROAD, "samples": 2})


@pytest.mark.parametrize("body, field, loc", [
    ({"interval": 0.01}, "interval", ["body", "interval"]),  # 435,620 rows > 200,000
    ({"interval": 0}, "interval", ["body", "interval"]),
    ({"interval": -5}, "interval", ["body", "interval"]),
    ({"samples": 1}, "samples", ["body", "samples"]),
    ({"samples": 201}, "samples", ["body", "samples"]),
])
def test_alignment_bad_request_values(client, body, field, loc):
    answer = error(client, "/api/alignment", {"spec": ROAD, **body})
    assert answer["field"] == field and answer["detail"][0]["loc"] == loc
    assert answer["message"].startswith(f"{field} = ")


def test_alignment_interval_limit_suggests_an_interval_that_works():
    with TestClient(create_app(Limits(max_rows=10))) as small:
        answer = error(small, "/api/alignment", {"spec": ROAD, "samples": 2, "interval": 100})
        assert answer["field"] == "interval"
        assert "gives 44 rows on 4356.2 m, above this server's limit of 10" in answer["message"]
        suggested = float(re.search(r"give interval >= ([\d.]+) m$", answer["message"])[1])
        assert suggested == pytest.approx(4356.198 / 10, abs=1e-3)
        assert ok(small, "/api/alignment", {"spec": ROAD, "samples": 2, "interval": suggested})["setting_out"]


def test_alignment_pi_and_vpi_limits():
    with TestClient(create_app(Limits(max_pis=1))) as small:
        answer = error(small, "/api/alignment", {"spec": ROAD})
        assert answer["field"] == "pi" and answer["detail"][0]["loc"] == ["body", "spec", "pi"]
        assert answer["message"] == "pi has 3 PIs, above this server's limit of 1"
        one = {**ROAD, "pi": ROAD["pi"][:1]}
        assert len(ok(small, "/api/alignment", {"spec": one, "samples": 2})["elements"]) == 5
        answer = error(small, "/api/export/alignment", {"spec": ROAD, "format": "csv"})
        assert answer["field"] == "pi"
    with TestClient(create_app(Limits(max_vpis=3))) as small:
        answer = error(small, "/api/alignment", {"spec": ROAD})
        assert answer["field"] == "profile.vpi"
        assert answer["message"] == "profile.vpi has 4 VPIs, above this server's limit of 3"


# =================================================================== limits
def test_design_limits():
    spec = service.case_specs()["c"]["spec"]
    with TestClient(create_app(Limits(max_degree=5, max_interior_knots=1, max_samples=10))) as small:
        assert len(ok(small, "/api/design", {"spec": spec, "samples": 10})["designs"][0]["samples"]["x"]) == 10
        answer = error(small, "/api/design", {"spec": spec, "samples": 11})
        assert answer["field"] == "samples" and answer["detail"][0]["loc"] == ["body", "samples"]
        assert answer["message"] == "samples = 11 must be a whole number from 2 to 10"
        answer = error(small, "/api/design", {"spec": {**spec, "degree": 6}, "samples": 5})
        assert answer["field"] == "degree" and "above this server's limit; give a degree <= 5" in answer["message"]
        bspline = {**spec, "form": "bspline", "interior_knots": [0.25, 0.5]}
        answer = error(small, "/api/design", {"spec": bspline, "samples": 5})
        assert answer["field"] == "interior_knots"
        assert answer["message"] == "interior_knots has 2 knots, above this server's limit of 1"
    with TestClient(create_app(Limits(max_degree=4))) as small:
        answer = error(small, "/api/design", {"spec": spec})  # case c needs degree 5
        assert answer["message"] == "the conditions need degree 5, above this server's limit of 4"
        assert answer["field"] is None
        assert error(small, "/api/export/design", {"spec": spec, "format": "json"})["field"] is None


def test_limits_endpoint(client):  # and the page's "defaults" beside them: tests/web/test_limits.py
    answer = client.get("/api/limits").json()
    assert set(answer.pop("defaults")) == {"speed_kmh", "comfort_limit", "max_angle_deg"}
    assert answer == asdict(LIMITS)
    custom = Limits(max_body_bytes=1000, max_degree=7, max_pis=2)
    with TestClient(create_app(custom)) as small:
        answer = small.get("/api/limits").json()
        del answer["defaults"]
        assert answer == asdict(custom)


def _raw(client, url, content, **headers):
    return client.post(url, content=content, headers={"content-type": "application/json", **headers})


@pytest.mark.parametrize("url", ["/api/design", "/api/alignment", "/api/spec/parse"])
def test_body_limit_with_content_length(url):
    limit = 2000
    body = {"/api/design": {"spec": {"delta": 100, "start": {"y": 0, "angle": 0}, "end": {"y": 1}}, "samples": 3},
            "/api/alignment": {"spec": {k: v for k, v in ROAD.items() if k not in ("pi", "profile")}},
            "/api/spec/parse": {"text": "delta = 100"}}[url]
    data = json.dumps(body).encode()
    assert len(data) < limit
    with TestClient(create_app(Limits(max_body_bytes=limit))) as small:
        assert _raw(small, url, data + b" " * (limit - len(data))).status_code == 200
        response = _raw(small, url, data + b" " * (limit + 1 - len(data)))
        assert response.status_code == 413
        answer = response.json()
        assert answer["message"] == f"the request body is larger than this server's limit of {limit} bytes"
        assert answer["field"] is None and answer["detail"][0]["loc"] == ["body"]


def test_body_limit_when_streamed():
    limit = 2000
    data = json.dumps({"spec": {"delta": 100, "start": {"y": 0, "angle": 0}, "end": {"y": 1}}, "samples": 3}).encode()

    def chunks(total):
        yield data
        left = total - len(data)
        while left > 0:
            yield b" " * min(300, left)
            left -= 300

    with TestClient(create_app(Limits(max_body_bytes=limit))) as small:
        response = _raw(small, "/api/design", chunks(limit))
        assert "content-length" not in response.request.headers  # sent chunked
        assert response.status_code == 200
        response = _raw(small, "/api/design", chunks(limit + 1))
        assert response.status_code == 413, response.text
        assert response.json()["message"] == f"the request body is larger than this server's limit of {limit} bytes"
        # The server is still answering after a refused stream.
        assert _raw(small, "/api/design", data).status_code == 200


# ================================================================== exports
def export_design(client, spec, fmt, tmp_path, name="case c", options=None):
    body = {"spec": spec, "format": fmt, "name": name}
    if options is not None:
        body["options"] = options
    response = post(client, "/api/export/design", body)
    filename = download_name(response)
    assert filename == f"{service.file_stem(name, 'transition')}{DESIGN_EXPORTS[fmt][0]}"
    assert response.headers["content-type"].split(";")[0] == DESIGN_EXPORTS[fmt][1]
    path = tmp_path / filename
    path.write_bytes(response.content)
    return path


PLACE = {"easting": 431250.0, "northing": 4581000.0, "bearing": 63.5}


def test_export_design_dxf(client, case_c, tmp_path):
    ezdxf = pytest.importorskip("ezdxf")
    for place in (None, PLACE):
        spec = case_c if place is None else {**case_c, "place": place}
        path = export_design(client, spec, "dxf", tmp_path)
        assert path.name == "case_c.dxf"
        _, curve = core_curve(spec)
        (spline,) = ezdxf.readfile(path).modelspace().query("SPLINE")
        assert spline.dxf.degree == curve.degree == 5
        expected = Placement(**(place or {})).to_map(curve.control_points)
        points = np.array(spline.control_points)
        assert close(points[:, :2], expected, rtol=0, atol=1e-9) and np.all(points[:, 2] == 0)
        assert close(spline.knots, curve.delta * curve.knots, rtol=0, atol=1e-12 * curve.delta)


@pytest.mark.parametrize("fmt", ["step", "iges", "landxml", "json"])
def test_export_design_read_back(client, case_c, tmp_path, fmt):
    spec = {**case_c, "form": "bspline", "place": PLACE}
    path = export_design(client, spec, fmt, tmp_path, name="my curve")
    assert path.stem == "my_curve"
    _, curve = core_curve(spec)
    data = read_spline(path)
    assert data.degree == curve.degree == 3
    assert close(data.control_points[:, :2], Placement(**PLACE).to_map(curve.control_points), rtol=0, atol=1e-8)
    knots = np.asarray(data.knots) / (data.knots[-1] - data.knots[0])
    assert close(knots, curve.knots, rtol=0, atol=1e-12)
    assert data.weights is None or np.all(np.asarray(data.weights) == 1.0)


def test_export_design_ifc(client, case_c, tmp_path):
    ifcopenshell = pytest.importorskip("ifcopenshell")
    path = export_design(client, case_c, "ifc", tmp_path)
    model = ifcopenshell.open(str(path))
    (alignment,) = model.by_type("IfcAlignment")
    assert alignment.Name == "case_c"
    _, curve = core_curve(case_c)
    *segments, last = [s.DesignParameters for s in model.by_type("IfcAlignmentSegment")]
    assert (last.SegmentLength, last.PredefinedType) == (0.0, "LINE")  # IFC 4.3's closing zero-length segment
    # The quintic's one span is 565 m long, above the 200 m default longest segment: three equal pieces.
    assert [s.PredefinedType for s in segments] == ["CUBIC"] * 3
    assert [s.SegmentLength for s in segments] == pytest.approx([curve.length() / 3] * 3, rel=1e-9)
    first = model.by_type("IfcCompositeCurve")[0].Segments[0].ParentCurve
    assert first.CoefficientsY == pytest.approx(list(curve.power_coefficients()[0]), rel=1e-12, abs=1e-15)
    assert segments[0].StartDirection == pytest.approx(math.atan(1 / 3), rel=1e-12)
    assert segments[0].StartRadiusOfCurvature == pytest.approx(-995.0, rel=1e-9)
    assert segments[-1].EndRadiusOfCurvature == pytest.approx(497.5, rel=1e-9)


def test_export_design_csv(client, case_c, tmp_path):
    path = export_design(client, case_c, "csv", tmp_path, options={"interval": 50})
    _, curve = core_curve(case_c)
    rows = list(csv.DictReader(io.StringIO(path.read_text("utf-8"), newline="")))
    assert rows[0]["label"] == "POB" and float(rows[0]["station_m"]) == 0.0
    assert rows[-1]["label"] == "POE"
    assert float(rows[-1]["station_m"]) == pytest.approx(curve.length(), abs=1e-6)
    regular = [float(r["station_m"]) for r in rows if r["label"] == ""]
    assert regular == pytest.approx([50.0 * k for k in range(1, int(curve.length() // 50) + 1)], abs=1e-6)
    x = np.array([float(r["x_m"]) for r in rows])
    assert close([float(r["y_m"]) for r in rows], curve.y(x), rtol=0, atol=2e-6)
    # x_m has 6 decimals: z at the rounded abscissa differs by up to |dz/dx| * 5e-7 m (dz/dx < 1e-2 here).
    assert close([float(r["z_m_per_s3"]) for r in rows], curve.z(x, 120 / 3.6), rtol=1e-6, atol=1e-8)


def test_export_design_csv_interval_limit():
    spec = service.case_specs()["c"]["spec"]
    with TestClient(create_app(Limits(max_rows=10))) as small:
        answer = error(small, "/api/export/design", {"spec": spec, "format": "csv", "options": {"interval": 10}})
        assert answer["field"] == "options.interval"
        assert answer["detail"][0]["loc"] == ["body", "options", "interval"]
        # One rule for a transition's table and a route's (web.limits.rows_interval): the rows, the length, the bound.
        assert answer["message"] == ("options.interval = 10 m gives 57 rows on 565.4 m, above this server's limit "
                                     "of 10; give interval >= 56.540 m")
        for interval in ("x", 0, True):
            answer = error(small, "/api/export/design", {"spec": spec, "format": "csv",
                                                         "options": {"interval": interval}})
            assert answer["field"] == "options.interval"


@pytest.mark.parametrize("fmt", ["svg", "png"])
def test_export_design_figures(patient, case_c, tmp_path, fmt):
    pytest.importorskip("matplotlib")
    path = export_design(patient, case_c, fmt, tmp_path)
    if fmt == "svg":
        assert ET.parse(path).getroot().tag == SVG
    else:
        data = path.read_bytes()
        assert data[:8] == PNG and data[12:16] == b"IHDR"


def test_export_design_json_holds_the_spec(client, case_c, tmp_path):
    from easement.io.design_json import load_design_json

    path = export_design(client, case_c, "json", tmp_path)
    placed, spec = load_design_json(path)
    _, curve = core_curve(case_c)
    assert close(placed.curve.control_points, curve.control_points, rtol=0, atol=1e-12)
    assert spec is not None and spec.conditions.case == "c"


def test_export_design_bad_requests(client, case_c):
    answer = error(client, "/api/export/design", {"spec": case_c, "format": "dwg"})
    assert answer["field"] == "format" and answer["detail"][0]["loc"] == ["body", "format"]
    assert "'dxf'" in answer["message"] and "'png'" in answer["message"]
    answer = error(client, "/api/export/design", {"spec": case_c, "format": "csv", "options": {"bogus": 1}})
    assert "'bogus'" in answer["message"] and "valid options: interval" in answer["message"]
    answer = error(client, "/api/export/design", {"spec": {**case_c, "delta": -1}, "format": "dxf"})
    assert answer["field"] == "delta"


def export_route(client, spec, fmt, tmp_path, options=None):
    body = {"spec": spec, "format": fmt}
    if options is not None:
        body["options"] = options
    response = post(client, "/api/export/alignment", body)
    filename = download_name(response)
    path = tmp_path / filename
    path.write_bytes(response.content)
    return response, path


@pytest.fixture(scope="module")
def road():
    spec = load_alignment_spec(ROAD_PATH)
    route = spec.route()
    return route, check_alignment(route, spec.criteria)


def test_export_alignment_dxf_with_profile_is_a_zip(client, tmp_path, road):
    ezdxf = pytest.importorskip("ezdxf")
    route, _ = road
    response, path = export_route(client, ROAD, "dxf", tmp_path)
    assert path.name == f"{ROAD_STEM}.dxf.zip" and response.headers["content-type"] == "application/zip"
    with zipfile.ZipFile(path) as archive:
        assert sorted(archive.namelist()) == [f"{ROAD_STEM}.dxf", f"{ROAD_STEM}_profile.dxf"]
        archive.extractall(tmp_path / "out")
    plan = ezdxf.readfile(tmp_path / "out" / f"{ROAD_STEM}.dxf").modelspace()
    profile = ezdxf.readfile(tmp_path / "out" / f"{ROAD_STEM}_profile.dxf").modelspace()
    assert {e.dxf.layer for e in plan} <= set(PLAN_LAYERS)
    assert {e.dxf.layer for e in profile} <= set(PROFILE_LAYERS)
    kinds = [e.kind for e in route.horizontal.elements]
    assert len(plan.query("LINE[layer=='ALIGNMENT_LINE']")) == kinds.count("line")
    assert len(plan.query("ARC[layer=='ALIGNMENT_ARC']")) == kinds.count("arc")
    assert len(plan.query("*[layer=='ALIGNMENT_TRANSITION']")) == kinds.count("transition")
    line = plan.query("LINE[layer=='ALIGNMENT_LINE']")[0]  # the first element, from the start point
    assert (line.dxf.start.x, line.dxf.start.y) == pytest.approx((431000.0, 4581000.0), abs=1e-6)
    assert len(profile.query("*[layer=='PROFILE_PARABOLA']")) == 1
    assert len(profile.query("*[layer=='PROFILE_POLYNOMIAL']")) >= 1
    # Without a profile: the plan alone.
    plain = {k: v for k, v in ROAD.items() if k != "profile"}
    response, path = export_route(client, plain, "dxf", tmp_path)
    assert path.name == f"{ROAD_STEM}.dxf" and response.headers["content-type"] == "image/vnd.dxf"
    assert len(ezdxf.readfile(path).modelspace().query("ARC")) == kinds.count("arc")


def test_export_alignment_ifc(client, tmp_path, road):
    ifcopenshell = pytest.importorskip("ifcopenshell")
    route, _ = road
    _, path = export_route(client, ROAD, "ifc", tmp_path)
    assert path.name == f"{ROAD_STEM}.ifc"
    model = ifcopenshell.open(str(path))
    (alignment,) = model.by_type("IfcAlignment")
    assert alignment.Name == "Road at 100 km/h"
    lengths = [s.SegmentLength for s in model.by_type("IfcAlignmentHorizontalSegment")]
    assert sum(lengths) == pytest.approx(route.length, rel=1e-12)
    assert len(model.by_type("IfcGradientCurve")) == 1  # the profile


def test_export_alignment_landxml(client, tmp_path, road):
    route, _ = road
    _, path = export_route(client, ROAD, "landxml", tmp_path)
    back = read_alignment_landxml(path)
    assert back.name == "Road at 100 km/h" and back.start_station == 1000.0
    assert back.horizontal.end_station == pytest.approx(route.end_station, abs=1e-9)
    stations = np.linspace(route.start_station, route.end_station, 50)
    assert close(back.horizontal.point(stations), route.horizontal.point(stations), rtol=0, atol=1e-6)
    assert close(back.profile.elevation(stations), route.elevation(stations), rtol=0, atol=1e-9)


def test_export_alignment_csv(client, tmp_path, road):
    route, _ = road
    _, path = export_route(client, ROAD, "csv", tmp_path, options={"interval": 100})
    reader = csv.DictReader(io.StringIO(path.read_text("utf-8"), newline=""))
    rows = list(reader)
    assert tuple(reader.fieldnames) == COLUMNS + PROFILE_COLUMNS
    assert "POB" in rows[0]["label"].split("/") and float(rows[0]["station_m"]) == 1000.0
    assert "POE" in rows[-1]["label"].split("/")
    assert float(rows[-1]["station_m"]) == pytest.approx(route.end_station, abs=1e-6)
    regular = [float(r["station_m"]) for r in rows if r["label"] == ""]
    assert regular and all(abs(s / 100 - round(s / 100)) < 1e-9 for s in regular)
    st_ = np.clip([float(r["station_m"]) for r in rows], route.start_station, route.end_station)  # 6 decimals
    assert close([float(r["elevation_m"]) for r in rows], route.elevation(st_), rtol=0, atol=1e-6)
    with TestClient(create_app(Limits(max_rows=10))) as small:
        answer = error(small, "/api/export/alignment", {"spec": ROAD, "format": "csv", "options": {"interval": 1}})
        assert answer["field"] == "options.interval"
        assert answer["detail"][0]["loc"] == ["body", "options", "interval"]


def test_export_alignment_json_is_the_summary(client, tmp_path, road):
    route, checks = road
    response, path = export_route(client, ROAD, "json", tmp_path)
    assert path.name == f"{ROAD_STEM}.json" and response.headers["content-type"] == "application/json"
    assert json.loads(path.read_text("utf-8")) == json.loads(json.dumps(route_summary(route, checks)))


@pytest.mark.slow  # matplotlib in the server's workers: about 8 s each
@pytest.mark.parametrize("fmt", ["svg", "png"])
def test_export_alignment_figures(patient, tmp_path, fmt):
    pytest.importorskip("matplotlib")
    _, path = export_route(patient, ROAD, fmt, tmp_path)
    assert path.name == f"{ROAD_STEM}.{fmt}"
    if fmt == "svg":
        assert ET.parse(path).getroot().tag == SVG
    else:
        assert path.read_bytes()[:8] == PNG


def test_export_formats_are_the_documented_ones(client):
    schema = client.get("/openapi.json").json()["components"]["schemas"]
    assert schema["DesignExportRequest"]["properties"]["format"]["enum"] == list(DESIGN_EXPORTS)
    assert schema["AlignmentExportRequest"]["properties"]["format"]["enum"] == list(ALIGNMENT_EXPORTS)
    answer = error(client, "/api/export/alignment", {"spec": ROAD, "format": "step"})
    assert answer["field"] == "format"


@pytest.mark.parametrize("fmt, module", [("dxf", "ezdxf"), ("ifc", "ifcopenshell"), ("svg", "matplotlib"),
                                         ("png", "matplotlib")])
def test_export_without_its_library_is_501(client, case_c, monkeypatch, fmt, module):
    real = importlib.util.find_spec

    def find_spec(name, *args, **kwargs):
        return None if name == module else real(name, *args, **kwargs)

    monkeypatch.setattr(importlib.util, "find_spec", find_spec)
    for url, spec in (("/api/export/design", case_c), ("/api/export/alignment", ROAD)):
        answer = error(client, url, {"spec": spec, "format": fmt}, status=501)
        assert answer["field"] == "format" and answer["detail"][0]["loc"] == ["body", "format"]
        assert answer["message"].startswith(f"{fmt} export needs {module}, which is not installed on this server")
        assert "pip install 'easement[" in answer["message"]
    # The other formats still work.
    assert post(client, "/api/export/design", {"spec": case_c, "format": "step"}).content.startswith(b"ISO-10303-21;")


# ===================================================================== spec
@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.name)
def test_spec_parse_and_text_round_trip(client, path):
    text = path.read_text("utf-8")
    parsed = ok(client, "/api/spec/parse", {"text": text})
    assert parsed["spec"] == tomllib.loads(text)
    assert parsed["kind"] == ("alignment" if "pi" in parsed["spec"] or "e_max" in parsed["spec"] else "design")
    for syntax, media, read in (("toml", "application/toml", tomllib.loads), ("json", "application/json", json.loads)):
        response = post(client, "/api/spec/text", {"spec": parsed["spec"], "syntax": syntax, "name": path.stem})
        assert download_name(response) == f"{path.stem}.{syntax}"
        assert response.headers["content-type"].split(";")[0] == media
        assert read(response.text) == parsed["spec"]
        again = ok(client, "/api/spec/parse", {"text": response.text, "syntax": syntax})
        assert again == parsed


def test_spec_kinds(client):
    assert ok(client, "/api/spec/parse", {"text": (EXAMPLES / "road_100kmh.toml").read_text()})["kind"] == "alignment"
    assert ok(client, "/api/spec/parse", {"text": (EXAMPLES / "case_c.toml").read_text()})["kind"] == "design"
    assert ok(client, "/api/spec/parse", {"text": "e_max = 0.07"})["kind"] == "alignment"
    assert ok(client, "/api/spec/parse", {"text": '{"delta": 5}', "syntax": "json"})["kind"] == "design"


def test_spec_parse_errors(client):
    answer = error(client, "/api/spec/parse", {"text": "delta = 559\n[start\ny = 0\n"})
    assert answer["message"].startswith("invalid TOML: ") and "(at line 2, column 7)" in answer["message"]
    assert "easement-web" not in answer["message"] and "/tmp" not in answer["message"]
    answer = error(client, "/api/spec/parse", {"text": '{\n  "delta": 559,\n}', "syntax": "json"})
    assert answer["message"].startswith("invalid JSON: ") and "(at line 3, column 1)" in answer["message"]
    answer = error(client, "/api/spec/parse", {"text": "[1]", "syntax": "json"})
    assert "table of keys" in answer["message"]
    answer = error(client, "/api/spec/parse", {"text": "a = 1", "syntax": "yaml"})
    assert answer["field"] == "syntax"


def test_spec_text_names_and_errors(client):
    response = post(client, "/api/spec/text", {"spec": {"delta": 5.0, "case": None}})
    assert download_name(response) == "spec.toml" and tomllib.loads(response.text) == {"delta": 5.0}
    response = post(client, "/api/spec/text", {"spec": {"delta": 5.0}, "syntax": "json", "name": "../x y"})
    assert download_name(response) == "x_y.json"
    response = _raw(client, "/api/spec/text", b'{"spec": {"delta": NaN}, "syntax": "json"}')
    assert response.status_code == 422 and "not finite" in response.json()["message"]


# ============================================================ cases, pages
def test_cases_design_at_their_degrees(client, cases):
    assert sorted(cases) == list("abcde")
    degrees = {"a": 4, "d": 6, **{c: PAPER[c]["bezier"]["degree"] for c in ("b", "c", "e")}}
    for case, entry in cases.items():
        spec = entry["spec"]
        assert spec["case"] == case and spec["form"] == "bezier"
        d = ok(client, "/api/design", {"spec": spec, "samples": 5})["designs"][0]
        assert (d["case"], d["form"], d["degree"]) == (case, "bezier", degrees[case]), case
        if case in PAPER:
            assert entry["title"] == PAPER[case]["title"]
            assert d["delta"] == PAPER[case]["delta"]
        else:
            assert entry["title"].startswith(f"Case {case}: ")
            # Kobryn's C = 1/2: tan(theta0) = C delta / R with delta = 100 m, R = 500 m.
            assert math.tan(math.radians(spec["start"]["angle"])) == pytest.approx(0.5 * 100 / 500, rel=1e-14)
            assert d["conditions"]["end"]["radius"] == pytest.approx(500.0, rel=1e-14)


def test_example_alignment_is_the_example_file(client):
    response = client.get("/api/examples/alignment")
    assert response.status_code == 200 and response.json() == ROAD


def test_page_and_static_files(client):
    response = client.get("/")
    assert response.status_code == 200 and response.headers["content-type"].startswith("text/html")
    assert response.content == STATIC.joinpath("index.html").read_bytes()
    files = [f for f in STATIC.iterdir() if f.is_file()]
    assert {f.name for f in files} >= {"index.html"}
    for f in files:
        response = client.get(f"/static/{f.name}")
        assert response.status_code == 200 and response.content == f.read_bytes(), f.name
    assert client.get("/static/no-such-file.js").status_code == 404
    assert client.get("/static/../app.py").status_code == 404


def test_docs_and_openapi_list_every_endpoint(client):
    documented = re.findall(r"``(GET|POST) (/\S+)``", web_app.__doc__)
    assert len(documented) == 15  # GET /api/formats, /api/families, POST /api/alignment/file, /api/compare(/alignment)
    paths = client.get("/openapi.json").json()["paths"]
    for method, path in documented:
        assert method.lower() in paths.get(path, {}), (method, path)
    assert {p for p in paths} == {p for _, p in documented}
    docs = client.get("/docs")
    assert docs.status_code == 200 and "swagger-ui" in docs.text and "/openapi.json" in docs.text
    for method, path in documented:
        if method == "GET":
            assert client.get(path).status_code == 200, path


@pytest.mark.parametrize("page", ["/docs", "/redoc"])
def test_the_api_docs_load_nothing_from_a_cdn(client, page):
    html = client.get(page).text
    assets = re.findall(r"""(?:src|href)=["']([^"']+)["']""", html)
    assert assets and all(a.startswith("/") for a in assets), assets  # every script, style and icon is ours
    assert "cdn." not in html and "https://" not in html
    for asset in assets:
        answer = client.get(asset)
        assert answer.status_code == 200 and len(answer.content) > 1000, asset


# =================================================================== errors
DESIGN_ERRORS = [
    ({"start": {"angle": 95, "radius": -995.0}}, "start.angle", "start.angle = 95 degrees is not a tangent angle"),
    ({"delta": -1}, "delta", "delta = -1 m must be > 0"),
    ({"degree": 3}, "degree", "degree = 3: a Bézier curve of degree 3 has 4 ordinates"),
    ({"form": "bspline", "interior_knots": [0.5, 0.2]}, "interior_knots", "interior_knots = [0.5, 0.2] must be"),
    ({"end": {"y": 0, "angle": 0, "radius": "big"}}, "end.radius", 'end.radius = "big" is a string'),
    ({"start": {"raduis": 1}}, "start.raduis", "unknown key 'raduis' in [start]; did you mean 'radius'?"),
]


@pytest.mark.parametrize("change, field, words", DESIGN_ERRORS)
def test_design_errors_name_their_field(client, case_c, change, field, words):
    for url, extra in (("/api/design", {}), ("/api/analysis", {"x": [0.0]}), ("/api/export/design",
                                                                            {"format": "json"})):
        answer = error(client, url, {"spec": {**case_c, **change}, **extra})
        assert answer["field"] == field, answer["message"]
        assert answer["message"].startswith(words), answer["message"]
        assert answer["detail"] == [{"loc": ["body", "spec", *field.split(".")], "msg": answer["message"],
                                     "type": "value_error"}]


# The solver's refusal names no single key: the conditions as a whole do not fix the curve.
RANK_DEFICIENT = {"delta": 100, "form": "bspline", "degree": 2, "interior_knots": [0.3, 0.6, 0.9, 0.95],
                  "start": {"y": 0, "angle": 10, "radius": 100, "smooth": True}, "end": {"y": 1, "angle": 5, "radius": 200}}


def test_an_error_without_a_field(client):
    answer = error(client, "/api/design", {"spec": RANK_DEFICIENT})
    assert answer["field"] is None and answer["detail"][0]["loc"] == ["body", "spec"]
    assert answer["message"].startswith("the 7 conditions do not fix the curve of degree 2 (rank 3 < 4)")


ALIGNMENT_ERRORS = [
    (["pi", 0, "radius"], -5, "pi[0].radius", ["body", "spec", "pi", "0", "radius"], "pi[0].radius = -5 must be"),
    (["pi", 0, "radius"], 1e9, "pi[0].radius", ["body", "spec", "pi", "0", "radius"],
     "pi[0] (E 432000.000 m, N 4581400.000 m)"),
    (["start", "northing"], None, "start.northing", ["body", "spec", "start", "northing"],
     "missing key 'northing' in [start]"),
    (["profile", "vpi", 1, "length"], "x", "profile.vpi[1].length",
     ["body", "spec", "profile", "vpi", "1", "length"], 'profile.vpi[1].length = "x" is a string'),
    (["e_max"], 5, "e_max", ["body", "spec", "e_max"], "e_max = 5 must be a fraction in (-1, 1)"),
]


@pytest.mark.parametrize("path, value, field, loc, words", ALIGNMENT_ERRORS)
def test_alignment_errors_name_their_field(client, path, value, field, loc, words):
    spec = copy.deepcopy(ROAD)
    set_at(spec, path, DELETE if value is None else value)
    for url, extra in (("/api/alignment", {}), ("/api/export/alignment", {"format": "csv"})):
        answer = error(client, url, {"spec": spec, **extra})
        assert answer["field"] == field and answer["detail"][0]["loc"] == loc
        assert answer["message"].startswith(words), answer["message"]


@pytest.mark.parametrize("body, field, words", [
    ({"samples": "many"}, "samples", "samples: Input should be a valid integer"),
    ({"samples": 2.5}, "samples", "samples: Input should be a valid integer"),
    ({"compare": "maybe"}, "compare", "compare: Input should be a valid boolean"),
    ({"sample": 10}, "sample", "sample: Extra inputs are not permitted"),
    ({"spec": [1, 2]}, "spec", "spec: Input should be a valid dictionary"),
    ({"spec": None}, "spec", "spec: Input should be a valid dictionary"),
])
def test_request_validation_errors(client, case_c, body, field, words):
    answer = error(client, "/api/design", {"spec": case_c, **body})
    assert answer["field"] == field and answer["message"].startswith(words)
    assert ".".join(map(str, answer["detail"][0]["loc"][1:])) == field


def test_request_without_spec_or_not_json(client):
    answer = error(client, "/api/design", {"samples": 3})
    assert answer["field"] == "spec" and answer["message"] == "spec: Field required"
    for content, at in ((b"not json", 0), (b'{"spec": ', 9)):
        response = _raw(client, "/api/design", content)
        assert response.status_code == 422
        answer = response.json()
        assert answer["field"] is None
        assert answer["message"] == f"the request body is not valid JSON: Expecting value (at character {at})"
    answer = _raw(client, "/api/design", b"[1]").json()
    assert answer["field"] is None and answer["message"].startswith("request: ")


@pytest.mark.parametrize("content", [b'{"spec": {}, "samples": NaN}', b'{"spec": {}, "samples": Infinity}',
                                     b'{"spec": NaN}', b'{"spec": {"delta": NaN}}', b'{"spec": {"delta": 1e999}}'])
def test_non_finite_numbers_are_422_not_500(client, content):
    response = _raw(client, "/api/design", content)
    assert response.status_code == 422
    json.loads(response.text, parse_constant=lambda name: pytest.fail(f"{name} in the answer"))


# Numbers far outside any road, that the core does not refuse but fails on in double precision (found by the
# property tests below with unbounded magnitudes: overflow, division by zero).  The web layer refuses every
# number outside [1e-12, 1e9] in magnitude (Limits.min_magnitude/max_magnitude) before the core sees it: each
# is a 422 naming its field.
EXTREME = [
    ("/api/design", ["delta"], 1e300),  # OverflowError: delta**2 in construct._bezier_start
    ("/api/design", ["delta"], 1e-300),  # overflow in TransitionCurve.__post_init__ (RuntimeWarning)
    ("/api/design", ["speed_kmh"], 1e300),  # OverflowError: v**3 in analysis.z
    ("/api/design", ["end", "radius"], 1e-100),  # TypeError: Polynomial - Polynomial in curves.max_abs_z
    ("/api/design", ["delta"], 10**400),  # OverflowError: int too large to convert to float (checks.finite)
    ("/api/design", ["start", "radius"], -10**400),  # the same in conditions.EndCondition.make
    ("/api/alignment", ["g"], 5e-324),  # ZeroDivisionError in alignment.checks.DesignCriteria.min_radius
    ("/api/alignment", ["speed_kmh"], 1e-300),  # ZeroDivisionError in alignment.checks._radius_violations
    ("/api/alignment", ["pi", 1, "min_radius"], 1e-300),  # overflow in TransitionCurve.__post_init__
    ("/api/alignment", ["profile", "vpi", 1, "length"], 5e-324),  # ZeroDivisionError in vertical radius
    ("/api/alignment", ["start", "easting"], 10**400),  # OverflowError in alignment.spec._number
]


@pytest.mark.parametrize("url, path, value", EXTREME, ids=[
    f"{url.rsplit('/', 1)[1]}-{'.'.join(map(str, path))}={value!r:.8}" for url, path, value in EXTREME])
def test_extreme_numbers(url, path, value):
    spec = copy.deepcopy(ROAD if url == "/api/alignment" else service.case_specs()["c"]["spec"])
    table = spec
    for key in path[:-1]:
        table = table[key]
    table[path[-1]] = value
    with TestClient(create_app(), raise_server_exceptions=False) as plain:
        response = plain.post(url, json={"spec": spec, "samples": 3})
    assert response.status_code == 422
    body = response.json()
    want = "".join(f"[{k}]" if isinstance(k, int) else (f".{k}" if i else k) for i, k in enumerate(path))
    assert body["field"] == want
    assert body["message"].startswith(f"{want} = ") and "outside easement's range of numbers" in body["message"]


def test_magnitudes_at_the_limits_are_accepted_and_beyond_refused():
    spec = service.case_specs()["c"]["spec"]  # delta 559, radii -995 and 497.5, zeros, comfort_limit 0.6
    with TestClient(create_app(Limits(max_magnitude=995.0, min_magnitude=0.6))) as edge:
        assert edge.post("/api/design", json={"spec": spec}).status_code == 200
    with TestClient(create_app(Limits(max_magnitude=994.0))) as tight:
        body = tight.post("/api/design", json={"spec": spec}).json()
        assert body["field"] == "start.radius" and body["message"].startswith("start.radius = -995.0 is outside")
    with TestClient(create_app(Limits(min_magnitude=0.7))) as tight:
        body = tight.post("/api/design", json={"spec": spec}).json()
        assert body["field"] == "comfort_limit" and "give 0 or a magnitude from 0.7 to 1e+09" in body["message"]
    knots = {**spec, "form": "bspline", "interior_knots": [0.3, 1e-13]}
    with TestClient(create_app()) as plain:
        body = plain.post("/api/design", json={"spec": knots}).json()
        assert body["field"] == "interior_knots[1]" and body["detail"][0]["loc"] == ["body", "spec", "interior_knots", "1"]
        assert body["message"].startswith("interior_knots[1] = 1e-13 is outside")


# =============================================================== properties
DESIGN_KEYS = list(design_spec.TOP_KEYS) + ["samples", "x"]
ALIGNMENT_KEYS = list(alignment_spec.TOP_KEYS)
TABLE_KEYS = {
    "start": list(design_spec.END_KEYS) + list(alignment_spec.POINT_KEYS),
    "end": list(design_spec.END_KEYS) + list(alignment_spec.POINT_KEYS),
    "place": list(design_spec.PLACE_KEYS),
    "pi": list(alignment_spec.PI_KEYS),
    "entry": list(alignment_spec.TRANSITION_KEYS),
    "exit": list(alignment_spec.TRANSITION_KEYS),
    "profile": list(alignment_spec.PROFILE_KEYS),
    "vpi": list(alignment_spec.VPI_KEYS),
}
ALL_KEYS = sorted({k for keys in TABLE_KEYS.values() for k in keys} | set(DESIGN_KEYS) | set(ALIGNMENT_KEYS))

# Numbers from 1e-12 to 1e12 in magnitude, and 0 (far beyond any road), and now and then any double or a huge
# integer (see test_extreme_numbers above).
MAGNITUDES = st.builds(lambda mantissa, exponent: mantissa * 10.0**exponent,
                       st.floats(-9.99, 9.99, allow_nan=False), st.integers(-12, 11))
# Every magnitude a double holds, and integers beyond them: the web layer's range check refuses what the core
# cannot compute.
EXTREMES = st.one_of(st.floats(allow_nan=False, allow_infinity=False), st.integers(-10**400, 10**400),
                     st.sampled_from([5e-324, -5e-324, 1e-300, 1e300, 1.7976931348623157e308, 10**309]))
NUMBERS = st.one_of(
    st.integers(min_value=-10**12, max_value=10**12), MAGNITUDES, MAGNITUDES, EXTREMES,
    st.sampled_from([0, 0.0, -0.0, 1e-12, -1e-12, 1e12, -1e12, 0.5, 1, 559.0, -995.0, 90, -90.0, 89.999999]),
)
SCALARS = st.one_of(
    st.none(), st.booleans(), NUMBERS, NUMBERS, st.text(max_size=6),
    st.sampled_from(["inf", "-inf", "nan", "bezier", "bspline", "a", "c", "e", "arc", "transition",
                     "transition-arc-transition", "parabola", "polynomial", "1+000", "0+500.5", "delta"]),
)
VALUES = st.recursive(
    SCALARS,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.sampled_from(ALL_KEYS) | st.text(max_size=4),
                                                                 inner, max_size=4),
    max_leaves=10,
)


@st.composite
def mutated(draw, base, paths):
    """``base`` with a few keys (at the given table paths, keys from the spec's key sets) set or removed."""
    spec = copy.deepcopy(draw(st.sampled_from(base)))
    for _ in range(draw(st.integers(1, 4))):
        path = draw(st.sampled_from(paths))
        table = spec
        for step in path:
            nxt = table.get(step) if isinstance(table, dict) else (
                table[step] if isinstance(table, list) and isinstance(step, int) and step < len(table) else None)
            if not isinstance(nxt, (dict, list)):
                break
            table = nxt
        if isinstance(table, list):
            if not table:
                continue
            table = table[draw(st.integers(0, len(table) - 1))]
            if not isinstance(table, dict):
                continue
        name = path[-1] if path and isinstance(path[-1], str) and path[-1] in TABLE_KEYS else "top"
        keys = TABLE_KEYS.get(name, DESIGN_KEYS + ALIGNMENT_KEYS)
        key = draw(st.sampled_from(keys) | st.text(max_size=4))
        value = draw(st.just(DELETE) | VALUES)
        if value is DELETE:
            table.pop(key, None)
        else:
            table[key] = value
    return spec


DESIGN_BASES = [entry["spec"] for entry in service.case_specs().values()] + [
    tomllib.loads(p.read_text("utf-8")) for p in sorted(EXAMPLES.glob("case_*.toml"))]
DESIGN_SPECS = st.one_of(
    mutated(DESIGN_BASES, [(), ("start",), ("end",), ("place",)]),
    st.dictionaries(st.sampled_from(DESIGN_KEYS) | st.text(max_size=4), VALUES, max_size=6),
)
ALIGNMENT_BASES = [ROAD, tomllib.loads((EXAMPLES / "railway.toml").read_text("utf-8"))]
ALIGNMENT_SPECS = st.one_of(
    mutated(ALIGNMENT_BASES, [(), ("start",), ("end",), ("pi",), ("pi", 0, "entry"), ("pi", 0, "exit"),
                              ("profile",), ("profile", "vpi")]),
    st.dictionaries(st.sampled_from(ALIGNMENT_KEYS) | st.text(max_size=4), VALUES, max_size=6),
)
PROPERTY = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                             HealthCheck.function_scoped_fixture])


def _status(client, url, body) -> int:
    response = client.post(url, content=json.dumps(body, allow_nan=False),
                           headers={"content-type": "application/json"})
    if response.status_code == 422:
        answer = response.json()
        assert isinstance(answer["message"], str) and answer["message"]
        assert not answer["message"].startswith("spec:")
    return response.status_code


@pytest.mark.slow  # hypothesis through the server's workers: about 10 s
@PROPERTY
@given(spec=DESIGN_SPECS, samples=st.sampled_from([2, 3, 17]), compare=st.booleans())
def test_random_design_specs_never_500(client, spec, samples, compare):
    assert _status(client, "/api/design", {"spec": spec, "samples": samples, "compare": compare}) in (200, 413, 422)


@pytest.mark.slow  # hypothesis through the server's workers: about 8 s
@PROPERTY
@given(spec=ALIGNMENT_SPECS)
def test_random_alignment_specs_never_500(client, spec):
    assert _status(client, "/api/alignment", {"spec": spec, "samples": 2}) in (200, 413, 422)


def test_a_design_asked_again_is_the_same_answer_from_the_cache(client, case_c):
    body = {"spec": {**case_c, "delta": 558.5}, "samples": 37}
    first = client.post("/api/design", json=body)
    again = client.post("/api/design", json=body)
    assert first.status_code == again.status_code == 200 and first.content == again.content
    assert (first.headers["x-easement-cache"], again.headers["x-easement-cache"]) == ("miss", "hit")
    bad = client.post("/api/design", json={"spec": {**case_c, "delta": -1.0}})
    assert bad.status_code == 422 and client.post("/api/design", json={"spec": {**case_c, "delta": -1.0}}).headers[
        "x-easement-cache"] == "miss"
