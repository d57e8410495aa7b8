"""The same work done by what an engineer would use instead of easement.

Each ``make_*`` function takes a designed :class:`~easement.curves.TransitionCurve`
and returns a callable ``f(x) -> dict`` (or ``None`` when the library is not
installed) that computes, at abscissae ``x`` in metres:

* ``"y"``: the ordinates;
* ``"derivs"``: y, y', y'', y''' (derivatives with respect to x);
* ``"curvature+z"``: κ and z = v³ dκ/dl (Eq. 16), from the library's derivatives
  and the same numpy formulas for every library.

Libraries without a bulk evaluator (ezdxf, OpenCascade, geomdl) are called once
per point, as their users must.  The C loop is compiled here with the system
compiler; nothing is downloaded.
"""

from __future__ import annotations

import ctypes
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
WORKS = ("y", "derivs", "curvature+z")


def _geometry(d1, d2, d3, v3):
    """κ and z from derivative arrays (the formulas of Eq. 16, plain numpy, fresh arrays)."""
    w = 1.0 + d1 * d1
    kappa = d2 / w**1.5
    z = v3 * (d3 * w - 3.0 * d1 * d2 * d2) / w**3
    return {"curvature": kappa, "z": z}


def _finish(work, d, v3):
    if work == "y":
        return {"y": d[0]}
    if work == "derivs":
        return {"y": d[0], "dy": d[1], "d2y": d[2], "d3y": d[3]}
    return _geometry(d[1], d[2], d[3], v3)


# ----------------------------------------------------------------- easement
def make_easement(curve, work, speed, out=None, engine="numpy"):
    """easement.batch.evaluate (``speed`` in m/s) with ``engine``; returns ``(run, quantities)``, or
    ``(None, quantities)`` for the numba engine where numba is not installed."""
    from easement import batch
    from easement.kernels import compiled

    quantities = {"y": ("y",), "derivs": ("y", "dy", "d2y", "d3y"), "curvature+z": ("curvature", "z")}[work]
    if engine == "numba" and not compiled.available():
        return None, quantities

    def run(x, out=out):
        return batch.evaluate(curve, x, quantities=quantities, speed=speed, out=out, engine=engine)

    return run, quantities


# -------------------------------------------------------------------- numpy
def _power_in_t(curve):
    """Monomial coefficients of y in t = x/Δ (one span), and of d^r y/dx^r for r = 1, 2, 3."""
    from easement.kernels import bernstein

    a = bernstein.to_power(curve.ordinates)
    out = [a]
    for r in range(1, 4):
        prev = out[-1]
        if prev.size <= 1:
            out.append(np.zeros(1))
            continue
        out.append(np.arange(1, prev.size) * prev[1:] / curve.delta)
    return out


def make_numpy_horner(curve, work, v3):
    """Plain numpy Horner on the monomial form in t, fresh arrays at every step (as a user writes it)."""
    if curve.form != "bezier":
        return None
    coefs = _power_in_t(curve)
    inv = 1.0 / curve.delta
    orders = {"y": (0,), "derivs": (0, 1, 2, 3), "curvature+z": (1, 2, 3)}[work]

    def horner(c, t):
        acc = np.full_like(t, c[-1])
        for a in c[-2::-1]:
            acc = acc * t + a
        return acc

    def run(x):
        t = x * inv
        d = {r: horner(coefs[r], t) for r in orders}
        return _finish(work, d, v3)

    return run


# ---------------------------------------------------------------------- C
class CLoop:
    """The single-thread C loop of kernel.c, built for one degree with the system compiler."""

    def __init__(self, degree: int, folder: Path):
        cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
        if cc is None:
            raise RuntimeError("no C compiler (cc or gcc) on PATH")
        lib = folder / f"kernel{degree}.so"
        cmd = [cc, "-O3", "-march=native", "-fno-math-errno", "-shared", "-fPIC", f"-DDEGREE={degree}",
               str(HERE / "kernel.c"), "-o", str(lib), "-lm"]
        subprocess.run(cmd, check=True, capture_output=True)
        self.command = " ".join(cmd[:6] + [f"-DDEGREE={degree}"])
        self.lib = ctypes.CDLL(str(lib))
        dp, lg, db = ctypes.POINTER(ctypes.c_double), ctypes.c_long, ctypes.c_double
        self.lib.eval_y.argtypes = [dp, lg, db, dp, dp]
        self.lib.eval_derivs.argtypes = [dp, lg, db, dp, dp, dp, dp, dp, dp, dp, dp]
        self.lib.eval_kz.argtypes = [dp, lg, db, dp, dp, dp, db, dp, dp]


def compile_c(degree: int, folder: Path) -> CLoop | None:
    try:
        return CLoop(degree, folder)
    except (RuntimeError, OSError, subprocess.CalledProcessError):
        return None


def make_c_loop(curve, work, v3, loop: CLoop, reuse: bool):
    if loop is None or curve.form != "bezier":
        return None
    coefs = [np.ascontiguousarray(c, dtype=float) for c in _power_in_t(curve)]
    ptr = lambda a: a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    cp = [ptr(c) for c in coefs]
    inv = 1.0 / curve.delta
    names = {"y": ("y",), "derivs": ("y", "dy", "d2y", "d3y"), "curvature+z": ("curvature", "z")}[work]
    buffers = {}

    def run(x):
        n = x.size
        if reuse:
            if not buffers or buffers[names[0]].size != n:
                buffers.clear()
                buffers.update({q: np.empty(n) for q in names})
            out = buffers
        else:
            out = {q: np.empty(n) for q in names}
        xp = ptr(x)
        if work == "y":
            loop.lib.eval_y(xp, n, inv, cp[0], ptr(out["y"]))
        elif work == "derivs":
            loop.lib.eval_derivs(xp, n, inv, cp[0], cp[1], cp[2], cp[3], *(ptr(out[q]) for q in names))
        else:
            loop.lib.eval_kz(xp, n, inv, cp[1], cp[2], cp[3], v3, ptr(out["curvature"]), ptr(out["z"]))
        return out

    return run


# -------------------------------------------------------------------- scipy
def _scipy_bspline(curve):
    from scipy.interpolate import BSpline

    return BSpline(curve.knots * curve.delta, curve.ordinates, curve.degree, extrapolate=False)


def make_scipy_bspline(curve, work, v3):
    try:
        spl = _scipy_bspline(curve)
    except ImportError:
        return None
    orders = {"y": (0,), "derivs": (0, 1, 2, 3), "curvature+z": (1, 2, 3)}[work]

    def run(x):
        return _finish(work, {r: spl(x, nu=r) for r in orders}, v3)

    return run


def make_scipy_ppoly(curve, work, v3):
    try:
        from scipy.interpolate import BPoly, PPoly
    except ImportError:
        return None
    # From the Bernstein pieces (PPoly.from_spline goes through FITPACK, which takes degree <= 5 only).
    pieces = np.stack([seg.ordinates for seg in curve.segments()], axis=1)  # (degree + 1, spans)
    pp = PPoly.from_bernstein_basis(BPoly(pieces, curve.breakpoints, extrapolate=False))
    orders = {"y": (0,), "derivs": (0, 1, 2, 3), "curvature+z": (1, 2, 3)}[work]

    def run(x):
        return _finish(work, {r: pp(x, nu=r) for r in orders}, v3)

    return run


# ------------------------------------------------------------------- bezier
def make_bezier(curve, work, v3):
    """The ``bezier`` package: Curve.evaluate_multi on the curve and its hodographs (Bézier form only)."""
    if curve.form != "bezier":
        return None
    try:
        import bezier
    except ImportError:
        return None
    nodes = np.asfortranarray(curve.control_points.T)
    curves, current = [], nodes
    for r in range(4):
        curves.append(bezier.Curve(np.asfortranarray(current), degree=current.shape[1] - 1) if current.shape[1] > 1
                      else None)
        n = current.shape[1] - 1
        current = n * np.diff(current, axis=1) if n > 0 else np.zeros((2, 1))
    orders = {"y": (0,), "derivs": (0, 1, 2, 3), "curvature+z": (1, 2, 3)}[work]
    inv = 1.0 / curve.delta

    def run(x):
        s = x * inv
        d = {}
        for r in orders:
            c = curves[r]
            d[r] = c.evaluate_multi(s)[1] * inv**r if c is not None else np.zeros_like(s)
        return _finish(work, d, v3)

    return run


# -------------------------------------------------------------------- ezdxf
def make_ezdxf(curve, work, v3):
    """ezdxf.math.BSpline (its Cython accelerator): points() and derivatives() over all t, Vec3 per point."""
    try:
        from ezdxf.math import BSpline
    except ImportError:
        return None
    points = [(float(x), float(y), 0.0) for x, y in curve.control_points]
    spl = BSpline(points, order=curve.degree + 1, knots=curve.knots.tolist())
    inv = 1.0 / curve.delta
    n = 0 if work == "y" else 3

    def run(x):
        t = (x * inv).tolist()
        if n == 0:
            y = np.array([p.y for p in spl.points(t)])
            return {"y": y}
        rows = np.array([[v.y for v in ders] for ders in spl.derivatives(t, n=3)])
        d = {r: rows[:, r] * inv**r for r in range(4)}
        return _finish(work, d, v3)

    return run


# -------------------------------------------------------------- OpenCascade
def _occ_curve(curve):
    from OCP.Geom import Geom_BSplineCurve
    from OCP.gp import gp_Pnt

    try:  # OCP 7.8+: the arrays live in OCP.collections
        from OCP.collections import Array1_double as TColStd_Array1OfReal
        from OCP.collections import Array1_gp_Pnt as TColgp_Array1OfPnt
        from OCP.collections import Array1_int as TColStd_Array1OfInteger
    except ImportError:
        from OCP.TColgp import TColgp_Array1OfPnt
        from OCP.TColStd import TColStd_Array1OfInteger, TColStd_Array1OfReal

    pts = curve.control_points
    poles = TColgp_Array1OfPnt(1, len(pts))
    for i, (x, y) in enumerate(pts, start=1):
        poles.SetValue(i, gp_Pnt(float(x), float(y), 0.0))
    values, counts = np.unique(curve.knots, return_counts=True)
    u, m = TColStd_Array1OfReal(1, values.size), TColStd_Array1OfInteger(1, values.size)
    for i, (k, c) in enumerate(zip(values, counts), start=1):
        u.SetValue(i, float(k))
        m.SetValue(i, int(c))
    return Geom_BSplineCurve(poles, u, m, curve.degree)


def make_occ(curve, work, v3):
    """OpenCascade Geom_BSplineCurve: D0 or D3 once per point (it has no bulk evaluator)."""
    try:
        from OCP.gp import gp_Pnt, gp_Vec
    except ImportError:
        return None
    geom = _occ_curve(curve)
    inv = 1.0 / curve.delta
    p, v1, v2, v3v = gp_Pnt(), gp_Vec(), gp_Vec(), gp_Vec()

    def run(x):
        t = (x * inv).tolist()
        if work == "y":
            y = np.empty(len(t))
            for i, u in enumerate(t):
                geom.D0(u, p)
                y[i] = p.Y()
            return {"y": y}
        rows = np.empty((len(t), 4))
        for i, u in enumerate(t):
            geom.D3(u, p, v1, v2, v3v)
            rows[i] = (p.Y(), v1.Y(), v2.Y(), v3v.Y())
        d = {r: rows[:, r] * inv**r for r in range(4)}
        return _finish(work, d, v3)

    return run


# ------------------------------------------------------------------- geomdl
def make_geomdl(curve, work, v3):
    """geomdl BSpline.Curve, one call per point (pure Python)."""
    try:
        from geomdl import BSpline
    except ImportError:
        return None
    c = BSpline.Curve()
    c.degree = curve.degree
    c.ctrlpts = [[float(x), float(y)] for x, y in curve.control_points]
    c.knotvector = curve.knots.tolist()
    inv = 1.0 / curve.delta

    def run(x):
        t = (x * inv).tolist()
        if work == "y":
            return {"y": np.array([c.evaluate_single(u)[1] for u in t])}
        rows = np.array([[d[1] for d in c.derivatives(u, order=3)] for u in t])
        return _finish(work, {r: rows[:, r] * inv**r for r in range(4)}, v3)

    return run


# ------------------------------------------------------------- arc length
def length_scipy_quad(curve):
    try:
        from scipy.integrate import quad
    except ImportError:
        return None
    spl = _scipy_bspline(curve)
    d1 = spl.derivative()
    points = list(curve.breakpoints[1:-1])

    def run():
        f = lambda x: np.sqrt(1.0 + d1(x) ** 2)
        return quad(f, 0.0, curve.delta, epsabs=0.0, epsrel=1e-13, limit=200, points=points or None)[0]

    return run


def length_occ(curve):
    try:
        from OCP.GCPnts import GCPnts_AbscissaPoint
        from OCP.GeomAdaptor import GeomAdaptor_Curve
    except ImportError:
        return None
    adaptor = GeomAdaptor_Curve(_occ_curve(curve))
    return lambda: GCPnts_AbscissaPoint.Length_s(adaptor, 1e-12)


# --------------------------------------------------------------- stations
def stations_occ(curve):
    """GCPnts_AbscissaPoint per station, chained from the previous station's parameter, then D0."""
    try:
        from OCP.GCPnts import GCPnts_AbscissaPoint
        from OCP.GeomAdaptor import GeomAdaptor_Curve
        from OCP.gp import gp_Pnt
    except ImportError:
        return None
    adaptor = GeomAdaptor_Curve(_occ_curve(curve))
    p = gp_Pnt()

    def run(stations):
        out = np.empty((stations.size, 2))
        u, s_prev = 0.0, 0.0
        for i, s in enumerate(stations.tolist()):
            ap = GCPnts_AbscissaPoint(1e-9, adaptor, s - s_prev, u)
            u, s_prev = ap.Parameter(), s
            adaptor.D0(u, p)
            out[i] = (p.X(), p.Y())
        return out

    return run
