"""POST /api/compare and POST /api/compare/alignment: the polynomial twins on the web (easement.web.compare).

The expectations come from outside the web layer: :mod:`easement.twin` and
:mod:`easement.app.compare` on the same spec (what ``easement compare --json``
prints), and the file ``easement compare ALIGNMENT --replace FILE.json`` writes.
Bad input is 422 in the API's one shape with its field, never a 500 (hypothesis).
"""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.app.alignment_spec import parse_alignment_spec
from easement.app.compare import alignment_summary, comparison_samples, comparison_summary, parse_compare_spec
from easement.cli import main
from easement.families import FAMILIES
from easement.limits import LIMITS, Limits
from easement.twin import compare_alignment
from easement.web.compare import alignment_compare_view, compare_job
from easement.web.views import strict_json

ROOT = Path(__file__).resolve().parents[2]
ELEMENTS = ROOT / "examples" / "elements_clothoid.toml"
SPEC = {"family": "clothoid", "length": 100.0, "end_radius": 300.0}


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app_once()) as c:
        yield c


def create_app_once():
    from easement.web.app import create_app

    return create_app(workers=1)


def elements() -> dict:
    return tomllib.loads(ELEMENTS.read_text(encoding="utf-8"))


def post(client, path, body, status=200):
    response = client.post(path, json=body)
    assert response.status_code == status, response.text
    return response.json()


def test_compare_answers_the_command_line_s_summary_and_the_samples(client):
    answer = post(client, "/api/compare", {"spec": {**SPEC, "family": "viennese-bend", "cant": [0.0, 0.1],
                                                    "centre_of_gravity_height": 1.8}, "samples": 11})
    parsed = parse_compare_spec({**SPEC, "family": "viennese-bend", "cant": [0.0, 0.1],
                                 "centre_of_gravity_height": 1.8})
    comparison = parsed.compare()
    expected = strict_json({**comparison_summary(comparison, tolerance=parsed.tolerance),
                            "samples": comparison_samples(comparison, 11)})
    assert answer == json.loads(json.dumps(expected))
    assert len(answer["samples"]["station"]) == 11 and answer["spiral"]["start_radius"] == "inf"
    # the figures the page shows, against the twin module
    assert answer["distance"]["value"] == comparison.distance
    assert answer["twin"]["shift"] == comparison.figures["twin"]["shift"]
    assert answer["spiral"]["z_squared_integral"] == comparison.figures["spiral"]["z_squared_integral"]


@pytest.mark.slow  # about 1 s of CPU or more (four comparisons, twice)
def test_compare_alignment_is_easement_compare_and_its_replacement(client, tmp_path, capsys):
    spec = elements()
    answer = post(client, "/api/compare/alignment", {"spec": spec, "samples": 5, "replace": True, "case": "a"})
    parsed = parse_alignment_spec(spec, None)
    route = parsed.route()
    comparisons = compare_alignment(route.horizontal, parsed.criteria.speed)
    expected = alignment_summary(route.name, comparisons, parsed.criteria.speed, "a", "bezier")
    assert [t["index"] for t in answer["transitions"]] == [c.index for c in comparisons] == [1, 3, 5, 7]
    for row, want, c in zip(answer["transitions"], expected["transitions"], comparisons):
        samples = row.pop("samples")
        assert row == json.loads(json.dumps(strict_json(want)))
        assert samples["station"][0] == c.start_station and samples["station"][-1] == pytest.approx(c.end_station)
    # the replaced spec is the one `easement compare --replace FILE.json` writes
    target = tmp_path / "twins.json"
    assert main(["compare", str(ELEMENTS), "--replace", str(target)]) == 0
    capsys.readouterr()
    assert answer["replaced"]["spec"] == json.loads(target.read_text(encoding="utf-8"))
    assert answer["replaced"]["replaced"] == [1, 3, 5, 7] and answer["replaced"]["kept"] == []
    # ... and lays out: its transitions are the paper's polynomials, with no family left to compare
    again = post(client, "/api/compare/alignment", {"spec": answer["replaced"]["spec"]})
    assert again["transitions"] == []
    laid = post(client, "/api/alignment", {"spec": answer["replaced"]["spec"]})
    assert [e["family"] for e in laid["elements"] if e["kind"] == "transition"] == ["polynomial"] * 4


def test_compare_alignment_of_a_pi_layout_and_of_a_file_without_design_keys(client):
    tutorial = tomllib.loads((ROOT / "examples" / "tutorial.toml").read_text(encoding="utf-8"))
    answer = post(client, "/api/compare/alignment", {"spec": tutorial})
    assert answer["transitions"] == [] and answer["speed_kmh"] == pytest.approx(100.0)
    spec = {"start": {"easting": 0, "northing": 0, "bearing": 90},
            "element": [{"type": "line", "length": 50}, {"type": "transition", "family": "sine", "length": 60,
                                                          "end_radius": -400}, {"type": "arc", "radius": -400,
                                                                                "length": 30}]}
    answer = post(client, "/api/compare/alignment", {"spec": spec, "samples": 3, "case": "d", "form": "bspline"})
    assert answer["speed_kmh"] == pytest.approx(100.0)  # another tool's file has none: 100 km/h, as the CLI
    (row,) = answer["transitions"]
    assert row["family"] == "sine" and row["case"] == "d" and row["twin"]["degree"] == 4
    assert row["samples"]["station"] == [50.0, 80.0, 110.0]


@pytest.mark.parametrize("path,body,field,loc", [
    ("/api/compare", {"spec": {**SPEC, "length": -1}}, "length", ["body", "spec", "length"]),
    ("/api/compare", {"spec": {**SPEC, "family": "klothoid"}}, "family", ["body", "spec", "family"]),
    ("/api/compare", {"spec": {**SPEC, "radius": 5}}, "radius", ["body", "spec", "radius"]),
    ("/api/compare", {"spec": SPEC, "samples": 1}, "samples", ["body", "samples"]),
    ("/api/compare", {"spec": SPEC, "samples": 10**6}, "samples", ["body", "samples"]),
    ("/api/compare", {"spec": {**SPEC, "length": 1e300}}, "length", ["body", "spec", "length"]),
    ("/api/compare", {"spec": {**SPEC, "case": "e"}}, "case", ["body", "spec", "case"]),  # the spec's own case
    ("/api/compare", {"spec": SPEC, "case": "a"}, "case", None),  # a compare spec gives its own case
    ("/api/compare/alignment", {"spec": {"start": {"easting": 0, "northing": 0, "bearing": 90},
                                         "element": [{"type": "arc", "radius": 0, "length": 5}]}},
     "element[0].radius", ["body", "spec", "element", "0", "radius"]),
    ("/api/compare/alignment", {"spec": {}, "case": "b"}, "case", None),
    ("/api/compare/alignment", {"spec": {}, "replace": "maybe"}, "replace", None),
])
def test_errors_are_422_naming_the_field(client, path, body, field, loc):
    answer = post(client, path, body, 422)
    assert set(answer) == {"detail", "message", "field"} and "\n" not in answer["message"]
    assert answer["field"] == field
    if loc is not None:
        assert answer["detail"][0]["loc"] == loc


def test_replace_of_a_pi_layout_is_refused_naming_replace(client):
    tutorial = tomllib.loads((ROOT / "examples" / "tutorial.toml").read_text(encoding="utf-8"))
    answer = post(client, "/api/compare/alignment", {"spec": tutorial, "replace": True}, 422)
    assert answer["field"] == "replace" and answer["detail"][0]["loc"] == ["body", "replace"]
    assert "PI layout" in answer["message"]


def test_the_samples_of_a_route_are_bounded_by_the_drawing_limit():
    with pytest.raises(Exception) as caught:
        alignment_compare_view(elements(), samples=100, limits=Limits(max_drawing_points=300))
    assert caught.value.field == "samples" and "300" in str(caught.value)


_number = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**6), st.just("inf"),
                    st.text(max_size=3), st.none(), st.lists(st.floats(-1, 1), max_size=3))
_compare_changes = st.fixed_dictionaries(
    {}, optional={"family": st.one_of(st.sampled_from(sorted(FAMILIES)), st.text(max_size=5), st.none()),
                  "length": st.one_of(st.floats(1, 400), _number), "end_radius": st.one_of(st.floats(-3000, 3000),
                                                                                        _number),
              "start_radius": _number, "speed_kmh": _number, "case": st.sampled_from(["a", "d", "e", 1]),
              "form": st.sampled_from(["bezier", "bspline", "x"]), "cant": _number, "tolerance": _number,
              "centre_of_gravity_height": _number, "bearing": _number, "junk": _number})


@pytest.mark.slow  # hypothesis: many comparisons
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_compare_changes, st.one_of(st.integers(-5, 50), st.floats(), st.text(max_size=2)))
def test_fuzz_compare_is_200_or_422_with_a_field(change, samples):
    spec = {**SPEC, **change}  # a good spec with some keys changed, dropped or added
    spec = {k: v for k, v in spec.items() if v is not None}
    answer = compare_job(LIMITS, spec=spec, samples=samples)
    body = json.loads(answer.body)
    assert answer.status in (200, 422), body
    if answer.status == 422:
        assert body["field"] and body["message"] and "\n" not in body["message"]


_element = st.one_of(
    st.fixed_dictionaries({"type": st.just("line"), "length": st.one_of(st.floats(1, 300), _number)}),
    st.fixed_dictionaries({"type": st.just("arc"), "radius": st.one_of(st.floats(-2000, 2000), _number),
                           "length": st.one_of(st.floats(1, 300), _number)}),
    st.fixed_dictionaries({"type": st.just("transition"),
                           "family": st.one_of(st.sampled_from(sorted(FAMILIES) + ["polynomial"]), _number),
                           "length": st.one_of(st.floats(1, 300), _number)},
                          optional={"end_radius": st.one_of(st.floats(-2000, 2000), _number),
                                    "start_radius": _number, "start_cant": _number, "shape": _number,
                                    "case": st.sampled_from(["a", "d", "e"])}),
    _number,
)


@pytest.mark.slow  # hypothesis: many layouts and comparisons
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(_element, min_size=0, max_size=4), st.sampled_from(["a", "d", "x"]), st.booleans(),
       st.one_of(st.just(5), st.integers(-2, 4)))
def test_fuzz_compare_alignment_is_200_or_422_with_a_field(items, case, replace, samples):
    spec = {"speed_kmh": 80, "e_max": 0.07, "f_max": 0.12, "start": {"easting": 0, "northing": 0, "bearing": 90},
            "element": items}
    answer = compare_job(LIMITS, spec=spec, samples=samples, alignment=True, case=case, replace=replace)
    body = json.loads(answer.body)
    assert answer.status in (200, 422), body
    if answer.status == 422:
        assert body["field"] and body["message"] and "\n" not in body["message"]
