r"""LandXML 1.2 cant: a route's :class:`~easement.alignment.cant.CantLayout` as ``Cant`` with ``CantStation``\ s.

:func:`write_cant` adds to an ``Alignment`` the ``Cant`` element LandXML 1.2
gives a railway's cant (the official schema: ``Cant`` in ``Alignment``, a
sequence of ``CantStation`` and ``SpeedStation``, then ``Feature``), and
:func:`read_cant` reads it back, from easement's files exactly and from other
tools' files as they state it.

What is written
---------------
``<Cant name gauge rotationPoint desc>``: ``gauge`` the layout's
``rail_distance`` (m; LandXML's "rail to rail distance"), ``rotationPoint``
``center`` (axis ``"centreline"``) or ``insideRail`` (``"inner_rail"``).  One
``CantStation`` where each segment starts and one at the end of the last:
``station`` (m), ``appliedCant`` the cant's magnitude in **millimetres** (the
schema's unit for a metric file), ``curvature`` the side it banks (``ccw``
for D > 0, a left turn; ``cw`` for D < 0; at D = 0 the side of the segment's
other end), and ``transitionType`` (the schema's ``spiralType``) on the
station where a ramp begins: the ramp's law from this station to the next
(:data:`TRANSITION_TYPES`: ``clothoid`` the linear ramp, ``bloss``,
``biquadratic`` Helmert's, ``cosine``, ``sinusoid`` the sine, ``weinerBogen``
the Viennese bend's); a station without one begins constant cant.  Where the
cant jumps between segments, two stations stand at the junction.  A
``Feature code="easement" name="cant"`` holds the layout exactly (every
number in metres as Python's shortest round-trip text).  ``SpeedStation`` is
not written (easement's route carries no speed diagram).

A ``"curvature"`` ramp under one of the paper's polynomial transitions has
no ``spiralType`` (its cant follows the curvature of a graph :math:`y(x)`) and
is refused, naming ``cant.segments[i]``; under a family transition it is the
family's law exactly and is written with its type.

What is read
------------
easement's own ``Cant`` (with its Feature) is rebuilt from the Feature and
checked against the stations (1e-9 m): a file edited since is refused, naming
the station.  Another tool's ``Cant`` is read from its stations: the cant
:math:`D = \pm\,` ``appliedCant`` / 1000 (+ for ``ccw``), each interval a
segment with the law of its first station's ``transitionType`` (no type:
constant where the cants are equal, else linear, with a note), two stations at
one station a jump; a ``spiralType`` that is no cant law here, or a
``rotationPoint`` other than ``center`` and ``insideRail`` (read about the
centreline), is noted.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

from ...errors import EasementError, FormatError
from .document import FEATURE_CODE, num, q

__all__ = ["TRANSITION_TYPES", "ROTATION_POINTS", "write_cant", "read_cant", "CANT_TOLERANCE"]

#: The ``spiralType`` of a cant ramp's law (``transitionType`` of the ``CantStation`` that begins it).
TRANSITION_TYPES = {"clothoid": "clothoid", "bloss": "bloss", "helmert": "biquadratic", "cosine": "cosine",
                    "sine": "sinusoid", "viennese-bend": "weinerBogen"}
_LAWS = {kind: shape for shape, kind in TRANSITION_TYPES.items()}
#: ``rotationPoint`` of each axis of rotation.
ROTATION_POINTS = {"centreline": "center", "inner_rail": "insideRail"}
_AXES = {point: axis for axis, point in ROTATION_POINTS.items()}
#: m: the largest difference between easement's Feature and its CantStations accepted on reading.
CANT_TOLERANCE = 1e-9
_MM = 1000.0


def _law(k: int, seg) -> str:
    """The cant law of ``cant.segments[k]``: its shape, a family's for a ``"curvature"`` ramp, or refused."""
    from ..ifc.cant import ramp_law  # the one rule (IFC and LandXML name the same laws)

    law, what = ramp_law(seg)
    if law is not None:
        return law
    raise EasementError(f"cant.segments[{k}] ramps with shape 'curvature' under {what} (its cant follows the "
                        "curvature), which no LandXML 1.2 spiralType states; give the segment one of the shapes "
                        f"{', '.join(TRANSITION_TYPES)}, or export the setting-out CSV",
                        field=f"cant.segments[{k}].shape", value="curvature")


def write_cant(alignment: ET.Element, layout, name: str) -> ET.Element:
    """Add the ``Cant`` of ``layout`` (a :class:`~easement.alignment.cant.CantLayout`) to ``alignment``; return it.

    Raises
    ------
    EasementError
        A ``"curvature"`` ramp LandXML cannot state, naming ``cant.segments[i].shape``.
    """
    laws = [_law(k, seg) for k, seg in enumerate(layout.segments)]
    node = ET.SubElement(alignment, "Cant", {
        "name": name, "gauge": num(layout.rail_distance), "rotationPoint": ROTATION_POINTS[layout.axis],
        "desc": f"{len(layout.segments)} cant segments about the {layout.axis.replace('_', ' ')}; appliedCant in mm "
                "(exact data in the easement Feature)"})

    def station(at: float, cant: float, other: float, law: str | None):
        side = cant if cant != 0.0 else other
        attributes = {"station": num(at), "appliedCant": num(abs(cant) * _MM), "curvature": "cw" if side < 0 else "ccw"}
        if law is not None:
            attributes["transitionType"] = TRANSITION_TYPES[law]
        ET.SubElement(node, "CantStation", attributes)

    previous = None
    for seg, law in zip(layout.segments, laws):
        if previous is not None and previous.end_cant != seg.start_cant:  # a jump: the end before it, too
            station(seg.start_station, previous.end_cant, previous.start_cant, None)
        station(seg.start_station, seg.start_cant, seg.end_cant, None if law == "constant" else law)
        previous = seg
    station(previous.end_station, previous.end_cant, previous.start_cant, None)
    feature = ET.SubElement(node, "Feature", {"code": FEATURE_CODE, "source": "easement", "name": "cant"})
    values = {"rail_distance": num(layout.rail_distance), "axis": layout.axis,
              "stations": " ".join(num(s.start_station) for s in layout.segments),
              "lengths": " ".join(num(s.length) for s in layout.segments),
              "start_cants": " ".join(num(s.start_cant) for s in layout.segments),
              "end_cants": " ".join(num(s.end_cant) for s in layout.segments), "shapes": " ".join(laws)}
    for label, value in values.items():
        ET.SubElement(feature, "Property", {"label": label, "value": value})
    return node


# ------------------------------------------------------------------- reading
def _number(node: ET.Element, attribute: str, where: str, required: bool = True) -> float | None:
    text = node.get(attribute)
    if text is None:
        if required:
            raise FormatError(f"{where}: missing attribute {attribute}", field=attribute)
        return None
    try:
        value = float(text.strip())
    except ValueError:
        raise FormatError(f"{where}: attribute {attribute} = {text[:40]!r} is not a number (xs:double)",
                          field=attribute, value=text[:40]) from None
    if not math.isfinite(value):
        raise FormatError(f"{where}: attribute {attribute} = {text[:40]!r} must be a finite number", field=attribute,
                          value=text[:40])
    return value


def _stations(node: ET.Element, where: str, scale: float, cant_unit: float) -> list[tuple]:
    """(station m, cant m, transitionType or None, where) of each ``CantStation``, in file order."""
    out = []
    for i, child in enumerate(node.findall(q("CantStation"))):
        at = f"{where}, CantStation {i}"
        station = _number(child, "station", at) * scale
        applied = _number(child, "appliedCant", at)
        side = child.get("curvature")
        if side not in ("cw", "ccw"):
            raise FormatError(f"{at}: attribute curvature = {side!r} must be 'cw' or 'ccw'", field="curvature",
                              value=side)
        out.append((station, math.copysign(abs(applied) * cant_unit, -1.0 if side == "cw" else 1.0) + 0.0,
                    child.get("transitionType"), at))
    return out


def _from_stations(stations, where: str, notes: list) -> list[tuple[float, float, float, float, str]]:
    """Segments ``(start station, length, start cant, end cant, shape)`` from the stations."""
    out = []
    for (s0, d0, kind, at), (s1, d1, _, _) in zip(stations, stations[1:]):
        if s1 < s0:
            raise FormatError(f"{at}: station {s0!r} m is after the next one, {s1!r} m: CantStations run in station "
                              "order", field="station", value=s0)
        if s1 == s0:
            continue  # a jump of the cant at s0
        if kind is None:
            shape = "constant" if d0 == d1 else "clothoid"
            if d0 != d1:
                notes.append(f"{at}: no transitionType between cants {d0!r} and {d1!r} m; read as a linear ramp")
        elif kind in _LAWS:
            shape = _LAWS[kind]
        else:
            shape = "clothoid"
            notes.append(f"{at}: transitionType {kind!r} is no cant law easement has ({', '.join(_LAWS)}); read as "
                         "a linear ramp")
        out.append((s0, s1 - s0, d0, d1, shape))
    return out


def read_cant(alignment: ET.Element, where: str, notes: list, scale: float = 1.0, cant_unit: float = 1.0 / _MM):
    """The ``Cant`` of ``alignment`` as a :class:`~easement.alignment.cant.CantLayout`, or ``None`` without one.

    ``scale`` is the metres of the file's length unit (stations, ``gauge``), ``cant_unit`` those of its cant
    unit (``appliedCant``: 0.001, millimetres, in a metric file; 0.0254, inches, in an imperial one).

    ``notes`` gets what is approximated (other tools' files).  A :class:`~easement.errors.FormatError` names the
    file, the alignment and the station where the cant cannot be read, or where easement's Feature and the
    stations disagree.
    """
    from ...alignment.cant import CantLayout, CantSegment

    nodes = alignment.findall(q("Cant"))
    if not nodes:
        return None
    if len(nodes) > 1:
        notes.append(f"{where}: {len(nodes)} Cant elements; the first is read")
    node = nodes[0]
    where = f"{where}, Cant {node.get('name')!r}"
    rail = _number(node, "gauge", where) * scale
    point = node.get("rotationPoint", "center")
    axis = _AXES.get(point)
    if axis is None:
        axis = "centreline"
        notes.append(f"{where}: rotationPoint {point!r} is no axis easement has (center, insideRail); read about the "
                     "centreline")
    stations = _stations(node, where, scale, cant_unit)
    if len(stations) < 2:
        raise FormatError(f"{where}: {len(stations)} CantStation; at least two (a start and an end) are needed",
                          field="CantStation")
    features = [f for f in node.findall(q("Feature")) if f.get("code") == FEATURE_CODE and f.get("name") == "cant"]
    plain = _from_stations(stations, where, [] if features else notes)
    rows = plain
    if features:
        rows = _exact(features[0], where)
        rail, axis = rows.pop()
        if len(rows) != len(plain) or any(
                abs(a[k] - b[k]) > CANT_TOLERANCE for a, b in zip(rows, plain) for k in range(4)):
            raise FormatError(f"{where}: the CantStations are not the cant of the easement Feature (tolerance "
                              f"{CANT_TOLERANCE:g} m): the file was edited after easement wrote it", field="CantStation")
    try:
        return CantLayout(tuple(CantSegment(*row) for row in rows), rail, axis)
    except EasementError as error:
        raise FormatError(f"{where}: {error}", field=error.field, value=error.value) from None


def _exact(feature: ET.Element, where: str) -> list:
    """The segments of easement's Feature, then ``(rail_distance, axis)``."""
    values = {p.get("label"): p.get("value") or "" for p in feature.findall(q("Property"))}
    where = f"{where}, easement Feature"
    try:
        columns = [[float(t) for t in values[k].split()] for k in ("stations", "lengths", "start_cants", "end_cants")]
        shapes = values["shapes"].split()
        rail, axis = float(values["rail_distance"]), values["axis"]
    except (KeyError, ValueError) as error:
        raise FormatError(f"{where}: {error} is missing or not numbers", field="Feature") from None
    if len({len(c) for c in columns} | {len(shapes)}) != 1:
        raise FormatError(f"{where}: stations, lengths, start_cants, end_cants and shapes differ in number",
                          field="Feature")
    return [*zip(*columns, shapes), (rail, axis)]
