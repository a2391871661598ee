r"""The :math:`H^1` metric *without* the :math:`1/\ell_c` factor, for the last remark of Section 7.

.. math::

    \tilde G_c(h, k) &= \int_{S^1}\langle D_s h, D_s k\rangle\,ds \\
                     &= \ell_c\,G_c(h, k) \\
                     &= \sum_i \frac{\langle h^{i+1}-h^i, k^{i+1}-k^i\rangle}{\ell^i}

(the non scale-invariant metric of the paper's introduction).  Its geodesic equation on
polygons is derived here from the Euler-Lagrange equation of
:math:`E = \frac12\tilde G_c(u, u)`: with :math:`\tilde M_c = \ell_c\check G_c`,

.. math::

    \tilde M_c\,c_{tt} &= \partial_c E - (D_c\tilde M_c[u])\,u, \\
    \partial_c E &= D_s^*\Big(-\frac{|\delta u^i|^2}{2(\ell^i)^2}e^i\Big), \\
    (D_c\tilde M_c[u])\,u &= D_s^*\Big(-\frac{\langle e^i,\delta u^i\rangle}{(\ell^i)^2}\delta u^i\Big),

solved on :math:`\mathcal P^1_0` by :math:`c_{tt} = \check K_c(\cdot)/\ell_c`, all O(n).  In the plane
its geodesics are also known in closed form (flat metric :math:`2|\delta x|^2` on the cone of
the basic mapping, :func:`curvelib.planar.exact_planar_geodesic` with ``scale_invariant=False``),
which the tests compare with :func:`unscaled_shoot`.
"""

from __future__ import annotations

import numpy as np

from . import _kernels as kern
from ._kernels import unscaled_acceleration
from ._validation import as_polygon, as_vertex_field
from .geodesic import shoot
from .metric import metric

__all__ = ["unscaled_metric", "unscaled_geodesic_acceleration", "unscaled_shoot"]


def unscaled_metric(c, h, k, *, closed: bool = True) -> float:
    r""":math:`\tilde G_c(h,k) = \ell_c\,G_c(h,k)` (introduction of the paper, non scale-invariant :math:`H^1`)."""
    c = as_polygon(c, closed=closed)
    return float(kern.lengths(kern.edges(c, closed)).sum() * metric(c, h, k, closed=closed))


def unscaled_geodesic_acceleration(c, u, *, closed: bool = True) -> np.ndarray:
    r"""Acceleration of a geodesic of :math:`\tilde G` through the polygon ``c`` with velocity ``u`` (both ``(n, d)``).

    Returns the ``(n, d)`` array with centroid zero; O(n).  Unlike Theorem 4.8 for :math:`G`, it
    does not depend on the position of the centroid.  ``closed=False``: an open polygon (Remark 4.4).
    """
    c = as_polygon(c, closed=closed)
    u = as_vertex_field(u, c.shape, "u")
    return unscaled_acceleration(c, u, closed)[0]


def unscaled_shoot(c0, u0, t, *, rtol=1e-10, atol=1e-12, closed: bool = True):
    r"""Geodesic of :math:`\tilde G` from ``(c0, u0)`` at times ``t``: ``curvelib.shoot(..., scale_invariant=False)``.

    Returns ``(t, c)`` with ``c`` of shape ``(T, n, d)``, centroid zero; raises ``RuntimeError`` if
    the solver stops (e.g. an edge collapses).
    """
    geo = shoot(c0, u0, t, rtol=rtol, atol=atol, closed=closed, scale_invariant=False)
    if not geo.success:
        raise RuntimeError(geo.message)
    return geo.t, geo.c
