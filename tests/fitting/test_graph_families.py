"""The graph families in the fit: the paper's polynomials (case a; case d in its Bézier and B-spline forms) and the
two cubic parabolas.

The model lays them out as the alignment does (to 1e-9 m, entry and exit), its Jacobian is the derivative of the
offsets, and synthetic surveys of known layouts with those transitions (1 cm of noise, gross outliers) are recovered:
the kinds, the boundaries within a few metres, the radii within a fraction of a percent.  Case a's two forms are one
curve at the fit's C = 1/2 (so it has one family), case d's are two.
"""

import functools
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from easement.alignment import HorizontalAlignment, TransitionSpec
from easement.alignment.chain import ArcSegment, LineSegment, TransitionSegment
from easement.alignment.transition import design_transition
from easement.app.fit import element_mapping
from easement.cli import main
from easement.errors import EasementError
from easement.fitting import FitSettings, fit_points
from easement.fitting import model, solve
from easement.fitting.fit import FAMILY_TOLERANCE, FitError, _score, fit_chain
from easement.fitting.segment import Piece

from .survey import curve, random_route, reverse_curve, survey, transition

GRAPHS = tuple(model.GRAPH_FAMILIES)


def _delta(family, arc_length, curvature):
    """The model's length parameter Δ of a graph transition of this arc length (m)."""
    arc = lambda d: float(model._forward_graph(family, d, curvature)[1](np.array([d]))[0]) - arc_length
    return brentq(arc, 0.5 * arc_length, arc_length, xtol=1e-13)


def _reverse_chain(family):
    """The model's chain of a reverse curve (line, T, arc 450 m, T, T, arc -600 m, T, line) and its alignment."""
    r1, r2, t1, t2 = 450.0, -600.0, 110.0, 90.0
    truth = HorizontalAlignment.from_elements((1000.0, 2000.0), 70.0, [
        LineSegment(100.0), transition(family, t1, end_radius=r1), ArcSegment(r1, 150.0),
        transition(family, t1, start_radius=r1), transition(family, t2, end_radius=r2), ArcSegment(r2, 120.0),
        transition(family, t2, start_radius=r2), LineSegment(100.0)])
    pieces = [Piece("line", 0, 100, 0, 0), Piece("transition", 100, 210, 0, 1 / r1), Piece("arc", 210, 360, 1 / r1, 1 / r1),
              Piece("transition", 360, 470, 1 / r1, 0.0), Piece("transition", 470, 560, 0.0, 1 / r2),
              Piece("arc", 560, 680, 1 / r2, 1 / r2), Piece("transition", 680, 770, 1 / r2, 0), Piece("line", 770, 870, 0, 0)]
    layout, x, base, normal = solve.initial(pieces, family, np.array([1000.0, 2000.0]), math.radians(20.0))
    x[1 + 2] = x[3 + 2] = _delta(family, t1, 1 / r1)
    x[4 + 2] = x[6 + 2] = _delta(family, t2, 1 / r2)
    x[2 + layout.size + 1] = 0.3  # the level where the S passes 0: held at 0 whatever its value
    return truth, layout, x, base, normal


@pytest.mark.parametrize("family", GRAPHS)
def test_the_model_lays_out_a_graph_family_as_the_alignment_does(family):
    truth, layout, x, base, normal = _reverse_chain(family)
    graph = model.GRAPH_FAMILIES[family]
    if graph.form is not None:  # the alignment's transitions are the paper's of that case and form (design_transition)
        curves = [e.geometry.curve for e in truth.elements if e.kind == "transition"]
        degree = {("a", "bezier"): 4, ("d", "bezier"): 6, ("d", "bspline"): 4}[graph.case, graph.form]
        assert all(c.form == graph.form and c.degree == degree for c in curves)
    assert model.zero_levels(layout) == {1}
    assert np.allclose(model.arc_lengths(layout, x), [e.length for e in truth.elements], atol=1e-9)
    s = np.linspace(-5.0, float(np.sum(layout.lengths(x))) + 5.0, 900)
    points, direction, kappa, _ = model.evaluate(layout, x, base, normal, s)
    arc = model.arc_stations(layout, x, s)
    inside = (arc > 0) & (arc < truth.length)
    assert np.max(np.hypot(*(points[inside] - truth.point(arc[inside])).T)) < 1e-9
    bearing = np.radians(90.0 - truth.bearing(arc[inside]))
    assert np.max(np.abs(np.angle(np.exp(1j * (direction[inside] - bearing))))) < 1e-10
    away = np.min(np.abs(arc[inside, None] - [e.start_station for e in truth.elements]), axis=1) > 1e-6
    assert np.max(np.abs(kappa[inside][away] - truth.curvature(arc[inside][away]))) < 1e-12
    # feet and offsets of points 0.4 m off the route, from guesses 1 m along it
    q = points + 0.4 * np.column_stack([-np.sin(direction), np.cos(direction)])
    feet, offset, _, _, _ = model.project(layout, x, base, normal, q, s + 1.0, iterations=8)
    assert np.max(np.abs(feet - s)) < 1e-8 and np.max(np.abs(offset - 0.4)) < 1e-9


@pytest.mark.parametrize("family", ["polynomial-d", "polynomial-d-bspline", "cubic-parabola"])
def test_the_jacobian_of_a_graph_chain_is_the_offsets_derivative(family):
    _, layout, x, base, normal = _reverse_chain(family)
    s = np.linspace(2.0, float(np.sum(layout.lengths(x))) - 2.0, 300)
    points, direction, _, _ = model.evaluate(layout, x, base, normal, s)
    rng = np.random.default_rng(1)
    q = points + rng.normal(0.0, 0.3, len(s))[:, None] * np.column_stack([-np.sin(direction), np.cos(direction)])
    feet, _, at, heading, where = model.project(layout, x, base, normal, q, s, iterations=20)
    jacobian = model.jacobian(layout, x, base, normal, feet, at, heading, where)
    for j in range(layout.parameter_count):
        h = 1e-5 if j < 2 + layout.size else 1e-8
        plus, minus = x.copy(), x.copy()
        plus[j] += h
        minus[j] -= h
        numeric = (model.project(layout, plus, base, normal, q, feet, iterations=20)[1]
                   - model.project(layout, minus, base, normal, q, feet, iterations=20)[1]) / (2 * h)
        assert np.max(np.abs(jacobian[:, j] - numeric)) <= 1e-5 * max(1.0, np.max(np.abs(numeric))), j
    assert not np.any(jacobian[:, 2 + layout.size + 1])  # the level held at 0 moves nothing


def test_a_graph_transition_between_two_curvatures_is_reported():
    pieces = [Piece("arc", 0, 100, 1 / 400, 1 / 400), Piece("transition", 100, 200, 1 / 400, 1 / 900),
              Piece("arc", 200, 300, 1 / 900, 1 / 900)]
    layout, x, _, _ = solve.initial(pieces, "cubic-parabola", np.zeros(2), 0.0)
    assert "element 1 is a transition from R = 400 m to R = 900 m" in model.graph_fault(layout, x)
    assert model.graph_fault(solve.initial(pieces, "clothoid", np.zeros(2), 0.0)[0], x) is None


def _kinds(fit):
    return [type(s).__name__ for s in fit.segments]


def _inliers_rms(fit):
    return float(np.sqrt(np.mean(fit.offset[~fit.outliers()] ** 2)))


@functools.cache
def _random_fit(family, seed):
    """A random two-curve layout of ``family`` surveyed every metre at 1 cm with two outliers, fitted once."""
    rng = np.random.default_rng(seed)
    truth = random_route(rng, family, curves=2)
    points, stations = survey(truth, rng, spacing=1.0, noise=0.01, outliers=2)
    return truth, stations, fit_points(points, FitSettings(family=family))


@pytest.mark.slow
@pytest.mark.parametrize("family,seed", [("polynomial", 1), ("polynomial-d", 2), ("polynomial-d-bspline", 6),
                                         ("cubic-parabola", 3), ("cubic-parabola-tangent", 4)])
def test_a_random_layout_of_each_graph_family_is_recovered(family, seed):
    truth, stations, fit = _random_fit(family, seed)
    assert fit.family == family
    assert _kinds(fit) == [type(s).__name__ for s in truth.segments]
    true_boundaries = np.array([e.start_station for e in truth.elements[1:]])
    assert np.max(np.abs(np.cumsum([s.length for s in fit.segments])[:-1] + stations[0] - true_boundaries)) < 3.0
    radii = np.array([s.radius for s in fit.segments if isinstance(s, ArcSegment)])
    assert np.max(np.abs(radii / [e.geometry.radius for e in truth.elements if e.kind == "arc"] - 1)) < 5e-3
    assert int(fit.outliers().sum()) >= 2
    assert _inliers_rms(fit) == pytest.approx(0.01, rel=0.15)
    # the result is the alignment it describes: its stations and offsets are the alignment's own
    station, offset = fit.alignment().station_offset(fit.points[::40])
    assert np.max(np.abs(offset - fit.offset[::40])) < 1e-6 and np.max(np.abs(station - fit.station[::40])) < 1e-6
    graph = model.GRAPH_FAMILIES[family]
    spec = [e for e in element_mapping(fit)["element"] if e["type"] == "transition"]
    assert all(e["family"] == graph.family and e.get("case") == graph.case for e in spec)
    assert all(e.get("form", "bezier") == (graph.form or "bezier") for e in spec)


@pytest.mark.slow
def test_a_reverse_curve_of_cubic_parabolas_meets_at_zero_curvature():
    rng = np.random.default_rng(5)
    truth = reverse_curve("cubic-parabola")
    points, stations = survey(truth, rng, spacing=1.0, noise=0.01)
    fit = fit_points(points, FitSettings(family="cubic-parabola"))
    assert _kinds(fit) == [type(s).__name__ for s in truth.segments]
    assert math.isinf(fit.segments[3].end_radius) and math.isinf(fit.segments[4].start_radius)
    true_boundaries = np.array([e.start_station for e in truth.elements[1:]])
    assert np.max(np.abs(np.cumsum([s.length for s in fit.segments])[:-1] + stations[0] - true_boundaries)) < 1.0


@pytest.mark.slow
def test_best_finds_the_cubic_parabola():
    rng = np.random.default_rng(9)
    points, _ = survey(curve("cubic-parabola", radius=300.0, transition=120.0, arc=150.0, tangent=200.0), rng,
                       spacing=1.0, noise=0.005)
    fit = fit_points(points, FitSettings(family="best"))
    assert fit.family == "cubic-parabola"  # its tangent twin fits as well: the earlier family wins the near tie
    assert _kinds(fit) == ["LineSegment", "TransitionSegment", "ArcSegment", "TransitionSegment", "LineSegment"]


@pytest.mark.slow
def test_a_compound_curve_is_refused_for_a_graph_family():
    rng = np.random.default_rng(4)
    truth = HorizontalAlignment.from_elements((431000.0, 5402000.0), 40.0, [
        LineSegment(200.0), transition("clothoid", 80.0, end_radius=400.0), ArcSegment(400.0, 150.0),
        transition("clothoid", 100.0, start_radius=400.0, end_radius=1200.0), ArcSegment(1200.0, 150.0),
        transition("clothoid", 80.0, start_radius=1200.0), LineSegment(200.0)])
    points, _ = survey(truth, rng, spacing=1.0, noise=0.005)
    with pytest.raises(FitError, match="runs between a straight and an arc") as error:
        fit_points(points, FitSettings(family="polynomial"))
    assert error.value.field == "family" and error.value.value == "polynomial"


def _paper(case, form, shape, delta, radius):
    spec = TransitionSpec(length=delta, case=case, length_kind="delta", shape=shape, form=form)
    return design_transition(spec, radius)


@pytest.mark.parametrize("delta,radius", [(100.0, 400.0), (250.0, 150.0), (30.0, 5000.0)])
def test_case_a_is_one_curve_in_both_forms_at_the_fits_shape_and_case_d_is_two(delta, radius):
    x = np.linspace(0.0, delta, 101)
    scale = delta * delta / radius  # y scales with it
    cubic = (x**3 / delta - 3.0 * delta * x) / (6.0 * radius)  # case a at C = 1/2 (the model's text)
    bezier, bspline = (_paper("a", form, 0.5, delta, radius) for form in ("bezier", "bspline"))
    assert (bezier.degree, bspline.degree) == (4, 3) and np.allclose(bspline.knots[4:-4], [0.5])
    for curve in (bezier, bspline):
        assert np.max(np.abs(curve.derivative(x, 0) - cubic)) <= 1e-15 * scale
        assert np.max(np.abs(curve.derivative(x, 2) * radius - x / delta)) <= 1e-14  # y'' = x/(RΔ)
    # at another C the two forms of case a differ (by Δ²/(960 R) at C = 0.4), so the equality is C = 1/2's
    other = [_paper("a", form, 0.4, delta, radius).derivative(x, 0) for form in ("bezier", "bspline")]
    assert np.max(np.abs(other[0] - other[1])) == pytest.approx(scale / 960.0, rel=1e-9)
    # case d's Bezier sextic and quartic B-spline (knots Δ/3, 2Δ/3) are two curves at C = 1/2: Δ²/(540 R) apart
    sextic, quartic = (_paper("d", form, 0.5, delta, radius) for form in ("bezier", "bspline"))
    assert (sextic.degree, quartic.degree) == (6, 4) and np.allclose(quartic.knots[5:-5], [1 / 3, 2 / 3])
    assert np.max(np.abs(sextic.derivative(x, 0) - quartic.derivative(x, 0))) == pytest.approx(scale / 540.0,
                                                                                                 rel=1e-9)


def test_the_bspline_family_is_the_papers_case_d_bspline():
    graph = model.GRAPH_FAMILIES["polynomial-d-bspline"]
    assert (graph.family, graph.case, graph.form) == ("polynomial", "d", "bspline")
    assert graph.options == {"case": "d", "form": "bspline"} and model.GRAPH_FAMILIES["cubic-parabola"].options == {}
    families = model.FIT_FAMILIES
    assert families.index("polynomial-d") + 1 == families.index("polynomial-d-bspline")  # a near tie: the Bezier
    derivative, arc = model._forward_graph("polynomial-d-bspline", 120.0, -1 / 500)
    curve = design_transition(TransitionSpec(length=120.0, case="d", length_kind="delta", form="bspline"), 500.0, -1)
    x = np.linspace(0.0, 120.0, 61)
    for order in range(4):
        assert np.array_equal(derivative(x, order), curve.derivative(x, order))
    assert float(arc(np.array([120.0]))[0]) == curve.length()
    segment = transition("polynomial-d-bspline", 80.0, end_radius=-500.0)
    assert (segment.family, segment.case, segment.form) == ("polynomial", "d", "bspline")


_BSPLINE_CURVE = dict(radius=300.0, transition=200.0, arc=150.0)  # Δ²/R = 133 m: where the two forms differ most


@pytest.mark.slow
def test_a_case_d_bspline_layout_is_recovered_in_its_form():
    rng = np.random.default_rng(1)
    truth = curve("polynomial-d-bspline", **_BSPLINE_CURVE)
    points, stations = survey(truth, rng, spacing=1.0, noise=0.01, outliers=2)
    fit = fit_points(points, FitSettings(family="polynomial-d-bspline"))
    assert fit.family == "polynomial-d-bspline"
    assert _kinds(fit) == [type(s).__name__ for s in truth.segments]
    true_boundaries = np.array([e.start_station for e in truth.elements[1:]])
    assert np.max(np.abs(np.cumsum([s.length for s in fit.segments])[:-1] + stations[0] - true_boundaries)) < 1.0
    assert abs(fit.segments[2].radius / 300.0 - 1) < 1e-3
    transitions = [s for s in fit.segments if isinstance(s, TransitionSegment)]
    assert [(s.family, s.case, s.form) for s in transitions] == [("polynomial", "d", "bspline")] * 2
    assert int(fit.outliers().sum()) >= 2 and _inliers_rms(fit) == pytest.approx(0.01, rel=0.15)
    spec = [e for e in element_mapping(fit)["element"] if e["type"] == "transition"]
    assert [(e["case"], e["form"]) for e in spec] == [("d", "bspline")] * 2


@pytest.mark.slow
def test_a_case_d_bspline_survey_costs_more_fitted_as_the_bezier():
    """At 1 cm the Bezier sextic's priced cost is higher, but by less than "best"'s FAMILY_TOLERANCE (docs/fitting.md:
    0.5-1 % on this curve, none on an ordinary one): at 1 mm it is more than that, and "best" tells them apart."""
    truth = curve("polynomial-d-bspline", **_BSPLINE_CURVE)
    for noise, margin in ((0.01, 0.0), (0.001, FAMILY_TOLERANCE)):
        points, _ = survey(truth, np.random.default_rng(1), spacing=1.0, noise=noise)
        scores = {}
        for family in ("polynomial-d-bspline", "polynomial-d"):
            settings = FitSettings(family=family)
            scores[family] = _score(fit_chain(points, settings), len(points), settings)
        assert scores["polynomial-d"] > (1.0 + margin) * scores["polynomial-d-bspline"], noise


@pytest.mark.slow
def test_the_spec_of_a_bspline_fit_lays_out_the_fitted_geometry(tmp_path, capsys):
    from easement.app.alignment_spec import load_alignment_spec
    from easement.fitting import read_points

    points, _ = survey(curve("polynomial-d-bspline", **_BSPLINE_CURVE), np.random.default_rng(3), spacing=2.0,
                       noise=0.01)
    csv, toml, dxf = tmp_path / "pts.csv", tmp_path / "fit.toml", tmp_path / "fit.dxf"
    csv.write_text("E,N\n" + "".join(f"{e:.4f},{n:.4f}\n" for e, n in points))
    assert main(["fit", str(csv), "--family", "polynomial-d-bspline", "--spec", str(toml), "--export", str(dxf),
                 "--json"]) == 0
    capsys.readouterr()
    assert toml.read_text().count('form = "bspline"') == 2
    ezdxf = pytest.importorskip("ezdxf")  # the drawing's transitions are the quartic B-splines (a sextic: degree 6)
    splines = ezdxf.readfile(dxf).modelspace().query("SPLINE")
    assert [(e.dxf.layer, e.dxf.degree) for e in splines] == [("ALIGNMENT_TRANSITION", 4)] * 2
    fitted = fit_points(read_points(csv), FitSettings(family="polynomial-d-bspline")).alignment()
    laid = load_alignment_spec(toml).route().horizontal
    assert [e.kind for e in laid.elements] == [e.kind for e in fitted.elements]
    assert [e.geometry.curve.form for e in laid.elements if e.kind == "transition"] == ["bspline"] * 2
    s = np.linspace(0.0, fitted.length, 400)
    assert laid.length == pytest.approx(fitted.length, abs=1e-9)
    assert np.max(np.hypot(*(laid.point(s) - fitted.point(s)).T)) < 1e-9
    assert main(["alignment", str(toml)]) == 0  # and easement alignment lays it out


@pytest.mark.slow
@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.floats(150.0, 5000.0), st.floats(30.0, 300.0), st.sampled_from([1, -1]), st.floats(1.0, 25.0),
       st.floats(0.0, 0.05), st.integers(0, 3), st.integers(2, 2000), st.integers(0, 2**32 - 1))
def test_fuzz_a_bspline_fit(radius, length, turn, spacing, noise, outliers, keep, seed):
    """Surveys of a case-d B-spline curve, sparse or cut short, noisy or with outliers: a fit in the family's form,
    or an EasementError that names its field, never a traceback."""
    rng = np.random.default_rng(seed)
    truth = curve("polynomial-d-bspline", radius=radius, transition=length, arc=120.0, tangent=150.0, turn=turn)
    points, _ = survey(truth, rng, spacing=spacing, noise=noise)
    points = points[:keep]
    if outliers and len(points) > 20:
        points[rng.integers(0, len(points), outliers)] += rng.normal(0.0, 3.0, (outliers, 2))
    try:
        fit = fit_points(points, FitSettings(family="polynomial-d-bspline"))
    except EasementError as error:
        assert error.field is not None, error
        return
    assert fit.family == "polynomial-d-bspline" and np.all(np.isfinite(fit.offset))
    assert all(s.form == "bspline" and s.case == "d" for s in fit.segments if isinstance(s, TransitionSegment))


def test_a_graph_transition_that_cannot_be_designed_names_the_family():
    """The fuzz's case: a least-squares trial at Δ = 101,780 m, R = 487 m (a slope of 104 at the straight)."""
    with pytest.raises(EasementError, match="family = 'polynomial-d-bspline': its transition of Δ = 101780 m") as error:
        model._forward_graph("polynomial-d-bspline", 101780.0, -1 / 487.01867166479536)
    assert error.value.field == "family" and error.value.value == "polynomial-d-bspline"
