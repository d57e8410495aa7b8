"""Every error a user can cause names its field: the same spec path from the parsers, the files and the web API.

Two tables of bad specs — mutations of the paper's case c (a design spec) and
of the example road (a route spec) — each with the spec path its error must
name (``None``: no single key is at fault).  Each is run

* through the parsers (:func:`~easement.io.spec.parse_spec` then the design,
  :func:`~easement.alignment.spec.parse_alignment_spec` then the layout), with
  a file name as the source;
* through the files (:func:`~easement.io.spec.load_spec`,
  :func:`~easement.alignment.spec.load_alignment_spec` of a JSON file);
* through the web API (``POST /api/design``, ``/api/alignment``), whose 422
  body carries the same ``field``, a ``loc`` built from it and the same
  message without the file name.

The paths are asserted, not the wording; the message checks are that it names
the path (or the key) and that the three routes agree.
"""

from __future__ import annotations

import copy
import json
import tomllib
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from easement.alignment.horizontal import PI, ArcSpec, HorizontalAlignment, TransitionArcTransitionSpec, TransitionSpec
from easement.alignment.spec import load_alignment_spec, parse_alignment_spec
from easement.alignment.vertical import ParabolaSpec, PolynomialSpec, VerticalProfile
from easement.errors import EasementError, LayoutError
from easement.io.spec import load_spec, parse_spec
from easement.web import service
from easement.web.app import create_app
from easement.web.workers import field_loc
from ..spec_paths import DELETE, set_at

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ROAD = tomllib.loads((EXAMPLES / "road_100kmh.toml").read_text("utf-8"))
CASE_C = service.case_specs()["c"]["spec"]
def _set(*changes):
    """A mutation of a spec: each change is ``(path, value)``; ``path`` keys and list indices, DELETE removes."""
    def apply(spec):
        for path, value in changes:
            set_at(spec, path, value)
    return apply


# (mutation of case c, the field its error names)
DESIGN_FIELDS = [
    (_set((["start", "angle"], 95)), "start.angle"),
    (_set((["start", "angle"], "steep")), "start.angle"),
    (_set((["start", "curvature"], 0.1)), "start.radius"),  # both radius and curvature
    (_set((["start", "y"], 2e9)), "start.y"),  # beyond easement's range of numbers
    (_set((["end", "radius"], 0)), "end.radius"),
    (_set((["end", "radius"], "big")), "end.radius"),
    (_set((["end", "smooth"], "yes")), "end.smooth"),
    (_set((["end", "curvature_rate"], "x")), "end.curvature_rate"),
    (_set((["start"], "x")), "start"),
    (_set((["start", "raduis"], 5)), "start.raduis"),
    (_set((["delta"], -1)), "delta"),
    (_set((["delta"], DELETE)), "delta"),
    (_set((["degree"], 3)), "degree"),
    (_set((["degree"], "five")), "degree"),
    (_set((["interior_knots"], [0.5])), "interior_knots"),  # a Bézier curve has none
    (_set((["form"], "bspline"), (["interior_knots"], [0.5, 0.2])), "interior_knots"),
    (_set((["form"], "bspline"), (["interior_knots"], [0.3, 1e-13])), "interior_knots[1]"),
    (_set((["form"], "bezeir")), "form"),
    (_set((["case"], "z")), "case"),
    (_set((["speed_kmh"], 0)), "speed_kmh"),
    (_set((["speed"], 30)), "speed"),  # both speed and speed_kmh
    (_set((["comfort_limit"], -1)), "comfort_limit"),
    (_set((["place"], 1)), "place"),
    (_set((["place"], {"bearing": "north"})), "place.bearing"),
    (_set((["place"], {"bear": 1})), "place.bear"),
    (_set((["bogus"], 1)), "bogus"),
    (_set((["pi"], [])), None),  # a route spec, not a design spec: no key of this one is at fault
]

# The solver's refusal: the conditions as a whole do not fix the curve, no single key (field None).
RANK_DEFICIENT = {"delta": 100, "form": "bspline", "degree": 2, "interior_knots": [0.3, 0.6, 0.9, 0.95],
                  "start": {"y": 0, "angle": 10, "radius": 100, "smooth": True}, "end": {"y": 1, "angle": 5, "radius": 200}}

# (mutation of the example road, the field its error names)
ROUTE_FIELDS = [
    (_set((["start"], DELETE)), "start"),
    (_set((["start"], "x")), "start"),
    (_set((["start", "easting"], "x")), "start.easting"),
    (_set((["start", "northing"], DELETE)), "start.northing"),
    (_set((["start", "elevation"], 100.0)), "start.elevation"),
    (_set((["end", "easting"], 1e10)), "end.easting"),
    (_set((["pi", 0, "radius"], -5)), "pi[0].radius"),
    (_set((["pi", 0, "type"], DELETE)), "pi[0].type"),
    (_set((["pi", 0, "type"], "spiral")), "pi[0].type"),
    (_set((["pi", 0, "raduis"], 5)), "pi[0].raduis"),
    (_set((["pi", 0, "min_radius"], 5)), "pi[0].min_radius"),  # a key of another type of PI
    (_set((["pi", 0, "entry", "length"], "long")), "pi[0].entry.length"),
    (_set((["pi", 0, "entry", "length"], DELETE)), "pi[0].entry.length"),
    (_set((["pi", 0, "exit", "case"], "b")), "pi[0].exit.case"),
    (_set((["pi", 2, "entry", "form"], "nurbs")), "pi[2].entry.form"),
    # the layout's refusals name the key to change, or the PI
    (_set((["pi", 0, "radius"], 1e6)), "pi[0].radius"),  # too large for the deflection
    (_set((["pi", 0, "entry", "length"], 1e5)), "pi[0]"),  # the transitions turn more than the deflection
    (_set((["pi", 0, "entry", "shape"], 50)), "pi[0].entry.shape"),  # outside the monotone range
    (_set((["pi", 2, "entry", "shape"], 50)), "pi[2].entry.shape"),  # no exit table: the exit is the entry
    (_set((["pi", 1, "t1"], 5)), "pi[1].min_radius"),  # t1 with min_radius: the one too many
    (_set((["pi", 1, "min_radius"], DELETE), (["pi", 1, "t1"], 300.0)), "pi[1].t2"),
    (_set((["pi", 1, "min_radius"], 1e6)), "pi[0]"),  # too large: the curves of pi[0] and pi[1] overlap
    (_set((["pi", 1, "easting"], 432000.0), (["pi", 1, "northing"], 4581400.0)), "pi[0]"),  # pi[1] on pi[0]
    (_set((["pi", 1, "easting"], 433150.0), (["pi", 1, "northing"], 4581575.0)), "pi[1]"),  # in line: no deflection
    (_set((["pi"], "x")), "pi"),
    (_set((["profile"], 5)), "profile"),
    (_set((["profile", "vp"], 5)), "profile.vp"),
    (_set((["profile", "vpi"], [{"station": 0, "elevation": 1}])), "profile.vpi"),
    (_set((["profile", "vpi", 1, "length"], "x")), "profile.vpi[1].length"),
    (_set((["profile", "vpi", 1, "station"], "zz")), "profile.vpi[1].station"),
    (_set((["profile", "vpi", 1, "curve"], "clothoid")), "profile.vpi[1].curve"),
    (_set((["profile", "vpi", 0, "curve"], "parabola"), (["profile", "vpi", 0, "length"], 100.0)),
     "profile.vpi[0].curve"),
    (_set((["profile", "vpi", 2, "smooth"], "yes")), "profile.vpi[2].smooth"),
    (_set((["profile", "vpi", 2, "before"], 10.0)), "profile.vpi[2].before"),  # the VPI outside the control polygon
    (_set((["profile", "vpi", 2, "form"], "bspline"), (["profile", "vpi", 2, "interior_knots"], [0.5])),
     "profile.vpi[2].interior_knots"),
    (_set((["profile", "vpi", 1, "length"], 1e5)), "profile.vpi[1].length"),  # before the start of the profile
    (_set((["profile", "vpi", 2, "station"], 1100)), "profile.vpi[2].station"),  # not after VPI 1
    (_set((["profile", "vpi", 3, "station"], 5000)), "profile.vpi[3].station"),  # ends before the route does
    (_set((["e_max"], 5)), "e_max"),
    (_set((["e_max"], DELETE)), "e_max"),
    (_set((["e_max"], -0.2)), "f_max"),  # e_max + f_max <= 0
    (_set((["f_max"], "x")), "f_max"),
    (_set((["g"], -1)), "g"),
    (_set((["comfort_limit"], 0)), "comfort_limit"),
    (_set((["speed_kmh"], DELETE)), "speed_kmh"),
    (_set((["name"], 5)), "name"),
    (_set((["start_station"], "1+0")), "start_station"),
    (_set((["foo"], 1)), "foo"),
]


def _bad(base: dict, mutate) -> dict:
    spec = copy.deepcopy(base)
    mutate(spec)
    return spec


def _raised(function, *args) -> EasementError:
    with pytest.raises(EasementError) as caught:
        function(*args)
    return caught.value


def _design(spec, source):
    return parse_spec(spec, source).design()


def _route(spec, source):
    return parse_alignment_spec(spec, source).route()


def _names(error: EasementError, field: str | None) -> None:
    """The message is one line that names the field, its key, or the PI or VPI it belongs to ("VPI 2")."""
    text = str(error)
    assert "\n" not in text
    if field is not None:
        row = field.split(".")[1] if field.startswith("profile.vpi[") else field.split(".")[0]
        vpi = f"VPI {row[4:-1]}" if row.startswith("vpi[") else row
        assert field in text or field.rsplit(".", 1)[-1] in text or row in text or vpi in text, text


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app()) as c:
        yield c


def _check(client, url, spec, parse, load, field, tmp_path):
    parsed = _raised(parse, spec, "bad.json")
    assert parsed.field == field, str(parsed)
    _names(parsed, field)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(service.strict_json(spec)), encoding="utf-8")
    loaded = _raised(load, path)
    assert (type(loaded), loaded.field, loaded.value) == (type(parsed), parsed.field, parsed.value)
    shown = str(parsed).removeprefix("bad.json: ")  # the file name the parser was given, not parsed from English
    assert str(loaded) == str(parsed).replace("bad.json", str(path), 1)
    response = client.post(url, json={"spec": spec, "samples": 2})
    assert response.status_code == 422, response.text
    body = response.json()
    assert body["field"] == field, body["message"]
    assert body["message"] == shown
    assert body["detail"] == [{"loc": field_loc(field), "msg": shown, "type": "value_error"}]


@pytest.mark.parametrize("mutate, field", DESIGN_FIELDS)
def test_design_errors_name_their_field(client, tmp_path, mutate, field):
    _check(client, "/api/design", _bad(CASE_C, mutate), _design, lambda p: load_spec(p).design(), field, tmp_path)


def test_the_solvers_refusal_names_no_field(client, tmp_path):
    _check(client, "/api/design", RANK_DEFICIENT, _design, lambda p: load_spec(p).design(), None, tmp_path)
    error = _raised(_design, RANK_DEFICIENT, "bad.json")
    assert "the 7 conditions do not fix the curve of degree 2 (rank 3 < 4)" in str(error)


@pytest.mark.parametrize("mutate, field", ROUTE_FIELDS)
def test_route_errors_name_their_field(client, tmp_path, mutate, field):
    _check(client, "/api/alignment", _bad(ROAD, mutate), _route, lambda p: load_alignment_spec(p).route(), field,
           tmp_path)


def test_the_tables_cover_the_spec_paths():
    fields = {f for _, f in DESIGN_FIELDS + ROUTE_FIELDS if f is not None}
    assert len(fields) >= 50, len(fields)
    for nested in ("pi[0].entry.length", "pi[0].exit.case", "pi[2].entry.shape", "profile.vpi[1].length",
                   "profile.vpi[2].station", "profile.vpi[2].interior_knots", "interior_knots[1]", "start.angle"):
        assert nested in fields


def test_layout_errors_name_the_pi_in_the_python_api():
    # The layout names pi[i] like the spec: the field is the same path without a spec in between.
    origin = (431000.0, 4581000.0)
    with pytest.raises(LayoutError) as caught:
        HorizontalAlignment.from_pis(origin, [PI(431500.0, 4581000.0, ArcSpec(2500.0))], (431938.8, 4581239.7))
    assert caught.value.field == "pi[0].radius" and "pi[0] (E 431500.000 m, N 4581000.000 m)" in str(caught.value)
    assert "(the largest radius that fits is 1958." in str(caught.value)
    entry = TransitionSpec(length=200.0, shape=0.3)
    with pytest.raises(LayoutError) as caught:
        HorizontalAlignment.from_pis(origin, [PI(431700.0, 4581000.0, TransitionArcTransitionSpec(600.0, entry))],
                                     (433000.0, 4582000.0))
    assert (caught.value.field, caught.value.value) == ("pi[0].entry.shape", 0.3)
    with pytest.raises(EasementError) as caught:
        HorizontalAlignment.from_pis(origin, [(1.0, "x", ArcSpec(300.0))], (900.0, 400.0))
    assert caught.value.field == "pi[0].northing"


def test_profile_errors_name_the_vpi_in_the_python_api():
    with pytest.raises(EasementError) as caught:
        VerticalProfile([(0, 100), (500, 106), (400, 101)])
    assert (caught.value.field, caught.value.value) == ("profile.vpi[2].station", 400.0)
    with pytest.raises(EasementError) as caught:
        VerticalProfile([(0, 100), (100, 106), (1000, 101)], [ParabolaSpec(400.0)])
    assert caught.value.field == "profile.vpi[1].length"
    with pytest.raises(EasementError) as caught:
        PolynomialSpec(100.0, form="bspline", interior_knots=[0.5])
    assert caught.value.field == "interior_knots"  # relative to the VPI: the parser puts it under profile.vpi[i]


def test_request_fields_are_named_too(client):
    for url, body, field in (
            ("/api/design", {"spec": CASE_C, "samples": 1}, "samples"),
            ("/api/analysis", {"spec": CASE_C}, "x"),
            ("/api/analysis", {"spec": CASE_C, "x": [700.0]}, "x"),
            ("/api/analysis", {"spec": CASE_C, "stations": [1e4]}, "stations"),
            ("/api/alignment", {"spec": ROAD, "interval": 0.001}, "interval"),
            ("/api/export/design", {"spec": CASE_C, "format": "csv", "options": {"interval": -1}}, "options.interval"),
    ):
        answer = client.post(url, json=body)
        assert answer.status_code == 422, answer.text
        assert answer.json()["field"] == field, answer.json()["message"]
        assert answer.json()["detail"][0]["loc"] == field_loc(field)


def test_a_spec_that_is_no_table_is_the_request_field_spec():
    # The service refuses it itself (the API's request model does before it): field "spec", at the body's "spec".
    with pytest.raises(EasementError) as caught:
        service.design_view([1, 2])
    assert caught.value.field == "spec" and str(caught.value) == "a design spec is a table of keys (a JSON object), not list"
    assert field_loc("spec") == ["body", "spec"]
