r"""Eq. 16 once: curvature, its rate along the arc, z and the radius, from derivatives.

Every quantity easement reports about the shape of a curve comes from these
formulas, written once here and used by the single curve, the batch engine
(:mod:`easement.engine`), the alignment's elements and the compiled kernel
(:mod:`easement.kernels.compiled` builds its loop from these very functions,
compiled by numba).  They are plain arithmetic on their arguments, so they take
floats or numpy arrays alike and compile unchanged; the order of operations is
part of the definition.  Only +, −, ×, ÷ and √ are used, which IEEE 754 rounds
correctly in every implementation (scalar, SIMD, compiled), so a float, an array
and the compiled loop give the same bits; a power such as :math:`w^{1.5}` would
not (and costs several times as much).

For a graph :math:`y(x)`, with :math:`w = 1 + y'^2`:

.. math::
   \kappa = \frac{y''}{w^{3/2}}, \qquad
   N = y''' w - 3 y' y''^2, \qquad
   \frac{d\kappa}{dl} = \frac{N}{w^{3}}, \qquad
   z = v^3 \frac{d\kappa}{dl} \quad \text{(Eq. 16)},

and the zeros of :math:`dz/dx` are those of
:math:`N' w - 6 y' y'' N` with :math:`N' = y'''' w - 4 y' y'' y''' - 3 y''^3`.
For a parametric curve :math:`\mathbf r(t) = (x(t), y(t))`, with
:math:`c = x'y'' - y'x''` and :math:`s = |\mathbf r'|^2`:

.. math::
   \kappa = \frac{c}{s^{3/2}}, \qquad
   \frac{d\kappa}{dl} = \frac{c_1 s - 3 c\, (\mathbf r' \cdot \mathbf r'')}{s^{3}},
   \quad c_1 = x' y''' - y' x'''.

The radius is :math:`R = 1/\kappa`, :math:`+\infty` where κ = 0 (of either
sign: ``kappa + 0.0`` turns −0.0 into +0.0): :func:`radius`.

>>> float(curvature(0.0, 0.002)), float(radius(0.002)), float(radius(-0.0)), radius([0.0, -0.004]).tolist()
(0.002, 500.0, inf, [inf, -250.0])
>>> round(float(curvature_rate(0.0, 0.0, 1e-5)), 12), round(float(z(0.0, 0.0, 1e-5, 33.0 ** 3)), 6)
(1e-05, 0.35937)
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "slope_factor",
    "curvature_from",
    "curvature",
    "rate_numerator_from",
    "rate_numerator",
    "curvature_rate_from",
    "curvature_rate",
    "z_from_rate",
    "z",
    "radius",
    "radius_formula",
    "dz_numerator",
    "parametric_curvature",
    "parametric_rate",
    "FORMULAS",
]

#: The formulas, callees before callers: what :mod:`easement.kernels.compiled` compiles (numba) for its loop.
FORMULAS = ("slope_factor", "curvature_from", "curvature", "rate_numerator_from", "rate_numerator",
            "curvature_rate_from", "curvature_rate", "z_from_rate", "z", "radius_formula", "dz_numerator", "parametric_curvature",
            "parametric_rate")


def slope_factor(d1):
    """:math:`w = 1 + y'^2` (dimensionless): ds/dx squared."""
    return 1.0 + d1 * d1


def curvature_from(d2, w):
    """κ (1/m) from y'' and the slope factor ``w`` of :func:`slope_factor`: :math:`y'' / w^{3/2}`."""
    return d2 / (w * np.sqrt(w))


def curvature(d1, d2):
    """Signed curvature κ (1/m) of a graph from y' and y'' (1/m): :math:`y'' / w^{3/2}`."""
    return curvature_from(d2, slope_factor(d1))


def rate_numerator_from(d1, d2, d3, w):
    """:math:`N = y''' w - 3 y' y''^2` (1/m²) with ``w`` from :func:`slope_factor`."""
    return d3 * w - 3.0 * d1 * d2 * d2


def rate_numerator(d1, d2, d3):
    """:math:`N = y''' w - 3 y' y''^2` (1/m²): the numerator of dκ/dl, with its sign and zeros."""
    return rate_numerator_from(d1, d2, d3, slope_factor(d1))


def curvature_rate_from(numerator, w):
    """dκ/dl (1/m²) from the numerator N of :func:`rate_numerator_from` and ``w``: :math:`N / w^3`."""
    return numerator / (w * w * w)


def curvature_rate(d1, d2, d3):
    """dκ/dl (1/m²) of a graph from y', y'', y''' (Eq. 16): :math:`N / w^3`."""
    w = slope_factor(d1)
    return curvature_rate_from(rate_numerator_from(d1, d2, d3, w), w)


def z_from_rate(rate, v3):
    """Lateral change of acceleration :math:`z = v^3\\, d\\kappa/dl` (m/s³) from the curvature rate
    ``rate`` = dκ/dl (1/m², of any curve: a graph, a family's spiral) and ``v3`` = v³ (m³/s³), Eq. 16.

    The one spelling of the formula: :func:`z`, the batch engine and the families' and the twin's
    ``z(s, speed)`` call it.

    >>> float(z_from_rate(1e-5, 27.0))
    0.00027
    """
    return v3 * rate


def z(d1, d2, d3, v3):
    """Lateral change of acceleration :math:`z = v^3\\, d\\kappa/dl` (m/s³), ``v3`` = v³ in m³/s³ (Eq. 16)."""
    return z_from_rate(curvature_rate(d1, d2, d3), v3)


def radius_formula(kappa):
    """R = 1/κ (m), +∞ where κ = 0, as arithmetic: for numpy values under ``np.errstate(divide="ignore")``
    and for the compiled kernel (numba's numpy error model); :func:`radius` is the function to call."""
    return 1.0 / (kappa + 0.0)


def radius(kappa):
    """Signed radius R = 1/κ (m) from the curvature κ (1/m), a float or an array; +∞ where κ = 0."""
    with np.errstate(divide="ignore"):
        return radius_formula(np.asarray(kappa, dtype=float))[()]


def dz_numerator(d1, d2, d3, d4):
    """:math:`N' w - 6 y' y'' N`: zero where dz/dx is (a polynomial on each span of a spline)."""
    w = slope_factor(d1)
    n = rate_numerator_from(d1, d2, d3, w)
    dn = d4 * w - 4.0 * d1 * d2 * d3 - 3.0 * d2 * d2 * d2
    return dn * w - 6.0 * d1 * d2 * n


def parametric_curvature(cross, speed2):
    """κ (1/m) of a parametric curve from :math:`c = x'y'' - y'x''` and :math:`s = |\\mathbf r'|^2`."""
    return cross / (speed2 * np.sqrt(speed2))


def parametric_rate(cross, cross1, speed2, dot):
    """dκ/dl (1/m²) of a parametric curve from c, :math:`c_1 = x'y''' - y'x'''`, s and r'·r''."""
    return (cross1 * speed2 - 3.0 * cross * dot) / (speed2 * speed2 * speed2)
