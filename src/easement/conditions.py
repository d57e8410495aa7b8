r"""Endpoint conditions of a transition curve, the paper's cases a–e, and degree counts.

Conventions (``docs/equations.md``, Sánchez-Reyes & Chacón 2018):

* local frame: start at :math:`x = 0`, end at :math:`x = \Delta > 0`, curve :math:`y(x)`;
* tangent angle :math:`\theta = \arctan y'`, counter-clockwise from +x, strictly
  inside (−90°, 90°); degrees at the user-facing edge (``angle``), radians inside
  (``theta``);
* signed curvature :math:`\kappa = y'' / (1 + y'^2)^{3/2}`, positive where the graph is
  convex; signed radius :math:`R = 1/\kappa`, :math:`R = \infty` for :math:`\kappa = 0`;
* curvature rate :math:`d\kappa/dl` along the arc length from start to end; *smooth
  curvature* means :math:`d\kappa/dl = 0`.

At each end any subset of {y, angle, curvature, curvature rate} may be given.
Each condition is one linear equation on a derivative :math:`y^{(j)}` at that
end, which is why the minimal Bézier degree is ``m - 1`` for ``m`` conditions
(Table 2).  The conversion (docs/equations.md, from Eq. 16) is

.. math::
   y' = \tan\theta, \quad y'' = \kappa (1 + y'^2)^{3/2}, \quad
   y''' = \frac{\dot\kappa (1 + y'^2)^3 + 3 y' y''^2}{1 + y'^2},
   \quad \dot\kappa = d\kappa/dl

so "smooth curvature" is :math:`y''' = 0` only where :math:`y'' = 0` or
:math:`y' = 0` (the paper's cases d and e).  A non-zero curvature needs the
tangent angle at the same end, and a curvature-rate condition needs both the
tangent angle and the curvature there; otherwise the relations above are not
linear in the ordinates, and easement says so instead of guessing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from .checks import finite
from .errors import ConditionError
from .limits import LIMITS, check_magnitude

__all__ = ["EndCondition", "Conditions", "CASES", "preset", "bspline_degree_for"]

#: Field names of one end, in the order of the derivative they fix.
QUANTITIES = ("y", "angle", "curvature", "curvature_rate")


@dataclass(frozen=True)
class EndCondition:
    """Conditions imposed at one end of the transition; ``None`` means free.

    Parameters
    ----------
    y : float or None
        Ordinate in metres.
    angle : float or None
        Tangent angle in degrees, counter-clockwise from +x, in (−90, 90).
    curvature : float or None
        Signed curvature in 1/m (positive: convex graph).
    curvature_rate : float or None
        :math:`d\\kappa/dl` in 1/m², along the curve from start to end.

    Use :meth:`make` to give a radius instead of a curvature or ``smooth=True``.
    """

    y: float | None = None
    angle: float | None = None
    curvature: float | None = None
    curvature_rate: float | None = None
    #: The signed radius as given (m), where the curvature was given as a radius: reports show 497.5, not
    #: 1 / (1 / 497.5) = 497.49999999999994.  Not compared: the curvature is the condition.
    given_radius: float | None = field(default=None, compare=False, repr=False)

    @classmethod
    def make(
        cls,
        *,
        y=None,
        angle=None,
        radius=None,
        curvature=None,
        smooth: bool = False,
        curvature_rate=None,
        label: str = "end",
    ) -> "EndCondition":
        """Build an end condition from the user-facing quantities, validating each.

        ``radius`` is signed in metres (``float('inf')`` or ``"inf"`` for zero
        curvature); it and ``curvature`` are alternatives.  ``smooth=True`` is
        ``curvature_rate = 0``.  ``label`` ("start" or "end") prefixes messages.

        >>> EndCondition.make(y=0, angle=45, radius=-1000, label="start")
        EndCondition(y=0.0, angle=45.0, curvature=-0.001, curvature_rate=None)
        """
        if radius is not None and curvature is not None:
            raise ConditionError(
                f"{label}: both radius = {radius!r} and curvature = {curvature!r} are given; "
                "give one of them (curvature = 1 / radius)"
            )
        given_radius = None
        if radius is not None:
            if isinstance(radius, str) and radius.strip().lower() in ("inf", "+inf", "-inf", "infinity"):
                curvature = 0.0
            else:
                try:
                    r = float(radius)
                except (TypeError, ValueError):
                    raise ConditionError(
                        f"{label}.radius = {radius!r} is not a number; give metres, or \"inf\" for zero curvature"
                    ) from None
                if math.isnan(r):
                    raise ConditionError(f"{label}.radius = nan; give metres, or \"inf\" for zero curvature")
                if r == 0:
                    raise ConditionError(
                        f"{label}.radius = 0 is not valid; a radius is non-zero metres (signed), "
                        "or \"inf\" for zero curvature"
                    )
                curvature = 0.0 if math.isinf(r) else 1.0 / r
                given_radius = None if math.isinf(r) else r
        if not isinstance(smooth, bool):
            raise ConditionError(f"{label}.smooth = {smooth!r} must be true or false")
        if smooth:
            if curvature_rate is not None and finite(f"{label}.curvature_rate", curvature_rate, "1/m^2", ConditionError) != 0.0:
                raise ConditionError(
                    f"{label}: smooth = true means curvature_rate = 0, but curvature_rate = "
                    f"{curvature_rate!r} is given; give one of them"
                )
            curvature_rate = 0.0
        values = {}
        for name, value, unit in (
            ("y", y, "m"),
            ("angle", angle, "degrees"),
            ("curvature", curvature, "1/m"),
            ("curvature_rate", curvature_rate, "1/m^2"),
        ):
            values[name] = None if value is None else finite(f"{label}.{name}", value, unit, ConditionError)
        condition = cls(**values, given_radius=given_radius)
        condition.check(label)
        return condition

    def check(self, label: str = "end") -> None:
        """Raise :class:`ConditionError` if the values are out of range or incomplete.

        Every value is a finite number of a magnitude at most
        :data:`easement.limits.LIMITS`' ``max_magnitude`` (1e9); Δ is also at
        least ``min_magnitude`` (1e-12 m).  Tiny values here are harmless (a
        computed grade of 1e-15), so the lower bound is the spec files'.
        """
        for name in QUANTITIES:
            value = getattr(self, name)
            if value is not None and not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise ConditionError(f"{label}.{name} = {value!r} must be a finite number")
            check_magnitude(f"{label}.{name}", value, LIMITS, ConditionError, lower=False)
        if self.angle is not None and not -90.0 < self.angle < 90.0:
            raise ConditionError(
                f"{label}.angle = {self.angle:g} degrees is not a tangent angle of a graph y(x); "
                "valid angles lie strictly between -90 and 90 (for a tangent line at 180 - a, give -a)"
            )
        if self.curvature not in (None, 0.0) and self.angle is None:
            raise ConditionError(
                f"{label}.curvature = {self.curvature:g} 1/m needs {label}.angle: a non-zero "
                "curvature fixes y'' only once the tangent is known"
            )
        if self.curvature_rate is not None and (self.angle is None or self.curvature is None):
            missing = " and ".join(
                f"{label}.{n}" for n in ("angle", "curvature") if getattr(self, n) is None
            )
            what = "smooth = true" if self.curvature_rate == 0 else f"curvature_rate = {self.curvature_rate:g}"
            raise ConditionError(
                f"{label}: {what} needs {missing} (radius or curvature): smooth curvature is a "
                "condition on dκ/dl, which depends on the tangent and the curvature"
            )

    @property
    def theta(self) -> float | None:
        """Tangent angle in radians, or ``None``."""
        return None if self.angle is None else math.radians(self.angle)

    @property
    def radius(self) -> float | None:
        """Signed radius in metres (``inf`` for zero curvature; as given where it was given), or ``None``."""
        if self.curvature is None:
            return None
        if self.given_radius is not None:
            return self.given_radius
        return math.inf if self.curvature == 0 else 1.0 / self.curvature

    @property
    def smooth(self) -> bool:
        """True if smooth curvature (:math:`d\\kappa/dl = 0`) is imposed here."""
        return self.curvature_rate == 0.0

    @property
    def given(self) -> tuple[str, ...]:
        """Names of the quantities that are imposed, in derivative order."""
        return tuple(name for name in QUANTITIES if getattr(self, name) is not None)

    def count(self) -> int:
        """Number of conditions (scalar equations) at this end."""
        return len(self.given)

    def derivatives(self) -> dict[int, float]:
        r"""The imposed derivatives :math:`\{j: d^j y/dx^j\}` at this end (x increasing).

        Uses :math:`y' = \tan\theta`, :math:`y'' = \kappa (1+y'^2)^{3/2}` and Eq. 16
        solved for :math:`y'''`.

        >>> EndCondition(y=0.0, angle=45.0, curvature=0.0, curvature_rate=0.0).derivatives()
        {0: 0.0, 1: 0.9999999999999999, 2: 0.0, 3: 0.0}
        """
        out: dict[int, float] = {}
        if self.y is not None:
            out[0] = self.y
        p = None if self.angle is None else math.tan(self.theta)
        if p is not None:
            out[1] = p
        q = None
        if self.curvature is not None:
            q = 0.0 if self.curvature == 0 else self.curvature * (1.0 + p * p) ** 1.5
            out[2] = q
        if self.curvature_rate is not None:
            w = 1.0 + p * p
            out[3] = (self.curvature_rate * w**3 + 3.0 * p * q * q) / w
        return out


@dataclass(frozen=True)
class Conditions:
    """The endpoint conditions of one transition in its local frame.

    Parameters
    ----------
    delta : float
        Δ in metres: the abscissa of the end point (> 0).
    start, end : EndCondition
        Conditions at x = 0 and x = Δ.
    case : str or None
        The paper's case letter (a–e) when built by :func:`preset`, else ``None``.
    """

    delta: float
    start: EndCondition = field(default_factory=EndCondition)
    end: EndCondition = field(default_factory=EndCondition)
    case: str | None = None

    def __post_init__(self):
        delta = finite("delta", self.delta, "m", ConditionError)
        if delta <= 0:
            raise ConditionError(f"delta = {self.delta!r} m must be > 0 (the abscissa of the end point)")
        check_magnitude("delta", delta, LIMITS, ConditionError)
        object.__setattr__(self, "delta", delta)
        self.start.check("start")
        self.end.check("end")
        if self.count() == 0:
            raise ConditionError("no conditions are given at either end; give at least one position y")
        if self.start.y is None and self.end.y is None:
            raise ConditionError(
                "no position is given: set start.y or end.y (the other conditions fix y only up to a constant)"
            )

    def count(self) -> int:
        """``m``, the total number of scalar conditions (Table 1)."""
        return self.start.count() + self.end.count()

    def has_rate(self) -> bool:
        """True if a condition on :math:`d\\kappa/dl` (smooth curvature or a rate) is imposed."""
        return self.start.curvature_rate is not None or self.end.curvature_rate is not None

    def minimal_degree(self) -> int:
        """The minimal Bézier degree ``n = m - 1`` (Table 2)."""
        return self.count() - 1

    def bspline_layout(self) -> tuple[int, int]:
        """Default B-spline ``(degree, internal knot count)`` (Table 2).

        Cubic (C2 inside) for G2 data, quartic (C3 inside) once any condition on
        dκ/dl is imposed; never above the Bézier degree ``m - 1``.  Internal
        knots: ``m - (degree + 1)``.
        """
        degree = min(bspline_degree_for(self), self.count() - 1)
        return degree, self.count() - degree - 1

    def mirrored(self) -> "Conditions":
        """The same transition seen from the end: x → Δ − x (angles and rates change sign)."""

        def flip(c: EndCondition) -> EndCondition:
            return EndCondition(
                y=c.y,
                angle=None if c.angle is None else -c.angle,
                curvature=c.curvature,
                curvature_rate=None if c.curvature_rate is None else -c.curvature_rate,
                given_radius=c.given_radius,
            )

        return Conditions(self.delta, flip(self.end), flip(self.start), self.case)


def bspline_degree_for(conditions: Conditions) -> int:
    """The paper's B-spline degree: 3 for G2 data, 4 once a dκ/dl condition is imposed."""
    return 4 if conditions.has_rate() else 3


REQUIRED = object()

#: The paper's cases (Table 1): per end, the imposed quantities, each either
#: REQUIRED (a value the user gives) or a fixed number.  ``start.y`` defaults
#: to 0, the paper's local frame.
CASES: dict[str, tuple[dict, dict, str]] = {
    "a": ({"y": 0.0, "angle": REQUIRED, "curvature": 0.0}, {"angle": 0.0, "curvature": REQUIRED},
          "line (G2) to circle with a horizontal end tangent, free end position; Kobryń (2011)"),
    "b": ({"y": 0.0, "angle": REQUIRED, "curvature": REQUIRED}, {"y": REQUIRED, "angle": REQUIRED},
          "G2 at the start, position and tangent at the end; Kobryń (2016a)"),
    "c": ({"y": 0.0, "angle": REQUIRED, "curvature": REQUIRED},
          {"y": REQUIRED, "angle": REQUIRED, "curvature": REQUIRED},
          "G2 Hermite interpolation at both ends; Kobryń (2016a)"),
    "d": ({"y": 0.0, "angle": REQUIRED, "curvature": 0.0, "curvature_rate": 0.0},
          {"angle": 0.0, "curvature": REQUIRED, "curvature_rate": 0.0},
          "line (G3) to circle with smooth curvature, horizontal end tangent; Kobryń (2011)"),
    "e": ({"y": 0.0, "angle": REQUIRED, "curvature": 0.0, "curvature_rate": 0.0},
          {"y": REQUIRED, "angle": REQUIRED, "curvature": 0.0, "curvature_rate": 0.0},
          "line to line with smooth curvature (G3) at both ends; Kobryń (2011)"),
}


def preset(case: str, delta: float, start: EndCondition | None = None, end: EndCondition | None = None) -> Conditions:
    """Conditions of the paper's case ``a``–``e`` (Table 1), filling its fixed values.

    ``start`` and ``end`` carry the values the case leaves to the user; giving a
    quantity the case does not impose, or leaving out one it needs, is an error.
    A fixed quantity (for example κ0 = 0 in case e) may be given only with its
    fixed value.

    >>> c = preset("e", 1030.67, EndCondition(angle=25.0), EndCondition(y=0.0, angle=-30.0))
    >>> c.count(), c.minimal_degree(), c.bspline_layout()
    (8, 7, (4, 3))
    """
    key = str(case).strip().lower()
    if key not in CASES:
        raise ConditionError(f"case = {case!r} is not one of the paper's cases; valid: a, b, c, d, e")
    ends = []
    for label, pattern, given in (("start", CASES[key][0], start), ("end", CASES[key][1], end)):
        given = given or EndCondition()
        values = {}
        for name in QUANTITIES:
            value = getattr(given, name)
            want = pattern.get(name)
            if want is None:
                if value is not None:
                    raise ConditionError(
                        f"case {key} leaves {label}.{name} free, but {label}.{name} = {value:g} is given; "
                        f"case {key} imposes {label}: {', '.join(pattern)}"
                    )
                continue
            if want is REQUIRED:
                if value is None:
                    raise ConditionError(f"case {key} needs {label}.{name}; it imposes {label}: {', '.join(pattern)}")
                values[name] = value
            elif value is None or (label == "start" and name == "y"):
                values[name] = want if value is None else value
            elif value != want:
                raise ConditionError(
                    f"case {key} fixes {label}.{name} = {want:g}, but {value:g} is given; leave it out"
                )
            else:
                values[name] = value
        if given.given_radius is not None and values.get("curvature") == given.curvature:
            values["given_radius"] = given.given_radius
        ends.append(replace(EndCondition(), **values))
    return Conditions(delta, ends[0], ends[1], case=key)
