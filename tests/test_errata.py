"""Statements of the paper that do not hold as printed (../shared/notes/math.md), shown numerically.

Each test reproduces the failure of the printed statement and checks the corrected one.
"""

import numpy as np
import pytest
from support import dense_cometric_weights, dense_momentum_matrix, random_polygon

import curvelib as cl


def test_extended_cometric_pairs_alpha_with_beta(rng):
    """Lemma 5.4 prints <alpha^i, alpha^j>; the bilinear form needs <alpha^i, beta^j>."""
    c = random_polygon(rng, 7, 2)
    alpha, beta = rng.normal(size=(2, 7, 2))
    K = cl.extended_cometric(c)
    pinv = np.linalg.pinv(dense_momentum_matrix(c))
    truth = np.einsum("ij,ik,jk->", pinv, alpha, beta)            # K_c(alpha, beta) by the pseudo-inverse
    as_printed = np.einsum("ij,ik,jk->", K, alpha, alpha)          # the printed formula ignores beta
    corrected = np.einsum("ij,ik,jk->", K, alpha, beta)
    assert abs(as_printed - truth) > 1e-3 * abs(truth)
    assert corrected == pytest.approx(truth, rel=1e-10)


def test_step_3_of_the_proof_needs_ell_not_lambda(rng):
    """Step 3 ends with lambda^1 sum_k k^2 lambda^k - (kappa^1)^2; the identity holds with ell^k."""
    c = random_polygon(rng, 9, 2)
    ell = cl.edge_lengths(c)
    lam = cl.tail_sums(c)
    k = np.arange(1, 10)
    kappa1 = np.sum(k * ell)
    lhs = dense_cometric_weights(c).sum()
    as_printed = lam[0] * np.sum(k**2 * lam) - kappa1**2
    corrected = lam[0] * np.sum(k**2 * ell) - kappa1**2
    assert abs(as_printed - lhs) > 1e-3 * abs(lhs)
    assert corrected == pytest.approx(lhs, rel=1e-12)


def test_basic_mapping_is_not_an_isometry_for_G(rng):
    """Lemma basic: Phi(e, f) = 1/2 int (e + i f)^2 is claimed to be a local isometry onto I_1 with G.

    For a polygon, w = e + i f = sqrt(2 c_theta) is constant on each edge and a tangent vector
    h lifts to dw = h_theta / w.  What holds is G_c(h, h) = 4 |dx|^2 / |x|^2 with |x|^2 = 2 length,
    and without the 1/length factor int <D_s h, D_s h> ds = 2 |dx|^2: off by 2 even at length 1.
    """
    n = 11
    c = random_polygon(rng, n, 2)
    c = c / cl.curve_length(c)  # unit length, where the lemma claims G = G^S
    h = cl.pi_1(rng.normal(size=(n, 2)))
    dtheta = 2 * np.pi / n
    z = (np.roll(c, -1, 0) - c) @ [1, 1j] / dtheta          # c_theta on each edge
    w = np.sqrt(2 * z)
    dw = ((np.roll(h, -1, 0) - h) @ [1, 1j] / dtheta) / w   # lifted velocity
    x2 = dtheta * np.sum(np.abs(w) ** 2)
    dx2 = dtheta * np.sum(np.abs(dw) ** 2)                  # G^S((de, df), (de, df))
    G = cl.metric(c, h, h)
    assert x2 == pytest.approx(2 * cl.curve_length(c), rel=1e-12)
    assert abs(G - dx2) > 0.4 * G                           # the printed isometry fails
    assert G == pytest.approx(4 * dx2 / x2, rel=1e-12)     # the corrected statement
    assert cl.curve_length(c) * G == pytest.approx(2 * dx2, rel=1e-12)


def test_unit_length_curves_are_totally_geodesic_for_G(rng):
    """Last remark of Sec. basic: for G, a geodesic tangent to the unit-length curves keeps length 1.

    d/dt log length = G_c(c, c_t) is conserved, so G_c(c0, u0) = 0 keeps the length constant.
    (The opposite claim holds for the metric without the 1/length factor; not shown here.)
    """
    c0 = random_polygon(rng, 8, 2)
    c0 = c0 / cl.curve_length(c0)
    u0 = cl.pi_1(rng.normal(size=(8, 2)))
    u0 = u0 - cl.metric(c0, c0, u0) / cl.metric(c0, c0, c0) * c0   # G-orthogonal to the scaling direction
    assert abs(cl.scaling_momentum(c0, u0)) < 1e-14
    res = cl.shoot(c0, u0, np.linspace(0, 2, 21))
    lengths = np.array([cl.curve_length(c) for c in res.c])
    np.testing.assert_allclose(lengths, 1.0, atol=1e-9)
    assert np.abs(res.c - res.c[0]).max() > 0.1  # the curve does move


def test_corollary_7_2_holds_for_the_metric_without_1_over_length(rng):
    """Corollary 7.2 (i): the projection of the flat S-geodesic is the geodesic without 1/length, not
    the G-geodesic; (ii) on the Stiefel manifold (unit length) G = 2 G^S, a homothety."""
    c0 = random_polygon(rng, 8, 2)
    c0 = c0 / cl.curve_length(c0)
    u0 = 0.2 * cl.pi_1(rng.normal(size=c0.shape))
    t = np.linspace(0, 1.5, 7)
    flat = cl.exact_planar_geodesic(c0, u0, t, scale_invariant=False).c
    _, unscaled_path = cl.unscaled.unscaled_shoot(c0, u0, t)
    np.testing.assert_allclose(flat, unscaled_path, atol=1e-8)
    assert np.abs(flat - cl.shoot(c0, u0, t).c).max() > 1e-2
    h = u0 - cl.metric(c0, c0, u0) / cl.metric(c0, c0, c0) * c0      # tangent to unit length
    G_S = 2 * np.pi / len(c0) * np.sum(np.abs(cl.planar.lift_velocity(c0, h)) ** 2)
    np.testing.assert_allclose(cl.metric(c0, h, h) / G_S, 2.0, rtol=1e-12)
