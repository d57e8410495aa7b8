r"""Alignment spec files: a whole route — PIs, curves, profile and design criteria — in TOML or JSON.

An alignment spec gives the start point, the PIs and the end point of a
horizontal alignment, the curve at each PI, an optional vertical profile and
the design speed and limits of the design checks
(:mod:`~easement.alignment.checks`).  TOML (the standard library's
:mod:`tomllib`) is the usual format; the same keys in a JSON object are read
from a file ending in ``.json`` (``pi`` and ``profile.vpi`` are then arrays of
objects).

.. code-block:: toml

   name = "B1234 bypass"       # optional; default: the file name without suffix
   start_station = "0+000"     # optional: m, or text "km+mmm.mmm"; default 0
   speed_kmh = 100             # design speed, km/h (or speed = 27.78 in m/s, not both); required
   e_max = 0.07                # largest superelevation, a fraction; required
   f_max = 0.12                # largest side friction factor, a fraction; required
   # comfort_limit = 0.6       # limit on |z|, m/s^3; default 0.6
   # g = 9.81                  # m/s^2; default 9.81

   [start]                     # the start point, m
   easting = 431000.0
   northing = 4581000.0

   [end]                       # the end point, m
   easting = 435200.0
   northing = 4581500.0

   [[pi]]                      # one table per PI, in order along the route
   easting = 432000.0
   northing = 4581400.0
   type = "transition-arc-transition"
   radius = 650.0              # m, > 0 (the turn direction comes from the PIs)
   [pi.entry]                  # the transition from the back tangent to the arc
   length = 110.0              # m, > 0 (required)
   # family = "polynomial"     # "polynomial" (default: the paper's) or a family: "clothoid", "bloss", ...
   # case = "a"                # "a" (G2, default) or "d" (G3, smooth curvature)
   # length_kind = "delta"     # "delta" (default: along the arc's end tangent) or "arc" (arc length)
   # shape = 0.5               # Kobryń's C = R tan(theta0) / delta; default 1/2
   # form = "bezier"           # "bezier" (default) or "bspline"
   [pi.exit]                   # optional: the transition from the arc to the forward tangent;
   length = 120.0              # default: the same as the entry
   case = "d"
   # [pi.exit] of a family: family = "clothoid" and length (its arc length, m) only; a
   # "viennese-bend" also takes cant (m on the arc, >= 0), rail_head_distance (m, default 1.5)
   # and centre_of_gravity_height (m, default 0). case, length_kind, shape and form are the
   # paper's polynomial's alone.

   [[pi]]
   easting = 433200.0
   northing = 4581350.0
   type = "transition"         # Kobryń's general transition (case e), no arc
   min_radius = 1000.0         # m: the smallest radius wanted (T1 = T2 solved for) ...
   # t1 = 400.0                # ... or both tangent lengths from the PI, m
   # t2 = 380.0
   # form = "bezier"           # "bezier" (septic, default) or "bspline" (quartic)

   [[pi]]
   easting = 434300.0
   northing = 4581750.0
   type = "arc"                # a circular arc, no transitions
   radius = 900.0
   # cant = 0.1                # a railway ([cant]): m on the arc; cant_shape, cant_ramp, cant_exit_ramp

   [profile]                   # optional: the vertical profile
   [[profile.vpi]]             # at least two VPIs, stations strictly increasing
   station = 0.0               # m, or text "km+mmm.mmm"
   elevation = 100.0           # m
   [[profile.vpi]]
   station = "1+500"
   elevation = 118.0
   curve = "parabola"          # optional at interior VPIs: "parabola" or "polynomial"
   length = 400.0              # m, the curve's horizontal length (required with a curve)
   [[profile.vpi]]
   station = 3000.0
   elevation = 104.0
   curve = "polynomial"
   length = 500.0
   # smooth = false            # polynomial: true for G3 (dkappa/dl = 0 at both ends); default false (G2)
   # form = "bezier"           # polynomial: "bezier" (default) or "bspline"
   # before = 250.0            # polynomial: m from the BVC to the VPI; default length / 2
   # interior_knots = [...]    # polynomial bspline: 2 (G2) or 3 (G3) knots in (0, 1)
   [[profile.vpi]]
   station = 4500.0
   elevation = 110.0

Rules:

* Keys are as above; an unknown key is an error that suggests the closest
  known one, and a PI key that belongs to another ``type`` says which.
* Numbers are TOML/JSON integers or floats (booleans are not numbers) and
  finite.  Lengths and radii are > 0.  ``e_max`` is a fraction in (−1, 1),
  ``f_max`` in (0, 1), with e_max + f_max > 0.
* Stations (``start_station``, ``profile.vpi[].station``) are numbers of
  metres or text ``km+mmm.mmm`` (:func:`~easement.alignment.stationing.parse_station`).
* PIs are numbered from 0 in file order: ``pi[0]`` is the first ``[[pi]]``,
  in the layout's messages too.  VPIs likewise: ``profile.vpi[0]`` is VPI 0.
  The first and last VPIs are the ends of the profile and cannot have a
  curve.  The profile must cover the stations of the horizontal alignment
  (its last VPI at or after the end station).
* Without ``[[pi]]`` the alignment is one straight line.
* A railway's cant: a ``[cant]`` table and the ``cant`` keys of each
  ``[[pi]]``, or its ``[[cant.segment]]`` tables (:mod:`easement.app.cant_spec`);
  a road's ``[superelevation]`` (:mod:`easement.app.superelevation_spec`).
  Both hold in an alignment by ``[[element]]`` tables too.
* Instead of ``[[pi]]`` (and ``[end]``), ``[[element]]`` tables with a start
  bearing list the alignment by elements: :mod:`easement.app.element_spec`.
  Such an alignment may keep a file's station equations as
  ``[[station_equation]]`` tables (``station``, ``ahead``; an alignment by PIs
  refuses them): the LandXML export writes them back as ``StaEquation``.
* Every number is 0 or of a magnitude from 1e-12 to 1e9, and there are at
  most 20,000 PIs and VPIs (:data:`easement.limits.LIMITS`, the same for the
  command line and the web).  A transition design spec (with ``delta``,
  ``form``, ...) is refused with a message that names ``easement design``.

Every problem raises an :class:`~easement.errors.EasementError` with a
one-line message prefixed by the file name, and its ``field`` the spec path
at fault (``pi[2].entry.length``) where it is known: :class:`~easement.errors.SpecError`
for file, key and type problems,
:class:`~easement.errors.LayoutError` for a layout that is impossible (naming
the PI), and :class:`~easement.errors.EasementError` for values the alignment
or profile refuses.

>>> spec = parse_alignment_spec({
...     "speed_kmh": 100, "e_max": 0.07, "f_max": 0.12,
...     "start": {"easting": 0, "northing": 0}, "end": {"easting": 1400, "northing": 500},
...     "pi": [{"easting": 800, "northing": 0, "type": "transition-arc-transition", "radius": 600,
...             "entry": {"length": 100}}]})
>>> [e.kind for e in spec.route().horizontal.elements]
['line', 'transition', 'arc', 'transition', 'line']
>>> parse_alignment_spec({"speed_kmh": 100, "e_max": 0.07, "f_max": 0.12, "start": {"easting": 0, "northing": 0},
...     "end": {"easting": 9, "northing": 0}, "pi": [{"easting": 5, "northing": 1, "type": "arc", "raduis": 5}]})
Traceback (most recent call last):
...
easement.errors.SpecError: alignment spec: unknown key 'raduis' in pi[0]; did you mean 'radius'?
"""

from __future__ import annotations

import importlib
import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, replace
from functools import cached_property
from pathlib import Path

from ..construct import FORMS
from ..errors import EasementError, SpecError
from ..io.mapping import is_number, kind, named, read_mapping, show, under, wrong_kind
from ..families import FAMILIES
from ..limits import LIMITS, check_magnitudes
from ..units import DEFAULT_COMFORT_LIMIT, G, kmh_to_ms
from ..alignment.checks import DesignCriteria
from ..alignment.horizontal import (
    DEFAULT_SHAPE,
    LENGTH_KINDS,
    PI,
    TRANSITION_CASES,
    ArcSpec,
    GeneralTransitionSpec,
    HorizontalAlignment,
    TransitionArcTransitionSpec,
    TransitionSpec,
)
from ..alignment.route import Route
from ..alignment.specs import FamilyTransitionSpec
from ..alignment.vertical import ParabolaSpec, PolynomialSpec, VerticalProfile
from .cant_spec import PI_CANT_KEYS, CantSpec, parse_cant
from .spec_fields import check_keys, read_choice, read_number, read_station, read_table, require
from .superelevation_spec import SuperelevationSpec, parse_superelevation

__all__ = [
    "AlignmentSpec",
    "parse_alignment_spec",
    "load_alignment_spec",
    "load_alignment_specs",
    "TOP_KEYS",
    "POINT_KEYS",
    "PI_KEYS",
    "PI_TYPES",
    "TRANSITION_KEYS",
    "PROFILE_KEYS",
    "VPI_KEYS",
    "VPI_CURVES",
    "parse_profile",
]

#: Keys allowed at the top level of an alignment spec.
TOP_KEYS = ("name", "start_station", "speed_kmh", "speed", "comfort_limit", "e_max", "f_max", "g",
            "start", "end", "pi", "profile", "element", "superelevation", "cant", "station_equation")
#: The design keys (the criteria of the checks): required, but optional as a whole in an alignment by elements.
CRITERIA_KEYS = ("speed_kmh", "speed", "comfort_limit", "e_max", "f_max", "g")
#: Keys of ``[start]`` and ``[end]``.
POINT_KEYS = ("easting", "northing")
#: The curve types of a PI.
PI_TYPES = ("arc", "transition-arc-transition", "transition")
#: Keys of a ``[[pi]]`` table, besides easting, northing and type, by curve type.
TYPE_KEYS = {
    "arc": ("radius",),
    "transition-arc-transition": ("radius", "entry", "exit"),
    "transition": ("t1", "t2", "min_radius", "form"),
}
#: Keys allowed in a ``[[pi]]`` table.
PI_KEYS = ("easting", "northing", "type") + tuple(dict.fromkeys(k for keys in TYPE_KEYS.values() for k in keys)) \
    + PI_CANT_KEYS  # a railway's cant at the PI, of every type (app.cant_spec)
#: Keys of ``[pi.entry]`` and ``[pi.exit]``.
TRANSITION_KEYS = ("length", "family", "case", "length_kind", "shape", "form", "cant", "rail_head_distance",
                   "centre_of_gravity_height")
#: The keys of the paper's polynomial transition alone, and of a family transition alone (the Viennese bend's).
POLYNOMIAL_KEYS = ("case", "length_kind", "shape", "form")
FAMILY_KEYS = ("cant", "rail_head_distance", "centre_of_gravity_height")
#: The ``family`` of a transition: the paper's polynomial (the default), then :data:`easement.families.FAMILIES`.
TRANSITION_FAMILIES = ("polynomial",) + tuple(FAMILIES)
#: Keys of ``[profile]``.
PROFILE_KEYS = ("vpi",)
#: Keys of a ``[[profile.vpi]]`` table.
VPI_KEYS = ("station", "elevation", "curve", "length", "smooth", "form", "before", "interior_knots")
#: The vertical curves of a VPI.
VPI_CURVES = ("parabola", "polynomial")
_CURVE_KEYS = {"parabola": ("length",), "polynomial": ("length", "smooth", "form", "before", "interior_knots")}


# ------------------------------------------------------------------ checks
def _point(table, label: str) -> tuple[float, float]:
    if table is None:
        raise SpecError(f"missing table [{label}] (the {label} point: easting and northing in m)", field=label)
    table = read_table(table, label, "easting and northing (m)")
    if "elevation" in table:
        raise SpecError(f"unknown key 'elevation' in [{label}]; elevations come from the [profile] "
                        "(its [[profile.vpi]] tables)", field=f"{label}.elevation", value=table["elevation"])
    check_keys(table, POINT_KEYS, f"in [{label}]", label)
    return tuple(read_number(require(table, k, label, f"[{label}]", "m"), f"{label}.{k}", "m") for k in POINT_KEYS)


# ---------------------------------------------------------------------- PIs
def _family_transition(table, field: str, family: str) -> FamilyTransitionSpec:
    for key in POLYNOMIAL_KEYS:
        if key in table:
            raise SpecError(f"{field}.{key} is a key of the paper's polynomial transition, not of a {family} "
                            f"(family = {json.dumps(family)}: its length is the arc length); leave it out, or give "
                            f"family = \"polynomial\"", field=f"{field}.{key}", value=table[key])
    if family != "viennese-bend":
        for key in FAMILY_KEYS:
            if key in table:
                raise SpecError(f"{field}.{key} is a key of the viennese-bend (its coupling to the cant), not of a "
                                f"{family}; leave it out, or give family = \"viennese-bend\"",
                                field=f"{field}.{key}", value=table[key])
    length = read_number(require(table, "length", field, field, "the transition's arc length in m, > 0"),
                     f"{field}.length", "m", positive=True)
    cant = read_number(table.get("cant", 0.0), f"{field}.cant", "m")
    if cant < 0:
        raise SpecError(f"{field}.cant = {show(table['cant'])} must be >= 0 in m: the cant on the arc banks the "
                        "curve whichever way it turns", field=f"{field}.cant", value=table["cant"])
    rail = read_number(table.get("rail_head_distance", 1.5), f"{field}.rail_head_distance", "m", positive=True)
    height = read_number(table.get("centre_of_gravity_height", 0.0), f"{field}.centre_of_gravity_height", "m")
    if height < 0:
        raise SpecError(f"{field}.centre_of_gravity_height = {show(table['centre_of_gravity_height'])} must be "
                        ">= 0 in m", field=f"{field}.centre_of_gravity_height",
                        value=table["centre_of_gravity_height"])
    return FamilyTransitionSpec(family, length, cant, rail, height)


def _transition(table, field: str) -> TransitionSpec | FamilyTransitionSpec:
    table = read_table(table, field, f"transition keys ({', '.join(TRANSITION_KEYS)})")
    check_keys(table, TRANSITION_KEYS, f"in {field}", field)
    family = read_choice(table.get("family", "polynomial"), f"{field}.family", TRANSITION_FAMILIES)
    if family != "polynomial":
        return _family_transition(table, field, family)
    for key in FAMILY_KEYS:
        if key in table:
            raise SpecError(f"{field}.{key} is a key of a viennese-bend transition (family = \"viennese-bend\"), "
                            "not of the paper's polynomial; leave it out, or give the family",
                            field=f"{field}.{key}", value=table[key])
    length = read_number(require(table, "length", field, field, "the transition's length in m, > 0"),
                     f"{field}.length", "m", positive=True)
    case = read_choice(table.get("case", "a"), f"{field}.case", TRANSITION_CASES)
    kind = read_choice(table.get("length_kind", "delta"), f"{field}.length_kind", LENGTH_KINDS)
    shape = read_number(table.get("shape", DEFAULT_SHAPE), f"{field}.shape", "(dimensionless C)", positive=True)
    form = read_choice(table.get("form", "bezier"), f"{field}.form", FORMS)
    return TransitionSpec(length=length, case=case, length_kind=kind, shape=shape, form=form)


def _missing_tangent(field: str, given: list) -> str:
    """The key to mend in a "transition" PI that gives neither t1 and t2 nor min_radius alone."""
    if "min_radius" in given:
        return f"{field}.min_radius"  # with t1 or t2: the one too many
    if given:
        return f"{field}.{'t2' if given == ['t1'] else 't1'}"  # the other tangent length is missing
    return field


_PI_TYPES_WHAT = f"one of {', '.join(map(json.dumps, PI_TYPES))}"  # what a missing type should be


def _pi(i: int, table) -> PI:
    field = f"pi[{i}]"
    table = read_table(table, field, "PI keys (easting, northing, type, ...)")
    check_keys(table, PI_KEYS, f"in {field}", field)
    easting = read_number(require(table, "easting", field, field, "m"), f"{field}.easting", "m")
    northing = read_number(require(table, "northing", field, field, "m"), f"{field}.northing", "m")
    kind = read_choice(require(table, "type", field, field, _PI_TYPES_WHAT), f"{field}.type", PI_TYPES)
    for key in table:
        if key in ("easting", "northing", "type") or key in TYPE_KEYS[kind] or key in PI_CANT_KEYS:
            continue
        owners = " or ".join(json.dumps(t) for t, keys in TYPE_KEYS.items() if key in keys)
        raise SpecError(
            f"{field}.{key} is not used by type = {json.dumps(kind)} (it belongs to type = {owners}); "
            f"a {json.dumps(kind)} PI takes {', '.join(TYPE_KEYS[kind])}", field=f"{field}.{key}", value=table[key]
        )
    if kind == "arc":
        radius = read_number(require(table, "radius", field, field, "the arc's radius in m, > 0"),
                         f"{field}.radius", "m", positive=True)
        curve = ArcSpec(radius)
    elif kind == "transition-arc-transition":
        radius = read_number(require(table, "radius", field, field, "the arc's radius in m, > 0"),
                         f"{field}.radius", "m", positive=True)
        entry = _transition(require(table, "entry", field, field, "a table [pi.entry] with the transition's length"),
                            f"{field}.entry")
        exit_ = _transition(table["exit"], f"{field}.exit") if "exit" in table else None
        curve = TransitionArcTransitionSpec(radius, entry, exit_)
    else:
        given = [k for k in ("t1", "t2", "min_radius") if k in table]
        if given not in (["t1", "t2"], ["min_radius"]):
            raise SpecError(
                f"{field}: a \"transition\" PI needs t1 and t2 (tangent lengths from the PI, m) or "
                f"min_radius (m) alone; got {', '.join(given) or 'none of them'}", field=_missing_tangent(field, given)
            )
        values = {k: read_number(table[k], f"{field}.{k}", "m", positive=True) for k in given}
        form = read_choice(table.get("form", "bezier"), f"{field}.form", FORMS)
        curve = GeneralTransitionSpec(**values, form=form)
    return PI(easting, northing, curve)


# ------------------------------------------------------------------ profile
def _vpi_curve(i: int, table: Mapping, last: int):
    field = f"profile.vpi[{i}]"
    if "curve" not in table:
        extra = [k for k in table if k not in ("station", "elevation")]
        if extra:
            raise SpecError(f"{field}.{extra[0]} is given without a curve; add curve = \"parabola\" or \"polynomial\"",
                            field=f"{field}.{extra[0]}", value=table[extra[0]])
        return None
    curve = read_choice(table["curve"], f"{field}.curve", VPI_CURVES)
    if i in (0, last):
        end = "first" if i == 0 else "last"
        raise SpecError(
            f"{field}.curve = {json.dumps(curve)}: the {end} VPI is the {'start' if i == 0 else 'end'} of "
            "the profile and cannot have a vertical curve; curves go at interior VPIs", field=f"{field}.curve",
            value=curve
        )
    for key in table:
        if key in ("station", "elevation", "curve") or key in _CURVE_KEYS[curve]:
            continue
        raise SpecError(
            f"{field}.{key} is not used by curve = {json.dumps(curve)}; a {curve} takes "
            f"{', '.join(_CURVE_KEYS[curve])}", field=f"{field}.{key}", value=table[key]
        )
    length = read_number(require(table, "length", field, field, "the vertical curve's horizontal length in m, > 0"),
                     f"{field}.length", "m", positive=True)
    if curve == "parabola":
        return ParabolaSpec(length)
    smooth = table.get("smooth", False)
    if not isinstance(smooth, bool):
        raise SpecError(f"{field}.smooth = {show(smooth)} is {kind(smooth)}; give true (G3) or false (G2)",
                        field=f"{field}.smooth", value=smooth)
    form = read_choice(table.get("form", "bezier"), f"{field}.form", FORMS)
    before = None
    if "before" in table:
        before = read_number(table["before"], f"{field}.before", "m", positive=True)
    knots = table.get("interior_knots")
    if knots is not None:
        if not isinstance(knots, list) or not all(is_number(k) for k in knots):
            raise SpecError(f"{field}.interior_knots = {show(knots)} must be a list of numbers strictly inside (0, 1)",
                            field=f"{field}.interior_knots", value=knots)
        knots = tuple(float(k) for k in knots)
    try:
        return PolynomialSpec(length, smooth=smooth, form=form, interior_knots=knots, before=before)
    except SpecError:
        raise
    except EasementError as error:  # its field is the key (before, interior_knots): put under this VPI
        problem = under(error, field)
        raise type(problem)(f"{field}: {problem}", field=problem.field, value=problem.value) from None


def parse_profile(table) -> VerticalProfile:
    """The vertical profile of a ``[profile]`` table (its ``[[profile.vpi]]`` tables), checked as the module says.

    Raises :class:`~easement.errors.SpecError` for a key, type or count the
    table gets wrong and :class:`~easement.errors.EasementError` for a profile
    :class:`~easement.alignment.vertical.VerticalProfile` refuses, each with
    ``field`` the spec path at fault (``profile.vpi[1].length``); an
    alignment by elements (:mod:`easement.app.element_spec`) reads its profile here too.
    """
    table = read_table(table, "profile", "[[profile.vpi]] entries")
    check_keys(table, PROFILE_KEYS, "in [profile]", "profile")
    vpis = require(table, "vpi", "profile", "[profile]", "at least two [[profile.vpi]] tables")
    if not isinstance(vpis, list) or len(vpis) < 2:
        count = f"{len(vpis)} VPI" if isinstance(vpis, list) else kind(vpis)
        raise SpecError(f"profile.vpi is {count}; give at least two [[profile.vpi]] tables (station, elevation)",
                        field="profile.vpi", value=vpis if not isinstance(vpis, list) else None)
    points, specs = [], []
    last = len(vpis) - 1
    for i, entry in enumerate(vpis):
        field = f"profile.vpi[{i}]"
        entry = read_table(entry, field, "VPI keys (station, elevation, curve, ...)")
        check_keys(entry, VPI_KEYS, f"in {field}", field)
        station = read_station(require(entry, "station", field, field, "m or \"km+mmm.mmm\""), f"{field}.station")
        elevation = read_number(require(entry, "elevation", field, field, "m"), f"{field}.elevation", "m")
        points.append((station, elevation))
        spec = _vpi_curve(i, entry, last)
        if 0 < i < last:
            specs.append(spec)
    try:
        return VerticalProfile(points, specs)
    except EasementError as error:  # it names the VPI (profile.vpi[2].station); else the profile as a whole
        problem = under(error, "profile")
        raise type(problem)(f"profile: {problem}", field=problem.field, value=problem.value) from None


# ------------------------------------------------------------------- spec
@dataclass(frozen=True, eq=False)
class AlignmentSpec:
    """A validated alignment spec: the PIs, the profile and the design criteria.

    Parameters
    ----------
    name : str
        The route's name.
    start, end : tuple of float
        (easting, northing) of the start and end points, m.
    pis : tuple of PI
        The PIs with their curve specs.
    criteria : DesignCriteria
        Design speed and limits of the checks.
    start_station : float
        Station of the start point, m.
    profile : VerticalProfile or None
    source : str
        Prefix of the layout's error messages (the file name); ``""``: none.
    notes : tuple of str
        What a reader of another tool's file (:data:`FILE_READERS`) approximated
        or found inconsistent, one line each; the command line prints them as warnings.
    """

    name: str
    start: tuple
    end: tuple
    pis: tuple
    criteria: DesignCriteria
    start_station: float = 0.0
    profile: VerticalProfile | None = None
    source: str = "alignment spec"
    notes: tuple = ()
    superelevation: SuperelevationSpec | None = None  # [superelevation] (app.superelevation_spec), keyword
    cant: CantSpec | None = None  # [cant] and the PIs' cant keys (app.cant_spec), keyword

    @cached_property
    def _route(self) -> Route:
        try:
            horizontal = HorizontalAlignment.from_pis(self.start, self.pis, self.end, self.start_station)
            se = None if self.superelevation is None else self.superelevation.layout(horizontal,
                                                                                     self.criteria.speed_kmh)
            cant = None if self.cant is None else self.cant.layout(horizontal)
            return Route(horizontal, self.profile, self.name, superelevation=se, cant=cant)
        except EasementError as error:  # the layout names its PI or VPI (pi[2].radius, profile.vpi[1])
            raise named(CantSpec.field_of(error), self.source) from None

    def route(self) -> Route:
        """The route laid out from the PIs (:meth:`HorizontalAlignment.from_pis`) with the profile.

        Laid out once and kept.  An impossible layout is a
        :class:`~easement.errors.LayoutError` naming the PI, and a profile that
        does not cover the stations an :class:`~easement.errors.EasementError`,
        both prefixed with :attr:`source`.
        """
        return self._route


def _parse(mapping, source: str | None, default_name: str) -> AlignmentSpec:
    if not isinstance(mapping, Mapping):
        raise SpecError(f"an alignment spec is a table of keys (a JSON object), not {kind(mapping)}")
    wrong_kind(mapping, "alignment", "")
    check_keys(mapping, TOP_KEYS, "at top level")
    check_magnitudes(mapping, LIMITS, SpecError)
    pis = mapping.get("pi")
    if isinstance(pis, list) and len(pis) > LIMITS.max_pis:
        raise SpecError(f"pi has {len(pis)} PIs, above easement's limit of {LIMITS.max_pis} "
                        "(easement.limits.LIMITS.max_pis)", field="pi")
    profile = mapping.get("profile")
    vpis = profile.get("vpi") if isinstance(profile, Mapping) else None
    if isinstance(vpis, list) and len(vpis) > LIMITS.max_vpis:
        raise SpecError(f"profile.vpi has {len(vpis)} VPIs, above easement's limit of {LIMITS.max_vpis} "
                        "(easement.limits.LIMITS.max_vpis)", field="profile.vpi")
    name = mapping.get("name", default_name)
    if not isinstance(name, str) or not name.strip():
        raise SpecError(f"name = {show(name)} must be a non-empty string", field="name", value=name)
    start_station = read_station(mapping.get("start_station", 0.0), "start_station")

    if "element" in mapping and not any(key in mapping for key in CRITERIA_KEYS):  # by elements, unchecked
        from .element_spec import parse_elements

        return parse_elements(mapping, name.strip(), None, start_station, source or "")
    if "speed" in mapping and "speed_kmh" in mapping:
        raise SpecError(
            f"both speed = {show(mapping['speed'])} (m/s) and speed_kmh = "
            f"{show(mapping['speed_kmh'])} (km/h) are given; give one of them", field="speed", value=mapping["speed"]
        )
    if "speed" in mapping:
        speed = read_number(mapping["speed"], "speed", "m/s", positive=True)
    elif "speed_kmh" in mapping:
        speed = kmh_to_ms(read_number(mapping["speed_kmh"], "speed_kmh", "km/h", positive=True))
    else:
        raise SpecError("missing key 'speed_kmh' (the design speed in km/h; or speed in m/s)", field="speed_kmh")
    limits = {}
    for key, what in (("e_max", "the largest superelevation, a fraction such as 0.07"),
                      ("f_max", "the largest side friction factor, a fraction such as 0.12")):
        if key not in mapping:
            raise SpecError(f"missing key {key!r} ({what}; the minimum radius check needs it)", field=key)
        limits[key] = mapping[key]
    limits["comfort_limit"] = mapping.get("comfort_limit", DEFAULT_COMFORT_LIMIT)
    limits["g"] = mapping.get("g", G)
    try:  # DesignCriteria checks the types and ranges of the limits (and names them: e_max, g, ...)
        criteria = DesignCriteria(speed=speed, **limits)
    except EasementError as error:
        raise SpecError(str(error), field=error.field, value=error.value) from None

    if "element" in mapping:  # an alignment by elements: start and bearing, then [[element]] tables
        from .element_spec import parse_elements

        return parse_elements(mapping, name.strip(), criteria, start_station, source or "")
    if "station_equation" in mapping:  # kept for what the readers of other tools' files give (app.element_spec)
        raise SpecError("station_equation is read in an alignment by elements ([[element]]) only; an alignment by PIs "
                        "is stationed continuously: leave it out", field="station_equation")
    start = _point(mapping.get("start"), "start")
    end = _point(mapping.get("end"), "end")
    pis = mapping.get("pi", [])
    if not isinstance(pis, list):
        raise SpecError(f"pi = {show(pis)} is {kind(pis)}; give [[pi]] tables (a list of PIs)", field="pi", value=pis)
    pis = tuple(_pi(i, table) for i, table in enumerate(pis))
    profile = parse_profile(mapping["profile"]) if "profile" in mapping else None
    se = (parse_superelevation(mapping["superelevation"], e_max=criteria.e_max, pis=len(pis))
          if "superelevation" in mapping else None)
    cant = parse_cant(mapping.get("cant"), mapping.get("pi", []), len(pis), criteria.g)
    if cant is not None:
        pis = cant.couple(pis)
    return AlignmentSpec(name.strip(), start, end, pis, criteria, start_station, profile, source or "",
                         superelevation=se, cant=cant)


def parse_alignment_spec(mapping: Mapping, source: str | None = "alignment spec", name: str = "route") -> AlignmentSpec:
    """Validate an alignment spec mapping (a parsed TOML table or JSON object).

    Parameters
    ----------
    mapping : Mapping
        The keys of this module's docstring.
    source : str or None
        Name put before every error message (the file name); ``None`` or
        ``""``: none (the web, whose specs are no files).
    name : str
        The route's name when the mapping has no ``name``.

    Raises
    ------
    SpecError
        Unknown keys, wrong types, missing keys, conflicting keys, bad criteria.
    EasementError
        Values a vertical curve or the profile refuses (prefixed with ``source``).

    Every error's ``field`` is the spec path at fault (``"pi[2].entry.length"``,
    ``"profile.vpi[1].length"``, ``"start.easting"``) where it is known, else ``None``;
    so are the layout's errors from :meth:`AlignmentSpec.route`.
    """
    try:
        return _parse(mapping, source, name)
    except EasementError as error:
        raise named(error, source) from None


#: Alignment files of other tools, read as element-wise specs: suffix -> (module, function), where
#: ``function(path, name)`` returns ``(mapping, notes)``: the spec mapping and what it approximates (one
#: alignment: several without a name are an error); the module's ``alignment_mappings(path, name)``
#: returns the pairs of every alignment (:func:`load_alignment_specs`).
FILE_READERS = {".xml": ("easement.io.landxml.alignments", "alignment_mapping"),
                ".ifc": ("easement.io.ifc.read", "alignment_mapping")}


def load_alignment_spec(path: str | os.PathLike, name: str | None = None) -> AlignmentSpec:
    """Read and validate an alignment spec file (``.toml`` or ``.json``), or another tool's alignment file.

    A missing or unreadable file, an unknown suffix and a syntax error (with
    its line and column) are :class:`~easement.errors.SpecError`; the contents
    are checked by :func:`parse_alignment_spec`, with the file's name (without
    suffix) as the default route name.  The layout itself happens in
    :meth:`AlignmentSpec.route`.  A file of :data:`FILE_READERS` (LandXML
    ``.xml``) is read by its reader into an element-wise spec, ``name``
    choosing one of several alignments; its notes are :attr:`AlignmentSpec.notes`.
    """
    reader = FILE_READERS.get(Path(path).suffix.lower())
    if reader is None:
        if name is not None:
            raise SpecError(f"name = {name!r} chooses an alignment of a {', '.join(FILE_READERS)} file, not of "
                            f"{os.fspath(path)!r}", field="name", value=name)
        mapping, source = read_mapping(path, what="alignment spec file")
        return parse_alignment_spec(mapping, source, Path(path).stem)
    mapping, notes = getattr(importlib.import_module(reader[0]), reader[1])(path, name)
    return _file_spec(path, mapping, notes)


def _file_spec(path, mapping, notes) -> AlignmentSpec:
    spec = parse_alignment_spec(mapping, os.fspath(path), Path(path).stem)
    return replace(spec, notes=tuple(notes))


def load_alignment_specs(path: str | os.PathLike, name: str | None = None) -> tuple[AlignmentSpec, ...]:
    """Every alignment of a file, in file order: one for a spec file, all of another tool's file.

    ``easement alignment FILE`` without ``--name``.  A spec file (``.toml``,
    ``.json``) gives its one spec (:func:`load_alignment_spec`).  A file of
    :data:`FILE_READERS` gives every alignment it holds, or the one called
    ``name``: its reader module's ``alignment_mappings(path, name)`` returns
    the ``(mapping, notes)`` of each.
    """
    reader = FILE_READERS.get(Path(path).suffix.lower())
    if reader is None:
        return (load_alignment_spec(path, name),)
    found = importlib.import_module(reader[0]).alignment_mappings(path, name)
    return tuple(_file_spec(path, mapping, notes) for mapping, notes in found)
