"""The metric without 1/length (Remark 7.3, Corollary 7.2): its geodesic equation and closed form.

The acceleration of curvelib.unscaled is checked against the Euler-Lagrange equation of the
energy sum_i |du^i|^2 / ell^i built from a dense matrix (no curvelib code), and the shot
geodesics against the closed form exact_planar_geodesic(scale_invariant=False).
"""

import numpy as np
import pytest
from support import difference_matrix, random_polygon

import curvelib as cl
from curvelib import unscaled


def dense_unscaled_matrix(c):
    """M with G~_c(h, k) = sum over coordinates of h^T M k: D^T diag(1/ell) D (no 1/length)."""
    D = difference_matrix(len(c))
    ell = np.linalg.norm(D @ c, axis=1)
    return D.T @ np.diag(1 / ell) @ D


def euler_lagrange(c, u, eps=1e-6):
    """M c_tt = dE/dc - (D_c M [u]) u with E = u^T M(c) u / 2, by central differences; solved by pinv."""
    grad = np.zeros_like(c)
    for idx in np.ndindex(*c.shape):
        step = np.zeros_like(c)
        step[idx] = eps
        grad[idx] = (np.sum(u * (dense_unscaled_matrix(c + step) @ u))
                     - np.sum(u * (dense_unscaled_matrix(c - step) @ u))) / (4 * eps)
    dM_u = (dense_unscaled_matrix(c + eps * u) - dense_unscaled_matrix(c - eps * u)) @ u / (2 * eps)
    return np.linalg.pinv(dense_unscaled_matrix(c)) @ (grad - dM_u)


@pytest.mark.parametrize("n,d", [(4, 2), (7, 2), (6, 3)])
def test_unscaled_acceleration_is_euler_lagrange(rng, n, d):
    c = random_polygon(rng, n, d)
    u = cl.pi_1(rng.normal(size=(n, d)))
    expected = euler_lagrange(c, u)
    np.testing.assert_allclose(unscaled.unscaled_geodesic_acceleration(c, u), expected,
                               atol=1e-6 * np.abs(expected).max())


def test_unscaled_metric_is_length_times_G(rng):
    c = random_polygon(rng, 6, 2)
    h, k = rng.normal(size=(2, 6, 2))
    np.testing.assert_allclose(unscaled.unscaled_metric(c, h, k), np.sum(h * (dense_unscaled_matrix(c) @ k)),
                               rtol=1e-12)


def test_closed_form_without_one_over_length_matches_the_ode(rng):
    c0 = random_polygon(rng, 9, 2)
    u0 = 0.3 * cl.pi_1(rng.normal(size=(9, 2)))
    t = np.linspace(0, 1.0, 11)
    exact = cl.exact_planar_geodesic(c0, u0, t, scale_invariant=False)
    _, shot = unscaled.unscaled_shoot(c0, u0, t)
    assert exact.status == "completed"
    np.testing.assert_allclose(exact.c, shot, atol=1e-8 * np.abs(c0).max())
    # ... and it is not the geodesic of G (Corollary 7.2 (i)): they separate.
    assert np.abs(exact.c[-1] - cl.shoot(c0, u0, t).c[-1]).max() > 1e-2 * np.abs(c0).max()


def test_length_grows_quadratically_without_one_over_length(rng):
    """From unit length, tangent to the unit-length curves: length = 1 + G(u0, u0) t^2 / 4."""
    c0 = random_polygon(rng, 8, 2)
    c0 = c0 / cl.curve_length(c0)
    u0 = cl.pi_1(rng.normal(size=(8, 2)))
    u0 -= cl.metric(c0, c0, u0) / cl.metric(c0, c0, c0) * c0
    t = np.linspace(0, 1.5, 7)
    _, c = unscaled.unscaled_shoot(c0, u0, t)
    np.testing.assert_allclose([cl.curve_length(x) for x in c], 1 + cl.metric(c0, u0, u0) * t**2 / 4, rtol=1e-8)
