r"""Batch design and analysis: many transitions, or many points, per call.

Designers sweep thousands of candidate transitions (a genetic algorithm over the
transition parameters, say) and set out long routes at fine station intervals.
This module does the same work as :func:`easement.construct.design` and the
methods of :class:`~easement.curves.TransitionCurve`, vectorized:

* :func:`design` — one row of endpoint conditions per design, as columns of a
  table (the keys of a spec file, ``start_angle`` for ``[start] angle``).  The
  paper's closed forms (Eqs. 5–10 Bézier, 12–15 B-spline) run over whole
  columns; the general solver factors one matrix per condition pattern and
  solves for every row that has it; rows of different patterns are grouped
  internally.  A row that the single design would refuse is reported, with the
  single design's own message, without failing the others (``errors="report"``,
  the default) — or raises (``errors="raise"``).
* :func:`evaluate` — y, y', y'', y''', θ, κ, R, dκ/dl and z for many curves at
  many points, arrays shaped ``(curves, points)``, in cache-sized chunks (bounded
  memory), optionally into caller-owned ``out=`` arrays.
* :func:`lengths`, :func:`station`, :func:`x_at_station`,
  :func:`point_at_station` — arc length by Gauss–Legendre per span and the
  inverse by a bracketed Newton iteration.
* :func:`max_abs_z`, :func:`max_abs_curvature`, :func:`min_abs_radius`,
  :func:`analyze` — where |z| and |κ| are largest.

Every function takes a :class:`~easement.curves.TransitionCurve`, a sequence
of them, a :class:`CurveBatch` (curves sharing degree and knots) or a
:class:`BatchDesign`; for a single curve the ``curves`` axis is dropped.

>>> import numpy as np
>>> result = design({"delta": [500.0, 559.0],
...                  "start_y": 0.0, "start_angle": [45.0, 18.43494882292201],
...                  "start_radius": [-1000.0, -995.0],
...                  "end_y": [250.0, 0.0], "end_angle": [26.56505117707799, 0.0],
...                  "end_radius": [np.nan, 497.5]})
>>> result.degree.tolist(), result.ok.tolist()
([4, 5], [True, True])
>>> (result.ordinates[0, :5] / 500).round(4).tolist()
[0.0, 0.25, 0.3821, 0.375, 0.5]
>>> bool(np.isnan(result.ordinates[0, 5]))   # case b has five ordinates, case c six
True
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import numpy as np

from . import construct
from .conditions import CASES, REQUIRED, Conditions
from .curves import TransitionCurve
from .errors import ConditionError, DegreeError, EasementError
from .io.spec import parse_spec
from .limits import LIMITS
from .kernels import bspline
from .engine import (  # noqa: F401  (re-exported: easement.batch is the public home of both halves)
    DEFAULT_CHUNK, ENGINES, QUANTITIES, Analysis, CurveBatch, _freeze, analyze, evaluate, lengths,
    max_abs_curvature, max_abs_z, min_abs_radius, point_at_station, station, x_at_station,
)

__all__ = [
    "COLUMNS",
    "QUANTITIES",
    "DEFAULT_CHUNK",
    "ENGINES",
    "BatchDesign",
    "CurveBatch",
    "Analysis",
    "table",
    "design",
    "evaluate",
    "lengths",
    "station",
    "x_at_station",
    "point_at_station",
    "max_abs_z",
    "max_abs_curvature",
    "min_abs_radius",
    "analyze",
]

#: Rows of conditions designed per block in :func:`design`.
DESIGN_BLOCK = 32768

ENDS = ("start", "end")
#: Quantities at one end, as the keys of ``[start]`` / ``[end]`` in a spec file.
END_COLUMNS = ("y", "angle", "radius", "curvature", "smooth", "curvature_rate")
#: Columns :func:`design` reads: ``delta``, ``case`` and ``start_*`` / ``end_*``.
COLUMNS = ("delta", "case") + tuple(f"{e}_{q}" for e in ENDS for q in END_COLUMNS)

_QUANTITY_INDEX = ("y", "angle", "curvature", "curvature_rate")  # derivative order 0..3
_CASE_LETTERS = tuple(CASES)


# =====================================================================
# Batch design
# =====================================================================
def table(conditions: Sequence[Conditions]) -> dict[str, np.ndarray]:
    """The columns :func:`design` reads, from a sequence of :class:`Conditions`.

    Free quantities are NaN; ``case`` is included when any row has one.

    >>> from easement.reference import example_conditions
    >>> columns = table([example_conditions("b"), example_conditions("c")])
    >>> columns["delta"].tolist(), columns["end_curvature"].tolist()
    ([500.0, 559.0], [nan, 0.0020100502512562816])
    """
    rows = list(conditions)
    out = {"delta": np.array([c.delta for c in rows], dtype=float)}
    for label in ENDS:
        for name in _QUANTITY_INDEX:
            values = [getattr(getattr(c, label), name) for c in rows]
            out[f"{label}_{name}"] = np.array([np.nan if v is None else v for v in values], dtype=float)
    if any(c.case for c in rows):
        out["case"] = np.array([c.case or "" for c in rows], dtype=object)
    return out


def _read_columns(conditions) -> tuple[dict, int]:
    """Columns as arrays of one length ``C`` (scalars broadcast); unknown names are errors."""
    if isinstance(conditions, np.ndarray) and conditions.dtype.names:
        conditions = {name: conditions[name] for name in conditions.dtype.names}
    elif not isinstance(conditions, Mapping) and isinstance(conditions, Sequence) and conditions \
            and all(isinstance(c, Conditions) for c in conditions):
        conditions = table(conditions)
    if not isinstance(conditions, Mapping) and not hasattr(conditions, "keys"):
        raise ConditionError(
            f"conditions = {type(conditions).__name__} is not a table of columns; give a mapping of "
            f"column name -> array (columns: {', '.join(COLUMNS)}) or a sequence of Conditions"
        )
    columns, size = {}, None
    for key in conditions.keys():
        name = str(key)
        if name not in COLUMNS:
            close = difflib.get_close_matches(name, COLUMNS, n=1)
            hint = f"did you mean {close[0]!r}?" if close else f"valid columns: {', '.join(COLUMNS)}"
            raise ConditionError(f"conditions: unknown column {name!r}; {hint}")
        raw = conditions[key]
        try:
            if name == "case":
                value = np.asarray(raw)
                if value.dtype.kind not in "US":
                    value = np.asarray(raw, dtype=object)
            elif name.endswith("_smooth"):
                value = np.asarray(raw)
                if value.dtype != bool:
                    raise TypeError
            else:
                value = np.asarray(raw, dtype=float)
        except (TypeError, ValueError):
            kind = "true/false values" if name.endswith("_smooth") else "numbers (NaN for free)"
            if name == "case":
                kind = "case letters a-e (or None)"
            raise ConditionError(f"conditions: column {name!r} must hold {kind}") from None
        if value.ndim > 1:
            raise ConditionError(f"conditions: column {name!r} has shape {value.shape}; give one value per row")
        if value.ndim == 1:
            if size is None:
                size = value.size
            elif value.size != size:
                raise ConditionError(
                    f"conditions: column {name!r} has {value.size} rows, but other columns have {size}; "
                    "give every column the same length (or one value for all rows)"
                )
        if value is raw or (isinstance(raw, np.ndarray) and np.shares_memory(value, raw)):
            value = value.copy()  # the result keeps its inputs (errors, curve(i)): never the caller's array
        value.setflags(write=False)
        columns[name] = value
    if "delta" not in columns:
        raise ConditionError("conditions: missing column 'delta' (the abscissa of the end point, m > 0)")
    size = 1 if size is None else size
    return columns, size


def _given(value, size: int) -> np.ndarray:
    return np.zeros(size, dtype=bool) if value is None else ~np.isnan(value)


def _case_code(letter) -> int:
    """0..4 for the paper's cases a..e, -1 for no case (None, NaN, ""), -2 for anything else."""
    if letter is None or letter == "" or (isinstance(letter, float) and math.isnan(letter)):
        return -1
    if not isinstance(letter, str):
        return -2
    key = letter.strip().lower()
    return _CASE_LETTERS.index(key) if key in CASES else -2


class _Block(NamedTuple):
    """Normalized conditions of a block of rows: what each end imposes, NaN where free."""

    delta: np.ndarray
    values: dict  # (end, quantity) -> array or None, quantity in _QUANTITY_INDEX
    given: dict  # (end, quantity) -> bool array, or None where no row gives it
    case: np.ndarray | None  # case index 0..4, -1 none, -2 unknown
    bad: np.ndarray  # rows the single design refuses on their values


def _column(columns, name, rows, size):
    """A column's values for ``rows``; a column given as one value stays 0-d (it broadcasts)."""
    value = columns.get(name)
    if value is None or value.ndim == 0:
        return value
    return value[rows]


def _take(value, idx):
    """``value[idx]``, or ``value`` itself if it is 0-d (the same for every row)."""
    return value if value.ndim == 0 else value[idx]


def _fill(value, where, want: float) -> np.ndarray:
    """``value`` with its NaN (free) entries replaced by ``want`` where ``where`` holds."""
    if value is None:
        return np.where(where, want, np.nan)
    return np.where(where & np.isnan(value), want, value)


def _normalize(columns: dict, rows: slice, size: int) -> _Block:
    """The single design's value rules (spec file → ``EndCondition.make`` → ``Conditions`` → ``preset``), vectorized.

    Marks as ``bad`` every row the single design refuses for its *values*; the
    rules that depend only on which quantities are given (a curvature rate needs
    the angle, a degree that does not fit, a singular system) are decided once
    per pattern by running the single design on one row of it.
    """
    bad = np.zeros(size, dtype=bool)
    given = {}
    delta = _column(columns, "delta", rows, size)
    bad |= ~np.isfinite(delta) | ~(delta > 0) | _out_of_range(delta)
    case = None
    raw = columns.get("case")
    if raw is not None:
        if raw.ndim == 0:
            case = np.array(_case_code(raw.item()), dtype=np.int8)
        elif raw.dtype.kind in "US":
            low = np.char.lower(np.char.strip(raw[rows].astype(str)))
            case = np.full(size, -2, dtype=np.int8)
            case[low == ""] = -1
            for ci, letter in enumerate(_CASE_LETTERS):
                case[low == letter] = ci
        else:
            case = np.array([_case_code(v) for v in raw[rows]], dtype=np.int8)
        bad |= case == -2
    values = {}
    for e, label in enumerate(ENDS):
        y = _column(columns, f"{label}_y", rows, size)
        angle = _column(columns, f"{label}_angle", rows, size)
        radius = _column(columns, f"{label}_radius", rows, size)
        curvature = _column(columns, f"{label}_curvature", rows, size)
        rate = _column(columns, f"{label}_curvature_rate", rows, size)
        smooth = _column(columns, f"{label}_smooth", rows, size)
        if case is not None and np.any(case >= 0):
            # spec.py: fill the case's fixed values before EndCondition.make, then preset() checks.
            for ci, letter in enumerate(_CASE_LETTERS):
                here = case == ci
                if not here.any():
                    continue
                for name, want in CASES[letter][e].items():
                    if want is REQUIRED:
                        continue
                    if name == "y":
                        y = _fill(y, here, want)
                    elif name == "angle":
                        angle = _fill(angle, here, want)
                    elif name == "curvature":
                        curvature = _fill(curvature, here if radius is None else here & np.isnan(radius), want)
                    else:
                        rate = _fill(rate, here if smooth is None else here & ~smooth, want)
        for value in (y, angle, radius, curvature, rate):
            if value is not None:
                bad |= _out_of_range(value, lower=False)  # easement.limits: at most 1e9, as the single design
        # EndCondition.make: radius and curvature are alternatives; radius 0 is refused; inf is κ = 0.
        if radius is not None:
            has_r = ~np.isnan(radius)
            if curvature is not None:
                bad |= has_r & ~np.isnan(curvature)
            bad |= has_r & (radius == 0)
            with np.errstate(divide="ignore", over="ignore"):
                from_r = np.where(np.isinf(radius), 0.0, 1.0 / radius)
            curvature = from_r if curvature is None else np.where(has_r, from_r, curvature)
            bad |= _out_of_range(curvature, lower=False)  # the single design checks a radius's curvature too
        if smooth is not None:
            if rate is not None:
                bad |= smooth & ~np.isnan(rate) & (rate != 0)
                rate = np.where(smooth, 0.0, rate)
            elif smooth.any():
                rate = np.where(smooth, 0.0, np.nan)
        for name, value in zip(_QUANTITY_INDEX, (y, angle, curvature, rate)):
            mask = None
            if value is not None:
                mask = ~np.isnan(value)
                if not mask.any():
                    value = mask = None
                elif name != "angle":
                    bad |= np.isinf(value)  # NaN is "free"; ±inf is refused (angles: by the range check)
            values[e, name] = value
            given[e, name] = mask
        angle, curvature, rate = (values[e, n] for n in ("angle", "curvature", "curvature_rate"))
        has_angle = given[e, "angle"]
        every_angle = has_angle is not None and bool(has_angle.all())
        if angle is not None:
            bad |= has_angle & ~((angle > -90.0) & (angle < 90.0))
        if curvature is not None and not every_angle:
            lonely = given[e, "curvature"] & (curvature != 0)
            bad |= lonely if has_angle is None else lonely & ~has_angle
        if rate is not None:
            if has_angle is None or curvature is None:
                bad |= given[e, "curvature_rate"]
            elif not (every_angle and bool(given[e, "curvature"].all())):
                bad |= given[e, "curvature_rate"] & ~(has_angle & given[e, "curvature"])
        if case is not None:
            for ci, letter in enumerate(_CASE_LETTERS):
                here = case == ci
                if not here.any():
                    continue
                pattern = CASES[letter][e]
                for name in _QUANTITY_INDEX:
                    value = values[e, name]
                    mask = _given(value, size) if given[e, name] is None else given[e, name]
                    want = pattern.get(name)
                    if want is None:
                        bad |= here & mask
                    elif want is REQUIRED:
                        bad |= here & ~mask
                    elif not (label == "start" and name == "y") and value is not None:
                        bad |= here & mask & (value != want)
    return _Block(delta, values, given, case, bad)


def _out_of_range(value, lower: bool = True) -> np.ndarray:
    """Finite values that are neither 0 nor of a magnitude in LIMITS (``easement.limits.check_magnitude``)."""
    size = np.abs(np.asarray(value, dtype=float))
    with np.errstate(invalid="ignore"):
        small = (size < LIMITS.min_magnitude) if lower else np.zeros(size.shape, dtype=bool)
        return np.isfinite(size) & (size != 0) & (small | (size > LIMITS.max_magnitude))


def _verified(block: _Block, idx, pattern: _Pattern, ordinates: np.ndarray, ends: dict) -> np.ndarray:
    """Rows of a group whose design meets every condition (:func:`easement.construct.verify`'s rule, vectorized).

    ``ordinates`` is ``(count, R)``; ``ends`` caches the maps ordinates → end
    derivatives per knot vector.
    """
    delta = np.broadcast_to(np.asarray(_take(block.delta, idx), dtype=float), ordinates.shape[1:])
    with np.errstate(all="ignore"):
        largest = np.max(np.abs(ordinates), axis=0)
    ok = np.isfinite(largest) & (largest <= LIMITS.max_magnitude)
    size = np.maximum(delta, largest)
    key = (pattern.degree, pattern.knots.tobytes())
    if key not in ends:
        ends[key] = [construct._end_rows(pattern.knots, pattern.degree, range(4), at) for at in (0.0, 1.0)]
    powers = delta[None, :] ** -np.arange(4.0)[:, None]
    for e in (0, 1):
        with np.errstate(all="ignore"):
            derivatives = (ends[key][e] @ ordinates) * powers
        y, theta, kappa, rate = _end_values(block, e, idx, False)
        want = {name: np.broadcast_to(np.asarray(value, dtype=float), delta.shape)
                for name, value in zip(_QUANTITY_INDEX, (y, theta, kappa, rate)) if value is not None}
        for name, (error, tolerance, _) in construct.end_errors(derivatives, want, size).items():
            ok &= np.isnan(want[name]) | (error <= tolerance)
    return ok


def _pattern_keys(block: _Block, size: int) -> np.ndarray:
    """One integer per row: which quantities are given, which curvatures and rates are zero, the case."""
    key = np.zeros(size, dtype=np.int32)
    bit = 0
    for e in range(2):
        for name in _QUANTITY_INDEX:
            value = block.values[e, name]
            if value is not None:
                key |= block.given[e, name].astype(np.int32) << bit
                if name in ("curvature", "curvature_rate"):
                    key |= (value == 0).astype(np.int32) << (bit + 8)
            bit += 1
    if block.case is not None:
        key |= (block.case.astype(np.int32) + 2) << 16
    return key


class _Pattern(NamedTuple):
    """What the single design did for one row of a pattern: the recipe for all of its rows."""

    error: str | None
    degree: int
    knots: np.ndarray
    route: str  # "closed" or "general"
    counts: tuple[int, int]  # ordinates fixed by the start and by the end (closed forms)
    orders: tuple[tuple[int, ...], tuple[int, ...]]
    inverse: np.ndarray | None  # inverse of the general solver's matrix (one per pattern)


def _row_spec(columns: dict, row: int, size: int) -> dict:
    """Row ``row`` as the mapping of a spec file (what :func:`~easement.io.spec.parse_spec` reads)."""

    def cell(name):
        value = columns.get(name)
        if value is None:
            return None
        value = value if value.ndim == 0 else value[row]
        return value.item() if isinstance(value, np.generic | np.ndarray) else value

    spec = {"delta": cell("delta")}
    case = cell("case")
    if _case_code(case) != -1:
        spec["case"] = case
    for label in ENDS:
        end = {}
        for name in END_COLUMNS:
            value = cell(f"{label}_{name}")
            if value is None:
                continue
            if name == "smooth":
                if bool(value):
                    end["smooth"] = True
            elif not math.isnan(value):
                end[name] = float(value)
        spec[label] = end
    return spec


class _Options(NamedTuple):
    form: str
    degree: int | None
    interior_knots: tuple | None
    method: str


def _parse(spec: dict, options: _Options, source: str):
    spec = dict(spec, form=options.form)
    if options.degree is not None:
        spec["degree"] = options.degree
    if options.interior_knots is not None:
        spec["interior_knots"] = list(options.interior_knots)
    return parse_spec(spec, source=source)


def _row_conditions(columns: dict, row: int, size: int, options: _Options) -> Conditions:
    """Row ``row``'s :class:`~easement.conditions.Conditions`, validated as a spec file."""
    return _parse(_row_spec(columns, row, size), options, f"row {row}").conditions


def _design_spec(spec: dict, options: _Options, source: str) -> TransitionCurve:
    """The single design of a spec mapping: :func:`~easement.io.spec.parse_spec`, then :func:`~easement.construct.design`."""
    parsed = _parse(spec, options, source)
    try:
        return construct.design(parsed.conditions, options.form, options.degree, options.interior_knots, options.method)
    except EasementError as error:
        raise type(error)(f"{source}: {error}") from None


def _row_error(columns, row, size, options) -> EasementError:
    """The error the single design raises for row ``row`` (its message starts with ``row <i>:``)."""
    try:
        _design_spec(_row_spec(columns, row, size), options, f"row {row}")
    except EasementError as error:
        return error
    except (OverflowError, ZeroDivisionError) as error:  # the scalar path's float arithmetic
        return ConditionError(f"row {row}: the conditions overflow double precision ({error}); use smaller values")
    return ConditionError(f"row {row}: the ordinates are not finite numbers; the conditions overflow double precision")


#: Benign values with which a pattern is tried once (the outcome depends only on the pattern).
_PROBE = ({"y": 0.0, "angle": 10.0, "curvature": 1 / 500, "curvature_rate": 1e-6},
          {"y": 1.0, "angle": -5.0, "curvature": -1 / 400, "curvature_rate": -2e-6})


def _probe_spec(block: _Block, i: int) -> dict:
    """A spec with row ``i``'s pattern (given quantities, zero κ and dκ/dl, case) and benign values."""
    spec = {"delta": 100.0}
    letter = None
    if block.case is not None and _take(block.case, i) >= 0:
        letter = _CASE_LETTERS[int(_take(block.case, i))]
        spec["case"] = letter
    for e, label in enumerate(ENDS):
        pattern = CASES[letter][e] if letter else {}
        end = {}
        for name in _QUANTITY_INDEX:
            value = block.values[e, name]
            if value is None or math.isnan(_take(value, i)):
                continue
            want = pattern.get(name)
            if want is not None and want is not REQUIRED:
                end[name] = want
            elif name in ("curvature", "curvature_rate") and _take(value, i) == 0:
                end[name] = 0.0
            else:
                end[name] = _PROBE[e][name]
        spec[label] = end
    return spec


def _learn_pattern(spec: dict, options: _Options) -> _Pattern:
    """Run the single design on a probe of a pattern and record how it designed it."""
    try:
        curve = _design_spec(spec, options, "probe")
    except EasementError as error:
        return _Pattern(str(error), 0, np.empty(0), "", (0, 0), ((), ()), None)
    c = curve.conditions
    p, knots = curve.degree, curve.knots
    closed = None
    if options.method != "general":
        if options.form == "bezier":
            closed = construct.closed_form_bezier(c, p)
        else:
            closed = construct.closed_form_bspline(c, p, knots)
    orders = (tuple(sorted(c.start.derivatives())), tuple(sorted(c.end.derivatives())))
    counts = (len(orders[0]), len(orders[1]))
    if closed is not None:
        return _Pattern(None, p, knots, "closed", counts, orders, None)
    matrix = np.vstack([construct._end_rows(knots, p, o, at) for o, at in zip(orders, (0.0, 1.0))])
    inverse = np.linalg.solve(matrix, np.eye(matrix.shape[0]))
    return _Pattern(None, p, knots, "general", counts, orders, inverse)


def _end_values(block: _Block, e: int, idx, mirror: bool):
    """y, θ (rad), κ, dκ/dl at end ``e`` for rows ``idx``; mirrored (x → Δ − x) for the end point."""
    get = lambda name: None if block.values[e, name] is None else _take(block.values[e, name], idx)
    y, angle, kappa, rate = (get(n) for n in _QUANTITY_INDEX)
    if mirror:
        angle = None if angle is None else -angle
        rate = None if rate is None else -rate
    theta = None if angle is None else np.radians(angle)
    return y, theta, kappa, rate


def _third(tan, kappa, rate):
    """y‴ from κ and dκ/dl (EndCondition.derivatives: Eq. 16 solved for y‴); 0 where κ = dκ/dl = 0."""
    if not (np.any(kappa) or np.any(rate)):
        return 0.0
    w = 1.0 + tan * tan
    q = np.where(kappa == 0, 0.0, kappa * (1.0 + tan * tan) ** 1.5)
    return (rate * w**3 + 3.0 * tan * q * q) / w


def _bezier_start(y, theta, kappa, rate, count, n, delta) -> list:
    """Eqs. 5–10 for a block of rows (construct._bezier_start, vectorized)."""
    if count == 0:
        return []
    out = [y]  # Eq. 5
    if count > 1:
        tan = np.tan(theta)
        out.append(y + delta / n * tan)  # Eq. 6
    if count > 2:
        second = y + 2 * delta / n * tan
        if np.any(kappa):
            c = np.cos(theta)
            h = kappa * delta**2 / (n * (n - 1) * c**2)  # Eq. 7
            second = second + h / c
        out.append(second)
    if count > 3:
        third = _third(tan, kappa, rate)
        value = 3 * out[2] - 3 * out[1] + out[0]
        if np.any(third):
            value = value + third * delta**3 / (n * (n - 1) * (n - 2))
        out.append(value)  # Eqs. 8-10
    return out


def _bspline_start(y, theta, kappa, count, p, u, delta) -> list:
    """Eqs. 12–15 for a block of rows (construct._bspline_start, vectorized)."""
    if count == 0:
        return []
    g = bspline.greville(u, p)
    out = [y]
    if count > 1:
        tan = np.tan(theta)
        out.append(y + delta * g[1] * tan)  # Eq. 13
    if count > 2:
        c = np.cos(theta)
        tn, tn1 = u[p + 1], u[p + 2]
        h = tn * tn1 * kappa * delta**2 / (p * (p - 1) * c**2)  # Eq. 14
        out.append(y + delta * g[2] * tan + h / c)
    if count > 3:
        out.append(y + delta * g[3] * tan)  # Eq. 15, r = 3
    return out


def _general_rhs(block: _Block, idx, orders, delta, size: int) -> np.ndarray:
    """Right-hand sides ``d^j y/dx^j · Δ^j`` of the general solver, shape ``(m, rows)``."""
    rhs = np.empty((sum(map(len, orders)), size))
    i = 0
    for e, end_orders in enumerate(orders):
        y, theta, kappa, rate = _end_values(block, e, idx, False)
        tan = None if theta is None else np.tan(theta)
        for j in end_orders:
            if j == 0:
                rhs[i] = y
            elif j == 1:
                rhs[i] = tan * delta
            elif j == 2:
                rhs[i] = 0.0 if tan is None else np.where(kappa == 0, 0.0, kappa * (1.0 + tan * tan) ** 1.5) * delta**2
            else:
                rhs[i] = _third(tan, kappa, rate) * delta**3
            i += 1
    return rhs


def _design_group(block: _Block, idx, pattern: _Pattern, form: str) -> list[np.ndarray]:
    """The ordinates of rows ``idx`` (slice or indices) of one pattern: one array per ordinate index."""
    delta = _take(block.delta, idx)
    p, (c0, c1) = pattern.degree, pattern.counts
    with np.errstate(all="ignore"):
        if pattern.route == "general":
            rows = idx.stop - idx.start if isinstance(idx, slice) else idx.size
            return list(pattern.inverse @ _general_rhs(block, idx, pattern.orders, delta, rows))
        start = _end_values(block, 0, idx, False)
        end = _end_values(block, 1, idx, True)
        if form == "bezier":
            first = _bezier_start(*start, c0, p, delta)
            last = _bezier_start(*end, c1, p, delta)
        else:
            u = pattern.knots
            first = _bspline_start(*start[:3], c0, p, u, delta)
            last = _bspline_start(*end[:3], c1, p, 1.0 - u[::-1], delta)
    return first + last[::-1]


@dataclass(frozen=True, eq=False)
class BatchDesign:
    """The result of :func:`design`: one designed transition (or one error) per row.

    Attributes
    ----------
    form : {'bezier', 'bspline'}
    delta : array, shape ``(C,)``
        Δ of each row in metres, as given.
    ok : bool array, shape ``(C,)``
        Rows that were designed; the others have an entry in :attr:`errors`.
    degree : int array, shape ``(C,)``
        Degree of each design (0 where a row failed).
    count : int array, shape ``(C,)``
        Number of ordinates of each design (0 where a row failed).
    ordinates : array, shape ``(C, M)``
        Bézier or de Boor ordinates in metres, ``M`` the largest count; rows
        with fewer are padded with NaN, failed rows are all NaN.
    closed : bool array, shape ``(C,)``
        True where the paper's closed forms were used, False for the general solver.
    """

    form: str
    delta: np.ndarray
    ok: np.ndarray
    degree: np.ndarray
    count: np.ndarray
    ordinates: np.ndarray
    closed: np.ndarray
    _knot_id: np.ndarray
    _knot_table: tuple
    _columns: dict
    _options: _Options

    def __len__(self) -> int:
        return int(self.delta.size)

    @property
    def failed(self) -> np.ndarray:
        """Indices of the rows that could not be designed."""
        return np.flatnonzero(~self.ok)

    @cached_property
    def errors(self) -> dict[int, str]:
        """``{row: message}`` for every failed row: the single design's message for that row.

        Messages are made on first access, by running the single design on each
        failed row (tens of microseconds per row).
        """
        size = len(self)
        return {int(i): str(_row_error(self._columns, int(i), size, self._options)) for i in self.failed}

    @property
    def knots(self) -> np.ndarray:
        """Full clamped knot vectors on [0, 1], shape ``(C, K)``, NaN-padded (all NaN where failed)."""
        width = max((k.size for k in self._knot_table), default=0)
        padded = np.full((len(self._knot_table) + 1, width), np.nan)
        for i, k in enumerate(self._knot_table):
            padded[i, : k.size] = k
        return padded[self._knot_id]  # id -1 picks the all-NaN last row

    def curve(self, row: int) -> TransitionCurve:
        """Row ``row`` as a :class:`~easement.curves.TransitionCurve` (raises that row's error if it failed).

        Its ``conditions`` are the row's :class:`~easement.conditions.Conditions`.
        """
        row = int(row)
        if not 0 <= row < len(self):
            raise EasementError(f"row = {row} is outside the batch of {len(self)} rows")
        if not self.ok[row]:
            raise _row_error(self._columns, row, len(self), self._options)
        conditions = _row_conditions(self._columns, row, len(self), self._options)
        m = int(self.count[row])
        return TransitionCurve(self.form, int(self.degree[row]), float(self.delta[row]),
                               self._knot_table[self._knot_id[row]], self.ordinates[row, :m], conditions)

    def curves(self) -> list[TransitionCurve | None]:
        """Every row as a :class:`~easement.curves.TransitionCurve`, ``None`` where it failed (a Python loop)."""
        return [self.curve(i) if self.ok[i] else None for i in range(len(self))]

    def batches(self) -> list[tuple[np.ndarray, "CurveBatch"]]:
        """The designed rows grouped by degree and knot vector: ``[(rows, CurveBatch), ...]``."""
        out = []
        for k, knots in enumerate(self._knot_table):
            rows = np.flatnonzero(self._knot_id == k)
            if rows.size == 0:
                continue
            p = int(self.degree[rows[0]])
            m = int(self.count[rows[0]])
            out.append((rows, CurveBatch._trusted(self.form, p, knots, self.delta[rows], self.ordinates[rows, :m])))
        return out



def design(
    conditions,
    form: str = "bezier",
    degree: int | None = None,
    interior_knots=None,
    method: str = "auto",
    *,
    errors: str = "report",
) -> BatchDesign:
    r"""Design one transition per row of ``conditions``, vectorized over rows.

    Parameters
    ----------
    conditions : mapping of column name → array, structured array, or sequence of Conditions
        One row per design; every column has ``C`` values or one value for all
        rows.  The columns are the keys of a spec file (:mod:`easement.io.spec`):
        ``delta`` (m, required); optional ``case`` (the paper's case letter, or
        None); and for ``start`` and ``end`` the columns ``{end}_y`` (m),
        ``{end}_angle`` (degrees), ``{end}_radius`` (signed m, ``inf`` for zero
        curvature) or ``{end}_curvature`` (1/m), ``{end}_curvature_rate``
        (1/m²) and ``{end}_smooth`` (bool: True imposes dκ/dl = 0).  **NaN
        means free** (not imposed); ``±inf`` is refused (except as a radius).
    form, degree, interior_knots, method
        As in :func:`easement.construct.design`, for every row.
    errors : {'report', 'raise'}
        ``report``: rows that cannot be designed are marked in ``ok`` and
        explained in :attr:`BatchDesign.errors`; ``raise``: the first such row
        raises its error.

    Returns
    -------
    BatchDesign

    Notes
    -----
    Row ``i`` is exactly the single design of the spec
    ``{"delta": …, "start": {…}, "end": {…}}`` made of its non-NaN cells, through
    :func:`~easement.io.spec.parse_spec` and :func:`easement.construct.design`:
    the same validation, the same closed forms where they apply (Eqs. 5–10
    Bézier, 12–15 B-spline, mirrored at the end), the same general solver
    elsewhere.  The value rules (finite numbers, angles in (−90°, 90°), a
    radius not 0, Δ > 0, a case's fixed values) are checked over whole columns;
    the rules that depend only on *which* quantities are given (a non-zero
    curvature or a rate needs the angle, the degree must fit the conditions,
    the system must not be singular) are settled by running the single design
    on one row of each pattern.  The general solver factors one matrix per
    pattern and solves all its rows at once.
    """
    form = construct._check_form(form)
    if method not in ("auto", "closed", "general"):
        raise EasementError(f"method = {method!r} is not known; valid: 'auto', 'closed', 'general'")
    if errors not in ("report", "raise"):
        raise EasementError(f"errors = {errors!r} is not known; valid: 'report', 'raise'")
    if degree is not None:
        if isinstance(degree, bool) or not isinstance(degree, (int, np.integer)) or degree < 1:
            raise DegreeError(f"degree = {degree!r} must be a whole number >= 1")
        degree = int(degree)
    if interior_knots is not None:
        interior_knots = tuple(float(k) for k in construct._check_interior(interior_knots))
    options = _Options(form, degree, interior_knots, method)
    columns, size = _read_columns(conditions)

    width = _max_count(columns)
    ordinates = np.empty((size, width))
    degrees = np.zeros(size, dtype=np.int64)
    counts = np.zeros(size, dtype=np.int64)
    closed = np.zeros(size, dtype=bool)
    knot_id = np.full(size, -1, dtype=np.int64)
    patterns: dict[int, _Pattern | None] = {}
    knot_table: list[np.ndarray] = []
    knot_index: dict[tuple, int] = {}
    ends: dict = {}

    for start in range(0, size, DESIGN_BLOCK):
        rows = slice(start, min(start + DESIGN_BLOCK, size))
        n = rows.stop - rows.start
        block = _normalize(columns, rows, n)
        keys = _pattern_keys(block, n)
        good = ~block.bad
        if keys[0] == keys[-1] and bool(good.all()) and bool((keys == keys[0]).all()):
            groups = [(int(keys[0]), slice(0, n))]
        else:
            groups = [(int(k), np.flatnonzero(good & (keys == k))) for k in np.unique(keys[good])]
        for key, idx in groups:
            if key not in patterns:
                first = idx.start if isinstance(idx, slice) else int(idx[0])
                patterns[key] = _learn_pattern(_probe_spec(block, first), options)
            pattern = patterns[key]
            if pattern.error is not None:
                continue
            values = _design_group(block, idx, pattern, form)
            if isinstance(idx, slice):
                target = slice(rows.start + idx.start, rows.start + idx.stop)
            else:
                target = rows.start + idx
            rows_n = idx.stop - idx.start if isinstance(idx, slice) else idx.size
            block_values = np.empty((len(values), rows_n))
            for j, v in enumerate(values):  # assembled row-wise in cache, then one transposing copy
                block_values[j] = v
            keep = _verified(block, idx, pattern, block_values, ends)  # also refuses overflow: as the single design
            if not keep.all():
                block_values = block_values[:, keep]
                target = np.arange(size)[target][keep]
            kid = knot_index.setdefault((pattern.degree, pattern.knots.tobytes()), len(knot_table))
            if kid == len(knot_table):
                knot_table.append(_freeze(pattern.knots.copy()))
            ordinates[target, : len(values)] = block_values.T
            degrees[target] = pattern.degree
            counts[target] = len(values)
            closed[target] = pattern.route == "closed"
            knot_id[target] = kid
    ok = counts > 0
    used = int(counts.max()) if size else 0
    if used < width:
        ordinates = np.ascontiguousarray(ordinates[:, :used])
    if not bool((counts == used).all()):  # pad short and failed rows with NaN
        ordinates[np.arange(used)[None, :] >= counts[:, None]] = np.nan
    delta = columns["delta"] if columns["delta"].ndim == 1 else _freeze(np.full(size, float(columns["delta"])))
    result = BatchDesign(form, delta, _freeze(ok),
                         _freeze(degrees), _freeze(counts), _freeze(ordinates), _freeze(closed),
                         _freeze(knot_id), tuple(knot_table), columns, options)
    if errors == "raise" and not ok.all():
        raise _row_error(columns, int(result.failed[0]), size, options)
    return result


def _max_count(columns: dict) -> int:
    """An upper bound on the ordinates per row: the quantities some row may impose, per end."""
    width = 0
    cases = columns.get("case")
    letters = set()
    if cases is not None:
        letters = {str(c).strip().lower() for c in np.ravel(cases) if isinstance(c, str)} & set(CASES)
    for e, label in enumerate(ENDS):
        have = {
            "y": f"{label}_y" in columns,
            "angle": f"{label}_angle" in columns,
            "curvature": f"{label}_curvature" in columns or f"{label}_radius" in columns,
            "curvature_rate": f"{label}_curvature_rate" in columns or f"{label}_smooth" in columns,
        }
        for letter in letters:
            for name in CASES[letter][e]:
                have[name] = True
        width += sum(have.values())
    return max(width, 1)
