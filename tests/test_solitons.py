"""Lemma s:mom / Cor. s:soliton: the momentum of a piecewise linear velocity is a sum of point masses."""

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
