r"""The :math:`H^1` metric *without* the :math:`1/\ell_c` factor, for the last remark of Section 7.

.. math:: \tilde G_c(h, k) = \int_{S^1}\langle D_s h, D_s k\rangle\,ds = \ell_c\,G_c(h, k)
          = \sum_i \frac{\langle h^{i+1}-h^i, k^{i+1}-k^i\rangle}{\ell^i}

(the non scale-invariant metric of the paper's introduction).  Its geodesic equation on
polygons is derived here from the Euler-Lagrange equation of
:math:`E = \frac12\tilde G_c(u, u)`: with :math:`\tilde M_c = \ell_c\check G_c`,

.. math:: \tilde M_c\,c_{tt} = \partial_c E - (D_c\tilde M_c[u])\,u,
   \quad \partial_c E = D_s^*\Big(-\frac{|\delta u^i|^2}{2(\ell^i)^2}e^i\Big),
   \quad (D_c\tilde M_c[u])\,u = D_s^*\Big(-\frac{\langle e^i,\delta u^i\rangle}{(\ell^i)^2}\delta u^i\Big),

solved on :math:`\mathcal P^1_0` by :math:`c_{tt} = \check K_c(\cdot)/\ell_c`, all O(n).  In the plane
its geodesics are also known in closed form (flat metric :math:`2|\delta x|^2` on the cone of
the basic mapping, :func:`curvelib.planar.exact_planar_geodesic` with ``scale_invariant=False``),
which the tests compare with :func:`unscaled_shoot`.
"""

from __future__ import annotations

import numpy as np

from . import _kernels as kern
from ._integrate import integrate
from ._validation import as_polygon, as_times, as_vertex_field
from .metric import metric

__all__ = ["unscaled_metric", "unscaled_geodesic_acceleration", "unscaled_shoot"]


def unscaled_metric(c, h, k) -> float:
    r""":math:`\tilde G_c(h,k) = \ell_c\,G_c(h,k)` (introduction of the paper, non scale-invariant :math:`H^1`)."""
    c = as_polygon(c)
    return float(kern.lengths(kern.edges(c)).sum() * metric(c, h, k))


def _acceleration(c, u):
    e, du = kern.edges(c), kern.edges(u)
    ell = kern.lengths(e)
    ell2 = ell**2
    dE_dc = kern.d_s_adjoint(ell, (-0.5 * np.einsum("ij,ij->i", du, du) / ell2)[:, None] * e)
    dM_u = kern.d_s_adjoint(ell, (-np.einsum("ij,ij->i", e, du) / ell2)[:, None] * du)
    return kern.velocity(ell, dE_dc - dM_u) / ell.sum()


def unscaled_geodesic_acceleration(c, u) -> np.ndarray:
    r"""Acceleration of a geodesic of :math:`\tilde G` through the polygon ``c`` with velocity ``u`` (both ``(n, d)``, mean zero).

    Returns the mean-zero ``(n, d)`` array; O(n).  Unlike Theorem 4.8 for :math:`G`, it does
    not depend on the position of the centroid.
    """
    c = as_polygon(c)
    u = as_vertex_field(u, c.shape, "u")
    return _acceleration(c, u - u.mean(axis=0))


def unscaled_shoot(c0, u0, t, *, rtol=1e-10, atol=1e-12):
    r"""Geodesic of :math:`\tilde G` from ``(c0, u0)`` at times ``t`` with ``solve_ivp`` (DOP853).

    Returns ``(t, c)`` with ``c`` of shape ``(T, n, d)``, mean zero; raises ``RuntimeError`` if
    the solver fails (e.g. an edge collapses).
    """
    c0 = as_polygon(c0, "c0")
    u0 = as_vertex_field(u0, c0.shape, "u0")
    t = as_times(t)
    n, d = c0.shape
    c0, u0 = c0 - c0.mean(axis=0), u0 - u0.mean(axis=0)
    scale = float(kern.lengths(kern.edges(c0)).sum())

    def rhs(_t, y):
        c, u = y[: n * d].reshape(n, d), y[n * d:].reshape(n, d)
        return np.concatenate((u.ravel(), _acceleration(c, u).ravel()))

    run = integrate(rhs, t, np.concatenate((c0.ravel(), u0.ravel())), rtol=rtol, atol=atol * scale, method="DOP853")
    if run.status != "completed":
        raise RuntimeError(run.message)
    return run.t, run.y[:, : n * d].reshape(-1, n, d)
