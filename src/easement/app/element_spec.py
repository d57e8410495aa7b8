r"""Alignment specs by elements: a start point and bearing, then ``[[element]]`` tables, as IFC's horizontal layout lists them.

An alignment spec (:mod:`easement.app.alignment_spec`) that has ``[[element]]``
tables instead of ``[[pi]]`` ones is read here (``docs/alignment.md``; the
contract of the IFC and LandXML readers, which produce the same mapping):

.. code-block:: toml

   name = "Line, clothoid, arc, clothoid, line"
   start_station = "0+000"     # optional, as in a PI spec
   speed_kmh = 100             # the design keys of a PI spec, with its rules
   e_max = 0.07
   f_max = 0.12

   [start]
   easting = 1000.0            # m
   northing = 2000.0           # m
   bearing = 45.0              # degrees clockwise from grid north (required)

   [[element]]
   type = "line"
   length = 150.0              # m, > 0

   [[element]]
   type = "transition"
   family = "clothoid"         # see TRANSITION_FAMILIES
   start_radius = inf          # signed m (+ turns left); inf, "inf" or omitted: a straight
   end_radius = -650.0
   length = 110.0              # m along the curve
   # viennese-bend only: start_cant, end_cant (m), rail_head_distance (m, default 1.5),
   #   centre_of_gravity_height (m, default 0); with centre_of_gravity_height > 0 and [[cant.segment]]
   #   tables, the segment under the bend (its stations, cants and cant.rail_distance: else refused)
   # polynomial only: case = "a" | "d", form = "bezier" | "bspline", shape = 0.5
   # polynomial case = "e" (straight to straight, no arc): deflection (signed degrees, + left) and
   #   t1, t2 (m) or min_radius (m); no radii, no shape; length optional (the curve's)

   [[element]]
   type = "arc"
   radius = -650.0             # signed m, + turns left
   length = 300.0              # m

   # [cant] with [[cant.segment]] tables, and [superelevation] (designed along the curves, or its
   # [[superelevation.segment]] tables): as in a PI spec (easement.app.cant_spec, superelevation_spec)

   # Any element may carry its own start (as IFC and LandXML files do):
   #   start = { easting = ..., northing = ..., bearing = ... }
   # it then starts there, and the joint before it reports the gap and the bearing jump.

The design keys (``speed_kmh`` or ``speed``, ``e_max``, ``f_max``,
``comfort_limit``, ``g``) follow a PI spec's rules when any is given; a spec
that gives none of them (what the IFC and LandXML readers produce) has no
criteria (``criteria`` None) and the design checks are not run.

Rules: the numbers are those of a PI spec (finite TOML/JSON numbers, lengths
> 0, magnitudes within :data:`easement.limits.LIMITS`); a radius is a signed
nonzero number of metres, or ``inf``/``-inf``/``"inf"`` (or left out, for a
transition) for a straight; an arc's radius is finite.  A spec with both
``pi`` and ``element`` is refused (field ``element``), and so is ``end`` (the
end is where the last element ends).  At most ``LIMITS.max_pis`` elements.
Every error is a :class:`~easement.errors.SpecError` (or, from the layout, an
:class:`~easement.errors.EasementError`) whose ``field`` is the spec path:
``element[3].length``, ``element[0].start.bearing``, ``start.bearing``.

The spec becomes :meth:`HorizontalAlignment.from_elements
<easement.alignment.horizontal.HorizontalAlignment.from_elements>` of
:class:`~easement.alignment.chain.LineSegment`,
:class:`~easement.alignment.chain.ArcSegment` and
:class:`~easement.alignment.chain.TransitionSegment` values
(:attr:`ElementAlignmentSpec.elements`).

>>> from easement.app.alignment_spec import parse_alignment_spec
>>> spec = parse_alignment_spec({"speed_kmh": 100, "e_max": 0.07, "f_max": 0.12,
...     "start": {"easting": 0, "northing": 0, "bearing": 90},
...     "element": [{"type": "line", "length": 100}, {"type": "transition", "family": "clothoid", "length": 60,
...                  "end_radius": 500}, {"type": "arc", "radius": 500, "length": 50}]})
>>> [(e.kind, e.start_label, e.end_label) for e in spec.route().horizontal.elements]
[('line', 'POB', 'TS'), ('transition', 'TS', 'SC'), ('arc', 'SC', 'PT')]
>>> parse_alignment_spec({"speed_kmh": 100, "e_max": 0.07, "f_max": 0.12,
...     "start": {"easting": 0, "northing": 0, "bearing": 90}, "element": [{"type": "arc", "radius": 500}]})
Traceback (most recent call last):
...
easement.errors.SpecError: alignment spec: missing key 'length' in element[0] (the arc's length in m, > 0)
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property

from ..alignment.chain import (ELEMENT_CASES, TRANSITION_FAMILIES, ArcSegment, LineSegment, SegmentStart,
                               TransitionSegment)
from ..alignment.checks import DesignCriteria
from ..alignment.horizontal import HorizontalAlignment
from ..alignment.route import Route
from ..alignment.specs import DEFAULT_SHAPE
from ..alignment.vertical import VerticalProfile
from ..construct import FORMS
from ..errors import EasementError, SpecError
from ..io.mapping import is_number, kind, named, show, under
from ..limits import LIMITS
from ..units import G
from .alignment_spec import parse_profile
from .spec_fields import check_keys, read_choice, read_number, read_station, read_table, require
from .cant_spec import CantSpec, parse_cant
from .superelevation_spec import SuperelevationSpec, parse_superelevation

__all__ = ["ElementAlignmentSpec", "parse_elements", "ELEMENT_TYPES", "ELEMENT_KEYS", "START_KEYS",
           "TRANSITION_FAMILIES", "VIENNESE_KEYS", "POLYNOMIAL_KEYS", "GENERAL_KEYS"]

#: The ``type`` of an ``[[element]]`` table.
ELEMENT_TYPES = ("line", "arc", "transition")
#: Keys of ``[start]`` (and of an element's own ``start``).
START_KEYS = ("easting", "northing", "bearing")
#: The Viennese bend's own keys (its cant term).
VIENNESE_KEYS = ("start_cant", "end_cant", "rail_head_distance", "centre_of_gravity_height")
#: The paper's polynomial's own keys.
POLYNOMIAL_KEYS = ("case", "form", "shape")
#: The paper's general transition's own keys (``family = "polynomial"``, ``case = "e"``).
GENERAL_KEYS = ("t1", "t2", "min_radius", "deflection")
#: Keys of an ``[[element]]`` table by type (``type`` and ``start`` on every one).
ELEMENT_KEYS = {
    "line": ("type", "start", "length"),
    "arc": ("type", "start", "radius", "length"),
    "transition": ("type", "start", "family", "start_radius", "end_radius", "length") + VIENNESE_KEYS
    + POLYNOMIAL_KEYS + GENERAL_KEYS,
}
_ALL_KEYS = tuple(dict.fromkeys(k for keys in ELEMENT_KEYS.values() for k in keys))


def _radius(value, field: str, *, straight: bool) -> float:
    """A signed radius of the file, m: a nonzero number, or (``straight``) ±inf / "inf" for a straight."""
    infinite = None
    if isinstance(value, str):
        if value.strip().lower() in ("inf", "+inf", "-inf"):
            infinite = -math.inf if value.strip().startswith("-") else math.inf
    elif is_number(value) and math.isinf(value):
        infinite = float(value)
    if infinite is not None:
        if straight:
            return infinite
        raise SpecError(f"{field} = {show(value)} is a straight; an arc needs a finite signed radius in m "
                        "(+ turns left); use type = \"line\"", field=field, value=value)
    if not is_number(value):
        hint = ', or "inf" for a straight' if straight else ""
        raise SpecError(f"{field} = {show(value)} is {kind(value)}; give a signed radius in m (+ turns left){hint}",
                        field=field, value=value)
    radius = read_number(value, field, "m")
    if radius == 0.0:
        hint = ", or inf for a straight" if straight else ""
        raise SpecError(f"{field} = {show(value)} must be a nonzero signed radius in m (+ turns left){hint}",
                        field=field, value=value)
    return radius


def _start(table, field: str, label: str) -> tuple[float, float, float]:
    table = read_table(table, field, "easting, northing (m) and bearing (degrees clockwise from grid north)")
    check_keys(table, START_KEYS, f"in {label}", field)
    units = {"easting": "m", "northing": "m", "bearing": "degrees clockwise from grid north"}
    return tuple(read_number(require(table, k, field, label, units[k]), f"{field}.{k}", units[k]) for k in START_KEYS)


def _element(i: int, table):
    field = f"element[{i}]"
    table = read_table(table, field, "element keys (type, length, ...)")
    check_keys(table, _ALL_KEYS, f"in {field}", field)
    kind_ = read_choice(require(table, "type", field, field, f"one of {', '.join(map(json.dumps, ELEMENT_TYPES))}"),
                    f"{field}.type", ELEMENT_TYPES)
    for key in table:
        if key not in ELEMENT_KEYS[kind_]:
            owners = " or ".join(json.dumps(t) for t, keys in ELEMENT_KEYS.items() if key in keys)
            raise SpecError(f"{field}.{key} is not used by type = {json.dumps(kind_)} (it belongs to type = "
                            f"{owners}); a {json.dumps(kind_)} element takes {', '.join(ELEMENT_KEYS[kind_])}",
                            field=f"{field}.{key}", value=table[key])
    start = None
    if "start" in table:
        start = SegmentStart(*_start(table["start"], f"{field}.start", f"{field}.start"))
    what = {"line": "the line's length in m, > 0", "arc": "the arc's length in m, > 0",
            "transition": "the transition's length along the curve in m, > 0"}[kind_]
    general = kind_ == "transition" and table.get("family") == "polynomial" and table.get("case") == "e"
    length = None if general and "length" not in table else read_number(
        require(table, "length", field, field, what), f"{field}.length", "m", positive=True)
    if kind_ == "line":
        return LineSegment(length, start)
    if kind_ == "arc":
        radius = _radius(require(table, "radius", field, field, "the arc's signed radius in m, + turns left"),
                         f"{field}.radius", straight=False)
        return ArcSegment(radius, length, start)
    family = read_choice(require(table, "family", field, field,
                              f"one of {', '.join(map(json.dumps, TRANSITION_FAMILIES))}"),
                     f"{field}.family", TRANSITION_FAMILIES)
    for keys, owner in ((VIENNESE_KEYS, "viennese-bend"), (POLYNOMIAL_KEYS + GENERAL_KEYS, "polynomial")):
        extra = [k for k in keys if k in table]
        if extra and family != owner:
            raise SpecError(f"{field}.{extra[0]} is used only by family = {json.dumps(owner)}, not by family = "
                            f"{json.dumps(family)}", field=f"{field}.{extra[0]}", value=table[extra[0]])
    values = {name: _radius(table.get(name, math.inf), f"{field}.{name}", straight=True)
              for name in ("start_radius", "end_radius")}
    for name in VIENNESE_KEYS:
        if name in table:
            values[name] = read_number(table[name], f"{field}.{name}", "m", positive=name == "rail_head_distance")
    if family == "polynomial":
        values["case"] = read_choice(table.get("case", "a"), f"{field}.case", ELEMENT_CASES)
        values["form"] = read_choice(table.get("form", "bezier"), f"{field}.form", FORMS)
        if general:  # the general transition: straight to straight, its tangent lengths or min_radius
            extra = [k for k in ("start_radius", "end_radius") if not math.isinf(values[k])]
            extra += ["shape"] if "shape" in table else []
            rule = "case = \"e\" runs from a straight to a straight (radii inf or left out) and has no shape"
        else:
            extra = [k for k in GENERAL_KEYS if k in table]
            rule = f"{extra[0] if extra else ''} is used only by case = \"e\" (the general transition)"
        if extra:
            raise SpecError(f"{field}.{extra[0]} = {show(table[extra[0]])}: {rule}", field=f"{field}.{extra[0]}",
                            value=table[extra[0]])
        for name in ("shape",) if not general else GENERAL_KEYS:
            if name in table:
                unit = {"shape": "(dimensionless C)", "deflection": "degrees (+ left)"}.get(name, "m")
                values[name] = read_number(table[name], f"{field}.{name}", unit, positive=name != "deflection")
        if not general:
            values.setdefault("shape", DEFAULT_SHAPE)
    try:
        return TransitionSegment(family, length, start=start, **values)
    except EasementError as error:  # equal radii, a polynomial between two arcs, a negative height: under element[i]
        problem = under(error, field)
        raise SpecError(f"{field}: {error}", field=problem.field, value=problem.value) from None


@dataclass(frozen=True, eq=False)
class ElementAlignmentSpec:
    """A validated alignment spec by elements: start point and bearing, the elements, profile and criteria.

    It answers what :class:`~easement.app.alignment_spec.AlignmentSpec` does
    (``name``, ``start``, ``end``, ``pis``, ``criteria``, ``start_station``,
    ``profile``, ``source``, ``notes``, :meth:`route`).

    Parameters
    ----------
    name : str
    start : (float, float)
        (easting, northing), m.
    bearing : float
        Degrees clockwise from grid north.
    elements : tuple of LineSegment, ArcSegment, TransitionSegment
    criteria : DesignCriteria or None
        None when the spec gives none of the design keys (a file of another
        tool has no design speed): then no checks can be run.
    start_station : float
        m.
    profile : VerticalProfile or None
    source : str
        Prefix of the layout's error messages (the file name); ``""``: none.
    notes : tuple of str
        What a reader of another tool's file approximated, one line each
        (:attr:`AlignmentSpec.notes <easement.app.alignment_spec.AlignmentSpec.notes>`).
    superelevation : SuperelevationSpec or None
        ``[superelevation]``: designed along the elements' curves (with the
        design keys) or its ``[[superelevation.segment]]`` tables.
    cant : CantSpec or None
        ``[cant]`` with its ``[[cant.segment]]`` tables (none: zero cant); the
        IFC and LandXML readers give a file's cant so.
    station_equations : tuple of (float, float)
        ``[[station_equation]]`` tables (``station``: the continuous station,
        ``ahead``: the displayed station from there on, m or "km+mmm.mmm"),
        as the LandXML reader gives a file's ``StaEquation`` elements: the route's
        :attr:`~easement.alignment.route.Route.station_equations`.
    """

    name: str
    start: tuple
    bearing: float
    elements: tuple
    criteria: DesignCriteria | None
    start_station: float = 0.0
    profile: VerticalProfile | None = None
    source: str = "alignment spec"
    notes: tuple = ()
    superelevation: SuperelevationSpec | None = None  # [superelevation] (app.superelevation_spec), keyword
    cant: CantSpec | None = None  # [cant] with its [[cant.segment]] tables (app.cant_spec), keyword
    station_equations: tuple = ()  # [[station_equation]]: (station, ahead) pairs, m, keyword

    @property
    def pis(self) -> tuple:
        """No PIs: ``()``."""
        return ()

    @property
    def end(self) -> tuple:
        """(easting, northing) where the last element ends, m (the alignment is laid out to know it)."""
        end = self.route().horizontal.end
        return float(end[0]), float(end[1])

    @cached_property
    def _route(self) -> Route:
        try:
            horizontal = HorizontalAlignment.from_elements(self.start, self.bearing, self.elements,
                                                           self.start_station)
            speed = None if self.criteria is None else self.criteria.speed_kmh
            se = None if self.superelevation is None else self.superelevation.layout(horizontal, speed)
            cant = None if self.cant is None else self.cant.layout(horizontal)
            return Route(horizontal, self.profile, self.name, superelevation=se, cant=cant,
                         station_equations=self.station_equations)
        except EasementError as error:  # the chain names its element (element[2].shape), the profile its VPI
            raise named(_equation_field(CantSpec.field_of(error)), self.source) from None

    def route(self) -> Route:
        """The route of the elements (:meth:`HorizontalAlignment.from_elements`) with the profile; built once."""
        return self._route


def parse_elements(mapping: Mapping, name: str, criteria: DesignCriteria | None, start_station: float,
                   source: str) -> ElementAlignmentSpec:
    """The element-wise part of an alignment spec whose top-level keys and criteria are already read.

    :func:`easement.app.alignment_spec.parse_alignment_spec` calls it for a
    mapping with ``element`` (``criteria`` None when the spec gives none of the
    design keys); errors are raised unprefixed (the caller puts the file name
    in front).
    """
    if "pi" in mapping:
        raise SpecError("both [[pi]] and [[element]] tables are given; an alignment spec lists its PIs or its "
                        "elements, not both", field="element", value=None)
    if "end" in mapping:
        raise SpecError("[end] is not used by an alignment by elements: it ends where its last element ends; "
                        "leave out [end]", field="end", value=mapping["end"])
    if "start" not in mapping:
        raise SpecError("missing table [start] (the start point: easting and northing in m, and the bearing in "
                        "degrees clockwise from grid north)", field="start")
    easting, northing, bearing = _start(mapping["start"], "start", "[start]")
    elements = mapping["element"]
    if not isinstance(elements, list) or not elements:
        count = "an empty list" if isinstance(elements, list) else kind(elements)
        raise SpecError(f"element is {count}; give [[element]] tables (line, arc, transition) in the order of "
                        "travel", field="element", value=None if isinstance(elements, list) else elements)
    if len(elements) > LIMITS.max_pis:
        raise SpecError(f"element has {len(elements)} elements, above easement's limit of {LIMITS.max_pis} "
                        "(easement.limits.LIMITS.max_pis)", field="element")
    segments = tuple(_element(i, table) for i, table in enumerate(elements))
    profile = parse_profile(mapping["profile"]) if "profile" in mapping else None
    se = None
    if "superelevation" in mapping:
        se = parse_superelevation(mapping["superelevation"], e_max=None if criteria is None else criteria.e_max)
    gravity = G if criteria is None else criteria.g  # the plan's g is the cant's (one g)
    cant = parse_cant(mapping["cant"], [], 0, gravity) if "cant" in mapping else None
    return ElementAlignmentSpec(name, (easting, northing), bearing, segments, criteria, start_station, profile,
                                source, superelevation=se, cant=cant,
                                station_equations=_equations(mapping.get("station_equation", [])))


def _equation_field(error: EasementError) -> EasementError:
    """The route's error about ``station_equations[i]`` named as the spec's ``station_equation[i].station``."""
    field = error.field or ""
    if not field.startswith("station_equations["):
        return error
    new = "station_equation" + field[len("station_equations"):] + ".station"
    return SpecError(str(error).replace("station_equations[", "station_equation["), field=new, value=error.value)


def _equations(tables) -> tuple:
    """``[[station_equation]]`` tables as ``(station, ahead)`` pairs (the route checks their order and range)."""
    if not isinstance(tables, list) or len(tables) > LIMITS.max_pis:
        raise SpecError(f"station_equation = {show(tables)} must be a list of [[station_equation]] tables (at most "
                        f"{LIMITS.max_pis})", field="station_equation", value=tables)
    out = []
    for i, table in enumerate(tables):
        where = f"station_equation[{i}]"
        read_table(table, where, "station and ahead")
        check_keys(table, ("station", "ahead"), f"in [[station_equation]] {i}", where)
        out.append(tuple(read_station(require(table, key, where, f"[[station_equation]] {i}", "a station, m"),
                                  f"{where}.{key}") for key in ("station", "ahead")))
    return tuple(out)
