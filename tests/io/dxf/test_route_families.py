"""DXF plans of routes with family transitions: each a SPLINE within the tolerance, its deviation certified.

Read back with ezdxf; the distance between each SPLINE (its knots, control
points and degree as read) and the element's spiral is measured by brute force
(tests/test_approximation_spirals.py: 100,000 samples of each, refined to
their nearest points), and must stay within the certified deviation the SPLINE
carries in its XDATA, which is within the tolerance.
"""

from __future__ import annotations

import math

import ezdxf
import numpy as np
import pytest

from easement.alignment import HorizontalAlignment
from easement.alignment.chain import ArcSegment, LineSegment, TransitionSegment
from easement.alignment.elements import FamilyTransition
from easement.alignment.route import Route
from easement.approximation import CurveApproximation
from easement.io.alignment_dxf import write_alignment_dxf
from easement.io.dxf.drawing import XDATA_APPID
from easement.io.dxf.route import FAMILY_PROPERTIES

from ...test_approximation_spirals import MAP_ROUNDING, brute_force_distance

inf = math.inf


def route() -> Route:
    """Bloss line-to-arc, clothoid reverse arc-to-arc, Viennese bend with cant arc-to-line, cubic parabola."""
    segments = [LineSegment(50.0), TransitionSegment("bloss", 80.0, inf, 300.0), ArcSegment(300.0, 40.0),
                TransitionSegment("clothoid", 70.0, 300.0, -450.0), ArcSegment(-450.0, 30.0),
                TransitionSegment("viennese-bend", 90.0, -450.0, inf, start_cant=-0.1, end_cant=0.0,
                                  centre_of_gravity_height=1.8),
                LineSegment(40.0), TransitionSegment("cubic-parabola", 60.0, inf, 400.0), ArcSegment(400.0, 30.0)]
    return Route(HorizontalAlignment.from_elements((431000.0, 4581000.0), 70.0, segments, 1000.0), None, "families")


def splines(doc):
    return [e for e in doc.modelspace() if e.dxftype() == "SPLINE"]


@pytest.mark.parametrize("max_degree, tolerance", [(None, None), (None, 1e-3), (3, 1e-5), (5, 1e-4)])
@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_family_transitions_as_certified_splines(tmp_path, max_degree, tolerance):
    r = route()
    path = tmp_path / "families.dxf"
    write_alignment_dxf(path, r, max_degree=max_degree, spline_tolerance=tolerance)
    doc = ezdxf.readfile(path)
    assert not doc.audit().has_errors
    elements = [row.geometry for row in r.horizontal.elements if isinstance(row.geometry, FamilyTransition)]
    found = splines(doc)
    assert len(found) == len(elements) == 4
    allowed = 1e-4 if tolerance is None else tolerance
    worst = 0.0
    for entity, element in zip(found, elements):
        tag, family, tol, deviation, count = [value for _, value in entity.get_xdata(XDATA_APPID)]
        assert tag == "family" and family == element.family and tol == allowed
        assert 0.0 <= deviation <= allowed and count == len(entity.control_points)
        degree = entity.dxf.degree
        exact = family.startswith("cubic") and (max_degree or 3) >= 3
        assert degree == (3 if exact or max_degree is None else max_degree)
        knots = np.array(entity.knots)
        points = np.array(entity.control_points)[:, :2]
        read = CurveApproximation(degree, knots, points, "abscissa" if family.startswith("cubic") else "arc length",
                                  tol, deviation, 0.0, 0.0, exact, family, 1)
        measured = brute_force_distance(element.spiral, read)
        assert measured <= deviation + MAP_ROUNDING
        # G1 with the neighbours: the SPLINE starts and ends on the element, along its tangent
        np.testing.assert_allclose(points[0], element.start_point, rtol=0, atol=MAP_ROUNDING)
        np.testing.assert_allclose(points[-1], element.end_point, rtol=0, atol=MAP_ROUNDING)
        lead = (points[1] - points[0]) / np.linalg.norm(points[1] - points[0])
        assert lead @ np.array([math.cos(element.spiral.start_direction), math.sin(element.spiral.start_direction)]) == \
            pytest.approx(1.0, abs=1e-12)
        worst = max(worst, deviation)
    header = doc.header.custom_vars
    assert float(header.get(FAMILY_PROPERTIES[0])) == allowed
    assert float(header.get(FAMILY_PROPERTIES[1])) == worst
    assert header.get(FAMILY_PROPERTIES[2]).startswith("4 family transitions as B-splines (1 exact)")


def test_the_polyline_follows_the_family_transitions(tmp_path):
    from easement.io.dxf.route import alignment_polyline

    r = route()
    vertices = alignment_polyline(r.horizontal, 0.01)
    for row in r.horizontal.elements:
        g = row.geometry
        if not isinstance(g, FamilyTransition):
            continue
        points = g.spiral.position(np.linspace(0.0, g.length, 5001))
        # distance of each point of the spiral to the polyline's nearest segment
        a, b = vertices[:-1], vertices[1:]
        d = b - a
        t = np.clip(((points[:, None, :] - a) * d).sum(-1) / (d * d).sum(-1), 0.0, 1.0)
        gap = np.linalg.norm(points[:, None, :] - (a + t[..., None] * d), axis=-1).min(axis=1)
        assert gap.max() <= 0.01


@pytest.mark.slow  # about 1 s of CPU or more (the inner loop leaves it out)
def test_the_command_reports_each_drawing_and_its_spline_tolerance(tmp_path, capsys):
    # --dxf-spline-tolerance governs the family transitions' B-splines without --dxf-max-degree (issue 12); one
    # stderr line per drawing: how many SPLINEs approximate the design, the certified max deviation
    from easement.cli import main
    from easement.io.dxf import spline_report

    example = __import__("pathlib").Path(__file__).parents[3] / "examples" / "elements_clothoid.toml"
    counts = {}
    for tolerance in ("0.001", "0.00001"):
        target = tmp_path / f"c{tolerance}.dxf"
        assert main(["alignment", str(example), "--export", str(target), "--dxf-spline-tolerance", tolerance]) == 0
        err = capsys.readouterr().err
        assert err == f"{target}: {spline_report(target)}\n"
        found = [e for e in splines(ezdxf.readfile(target)) if e.has_xdata(XDATA_APPID)]
        assert found and all(e.get_xdata(XDATA_APPID)[2].value == float(tolerance) for e in found)
        worst = max(e.get_xdata(XDATA_APPID)[3].value for e in found)
        assert worst <= float(tolerance)
        assert (f"{len(found)} of {len(splines(ezdxf.readfile(target)))} SPLINEs are approximations ({len(found)} "
                "family transitions (certified B-splines)), certified max deviation") in err
        assert f"(tolerance {float(tolerance):g} m)" in err
        counts[tolerance] = sum(len(e.control_points) for e in found)
    assert counts["0.001"] < counts["0.00001"]  # a looser tolerance, fewer control points


def test_spline_report_of_a_drawing_without_approximations(tmp_path):
    from easement.io.dxf import spline_report

    segments = [LineSegment(50.0), TransitionSegment("cubic-parabola", 60.0, inf, 400.0), ArcSegment(400.0, 30.0)]
    path = tmp_path / "exact.dxf"
    write_alignment_dxf(path, Route(HorizontalAlignment.from_elements((0.0, 0.0), 70.0, segments), None, "exact"),
                        spline_tolerance=1e-3)
    assert spline_report(path) is None  # the cubic parabola is its polynomial, exactly
