"""``easement paper``: the printed tables agree with the paper, and the folder it writes is sound.

Reference values are read from ``data/paper.json`` here, independently of the
rows :mod:`easement.paper` builds from it.
"""

from __future__ import annotations

import io
import sys
import math
import xml.etree.ElementTree as ET
from fractions import Fraction
from html.parser import HTMLParser

import pytest

from easement import paper
from easement.errors import EasementError
from easement.reference import load, parse_entry

EXPECTED_FILES = {
    "fig5_case_b.svg", "fig5_case_b.png",
    "fig6_case_c.svg", "fig6_case_c.png",
    "fig7_case_e.svg", "fig7_case_e.png",
    "index.html", "tables.txt",
}


@pytest.fixture(scope="module")
def rows():
    return paper.table4_rows()


@pytest.fixture(scope="module")
def output(tmp_path_factory):
    pytest.importorskip("matplotlib")
    out = tmp_path_factory.mktemp("paper") / "new" / "folder"  # created by run()
    stream = io.StringIO()
    paper.run(out, stream=stream)
    return out, stream.getvalue()


# ------------------------------------------------------------------ Table 4
def test_table4_has_every_example_and_form(rows):
    assert [(r.case, r.form) for r in rows] == [
        (c, f) for c in ("b", "c", "e") for f in ("bezier", "bspline")
    ]


def test_table4_rows_agree_with_paper_json(rows):
    examples = load()["examples"]
    for r in rows:
        printed = examples[r.case][r.form]
        assert r.degree == printed["degree"]
        assert [v.printed for v in r.ordinates] == printed["ordinates"]
        for value, text in zip(r.ordinates, printed["ordinates"]):
            assert parse_entry(text).agrees(value.computed), (r.case, r.form, value)
            assert value.agrees is True
            assert value.computed == r.curve.ordinates[int(value.name[1:])] / r.delta
        if r.form == "bspline":
            for value, text in zip(r.abscissae, printed["abscissae"]):
                assert parse_entry(text).agrees(value.computed), (r.case, r.form, value)
                assert value.agrees is True
            assert r.knots == tuple(Fraction(t) for t in printed["paper_knots"])
            assert r.knots_agree is True
        else:  # the paper prints no Bézier abscissae: they are k/n (Eq. 2)
            assert all(v.printed is None and v.agrees is None for v in r.abscissae)
            assert [v.computed for v in r.abscissae] == pytest.approx([k / r.degree for k in range(r.degree + 1)])
            assert r.knots_agree is None
        assert r.agrees


def test_a_wrong_value_would_be_marked(rows):
    r = rows[0]
    value = r.ordinates[2]._replace(computed=0.383, agrees=parse_entry("0.382~").agrees(0.383))
    bad = r._replace(ordinates=r.ordinates[:2] + (value,) + r.ordinates[3:])
    assert not bad.agrees
    assert "✗" in paper.format_table4([bad])


@pytest.mark.slow  # about 4 s of CPU
def test_printed_table4_shows_every_value_with_an_agreement_mark(output, rows):
    _, text = output
    assert "✗" not in text and "DIFFERS" not in text
    lines = text.splitlines()
    for r in rows:
        for o, a in zip(r.ordinates, r.abscissae):
            k = o.name[1:]
            matching = [line for line in lines
                        if line.split()[:2] == [k, f"{o.computed:.6f}"] and f"{a.computed:.6f}" in line]
            assert matching, (r.case, r.form, o)
            assert any(line.count("✓") == (2 if r.form == "bspline" else 1) for line in matching)
        knots = "{" + ", ".join(str(u) for u in r.knots) + "}"
        assert f"t = {knots}" in text


def test_case_b_bezier_exceeds_the_comfort_limit_and_case_e_does_not(rows):
    by = {(r.case, r.form): r for r in rows}
    b = by["b", "bezier"]
    assert b.speed == pytest.approx(120.0 / 3.6)
    assert abs(b.max_z) > 0.6 and b.exceeds
    assert abs(b.max_z) == pytest.approx(0.6164, abs=1e-4)
    # At the paper's rounded v = 33.3 m/s: "slightly exceeds", about 0.6145 m/s³.
    assert abs(b.curve.max_abs_z(33.3)[1]) == pytest.approx(0.6145, abs=1e-4)
    assert 0.0 < b.max_z_t < 1.0
    for form in ("bezier", "bspline"):
        e = by["e", form]
        assert abs(e.max_z) < 0.6 and not e.exceeds


def test_lengths_are_the_curves(rows):
    for r in rows:
        assert r.length == r.curve.length()
        assert r.delta < r.length < r.delta / math.cos(math.radians(45))


def test_speed_and_limit_are_used():
    slow = paper.table4_rows(speed_kmh=60.0, comfort_limit=0.1)
    fast = paper.table4_rows()
    for s, f in zip(slow, fast):
        assert s.max_z == pytest.approx(f.max_z / 8.0, rel=1e-9)
        assert s.comfort_limit == 0.1
    assert not slow[0].exceeds  # case b Bézier: 0.077 m/s³ at 60 km/h
    assert paper.table4_rows(speed_kmh=60.0, comfort_limit=0.07)[0].exceeds
    assert [r.exceeds for r in slow] == [abs(r.max_z) > 0.1 for r in slow]


# ------------------------------------------------------------------ Table 2
def test_table2_agrees_with_paper():
    rows = paper.table2_rows()
    table = load()["table2"]
    assert [r.case for r in rows] == ["a", "b", "c", "d", "e"]
    for r in rows:
        expected = table[r.case]
        assert (r.m, r.bezier_degree, r.bspline_degree, r.internal_knots) == (
            expected["m"], expected["bezier_degree"], expected["bspline_degree"], expected["internal_knots"])
        assert r.conditions.case == r.case
        assert r.agrees


@pytest.mark.slow  # the output fixture: easement paper with figures, about 6 s of CPU
def test_printed_table2(output):
    _, text = output
    section = text.split("Table 2.")[1].split("Table 4.")[0]
    rows = [line.split() for line in section.splitlines() if line.strip()[:1] in "abcde" and "✓" in line]
    assert [row[0] for row in rows] == list("abcde")


# --------------------------------------------------------------- the output
@pytest.mark.slow  # the output fixture
def test_output_names_source_errata_and_speed(output):
    _, text = output
    assert "Sánchez-Reyes" in text and "Chacón" in text
    assert "180°" in text and "150°" in text and "−30°" in text and "θn = 0°" in text
    assert "33.33 m/s" in text and "120 km/h" in text
    assert "EXCEEDS" in text


@pytest.mark.slow  # the output fixture
def test_files_are_written_and_nothing_else(output):
    out, text = output
    assert {p.name for p in out.iterdir()} == EXPECTED_FILES  # no temporary files left
    for name in EXPECTED_FILES:
        assert str(out / name) in text


@pytest.mark.slow  # the output fixture
def test_svg_files_are_svg(output):
    out, _ = output
    for name in sorted(EXPECTED_FILES):
        if name.endswith(".svg"):
            root = ET.parse(out / name).getroot()
            assert root.tag == "{http://www.w3.org/2000/svg}svg", name


@pytest.mark.slow  # the output fixture
def test_png_files_are_png(output):
    out, _ = output
    for name in sorted(EXPECTED_FILES):
        if name.endswith(".png"):
            data = (out / name).read_bytes()
            assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR", name
            width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
            assert 1200 <= width <= 4000 and 800 <= height <= 4000, (name, width, height)
            assert len(data) > 50_000


class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.links, self.tags = [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        self.links += [value for key, value in attrs if key in ("src", "href") and value]


@pytest.mark.slow  # the output fixture
def test_index_html_is_self_contained_and_shows_every_figure(output):
    out, _ = output
    page = (out / "index.html").read_text("utf-8")
    parser = _Links()
    parser.feed(page)
    for stem in ("fig5_case_b", "fig6_case_c", "fig7_case_e"):
        assert f"{stem}.svg" in parser.links
        assert f"{stem}.png" in parser.links
    for link in parser.links:
        assert not link.startswith(("http://", "https://", "//")), link
        assert (out / link).is_file(), link  # relative, and there
    assert "http://" not in page and "https://" not in page
    assert "script" not in parser.tags and "link" not in parser.tags
    assert "style" in parser.tags  # inline CSS
    assert "Errata" in page and "150°" in page and "−30°" in page
    assert "Sánchez-Reyes" in page
    assert page.count('<td class="bad">') == page.count('<td class="bad">exceeds</td>')  # only comfort fails


@pytest.mark.parametrize("kwargs, field", [
    ({"speed_kmh": 0.0}, "speed_kmh"),
    ({"speed_kmh": -120.0}, "speed_kmh"),
    ({"speed_kmh": float("nan")}, "speed_kmh"),
    ({"speed_kmh": float("inf")}, "speed_kmh"),
    ({"speed_kmh": "fast"}, "speed_kmh"),
    ({"comfort_limit": 0.0}, "comfort_limit"),
    ({"comfort_limit": float("nan")}, "comfort_limit"),
    ({"comfort_limit": -0.6}, "comfort_limit"),
])
def test_bad_parameters_raise_and_create_nothing(tmp_path, kwargs, field):
    stream = io.StringIO()
    with pytest.raises(EasementError, match=field):
        paper.run(tmp_path / "out", stream=stream, **kwargs)
    assert list(tmp_path.iterdir()) == []
    assert stream.getvalue() == ""


def test_without_figures_only_the_tables_are_printed(tmp_path):
    stream = io.StringIO()
    paper.run(tmp_path / "out", stream=stream, figures=False)
    text = stream.getvalue()
    assert "Table 2." in text and "Table 4." in text
    assert [p.name for p in (tmp_path / "out").iterdir()] == ["tables.txt"]


def test_out_dir_that_is_a_file(tmp_path):
    target = tmp_path / "taken"
    target.write_text("x")
    pytest.importorskip("matplotlib")
    stream = io.StringIO()
    with pytest.raises(EasementError, match="not a folder"):
        paper.run(target, stream=stream)
    assert stream.getvalue() == ""
    assert target.read_text() == "x"


def test_missing_matplotlib_fails_before_anything_is_printed(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    stream = io.StringIO()
    with pytest.raises(EasementError, match="matplotlib"):
        paper.run(tmp_path / "out", stream=stream)
    assert stream.getvalue() == "" and list(tmp_path.iterdir()) == []
    paper.run(tmp_path / "out", stream=stream, figures=False)  # the tables need no matplotlib
    assert "Table 4." in stream.getvalue()
