"""curvelib.examples: the paper's initial conditions and subdivision (Theorem 4.1)."""

import numpy as np
import pytest
from support import random_polygon

import curvelib as cl


def test_self_intersection_closed_form():
    t = np.linspace(0, 2 * np.pi, 9)
    c, ct = cl.self_intersection(t)
    assert c.shape == ct.shape == (9, 4, 2)
    np.testing.assert_allclose(c[:, 0], np.stack([np.sin(t), 0 * t], -1), atol=1e-15)
    np.testing.assert_allclose(c[:, 2], -c[:, 0], atol=1e-15)
    np.testing.assert_allclose(c[:, 3], -c[:, 1], atol=1e-15)
    # c_t is the time derivative (central differences)
    h = 1e-6
    fd = (cl.self_intersection(t + h)[0] - cl.self_intersection(t - h)[0]) / (2 * h)
    np.testing.assert_allclose(ct, fd, atol=1e-9)
    single, _ = cl.self_intersection(0.3)
    assert single.shape == (4, 2)


def test_self_intersection_8_is_subdivided_square():
    c8, u8 = cl.self_intersection_8()
    c4, u4 = cl.self_intersection(np.pi / 4)
    np.testing.assert_allclose(c8[::2], c4)
    np.testing.assert_allclose(c8[1::2], 0.5 * (c4 + np.roll(c4, -1, 0)))
    np.testing.assert_allclose(u8[1::2], 0.5 * (u4 + np.roll(u4, -1, 0)))
    # landmarks are pairwise distinct (needed for LDDMM)
    dist = np.linalg.norm(c8[:, None] - c8[None], axis=-1) + np.eye(8)
    assert dist.min() > 0.1


def test_subdivide_basic():
    c = np.array([[0.0, 0], [2, 0], [2, 2], [0, 2]])
    np.testing.assert_array_equal(cl.subdivide(c, 1), c)
    s = cl.subdivide(c, 2)
    np.testing.assert_allclose(s, [[0, 0], [1, 0], [2, 0], [2, 1], [2, 2], [1, 2], [0, 2], [0, 1]])
    s3 = cl.subdivide(c, 3)
    assert s3.shape == (12, 2)
    np.testing.assert_allclose(cl.edge_lengths(s3), 2 / 3)
    np.testing.assert_allclose(s3.mean(0), c.mean(0))
    stacked = cl.subdivide(np.stack([c, 2 * c]), 2)
    np.testing.assert_allclose(stacked[1], 2 * s)


@pytest.mark.parametrize("k, exc", [(0, ValueError), (-1, ValueError), (2.0, TypeError), (True, TypeError)])
def test_subdivide_bad_k(k, exc):
    with pytest.raises(exc, match="k must be"):
        cl.subdivide(np.eye(3, 2), k)


@pytest.mark.parametrize("d,k", [(2, 2), (3, 3)])
def test_total_geodesy_random_polygon(rng, d, k):
    """Theorem 4.1: the geodesic of the subdivided initial condition is the subdivided geodesic."""
    c0 = random_polygon(rng, 5, d)
    u0 = 0.6 * cl.pi_1(rng.normal(size=(5, d)))
    t = np.linspace(0, 1, 6)
    coarse = cl.shoot(c0, u0, t)
    fine = cl.shoot(cl.subdivide(c0, k), cl.subdivide(u0, k), t)
    np.testing.assert_allclose(fine.c, cl.subdivide(coarse.c, k), atol=1e-9)
    np.testing.assert_allclose(fine.energy, coarse.energy, rtol=1e-9)
