"""Winding and turning numbers, and the self-intersection detector."""

import numpy as np
import pytest

import curvelib as cl

SQUARE = np.array([[1.0, -1], [1, 1], [-1, 1], [-1, -1]])
BOWTIE = np.array([[0.0, 0], [1, 1], [1, 0], [0, 1]])


def pentagram():
    k = np.arange(5) * 2
    th = 2 * np.pi * k / 5
    return np.stack([np.cos(th), np.sin(th)], -1)


def test_winding_numbers():
    assert cl.winding_number(SQUARE) == 1
    assert cl.winding_number(SQUARE[::-1]) == -1
    assert cl.winding_number(SQUARE, (5.0, 0.0)) == 0
    assert cl.winding_number(pentagram()) == 2
    assert cl.winding_number(pentagram(), (0.9, 0.0)) == 1  # inside a tip
    assert cl.winding_number(pentagram(), (2.0, 0.0)) == 0
    # a doubly traversed triangle
    tri = np.array([[1.0, 0], [-0.5, 0.8], [-0.5, -0.8]])
    assert cl.winding_number(np.vstack([tri, tri])) == 2


def test_winding_number_errors():
    with pytest.raises(ValueError, match="point lies on the polygon"):
        cl.winding_number(SQUARE, (1.0, 0.0))
    with pytest.raises(ValueError, match="planar"):
        cl.winding_number(np.eye(3))
    with pytest.raises(ValueError, match="point must have shape"):
        cl.winding_number(SQUARE, (0, 0, 0))


def test_turning_numbers():
    assert cl.turning_number(SQUARE) == 1
    assert cl.turning_number(SQUARE[::-1]) == -1
    assert cl.turning_number(pentagram()) == 2
    figure_eight = np.array([[0.0, 0], [1, 1], [2, 0], [1, -1], [0, 0.0001], [-1, 1], [-2, 0], [-1, -1]])
    assert cl.turning_number(figure_eight) == 0
    with pytest.raises(ValueError, match="folds back"):
        cl.turning_number(np.array([[0.0, 0], [1, 0], [2, 0], [1, 0.0]]))


def brute_force_distance(p0, p1, q0, q1, m=801):
    s = np.linspace(0, 1, m)[:, None]
    P = p0 + s * (p1 - p0)
    Q = q0 + s * (q1 - q0)
    return np.linalg.norm(P[:, None] - Q[None], axis=-1).min()


def test_min_distance_against_brute_force(rng):
    for _ in range(10):
        d = rng.choice([2, 3])
        c = rng.normal(size=(6, d))
        nxt = np.roll(c, -1, 0)
        ref = min(brute_force_distance(c[i], nxt[i], c[j], nxt[j])
                  for i in range(6) for j in range(i + 2, 6) if not (i == 0 and j == 5))
        got = cl.min_nonadjacent_distance(c)
        assert got <= ref + 1e-12
        assert got >= ref - 2e-2 * np.abs(c).max()  # brute force overestimates by at most the sampling step


def test_self_intersections():
    assert cl.self_intersections(SQUARE).shape == (0, 2)
    np.testing.assert_array_equal(cl.self_intersections(BOWTIE), [[0, 2]])
    touching = np.array([[0.0, 0], [2, 0], [1, 1], [1, 0], [0.5, -1]])  # vertex 3 lies on edge 0
    pairs = cl.self_intersections(touching)
    assert any((i, j) == (0, 2) or (i, j) == (0, 3) for i, j in pairs)
    skew = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 1], [0, 1, -1]])
    assert cl.self_intersections(skew).shape == (0, 2)
    path = cl.self_intersections(np.stack([SQUARE, BOWTIE]))
    assert len(path) == 2 and len(path[0]) == 0 and len(path[1]) == 1


def test_example_intersects_exactly_at_multiples_of_half_pi():
    t = np.linspace(0, 2 * np.pi, 801)
    c, _ = cl.self_intersection(t)
    hits = np.array([len(p) > 0 for p in cl.self_intersections(c, atol=1e-12)])
    np.testing.assert_array_equal(hits, np.isclose(np.sin(2 * t), 0, atol=1e-12))
    # Opposite sides of the rhombus are parallel unit segments at distance |sin 2t|.
    np.testing.assert_allclose(cl.min_nonadjacent_distance(c), np.abs(np.sin(2 * t)), atol=1e-14)


def test_close_far_pair():
    from curvelib.examples import equilateral_polygon, peanut

    theta = np.linspace(0, 2 * np.pi, 4000, endpoint=False)
    q = equilateral_polygon(peanut(theta, 0.85), 40, edge_length=0.3)
    i, j, dist = cl.close_far_pair(q)
    assert (i, j) == (10, 30)  # the two sides of the neck, by symmetry
    assert dist == pytest.approx(np.linalg.norm(q[10] - q[30]))
    # among pairs at least 10 edges apart nothing is closer (brute force)
    for a in range(40):
        for b in range(a + 1, 40):
            if min(b - a, 40 - (b - a)) >= 10:
                assert np.linalg.norm(q[a] - q[b]) >= dist - 1e-15
    with pytest.raises(ValueError, match="no two vertices"):
        cl.close_far_pair(SQUARE, min_gap=3)
