"""Mutated LandXML 1.2 alignment files of other tools through ``easement alignment FILE.xml``, in-process.

The seeds: the hand-made ``tests/data/landxml/other-tools.xml`` (two
alignments of every spiral family, a profile of every vertical curve), a road
in US survey feet with a station equation (:mod:`.test_units_and_equations`),
and files easement writes (``examples/elements_clothoid.toml`` and
``examples/railway_cant.toml``, with its ``Cant``).  Each is mutated as an XML
tree: an attribute's number replaced by 0, -0, 1e308, 1e-320, a huge integer,
NaN, INF, a string or nothing; an attribute removed; an element deleted,
duplicated or its siblings reordered; a point's coordinate replaced; the
``Units`` changed (metric and imperial length units, valid and invalid, every
angular unit); a ``StaEquation`` added with odd values; a ``Spiral`` of length
0 or with ``INF`` radii at both ends or another ``spiType``; an element nested
thousands deep; the text cut short.  Every run of ``easement alignment FILE
[--json] [--name N]`` ends as :mod:`tests.io.ifc.test_read_fuzz` demands:
exit 0 and a self-consistent result, or exit 2 with nothing on stdout and one
error line naming the file; never a traceback, exit 1 or a hang.
``EASEMENT_FUZZ_EXAMPLES`` sets the examples of the slow test (default 400).
"""

from __future__ import annotations

import os
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.cli import main
from easement.io.landxml import NAMESPACE

from ..ifc.test_read_fuzz import check_outcome, run
from ..ifc.test_read_fuzz import run_mutated as fuzz_run
from .test_units_and_equations import document, layout

DATA = Path(__file__).resolve().parents[2] / "data" / "landxml"
EXAMPLES_DIR = Path(__file__).resolve().parents[3] / "examples"
EXAMPLES = int(os.environ.get("EASEMENT_FUZZ_EXAMPLES", "400"))

VALUES = ["0", "-0", "0.0", "1e308", "-1e308", "1e-320", "5e-324", "1e400", "nan", "NaN", "INF", "-INF", "inf",
          "9" * 400, "1000000000", "-1", "x", "", " ", "1e-12", "1e12", "12.5.3", "0x10"]
UNITS = ['<Metric linearUnit="meter" areaUnit="squareMeter" volumeUnit="cubicMeter" temperatureUnit="celsius" '
         'pressureUnit="milliBars" angularUnit="{a}" directionUnit="{d}"/>',
         '<Metric linearUnit="{m}" areaUnit="squareMeter" volumeUnit="cubicMeter" temperatureUnit="celsius" '
         'pressureUnit="milliBars" angularUnit="{a}" directionUnit="{d}"/>',
         '<Imperial linearUnit="{i}" areaUnit="squareFoot" volumeUnit="cubicYard" temperatureUnit="fahrenheit" '
         'pressureUnit="inchHG" angularUnit="{a}" directionUnit="{d}"/>',
         '<Metric linearUnit="meter"/><Imperial linearUnit="foot"/>', ""]
METRIC = ["millimeter", "centimeter", "meter", "kilometer", "foot", "furlong"]
IMPERIAL = ["foot", "USSurveyFoot", "inch", "mile", "meter", "yard"]
ANGULAR = ["radians", "grads", "decimal degrees", "decimal dd.mm.ss", "degrees", ""]
SPIRAL_TYPES = ["clothoid", "bloss", "biquadratic", "cosine", "sinusoid", "cubicParabola", "weinerBogen", "cubic",
                "revBloss", "radioid", "sineHalfWave", "nonsense", ""]
ATTRIBUTES = ["length", "radius", "radiusStart", "radiusEnd", "staStart", "rot", "spiType", "dir", "dirStart",
              "dirEnd", "delta", "lengthIn", "lengthOut", "staAhead", "staBack", "staInternal", "name"]
#: --name values: alignments of the seeds, and none of them.
NAMES = ["Main road", "Ramp B", "US 101", "missing one", ""]


def _q(tag: str) -> str:
    return f"{{{NAMESPACE}}}{tag}"


def _tag(node) -> str:
    return node.tag.split("}")[-1]


# ------------------------------------------------------------------- the seeds
def seed_files(folder: Path) -> dict[str, Path]:
    """The files mutated: the hand-made file, a file in feet with an equation, two files easement writes."""
    out = {"other-tools": DATA / "other-tools.xml"}
    w = layout()
    equation = '<StaEquation staInternal="10500.0" staBack="10500.0" staAhead="11000.0" desc="equation 1"/>'
    path = folder / "feet.xml"
    path.write_text(document(w.rows, w.station - 10000.0, equations=equation), encoding="utf-8")
    out["feet"] = path
    import io
    from contextlib import redirect_stderr, redirect_stdout

    for example in ("elements_clothoid", "railway_cant"):
        path = folder / f"{example}.xml"
        with redirect_stdout(io.StringIO()), redirect_stderr(io.StringIO()):
            assert main(["alignment", str(EXAMPLES_DIR / f"{example}.toml"), "--export", str(path)]) == 0
        out[example] = path
    return out


@pytest.fixture(scope="module")
def seeds(tmp_path_factory) -> dict[str, bytes]:
    return {name: path.read_bytes() for name, path in seed_files(tmp_path_factory.mktemp("seeds")).items()}


# ------------------------------------------------------------------ mutations
ET.register_namespace("", NAMESPACE)


def _elements(root, tags=None) -> list:
    return [e for e in root.iter() if tags is None or _tag(e) in tags]


def mutate(data: bytes, how: str, a: int, b: int, pick: int) -> bytes:
    """One mutation ``how`` of the file, its places chosen by the integers ``a``, ``b``, ``pick``."""
    if how == "cut":
        return data[:a % max(len(data), 1)]
    try:
        return _mutate_tree(data, ET.fromstring(data), how, a, b, pick)
    except ET.ParseError:  # an earlier cut
        return data
    except RecursionError:  # an earlier nest: ElementTree's writer recurses; the file stays as it is
        return data


def _mutate_tree(data: bytes, root, how: str, a: int, b: int, pick: int) -> bytes:
    everything = _elements(root)
    parents = {child: parent for parent in everything for child in parent}
    if how in ("attribute", "remove"):
        nodes = [e for e in everything if e.attrib] or everything
        node = nodes[a % len(nodes)]
        names = sorted(node.attrib) or [ATTRIBUTES[b % len(ATTRIBUTES)]]
        name = names[b % len(names)] if pick % 4 else ATTRIBUTES[b % len(ATTRIBUTES)]
        if how == "remove":
            node.attrib.pop(name, None)
        else:
            node.set(name, VALUES[pick % len(VALUES)])
    elif how == "point":
        nodes = [e for e in everything if (e.text or "").strip()]
        if nodes:
            node = nodes[a % len(nodes)]
            words = node.text.split()
            words[b % len(words)] = VALUES[pick % len(VALUES)]
            if pick % 7 == 0:
                words = words[:1] if pick % 2 else words + ["1", "2"]
            node.text = " ".join(words)
    elif how in ("delete", "duplicate", "reorder", "nest"):
        nodes = [e for e in everything if e in parents]
        node = nodes[a % len(nodes)]
        parent = parents[node]
        siblings = list(parent)
        k = siblings.index(node)
        if how == "delete":
            parent.remove(node)
        elif how == "duplicate":
            parent.insert(k + b % 3, ET.fromstring(ET.tostring(node)))
        elif how == "reorder":
            for child in siblings:
                parent.remove(child)
            order = siblings[::-1] if pick % 2 else siblings[k:] + siblings[:k]
            parent.extend(order)
        else:  # marked here, wrapped in the text below (ElementTree's writer recurses)
            node.set("fuzz-nest", "1")
    elif how == "units":
        units = root.find(_q("Units"))
        if units is not None:
            for child in list(units):
                units.remove(child)
            text = UNITS[a % len(UNITS)].format(m=METRIC[b % len(METRIC)], i=IMPERIAL[b % len(IMPERIAL)],
                                                a=ANGULAR[pick % len(ANGULAR)], d=ANGULAR[(pick // 7) % len(ANGULAR)])
            for child in ET.fromstring(f'<Units xmlns="{NAMESPACE}">{text}</Units>'):
                units.append(child)
    elif how == "equation":
        alignments = _elements(root, ("Alignment",))
        if alignments:
            node = alignments[a % len(alignments)]
            equation = ET.SubElement(node, _q("StaEquation"))
            nice = ["0.0", "1000.0", "1100.0", "1500.0", "10500.0", "11000.0", "3000.0", "999.9995"]
            for k, name in enumerate(("staInternal", "staAhead", "staBack")):
                choice = (b >> (4 * k)) % 12
                if choice < len(nice):
                    equation.set(name, nice[choice])
                elif choice < 11:
                    equation.set(name, VALUES[(pick + k) % len(VALUES)])
            if pick % 5 == 0:
                equation.set("staIncrement", "decreasing")
            if pick % 3 == 0:
                node.insert(0, node[-1] if len(node) else equation)  # before the CoordGeom: order is free
    elif how == "spiral":
        spirals = _elements(root, ("Spiral",)) or _elements(root, ("Curve",))
        if spirals:
            node = spirals[a % len(spirals)]
            what = b % 5
            if what == 0:
                node.set("length", "0")
            elif what == 1:
                node.set("radiusStart", "INF")
                node.set("radiusEnd", "INF")
            elif what == 2:
                node.set("length", "0")
                node.set("radiusStart", "INF")
                node.set("radiusEnd", "INF")
            elif what == 3:
                node.set("spiType", SPIRAL_TYPES[pick % len(SPIRAL_TYPES)])
            else:
                node.set("rot", ["cw", "ccw", "left", ""][pick % 4])
    text = ET.tostring(root, encoding="utf-8", xml_declaration=True)
    if how == "nest":  # the marked element inside ``depth`` elements of one tag, in the text
        marker = b' fuzz-nest="1"'
        start = text.index(marker)
        begin = text.rindex(b"<", 0, start)
        tag = text[begin + 1:start].split()[0]
        gt = text.index(b">", start)
        end = gt + 1 if text[gt - 1:gt] == b"/" else text.index(b"</" + tag + b">", gt) + len(tag) + 3
        wrapper = ["Feature", "CoordGeom", "Line", "Alignment"][b % 4].encode()
        depth = 1 + pick % 5000
        text = (text[:begin] + (b"<" + wrapper + b">") * depth + text[begin:start] + text[start + len(marker):end]
                + (b"</" + wrapper + b">") * depth + text[end:])
    return text


KINDS = ["attribute", "attribute", "attribute", "remove", "point", "point", "delete", "duplicate", "reorder", "nest",
         "units", "units", "equation", "equation", "spiral", "spiral", "cut"]


@st.composite
def mutations(draw):
    return [(draw(st.sampled_from(KINDS)), draw(st.integers(0, 10**6)), draw(st.integers(0, 10**6)),
             draw(st.integers(0, 10**6))) for _ in range(draw(st.integers(1, 3)))]


def run_mutated(folder: Path, data: bytes, changes, variant: int) -> int:
    return fuzz_run(folder, data, changes, variant, ".xml", how=mutate, names=NAMES)


FAST = settings(max_examples=15, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
SLOW = settings(max_examples=EXAMPLES, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


# ------------------------------------------------------------------ the tests
def test_the_seeds_are_read(tmp_path, seeds):
    for k, (name, data) in enumerate(seeds.items()):
        assert run_mutated(tmp_path, data, [], k % 2) == 0, name


def test_mutated_files_fast(tmp_path_factory, seeds):
    # the inner loop: the two quickest seeds, derandomized mutations
    for name in ("feet", "elements_clothoid"):
        @FAST
        @given(changes=mutations(), variant=st.integers(0, 19))
        def check(changes, variant):
            run_mutated(tmp_path_factory.mktemp("m"), seeds[name], changes, variant)

        check()


@pytest.mark.slow  # about 30 s
@pytest.mark.parametrize("name", ["other-tools", "feet", "elements_clothoid", "railway_cant"])
def test_mutated_files(tmp_path_factory, seeds, name):
    @settings(SLOW, max_examples=max(EXAMPLES // 4, 1))
    @given(changes=mutations(), variant=st.integers(0, 19))
    def check(changes, variant):
        run_mutated(tmp_path_factory.mktemp("m"), seeds[name], changes, variant)

    check()


def test_a_missing_name_lists_the_alignments(tmp_path, seeds):
    path = tmp_path / "other-tools.xml"
    path.write_bytes(seeds["other-tools"])
    code, out, err = run([str(path), "--name", "Ramp C", "--json"])
    check_outcome(code, out, err, "other-tools.xml", json_output=True)
    assert code == 2 and "'Ramp C'" in err and "'Main road', 'Ramp B'" in err


# ------------------------------------------------- what the fuzzing found, kept
def _edited(tmp_path, data: bytes, old: str, new: str) -> Path:
    text = data.decode("utf-8")
    assert text.count(old) >= 1, old
    path = tmp_path / "e.xml"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


def _refused(path: Path, *words: str) -> str:
    code, out, err = run([str(path)])
    check_outcome(code, out, err, path.name, json_output=False)
    assert code == 2 and all(w in err for w in words), err
    return err


def _spiral_line(data: bytes) -> str:
    return re.search(r"<Spiral [^>]*>", data.decode("utf-8")).group(0)


@pytest.mark.parametrize("attribute, value", [("length", "1e-320"), ("length", "5e-324"), ("radiusEnd", "1e-320")])
def test_a_subnormal_spiral_length_or_radius_names_the_attribute(tmp_path, seeds, attribute, value):
    # was: "the input's numbers are beyond what double precision can compute (ZeroDivisionError ...)", naming
    # neither file nor element: the Spiral's length squared is 0
    line = _spiral_line(seeds["feet"])
    path = _edited(tmp_path, seeds["feet"], line, re.sub(rf'{attribute}="[^"]*"', f'{attribute}="{value}"', line))
    _refused(path, "CoordGeom element 1 <Spiral>", f"attribute {attribute} = ",
             "must be a number > 0 in m, of magnitude from 1e-12 to 1e+09")


def _equations(tmp_path, seeds, n: int) -> Path:
    rows = "".join(f'<StaEquation staInternal="{10000 + 0.1 * (k + 1):.1f}" staAhead="{20000 + k}"/>' for k in range(n))
    text = re.sub(r"<StaEquation [^>]*/>", rows, seeds["feet"].decode("utf-8"), count=1)
    path = tmp_path / "equations.xml"
    path.write_text(text, encoding="utf-8")
    return path


def test_station_equations_are_counted_and_checked_in_linear_time(tmp_path, seeds):
    # was: every equation's check walked all those before it (4,000 equations: 0.7 s of CPU, 40,000: about 70 s)
    # and the note listed them all in one line of 294 kB; now at most MAX_EQUATIONS, the note lists five
    from easement.io.landxml.alignments import MAX_EQUATIONS, read_alignments

    (found,) = read_alignments(_equations(tmp_path, seeds, MAX_EQUATIONS))
    (note,) = [n for n in found.notes if "station equations (" in n]
    assert f"{MAX_EQUATIONS} station equations (" in note and note.count(" back = ") == 5 and ", ...)" in note
    assert len(note) < 1000
    _refused(_equations(tmp_path, seeds, MAX_EQUATIONS + 1),
             f"{MAX_EQUATIONS + 1} StaEquation elements, more than easement reads (MAX_EQUATIONS = 1000 per alignment)")


def test_a_huge_vertical_curve_length_names_the_attribute(tmp_path, seeds):
    # was: numpy's RuntimeWarnings (overflow in multiply) on stderr while the asymmetric parabola was compared,
    # before the builder refused profile.vpi[2].length = 1e+308
    path = _edited(tmp_path, seeds["other-tools"], 'lengthOut="100.0"', 'lengthOut="1e308"')
    _refused(path, "element 2 <UnsymParaCurve>: attribute lengthOut = '1e308' must be a number > 0 in m, of "
             "magnitude from 1e-12 to 1e+09")


# -------------------------------------------------------- every number, swept
SWEPT = ["1e308", "-1e308", "1e-320", "0"]
_NUMERIC = re.compile(r'(\w+)="(-?\d[^"]*)"|>(-?\d[^<]*)<')


def sweep(data: bytes):
    """Each numeric attribute and each number of a point's text replaced by each of :data:`SWEPT`."""
    text = data.decode("utf-8")
    start = text.index("<Alignments")
    for m in _NUMERIC.finditer(text, start):
        if m.group(1) in ("version", "date", "time"):
            continue
        if m.group(2) is not None:
            spans = [m.span(2)]
        else:
            base = m.start(3)
            spans = [(base + w.start(), base + w.end()) for w in re.finditer(r"\S+", m.group(3))]
        for a, b in spans:
            for value in SWEPT:
                yield (text[:a] + value + text[b:]).encode("utf-8")


@pytest.mark.slow  # about 25 s
@pytest.mark.parametrize("name", ["other-tools", "feet"])
def test_every_number_swept(tmp_path, seeds, name):
    for k, data in enumerate(sweep(seeds[name])):
        path = tmp_path / "m.xml"
        path.write_bytes(data)
        code, out, err = run([str(path)] + (["--json"] if k % 2 else []))
        check_outcome(code, out, err, path.name, json_output=bool(k % 2))


@pytest.mark.parametrize("old, new, words", [
    (">1400.0000000000 101.0000000000<", ">1400.0000000000 1e308<",
     "element 2 <UnsymParaCurve>: text '1400.0000000000 1e308' must be 'station elevation', finite numbers in m of "
     "magnitude <= 1e+09"),
    ('radius="-3000.0"', 'radius="1e308"', "element 3 <CircCurve>: attribute radius = '1e308' must be of magnitude "
     "<= 1e+09 in m"),
])
def test_huge_profile_numbers_name_the_element(tmp_path, seeds, old, new, words):
    # were (found by test_every_number_swept): numpy's RuntimeWarnings (overflow) on stderr while the approximate
    # vertical curves were compared, then the builder's refusal, or exit 0 for a circular curve of R = 1e308 m
    _refused(_edited(tmp_path, seeds["other-tools"], old, new), words)
