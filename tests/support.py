"""Helpers shared by the tests: Hypothesis strategies and the dense references of curvelib.verification.dense.

(Imported as ``support``; a ``conftest`` module cannot be imported by name once there are
several conftest files.)
"""

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from curvelib.verification.dense import (  # noqa: F401  (re-exported for the tests)
    dense_cometric_weights,
    dense_d_s,
    dense_momentum_matrix,
    difference_matrix,
    lstsq_inverse,
    random_polygon,
)


@st.composite
def polygons(draw, min_n=3, max_n=12, dims=(2, 3)):
    """Hypothesis strategy: mean-zero polygons whose edges are not too short."""
    d = draw(st.sampled_from(dims))
    n = draw(st.integers(min_n, max_n))
    noise = draw(arrays(np.float64, (n, d), elements=st.floats(-0.25, 0.25)))
    theta = 2 * np.pi * np.arange(n) / n
    c = np.zeros((n, d))
    c[:, 0], c[:, 1] = np.cos(theta), np.sin(theta)
    c = c + noise
    c -= c.mean(axis=0)
    return c


def vertex_fields(shape):
    return arrays(np.float64, shape, elements=st.floats(-2, 2))


def lengths(c):
    return np.linalg.norm(np.roll(c, -1, axis=0) - c, axis=1)


def time_derivative(x, dt):
    """Fourth-order central difference along axis 0 of samples at spacing ``dt``; values at x[2:-2]."""
    return (x[:-4] - 8 * x[1:-3] + 8 * x[3:-1] - x[4:]) / (12 * dt)
