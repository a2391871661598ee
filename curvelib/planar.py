r"""Exact geodesics of planar curves through the basic mapping (Section 7).

Identify :math:`\mathbb R^2` with :math:`\mathbb C` and write :math:`c_\theta = w^2/2`,
:math:`w = e + i f`; a tangent vector ``h`` lifts to :math:`\delta w = h_\theta / w`.
With :math:`x = (e, f) \in L^2(d\theta)^2`, the metric :math:`G` (including its
:math:`1/\ell_c` factor) is the cone metric

.. math:: G_c(h, h) = 4\,\frac{|\delta x|^2}{|x|^2}, \qquad \ell_c = \tfrac12|x|^2

(not :math:`|\delta x|^2`, as Lemma 7.1 states; see the book's verification
page).  With :math:`x = r\,y`, :math:`|y| = 1`, a geodesic is a product of geodesics:
:math:`\log r` moves linearly in time and :math:`Y = \sqrt2\,[e\ f]/r` follows a geodesic
of the Stiefel manifold of orthonormal 2-frames in :math:`L^2(d\theta)` with its embedded
metric (Edelman, Arias, Smith 1998, eq. 2.14):

.. math:: Y(t) = [Y_0\ \dot Y_0]\,\exp\Big(t\begin{bmatrix}A & -S\\ I & A\end{bmatrix}\Big)
          \begin{bmatrix}I\\0\end{bmatrix}\exp(-tA),\quad A = Y_0^T\dot Y_0,\ S = \dot Y_0^T\dot Y_0 .

The curve is :math:`c(t) = \Phi(x(t)) = \frac12\int_0^\theta w(t)^2\,d\theta` minus its mean.
For a polygon ``w`` is constant on each edge and so is the whole formula: the geodesic of
Theorem 4.8 in closed form, O(n) per time (2x2 and 4x4 matrix exponentials).  For a
smooth curve, evaluated on a fine grid with spectral differentiation and integration, it
is the exact continuous geodesic, the reference of :mod:`curvelib.convergence`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import expm

from . import _kernels as kern
from ._validation import (
    as_polygon,
    as_times,
    as_vertex_field,
    check_closed,
)

__all__ = ["lift", "lift_velocity", "velocity_from_lift", "basic_mapping", "exact_planar_geodesic", "PlanarGeodesic",
           "exact_smooth_geodesic", "SmoothGeodesic"]


def _planar(c, name, closed=True):
    c = as_polygon(c, name, closed=closed)
    if c.shape[1] != 2:
        raise ValueError(f"{name} must be planar (shape (n, 2)), got d = {c.shape[1]}")
    return c


def _complex_edges(c, closed=True):
    e = kern.edges(c, closed)
    return e[:, 0] + 1j * e[:, 1]


def _lift(c, closed=True):
    ne = len(c) - (not closed)                                     # edges; dtheta = 2 pi / ne
    return np.sqrt(_complex_edges(c, closed) * (ne / np.pi))       # sqrt(2 * edge / dtheta)


def _lift_velocity(c, h, w, closed=True):
    ne = len(c) - (not closed)
    return _complex_edges(h, closed) * (ne / (2 * np.pi)) / w      # h_theta / w


def lift(c, *, closed: bool = True) -> np.ndarray:
    r"""The lift :math:`w = \sqrt{2 c_\theta}` of a planar polygon (Lemma 7.1), one value per edge.

    ``w[i]`` is the (principal) square root of :math:`2(c^{i+1}-c^i)/\Delta\theta` on edge ``i``,
    :math:`\Delta\theta = 2\pi/n` (closed, ``n`` edges) or :math:`2\pi/(n-1)` (open, ``n - 1``
    edges); any choice of signs per edge lifts the same curve.
    """
    closed = check_closed(closed)
    return _lift(_planar(c, "c", closed), closed)


def lift_velocity(c, h, *, closed: bool = True) -> np.ndarray:
    r"""The lifted velocity :math:`\delta w = h_\theta / w` of a tangent vector ``h`` (shape ``(n, 2)``), one value per edge."""
    closed = check_closed(closed)
    c = _planar(c, "c", closed)
    h = as_vertex_field(h, c.shape, "h")
    return _lift_velocity(c, h, _lift(c, closed), closed)


def velocity_from_lift(w, dw, *, closed: bool = True) -> np.ndarray:
    r"""The tangent vector ``h`` of a lifted velocity: the inverse of :func:`lift_velocity`.

    :math:`h_\theta = w\,\delta w` on each edge, integrated from the first vertex and centred
    (:func:`curvelib.centroid`).  ``w, dw`` are complex, one value per edge (``n`` edges if closed,
    ``n - 1`` if open); a closed curve needs :math:`\sum_i w_i\delta w_i = 0` (``dw`` tangent to the
    constraints of :math:`S`), and the closing edge's increment is then implied.  Returns ``(n, 2)``.
    """
    w, dw = np.asarray(w, dtype=complex), np.asarray(dw, dtype=complex)
    closed = check_closed(closed)
    ne = w.shape[-1]
    dh = (2 * np.pi / ne) * w * dw                                  # edge increments dtheta * h_theta
    n = ne if closed else ne + 1
    h = np.zeros(n, complex)
    h[1:] = np.cumsum(dh[:n - 1])
    h -= h @ kern.section_weights(n, closed)
    return np.stack([h.real, h.imag], -1)


def basic_mapping(w, *, closed: bool = True) -> np.ndarray:
    r"""The basic mapping :math:`\Phi(e, f) = \frac12\int_0^\theta (e + i f)^2 d\theta` for piecewise constant ``w``.

    Parameters
    ----------
    w : array_like, complex, shape (n,) or (T, n)
        Values of :math:`e + i f` on the ``n`` edges.  For a closed polygon they must satisfy
        the closing condition :math:`\sum_i w_i^2 = 0` (the constraints of :math:`S`).
    closed : bool
        ``False``: the open polygon with ``n + 1`` vertices at :math:`2\pi i/n` (no constraint;
        Remark 4.4), centred by its trapezoid-weighted centroid.

    Returns
    -------
    ndarray, shape (n, 2) or (T, n, 2); (n + 1, 2) or (T, n + 1, 2) if open
        The polygon with centroid zero.
    """
    w = np.asarray(w, dtype=complex)
    n = w.shape[-1]
    if not check_closed(closed):
        z = np.zeros(w.shape[:-1] + (n + 1,), complex)
        np.cumsum((np.pi / n) * w**2, axis=-1, out=z[..., 1:])          # edges dtheta * w^2 / 2
        z -= (z @ kern.section_weights(n + 1, closed=False))[..., None]
        return z.view(float).reshape(z.shape + (2,))
    z = np.empty(w.shape, complex)
    z[..., 0] = 0.0
    np.cumsum((np.pi / n) * w[..., :-1] ** 2, axis=-1, out=z[..., 1:])   # edges dtheta * w^2 / 2
    z -= z.mean(axis=-1, keepdims=True)
    return z.view(float).reshape(w.shape + (2,))      # (re, im) pairs, no copy


def _cone_geodesic(x0, dx0, weights, t, flat=False):
    """Geodesic over the Stiefel slice of S through x0 with velocity dx0; x0, dx0 of shape (m, 2).

    ``flat=False``: the cone metric 4|dx|^2/|x|^2 of G (log r linear in t, the Stiefel part a
    constant-speed geodesic).  ``flat=True``: the flat metric 2|dx|^2 of the metric without the
    1/length factor, whose geodesics are straight lines in the development of the Euclidean
    cone over a Stiefel geodesic: r(t) = |(r0 + r0' t, r0 w0 t)| and angle atan2(r0 w0 t, r0 + r0' t).
    Inner products are sum_j weights_j <a_j, b_j> (a quadrature of L^2(dtheta)).  Returns x(t), (T, m, 2).
    """
    def ip(a, b):
        return np.einsum("m,mk,mk->", weights, a, b)

    r0 = np.sqrt(ip(x0, x0))
    rho = ip(x0, dx0) / r0**2                     # d/dt log r at t = 0
    sw = np.sqrt(2 * weights)[:, None]
    Y0 = sw * x0 / r0                              # orthonormal columns: Y0^T Y0 = I
    Yd = sw * (dx0 - rho * x0) / r0                # tangential part of the lifted velocity
    A = Y0.T @ Yd
    A = 0.5 * (A - A.T)                            # skew up to round-off
    S = Yd.T @ Yd
    if flat:
        omega = np.sqrt(np.trace(S) / 2)           # speed of y = Y / sqrt 2 on the slice
        radial, angular = r0 * (1 + rho * t), r0 * omega * t
        r = np.hypot(radial, angular)
        tau = np.arctan2(angular, radial) / omega if omega > 0 else np.zeros_like(t)
    else:
        r, tau = r0 * np.exp(rho * t), t
    block = np.block([[A, -S], [np.eye(2), A]])
    M = expm(tau[:, None, None] * block)[:, :, :2] @ expm(-tau[:, None, None] * A)   # (T, 4, 2), stacked expm
    Y = np.hstack([Y0, Yd]) @ M                    # (m, 4) @ (T, 4, 2) -> (T, m, 2), BLAS per time
    Y *= (r[:, None] / sw[:, 0])[:, :, None]       # x = r y = r Y / sqrt(2 weights), in place
    return Y


@dataclass
class PlanarGeodesic:
    """Result of :func:`exact_planar_geodesic`: ``t`` (T,), ``c`` (T, n, 2), ``w`` (T, edges), ``status``, ``message``."""

    t: np.ndarray
    c: np.ndarray
    w: np.ndarray
    status: str
    message: str
    t_stop: float
    closed: bool = True

    @property
    def success(self) -> bool:
        return self.status == "completed"


def _sphere_cone_coefficients(x0, dx0, weights, tau, flat=False):
    r"""Coefficients ``a(tau), b(tau)`` with ``x(tau) = a x0 + b dx0``: geodesics without a closing constraint.

    Open curves (Remark 4.4) lift to all of :math:`L^2(d\theta)^2` minus 0.  With the cone metric
    :math:`4|\delta x|^2/|x|^2 = 4(d\log r)^2 + 4|dy|^2` of :math:`G` a geodesic has :math:`\log r`
    linear and :math:`y = x/r` on a great circle of the unit sphere, so
    :math:`x = e^{\rho\tau}\big(\cos(\omega\tau)x_0 + \frac{\sin\omega\tau}{\omega}(\dot x_0 - \rho x_0)\big)`;
    the flat metric :math:`2|\delta x|^2` (``flat=True``) has straight lines, ``a = 1, b = tau``.
    """
    def ip(a, b):
        return np.einsum("m,mk,mk->", weights, a, b)

    return _sphere_cone_from_products(ip(x0, x0), ip(x0, dx0), ip(dx0, dx0), tau, flat)


def _sphere_cone_from_products(xx, xd, dd, tau, flat=False):
    """:func:`_sphere_cone_coefficients` from the products |x0|^2, <x0, dx0>, |dx0|^2."""
    if flat:
        return np.ones_like(tau), tau
    rho = xd / xx                                   # d/dt log r
    omega = np.sqrt(max(dd / xx - rho**2, 0.0))     # speed of y on the sphere
    sinc = np.sin(omega * tau) / omega if omega > 0 else tau
    growth = np.exp(rho * tau)
    return growth * (np.cos(omega * tau) - rho * sinc), growth * sinc


def exact_planar_geodesic(c0, u0, t, *, closed: bool = True, collapse_tol: float = 1e-8,
                          scale_invariant: bool = True) -> PlanarGeodesic:
    r"""The geodesic of :math:`G` from a planar polygon in closed form (Section 7, module docstring).

    Parameters
    ----------
    c0, u0 : array_like, shape (n, 2)
        Initial polygon and velocity (means removed, as in :func:`curvelib.shoot`).
    t : array_like, shape (T,)
        Increasing times, ``t[0]`` the initial time.
    closed : bool
        ``False``: an open polygon (Remark 4.4).  Without the closing constraint the lift fills
        :math:`L^2(d\theta)^2`: a cone over a sphere for :math:`G` (a great circle times a
        linear :math:`\log r`) and a flat space without the :math:`1/\ell_c` factor (straight
        lines); either way :math:`w(t) = a(t)w_0 + b(t)\delta w_0` with scalar ``a, b``.
    collapse_tol : float
        The curve leaves the immersions where :math:`w` vanishes on an edge: the result
        stops at the first time at which the shortest edge is below ``collapse_tol``
        times the length (status ``"edge_collapse"``; found between samples too).
    scale_invariant : bool
        ``True`` (default): geodesics of :math:`G`.  ``False``: geodesics of the metric
        without the :math:`1/\ell_c` factor, :math:`\int\langle D_s h, D_s k\rangle ds = 2|\delta x|^2`,
        a flat metric on the cone :math:`S` (see :mod:`curvelib.unscaled`).

    Returns
    -------
    PlanarGeodesic
        ``c`` has shape ``(T', n, 2)`` with ``T' <= T`` (all times if completed); it agrees
        with :func:`curvelib.shoot` to the solver's tolerance.  O(n) per time.

    Examples
    --------
    The closed form agrees with the solution of the geodesic equation:

    >>> import numpy as np
    >>> import curvelib as cl
    >>> rng = np.random.default_rng(5)
    >>> c0 = np.stack([np.cos(np.arange(7)), np.sin(np.arange(7) * 2.0)], 1) + 0.1 * rng.normal(size=(7, 2))
    >>> u0 = 0.3 * rng.normal(size=(7, 2))
    >>> t = np.linspace(0, 0.5, 3)
    >>> exact = cl.exact_planar_geodesic(c0, u0, t)
    >>> exact.status, bool(np.allclose(exact.c, cl.shoot(c0, u0, t).c, atol=1e-8))
    ('completed', True)
    """
    closed = check_closed(closed)
    c0 = _planar(c0, "c0", closed)
    u0 = as_vertex_field(u0, c0.shape, "u0")
    t = as_times(t)
    c0, u0 = c0 - kern.centroid(c0, closed), u0 - kern.centroid(u0, closed)
    w0 = _lift(c0, closed)
    dw0 = _lift_velocity(c0, u0, w0, closed)
    ne = len(w0)
    x0, dx0 = w0.view(float).reshape(ne, 2), dw0.view(float).reshape(ne, 2)    # (e, f) = (Re w, Im w)
    weights = np.full(ne, 2 * np.pi / ne)

    def w_at(times):
        tau = np.asarray(times, float) - t[0]
        if not closed:
            a, b = _sphere_cone_coefficients(x0, dx0, weights, tau, flat=not scale_invariant)
            return a[:, None] * w0 + b[:, None] * dw0
        x = _cone_geodesic(x0, dx0, weights, tau, flat=not scale_invariant)
        return np.ascontiguousarray(x).view(complex)[..., 0]      # (e, f) pairs as e + i f

    w = w_at(t)
    t_collapse = _first_collapse(w_at, t, w, collapse_tol)
    if t_collapse is not None:
        k = int(np.searchsorted(t, t_collapse, side="right"))
        return PlanarGeodesic(t=t[:k], c=basic_mapping(w[:k], closed=closed), w=w[:k], status="edge_collapse",
                              message=f"w vanishes on an edge at t = {t_collapse:.6g} (shortest edge < "
                                      f"{collapse_tol:g} x length): the curve leaves the immersions",
                              t_stop=float(t_collapse), closed=closed)
    return PlanarGeodesic(t=t, c=basic_mapping(w, closed=closed), w=w, status="completed",
                          message="all requested times reached", t_stop=float(t[-1]), closed=closed)


def _first_collapse(w_at, t, w, tol):
    """First time in [t[0], t[-1]] at which some |w_i(t)|^2 / sum_j |w_j(t)|^2 drops below ``tol``.

    ``w`` (T, n) are the sampled values.  Between two samples each w_i(t) is a smooth path in
    C; where the chord between the samples passes within ``1e3 * tol`` of 0, the minimum of
    |w_i|^2 is located by a bounded scalar minimization of the exact formula.  (A collapse
    between samples whose chord stays farther from 0 is not resolved by the sampling.)
    """
    from scipy.optimize import brentq, minimize_scalar

    def ratio(tk, i):
        wk = w_at([tk])[0]
        return abs(wk[i]) ** 2 / np.sum(np.abs(wk) ** 2)

    w2 = w.real**2 + w.imag**2
    total = w2.sum(axis=1)
    if np.any(w2[0] / total[0] < tol):
        return float(t[0])
    # Only chords that come within 1e3 * tol of zero can hide a collapse between two samples
    # (a normal edge of an n-gon has a ratio of about 1/n); a chord can dip below its endpoints
    # only where they point in opposite half-planes, so the rest is skipped cheaply.
    a, b = w[:-1], w[1:]
    k_idx, i_idx = np.nonzero((a.real * b.real + a.imag * b.imag < 0)
                              | (np.minimum(w2[:-1], w2[1:]) / total[:-1, None] < 1e3 * tol))
    ak, dk = a[k_idx, i_idx], b[k_idx, i_idx] - a[k_idx, i_idx]
    s = np.clip(-np.real(np.conj(ak) * dk) / np.maximum(np.abs(dk) ** 2, 1e-300), 0, 1)
    approach = np.full(a.shape, np.inf)
    approach[k_idx, i_idx] = np.abs(ak + s * dk) ** 2 / total[k_idx]   # closest approach of each chord to 0
    for k in np.flatnonzero(approach.min(axis=1) < 1e3 * tol):
        i = int(approach[k].argmin())
        res = minimize_scalar(lambda tk: ratio(tk, i), bounds=(t[k], t[k + 1]), method="bounded",
                              options={"xatol": 1e-12 * max(1.0, abs(t[k + 1]))})
        if res.fun < tol:
            # the first time the ratio falls below tol, between the interval start and the minimum
            if ratio(t[k], i) < tol:
                return float(t[k])
            return float(brentq(lambda tk: ratio(tk, i) - tol, t[k], res.x, xtol=1e-14))
    return None


# ------------------------------------------------------------------ smooth curves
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


def exact_smooth_geodesic(curve, velocity, t, m: int = 2**14, *, closed: bool = True) -> SmoothGeodesic:
    r"""The exact geodesic of :math:`G` from a smooth planar curve (Section 7; open curves: Remark 4.4).

    Samples ``curve`` and ``velocity`` on ``m`` grid points, differentiates them
    spectrally, lifts :math:`w = \sqrt{2c_\theta}` with a continuous branch (the products
    entering the formula are periodic even when ``w`` is anti-periodic), applies the
    closed form of the module docstring with the (spectrally accurate) trapezoidal rule,
    and integrates :math:`c_\theta = w^2/2` spectrally.

    Open curves (``closed=False``): on :math:`[0, 2\pi]` the lift is unconstrained and the
    geodesic is :math:`w(t) = a(t)w_0 + b(t)\delta w_0` (see :func:`exact_planar_geodesic`), so

    .. math:: c(t) = a^2 c_0 + ab\,h + \tfrac12 b^2\int_0^\theta \frac{h_\theta^2}{2c_{0,\theta}}\,d\theta
              \quad(\text{complex products}),

    free of the sign of the square root.  The derivatives come from Chebyshev interpolants of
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

    Returns
    -------
    SmoothGeodesic
    """
    if not (callable(curve) and callable(velocity)):
        raise TypeError("curve and velocity must be callables of theta")
    t = as_times(t)
    if not check_closed(closed):
        return _open_smooth_geodesic(curve, velocity, t, m)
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
    x = _cone_geodesic(np.stack([w0.real, w0.imag], -1), np.stack([dw0.real, dw0.imag], -1),
                       np.full(m, 2 * np.pi / m), t - t[0])
    w = x[..., 0] + 1j * x[..., 1]
    half_w2 = 0.5 * w**2
    c_theta = np.stack([half_w2.real, half_w2.imag], -1)
    curve_t = kern.spectral_antiderivative(c_theta)
    return SmoothGeodesic(theta=theta, t=t, c=curve_t, c_theta=c_theta, min_speed=np.abs(half_w2).min(axis=1))


def _open_smooth_geodesic(curve, velocity, t, m, degree=256, order=8):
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
    a, b = _sphere_cone_from_products(xx, xd, dd, t - t[0])
    F = np.concatenate([[0.0], np.cumsum((weight_q * q).reshape(m, order).sum(axis=1))])
    # the dtheta-means of c0, h and F (F's by parts: int_0^{2 pi} F = int (2 pi - theta) q)
    means = [weight_q @ sample(curve, theta_q), weight_q @ sample(velocity, theta_q),
             weight_q @ ((2 * np.pi - theta_q) * q)]
    parts = [sample(curve, grid_), sample(velocity, grid_), F]
    coef = np.stack([a * a, a * b, 0.5 * b * b], axis=1)             # (T, 3)
    curve_t = coef @ (np.stack(parts) - (np.array(means) / (2 * np.pi))[:, None])
    z_grid, hz_grid = c_theta(grid_), h_theta(grid_)
    ct = coef @ np.stack([z_grid, hz_grid, hz_grid**2 / (2 * z_grid)])
    as_pairs = lambda x: np.stack([x.real, x.imag], axis=-1)  # noqa: E731
    return SmoothGeodesic(theta=grid_, t=t, c=as_pairs(curve_t), c_theta=as_pairs(ct), min_speed=np.abs(ct).min(axis=1))
