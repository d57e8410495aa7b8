"""``easement analyze FILE``: read (easement.io.read) → recognise → the design's summary, or the
parametric analysis; files written here by ezdxf directly, by the project's own writers where
they exist, or replaced by recording fakes to test the dispatch alone."""

import dataclasses
import json
import math
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest

from easement.cli import main
from easement.errors import EasementError
from easement.io.nurbs import SplineData
from easement.io import read
from easement.io.read import READERS, read_spline
from easement.io.spec import load_spec
from easement.limits import LIMITS

from ..app.test_design_spec import CASE_C_TOML

SPEED = 120 / 3.6
PLACE = "\n[place]\neasting = 431250.0\nnorthing = 4581000.0\nbearing = 63.5\n"


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def analyze_json(capsys, *argv):
    code, out, err = run(capsys, "analyze", *argv, "--json")
    assert code == 0 and err == "", err
    return json.loads(out)


def assert_one_line_error(code, out, err, *words):
    assert code == 2 and out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("easement: error: ") and "Traceback" not in err
    for word in words:
        assert word in lines[0], (word, lines[0])


@pytest.fixture
def spec_file(tmp_path):
    """The paper's case c (Bézier), placed at UTM-sized map coordinates."""
    path = tmp_path / "case_c.toml"
    path.write_text(CASE_C_TOML + PLACE, encoding="utf-8")
    return path


def design_summary(capsys, spec_path):
    code, out, err = run(capsys, "design", spec_path, "--json")
    assert code == 0 and err == ""
    return json.loads(out)


def write_spline_dxf(path, points, degree, knots, weights=None, layer="0", more=()):
    """A DXF with one SPLINE per (points, degree, knots, weights, layer) written by ezdxf itself."""
    import ezdxf

    doc = ezdxf.new("R2018")
    msp = doc.modelspace()
    handles = []
    for pts, p, u, w, lay in [(points, degree, knots, weights, layer), *more]:
        pts = [tuple(map(float, q)) + (() if len(q) == 3 else (0.0,)) for q in pts]
        if w is None:
            e = msp.add_open_spline(pts, p, [float(k) for k in u], dxfattribs={"layer": lay})
        else:
            e = msp.add_rational_spline(pts, [float(x) for x in w], p, [float(k) for k in u], dxfattribs={"layer": lay})
        handles.append(e.dxf.handle)
    doc.saveas(path)
    return handles


def placed_dxf(tmp_path, spec_path, name="c.dxf", knot_scale=None, reverse=False):
    placed = load_spec(spec_path).placed()
    nurbs = placed.nurbs()
    scale = placed.curve.delta if knot_scale is None else knot_scale
    knots, points = nurbs.knots * scale, nurbs.control_points
    if reverse:
        knots, points = (knots[0] + knots[-1] - knots)[::-1], points[::-1]
    path = tmp_path / name
    write_spline_dxf(path, points, nurbs.degree, knots)
    return path, placed


# ------------------------------------------------------------ the dispatch
@pytest.fixture
def fake_readers(monkeypatch):
    """Replace every reader module by a recorder that returns a fixed spline."""
    calls = []
    spline = SplineData(2, [0, 0, 0, 1, 1, 1], [[0, 0], [5, 1], [10, 0]], source="fake")
    for module, function in set(READERS.values()):
        fake = types.ModuleType(f"easement.io.{module}")

        def reader(path, module=module, **options):
            calls.append((module, path, options))
            return spline

        setattr(fake, function, reader)
        monkeypatch.setitem(sys.modules, f"easement.io.{module}", fake)
    return calls, spline


@pytest.mark.parametrize("suffix, module", [(".dxf", "dxf"), (".DXF", "dxf"), (".step", "step"), (".stp", "step"),
                                            (".STP", "step"), (".iges", "iges"), (".igs", "iges"),
                                            (".xml", "landxml"), (".json", "design_json")])
def test_read_spline_dispatches_on_the_suffix(tmp_path, fake_readers, suffix, module):
    calls, spline = fake_readers
    path = tmp_path / f"curve{suffix}"
    path.write_text("x", encoding="utf-8")
    assert read_spline(str(path)) is spline
    ((got, called_with, options),) = calls
    assert got == module and Path(called_with) == path
    expected = {"limits": LIMITS} | ({"handle": None, "layer": None} if module == "dxf" else {})
    if suffix.lower() in getattr(read, "NAMED", ()):  # files that may hold several curves
        expected["name"] = None
    assert options == expected


def test_read_spline_passes_handle_and_layer_to_dxf(tmp_path, fake_readers):
    calls, _ = fake_readers
    path = tmp_path / "a.dxf"
    path.write_text("x", encoding="utf-8")
    read_spline(path, handle="2F", layer="ROAD")
    assert calls[0][2] == {"handle": "2F", "layer": "ROAD", "limits": LIMITS}
    small = dataclasses.replace(LIMITS, max_knots=10)
    read_spline(path, limits=small)
    assert calls[1][2]["limits"] is small


def test_read_spline_errors(tmp_path, fake_readers):
    calls, _ = fake_readers
    with pytest.raises(EasementError, match=r"'road.dwg' has suffix '.dwg'; valid suffixes: .dxf, .step, .stp, "
                                            r"\.iges, \.igs, \.xml, \.json"):
        read_spline("road.dwg")
    with pytest.raises(EasementError, match=r"has suffix '\(none\)'"):
        read_spline(tmp_path / "road")
    step = tmp_path / "a.step"
    step.write_text("x", encoding="utf-8")
    with pytest.raises(EasementError, match=r"handle = '2F' applies to DXF files only, not to .step file"):
        read_spline(step, handle="2F")
    with pytest.raises(EasementError, match=r"layer = 'L' applies to DXF files only"):
        read_spline(step, layer="L")
    with pytest.raises(EasementError, match=r"'.*nowhere.xml' does not exist"):
        read_spline(tmp_path / "nowhere.xml")
    (tmp_path / "folder.json").mkdir()
    with pytest.raises(EasementError, match="is a folder, not a file"):
        read_spline(tmp_path / "folder.json")
    assert calls == []  # no reader was asked


def test_a_reader_that_breaks_its_contract(tmp_path, monkeypatch):
    fake = types.ModuleType("easement.io.step")
    fake.read_step = lambda path, limits: {"degree": 3}
    monkeypatch.setitem(sys.modules, "easement.io.step", fake)
    path = tmp_path / "a.step"
    path.write_text("x", encoding="utf-8")
    with pytest.raises(TypeError, match="step.read_step returned dict, not SplineData"):
        read_spline(path)


# ------------------------------------------------- nonparametric: DXF by ezdxf
def test_dxf_round_trip_reproduces_the_design(capsys, tmp_path, spec_file):
    design = design_summary(capsys, spec_file)
    dxf, placed = placed_dxf(tmp_path, spec_file)  # knots on [0, delta], as CAD programs like them
    got = analyze_json(capsys, dxf)
    assert got["kind"] == "nonparametric" and dxf.name in got["source"]
    frame = got["frame"]
    assert frame["origin_easting"] == 431250.0 and frame["origin_northing"] == 4581000.0
    assert frame["bearing"] == pytest.approx(63.5, abs=1e-9)
    assert frame["delta"] == pytest.approx(559.0, rel=1e-12)
    assert frame["abscissae"] == "evenly spaced" and frame["knot_domain"] == [0.0, 559.0]
    assert frame["deviation"] < 1e-9 * 559.0 and frame["plane_z"] is None
    # The design's summary, recovered from the drawing.
    assert got["form"] == design["form"] == "bezier" and got["degree"] == design["degree"] == 5
    np.testing.assert_allclose(np.array(got["control_points"]), np.array(design["control_points"]),
                               rtol=0, atol=1e-9 * 559.0)
    assert got["length"] == pytest.approx(design["length"], rel=1e-11)
    assert got["max_abs_z"]["z"] == pytest.approx(design["max_abs_z"]["z"], rel=1e-9)
    assert got["max_abs_z"]["x"] == pytest.approx(design["max_abs_z"]["x"], abs=1e-6)
    assert got["min_abs_radius"]["radius"] == pytest.approx(design["min_abs_radius"]["radius"], rel=1e-9)
    np.testing.assert_allclose(got["inflections"], design["inflections"], rtol=0, atol=1e-6)
    assert got["exceeds_comfort_limit"] is design["exceeds_comfort_limit"] is False
    assert got["speed"] == design["speed"] and got["comfort_limit"] == design["comfort_limit"]
    assert got["case"] is None and got["conditions"] is None  # a drawing does not say how it was designed


def test_dxf_text_output(capsys, tmp_path, spec_file):
    design = design_summary(capsys, spec_file)
    dxf, _ = placed_dxf(tmp_path, spec_file)
    code, out, err = run(capsys, "analyze", dxf)
    assert code == 0 and err == ""
    first = out.splitlines()[0]
    assert dxf.name in first and "a nonparametric curve y(x) (Eq. 3)" in first
    assert "the evenly spaced abscissae k/n (Eq. 2)" in first
    assert "origin easting (m)         431250.0000" in out
    assert "origin northing (m)       4581000.0000" in out
    assert "bearing of +x (deg)       63.500000000" in out
    assert "delta (m)                     559.0000" in out
    # the same summary as `easement design`
    assert "Transition curve: bezier, degree 5" in out
    assert f"  length (m)          {design['length']:14.4f}" in out
    z = design["max_abs_z"]
    assert f"  max |z| (m/s^3)     {abs(z['z']):14.4f}  at x = {z['x']:.4f} m  (z = {z['z']:.4f})" in out
    lines = out.splitlines()
    top = lines.index("Control points (local frame)") + 2
    for k, (x, y) in enumerate(design["control_points"]):  # y = 0 may read back as -1e-10: "-0.0000"
        index, xs, ys = lines[top + k].split()
        assert int(index) == k and xs == f"{x:.4f}" and float(ys) == pytest.approx(y, abs=1e-4)
    assert "PASS" in out
    out.encode("ascii")


def test_bspline_reversed_and_on_its_own_domain(capsys, tmp_path):
    spec = tmp_path / "e.toml"
    spec.write_text('form = "bspline"\ndelta = 1030.67\ncase = "e"\n[start]\nangle = 25.0\n'
                    "[end]\ny = 0.0\nangle = -30.0\n" + PLACE, encoding="utf-8")
    design = design_summary(capsys, spec)
    forward, placed = placed_dxf(tmp_path, spec, "forward.dxf", knot_scale=2.0)
    got = analyze_json(capsys, forward)
    assert got["frame"]["abscissae"] == "greville" and got["frame"]["knot_domain"] == [0.0, 2.0]
    assert got["max_abs_z"]["z"] == pytest.approx(design["max_abs_z"]["z"], rel=1e-9)
    np.testing.assert_allclose(np.array(got["control_points"]), np.array(design["control_points"]),
                               rtol=0, atol=1e-9 * 1030.67)
    backward, _ = placed_dxf(tmp_path, spec, "backward.dxf", reverse=True)
    got = analyze_json(capsys, backward)
    assert got["kind"] == "nonparametric"
    end = placed.point(placed.curve.delta)
    assert got["frame"]["origin_easting"] == pytest.approx(end[0], abs=1e-8)
    assert got["frame"]["origin_northing"] == pytest.approx(end[1], abs=1e-8)
    assert got["frame"]["bearing"] == pytest.approx(63.5 + 180.0, abs=1e-9)
    assert got["length"] == pytest.approx(design["length"], rel=1e-11)
    assert got["max_abs_z"]["z"] == pytest.approx(design["max_abs_z"]["z"], rel=1e-9)  # z keeps its sign


def test_speed_options(capsys, tmp_path, spec_file):
    dxf, _ = placed_dxf(tmp_path, spec_file)
    default = analyze_json(capsys, dxf)
    kmh = analyze_json(capsys, dxf, "--speed-kmh", "80")
    ms = analyze_json(capsys, dxf, "--speed", "20", "--comfort-limit", "0.1")
    assert default["speed_kmh"] == pytest.approx(120.0, rel=1e-15)
    assert kmh["speed"] == pytest.approx(80 / 3.6, rel=1e-15) and ms["speed"] == 20.0
    assert kmh["max_abs_z"]["z"] == pytest.approx(default["max_abs_z"]["z"] * (80 / 120) ** 3, rel=1e-12)
    assert ms["max_abs_z"]["z"] == pytest.approx(default["max_abs_z"]["z"] * (20 / SPEED) ** 3, rel=1e-12)
    assert ms["comfort_limit"] == 0.1 and ms["exceeds_comfort_limit"] is True
    code, out, err = run(capsys, "analyze", dxf, "--speed", "20", "--speed-kmh", "80")
    assert code == 2 and out == "" and "not allowed with" in err and "usage: easement" in err


def test_handle_and_layer_pick_the_spline(capsys, tmp_path, spec_file):
    placed = load_spec(spec_file).placed()
    n = placed.nurbs()
    arc_points = [[0, 0], [100, 0], [100, 100]]
    path = tmp_path / "two.dxf"
    first, second = write_spline_dxf(path, arc_points, 2, [0, 0, 0, 1, 1, 1], [1, math.sqrt(0.5), 1], "ARC",
                                     more=[(n.control_points, n.degree, n.knots, None, "ROAD")])
    assert analyze_json(capsys, path)["kind"] == "parametric"  # the first SPLINE: the arc
    assert analyze_json(capsys, path, "--layer", "ROAD")["kind"] == "nonparametric"
    by_handle = analyze_json(capsys, path, "--handle", second)
    assert by_handle["kind"] == "nonparametric" and second in by_handle["source"]
    assert_one_line_error(*run(capsys, "analyze", path, "--handle", "FFFF"), "FFFF")


# --------------------------------------------------------------- parametric
def test_rational_arc_is_analysed_as_parametric(capsys, tmp_path):
    path = tmp_path / "arc.dxf"
    r = 750.0
    write_spline_dxf(path, [[1000.0, 2000.0 - r], [1000.0 + r, 2000.0 - r], [1000.0 + r, 2000.0]], 2,
                     [0, 0, 0, 1, 1, 1], [1.0, math.sqrt(0.5), 1.0])
    code, out, err = run(capsys, "analyze", path)
    assert code == 0 and err == ""
    first = out.splitlines()[0]
    assert first.endswith("not a nonparametric curve in any frame (rational: weights from 0.707107 to 1 are not "
                          "all equal); analysed as a parametric curve")
    assert "Parametric curve: rational B-spline (NURBS), degree 2, 1 span" in out
    assert "min |R| (m)               750.0000" in out
    assert f"  length (m)          {r * math.pi / 2:14.4f}" in out
    got = analyze_json(capsys, path)
    assert got["kind"] == "parametric" and got["reason"].startswith("rational")
    assert got["length"] == pytest.approx(r * math.pi / 2, rel=1e-12)
    assert got["min_abs_radius"]["radius"] == pytest.approx(r, rel=1e-11)
    assert abs(got["max_abs_z"]["z"]) < 1e-9 and got["curvature_extrema"] == [] and got["inflections"] == []


def test_off_the_abscissae_then_tolerance(capsys, tmp_path, spec_file):
    placed = load_spec(spec_file).placed()
    n = placed.nurbs()
    u = placed.placement.axes[0]
    points = n.control_points.copy()
    points[2] += 2e-4 * u  # 0.2 mm along the line
    path = tmp_path / "bent.dxf"
    write_spline_dxf(path, points, n.degree, n.knots)
    got = analyze_json(capsys, path)
    assert got["kind"] == "parametric"
    assert got["reason"].startswith("control-point abscissae are not delta times the evenly spaced abscissae")
    # still the same curve to 0.2 mm: the parametric analysis agrees with the design
    design = design_summary(capsys, spec_file)
    assert got["length"] == pytest.approx(design["length"], rel=1e-6)
    assert got["max_abs_z"]["z"] == pytest.approx(design["max_abs_z"]["z"], rel=1e-3)
    loose = analyze_json(capsys, path, "--tolerance", "1e-6")
    assert loose["kind"] == "nonparametric" and loose["frame"]["tolerance"] == 1e-6
    assert_one_line_error(*run(capsys, "analyze", path, "--tolerance", "2"), "tolerance = 2.0", "(0, 1)")


def test_3d_splines(capsys, tmp_path, spec_file):
    n = load_spec(spec_file).placed().nurbs()
    flat = tmp_path / "flat.dxf"
    write_spline_dxf(flat, np.column_stack([n.control_points, np.full(6, 35.0)]), n.degree, n.knots)
    got = analyze_json(capsys, flat)
    assert got["kind"] == "nonparametric" and got["frame"]["plane_z"] == 35.0
    sloped = tmp_path / "sloped.dxf"
    write_spline_dxf(sloped, np.column_stack([n.control_points, np.linspace(35.0, 40.0, 6)]), n.degree, n.knots)
    code, out, err = run(capsys, "analyze", sloped)
    assert code == 0
    assert "(not planar: z varies by 5 m (from 35 to 40 m)); analysed as a parametric curve (in plan: z is ignored)" \
        in out.splitlines()[0]
    plan = analyze_json(capsys, sloped)
    assert plan["length"] == pytest.approx(got["length"], rel=1e-12)  # the plan is the flat curve


# ------------------------------------------------------------- other files
def test_design_json_file_is_exact(capsys, tmp_path, spec_file):
    from easement.io.design_json import write_design_json

    spec = load_spec(spec_file)
    path = tmp_path / "c.json"
    write_design_json(path, spec.placed(), spec)
    design = design_summary(capsys, spec_file)
    got = analyze_json(capsys, path)
    assert got["kind"] == "nonparametric"
    np.testing.assert_allclose(np.array(got["control_points"]), np.array(design["control_points"]),
                               rtol=0, atol=1e-9 * 559.0)
    assert got["max_abs_z"]["z"] == pytest.approx(design["max_abs_z"]["z"], rel=1e-9)
    assert got["length"] == pytest.approx(design["length"], rel=1e-12)
    assert_one_line_error(*run(capsys, "analyze", path, "--layer", "0"), "layer = '0'", "DXF files only")


@pytest.mark.parametrize("suffix, module", [(".xml", "landxml"), (".step", "step"), (".iges", "iges")])
def test_exported_files_reproduce_the_design(capsys, tmp_path, spec_file, suffix, module):
    """Whatever `easement design --export` writes, `easement analyze` reads back as the design."""
    from easement.io.export import export

    spec = load_spec(spec_file)
    path = tmp_path / f"c{suffix}"
    export(path, spec.placed(), spec=spec)
    design = design_summary(capsys, spec_file)
    got = analyze_json(capsys, path)
    assert got["kind"] == "nonparametric", got.get("reason")
    np.testing.assert_allclose(np.array(got["control_points"]), np.array(design["control_points"]),
                               rtol=0, atol=1e-9 * 559.0)
    assert got["max_abs_z"]["z"] == pytest.approx(design["max_abs_z"]["z"], rel=1e-9)


# ------------------------------------------------------------------ errors
def test_bad_files_are_one_line_errors(capsys, tmp_path):
    assert_one_line_error(*run(capsys, "analyze", tmp_path / "road.dwg"), "road.dwg", ".dxf, .step")
    assert_one_line_error(*run(capsys, "analyze", tmp_path / "none.dxf"), "none.dxf", "does not exist")
    empty = tmp_path / "empty.dxf"
    import ezdxf

    ezdxf.new().saveas(empty)
    assert_one_line_error(*run(capsys, "analyze", empty), "empty.dxf", "SPLINE")
    cusp = tmp_path / "cusp.dxf"
    write_spline_dxf(cusp, [[0, 0], [0, 0], [10, 5], [20, 0], [30, 4]], 3, [0, 0, 0, 0, 0.5, 1, 1, 1, 1])
    assert_one_line_error(*run(capsys, "analyze", cusp, "--json"), "cusp.dxf", "not regular")
    garbage = tmp_path / "garbage.dxf"
    garbage.write_bytes(b"\x00\x01 not a drawing")
    assert_one_line_error(*run(capsys, "analyze", garbage), "garbage.dxf")


def test_usage_and_help(capsys):
    code, out, _ = run(capsys, "--help")
    assert code == 0 and "analyze" in out
    code, out, _ = run(capsys, "analyze", "--help")
    assert code == 0
    for flag in ("--handle", "--layer", "--speed-kmh", "--speed", "--comfort-limit", "--tolerance", "--json"):
        assert flag in out
    code, out, err = run(capsys, "analyze")
    assert code == 2 and out == "" and "usage: easement analyze" in err
    code, out, err = run(capsys, "analyze", "a.dxf", "--speed", "-3")
    assert code == 2 and "must be a finite number > 0" in err


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_python_dash_m(tmp_path, spec_file, capsys):
    dxf, _ = placed_dxf(tmp_path, spec_file)
    ok = subprocess.run([sys.executable, "-m", "easement", "analyze", str(dxf), "--json"],
                        capture_output=True, text=True, timeout=120)
    assert ok.returncode == 0 and ok.stderr == "", ok.stderr
    assert json.loads(ok.stdout)["kind"] == "nonparametric"
    bad = subprocess.run([sys.executable, "-m", "easement", "analyze", str(tmp_path / "x.dwg")],
                         capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and bad.stdout == "" and bad.stderr.count("\n") == 1


# ------------------------------------------ bounded time and memory (issue 10)
def run_cli_subprocess(argv, memory_bytes=None, timeout=120):
    """``python -m easement`` in a child (optionally with its address space capped); its peak RSS in kB too.

    ``timeout`` (s) fails a child that hangs; generous, as a loaded machine takes seconds to import easement.
    The peak is the child's own VmHWM (/proc/self/status): ``ru_maxrss`` survives ``exec`` on Linux and
    would report the pytest process the child was forked from.
    """
    script = ("import re, resource, sys\n"
              f"limit = {memory_bytes!r}\n"
              "if limit: resource.setrlimit(resource.RLIMIT_AS, (limit, limit))\n"
              "from easement.cli import main\n"
              "code = main(sys.argv[1:])\n"
              "print(re.search(r'VmHWM:\\s+(\\d+) kB', open('/proc/self/status').read())[1])\n"
              "sys.exit(code)\n")
    done = subprocess.run([sys.executable, "-c", script, *map(str, argv)], capture_output=True, text=True,
                          timeout=timeout)
    return done.returncode, done.stdout, done.stderr


posix_only = pytest.mark.skipif(not hasattr(__import__("os"), "mkfifo") or not Path("/dev/zero").exists(),
                                reason="FIFOs and /dev/zero are POSIX")


@pytest.mark.slow  # 5 cases: about 2 s of CPU
@posix_only
@pytest.mark.parametrize("name", ["f.xml", "f.json", "f.step", "f.iges", "f.dxf"])
def test_analyze_a_fifo_is_one_line_at_once(tmp_path, name):
    import os

    path = tmp_path / name
    os.mkfifo(path)
    code, out, err = run_cli_subprocess(["analyze", path])  # a blocking open would hang: the timeout fails it
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err, err
    assert err.startswith("easement: error: ") and f"{str(path)!r} is a named pipe (FIFO), not a regular file" in err


@posix_only
@pytest.mark.parametrize("name", ["f.xml", "f.json", "f.step"])
def test_analyze_a_fifo_in_process(tmp_path, capsys, name):
    import os
    import threading

    path = tmp_path / name
    os.mkfifo(path)

    def unblock():  # if the reader blocked in open(), a writer releases it: the test then fails, not hangs
        try:
            os.close(os.open(path, os.O_WRONLY | os.O_NONBLOCK))
        except OSError:
            pass

    watchdog = threading.Timer(15.0, unblock)
    watchdog.start()
    try:
        assert_one_line_error(*run(capsys, "analyze", path), name, "is a named pipe (FIFO), not a regular file")
    finally:
        watchdog.cancel()


@posix_only
def test_analyze_a_link_to_dev_zero_is_one_line_in_little_memory(tmp_path, capsys):
    path = tmp_path / "z.json"
    path.symlink_to("/dev/zero")
    # Capped at 1 GiB of address space: reading /dev/zero to the end would end in a MemoryError traceback.
    code, out, err = run_cli_subprocess(["analyze", path], memory_bytes=1 << 30)
    assert code == 2 and err.count("\n") == 1 and "is a character device (such as /dev/zero)" in err, err
    assert int(out) < 300_000  # peak resident set of the whole interpreter, kB
    import tracemalloc

    tracemalloc.start()
    try:
        assert_one_line_error(*run(capsys, "analyze", path), "z.json", "not a regular file")
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 2_000_000


def test_analyze_a_step_knot_multiplicity_of_a_billion(tmp_path, capsys):
    from ..io.test_step import MINIMAL

    path = tmp_path / "mult.step"
    path.write_text(MINIMAL.replace("(3,3)", "(3,1000000000)"))
    code, out, err = run_cli_subprocess(["analyze", path], memory_bytes=1 << 30)  # 8 GB of knots cannot fit
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err, err
    assert "#4 B_SPLINE_CURVE_WITH_KNOTS" in err and f"1000000003 knots, more than the limit max_knots = {LIMITS.max_knots}" in err
    assert_one_line_error(*run(capsys, "analyze", path), "mult.step", f"max_knots = {LIMITS.max_knots}")


def million_point_design_json(path, n=10**6):
    """A design file whose lists hold n control points (written as text: the count is what is checked)."""
    knots = "[0.0, 0.0, 0.0, 0.0, " + "0.5, " * (n - 4) + "1.0, 1.0, 1.0, 1.0]"
    points = "[" + "[0.0, 0.0], " * (n - 1) + "[0.0, 0.0]]"
    weights = "[" + "1.0, " * (n - 1) + "1.0]"
    path.write_text('{"format": "easement-design", "version": 1, "curve": {"form": "bspline", "delta": 100.0}, '
                    f'"nurbs": {{"degree": 3, "knots": {knots}, "control_points_local": {points}, '
                    f'"control_points_map": {points}, "weights": {weights}}}, '
                    '"placement": {"easting": 0.0, "northing": 0.0, "bearing": 90.0}}')
    return path


def test_analyze_a_json_file_with_too_many_control_points(tmp_path, capsys, monkeypatch):
    """One control point more than the limit (a million cost 20 s in the generic checks of the JSON itself)."""
    from easement.io import design_json

    path = million_point_design_json(tmp_path / "many.json", LIMITS.max_control_points + 1)
    converted = []
    monkeypatch.setattr(design_json, "_numbers", lambda *args: converted.append(args) or np.zeros(0))
    assert_one_line_error(*run(capsys, "analyze", path), "many.json",
                          f"nurbs.control_points_local has {LIMITS.max_control_points + 1} items, more than the "
                          f"limit max_control_points = {LIMITS.max_control_points}")
    assert converted == []  # refused by the count, before a number was converted


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_analyze_a_step_file_with_a_million_control_points(tmp_path, capsys, monkeypatch):
    from easement.io import step

    from ..io.test_step import bspline_step, count_parsed

    n = 10**6
    path = tmp_path / "million.step"
    path.write_text(bspline_step(["#2"] * n, [3] + [1] * (n - 3) + [3], [float(k) for k in range(n - 1)]))
    parsed = count_parsed(monkeypatch)
    assert_one_line_error(*run(capsys, "analyze", path), "million.step",
                          "#4 B_SPLINE_CURVE_WITH_KNOTS has 1000000 control points, more than the limit "
                          f"max_control_points = {LIMITS.max_control_points}")
    assert parsed == [] and step  # nothing was parsed


def test_read_spline_limits_let_a_larger_file_through(tmp_path, spec_file):
    """The design's own file: refused below its counts, read exactly at them (JSON, STEP, IGES, LandXML)."""
    from easement.io.export import export

    spec = load_spec(spec_file)
    nurbs = spec.placed().nurbs()
    points, knots = len(nurbs.control_points), len(nurbs.knots)  # 6 and 12: the quintic of case c
    for suffix in (".json", ".step", ".iges", ".xml"):
        path = tmp_path / f"c{suffix}"
        export(path, spec.placed(), spec=spec)
        tight = dataclasses.replace(LIMITS, max_control_points=points - 1)
        with pytest.raises(EasementError, match=f"more than the limit max_control_points = {points - 1}"):
            read_spline(path, limits=tight)
        with pytest.raises(EasementError, match=f"more than the limit max_knots = {knots - 1}"):
            read_spline(path, limits=dataclasses.replace(LIMITS, max_knots=knots - 1))
        got = read_spline(path, limits=dataclasses.replace(tight, max_control_points=points, max_knots=knots))
        np.testing.assert_allclose(got.control_points, nurbs.control_points, rtol=0, atol=1e-9 * 559.0)
