"""Remark 4.4: open polygons. Their coordinate expressions against dense references, Theorem 4.8 against the
Euler-Lagrange equation, the closed form over a sphere against shoot, total geodesy, solitons, convergence."""

import numpy as np
import pytest

import curvelib as cl
from curvelib.verification.dense import (
    bordered_extended_cometric,
    dense_momentum_matrix,
    euler_lagrange_acceleration,
    position_gradient,
    random_open_polygon,
    trapezoid_weights,
)

SHAPES = [(2, 2), (3, 2), (7, 2), (5, 3), (9, 3)]


def centred(x):
    return x - trapezoid_weights(len(x)) @ x


@pytest.mark.parametrize("n,d", SHAPES)
def test_open_metric_against_dense(rng, n, d):
    c = random_open_polygon(rng, n, d)
    h, k = rng.normal(size=(2, n, d))
    M = dense_momentum_matrix(c, closed=False)
    assert cl.metric(c, h, k, closed=False) == pytest.approx(np.einsum("ij,ik,jk->", M, h, k), rel=1e-12)
    np.testing.assert_allclose(cl.momentum(c, h, closed=False), M @ h, atol=1e-12 * np.abs(M @ h).max())
    a, b = h - h.mean(axis=0), k - k.mean(axis=0)
    # the open cometric: weights lambda^1 lambda^max(i,j), no -lambda^i lambda^j (no closing condition)
    ref = np.einsum("ij,ik,jk->", np.linalg.pinv(M), a, b)
    assert cl.cometric(c, a, b, closed=False) == pytest.approx(ref, rel=1e-9)
    lam = np.append(np.cumsum(cl.edge_lengths(c, closed=False)[::-1])[::-1], 0.0)
    weights = lam[0] * lam[np.maximum.outer(np.arange(n), np.arange(n))]
    assert cl.cometric(c, a, b, closed=False) == pytest.approx(np.einsum("ij,ik,jk->", weights, a, b), rel=1e-12)


def test_open_metric_differs_from_closed(rng):
    """The closing edge matters: a closed and an open polygon with the same vertices have different metrics."""
    c = random_open_polygon(rng, 6, 2)
    h = rng.normal(size=c.shape)
    assert abs(cl.metric(c, h, h, closed=False) - cl.metric(c, h, h)) > 1e-3


@pytest.mark.parametrize("n,d", SHAPES)
def test_open_extended_cometric_against_definition(rng, n, d):
    """K of the open section against the bordered system of Definition 5.1; velocity = K alpha in O(n)."""
    c = random_open_polygon(rng, n, d)
    K = cl.extended_cometric(c, closed=False)
    np.testing.assert_allclose(K, bordered_extended_cometric(c, closed=False), atol=1e-12 * np.abs(K).max())
    w = trapezoid_weights(n)
    M = dense_momentum_matrix(c, closed=False)
    np.testing.assert_allclose(K, K.T, atol=1e-14 * np.abs(K).max())
    np.testing.assert_allclose(K @ w, 0, atol=1e-12 * np.abs(K).max())            # kernel: the section weights
    np.testing.assert_allclose(K @ M, np.eye(n) - np.outer(np.ones(n), w), atol=1e-10)
    np.testing.assert_allclose(M @ K, np.eye(n) - np.outer(w, np.ones(n)), atol=1e-10)
    alpha = rng.normal(size=(n, d))
    np.testing.assert_allclose(cl.velocity(c, alpha, closed=False), K @ alpha, atol=1e-11 * np.abs(K @ alpha).max())
    assert cl.hamiltonian(c, alpha, closed=False) == pytest.approx(0.5 * np.einsum("ij,ik,jk->", K, alpha, alpha))


def test_open_velocity_inverts_momentum(rng):
    c = random_open_polygon(rng, 8, 3)
    h = centred(rng.normal(size=c.shape))
    np.testing.assert_allclose(cl.velocity(c, cl.momentum(c, h, closed=False), closed=False), h, atol=1e-11)
    # only the class modulo the section weights matters: alpha + w x has the same velocity, alpha + x does not
    alpha = rng.normal(size=c.shape)
    w = trapezoid_weights(len(c))
    v = cl.velocity(c, alpha, closed=False)
    np.testing.assert_allclose(cl.velocity(c, alpha + np.outer(w, [2.0, -1.0, 0.5]), closed=False), v, atol=1e-11)
    assert np.abs(cl.velocity(c, alpha + [2.0, -1.0, 0.5], closed=False) - v).max() > 1e-3


@pytest.mark.parametrize("n,d", [(2, 2), (4, 2), (7, 2), (5, 3)])
def test_open_acceleration_is_euler_lagrange(rng, n, d):
    c = random_open_polygon(rng, n, d)
    u = centred(rng.normal(size=(n, d)))
    a = cl.geodesic_acceleration(c, u, closed=False)
    ref = euler_lagrange_acceleration(c, u, closed=False)
    np.testing.assert_allclose(a, ref, atol=1e-7 * np.abs(ref).max())
    np.testing.assert_allclose(trapezoid_weights(n) @ a, 0, atol=1e-12 * np.abs(a).max())


def test_open_unscaled_acceleration_is_euler_lagrange(rng):
    """The metric without 1/length: l_c G, open; its acceleration from the energy l_c G(u, u) / 2."""
    c = random_open_polygon(rng, 6, 2)
    u = centred(rng.normal(size=c.shape))
    eps = 1e-6
    grad = position_gradient(lambda x: 0.5 * cl.unscaled.unscaled_metric(x, u, u, closed=False), c, eps)

    def M(x):
        return cl.curve_length(x, closed=False) * dense_momentum_matrix(x, closed=False)

    dM_u = (M(c + eps * u) - M(c - eps * u)) @ u / (2 * eps)
    ref = centred(np.linalg.pinv(M(c)) @ (grad - dM_u))
    np.testing.assert_allclose(cl.unscaled.unscaled_geodesic_acceleration(c, u, closed=False), ref,
                               atol=1e-7 * np.abs(ref).max())


def test_open_acceleration_requires_the_trapezoid_centroid(rng):
    c = random_open_polygon(rng, 5, 2)
    u = centred(rng.normal(size=c.shape))
    with pytest.raises(ValueError, match="trapezoid-weighted mean"):
        cl.geodesic_acceleration(c - c.mean(axis=0), u, closed=False)     # vertex mean zero is not enough
    cl.geodesic_acceleration(c, u, closed=False)


@pytest.mark.parametrize("scale_invariant", [True, False])
def test_open_closed_form_matches_shoot(rng, scale_invariant):
    """The lift of an open curve is unconstrained: a great circle on a cone (G), a straight line (no 1/length)."""
    c = random_open_polygon(rng, 9, 2)
    u = 0.6 * rng.normal(size=c.shape)
    t = np.linspace(0, 1.0, 6)
    exact = cl.exact_planar_geodesic(c, u, t, closed=False, scale_invariant=scale_invariant)
    shot = cl.shoot(c, u, t, closed=False, scale_invariant=scale_invariant)
    assert exact.success and shot.success
    np.testing.assert_allclose(exact.c, shot.c, atol=1e-8)
    np.testing.assert_allclose(shot.energy, shot.energy[0], rtol=1e-8)
    # the closed curve through the same vertices follows a different geodesic
    closed = cl.exact_planar_geodesic(c, u, t, scale_invariant=scale_invariant).c[-1]
    assert np.abs(closed - closed.mean(axis=0) - (shot.c[-1] - shot.c[-1].mean(axis=0))).max() > 1e-2


def test_open_closed_form_is_straight_in_the_lift_without_length(rng):
    """Without 1/length the lift moves on a straight line: w(t) = w0 + t dw0 exactly."""
    c = random_open_polygon(rng, 6, 2)
    u = 0.3 * rng.normal(size=c.shape)
    t = np.linspace(0, 0.5, 4)
    exact = cl.exact_planar_geodesic(c, u, t, closed=False, scale_invariant=False)
    w0, dw0 = cl.planar.lift(centred(c), closed=False), cl.planar.lift_velocity(centred(c), centred(u), closed=False)
    np.testing.assert_allclose(exact.w, w0 + t[:, None] * dw0, atol=1e-14)


@pytest.mark.parametrize("d", [2, 3])
def test_open_total_geodesy_under_subdivision(rng, d):
    c = random_open_polygon(rng, 6, d)
    u = 0.5 * rng.normal(size=c.shape)
    t = np.linspace(0, 0.8, 5)
    coarse = cl.shoot(c, u, t, closed=False)
    fine = cl.shoot(cl.subdivide(c, 4, closed=False), cl.subdivide(u, 4, closed=False), t, closed=False)
    np.testing.assert_allclose(fine.c, cl.subdivide(coarse.c, 4, closed=False), atol=1e-9)


def test_open_subdivision_keeps_the_integral_not_the_vertex_mean(rng):
    c = rng.normal(size=(5, 2))
    s = cl.subdivide(c, 3, closed=False)
    assert s.shape == (13, 2)
    np.testing.assert_allclose(s[::3], c, atol=0)
    np.testing.assert_allclose(cl.centroid(s, closed=False), cl.centroid(c, closed=False), atol=1e-14)
    assert np.abs(s.mean(axis=0) - c.mean(axis=0)).max() > 1e-3


def test_open_hamiltonian_flow_is_the_geodesic(rng):
    c = random_open_polygon(rng, 7, 2) + [3.0, -1.0]
    u = 0.5 * rng.normal(size=c.shape)
    t = np.linspace(0, 0.8, 5)
    alpha = cl.momentum(c, u, closed=False) + np.outer(trapezoid_weights(len(c)), [5.0, 1.0])
    ham = cl.shoot_hamiltonian(c, alpha, t, closed=False)
    geo = cl.shoot(c, u, t, closed=False)
    np.testing.assert_allclose(ham.c, geo.c + geo.centroid, atol=1e-8)
    np.testing.assert_allclose(cl.centroid(ham.c[-1], closed=False), [3.0, -1.0], atol=1e-9)
    np.testing.assert_allclose(ham.hamiltonian, ham.hamiltonian[0], rtol=1e-9)
    np.testing.assert_allclose(2 * ham.hamiltonian[0], geo.energy[0], rtol=1e-9)


def test_open_conservation_laws(rng):
    c = random_open_polygon(rng, 8, 2)
    u = 0.5 * rng.normal(size=c.shape)
    g = cl.shoot(c, u, np.linspace(0, 1.2, 13), closed=False)
    J = cl.angular_momentum(g.c, g.u, closed=False)[:, 0, 1]
    S = cl.scaling_momentum(g.c, g.u, closed=False)
    np.testing.assert_allclose(J, J[0], atol=1e-9)
    np.testing.assert_allclose(S, S[0], atol=1e-9)
    # d/dt log length = G(c, c_t) is conserved: the log length is affine in t
    log_length = np.log([cl.curve_length(ci, closed=False) for ci in g.c])
    np.testing.assert_allclose(log_length, log_length[0] + S[0] * g.t, atol=1e-8)


def test_open_momentum_is_point_masses_with_the_endpoints(rng):
    """Lemma 4.6 for open polygons: the momentum pairs with a smooth test field as point masses at all vertices."""
    c = random_open_polygon(rng, 6, 2)
    h = rng.normal(size=c.shape)
    k = lambda th: np.stack([np.exp(0.3 * th), np.cos(th) + th**2 / 7], 1)  # noqa: E731  (not periodic)
    k_theta = lambda th: np.stack([0.3 * np.exp(0.3 * th), -np.sin(th) + 2 * th / 7], 1)  # noqa: E731
    theta, alpha = cl.point_masses(c, h, closed=False)
    np.testing.assert_allclose(theta, np.linspace(0, 2 * np.pi, 6))
    pairing = cl.pair_momentum(c, h, k_theta, closed=False)
    assert pairing == pytest.approx(np.sum(alpha * k(theta)), rel=1e-12)
    assert abs(alpha[0]).max() > 1e-3 and abs(alpha[-1]).max() > 1e-3       # the endpoints carry mass


def test_open_edge_collapse_is_reported_by_both_solvers():
    """An edge pushed along itself shrinks to zero in finite time: both solvers stop there, without NaNs."""
    c = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.5]])
    u = np.array([[0.0, 0.0], [-3.0, 0.0], [0.0, 0.0]])
    t = np.linspace(0, 2.0, 41)
    exact = cl.exact_planar_geodesic(c, u, t, closed=False)
    shot = cl.shoot(c, u, t, closed=False)
    assert exact.status == shot.status == "edge_collapse"
    assert exact.t_stop == pytest.approx(shot.t_stop, rel=1e-4)
    assert np.all(np.isfinite(shot.c))


def test_open_w1inf_convergence_rates():
    """Remark 4.10 for open curves: W^{1,inf} error O(1/n), vertices O(1/n^2), against the exact smooth geodesic."""
    def curve(th):
        return np.stack([np.cos(0.9 * th) + 0.1 * th, 0.8 * np.sin(0.9 * th)], 1)

    def velocity(th):
        return np.stack([0.3 * np.sin(2 * th), 0.2 * np.cos(th) + 0.1 * th], 1)

    study = cl.convergence.convergence_study(curve, velocity, [17, 33, 65, 129], 0.6, closed=False, m=2048, n_times=3)
    assert 0.9 < study.rates["error_T"] < 1.15
    assert 1.85 < study.rates["vertex_error"] < 2.15


@pytest.mark.parametrize("fn", [cl.metric, cl.momentum, cl.velocity, cl.shoot, cl.exact_planar_geodesic,
                                cl.subdivide, cl.extended_cometric, cl.shoot_hamiltonian, cl.horizontal_projection])
def test_closed_must_be_a_bool(fn):
    c = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    args = {cl.metric: (c, c, c), cl.momentum: (c, c), cl.velocity: (c, c), cl.shoot: (c, c, [0, 1]),
            cl.exact_planar_geodesic: (c, c, [0, 1]), cl.subdivide: (c, 2), cl.extended_cometric: (c,),
            cl.shoot_hamiltonian: (c, c, [0, 1]), cl.horizontal_projection: (c, c)}[fn]
    with pytest.raises(TypeError, match="closed must be True .* or False"):
        fn(*args, closed="no")
    with pytest.raises(TypeError, match="closed must be True"):
        fn(*args, closed=0)


@pytest.mark.parametrize("c, pattern", [
    (np.zeros((1, 2)), "an open polygon needs at least 2, got n = 1"),
    (np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0]]), "zero-length edge 1 .vertex 1 coincides with vertex 2"),
])
def test_bad_open_polygons(c, pattern):
    with pytest.raises(ValueError, match=pattern):
        cl.metric(c, np.ones_like(c), np.ones_like(c), closed=False)


def test_an_open_polygon_may_return_to_its_start():
    """First and last vertex may coincide (no closing edge joins them); the closed reading of it cannot."""
    c = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 0.0]])
    assert cl.curve_length(c, closed=False) == pytest.approx(2 + np.sqrt(2))
    with pytest.raises(ValueError, match="zero-length edge 3"):
        cl.metric(c, c, c)
