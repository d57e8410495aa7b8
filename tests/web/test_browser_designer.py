"""The transition designer in a real browser (headless Chromium through Playwright).

What the page draws is checked against the paper's Table 4 (``data/paper.json``)
and against :func:`easement.construct.design` run here; the DXF it downloads is
read back with ezdxf.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from easement.conditions import Conditions, EndCondition
from easement.construct import design
from easement.reference import load, parse_entry

pytestmark = pytest.mark.filterwarnings("ignore::ResourceWarning")

PAPER = load()["examples"]["c"]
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
    page.wait_for_timeout(300)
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
    message = page.text_content("[data-error-for='start.angle']")
    assert "start.angle = 95" in message and "between -90 and 90" in message
    assert page.get_attribute("[data-field='start.angle']", "aria-invalid") == "true"
    np.testing.assert_array_equal(_drawn_points(page, "bezier"), before)  # the last valid figure stays
    assert "stale" in page.get_attribute("#curve-chart", "class")

    # A condition set that does not fix the curve: the message names the degree.
    page.fill("[data-field='start.angle']", "18.43494882292201")
    page.fill("#degree", "3")
    page.wait_for_function("document.querySelector('[data-error-for=degree]').textContent.length > 0")
    assert "degree = 3" in page.text_content("[data-error-for='degree']")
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
    page.wait_for_timeout(300)
    want = load_spec(other).design()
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
