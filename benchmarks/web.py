"""Latency of the web API: what the page waits for on every change.

    python benchmarks/web.py              # 200 requests per row
    python benchmarks/web.py --repeats 50

Starts ``easement serve``'s application (uvicorn, one worker) on a free
loopback port in this process and posts the same JSON the page posts, over a
kept-alive HTTP/1.1 connection.  Each row is the median, 90th percentile,
minimum and maximum time from sending the request to having read the whole
answer, beside the named baseline measured in the same run: the same
:mod:`easement.web.service` call made in-process (no HTTP, no JSON), so the
ratio is the cost of the web layer.  Prints a table and writes JSON
(``--json``, default ``benchmarks/web_results.json``).  Asserts nothing.
"""

from __future__ import annotations

import argparse
import http.client
import json
import platform
import socket
import statistics
import sys
import threading
import time
import tomllib
from pathlib import Path

from _processes import free_port

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
if (ROOT / "src").is_dir():
    sys.path.insert(0, str(ROOT / "src"))

from easement.web import service  # noqa: E402


def _serve():
    import uvicorn

    from easement.web.app import create_app

    port = free_port()
    server = uvicorn.Server(uvicorn.Config(create_app(), host="127.0.0.1", port=port, log_level="warning"))
    threading.Thread(target=server.run, daemon=True).start()
    while not server.started:
        time.sleep(0.02)
    return server, port


def _stats(times: list[float]) -> dict:
    times = sorted(times)
    return {"median_ms": 1e3 * statistics.median(times), "p90_ms": 1e3 * times[int(0.9 * (len(times) - 1))],
            "min_ms": 1e3 * times[0], "max_ms": 1e3 * times[-1], "runs": len(times)}


def _time(fn, repeats: int) -> dict:
    fn()  # warm up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return _stats(times)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=200)
    parser.add_argument("--json", default=str(HERE / "web_results.json"))
    args = parser.parse_args(argv)

    cases = service.case_specs()
    road = tomllib.loads((ROOT / "src/easement/data/road_100kmh.toml").read_text())
    rows = [
        ("design, case c, 300 samples", "/api/design", {"spec": cases["c"]["spec"], "samples": 300},
         lambda: service.design_view(cases["c"]["spec"], samples=300)),
        ("design + other form, case c, 300 samples", "/api/design",
         {"spec": cases["c"]["spec"], "samples": 300, "compare": True},
         lambda: service.design_view(cases["c"]["spec"], samples=300, compare=True)),
        ("design, case e, 300 samples", "/api/design", {"spec": cases["e"]["spec"], "samples": 300},
         lambda: service.design_view(cases["e"]["spec"], samples=300)),
        ("bad input (422), case c with angle 95", "/api/design",
         {"spec": {**cases["c"]["spec"], "start": {"angle": 95, "radius": -995}}}, None),
        ("alignment, example road (11 elements)", "/api/alignment", {"spec": road},
         lambda: service.alignment_view(road)),
    ]
    server, port = _serve()
    connection = http.client.HTTPConnection("127.0.0.1", port)
    results = []
    try:
        for name, path, body, baseline in rows:
            payload = json.dumps(body).encode()

            def post(path=path, payload=payload):
                connection.request("POST", path, payload, {"Content-Type": "application/json"})
                answer = connection.getresponse()
                data = answer.read()
                if answer.status not in (200, 422):
                    raise RuntimeError(f"{path}: {answer.status} {data[:200]!r}")
                return len(data)

            size = post()
            http_stats = _time(post, args.repeats)
            base = _time(baseline, args.repeats) if baseline else None
            results.append({"name": name, "path": path, "answer_bytes": size, "http": http_stats,
                            "in_process": base})
    finally:
        connection.close()
        server.should_exit = True

    print(f"web API latency, {platform.processor() or platform.machine()}, Python {platform.python_version()}, "
          f"{args.repeats} requests per row (ms)")
    print(f"{'request':44s} {'median':>8s} {'p90':>8s} {'min':>8s} {'max':>8s} {'in-process':>11s} {'ratio':>6s} "
          f"{'bytes':>8s}")
    for r in results:
        h, b = r["http"], r["in_process"]
        base = f"{b['median_ms']:11.2f}" if b else f"{'-':>11s}"
        ratio = f"{h['median_ms'] / b['median_ms']:6.2f}" if b else f"{'-':>6s}"
        print(f"{r['name']:44s} {h['median_ms']:8.2f} {h['p90_ms']:8.2f} {h['min_ms']:8.2f} {h['max_ms']:8.2f} "
              f"{base} {ratio} {r['answer_bytes']:8d}")
    Path(args.json).write_text(json.dumps({"python": platform.python_version(), "rows": results}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
