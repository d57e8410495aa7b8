"""CPU time and peak memory of the readers on hostile files and on files at their limits.

    python benchmarks/readers.py            # every case
    python benchmarks/readers.py --quick    # without the 64 MB STEP file

Each case is written into a temporary folder (by a child process, so that
the readers do not inherit its memory) and read in a fresh interpreter by
:func:`easement.io.read.read_spline` (``read``), or by the whole
``easement analyze`` (``analyze``: read, recognise, analyse); one row per
case: the exit status (2: refused in one line), the child's CPU time
(user + system, s), its peak resident set (MB, including the interpreter and
numpy, about 40 MB) and the first 90 characters of its message.  The cases
are the ones of issue 10 — a FIFO, a link to ``/dev/zero``, a STEP knot
multiplicity of 10⁹, files with 10⁶ control points — and files of
``Limits.max_control_points`` (100,000) control points, read whole.  A child
gets 600 s; the suite asserts nothing about time: it measures.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

CHILD = """
import resource, sys
from easement.errors import EasementError
from easement.cli import main
from easement.io.read import read_spline
if sys.argv[1] == "read":
    try:
        read_spline(sys.argv[2])
        code = 0
    except EasementError as error:
        print("easement: error:", error, file=sys.stderr)
        code = 2
else:
    code = main(["analyze", sys.argv[2], "--json"])
use = resource.getrusage(resource.RUSAGE_SELF)
print(f"{use.ru_utime + use.ru_stime:.2f} {use.ru_maxrss / 1024:.0f}", file=sys.stderr)
sys.exit(code)
"""

STEP_HEAD = ("ISO-10303-21;\nHEADER;\nENDSEC;\nDATA;\n#1=(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT($,.METRE.));\n"
             "#2=(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNIT_ASSIGNED_CONTEXT((#1))"
             "REPRESENTATION_CONTEXT('',''));\n")
STEP_TAIL = "ENDSEC;\nEND-ISO-10303-21;\n"


def step_curve(refs, mults, knots) -> str:
    return (f"#5=B_SPLINE_CURVE_WITH_KNOTS('',3,({','.join(refs)}),.UNSPECIFIED.,.F.,.F.,"
            f"({','.join(map(str, mults))}),({','.join(map(repr, knots))}),.UNSPECIFIED.);\n")


def step_file(n: int, defined: bool) -> str:
    """A cubic with n control points (x = k m): defined as n CARTESIAN_POINTs, or all #3."""
    refs = [f"#{10 + k}" for k in range(n)] if defined else ["#3"] * n
    points = "".join(f"#{10 + k}=CARTESIAN_POINT('',({k}.,0.,0.));\n" for k in range(n)) if defined else \
        "#3=CARTESIAN_POINT('',(0.,0.,0.));\n"
    inner = n - 4
    return STEP_HEAD + points + step_curve(refs, [4] + [1] * inner + [4], [float(k) for k in range(inner + 2)]) \
        + STEP_TAIL


def iges_file(n: int) -> str:
    """An entity 126 cubic with n control points (k, 0, 0) and knots 0,0,0,0,1,...,n-4 (x4), metres."""
    degree = 3
    knots = [0] * 3 + list(range(n - degree + 1)) + [n - degree] * 3
    data = ",".join(map(str, [126, n - 1, degree, 1, 0, 1, 0] + knots + [1] * n
                             + [c for k in range(n) for c in (k, 0, 0)] + [0, n - degree, 0, 0, 1])) + ";"
    g = ",".join(["1H,", "1H;", "1Hb", "5Hb.igs", "1Hb", "1Hb", "32", "38", "6", "308", "15", "1Hb", "1.0", "6",
                  "1HM", "1", "0.1", "15H20240101.000000", "1.0E-6", "100.0", "", "", "11", "0",
                  "15H20240101.000000"]) + ";"
    p_chunks = [data[i:i + 64] for i in range(0, len(data), 64)]
    sections = {
        "S": ["benchmark"],
        "G": [g[i:i + 72] for i in range(0, len(g), 72)],
        "D": ["".join(f"{v:>8}" for v in (126, 1, 0, 0, 0, 0, 0, 0, "00000000")),
              "".join(f"{v:>8}" for v in (126, 0, 0, len(p_chunks), 0, "", "", "", 0))],
        "P": [f"{c:<64} {1:7d}" for c in p_chunks],
    }
    out = [f"{line:<72}{letter}{i:7d}" for letter, lines in sections.items() for i, line in enumerate(lines, 1)]
    counts = "".join(f"{letter}{len(lines):7d}" for letter, lines in sections.items())
    return "\n".join(out + [f"{counts:<72}T{1:7d}"]) + "\n"


def json_file(n: int) -> str:
    knots = "[0.0, 0.0, 0.0, 0.0, " + "0.5, " * (n - 4) + "1.0, 1.0, 1.0, 1.0]"
    points = "[" + "[0.0, 0.0], " * (n - 1) + "[0.0, 0.0]]"
    return ('{"format": "easement-design", "version": 1, "curve": {"form": "bspline", "delta": 100.0}, '
            f'"nurbs": {{"degree": 3, "knots": {knots}, "control_points_local": {points}, '
            f'"control_points_map": {points}, "weights": [' + "1.0, " * (n - 1) + '1.0]}, '
            '"placement": {"easting": 0.0, "northing": 0.0, "bearing": 90.0}}')


def cases(folder: Path, quick: bool):
    """(label, mode, path) of every case, written into ``folder``."""
    def write(name, text):
        path = folder / name
        path.write_text(text)
        return path

    fifo = folder / "f.xml"
    os.mkfifo(fifo)
    zero = folder / "z.json"
    zero.symlink_to("/dev/zero")
    yield "analyze FIFO f.xml", "analyze", fifo
    yield "analyze link z.json -> /dev/zero", "analyze", zero
    yield "analyze STEP, multiplicity 10^9", "analyze", write(
        "mult.step", STEP_HEAD + "#3=CARTESIAN_POINT('',(0.,0.,0.));\n" + step_curve(["#3"] * 4, [4, 10**9], [0.0, 1.0])
        + STEP_TAIL)
    yield "analyze STEP, 10^6 control points", "analyze", write("million-refs.step", step_file(10**6, defined=False))
    if not quick:
        yield "read STEP, 10^6 CARTESIAN_POINTs (64 MB)", "read", write("million.step", step_file(10**6, defined=True))
    yield "analyze IGES, 10^6 control points", "analyze", write("million.igs", iges_file(10**6))
    yield "analyze design JSON, 10^6 points", "analyze", write("million.json", json_file(10**6))
    yield "read STEP, 100,000 control points", "read", write("limit.step", step_file(100_000, defined=True))
    yield "read IGES, 100,000 control points", "read", write("limit.igs", iges_file(100_000))
    yield "analyze STEP, 1,000 control points", "analyze", write("thousand.step", step_file(1000, defined=True))


def run(mode: str, path: Path) -> tuple[int, str, str, str]:
    try:
        done = subprocess.run([sys.executable, "-c", CHILD, mode, str(path)], capture_output=True, text=True,
                              timeout=600)
    except subprocess.TimeoutExpired:
        return -1, "> 600", "?", "timed out"
    lines = done.stderr.strip().splitlines()
    figures = lines[-1].split() if lines else []
    if len(figures) != 2 or done.returncode not in (0, 2):  # a traceback: no figures printed
        return done.returncode, "?", "?", lines[-1] if lines else ""
    message = lines[0] if len(lines) > 1 else "(read)" if mode == "read" else "(read and analysed)"
    return done.returncode, figures[0], figures[1], message


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="leave out the 64 MB STEP file")
    parser.add_argument("--write", metavar="FOLDER", help=argparse.SUPPRESS)  # the files, by a child
    args = parser.parse_args(argv)
    if args.write:
        for label, mode, path in cases(Path(args.write), args.quick):
            print(f"{label}\t{mode}\t{path}", flush=True)
        return
    print(f"{'case':40} {'exit':>4} {'CPU s':>7} {'peak MB':>8}  stderr")
    with tempfile.TemporaryDirectory() as folder:
        # The files are made by a child: a forked reader would otherwise inherit this process's peak memory.
        written = subprocess.run([sys.executable, __file__, "--write", folder] + (["--quick"] if args.quick else []),
                                 capture_output=True, text=True, check=True).stdout
        for line in written.splitlines():
            label, mode, path = line.split("\t")
            code, cpu, mb, message = run(mode, Path(path))
            print(f"{label:40} {code:>4} {cpu:>7} {mb:>8}  {message[:90]}", flush=True)


if __name__ == "__main__":
    main()
