"""Every error of the web API has one shape, whatever went wrong: malformed bodies, limits, paths, time.

The shape is ``{"detail": [{"loc", "msg", "type"}, ...], "message": str, "field": str | None}``
(:func:`easement.web.workers.problem`).  References are independent of the
web layer: the byte offset of a bad byte is found in the body itself, the
statuses are HTTP's (RFC 9110), and the documentation's text is checked
against Sphinx's role syntax.
"""

from __future__ import annotations

import json
import re
import socket
import threading
import time
import tomllib
from dataclasses import replace
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.limits import LIMITS
from easement.web import service
from easement.web.app import create_app

CASE_C = service.case_specs()["c"]["spec"]
ROAD = tomllib.loads((Path(__file__).resolve().parents[2] / "examples" / "road_100kmh.toml").read_text("utf-8"))
POSTS = ["/api/design", "/api/analysis", "/api/alignment", "/api/export/design", "/api/export/alignment",
         "/api/spec/parse", "/api/spec/text"]


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(workers=1)) as c:
        yield c


def shaped(response, status: int | None = None) -> dict:
    """The answer's body, checked to be the one error shape (and ``status``, if given)."""
    if status is not None:
        assert response.status_code == status, response.text[:500]
    assert response.headers["content-type"].startswith("application/json")
    body = response.json()
    assert set(body) == {"detail", "message", "field"}, body
    assert isinstance(body["detail"], list) and body["detail"]
    for entry in body["detail"]:
        assert {"loc", "msg", "type"} <= set(entry)
        assert isinstance(entry["loc"], list)
    assert isinstance(body["message"], str) and body["message"] and "\n" not in body["message"]
    assert "Traceback" not in response.text
    assert body["field"] is None or isinstance(body["field"], str)
    return body


def raw(client, url, content, content_type="application/json"):
    headers = {"content-type": content_type} if content_type else {}
    return client.post(url, content=content, headers=headers)


# ============================================================ malformed bodies
def test_deep_json_nesting_is_422_not_400(client):
    body = b'{"spec": ' + b"[" * 5000 + b"]" * 5000 + b"}"
    answer = shaped(raw(client, "/api/design", body), 422)
    assert answer["message"].startswith("the request body is nested too deeply")
    assert answer["field"] is None


def test_a_200000_digit_number_is_422_and_not_quoted(client):
    body = b'{"spec": {"delta": ' + b"7" * 200_000 + b"}}"
    response = raw(client, "/api/design", body)
    answer = shaped(response, 422)
    assert "more than 4300 digits" in answer["message"]
    assert len(response.content) < 1000  # the number is not echoed back


@pytest.mark.parametrize("content, bad", [(b'{"spec": {"form": "\xff"}}', b"\xff"),
                                          (b'{"text": "delta = 1\xc3"}', b"\xc3")])
def test_invalid_utf8_is_422_naming_the_byte(client, content, bad):
    answer = shaped(raw(client, "/api/spec/parse", content), 422)
    assert answer["message"] == (f"the request body is not UTF-8 text (byte {content.index(bad)}); "
                                 "send JSON in UTF-8")


def test_json_syntax_errors_keep_the_shape(client):
    answer = shaped(raw(client, "/api/design", b'{"spec": '), 422)
    assert answer["message"] == "the request body is not valid JSON: Expecting value (at character 9)"


@pytest.mark.parametrize("content_type", ["text/plain", "application/x-www-form-urlencoded", None])
def test_a_body_not_declared_json_is_415(client, content_type):
    answer = shaped(raw(client, "/api/design", json.dumps({"spec": CASE_C}).encode(), content_type), 415)
    assert answer["message"].endswith("send the body as JSON with Content-Type: application/json")


def test_a_long_value_is_quoted_by_its_start(client):
    response = client.post("/api/design", json={"spec": CASE_C, "samples": "9" * 100_000})
    answer = shaped(response, 422)
    assert answer["field"] == "samples"
    assert len(response.content) < 2000


def test_deep_toml_nesting_on_spec_parse_is_422(client):
    text = "a = " + "[" * 3000 + "]" * 3000
    answer = shaped(client.post("/api/spec/parse", json={"text": text}), 422)
    assert "nested" in answer["message"] and "\n" not in answer["message"]


# =================================================================== statuses
def test_unknown_path_and_method(client):
    answer = shaped(client.get("/api/nothing"), 404)
    assert answer["message"] == "there is nothing at '/api/nothing'" and answer["detail"][0]["loc"] == ["path"]
    shaped(client.get("/static/no-such-file.js"), 404)
    answer = shaped(client.put("/api/design", json={}), 405)
    assert answer["message"] == "PUT is not allowed on '/api/design'"


def test_too_large_is_413():
    with TestClient(create_app(replace(LIMITS, max_body_bytes=100), workers=1)) as small:
        answer = shaped(small.post("/api/design", json={"spec": CASE_C}), 413)
    assert answer["message"] == "the request body is larger than this server's limit of 100 bytes"


def _zigzag(pis: int) -> dict:
    """A road at 100 km/h of ``pis`` curves, a PI every 1000 m turning 5.7 degrees left and right in turn (R = 2000 m,
    60 m transitions): its route takes about 1.5 ms of CPU a PI, 123 bytes of JSON a PI."""
    return {"name": "zigzag", "speed_kmh": 100, "e_max": 0.07, "f_max": 0.12, "comfort_limit": 0.6,
            "start": {"easting": 0.0, "northing": 0.0},
            "end": {"easting": 1000.0 * (pis + 1), "northing": 50.0 * (pis % 2)},
            "pi": [{"easting": 1000.0 * (k + 1), "northing": 50.0 * (k % 2), "type": "transition-arc-transition",
                    "radius": 2000.0, "entry": {"length": 60.0}} for k in range(pis)]}


def test_over_the_time_limit_is_503_with_retry_after():
    # A route of 6,000 curves (740 kB, under the body limit) takes about 9 s of CPU, 18 times the limit, however
    # fast the machine: the real pool stops the job at 0.5 s (and the worker spends no more than that).
    with TestClient(create_app(replace(LIMITS, max_request_seconds=0.5), workers=1)) as hurried:
        hurried.portal.call(hurried.app.state.pool.start)  # the first start (seconds) is not the request's time
        t0 = time.monotonic()
        response = hurried.post("/api/alignment", json={"spec": _zigzag(6000), "samples": 2})
        waited = time.monotonic() - t0
        answer = shaped(response, 503)
        assert response.headers["retry-after"] == "1"
        assert answer["message"].startswith("the request took longer than this server's limit of 0.5 s")
        assert hurried.app.state.pool.replaced == 1 and waited < 10
        # The replacement worker answers the next request: a spec parsed, a few ms of CPU, so that a loaded
        # machine answers it within the 0.5 s too (a design's first in a fresh worker took 0.04-0.12 s at load 7).
        parsed = hurried.post("/api/spec/parse", json={"text": "delta = 559.0", "syntax": "toml"})
        assert parsed.status_code == 200 and parsed.json()["spec"] == {"delta": 559.0}


def test_a_defect_is_500_in_the_shape_without_a_traceback(monkeypatch):
    def broken(kind, fmt):
        raise RuntimeError("a bug in /srv/easement/secret.py line 12")

    monkeypatch.setattr(service, "check_format", broken)
    with TestClient(create_app(workers=1), raise_server_exceptions=False) as plain:
        response = plain.post("/api/export/design", json={"spec": CASE_C, "format": "csv"})
    answer = shaped(response, 500)
    assert answer["message"] == "internal error (RuntimeError); the server's log has the details"
    assert "secret" not in response.text


def test_a_body_that_stops_arriving_is_408_and_does_not_hold_the_server():
    uvicorn = pytest.importorskip("uvicorn")
    import urllib.request

    app = create_app(replace(LIMITS, max_request_seconds=0.5), workers=1)
    listening = socket.socket()  # bound here and handed to the server: no other process can take the port meanwhile
    listening.bind(("127.0.0.1", 0))
    port = listening.getsockname()[1]
    server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning",
                                           timeout_graceful_shutdown=1))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [listening]}, daemon=True)
    thread.start()
    deadline = time.monotonic() + 120  # generous: a loaded machine
    while not server.started:
        assert time.monotonic() < deadline and thread.is_alive()
        time.sleep(0.05)
    try:
        # The workers are up once a job is answered (a spec parsed: ms of CPU, well within the 0.5 s): a server
        # stopped while its first workers start waits for them (the forkserver's imports, 12-14 s at load 10).
        parse = urllib.request.Request(f"http://127.0.0.1:{port}/api/spec/parse", data=b'{"text": "delta = 1.0"}',
                                       headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(parse, timeout=120) as answer:
            assert answer.status == 200
        with socket.create_connection(("127.0.0.1", port), timeout=10) as c:
            c.sendall(b"POST /api/design HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                      b"Content-Length: 1000\r\n\r\n{\"spec\": ")
            t0 = time.monotonic()
            status, body = _read_answer(c)
            waited = time.monotonic() - t0
        assert status == 408 and 0.3 < waited < 8
        assert body["message"] == "the request body did not arrive within this server's limit of 0.5 s"
    finally:
        server.should_exit = True
        thread.join(10)
        listening.close()
    assert not thread.is_alive()


def _read_answer(connection) -> tuple[int, dict]:
    """Status and JSON body of one HTTP/1.1 answer with Content-Length, read from a socket."""
    data = b""
    while b"\r\n\r\n" not in data:
        data += connection.recv(65536)
    head, body = data.split(b"\r\n\r\n", 1)
    length = int(re.search(rb"(?i)content-length: *(\d+)", head)[1])
    while len(body) < length:
        body += connection.recv(65536)
    return int(head.split(b" ", 2)[1]), json.loads(body)


# =============================================================== API docs
def test_the_api_description_has_no_sphinx_markup(client):
    description = client.get("/openapi.json").json()["info"]["description"]
    assert description.startswith("The web application: one page and a JSON API")
    assert not re.search(r":(mod|func|class|meth|attr|data|exc):`", description)
    assert "``" not in description
    assert "`easement.web.service`" in description


# ============================================================== properties
JSON = st.recursive(
    st.none() | st.booleans() | st.integers(-10**30, 10**30) | st.floats(allow_nan=False) | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(
        st.sampled_from(["spec", "samples", "x", "stations", "format", "text", "syntax", "name", "options",
                         "interval", "compare", "delta", "start", "end", "pi", "case"]) | st.text(max_size=3),
        inner, max_size=5),
    max_leaves=12,
)
BODIES = st.one_of(
    st.binary(max_size=64),
    JSON.map(lambda v: json.dumps(v).encode()),
    st.builds(lambda spec, extra: json.dumps({"spec": spec, **extra}).encode(), JSON,
              st.dictionaries(st.sampled_from(["samples", "compare", "format", "x"]), JSON, max_size=2)),
    st.builds(lambda cut: json.dumps({"spec": CASE_C}).encode()[:cut], st.integers(0, 120)),
    st.builds(lambda depth: b"[" * depth + b"]" * depth, st.integers(900, 3000)),
)


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                   HealthCheck.function_scoped_fixture])
@given(url=st.sampled_from(POSTS), body=BODIES)
@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_random_bodies_are_answered_in_the_shape_never_500(client, url, body):
    response = raw(client, url, body)
    assert response.status_code < 500, response.text[:300]
    if response.status_code >= 400:
        shaped(response)
