r"""Road superelevation: the cross slope of the carriageway along the stations.

A :class:`SuperelevationLayout` is a contiguous run of
:class:`SuperelevationSegment`\ s, each ramping the slope of the left and of
the right half of the carriageway from a start to an end value with the shape
of a transition family (``"clothoid"``: linear, the default; ``"bloss"``, …:
the laws of :func:`easement.kernels.cant.ramp`, one implementation with the
railway's cant ramps) or keeping it (``"constant"``).
:func:`design_superelevation` lays one out along a horizontal alignment the
way AASHTO's *Green Book* does (tangent runout and superelevation runoff,
``docs/superelevation.md``); :mod:`~easement.alignment.superelevation_checks`
checks it.

Conventions (the same sign rule as the cant's, docs/superelevation.md):

* a side's slope (``left_slope``, ``right_slope``) is the rise per metre going
  outwards from the axis of the carriageway, a fraction: a normal crown of
  2 % is −0.02 on both sides;
* the superelevation :math:`e = (z_r - z_l)/(2w)` (:meth:`SuperelevationLayout.e`)
  is the tilt of the line from the left to the right edge, signed like the
  cant: positive raises the right edge, i.e. it banks a left turn (positive
  curvature); it is 0 on a normal crown and ±e on a fully superelevated
  (planar) section;
* the **bank of the outer lane** :math:`e_o` (:func:`outer_bank`) is the
  slope of the lane on the outside of the curve, rising away from the centre
  of curvature: the e of the side-friction demand
  :math:`f = v^2|\kappa|/g - e_o`, which is the adverse crown −NC where a
  curve keeps its crown and e where the section is planar;
* the axis of rotation (``"centreline"``, ``"left_edge"``, ``"right_edge"``)
  is the line that stays at the profile's elevation.

>>> layout = SuperelevationLayout((
...     SuperelevationSegment(0.0, 30.0, -0.025, -0.025, -0.025, 0.025),
...     SuperelevationSegment(30.0, 50.0, -0.025, -0.06, 0.025, 0.06),
...     SuperelevationSegment(80.0, 100.0, -0.06, -0.06, 0.06, 0.06, shape="constant")))
>>> layout.e([0.0, 30.0, 120.0]).round(6).tolist()
[0.0, 0.025, 0.06]
>>> [h.round(4).tolist() for h in layout.edge_heights([0.0, 120.0])]
[[-0.0875, -0.21], [-0.0875, 0.21]]
>>> RULE_SETS["AASHTO-2018"].side_friction_limit(100.0), RULE_SETS["AASHTO-2018"].relative_gradient_limit(100.0)
(0.12, 0.0044)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from ..errors import EasementError, LayoutError
from ..kernels import cant as kernel
from ..units import G
from ..validate import finite, positive
from . import segment_chain as chain
from .stationing import COINCIDENT, format_station

__all__ = [
    "AXES",
    "SHAPES",
    "SuperelevationSegment",
    "SuperelevationLayout",
    "SuperelevationCriteria",
    "SuperelevationRules",
    "RULE_SETS",
    "DEFAULT_RULES",
    "DEFAULT_NORMAL_CROWN",
    "DEFAULT_RUNOFF_ON_TANGENT",
    "CurveSuperelevation",
    "design_superelevation",
    "outer_bank",
    "side_friction",
    "relative_gradient",
    "edge_lines",
    "edge_stations",
]

#: The axes of rotation: the line that stays at the profile's elevation.
AXES = ("centreline", "left_edge", "right_edge")

#: The ramp shapes: a constant slope, or a family's normalised law f(t) (``"clothoid"`` is the linear ramp).
SHAPES = kernel.RAMP_SHAPES

#: Normal crown (cross slope of a straight, each side falling outwards), a fraction: the Green Book's 1.5-2 %
#: for high-type pavements (AASHTO 2018, section 4.2.2), its upper end.
DEFAULT_NORMAL_CROWN = 0.02

#: Share of the runoff on the tangent where a curve has no transition: the Green Book's 60-80 %, two thirds
#: commonly (AASHTO 2018, section 3.3.8.2, "Location with respect to end of curve").
DEFAULT_RUNOFF_ON_TANGENT = 2.0 / 3.0

_SLOPE_LIMIT = 1.0  # |slope| < 1 (45 degrees): any road's cross slope is far inside


def _slope(name: str, value) -> float:
    value = finite(name, value, None)
    if not abs(value) < _SLOPE_LIMIT:
        raise EasementError(f"{name} = {value!r} must be a slope in (-1, 1), a fraction (-0.02 for a 2 % crown)",
                            field=name, value=value)
    return value


# ---------------------------------------------------------------------------------------- the layout
@dataclass(frozen=True)
class SuperelevationSegment:
    """One stretch of a :class:`SuperelevationLayout`: both sides' slopes ramped from start to end values.

    Parameters
    ----------
    start_station : float
        Station of the start, m.
    length : float
        Length along the stations, m, > 0.
    start_left, end_left : float
        The left side's slope at the start and the end, a fraction in (−1, 1)
        (rise per metre going outwards from the axis; −0.02 for a 2 % crown).
    start_right, end_right : float
        The right side's, likewise.
    shape : str
        The ramp's law between them, one of :data:`SHAPES`: ``"constant"``
        (the ends must equal the starts) or a family (``"clothoid"``: linear).

    Errors are :class:`~easement.errors.EasementError` naming the field.
    """

    start_station: float
    length: float
    start_left: float
    end_left: float
    start_right: float
    end_right: float
    shape: str = "clothoid"

    def __post_init__(self):
        put = object.__setattr__
        put(self, "start_station", finite("start_station", self.start_station, "m"))
        put(self, "length", positive("length", self.length, "m"))
        for name in ("start_left", "end_left", "start_right", "end_right"):
            put(self, name, _slope(name, getattr(self, name)))
        if not isinstance(self.shape, str) or self.shape not in SHAPES:
            raise EasementError(f"shape = {self.shape!r} is not a superelevation shape; give one of "
                                f"{', '.join(repr(s) for s in SHAPES)}", field="shape", value=self.shape)
        if self.shape == "constant" and (self.end_left != self.start_left or self.end_right != self.start_right):
            raise EasementError(
                f"a constant segment keeps its start slopes ({self.start_left!r}, {self.start_right!r}); its end "
                f"slopes are ({self.end_left!r}, {self.end_right!r}): give equal slopes or a ramp shape "
                "('clothoid': linear)", field="shape", value=self.shape)

    @property
    def end_station(self) -> float:
        """Station of the end, m."""
        return self.start_station + self.length

    def _evaluate(self, s: np.ndarray, side: str, derivative: int) -> np.ndarray:
        """A side's slope (derivative 0) or its rate (1, per m) at local distances ``s`` in [0, length]."""
        start, end = (self.start_left, self.end_left) if side == "left" else (self.start_right, self.end_right)
        return kernel.ramp(self.shape, s, self.length, start, end, derivative)


@dataclass(frozen=True)
class SuperelevationRules:
    """A named rule set: side-friction factors and maximum relative gradients by design speed.

    Between the tabulated speeds the values are interpolated linearly (the
    tables are the sources' own, at 10 km/h steps); outside them a speed is
    refused (``speed_kmh``), never extrapolated.

    Parameters
    ----------
    name : str
    speeds_kmh : tuple of float
        Increasing design speeds, km/h.
    side_friction : tuple of float
        f_max at each speed (a fraction).
    relative_gradient : tuple of float
        The largest relative gradient of an edge against the axis of rotation
        at each speed, a fraction (0.0044 for 0.44 %, 1:227).
    source : str
        Where the values come from.
    """

    name: str
    speeds_kmh: tuple
    side_friction: tuple
    relative_gradient: tuple
    source: str

    def _lookup(self, table: tuple, speed_kmh, what: str) -> float:
        speed = finite("speed_kmh", speed_kmh, "km/h")
        lo, hi = self.speeds_kmh[0], self.speeds_kmh[-1]
        if not lo <= speed <= hi:
            raise EasementError(f"speed_kmh = {speed:g} km/h is outside the {self.name} table of {what} "
                                f"({lo:g} to {hi:g} km/h); give a speed inside it or your own limit",
                                field="speed_kmh", value=speed)
        return round(float(np.interp(speed, self.speeds_kmh, table)), 12)

    def side_friction_limit(self, speed_kmh) -> float:
        """f_max at a design speed (km/h), a fraction."""
        return self._lookup(self.side_friction, speed_kmh, "side-friction factors")

    def relative_gradient_limit(self, speed_kmh) -> float:
        """The largest relative gradient at a design speed (km/h), a fraction."""
        return self._lookup(self.relative_gradient, speed_kmh, "maximum relative gradients")


_AASHTO_SPEEDS = (20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 110.0, 120.0, 130.0)

#: The rule sets by name (read-only).  "AASHTO-2018": *A Policy on Geometric Design of Highways and Streets*,
#: 7th ed., AASHTO 2018 (the Green Book), metric values: side friction of Table 3-7 (the f_max of rural and
#: high-speed urban highways, used for the minimum radius), maximum relative gradients of Table 3-15.
RULE_SETS = MappingProxyType({
    "AASHTO-2018": SuperelevationRules(
        "AASHTO-2018", _AASHTO_SPEEDS,
        (0.35, 0.28, 0.23, 0.19, 0.17, 0.15, 0.14, 0.13, 0.12, 0.11, 0.09, 0.08),
        (0.0080, 0.0075, 0.0070, 0.0065, 0.0060, 0.0055, 0.0050, 0.0047, 0.0044, 0.0041, 0.0038, 0.0035),
        "AASHTO, A Policy on Geometric Design of Highways and Streets, 7th ed. (2018), Tables 3-7 and 3-15 (metric)"),
})

#: The rule set used unless another is named.
DEFAULT_RULES = "AASHTO-2018"


def _rules(name) -> SuperelevationRules:
    if not isinstance(name, str) or name not in RULE_SETS:
        raise EasementError(f"rules = {name!r} is not a superelevation rule set; give one of "
                            f"{', '.join(repr(r) for r in RULE_SETS)}", field="rules", value=name)
    return RULE_SETS[name]


@dataclass(frozen=True)
class SuperelevationCriteria:
    """The limits the superelevation checks use: a named rule set and the user's own limits over it.

    Parameters
    ----------
    rules : str
        A name of :data:`RULE_SETS` (``"AASHTO-2018"``).
    f_max : float or None
        The largest side-friction demand, a fraction in (0, 1); None: the
        rule set's f_max at the design speed.
    max_relative_gradient : float or None
        The largest relative gradient of an edge against the axis, a fraction
        in (0, 1); None: the rule set's at the design speed.
    """

    rules: str = DEFAULT_RULES
    f_max: float | None = None
    max_relative_gradient: float | None = None

    def __post_init__(self):
        _rules(self.rules)
        for name in ("f_max", "max_relative_gradient"):
            value = getattr(self, name)
            if value is not None:
                value = finite(name, value, None)
                if not 0.0 < value < 1.0:
                    raise EasementError(f"{name} = {value!r} must be a fraction in (0, 1)", field=name, value=value)
                object.__setattr__(self, name, value)

    def side_friction_limit(self, speed_kmh: float) -> float:
        """The f_max the checks use at a design speed (km/h): the user's, else the rule set's."""
        return self.f_max if self.f_max is not None else _rules(self.rules).side_friction_limit(speed_kmh)

    def relative_gradient_limit(self, speed_kmh: float) -> float:
        """The largest relative gradient the checks use at a design speed (km/h), a fraction."""
        if self.max_relative_gradient is not None:
            return self.max_relative_gradient
        return _rules(self.rules).relative_gradient_limit(speed_kmh)

    def describe(self, which: str) -> str:
        """Where a limit comes from, for messages: ``"user"`` or the rule set's name."""
        given = self.f_max if which == "f_max" else self.max_relative_gradient
        return "user limit" if given is not None else self.rules


def _axis(value) -> str:
    return chain.choice(value, AXES)


@dataclass(frozen=True, eq=False)
class SuperelevationLayout(chain.Chain):
    """The cross slopes of a road along its stations: contiguous :class:`SuperelevationSegment`\\ s.

    Parameters
    ----------
    segments : sequence of SuperelevationSegment
        In station order, each starting where the one before ends (within
        :data:`~easement.alignment.stationing.COINCIDENT`, 1e-9 m), at least
        one.  A slope may jump at a junction; there the later segment's value
        holds.
    axis : str
        The axis of rotation, the line kept at the profile's elevation, one of
        :data:`AXES`.
    half_width : float
        Distance from the centreline to each edge of the carriageway, m, > 0
        (one 3.5 m lane each side by default).
    criteria : SuperelevationCriteria
        The rule set and limits its checks use (keyword; the AASHTO-2018 values
        by default).

    Every evaluation takes stations (m, any shape) inside
    [:attr:`start_station`, :attr:`end_station`] and answers arrays of that
    shape; a station outside is a :class:`~easement.errors.DomainError`.
    """

    segments: tuple
    axis: str = "centreline"
    half_width: float = 3.5
    criteria: SuperelevationCriteria = SuperelevationCriteria()

    def __post_init__(self):
        put = object.__setattr__
        put(self, "segments", chain.contiguous(self.segments, SuperelevationSegment, "superelevation layout"))
        put(self, "axis", _axis(self.axis))
        put(self, "half_width", positive("half_width", self.half_width, "m"))
        if not isinstance(self.criteria, SuperelevationCriteria):
            raise EasementError(f"criteria is a {type(self.criteria).__name__}; give a SuperelevationCriteria",
                                field="criteria", value=self.criteria)

    def __repr__(self) -> str:
        return (f"SuperelevationLayout({len(self.segments)} segments, {format_station(self.start_station)} to "
                f"{format_station(self.end_station)}, axis={self.axis!r}, half_width={self.half_width!r})")

    @property
    def breaks(self) -> np.ndarray:
        """The stations where segments start, and the last end, m: where a slope's rate may jump."""
        return np.array([seg.start_station for seg in self.segments] + [self.end_station])

    # ------------------------------------------------------------- evaluation
    def _evaluate(self, stations, side: str, derivative: int = 0) -> np.ndarray:
        st = chain.inside(stations, self.segments, "superelevation layout")
        return chain.evaluate(self.segments, st, lambda seg, local: seg._evaluate(local, side, derivative))

    def left_slope(self, stations) -> np.ndarray:
        """The left side's slope (rise per m going outwards to the left), a fraction, at stations (m)."""
        return self._evaluate(stations, "left")

    def right_slope(self, stations) -> np.ndarray:
        """The right side's slope (rise per m going outwards to the right), a fraction, at stations (m)."""
        return self._evaluate(stations, "right")

    def e(self, stations) -> np.ndarray:
        r"""The superelevation :math:`e = (z_r - z_l)/(2w) = (\mathrm{right\_slope} - \mathrm{left\_slope})/2`.

        A fraction, signed: positive raises the right edge (banks a left turn); 0 on a normal crown.
        """
        return 0.5 * (self.right_slope(stations) - self.left_slope(stations))

    def _heights(self, stations, derivative: int) -> tuple[np.ndarray, np.ndarray]:
        w = self.half_width
        left, right = w * self._evaluate(stations, "left", derivative), w * self._evaluate(stations, "right", derivative)
        if self.axis == "left_edge":
            return left - left, right - left
        if self.axis == "right_edge":
            return left - right, right - right
        return left, right

    def edge_heights(self, stations) -> tuple[np.ndarray, np.ndarray]:
        """The (left, right) edges' heights above the profile (m) at stations (m), for the layout's axis.

        About the centreline: ``w * left_slope``, ``w * right_slope``; about an
        edge, that edge stays at 0 and the section moves with it (the other
        edge at ``w * (right_slope - left_slope)`` or its negative).
        """
        return self._heights(stations, 0)

    def edge_gradients(self, stations) -> tuple[np.ndarray, np.ndarray]:
        """The (left, right) edges' gradients relative to the axis of rotation, d(height)/ds (m/m), at stations.

        At a segment's start the rate of that segment (the later one at a joint).
        """
        return self._heights(stations, 1)


# ----------------------------------------------------------------------------------------- the design
@dataclass(frozen=True)
class CurveSuperelevation:
    """A curve's own superelevation data for :func:`design_superelevation` (every field optional).

    Parameters
    ----------
    e : float or None
        The full superelevation of the curve, a fraction (its magnitude: the
        side comes from the curve); 0 keeps the normal crown through it;
        otherwise at least the crown.  None: ``e_max``.
    runoff_length : float or None
        m, > 0: the runoff (from the outer lane level to full e).  None: the
        transition's length, or w_r e / Δ where the curve has none.
    runout_length : float or None
        m, ≥ 0: the tangent runout (from the crown to the outer lane level).
        None: NC / e times the runoff length (the same rate).
    """

    e: float | None = None
    runoff_length: float | None = None
    runout_length: float | None = None

    def __post_init__(self):
        if self.e is not None:
            object.__setattr__(self, "e", _slope("e", self.e))
            if self.e < 0:
                raise EasementError(f"e = {self.e!r} must be >= 0 (its side comes from the curve)", field="e",
                                    value=self.e)
        if self.runoff_length is not None:
            object.__setattr__(self, "runoff_length", positive("runoff_length", self.runoff_length, "m"))
        if self.runout_length is not None:
            value = finite("runout_length", self.runout_length, "m")
            if value < 0:
                raise EasementError(f"runout_length = {value!r} m must be >= 0", field="runout_length", value=value)
            object.__setattr__(self, "runout_length", value)


def _curves(horizontal) -> list[tuple[str, int, list]]:
    """The curves of an alignment in station order: (name, index, elements) — a PI's elements (index: the PI's)
    or a run of curved elements between lines (index: its place among the curves)."""
    groups: list[tuple[tuple, list]] = []
    run = 0
    for e in horizontal.elements:
        if e.kind == "line":
            run += 1
            continue
        key = ("pi", e.pi) if e.pi is not None else ("run", run)
        if groups and groups[-1][0] == key:
            groups[-1][1].append(e)
        else:
            groups.append((key, [e]))
    return [(f"pi[{key[1]}]", key[1], members) if key[0] == "pi" else (f"curve[{i}]", i, members)
            for i, (key, members) in enumerate(groups)]


def _curve_breakpoints(where: str, members: list, e: float, nc: float, data: CurveSuperelevation, width: float,
                       gradient: float, on_tangent: float, peaks=()) -> list[tuple[float, float, float]]:
    """(station, left, right) of one curve's transitions, in station order (mod notes and docs)."""
    first, last = members[0], members[-1]
    side = 1.0 if first.radius > 0 else -1.0  # +1 a left turn: the right side is outside
    given = data.runoff_length
    if len(members) == 1 and first.kind == "transition":
        # one transition from straight to straight (the paper's case e): full e only where |curvature| peaks
        # (the layout's E key points: the curvature's extrema, located exactly; else the sampled largest)
        s = np.concatenate([np.linspace(0.0, first.length, 2001), np.asarray(peaks, dtype=float) - first.start_station])
        s = s[(s >= 0.0) & (s <= first.length)]
        peak = first.start_station + float(s[int(np.argmax(np.abs(first.geometry.curvature(s))))])
        full_in = full_out = peak
        l_in = given if given is not None else peak - first.start_station
        l_out = given if given is not None else first.end_station - peak
    else:
        if first.kind == "transition":  # full e at the SC, the runoff over the transition
            l_in = given if given is not None else first.length
            full_in = first.end_station
        else:  # a simple curve: w e / Delta, (1 - on_tangent) of it on the curve
            l_in = given if given is not None else width * e / gradient
            full_in = first.start_station + (1.0 - on_tangent) * l_in
        if last.kind == "transition":
            l_out = given if given is not None else last.length
            full_out = last.start_station
        else:
            l_out = given if given is not None else width * e / gradient
            full_out = last.end_station - (1.0 - on_tangent) * l_out
    if full_out < full_in - COINCIDENT:
        raise LayoutError(
            f"superelevation at {where}: full e would start at {format_station(full_in)} and end at "
            f"{format_station(full_out)}, before it starts (the runoffs of {l_in:.6g} m and {l_out:.6g} m, "
            f"{1.0 - on_tangent:.3g} of them on the curve, do not fit in it); give a shorter runoff_length or "
            "a longer curve", field=f"{where}.runoff_length", value=l_in)
    full_out = max(full_out, full_in)

    def ramp(full: float, length: float, sense: float) -> list[tuple[float, float, float]]:
        """Breakpoints from the crown to full e (sense +1, toward the curve) or back (−1), ending/starting at full."""
        runout = data.runout_length if data.runout_length is not None else nc / e * length
        level = full - sense * length                    # the outer lane level (end of the tangent runout)
        crown = level - sense * runout                   # the normal crown (start of the tangent runout)
        reverse = level + sense * length * nc / e        # the outer lane at +NC: a planar section from here
        outer = [(crown, -nc), (level, 0.0), (reverse, nc), (full, e)]
        inner = [-nc, -nc, -nc, -e]
        points = [(s, o, i) for (s, o), i in zip(outer, inner)]
        return points if sense > 0 else points[::-1]

    points = ramp(full_in, l_in, 1.0) + ramp(full_out, l_out, -1.0)
    out = []
    for s, o, i in points:
        left, right = (i, o) if side > 0 else (o, i)
        out.append((s, left, right))
    return out


def design_superelevation(horizontal, speed_kmh: float, *, e_max: float, normal_crown: float = DEFAULT_NORMAL_CROWN,
                          half_width: float = 3.5, axis: str = "centreline", curves=None,
                          criteria: SuperelevationCriteria | None = None,
                          runoff_on_tangent: float = DEFAULT_RUNOFF_ON_TANGENT) -> SuperelevationLayout:
    r"""Lay the superelevation out along an alignment, curve by curve, as AASHTO's Green Book does.

    Each curve (a PI's transitions and arc, or a run of curved elements
    between lines) is banked to its full e (``curves`` or ``e_max``) on its
    arc; before and after it the section goes linearly (docs/superelevation.md):

    * **tangent runout** :math:`L_t` — the outer lane from the normal crown −NC
      to level, :math:`L_t = (NC/e)\,L_r`;
    * **superelevation runoff** :math:`L_r` — the outer lane from level to
      +NC, then the whole (planar) section to e.  Over the transition where
      the curve has one (full e at the SC and CS); where it has none
      :math:`L_r = w_r e/\Delta` (:math:`w_r` the width rotated: the half
      width about the centreline, the whole width about an edge; :math:`\Delta`
      the largest relative gradient at the speed) with ``runoff_on_tangent``
      (2/3) of it before the PC and after the PT.

    Parameters
    ----------
    horizontal : HorizontalAlignment
    speed_kmh : float
        The design speed (for :math:`\Delta`), km/h.
    e_max : float
        The full superelevation of every curve not given in ``curves``, a
        fraction ≥ ``normal_crown``.
    normal_crown : float
        NC, the cross slope of the straights falling to each side, a fraction in [0, 1).
    half_width : float
        m, > 0: centreline to edge, each side (the lane width of a two-lane road).
    axis : str
        One of :data:`AXES`.
    curves : mapping of int to CurveSuperelevation, optional
        Per curve, by its index in station order (the PI's index in a PI layout).
    criteria : SuperelevationCriteria, optional
        The rule set and the user's limits (:math:`\Delta` at the speed).
    runoff_on_tangent : float
        The share of the runoff on the tangent where a curve has no transition, in [0, 1].

    Raises
    ------
    EasementError
        Bad parameters (named), e below the crown, a curve's transitions that
        overlap the next curve's (:class:`~easement.errors.LayoutError` naming the PI).
    """
    criteria = SuperelevationCriteria() if criteria is None else criteria
    if not isinstance(criteria, SuperelevationCriteria):
        raise EasementError(f"criteria is a {type(criteria).__name__}; give a SuperelevationCriteria",
                            field="criteria", value=criteria)
    nc = finite("normal_crown", normal_crown, None)
    if not 0.0 <= nc < _SLOPE_LIMIT:
        raise EasementError(f"normal_crown = {nc!r} must be a fraction in [0, 1) (0.02 for 2 %)",
                            field="normal_crown", value=nc)
    e_max = _slope("e_max", e_max)
    if not e_max >= nc or e_max <= 0:
        raise EasementError(f"e_max = {e_max!r} must be > 0 and at least the normal crown {nc!r} (a curve "
                            "banked less than the crown keeps the crown: give that curve e = 0)", field="e_max",
                            value=e_max)
    half_width = positive("half_width", half_width, "m")
    axis = _axis(axis)
    on_tangent = finite("runoff_on_tangent", runoff_on_tangent, None)
    if not 0.0 <= on_tangent <= 1.0:
        raise EasementError(f"runoff_on_tangent = {on_tangent!r} must be a share in [0, 1] (2/3 commonly)",
                            field="runoff_on_tangent", value=on_tangent)
    curves = {} if curves is None else dict(curves)
    found = _curves(horizontal)
    indexes = [index for _, index, _ in found]
    for key, data in curves.items():
        if isinstance(key, bool) or key not in indexes:
            raise EasementError(f"curves[{key!r}]: the alignment has no such curve; its curves are "
                                f"{', '.join(name for name, _, _ in found) or 'none'}", field=f"curves[{key!r}]",
                                value=key)
        if not isinstance(data, CurveSuperelevation):
            raise EasementError(f"curves[{key!r}] is a {type(data).__name__}; give a CurveSuperelevation",
                                field=f"curves[{key!r}]", value=data)
    width = half_width if axis == "centreline" else 2.0 * half_width
    gradient = criteria.relative_gradient_limit(speed_kmh)
    lo, hi = horizontal.start_station, horizontal.end_station
    points: list[tuple[float, float, float]] = [(lo, -nc, -nc)]
    previous = None
    for where, index, members in found:
        data = curves.get(index, CurveSuperelevation())
        e = e_max if data.e is None else data.e
        if e == 0.0:
            continue
        if e < nc:
            raise EasementError(f"{where}: e = {e!r} (a fraction) is below the normal crown {nc!r}; give 0 (the curve keeps its "
                                "crown) or at least the crown", field=f"{where}.e", value=e)
        peaks = [k.station for k in horizontal.key_points if k.label == "E" and k.pi == members[0].pi]
        curve = _curve_breakpoints(where, members, e, nc, data, width, gradient, on_tangent, peaks)
        if curve[0][0] < points[-1][0] - COINCIDENT:
            runoff = curve[1][0] < points[-1][0] - COINCIDENT  # the runoff itself starts too early
            raise LayoutError(
                f"superelevation at {where}: its tangent runout starts at {format_station(curve[0][0])}, before "
                f"{'the start of the alignment' if previous is None else 'the runout of ' + previous + ' ends'} "
                f"at {format_station(points[-1][0])}; give a shorter {'runoff_length' if runoff else 'runout_length'} "
                "or a longer tangent", field=f"{where}.{'runoff_length' if runoff else 'runout_length'}",
                value=curve[0][0])
        points += curve
        previous = where
    if points[-1][0] > hi + COINCIDENT:
        runoff = points[-2][0] > hi + COINCIDENT
        raise LayoutError(f"superelevation at {previous}: its tangent runout ends at {format_station(points[-1][0])}, "
                          f"after the end of the alignment at {format_station(hi)}; give a shorter "
                          f"{'runoff_length' if runoff else 'runout_length'} or a longer tangent",
                          field=f"{previous}.{'runoff_length' if runoff else 'runout_length'}", value=points[-1][0])
    points.append((hi, -nc, -nc))
    segments = []
    for (s0, l0, r0), (s1, l1, r1) in zip(points, points[1:]):
        if s1 - s0 <= COINCIDENT:
            continue
        shape = "constant" if (l0, r0) == (l1, r1) else "clothoid"
        segments.append(SuperelevationSegment(s0, s1 - s0, l0, l1, r0, r1, shape))
    return SuperelevationLayout(tuple(segments), axis, half_width, criteria)


# ---------------------------------------------------------------------------------------- quantities
def outer_bank(layout: SuperelevationLayout, curvature, stations) -> np.ndarray:
    r"""The bank :math:`e_o` of the lane outside the curve (rising away from the centre), a fraction.

    ``right_slope`` in a left turn (κ > 0), ``left_slope`` in a right turn; on
    a straight (κ = 0) the lower of the two (the lane that falls outwards the most).
    """
    k = np.asarray(curvature, dtype=float)
    left, right = layout.left_slope(stations), layout.right_slope(stations)
    return np.where(k > 0, right, np.where(k < 0, left, np.minimum(left, right)))


def side_friction(speed, curvature, bank, gravity: float = G) -> np.ndarray:
    r"""The side-friction demand :math:`f = v^2|\kappa|/g - e_o` (a fraction) at a speed (m/s).

    The point-mass formula of the Green Book (AASHTO 2018, Eq. 3-8,
    :math:`e + f = v^2/(gR)`) solved for f, with the outer lane's bank
    :func:`outer_bank` as e.
    """
    v = np.asarray(speed, dtype=float)
    return v * v * np.abs(np.asarray(curvature, dtype=float)) / gravity - np.asarray(bank, dtype=float)


def relative_gradient(layout: SuperelevationLayout, stations) -> np.ndarray:
    """The larger of the two edges' gradients relative to the axis of rotation, |d height/ds| (m/m)."""
    left, right = layout.edge_gradients(stations)
    return np.maximum(np.abs(left), np.abs(right))


def edge_lines(route, stations) -> tuple[np.ndarray, np.ndarray]:
    """The (left, right) pavement edges as 3D points (easting, northing, elevation), m: two ``(n, 3)`` arrays.

    Each edge is ``half_width`` m off the alignment in plan (left +, right −)
    at the profile's elevation plus :meth:`SuperelevationLayout.edge_heights`.
    The route needs a superelevation layout and a vertical profile.
    """
    layout = route.superelevation
    if layout is None:
        raise EasementError(f"route {route.name!r} has no superelevation; the edge lines need one "
                            "([superelevation] in a spec)", field="superelevation")
    st = np.atleast_1d(np.asarray(route._route_stations(stations), dtype=float)).reshape(-1)
    z = np.atleast_1d(route.elevation(st))
    hl, hr = layout.edge_heights(st)
    w = layout.half_width
    left = route.horizontal.offset_point(st, w)
    right = route.horizontal.offset_point(st, -w)
    return np.column_stack([left, z + hl]), np.column_stack([right, z + hr])


def edge_stations(route, step: float = 1.0) -> np.ndarray:
    """Stations for drawing the edge lines (m): at most ``step`` m apart, with every key station of the route and
    every joint of its superelevation layout (where the slopes bend).  A chord of 1 m on a radius of 100 m is
    1.25 mm from the arc."""
    step = positive("step", step, "m")
    lo, hi = route.start_station, route.end_station
    count = max(int(np.ceil((hi - lo) / step)), 1)
    keys = [k.station for k in route.key_stations()]
    breaks = [] if route.superelevation is None else list(route.superelevation.breaks)
    st = np.unique(np.clip(np.concatenate([np.linspace(lo, hi, count + 1), keys, breaks]), lo, hi))
    return st[np.concatenate([[True], np.diff(st) > COINCIDENT])]
