"""The transition designer in a real browser (headless Chromium through Playwright).

What the page draws is checked against the paper's Table 4 (``data/paper.json``)
and against :func:`easement.construct.design` run here; the DXF it downloads is
read back with ezdxf.
"""

from __future__ import annotations

import base64
import json
import math
import re
import time
from pathlib import Path

import numpy as np
import pytest

from easement.conditions import Conditions, EndCondition
from easement.construct import design
from easement.reference import load, parse_entry

from .conftest import assert_field_error, chart_data, expect, post_json

pytestmark = pytest.mark.filterwarnings("ignore::ResourceWarning")

PAPER = load()["examples"]["c"]
DESIGN_FORM = {"form": "#design-form", "general": "#design-error"}  # where assert_field_error looks
DELTA_C = PAPER["delta"]


def _wait_drawn(page, after: int = 0) -> int:
    """Wait until the designer has drawn a design newer than revision ``after``; return its revision."""
    page.wait_for_function(f"Number(document.querySelector('#designer-view').dataset.revision || 0) > {after}")
    return int(page.eval_on_selector("#designer-view", "el => el.dataset.revision"))


def _revision(page) -> int:
    return int(page.eval_on_selector("#designer-view", "el => el.dataset.revision || 0"))


def _drawn_points(page, form: str) -> np.ndarray:
    """The control points drawn for ``form``, in metres, from the markers' data attributes."""
    points = page.eval_on_selector_all(
        f"#curve-chart circle.control-point[data-form='{form}']",
        "els => els.map(e => [Number(e.dataset.x), Number(e.dataset.y)])",
    )
    return np.array(points, dtype=float)


def _wait_points(page, form: str, want: np.ndarray, seconds: float = 30.0) -> None:
    """Wait (up to ``seconds``) until the control points drawn for ``form`` are ``want``: several edits send several
    requests, and the last answer may come after the first is drawn (later still on a loaded machine).  The
    assertion that follows says what differs if they never are."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        got = _drawn_points(page, form)
        if got.shape == want.shape and np.allclose(got, want, rtol=1e-12, atol=1e-9):
            return
        page.wait_for_timeout(50)


def _case_c(form: str, end_angle: float = 0.0, delta: float = DELTA_C):
    start = EndCondition(y=0.0, angle=math.degrees(math.atan(1 / 3)), curvature=-1 / 995.0)
    end = EndCondition(y=0.0, angle=end_angle, curvature=1 / 497.5)
    return design(Conditions(delta, start, end), form)


def _assert_table4(points: np.ndarray, form: str) -> None:
    """Drawn ordinates (and B-spline abscissae) against Table 4: exact entries to 1e-12, printed ones to a unit
    of their last digit."""
    table = PAPER[form]
    assert points.shape == (len(table["ordinates"]), 2)
    columns = [("ordinates", points[:, 1])]
    if "abscissae" in table:
        columns.append(("abscissae", points[:, 0]))
    for key, values in columns:
        for text, value in zip(table[key], values / DELTA_C):
            assert parse_entry(text).agrees(value), (key, text, value)


def test_case_c_control_points_match_table4(page):
    page.goto("/")
    _wait_drawn(page)
    assert page.input_value("#case") == "c"
    bezier = _drawn_points(page, "bezier")
    _assert_table4(bezier, "bezier")
    np.testing.assert_allclose(bezier, _case_c("bezier").control_points, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(bezier[:, 0], np.arange(6) * DELTA_C / 5, rtol=1e-12)

    revision = _revision(page)
    page.check("input[name='form'][value='bspline']")
    _wait_drawn(page, revision)
    bspline = _drawn_points(page, "bspline")
    _assert_table4(bspline, "bspline")
    np.testing.assert_allclose(bspline, _case_c("bspline").control_points, rtol=1e-12, atol=1e-9)
    # The numbers card shows the same points, to 4 decimals.
    cells = page.eval_on_selector_all("table.control-points[data-form='bspline'] tbody tr",
                                      "rows => rows.map(r => [...r.cells].slice(1, 3).map(c => c.textContent))")
    shown = np.array([[float(v.replace("\u2212", "-")) for v in row] for row in cells])
    np.testing.assert_allclose(shown, bspline, atol=5e-5)


def test_set_conditions_by_typing(page):
    """Choose 'custom' and type the case c conditions: the same curve as the preset."""
    page.goto("/")
    revision = _wait_drawn(page)
    page.select_option("#case", "")
    revision = _wait_drawn(page, revision)
    for name, value in (("delta", "559"), ("start.y", "0"), ("start.angle", "18.43494882292201"),
                        ("start.radius", "-995"), ("end.y", "0"), ("end.angle", "0"), ("end.radius", "497.5")):
        page.fill(f"[data-field='{name}']", value)
    page.wait_for_function(
        "document.querySelectorAll('#curve-chart circle.control-point[data-form=bezier]').length === 6")
    _wait_drawn(page, revision)
    _wait_points(page, "bezier", _case_c("bezier").control_points)
    np.testing.assert_allclose(_drawn_points(page, "bezier"), _case_c("bezier").control_points, rtol=1e-12,
                               atol=1e-9)


def test_dragging_the_end_handle_changes_the_design(page):
    page.goto("/")
    revision = _wait_drawn(page)
    before = _drawn_points(page, "bezier")
    path_before = page.get_attribute("#curve-chart path.curve", "d")
    box = page.locator("#end-angle-handle").bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x, y - 25, steps=5)
    page.mouse.move(x, y - 50, steps=5)
    page.mouse.up()
    page.wait_for_timeout(400)
    _wait_drawn(page, revision)
    angle = float(page.input_value("[data-field='end.angle']"))
    assert 1.0 < angle < 89.5  # dragged up: the end tangent turns counter-clockwise
    after = _drawn_points(page, "bezier")
    assert page.get_attribute("#curve-chart path.curve", "d") != path_before
    assert not np.allclose(after, before)
    page.wait_for_function(
        f"Math.abs(Number(document.querySelector('#end-angle-handle').getAttribute('aria-valuenow')) - {angle}) < 1e-3")
    np.testing.assert_allclose(_drawn_points(page, "bezier"), _case_c("bezier", end_angle=angle).control_points,
                               rtol=1e-12, atol=1e-9)


def test_dragging_the_delta_handle_and_the_keyboard(page):
    page.goto("/")
    revision = _wait_drawn(page)
    box = page.locator("#delta-handle").bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x - 60, y, steps=6)
    page.mouse.up()
    page.wait_for_timeout(400)
    revision = _wait_drawn(page, revision)
    delta = float(page.input_value("#delta"))
    assert delta < DELTA_C - 10
    page.wait_for_function(f"Math.abs(Number(document.querySelector('#delta-handle').getAttribute('aria-valuenow')) "
                           f"- {delta}) < 1e-6")
    np.testing.assert_allclose(_drawn_points(page, "bezier"), _case_c("bezier", delta=delta).control_points,
                               rtol=1e-12, atol=1e-9)

    # Keyboard: the focused start handle turns by 0.1 degree per arrow key.
    start = float(page.input_value("[data-field='start.angle']"))
    page.focus("#start-angle-handle")
    page.keyboard.press("ArrowUp")
    page.wait_for_timeout(300)
    _wait_drawn(page, revision)
    assert float(page.input_value("[data-field='start.angle']")) == pytest.approx(start + 0.1, abs=1e-6)


def test_an_error_is_shown_next_to_its_field_and_the_figure_stays(page):
    page.goto("/")
    _wait_drawn(page)
    before = _drawn_points(page, "bezier")
    page.fill("[data-field='start.angle']", "95")
    page.wait_for_function("Number(document.querySelector('#designer-view').dataset.errors || 0) > 0")
    assert_field_error(page, "start.angle", re.compile(r"^start\.angle = 95 .*between -90 and 90"), **DESIGN_FORM)
    np.testing.assert_array_equal(_drawn_points(page, "bezier"), before)  # the last valid figure stays
    assert "stale" in page.get_attribute("#curve-chart", "class")

    # A condition set that does not fix the curve: the message names the degree.
    page.fill("[data-field='start.angle']", "18.43494882292201")
    page.fill("#degree", "3")
    assert_field_error(page, "degree", "degree = 3", exact=False, **DESIGN_FORM)
    page.fill("#degree", "")
    page.wait_for_function("document.querySelector('[data-error-for=degree]').textContent === ''")
    page.wait_for_function("!document.querySelector('#curve-chart').classList.contains('stale')")


def test_dxf_export_reads_back_with_ezdxf(page, tmp_path):
    ezdxf = pytest.importorskip("ezdxf")
    page.goto("/")
    _wait_drawn(page)
    with page.expect_download() as info:
        page.click("#design-exports button[data-format='dxf']")
    download = info.value
    assert download.suggested_filename == "transition.dxf"
    target = tmp_path / "transition.dxf"
    download.save_as(target)
    doc = ezdxf.readfile(target)
    splines = doc.modelspace().query("SPLINE")
    assert len(splines) == 1
    spline = splines[0]
    curve = _case_c("bezier")
    assert spline.dxf.degree == curve.degree
    np.testing.assert_allclose(np.array(spline.control_points)[:, :2], curve.control_points, rtol=1e-15, atol=1e-9)


def test_a_shared_url_reopens_the_same_design(page, browser, live_server):
    page.goto("/")
    revision = _wait_drawn(page)
    page.check("input[name='form'][value='bspline']")
    revision = _wait_drawn(page, revision)
    page.fill("#delta", "600")
    page.check("#compare")
    page.wait_for_function("document.querySelectorAll('#curve-chart circle.control-point[data-form=bezier]').length")
    page.wait_for_timeout(300)
    url = page.url
    assert "#design=" in url
    shown = _drawn_points(page, "bspline")
    np.testing.assert_allclose(shown, _case_c("bspline", delta=600.0).control_points, rtol=1e-12, atol=1e-9)

    other = browser.new_context(viewport={"width": 1400, "height": 900}).new_page()
    try:
        other.goto(url)
        _wait_drawn(other)
        assert other.input_value("#delta") == "600"
        assert other.is_checked("input[name='form'][value='bspline']") and other.is_checked("#compare")
        np.testing.assert_array_equal(_drawn_points(other, "bspline"), shown)
        assert len(_drawn_points(other, "bezier")) == 6  # the overlay of the other form is back too
    finally:
        other.context.close()


def test_tablet_width_has_no_horizontal_scroll(browser, live_server):
    context = browser.new_context(viewport={"width": 1024, "height": 768}, base_url=live_server)
    try:
        page = context.new_page()
        page.goto("/")
        _wait_drawn(page)
        width = page.evaluate("document.documentElement.scrollWidth")
        assert width <= 1024
    finally:
        context.close()


def test_custom_keeps_the_curve_and_open_save_round_trip(page, tmp_path):
    import tomllib

    page.goto("/")
    revision = _wait_drawn(page)
    before = _drawn_points(page, "bezier")
    page.select_option("#case", "")  # custom: the case's fixed values become ordinary conditions
    revision = _wait_drawn(page, revision)
    np.testing.assert_array_equal(_drawn_points(page, "bezier"), before)
    assert page.input_value("[data-field='start.y']") == "0" and not page.is_disabled("[data-field='start.y']")

    # Save TOML: the file reads back (tomllib) to the spec on the page, and designs the same curve.
    with page.expect_download() as info:
        page.click("#save-toml")
    saved = tmp_path / info.value.suggested_filename
    info.value.save_as(saved)
    assert saved.name == "transition.toml"
    spec = tomllib.loads(saved.read_text())
    assert spec["delta"] == DELTA_C and spec["start"]["radius"] == -995 and "case" not in spec
    from easement.io.spec import load_spec
    np.testing.assert_allclose(load_spec(saved).design().control_points, before, rtol=1e-12, atol=1e-9)

    # Open a JSON spec from disk: the form and the drawing follow it.
    other = tmp_path / "other.json"
    other.write_text('{"form": "bspline", "delta": 400, "start": {"y": 0, "angle": 10, "radius": "inf"},'
                     ' "end": {"y": 20, "angle": 0, "radius": 800}}')
    with page.expect_file_chooser() as chooser:
        page.click("#open-spec")
    chooser.value.set_files(str(other))
    _wait_drawn(page, revision)
    page.wait_for_function("document.querySelector('#delta').value === '400'")
    want = load_spec(other).design()
    _wait_points(page, "bspline", want.control_points)
    np.testing.assert_allclose(_drawn_points(page, "bspline"), want.control_points, rtol=1e-12, atol=1e-9)
    assert page.is_checked("input[name='form'][value='bspline']")

    # An alignment spec opened here is refused in words, and the drawing stays.
    road = tmp_path / "road.toml"
    road.write_text((Path(__file__).resolve().parents[2] / "examples" / "road_100kmh.toml").read_text())
    with page.expect_file_chooser() as chooser:
        page.click("#open-spec")
    chooser.value.set_files(str(road))
    page.wait_for_function("!document.querySelector('#design-error').hidden")
    assert "road.toml is an alignment spec" in page.text_content("#design-error")
    np.testing.assert_allclose(_drawn_points(page, "bspline"), want.control_points, rtol=1e-12, atol=1e-9)


def test_the_page_and_the_api_docs_need_no_internet(page, live_server):
    """Every request that is not to the server is refused: the designer and /docs still work fully."""
    outside = []

    def gate(route):
        if route.request.url.startswith(live_server) or route.request.url.startswith("data:"):
            route.continue_()
        else:
            outside.append(route.request.url)
            route.abort()

    page.route("**/*", gate)
    page.goto("/")
    _wait_drawn(page)
    np.testing.assert_allclose(_drawn_points(page, "bezier"), _case_c("bezier").control_points, rtol=1e-12,
                               atol=1e-9)
    page.goto("/docs")
    page.wait_for_selector(".opblock-summary-path[data-path='/api/design']")
    assert "easement" in page.text_content(".title")
    assert outside == []


# ------------------------------------------------------------ what a newcomer sees
def _design_url(spec: dict, compare: bool = False) -> str:
    view = {"comb": True, "combScale": 0, "compare": compare, "equal": False}
    state = base64.urlsafe_b64encode(json.dumps({"spec": spec, "view": view}).encode()).decode().rstrip("=")
    return f"/#design={state}"


def _overlap(a: dict, b: dict) -> bool:
    """Whether two bounding boxes (Playwright's x, y, width, height in CSS px) share any area."""
    return (a["x"] < b["x"] + b["width"] and b["x"] < a["x"] + a["width"]
            and a["y"] < b["y"] + b["height"] and b["y"] < a["y"] + a["height"])


def _inside(box: dict, outer: dict) -> bool:
    return (box["x"] >= outer["x"] and box["y"] >= outer["y"] and box["x"] + box["width"] <= outer["x"] + outer["width"]
            and box["y"] + box["height"] <= outer["y"] + outer["height"])


def _viewport(page) -> dict:
    return {"x": 0, "y": 0, **page.viewport_size}


@pytest.mark.parametrize("width, height", [(1400, 900), (1024, 768)])
def test_the_legend_leaves_the_ends_and_the_handles_free(new_page, width, height):
    """Cases a–e as B-splines with the Bézier overlaid: the legend covers no handle and no control point."""
    from easement.web.service import case_specs

    specs = case_specs()
    for kase in "abcde":
        page = new_page(width, height)
        page.goto(_design_url({**specs[kase]["spec"], "form": "bspline"}, compare=True))
        _wait_drawn(page)
        page.wait_for_function("document.querySelectorAll('#curve-chart circle.control-point.other').length > 0")
        # The legend wherever the page draws it (before this fix: a box in the plot's top right corner).
        legend = page.locator("#curve-legend, #curve-chart g.legend").first.bounding_box()
        assert legend is not None and legend["width"] > 100
        marks = page.eval_on_selector_all(
            "#curve-chart .handle, #curve-chart circle.control-point",
            "els => els.map(e => { const r = e.getBoundingClientRect();"
            " return {id: e.id || e.getAttribute('class') + ' ' + e.dataset.index, x: r.x, y: r.y,"
            " width: r.width, height: r.height}; })")
        ids = {m["id"] for m in marks}
        assert "delta-handle" in ids  # the square at the end point
        if kase == "b":  # the end tangent is given, so it has its handle
            assert "end-angle-handle" in ids
        covered = [m["id"] for m in marks if _overlap(legend, m)]
        assert covered == [], (kase, width, covered)
        page.close()


def test_the_y_exaggeration_is_said_on_the_figure(page):
    """The note's factor is the ratio of the drawn scales (px per m in y / in x), read from the control points."""
    page.goto("/")
    revision = _wait_drawn(page)

    def drawn_ratio() -> float:
        points = page.eval_on_selector_all(
            "#curve-chart circle.control-point[data-form='bezier']",
            "els => els.map(e => [Number(e.dataset.x), Number(e.dataset.y), Number(e.getAttribute('cx')),"
            " Number(e.getAttribute('cy'))])")
        x, y, px, py = np.array(points).T
        sx = np.polyfit(x, px, 1)[0]  # px per m, from the markers' positions
        sy = -np.polyfit(y, py, 1)[0]
        return sy / sx

    note = page.locator("#curve-scale-note")
    assert note.is_visible() and _inside(note.bounding_box(), _viewport(page))
    match = re.fullmatch(r"y × ([\d.]+) \((exaggerated|compressed)\)", note.text_content())
    assert match, note.text_content()
    ratio = drawn_ratio()
    assert ratio > 1.5 and match[2] == "exaggerated"  # case c on a 1400 px page: y drawn about 2.3 times as large
    shown = float(match[1])
    assert abs(shown - ratio) <= 0.5 * 10 ** (math.floor(math.log10(ratio)) - 2) + 1e-12  # 3 significant digits

    # The switch is on the figure, in view; with it, the drawing is true to scale and says so.
    switch = page.locator("#equal-scale")
    assert _inside(switch.bounding_box(), page.locator("#curve-figure").bounding_box())
    assert _inside(switch.bounding_box(), _viewport(page))
    switch.check()
    _wait_drawn(page, revision)
    assert note.text_content() == "y × 1 (true to scale)"
    assert drawn_ratio() == pytest.approx(1.0, rel=1e-9)


def test_a_tablet_shows_the_figure_and_the_case_on_its_first_screen(new_page):
    page = new_page(800, 1000)
    page.goto("/")
    _wait_drawn(page)
    screen = _viewport(page)
    figure = page.locator("#curve-chart").bounding_box()
    assert figure["height"] > 250 and _inside(figure, screen)  # the whole curve chart, not only its top
    assert _inside(page.locator("#equal-scale").bounding_box(), screen)
    assert _inside(page.locator("#case").bounding_box(), screen)  # and the form begins below it
    assert page.evaluate("document.documentElement.scrollWidth") <= 800
    assert page.console_errors == []


IFC_501 = "ifc export needs ifcopenshell, which is not installed on this server: pip install 'easement[ifc]'"


def test_an_export_the_server_cannot_write_is_a_disabled_button_naming_its_extra(new_page,
                                                                                  server_without_ifcopenshell):
    """GET /api/formats says IFC is not available: its button is disabled, its title names the extra to install,
    and the page never asks for the file (no 501)."""
    page = new_page(1400, 900, base_url=server_without_ifcopenshell)
    page.goto("/")
    _wait_drawn(page)
    button = page.locator("#design-exports button[data-format='ifc']")
    assert button.is_disabled() and "unavailable" in button.get_attribute("class")
    assert button.text_content() == "IFC — not on this server"
    assert "pip install 'easement[ifc]'" in button.get_attribute("title")
    assert button.get_attribute("aria-description") == button.get_attribute("title")
    assert page.locator("#design-exports button.unavailable").count() == 1
    assert page.locator("#design-exports button:disabled").count() == 1
    # The Alignment view's IFC button says the same.
    page.click("#tab-alignment")
    page.wait_for_selector("#alignment-view[data-state=ready]", state="attached")
    other = page.locator("#alignment-exports button[data-format='ifc']")
    assert other.is_disabled() and other.text_content() == "IFC — not on this server"
    assert [e for e in page.console_errors if "501" in e] == []


def _all_available(route):
    """Answer GET /api/formats as the server does, but with every format available."""
    response = route.fetch()
    route.fulfill(response=response, json=[{**f, "available": True} for f in response.json()])


def test_an_export_the_server_answers_501_for_says_so_at_its_button(new_page, server_without_ifcopenshell):
    """A format the list calls available but the server cannot write (answered 501): said at its button, which
    is marked with the server's reason, on both views."""
    page = new_page(1400, 900, base_url=server_without_ifcopenshell)
    page.route("**/api/formats", _all_available)
    page.goto("/")
    _wait_drawn(page)
    button = page.locator("#design-exports button[data-format='ifc']")
    button.click()
    status = page.locator("#export-status.warn")
    status.wait_for()
    message = status.text_content()
    assert message == IFC_501
    screen, near, at = _viewport(page), status.bounding_box(), button.bounding_box()
    buttons = page.locator("#design-exports").bounding_box()
    assert _inside(near, screen) and _inside(at, screen)
    assert 0 <= near["y"] - (buttons["y"] + buttons["height"]) < 60  # just below the rows of buttons
    # The button says so, with the server's reason as its title; the other formats are untouched.
    assert "unavailable" in button.get_attribute("class")
    assert button.text_content() == "IFC — not on this server"
    assert button.get_attribute("title") == message
    assert page.locator("#design-exports button.unavailable").count() == 1
    assert [e for e in page.console_errors if "501" not in e] == []
    # The Alignment view learns it too: its IFC button is marked when it opens.
    page.click("#tab-alignment")
    page.wait_for_selector("#alignment-view[data-state=ready]", state="attached")
    assert page.locator("#alignment-exports button[data-format='ifc']").text_content() == "IFC — not on this server"


# ------------------------------------------------------------ the page's architecture
FORMATS = [  # a server's GET /api/formats, made up: one format unavailable, labels of its own
    {"name": "dxf", "kind": "curve", "suffixes": [".dxf"], "media_type": "image/vnd.dxf", "label": "DXF drawing",
     "extra": "easement[dxf]", "available": True},
    {"name": "ifc", "kind": "curve", "suffixes": [".ifc"], "media_type": "application/x-step", "label": "IFC model",
     "extra": "easement[ifc]", "available": False},
    {"name": "csv", "kind": "curve", "suffixes": [".csv"], "media_type": "text/csv", "label": "setting-out CSV",
     "extra": None, "available": True},
    {"name": "landxml", "kind": "route", "suffixes": [".xml"], "media_type": "application/xml", "label": "LandXML",
     "extra": None, "available": True},
    {"name": "ifc", "kind": "route", "suffixes": [".ifc"], "media_type": "application/x-step", "label": "IFC model",
     "extra": "easement[ifc]", "available": False},
]


def test_export_buttons_are_built_from_the_servers_format_list(page):
    page.route("**/api/formats", lambda route: route.fulfill(json=FORMATS))
    page.goto("/")
    _wait_drawn(page)
    buttons = page.eval_on_selector_all("#design-exports button", """els => els.map(e => [e.dataset.format,
        e.childNodes[0].textContent, e.disabled, e.title])""")
    assert [b[:3] for b in buttons] == [["dxf", "DXF drawing", False], ["ifc", "IFC model", True],
                                        ["csv", "setting-out CSV", False]]
    assert buttons[1][3] == ("IFC model is not available on this server: it needs easement[ifc] "
                             "(pip install 'easement[ifc]')")
    # An available one writes its file.
    with page.expect_download() as info:
        page.click("#design-exports button[data-format='csv']")
    assert info.value.suggested_filename == "transition.csv"
    expect(page.locator("#export-status")).to_have_text("Saved transition.csv.")
    # The Alignment view shows the route's formats of the same list.
    page.click("#tab-alignment")
    page.wait_for_selector("#alignment-view[data-state=ready]", state="attached")
    route = page.eval_on_selector_all("#alignment-exports button", "els => els.map(e => [e.dataset.format, e.disabled])")
    assert route == [["landxml", False], ["ifc", True]]


def test_export_buttons_are_the_registrys_formats(page):
    """Unrouted, the buttons are easement.io.formats' curve formats, in order, with their labels (PDF too)."""
    from easement.io.formats import formats

    page.goto("/")
    _wait_drawn(page)
    page.wait_for_selector("#design-exports button[data-format]")
    shown = page.eval_on_selector_all("#design-exports button",
                                      "els => els.map(e => [e.dataset.format, e.textContent])")
    assert shown == [[f.name, f.label] for f in formats("curve")]
    with page.expect_download() as info:
        page.click("#design-exports button[data-format='pdf']")
    assert info.value.suggested_filename == "transition.pdf"
    assert Path(info.value.path()).read_bytes()[:5] == b"%PDF-"


def _answer_422(field, message):
    """A route handler that answers POST /api/design with the server's 422 shape naming `field`."""
    body = {"detail": [{"loc": ["body", "spec"], "msg": message, "type": "value_error"}], "message": message,
            "field": field}
    return lambda route: route.fulfill(status=422, json=body)


@pytest.mark.parametrize("field, where", [
    ("end.angle", "end.angle"),            # a field shown by its own input
    ("start.curvature", "start.radius"),   # the spec's curvature is the radius input
    ("end.curvature_rate", "end.smooth"),  # ... and curvature_rate = 0 the smooth switch
    ("interior_knots", "interior_knots"),
])
def test_an_error_lands_by_its_field_not_by_its_words(page, field, where):
    """The message names no field at all: the page places it by the answer's field."""
    page.goto("/")
    _wait_drawn(page)
    page.select_option("#case", "")
    page.wait_for_function("!document.querySelector('[data-field=\"end.angle\"]').disabled")
    page.route("**/api/design", _answer_422(field, "this value is not right"))
    page.fill("#delta", "560")
    _, slot = assert_field_error(page, where, "this value is not right", **DESIGN_FORM)
    # A field no input shows goes above the form.
    page.route("**/api/design", _answer_422("place.bearing", "the bearing is not right"))
    page.fill("#delta", "561")
    expect(page.locator("#design-error")).to_have_text("the bearing is not right")
    expect(slot).to_have_text("")


def test_every_designer_input_names_its_error_slot_and_the_sliders_their_values(page):
    page.goto("/")
    _wait_drawn(page)
    page.select_option("#case", "")
    missing = page.eval_on_selector_all("#design-form [data-field]", """els => els.filter(e => {
        const slot = document.getElementById(e.getAttribute('aria-describedby'));
        return !slot || slot.dataset.errorFor !== e.dataset.field || slot.getAttribute('aria-live') !== 'polite';
    }).map(e => e.outerHTML)""")
    assert missing == []
    nameless = page.eval_on_selector_all("#design-form input, #design-form select", """els => els.filter(e =>
        !(e.labels && e.labels.length) && !e.getAttribute('aria-label')).map(e => e.outerHTML)""")
    assert nameless == []
    for handle in ("#end-angle-handle", "#delta-handle"):
        assert page.get_attribute(handle, "aria-valuemax") is not None
        assert page.get_attribute(handle, "aria-valuetext")
    assert page.get_attribute("#delta-handle", "aria-valuetext") == f"Δ = {float(page.input_value('#delta')):.3f} m"


def test_a_decimal_comma_and_a_true_minus_are_numbers(page):
    page.goto("/")
    revision = _wait_drawn(page)
    page.select_option("#case", "")
    revision = _wait_drawn(page, revision)
    page.fill("[data-field='start.radius']", "\u2212995")
    page.fill("#delta", "600,5")
    page.wait_for_function("Math.abs(Number(document.querySelector('#delta-handle').getAttribute('aria-valuenow'))"
                           " - 600.5) < 1e-9")
    np.testing.assert_allclose(_drawn_points(page, "bezier"), _case_c("bezier", delta=600.5).control_points,
                               rtol=1e-12, atol=1e-9)


# ------------------------------------------------------------ the server's defaults
_WITHOUT_SPEED = {"case": "c", "form": "bezier", "delta": DELTA_C,  # case c with no speed_kmh, no comfort_limit
                  "start": {"angle": 18.43494882292201, "radius": -995.0},
                  "end": {"y": 0.0, "angle": 0.0, "radius": 497.5}}
def test_the_form_starts_from_the_servers_defaults(page, live_server):
    """The speed and comfort fields start at GET /api/limits' defaults (easement.units'), and the angle handles
    stop at its max_angle_deg: the page has no numbers of its own."""
    from easement import units

    page.goto(_design_url(_WITHOUT_SPEED))  # a spec that names neither: the form shows what it will get
    _wait_drawn(page)
    defaults = json.loads(page.evaluate("fetch('/api/limits').then(r => r.text())"))["defaults"]
    assert float(page.input_value("#speed-kmh")) == defaults["speed_kmh"] == units.DEFAULT_SPEED_KMH
    assert float(page.input_value("#comfort-limit")) == defaults["comfort_limit"] == units.DEFAULT_COMFORT_LIMIT
    assert float(page.get_attribute("#end-angle-handle", "aria-valuemax")) == defaults["max_angle_deg"]
    assert float(page.get_attribute("#end-angle-handle", "aria-valuemin")) == -defaults["max_angle_deg"]


def test_the_form_follows_a_server_with_other_defaults(page):
    """Answered other defaults, the page shows those: it reads them, it does not only agree with them."""
    def other(route):
        answer = route.fetch().json()
        answer["defaults"] = {"speed_kmh": 80.0, "comfort_limit": 0.45, "max_angle_deg": 60.0}
        route.fulfill(json=answer)

    page.route("**/api/limits", other)
    page.goto(_design_url(_WITHOUT_SPEED))
    _wait_drawn(page)
    assert page.input_value("#speed-kmh") == "80" and page.input_value("#comfort-limit") == "0.45"
    assert page.get_attribute("#end-angle-handle", "aria-valuemax") == "60"
    revision = _revision(page)
    page.fill("[data-field='end.angle']", "59.5")
    _wait_drawn(page, revision)
    page.focus("#end-angle-handle")
    page.keyboard.press("Shift+ArrowUp")  # one degree up: held at the server's 60
    page.wait_for_function("document.querySelector('[data-field=\"end.angle\"]').value === '60'")


# ------------------------------------------------------------ the charts' text alternative
def _page_spec(page) -> dict:
    """The design spec the page holds (its URL hash), decoded here."""
    from urllib.parse import parse_qs, urlparse

    text = parse_qs(urlparse(page.url).fragment)["design"][0]
    return json.loads(base64.urlsafe_b64decode(text + "=" * (-len(text) % 4)))["spec"]


def test_each_chart_has_a_data_table_of_the_designs_values(page, live_server):
    """The curve and z charts' data tables: headed with units, and their numbers are POST /api/design's for the
    page's spec (to the 8 significant digits shown)."""
    page.goto("/")
    _wait_drawn(page)
    for chart in ("curve-chart", "z-chart"):  # collapsed until asked for, and named by the chart
        assert page.locator(f"#{chart}-data").get_attribute("open") is None
        assert page.locator(f"#{chart}-data summary").text_content().startswith("Data table: ")
    design = post_json(live_server, "/api/design", {"spec": _page_spec(page), "samples": 300})["designs"][0]
    samples, marks = design["samples"], design["marks"]
    close = {"rtol": 1e-7, "atol": 1e-300}

    curve = chart_data(page, "curve-chart")
    assert curve["samples"]["headings"] == ["x (m)", "y (m)", "κ (1/m)"]
    assert "300 points" in curve["summary"] and "6 control points" in curve["summary"]
    np.testing.assert_allclose(np.array(curve["samples"]["rows"]),
                               np.column_stack([samples["x"], samples["y"], samples["curvature"]]), **close)
    assert curve["marks"]["headings"] == ["point", "x (m)", "y (m)", "radius (m)"]
    rows = {row[0]: row[1:] for row in curve["marks"]["rows"]}
    for k, (x, y) in enumerate(design["control_points"]):
        np.testing.assert_allclose(rows[f"control point P{k}"][:2], [x, y], **close)
    assert len(marks["curvature_extrema"]) > 0
    for e in marks["curvature_extrema"]:
        x, y, radius = rows[f"curvature {e['kind']} E"]
        np.testing.assert_allclose([x, y, radius], [e["x"], e["y"], float(e["radius"])], **close)
    assert sum(label.startswith("inflection") for label in rows) == len(marks["inflections"])

    z = chart_data(page, "z-chart")
    assert z["samples"]["headings"] == ["x (m)", "z (m/s³)"]
    np.testing.assert_allclose(np.array(z["samples"]["rows"]), np.column_stack([samples["x"], samples["z"]]),
                               **close)
    assert z["marks"]["headings"] == ["point", "x (m)", "z (m/s³)"]
    peak = next(row for row in z["marks"]["rows"] if row[0] == "max |z|")
    np.testing.assert_allclose(peak[1:], [marks["max_abs_z"]["x"], marks["max_abs_z"]["z"]], **close)
    limits = [row[2] for row in z["marks"]["rows"] if row[0] == "comfort limit"]
    assert limits == [design["comfort_limit"], -design["comfort_limit"]]

    # An edit redraws the open table with the new design's numbers.
    revision = _revision(page)
    page.check("input[name='form'][value='bspline']")
    _wait_drawn(page, revision)
    expect(page.locator("#curve-chart-data")).to_have_attribute("data-rendered", "true")
    bspline = post_json(live_server, "/api/design", {"spec": _page_spec(page), "samples": 300})["designs"][0]
    assert bspline["form"] == "bspline"
    shown = chart_data(page, "curve-chart")["samples"]["rows"]
    np.testing.assert_allclose(np.array(shown)[:, 1], bspline["samples"]["y"], **close)
