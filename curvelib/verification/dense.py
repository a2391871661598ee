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

__all__ = ["random_polygon", "random_open_polygon", "difference_matrix", "dense_d_s", "dense_momentum_matrix",
           "dense_cometric_weights", "lstsq_inverse", "mass_matrix", "hamiltonian_hessian", "penrose_residuals",
           "extended_cometric_steps", "trapezoid_weights", "bordered_extended_cometric", "position_gradient",
           "euler_lagrange_acceleration", "gram_matrix", "lagrangian_acceleration", "elastic_euler_lagrange_acceleration",
           "dense_horizontal_projection", "brute_force_meets"]


def random_polygon(rng, n, d, mean_zero=True):
    """A random polygon ``(n, d)``: a circle in the first two coordinates plus noise 0.3."""
    theta = 2 * np.pi * np.arange(n) / n
    base = np.zeros((n, d))
    base[:, 0], base[:, 1] = np.cos(theta), np.sin(theta)
    c = base + 0.3 * rng.normal(size=(n, d))
    return c - c.mean(axis=0) if mean_zero else c


def random_open_polygon(rng, n, d):
    """A random open polygon ``(n, d)``: three quarters of a circle plus noise 0.2, integral over [0, 2 pi] zero."""
    theta = np.linspace(0, 1.5 * np.pi, n)
    c = np.zeros((n, d))
    c[:, 0], c[:, 1] = np.cos(theta), np.sin(theta)
    c = c + 0.2 * rng.normal(size=(n, d))
    return c - trapezoid_weights(n) @ c


def trapezoid_weights(n):
    r""":math:`\frac1{2\pi}\int_0^{2\pi} h\,d\theta = w^T h` for the hat functions at :math:`2\pi i/(n-1)`: the trapezoid rule."""
    w = np.ones(n)
    w[[0, -1]] = 0.5
    return w / w.sum()


def difference_matrix(n, closed=True):
    """``(D h)^i = h^{i+1} - h^i``: cyclic ``(n, n)``, or open ``(n - 1, n)``."""
    D = np.roll(np.eye(n), 1, axis=1) - np.eye(n)
    return D if closed else D[:-1]


def _lengths(c, closed=True):
    return np.abs(difference_matrix(len(c), closed) @ c) if c.ndim == 1 else \
        np.linalg.norm(difference_matrix(len(c), closed) @ c, axis=1)


def dense_d_s(c):
    """:math:`D_s` of Lemma 3.4 as a dense ``(n, n)`` matrix: ``diag(1/ell) D``."""
    return np.diag(1 / _lengths(c)) @ difference_matrix(len(c))


def dense_momentum_matrix(c, closed=True):
    """Scalar ``(n, n)`` matrix ``M`` with :math:`G_c(h, k) = \\sum_{coords} h^T M k` (Definition 2.4).

    ``closed=False``: the open polygon's integral over its ``n - 1`` edges (Remark 4.4).
    """
    ell = _lengths(c, closed)
    D = difference_matrix(len(c), closed)
    return D.T @ np.diag(1 / ell) @ D / ell.sum()


def bordered_extended_cometric(c, closed=True):
    r"""The extended cometric of Definition 5.1 from its definition, by a bordered linear system.

    :math:`\check K\alpha` is the velocity ``h`` in the section :math:`w^T h = 0` whose momentum is
    :math:`\iota_1^*\alpha`, i.e. :math:`Mh = \alpha - \mu w` with :math:`\mu` such that the
    right side annihilates constants: the system :math:`\begin{bmatrix}M & w\\ w^T & 0\end{bmatrix}`
    (``w`` the vertex mean if closed, the trapezoid rule if open), inverted densely.  Shares no
    code with the cumulative sums of :func:`curvelib.velocity` or the formulas of Lemma 5.4.
    """
    n = len(c)
    M = dense_momentum_matrix(c, closed)
    w = np.full(n, 1.0 / n) if closed else trapezoid_weights(n)
    B = np.block([[M, w[:, None]], [w[None, :], np.zeros((1, 1))]])
    return np.linalg.inv(B)[:n, :n]


def position_gradient(energy, c, eps=1e-6):
    """Central differences of a scalar function ``energy(c)`` in every coordinate of ``c`` (shape of ``c``)."""
    grad = np.zeros_like(c)
    for idx in np.ndindex(*c.shape):
        step = np.zeros_like(c)
        step[idx] = eps
        grad[idx] = (energy(c + step) - energy(c - step)) / (2 * eps)
    return grad


def euler_lagrange_acceleration(c, u, closed=True, eps=1e-6):
    """Acceleration from the discrete energy E = G_c(u, u)/2 by central finite differences.

    d/dt (M u) = dE/dc  =>  M c_tt = dE/dc - (D_c M [u]) u, solved with the Moore-Penrose
    pseudo-inverse of the dense momentum matrix and moved to the section (w^T c_tt = 0) by a constant.
    """
    from ..metric import metric, momentum

    grad = position_gradient(lambda x: 0.5 * metric(x, u, u, closed=closed), c, eps)
    dM_u = (momentum(c + eps * u, u, closed=closed) - momentum(c - eps * u, u, closed=closed)) / (2 * eps)
    acc = np.linalg.pinv(dense_momentum_matrix(c, closed)) @ (grad - dM_u)
    w = np.full(len(c), 1.0 / len(c)) if closed else trapezoid_weights(len(c))
    return acc - w @ acc


def gram_matrix(metric, c):
    """The ``(n d, n d)`` matrix of a metric ``metric(c, h, k)`` on vertex velocities (flattened ``(n, d)``), from its
    values on pairs of basis vectors."""
    n, d = c.shape
    basis = np.eye(n * d).reshape(n * d, n, d)
    return np.array([[metric(c, h, k) for k in basis] for h in basis])


def lagrangian_acceleration(metric, c, u, closed=True, eps=1e-6):
    """The geodesic acceleration of a metric ``metric(c, h, k)`` from :math:`E = G_c(u, u)/2` alone: the dense Gram
    matrix (:func:`gram_matrix`), central differences of ``E`` in ``c`` and of the momentum ``Gram(c) u`` along
    ``u``, the Moore-Penrose pseudo-inverse; moved to the translation section by a constant."""
    n, d = c.shape
    grad = position_gradient(lambda x: 0.5 * metric(x, u, u), c, eps)
    dM_u = (gram_matrix(metric, c + eps * u) @ u.ravel() - gram_matrix(metric, c - eps * u) @ u.ravel()) / (2 * eps)
    acc = (np.linalg.pinv(gram_matrix(metric, c)) @ (grad.ravel() - dM_u)).reshape(n, d)
    w = np.full(n, 1.0 / n) if closed else trapezoid_weights(n)
    return acc - w @ acc


def elastic_euler_lagrange_acceleration(c, u, a, b, closed=True, scale_invariant=True, flat=0.0, eps=1e-6):
    """:func:`lagrangian_acceleration` of :math:`G^{a,b}` (its value from :func:`curvelib.elastic.elastic_metric_value`,
    nothing else of that module)."""
    from ..elastic import elastic_metric_value

    return lagrangian_acceleration(lambda x, h, k: elastic_metric_value(x, h, k, a, b, closed, scale_invariant, flat),
                                   c, u, closed, eps)


def dense_horizontal_projection(c, u, closed=True):
    r"""The :math:`G`-orthogonal projection onto the complement of the rotations, by dense linear algebra.

    The vertical vectors :math:`A_k c` (all skew ``A_k``, built here by hand) as columns of a
    matrix ``V`` of the flattened ``(n d)`` velocities, ``G`` the Kronecker-expanded momentum
    matrix: :math:`u - V(V^TGV)^+V^TGu`.
    """
    n, d = c.shape
    G = np.kron(dense_momentum_matrix(c, closed), np.eye(d))          # vertex-major flattening
    cols = []
    for j in range(d):
        for k in range(j + 1, d):
            A = np.zeros((d, d))
            A[j, k], A[k, j] = 1.0, -1.0
            cols.append((c @ A).ravel())
    V = np.array(cols).T
    x = u.ravel()
    return (x - V @ np.linalg.pinv(V.T @ G @ V) @ (V.T @ G @ x)).reshape(n, d)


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


def brute_force_meets(P, closed=True):
    """Whether two edges of the polygon ``P`` (``(m, 2)``, no two consecutive points equal) meet where they should not:
    every pair of edges tested (O(m^2) orientation tests), the reference of the sweep of
    :mod:`curvelib._segment_sweep`.  Non-adjacent closed segments must not share a point; adjacent ones only their
    common vertex."""
    P = np.asarray(P, dtype=float)
    m = len(P)
    edges = m if closed else m - 1
    a, b = P[:edges], np.roll(P, -1, axis=0)[:edges]

    def orient(p, q, r):
        return np.sign((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))

    def on(p, q, r):
        return ((np.minimum(p[..., 0], q[..., 0]) <= r[..., 0]) & (r[..., 0] <= np.maximum(p[..., 0], q[..., 0]))
                & (np.minimum(p[..., 1], q[..., 1]) <= r[..., 1]) & (r[..., 1] <= np.maximum(p[..., 1], q[..., 1])))

    for i in range(edges):
        j = np.arange(i + 1, edges)
        adjacent = (j == i + 1) | (closed & (i == 0) & (j == edges - 1) & (edges > 2))
        p1, q1, p2, q2 = a[i], b[i], a[j], b[j]
        d1, d2, d3, d4 = orient(p1, q1, p2), orient(p1, q1, q2), orient(p2, q2, p1), orient(p2, q2, q1)
        meets = ((d1 * d2 < 0) & (d3 * d4 < 0)) | ((d1 == 0) & on(p1, q1, p2)) | ((d2 == 0) & on(p1, q1, q2)) \
            | ((d3 == 0) & on(p2, q2, p1)) | ((d4 == 0) & on(p2, q2, q1))
        if np.any(meets & ~adjacent):
            return True
        # adjacent edges: only the common vertex; collinear and folding back means they overlap
        for k in j[adjacent]:
            shared = b[i] if k == i + 1 else a[i]
            u, v = (a[i], b[k]) if k == i + 1 else (b[i], a[k])
            if orient(u, shared, v) == 0 and np.dot(u - shared, v - shared) > 0:
                return True
    return False
