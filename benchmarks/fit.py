"""Survey fits at scale: points per second of ``easement fit`` on one worker and on several (a Dask LocalCluster).

    .venv/bin/python benchmarks/fit.py [--km 20] [--spacing 0.5] [--noise 0.01] [--workers 1 2] [--rounds 1]
                                       [--baseline SRC]

A synthetic route (lines, clothoid transitions of 30-300 m, arcs of 150 m-5 km, as tests/fitting/survey.py makes
them) is sampled every ``--spacing`` m with Gaussian noise across it and written as a CSV of easting, northing.
The benchmark then times what a user runs, ``easement fit POINTS.csv --json``, in a fresh process (reading the
points, ordering them, the windows of 3 km overlapping by 600 m, their joins, the JSON):

* one worker: ``--scheduler serial``;
* as many workers as this machine has CPUs: no ``--scheduler``, the command's own default (it starts a
  ``dask.distributed.LocalCluster``, whose start is part of the time);
* any other N: a LocalCluster of N single-threaded workers started by the benchmark, passed as
  ``--scheduler tcp://...`` (its start not timed).

Printed per run: windows, elements found against the truth, RMS (m), wall seconds, CPU seconds of the command's
process tree (its own and its waited-for children's: the cluster's workers when the command starts them, not those
of a cluster started here), points per wall second and, for one worker, points per CPU-second.  With
``--baseline SRC`` (the ``src`` of a worktree of another commit) every run is made with it too, interleaved, and
the ratios of the minima over ``--rounds`` are printed.  A run that is refused prints its one-line error, its
time, and leaves no ratio.  The issue's figure is ``--km 100 --spacing 0.25``
(about 400,000 points).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))


def route(km: float, spacing: float, noise: float, seed: int = 1):
    """``(truth, points)``: the synthetic route and its survey."""
    from fitting.survey import random_route, survey

    rng = np.random.default_rng(seed)
    curves = max(1, int(km * 1000 / 920))  # a curve and a straight every 920 m or so (tests/fitting/survey.py)
    truth = random_route(rng, curves=curves)
    points, _ = survey(truth, rng, spacing=spacing, noise=noise)
    return truth, points


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run(path: Path, workers: int, src: Path, address: str | None) -> tuple[dict, float, float]:
    """``(summary, wall s, CPU s)`` of ``easement fit path --json`` with the sources ``src``."""
    command = [sys.executable, "-m", "easement", "fit", str(path), "--json"]
    if workers == 1:
        command += ["--scheduler", "serial"]
    elif address is not None:
        command += ["--scheduler", address]
    env = {**os.environ, "PYTHONPATH": str(src)}
    wall, cpu = time.perf_counter(), _children_cpu()
    done = subprocess.run(command, env=env, capture_output=True, text=True, check=False)
    wall, cpu = time.perf_counter() - wall, _children_cpu() - cpu
    if done.returncode != 0:  # refused (exit 2, one line) or failed: the row says so, and the others still run
        return {"error": (done.stderr.strip().splitlines() or [f"exit {done.returncode}"])[-1]}, wall, cpu
    return json.loads(done.stdout), wall, cpu


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--km", type=float, default=20.0)
    parser.add_argument("--spacing", type=float, default=0.5)
    parser.add_argument("--noise", type=float, default=0.01)
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--rounds", type=int, default=1)
    parser.add_argument("--baseline", type=Path, help="the src folder of another version, run interleaved")
    args = parser.parse_args(argv)
    truth, points = route(args.km, args.spacing, args.noise)
    cpus = os.cpu_count() or 1
    print(f"route {truth.length / 1000:.1f} km, {len(truth.elements)} elements, {len(points)} points every "
          f"{args.spacing:g} m, noise {args.noise:g} m; {cpus} CPUs, load {os.getloadavg()[0]:.1f}")
    print(f"{'version':>9}{'workers':>8}{'windows':>9}{'elements':>10}{'RMS (m)':>10}{'wall (s)':>10}"
          f"{'CPU (s)':>9}{'points/s':>10}{'points/CPU-s':>14}{'load':>6}")
    versions = [("this", ROOT / "src")] + ([("baseline", args.baseline.resolve())] if args.baseline else [])
    best: dict = {}
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / f"route_{args.km:g}km.csv"
        np.savetxt(path, points, fmt="%.4f", delimiter=",", header="easting,northing", comments="")
        for _ in range(args.rounds):
            for workers in args.workers:
                cluster = None
                if workers > 1 and workers != cpus:
                    from dask.distributed import LocalCluster

                    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                           dashboard_address=":0")
                try:
                    for name, src in versions:
                        address = cluster.scheduler_address if cluster is not None else None
                        summary, wall, cpu = run(path, workers, src, address)
                        if "error" in summary:
                            print(f"{name:>9}{workers:>8}  after {wall:.1f} s wall, {cpu:.1f} CPU-s: "
                                  f"{summary['error']}", flush=True)
                            continue
                        windows = next((n.split()[0] for n in summary["notes"] if "windows" in n), "1")
                        found = f"{len(summary['elements'])}/{len(truth.elements)}"
                        per_cpu = f"{len(points) / cpu:.0f}" if workers == 1 else "-"
                        print(f"{name:>9}{workers:>8}{windows:>9}{found:>10}{summary['residuals']['rms']:>10.4f}"
                              f"{wall:>10.1f}{cpu:>9.1f}{len(points) / wall:>10.0f}{per_cpu:>14}"
                              f"{os.getloadavg()[0]:>6.1f}", flush=True)
                        key = (name, workers)
                        best[key] = min(best.get(key, (np.inf, np.inf)), (wall, cpu))
                finally:
                    if cluster is not None:
                        cluster.close()
    if args.baseline:
        for workers in args.workers:
            if ("this", workers) not in best or ("baseline", workers) not in best:
                continue  # one of them never gave a fit
            (w, c), (bw, bc) = best[("this", workers)], best[("baseline", workers)]
            print(f"{workers} worker(s): wall {w:.1f} against {bw:.1f} s ({w / bw:.2f}x), CPU {c:.1f} against "
                  f"{bc:.1f} s ({c / bc:.2f}x), minima of {args.rounds}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
