r"""Design checks of a horizontal alignment for a design speed.

For a design speed v (km/h at the user-facing edge, m/s here) and the limits of
:class:`DesignCriteria`, :func:`check_alignment` goes along the whole
alignment, element by element and joint by joint, and reports

* the **lateral acceleration** :math:`a = v^2\kappa` (m/s²): its largest value
  on every element (reported; it has no limit of its own: the minimum radius
  bounds it by :math:`g\,(e_{max} + f_{max})`);
* the **lateral change of acceleration** :math:`z = v^3\,d\kappa/dl` (m/s³,
  Eq. 16) against the comfort limit (default 0.6 m/s³);
* the **minimum radius** against

  .. math:: R_{min} = \frac{v^2}{g\,(e_{max} + f_{max})}

  with the superelevation :math:`e_{max}` and side friction :math:`f_{max}`
  (fractions) the user gives and g (default 9.81 m/s²);
* every **transition's length** against Shortt's formula

  .. math:: L \ge \frac{v^3}{R\, z_{limit}} ;

* the **continuity at every joint** (:attr:`HorizontalAlignment.joints`).

What each check computes, and what counts as a violation
--------------------------------------------------------
A figure is a violation when it is past its limit by more than the relative
tolerance ``rtol`` (default 1e-9; rounding of a design made exactly to the
limit is not a violation).

``minimum_radius``
    Per PI: the smallest |R| over its curve (an arc's radius, a transition's
    :meth:`~easement.curves.TransitionCurve.max_abs_curvature`).  Violation if
    it is below :math:`R_{min}`; the station range is where
    :math:`|\kappa| > 1/R_{min}` (located to double precision on transitions).  In an alignment by elements
    (:meth:`HorizontalAlignment.from_elements`) each run of arcs and
    transitions between lines is one curve, named ``element[i] to element[j]``.
``transition_length``
    Shortt's formula is the *mean* z of a stretch along which the curvature
    goes from 0 to 1/R: :math:`v^3 (1/R) / L`.  It is applied to every such
    stretch: the whole transition of a transition–arc–transition curve (L its
    arc length, R the arc's radius), and the two stretches of a general
    transition (case e) from TS to its point of largest |κ| and from there to
    ST (R the smallest radius).  A transition of a family
    (:class:`~easement.alignment.elements.FamilyTransition`) is one stretch
    with :math:`R = 1/|\kappa_1 - \kappa_0|` (the arc's radius next to a
    straight).  Violation if L is shorter than
    :math:`v^3/(R z_{limit})`.  Since a mean never exceeds the maximum, a
    stretch too short by Shortt always exceeds the comfort limit somewhere too:
    a short transition is reported by both checks.
``comfort``
    Per element: the largest |z| (transitions:
    :meth:`~easement.curves.TransitionCurve.max_abs_z`, exact; a family's
    :math:`v^3 \max|d\kappa/ds|` from its analytic law,
    :meth:`~easement.alignment.elements.FamilyTransition.max_abs_curvature_rate`;
    lines and arcs have z = 0).  Violation if it exceeds the comfort limit; the station range
    is where |z| exceeds it.
``continuity``
    Per joint, the continuity **achieved** is measured from the joint's jumps:
    G3 if nothing jumps, G2 if only dκ/ds jumps (z jumps by
    :math:`v^3\,\Delta(d\kappa/ds)`), G1 if the curvature jumps (the lateral
    acceleration jumps by :math:`v^2\,\Delta\kappa`), G0 if the direction
    jumps, ``none`` if there is a gap.  A jump counts if it is larger than its
    tolerance (``gap_tolerance`` m, ``angle_tolerance`` rad,
    ``acceleration_tolerance`` m/s², ``z_tolerance`` m/s³).  A joint is a
    violation if it achieves **less than G2** — a jump of the lateral
    acceleration, which is what a circular arc without transitions has at its
    PC and PT (z is then infinite there, a jolt) — or **less than the
    continuity its elements promise** (``Joint.continuity``: G3 next to a case
    d or e transition).  A G2 joint next to a case a transition, where z jumps
    but stays finite, is not a violation: that is what case a promises.  The
    figure is the jump (m/s² or m/s³; m or degrees for a gap or a kink) and the
    limit 0.

Each :class:`Violation` names the check, the station range, the figure, the
limit, the PI and the element or joint, and carries a one-line message with
stations written ``km+mmm.mmm``.

>>> from easement.alignment import HorizontalAlignment, PI, ArcSpec
>>> road = HorizontalAlignment.from_pis((0.0, 0.0), [PI(800.0, 0.0, ArcSpec(500.0))], (1400.0, 500.0))
>>> report = check_alignment(road, DesignCriteria.from_kmh(100.0, e_max=0.07, f_max=0.12))
>>> round(report.criteria.min_radius, 3), [v.check for v in report.violations]
(413.973, ['continuity', 'continuity'])
>>> print(report.violations[0].message)
continuity at 0+618.975 (PC, pi[0]): the curvature jumps by 0.002 1/m (line to arc), so the lateral acceleration jumps by 1.54321 m/s^2 at 100 km/h; the joint is G1, and G2 (no jump) is needed: add transitions
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .. import analysis, piecewise
from ..curves import stack_pieces
from ..kernels import roots as roots_kernel
from ..errors import EasementError
from ..units import DEFAULT_COMFORT_LIMIT, G, kmh_to_ms, ms_to_kmh
from ..validate import fraction, nonnegative, positive
from .elements import CircularArc, FamilyTransition, Transition
from .horizontal import GeneralTransitionSpec, HorizontalAlignment
from .cant_checks import CANT_CHECKS, CantCriteria, check_cant
from .route import Route
from .stationing import format_station
from .transition import analyse_curves

__all__ = [
    "DesignCriteria",
    "DesignCheckReport",
    "ElementCheck",
    "Stretch",
    "JointCheck",
    "Violation",
    "check_alignment",
    "CHECKS",
    "ALL_CHECKS",
    "DEFAULT_COMFORT_LIMIT",
    "DEFAULT_GRAVITY",
]

#: The checks that can be violated, in report order.
CHECKS = ("minimum_radius", "transition_length", "comfort", "continuity")
#: Every check a report may hold, in report order: :data:`CHECKS`, then a railway's (:mod:`.cant_checks`).
ALL_CHECKS = CHECKS + CANT_CHECKS
# DEFAULT_COMFORT_LIMIT (limit on |z| by default, 0.6 m/s³) is easement.units.DEFAULT_COMFORT_LIMIT.
#: Acceleration due to gravity by default, m/s²: :data:`easement.units.G` (9.81).
DEFAULT_GRAVITY = G

_ORDER_NAMES = {-1: "none", 0: "G0", 1: "G1", 2: "G2", 3: "G3"}


@dataclass(frozen=True, kw_only=True)
class DesignCriteria:
    r"""The design speed and the limits the checks use.

    Parameters
    ----------
    speed : float
        Design speed v, m/s (> 0); :meth:`from_kmh` takes km/h.
    e_max : float
        Largest superelevation (cant / gauge on a railway), a fraction in
        (−1, 1): 0.07 for 7 %.
    f_max : float
        Largest side friction factor (cant deficiency / gauge on a railway), a
        fraction in (0, 1).  :math:`e_{max} + f_{max}` must be > 0.
    comfort_limit : float
        Limit on |z|, m/s³ (> 0), default 0.6.
    g : float
        Acceleration due to gravity, m/s² (> 0), default 9.81.

    >>> c = DesignCriteria.from_kmh(100.0, e_max=0.07, f_max=0.12)
    >>> round(c.speed, 6), round(c.min_radius, 6), round(c.shortt_length(600.0), 6)
    (27.777778, 413.973356, 59.537418)
    """

    speed: float
    e_max: float
    f_max: float
    comfort_limit: float = DEFAULT_COMFORT_LIMIT
    g: float = DEFAULT_GRAVITY

    def __post_init__(self):
        object.__setattr__(self, "speed", positive("speed", self.speed, "m/s"))
        object.__setattr__(self, "e_max", fraction("e_max", self.e_max, -1.0, 1.0, "0.07 for 7 %"))
        object.__setattr__(self, "f_max", fraction("f_max", self.f_max, 0.0, 1.0, "0.12"))
        if self.e_max + self.f_max <= 0:
            raise EasementError(
                f"e_max + f_max = {self.e_max:g} + {self.f_max:g} must be > 0 for a minimum radius "
                "v^2 / (g (e_max + f_max))", field="f_max", value=self.f_max
            )
        object.__setattr__(self, "comfort_limit", positive("comfort_limit", self.comfort_limit, "m/s^3"))
        object.__setattr__(self, "g", positive("g", self.g, "m/s^2"))

    @classmethod
    def from_kmh(cls, speed_kmh: float, **limits) -> DesignCriteria:
        """Criteria for a design speed in km/h; ``limits`` are the other parameters (``e_max``, ``f_max``, …)."""
        return cls(speed=kmh_to_ms(positive("speed_kmh", speed_kmh, "km/h")), **limits)

    @property
    def speed_kmh(self) -> float:
        """Design speed in km/h."""
        return ms_to_kmh(self.speed)

    @property
    def min_radius(self) -> float:
        r""":math:`R_{min} = v^2 / (g\,(e_{max} + f_{max}))`, m."""
        return self.speed**2 / (self.g * (self.e_max + self.f_max))

    def shortt_length(self, radius: float) -> float:
        r"""Shortt's shortest transition to a radius |R| (m, > 0): :math:`v^3 / (R\, z_{limit})`, m."""
        return self.speed**3 / (positive("radius", radius, "m") * self.comfort_limit)


# ----------------------------------------------------------------- records
class Stretch(NamedTuple):
    """A stretch of a transition from zero curvature to its extreme (or back), checked by Shortt's formula.

    ``start_station``, ``end_station``, ``length`` (arc length) and ``radius``
    (|R| at its sharp end) in m; ``required_length`` = v³/(R z_limit), m;
    ``label``: ``'TS-SC'``, ``'CS-ST'``, ``'TS-E'``, ``'E-ST'``.
    """

    label: str
    start_station: float
    end_station: float
    length: float
    radius: float
    required_length: float


class ElementCheck(NamedTuple):
    """What the checks found on one element of the alignment.

    Attributes
    ----------
    index, kind, pi : int, str, int or None
        As in :class:`~easement.alignment.horizontal.AlignmentElement`.
    name : str
        ``'line'``, ``'arc'``, ``'entry transition'``, ``'exit transition'``
        or ``'general transition'``.
    start_station, end_station, length : float
        m.
    min_radius : float
        Smallest |R| on the element, m (``inf`` on a line).
    min_radius_station : float
        Where it is reached, m (an arc: its start; a line: its start).
    max_lateral_acceleration : float
        :math:`v^2 / R_{min,element}`, m/s².
    max_z : float
        The z of largest |z|, signed, m/s³ (0 on lines and arcs).
    max_z_station : float
        Where it is reached, m (lines, arcs: their start).
    stretches : tuple of Stretch
        The Shortt stretches of a transition (empty for lines and arcs).
    """

    index: int
    kind: str
    pi: int | None
    name: str
    start_station: float
    end_station: float
    length: float
    min_radius: float
    min_radius_station: float
    max_lateral_acceleration: float
    max_z: float
    max_z_station: float
    stretches: tuple


class JointCheck(NamedTuple):
    """The continuity at one joint: promised by the elements and achieved (measured).

    ``promised`` and ``achieved`` are ``'G1'`` … ``'G3'`` (``achieved`` may be
    ``'G0'`` or ``'none'``); ``gap`` in m, ``kink`` the direction jump in
    degrees, ``lateral_acceleration_jump`` = v²Δκ in m/s², ``z_jump`` =
    v³Δ(dκ/ds) in m/s³ (next minus previous).
    """

    index: int
    station: float
    label: str
    pi: int | None
    promised: str
    achieved: str
    gap: float
    kink: float
    lateral_acceleration_jump: float
    z_jump: float


class Violation(NamedTuple):
    """One violated check.

    Attributes
    ----------
    check : str
        One of :data:`CHECKS`.
    start_station, end_station : float
        The station range, m (equal for a joint).
    value, limit : float
        The figure and its limit, in ``unit``.
    unit : str
        ``'m'``, ``'m/s^2'``, ``'m/s^3'`` or ``'degrees'``.
    pi : int or None
        The PI (index into ``pis``).
    element, joint : int or None
        The element or the joint (index).
    message : str
        One line, stations as ``km+mmm.mmm``.
    """

    check: str
    start_station: float
    end_station: float
    value: float
    limit: float
    unit: str
    pi: int | None
    element: int | None
    joint: int | None
    message: str


@dataclass(frozen=True)
class DesignCheckReport:
    """The result of :func:`check_alignment`: per element, per joint, and the violations in station order."""

    criteria: DesignCriteria
    start_station: float
    end_station: float
    elements: tuple
    joints: tuple
    violations: tuple

    @property
    def passed(self) -> bool:
        """True when nothing is violated."""
        return not self.violations

    @property
    def min_radius(self) -> float:
        """Smallest |R| of the whole alignment, m (``inf`` if it is straight)."""
        return min(e.min_radius for e in self.elements)

    @property
    def max_lateral_acceleration(self) -> float:
        """Largest v²|κ| of the whole alignment, m/s²."""
        return max(e.max_lateral_acceleration for e in self.elements)

    @property
    def max_abs_z(self) -> float:
        """Largest |z| of the whole alignment (away from curvature jumps, where it is infinite), m/s³."""
        return max(abs(e.max_z) for e in self.elements)

    def by_check(self, check: str) -> tuple:
        """The violations of one check (one of :data:`ALL_CHECKS`)."""
        if check not in ALL_CHECKS:
            raise EasementError(f"check = {check!r} is not known; valid: {', '.join(map(repr, ALL_CHECKS))}")
        return tuple(v for v in self.violations if v.check == check)


# ------------------------------------------------------------------ helpers
def _where_pi(pi: int | None) -> str:
    return "" if pi is None else f", pi[{pi}]"


def _range(a: float, b: float) -> str:
    return f"{format_station(a)} to {format_station(b)}"


class _Analyses:
    """What the checks ask of each transition curve, computed once per curve in one :func:`check_alignment`.

    A long route shares one curve between every element with the same
    transition (the layout designs each set of parameters once), so its
    extrema and the abscissa intervals past a limit are found once.  Keyed by
    the curve object (kept alive here, so its ``id`` is not reused).
    """

    def __init__(self, speed: float):
        self.speed = speed
        self._memo: dict = {}

    def prefill(self, curves) -> None:
        """max|κ| and max|z| of every distinct curve in ``curves``, in one batched search per degree and span
        count (:func:`~easement.alignment.transition.analyse_curves`: bit for bit each curve's own)."""
        distinct = list({id(c): c for c in curves if (id(c), "z") not in self._memo}.values())
        for curve, found in zip(distinct, analyse_curves(distinct, self.speed)):
            self._memo[(id(curve), "z")] = (curve, found.max_abs_z)
            self._memo[(id(curve), "kappa")] = (curve, found.max_abs_curvature)

    def station(self, curve, x: float) -> float:
        """Arc length (m) from the start of ``curve`` to its abscissa ``x`` (m), once per curve and abscissa."""
        return self._get(curve, ("station", x), lambda: float(curve.station(x)))

    def _get(self, curve, what, compute):
        key = (id(curve), what)
        if key not in self._memo:
            self._memo[key] = (curve, compute())
        return self._memo[key][1]

    def max_abs_curvature(self, curve) -> tuple[float, float]:
        return self._get(curve, "kappa", curve.max_abs_curvature)

    def max_abs_z(self, curve) -> tuple[float, float]:
        return self._get(curve, "z", lambda: curve.max_abs_z(self.speed))

    def prefill_intervals(self, requests) -> None:
        """:meth:`intervals` of every ``(curve, what, peak)`` in ``requests``, ``what`` = ``("kappa", 1/R_min)``
        (where |κ| > 1/R_min) or ``("z", limit)`` (where |z| > limit), in one sign-change search per group of
        curves of one degree and span count.

        The same samples, hints and refinement as :meth:`intervals` curve by curve
        (:func:`easement.kernels.roots.sign_change_roots` takes many intervals at once, each on its own), on the
        stacked stores of the curves (:func:`easement.piecewise.evaluate`): bit for bit the same intervals.
        """
        todo = list({(id(c), what): (c, what, peak) for c, what, peak in requests
                     if (id(c), what) not in self._memo}.values())
        groups: dict = {}
        for item in todo:
            groups.setdefault((item[0].degree, item[0].breakpoints.size, item[1][0]), []).append(item)
        for (degree, size, kind), items in groups.items():
            for c0 in range(0, len(items), _CHUNK):
                part = items[c0:c0 + _CHUNK]
                found = _batched_intervals(stack_pieces([c for c, _, _ in part]), kind, self.speed, part,
                                           32 * max(degree, 1) * (size - 1))
                for (curve, what, _), intervals in zip(part, found):
                    self._memo[(id(curve), what)] = (curve, intervals)

    def intervals(self, curve, what, f, peak: float) -> list[tuple[float, float]]:
        """Abscissa intervals (m) of ``curve`` where ``f(x) > 0`` (``what`` names f for the memo)."""
        def compute():
            samples = 32 * max(curve.degree, 1) * (curve.breakpoints.size - 1)
            before = 1e-12 * curve.delta
            hints = np.concatenate([curve.breakpoints, curve.breakpoints - before, [peak, peak - before]])
            return _intervals(f, 0.0, curve.delta, hints, samples)

        return self._get(curve, what, compute)


#: Curves searched per batched search (:meth:`_Analyses.prefill_intervals`): bounds its memory on long routes.
_CHUNK = 2048


def _batched_intervals(pieces, kind: str, speed: float, items, samples: int) -> list:
    """:func:`_intervals` of ``f`` = |κ| − limit (``kind`` ``'kappa'``) or |z| − limit (``'z'``) on every curve
    (row) of ``pieces``, with the hints of :meth:`_Analyses.intervals`; ``items`` = ``[(curve, (kind, limit),
    peak)]`` in row order."""
    count = len(items)
    deltas = np.array([c.delta for c, _, _ in items])
    limits = np.array([what[1] for _, what, _ in items])
    hints, hint_ids = [], []
    for k, (curve, _, peak) in enumerate(items):
        before = 1e-12 * curve.delta
        h = np.concatenate([curve.breakpoints, curve.breakpoints - before, [peak, peak - before]])
        hints.append(h)
        hint_ids.append(np.full(h.size, k))

    def f(ids, x):
        if kind == "kappa":
            value = analysis.curvature(*(piecewise.evaluate(pieces, ids, x, j) for j in (1, 2)))
        else:
            value = analysis.z(*(piecewise.evaluate(pieces, ids, x, j) for j in (1, 2, 3)), speed)
        return np.abs(value) - limits[ids]

    roots, _, ids = roots_kernel.sign_change_roots(f, np.zeros(count), deltas, np.concatenate(hints),
                                                   np.concatenate(hint_ids), samples, _MARGIN)
    bounds = np.searchsorted(ids, np.arange(count + 1))
    cuts = [np.concatenate([[0.0], roots[bounds[k]:bounds[k + 1]], [deltas[k]]]) for k in range(count)]
    mids = [0.5 * (c[:-1] + c[1:]) for c in cuts]
    over = np.asarray(f(np.repeat(np.arange(count), [m.size for m in mids]), np.concatenate(mids))) > 0
    offsets = np.cumsum([0] + [m.size for m in mids])
    return [_merged(cuts[k], over[offsets[k]:offsets[k + 1]]) for k in range(count)]


def _element_name(e) -> str:
    """``'line'``, ``'arc'``, the transition's own name (``'entry transition'``, …, as the layout names them), or
    a family transition's (``'clothoid transition'``)."""
    if isinstance(e.geometry, FamilyTransition):
        return f"{e.geometry.family} transition"
    return e.geometry.placed.name if e.kind == "transition" else e.kind


def _where_element(pi: int | None, index: int) -> str:
    """Where an element is, for a message: ``pi[2]`` in a PI layout; ``element[5]`` in an alignment by elements."""
    return f"pi[{pi}]" if pi is not None else f"element[{index}]"


def _family_ranges(element, start: float, f) -> list[tuple[float, float]]:
    """Station ranges where ``f(s) > 0`` on a family transition (local arc length s, m) that starts at ``start``."""
    hints = [0.5 * element.length, element.max_abs_curvature()[0], element.max_abs_curvature_rate()[0]]
    return [(start + lo, start + hi) for lo, hi in _intervals(f, 0.0, element.length, hints, 64)]


def _intervals(f, a: float, b: float, hints, samples: int) -> list[tuple[float, float]]:
    """Maximal sub-intervals of [a, b] where the vectorized ``f`` is > 0 (sign changes to double precision)."""
    roots, _ = analysis.sign_change_roots(f, a, b, hints, samples, _MARGIN)
    cuts = np.concatenate([[a], roots, [b]])
    mids = 0.5 * (cuts[:-1] + cuts[1:])
    return _merged(cuts, np.asarray(f(mids)) > 0)


#: The sign-change searches of the ranges sample from this fraction of the interval off each end.
_MARGIN = 1e-7


def _merged(cuts: np.ndarray, over: np.ndarray) -> list[tuple[float, float]]:
    """The maximal runs of the pieces ``[cuts[i], cuts[i + 1]]`` where ``over[i]``, as ``(lo, hi)`` pairs (m)."""
    out: list[list[float]] = []
    for i in np.flatnonzero(over):
        lo, hi = float(cuts[i]), float(cuts[i + 1])
        if out and out[-1][1] == lo:
            out[-1][1] = hi
        else:
            out.append([lo, hi])
    return [(lo, hi) for lo, hi in out]


def _station_of(element, start: float, x) -> np.ndarray:
    """Stations (m) of the abscissae x of a transition element that starts at station ``start``."""
    arc = np.asarray(element.curve.station(np.asarray(x, dtype=float)), dtype=float)
    return start + (element.length - arc if element.reverse else arc)


def _station_at(element, start: float, arc: float) -> float:
    """The station (m) of the point ``arc`` m along the curve of a transition element that starts at ``start``:
    :func:`_station_of` of one abscissa whose arc length is known."""
    return float(start + (element.length - arc if element.reverse else arc))


def _transition_ranges(element, start: float, intervals) -> list[tuple[float, float]]:
    """Station ranges, in station order, of the abscissa ``intervals`` (m) of a transition element.

    The intervals come from :meth:`_Analyses.intervals`: the grid of the sign
    changes holds the knots, points just before them (f may jump at a knot,
    and is evaluated on the span to the right there) and the peak.
    """
    ranges = []
    for lo, hi in intervals:
        s = _station_of(element, start, [lo, hi])
        ranges.append((float(s.min()), float(s.max())))
    return sorted(ranges)


def _element_check(alignment: HorizontalAlignment, e, criteria: DesignCriteria, analyses: _Analyses) -> ElementCheck:
    v = criteria.speed
    g = e.geometry
    name = _element_name(e)
    stretches: tuple = ()
    if isinstance(g, Transition):
        curve = g.curve
        xk, k = analyses.max_abs_curvature(curve)  # never 0: a transition ends on an arc or turns between tangents
        radius = 1.0 / abs(k)
        radius_station = _station_at(g, e.start_station, analyses.station(curve, xk))
        xz, z = analyses.max_abs_z(curve)
        z_station = _station_at(g, e.start_station, analyses.station(curve, xz))
        general = e.pi is not None and isinstance(alignment.pis[e.pi].curve, GeneralTransitionSpec)
        if general:
            # TS to the point of largest |κ| (E), and from there to ST.
            pieces = (("TS-E", e.start_station, radius_station), ("E-ST", radius_station, e.end_station))
        else:
            pieces = (("TS-SC" if not g.reverse else "CS-ST", e.start_station, e.end_station),)
            radius = abs(e.radius)  # the arc's radius, exactly
        stretches = tuple(
            Stretch(label, a, b, e.length if len(pieces) == 1 else b - a, radius, criteria.shortt_length(radius))
            for label, a, b in pieces
        )
    elif isinstance(g, FamilyTransition):
        s_k, k = g.max_abs_curvature()
        radius, radius_station = 1.0 / abs(k), e.start_station + s_k
        s_z, rate = g.max_abs_curvature_rate()
        z, z_station = v**3 * rate, e.start_station + s_z
        # Shortt's mean z over the change of curvature: R is 1/|κ1 − κ0| (the arc's radius next to a straight).
        change = abs(g.spiral.end_curvature - g.spiral.start_curvature)
        stretches = (Stretch(f"{e.start_label}-{e.end_label}", e.start_station, e.end_station, e.length,
                             1.0 / change, criteria.shortt_length(1.0 / change)),)
    elif isinstance(g, CircularArc):
        radius, radius_station = abs(g.radius), e.start_station
        z, z_station = 0.0, e.start_station
    else:
        radius, radius_station = math.inf, e.start_station
        z, z_station = 0.0, e.start_station
    return ElementCheck(
        e.index, e.kind, e.pi, name, e.start_station, e.end_station, e.length, radius, radius_station,
        0.0 if math.isinf(radius) else v * v / radius, float(z), z_station, stretches,
    )


def _radius_violations(alignment, checks, criteria, rtol, analyses: _Analyses) -> list[Violation]:
    out = []
    limit = criteria.min_radius
    kappa_limit = 1.0 / limit
    # The elements of each PI, in one pass over the alignment; in an alignment by elements, each run of curved
    # elements between lines (a transition-arc-transition, a compound curve) is one curve.
    by_pi: dict = {}
    run = 0
    for e, c in zip(alignment.elements, checks):
        if e.pi is not None:
            by_pi.setdefault((e.pi, -1), []).append((e, c))
        elif e.kind == "line":
            run += 1
        else:
            by_pi.setdefault((math.inf, run), []).append((e, c))
    violating = [key for key in sorted(by_pi) if min(c.min_radius for _, c in by_pi[key]) < limit * (1.0 - rtol)]
    analyses.prefill_intervals((e.geometry.curve, ("kappa", kappa_limit),
                                analyses.max_abs_curvature(e.geometry.curve)[0])
                               for key in violating for e, _ in by_pi[key] if isinstance(e.geometry, Transition))
    for key in violating:
        pi = None if key[0] == math.inf else key[0]
        members = by_pi[key]
        smallest = min(c.min_radius for _, c in members)
        # The element holding the smallest radius: the arc, where a transition ends on it with the same radius.
        owner, sharpest = min(members, key=lambda m: (m[1].min_radius, m[0].kind != "arc"))
        # The sharpest point is past the limit by definition; the rest of the range around it:
        ranges = [(sharpest.min_radius_station, sharpest.min_radius_station)]
        for e, _ in members:
            g = e.geometry
            if isinstance(g, CircularArc):
                if abs(g.curvature_per_m) > kappa_limit:
                    ranges.append((e.start_station, e.end_station))
            elif isinstance(g, Transition):
                curve = g.curve
                within = analyses.intervals(curve, ("kappa", kappa_limit),
                                            lambda x, c=curve: np.abs(c.curvature(x)) - kappa_limit,
                                            analyses.max_abs_curvature(curve)[0])
                ranges += _transition_ranges(g, e.start_station, within)
            elif isinstance(g, FamilyTransition):
                ranges += _family_ranges(g, e.start_station,
                                         lambda s, g=g: np.abs(g.curvature(s)) - kappa_limit)
        first = min(r[0] for r in ranges)
        last = max(r[1] for r in ranges)
        first_index, last_index = members[0][0].index, members[-1][0].index
        where = (f"pi[{pi}]" if pi is not None else f"element[{first_index}]" if first_index == last_index
                 else f"element[{first_index}] to element[{last_index}]")
        message = (
            f"minimum radius at {where}, {_range(first, last)}: radius {smallest:.6g} m is below "
            f"R_min = v^2 / (g (e_max + f_max)) = {limit:.6g} m at {criteria.speed_kmh:.6g} km/h "
            f"(e_max = {criteria.e_max:g}, f_max = {criteria.f_max:g}, g = {criteria.g:g} m/s^2)"
        )
        out.append(Violation("minimum_radius", first, last, smallest, limit, "m", pi, owner.index, None, message))
    return out


def _length_violations(checks, criteria, rtol) -> list[Violation]:
    out = []
    for c in checks:
        for s in c.stretches:
            if not s.length < s.required_length * (1.0 - rtol):
                continue
            stretch = "" if s.label in ("TS-SC", "CS-ST") else f" stretch {s.label}"
            message = (
                f"transition length at {_where_element(c.pi, c.index)} {c.name}{stretch} (element {c.index}), "
                f"{_range(s.start_station, s.end_station)}: {s.length:.6g} m is shorter than Shortt's "
                f"v^3 / (R z_limit) = {s.required_length:.6g} m (R = {s.radius:.6g} m, "
                f"z_limit = {criteria.comfort_limit:g} m/s^3, {criteria.speed_kmh:.6g} km/h)"
            )
            out.append(Violation("transition_length", s.start_station, s.end_station, s.length, s.required_length,
                                 "m", c.pi, c.index, None, message))
    return out


def _comfort_violations(alignment, checks, criteria, rtol, analyses: _Analyses) -> list[Violation]:
    out = []
    v, limit = criteria.speed, criteria.comfort_limit
    violating = [(e, c) for e, c in zip(alignment.elements, checks) if abs(c.max_z) > limit * (1.0 + rtol)]
    analyses.prefill_intervals((e.geometry.curve, ("z", limit), analyses.max_abs_z(e.geometry.curve)[0])
                               for e, _ in violating if isinstance(e.geometry, Transition))
    for e, c in violating:
        # The peak is past the limit by definition; the rest of the range around it:
        ranges = [(c.max_z_station, c.max_z_station)]
        g = e.geometry
        if isinstance(g, FamilyTransition):
            ranges += _family_ranges(g, e.start_station, lambda s: np.abs(v**3 * g.curvature_rate(s)) - limit)
        else:
            curve = g.curve
            within = analyses.intervals(curve, ("z", limit), lambda x, cv=curve: np.abs(cv.z(x, v)) - limit,
                                        analyses.max_abs_z(curve)[0])
            ranges += _transition_ranges(g, e.start_station, within)
        first, last = min(r[0] for r in ranges), max(r[1] for r in ranges)
        message = (
            f"comfort at {_where_element(c.pi, c.index)} {c.name} (element {c.index}), {_range(first, last)}: "
            f"max |z| = {abs(c.max_z):.6g} m/s^3 at {format_station(c.max_z_station)} exceeds the comfort limit "
            f"{limit:g} m/s^3 at {criteria.speed_kmh:.6g} km/h"
        )
        out.append(Violation("comfort", first, last, abs(c.max_z), limit, "m/s^3", c.pi, c.index, None, message))
    return out


def _joint_check(alignment: HorizontalAlignment, joint, criteria, tolerances) -> tuple[JointCheck, Violation | None]:
    gap_tol, angle_tol, acc_tol, z_tol = tolerances
    v = criteria.speed
    before, after = alignment.elements[joint.index], alignment.elements[joint.index + 1]
    pi = after.pi if after.pi is not None else before.pi
    acc = v * v * joint.curvature_jump
    zj = v**3 * joint.curvature_rate_jump
    kink = math.degrees(joint.direction_jump)
    if joint.gap > gap_tol:
        achieved = -1
    elif abs(joint.direction_jump) > angle_tol:
        achieved = 0
    elif abs(acc) > acc_tol:
        achieved = 1
    elif abs(zj) > z_tol:
        achieved = 2
    else:
        achieved = 3
    promised = int(joint.continuity[1:])
    record = JointCheck(joint.index, joint.station, joint.label, pi, joint.continuity, _ORDER_NAMES[achieved],
                        joint.gap, kink, acc, zj)
    where = f"continuity at {format_station(joint.station)} ({joint.label}{_where_pi(pi)})"
    between = f"{before.kind} to {after.kind}"
    speed = f"{criteria.speed_kmh:.6g} km/h"
    if achieved == -1:
        message = (f"{where}: the alignment breaks: a gap of {joint.gap:.6g} m between element {before.index} and "
                   f"element {after.index} ({between}); the elements must meet (G0)")
        violation = ("continuity", joint.gap, "m")
    elif achieved == 0:
        message = (f"{where}: the direction jumps by {abs(kink):.6g} degrees ({between}); the joint is G0, and the "
                   f"tangents must agree (G1) with no jump of the curvature (G2)")
        violation = ("continuity", abs(kink), "degrees")
    elif achieved == 1:
        message = (f"{where}: the curvature jumps by {abs(joint.curvature_jump):.6g} 1/m ({between}), so the lateral "
                   f"acceleration jumps by {abs(acc):.6g} m/s^2 at {speed}; the joint is G1, and G2 (no jump) is "
                   f"needed: add transitions")
        violation = ("continuity", abs(acc), "m/s^2")
    elif achieved < promised:
        message = (f"{where}: the elements promise G{promised} but the curvature rate jumps by "
                   f"{abs(joint.curvature_rate_jump):.6g} 1/m^2 ({between}), so z jumps by {abs(zj):.6g} m/s^3 at "
                   f"{speed}; the joint is only G{achieved}")
        violation = ("continuity", abs(zj), "m/s^3")
    else:
        return record, None
    check, value, unit = violation
    return record, Violation(check, joint.station, joint.station, value, 0.0, unit, pi, None, joint.index, message)


def check_alignment(alignment, criteria: DesignCriteria, *, rtol: float = 1e-9, gap_tolerance: float = 1e-6,
                    angle_tolerance: float = 1e-9, acceleration_tolerance: float = 1e-6,
                    z_tolerance: float = 1e-6, cant: CantCriteria | None = None) -> DesignCheckReport:
    """Run the design checks (module notes) along a whole alignment.

    Parameters
    ----------
    alignment : HorizontalAlignment or Route
        The alignment (a route's horizontal alignment is checked).
    criteria : DesignCriteria
    rtol : float
        A figure must be past its limit by more than this relative amount to
        be a violation (dimensionless, ≥ 0).
    gap_tolerance, angle_tolerance, acceleration_tolerance, z_tolerance : float
        Jumps at a joint no larger than these count as none: m, rad,
        m/s² (of v²Δκ) and m/s³ (of v³Δ(dκ/ds)).
    cant : CantCriteria, optional
        For a Route with a cant layout: also run the cant checks
        (:func:`~easement.alignment.cant_checks.check_cant`, docs/cant.md) at the design speed and for its trains.

    Returns
    -------
    DesignCheckReport
        ``elements`` and ``joints`` in station order; ``violations`` sorted by
        station, then in the order of :data:`CHECKS`.
    """
    horizontal = alignment.horizontal if isinstance(alignment, Route) else alignment
    if not isinstance(horizontal, HorizontalAlignment):
        raise EasementError(
            f"alignment is a {type(alignment).__name__}; give a HorizontalAlignment or a Route"
        )
    if not isinstance(criteria, DesignCriteria):
        raise EasementError(f"criteria is a {type(criteria).__name__}; give DesignCriteria(speed=..., e_max=..., f_max=...)")
    rtol = nonnegative("rtol", rtol, "(relative)")
    tolerances = (
        nonnegative("gap_tolerance", gap_tolerance, "m"),
        nonnegative("angle_tolerance", angle_tolerance, "rad"),
        nonnegative("acceleration_tolerance", acceleration_tolerance, "m/s^2"),
        nonnegative("z_tolerance", z_tolerance, "m/s^3"),
    )
    analyses = _Analyses(criteria.speed)
    analyses.prefill(e.geometry.curve for e in horizontal.elements if isinstance(e.geometry, Transition))
    checks = tuple(_element_check(horizontal, e, criteria, analyses) for e in horizontal.elements)
    violations = _radius_violations(horizontal, checks, criteria, rtol, analyses)
    violations += _length_violations(checks, criteria, rtol)
    violations += _comfort_violations(horizontal, checks, criteria, rtol, analyses)
    joints = []
    for joint in horizontal.joints:
        record, violation = _joint_check(horizontal, joint, criteria, tolerances)
        joints.append(record)
        if violation is not None:
            violations.append(violation)
    order = {name: i for i, name in enumerate(CHECKS)}
    violations.sort(key=lambda v: (v.start_station, order[v.check], v.end_station))
    if isinstance(alignment, Route) and alignment.superelevation is not None:  # issue 13: e(s) in place of e_max
        from .superelevation_checks import with_superelevation

        violations = with_superelevation(alignment, criteria, rtol, violations)
    if cant is not None and isinstance(alignment, Route) and alignment.cant is not None:  # issue 13: the cant
        from .superelevation_checks import SUPERELEVATION_CHECKS  # a route may have both (road-rail)

        order = {name: i for i, name in enumerate(CHECKS + SUPERELEVATION_CHECKS + CANT_CHECKS)}
        violations = sorted([*violations, *check_cant(alignment, cant, criteria.speed, rtol=rtol)],
                            key=lambda v: (v.start_station, order[v.check], v.end_station))
    return DesignCheckReport(criteria, horizontal.start_station, horizontal.end_station, checks, tuple(joints),
                             tuple(violations))
