"""Invariance of the metric and equivariance of the geodesic equation (Hypothesis properties)."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from scipy.stats import special_ortho_group
from support import polygons, vertex_fields

import curvelib as cl


def rotation(d, seed):
    return special_ortho_group.rvs(d, random_state=seed)


@given(polygons(), st.integers(0, 2**16), st.floats(0.1, 10.0), st.data())
def test_metric_invariances(c, seed, scale, data):
    n, d = c.shape
    h = data.draw(vertex_fields((n, d)))
    k = data.draw(vertex_fields((n, d)))
    g = cl.metric(c, h, k)
    tol = 1e-10 * (1 + abs(g)) + 1e-12 * np.abs(h).sum() * np.abs(k).sum()
    Q = rotation(d, seed)
    assert abs(cl.metric(c @ Q.T, h @ Q.T, k @ Q.T) - g) <= tol            # rotations
    assert abs(cl.metric(scale * c, scale * h, scale * k) - g) <= tol      # scalings
    assert abs(cl.metric(c + 7.0, h, k) - g) <= tol                         # translations
    r = int(seed % n)
    assert abs(cl.metric(np.roll(c, r, 0), np.roll(h, r, 0), np.roll(k, r, 0)) - g) <= tol  # relabelling


@given(polygons(), st.integers(0, 2**16), st.floats(0.1, 10.0), st.data())
def test_acceleration_equivariance(c, seed, scale, data):
    n, d = c.shape
    u = cl.pi_1(data.draw(vertex_fields((n, d))))
    a = cl.geodesic_acceleration(c, u)
    tol = 1e-9 * (1 + np.abs(a).max())
    Q = rotation(d, seed)
    np.testing.assert_allclose(cl.geodesic_acceleration(c @ Q.T, u @ Q.T), a @ Q.T, atol=tol)
    np.testing.assert_allclose(cl.geodesic_acceleration(scale * c, scale * u), scale * a, atol=scale * tol)
    r = int(seed % n)
    np.testing.assert_allclose(cl.geodesic_acceleration(np.roll(c, r, 0), np.roll(u, r, 0)), np.roll(a, r, 0),
                               atol=tol)


@given(polygons(), st.integers(0, 2**16))
def test_extended_cometric_relabelling(c, seed):
    """K(c) transforms as a matrix under cyclic relabelling and depends only on edge lengths."""
    n = len(c)
    r = int(seed % n)
    K = cl.extended_cometric(c)
    K_rolled = cl.extended_cometric(np.roll(c, r, 0))
    P = np.roll(np.eye(n), r, axis=0)
    np.testing.assert_allclose(K_rolled, P @ K @ P.T, atol=1e-10 * np.abs(K).max())
    Q = rotation(c.shape[1], seed)
    np.testing.assert_allclose(cl.extended_cometric(c @ Q.T), K, atol=1e-10 * np.abs(K).max())


def test_shoot_equivariance(rng):
    from support import random_polygon

    c0 = random_polygon(rng, 7, 3)
    u0 = cl.pi_1(rng.normal(size=(7, 3)))
    t = np.linspace(0, 0.6, 4)
    ref = cl.shoot(c0, u0, t)
    Q = rotation(3, 5)
    np.testing.assert_allclose(cl.shoot(c0 @ Q.T, u0 @ Q.T, t).c, ref.c @ Q.T, atol=1e-9)
    np.testing.assert_allclose(cl.shoot(1e3 * c0, 1e3 * u0, t).c, 1e3 * ref.c, rtol=1e-8, atol=1e-6)
    np.testing.assert_allclose(cl.shoot(np.roll(c0, 2, 0), np.roll(u0, 2, 0), t).c, np.roll(ref.c, 2, 1), atol=1e-9)
