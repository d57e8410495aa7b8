r"""Every transition family as a value: the registry :data:`FAMILIES` and the immutable :class:`Spiral`.

A family is a *law*: either a curvature law along the arc length
(:class:`CurvatureLaw`: clothoid, Bloss, Helmert, cosine, sine, Viennese bend;
the formulas, their derivatives and the positions are
:mod:`easement.kernels.spiral`'s), or a graph y(x) (:class:`GraphLaw`: the
cubic parabola, in the two definitions in use).  :class:`Spiral` is one
transition of a family placed in map coordinates: start point, start bearing,
length and end curvatures, evaluated at any arc lengths ``s`` (m from its
start, 0 to ``length``), vectorised; and, for the classic construction
between a straight and an arc, the shift Δr, the abscissa of the arc's centre
x_M, the total deflection, the tangent length and the clothoid parameter A.

Conventions: metres; curvature in 1/m, positive turning left
(counter-clockwise); angles in radians inside and degrees at the edges
(``bearing``, ``start_bearing``: clockwise from grid north, as in :mod:`easement.units`;
``direction``: radians counter-clockwise from east).

The cubic parabola :math:`y = x^3/(6RL)` is offered by name in its two
definitions, which differ in what L measures:

``cubic-parabola``
    L is the length *along the curve*: the curve runs from x = 0 to the x where
    its arc length reaches L.  This is IFC 4.3's ``CUBIC``
    (``IfcAlignmentHorizontalSegmentTypeEnum``, :math:`y = x^3/(6RL)` with
    ``SegmentLength`` L; R. Brice, *IFC Alignment Geometry Implementation
    Guide*, section 2, "Cubic Transition Curve": x found so that the arc length
    is L); Bentley OpenRail's spiral definitions take this element length too,
    all but its Czech cubic parabola.
``cubic-parabola-tangent``
    L is the length *along the tangent*: the curve runs from x = 0 to x = L
    (the classic setting-out form, x the distance along the tangent: Trimble
    Business Center, "cubic parabola spiral"; Bentley OpenRail's "Czech Cubic
    Parabola", whose "spiral length … refers to the tangent length").  A
    :class:`Spiral` still takes its arc length; :func:`cubic_parabola_arc_length`
    turns a tangent length into it.

Both are G1 at the straight and reach the nominal end curvature 1/R only to
first order: κ at the end is given by Eq. 16 on the exact polynomial
(:func:`easement.kernels.geometry.curvature`), below 1/R.

A cubic parabola with ``start_curvature`` 1/R and ``end_curvature`` 0 is the
*exit*: the same graph travelled backwards, from its arc end to its straight
end (arc length s ↦ L − s, direction + π, curvature sign flipped, dκ/ds
unchanged; :attr:`Spiral.forward` is the curve run the other way).  Its
actual start curvature is the forward curve's end curvature, below 1/R.  The
curvature laws need no such reading: f(t) + f(1 − t) = 1, so the law from κ0
to κ1 run backwards is the law from κ1 to κ0 (the Viennese bend's cant term
changing sign with the cants swapped).

>>> spiral = Spiral("clothoid", 100.0, 0.0, 1 / 300)
>>> round(spiral.shift, 6), round(spiral.centre_abscissa, 6), round(spiral.deflection, 6)
(1.387512, 49.953739, 9.549297)
>>> round(spiral.clothoid_parameter, 6)
173.205081
>>> Spiral("bloss", 100.0, 0.0, 1 / 300).position([0.0, 100.0]).round(6).tolist()
[[0.0, 0.0], [99.746806, 4.989811]]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from . import units, validate
from .errors import DomainError, EasementError
from .limits import MAX_TRANSITION_LENGTH, MAX_TURNING
from .kernels import geometry, spiral

__all__ = ["CurvatureLaw", "GraphLaw", "FAMILIES", "Spiral", "cubic_parabola_arc_length"]



@dataclass(frozen=True)
class CurvatureLaw:
    """A family defined by its normalised curvature law f(t) (:mod:`easement.kernels.spiral`).

    Attributes
    ----------
    name : str
        The registry key (``"bloss"``).
    ifc : str
        IFC 4.3's ``IfcAlignmentHorizontalSegmentTypeEnum`` value.
    formula : str
        f(t) in words and symbols, for reports.
    """

    name: str
    ifc: str
    formula: str

    def law(self, t, derivative: int = 0) -> np.ndarray:
        """f (derivative 0), f', f'', f''' (1–3) or F = ∫₀ᵗ f (−1) at ``t`` (:func:`easement.kernels.spiral.law`)."""
        return spiral.law(self.name, t, derivative)


@dataclass(frozen=True)
class GraphLaw:
    """A family defined as a graph :math:`y = x^3/(6RL)` from a straight (the cubic parabola).

    Attributes
    ----------
    name, ifc, formula : str
        As :class:`CurvatureLaw`'s.
    measured_along : str
        What L measures: ``"curve"`` (the arc length) or ``"tangent"`` (the abscissa of the end).
    """

    name: str
    ifc: str
    formula: str
    measured_along: str


#: The families by name (read-only): the curvature laws, then the two cubic parabolas.
FAMILIES = MappingProxyType({
    "clothoid": CurvatureLaw("clothoid", "CLOTHOID", "t"),
    "bloss": CurvatureLaw("bloss", "BLOSSCURVE", "3t² − 2t³"),
    "helmert": CurvatureLaw("helmert", "HELMERTCURVE", "2t² for t ≤ ½, 1 − 2(1 − t)² after (Schramm)"),
    "cosine": CurvatureLaw("cosine", "COSINECURVE", "(1 − cos πt)/2"),
    "sine": CurvatureLaw("sine", "SINECURVE", "t − sin(2πt)/(2π) (Klein)"),
    "viennese-bend": CurvatureLaw("viennese-bend", "VIENNESEBEND",
                                  "35t⁴ − 84t⁵ + 70t⁶ − 20t⁷, minus (h Δψ / L²) f''(t)"),
    "cubic-parabola": GraphLaw("cubic-parabola", "CUBIC", "y = x³/(6RL), L along the curve", "curve"),
    "cubic-parabola-tangent": GraphLaw("cubic-parabola-tangent", "CUBIC", "y = x³/(6RL), L along the tangent",
                                       "tangent"),
})


def cubic_parabola_arc_length(tangent_length: float, radius: float) -> float:
    """The arc length (m) of the ``cubic-parabola-tangent`` whose tangent length is ``tangent_length`` (m).

    >>> round(cubic_parabola_arc_length(100.0, 300.0), 9)
    100.276716274
    """
    x = validate.positive("tangent_length", tangent_length, "m")
    r = validate.finite("radius", radius, "m")
    if r == 0.0:
        raise EasementError("radius = 0 m must be a finite nonzero number in m (signed: positive turns left)",
                            field="radius", value=radius)
    a = spiral.cubic_parabola_coefficient(r, x)
    return float(spiral.cubic_parabola_length(np.array([x]), a)[0])


def _pair(name: str, value, unit: str) -> tuple[float, float]:
    try:
        first, second = value
    except (TypeError, ValueError):
        raise EasementError(f"{name} = {value!r} must be a pair of finite numbers in {unit}", field=name,
                            value=value) from None
    return (validate.finite(f"{name}[0]", first, unit), validate.finite(f"{name}[1]", second, unit))


@dataclass(frozen=True)
class Spiral:
    r"""One transition of a family, placed in map coordinates (immutable).

    Parameters
    ----------
    family : str
        A key of :data:`FAMILIES`.
    length : float
        Arc length L (m), > 0.
    start_curvature, end_curvature : float
        κ0 and κ1 (1/m, positive to the left); 0 is a straight.  The cubic
        parabolas run between a straight and an arc: κ0 = 0 and κ1 = 1/R
        nominal (the entry), or κ0 = 1/R nominal and κ1 = 0 (the exit, the
        same graph travelled backwards from its arc end).
    start : (float, float)
        The start point (easting, northing), m.
    start_bearing : float
        The start tangent's bearing, degrees clockwise from grid north (90 = east).
    cant : (float, float)
        Viennese bend only: the cant D at the start and the end (m, right rail
        minus left rail, positive banking a left-hand curve); IFC's
        :math:`\psi = D / b`.
    rail_head_distance : float
        b (m), > 0: the distance between the rail heads (IFC ``RailHeadDistance``).
    centre_of_gravity_height : float
        h (m), >= 0: the height of the centre of gravity above the track (IFC
        ``GravityCenterLineHeight``).  With the cant it couples the curvature to
        the cant: :math:`-(h\Delta\psi/L^2)\,f''(s/L)`; 0 (the default) gives the
        plain law.

    Errors are :class:`~easement.errors.EasementError` naming the field.
    """

    family: str
    length: float
    start_curvature: float
    end_curvature: float
    start: tuple = (0.0, 0.0)
    start_bearing: float = 90.0
    cant: tuple = (0.0, 0.0)
    rail_head_distance: float = 1.5
    centre_of_gravity_height: float = 0.0
    _a: float = field(default=0.0, init=False, repr=False, compare=False)  # the cubic parabola's y = a x³
    _x_end: float = field(default=0.0, init=False, repr=False, compare=False)

    def __post_init__(self):
        if not isinstance(self.family, str) or self.family not in FAMILIES:
            raise EasementError(f"family = {self.family!r} is not a transition family; give one of "
                                f"{', '.join(FAMILIES)}", field="family", value=self.family)
        put = object.__setattr__
        put(self, "length", validate.positive("length", self.length, "m"))
        put(self, "start_curvature", validate.finite("start_curvature", self.start_curvature, "1/m"))
        put(self, "end_curvature", validate.finite("end_curvature", self.end_curvature, "1/m"))
        put(self, "start", _pair("start", self.start, "m"))
        put(self, "start_bearing", validate.finite("start_bearing", self.start_bearing, "degrees"))
        put(self, "cant", _pair("cant", self.cant, "m"))
        put(self, "rail_head_distance", validate.positive("rail_head_distance", self.rail_head_distance, "m"))
        put(self, "centre_of_gravity_height",
            validate.nonnegative("centre_of_gravity_height", self.centre_of_gravity_height, "m"))
        if self.family != "viennese-bend" and self.cant_term != 0.0:
            raise EasementError(f"centre_of_gravity_height = {self.centre_of_gravity_height!r} m with cant = "
                                f"{self.cant!r} m couples the curvature to the cant only in the viennese-bend "
                                f"family, not in {self.family}; give centre_of_gravity_height = 0 or equal cants",
                                field="centre_of_gravity_height", value=self.centre_of_gravity_height)
        if self.length > MAX_TRANSITION_LENGTH:
            raise EasementError(f"length = {self.length!r} m is longer than a transition can be here (MAX_TRANSITION_LENGTH = "
                                f"{MAX_TRANSITION_LENGTH:g} m: its positions are a quadrature of panels of at most "
                                f"{spiral.PANEL_WIDTH:g} m)", field="length", value=self.length)
        if isinstance(self.law, CurvatureLaw):
            turning = spiral.largest_curvature(self.family, self.length, self.start_curvature, self.end_curvature,
                                               self.cant_term) * self.length
            if turning > MAX_TURNING:
                raise EasementError(f"length = {self.length!r} m reaches a radius of {self.length / turning:.6g} m: "
                                    f"max |curvature| x length = {turning:.6g} exceeds {MAX_TURNING:g} (MAX_TURNING: "
                                    "the quadrature of its positions has panels no wider than the smallest radius); "
                                    "a transition is shorter or gentler", field="length", value=self.length)
        if isinstance(self.law, GraphLaw):
            if self.start_curvature != 0.0 and self.end_curvature != 0.0:
                raise EasementError(f"start_curvature = {self.start_curvature!r} and end_curvature = "
                                    f"{self.end_curvature!r} 1/m: the {self.family} runs between a straight and "
                                    "an arc, so one of them must be 0 (start_curvature = 0: from the straight; "
                                    "end_curvature = 0: to it)", field="start_curvature",
                                    value=self.start_curvature)
            if self.end_curvature == 0.0 and self.start_curvature == 0.0:
                raise EasementError(f"end_curvature = 0.0 1/m must be nonzero for the {self.family}: it is 1/R "
                                    f"of the arc it leads to (or give start_curvature = 1/R of the arc it leaves)",
                                    field="end_curvature", value=0.0)
            # The forward graph's nominal 1/R: the exit is the graph of -1/R run backwards (it turns the other way).
            radius = 1.0 / self.end_curvature if self.start_curvature == 0.0 else -1.0 / self.start_curvature
            if self.law.measured_along == "curve":
                a = spiral.cubic_parabola_coefficient(radius, self.length)
                x_end = float(spiral.cubic_parabola_abscissa(np.array([self.length]), a)[0])
            else:
                x_end = spiral.cubic_parabola_tangent_length(self.length, radius)
                a = spiral.cubic_parabola_coefficient(radius, x_end)
            put(self, "_a", a)
            put(self, "_x_end", x_end)

    # ------------------------------------------------------------------ basics
    @property
    def law(self) -> CurvatureLaw | GraphLaw:
        """The family's law (:data:`FAMILIES`)."""
        return FAMILIES[self.family]

    @property
    def cant_term(self) -> float:
        r""":math:`c = h\,\Delta\psi` (m), :math:`\Delta\psi = (D_1 - D_0)/b`: the Viennese bend's coupling."""
        return self.centre_of_gravity_height * (self.cant[1] - self.cant[0]) / self.rail_head_distance

    @property
    def start_direction(self) -> float:
        """The start tangent's direction φ0 (radians counter-clockwise from east)."""
        return float(units.direction_from_bearing(self.start_bearing))

    @property
    def start_radius(self) -> float:
        """R0 = 1/κ0 (m, signed; ∞ on a straight)."""
        return float(geometry.radius(self.start_curvature))

    @property
    def end_radius(self) -> float:
        """R1 = 1/κ1 (m, signed; ∞ on a straight)."""
        return float(geometry.radius(self.end_curvature))

    @property
    def reversed(self) -> bool:
        """True for the exit cubic parabola (κ0 = 1/R, κ1 = 0): its graph travelled from the arc end."""
        return isinstance(self.law, GraphLaw) and self.start_curvature != 0.0

    @property
    def forward(self) -> Spiral:
        """The same curve travelled the other way when :attr:`reversed` (from ``end`` to ``start``); else itself.

        >>> exit = Spiral("cubic-parabola", 100.0, 1 / 300, 0.0)
        >>> f = exit.forward
        >>> (f.start_curvature, round(f.end_curvature * 300, 12)), bool(abs(f.end - exit.start).max() < 1e-12)
        ((0.0, -1.0), True)
        """
        if not self.reversed:
            return self
        end = self.end
        return Spiral(self.family, self.length, 0.0, -self.start_curvature, start=(float(end[0]), float(end[1])),
                      start_bearing=float(units.bearing_from_direction(float(self.direction(self.length)) + math.pi)))

    @property
    def end_abscissa(self) -> float:
        """The cubic parabolas' x where the graph ends, at the arc (m, along the tangent at its straight end: for
        the exit that of :attr:`forward`); the other families' local x at the end."""
        if isinstance(self.law, GraphLaw):
            return self._x_end
        return float(self._local(np.array([self.length]))[0][0])

    def _stations(self, s) -> tuple[np.ndarray, np.ndarray]:
        s = validate.finite_column("s", s, "m", DomainError, unit_with_value=True)
        outside = (s < 0.0) | (s > self.length)
        if np.any(outside):
            index = tuple(int(i) for i in np.unravel_index(int(np.argmax(outside.reshape(-1))), s.shape))
            name = "s" + "".join(f"[{i}]" for i in index)
            raise DomainError(f"{name} = {float(s[index])!r} m lies outside the {self.family}: give 0 to "
                              f"{self.length!r} m", field=name, value=float(s[index]))
        return s, s.reshape(-1)

    def _graph_station(self, s) -> np.ndarray:
        """The forward graph's arc length at this spiral's ``s`` (L − s for the exit)."""
        return self.length - s if self.reversed else s

    def _abscissa(self, s) -> np.ndarray:
        return spiral.cubic_parabola_abscissa(s, self._a)

    def _local(self, s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """x, y, heading θ in the start's frame at flat, valid ``s``."""
        if self.reversed:  # the forward graph's points from its end, in the frame of its end run backwards
            (xe,), (ye,), (te,) = self._graph(np.array([self.length]))
            x, y, theta = self._graph(self.length - s)
            c, d = -math.cos(te), -math.sin(te)
            return c * (x - xe) + d * (y - ye), -d * (x - xe) + c * (y - ye), theta - te
        return self._graph(s)

    def _graph(self, s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """x, y, heading θ of the forward graph (or of the curve law) in its start's frame at flat ``s``."""
        if isinstance(self.law, GraphLaw):
            x = self._abscissa(s)
            return x, spiral.cubic_parabola(x, self._a), np.arctan(spiral.cubic_parabola(x, self._a, 1))
        args = (self.family, s, self.length, self.start_curvature, self.end_curvature, self.cant_term)
        x, y = spiral.position(*args)
        return x, y, spiral.heading(*args)

    # -------------------------------------------------------------- evaluation
    def position(self, s) -> np.ndarray:
        """Map coordinates (easting, northing), m, at arc lengths ``s`` (m, any shape): shape ``s.shape + (2,)``."""
        s, flat = self._stations(s)
        x, y, _ = self._local(flat)
        phi = self.start_direction
        c, d = math.cos(phi), math.sin(phi)
        out = np.stack([self.start[0] + c * x - d * y, self.start[1] + d * x + c * y], axis=-1)
        return out.reshape(s.shape + (2,))

    def direction(self, s) -> np.ndarray:
        """Tangent direction φ (radians counter-clockwise from east, not wrapped) at ``s``; a float for a scalar."""
        s, flat = self._stations(s)
        if isinstance(self.law, GraphLaw):
            theta = np.arctan(spiral.cubic_parabola(self._abscissa(self._graph_station(flat)), self._a, 1))
            if self.reversed:  # relative to the heading at the graph's end, run backwards
                theta = theta - math.atan(float(spiral.cubic_parabola(self._x_end, self._a, 1)))
        else:
            theta = spiral.heading(self.family, flat, self.length, self.start_curvature, self.end_curvature,
                                   self.cant_term)
        return (self.start_direction + theta).reshape(s.shape)[()]

    def bearing(self, s) -> np.ndarray:
        """Tangent bearing (degrees clockwise from grid north, in [0, 360)) at ``s``."""
        return units.bearing_from_direction(self.direction(s))

    def curvature(self, s) -> np.ndarray:
        """Curvature κ (1/m, positive to the left) at ``s``; for the cubic parabolas Eq. 16 on y = a x³."""
        s, flat = self._stations(s)
        if isinstance(self.law, GraphLaw):  # the exit: minus the forward graph's, at L - s
            out = spiral.cubic_parabola_curvature(self._abscissa(self._graph_station(flat)), self._a)
            out = -out if self.reversed else out
        else:
            out = spiral.curvature(self.family, flat, self.length, self.start_curvature, self.end_curvature,
                                   self.cant_term)
        return out.reshape(s.shape)[()]

    def curvature_rate(self, s) -> np.ndarray:
        """dκ/ds (1/m²) at ``s``; for the cubic parabolas Eq. 16's dκ/dl on y = a x³."""
        s, flat = self._stations(s)
        if isinstance(self.law, GraphLaw):  # the exit: the forward graph's at L - s (both signs flip)
            out = spiral.cubic_parabola_curvature_rate(self._abscissa(self._graph_station(flat)), self._a)
        else:
            out = spiral.curvature_rate(self.family, flat, self.length, self.start_curvature, self.end_curvature,
                                        self.cant_term)
        return out.reshape(s.shape)[()]

    def z(self, s, speed) -> np.ndarray:
        """Lateral change of acceleration :math:`z = v^3\\, d\\kappa/ds` (m/s³) at ``s`` for ``speed`` v (m/s)."""
        v = validate.speed(speed)
        return geometry.z_from_rate(self.curvature_rate(s), v * v * v)

    # ------------------------------------------------------------- construction
    @property
    def end(self) -> np.ndarray:
        """The end point (easting, northing), m."""
        return self.position(self.length)

    @property
    def deflection(self) -> float:
        """Total deflection, the change of direction from start to end (degrees, positive to the left)."""
        return math.degrees(float(self.direction(self.length)) - self.start_direction)

    def _classic(self) -> tuple[float, float]:
        """(x_M, Δr) of the construction straight → arc, in the frame of the straight end, turning left."""
        if (self.start_curvature != 0.0 and self.end_curvature != 0.0) or self.start_curvature == self.end_curvature:
            raise EasementError(f"the shift and the centre's abscissa are those of a transition between a straight "
                                f"and an arc: start_curvature = {self.start_curvature!r} and end_curvature = "
                                f"{self.end_curvature!r} 1/m need exactly one 0", field="start_curvature",
                                value=self.start_curvature)
        if self.start_curvature != 0.0:  # arc → straight: the same curve, run from the straight (every law is
            # point-symmetric, f(t) + f(1 − t) = 1, and the cant term changes sign with the run)
            reverse = Spiral(self.family, self.length, 0.0, self.start_curvature, cant=self.cant[::-1],
                             rail_head_distance=self.rail_head_distance,
                             centre_of_gravity_height=self.centre_of_gravity_height)
            return reverse._classic()
        x, y, theta = self._local(np.array([self.length]))
        x, y, theta = float(x[0]), float(y[0]), float(theta[0])
        radius = 1.0 / self.end_curvature
        if radius < 0.0:  # mirror a right-hand transition
            y, theta, radius = -y, -theta, -radius
        return x - radius * math.sin(theta), y - radius * (1.0 - math.cos(theta))

    @property
    def centre_abscissa(self) -> float:
        """x_M (m): the distance along the straight from the transition's straight end to the foot of the centre."""
        return self._classic()[0]

    @property
    def shift(self) -> float:
        """Δr (m): how far the arc is moved from the straight to make room for the transition."""
        return self._classic()[1]

    def tangent_length(self, deflection) -> float:
        r"""Tangent length T (m) from the PI to the straight end, for a symmetric curve of total deflection (degrees).

        :math:`T = x_M + (R + \Delta r) \tan(I/2)` for the arc of radius R and this
        transition at both ends (``deflection`` is the PI's deflection angle I).
        """
        angle = validate.finite("deflection", deflection, "degrees")
        if not 0.0 < abs(angle) < 180.0:
            raise EasementError(f"deflection = {deflection!r} degrees must lie in (0, 180) in magnitude",
                                field="deflection", value=deflection)
        x_m, shift = self._classic()
        arc = self.end_curvature if self.start_curvature == 0.0 else self.start_curvature
        return x_m + (abs(1.0 / arc) + shift) * math.tan(math.radians(abs(angle)) / 2.0)

    @property
    def clothoid_parameter(self) -> float:
        r"""A = √(L / |κ1 − κ0|) (m): the clothoid's :math:`A = \sqrt{RL}` from a straight to an arc (∞ if κ0 = κ1)."""
        change = abs(self.end_curvature - self.start_curvature)
        return math.inf if change == 0.0 else math.sqrt(self.length / change)

    def quadrature_bound(self) -> float:
        """The bound (m) on the error of the positions' quadrature (:func:`easement.kernels.spiral.quadrature_bound`).

        0 for the cubic parabolas (closed-form positions) and for a clothoid evaluated through Fresnel integrals.
        """
        if isinstance(self.law, GraphLaw):
            return 0.0
        if self.family == "clothoid" and spiral.uses_fresnel(self.length, self.start_curvature, self.end_curvature):
            return 0.0
        return spiral.quadrature_bound(self.family, self.length, self.start_curvature, self.end_curvature,
                                       self.cant_term)
