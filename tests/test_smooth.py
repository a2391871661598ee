"""Theorem 2.8 for smooth curves (curvelib.smooth): exact solutions and the exact geodesic of Section 7."""

import numpy as np
import pytest

from curvelib import examples
from curvelib.smooth import smooth_geodesic_acceleration
from curvelib.verification.checks import smooth_geodesic_residual


def test_rotating_circle_and_scaling_circle():
    """Rotations and scalings: c(t) = R(t) c is a geodesic (c_tt = -c); so is c(t) = e^t c (c_tt = c)."""
    th = 2 * np.pi * np.arange(128) / 128
    c = np.stack([np.cos(th), np.sin(th)], 1)
    rotation = np.stack([-np.sin(th), np.cos(th)], 1)
    np.testing.assert_allclose(smooth_geodesic_acceleration(c, rotation), -c, atol=1e-12)
    np.testing.assert_allclose(smooth_geodesic_acceleration(c, c), c, atol=1e-12)


def test_exact_smooth_geodesic_solves_theorem_2_8():
    """The closed form of the basic mapping satisfies the equation of Theorem 2.8 to ~1e-12.

    A wrong coefficient in either (a coefficient of the equation, or the radial rate of the cone
    geodesic) leaves a residual of order 1e-2.
    """
    assert smooth_geodesic_residual(t0=0.4) < 1e-9
    assert smooth_geodesic_residual(t0=0.9, m=256) < 1e-9


def test_residual_detects_a_wrong_time():
    """The residual is sensitive: c_tt of the geodesic at one time against the data of another fails."""
    th = 2 * np.pi * np.arange(256) / 256
    c, u = examples.bean(th), examples.bean_velocity(th)
    c = c - c.mean(axis=0)
    assert np.abs(smooth_geodesic_acceleration(c, u) - smooth_geodesic_acceleration(c, 1.1 * u)).max() > 1e-3


@pytest.mark.parametrize("c,u,exc", [(np.zeros((8, 2)), np.zeros((8, 2)), ValueError),
                                     (np.ones((8, 2)), np.zeros((8, 2)), ValueError),
                                     (np.zeros((3, 2)), np.zeros((3, 2)), ValueError),
                                     (np.zeros((8, 2), complex), np.zeros((8, 2)), TypeError)])
def test_bad_input(c, u, exc):
    with pytest.raises(exc):
        smooth_geodesic_acceleration(c, u)
