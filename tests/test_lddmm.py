"""Gaussian landmark LDDMM (Lemma 6.3): kernel, exact gradient, conversions, shooting."""

import numpy as np
import pytest
from support import time_derivative

import curvelib as cl


@pytest.fixture
def landmarks(rng):
    q = rng.normal(size=(6, 2))
    p = rng.normal(size=(6, 2))
    return q, p


def test_kernel_definition(rng):
    for d in (1, 2, 3):
        q = rng.normal(size=(5, d))
        K = cl.gaussian_kernel(q, sigma=0.7)
        for i in range(5):
            for j in range(5):
                assert K[i, j] == pytest.approx(np.exp(-np.sum((q[i] - q[j]) ** 2) / (2 * 0.7**2)), rel=1e-14)
        np.testing.assert_allclose(np.diag(K), 1.0)
        assert np.linalg.eigvalsh(K).min() > 0  # positive definite for distinct points


def test_hamiltonian_and_gradient_against_finite_differences(landmarks):
    q, p = landmarks
    sigma = 0.8
    dq, dp = cl.lddmm_gradient(q, p, sigma)
    K = cl.gaussian_kernel(q, sigma)
    assert cl.lddmm_hamiltonian(q, p, sigma) == pytest.approx(0.5 * np.einsum("ij,ik,jk->", K, p, p))
    eps = 1e-6
    fd_q, fd_p = np.zeros_like(q), np.zeros_like(p)
    for i in range(q.shape[0]):
        for k in range(q.shape[1]):
            e = np.zeros_like(q)
            e[i, k] = eps
            fd_q[i, k] = (cl.lddmm_hamiltonian(q + e, p, sigma) - cl.lddmm_hamiltonian(q - e, p, sigma)) / (2 * eps)
            fd_p[i, k] = (cl.lddmm_hamiltonian(q, p + e, sigma) - cl.lddmm_hamiltonian(q, p - e, sigma)) / (2 * eps)
    np.testing.assert_allclose(dq, fd_q, atol=1e-8 * np.abs(fd_q).max())
    np.testing.assert_allclose(dp, fd_p, atol=1e-8 * np.abs(fd_p).max())
    np.testing.assert_allclose(dp, K @ p, rtol=1e-13)


def test_momentum_from_velocity(landmarks):
    q, v = landmarks
    p = cl.momentum_from_velocity(q, v, 1.0)
    np.testing.assert_allclose(cl.gaussian_kernel(q, 1.0) @ p, v, atol=1e-10)
    bad = q.copy()
    bad[4] = bad[1]
    with pytest.raises(ValueError, match="coincident landmarks 1 and 4"):
        cl.momentum_from_velocity(bad, v)
    with pytest.raises(ValueError, match="numerically singular"):
        cl.momentum_from_velocity(1e-6 * q, v, sigma=10.0)


def test_shoot_conserves_hamiltonian_and_solves_the_equations(landmarks):
    q, p = landmarks
    t = np.linspace(0, 1, 201)
    res = cl.lddmm_shoot(q, 0.5 * p, t, sigma=1.0)
    assert res.status == "completed" and res.q.shape == (201, 6, 2)
    np.testing.assert_allclose(res.hamiltonian, res.hamiltonian[0], rtol=1e-9)
    # linear momentum sum p is conserved (translation invariance)
    np.testing.assert_allclose(res.p.sum(axis=1) - res.p[0].sum(axis=0), 0, atol=1e-9)
    dt = t[1] - t[0]
    # q_t = K(q) p and p_t = -dH/dq, by 4th-order differences (truncation ~1e-9 relative)
    vel = np.array([cl.gaussian_kernel(qq) @ pp for qq, pp in zip(res.q[2:-2], res.p[2:-2])])
    np.testing.assert_allclose(time_derivative(res.q, dt), vel, atol=1e-7 * np.abs(vel).max())
    force = np.array([cl.lddmm_gradient(qq, pp)[0] for qq, pp in zip(res.q[2:-2], res.p[2:-2])])
    np.testing.assert_allclose(time_derivative(res.p, dt), -force, atol=1e-7 * np.abs(force).max())
    assert cl.min_pairwise_distance(res.q).shape == (201,)


@pytest.mark.parametrize("sigma, exc", [(0.0, ValueError), (-1.0, ValueError), (np.inf, ValueError),
                                        (np.nan, ValueError), ("1", TypeError), (True, TypeError)])
def test_bad_sigma(landmarks, sigma, exc):
    q, p = landmarks
    with pytest.raises(exc, match="sigma"):
        cl.gaussian_kernel(q, sigma)


def test_bad_landmarks(landmarks):
    q, p = landmarks
    with pytest.raises(ValueError, match="q0 has coincident landmarks"):
        cl.lddmm_shoot(np.vstack([q, q[:1]]), np.vstack([p, p[:1]]), [0, 1])
    with pytest.raises(ValueError, match="p0 must have the shape"):
        cl.lddmm_shoot(q, p[:3], [0, 1])
    with pytest.raises(ValueError, match="q must be finite"):
        cl.gaussian_kernel(np.full((3, 2), np.nan))
    with pytest.raises(ValueError, match=r"q must have shape \(n, d\)"):
        cl.gaussian_kernel(np.zeros(3))


def test_equilateral_polygon_has_equal_edges():
    from curvelib.examples import equilateral_polygon, peanut

    theta = np.linspace(0, 2 * np.pi, 4000, endpoint=False)
    for pinch in (0.0, 0.5, 0.85):
        q = equilateral_polygon(peanut(theta, pinch), 24, edge_length=0.5)
        np.testing.assert_allclose(cl.edge_lengths(q), 0.5, rtol=1e-10)
    # so the H^1 weights agree although the layouts differ (Remark l:interpretation)
    a = equilateral_polygon(peanut(theta, 0.0), 24, edge_length=0.5)
    b = equilateral_polygon(peanut(theta, 0.85), 24, edge_length=0.5)
    np.testing.assert_allclose(cl.extended_cometric(a), cl.extended_cometric(b), rtol=1e-10)
    assert np.abs(cl.gaussian_kernel(a) - cl.gaussian_kernel(b)).max() > 0.5


def test_kernel_and_lddmm_explorers_headless():
    from curvelib.widgets import KernelExplorer, LDDMMExplorer

    ke = KernelExplorer(n=20, edge_length=0.5, samples=3000)
    h1_before = ke.images[0].get_array().copy()
    g_before = ke.images[1].get_array().copy()
    ke.fold.value = 0.3
    np.testing.assert_allclose(ke.images[0].get_array(), h1_before, rtol=1e-9)  # same edge lengths
    assert not np.allclose(ke.images[1].get_array(), g_before)
    ke.sigma.value = 2.0
    assert not np.allclose(ke.images[1].get_array(), cl.gaussian_kernel(ke.q, 1.0))

    le = LDDMMExplorer(*cl.self_intersection_8(), n_times=31)
    line = le.art[0]["line"]
    before = line.get_xydata().copy()
    le.time.value = 1.0
    assert not np.allclose(before, line.get_xydata())
    q_before = le.lddmm.q.copy()
    le.sigma.value = 0.6
    assert not np.allclose(q_before, le.lddmm.q)
    assert "σ = 0.60" in le.status.value
