r"""Horizontal alignment elements in map coordinates: lines, circular arcs, polynomial and family transitions.

Every element is an immutable curve of length :math:`L` (metres) parametrised by
its **local arc length** :math:`s \in [0, L]`, measured in the direction of
travel.  All of them answer the same vectorized questions (a scalar ``s`` runs
through the same code as an array):

=========================== ==================================================
``point(s)``                map points ``(…, 2)``: (easting, northing), m
``direction(s)``            tangent direction, **radians counter-clockwise
                            from east** (+E), continuous along the element
                            (IFC's ``StartDirection`` convention)
``bearing(s)``              tangent bearing, **degrees clockwise from grid
                            north**, in [0, 360)
``curvature(s)``            signed curvature κ = dφ/ds, 1/m, **positive for a
                            left (counter-clockwise) turn**
``curvature_rate(s)``       dκ/ds, 1/m²
``project(points)``         the nearest point of the element to each query
                            point: ``(s, foot, direction)``
=========================== ==================================================

plus ``start_point``/``end_point``, ``start_direction``/``end_direction``,
``start_bearing``/``end_bearing``, ``start_curvature``/``end_curvature`` and
``curvature_range()``.  Bearings β (degrees clockwise from north) and
directions φ (radians counter-clockwise from east) are related by
:math:`\beta = 90° - \varphi` (reduced to [0, 360)).

A :class:`Transition` wraps a :class:`~easement.placement.PlacedCurve`, the
paper's nonparametric polynomial :math:`y(x)` placed on the map.  Its route arc
length maps to the curve's abscissa through
:meth:`~easement.curves.TransitionCurve.x_at_station`.  A placement is a
rotation, so the curve's signed local curvature is the map curvature (left
positive).  With ``reverse=True`` the curve is travelled from its end
:math:`x = \Delta` back to :math:`x = 0` (an exit transition designed, as in
the paper, from the line towards the arc): then :math:`s = \ell - l(x)` with
:math:`\ell` the curve's length and :math:`l(x)` its arc length from
:math:`x = 0`, the direction turns by π, the signed curvature changes sign,
and the curvature rate keeps its sign,

.. math::
   \kappa_{route}(s) = -\kappa(l), \quad
   \frac{d\kappa_{route}}{ds} = -\frac{d\kappa}{dl}\frac{dl}{ds} = \frac{d\kappa}{dl}, \quad l = \ell - s .

:meth:`Transition.forward` gives the same element as a forward transition of
the exactly reversed polynomial (:func:`reversed_curve`), which is what
exporters that write curves in the direction of travel need.

A :class:`FamilyTransition` wraps an :class:`easement.families.Spiral` (a
clothoid, Bloss, Helmert, cosine, sine, Viennese bend or cubic parabola placed
on the map): its arc length is the local arc length, and it answers the same
questions to the family kernel's accuracy; its nearest point is a safeguarded
Newton iteration on s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, NamedTuple

import numpy as np

from .. import analysis, piecewise
from ..conditions import Conditions, EndCondition
from ..curves import TransitionCurve, stack_pieces
from ..errors import DomainError, EasementError
from ..kernels import bernstein
from ..placement import PlacedCurve, Placement
from ..units import bearing_from_direction, direction_from_bearing  # their old home: kept importable from here
from ..validate import finite, finite_column, positive
from ..values import readonly

__all__ = [
    "Element",
    "Line",
    "CircularArc",
    "Transition",
    "FamilyTransition",
    "reversed_curve",
    "share_ends",
    "sharing_ends",
    "bearing_from_direction",
    "direction_from_bearing",
]

#: Samples per polynomial span of a transition for the first guess of the nearest point.
NEAREST_SAMPLES = 16


class _cached:
    """:func:`functools.cached_property` without the lock that Python 3.11 takes on every first access.

    An element's ends are read once each, by the layout, for thousands of
    elements of a long route: the lock was a tenth of the layout's time.  The
    value goes to the instance's ``__dict__`` under the attribute's name, as
    with functools (Python 3.12 dropped the lock too); elements are immutable,
    so two threads computing the same value at once store equal values.
    """

    def __init__(self, func):
        self.func = func
        self.name = func.__name__
        self.__doc__ = func.__doc__

    def __set_name__(self, owner, name):
        self.name = name

    def __get__(self, instance, owner=None):
        if instance is None:
            return self
        value = instance.__dict__[self.name] = self.func(instance)
        return value


def _map_point(name: str, value, field: str) -> np.ndarray:
    try:
        shape = np.shape(value)
    except ValueError:  # ragged
        shape = None
    if shape != (2,):
        raise EasementError(f"{name} = {value!r} must be an (easting, northing) pair in m", field=field, value=value)
    return readonly(finite_column(name, value, "m", field=field))


def _plain_finite(value) -> bool:
    """Whether ``value`` is a finite Python float: what :func:`~easement.validate.finite` returns unchanged."""
    return type(value) is float and -math.inf < value < math.inf


def _plain_positive(value) -> bool:
    """Whether ``value`` is a finite Python float > 0: what :func:`~easement.validate.positive` returns unchanged."""
    return type(value) is float and 0.0 < value < math.inf


def _plain_point(value) -> bool:
    """Whether ``value`` is a float64 array of shape (2,) of finite numbers, which :func:`_map_point` copies as is."""
    return (type(value) is np.ndarray and value.shape == (2,) and value.dtype == np.float64
            and -math.inf < value[0] < math.inf and -math.inf < value[1] < math.inf)


def _points(points) -> np.ndarray:
    p = finite_column("points", points, "m")
    if p.shape[-1:] != (2,):
        raise EasementError(f"points must be finite (easting, northing) pairs of shape (2,) or (m, 2), got shape "
                            f"{p.shape}", field="points", value=points)
    return p


class Element:
    """Interface shared by :class:`Line`, :class:`CircularArc`, :class:`Transition` and :class:`FamilyTransition`.

    Subclasses define :attr:`length` and the ``_point``, ``_direction``,
    ``_curvature``, ``_curvature_rate`` and ``_project`` kernels on validated
    local arc lengths; this class validates ``s`` and derives everything else.
    """

    kind: ClassVar[str] = "element"

    length: float

    # --------------------------------------------------------- validation
    def _local(self, s) -> np.ndarray:
        s = np.asarray(s, dtype=float)
        if not np.all(np.isfinite(s)):
            raise DomainError("s must be finite numbers in metres")
        # A few ulps beyond the end are the end (lengths are computed, and so are stations near them).
        end = self.length + 4.0 * np.spacing(self.length)
        if s.size and (s.min() < 0.0 or s.max() > end):
            bad = s.min() if s.min() < 0.0 else s.max()
            raise DomainError(f"s = {float(bad)!r} m is outside the {self.kind}'s length [0, {self.length!r}] m")
        return np.minimum(s, self.length)

    # ---------------------------------------------------- vectorized API
    def point(self, s) -> np.ndarray:
        """Map points ``(…, 2)`` (easting, northing, m) at local arc lengths ``s`` (m)."""
        return self._point(self._local(s))

    def direction(self, s):
        """Tangent direction in radians counter-clockwise from east at ``s`` (m), continuous along the element."""
        return self._direction(self._local(s))[()]

    def bearing(self, s):
        """Tangent bearing in degrees clockwise from grid north, in [0, 360), at ``s`` (m)."""
        return bearing_from_direction(self.direction(s))

    def curvature(self, s):
        """Signed curvature κ in 1/m at ``s`` (m); positive where the element turns left."""
        return self._curvature(self._local(s))[()]

    def curvature_rate(self, s):
        """dκ/ds in 1/m² at ``s`` (m), along the direction of travel."""
        return self._curvature_rate(self._local(s))[()]

    def project(self, points):
        """Nearest points of the element to map ``points`` ``(…, 2)``.

        Returns
        -------
        s : array, shape ``(…)``
            Local arc length (m) of the nearest point.
        foot : array, shape ``(…, 2)``
            The nearest point (m).
        direction : array, shape ``(…)``
            Tangent direction there (radians counter-clockwise from east).
        """
        p = _points(points)
        shape = p.shape[:-1]
        s, foot, direction = self._project(p.reshape(-1, 2))
        return s.reshape(shape)[()], foot.reshape(shape + (2,)), direction.reshape(shape)[()]

    # ------------------------------------------------------------ ends
    @_cached
    def start_point(self) -> np.ndarray:
        """Map point at s = 0, m."""
        return readonly(self._point(np.array(0.0)))

    @_cached
    def end_point(self) -> np.ndarray:
        """Map point at s = L, m."""
        return readonly(self._point(np.array(self.length)))

    @_cached
    def start_direction(self) -> float:
        """Direction at s = 0, radians counter-clockwise from east."""
        return float(self._direction(np.array(0.0)))

    @_cached
    def end_direction(self) -> float:
        """Direction at s = L, radians counter-clockwise from east (continuous from :attr:`start_direction`)."""
        return float(self._direction(np.array(self.length)))

    @_cached
    def start_bearing(self) -> float:
        """Bearing at s = 0, degrees clockwise from grid north, [0, 360)."""
        return float(bearing_from_direction(self.start_direction))

    @_cached
    def end_bearing(self) -> float:
        """Bearing at s = L, degrees clockwise from grid north, [0, 360)."""
        return float(bearing_from_direction(self.end_direction))

    @_cached
    def start_curvature(self) -> float:
        """Signed curvature at s = 0, 1/m."""
        return float(self._curvature(np.array(0.0)))

    @_cached
    def end_curvature(self) -> float:
        """Signed curvature at s = L, 1/m."""
        return float(self._curvature(np.array(self.length)))

    @_cached
    def start_curvature_rate(self) -> float:
        """dκ/ds at s = 0, 1/m²."""
        return float(self._curvature_rate(np.array(0.0)))

    @_cached
    def end_curvature_rate(self) -> float:
        """dκ/ds at s = L, 1/m²."""
        return float(self._curvature_rate(np.array(self.length)))

    def curvature_range(self) -> tuple[float, float]:
        """``(min κ, max κ)`` over the element, 1/m (signed)."""
        k = np.array([self.start_curvature, self.end_curvature])
        return float(k.min()), float(k.max())


@dataclass(frozen=True, eq=False)
class Line(Element):
    """A straight line from ``start`` in ``direction`` (radians counter-clockwise from east), ``length`` m long.

    >>> line = Line((100.0, 200.0), 0.0, 50.0)
    >>> line.end_point.tolist(), line.end_bearing
    ([150.0, 200.0], 90.0)
    """

    kind: ClassVar[str] = "line"

    start: np.ndarray
    direction_rad: float
    length: float

    def __post_init__(self):
        if _plain_point(self.start) and _plain_finite(self.direction_rad) and _plain_positive(self.length):
            object.__setattr__(self, "start", readonly(self.start))  # what the checks below return for these
            return
        object.__setattr__(self, "start", _map_point("line start", self.start, "start"))
        object.__setattr__(self, "direction_rad",
                           finite("line direction", self.direction_rad, "radians", field="direction_rad"))
        object.__setattr__(self, "length", positive("line length", self.length, "m", field="length"))

    # The ends in Python floats: the same IEEE operations as _point and _direction on 0-d arrays, without them.
    @_cached
    def start_point(self) -> np.ndarray:
        """Map point at s = 0, m."""
        return self._point_at(0.0)

    @_cached
    def end_point(self) -> np.ndarray:
        """Map point at s = L, m."""
        return self._point_at(self.length)

    def _point_at(self, s: float) -> np.ndarray:
        (ux, uy), (x, y) = self._unit.tolist(), self.start.tolist()
        return readonly([x + s * ux, y + s * uy])

    start_direction = end_direction = property(lambda self: self.direction_rad,
                                               doc="Direction at either end (the line's), radians from east.")
    start_curvature = end_curvature = start_curvature_rate = end_curvature_rate = 0.0

    @_cached
    def _unit(self) -> np.ndarray:
        return np.array([math.cos(self.direction_rad), math.sin(self.direction_rad)])

    def _point(self, s):
        return self.start + s[..., None] * self._unit

    def _direction(self, s):
        return np.full(s.shape, self.direction_rad)

    def _curvature(self, s):
        return np.zeros(s.shape)

    def _curvature_rate(self, s):
        return np.zeros(s.shape)

    def _project(self, p):
        s = np.clip((p - self.start) @ self._unit, 0.0, self.length)
        return s, self._point(s), self._direction(s)


@dataclass(frozen=True, eq=False)
class CircularArc(Element):
    r"""A circular arc from ``start`` in ``direction`` (radians counter-clockwise from east).

    ``curvature`` is signed (1/m, positive: turning left); ``length`` is the arc
    length, m.  Points use the chord form, accurate for any radius:

    .. math::
       P(s) = P_0 + \frac{2}{\kappa}\sin\frac{\kappa s}{2}
              \left(\cos(\varphi_0 + \tfrac{\kappa s}{2}),\ \sin(\varphi_0 + \tfrac{\kappa s}{2})\right).

    >>> arc = CircularArc((0.0, 0.0), 0.0, 1 / 100.0, 100 * np.pi)   # a left half circle
    >>> arc.end_point.round(9).tolist(), round(arc.end_bearing, 9)
    ([0.0, 200.0], 270.0)
    """

    kind: ClassVar[str] = "arc"

    start: np.ndarray
    direction_rad: float
    curvature_per_m: float
    length: float

    def __post_init__(self):
        k, length = self.curvature_per_m, self.length
        if _plain_point(self.start) and _plain_finite(self.direction_rad) and _plain_finite(k) and k != 0.0 \
                and _plain_positive(length):  # what the checks below return for these: a copy of start, the floats
            object.__setattr__(self, "start", readonly(self.start))
        else:
            object.__setattr__(self, "start", _map_point("arc start", self.start, "start"))
            object.__setattr__(self, "direction_rad",
                               finite("arc direction", self.direction_rad, "radians", field="direction_rad"))
            k = finite("arc curvature", k, "1/m", field="curvature_per_m")
            if k == 0.0:
                raise EasementError("arc curvature = 0 1/m is a straight line; an arc needs a non-zero signed "
                                    "curvature")
            object.__setattr__(self, "curvature_per_m", k)
            length = positive("arc length", length, "m", field="length")
        if abs(k) * length > 2.0 * math.pi:
            raise EasementError(
                f"arc length = {length!r} m turns {math.degrees(abs(k) * length):.6g} degrees at radius "
                f"{1 / abs(k):.6g} m; an arc turns at most 360 degrees"
            )
        object.__setattr__(self, "length", length)

    @property
    def radius(self) -> float:
        """Signed radius 1/κ, m (positive: turning left)."""
        return 1.0 / self.curvature_per_m

    @property
    def center(self) -> np.ndarray:
        """Centre of the circle, m."""
        phi = self.direction_rad
        return readonly(self.start + self.radius * np.array([-math.sin(phi), math.cos(phi)]))

    # The ends' directions and curvatures in Python floats: the same IEEE operations as _direction and _curvature.
    @_cached
    def start_direction(self) -> float:
        """Direction at s = 0, radians counter-clockwise from east."""
        return self.direction_rad + self.curvature_per_m * 0.0

    @_cached
    def end_direction(self) -> float:
        """Direction at s = L, radians counter-clockwise from east (continuous from :attr:`start_direction`)."""
        return self.direction_rad + self.curvature_per_m * self.length

    start_curvature = end_curvature = property(lambda self: self.curvature_per_m,
                                               doc="Signed curvature at either end (the arc's), 1/m.")
    start_curvature_rate = end_curvature_rate = 0.0

    def _point(self, s):
        k = self.curvature_per_m
        half = 0.5 * k * s
        chord = 2.0 * np.sin(half) / k
        angle = self.direction_rad + half
        return self.start + chord[..., None] * np.stack([np.cos(angle), np.sin(angle)], axis=-1)

    def _direction(self, s):
        return self.direction_rad + self.curvature_per_m * s

    def _curvature(self, s):
        return np.full(s.shape, self.curvature_per_m)

    def _curvature_rate(self, s):
        return np.zeros(s.shape)

    def _project(self, p):
        k = self.curvature_per_m
        sign = 1.0 if k > 0 else -1.0
        v = p - self.center
        # Angle of the radius to the start, and of each point, seen from the centre;
        # δ is how far each point lies around the circle in the direction of travel.
        start_angle = self.direction_rad - sign * 0.5 * math.pi
        delta = np.mod(sign * (np.arctan2(v[:, 1], v[:, 0]) - start_angle), 2.0 * math.pi)
        sweep = abs(k) * self.length
        inside = delta <= sweep
        # Off the arc: the end with the smaller angular separation is nearest.
        to_end = delta - sweep
        to_start = 2.0 * math.pi - delta
        s = np.where(inside, delta / abs(k), np.where(to_end < to_start, self.length, 0.0))
        s = np.clip(s, 0.0, self.length)
        return s, self._point(s), self._direction(s)


def reversed_curve(curve: TransitionCurve) -> TransitionCurve:
    r"""The same curve travelled from its end to its start, as a nonparametric curve of the same form.

    In the frame turned by 180° about the old end point, :math:`x' = \Delta - x`,
    :math:`y' = y(\Delta) - y`, the curve is the graph
    :math:`y'(x') = y(\Delta) - y(\Delta - x')`: the same polynomial spline with
    knots :math:`1 - t` reversed and ordinates :math:`y_n - y_{N-k}` (exact; the
    B-spline basis sums to one).  Its start is the origin.  Tangent angles keep
    their values at corresponding points, the signed curvature changes sign and
    dκ/dl keeps its sign.  The ``conditions`` are reversed to match
    (ends swapped, start position 0, end position given only if both were),
    so designing from them gives this curve again.

    >>> from easement import preset, EndCondition, design
    >>> c = design(preset("a", 100.0, EndCondition(angle=-14.0), EndCondition(curvature=1 / 200)))
    >>> r = reversed_curve(c)
    >>> round(float(r.curvature(0.0)), 12), round(float(r.angle(100.0)), 9)
    (-0.005, -14.0)
    """
    if not isinstance(curve, TransitionCurve):
        raise EasementError(f"curve is a {type(curve).__name__}, not a TransitionCurve")
    end_y = float(curve.ordinates[-1])
    conditions = None
    old = curve.conditions
    if isinstance(old, Conditions):
        both = old.start.y is not None and old.end.y is not None

        def turned(c: EndCondition, y) -> EndCondition:
            return EndCondition(
                y=y,
                angle=c.angle,
                curvature=None if c.curvature is None else (-c.curvature if c.curvature else 0.0),
                curvature_rate=c.curvature_rate,
            )

        conditions = Conditions(
            old.delta,
            turned(old.end, 0.0),
            turned(old.start, (old.end.y - old.start.y) if both else None),
        )
    return TransitionCurve(
        form=curve.form,
        degree=curve.degree,
        delta=curve.delta,
        knots=1.0 - curve.knots[::-1],
        ordinates=end_y - curve.ordinates[::-1],
        conditions=conditions,
    )


class _LocalEnds(NamedTuple):
    """The ends of a transition element (start, end in the order of travel) in its curve's local frame.

    ``points`` ``(2, 2)`` (m), ``derivatives`` ``(d1, d2, d3)`` (each ``(2,)``,
    d^j y/dx^j), ``theta`` the local tangent angles (rad), ``curvature`` the
    signed curvatures in the direction of travel (1/m) and ``curvature_rate``
    dκ/ds (1/m²): everything about an end but the placement.
    """

    points: np.ndarray
    derivatives: tuple
    theta: tuple
    curvature: tuple
    curvature_rate: tuple

    @classmethod
    def of(cls, curve: TransitionCurve, reverse: bool) -> "_LocalEnds":
        x = _end_abscissae(curve, reverse)
        return cls._from(x, *(np.asarray(curve.derivative(x, j), dtype=float) for j in (0, 1, 2, 3)), reverse)

    @classmethod
    def many(cls, pairs) -> list:
        """:meth:`of` every ``(curve, reverse)`` in ``pairs``: one evaluation per derivative order and group of
        curves of one degree and span count (:func:`easement.piecewise.evaluate` on their stacked stores, bit for
        bit each curve's own :meth:`~easement.curves.TransitionCurve.derivative`)."""
        pairs = list(pairs)
        out: list = [None] * len(pairs)
        groups: dict = {}
        for i, (curve, _) in enumerate(pairs):
            groups.setdefault((curve.degree, curve.breakpoints.size), []).append(i)
        for members in groups.values():
            pieces = stack_pieces([pairs[i][0] for i in members])
            x = np.concatenate([_end_abscissae(*pairs[i]) for i in members])
            rows = np.repeat(np.arange(len(members)), 2)
            d = [piecewise.evaluate(pieces, rows, x, j).reshape(-1, 2) for j in (0, 1, 2, 3)]
            for row, i in enumerate(members):
                out[i] = cls._from(x[2 * row:2 * row + 2], *(v[row].copy() for v in d), pairs[i][1])
        return out

    @classmethod
    def _from(cls, x, y, d1, d2, d3, reverse: bool) -> "_LocalEnds":
        d = (readonly(d1), readonly(d2), readonly(d3))
        theta = (np.arctan(d1[:1])[0], np.arctan(d1[1:])[0])
        kappa = [float(analysis.curvature(d1[i:i + 1], d2[i:i + 1])[0]) for i in (0, 1)]
        rate = tuple(float(analysis.curvature_rate(*(v[i:i + 1] for v in d))[0]) for i in (0, 1))
        return cls(readonly(np.stack([x, y], axis=-1)), d, theta, tuple(-k if reverse else k for k in kappa), rate)


def _end_abscissae(curve: TransitionCurve, reverse: bool) -> np.ndarray:
    """x at the start and the end of a transition element, in the order of travel."""
    return np.array([curve.delta, 0.0]) if reverse else np.array([0.0, curve.delta])


def share_ends(memo: dict, pairs) -> None:
    """Find the ends of many transition curves at once, for :func:`sharing_ends` to hand to their elements.

    Parameters
    ----------
    memo : dict
        What :func:`sharing_ends` reads: one entry per curve and direction,
        ``(id(curve), reverse) -> (curve, ends)`` (the curve is kept, so that
        its id is not reused while the memo lives).  Entries it holds already are kept.
    pairs : iterable of (TransitionCurve, bool)
        The curves and directions (``reverse``, as :class:`Transition`'s) of the
        elements to come.  Their ends in the curve's frame (the points, the
        derivatives, the tangent angles, the curvatures and their rates at the
        start and the end in the order of travel) are found in one
        evaluation per derivative order and group of curves of one degree and
        span count (:func:`easement.piecewise.evaluate` on their stacked
        stores, :func:`easement.curves.stack_pieces`): bit for bit what each
        element finds alone.

    >>> from easement import EndCondition, design, preset
    >>> from easement.placement import PlacedCurve, Placement
    >>> curve = design(preset("a", 80.0, EndCondition(angle=-4.0), EndCondition(curvature=1 / 500)))
    >>> memo = {}
    >>> share_ends(memo, [(curve, False), (curve, True), (curve, False)])
    >>> sorted(reverse for _, reverse in memo)
    [False, True]
    >>> placed = PlacedCurve(curve, Placement(0.0, 0.0, 90.0))
    >>> element = sharing_ends(Transition(placed, False), memo)
    >>> element.end_point.tolist() == Transition(placed, False).end_point.tolist()
    True
    """
    todo = list({(id(c), r): (c, r) for c, r in pairs if (id(c), r) not in memo}.values())
    for (curve, reverse), local in zip(todo, _LocalEnds.many(todo)):
        memo[(id(curve), reverse)] = (curve, local)


def sharing_ends(element: "Transition", memo: dict) -> "Transition":
    """``element``, with the ends of its curve in the curve's frame taken from ``memo``, or put there.

    A route's layout places each designed transition many times (its trials,
    each PI's entry and exit) and finds the curve's ends once per direction:
    the first element of a curve and direction computes them and leaves them
    in ``memo`` (keyed as :func:`share_ends` keys it, which finds those of
    many curves at once), every later one takes them.  The element's end
    points, directions, curvatures and rates (its placement maps them) are
    those it computes alone.  Returns the same ``element``.
    """
    key = (id(element.curve), element.reverse)
    if key not in memo:
        memo[key] = (element.curve, element._local_ends)  # the curve kept alive, so that its id is not reused
    else:
        element.__dict__["_local_ends"] = memo[key][1]  # where cached_property keeps its value
    return element


@dataclass(frozen=True, eq=False)
class Transition(Element):
    r"""A placed polynomial transition (the paper's curve) as an alignment element.

    Parameters
    ----------
    placed : PlacedCurve
        The curve :math:`y(x)`, :math:`x \in [0, \Delta]`, and its placement.
    reverse : bool
        ``False``: travelled from x = 0 to x = Δ; ``True``: from x = Δ back to
        x = 0 (see the module notes for the signs).

    The local arc length is :math:`s = l(x)` (forward) or :math:`s = \ell - l(x)`
    (reverse), :math:`l` the curve's arc length from x = 0
    (:meth:`~easement.curves.TransitionCurve.station`), :math:`\ell` its length.
    """

    kind: ClassVar[str] = "transition"

    placed: PlacedCurve
    reverse: bool = False

    def __post_init__(self):
        if not isinstance(self.placed, PlacedCurve):
            raise EasementError(f"placed is a {type(self.placed).__name__}, not a PlacedCurve")
        if not isinstance(self.reverse, bool):
            raise EasementError(f"reverse = {self.reverse!r} must be True or False")

    @property
    def curve(self) -> TransitionCurve:
        """The wrapped curve in its local frame."""
        return self.placed.curve

    @_cached
    def length(self) -> float:  # type: ignore[override]
        """Arc length of the curve, m."""
        return self.curve.length()

    @_cached
    def _frame_direction(self) -> float:
        """Direction of travel at a zero local tangent angle (radians counter-clockwise from east), in (−π, π].

        Local +x on the map (from the placement's rotation), turned by π when reversed.
        """
        ax = self.placed.placement.axes[0]
        if self.reverse:
            ax = -ax
        return math.atan2(ax[1], ax[0])

    @_cached
    def _local_ends(self) -> _LocalEnds:
        """What the ends of the element are in the curve's local frame (:class:`_LocalEnds`): the same for every
        element of this curve and direction, so that a layout computes it once (:func:`sharing_ends`)."""
        return _LocalEnds.of(self.curve, self.reverse)

    @_cached
    def _ends(self) -> tuple:
        """``(points, d1, d2, d3)`` at the element's start and end (in the order of travel), from one
        evaluation per derivative order of the curve at x = 0 and x = Δ (a joint needs all of them)."""
        local = self._local_ends
        return (self.placed.placement.to_map(local.points),) + local.derivatives

    @_cached
    def start_point(self) -> np.ndarray:
        """Map point at s = 0, m."""
        return readonly(self._ends[0][0])

    @_cached
    def end_point(self) -> np.ndarray:
        """Map point at s = L, m."""
        return readonly(self._ends[0][1])

    @_cached
    def start_direction(self) -> float:
        """Direction at s = 0, radians counter-clockwise from east."""
        return float(self._frame_direction + self._local_ends.theta[0])

    @_cached
    def end_direction(self) -> float:
        """Direction at s = L, radians counter-clockwise from east (continuous from :attr:`start_direction`)."""
        return float(self._frame_direction + self._local_ends.theta[1])

    @_cached
    def start_curvature(self) -> float:
        """Signed curvature at s = 0, 1/m."""
        return self._local_ends.curvature[0]

    @_cached
    def end_curvature(self) -> float:
        """Signed curvature at s = L, 1/m."""
        return self._local_ends.curvature[1]

    @_cached
    def start_curvature_rate(self) -> float:
        """dκ/ds at s = 0, 1/m² (the end spans of the curve: no knot at its ends)."""
        return self._local_ends.curvature_rate[0]

    @_cached
    def end_curvature_rate(self) -> float:
        """dκ/ds at s = L, 1/m²."""
        return self._local_ends.curvature_rate[1]

    def _abscissa(self, s: np.ndarray) -> np.ndarray:
        """x at the validated local arc lengths ``s``; the last call's ``(s, x)`` is kept and reused for the same s.

        A table asks an element for its points, bearings and curvatures at the
        same stations one after another (:meth:`HorizontalAlignment.setting_out`,
        the CSV export): the inversion of the arc length is then done once,
        not three times, with the same x.  The memo is one tuple, replaced
        whole, so that threads sharing the element never see half of one.
        """
        key = s.tobytes()
        last = self.__dict__.get("_last_abscissa")
        if last is not None and last[0] == key and last[1].shape == s.shape:
            return last[1].copy()
        x = self._abscissa_of(s)
        self.__dict__["_last_abscissa"] = (key, readonly(x))
        return x

    def _abscissa_of(self, s: np.ndarray) -> np.ndarray:
        curve = self.curve
        arc = self.length - s if self.reverse else s
        arc = np.clip(arc, 0.0, self.length)
        # The ends are exact, without the iteration's tolerance (and without iterating).
        x = np.where(arc == 0.0, 0.0, np.where(arc == self.length, curve.delta, np.nan))
        inner = np.isnan(x)
        if inner.any():
            x[inner] = curve.x_at_station(arc[inner])
        return x

    def abscissa(self, s):
        """Local abscissa x (m) of the wrapped curve at local arc length ``s`` (m)."""
        return self._abscissa(self._local(s))[()]

    def _point(self, s):
        return self.placed.point(self._abscissa(s))

    def _direction(self, s):
        theta = np.asarray(self.curve.theta(self._abscissa(s)), dtype=float).reshape(s.shape)
        return self._frame_direction + theta

    def _curvature(self, s):
        k = np.asarray(self.curve.curvature(self._abscissa(s)), dtype=float).reshape(s.shape)
        return -k if self.reverse else k

    def _curvature_rate(self, s):
        x = self._abscissa(s)
        # At an interior knot the rate of a cubic spline jumps; take the span after
        # the point in the direction of travel.
        if self.reverse:
            rate = self._rate_left(x)
        else:
            rate = np.asarray(self.curve.curvature_rate(x), dtype=float).reshape(s.shape)
        return rate

    def _rate_left(self, x):
        """dκ/dl at x, with the span to the left (towards x = 0) at interior knots."""
        curve = self.curve
        out = np.asarray(curve.curvature_rate(x), dtype=float).reshape(x.shape)
        for seg in curve.segments()[:-1]:
            on_knot = x == seg.x_end
            if on_knot.any():
                # The left span's polynomial at its right end (u = 1): d^j y/dx^j = (d^j b/du^j)(1) / w^j.
                w = seg.x_end - seg.x_start
                d = [bernstein.derivative(seg.ordinates, j)[-1] / w**j for j in (1, 2, 3)]
                out = np.where(on_knot, analysis.curvature_rate(*d), out)
        return out

    def forward(self) -> Transition:
        """The same element as a forward transition (``reverse=False``) of the exactly reversed curve.

        Points, directions, curvatures and rates agree at every s (up to rounding);
        the placement's origin is the element's start point and its bearing is the
        old one turned by 180°.
        """
        if not self.reverse:
            return self
        old = self.placed.placement
        end = self.placed.point(self.curve.delta)
        placement = Placement(float(end[0]), float(end[1]), math.fmod(old.bearing + 180.0, 360.0))
        return Transition(PlacedCurve(reversed_curve(self.curve), placement, self.placed.name), False)

    def curvature_range(self) -> tuple[float, float]:
        """``(min κ, max κ)`` over the element, 1/m: the ends and the curve's interior extrema."""
        x = [0.0, self.curve.delta] + [e.x for e in self.curve.curvature_extrema()]
        k = np.asarray(self.curve.curvature(np.array(x)), dtype=float)
        if self.reverse:
            k = -k
        return float(k.min()), float(k.max())

    def _project(self, p):
        curve = self.curve
        q = self.placed.placement.to_local(p)
        qx, qy = q[:, 0], q[:, 1]
        breaks = np.asarray(curve.breakpoints, dtype=float)
        grid = np.concatenate(
            [np.linspace(a, b, NEAREST_SAMPLES, endpoint=False) for a, b in zip(breaks[:-1], breaks[1:], strict=True)]
            + [[curve.delta]]
        )
        gy = np.asarray(curve.y(grid), dtype=float)
        d2 = (grid[None, :] - qx[:, None]) ** 2 + (gy[None, :] - qy[:, None]) ** 2
        k = np.argmin(d2, axis=1)
        x0 = grid[k]
        x = _nearest_abscissa(curve, qx, qy, grid[np.maximum(k - 1, 0)], grid[np.minimum(k + 1, grid.size - 1)], x0)
        # Never worse than the best sample.
        dist = np.hypot(x - qx, np.asarray(curve.y(x)) - qy)
        x = np.where(dist <= np.sqrt(d2[np.arange(k.size), k]), x, x0)
        arc = np.asarray(curve.station(x), dtype=float).reshape(x.shape)
        s = np.clip(self.length - arc if self.reverse else arc, 0.0, self.length)
        foot = self.placed.point(x)
        theta = np.asarray(curve.theta(x), dtype=float).reshape(x.shape)
        direction = self._frame_direction + theta
        return s, foot, direction


def _nearest_abscissa(curve: TransitionCurve, qx, qy, a, b, x, max_iter: int = 60) -> np.ndarray:
    r"""Local minimum of the squared distance from (qx, qy) to the graph on [a, b], near x.

    Safeguarded Newton on the stationarity condition
    :math:`g(x) = (x - q_x) + (y(x) - q_y)\,y'(x) = 0`, with
    :math:`g' = 1 + y'^2 + (y - q_y)\,y''`; a step that leaves the bracket on
    which g changes sign (or a non-positive g') is replaced by bisection.
    Where g does not change sign on [a, b] the minimum is at the end where
    g pushes it, which is then returned.
    """
    def g(t):
        d0, d1 = curve.derivative(t, 0), curve.derivative(t, 1)
        return (t - qx) + (d0 - qy) * d1

    ga, gb = g(a), g(b)
    x = np.where(ga >= 0, a, np.where(gb <= 0, b, x))
    fixed = (ga >= 0) | (gb <= 0)
    lo, hi = a.copy(), b.copy()
    tol = 1e-13 * curve.delta
    for _ in range(max_iter):
        d0, d1, d2 = (curve.derivative(x, j) for j in (0, 1, 2))
        gx = (x - qx) + (d0 - qy) * d1
        dg = 1.0 + d1 * d1 + (d0 - qy) * d2
        lo = np.where(gx < 0, x, lo)
        hi = np.where(gx > 0, x, hi)
        step = np.divide(gx, dg, out=np.zeros_like(gx), where=dg > 0)
        new = x - step
        bad = (dg <= 0) | (new < lo) | (new > hi)
        new = np.where(bad, 0.5 * (lo + hi), new)
        new = np.where(fixed, x, new)
        done = np.abs(new - x) <= tol
        x = new
        if np.all(done):
            break
    return np.clip(x, 0.0, curve.delta)


# ------------------------------------------------------------ transition families
def _viennese_fourth(t: np.ndarray) -> np.ndarray:
    r"""f''''(t) of the Viennese bend's power law: :math:`840\,(1 - 2t)(1 - 10\,t(1 - t))`.

    The derivative of :math:`f''' = 840\,w(1 - 5w)`, :math:`w = t(1 - t)`
    (:func:`easement.kernels.spiral.law` gives f up to f'''); it places the
    extrema of dκ/ds when the cant term couples the curvature to the cant.
    """
    return 840.0 * (1.0 - 2.0 * t) * (1.0 - 10.0 * t * (1.0 - t))


#: Samples of a family transition for the first guess of the nearest point: this many, plus one per degree turned.
FAMILY_NEAREST_SAMPLES = 64


@dataclass(frozen=True, eq=False)
class FamilyTransition(Element):
    r"""A transition of any family (:data:`easement.families.FAMILIES`) as an alignment element.

    Parameters
    ----------
    spiral : easement.families.Spiral
        The placed transition: family, length, end curvatures, start point and
        bearing (and the Viennese bend's cant).  Its arc length is the element's
        local arc length s, in the direction of travel; its curvature (left
        positive) the element's.

    Points, directions, curvatures and rates are the spiral's
    (:mod:`easement.kernels.spiral`: Fresnel integrals for the clothoid, a
    bounded Gauss–Legendre quadrature for the other curvature laws, closed forms
    for the cubic parabolas), so the element has the family kernel's accuracy
    (:meth:`easement.families.Spiral.quadrature_bound`).

    >>> from easement.families import Spiral
    >>> e = FamilyTransition(Spiral("clothoid", 100.0, 0.0, 1 / 300, start=(0.0, 0.0), start_bearing=90.0))
    >>> e.end_point.round(6).tolist(), round(e.end_curvature * 300, 12), e.family
    ([99.722579, 5.544542], 1.0, 'clothoid')
    >>> s, foot, _ = e.project([[50.0, 10.0]])
    >>> round(float(s[0]), 6)
    50.402558
    """

    kind: ClassVar[str] = "transition"

    spiral: object  # easement.families.Spiral (imported lazily: families imports nothing from here)

    def __post_init__(self):
        from ..families import Spiral

        if not isinstance(self.spiral, Spiral):
            raise EasementError(f"spiral is a {type(self.spiral).__name__}, not an easement.families.Spiral",
                                field="spiral")

    # ------------------------------------------------------------ basics
    @property
    def family(self) -> str:
        """The family's name (a key of :data:`easement.families.FAMILIES`)."""
        return self.spiral.family

    @property
    def length(self) -> float:  # type: ignore[override]
        """Arc length, m."""
        return self.spiral.length

    def refusal(self, index: int, format_label: str) -> EasementError:
        """The error of an exporter that cannot write this family exactly yet: it names ``element[index]``."""
        return EasementError(
            f"element[{index}] is a {self.family} transition, which the {format_label} export cannot write exactly "
            f"yet (it writes lines, arcs and the paper's polynomial transitions); export the setting-out CSV, or "
            f"use family \"polynomial\"", field=f"element[{index}]", value=self.family)

    # ------------------------------------------------------------ kernels
    def _point(self, s):
        return self.spiral.position(s)

    def _direction(self, s):
        return np.asarray(self.spiral.direction(s), dtype=float).reshape(s.shape)

    def _curvature(self, s):
        return np.asarray(self.spiral.curvature(s), dtype=float).reshape(s.shape)

    def _curvature_rate(self, s):
        return np.asarray(self.spiral.curvature_rate(s), dtype=float).reshape(s.shape)

    # ------------------------------------------------------------ extremes
    def _stationary(self, slope, hints=()) -> np.ndarray:
        """Interior arc lengths (m) where the vectorised ``slope(s)`` changes sign (to adjacent doubles)."""
        roots, _ = analysis.sign_change_roots(slope, 0.0, self.length, hints, 64)
        return roots

    def _rate_slope(self, s):
        r"""A positive multiple of d²κ/ds² at ``s``: :math:`\Delta\kappa f''(t) - (c/L^2) f''''(t)`."""
        sp = self.spiral
        t = np.asarray(s, dtype=float) / sp.length
        out = (sp.end_curvature - sp.start_curvature) * sp.law.law(t, 2)
        if sp.cant_term:
            out = out - sp.cant_term / sp.length**2 * _viennese_fourth(t)
        return out

    def max_abs_curvature(self) -> tuple[float, float]:
        """``(s, κ)``: where |κ| is largest on the element and the signed κ there (m, 1/m).

        The ends and the interior zeros of dκ/ds (where the Viennese bend's cant
        term bends the curvature past its ends, or a cubic parabola's peaks).
        """
        s = self._curvature_candidates
        k = self._curvature(s)
        i = int(np.argmax(np.abs(k)))
        return float(s[i]), float(k[i])

    @_cached
    def _curvature_candidates(self) -> np.ndarray:
        """Where κ may be extreme: the ends and the interior zeros of dκ/ds (found once)."""
        return readonly(np.concatenate([[0.0, self.length], self._stationary(self._curvature_rate)]))

    def max_abs_curvature_rate(self) -> tuple[float, float]:
        r"""``(s, dκ/ds)``: where |dκ/ds| is largest and its signed value there (m, 1/m²).

        From the analytic law: for a curvature law the ends and the sign changes
        of d²κ/ds² ∝ Δκ f''(t) − (c/L²) f''''(t) (for every law without the cant
        term the middle, t = ½; Helmert's f'' jumps there), found by
        :func:`easement.analysis.sign_change_roots`; for a cubic parabola
        :math:`d\kappa/dl = 6a(1 - 45a^2x^4)/(1 + 9a^2x^4)^3` decreases from its
        start, so its ends.
        """
        s = self._rate_candidates
        rate = self._curvature_rate(s)
        i = int(np.argmax(np.abs(rate)))
        return float(s[i]), float(rate[i])

    @_cached
    def _rate_candidates(self) -> np.ndarray:
        """Where dκ/ds may be extreme (found once; see :meth:`max_abs_curvature_rate`)."""
        from ..families import GraphLaw

        candidates = [0.0, self.length]
        if not isinstance(self.spiral.law, GraphLaw):
            candidates += list(self._stationary(self._rate_slope, [0.5 * self.length]))
        return readonly(np.array(candidates))

    def curvature_range(self) -> tuple[float, float]:
        """``(min κ, max κ)`` over the element, 1/m: the ends and the interior zeros of dκ/ds."""
        s = self._curvature_candidates
        k = self._curvature(s)
        return float(k.min()), float(k.max())

    # ------------------------------------------------------------ nearest point
    def _project(self, p):
        length = self.length
        turned = abs(self.end_direction - self.start_direction)
        count = FAMILY_NEAREST_SAMPLES + int(math.ceil(math.degrees(turned)))
        grid = np.linspace(0.0, length, count + 1)
        gp = self._point(grid)
        d2 = ((gp[None, :, :] - p[:, None, :]) ** 2).sum(axis=-1)
        k = np.argmin(d2, axis=1)
        s0 = grid[k]
        lo = grid[np.maximum(k - 1, 0)]
        hi = grid[np.minimum(k + 1, count)]
        s = _nearest_arc(self, p, lo, hi, s0)
        foot = self._point(s)
        # Never worse than the best sample.
        better = ((foot - p) ** 2).sum(axis=-1) <= d2[np.arange(k.size), k]
        s = np.where(better, s, s0)
        return s, self._point(s), self._direction(s)


def _nearest_arc(element: FamilyTransition, p: np.ndarray, a, b, s, max_iter: int = 60) -> np.ndarray:
    r"""Local minimum of the squared distance from the points ``p`` to the element on [a, b], near s.

    Safeguarded Newton on the stationarity condition
    :math:`g(s) = (P(s) - q)\cdot T(s) = 0`, with
    :math:`g'(s) = 1 + \kappa(s)\,(P(s) - q)\cdot N(s)` (T the unit tangent,
    N the left normal); a step that leaves the bracket on which g changes sign
    (or a non-positive g') is replaced by bisection.  Where g does not change
    sign on [a, b] the minimum is at the end where g pushes it.
    """
    def g_and_slope(t):
        d = element._point(t) - p
        phi = element._direction(t)
        c, n = np.cos(phi), np.sin(phi)
        along = d[:, 0] * c + d[:, 1] * n
        across = -d[:, 0] * n + d[:, 1] * c
        return along, 1.0 + element._curvature(t) * across

    ga, _ = g_and_slope(a)
    gb, _ = g_and_slope(b)
    fixed = (ga >= 0) | (gb <= 0)
    s = np.where(ga >= 0, a, np.where(gb <= 0, b, s))
    lo, hi = a.copy(), b.copy()
    tol = 1e-13 * element.length
    for _ in range(max_iter):
        gs, dg = g_and_slope(s)
        lo = np.where(gs < 0, s, lo)
        hi = np.where(gs > 0, s, hi)
        step = np.divide(gs, dg, out=np.zeros_like(gs), where=dg > 0)
        new = s - step
        bad = (dg <= 0) | (new < lo) | (new > hi)
        new = np.where(bad, 0.5 * (lo + hi), new)
        new = np.where(fixed, s, new)
        done = np.abs(new - s) <= tol
        s = new
        if np.all(done):
            break
    return np.clip(s, 0.0, element.length)
