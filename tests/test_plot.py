"""Figures: what is drawn is the curve's own data, and files are written atomically.

The artists are found by the ``gid`` that :mod:`easement.plot` documents; the
reference values come from the :class:`~easement.curves.TransitionCurve`
methods, not from the plotting code.
"""

from __future__ import annotations

import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from easement import plot  # noqa: E402
from easement.construct import design  # noqa: E402
from easement.errors import EasementError  # noqa: E402
from easement.reference import example_conditions  # noqa: E402

SPEED = 120.0 / 3.6
LIMIT = 0.6


@pytest.fixture(scope="module")
def curves():
    conditions = example_conditions("c")  # cubic B-spline with two knots: z jumps twice
    return [design(conditions, "bezier"), design(conditions, "bspline")]


@pytest.fixture(scope="module")
def figure(curves):
    return plot.transition_figure(curves, speed=SPEED, comfort_limit=LIMIT, title="Case c")


def _by_gid(ax, gid):
    return [a for a in ax.get_children() if a.get_gid() == gid]


def test_one_panel_per_curve_plus_the_z_panel(curves, figure):
    assert len(figure.axes) == len(curves) + 1
    single = plot.transition_figure(curves[:1], speed=SPEED, comfort_limit=LIMIT)
    assert len(single.axes) == 2


def test_control_polygon_is_exactly_the_control_points(curves, figure):
    for ax, curve in zip(figure.axes, curves):
        (polygon,) = _by_gid(ax, "control-polygon")
        drawn = np.column_stack([polygon.get_xdata(), polygon.get_ydata()])
        assert np.array_equal(drawn, curve.control_points)


def test_control_points_are_labelled_b_for_bezier_and_d_for_bspline(curves, figure):
    for ax, curve, letter in zip(figure.axes, curves, "bd"):
        texts = {t.get_text() for t in ax.texts}
        assert {f"${letter}_{{{k}}}$" for k in range(len(curve.ordinates))} <= texts


def test_curve_line_is_on_the_curve(curves, figure):
    for ax, curve in zip(figure.axes, curves):
        (line,) = _by_gid(ax, "curve")
        x, y = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
        assert x[0] == 0.0 and x[-1] == curve.delta
        assert np.array_equal(y, curve.y(x))
        assert set(curve.breakpoints) <= set(x)  # the knots are sampled, so comb cusps show


def test_inflections_extrema_and_knots_are_marked(curves, figure):
    for ax, curve in zip(figure.axes, curves):
        (inflection,) = _by_gid(ax, "inflection")
        assert np.array_equal(inflection.get_xdata(), curve.inflections())
        (extremum,) = _by_gid(ax, "curvature-extremum")
        assert np.array_equal(extremum.get_xdata(), [e.x for e in curve.curvature_extrema()])
        assert {"I", "E"} <= {t.get_text() for t in ax.texts}
        knots = _by_gid(ax, "knots")
        if curve.form == "bezier":
            assert knots == []
        else:
            assert np.array_equal(knots[0].get_xdata(), curve.breakpoints[1:-1])
            assert np.array_equal(knots[0].get_ydata(), curve.y(curve.breakpoints[1:-1]))


def test_no_inflection_marker_where_there_is_none():
    curves = [design(example_conditions("e"), form) for form in ("bezier", "bspline")]
    fig = plot.transition_figure(curves, speed=SPEED, comfort_limit=LIMIT)
    for ax in fig.axes[:2]:
        assert _by_gid(ax, "inflection") == []
        assert len(_by_gid(ax, "curvature-extremum")) == 1
        assert "I" not in {t.get_text() for t in ax.texts}


def test_comb_has_one_scale_for_all_panels(curves, figure):
    scales = []
    for ax, curve in zip(figure.axes, curves):
        (teeth,) = _by_gid(ax, "comb-teeth")
        segments = np.array(teeth.get_segments())
        base, tip = segments[:, 0], segments[:, 1]
        np.testing.assert_array_equal(base[:, 1], curve.y(base[:, 0]))
        k = np.abs(curve.curvature(base[:, 0]))
        keep = k > 1e-2 * k.max()
        scales.append(np.hypot(*(tip - base).T)[keep] / k[keep])
        (envelope,) = _by_gid(ax, "comb-envelope")
        assert len(envelope.get_xdata()) > 100
    every = np.concatenate(scales)
    np.testing.assert_allclose(every, every[0], rtol=1e-9)
    # The default: the longest tooth of all panels is a fifth of Δ.
    longest = max(abs(c.max_abs_curvature()[1]) for c in curves) * every[0]
    assert longest == pytest.approx(0.2 * curves[0].delta, rel=1e-6)


def test_given_comb_scale_is_used(curves):
    fig = plot.transition_figure(curves, speed=SPEED, comfort_limit=LIMIT, comb_scale=1.0e4)
    (teeth,) = _by_gid(fig.axes[0], "comb-teeth")
    segments = np.array(teeth.get_segments())
    length = np.hypot(*(segments[:, 1] - segments[:, 0]).T)
    np.testing.assert_allclose(length, 1.0e4 * np.abs(curves[0].curvature(segments[:, 0, 0])), rtol=1e-9, atol=1e-9)


def test_z_lines_are_curve_z_one_line_per_span(curves, figure):
    ax = figure.axes[-1]
    for i, curve in enumerate(curves):
        spans = sorted((a for a in ax.get_lines() if (a.get_gid() or "").startswith(f"z-{i}-")),
                       key=lambda a: int(a.get_gid().rsplit("-", 1)[1]))
        assert len(spans) == curve.breakpoints.size - 1
        ends = curve.breakpoints / curve.delta
        for s, line in enumerate(spans):
            t, z = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
            x = t * curve.delta
            np.testing.assert_allclose(z, curve.z(x, SPEED), rtol=1e-9, atol=1e-12)
            # Each line stays inside its own span: no vertical join across a knot.
            assert t[0] == ends[s]
            assert ends[s] < t[-1] <= ends[s + 1]
            if s < len(spans) - 1:
                assert t[-1] < ends[s + 1]
    # The cubic spline's z really jumps at its knots (the paper's point), the quintic's does not.
    bspline = curves[1]
    for u in bspline.breakpoints[1:-1]:
        left = bspline.z(u - 1e-9 * bspline.delta, SPEED)
        assert abs(bspline.z(u, SPEED) - left) > 0.05


def test_z_panel_shows_limits_units_and_legend(curves, figure):
    ax = figure.axes[-1]
    limits = sorted(line.get_ydata()[0] for line in _by_gid(ax, "comfort-limit"))
    assert limits == [-LIMIT, LIMIT]
    assert "m/s³" in ax.get_ylabel()
    assert "33.33 m/s" in ax.get_title() and "120 km/h" in ax.get_title()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any(label.startswith("Bézier n = 5") for label in labels)
    assert any(label.startswith("B-spline n = 3, 2 knots") for label in labels)
    for top in figure.axes[:-1]:
        assert top.get_xlabel() == "x (m)" and top.get_ylabel() == "y (m)"
        assert top.get_aspect() == 1.0


def test_curve_label():
    conditions = example_conditions("b")
    assert plot.curve_label(design(conditions, "bezier")) == "Bézier n = 4"
    assert plot.curve_label(design(conditions, "bspline")) == "B-spline n = 3, 1 knot"


@pytest.mark.parametrize("kwargs, field", [
    ({"speed": 0.0, "comfort_limit": LIMIT}, "speed"),
    ({"speed": float("nan"), "comfort_limit": LIMIT}, "speed"),
    ({"speed": "fast", "comfort_limit": LIMIT}, "speed"),
    ({"speed": SPEED, "comfort_limit": -1.0}, "comfort_limit"),
    ({"speed": SPEED, "comfort_limit": float("inf")}, "comfort_limit"),
    ({"speed": SPEED, "comfort_limit": LIMIT, "comb_scale": -1.0}, "comb_scale"),
])
def test_bad_parameters(curves, kwargs, field):
    with pytest.raises(EasementError, match=field):
        plot.transition_figure(curves, **kwargs)


def test_bad_curves():
    with pytest.raises(EasementError, match="empty"):
        plot.transition_figure([], speed=SPEED, comfort_limit=LIMIT)
    with pytest.raises(EasementError, match="TransitionCurve"):
        plot.transition_figure([[0, 1]], speed=SPEED, comfort_limit=LIMIT)


@pytest.mark.parametrize("name", ["figure.jpg", "figure", "figure.SVGZ"])
def test_save_rejects_unknown_suffix_and_writes_nothing(figure, tmp_path, name):
    with pytest.raises(EasementError, match=r"\.svg, \.png, \.pdf"):
        plot.save(figure, tmp_path / name)
    assert list(tmp_path.iterdir()) == []


def test_save_to_missing_folder(figure, tmp_path):
    with pytest.raises(EasementError, match="does not exist"):
        plot.save(figure, tmp_path / "missing" / "figure.svg")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow  # three matplotlib backends: about 3.6 s of CPU
def test_save_svg_png_pdf(figure, tmp_path):
    for name in ("f.svg", "f.png", "f.pdf", "upper.PNG"):
        assert plot.save(figure, tmp_path / name) == tmp_path / name
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.pdf", "f.png", "f.svg", "upper.PNG"]
    root = ET.parse(tmp_path / "f.svg").getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    assert "control-polygon" in (tmp_path / "f.svg").read_text("utf-8")  # gids survive into the SVG
    png = (tmp_path / "f.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
    assert abs(width - figure.get_figwidth() * plot.PNG_DPI) <= 1
    assert abs(height - figure.get_figheight() * plot.PNG_DPI) <= 1
    assert (tmp_path / "f.pdf").read_bytes()[:5] == b"%PDF-"


@pytest.mark.slow  # about 1.2 s of CPU
def test_save_replaces_an_existing_file(figure, tmp_path):
    target = tmp_path / "f.svg"
    target.write_text("old")
    plot.save(figure, target)
    assert ET.parse(target).getroot().tag.endswith("svg")
    assert [p.name for p in tmp_path.iterdir()] == ["f.svg"]


def test_missing_matplotlib_is_an_easement_error(curves, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(EasementError, match=r"pip install 'easement\[plot\]'"):
        plot.transition_figure(curves, speed=SPEED, comfort_limit=LIMIT)


def test_importing_plot_does_not_import_matplotlib():
    code = "import sys, easement.plot; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
