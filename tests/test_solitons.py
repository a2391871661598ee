"""Lemma 4.6 / Corollary 4.7: the momentum of a piecewise linear velocity is a sum of point masses."""

import numpy as np
import pytest
from support import random_polygon

import curvelib as cl


@pytest.mark.parametrize("n,d", [(4, 2), (9, 2), (7, 3)])
def test_momentum_is_point_masses(rng, n, d):
    c = random_polygon(rng, n, d)
    h = rng.normal(size=(n, d))
    theta, alpha = cl.point_masses(c, h)
    np.testing.assert_allclose(theta, 2 * np.pi * np.arange(n) / n)
    for _ in range(3):
        k, k_theta = cl.solitons.random_trig_field(rng, d, 4)
        assert cl.pair_momentum(c, h, k_theta) == pytest.approx((alpha * k(theta)).sum(), rel=1e-11, abs=1e-12)


def test_pairing_with_piecewise_linear_field_is_the_metric(rng):
    c = random_polygon(rng, 6, 2)
    h, kv = rng.normal(size=(2, 6, 2))
    slopes = (np.roll(kv, -1, 0) - kv) / (2 * np.pi / 6)
    k_theta = lambda th: slopes[np.minimum((th / (2 * np.pi / 6)).astype(int), 5)]  # noqa: E731
    assert cl.pair_momentum(c, h, k_theta) == pytest.approx(cl.metric(c, h, kv), rel=1e-12)


def test_random_trig_field_derivative(rng):
    k, k_theta = cl.solitons.random_trig_field(rng, 3)
    th = np.linspace(0, 2 * np.pi, 50)
    np.testing.assert_allclose((k(th + 1e-6) - k(th - 1e-6)) / 2e-6, k_theta(th), atol=1e-7)
    np.testing.assert_allclose(k(th[:1] + 2 * np.pi), k(th[:1]), atol=1e-12)


def test_pair_momentum_validates_the_field(rng):
    c = random_polygon(rng, 5, 2)
    with pytest.raises(TypeError, match="k_theta must be a callable"):
        cl.pair_momentum(c, c, 3.0)
    with pytest.raises(ValueError, match="k_theta must return shape"):
        cl.pair_momentum(c, c, lambda th: th)


def test_smooth_velocity_has_an_absolutely_continuous_momentum(rng):
    """Lemma 4.6, converse: for h not piecewise linear the momentum charges the inside of an edge.

    Tested with test fields supported inside edge 0: zero for any piecewise linear h; for a
    smooth h the integration-by-parts value -(1/L)(dtheta/ell^0) int <h_thth, k> dtheta.
    """
    c = random_polygon(rng, 6, 2)
    dtheta = 2 * np.pi / 6
    a, b = rng.normal(size=(2, 2))

    def k_theta(th):         # derivative of a bump inside edge 0
        return (((th > 0) & (th < dtheta)) * np.pi / dtheta * np.sin(2 * np.pi * th / dtheta))[:, None] * a

    assert abs(cl.pair_momentum(c, rng.normal(size=c.shape), k_theta, order=20)) < 1e-14
    value = cl.pair_momentum(c, lambda th: np.cos(th)[:, None] * b, k_theta, order=20)   # h = sin(theta) b
    th = np.linspace(0, dtheta, 20001)
    integrand = -np.sin(th) * np.sin(np.pi * th / dtheta) ** 2 * (a @ b)                   # <h_thth, k>
    ell0, L = cl.edge_lengths(c)[0], cl.curve_length(c)
    expected = -(1 / L) * (dtheta / ell0) * np.trapezoid(integrand, th)
    assert abs(expected) > 1e-3
    np.testing.assert_allclose(value, expected, rtol=1e-7)
