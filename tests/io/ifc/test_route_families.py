"""IFC 4.3 export of transitions of every family: semantic layer, geometry, express rules, IfcOpenShell's evaluator.

Each family is written with its own ``PredefinedType`` and the IFC parent curve
IFC 4.3 gives it (:data:`easement.io.ifc.route.FAMILY_PARENTS`).  The files are
checked against the alignment easement built: the design parameters entity by
entity, the express rules (``ifcopenshell.validate``), IfcOpenShell's own
evaluation of the geometry layer at many points of every element, and the round
trip IFC -> easement (:mod:`easement.io.ifc.read`) -> IFC.  The spirals' terms
are also checked against IFC 4.3's curvature formulas without IfcOpenShell.
"""

from __future__ import annotations

import math
from pathlib import Path

import ifcopenshell
import numpy as np
import pytest

from easement.alignment import HorizontalAlignment
from easement.alignment.chain import ArcSegment, LineSegment, TransitionSegment
from easement.alignment.elements import FamilyTransition
from easement.alignment.route import Route
from easement.app.alignment_spec import load_alignment_spec, parse_alignment_spec
from easement.errors import EasementError
from easement.families import FAMILIES, Spiral
from easement.io.ifc import write_alignment_ifc
from easement.io.ifc.read import _evaluator, read_alignment
from easement.io.ifc.route import FAMILY_PARENTS, cant_layout, family_segments

from .test_curve import validation_errors

EXAMPLE = Path(__file__).parents[3] / "examples" / "elements_clothoid.toml"
LAWS = ("clothoid", "bloss", "helmert", "cosine", "sine", "viennese-bend")
TOLERANCE = 1e-6  # m: IfcOpenShell's evaluation against easement's, along the whole route
POINTS = 41  # per element, ends included
inf = math.inf
DESIGN = {"speed_kmh": 100, "e_max": 0.07, "f_max": 0.12}


def block(family: str, turn: int) -> list:
    """Line, line-to-arc, arc, reverse arc-to-arc, arc, compound arc-to-arc, arc, arc-to-line (``turn`` 1: left
    first)."""
    r1, r2, r3 = 300.0 * turn, -450.0 * turn, -250.0 * turn
    extra = [{}] * 4
    if family == "viennese-bend":  # cants that follow the curves (right rail minus left rail)
        d = [0.0, 0.1 * turn, -0.08 * turn, -0.12 * turn, 0.0]
        extra = [dict(start_cant=a, end_cant=b, centre_of_gravity_height=1.8) for a, b in zip(d, d[1:])]
    return [LineSegment(60.0), TransitionSegment(family, 80.0, inf, r1, **extra[0]), ArcSegment(r1, 40.0),
            TransitionSegment(family, 70.0, r1, r2, **extra[1]), ArcSegment(r2, 30.0),
            TransitionSegment(family, 60.0, r2, r3, **extra[2]), ArcSegment(r3, 30.0),
            TransitionSegment(family, 90.0, r3, inf, **extra[3])]


def every_family() -> Route:
    """Every curvature law left and right, line-to-arc, arc-to-arc (reverse and compound) and arc-to-line, then
    the two cubic parabolas to the left and to the right, entry (from a straight) and exit (back onto one)."""
    segments = [s for family in LAWS for turn in (1, -1) for s in block(family, turn)]
    for family in ("cubic-parabola", "cubic-parabola-tangent"):
        for turn in (1, -1):
            segments += [LineSegment(50.0), TransitionSegment(family, 60.0, inf, 400.0 * turn),
                         ArcSegment(400.0 * turn, 30.0), TransitionSegment(family, 70.0, 400.0 * turn, inf)]
    segments.append(LineSegment(40.0))
    return Route(HorizontalAlignment.from_elements((431000.0, 4581000.0), 70.0, segments, 1000.0), None,
                 "every family")


def example() -> Route:
    return load_alignment_spec(EXAMPLE).route()


class Written:
    def __init__(self, folder: Path, key: str):
        self.route = {"families": every_family, "example": example}[key]()
        self.h = self.route.horizontal
        self.path = folder / f"{key}.ifc"
        write_alignment_ifc(self.path, self.route)
        self.model = ifcopenshell.open(str(self.path))
        (self.alignment,) = self.model.by_type("IfcAlignment")
        (self.composite,) = [c for c in self.model.by_type("IfcCompositeCurve") if not c.is_a("IfcGradientCurve")]
        nests = {n.RelatedObjects[0].is_a(): n for n in self.alignment.IsNestedBy}
        layouts = nests["IfcAlignmentHorizontal"].RelatedObjects
        self.logic = [[s.DesignParameters for s in layout.IsNestedBy[0].RelatedObjects] for layout in layouts]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("families_ifc")
    return {key: Written(folder, key) for key in ("families", "example")}


@pytest.fixture(params=["families", "example"])
def written(request, files) -> Written:
    return files[request.param]


# ------------------------------------------------------------ the semantic layer
def test_each_family_has_its_own_predefined_type(written):
    h = written.h
    logic = written.logic[0]
    assert len(logic) == len(h.elements) + 1 and logic[-1].SegmentLength == 0.0
    for row, p in zip(h.elements, logic):
        g = row.geometry
        if not isinstance(g, FamilyTransition):
            assert p.PredefinedType == {"line": "LINE", "arc": "CIRCULARARC"}[row.kind]
            continue
        sp = g.spiral
        assert p.PredefinedType == FAMILIES[sp.family].ifc
        assert p.SegmentLength == sp.length
        np.testing.assert_array_equal(p.StartPoint.Coordinates, sp.start)
        assert math.remainder(p.StartDirection - sp.start_direction, 2 * math.pi) == pytest.approx(0.0, abs=1e-15)
        # IFC's signed radii: positive turning left (counter-clockwise), 0 for a straight.
        if sp.family == "cubic-parabola-tangent" and sp.reversed:  # the exit: its arc end is the start
            assert p.StartRadiusOfCurvature == pytest.approx(
                -sp.forward.end_radius * sp.forward.end_abscissa / sp.length, rel=1e-15)
            assert p.EndRadiusOfCurvature == 0.0
            continue
        assert p.StartRadiusOfCurvature == (0.0 if sp.start_curvature == 0.0 else 1.0 / sp.start_curvature)
        if sp.family == "cubic-parabola-tangent":  # the radius of IFC's CUBIC (L along the curve) with the same y(x)
            assert p.EndRadiusOfCurvature == pytest.approx(sp.end_radius * sp.end_abscissa / sp.length, rel=1e-15)
        else:
            assert p.EndRadiusOfCurvature == (0.0 if sp.end_curvature == 0.0 else 1.0 / sp.end_curvature)
        assert p.GravityCenterLineHeight == (sp.centre_of_gravity_height or None)
    kinds = {p.PredefinedType for p in logic}
    if written.route.name == "every family":
        assert kinds == {"LINE", "CIRCULARARC", "CLOTHOID", "BLOSSCURVE", "HELMERTCURVE", "COSINECURVE",
                         "SINECURVE", "VIENNESEBEND", "CUBIC"}
        signs = {(p.PredefinedType, np.sign(p.StartRadiusOfCurvature), np.sign(p.EndRadiusOfCurvature))
                 for p in logic}
        for kind in kinds - {"LINE", "CIRCULARARC", "CUBIC"}:  # left and right, every kind of joint
            assert {(0, 1), (1, -1), (-1, -1), (-1, 0), (0, -1), (-1, 1), (1, 1), (1, 0)} <= {
                (a, b) for k, a, b in signs if k == kind}


def test_viennese_bends_cant_layout(files):
    written = files["families"]
    h = written.h
    rail, cants = cant_layout(h)
    assert rail == 1.5 and len(cants) == len(h.elements)
    (layout,) = [x for n in written.alignment.IsNestedBy for x in n.RelatedObjects if x.is_a("IfcAlignmentCant")]
    assert layout.RailHeadDistance == 1.5
    segments = [s.DesignParameters for s in layout.IsNestedBy[0].RelatedObjects]
    assert len(segments) == len(h.elements) + 1 and segments[-1].HorizontalLength == 0.0
    for (k, along, length, d0, d1, kind), p in zip(cants, segments):
        e = h.elements[k]
        assert (p.StartDistAlong, p.HorizontalLength) == (along, length) == (e.start_station - h.start_station,
                                                                            e.length)
        assert (p.StartCantRight - p.StartCantLeft, p.EndCantRight - p.EndCantLeft) == (d0, d1)
        assert min(p.StartCantLeft, p.StartCantRight, p.EndCantLeft, p.EndCantRight) == 0.0
        if isinstance(e.geometry, FamilyTransition) and e.geometry.family == "viennese-bend":
            assert (d0, d1) == e.geometry.spiral.cant and kind == "VIENNESEBEND"
        else:
            assert kind == "CONSTANTCANT" and d0 == d1
    assert cant_layout(example().horizontal) == (None, [])  # no Viennese bend: no cant layout


# ------------------------------------------------------------ the geometry layer
def test_each_family_on_its_ifc_parent_curve(written):
    h, logic = written.h, written.logic[0]
    curves = list(written.composite.Segments)
    for row, p in zip(h.elements, logic):
        g = row.geometry
        if isinstance(g, FamilyTransition):
            pieces = [curves.pop(0) for _ in range(2 if g.family == "helmert" else 1)]
            assert [c.ParentCurve.is_a() for c in pieces] == [FAMILY_PARENTS[g.family]] * len(pieces)
            assert sum(c.SegmentLength.wrappedValue for c in pieces) == pytest.approx(g.length, rel=1e-15)
            assert pieces[0].Placement.Location == p.StartPoint
            assert [c.Transition for c in pieces[:-1]] == ["CONTSAMEGRADIENTSAMECURVATURE"] * (len(pieces) - 1)
        else:
            curves.pop(0)
    assert len(curves) == 1 and curves[0].Transition == "DISCONTINUOUS"


def _ifc_curvature(piece, s):
    """IFC 4.3's curvature of a parent spiral at its arc length ``s`` (the entity definitions, written out here)."""
    t = piece.terms
    if piece.parent == "IfcClothoid":
        a = t["ClothoidConstant"]
        return s * a / abs(a) ** 3
    if piece.parent == "IfcCosineSpiral":
        out = np.cos(math.pi * s / piece.length) / t["CosineTerm"]
        return out + (1.0 / t["ConstantTerm"] if t["ConstantTerm"] is not None else 0.0)
    if piece.parent == "IfcSineSpiral":
        out = np.sin(2 * math.pi * s / piece.length) / t["SineTerm"]
        terms = {"ConstantTerm": 0, "LinearTerm": 1}
    else:
        out = 0.0 * s
        terms = {name: n for n, name in enumerate(("ConstantTerm", "LinearTerm", "QuadraticTerm", "CubicTerm",
                                                   "QuarticTerm", "QuinticTerm", "SexticTerm", "SepticTerm"))}
    for name, n in terms.items():
        a = t.get(name)
        if a is not None:  # sign(A) s^n / |A|^(n + 1)
            out = out + math.copysign(1.0, a) * s**n / abs(a) ** (n + 1)
    return out


@pytest.mark.parametrize("turn", [1, -1], ids=["left", "right"])
@pytest.mark.parametrize("family", LAWS)
def test_terms_state_the_curvature_law(family, turn):
    # The constants against IFC 4.3's formulas, independently of IfcOpenShell: curvature along every piece.
    for k0, k1 in ((0.0, turn / 300.0), (turn / 300.0, -turn / 450.0), (-turn / 450.0, -turn / 250.0),
                   (-turn / 250.0, 0.0)):
        sp = Spiral(family, 80.0, k0, k1, cant=(0.0, 0.1 * turn), centre_of_gravity_height=1.8 * (
            family == "viennese-bend"))
        at = 0.0
        for piece in family_segments(sp):
            u = np.linspace(0.0, piece.length, 101)
            got = _ifc_curvature(piece, piece.segment_start + u)
            np.testing.assert_allclose(got, sp.curvature(at + u), rtol=0, atol=1e-15)
            np.testing.assert_allclose(piece.start_point, sp.position(at), rtol=0, atol=1e-12)
            assert math.remainder(piece.start_direction - float(sp.direction(at)), 2 * math.pi) == pytest.approx(
                0.0, abs=1e-15)
            at += piece.length
        assert at == pytest.approx(80.0, rel=1e-15)


def test_cubic_parabolas_as_polynomial_curves():
    for family in ("cubic-parabola", "cubic-parabola-tangent"):
        sp = Spiral(family, 60.0, 0.0, -1 / 400)
        (piece,) = family_segments(sp)
        a = piece.terms["CoefficientsY"][3]
        x = sp.end_abscissa
        assert piece.terms["CoefficientsX"] == (0.0, 1.0) and piece.terms["CoefficientsY"][:3] == (0.0, 0.0, 0.0)
        local = sp.position(60.0) - np.array(sp.start)
        c, s = math.cos(sp.start_direction), math.sin(sp.start_direction)
        along, across = c * local[0] + s * local[1], -s * local[0] + c * local[1]
        assert along == pytest.approx(x, abs=1e-9) and across == pytest.approx(a * x**3, abs=1e-9)


def _file_heading(parent, s, length):
    """Heading (radians) of an IFC parent spiral (its ``get_info()``) at its arc lengths ``s``: IFC 4.3's curvature,
    integrated by hand."""
    if parent["type"] == "IfcClothoid":
        a = parent["ClothoidConstant"]
        return s * s * a / (2.0 * abs(a) ** 3)
    out = 0.0 * s
    if parent["type"] == "IfcCosineSpiral":
        out = out + length / (math.pi * parent["CosineTerm"]) * np.sin(math.pi * s / length)
    if parent["type"] == "IfcSineSpiral":
        out = out - length / (2.0 * math.pi * parent["SineTerm"]) * np.cos(2.0 * math.pi * s / length)
    names = ("ConstantTerm", "LinearTerm", "QuadraticTerm", "CubicTerm", "QuarticTerm", "QuinticTerm", "SexticTerm",
             "SepticTerm")
    for n, name in enumerate(names):
        a = parent.get(name)
        if a is not None:  # the integral of sign(A) s^n / |A|^(n + 1)
            out = out + math.copysign(1.0, a) * s ** (n + 1) / ((n + 1) * abs(a) ** (n + 1))
    return out


def file_reference(segment, u):
    """Points (n, 2) of an ``IfcCurveSegment`` on a spiral at ``u`` m from its start (0 <= u <= SegmentLength,
    increasing), from the file alone: IFC 4.3's definition of its parent curve, integrated by Gauss-Legendre
    quadrature (16 nodes on each of 8 pieces between consecutive points, at most 2.3 m apart: far below 1e-9 m)."""
    parent, s0 = segment.ParentCurve.get_info(), segment.SegmentStart.wrappedValue
    length = segment.SegmentLength.wrappedValue
    nodes, weights = np.polynomial.legendre.leggauss(16)
    edges = np.concatenate([[0.0], u])
    cuts = edges[:-1, None] + (edges[1:] - edges[:-1])[:, None] * np.linspace(0.0, 1.0, 9)[None, :]
    mid, half = (cuts[:, :-1] + cuts[:, 1:]) / 2.0, (cuts[:, 1:] - cuts[:, :-1]) / 2.0  # (points, 8)
    x = mid[..., None] + half[..., None] * nodes  # (points, 8, 16)
    w = half[..., None] * weights
    theta = _file_heading(parent, s0 + x, length) - _file_heading(parent, np.array(s0), length)
    steps = np.stack([(w * np.cos(theta)).sum(axis=(1, 2)), (w * np.sin(theta)).sum(axis=(1, 2))], axis=-1)
    local = np.cumsum(steps, axis=0)
    c, d = segment.Placement.RefDirection.DirectionRatios
    norm = math.hypot(c, d)
    c, d = c / norm, d / norm
    origin = np.array(segment.Placement.Location.Coordinates)
    return origin + np.stack([c * local[:, 0] - d * local[:, 1], d * local[:, 0] + c * local[:, 1]], axis=-1)


#: IfcOpenShell 0.9's evaluator off IFC 4.3's definition by more than 1e-6 m (the rest of the route is within it):
#: (family, R0, R1 (0: straight), L) -> the largest gap (m) from easement's route at POINTS points, measured.
IFCOPENSHELL_GAPS = {
    ("clothoid", -450, -250, 60): 1.15e-6, ("clothoid", 450, 250, 60): 1.15e-6,
    ("bloss", -250, 0, 90): 2.74e-6, ("bloss", 250, 0, 90): 2.74e-6,
    ("cosine", -250, 0, 90): 2.30e-6, ("cosine", 250, 0, 90): 2.30e-6,
    ("viennese-bend", -250, 0, 90): 1.70e-6, ("viennese-bend", 250, 0, 90): 1.70e-6,
}


def _key(spiral):
    radius = [0 if k == 0.0 else round(1.0 / k) for k in (spiral.start_curvature, spiral.end_curvature)]
    return (spiral.family, *radius, round(spiral.length))


@pytest.mark.parametrize("key", [pytest.param("families", marks=pytest.mark.slow), "example"])  # 2 s, 0.2 s
def test_ifcopenshells_evaluator_follows_the_route(files, key):
    # IfcOpenShell's own evaluation of the IfcCompositeCurve at POINTS points of every element, against easement's
    # route: within 1e-6 m and 1e-7 rad, but where IfcOpenShell's spiral evaluation is itself farther than that
    # from IFC 4.3's definition (IFCOPENSHELL_GAPS).  There, and for every spiral, the file's own curve segments
    # integrated independently from IFC 4.3's formulas (file_reference) follow easement's route to 1e-9 m, and
    # IfcOpenShell's gap from that reference is the gap measured.
    written = files[key]
    h = written.h
    total, evaluate = _evaluator(ifcopenshell, written.composite)
    assert total == pytest.approx(h.length, abs=1e-9)
    segments = list(written.composite.Segments)
    at, seen = 0, set()
    for e in h.elements:
        a, b = e.start_station - h.start_station, e.end_station - h.start_station
        u = np.linspace(a, b, POINTS)
        # inside the element: IfcOpenShell gives the points within its precision (1e-5 m) of a joint to one side
        u[0], u[-1] = a + 2e-5 * (a > 0), b - 2e-5
        frames = np.array([np.asarray(evaluate.evaluate(float(x)), dtype=float) for x in u])
        theirs, ours = frames[:, :2, 3], h.point(h.start_station + u)
        gap = np.hypot(*(theirs - ours).T)
        turn = np.abs(np.remainder(np.arctan2(frames[:, 1, 0], frames[:, 0, 0]) - h.direction(h.start_station + u)
                                   + np.pi, 2 * np.pi) - np.pi)
        pieces = 2 if isinstance(e.geometry, FamilyTransition) and e.geometry.family == "helmert" else 1
        mine, at = segments[at:at + pieces], at + pieces
        if not isinstance(e.geometry, FamilyTransition):
            assert gap.max() <= TOLERANCE and turn.max() <= 1e-7
            continue
        key = _key(e.geometry.spiral)
        if not mine[0].ParentCurve.is_a("IfcSpiral"):  # a cubic parabola's IfcPolynomialCurve: closed form
            assert gap.max() <= TOLERANCE and turn.max() <= 1e-7, key
            continue
        reference = np.empty_like(ours)
        offset = a
        for segment in mine:
            length = segment.SegmentLength.wrappedValue
            inside = (u >= offset - 1e-12) & (u <= offset + length + 1e-9)
            reference[inside] = file_reference(segment, np.clip(u[inside] - offset, 0.0, length))
            offset += length
        assert np.hypot(*(reference - ours).T).max() <= 4e-9  # a few ulps of northings near 4.58e6 m (9.3e-10 m)
        if key in IFCOPENSHELL_GAPS:
            seen.add(key)
            assert gap.max() == pytest.approx(IFCOPENSHELL_GAPS[key], rel=0.01)
            assert np.hypot(*(theirs - reference).T).max() == pytest.approx(gap.max(), rel=1e-3)
        else:
            assert gap.max() <= TOLERANCE, key
            assert turn.max() <= 1e-7, key
    assert at == len(segments) - 1
    if written.route.name == "every family":
        assert seen == set(IFCOPENSHELL_GAPS)
    else:
        assert not seen  # the example: within 1e-6 m everywhere (measured: 7.1e-7 m at most)


def test_ifcopenshells_spiral_evaluation_grows_with_length(tmp_path):
    # IfcOpenShell 0.9's evaluation of a spiral from a straight to R = 300 m against IFC 4.3's definition
    # (file_reference): the same for IfcClothoid and IfcThirdOrderPolynomialSpiral, 4.8e-7 m at 80 m and 6.0e-6 m
    # at 300 m; easement's evaluation agrees with the reference to 1e-9 m at every length.
    measured = {}
    for family in ("clothoid", "bloss"):
        for length in (80.0, 300.0):
            h = HorizontalAlignment.from_elements((0.0, 0.0), 90.0, [
                LineSegment(10.0), TransitionSegment(family, length, inf, 300.0), ArcSegment(300.0, 10.0)])
            path = tmp_path / f"{family}{length:.0f}.ifc"
            write_alignment_ifc(path, Route(h, None, "one"))
            model = ifcopenshell.open(str(path))
            composite = [c for c in model.by_type("IfcCompositeCurve")][0]
            _, evaluate = _evaluator(ifcopenshell, composite)
            u = np.linspace(0.0, length, 41)
            theirs = np.array([np.asarray(evaluate.evaluate(float(10.0 + x)), dtype=float)[:2, 3] for x in u])
            reference = file_reference(composite.Segments[1], u)
            assert np.hypot(*(reference - h.point(10.0 + u)).T).max() <= 1e-9
            measured[family, length] = np.hypot(*(theirs - reference).T).max()
    for family in ("clothoid", "bloss"):
        assert measured[family, 80.0] == pytest.approx(4.77e-7, rel=0.01)
        assert measured[family, 300.0] == pytest.approx(5.96e-6, rel=0.01)


@pytest.mark.slow  # 120 segments mapped and evaluated twice: about 2.5 s
def test_ifcopenshells_own_mapping_of_the_semantic_layer_is_our_geometry(files):
    # Another tool's reading of the design parameters: IfcOpenShell's mapping of each IfcAlignmentHorizontalSegment
    # (cant from our IfcAlignmentCant) to IfcCurveSegments, evaluated by IfcOpenShell at 21 points, against our
    # geometry layer evaluated likewise: the same curve (measured: 0.0 m) for every family but Helmert, where
    # IfcOpenShell's mapping misses the law (8.4e-5 m to 1.6e-2 m here; tests/io/ifc/test_read.py measures it
    # on IfcOpenShell's own files) and ours follows it (test_ifcopenshells_evaluator_follows_the_route).
    from ifcopenshell.api.alignment._map_alignment_horizontal_segment import _map_alignment_horizontal_segment

    written = files["families"]
    model = ifcopenshell.open(str(written.path))
    (alignment,) = model.by_type("IfcAlignment")
    (layout,) = [x for n in alignment.IsNestedBy for x in n.RelatedObjects if x.is_a("IfcAlignmentHorizontal")]
    (composite,) = [c for c in model.by_type("IfcCompositeCurve") if not c.is_a("IfcGradientCurve")]
    ours = list(composite.Segments)

    def points(segments, u):
        out, offset = [], 0.0
        for segment in segments:
            _, evaluate = _evaluator(ifcopenshell, segment)
            length = abs(segment.SegmentLength.wrappedValue)
            last = segment is segments[-1]
            for x in u[(u >= offset) & ((u < offset + length) | last)]:
                out.append(np.asarray(evaluate.evaluate(float(min(x - offset, length))), dtype=float)[:2, 3])
            offset += length
        return np.array(out)

    helmert = []
    for product, e in zip(layout.IsNestedBy[0].RelatedObjects, written.h.elements):
        theirs = [c for c in _map_alignment_horizontal_segment(model, product) if c is not None]
        mine = [ours.pop(0) for _ in theirs]
        u = np.linspace(0.0, e.length, 21)
        gap = np.hypot(*(points(theirs, u) - points(mine, u)).T).max()
        if product.DesignParameters.PredefinedType == "HELMERTCURVE":
            helmert.append(gap)
        else:
            assert gap <= 1e-9, product.DesignParameters
    assert len(ours) == 1 and len(helmert) == 8 and 8e-5 < min(helmert) and max(helmert) < 2e-2


# ------------------------------------------------------------ express rules, round trip
@pytest.mark.slow  # IfcOpenShell's EXPRESS-rule validation: 5-20 s of CPU each
def test_validates_with_express_rules(written):
    assert validation_errors(written.path) == []


def _elements(h):
    out = []
    for e in h.elements:
        g = e.geometry
        if isinstance(g, FamilyTransition):
            sp = g.spiral
            out.append((sp.family, sp.start_curvature, sp.end_curvature, sp.length, sp.cant,
                        sp.centre_of_gravity_height, sp.rail_head_distance))
        else:
            out.append((e.kind, float(g.curvature(0.0)), e.length))
    return out


def _same(a, b):
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert x[0] == y[0] and len(x) == len(y)
        for p, q in zip(x[1:], y[1:]):
            np.testing.assert_allclose(p, q, rtol=1e-13, atol=1e-15)


def _only_ifcopenshells_gaps(warnings, h, expected: bool):
    """The reader's warnings (5 points a segment, 1e-6 m) are IfcOpenShell's gaps of IFCOPENSHELL_GAPS only: at an
    element of that table, or at the start of the next (IfcOpenShell gives a joint to the segment before); none at
    all unless ``expected``."""
    for warning in warnings:
        index = int(warning.split("horizontal segment ")[1].split(" ")[0])
        size = float(warning.split("the geometry is ")[1].split(" m")[0])
        keys = [_key(e.geometry.spiral) if isinstance(e.geometry, FamilyTransition) else None
                for e in h.elements[max(index - 1, 0):index + 1]]
        if keys[-1] in IFCOPENSHELL_GAPS:
            assert size <= IFCOPENSHELL_GAPS[keys[-1]] * 1.01, warning
        else:
            assert " at 0 m along it" in warning and keys[0] in IFCOPENSHELL_GAPS, warning
            assert size <= IFCOPENSHELL_GAPS[keys[0]] * 1.01, warning
    if not expected:
        assert warnings == ()


@pytest.mark.slow  # two writes, two reads and two builds of the 113-element alignment: about 2 s
def test_round_trip_keeps_every_element(written, tmp_path):
    # IFC -> easement (io.ifc.read) -> the same elements -> IFC -> the same file contents.
    reading = read_alignment(written.path)
    h = written.h
    assert reading.geometry
    # the geometry layer agrees with the design parameters (but for IfcOpenShell's gaps)
    _only_ifcopenshells_gaps(reading.warnings, h, written.route.name == "every family")
    back = parse_alignment_spec({**reading.spec, **DESIGN}, "ifc").route().horizontal
    want = _elements(h)
    for i, e in enumerate(h.elements):  # the tangent-length cubic parabola comes back as IFC's CUBIC, same y(x)
        if isinstance(e.geometry, FamilyTransition) and e.geometry.family == "cubic-parabola-tangent":
            sp = e.geometry.spiral
            if sp.reversed:  # the exit: its arc end is the start
                f = sp.forward
                want[i] = ("cubic-parabola", -f.end_curvature * f.length / f.end_abscissa, 0.0, *want[i][3:])
            else:
                want[i] = ("cubic-parabola", 0.0, sp.end_curvature * sp.length / sp.end_abscissa, *want[i][3:])
    _same(_elements(back), want)
    s = np.linspace(h.start_station, h.end_station, 4001)
    assert back.start_station == h.start_station
    assert np.hypot(*(h.point(s) - back.point(s)).T).max() <= 1e-9
    write_alignment_ifc(tmp_path / "again.ifc", Route(back, None, written.route.name))
    again = read_alignment(tmp_path / "again.ifc")
    _only_ifcopenshells_gaps(again.warnings, back, written.route.name == "every family")
    assert [e["type"] for e in again.spec["element"]] == [e["type"] for e in reading.spec["element"]]
    for x, y in zip(again.spec["element"], reading.spec["element"]):
        assert x.keys() == y.keys() and x.get("family") == y.get("family")
        for key in x:
            if key == "start":
                for c in ("easting", "northing", "bearing"):
                    assert x[key][c] == pytest.approx(y[key][c], rel=1e-13, abs=1e-9)
            elif key != "family" and key != "type":
                assert x[key] == pytest.approx(y[key], rel=1e-13, abs=1e-15)


def test_command_line_exports_the_example(tmp_path, capsys):
    from easement.cli import main

    out = tmp_path / "r.ifc"
    assert main(["alignment", str(EXAMPLE), "--export", str(out)]) == 0
    model = ifcopenshell.open(str(out))
    kinds = [s.PredefinedType for s in model.by_type("IfcAlignmentHorizontalSegment")]
    assert kinds == ["LINE", "CLOTHOID", "CIRCULARARC", "CLOTHOID", "LINE", "BLOSSCURVE", "CIRCULARARC", "BLOSSCURVE",
                     "LINE", "LINE"]
    parents = [s.ParentCurve.is_a() for s in model.by_type("IfcCompositeCurve")[0].Segments]
    assert parents.count("IfcClothoid") == 2 and parents.count("IfcThirdOrderPolynomialSpiral") == 2


# ------------------------------------------------------------ what IFC cannot state
def test_refusals(tmp_path):
    with pytest.raises(EasementError, match=r"bloss transition from curvature .* IfcThirdOrderPolynomialSpiral "
                                            r"cannot state it") as error:
        family_segments(Spiral("bloss", 50.0, 1 / 300, 1 / 300))  # the builder refuses it too
    assert error.value.field == "end_curvature"
    with pytest.raises(EasementError, match="not an easement.families.Spiral"):
        family_segments("clothoid")
    two = HorizontalAlignment.from_elements((0.0, 0.0), 90.0, [
        LineSegment(10.0), TransitionSegment("viennese-bend", 50.0, inf, 300.0, end_cant=0.1),
        ArcSegment(300.0, 20.0),
        TransitionSegment("viennese-bend", 50.0, 300.0, inf, start_cant=0.1, rail_head_distance=1.435),
        LineSegment(10.0)])
    with pytest.raises(EasementError, match=r"element\[3\]\.rail_head_distance = 1\.435 m differs") as error:
        write_alignment_ifc(tmp_path / "two.ifc", Route(two, None, "two"))
    assert error.value.field == "element[3].rail_head_distance" and not (tmp_path / "two.ifc").exists()
