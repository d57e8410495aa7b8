r"""Recognising a B-spline read from a file as a nonparametric transition curve.

A polynomial B-spline of degree :math:`p` with knots :math:`u` and control
points :math:`P_k` (map coordinates, metres) is *nonparametric* in a frame
``{origin, +x}`` when the abscissae of its control points along +x are
:math:`\Delta\,\xi_k`, with :math:`\xi_k` the Greville abscissae of the knot
vector normalised to [0, 1] (Eq. 12; for a Bézier curve the evenly spaced
:math:`k/p`, Eq. 2).  By the linear precision of B-splines the curve then has
:math:`x(t) = \Delta t` exactly, so it is the graph :math:`y(x)` of the
:class:`~easement.curves.TransitionCurve` with those ordinates (Eq. 3).

Finding the frame is a linear problem.  With the origin at the first control
point, the condition :math:`(P_k - P_0)\cdot\mathbf{u} = \Delta\,\xi_k` reads
:math:`(P_k - P_0)\cdot\mathbf{w} = \xi_k` for the single unknown vector
:math:`\mathbf{w} = \mathbf{u}/\Delta`.  It is solved in the least-squares
sense; then :math:`\Delta = 1/|\mathbf{w}|`, :math:`\mathbf{u} = \Delta\,
\mathbf{w}`, and the spline is accepted when every abscissa is within
``tolerance · Δ`` of :math:`\Delta\,\xi_k`.  Unless the control points are
collinear (a straight line, where the chord is taken) the frame is unique up to
a shift along +y, fixed here by putting the origin at the first control point
(so the local :math:`y_0 = 0`).  With N + 1 control points there are N
equations for the two unknowns, so a curve of three control points (a
quadratic Bézier arc, a parabola) is always nonparametric: in the frame whose
+x is perpendicular to the parabola's axis.  When the first and last ordinates are equal
(:math:`y_0 = y_n`, the paper's cases c and e) +x is the chord from the first
to the last control point; otherwise (case b, :math:`y_n \ne y_0`) it is not,
and the least-squares frame still finds it.

Conventions: the file's X is the easting and Y the northing; the bearing of +x
is in degrees clockwise from north and +y is 90° counter-clockwise of +x, as in
:class:`~easement.placement.Placement`, so that
``PlacedCurve(result.curve, result.placement).control_points`` reproduces the
file's control points to within the tolerance.

A spline drawn last point first is recognised too, without a special case: its
reversed knot vector has the reversed Greville abscissae :math:`1 - \xi_{N-k}`,
so it is the graph over the reversed line (origin at the file's first control
point, bearing turned by 180°, ordinates :math:`-y(\Delta - x)`), and its
stations run in the file's direction.

A spline is *parametric* (not recognised) when it is rational (weights not all
equal), not horizontal (a 3D spline whose z is not constant), closed or
degenerate, or when no frame puts its abscissae on :math:`\Delta\,\xi_k`;
:attr:`Recognized.reason` says which, with the numbers.

>>> from easement.io.nurbs import SplineData
>>> r = recognize(SplineData(2, [0, 0, 0, 10, 10, 10], [[100, 200], [100, 205], [100, 210]]))
>>> r.kind, r.curve.form, r.curve.delta, r.placement.bearing
('nonparametric', 'bezier', 10.0, 0.0)
>>> recognize(SplineData(3, [0] * 4 + [1] * 4, [[0, 0], [1, 1], [2, 1], [10, 0]])).reason
'control-point abscissae are not delta times the evenly spaced abscissae k/n (Eq. 2) in any frame: max deviation 0.32 m (tolerance 1e-09 * delta = 2.76e-09 m)'
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .curves import TransitionCurve
from .errors import EasementError
from .nurbs import SplineData
from .kernels import bspline
from .placement import PlacedCurve, Placement
from .validate import fraction

__all__ = ["Recognized", "recognize", "normalized_knots"]

NONPARAMETRIC = "nonparametric"
PARAMETRIC = "parametric"


def normalized_knots(knots) -> np.ndarray:
    """A knot vector on any domain [a, b] mapped affinely to [0, 1] (ends exact).

    >>> normalized_knots([2, 2, 3, 6, 6]).tolist()
    [0.0, 0.0, 0.25, 1.0, 1.0]
    """
    u = np.asarray(knots, dtype=float)
    t = (u - u[0]) / (u[-1] - u[0])
    t[u == u[0]] = 0.0
    t[u == u[-1]] = 1.0
    return t


@dataclass(frozen=True, eq=False)
class Recognized:
    """The result of :func:`recognize`.

    Attributes
    ----------
    kind : {'nonparametric', 'parametric'}
    spline : SplineData
        The spline that was examined.
    tolerance : float
        The relative tolerance used (abscissae, z and weights).
    reason : str
        Why the spline is parametric; ``""`` when it is nonparametric.
    curve : TransitionCurve or None
        The recognised curve in its local frame: form ``'bezier'`` when the
        knot vector has no interior knots, else ``'bspline'``.
    placement : Placement or None
        The frame: origin at the first control point, bearing of +x.
    deviation : float or None
        Largest distance (m) along +x between a control point and its
        abscissa :math:`\\Delta\\,\\xi_k`, in the best (least-squares) frame;
        ``None`` when the abscissae were not examined (rational, not planar,
        degenerate).
    plane_z : float or None
        The constant z (m) of a 3D spline; ``None`` for a 2D one.
    """

    kind: str
    spline: SplineData
    tolerance: float
    reason: str = ""
    curve: TransitionCurve | None = None
    placement: Placement | None = None
    deviation: float | None = None
    plane_z: float | None = None

    @property
    def nonparametric(self) -> bool:
        return self.kind == NONPARAMETRIC

    @property
    def abscissae(self) -> str:
        """Which abscissae the control points were compared with, in words."""
        if self.spline.knots.size == 2 * (self.spline.degree + 1):
            return "the evenly spaced abscissae k/n (Eq. 2)"
        return "the Greville abscissae of the knot vector (Eq. 12)"

    @property
    def placed(self) -> PlacedCurve:
        """The recognised curve on the map (an error for a parametric spline)."""
        if not self.nonparametric:
            raise EasementError(f"{self._source}: not a nonparametric curve ({self.reason}); it has no local frame")
        return PlacedCurve(self.curve, self.placement, self.spline.source or "transition")

    @property
    def _source(self) -> str:
        return self.spline.source or "spline"

    def frame(self) -> dict:
        """The frame as a JSON-ready dict (metres, degrees); ``{}`` for a parametric spline.

        Keys: ``origin_easting``, ``origin_northing`` (m), ``bearing`` (degrees
        clockwise from north), ``delta`` (m), ``abscissae`` (``"evenly spaced"``
        or ``"greville"``), ``deviation`` (m), ``tolerance`` (relative to Δ),
        ``knot_domain`` (``[a, b]`` of the file's knots), ``plane_z`` (m or
        ``None``).
        """
        if not self.nonparametric:
            return {}
        bezier = self.curve.form == "bezier"
        return {
            "origin_easting": self.placement.easting,
            "origin_northing": self.placement.northing,
            "bearing": self.placement.bearing,
            "delta": self.curve.delta,
            "abscissae": "evenly spaced" if bezier else "greville",
            "deviation": self.deviation,
            "tolerance": self.tolerance,
            "knot_domain": [float(self.spline.knots[0]), float(self.spline.knots[-1])],
            "plane_z": self.plane_z,
        }

    def describe(self) -> str:
        """A few lines of text: the verdict and, for a nonparametric curve, its frame."""
        if not self.nonparametric:
            return f"{self._source}: not a nonparametric curve in any frame ({self.reason})"
        f = self.frame()
        lines = [
            f"{self._source}: a nonparametric curve y(x) (Eq. 3): control-point abscissae are delta times "
            f"{self.abscissae}",
            f"  max deviation {f['deviation']:.3g} m (tolerance {self.tolerance:g} * delta = "
            f"{self.tolerance * f['delta']:.3g} m)",
            "Frame (file X = easting, Y = northing)",
            f"  origin easting (m)  {f['origin_easting']:18.4f}",
            f"  origin northing (m) {f['origin_northing']:18.4f}",
            f"  bearing of +x (deg) {f['bearing']:18.9f}  (clockwise from north)",
            f"  delta (m)           {f['delta']:18.4f}",
            f"  knot domain         [{f['knot_domain'][0]:.6g}, {f['knot_domain'][1]:.6g}] -> [0, 1]",
        ]
        if self.plane_z is not None:
            lines.append(f"  plane z (m)         {self.plane_z:18.4f}  (3D spline at constant z)")
        return "\n".join(lines)


def recognize(spline: SplineData, *, tolerance: float = 1e-9) -> Recognized:
    """Decide whether ``spline`` is a nonparametric curve y(x) in some frame, and find it.

    Parameters
    ----------
    spline : SplineData
        Degree, full clamped knot vector on any domain [a, b] (normalised to
        [0, 1] here), control points ``(N + 1, 2)`` or ``(N + 1, 3)`` in metres
        (X = easting, Y = northing), optional weights.
    tolerance : float
        Relative tolerance in (0, 1), default ``1e-9``.  The spline is taken as
        polynomial when its weights agree to ``tolerance`` relative, as
        horizontal when its z coordinates lie within ``tolerance · Δ`` of the
        first one, and as nonparametric when every control-point abscissa lies
        within ``tolerance · Δ`` (metres) of :math:`\\Delta\\,\\xi_k`, with Δ the
        extent of the curve along +x.  Raise it for files written with few
        decimals (a LandXML file with millimetres needs about ``1e-3 / Δ``).

    Returns
    -------
    Recognized
        ``kind = 'nonparametric'`` with ``curve`` and ``placement``, or
        ``kind = 'parametric'`` with ``reason``.
    """
    if not isinstance(spline, SplineData):
        raise EasementError(f"recognize() needs a SplineData, got {type(spline).__name__}")
    tol = fraction("tolerance", tolerance, 0.0, 1.0, "1e-9 (relative to delta)")
    source = spline.source or "spline"

    def parametric(reason, deviation=None, plane_z=None):
        return Recognized(PARAMETRIC, spline, tol, reason, deviation=deviation, plane_z=plane_z)

    if spline.weights is not None:
        w = spline.weights
        spread = float(np.max(np.abs(w / w[0] - 1.0)))
        if spread > tol:
            return parametric(f"rational: weights from {w.min():.6g} to {w.max():.6g} are not all equal")

    points = spline.control_points
    plan = points[:, :2]
    offsets = plan - plan[0]
    extent = float(np.max(np.hypot(offsets[:, 0], offsets[:, 1])))
    if extent == 0.0:
        return parametric("degenerate: all control points coincide")
    plane_z = None
    if points.shape[1] == 3:
        z = points[:, 2]
        rise = float(np.max(np.abs(z - z[0])))
        if rise > tol * extent:
            return parametric(f"not planar: z varies by {rise:.6g} m (from {z.min():.6g} to {z.max():.6g} m)")
        plane_z = float(z[0])
    chord = float(np.hypot(*offsets[-1]))
    if chord <= tol * extent:
        return parametric("closed: the first and last control points coincide, so it is not a graph y(x)",
                          plane_z=plane_z)

    p = spline.degree
    xi = bspline.greville(normalized_knots(spline.knots), p)  # Eq. 12 (Eq. 2 without interior knots)
    # (P_k - P_0) . w = xi_k with w = u / delta, scaled by the extent for conditioning.
    scaled, *_ = np.linalg.lstsq(offsets[1:] / extent, xi[1:], rcond=None)
    w = scaled / extent
    delta = 1.0 / float(np.hypot(*w))
    u = w * delta
    v = np.array([-u[1], u[0]])  # +y, 90 degrees counter-clockwise of +x
    x = offsets @ u
    deviation = float(np.max(np.abs(x - delta * xi)))
    interior = spline.knots.size > 2 * (p + 1)
    if not deviation <= tol * delta:
        which = "Greville abscissae of the knot vector (Eq. 12)" if interior else "evenly spaced abscissae k/n (Eq. 2)"
        return parametric(
            f"control-point abscissae are not delta times the {which} in any frame: "
            f"max deviation {deviation:.3g} m (tolerance {tol:g} * delta = {tol * delta:.3g} m)",
            deviation, plane_z,
        )
    ordinates = offsets @ v
    ordinates[0] = 0.0  # the origin is the first control point
    try:
        curve = TransitionCurve("bspline" if interior else "bezier", p, delta, normalized_knots(spline.knots), ordinates)
    except EasementError as error:  # cannot happen for a valid SplineData; keep the message one line
        raise EasementError(f"{source}: {error}") from None
    bearing = math.degrees(math.atan2(u[0], u[1])) % 360.0
    bearing = 0.0 if bearing >= 360.0 else bearing  # -1e-17 % 360 rounds to 360
    placement = Placement(float(plan[0, 0]), float(plan[0, 1]), bearing)
    return Recognized(NONPARAMETRIC, spline, tol, "", curve, placement, deviation, plane_z)
