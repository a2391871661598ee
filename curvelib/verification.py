r"""Independent checks of the paper's computable statements, and the verification ledger.

Two parts:

1. *Dense references* built from the definitions (difference quotients, Euclidean
   adjoints, least-squares inverses on the stated domains, ``numpy.linalg.pinv``),
   independent of the O(n) cumulative-sum kernels.  The test suite uses them too.
2. *Checks*: one function per statement, each returning a :class:`Check` with the
   measured figure (largest deviation, or an observed rate) and the status.  The book's
   verification ledger (``book/ledger.ipynb``) is generated from :data:`LEDGER`;
   ``tests/test_ledger.py`` runs every check and verifies that the tests and notebooks it
   cites exist.

Statuses: ``"holds"``; ``"fails as printed"`` (the printed statement is refuted by the
figure); ``"holds after correction"`` (the corrected statement, stated in ``correction``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import examples, planar, solitons, unscaled
from .conservation import angular_momentum, scaling_momentum
from .geodesic import geodesic_acceleration, shoot
from .hamiltonian import hamiltonian, shoot_hamiltonian
from .lddmm import gaussian_kernel
from .metric import cometric, extended_cometric, metric, momentum, velocity
from .operators import (
    curve_length,
    d_s,
    d_s_adjoint,
    d_s_adjoint_inverse,
    d_s_inverse,
    edge_lengths,
    pi_0,
    pi_1,
    tail_sums,
    times_ds,
)
from .topology import close_far_pair

__all__ = ["random_polygon", "difference_matrix", "dense_d_s", "dense_momentum_matrix", "dense_cometric_weights",
           "lstsq_inverse", "mass_matrix", "hamiltonian_hessian", "penrose_residuals", "extended_cometric_steps",
           "Check", "LEDGER", "run_ledger"]


# ----------------------------------------------------------------- dense references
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
    """:math:`D_s` of Lemma ``lem:p:Ds2`` as a dense ``(n, n)`` matrix: ``diag(1/ell) D``."""
    return np.diag(1 / _lengths(c)) @ difference_matrix(len(c))


def dense_momentum_matrix(c):
    """Scalar ``(n, n)`` matrix ``M`` with :math:`G_c(h, k) = \\sum_{coords} h^T M k` (Def. ``def:m:metric``)."""
    ell = _lengths(c)
    D = difference_matrix(len(c))
    return D.T @ np.diag(1 / ell) @ D / ell.sum()


def dense_cometric_weights(c):
    r""":math:`\lambda^1\lambda^{\max(i,j)} - \lambda^i\lambda^j` of Thm ``thm:p:cometric`` by an explicit double loop."""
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


# ----------------------------------------------------------------- checks
@dataclass
class Check:
    """The outcome of one check: the figure measured and the resulting status."""

    figure: float
    what: str
    status: str = "holds"
    correction: str = ""

    def __post_init__(self):
        self.figure = float(self.figure)


def _verdict(figure, tol, greater=False):
    ok = figure >= tol if greater else figure <= tol
    return "holds" if ok else "fails"


def _erratum(printed_error, corrected_error, tol=1e-9, printed_tol=1e-3):
    """Status of a statement refuted as printed (error > printed_tol) whose correction holds (error <= tol)."""
    return "holds after correction" if printed_error > printed_tol and corrected_error <= tol else "fails"


def _rel(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))


def _polygons(seed=0, shapes=((5, 2), (9, 2), (8, 3))):
    rng = np.random.default_rng(seed)
    return rng, [random_polygon(rng, n, d) for n, d in shapes]


def _largest_deviation(deviations, seed, shapes=((5, 2), (9, 2), (8, 3))) -> float:
    """Largest of the values ``deviations(rng, c)`` returns, over seeded random polygons of the given shapes."""
    rng, polys = _polygons(seed, shapes)
    return float(max(max(deviations(rng, c)) for c in polys))


def check_operators():
    def deviations(rng, c):
        n, d = c.shape
        h = rng.normal(size=(n, d))
        k = pi_0(c, rng.normal(size=(n, d)))
        alpha = pi_1(rng.normal(size=(n, d)))
        D = dense_d_s(c)
        return (_rel(d_s(c, h), D @ h), _rel(d_s_inverse(c, k), lstsq_inverse(D, k, np.ones(n) / n)),
                _rel(d_s_adjoint(c, h), D.T @ h),
                _rel(d_s_adjoint_inverse(c, alpha), lstsq_inverse(D.T, alpha, np.ones(n))))

    dev = _largest_deviation(deviations, 1)
    return Check(dev, "largest relative deviation of D_s, D_s^-1, D_s^*, (D_s^*)^-1 from dense references",
                 _verdict(dev, 1e-10))


def check_metric():
    def deviations(rng, c):
        h, k = rng.normal(size=(2,) + c.shape)
        a, b = pi_1(h), pi_1(k)
        M = dense_momentum_matrix(c)
        dual = cometric(c, a, b)
        return (_rel(np.einsum("ij,ik,jk->", M, h, k), metric(c, h, k)), _rel(momentum(c, h), M @ h),
                _rel(np.einsum("ij,ik,jk->", np.linalg.pinv(M), a, b), dual),
                _rel(np.einsum("ij,ik,jk->", dense_cometric_weights(c), a, b), dual))

    dev = _largest_deviation(deviations, 2)
    return Check(dev, "metric, momentum and cometric against the dense double sums and pinv", _verdict(dev, 1e-9))


def check_nondegenerate():
    _, polys = _polygons(3)
    eigenvalues = [np.linalg.eigvalsh(dense_momentum_matrix(c)) for c in polys]
    ratio = min(ev[1] / ev[-1] for ev in eigenvalues)
    return Check(ratio, "smallest ratio of the 2nd to the largest eigenvalue of G (kernel = constants only)",
                 _verdict(ratio, 1e-8, greater=True))


def check_invariance():
    def deviations(rng, c):
        n, d = c.shape
        h, k = rng.normal(size=(2, n, d))
        g = metric(c, h, k)
        Q = np.linalg.qr(rng.normal(size=(d, d)))[0]
        sub = [examples.subdivide(x, 3) for x in (c, h, k)]
        return (_rel(metric(c @ Q.T, h @ Q.T, k @ Q.T), g), _rel(metric(3.7 * c, 3.7 * h, 3.7 * k), g),
                _rel(metric(*sub), g))

    dev = _largest_deviation(deviations, 4)
    return Check(dev, "rotations, scalings, and reparametrization by subdivision leave G unchanged",
                 _verdict(dev, 1e-10))


def check_appendix_b():
    def deviations(rng, c):
        h = rng.normal(size=c.shape)
        L = curve_length(c)
        a, b = pi_1(rng.normal(size=c.shape)), pi_1(rng.normal(size=c.shape))
        ell = edge_lengths(c)[:, None]
        A, B = d_s_adjoint_inverse(c, a) / ell, d_s_adjoint_inverse(c, b) / ell
        pinv = np.linalg.pinv(dense_momentum_matrix(c))
        return (_rel(momentum(c, h), d_s_adjoint(c, times_ds(c, d_s(c, h))) / L),
                _rel(L * np.sum(ell * A * B), np.einsum("ij,ik,jk->", pinv, a, b)))

    dev = _largest_deviation(deviations, 16)
    return Check(dev, "momentum = (1/L) D_s^*(D_s h ds) and G^-1 = L int <(D_s^*)^-1 a/ds, (D_s^*)^-1 b/ds> ds",
                 _verdict(dev, 1e-9))


def check_geodesic_equation():
    def deviations(rng, c):
        u = pi_1(rng.normal(size=c.shape))
        eps = 1e-6
        grad = np.zeros_like(c)
        for idx in np.ndindex(*c.shape):
            e = np.zeros_like(c)
            e[idx] = eps
            grad[idx] = (metric(c + e, u, u) - metric(c - e, u, u)) / (4 * eps)
        dG = (momentum(c + eps * u, u) - momentum(c - eps * u, u)) / (2 * eps)
        return (_rel(geodesic_acceleration(c, u), np.linalg.pinv(dense_momentum_matrix(c)) @ (grad - dG)),)

    dev = _largest_deviation(deviations, 5)
    return Check(dev, "Thm g:geo against the Euler-Lagrange equation by finite differences (d = 2, 3)",
                 _verdict(dev, 1e-6))


def check_totally_geodesic():
    t = np.linspace(0, 0.8, 5)

    def deviations(rng, c):
        u = 0.5 * pi_1(rng.normal(size=c.shape))
        coarse, fine = shoot(c, u, t), shoot(examples.subdivide(c, 3), examples.subdivide(u, 3), t)
        return (np.abs(fine.c - examples.subdivide(coarse.c, 3)).max(),)

    dev = _largest_deviation(deviations, 6)
    return Check(dev, "geodesic of subdivided data minus subdivided geodesic (max vertex distance)",
                 _verdict(dev, 1e-8))


def check_soliton():
    def deviations(rng, c):
        h = rng.normal(size=c.shape)
        k, kt = solitons.random_trig_field(rng, c.shape[1], 4)
        theta, alpha = solitons.point_masses(c, h)
        value = solitons.pair_momentum(c, h, kt)
        return (abs(value - (alpha * k(theta)).sum()) / (np.abs(alpha).sum() * np.abs(k(theta)).max()),)

    dev = _largest_deviation(deviations, 7, ((6, 2), (9, 2)))
    return Check(dev, "momentum paired with smooth test fields: quadrature vs point masses", _verdict(dev, 1e-11))


def check_self_intersection():
    t = np.linspace(0, 2 * np.pi, 401)
    c, ct = examples.self_intersection(t)
    residual = max(np.abs(-ci - geodesic_acceleration(ci, cti)).max() for ci, cti in zip(c, ct))
    return Check(float(residual), "closed form of Ex. ex:selfintersection in Thm g:geo (max residual)",
                 _verdict(residual, 1e-12))


def penrose_residuals(c):
    r"""Residuals of the Penrose conditions of Lemma ``lem:h:pseudo`` for the polygon ``c``.

    ``G`` is the dense momentum matrix (from the definition), ``K`` the closed formula of
    Lemma ``lem:h:extended_cometric``; adjoints are Euclidean and, for the :math:`L^2(d\theta)`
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


def check_pseudo_inverse():
    _, polys = _polygons(8)
    dev = max(max(penrose_residuals(c).values()) for c in polys)
    return Check(dev, "Penrose conditions, Euclidean and for the L^2(dtheta) product on P^1 (largest residual)",
                 _verdict(dev, 1e-10))


def check_extended_cometric():
    rng, polys = _polygons(9)
    dev, printed = 0.0, np.inf
    for c in polys:
        K = extended_cometric(c)
        dev = max(dev, _rel(K, np.linalg.pinv(dense_momentum_matrix(c))))
        alpha, beta = rng.normal(size=(2,) + c.shape)
        truth = np.einsum("ij,ik,jk->", K, alpha, beta)
        printed = min(printed, abs(np.einsum("ij,ik,jk->", K, alpha, alpha) - truth) / abs(truth))
    return Check(printed, "relative error of the printed form sum K_ij <alpha^i, alpha^j> (pinv agrees to "
                          f"{dev:.1e} with K_ij)", _erratum(printed, dev),
                 "K_c(alpha, beta) = sum_ij K_ij(c) <alpha^i, beta^j>")


def extended_cometric_steps(c):
    r"""Relative residuals of the four steps in the proof of Lemma ``lem:h:extended_cometric``.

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


def check_extended_cometric_steps():
    _, polys = _polygons(10)
    steps = [extended_cometric_steps(c) for c in polys]
    dev = max(max(v for key, v in s.items() if key != "step 3 as printed") for s in steps)
    printed = min(s["step 3 as printed"] for s in steps)
    return Check(printed, f"relative error of Step 3 as printed (Steps 1, 2, 4 and corrected 3 hold to {dev:.1e})",
                 _erratum(printed, dev, tol=1e-12), "Step 3 ends with lambda^1 sum_k k^2 ell^k - (kappa^1)^2")


def check_hamiltonian_theorem():
    rng = np.random.default_rng(11)
    c0 = random_polygon(rng, 7, 2)
    alpha0 = rng.normal(size=c0.shape) + 3.0
    t = np.linspace(0, 0.8, 9)
    ham = shoot_hamiltonian(c0, alpha0, t)
    shifted = shoot_hamiltonian(c0, alpha0 + [1.0, -2.0], t)
    geo = shoot(c0, velocity(c0, alpha0), t)
    dev = max(np.abs(ham.c - geo.c).max(), np.abs(shifted.c - ham.c).max(), np.abs(ham.c.mean(axis=1)).max())
    return Check(dev, "Hamilton's equations from a non-zero-sum alpha0 vs the geodesic, vs alpha0 + const, centroid",
                 _verdict(dev, 1e-8))


def check_conservation():
    rng = np.random.default_rng(12)
    c0 = random_polygon(rng, 9, 2)
    u0 = 0.6 * pi_1(rng.normal(size=c0.shape))
    g = shoot(c0, u0, np.linspace(0, 1.5, 31))
    L = angular_momentum(g.c, g.u)[:, 0, 1]
    S = scaling_momentum(g.c, g.u)
    dev = max(np.ptp(g.energy) / g.energy[0], np.ptp(L) / np.abs(L).max(), np.ptp(S) / np.sqrt(g.energy[0]))
    return Check(float(dev), "relative drift of energy, angular and scaling momentum along a geodesic",
                 _verdict(dev, 1e-8))


def hamiltonian_hessian(q):
    r"""The full ``(nd, nd)`` extended cometric as the Hessian in :math:`\alpha` of the O(n) Hamiltonian.

    Independent of the closed formula of Lemma ``lem:h:extended_cometric``: :math:`H` is quadratic,
    so the polarization :math:`H(e_a + e_b) - H(e_a) - H(e_b)` is its Hessian exactly.
    """
    n, d = np.shape(q)
    basis = np.eye(n * d).reshape(n * d, n, d)
    single = np.array([hamiltonian(q, e) for e in basis])
    return np.array([[hamiltonian(q, a + b) for b in basis] for a in basis]) - single[:, None] - single[None, :]


def check_landmark_cometric():
    rng = np.random.default_rng(13)
    q = random_polygon(rng, 8, 2)
    dev = _rel(hamiltonian_hessian(q), np.kron(extended_cometric(q), np.eye(q.shape[1])))
    return Check(dev, "Hessian of H in alpha vs K(q) kron I_d (relative)", _verdict(dev, 1e-12))


def check_interpretation():
    theta = np.linspace(0, 2 * np.pi, 4000, endpoint=False)
    a = examples.equilateral_polygon(examples.peanut(theta, 0.0), 24, edge_length=0.5)
    b = examples.equilateral_polygon(examples.peanut(theta, 0.85), 24, edge_length=0.5)
    h1 = _rel(extended_cometric(a), extended_cometric(b))
    gauss = float(np.abs(gaussian_kernel(a) - gaussian_kernel(b)).max())
    status = "holds" if h1 < 1e-10 and gauss > 0.5 else "fails"  # identical H^1, clearly different Gaussian
    return Check(h1, f"H^1 weights of two landmarks with equal edge lengths differ by (relative); Gaussian by {gauss:.2f}",
                 status)


def check_basic_mapping():
    rng = np.random.default_rng(14)
    c = random_polygon(rng, 11, 2)
    c = c / curve_length(c)
    h = pi_1(rng.normal(size=c.shape))
    w, dw = planar.lift(c), planar.lift_velocity(c, h)
    dtheta = 2 * np.pi / len(c)
    x2, dx2 = dtheta * np.sum(np.abs(w) ** 2), dtheta * np.sum(np.abs(dw) ** 2)
    G = metric(c, h, h)
    corrected = abs(G - 4 * dx2 / x2) / G
    return Check(abs(G - dx2) / G, f"relative gap between G and the claimed isometric G^S at length 1 "
                                   f"(corrected form holds to {corrected:.1e})", _erratum(abs(G - dx2) / G, corrected),
                 "G = 4|dx|^2/|x|^2 with length = |x|^2/2; without 1/length: int <D_s h, D_s h> ds = 2|dx|^2")


def check_unit_length_remark():
    rng = np.random.default_rng(15)
    c0 = random_polygon(rng, 8, 2)
    c0 = c0 / curve_length(c0)
    u0 = pi_1(rng.normal(size=c0.shape))
    u0 = u0 - metric(c0, c0, u0) / metric(c0, c0, c0) * c0          # tangent to unit length
    t = np.linspace(0, 1.5, 16)
    g = shoot(c0, u0, t)
    drift_G = float(np.abs([curve_length(c) - 1 for c in g.c]).max())
    _, cu = unscaled.unscaled_shoot(c0, u0, t)
    growth = float(np.abs([curve_length(c) - 1 for c in cu]).max())
    # As printed ("not totally geodesic") it fails for G: the length stays 1; it holds for the unscaled metric.
    status = "holds after correction" if drift_G < 1e-8 and growth > 1e-2 else "fails"
    return Check(drift_G, f"length drift under G (the unscaled metric changes the length by {growth:.2f})", status,
                 "for G the unit-length curves are totally geodesic; not for the metric without 1/length")


def check_convergence_remark():
    study = planar.convergence_study(examples.bean, examples.bean_velocity, 2 ** np.arange(4, 10), 0.5)
    rate = study.rates["error_T"]
    return Check(rate, "observed W^{1,inf} order of convergence (bean, n = 16..512)", _verdict(rate, 0.9, True))


def check_fig_selfintersection():
    t = np.linspace(0, 2 * np.pi, 201)
    c0, u0 = examples.self_intersection(0.0)
    err = float(np.abs(shoot(c0, u0, t).c - examples.self_intersection(t)[0]).max())
    return Check(err, "shot 4-point geodesic vs the closed form over a period (max vertex error)",
                 "reproduced figure" if err < 1e-8 else "fails")


def check_fig_selfintersection4():
    t = np.linspace(0, 2 * np.pi, 201)
    c8, u8 = examples.self_intersection_8()
    err = float(np.abs(shoot(c8, u8, t).c - examples.subdivide(examples.self_intersection(np.pi / 4 + t)[0], 2)).max())
    return Check(err, "8-point geodesic vs the subdivided closed form (max vertex error)",
                 "reproduced figure" if err < 1e-8 else "fails")


def check_fig_kernels3():
    theta = np.linspace(0, 2 * np.pi, 8000, endpoint=False)
    q = examples.equilateral_polygon(examples.peanut(theta, 0.85), 40, edge_length=0.3)
    i, j, _ = close_far_pair(q)
    weight = float(gaussian_kernel(q)[i, j])
    return Check(weight, "Gaussian weight of the two marked points (close in space, far along the curve)",
                 "reproduced figure" if weight > 0.9 else "fails")


def check_fig_lddmm1():
    from .lddmm import lddmm_shoot, min_pairwise_distance, momentum_from_velocity

    q0, v0 = examples.self_intersection_8()
    t = np.linspace(0, np.pi, 181)
    gap = float(min_pairwise_distance(lddmm_shoot(q0, momentum_from_velocity(q0, v0), t).q).min())
    h1 = float(min_pairwise_distance(shoot(q0, v0, t).c).min())
    return Check(gap, f"smallest LDDMM landmark distance on [0, pi] (H^1 vertices meet: {h1:.1e})",
                 "reproduced figure" if gap > 1e-4 and h1 < 1e-8 else "fails")


@dataclass
class Entry:
    """One row of the ledger: a computable statement, its check, and where else it is checked.

    ``expect`` is the status the check must return: ``"holds"``, or ``"holds after
    correction"`` for a statement that is refuted as printed and whose correction holds.
    """

    label: str
    kind: str
    statement: str
    check: object
    tests: list
    notebook: str = ""
    expect: str = "holds"
    result: Check = field(default=None, repr=False)

    def run(self) -> Check:
        self.result = self.check()
        return self.result

    @property
    def passed(self) -> bool:
        return self.result is not None and self.result.status == self.expect


LEDGER = [
    Entry("lem:m:Ds, lem:p:Ds", "Lemma", "D_s^-1 inverts D_s between the mean-zero spaces (discrete form)",
          check_operators, ["tests/test_operators.py::test_d_s_inverse_is_inverse_on_its_domain"]),
    Entry("lem:p:Ds2", "Lemma", "O(n) formulas for D_s, D_s^-1, pi_0, pi_1, D_s^*, (D_s^*)^-1", check_operators,
          ["tests/test_operators.py::test_d_s_inverse_is_inverse_on_its_domain",
           "tests/test_operators.py::test_d_s_adjoint_inverse"]),
    Entry("lem:m:smooth", "Lemma", "G is non-degenerate on mean-zero velocities", check_nondegenerate,
          ["tests/test_metric.py::test_metric_and_momentum_against_dense"]),
    Entry("rem (after lem:m:smooth)", "Remark", "G is invariant under reparametrizations and scalings", check_invariance,
          ["tests/test_invariance.py::test_metric_invariances"]),
    Entry("thm:p:metric", "Theorem", "metric, momentum and cometric of polygons", check_metric,
          ["tests/test_metric.py::test_cometric_against_double_sum_and_pinv"]),
    Entry("lem:b:mom, lem:b:cometric", "Lemma (App. B)", "momentum (1/L) D_s^*(D_s h ds); cometric via (D_s^*)^-1",
          check_appendix_b, ["tests/test_metric.py::test_velocity_inverts_momentum"]),
    Entry("thm:s:totally", "Theorem", "polygons are totally geodesic", check_totally_geodesic,
          ["tests/test_examples.py::test_total_geodesy_random_polygon"], "self_intersection"),
    Entry("lem:s:mom, cor:s:soliton", "Corollary", "momenta of polygon geodesics are point masses", check_soliton,
          ["tests/test_solitons.py::test_momentum_is_point_masses"], "self_intersection"),
    Entry("thm:g:geo", "Theorem", "geodesic equation of polygons", check_geodesic_equation,
          ["tests/test_geodesic.py::test_acceleration_is_euler_lagrange"]),
    Entry("fig:selfintersection", "Figure", "the 4-point self-intersecting geodesic", check_fig_selfintersection,
          ["tests/test_examples.py::test_self_intersection_closed_form"], "self_intersection", "reproduced figure"),
    Entry("fig:selfintersection4", "Figure", "the 8-point geodesic", check_fig_selfintersection4,
          ["tests/test_examples.py::test_self_intersection_8_is_subdivided_square"], "self_intersection",
          "reproduced figure"),
    Entry("thm:m:geo", "Theorem", "geodesic equation on Lipschitz curves (through polygons and the exact planar "
          "geodesic of smooth curves)", check_convergence_remark, ["tests/test_planar.py::test_observed_convergence_rates"],
          "convergence"),
    Entry("ex:selfintersection", "Example", "closed-form self-intersecting geodesic", check_self_intersection,
          ["tests/test_topology.py::test_example_intersects_exactly_at_multiples_of_half_pi"], "self_intersection"),
    Entry("rem (after fig:selfintersection)", "Remark", "W^{1,inf} convergence O(1/n) for smooth data", check_convergence_remark, ["tests/test_planar.py::test_observed_convergence_rates"], "convergence"),
    Entry("lem:h:pseudo", "Lemma", "K_c is the Moore-Penrose pseudo-inverse of G_c", check_pseudo_inverse,
          ["tests/test_metric.py::test_extended_cometric_is_pseudo_inverse"], "hamiltonian"),
    Entry("thm (Sec. h)", "Theorem", "Hamilton's equations on P^1 give the geodesics; only the zero-sum part of alpha(0) "
          "matters", check_hamiltonian_theorem,
          ["tests/test_hamiltonian.py::test_hamiltonian_flow_is_the_geodesic"], "hamiltonian"),
    Entry("Noether (Sec. h)", "Consequence", "energy, angular and scaling momentum are conserved", check_conservation,
          ["tests/test_geodesic.py::test_shoot_conservation_laws"], "hamiltonian"),
    Entry("lem:h:extended_cometric", "Lemma", "closed formula for K_ij (printed with <alpha^i, alpha^j>)",
          check_extended_cometric, ["tests/test_errata.py::test_extended_cometric_pairs_alpha_with_beta"],
          "errata", "holds after correction"),
    Entry("lem:h:extended_cometric (proof)", "Proof step", "Steps 1-4 of the proof (Step 3 printed with lambda^k)", check_extended_cometric_steps, ["tests/test_errata.py::test_step_3_of_the_proof_needs_ell_not_lambda"],
          "errata", "holds after correction"),
    Entry("lem:l:cometrics", "Lemma", "the extended H^1 cometric is K(q) kron I_d", check_landmark_cometric,
          ["tests/test_metric.py::test_velocity_matches_dense_for_large_n"], "kernels"),
    Entry("rem:l:interpretation", "Remark", "H^1 weights depend only on edge lengths, Gaussian weights on distances", check_interpretation, ["tests/test_lddmm.py::test_equilateral_polygon_has_equal_edges"], "kernels"),
    Entry("fig:kernels3", "Figure", "H^1 vs Gaussian kernel weights at a folded landmark", check_fig_kernels3,
          ["tests/test_lddmm.py::test_kernel_definition"], "kernels", "reproduced figure"),
    Entry("fig:lddmm1", "Figure", "LDDMM geodesic from the Fig. 2 initial condition; landmarks never touch",
          check_fig_lddmm1, ["tests/test_lddmm.py::test_shoot_conserves_hamiltonian_and_solves_the_equations"], "lddmm",
          "reproduced figure"),
    Entry("lem:basic", "Lemma", "the basic mapping is a local isometry onto I_1 with G", check_basic_mapping,
          ["tests/test_errata.py::test_basic_mapping_is_not_an_isometry_for_G"], "errata", "holds after correction"),
    Entry("rem (end of Sec. basic)", "Remark", "unit-length curves are not totally geodesic", check_unit_length_remark,
          ["tests/test_errata.py::test_unit_length_curves_are_totally_geodesic_for_G"], "errata",
          "holds after correction"),
]


#: Labelled statements of Sections 2-7 and Appendix B that are not computable, with the reason.
NOT_COMPUTABLE = {
    "def:m:lipschitz": "definition", "def:m:metric": "definition (implemented as curvelib.metric)",
    "thm:m:manifold": "functional-analytic structure of the space of Lipschitz immersions",
    "thm:m:exp": "local well-posedness of the exponential map (infinite-dimensional)",
    "def:p:piecewise": "definition", "def:p:coordinates": "definition (the array conventions of curvelib)",
    "rem:totallygeodesic": "discussion of other metrics", "def:s:soliton": "definition",
    "def:h:hamiltonian": "definition (implemented as curvelib.hamiltonian)",
}


def run_ledger():
    """Run every check of :data:`LEDGER`; returns the entries with ``result`` filled in."""
    for entry in LEDGER:
        entry.run()
    return LEDGER
