"""`easement compare ALIGNMENT --plot FILE`: one figure, a row of three panels (offset, curvature, z) per transition.

The figure draws :func:`easement.app.compare.comparison_samples`, which the page's chart draws too; the
samples are checked here against :mod:`easement.twin` evaluated directly.
"""

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from easement.app.alignment_spec import load_alignment_spec
from easement.app.compare import comparison_samples, parse_compare_spec
from easement.cli import main
from easement.twin import compare_alignment, signed_offsets

ROOT = Path(__file__).resolve().parents[2]
ELEMENTS = ROOT / "examples" / "elements_clothoid.toml"


def test_comparison_samples_are_the_twin_module_s_values():
    comparison = parse_compare_spec({"family": "bloss", "length": 120, "end_radius": -450}).compare()
    samples = comparison_samples(comparison, 7, start_station=1000.0)
    s = np.linspace(0.0, 120.0, 7)
    assert samples["station"] == pytest.approx(1000.0 + s, abs=1e-12)
    assert samples["offset"] == pytest.approx(signed_offsets(comparison.spiral, comparison.twin, s), abs=1e-12)
    assert samples["curvature"] == pytest.approx(comparison.spiral.curvature(s), abs=1e-15)
    assert samples["twin_curvature"] == pytest.approx(comparison.twin.curvature(s), abs=1e-15)
    assert samples["twin_z"] == pytest.approx(comparison.twin.z(s, comparison.speed), abs=1e-12)
    assert samples["z"] == pytest.approx(comparison.spiral.z(s, comparison.speed), abs=1e-12)
    # the offset's largest magnitude is within the certified largest lateral distance, and near it
    assert max(map(abs, samples["offset"])) <= comparison.distance_bound + 1e-12
    # a right-hand Bloss curve's G2 twin lies inside it at the end: to the right, further from the tangent
    assert samples["offset"][0] == pytest.approx(0.0, abs=1e-9) and samples["offset"][-1] < 0.0


@pytest.mark.slow  # about 1 s of CPU or more (four comparisons and a figure)
def test_alignment_plot_has_a_row_per_transition(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    target = tmp_path / "twins.svg"
    assert main(["compare", str(ELEMENTS), "--plot", str(target)]) == 0
    out, err = capsys.readouterr()
    assert err == "" and "Alignment:" in out
    spec = load_alignment_spec(ELEMENTS)
    comparisons = compare_alignment(spec.route().horizontal, spec.criteria.speed)
    text = target.read_text(encoding="utf-8")
    ET.fromstring(text)  # well-formed SVG
    for c in comparisons:  # each row is titled with its element, family and stations
        assert f"element {c.index}: {c.comparison.spiral.family}" in text
        assert f"{c.start_station:.1f} to {c.end_station:.1f} m" in text
        assert f"largest lateral distance {c.comparison.distance * 1000:.2f} mm" in text
    assert len(comparisons) == 4
    # three panels (axes) per transition
    assert text.count('id="axes_') == 3 * len(comparisons)


@pytest.mark.slow  # about 1 s of CPU (matplotlib's first figure)
def test_alignment_plot_without_family_transitions_says_so(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    target = tmp_path / "none.svg"
    assert main(["compare", str(ROOT / "examples" / "tutorial.toml"), "--plot", str(target)]) == 0
    assert "no transition of a family" in capsys.readouterr().out
    assert "nothing to compare" in target.read_text(encoding="utf-8")


def test_alignment_plot_target_checked_before_any_work(tmp_path, capsys):
    target = tmp_path / "twins.png"
    replaced = tmp_path / "twins.toml"
    code = main(["compare", str(ELEMENTS), "--replace", str(replaced), "--plot", str(tmp_path / "x.gif"),
                 "--plot", str(target)])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and err.count("\n") == 1 and "gif" in err
    assert not target.exists() and not replaced.exists()
