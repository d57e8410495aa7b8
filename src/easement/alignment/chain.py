r"""A horizontal alignment by elements, the way IFC's horizontal layout lists them: start point and bearing, then segments.

:func:`chain` is what :meth:`HorizontalAlignment.from_elements
<easement.alignment.horizontal.HorizontalAlignment.from_elements>` computes.
The descriptions are immutable values:

=========================  ====================================================================
:class:`LineSegment`       a straight line of ``length`` m
:class:`ArcSegment`        a circular arc of signed ``radius`` (m, + turning left) and ``length``
:class:`TransitionSegment` a transition of a ``family`` (:data:`easement.families.FAMILIES`, or
                           ``"polynomial"``: the paper's) from ``start_radius`` to
                           ``end_radius`` (signed m, ``inf`` a straight), ``length`` m along
                           the curve
:class:`SegmentStart`      an element's own start (easting, northing, bearing), as IFC and
                           LandXML files carry it
=========================  ====================================================================

Each element starts where the previous one ends, with its end direction
(G1 by construction), the first at the given start point and bearing; an
element with its own ``start`` starts there instead, and the joint before it
records the gap (m), the direction jump and the curvature jump at its station
(:class:`~easement.alignment.layout.Joint`), which the design checks report
(:func:`~easement.alignment.checks.check_alignment`).  The element table,
stationing, joints and key points are the PI layout's
(:mod:`~easement.alignment.layout`), so the value is the same
:class:`~easement.alignment.horizontal.HorizontalAlignment` a PI layout gives.

Key points follow the curvature: a transition starts at ``TS`` from a
straight (κ0 = 0) and at ``CS`` from a curve, and ends at ``ST`` on a
straight and at ``SC`` on a curve; an arc starts at ``SC`` after a transition,
``PC`` after a line, ``PCC`` (compound) or ``PRC`` (reverse) after an arc, and
ends likewise (``CS``, ``PT``, ``PCC``, ``PRC``); two lines meet at ``POT``.

Continuity promised (``Joint.continuity``): G2 at both ends of a family
transition (the curvatures are meant to match: its end radii are its
neighbours'), G2 or G3 at the paper's polynomial of case a or d, the same at
the end of an arc next to a transition, G1 at an arc's other ends and G3 at a
line's; the joint gets the lower of its two ends, as in a PI layout.

The paper's polynomial (``family="polynomial"``, with ``case``, ``form`` and
``shape``) runs between a straight and an arc: it is designed by
:func:`~easement.alignment.transition.design_transition` with its *arc length*
equal to ``length`` (``length_kind="arc"``), travelled forwards from a straight
(``start_radius`` inf) or in reverse onto one (``end_radius`` inf).

Its case ``"e"`` (Kobryń's general transition, the PI layout's
:class:`~easement.alignment.specs.GeneralTransitionSpec`) runs from a straight
to a straight (both radii inf), G3 at both ends, with no arc: it turns by
``deflection`` (signed degrees, + left) and is given by its tangent lengths
``t1``, ``t2`` (m from its start and its end to the point where its end
tangents meet) or by ``min_radius`` (m) alone (then t1 = t2).  It is laid out
by the PI layout's own construction (:func:`~easement.alignment.layout.plan_general`)
with that point at ``t1`` along the start direction, so it is the same curve a
PI layout gives (and what easement's IFC files carry, read back to 1e-9 m);
its ``length`` may be left out (None): the curve's arc length is the
element's, and a length given must agree with it within
:data:`GENERAL_LENGTH_TOLERANCE`.

>>> from easement.alignment import HorizontalAlignment
>>> bend = HorizontalAlignment.from_elements((0.0, 0.0), 90.0, [LineSegment(100.0),
...     TransitionSegment("polynomial", None, case="e", t1=250.0, t2=250.0, deflection=-20.0), LineSegment(100.0)])
>>> [(k.label, round(k.station, 3)) for k in bend.key_points if k.label in ("TS", "ST")]
[('TS', 100.0), ('ST', 596.718)]
>>> round(float(bearing_from_direction(bend.elements[1].geometry.end_direction)), 9)
110.0

>>> from easement.alignment import HorizontalAlignment
>>> road = HorizontalAlignment.from_elements((0.0, 0.0), 90.0, [
...     LineSegment(100.0), TransitionSegment("clothoid", 60.0, end_radius=-300.0),
...     ArcSegment(-300.0, 80.0), TransitionSegment("clothoid", 60.0, start_radius=-300.0), LineSegment(100.0)])
>>> [(k.label, round(k.station, 3)) for k in road.key_points]
[('POB', 0.0), ('TS', 100.0), ('SC', 160.0), ('CS', 240.0), ('ST', 300.0), ('POE', 400.0)]
>>> [j.continuity for j in road.joints], max(j.gap for j in road.joints)
(['G2', 'G2', 'G2', 'G2'], 0.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import EasementError
from ..limits import MAX_TRANSITION_LENGTH  # the families' bound (m), for a polynomial transition too
from ..placement import PlacedCurve, Placement
from ..units import bearing_from_direction, direction_from_bearing
from ..validate import finite, nonnegative, positive
from .elements import CircularArc, FamilyTransition, Line, Transition
from .layout import CONTINUITY, Piece, as_point, assemble, plan_general
from .specs import DEFAULT_SHAPE, TRANSITION_CASES, GeneralTransitionSpec, TransitionSpec, one_of
from .transition import design_transition

__all__ = ["SegmentStart", "LineSegment", "ArcSegment", "TransitionSegment", "SEGMENT_TYPES",
           "TRANSITION_FAMILIES", "ELEMENT_CASES", "GENERAL_LENGTH_TOLERANCE", "MAX_TRANSITION_LENGTH", "chain"]

#: The ``case`` of a ``"polynomial"`` :class:`TransitionSegment`: the paper's a and d (between a straight and an
#: arc) and e (its general transition, from a straight to a straight).
ELEMENT_CASES = TRANSITION_CASES + ("e",)
#: How far (m) a case-e transition's ``length``, when given, may be from its curve's arc length.
GENERAL_LENGTH_TOLERANCE = 1e-6


#: The longest transition (m) :class:`TransitionSegment` takes: 100 km (a family's positions are a quadrature of
#: panels of at most 50 m, :data:`easement.kernels.spiral.PANEL_WIDTH`; a longer one is no road's or railway's).


def _families() -> tuple[str, ...]:
    from ..families import FAMILIES

    return tuple(FAMILIES) + ("polynomial",)


#: The ``family`` names of a :class:`TransitionSegment`: every key of :data:`easement.families.FAMILIES`, then
#: ``"polynomial"`` (the paper's).
TRANSITION_FAMILIES = _families()


def _radius(name: str, value) -> float:
    """A signed radius in m (+ left); ±inf is a straight."""
    if isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, bool) and math.isinf(value):
        return float(value)
    r = finite(name, value, "m (signed: + turns left; inf for a straight)")
    if r == 0.0:
        raise EasementError(f"{name} = 0 m must be a nonzero signed radius in m (+ turns left), or inf for a "
                            "straight", field=name, value=value)
    return r


def _curvature(radius: float) -> float:
    return 0.0 if math.isinf(radius) else 1.0 / radius


@dataclass(frozen=True)
class SegmentStart:
    """An element's own start: ``easting``, ``northing`` (m) and ``bearing`` (degrees clockwise from grid north)."""

    easting: float
    northing: float
    bearing: float

    def __post_init__(self):
        for name, unit in (("easting", "m"), ("northing", "m"), ("bearing", "degrees")):
            object.__setattr__(self, name, finite(f"start.{name}", getattr(self, name), unit))


def _own_start(value) -> SegmentStart | None:
    if value is None or isinstance(value, SegmentStart):
        return value
    raise EasementError(f"start = {value!r} must be a SegmentStart(easting, northing, bearing) or None",
                        field="start", value=value)


@dataclass(frozen=True)
class LineSegment:
    """A straight line of ``length`` m (> 0); ``start`` its own start, or ``None``: where the previous ends."""

    length: float
    start: SegmentStart | None = None

    def __post_init__(self):
        object.__setattr__(self, "length", positive("length", self.length, "m"))
        object.__setattr__(self, "start", _own_start(self.start))


@dataclass(frozen=True)
class ArcSegment:
    """A circular arc of signed ``radius`` (m, + turning left) and ``length`` m along it (> 0)."""

    radius: float
    length: float
    start: SegmentStart | None = None

    def __post_init__(self):
        radius = _radius("radius", self.radius)
        if math.isinf(radius):
            raise EasementError(f"radius = {self.radius!r} m is a straight; an arc needs a finite signed radius "
                                "(use a line)", field="radius", value=self.radius)
        object.__setattr__(self, "radius", radius)
        object.__setattr__(self, "length", positive("length", self.length, "m"))
        object.__setattr__(self, "start", _own_start(self.start))


@dataclass(frozen=True)
class TransitionSegment:
    r"""A transition of a family between two curvatures.

    Parameters
    ----------
    family : str
        One of :data:`TRANSITION_FAMILIES`.
    length : float
        m along the curve, > 0, at most :data:`MAX_TRANSITION_LENGTH`; a
        family's largest |κ| times its length is at most
        :data:`easement.limits.MAX_TURNING`, checked by :class:`~easement.families.Spiral`.
    start_radius, end_radius : float
        Signed radii (m, + turning left) at its ends; ``inf`` (the default) a straight.
    start : SegmentStart or None
        Its own start, or ``None``: where the previous element ends.
    start_cant, end_cant, rail_head_distance, centre_of_gravity_height : float
        The Viennese bend's cant term (:class:`easement.families.Spiral`'s
        ``cant``, ``rail_head_distance``, ``centre_of_gravity_height``), m.
    case, form, shape
        The paper's polynomial only: case ``"a"`` (G2) or ``"d"`` (G3) between a
        straight and an arc, or ``"e"`` (G3) from a straight to a straight; form
        ``"bezier"`` or ``"bspline"``; Kobryń's C (cases a and d).
    t1, t2, min_radius, deflection
        Case ``"e"`` only: the tangent lengths (m) or the smallest radius
        (m) alone, and the signed deflection (degrees, + left, strictly
        between -180 and 180, not 0).  Its ``length`` may be None (the
        curve's arc length); both radii are inf.
    """

    family: str
    length: float
    start_radius: float = math.inf
    end_radius: float = math.inf
    start: SegmentStart | None = None
    start_cant: float = 0.0
    end_cant: float = 0.0
    rail_head_distance: float = 1.5
    centre_of_gravity_height: float = 0.0
    case: str = "a"
    form: str = "bezier"
    shape: float = DEFAULT_SHAPE
    t1: float | None = None
    t2: float | None = None
    min_radius: float | None = None
    deflection: float | None = None

    def __post_init__(self):
        from ..construct import FORMS

        one_of("family", self.family, TRANSITION_FAMILIES)
        put = object.__setattr__
        one_of("case", self.case, ELEMENT_CASES)
        if self.family == "polynomial" and self.case == "e":
            self._general()
            return
        for name in ("t1", "t2", "min_radius", "deflection"):
            if getattr(self, name) is not None:
                raise EasementError(f"{name} = {getattr(self, name)!r} is used only by the paper's general "
                                    "transition (family = \"polynomial\", case = \"e\"); leave it out",
                                    field=name, value=getattr(self, name))
        put(self, "length", positive("length", self.length, "m"))
        if self.length > MAX_TRANSITION_LENGTH:
            raise EasementError(f"length = {self.length!r} m is longer than a transition can be here "
                                f"(MAX_TRANSITION_LENGTH = {MAX_TRANSITION_LENGTH:g} m: its positions are a quadrature "
                                "of panels of at most 50 m)", field="length", value=self.length)
        put(self, "start_radius", _radius("start_radius", self.start_radius))
        put(self, "end_radius", _radius("end_radius", self.end_radius))
        if self.start_radius == self.end_radius or (math.isinf(self.start_radius) and math.isinf(self.end_radius)):
            raise EasementError(  # inf and -inf are both a straight's curvature 0
                f"start_radius = {self.start_radius!r} m and end_radius = {self.end_radius!r} m: the same curvature "
                "at both ends; a transition changes the curvature: use a line or an arc", field="end_radius",
                value=self.end_radius)
        put(self, "start", _own_start(self.start))
        for name in ("start_cant", "end_cant"):
            put(self, name, finite(name, getattr(self, name), "m"))
        put(self, "rail_head_distance", positive("rail_head_distance", self.rail_head_distance, "m"))
        put(self, "centre_of_gravity_height",
            nonnegative("centre_of_gravity_height", self.centre_of_gravity_height, "m"))
        one_of("form", self.form, FORMS)
        put(self, "shape", positive("shape", self.shape, "(dimensionless C)"))
        if self.family.startswith("cubic-parabola") and not (math.isinf(self.start_radius)
                                                             or math.isinf(self.end_radius)):
            raise EasementError(
                f"start_radius = {self.start_radius!r} m and end_radius = {self.end_radius!r} m: the {self.family} "
                "runs between a straight and an arc (the graph y = x^3/(6RL) off its straight's tangent, travelled "
                "from the straight or back onto it); give inf at one end, or another family",
                field="start_radius", value=self.start_radius)
        if self.family == "polynomial" and not (math.isinf(self.start_radius) or math.isinf(self.end_radius)):
            raise EasementError(
                f"start_radius = {self.start_radius!r} m and end_radius = {self.end_radius!r} m: the paper's "
                "polynomial runs between a straight and an arc; give inf at one end, or another family",
                field="start_radius", value=self.start_radius)

    def _general(self):
        """Check a case-e transition: straight to straight, its tangent lengths or min_radius, its deflection."""
        from ..construct import FORMS

        put = object.__setattr__
        if self.length is not None:
            put(self, "length", positive("length", self.length, "m"))
        for name in ("start_radius", "end_radius"):
            value = _radius(name, getattr(self, name))
            if not math.isinf(value):
                raise EasementError(f"{name} = {value!r} m: the paper's general transition (case e) runs from a "
                                    "straight to a straight; give inf (or leave it out), or case a or d",
                                    field=name, value=value)
            put(self, name, value)
        put(self, "start", _own_start(self.start))
        one_of("form", self.form, FORMS)
        if self.deflection is None:
            raise EasementError("deflection is missing: the paper's general transition (case e) needs its signed "
                                "deflection in degrees (+ left), strictly between -180 and 180, not 0",
                                field="deflection")
        deflection = finite("deflection", self.deflection, "degrees (+ left)")
        if not 0.0 < abs(deflection) < 180.0:
            raise EasementError(f"deflection = {self.deflection!r} degrees must be strictly between -180 and 180 "
                                "and not 0 (signed, + left)", field="deflection", value=self.deflection)
        put(self, "deflection", deflection)
        try:
            spec = GeneralTransitionSpec(t1=self.t1, t2=self.t2, min_radius=self.min_radius, form=self.form)
        except EasementError as error:
            raise EasementError(f"{error}", field=error.field or "t1", value=error.value) from None
        for name in ("t1", "t2", "min_radius"):
            put(self, name, getattr(spec, name))

    @property
    def start_curvature(self) -> float:
        """1/m (0 on a straight)."""
        return _curvature(self.start_radius)

    @property
    def end_curvature(self) -> float:
        """1/m (0 on a straight)."""
        return _curvature(self.end_radius)


#: The element descriptions :func:`chain` takes.
SEGMENT_TYPES = (LineSegment, ArcSegment, TransitionSegment)


def _polynomial(segment: TransitionSegment, point: np.ndarray, direction: float) -> Transition:
    """The paper's transition of ``segment`` (arc length = its length) starting at ``point`` in ``direction``."""
    entry = math.isinf(segment.start_radius)
    radius = segment.end_radius if entry else segment.start_radius
    # design_transition's curve ends with curvature turn/R; travelled in reverse (an exit) the route's is -turn/R.
    turn = (1 if radius > 0 else -1) * (1 if entry else -1)
    spec = TransitionSpec(length=segment.length, case=segment.case, length_kind="arc", shape=segment.shape,
                          form=segment.form)
    curve = design_transition(spec, abs(radius), turn)
    name = "entry transition" if entry else "exit transition"
    trial = Transition(PlacedCurve(curve, Placement(0.0, 0.0, 90.0), name), not entry)
    # Turn and move the trial placement so that the element starts at the point, in the direction.
    rotation = direction - trial.start_direction
    c, s = math.cos(rotation), math.sin(rotation)
    start = trial.start_point
    origin = point - np.array([c * start[0] - s * start[1], s * start[0] + c * start[1]])
    placement = Placement(float(origin[0]), float(origin[1]), 90.0 - math.degrees(rotation))
    return Transition(PlacedCurve(curve, placement, name), not entry)


def _general(segment: TransitionSegment, point: np.ndarray, direction: float):
    """The case-e transition of ``segment`` from ``point`` in ``direction``: the PI layout's own (``plan_general``)."""
    u_in = np.array([math.cos(direction), math.sin(direction)])
    turn = 1 if segment.deflection > 0 else -1
    deflection = math.radians(abs(segment.deflection))
    out = direction + turn * deflection
    u_out = np.array([math.cos(out), math.sin(out)])
    spec = GeneralTransitionSpec(t1=segment.t1, t2=segment.t2, min_radius=segment.min_radius, form=segment.form)
    where = "the general transition"
    t1 = segment.t1 if segment.min_radius is None else plan_general(spec, where, point, u_in, u_out, turn,
                                                                     deflection).t_in
    (piece,) = plan_general(spec, where, point + t1 * u_in, u_in, u_out, turn, deflection).build()
    length = piece.geometry.length
    if segment.length is not None and abs(segment.length - length) > GENERAL_LENGTH_TOLERANCE:
        raise EasementError(f"length = {segment.length!r} m, but the general transition of these t1, t2 (or "
                            f"min_radius) and deflection is {length!r} m long; give that length (within "
                            f"{GENERAL_LENGTH_TOLERANCE:g} m) or leave it out", field="length", value=segment.length)
    return piece


def _geometry(segment, point: np.ndarray, direction: float):
    """``(element, kind, radius, orders, extra)`` of one segment starting at ``point`` in ``direction`` (radians).

    ``extra``: its interior key points, ``((label, local s), ...)`` (a case-e transition's E and I, as in a PI
    layout).
    """
    if isinstance(segment, LineSegment):
        return Line(point, direction, segment.length), "line", math.inf, (CONTINUITY["line"],) * 2, ()
    if isinstance(segment, ArcSegment):
        return (CircularArc(point, direction, 1.0 / segment.radius, segment.length), "arc", segment.radius,
                (CONTINUITY["arc"],) * 2, ())
    if segment.family == "polynomial" and segment.case == "e":
        piece = _general(segment, point, direction)
        return piece.geometry, "transition", piece.radius, piece.orders, piece.extra
    ends = [r for r in (segment.start_radius, segment.end_radius) if not math.isinf(r)]
    radius = min(ends, key=abs)
    if segment.family == "polynomial":
        return _polynomial(segment, point, direction), "transition", radius, (CONTINUITY[segment.case],) * 2, ()
    from ..families import Spiral

    spiral = Spiral(segment.family, segment.length, segment.start_curvature, segment.end_curvature,
                    start=(float(point[0]), float(point[1])), start_bearing=float(bearing_from_direction(direction)),
                    cant=(segment.start_cant, segment.end_cant), rail_head_distance=segment.rail_head_distance,
                    centre_of_gravity_height=segment.centre_of_gravity_height)
    return FamilyTransition(spiral), "transition", radius, (2, 2), ()  # Spiral bounds its length and its turning


def _transition_order(segments, j: int) -> int | None:
    """The continuity a transition at ``segments[j]`` promises (None if there is none there)."""
    if not 0 <= j < len(segments) or not isinstance(segments[j], TransitionSegment):
        return None
    segment = segments[j]
    return CONTINUITY[segment.case] if segment.family == "polynomial" else 2


def _arc_label(arc: ArcSegment, other) -> str:
    """The key point where an arc meets ``other`` (the element before or after it; None at an end)."""
    if isinstance(other, TransitionSegment):
        return ""  # the transition's own label (SC, CS)
    if isinstance(other, ArcSegment):
        return "PCC" if (other.radius > 0) == (arc.radius > 0) else "PRC"
    return ""


def _labels(segments, k: int) -> tuple[str, str]:
    segment = segments[k]
    before = segments[k - 1] if k else None
    after = segments[k + 1] if k + 1 < len(segments) else None
    if isinstance(segment, TransitionSegment):
        return ("TS" if math.isinf(segment.start_radius) else "CS",
                "ST" if math.isinf(segment.end_radius) else "SC")
    if isinstance(segment, ArcSegment):
        start = "SC" if isinstance(before, TransitionSegment) else _arc_label(segment, before) or "PC"
        end = "CS" if isinstance(after, TransitionSegment) else _arc_label(segment, after) or "PT"
        return start, end
    return ("POT" if isinstance(before, LineSegment) else "", "POT" if isinstance(after, LineSegment) else "")


def chain(start, bearing, elements, start_station: float = 0.0) -> dict:
    """The alignment of :meth:`HorizontalAlignment.from_elements <easement.alignment.horizontal.HorizontalAlignment.from_elements>`.

    Parameters
    ----------
    start : (easting, northing)
        The start point, m.
    bearing : float
        The start tangent's bearing, degrees clockwise from grid north.
    elements : sequence of LineSegment, ArcSegment, TransitionSegment
        At least one, in the direction of travel.
    start_station : float
        Station of the start point, m.

    Returns
    -------
    dict
        The fields of the :class:`~easement.alignment.horizontal.HorizontalAlignment`,
        by name (``pis`` empty, ``segments`` the elements as given, ``end`` the
        last element's end point).

    Raises
    ------
    EasementError
        An element that cannot be built names it: its ``field`` is
        ``element[3].length`` (``element[i]`` in front of the segment's own key),
        and its message starts with ``element[3]``.
    """
    p0 = as_point("start", start)
    direction = float(direction_from_bearing(finite("bearing", bearing, "degrees", field="start.bearing")))
    try:
        segments = tuple(elements)
    except TypeError:
        raise EasementError(f"elements = {elements!r} must be a sequence of LineSegment, ArcSegment and "
                            "TransitionSegment", field="element") from None
    if not segments:
        raise EasementError("elements is empty; an alignment by elements needs at least one", field="element")
    pieces = []
    point = p0
    for k, segment in enumerate(segments):
        where = f"element[{k}]"
        if not isinstance(segment, SEGMENT_TYPES):
            raise EasementError(f"{where} is a {type(segment).__name__}; give a LineSegment, an ArcSegment or a "
                                "TransitionSegment", field=where)
        if segment.start is not None:
            point = np.array([segment.start.easting, segment.start.northing])
            direction = float(direction_from_bearing(segment.start.bearing))
        try:
            geometry, kind, radius, orders, extra = _geometry(segment, point, direction)
        except EasementError as error:
            moved = error.at(where)
            raise type(error)(f"{where}: {error}", field=moved.field, value=error.value) from None
        labels = _labels(segments, k)
        if isinstance(segment, ArcSegment):  # next to a transition, the arc promises the transition's continuity
            orders = tuple(_transition_order(segments, j) or o for j, o in zip((k - 1, k + 1), orders))
        pieces.append((Piece(geometry, kind, radius, labels[0], labels[1], orders, extra), None))
        point, direction = np.array(geometry.end_point), geometry.end_direction
    fields = assemble(pieces, p0, point, (), start_station)
    return {**fields, "segments": segments}
