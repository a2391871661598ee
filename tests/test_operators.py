"""Lemma 3.4: each O(n) operator against a dense matrix built from its definition."""

import numpy as np
import pytest
from support import dense_d_s, difference_matrix, lengths, lstsq_inverse, random_polygon

import curvelib as cl


@pytest.fixture(params=[(3, 2), (8, 2), (11, 3)])
def setup(request, rng):
    n, d = request.param
    return random_polygon(rng, n, d), rng


def test_edges_and_lengths(setup):
    c, _ = setup
    np.testing.assert_allclose(cl.edge_vectors(c), difference_matrix(len(c)) @ c, atol=1e-14)
    np.testing.assert_allclose(cl.edge_lengths(c), lengths(c), rtol=1e-14)
    lam = cl.tail_sums(c)
    np.testing.assert_allclose(lam, [lengths(c)[i:].sum() for i in range(len(c))], rtol=1e-13)
    assert cl.curve_length(c) == pytest.approx(lam[0], rel=1e-14)


def test_pi_1_is_orthogonal_projection(setup):
    c, rng = setup
    n, d = c.shape
    P = np.eye(n) - np.ones((n, n)) / n
    h = rng.normal(size=(n, d))
    np.testing.assert_allclose(cl.pi_1(h), P @ h, atol=1e-13)
    np.testing.assert_allclose(cl.pi_1(cl.pi_1(h)), cl.pi_1(h), atol=1e-13)


def test_pi_0_is_ds_orthogonal_projection(setup):
    c, rng = setup
    n, d = c.shape
    ell = lengths(c)
    k = rng.normal(size=(n, d))
    pk = cl.pi_0(c, k)
    # L^2(ds)-orthogonal projection onto {sum k ell = 0}: residual is constant, result in the space.
    np.testing.assert_allclose(ell @ pk, 0, atol=1e-12)
    np.testing.assert_allclose(np.ptp(k - pk, axis=0), 0, atol=1e-12)


def test_d_s_against_difference_quotient(setup):
    c, rng = setup
    h = rng.normal(size=c.shape)
    np.testing.assert_allclose(cl.d_s(c, h), dense_d_s(c) @ h, rtol=1e-12, atol=1e-12)


def test_d_s_inverse_is_inverse_on_its_domain(setup):
    c, rng = setup
    n, d = c.shape
    ell = lengths(c)
    k = cl.pi_0(c, rng.normal(size=(n, d)))
    h = cl.d_s_inverse(c, k)
    reference = lstsq_inverse(dense_d_s(c), k, np.ones(n) / n)
    np.testing.assert_allclose(h, reference, atol=1e-11)
    np.testing.assert_allclose(cl.d_s(c, h), k, atol=1e-11)  # D_s D_s^{-1} = id on P^0_0
    h0 = cl.pi_1(rng.normal(size=(n, d)))
    np.testing.assert_allclose(cl.d_s_inverse(c, cl.d_s(c, h0)), h0, atol=1e-11)  # and on P^1_0
    assert np.allclose(ell @ k, 0)


def test_d_s_inverse_rejects_k_outside_domain(setup):
    c, _ = setup
    with pytest.raises(ValueError, match="k must lie in P\\^0_0"):
        cl.d_s_inverse(c, np.ones(c.shape))


def test_times_and_divide_ds(setup):
    c, rng = setup
    k = rng.normal(size=c.shape)
    ell = lengths(c)
    np.testing.assert_allclose(cl.times_ds(c, k), np.diag(ell) @ k, rtol=1e-14)
    np.testing.assert_allclose(cl.divide_ds(c, cl.times_ds(c, k)), k, rtol=1e-14)


def test_d_s_adjoint_is_euclidean_adjoint(setup):
    c, rng = setup
    beta = rng.normal(size=c.shape)
    np.testing.assert_allclose(cl.d_s_adjoint(c, beta), dense_d_s(c).T @ beta, rtol=1e-12, atol=1e-12)


def test_d_s_adjoint_inverse(setup):
    c, rng = setup
    n, d = c.shape
    alpha = cl.pi_1(rng.normal(size=(n, d)))
    beta = cl.d_s_adjoint_inverse(c, alpha)
    reference = lstsq_inverse(dense_d_s(c).T, alpha, np.ones(n))
    np.testing.assert_allclose(beta, reference, atol=1e-11)
    np.testing.assert_allclose(beta.sum(axis=0), 0, atol=1e-12)
    np.testing.assert_allclose(cl.d_s_adjoint(c, beta), alpha, atol=1e-11)
    with pytest.raises(ValueError, match="alpha must lie in"):
        cl.d_s_adjoint_inverse(c, np.ones((n, d)))
