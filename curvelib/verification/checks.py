r"""One check per computable statement of the paper: the figure it measures and its status.

Each ``check_*`` function computes one figure (a largest deviation from an independent
computation, or an observed rate) and returns a :class:`Check` with the status it implies:
``"holds"``; ``"holds after correction"`` (refuted as printed, the corrected statement of
``correction`` holds); ``"reproduced figure"``; ``"reconstructed figure"`` (a figure whose initial
data the paper does not print, rebuilt from assumed data); otherwise ``"fails"``.  Every check compares
curvelib with something that shares no code with the formula under test (dense matrices from
the definitions, finite differences, the closed form of Section 7, the continuous equation of
Theorem 2.8), so that a wrong formula changes the status: ``python -m curvelib.verification
--mutants`` shows which deliberate bugs each check catches.

:data:`CHECKS` maps the names used by the ledger's data (``book/ledger.yml``) to the functions.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import convergence, examples, planar, rotations, solitons, unscaled
from ..conservation import angular_momentum, scaling_momentum
from ..geodesic import geodesic_acceleration, shoot
from ..hamiltonian import hamiltonian, shoot_hamiltonian
from ..lddmm import (
    gaussian_kernel,
    lddmm_hamiltonian,
    lddmm_shoot,
    min_pairwise_distance,
    momentum_from_velocity,
)
from ..metric import cometric, extended_cometric, metric, momentum, velocity
from ..operators import (
    curve_length,
    d_s,
    d_s_adjoint,
    d_s_adjoint_inverse,
    d_s_inverse,
    edge_lengths,
    pi_0,
    pi_1,
    times_ds,
)
from ..smooth import chebyshev_angles, smooth_geodesic_acceleration
from ..topology import close_far_pair, self_intersections, winding_number
from .dense import (
    bordered_extended_cometric,
    dense_cometric_weights,
    dense_d_s,
    dense_horizontal_projection,
    dense_momentum_matrix,
    euler_lagrange_acceleration,
    extended_cometric_steps,
    hamiltonian_hessian,
    lstsq_inverse,
    penrose_residuals,
    random_open_polygon,
    random_polygon,
    trapezoid_weights,
)

__all__ = ["Check", "CHECKS"]


@dataclass
class Check:
    """The outcome of one check: the figure measured and the resulting status.

    ``details`` holds the secondary figures that ``what`` quotes, for the chapters that show them.
    """

    figure: float
    what: str
    status: str = "holds"
    correction: str = ""
    details: dict = field(default_factory=dict)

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
    """G has the constants as its only kernel, and its spectrum obeys bounds from the definition.

    With M the matrix of curvelib's momentum (columns ``momentum(c, e_j)``) and
    ``M = D^T diag(1/ell) D / L``: ``lambda_2(M) >= lambda_2(D^T D) / (L max ell)`` and
    ``lambda_max(M) <= lambda_max(D^T D) / (L min ell)``, ``lambda(D^T D) = 2 - 2 cos(2 pi k / n)``.
    The figure is the smallest ratio of a computed eigenvalue to its bound (>= 1 when it holds).
    """
    # a family: 24 seeded polygons, n = 4..15, d = 2 and 3 (a statement for every polygon)
    _, polys = _polygons(3, tuple((4 + k % 12, 2 + k % 2) for k in range(24)))
    worst, kernel_ok, dense = np.inf, True, 0.0
    for c in polys:
        n = len(c)
        M = np.array([momentum(c, np.outer(np.eye(n)[j], [1.0] + [0.0] * (c.shape[1] - 1)))[:, 0]
                      for j in range(n)]).T
        ev = np.linalg.eigvalsh(0.5 * (M + M.T))
        ell, L = edge_lengths(c), curve_length(c)
        laplace = 2 - 2 * np.cos(2 * np.pi * np.arange(n) / n)
        kernel = np.abs(M @ np.ones(n)).max() / np.abs(M).max()      # constants are in the kernel
        lower = ev[1] / (np.sort(laplace)[1] / (L * ell.max()))
        upper = (laplace.max() / (L * ell.min())) / ev[-1]
        worst = min(worst, lower, upper)
        kernel_ok = kernel_ok and kernel < 1e-12 and abs(ev[0]) < 1e-12 * ev[-1]
        dense = max(dense, _rel(M, dense_momentum_matrix(c)))         # the matrix is the one of Definition 2.4
    ok = worst >= 1 - 1e-12 and kernel_ok and dense < 1e-12
    return Check(worst, "smallest ratio of an eigenvalue of curvelib's momentum matrix to its bound from the "
                        f"definition, over 24 polygons (kernel = constants; the matrix against the dense one of "
                        f"Definition 2.4: {dense:.1e})", "holds" if ok else "fails", details={"dense": dense})


def check_invariance():
    def deviations(rng, c):
        n, d = c.shape
        h, k = rng.normal(size=(2, n, d))
        g = metric(c, h, k)
        Q = np.linalg.qr(rng.normal(size=(d, d)))[0]
        sub = [examples.subdivide(x, 3) for x in (c, h, k)]
        shifted = [np.roll(x, 2, axis=0) for x in (c, h, k)]            # the reparametrization theta -> theta + 4 pi / n
        reversed_ = [x[::-1] for x in (c, h, k)]                         # and theta -> -theta
        return (_rel(metric(c @ Q.T, h @ Q.T, k @ Q.T), g), _rel(metric(3.7 * c, 3.7 * h, 3.7 * k), g),
                _rel(metric(*sub), g), _rel(metric(*shifted), g), _rel(metric(*reversed_), g))

    dev = _largest_deviation(deviations, 4, tuple((4 + k, 2 + k % 2) for k in range(20)))
    return Check(dev, "rotations, scalings, and the reparametrizations by subdivision, by a shift of the grid and by "
                      "reversal leave G unchanged (20 polygons)", _verdict(dev, 1e-10))


def check_appendix_b():
    def deviations(rng, c):
        h = rng.normal(size=c.shape)
        L = curve_length(c)
        a, b = pi_1(rng.normal(size=c.shape)), pi_1(rng.normal(size=c.shape))
        ell = edge_lengths(c)[:, None]
        A, B = d_s_adjoint_inverse(c, a) / ell, d_s_adjoint_inverse(c, b) / ell
        M = dense_momentum_matrix(c)
        # both sides of Lemma B.1 against the dense matrix of the definition (the operators are
        # curvelib's; a wrong D_s^* would agree with a momentum built from it)
        return (_rel(momentum(c, h), M @ h), _rel(d_s_adjoint(c, times_ds(c, d_s(c, h))) / L, M @ h),
                _rel(L * np.sum(ell * A * B), np.einsum("ij,ik,jk->", np.linalg.pinv(M), a, b)))

    dev = _largest_deviation(deviations, 16)
    return Check(dev, "momentum = (1/L) D_s^*(D_s h ds) and G^-1 = L int <(D_s^*)^-1 a/ds, (D_s^*)^-1 b/ds> ds",
                 _verdict(dev, 1e-9))


def check_geodesic_equation():
    def deviations(rng, c):
        u = pi_1(rng.normal(size=c.shape))
        return (_rel(geodesic_acceleration(c, u), euler_lagrange_acceleration(c, u)),)

    dev = _largest_deviation(deviations, 5)
    return Check(dev, "Theorem 4.8 against the Euler-Lagrange equation by finite differences (d = 2, 3)",
                 _verdict(dev, 1e-6))


def check_totally_geodesic():
    """The geodesic of the space of curves from polygonal data is the polygon geodesic.

    Two comparisons: (1) the geodesic of subdivided data against the subdivided geodesic (any d),
    and (2) in the plane, the polygon geodesic of Theorem 4.8 against the geodesic of the
    Lipschitz curve in the whole space of curves, in closed form through the basic mapping
    (Section 7), which shares no code with the polygon equation.  (1) alone would pass any
    consistent equation built from per-edge terms.
    """
    t = np.linspace(0, 0.8, 5)

    def deviations(rng, c):
        u = 0.5 * pi_1(rng.normal(size=c.shape))
        coarse, fine = shoot(c, u, t), shoot(examples.subdivide(c, 3), examples.subdivide(u, 3), t)
        devs = [np.abs(fine.c - examples.subdivide(coarse.c, 3)).max()]
        if c.shape[1] == 2:
            devs.append(np.abs(planar.exact_planar_geodesic(c, u, t).c - coarse.c).max())
        return devs

    dev = _largest_deviation(deviations, 6)
    return Check(dev, "polygon geodesic vs the subdivided one and vs the closed-form geodesic of the space "
                      "of curves (max vertex distance)", _verdict(dev, 1e-8))


def check_soliton():
    def deviations(rng, c):
        h = rng.normal(size=c.shape)
        k, kt = solitons.random_trig_field(rng, c.shape[1], 4)
        theta, alpha = solitons.point_masses(c, h)
        value = solitons.pair_momentum(c, h, kt)
        return (abs(value - (alpha * k(theta)).sum()) / (np.abs(alpha).sum() * np.abs(k(theta)).max()),)

    dev = _largest_deviation(deviations, 7, ((6, 2), (9, 2)))
    return Check(dev, "momentum paired with smooth test fields: quadrature vs point masses", _verdict(dev, 1e-11))


def check_momentum_converse():
    """Lemma 4.6, both directions: the momentum is a sum of point masses iff h is piecewise linear.

    The momentum paired with a test field supported inside one edge (a bump vanishing at its
    end points) is 0 for every piecewise linear h (point masses sit at the vertices) and, for a
    smooth h that is not piecewise linear, equals the absolutely continuous part
    ``-(1/L) int <h_thth, k> dtheta / |c_theta|`` (integration by parts): non-zero.  Over 20
    seeded polygons with 4 to 13 vertices, the bump inside a random edge each time.
    """
    rng = np.random.default_rng(17)
    nodes, weights = np.polynomial.legendre.leggauss(40)
    linear, dev, smallest = 0.0, 0.0, np.inf
    for k in range(20):
        n = 4 + k % 10
        c = random_polygon(rng, n, 2)
        L, ell = curve_length(c), edge_lengths(c)
        dtheta = 2 * np.pi / n
        j = int(rng.integers(n))                      # the edge [theta_j, theta_j + dtheta] carrying the bump
        lo = j * dtheta
        a, b, phase = rng.normal(size=2), rng.normal(size=2), rng.uniform(0, 2 * np.pi)   # h = sin(2 theta + phase) b

        def k_theta(th, lo=lo, dtheta=dtheta, a=a):  # d/dtheta of sin^2(pi (theta - lo) / dtheta) a, inside edge j
            inside = (th > lo) & (th < lo + dtheta)
            return np.where(inside, np.pi / dtheta * np.sin(2 * np.pi * (th - lo) / dtheta), 0.0)[:, None] * a

        linear = max(linear, abs(solitons.pair_momentum(c, rng.normal(size=c.shape), k_theta, order=20)))
        smooth = solitons.pair_momentum(c, lambda th, b=b, ph=phase: 2 * np.cos(2 * th + ph)[:, None] * b, k_theta,
                                        order=20)
        th = lo + 0.5 * dtheta * (nodes + 1)
        bump = np.sin(np.pi * (th - lo) / dtheta) ** 2
        h_thth = -4 * np.sin(2 * th + phase)
        expected = -(1 / L) * (dtheta / ell[j]) * 0.5 * dtheta * np.sum(weights * h_thth * bump) * (a @ b)
        dev = max(dev, abs(smooth - expected) / abs(expected))
        smallest = min(smallest, abs(expected))
    status = "holds" if linear < 1e-14 and dev < 1e-10 and smallest > 1e-6 else "fails"
    return Check(dev, f"momentum inside an edge (20 polygons, n = 4..13): at most {linear:.1e} for a piecewise "
                      f"linear h; for h = sin(2 theta + phase) b at least {smallest:.1e}, matched to this relative error", status)


def check_self_intersection():
    t = np.linspace(0, 2 * np.pi, 401)
    c, ct = examples.self_intersection(t)
    residual = max(np.abs(-ci - geodesic_acceleration(ci, cti)).max() for ci, cti in zip(c, ct))
    # The example's claim: the curve passes through itself, so the winding number about the origin
    # is sgn(sin 2t) away from the multiples of pi/2, where the curve meets itself.
    off = t[np.abs(np.sin(2 * t)) > 0.05]
    winding_ok = all(winding_number(ci, [0.0, 0.0]) == np.sign(np.sin(2 * ti))
                     for ti, ci in zip(off, examples.self_intersection(off)[0]))
    meets = len(self_intersections(examples.self_intersection(np.pi / 2)[0])) > 0
    return Check(float(residual), "closed form of Example 4.9 in the equation of Theorem 4.8 (max residual); "
                                  "winding numbers sgn(sin 2t); self-intersection at pi/2",
                 "holds" if residual <= 1e-12 and winding_ok and meets else "fails")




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




def check_extended_cometric_steps():
    _, polys = _polygons(10)
    steps = [extended_cometric_steps(c) for c in polys]
    dev = max(max(v for key, v in s.items() if key != "step 3 as printed") for s in steps)
    printed = min(s["step 3 as printed"] for s in steps)
    return Check(printed, f"relative error of Step 3 as printed (Steps 1, 2, 4 and corrected 3 hold to {dev:.1e})",
                 _erratum(printed, dev, tol=1e-12), "Step 3 ends with lambda^1 sum_k k^2 ell^k - (kappa^1)^2")


def check_hamiltonian_theorem():
    """Theorem 5.3 over a family: Hamilton's equations give the geodesics, for any centroid of c(0), and only the
    zero-sum part of alpha(0) matters; along the flow the zero-sum part of alpha(t) is the momentum of c_t and
    the sum of alpha is conserved.
    """
    rng = np.random.default_rng(11)
    worst = {"geodesic": 0.0, "shift": 0.0, "momentum": 0.0, "sum": 0.0}
    for n, d in ((5, 2), (6, 3), (8, 2)):
        c0 = random_polygon(rng, n, d, mean_zero=False) + rng.normal(size=d)      # off the centroid
        alpha0 = rng.normal(size=c0.shape) + 3.0
        t = np.linspace(0, 0.5, 9)
        ham = shoot_hamiltonian(c0, alpha0, t)
        shifted = shoot_hamiltonian(c0, alpha0 + rng.normal(size=d), t)
        geo = shoot(c0, velocity(c0, alpha0), t)
        centred = ham.c - ham.c.mean(axis=1, keepdims=True)
        worst["geodesic"] = max(worst["geodesic"], np.abs(centred - geo.c).max())
        worst["shift"] = max(worst["shift"], np.abs(shifted.c - ham.c).max())
        for k in (0, 4, 8):
            zero_sum = ham.alpha[k] - ham.alpha[k].mean(axis=0)
            worst["momentum"] = max(worst["momentum"], _rel(zero_sum, momentum(geo.c[k], geo.u[k])))
        worst["sum"] = max(worst["sum"], np.abs(ham.alpha.sum(axis=1) - alpha0.sum(axis=0)).max())
    dev = float(max(worst.values()))
    return Check(dev, "largest of: Hamilton's flow (centred) vs the geodesic, vs alpha0 + const, the zero-sum part of "
                      "alpha(t) vs the momentum of c_t, the drift of sum alpha (three polygons, c(0) off the centroid)",
                 _verdict(dev, 1e-7), details=worst)


def check_conservation():
    """Energy, angular and scaling momentum along a geodesic: constant, and equal to their definitions.

    Each quantity is compared with an independent evaluation at sampled times: the energy with
    :math:`u^TMu` of the dense momentum matrix, the angular momentum's ``[0, 1]`` entry with
    :math:`G_c(u, Jc)` (the pairing of the momentum with the rotation :math:`Jc`, :math:`J` the quarter
    turn), the scaling momentum with :math:`\\frac{d}{dt}\\log\\ell_c` by central differences of the
    length; then their drifts along the path.
    """
    rng = np.random.default_rng(12)
    c0 = random_polygon(rng, 9, 2)
    u0 = 0.6 * pi_1(rng.normal(size=c0.shape))
    t = np.linspace(0, 1.5, 31)
    g = shoot(c0, u0, t)
    L = angular_momentum(g.c, g.u)[:, 0, 1]
    S = scaling_momentum(g.c, g.u)
    J = np.array([[0.0, -1.0], [1.0, 0.0]])
    definition = {
        "energy": max(abs(g.energy[k] - g.u[k].ravel() @ np.kron(dense_momentum_matrix(g.c[k]), np.eye(2))
                          @ g.u[k].ravel()) for k in (0, 15, 30)) / g.energy[0],
        "angular": max(abs(L[k] - metric(g.c[k], g.u[k], g.c[k] @ J.T)) for k in (0, 15, 30)) / np.abs(L).max(),
    }
    h = 1e-4
    near = shoot(c0, u0, [0.75 - h, 0.75, 0.75 + h])
    rate = (np.log(curve_length(near.c[2])) - np.log(curve_length(near.c[0]))) / (2 * h)
    definition["scaling"] = abs(rate - S[15]) / np.sqrt(g.energy[0])
    drift = max(np.ptp(g.energy) / g.energy[0], np.ptp(L) / np.abs(L).max(), np.ptp(S) / np.sqrt(g.energy[0]))
    dev = max(drift, definition["energy"], definition["angular"], definition["scaling"])
    return Check(float(dev), "largest of: the drift of energy, angular and scaling momentum along a geodesic (relative), "
                             "and their deviations from their definitions", _verdict(dev, 1e-8),
                 details={"drift": drift, **definition})


def check_planar_distances():
    r"""The exact planar distance (Stiefel and Grassmann closed forms) against the shooting method and two identities.

    Closed hexagons: the Stiefel closed form against Newton's method on the geodesic equation; modulo
    rotations the oriented Grassmannian against the same with the rotation unknown; modulo scaling
    :math:`d^2 = d_{full}^2 - \log^2(\ell_2/\ell_1)`; and the exhaustive sign search against the sweep.
    """
    from ..distances import geodesic_between

    rng = np.random.default_rng(20)
    theta = 2 * np.pi * np.arange(6) / 6
    c1 = np.stack([np.cos(theta), 0.7 * np.sin(theta)], 1) + 0.15 * rng.normal(size=(6, 2))
    c2 = 1.4 * (np.stack([np.cos(theta), np.sin(theta)], 1) + 0.2 * rng.normal(size=(6, 2)))
    devs = {}
    for rot in (False, True):
        exact = geodesic_between(c1, c2, modulo_rotations=rot)
        shot = geodesic_between(c1, c2, modulo_rotations=rot, method="shooting", u0=0.9 * exact.u0)
        devs["rotations" if rot else "stiefel"] = abs(exact.distance - shot.distance) / shot.distance
    full = geodesic_between(c1, c2).distance
    quotient = geodesic_between(c1, c2, modulo_scaling=True).distance
    devs["scaling"] = abs(quotient**2 - (full**2 - np.log(curve_length(c2) / curve_length(c1)) ** 2))
    # the signs: a turned target (where sign <Y1_i, Y2_i> is not the best pattern); the exhaustive search and
    # the sweep against the minimum of the frame distance over all 2^n patterns, evaluated without pruning
    n = 8
    theta = 2 * np.pi * np.arange(n) / n
    a = np.stack([np.cos(theta), np.sin(theta)], 1) + 0.3 * rng.normal(size=(n, 2))
    b = (np.stack([np.cos(theta), np.sin(theta)], 1) + 0.3 * rng.normal(size=(n, 2))) @ rotations.rotation_matrix(2.5).T
    (Ya, ra), (Yb, rb) = planar.closed_frame(a), planar.closed_frame(b)
    every = planar.frame_distance(np.einsum("pi,ij,ik->pjk", planar.signs.all_patterns(n), Ya, Yb))
    brute = np.sqrt(4 * np.log(rb / ra) ** 2 + 2 * np.nanmin(every) ** 2)
    devs["signs"] = max(abs(planar.planar_distance(a, b, sign_search=search).distance - brute) / brute
                        for search in ("exhaustive", "sweep"))
    # the logarithm inverts the exponential at a frame distance of 3 (inside the injectivity radius pi)
    Y = np.linalg.qr(rng.normal(size=(7, 2)))[0]
    V = rng.normal(size=(7, 2))
    V -= Y @ (Y.T @ V + V.T @ Y) / 2
    V *= 3.0 / np.linalg.norm(V)
    log = planar.stiefel_log(Y, planar.stiefel_exp(Y, V)([1.0])[0])
    devs["logarithm"] = float(np.abs(log.geodesic.velocity - V).max()) if log.success else np.inf
    dev = max(devs.values())
    return Check(dev, "largest of: exact vs shooting (relative, without and modulo rotations), the modulo-scaling "
                      "identity, both sign searches vs every pattern, the Stiefel logarithm vs the exponential",
                 _verdict(dev, 1e-9), details=devs)


def check_concentric_circles():
    r"""Remark 4.2: for the rotation-invariant G the regular polygons (discrete concentric circles) are totally geodesic.

    On the regular polygons :math:`\lambda R_\varphi c_0` the metric is :math:`(\delta\log\lambda)^2 + (\delta\varphi)^2`
    (:math:`G_c(c, c) = G_c(Jc, Jc) = 1`, :math:`G_c(c, Jc) = 0`), flat, so the geodesic from :math:`c_0` with velocity
    :math:`ac_0 + bJc_0` would be :math:`e^{at}R_{bt}c_0`; if they are totally geodesic, the shot geodesic is exactly
    that (over several n, a, b).  A generic velocity leaves the regular polygons (the check is not vacuous).
    """
    rng = np.random.default_rng(21)
    J = np.array([[0.0, -1.0], [1.0, 0.0]])
    worst, generic = 0.0, np.inf
    t = np.linspace(0, 1, 11)
    for n in (4, 5, 7, 12):
        theta = 2 * np.pi * np.arange(n) / n
        c0 = np.stack([np.cos(theta), np.sin(theta)], 1)
        for _ in range(3):
            a, b = rng.normal(size=2)
            g = shoot(c0, a * c0 + b * (c0 @ J.T), t)
            predicted = [np.exp(a * s) * c0 @ np.array([[np.cos(b * s), -np.sin(b * s)], [np.sin(b * s), np.cos(b * s)]]).T
                         for s in t]
            worst = max(worst, float(np.abs(g.c - np.array(predicted)).max()) / np.exp(abs(a)))
        other = shoot(c0, rng.normal(size=c0.shape), t).c[-1]
        generic = min(generic, np.ptp(edge_lengths(other)) / edge_lengths(other).mean())
    ok = worst < 1e-9 and generic > 1e-3
    return Check(worst, "largest vertex error of regular polygons shot with scaling and rotation velocities against "
                        f"exp(at) R(bt) c0 (a generic velocity breaks the regularity by {generic:.1e})",
                 "holds" if ok else "fails", details={"generic": generic})


def check_dimensions():
    """Theorem 4.1 and Remark 4.4: closed polygons modulo translations have dimension (n - 1) d, open ones n d.

    The rank of the dense metric matrix (Definition 2.4, every coordinate) on the vertex fields: (n - 1) d
    for closed polygons with n vertices, n d for open ones with n + 1 vertices (the paper's grid of n + 1
    points), over several n and d.
    """
    rng = np.random.default_rng(22)
    wrong = 0
    for n, d in ((4, 2), (7, 2), (6, 3), (9, 3)):
        for closed, vertices, rank in ((True, n, (n - 1) * d), (False, n + 1, n * d)):
            c = random_polygon(rng, n, d) if closed else random_open_polygon(rng, vertices, d)
            M = np.array([momentum(c, np.outer(np.eye(vertices)[j], np.eye(d)[0]), closed=closed)[:, 0]
                          for j in range(vertices)])
            # the rank, and the kernel: exactly the constants (the translations factored out)
            kernel_ok = np.abs(M @ np.ones(vertices)).max() < 1e-12 * np.abs(M).max()
            wrong += np.linalg.matrix_rank(np.kron(M, np.eye(d)), tol=1e-10) != rank or not kernel_ok
    return Check(wrong, "number of (n, d) where the metric's matrix does not have rank (n - 1) d (closed, n vertices) "
                        "or n d (open, n + 1 vertices) with the constants as its kernel", "holds" if wrong == 0 else "fails")


def check_lddmm_cometric():
    r"""Lemma 6.3, the LDDMM half: the Gaussian cometric on landmarks is :math:`K^H(q)\otimes I_d`.

    The Hessian in ``p`` of ``lddmm_hamiltonian`` by central differences against the kernel matrix
    :math:`k_{ij} = \exp(-|q_i - q_j|^2/(2\sigma^2))` written from its definition.
    """
    rng = np.random.default_rng(23)
    dev = 0.0
    for n, d, sigma in ((5, 2, 1.0), (7, 3, 0.6)):
        q = random_polygon(rng, n, d)
        p0 = rng.normal(size=(n, d))
        K = np.exp(-np.sum((q[:, None] - q[None]) ** 2, axis=-1) / (2 * sigma**2))
        h = 1e-4
        H = np.zeros((n * d, n * d))
        E = np.eye(n * d).reshape(n * d, n, d)
        def H_at(p):
            return lddmm_hamiltonian(q, p, sigma)

        for a in range(n * d):
            for b in range(n * d):
                plus, minus = E[a] + E[b], E[a] - E[b]
                H[a, b] = (H_at(p0 + h * plus) - H_at(p0 + h * minus) - H_at(p0 - h * minus) + H_at(p0 - h * plus)) / (4 * h * h)
        dev = max(dev, _rel(H, np.kron(K, np.eye(d))))
    return Check(dev, "Hessian of the LDDMM Hamiltonian in p vs the Gaussian kernel kron I_d (relative)", _verdict(dev, 1e-6))


def check_weights_locality():
    """Remark 6.4, first claim: the Gaussian weight of a pair depends on those two points only, the H^1 weight on all.

    Moving a third point changes no Gaussian entry of the pair and changes its H^1 entry.
    """
    rng = np.random.default_rng(24)
    q = random_polygon(rng, 10, 2)
    moved = q.copy()
    moved[5] += [0.3, -0.2]
    i, j = 1, 8
    gauss_change = abs(gaussian_kernel(moved)[i, j] - gaussian_kernel(q)[i, j])
    h1_change = abs(extended_cometric(moved)[i, j] - extended_cometric(q)[i, j]) / np.abs(extended_cometric(q)).max()
    ok = gauss_change == 0.0 and h1_change > 1e-3
    return Check(h1_change, f"change of the H^1 weight of a pair when a third point moves (relative; Gaussian: "
                            f"{gauss_change:.0e})", "holds" if ok else "fails", details={"gaussian": gauss_change})


def check_sign_patterns():
    r"""Lemma 7.1: every sign pattern of the lift gives the same curve, the lift is unique up to signs, and
    :math:`\Phi` closes the curve exactly on the constraint set :math:`S`.
    """
    rng = np.random.default_rng(25)
    dev = {"patterns": 0.0, "unique": 0.0, "closing": 0.0}
    for n in (5, 8, 13):
        c = random_polygon(rng, n, 2)
        w = planar.lift(c)
        for _ in range(6):
            s = rng.choice([-1.0, 1.0], size=n)
            dev["patterns"] = max(dev["patterns"], float(np.abs(planar.basic_mapping(s * w) - c).max()))
        # any other lift of c is +-w edge by edge: w' = sqrt(2 e' / dtheta) with e' = e forces w'^2 = w^2
        other = planar.lift(planar.basic_mapping(w * np.exp(1j * np.pi * rng.integers(0, 2, n))))
        dev["unique"] = max(dev["unique"], float(np.abs(np.abs(other) - np.abs(w)).max()
                                                  + np.abs(other**2 - w**2).max()))
        # on S (sum of w_i^2 = 0) the curve closes: the edges of Phi(w) sum to zero
        edges = np.diff(np.vstack([planar.basic_mapping(w), planar.basic_mapping(w)[:1]]), axis=0)
        dev["closing"] = max(dev["closing"], float(np.abs(edges - np.stack([(np.pi / n * w**2).real,
                                                                         (np.pi / n * w**2).imag], 1)).max()),
                             abs(complex(np.sum(w**2))) * np.pi / n)
    total = max(dev.values())
    return Check(total, "largest of: curves of random sign patterns vs c, other lifts vs +-w, the closing edge of "
                        "Phi on S", _verdict(total, 1e-12), details=dev)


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
    # The weights compared must be the H^1 cometric: any function of the edge lengths alone
    # would agree for a and b, so they are also checked against pinv of the metric's matrix.
    cometric_dev = max(_rel(extended_cometric(x), np.linalg.pinv(dense_momentum_matrix(x))) for x in (a, b))
    status = "holds" if h1 < 1e-10 and gauss > 0.5 and cometric_dev < 1e-9 else "fails"
    return Check(h1, f"H^1 weights of two landmarks with equal edge lengths differ by (relative); Gaussian by {gauss:.2f}",
                 status)


def check_basic_mapping():
    """Lemma 7.1 as printed (G = G^S) against the corrected G = 4 |dx|^2 / |x|^2, over 20 seeded unit-length polygons."""
    rng = np.random.default_rng(14)
    printed, corrected = np.inf, 0.0
    for k in range(20):
        c = random_polygon(rng, 4 + k % 12, 2)
        c = c / curve_length(c)
        h = pi_1(rng.normal(size=c.shape))
        w, dw = planar.lift(c), planar.lift_velocity(c, h)
        dtheta = 2 * np.pi / len(c)
        x2, dx2 = dtheta * np.sum(np.abs(w) ** 2), dtheta * np.sum(np.abs(dw) ** 2)
        G = metric(c, h, h)
        printed, corrected = min(printed, abs(G - dx2) / G), max(corrected, abs(G - 4 * dx2 / x2) / G)
    return Check(printed, f"smallest relative gap between G and the claimed isometric G^S at length 1 over 20 polygons "
                          f"(corrected form holds to {corrected:.1e})", _erratum(printed, corrected),
                 "G = 4|dx|^2/|x|^2 with length = |x|^2/2; without 1/length: int <D_s h, D_s h> ds = 2|dx|^2")


def check_unit_length_remark():
    """Remark 7.3 (last claim) for G and for the metric without 1/length, over 20 seeded unit-length polygons.

    Under G the length stays 1 along the geodesic tangent to the unit-length curves (they are totally
    geodesic); without 1/length it grows as 1 + t^2/4 from unit speed (the errata chapter derives it).
    """
    rng = np.random.default_rng(15)
    t = np.linspace(0, 1.5, 7)
    drift_G, growth, law = 0.0, np.inf, 0.0
    for k in range(20):
        c0 = random_polygon(rng, 4 + k % 8, 2 + (k % 5 == 4))
        c0 = c0 / curve_length(c0)
        u0 = pi_1(rng.normal(size=c0.shape))
        u0 = u0 - metric(c0, c0, u0) / metric(c0, c0, c0) * c0          # tangent to unit length
        u0 = 0.5 * u0 / np.sqrt(metric(c0, u0, u0))                       # speed 1/2: length 1 + t^2/16
        g = shoot(c0, u0, t)
        drift_G = max(drift_G, float(np.abs([curve_length(c) - 1 for c in g.c]).max()))
        _, cu = unscaled.unscaled_shoot(c0, u0, t)
        lengths = np.array([curve_length(c) for c in cu])
        growth = min(growth, float(lengths[-1] - 1))
        law = max(law, float(np.abs(lengths - (1 + metric(c0, u0, u0) * t**2 / 4)).max()))
    # The first claim: the scaling momentum G(c, c_t) = d/dt log l is invariant, so log l is affine in t, for
    # velocities that do change the length (5 polygons, random velocities)
    affine = 0.0
    for k in range(5):
        c0 = random_polygon(rng, 5 + k, 2)
        u0 = 0.5 * pi_1(rng.normal(size=c0.shape))
        g = shoot(c0, u0, t)
        log_length = np.log([curve_length(c) for c in g.c])
        affine = max(affine, float(np.abs(log_length - log_length[0] - metric(c0, c0, u0) * t).max()))
    # As printed ("not totally geodesic") it fails for G: the length stays 1; it holds for the unscaled metric.
    status = ("holds after correction" if drift_G < 1e-8 and growth > 1e-2 and law < 1e-8 and affine < 1e-8
              else "fails")
    return Check(drift_G, f"largest length drift under G over 20 polygons (without 1/length the length grows by at "
                          f"least {growth:.4f} by t = 1.5, as 1 + G(u, u) t^2/4 to {law:.0e}); log length = "
                          f"log l(0) + G(c, c_t) t to {affine:.0e} (first claim, 5 more polygons)", status,
                 "for G the unit-length curves are totally geodesic; not for the metric without 1/length",
                 {"scaling_momentum_affine": affine})


def random_smooth_data(rng, closed=True):
    """A seeded smooth planar immersion and velocity (callables of theta), for families of Theorem 2.8.

    Closed: the unit circle plus Fourier modes 2..4 whose derivative stays below 0.45 (an immersion); open: an
    arc of 0.8 turns plus the same kind of terms.  The velocity has modes 0..3 of size <= 0.3.
    """
    a, b = rng.uniform(-1, 1, size=(2, 3, 2)) * (0.05 / np.arange(2, 5))[:, None]
    va, vb = rng.uniform(-0.3, 0.3, size=(2, 4, 2))
    turn = 1.0 if closed else 0.8

    def curve(theta):
        k = np.arange(2, 5)[:, None] * theta[None, :]
        base = np.stack([np.cos(turn * theta), np.sin(turn * theta)], -1)
        return base + np.cos(k).T @ a + np.sin(k).T @ b

    def velocity(theta):
        k = np.arange(4)[:, None] * theta[None, :]
        return np.cos(k).T @ va + np.sin(k).T @ vb

    return curve, velocity


def smooth_geodesic_residual(t0=0.4, delta=0.05, m=512, *, closed=True, points=129, data=None):
    """Relative residual of Theorem 2.8 along the exact geodesic (closed form of Section 7).

    Closed: the bean on the grid of ``m`` points.  Open (Remark 4.4): the spiral arc
    (:func:`curvelib.examples.spiral_arc`) at ``points`` Chebyshev-Lobatto angles, its closed form
    integrated over ``m`` cells.  ``data = (curve, velocity)`` replaces the example.  ``c_t`` and ``c_tt``
    by 8th-order central differences in time of the closed form; the right-hand side by
    :func:`curvelib.smooth.smooth_geodesic_acceleration` (spectral in theta: FFT closed, Chebyshev open).
    """
    j = np.arange(-4, 5)
    times = np.r_[0.0, t0 + delta * j]
    if closed:
        curve, velocity = data or (examples.bean, examples.bean_velocity)
        c = planar.exact_smooth_geodesic(curve, velocity, times, m=m).c[1:]
    else:
        curve, velocity = data or (examples.spiral_arc, examples.spiral_arc_velocity)
        c = planar.exact_smooth_geodesic(curve, velocity, times, m=m, closed=False,
                                         theta=chebyshev_angles(points)).c[1:]
    first = np.array([1 / 280, -4 / 105, 1 / 5, -4 / 5, 0, 4 / 5, -1 / 5, 4 / 105, -1 / 280])
    second = np.array([-1 / 560, 8 / 315, -1 / 5, 8 / 5, -205 / 72, 8 / 5, -1 / 5, 8 / 315, -1 / 560])
    c_t, c_tt = np.tensordot(first, c, 1) / delta, np.tensordot(second, c, 1) / delta**2
    return float(np.abs(smooth_geodesic_acceleration(c[4], c_t, closed=closed) - c_tt).max() / np.abs(c_tt).max())


def check_smooth_geodesic_equation():
    """Theorem 2.8 (and Remark 4.4 for open curves) along exact smooth geodesics: the bean and the spiral arc,
    and a family of 10 closed and 10 open seeded smooth initial conditions (:func:`random_smooth_data`)."""
    closed_res, open_res = smooth_geodesic_residual(), smooth_geodesic_residual(closed=False)
    rng = np.random.default_rng(28)
    family = [smooth_geodesic_residual(closed=closed, m=256, points=129, data=random_smooth_data(rng, closed))
              for closed in (True, False) for _ in range(10)]
    res = max(closed_res, open_res, *family)
    return Check(res, f"largest relative residual of the geodesic equation of smooth curves along exact geodesics of "
                      f"the basic mapping: bean {closed_res:.1e}, open spiral arc (Remark 4.4) {open_res:.1e}, 10 closed "
                      f"and 10 open random smooth curves {max(family):.1e}", _verdict(res, 1e-9),
                 details={"closed": closed_res, "open": open_res, "family": max(family)})


def corollary_7_2_paths(samples=16):
    """The data of Corollary 7.2 (i): a unit-length 9-gon and a velocity; the projected flat geodesic of S
    (``exact_planar_geodesic(scale_invariant=False)``) and the G-geodesic from them on ``[0, 1.5]``.

    Returns ``(c0, u0, t, flat, geodesic_G)`` with paths of shape ``(samples, 9, 2)``.
    """
    rng = np.random.default_rng(19)
    c0 = random_polygon(rng, 9, 2)
    c0 = c0 / curve_length(c0)
    u0 = 0.1 * pi_1(rng.normal(size=c0.shape))
    t = np.linspace(0, 1.5, samples)
    return c0, u0, t, planar.exact_planar_geodesic(c0, u0, t, scale_invariant=False).c, shoot(c0, u0, t).c


def check_corollary_basic():
    """Corollary 7.2: (i) projected S-geodesics vs G-geodesics; (ii) G = 2 G^S on the Stiefel manifold.

    (i) The geodesic of the flat metric G^S on S from the lift of (c0, u0) projects to the geodesic of
    the metric without 1/length (``exact_planar_geodesic(scale_invariant=False)``, checked against its
    ODE), not to the G-geodesic: the figure is their largest vertex distance over t in [0, 1.5],
    relative to the size of the curve, for the data of :func:`corollary_7_2_paths` (the errata
    chapter's figure).  The status asks the same of 19 more seeded polygons (5 to 12 vertices), and
    (ii) G / G^S = 2 at unit length for tangent vectors of St of 20 seeded polygons.
    """
    c0, u0, t, flat, geodesic_G = corollary_7_2_paths()
    apart = float(np.abs(flat - geodesic_G).max() / np.abs(c0).max())
    _, ode = unscaled.unscaled_shoot(c0, u0, t)
    unscaled_dev = float(np.abs(flat - ode).max() / np.abs(c0).max())
    rng = np.random.default_rng(20)
    least_apart, t_family = apart, np.linspace(0, 1.5, 4)
    for k in range(19):
        c = random_polygon(rng, 5 + k % 8, 2)
        c = c / curve_length(c)
        u = 0.1 * pi_1(rng.normal(size=c.shape))
        flat_k = planar.exact_planar_geodesic(c, u, t_family, scale_invariant=False).c
        least_apart = min(least_apart, float(np.abs(flat_k - shoot(c, u, t_family).c).max() / np.abs(c).max()))
        unscaled_dev = max(unscaled_dev, float(np.abs(flat_k - unscaled.unscaled_shoot(c, u, t_family)[1]).max()
                                               / np.abs(c).max()))
    worst_ratio = 2.0
    for k in range(20):
        c = random_polygon(rng, 4 + k % 12, 2)
        c = c / curve_length(c)
        h = pi_1(rng.normal(size=c.shape))
        h = h - metric(c, c, h) / metric(c, c, c) * c                 # tangent to unit length
        dw = planar.lift_velocity(c, h)
        ratio = metric(c, h, h) / (2 * np.pi / len(c) * np.sum(np.abs(dw) ** 2))
        worst_ratio = ratio if abs(ratio - 2) > abs(worst_ratio - 2) else worst_ratio
    ok = least_apart > 1e-2 and unscaled_dev < 1e-8 and abs(worst_ratio - 2) < 1e-10
    return Check(apart, f"(i) projected S-geodesic vs G-geodesic, relative distance (at least {least_apart:.2f} over 20 "
                        f"polygons; vs the geodesic without 1/length: {unscaled_dev:.1e}); (ii) G / G^S on St = 2 to "
                        f"{abs(worst_ratio - 2):.0e} over 20 polygons", "holds after correction" if ok else "fails",
                 "(i) holds for the metric without 1/length, not for G; (ii) Phi is a homothety with G = 2 G^S",
                 {"unscaled_deviation": unscaled_dev, "ratio_on_stiefel": float(worst_ratio),
                  "least_apart": least_apart})


def check_convergence_remark():
    study = convergence.convergence_study(examples.bean, examples.bean_velocity, 2 ** np.arange(4, 10), 0.5)
    rate, vertex = study.rates["error_T"], study.rates["vertex_error"]
    # The W^{1,inf} order 1 alone is delivered by the interpolation error; the vertices converge at
    # order 2 only if the polygon geodesics approximate the true geodesic (a wrong equation stalls them).
    # The error at T recomputed from its definition for one n: the W^{1,inf} distance at t = T of the
    # shot polygon geodesic and the exact smooth one (a study reporting another time's error fails).
    n, m = int(study.ns[2]), 4 * int(study.ns.max())
    theta = 2 * np.pi * np.arange(m) / m
    ref = planar.exact_smooth_geodesic(examples.bean, examples.bean_velocity, [0.0, 0.5], m)
    idx = np.arange(n) * (m // n)
    shot = shoot(examples.bean(theta)[idx], examples.bean_velocity(theta)[idx], [0.0, 0.5], rtol=1e-11, atol=1e-13)
    at_T = convergence.w1inf_error(theta, ref.c[-1], ref.c_theta[-1], shot.c[-1])
    consistent = abs(study.error_T[2] - at_T) / at_T
    # the same orders for a family of 20 seeded smooth initial conditions (n = 16..64)
    rng = np.random.default_rng(410)
    family = [convergence.convergence_study(*random_smooth_data(rng), 2 ** np.arange(4, 7), 0.5).rates
              for _ in range(20)]
    family_rate = min(r["error_T"] for r in family)
    family_vertex = (min(r["vertex_error"] for r in family), max(r["vertex_error"] for r in family))
    ok = (rate >= 0.9 and 1.8 <= vertex <= 2.2 and consistent < 1e-6 and family_rate >= 0.9
          and 1.8 <= family_vertex[0] and family_vertex[1] <= 2.2)
    return Check(rate, f"observed W^{{1,inf}} order of convergence (bean, n = 16..512); vertices: order {vertex:.2f}; "
                       f"the error at T against its definition for n = {n}: {consistent:.1e} (relative); 20 random "
                       f"smooth curves (n = 16..64): W^{{1,inf}} orders >= {family_rate:.2f}, vertex orders "
                       f"{family_vertex[0]:.2f}..{family_vertex[1]:.2f}",
                 "holds" if ok else "fails", details={"vertex_order": vertex, "error_T_consistency": consistent,
                                                      "family_rate": family_rate, "family_vertex": family_vertex})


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
                 "reconstructed figure" if err < 1e-8 else "fails")


def check_fig_kernels3():
    theta = np.linspace(0, 2 * np.pi, 8000, endpoint=False)
    q = examples.equilateral_polygon(examples.peanut(theta, 0.85), 40, edge_length=0.3)
    i, j, _ = close_far_pair(q)
    weight = float(gaussian_kernel(q)[i, j])
    # The pair: by brute force, the closest pair at least a quarter of the curve apart along it.
    n = len(q)
    gap = np.abs(np.arange(n)[:, None] - np.arange(n)[None, :])
    far = np.minimum(gap, n - gap) >= n // 4
    dist = np.where(far, np.linalg.norm(q[:, None] - q[None, :], axis=-1), np.inf)
    pair_ok = set(np.unravel_index(np.argmin(dist), dist.shape)) == {i, j}
    # The Gaussian weight, exp(-|q_i - q_j|^2 / (2 sigma^2)) for sigma = 1, recomputed from the
    # distance; the H^1 weight of the pair is the cometric (pinv of the metric's matrix), and it does
    # not see the pair: its weight there is that of points as far apart along the curve elsewhere.
    gauss_ok = abs(weight - np.exp(-np.sum((q[i] - q[j]) ** 2) / 2)) < 1e-14
    K = np.linalg.pinv(dense_momentum_matrix(q))
    h1_ok = _rel(extended_cometric(q), K) < 1e-9
    shift = (j - i) % n
    same_gap = np.array([K[k, (k + shift) % n] for k in range(n)])
    h1_blind = abs(K[i, j] - np.median(same_gap)) < 0.05 * np.ptp(K)
    ok = weight > 0.9 and gauss_ok and h1_ok and pair_ok and h1_blind
    return Check(weight, "Gaussian weight of the two marked points (close in space, far along the curve; the pair "
                         "found by brute force); the H^1 weight there is that of any pair as far apart along the curve",
                 "reconstructed figure" if ok else "fails",      # the paper does not print its landmark
                 details={"pair": pair_ok, "h1_at_pair": float(K[i, j]), "h1_same_gap": float(np.median(same_gap))})


def lddmm_gap(t_end=2 * np.pi, samples=361, with_nfev=False):
    """Smallest LDDMM landmark distance from the Figure 2 data on ``[0, t_end]`` and the Hamiltonian drift.

    Returns ``(t, gap, drift, status)``, and the solver's number of right-hand-side evaluations if ``with_nfev``.
    """
    q0, v0 = examples.self_intersection_8()
    t = np.linspace(0, t_end, samples)
    # rtol 1e-9: the smallest distance agrees with rtol 1e-10 to 3e-12 (relative) at a third of the work
    geo = lddmm_shoot(q0, momentum_from_velocity(q0, v0), t, rtol=1e-9, atol=1e-11, max_nfev=400_000)
    out = (t, min_pairwise_distance(geo.q), float(np.ptp(geo.hamiltonian) / geo.hamiltonian[0]), geo.status)
    return out + (geo.nfev,) if with_nfev else out


def check_fig_lddmm1():
    """Figure 4: the H^1 vertices meet at pi/4, the LDDMM landmarks stay apart on every finite window.

    What is observed (and what the check asserts): on [0, 2 pi] the smallest distance is positive at
    every sample, and it keeps falling, roughly exponentially (1.3e-2 at pi, 1.5e-4 at 2 pi): it is
    not bounded away from zero by a constant on long windows.  LDDMM landmarks cannot meet in
    finite time, since the flow is a diffeomorphism; the solver's work grows as they approach
    (about 27 000 evaluations to 2 pi at the relative tolerance 1e-9), which bounds the window.
    """
    t, gap, drift, status = lddmm_gap()
    h1 = float(min_pairwise_distance(shoot(*examples.self_intersection_8(), np.linspace(0, np.pi, 181)).c).min())
    # the two geodesics share their initial velocity: the LDDMM momentum p0 gives K(q0) p0 = v0, and the
    # Hamiltonian (1/2) p^T K p, recomputed from the kernel, is the one the solver conserves
    q0, v0 = examples.self_intersection_8()
    p0 = momentum_from_velocity(q0, v0)
    same_velocity = float(np.abs(gaussian_kernel(q0) @ p0 - v0).max() / np.abs(v0).max())
    H0 = 0.5 * float(np.sum(p0 * (gaussian_kernel(q0) @ p0)))
    first = lddmm_shoot(q0, p0, [0.0, 0.1])
    hamiltonian_ok = abs(first.hamiltonian[0] - H0) < 1e-12 * H0 and abs(first.hamiltonian[-1] - H0) < 1e-8 * H0
    ok = (status == "completed" and gap.min() > 0 and drift < 1e-6 and h1 < 1e-8 and same_velocity < 1e-10
          and hamiltonian_ok)
    at_pi = float(gap[np.searchsorted(t, np.pi)])
    return Check(at_pi, f"smallest LDDMM landmark distance at t = pi (over [0, 2 pi]: {gap.min():.1e} > 0, "
                        f"Hamiltonian drift {drift:.0e}); H^1 vertices meet: {h1:.1e}",
                 "reconstructed figure" if ok else "fails")



def _open_deviation(deviations, seed, shapes=((2, 2), (6, 2), (9, 2), (7, 3))) -> float:
    """:func:`_largest_deviation` over seeded random *open* polygons (Remark 4.4)."""
    rng = np.random.default_rng(seed)
    return float(max(max(deviations(rng, random_open_polygon(rng, n, d))) for n, d in shapes))


def check_open_coordinates():
    """Remark 4.4: the open forms of Theorem 3.5, Lemma 5.4 and Theorem 4.8 against dense references.

    Metric and momentum against the dense matrix of the definition over the n - 1 edges, the
    cometric against its pseudo-inverse, the extended cometric and the O(n) velocity against the
    bordered system of Definition 5.1 with the open section, the Hamiltonian against the same,
    and the acceleration against the Euler-Lagrange equation by finite differences.
    """
    def deviations(rng, c):
        h, k = rng.normal(size=(2,) + c.shape)
        a, b = h - h.mean(axis=0), k - k.mean(axis=0)
        M = dense_momentum_matrix(c, closed=False)
        K = bordered_extended_cometric(c, closed=False)
        u = 0.5 * (h - trapezoid_weights(len(c)) @ h)
        return (_rel(metric(c, h, k, closed=False), np.einsum("ij,ik,jk->", M, h, k)),
                _rel(momentum(c, h, closed=False), M @ h),
                _rel(cometric(c, a, b, closed=False), np.einsum("ij,ik,jk->", np.linalg.pinv(M), a, b)),
                _rel(extended_cometric(c, closed=False), K), _rel(velocity(c, h, closed=False), K @ h),
                _rel(hamiltonian(c, h, closed=False), 0.5 * np.einsum("ij,ik,jk->", K, h, h)),
                _rel(geodesic_acceleration(c, u, closed=False), euler_lagrange_acceleration(c, u, closed=False)))

    dev = _open_deviation(deviations, 21)
    return Check(dev, "open metric, momentum, cometric, extended cometric, velocity, Hamiltonian and Theorem 4.8 "
                      "vs dense references and the Euler-Lagrange equation", _verdict(dev, 1e-6))


def open_geodesic_deviations(samples=5, seed=22):
    """Largest vertex distances for open polygons (Remark 4.4).

    Subdivided vs coarse geodesic, closed form vs shoot (G and without 1/length), Hamilton vs shoot.
    """
    t = np.linspace(0, 0.8, samples)
    rng = np.random.default_rng(seed)
    out = {"subdivision": 0.0, "closed form": 0.0, "closed form without 1/length": 0.0, "Hamilton": 0.0}
    for n, d in ((4, 2), (7, 2), (6, 3)):
        c = random_open_polygon(rng, n, d)
        u = 0.5 * rng.normal(size=c.shape)
        coarse = shoot(c, u, t, closed=False)
        fine = shoot(examples.subdivide(c, 3, closed=False), examples.subdivide(u, 3, closed=False), t, closed=False)
        out["subdivision"] = max(out["subdivision"], np.abs(fine.c - examples.subdivide(coarse.c, 3, closed=False)).max())
        ham = shoot_hamiltonian(c, momentum(c, u, closed=False), t, closed=False)
        out["Hamilton"] = max(out["Hamilton"], np.abs(ham.c - coarse.c).max())
        if d == 2:
            exact = planar.exact_planar_geodesic(c, u, t, closed=False)
            out["closed form"] = max(out["closed form"], np.abs(exact.c - coarse.c).max())
            flat = planar.exact_planar_geodesic(c, u, t, closed=False, scale_invariant=False)
            shot = shoot(c, u, t, closed=False, scale_invariant=False)
            out["closed form without 1/length"] = max(out["closed form without 1/length"], np.abs(flat.c - shot.c).max())
    return {k: float(v) for k, v in out.items()}


def _largest_of(devs, what, tol):
    """A check whose figure is the largest of several named deviations (kept in ``details``)."""
    dev = max(devs.values())
    return Check(dev, what, _verdict(dev, tol), details=devs)


def check_open_totally_geodesic():
    """Remark 4.4: open polygons are totally geodesic; the closed form over the sphere and the flat lift agree."""
    return _largest_of(open_geodesic_deviations(), "open polygons: geodesic of subdivided data vs subdivided geodesic, "
                       "vs the closed form of the basic mapping (cone over a sphere; flat without 1/length), vs "
                       "Hamilton's equations", 1e-8)


def rotation_deviations(seed=23):
    """Remark 4.3: horizontal projection vs dense, commuting with subdivision, horizontal geodesics of subdivided data."""
    t = np.linspace(0, 1.0, 5)
    rng = np.random.default_rng(seed)
    out = {"projection vs dense": 0.0, "projection and subdivision": 0.0, "horizontal geodesic and subdivision": 0.0,
           "angular momentum along it": 0.0}
    for closed in (True, False):
        for n, d in ((5, 2), (6, 3)):
            c = random_polygon(rng, n, d) if closed else random_open_polygon(rng, n, d)
            u = rng.normal(size=c.shape)
            uh = rotations.horizontal_projection(c, u, closed=closed)

            def sub(x):
                return examples.subdivide(x, 3, closed=closed)

            coarse = shoot(c, uh, t, closed=closed)
            fine = shoot(sub(c), sub(uh), t, closed=closed)
            J = angular_momentum(coarse.c, coarse.u, closed=closed)
            for key, value in (("projection vs dense", _rel(uh, dense_horizontal_projection(c, u, closed))),
                               ("projection and subdivision",
                                _rel(rotations.horizontal_projection(sub(c), sub(u), closed=closed), sub(uh))),
                               ("horizontal geodesic and subdivision", np.abs(fine.c - sub(coarse.c)).max()),
                               ("angular momentum along it", np.abs(J).max() / np.sqrt(coarse.energy[0]))):
                out[key] = max(out[key], float(value))
    return out


def check_rotations():
    """Remark 4.3: polygons are totally geodesic modulo rotations."""
    return _largest_of(rotation_deviations(), "horizontal projection vs dense linear algebra and vs subdivision; "
                       "horizontal geodesic of subdivided data vs the subdivided one; its angular momentum (closed "
                       "and open, d = 2, 3)", 1e-8)


#: The checks by name, as the ledger's data (``book/ledger.yml``) refers to them.
CHECKS = {name[len("check_"):]: fn for name, fn in sorted(globals().items())
          if name.startswith("check_") and callable(fn)}
