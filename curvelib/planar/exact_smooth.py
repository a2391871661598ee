r"""The exact geodesic of a smooth planar curve (Section 7; open curves: Remark 4.4), the reference of convergence studies.

The closed forms of :mod:`curvelib.planar.exact_geodesic`, evaluated on a fine grid with spectral
differentiation and integration (closed curves) or Chebyshev interpolants and Gauss-Legendre
quadrature (open curves): the exact continuous geodesic, independent of the discretisation that
:mod:`curvelib.convergence` studies.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _kernels as kern
from .._validation import as_times, check_closed
from .exact_geodesic import ClosedLiftGeodesic
from .sphere import sphere_coefficients

__all__ = ["exact_smooth_geodesic", "SmoothGeodesic"]


@dataclass
class SmoothGeodesic:
    """The exact geodesic of a smooth planar curve on a fine grid (from :func:`exact_smooth_geodesic`).

    Attributes
    ----------
    theta : ndarray, shape (m,)
        Grid :math:`2\\pi j/m`.
    t : ndarray, shape (T,)
    c, c_theta : ndarray, shape (T, m, 2)
        The mean-zero curve and its derivative at the grid points.
    """

    theta: np.ndarray
    t: np.ndarray
    c: np.ndarray
    c_theta: np.ndarray
    min_speed: np.ndarray = field(repr=False, default=None)


def exact_smooth_geodesic(curve, velocity, t, m: int = 2**14, *, closed: bool = True, theta=None) -> SmoothGeodesic:
    r"""The exact geodesic of :math:`G` from a smooth planar curve (Section 7; open curves: Remark 4.4).

    Samples ``curve`` and ``velocity`` on ``m`` grid points, differentiates them
    spectrally, lifts :math:`w = \sqrt{2c_\theta}` with a continuous branch (the products
    entering the formula are periodic even when ``w`` is anti-periodic), applies the
    closed form of the module docstring with the (spectrally accurate) trapezoidal rule,
    and integrates :math:`c_\theta = w^2/2` spectrally.

    Open curves (``closed=False``): on :math:`[0, 2\pi]` the lift is unconstrained and the
    geodesic is :math:`w(t) = a(t)w_0 + b(t)\delta w_0` (see :func:`exact_planar_geodesic`), so

    .. math::

        c(t) &= a^2 c_0 + ab\,h \\
             &\quad + \tfrac12 b^2\int_0^\theta \frac{h_\theta^2}{2c_{0,\theta}}\,d\theta

    (products of complex numbers), free of the sign of the square root.  The derivatives come from Chebyshev interpolants of
    ``curve`` and ``velocity`` (degree 256, spectrally accurate for analytic data), the integrals
    from 8-point Gauss-Legendre quadrature on each of the ``m`` grid cells.

    Parameters
    ----------
    curve, velocity : callable
        Smooth maps from angles ``(k,)`` to points ``(k, 2)``, :math:`2\pi`-periodic if closed.
    t : array_like, shape (T,)
    m : int
        Grid size (a power of two is fastest); open curves are sampled at the ``m + 1`` points
        :math:`2\pi j/m`, ``j = 0, ..., m``.
    closed : bool
    theta : array_like, shape (k,), optional
        Open curves only: the angles in :math:`[0, 2\pi]` to sample the geodesic at (for instance
        :func:`curvelib.smooth.chebyshev_angles`) instead of the grid; the integrals still use the
        ``m`` cells.

    Returns
    -------
    SmoothGeodesic
    """
    if not (callable(curve) and callable(velocity)):
        raise TypeError("curve and velocity must be callables of theta")
    t = as_times(t)
    if not check_closed(closed):
        return _open_smooth_geodesic(curve, velocity, t, m, theta=theta)
    if theta is not None:
        raise ValueError("theta is for open curves; closed curves are sampled on the grid 2 pi j / m")
    theta = 2 * np.pi * np.arange(m) / m
    c = np.asarray(curve(theta), dtype=float)
    h = np.asarray(velocity(theta), dtype=float)
    if c.shape != (m, 2) or h.shape != (m, 2):
        raise ValueError(f"curve and velocity must return shape (m, 2), got {c.shape} and {h.shape}")
    ct = kern.spectral_derivative(c)
    ht = kern.spectral_derivative(h)
    z = ct[:, 0] + 1j * ct[:, 1]
    if np.abs(z).min() <= 1e-12 * np.abs(z).max():
        raise ValueError("curve is not an immersion: c_theta vanishes on the grid")
    w0 = np.sqrt(2 * np.abs(z)) * np.exp(0.5j * np.unwrap(np.angle(z)))
    dw0 = (ht[:, 0] + 1j * ht[:, 1]) / w0
    w = ClosedLiftGeodesic(w0, dw0)(t - t[0])
    half_w2 = 0.5 * w**2
    c_theta = np.stack([half_w2.real, half_w2.imag], -1)
    curve_t = kern.spectral_antiderivative(c_theta)
    return SmoothGeodesic(theta=theta, t=t, c=curve_t, c_theta=c_theta, min_speed=np.abs(half_w2).min(axis=1))


def _open_smooth_geodesic(curve, velocity, t, m, degree=256, order=8, theta=None):
    """The open case of :func:`exact_smooth_geodesic`."""
    def sample(f, theta):
        values = np.asarray(f(theta), dtype=float)
        if values.shape != (len(theta), 2):
            raise ValueError(f"curve and velocity must return shape (k, 2) for k angles, got {values.shape}")
        return values[:, 0] + 1j * values[:, 1]

    def derivative(f):
        fits = [np.polynomial.Chebyshev.interpolate(lambda th, k=k: np.asarray(f(th), float)[:, k], degree,
                                                    domain=[0, 2 * np.pi]).deriv() for k in (0, 1)]
        return lambda theta: fits[0](theta) + 1j * fits[1](theta)

    c_theta, h_theta = derivative(curve), derivative(velocity)
    grid_ = 2 * np.pi * np.arange(m + 1) / m
    nodes, weights = np.polynomial.legendre.leggauss(order)
    half = np.pi / m
    theta_q = (grid_[:-1, None] + half * (nodes + 1)).ravel()       # Gauss-Legendre nodes, cell by cell
    weight_q = np.tile(half * weights, m)
    z, hz = c_theta(theta_q), h_theta(theta_q)
    if np.abs(z).min() <= 1e-12 * np.abs(z).max():
        raise ValueError("curve is not an immersion: c_theta vanishes on the grid")
    q = hz**2 / (2 * z)                                             # (delta w)^2 = h_theta^2 / w^2
    # |x0|^2, <x0, dx0>, |dx0|^2 of the lift x = (Re w, Im w), w^2 = 2 c_theta, dw = h_theta / w
    xx = weight_q @ (2 * np.abs(z))
    xd = weight_q @ (np.real(z * np.conj(hz)) / np.abs(z))
    dd = weight_q @ (np.abs(hz) ** 2 / (2 * np.abs(z)))
    a, b = sphere_coefficients(xx, xd, dd, t - t[0])
    F = np.concatenate([[0.0], np.cumsum((weight_q * q).reshape(m, order).sum(axis=1))])
    # the dtheta-means of c0, h and F (F's by parts: int_0^{2 pi} F = int (2 pi - theta) q)
    means = [weight_q @ sample(curve, theta_q), weight_q @ sample(velocity, theta_q),
             weight_q @ ((2 * np.pi - theta_q) * q)]
    if theta is None:
        points = grid_
    else:
        points = np.asarray(theta, dtype=float)
        if points.ndim != 1 or points.min() < 0 or points.max() > 2 * np.pi:
            raise ValueError("theta must be a 1-d array of angles in [0, 2 pi]")
        # F at any angle: F at the start of its cell plus the same Gauss-Legendre rule on the part of the cell
        cell = np.minimum((points / (2 * half)).astype(int), m - 1)
        part = 0.5 * (points - grid_[cell])
        nodes_p = grid_[cell][:, None] + part[:, None] * (nodes + 1)
        zp, hzp = c_theta(nodes_p.ravel()), h_theta(nodes_p.ravel())
        F = F[cell] + part * ((hzp**2 / (2 * zp)).reshape(len(points), order) @ weights)
    parts = [sample(curve, points), sample(velocity, points), F]
    coef = np.stack([a * a, a * b, 0.5 * b * b], axis=1)             # (T, 3)
    curve_t = coef @ (np.stack(parts) - (np.array(means) / (2 * np.pi))[:, None])
    z_pts, hz_pts = c_theta(points), h_theta(points)
    ct = coef @ np.stack([z_pts, hz_pts, hz_pts**2 / (2 * z_pts)])
    as_pairs = lambda x: np.stack([x.real, x.imag], axis=-1)  # noqa: E731
    return SmoothGeodesic(theta=points, t=t, c=as_pairs(curve_t), c_theta=as_pairs(ct), min_speed=np.abs(ct).min(axis=1))
