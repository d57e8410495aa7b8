r"""Batch design and analysis: many transitions, or many points, per call.

Designers sweep thousands of candidate transitions (a genetic algorithm over the
transition parameters, say) and set out long routes at fine station intervals.
This module does the same work as :func:`easement.construct.design` and the
methods of :class:`~easement.curves.TransitionCurve`, vectorized:

* :func:`design` — one row of endpoint conditions per design, as columns of a
  table (the keys of a spec file, ``start_angle`` for ``[start] angle``).  The
  rules of :mod:`easement.conditions` (:class:`~easement.conditions.ConditionsTable`)
  and the construction of :mod:`easement.construct` (:func:`~easement.construct.design_rows`:
  the paper's closed forms, Eqs. 5–10 Bézier and 12–15 B-spline, and the
  general solver, one matrix per pattern of conditions) run over whole
  columns, in blocks of rows grouped by pattern; :func:`easement.construct.design`
  is the same code for one row.  A row that the single design refuses is
  reported, with the single design's own message, without failing the others
  (``errors="report"``, the default) — or raises (``errors="raise"``).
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

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import NamedTuple

import numpy as np

from . import construct
from .conditions import (
    CASES, COLUMNS, END_COLUMNS, ENDS, Conditions, ConditionsTable, Refusals,  # noqa: F401 (END_COLUMNS: public)
    conditions_of_row, read_columns,
)
from .curves import TransitionCurve
from .errors import ConditionError, EasementError
from . import engine
from .engine import (  # noqa: F401  (re-exported: easement.batch is the public home of both halves)
    DEFAULT_CHUNK, ENGINES, QUANTITIES, Analysis, CurveBatch, analyze, evaluate, lengths,
    max_abs_curvature, max_abs_z, min_abs_radius, point_at_station, station, x_at_station,
)
from .values import frozen

__all__ = ["COLUMNS", "BatchDesign", "table", "design"] + list(engine.__all__)

#: Rows of conditions designed per block in :func:`design` (the work arrays of a block stay in cache).
DESIGN_BLOCK = 32768


# =====================================================================
# Batch design
# =====================================================================
def table(conditions: Sequence[Conditions]) -> dict[str, np.ndarray]:
    """The columns :func:`design` reads, from a sequence of :class:`Conditions`.

    Free quantities are NaN; ``case`` is included when any row has one
    (:meth:`ConditionsTable.columns <easement.conditions.ConditionsTable.columns>`).

    >>> from easement.reference import example_conditions
    >>> columns = table([example_conditions("b"), example_conditions("c")])
    >>> columns["delta"].tolist(), columns["end_curvature"].tolist()
    ([500.0, 559.0], [nan, 0.0020100502512562816])
    """
    return ConditionsTable.from_conditions(conditions).columns()


class _Options(NamedTuple):
    form: str
    degree: int | None
    interior_knots: tuple | None
    method: str


def _pattern_keys(table: ConditionsTable) -> np.ndarray:
    """One integer per row: which quantities each end imposes, and which imposed curvatures and rates are zero
    (what :func:`easement.construct.plan` depends on)."""
    key = np.zeros(len(table), dtype=np.int32)
    bit = 0
    for end in table.ends:
        for j, value in enumerate(end):
            if value.ndim == 0:
                if value == value:
                    key |= 1 << bit
                    if j >= 2 and value == 0:
                        key |= 1 << (bit + 8)
            else:
                key |= (value == value).astype(np.int32) << bit
                if j >= 2:
                    key |= (value == 0).astype(np.int32) << (bit + 8)
            bit += 1
    return key


def _column_path(path: str | None, row: int) -> str:
    """A field of the single design as the column it came from, with the row: ``start.angle`` → ``start_angle[3]``."""
    if not path:
        return f"[{row}]"
    head, _, rest = path.partition(".")
    name = f"{head}_{rest}" if head in ENDS and rest else path
    return f"{name}[{row}]"


def _row_error(columns: dict, row: int, options: _Options) -> EasementError:
    """The error the single design raises for row ``row`` (its message starts with ``row <i>:``)."""
    try:
        construct.design(conditions_of_row(columns, row), *options)
    except EasementError as error:
        return type(error)(f"row {row}: {error}", field=_column_path(error.field, row), value=error.value)
    return ConditionError(f"row {row}: refused by the batch design, but not by the single design of the row; "
                          "this is a bug in easement.batch, please report it", field=_column_path(None, row))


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
    _knot_id: np.ndarray = field(repr=False)
    _knot_table: tuple = field(repr=False)
    _columns: dict = field(repr=False)  # the validated input columns: the rows' conditions and messages
    _options: _Options = field(repr=False)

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
        return {int(i): str(_row_error(self._columns, int(i), self._options)) for i in self.failed}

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
            raise EasementError(f"row = {row} is outside the batch of {len(self)} rows", field="row", value=row)
        if not self.ok[row]:
            raise _row_error(self._columns, row, self._options)
        conditions = conditions_of_row(self._columns, row)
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
            out.append((rows, CurveBatch.from_checked(self.form, p, knots, self.delta[rows],
                                                       self.ordinates[rows, :m])))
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
        rows (:func:`easement.conditions.read_columns`).  The columns are the
        keys of a spec file: ``delta`` (m, required); optional ``case`` (the
        paper's case letter, or None); and for ``start`` and ``end`` the
        columns ``{end}_y`` (m), ``{end}_angle`` (degrees), ``{end}_radius``
        (signed m, ``inf`` for zero curvature) or ``{end}_curvature`` (1/m),
        ``{end}_curvature_rate`` (1/m²) and ``{end}_smooth`` (bool: True
        imposes dκ/dl = 0).  **NaN means free** (not imposed); ``±inf`` is
        refused (except as a radius).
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
    Row ``i`` is the single design :func:`easement.construct.design` of
    :func:`easement.conditions.conditions_of_row` — the same code, not a copy:
    :meth:`ConditionsTable.from_columns <easement.conditions.ConditionsTable.from_columns>`
    applies the rules of :meth:`EndCondition.make <easement.conditions.EndCondition.make>`,
    :func:`~easement.conditions.preset` and :class:`~easement.conditions.Conditions`
    to whole columns; the rows are grouped by pattern (which quantities each
    end imposes, which curvatures and rates are zero); for each pattern
    :func:`easement.construct.plan` settles the degree, the knots and the route
    (closed forms, or the general solver with its matrix factored once), and
    :func:`easement.construct.design_rows` designs and verifies all its rows at
    once.  A refused row's message is that of the single design run on the row.
    Errors raised for a row carry ``field`` as the column and row
    (``"start_angle[3]"``).
    """
    form = construct._check_form(form)
    construct._check_method(method)
    if errors not in ("report", "raise"):
        raise EasementError(f"errors = {errors!r} is not known; valid: 'report', 'raise'", field="errors",
                            value=errors)
    degree = construct._check_degree(degree)
    if interior_knots is not None:
        interior_knots = tuple(float(k) for k in construct._check_interior(interior_knots))
    options = _Options(form, degree, interior_knots, method)
    columns, size = read_columns(conditions)

    width = _max_count(columns)
    ordinates = np.empty((size, width))
    degrees = np.zeros(size, dtype=np.int64)
    counts = np.zeros(size, dtype=np.int64)
    closed = np.zeros(size, dtype=bool)
    knot_id = np.full(size, -1, dtype=np.int64)
    plans: dict[int, construct.Plan | None] = {}
    knot_table: list[np.ndarray] = []
    knot_index: dict[tuple, int] = {}

    for start in range(0, size, DESIGN_BLOCK):
        rows = slice(start, min(start + DESIGN_BLOCK, size))
        block, good = ConditionsTable.from_columns(columns, rows)
        keys = _pattern_keys(block)
        if bool(good.all()) and keys[0] == keys[-1] and bool((keys == keys[0]).all()):
            groups = [(int(keys[0]), None)]
        else:
            groups = [(int(k), np.flatnonzero(good & (keys == k))) for k in np.unique(keys[good])]
        for key, idx in groups:
            if key not in plans:
                try:
                    plans[key] = construct.plan(block.conditions(0 if idx is None else int(idx[0])), *options)
                except EasementError:
                    plans[key] = None  # every row of the pattern fails: its message is its own design's
            recipe = plans[key]
            if recipe is None:
                continue
            part = block if idx is None else block.take(idx)
            refused = Refusals(len(part))
            values = construct.design_rows(recipe, part.delta, part.ends, refused)
            target = np.arange(rows.start, rows.stop) if idx is None else rows.start + idx
            if refused.bad.any():
                values, target = values[:, ~refused.bad], target[~refused.bad]
            elif idx is None:
                target = rows
            kid = knot_index.setdefault((recipe.degree, recipe.knots.tobytes()), len(knot_table))
            if kid == len(knot_table):
                knot_table.append(frozen(recipe.knots.copy()))
            ordinates[target, : recipe.count] = values.T
            degrees[target] = recipe.degree
            counts[target] = recipe.count
            closed[target] = recipe.route == "closed"
            knot_id[target] = kid
    ok = counts > 0
    used = int(counts.max()) if size else 0
    if used < width:
        ordinates = np.ascontiguousarray(ordinates[:, :used])
    if not bool((counts == used).all()):  # pad short and failed rows with NaN
        ordinates[np.arange(used)[None, :] >= counts[:, None]] = np.nan
    delta = columns["delta"] if columns["delta"].ndim == 1 else frozen(np.full(size, float(columns["delta"])))
    result = BatchDesign(form, delta, frozen(ok),
                         frozen(degrees), frozen(counts), frozen(ordinates), frozen(closed),
                         frozen(knot_id), tuple(knot_table), columns, options)
    if errors == "raise" and not ok.all():
        raise _row_error(columns, int(result.failed[0]), options)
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
