r"""The cant of a railway alignment spec: the ``[cant]`` table, its trains, and the cant keys of each ``[[pi]]``.

.. code-block:: toml

   [cant]                         # optional: a railway; the cant layout, its checks and the rail-head lines
   rules = "en13803"              # the rule set of the checks' limits: "en13803" (default), "en13803-max",
                                  # "fra-arema" (easement.alignment.cant_checks.RULE_SETS), or "none"
   rail_distance = 1.5            # m, rail-centre distance (IFC RailHeadDistance); default 1.5
   axis = "centreline"            # or "inner_rail": the line kept at the profile's elevation
   # max_cant = 0.16              # any limit overrides its rule set's (m, m/m, m/s, m/s^2, m/s^3):
   # max_cant_deficiency, max_cant_excess, max_cant_gradient, max_cant_rate, max_cant_deficiency_rate,
   # max_lateral_acceleration, max_lateral_acceleration_rate, min_ramp_length
   [[cant.segment]]               # optional: the layout given explicitly, segment by segment, in station order
   start_station = 0.0            # m, or "km+mmm.mmm"; each segment starts where the one before ends
   length = 120.0                 # m, > 0
   start_cant = 0.0               # m, signed (right rail minus left: + in a left turn), |D| < rail_distance
   end_cant = 0.15                # m; default start_cant
   shape = "clothoid"             # "constant", a family's law ("clothoid": linear, "bloss", ...) or "curvature"
                                  # (D follows the curvature of the transition exactly under it); default
                                  # "constant" where the cants are equal, else "clothoid"
   [[cant.train]]                 # optional: the trains of the speed diagram besides the design speed
   name = "freight"
   speed_kmh = 80                 # km/h, > 0: its speed (constant) ...
   # speed_profile = [[0, 80], [1500, 60]]   # ... or a speed diagram: [station m, km/h] pairs, linear between

   [[pi]]
   # ... the PI's keys, and:
   cant = 0.15                    # m on the arc, >= 0 and below rail_distance (banks the curve either way)
   # cant_shape = "bloss"         # the ramps' shape; default: the transition's family ("curvature" under the
                                  # paper's polynomial: D proportional to kappa)
   # cant_ramp = 180.0            # m: the entry ramp (default: the entry transition's length)
   # cant_exit_ramp = 180.0       # m: the exit ramp (default: cant_ramp, or the exit transition's length)

``[[cant.segment]]`` tables give the layout instead of the PIs' cant keys
(both at once are refused, naming the PI's key) and are the cant of an
alignment by ``[[element]]`` tables (:mod:`easement.app.element_spec`), as
the IFC and LandXML readers produce it (:func:`easement.io.mapping.with_cant`).  They must cover
the alignment's stations without gaps (errors name ``cant.segment[i]``).
A ``[cant]`` without segments in an alignment by elements is a layout of
zero cant.

The design speed (``speed_kmh``; ``easement alignment --speed-kmh`` overrides
it) is always checked as the train ``"design"``.  A PI's ``cant`` also
couples a ``viennese-bend`` transition there (with ``centre_of_gravity_height``)
to its ramp: the bend takes the cant of the layout, so its own ``cant`` key
is left out (or equal).  Under ``[[cant.segment]]`` tables a bend coupled to
its cant (``centre_of_gravity_height`` > 0: its curvature follows its ramp)
must have the segment under it: the same start station and length (1e-6 m),
its ``start_cant``/``end_cant`` (a PI's bend: its ``cant``) and
``rail_head_distance`` = ``cant.rail_distance``.  Every problem is a :class:`~easement.errors.SpecError`
naming the field (``cant.train[1].speed_kmh``, ``pi[0].cant_ramp``).

>>> spec = parse_cant({"rules": "fra-arema", "train": [{"name": "slow", "speed_kmh": 36}]},
...                   [{"cant": 0.1}], 1)
>>> spec.criteria.limits.rule_set, spec.criteria.trains[0].speed, spec.curves[0].cant
('fra-arema', 10.0, 0.1)
>>> spec = parse_cant({"segment": [{"start_station": 0, "length": 50, "start_cant": 0, "end_cant": 0.1},
...                                {"start_station": 50, "length": 30, "start_cant": 0.1}]}, [], 0)
>>> spec.segments
((0.0, 50.0, 0.0, 0.1, 'clothoid'), (50.0, 30.0, 0.1, 0.1, 'constant'))
>>> parse_cant({"segment": [{"start_station": 0, "length": 50, "start_cant": 1.6}]}, [], 0)
Traceback (most recent call last):
...
easement.errors.SpecError: cant.segment[0].start_cant = 1.6 must be in (-1.5, 1.5) m: below the rail distance 1.5 m (cant.rail_distance) either way
>>> parse_cant({"axis": "outer"}, [], 0)
Traceback (most recent call last):
...
easement.errors.SpecError: cant.axis = "outer" is not known; valid: "centreline", "inner_rail"
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, replace

from ..alignment.cant import AXES, CANT_SHAPES, CantLayout, CantSegment, CurveCant, Train, cant_layout
from ..alignment.cant_checks import LIMIT_KEYS, RULE_SETS, CantCriteria, rule_set
from ..alignment.specs import FamilyTransitionSpec, TransitionArcTransitionSpec
from ..errors import EasementError, SpecError
from ..io.mapping import kind, show, under
from ..limits import LIMITS
from ..units import G, kmh_to_ms
from .spec_fields import check_keys, read_number, read_station

__all__ = ["CANT_KEYS", "TRAIN_KEYS", "PI_CANT_KEYS", "SEGMENT_KEYS", "CantSpec", "parse_cant", "segment_stretch",
           "NO_RULES", "MAX_RAIL_DISTANCE"]

#: Keys of ``[cant]``.
CANT_KEYS = ("rules", "rail_distance", "axis", "train", "segment") + LIMIT_KEYS
#: Keys of a ``[[cant.segment]]`` table.
SEGMENT_KEYS = ("start_station", "length", "start_cant", "end_cant", "shape")
#: Keys of a ``[[cant.train]]`` table.
TRAIN_KEYS = ("name", "speed_kmh", "speed_profile")
#: The cant keys of a ``[[pi]]`` table.
PI_CANT_KEYS = ("cant", "cant_shape", "cant_ramp", "cant_exit_ramp")
#: The largest rail-centre distance a spec may give, m (the widest gauges are 1.676 m).
MAX_RAIL_DISTANCE = 5.0
#: ``rules = "none"``: no rule set, only the limits the table gives.
NO_RULES = "none"
_UNDER = 1e-6  # m: a "curvature" segment this close to a transition's start and length lies under it
_UNITS = {"max_cant_gradient": "m/m", "max_cant_rate": "m/s", "max_cant_deficiency_rate": "m/s",
          "max_lateral_acceleration": "m/s^2", "max_lateral_acceleration_rate": "m/s^3"}


def _keys(table: Mapping, known, path: str) -> None:
    check_keys(table, known, f"in [{path}]", path)


def _choice(value, field: str, valid) -> str:
    options = ", ".join(json.dumps(v) for v in valid)
    if not isinstance(value, str) or value not in valid:
        what = "is not known" if isinstance(value, str) else f"is {kind(value)}"
        raise SpecError(f"{field} = {show(value)} {what}; valid: {options}", field=field, value=value)
    return value


def _train(j: int, table) -> Train:
    path = f"cant.train[{j}]"
    if not isinstance(table, Mapping):
        raise SpecError(f"{path} = {show(table)} is {kind(table)}; give a table (name, speed_kmh)", field=path,
                        value=table)
    _keys(table, TRAIN_KEYS, path)
    name = table.get("name", f"train {j}")
    if not isinstance(name, str) or not name.strip() or name.strip() == "design":
        raise SpecError(f"{path}.name = {show(name)} must be a non-empty string other than \"design\" (the "
                        "design speed's own train)", field=f"{path}.name", value=name)
    if "speed_kmh" not in table:
        raise SpecError(f"missing key 'speed_kmh' in [[cant.train]] {j} (the train's speed, km/h)",
                        field=f"{path}.speed_kmh")
    speed = kmh_to_ms(read_number(table["speed_kmh"], f"{path}.speed_kmh", "km/h", positive=True))
    points = table.get("speed_profile", [])
    if not isinstance(points, list):
        raise SpecError(f"{path}.speed_profile = {show(points)} is {kind(points)}; give [[station m, km/h], ...]",
                        field=f"{path}.speed_profile", value=points)
    profile = []
    for i, pair in enumerate(points):
        field = f"{path}.speed_profile[{i}]"
        if not isinstance(pair, list) or len(pair) != 2:
            raise SpecError(f"{field} = {show(pair)} must be a pair [station m, speed km/h]", field=field, value=pair)
        profile.append((read_number(pair[0], f"{field}[0]", "m"),
                        kmh_to_ms(read_number(pair[1], f"{field}[1]", "km/h", positive=True))))
    try:
        return Train(name.strip(), speed, tuple(profile))
    except EasementError as error:  # stations not increasing: profile[i].station
        index = (error.field or "").split("]")[0].split("[")[-1]
        raise SpecError(f"{path}.speed_profile[{index}][0]: {error}", field=f"{path}.speed_profile[{index}][0]",
                        value=error.value) from None


def _curve(i: int, table: Mapping, rail_distance: float) -> CurveCant | None:
    given = [k for k in PI_CANT_KEYS if k in table]
    if not given:
        return None
    path = f"pi[{i}]"
    if "cant" not in table:
        raise SpecError(f"{path}.{given[0]} is given without {path}.cant (m on the arc)", field=f"{path}.{given[0]}",
                        value=table[given[0]])
    cant = read_number(table["cant"], f"{path}.cant", "m")
    if not 0.0 <= cant < rail_distance:
        raise SpecError(f"{path}.cant = {show(table['cant'])} must be in [0, {rail_distance:g}) m: at least 0 (it "
                        f"banks the curve whichever way it turns) and below the rail distance {rail_distance:g} m",
                        field=f"{path}.cant", value=table["cant"])
    shape = None
    if "cant_shape" in table:
        shape = _choice(table["cant_shape"], f"{path}.cant_shape", CANT_SHAPES[1:])
    ramps = {key: read_number(table[key], f"{path}.{key}", "m", positive=True)
             for key in ("cant_ramp", "cant_exit_ramp") if key in table}
    return CurveCant(cant, shape, ramps.get("cant_ramp"), ramps.get("cant_exit_ramp"))


def segment_stretch(j: int, table, layer: str, keys: tuple, required: tuple) -> tuple[str, float, float]:
    """The common part of a ``[[cant.segment]]`` and a ``[[superelevation.segment]]`` table (``layer``):
    ``(path, start_station, length)``, its keys checked against ``keys`` and the ``(key, what)`` pairs of
    ``required`` present (besides start_station and length)."""
    path = f"{layer}.segment[{j}]"
    if not isinstance(table, Mapping):
        raise SpecError(f"{path} = {show(table)} is {kind(table)}; give a table ({', '.join(keys)})", field=path,
                        value=table)
    _keys(table, keys, path)
    for key, what in (("start_station", "m, or \"km+mmm.mmm\""), ("length", "m, > 0")) + required:
        if key not in table:
            raise SpecError(f"missing key {key!r} in [[{layer}.segment]] {j} ({what})", field=f"{path}.{key}")
    start = read_station(table["start_station"], f"{path}.start_station")
    return path, start, read_number(table["length"], f"{path}.length", "m", positive=True)


def _segment(j: int, table, rail_distance: float) -> tuple:
    """A ``[[cant.segment]]`` table as (start_station, length, start_cant, end_cant, shape), checked."""
    path, start, length = segment_stretch(j, table, "cant", SEGMENT_KEYS,
                                          (("start_cant", "m, signed: right rail minus left"),))
    cants = []
    for key in ("start_cant", "end_cant"):
        value = table.get(key, table["start_cant"])
        cant = read_number(value, f"{path}.{key}", "m")
        if not abs(cant) < rail_distance:
            raise SpecError(f"{path}.{key} = {show(value)} must be in ({-rail_distance:g}, {rail_distance:g}) m: "
                            f"below the rail distance {rail_distance:g} m (cant.rail_distance) either way",
                            field=f"{path}.{key}", value=value)
        cants.append(cant)
    shape = _choice(table.get("shape", "constant" if cants[0] == cants[1] else "clothoid"), f"{path}.shape",
                    CANT_SHAPES)
    if shape == "constant" and cants[0] != cants[1]:
        raise SpecError(f"{path}.end_cant = {show(table['end_cant'])} differs from start_cant = "
                        f"{show(table['start_cant'])} in a constant segment; give equal cants or a ramp shape "
                        "(\"clothoid\": linear)", field=f"{path}.end_cant", value=table["end_cant"])
    return start, length, cants[0], cants[1], shape


def _follows(horizontal, j: int, start: float, length: float):
    """The transition element exactly under a ``"curvature"`` segment (within 1e-6 m): (start, length, geometry)."""
    for element in horizontal.elements:
        if element.kind == "transition" and abs(element.start_station - start) <= _UNDER and \
                abs(element.length - length) <= _UNDER:
            return element.start_station, element.length, element.geometry
    raise SpecError(f"cant.segment[{j}].shape = \"curvature\" follows the curvature of the transition exactly "
                    f"under it, and no transition starts at {start!r} m with the length {length!r} m; give a "
                    "family's law (\"clothoid\": linear)", field=f"cant.segment[{j}].shape", value="curvature")


def _bend_keys(horizontal, element) -> tuple[str, str, str, str]:
    """The spec's keys of a Viennese bend's cant: (where, start key, end key, rail key) — ``element[i]``'s
    ``start_cant``/``end_cant``, or a PI's ``pi[k].entry.cant`` (``exit``) for both ends."""
    if element.pi is None:
        where = f"element[{element.index}]"
        return where, f"{where}.start_cant", f"{where}.end_cant", f"{where}.rail_head_distance"
    first = next(e for e in horizontal.elements if e.pi == element.pi)
    where = f"pi[{element.pi}].{'entry' if first is element else 'exit'}"
    return where, f"{where}.cant", f"{where}.cant", f"{where}.rail_head_distance"


def _check_bend(horizontal, element, segments: tuple, rail_distance: float) -> None:
    """Refuse a Viennese bend coupled to its cant (``centre_of_gravity_height`` > 0) whose cant ramp is not the
    ``[[cant.segment]]`` under it: the same stations (within 1e-6 m), start and end cant and rail distance.

    Its horizontal curvature carries the term −(h ΔD/(b L²)) f''(t) of its own ramp (docs/cant.md): a layout
    whose ramp differs there would describe another plan.
    """
    spiral = getattr(element.geometry, "spiral", None)
    if spiral is None or spiral.family != "viennese-bend" or not spiral.centre_of_gravity_height > 0.0:
        return
    s0, s1 = element.start_station, element.end_station
    where, start_key, end_key, rail_key = _bend_keys(horizontal, element)
    bend = (f"{where} is a Viennese bend coupled to its cant (centre_of_gravity_height = "
            f"{spiral.centre_of_gravity_height:g} m) over stations {s0:.6f} to {s1:.6f} m, {element.length:.6f} m")
    why = "its horizontal curvature follows the cant ramp under it (docs/cant.md)"
    under_ = [j for j, (a, length, *_rest) in enumerate(segments) if a - _UNDER <= s0 < a + length - _UNDER]
    if not under_:  # the layout does not reach the bend: the route's cover check names it
        return
    j = under_[0]
    start, length, d0, d1, _shape = segments[j]
    if abs(start - s0) > _UNDER:
        raise SpecError(f"cant.segment[{j}].start_station = {start!r} m: the segment runs {start:.6f} to "
                        f"{start + length:.6f} m across the start of {where}; {bend}, and {why}: give a segment "
                        f"that starts at {s0:.6f} m and is {element.length:.6f} m long",
                        field=f"cant.segment[{j}].start_station", value=start)
    if abs(length - element.length) > _UNDER:
        raise SpecError(f"cant.segment[{j}].length = {length!r} m differs from the length of {where}: {bend}, and "
                        f"{why}; give cant.segment[{j}].length = {element.length:.6f} m (to station {s1:.6f} m)",
                        field=f"cant.segment[{j}].length", value=length)
    for key, mine, theirs, end in ((start_key, spiral.cant[0], d0, "start"), (end_key, spiral.cant[1], d1, "end")):
        if abs(mine - theirs) > _UNDER:
            value = mine if key.endswith(("start_cant", "end_cant")) else max(abs(c) for c in spiral.cant)
            valid = theirs if key.endswith(("start_cant", "end_cant")) else max(abs(d0), abs(d1))
            raise SpecError(f"{key} = {value!r} m: the bend's cant at its {end} is {mine!r} m, and cant.segment[{j}]"
                            f".{end}_cant = {theirs!r} m under it; {bend}, and {why}: give {key} = {valid!r} m "
                            f"(the ramp {d0!r} to {d1!r} m of cant.segment[{j}])", field=key, value=value)
    if abs(spiral.rail_head_distance - rail_distance) > _UNDER:
        raise SpecError(f"{rail_key} = {spiral.rail_head_distance!r} m differs from cant.rail_distance = "
                        f"{rail_distance!r} m: the bend's cant angle is D / b with the layout's b; give {rail_key} = "
                        f"{rail_distance!r} m", field=rail_key, value=spiral.rail_head_distance)


def _segment_field(error: EasementError, layers=("cant", "superelevation")) -> EasementError:
    """A layout error about ``segments[i]`` (CantLayout's chain; Route's cover, ``cant.segments`` or
    ``superelevation.segments``) under the spec's ``cant.segment`` (``superelevation.segment``)."""
    field = error.field or ""
    for layer, old in [(layer, f"{layer}.segments") for layer in layers] + [("cant", "segments")]:
        if field == old or field.startswith(old + "[") or field.startswith(old + "."):
            new = f"{layer}.segment" + field[len(old):]
            text = str(error).replace("segments[", f"{layer}.segment[")
            return type(error)(text if new.split("[")[0] in text else f"{new.split('[')[0]}: {text}", field=new,
                               value=error.value)
    return error


@dataclass(frozen=True)
class CantSpec:
    """A validated ``[cant]`` table with the cant of every PI.

    ``curves`` has one :class:`~easement.alignment.cant.CurveCant` or ``None``
    per PI; ``criteria`` the checks' limits and trains.
    """

    curves: tuple
    criteria: CantCriteria
    rail_distance: float = 1.5
    axis: str = "centreline"
    segments: tuple = ()  # [[cant.segment]]: (start_station, length, start_cant, end_cant, shape) each, keyword

    def layout(self, horizontal) -> CantLayout:
        """The cant layout along ``horizontal``: the ``[[cant.segment]]`` tables, else designed from the PIs'
        cant (:func:`~easement.alignment.cant.cant_layout`; no PIs: zero cant).  Errors name the spec field."""
        if not self.segments:
            return cant_layout(horizontal, self.curves if getattr(horizontal, "pis", ()) else (),
                               rail_distance=self.rail_distance, axis=self.axis)
        chain = []
        for j, (start, length, d0, d1, shape) in enumerate(self.segments):
            follows = None
            if shape == "curvature":
                start, length, follows = _follows(horizontal, j, start, length)
            try:
                chain.append(CantSegment(start, length, d0, d1, shape, follows=follows))
            except EasementError as error:
                problem = under(error, f"cant.segment[{j}]")
                raise type(error)(f"cant.segment[{j}]: {error}", field=problem.field, value=problem.value) from None
        try:
            layout = CantLayout(tuple(chain), self.rail_distance, self.axis)
        except EasementError as error:
            raise _segment_field(error) from None
        for element in horizontal.elements:
            _check_bend(horizontal, element, self.segments, self.rail_distance)
        return layout

    @staticmethod
    def field_of(error: EasementError) -> EasementError:
        """A route's error about its cant's (superelevation's) cover, field ``cant.segments``, named as the spec's
        ``cant.segment`` (``superelevation.segment``)."""
        return _segment_field(error)

    def couple(self, pis: tuple) -> tuple:
        """The PIs with every Viennese bend coupled to the cant (``centre_of_gravity_height`` > 0) given the
        PI's cant and the rail distance: the bend takes the cant of the ramp under it."""
        out = []
        for i, pi in enumerate(pis):
            curve, spec = self.curves[i] if i < len(self.curves) else None, pi.curve
            if curve is None or not isinstance(spec, TransitionArcTransitionSpec):
                out.append(pi)
                continue
            ends = {}
            for which in ("entry", "exit"):
                end = getattr(spec, which)
                if isinstance(end, FamilyTransitionSpec) and end.centre_of_gravity_height > 0.0:
                    for key, value, want in (("cant", end.cant, curve.cant),
                                             ("rail_head_distance", end.rail_head_distance, self.rail_distance)):
                        if value != want and not (key == "cant" and value == 0.0) and \
                                not (key == "rail_head_distance" and value == 1.5):
                            raise SpecError(
                                f"pi[{i}].{which}.{key} = {value!r} m differs from the cant layout's {want!r} m "
                                f"(pi[{i}].cant, cant.rail_distance): the Viennese bend takes its cant from the "
                                "ramp under it; leave the key out", field=f"pi[{i}].{which}.{key}", value=value)
                    ends[which] = replace(end, cant=curve.cant, rail_head_distance=self.rail_distance)
            out.append(pi._replace(curve=replace(spec, **ends)) if ends else pi)
        return tuple(out)


def parse_cant(table, pi_tables, pis: int, gravity: float = G) -> CantSpec | None:
    """Validate a ``[cant]`` table (``None``: none) and the cant keys of the ``[[pi]]`` tables (``pis`` of them).

    ``None`` when neither a ``[cant]`` table nor any PI's cant key is given.  ``gravity`` (m/s²) is the
    checks' g: the spec's ``g`` (its design criteria's), so that the plan and the cant use one g.
    """
    pi_tables = [t if isinstance(t, Mapping) else {} for t in (pi_tables if isinstance(pi_tables, list) else [])]
    if table is None and not any(k in t for t in pi_tables for k in PI_CANT_KEYS):
        return None
    table = {} if table is None else table
    if not isinstance(table, Mapping):
        raise SpecError(f"cant = {show(table)} is {kind(table)}; give a table ([cant])", field="cant", value=table)
    _keys(table, CANT_KEYS, "cant")
    rules = _choice(table.get("rules", "en13803"), "cant.rules", tuple(RULE_SETS) + (NO_RULES,))
    rail = read_number(table.get("rail_distance", 1.5), "cant.rail_distance", "m", positive=True)
    if rail > MAX_RAIL_DISTANCE:
        raise SpecError(f"cant.rail_distance = {show(table['rail_distance'])} must be at most "
                        f"{MAX_RAIL_DISTANCE:g} m (a rail-centre distance: 1.5 m for standard gauge)",
                        field="cant.rail_distance", value=table["rail_distance"])
    axis = _choice(table.get("axis", "centreline"), "cant.axis", AXES)
    overrides = {}
    for key in LIMIT_KEYS:
        if key in table:
            number = read_number(table[key], f"cant.{key}", _UNITS.get(key, "m"))
            if number < 0 or (number == 0 and key != "min_ramp_length"):
                raise SpecError(f"cant.{key} = {show(table[key])} must be > 0 in {_UNITS.get(key, 'm')}",
                                field=f"cant.{key}", value=table[key])
            overrides[key] = number
    limits = rule_set(None if rules == NO_RULES else rules, **overrides)
    trains = table.get("train", [])
    if not isinstance(trains, list):
        raise SpecError(f"cant.train = {show(trains)} is {kind(trains)}; give [[cant.train]] tables",
                        field="cant.train", value=trains)
    trains = tuple(_train(j, t) for j, t in enumerate(trains))
    names = [t.name for t in trains]
    for j, name in enumerate(names):
        if name in names[:j]:
            raise SpecError(f"cant.train[{j}].name = {json.dumps(name)} is given twice; name each train once",
                            field=f"cant.train[{j}].name", value=name)
    segments = table.get("segment", [])
    if not isinstance(segments, list):
        raise SpecError(f"cant.segment = {show(segments)} is {kind(segments)}; give [[cant.segment]] tables",
                        field="cant.segment", value=segments)
    if len(segments) > LIMITS.max_pis:
        raise SpecError(f"cant.segment has {len(segments)} segments, above easement's limit of {LIMITS.max_pis} "
                        "(easement.limits.LIMITS.max_pis)", field="cant.segment")
    segments = tuple(_segment(j, t, rail) for j, t in enumerate(segments))
    if segments:
        given = [(i, k) for i, t in enumerate(pi_tables) for k in PI_CANT_KEYS if k in t]
        if given:
            i, key = given[0]
            raise SpecError(f"pi[{i}].{key} and [[cant.segment]] are both given; the segments are the whole cant "
                            f"layout: leave out the PIs' cant keys, or the segments", field=f"pi[{i}].{key}",
                            value=pi_tables[i][key])
    curves = tuple(_curve(i, t, rail) for i, t in enumerate(pi_tables[:pis]))
    return CantSpec(curves + (None,) * (pis - len(curves)), CantCriteria(limits, trains, gravity), rail, axis,
                    segments=segments)

