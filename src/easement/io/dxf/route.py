r"""DXF drawings of a whole route: the plan in one drawing, the vertical profile in a second one beside it.

:func:`write_alignment_dxf` writes a :class:`~easement.alignment.route.Route`
as two DXF files, all-or-nothing:

* ``NAME.dxf`` — the **plan**, in map coordinates (x = easting, y =
  northing, metres): every element of the horizontal alignment as the exact
  entity of its kind, in the direction of travel, one entity per element;
* ``NAME_profile.dxf`` — the **vertical profile** (only if the route has
  one; :func:`profile_drawing_path` gives the name): x = station (m), y =
  elevation (m) times ``vertical_exaggeration`` (default 1, true scale).

A second file rather than a second layout keeps each drawing in one
coordinate system (a profile's stations and elevations are not map
coordinates) and opens directly in any CAD program or viewer.  Both are DXF
R2013 in metres, made like the single-curve drawings of
:mod:`easement.io.dxf` (:func:`~easement.io.dxf.new_drawing`,
:func:`~easement.io.dxf.add_spline`, :func:`~easement.io.dxf.save_drawing`);
ezdxf is needed (``pip install 'easement[dxf]'``).

Plan
----
=========================  ============  ========================================================
layer                      colour (ACI)  entities
=========================  ============  ========================================================
``ALIGNMENT_LINE``         4 cyan        ``LINE`` from the element's start point to its end point
``ALIGNMENT_ARC``          1 red         ``ARC``: centre, radius, start and end angles
``ALIGNMENT_TRANSITION``   3 green       exact ``SPLINE`` (as :func:`easement.io.dxf.write_dxf`)
``ALIGNMENT_KEY_POINTS``   6 magenta     a ``TEXT`` "TS 1+530.113" at every key point (optional)
``ALIGNMENT_STATIONS``     8 grey        station ticks and their ``TEXT`` labels (optional)
``ALIGNMENT_POLYLINE``     5 blue        one ``LWPOLYLINE`` of the whole alignment within ``polyline_tolerance`` (optional)
``ALIGNMENT_NOTE``         7 white       a ``TEXT`` stating the approximation (with ``max_degree``)
``PAVEMENT_EDGE_LEFT``     2 yellow      a 3D ``POLYLINE`` of the left pavement edge (with a superelevation
``PAVEMENT_EDGE_RIGHT``    2 yellow      layout and a profile: easting, northing, elevation at most 1 m apart,
                                         :func:`easement.alignment.superelevation.edge_lines`); the right edge
``RAIL_LEFT``              30 orange     a 3D ``POLYLINE`` of the left rail head (with a cant layout and a
``RAIL_RIGHT``             30 orange     profile: at most 1 m apart, :func:`easement.alignment.cant.rail_lines`);
                                         the right rail head
=========================  ============  ========================================================

* An ``ARC`` runs counter-clockwise from its start angle to its end angle
  (degrees from +x, i.e. from east, in [0, 360)).  A left-turning arc is
  drawn from its start point to its end point; a **right**-turning one
  (clockwise in the direction of travel) from its end point to its start
  point, so its start angle is that of the element's end.  The angles are
  computed from the tangent directions (the radius to a point is the
  tangent turned by ∓90°), not from the coordinates, which would lose
  digits at map coordinates of 10⁶ m.
* A transition is written in the direction of travel (an exit transition,
  travelled from its end back to its start, as the same curve travelled
  forwards: :meth:`~easement.alignment.elements.Transition.forward`), with
  knots on [0, Δ], so that the SPLINE parameter is the local abscissa x in
  metres (see :mod:`easement.io.dxf` for why).
* A transition of another family (clothoid, Bloss, Helmert, cosine, sine,
  Viennese bend, cubic parabola: :class:`~easement.alignment.elements.FamilyTransition`)
  is no polynomial (the cubic parabolas aside): it is written as the
  B-spline of :func:`easement.approximation.approximate_curve` — degree
  ``max_degree`` (3 without it), the fewest control points found within
  ``spline_tolerance`` (1e-4 m without it), G1 at both ends, knots in m of
  its arc length (of the abscissa for the cubic parabolas, written
  exactly).  Its XDATA (:data:`~easement.io.dxf.XDATA_APPID`) holds
  ``"family"``, the family, the tolerance, the certified deviation (m) and
  the control-point count; the header properties :data:`FAMILY_PROPERTIES`
  hold the tolerance, the largest certified deviation and a note.
* ``max_degree`` (``easement alignment --dxf-max-degree 3``, for CAD
  programs limited to cubic splines, which leave out SPLINEs of degree 4 to
  7): every transition of a higher degree is written as its nonparametric
  approximation of that degree within ``spline_tolerance`` metres (default
  1e-4 m), with its position, tangent and curvature at both ends, so that
  the joins with the lines and arcs stay G2
  (:func:`easement.approximation.approximate`); lines and arcs are exact
  anyway.  Each approximating SPLINE carries its certified deviation in
  XDATA, the drawing states the largest one in its header properties and
  in a TEXT on ``ALIGNMENT_NOTE`` (as :mod:`easement.io.dxf` describes); the
  approximations of one drawing have at most
  :attr:`~easement.limits.Limits.max_approximation_spans` spans in all.
* ``polyline_tolerance`` (m): one LWPOLYLINE through points of the whole
  alignment in the direction of travel, nowhere farther from it than the
  tolerance: the two ends of a line; on an arc of radius R, n equal chords
  with sagitta :math:`R (1 - \cos(L / 2nR)) \le` tolerance; on a transition
  the vertices of :func:`easement.polyline.polyline_abscissae`; on a family
  transition equal chords in arc length (:func:`_spiral_chords`).
* ``station_interval`` (m): a tick across the alignment at every whole
  multiple of it and at every key point, ``tick_length`` m long, with its
  station ``km+mmm.mmm`` on the left side.  ``key_points``: the labels of the
  key points (``POB``, ``TS``, ``SC``, ``CS``, ``ST``, ``PC``, ``PT``, ``E``,
  ``I``, ``POE``) with their stations, ``text_height`` m high, 1.5
  ``tick_length`` to the left of the alignment, along its tangent.

Profile
-------
=========================  ============  ========================================================
layer                      colour (ACI)  entities
=========================  ============  ========================================================
``PROFILE_GRADE``          4 cyan        ``LINE`` per grade between its ends
``PROFILE_PARABOLA``       1 red         exact ``SPLINE`` of degree 2 (control points BVC, VPI, EVC)
``PROFILE_POLYNOMIAL``     3 green       exact ``SPLINE`` of the polynomial vertical curve
``PROFILE_VPI``            8 grey        ``LWPOLYLINE`` through the VPIs (the tangent polygon)
``PROFILE_LABELS``         6 magenta     ``TEXT`` labels of the profile's key points (optional)
``PROFILE_NOTE``           7 white       ``TEXT``: the axes and the exaggeration; a second one for any approximation
=========================  ============  ========================================================

A vertical curve is the graph of :math:`z = z_{BVC} + y(s - s_{BVC})` of a
nonparametric curve (:attr:`~easement.alignment.vertical.VerticalCurve.curve`),
so its drawing is that curve's B-spline with control points
:math:`(s_{BVC} + \xi_k, (z_{BVC} + d_k)\,e)`, e the exaggeration: scaling y
is an affine map, under which a B-spline stays exactly the same B-spline of
the mapped control points.  Knots are on [0, L], so the SPLINE parameter is
the distance from the BVC in metres.  The exaggeration is stated in the
drawing twice: the ``PROFILE_NOTE`` text and the custom header property
``easement_vertical_exaggeration`` (``$CUSTOMPROPERTY``).  The whole profile
is drawn, also where it runs beyond the ends of the horizontal alignment.

With ``max_degree``, a vertical curve of a higher degree is written as its
approximation of that degree, as in the plan: its deviation is a difference
of elevation in metres (times the exaggeration in the drawing), stated in its
XDATA, in the header properties and in the ``PROFILE_NOTE`` text.  Parabolas
(degree 2) are exact for any ``max_degree`` from 2.

When the route has no profile no profile drawing is written (an old
``NAME_profile.dxf`` from an earlier export is left as it is).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ...alignment.elements import CircularArc, FamilyTransition, Line, Transition
from ...alignment.stationing import COINCIDENT, format_station
from ...alignment.cant import rail_lines, rail_stations
from ...alignment.superelevation import edge_lines, edge_stations
from ...approximation import approximate
from ...checks import positive
from ...errors import EasementError
from ...limits import LIMITS
from ...placement import PlacedCurve
from ...polyline import MAX_VERTICES, polyline_abscissae
from ..alignment_export import route_parts as _route_parts
from ..atomic import file_path
from .drawing import (XDATA_APPID, flag, add_spline, approximation_options, mark_approximation, new_drawing,
                      require_ezdxf, save_drawing, state_approximations)

__all__ = [
    "write_alignment_dxf",
    "alignment_polyline",
    "arc_angles",
    "plan_drawing",
    "profile_drawing",
    "profile_drawing_path",
    "PLAN_LAYERS",
    "PROFILE_LAYERS",
    "EXAGGERATION_PROPERTY",
    "FAMILY_PROPERTIES",
]

#: Plan layers and their AutoCAD Color Index.
PLAN_LAYERS = {
    "ALIGNMENT_LINE": 4,
    "ALIGNMENT_ARC": 1,
    "ALIGNMENT_TRANSITION": 3,
    "ALIGNMENT_KEY_POINTS": 6,
    "ALIGNMENT_STATIONS": 8,
    "ALIGNMENT_POLYLINE": 5,
    "ALIGNMENT_NOTE": 7,
    "PAVEMENT_EDGE_LEFT": 2,
    "PAVEMENT_EDGE_RIGHT": 2,
    "RAIL_LEFT": 30,
    "RAIL_RIGHT": 30,
}
#: Profile layers and their AutoCAD Color Index.
PROFILE_LAYERS = {
    "PROFILE_GRADE": 4,
    "PROFILE_PARABOLA": 1,
    "PROFILE_POLYNOMIAL": 3,
    "PROFILE_VPI": 8,
    "PROFILE_LABELS": 6,
    "PROFILE_NOTE": 7,
}
#: Name of the custom header property that holds the profile's vertical exaggeration.
EXAGGERATION_PROPERTY = "easement_vertical_exaggeration"

_ELEMENT_LAYER = {"line": "ALIGNMENT_LINE", "arc": "ALIGNMENT_ARC", "transition": "ALIGNMENT_TRANSITION"}


def profile_drawing_path(path) -> Path:
    """The profile drawing beside a plan drawing: ``road.dxf`` → ``road_profile.dxf`` (same folder and suffix)."""
    plan = Path(file_path(path))
    return plan.with_name(f"{plan.stem}_profile{plan.suffix}")


def _layer(doc, name: str, colours: dict) -> dict:
    if name not in doc.layers:
        doc.layers.add(name, color=colours[name])
    return {"layer": name}


def _degrees(angle: float) -> float:
    """An angle in radians as degrees in [0, 360)."""
    d = math.degrees(angle) % 360.0
    return 0.0 if d >= 360.0 else d


def arc_angles(arc: CircularArc) -> tuple[float, float]:
    """DXF start and end angles (degrees counter-clockwise from east, [0, 360)) of an alignment arc.

    The radius from the centre to a point of direction φ points at φ − 90°
    on a left turn and φ + 90° on a right turn; a DXF ARC runs
    counter-clockwise, so a right turn is drawn from its end to its start.

    >>> import numpy as np
    >>> arc_angles(CircularArc((0.0, 0.0), 0.0, 1 / 100.0, 50 * np.pi))   # left, east to north
    (270.0, 0.0)
    >>> arc_angles(CircularArc((0.0, 0.0), 0.0, -1 / 100.0, 50 * np.pi))  # right, east to south: drawn end to start
    (0.0, 90.0)
    """
    k = arc.curvature_per_m
    if k > 0:
        return _degrees(arc.direction_rad - 0.5 * math.pi), _degrees(arc.end_direction - 0.5 * math.pi)
    return _degrees(arc.end_direction + 0.5 * math.pi), _degrees(arc.direction_rad + 0.5 * math.pi)


def _approximator(max_degree: int | None, tolerance: float | None):
    """``(approximate, found)``: ``approximate(curve, what)`` → the curve to write; ``found`` lists the approximations.

    The approximations share one budget of
    :attr:`~easement.limits.Limits.max_approximation_spans` spans.  Without
    ``max_degree`` the curve itself is written and nothing is recorded.
    """
    found: list = []
    used = [0]

    def run(curve, what: str):
        if max_degree is None:
            return None
        result = approximate(curve, max_degree, tolerance, max_spans=LIMITS.max_approximation_spans - used[0],
                             name="spline_tolerance", what=what)
        if not result.exact:
            used[0] += result.curve.knots.size - 2 * result.curve.degree - 1
        found.append(result)
        return result

    return run, found


def _route_note(kind: str, found: list, max_degree: int, tolerance: float) -> str:
    """The sentence stating a drawing's approximations (``kind``: transitions, vertical curves)."""
    from ...approximation import DEGREE_NAMES, metres

    done = [a for a in found if not a.exact]
    if not done:
        return f"exact SPLINEs: every one of the {len(found)} {kind} has degree {max_degree} or less"
    deviation = max(a.deviation for a in done)
    name = DEGREE_NAMES.get(max_degree, f"degree-{max_degree}")
    return (f"{len(done)} of {len(found)} {kind} as {name} approximations, max deviation {metres(deviation)} m "
            f"(tolerance {tolerance:g} m)")


def _spline(doc, msp, placed: PlacedCurve, attribs: dict, approximation) -> None:
    """The SPLINE of a placed curve, or of its approximation (marked with its XDATA)."""
    written = placed if approximation is None else PlacedCurve(approximation.curve, placed.placement, placed.name)
    nurbs = written.nurbs()
    entity = add_spline(msp, nurbs.degree, placed.curve.delta * nurbs.knots, nurbs.control_points, attribs)
    if approximation is not None and not approximation.exact:
        mark_approximation(doc, entity, approximation)


#: Custom header properties of a plan with family transitions: (tolerance m, largest certified deviation m, note).
FAMILY_PROPERTIES = ("easement_family_spline_tolerance", "easement_family_spline_deviation",
                     "easement_family_spline_note")


def _family_spline(doc, msp, element: FamilyTransition, index: int, attribs: dict, max_degree, tolerance):
    """The SPLINE of a family transition: :func:`easement.approximation.approximate_curve`, with its XDATA.

    Degree ``max_degree`` (3 without it), within ``tolerance`` m (1e-4 m
    without it), G1 at both ends; the XDATA of :data:`XDATA_APPID` holds
    ``"family"``, the family, the tolerance, the certified deviation (m) and
    the number of control points.
    """
    from ...approximation import DEFAULT_TOLERANCE, approximate_curve

    approximation = approximate_curve(element.spiral, 3 if max_degree is None else max_degree,
                                      DEFAULT_TOLERANCE if tolerance is None else tolerance,
                                      name="spline_tolerance", what=f"the transition of element {index}")
    entity = add_spline(msp, approximation.degree, approximation.knots, approximation.control_points, attribs)
    if XDATA_APPID not in doc.appids:
        doc.appids.new(XDATA_APPID)
    entity.set_xdata(XDATA_APPID, [(1000, "family"), (1000, element.family), (1040, approximation.tolerance),
                                   (1040, approximation.deviation), (1070, approximation.control_point_count)])
    return approximation


def _family_note(found: list) -> str:
    """The sentence stating a plan's family transitions and their largest certified deviation."""
    from ...approximation import metres

    deviation = max(a.deviation for a in found)
    exact = sum(a.exact for a in found)
    return (f"{len(found)} family transitions as B-splines ({exact} exact), max certified deviation "
            f"{metres(deviation)} m (tolerance {found[0].tolerance:g} m)")


def _arc_chords(arc: CircularArc, tolerance: float) -> int:
    """Fewest equal chords of an arc whose sagitta R (1 - cos(φ / 2)) is at most ``tolerance`` (m)."""
    radius = abs(arc.radius)
    if tolerance >= radius:
        half = 0.5 * math.pi  # a chord of a half circle is R from the arc
    else:
        half = math.acos(1.0 - tolerance / radius)
    return max(1, math.ceil(arc.length / radius / (2.0 * half)))


def _spiral_chords(element: FamilyTransition, tolerance: float) -> int:
    r"""Fewest equal chords (in arc length) of a family transition that stay within ``tolerance`` m of it.

    A piece of arc length h of a curve with :math:`|\kappa| \le K` and
    :math:`Kh \le \pi` is within :math:`(1 - \cos(Kh/2))/K \le K h^2/8` of
    its chord (Schur's comparison theorem: the circle of curvature K bends
    farthest), so :math:`h = \sqrt{8\,\text{tol}/K}` will do.
    """
    k = abs(element.max_abs_curvature()[1])  # (s, signed κ) where |κ| is largest
    if k == 0.0:
        return 1
    return max(1, math.ceil(element.length / math.sqrt(8.0 * tolerance / k)), math.ceil(element.length * k / math.pi))


def alignment_polyline(horizontal, tolerance: float) -> np.ndarray:
    """Vertices ``(n, 2)`` (map m) of a polyline within ``tolerance`` m of a horizontal alignment.

    In the direction of travel, one element after the other (the shared end
    points once): a line's two ends; :func:`_arc_chords` equal chords of an
    arc; the vertices of :func:`easement.polyline.polyline_abscissae` on a
    transition.  Every vertex is a point of the alignment.
    """
    pieces = []
    count = 0
    for row in horizontal.elements:
        g = row.geometry
        if isinstance(g, Line):
            points = np.array([g.start_point, g.end_point])
        elif isinstance(g, CircularArc):
            n = _arc_chords(g, tolerance)
            count += n  # before the vertices are made: a tiny tolerance on a long arc is refused, not built
            if count > MAX_VERTICES:
                break
            points = np.asarray(g.point(np.linspace(0.0, g.length, n + 1)), dtype=float)
        elif isinstance(g, FamilyTransition):  # equal chords of arc length h: sagitta <= K h²/8 (Schur)
            n = _spiral_chords(g, tolerance)
            count += n
            if count > MAX_VERTICES:
                break
            points = np.asarray(g.point(np.linspace(0.0, g.length, n + 1)), dtype=float)
        else:
            placed = g.forward().placed
            points = placed.point(polyline_abscissae(placed.curve, tolerance, name="polyline_tolerance"))
            count += len(points)
        if count > MAX_VERTICES:
            break
        if pieces and np.hypot(*(pieces[-1][-1] - points[0])) <= COINCIDENT:
            points = points[1:]
        pieces.append(points)
    else:
        return np.concatenate(pieces)
    raise EasementError(f"polyline_tolerance = {tolerance!r} m needs more than {MAX_VERTICES} vertices on this "
                        "alignment; use a larger tolerance")


def plan_drawing(ezdxf, route, *, station_interval: float | None = None, tick_length: float = 4.0,
                 text_height: float = 2.0, key_points: bool = True, max_degree: int | None = None,
                 spline_tolerance: float | None = None, polyline_tolerance: float | None = None):
    """The plan drawing of a route, not yet written; see the module documentation.

    Parameters
    ----------
    ezdxf : module
        The ezdxf module (:func:`~easement.io.dxf.require_ezdxf`).
    route : Route
    station_interval : float, optional
        m: ticks and station labels every whole multiple of it and at the key points.
    tick_length : float
        m: length of a tick across the alignment; key point labels stand
        1.5 tick lengths to the left of the alignment, station labels half a tick.
    text_height : float
        m: height of the key point labels (station labels: half of it).
    key_points : bool
        Label the key points.
    max_degree : int, optional
        Write the transitions of a higher degree as approximations of this
        degree (checked: see :func:`~easement.io.dxf.approximation_options`).
    spline_tolerance : float, optional
        m: their largest deviation (checked; 1e-4 m when ``max_degree`` is given).
    polyline_tolerance : float, optional
        m: also draw :func:`alignment_polyline` on ``ALIGNMENT_POLYLINE``.

    Returns
    -------
    ezdxf.document.Drawing
        Entities in map coordinates (m), one per element in the direction of travel first.
    """
    horizontal, _, name = _route_parts(route)
    approximated, found = _approximator(max_degree, spline_tolerance)
    doc = new_drawing(ezdxf)
    msp = doc.modelspace()
    families: list = []
    for row in horizontal.elements:
        g = row.geometry
        attribs = _layer(doc, _ELEMENT_LAYER[row.kind], PLAN_LAYERS)
        if isinstance(g, Line):
            msp.add_line(_xyz(g.start_point), _xyz(g.end_point), dxfattribs=attribs)
        elif isinstance(g, CircularArc):
            start, end = arc_angles(g)
            msp.add_arc(_xyz(g.center), abs(g.radius), start, end, dxfattribs=attribs)
        elif isinstance(g, Transition):
            placed = g.forward().placed
            _spline(doc, msp, placed, attribs, approximated(placed.curve, f"the transition of element {row.index}"))
        elif isinstance(g, FamilyTransition):  # a family's spiral: its certified B-spline
            families.append(_family_spline(doc, msp, g, row.index, attribs, max_degree, spline_tolerance))
        else:
            raise EasementError(f"horizontal element {row.index} is a {type(g).__name__}; expected a line, an arc "
                                "or a transition")
    if key_points:
        attribs = _layer(doc, "ALIGNMENT_KEY_POINTS", PLAN_LAYERS)
        for key in horizontal.key_points:
            _label(msp, f"{key.label} {format_station(key.station)}", horizontal, key.station, 1.5 * tick_length,
                   text_height, attribs)
    if station_interval is not None:
        attribs = _layer(doc, "ALIGNMENT_STATIONS", PLAN_LAYERS)
        stations = np.concatenate([horizontal.regular_stations(station_interval),
                                   [k.station for k in horizontal.key_points]])
        stations = np.unique(stations)
        stations = stations[np.concatenate([[True], np.diff(stations) > COINCIDENT])]
        ends = horizontal.offset_point(stations[:, None], np.array([0.5, -0.5]) * tick_length)
        for station, (left, right) in zip(stations, ends):
            msp.add_line(_xyz(left), _xyz(right), dxfattribs=attribs)
            _label(msp, format_station(float(station)), horizontal, float(station), 0.5 * tick_length,
                   0.5 * text_height, attribs)
    if polyline_tolerance is not None:
        msp.add_lwpolyline(alignment_polyline(horizontal, polyline_tolerance).tolist(), format="xy",
                           dxfattribs=_layer(doc, "ALIGNMENT_POLYLINE", PLAN_LAYERS))
    if route.superelevation is not None and route.profile is not None:  # issue 13: the pavement edges in 3D
        edges = edge_lines(route, edge_stations(route))
        for layer, points in zip(("PAVEMENT_EDGE_LEFT", "PAVEMENT_EDGE_RIGHT"), edges):
            msp.add_polyline3d(points.tolist(), dxfattribs=_layer(doc, layer, PLAN_LAYERS))
    if route.cant is not None and route.profile is not None:  # issue 13: the rail heads in 3D
        for layer, points in zip(("RAIL_LEFT", "RAIL_RIGHT"), rail_lines(route, rail_stations(route))):
            msp.add_polyline3d(points.tolist(), dxfattribs=_layer(doc, layer, PLAN_LAYERS))
    doc.header.custom_vars.append("easement_route", name)
    if families:
        deviation = max(a.deviation for a in families)
        tolerance = families[0].tolerance
        for key, value in zip(FAMILY_PROPERTIES, (repr(float(tolerance)), repr(float(deviation)),
                                                  _family_note(families))):
            doc.header.custom_vars.append(key, value)
    if max_degree is not None:
        state_approximations(doc, found, max_degree, spline_tolerance,
                             _route_note("transitions", found, max_degree, spline_tolerance), text_height,
                             "ALIGNMENT_NOTE", PLAN_LAYERS["ALIGNMENT_NOTE"])
    return doc


def _label(msp, text: str, horizontal, station: float, offset: float, height: float, attribs: dict) -> None:
    """A TEXT ``offset`` m left of the alignment at ``station``, along the tangent."""
    point = horizontal.offset_point(station, offset)
    rotation = _degrees(float(horizontal.direction(station)))
    entity = msp.add_text(text, height=height, rotation=rotation, dxfattribs=attribs)
    entity.set_placement(_xyz(point))


def profile_drawing(ezdxf, route, *, vertical_exaggeration: float = 1.0, text_height: float = 2.0,
                    key_points: bool = True, max_degree: int | None = None, spline_tolerance: float | None = None):
    """The profile drawing of a route with a profile, not yet written; see the module documentation.

    Parameters
    ----------
    ezdxf : module
    route : Route
        With a profile (else an :class:`EasementError`).
    vertical_exaggeration : float
        e > 0: the drawing's y is the elevation (m) times e.
    text_height : float
        m: height of the labels and of the note.
    key_points : bool
        Label the profile's key points (BVC, VPI, EVC, HIGH, LOW, START, END).
    max_degree, spline_tolerance : optional
        As for :func:`plan_drawing`, for the vertical curves (the deviation
        is one of elevation, in m).

    Returns
    -------
    ezdxf.document.Drawing
        x = station (m), y = elevation × e; one entity per profile element first, in station order.
    """
    _, profile, name = _route_parts(route)
    if profile is None:
        raise EasementError(f"route {name!r} has no vertical profile to draw")
    e = vertical_exaggeration
    approximated, found = _approximator(max_degree, spline_tolerance)
    doc = new_drawing(ezdxf)
    msp = doc.modelspace()
    for number, element in enumerate(profile.elements):
        if element.curve is None:
            z0 = element.elevation_start
            z1 = z0 + element.grade_start * element.length
            msp.add_line((element.start, z0 * e, 0.0), (element.end, z1 * e, 0.0),
                         dxfattribs=_layer(doc, "PROFILE_GRADE", PROFILE_LAYERS))
        else:
            vc = element.curve
            approximation = approximated(vc.curve, f"the vertical curve of profile element {number}")
            curve = vc.curve if approximation is None else approximation.curve
            local = curve.control_points
            points = np.column_stack([vc.bvc + local[:, 0], (vc.datum + local[:, 1]) * e])
            layer = "PROFILE_PARABOLA" if vc.kind == "parabola" else "PROFILE_POLYNOMIAL"
            entity = add_spline(msp, curve.degree, curve.delta * curve.knots, points,
                                _layer(doc, layer, PROFILE_LAYERS))
            if approximation is not None and not approximation.exact:
                mark_approximation(doc, entity, approximation)
    msp.add_lwpolyline((profile.vpis * np.array([1.0, e])).tolist(), format="xy",
                       dxfattribs=_layer(doc, "PROFILE_VPI", PROFILE_LAYERS))
    if key_points:
        attribs = _layer(doc, "PROFILE_LABELS", PROFILE_LAYERS)
        for key in profile.key_points():
            text = f"{key.name} {format_station(key.station)} z = {key.elevation:.3f} m"
            entity = msp.add_text(text, height=text_height, rotation=90.0, dxfattribs=attribs)
            entity.set_placement((key.station, key.elevation * e + text_height, 0.0))
    note = (f"Vertical profile of {name}: x = station (m), y = elevation (m) x {e!r} "
            f"(vertical exaggeration {e!r}:1)")
    top = float(profile.vpis[:, 1].max()) * e
    entity = msp.add_text(note, height=text_height, dxfattribs=_layer(doc, "PROFILE_NOTE", PROFILE_LAYERS))
    entity.set_placement((profile.start, top + 10.0 * text_height, 0.0))
    doc.header.custom_vars.append("easement_route", name)
    doc.header.custom_vars.append(EXAGGERATION_PROPERTY, repr(float(e)))
    if max_degree is not None:
        state_approximations(doc, found, max_degree, spline_tolerance,
                             _route_note("vertical curves", found, max_degree, spline_tolerance), text_height,
                             "PROFILE_NOTE", PROFILE_LAYERS["PROFILE_NOTE"])
    return doc


def write_alignment_dxf(path, route, *, station_interval: float | None = None, tick_length: float = 4.0,
                        text_height: float = 2.0, key_points: bool = True, vertical_exaggeration: float = 1.0,
                        profile: bool = True, max_degree: int | None = None, spline_tolerance: float | None = None,
                        polyline_tolerance: float | None = None) -> list[Path]:
    """Write the plan of a route to ``path`` and its profile to ``<stem>_profile.dxf`` beside it, all-or-nothing.

    Parameters
    ----------
    path : str or os.PathLike
        The plan drawing (``.dxf``; replaced if it exists).
    route : Route
        ``route.horizontal``, ``route.profile`` (or ``None``: no profile
        drawing) and ``route.name``.
    station_interval : float, optional
        m: draw station ticks and labels every whole multiple of it and at
        the key points (layer ``ALIGNMENT_STATIONS``); default none.
    tick_length : float
        Length of a station tick across the alignment, m.
    text_height : float
        Height of the key point labels, m (station labels are half as high).
    key_points : bool
        Label the key points in plan and profile.
    vertical_exaggeration : float
        y of the profile drawing = elevation × this, > 0 (default 1: true scale).
    profile : bool
        Write the profile drawing when the route has a profile.
    max_degree : int, optional
        1 to 7: write transitions and vertical curves of a higher degree as
        their approximations of this degree (3 for CAD programs limited to
        cubic splines); default: every curve exact.
    spline_tolerance : float, optional
        m, > 0: the largest deviation of those approximations (default 1e-4
        m); only with ``max_degree``.
    polyline_tolerance : float, optional
        m, > 0: also draw the plan as one polyline within this distance
        (layer ``ALIGNMENT_POLYLINE``).

    Returns
    -------
    list of Path
        The files written: the plan and, with a profile, the profile drawing.

    Raises
    ------
    EasementError
        Bad arguments, ezdxf missing, or a file cannot be written: then
        neither file is written (the targets are untouched).
    """
    from ..export import write_staged

    name = file_path(path)
    _route_parts(route)
    if Path(name).suffix.lower() != ".dxf":
        raise EasementError(f"path = {name!r} must end in .dxf")
    folder = Path(name).parent if str(Path(name).parent) else Path(".")
    if not folder.is_dir():
        raise EasementError(f"cannot write {name!r}: folder {str(folder)!r} does not exist")
    if station_interval is not None:
        station_interval = positive("station_interval", station_interval, "m")
    tick_length = positive("tick_length", tick_length, "m")
    text_height = positive("text_height", text_height, "m")
    vertical_exaggeration = positive("vertical_exaggeration", vertical_exaggeration, "(dimensionless)")
    key_points = flag("key_points", key_points)
    profile = flag("profile", profile)
    families = any(isinstance(e.geometry, FamilyTransition) for e in _route_parts(route)[0].elements)
    max_degree, spline_tolerance = approximation_options(max_degree, spline_tolerance, families=families)
    if polyline_tolerance is not None:
        polyline_tolerance = positive("polyline_tolerance", polyline_tolerance, "m")
    ezdxf = require_ezdxf()
    approximation = {"max_degree": max_degree, "spline_tolerance": spline_tolerance}
    docs = [plan_drawing(ezdxf, route, station_interval=station_interval, tick_length=tick_length,
                         text_height=text_height, key_points=key_points, polyline_tolerance=polyline_tolerance,
                         **approximation)]
    targets = [Path(name)]
    if profile and route.profile is not None:
        docs.append(profile_drawing(ezdxf, route, vertical_exaggeration=vertical_exaggeration,
                                    text_height=text_height, key_points=key_points, **approximation))
        targets.append(profile_drawing_path(name))

    def write(staged):
        for doc, tmp in zip(docs, staged):
            save_drawing(ezdxf, doc, os.fspath(tmp))

    try:
        return write_staged([(tuple(targets), write, "DXF")])
    except OSError as err:  # the staging folder itself
        raise EasementError(f"cannot write DXF file {name!r}: {err.strerror or err}") from None


def _xyz(point) -> tuple[float, float, float]:
    return float(point[0]), float(point[1]), 0.0
