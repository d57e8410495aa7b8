"""Take the README's screenshots of the web designer: ``python docs/screenshots.py``.

Starts the application on a free loopback port, opens the transition designer
(the paper's case c as a cubic B-spline with the Bézier quintic overlaid) and
the alignment view (the example road) in headless Chromium at 1400 × 900, and
writes ``docs/screenshots/designer.png`` and ``docs/screenshots/alignment.png``.
Needs the ``web`` extra, Playwright and Debian's ``chromium`` (or
``EASEMENT_CHROMIUM``).
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import socket
import sys
import threading
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
if (HERE.parent / "src").is_dir():
    sys.path.insert(0, str(HERE.parent / "src"))

FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def _state(value) -> str:
    return base64.urlsafe_b64encode(json.dumps(value).encode()).decode().rstrip("=")


def main() -> int:
    import uvicorn
    from playwright.sync_api import sync_playwright

    from easement.web.app import create_app
    from easement.web.service import case_specs

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    server = uvicorn.Server(uvicorn.Config(create_app(), host="127.0.0.1", port=port, log_level="warning"))
    threading.Thread(target=server.run, daemon=True).start()
    while not server.started:
        time.sleep(0.05)
    base = f"http://127.0.0.1:{port}"
    spec = {**case_specs()["c"]["spec"], "form": "bspline"}
    design = _state({"spec": spec, "view": {"comb": True, "combScale": 0, "compare": True, "equal": False}})
    out = HERE / "screenshots"
    out.mkdir(exist_ok=True)
    executable = os.environ.get("EASEMENT_CHROMIUM") or shutil.which("chromium")
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=executable, args=FLAGS)
        page = browser.new_page(viewport={"width": 1400, "height": 900})
        page.goto(f"{base}/#design={design}")
        page.wait_for_function("Number(document.querySelector('#designer-view').dataset.revision || 0) > 0")
        page.wait_for_timeout(500)
        page.screenshot(path=str(out / "designer.png"))
        page = browser.new_page(viewport={"width": 1400, "height": 900})  # a new document, not a hash change
        page.goto(f"{base}/#view=alignment")
        page.wait_for_selector("#alignment-view[data-state=ready]", state="attached")
        page.wait_for_timeout(1500)
        page.screenshot(path=str(out / "alignment.png"))
        browser.close()
    server.should_exit = True
    print(f"wrote {out / 'designer.png'} and {out / 'alignment.png'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
