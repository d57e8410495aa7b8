"""Every file easement writes, easement reads back: the written curve's degree, knots and control points.

For every format that :mod:`easement.io.export` (a single transition) or
:mod:`easement.io.alignment_export` (a route) writes and
:func:`easement.io.read.read_spline` reads, a file is written with the real
writers and read back with ``read_spline``; the degree must be the curve's,
the knots the curve's (normalised to [0, 1]: DXF, STEP and IGES carry them on
[0, Δ]) and the control points the curve's map control points to 1e-9 m.  A
route's transitions are compared in the direction of travel
(:meth:`~easement.alignment.elements.Transition.forward`), as every route
format holds them, and picked one by one (``handle`` for DXF, ``name`` for
LandXML and IFC).  The reference is the curve's own NURBS
(:meth:`~easement.placement.PlacedCurve.nurbs`); the DXF handles of a route
are listed with ezdxf, independently of easement's reader.

Also the issue's reproduction: ``easement alignment examples/road_100kmh.toml
--export road.xml`` then ``easement analyze road.xml`` (and ``.ifc``), in
process, exit 0.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from easement import design, reference
from easement.cli import main
from easement.errors import EasementError
from easement.io.alignment_export import export_alignment
from easement.io.export import export
from easement.io.read import READERS, read_spline
from easement.placement import PlacedCurve, Placement

from .alignment_cases import plain, road

PLACE = Placement(431250.5, 4581000.25, 63.5)  # survey-sized map coordinates
SINGLE_SUFFIXES = (".dxf", ".step", ".iges", ".xml", ".json", ".ifc")
ROUTE_SUFFIXES = (".dxf", ".xml", ".ifc")
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ATOL = 1e-9  # m


def same_curve(read, nurbs):
    """``read`` (SplineData) is the curve ``nurbs`` (NurbsData): degree, knots on [0, 1], control points to 1e-9 m."""
    assert read.degree == nurbs.degree
    knots = np.asarray(read.knots, dtype=float)
    knots = (knots - knots[0]) / (knots[-1] - knots[0])
    np.testing.assert_allclose(knots, nurbs.knots, rtol=0, atol=1e-15)
    points = np.asarray(read.control_points, dtype=float)
    assert points.shape == nurbs.control_points.shape
    np.testing.assert_allclose(points, nurbs.control_points, rtol=0, atol=ATOL)
    assert read.weights is None or np.all(np.asarray(read.weights) == 1.0)


def test_every_written_single_format_is_read():
    """The formats compared here are all that are both written and read: nothing is left out."""
    from easement.io.export import FORMATS

    both = sorted({s for s in FORMATS} & set(READERS))
    assert both == sorted(SINGLE_SUFFIXES + (".stp", ".igs"))


@pytest.mark.parametrize("suffix", SINGLE_SUFFIXES)
@pytest.mark.parametrize("case, form", [("c", "bspline"), ("e", "bezier"), ("b", "bspline")])
def test_single_transition_read_back(tmp_path, suffix, case, form):
    placed = PlacedCurve(design(reference.example_conditions(case), form), PLACE, name=f"case {case}")
    path = export(tmp_path / f"curve{suffix}", placed)
    read = read_spline(path)
    same_curve(read, placed.nurbs())


@pytest.fixture(scope="module", params=["road", "plain"])
def route(request):
    return {"road": road, "plain": plain}[request.param]()


@pytest.fixture(scope="module")
def route_files(route, tmp_path_factory):
    folder = tmp_path_factory.mktemp(f"read_back_{route.name}")
    paths = export_alignment([folder / f"{route.name}{s}" for s in ROUTE_SUFFIXES], route)
    return {p.suffix: p for p in paths if not p.stem.endswith("_profile")}


def transitions(route):
    """(index, forward NurbsData) of every transition of the route, in order."""
    h = route.horizontal
    return [(e.index, h.geometry[e.index].forward().placed.nurbs()) for e in h.elements if e.kind == "transition"]


@pytest.mark.parametrize("suffix", [".xml", ".ifc"])
def test_route_transitions_read_back_by_name(route, route_files, suffix):
    path = route_files[suffix]
    expected = transitions(route)
    assert len(expected) >= 2
    for index, nurbs in expected:
        read = read_spline(path, name=f"element {index}")
        assert read.source.endswith(f"'element {index}'")
        same_curve(read, nurbs)
    # Without a name: the first transition, and the source says there are more and names them.
    first = read_spline(path)
    same_curve(first, expected[0][1])
    assert f"the first of {len(expected)} " in first.source
    assert ", ".join(f"'element {i}'" for i, _ in expected) in first.source
    with pytest.raises(EasementError, match=r"no (curve|transition) named 'element 0'; the file holds 'element "):
        read_spline(path, name="element 0")  # element 0 is a line


def test_route_dxf_transitions_read_back_by_handle(route, route_files):
    ezdxf = pytest.importorskip("ezdxf")
    path = route_files[".dxf"]
    doc = ezdxf.readfile(str(path))
    handles = [e.dxf.handle for e in doc.modelspace() if e.dxftype() == "SPLINE"]
    expected = transitions(route)
    assert len(handles) == len(expected)
    for handle, (_, nurbs) in zip(handles, expected):
        same_curve(read_spline(path, handle=handle), nurbs)
    same_curve(read_spline(path), expected[0][1])  # the first SPLINE by default
    same_curve(read_spline(path, layer="ALIGNMENT_TRANSITION"), expected[0][1])


def test_name_applies_to_landxml_and_ifc_only(tmp_path):
    placed = PlacedCurve(design(reference.example_conditions("c"), "bezier"), PLACE)
    path = export(tmp_path / "curve.step", placed)
    with pytest.raises(EasementError, match=r"name = 'x' applies to LandXML and IFC files only, not to \.step"):
        read_spline(path, name="x")


@pytest.mark.parametrize("suffix", [".xml", ".ifc"])
def test_issue_reproduction_alignment_export_then_analyze(tmp_path, monkeypatch, capsys, suffix):
    """`easement alignment examples/road_100kmh.toml --export road.xml`, then `easement analyze road.xml`."""
    monkeypatch.chdir(tmp_path)
    assert main(["alignment", str(EXAMPLES / "road_100kmh.toml"), "--export", f"road{suffix}"]) == 0
    capsys.readouterr()
    assert main(["analyze", f"road{suffix}"]) == 0
    out, err = capsys.readouterr()
    assert err == "" and "element 1" in out and "nonparametric" in out.lower()
