"""The pure functions of easement.web.service: field names found in messages, file stems, spec text.

The field table holds the messages the command line's spec parsers really
raise (each case is produced here from a bad spec, not typed in), so that a
reworded message that :func:`field_of` no longer understands fails here.
"""

from __future__ import annotations

import copy
import json
import tomllib
from pathlib import Path

import pytest

from easement.errors import EasementError, SpecError
from easement.web import service
from easement.web.service import (
    field_of,
    file_stem,
    media_type,
    parse_spec_text,
    spec_kind,
    spec_text,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ROAD = tomllib.loads((EXAMPLES / "road_100kmh.toml").read_text("utf-8"))
CASE_C = service.case_specs()["c"]["spec"]


def _set(path, value):
    """A mutation of a spec: set (or with value DELETE, remove) the key at ``path`` (keys and list indices)."""
    def apply(spec):
        table = spec
        for key in path[:-1]:
            table = table[key]
        if value is DELETE:
            del table[path[-1]]
        else:
            table[path[-1]] = value
    return apply


DELETE = object()

# (mutation of case c, field the message names)
DESIGN_FIELDS = [
    (_set(["start", "angle"], 95), "start.angle"),
    (_set(["start", "angle"], "steep"), "start.angle"),
    (_set(["end", "radius"], 0), "end.radius"),
    (_set(["end", "curvature"], 0.1), "end.radius"),  # "end: both radius = … and curvature = …"
    (_set(["end", "smooth"], "yes"), "end.smooth"),
    (_set(["start"], "x"), "start"),
    (_set(["start", "raduis"], 5), "start.raduis"),
    (_set(["delta"], -1), "delta"),
    (_set(["delta"], DELETE), "delta"),
    (_set(["degree"], 3), "degree"),
    (_set(["degree"], "five"), "degree"),
    (_set(["interior_knots"], [0.5]), "interior_knots"),
    (_set(["form"], "bezeir"), "form"),
    (_set(["case"], "z"), "case"),
    (_set(["speed_kmh"], 0), "speed_kmh"),
    (_set(["speed"], 30), "speed"),
    (_set(["comfort_limit"], -1), "comfort_limit"),
    (_set(["place"], 1), "place"),
    (_set(["place"], {"bearing": "north"}), "place.bearing"),
    (_set(["place"], {"bear": 1}), "place.bear"),
    (_set(["bogus"], 1), "bogus"),
]

# (mutation of the example road, field the message names)
ALIGNMENT_FIELDS = [
    (_set(["start"], DELETE), "start"),
    (_set(["start"], "x"), "start"),
    (_set(["start", "easting"], "x"), "start.easting"),
    (_set(["start", "northing"], DELETE), "start.northing"),
    (_set(["start", "elevation"], 100.0), "start.elevation"),
    (_set(["pi", 0, "radius"], -5), "pi[0].radius"),
    (_set(["pi", 0, "type"], DELETE), "pi[0].type"),
    (_set(["pi", 0, "raduis"], 5), "pi[0].raduis"),
    (_set(["pi", 0, "entry", "length"], "long"), "pi[0].entry.length"),
    (_set(["pi", 0, "entry", "length"], DELETE), "pi[0].entry.length"),
    (_set(["pi", 0, "radius"], 1e9), "pi[0]"),  # the layout: "pis[0] (E …, N …): the curve is too large …"
    (_set(["pi", 0, "entry", "length"], 1e5), "pi[0]"),
    (_set(["pi", 0, "entry", "shape"], 50), "pi[0].entry"),  # "pis[0] (E …) entry transition: shape C …"
    (_set(["pi", 1, "t1"], 5), "pi[1]"),
    (_set(["pi", 1, "easting"], 432000.0), "pi[0]"),  # "pis[0] (…) and pis[1] (…) …"
    (_set(["pi"], "x"), "pi"),
    (_set(["profile"], 5), "profile"),
    (_set(["profile", "vp"], 5), "profile.vp"),
    (_set(["profile", "vpi", 1, "length"], "x"), "profile.vpi[1].length"),
    (_set(["profile", "vpi", 1, "station"], "zz"), "profile.vpi[1].station"),
    (_set(["profile", "vpi", 1, "length"], 1e5), "profile.vpi[1]"),  # "profile: VPI 1 (station 2500 m): …"
    (_set(["profile", "vpi", 2, "station"], 1100), "profile.vpi[2]"),  # "VPI 2 (…) is not after VPI 1 (…)"
    (_set(["e_max"], 5), "e_max"),
    (_set(["f_max"], "x"), "f_max"),
    (_set(["g"], -1), "g"),
    (_set(["comfort_limit"], 0), "comfort_limit"),
    (_set(["speed_kmh"], DELETE), "speed_kmh"),
    (_set(["name"], 5), "name"),
    (_set(["start_station"], "1+0"), "start_station"),
    (_set(["foo"], 1), "foo"),
]


def _message(function, spec) -> str:
    with pytest.raises(EasementError) as caught:
        function(spec)
    return " ".join(str(caught.value).split())


@pytest.mark.parametrize("mutate, field", DESIGN_FIELDS)
def test_field_of_design_messages(mutate, field):
    spec = copy.deepcopy(CASE_C)
    mutate(spec)
    message = _message(lambda s: service.design_view(s, samples=2), spec)
    assert message.startswith("spec: ")
    assert field_of(message) == field, message
    assert field_of(message.removeprefix("spec: ")) == field, message


@pytest.mark.parametrize("mutate, field", ALIGNMENT_FIELDS)
def test_field_of_alignment_messages(mutate, field):
    spec = copy.deepcopy(ROAD)
    mutate(spec)
    message = _message(lambda s: service.alignment_view(s, samples=2), spec)
    assert message.startswith("spec: ")
    assert field_of(message) == field, message


@pytest.mark.parametrize("message, field", [
    ("spec: no conditions are given at either end; give at least one position y", None),
    ("spec: ordinates must be finite, got [nan, inf]", None),
    ("give exactly one of x (abscissae, m) and stations (arc lengths, m)", "x"),
    ("x = 700 m is outside the curve; abscissae lie in [0, 559] m", "x"),
    ("stations has 4 points; give 1 to 3", "stations"),
    ("samples = 1 is out of range: give a whole number from 2 to 200", "samples"),
    ("options.interval = 1 m gives more than 10 rows; give interval >= 56.540 m", "options.interval"),
    # a word inside a quoted value or in prose is not a field
    ('spec: start = "x" is a string; give a table [start] of conditions', "start"),
    ("spec: the points of a graph y(x) must be finite", None),
])
def test_field_of_other_messages(message, field):
    assert field_of(message) == field


def test_field_of_only_the_first_field():
    assert field_of("spec: case b leaves end.curvature free, but end.curvature = 0.002 is given") == "end.curvature"
    assert field_of("spec: no position is given: set start.y or end.y") == "start.y"


@pytest.mark.parametrize("name, stem", [
    ("case c", "case_c"), ("Road at 100 km/h", "Road_at_100_km_h"), ("../../etc/passwd", "etc_passwd"),
    ("", "transition"), (None, "transition"), ("...", "transition"), ("a" * 100, "a" * 64), ("é", "transition"),
])
def test_file_stem(name, stem):
    assert file_stem(name, "transition") == stem


def test_media_type():
    assert media_type("road.dxf.zip", "image/vnd.dxf") == "application/zip"
    assert media_type("road.dxf", "image/vnd.dxf") == "image/vnd.dxf"


def test_spec_kind():
    assert spec_kind(CASE_C) == "design"
    assert spec_kind(ROAD) == "alignment"
    for key in ("pi", "e_max", "f_max", "profile"):
        assert spec_kind({key: None}) == "alignment"
    assert spec_kind({}) == "design"


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.name)
def test_spec_text_round_trip(path):
    text = path.read_text("utf-8")
    spec = parse_spec_text(text, "toml")
    assert spec == tomllib.loads(text)
    for syntax in ("toml", "json"):
        written = spec_text(spec, syntax)
        assert parse_spec_text(written, syntax) == spec
    assert json.loads(spec_text(spec, "json")) == spec


def test_spec_text_drops_nulls_in_toml_only():
    spec = {"delta": 100.0, "case": None, "start": {"y": 0, "angle": None}}
    assert tomllib.loads(spec_text(spec, "toml")) == {"delta": 100.0, "start": {"y": 0}}
    assert json.loads(spec_text(spec, "json")) == spec


def test_spec_text_refuses_what_json_cannot_hold():
    with pytest.raises(SpecError, match="not finite"):
        spec_text({"delta": float("nan")}, "json")
    with pytest.raises(SpecError, match="syntax = 'yaml' is not known"):
        spec_text({"delta": 1}, "yaml")
    with pytest.raises(SpecError, match="table of keys"):
        spec_text([1, 2], "json")


def test_parse_spec_text_errors_name_the_text_not_a_file():
    with pytest.raises(SpecError) as caught:
        parse_spec_text("delta = 559\n[start\ny = 0\n", "toml")
    message = str(caught.value)
    assert message.startswith("spec: invalid TOML: ") and "(at line 2, column 7)" in message
    assert "/" not in message.split(": ", 1)[0] and "easement-web" not in message
    with pytest.raises(SpecError, match=r"^spec: invalid JSON: .*\(at line 1, column 15\)$"):  # the "}" after the comma
        parse_spec_text('{"delta": 559,}', "json")
    with pytest.raises(SpecError, match=r"^spec: invalid JSON: key 'delta' is given twice$"):
        parse_spec_text('{"delta": 559, "delta": 1}', "json")
    with pytest.raises(SpecError, match="not list"):
        parse_spec_text("[1, 2]", "json")
    with pytest.raises(SpecError, match="syntax = 'yaml' is not known"):
        parse_spec_text("a: 1", "yaml")


def test_a_number_of_a_list_names_the_list():
    # easement.limits.check_magnitudes names the element (interior_knots[1]); the page marks the list's field.
    with pytest.raises(SpecError) as caught:
        service.design_view({**CASE_C, "form": "bspline", "interior_knots": [0.3, 1e-13]})
    message = str(caught.value)
    assert message.startswith("interior_knots[1] = 1e-13 is outside easement's range of numbers")
    assert field_of(message) == "interior_knots"


def test_the_alignment_drawing_is_bounded():
    from dataclasses import replace

    from easement.limits import LIMITS

    # The example road at 2 samples per span draws 16 points per arc (at least) and 2 per line: 11 elements.
    drawn = sum(len(e["stations"]) for e in service.alignment_view(ROAD, samples=2)["drawing"]["elements"])
    assert service.alignment_view(ROAD, samples=2, limits=replace(LIMITS, max_drawing_points=drawn))
    with pytest.raises(SpecError) as caught:
        service.alignment_view(ROAD, samples=2, limits=replace(LIMITS, max_drawing_points=drawn - 1))
    assert str(caught.value) == (f"samples = 2 gives more than {drawn - 1} points to draw for this route's 11 "
                                 f"elements, above this server's limit of {drawn - 1}; give fewer samples per span, "
                                 "or a shorter route")
    assert field_of(str(caught.value)) == "samples"
