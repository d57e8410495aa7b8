"""CPU time of long routes and long setting-out tables through the command line, per PI, against a baseline.

    python benchmarks/route_scale.py            # 100, 1,000 and 10,000 PIs; the long B-spline CSV
    python benchmarks/route_scale.py --quick    # 100 and 1,000 PIs; the long B-spline CSV
    python benchmarks/route_scale.py --repeats 5
    python benchmarks/route_scale.py --all      # every variant at 10,000 PIs too (minutes)
    git worktree add -f /tmp/wt_route_old 990abf1
    python benchmarks/route_scale.py --baseline /tmp/wt_route_old/src   # and the old code's figures, the ratio

Each figure is the minimum over ``--repeats`` runs (one at 10,000 PIs) of the
CPU time (:func:`time.process_time`, all threads) of exactly what the user
runs, ``easement.cli.main([...])`` with stdout redirected, from reading the
spec to the last byte written, measured inside a fresh Python process (the
imports excluded).  With ``--baseline SRC`` the same command runs with
``PYTHONPATH=SRC`` too (another checkout's ``src``, for instance the commit
before issue 10's batched layout, 990abf1), the two interleaved run by run,
and the table adds the baseline's ms per PI and the ratio baseline / this
tree.  The routes are random walks (:func:`random_route`, seeded): PIs
300-2000 m apart, deflections 2-40 degrees, radii 300-3000 m in steps of
50 m, transition-arc-transition curves (cases a and d, Bézier and B-spline,
transitions 30-200 m in steps of 10 m) with some plain arcs and some general
(case e) transitions, and a vertical profile with one VPI per 1-3 km
(parabolas and polynomial curves).  The per-PI column is the time divided by
the number of PIs: flat from 1,000 to 10,000 PIs means O(n).

The long B-spline is a quartic with three interior knots on Δ = 3 km whose
curve is 80 km long (``LONG_BSPLINE``): its arc length needs 128
Gauss-Legendre pieces per span.  Before issue 10 its CSV of 540 rows took a
minute, and a finer interval asked for tens of GiB.  The suite asserts
nothing about time: it measures.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

#: The long B-spline of issue 10 (TOML): 80 km of curve over Δ = 3 km.
LONG_BSPLINE = """\
form = "bspline"
delta = 3000.0
interior_knots = [0.25, 0.5, 0.75]
speed_kmh = 120
[start]
y = 0.0
angle = -59.15
radius = 300.0
smooth = true
[end]
y = 0.0
angle = 17.49
radius = 300.0
smooth = true
"""

SPEED_KMH = 80.0
COMFORT = 0.6  # m/s³


def _transition_length(radius: float) -> float:
    """A transition length (m, multiple of 10 in [30, 200]) with z about 0.5 m/s³ at SPEED_KMH (Shortt)."""
    v = SPEED_KMH / 3.6
    return float(min(200.0, max(30.0, 10.0 * math.ceil(v**3 / (0.5 * radius) / 10.0))))


def random_route(count: int, seed: int = 10) -> dict:
    """An alignment spec (a JSON-ready dict) with ``count`` PIs on a random walk that lays out.

    Every leg is 300-2000 m; at each PI the deflection is 2-40 degrees (smaller
    where the neighbouring legs are short) and the radius a multiple of 50 m in
    [300, 3000], chosen so that the curve uses at most 45 % of each leg.  Three
    curves in four are transition-arc-transition, the rest plain arcs and
    general transitions.  The profile has a VPI every 1-3 km with grades
    below 4 %, covering the route (whose length is at most the sum of the legs).
    """
    rng = np.random.default_rng(seed)
    legs = rng.uniform(300.0, 2000.0, count + 1)
    heading = rng.uniform(0.0, 2.0 * math.pi)
    point = np.array([500_000.0, 5_000_000.0])
    points = [point.copy()]
    pis = []
    for i in range(count):
        point = point + legs[i] * np.array([math.cos(heading), math.sin(heading)])
        room = 0.45 * min(legs[i], legs[i + 1])  # m of tangent length this curve may use on each leg
        deflection = math.radians(rng.uniform(2.0, 40.0))
        kind = rng.choice(["transition-arc-transition"] * 6 + ["arc", "transition"])
        if kind == "transition":
            # A case e curve of smallest radius R has tangent lengths T ≈ (0.94 to 1.11) R I.
            deflection = min(deflection, room / (1.15 * 300.0))
            radius = max(300.0, min(3000.0, 50.0 * math.floor(room / (1.15 * deflection) / 50.0)))
            pi = {"type": "transition", "min_radius": radius, "form": str(rng.choice(["bezier", "bspline"]))}
        else:
            # T = R tan(I/2) + about half the transition length.
            reach = room - (100.0 if kind != "arc" else 0.0)
            deflection = min(deflection, 2.0 * math.atan(reach / 300.0))
            radius = max(300.0, min(3000.0, 50.0 * math.floor(reach / math.tan(0.5 * deflection) / 50.0)))
            length = min(_transition_length(radius), 10.0 * math.floor(0.6 * deflection * radius / 10.0))
            if kind == "arc" or length < 20.0:
                pi = {"type": "arc", "radius": radius}
            else:
                case = str(rng.choice(["a", "a", "d"]))
                form = str(rng.choice(["bezier", "bezier", "bspline"]))
                pi = {"type": "transition-arc-transition", "radius": radius,
                      "entry": {"length": length, "case": case, "form": form}}
        pi.update(easting=float(point[0]), northing=float(point[1]))
        pis.append(pi)
        points.append(point.copy())
        heading += float(rng.choice([-1.0, 1.0])) * deflection
    end = point + legs[-1] * np.array([math.cos(heading), math.sin(heading)])
    total = float(legs.sum())
    vpis, station, elevation = [{"station": 0.0, "elevation": 100.0}], 0.0, 100.0
    while station < total:
        step = float(rng.uniform(1000.0, 3000.0))
        station = min(station + step, total + 1.0) if total - station > 1500.0 else total + 1.0
        elevation += float(rng.uniform(-0.04, 0.04)) * step
        vpis.append({"station": station, "elevation": elevation})
    for j in range(1, len(vpis) - 1):
        room = 0.4 * min(vpis[j]["station"] - vpis[j - 1]["station"], vpis[j + 1]["station"] - vpis[j]["station"])
        vpis[j].update(curve=str(rng.choice(["parabola", "polynomial"])), length=float(10.0 * math.floor(room / 10.0)))
    return {
        "name": f"random route of {count} PIs", "speed_kmh": SPEED_KMH, "e_max": 0.07, "f_max": 0.14,
        "comfort_limit": COMFORT,
        "start": {"easting": float(points[0][0]), "northing": float(points[0][1])},
        "end": {"easting": float(end[0]), "northing": float(end[1])},
        "pi": pis, "profile": {"vpi": vpis},
    }


#: What a measuring process runs: the command line's main on argv, stdout into a sink; prints CPU s and status.
_CHILD = """
import contextlib, io, json, sys, time
from easement import cli
argv = json.loads(sys.argv[1])
sink = io.StringIO()
t0 = time.process_time()
with contextlib.redirect_stdout(sink):
    status = cli.main(argv)
print(json.dumps([time.process_time() - t0, status]))
"""


def cpu_time(argv: list[str], repeats: int, src: Path | None = None) -> tuple[float, int]:
    """Minimum CPU time (s) of ``easement.cli.main(argv)`` over ``repeats`` fresh processes, and its exit status.

    ``src``: the ``src`` folder of the easement to run (default: this tree's).
    """
    best, status = math.inf, None
    for _ in range(repeats):
        seconds, status = _one_run(argv, src)
        best = min(best, seconds)
    return best, status


def _one_run(argv: list[str], src: Path | None) -> tuple[float, int]:
    env = dict(os.environ, PYTHONPATH=str(src or ROOT / "src"))
    done = subprocess.run([sys.executable, "-c", _CHILD, json.dumps(argv)], env=env, capture_output=True,
                          text=True, check=True)
    seconds, status = json.loads(done.stdout.strip().splitlines()[-1])
    return seconds, status


def compare(argv: list[str], repeats: int, baseline: Path) -> tuple[float, int, float, int]:
    """``(seconds, status, baseline seconds, baseline status)``: minimum CPU times, the two runs interleaved."""
    best, old = math.inf, math.inf
    for _ in range(repeats):
        seconds, status = _one_run(argv, None)
        best = min(best, seconds)
        seconds, old_status = _one_run(argv, baseline)
        old = min(old, seconds)
    return best, status, old, old_status


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="100 and 1,000 PIs only")
    parser.add_argument("--repeats", type=int, default=3, help="runs per figure; the minimum is shown")
    parser.add_argument("--all", action="store_true", help="also --json, --interval and --export at 10,000 PIs")
    parser.add_argument("--baseline", type=Path, help="the src folder of another easement to compare with")
    args = parser.parse_args(argv)
    counts = (100, 1000) if args.quick else (100, 1000, 10_000)
    with tempfile.TemporaryDirectory(prefix="easement-bench-") as tmp:
        tmp = Path(tmp)
        extra = f" {'base ms/PI':>10} {'ratio':>6}" if args.baseline else ""
        print(f"{'case':<48} {'CPU s':>9} {'ms per PI':>10}{extra}  status")
        for count in counts:
            spec = tmp / f"route_{count}.json"
            spec.write_text(json.dumps(random_route(count)))
            cases = [
                ("", [str(spec)]),
                ("--json", [str(spec), "--json"]),
                ("--interval 100", [str(spec), "--interval", "100"]),
                ("--export r.csv --interval 100", [str(spec), "--export", str(tmp / "r.csv"), "--interval", "100"]),
            ]
            for label, rest in cases[:2] if count >= 10_000 and not args.all else cases:
                repeats = 1 if count >= 10_000 else args.repeats
                name = f"alignment, {count:,} PIs {label}"
                if args.baseline:
                    seconds, status, old, old_status = compare(["alignment", *rest], repeats, args.baseline)
                    status = status if status == old_status else f"{status} (baseline {old_status})"
                    extra = f" {1e3 * old / count:10.3f} {old / seconds:6.1f}"
                else:
                    seconds, status = cpu_time(["alignment", *rest], repeats)
                print(f"{name:<48} {seconds:9.3f} {1e3 * seconds / count:10.3f}{extra}  {status}")
                sys.stdout.flush()
        spec = tmp / "long_bspline.toml"
        spec.write_text(LONG_BSPLINE)
        for interval in ("150", "10", "1"):
            seconds, status = cpu_time(["design", str(spec), "--export", str(tmp / "a.csv"), "--interval", interval],
                                       args.repeats)
            rows = sum(1 for _ in open(tmp / "a.csv")) - 1 if status == 0 else 0
            extra = f" {'':>10} {'':>6}" if args.baseline else ""
            print(f"{f'long B-spline CSV, --interval {interval} ({rows:,} rows)':<48} {seconds:9.3f} {'':>10}{extra}  "
                  f"{status}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
