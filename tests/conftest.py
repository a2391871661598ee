"""Shared fixtures, Hypothesis strategies and *dense* reference operators.

The dense matrices below are built directly from the definitions of the paper
(difference quotients, Euclidean adjoints, least-squares inverses on the stated
domains), independently of the O(n) cumulative-sum kernels in curvelib.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

# Reproducible property tests in CI; `pytest --hypothesis-profile=explore` searches wider.
settings.register_profile("default", derandomize=True, max_examples=40, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("explore", max_examples=500, deadline=None)
settings.load_profile("default")


def random_polygon(rng, n, d, mean_zero=True):
    """A random polygon with well-separated consecutive vertices."""
    theta = 2 * np.pi * np.arange(n) / n
    base = np.zeros((n, d))
    base[:, 0], base[:, 1] = np.cos(theta), np.sin(theta)
    c = base + 0.3 * rng.normal(size=(n, d))
    return c - c.mean(axis=0) if mean_zero else c


@pytest.fixture
def rng():
    return np.random.default_rng(20170214)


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


# ----------------------------------------------------------------- dense references
def difference_matrix(n):
    """(D h)^i = h^{i+1} - h^i, cyclic."""
    return np.roll(np.eye(n), 1, axis=1) - np.eye(n)


def lengths(c):
    return np.linalg.norm(np.roll(c, -1, axis=0) - c, axis=1)


def dense_d_s(c):
    return np.diag(1 / lengths(c)) @ difference_matrix(len(c))


def dense_momentum_matrix(c):
    """Scalar (n, n) matrix of the momentum map: G_c(h, k) = sum_coords h^T M k."""
    ell = lengths(c)
    Dm = difference_matrix(len(c))
    return Dm.T @ np.diag(1 / ell) @ Dm / ell.sum()


def dense_cometric_weights(c):
    """lambda^1 lambda^{max(i,j)} - lambda^i lambda^j, Thm p:cometric, by explicit double loop."""
    ell = lengths(c)
    n = len(c)
    lam = np.array([ell[i:].sum() for i in range(n)])
    W = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            W[i, j] = lam[0] * lam[max(i, j)] - lam[i] * lam[j]
    return W


def lstsq_inverse(A, rhs, constraint):
    """Solve A x = rhs together with constraint @ x = 0 in the least-squares sense."""
    M = np.vstack([A, constraint[None, :]])
    b = np.vstack([rhs, np.zeros((1, rhs.shape[1]))])
    x, *_ = np.linalg.lstsq(M, b, rcond=None)
    return x
