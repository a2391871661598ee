r"""Hamilton's equations with the extended cometric on all of :math:`\mathcal P^1` (Section 5).

.. math::

    H(c, \alpha) &= \tfrac12 K_c(\alpha, \alpha), \\
    c_t &= \partial_\alpha H = \check K_c\alpha, \\
    \alpha_t &= -\partial_c H .

With :math:`\alpha' = \alpha - \bar\alpha` and the cumulative sums
:math:`A^m = \sum_{j \le m}\alpha'^j` (which do not depend on ``c``), the cometric of
Theorem 3.5 becomes

.. math::

    H = \tfrac12\Big(\ell_c \sum_m \ell^m |A^m|^2 - \big|\sum_m \ell^m A^m\big|^2\Big),

a function of the edge lengths only (Lemma 6.3).  Hence
:math:`\partial H/\partial\ell^m = \frac12(S_2 + \ell_c|A^m|^2) - \langle S_1, A^m\rangle`
with :math:`S_1 = \sum\ell^m A^m`, :math:`S_2 = \sum\ell^m|A^m|^2`, and
:math:`\partial_c H = D_s^*\big(\frac{\partial H}{\partial\ell}\, e\big)`: an exact
gradient in O(n).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _kernels as kern
from ._integrate import MAX_NFEV, check_solver_options, check_tolerances, integrate
from ._validation import as_polygon, as_positive_scalar, as_times, as_vertex_field, check_closed

__all__ = ["hamiltonian", "hamiltonian_gradient", "shoot_hamiltonian", "HamiltonianResult"]


def _hamiltonian(ell: np.ndarray, alpha: np.ndarray, closed: bool = True) -> float:
    A = kern.prefix_sums(alpha, closed)
    # open polygons: no closing condition, so no -|S_1|^2 term (the cometric weights lack -lambda^i lambda^j)
    s1 = ell @ A if closed else np.zeros(A.shape[1])
    s2 = np.einsum("i,ij,ij->", ell, A, A)
    return 0.5 * (ell.sum() * s2 - s1 @ s1)


def _grad_c(c: np.ndarray, alpha: np.ndarray, closed: bool = True) -> np.ndarray:
    e = kern.edges(c, closed)
    ell = kern.lengths(e)
    A = kern.prefix_sums(alpha, closed)
    s1 = ell @ A if closed else np.zeros(A.shape[1])
    s2 = np.einsum("i,ij,ij->", ell, A, A)
    dH_dell = 0.5 * (s2 + ell.sum() * np.einsum("ij,ij->i", A, A)) - A @ s1
    # d ell^m / d c^{m+1} = e^m / ell^m and d ell^m / d c^m = -e^m / ell^m; with
    # D_s^* beta = roll(beta/ell, 1) - beta/ell this is D_s^*(dH/dell * e).
    return kern.d_s_adjoint(ell, dH_dell[:, None] * e, closed)


def hamiltonian(c, alpha, *, closed: bool = True) -> float:
    r"""The Hamiltonian :math:`H(c,\alpha) = \frac12 K_c(\alpha,\alpha)` of Definition 5.1.

    Parameters
    ----------
    c : array_like, shape (n, d)
    alpha : array_like, shape (n, d)
        Any covector; only its zero-sum part enters.
    closed : bool
        ``False``: an open polygon (Remark 4.4), with the extended cometric of its open section.

    Returns
    -------
    float
        Equals ``0.5 * np.einsum("ij,ik,jk->", extended_cometric(c), alpha, alpha)``, in O(n).
    """
    c = as_polygon(c, closed=closed)
    alpha = as_vertex_field(alpha, c.shape, "alpha")
    return float(_hamiltonian(kern.lengths(kern.edges(c, closed)), alpha, closed))


def hamiltonian_gradient(c, alpha, *, closed: bool = True) -> tuple[np.ndarray, np.ndarray]:
    r"""Exact gradient :math:`(\partial_c H, \partial_\alpha H)` of the Hamiltonian (Section 5).

    Returns
    -------
    dH_dc, dH_dalpha : ndarray, shape (n, d)
        ``dH_dalpha`` is :math:`\check K_c\alpha` (:func:`curvelib.velocity`); ``dH_dc``
        is derived analytically (module docstring), O(n).
    """
    c = as_polygon(c, closed=closed)
    alpha = as_vertex_field(alpha, c.shape, "alpha")
    return _grad_c(c, alpha, closed), kern.velocity(kern.lengths(kern.edges(c, closed)), alpha, closed)


@dataclass
class HamiltonianResult:
    """A solution of Hamilton's equations, as returned by :func:`shoot_hamiltonian`.

    Attributes
    ----------
    t : ndarray, shape (T,)
    c, alpha : ndarray, shape (T, n, d)
        Positions and momenta.  If ``c0`` has zero mean, so has ``c`` at all times.
    hamiltonian : ndarray, shape (T,)
        :math:`H(c, \\alpha)`, conserved.
    status : str
        ``"completed"``, ``"edge_collapse"`` or ``"solver_failure"``.
    message : str
    nfev : int
    """

    t: np.ndarray
    c: np.ndarray
    alpha: np.ndarray
    hamiltonian: np.ndarray
    status: str
    message: str
    nfev: int
    solver: object = field(default=None, repr=False)

    @property
    def success(self) -> bool:
        return self.status == "completed"


def shoot_hamiltonian(c0, alpha0, t, *, closed: bool = True, rtol: float = 1e-10, atol: float = 1e-12,
                      method: str = "DOP853", collapse_tol: float = 1e-8, max_nfev: int = MAX_NFEV,
                      **solver_options) -> HamiltonianResult:
    r"""Integrate Hamilton's equations of Section 5 on all of :math:`\mathcal P^1`.

    Unlike :func:`curvelib.shoot`, nothing is projected: ``c0`` keeps its centroid and
    ``alpha0`` may have any sum.  By the theorem of Section 5 the range of
    :math:`\check K_c` is :math:`\mathcal P^1_0`, so the centroid of ``c`` stays fixed,
    and the curve is the geodesic with initial velocity ``velocity(c0, alpha0)``.

    Parameters
    ----------
    c0 : array_like, shape (n, d)
    alpha0 : array_like, shape (n, d)
        Initial momentum (covector), arbitrary.
    t : array_like, shape (T,)
        Strictly increasing output times, ``t[0]`` the initial time.
    closed : bool
        ``False``: an open polygon (Remark 4.4); its trapezoid-weighted centroid stays fixed.
    rtol, atol : float
        ``solve_ivp`` tolerances; ``atol`` is relative to the curve's length for ``c`` and
        to ``max|alpha0|`` for ``alpha``.
    collapse_tol : float
        Stop when the shortest edge falls below ``collapse_tol`` times the length.
    max_nfev : int
        Budget of right-hand-side evaluations (status ``"solver_failure"`` when it is spent).
    **solver_options
        ``max_step`` or ``first_step`` for ``solve_ivp``; other keywords are a ``TypeError``.

    Returns
    -------
    HamiltonianResult

    Examples
    --------
    Only the zero-sum part of the momentum matters, and the centroid stays where it is:

    >>> import numpy as np
    >>> import curvelib as cl
    >>> c0 = np.array([[2.0, 1.0], [1.0, 2.0], [0.0, 1.0], [1.0, 0.0]])
    >>> alpha0 = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, 2.0]])
    >>> a = cl.shoot_hamiltonian(c0, alpha0, [0.0, 0.3])
    >>> b = cl.shoot_hamiltonian(c0, alpha0 + [5.0, -1.0], [0.0, 0.3])
    >>> bool(np.allclose(a.c, b.c, atol=1e-9)), bool(np.allclose(a.c[-1].mean(axis=0), [1.0, 1.0]))
    (True, True)
    """
    check_solver_options(solver_options, "shoot_hamiltonian")
    closed = check_closed(closed)
    c0 = as_polygon(c0, "c0", closed=closed)
    alpha0 = as_vertex_field(alpha0, c0.shape, "alpha0", of="c0")
    t = as_times(t)
    n, d = c0.shape
    nd = n * d

    def rhs(_t, y):
        c, alpha = y[:nd].reshape(n, d), y[nd:].reshape(n, d)
        dc = kern.velocity(kern.lengths(kern.edges(c, closed)), alpha, closed)
        return np.concatenate((dc.ravel(), -_grad_c(c, alpha, closed).ravel()))

    def edge_lengths(y):
        return kern.lengths(kern.edges(y[:nd].reshape(n, d), closed))

    y0 = np.concatenate((c0.ravel(), alpha0.ravel()))
    length0 = float(kern.lengths(kern.edges(c0, closed)).sum())
    check_tolerances(rtol, atol)
    collapse_tol = as_positive_scalar(collapse_tol, "collapse_tol", 1e-300, 1.0)
    atol_vec = np.concatenate((np.full(nd, atol * length0), np.full(nd, atol * max(np.abs(alpha0).max(), 1e-300))))
    run = integrate(rhs, t, y0, rtol=rtol, atol=atol_vec, method=method, edge_lengths=edge_lengths,
                    collapse_tol=collapse_tol, max_nfev=max_nfev, **solver_options)
    c = run.y[:, :nd].reshape(-1, n, d)
    alpha = run.y[:, nd:].reshape(-1, n, d)
    H = np.array([_hamiltonian(kern.lengths(kern.edges(ci, closed)), ai, closed) for ci, ai in zip(c, alpha)])
    return HamiltonianResult(t=run.t, c=c, alpha=alpha, hamiltonian=H, status=run.status,
                             message=run.message, nfev=run.nfev, solver=run.solver)
