r"""IFC 4.3 alignments written by any tool, read as element-wise alignment specs.

:func:`read_alignments` reads every ``IfcAlignment`` of an IFC file (or the one
named) and turns each into the mapping of an element-wise alignment spec
(``/work/notes/elements-spec.md``, the contract with
:mod:`easement.app.alignment_spec`): a plain dict as TOML would give it, with
``name``, ``start_station``, ``start`` (easting, northing, bearing), one
``element`` table per horizontal segment, each with its own ``start``, and a
``profile`` of VPIs when the file has a vertical layout.
:func:`read_alignment` is the same for exactly one alignment.  What is
approximate, and what the geometry layer says against the design parameters,
comes back as :attr:`IfcAlignmentReading.warnings`, never silently.

Sources: buildingSMART, *IFC 4.3.2.0 (IFC4X3_ADD2)*, 8.7.3.2
``IfcAlignmentHorizontalSegment`` (start point, start direction, signed start
and end radii of curvature: positive turning counter-clockwise, i.e. left,
negative clockwise, 0 infinite; segment length along the curve;
``GravityCenterLineHeight`` of the Viennese bend), 8.7.2.2
``IfcAlignmentHorizontalSegmentTypeEnum`` (``CUBIC``: "x and y coordinates obey
a cubic formula", the cubic parabola :math:`y = x^3/(6RL)` with L the length
along the curve), 8.7.3.4 ``IfcAlignmentVerticalSegment`` (start distance
along, horizontal length, start height, start and end gradient, radius of
curvature; the vertical geometry lives in the (distance along, height) plane),
8.7.3.1 ``IfcAlignmentCantSegment``; and the mapping of the design parameters
to ``IfcCurveSegment`` geometry in IfcOpenShell's ``ifcopenshell.api.alignment``.

Schema headers
--------------
ifcopenshell opens ``IFC4X3_ADD2`` only.  A file whose header says
``IFC4X3_RC4``, ``IFC4X3``, ``IFC4X3_TC1`` or ``IFC4X3_ADD1`` (the alignment
entities and their attributes read alike in all of them) is parsed with its
``FILE_SCHEMA`` read as ``IFC4X3_ADD2``, and a warning says so; an entity that
ADD2 does not know makes the file unreadable (a :class:`FormatError`).  Other
schemas (IFC2X3, IFC4) are refused.

Horizontal layer
----------------
The ``IfcAlignmentSegment`` objects nested in the ``IfcAlignmentHorizontal``,
in nest order; zero-length segments (the closing one) are skipped.  Each gives
one element with its ``start`` (the ``StartPoint``, and the bearing of
``StartDirection``, converted by :func:`easement.units.bearing_from_direction`
from counter-clockwise from +x, in the file's plane angle unit, to degrees
clockwise from grid north; lengths in the file's length unit become metres):

===================  ===========================================================
``PredefinedType``   element
===================  ===========================================================
LINE                 ``type = "line"``, ``length``
CIRCULARARC          ``type = "arc"``, ``radius`` (signed, + left), ``length``
CLOTHOID …           ``type = "transition"``, ``family`` = the family whose
VIENNESEBEND         ``FAMILIES[name].ifc`` is the type (clothoid, bloss,
                     helmert, cosine, sine, viennese-bend), ``start_radius``,
                     ``end_radius`` (signed; ``inf`` for IFC's 0), ``length``
CUBIC                family ``cubic-parabola``: IFC's L is the length along
                     the curve, which is that family's definition
===================  ===========================================================

A Viennese bend takes ``centre_of_gravity_height`` from
``GravityCenterLineHeight`` and ``start_cant``, ``end_cant`` (right rail minus
left rail) and ``rail_head_distance`` from the ``IfcAlignmentCantSegment`` that
starts at the same distance along (within ``tolerance``) in the
``IfcAlignmentCant``; without one, the cant is 0 and a warning says so.  The
whole ``IfcAlignmentCant`` is read as :attr:`IfcAlignmentReading.cant`
(:func:`easement.io.ifc.cant.read_cant`; a ``CONSTANTCANT`` keeps its start
cant, whatever its end attributes say, with a warning where they differ).

easement's own files (:func:`~easement.io.ifc.write_alignment_ifc`) write a
polynomial transition as ``CUBIC`` segments whose first carries the exact curve
(property set ``Easement_TransitionCurve``): those segments are read as one
element of family ``polynomial`` with the ``case`` and ``form`` of the curve's
form and degree and its ``shape`` :math:`C = R\tan\theta_0/\Delta`.  The
paper's general transition from a straight to a straight (case e) gets
``case = "e"``, its tangent lengths ``t1``, ``t2`` (m from the PI where its
end tangents meet) and its ``deflection`` (signed degrees, + left), from
which the element spec builds the same curve
(:class:`~easement.alignment.chain.TransitionSegment`).

Vertical layer
--------------
``CONSTANTGRADIENT`` and ``PARABOLICARC`` are exact VPIs: a grade break is a
VPI without a curve, a parabola a VPI at its middle (where its tangents meet)
with ``curve = "parabola"`` and its horizontal length.  A ``CIRCULARARC`` or
``CLOTHOID`` has no VPI form: it becomes the parabola of the same horizontal
length centred on the intersection of its end tangents (so the grades on both
sides stay what the file says), and a warning gives the largest height
difference between that parabola and the file's curve over the span (the
circular arc as IfcOpenShell maps it; the clothoid from the geometry layer when
there is one, else the warning says the difference is unknown).  easement's own
polynomial vertical curves (``PARABOLICARC`` segments described as such) are
read back as ``curve = "polynomial"``.  Stations are ``start_station +
StartDistAlong``; the start station is ``Pset_Stationing.Station`` of the
alignment's first ``IfcReferent`` (0 without one).

Geometry layer
--------------
Where the alignment has an ``IfcCompositeCurve`` (or an ``IfcGradientCurve``
on one), IfcOpenShell's own evaluator (``ifcopenshell.geom``'s piecewise
functions) gives its point and tangent at ``samples`` points of every segment,
which are compared with the design parameters evaluated by easement
(:class:`easement.families.Spiral` for the transitions): a point farther than
``tolerance`` m, or a tangent more than ``angle_tolerance`` radians off, is a
warning naming the segment, the distance along and the size.  Heights of the
``IfcGradientCurve`` are compared with the vertical design parameters likewise.
A file with the semantic layer only is read all the same.  A curve that
IfcOpenShell's evaluator cannot be given safely (an attribute of the wrong type,
a cycle of references: :func:`easement.io.ifc.model.unevaluable`) is not
compared, with a warning naming the entity.

Every number read is of magnitude at most ``LIMITS.max_magnitude`` (in metres
or radians), a length 0 or at least ``LIMITS.min_magnitude``, and each layout
holds at most ``limits.max_pis`` segments (and the closing one), counted before
any is read.

Errors are :class:`~easement.errors.FormatError` naming the file, the entity
(``#45 IfcAlignmentHorizontalSegment``) and the attribute.

>>> HORIZONTAL_FAMILIES["CUBIC"], HORIZONTAL_FAMILIES["VIENNESEBEND"], HORIZONTAL_FAMILIES["HELMERTCURVE"]
('cubic-parabola', 'viennese-bend', 'helmert')
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass

import numpy as np

from ... import units
from ...errors import EasementError, FormatError
from ...families import FAMILIES, Spiral
from ...limits import LIMITS, Limits, over_limit
from ..files import read_bytes
from ..mapping import with_cant
from .cant import cant_values, read_cant
from .model import unevaluable

__all__ = ["IfcAlignmentReading", "read_alignments", "read_alignment", "alignment_mapping", "alignment_mappings",
           "TOLERANCE", "ANGLE_TOLERANCE", "SAMPLES", "SCHEMAS", "HORIZONTAL_FAMILIES"]

#: m: a geometry point farther than this from the design parameters is reported (default).
TOLERANCE = 1e-6
#: radians: a geometry tangent turned more than this from the design parameters is reported (default).
ANGLE_TOLERANCE = 1e-6
#: Points compared per segment, ends included (default).
SAMPLES = 5
#: The schema headers read; all but the last are read as it (see the module documentation).
SCHEMAS = ("IFC4X3_RC4", "IFC4X3", "IFC4X3_TC1", "IFC4X3_ADD1", "IFC4X3_ADD2")

#: IFC's horizontal transition types → the family (``CUBIC``: L along the curve, ``cubic-parabola``).
HORIZONTAL_FAMILIES = {law.ifc: name for name, law in reversed(tuple(FAMILIES.items()))}

_SCHEMA = re.compile(rb"FILE_SCHEMA\s*\(\s*\(\s*'([^']*)'")
_EASEMENT_PSET = "Easement_TransitionCurve"
_POLYNOMIAL_VERTICAL = "polynomial vertical curve"
_CASES = {("bezier", 4): "a", ("bezier", 6): "d", ("bspline", 3): "a", ("bspline", 4): "d"}
_SMOOTH = {("bezier", 5): False, ("bezier", 7): True, ("bspline", 3): False, ("bspline", 4): True}


@dataclass(frozen=True)
class IfcAlignmentReading:
    """One ``IfcAlignment`` of a file, read.

    Attributes
    ----------
    name : str
        ``IfcAlignment.Name`` (``"alignment #12"`` without one).
    entity : str
        The entity, ``"#12"``.
    spec : dict
        The element-wise alignment spec mapping (plain dicts, lists, floats and
        strings; radii of straights are ``math.inf``).
    warnings : tuple of str
        What is approximate, skipped, or where the geometry disagrees with the
        design parameters; each names the entity.
    geometry : bool
        Whether a geometry layer was found and compared.
    cant : CantLayout or None
        The ``IfcAlignmentCant``'s layout (:func:`easement.io.ifc.cant.read_cant`), or None without one.
    """

    name: str
    entity: str
    spec: dict
    warnings: tuple
    geometry: bool
    cant: object = None


# ------------------------------------------------------------------ opening
def _model(path, limits: Limits):
    """(ifcopenshell module, model, file name, header warnings)."""
    data = read_bytes(path, what="IFC file", limits=limits)
    name = os.fspath(path)
    try:
        import ifcopenshell
    except ImportError:
        raise FormatError(f"reading IFC file {name!r} needs ifcopenshell: pip install 'easement[ifc]'") from None
    match = _SCHEMA.search(data[:65536])
    if match is None:
        raise FormatError(f"{name!r} is not an IFC-SPF file: its header has no FILE_SCHEMA")
    schema = match.group(1).decode("ascii", "replace").upper()
    notes = []
    if schema not in SCHEMAS:
        raise FormatError(f"{name!r} is an {schema} file; easement reads IFC 4.3 alignments, headers "
                          f"{', '.join(SCHEMAS)}", field="FILE_SCHEMA", value=schema)
    if schema != "IFC4X3_ADD2":
        data = data[:match.start(1)] + b"IFC4X3_ADD2" + data[match.end(1):]
        notes.append(f"header FILE_SCHEMA {schema!r} read as 'IFC4X3_ADD2' (ifcopenshell opens ADD2 only; the "
                     "alignment entities read alike)")
    try:
        model = ifcopenshell.file.from_string(data.decode("latin-1"))
    except (RuntimeError, OSError, ValueError, TypeError) as err:
        detail = " ".join(str(err).split()) or type(err).__name__
        raise FormatError(f"{name!r} is not a readable IFC file: {detail}") from None
    return ifcopenshell, model, name, notes


def _where(entity) -> str:
    return f"#{entity.id()} {entity.is_a()}"


class _Reader:
    """The attribute readers of one file: units applied, errors naming file, entity and attribute."""

    def __init__(self, ifcopenshell, model, source: str):
        import ifcopenshell.util.unit as unit

        self.source = source
        try:
            self.length = float(unit.calculate_unit_scale(model, "LENGTHUNIT"))
            self.angle = float(unit.calculate_unit_scale(model, "PLANEANGLEUNIT"))
        except Exception:  # noqa: BLE001 - a broken unit assignment: metres and radians, as IFC's default
            self.length, self.angle = 1.0, 1.0

    def fail(self, entity, attribute: str, value, valid: str):
        raise FormatError(f"{self.source}: {_where(entity)}.{attribute} = {value!r} {valid}",
                          field=f"#{entity.id()}.{attribute}", value=value)

    def number(self, entity, attribute: str, scale: float = 1.0, *, optional=False, default=None,
               unit: str = "m", nonnegative: bool = False) -> float | None:
        try:
            value = getattr(entity, attribute)
        except AttributeError:
            value = None
        if value is None:
            if optional:
                return default
            self.fail(entity, attribute, None, f"is missing; give a finite number in {unit}")
        if hasattr(value, "wrappedValue"):
            value = value.wrappedValue
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self.fail(entity, attribute, value, f"must be a finite number in {unit}")
        if nonnegative and value < 0:
            self.fail(entity, attribute, value, f"must be a finite number >= 0 in {unit}")
        out = float(value) * scale  # in metres (radians): easement's range of numbers, LIMITS
        if not abs(out) <= LIMITS.max_magnitude or (nonnegative and 0.0 < out < LIMITS.min_magnitude):
            size = (f"0 or of magnitude from {LIMITS.min_magnitude:g} to" if nonnegative else "of magnitude <=")
            self.fail(entity, attribute, value, f"must be {size} {LIMITS.max_magnitude:g} in {unit}")
        return out

    def point(self, entity, attribute: str) -> tuple[float, float]:
        point = getattr(entity, attribute, None)
        coordinates = getattr(point, "Coordinates", None) if point is not None else None
        if coordinates is None or len(coordinates) < 2 or not all(
                isinstance(c, (int, float)) and math.isfinite(c) for c in coordinates[:2]):
            self.fail(entity, attribute, coordinates, "must be an IfcCartesianPoint of finite (x, y) in m")
        return float(coordinates[0]) * self.length, float(coordinates[1]) * self.length

    def enum(self, entity, attribute: str, valid) -> str:
        value = getattr(entity, attribute, None)
        if value not in valid:
            self.fail(entity, attribute, value, f"is not known; valid: {', '.join(valid)}")
        return value


# ----------------------------------------------------------------- structure
def _nested(product, kinds=None) -> list:
    """The objects nested in ``product`` (``IfcRelNests``), in order; only those of ``kinds`` if given."""
    out = []
    for rel in getattr(product, "IsNestedBy", None) or ():
        for item in rel.RelatedObjects or ():
            if kinds is None or any(item.is_a(k) for k in kinds):
                out.append(item)
    return out


def _layout(alignment, kind: str):
    layouts = _nested(alignment, (kind,))
    return layouts[0] if layouts else None


def _start_station(reader: _Reader, alignment) -> float:
    for referent in _nested(alignment, ("IfcReferent",)):
        for rel in getattr(referent, "IsDefinedBy", None) or ():
            pset = getattr(rel, "RelatingPropertyDefinition", None)
            if pset is None or not pset.is_a("IfcPropertySet") or pset.Name != "Pset_Stationing":
                continue
            for prop in pset.HasProperties or ():
                if prop.Name == "Station" and prop.is_a("IfcPropertySingleValue") and prop.NominalValue is not None:
                    value = prop.NominalValue.wrappedValue
                    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                        reader.fail(prop, "NominalValue", value, "must be a finite station in m")
                    return float(value) * reader.length
    return 0.0


def _curves(alignment):
    """(composite curve, gradient curve) of the alignment's representations; either may be None."""
    composite = gradient = None
    shape = getattr(alignment, "Representation", None)
    for rep in (shape.Representations if shape is not None else ()) or ():
        for item in rep.Items or ():
            if item.is_a("IfcSegmentedReferenceCurve") and item.BaseCurve is not None:  # the cant's, on the gradient
                item = item.BaseCurve
            if item.is_a("IfcGradientCurve"):
                gradient = item
                composite = composite or item.BaseCurve
            elif item.is_a("IfcCompositeCurve") and composite is None:
                composite = item
    return composite, gradient


def _pset(product, name: str) -> dict | None:
    for rel in getattr(product, "IsDefinedBy", None) or ():
        pset = getattr(rel, "RelatingPropertyDefinition", None)
        if pset is not None and pset.is_a("IfcPropertySet") and pset.Name == name:
            return {p.Name: p for p in pset.HasProperties or ()}
    return None


# ----------------------------------------------------------------- horizontal
@dataclass
class _Plan:
    """One horizontal segment as read (metres, radians, curvatures in 1/m)."""

    index: int
    product: object        # the IfcAlignmentSegment
    params: object         # its IfcAlignmentHorizontalSegment
    kind: str
    start: tuple
    direction: float
    k0: float
    k1: float
    length: float
    along: float           # distance along at its start
    element: int = -1      # the element it belongs to
    cant: tuple = (0.0, 0.0)
    rail_head_distance: float = 1.5
    gravity: float = 0.0
    exact: tuple | None = None  # easement's own polynomial: (its PlacedCurve, m along it where this segment starts)


def _curvature(radius: float) -> float:
    return 0.0 if radius == 0.0 else 1.0 / radius


def _radius(curvature: float) -> float:
    return math.inf if curvature == 0.0 else 1.0 / curvature


def _start(segment: _Plan) -> dict:
    return {"easting": segment.start[0], "northing": segment.start[1],
            "bearing": float(units.bearing_from_direction(segment.direction))}


def _cant_segments(reader: _Reader, alignment):
    layout = _layout(alignment, "IfcAlignmentCant")
    if layout is None:
        return None, []
    rail = reader.number(layout, "RailHeadDistance", reader.length, optional=True, default=None)
    values = cant_values(reader, _nested(layout, ("IfcAlignmentSegment",)), [])  # io/ifc/cant.py: the convention
    return rail, [(v.start_dist_along, v.length, *v.cants, v.entity) for v in values]


def _design_parameters(reader: _Reader, products, entity: str):
    """``(index, IfcAlignmentSegment, its DesignParameters)`` of each of a layout's ``products``, in order;
    a FormatError where the parameters are not an ``entity``."""
    for i, product in enumerate(products):
        p = product.DesignParameters
        if p is None or not p.is_a(entity):
            reader.fail(product, "DesignParameters", p, f"must be an {entity}")
        yield i, product, p


def _read_plan(reader: _Reader, alignment, layout, tolerance: float, warnings: list) -> list[_Plan]:
    types = ("LINE", "CIRCULARARC", *HORIZONTAL_FAMILIES)
    out, along = [], 0.0
    products = _nested(layout, ("IfcAlignmentSegment",))
    for i, product, p in _design_parameters(reader, products, "IfcAlignmentHorizontalSegment"):
        kind = reader.enum(p, "PredefinedType", types)
        length = reader.number(p, "SegmentLength", reader.length, nonnegative=True)
        start = reader.point(p, "StartPoint")
        direction = reader.number(p, "StartDirection", reader.angle, unit="radians (the file's angle unit)")
        r0 = reader.number(p, "StartRadiusOfCurvature", reader.length)
        r1 = reader.number(p, "EndRadiusOfCurvature", reader.length)
        for attribute, r in (("StartRadiusOfCurvature", r0), ("EndRadiusOfCurvature", r1)):
            if r and abs(r) < LIMITS.min_magnitude:  # 1/r would overflow to an infinite curvature
                reader.fail(p, attribute, r, f"must be 0 (infinite) or of magnitude >= {LIMITS.min_magnitude:g} m")
        gravity = reader.number(p, "GravityCenterLineHeight", reader.length, optional=True, default=0.0)
        if length == 0.0:
            if i + 1 < len(products):
                warnings.append(f"horizontal segment {i} ({_where(p)}): zero length, skipped")
            continue
        segment = _Plan(i, product, p, kind, start, direction, _curvature(r0), _curvature(r1), length, along,
                        gravity=gravity)
        if kind == "LINE" and (segment.k0 or segment.k1):
            warnings.append(f"horizontal segment {i} ({_where(p)}): a LINE with radii {r0!r}, {r1!r} m; read as "
                            "a straight")
            segment.k0 = segment.k1 = 0.0
        if kind == "CIRCULARARC":
            if segment.k0 == 0.0:
                reader.fail(p, "StartRadiusOfCurvature", r0, "must be nonzero for a CIRCULARARC (signed m, + left)")
            if r1 != r0:
                warnings.append(f"horizontal segment {i} ({_where(p)}): CIRCULARARC with EndRadiusOfCurvature "
                                f"{r1!r} m unlike StartRadiusOfCurvature {r0!r} m; read with the start radius")
                segment.k1 = segment.k0
        out.append(segment)
        along += length
    rail, cants = _cant_segments(reader, alignment)
    for segment in out:
        if segment.kind != "VIENNESEBEND":
            continue
        match = [c for c in cants if abs(c[0] - segment.along) <= max(tolerance, 1e-9 * segment.length)]
        if match:
            s0, length, d0, d1, p = match[0]
            segment.cant = (d0, d1)
            if rail is None:
                warnings.append(f"horizontal segment {segment.index} ({_where(segment.params)}): the "
                                "IfcAlignmentCant has no RailHeadDistance; 1.5 m taken")
            segment.rail_head_distance = rail or 1.5
            if abs(length - segment.length) > tolerance:
                warnings.append(f"horizontal segment {segment.index} ({_where(segment.params)}): its cant segment "
                                f"{_where(p)} is {length!r} m long, the bend {segment.length!r} m")
        elif segment.gravity:
            warnings.append(f"horizontal segment {segment.index} ({_where(segment.params)}): VIENNESEBEND without "
                            f"an IfcAlignmentCantSegment at {segment.along!r} m along; cant 0 taken (no cant term)")
    return out


def _polynomial_element(reader: _Reader, group: list[_Plan], values: dict, warnings: list) -> dict | None:
    """The ``polynomial`` element of easement's own transition (its CUBIC segments ``group``)."""
    from ...curves import TransitionCurve

    first, last = group[0], group[-1]

    def get(key):
        prop = values.get(key)
        if prop is None:
            reader.fail(first.product, f"{_EASEMENT_PSET}.{key}", None, "is missing")
        if prop.is_a("IfcPropertyListValue"):
            return [v.wrappedValue for v in prop.ListValues or ()]
        return prop.NominalValue.wrappedValue

    form, degree = get("Form"), get("Degree")
    label = values.get("Element")
    label = label.NominalValue.wrappedValue if label is not None else "transition"
    try:
        curve = TransitionCurve(form, int(degree), float(get("Delta")), np.array(get("Knots"), dtype=float),
                                np.array(get("Ordinates"), dtype=float))
    except (EasementError, TypeError, ValueError) as error:
        raise FormatError(f"{reader.source}: {_where(first.product)}: {_EASEMENT_PSET}: {error}") from None
    reverse = bool(values.get("Reverse") is not None and get("Reverse"))
    element = {"type": "transition", "family": "polynomial", "start_radius": _radius(first.k0),
               "end_radius": _radius(last.k1), "length": float(sum(s.length for s in group)), "form": form}
    case = _CASES.get((form, degree))
    if first.k0 == 0.0 and last.k1 == 0.0:  # the paper's case e: from a straight to a straight
        slopes = curve.derivative(np.array([0.0, curve.delta]), 1)
        ends = curve.point(np.array([0.0, curve.delta]))
        t0, t1 = (np.array([1.0, float(m)]) / math.hypot(1.0, float(m)) for m in slopes)
        # the PI: ends[0] + a t0 = ends[1] - b t1
        a, b = np.linalg.solve(np.column_stack([t0, t1]), ends[1] - ends[0])
        tangents = (float(a), float(b))[::-1] if reverse else (float(a), float(b))
        # the turn in the curve's own frame (+ left); travelled in reverse, the other way
        turn = math.degrees(math.atan(float(slopes[1])) - math.atan(float(slopes[0])))
        element.update(case="e", t1=tangents[0], t2=tangents[1], deflection=-turn if reverse else turn)
    elif case is None:
        raise FormatError(f"{reader.source}: {_where(first.product)}: {_EASEMENT_PSET} of {label}: form {form!r} "
                          f"of degree {degree!r} is none of easement's transitions between a straight and an arc",
                          field=f"#{first.product.id()}.{_EASEMENT_PSET}.Degree", value=degree)
    else:
        k_arc = first.k0 if reverse else last.k1
        slope = float(curve.derivative(0.0, 1))
        element.update(case=case, shape=abs(slope) / (abs(k_arc) * curve.delta))
    element["start"] = _start(first)
    return element


def _exact_curve(reader: _Reader, segment: _Plan, values: dict):
    """The exact transition of easement's property set, forwards (:func:`easement.io.ifc.curve.load_ifc`'s check)."""
    from .curve import property_set_curve

    return property_set_curve(segment.product, values, reader.source, LIMITS)


def _elements(reader: _Reader, plan: list[_Plan], warnings: list) -> list[dict]:
    out = []
    i = 0
    while i < len(plan):
        segment = plan[i]
        values = _pset(segment.product, _EASEMENT_PSET) if segment.kind == "CUBIC" else None
        if values is not None:
            label = values.get("Element")
            prefix = f"{label.NominalValue.wrappedValue} (" if label is not None else None
            j = i + 1
            while (prefix and j < len(plan) and plan[j].kind == "CUBIC"
                   and _pset(plan[j].product, _EASEMENT_PSET) is None
                   and (plan[j].product.Description or "").startswith(prefix)):
                j += 1
            placed = _exact_curve(reader, segment, values)
            for s in plan[i:j]:
                s.element = len(out)
                s.exact = (placed, s.along - segment.along)
            out.append(_polynomial_element(reader, plan[i:j], values, warnings))
            i = j
            continue
        segment.element = len(out)
        if segment.kind == "LINE":
            element = {"type": "line", "length": segment.length}
        elif segment.kind == "CIRCULARARC":
            element = {"type": "arc", "radius": 1.0 / segment.k0, "length": segment.length}
        else:
            if segment.k0 == segment.k1:
                warnings.append(f"horizontal segment {segment.index} ({_where(segment.params)}): a "
                                f"{segment.kind} between equal curvatures; read as a transition all the same")
            element = {"type": "transition", "family": HORIZONTAL_FAMILIES[segment.kind],
                       "start_radius": _radius(segment.k0), "end_radius": _radius(segment.k1),
                       "length": segment.length}
            if segment.kind == "VIENNESEBEND":
                element.update(start_cant=segment.cant[0], end_cant=segment.cant[1],
                               rail_head_distance=segment.rail_head_distance,
                               centre_of_gravity_height=segment.gravity)
        element["start"] = _start(segment)
        out.append(element)
        i += 1
    return out


# ---------------------------------------------------- the design parameters' curve
def _rotate(direction: float, x, y, start) -> np.ndarray:
    c, d = math.cos(direction), math.sin(direction)
    return np.stack([start[0] + c * x - d * y, start[1] + d * x + c * y], axis=-1)


def _designed(segment: _Plan, s: np.ndarray):
    """Points ``(n, 2)`` and directions (radians) of the design parameters at ``s`` m along; None if not known.

    easement's own polynomial segments: the exact curve of its property set (the design parameters of a
    ``CUBIC`` that stands for a polynomial are not its shape).
    """
    if segment.exact is not None:
        placed, offset = segment.exact
        x = placed.curve.x_at_station(np.minimum(offset + s, placed.curve.length()))
        return placed.point(x), units.direction_from_bearing(placed.bearing(x))
    if segment.kind == "LINE":
        return _rotate(segment.direction, s, 0.0 * s, segment.start), segment.direction + 0.0 * s
    if segment.kind == "CIRCULARARC":
        k = segment.k0
        theta = k * s
        return (_rotate(segment.direction, np.sin(theta) / k, (1.0 - np.cos(theta)) / k, segment.start),
                segment.direction + theta)
    family = HORIZONTAL_FAMILIES[segment.kind]
    bearing = float(units.bearing_from_direction(segment.direction))
    extra = {}
    if family == "viennese-bend":
        extra = {"cant": segment.cant, "rail_head_distance": segment.rail_head_distance,
                 "centre_of_gravity_height": segment.gravity}
    if family == "cubic-parabola":
        if segment.k0 != 0.0 and segment.k1 != 0.0:
            return None  # arc to arc: IfcOpenShell's own construction, not compared inside
        if segment.k0 != 0.0:  # arc to straight: the straight-to-arc curve run backwards
            back = Spiral(family, segment.length, 0.0, -segment.k0)
            end = back.position(segment.length)
            phi = float(back.direction(segment.length)) + math.pi  # the start tangent of the run forwards
            local = back.position(segment.length - s) - end
            turn = segment.direction - phi
            c, d = math.cos(turn), math.sin(turn)
            points = np.stack([segment.start[0] + c * local[:, 0] - d * local[:, 1],
                               segment.start[1] + d * local[:, 0] + c * local[:, 1]], axis=-1)
            return points, back.direction(segment.length - s) + math.pi + turn
    spiral = Spiral(family, segment.length, segment.k0, segment.k1, segment.start, bearing, **extra)
    return spiral.position(s), spiral.direction(s)


def _angle_gap(a, b) -> np.ndarray:
    return np.abs(np.arctan2(np.sin(a - b), np.cos(a - b)))


def _evaluator(ifcopenshell, item):
    import ifcopenshell.geom
    from ifcopenshell import ifcopenshell_wrapper

    why = unevaluable(item)  # IfcOpenShell's mapping crashes on a mistyped or cyclic curve
    if why is not None:
        raise ValueError(why)
    settings = ifcopenshell.geom.settings()
    function = ifcopenshell_wrapper.map_shape(settings, item)
    evaluate = ifcopenshell_wrapper.function_item_evaluator(settings, function)
    return function.length(), evaluate


def _compare_plan(ifcopenshell, composite, plan, tolerance, angle_tolerance, samples, warnings) -> bool:
    try:
        total, evaluate = _evaluator(ifcopenshell, composite)
    except Exception as err:  # noqa: BLE001 - ifcopenshell's own errors: reported, the semantic layer stands
        warnings.append(f"the geometry {_where(composite)} could not be evaluated by IfcOpenShell "
                        f"({' '.join(str(err).split()) or type(err).__name__}); not compared")
        return False
    length = sum(s.length for s in plan)
    if abs(total - length) > tolerance:
        warnings.append(f"the geometry {_where(composite)} is {total!r} m long, the design parameters "
                        f"{length!r} m (difference {total - length:.3g} m, tolerance {tolerance:g} m)")
    for segment in plan:
        s = np.linspace(0.0, segment.length, samples)
        s[-1] = segment.length * (1.0 - 1e-12)  # inside the segment, not the next one's start
        where = f"horizontal segment {segment.index} ({_where(segment.params)}, {segment.kind})"
        try:
            designed = _designed(segment, s)
        except EasementError as error:  # a transition no family evaluates: the spec's builder refuses it, naming it
            warnings.append(f"{where}: not compared with the geometry ({error})")
            continue
        frames = []
        for u in segment.along + (s if designed is not None else s[:1]):
            if u > total:
                break
            frames.append(np.asarray(evaluate.evaluate(float(u)), dtype=float))
        if not frames:
            continue
        frames = np.array(frames)
        points, directions = frames[:, :2, 3], np.arctan2(frames[:, 1, 0], frames[:, 0, 0])
        if designed is None:
            want, want_dir = np.array([segment.start]), np.array([segment.direction])
            warnings.append(f"{where}: a CUBIC between two arcs (IfcOpenShell's construction, not easement's "
                            "cubic parabola); the geometry is compared at its start only")
        else:
            want, want_dir = designed[0][:len(points)], np.asarray(designed[1], dtype=float)[:len(points)]
        gaps = np.hypot(*(points - want).T)
        turns = _angle_gap(directions, want_dir)
        k = int(np.argmax(gaps))
        if gaps[k] > tolerance:
            warnings.append(f"{where}: the geometry is {gaps[k]:.3g} m from the design parameters at "
                            f"{s[k]:.6g} m along it (largest of {len(gaps)} points; tolerance {tolerance:g} m)")
        k = int(np.argmax(turns))
        if turns[k] > angle_tolerance:
            warnings.append(f"{where}: the geometry's tangent is {turns[k]:.3g} rad from the design parameters' at "
                            f"{s[k]:.6g} m along it (tolerance {angle_tolerance:g} rad)")
    return True


# -------------------------------------------------------------------- vertical
@dataclass
class _Level:
    index: int
    product: object
    params: object
    kind: str
    s0: float              # distance along at the start, m
    length: float          # horizontal length, m
    z0: float
    g0: float
    g1: float
    radius: float | None

    def height(self, s):
        """Heights (m) of the design parameters at ``s`` m along the segment; None for a clothoid."""
        s = np.asarray(s, dtype=float)
        if self.kind == "CONSTANTGRADIENT":
            return self.z0 + self.g0 * s
        if self.kind == "PARABOLICARC":
            return self.z0 + self.g0 * s + (self.g1 - self.g0) / (2.0 * self.length) * s * s
        if self.kind == "CIRCULARARC":  # IfcOpenShell's circle: tangent angles atan(g0) to atan(g1)
            a0, a1 = math.atan(self.g0), math.atan(self.g1)
            r = self.length / (math.sin(a1) - math.sin(a0))
            sin = np.clip(math.sin(a0) + s / r, -1.0, 1.0)
            return self.z0 - r * (np.sqrt(1.0 - sin * sin) - math.cos(a0))
        return None


def _read_levels(reader: _Reader, layout, warnings: list) -> list[_Level]:
    types = ("CONSTANTGRADIENT", "CIRCULARARC", "PARABOLICARC", "CLOTHOID")
    out = []
    products = _nested(layout, ("IfcAlignmentSegment",))
    for i, product, p in _design_parameters(reader, products, "IfcAlignmentVerticalSegment"):
        kind = reader.enum(p, "PredefinedType", types)
        level = _Level(i, product, p, kind, reader.number(p, "StartDistAlong", reader.length),
                       reader.number(p, "HorizontalLength", reader.length, nonnegative=True),
                       reader.number(p, "StartHeight", reader.length),
                       reader.number(p, "StartGradient", unit="(a ratio)"),
                       reader.number(p, "EndGradient", unit="(a ratio)"),
                       reader.number(p, "RadiusOfCurvature", reader.length, optional=True))
        if level.length == 0.0:
            if i + 1 < len(products):
                warnings.append(f"vertical segment {i} ({_where(p)}): zero length, skipped")
            continue
        if kind == "CONSTANTGRADIENT" and level.g1 != level.g0:
            warnings.append(f"vertical segment {i} ({_where(p)}): CONSTANTGRADIENT with EndGradient {level.g1!r} "
                            f"unlike StartGradient {level.g0!r}; read with the start gradient")
            level.g1 = level.g0
        if kind == "CIRCULARARC" and level.g0 == level.g1:
            reader.fail(p, "EndGradient", level.g1, "must differ from StartGradient for a CIRCULARARC")
        out.append(level)
    for a, b in zip(out, out[1:]):
        gap = b.s0 - (a.s0 + a.length)
        if abs(gap) > 1e-9 * max(1.0, abs(b.s0)):
            warnings.append(f"vertical segment {b.index} ({_where(b.params)}) starts {gap:.6g} m along from where "
                            f"segment {a.index} ends")
    return out


def _end_height(level: _Level, after: _Level | None, gradient, *, polynomial: bool = False) -> float:
    """The height (m) where a segment ends: its own curve's (a grade, a parabola, IfcOpenShell's circle), else
    (a clothoid; easement's polynomial, whose PARABOLICARC parameters are not its shape) the next segment's
    start height, else the geometry's, else the parabola of its gradients'."""
    curve = None if polynomial else level.height(level.length)
    if curve is not None:
        return float(curve)
    if after is not None:
        return after.z0
    if gradient is not None:
        try:
            return float(np.asarray(gradient[1].evaluate(float(level.s0 + level.length)), dtype=float)[2, 3])
        except Exception:  # noqa: BLE001 - ifcopenshell's own error: the fallback below
            pass
    return level.z0 + 0.5 * (level.g0 + level.g1) * level.length


def _profile(levels: list[_Level], start_station: float, gradient, tolerance: float, warnings: list):
    """The ``profile`` table (VPIs) of the vertical segments."""
    if not levels:
        return None
    vpis = [{"station": start_station + levels[0].s0, "elevation": levels[0].z0}]
    i = 0
    while i < len(levels):
        level = levels[i]
        where = f"vertical segment {level.index} ({_where(level.params)}, {level.kind})"
        description = level.product.Description or ""
        j = i + 1
        if level.kind == "PARABOLICARC" and _POLYNOMIAL_VERTICAL in description:
            prefix = description.split(":", 1)[0] + ":"
            while j < len(levels) and (levels[j].product.Description or "").startswith(prefix):
                j += 1
        group = levels[i:j]
        last = group[-1]
        polynomial = (j > i + 1 or _POLYNOMIAL_VERTICAL in description) and (
            getattr(level.params, "StartTag", None) == "BVC" and getattr(last.params, "EndTag", None) == "EVC")
        if _POLYNOMIAL_VERTICAL in description and not polynomial:
            warnings.append(f"{where}: part of easement's polynomial vertical curve (clipped at the end of the "
                            "horizontal alignment: no BVC or EVC tag), which a VPI cannot state")
        g0, g1 = level.g0, last.g1
        s0, s1 = level.s0, last.s0 + last.length
        if level.kind == "CONSTANTGRADIENT":
            following = levels[j] if j < len(levels) else None
            if following is not None and following.kind == "CONSTANTGRADIENT" and following.g0 != g0:
                vpis.append({"station": start_station + s1, "elevation": level.z0 + g0 * level.length})
            i = j
            continue
        if g0 == g1:
            warnings.append(f"{where}: no change of grade; read as a grade")
            i = j
            continue
        if len(group) == 1 and level.kind == "PARABOLICARC" and _POLYNOMIAL_VERTICAL not in description:
            station, elevation = s0 + level.length / 2.0, level.z0 + g0 * level.length / 2.0
            vpis.append({"station": start_station + station, "elevation": elevation, "curve": "parabola",
                         "length": level.length})
            i = j
            continue
        z1 = _end_height(last, levels[j] if j < len(levels) else None, gradient,
                         polynomial=_POLYNOMIAL_VERTICAL in description)
        kind = "polynomial" if polynomial else level.kind if level.kind != "PARABOLICARC" else "part of a polynomial"
        station = s0 + (z1 - level.z0 - g1 * (s1 - s0)) / (g0 - g1)  # where the end tangents meet
        elevation = level.z0 + g0 * (station - s0)
        length = s1 - s0
        vpi = {"station": start_station + station, "elevation": elevation}
        if polynomial:  # easement's polynomial vertical curve
            form = "bspline" if "B-spline" in description else "bezier"
            degree = _vertical_degree(description)
            vpi.update(curve="polynomial", length=length, form=form, before=station - s0)
            smooth = _SMOOTH.get((form, degree))
            if smooth is not None:
                vpi["smooth"] = smooth
        else:
            vpi.update(curve="parabola", length=length)
            along = np.linspace(s0, s1, 201)
            approx = _parabola(along, station, elevation, g0, g1, length)
            if kind == "CIRCULARARC":
                exact = level.height(along - s0)
            elif gradient is not None:
                try:
                    exact = np.array([np.asarray(gradient[1].evaluate(float(u)), dtype=float)[2, 3] for u in along])
                except Exception:  # noqa: BLE001
                    exact = None
            else:
                exact = None
            shift = station - (s0 + length / 2.0)
            if exact is None:
                warnings.append(f"{where}: a vertical {kind} has no VPI form; read as the parabola of the same "
                                f"horizontal length {length!r} m centred where its end tangents meet (the VPI "
                                f"{shift:+.6g} m from its middle); the height difference is unknown (no geometry "
                                "layer to compare with)")
            else:
                worst = int(np.argmax(np.abs(approx - exact)))
                warnings.append(f"{where}: a vertical {kind} has no VPI form; read as the parabola of the same "
                                f"horizontal length {length!r} m centred where its end tangents meet (the VPI "
                                f"{shift:+.6g} m from its middle); largest height difference "
                                f"{abs(approx[worst] - exact[worst]):.3g} m at {along[worst] - s0:.6g} m along it")
        vpis.append(vpi)
        i = j
    end = levels[-1]
    z_end = _end_height(end, None, gradient, polynomial=_POLYNOMIAL_VERTICAL in (end.product.Description or ""))
    vpis.append({"station": start_station + end.s0 + end.length, "elevation": z_end})
    _reach(vpis, 0, 1, warnings)
    _reach(vpis, -1, -2, warnings)
    return {"vpi": vpis}


def _reach(vpis: list, end: int, curve: int, warnings: list) -> None:
    """Move the end VPI ``vpis[end]`` out along its grade to the end of the curve at ``vpis[curve]`` if the curve
    (centred where the tangents meet) runs past it: the profile's first and last VPIs bound its curves."""
    if len(vpis) < 3 or "curve" not in vpis[curve]:
        return
    a, b = vpis[end], vpis[curve]
    before = b.get("before", b["length"] / 2.0)
    reach = b["station"] - before if end == 0 else b["station"] + (b["length"] - before)
    if (reach < a["station"]) if end == 0 else (reach > a["station"]):
        grade = (a["elevation"] - b["elevation"]) / (a["station"] - b["station"])
        warnings.append(f"the vertical curve at station {b['station']!r} m runs to {reach!r} m, past the profile's "
                        f"{'first' if end == 0 else 'last'} VPI at {a['station']!r} m; that VPI is moved there along "
                        f"its grade")
        a["elevation"] = b["elevation"] + grade * (reach - b["station"])
        a["station"] = reach


def _vertical_degree(description: str) -> int | None:
    match = re.search(r"of degree (\d+)", description)
    return int(match.group(1)) if match else None


def _parabola(s, station, elevation, g0, g1, length):
    bvc = station - length / 2.0
    t = np.clip(s - bvc, 0.0, length)
    z = elevation - g0 * length / 2.0 + g0 * t + (g1 - g0) / (2.0 * length) * t * t
    return z + np.where(s > bvc + length, g1 * (s - bvc - length), 0.0) + np.where(s < bvc, g0 * (s - bvc), 0.0)


def _compare_levels(ifcopenshell, gradient, levels, tolerance, samples, warnings):
    try:
        total, evaluate = _evaluator(ifcopenshell, gradient)
    except Exception as err:  # noqa: BLE001
        warnings.append(f"the geometry {_where(gradient)} could not be evaluated by IfcOpenShell "
                        f"({' '.join(str(err).split()) or type(err).__name__}); heights not compared")
        return None
    for level in levels:
        if _POLYNOMIAL_VERTICAL in (level.product.Description or ""):
            continue  # easement's polynomial: its IfcPolynomialCurve is the shape, not its PARABOLICARC parameters
        s = np.linspace(0.0, level.length, samples)
        s[-1] = level.length * (1.0 - 1e-12)
        want = level.height(s)
        if want is None:
            continue
        got = np.array([np.asarray(evaluate.evaluate(float(level.s0 + u)), dtype=float)[2, 3] for u in s])
        gaps = np.abs(got - want)
        k = int(np.argmax(gaps))
        if gaps[k] > tolerance:
            warnings.append(f"vertical segment {level.index} ({_where(level.params)}, {level.kind}): the geometry's "
                            f"height is {gaps[k]:.3g} m from the design parameters' at {s[k]:.6g} m along it "
                            f"(largest of {len(gaps)} points; tolerance {tolerance:g} m)")
    return total, evaluate


# ----------------------------------------------------------------------- public
def _check(name: str, value, positive_only=True) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise EasementError(f"{name} = {value!r} must be a finite number > 0", field=name, value=value)
    return float(value)


def read_alignments(path: str | os.PathLike, name: str | None = None, *, tolerance: float = TOLERANCE,
                    angle_tolerance: float = ANGLE_TOLERANCE, samples: int = SAMPLES,
                    limits: Limits = LIMITS) -> tuple[IfcAlignmentReading, ...]:
    """Every ``IfcAlignment`` of an IFC 4.3 file (or the one called ``name``) as element-wise alignment specs.

    Parameters
    ----------
    path : str or os.PathLike
        An IFC-SPF file (``.ifc``), a regular file of at most
        ``limits.max_file_bytes`` bytes (:func:`easement.io.files.read_bytes`).
    name : str, optional
        ``IfcAlignment.Name`` of the one alignment wanted; default all.
    tolerance : float
        m, > 0: a geometry point farther than this from the design
        parameters, a Viennese bend's cant segment starting farther than this
        from the bend, is reported.
    angle_tolerance : float
        radians, > 0: a geometry tangent turned more than this is reported.
    samples : int
        Points compared per segment, ends included (>= 2).
    limits : Limits
        ``max_file_bytes``; ``max_pis``: segments per layout of an alignment,
        counted before any is read.

    Returns
    -------
    tuple of IfcAlignmentReading
        In file order.  Without ``name``, an alignment that nests no
        ``IfcAlignmentHorizontal`` (a child alignment reusing its parent's
        layouts) is left out; named, it is an error.

    Raises
    ------
    FormatError
        The file cannot be read, is not IFC 4.3, has no alignment (or none
        called ``name``: the message lists the names), or an attribute is
        missing or out of range (the message names the entity and the
        attribute, ``#45 IfcAlignmentHorizontalSegment.SegmentLength``).
    EasementError
        A bad keyword argument.
    """
    tolerance = _check("tolerance", tolerance)
    angle_tolerance = _check("angle_tolerance", angle_tolerance)
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 2:
        raise EasementError(f"samples = {samples!r} must be a whole number >= 2", field="samples", value=samples)
    ifcopenshell, model, source, notes = _model(path, limits)
    reader = _Reader(ifcopenshell, model, source)
    alignments = list(model.by_type("IfcAlignment"))
    if not alignments:
        raise FormatError(f"{source}: the file has no IfcAlignment")
    if name is not None:
        chosen = [a for a in alignments if a.Name == name]
        if not chosen:
            names = ", ".join(repr(a.Name or f"#{a.id()}") for a in alignments)
            raise FormatError(f"{source}: no IfcAlignment is named {name!r}; the file has {names}", field="name",
                              value=name)
        alignments = chosen
    else:  # all: a child alignment that reuses its parent's layouts (IFC 4.3 concept 4.1.4.4.1.2) has none to read
        alignments = [a for a in alignments if _layout(a, "IfcAlignmentHorizontal") is not None] or alignments[:1]
    for a in alignments:  # counted before they are read: the builder's limit, max_pis elements
        for kind in ("IfcAlignmentHorizontal", "IfcAlignmentVertical", "IfcAlignmentCant"):
            count = len(_nested(_layout(a, kind), ("IfcAlignmentSegment",)))
            if count > limits.max_pis + 1:  # and the closing zero-length one
                raise FormatError(f"{source}: #{a.id()} IfcAlignment's {kind} nests {count} segments, "
                                  f"{over_limit('max_pis', limits)}", field="max_pis", value=count)
    try:
        return tuple(_read_one(ifcopenshell, reader, a, tolerance, angle_tolerance, samples, list(notes))
                     for a in alignments)
    except AttributeError as err:  # ifcopenshell's: a reference to an entity of another type than the schema's
        if not str(err).startswith("entity instance of type"):
            raise
        raise FormatError(f"{source}: a reference to an entity of the wrong type ({err}); give the type the "
                          "IFC 4.3 schema names for that attribute") from None


def read_alignment(path: str | os.PathLike, name: str | None = None, **options) -> IfcAlignmentReading:
    """The one ``IfcAlignment`` of a file, or the one called ``name`` (:func:`read_alignments`' keywords).

    A file of several alignments without ``name`` is a :class:`FormatError` listing their names.
    """
    found = read_alignments(path, name, **options)
    if len(found) > 1:
        names = ", ".join(repr(f.name) for f in found)
        raise FormatError(f"{os.fspath(path)}: the file has {len(found)} alignments ({names}); choose one by name",
                          field="name")
    return found[0]


def _read_one(ifcopenshell, reader, alignment, tolerance, angle_tolerance, samples, warnings):
    label = alignment.Name or f"alignment #{alignment.id()}"
    horizontal = _layout(alignment, "IfcAlignmentHorizontal")
    if horizontal is None:
        reader.fail(alignment, "IsNestedBy", None, "nests no IfcAlignmentHorizontal (the horizontal layout easement "
                    "reads)")
    plan = _read_plan(reader, alignment, horizontal, tolerance, warnings)
    if not plan:
        reader.fail(horizontal, "IsNestedBy", None, "has no horizontal segment of nonzero length")
    elements = _elements(reader, plan, warnings)
    start_station = _start_station(reader, alignment)
    spec = {"name": label, "start_station": start_station, "start": _start(plan[0]), "element": elements}
    composite, gradient = _curves(alignment)
    geometry = False
    if composite is not None:
        geometry = _compare_plan(ifcopenshell, composite, plan, tolerance, angle_tolerance, samples, warnings)
    vertical = _layout(alignment, "IfcAlignmentVertical")
    if vertical is not None:
        levels = _read_levels(reader, vertical, warnings)
        evaluated = None
        if gradient is not None:
            evaluated = _compare_levels(ifcopenshell, gradient, levels, tolerance, samples, warnings)
        profile = _profile(levels, start_station, evaluated, tolerance, warnings)
        if profile is not None:
            spec["profile"] = profile
    cant_layout = _layout(alignment, "IfcAlignmentCant")  # io/ifc/cant.py
    cant = None if cant_layout is None else read_cant(
        reader, cant_layout, _nested(cant_layout, ("IfcAlignmentSegment",)), start_station, tolerance, warnings,
        alignment=alignment, samples=samples)
    return IfcAlignmentReading(label, f"#{alignment.id()}", spec, tuple(warnings), geometry, cant)


def alignment_mappings(path: str | os.PathLike, name: str | None = None,
                       **options) -> tuple[tuple[dict, tuple[str, ...]], ...]:
    """``(mapping, warnings)`` of every alignment of the file (:func:`read_alignments`), or of the one called ``name``.

    The reader of ``easement alignment FILE.ifc`` (without ``--name``: all of
    them; :func:`easement.app.alignment_spec.load_alignment_specs`).
    """
    return tuple(with_cant(found.spec, found.cant, found.warnings)
                 for found in read_alignments(path, name, **options))


def alignment_mapping(path: str | os.PathLike, name: str | None = None, **options) -> tuple[dict, tuple[str, ...]]:
    """The element-wise spec mapping and warnings of the one alignment (or the one called ``name``).

    The reader of :data:`easement.app.alignment_spec.FILE_READERS` for ``.ifc``
    (``easement alignment FILE.ifc --name NAME``): :func:`read_alignment`
    with its keywords.
    """
    found = read_alignment(path, name, **options)
    return with_cant(found.spec, found.cant, found.warnings)
