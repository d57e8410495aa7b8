"""Fixtures of the web tests: a live easement server on a free port, and a headless Chromium page.

The browser tests drive Debian's ``chromium`` (``/usr/bin/chromium``, or
``EASEMENT_CHROMIUM``) through Playwright's ``executable_path``: Playwright's
own browser download does not work on these machines, and ``.ci/run``
installs the Debian package.  Where neither Playwright nor Chromium is
present the browser tests are skipped, except under ``EASEMENT_REQUIRE_BROWSER=1``
(set by ``.ci/run``), where that is a failure.
"""

from __future__ import annotations

import os
import shutil
import socket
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


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="session")
def live_server():
    """Base URL (``http://127.0.0.1:PORT``) of an easement server running in a thread for the session."""
    uvicorn = pytest.importorskip("uvicorn")
    from easement.web.app import create_app

    port = _free_port()
    server = uvicorn.Server(uvicorn.Config(create_app(), host="127.0.0.1", port=port, log_level="warning"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 20
    while not server.started:
        if time.monotonic() > deadline or not thread.is_alive():
            raise RuntimeError("the test server did not start")
        time.sleep(0.05)
    yield f"http://127.0.0.1:{port}"
    server.should_exit = True
    thread.join(10)


@pytest.fixture(scope="session")
def browser():
    """A headless Chromium driven by Playwright, for the session."""
    required = os.environ.get("EASEMENT_REQUIRE_BROWSER") == "1"
    try:
        from playwright.sync_api import sync_playwright
    except ModuleNotFoundError:
        if required:
            raise
        pytest.skip("playwright is not installed")
    executable = _chromium()
    if executable is None:
        if required:
            pytest.fail("EASEMENT_REQUIRE_BROWSER=1 but no chromium is installed (apt-get install chromium)")
        pytest.skip("no chromium browser (apt-get install chromium)")
    with sync_playwright() as playwright:
        with tempfile.TemporaryDirectory(prefix="easement-chromium-"):
            browser = playwright.chromium.launch(executable_path=executable, args=CHROMIUM_FLAGS)
            yield browser
            browser.close()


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
