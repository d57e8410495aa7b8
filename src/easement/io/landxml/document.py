r"""What the LandXML writers and readers of one transition (:mod:`.curve`) and of a route (:mod:`.route`) share.

The package's internal API: the namespace and units, the text of numbers
and points (:func:`num`, :func:`ne`: "N E N E …"), the qualified names of
reading (:func:`q`), the root element both writers start from
(:func:`landxml_root`) and the checked parse of a file (:func:`parse_file`).
"""

from __future__ import annotations

import datetime as _dt
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ...errors import FormatError

__all__ = ["NAMESPACE", "FEATURE_CODE", "MATCH_TOLERANCE", "METRIC_UNITS", "q", "num", "ne", "w", "landxml_root", "parse_file"]

#: The LandXML 1.2 namespace (the version of the file is its namespace).
NAMESPACE = "http://www.landxml.org/schema/LandXML-1.2"
#: ``code`` of every Feature that holds easement's exact data (a transition's, a route element's).
FEATURE_CODE = "easement"
#: Largest accepted distance (m) between the IrregularLine's ends and the exact curve's ends on reading.
MATCH_TOLERANCE = 1e-3
#: The attributes of ``Units/Metric``.  LandXML 1.2 requires ``areaUnit``, ``linearUnit``,
#: ``volumeUnit``, ``temperatureUnit`` and ``pressureUnit``; easement writes no temperature or
#: pressure, and declares the SI-style ones.  Angles and directions are decimal degrees.
METRIC_UNITS = (("linearUnit", "meter"), ("areaUnit", "squareMeter"), ("volumeUnit", "cubicMeter"),
                ("temperatureUnit", "celsius"), ("pressureUnit", "milliBars"),
                ("angularUnit", "decimal degrees"), ("directionUnit", "decimal degrees"))


def q(tag: str) -> str:
    """``tag`` in the LandXML 1.2 namespace, as ElementTree names it when reading."""
    return f"{{{NAMESPACE}}}{tag}"


def num(value: float) -> str:
    """A number as LandXML text: the shortest round-trip form of the float."""
    return repr(float(value))


def ne(points) -> str:
    """Map points ``(…, 2)`` (E, N) → LandXML text "N E N E …"."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    return " ".join(f"{num(n)} {num(e)}" for e, n in pts)


def w(tag: str) -> str:
    """``tag`` as written: unqualified, under the root's default namespace."""
    # Written unqualified under the root's default xmlns: ElementTree's default_namespace
    # option refuses unqualified attribute names, and LandXML's attributes are unqualified.
    return tag


def landxml_root(when: _dt.datetime) -> ET.Element:
    """The ``LandXML`` root with its ``Units`` and ``Application``, shared by the single-curve and route writers.

    ``Units/Metric`` carries every attribute LandXML 1.2 requires (:data:`METRIC_UNITS`).
    """
    from ... import __version__

    root = ET.Element("LandXML", {
        "xmlns": NAMESPACE, "version": "1.2", "date": when.strftime("%Y-%m-%d"), "time": when.strftime("%H:%M:%S"),
        "language": "English", "readOnly": "false",
    })
    ET.SubElement(root, "Units").append(ET.Element("Metric", dict(METRIC_UNITS)))
    ET.SubElement(root, "Application", {
        "name": "easement", "version": __version__, "manufacturer": "easement",
        "desc": "Transition curves as nonparametric Bezier and B-spline curves (Sanchez-Reyes & Chacon 2018)",
    })
    return root


def parse_file(path, limits=None, *, any_units: bool = False) -> tuple[ET.Element, str]:
    """The ``LandXML`` root of a LandXML 1.2 file in metres, and the file's name; :class:`FormatError` otherwise.

    ``any_units``: any ``Units`` (the reader of other tools' alignments converts them itself).
    """
    from ...limits import LIMITS
    from ..files import read_bytes

    path = Path(path)
    name = str(path)
    # A regular file of at most limits.max_file_bytes, never a FIFO or a device (io.files).
    data = read_bytes(path, what="LandXML file", limits=LIMITS if limits is None else limits)
    try:
        root = ET.fromstring(data)
    except ET.ParseError as error:
        raise FormatError(f"{name}: malformed XML: {' '.join(str(error).split())}") from None
    except LookupError as error:  # an XML declaration naming an unknown encoding (tests/test_analyze_fuzz.py)
        raise FormatError(f"{name}: malformed XML: {error}; save the file as UTF-8") from None
    tag = root.tag
    if not tag.endswith("LandXML"):
        raise FormatError(f"{name}: the root element is <{tag}>, not <LandXML>: not a LandXML file")
    if tag != q("LandXML"):
        found = tag[1:].split("}")[0] if tag.startswith("{") else "no namespace"
        raise FormatError(f"{name}: namespace {found!r} is not LandXML 1.2 ({NAMESPACE!r}); easement reads LandXML 1.2")
    version = root.get("version")
    if version is not None and version.strip() != "1.2":
        raise FormatError(f"{name}: LandXML version = {version!r}; easement reads version '1.2'")
    metric = root.find(f"{q('Units')}/{q('Metric')}")
    if any_units:
        return root, name
    if metric is None or metric.get("linearUnit") != "meter":
        unit = None if metric is None else metric.get("linearUnit")
        raise FormatError(f"{name}: linear unit {unit!r} is not 'meter' (Units/Metric linearUnit); "
                            "easement reads metric files in metres")
    return root, name
