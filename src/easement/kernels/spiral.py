r"""The transition families as curvature laws, and their positions: pure, vectorised kernels.

A transition of length :math:`L` from curvature :math:`\kappa_0` to
:math:`\kappa_1` (1/m, positive to the left; either may be 0, and they may
differ in sign) follows its family's *normalised law* :math:`f(t)`,
:math:`t = s/L`:

.. math::
   \kappa(s) = \kappa_0 + (\kappa_1 - \kappa_0)\, f(t) - \frac{c}{L^2} f''(t),
   \qquad
   \theta(s) = \kappa_0 s + (\kappa_1 - \kappa_0)\, L\, F(t) - \frac{c}{L} f'(t),

with :math:`F(t) = \int_0^t f`, the heading θ measured from the start tangent
and :math:`c = h\,\Delta\psi` (m) the Viennese bend's coupling of the cant to
the height of the centre of gravity (0 for every other family, see below).

========================  =============================================  ====================
family                    f(t)                                           IFC 4.3 PredefinedType
========================  =============================================  ====================
``clothoid``              t                                              CLOTHOID
``bloss``                 3t² − 2t³                                      BLOSSCURVE
``helmert`` (Schramm)     2t² (t ≤ ½), 1 − 2(1 − t)² (t > ½)             HELMERTCURVE
``cosine``                (1 − cos πt)/2                                 COSINECURVE
``sine`` (Klein)          t − sin(2πt)/(2π)                              SINECURVE
``viennese-bend``         35t⁴ − 84t⁵ + 70t⁶ − 20t⁷                      VIENNESEBEND
========================  =============================================  ====================

Each law has f(0) = 0, f(1) = 1 and f(t) + f(1 − t) = 1, so F(1) = ½ and the
total deflection is :math:`(\kappa_0 + \kappa_1) L / 2` for every family; all
but the clothoid have f'(0) = f'(1) = 0 (the curvature joins its neighbours
with zero rate: G2 with continuous dκ/ds), the sine and the Viennese bend also
f''(0) = f''(1) = 0.

**The Viennese bend** (Wiener Bogen®) as IFC 4.3 defines it
(``IfcAlignmentHorizontalSegmentTypeEnum`` VIENNESEBEND, buildingSMART
IFC4.3.x-development, ``docs/schemas/resource/IfcGeometricConstraintResource/
Types/IfcAlignmentHorizontalSegmentTypeEnum.md``): the bank angle follows the
same law, :math:`\psi(s) = \psi_1 + \Delta\psi\, f(t)`, and the curvature
gains the term :math:`-420\,(h\,\Delta\psi/L^2)\,(1 - 4t + 5t^2 - 2t^3)\,t^2`,
which is exactly :math:`-(h \Delta\psi / L^2) f''(t)` since
:math:`f''(t) = 420\,t^2 (1-t)^2 (1-2t)`: the centre of gravity, at height
:math:`h` above the track (``GravityCenterLineHeight``), moves sideways by
:math:`h\psi`, and the track is bent so that *its* path follows the law.  The
term vanishes with its slope at both ends and integrates to 0, so end
curvatures, end headings and G2 are those of the plain law.  IFC maps the cant
:math:`D` (right rail minus left rail) to the angle by :math:`\psi = D/b`
(b the rail head distance; R. Brice, *IFC Alignment Geometry Implementation
Guide*, section 2, "Viennese Transition Curve", whose cant factor
:math:`-420\,(h/L)\,\Delta\psi` is :math:`L` times our term's coefficient).
Here ``cant_term`` is :math:`c = h\,\Delta\psi` in metres (0 by default).

**Positions** :math:`x(s) = \int_0^s \cos\theta`, :math:`y(s) = \int_0^s \sin\theta`
in the start's frame (origin at the start, x along the start tangent, y to
the left):

* the clothoid through Fresnel integrals (``scipy.special.fresnel``), also
  with κ0 ≠ 0 (compound and reverse): completing the square,
  :math:`\theta = a (s + s_0)^2 - a s_0^2` with :math:`a = \Delta\kappa/(2L)`,
  :math:`s_0 = \kappa_0 L / \Delta\kappa`, is a shifted standard clothoid of
  scale :math:`k = \sqrt{\pi L / |\Delta\kappa|}`.  The differences of Fresnel
  values lose :math:`k \times 10^{-16}` m to rounding, so where
  :math:`k >` :data:`FRESNEL_SCALE_LIMIT` (a curvature change of a few 1e-5 1/m
  over a kilometre, nearly an arc) the quadrature below is used instead;
* every other family (and those clothoids) by composite Gauss–Legendre
  quadrature: :data:`NODES` nodes on each of an even number of equal panels
  (so t = ½, where Helmert's law changes branch, is a panel end; at least
  :data:`MIN_PANELS`) no wider than :data:`PANEL_WIDTH` m nor than 1/max|κ|,
  and one more rule from the panel's start to each station.

**The error bound of the quadrature** (:func:`quadrature_bound`).  On each
panel :math:`[a, a + h]` the integrand :math:`e^{i\theta(s)}` is analytic in the
ellipse :math:`E_\rho` with foci :math:`a, a+h` (semi-minor axis
:math:`b = \tfrac h4(\rho - \rho^{-1})`), where :math:`|e^{i\theta(z)}|
= e^{-\operatorname{Im}\theta(z)} \le e^{bK}`, :math:`K` bounding
:math:`|\kappa|` there (θ is real on the real axis, and
:math:`|\operatorname{Im}\theta(x + iy)| \le |y| \max|\kappa|` on the
vertical segment).  Gauss–Legendre with n nodes then errs by at most
:math:`\tfrac h2 \cdot \tfrac{64}{15} e^{bK} \rho^{-2n} / (\rho^2 - 1)` in
each of x and y (Trefethen, *Approximation Theory and Approximation Practice*,
Theorem 19.3), the same for any part of the panel.  :math:`K` is bounded in
closed form from the law's coefficients on a rectangle holding every such
ellipse (:func:`law_modulus_bound`), ρ is chosen to minimise the bound, and a
station's error is at most the panel count times the largest panel's.  For
L ≤ 1000 m and |κ| ≤ 1/50 1/m the bound is below 1e-12 m (1e-13 m at worst, a
Viennese bend reversing from 1/50 to −1/50 over 300 m; tests/kernels/test_spiral.py
checks it over the range and measures the errors against ``scipy.integrate.solve_ivp``
and ``quad``): what remains is rounding, about 1e-13 m at 1 km.

>>> t = np.array([0.0, 0.25, 0.5, 1.0])
>>> law("bloss", t).tolist(), law("bloss", t, -1).tolist()
([0.0, 0.15625, 0.5, 1.0], [0.0, 0.013671875, 0.09375, 0.5])
>>> x, y = position("clothoid", np.array([100.0]), 100.0, 0.0, 1 / 300)
>>> round(float(x[0]), 9), round(float(y[0]), 9)
(99.722579218, 5.544542366)
"""

from __future__ import annotations

import math
from types import MappingProxyType

import numpy as np
from scipy import special

from . import geometry
from .quadrature import gauss_legendre, integrate

__all__ = [
    "FAMILY_NAMES",
    "largest_curvature",
    "NODES",
    "PANEL_WIDTH",
    "MIN_PANELS",
    "FRESNEL_SCALE_LIMIT",
    "law",
    "LAW_DERIVATIVE_BOUNDS",
    "LAW_BREAKS",
    "law_modulus_bound",
    "heading",
    "curvature",
    "curvature_rate",
    "position",
    "uses_fresnel",
    "quadrature_bound",
    "cubic_parabola",
    "cubic_parabola_coefficient",
    "cubic_parabola_length",
    "cubic_parabola_abscissa",
    "cubic_parabola_tangent_length",
    "cubic_parabola_curvature",
    "cubic_parabola_curvature_rate",
]

#: The families defined by a curvature law f(t), in the order of the module's table.
FAMILY_NAMES = ("clothoid", "bloss", "helmert", "cosine", "sine", "viennese-bend")

#: Gauss–Legendre nodes per panel of the position quadrature.
NODES = 10

#: Widest panel of the position quadrature, m (and never wider than 1/max|κ|).
PANEL_WIDTH = 50.0

#: Fewest panels of the position quadrature (an even number).
MIN_PANELS = 8

#: Largest clothoid scale k = sqrt(πL/|Δκ|) (m) evaluated through Fresnel integrals; beyond it, the quadrature.
FRESNEL_SCALE_LIMIT = 1.0e4

_CHUNK = 1 << 14  # stations per block of the quadrature (block × NODES values at a time)
_PI = math.pi


# ----------------------------------------------------------------------- the laws
def _clothoid(t, derivative):
    if derivative == -1:
        return 0.5 * t * t
    if derivative == 0:
        return t * 1.0
    if derivative == 1:
        return np.ones_like(t)
    return np.zeros_like(t)


def _bloss(t, derivative):
    if derivative == -1:
        return t * t * t * (1.0 - 0.5 * t)
    if derivative == 0:
        return t * t * (3.0 - 2.0 * t)
    if derivative == 1:
        return 6.0 * t * (1.0 - t)
    if derivative == 2:
        return 6.0 - 12.0 * t
    return np.full_like(t, -12.0)


def _helmert(t, derivative):
    first = t <= 0.5
    u = 1.0 - t
    if derivative == -1:
        return np.where(first, 2.0 * t * t * t / 3.0, t - 0.5 + 2.0 * u * u * u / 3.0)
    if derivative == 0:
        return np.where(first, 2.0 * t * t, 1.0 - 2.0 * u * u)
    if derivative == 1:
        return np.where(first, 4.0 * t, 4.0 * u)
    if derivative == 2:
        return np.where(first, 4.0, -4.0)
    return np.zeros_like(t)


def _cosine(t, derivative):
    if derivative == -1:
        return 0.5 * t - np.sin(_PI * t) / (2.0 * _PI)
    if derivative == 0:
        return 0.5 * (1.0 - np.cos(_PI * t))
    if derivative == 1:
        return 0.5 * _PI * np.sin(_PI * t)
    if derivative == 2:
        return 0.5 * _PI * _PI * np.cos(_PI * t)
    return -0.5 * _PI**3 * np.sin(_PI * t)


def _sine(t, derivative):
    w = 2.0 * _PI
    if derivative == -1:
        return 0.5 * t * t + (np.cos(w * t) - 1.0) / (w * w)
    if derivative == 0:
        return t - np.sin(w * t) / w
    if derivative == 1:
        return 1.0 - np.cos(w * t)
    if derivative == 2:
        return w * np.sin(w * t)
    return w * w * np.cos(w * t)


def _reflected(half):
    """A point-symmetric law (f(t) + f(1 − t) = 1) evaluated from the nearer end, where its power form cancels
    least: f(t) = 1 − f(1 − t), F(t) = t − ½ + F(1 − t), f′ and f‴ even and f″ odd about t = ½."""
    def law(t, derivative):
        far = t > 0.5
        value = half(np.where(far, 1.0 - t, t), derivative)
        if derivative == -1:
            return np.where(far, t - 0.5 + value, value)
        if derivative == 0:
            return np.where(far, 1.0 - value, value)
        return np.where(far, -value, value) if derivative == 2 else value
    return law


def _viennese_power(t, derivative):
    u = 1.0 - t
    if derivative == -1:
        return t**5 * (7.0 - 14.0 * t + 10.0 * t * t - 2.5 * t**3)
    if derivative == 0:
        return t**4 * (35.0 - 84.0 * t + 70.0 * t * t - 20.0 * t**3)
    if derivative == 1:
        return 140.0 * (t * u) ** 3
    if derivative == 2:
        return 420.0 * (t * u) ** 2 * (1.0 - 2.0 * t)
    return 840.0 * t * u * ((1.0 - 2.0 * t) ** 2 - t * u)


_viennese = _reflected(_viennese_power)

_LAWS = {"clothoid": _clothoid, "bloss": _reflected(_bloss), "helmert": _helmert, "cosine": _cosine, "sine": _sine,
         "viennese-bend": _viennese}


def law(family: str, t, derivative: int = 0) -> np.ndarray:
    r"""The normalised law of ``family`` at ``t`` (an array, any shape): f, its derivatives, or F = ∫₀ᵗ f.

    Parameters
    ----------
    family : str
        One of :data:`FAMILY_NAMES`.
    t : array_like
        Normalised arc length s/L; the formulas hold on [0, 1] and continue
        analytically beyond it (Helmert's by the half that t falls in).
    derivative : int
        0 for f, 1, 2 or 3 for f', f'', f''' (Helmert's f'' is −4 after t = ½
        and 4 up to it, t = ½ included), −1 for the integral F.
    """
    t = np.asarray(t, dtype=float)
    return _LAWS[family](t, derivative)


#: Upper bounds of :math:`|f'|, |f''|, |f'''|, |f''''|` over :math:`t \in [0, 1]` of each curvature law
#: (:func:`law`); Helmert's f''' and f'''' are 0 on each half.  All but the Viennese bend's f'' are the maxima
#: themselves (derived in :func:`easement.approximation.approximate_curve`, which certifies its B-splines with
#: them; tests/test_approximation_spirals.py samples every law against them).
LAW_DERIVATIVE_BOUNDS = MappingProxyType({
    "clothoid": (1.0, 0.0, 0.0, 0.0),
    "bloss": (1.5, 6.0, 12.0, 0.0),
    "helmert": (2.0, 4.0, 0.0, 0.0),
    "cosine": (math.pi / 2, math.pi**2 / 2, math.pi**3 / 2, math.pi**4 / 2),
    "sine": (2.0, 2.0 * math.pi, 4.0 * math.pi**2, 8.0 * math.pi**3),
    "viennese-bend": (140.0 / 64.0, 420.0 / 16.0 * 0.64 / math.sqrt(5.0), 52.5, 840.0),
})

#: Where a law has fewer than four continuous derivatives inside (0, 1): Helmert's change of branch.
LAW_BREAKS = MappingProxyType({"helmert": (0.5,)})

#: The polynomial laws in the power basis of t (Helmert by halves), for :func:`law_modulus_bound`.
_POLYNOMIALS = {
    "clothoid": np.polynomial.Polynomial([0.0, 1.0]),
    "bloss": np.polynomial.Polynomial([0.0, 0.0, 3.0, -2.0]),
    "helmert": np.polynomial.Polynomial([0.0, 0.0, 2.0]),
    "helmert, second half": np.polynomial.Polynomial([-1.0, 4.0, -2.0]),
    "viennese-bend": np.polynomial.Polynomial([0.0, 0.0, 0.0, 0.0, 35.0, -84.0, 70.0, -20.0]),
}


def _taylor_bound(p, centre, radius):
    """max |p| over the disc |t − centre| <= radius: the sum of the moduli of p's Taylor terms at the centre."""
    total = np.zeros_like(radius)
    for j in range(p.degree() + 1):
        total = total + abs(p.deriv(j)(centre) / math.factorial(j)) * radius**j
    return total


def _trig_bound(phase, radius):
    """max |cos| and max |sin| of phase + d over |d| <= radius (an array), by the addition theorem."""
    with np.errstate(over="ignore"):
        ch, sh = np.cosh(radius), np.sinh(radius)
    c, s = abs(math.cos(phase)), abs(math.sin(phase))
    return c * ch + s * sh, s * ch + c * sh


def law_modulus_bound(family: str, centre: float, radius) -> tuple[np.ndarray, np.ndarray]:
    r"""Upper bounds of |f| and |f''| over the complex disc :math:`|t - c| \le r` (``radius`` an array).

    For the polynomial laws the sum of the moduli of the Taylor terms at the
    centre; for the cosine and sine laws the addition theorem with
    :math:`|\cos(x+d)|, |\sin(x+d)| \le |\cos x| \cosh|d| + |\sin x| \sinh|d|` (and
    crosswise).  Helmert's law is the polynomial of the half holding the
    centre (its analytic continuation).  Used by :func:`quadrature_bound`.
    """
    radius = np.asarray(radius, dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):  # a huge disc bounds by inf, which no ρ then chooses
        return _modulus_bound(family, centre, radius)


def _modulus_bound(family, centre, radius):
    if family == "cosine":
        cos_bound, _ = _trig_bound(_PI * centre, _PI * radius)
        return 0.5 * (1.0 + cos_bound), 0.5 * _PI * _PI * cos_bound
    if family == "sine":
        w = 2.0 * _PI
        _, sin_bound = _trig_bound(w * centre, w * radius)
        return abs(centre) + radius + sin_bound / w, w * sin_bound
    key = "helmert, second half" if family == "helmert" and centre > 0.5 else family
    p = _POLYNOMIALS[key]
    return _taylor_bound(p, centre, radius), _taylor_bound(p.deriv(2), centre, radius)


# ------------------------------------------------------- heading, curvature, rate
def heading(family: str, s, length: float, start_curvature: float, end_curvature: float,
            cant_term: float = 0.0) -> np.ndarray:
    r"""Heading θ(s) − θ(0) (radians, counter-clockwise) at arc lengths ``s`` (m, any shape).

    :math:`\theta = \kappa_0 s + \Delta\kappa\, L\, F(s/L) - (c/L)\, f'(s/L)`.
    """
    s = np.asarray(s, dtype=float)
    t = s / length
    out = start_curvature * s + (end_curvature - start_curvature) * length * law(family, t, -1)
    if cant_term:
        out = out - (cant_term / length) * law(family, t, 1)
    return out


def curvature(family: str, s, length: float, start_curvature: float, end_curvature: float,
              cant_term: float = 0.0) -> np.ndarray:
    r"""Curvature κ(s) (1/m): :math:`\kappa_0 + \Delta\kappa\, f(s/L) - (c/L^2) f''(s/L)`."""
    t = np.asarray(s, dtype=float) / length
    out = start_curvature + (end_curvature - start_curvature) * law(family, t)
    if cant_term:
        out = out - (cant_term / (length * length)) * law(family, t, 2)
    return out


def curvature_rate(family: str, s, length: float, start_curvature: float, end_curvature: float,
                   cant_term: float = 0.0) -> np.ndarray:
    r"""dκ/ds (1/m²): :math:`\Delta\kappa\, f'(s/L) / L - (c/L^3) f'''(s/L)`."""
    t = np.asarray(s, dtype=float) / length
    out = (end_curvature - start_curvature) / length * law(family, t, 1)
    if cant_term:
        out = out - (cant_term / length**3) * law(family, t, 3)
    return out


# ------------------------------------------------------------------- positions
def largest_curvature(family: str, length: float, k0: float, k1: float, cant_term: float = 0.0) -> float:
    """max |κ| (1/m) over the transition: an upper bound (the law stays in [0, 1]) plus the cant term's largest
    value (on 1001 points of f''), which sets the quadrature's panel width (:data:`PANEL_WIDTH` or 1/max |κ|)."""
    extra = abs(cant_term) / (length * length) * float(np.max(np.abs(law(family, np.linspace(0, 1, 1001), 2))))
    return max(abs(k0), abs(k1)) + extra


def _panel_count(family, length, k0, k1, cant_term) -> int:
    width = PANEL_WIDTH
    kmax = largest_curvature(family, length, k0, k1, cant_term)
    if kmax > 0.0:
        width = min(width, 1.0 / kmax)
    return max(MIN_PANELS, 2 * math.ceil(length / (2.0 * width)))


def _quadrature(family, s, length, k0, k1, cant_term, nodes: int):
    """x(s), y(s) by composite Gauss–Legendre (see the module's text), s a flat array inside [0, L]."""
    count = _panel_count(family, length, k0, k1, cant_term)
    edges = length * (np.arange(count + 1) / count)
    u, w = gauss_legendre(nodes)
    h = length / count
    sn = edges[:-1, None] + h * u[None, :]
    th = heading(family, sn, length, k0, k1, cant_term)
    cx = np.concatenate(([0.0], np.cumsum(h * (np.cos(th) @ w))))
    cy = np.concatenate(([0.0], np.cumsum(h * (np.sin(th) @ w))))
    x = np.empty_like(s)
    y = np.empty_like(s)
    for lo in range(0, s.size, _CHUNK):
        part = s[lo:lo + _CHUNK]
        j = np.clip(np.floor(part / h).astype(np.intp), 0, count - 1)
        a = edges[j]
        width = part - a
        th = heading(family, a[:, None] + width[:, None] * u[None, :], length, k0, k1, cant_term)
        x[lo:lo + _CHUNK] = cx[j] + width * (np.cos(th) @ w)
        y[lo:lo + _CHUNK] = cy[j] + width * (np.sin(th) @ w)
    return x, y


def uses_fresnel(length: float, start_curvature: float, end_curvature: float) -> bool:
    """Whether :func:`position` takes this clothoid through Fresnel integrals (k <= :data:`FRESNEL_SCALE_LIMIT`)."""
    change = abs(end_curvature - start_curvature)
    return change > 0.0 and _PI * length / change <= FRESNEL_SCALE_LIMIT**2


def _clothoid_fresnel(s, length, k0, k1):
    r"""x(s), y(s) of a clothoid through Fresnel integrals (scipy's S, C with argument πτ²/2)."""
    dk = k1 - k0
    a = dk / (2.0 * length)
    sign = 1.0 if a > 0.0 else -1.0
    scale = math.sqrt(_PI / (2.0 * abs(a)))  # k/√2·√2: τ = u / scale
    s0 = k0 * length / dk
    theta_c = a * s0 * s0
    sa, ca = special.fresnel(s0 / scale)
    sb, cb = special.fresnel((s + s0) / scale)
    dc, ds = cb - ca, sb - sa
    cos_c, sin_c = math.cos(theta_c), math.sin(theta_c)
    x = scale * (dc * cos_c + sign * ds * sin_c)
    y = scale * (sign * ds * cos_c - dc * sin_c)
    return x, y


def position(family: str, s, length: float, start_curvature: float, end_curvature: float,
             cant_term: float = 0.0, nodes: int = NODES) -> tuple[np.ndarray, np.ndarray]:
    r"""The point at arc lengths ``s`` (m, any shape, in [0, L]) in the start's frame: ``(x, y)`` arrays of that shape.

    The clothoid through Fresnel integrals where its scale allows
    (:data:`FRESNEL_SCALE_LIMIT`), everything else by the bounded quadrature
    (:func:`quadrature_bound`).  ``nodes`` is the Gauss–Legendre rule per panel.
    """
    s = np.asarray(s, dtype=float)
    flat = s.reshape(-1)
    if family == "clothoid" and not cant_term and uses_fresnel(length, start_curvature, end_curvature):
        x, y = _clothoid_fresnel(flat, length, start_curvature, end_curvature)
    else:
        x, y = _quadrature(family, flat, length, start_curvature, end_curvature, cant_term, nodes)
    return x.reshape(s.shape), y.reshape(s.shape)


def quadrature_bound(family: str, length: float, start_curvature: float, end_curvature: float,
                     cant_term: float = 0.0, nodes: int = NODES) -> float:
    r"""An upper bound (m) of the quadrature's error in x and in y at any station (the module's text derives it).

    For each panel and each ρ of a grid, :math:`K` bounds |κ| on the disc
    around the panel's centre that holds the rectangle
    :math:`[a - b, a + h + b] \times [-b, b]` (every ellipse of semi-minor axis
    b around any part of the panel lies in it); the smallest bound over ρ is
    the panel's.  Rounding is not included (about 1e-16 of the length per panel).
    """
    count = _panel_count(family, length, start_curvature, end_curvature, cant_term)
    h = length / count
    dk = abs(end_curvature - start_curvature)
    k0 = abs(start_curvature)
    rho = np.geomspace(1.01, 1.0e4, 600)
    b = 0.25 * h * (rho - 1.0 / rho)
    radius = np.hypot(0.5 * h + b, b) / length  # in t: the disc around the panel's centre holding the rectangle
    worst = 0.0
    for j in range(count):
        centre = (j + 0.5) * h / length
        f_bound, f2_bound = law_modulus_bound(family, centre, radius)
        with np.errstate(over="ignore", invalid="ignore"):  # inf (and 0 × inf) where a disc is too large: not chosen
            k = k0 + dk * f_bound + abs(cant_term) / (length * length) * f2_bound
            error = 0.5 * h * (64.0 / 15.0) * np.exp(b * k - 2 * nodes * np.log(rho)) / (rho * rho - 1.0)
        worst = max(worst, float(np.nanmin(error)))
    return count * worst


# ------------------------------------------------------------ the cubic parabola
def cubic_parabola_coefficient(radius: float, length: float) -> float:
    r"""a of :math:`y = a x^3` for the nominal radius R (signed, m) and length L (m): :math:`a = 1/(6RL)`."""
    return 1.0 / (6.0 * radius * length)


def cubic_parabola(x, a: float, derivative: int = 0) -> np.ndarray:
    """:math:`y = a x^3` and its derivatives (1, 2, 3) at ``x`` (m, any shape)."""
    x = np.asarray(x, dtype=float)
    if derivative == 0:
        return a * x * x * x
    if derivative == 1:
        return 3.0 * a * x * x
    if derivative == 2:
        return 6.0 * a * x
    return np.full_like(x, 6.0 * a)


def _speed(a):
    return lambda u: np.sqrt(1.0 + (3.0 * a * u * u) ** 2)


def cubic_parabola_length(x, a: float) -> np.ndarray:
    r"""Arc length :math:`\int_0^x \sqrt{1 + 9a^2u^4}\,du` (m) of :math:`y = a x^3`, at ``x`` (m, any shape).

    Gauss–Legendre, 4 pieces of 20 nodes: the integrand is analytic with its
    nearest singularities at :math:`|u| = (3|a|)^{-1/2}`, beyond √2 times the
    largest x of a transition (where the slope 3ax² stays below ½), so the rule
    is exact to rounding.
    """
    x = np.asarray(x, dtype=float)
    flat = x.reshape(-1)
    return integrate(_speed(a), np.zeros_like(flat), flat, count=20, pieces=4).reshape(x.shape)


def cubic_parabola_abscissa(s, a: float, iterations: int = 50) -> np.ndarray:
    """The abscissa x (m) where the arc length of :math:`y = a x^3` from 0 reaches ``s`` (m, any shape): Newton.

    Each point stops once its step is below 4e-16 of max(|x|, 1 m) (five steps
    from x = s for a transition); only the points still moving are iterated.
    """
    s = np.asarray(s, dtype=float)
    target = s.reshape(-1)
    x = target.copy()
    active = np.arange(x.size)
    for _ in range(iterations):
        xa = x[active]
        step = (cubic_parabola_length(xa, a) - target[active]) / np.sqrt(1.0 + cubic_parabola(xa, a, 1) ** 2)
        x[active] = xa - step
        active = active[np.abs(step) > 4e-16 * np.maximum(np.abs(x[active]), 1.0)]
        if not active.size:
            break
    return x.reshape(s.shape)


def cubic_parabola_tangent_length(length: float, radius: float, iterations: int = 60) -> float:
    r"""The tangent length X (m) of the variant measured along the tangent whose arc length is ``length`` (m).

    With :math:`a = 1/(6RX)` the curve runs from x = 0 to x = X, and its arc
    length is :math:`X J(X)` with :math:`J = \int_0^1 \sqrt{1 + (X/2R)^2 v^4}\,dv`;
    the fixed point :math:`X \leftarrow L / J(X)` contracts (J grows slowly).
    """
    x = length
    for _ in range(iterations):
        a = cubic_parabola_coefficient(radius, x)
        new = length * x / float(cubic_parabola_length(np.array([x]), a)[0])
        if abs(new - x) <= 2e-16 * length:
            return new
        x = new
    return x


def cubic_parabola_curvature(x, a: float) -> np.ndarray:
    """κ (1/m) of :math:`y = a x^3` at ``x``: Eq. 16 (:func:`easement.kernels.geometry.curvature`)."""
    return geometry.curvature(cubic_parabola(x, a, 1), cubic_parabola(x, a, 2))


def cubic_parabola_curvature_rate(x, a: float) -> np.ndarray:
    """dκ/dl (1/m²) of :math:`y = a x^3` at ``x``: Eq. 16 (:func:`easement.kernels.geometry.curvature_rate`)."""
    return geometry.curvature_rate(cubic_parabola(x, a, 1), cubic_parabola(x, a, 2), cubic_parabola(x, a, 3))
