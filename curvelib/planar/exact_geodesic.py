r"""Exact geodesics of planar polygons through the basic mapping (Section 7): the initial value problem.

Closed polygons: the frame ``Y`` of :func:`curvelib.planar.closed_frame` follows a geodesic of the
Stiefel manifold (:mod:`curvelib.planar.stiefel`) and :math:`\log r` moves linearly (the metric
:math:`G = 4(\delta\log r)^2 + 2|\delta Y|^2` is a product).  Open polygons: the lift follows a great
circle times a line (:mod:`curvelib.planar.sphere`).  Without the :math:`1/\ell_c` factor the metric
:math:`2|\delta x|^2` is flat on the cone of lifts: straight lines in the development of the cone.
The curve is :math:`c(t) = \Phi(x(t))` (:func:`curvelib.planar.basic_mapping`), so this is the
geodesic of Theorem 4.8 in closed form, O(n) per time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _kernels as kern
from .._validation import as_positive_scalar, as_times, as_vertex_field, check_bool, check_closed
from .lift import basic_mapping, frame_of_lift, lift_of_frame, planar_polygon, raw_lift, raw_lift_velocity
from .sphere import sphere_coefficients
from .stiefel import stiefel_exp

__all__ = ["exact_planar_geodesic", "PlanarGeodesic", "ClosedLiftGeodesic"]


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


class ClosedLiftGeodesic:
    r"""The lift :math:`w(\tau)` of the closed-form geodesic of a closed planar polygon, as a function of the time ``tau``.

    ``w0, dw0`` are the lift and the lifted velocity (complex, ``(n,)``); ``flat=True`` for the metric
    without :math:`1/\ell_c`.  ``frames`` is the Stiefel geodesic of the frame part, in its own time
    ``s(tau)`` (``s = tau`` for :math:`G`).
    """

    def __init__(self, w0, dw0, flat=False):
        n = len(w0)
        self.weight = 2 * np.pi / n
        Y0, r0 = frame_of_lift(w0)
        x0, dx0 = np.stack([w0.real, w0.imag], -1), np.stack([dw0.real, dw0.imag], -1)
        self.r0 = float(r0)
        self.rho = float(self.weight * np.sum(x0 * dx0) / r0**2)        # d/dt log r at t = 0
        dY = np.sqrt(2 * self.weight) * (dx0 - self.rho * x0) / r0      # tangential part of the lifted velocity
        self.frames = stiefel_exp(Y0, dY)
        self.flat = flat
        self.omega = float(np.sqrt(np.sum(dY * dY) / 2))                # speed of y = Y / sqrt 2

    def times(self, tau):
        """``(r(tau), s(tau))``: the radius and the time of the frame geodesic."""
        tau = np.asarray(tau, dtype=float)
        if not self.flat:
            return self.r0 * np.exp(self.rho * tau), tau
        # flat metric 2|dx|^2 on the cone over the Stiefel geodesic: straight lines in its development
        radial, angular = self.r0 * (1 + self.rho * tau), self.r0 * self.omega * tau
        s = np.arctan2(angular, radial) / self.omega if self.omega > 0 else np.zeros_like(tau)
        return np.hypot(radial, angular), s

    def __call__(self, tau):
        r, s = self.times(tau)
        return lift_of_frame(self.frames(s), r)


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
        :math:`L^2(d\theta)^2`: a line times a sphere for :math:`G` and a flat space without the
        :math:`1/\ell_c` factor; either way :math:`w(t) = a(t)w_0 + b(t)\delta w_0` with scalar ``a, b``.
    collapse_tol : float
        The curve leaves the immersions where :math:`w` vanishes on an edge: the result stops at
        the first time at which the shortest edge is below ``collapse_tol`` times the length
        (status ``"edge_collapse"``).  Closed polygons: decided between the samples by a certified
        bound (:meth:`curvelib.planar.stiefel.StiefelGeodesic.first_collapse`); open ones: located
        by a bounded search near the samples.
    scale_invariant : bool
        ``True`` (default): geodesics of :math:`G`.  ``False``: geodesics of the metric without the
        :math:`1/\ell_c` factor, :math:`\int\langle D_s h, D_s k\rangle ds = 2|\delta x|^2`, a flat metric on
        the cone :math:`S` (see :mod:`curvelib.unscaled`).

    Returns
    -------
    PlanarGeodesic
        ``c`` has shape ``(T', n, 2)`` with ``T' <= T`` (all times if completed); it agrees with
        :func:`curvelib.shoot` to the solver's tolerance.  O(n) per time.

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
    c0 = planar_polygon(c0, "c0", closed)
    u0 = as_vertex_field(u0, c0.shape, "u0", of="c0")
    t = as_times(t)
    c0, u0 = c0 - kern.centroid(c0, closed), u0 - kern.centroid(u0, closed)
    w0 = raw_lift(c0, closed)
    dw0 = raw_lift_velocity(c0, u0, w0, closed)
    collapse_tol = as_positive_scalar(collapse_tol, "collapse_tol", 1e-300, 1.0)
    scale_invariant = check_bool(scale_invariant, "scale_invariant")
    tau = t - t[0]
    weight = 2 * np.pi / len(w0)
    x0, dx0 = w0.view(float).reshape(-1, 2), dw0.view(float).reshape(-1, 2)
    products = [weight * np.sum(p * q) for p, q in ((x0, x0), (x0, dx0), (dx0, dx0))]
    _check_span(*products, float(tau[-1]), scale_invariant)
    if closed:
        lifted = ClosedLiftGeodesic(w0, dw0, flat=not scale_invariant)
        w = lifted(tau)
        s_end = float(lifted.times(tau[-1:])[1][0])
        s_collapse = lifted.frames.first_collapse(collapse_tol, t_end=s_end) if s_end > 0 else None
        t_collapse = None if s_collapse is None else t[0] + _time_of(lifted, s_collapse, tau[-1])
    else:
        def w_at(times):
            a, b = sphere_coefficients(*products, np.asarray(times, float) - t[0], flat=not scale_invariant)
            return a[:, None] * w0 + b[:, None] * dw0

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


#: The closed form follows a geodesic whose lift turns through at most this many radians (deciding a collapse costs
#: time in proportion), and whose length changes by at most this factor's logarithm...
MAX_TURN = 1e4
#: ... e^(2 MAX_LOG_RATE) at most (the length of a G-geodesic grows or shrinks like exp(2 rho t)).
MAX_LOG_RATE = 50.0


def _check_span(xx, xd, dd, duration, scale_invariant):
    r"""Raise a ``ValueError`` for a time span that the closed form cannot follow in floating point.

    ``xx, xd, dd`` are :math:`|x_0|^2, \langle x_0, \delta x_0\rangle, |\delta x_0|^2` of the lift; :math:`\rho = xd/xx` is the
    rate of :math:`\log r` and :math:`\omega` the speed of ``y`` on its sphere (:mod:`curvelib.planar.sphere`).
    """
    rho = xd / xx
    omega = float(np.sqrt(max(dd / xx - rho**2, 0.0)))
    turn, growth = omega * duration, abs(rho) * duration
    if not scale_invariant:                          # straight lines in the cone: the radius grows linearly
        growth = float(np.log1p((abs(rho) + omega) * duration))
    if not (turn <= MAX_TURN and growth <= MAX_LOG_RATE):
        raise ValueError(f"t spans too long a geodesic for the closed form: over {duration:.3g} its lift turns through "
                         f"{turn:.3g} radians and log r changes by {growth:.3g} (at most {MAX_TURN:g} and "
                         f"{MAX_LOG_RATE:g}); ask for a shorter span of t or a smaller u0")


def _time_of(lifted, s, tau_end):
    """The time tau at which the frame geodesic reaches its own time ``s`` (the inverse of ``lifted.times``)."""
    if not lifted.flat:
        return float(s)
    from scipy.optimize import brentq

    return float(brentq(lambda tau: lifted.times(np.array([tau]))[1][0] - s, 0.0, tau_end, xtol=1e-14))


def _first_collapse(w_at, t, w, tol):
    """First time in [t[0], t[-1]] at which some |w_i(t)|^2 / sum_j |w_j(t)|^2 drops below ``tol`` (open curves).

    ``w`` (T, n) are the sampled values.  Between two samples each w_i(t) is a smooth path in
    C; where the chord between the samples passes within ``1e3 * tol`` of 0, the minimum of
    |w_i|^2 is located by a bounded scalar minimization of the exact formula.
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
            if ratio(t[k], i) < tol:
                return float(t[k])
            return float(brentq(lambda tk: ratio(tk, i) - tol, t[k], res.x, xtol=1e-14))
    return None
