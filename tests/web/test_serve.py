"""``easement serve``: it serves the page and the API, and bad options or a busy port are one line and status 2."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import time
import urllib.request

import pytest

from easement.cli import main

pytest.importorskip("uvicorn")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _get(url: str, timeout: float = 2.0):
    with urllib.request.urlopen(url, timeout=timeout) as answer:
        return answer.status, answer.headers.get("content-type"), answer.read()


def test_serve_answers_the_page_and_the_api():
    port = _free_port()
    process = subprocess.Popen(
        [sys.executable, "-c", f"from easement.cli import main; raise SystemExit(main(['serve', '--port', '{port}']))"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    try:
        deadline = time.monotonic() + 30
        while True:
            try:
                status, kind, body = _get(f"http://127.0.0.1:{port}/")
                break
            except OSError:
                if time.monotonic() > deadline or process.poll() is not None:
                    raise AssertionError(f"easement serve did not answer: {process.communicate(timeout=5)}")
                time.sleep(0.1)
        assert status == 200 and kind.startswith("text/html")
        assert b'<script type="module" src="/static/main.js">' in body
        # Everything the page loads comes from easement itself: no external script or style.
        assert b"http://" not in body and b"https://" not in body
        status, kind, body = _get(f"http://127.0.0.1:{port}/api/limits")
        assert status == 200 and json.loads(body)["max_degree"] == 20
        status, kind, _ = _get(f"http://127.0.0.1:{port}/static/designer.js")
        assert status == 200 and "javascript" in kind
    finally:
        process.terminate()
        _, err = process.communicate(timeout=10)
    assert f"http://127.0.0.1:{port}/" in err


def test_a_port_in_use_is_one_line(capsys):
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        assert main(["serve", "--port", str(port)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"easement: error: cannot listen on 127.0.0.1:{port}: ")


@pytest.mark.parametrize("port", ["0", "65536", "http", "80.5"])
def test_a_bad_port_is_refused(port, capsys):
    assert main(["serve", "--port", port]) == 2
    assert "--port" in capsys.readouterr().err


def test_without_the_web_extra(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "uvicorn", None)  # import uvicorn now raises ModuleNotFoundError
    assert main(["serve", "--port", str(_free_port())]) == 2
    err = capsys.readouterr().err
    assert err == "easement: error: easement serve needs uvicorn, which is not installed: pip install 'easement[web]'\n"
