r"""IFC 4.3: a whole route as an ``IfcAlignment`` with horizontal and vertical layouts and their exact geometry.

:func:`write_alignment_ifc` writes a :class:`~easement.alignment.route.Route`
(a horizontal alignment and, optionally, its vertical profile) as an IFC 4.3
alignment (``IFC4X3_ADD2``): the business logic (``IfcAlignmentHorizontal``
and ``IfcAlignmentVertical`` with their segments and design parameters) and
the geometry (an ``IfcCompositeCurve`` in plan and an ``IfcGradientCurve``
on top of it), both exact.  :func:`horizontal_layout` and
:func:`vertical_layout` compute what goes into the file without
IfcOpenShell; writing needs it (``pip install 'easement[ifc]'``).  The
project, units, contexts, site and the single-curve conventions are those of
:mod:`easement.io.ifc` (:class:`~easement.io.ifc.IfcBuilder`,
:func:`~easement.io.ifc.horizontal_segments`); ``docs/ifc.md`` has the full
description.

Horizontal layout
-----------------
One IFC segment per line and per arc, and one per polynomial span (or
piece of at most ``max_segment_length`` m) of each transition, then the
zero-length ``LINE`` that closes the layout:

====================  ======================  =====================================
element               ``PredefinedType``      parent curve of the ``IfcCurveSegment``
====================  ======================  =====================================
line                  ``LINE``                ``IfcLine`` (unit vector along +x)
arc                   ``CIRCULARARC``         ``IfcCircle`` of radius |R| at the origin;
                                              ``SegmentLength`` = +L (left) or −L (right)
transition            ``CUBIC``               ``IfcPolynomialCurve`` (as in :mod:`easement.io.ifc`)
clothoid              ``CLOTHOID``            ``IfcClothoid``
Bloss                 ``BLOSSCURVE``          ``IfcThirdOrderPolynomialSpiral``
Helmert               ``HELMERTCURVE``        two ``IfcSecondOrderPolynomialSpiral`` (the halves)
cosine                ``COSINECURVE``         ``IfcCosineSpiral``
sine                  ``SINECURVE``           ``IfcSineSpiral``
Viennese bend         ``VIENNESEBEND``        ``IfcSeventhOrderPolynomialSpiral``
cubic parabola        ``CUBIC``               ``IfcPolynomialCurve`` y = a x³
====================  ======================  =====================================

Transitions of every family
---------------------------
A :class:`~easement.alignment.elements.FamilyTransition` (any family of
:data:`easement.families.FAMILIES`) is one ``IfcAlignmentHorizontalSegment``
with its family's ``PredefinedType``, its signed radii (IFC 4.3.2.0,
8.7.3.2 ``IfcAlignmentHorizontalSegment``: positive counter-clockwise, i.e.
turning left, negative clockwise, 0 infinite; as :mod:`easement.io.ifc.read`
reads them), ``SegmentLength`` and, for a Viennese bend,
``GravityCenterLineHeight`` (left out when 0: an
``IfcPositiveLengthMeasure``).  Its geometry is one ``IfcCurveSegment``
(two for Helmert's halves) on the parent curve IFC 4.3 gives the family,
with the terms :func:`family_segments` derives from the curvature law: the
entity definitions IFC 4.3.2.0 8.9.3.19 ``IfcClothoid``, 8.9.3.24
``IfcCosineSpiral``, 8.9.3.60 ``IfcSecondOrderPolynomialSpiral``, 8.9.3.63
``IfcSeventhOrderPolynomialSpiral``, ``IfcSineSpiral`` and
``IfcThirdOrderPolynomialSpiral``, the concept template 4.1.7.1.1
*Alignment Geometry* (business logic and geometry agree segment by segment),
and R. Brice, *IFC Alignment Geometry Implementation Guide*, section 2
(the parent curves' equations and the ``IfcCurveSegment`` placement: the
parent's point at ``SegmentStart`` goes to ``Placement.Location`` with its
tangent along ``RefDirection``).  IFC's ``CUBIC`` is :math:`y = x^3/(6RL)`
with L along the curve (family ``cubic-parabola``); a
``cubic-parabola-tangent`` (L along the tangent) is written as the ``CUBIC``
of the radius :math:`R X / L` (X its tangent length) that gives the same
polynomial, and its ``Description`` says so: read back, it is a
``cubic-parabola`` of that radius, the same curve.  An exit cubic parabola
(from an arc back onto the straight, ``Spiral.reversed``) is the negative
branch of its forward graph's own cubic: the same ``IfcPolynomialCurve``
y = a x³ for x from −X to 0, ``SegmentStart`` = −L and ``SegmentLength`` = L
(the point reflection (x, y) → (−x, −y) maps it onto the forward graph
travelled backwards, so it is that curve turned by π, its curvature running
from the arc's to 0); ``StartRadiusOfCurvature`` the arc's, ``EndRadiusOfCurvature``
0.  A transition whose end curvatures are equal is refused (its leading term
would be infinite).

Cant
----
A Viennese bend's curvature depends on its cant.  When some Viennese bend
has a cant other than 0, the alignment nests an ``IfcAlignmentCant`` after
its other layouts (:func:`cant_layout`): its ``RailHeadDistance``, one
``IfcAlignmentCantSegment`` per horizontal element (the bend's cant, right
rail minus left rail, the lower rail at 0; elsewhere the cant the previous
bend ended with, ``CONSTANTCANT``) and the zero-length closing segment.  The
cant layout has no geometry of its own (no ``IfcSegmentedReferenceCurve``):
the horizontal geometry already holds the cant's effect on the curvature.
A route with a cant layout (``route.cant``) writes that layout instead, with
its ``IfcSegmentedReferenceCurve`` (:mod:`easement.io.ifc.cant`); the
Viennese bends' cant must then be the layout's.

A transition is written in the direction of travel: an exit transition
(travelled from its end back to its start) is first turned into the same
curve travelled forwards (:meth:`~easement.alignment.elements.Transition.forward`).
Radii are signed as IFC wants them (positive turning left, 0 for infinite).
``StartTag``/``EndTag`` carry the key point names (``TS``, ``SC``, ``PC``, …).

Vertical layout
---------------
The profile over the route's stations, clipped to them (a profile may start
before and end after the horizontal alignment): one ``CONSTANTGRADIENT``
segment per grade (geometry an ``IfcLine``), one ``PARABOLICARC`` segment
per parabola and per polynomial span (or piece) of each polynomial vertical
curve (geometry an ``IfcPolynomialCurve``), then a zero-length
``CONSTANTGRADIENT`` segment.  Distances along are measured from the start of
the horizontal alignment: ``StartDistAlong = station − start_station``.
The vertical geometry lives in the (distance along, height) plane; each
``IfcCurveSegment`` is placed at (distance along, height) with its tangent
:math:`(\cos\alpha, \sin\alpha)`, :math:`\alpha = \arctan g`, and its
``SegmentLength`` is the arc length of the graph in that plane,
:math:`\int\sqrt{1 + z'^2}\,ds` (what IfcOpenShell's own PI layout writes).

Why ``PARABOLICARC`` for the polynomial vertical curves:
``IfcAlignmentVerticalSegmentTypeEnum`` has CONSTANTGRADIENT, CIRCULARARC,
PARABOLICARC and CLOTHOID, no polynomial and no USERDEFINED.  A polynomial
vertical curve is, like the parabola, the graph of a polynomial
:math:`z(s)` over the distance along — the parabola is its degree-2 member —
and PARABOLICARC is the only vertical type whose geometry is an
``IfcPolynomialCurve``, so business logic and geometry stay in agreement
(buildingSMART rule ALA003).  The design parameters are the segment's exact
start point, length and end gradients; ``RadiusOfCurvature`` is
``HorizontalLength / (EndGradient − StartGradient)``, exactly the radius
:math:`1/z''` of a parabola, and for a polynomial span the radius of the
parabola with the same length and end gradients.  A reader that regenerates
geometry from the design parameters would build that parabola, which is not
the curve: the ``IfcPolynomialCurve`` is authoritative, and each segment's
``Description`` says so and gives the degree.

Transition codes
----------------
``IfcCurveSegment.Transition`` states the continuity with the next segment:

* horizontal joints between elements: the continuity the layout promises
  (:attr:`~easement.alignment.horizontal.HorizontalAlignment.joints`):
  G1 → ``CONTSAMEGRADIENT``, G2 and G3 → ``CONTSAMEGRADIENTSAMECURVATURE``
  (IFC has nothing above curvature);
* vertical joints: ``CONTINUOUS`` at a VPI without a curve whose grade
  changes, ``CONTSAMEGRADIENT`` where a parabola begins or ends (its
  curvature jumps), ``CONTSAMEGRADIENTSAMECURVATURE`` elsewhere (grades and
  polynomial curves meet with zero curvature);
* inside a transition or polynomial curve: as :func:`~easement.io.ifc.horizontal_segments`
  (one polynomial: same curvature; at a knot of multiplicity m of a degree-p
  spline, :math:`C^{p-m}`);
* the last segment before the closing one: ``…SAMECURVATURE`` if its end
  curvature is zero (within ``curvature_tolerance``), else ``CONTSAMEGRADIENT``;
  the closing segment is ``DISCONTINUOUS`` (express rule
  ``IfcCompositeCurve.CurveContinuous``: exactly one in an open curve).

Exact transitions
-----------------
The first ``IfcAlignmentSegment`` of each transition carries the property
set ``Easement_TransitionCurve`` (:meth:`~easement.io.ifc.IfcBuilder.curve_pset`):
the element's curve and placement bit for bit, its ``Element`` name
(``"element 3"``, as LandXML names it) and ``Reverse``;
:func:`easement.io.ifc.read_ifc` reads any of them by that name.

Representations and stationing
------------------------------
Horizontal only: ``Axis``/``Curve2D`` with the ``IfcCompositeCurve``.  With
a profile (IFC 4.3 concept template 4.1.7.1.1.1): ``FootPrint``/``Curve2D``
with the ``IfcCompositeCurve`` and ``Axis``/``Curve3D`` with the
``IfcGradientCurve`` whose ``BaseCurve`` it is.  The start station is an
``IfcReferent`` (``PredefinedType`` ``STATION``) at distance along 0 on the
composite curve (``IfcLinearPlacement``, with the start point as its
Cartesian position), nested in the alignment, with ``Pset_Stationing.Station``
(:meth:`~easement.io.ifc.IfcBuilder.station_referent`, as a single transition's).
"""

from __future__ import annotations

import math
import os
from typing import NamedTuple

import numpy as np

from ...alignment.elements import CircularArc, FamilyTransition, Line, Transition
from ...checks import positive
from ...errors import EasementError
from ...placement import PlacedCurve, Placement
from ..alignment_export import route_parts as _route_parts
from ..alignment_export import routes_of
from .curve import IfcBuilder, horizontal_segments
from .cant import CANT_GEOMETRY_NOTE, cant_layout_segments, geometry_refusal, reference_curve, write_cant
from .model import (CURVATURE_TOLERANCE, MAX_SEGMENT_LENGTH, PROJECT_NAME, check_tolerance, ifc_target, write_model,
                    writer_names, writer_doc)

__all__ = [
    "write_alignment_ifc",
    "horizontal_layout",
    "vertical_layout",
    "HorizontalLayoutSegment",
    "VerticalLayoutSegment",
    "CONTINUITY_CODES",
    "family_segments",
    "FamilyCurveSegment",
    "FAMILY_PARENTS",
    "cant_layout",
]

#: The transition code of each promised continuity of a horizontal joint.
CONTINUITY_CODES = {
    "G1": "CONTSAMEGRADIENT",
    "G2": "CONTSAMEGRADIENTSAMECURVATURE",
    "G3": "CONTSAMEGRADIENTSAMECURVATURE",
}
_SAME_CURVATURE = "CONTSAMEGRADIENTSAMECURVATURE"
_SAME_GRADIENT = "CONTSAMEGRADIENT"


def _layout_segment(name: str, own: list[tuple[str, object]]):
    """The fields of a layout's segment: ``element`` and ``kind``, the layout's ``own``, then what every segment has.

    One shape for :class:`HorizontalLayoutSegment` and :class:`VerticalLayoutSegment`:
    ``length`` (the ``IfcCurveSegment.SegmentLength``), ``coefficients`` (of
    the ``IfcPolynomialCurve``, or None), ``transition`` (the joint's
    ``IfcTransitionCode``), ``start_tag``, ``end_tag`` and ``description``.
    """
    return NamedTuple(name, [("element", int), ("kind", str), *own, ("length", float),
                             ("coefficients", np.ndarray | None), ("transition", str), ("start_tag", str | None),
                             ("end_tag", str | None), ("description", str)])


class HorizontalLayoutSegment(_layout_segment("HorizontalLayoutSegment", [
        ("start_point", np.ndarray), ("start_direction", float), ("start_radius", float), ("end_radius", float)])):
    """One ``IfcAlignmentHorizontalSegment`` and its ``IfcCurveSegment``.

    Attributes
    ----------
    element : int
        Index of the alignment element (``horizontal.elements``) it belongs to.
    kind : str
        ``PredefinedType``: ``'LINE'``, ``'CIRCULARARC'``, ``'CUBIC'`` (a polynomial span, or a
        cubic parabola), or a family transition's (``'CLOTHOID'``, ``'BLOSSCURVE'``, …:
        :attr:`easement.families.CurvatureLaw.ifc`).
    start_point : ndarray, shape (2,)
        (easting, northing) of the start, m.
    start_direction : float
        Tangent at the start, radians counter-clockwise from east, in [−π, π].
    start_radius, end_radius : float
        IFC's signed radii, m: positive turning left, 0 for infinite.
    length : float
        Arc length, m.
    coefficients : ndarray or None
        ``CUBIC``: :math:`c_0 … c_n` of the ``IfcPolynomialCurve`` (as
        :class:`~easement.io.ifc.HorizontalSegment`; a cubic parabola's (0, 0, 0, a));
        else ``None`` (a family's spiral terms: :func:`family_segments`).
    transition : str
        ``IfcTransitionCode`` of the joint at its end.
    start_tag, end_tag : str or None
        Key point names at the ends of the element, on its first and last segment.
    description : str
    """

    __slots__ = ()


class VerticalLayoutSegment(_layout_segment("VerticalLayoutSegment", [
        ("start_dist_along", float), ("horizontal_length", float), ("start_height", float),
        ("start_gradient", float), ("end_gradient", float), ("radius", float | None)])):
    """One ``IfcAlignmentVerticalSegment`` and its ``IfcCurveSegment`` (in the distance-along–height plane).

    Attributes
    ----------
    element : int
        Index of the profile element (``profile.elements``) it belongs to.
    kind : str
        ``'CONSTANTGRADIENT'`` or ``'PARABOLICARC'``.
    start_dist_along, horizontal_length : float
        Distance along the horizontal alignment from its start, and length
        over it, m.
    start_height : float
        Elevation at the start, m.
    start_gradient, end_gradient : float
        Grades dz/ds (fractions).
    radius : float or None
        ``RadiusOfCurvature``, m, ``PARABOLICARC`` only:
        ``horizontal_length / (end_gradient − start_gradient)`` (positive in a sag).
    length : float
        Arc length of the graph in the (distance along, height) plane, m:
        the ``IfcCurveSegment.SegmentLength``.
    coefficients : ndarray or None
        ``PARABOLICARC``: :math:`c_0 … c_n` of :math:`z = \\sum_j c_j u^j`,
        u the horizontal distance from the segment's start (m), heights from
        the curve's BVC datum; ``None`` for a grade.
    transition : str
        ``IfcTransitionCode`` of the joint at its end.
    start_tag, end_tag : str or None
    description : str
    """

    __slots__ = ()

    @property
    def start_direction(self) -> float:
        """Angle of the tangent at the start in the (distance along, height) plane, radians: atan(start_gradient)."""
        return math.atan(self.start_gradient)


# --------------------------------------------------------------- checking
def _reduce(angle: float) -> float:
    """An angle in radians reduced to [−π, π] (as ``atan2`` gives it)."""
    return math.atan2(math.sin(angle), math.cos(angle))


# ------------------------------------------------------- family transitions
#: The terms of IFC 4.3's polynomial spirals, by power of the arc length (``IfcSeventhOrderPolynomialSpiral``'s names).
_TERMS = ("ConstantTerm", "LinearTerm", "QuadraticTerm", "CubicTerm", "QuarticTerm", "QuinticTerm", "SexticTerm",
          "SepticTerm")
#: The IFC parent curve of each family's geometry.
FAMILY_PARENTS = {
    "clothoid": "IfcClothoid",
    "bloss": "IfcThirdOrderPolynomialSpiral",
    "helmert": "IfcSecondOrderPolynomialSpiral",
    "cosine": "IfcCosineSpiral",
    "sine": "IfcSineSpiral",
    "viennese-bend": "IfcSeventhOrderPolynomialSpiral",
    "cubic-parabola": "IfcPolynomialCurve",
    "cubic-parabola-tangent": "IfcPolynomialCurve",
}


class FamilyCurveSegment(NamedTuple):
    """One ``IfcCurveSegment`` of a family transition: its parent curve and how it is cut and placed.

    Attributes
    ----------
    parent : str
        The parent curve's entity (:data:`FAMILY_PARENTS`), placed at the origin along +x.
    terms : dict
        Its attributes besides ``Position``: the spirals' terms (m; ``None`` for a term left out, i.e.
        zero), the clothoid's ``ClothoidConstant`` (m), the polynomial curve's ``CoefficientsX`` and
        ``CoefficientsY``.
    start_point : ndarray, shape (2,)
        (easting, northing) of the segment's start, m: the ``Placement`` location.
    start_direction : float
        The tangent there, radians counter-clockwise from east, in [−π, π].
    segment_start : float
        ``SegmentStart``: the parent curve's arc length (m) where the segment begins.
    length : float
        ``SegmentLength``, m along the curve.
    """

    parent: str
    terms: dict
    start_point: np.ndarray
    start_direction: float
    segment_start: float
    length: float


def _term(a: float, n: int, length: float) -> float | None:
    r"""IFC's term :math:`A_n` of the power n whose part of the curvature is :math:`a\,(s/L)^n / L`.

    IFC 4.3's polynomial spirals add :math:`\operatorname{sign}(A_n)\, s^n / |A_n|^{n+1}`
    per term, so :math:`A_n = L\,|a|^{-1/(n+1)} \operatorname{sign}(a)`; ``None`` (the term left out) for a = 0.
    """
    if a == 0.0:
        return None
    return math.copysign(length * abs(a) ** (-1.0 / (n + 1)), a)


def _polynomial_terms(coefficients, length: float, leading: int) -> dict:
    """``{ConstantTerm: …, …}`` of :math:`L\\kappa = \\sum_n a_n (s/L)^n` up to the power ``leading`` (required)."""
    terms = {_TERMS[n]: _term(float(a), n, length) for n, a in enumerate(coefficients)}
    return {name: terms.get(name) for name in _TERMS[:leading + 1]}




def family_segments(spiral, curvature_tolerance: float = CURVATURE_TOLERANCE) -> tuple[FamilyCurveSegment, ...]:
    r"""The ``IfcCurveSegment`` geometry of a family transition (:class:`easement.families.Spiral`), in IFC 4.3's terms.

    With :math:`t = s/L`, :math:`\Delta\kappa = \kappa_1 - \kappa_0` and the curvature law
    :math:`L\kappa(s) = \sum_n a_n t^n`, IFC 4.3's polynomial spirals
    (``IfcSecondOrderPolynomialSpiral``, ``IfcThirdOrderPolynomialSpiral``,
    ``IfcSeventhOrderPolynomialSpiral``: 8.9.3.60, 8.9.3.63) add
    :math:`\operatorname{sign}(A_n)\,s^n/|A_n|^{n+1}` per term, so
    :math:`A_n = L|a_n|^{-1/(n+1)}\operatorname{sign}(a_n)` (a zero term is left out);
    the parent curve's arc length starts at the segment's start (``SegmentStart`` 0) but for the clothoid:

    clothoid
        ``IfcClothoid`` (8.9.3.19), :math:`\kappa = s/(A|A|)` from its inflection
        point: ``ClothoidConstant``
        :math:`A = \operatorname{sign}(\Delta\kappa)\sqrt{L/|\Delta\kappa|}`,
        ``SegmentStart`` :math:`\kappa_0 L/\Delta\kappa`.
    bloss
        ``IfcThirdOrderPolynomialSpiral``:
        :math:`a = (\kappa_0 L, 0, 3\Delta\kappa L, -2\Delta\kappa L)`.
    helmert
        Two ``IfcSecondOrderPolynomialSpiral``, each ``SegmentLength`` L/2: the
        first half :math:`a = (\kappa_0 L, 0, 2\Delta\kappa L)`; the second placed
        at the middle (point and tangent of the law there), its own arc length u
        from 0, :math:`\tau = u/L`:
        :math:`L\kappa = (\kappa_0 + \Delta\kappa/2)L + 2\Delta\kappa L\,\tau - 2\Delta\kappa L\,\tau^2`.
    cosine
        ``IfcCosineSpiral`` (8.9.3.24), :math:`\kappa = 1/A_0 + \cos(\pi s/L)/A_1`
        with L the segment's length: ``ConstantTerm``
        :math:`A_0 = 1/(\kappa_0 + \Delta\kappa/2)`, ``CosineTerm``
        :math:`A_1 = -2/\Delta\kappa`.
    sine
        ``IfcSineSpiral``,
        :math:`\kappa = 1/A_0 + s/(A_1|A_1|) + \sin(2\pi s/L)/A_2`:
        :math:`A_0 = 1/\kappa_0`,
        :math:`A_1 = \operatorname{sign}(\Delta\kappa)\sqrt{L/|\Delta\kappa|}`,
        ``SineTerm`` :math:`A_2 = -2\pi/\Delta\kappa`.
    viennese-bend
        ``IfcSeventhOrderPolynomialSpiral``:
        :math:`L\kappa = \kappa_0 L + \Delta\kappa L(35t^4 - 84t^5 + 70t^6 - 20t^7) - (c/L) f''(t)`,
        :math:`f'' = 420(t^2 - 4t^3 + 5t^4 - 2t^5)`, :math:`c = h\Delta\psi`
        (:attr:`easement.families.Spiral.cant_term`).
    cubic-parabola, cubic-parabola-tangent
        ``IfcPolynomialCurve``, ``CoefficientsX`` (0, 1), ``CoefficientsY``
        (0, 0, 0, a): :math:`y = a x^3` from x = 0, ``SegmentLength`` L along it.

    The same mapping as IfcOpenShell's ``ifcopenshell.api.alignment`` but
    for Helmert's second half, which IfcOpenShell puts on a parent curve
    moved so that it is cut from ``SegmentStart`` L/2; its file misses the
    law by 9.3e-5 m and 6.4e-3 m at the ends (``tests/io/ifc/test_read.py``).
    IFC 4.3's concept template 4.2.2.2.6 *Helmert Transition Segment* (marked
    as under development) parametrises the halves by the bearing angle,
    against ``IfcCurveSegment``'s lengths; it is not followed.

    Parameters
    ----------
    spiral : easement.families.Spiral
    curvature_tolerance : float
        1/m: a curvature change at most this large cannot be written (the leading term would be infinite).

    Returns
    -------
    tuple of FamilyCurveSegment
        One, two for Helmert's halves.

    Raises
    ------
    EasementError
        Not a Spiral, or κ0 = κ1 (within ``curvature_tolerance``).

    >>> from easement.families import Spiral
    >>> (seg,) = family_segments(Spiral("clothoid", 100.0, 0.0, -1 / 300))
    >>> seg.parent, round(seg.terms["ClothoidConstant"], 6), seg.segment_start, seg.length
    ('IfcClothoid', -173.205081, 0.0, 100.0)
    >>> [s.length for s in family_segments(Spiral("helmert", 80.0, 1 / 300, 0.0))]
    [40.0, 40.0]
    """
    from ...families import GraphLaw, Spiral
    from ...kernels.spiral import cubic_parabola_coefficient

    if not isinstance(spiral, Spiral):
        raise EasementError(f"spiral is a {type(spiral).__name__}, not an easement.families.Spiral", field="spiral")
    tolerance = check_tolerance(curvature_tolerance)
    length, k0, k1 = spiral.length, spiral.start_curvature, spiral.end_curvature
    dk = k1 - k0
    start = np.array(spiral.start, dtype=float)
    direction = _reduce(spiral.start_direction)
    family = spiral.family
    parent = FAMILY_PARENTS[family]
    if isinstance(spiral.law, GraphLaw):
        # The exit (from the arc, reversed) is the negative branch of its forward graph's own cubic, x from -X to
        # 0, travelled with increasing x: the point reflection (x, y) -> (-x, -y) maps it onto the forward graph
        # travelled backwards, so it is the same curve turned by pi; SegmentStart -L, SegmentLength L.
        forward = spiral.forward
        x = forward.end_abscissa if spiral.law.measured_along == "tangent" else length
        a = cubic_parabola_coefficient(1.0 / forward.end_curvature, x)
        return (FamilyCurveSegment(parent, {"CoefficientsX": (0.0, 1.0), "CoefficientsY": (0.0, 0.0, 0.0, a)},
                                   start, direction, -length if spiral.reversed else 0.0, length),)
    if abs(dk) <= tolerance:
        raise EasementError(f"a {family} transition from curvature {k0!r} to {k1!r} 1/m changes its curvature by "
                            f"at most curvature_tolerance = {tolerance!r} 1/m: IFC's {parent} cannot state it "
                            "(its leading term would be infinite); give different end radii",
                            field="end_curvature", value=k1)
    L = length
    if family == "clothoid":
        constant = math.copysign(math.sqrt(L / abs(dk)), dk)
        return (FamilyCurveSegment(parent, {"ClothoidConstant": constant}, start, direction, k0 * L / dk + 0.0, L),)
    if family == "bloss":
        return (FamilyCurveSegment(parent, _polynomial_terms((k0 * L, 0.0, 3 * dk * L, -2 * dk * L), L, 3),
                                   start, direction, 0.0, L),)
    if family == "viennese-bend":
        c = 420.0 * spiral.cant_term / L
        a = (k0 * L, 0.0, -c, 4 * c, 35 * dk * L - 5 * c, -84 * dk * L + 2 * c, 70 * dk * L, -20 * dk * L)
        return (FamilyCurveSegment(parent, _polynomial_terms(a, L, 7), start, direction, 0.0, L),)
    if family == "cosine":
        mean = k0 + dk / 2.0
        terms = {"CosineTerm": -2.0 / dk, "ConstantTerm": None if mean == 0.0 else 1.0 / mean}
        return (FamilyCurveSegment(parent, terms, start, direction, 0.0, L),)
    if family == "sine":
        terms = {"SineTerm": -2.0 * math.pi / dk, "LinearTerm": _term(dk * L, 1, L),
                 "ConstantTerm": _term(k0 * L, 0, L)}
        return (FamilyCurveSegment(parent, terms, start, direction, 0.0, L),)
    if family == "helmert":
        half = L / 2.0
        first = FamilyCurveSegment(parent, _polynomial_terms((k0 * L, 0.0, 2 * dk * L), L, 2), start, direction,
                                   0.0, half)
        middle = np.asarray(spiral.position(half), dtype=float)
        second = FamilyCurveSegment(parent, _polynomial_terms(((k0 + dk / 2.0) * L, 2 * dk * L, -2 * dk * L), L, 2),
                                    middle, _reduce(float(spiral.direction(half))), 0.0, half)
        return first, second
    raise EasementError(f"family = {family!r} has no IFC geometry here", field="family", value=family)


# ------------------------------------------------------------ horizontal
def horizontal_layout(horizontal, max_segment_length: float | None = MAX_SEGMENT_LENGTH,
                      curvature_tolerance: float = CURVATURE_TOLERANCE) -> list[HorizontalLayoutSegment]:
    """The horizontal alignment as IFC horizontal segments, without the zero-length closing one.

    Parameters
    ----------
    horizontal : HorizontalAlignment
    max_segment_length : float or None
        Longest ``CUBIC`` segment, m of arc length (polynomial spans longer
        than this are written as equal pieces; see
        :func:`~easement.io.ifc.horizontal_segments`); ``None``: one per span.
    curvature_tolerance : float
        1/m: curvatures at most this large count as zero (radius 0, infinite).

    Returns
    -------
    list of HorizontalLayoutSegment
        In the direction of travel; the segments of element k precede those of k + 1.
    """
    if not hasattr(horizontal, "elements") or not hasattr(horizontal, "joints"):
        raise EasementError(f"horizontal is a {type(horizontal).__name__}, not a HorizontalAlignment")
    if max_segment_length is not None:
        max_segment_length = positive("max_segment_length", max_segment_length, "m")
    tolerance = check_tolerance(curvature_tolerance)
    elements = horizontal.elements
    out: list[HorizontalLayoutSegment] = []
    for k, row in enumerate(elements):
        g = row.geometry
        if k + 1 < len(elements):
            code = CONTINUITY_CODES[horizontal.joints[k].continuity]
        else:
            code = _SAME_CURVATURE if abs(g.end_curvature) <= tolerance else _SAME_GRADIENT
        where = f"element {k} ({row.kind} {row.start_label}-{row.end_label})"
        if isinstance(g, Line):
            out.append(HorizontalLayoutSegment(
                k, "LINE", np.array(g.start_point), _reduce(g.direction_rad), 0.0, 0.0, g.length, None, code,
                row.start_label, row.end_label, f"{where}: straight line"))
        elif isinstance(g, CircularArc):
            radius = 1.0 / g.curvature_per_m
            out.append(HorizontalLayoutSegment(
                k, "CIRCULARARC", np.array(g.start_point), _reduce(g.direction_rad), radius, radius, g.length, None,
                code, row.start_label, row.end_label,
                f"{where}: circular arc of radius {abs(radius)!r} m turning {'left' if radius > 0 else 'right'}"))
        elif isinstance(g, Transition):
            forward = g.forward()
            curve = forward.curve
            pieces = horizontal_segments(forward.placed, max_segment_length, tolerance)
            for i, seg in enumerate(pieces):
                last = i + 1 == len(pieces)
                out.append(HorizontalLayoutSegment(
                    k, "CUBIC", np.array(seg.start_point), seg.start_direction, seg.start_radius, seg.end_radius,
                    seg.length, np.array(seg.coefficients), code if last else seg.transition,
                    row.start_label if i == 0 else None, row.end_label if last else None,
                    f"{where}: span {seg.span + 1} of {curve.breakpoints.size - 1} of a nonparametric "
                    f"{'Bezier' if curve.form == 'bezier' else 'B-spline'} transition of degree {curve.degree}, "
                    f"x = {seg.x_start!r} to {seg.x_end!r} m; CUBIC stands for a general polynomial here: the "
                    f"exact shape is the IfcPolynomialCurve of the geometry"))
        elif isinstance(g, FamilyTransition):
            out.append(_family_layout(k, g, code, row, where, tolerance))
        else:
            raise EasementError(f"horizontal element {k} is a {type(g).__name__}; expected a line, an arc or a "
                                "transition")
    return out


def _family_layout(k: int, g: FamilyTransition, code: str, row, where: str, tolerance: float):
    """The one ``IfcAlignmentHorizontalSegment`` of a family transition (its geometry: :func:`family_segments`)."""
    from ...families import FAMILIES, GraphLaw

    spiral = g.spiral
    law = FAMILIES[spiral.family]

    def radius(kappa: float) -> float:
        return 0.0 if abs(kappa) <= tolerance else 1.0 / kappa

    r0, r1 = radius(spiral.start_curvature), radius(spiral.end_curvature)
    coefficients = None
    what = f"{spiral.family} transition ({law.formula})"
    if isinstance(law, GraphLaw):
        (seg,) = family_segments(spiral, tolerance)
        coefficients = np.array(seg.terms["CoefficientsY"])
        if spiral.reversed:
            what += (", the exit from the arc: the negative branch x in [-X, 0] of the cubic (SegmentStart -L), "
                     "the forward graph travelled back turned by pi")
        if law.measured_along == "tangent":
            # IFC's CUBIC is y = x^3/(6 R L), L along the curve: the radius that gives the same polynomial
            # (at the arc's end: the end of an entry, the start of an exit, whose sign is the opposite of a's).
            nominal = spiral.forward.end_curvature
            radius_cubic = 1.0 / (6.0 * coefficients[3] * spiral.length)
            if spiral.reversed:
                r0 = -radius_cubic
            else:
                r1 = radius_cubic
            what += (f", nominal radius {abs(1.0 / nominal)!r} m over the tangent length "
                     f"{spiral.forward.end_abscissa!r} m; written as IFC's CUBIC (L along the curve) of radius "
                     f"{abs(radius_cubic)!r} m, the same polynomial y = x^3/(6 R L)")
    else:
        family_segments(spiral, tolerance)  # refuses what IFC cannot state, before the file is begun
    if spiral.family == "viennese-bend":
        what += (f", cant {spiral.cant[0]!r} to {spiral.cant[1]!r} m over rail heads {spiral.rail_head_distance!r} m"
                 f" apart, centre of gravity {spiral.centre_of_gravity_height!r} m above the track")
    return HorizontalLayoutSegment(
        k, law.ifc, np.array(spiral.start, dtype=float), _reduce(spiral.start_direction), r0, r1, g.length,
        coefficients, code, row.start_label, row.end_label, f"{where}: {what}")


# -------------------------------------------------------------- vertical
def _vertical_code(a, b, grade_tolerance: float) -> str:
    """Promised continuity where profile element ``a`` ends and ``b`` begins."""
    if a.kind == "grade" and b.kind == "grade" and abs(a.grade_end - b.grade_start) > grade_tolerance:
        return "CONTINUOUS"  # a VPI without a curve: the grade breaks
    if a.kind == "parabola" or b.kind == "parabola":
        return _SAME_GRADIENT  # a parabola's curvature A/L starts and stops abruptly
    return _SAME_CURVATURE


def vertical_layout(route, max_segment_length: float | None = MAX_SEGMENT_LENGTH,
                    curvature_tolerance: float = CURVATURE_TOLERANCE) -> list[VerticalLayoutSegment]:
    """The route's profile over its stations as IFC vertical segments, without the zero-length closing one.

    Parameters
    ----------
    route : Route
        With a profile (else an empty list is returned).
    max_segment_length : float or None
        Longest ``PARABOLICARC`` segment of a polynomial curve, m along the
        curve; ``None``: one per polynomial span.
    curvature_tolerance : float
        1/m: an end curvature at most this large counts as zero (for the
        transition code before the closing segment).

    Returns
    -------
    list of VerticalLayoutSegment
        From the start to the end station of the horizontal alignment; a
        profile element partly outside is clipped to it.
    """
    horizontal, profile, _ = _route_parts(route)
    if profile is None:
        return []
    if max_segment_length is not None:
        max_segment_length = positive("max_segment_length", max_segment_length, "m")
    tolerance = check_tolerance(curvature_tolerance)
    lo, hi = horizontal.start_station, horizontal.end_station
    if profile.start > lo or profile.end < hi:
        raise EasementError(
            f"the profile ({profile.start!r} to {profile.end!r} m) does not cover the horizontal alignment "
            f"({lo!r} to {hi!r} m)"
        )
    elements = [(n, e) for n, e in enumerate(profile.elements) if e.end > lo and e.start < hi]
    out: list[VerticalLayoutSegment] = []
    for position, (n, e) in enumerate(elements):
        a, b = max(e.start, lo), min(e.end, hi)
        if position + 1 < len(elements):
            code = _vertical_code(e, elements[position + 1][1], profile.grade_tolerance)
        else:
            code = None  # decided from the end curvature below
        if e.curve is None:
            g = e.grade_start
            z = e.elevation_start + g * (a - e.start)
            out.append(VerticalLayoutSegment(  # a grade ends with zero curvature
                n, "CONSTANTGRADIENT", a - lo, b - a, z, g, g, None, (b - a) * math.hypot(1.0, g), None,
                code or _SAME_CURVATURE,
                None, None,
                f"profile element {n}: grade of {100 * g!r} % from VPI {e.vpi}"))
            continue
        vc = e.curve
        curve = vc.curve
        domain = (a - vc.bvc, b - vc.bvc)
        domain = (max(domain[0], 0.0), min(domain[1], curve.delta))
        whole = domain == (0.0, curve.delta)
        placed = PlacedCurve(curve, Placement(vc.bvc, vc.datum, 90.0), f"vertical curve at VPI {vc.vpi}")
        pieces = horizontal_segments(placed, max_segment_length if vc.kind == "polynomial" else None, tolerance,
                                     domain=None if whole else domain)
        for i, seg in enumerate(pieces):
            last = i + 1 == len(pieces)
            poly = np.polynomial.Polynomial(seg.coefficients)
            width = seg.x_end - seg.x_start
            g0, g1 = float(seg.coefficients[1]), float(poly.deriv(1)(width))
            if last:
                transition = code or (_SAME_CURVATURE if seg.end_radius == 0.0 else _SAME_GRADIENT)
            else:
                transition = seg.transition
            if vc.kind == "parabola":
                what = f"parabolic vertical curve (K = {vc.k!r} m per %)"
            else:
                what = (f"polynomial vertical curve, nonparametric {'Bezier' if curve.form == 'bezier' else 'B-spline'}"
                        f" of degree {curve.degree}, span {seg.span + 1} of {curve.breakpoints.size - 1}, x = "
                        f"{seg.x_start!r} to {seg.x_end!r} m from the BVC; PARABOLICARC stands for a general "
                        f"polynomial here: the exact shape is the IfcPolynomialCurve of the geometry")
            out.append(VerticalLayoutSegment(
                n, "PARABOLICARC", float(seg.start_point[0]) - lo, width, float(seg.start_point[1]), g0, g1,
                width / (g1 - g0) if g1 != g0 else None, seg.length, np.array(seg.coefficients), transition,
                "BVC" if i == 0 and seg.x_start == 0.0 else None,
                "EVC" if last and seg.x_end == curve.delta else None,
                f"profile element {n}: {what} at VPI {vc.vpi}"))
    return out


def cant_layout(horizontal) -> tuple[float | None, list[tuple]]:
    """The cant layout that states the Viennese bends' cant: ``(rail head distance, segments)``.

    IFC 4.3 gives a ``VIENNESEBEND``'s cant (which couples its curvature to
    ``GravityCenterLineHeight``) in the ``IfcAlignmentCant`` layout, not in
    the horizontal segment.  When some Viennese bend has a cant other than 0,
    the layout runs along the whole alignment, one ``IfcAlignmentCantSegment``
    per horizontal element: a bend's own cant (``VIENNESEBEND``, or
    ``CONSTANTCANT`` if its ends are equal), elsewhere ``CONSTANTCANT`` at the
    cant the previous bend ended with (0 before the first).  Otherwise there
    is no cant layout: ``(None, [])``.

    Returns
    -------
    rail_head_distance : float or None
        m, the bends' :attr:`~easement.families.Spiral.rail_head_distance` (``IfcAlignmentCant.RailHeadDistance``).
    segments : list of (element, start_dist_along, horizontal_length, start_cant, end_cant, kind)
        Cants in m, right rail minus left rail (positive banking a left-hand curve).

    Raises
    ------
    EasementError
        Viennese bends with cant and different rail head distances (one cant layout has one).
    """
    bends = [(k, e.geometry.spiral) for k, e in enumerate(horizontal.elements)
             if isinstance(e.geometry, FamilyTransition) and e.geometry.family == "viennese-bend"]
    canted = [(k, sp) for k, sp in bends if sp.cant != (0.0, 0.0)]
    if not canted:
        return None, []
    rail = canted[0][1].rail_head_distance
    for k, sp in bends:
        if sp.rail_head_distance != rail:
            raise EasementError(f"element[{k}].rail_head_distance = {sp.rail_head_distance!r} m differs from "
                                f"element[{canted[0][0]}]'s {rail!r} m; IFC's IfcAlignmentCant has one "
                                "RailHeadDistance: give the Viennese bends the same",
                                field=f"element[{k}].rail_head_distance", value=sp.rail_head_distance)
    out, carried = [], 0.0
    for k, e in enumerate(horizontal.elements):
        along = e.start_station - horizontal.start_station
        g = e.geometry
        if isinstance(g, FamilyTransition) and g.family == "viennese-bend":
            d0, d1 = g.spiral.cant
            out.append((k, along, e.length, d0, d1, "VIENNESEBEND" if d0 != d1 else "CONSTANTCANT"))
            carried = d1
        else:
            out.append((k, along, e.length, carried, carried, "CONSTANTCANT"))
    return rail, out


# ---------------------------------------------------------------- writing
@writer_doc("route")
def write_alignment_ifc(
    path: str | os.PathLike,
    route,
    *,
    project_name: str = PROJECT_NAME,
    alignment_name: str | None = None,
    crs_name: str | None = None,
    max_segment_length: float | None = MAX_SEGMENT_LENGTH,
    curvature_tolerance: float = CURVATURE_TOLERANCE,
) -> None:
    """Write a route (or several) to an IFC 4.3 file: ``IfcAlignment`` with its horizontal and vertical layouts, exact.

    See the module documentation for what the file holds.

    Parameters
    ----------
    {path}
    route : Route or sequence of Route
        ``route.horizontal`` (a :class:`~easement.alignment.horizontal.HorizontalAlignment`),
        ``route.profile`` (a :class:`~easement.alignment.vertical.VerticalProfile` or
        ``None``) and ``route.name``.  Several routes (a list or tuple) are
        one ``IfcAlignment`` each, in that order, named by their
        ``route.name``, in one project and site; ``alignment_name`` is then
        refused (it would name them all alike).
    {writer options}

    Raises
    ------
    EasementError
        Bad arguments, ifcopenshell missing, or the file cannot be written;
        the target is then untouched.
    """
    routes = routes_of(route)
    if len(routes) > 1 and alignment_name is not None:
        raise EasementError(f"alignment_name = {alignment_name!r} names one alignment, and {len(routes)} routes are "
                            "given: each IfcAlignment takes its route.name; leave alignment_name out",
                            field="alignment_name", value=alignment_name)
    target = ifc_target(path)
    parts = []
    for one in routes:
        horizontal, profile, name = _route_parts(one)
        project_name, named, crs_name = writer_names(project_name, alignment_name, crs_name, ("route.name", name))
        plan = horizontal_layout(horizontal, max_segment_length, curvature_tolerance)
        levels = vertical_layout(one, max_segment_length, curvature_tolerance)
        cant = cant_layout_segments(one)  # the route's cant (io/ifc/cant.py), refused before the file is begun
        if cant is None:
            cant_layout(horizontal)  # refuses what one cant layout cannot state, before the file is begun
        parts.append((horizontal, profile, plan, levels, named, cant))

    def build(ifcopenshell):
        b = IfcBuilder(ifcopenshell, target.name, project_name, crs_name)
        b.finish(*(_alignment(b, *part[:5], curvature_tolerance, cant=part[5]) for part in parts))
        return b.file

    write_model(path, target, build)


def _family_curve_segment(b, piece: FamilyCurveSegment, transition: str):
    """The ``IfcCurveSegment`` of one :class:`FamilyCurveSegment` (its parent curve at the origin along +x)."""
    f = b.file
    position = f.create_entity("IfcAxis2Placement2D", Location=b.point2((0.0, 0.0)))
    if piece.parent == "IfcPolynomialCurve":
        parent = f.create_entity(piece.parent, Position=position,
                                 **{k: tuple(float(c) for c in v) for k, v in piece.terms.items()})
    else:
        parent = f.create_entity(piece.parent, Position=position,
                                 **{k: float(v) for k, v in piece.terms.items() if v is not None})
    return b.curve_segment(parent, piece.start_point, piece.start_direction, piece.segment_start, piece.length,
                           transition)


def _alignment(b, horizontal, profile, plan, levels, alignment_name, curvature_tolerance=CURVATURE_TOLERANCE,
               cant=None):
    """Add the ``IfcAlignment`` of one route's layouts ``plan`` and ``levels`` to the builder's file; return it.

    Everything but its aggregation to the project and the site (:meth:`IfcBuilder.finish`, once for all).
    """
    f = b.file
    kinds = [e.kind for e in horizontal.elements]
    families = [e.geometry.family for e in horizontal.elements if isinstance(e.geometry, FamilyTransition)]
    polynomials = kinds.count("transition") - len(families)
    counted = f"{polynomials} polynomial transitions"
    if families:
        counted += f", {len(families)} transitions of the families {', '.join(dict.fromkeys(families))}"
    description = (
        f"{len(horizontal.elements)} horizontal elements ({kinds.count('line')} lines, {kinds.count('arc')} arcs, "
        f"{counted}) in {len(plan)} segments, stations "
        f"{horizontal.start_station!r} to {horizontal.end_station!r} m"
    )
    if profile is not None:
        description += f"; vertical profile of {len(profile.curves)} vertical curves in {len(levels)} segments"
    refusal = None if cant is None else geometry_refusal(cant[1], cant[2], profile)  # io/ifc/cant.py
    if cant is not None:
        description += f"; cant layout of {len(cant[2])} segments" + (CANT_GEOMETRY_NOTE.format(why=refusal)
                                                                       if refusal else "")
    alignment = b.root("IfcAlignment", Name=alignment_name, Description=description,
                       ObjectPlacement=b.absolute_placement())

    # Horizontal: business logic and geometry, segment by segment, then the closing segment.
    layout_h = b.root("IfcAlignmentHorizontal", Name=f"{alignment_name} horizontal")
    curves, logic, described = [], [], set()
    for i, seg in enumerate(plan):
        family = horizontal.geometry[seg.element]
        family = family.spiral if isinstance(family, FamilyTransition) else None
        if seg.kind == "LINE":
            pieces = [b.line_segment(seg.start_point, seg.start_direction, seg.length, seg.transition)]
        elif seg.kind == "CIRCULARARC":
            circle = f.create_entity("IfcCircle", Position=f.create_entity(
                "IfcAxis2Placement2D", Location=b.point2((0.0, 0.0))), Radius=abs(seg.start_radius))
            # IfcOpenShell's convention: SegmentStart 0, SegmentLength signed (negative: clockwise).
            pieces = [b.curve_segment(circle, seg.start_point, seg.start_direction, 0.0,
                                      math.copysign(seg.length, seg.start_radius), seg.transition)]
        elif family is not None:  # its IFC parent curve; Helmert's two halves meet with the same curvature
            pieces = [_family_curve_segment(b, piece, _SAME_CURVATURE)
                      for piece in family_segments(family, curvature_tolerance)]
            pieces[-1].Transition = seg.transition
        else:
            pieces = [b.polynomial_segment(seg.start_point, seg.start_direction, seg.length, seg.coefficients,
                                           seg.transition)]
        curves.extend(pieces)
        geometry = pieces[0]
        # IfcPositiveLengthMeasure: left out for 0 (no coupling to the cant)
        gravity = family.centre_of_gravity_height if seg.kind == "VIENNESEBEND" else None
        gravity = gravity or None
        logic.append(b.root("IfcAlignmentSegment", Name=f"horizontal segment {i + 1} of {len(plan)}",
                            Description=seg.description,
                            DesignParameters=f.create_entity(
                                "IfcAlignmentHorizontalSegment", StartTag=seg.start_tag, EndTag=seg.end_tag,
                                StartPoint=geometry.Placement.Location, StartDirection=seg.start_direction,
                                StartRadiusOfCurvature=seg.start_radius, EndRadiusOfCurvature=seg.end_radius,
                                SegmentLength=seg.length, GravityCenterLineHeight=gravity,
                                PredefinedType=seg.kind)))
        if seg.kind == "CUBIC" and family is None and seg.element not in described:  # the exact data, first segment
            described.add(seg.element)
            element = horizontal.geometry[seg.element]
            b.curve_pset(logic[-1], element.placed, element=f"element {seg.element}", reverse=element.reverse)
    end = horizontal.geometry[-1]
    end_direction = _reduce(end.end_direction)
    closing = b.line_segment(end.end_point, end_direction, 0.0, "DISCONTINUOUS")
    curves.append(closing)
    logic.append(b.root("IfcAlignmentSegment", Name="end", Description="zero-length segment closing the "
                        "horizontal layout (IFC 4.3)", DesignParameters=f.create_entity(
                            "IfcAlignmentHorizontalSegment", StartTag="POE", StartPoint=closing.Placement.Location,
                            StartDirection=end_direction, StartRadiusOfCurvature=0.0, EndRadiusOfCurvature=0.0,
                            SegmentLength=0.0, PredefinedType="LINE")))
    composite = f.create_entity("IfcCompositeCurve", Segments=tuple(curves), SelfIntersect=False)
    layouts = [layout_h]
    nests = [(layout_h, logic)]

    if profile is None:
        representations = [f.create_entity("IfcShapeRepresentation", ContextOfItems=b.axis_context,
                                           RepresentationIdentifier="Axis", RepresentationType="Curve2D",
                                           Items=(composite,))]
    else:
        layout_v = b.root("IfcAlignmentVertical", Name=f"{alignment_name} vertical")
        vcurves, vlogic = [], []
        for i, seg in enumerate(levels):
            start = (seg.start_dist_along, seg.start_height)
            if seg.kind == "CONSTANTGRADIENT":
                geometry = b.line_segment(start, seg.start_direction, seg.length, seg.transition)
            else:
                geometry = b.polynomial_segment(start, seg.start_direction, seg.length, seg.coefficients,
                                                seg.transition)
            vcurves.append(geometry)
            vlogic.append(b.root("IfcAlignmentSegment", Name=f"vertical segment {i + 1} of {len(levels)}",
                                 Description=seg.description, DesignParameters=f.create_entity(
                                     "IfcAlignmentVerticalSegment", StartTag=seg.start_tag, EndTag=seg.end_tag,
                                     StartDistAlong=seg.start_dist_along, HorizontalLength=seg.horizontal_length,
                                     StartHeight=seg.start_height, StartGradient=seg.start_gradient,
                                     EndGradient=seg.end_gradient, RadiusOfCurvature=seg.radius,
                                     PredefinedType=seg.kind)))
        last = levels[-1]
        end_along = last.start_dist_along + last.horizontal_length
        end_height = float(profile.elevation(horizontal.end_station))
        grade = last.end_gradient
        closing_v = b.line_segment((end_along, end_height), math.atan(grade), 0.0, "DISCONTINUOUS")
        vcurves.append(closing_v)
        vlogic.append(b.root("IfcAlignmentSegment", Name="end", Description="zero-length segment closing the "
                             "vertical layout (IFC 4.3)", DesignParameters=f.create_entity(
                                 "IfcAlignmentVerticalSegment", StartDistAlong=end_along, HorizontalLength=0.0,
                                 StartHeight=end_height, StartGradient=grade, EndGradient=grade,
                                 PredefinedType="CONSTANTGRADIENT")))
        gradient = f.create_entity("IfcGradientCurve", Segments=tuple(vcurves), SelfIntersect=False,
                                   BaseCurve=composite)
        representations = [
            f.create_entity("IfcShapeRepresentation", ContextOfItems=b.axis_context,
                            RepresentationIdentifier="FootPrint", RepresentationType="Curve2D", Items=(composite,)),
            f.create_entity("IfcShapeRepresentation", ContextOfItems=b.axis_context,
                            RepresentationIdentifier="Axis", RepresentationType="Curve3D", Items=(gradient,)),
        ]
        layouts.append(layout_v)
        nests.append((layout_v, vlogic))
        if cant is not None and refusal is None:  # the cant's geometry on the gradient curve (io/ifc/cant.py)
            representations[-1].Items = (reference_curve(b, gradient, cant[0], cant[2], horizontal.length),)
    rail, cants = cant_layout(horizontal) if cant is None else (None, [])
    if cant is not None:
        layout_c, clogic = write_cant(b, alignment_name, cant[0], cant[2], horizontal.length)
        layouts.append(layout_c)
        nests.append((layout_c, clogic))
    if cants:
        layout_c = b.root("IfcAlignmentCant", Name=f"{alignment_name} cant", RailHeadDistance=rail,
                          Description="the cant of the Viennese bends (their curvature depends on it), constant "
                                      "elsewhere")
        clogic = []

        def rails(d):  # (left, right) rail heights of a cant d = right - left
            return max(-d, 0.0), max(d, 0.0)

        for i, (k, along, length, d0, d1, kind) in enumerate(cants):
            (l0, r0), (l1, r1) = rails(d0), rails(d1)
            clogic.append(b.root("IfcAlignmentSegment", Name=f"cant segment {i + 1} of {len(cants)}",
                                 Description=f"element {k}", DesignParameters=f.create_entity(
                                     "IfcAlignmentCantSegment", StartDistAlong=along, HorizontalLength=length,
                                     StartCantLeft=l0, EndCantLeft=l1, StartCantRight=r0, EndCantRight=r1,
                                     PredefinedType=kind)))
        d = cants[-1][4]
        clogic.append(b.root("IfcAlignmentSegment", Name="end", Description="zero-length segment closing the cant "
                             "layout (IFC 4.3)", DesignParameters=f.create_entity(
                                 "IfcAlignmentCantSegment", StartDistAlong=horizontal.length, HorizontalLength=0.0,
                                 StartCantLeft=rails(d)[0], EndCantLeft=rails(d)[0], StartCantRight=rails(d)[1],
                                 EndCantRight=rails(d)[1], PredefinedType="CONSTANTCANT")))
        layouts.append(layout_c)
        nests.append((layout_c, clogic))
    alignment.Representation = f.create_entity("IfcProductDefinitionShape", Representations=tuple(representations))

    # The start station: an IfcReferent at distance along 0 on the composite curve.
    elevation = float(profile.elevation(horizontal.start_station)) if profile is not None else 0.0
    referent = b.station_referent(composite, horizontal.geometry[0].start_point, horizontal.start_station, elevation)

    # Relationships: project ⊃ {site, alignment}; alignment nests its layouts (horizontal first) and,
    # in a second nest, its referents; each layout nests its segments in order.
    b.root("IfcRelNests", RelatingObject=alignment, RelatedObjects=tuple(layouts))
    b.root("IfcRelNests", RelatingObject=alignment, RelatedObjects=(referent,))
    for layout, segments in nests:
        b.root("IfcRelNests", RelatingObject=layout, RelatedObjects=tuple(segments))
    return alignment
