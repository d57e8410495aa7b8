r"""LandXML 1.2: a placed transition curve as an alignment, with its exact NURBS.

LandXML has no element for a polynomial or NURBS transition (its ``Spiral``
types are clothoids and named approximations), so :func:`write_landxml`
writes what every LandXML reader understands — the curve as an
``IrregularLine`` (a polyline) whose chord error is at most
``chord_tolerance`` — and the exact curve in a ``Feature`` extension that
:func:`read_landxml` and :func:`load_landxml` read back bit for bit:

.. code-block:: xml

   <LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" version="1.2" date="…" time="…">
     <Units><Metric linearUnit="meter" areaUnit="squareMeter" volumeUnit="cubicMeter"
                    temperatureUnit="celsius" pressureUnit="milliBars"
                    angularUnit="decimal degrees" directionUnit="decimal degrees"/></Units>
     <Application name="easement" version="…" manufacturer="easement"/>
     <Alignments name="transition">
       <Alignment name="transition" length="565.39…" staStart="0.0">
         <CoordGeom>
           <IrregularLine name="transition" staStart="0.0" length="…">
             <Start>N0 E0</Start><End>Nn En</End>
             <PntList2D>N0 E0 N1 E1 … Nn En</PntList2D>
           </IrregularLine>
         </CoordGeom>
         <Feature code="easement" source="easement" name="nurbs">
           <Property label="format_version" value="1"/>
           <Property label="form" value="bezier"/>             <!-- or bspline -->
           <Property label="degree" value="5"/>
           <Property label="delta" value="559.0"/>             <!-- Δ, m -->
           <Property label="knots" value="0.0 0.0 … 1.0"/>     <!-- full clamped, on [0, 1] -->
           <Property label="ordinates" value="0.0 37.26 …"/>   <!-- y_k or d_k, m, local frame -->
           <Property label="placement_easting" value="…"/>     <!-- m, the start point -->
           <Property label="placement_northing" value="…"/>    <!-- m -->
           <Property label="placement_bearing" value="…"/>     <!-- degrees clockwise from north of local +x -->
         </Feature>
       </Alignment>
     </Alignments>
   </LandXML>

**Coordinates are "northing easting"**, in that order, as LandXML wants them
(``Start``, ``End``, ``PntList2D``).  The local frame of the curve is the
paper's: the control points stand over the Greville abscissae Δ ξ_k (Eq. 12)
with the ordinates as their y, and the placement maps local (x, y) to map
(E, N) (:class:`~easement.placement.Placement`).  Every number is written in
Python's shortest round-trip form (:func:`repr`), so the Feature gives back
the same doubles.  The ``Alignment`` length is the curve's arc length; the
``IrregularLine`` length is the polyline's (shorter by far less than the
chord tolerance over the whole curve).

The polyline's vertices include both ends and every interior knot; on each
knot span they are chosen adaptively with a verified bound (see
:func:`easement.polyline.chord_error_bound`), so that no point of the curve is farther than
``chord_tolerance`` from the polyline and no vertex of the polyline farther
than that from the curve.

:func:`read_landxml` and :func:`load_landxml` also read the route files of
:mod:`easement.io.alignment_landxml`: each transition of a route is an
``IrregularLine`` whose ``Feature name="element"`` holds its exact curve.
A file with several curves (several alignments, or a route) gives the one
``name`` picks (the alignment's name, or the route element's, ``"element
3"``), or else the first, with a ``source`` that says how many there are and
names them (as :func:`easement.io.dxf.read_dxf` takes the first SPLINE).
The file is valid LandXML 1.2: ``Units/Metric`` carries every attribute the
schema requires (:data:`METRIC_UNITS`), checked in the tests against the
schema (``tests/data/landxml/``).
"""

from __future__ import annotations

import datetime as _dt
import math
import numbers
import os
import xml.etree.ElementTree as ET
from typing import NamedTuple

import numpy as np

from ...construct import FORMS
from ...curves import TransitionCurve
from ...errors import EasementError, FormatError
from ...placement import PlacedCurve, Placement
from ...checks import positive
from ...limits import shown
from ...polyline import polyline_abscissae
from ..atomic import write_bytes
from ...nurbs import SplineData
from .document import FEATURE_CODE, MATCH_TOLERANCE, METRIC_UNITS, NAMESPACE, landxml_root, ne, num, parse_file, q, w

__all__ = ["write_landxml", "read_landxml", "load_landxml", "landxml_root",
           "NAMESPACE", "FEATURE_CODE", "FEATURE_VERSION", "MATCH_TOLERANCE", "METRIC_UNITS"]

#: Version of the Feature's property set.
FEATURE_VERSION = 1
_PROPERTIES = ("format_version", "form", "degree", "delta", "knots", "ordinates",
               "placement_easting", "placement_northing", "placement_bearing")


def _tree(placed: PlacedCurve, chord_tolerance: float, name: str, start_station: float, timestamp) -> ET.ElementTree:
    curve, p = placed.curve, placed.placement
    x = polyline_abscissae(curve, chord_tolerance, name="chord_tolerance")
    vertices = placed.point(x)
    polyline_length = float(np.sum(np.hypot(*np.diff(vertices, axis=0).T)))
    when = timestamp if timestamp is not None else _dt.datetime.now()

    root = landxml_root(when)
    alignments = ET.SubElement(root, w("Alignments"), {"name": name})
    alignment = ET.SubElement(alignments, w("Alignment"), {
        "name": name, "length": num(curve.length()), "staStart": num(start_station),
        "desc": f"{curve.form}, degree {curve.degree}",
    })
    geometry = ET.SubElement(alignment, w("CoordGeom"))
    line = ET.SubElement(geometry, w("IrregularLine"), {
        "name": name, "staStart": num(start_station), "length": num(polyline_length),
        "desc": f"polyline, chord error <= {chord_tolerance!r} m",
    })
    ET.SubElement(line, w("Start")).text = ne(vertices[0])
    ET.SubElement(line, w("End")).text = ne(vertices[-1])
    ET.SubElement(line, w("PntList2D")).text = ne(vertices)
    feature = ET.SubElement(alignment, w("Feature"), {"code": FEATURE_CODE, "source": "easement", "name": "nurbs"})
    values = {
        "format_version": str(FEATURE_VERSION),
        "form": curve.form,
        "degree": str(int(curve.degree)),
        "delta": num(curve.delta),
        "knots": " ".join(map(num, curve.knots)),
        "ordinates": " ".join(map(num, curve.ordinates)),
        "placement_easting": num(p.easting),
        "placement_northing": num(p.northing),
        "placement_bearing": num(p.bearing),
    }
    for label in _PROPERTIES:
        ET.SubElement(feature, w("Property"), {"label": label, "value": values[label]})
    tree = ET.ElementTree(root)
    ET.indent(tree, space="  ")
    return tree


def write_landxml(path: str | os.PathLike, placed: PlacedCurve, *, chord_tolerance: float = 0.001,
                  name: str | None = None, start_station: float = 0.0,
                  timestamp: _dt.datetime | None = None) -> None:
    """Write ``placed`` as a LandXML 1.2 alignment, atomically.

    Parameters
    ----------
    path : path-like
        Target file (``.xml`` by convention).
    placed : PlacedCurve
    chord_tolerance : float
        Largest distance (m) between the curve and the ``IrregularLine``, > 0.
    name : str, optional
        Name of the alignment; default ``placed.name``.
    start_station : float
        Station of the start point (``staStart``), m.
    timestamp : datetime, optional
        The file's ``date`` and ``time``; default now (local time).  Give one
        for reproducible files.
    """
    if not isinstance(placed, PlacedCurve):
        raise EasementError(f"placed is a {type(placed).__name__}, not a PlacedCurve")
    chord_tolerance = positive("chord_tolerance", chord_tolerance, "m")
    station = float(start_station) if isinstance(start_station, numbers.Real) else math.nan
    if isinstance(start_station, bool) or not math.isfinite(station):
        raise EasementError(f"start_station = {start_station!r} must be a finite number in m")
    name = placed.name if name is None else name
    if not isinstance(name, str) or not name.strip():
        raise EasementError(f"name = {name!r} must be a non-empty string")
    tree = _tree(placed, chord_tolerance, name, station, timestamp)
    text = ET.tostring(tree.getroot(), encoding="unicode")
    write_bytes(path, ('<?xml version="1.0" encoding="UTF-8"?>\n' + text + "\n").encode("utf-8"))


# ------------------------------------------------------------------- reading
def _numbers(text: str, label: str, name: str) -> np.ndarray:
    try:
        values = np.array([float(t) for t in text.split()], dtype=float)
    except ValueError:
        raise FormatError(f"{name}: Feature property {label} = {text[:60]!r} must be numbers separated by spaces") from None
    if not np.all(np.isfinite(values)):
        raise FormatError(f"{name}: Feature property {label} = {text[:60]!r} must be finite numbers")
    return values


class _Curve(NamedTuple):
    """One exact curve of a file: a single-transition Alignment's Feature, or a transition of a route."""

    label: str                 # what ``name=`` matches: the Alignment's name, or the route element's
    alignment: ET.Element
    node: ET.Element           # the Feature (single transition) or the IrregularLine (route)
    index: int                 # the element's index in the route's CoordGeom; -1 for a single transition


def _curves(root: ET.Element) -> list[_Curve]:
    """Every exact curve easement wrote in the file, in file order.

    A single-transition file (:func:`write_landxml`) has an ``Alignment`` with
    a ``Feature code="easement" name="nurbs"``; a route file
    (:func:`easement.io.alignment_landxml.write_alignment_landxml`) has one
    with ``name="alignment"``, and each transition of it is an
    ``IrregularLine`` whose ``Feature name="element"`` has ``kind`` =
    ``transition``.
    """
    found = []
    for alignment in root.iter(q("Alignment")):
        label = alignment.get("name") or "transition"
        easement = [f for f in alignment.findall(q("Feature")) if f.get("code") == FEATURE_CODE]
        found.extend(_Curve(label, alignment, f, -1) for f in easement if f.get("name") == "nurbs")
        if not any(f.get("name") == "alignment" for f in easement):
            continue
        geometry = alignment.find(q("CoordGeom"))
        tags = {q("Line"), q("Curve"), q("IrregularLine")}
        nodes = [] if geometry is None else [n for n in geometry if n.tag in tags]
        for index, node in enumerate(nodes):
            if node.tag != q("IrregularLine"):
                continue
            for feature in node.findall(q("Feature")):
                kinds = [p.get("value") for p in feature.findall(q("Property")) if p.get("label") == "kind"]
                if feature.get("code") == FEATURE_CODE and feature.get("name") == "element" and kinds == ["transition"]:
                    found.append(_Curve(node.get("name") or f"element {index}", alignment, node, index))
                    break
    return found


def _listed(labels, most: int = 8) -> str:
    """Names for a message, at most ``most`` of them (a file may hold thousands)."""
    shown_labels = ", ".join(shown(label) for label in labels[:most])
    return shown_labels + (f" and {len(labels) - most} more" if len(labels) > most else "")


def _select(root: ET.Element, name: str, wanted) -> tuple[_Curve, str]:
    """The curve ``wanted`` names (the first without a name) and a note saying which of how many it is."""
    curves = _curves(root)
    if not curves:
        raise FormatError(
            f"{name}: no Alignment with a Feature code=\"{FEATURE_CODE}\": the exact curve is not in the "
            "file (not written by easement, or a program that re-saved it dropped the Feature)"
        )
    labels = [c.label for c in curves]
    if wanted is None:
        chosen = curves[0]
        note = "" if len(curves) == 1 else (f" (the first of {len(curves)} curves: {_listed(labels)}; "
                                            "name= picks another)")
        return chosen, note
    matches = [c for c in curves if c.label == wanted]
    if not matches:
        raise FormatError(f"{name}: no curve named {shown(wanted)}; the file holds {_listed(labels)}")
    if len(matches) > 1:
        raise FormatError(f"{name}: {len(matches)} curves are named {shown(wanted)}; easement cannot tell them "
                          "apart (rename the alignments)")
    return matches[0], ""


def _parse(root: ET.Element, name: str, wanted) -> tuple[PlacedCurve, str]:
    chosen, note = _select(root, name, wanted)
    if chosen.index >= 0:  # a transition of a route: read and checked as the route reader does
        from .route import read_element

        where = f"{name}: Alignment {chosen.alignment.get('name')!r}"
        # In the direction of travel, as the IrregularLine (and a route's DXF and IFC geometry) runs.
        forward = read_element(chosen.node, chosen.index, where).forward().placed
        placed = PlacedCurve(forward.curve, forward.placement, chosen.label)
        return placed, f"Alignment {chosen.alignment.get('name')!r}, IrregularLine {chosen.label!r}{note}"
    alignment, feature = chosen.alignment, chosen.node
    values = {}
    for prop in feature.findall(q("Property")):
        label, value = prop.get("label"), prop.get("value")
        if label not in _PROPERTIES:
            raise FormatError(f"{name}: unknown Feature property {label!r}; valid: {', '.join(_PROPERTIES)}")
        if label in values:
            raise FormatError(f"{name}: Feature property {label!r} is given twice")
        if value is None:
            raise FormatError(f"{name}: Feature property {label!r} has no value attribute")
        values[label] = value
    for label in _PROPERTIES:
        if label not in values:
            raise FormatError(f"{name}: the easement Feature has no property {label!r}")
    if values["format_version"].strip() != str(FEATURE_VERSION):
        raise FormatError(f"{name}: easement Feature format_version = {values['format_version']!r}; "
                            f"this easement reads version {FEATURE_VERSION}")
    form = values["form"].strip()
    if form not in FORMS:
        raise FormatError(f"{name}: Feature property form = {form!r} is not known; valid forms: "
                            f"{', '.join(map(repr, FORMS))}")
    degree_text = values["degree"].strip()
    if not degree_text.isdigit():
        raise FormatError(f"{name}: Feature property degree = {degree_text!r} must be a whole number >= 1")
    scalars = {}
    for label in ("delta", "placement_easting", "placement_northing", "placement_bearing"):
        numbers = _numbers(values[label], label, name)
        if numbers.size != 1:
            raise FormatError(f"{name}: Feature property {label} = {values[label][:60]!r} must be one number")
        scalars[label] = float(numbers[0])
    knots = _numbers(values["knots"], "knots", name)
    ordinates = _numbers(values["ordinates"], "ordinates", name)
    element = chosen.label
    try:
        curve = TransitionCurve(form, int(degree_text), scalars["delta"], knots, ordinates)
        placement = Placement(scalars["placement_easting"], scalars["placement_northing"],
                              scalars["placement_bearing"])
    except EasementError as error:
        raise FormatError(f"{name}: easement Feature: {error}") from None
    placed = PlacedCurve(curve, placement, element)
    _check_line(alignment, placed, name)
    return placed, f"Alignment {element!r}{note}"


def _check_line(alignment: ET.Element, placed: PlacedCurve, name: str) -> None:
    """The IrregularLine's ends must be the exact curve's ends (the Feature belongs to this geometry)."""
    line = alignment.find(f"{q('CoordGeom')}/{q('IrregularLine')}")
    if line is None:
        raise FormatError(f"{name}: the easement Alignment has no CoordGeom/IrregularLine")
    ends = placed.point([0.0, placed.curve.delta])
    for tag, want in (("Start", ends[0]), ("End", ends[1])):
        node = line.find(q(tag))
        try:
            north, east = (float(t) for t in (node.text or "").split()[:2])
        except (AttributeError, ValueError):
            raise FormatError(f"{name}: IrregularLine/{tag} must hold 'northing easting'") from None
        gap = math.hypot(east - want[0], north - want[1])
        if not gap <= MATCH_TOLERANCE:
            raise FormatError(
                f"{name}: IrregularLine/{tag} is {gap:.6g} m from the easement Feature's curve "
                f"(tolerance {MATCH_TOLERANCE:g} m): the geometry was edited after easement wrote it"
            )


def load_landxml(path: str | os.PathLike, name: str | None = None) -> PlacedCurve:
    """The placed curve of a LandXML file written by easement, exact.

    Reads the files of :func:`write_landxml` (one transition per
    ``Alignment``) and of
    :func:`~easement.io.alignment_landxml.write_alignment_landxml` (a route:
    each transition is an ``IrregularLine`` of its ``CoordGeom``).

    Parameters
    ----------
    path : path-like
    name : str, optional
        Which curve to read when the file holds several: the ``Alignment``'s
        name for a single-transition alignment, the ``IrregularLine``'s name
        (``"element 1"``, …) for a transition of a route.  Default: the
        first in the file (as :func:`~easement.io.dxf.read_dxf` takes the
        first SPLINE); :func:`read_landxml`'s ``source`` then says how many
        there are and names them.

    Returns
    -------
    PlacedCurve
        The knots, ordinates and placement of the Feature bit for bit; named
        after its alignment (single transition) or its route element.  A
        route's transition is given in the direction of travel
        (:meth:`~easement.alignment.elements.Transition.forward`: an exit
        transition, stored travelled from x = Δ back to 0, as the exactly
        reversed curve), as its ``IrregularLine`` runs.

    Raises
    ------
    FormatError
        Missing file, malformed XML, not LandXML 1.2, not in metres, no (or
        an incomplete) easement Feature, no curve of that ``name`` (the
        message lists those in the file), or a polyline that does not start
        and end on the Feature's curve.
    """
    root, source = parse_file(path)
    return _parse(root, source, _wanted(name))[0]


def read_landxml(path: str | os.PathLike, name: str | None = None, *, limits=None) -> SplineData:
    """The exact NURBS of a LandXML file written by easement, in map coordinates.

    Parameters are those of :func:`load_landxml`, and ``limits``
    (:data:`easement.limits.LIMITS` by default): the file is a regular file
    of at most ``max_file_bytes``, and the Feature's ``knots``, ``ordinates``
    and ``degree`` are counted against ``max_knots``, ``max_control_points``
    and ``max_degree`` before they are converted.

    Returns
    -------
    SplineData
        ``degree``, full ``knots`` on [0, 1], ``control_points`` ``(N + 1, 2)``
        (easting, northing, m), unit ``weights``; ``source`` names the file
        and the curve (and, when the file holds several and none was named,
        says so and lists them).
    """
    from ...limits import LIMITS
    from ..files import over_limit

    limits = LIMITS if limits is None else limits
    root, source = parse_file(path, limits)
    bounds = {"knots": "max_knots", "ordinates": "max_control_points", "degree": "max_degree"}
    for prop in root.iter(q("Property")):  # counted, not converted: split at most bound + 1 times
        label = prop.get("label")
        if label in bounds:
            bound = getattr(limits, bounds[label])
            text = prop.get("value") or ""
            if label == "degree" and text.strip().isdigit() and (len(text.strip()) > 9 or int(text) > bound):
                raise FormatError(f"{source}: Feature property degree = {shown(text.strip())} is "
                                  + over_limit("max_degree", limits))
            if label != "degree" and len(text.split(maxsplit=bound)) > bound:
                raise FormatError(f"{source}: Feature property {label} has "
                                  + over_limit(bounds[label], limits, " numbers"))
    placed, where = _parse(root, source, _wanted(name))
    nurbs = placed.nurbs()
    return SplineData(nurbs.degree, nurbs.knots, nurbs.control_points, nurbs.weights,
                      source=f"{source}: {where}", limits=limits)


def _wanted(name):
    if name is not None and (not isinstance(name, str) or not name.strip()):
        raise FormatError(f"name = {shown(name)} must be the non-empty name of a curve in the file, or None")
    return name
