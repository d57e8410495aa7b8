r"""The cant of a railway track along the stations: :class:`CantSegment`, :class:`CantLayout`.

Conventions (shared with :mod:`easement.alignment.superelevation` and the IFC
and LandXML exchange; docs/cant.md): stations and cant :math:`D` in metres;
:math:`D` is signed, **right rail minus left rail** seen in the direction of
the stations, so positive in a left turn, the sign of the curvature it
compensates (easement's curvature is positive to the left).  The cant angle is
:math:`D/b`, :math:`b` the rail-centre distance (``rail_distance``, IFC 4.3's
``RailHeadDistance``, 1.5 m for standard gauge).

A :class:`CantLayout` is a contiguous chain of :class:`CantSegment`\ s: constant
cant (``"constant"``) or a ramp from ``start_cant`` to ``end_cant`` whose shape
is a transition family's law (``"clothoid"`` is the linear ramp, ``"bloss"``,
``"helmert"``, ``"cosine"``, ``"sine"``, ``"viennese-bend"``: the laws of
:func:`easement.kernels.spiral.law`, :func:`easement.kernels.cant.ramp`) or
``"curvature"``, which follows the curvature of the transition it lies under,
:math:`D(s) = D_0 + (D_1 - D_0)\,(\kappa(s) - \kappa_0)/(\kappa_1 - \kappa_0)`
(the shape for the paper's polynomial transitions; the segment then carries
that transition in ``follows``).

The axis of rotation says which line keeps the profile's elevation:
``"centreline"`` (the rails at :math:`\mp D/2`) or ``"inner_rail"`` (the rail on
the inside of the curve, the lower one, stays; the outer one is :math:`|D|`
above it).

>>> layout = CantLayout((CantSegment(0.0, 100.0, 0.0, 0.0), CantSegment(100.0, 80.0, 0.0, 0.12, "clothoid"),
...                      CantSegment(180.0, 200.0, 0.12, 0.12)))
>>> layout.cant([50.0, 140.0, 300.0]).tolist(), layout.cant_gradient([140.0]).tolist()
([0.0, 0.06, 0.12], [0.0015])
>>> [h.tolist() for h in layout.rail_heights([140.0])]
[[-0.03], [0.03]]
>>> CantSegment(0.0, 10.0, 0.0, 0.1, "spline")
Traceback (most recent call last):
...
easement.errors.EasementError: shape = 'spline' is not a cant shape; give one of 'constant', 'clothoid', 'bloss', 'helmert', 'cosine', 'sine', 'viennese-bend', 'curvature'
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ..errors import EasementError
from ..kernels import cant as kernel
from ..validate import finite, positive
from . import segment_chain
from .stationing import COINCIDENT, format_station

__all__ = ["CANT_SHAPES", "AXES", "CantSegment", "CantLayout", "CurveCant", "default_shape", "cant_layout",
           "Train", "CantQuantities", "cant_quantities", "rail_lines", "rail_stations"]

#: Every shape a :class:`CantSegment` may have: ``"constant"``, the curvature-law families, ``"curvature"``.
CANT_SHAPES = kernel.RAMP_SHAPES + ("curvature",)

#: The axes of rotation of a :class:`CantLayout`.
AXES = ("centreline", "inner_rail")


@dataclass(frozen=True)
class CantSegment:
    """One stretch of the cant: constant, or a ramp of a shape from ``start_cant`` to ``end_cant``.

    Parameters
    ----------
    start_station : float
        m.
    length : float
        m, > 0.
    start_cant, end_cant : float
        m, signed (right rail minus left rail); equal for ``"constant"``.
    shape : str
        One of :data:`CANT_SHAPES`.
    follows : Element or None
        ``"curvature"`` only: the transition element (local arc length 0 to
        ``length``, :mod:`~easement.alignment.elements`) whose curvature the
        ramp follows; its end curvatures must differ.  Not compared.

    Errors are :class:`~easement.errors.EasementError` naming the field.
    """

    start_station: float
    length: float
    start_cant: float
    end_cant: float
    shape: str = "constant"
    follows: object = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        put = object.__setattr__
        put(self, "start_station", finite("start_station", self.start_station, "m"))
        put(self, "length", positive("length", self.length, "m"))
        put(self, "start_cant", finite("start_cant", self.start_cant, "m"))
        put(self, "end_cant", finite("end_cant", self.end_cant, "m"))
        if not isinstance(self.shape, str) or self.shape not in CANT_SHAPES:
            raise EasementError(f"shape = {self.shape!r} is not a cant shape; give one of "
                                f"{', '.join(repr(s) for s in CANT_SHAPES)}", field="shape", value=self.shape)
        if self.shape == "constant" and self.end_cant != self.start_cant:
            raise EasementError(f"end_cant = {self.end_cant!r} m differs from start_cant = {self.start_cant!r} m "
                                "in a constant segment; give equal cants or a ramp shape ('clothoid': linear)",
                                field="end_cant", value=self.end_cant)
        if self.shape == "curvature":
            follows = self.follows
            if follows is None or not hasattr(follows, "curvature"):
                raise EasementError("shape = 'curvature' follows the curvature of a transition: give it as "
                                    "follows (an alignment element)", field="follows", value=follows)
            if abs(follows.length - self.length) > COINCIDENT:
                raise EasementError(f"length = {self.length!r} m differs from the followed transition's length "
                                    f"{follows.length!r} m; a 'curvature' ramp lies exactly under its transition",
                                    field="length", value=self.length)
            if follows.end_curvature == follows.start_curvature:
                raise EasementError("shape = 'curvature' needs a transition whose curvature changes (its end "
                                    f"curvatures are both {follows.start_curvature!r} 1/m); give a family shape",
                                    field="shape", value=self.shape)
        elif self.follows is not None:
            raise EasementError(f"follows is for shape 'curvature' only, not {self.shape!r}", field="follows",
                                value=self.follows)

    @property
    def end_station(self) -> float:
        """Station of the segment's end, m."""
        return self.start_station + self.length

    def _evaluate(self, s: np.ndarray, derivative: int) -> np.ndarray:
        """D (derivative 0) or dD/ds (1) at local arc lengths ``s`` in [0, length] (validated)."""
        if self.shape != "curvature":
            return kernel.ramp(self.shape, s, self.length, self.start_cant, self.end_cant, derivative)
        g = self.follows
        k0, k1 = g.start_curvature, g.end_curvature
        s = np.minimum(np.maximum(s, 0.0), g.length)
        if derivative == 0:
            return self.start_cant + (self.end_cant - self.start_cant) * (np.asarray(g.curvature(s)) - k0) / (k1 - k0)
        return (self.end_cant - self.start_cant) * np.asarray(g.curvature_rate(s)) / (k1 - k0)


@dataclass(frozen=True, eq=False)
class CantLayout(segment_chain.Chain):
    """The cant along the stations: contiguous :class:`CantSegment`\\ s, the rail distance and the axis.

    Parameters
    ----------
    segments : sequence of CantSegment
        In station order, each starting where the previous one ends (within
        :data:`~easement.alignment.stationing.COINCIDENT`, 1e-9 m).  Cant may
        jump at a junction (a file may say so); there the later segment's
        value holds, as stationing's joints do.
    rail_distance : float
        b (m), > 0: the rail-centre distance (IFC ``RailHeadDistance``).
    axis : str
        ``"centreline"`` or ``"inner_rail"``: the line that keeps the profile's elevation.

    Raises
    ------
    EasementError
        An empty or unordered chain (field ``segments[i].start_station``),
        a segment that is not a :class:`CantSegment`, a bad rail distance or axis.
    """

    segments: tuple
    rail_distance: float = 1.5
    axis: str = "centreline"

    def __post_init__(self):
        put = object.__setattr__
        put(self, "segments", segment_chain.contiguous(self.segments, CantSegment, "cant layout"))
        put(self, "rail_distance", positive("rail_distance", self.rail_distance, "m"))
        put(self, "axis", segment_chain.choice(self.axis, AXES))

    def __repr__(self) -> str:
        return (f"CantLayout({len(self.segments)} segments, {format_station(self.start_station)} to "
                f"{format_station(self.end_station)}, rail_distance={self.rail_distance!r}, axis={self.axis!r})")

    def _evaluate(self, stations, derivative: int) -> np.ndarray:
        st = segment_chain.inside(stations, self.segments, "cant layout")
        return segment_chain.evaluate(self.segments, st, lambda seg, local: seg._evaluate(local, derivative))

    def cant(self, stations) -> np.ndarray:
        """Cant D (m, signed) at ``stations`` (m, any shape)."""
        return self._evaluate(stations, 0)

    def cant_gradient(self, stations) -> np.ndarray:
        """Cant gradient dD/ds (m/m) at ``stations`` (m, any shape)."""
        return self._evaluate(stations, 1)

    def rail_heights(self, stations) -> tuple[np.ndarray, np.ndarray]:
        """(left, right) rail-head heights above the profile (m) at ``stations``: right − left = D.

        ``"centreline"``: :math:`(-D/2, D/2)`; ``"inner_rail"``: the inner rail
        (the lower one) at 0, the outer at :math:`|D|`.
        """
        d = self.cant(stations)
        if self.axis == "centreline":
            return -0.5 * d, 0.5 * d
        return np.maximum(-d, 0.0), np.maximum(d, 0.0)

    def rail_offsets(self, stations) -> tuple[np.ndarray, np.ndarray]:
        r"""(left, right) horizontal offsets of the rail heads from the alignment (m, left +) at ``stations``.

        The rail pair is rigid (head distance b) and turns by the cant angle
        :math:`\psi` with :math:`\sin\psi = D/b` about the axis, whose plan
        position is that of the uncanted track: ``"centreline"``
        :math:`\pm (b/2)\cos\psi`; ``"inner_rail"`` the inner rail at its
        :math:`\pm b/2`, the outer one :math:`b\cos\psi` across from it.
        """
        d = self.cant(stations)
        b = self.rail_distance
        if np.any(np.abs(d) > b):
            bad = float(np.max(np.abs(d)))
            raise EasementError(f"cant = {bad!r} m exceeds the rail distance {b!r} m: no rail pair stands so",
                                field="cant", value=bad)
        width = np.sqrt(b * b - d * d)
        if self.axis == "centreline":
            return 0.5 * width, -0.5 * width
        half = 0.5 * b
        left_inner = d > 0.0  # a left turn: the left rail is inside
        left = np.where(left_inner, half, width - half)
        right = np.where(left_inner, half - width, -half)
        return left, right


# ------------------------------------------------------------------ from the alignment
@dataclass(frozen=True)
class CurveCant:
    """The cant a PI's curve is given: its value on the arc, and its ramps.

    Parameters
    ----------
    cant : float
        m, >= 0: the cant on the arc, banking the curve whichever way it turns
        (the layout's signed D is +cant in a left turn, −cant in a right one).
    shape : str or None
        The ramps' shape (:data:`CANT_SHAPES` but ``"constant"``); ``None``:
        each ramp follows its transition (:func:`default_shape`).
    entry_ramp, exit_ramp : float or None
        Ramp lengths, m, > 0; ``None``: the length of the transition the ramp
        lies under (required on an arc without transitions).  A ramp reaches
        the arc's cant where the arc begins (SC, PC) and leaves it where the
        arc ends (CS, PT), so a ramp longer than its transition reaches into
        the straight, a shorter one starts inside the transition.
        ``exit_ramp`` defaults to ``entry_ramp`` when only that is given.
    """

    cant: float
    shape: str | None = None
    entry_ramp: float | None = None
    exit_ramp: float | None = None

    def __post_init__(self):
        put = object.__setattr__
        put(self, "cant", finite("cant", self.cant, "m"))
        if self.cant < 0.0:
            raise EasementError(f"cant = {self.cant!r} m must be >= 0: the cant on the arc banks the curve "
                                "whichever way it turns", field="cant", value=self.cant)
        if self.shape is not None and (self.shape == "constant" or self.shape not in CANT_SHAPES):
            raise EasementError(f"shape = {self.shape!r} is not a ramp shape; give one of "
                                f"{', '.join(repr(s) for s in CANT_SHAPES[1:])}", field="shape", value=self.shape)
        for name in ("entry_ramp", "exit_ramp"):
            if getattr(self, name) is not None:
                put(self, name, positive(name, getattr(self, name), "m"))
        if self.exit_ramp is None and self.entry_ramp is not None:
            put(self, "exit_ramp", self.entry_ramp)


def default_shape(element) -> str:
    """The ramp shape under a transition element: its family's law; ``"curvature"`` under the paper's
    polynomial (D proportional to κ); ``"clothoid"`` (linear) under a cubic parabola."""
    family = getattr(element, "family", None)
    if family is None:
        return "curvature"
    return family if family in kernel.RAMP_SHAPES else "clothoid"


def _pi_elements(horizontal, pi: int):
    """(entry transition or None, arc, exit transition or None) of the curve at PI ``pi``, as table rows."""
    rows = [e for e in horizontal.elements if e.pi == pi]
    arcs = [e for e in rows if e.kind == "arc"]
    if len(arcs) != 1:
        raise EasementError(f"pi[{pi}] has no circular arc (a general transition, case e): its cant has no "
                            "value to ramp to; give it cant = 0, or a transition-arc-transition",
                            field=f"pi[{pi}].cant")
    arc = arcs[0]
    entry = next((e for e in rows if e.kind == "transition" and e.end_station <= arc.start_station), None)
    exit_ = next((e for e in rows if e.kind == "transition" and e.start_station >= arc.end_station), None)
    return entry, arc, exit_


def _ramp(pi: int, which: str, transition, length, shape, start: float, end: float, d0: float, d1: float):
    """One ramp as (start, end, D0, D1, shape, follows, field) with its shape and length checked."""
    field = f"pi[{pi}].cant_{'ramp' if which == 'entry' else 'exit_ramp'}"
    if length is None:
        if transition is None:
            raise EasementError(f"pi[{pi}] is an arc without transitions: its cant needs a ramp length "
                                f"({field}, m)", field=field)
        length = transition.length
    under = transition is not None and abs(length - transition.length) <= COINCIDENT
    if shape is None:
        shape = default_shape(transition.geometry) if under else "clothoid"
    if shape == "curvature" and not under:
        raise EasementError(f"pi[{pi}].cant_shape = 'curvature' follows the curvature of the {which} transition, "
                            f"so its ramp has the transition's length; {field} = {length!r} m differs (or there "
                            "is no transition): give a family shape", field=f"pi[{pi}].cant_shape", value=shape)
    start, end = (end - length, end) if which == "entry" else (start, start + length)
    follows = transition.geometry if shape == "curvature" else None
    geometry = transition.geometry if transition is not None else None
    if getattr(getattr(geometry, "spiral", None), "cant_term", 0.0):
        spiral = geometry.spiral
        if not under or spiral.cant != (d0, d1):
            raise EasementError(
                f"pi[{pi}].{which} is a Viennese bend coupled to the cant {spiral.cant!r} m over its own length "
                f"{transition.length!r} m, but its cant ramp runs {d0!r} to {d1!r} m over {length!r} m; the bend "
                "takes its cant from the ramp under it (the same length, the arc's cant)", field=field, value=length)
    return start, end, d0, d1, shape, follows, field


def cant_layout(horizontal, curves, *, rail_distance: float = 1.5, axis: str = "centreline") -> CantLayout:
    r"""The cant layout of a PI alignment: constant on straights (0) and arcs, ramps over the transitions.

    Parameters
    ----------
    horizontal : HorizontalAlignment
        Laid out from PIs (:meth:`~easement.alignment.horizontal.HorizontalAlignment.from_pis`).
    curves : sequence of CurveCant, float or None
        One per PI: a :class:`CurveCant`, a number (the cant on the arc, m,
        ramps by default) or ``None``/0 (no cant).
    rail_distance, axis
        As :class:`CantLayout`'s.

    Each ramp's shape follows the transition under it (:func:`default_shape`:
    linear under a clothoid, Bloss under Bloss, …, D proportional to κ under
    the paper's polynomial) unless :attr:`CurveCant.shape` says otherwise.  A
    Viennese bend coupled to the cant (``centre_of_gravity_height`` > 0) must
    have been laid out with the cant of the ramp under it: the spec
    (:mod:`easement.app.cant_spec`) passes the PI's cant to it; a mismatch is an error.

    Raises
    ------
    EasementError
        Field ``pi[i].cant`` (a bad value, a PI without an arc),
        ``pi[i].cant_ramp`` / ``pi[i].cant_exit_ramp`` (a missing length, a ramp
        overlapping its neighbour or leaving the alignment), ``pi[i].cant_shape``.

    >>> from easement.alignment import PI, HorizontalAlignment, TransitionArcTransitionSpec
    >>> from easement.alignment.specs import FamilyTransitionSpec
    >>> h = HorizontalAlignment.from_pis((0.0, 0.0), [PI(1000.0, 0.0, TransitionArcTransitionSpec(
    ...     1500.0, FamilyTransitionSpec("clothoid", 150.0)))], (2000.0, 300.0))
    >>> layout = cant_layout(h, [0.12])
    >>> [(s.shape, round(s.start_station, 3), round(s.length, 3), s.end_cant) for s in layout.segments]
    [('constant', 0.0, 704.761, 0.0), ('clothoid', 704.761, 150.0, 0.12), ('constant', 854.761, 287.185, 0.12), ('clothoid', 1141.946, 150.0, 0.0), ('constant', 1291.946, 748.792, 0.0)]
    """
    pis = getattr(horizontal, "pis", ())
    curves = list(curves)
    if len(curves) != len(pis):
        raise EasementError(f"curves has {len(curves)} entries for {len(pis)} PIs; give one per PI (None: no cant)",
                            field="cant", value=len(curves))
    ramps = []
    for i, curve in enumerate(curves):
        if curve is None:
            continue
        if not isinstance(curve, CurveCant):
            try:
                curve = CurveCant(curve)
            except EasementError as error:
                raise error.at(f"pi[{i}]") from None
        if curve.cant == 0.0:
            continue
        entry, arc, exit_ = _pi_elements(horizontal, i)
        d = math.copysign(curve.cant, arc.radius)
        ramps.append(_ramp(i, "entry", entry, curve.entry_ramp, curve.shape, arc.start_station, arc.start_station,
                           0.0, d))
        ramps.append(_ramp(i, "exit", exit_, curve.exit_ramp, curve.shape, arc.end_station, arc.end_station, d, 0.0))
    lo, hi = horizontal.start_station, horizontal.end_station
    segments, at, level = [], lo, 0.0
    for start, end, d0, d1, shape, follows, key in ramps:
        if start < at - COINCIDENT or end > hi + COINCIDENT:
            where = "leaves the alignment" if start < lo - COINCIDENT or end > hi + COINCIDENT else \
                "overlaps the ramp or the arc before it"
            raise EasementError(f"{key}: the cant ramp from {format_station(start)} to {format_station(end)} "
                                f"{where} (free from {format_station(at)}); shorten it", field=key,
                                value=end - start)
        if start > at + COINCIDENT:
            segments.append(CantSegment(at, start - at, level, level))
        segments.append(CantSegment(start, end - start, d0, d1, shape, follows=follows))
        at, level = end, d1
    if hi > at + COINCIDENT:
        segments.append(CantSegment(at, hi - at, level, level))
    return CantLayout(tuple(segments), rail_distance, axis)


# ------------------------------------------------------------------ trains and quantities
@dataclass(frozen=True)
class Train:
    """A train of the speed diagram: a name and its speed, constant or a piecewise linear profile v(s).

    Parameters
    ----------
    name : str
        Non-empty (``"fast"``, ``"freight"``).
    speed : float
        m/s, > 0: the speed where ``profile`` is empty, and outside its stations.
    profile : sequence of (station, speed) pairs
        m and m/s (> 0), stations strictly increasing: the speed diagram,
        linear between its points and constant beyond its ends; empty: ``speed`` everywhere.
    """

    name: str
    speed: float
    profile: tuple = ()

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.strip():
            raise EasementError(f"name = {self.name!r} must be a non-empty string", field="name", value=self.name)
        put = object.__setattr__
        put(self, "speed", positive("speed", self.speed, "m/s"))
        if isinstance(self.profile, (str, bytes)) or not isinstance(self.profile, (list, tuple)):
            raise EasementError(f"profile = {self.profile!r} must be a sequence of (station m, speed m/s) pairs",
                                field="profile", value=self.profile)
        points = []
        for i, pair in enumerate(self.profile):
            try:
                station, speed = pair
            except (TypeError, ValueError):
                raise EasementError(f"profile[{i}] = {pair!r} must be a pair (station m, speed m/s)",
                                    field=f"profile[{i}]", value=pair) from None
            station = finite(f"profile[{i}].station", station, "m")
            speed = positive(f"profile[{i}].speed", speed, "m/s")
            if points and station <= points[-1][0]:
                raise EasementError(f"profile[{i}].station = {station!r} m must follow {points[-1][0]!r} m "
                                    "(strictly increasing)", field=f"profile[{i}].station", value=station)
            points.append((station, speed))
        put(self, "profile", tuple(points))

    def speed_at(self, stations) -> np.ndarray:
        """v (m/s) at ``stations`` (m)."""
        s = np.asarray(stations, dtype=float)
        if not self.profile:
            return np.full_like(s, self.speed)
        xs, vs = zip(*self.profile)
        return np.interp(s, xs, vs)

    def speed_gradient(self, stations) -> np.ndarray:
        """dv/ds (1/s) at ``stations``: the slope of the profile's piece (the later one at a point), 0 beyond it."""
        s = np.asarray(stations, dtype=float)
        if len(self.profile) < 2:
            return np.zeros_like(s)
        xs, vs = (np.array(a) for a in zip(*self.profile))
        slopes = np.diff(vs) / np.diff(xs)
        piece = np.searchsorted(xs, s, side="right") - 1
        inside = (piece >= 0) & (piece < slopes.size)
        return np.where(inside, slopes[np.clip(piece, 0, slopes.size - 1)], 0.0)


class CantQuantities(NamedTuple):
    """The cant quantities of a train at stations (arrays of the stations' shape; docs/cant.md).

    ``stations`` m; ``speed`` m/s; ``curvature`` 1/m; ``cant``, ``equilibrium_cant``,
    ``cant_deficiency`` (+ deficiency, − excess) m; ``cant_gradient`` m/m;
    ``lateral_acceleration`` a_q m/s²; ``lateral_acceleration_rate`` da_q/dt m/s³;
    ``cant_rate`` dD/dt m/s; ``cant_deficiency_rate`` dI/dt m/s.
    """

    stations: np.ndarray
    speed: np.ndarray
    curvature: np.ndarray
    cant: np.ndarray
    equilibrium_cant: np.ndarray
    cant_deficiency: np.ndarray
    cant_gradient: np.ndarray
    lateral_acceleration: np.ndarray
    lateral_acceleration_rate: np.ndarray
    cant_rate: np.ndarray
    cant_deficiency_rate: np.ndarray


def cant_quantities(route, stations, train, gravity: float = kernel.GRAVITY) -> CantQuantities:
    """The quantities of :mod:`easement.kernels.cant` along a route with a cant layout, for one train.

    ``route`` is a :class:`~easement.alignment.route.Route` with ``cant``;
    ``train`` a :class:`Train` or a speed (m/s).  At a joint the values are
    those of the element and the cant segment that start there.
    """
    layout = getattr(route, "cant", None)
    if not isinstance(layout, CantLayout):
        raise EasementError(f"route {getattr(route, 'name', route)!r} has no cant layout ([cant] in a spec)",
                            field="cant")
    train = train if isinstance(train, Train) else Train("design", train)
    g = positive("gravity", gravity, "m/s^2")
    s = np.asarray(route.horizontal._stations(stations), dtype=float)
    v, dv = train.speed_at(s), train.speed_gradient(s)
    k = np.asarray(route.horizontal.curvature(s), dtype=float).reshape(s.shape)
    dk = np.asarray(route.horizontal.curvature_rate(s), dtype=float).reshape(s.shape)
    d, dd, b = layout.cant(s), layout.cant_gradient(s), layout.rail_distance
    return CantQuantities(
        s, v, k, d, kernel.equilibrium_cant(v, k, b, g), kernel.cant_deficiency(v, k, d, b, g), dd,
        kernel.lateral_acceleration(v, k, d, b, g), kernel.lateral_acceleration_rate(v, k, dk, dd, b, dv, g),
        kernel.cant_rate(v, dd), kernel.cant_deficiency_rate(v, k, dk, d, dd, b, dv, g))


def rail_lines(route, stations) -> tuple[np.ndarray, np.ndarray]:
    """The left and right rail-head lines, ``(n, 3)`` each: (easting, northing, elevation), m, at ``stations``.

    Plan: :meth:`CantLayout.rail_offsets` off the alignment; elevation: the
    profile's plus :meth:`CantLayout.rail_heights`.  The route needs a profile and a cant layout.
    """
    layout = getattr(route, "cant", None)
    if not isinstance(layout, CantLayout):
        raise EasementError(f"route {getattr(route, 'name', route)!r} has no cant layout ([cant] in a spec)",
                            field="cant")
    s = np.asarray(route.horizontal._stations(stations), dtype=float).reshape(-1)
    z = np.asarray(route.elevation(s), dtype=float).reshape(-1)
    lines = []
    for offset, height in zip(layout.rail_offsets(s), layout.rail_heights(s)):
        plan = np.asarray(route.horizontal.offset_point(s, offset)).reshape(-1, 2)
        lines.append(np.column_stack([plan, z + height]))
    return lines[0], lines[1]


def rail_stations(route, step: float = 1.0) -> np.ndarray:
    """Stations for drawing the rail-head lines (m): at most ``step`` m apart, with every key station of the route
    and every junction of its cant segments (where the ramps start and end), sorted and distinct."""
    step = positive("step", step, "m")
    lo, hi = route.start_station, route.end_station
    regular = np.linspace(lo, hi, max(int(np.ceil((hi - lo) / step)), 1) + 1)
    junctions = [] if route.cant is None else [s.start_station for s in route.cant.segments]
    found = np.unique(np.clip(np.concatenate([regular, [k.station for k in route.key_stations()], junctions]), lo, hi))
    return found[np.concatenate([[True], np.diff(found) > COINCIDENT])]
