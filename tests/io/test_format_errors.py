"""Every reader reports a file it cannot read as a FormatError (an EasementError), naming the file."""

import pytest

from easement.errors import EasementError, FormatError
from easement.io.alignment_landxml import read_alignment_landxml
from easement.io.design_json import read_design_json
from easement.io.dxf import read_dxf
from easement.io.iges import read_iges
from easement.io.landxml import read_landxml
from easement.io.read import read_spline
from easement.io.step import read_step

READERS = [
    (read_dxf, ".dxf", "0\nSECTION\n2\nNOT-A-SECTION\n"),
    (read_step, ".step", "ISO-10303-21;\nHEADER;\nENDSEC;\nDATA;\n#1=CARTESIAN_POINT('',(0.,0.));\nENDSEC;\nEND-ISO-10303-21;\n"),
    (read_iges, ".iges", "this is not an IGES file\n"),
    (read_landxml, ".xml", "<LandXML version='1.2'><Units/></LandXML"),
    (read_alignment_landxml, ".xml", "<LandXML xmlns='http://www.landxml.org/schema/LandXML-1.2' version='1.2'/>"),
    (read_design_json, ".json", '{"format": "something else"}'),
]


@pytest.mark.parametrize("reader, suffix, text", READERS, ids=lambda v: getattr(v, "__name__", None))
def test_a_malformed_file_is_a_format_error_naming_it(reader, suffix, text, tmp_path):
    path = tmp_path / f"broken{suffix}"
    path.write_text(text)
    with pytest.raises(FormatError) as caught:
        reader(path)
    assert "broken" in str(caught.value)
    assert isinstance(caught.value, EasementError) and isinstance(caught.value, ValueError)


@pytest.mark.parametrize("reader, suffix, text", READERS, ids=lambda v: getattr(v, "__name__", None))
def test_a_missing_file_is_a_format_error(reader, suffix, text, tmp_path):
    with pytest.raises(FormatError, match="missing" + suffix.replace(".", r"\.") + ".*(does not exist|No such file)"):
        reader(tmp_path / f"missing{suffix}")


def test_read_spline_refuses_an_unknown_suffix_as_a_format_error(tmp_path):
    with pytest.raises(FormatError, match=r"has suffix '\.dwg'; valid suffixes: \.dxf"):
        read_spline(tmp_path / "drawing.dwg")
