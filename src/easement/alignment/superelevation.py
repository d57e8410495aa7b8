r"""Road superelevation: the cross slope of the carriageway along the stations.

A :class:`SuperelevationLayout` is a contiguous run of
:class:`SuperelevationSegment` s, each ramping the slope of the left and of
the right half of the carriageway from a start to an end value with the
shape of a transition family (``"clothoid"``: linear, the default; ``"bloss"``,
…, from :func:`easement.kernels.spiral.law`) or keeping it (``"constant"``).

Conventions (the same as the cant's, ``docs/superelevation.md``):

* a side's slope (``left_slope``, ``right_slope``) is the rise per metre going
  outwards from the axis of the carriageway, a fraction: a normal crown of
  2.5 % is −0.025 on both sides;
* the superelevation :math:`e = (z_r - z_l)/(2w)` (``e``) is the tilt of the
  line from the left to the right edge, signed like the cant: positive raises
  the right edge, i.e. it banks a left turn (positive curvature); it is 0 on a
  normal crown and ±e on a fully superelevated (planar) section;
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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import DomainError, EasementError
from ..kernels import spiral
from .stationing import COINCIDENT, format_station

__all__ = ["SuperelevationSegment", "SuperelevationLayout", "AXES", "SHAPES"]

#: The axes of rotation: the line that stays at the profile's elevation.
AXES = ("centreline", "left_edge", "right_edge")

#: The ramp shapes: a constant slope, or a family's normalised law f(t) (``"clothoid"`` is the linear ramp).
SHAPES = ("constant",) + spiral.FAMILY_NAMES

_SLOPE_LIMIT = 1.0  # |slope| < 1 (45 degrees): any road's cross slope is far inside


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
        The left side's slope at the start and the end, a fraction (rise per
        metre going outwards from the axis; −0.025 for a 2.5 % crown).
    start_right, end_right : float
        The right side's, likewise.
    shape : str
        The ramp's law between them: ``"constant"`` (the start values all
        along; the ends must equal them) or a family of
        :data:`easement.kernels.spiral.FAMILY_NAMES` (``"clothoid"``: linear).
    """

    start_station: float
    length: float
    start_left: float
    end_left: float
    start_right: float
    end_right: float
    shape: str = "clothoid"

    def __post_init__(self):
        for name in ("start_station", "length", "start_left", "end_left", "start_right", "end_right"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) \
                    or not np.isfinite(value):
                raise EasementError(f"superelevation segment {name} = {value!r} must be a finite number",
                                    field=name, value=value)
            object.__setattr__(self, name, float(value))
        if not self.length > 0:
            raise EasementError(f"superelevation segment length = {self.length!r} m must be > 0",
                                field="length", value=self.length)
        for name in ("start_left", "end_left", "start_right", "end_right"):
            if not abs(getattr(self, name)) < _SLOPE_LIMIT:
                raise EasementError(
                    f"superelevation segment {name} = {getattr(self, name)!r} must be a slope in (-1, 1) "
                    "(a fraction: -0.025 for a 2.5 % crown)", field=name, value=getattr(self, name))
        if self.shape not in SHAPES:
            raise EasementError(f"superelevation segment shape = {self.shape!r}; give one of "
                                + ", ".join(SHAPES), field="shape", value=self.shape)
        if self.shape == "constant" and (self.end_left != self.start_left or self.end_right != self.start_right):
            raise EasementError(
                f"superelevation segment at {format_station(self.start_station)}: a constant segment keeps its "
                f"start slopes ({self.start_left!r}, {self.start_right!r}); its end slopes are "
                f"({self.end_left!r}, {self.end_right!r})", field="shape", value=self.shape)

    @property
    def end_station(self) -> float:
        """Station of the end, m."""
        return self.start_station + self.length

    def _ramp(self, s: np.ndarray, start: float, end: float, derivative: int) -> np.ndarray:
        """The slope (derivative 0) or its rate along the stations (1, per m) at stations ``s`` of this segment."""
        if self.shape == "constant" or start == end:
            return np.full_like(s, start if derivative == 0 else 0.0)
        t = (s - self.start_station) / self.length
        f = spiral.law(self.shape, t, derivative)
        return start + (end - start) * f if derivative == 0 else (end - start) * f / self.length


@dataclass(frozen=True)
class SuperelevationLayout:
    """The cross slopes of a road along its stations: contiguous :class:`SuperelevationSegment` s.

    Parameters
    ----------
    segments : tuple of SuperelevationSegment
        In station order, each starting where the one before ends (within
        1e-9 m), at least one.
    axis : str
        The axis of rotation, the line kept at the profile's elevation:
        ``"centreline"``, ``"left_edge"`` or ``"right_edge"``.
    half_width : float
        Distance from the centreline to each edge of the carriageway, m (a
        lane of 3.5 m on each side by default).

    Every evaluation takes stations (m, any shape) inside
    [:attr:`start_station`, :attr:`end_station`] and answers an array of the
    same shape; a station outside is a :class:`~easement.errors.DomainError`.
    At a joint the later segment's value is taken.
    """

    segments: tuple
    axis: str = "centreline"
    half_width: float = 3.5

    def __post_init__(self):
        segments = tuple(self.segments)
        object.__setattr__(self, "segments", segments)
        if not segments:
            raise EasementError("a superelevation layout needs at least one segment", field="segments",
                                value=segments)
        for i, seg in enumerate(segments):
            if not isinstance(seg, SuperelevationSegment):
                raise EasementError(f"superelevation segments[{i}] is a {type(seg).__name__}; give a "
                                    "SuperelevationSegment", field=f"segments[{i}]")
            if i and abs(seg.start_station - segments[i - 1].end_station) > COINCIDENT:
                raise EasementError(
                    f"superelevation segments[{i}] starts at {format_station(seg.start_station)}, not where "
                    f"segments[{i - 1}] ends ({format_station(segments[i - 1].end_station)}); the segments must "
                    "be contiguous", field=f"segments[{i}].start_station", value=seg.start_station)
        if self.axis not in AXES:
            raise EasementError(f"superelevation axis = {self.axis!r}; give one of " + ", ".join(AXES),
                                field="axis", value=self.axis)
        w = self.half_width
        if isinstance(w, bool) or not isinstance(w, (int, float, np.floating, np.integer)) or not np.isfinite(w) \
                or not w > 0:
            raise EasementError(f"superelevation half_width = {w!r} m must be a finite number > 0",
                                field="half_width", value=w)
        object.__setattr__(self, "half_width", float(w))

    @property
    def start_station(self) -> float:
        """Station of the start of the first segment, m."""
        return self.segments[0].start_station

    @property
    def end_station(self) -> float:
        """Station of the end of the last segment, m."""
        return self.segments[-1].end_station

    # ------------------------------------------------------------- evaluation
    def _evaluate(self, stations, side: str, derivative: int = 0) -> np.ndarray:
        s = np.asarray(stations, dtype=float)
        lo, hi = self.start_station, self.end_station
        outside = ~((s >= lo - COINCIDENT) & (s <= hi + COINCIDENT))
        if np.any(outside):
            bad = float(s[outside].flat[0])
            raise DomainError(f"station {bad!r} is outside the superelevation layout, "
                              f"{format_station(lo)} to {format_station(hi)}", field="station", value=bad)
        starts = np.array([seg.start_station for seg in self.segments])
        index = np.clip(np.searchsorted(starts, s, side="right") - 1, 0, len(self.segments) - 1)
        out = np.empty_like(s)
        for i in np.unique(index):
            seg = self.segments[i]
            mask = index == i
            start, end = (seg.start_left, seg.end_left) if side == "left" else (seg.start_right, seg.end_right)
            out[mask] = seg._ramp(s[mask], start, end, derivative)
        return out

    def left_slope(self, stations) -> np.ndarray:
        """The left side's slope (rise per m going outwards to the left), a fraction, at stations (m)."""
        return self._evaluate(stations, "left")

    def right_slope(self, stations) -> np.ndarray:
        """The right side's slope (rise per m going outwards to the right), a fraction, at stations (m)."""
        return self._evaluate(stations, "right")

    def e(self, stations) -> np.ndarray:
        r"""The superelevation :math:`e = (z_r - z_l)/(2w) = (\text{right\_slope} - \text{left\_slope})/2`, a fraction.

        Signed: positive raises the right edge (banks a left turn); 0 on a
        normal crown.
        """
        return 0.5 * (self.right_slope(stations) - self.left_slope(stations))

    def edge_heights(self, stations) -> tuple[np.ndarray, np.ndarray]:
        """The (left, right) edges' heights above the profile (m) at stations (m), for the layout's axis.

        About the centreline: ``w * left_slope``, ``w * right_slope``; about an
        edge, that edge stays at 0 and the section is moved up or down with it.
        """
        w = self.half_width
        left, right = w * self.left_slope(stations), w * self.right_slope(stations)
        if self.axis == "left_edge":
            return left - left, right - left
        if self.axis == "right_edge":
            return left - right, right - right
        return left, right
