r"""Quantities conserved along geodesics of :math:`G` (Noether, Section 5).

Each function takes a single state (arrays of shape ``(n, d)``) or a whole sampled
path (shape ``(T, n, d)``) and returns one value per state; ``closed=False`` for open
polygons (Remark 4.4).
"""

from __future__ import annotations

import numpy as np

from .metric import metric, momentum

__all__ = ["energy", "linear_momentum", "angular_momentum", "scaling_momentum"]


def _per_state(fn, c, u):
    c, u = np.asarray(c), np.asarray(u)
    if c.ndim == 3:
        return np.array([fn(ci, ui) for ci, ui in zip(c, u)])
    return fn(c, u)


def energy(c, u, *, closed: bool = True):
    r""":math:`G_c(c_t, c_t)` (Definition 2.4); float, or ``(T,)`` for a path."""
    return _per_state(lambda ci, ui: metric(ci, ui, ui, closed=closed), c, u)


def linear_momentum(c, u, *, closed: bool = True):
    r""":math:`\sum_i \alpha^i` with :math:`\alpha = \check G_c(c_t)`: zero by construction, shape ``(d,)`` or ``(T, d)``."""
    return _per_state(lambda ci, ui: momentum(ci, ui, closed=closed).sum(axis=0), c, u)


def angular_momentum(c, u, *, closed: bool = True):
    r"""Angular momentum :math:`\sum_i c^i \wedge \alpha^i`, :math:`\alpha = \check G_c(c_t)` (rotation invariance).

    Returns the antisymmetric ``(d, d)`` matrix :math:`\sum_i c^i(\alpha^i)^T - \alpha^i(c^i)^T`
    (shape ``(T, d, d)`` for a path); for ``d = 2`` its ``[0, 1]`` entry is the usual scalar.
    """
    def one(ci, ui):
        a = momentum(ci, ui, closed=closed)
        m = np.asarray(ci).T @ a
        return m - m.T

    return _per_state(one, c, u)


def scaling_momentum(c, u, *, closed: bool = True):
    r"""Scaling momentum :math:`G_c(c, c_t) = \frac{d}{dt}\log\ell_c` (scale invariance of :math:`G`).

    Translations do not change it (:math:`G` only sees derivatives).
    """
    return _per_state(lambda ci, ui: metric(ci, ci, ui, closed=closed), c, u)
