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
"""

from __future__ import annotations

import datetime as _dt
import math
import numbers
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ..construct import FORMS
from ..curves import TransitionCurve
from ..errors import EasementError, FormatError
from ..placement import PlacedCurve, Placement
from ..checks import positive
from ..polyline import polyline_abscissae
from .atomic import write_bytes
from .nurbs import SplineData

__all__ = ["write_landxml", "read_landxml", "load_landxml",
           "NAMESPACE", "FEATURE_CODE", "FEATURE_VERSION", "MATCH_TOLERANCE"]

#: The LandXML 1.2 namespace (the version of the file is its namespace).
NAMESPACE = "http://www.landxml.org/schema/LandXML-1.2"
#: ``code`` of the Feature that holds the exact curve.
FEATURE_CODE = "easement"
#: Version of the Feature's property set.
FEATURE_VERSION = 1
#: Largest accepted distance (m) between the IrregularLine's ends and the exact curve's ends on reading.
MATCH_TOLERANCE = 1e-3

_PROPERTIES = ("format_version", "form", "degree", "delta", "knots", "ordinates",
               "placement_easting", "placement_northing", "placement_bearing")


def _q(tag: str) -> str:
    return f"{{{NAMESPACE}}}{tag}"


def _num(value: float) -> str:
    return repr(float(value))


# ------------------------------------------------------------------- writing
def _ne(points) -> str:
    """Map points ``(…, 2)`` (E, N) → LandXML text "N E N E …"."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    return " ".join(f"{_num(n)} {_num(e)}" for e, n in pts)


def _w(tag: str) -> str:
    # Written unqualified under the root's default xmlns: ElementTree's default_namespace
    # option refuses unqualified attribute names, and LandXML's attributes are unqualified.
    return tag


def _tree(placed: PlacedCurve, chord_tolerance: float, name: str, start_station: float, timestamp) -> ET.ElementTree:
    from .. import __version__

    curve, p = placed.curve, placed.placement
    x = polyline_abscissae(curve, chord_tolerance, name="chord_tolerance")
    vertices = placed.point(x)
    polyline_length = float(np.sum(np.hypot(*np.diff(vertices, axis=0).T)))
    when = timestamp if timestamp is not None else _dt.datetime.now()

    root = ET.Element("LandXML", {
        "xmlns": NAMESPACE, "version": "1.2", "date": when.strftime("%Y-%m-%d"), "time": when.strftime("%H:%M:%S"),
        "language": "English", "readOnly": "false",
    })
    ET.SubElement(root, _w("Units")).append(ET.Element(_w("Metric"), {
        "linearUnit": "meter", "areaUnit": "squareMeter", "volumeUnit": "cubicMeter",
        "angularUnit": "decimal degrees", "directionUnit": "decimal degrees",
    }))
    ET.SubElement(root, _w("Application"), {
        "name": "easement", "version": __version__, "manufacturer": "easement",
        "desc": "Transition curves as nonparametric Bezier and B-spline curves (Sanchez-Reyes & Chacon 2018)",
    })
    alignments = ET.SubElement(root, _w("Alignments"), {"name": name})
    alignment = ET.SubElement(alignments, _w("Alignment"), {
        "name": name, "length": _num(curve.length()), "staStart": _num(start_station),
        "desc": f"{curve.form}, degree {curve.degree}",
    })
    geometry = ET.SubElement(alignment, _w("CoordGeom"))
    line = ET.SubElement(geometry, _w("IrregularLine"), {
        "name": name, "staStart": _num(start_station), "length": _num(polyline_length),
        "desc": f"polyline, chord error <= {chord_tolerance!r} m",
    })
    ET.SubElement(line, _w("Start")).text = _ne(vertices[0])
    ET.SubElement(line, _w("End")).text = _ne(vertices[-1])
    ET.SubElement(line, _w("PntList2D")).text = _ne(vertices)
    feature = ET.SubElement(alignment, _w("Feature"), {"code": FEATURE_CODE, "source": "easement", "name": "nurbs"})
    values = {
        "format_version": str(FEATURE_VERSION),
        "form": curve.form,
        "degree": str(int(curve.degree)),
        "delta": _num(curve.delta),
        "knots": " ".join(map(_num, curve.knots)),
        "ordinates": " ".join(map(_num, curve.ordinates)),
        "placement_easting": _num(p.easting),
        "placement_northing": _num(p.northing),
        "placement_bearing": _num(p.bearing),
    }
    for label in _PROPERTIES:
        ET.SubElement(feature, _w("Property"), {"label": label, "value": values[label]})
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
def _parse_file(path) -> tuple[ET.Element, str]:
    path = Path(path)
    name = str(path)
    if path.is_dir():
        raise FormatError(f"LandXML file {name!r} is a folder, not a file")
    try:
        with open(path, "rb") as handle:
            root = ET.parse(handle).getroot()
    except FileNotFoundError:
        raise FormatError(f"LandXML file {name!r} does not exist") from None
    except ET.ParseError as error:
        raise FormatError(f"{name}: malformed XML: {' '.join(str(error).split())}") from None
    except OSError as error:
        raise FormatError(f"cannot read LandXML file {name!r}: {error.strerror or error}") from None
    tag = root.tag
    if not tag.endswith("LandXML"):
        raise FormatError(f"{name}: the root element is <{tag}>, not <LandXML>: not a LandXML file")
    if tag != _q("LandXML"):
        found = tag[1:].split("}")[0] if tag.startswith("{") else "no namespace"
        raise FormatError(f"{name}: namespace {found!r} is not LandXML 1.2 ({NAMESPACE!r}); easement reads LandXML 1.2")
    version = root.get("version")
    if version is not None and version.strip() != "1.2":
        raise FormatError(f"{name}: LandXML version = {version!r}; easement reads version '1.2'")
    metric = root.find(f"{_q('Units')}/{_q('Metric')}")
    if metric is None or metric.get("linearUnit") != "meter":
        unit = None if metric is None else metric.get("linearUnit")
        raise FormatError(f"{name}: linear unit {unit!r} is not 'meter' (Units/Metric linearUnit); "
                            "easement reads metric files in metres")
    return root, name


def _numbers(text: str, label: str, name: str) -> np.ndarray:
    try:
        values = np.array([float(t) for t in text.split()], dtype=float)
    except ValueError:
        raise FormatError(f"{name}: Feature property {label} = {text[:60]!r} must be numbers separated by spaces") from None
    if not np.all(np.isfinite(values)):
        raise FormatError(f"{name}: Feature property {label} = {text[:60]!r} must be finite numbers")
    return values


def _feature(root: ET.Element, name: str, alignment_name):
    found = []
    for alignment in root.iter(_q("Alignment")):
        for feature in alignment.findall(_q("Feature")):
            if feature.get("code") == FEATURE_CODE:
                found.append((alignment, feature))
    if alignment_name is not None:
        found = [(a, f) for a, f in found if a.get("name") == alignment_name]
    if not found:
        which = f" named {alignment_name!r}" if alignment_name is not None else ""
        raise FormatError(
            f"{name}: no Alignment{which} with a Feature code=\"{FEATURE_CODE}\": the exact curve is not in the "
            "file (not written by easement, or a program that re-saved it dropped the Feature)"
        )
    if len(found) > 1:
        names = ", ".join(repr(a.get("name")) for a, _ in found)
        raise FormatError(f"{name}: {len(found)} easement alignments ({names}); give the name of one")
    return found[0]


def _parse(root: ET.Element, name: str, alignment_name) -> tuple[PlacedCurve, str]:
    alignment, feature = _feature(root, name, alignment_name)
    values = {}
    for prop in feature.findall(_q("Property")):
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
    element = alignment.get("name") or "transition"
    try:
        curve = TransitionCurve(form, int(degree_text), scalars["delta"], knots, ordinates)
        placement = Placement(scalars["placement_easting"], scalars["placement_northing"],
                              scalars["placement_bearing"])
    except EasementError as error:
        raise FormatError(f"{name}: easement Feature: {error}") from None
    placed = PlacedCurve(curve, placement, element)
    _check_line(alignment, placed, name)
    return placed, element


def _check_line(alignment: ET.Element, placed: PlacedCurve, name: str) -> None:
    """The IrregularLine's ends must be the exact curve's ends (the Feature belongs to this geometry)."""
    line = alignment.find(f"{_q('CoordGeom')}/{_q('IrregularLine')}")
    if line is None:
        raise FormatError(f"{name}: the easement Alignment has no CoordGeom/IrregularLine")
    ends = placed.point([0.0, placed.curve.delta])
    for tag, want in (("Start", ends[0]), ("End", ends[1])):
        node = line.find(_q(tag))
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
    """The placed curve of a LandXML file written by :func:`write_landxml`, exact.

    Parameters
    ----------
    path : path-like
    name : str, optional
        Name of the alignment to read when the file holds several easement
        alignments.

    Returns
    -------
    PlacedCurve
        The knots, ordinates and placement of the Feature bit for bit; the
        alignment's name.

    Raises
    ------
    FormatError
        Missing file, malformed XML, not LandXML 1.2, not in metres, no (or
        an incomplete) easement Feature, or a polyline that does not start
        and end on the Feature's curve.
    """
    root, source = _parse_file(path)
    return _parse(root, source, name)[0]


def read_landxml(path: str | os.PathLike, name: str | None = None) -> SplineData:
    """The exact NURBS of a LandXML file written by :func:`write_landxml`, in map coordinates.

    Returns
    -------
    SplineData
        ``degree``, full ``knots`` on [0, 1], ``control_points`` ``(N + 1, 2)``
        (easting, northing, m), unit ``weights``; ``source`` names the file
        and the alignment.
    """
    root, source = _parse_file(path)
    placed, element = _parse(root, source, name)
    nurbs = placed.nurbs()
    return SplineData(nurbs.degree, nurbs.knots, nurbs.control_points, nurbs.weights,
                      source=f"{source}: Alignment {element!r}")
