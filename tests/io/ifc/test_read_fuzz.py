"""Mutated IFC 4.3 alignment files of other tools through ``easement alignment FILE.ifc``, in-process.

The seeds are files written by IfcOpenShell's own alignment API (every
horizontal family, a vertical layout, a Viennese bend with its cant, two
alignments in one file with the semantic layer only) and by easement's writer
(:func:`easement.io.ifc.write_alignment_ifc` of the road of
``tests/io/alignment_cases.py``).  Each is mutated the way damaged, hand-edited
or odd files are, at the level of the STEP text: a number replaced by 0, -0,
1e308, 1e-320, a huge integer, NaN, infinity, a string, ``$`` or ``*``; an
entity deleted, duplicated (with its own id or a new one) or the lines
reordered; a reference ``#123`` pointed at an entity of the wrong type, at a
missing one or at itself (a cycle); an attribute removed; an enumeration
changed; the header's schema changed (``IFC4X3_RC4``, ``IFC4X3``,
``IFC4X3_ADD2``, ``IFC2X3``, garbage); the file cut short; an attribute nested
thousands of lists deep.  Every run of ``easement alignment FILE [--json]
[--name N]`` ends in one of two ways, and nothing else:

* exit 0, warnings only on stderr (``easement: warning: …``, one line each),
  and a self-consistent result: strict JSON (no NaN, no infinity) or the text
  summary whose stations, length and element count agree;
* exit 2, nothing on stdout and exactly one line ``easement: error: …`` naming
  the file (and, for a ``--name`` no alignment has, the name), after the
  warnings of what was read before the error (a file read whole, whose route
  cannot be built).

Never a traceback, never exit 1, and no run takes more than :data:`SECONDS` of
wall time (a SIGALRM makes a hang a failure).  ``EASEMENT_FUZZ_EXAMPLES`` sets
the examples of the slow test (default 400).
"""

from __future__ import annotations

import io
import json
import math
import os
import re
import signal
from contextlib import contextmanager, redirect_stderr, redirect_stdout
from pathlib import Path

import ifcopenshell.api.alignment as api
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.cli import main

from ..alignment_cases import road
from .test_read import add_alignment, cant, curve, grades, new_model, write

EXAMPLES = int(os.environ.get("EASEMENT_FUZZ_EXAMPLES", "400"))
#: Wall seconds a run may take (the seeds take well under one; the machine is shared and slow).
SECONDS = 30

NUMBERS = [b"0.", b"-0.", b"1.E308", b"-1.E308", b"1.E-320", b"5.E-324", b"1.E400", b"NAN", b"INF", b"-INF",
           b"9" * 400, b"1000000000", b"-1", b"'x'", b"$", b"*", b".T.", b"1.E-12", b"1.E12"]
SCHEMAS = [b"IFC4X3_RC4", b"IFC4X3", b"IFC4X3_ADD2", b"IFC4X3_ADD1", b"IFC2X3", b"IFC4", b"", b"\xff\xfe", b"x" * 300]
ENUMS = [b".LINE.", b".CIRCULARARC.", b".CLOTHOID.", b".CUBIC.", b".HELMERTCURVE.", b".BLOSSCURVE.",
         b".COSINECURVE.", b".SINECURVE.", b".VIENNESEBEND.", b".CONSTANTGRADIENT.", b".PARABOLICARC.",
         b".CONSTANTCANT.", b".LINEARTRANSITION.", b".FOO.", b".T.", b"$"]
ENTITY = re.compile(rb"^#(\d+)=\s*(\w+)\((.*)\);\s*$")
NUMBER = re.compile(rb"(?<![#\w.'])-?\d+\.\d*(?:E[-+]?\d+)?|(?<![#\w.'])-?\d+(?![\d#])")
REFERENCE = re.compile(rb"#\d+")
#: Entities whose numbers are the alignment's design parameters: most number mutations go there.
DESIGN = (b"IFCALIGNMENTHORIZONTALSEGMENT", b"IFCALIGNMENTVERTICALSEGMENT", b"IFCALIGNMENTCANTSEGMENT",
          b"IFCALIGNMENTCANT", b"IFCCARTESIANPOINT", b"IFCPROPERTYSINGLEVALUE", b"IFCSIUNIT",
          b"IFCCONVERSIONBASEDUNIT", b"IFCMEASUREWITHUNIT")


# ------------------------------------------------------------------- the seeds
def seed_files(folder: Path) -> dict[str, Path]:
    """The files mutated: IfcOpenShell's API (four files) and easement's writer (one)."""
    out = {}
    model = new_model()
    segments = [("LINE", 0, 0, 200.0), ("CLOTHOID", 0, 400, 60.0), ("CIRCULARARC", 400, 400, 100.0),
                ("CLOTHOID", 400, 0, 60.0), ("LINE", 0, 0, 100.0)]
    levels = grades(520.0)
    levels[-1] = levels[-1][:3] + (101.0,) + levels[-1][4:]
    alignment, _ = add_alignment(model, "A", segments, vertical=levels)
    api.add_stationing_referent(model, "1+250", alignment, 0.0, 1250.0)
    out["vertical"] = write(model, folder / "vertical.ifc")
    model = new_model()
    add_alignment(model, "V", curve("VIENNESEBEND", -400.0), cant=cant(-400.0))
    out["viennese"] = write(model, folder / "viennese.ifc")
    model = new_model()
    add_alignment(model, "B1", curve("BLOSSCURVE", 300.0))
    add_alignment(model, "B2", curve("CUBIC", -500.0), start=(0.0, 0.0))
    out["two"] = write(model, folder / "two.ifc", geometry=False)
    model = new_model()
    add_alignment(model, "F", [("LINE", 0, 0, 50.0), ("HELMERTCURVE", 0, -300, 40.0), ("SINECURVE", -300, -600, 40.0),
                               ("COSINECURVE", -600, 0, 40.0), ("LINE", 0, 0, 30.0)])
    out["families"] = write(model, folder / "families.ifc", schema="IFC4X3_RC4")
    from easement.io.ifc import write_alignment_ifc

    write_alignment_ifc(folder / "easement.ifc", road())
    out["easement"] = folder / "easement.ifc"
    return out


@pytest.fixture(scope="module")
def seeds(tmp_path_factory) -> dict[str, bytes]:
    return {name: path.read_bytes() for name, path in seed_files(tmp_path_factory.mktemp("seeds")).items()}


# ------------------------------------------------------------------ mutations
def _split(data: bytes):
    """(head up to and with ``DATA;``, entity lines, tail from ``ENDSEC;`` on)."""
    start = data.index(b"DATA;") + len(b"DATA;\n")
    end = data.rindex(b"ENDSEC;")
    return data[:start], data[start:end].splitlines(keepends=True), data[end:]


def _ids(lines) -> list[bytes]:
    return [m.group(1) for m in (ENTITY.match(line) for line in lines) if m]


def _top_level(args: bytes) -> list[tuple[int, int]]:
    """(start, end) of each top-level attribute of an entity's argument text."""
    spans, depth, quoted, begin = [], 0, False, 0
    for i, c in enumerate(args):
        if c == 0x27:  # '
            quoted = not quoted
        elif quoted:
            continue
        elif c == 0x28:  # (
            depth += 1
        elif c == 0x29:  # )
            depth -= 1
        elif c == 0x2C and depth == 0:  # ,
            spans.append((begin, i))
            begin = i + 1
    spans.append((begin, len(args)))
    return spans


def mutate(data: bytes, how: str, a: int, b: int, pick: int) -> bytes:
    """One mutation ``how`` of the STEP text, its places chosen by the integers ``a``, ``b``, ``pick``."""
    if how == "schema":
        return re.sub(rb"FILE_SCHEMA\(\('[^']*'\)\)", b"FILE_SCHEMA(('" + SCHEMAS[pick % len(SCHEMAS)] + b"'))", data)
    if how == "cut":
        return data[:a % max(len(data), 1)]
    if b"DATA;" not in data or b"ENDSEC;" not in data[data.index(b"DATA;"):]:  # an earlier cut
        return data
    head, lines, tail = _split(data)
    if not lines:
        return data
    if how in ("number", "design"):
        chosen = [k for k, line in enumerate(lines) if how == "number" or line.split(b"(", 1)[0].split(b"=")[-1]
                  in DESIGN] or list(range(len(lines)))
        k = chosen[a % len(chosen)]
        numbers = list(NUMBER.finditer(lines[k]))
        if numbers:
            m = numbers[b % len(numbers)]
            lines[k] = lines[k][:m.start()] + NUMBERS[pick % len(NUMBERS)] + lines[k][m.end():]
    elif how == "delete":
        del lines[a % len(lines)]
    elif how == "duplicate":
        line = lines[a % len(lines)]
        if pick % 2:  # the same entity again under a new id
            line = re.sub(rb"^#\d+", b"#" + str(900000 + b % 1000).encode(), line)
        lines.insert(b % (len(lines) + 1), line)
    elif how == "reorder":
        k = a % len(lines)
        lines = lines[k:] + lines[:k]
        if pick % 2:
            lines.reverse()
    elif how == "reference":
        k = a % len(lines)
        references = list(REFERENCE.finditer(lines[k]))
        ids = _ids(lines)
        if len(references) > 1 and ids:
            m = references[1 + b % (len(references) - 1)]  # not the entity's own id
            own = ENTITY.match(lines[k])
            target = {0: b"#999999", 1: own.group(1) if own else b"1"}.get(pick % 4, ids[pick % len(ids)])
            lines[k] = lines[k][:m.start()] + b"#" + target.lstrip(b"#") + lines[k][m.end():]
    elif how in ("remove", "nest", "enum"):
        k = a % len(lines)
        m = ENTITY.match(lines[k])
        if m:
            args = m.group(3)
            if how == "enum":
                enums = list(re.finditer(rb"\.[A-Z_]+\.", args))
                if enums:
                    e = enums[b % len(enums)]
                    args = args[:e.start()] + ENUMS[pick % len(ENUMS)] + args[e.end():]
            else:
                spans = _top_level(args)
                s, e = spans[b % len(spans)]
                depth = 1 + pick % 5000
                value = b"$" if how == "remove" else b"(" * depth + b"0." + b")" * depth
                args = args[:s] + value + args[e:]
            lines[k] = b"#" + m.group(1) + b"=" + m.group(2) + b"(" + args + b");\n"
    return head + b"".join(lines) + tail


#: --name values: alignments of the seeds, and none of them.
NAMES = ["B1", "B2", "A", "V", "F", "missing one", ""]
KINDS = ["number", "design", "design", "design", "delete", "duplicate", "reorder", "reference", "reference",
         "remove", "remove", "nest", "enum", "schema", "cut"]


@st.composite
def mutations(draw):
    return [(draw(st.sampled_from(KINDS)), draw(st.integers(0, 10**6)), draw(st.integers(0, 10**6)),
             draw(st.integers(0, 10**6))) for _ in range(draw(st.integers(1, 3)))]


# ------------------------------------------------------------------ one run
class Hang(Exception):
    pass


@contextmanager
def time_limit(seconds: float):
    def alarm(signum, frame):
        raise Hang(f"more than {seconds} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def run(args: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with time_limit(SECONDS), redirect_stdout(out), redirect_stderr(err):
        code = main(["alignment", *args])
    return code, out.getvalue(), err.getvalue()


def _strict(text: str):
    def refuse(constant):
        raise ValueError(f"{constant} in the JSON")

    return json.loads(text, parse_constant=refuse)


def check_summary(summary: dict) -> None:
    """One alignment's --json summary agrees with itself."""
    length, s0, s1 = summary["length"], summary["start_station"], summary["end_station"]
    assert math.isfinite(length) and length > 0 and math.isfinite(s0) and math.isfinite(s1), summary
    assert s1 - s0 == pytest.approx(length, rel=1e-9, abs=1e-9)
    elements = summary["elements"]
    assert elements and sum(e["length"] for e in elements) == pytest.approx(length, rel=1e-9, abs=1e-9)
    assert elements[0]["start_station"] == pytest.approx(s0, rel=1e-12, abs=1e-9)
    for a, b in zip(elements, elements[1:]):
        assert b["start_station"] == pytest.approx(a["end_station"], rel=1e-12, abs=1e-9)
    assert len(summary["joints"]) == len(elements) - 1
    checks = summary.get("checks")
    if checks is not None:
        assert isinstance(checks, (dict, list))


_TEXT_LENGTH = re.compile(r"^  length \(m\)\s+(\S+)$", re.M)
_TEXT_ELEMENTS = re.compile(r"^  elements\s+(\d+)$", re.M)


def check_text(out: str) -> None:
    """The text summary: each alignment's length is a finite number and its element table has its count."""
    lengths, counts = _TEXT_LENGTH.findall(out), _TEXT_ELEMENTS.findall(out)
    assert lengths and len(lengths) == len(counts) == out.count("Alignment: "), out[:2000]
    assert all(math.isfinite(float(v)) and float(v) > 0 for v in lengths), lengths
    for block, count in zip(out.split("Alignment: ")[1:], counts):
        table = block.split("\nElements\n", 1)[1].split("\n\n", 1)[0].splitlines()[1:]
        assert len(table) == int(count), block[:2000]


def check_outcome(code: int, out: str, err: str, name: str, *, json_output: bool, wanted: str | None = None):
    """Exit 0 and a self-consistent result, or exit 2 and one line naming the file: nothing else."""
    assert "Traceback" not in err and "Traceback" not in out, err
    if code == 0:
        assert all(line.startswith("easement: warning: ") for line in err.splitlines()), err[:3000]
        if json_output:
            result = _strict(out)
            for summary in result if isinstance(result, list) else [result]:
                check_summary(summary)
                if wanted is not None:
                    assert summary["name"] == wanted
        else:
            check_text(out)
        return
    assert code == 2 and out == "", (code, err[:3000])
    *warnings, error = err.splitlines()  # what reading noted, then the one error line
    assert err.endswith("\n") and all(line.startswith("easement: warning: ") for line in warnings), err[:3000]
    assert error.startswith("easement: error: ") and name in error, err[:3000]
    assert len(error) < 2500, error[:3000]  # a long value is quoted by a short prefix


def run_mutated(folder: Path, data: bytes, changes, variant: int, suffix: str = ".ifc", *, how=None,
                names=None):
    """Run ``easement alignment`` on ``data`` mutated by ``changes`` (``how``: the format's mutate) and check it.

    ``variant`` picks the options: odd adds ``--json``, 10 and above ``--name`` of one of ``names``.
    """
    how, names = how or mutate, names or NAMES
    path = folder / f"m{suffix}"
    for change in changes:
        data = how(data, *change)
    path.write_bytes(data)
    args = [str(path)]
    json_output = variant % 2 == 1
    if json_output:
        args.append("--json")
    wanted = None
    if variant >= 10:  # one alignment by name: there, or not
        wanted = names[variant % len(names)]
        args += ["--name", wanted]
    code, out, err = run(args)
    check_outcome(code, out, err, path.name, json_output=json_output, wanted=wanted)
    return code


FAST = settings(max_examples=10, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
SLOW = settings(max_examples=EXAMPLES, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


# ------------------------------------------------------------------ the tests
@pytest.mark.parametrize("variant", [0, 1])
def test_the_seeds_are_read(tmp_path, seeds, variant):
    for name, data in seeds.items():
        if name in ("vertical", "easement") and variant == 0:
            continue  # the slowest two: once, with --json
        assert run_mutated(tmp_path, data, [], variant) == 0, name


def test_mutated_files_fast(tmp_path_factory, seeds):
    # the inner loop: the two quickest seeds, a dozen derandomized mutations each
    for name in ("two", "families"):
        @FAST
        @given(changes=mutations(), variant=st.integers(0, 19))
        def check(changes, variant):
            run_mutated(tmp_path_factory.mktemp("m"), seeds[name], changes, variant)

        check()


@pytest.mark.slow  # about 30 s
@pytest.mark.parametrize("name", ["vertical", "viennese", "two", "families", "easement"])
def test_mutated_files(tmp_path_factory, seeds, name):
    @settings(SLOW, max_examples=max(EXAMPLES // 5, 1))
    @given(changes=mutations(), variant=st.integers(0, 19))
    def check(changes, variant):
        run_mutated(tmp_path_factory.mktemp("m"), seeds[name], changes, variant)

    check()


def test_a_missing_name_lists_the_alignments(tmp_path, seeds):
    path = tmp_path / "two.ifc"
    path.write_bytes(seeds["two"])
    code, out, err = run([str(path), "--name", "C3"])
    check_outcome(code, out, err, "two.ifc", json_output=False)
    assert code == 2 and "'C3'" in err and "'B1', 'B2'" in err


# ------------------------------------------------- what the fuzzing found, kept
def _edited(tmp_path, data: bytes, pattern: bytes, replacement: bytes) -> Path:
    edited, n = re.subn(pattern, replacement, data, count=1, flags=re.M)
    assert n == 1
    path = tmp_path / "e.ifc"
    path.write_bytes(edited)
    return path


def _not_evaluated(tmp_path, path: Path, why: str, json_output: bool = True) -> str:
    code, out, err = run([str(path), "--json"] if json_output else [str(path)])
    check_outcome(code, out, err, path.name, json_output=json_output)
    assert code == 0 and "could not be evaluated by IfcOpenShell (" + why in err, err
    return err


@pytest.mark.parametrize("case", ["nested coordinates", "wrong type", "gradient cycle", "cant curve"])
def test_geometry_ifcopenshell_would_crash_on_is_not_evaluated(tmp_path, seeds, case):
    # Each of these killed the process in IfcOpenShell's C++ mapping (a segmentation fault, SIGSEGV) before the
    # reader checked the geometry's closure against the schema and for cycles (io/ifc/model.unevaluable).
    if case == "nested coordinates":  # a point of a curve segment's placement, coordinates nested 300 lists deep
        data = seeds["families"]
        point = re.search(rb"^#\d+=IFCAXIS2PLACEMENT2D\((#\d+),", data, re.M).group(1)
        path = _edited(tmp_path, data, rb"^(" + point + rb"=IFCCARTESIANPOINT\()\([^)]*\)",
                       rb"\g<1>" + b"(" * 300 + b"0." + b")" * 300)
        _not_evaluated(tmp_path, path, f"{point.decode()} IfcCartesianPoint.Coordinates is not of its type")
    elif case == "wrong type":  # a curve segment whose ParentCurve is the segment itself
        data = seeds["families"]
        segment = re.search(rb"^(#\d+)=IFCCURVESEGMENT\(", data, re.M).group(1)
        path = _edited(tmp_path, data, rb"^(" + segment + rb"=IFCCURVESEGMENT\(.*,)#\d+\);$",
                       rb"\g<1>" + segment + rb");")
        _not_evaluated(tmp_path, path, f"{segment.decode()} IfcCurveSegment.ParentCurve is not of its type")
    elif case == "gradient cycle":  # well typed, but an IfcGradientCurve whose BaseCurve is itself
        data = seeds["vertical"]
        gradient = re.search(rb"^(#\d+)=IFCGRADIENTCURVE\(", data, re.M).group(1)
        path = _edited(tmp_path, data, rb"^(" + gradient + rb"=IFCGRADIENTCURVE\(\([^)]*\),\.F\.,)#\d+",
                       rb"\g<1>" + gradient)
        err = _not_evaluated(tmp_path, path, f"{gradient.decode()} refers back to itself", json_output=False)
        assert "heights not compared" in err
    else:  # the cant's IfcSegmentedReferenceCurve (io/ifc/cant.compare_geometry), its segment pointed at itself
        data = seeds["viennese"]
        reference = re.search(rb"^#\d+=IFCSEGMENTEDREFERENCECURVE\(\((#\d+),", data, re.M).group(1)
        path = _edited(tmp_path, data, rb"^(" + reference + rb"=IFCCURVESEGMENT\(.*,)#\d+\);$",
                       rb"\g<1>" + reference + rb");")
        err = _not_evaluated(tmp_path, path, f"{reference.decode()} IfcCurveSegment.ParentCurve is not of its type")
        assert "cant geometry" in err


@pytest.mark.parametrize("value", [b"5.E-324", b"1.E-320", b"-1.E-13"])
def test_a_radius_whose_curvature_overflows_names_the_entity(tmp_path, seeds, value):
    # was: exit 2 with "start_curvature = inf must be a finite number in 1/m", naming neither file nor entity
    data = seeds["viennese"]
    segment = re.search(rb"^(#\d+)=IFCALIGNMENTHORIZONTALSEGMENT\(\$,\$,#\d+,[^,]*,0\.,-400\.", data, re.M).group(1)
    path = _edited(tmp_path, data, rb"^(" + segment + rb"=IFCALIGNMENTHORIZONTALSEGMENT\(\$,\$,#\d+,[^,]*,)0\.",
                   rb"\g<1>" + value)
    code, out, err = run([str(path)])
    check_outcome(code, out, err, path.name, json_output=False)
    assert code == 2 and f"{segment.decode()} IfcAlignmentHorizontalSegment.StartRadiusOfCurvature = " in err
    assert "must be 0 (infinite) or of magnitude >= 1e-12 m" in err


@pytest.mark.parametrize("value", [b"1.E308", b"-1.E12"])
def test_a_huge_start_direction_names_the_entity(tmp_path, seeds, value):
    # was: numpy's RuntimeWarning (overflow in degrees) on stderr, then "start.bearing = nan", naming no entity
    data = seeds["viennese"]
    segment = re.search(rb"^(#\d+)=IFCALIGNMENTHORIZONTALSEGMENT\(", data, re.M).group(1)
    path = _edited(tmp_path, data, rb"^(" + segment + rb"=IFCALIGNMENTHORIZONTALSEGMENT\(\$,\$,#\d+,)[^,]*",
                   rb"\g<1>" + value)
    code, out, err = run([str(path), "--json"])
    check_outcome(code, out, err, path.name, json_output=True)
    assert code == 2 and f"{segment.decode()} IfcAlignmentHorizontalSegment.StartDirection = " in err
    assert "must be of magnitude <= 1e+09 in radians (the file's angle unit)" in err


def test_a_representation_of_the_wrong_type_is_refused(tmp_path, seeds):
    # was: AttributeError (a traceback): IfcProductDefinitionShape.Representations holding an IfcCurveSegment
    data = seeds["viennese"]
    segment = re.search(rb"^(#\d+)=IFCCURVESEGMENT\(", data, re.M).group(1)
    path = _edited(tmp_path, data, rb"^(#\d+=IFCPRODUCTDEFINITIONSHAPE\(\$,\$,\()#\d+", rb"\g<1>" + segment)
    code, out, err = run([str(path)])
    check_outcome(code, out, err, path.name, json_output=False)
    assert code == 2 and "a reference to an entity of the wrong type (entity instance of type " \
        "'IFC4X3_ADD2.IfcCurveSegment' has no attribute 'Items')" in err


def test_a_polynomial_curve_without_its_y_coefficients_is_not_evaluated(tmp_path, seeds):
    # schema-valid (IfcPolynomialCurve's coefficients are OPTIONAL), but IfcOpenShell's evaluator dereferenced the
    # missing CoefficientsY and killed the process (SIGSEGV)
    data = seeds["easement"]
    curve = re.search(rb"^(#\d+)=IFCPOLYNOMIALCURVE\(", data, re.M).group(1)
    path = _edited(tmp_path, data, rb"^(" + curve + rb"=IFCPOLYNOMIALCURVE\(#\d+,\([^)]*\),)\([^)]*\)", rb"\g<1>$")
    _not_evaluated(tmp_path, path, f"{curve.decode()} IfcPolynomialCurve.CoefficientsY is missing")


def test_a_transition_no_family_evaluates_is_refused_by_the_builder_naming_the_element(tmp_path, seeds):
    # was: the geometry comparison's Spiral raised "length = 40.0 m reaches a radius of 1e-12 m ...", naming
    # neither file nor segment; now that segment is not compared (a warning) and the builder names the element
    data = seeds["families"]
    path = _edited(tmp_path, data, rb"^(#\d+=IFCALIGNMENTHORIZONTALSEGMENT\(\$,\$,#\d+,[^,]*,)-300\.,-600\.",
                   rb"\g<1>1.E-12,-600.")
    code, out, err = run([str(path), "--json"])
    check_outcome(code, out, err, path.name, json_output=True)
    assert code == 2 and "SINECURVE): not compared with the geometry (length = 40.0 m reaches a radius" in err
    assert err.splitlines()[-1].startswith(f"easement: error: {path}: element[2]: length = 40.0 m reaches")


def test_segments_are_counted_before_they_are_read(tmp_path, seeds):
    # was: a file of 30,000 LINE segments read in 2 s of CPU (IfcOpenShell's parse: 0.6 s) before the builder
    # refused its 30,000 elements; the reader now counts each layout's segments first (LIMITS.max_pis)
    import dataclasses

    from easement.errors import FormatError
    from easement.io.ifc.read import read_alignments
    from easement.limits import LIMITS

    path = tmp_path / "v.ifc"
    path.write_bytes(seeds["viennese"])
    assert read_alignments(path, limits=dataclasses.replace(LIMITS, max_pis=5))  # 5 segments and the closing one
    with pytest.raises(FormatError, match=r"IfcAlignment's IfcAlignmentHorizontal nests 6 segments, more than the "
                                          r"limit max_pis = 4 \(a reader reads more with limits="):
        read_alignments(path, limits=dataclasses.replace(LIMITS, max_pis=4))


@pytest.mark.parametrize("attribute, value, words", [
    (5, b"1.E308", "StartGradient = 1e+308 must be of magnitude <= 1e+09 in (a ratio)"),
    (6, b"1.E308", "EndGradient = 1e+308 must be of magnitude <= 1e+09 in (a ratio)"),
    (3, b"1.E-320", "HorizontalLength = 1e-320 must be 0 or of magnitude from 1e-12 to 1e+09 in m"),
])
def test_vertical_numbers_out_of_range_name_the_entity(tmp_path, seeds, attribute, value, words):
    # were: numpy's RuntimeWarnings (overflow, invalid value in multiply) on stderr, then exit 0 with a grade of
    # 1e308 read as a CONSTANTGRADIENT's, or an error about an infinite elevation naming no entity
    data = seeds["vertical"]
    line = re.search(rb"^#\d+=IFCALIGNMENTVERTICALSEGMENT\(.*PARABOLICARC\.\);$", data, re.M).group(0)
    if attribute == 5:
        line = re.search(rb"^#\d+=IFCALIGNMENTVERTICALSEGMENT\(.*CONSTANTGRADIENT\.\);$", data, re.M).group(0)
    head, args = line.split(b"(", 1)
    parts = args[:-2].split(b",")
    parts[attribute] = value
    path = tmp_path / "e.ifc"
    path.write_bytes(data.replace(line, head + b"(" + b",".join(parts) + b");", 1))
    code, out, err = run([str(path)])
    check_outcome(code, out, err, path.name, json_output=False)
    assert code == 2 and f"{head.split(b'=')[0].decode()} IfcAlignmentVerticalSegment.{words}" in err, err


# -------------------------------------------------------- every number, swept
SWEPT = [b"1.E308", b"-1.E308", b"1.E-320", b"0."]


def sweep(data: bytes):
    """Each number of each design-parameter entity (and its points) replaced by each of :data:`SWEPT`."""
    head, lines, tail = _split(data)
    for k, line in enumerate(lines):
        if line.split(b"(", 1)[0].split(b"=")[-1] not in DESIGN:
            continue
        for m in NUMBER.finditer(line):
            if line[:m.start()].count(b"(") < 1:  # the entity's own id
                continue
            for value in SWEPT:
                yield head + b"".join(lines[:k]) + line[:m.start()] + value + line[m.end():] + b"".join(
                    lines[k + 1:]) + tail


@pytest.mark.slow  # about 25 s
@pytest.mark.parametrize("name", ["vertical", "viennese"])
def test_every_number_swept(tmp_path, seeds, name):
    for k, data in enumerate(sweep(seeds[name])):
        path = tmp_path / "m.ifc"
        path.write_bytes(data)
        code, out, err = run([str(path)] + (["--json"] if k % 2 else []))
        check_outcome(code, out, err, path.name, json_output=bool(k % 2))
