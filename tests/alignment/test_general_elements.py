"""The paper's general transition (case e) as an element: TransitionSegment("polynomial", case="e").

It runs from a straight to a straight, given by its tangent lengths t1, t2 (or min_radius) and its signed
deflection, laid out by the PI layout's own construction (layout.plan_general); easement's own IFC files
carry it (io.ifc.read gives case, t1, t2, deflection) and build again to 1e-9 m.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from easement.alignment import PI, GeneralTransitionSpec, HorizontalAlignment
from easement.alignment.chain import GENERAL_LENGTH_TOLERANCE, LineSegment, TransitionSegment
from easement.app.alignment_spec import load_alignment_spec, parse_alignment_spec
from easement.cli import main
from easement.errors import EasementError, SpecError
from easement.io.ifc import write_alignment_ifc
from easement.io.ifc.read import read_alignment
from easement.units import bearing_from_direction

from ..io.alignment_cases import road

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "road_100kmh.toml"


def worst(h, g, n: int = 201) -> list[float]:
    """Largest distance (m) between the two alignments at n stations of every element of ``h``."""
    out = []
    for e in h.elements:
        s = np.linspace(e.start_station, e.end_station, n)
        out.append(float(np.hypot(*(h.point(s) - g.point(s)).T).max()))
    return out


def test_the_examples_ifc_file_builds_the_same_route(tmp_path, capsys):
    # road_100kmh.toml (a case e transition by min_radius between two transition-arc-transition curves) to IFC
    # and back through `easement alignment road.ifc`: every element within 1e-9 m (measured 5.8e-11 m in
    # local terms; the coordinates are ~4.6e6 m, whose spacing of doubles is 9.3e-10 m).
    route = load_alignment_spec(EXAMPLE).route()
    path = tmp_path / "road.ifc"
    write_alignment_ifc(path, route)
    reading = read_alignment(path)
    general = [e for e in reading.spec["element"] if e.get("case") == "e"]
    assert len(general) == 1 and set(general[0]) >= {"t1", "t2", "deflection"}
    assert not [w for w in reading.warnings if "case e" in w]
    assert main(["alignment", str(path)]) == 0
    capsys.readouterr()
    back = load_alignment_spec(path).route()
    h, g = route.horizontal, back.horizontal
    assert [(e.kind, e.start_label, e.end_label) for e in g.elements] == [
        (e.kind, e.start_label, e.end_label) for e in h.elements]
    assert [k.label for k in g.key_points] == [k.label for k in h.key_points]  # the case e's E as well
    assert max(worst(h, g)) <= 1e-9
    s = np.linspace(h.start_station, h.end_station, 5001)
    assert np.hypot(*(h.point(s) - g.point(s)).T).max() <= 1e-9
    assert g.end_station == pytest.approx(h.end_station, abs=1e-9)
    assert max(j.gap for j in g.joints) <= 1e-9


def test_easements_road_file_builds_without_workaround(tmp_path):
    # tests/io/alignment_cases.road(): two case e transitions (a B-spline, and a Bezier from t1 = 250 m,
    # t2 = 300 m) among case a and d ones; its IFC file now builds, every element within 1e-9 m.
    route = road()
    write_alignment_ifc(tmp_path / "road.ifc", route)
    reading = read_alignment(tmp_path / "road.ifc")
    general = [e for e in reading.spec["element"] if e.get("case") == "e"]
    assert [e["form"] for e in general] == ["bspline", "bezier"]
    back = parse_alignment_spec({**reading.spec, "speed_kmh": 100, "e_max": 0.07, "f_max": 0.12}, "ifc").route()
    h, g = route.horizontal, back.horizontal
    assert [e.kind for e in g.elements] == [e.kind for e in h.elements]
    assert max(worst(h, g)) <= 1e-9
    assert g.end_station == pytest.approx(h.end_station, abs=1e-9)


@pytest.mark.parametrize("curve, keys", [
    (GeneralTransitionSpec(t1=250.0, t2=300.0), {"t1": 250.0, "t2": 300.0}),
    (GeneralTransitionSpec(t1=180.0, t2=120.0, form="bspline"), {"t1": 180.0, "t2": 120.0, "form": "bspline"}),
    (GeneralTransitionSpec(min_radius=900.0), {"min_radius": 900.0}),
], ids=["t1-t2", "bspline", "min_radius"])
@pytest.mark.parametrize("turn", [1, -1], ids=["left", "right"])
def test_the_element_is_the_pi_layouts_general_transition(curve, keys, turn):
    # The same curve as a PI layout's GeneralTransitionSpec at a PI of deflection 25 degrees: within 1e-9 m.
    pis = HorizontalAlignment.from_pis((0.0, 0.0), [PI(1000.0, 0.0, curve)],
                                       (1000.0 + 1000.0 * np.cos(np.radians(25.0)),
                                        turn * 1000.0 * np.sin(np.radians(25.0))))
    first, bend, last = pis.elements
    transition = TransitionSegment("polynomial", None, case="e", deflection=turn * 25.0, **keys)
    elements = HorizontalAlignment.from_elements((0.0, 0.0), 90.0, [
        LineSegment(first.length), transition, LineSegment(last.length)])
    assert max(worst(pis, elements)) <= 1e-9
    assert [k.label for k in elements.key_points] == [k.label for k in pis.key_points]
    np.testing.assert_allclose([k.station for k in elements.key_points], [k.station for k in pis.key_points],
                               rtol=0, atol=1e-9)
    assert [j.continuity for j in elements.joints] == ["G3", "G3"]
    # its length, given, agrees with the curve's; a length off by more than the tolerance is refused
    same = TransitionSegment("polynomial", bend.length + 0.5 * GENERAL_LENGTH_TOLERANCE, case="e",
                             deflection=turn * 25.0, **keys)
    assert HorizontalAlignment.from_elements((0.0, 0.0), 90.0, [same]).length == pytest.approx(bend.length, abs=1e-12)
    with pytest.raises(EasementError, match=r"element\[0\]: length = .* give that length") as caught:
        HorizontalAlignment.from_elements((0.0, 0.0), 90.0, [TransitionSegment(
            "polynomial", bend.length + 1e-5, case="e", deflection=turn * 25.0, **keys)])
    assert caught.value.field == "element[0].length"


SPEC = {"start": {"easting": 0.0, "northing": 0.0, "bearing": 90.0}}


def spec_with(transition: dict) -> dict:
    return {**SPEC, "element": [{"type": "line", "length": 100.0},
                                {"type": "transition", "family": "polynomial", **transition},
                                {"type": "line", "length": 100.0}]}


def test_the_element_spec_takes_case_e():
    route = parse_alignment_spec(spec_with({"case": "e", "t1": 250.0, "t2": 300.0, "deflection": -20.0})).route()
    h = route.horizontal
    assert [(e.kind, e.start_label, e.end_label) for e in h.elements] == [
        ("line", "POB", "TS"), ("transition", "TS", "ST"), ("line", "ST", "POE")]
    assert route.horizontal.elements[1].start_station == 100.0
    assert float(bearing_from_direction(h.elements[1].geometry.end_direction)) == pytest.approx(110.0, abs=1e-9)
    assert [j.continuity for j in h.joints] == ["G3", "G3"] and max(j.gap for j in h.joints) == 0.0


@pytest.mark.parametrize("transition, field, message", [
    ({"case": "e", "t1": 250.0, "t2": 300.0}, "element[1].deflection", "deflection is missing"),
    ({"case": "e", "t1": 250.0, "t2": 300.0, "deflection": 0.0}, "element[1].deflection", "strictly between"),
    ({"case": "e", "t1": 250.0, "t2": 300.0, "deflection": 190.0}, "element[1].deflection", "strictly between"),
    ({"case": "e", "t1": 250.0, "deflection": 20.0}, "element[1].t1", "t1 and t2 .* or min_radius"),
    ({"case": "e", "t1": 250.0, "t2": -3.0, "deflection": 20.0}, "element[1].t2", "t2"),
    ({"case": "e", "t1": 250.0, "t2": 300.0, "deflection": 20.0, "end_radius": 500.0}, "element[1].end_radius",
     "straight to a straight"),
    ({"case": "e", "t1": 250.0, "t2": 300.0, "deflection": 20.0, "shape": 0.5}, "element[1].shape", "no shape"),
    ({"case": "a", "end_radius": 500.0, "length": 50.0, "t1": 250.0}, "element[1].t1", 'only by case = "e"'),
    ({"case": "e", "t1": 250.0, "t2": 300.0, "deflection": 20.0, "length": 1.0}, "element[1].length",
     "give that length"),
])
def test_what_case_e_refuses_is_named(transition, field, message):
    with pytest.raises((SpecError, EasementError), match=message) as caught:
        parse_alignment_spec(spec_with(transition)).route()
    assert caught.value.field == field


def test_case_e_keys_belong_to_the_polynomial():
    spec = {**SPEC, "element": [{"type": "transition", "family": "clothoid", "end_radius": 500.0, "length": 50.0,
                                 "t1": 3.0}]}
    with pytest.raises(SpecError, match=r'element\[0\]\.t1 is used only by family = "polynomial"') as caught:
        parse_alignment_spec(spec)
    assert caught.value.field == "element[0].t1"
