"""The Alignment view's polynomial twins, and the element table's every key, in a real browser.

The files are the ones tests/web/test_browser_alignment_files.py opens: an IFC file written by
IfcOpenShell's own alignment API (another tool) and a LandXML file written by easement from
``examples/elements_clothoid.toml``.  The figures on the page are checked against
:func:`easement.twin.compare_alignment` computed here, in Python, on the spec the page holds (its URL hash);
the report against POST /api/alignment of that spec.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from easement.app.alignment_spec import load_alignment_spec, parse_alignment_spec
from easement.twin import compare_alignment

from .conftest import assert_field_error, expect, post_json
from .test_alignment_files import curve, ifc_file
from .test_browser_alignment_files import (
    FORM,
    assert_report_matches_the_api,
    families_shown,
    hash_spec,
    open_file,
    open_view,
    ready,
)

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[2]
ELEMENTS = ROOT / "examples" / "elements_clothoid.toml"


def twins_ready(page) -> str:
    expect(page.locator("#alignment-twins")).to_have_attribute("data-state", re.compile("^(ready|invalid)$"),
                                                           timeout=30_000)  # a comparison takes about 0.3 s a transition
    return page.locator("#alignment-twins").get_attribute("data-state")


def python_twins(page, case="a", form="bezier"):
    """easement.twin.compare_alignment of the spec the page holds, at its design speed."""
    spec = parse_alignment_spec(hash_spec(page), None)
    return compare_alignment(spec.route().horizontal, spec.criteria.speed, case, form)


def cell(page, where: str, key: str, role: str | None = None):
    selector = f'{where} td[data-key="{key}"]' + (f'[data-role="{role}"]' if role else "")
    el = page.locator(selector).first
    return el.text_content(), float(el.get_attribute("data-value"))


def shown(value: float, digits: int) -> str:
    return f"{value:.{digits}f}".replace("-", "\u2212")


def assert_figures_are_the_twin_module_s(page, comparisons):
    """Every row of the twins' table, and the charted transition's figures side by side, against Python's."""
    rows = page.eval_on_selector_all("#alignment-twins-table tr.twin-row", "rs => rs.map(r => r.dataset.index)")
    assert rows == [str(c.index) for c in comparisons]
    for c in comparisons:
        row = f'#alignment-twins-table tr.twin-row[data-index="{c.index}"]'
        text, value = cell(page, row, "distance")
        assert value == pytest.approx(c.comparison.distance, rel=1e-12) and text == shown(c.comparison.distance, 4)
        for key, digits in (("shift", 4), ("max_abs_z", 4), ("z_squared_integral", 3)):
            for role, name in (("spiral", "spiral"), ("twin", "twin")):
                want = c.comparison.figures[name][key]
                text, value = cell(page, row, key, role)
                assert value == pytest.approx(want, rel=1e-12) and text == shown(want, digits)
    chosen = page.locator("#alignment-twin-choice").input_value()
    c = next(c for c in comparisons if str(c.index) == chosen)
    figures = "#alignment-twin-figures"
    checks = [("distance", "both", c.comparison.distance, 4), ("end_distance", "both", c.comparison.end_distance, 4),
              ("end_bearing_difference", "both", c.comparison.end_bearing_difference, 6)]
    for key, digits in (("shift", 4), ("centre_abscissa", 4), ("max_abs_z", 4), ("z_squared_integral", 3),
                        ("z_squared_time_integral", 4), ("min_radius", 2)):
        checks += [(key, "spiral", c.comparison.figures["spiral"][key], digits),
                   (key, "twin", c.comparison.figures["twin"][key], digits)]
    for key, role, want, digits in checks:
        text, value = cell(page, figures, key, role)
        assert value == pytest.approx(want, rel=1e-12, abs=1e-15), key
        assert text == shown(want, digits), key
    diff_text, diff = cell(page, figures, "shift", "difference")
    assert diff == pytest.approx(c.comparison.figures["twin"]["shift"] - c.comparison.figures["spiral"]["shift"])
    return c


def test_an_ifc_file_s_transitions_beside_their_twins_follow_the_family_chosen(page, tmp_path, live_server):
    road = ifc_file(tmp_path / "road.ifc", [("north", curve("CLOTHOID", 300.0))])
    open_view(page)
    open_file(page, road)
    assert ready(page) == "ready"
    expect(page.locator("#alignment-twins")).to_have_attribute("data-state", "off")
    page.check("#alignment-twins-on")
    assert twins_ready(page) == "ready"
    expect(page.locator("#alignment-twins-status")).to_contain_text("2 transitions of a family beside their twins")
    first = assert_figures_are_the_twin_module_s(page, python_twins(page))
    assert first.comparison.spiral.family == "clothoid"
    # The chart draws both curves along the stations: its data table is the twin's samples at those stations.
    data = page.locator("#alignment-twin-curvature-data")
    data.locator("summary").click()
    expect(data).to_have_attribute("data-rendered", "true")
    heads = data.locator("thead th").all_text_contents()
    assert heads == ["station (m)", "curvature (1/km)", "twin_curvature (1/km)"]
    expect(page.locator('#alignment-twin-curvature path.twin-twin[data-series="twin_curvature"]')).to_have_count(1)
    # A family changed in the element table: the checks and the twins follow.
    page.select_option('#alignment-form [data-field="element[1].family"]', "bloss")
    assert ready(page) == "ready"
    assert families_shown(page) == ["bloss", "clothoid"]
    assert_report_matches_the_api(page, live_server)
    expect(page.locator('#alignment-twins-table tr.twin-row[data-index="1"] td.text')).to_have_text("bloss")
    assert twins_ready(page) == "ready"
    comparisons = python_twins(page)
    assert [c.comparison.spiral.family for c in comparisons] == ["bloss", "clothoid"]
    assert_figures_are_the_twin_module_s(page, comparisons)
    # The twins' case is a choice of the card: G3 twins are the Bloss curve's close twins (within 4 mm at R = 300 m)
    page.select_option("#alignment-twin-case", "d")
    expect(page.locator("#alignment-twins-status")).to_contain_text("case d (G3)", timeout=30_000)
    assert twins_ready(page) == "ready"
    comparisons = python_twins(page, "d")
    assert_figures_are_the_twin_module_s(page, comparisons)
    assert comparisons[0].comparison.distance < comparisons[1].comparison.distance
    # A spec with an error has no comparison: the card says so until the route is valid again.
    page.fill('#alignment-form [data-field="element[2].radius"]', "0")
    assert ready(page) == "invalid"
    expect(page.locator("#alignment-twins")).to_have_attribute("data-state", "invalid")
    expect(page.locator("#alignment-twins-status")).to_contain_text("The spec has an error")
    page.fill('#alignment-form [data-field="element[2].radius"]', "300")
    assert ready(page) == "ready"
    assert twins_ready(page) == "ready"
    expect(page.locator("#alignment-twins-status")).to_contain_text("case d (G3)")


def test_every_element_key_is_edited_with_its_errors_shown(page, tmp_path, live_server):
    from easement.io.landxml import write_alignment_landxml

    path = tmp_path / "bypass.xml"
    write_alignment_landxml(path, load_alignment_spec(ELEMENTS).route())
    open_view(page)
    open_file(page, path)
    expect(page.locator("#alignment-file-status")).to_contain_text("Opened bypass.xml (LandXML 1.2)")
    assert ready(page) == "ready"
    field = lambda path: f'#alignment-form [data-field="{path}"]'  # noqa: E731
    # A Viennese bend's cant keys.
    page.select_option(field("element[5].family"), "viennese-bend")
    assert ready(page) == "ready"
    page.fill(field("element[5].end_cant"), "0.1")
    page.fill(field("element[5].centre_of_gravity_height"), "1,8")  # a decimal comma, as everywhere
    assert ready(page) == "ready"
    element = hash_spec(page)["element"][5]
    assert element["family"] == "viennese-bend" and element["end_cant"] == 0.1
    assert element["centre_of_gravity_height"] == 1.8
    assert_report_matches_the_api(page, live_server)
    page.fill(field("element[5].rail_head_distance"), "-1")
    assert ready(page) == "invalid"
    assert_field_error(page, "element[5].rail_head_distance", re.compile(r"element\[5\]\.rail_head_distance"),
                       exact=False, **FORM)
    page.fill(field("element[5].rail_head_distance"), "")
    assert ready(page) == "ready"
    # The paper's polynomial: its case, form and shape.
    page.select_option(field("element[1].family"), "polynomial")
    assert ready(page) == "ready"
    expect(page.locator(field("element[1].case"))).to_have_value("a")
    page.select_option(field("element[1].form"), "bspline")
    page.fill(field("element[1].shape"), "0.55")
    assert ready(page) == "ready"
    element = hash_spec(page)["element"][1]
    assert {k: element[k] for k in ("family", "form", "shape")} == {"family": "polynomial", "form": "bspline",
                                                                    "shape": 0.55}
    page.fill(field("element[1].shape"), "5")
    assert ready(page) == "invalid"
    assert_field_error(page, "element[1].shape", re.compile(r"shape"), exact=False, **FORM)
    page.fill(field("element[1].shape"), "0.5")
    assert ready(page) == "ready"
    # Case e, the general transition: its deflection and smallest radius in place of the radii and the shape,
    # which come back with case a.
    page.select_option(field("element[1].case"), "e")
    ready(page)
    element = hash_spec(page)["element"][1]
    assert element["case"] == "e" and not {"shape", "start_radius", "end_radius"} & set(element)
    expect(page.locator(field("element[1].deflection"))).to_be_visible()
    expect(page.locator(field("element[1].min_radius"))).to_be_visible()
    expect(page.locator(field("element[1].shape"))).to_have_count(0)
    page.select_option(field("element[1].case"), "a")
    assert ready(page) == "ready"
    element = hash_spec(page)["element"][1]
    assert element["shape"] == 0.5 and element["end_radius"] == -650.0 and "deflection" not in element
    # An element's own start point and bearing (off: it starts where its predecessor ends).
    own = page.locator('#alignment-form [data-structural="element-start"][data-index="2"]')
    assert own.is_checked()  # LandXML gives every element its start
    own.uncheck()
    assert ready(page) == "ready"
    assert "start" not in hash_spec(page)["element"][2]
    own = page.locator('#alignment-form [data-structural="element-start"][data-index="2"]')
    own.check()
    assert ready(page) == "ready"
    page.fill(field("element[2].start.bearing"), "north")
    assert ready(page) == "invalid"
    assert_field_error(page, "element[2].start.bearing", re.compile(r"bearing"), exact=False, **FORM)


def test_replace_with_twins_edits_the_route_and_its_downloads(page, tmp_path, live_server):
    from easement.io.landxml import write_alignment_landxml

    path = tmp_path / "bypass.xml"
    write_alignment_landxml(path, load_alignment_spec(ELEMENTS).route())
    open_view(page)
    open_file(page, path)
    assert ready(page) == "ready"
    page.check("#alignment-twins-on")
    assert twins_ready(page) == "ready"
    before = hash_spec(page)
    expected = post_json(live_server, "/api/compare/alignment", {"spec": before, "replace": True, "samples": 2})
    page.click("#alignment-twins-replace")
    expect(page.locator("#alignment-twins-replaced")).to_contain_text("Replaced elements 1, 3, 5, 7 by their twins")
    assert ready(page) == "ready"
    assert hash_spec(page) == expected["replaced"]["spec"]
    assert set(families_shown(page)) == {"polynomial"}
    assert twins_ready(page) == "ready"
    expect(page.locator("#alignment-twins-status")).to_contain_text("No transition of a family")
    expect(page.locator("#alignment-twins-replace")).to_be_disabled()
    answer = assert_report_matches_the_api(page, live_server)
    with page.expect_download() as info:
        page.click('#alignment-exports button[data-format="json"]')
    download = json.loads(Path(info.value.path()).read_text(encoding="utf-8"))
    assert [e.get("family") for e in download["elements"]] == [e.get("family") for e in answer["elements"]]
    assert [e.get("family") for e in download["elements"] if e["kind"] == "transition"] == ["polynomial"] * 4


def test_the_designer_sets_a_family_transition_beside_its_twin(page):
    from easement.app.compare import parse_compare_spec

    page.goto("/")
    card = page.locator("#designer-twin")
    expect(card).to_have_attribute("data-state", "off")
    card.locator("summary").click()
    expect(card).to_have_attribute("data-state", re.compile("^(ready|invalid)$"), timeout=30_000)
    assert card.get_attribute("data-state") == "ready"
    form = {"form": "#designer-twin-form", "general": "#designer-twin-error"}
    field = lambda path: f'#designer-twin-form [data-field="{path}"]'  # noqa: E731
    page.select_option(field("family"), "viennese-bend")
    page.fill(field("end_radius"), "-450")
    page.fill(field("cant[1]"), "0.1")
    page.fill(field("centre_of_gravity_height"), "1.8")
    page.select_option(field("case"), "d")
    expect(page.locator("#designer-twin-figures caption")).to_contain_text("viennese-bend", timeout=30_000)
    expect(card).to_have_attribute("data-state", "ready", timeout=30_000)
    spec = {"family": "viennese-bend", "length": 100, "end_radius": -450, "speed_kmh": 100, "cant": [0, 0.1],
            "centre_of_gravity_height": 1.8, "case": "d"}
    c = parse_compare_spec(spec).compare()
    expect(page.locator("#designer-twin-figures caption")).to_contain_text("case d")
    for key, role, want, digits in [
            ("distance", "both", c.distance, 4), ("end_distance", "both", c.end_distance, 4),
            ("shift", "spiral", c.figures["spiral"]["shift"], 4), ("shift", "twin", c.figures["twin"]["shift"], 4),
            ("max_abs_z", "spiral", c.figures["spiral"]["max_abs_z"], 4),
            ("max_abs_z", "twin", c.figures["twin"]["max_abs_z"], 4),
            ("z_squared_integral", "spiral", c.figures["spiral"]["z_squared_integral"], 3),
            ("z_squared_integral", "twin", c.figures["twin"]["z_squared_integral"], 3),
            ("min_radius", "spiral", c.figures["spiral"]["min_radius"], 2)]:
        text, value = cell(page, "#designer-twin-figures", key, role)
        assert value == pytest.approx(want, rel=1e-12), key
        assert text == shown(want, digits), key
    expect(page.locator('#designer-twin-z path.twin-twin[data-series="twin_z"]')).to_have_count(1)
    # A value the compare spec refuses is shown under its field; the figures stay, dimmed.
    page.fill(field("length"), "-5")
    expect(card).to_have_attribute("data-state", "invalid", timeout=30_000)
    assert_field_error(page, "length", re.compile("length = -5"), exact=False, **form)
