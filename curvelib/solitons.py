r"""Momenta of polygons are sums of point masses (Lemma 4.6, Corollary 4.7).

For a piecewise linear velocity ``h`` on a polygon ``c``, the momentum
:math:`\check G_c(h) = -\frac1{\ell_c}D_s^2(h\,ds)` is the distribution
:math:`\sum_i\langle\alpha^i,\delta_{\theta^i}\rangle` with :math:`\alpha = ` ``momentum(c, h)``.
:func:`pair_momentum` evaluates :math:`\check G_c(h)(k) = G_c(h, k)` for a *smooth* test
field ``k`` from the integral of Definition 2.4 by Gauss-Legendre quadrature on
each edge, independently of the point-mass formula, so that the two can be compared.
"""

from __future__ import annotations

import numpy as np

from . import _kernels as kern
from ._validation import as_count, as_polygon, as_vertex_field, check_closed
from .metric import momentum

__all__ = ["grid", "point_masses", "pair_momentum", "random_trig_field"]


def grid(n: int, *, closed: bool = True) -> np.ndarray:
    r"""The uniform grid :math:`\theta^i = 2\pi i/n`, ``i = 0, ..., n - 1`` (Definition 3.1).

    ``closed=False``: the ``n`` vertices :math:`2\pi i/(n-1)` of an open polygon on :math:`[0, 2\pi]` (Remark 4.4).
    """
    closed = check_closed(closed)
    n = as_count(n, "n", 1 if closed else 2)
    return 2 * np.pi * np.arange(n) / (n if closed else n - 1)


def point_masses(c, h, *, closed: bool = True):
    r"""Positions and weights of the point masses of the momentum (Corollary 4.7).

    Returns
    -------
    theta : ndarray, shape (n,)
        The grid points :math:`\theta^i` (the vertices; they are carried along the flow).
    alpha : ndarray, shape (n, d)
        The weights :math:`\alpha^i` = ``momentum(c, h)``.
    """
    c = as_polygon(c, closed=closed)
    return grid(len(c), closed=closed), momentum(c, h, closed=closed)


def pair_momentum(c, h, k_theta, order: int = 10, *, closed: bool = True) -> float:
    r"""The momentum of ``h`` applied to a smooth test field: :math:`G_c(h, k)` by quadrature.

    .. math::

        G_c(h,k) &= \frac1{\ell_c}\int_{S^1}\frac{\langle h_\theta, k_\theta\rangle}{|c_\theta|}\,d\theta \\
                 &= \frac1{\ell_c}\sum_i \frac{\Delta\theta}{\ell^i} \\
                 &\qquad \cdot\int_{\theta^i}^{\theta^{i+1}}\langle h_\theta, k_\theta\rangle\,d\theta

    (:math:`|c_\theta| = \ell^i/\Delta\theta` on edge ``i``), with the integrals over each edge
    computed by ``order``-point Gauss-Legendre quadrature.  For a piecewise linear ``h``,
    :math:`h_\theta = (h^{i+1}-h^i)/\Delta\theta` on edge ``i``.

    Parameters
    ----------
    c : array_like, shape (n, d)
        Polygon.
    h : array_like, shape (n, d), or callable
        A piecewise linear velocity (its vertex values), or the derivative :math:`h_\theta` of
        any Lipschitz velocity as a callable from angles ``(m,)`` to values ``(m, d)`` (for the
        converse direction of Lemma 4.6: a velocity that is not piecewise linear has a momentum
        with an absolutely continuous part).
    k_theta : callable
        The derivative :math:`k_\theta` of a smooth :math:`2\pi`-periodic test field
        ``k``, mapping angles of shape ``(m,)`` to values of shape ``(m, d)``.  The point-mass
        formula predicts ``pair_momentum(c, h, k_theta) == (alpha * k(grid(n))).sum()``.
    order : int
        Gauss-Legendre points per edge.
    closed : bool
        ``False``: an open polygon (Remark 4.4); the test field need not be periodic, and the
        point masses include the two endpoints.

    Returns
    -------
    float
    """
    closed = check_closed(closed)
    c = as_polygon(c, closed=closed)
    h_theta = h if callable(h) else None
    if h_theta is None:
        h = as_vertex_field(h, c.shape, "h")
    if not callable(k_theta):
        raise TypeError(f"k_theta must be a callable of theta, got {type(k_theta).__name__}")
    d = c.shape[1]
    n = len(c) - (not closed)                # edges
    nodes, weights = np.polynomial.legendre.leggauss(order)
    th = 2 * np.pi * np.arange(n + 1) / n    # grid points including 2 pi
    half = 0.5 * (th[1:] - th[:-1])
    mid = 0.5 * (th[1:] + th[:-1])
    theta = (mid[:, None] + half[:, None] * nodes).ravel()
    values = np.asarray(k_theta(theta), dtype=float)
    if values.shape != (theta.size, d):
        raise ValueError(f"k_theta must return shape (m, {d}) for m angles, got {values.shape}")
    values = values.reshape(n, order, d)
    ell = kern.lengths(kern.edges(c, closed))
    dtheta = 2 * np.pi / n
    if h_theta is None:   # h_theta is constant on each edge: integrate k_theta alone
        integrand = np.einsum("id,iqd->iq", kern.edges(h, closed) / dtheta, values)
    else:
        hv = np.asarray(h_theta(theta), dtype=float)
        if hv.shape != (theta.size, d):
            raise ValueError(f"h must return shape (m, {d}) for m angles, got {hv.shape}")
        integrand = np.einsum("iqd,iqd->iq", hv.reshape(n, order, d), values)
    integral = integrand @ weights * half
    return float(np.sum(integral * dtheta / ell) / ell.sum())


def random_trig_field(rng, d: int, modes: int = 5):
    r"""A random smooth test field :math:`k(\theta) = \sum_{m \le M} a_m\cos m\theta + b_m\sin m\theta` and its derivative.

    Parameters
    ----------
    rng : numpy.random.Generator
    d : int
        Dimension of the values.
    modes : int
        Number of Fourier modes :math:`M`.

    Returns
    -------
    k, k_theta : callable
        Maps from angles ``(m,)`` to values ``(m, d)``, for :func:`pair_momentum`.
    """
    a, b = rng.normal(size=(2, modes, d))
    m = np.arange(1, modes + 1)

    def k(theta):
        return np.cos(np.outer(theta, m)) @ a + np.sin(np.outer(theta, m)) @ b

    def k_theta(theta):
        return (-np.sin(np.outer(theta, m)) * m) @ a + (np.cos(np.outer(theta, m)) * m) @ b

    return k, k_theta
