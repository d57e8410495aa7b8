r"""The ``[superelevation]`` table of an alignment spec: a road's cross slopes, designed along its curves.

.. code-block:: toml

   [superelevation]
   rules = "AASHTO-2018"            # the rule set of the checks' limits (easement.alignment.superelevation.RULE_SETS)
   e_max_percent = 6.0              # full superelevation of every curve; default: 100 * the spec's e_max
   normal_crown_percent = 2.0       # cross slope of the straights, falling to each side; default 2
   lane_width = 3.5                 # m, centreline to edge (or half_width = ...; not both); default 3.5
   axis = "centreline"              # or "left_edge" / "right_edge": the line kept at the profile
   runoff_on_tangent = 0.6667       # share of the runoff before a curve without transitions; default 2/3
   f_max = 0.12                     # optional user limit on the side friction (default: the rule set's f_max(v))
   max_relative_gradient_percent = 0.44   # optional user limit (default: the rule set's at the speed)
   [[superelevation.curve]]         # optional, per curve
   pi = 0                           # the PI (in an alignment by elements: the curve's index in station order)
   e_percent = 5.0                  # this curve's full e (0: it keeps the crown)
   runoff_length = 60.0             # m (default: the transition's length, or w e / Delta without one)
   runout_length = 24.0             # m (default: NC / e times the runoff length)

   # ... or the layout given explicitly, instead of designing it (then no e_max_percent, normal_crown_percent,
   # runoff_on_tangent nor [[superelevation.curve]]): segments in station order, each starting where the one
   # before ends, covering the alignment
   [[superelevation.segment]]
   start_station = 0.0              # m, or "km+mmm.mmm"
   length = 60.0                    # m, > 0
   start_left_percent = -2.0        # each side's slope, %: the rise going outwards from the axis (crown: -2, -2)
   end_left_percent = 2.0           # default: the start's
   start_right_percent = -2.0
   end_right_percent = -2.0
   shape = "clothoid"               # "constant" or a family's law ("clothoid": linear); default "constant"
                                    # where the slopes stay, else "clothoid"

Bounds: slopes from 0 to :data:`easement.limits.MAX_CROSS_SLOPE_PERCENT`
(20 %), the half width above 0 and up to :data:`easement.limits.MAX_HALF_WIDTH`
(50 m), lengths > 0 (runout ≥ 0); e_max at least the crown; a segment's
slopes from −20 % to 20 %.  The segments are the superelevation of an
alignment by ``[[element]]`` tables too (where the spec has no design speed,
they are its only way), as the design along its curves is where it has one.  Every error is a
:class:`~easement.errors.SpecError` naming the field
(``superelevation.curve[1].e_percent``).

>>> spec = parse_superelevation({"e_max_percent": 6, "curve": [{"pi": 0, "e_percent": 4}]}, e_max=0.07)
>>> spec.e_max, spec.normal_crown, spec.curves[0].e
(0.06, 0.02, 0.04)
>>> parse_superelevation({"axis": "middle"}, e_max=0.07)
Traceback (most recent call last):
...
easement.errors.SpecError: superelevation.axis = "middle" is not known; valid: "centreline", "left_edge", "right_edge"
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

from .. import validate
from ..alignment.superelevation import (
    AXES,
    DEFAULT_NORMAL_CROWN,
    DEFAULT_RULES,
    DEFAULT_RUNOFF_ON_TANGENT,
    RULE_SETS,
    SHAPES,
    CurveSuperelevation,
    SuperelevationCriteria,
    SuperelevationLayout,
    SuperelevationSegment,
    design_superelevation,
)
from ..errors import EasementError, SpecError
from ..io.mapping import kind, show, under
from ..limits import LIMITS, MAX_CROSS_SLOPE_PERCENT, MAX_HALF_WIDTH
from .spec_fields import check_keys, read_choice, read_number

__all__ = ["SUPERELEVATION_KEYS", "CURVE_KEYS", "SEGMENT_KEYS", "SuperelevationSpec", "parse_superelevation"]

#: Keys of ``[superelevation]``.
SUPERELEVATION_KEYS = ("rules", "e_max_percent", "normal_crown_percent", "lane_width", "half_width", "axis",
                       "runoff_on_tangent", "f_max", "max_relative_gradient_percent", "curve", "segment")
#: Keys of a ``[[superelevation.curve]]`` table.
CURVE_KEYS = ("pi", "e_percent", "runoff_length", "runout_length")
#: Keys of a ``[[superelevation.segment]]`` table.
SEGMENT_KEYS = ("start_station", "length", "start_left_percent", "end_left_percent", "start_right_percent",
                "end_right_percent", "shape")
#: The keys that design a layout, refused beside ``[[superelevation.segment]]``.
DESIGN_KEYS = ("e_max_percent", "normal_crown_percent", "runoff_on_tangent", "curve")

_WHERE = "superelevation"


def _keys(table: Mapping, known, path: str) -> None:
    check_keys(table, known, f"in [{path}]", path)


def _number(value, field: str, unit: str | None) -> float:
    return read_number(value, field, unit or "(a fraction)")


def _between(value, field: str, low: float, high: float, unit: str | None, *, open_low: bool = False) -> float:
    number = _number(value, field, unit)
    if not (low < number if open_low else low <= number) or not number <= high:
        bracket = "(" if open_low else "["
        raise SpecError(f"{field} = {show(value)} must be in {bracket}{low:g}, {high:g}]" + (f" {unit}" if unit else ""),
                        field=field, value=value)
    return number


@dataclass(frozen=True)
class SuperelevationSpec:
    """A validated ``[superelevation]`` table: the parameters of :func:`design_superelevation` (fractions, m).

    :meth:`layout` designs the layout along a laid-out horizontal alignment.
    """

    e_max: float
    normal_crown: float = DEFAULT_NORMAL_CROWN
    half_width: float = 3.5
    axis: str = "centreline"
    runoff_on_tangent: float = DEFAULT_RUNOFF_ON_TANGENT
    criteria: SuperelevationCriteria = SuperelevationCriteria()
    curves: tuple = ()      # CurveSuperelevation per [[superelevation.curve]] entry, in file order
    curve_keys: tuple = ()  # the entries' pi (their keys in design_superelevation's curves)
    segments: tuple = ()    # SuperelevationSegment per [[superelevation.segment]]: the layout as given
    e_max_key: str = "e_max"  # where e_max comes from: the spec's "e_max", "superelevation.e_max_percent" or
    #                           "superelevation.segment" (the slopes given); with_e_max designs again from "e_max"

    def with_e_max(self, e_max: float, flag: str = "--e-max") -> tuple[SuperelevationSpec, tuple[str, ...]]:
        """This table with the spec's e_max replaced (``easement alignment --e-max``), and what it kept.

        A layout designed from the spec's e_max (no ``e_max_percent``, no segments) is designed again with
        ``e_max`` (a fraction, in (0, 0.2] and at least the crown: else a :class:`SpecError` naming
        ``e_max``): full e on every arc not given its own ``e_percent``.  Explicit values (segments,
        ``e_max_percent``, a curve's ``e_percent``) are kept; the notes (one line each, the command line's
        warnings) say which.

        >>> spec = parse_superelevation({"curve": [{"pi": 1, "e_percent": 4}]}, e_max=0.06)
        >>> new, notes = spec.with_e_max(0.08)
        >>> new.e_max, new.curves[0].e, notes[0].split("; ")
        (0.08, 0.04, ['--e-max 0.08: superelevation.curve[0].e_percent = 4 % is kept (pi = 1)', 'the other curves are designed to e_max = 8 %'])
        """
        if self.e_max_key != "e_max":
            what = ("the layout's cross slopes given explicitly" if self.segments else
                    f"the full e of its curves, {100 * self.e_max:g} %")
            return self, (f"{flag} {e_max:g} changes the checks' e_max only: {self.e_max_key} gives {what}, "
                          "kept as given",)
        top = validate.finite("e_max", e_max, None, SpecError)
        if not 0.0 < top <= MAX_CROSS_SLOPE_PERCENT / 100.0 or top < self.normal_crown:
            raise SpecError(f"{flag} {e_max:g} designs the superelevation ([{_WHERE}] takes its e_max from the "
                            f"spec), and must be in (0, {MAX_CROSS_SLOPE_PERCENT / 100.0:g}] and at least the "
                            f"normal crown {self.normal_crown:g}", field="e_max", value=e_max)
        notes = tuple(f"{flag} {e_max:g}: {_WHERE}.curve[{j}].e_percent = {100 * c.e:g} % is kept (pi = {key}); "
                      f"the other curves are designed to e_max = {100 * top:g} %"
                      for j, (key, c) in enumerate(zip(self.curve_keys, self.curves)) if c.e is not None)
        return replace(self, e_max=top), notes

    def layout(self, horizontal, speed_kmh: float | None) -> SuperelevationLayout:
        """The layout along ``horizontal`` at a design speed (km/h): the segments as given, else designed;
        errors name ``superelevation.…`` fields."""
        if self.segments:
            try:
                return SuperelevationLayout(self.segments, self.axis, self.half_width, self.criteria)
            except EasementError as error:  # the chain's segments[i].start_station
                field = (error.field or "").replace("segments", f"{_WHERE}.segment", 1)
                text = str(error).replace("segments[", f"{_WHERE}.segment[")
                raise type(error)(text if f"{_WHERE}.segment" in text else f"{_WHERE}.segment: {text}", field=field,
                                  value=error.value) from None
        if speed_kmh is None:
            raise SpecError(f"{_WHERE}: designing the superelevation needs the design speed (speed_kmh, e_max, "
                            f"f_max) and the spec gives none; add them, or give [[{_WHERE}.segment]] tables",
                            field=f"{_WHERE}.segment")
        known = set(self.curve_keys)
        try:
            return design_superelevation(horizontal, speed_kmh, e_max=self.e_max, normal_crown=self.normal_crown,
                                         half_width=self.half_width, axis=self.axis,
                                         curves=dict(zip(self.curve_keys, self.curves)), criteria=self.criteria,
                                         runoff_on_tangent=self.runoff_on_tangent)
        except EasementError as error:
            field = error.field or ""
            text = str(error) if str(error).startswith(_WHERE) else f"{_WHERE}: {error}"
            for j, index in enumerate(self.curve_keys):  # a curve's own entry, where it has one
                if field.startswith((f"pi[{index}].", f"curve[{index}].", f"curves[{index}]")):
                    tail = field.split(".", 1)[1] if "." in field else "pi"
                    tail = {"e": "e_percent"}.get(tail, tail)
                    raise type(error)(text, field=f"{_WHERE}.curve[{j}].{tail}",
                                      value=error.value) from None
            if field.startswith("curves[") and known:
                raise type(error)(text, field=f"{_WHERE}.curve", value=error.value) from None
            problem = under(error, _WHERE) if field != "speed_kmh" else error
            raise type(problem)(text, field=problem.field, value=problem.value) from None


def _curve(j: int, table, pis: int | None) -> tuple[int, CurveSuperelevation]:
    path = f"{_WHERE}.curve[{j}]"
    if not isinstance(table, Mapping):
        raise SpecError(f"{path} = {show(table)} is {kind(table)}; give a table (pi, e_percent, ...)", field=path,
                        value=table)
    _keys(table, CURVE_KEYS, path)
    if "pi" not in table:
        raise SpecError(f"missing key 'pi' in [[{_WHERE}.curve]] {j} (the index of the PI, from 0)",
                        field=f"{path}.pi")
    index = validate.whole(f"{path}.pi", table["pi"], 0, None if pis is None else max(pis - 1, 0), SpecError,
                           show=show)
    if pis is not None and index >= pis:
        raise SpecError(f"{path}.pi = {index} names no PI: the spec has {pis}", field=f"{path}.pi", value=index)
    e = None
    if "e_percent" in table:
        e = _between(table["e_percent"], f"{path}.e_percent", 0.0, MAX_CROSS_SLOPE_PERCENT, "%") / 100.0
    runoff = runout = None
    if "runoff_length" in table:
        runoff = validate.positive(f"{path}.runoff_length", _number(table["runoff_length"], f"{path}.runoff_length",
                                                                   "m"), "m", SpecError)
    if "runout_length" in table:
        runout = validate.nonnegative(f"{path}.runout_length", _number(table["runout_length"],
                                                                      f"{path}.runout_length", "m"), "m", SpecError)
    return index, CurveSuperelevation(e, runoff, runout)


def _segment(j: int, table) -> SuperelevationSegment:
    from .cant_spec import segment_stretch  # one rule for the stretch of a segment table

    path, start, length = segment_stretch(j, table, _WHERE, SEGMENT_KEYS,
                                          (("start_left_percent", "the left side's slope, %"),
                                           ("start_right_percent", "the right side's slope, %")))
    slopes = {}
    for side in ("left", "right"):
        for end in ("start", "end"):
            key = f"{end}_{side}_percent"
            value = table.get(key, table[f"start_{side}_percent"])
            slopes[f"{end}_{side}"] = _between(value, f"{path}.{key}", -MAX_CROSS_SLOPE_PERCENT,
                                               MAX_CROSS_SLOPE_PERCENT, "%") / 100.0
    steady = slopes["start_left"] == slopes["end_left"] and slopes["start_right"] == slopes["end_right"]
    shape = read_choice(table.get("shape", "constant" if steady else "clothoid"), f"{path}.shape", SHAPES)
    if shape == "constant" and not steady:
        raise SpecError(f"{path}.shape = \"constant\" keeps the start slopes, and the end slopes differ; give "
                        "equal slopes or a ramp shape (\"clothoid\": linear)", field=f"{path}.shape", value=shape)
    return SuperelevationSegment(start, length, slopes["start_left"], slopes["end_left"], slopes["start_right"],
                                 slopes["end_right"], shape)


def _limits(table) -> tuple:
    """The user's ``f_max`` and ``max_relative_gradient_percent`` (a fraction), None where not given."""
    f_max = gradient = None
    if "f_max" in table:
        f_max = _between(table["f_max"], f"{_WHERE}.f_max", 0.0, 0.99, None, open_low=True)
    if "max_relative_gradient_percent" in table:
        gradient = _between(table["max_relative_gradient_percent"], f"{_WHERE}.max_relative_gradient_percent", 0.0,
                            MAX_CROSS_SLOPE_PERCENT, "%", open_low=True) / 100.0
    return f_max, gradient


def _width(table) -> float:
    if "lane_width" in table and "half_width" in table:
        raise SpecError(f"both {_WHERE}.lane_width and {_WHERE}.half_width are given (the same width, centreline to "
                        "edge); give one of them", field=f"{_WHERE}.half_width", value=table["half_width"])
    key = "half_width" if "half_width" in table else "lane_width"
    return _between(table.get(key, 3.5), f"{_WHERE}.{key}", 0.0, MAX_HALF_WIDTH, "m", open_low=True)


def _given(table, rules: str) -> SuperelevationSpec:
    """A ``[superelevation]`` with ``[[superelevation.segment]]`` tables: the layout as given."""
    for key in DESIGN_KEYS:
        if key in table:
            raise SpecError(f"{_WHERE}.{key} designs the layout, and [[{_WHERE}.segment]] tables give it; leave "
                            f"out one of them", field=f"{_WHERE}.{key}", value=table[key])
    entries = table["segment"]
    if not isinstance(entries, list) or not entries:
        what = "empty" if isinstance(entries, list) else kind(entries)
        raise SpecError(f"{_WHERE}.segment = {show(entries)} is {what}; give [[{_WHERE}.segment]] tables",
                        field=f"{_WHERE}.segment", value=entries)
    if len(entries) > LIMITS.max_pis:
        raise SpecError(f"{_WHERE}.segment has {len(entries)} segments, above easement's limit of {LIMITS.max_pis} "
                        "(easement.limits.LIMITS.max_pis)", field=f"{_WHERE}.segment")
    width = _width(table)
    axis = read_choice(table.get("axis", "centreline"), f"{_WHERE}.axis", AXES)
    f_max, gradient = _limits(table)
    segments = tuple(_segment(j, entry) for j, entry in enumerate(entries))
    top = max(max(abs(s.start_left), abs(s.end_left), abs(s.start_right), abs(s.end_right)) for s in segments)
    return SuperelevationSpec(top, DEFAULT_NORMAL_CROWN, width, axis, criteria=SuperelevationCriteria(rules, f_max,
                              gradient), segments=segments, e_max_key=f"{_WHERE}.segment")


def parse_superelevation(table, *, e_max: float | None, pis: int | None = None) -> SuperelevationSpec:
    """Validate a ``[superelevation]`` table (the module's keys); ``e_max`` is the spec's (a fraction), the
    default of ``e_max_percent``; ``pis`` the number of PIs (None: an alignment by elements)."""
    if not isinstance(table, Mapping):
        raise SpecError(f"{_WHERE} = {show(table)} is {kind(table)}; give a table ([superelevation])",
                        field=_WHERE, value=table)
    _keys(table, SUPERELEVATION_KEYS, _WHERE)
    rules = read_choice(table.get("rules", DEFAULT_RULES), f"{_WHERE}.rules", tuple(RULE_SETS))
    if "segment" in table:
        return _given(table, rules)
    if e_max is None:
        raise SpecError(f"{_WHERE}: designing the superelevation needs the design speed (speed_kmh, e_max, f_max) "
                        f"and the spec gives none; add them, or give [[{_WHERE}.segment]] tables",
                        field=f"{_WHERE}.segment")
    nc = _between(table.get("normal_crown_percent", 100.0 * DEFAULT_NORMAL_CROWN), f"{_WHERE}.normal_crown_percent",
                  0.0, MAX_CROSS_SLOPE_PERCENT, "%") / 100.0
    if "e_max_percent" in table:
        top = _between(table["e_max_percent"], f"{_WHERE}.e_max_percent", 0.0, MAX_CROSS_SLOPE_PERCENT, "%",
                       open_low=True) / 100.0
        field = f"{_WHERE}.e_max_percent"
    else:
        top, field = e_max, "e_max"
        if not 0.0 < top <= MAX_CROSS_SLOPE_PERCENT / 100.0:
            raise SpecError(f"e_max = {top!r} must be in (0, {MAX_CROSS_SLOPE_PERCENT / 100.0:g}] for a road's "
                            f"superelevation, or give {_WHERE}.e_max_percent", field="e_max", value=top)
    if top < nc:
        raise SpecError(f"{field} = {100 * top:g} % is below the normal crown {100 * nc:g} %: a curve banked less "
                        "than the crown keeps the crown; give at least the crown", field=field, value=top)
    width = _width(table)
    axis = read_choice(table.get("axis", "centreline"), f"{_WHERE}.axis", AXES)
    on_tangent = _between(table.get("runoff_on_tangent", DEFAULT_RUNOFF_ON_TANGENT), f"{_WHERE}.runoff_on_tangent",
                          0.0, 1.0, None)
    f_max, gradient = _limits(table)
    entries = table.get("curve", [])
    if not isinstance(entries, list):
        raise SpecError(f"{_WHERE}.curve = {show(entries)} is {kind(entries)}; give [[superelevation.curve]] tables",
                        field=f"{_WHERE}.curve", value=entries)
    keys, curves = [], []
    for j, entry in enumerate(entries):
        index, data = _curve(j, entry, pis)
        if index in keys:
            raise SpecError(f"{_WHERE}.curve[{j}].pi = {index} is given twice (also curve[{keys.index(index)}])",
                            field=f"{_WHERE}.curve[{j}].pi", value=index)
        if data.e is not None and 0.0 < data.e < nc:
            raise SpecError(f"{_WHERE}.curve[{j}].e_percent = {100 * data.e:g} % is below the normal crown "
                            f"{100 * nc:g} %; give 0 (the curve keeps its crown) or at least the crown",
                            field=f"{_WHERE}.curve[{j}].e_percent", value=100 * data.e)
        keys.append(index)
        curves.append(data)
    criteria = SuperelevationCriteria(rules, f_max, gradient)
    return SuperelevationSpec(top, nc, width, axis, on_tangent, criteria, tuple(curves), tuple(keys), e_max_key=field)
