r"""The geodesic equation on piecewise linear curves (Theorem 4.8) and shooting.

.. math::

    c_{tt} &= G_c(c, c_t)\,c_t - \tfrac12 G_c(c_t, c_t)\,c \\
           &\quad + D_s^{-1}\pi_0\Big(\frac{\langle e^i, \delta u^i\rangle \delta u^i
                                 - \frac12|\delta u^i|^2 e^i}{(\ell^i)^3}\Big)

with edges :math:`e^i = c^{i+1}-c^i` and :math:`\delta u^i = c_t^{i+1}-c_t^i`.
The equation lives on :math:`\mathcal P^1_0` (mean-zero positions and velocities):
its term :math:`-\frac12 G_c(c_t,c_t)\,c` depends on where the centroid is.

Internally the kernels work coordinate-major, on arrays of shape ``(d, n)``, so that
every operation streams over contiguous memory; the ODE state of :func:`shoot` is
stored in that layout and no transposes happen inside the solver loop.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _kernels as kern
from . import elastic
from ._compiled_geodesic import theorem48_acceleration
from ._integrate import MAX_NFEV, check_solver_options, check_tolerances, integrate
from ._validation import as_polygon, as_positive_scalar, as_times, as_vertex_field, check_bool, check_closed, check_edge_lengths
from .conservation import energy

__all__ = ["geodesic_acceleration", "shoot", "GeodesicResult", "AccelerationKernel"]

_MEAN_RTOL = 1e-10


class AccelerationKernel:
    """The right-hand side of Theorem 4.8 without allocations: the evaluator inside :func:`shoot` (the compiled loops of
    :func:`curvelib._compiled_geodesic.theorem48_acceleration` on buffers allocated once).

    For users who integrate the geodesic equation themselves, and for the benchmarks.
    ``AccelerationKernel(d, n)`` allocates every temporary once, so that a solver's many
    evaluations do not pay for fresh memory (page faults dominate otherwise at large n).
    ``kernel(c, u)`` takes *coordinate-major*, mean-zero, validated arrays ``c, u`` of shape
    ``(d, n)`` (the transposes of the usual ``(n, d)`` arrays; no checks are made) and returns
    ``(acceleration, ell)``: views of its buffers of shape ``(d, n)`` and ``(n,)``, valid until
    the next call.  :func:`geodesic_acceleration` is the validated public form.  ``closed=False``
    for open polygons (Remark 4.4); ``dtype=complex`` for complex-step derivatives (every
    operation, the square root of the squared edge lengths included, is analytic).

    Examples
    --------
    >>> import numpy as np
    >>> from curvelib.geodesic import AccelerationKernel, geodesic_acceleration
    >>> c = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    >>> u = np.array([[0.0, 1.0], [-1.0, 0.0], [0.0, -1.0], [1.0, 0.0]])   # a rotation
    >>> acc, ell = AccelerationKernel(2, 4)(c.T.copy(), u.T.copy())
    >>> bool(np.allclose(acc.T, geodesic_acceleration(c, u)))
    True
    """

    def __init__(self, d: int, n: int, closed: bool = True, dtype=float):
        self.closed = closed
        self.acc = np.empty((d, n), dtype)
        self.ell, self.ed, self.dd = (np.empty(n if closed else n - 1, dtype) for _ in range(3))

    def __call__(self, c: np.ndarray, u: np.ndarray, out=None):
        # the formula is written in the compiled loops (curvelib._compiled_geodesic); ``out`` (``(d, n)``, any layout,
        # e.g. the transpose of an ``(n, d)`` array) instead of the kernel's own buffer
        acc = self.acc if out is None else out
        theorem48_acceleration(c, u, self.closed, acc, self.ell, self.ed, self.dd)
        return acc, self.ell


def _check_mean_zero(x: np.ndarray, name: str, scale: float, closed: bool = True) -> None:
    mean = kern.centroid(x, closed)
    if np.any(np.abs(mean) > _MEAN_RTOL * max(scale, 1e-300)):
        what = "mean" if closed else "trapezoid-weighted mean (the integral over [0, 2 pi], Remark 4.4)"
        fix = f"{name} - {name}.mean(axis=0)" if closed else f"{name} - curvelib.centroid({name}, closed=False)"
        raise ValueError(
            f"{name} must have zero {what} (the geodesic equation of Theorem 4.8 lives on P^1_0); "
            f"got {mean}. Pass {fix}, or use shoot(), which removes it."
        )


def geodesic_acceleration(c, u, *, closed: bool = True, a=None, b=None, scale_invariant: bool = True) -> np.ndarray:
    r"""The acceleration :math:`c_{tt} = \Gamma_c(u, u)` of Theorem 4.8, in O(n) (``a``, ``b``, ``scale_invariant``:
    the elastic family of :func:`curvelib.metric`, its Euler-Lagrange equation in :mod:`curvelib.elastic`; then any
    centroids, the acceleration in the translation section).

    Parameters
    ----------
    c : array_like, shape (n, d)
        Mean-zero closed polygon with edges of positive length.
    u : array_like, shape (n, d)
        Mean-zero velocity.
    closed : bool
        ``False``: an open polygon (Remark 4.4; ``n >= 2`` vertices, ``n - 1`` edges).  Then
        :math:`\pi_0` is the identity, :math:`D_s^{-1}` integrates from the first vertex, and
        "mean zero" means the trapezoid-weighted mean, :math:`\int_0^{2\pi}c\,d\theta = 0`
        (:func:`curvelib.centroid`).

    Returns
    -------
    ndarray, shape (n, d)
        The mean-zero acceleration of the geodesic through ``c`` with velocity ``u``.

    Raises
    ------
    ValueError
        If ``c`` or ``u`` does not have zero mean (translations are factored out, and
        the equation's term :math:`-\frac12 G_c(u,u)c` is only meaningful on
        :math:`\mathcal P^1_0`), or on invalid shapes/values.

    Examples
    --------
    Along the geodesic of Example 4.9, :math:`c(t) = \cos t\,a + \sin t\,b`, the acceleration is :math:`-c`:

    >>> import numpy as np
    >>> import curvelib as cl
    >>> c, u = cl.self_intersection(0.7)
    >>> bool(np.allclose(cl.geodesic_acceleration(c, u), -c))
    True
    """
    # Edge lengths are checked on the kernel's own output (one pass fewer than as_polygon's check).
    closed = check_closed(closed)
    family = elastic.family(a, b, scale_invariant)
    if family is not None:
        # as on the path below: the edge lengths checked on the kernel's own shortest edge, one pass fewer
        c = as_polygon(c, check_edges=False, closed=closed)
        acc, shortest = elastic.elastic_acceleration(c, as_vertex_field(u, c.shape, "u"), *family, closed,
                                                     scale_invariant, shortest=True)
        if not shortest > 1e-14 * max(float(np.abs(c).max()), 1e-300):
            as_polygon(c, closed=closed)                         # raises the error that names the edge
        return acc
    c = as_polygon(c, check_edges=False, closed=closed)
    u = as_vertex_field(u, c.shape, "u")
    scale = float(np.abs(c).max())
    _check_mean_zero(c, "c", scale, closed)
    # Means below 1e-10 * max(|u|, 1e-4 |c|) count as round-off (e.g. u = pi_1 of a constant).
    _check_mean_zero(u, "u", max(float(np.abs(u).max()), 1e-4 * scale), closed)
    # the kernel reads and writes transposed views: no copies to and from its coordinate-major layout (its own
    # output buffer is never touched, so never paged in)
    acc = np.empty(c.shape)
    _, ell = AccelerationKernel(c.shape[1], c.shape[0], closed)(c.T, u.T, out=acc.T)
    check_edge_lengths(ell, scale, "c", closed)
    return acc


@dataclass
class GeodesicResult:
    """A geodesic sampled at the requested times, as returned by :func:`shoot`.

    Attributes
    ----------
    t : ndarray, shape (T,)
        The times reached (all requested times, or those before the solver stopped).
    c, u : ndarray, shape (T, n, d)
        Mean-zero positions and velocities.
    energy : ndarray, shape (T,)
        :math:`G_c(c_t, c_t)` (:math:`\\ell_c G_c(c_t, c_t)` for ``scale_invariant=False``),
        constant along a geodesic.
    status : str
        ``"completed"``, ``"edge_collapse"`` (an edge shrank to zero length: the curve
        leaves the immersions at ``t_stop``) or ``"solver_failure"``.
    message : str
        Human-readable explanation of ``status``.
    t_stop : float
        Last time the solution is valid up to (``t[-1]`` if completed).
    centroid, drift : ndarray, shape (d,)
        The means removed from ``c0`` and ``u0``.  The returned curves have centroid 0;
        ``c + centroid`` places them back at the starting centroid (Hamilton's equations
        on all of :math:`\\mathcal P^1` keep the centroid fixed, since
        :math:`\\check K_c\\alpha` has zero mean).  ``drift`` is a pure translation of
        zero energy and does not enter the geodesic of shapes.
    nfev : int
        Number of right-hand-side evaluations.
    closed, scale_invariant : bool
        The options the geodesic was computed with.
    """

    t: np.ndarray
    c: np.ndarray
    u: np.ndarray
    energy: np.ndarray
    status: str
    message: str
    t_stop: float
    centroid: np.ndarray
    drift: np.ndarray
    nfev: int
    closed: bool = True
    scale_invariant: bool = True
    solver: object = field(default=None, repr=False)

    @property
    def success(self) -> bool:
        """True if every requested time was reached."""
        return self.status == "completed"


def _power_of_two(x: float) -> float:
    """The power of two nearest below ``x > 0``: dividing by it is exact in floating point."""
    return float(np.ldexp(1.0, int(np.frexp(x)[1]) - 1))


def shoot(c0, u0, t, *, closed: bool = True, scale_invariant: bool = True, rtol: float = 1e-10,
          atol: float = 1e-12, method: str = "DOP853", collapse_tol: float = 1e-8, max_nfev: int = MAX_NFEV,
          a=None, b=None, **solver_options) -> GeodesicResult:
    r"""Solve the geodesic equation (Theorem 4.8) from ``(c0, u0)`` with ``solve_ivp``.

    Parameters
    ----------
    c0 : array_like, shape (n, d)
        Initial polygon (any centroid; its mean is removed).
    u0 : array_like, shape (n, d)
        Initial velocity (its mean is removed: a translation has zero energy).
    t : array_like, shape (T,)
        Strictly increasing output times; ``t[0]`` is the initial time.
    closed : bool
        ``False``: an open polygon (Remark 4.4); centroids are then trapezoid-weighted
        (:func:`curvelib.centroid`).
    scale_invariant : bool
        ``True`` (default): geodesics of :math:`G`.  ``False``: geodesics of the metric without
        the :math:`1/\ell_c` factor, :math:`\ell_c G` (:mod:`curvelib.unscaled`).
    rtol, atol : float
        Tolerances of :func:`scipy.integrate.solve_ivp`; ``atol`` is relative to the
        initial length of the curve, so results do not depend on its scale.
    method : str
        Integrator of ``solve_ivp`` (default ``"DOP853"``, 8th order).
    collapse_tol : float
        The integration stops (terminal event) when the shortest edge falls below
        ``collapse_tol`` times the length: the curve then leaves the immersions.
    max_nfev : int
        Budget of right-hand-side evaluations; when it is spent the result returns with status
        ``"solver_failure"`` and a message saying so (a geodesic whose velocity is huge for the
        time span would otherwise take astronomically many steps).
    a, b : float, optional
        Geodesics of the elastic metric :math:`G^{a,b}` (:func:`curvelib.metric`, :mod:`curvelib.elastic`), with or
        without the factor :math:`1/\ell_c` (``scale_invariant``); the energy is then :math:`G^{a,b}(c_t, c_t)`.
    **solver_options
        ``max_step`` or ``first_step``, passed on to ``solve_ivp``; any other keyword is a
        ``TypeError``.

    Returns
    -------
    GeodesicResult
        With ``status`` ``"completed"``, ``"edge_collapse"`` or ``"solver_failure"``;
        never NaNs: on a stop only the times before it are returned.

    Notes
    -----
    Any finite magnitudes work: the geodesic from :math:`(\lambda c_0, \lambda\mu u_0)` is
    :math:`\lambda c(\mu t)` (:math:`G` is scale-invariant, and geodesics are invariant under affine
    changes of time), so the equation is solved for positions and velocities divided by powers
    of two near their magnitudes (an exact operation) on the correspondingly scaled times.

    Examples
    --------
    The self-intersecting geodesic of Example 4.9 is periodic with period :math:`2\pi`:

    >>> import numpy as np
    >>> import curvelib as cl
    >>> c0, u0 = cl.self_intersection(0.0)
    >>> geo = cl.shoot(c0, u0, [0.0, np.pi, 2 * np.pi])
    >>> geo.status
    'completed'
    >>> bool(np.allclose(geo.c[-1], c0, atol=1e-8)), bool(np.allclose(geo.c[1], -c0, atol=1e-8))
    (True, True)

    Huge or tiny curves need no care:

    >>> big = cl.shoot(1e300 * c0, 1e300 * u0, [0.0, np.pi])
    >>> bool(np.allclose(big.c[-1] / 1e300, -c0, atol=1e-8))
    True
    """
    check_solver_options(solver_options, "shoot")
    closed, scale_invariant = check_closed(closed), check_bool(scale_invariant, "scale_invariant")
    c0 = as_polygon(c0, "c0", closed=closed, sized=False)           # any finite scale: normalised exactly below
    u0 = as_vertex_field(u0, c0.shape, "u0", of="c0", limit=np.inf)
    t = as_times(t, limit=np.inf)
    check_tolerances(rtol, atol)
    collapse_tol = as_positive_scalar(collapse_tol, "collapse_tol", 1e-300, 1.0)
    n, d = c0.shape
    # Exact normalisation: c0 / p and u0 / (p q) with powers of two p, q near the magnitudes; the
    # geodesic of (c0, u0) at time t is p times the normalised one at time q t.
    p = _power_of_two(float(np.abs(c0).max()))
    c0, u0 = c0 / p, u0 / p
    centroid, drift = kern.centroid(c0, closed), kern.centroid(u0, closed)
    c0, u0 = c0 - centroid, u0 - drift
    u_max = float(np.abs(u0).max())
    q = _power_of_two(u_max) if u_max > 0 else 1.0
    u0 = u0 / q
    with np.errstate(over="ignore"):
        tau = t * q
    if not np.all(np.isfinite(tau)):
        raise ValueError(f"t spans {float(t[-1] - t[0]):.3g} at a speed of about {u_max * p:.3g}: the "
                         "geodesic's time scale exceeds the floating-point range; request shorter times")
    scale = float(kern.lengths(kern.edges(c0, closed)).sum())
    nd, ne = n * d, n if closed else n - 1
    family = elastic.check_elastic(a, b)
    if family is not None:
        def workspace(c, u):
            return elastic.elastic_acceleration(c.T, u.T, *family, closed, scale_invariant).T, None
    elif scale_invariant:
        workspace = AccelerationKernel(d, n, closed)
    else:
        def workspace(c, u):
            return kern.unscaled_acceleration(c.T, u.T, closed)[0].T, None

    def rhs(_t, y):
        acc, _ = workspace(y[:nd].reshape(d, n), y[nd:].reshape(d, n))
        return np.concatenate((y[nd:], acc.ravel()))

    def edge_lengths(y):
        return kern.lengths_cm(kern.edge_diff_cm(y[:nd].reshape(d, n), np.empty((d, ne))))

    # The state is coordinate-major, (c^T, u^T) flattened, so that the kernel streams rows.
    y0 = np.concatenate((c0.T.ravel(), u0.T.ravel()))
    options = {k: v * q for k, v in solver_options.items()}     # max_step, first_step: in normalised time
    run = integrate(rhs, tau, y0, rtol=rtol, atol=atol * scale, method=method, edge_lengths=edge_lengths,
                    collapse_tol=collapse_tol, max_nfev=max_nfev, time_scale=q, **options)
    c = np.ascontiguousarray(run.y[:, :nd].reshape(-1, d, n).transpose(0, 2, 1))
    u = np.ascontiguousarray(run.y[:, nd:].reshape(-1, d, n).transpose(0, 2, 1))
    # G is scale-invariant and quadratic in the velocity: the energy of (p c, p q u) is q^2 that of (c, u);
    # l_c G has one factor p more (Python floats: an energy beyond the float range is inf, without a warning).
    factor = q * q * (1.0 if scale_invariant else p)
    if family is not None:
        energies = [factor * elastic.elastic_metric_value(ci, ui, ui, *family, closed, scale_invariant)
                    for ci, ui in zip(c, u)]
    else:
        energies = [factor * float(e) for e in np.asarray(energy(c, u, closed=closed), dtype=float).reshape(-1)]
    if not scale_invariant and family is None:
        energies = [e * float(kern.lengths(kern.edges(ci, closed)).sum()) for e, ci in zip(energies, c)]
    with np.errstate(over="ignore"):
        c, u = c * p, u * (p * q)
    return GeodesicResult(t=run.t / q, c=c, u=u, energy=np.array(energies), status=run.status, message=run.message,
                          t_stop=run.t_stop / q, centroid=centroid * p, drift=drift * p, nfev=run.nfev,
                          closed=closed, scale_invariant=scale_invariant, solver=run.solver)

