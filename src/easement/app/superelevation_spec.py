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

Bounds: slopes from 0 to :data:`easement.limits.MAX_CROSS_SLOPE_PERCENT`
(20 %), the half width above 0 and up to :data:`easement.limits.MAX_HALF_WIDTH`
(50 m), lengths > 0 (runout ≥ 0); e_max at least the crown.  Every error is a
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
from dataclasses import dataclass

from .. import validate
from ..alignment.superelevation import (
    AXES,
    DEFAULT_NORMAL_CROWN,
    DEFAULT_RULES,
    DEFAULT_RUNOFF_ON_TANGENT,
    RULE_SETS,
    CurveSuperelevation,
    SuperelevationCriteria,
    SuperelevationLayout,
    design_superelevation,
)
from ..errors import EasementError, SpecError
from ..io.mapping import kind, show, under
from ..limits import MAX_CROSS_SLOPE_PERCENT, MAX_HALF_WIDTH

__all__ = ["SUPERELEVATION_KEYS", "CURVE_KEYS", "SuperelevationSpec", "parse_superelevation"]

#: Keys of ``[superelevation]``.
SUPERELEVATION_KEYS = ("rules", "e_max_percent", "normal_crown_percent", "lane_width", "half_width", "axis",
                       "runoff_on_tangent", "f_max", "max_relative_gradient_percent", "curve")
#: Keys of a ``[[superelevation.curve]]`` table.
CURVE_KEYS = ("pi", "e_percent", "runoff_length", "runout_length")

_WHERE = "superelevation"


def _keys(table: Mapping, known, path: str) -> None:
    from .alignment_spec import _check_keys  # one rule for unknown keys (imported here: it imports this module)

    _check_keys(table, known, f"in [{path}]", path)


def _number(value, field: str, unit: str | None) -> float:
    from .alignment_spec import _number

    return _number(value, field, unit or "(a fraction)")


def _between(value, field: str, low: float, high: float, unit: str | None, *, open_low: bool = False) -> float:
    number = _number(value, field, unit)
    if not (low < number if open_low else low <= number) or not number <= high:
        bracket = "(" if open_low else "["
        raise SpecError(f"{field} = {show(value)} must be in {bracket}{low:g}, {high:g}]" + (f" {unit}" if unit else ""),
                        field=field, value=value)
    return number


def _choice(value, field: str, valid) -> str:
    from .alignment_spec import _choice

    return _choice(value, field, valid)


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

    def layout(self, horizontal, speed_kmh: float) -> SuperelevationLayout:
        """The layout along ``horizontal`` at a design speed (km/h); errors name ``superelevation.…`` fields."""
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


def parse_superelevation(table, *, e_max: float, pis: int | None = None) -> SuperelevationSpec:
    """Validate a ``[superelevation]`` table (the module's keys); ``e_max`` is the spec's (a fraction), the
    default of ``e_max_percent``; ``pis`` the number of PIs (None: an alignment by elements)."""
    if not isinstance(table, Mapping):
        raise SpecError(f"{_WHERE} = {show(table)} is {kind(table)}; give a table ([superelevation])",
                        field=_WHERE, value=table)
    _keys(table, SUPERELEVATION_KEYS, _WHERE)
    rules = _choice(table.get("rules", DEFAULT_RULES), f"{_WHERE}.rules", tuple(RULE_SETS))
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
    if "lane_width" in table and "half_width" in table:
        raise SpecError(f"both {_WHERE}.lane_width and {_WHERE}.half_width are given (the same width, centreline to "
                        "edge); give one of them", field=f"{_WHERE}.half_width", value=table["half_width"])
    key = "half_width" if "half_width" in table else "lane_width"
    width = _between(table.get(key, 3.5), f"{_WHERE}.{key}", 0.0, MAX_HALF_WIDTH, "m", open_low=True)
    axis = _choice(table.get("axis", "centreline"), f"{_WHERE}.axis", AXES)
    on_tangent = _between(table.get("runoff_on_tangent", DEFAULT_RUNOFF_ON_TANGENT), f"{_WHERE}.runoff_on_tangent",
                          0.0, 1.0, None)
    f_max = gradient = None
    if "f_max" in table:
        f_max = _between(table["f_max"], f"{_WHERE}.f_max", 0.0, 0.99, None, open_low=True)
    if "max_relative_gradient_percent" in table:
        gradient = _between(table["max_relative_gradient_percent"], f"{_WHERE}.max_relative_gradient_percent", 0.0,
                            MAX_CROSS_SLOPE_PERCENT, "%", open_low=True) / 100.0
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
    return SuperelevationSpec(top, nc, width, axis, on_tangent, criteria, tuple(curves), tuple(keys))
