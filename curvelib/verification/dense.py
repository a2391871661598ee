r"""Dense references built from the definitions, independent of the O(n) kernels.

Difference quotients, Euclidean adjoints, least-squares inverses on the stated domains,
``numpy.linalg.pinv`` and explicit double loops: slow, obviously correct, and used by the
checks of :mod:`curvelib.verification.checks`, by the tests and by the book to compare the
cumulative-sum formulas of Lemma 3.4, Theorem 3.5 and Lemma 5.4 with their definitions.
"""

from __future__ import annotations

import numpy as np

from ..hamiltonian import hamiltonian
from ..metric import extended_cometric
from ..operators import edge_lengths, tail_sums

__all__ = ["random_polygon", "difference_matrix", "dense_d_s", "dense_momentum_matrix", "dense_cometric_weights",
           "lstsq_inverse", "mass_matrix", "hamiltonian_hessian", "penrose_residuals", "extended_cometric_steps"]


def random_polygon(rng, n, d, mean_zero=True):
    """A random polygon ``(n, d)``: a circle in the first two coordinates plus noise 0.3."""
    theta = 2 * np.pi * np.arange(n) / n
    base = np.zeros((n, d))
    base[:, 0], base[:, 1] = np.cos(theta), np.sin(theta)
    c = base + 0.3 * rng.normal(size=(n, d))
    return c - c.mean(axis=0) if mean_zero else c


def difference_matrix(n):
    """``(D h)^i = h^{i+1} - h^i`` (cyclic), shape ``(n, n)``."""
    return np.roll(np.eye(n), 1, axis=1) - np.eye(n)


def _lengths(c):
    return np.linalg.norm(np.roll(c, -1, axis=0) - c, axis=1)


def dense_d_s(c):
    """:math:`D_s` of Lemma 3.4 as a dense ``(n, n)`` matrix: ``diag(1/ell) D``."""
    return np.diag(1 / _lengths(c)) @ difference_matrix(len(c))


def dense_momentum_matrix(c):
    """Scalar ``(n, n)`` matrix ``M`` with :math:`G_c(h, k) = \\sum_{coords} h^T M k` (Definition 2.4)."""
    ell = _lengths(c)
    D = difference_matrix(len(c))
    return D.T @ np.diag(1 / ell) @ D / ell.sum()


def dense_cometric_weights(c):
    r""":math:`\lambda^1\lambda^{\max(i,j)} - \lambda^i\lambda^j` of Theorem 3.5 by an explicit double loop."""
    ell = _lengths(c)
    n = len(c)
    lam = np.array([ell[i:].sum() for i in range(n)])
    W = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            W[i, j] = lam[0] * lam[max(i, j)] - lam[i] * lam[j]
    return W


def lstsq_inverse(A, rhs, constraint):
    """Solve ``A x = rhs`` together with ``constraint @ x = 0`` in the least-squares sense."""
    M = np.vstack([A, constraint[None, :]])
    b = np.vstack([rhs, np.zeros((1, rhs.shape[1]))])
    return np.linalg.lstsq(M, b, rcond=None)[0]


def mass_matrix(n):
    r"""Gram matrix of the hat functions: :math:`\int h k\,d\theta = h^T M k` on :math:`\mathcal P^1` (uniform grid)."""
    dtheta = 2 * np.pi / n
    return dtheta / 6 * (4 * np.eye(n) + np.roll(np.eye(n), 1, 1) + np.roll(np.eye(n), -1, 1))



def penrose_residuals(c):
    r"""Residuals of the Penrose conditions of Lemma 5.2 for the polygon ``c``.

    ``G`` is the dense momentum matrix (from the definition), ``K`` the closed formula of
    Lemma 5.4; adjoints are Euclidean and, for the :math:`L^2(d\theta)`
    product on :math:`\mathcal P^1` with Gram matrix ``W``, ``W^-1 X^T W``.  Returns a dict of
    largest absolute residuals, relative to ``max|K| max|G|``.
    """
    n = len(c)
    G, K, W = dense_momentum_matrix(c), extended_cometric(c), mass_matrix(n)
    Wi = np.linalg.inv(W)
    scale = max(np.abs(K).max() * np.abs(G).max(), 1.0)
    res = {"GKG = G": G @ K @ G - G, "KGK = K": K @ G @ K - K, "(KG)^T = KG": (K @ G).T - K @ G,
           "(GK)^T = GK": (G @ K).T - G @ K, "(KG)^* = KG in L^2(dtheta)": Wi @ (K @ G).T @ W - K @ G,
           "(GK)^* = GK in L^2(dtheta)": W @ (G @ K).T @ Wi - G @ K}
    return {name: float(np.abs(r).max() / scale) for name, r in res.items()}



def extended_cometric_steps(c):
    r"""Relative residuals of the four steps in the proof of Lemma 5.4.

    With :math:`\lambda^i = \sum_{j\ge i}\ell^j`, :math:`\kappa^i = \sum_{j\ge i} j\ell^j` and
    :math:`W_{ij} = \lambda^1\lambda^{\max(i,j)} - \lambda^i\lambda^j` (1-based): Step 1
    :math:`\sum_i\lambda^i = \kappa^1`; Step 2 :math:`\sum_{i>j}\lambda^i = \sum_{i>j}(i-j)\ell^i`;
    Step 3 :math:`\sum_{ij}W_{ij} = \lambda^1\sum_k k^2\ell^k - (\kappa^1)^2` (``"step 3"``, corrected)
    and with :math:`\lambda^k` as printed (``"step 3 as printed"``); Step 4
    :math:`\sum_i W_{ij} = \lambda^1\kappa^j - \kappa^1\lambda^j`.  Residuals relative to :math:`\sum|W_{ij}|`.
    """
    n = len(c)
    ell, lam = edge_lengths(c), tail_sums(c)
    k = np.arange(1, n + 1)
    kap = np.array([np.sum(k[i:] * ell[i:]) for i in range(n)])
    W = dense_cometric_weights(c)
    scale = np.abs(W).sum()
    return {key: float(value) for key, value in {
            "step 1": abs(lam.sum() - kap[0]) / scale,
            "step 2": max(abs(lam[j + 1:].sum() - np.sum((k[j + 1:] - (j + 1)) * ell[j + 1:])) for j in range(n)) / scale,
            "step 3": abs(W.sum() - (lam[0] * np.sum(k**2 * ell) - kap[0] ** 2)) / scale,
            "step 3 as printed": abs(W.sum() - (lam[0] * np.sum(k**2 * lam) - kap[0] ** 2)) / abs(W.sum()),
            "step 4": np.abs(W.sum(axis=0) - (lam[0] * kap - kap[0] * lam)).max() / scale}.items()}



def hamiltonian_hessian(q):
    r"""The full ``(nd, nd)`` extended cometric as the Hessian in :math:`\alpha` of the O(n) Hamiltonian.

    Independent of the closed formula of Lemma 5.4: :math:`H` is quadratic,
    so the polarization :math:`H(e_a + e_b) - H(e_a) - H(e_b)` is its Hessian exactly.
    """
    n, d = np.shape(q)
    basis = np.eye(n * d).reshape(n * d, n, d)
    single = np.array([hamiltonian(q, e) for e in basis])
    return np.array([[hamiltonian(q, a + b) for b in basis] for a in basis]) - single[:, None] - single[None, :]
