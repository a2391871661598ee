"""Theorem 3.5, Theorem 3.5, Lemma 5.4 and Lemma 5.2."""

import numpy as np
import pytest
from hypothesis import given
from support import (
    dense_cometric_weights,
    dense_momentum_matrix,
    polygons,
    random_polygon,
)

import curvelib as cl

SHAPES = [(3, 2), (4, 2), (9, 2), (7, 3), (16, 3)]


@pytest.mark.parametrize("n,d", SHAPES)
def test_metric_and_momentum_against_dense(rng, n, d):
    c = random_polygon(rng, n, d)
    h, k = rng.normal(size=(2, n, d))
    M = dense_momentum_matrix(c)
    assert cl.metric(c, h, k) == pytest.approx(np.einsum("ij,ik,jk->", M, h, k), rel=1e-12)
    np.testing.assert_allclose(cl.momentum(c, h), M @ h, atol=1e-12)
    assert (cl.momentum(c, h) * k).sum() == pytest.approx(cl.metric(c, h, k), rel=1e-12)
    # Degenerate along translations, non-degenerate on P^1_0.
    assert cl.metric(c, h + 3.0, k) == pytest.approx(cl.metric(c, h, k), rel=1e-12)
    eig = np.linalg.eigvalsh(M)
    assert abs(eig[0]) < 1e-12 * eig[-1] and eig[1] > 1e-8 * eig[-1]


@pytest.mark.parametrize("closed", [True, False])
def test_the_compiled_planar_metric_matches_the_real_formula(rng, closed):
    """The planar fast path (one compiled pass) against the vertex-major formula on a strided copy."""
    for n in (3, 4, 17, 64):
        c = random_polygon(rng, n, 2)
        h, k = rng.normal(size=(2, n, 2))
        fast = cl.metric(c, h, k, closed=closed)
        strided = [np.asfortranarray(x) for x in (c, h, k)]              # not C-contiguous: the general path
        general = cl.metric(*strided, closed=closed)
        e, eh, ek = (np.diff(x, axis=0, append=x[:1]) if closed else np.diff(x, axis=0) for x in (c, h, k))
        ell = np.linalg.norm(e, axis=1)
        assert fast == pytest.approx(np.sum(np.sum(eh * ek, 1) / ell) / ell.sum(), rel=1e-12)
        assert fast == pytest.approx(general, rel=1e-12)


@pytest.mark.parametrize("closed", [True, False])
def test_planar_metric_reports_bad_input_like_the_full_validation(closed):
    c = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    h = np.ones_like(c)
    for bad, name in [(np.where(np.eye(4, 2, dtype=bool), np.inf, c), "c"), (np.vstack([c[:3], c[2:3]]), "zero-length"),
                      (np.vstack([c[:3], c[2:3] + 1e-16]), "zero-length")]:
        with pytest.raises(ValueError, match=name):
            cl.metric(bad, h, h, closed=closed)
    for field in (np.inf, np.nan):
        k = h.copy()
        k[1, 0] = field
        with pytest.raises(ValueError, match="k must be finite"):
            cl.metric(c, h, k, closed=closed)


@pytest.mark.parametrize("n,d", SHAPES)
def test_cometric_against_double_sum_and_pinv(rng, n, d):
    c = random_polygon(rng, n, d)
    alpha, beta = (cl.pi_1(a) for a in rng.normal(size=(2, n, d)))
    W = dense_cometric_weights(c)
    value = cl.cometric(c, alpha, beta)
    assert value == pytest.approx(np.einsum("ij,ik,jk->", W, alpha, beta), rel=1e-11)
    P = np.linalg.pinv(dense_momentum_matrix(c))
    assert value == pytest.approx(np.einsum("ij,ik,jk->", P, alpha, beta), rel=1e-9)
    # G^{-1}(G h, G k) = G(h, k)
    h, k = rng.normal(size=(2, n, d))
    assert cl.cometric(c, cl.momentum(c, h), cl.momentum(c, k)) == pytest.approx(cl.metric(c, h, k), rel=1e-10)


def test_cometric_checks_its_domain(rng):
    c = random_polygon(rng, 5, 2)
    with pytest.raises(ValueError, match="alpha must lie in T\\*PI\\^1_0"):
        cl.cometric(c, np.ones((5, 2)), np.zeros((5, 2)))


@pytest.mark.parametrize("n,d", SHAPES)
def test_extended_cometric_is_pseudo_inverse(rng, n, d):
    """Lemma 5.2 and Lemma 5.4 against numpy.linalg.pinv."""
    c = random_polygon(rng, n, d)
    K = cl.extended_cometric(c)
    G = dense_momentum_matrix(c)
    scale = np.abs(K).max()
    np.testing.assert_allclose(K, np.linalg.pinv(G), atol=1e-10 * scale)
    np.testing.assert_allclose(K, K.T, atol=1e-13 * scale)
    np.testing.assert_allclose(G @ K @ G, G, atol=1e-10 * np.abs(G).max())
    np.testing.assert_allclose(K @ G @ K, K, atol=1e-10 * scale)
    np.testing.assert_allclose((K @ G).T, K @ G, atol=1e-10)
    np.testing.assert_allclose((G @ K).T, G @ K, atol=1e-10)
    # K G = iota_1 pi_1 (equ:h:pseudo)
    np.testing.assert_allclose(K @ G, np.eye(n) - 1 / n, atol=1e-10)


@pytest.mark.parametrize("n,d", SHAPES)
def test_velocity_inverts_momentum(rng, n, d):
    c = random_polygon(rng, n, d)
    alpha = rng.normal(size=(n, d))  # not zero-sum: the extended cometric accepts it
    h = cl.velocity(c, alpha)
    K = cl.extended_cometric(c)
    np.testing.assert_allclose(h, K @ alpha, rtol=1e-12, atol=1e-12 * np.abs(K @ alpha).max())
    np.testing.assert_allclose(h.mean(axis=0), 0, atol=1e-12)
    np.testing.assert_allclose(cl.momentum(c, h), alpha - alpha.mean(axis=0), atol=1e-10)
    u = cl.pi_1(rng.normal(size=(n, d)))
    np.testing.assert_allclose(cl.velocity(c, cl.momentum(c, u)), u, atol=1e-10)


def test_velocity_matches_dense_for_large_n(rng):
    """The O(n) path agrees with the dense formula to 1e-12 relative also for larger n."""
    c = random_polygon(rng, 512, 2)
    alpha = rng.normal(size=c.shape)
    dense = cl.extended_cometric(c) @ alpha
    np.testing.assert_allclose(cl.velocity(c, alpha), dense, atol=1e-12 * np.abs(dense).max())


@given(polygons())
def test_penrose_conditions_property(c):
    K = cl.extended_cometric(c)
    G = dense_momentum_matrix(c)
    s = np.abs(K).max() * np.abs(G).max()
    np.testing.assert_allclose(G @ K @ G, G, atol=1e-9 * s * np.abs(G).max())
    np.testing.assert_allclose(K @ G @ K, K, atol=1e-9 * s * np.abs(K).max())
    np.testing.assert_allclose(K @ G, (K @ G).T, atol=1e-9 * s)
    np.testing.assert_allclose(G @ K, (G @ K).T, atol=1e-9 * s)
