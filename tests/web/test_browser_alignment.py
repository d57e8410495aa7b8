"""The Alignment view in a real browser: the example road drawn from its layout, edits, errors, URL state, files.

Every expectation is computed here, independently of the page: the layout and
checks by easement itself (``load_alignment_spec`` → ``route`` →
``check_alignment`` → ``route_summary``), stations as text by
``format_station``, the setting-out CSV by ``write_alignment_csv``.
"""

from __future__ import annotations

import base64
import copy
import csv
import io
import itertools
import json
import math
import re
import tomllib
import zipfile
from urllib.parse import parse_qs, urlparse
from xml.etree import ElementTree
from pathlib import Path

import pytest

from easement.alignment.checks import check_alignment
from easement.alignment.report import route_summary
from easement.alignment.spec import load_alignment_spec, parse_alignment_spec
from easement.alignment.stationing import format_station
from easement.io.alignment_csv import write_alignment_csv
from easement.io.mapping import read_mapping

from .conftest import assert_field_error, chart_data, expect, post_json

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "road_100kmh.toml"
DESIGN_EXAMPLE = ROOT / "examples" / "case_c.toml"
URL = "/#view=alignment"
TOL = 1e-6  # m
ALIGNMENT_FORM = {"form": "#alignment-form", "general": "#alignment-error"}  # where assert_field_error looks


def layout(mapping: dict):
    """(route, checks, summary) of an alignment spec mapping, computed by easement."""
    spec = parse_alignment_spec(mapping, "spec", name="route")
    route = spec.route()
    checks = check_alignment(route, spec.criteria)
    return route, checks, route_summary(route, checks)


def drawn_kinds(route) -> list[str]:
    """The kinds the page draws: a general transition (case e) apart from the transitions of a curve."""
    kinds = []
    for e in route.horizontal.elements:
        general = e.kind == "transition" and e.geometry.placed.name == "general transition"
        kinds.append("general transition" if general else e.kind)
    return kinds


@pytest.fixture(scope="module")
def example_mapping() -> dict:
    mapping, _ = read_mapping(EXAMPLE, what="example")
    return mapping


@pytest.fixture(scope="module")
def example():
    spec = load_alignment_spec(EXAMPLE)
    route = spec.route()
    checks = check_alignment(route, spec.criteria)
    return route, checks, route_summary(route, checks)


def ready(page):
    """Wait until the answer to the last edit is drawn (or refused)."""
    expect(page.locator("#alignment-view")).to_have_attribute("data-state", re.compile("^(ready|invalid)$"))
    return page.locator("#alignment-view").get_attribute("data-state")


def open_view(page, url: str = URL):
    page.goto(url)
    assert ready(page) == "ready"


def elements_drawn(page) -> list[dict]:
    return page.eval_on_selector_all("#alignment-plan path.element", """els => els.map(e => ({
        kind: e.dataset.kind, index: Number(e.dataset.index), start: Number(e.dataset.startStation),
        end: Number(e.dataset.endStation), d: e.getAttribute("d")}))""")


def inputs(page) -> dict:
    """Every spec input of the form: data-field → value."""
    return page.eval_on_selector_all("#alignment-form [data-field]",
                                     "els => Object.fromEntries(els.map(e => [e.dataset.field, e.value]))")


def path_points(d: str) -> list[tuple[float, float]]:
    return [(float(x), float(y)) for x, y in re.findall(r"[ML](-?[\d.]+),(-?[\d.]+)", d)]


def plan_transform(page, summary):
    """px = (a + s E, b − s N) of the plan, from the POB and POE markers (s is the same in x and y)."""
    marks = page.eval_on_selector_all("#alignment-plan circle.key-point", """els => els.map(e => ({
        label: e.dataset.label, cx: Number(e.getAttribute("cx")), cy: Number(e.getAttribute("cy"))}))""")
    first, last = marks[0], marks[-1]
    k0, k1 = summary["key_points"][0], summary["key_points"][-1]
    s = (last["cx"] - first["cx"]) / (k1["easting"] - k0["easting"])
    return lambda e, n: (first["cx"] + s * (e - k0["easting"]), first["cy"] - s * (n - k0["northing"]))


# ---------------------------------------------------------------- drawing
def test_plan_draws_the_elements_and_key_points_of_the_layout(page, example):
    route, checks, summary = example
    open_view(page)
    expect(page.locator("#alignment-status")).to_have_text("PASS")
    assert checks.passed

    drawn = elements_drawn(page)
    assert [e["kind"] for e in drawn] == drawn_kinds(route)
    assert [e["index"] for e in drawn] == list(range(len(summary["elements"])))
    for d, e in zip(drawn, summary["elements"]):
        assert d["start"] == pytest.approx(e["start_station"], abs=TOL)
        assert d["end"] == pytest.approx(e["end_station"], abs=TOL)
    # Each kind has its colour class; the legend names the four kinds drawn.
    classes = page.eval_on_selector_all("#alignment-plan path.element", "els => els.map(e => e.classList[1])")
    expected_class = {"line": "el-line", "arc": "el-arc", "transition": "el-transition",
                      "general transition": "el-general"}
    assert classes == [expected_class[k] for k in drawn_kinds(route)]
    expect(page.locator("#alignment-plan-legend")).to_contain_text("general transition (case e)")

    marks = page.eval_on_selector_all("#alignment-plan circle.key-point",
                                      "els => els.map(e => [e.dataset.label, Number(e.dataset.station)])")
    assert [m[0] for m in marks] == [k["label"] for k in summary["key_points"]]
    for (_, station), k in zip(marks, summary["key_points"]):
        assert station == pytest.approx(k["station"], abs=TOL)

    # The labels give each key point's station as km+mmm.mm (easement's own formatter), and none overlap.
    labels = page.eval_on_selector_all("#alignment-plan text.kp-label", "els => els.map(e => e.textContent)")
    assert labels == [f"{k['label']}{format_station(k['station'], 2)}" for k in summary["key_points"]]
    boxes = page.eval_on_selector_all("#alignment-plan text.kp-label, #alignment-plan text.pi-label", """els =>
        els.map(e => { const b = e.getBBox(); return [b.x, b.y, b.x + b.width, b.y + b.height]; })""")
    assert len(boxes) == len(summary["key_points"]) + len(route.horizontal.pis)
    for a, b in itertools.combinations(boxes, 2):
        assert a[2] <= b[0] or b[2] <= a[0] or a[3] <= b[1] or b[3] <= a[1], f"labels overlap: {a} {b}"


def test_plan_is_true_to_scale_and_follows_the_route(page, example):
    route, _, summary = example
    open_view(page)
    drawn = elements_drawn(page)
    # Element 0 is the line POB–TS: its drawn length in px over its length in m is the same along x and y.
    (x0, y0), (x1, y1) = path_points(drawn[0]["d"])[0], path_points(drawn[0]["d"])[-1]
    start, end = summary["key_points"][0], summary["key_points"][1]
    sx = (x1 - x0) / (end["easting"] - start["easting"])
    sy = -(y1 - y0) / (end["northing"] - start["northing"])
    assert sx == pytest.approx(sy, rel=1e-3)
    # Every drawn point of the arc of PI 0 is at its radius from the arc's centre, in px at that scale.
    to_px = plan_transform(page, summary)
    arc = route.horizontal.elements[2].geometry
    cx, cy = to_px(*arc.center)
    radius_px = abs(arc.radius) * sx
    for x, y in path_points(drawn[2]["d"]):
        assert ((x - cx) ** 2 + (y - cy) ** 2) ** 0.5 == pytest.approx(radius_px, abs=0.02)


def test_station_charts_show_curvature_z_and_profile_against_their_limits(page, example):
    route, checks, summary = example
    open_view(page)
    # Curvature: ±1/R_min lines at 1000 / 413.973 1/km; z: ±comfort limit; the labels say the values.
    expect(page.locator("#alignment-curvature")).to_contain_text(f"±{1000 / checks.criteria.min_radius:.3f} 1/km")
    expect(page.locator("#alignment-curvature")).to_contain_text(f"R_min = {checks.criteria.min_radius:.1f} m")
    assert page.locator("#alignment-curvature [data-role=curvature-limit]").count() == 2
    assert page.locator("#alignment-z [data-role=comfort-limit]").count() == 2
    expect(page.locator("#alignment-z")).to_contain_text(f"max |z| = {checks.max_abs_z:.3f} m/s³")
    # The curvature path of the arc of PI 0 lies at κ = 1000 / R (1/km): its y equals that of the limit line
    # scaled by R_min / R.
    ys = page.eval_on_selector_all("#alignment-curvature [data-role=curvature-limit]",
                                   "els => els.map(e => Number(e.getAttribute('y1')))")
    zero = (ys[0] + ys[1]) / 2
    arc_y = [y for _, y in path_points(page.get_attribute("#alignment-curvature path.element-line[data-index='2']", "d"))]
    expected = zero + (ys[0] - zero) * (1000 / summary["elements"][2]["radius"]) / (1000 / checks.criteria.min_radius)
    assert arc_y == pytest.approx([expected] * len(arc_y), abs=0.02)
    # Profile: the VPIs inside the route and the vertical curves with their K values.
    vpis = [v for v in summary["profile"]["vpis"] if v["station"] <= summary["end_station"]]
    assert page.locator("#alignment-profile path.vpi-mark").count() == len(vpis)
    for curve in summary["profile"]["curves"]:
        expect(page.locator("#alignment-profile")).to_contain_text(f"K = {curve['k']:.1f} m/%")
    expect(page.locator("#alignment-profile")).to_contain_text("+1.200 %")


# ----------------------------------------------------------------- checks
def test_radius_below_minimum_fails_and_its_violation_is_highlighted(page, example_mapping):
    open_view(page)
    page.fill('#alignment-form [data-field="pi[0].radius"]', "300")
    assert ready(page) == "ready"
    expect(page.locator("#alignment-status")).to_have_text("FAIL")

    mapping = copy.deepcopy(example_mapping)
    mapping["pi"][0]["radius"] = 300
    route, checks, summary = layout(mapping)
    assert not checks.passed
    rows = page.locator(".violation-row")
    expect(rows).to_have_count(len(checks.violations))
    [violation] = [v for v in checks.violations if v.check == "minimum_radius"]
    row = page.locator('.violation-row[data-check="minimum_radius"]')
    expect(row).to_contain_text(violation.message)
    assert float(row.get_attribute("data-start-station")) == pytest.approx(violation.start_station, abs=TOL)
    assert float(row.get_attribute("data-end-station")) == pytest.approx(violation.end_station, abs=TOL)

    row.click()
    expect(row).to_have_attribute("aria-pressed", "true")
    highlight = page.locator("#alignment-plan path.highlight")
    expect(highlight).to_have_count(1)
    assert float(highlight.get_attribute("data-start-station")) == pytest.approx(violation.start_station, abs=TOL)
    assert float(highlight.get_attribute("data-end-station")) == pytest.approx(violation.end_station, abs=TOL)
    # The highlight runs along the route from the violation's first station to its last.
    to_px = plan_transform(page, summary)
    points = path_points(highlight.get_attribute("d"))
    for (x, y), station in ((points[0], violation.start_station), (points[-1], violation.end_station)):
        ex, ey = to_px(*route.horizontal.point(station))
        assert (x, y) == pytest.approx((ex, ey), abs=0.05)
    for chart in ("alignment-curvature", "alignment-z", "alignment-profile"):
        band = page.locator(f"#{chart} rect.highlight-band")
        expect(band).to_have_count(1)
        assert float(band.get_attribute("data-start-station")) == pytest.approx(violation.start_station, abs=TOL)

    # By keyboard: the comfort violation of the exit transition, chosen with Enter, replaces it.
    [comfort] = [v for v in checks.violations if v.check == "comfort" and v.element == 3]
    other = page.locator(f'.violation-row[data-check="comfort"][data-start-station="{comfort.start_station!r}"]')
    assert other.get_attribute("role") == "button" and other.get_attribute("tabindex") == "0"
    other.focus()
    page.keyboard.press("Enter")
    expect(other).to_have_attribute("aria-pressed", "true")
    expect(row).to_have_attribute("aria-pressed", "false")
    assert float(highlight.get_attribute("data-end-station")) == pytest.approx(comfort.end_station, abs=TOL)
    page.keyboard.press("Space")  # again: the highlight goes
    expect(highlight).to_have_count(0)


def test_choosing_a_violation_scrolls_the_plan_into_view(page):
    open_view(page)
    page.fill('#alignment-form [data-field="pi[0].radius"]', "300")
    expect(page.locator("#alignment-status")).to_have_text("FAIL")
    page.set_viewport_size({"width": 1400, "height": 420})
    # The page scrolled to its end (the tables), the row focused without scrolling: then Enter on it.
    page.evaluate("window.scrollTo(0, document.documentElement.scrollHeight)")
    plan = page.locator("#alignment-plan")
    expect(plan).not_to_be_in_viewport()
    page.locator(".violation-row").last.evaluate("e => e.focus({preventScroll: true})")
    page.keyboard.press("Enter")
    expect(plan).to_be_in_viewport()


# ----------------------------------------------------------------- errors
def test_bad_value_is_explained_next_to_its_input_and_the_drawing_stays(page):
    open_view(page)
    before = elements_drawn(page)
    radius = page.locator('#alignment-form [data-field="pi[0].radius"]')
    radius.fill("-5")
    assert ready(page) == "invalid"
    _, message = assert_field_error(page, "pi[0].radius", "pi[0].radius = -5 must be a finite number > 0 in m",
                                    **ALIGNMENT_FORM)
    # The last valid drawing stays, greyed.
    assert elements_drawn(page) == before
    expect(page.locator(".al-charts")).to_have_class(re.compile(r"\bstale\b"))
    expect(page.locator("#alignment-status")).to_have_text("PASS")

    # A missing value: the message names the key, next to the same input.
    radius.fill("")
    assert ready(page) == "invalid"
    assert_field_error(page, "pi[0].radius", "missing key 'radius' in pi[0]", exact=False, **ALIGNMENT_FORM)

    # A layout that cannot be made: the server names the radius (its field), so the message is next to it,
    # with PI 0 outlined.  (A field no input holds goes to the general box: test_an_error_of_a_whole_pi_….)
    radius.fill("5000")
    assert ready(page) == "invalid"
    assert_field_error(page, "pi[0].radius", "pi[0] (E ", exact=False, **ALIGNMENT_FORM)
    expect(message).to_contain_text("use a smaller radius than 5000 m")
    expect(page.locator('#alignment-form tbody[data-pi="0"]')).to_have_class(re.compile(r"\brow-invalid\b"))

    radius.fill("650")
    assert ready(page) == "ready"
    expect(page.locator("#alignment-error")).to_be_hidden()
    expect(page.locator(".al-charts")).not_to_have_class(re.compile(r"\bstale\b"))
    assert elements_drawn(page) == before


@pytest.mark.parametrize("field, value, text", [
    ("speed_kmh", "fast", 'speed_kmh = "fast" is a string; give a number in km/h'),
    ("pi[0].entry.length", "0", "pi[0].entry.length = 0 must be a finite number > 0 in m"),
    ("profile.vpi[2].elevation", "x", 'profile.vpi[2].elevation = "x" is a string; give a number in m'),
    ("start_station", "1+00", 'start_station = "1+00" is not a station'),
])
def test_each_field_error_lands_next_to_its_input(page, field, value, text):
    open_view(page)
    page.fill(f'#alignment-form [data-field="{field}"]', value)
    assert ready(page) == "invalid"
    assert_field_error(page, field, text, exact=False, **ALIGNMENT_FORM)


# ---------------------------------------------------------- editing, state
def test_reload_reopens_the_edited_spec(page):
    open_view(page)
    page.fill('#alignment-form [data-field="pi[0].radius"]', "700")
    page.fill('#alignment-form [data-field="speed_kmh"]', "90")
    page.select_option('#alignment-form [data-field="pi[2].entry.case"]', "d")
    page.uncheck('#alignment-form tbody[data-pi="0"] [data-structural="pi-exit"]')  # exit = same as entry ...
    page.check('#alignment-form tbody[data-pi="0"] [data-structural="pi-exit"]')    # ... and back: exit removed
    page.click('#alignment-form [data-action="vpi-insert"][data-index="1"]')
    assert ready(page) == "ready"
    before = inputs(page)
    assert before["pi[0].radius"] == "700" and before["speed_kmh"] == "90"
    assert "pi[0].exit.length" not in before
    assert before["profile.vpi[2].station"] == "3250"  # midway between 2+500 and 4+000
    page.reload()
    assert ready(page) == "ready"
    assert inputs(page) == before
    page.goto("about:blank")
    page.go_back()
    assert ready(page) == "ready"
    assert inputs(page) == before


def state(value) -> str:
    """A value as the page keeps it in the URL hash: URL-safe base64 of its JSON, without padding."""
    return base64.urlsafe_b64encode(json.dumps(value).encode("utf-8")).decode("ascii").rstrip("=")


def hash_spec(page):
    """The alignment spec in the page's URL hash, decoded here."""
    text = parse_qs(urlparse(page.url).fragment)["alignment"][0]
    return json.loads(base64.urlsafe_b64decode(text + "=" * (-len(text) % 4)))


def test_url_hash_holds_exactly_the_edited_spec(page, example_mapping):
    open_view(page)
    assert hash_spec(page) == example_mapping  # the example, as easement reads the file
    page.fill('#alignment-form [data-field="pi[2].radius"]', "820")
    page.fill('#alignment-form [data-field="profile.vpi[1].station"]', "2+450.5")
    page.fill('#alignment-form [data-field="pi[0].exit.shape"]', "0.55")
    assert ready(page) == "ready"
    expected = copy.deepcopy(example_mapping)
    expected["pi"][2]["radius"] = 820
    expected["profile"]["vpi"][1]["station"] = "2+450.5"
    expected["pi"][0]["exit"]["shape"] = 0.55
    assert hash_spec(page) == expected


def test_a_link_with_an_invalid_spec_opens_with_its_error_then_draws_when_fixed(page):
    spec = {"name": "link", "speed_kmh": -3, "e_max": 0.07, "f_max": 0.13,
            "start": {"easting": 0, "northing": 0}, "end": {"easting": 800, "northing": 300}}
    page.goto(f"/#view=alignment&alignment={state(spec)}")
    assert ready(page) == "invalid"
    assert_field_error(page, "speed_kmh", "speed_kmh = -3 must be a finite number > 0 in km/h", **ALIGNMENT_FORM)
    expect(page.locator("#alignment-status")).to_have_text("—")
    assert inputs(page)["name"] == "link"
    page.fill('#alignment-form [data-field="speed_kmh"]', "80")
    assert ready(page) == "ready"
    expect(page.locator("#alignment-status")).to_have_text("PASS")
    spec["speed_kmh"] = 80
    _, _, summary = layout(spec)
    [drawn] = elements_drawn(page)
    assert drawn["kind"] == "line"
    assert drawn["end"] == pytest.approx(summary["end_station"], abs=TOL)  # 854.400 m = √(800² + 300²)


def test_pi_type_change_relays_the_route(page, example_mapping):
    open_view(page)
    page.select_option('#alignment-form [data-field="pi[0].type"]', "arc")
    assert ready(page) == "ready"
    mapping = copy.deepcopy(example_mapping)
    mapping["pi"][0] = {"easting": 432000.0, "northing": 4581400.0, "type": "arc", "radius": 650.0}
    route, checks, summary = layout(mapping)
    drawn = elements_drawn(page)
    assert [e["kind"] for e in drawn] == drawn_kinds(route)
    for d, e in zip(drawn, summary["elements"]):
        assert d["start"] == pytest.approx(e["start_station"], abs=TOL)
    # Line to arc is only G1: two continuity violations, and the z chart marks the jumps of κ.
    expect(page.locator("#alignment-status")).to_have_text("FAIL")
    expect(page.locator('.violation-row[data-check="continuity"]')).to_have_count(
        sum(v.check == "continuity" for v in checks.violations))
    assert page.locator("#alignment-z line.jump-line").count() == 2
    page.locator('.violation-row[data-check="continuity"]').first.click()
    expect(page.locator("#alignment-plan circle.highlight")).to_have_count(1)
    # Back to a transition–arc–transition: the entry and exit come back as they were.
    page.select_option('#alignment-form [data-field="pi[0].type"]', "transition-arc-transition")
    assert ready(page) == "ready"
    assert inputs(page)["pi[0].entry.length"] == "110"
    assert inputs(page)["pi[0].exit.case"] == "d"
    expect(page.locator("#alignment-status")).to_have_text("PASS")
    # A general transition given its tangent lengths: t1 and t2 are those of the last layout.
    page.select_option('#alignment-form tbody[data-pi="1"] [data-structural="pi-solve"]', "tangents")
    assert ready(page) == "ready"
    _, _, example_summary = layout(example_mapping)
    ts, st = [k for k in example_summary["key_points"] if k["pi"] == 1][::2]
    t1 = ((ts["easting"] - 433200) ** 2 + (ts["northing"] - 4581350) ** 2) ** 0.5
    assert float(inputs(page)["pi[1].t1"]) == pytest.approx(t1, abs=1e-3)
    expect(page.locator("#alignment-status")).to_have_text("PASS")


def test_add_move_and_remove_pis(page, example_mapping):
    open_view(page)
    count = len(example_mapping["pi"])
    page.click('#alignment-form [data-action="add-pi"]')
    assert ready(page) in ("ready", "invalid")
    values = inputs(page)
    # The new PI: off the middle of the last leg (PI 2 → end) by 8 % of its length, to the left.
    a, b = example_mapping["pi"][-1], example_mapping["end"]
    de, dn = b["easting"] - a["easting"], b["northing"] - a["northing"]
    assert float(values[f"pi[{count}].easting"]) == round((a["easting"] + b["easting"]) / 2 - 0.08 * dn)
    assert float(values[f"pi[{count}].northing"]) == round((a["northing"] + b["northing"]) / 2 + 0.08 * de)
    assert values[f"pi[{count}].type"] == "arc"
    # Down and up again: the same spec; remove: the example again.
    page.click('#alignment-form [data-action="pi-down"][data-index="0"]')
    assert inputs(page)["pi[1].radius"] == "650"
    page.click('#alignment-form [data-action="pi-up"][data-index="1"]')
    assert inputs(page)["pi[0].radius"] == "650"
    page.click(f'#alignment-form [data-action="pi-remove"][data-index="{count}"]')
    assert ready(page) == "ready"
    expect(page.locator("#alignment-status")).to_have_text("PASS")
    assert len(elements_drawn(page)) == 11


def test_every_control_has_a_name(page):
    open_view(page)
    nameless = page.eval_on_selector_all(
        "#alignment-form input, #alignment-form select, #alignment-form button",
        """els => els.filter(e => !(e.labels && e.labels.length) && !e.getAttribute('aria-label')
                                 && !(e.tagName === 'BUTTON' && e.textContent.trim()))
                     .map(e => e.outerHTML)""")
    assert nameless == []


def test_tablet_width_has_no_horizontal_scroll(browser, live_server):
    context = browser.new_context(viewport={"width": 1024, "height": 768}, base_url=live_server)
    try:
        page = context.new_page()
        open_view(page)
        assert page.evaluate("document.documentElement.scrollWidth") <= 1024
        width = page.eval_on_selector("#alignment-plan", "e => e.getBoundingClientRect().width")
        assert width > 500
        # The charts are drawn at their screen size: their tick labels keep their CSS size (11 px).
        assert page.eval_on_selector("#alignment-plan", "e => e.viewBox.baseVal.width") == pytest.approx(width, abs=1)
    finally:
        context.close()


# ------------------------------------------------------------------ files
def test_export_csv_is_easements_setting_out_table(page, example, tmp_path):
    route, _, summary = example
    open_view(page)
    with page.expect_download() as info:
        page.click('#alignment-exports [data-format="csv"]')
    got = Path(info.value.path()).read_bytes()
    assert info.value.suggested_filename == "Road_at_100_km_h.csv"
    expected = tmp_path / "road.csv"
    write_alignment_csv(expected, route, interval=20.0)
    assert got == expected.read_bytes()
    rows = list(csv.DictReader(io.StringIO(got.decode("utf-8"))))
    assert float(rows[0]["station_m"]) == pytest.approx(summary["start_station"], abs=1e-6)
    assert float(rows[-1]["station_m"]) == pytest.approx(summary["end_station"], abs=1e-6)
    expect(page.locator("#alignment-export-status")).to_have_text("Saved Road_at_100_km_h.csv.")


def test_save_toml_and_open_it_again(page, example_mapping, tmp_path):
    open_view(page)
    page.fill('#alignment-form [data-field="name"]', "Bypass")
    page.fill('#alignment-form [data-field="pi[1].min_radius"]', "1200")
    assert ready(page) == "ready"
    with page.expect_download() as info:
        page.click("#alignment-form >> text=Save TOML")
    saved = tomllib.loads(Path(info.value.path()).read_text("utf-8"))
    expected = copy.deepcopy(example_mapping)
    expected["name"] = "Bypass"
    expected["pi"][1]["min_radius"] = 1200
    assert saved == expected

    page.click("#alignment-form >> text=Load example")
    assert ready(page) == "ready"
    assert inputs(page)["name"] == "Road at 100 km/h"
    path = tmp_path / "bypass.toml"
    path.write_text(Path(info.value.path()).read_text("utf-8"), "utf-8")
    with page.expect_file_chooser() as chooser:
        page.click("#alignment-form >> text=Open…")
    chooser.value.set_files(str(path))
    # The file is read asynchronously: once it is opened, its layout is on its way.
    expect(page.locator("#alignment-file-status")).to_have_text("Opened bypass.toml.")
    assert ready(page) == "ready"
    assert inputs(page)["name"] == "Bypass"
    assert inputs(page)["pi[1].min_radius"] == "1200"


def test_opening_a_design_spec_says_so(page):
    open_view(page)
    with page.expect_file_chooser() as chooser:
        page.click("#alignment-form >> text=Open…")
    chooser.value.set_files(str(DESIGN_EXAMPLE))
    expect(page.locator("#alignment-file-status")).to_contain_text("case_c.toml is a design spec")
    assert inputs(page)["name"] == "Road at 100 km/h"  # the alignment is left as it was


def download(page, selector: str) -> tuple[str, bytes]:
    # 120 s, not Playwright's 30: a route's figure takes about 1.3 s of CPU, 10 s at load 10 on two cores.
    with page.expect_download(timeout=120_000) as info:
        page.click(selector)
    return info.value.suggested_filename, Path(info.value.path()).read_bytes()


def test_exports_are_read_back_by_other_readers(page, example, tmp_path):
    route, _, summary = example
    open_view(page)
    kinds = [e["kind"] for e in summary["elements"]]

    # JSON: easement's own route summary, to the last bit.
    name, data = download(page, '#alignment-exports [data-format="json"]')
    assert name == "Road_at_100_km_h.json"
    assert json.loads(data) == json.loads(json.dumps(summary))

    # LandXML: one alignment with its stations, a Line per line and a Curve per arc.
    name, data = download(page, '#alignment-exports [data-format="landxml"]')
    assert name == "Road_at_100_km_h.xml"
    ns = {"l": "http://www.landxml.org/schema/LandXML-1.2"}
    alignment = ElementTree.fromstring(data).find(".//l:Alignment", ns)
    assert float(alignment.get("staStart")) == pytest.approx(summary["start_station"], abs=TOL)
    assert float(alignment.get("length")) == pytest.approx(summary["length"], abs=TOL)
    tags = [child.tag.split("}")[1] for child in alignment.find("l:CoordGeom", ns)]
    assert tags == [{"line": "Line", "arc": "Curve", "transition": "IrregularLine"}[k] for k in kinds]

    # DXF (with a profile: a zip of the plan and the profile drawing), read by ezdxf.
    ezdxf = pytest.importorskip("ezdxf")
    name, data = download(page, '#alignment-exports [data-format="dxf"]')
    assert name == "Road_at_100_km_h.dxf.zip"
    with zipfile.ZipFile(io.BytesIO(data)) as archive:
        assert sorted(archive.namelist()) == ["Road_at_100_km_h.dxf", "Road_at_100_km_h_profile.dxf"]
        plan = ezdxf.read(io.StringIO(archive.read("Road_at_100_km_h.dxf").decode("utf-8")))
    entities = list(plan.modelspace())
    assert sum(e.dxftype() == "LINE" for e in entities) == kinds.count("line")
    assert sum(e.dxftype() == "SPLINE" for e in entities) == kinds.count("transition")
    radii = sorted(e.dxf.radius for e in entities if e.dxftype() == "ARC")
    assert radii == pytest.approx(sorted(abs(e["radius"]) for e in summary["elements"] if e["kind"] == "arc"))

    # IFC 4.3, read by ifcopenshell.
    ifcopenshell = pytest.importorskip("ifcopenshell")
    name, data = download(page, '#alignment-exports [data-format="ifc"]')
    assert name == "Road_at_100_km_h.ifc"
    (tmp_path / name).write_bytes(data)
    [ifc_alignment] = ifcopenshell.open(str(tmp_path / name)).by_type("IfcAlignment")
    assert ifc_alignment.Name == "Road at 100 km/h"

    # The figure as SVG and PNG.
    name, data = download(page, '#alignment-exports [data-format="svg"]')
    assert name == "Road_at_100_km_h.svg" and ElementTree.fromstring(data).tag == "{http://www.w3.org/2000/svg}svg"
    name, data = download(page, '#alignment-exports [data-format="png"]')
    assert name == "Road_at_100_km_h.png" and data[:8] == b"\x89PNG\r\n\x1a\n"


def test_export_of_an_invalid_spec_says_why(page):
    open_view(page)
    page.fill('#alignment-form [data-field="e_max"]', "2")
    assert ready(page) == "invalid"
    page.click('#alignment-exports [data-format="csv"]')
    expect(page.locator("#alignment-export-status")).to_have_text(
        "e_max = 2 must be a fraction in (-1, 1), e.g. 0.07 for 7 %")
    page.fill("#alignment-csv-interval", "0")
    page.fill('#alignment-form [data-field="e_max"]', "0.07")
    assert ready(page) == "ready"
    page.click('#alignment-exports [data-format="csv"]')
    expect(page.locator("#alignment-export-status")).to_contain_text("interval")


def test_save_json_and_copy_link(page, example_mapping, live_server):
    open_view(page)
    name, data = download(page, "#alignment-form >> text=Save JSON")
    assert name == "Road_at_100_km_h.json"
    assert json.loads(data) == example_mapping
    page.context.grant_permissions(["clipboard-read", "clipboard-write"], origin=live_server)
    page.click("#alignment-form >> text=Copy link")
    expect(page.locator("#alignment-file-status")).to_have_text("A link to this alignment is on the clipboard.")
    assert page.evaluate("navigator.clipboard.readText()") == page.url


def test_hovering_the_plan_reads_out_the_route_there(page, example):
    route, _, summary = example
    open_view(page)
    # The middle sample of the arc of PI 0, in screen coordinates.
    x, y = page.eval_on_selector("#alignment-plan path.element[data-index='2']", """e => {
        const d = e.getAttribute("d").match(/[ML][-\\d.]+,[-\\d.]+/g);
        const [u, v] = d[d.length >> 1].slice(1).split(",").map(Number);
        const p = e.ownerSVGElement.createSVGPoint(); p.x = u; p.y = v;
        const q = p.matrixTransform(e.ownerSVGElement.getScreenCTM());
        return [q.x, q.y]; }""")
    page.mouse.move(x, y)
    tooltip = page.locator("#tooltip")
    expect(tooltip).to_be_visible()
    radius = summary["elements"][2]["radius"]
    expect(tooltip).to_contain_text(f"R = −{abs(radius):.1f} m")  # a right-hand curve: negative
    expect(tooltip).to_contain_text(f"κ = −{1000 / abs(radius):.4f} 1/km")
    expect(tooltip).to_contain_text("circular arc, element 2")
    # The cursor is on every station chart too, at the same station.
    assert page.locator("#alignment-curvature line.cursor-line").count() == 1
    assert page.locator("#alignment-z line.cursor-line").count() == 1
    page.mouse.move(5, 5)
    expect(tooltip).to_be_hidden()


# ------------------------------------------------------------ plan zoom and pan
class PlanView:
    """The plan's view as drawn: its domain (map m), its frame (viewBox px) and the svg's screen transform."""

    def __init__(self, page):
        view = page.eval_on_selector("#alignment-plan", """el => {
            const f = el.querySelector("rect.frame"), m = el.getScreenCTM();
            return {domain: el.dataset.domain, frame: ["x", "y", "width", "height"].map(k => Number(f.getAttribute(k))),
                    ctm: [m.a, m.d, m.e, m.f]}; }""")
        self.text = view["domain"]
        self.x0, self.x1, self.y0, self.y1 = map(float, view["domain"].split())
        self.fx, self.fy, self.fw, self.fh = view["frame"]
        self.a, self.d, self.e, self.f = view["ctm"]
        self.scale = (self.x1 - self.x0) / self.fw  # m per viewBox px
        self.screen_scale = self.scale / self.a  # m per screen px

    @property
    def width(self) -> float:
        return self.x1 - self.x0

    @property
    def centre(self) -> tuple[float, float]:
        return (self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2

    def to_screen(self, easting: float, northing: float) -> tuple[float, float]:
        u = self.fx + (easting - self.x0) / (self.x1 - self.x0) * self.fw
        v = self.fy + (self.y1 - northing) / (self.y1 - self.y0) * self.fh
        return self.e + self.a * u, self.f + self.d * v

    def to_map(self, x: float, y: float) -> tuple[float, float]:
        u, v = (x - self.e) / self.a, (y - self.f) / self.d
        return (self.x0 + (u - self.fx) / self.fw * (self.x1 - self.x0),
                self.y1 - (v - self.fy) / self.fh * (self.y1 - self.y0))

    def inside(self, easting: float, northing: float, margin_px: float = 0.0) -> bool:
        m = margin_px * self.scale
        return self.x0 + m <= easting <= self.x1 - m and self.y0 + m <= northing <= self.y1 - m


def settled(page):
    """Wait two animation frames: the plan, redrawn at the next frame after a view change, is drawn."""
    page.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")


def next_view(page, old: PlanView) -> PlanView:
    """The plan's view once it is drawn anew (its domain differs from old's) and no more redraws are pending."""
    page.wait_for_function("d => document.querySelector('#alignment-plan').dataset.domain !== d", arg=old.text)
    settled(page)
    return PlanView(page)


def view_width(page, width: float) -> PlanView:
    """The plan's view once its domain is `width` m wide (to 1e-9 relative)."""
    page.wait_for_function("""w => { const d = document.querySelector('#alignment-plan').dataset.domain
        .split(' ').map(Number); return Math.abs(d[1] - d[0] - w) <= 1e-9 * w; }""", arg=width)
    return PlanView(page)


def key_point_screen(page, view: PlanView, label: str) -> tuple[float, float]:
    cx, cy = page.eval_on_selector(f"#alignment-plan circle.key-point[data-label='{label}']",
                                   "e => [Number(e.getAttribute('cx')), Number(e.getAttribute('cy'))]")
    return view.e + view.a * cx, view.f + view.d * cy


def assert_true_to_scale(view: PlanView):
    assert (view.y1 - view.y0) / view.fh == pytest.approx(view.scale, rel=1e-9)


def test_fitted_plan_holds_the_whole_route_with_room_for_labels(page, example):
    route, _, summary = example
    open_view(page)
    view = PlanView(page)
    assert_true_to_scale(view)
    # Every drawn point of every element (read back from its path) is inside the view ...
    for element in elements_drawn(page):
        for u, v in path_points(element["d"]):
            assert view.inside(*view.to_map(view.e + view.a * u, view.f + view.d * v))
    # ... and so is the route itself, sampled by easement every 5 m, at least 60 px inside the frame (room for the
    # labels); the fit is tight: in x or in y the route spans the frame less its 64 px of room on each side.
    stations = [summary["start_station"] + 5 * i for i in range(int(summary["length"] // 5))] + [summary["end_station"]]
    points = [route.horizontal.point(s) for s in stations]
    pis = [(pi.easting, pi.northing) for pi in route.horizontal.pis]
    for e, n in points + pis:
        assert view.inside(e, n, margin_px=60)
    span_x = max(p[0] for p in points + pis) - min(p[0] for p in points + pis)
    span_y = max(p[1] for p in points + pis) - min(p[1] for p in points + pis)
    assert max(span_x / (view.fw - 128), span_y / (view.fh - 128)) == pytest.approx(view.scale, rel=0.01)
    # The scale bar is a round length: 1, 2 or 5 × 10^k m, about 110 px or less.
    label = page.text_content("#alignment-plan g.scale text")
    metres = float(label.removesuffix(" m"))
    mantissa = metres / 10 ** math.floor(math.log10(metres))
    assert mantissa in (1, 2, 5) and 50 <= metres / view.scale <= 110


def test_wheel_zooms_about_the_pointer_and_keeps_the_plan_true_to_scale(page, example):
    _, _, summary = example
    open_view(page)
    before = PlanView(page)
    [sc] = [k for k in summary["key_points"] if k["label"] == "SC" and k["pi"] == 0]
    # The pointer at the SC marker, on whole px (the browser's wheel events carry whole-px client coordinates).
    x, y = map(round, key_point_screen(page, before, "SC"))
    assert before.to_map(x, y) == pytest.approx((sc["easting"], sc["northing"]), abs=before.screen_scale)
    scroll = page.evaluate("window.scrollY")
    page.mouse.move(x, y)
    page.mouse.wheel(0, -300)
    after = next_view(page, before)
    # 300 px of wheel halve the view; the page does not scroll under it.
    assert after.width == pytest.approx(before.width / 2, rel=1e-9)
    assert page.evaluate("window.scrollY") == scroll
    assert_true_to_scale(after)
    # The map point that was under the pointer still is (to 0.1 px); the SC next to it is twice as far off it.
    sx, sy = after.to_screen(*before.to_map(x, y))
    assert abs(sx - x) <= 0.1 and abs(sy - y) <= 0.1
    u, v = before.to_screen(sc["easting"], sc["northing"])
    assert after.to_screen(sc["easting"], sc["northing"]) == pytest.approx((x + 2 * (u - x), y + 2 * (v - y)), abs=0.1)
    # The drawn SC marker moved with the view.
    assert key_point_screen(page, after, "SC") == pytest.approx(after.to_screen(sc["easting"], sc["northing"]), abs=0.1)
    # Zooming out again (wheel down) by the same amount gives the fitted view back.
    page.mouse.wheel(0, 300)
    again = next_view(page, after)
    for a, b in zip((again.x0, again.x1, again.y0, again.y1), (before.x0, before.x1, before.y0, before.y1)):
        assert a == pytest.approx(b, abs=1e-6 * before.width)
    # A trackpad sends many small wheel events per frame, before the plan is drawn anew, while the pointer moves:
    # each zooms about the map point under the pointer in the view left by the one before (here two pinch
    # steps, ctrlKey, of −30 px: 2^0.3 each, 40 px apart).
    page.evaluate("""([x, y]) => { const el = document.querySelector('#alignment-plan');
        for (const [u, v] of [[x, y], [x + 40, y + 20]]) el.dispatchEvent(new WheelEvent('wheel', {clientX: u,
            clientY: v, deltaY: -30, ctrlKey: true, bubbles: true, cancelable: true})); }""", [x, y])
    pinched = next_view(page, again)
    (cx, cy), scale = again.centre, again.scale
    for u, v in ((x, y), (x + 40, y + 20)):
        pu = cx + ((u - again.e) / again.a - again.fx - again.fw / 2) * scale
        pv = cy - ((v - again.f) / again.d - again.fy - again.fh / 2) * scale
        t = 2 ** -0.3
        cx, cy, scale = pu + (cx - pu) * t, pv + (cy - pv) * t, scale * t
    assert pinched.scale == pytest.approx(scale, rel=1e-9)
    assert pinched.centre == pytest.approx((cx, cy), abs=0.01 * scale)


def test_dragging_the_plan_pans_by_the_dragged_pixels(page):
    open_view(page)
    fitted = PlanView(page)
    page.click("#alignment-view button[aria-label='Zoom in on the plan']")
    before = view_width(page, fitted.width / 1.5)
    assert before.centre == pytest.approx(fitted.centre, abs=1e-6)
    x = round(before.e + before.a * (before.fx + 0.4 * before.fw))
    y = round(before.f + before.d * (before.fy + 0.5 * before.fh))
    dx, dy = 150, -70
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + dx, y + dy, steps=8)
    page.mouse.up()
    after = next_view(page, before)
    # The map moved with the pointer: what was under it at the start is under it at the end (within 1 px),
    # and the domain shifted by the dragged px × m per px, the scale unchanged.
    sx, sy = after.to_screen(*before.to_map(x, y))
    assert abs(sx - (x + dx)) <= 0.1 and abs(sy - (y + dy)) <= 0.1
    assert after.x0 - before.x0 == pytest.approx(-dx * before.screen_scale, abs=0.1 * before.screen_scale)
    assert after.y0 - before.y0 == pytest.approx(dy * before.screen_scale, abs=0.1 * before.screen_scale)
    assert after.width == pytest.approx(before.width, rel=1e-12)
    assert_true_to_scale(after)
    # Hovering after the drag reads out the route again.
    page.mouse.move(*key_point_screen(page, after, "SC"))
    expect(page.locator("#tooltip")).to_be_visible()


def test_edits_keep_the_zoomed_view_until_fit(page):
    open_view(page)
    fitted = PlanView(page)
    x, y = key_point_screen(page, fitted, "CS")
    page.mouse.move(x, y)
    page.mouse.wheel(0, -600)
    zoomed = next_view(page, fitted)
    assert zoomed.width == pytest.approx(fitted.width / 4, rel=1e-9)
    arc = page.get_attribute("#alignment-plan path.element[data-index='2']", "d")
    page.fill('#alignment-form [data-field="pi[0].radius"]', "700")
    assert ready(page) == "ready"
    page.wait_for_function("d => document.querySelector(\"#alignment-plan path.element[data-index='2']\")"
                           ".getAttribute('d') !== d", arg=arc)
    kept = PlanView(page)
    assert (kept.x0, kept.x1, kept.y0, kept.y1) == pytest.approx((zoomed.x0, zoomed.x1, zoomed.y0, zoomed.y1),
                                                                 abs=1e-6)
    # "fit" shows the whole route again (PI 0's arc stays inside the tangent polygon: the same extent).
    page.click("#alignment-view button[aria-label='Show the whole route']")
    back = next_view(page, kept)
    assert (back.x0, back.x1, back.y0, back.y1) == pytest.approx((fitted.x0, fitted.x1, fitted.y0, fitted.y1),
                                                                 abs=1e-6)


def test_choosing_a_violation_zooms_the_plan_to_it(page, example_mapping):
    open_view(page)
    page.fill('#alignment-form [data-field="pi[0].radius"]', "300")
    expect(page.locator("#alignment-status")).to_have_text("FAIL")
    fitted = PlanView(page)
    mapping = copy.deepcopy(example_mapping)
    mapping["pi"][0]["radius"] = 300
    route, checks, _ = layout(mapping)
    [violation] = [v for v in checks.violations if v.check == "minimum_radius"]
    ends = route.horizontal.point([violation.start_station, violation.end_station])
    page.click('.violation-row[data-check="minimum_radius"]')
    view = next_view(page, fitted)
    assert view.width < fitted.width / 2
    assert_true_to_scale(view)
    # Both ends of the violating arc are in the view, clear of its edges, and the arc fills a good part of it.
    for e, n in ends:
        assert view.inside(e, n, margin_px=40)
    (e0, n0), (e1, n1) = ends
    assert max(abs(e1 - e0) / view.width, abs(n1 - n0) / (view.y1 - view.y0)) > 0.25
    # The highlight is drawn on the zoomed plan: its ends are those points on the screen (within 1 px).
    d = page.get_attribute("#alignment-plan path.highlight", "d")
    first, last = path_points(d)[0], path_points(d)[-1]
    for (u, v), (e, n) in zip((first, last), ends):
        assert (view.e + view.a * u, view.f + view.d * v) == pytest.approx(view.to_screen(e, n), abs=1)
    page.click("#alignment-view button[aria-label='Show the whole route']")
    back = next_view(page, view)
    assert (back.x0, back.x1, back.y0, back.y1) == pytest.approx((fitted.x0, fitted.x1, fitted.y0, fitted.y1),
                                                                 abs=1e-6)


def test_plan_zoom_by_keyboard_and_its_limits(page):
    open_view(page)
    fitted = PlanView(page)
    plan = page.locator("#alignment-plan")
    assert plan.get_attribute("tabindex") == "0"
    plan.focus()
    page.keyboard.press("+")
    view = view_width(page, fitted.width / 1.5)
    assert view.centre == pytest.approx(fitted.centre, abs=1e-6)
    # The arrow keys pan by 10 % of the view: right shows more of the east, up more of the north.
    page.keyboard.press("ArrowRight")
    moved = next_view(page, view)
    assert moved.x0 - view.x0 == pytest.approx(0.1 * view.width, rel=1e-9)
    assert moved.y0 == pytest.approx(view.y0, abs=1e-9 * view.width)
    page.keyboard.press("ArrowUp")
    up = next_view(page, moved)
    assert up.y0 - moved.y0 == pytest.approx(0.1 * (moved.y1 - moved.y0), rel=1e-9)
    page.keyboard.press("0")
    back = next_view(page, up)
    assert back.text == fitted.text
    # Out at most to 4 × the fitted view, in at most to 0.01 m per px; Home fits again.
    for _ in range(6):
        page.keyboard.press("-")
    widest = view_width(page, 4 * fitted.width)
    assert_true_to_scale(widest)
    for _ in range(30):
        page.keyboard.press("=")
    deepest = view_width(page, 0.01 * fitted.fw)
    assert deepest.scale == pytest.approx(0.01, rel=1e-9)
    # At that zoom the scale bar still reads a round length (1 m), and the labels in view are drawn.
    expect(page.locator("#alignment-plan g.scale text").first).to_have_text("1 m")
    page.keyboard.press("Home")
    assert view_width(page, fitted.width).text == fitted.text
    # The zoom buttons are buttons: Enter on "−" zooms out about the centre.
    page.focus("#alignment-view button[aria-label='Zoom out of the plan']")
    page.keyboard.press("Enter")
    out = view_width(page, fitted.width * 1.5)
    assert out.centre == pytest.approx(fitted.centre, abs=1e-6)


# ------------------------------------------------------------ what a newcomer sees
@pytest.mark.parametrize("width, height", [(1400, 900), (1024, 768)])
def test_every_column_of_the_tables_is_shown(new_page, example, width, height):
    """The check tables (transition lengths, vertical curves) and the others: no column cut, no hidden scroll."""
    route, _, summary = example
    page = new_page(width, height)
    open_view(page)
    page.locator("#alignment-tables").scroll_into_view_if_needed()
    tables = page.eval_on_selector_all("#alignment-tables .card", """cards => cards.map(card => {
        const box = card.querySelector(".table-scroll"), r = box.getBoundingClientRect();
        return {title: card.querySelector("h2").textContent, scroll: box.scrollWidth, client: box.clientWidth,
                right: r.right, heads: [...card.querySelectorAll("th")].map(th => ({
                    text: th.textContent, scroll: th.scrollWidth, client: th.clientWidth,
                    right: th.getBoundingClientRect().right}))};
    })""")
    titles = [t["title"] for t in tables]
    assert "Transition lengths (Shortt: L ≥ v³ / (R z_limit))" in titles and "Vertical curves" in titles
    for t in tables:
        assert t["scroll"] <= t["client"], t["title"]  # the table fits its card: nothing to scroll to
        for th in t["heads"]:
            assert th["scroll"] <= th["client"] and th["right"] <= t["right"] + 0.5, (t["title"], th["text"])
    heads = {t["title"].split(" (")[0]: [th["text"] for th in t["heads"]] for t in tables}
    assert heads["Transition lengths"][-1] == "L min (m)"
    assert heads["Vertical curves"][-2:] == ["A (%)", "K (m/%)"]
    # The two last columns of the vertical curves hold easement's A = g_out - g_in (%) and K = L / |A| (m/%).
    shown = page.eval_on_selector_all("#alignment-tables .card", """cards => cards
        .filter(c => c.querySelector("h2").textContent === "Vertical curves")
        .flatMap(c => [...c.querySelectorAll("tbody tr")].map(r => [...r.cells].slice(-2).map(d => d.textContent)))""")
    curves = summary["profile"]["curves"]
    assert len(shown) == len(curves) == 2
    for (a, k), c in zip(shown, curves):
        assert float(a.replace("\u2212", "-")) == pytest.approx(c["grade_out_percent"] - c["grade_in_percent"], abs=5e-4)
        assert float(k) == pytest.approx(c["length"] / abs(c["grade_out_percent"] - c["grade_in_percent"]), abs=0.05)


def test_a_tablet_shows_the_checks_and_the_plan_on_its_first_screen(new_page, example):
    route, _, summary = example
    page = new_page(800, 1000)
    open_view(page)
    screen = page.viewport_size
    for selector in ("#alignment-status", "#alignment-plan"):
        box = page.locator(selector).bounding_box()
        assert box["y"] >= 0 and box["y"] + box["height"] <= screen["height"], selector
        assert box["x"] >= 0 and box["x"] + box["width"] <= screen["width"], selector
    assert page.locator("#alignment-plan").bounding_box()["height"] > 200
    expect(page.locator("#alignment-status")).to_have_text("PASS")
    # The plan is drawn at its screen width, whole: the first and the last key point inside its frame.
    plan = page.locator("#alignment-plan").bounding_box()
    labels = page.eval_on_selector_all("#alignment-plan circle.key-point", """els => els.map(e => {
        const r = e.getBoundingClientRect(); return [e.dataset.label, r.x + r.width / 2, r.y + r.height / 2]; })""")
    assert [labels[0][0], labels[-1][0]] == [summary["key_points"][0]["label"], summary["key_points"][-1]["label"]]
    for _, x, y in (labels[0], labels[-1]):
        assert plan["x"] < x < plan["x"] + plan["width"] and plan["y"] < y < plan["y"] + plan["height"]
    assert page.evaluate("document.documentElement.scrollWidth") <= 800
    assert page.console_errors == []


IFC_501 = "ifc export needs ifcopenshell, which is not installed on this server: pip install 'easement[ifc]'"


def test_an_export_the_server_cannot_write_is_a_disabled_button_naming_its_extra(new_page,
                                                                                  server_without_ifcopenshell):
    page = new_page(1400, 900, base_url=server_without_ifcopenshell)
    open_view(page)
    button = page.locator("#alignment-exports button[data-format='ifc']")
    expect(button).to_be_disabled()
    assert button.text_content() == "IFC — not on this server"
    assert "pip install 'easement[ifc]'" in button.get_attribute("title")
    assert page.locator("#alignment-exports button.unavailable").count() == 1
    assert page.locator("#alignment-exports button:disabled").count() == 1
    assert [e for e in page.console_errors if "501" in e] == []


def _all_available(route):
    """Answer GET /api/formats as the server does, but with every format available."""
    response = route.fetch()
    route.fulfill(response=response, json=[{**f, "available": True} for f in response.json()])


def test_an_export_the_server_answers_501_for_says_so_at_its_button(new_page, server_without_ifcopenshell):
    page = new_page(1400, 900, base_url=server_without_ifcopenshell)
    page.route("**/api/formats", _all_available)
    open_view(page)
    button = page.locator("#alignment-exports button[data-format='ifc']")
    button.click()
    status = page.locator("#alignment-export-status.warn")
    status.wait_for()
    assert status.text_content() == IFC_501
    screen = {"x": 0, "y": 0, **page.viewport_size}
    for box in (status.bounding_box(), button.bounding_box()):
        assert box["x"] >= 0 and box["y"] >= 0 and box["x"] + box["width"] <= screen["width"] \
            and box["y"] + box["height"] <= screen["height"]
    buttons = page.locator("#alignment-exports").bounding_box()
    gap = status.bounding_box()["y"] - (buttons["y"] + buttons["height"])
    assert 0 <= gap < 60  # just below the rows of buttons
    assert button.text_content() == "IFC — not on this server" and button.get_attribute("title") == IFC_501
    assert page.locator("#alignment-exports button.unavailable").count() == 1
    assert [e for e in page.console_errors if "501" not in e] == []


# ----------------------------------------------------------- errors by their field
def _answer_422(field, message):
    """A route handler that answers POST /api/alignment with the server's 422 shape naming `field`."""
    body = {"detail": [{"loc": ["body", "spec"], "msg": message, "type": "value_error"}], "message": message,
            "field": field}
    return lambda route: route.fulfill(status=422, json=body)


@pytest.mark.parametrize("field, row", [
    ("pi[1].min_radius", 'tbody[data-pi="1"]'),               # a PI's own input
    ("pi[2].entry.length", 'tbody[data-pi="2"]'),             # nested in a PI's transition
    ("profile.vpi[1].station", 'tbody[data-vpi="1"]'),        # a VPI's
    ("start.northing", None),
])
def test_an_error_lands_by_its_field_not_by_its_words(page, field, row):
    """The message names no field: the page places it by the answer's field, and outlines the row it is in."""
    open_view(page)
    page.route("**/api/alignment", _answer_422(field, "this value is not right"))
    page.fill('#alignment-form [data-field="name"]', "Another name")
    assert ready(page) == "invalid"
    assert_field_error(page, field, "this value is not right", **ALIGNMENT_FORM)
    outlined = page.eval_on_selector_all("#alignment-form .row-invalid", "els => els.length")
    if row:
        expect(page.locator(f"#alignment-form {row}")).to_have_class(re.compile(r"\brow-invalid\b"))
        assert outlined == 1
    else:
        assert outlined == 0


def test_an_error_of_a_whole_pi_goes_above_the_form_with_its_row_outlined(page):
    open_view(page)
    page.route("**/api/alignment", _answer_422("pi[1]", "this PI cannot be laid out"))
    page.fill('#alignment-form [data-field="name"]', "Another name")
    assert ready(page) == "invalid"
    expect(page.locator("#alignment-error")).to_have_text("this PI cannot be laid out")
    expect(page.locator('#alignment-form tbody[data-pi="1"]')).to_have_class(re.compile(r"\brow-invalid\b"))
    assert page.locator("#alignment-form .field-error:not(:empty)").count() == 0


def test_a_decimal_comma_and_a_true_minus_are_numbers(page, example_mapping):
    """As in the designer: "650,5" is 650.5 and "−3" is -3, in the spec sent and kept in the URL."""
    open_view(page)
    page.fill('#alignment-form [data-field="pi[0].radius"]', "650,5")
    page.fill('#alignment-form [data-field="profile.vpi[1].elevation"]', "\u22123,25")
    page.fill('#alignment-form [data-field="profile.vpi[2].station"]', "4+000,5")
    assert ready(page) == "ready"
    expected = copy.deepcopy(example_mapping)
    expected["pi"][0]["radius"] = 650.5
    expected["profile"]["vpi"][1]["elevation"] = -3.25
    expected["profile"]["vpi"][2]["station"] = "4+000.5"
    assert hash_spec(page) == expected
    _, _, summary = layout(expected)
    arcs = [e for e in summary["elements"] if e["kind"] == "arc" and e["pi"] == 0]
    assert abs(arcs[0]["radius"]) == pytest.approx(650.5)
    assert [e["end"] for e in elements_drawn(page)] == pytest.approx([e["end_station"] for e in summary["elements"]],
                                                                     abs=TOL)


# ------------------------------------------------------------ the charts' text alternative
def test_each_chart_has_a_data_table_of_the_layouts_values(page, live_server):
    """The plan's and the station charts' data tables: headed with units, and their numbers are POST
    /api/alignment's for the page's spec (to the 8 significant digits shown)."""
    import numpy as np

    open_view(page)
    answer = post_json(live_server, "/api/alignment", {"spec": hash_spec(page), "samples": 48})
    elements = answer["drawing"]["elements"]
    stations = np.concatenate([e["stations"] for e in elements])
    column = lambda key: np.concatenate([e[key] for e in elements])  # noqa: E731
    close = {"rtol": 1e-7, "atol": 1e-12}
    tables = {chart: chart_data(page, chart) for chart in
              ("alignment-plan", "alignment-curvature", "alignment-z", "alignment-profile")}
    want = {
        "alignment-plan": (["station (m)", "easting (m)", "northing (m)"],
                           np.column_stack([stations, np.concatenate([e["points"] for e in elements])])),
        "alignment-curvature": (["station (m)", "κ (1/km)"], np.column_stack([stations, 1000 * column("curvature")])),
        "alignment-z": (["station (m)", "z (m/s³)"], np.column_stack([stations, column("z")])),
        "alignment-profile": (["station (m)", "elevation (m)"],
                              np.column_stack([answer["drawing"]["profile"]["stations"],
                                               answer["drawing"]["profile"]["elevations"]])),
    }
    for chart, (headings, values) in want.items():
        shown = tables[chart]["samples"]
        assert shown["headings"] == headings, chart
        np.testing.assert_allclose(np.array(shown["rows"], dtype=float), values, **close, err_msg=chart)
        assert f"{len(values)} stations drawn" in tables[chart]["summary"], chart

    # The marks: the key points on the plan, the limits and max |z|, the VPIs.
    plan = {row[0]: row[1:] for row in tables["alignment-plan"]["marks"]["rows"]}
    assert tables["alignment-plan"]["marks"]["headings"] == ["point", "station (m)", "easting (m)", "northing (m)"]
    for k in answer["key_points"]:
        assert k["label"] in plan
    first = answer["key_points"][0]
    np.testing.assert_allclose(plan[first["label"]], [first["station"], first["easting"], first["northing"]], **close)
    kappa = tables["alignment-curvature"]["marks"]["rows"]
    assert kappa[0] == ["+1/R_min", None, pytest.approx(1000 / answer["checks"]["criteria"]["min_radius"], rel=1e-7)]
    z = {row[0]: row[1:] for row in tables["alignment-z"]["marks"]["rows"]}
    assert z["comfort limit"][1] == -answer["checks"]["criteria"]["comfort_limit"]
    assert abs(z["max |z|"][1]) == pytest.approx(answer["checks"]["max_abs_z"], rel=1e-7)
    vpis = [row for row in tables["alignment-profile"]["marks"]["rows"] if row[0].startswith("VPI")]
    assert [row[1:3] for row in vpis] == [[pytest.approx(v["station"], rel=1e-7),
                                          pytest.approx(v["elevation"], rel=1e-7)] for v in answer["profile"]["vpis"]]
    assert tables["alignment-profile"]["marks"]["headings"] == ["point", "station (m)", "elevation (m)", "grade out (%)"]
    grades = answer["profile"]["grades_percent"]
    assert [row[3] for row in vpis] == [pytest.approx(g, rel=1e-7) for g in grades] + [None]


def test_the_comfort_limit_placeholder_is_the_servers_default(page):
    """An empty comfort limit gets GET /api/limits' default, which the input shows as its placeholder."""
    from easement import units

    open_view(page)
    comfort = page.locator('#alignment-form [data-field="comfort_limit"]')
    expect(comfort).to_have_attribute("placeholder", str(units.DEFAULT_COMFORT_LIMIT))
    other = page.context.new_page()
    try:
        def answer(route):
            limits = route.fetch().json()
            route.fulfill(json={**limits, "defaults": {**limits["defaults"], "comfort_limit": 0.45}})

        other.route("**/api/limits", answer)
        open_view(other)
        expect(other.locator('#alignment-form [data-field="comfort_limit"]')).to_have_attribute("placeholder", "0.45")
    finally:
        other.close()
