r"""IFC 4.3 cant: a route's :class:`~easement.alignment.cant.CantLayout` as ``IfcAlignmentCant``, and read back.

:func:`cant_layout_segments` says what a route's cant layout becomes in the
file (without IfcOpenShell); :func:`write_cant` adds the ``IfcAlignmentCant``
with its segments, and :func:`reference_curve` the
``IfcSegmentedReferenceCurve`` on the ``IfcGradientCurve``, to the model that
:func:`easement.io.ifc.write_alignment_ifc` builds.  :func:`read_cant` turns the
``IfcAlignmentCant`` of any tool's file into a ``CantLayout`` (with
:func:`cant_values`, which the reader of the Viennese bends' cant shares).

Business logic
--------------
One ``IfcAlignmentCantSegment`` per :class:`~easement.alignment.cant.CantSegment`
(IFC 4.3.2.0, 8.7.3.1), then the zero-length ``CONSTANTCANT`` that closes the
layout; ``IfcAlignmentCant.RailHeadDistance`` is the layout's ``rail_distance``.

=================  ====================  ==========================================
shape              ``PredefinedType``    geometry (``IfcCurveSegment.ParentCurve``)
=================  ====================  ==========================================
constant           ``CONSTANTCANT``      ``IfcLine``
clothoid (linear)  ``LINEARTRANSITION``  ``IfcClothoid``
bloss              ``BLOSSCURVE``        ``IfcThirdOrderPolynomialSpiral``
helmert            ``HELMERTCURVE``      two ``IfcSecondOrderPolynomialSpiral`` (the halves)
cosine             ``COSINECURVE``       ``IfcCosineSpiral``
sine               ``SINECURVE``         ``IfcSineSpiral``
viennese-bend      ``VIENNESEBEND``      ``IfcSeventhOrderPolynomialSpiral``
=================  ====================  ==========================================

``StartDistAlong`` is the station less the route's start station,
``HorizontalLength`` the segment's length; ``StartCantLeft``/``Right`` and
``EndCantLeft``/``Right`` are the rail-head heights above the profile
(:meth:`~easement.alignment.cant.CantLayout.rail_heights`: about the centreline
:math:`\mp D/2`, about the inner rail 0 and :math:`|D|`), so that right minus
left is the cant :math:`D` (right rail minus left rail, positive in a left turn;
the cant angle :math:`D/b`).  Each rail's height follows the segment's law
:math:`f(\xi)` from its start to its end value, as the cant does: exact for
both axes, except a ramp about the inner rail whose cant changes sign (the
inner rail changes sides inside it), which is refused naming the segment.

What cannot be written is refused, naming ``cant.segments[i]``, before the file
is begun: a ``"curvature"`` ramp under one of the paper's polynomial
transitions (the cant follows the curvature :math:`\kappa(s)` of a graph
:math:`y(x)`, which no IFC cant law is); a cant that jumps between segments
(the geometry's ``Transition`` would be ``DISCONTINUOUS``, which
``IfcCompositeCurve.CurveContinuous`` allows once, at the end); a ramp that runs
past the start or the end of the route (cut, it is not its law any more).  A
``"curvature"`` ramp under a family transition is the family's law exactly
(:math:`(\kappa - \kappa_0)/(\kappa_1 - \kappa_0) = f(\xi)`) and is written
with its type.  A Viennese bend's own cant (which IFC gives in the cant
layout, coupled to its curvature by ``GravityCenterLineHeight``) must be the
route's cant segment under it, start, length and cants; else it is refused,
naming the element.

Geometry
--------
With a profile, the alignment's ``Axis``/``Curve3D`` representation is an
``IfcSegmentedReferenceCurve`` (IFC 4.3 concept template 4.1.7.1.1.3) whose
``BaseCurve`` is the ``IfcGradientCurve``: one ``IfcCurveSegment`` per cant
segment (two for Helmert's halves) and a zero-length one closing it.  Each is
placed (``IfcAxis2Placement3D``) at (distance along, :math:`H_0`, 0),
:math:`H = (h_l + h_r)/2` the height of the point midway between the rail
heads, with ``Axis`` :math:`(0, D_0/b, \sqrt{1 - (D_0/b)^2})` (the section
turned by the cant angle, :math:`\sin\psi = D/b`) and ``RefDirection`` along
the graph of :math:`H`.  Its parent curve states :math:`H` over the piece of
length :math:`\ell` as a curvature, :math:`H(u) = H_0 + \ell^2(\kappa(u) -
\kappa(0))`: the family's spiral of :func:`easement.io.ifc.route.family_segments`
from curvature :math:`H_0/\ell^2` to :math:`H_1/\ell^2` (the linear ramp an
``IfcClothoid`` from curvature 0) — IFC 4.3.2.0 8.9.3.62 (the superelevation's
rate of change follows the parent curve's curvature) as IfcOpenShell 0.9 reads
it and its ``ifcopenshell.api.alignment`` writes it.  A layout about the
centreline keeps :math:`H = 0`, so a ramp there has no parent curve (its
leading term would be infinite; IfcOpenShell's own API fails on it): the file
then holds the business logic only, and the alignment's ``Description`` says
so; so does a route without a profile (no ``IfcGradientCurve`` to stand on).

Reading
-------
:func:`read_cant` reads every ``IfcAlignmentCantSegment`` with a length (in
nest order) as a ``CantSegment`` at station ``start_station +
StartDistAlong``: the cant right minus left, the shape its type's. The issue-13
convention: a ``CONSTANTCANT`` segment keeps its start cant over the whole
segment, whatever its end attributes say; where they disagree a warning names
the segment and both values.  The axis is ``"centreline"`` where every rail
height is :math:`\mp D/2`, ``"inner_rail"`` where the lower rail is at 0;
other heights are read as the cant about the centreline, with a warning.
A segment that starts off the previous one's end by at most ``tolerance`` is
joined to it with a warning; farther, the file is refused.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from ...errors import EasementError, FormatError

__all__ = ["CANT_TYPES", "CANT_SHAPES", "CantLayoutSegment", "cant_layout_segments", "write_cant",
           "reference_curve", "geometry_refusal", "ramp_law", "cant_values", "compare_geometry", "read_cant", "CANT_GEOMETRY_NOTE"]

#: ``IfcAlignmentCantSegmentTypeEnum`` of each cant shape.
CANT_TYPES = {"constant": "CONSTANTCANT", "clothoid": "LINEARTRANSITION", "bloss": "BLOSSCURVE",
              "helmert": "HELMERTCURVE", "cosine": "COSINECURVE", "sine": "SINECURVE",
              "viennese-bend": "VIENNESEBEND"}
#: The cant shape of each ``IfcAlignmentCantSegmentTypeEnum``.
CANT_SHAPES = {kind: shape for shape, kind in CANT_TYPES.items()}
#: Why a file holds no ``IfcSegmentedReferenceCurve`` (``{why}``: the reason), in ``IfcAlignment.Description``.
CANT_GEOMETRY_NOTE = "; the cant layout is business logic only ({why})"

_COINCIDENT = 1e-9  # m: two rail heights, or a segment's start and the previous end, this close are the same


class CantLayoutSegment(NamedTuple):
    """One ``IfcAlignmentCantSegment``.

    Attributes
    ----------
    index : int
        ``cant.segments[index]`` it comes from.
    kind : str
        ``PredefinedType`` (:data:`CANT_TYPES`).
    shape : str
        The law of the ramp (:data:`CANT_SHAPES` of ``kind``; a ``"curvature"``
        ramp under a family transition is that family).
    start_dist_along, horizontal_length : float
        m along the route from its start.
    start_left, end_left, start_right, end_right : float
        Rail-head heights above the profile, m.
    description : str
    """

    index: int
    kind: str
    shape: str
    start_dist_along: float
    horizontal_length: float
    start_left: float
    end_left: float
    start_right: float
    end_right: float
    description: str

    @property
    def cants(self) -> tuple[float, float]:
        """(start, end) cant D = right − left, m."""
        return self.start_right - self.start_left, self.end_right - self.end_left

    @property
    def heights(self) -> tuple[float, float]:
        """(start, end) height H of the point midway between the rail heads, m."""
        return 0.5 * (self.start_left + self.start_right), 0.5 * (self.end_left + self.end_right)


def ramp_law(seg) -> tuple[str | None, str]:
    """The law of a :class:`~easement.alignment.cant.CantSegment`'s cant, for the formats that name laws.

    Returns ``(law, what)``: its shape; for a ``"curvature"`` ramp under a family transition of a law of
    :data:`CANT_TYPES` (no cant term, not run backwards) that family, exactly (:math:`(\\kappa - \\kappa_0)/
    (\\kappa_1 - \\kappa_0)` is its law :math:`f(\\xi)`); under anything else ``None``, with ``what`` naming the
    transition for the caller's refusal.  The one rule of the IFC and the LandXML writers.
    """
    if seg.shape != "curvature":
        return seg.shape, ""
    from ...alignment.elements import FamilyTransition

    g = getattr(seg.follows, "geometry", seg.follows)
    spiral = g.spiral if isinstance(g, FamilyTransition) else None
    if spiral is not None and spiral.family in CANT_TYPES and spiral.cant_term == 0.0 and not spiral.reversed:
        return spiral.family, ""
    return None, f"the {spiral.family} transition" if spiral is not None else "a polynomial transition"


def _shape(k: int, seg) -> str:
    """The IFC law of ``cant.segments[k]``: its shape, a ``"curvature"`` ramp's family, or refused."""
    law, what = ramp_law(seg)
    if law is not None:
        return law
    raise EasementError(
        f"cant.segments[{k}] ramps with shape 'curvature' under {what} (its cant follows the curvature, which no "
        f"IFC 4.3 cant law is: IfcAlignmentCantSegmentTypeEnum has {', '.join(CANT_TYPES.values())}); give the "
        "segment one of those shapes ('clothoid' is LINEARTRANSITION), or export LandXML or the setting-out CSV",
        field=f"cant.segments[{k}].shape", value="curvature")


def cant_layout_segments(route) -> tuple[float, str, list[CantLayoutSegment]] | None:
    """The route's cant layout as IFC cant segments (without the closing one), or ``None`` without a cant.

    Returns
    -------
    rail_distance : float
        m, ``IfcAlignmentCant.RailHeadDistance``.
    axis : str
        The layout's axis of rotation.
    segments : list of CantLayoutSegment
        The segments that lie on the route (from its start to its end station), in order.

    Raises
    ------
    EasementError
        What IFC cannot state (see the module documentation), naming ``cant.segments[i]`` or ``element[k]``.
    """
    from ...alignment.cant import CantLayout
    from ...alignment.elements import FamilyTransition

    layout = getattr(route, "cant", None)
    if layout is None:
        return None
    horizontal = route.horizontal
    lo, hi = horizontal.start_station, horizontal.end_station
    out: list[CantLayoutSegment] = []
    for k, seg in enumerate(layout.segments):
        if seg.end_station <= lo + _COINCIDENT or seg.start_station >= hi - _COINCIDENT:
            continue  # off the route
        shape = _shape(k, seg)
        d0, d1 = seg.start_cant, seg.end_cant
        start, end = max(seg.start_station, lo), min(seg.end_station, hi)
        ramp = shape != "constant" and d0 != d1
        if ramp and (start != seg.start_station or end != seg.end_station):
            raise EasementError(f"cant.segments[{k}] ({seg.start_station!r} to {seg.end_station!r} m) ramps past the "
                                f"route's ends ({lo!r} to {hi!r} m); cut, it would not follow its {shape} law; end "
                                "the ramp on the route", field=f"cant.segments[{k}].start_station",
                                value=seg.start_station)
        if ramp and layout.axis == "inner_rail" and d0 * d1 < 0.0:
            raise EasementError(f"cant.segments[{k}] ramps from {d0!r} to {d1!r} m about the inner rail: the inner "
                                "rail changes sides inside it, and IFC's rail heights follow the ramp's law from "
                                "their start to their end values, which would lift the inner rail off the profile; "
                                "split the ramp where the cant is 0, or rotate about the centreline",
                                field=f"cant.segments[{k}].end_cant", value=d1)
        if out and abs(out[-1].cants[1] - d0) > _COINCIDENT:
            raise EasementError(f"cant.segments[{k}] starts with cant {d0!r} m where the segment before ends with "
                                f"{out[-1].cants[1]!r} m: IFC's cant geometry cannot jump (its Transition would be "
                                "DISCONTINUOUS, allowed once, at the end); give the segments the same cant at "
                                "their junction", field=f"cant.segments[{k}].start_cant", value=d0)
        single = CantLayout((seg,) if seg.shape != "curvature" else (type(seg)(
            seg.start_station, seg.length, d0, d1, "clothoid"),), layout.rail_distance, layout.axis)
        (l0, l1), (r0, r1) = (h.tolist() for h in single.rail_heights([seg.start_station, seg.end_station]))
        kind = CANT_TYPES[shape] if ramp else "CONSTANTCANT"
        law = "" if not ramp else f", {shape} ramp" + (" (the curvature of the family transition under it)"
                                                        if seg.shape == "curvature" else "")
        out.append(CantLayoutSegment(
            k, kind, shape if ramp else "constant", start - lo, end - start, float(l0), float(l1), float(r0),
            float(r1), f"cant segment {k}: cant {d0!r} to {d1!r} m{law}, about the {layout.axis.replace('_', ' ')}"))
    for j, row in enumerate(horizontal.elements):  # a Viennese bend's cant lives in the cant layout
        g = row.geometry
        if not (isinstance(g, FamilyTransition) and g.family == "viennese-bend"):
            continue
        sp = g.spiral
        if sp.cant == (0.0, 0.0) and sp.centre_of_gravity_height == 0.0:
            continue
        along = row.start_station - lo
        match = [c for c in out if abs(c.start_dist_along - along) <= _COINCIDENT
                 and abs(c.horizontal_length - row.length) <= _COINCIDENT]
        cants = match[0].cants if match else None
        if cants is None or max(abs(cants[0] - sp.cant[0]), abs(cants[1] - sp.cant[1])) > _COINCIDENT \
                or sp.rail_head_distance != layout.rail_distance:
            found = "no cant segment of its start and length" if cants is None else f"cant {cants!r} m"
            raise EasementError(
                f"element[{j}] is a Viennese bend with cant {sp.cant!r} m over rail heads {sp.rail_head_distance!r} m "
                f"apart, its curvature coupled to the cant; the route's cant layout has {found} there (rail distance "
                f"{layout.rail_distance!r} m), and IFC gives the bend's cant in the cant layout: make them agree",
                field=f"element[{j}]", value=sp.cant)
    return layout.rail_distance, layout.axis, out


def write_cant(b, name: str, rail_distance: float, segments: list[CantLayoutSegment], length: float):
    """The ``IfcAlignmentCant`` (``b``: the :class:`~easement.io.ifc.IfcBuilder`) and its ``IfcAlignmentSegment``\\ s.

    ``length`` is the route's (m): where the zero-length closing segment stands.
    Returns ``(layout, segments)`` for the caller's nests.
    """
    f = b.file
    layout = b.root("IfcAlignmentCant", Name=f"{name} cant", RailHeadDistance=float(rail_distance),
                    Description="the route's cant: rail-head heights above the profile, right minus left the cant")
    logic = []
    for i, c in enumerate(segments):
        logic.append(b.root("IfcAlignmentSegment", Name=f"cant segment {i + 1} of {len(segments)}",
                            Description=c.description, DesignParameters=f.create_entity(
                                "IfcAlignmentCantSegment", StartDistAlong=c.start_dist_along,
                                HorizontalLength=c.horizontal_length, StartCantLeft=c.start_left,
                                EndCantLeft=c.end_left, StartCantRight=c.start_right, EndCantRight=c.end_right,
                                PredefinedType=c.kind)))
    last = segments[-1]
    logic.append(b.root("IfcAlignmentSegment", Name="end", Description="zero-length segment closing the cant layout "
                        "(IFC 4.3)", DesignParameters=f.create_entity(
                            "IfcAlignmentCantSegment", StartDistAlong=float(length), HorizontalLength=0.0,
                            StartCantLeft=last.end_left, EndCantLeft=last.end_left, StartCantRight=last.end_right,
                            EndCantRight=last.end_right, PredefinedType="CONSTANTCANT")))
    return layout, logic


def geometry_refusal(axis: str, segments: list[CantLayoutSegment], profile) -> str | None:
    """Why the cant gets no ``IfcSegmentedReferenceCurve`` (None: it gets one)."""
    if profile is None:
        return "the route has no profile, so no IfcGradientCurve for an IfcSegmentedReferenceCurve to stand on"
    for c in segments:
        h0, h1 = c.heights
        if c.kind != "CONSTANTCANT" and h0 == h1:
            return (f"cant segment {c.index} ramps with the height midway between the rails constant (about the "
                    f"{axis.replace('_', ' ')}), which an IfcSegmentedReferenceCurve cannot state: its parent curve's "
                    "leading term would be infinite")
    return None


def _pieces(c: CantLayoutSegment):
    """``(parent entity, attributes, start along, length, H at start, D at start, dH/du at start)`` of each piece."""
    from ...families import Spiral
    from ...kernels import cant as law
    from .route import family_segments

    h0, h1 = c.heights
    d0, d1 = c.cants
    u0, L = c.start_dist_along, c.horizontal_length
    if c.kind == "CONSTANTCANT":
        return [("IfcLine", None, u0, L, h0, d0, 0.0)]
    if c.shape == "clothoid":  # from curvature 0 (SegmentStart 0), the start height in the placement
        (piece,) = family_segments(Spiral("clothoid", L, 0.0, (h1 - h0) / (L * L)), 0.0)
        return [(piece.parent, piece.terms, u0, L, h0, d0, (h1 - h0) / L)]
    scale = (L / 2.0) ** 2 if c.shape == "helmert" else L * L
    spiral = Spiral(c.shape, L, h0 / scale, h1 / scale)
    out, along = [], 0.0
    for piece in family_segments(spiral, 0.0):
        h = float(law.ramp(c.shape, along, L, h0, h1))
        d = float(law.ramp(c.shape, along, L, d0, d1))
        slope = float(law.ramp(c.shape, along, L, h0, h1, 1))
        out.append((piece.parent, piece.terms, u0 + along, piece.length, h, d, slope))
        along += piece.length
    return out


def reference_curve(b, gradient, rail_distance: float, segments: list[CantLayoutSegment], length: float):
    """The ``IfcSegmentedReferenceCurve`` of the cant on ``gradient`` (the ``IfcGradientCurve``)."""
    f = b.file

    def placement(along, height, cant, slope):
        ratio = cant / rail_distance
        return f.create_entity(
            "IfcAxis2Placement3D",
            Location=f.create_entity("IfcCartesianPoint", Coordinates=(float(along), float(height), 0.0)),
            Axis=f.create_entity("IfcDirection", DirectionRatios=(0.0, ratio, math.sqrt(1.0 - ratio * ratio))),
            RefDirection=f.create_entity("IfcDirection", DirectionRatios=(
                1.0 / math.hypot(1.0, slope), slope / math.hypot(1.0, slope), 0.0)))

    curves = []
    for c in segments:
        for parent, terms, along, piece_length, height, cant, slope in _pieces(c):
            position = f.create_entity("IfcAxis2Placement2D", Location=b.point2((0.0, 0.0)))
            if parent == "IfcLine":
                curve = b.unit_line()
            else:
                curve = f.create_entity(parent, Position=position,
                                        **{k: float(v) for k, v in terms.items() if v is not None})
            curves.append(f.create_entity("IfcCurveSegment", Transition="CONTINUOUS",
                                          Placement=placement(along, height, cant, slope),
                                          SegmentStart=b.length(0.0), SegmentLength=b.length(piece_length),
                                          ParentCurve=curve))
    last = segments[-1]
    h_end, d_end = last.heights[1], last.cants[1]
    curves.append(f.create_entity("IfcCurveSegment", Transition="DISCONTINUOUS",
                                  Placement=placement(length, h_end, d_end, 0.0), SegmentStart=b.length(0.0),
                                  SegmentLength=b.length(0.0), ParentCurve=b.unit_line()))
    return f.create_entity("IfcSegmentedReferenceCurve", Segments=tuple(curves), SelfIntersect=False,
                           BaseCurve=gradient)


# ------------------------------------------------------------------ reading
class CantValues(NamedTuple):
    """One ``IfcAlignmentCantSegment`` with a length, read (m; the cant convention applied)."""

    entity: object           # the IfcAlignmentCantSegment
    kind: str
    start_dist_along: float
    length: float
    left: tuple              # (start, end) rail heights, m
    right: tuple

    @property
    def cants(self) -> tuple[float, float]:
        return self.right[0] - self.left[0], self.right[1] - self.left[1]


def cant_values(reader, products, warnings: list) -> list[CantValues]:
    """The cant segments of ``products`` (the ``IfcAlignmentSegment``\\ s nested in an ``IfcAlignmentCant``).

    ``reader`` reads attributes in the file's units (:class:`easement.io.ifc.read`'s).  Zero-length segments
    (the closing one) are left out.  A ``CONSTANTCANT`` keeps its start cant over the whole segment; where its end
    attributes say otherwise, a warning names it.
    """
    out = []
    for product in products:
        p = product.DesignParameters
        if p is None or not p.is_a("IfcAlignmentCantSegment"):
            reader.fail(product, "DesignParameters", p, "must be an IfcAlignmentCantSegment")
        kind = reader.enum(p, "PredefinedType", tuple(CANT_SHAPES))
        s0 = reader.number(p, "StartDistAlong", reader.length)
        length = reader.number(p, "HorizontalLength", reader.length, nonnegative=True)
        l0 = reader.number(p, "StartCantLeft", reader.length, optional=True, default=0.0)
        r0 = reader.number(p, "StartCantRight", reader.length, optional=True, default=0.0)
        l1 = reader.number(p, "EndCantLeft", reader.length, optional=True, default=l0)
        r1 = reader.number(p, "EndCantRight", reader.length, optional=True, default=r0)
        if length == 0.0:
            continue
        if kind == "CONSTANTCANT" and (l1, r1) != (l0, r0):
            warnings.append(f"cant segment #{p.id()} IfcAlignmentCantSegment: CONSTANTCANT with end rail heights "
                            f"(left {l1!r}, right {r1!r} m) unlike its start (left {l0!r}, right {r0!r} m); the start "
                            f"cant {r0 - l0!r} m is kept over the whole segment (a CONSTANTCANT keeps its start cant)")
            l1, r1 = l0, r0
        out.append(CantValues(p, kind, s0, length, (l0, l1), (r0, r1)))
    return out


def _axis(values: list[CantValues], warnings: list) -> str:
    heights = [h for v in values for h in zip(v.left, v.right)]
    if all(abs(left + right) <= _COINCIDENT for left, right in heights):
        return "centreline"
    if all(abs(min(left, right)) <= _COINCIDENT for left, right in heights):
        return "inner_rail"
    worst = max(heights, key=lambda lr: min(abs(lr[0] + lr[1]), abs(min(lr))))
    warnings.append(f"the cant layout's rail heights (for example left {worst[0]!r}, right {worst[1]!r} m) keep "
                    "neither the centreline nor the inner rail at the profile; read as the cant right minus left "
                    "about the centreline (the heights themselves are not kept)")
    return "centreline"


def _reference_curve(alignment):
    shape = getattr(alignment, "Representation", None)
    for rep in (shape.Representations if shape is not None else ()) or ():
        for item in rep.Items or ():
            if item.is_a("IfcSegmentedReferenceCurve") and item.BaseCurve is not None \
                    and item.BaseCurve.is_a("IfcGradientCurve"):
                return item
    return None


def compare_geometry(alignment, values: list[CantValues], tolerance: float, samples: int, warnings: list) -> bool:
    """Compare the alignment's ``IfcSegmentedReferenceCurve`` (IfcOpenShell's evaluation) with the cant segments.

    At ``samples`` points of each segment, the height of the reference curve above its ``IfcGradientCurve`` is
    the height midway between the rail heads that the segment's design parameters give (each rail following the
    law between its end values); a difference beyond ``tolerance`` m is a warning naming the segment.  Returns
    whether a geometry was compared.  Segments past the end of the ``IfcGradientCurve`` (a file whose vertical
    layout is empty) are not compared: the reference curve has nothing to stand on there.
    """
    import numpy as np

    from ...kernels import cant as law

    reference = _reference_curve(alignment)
    if reference is None:
        return False
    try:
        import ifcopenshell.geom
        from ifcopenshell import ifcopenshell_wrapper

        from .model import unevaluable

        why = unevaluable(reference)  # IfcOpenShell's mapping crashes on a mistyped or cyclic curve
        if why is not None:
            raise ValueError(why)
        settings = ifcopenshell.geom.settings()
        functions = [ifcopenshell_wrapper.map_shape(settings, c) for c in (reference, reference.BaseCurve)]
        evaluate = [ifcopenshell_wrapper.function_item_evaluator(settings, f) for f in functions]
        reach = float(functions[1].length())
    except Exception as err:  # noqa: BLE001 - ifcopenshell's own errors: reported, the semantic layer stands
        warnings.append(f"the cant geometry #{reference.id()} IfcSegmentedReferenceCurve could not be evaluated by "
                        f"IfcOpenShell ({' '.join(str(err).split()) or type(err).__name__}); not compared")
        return False
    for v in values:
        if v.start_dist_along + v.length > reach + tolerance:
            continue  # past the gradient curve (a file without a vertical layout): nothing to stand on
        u = np.linspace(0.0, v.length, samples)
        u[0], u[-1] = v.length * 1e-12, v.length * (1.0 - 1e-12)  # inside: at a joint IfcOpenShell gives either
        h0, h1 = 0.5 * (v.left[0] + v.right[0]), 0.5 * (v.left[1] + v.right[1])
        shape = CANT_SHAPES[v.kind]
        want = np.full_like(u, h0) if shape == "constant" else law.ramp(shape, u, v.length, h0, h1)
        try:
            got = np.array([float(np.asarray(evaluate[0].evaluate(float(v.start_dist_along + x)))[2, 3])
                            - float(np.asarray(evaluate[1].evaluate(float(v.start_dist_along + x)))[2, 3]) for x in u])
        except Exception:  # noqa: BLE001 - past the end of IfcOpenShell's curve: not compared
            continue
        gaps = np.abs(got - want)
        k = int(np.argmax(gaps))
        if gaps[k] > tolerance:
            warnings.append(f"cant segment #{v.entity.id()} IfcAlignmentCantSegment ({v.kind}): the geometry's height "
                            f"midway between the rails is {gaps[k]:.3g} m from the design parameters' at "
                            f"{u[k]:.6g} m along it (largest of {samples} points; tolerance {tolerance:g} m)")
    return True


def read_cant(reader, layout, products, start_station: float, tolerance: float, warnings: list, *,
              alignment=None, samples: int = 5):
    """The ``IfcAlignmentCant`` ``layout`` (its nested ``products``) as a :class:`~easement.alignment.cant.CantLayout`.

    Returns ``None`` when it has no segment with a length.  A :class:`~easement.errors.FormatError` names the
    entity where the segments do not make a layout (a gap or an overlap beyond ``tolerance`` m).  With the
    ``alignment``, its ``IfcSegmentedReferenceCurve`` is compared with the segments (:func:`compare_geometry`).
    """
    from ...alignment.cant import CantLayout, CantSegment

    values = cant_values(reader, products, warnings)
    if not values:
        return None
    if alignment is not None:
        compare_geometry(alignment, values, tolerance, samples, warnings)
    rail = reader.number(layout, "RailHeadDistance", reader.length, optional=True, default=None)
    if rail is None or rail <= 0.0:
        warnings.append(f"#{layout.id()} IfcAlignmentCant: RailHeadDistance = {rail!r}; 1.5 m taken")
        rail = 1.5
    axis = _axis(values, warnings)
    segments, end = [], None
    for v in values:
        station = start_station + v.start_dist_along
        if end is not None and abs(station - end) > _COINCIDENT:
            if abs(station - end) > tolerance:
                reader.fail(v.entity, "StartDistAlong", v.start_dist_along,
                            f"leaves a gap or an overlap of {station - end:.6g} m after the cant segment before "
                            f"(tolerance {tolerance:g} m): the cant segments must follow each other")
            warnings.append(f"cant segment #{v.entity.id()} IfcAlignmentCantSegment starts {station - end:.3g} m "
                            "off the end of the one before; joined to it")
            station = end
        d0, d1 = v.cants
        try:
            segments.append(CantSegment(station, v.length, d0, d1, CANT_SHAPES[v.kind]))
        except EasementError as error:
            raise FormatError(f"{reader.source}: #{v.entity.id()} IfcAlignmentCantSegment: {error}",
                              field=f"#{v.entity.id()}", value=error.value) from None
        end = segments[-1].end_station
    try:
        return CantLayout(tuple(segments), rail, axis)
    except EasementError as error:
        raise FormatError(f"{reader.source}: #{layout.id()} IfcAlignmentCant: {error}", field=f"#{layout.id()}",
                          value=error.value) from None

