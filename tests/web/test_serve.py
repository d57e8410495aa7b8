"""``easement serve``: it serves the page and the API, and bad options or a busy port are one line and status 2."""

from __future__ import annotations

import contextlib
import json
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from easement.cli import main

pytest.importorskip("uvicorn")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _get(url: str, timeout: float = 60.0):
    # A generous bound: on a loaded machine (load 13 on 2 cores) a cheap answer can take seconds.
    with urllib.request.urlopen(url, timeout=timeout) as answer:
        return answer.status, answer.headers.get("content-type"), answer.read()


#: What a server that lost its port says: easement serve's probe (status 2), or uvicorn's own bind (status 3).
_PORT_TAKEN = {2: "cannot listen on 127.0.0.1:", 3: "address already in use"}


@contextlib.contextmanager
def _serving(log: Path, *options: str):
    """``easement serve --port PORT *options`` in a subprocess, once it answers: yields ``(process, base URL)``.

    Its stderr goes to the file ``log``, not a pipe: the workers' forkserver inherits it and may go on
    importing easement for seconds after the server ended (12-14 s at load 10), so a pipe's end would come
    that much later.  The port is a free one; another process on this machine (another test run) may take
    it before the server binds it: the server then ends saying so, and starts again on another port.  On
    leaving, a server still running is sent SIGTERM and must end within 60 s.
    """
    for _ in range(5):
        port = _free_port()
        with open(log, "wb") as err:
            process = subprocess.Popen(
                [sys.executable, "-c", "from easement.cli import main; "
                                       f"raise SystemExit(main(['serve', '--port', '{port}', *{list(options)!r}]))"],
                stdout=subprocess.DEVNULL, stderr=err,
            )
        base = f"http://127.0.0.1:{port}"
        try:
            deadline = time.monotonic() + 120  # the first start imports easement: slow on a loaded machine
            while process.poll() is None:
                try:
                    _get(f"{base}/api/limits")
                    break
                except OSError:
                    assert time.monotonic() < deadline, f"easement serve did not answer in 120 s: {log.read_text()}"
                    time.sleep(0.1)
            else:
                said, taken = log.read_text(), _PORT_TAKEN.get(process.returncode)
                if taken is not None and taken in said:
                    continue  # the port was taken meanwhile: another one
                raise AssertionError(f"easement serve ended with status {process.returncode}: {said}")
            yield process, base
            if process.poll() is None:
                process.terminate()
                process.wait(60)
            return
        finally:
            if process.poll() is None:
                process.kill()
                process.wait(60)
    raise AssertionError("easement serve found no free port in 5 tries")


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_serve_answers_the_page_and_the_api(tmp_path):
    log = tmp_path / "serve.log"
    with _serving(log) as (process, base):
        status, kind, body = _get(f"{base}/")
        assert status == 200 and kind.startswith("text/html")
        assert b'<script type="module" src="/static/main.js">' in body
        # Everything the page loads comes from easement itself: no external script or style.
        assert b"http://" not in body and b"https://" not in body
        status, kind, body = _get(f"{base}/api/limits")
        assert status == 200 and json.loads(body)["max_degree"] == 20
        status, kind, _ = _get(f"{base}/static/designer.js")
        assert status == 200 and "javascript" in kind
    assert f"{base}/" in log.read_text()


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


class _Run:
    """uvicorn.run stand-in that records what ``easement serve`` passes it."""

    def __init__(self):
        self.calls = []

    def __call__(self, app, **kwargs):
        self.calls.append((app, kwargs))


@pytest.mark.parametrize("host, warned", [("0.0.0.0", True), ("::", True), ("192.168.1.7", True),
                                          ("127.0.0.1", False), ("localhost", False), ("::1", False)])
def test_a_host_other_machines_reach_is_warned_about(monkeypatch, capsys, host, warned):
    import socket as socket_module

    import uvicorn

    if ":" in host and not socket_module.has_ipv6:
        pytest.skip("no IPv6")
    fake = _Run()
    port = _free_port()
    monkeypatch.setattr(uvicorn, "run", fake)
    # The bind probe must succeed for any host: skip it by binding nothing (the probe is tested above).
    monkeypatch.setattr(socket_module.socket, "bind", lambda self, address: None)
    assert main(["serve", "--host", host, "--port", str(port)]) == 0
    err = capsys.readouterr().err
    line = (f"easement: warning: --host {host} lets other machines reach this server, which has no "
            "authentication: anyone who can reach the port can use it; serve on 127.0.0.1 (the default) "
            "unless this network is trusted\n")
    assert (line in err) is warned
    (app, kwargs), = fake.calls
    assert kwargs["host"] == host and kwargs["timeout_graceful_shutdown"] == 2


def test_workers_option(monkeypatch, capsys):
    import os

    import uvicorn

    fake = _Run()
    monkeypatch.setattr(uvicorn, "run", fake)
    assert main(["serve", "--port", str(_free_port()), "--workers", "3"]) == 0
    assert main(["serve", "--port", str(_free_port())]) == 0
    assert [app.state.pool.processes for app, _ in fake.calls] == [3, os.cpu_count()]
    for bad in ("0", "many", "257"):
        assert main(["serve", "--workers", bad]) == 2
        assert "--workers" in capsys.readouterr().err


@pytest.mark.slow  # a server in a subprocess: about 4 s
def test_sigterm_ends_the_server_even_with_a_body_that_never_arrives(tmp_path):
    # A client that announces 1000 bytes and sends 10 used to hold uvicorn's graceful shutdown for ever
    # (0 % CPU, SIGTERM ignored): now the body times out and the shutdown is bounded (2 s).
    with _serving(tmp_path / "serve.log", "--workers", "1") as (process, base):
        with socket.create_connection(("127.0.0.1", int(base.rsplit(":", 1)[1]))) as stalled:
            stalled.sendall(b"POST /api/design HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                            b"Content-Length: 1000\r\n\r\n{\"spec\": ")
            # The server has read the stalled request's head once it answers a request sent after it (one
            # event loop reads both connections, the older first): the shutdown then finds it open.
            _get(f"{base}/api/limits")
            t0 = time.monotonic()
            process.send_signal(signal.SIGTERM)
            process.wait(60)
            stopped = time.monotonic() - t0
    assert stopped < 10
