r"""Landmark LDDMM with a Gaussian kernel, for contrast with the :math:`H^1` metric (Section 6).

The LDDMM cometric of Lemma 6.3 with the scalar Gaussian kernel
:math:`\mathbf k^H(x, y) = \exp(-|x-y|^2/(2\sigma^2))\,I_d` gives the Hamiltonian

.. math::

    H(q, p) &= \tfrac12\sum_{i,j} k_{ij}\langle p^i, p^j\rangle, \\
    k_{ij} &= e^{-|q^i-q^j|^2/(2\sigma^2)},

with :math:`\dot q = \partial_p H = k\,p` and
:math:`\dot p^i = -\partial_{q^i}H = \frac1{\sigma^2}\sum_j k_{ij}\langle p^i,p^j\rangle (q^i - q^j)`.
Landmarks ``q`` and momenta ``p`` are arrays of shape ``(n, d)``, any ``d``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.distance import pdist

from ._integrate import LDDMM_MAX_NFEV, check_solver_options, check_tolerances, integrate
from ._validation import (
    SIZE_RANGE,
    as_positive_scalar,
    as_real_array,
    as_times,
    as_vertex_field,
    check_finite,
    check_size,
)

__all__ = ["gaussian_kernel", "lddmm_hamiltonian", "lddmm_gradient", "momentum_from_velocity", "lddmm_shoot",
           "LDDMMResult", "min_pairwise_distance"]


def _as_landmarks(q, name="q", distinct=False) -> np.ndarray:
    arr = as_real_array(q, name)
    if arr.ndim != 2 or arr.shape[0] < 1 or arr.shape[1] < 1:
        raise ValueError(f"{name} must have shape (n, d) with n, d >= 1, got {arr.shape}")
    check_finite(arr, name)
    check_size(arr, name)
    if distinct and len(arr) > 1:
        d2 = np.sum((arr[:, None] - arr[None]) ** 2, axis=-1) + np.diag(np.full(len(arr), np.inf))
        i, j = np.unravel_index(np.argmin(d2), d2.shape)
        if d2[i, j] <= (1e-12 * max(np.abs(arr).max(), 1.0)) ** 2:
            raise ValueError(f"{name} has coincident landmarks {min(i, j)} and {max(i, j)}: "
                             "the LDDMM cometric is singular there (landmarks must be pairwise distinct)")
    return arr


def _kernel(q, sigma):
    return np.exp(-np.sum((q[:, None, :] - q[None, :, :]) ** 2, axis=-1) / (2 * sigma**2))


def _hamiltonian(q, p, sigma):
    return 0.5 * np.einsum("ij,ik,jk->", _kernel(q, sigma), p, p)


def gaussian_kernel(q, sigma=1.0) -> np.ndarray:
    r"""Scalar weights :math:`k_{ij} = \exp(-|q^i-q^j|^2/(2\sigma^2))` of the Gaussian LDDMM cometric.

    Parameters
    ----------
    q : array_like, shape (n, d)
        Landmarks, any dimension ``d``.
    sigma : float
        Kernel width, finite and > 0.

    Returns
    -------
    ndarray, shape (n, n)
        The full cometric of Lemma 6.3 is ``np.kron(k, np.eye(d))``.

    Examples
    --------
    >>> import numpy as np
    >>> import curvelib as cl
    >>> K = cl.gaussian_kernel([[0.0, 0.0], [1.0, 0.0]], sigma=1.0)
    >>> bool(np.isclose(K[0, 1], np.exp(-0.5))), bool(np.allclose(np.diag(K), 1))
    (True, True)
    """
    q = _as_landmarks(q)
    sigma = as_positive_scalar(sigma, "sigma", *SIZE_RANGE)
    return _kernel(q, sigma)


def lddmm_hamiltonian(q, p, sigma=1.0) -> float:
    """:math:`H(q,p) = \\frac12\\sum_{ij}k_{ij}\\langle p^i,p^j\\rangle` (Lemma 6.3)."""
    q = _as_landmarks(q)
    p = as_vertex_field(p, q.shape, "p", of="q")
    return float(_hamiltonian(q, p, as_positive_scalar(sigma, "sigma", *SIZE_RANGE)))


def _gradient(q, p, sigma):
    K = _kernel(q, sigma)
    W = K * (p @ p.T) / sigma**2
    dq = K @ p
    # -dH/dq^i = sum_j W_ij (q^i - q^j)
    dp = W.sum(axis=1)[:, None] * q - W @ q
    return dq, dp


def lddmm_gradient(q, p, sigma=1.0):
    r"""Exact gradient of the LDDMM Hamiltonian.

    Returns
    -------
    dH_dq, dH_dp : ndarray, shape (n, d)
        :math:`\partial_q H = -\frac1{\sigma^2}\sum_j k_{ij}\langle p^i,p^j\rangle(q^i-q^j)`
        and :math:`\partial_p H = k\,p` (the landmark velocities).
    """
    q = _as_landmarks(q)
    p = as_vertex_field(p, q.shape, "p", of="q")
    sigma = as_positive_scalar(sigma, "sigma", *SIZE_RANGE)
    dq, dp = _gradient(q, p, sigma)
    return -dp, dq


def momentum_from_velocity(q, v, sigma=1.0) -> np.ndarray:
    r"""Initial momentum :math:`p = (K^H_q)^{-1} v` for landmark velocities ``v`` (Lemma 6.3).

    Raises
    ------
    ValueError
        If two landmarks coincide (the kernel matrix is singular) or the kernel matrix is
        numerically singular (condition number above 1e14, e.g. for ``sigma`` much larger
        than the spacing of the landmarks).
    """
    q = _as_landmarks(q, distinct=True)
    v = as_vertex_field(v, q.shape, "v", of="q")
    K = gaussian_kernel(q, sigma)
    cond = np.linalg.cond(K)
    if not np.isfinite(cond) or cond > 1e14:
        raise ValueError(f"the Gaussian kernel matrix is numerically singular (condition number {cond:.2e}); "
                         "use a smaller sigma or more separated landmarks")
    return np.linalg.solve(K, v)


def min_pairwise_distance(q) -> np.ndarray | float:
    """Smallest distance between two landmarks; ``q`` of shape ``(n, d)`` or ``(T, n, d)`` (at least two landmarks)."""
    q = as_real_array(q, "q")
    if q.ndim not in (2, 3) or q.shape[-2] < 2 or q.shape[-1] < 1 or (q.ndim == 3 and len(q) == 0):
        raise ValueError(f"q must have shape (n, d) or (T, n, d) with n >= 2 landmarks, got {q.shape}")
    check_finite(q, "q")
    check_size(q, "q")
    if q.ndim == 2:
        return float(pdist(q).min())
    return np.array([pdist(x).min() for x in q])


@dataclass
class LDDMMResult:
    """A landmark LDDMM geodesic: ``t`` (T,), ``q`` and ``p`` (T, n, d), ``hamiltonian`` (T,), ``status``, ``message``."""

    t: np.ndarray
    q: np.ndarray
    p: np.ndarray
    hamiltonian: np.ndarray
    status: str
    message: str
    nfev: int
    sigma: float
    solver: object = field(default=None, repr=False)

    @property
    def c(self):
        """Alias of ``q``, so that the plotting functions accept LDDMM paths."""
        return self.q

    @property
    def success(self) -> bool:
        return self.status == "completed"


def lddmm_shoot(q0, p0, t, sigma=1.0, *, rtol=1e-10, atol=1e-12, method="DOP853", max_nfev=LDDMM_MAX_NFEV,
                **solver_options) -> LDDMMResult:
    r"""Integrate Hamilton's equations of Gaussian landmark LDDMM with ``solve_ivp``.

    Parameters
    ----------
    q0 : array_like, shape (n, d)
        Pairwise distinct landmarks.
    p0 : array_like, shape (n, d)
        Initial momentum (see :func:`momentum_from_velocity`).
    t : array_like, shape (T,)
        Strictly increasing output times, ``t[0]`` the initial time.
    sigma : float
        Kernel width.
    rtol, atol : float
        Tolerances; ``atol`` is relative to ``max|q0|`` and ``max|p0|`` respectively.
    max_nfev : int
        Budget of right-hand-side evaluations (status ``"solver_failure"`` when it is spent:
        landmarks that approach each other exponentially need ever smaller steps).
    **solver_options
        ``max_step`` or ``first_step`` for ``solve_ivp``; other keywords are a ``TypeError``.

    Returns
    -------
    LDDMMResult
    """
    check_solver_options(solver_options, "lddmm_shoot")
    q0 = _as_landmarks(q0, "q0", distinct=True)
    p0 = as_vertex_field(p0, q0.shape, "p0", of="q0")
    t = as_times(t)
    sigma = as_positive_scalar(sigma, "sigma", *SIZE_RANGE)
    n, d = q0.shape
    nd = n * d

    def rhs(_t, y):
        dq, dp = _gradient(y[:nd].reshape(n, d), y[nd:].reshape(n, d), sigma)
        return np.concatenate((dq.ravel(), dp.ravel()))

    y0 = np.concatenate((q0.ravel(), p0.ravel()))
    check_tolerances(rtol, atol)
    atol_vec = np.concatenate((np.full(nd, atol * max(np.abs(q0).max(), 1e-300)),
                               np.full(nd, atol * max(np.abs(p0).max(), 1e-300))))
    run = integrate(rhs, t, y0, rtol=rtol, atol=atol_vec, method=method, max_nfev=max_nfev, **solver_options)
    q = run.y[:, :nd].reshape(-1, n, d)
    p = run.y[:, nd:].reshape(-1, n, d)
    H = np.array([_hamiltonian(qi, pi, sigma) for qi, pi in zip(q, p)])
    return LDDMMResult(t=run.t, q=q, p=p, hamiltonian=H, status=run.status, message=run.message,
                       nfev=run.nfev, sigma=sigma, solver=run.solver)
