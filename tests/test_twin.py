"""easement.twin and `easement compare`: the polynomial twin of a family transition, side by side.

The twin's end conditions and length, the classic shift against the clothoid's series, the certified
lateral distance against a brute-force dense nearest-point computation, the integral of z^2 against
scipy.integrate.quad, the command line's exit codes and one-line errors, and hypothesis properties
over the families, radii of 150-5000 m and lengths of 30-300 m.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.integrate import quad
from scipy.spatial import cKDTree

from easement.app.compare import comparison_summary, comparison_table, format_comparison, parse_compare_spec
from easement.cli import main
from easement.errors import EasementError
from easement.families import FAMILIES, Spiral
from easement.twin import Twin, compare, curve_distance, design_twin, squared_z_integral

V = 100 / 3.6
ROOT = Path(__file__).resolve().parents[1]

TRANSITIONS = [  # (family, L, κ0, κ1): line to arc both ways, arc to line, compound and reverse
    ("clothoid", 100.0, 0.0, 1 / 300),
    ("bloss", 100.0, 0.0, -1 / 300),
    ("helmert", 80.0, 1 / 500, 0.0),
    ("sine", 120.0, -1 / 400, 0.0),
    ("cosine", 90.0, 1 / 300, 1 / 800),
    ("viennese-bend", 120.0, 1 / 400, -1 / 600),
    ("cubic-parabola", 100.0, 0.0, 1 / 300),
    ("cubic-parabola-tangent", 100.0, 0.0, -1 / 450),
]


def _spiral(family, length, k0, k1, **kw):
    return Spiral(family, length, k0, k1, start=(1000.0, 2000.0), start_bearing=30.0, **kw)


@pytest.mark.parametrize("case", ["a", "d"])
@pytest.mark.parametrize("form", ["bezier", "bspline"])
@pytest.mark.parametrize("transition", TRANSITIONS, ids=lambda t: f"{t[0]}-{t[2]:.4g}-{t[3]:.4g}")
def test_the_twin_meets_its_end_conditions_and_length(transition, case, form):
    spiral = _spiral(*transition)
    twin = design_twin(spiral, case, form)
    ends = np.array([0.0, spiral.length])
    assert abs(twin.length - spiral.length) <= 1e-9
    # G0 and G1 at the start: the spiral's start point and bearing.
    assert np.allclose(twin.position(0.0), spiral.start, atol=1e-9, rtol=0)
    assert abs(twin.direction(0.0) - spiral.direction(0.0)) < 1e-12
    # G1 at the end (the spiral's end bearing) and G2 at both ends: the spiral's (actual) end curvatures.
    assert abs(twin.direction(spiral.length) - spiral.direction(spiral.length)) < 1e-12
    assert np.allclose(twin.curvature(ends), spiral.curvature(ends), atol=1e-14, rtol=1e-12)
    if case == "d":  # G3: smooth curvature at both ends
        assert np.all(np.abs(twin.curvature_rate(ends)) < 1e-15)
    # the curve's own conditions are those of the paper's frame: end tangent horizontal
    assert abs(float(twin.curve.theta(twin.curve.delta))) < 1e-14
    assert twin.curve.degree == {("a", "bezier"): 4, ("d", "bezier"): 6, ("a", "bspline"): 3,
                                 ("d", "bspline"): 4}[(case, form)]
    assert twin.reversed == (transition[3] == 0.0)


def test_the_straight_to_arc_twin_is_the_papers_case():
    twin = design_twin(Spiral("clothoid", 100.0, 0.0, 1 / 300), "d")
    assert twin.curve.conditions.case == "d"
    assert design_twin(Spiral("clothoid", 100.0, 1 / 500, 1 / 300)).curve.conditions.case is None
    # arc to straight is the twin of the same spiral run backwards: the same curve, mirrored in the stations
    forward = design_twin(Spiral("bloss", 100.0, 0.0, 1 / 300))
    back = design_twin(Spiral("bloss", 100.0, -1 / 300, 0.0))
    assert np.allclose(back.curve.ordinates, forward.curve.ordinates, atol=1e-12, rtol=0)
    s = np.linspace(0.0, 100.0, 11)
    assert np.allclose(back.curvature(s), -forward.curvature(100.0 - s), atol=1e-15, rtol=0)
    assert np.allclose(back.curvature_rate(s), forward.curvature_rate(100.0 - s), atol=1e-18, rtol=1e-9)


def test_the_twins_curvature_rate_is_the_derivative_of_its_curvature():
    for k0, k1 in ((0.0, 1 / 300), (1 / 300, 0.0), (1 / 400, -1 / 600)):
        twin = design_twin(Spiral("clothoid", 100.0, k0, k1))
        s = np.linspace(1.0, 99.0, 9)
        h = 1e-3
        rate = (twin.curvature(s + h) - twin.curvature(s - h)) / (2 * h)
        assert np.allclose(twin.curvature_rate(s), rate, atol=1e-11, rtol=0)


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_the_clothoid_shift_against_the_series():
    for length, radius in ((100.0, 300.0), (60.0, 1000.0), (200.0, 800.0)):
        c = compare(Spiral("clothoid", length, 0.0, 1 / radius), V)
        series = length**2 / (24 * radius) - length**4 / (2688 * radius**3)
        next_term = length**6 / (506880 * radius**5)
        assert abs(c.figures["spiral"]["shift"] - series) <= 2 * next_term
        # the twin's shift: the same definition on the polynomial's own end point and direction
        end = np.asarray(c.twin.end) - np.asarray(c.spiral.start)
        phi0 = c.spiral.start_direction
        x = math.cos(phi0) * end[0] + math.sin(phi0) * end[1]
        y = -math.sin(phi0) * end[0] + math.cos(phi0) * end[1]
        tau = float(c.twin.direction(c.twin.length)) - phi0
        assert abs(c.figures["twin"]["shift"] - (y - radius * (1 - math.cos(tau)))) < 1e-9
        assert abs(c.figures["twin"]["centre_abscissa"] - (x - radius * math.sin(tau))) < 1e-9
        assert abs(c.figures["twin"]["shift"] - series) < 0.02 * series  # the twin is near the clothoid


def _brute_force(first, second, count_first=4001, count_second=400001):
    """max over a dense sample of ``first`` of the distance to the nearest of a dense sample of ``second``."""
    s = np.linspace(0.0, first.length, count_first)
    tree = cKDTree(second.position(np.linspace(0.0, second.length, count_second)))
    d, _ = tree.query(first.position(s))
    return float(np.max(d)), float(s[int(np.argmax(d))])


@pytest.mark.parametrize("family,case", [("clothoid", "a"), ("bloss", "d"), ("sine", "a"), ("helmert", "d")])
@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_the_lateral_distance_against_a_brute_force_nearest_point(family, case):
    spiral = _spiral(family, 100.0, 0.0, 1 / 300)
    c = compare(spiral, V, case)
    for first, second, d in ((spiral, c.twin, c.spiral_to_twin), (c.twin, spiral, c.twin_to_spiral)):
        brute, where = _brute_force(first, second)
        # the brute force samples the other curve every 0.25 mm (it overstates a point's distance by less than
        # 1e-6 m) and this curve every 25 mm (it may miss the peak by a little)
        assert brute <= d.bound + 1e-6
        assert d.bound - d.value <= 1e-6
        assert abs(d.value - brute) < 2e-6
    assert c.distance == max(c.spiral_to_twin.value, c.twin_to_spiral.value)


def test_the_distance_is_to_the_nearest_point_not_the_same_station():
    # Two clothoids of different lengths on one straight: at the same station they are apart along the
    # curve, but the nearest distance of the shorter one to the longer one is small.
    long = Spiral("clothoid", 100.0, 0.0, 1 / 300)
    short = Spiral("clothoid", 100.0, 0.0, 1 / 301)
    d = curve_distance(short, long)
    s = np.linspace(0.0, 100.0, 1001)
    same_station = float(np.max(np.hypot(*(short.position(s) - long.position(s)).T)))
    assert d.value < same_station
    assert abs(d.value - _brute_force(short, long)[0]) < 2e-6


def test_a_distance_has_a_certificate_that_can_fail():
    # with a coarser tolerance the gap between the value and its bound is wider, never narrower than needed
    spiral = Spiral("bloss", 100.0, 0.0, 1 / 300)
    twin = design_twin(spiral)
    coarse = curve_distance(twin, spiral, tolerance=1e-2)
    fine = curve_distance(twin, spiral, tolerance=1e-7)
    assert coarse.bound - coarse.value <= 1e-2 and fine.bound - fine.value <= 1e-7
    assert coarse.evaluations < fine.evaluations
    assert coarse.value <= fine.bound and fine.value <= coarse.bound
    with pytest.raises(EasementError, match="tolerance"):
        curve_distance(twin, spiral, tolerance=0.0)


@pytest.mark.parametrize("transition", TRANSITIONS, ids=lambda t: f"{t[0]}-{t[2]:.4g}-{t[3]:.4g}")
def test_the_integral_of_z_squared_against_quad(transition):
    kw = {"cant": (0.0, 0.1), "centre_of_gravity_height": 1.8} if transition[0] == "viennese-bend" else {}
    spiral = _spiral(*transition, **kw)
    twin = design_twin(spiral)
    for curve in (spiral, twin):
        result = squared_z_integral(curve, V)
        points = [0.5 * curve.length] if curve is spiral else None
        reference, error = quad(lambda s: float(curve.z(min(s, curve.length), V)) ** 2, 0.0, curve.length,
                                points=points, epsabs=0.0, epsrel=1e-13, limit=200)
        assert abs(result.value - reference) <= 1e-11 * reference + error
        assert 0.0 <= result.bound < 1e-12 * reference


def test_the_integral_of_z_squared_of_the_laws_in_closed_form():
    # ∫z² ds = v⁶ Δκ² / L ∫₀¹ f'(t)² dt: 1, 6/5, 4/3, π²/8, 3/2, 19600 B(7, 7)
    closed = {"clothoid": 1.0, "bloss": 1.2, "helmert": 4 / 3, "cosine": math.pi**2 / 8, "sine": 1.5,
              "viennese-bend": 19600 * math.factorial(6) ** 2 / math.factorial(13)}
    for family, factor in closed.items():
        result = squared_z_integral(Spiral(family, 100.0, 0.0, 1 / 300), V)
        assert result.value == pytest.approx(V**6 / (300**2 * 100) * factor, rel=1e-13)


def test_the_comparison_summary_is_strict_json_and_the_report_has_units():
    c = compare(_spiral("cosine", 90.0, 1 / 300, 1 / 800), V, "d", "bspline")
    summary = comparison_summary(c)
    text = json.dumps(summary, allow_nan=False)
    assert json.loads(text)["twin"]["shift"] is None and summary["twin"]["shape"] is None
    report = format_comparison(summary)
    for header in ("value (m)", "bound (m)", "shift (m)", "max |z| (m/s^3)", "int z^2 ds (m^3/s^6)",
                   "int z^2 dt (m^2/s^5)", "min R (m)", "end bearings (deg)"):
        assert header in report
    assert summary["twin"]["degree"] == 4 and summary["continuity"] == "G3"
    assert summary["spiral"]["z_squared_time_integral"] == pytest.approx(summary["spiral"]["z_squared_integral"] / V)


def test_a_twin_outside_the_monotone_range_says_so():
    spec = parse_compare_spec({"family": "clothoid", "length": 300, "end_radius": 150})
    summary = comparison_summary(spec.compare())
    assert summary["twin"]["shape"] > 1.0 and summary["twin"]["monotone_curvature"] is False
    assert "not monotone" in format_comparison(summary)


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_the_docs_table_is_the_codes():
    text = (ROOT / "docs" / "families.md").read_text(encoding="utf-8")
    section = text[text.index("## The families and their polynomial twins"):]
    table = comparison_table()
    assert table in section


# ------------------------------------------------------------------ the command line
def _run(tmp_path, capsys, spec, *args, suffix=".toml"):
    path = tmp_path / f"c{suffix}"
    if suffix == ".json":
        path.write_text(json.dumps(spec))
    else:
        path.write_text("\n".join(f"{k} = {json.dumps(v)}" for k, v in spec.items()) + "\n")
    code = main(["compare", str(path), *args])
    out, err = capsys.readouterr()
    return code, out, err


GOOD = {"family": "clothoid", "length": 100.0, "end_radius": 300.0, "speed_kmh": 100}


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_cli_compare_prints_the_report_and_json(tmp_path, capsys):
    code, out, err = _run(tmp_path, capsys, GOOD)
    assert code == 0 and err == "" and out.startswith("Comparison: clothoid and its polynomial twin (case a, G2")
    code, out, _ = _run(tmp_path, capsys, {**GOOD, "case": "d", "form": "bspline"}, "--json", suffix=".json")
    summary = json.loads(out)
    assert code == 0 and summary["twin"]["degree"] == 4 and summary["case"] == "d"
    assert summary["distance"]["tolerance"] == 1e-6


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_cli_compare_writes_the_figure(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    target = tmp_path / "cmp.png"
    code, _, err = _run(tmp_path, capsys, GOOD, "--plot", str(target))
    assert code == 0 and err == "" and target.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("change,field", [
    ({"family": None}, "family"),
    ({"family": "klothoid"}, "family"),
    ({"length": -5}, "length"),
    ({"length": "100"}, "length"),
    ({"end_radius": 0}, "end_radius"),
    ({"end_radius": "wide"}, "end_radius"),
    ({"end_radius": "inf"}, "end_radius"),
    ({"speed_kmh": 0}, "speed_kmh"),
    ({"case": "b"}, "case"),
    ({"form": "nurbs"}, "form"),
    ({"radius": 300}, "radius"),
    ({"cant": [0.0]}, "cant"),
    ({"centre_of_gravity_height": 1.8, "cant": [0.0, 0.1]}, "centre_of_gravity_height"),
])
def test_cli_compare_errors_exit_2_with_one_line_naming_the_field(tmp_path, capsys, change, field):
    spec = {**GOOD, **change}
    spec = {k: v for k, v in spec.items() if v is not None}
    code, out, err = _run(tmp_path, capsys, spec, suffix=".json")
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("easement: error: ") and field in err
    with pytest.raises(EasementError) as caught:
        parse_compare_spec(spec)
    assert caught.value.field == field


def test_cli_compare_bad_files_and_plots(tmp_path, capsys):
    assert main(["compare", str(tmp_path / "missing.toml")]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    code, out, err = _run(tmp_path, capsys, GOOD, "--plot", str(tmp_path / "f.gif"))
    assert code == 2 and out == "" and err.count("\n") == 1 and "gif" in err


def test_design_twin_refuses_what_it_cannot_twin():
    with pytest.raises(EasementError, match="case"):
        design_twin(Spiral("clothoid", 100.0, 0.0, 1 / 300), "e")
    with pytest.raises(EasementError, match="form"):
        design_twin(Spiral("clothoid", 100.0, 0.0, 1 / 300), form="nurbs")
    with pytest.raises(EasementError, match="same curvature"):
        design_twin(Spiral("clothoid", 100.0, 1 / 300, 1 / 300))
    with pytest.raises(EasementError, match="turns"):
        design_twin(Spiral("clothoid", 500.0, 0.0, 1 / 150))
    with pytest.raises(EasementError, match="not an easement.families.Spiral"):
        design_twin("clothoid")
    with pytest.raises(EasementError, match="outside the twin"):
        design_twin(Spiral("clothoid", 100.0, 0.0, 1 / 300)).position(101.0)


def test_twin_imports_only_the_core():
    from tests.test_layers import SRC, UPPER, _imports

    for name in ("twin",):
        found = [n for _, names in _imports(SRC / f"{name}.py", f"easement.{name}") for n in names
                 if any(n == u or n.startswith(u + ".") for u in UPPER)]
        assert not found, found


# ------------------------------------------------------------------ properties
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(family=st.sampled_from(sorted(FAMILIES)), radius=st.floats(150.0, 5000.0), length=st.floats(30.0, 300.0),
       left=st.booleans(), to_arc=st.booleans(), case=st.sampled_from(["a", "d"]))
@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_twin_properties(family, radius, length, left, to_arc, case):
    k = (1.0 if left else -1.0) / radius
    to_arc = to_arc or family.startswith("cubic-parabola")  # the cubic parabolas start at a straight
    spiral = Spiral(family, length, 0.0 if to_arc else k, k if to_arc else 0.0, start_bearing=57.0)
    c = compare(spiral, V, case)
    twin = c.twin
    ends = np.array([0.0, length])
    assert isinstance(twin, Twin) and abs(twin.length - length) <= 1e-9
    assert np.allclose(twin.curvature(ends), spiral.curvature(ends), atol=1e-14, rtol=1e-11)
    assert abs(c.end_bearing_difference) < 1e-9
    assert 0.0 <= c.distance <= c.distance_bound <= c.distance + 1e-6
    # the nearest-point distance is at most the same-station distance, at every station
    s = np.linspace(0.0, length, 201)
    same = float(np.max(np.hypot(*(twin.position(s) - spiral.position(s)).T)))
    assert c.distance <= same + 1e-9
    # the twin reaches the spiral's arc curvature, so its smallest radius is at most that arc's
    arc = abs(float(spiral.curvature(length if to_arc else 0.0)))
    assert c.figures["twin"]["min_radius"] <= (1 + 1e-9) / arc
    # the quadratures of ∫z² ds have a finite bound, far below the integral
    for figures in c.figures.values():
        assert 0.0 <= figures["z_squared_integral_bound"] < 1e-12 * figures["z_squared_integral"]


# ------------------------------------------------------------------ every transition of an alignment
ELEMENTS = ROOT / "examples" / "elements_clothoid.toml"


def test_compare_alignment_compares_every_family_transition():
    from easement.app.alignment_spec import load_alignment_spec
    from easement.twin import compare_alignment

    route = load_alignment_spec(ELEMENTS).route()
    found = compare_alignment(route.horizontal, V)
    assert [c.index for c in found] == [1, 3, 5, 7]
    assert [(c.start_label, c.end_label) for c in found] == [("TS", "SC"), ("CS", "ST")] * 2
    for c in found:
        element = route.horizontal.elements[c.index]
        assert c.comparison.spiral == element.geometry.spiral and c.start_station == element.start_station
    # an exit and its entry (same family, L and R) have twins as far from them
    assert found[0].comparison.distance == pytest.approx(found[1].comparison.distance, abs=1e-8)


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_twin_segments_lay_out_the_twins_own_curves():
    from easement.alignment import HorizontalAlignment
    from easement.app.alignment_spec import load_alignment_spec
    from easement.twin import compare_alignment, twin_segments

    spec = load_alignment_spec(ELEMENTS)
    horizontal = spec.route().horizontal
    segments, replaced, kept = twin_segments(horizontal.segments)
    assert replaced == (1, 3, 5, 7) and kept == ()
    assert [segments[k] for k in (0, 2, 4, 6, 8)] == [horizontal.segments[k] for k in (0, 2, 4, 6, 8)]
    new = HorizontalAlignment.from_elements(spec.start, spec.bearing, segments, spec.start_station)
    first = compare_alignment(horizontal, V)[0].comparison.twin
    element = new.elements[1].geometry
    # the chain's polynomial of the twin's C is the twin: same end point, end direction and length
    assert np.allclose(element.end_point, first.end, atol=1e-8, rtol=0)
    assert abs(element.end_direction - float(first.direction(first.length))) < 1e-10
    assert new.elements[1].length == pytest.approx(110.0, abs=1e-9)
    assert max(j.gap for j in new.joints) == 0.0


def test_twin_segments_keep_arc_to_arc_and_refuse_a_non_monotone_twin():
    from easement.alignment.chain import ArcSegment, LineSegment, TransitionSegment
    from easement.twin import twin_segments

    compound = [ArcSegment(300.0, 50.0), TransitionSegment("clothoid", 80.0, 300.0, 800.0), ArcSegment(800.0, 50.0)]
    assert twin_segments(compound)[1:] == ((), (1,))
    sharp = [LineSegment(10.0), TransitionSegment("clothoid", 300.0, end_radius=150.0)]
    with pytest.raises(EasementError, match=r"element\[1\].*monotone") as caught:
        twin_segments(sharp)
    assert caught.value.field == "element[1]"


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_cli_compare_an_alignment_and_replace(tmp_path, capsys):
    import tomllib

    target, drawing = tmp_path / "twins.toml", tmp_path / "twins.dxf"
    code = main(["compare", str(ELEMENTS), "--replace", str(target), "--replace", str(drawing), "--json"])
    out, err = capsys.readouterr()
    summary = json.loads(out)
    assert code == 0 and err == ""
    assert [t["index"] for t in summary["transitions"]] == [1, 3, 5, 7] and summary["replaced"] == [1, 3, 5, 7]
    assert drawing.exists() and target.exists()
    before = tomllib.loads(ELEMENTS.read_text())
    after = tomllib.loads(target.read_text())
    assert {k: v for k, v in after.items() if k != "element"} == {k: v for k, v in before.items() if k != "element"}
    for k, (old, new) in enumerate(zip(before["element"], after["element"])):
        if k in (1, 3, 5, 7):
            assert new["family"] == "polynomial" and new["length"] == old["length"] and new["case"] == "a"
        else:
            assert new == old
    # the written spec is an alignment easement reads, and compares again: no family transition is left
    assert main(["compare", str(target)]) == 0
    assert "no transition of a family" in capsys.readouterr().out
    code = main(["compare", str(ELEMENTS), "--case", "d", "--form", "bspline"])
    assert code == 0 and "case d (G3), bspline" in capsys.readouterr().out


@pytest.mark.parametrize("args,word", [
    (["--replace", "{tmp}/x.toml"], "replace"),  # a PI layout has no elements to replace
    (["--plot", "{tmp}/x.gif"], "gif"),  # an alignment's figure is drawn (tests/app/test_compare_plot.py); not as GIF
])
def test_cli_compare_alignment_errors(tmp_path, capsys, args, word):
    spec = ROOT / "examples" / "tutorial.toml"
    code = main(["compare", str(spec), *[a.format(tmp=tmp_path) for a in args]])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and err.count("\n") == 1 and word in err
    assert not (tmp_path / "x.toml").exists()


def test_cli_compare_flags_for_alignments_only(tmp_path, capsys):
    code, out, err = _run(tmp_path, capsys, GOOD, "--case", "d")
    assert code == 2 and out == "" and err.count("\n") == 1 and "--case" in err


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_cli_compare_another_tools_file_and_replace_as_json(tmp_path, capsys):
    source = ROOT / "tests" / "data" / "landxml" / "other-tools.xml"
    target = tmp_path / "main.json"
    code = main(["compare", str(source), "--name", "Main road", "--replace", str(target), "--json"])
    out, err = capsys.readouterr()
    summary = json.loads(out)
    assert code == 0 and summary["kept"] == [7]  # the cosine from -400 m to -250 m: arc to arc
    assert {t["family"] for t in summary["transitions"]} >= {"clothoid", "bloss", "helmert", "sine"}
    written = json.loads(target.read_text())
    kinds = [(e["type"], e.get("family")) for e in written["element"]]
    assert kinds[1] == ("transition", "polynomial") and kinds[7] == ("transition", "cosine")
    assert main(["alignment", str(target)]) == 0
    capsys.readouterr()


def test_cli_compare_replace_never_overwrites_its_input(tmp_path, capsys):
    copy = tmp_path / "road.toml"
    copy.write_text(ELEMENTS.read_text())
    code = main(["compare", str(copy), "--replace", str(copy)])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and err.count("\n") == 1 and "replace" in err
    assert copy.read_text() == ELEMENTS.read_text()
