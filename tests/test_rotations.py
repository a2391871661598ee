"""Remark 4.3: curves modulo rotations. The horizontal projection against dense linear algebra; horizontal
geodesics stay horizontal and commute with subdivision (polygons are totally geodesic in the quotient)."""

import numpy as np
import pytest
from scipy.linalg import expm

import curvelib as cl
from curvelib.verification.dense import dense_horizontal_projection, random_open_polygon, random_polygon


def polygon(rng, n, d, closed):
    return random_polygon(rng, n, d) if closed else random_open_polygon(rng, n, d)


@pytest.mark.parametrize("closed", [True, False])
@pytest.mark.parametrize("d", [2, 3, 4])
def test_horizontal_projection_against_dense(rng, d, closed):
    c = polygon(rng, 7, d, closed)
    u = rng.normal(size=c.shape)
    uh = cl.horizontal_projection(c, u, closed=closed)
    np.testing.assert_allclose(uh, dense_horizontal_projection(c, u, closed), atol=1e-12 * np.abs(u).max())
    # zero angular momentum, idempotent, and G-orthogonal to every infinitesimal rotation
    np.testing.assert_allclose(cl.angular_momentum(c, uh, closed=closed), 0, atol=1e-13)
    np.testing.assert_allclose(cl.horizontal_projection(c, uh, closed=closed), uh, atol=1e-12)
    for v in cl.vertical_space(c, closed=closed):
        assert abs(cl.metric(c, uh, v, closed=closed)) < 1e-12
    # the vertical part is an infinitesimal rotation, and Pythagoras holds in G
    energy = cl.metric(c, u, u, closed=closed)
    assert cl.metric(c, uh, uh, closed=closed) + cl.vertical_norm(c, u, closed=closed) ** 2 == pytest.approx(energy)


def test_rotation_velocity_is_vertical(rng):
    c = random_polygon(rng, 6, 3)
    A = np.array([[0.0, -1.0, 0.3], [1.0, 0.0, -0.2], [-0.3, 0.2, 0.0]])
    np.testing.assert_allclose(cl.horizontal_projection(c, c @ A.T), 0, atol=1e-12)


def test_rotations_are_isometries_that_map_horizontal_to_horizontal(rng):
    c = random_polygon(rng, 6, 3)
    u = rng.normal(size=c.shape)
    R = expm(np.array([[0.0, -0.7, 0.2], [0.7, 0.0, -0.4], [-0.2, 0.4, 0.0]]))
    assert cl.metric(c @ R.T, u @ R.T, u @ R.T) == pytest.approx(cl.metric(c, u, u))
    np.testing.assert_allclose(cl.horizontal_projection(c @ R.T, u @ R.T), cl.horizontal_projection(c, u) @ R.T,
                               atol=1e-12)


@pytest.mark.parametrize("closed", [True, False])
@pytest.mark.parametrize("d", [2, 3])
def test_horizontal_geodesics_commute_with_subdivision(rng, d, closed):
    """Remark 4.3: the horizontal geodesic of subdivided data is the subdivided horizontal geodesic."""
    c = polygon(rng, 6, d, closed)
    u = rng.normal(size=c.shape)

    def sub(x):
        return cl.subdivide(x, 3, closed=closed)

    uh = cl.horizontal_projection(c, u, closed=closed)
    np.testing.assert_allclose(cl.horizontal_projection(sub(c), sub(u), closed=closed), sub(uh), atol=1e-12)
    t = np.linspace(0, 1.0, 6)
    coarse, fine = cl.shoot(c, uh, t, closed=closed), cl.shoot(sub(c), sub(uh), t, closed=closed)
    np.testing.assert_allclose(fine.c, sub(coarse.c), atol=1e-9)
    np.testing.assert_allclose(cl.angular_momentum(coarse.c, coarse.u, closed=closed), 0, atol=1e-9)
    # a geodesic that is not horizontal keeps its (non-zero) angular momentum
    g = cl.shoot(c, u, t, closed=closed)
    J = cl.angular_momentum(g.c, g.u, closed=closed)
    assert np.abs(J[0]).max() > 1e-2
    np.testing.assert_allclose(J - J[0], 0, atol=1e-9)


def test_straight_polygon_in_3d_has_a_trivial_rotation():
    """About its own line a straight polygon does not move: the vertical space has rank 2, the projection stays finite."""
    c = np.outer(np.array([0.0, 1.0, 3.0, 4.0]), [1.0, 2.0, 2.0]) / 3
    V = cl.vertical_space(c, closed=False)
    assert np.linalg.matrix_rank(V.reshape(3, -1), tol=1e-12) == 2
    u = np.random.default_rng(0).normal(size=c.shape)
    uh = cl.horizontal_projection(c, u, closed=False)
    assert np.all(np.isfinite(uh))
    np.testing.assert_allclose(cl.angular_momentum(c, uh, closed=False), 0, atol=1e-12)
    np.testing.assert_allclose(uh, dense_horizontal_projection(c, u, False), atol=1e-10)


def test_rotation_generators_and_bad_input():
    gens = cl.rotation_generators(4)
    assert gens.shape == (6, 4, 4)
    np.testing.assert_allclose(gens + gens.transpose(0, 2, 1), 0)
    assert np.linalg.matrix_rank(gens.reshape(6, -1)) == 6
    with pytest.raises(ValueError, match="d must be an integer >= 2"):
        cl.rotation_generators(1)
    with pytest.raises(ValueError, match=r"u must have the shape \(3, 2\)"):
        cl.horizontal_projection([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], np.zeros((4, 2)))
