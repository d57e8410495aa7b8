"""Fixtures of the web tests: a live easement server on a free port, and a headless Chromium page.

The browser tests drive Debian's ``chromium`` (``/usr/bin/chromium``, or
``EASEMENT_CHROMIUM``) through Playwright's ``executable_path``: Playwright's
own browser download does not work on these machines, and ``.ci/run``
installs the Debian package.  Where neither Playwright nor Chromium is
present the browser tests are skipped, except under ``EASEMENT_REQUIRE_ALL=1``
(set by ``.ci/run``; see ``tests/conftest.py``) or ``EASEMENT_REQUIRE_BROWSER=1``, where that is a failure.
"""

from __future__ import annotations

import os
import shutil
import socket
import sys
import tempfile
import threading
import time

import pytest

CHROMIUM_FLAGS = [
    "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--disable-dev-shm-usage",
]


def _chromium() -> str | None:
    return os.environ.get("EASEMENT_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")


def _listening() -> socket.socket:
    """A socket bound to a free port of 127.0.0.1 and listening, for a server to take: bound here and kept, no
    other process on the machine (another test run) can take the port before the server has it."""
    listening = socket.socket()
    listening.bind(("127.0.0.1", 0))
    listening.listen()
    return listening


def _warm_up(base: str) -> None:
    """Design the paper's case c once, so that the server's worker processes are running before a test waits
    (5 s) for its first answer."""
    import json
    import urllib.request

    with urllib.request.urlopen(f"{base}/api/cases", timeout=30) as answer:
        spec = json.load(answer)["c"]["spec"]
    request = urllib.request.Request(f"{base}/api/design", data=json.dumps({"spec": spec}).encode(),
                                     headers={"Content-Type": "application/json"})
    urllib.request.urlopen(request, timeout=60).close()


@pytest.fixture(scope="session")
def live_server():
    """Base URL (``http://127.0.0.1:PORT``) of an easement server running in a thread for the session.

    A request may take 600 s, not the default 10: a route's figure takes about 1.3 s of CPU, 10 s at load 10 on
    two cores, and the browser tests check the page, not the limit (``test_errors.py`` and ``test_workers.py`` do).
    """
    uvicorn = pytest.importorskip("uvicorn")
    from dataclasses import replace

    from easement.limits import LIMITS
    from easement.web.app import create_app

    listening = _listening()
    port = listening.getsockname()[1]
    server = uvicorn.Server(uvicorn.Config(create_app(replace(LIMITS, max_request_seconds=600.0)), host="127.0.0.1",
                                           port=port, log_level="warning"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [listening]}, daemon=True)
    thread.start()
    deadline = time.monotonic() + 120  # generous: a loaded machine
    while not server.started:
        if time.monotonic() > deadline or not thread.is_alive():
            raise RuntimeError("the test server did not start")
        time.sleep(0.05)
    _warm_up(f"http://127.0.0.1:{port}")
    yield f"http://127.0.0.1:{port}"
    server.should_exit = True
    thread.join(10)
    listening.close()


@pytest.fixture(scope="session")
def browser():
    """A headless Chromium driven by Playwright, for the session."""
    required = "1" in (os.environ.get("EASEMENT_REQUIRE_ALL"), os.environ.get("EASEMENT_REQUIRE_BROWSER"))
    try:
        from playwright.sync_api import sync_playwright
    except ModuleNotFoundError:
        if required:
            raise
        pytest.skip("playwright is not installed")
    executable = _chromium()
    if executable is None:
        if required:
            pytest.fail("EASEMENT_REQUIRE_ALL=1 (or EASEMENT_REQUIRE_BROWSER=1) but no chromium is installed "
                        "(apt-get install chromium)")
        pytest.skip("no chromium browser (apt-get install chromium)")
    with sync_playwright() as playwright:
        with tempfile.TemporaryDirectory(prefix="easement-chromium-"):
            browser = playwright.chromium.launch(executable_path=executable, args=CHROMIUM_FLAGS)
            yield browser
            browser.close()


_NO_IFCOPENSHELL = """\
# easement's browser tests: this server has no ifcopenshell (find_spec answers None, import fails).
import sys
sys.modules["ifcopenshell"] = None
"""

_SERVE = """\
import socket, sys, uvicorn
from easement.web.app import create_app
listening = socket.socket(fileno=int(sys.argv[1]))  # bound and listening: the test's, passed down
uvicorn.Server(uvicorn.Config(create_app(), log_level="warning")).run(sockets=[listening])
"""


@pytest.fixture(scope="session")
def server_without_ifcopenshell():
    """Base URL of an easement server, in its own process, that cannot write IFC: its exports answer 501.

    A ``sitecustomize`` module on its ``PYTHONPATH`` sets ``sys.modules["ifcopenshell"] = None`` in the
    server and in every process it starts (its workers), however they look for the library.
    """
    import subprocess
    import urllib.request

    with tempfile.TemporaryDirectory(prefix="easement-no-ifc-") as folder:
        with open(os.path.join(folder, "sitecustomize.py"), "w") as f:
            f.write(_NO_IFCOPENSHELL)
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (folder, env.get("PYTHONPATH")) if p)
        log_path = os.path.join(folder, "server.log")
        with _listening() as listening, open(log_path, "wb") as log:
            process = subprocess.Popen([sys.executable, "-c", _SERVE, str(listening.fileno())], env=env,
                                       stdout=subprocess.DEVNULL, stderr=log, pass_fds=[listening.fileno()])
            base = f"http://127.0.0.1:{listening.getsockname()[1]}"
        try:
            deadline = time.monotonic() + 120  # generous: importing easement under load takes seconds
            while True:
                try:
                    urllib.request.urlopen(f"{base}/api/limits", timeout=30).close()
                    break
                except OSError:
                    if time.monotonic() > deadline or process.poll() is not None:
                        with open(log_path, errors="replace") as log:
                            raise RuntimeError("the test server without ifcopenshell did not start: "
                                               + log.read()[-2000:]) from None
                    time.sleep(0.1)
            _warm_up(base)
            yield base
        finally:
            process.terminate()
            try:
                process.wait(10)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait(10)


@pytest.fixture
def new_page(browser, live_server):
    """A factory of pages of any viewport, ``new_page(width, height, base_url=live_server)``; an uncaught
    script error fails the test.

    Console errors are collected in ``page.console_errors`` (the browser logs every 4xx/5xx answer there, so
    a test that provokes one checks them itself).
    """
    contexts, errors = [], []

    def make(width: int = 1400, height: int = 900, base_url: str = live_server):
        context = browser.new_context(viewport={"width": width, "height": height}, accept_downloads=True,
                                      base_url=base_url)
        contexts.append(context)
        page = context.new_page()
        page.console_errors = []
        page.on("pageerror", lambda error: errors.append(str(error)))
        page.on("console", lambda m: page.console_errors.append(m.text) if m.type == "error" else None)
        return page

    yield make
    for context in contexts:
        context.close()
    assert not errors, f"the page raised errors: {errors}"


@pytest.fixture
def page(browser, live_server):
    """A fresh page (1400 × 900, downloads allowed) whose console errors fail the test."""
    context = browser.new_context(viewport={"width": 1400, "height": 900}, accept_downloads=True,
                                  base_url=live_server)
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda error: errors.append(str(error)))
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" and "422" not in m.text else None)
    yield page
    context.close()
    assert not errors, f"the page logged errors: {errors}"


# ------------------------------------------------------------ helpers of the browser tests
def expect(target):
    """Playwright's auto-waiting assertions (imported here: without Playwright the fixtures skip the tests).

    Each waits up to 30 s for its condition, not Playwright's 5: an answer of the server's workers and the
    page's drawing of it take seconds on a loaded machine (a test's own ``timeout=`` still holds).
    """
    from playwright.sync_api import expect as playwright_expect

    playwright_expect.set_options(timeout=30_000)
    return playwright_expect(target)


def assert_field_error(page, field: str, text, *, form: str, general: str, exact: bool = True,
                       alone: bool = True):
    """Assert that an error is shown next to the input of spec path ``field`` in the form ``form`` (a selector).

    Its slot (``[data-error-for=field]``) comes to hold ``text`` (the whole text with ``exact``, else a part of
    it; a ``re.Pattern`` too); the input is marked (class ``invalid``, ``aria-invalid="true"``) and names the
    slot in ``aria-describedby``; the slot is a polite live region; the form's general error box ``general``
    is hidden; with ``alone``, no other slot of the form holds an error.  Returns the (input, slot) locators.
    """
    import re

    slot = page.locator(f'{form} [data-error-for="{field}"]')
    (expect(slot).to_have_text if exact else expect(slot).to_contain_text)(text)
    control = page.locator(f'{form} [data-field="{field}"]')
    expect(control).to_have_class(re.compile(r"\binvalid\b"))
    assert control.get_attribute("aria-invalid") == "true"
    assert slot.get_attribute("id") == control.get_attribute("aria-describedby")
    assert slot.get_attribute("aria-live") == "polite"
    expect(page.locator(general)).to_be_hidden()
    if alone:
        assert page.locator(f"{form} .field-error:not(:empty)").count() == 1
    return control, slot


def _cell(text: str):
    """A data table's cell as a value: a float (U+2212 minus, ∞), None for an empty cell, else the text."""
    text = text.strip().replace("\u2212", "-")
    if text == "":
        return None
    try:
        return float(text.replace("∞", "inf"))
    except ValueError:
        return text


def chart_data(page, chart: str) -> dict:
    """The text alternative of the chart ``chart`` (its svg's id), opened as a user would: clicks its "Data
    table" disclosure and reads it.

    Returns ``{"summary", "samples": {"caption", "headings", "rows"}, "marks": {...} or None}``, each row a list
    of cell values (floats; None for an empty cell; a mark's label as text).  Also checks that the svg names the
    disclosure (``aria-details``).
    """
    box = page.locator(f"#{chart}-data")
    assert page.get_attribute(f"#{chart}", "aria-details") == f"{chart}-data"
    if box.get_attribute("open") is None:
        box.locator("summary").click()
    expect(box).to_have_attribute("data-rendered", "true")
    tables = box.evaluate("""box => [...box.querySelectorAll("table")].map(t => ({
        cls: t.className, caption: t.caption ? t.caption.textContent : null,
        headings: [...t.tHead.rows[0].cells].map(c => c.textContent),
        rows: [...t.tBodies[0].rows].map(r => [...r.cells].map(c => c.textContent))}))""")
    found = {t["cls"]: {"caption": t["caption"], "headings": t["headings"],
                        "rows": [[_cell(c) for c in row] for row in t["rows"]]} for t in tables}
    return {"summary": box.locator("summary").text_content(), "samples": found["chart-samples"],
            "marks": found.get("chart-marks")}


def post_json(base: str, path: str, body: dict) -> dict:
    """POST ``body`` to the live server's API and the parsed answer (the page's own request, made here)."""
    import json
    import urllib.request

    request = urllib.request.Request(f"{base}{path}", data=json.dumps(body).encode(),
                                     headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(request, timeout=60) as answer:
        return json.load(answer)
