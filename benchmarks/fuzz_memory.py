"""Fuzz ``easement serve`` with random and mutated requests and watch its memory and its answers.

    python benchmarks/fuzz_memory.py                    # 7000 requests, 16 concurrent clients
    python benchmarks/fuzz_memory.py --requests 1500 --clients 8 --seed 3
    python benchmarks/fuzz_memory.py --src /tmp/old/src # the same against another checkout's sources

Starts ``easement serve`` on a free port of 127.0.0.1 (a subprocess; ``--src``
puts another source tree first on its ``PYTHONPATH``), then ``--clients``
clients post ``--requests`` requests in all to every ``POST /api/…``
endpoint: the example specs mutated (numbers scaled by powers of ten, keys
dropped or retyped, lists grown to the body limit: hundreds or thousands of
PIs, 10,000 abscissae), large but allowed options (samples up to the limit,
setting-out intervals of centimetres, figures and exports of long routes),
and malformed bodies (cut, deeply nested, not UTF-8, huge numbers).  Every
0.2 s it sums the resident memory (RSS, from ``/proc``) of the server and
all its descendants.

Prints the peak and final RSS (MiB), the statuses seen (a 500 or a request
with no answer within ``--timeout`` seconds is a finding, listed with its
body's start), and whether the server still answers and stops on SIGTERM
within 15 s, and the size of its log (its tracebacks counted).  Asserts
nothing.  Traffic goes to 127.0.0.1 only.
"""

from __future__ import annotations

import argparse
import asyncio
import copy
import json
import os
import random
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import tomllib
from pathlib import Path

from _processes import free_port, tree_rss

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
EXAMPLES = ROOT / "examples"
BODY_LIMIT = 1024 * 1024  # easement.limits.LIMITS.max_body_bytes; bodies are made to fit under it


class Mutator:
    """Random request bodies from the example specs (a seeded :class:`random.Random`)."""

    def __init__(self, seed: int):
        self.rng = random.Random(seed)
        self.designs = [tomllib.loads(p.read_text("utf-8")) for p in sorted(EXAMPLES.glob("case_*.toml"))]
        self.routes = [tomllib.loads((EXAMPLES / name).read_text("utf-8")) for name in ("road_100kmh.toml",
                                                                                        "railway.toml")]

    def number(self, value):
        r = self.rng
        choice = r.random()
        if choice < 0.5:
            return value * 10.0 ** r.randint(-3, 3) if isinstance(value, (int, float)) else value
        if choice < 0.7:
            return r.choice([0, -1, 1e9, 1e-12, 1e300, -5e-324, 10**30, "inf", "x", None, [], {}])
        return value

    def mutate(self, value, depth=0):
        r = self.rng
        if isinstance(value, dict):
            out = {}
            for key, item in value.items():
                if r.random() < 0.05:
                    continue  # dropped
                out[key] = self.mutate(item, depth + 1)
            return out
        if isinstance(value, list):
            return [self.mutate(item, depth + 1) for item in value]
        if isinstance(value, (int, float)) and not isinstance(value, bool) and r.random() < 0.15:
            return self.number(value)
        return value

    def long_route(self):
        """A route with as many PIs as fit in the body: a zigzag of the example's first PI."""
        r = self.rng
        base = copy.deepcopy(r.choice(self.routes))
        base.pop("profile", None)
        count = r.choice([50, 500, 2000, 5000])
        start_e, start_n = base["start"]["easting"], base["start"]["northing"]
        pis = []
        for i in range(count):
            pis.append({"easting": start_e + 800.0 * (i + 1), "northing": start_n + (300.0 if i % 2 else -300.0),
                        "radius": r.choice([400.0, 800.0, 1500.0])})
        base["pi"] = pis
        base["end"] = {"easting": start_e + 800.0 * (count + 1), "northing": start_n}
        return base

    def body(self) -> tuple[str, bytes]:
        r = self.rng
        kind = r.random()
        if kind < 0.08:
            return r.choice(["/api/design", "/api/alignment", "/api/spec/parse"]), r.choice([
                b"[" * r.randint(500, 20000) + b"]",
                b'{"spec": {"delta": ' + b"9" * r.randint(4000, 200_000) + b"}}",
                b'{"spec": {"form": "\xff\xfe"}}',
                json.dumps({"spec": r.choice(self.designs)}).encode()[: r.randint(0, 60)],
                json.dumps({"text": "a = " + "[" * 3000 + "]" * 3000}).encode(),
                json.dumps({"text": "delta = " + "1" * 100_000}).encode(),
            ])
        if kind < 0.40:
            spec = self.mutate(r.choice(self.designs))
            url = r.choice(["/api/design", "/api/design", "/api/analysis", "/api/export/design"])
            if url == "/api/design":
                body = {"spec": spec, "samples": r.choice([2, 200, 2000, 5000]), "compare": r.random() < 0.3}
            elif url == "/api/analysis":
                n = r.choice([1, 100, 10_000, 20_000])
                delta = spec.get("delta", 100) if isinstance(spec.get("delta"), (int, float)) else 100
                body = {"spec": spec, "x": [delta * i / max(1, n - 1) for i in range(n)]}
            else:
                body = {"spec": spec, "format": r.choice(["dxf", "step", "iges", "ifc", "landxml", "csv", "json",
                                                          "svg", "png"]),
                        "options": r.choice([None, {"interval": r.choice([0.001, 0.01, 1.0, 10.0])}])}
            return url, json.dumps(body).encode()
        route = self.long_route() if r.random() < 0.35 else self.mutate(r.choice(self.routes))
        url = r.choice(["/api/alignment", "/api/alignment", "/api/export/alignment"])
        if url == "/api/alignment":
            body = {"spec": route, "samples": r.choice([2, 48, 200]),
                    "interval": r.choice([None, None, 0.05, 1.0, 20.0])}
        else:
            body = {"spec": route, "format": r.choice(["dxf", "ifc", "landxml", "csv", "json", "svg", "png"]),
                    "options": r.choice([None, {"interval": r.choice([0.01, 1.0])}])}
        data = json.dumps(body).encode()
        return url, data if len(data) <= BODY_LIMIT else json.dumps({"spec": route}).encode()[:BODY_LIMIT]


async def _post(host, port, url, body, timeout):
    reader, writer = await asyncio.open_connection(host, port)
    try:
        writer.write((f"POST {url} HTTP/1.1\r\nHost: {host}\r\nContent-Type: application/json\r\n"
                      f"Content-Length: {len(body)}\r\nConnection: close\r\n\r\n").encode() + body)
        head = await asyncio.wait_for(reader.readuntil(b"\r\n\r\n"), timeout)
        status = int(head.split(b" ", 2)[1])
        await asyncio.wait_for(reader.read(), timeout)  # the answer, to its end (Connection: close)
        return status
    finally:
        writer.close()


async def _fuzz(host, port, mutator, requests, clients, timeout, statuses, findings):
    todo = iter(range(requests))

    async def client():
        for _ in todo:
            url, body = mutator.body()
            try:
                status = await _post(host, port, url, body, timeout)
            except (TimeoutError, asyncio.TimeoutError):
                findings.append(("no answer", url, body[:120]))
                continue
            except (ConnectionError, asyncio.IncompleteReadError, OSError) as error:
                findings.append((type(error).__name__, url, body[:120]))
                continue
            statuses[status] = statuses.get(status, 0) + 1
            if status >= 500 and status != 503:
                findings.append((status, url, body[:120]))

    await asyncio.gather(*(client() for _ in range(clients)))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--requests", type=int, default=7000)
    parser.add_argument("--clients", type=int, default=16)
    parser.add_argument("--seed", type=int, default=10)
    parser.add_argument("--timeout", type=float, default=120.0, help="seconds to wait for one answer")
    parser.add_argument("--src", help="a source tree to serve instead of this checkout's (its src/ folder)")
    args = parser.parse_args(argv)
    port = free_port()
    env = dict(os.environ)
    src = args.src or str(ROOT / "src")
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [src, env.get("PYTHONPATH")]))
    # The server's log goes to a file: a pipe nobody reads fills (64 KiB) and then blocks the server's next
    # write for ever, at 0 % CPU and deaf to SIGTERM (the hang this driver first reproduced, with the
    # tracebacks of the 500s of the server before issue 10).
    log = tempfile.TemporaryFile()
    process = subprocess.Popen([sys.executable, "-m", "easement", "serve", "--port", str(port)],
                               stdout=subprocess.DEVNULL, stderr=log, env=env)
    peak = [0]
    stop = threading.Event()

    def watch():
        last = time.monotonic()
        while not stop.is_set():
            rss = tree_rss(process.pid)
            peak[0] = max(peak[0], rss)
            if time.monotonic() - last > 10:  # progress, so that a run cut short still tells its figures
                last = time.monotonic()
                print(f"  {sum(statuses.values())} answers, RSS {rss / 2**20:.0f} MiB, peak {peak[0] / 2**20:.0f} MiB",
                      flush=True)
            time.sleep(0.2)

    statuses: dict[int, int] = {}
    findings: list = []
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                if time.monotonic() > deadline or process.poll() is not None:
                    raise SystemExit("easement serve did not start")
                time.sleep(0.1)
        start_rss = tree_rss(process.pid)
        watcher = threading.Thread(target=watch, daemon=True)
        watcher.start()
        t0 = time.monotonic()
        asyncio.run(_fuzz("127.0.0.1", port, Mutator(args.seed), args.requests, args.clients, args.timeout,
                          statuses, findings))
        elapsed = time.monotonic() - t0
        final_rss = tree_rss(process.pid)
        try:
            alive = asyncio.run(_post("127.0.0.1", port, "/api/spec/parse", b'{"text": "delta = 1"}', 30)) == 200
        except Exception:
            alive = False
    finally:
        stop.set()
        process.send_signal(signal.SIGTERM)
        t1 = time.monotonic()
        try:
            process.wait(15)
            stopped = f"{time.monotonic() - t1:.1f} s after SIGTERM"
        except subprocess.TimeoutExpired:
            stopped = "not within 15 s of SIGTERM (killed)"
            process.kill()
            process.wait()
    mib = 1 / (1024 * 1024)
    print(f"{sum(statuses.values())} answers to {args.requests} requests in {elapsed:.0f} s from {args.clients} "
          f"clients; statuses {dict(sorted(statuses.items()))}")
    print(f"server RSS (with its workers): {start_rss * mib:.0f} MiB at the start, peak {peak[0] * mib:.0f} MiB, "
          f"{final_rss * mib:.0f} MiB at the end; still answering: {alive}; stopped {stopped}")
    print(f"findings (5xx other than 503, no answer within {args.timeout:g} s, dropped connections): {len(findings)}")
    for finding in findings[:20]:
        print("  ", finding)
    log.seek(0)
    text = log.read().decode("utf-8", "replace")
    print(f"server log: {len(text.encode())} bytes, {text.count('Traceback')} tracebacks")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
