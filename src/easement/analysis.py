r"""Differential geometry of a graph :math:`y(x)`: pure functions of derivative arrays.

All inputs are derivatives with respect to x (metres), as numpy arrays of one
shape; outputs have the same shape.

.. math::
   \theta = \arctan y', \qquad
   \kappa = \frac{y''}{(1 + y'^2)^{3/2}}, \qquad
   \frac{d\kappa}{dl} = \frac{y''' (1 + y'^2) - 3 y' y''^2}{(1 + y'^2)^{3}}, \qquad
   z = v^3 \frac{d\kappa}{dl}  \quad \text{(Eq. 16)}

The root-finding helpers locate sign changes of such functions on each
polynomial span to full double precision.
"""

from __future__ import annotations

import functools

import numpy as np

from .kernels import geometry
from .kernels import roots as roots_kernel

__all__ = [
    "curvature",
    "curvature_rate",
    "curvature_rate_numerator",
    "z",
    "radius",
    "unit_normal",
    "comb_tips",
    "sign_change_roots",
]


def _flat(func):
    """Evaluate on flat 1-d arrays and restore the shape.

    numpy's ``**`` on 0-d arrays and on arrays may round differently in the
    last bit; computing on 1-d arrays keeps scalar and array results identical.
    """

    @functools.wraps(func)
    def wrapper(*arrays, **kwargs):
        arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in arrays))
        shape = arrays[0].shape
        out = func(*(a.reshape(-1) for a in arrays), **kwargs)
        return out.reshape(shape + out.shape[1:])

    return wrapper


@_flat
def curvature(d1, d2):
    """Signed curvature κ in 1/m from y' and y'' (:func:`easement.kernels.geometry.curvature`)."""
    return geometry.curvature(d1, d2)


@_flat
def curvature_rate_numerator(d1, d2, d3):
    """The numerator of dκ/dl, with its sign and zeros (:func:`easement.kernels.geometry.rate_numerator`)."""
    return geometry.rate_numerator(d1, d2, d3)


@_flat
def curvature_rate(d1, d2, d3):
    """dκ/dl in 1/m² from the first three derivatives (Eq. 16; :func:`easement.kernels.geometry.curvature_rate`)."""
    return geometry.curvature_rate(d1, d2, d3)


def z(d1, d2, d3, speed):
    """Lateral change of acceleration :math:`z = v^3\\, d\\kappa/dl` in m/s³ (Eq. 16).

    ``speed`` is v in m/s (constant along the curve).
    """
    return _flat(geometry.z)(d1, d2, d3, float(speed) ** 3)


@_flat
def radius(kappa):
    """Signed radius R = 1/κ in metres, ``inf`` where κ = 0 (:func:`easement.kernels.geometry.radius`)."""
    return geometry.radius(kappa)


@_flat
def unit_normal(d1):
    """Left unit normal (−sin θ, cos θ), shape ``d1.shape + (2,)``: towards +y of the tangent."""
    d1 = np.asarray(d1, dtype=float)
    w = np.sqrt(1.0 + d1 * d1)
    return np.stack([-d1 / w, 1.0 / w], axis=-1)


def comb_tips(points, d1, kappa, scale):
    """Tips of the curvature comb: ``points − scale · κ · normal``.

    The teeth stand on the convex side, away from the centre of curvature, as
    CAD systems draw them; ``scale`` is in m² (metres of tooth per 1/m).
    """
    kappa = np.asarray(kappa, dtype=float)
    return np.asarray(points, dtype=float) - scale * kappa[..., None] * unit_normal(d1)


def sign_change_roots(f, a: float, b: float, hints=(), samples: int = 32, margin: float = 1e-7):
    """Points in (a, b) where the vectorized function ``f`` changes sign: ``(roots, before)``.

    The one-interval case of :func:`easement.kernels.roots.sign_change_roots`
    (which see): ``f`` sampled at ``samples`` evenly spaced interior points, at
    ``margin · (b − a)`` from each end, and at the ``hints``; every sign change
    refined to adjacent doubles; ``before`` is the sign of ``f`` just before
    each root.
    """
    hints = np.asarray(hints, dtype=float).reshape(-1)
    roots, before, _ = roots_kernel.sign_change_roots(lambda ids, x: f(x), a, b, hints, None, samples, margin)
    return roots, before
