"""Sec. h: the Hamiltonian, its exact gradient, and Hamilton's equations on all of P^1."""

import numpy as np
import pytest
from support import random_polygon

import curvelib as cl


@pytest.mark.parametrize("n,d", [(3, 2), (8, 2), (6, 3)])
def test_hamiltonian_matches_dense_extended_cometric(rng, n, d):
    c = random_polygon(rng, n, d, mean_zero=False)
    alpha = rng.normal(size=(n, d))
    K = cl.extended_cometric(c)
    assert cl.hamiltonian(c, alpha) == pytest.approx(0.5 * np.einsum("ij,ik,jk->", K, alpha, alpha), rel=1e-11)


@pytest.mark.parametrize("n,d", [(3, 2), (8, 2), (6, 3)])
def test_gradient_against_finite_differences(rng, n, d):
    c = random_polygon(rng, n, d, mean_zero=False)
    alpha = rng.normal(size=(n, d))
    dc, dalpha = cl.hamiltonian_gradient(c, alpha)
    eps = 1e-6
    fd_c, fd_a = np.zeros_like(c), np.zeros_like(alpha)
    for i in range(n):
        for k in range(d):
            e = np.zeros_like(c)
            e[i, k] = eps
            fd_c[i, k] = (cl.hamiltonian(c + e, alpha) - cl.hamiltonian(c - e, alpha)) / (2 * eps)
            fd_a[i, k] = (cl.hamiltonian(c, alpha + e) - cl.hamiltonian(c, alpha - e)) / (2 * eps)
    np.testing.assert_allclose(dc, fd_c, atol=1e-7 * np.abs(fd_c).max())
    np.testing.assert_allclose(dalpha, fd_a, atol=1e-7 * np.abs(fd_a).max())
    # dH/dalpha = K alpha, with K the closed formula of Lemma 5.4 (dense; not the O(n) kernel of velocity)
    np.testing.assert_allclose(dalpha, cl.extended_cometric(c) @ alpha, atol=1e-12 * np.abs(dalpha).max())


@pytest.mark.parametrize("d", [2, 3])
def test_hamiltonian_flow_is_the_geodesic(rng, d):
    """Any alpha0 (not zero-sum) with mean-zero c0 gives the geodesic with u0 = K alpha0."""
    n = 7
    c0 = random_polygon(rng, n, d)
    alpha0 = rng.normal(size=(n, d)) + 5.0  # far from zero-sum
    t = np.linspace(0, 0.8, 17)
    ham = cl.shoot_hamiltonian(c0, alpha0, t)
    geo = cl.shoot(c0, cl.velocity(c0, alpha0), t)
    assert ham.status == geo.status == "completed"
    np.testing.assert_allclose(ham.c, geo.c, atol=1e-9)
    np.testing.assert_allclose(ham.c.mean(axis=1), 0, atol=1e-12)
    np.testing.assert_allclose(ham.hamiltonian, ham.hamiltonian[0], rtol=1e-9)
    # The momentum is G_c(c_t) up to its (conserved) mean: only the zero-sum part matters.
    for c, a, u in zip(ham.c, ham.alpha, geo.u):
        np.testing.assert_allclose(a - a.mean(axis=0), cl.momentum(c, u), atol=1e-8 * np.abs(a).max())
    np.testing.assert_allclose(ham.alpha.mean(axis=1) - alpha0.mean(axis=0), 0, atol=1e-9)


def test_hamiltonian_flow_keeps_the_centroid(rng):
    c0 = random_polygon(rng, 6, 2, mean_zero=False)
    res = cl.shoot_hamiltonian(c0, rng.normal(size=(6, 2)), np.linspace(0, 0.5, 6))
    np.testing.assert_allclose(res.c.mean(axis=1) - c0.mean(axis=0), 0, atol=1e-10)
