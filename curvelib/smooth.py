r"""The geodesic equation of Theorem 2.8 for smooth closed curves, evaluated spectrally.

.. math::

    c_{tt} &= G_c(c, c_t)\,c_t - \tfrac12 G_c(c_t, c_t)\,c \\
           &\quad + D_s^{-1}\pi_0\Big(\langle D_s c, D_s c_t\rangle D_s c_t \\
           &\qquad - \tfrac12|D_s c_t|^2 D_s c\Big)

on curves sampled at the grid :math:`\theta_j = 2\pi j/m`, with :math:`D_s = \partial_\theta/|c_\theta|`,
:math:`G_c(h,k) = \frac1{\ell_c}\int\langle D_s h, D_s k\rangle\,ds`,
:math:`\pi_0 k = k - \frac1{\ell_c}\int k\,ds` and :math:`D_s^{-1}` the mean-zero antiderivative
in arc length (Lemma 2.7).  Derivatives and antiderivatives are spectral (FFT), so for smooth
curves the right-hand side is accurate to round-off.

Open curves (Remark 4.4: :math:`S^1` replaced by :math:`[0, 2\pi]`, :math:`\pi_0` the identity) are
sampled at the Chebyshev-Lobatto points :math:`\theta_j = \pi(1 - \cos(\pi j/(m-1)))`
(:func:`chebyshev_angles`), translations factored out by the section
:math:`\int_0^{2\pi} c\,d\theta = 0`, and differentiated, integrated and antidifferentiated through
their Chebyshev interpolants (spectral for analytic data).  This module shares no code with the
polygon kernels of Theorem 4.8: evaluated along the exact geodesic of the basic mapping
(:func:`curvelib.planar.exact_smooth_geodesic`) it checks Theorem 2.8 independently.
"""

from __future__ import annotations

import numpy as np

from . import _kernels as kern
from ._validation import as_real_array, as_vertex_field, check_finite

__all__ = ["smooth_geodesic_acceleration", "chebyshev_angles"]

chebyshev_angles = kern.chebyshev_angles


def smooth_geodesic_acceleration(c, u, *, closed: bool = True) -> np.ndarray:
    r"""Right-hand side of the geodesic equation of Theorem 2.8 on a sampled smooth curve (open: Remark 4.4).

    Parameters
    ----------
    c : array_like, shape (m, d)
        Samples :math:`c(\theta_j)` of a smooth immersion, with zero mean (the equation lives on
        :math:`\mathrm{Imm}_0`: its term :math:`-\frac12 G(c_t,c_t)c` depends on the centroid).
        Closed: at :math:`\theta_j = 2\pi j/m`, mean over the grid zero.  Open: at the
        Chebyshev-Lobatto points :func:`chebyshev_angles`, :math:`\int_0^{2\pi} c\,d\theta = 0`.
    u : array_like, shape (m, d)
        Samples of the velocity :math:`c_t`.
    closed : bool
        ``False``: the open curve of Remark 4.4 (:math:`\pi_0` the identity, no closing condition).

    Returns
    -------
    ndarray, shape (m, d)
        :math:`c_{tt}` at the grid points (mean zero).

    Raises
    ------
    ValueError
        If ``c`` has non-zero mean or is not an immersion on the grid.

    Examples
    --------
    Rotations are isometries, so a circle rotating at unit angular speed, :math:`c(t) = R(t)c`,
    is a geodesic, and its acceleration is :math:`c_{tt} = -c`:

    >>> import numpy as np
    >>> th = 2 * np.pi * np.arange(64) / 64
    >>> c = np.stack([np.cos(th), np.sin(th)], 1)
    >>> u = np.stack([-np.sin(th), np.cos(th)], 1)
    >>> bool(np.allclose(smooth_geodesic_acceleration(c, u), -c))
    True
    """
    c = as_real_array(c, "c")
    if c.ndim != 2 or c.shape[0] < 4 or c.shape[1] < 2:
        raise ValueError(f"c must have shape (m, d) with m >= 4 and d >= 2, got {c.shape}")
    check_finite(c, "c")
    u = as_vertex_field(u, c.shape, "u")
    scale = float(np.abs(c).max())
    if not closed:
        return _open_acceleration(c, u, scale)
    if np.abs(c.mean(axis=0)).max() > 1e-10 * scale:
        raise ValueError("c must have zero mean (the equation of Theorem 2.8 lives on Imm_0)")
    m = c.shape[0]
    dtheta = 2 * np.pi / m
    c_theta, u_theta = kern.spectral_derivative(c), kern.spectral_derivative(u)
    speed = np.linalg.norm(c_theta, axis=1)
    if speed.min() <= 1e-12 * speed.max():
        raise ValueError("c is not an immersion on the grid: c_theta vanishes")
    length = speed.sum() * dtheta                     # trapezoidal rule: spectral for periodic integrands
    ds_c, ds_u = c_theta / speed[:, None], u_theta / speed[:, None]
    # G_c(h, k) = (1/L) int <D_s h, D_s k> ds, with ds = |c_theta| dtheta
    g_cu = np.einsum("ij,ij,i->", ds_c, ds_u, speed) * dtheta / length
    g_uu = np.einsum("ij,ij,i->", ds_u, ds_u, speed) * dtheta / length
    k = _pointwise_term(ds_c, ds_u)
    k -= (k * speed[:, None]).sum(axis=0) * dtheta / length          # pi_0
    # D_s^{-1}: the mean-zero h with h_theta = k |c_theta| (the integrand has zero mean after pi_0)
    h = kern.spectral_antiderivative(k * speed[:, None])
    return g_cu * u - 0.5 * g_uu * c + h


def _pointwise_term(ds_c, ds_u):
    """<D_s c, D_s c_t> D_s c_t - (1/2) |D_s c_t|^2 D_s c, pointwise, of shape (m, d)."""
    return np.einsum("ij,ij->i", ds_c, ds_u)[:, None] * ds_u - 0.5 * np.einsum("ij,ij->i", ds_u, ds_u)[:, None] * ds_c


def _open_acceleration(c, u, scale):
    """The open case of :func:`smooth_geodesic_acceleration` (samples at the Chebyshev-Lobatto angles)."""
    # loose: on a coarse grid the quadrature itself errs; a wrong section (the samples' mean) is off by O(1)
    if np.abs(kern.chebyshev_integral(c)).max() > 1e-6 * 2 * np.pi * scale:
        raise ValueError("c must satisfy int_0^{2 pi} c dtheta = 0 (the section of Remark 4.4 on Imm_0)")
    c_theta, u_theta = kern.chebyshev_derivative(c), kern.chebyshev_derivative(u)
    speed = np.linalg.norm(c_theta, axis=1)
    if speed.min() <= 1e-12 * speed.max():
        raise ValueError("c is not an immersion on the grid: c_theta vanishes")
    length = float(kern.chebyshev_integral(speed))
    ds_c, ds_u = c_theta / speed[:, None], u_theta / speed[:, None]
    # G_c(h, k) = (1/L) int <D_s h, D_s k> ds = (1/L) int <h_theta, k_theta> / |c_theta| dtheta
    g_cu = float(kern.chebyshev_integral(np.einsum("ij,ij->i", c_theta, u_theta) / speed)) / length
    g_uu = float(kern.chebyshev_integral(np.einsum("ij,ij->i", u_theta, u_theta) / speed)) / length
    k = _pointwise_term(ds_c, ds_u)
    # D_s^{-1} with pi_0 the identity: h_theta = k |c_theta|, h on the section int h dtheta = 0
    h = kern.chebyshev_antiderivative(k * speed[:, None])
    h -= kern.chebyshev_integral(h) / (2 * np.pi)
    return g_cu * u - 0.5 * g_uu * c + h
