"""Alignment exports: suffix → writer, checks before any work, all-or-nothing writes, each file read back."""

from __future__ import annotations

import csv
import errno
import os
import sys

import ezdxf
import ifcopenshell
import pytest

from easement.errors import EasementError
from easement.io import alignment_export
from easement.io.alignment_export import (
    ALIGNMENT_FORMAT_NAMES,
    ALIGNMENT_FORMATS,
    check_alignment_exports,
    export_alignment,
    route_parts,
)
from easement.io.alignment_landxml import read_alignment_landxml

from .alignment_cases import plain, road


def listing(folder):
    return sorted(p.name for p in folder.iterdir())


def test_registry():
    assert list(ALIGNMENT_FORMATS) == [".dxf", ".ifc", ".xml", ".csv"]
    assert ALIGNMENT_FORMAT_NAMES == ("dxf", "ifc", "landxml", "csv")
    assert {f.function for f in ALIGNMENT_FORMATS.values()} == {
        "write_alignment_dxf", "write_alignment_ifc", "write_alignment_landxml", "write_alignment_csv"}


# ------------------------------------------------------------------- checks
@pytest.mark.parametrize("name", ["road.step", "road", "road.json", "road.svg"])
def test_unknown_suffix_lists_the_valid_ones(tmp_path, name):
    with pytest.raises(EasementError) as info:
        check_alignment_exports([tmp_path / name])
    assert name in str(info.value) and "valid suffixes: .dxf, .ifc, .xml, .csv" in str(info.value)


def test_suffix_is_case_insensitive(tmp_path):
    formats = check_alignment_exports([tmp_path / "a.DXF", tmp_path / "b.Ifc", tmp_path / "c.XML", tmp_path / "d.csv"])
    assert [f.name for f in formats] == ["dxf", "ifc", "landxml", "csv"]
    assert listing(tmp_path) == []  # the writability probes leave nothing


def test_folder_problems(tmp_path):
    with pytest.raises(EasementError, match="folder .*no.* does not exist"):
        check_alignment_exports([tmp_path / "no" / "a.csv"])
    (tmp_path / "file").write_text("x")
    with pytest.raises(EasementError, match="is not a folder"):
        check_alignment_exports([tmp_path / "file" / "a.csv"])
    (tmp_path / "dir.ifc").mkdir()
    with pytest.raises(EasementError, match="dir.ifc.*it is a folder"):
        check_alignment_exports([tmp_path / "dir.ifc"])
    (tmp_path / "a_profile.dxf").mkdir()  # the profile drawing's target is checked too
    with pytest.raises(EasementError, match="a_profile.dxf.*it is a folder"):
        check_alignment_exports([tmp_path / "a.dxf"])
    check_alignment_exports([tmp_path / "a.dxf"], profile=False)  # no profile, no profile drawing


def test_unwritable_folder(tmp_path, monkeypatch):
    real_open = os.open

    def refuse(path, flags, mode=0o777):
        if str(path).endswith(".probe"):
            raise PermissionError(errno.EACCES, "Permission denied")
        return real_open(path, flags, mode)

    monkeypatch.setattr(os, "open", refuse)
    with pytest.raises(EasementError, match=r"is not writable \(Permission denied\)"):
        check_alignment_exports([tmp_path / "a.xml"])


def test_duplicates_and_protected(tmp_path):
    spec = tmp_path / "survey.xml"  # an input file that has an export suffix
    spec.write_text("")
    with pytest.raises(EasementError, match="same file is given twice"):
        check_alignment_exports([tmp_path / "a.csv", tmp_path / "." / "a.csv"])
    with pytest.raises(EasementError, match="a_profile.dxf.*same file is given twice"):
        check_alignment_exports([tmp_path / "a.dxf", tmp_path / "a_profile.dxf"])
    with pytest.raises(EasementError, match="would overwrite an input file"):
        check_alignment_exports([tmp_path / "a.csv", spec], protect=[spec])


@pytest.mark.parametrize("options, words", [
    ({"csv": {"intervall": 5.0}}, ["csv export options", "intervall", "valid options: interval, offsets"]),
    ({"dxf": {"exaggeration": 5.0}}, ["dxf export options", "vertical_exaggeration"]),
    ({"step": {}}, ["unknown alignment format 'step'", "valid formats: dxf, ifc, landxml, csv"]),
    ({"csv": 5}, ["options['csv'] must be a mapping"]),
    ([("csv", {})], ["options must map format names"]),
])
def test_bad_options(tmp_path, options, words):
    with pytest.raises(EasementError) as info:
        check_alignment_exports([tmp_path / "a.csv", tmp_path / "b.dxf"], options)
    for word in words:
        assert word in str(info.value), (word, str(info.value))
    with pytest.raises(EasementError):
        export_alignment([tmp_path / "a.csv", tmp_path / "b.dxf"], road(), options=options)
    assert listing(tmp_path) == []


def test_missing_optional_library(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "ezdxf", None)
    with pytest.raises(EasementError, match=r"DXF export needs ezdxf.*pip install 'easement\[dxf\]'"):
        check_alignment_exports([tmp_path / "a.dxf"])
    monkeypatch.setitem(sys.modules, "ifcopenshell", None)
    with pytest.raises(EasementError, match=r"pip install 'easement\[ifc\]'"):
        export_alignment([tmp_path / "a.csv", tmp_path / "a.ifc"], road())
    assert listing(tmp_path) == []


def test_not_a_route(tmp_path):
    with pytest.raises(EasementError, match="route = 'road' is a str, not a route; give an easement.alignment"):
        export_alignment([tmp_path / "a.csv"], "road")
    # Something with a route's attributes is not a route (a Route checks its parts when it is made).
    with pytest.raises(EasementError, match="is a R, not a route"):
        route_parts(type("R", (), {"horizontal": road().horizontal, "profile": None, "name": "x"})())
    route = road()
    assert route_parts(route) == (route.horizontal, route.profile, route.name)
    assert listing(tmp_path) == []


# ------------------------------------------------------------------ writing
def test_every_format_written_and_read_back(tmp_path):
    paths = [tmp_path / "road.dxf", tmp_path / "road.ifc", tmp_path / "road.xml", tmp_path / "road.csv"]
    written = export_alignment(paths, road(), options={"csv": {"interval": 100.0, "offsets": (-3.5, 3.5)},
                                                       "dxf": {"vertical_exaggeration": 5.0}})
    assert [p.name for p in written] == ["road.dxf", "road_profile.dxf", "road.ifc", "road.xml", "road.csv"]
    assert listing(tmp_path) == sorted(p.name for p in written)  # no staging folder left
    h = road().horizontal
    plan = ezdxf.readfile(tmp_path / "road.dxf")
    assert len([e for e in plan.modelspace() if e.dxf.layer.startswith("ALIGNMENT_")
                and e.dxftype() in ("LINE", "ARC", "SPLINE")]) == len(h.elements)
    profile = ezdxf.readfile(tmp_path / "road_profile.dxf")
    assert profile.header.custom_vars.get("easement_vertical_exaggeration") == "5.0"
    model = ifcopenshell.open(str(tmp_path / "road.ifc"))
    assert len(model.by_type("IfcGradientCurve")) == 1 and model.by_type("IfcAlignment")[0].Name == "road"
    assert read_alignment_landxml(tmp_path / "road.xml").horizontal.end_station == h.end_station
    with open(tmp_path / "road.csv", newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    assert "offset_left_3.5_easting_m" in rows[0] and rows[0]["label"] == "POB"
    assert [r["station_m"] for r in rows if not r["label"]][:2] == ["1100.000000", "1200.000000"]


def test_no_profile_no_profile_drawing(tmp_path):
    written = export_alignment([tmp_path / "plain.dxf", tmp_path / "plain.csv"], plain())
    assert [p.name for p in written] == ["plain.dxf", "plain.csv"]
    assert listing(tmp_path) == ["plain.csv", "plain.dxf"]


def test_profile_drawing_can_be_left_out(tmp_path):
    written = export_alignment([tmp_path / "road.dxf"], road(), options={"dxf": {"profile": False}})
    assert [p.name for p in written] == ["road.dxf"] and listing(tmp_path) == ["road.dxf"]


# ------------------------------------------------------------ all or nothing
def test_a_failing_writer_leaves_no_file(tmp_path):
    (tmp_path / "keep.csv").write_text("old")
    targets = [tmp_path / "a.dxf", tmp_path / "a.xml", tmp_path / "keep.csv"]
    # The CSV writer fails at write time (too many rows), after the DXF and LandXML were written.
    with pytest.raises(EasementError, match="interval"):
        export_alignment(targets, road(), options={"csv": {"interval": 1e-6}})
    assert listing(tmp_path) == ["keep.csv"]
    assert (tmp_path / "keep.csv").read_text() == "old"


def test_an_unexpected_error_leaves_no_file(tmp_path, monkeypatch):
    import easement.io.landxml.route as landxml  # the module the registry imports the writer from

    def boom(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(landxml, "write_alignment_landxml", boom)
    with pytest.raises(OSError, match="No space"):
        export_alignment([tmp_path / "a.dxf", tmp_path / "a.csv", tmp_path / "a.xml"], road())
    assert listing(tmp_path) == []


def test_a_bad_target_stops_before_any_work(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(alignment_export, "write_staged", lambda jobs: calls.append(jobs))
    with pytest.raises(EasementError, match="unknown suffix '.txt'"):
        export_alignment([tmp_path / "a.csv", tmp_path / "b.txt"], road())
    assert calls == [] and listing(tmp_path) == []


def test_targets_in_several_folders(tmp_path):
    (tmp_path / "one").mkdir()
    (tmp_path / "two").mkdir()
    written = export_alignment([tmp_path / "one" / "r.dxf", tmp_path / "two" / "r.csv"], road())
    assert [p.relative_to(tmp_path).as_posix() for p in written] == ["one/r.dxf", "one/r_profile.dxf", "two/r.csv"]
    assert listing(tmp_path / "one") == ["r.dxf", "r_profile.dxf"] and listing(tmp_path / "two") == ["r.csv"]


def test_replaces_existing_files(tmp_path):
    for name in ("r.dxf", "r_profile.dxf"):
        (tmp_path / name).write_text("old")
    export_alignment([tmp_path / "r.dxf"], road())
    assert ezdxf.readfile(tmp_path / "r_profile.dxf").header.custom_vars.get("easement_route") == "road"
    assert listing(tmp_path) == ["r.dxf", "r_profile.dxf"]
