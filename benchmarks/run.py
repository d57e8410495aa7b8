"""easement's benchmark suite: one command, a table on stdout, JSON (and a plot) on disk.

    python benchmarks/run.py            # sizes 10^3, 10^5, 10^7; 10^6 stations and designs
    python benchmarks/run.py --quick    # sizes 10^3, 10^5; 10^4 stations and designs
    python benchmarks/run.py --smoke    # seconds: sizes 10^3 only (what the test suite runs)

Every figure is the median, minimum and maximum wall time over repeated runs of
the same work, and beside it the same work done in the same run by scipy
(BSpline, PPoly), the ``bezier`` package, ezdxf's BSpline, OpenCascade's
Geom_BSplineCurve (per point), geomdl (small N only), plain numpy Horner and a
C loop compiled here with the system compiler (fresh output arrays, and reused
ones).  Libraries that are not installed are reported as such and skipped.
The suite asserts nothing about time: it measures.

Options: ``--json PATH`` (default ``benchmarks/results.json``), ``--plot PATH``
(default ``docs/performance.svg`` for a full run and no plot for ``--quick``/``--smoke``,
so a quick run never overwrites the documented figure; needs matplotlib), ``--no-plot``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
if (ROOT / "src").is_dir():
    sys.path.insert(0, str(ROOT / "src"))

import baselines  # noqa: E402

from easement import batch, construct  # noqa: E402
from easement.curves import TransitionCurve  # noqa: E402
from easement.io.atomic import atomic_path, write_text  # noqa: E402
from easement.reference import example_conditions  # noqa: E402

SPEED = 120 / 3.6  # m/s, the paper's 120 km/h
#: Per-point Python loops are run only up to these sizes (they would take minutes beyond).
PER_POINT_LIMIT = {"ezdxf BSpline": 100_000, "OpenCascade (per point)": 100_000, "geomdl": 1_000}


# ------------------------------------------------------------------ timing
def measure(fn, repeats: int, budget_s: float = 20.0):
    """Median, min and max wall time of ``fn()`` over ``repeats`` runs (fewer if one run exceeds the budget)."""
    fn()  # warm up: caches, page faults of the first allocation, lazy imports
    times = []
    start = time.perf_counter()
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
        if time.perf_counter() - start > budget_s and len(times) >= 3:
            break
    return {"median_s": float(np.median(times)), "min_s": float(np.min(times)),
            "max_s": float(np.max(times)), "repeats": len(times)}


def machine() -> dict:
    info = {"python": platform.python_version(), "numpy": np.__version__, "platform": platform.platform()}
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            key, _, value = line.partition(":")
            if key.strip() in ("Model name", "CPU(s)", "Thread(s) per core", "L1d cache", "L2 cache", "L3 cache"):
                info[key.strip()] = value.strip()
    except (OSError, subprocess.CalledProcessError):
        info["Model name"] = platform.processor()
    try:
        config = np.show_config(mode="dicts")
        blas = config["Build Dependencies"]["blas"]
        info["blas"] = f"{blas.get('name')} {blas.get('version')}"
    except Exception:  # noqa: BLE001 - older numpy: no dict mode
        info["blas"] = "unknown"
    try:
        import scipy

        info["scipy"] = scipy.__version__
    except ImportError:
        pass
    for name in ("bezier", "ezdxf", "geomdl", "OCP"):
        try:
            module = __import__(name)
            info[name] = getattr(module, "__version__", "installed")
        except ImportError:
            info[name] = "not installed"
    try:
        cc = subprocess.run(["cc", "--version"], capture_output=True, text=True, check=True).stdout.splitlines()[0]
        info["cc"] = cc
    except (OSError, subprocess.CalledProcessError, IndexError):
        info["cc"] = "not found"
    info["load_average_start"] = os.getloadavg()[0]
    return info


# ------------------------------------------------------------------ curves
def septic() -> TransitionCurve:
    """The paper's case e as a Bézier curve: degree 7, the issue's reference curve."""
    return construct.design(example_conditions("e"), "bezier")


def bezier_of_degree(degree: int) -> TransitionCurve:
    """A smooth transition-like Bézier curve of any degree (ordinates of a line plus a bump)."""
    delta = 800.0
    k = np.arange(degree + 1) / degree
    ordinates = delta * (0.3 * k - 0.2 * k**3 + 0.05 * np.sin(3 * k))
    return TransitionCurve("bezier", degree, delta, [0.0] * (degree + 1) + [1.0] * (degree + 1), ordinates)


# ------------------------------------------------------------------- works
def evaluation_rows(curve, sizes, repeats, c_loop, works=baselines.WORKS, with_slow=True):
    """Every implementation of each evaluation work at each size."""
    rows = []
    v3 = SPEED**3
    for n in sizes:
        x = np.linspace(0.0, curve.delta, n)
        for work in works:
            impls = []
            run, names = baselines.make_easement(curve, work, SPEED)
            impls.append(("easement", run))
            out = {q: np.empty(n) for q in names}
            impls.append(("easement out=", lambda x, run=run, out=out: run(x, out=out)))
            fast, _ = baselines.make_easement(curve, work, SPEED, engine="numba")
            impls.append(("easement numba", fast))
            impls.append(("numpy Horner", baselines.make_numpy_horner(curve, work, v3)))
            impls.append(("C loop", baselines.make_c_loop(curve, work, v3, c_loop, reuse=False)))
            impls.append(("C loop reused", baselines.make_c_loop(curve, work, v3, c_loop, reuse=True)))
            impls.append(("scipy BSpline", baselines.make_scipy_bspline(curve, work, v3)))
            impls.append(("scipy PPoly", baselines.make_scipy_ppoly(curve, work, v3)))
            impls.append(("bezier", baselines.make_bezier(curve, work, v3)))
            if with_slow:
                impls.append(("ezdxf BSpline", baselines.make_ezdxf(curve, work, v3)))
                impls.append(("OpenCascade (per point)", baselines.make_occ(curve, work, v3)))
                impls.append(("geomdl", baselines.make_geomdl(curve, work, v3)))
            reference = None
            for name, fn in impls:
                row = {"work": work, "n": n, "impl": name, "unit": "points"}
                if fn is None:
                    row["note"] = "not installed"
                elif n > PER_POINT_LIMIT.get(name, math.inf):
                    row["note"] = f"per-point Python loop: run up to N = {PER_POINT_LIMIT[name]:.0e} only"
                else:
                    result = fn(x)
                    if reference is None:
                        reference = result
                    row["max_rel_diff"] = max(
                        float(np.max(np.abs(result[q] - reference[q])) / max(np.max(np.abs(reference[q])), 1e-300))
                        for q in reference
                    )
                    slow = name in PER_POINT_LIMIT
                    row.update(measure(lambda: fn(x), 3 if slow else repeats(n)))
                rows.append(row)
    return rows


def length_rows(repeats):
    rows = []
    for label, curve in (("septic (case e, Bézier)", septic()),
                         ("case c, cubic B-spline", construct.design(example_conditions("c"), "bspline"))):
        reference = batch.lengths(curve)
        impls = [
            ("easement", lambda c=curve: batch.lengths(c)),
            ("easement TransitionCurve (new curve each call)",
             lambda c=curve: TransitionCurve(c.form, c.degree, c.delta, c.knots, c.ordinates).length()),
            ("scipy quad (BSpline derivative)", baselines.length_scipy_quad(curve)),
            ("OpenCascade GCPnts_AbscissaPoint.Length", baselines.length_occ(curve)),
        ]
        for name, fn in impls:
            row = {"work": "length", "n": 1, "impl": name, "curve": label, "unit": "curves"}
            if fn is None:
                row["note"] = "not installed"
            else:
                row["rel_error"] = abs(fn() - reference) / reference
                row.update(measure(fn, repeats))
            rows.append(row)
    return rows


def station_rows(count, repeats):
    curve = septic()
    total = batch.lengths(curve)
    stations = np.linspace(0.0, total, count)
    reference = batch.point_at_station(curve, stations)
    rows = []
    impls = [
        ("easement", lambda s: batch.point_at_station(curve, s), count),
        ("easement TransitionCurve.point_at_station", lambda s: curve.point_at_station(s), min(count, 100_000)),
        ("OpenCascade GCPnts_AbscissaPoint (per station)", baselines.stations_occ(curve), min(count, 20_000)),
    ]
    for name, fn, m in impls:
        row = {"work": "stations -> points", "n": count, "impl": name, "unit": "stations"}
        if fn is None:
            row["note"] = "not installed"
            rows.append(row)
            continue
        sub = stations[:: max(1, count // m)][:m]
        got = fn(sub)
        want = reference[:: max(1, count // m)][:m]
        row["max_abs_error_m"] = float(np.max(np.abs(got - want)))
        timing = measure(lambda: fn(sub), repeats if m == count else 3)
        if m != count:  # measured on m stations: scale to the full count (cost is linear per station)
            row["note"] = f"measured on {m} stations, scaled to {count}"
            timing = {k: (v * count / m if k.endswith("_s") else v) for k, v in timing.items()}
        row.update(timing)
        rows.append(row)
    return rows


def design_columns(case: str, count: int, seed: int = 1):
    rng = np.random.default_rng(seed)
    if case == "c":
        return {"delta": rng.uniform(400, 700, count), "start_y": 0.0, "start_angle": rng.uniform(5, 30, count),
                "start_radius": rng.uniform(-2000, -500, count), "end_y": 0.0, "end_angle": 0.0,
                "end_radius": rng.uniform(300, 900, count)}
    if case == "e":
        return {"delta": rng.uniform(800, 1200, count), "case": "e", "start_angle": rng.uniform(10, 30, count),
                "end_y": 0.0, "end_angle": rng.uniform(-35, -10, count)}
    return {"delta": rng.uniform(80, 300, count), "case": "a", "start_angle": rng.uniform(-30, 30, count),
            "end_radius": rng.uniform(150, 2000, count)}


def design_rows(count, repeats, loop_count=2_000):
    rows = []
    for case, label in (("c", "case c (closed form, Bézier)"), ("e", "case e (closed form, Bézier)"),
                        ("a", "case a (general solver, Bézier)")):
        columns = design_columns(case, count)
        fn = lambda columns=columns: batch.design(columns)
        row = {"work": "designs", "n": count, "impl": "easement batch.design", "case": label, "unit": "designs"}
        row.update(measure(fn, repeats))
        rows.append(row)
        m = min(count, loop_count)
        some = {k: (v if np.ndim(v) == 0 else v[:m]) for k, v in columns.items()}
        spec_rows = batch.design(some)
        singles = [spec_rows.curve(i).conditions for i in range(m)]
        loop = lambda: [construct.design(c) for c in singles]
        timing = measure(loop, 3)
        timing = {k: (v * count / m if k.endswith("_s") else v) for k, v in timing.items()}
        rows.append({"work": "designs", "n": count, "impl": "construct.design in a loop", "case": label,
                     "unit": "designs", "note": f"measured on {m} designs, scaled to {count}", **timing})
    return rows


def web_rows(repeats):
    """What ``POST /api/design`` computes for one transition at 200 samples, in-process: the exact code path
    (``easement.web.service.design_view``: spec parsing, design, summary, samples for the charts), for the
    paper's cases c (B-spline) and e (septic Bézier); then the older, narrower figure (design + batch.analyze)."""
    from easement.web import service

    cases = service.case_specs()
    rows = []
    for case in ("c", "e"):
        spec = cases[case]["spec"]
        row = {"work": "web redesign (design_view, 200 samples)", "n": 1, "impl": "easement web design_view",
               "case": f"case {case}", "unit": "transitions"}
        row.update(measure(lambda spec=spec: service.design_view(spec, samples=200), repeats))
        rows.append(row)
    conditions = example_conditions("e")
    t = np.linspace(0.0, 1.0, 200)

    def fast():
        curve = construct.design(conditions)
        return batch.analyze(curve, t=t, speed=SPEED)

    row = {"work": "design + analyse at 200 points", "n": 1, "impl": "easement design + batch.analyze",
           "unit": "transitions"}
    row.update(measure(fast, repeats))
    rows.append(row)
    return rows


def degree_rows(n, degrees, repeats, folder):
    rows = []
    v3 = SPEED**3
    for degree in degrees:
        curve = bezier_of_degree(degree)
        loop = baselines.compile_c(degree, folder)
        x = np.linspace(0, curve.delta, n)
        run, _ = baselines.make_easement(curve, "curvature+z", SPEED)
        fast, _ = baselines.make_easement(curve, "curvature+z", SPEED, engine="numba")
        for name, fn in (("easement", run), ("easement numba", fast),
                         ("numpy Horner", baselines.make_numpy_horner(curve, "curvature+z", v3)),
                         ("C loop", baselines.make_c_loop(curve, "curvature+z", v3, loop, reuse=False)),
                         ("scipy BSpline", baselines.make_scipy_bspline(curve, "curvature+z", v3)),
                         ("scipy PPoly", baselines.make_scipy_ppoly(curve, "curvature+z", v3))):
            row = {"work": "curvature+z by degree", "n": n, "degree": degree, "impl": name, "unit": "points"}
            if fn is None:
                row["note"] = "not available"
            else:
                row.update(measure(lambda: fn(x), repeats))
            rows.append(row)
    return rows


# ------------------------------------------------------------------ report
def rate(row):
    return row["n"] / row["median_s"] if row.get("median_s") else None


def print_table(rows):
    groups = {}
    for row in rows:
        key = (row["work"], row["n"], row.get("case") or row.get("curve") or "", row.get("degree", ""))
        groups.setdefault(key, []).append(row)
    for (work, n, label, degree), group in groups.items():
        title = f"{work}  N = {n:,}" + (f"  {label}" if label else "") + (f"  degree {degree}" if degree else "")
        print(f"\n{title}")
        print(f"  {'implementation':46s} {'median':>11s} {'min':>11s} {'max':>11s} {'per second':>12s} {'easement is':>12s}")
        base = next((r for r in group if r["impl"].startswith("easement") and r.get("median_s")), None)
        for r in group:
            if r.get("median_s") is None:
                print(f"  {r['impl']:46s} {'—':>11s}   {r.get('note', '')}")
                continue
            per = rate(r)
            ratio = r["median_s"] / base["median_s"] if base else float("nan")
            print(f"  {r['impl']:46s} {_t(r['median_s']):>11s} {_t(r['min_s']):>11s} {_t(r['max_s']):>11s} "
                  f"{_r(per):>12s} {ratio:>10.2f}×" + (f"   {r['note']}" if r.get("note") else ""))


def _t(seconds):
    if seconds >= 1:
        return f"{seconds:.3f} s"
    if seconds >= 1e-3:
        return f"{seconds * 1e3:.3f} ms"
    return f"{seconds * 1e6:.1f} µs"


def _r(per):
    if per is None:
        return "—"
    for scale, unit in ((1e9, "G"), (1e6, "M"), (1e3, "k")):
        if per >= scale:
            return f"{per / scale:.2f} {unit}/s"
    return f"{per:.1f} /s"


def targets(rows):
    """The issue's targets, evaluated on this run's figures."""

    def med(work, n, impl, **extra):
        for r in rows:
            if r["work"] == work and r["n"] == n and r["impl"] == impl and r.get("median_s") and \
                    all(r.get(k) == v for k, v in extra.items()):
                return r["median_s"]
        return None

    out = []
    sizes = sorted({r["n"] for r in rows if r["work"] == "curvature+z" and r["n"] >= 100_000})
    for n in sizes:
        e = med("curvature+z", n, "easement")
        for impl, want, kind in (("scipy BSpline", 10, "faster"), ("scipy PPoly", 2, "faster"), ("C loop", 4, "within")):
            b = med("curvature+z", n, impl)
            if e and b:
                ratio = b / e if kind == "faster" else e / b
                met = ratio >= want if kind == "faster" else ratio <= want
                text = f"curvature+z N={n:,}: easement {ratio:.2f}× " + ("faster than" if kind == "faster" else "the time of") \
                    + f" {impl} (target {'≥' if kind == 'faster' else '≤'} {want}×)"
                out.append({"target": text, "ratio": ratio, "met": met})
        fast, c = med("curvature+z", n, "easement numba"), med("curvature+z", n, "C loop")
        if fast and c:  # the optional compiled engine: within 1.5x of the C loop (issue 11)
            ratio = fast / c
            out.append({"target": f"curvature+z N={n:,}: easement numba (optional) {ratio:.2f}× the time of C loop "
                                  "(target ≤ 1.5×)", "ratio": ratio, "met": ratio <= 1.5})
    for r in rows:
        if r["work"] == "stations -> points" and r["impl"] == "easement" and r.get("median_s"):
            occ = med("stations -> points", r["n"], "OpenCascade GCPnts_AbscissaPoint (per station)")
            if occ:
                ratio = occ / r["median_s"]
                out.append({"target": f"{r['n']:,} stations -> points: easement {ratio:.1f}× faster than OpenCascade "
                                      "per station (target ≥ 20×)", "ratio": ratio, "met": ratio >= 20})
        if r["work"] == "designs" and r["impl"] == "easement batch.design" and r.get("median_s"):
            per = r["n"] / r["median_s"]
            closed = "closed" in r["case"]
            out.append({"target": f"designs, {r['case']}: {per / 1e6:.1f} M designs/s"
                                  + (" (target ≥ 10 M/s)" if closed else " (general solver: no target)"),
                        "ratio": per, "met": per >= 1e7 if closed else None})
        if r["work"] == "web redesign (design_view, 200 samples)" and r.get("median_s"):
            out.append({"target": f"the web's redesign of one transition ({r['case']}, service.design_view at 200 "
                                  f"samples): {r['median_s'] * 1e3:.3f} ms median (target < 1 ms)",
                        "ratio": r["median_s"], "met": r["median_s"] < 1e-3})
    return out


def plot(rows, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    by_n = [r for r in rows if r["work"] == "curvature+z" and r.get("median_s")]
    for impl in dict.fromkeys(r["impl"] for r in by_n):
        pts = sorted((r["n"], r["median_s"] / r["n"] * 1e9) for r in by_n if r["impl"] == impl)
        if len(pts) > 1:
            left.loglog(*zip(*pts), marker="o", label=impl)
    left.set_xlabel("points N")
    left.set_ylabel("ns per point (median)")
    left.set_title("curvature and z of the septic (case e)")
    left.grid(True, which="both", alpha=0.3)
    left.legend(fontsize=6, ncol=2, loc="upper right", framealpha=0.85)
    by_d = [r for r in rows if r["work"] == "curvature+z by degree" and r.get("median_s")]
    for impl in dict.fromkeys(r["impl"] for r in by_d):
        pts = sorted((r["degree"], r["median_s"] / r["n"] * 1e9) for r in by_d if r["impl"] == impl)
        right.semilogy(*zip(*pts), marker="o", label=impl)
    if by_d:
        right.set_title(f"curvature and z at N = {by_d[0]['n']:,}, Bézier curves")
    right.set_xlabel("degree")
    right.set_ylabel("ns per point (median)")
    right.grid(True, which="both", alpha=0.3)
    right.legend(fontsize=7)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=Path(path).suffix.lstrip(".") or "svg")
    plt.close(fig)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--quick", action="store_true", help="sizes 10^3 and 10^5, 10^4 stations and designs")
    mode.add_argument("--smoke", action="store_true", help="seconds: size 10^3 only (a smoke test)")
    parser.add_argument("--json", default=str(HERE / "results.json"), help="where to write the JSON results")
    parser.add_argument("--plot", default=None,
                        help="where to write the plot (default: docs/performance.svg for a full run, none otherwise)")
    parser.add_argument("--no-plot", action="store_true", help="do not write the plot")
    args = parser.parse_args(argv)
    if args.plot is None and not (args.smoke or args.quick):
        args.plot = str(ROOT / "docs" / "performance.svg")  # only the full run writes the documented figure
    if args.plot is None:
        args.no_plot = True

    if args.smoke:
        sizes, count, scale_sizes, degrees = [1_000], 1_000, [], [3, 7]
        repeats = lambda n: 3
        few = 3
    elif args.quick:
        sizes, count, scale_sizes, degrees = [1_000, 100_000], 10_000, [10_000], [3, 5, 7, 9]
        repeats = lambda n: 15 if n <= 100_000 else 5
        few = 15
    else:
        sizes, count, scale_sizes, degrees = [1_000, 100_000, 10_000_000], 1_000_000, [10_000, 1_000_000], \
            [3, 4, 5, 6, 7, 8, 9]
        repeats = lambda n: 31 if n <= 1_000 else 15 if n <= 100_000 else 7
        few = 15

    info = machine()
    curve = septic()
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        c_loop = baselines.compile_c(curve.degree, Path(folder))
        info["c_flags"] = c_loop.command if c_loop else "no C compiler"
        rows += evaluation_rows(curve, sizes, repeats, c_loop)
        if scale_sizes:
            rows += evaluation_rows(curve, scale_sizes, repeats, c_loop, works=("curvature+z",), with_slow=False)
        rows += length_rows(repeats(1_000))
        rows += station_rows(count, 5 if count >= 1_000_000 else few)
        rows += design_rows(count, 7 if count >= 1_000_000 else few, 200 if args.smoke else 2_000)
        rows += web_rows(301 if not args.smoke else 21)
        rows += degree_rows(100_000 if not args.smoke else 1_000, degrees, 7 if not args.smoke else 3, Path(folder))
    info["load_average_end"] = os.getloadavg()[0]

    print(f"easement benchmarks — {info.get('Model name', '?')}, numpy {info['numpy']}, BLAS {info['blas']}, "
          f"load {info['load_average_start']:.2f} → {info['load_average_end']:.2f}")
    print_table(rows)
    goals = targets(rows)
    if goals:
        print("\ntargets (issue 4), this run:")
        for g in goals:
            flag = "—" if g["met"] is None else ("met" if g["met"] else "NOT met")
            print(f"  [{flag}] {g['target']}")
    write_text(args.json, json.dumps({"machine": info, "mode": "smoke" if args.smoke else "quick" if args.quick else "full",
                                      "results": rows, "targets": goals}, indent=1, default=str) + "\n")
    print(f"\nwrote {args.json}")
    if not args.no_plot:
        try:
            plot(rows, args.plot)
            print(f"wrote {args.plot}")
        except ImportError:
            print("no plot: matplotlib is not installed (pip install easement[plot])")
    return 0


if __name__ == "__main__":
    sys.exit(main())
