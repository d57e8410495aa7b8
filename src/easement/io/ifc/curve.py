r"""IFC 4.3 alignments: a placed transition curve as an ``IfcAlignment`` (IFC4X3_ADD2).

:func:`write_ifc` writes a :class:`~easement.placement.PlacedCurve` as an IFC
4.3 horizontal alignment whose geometry is the transition **exactly**: one
``IfcPolynomialCurve`` per polynomial span (or piece of one).  It uses
IfcOpenShell, an optional dependency (``pip install 'easement[ifc]'``),
imported only when a file is written or read.  :func:`horizontal_segments` computes
what goes into the file (design parameters and polynomial coefficients of
every segment) without IfcOpenShell.

What the file holds
-------------------
* Schema ``IFC4X3_ADD2``, STEP physical file (``.ifc``), written atomically
  (:func:`~easement.io.atomic.atomic_path`); the header names the model view
  ``ViewDefinition [AlignmentBasedReferenceView]`` (buildingSMART's IFC 4.3
  Alignment Based Reference View) and ``easement`` as originating system.
* ``IfcProject`` with units metre (length) and **radian** (plane angle), a
  3D ``Model`` context (precision :data:`PRECISION` m, true north +y) and its
  ``Axis`` subcontext (target view ``MODEL_VIEW``).
* ``IfcSite`` and ``IfcAlignment``, both aggregated to the project
  (``IfcRelAggregates``); the site references the alignment
  (``IfcRelReferencedInSpatialStructure``).
* Coordinates are map coordinates: IFC x is the easting, y the northing, in
  metres.  With ``crs_name`` the context also gets an ``IfcProjectedCRS`` of
  that name and an identity ``IfcMapConversion`` (eastings = northings = 0,
  no rotation, scale 1) saying so.
* Segments: one per polynomial span (knot interval) of the curve, or, for a
  span longer than ``max_segment_length`` (default 200 m of arc length),
  that many equal pieces of it (see :func:`horizontal_segments` for why).
* Business logic: the alignment nests one ``IfcAlignmentHorizontal``
  (``IfcRelNests``), which nests, in order, one ``IfcAlignmentSegment`` per
  segment and a final zero-length one.  Each carries an
  ``IfcAlignmentHorizontalSegment``: start point (E, N), start direction
  (radians counter-clockwise from +x = east), signed start and end radii
  (positive: turning left; 0: infinite), arc length, and the predefined
  type ``CUBIC`` (see below); the last is a ``LINE`` of length 0 at the end
  point, with the end direction.
* Stationing: an ``IfcReferent`` (``PredefinedType`` ``STATION``) at
  distance along 0 on the composite curve (``IfcLinearPlacement``, with the
  start point as its Cartesian position), nested in the alignment in a
  second ``IfcRelNests``, named by the start station (``0+000.000``) and
  with ``Pset_Stationing.Station`` = ``start_station`` (m), as
  :mod:`easement.io.alignment_ifc` writes a route's (buildingSMART's rule
  ALB010 wants an alignment's stationing stated so).
* Exact data: the property set :data:`CURVE_PSET` (``Easement_TransitionCurve``)
  of the alignment holds the curve and its placement as easement defines
  them (form, degree, Δ, knots, ordinates, easting, northing, bearing:
  :meth:`IfcBuilder.curve_pset`), every number as the double it is.
  :func:`read_ifc` and :func:`load_ifc` read it back bit for bit (and
  check it against the geometry), so that ``easement analyze`` takes the
  files easement writes; the geometry below stays the authoritative shape
  for every other reader.
* Geometry: the alignment's ``Axis``/``Curve2D`` representation is an
  ``IfcCompositeCurve`` with one ``IfcCurveSegment`` per segment plus the
  zero-length ``IfcLine`` segment that IFC 4.3 alignments end with.  A
  segment's ``ParentCurve`` is an ``IfcPolynomialCurve`` with
  ``CoefficientsX = (0, 1)`` and ``CoefficientsY = (c0, …, cn)``: the span's
  polynomial :math:`y = \sum_j c_j u^j` in the local frame, shifted so that the
  segment starts at :math:`u = x - x_s = 0` (:math:`c_j = y^{(j)}(x_s)/j!`,
  units :math:`m^{1-j}`).  ``SegmentStart`` is ``IfcLengthMeasure(0)`` and
  ``SegmentLength`` ``IfcLengthMeasure(arc length)``: IFC 4.3 measures both
  along the parent curve (an informal proposition of ``IfcCurveSegment``
  requires length measures), and the
  segment's ``Placement`` puts the parent curve's point at ``SegmentStart``
  at the segment's start point (E, N) with its tangent along the start
  direction.  A rigid motion of the graph of a polynomial is the exact
  transition, so no approximation is involved.
* Transition codes (``IfcCurveSegment.Transition``, the continuity with the
  next segment): between pieces of one span the curve is one polynomial,
  ``CONTSAMEGRADIENTSAMECURVATURE``; at an interior knot of multiplicity m a
  degree-p spline is :math:`C^{p-m}` in x, which is the abscissa itself, so
  C² and better give ``CONTSAMEGRADIENTSAMECURVATURE`` (cubic and quartic
  splines with simple knots), C¹ ``CONTSAMEGRADIENT``, C⁰ ``CONTINUOUS``.  The last segment meets
  the zero-length line with the same point and tangent:
  ``CONTSAMEGRADIENTSAMECURVATURE`` if its end curvature is zero (to within
  ``curvature_tolerance``), else ``CONTSAMEGRADIENT``.  The zero-length segment
  is ``DISCONTINUOUS``: the curve ends there, and the express rule
  ``IfcCompositeCurve.CurveContinuous`` wants exactly one discontinuous
  segment in an open curve.

Why ``CUBIC``
-------------
IFC 4.3 has no predefined type for a general polynomial transition, and no
``USERDEFINED`` value in ``IfcAlignmentHorizontalSegmentTypeEnum``.
``CUBIC`` is the only horizontal type whose geometry is an
``IfcPolynomialCurve``, so the business logic and the geometry agree in type
(as the buildingSMART rule ALA003 checks).  Its design parameters are the
exact values of the segment; but IFC defines ``CUBIC`` as the cubic parabola
:math:`y = x^3/(6RL)`, which those parameters would regenerate, and that is
not our curve: the ``IfcPolynomialCurve`` coefficients are the authoritative
shape.  Each segment's ``Description`` says so.
"""

from __future__ import annotations

import math
import numbers
import os
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ...curves import TransitionCurve
from ...checks import positive
from ...construct import FORMS
from ...errors import EasementError, FormatError
from ...limits import LIMITS, check_magnitude, shown
from ...placement import PlacedCurve, Placement, as_placed
from ...nurbs import SplineData
from .model import (CURVATURE_TOLERANCE, MAX_SEGMENT_LENGTH, PROJECT_NAME, check_tolerance, ifc_target,
                    require_ifcopenshell, write_model, writer_names, writer_doc)

__all__ = [
    "write_ifc",
    "read_ifc",
    "load_ifc",
    "property_set_curve",
    "CURVE_PSET",
    "CURVE_PSET_VERSION",
    "MATCH_TOLERANCE",
    "horizontal_segments",
    "HorizontalSegment",
    "IfcBuilder",
    "require_ifcopenshell",
    "SCHEMA",
    "MODEL_VIEW",
    "PRECISION",
    "MAX_SEGMENTS",
]

#: The IFC schema written.
SCHEMA = "IFC4X3_ADD2"

#: The model view declared in the file header.
MODEL_VIEW = "ViewDefinition [AlignmentBasedReferenceView]"

#: Precision of the geometric representation context, metres.
PRECISION = 1e-6

#: Most segments :func:`horizontal_segments` makes (a guard against a tiny ``max_segment_length``).
MAX_SEGMENTS = 10_000

#: Name of the property set that holds a transition's exact data (a custom set: not ``Pset_``).
CURVE_PSET = "Easement_TransitionCurve"

#: Version of that property set's contents.
CURVE_PSET_VERSION = 1

#: Largest accepted distance (m) between the exact curve's ends and the geometry's, on reading.
MATCH_TOLERANCE = 1e-3

_CONTINUITY = {0: "CONTINUOUS", 1: "CONTSAMEGRADIENT", 2: "CONTSAMEGRADIENTSAMECURVATURE"}


class HorizontalSegment(NamedTuple):
    """One IFC horizontal alignment segment: a polynomial span of the curve, or a piece of one.

    Attributes
    ----------
    span : int
        Index of the curve's polynomial span (knot interval) it lies on, from 0.
    x_start, x_end : float
        The segment's abscissae in the local frame, metres.
    start_point : ndarray, shape (2,)
        Map coordinates (easting, northing) of the segment's start, metres.
    start_direction : float
        Tangent direction at the start, radians counter-clockwise from +x
        (east), in [−π, π] (``atan2`` of the map tangent): ``π/2 − bearing``
        in radians, reduced to that range.
    start_radius, end_radius : float
        Signed radii of curvature at the segment's ends in IFC's convention,
        metres: positive where the curve turns left (counter-clockwise),
        negative where it turns right, **0 for an infinite radius**.
    length : float
        Arc length of the segment, metres.
    coefficients : ndarray, shape (degree + 1,)
        :math:`c_0 … c_n` of :math:`y = \\sum_j c_j u^j` with
        :math:`u = x - x_s` in metres (units :math:`m^{1-j}`): the span in the
        local frame, shifted to start at u = 0.
    transition : str
        ``IfcTransitionCode`` of the joint at the segment's end.
    """

    span: int
    x_start: float
    x_end: float
    start_point: np.ndarray
    start_direction: float
    start_radius: float
    end_radius: float
    length: float
    coefficients: np.ndarray
    transition: str


def _station(value) -> float:
    """A start station in m: a finite real number within easement's range (:mod:`easement.limits`)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(float(value)):
        raise EasementError(f"start_station = {shown(value)} must be a finite number in m")
    check_magnitude("start_station", value)
    return float(value)


def _ifc_radius(kappa: float, tolerance: float) -> float:
    """IFC's signed radius (m) of signed curvature κ (1/m): 0 stands for infinite."""
    return 0.0 if abs(kappa) <= tolerance else 1.0 / kappa


def horizontal_segments(
    placed: PlacedCurve | TransitionCurve,
    max_segment_length: float | None = MAX_SEGMENT_LENGTH,
    curvature_tolerance: float = CURVATURE_TOLERANCE,
    *,
    domain: tuple[float, float] | None = None,
) -> list[HorizontalSegment]:
    r"""The placed transition as IFC horizontal segments (what :func:`write_ifc` writes).

    Every polynomial span (knot interval) of the curve is one segment, or,
    if its arc length exceeds ``max_segment_length``, that many equal pieces
    of arc length, each the same polynomial re-expanded at the piece's
    start.  The zero-length closing segment that :func:`write_ifc` adds is
    not in the list: its point and direction are those at the end of the
    last segment.

    Parameters
    ----------
    placed : PlacedCurve or TransitionCurve
        A bare curve is placed with the default
        :class:`~easement.placement.Placement` (start at the origin, +x east).
    max_segment_length : float or None
        Longest segment written, metres of arc length; ``None`` writes one
        segment per span however long.  IFC measures ``IfcCurveSegment``
        lengths along the curve, so a reader finds the point at a distance
        along an ``IfcPolynomialCurve`` by numerical integration;
        IfcOpenShell 0.9 does so with a relative error of about 3·10⁻⁸
        (1.7e-5 m at the end of a 566 m span), which stays below 1e-6 m on
        pieces of 200 m (the default).  The pieces of one span are the same curve, so
        nothing is approximated either way.
    curvature_tolerance : float
        Curvatures of magnitude at most this many 1/m count as zero: the
        radius is written as 0 (infinite) and the curvature as equal to a
        straight line's.  The default, 1e-12 1/m, is a radius of 10⁹ km;
        the paper's zero-curvature ends are exactly 0.
    domain : (x_from, x_to), optional
        Only the part of the curve between these local abscissae (m,
        0 ≤ x_from < x_to ≤ Δ); default the whole curve.  The spans are
        clipped to it, and the last segment ends at ``x_to`` with the
        transition code of an end (as if it met the closing segment).
        :mod:`easement.io.alignment_ifc` uses it for a vertical curve that
        runs past the end of the route.

    Returns
    -------
    list of HorizontalSegment

    Notes
    -----
    The coefficients are the Taylor coefficients of the span's polynomial
    (Eq. 3 on that span) at the segment's start, :math:`c_j = y^{(j)}(x_s)/j!`.
    The curvature :math:`\kappa = y''/(1+y'^2)^{3/2}` is taken from the same
    polynomial at both ends of the segment.  The map direction of a local
    tangent :math:`(1, y')` is its image under the placement's rotation.

    >>> from easement import design, reference
    >>> from easement.placement import Placement, PlacedCurve
    >>> curve = design(reference.example_conditions("c"), "bspline")
    >>> spans = horizontal_segments(PlacedCurve(curve, Placement(0.0, 0.0, 90.0)))
    >>> [(s.span, s.transition) for s in spans]
    [(0, 'CONTSAMEGRADIENTSAMECURVATURE'), (1, 'CONTSAMEGRADIENTSAMECURVATURE'), (2, 'CONTSAMEGRADIENT')]
    >>> round(spans[0].start_radius, 6), round(spans[-1].end_radius, 6)
    (-995.0, 497.5)
    """
    placed = as_placed(placed)
    if max_segment_length is not None:
        max_segment_length = positive("max_segment_length", max_segment_length, "m")
    tolerance = check_tolerance(curvature_tolerance)
    curve, placement = placed.curve, placed.placement
    lo, hi = _domain(domain, curve.delta)
    breaks = np.asarray(curve.breakpoints, dtype=float)
    _, counts = np.unique(curve.interior_knots, return_counts=True)
    degree = curve.degree
    factorials = np.array([math.factorial(j) for j in range(degree + 1)], dtype=float)
    axes = placement.axes
    # Each span clipped to the domain (an empty one keeps a = b and is skipped).
    starts = np.clip(breaks[:-1], lo, hi)
    ends = np.clip(breaks[1:], lo, hi)
    stations = np.asarray(curve.station(np.concatenate([starts, ends])), dtype=float).reshape(2, -1)
    lengths = stations[1] - stations[0]
    counts_per_span = (
        np.ones(lengths.size, dtype=int)
        if max_segment_length is None
        else np.maximum(1, np.ceil(lengths / max_segment_length)).astype(int)
    )
    counts_per_span = np.where(ends > starts, counts_per_span, 0)
    if counts_per_span.sum() > MAX_SEGMENTS:
        raise EasementError(
            f"max_segment_length = {max_segment_length!r} m would cut the {curve.length():.3f} m curve into "
            f"{int(counts_per_span.sum())} segments; at most {MAX_SEGMENTS} are written"
        )
    segments = []
    for s in range(breaks.size - 1):
        a, b = float(starts[s]), float(ends[s])
        if not b > a:
            continue
        first, last = float(stations[0, s]), float(stations[1, s])
        pieces = int(counts_per_span[s])
        inner = curve.x_at_station(first + (last - first) * np.arange(1, pieces) / pieces)
        xs = np.concatenate([[a], np.atleast_1d(inner), [b]])
        marks = np.concatenate([[first], np.atleast_1d(curve.station(xs[1:-1])), [last]])
        for k in range(pieces):
            x0, x1 = float(xs[k]), float(xs[k + 1])
            # Taylor coefficients at the segment's start, on the span (right of a knot).
            coefficients = np.array([curve.derivative(x0, j) for j in range(degree + 1)], dtype=float) / factorials
            poly = np.polynomial.Polynomial(coefficients)
            d1, d2 = poly.deriv(1), poly.deriv(2)
            kappa_start = _curvature(d1(0.0), d2(0.0))
            kappa_end = _curvature(d1(x1 - x0), d2(x1 - x0))
            tangent = np.array([1.0, coefficients[1]]) @ axes
            if k < pieces - 1:  # inside a polynomial span: C-infinity
                transition = _CONTINUITY[2]
            elif b < hi:  # an interior knot (s < interior.size) of multiplicity m: C^(degree - m)
                transition = _CONTINUITY[min(degree - int(counts[s]), 2)]
            else:  # meets the zero-length straight closing segment with the same point and tangent
                transition = _CONTINUITY[2 if abs(kappa_end) <= tolerance else 1]
            segments.append(
                HorizontalSegment(
                    span=s,
                    x_start=x0,
                    x_end=x1,
                    start_point=placement.to_map([x0, coefficients[0]]),
                    start_direction=math.atan2(tangent[1], tangent[0]),
                    start_radius=_ifc_radius(kappa_start, tolerance),
                    end_radius=_ifc_radius(kappa_end, tolerance),
                    length=float(marks[k + 1] - marks[k]),
                    coefficients=coefficients,
                    transition=transition,
                )
            )
    return segments


def _domain(domain, delta: float) -> tuple[float, float]:
    if domain is None:
        return 0.0, float(delta)
    try:
        lo, hi = (float(v) for v in domain)
    except (TypeError, ValueError):
        raise EasementError(f"domain = {domain!r} must be two abscissae (x_from, x_to) in m") from None
    if not (0.0 <= lo < hi <= delta):
        raise EasementError(f"domain = {domain!r} must satisfy 0 <= x_from < x_to <= delta = {delta!r} m")
    return lo, hi


def _curvature(d1: float, d2: float) -> float:
    return float(d2 / (1.0 + d1 * d1) ** 1.5)


@writer_doc("placed")
def write_ifc(
    path: str | os.PathLike,
    placed: PlacedCurve | TransitionCurve,
    *,
    project_name: str = PROJECT_NAME,
    alignment_name: str | None = None,
    crs_name: str | None = None,
    max_segment_length: float | None = MAX_SEGMENT_LENGTH,
    curvature_tolerance: float = CURVATURE_TOLERANCE,
    start_station: float = 0.0,
) -> None:
    """Write a placed transition curve to an IFC 4.3 file as an exact horizontal alignment.

    See the module documentation for what the file holds.

    Parameters
    ----------
    {path}
    placed : PlacedCurve or TransitionCurve
        The curve and its map placement; a bare curve is written with the
        default :class:`~easement.placement.Placement` (start at the origin,
        local +x east).
    {writer options}
    start_station : float
        Station of the start point, m: the ``IfcReferent`` of the stationing
        (``Pset_Stationing.Station``).

    Raises
    ------
    EasementError
        Bad arguments, ifcopenshell missing, or the file cannot be written;
        the target is then untouched.
    """
    placed = as_placed(placed)
    target = ifc_target(path)
    project_name, alignment_name, crs_name = writer_names(project_name, alignment_name, crs_name,
                                                          ("placed.name", placed.name))
    station = _station(start_station)
    segments = horizontal_segments(placed, max_segment_length, curvature_tolerance)
    write_model(path, target, lambda ifcopenshell: _model(ifcopenshell, placed, segments, project_name,
                                                          alignment_name, crs_name, target.name, station))


class IfcBuilder:
    """The parts of an IFC 4.3 model that every easement alignment file shares, and helpers to add to it.

    :meth:`start` makes the file (schema :data:`SCHEMA`, header with
    :data:`MODEL_VIEW` and ``easement <version>``), the SI units metre and
    radian, the 3D ``Model`` context (precision :data:`PRECISION` m, true
    north +y) and its ``Axis`` subcontext, the optional ``IfcProjectedCRS``
    with an identity ``IfcMapConversion``, the ``IfcProject`` and the
    ``IfcSite``.  :meth:`finish` aggregates the site and the alignment to
    the project and makes the site reference the alignment.  Used by
    :func:`write_ifc` and by :mod:`easement.io.alignment_ifc`.

    Attributes
    ----------
    file : ifcopenshell.file
    project, site, context, axis_context : ifcopenshell.entity_instance
    """

    def __init__(self, ifcopenshell, file_name: str, project_name: str, crs_name: str | None):
        from ... import __version__

        self._guid = ifcopenshell.guid.new
        f = self.file = ifcopenshell.file(schema=SCHEMA)
        f.header.file_description.description = (MODEL_VIEW,)
        f.header.file_name.name = file_name
        f.header.file_name.originating_system = f"easement {__version__}"
        # Units: SI metre and radian.
        metre = f.create_entity("IfcSIUnit", UnitType="LENGTHUNIT", Name="METRE")
        radian = f.create_entity("IfcSIUnit", UnitType="PLANEANGLEUNIT", Name="RADIAN")
        units = f.create_entity("IfcUnitAssignment", Units=(metre, radian))
        # Contexts: 3D model context (x east, y north) and its Axis subcontext.
        self.context = f.create_entity(
            "IfcGeometricRepresentationContext",
            ContextType="Model",
            CoordinateSpaceDimension=3,
            Precision=PRECISION,
            WorldCoordinateSystem=self.origin3(),
            TrueNorth=f.create_entity("IfcDirection", DirectionRatios=(0.0, 1.0)),
        )
        self.axis_context = f.create_entity(
            "IfcGeometricRepresentationSubContext",
            ContextIdentifier="Axis",
            ContextType="Model",
            ParentContext=self.context,
            TargetView="MODEL_VIEW",
        )
        if crs_name is not None:
            crs = f.create_entity("IfcProjectedCRS", Name=crs_name, MapUnit=metre)
            f.create_entity(
                "IfcMapConversion",
                SourceCRS=self.context,
                TargetCRS=crs,
                Eastings=0.0,
                Northings=0.0,
                OrthogonalHeight=0.0,
                XAxisAbscissa=1.0,
                XAxisOrdinate=0.0,
                Scale=1.0,
            )
        self.project = self.root("IfcProject", Name=project_name, RepresentationContexts=(self.context,),
                                 UnitsInContext=units)
        self.site = self.root("IfcSite", Name="Site", ObjectPlacement=self.absolute_placement(),
                              CompositionType="ELEMENT")

    # ------------------------------------------------------------ entities
    def root(self, entity: str, **attributes):
        """A rooted entity (one with a ``GlobalId``), with a new GUID."""
        return self.file.create_entity(entity, GlobalId=self._guid(), **attributes)

    def point2(self, xy):
        """``IfcCartesianPoint`` of two coordinates (m)."""
        return self.file.create_entity("IfcCartesianPoint", Coordinates=(float(xy[0]), float(xy[1])))

    def direction2(self, angle: float):
        """``IfcDirection`` (cos, sin) of an angle in radians counter-clockwise from +x."""
        return self.file.create_entity("IfcDirection", DirectionRatios=(math.cos(angle), math.sin(angle)))

    def placement2(self, xy, angle: float):
        """``IfcAxis2Placement2D`` at ``xy`` (m) with +x along ``angle`` (radians)."""
        return self.file.create_entity("IfcAxis2Placement2D", Location=self.point2(xy),
                                       RefDirection=self.direction2(angle))

    def origin3(self):
        """``IfcAxis2Placement3D`` at the origin."""
        f = self.file
        return f.create_entity(
            "IfcAxis2Placement3D", Location=f.create_entity("IfcCartesianPoint", Coordinates=(0.0, 0.0, 0.0))
        )

    def absolute_placement(self):
        """``IfcLocalPlacement`` at the origin of the world coordinate system."""
        return self.file.create_entity("IfcLocalPlacement", RelativePlacement=self.origin3())

    def length(self, value: float):
        """``IfcLengthMeasure`` (m)."""
        return self.file.create_entity("IfcLengthMeasure", float(value))

    def unit_line(self):
        """``IfcLine`` through the origin along +x, unit speed: the parent curve of straight segments."""
        f = self.file
        return f.create_entity(
            "IfcLine",
            Pnt=self.point2((0.0, 0.0)),
            Dir=f.create_entity(
                "IfcVector", Orientation=f.create_entity("IfcDirection", DirectionRatios=(1.0, 0.0)), Magnitude=1.0
            ),
        )

    def polynomial_segment(self, start, direction: float, length: float, coefficients, transition: str):
        """``IfcCurveSegment`` on an ``IfcPolynomialCurve`` ``y = Σ c_j u^j``, ``CoefficientsX = (0, 1)``.

        ``start`` (m) and ``direction`` (radians) place the parent curve's point at
        u = 0 with its tangent; ``length`` is measured along the curve (m).
        """
        parent = self.file.create_entity(
            "IfcPolynomialCurve",
            Position=self.file.create_entity("IfcAxis2Placement2D", Location=self.point2((0.0, 0.0))),
            CoefficientsX=(0.0, 1.0),
            CoefficientsY=tuple(float(c) for c in coefficients),
        )
        return self.curve_segment(parent, start, direction, 0.0, length, transition)

    def line_segment(self, start, direction: float, length: float, transition: str):
        """``IfcCurveSegment`` of ``length`` m on a unit ``IfcLine`` from ``start`` along ``direction``."""
        return self.curve_segment(self.unit_line(), start, direction, 0.0, length, transition)

    def curve_segment(self, parent, start, direction: float, segment_start: float, length: float, transition: str):
        """``IfcCurveSegment`` of ``parent`` placed at ``start`` along ``direction``; both measures in m."""
        return self.file.create_entity(
            "IfcCurveSegment",
            Transition=transition,
            Placement=self.placement2(start, direction),
            SegmentStart=self.length(segment_start),
            SegmentLength=self.length(length),
            ParentCurve=parent,
        )

    def station_referent(self, basis_curve, start_point, station: float, elevation: float = 0.0):
        """The ``IfcReferent`` of the start station, at distance along 0 on ``basis_curve``.

        IFC 4.3 states an alignment's stationing with referents (buildingSMART
        rule ALB010 warns about an alignment without one): ``PredefinedType``
        ``STATION``, an ``IfcLinearPlacement`` at ``DistanceAlong`` 0 on the
        horizontal ``IfcCompositeCurve`` with ``start_point`` (E, N, m) and
        ``elevation`` (m) as its Cartesian position, named by the station
        (``1+000.000``) and carrying ``Pset_Stationing.Station`` =
        ``station`` (m).  The caller nests it in the alignment.
        """
        from ...alignment.stationing import format_station

        f = self.file
        linear = f.create_entity(
            "IfcLinearPlacement",
            RelativePlacement=f.create_entity("IfcAxis2PlacementLinear", Location=f.create_entity(
                "IfcPointByDistanceExpression", DistanceAlong=self.length(0.0), BasisCurve=basis_curve)),
            CartesianPosition=f.create_entity("IfcAxis2Placement3D", Location=f.create_entity(
                "IfcCartesianPoint", Coordinates=(float(start_point[0]), float(start_point[1]), float(elevation)))),
        )
        referent = self.root("IfcReferent", Name=format_station(station), Description="start station of the alignment",
                             ObjectPlacement=linear, PredefinedType="STATION")
        value = f.create_entity("IfcPropertySingleValue", Name="Station",
                                NominalValue=f.create_entity("IfcLengthMeasure", float(station)))
        pset = self.root("IfcPropertySet", Name="Pset_Stationing", HasProperties=(value,))
        self.root("IfcRelDefinesByProperties", RelatedObjects=(referent,), RelatingPropertyDefinition=pset)
        return referent

    def curve_pset(self, product, placed: PlacedCurve, element: str | None = None, reverse: bool | None = None):
        """Attach :data:`CURVE_PSET`, the exact curve and placement of a transition, to ``product``.

        Properties: ``FormatVersion`` (:data:`CURVE_PSET_VERSION`), ``Form``,
        ``Degree``, ``Delta`` (m), ``Knots`` (the full clamped vector on
        [0, 1]), ``Ordinates`` (m, the local frame), ``PlacementEasting``,
        ``PlacementNorthing`` (m) and ``PlacementBearing`` (degrees clockwise
        from grid north of local +x, an ``IfcReal``: the project's angle unit
        is the radian), every number as the double it is; for a transition
        of a route also ``Element`` (``"element 3"``, as LandXML names it)
        and ``Reverse`` (travelled from x = Δ back to 0).
        """
        f = self.file
        curve, p = placed.curve, placed.placement

        def single(name, kind, value, description=None):
            text = {} if description is None else {"Specification": description}
            return f.create_entity("IfcPropertySingleValue", Name=name, NominalValue=f.create_entity(kind, value),
                                   **text)

        def listed(name, kind, values, description):
            return f.create_entity("IfcPropertyListValue", Name=name, Specification=description,
                                   ListValues=tuple(f.create_entity(kind, float(v)) for v in values))

        properties = [
            single("FormatVersion", "IfcInteger", CURVE_PSET_VERSION),
            single("Form", "IfcLabel", curve.form),
            single("Degree", "IfcInteger", int(curve.degree)),
            single("Delta", "IfcLengthMeasure", float(curve.delta), "abscissa of the end point in the local frame"),
            listed("Knots", "IfcReal", curve.knots, "full clamped knot vector on [0, 1]"),
            listed("Ordinates", "IfcLengthMeasure", curve.ordinates, "control-point ordinates in the local frame"),
            single("PlacementEasting", "IfcLengthMeasure", float(p.easting), "start of the local frame"),
            single("PlacementNorthing", "IfcLengthMeasure", float(p.northing), "start of the local frame"),
            single("PlacementBearing", "IfcReal", float(p.bearing), "degrees clockwise from grid north of local +x"),
        ]
        if element is not None:
            properties += [single("Element", "IfcLabel", element), single("Reverse", "IfcBoolean", bool(reverse))]
        pset = self.root("IfcPropertySet", Name=CURVE_PSET, Description="the exact transition curve (easement)",
                         HasProperties=tuple(properties))
        self.root("IfcRelDefinesByProperties", RelatedObjects=(product,), RelatingPropertyDefinition=pset)
        return pset

    def finish(self, *alignments) -> None:
        """Project ⊃ {site, alignments} (``IfcRelAggregates``); the site references the alignments."""
        self.root("IfcRelAggregates", RelatingObject=self.project, RelatedObjects=(self.site, *alignments))
        self.root("IfcRelReferencedInSpatialStructure", RelatingStructure=self.site, RelatedElements=alignments)


def _model(ifcopenshell, placed, segments, project_name, alignment_name, crs_name, file_name, start_station):
    """The IFC model (an ``ifcopenshell.file``) of the placed curve and its segments."""
    b = IfcBuilder(ifcopenshell, file_name, project_name, crs_name)
    f = b.file
    curve = placed.curve
    description = (
        f"nonparametric {'Bezier' if curve.form == 'bezier' else 'B-spline'} transition curve, "
        f"degree {curve.degree}, delta {curve.delta!r} m, {curve.breakpoints.size - 1} polynomial span(s) "
        f"in {len(segments)} segment(s)"
    )
    alignment = b.root(
        "IfcAlignment",
        Name=alignment_name,
        Description=description,
        ObjectPlacement=b.absolute_placement(),
    )
    horizontal = b.root("IfcAlignmentHorizontal", Name=f"{alignment_name} horizontal")

    # Geometry and business logic, span by span, then the zero-length closing segment.
    curve_segments, layout_segments = [], []
    spans = curve.breakpoints.size - 1
    for seg in segments:
        geometry = b.polynomial_segment(seg.start_point, seg.start_direction, seg.length, seg.coefficients,
                                        seg.transition)
        curve_segments.append(geometry)
        parameters = f.create_entity(
            "IfcAlignmentHorizontalSegment",
            StartPoint=geometry.Placement.Location,
            StartDirection=seg.start_direction,
            StartRadiusOfCurvature=seg.start_radius,
            EndRadiusOfCurvature=seg.end_radius,
            SegmentLength=seg.length,
            PredefinedType="CUBIC",
        )
        layout_segments.append(
            b.root(
                "IfcAlignmentSegment",
                Name=f"span {seg.span + 1} of {spans}",
                Description=(
                    f"x = {seg.x_start!r} to {seg.x_end!r} m of a polynomial span of degree {curve.degree}; "
                    "CUBIC stands for a general polynomial here: the exact shape is the IfcPolynomialCurve "
                    "of the alignment's Axis representation"
                ),
                DesignParameters=parameters,
            )
        )
    end_x = curve.delta
    end_tangent = np.array([1.0, float(curve.derivative(end_x, 1))]) @ placed.placement.axes
    end_direction = math.atan2(end_tangent[1], end_tangent[0])
    closing = b.line_segment(placed.point(end_x), end_direction, 0.0, "DISCONTINUOUS")
    curve_segments.append(closing)
    layout_segments.append(
        b.root(
            "IfcAlignmentSegment",
            Name="end",
            Description="zero-length segment closing the horizontal layout (IFC 4.3)",
            DesignParameters=f.create_entity(
                "IfcAlignmentHorizontalSegment",
                StartPoint=closing.Placement.Location,
                StartDirection=end_direction,
                StartRadiusOfCurvature=0.0,
                EndRadiusOfCurvature=0.0,
                SegmentLength=0.0,
                PredefinedType="LINE",
            ),
        )
    )
    axis = f.create_entity(
        "IfcShapeRepresentation",
        ContextOfItems=b.axis_context,
        RepresentationIdentifier="Axis",
        RepresentationType="Curve2D",
        Items=(f.create_entity("IfcCompositeCurve", Segments=tuple(curve_segments), SelfIntersect=False),),
    )
    alignment.Representation = f.create_entity("IfcProductDefinitionShape", Representations=(axis,))
    referent = b.station_referent(axis.Items[0], placed.point(0.0), start_station)
    b.curve_pset(alignment, placed)

    # Relationships: project ⊃ {site, alignment}; site references the alignment;
    # alignment nests its horizontal layout and, in a second nest, its referent;
    # the layout nests the segments in order.
    b.finish(alignment)
    b.root("IfcRelNests", RelatingObject=alignment, RelatedObjects=(horizontal,))
    b.root("IfcRelNests", RelatingObject=alignment, RelatedObjects=(referent,))
    b.root("IfcRelNests", RelatingObject=horizontal, RelatedObjects=tuple(layout_segments))
    return f


# ------------------------------------------------------------------- reading
class _Found(NamedTuple):
    """One transition of a file, with the product its property set describes."""

    label: str          # what ``name=`` matches: the alignment's name, or the route element's
    product: object     # the IfcAlignment (single transition) or the route's IfcAlignmentSegment
    values: dict        # property name → value (a float, int, str, bool or tuple of floats)


def _open(path, limits):
    """The ``ifcopenshell.file`` of ``path`` and its name for messages; :class:`FormatError` if it cannot be read."""
    name = str(os.fspath(path))
    file = Path(name)
    if not file.exists():
        raise FormatError(f"IFC file {name!r} does not exist")
    if not file.is_file():
        raise FormatError(f"IFC file {name!r} is not a file")
    size = file.stat().st_size
    if size > limits.max_file_bytes:
        raise FormatError(f"IFC file {name!r} is {size} bytes; easement reads files of at most "
                          f"{limits.max_file_bytes} bytes")
    try:
        import ifcopenshell
    except ImportError:
        raise FormatError(f"reading IFC file {name!r} needs ifcopenshell: pip install 'easement[ifc]'") from None
    try:
        model = ifcopenshell.open(name)
    except (ifcopenshell.Error, RuntimeError, OSError, ValueError) as err:
        detail = " ".join(str(err).split()) or type(err).__name__
        raise FormatError(f"{name!r} is not a readable IFC file: {detail}") from None
    if not model.schema_identifier.upper().startswith("IFC4X3"):
        raise FormatError(f"{name!r} is an {model.schema_identifier} file; easement reads IFC 4.3 (IFC4X3) "
                          "alignments")
    return model, name


def _value(prop):
    if prop.is_a("IfcPropertyListValue"):
        return tuple(v.wrappedValue for v in (prop.ListValues or ()))
    if prop.is_a("IfcPropertySingleValue") and prop.NominalValue is not None:
        return prop.NominalValue.wrappedValue
    return None


def _transitions(model) -> list[_Found]:
    """Every product carrying :data:`CURVE_PSET`, in the order of the file."""
    found = []
    for rel in model.by_type("IfcRelDefinesByProperties"):
        pset = rel.RelatingPropertyDefinition
        if not (pset.is_a("IfcPropertySet") and pset.Name == CURVE_PSET):
            continue
        values = {prop.Name: _value(prop) for prop in pset.HasProperties or ()}
        for product in rel.RelatedObjects:
            label = values.get("Element") if isinstance(values.get("Element"), str) else product.Name
            found.append(_Found(str(label or "transition"), product, values))
    return found


def _number(values: dict, key: str, where: str) -> float:
    value = values.get(key)
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise FormatError(f"{where}: property {key} = {shown(value)} must be a finite number")
    check_magnitude(f"property {key}", value, LIMITS, FormatError, prefix=f"{where}: ", lower=False)
    return float(value)


def _numbers(values: dict, key: str, where: str, most: int) -> np.ndarray:
    value = values.get(key)
    if not isinstance(value, tuple) or len(value) > most:
        size = "missing" if value is None else f"{len(value)} values" if isinstance(value, tuple) else shown(value)
        raise FormatError(f"{where}: property {key} must be a list of at most {most} numbers, not {size}")
    if not all(isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v) for v in value):
        raise FormatError(f"{where}: property {key} must hold finite numbers")
    for i, v in enumerate(value):  # within easement's range of numbers: 1e308 would overflow the curve's arithmetic
        check_magnitude(f"property {key}[{i}]", v, LIMITS, FormatError, prefix=f"{where}: ", lower=False)
    return np.array(value, dtype=float)


def property_set_curve(product, properties: dict, source: str, limits=LIMITS):
    """The exact transition (forwards) that easement's property set :data:`CURVE_PSET` describes on ``product``.

    ``properties`` maps each property's name to its ``IfcProperty``; the curve
    is rebuilt and checked as :func:`load_ifc` does (``source`` names the file
    in messages).  The reader of other tools' alignments
    (:mod:`easement.io.ifc.read`) uses it for easement's own transitions.
    """
    values = {name: _value(prop) for name, prop in properties.items()}
    label = values.get("Element") if isinstance(values.get("Element"), str) else product.Name
    return _placed(_Found(str(label or "transition"), product, values), source, limits)


def _placed(found: _Found, source: str, limits):
    """The transition of ``found`` rebuilt (forwards) and checked against the file's geometry."""
    where = f"{source}: {CURVE_PSET} of {found.product.is_a()} {found.label!r}"
    values = found.values
    version = values.get("FormatVersion")
    if version != CURVE_PSET_VERSION:
        raise FormatError(f"{where}: FormatVersion = {shown(version)}; this easement reads version "
                          f"{CURVE_PSET_VERSION}")
    form = values.get("Form")
    if form not in FORMS:
        raise FormatError(f"{where}: Form = {shown(form)} is not known; valid forms: {', '.join(map(repr, FORMS))}")
    degree = values.get("Degree")
    if isinstance(degree, bool) or not isinstance(degree, int) or not 1 <= degree <= limits.max_degree:
        raise FormatError(f"{where}: Degree = {shown(degree)} must be a whole number from 1 to {limits.max_degree}")
    knots = _numbers(values, "Knots", where, limits.max_knots)
    ordinates = _numbers(values, "Ordinates", where, limits.max_control_points)
    reverse = values.get("Reverse", False)
    if not isinstance(reverse, bool):
        raise FormatError(f"{where}: Reverse = {shown(reverse)} must be true or false")
    try:
        curve = TransitionCurve(form, degree, _number(values, "Delta", where), knots, ordinates)
        placement = Placement(_number(values, "PlacementEasting", where), _number(values, "PlacementNorthing", where),
                              _number(values, "PlacementBearing", where))
    except EasementError as error:
        if isinstance(error, FormatError):
            raise
        raise FormatError(f"{where}: {error}") from None
    if reverse:  # in the direction of travel, as the geometry runs (and LandXML and DXF give a route's)
        from ...alignment.elements import Transition

        forward = Transition(PlacedCurve(curve, placement), True).forward().placed
        curve, placement = forward.curve, forward.placement
    placed = PlacedCurve(curve, placement, found.label)
    ends = placed.point([0.0, curve.delta])
    try:
        points = (("start", ends[0], _start_of(found.product)), ("end", ends[1], _end_of(found.product)))
    except (AttributeError, TypeError, IndexError):  # an entity or attribute the writer puts there is missing
        raise FormatError(f"{where}: the {found.product.is_a()} has no start point or geometry where easement "
                          "writes one: the file was edited after easement wrote it") from None
    for what, want, got in points:
        if got is None:
            continue
        gap = math.hypot(*(np.asarray(got[:2], dtype=float) - want))
        if not gap <= MATCH_TOLERANCE:
            raise FormatError(f"{where}: the geometry's {what} point is {gap:.6g} m from the exact curve's "
                              f"(tolerance {MATCH_TOLERANCE:g} m): the file was edited after easement wrote it")
    return placed


def _composite(alignment):
    """The horizontal ``IfcCompositeCurve`` of an alignment's representations (the base of a gradient curve)."""
    for rep in (alignment.Representation.Representations if alignment.Representation else ()):
        for item in rep.Items:
            if item.is_a("IfcGradientCurve"):
                return item.BaseCurve
            if item.is_a("IfcCompositeCurve"):
                return item
    return None


def _start_of(product):
    """(E, N) where the product's geometry starts (AttributeError if it has none)."""
    if product.is_a("IfcAlignmentSegment"):
        return product.DesignParameters.StartPoint.Coordinates
    return _composite(product).Segments[0].Placement.Location.Coordinates


def _end_of(product):
    """(E, N) where a single transition's geometry ends (its closing segment); ``None`` for a route's segment."""
    if product.is_a("IfcAlignmentSegment"):
        return None  # the start is checked; the element's end lies in a later segment
    return _composite(product).Segments[-1].Placement.Location.Coordinates


def load_ifc(path: str | os.PathLike, name: str | None = None, *, limits=None) -> PlacedCurve:
    """The exact placed transition of an IFC file written by easement.

    Reads :func:`write_ifc`'s files (the :data:`CURVE_PSET` of the
    ``IfcAlignment``) and :func:`~easement.io.alignment_ifc.write_alignment_ifc`'s
    (one on the first ``IfcAlignmentSegment`` of each transition), and
    checks the curve against the geometry: its start (and, for a single
    transition, its end) must be where the ``IfcCompositeCurve`` starts and
    ends, to :data:`MATCH_TOLERANCE`.  IfcOpenShell is imported here (``pip
    install 'easement[ifc]'``).

    Parameters
    ----------
    path : path-like
    name : str, optional
        Which transition, when the file holds several: the alignment's name
        (single transition) or the route element's, ``"element 3"`` (as
        :func:`~easement.io.landxml.read_landxml` names them).  Default: the
        first in the file.
    limits : Limits, optional
        Bounds on the file's size and the curve's degree, knots and control
        points; default :data:`easement.limits.LIMITS`.

    Returns
    -------
    PlacedCurve
        Knots, ordinates and placement bit for bit, named by its label; a
        route's exit transition (``Reverse``) in the direction of travel, as
        its geometry runs
        (:meth:`~easement.alignment.elements.Transition.forward`).

    Raises
    ------
    FormatError
        Missing, unreadable or too large file, not IFC 4.3, ifcopenshell
        missing, no easement transition in it (or none of that ``name``), a
        bad property, or geometry that does not match the curve.
    """
    return _load(path, name, limits)[0]


def read_ifc(path: str | os.PathLike, name: str | None = None, *, limits=None):
    """The exact NURBS of an IFC file written by easement, in map coordinates (see :func:`load_ifc`).

    Returns
    -------
    SplineData
        ``degree``, full ``knots`` on [0, 1], ``control_points`` ``(N + 1, 2)``
        (easting, northing, m), unit ``weights``; ``source`` names the file
        and the transition, and says how many there are when the file holds
        several and none was named.
    """

    placed, source = _load(path, name, limits)
    nurbs = placed.nurbs()
    return SplineData(nurbs.degree, nurbs.knots, nurbs.control_points, nurbs.weights, source=source)


def _load(path, name, limits):

    limits = LIMITS if limits is None else limits
    if name is not None and (not isinstance(name, str) or not name.strip()):
        raise FormatError(f"name = {shown(name)} must be the non-empty name of a transition in the file, or None")
    model, source = _open(path, limits)
    try:
        return _load_model(model, source, name, limits)
    except (AttributeError, TypeError, ValueError, IndexError, KeyError, RuntimeError) as error:
        if isinstance(error, EasementError):
            raise
        # A damaged file whose references point at entities of other types (tests/test_analyze_fuzz.py).
        raise FormatError(f"{source!r}: the IFC model is not as easement writes it ({type(error).__name__}: "
                          f"{shown(str(error), 80)})") from None


def _load_model(model, source, name, limits):
    found = _transitions(model)
    if not found:
        raise FormatError(f"{source!r} holds no easement transition (no {CURVE_PSET} property set): not written "
                          "by easement, or re-saved by a program that dropped it")
    labels = [f.label for f in found]
    listed = ", ".join(shown(label) for label in labels[:8]) + (
        f" and {len(labels) - 8} more" if len(labels) > 8 else "")
    note = ""
    if name is None:
        chosen = found[0]
        if len(found) > 1:
            note = f" (the first of {len(found)} transitions: {listed}; name= picks another)"
    else:
        matches = [f for f in found if f.label == name]
        if not matches:
            raise FormatError(f"{source!r}: no transition named {shown(name)}; the file holds {listed}")
        if len(matches) > 1:
            raise FormatError(f"{source!r}: {len(matches)} transitions are named {shown(name)}")
        chosen = matches[0]
    placed = _placed(chosen, repr(source), limits)
    return placed, f"{source}: {chosen.product.is_a()} {chosen.label!r}{note}"
