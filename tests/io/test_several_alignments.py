"""Several alignments: one IFC or LandXML file holds them all, other formats get one file per alignment.

``easement alignment FILE`` of a LandXML or IFC file with several alignments
and no ``--name`` reads all of them (issue 12): a summary each (``--json`` a
list in file order), and ``--export``: ``.ifc``/``.xml`` one file with every
alignment, ``.csv``/``.dxf``/reports ``road-<name>.csv`` per alignment.  The
files written are read back by easement's readers (every alignment, by name),
by IfcOpenShell's validator and against the LandXML XSD.
"""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path

import ifcopenshell
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from easement.alignment.route import Route
from easement.app.alignment_spec import load_alignment_specs
from easement.cli import main
from easement.errors import EasementError, FormatError
from easement.io.alignment_export import alignment_path, alignment_targets, export_alignment, routes_of
from easement.io.alignment_landxml import read_alignment_landxml, write_alignment_landxml
from easement.io.ifc import write_alignment_ifc
from easement.io.ifc.read import read_alignments as read_ifc

from .alignment_cases import plain, road
from .ifc.test_curve import validation_errors

OTHER_TOOLS = Path(__file__).resolve().parents[1] / "data" / "landxml" / "other-tools.xml"
SUBSET = Path(__file__).resolve().parents[1] / "data" / "landxml" / "landxml-1.2-subset.xsd"


def renamed(route, name):
    return Route(route.horizontal, route.profile, name)


def both():
    return [road(), renamed(plain(), "Ramp B")]


def test_alignment_path_names_and_distinct():
    assert alignment_path("a/road.csv", "Main road").as_posix() == "a/road-Main_road.csv"
    assert alignment_path("road.CSV", "..x/y..").name == "road-x_y.CSV"
    taken: set = set()
    assert [alignment_path("r.csv", n, taken).name for n in ("A", "a", "A", "ä")] == [
        "r-A.csv", "r-a-2.csv", "r-A-3.csv", "r-alignment.csv"]


def test_alignment_targets():
    assert alignment_targets(["r.csv", "r.ifc"], ["one"]) == [(Path("r.csv"), (0,)), (Path("r.ifc"), (0,))]
    assert alignment_targets(["r.csv", "r.ifc", "r.xml", "r.dxf"], ["A", "B"]) == [
        (Path("r-A.csv"), (0,)), (Path("r-B.csv"), (1,)), (Path("r.ifc"), (0, 1)), (Path("r.xml"), (0, 1)),
        (Path("r-A.dxf"), (0,)), (Path("r-B.dxf"), (1,))]
    with pytest.raises(EasementError, match="step"):
        alignment_targets(["r.step"], ["A", "B"])


def test_routes_of_refuses_what_is_not_routes():
    assert routes_of(plain()) == (plain(),)
    for bad, field in (([], "route"), ("road", "route"), ([plain(), 3], "route[1]")):
        with pytest.raises(EasementError) as error:
            routes_of(bad)
        assert error.value.field == field


@pytest.mark.slow
def test_landxml_holds_every_route(tmp_path):
    path = tmp_path / "two.xml"
    write_alignment_landxml(path, both())
    s = np.linspace(0.0, 1.0, 401)
    for route in both():
        back = read_alignment_landxml(path, route.name)
        stations = route.horizontal.start_station + s * route.horizontal.length
        assert np.array_equal(back.horizontal.point(stations), route.horizontal.point(stations))
        assert (back.profile is None) == (route.profile is None)
    with pytest.raises(FormatError, match=r"2 easement alignments \('road', 'Ramp B'\); give the name of one"):
        read_alignment_landxml(path)
    xmlschema = pytest.importorskip("xmlschema")
    xmlschema.XMLSchema(str(SUBSET)).validate(str(path))


@pytest.mark.slow
def test_ifc_holds_every_route(tmp_path):
    path = tmp_path / "two.ifc"
    write_alignment_ifc(path, both(), crs_name="EPSG:25830")
    model = ifcopenshell.open(str(path))
    assert [a.Name for a in model.by_type("IfcAlignment")] == ["road", "Ramp B"]
    (aggregate,) = [r for r in model.by_type("IfcRelAggregates") if r.RelatingObject.is_a("IfcProject")]
    assert [o.is_a() for o in aggregate.RelatedObjects] == ["IfcSite", "IfcAlignment", "IfcAlignment"]
    assert validation_errors(path) == []
    found = read_ifc(path)
    assert [f.name for f in found] == ["road", "Ramp B"]
    for reading, route in zip(found, both()):
        assert [e["type"] for e in reading.spec["element"]] == [e.kind for e in route.horizontal.elements]
    with pytest.raises(EasementError, match="alignment_name") as error:
        write_alignment_ifc(tmp_path / "x.ifc", both(), alignment_name="one")
    assert error.value.field == "alignment_name" and not (tmp_path / "x.ifc").exists()


@pytest.mark.slow
def test_export_alignment_of_several(tmp_path):
    paths = [tmp_path / "r.xml", tmp_path / "r.csv", tmp_path / "r.dxf", tmp_path / "r.ifc"]
    written = export_alignment(paths, both(), options={"csv": {"interval": 100.0}})
    assert [p.name for p in written] == ["r.xml", "r-road.csv", "r-Ramp_B.csv", "r-road.dxf", "r-road_profile.dxf",
                                         "r-Ramp_B.dxf", "r.ifc"]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in written)
    with open(tmp_path / "r-Ramp_B.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert float(rows[-1]["station_m"]) == pytest.approx(plain().horizontal.end_station, abs=1e-6)
    with pytest.raises(EasementError, match="checks must be a list of 2"):
        export_alignment([tmp_path / "s.json"], both(), checks=[None])


def test_command_reads_every_alignment(tmp_path, capsys):
    names = ["Main road", "Ramp B"]
    assert [s.name for s in load_alignment_specs(OTHER_TOOLS)] == names
    assert [s.name for s in load_alignment_specs(OTHER_TOOLS, "Ramp B")] == ["Ramp B"]
    assert main(["alignment", str(OTHER_TOOLS), "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)
    assert isinstance(listed, list) and [s["name"] for s in listed] == names
    assert main(["alignment", str(OTHER_TOOLS), "--json", "--name", "Ramp B"]) == 0
    assert json.loads(capsys.readouterr().out) == listed[1]
    out = tmp_path / "out"
    out.mkdir()
    args = ["alignment", str(OTHER_TOOLS), "--export", str(out / "r.csv"), "--export", str(out / "r.xml"),
            "--export", str(out / "r.ifc"), "--interval", "50"]
    assert main(args) == 0
    capsys.readouterr()
    assert sorted(p.name for p in out.iterdir()) == ["r-Main_road.csv", "r-Ramp_B.csv", "r.ifc", "r.xml"]
    for back in ("r.xml", "r.ifc"):  # the round trip: both alignments, the same lengths
        assert main(["alignment", str(out / back), "--json"]) == 0
        again = json.loads(capsys.readouterr().out)
        assert [s["name"] for s in again] == names
        for a, b in zip(again, listed):
            assert a["length"] == pytest.approx(b["length"], abs=1e-6)
            assert len(a["elements"]) == len(b["elements"])


def test_a_bad_target_of_one_alignment_leaves_no_file(tmp_path, capsys):
    (tmp_path / "r-Ramp_B.csv").mkdir()  # the second alignment's target is a folder
    assert main(["alignment", str(OTHER_TOOLS), "--export", str(tmp_path / "r.csv"),
                 "--export", str(tmp_path / "r.xml")]) == 2
    assert "r-Ramp_B.csv" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r-Ramp_B.csv"]


@settings(max_examples=80, deadline=None)
@given(names=st.lists(st.text(max_size=30), min_size=1, max_size=8))
def test_alignment_paths_are_safe_and_distinct_for_any_names(names):
    taken: set = set()
    files = [alignment_path("out/road.csv", name, taken) for name in names]
    assert len({f.name.lower() for f in files}) == len(files)
    for file in files:
        assert file.parent == Path("out") and file.suffix == ".csv"
        assert re.fullmatch(r"road-[A-Za-z0-9][A-Za-z0-9._-]*", file.stem)


def test_a_name_no_alignment_has(tmp_path):
    for name in ("Ramp C", ""):
        with pytest.raises(FormatError, match="the file holds 'Main road', 'Ramp B'") as error:
            load_alignment_specs(OTHER_TOOLS, name)
        assert error.value.field == "name"
