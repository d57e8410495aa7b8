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

from dataclasses import dataclass, field

import numpy as np

from ..errors import DomainError, EasementError
from ..kernels import cant as kernel
from ..validate import finite, finite_column, positive
from .stationing import COINCIDENT, format_station

__all__ = ["CANT_SHAPES", "AXES", "CantSegment", "CantLayout"]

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


def _axis(value) -> str:
    if not isinstance(value, str) or value not in AXES:
        raise EasementError(f"axis = {value!r} is not an axis of rotation; give one of "
                            f"{', '.join(repr(a) for a in AXES)}", field="axis", value=value)
    return value


@dataclass(frozen=True, eq=False)
class CantLayout:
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
        segments = tuple(self.segments) if isinstance(self.segments, (list, tuple)) else None
        if not segments:
            raise EasementError(f"segments = {self.segments!r} must be a non-empty sequence of CantSegment",
                                field="segments", value=self.segments)
        for i, seg in enumerate(segments):
            if not isinstance(seg, CantSegment):
                raise EasementError(f"segments[{i}] is a {type(seg).__name__}; give a CantSegment",
                                    field=f"segments[{i}]", value=seg)
            if i and abs(seg.start_station - segments[i - 1].end_station) > COINCIDENT:
                raise EasementError(
                    f"segments[{i}].start_station = {seg.start_station!r} m does not continue segments[{i - 1}], "
                    f"which ends at {segments[i - 1].end_station!r} m; the segments are contiguous, in station order",
                    field=f"segments[{i}].start_station", value=seg.start_station)
        put(self, "segments", segments)
        put(self, "rail_distance", positive("rail_distance", self.rail_distance, "m"))
        put(self, "axis", _axis(self.axis))
        put(self, "_starts", np.array([seg.start_station for seg in segments]))

    @property
    def start_station(self) -> float:
        """Station where the layout starts, m."""
        return self.segments[0].start_station

    @property
    def end_station(self) -> float:
        """Station where the layout ends, m."""
        return self.segments[-1].end_station

    def __repr__(self) -> str:
        return (f"CantLayout({len(self.segments)} segments, {format_station(self.start_station)} to "
                f"{format_station(self.end_station)}, rail_distance={self.rail_distance!r}, axis={self.axis!r})")

    def _stations(self, stations) -> np.ndarray:
        st = finite_column("stations", stations, "m", DomainError)
        lo, hi = self.start_station - COINCIDENT, self.end_station + COINCIDENT
        outside = (st < lo) | (st > hi)
        if np.any(outside):
            i = int(np.argmax(outside.reshape(-1)))
            bad = float(st.reshape(-1)[i])
            raise DomainError(f"stations[{i}] = {bad!r} m lies outside the cant layout, "
                              f"{format_station(self.start_station)} to {format_station(self.end_station)}",
                              field=f"stations[{i}]", value=bad)
        return st

    def _evaluate(self, stations, derivative: int) -> np.ndarray:
        st = self._stations(stations)
        flat = st.reshape(-1)
        index = np.clip(np.searchsorted(self._starts, flat, side="right") - 1, 0, len(self.segments) - 1)
        out = np.empty_like(flat)
        for i in np.unique(index):
            seg = self.segments[i]
            mask = index == i
            local = np.clip(flat[mask] - seg.start_station, 0.0, seg.length)
            out[mask] = seg._evaluate(local, derivative)
        return out.reshape(st.shape)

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
