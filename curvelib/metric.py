r"""The scale-invariant :math:`H^1` metric on polygons and its inverse (Theorem 3.5, Lemma 5.4).

.. math::

    G_c(h, k) = \frac{1}{\ell_c}\sum_{i} \frac{\langle h^{i+1}-h^i, k^{i+1}-k^i\rangle}{\ell^i}

Velocities ``h, k`` and covectors ``alpha, beta`` are vertex arrays of shape ``(n, d)``.
Everything is O(n) except :func:`extended_cometric`, which returns the dense
``(n, n)`` matrix of Lemma 5.4 for figures and checks.

Every function takes ``closed=False`` for open polygons (Remark 4.4): ``n`` vertices at
:math:`\theta^i = 2\pi i/(n-1)`, the ``n - 1`` edges between consecutive vertices, the same
formulas without the closing edge, :math:`\pi_0` the identity, and the section of the quotient
by translations :math:`\int_0^{2\pi} h\,d\theta = 0` (trapezoid weights
:math:`(\frac12, 1, \dots, 1, \frac12)/(n-1)` on the vertices).  The book's chapter "Open curves
and rotations" derives the open forms of Lemma 3.4, Theorem 3.5 and Lemma 5.4.
"""

from __future__ import annotations

import numpy as np

from . import _kernels as kern
from . import elastic
from ._compiled import edges_clean, planar_metric_sums
from ._pairs import plain_planar
from ._validation import (
    as_polygon,
    as_vertex_field,
    check_closed,
    check_edge_lengths,
    check_polygon_edges,
    check_sum_zero,
)

__all__ = ["metric", "momentum", "cometric", "extended_cometric", "velocity"]


def _validated(c, *fields, closed=True):
    c = as_polygon(c, closed=closed)
    out = [as_vertex_field(f, c.shape, name) for name, f in fields]
    return (c, *out)


def metric(c, h, k, *, closed: bool = True, a=None, b=None, scale_invariant: bool = True) -> float:
    r"""The metric :math:`G_c(h, k)` of Theorem 3.5 (with ``a``, ``b``: the elastic metric :math:`G^{a,b}`).

    Parameters
    ----------
    c : array_like, shape (n, d)
        Foot point, a closed polygon with edges of positive length.
    h, k : array_like, shape (n, d)
        Tangent vectors (vertex velocities).  Adding a constant to ``h`` or ``k`` does
        not change the value: the form is degenerate along translations.
    closed : bool
        ``False`` for an open polygon (Remark 4.4): the sum runs over its ``n - 1`` edges.
    a, b : float, optional
        The elastic metric :math:`G^{a,b}` of the paper's introduction (:mod:`curvelib.elastic`): the tangential
        part of :math:`D_sh` weighted by :math:`a^2`, the normal part by :math:`b^2` (in :math:`\mathbb R^d`, the
        rest of :math:`D_sh`).  Neither given: :math:`a = b = 1`, the paper's metric.
    scale_invariant : bool
        ``False``: without the factor :math:`1/\ell_c` (the unscaled metric of :mod:`curvelib.unscaled`).

    Returns
    -------
    float

    Examples
    --------
    :math:`G_c(c, c) = 1` for every curve (the derivative of the log-length in direction ``c``),
    and a rotation of the square inscribed in the unit circle has unit speed:

    >>> import numpy as np
    >>> import curvelib as cl
    >>> c = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    >>> round(cl.metric(c, c, c), 12), round(cl.metric(c, c @ [[0, 1], [-1, 0]], c @ [[0, 1], [-1, 0]]), 12)
    (1.0, 1.0)
    """
    family = elastic.family(a, b, scale_invariant)
    if family is not None:
        c, h, k = _validated(c, ("h", h), ("k", k), closed=closed)
        return elastic.elastic_metric_value(c, h, k, *family, closed, scale_invariant)
    value = _planar_metric(c, h, k, closed)
    if value is not None:
        return value
    # One pass of validation and one of arithmetic: the edge lengths checked are those the formula uses.
    c = as_polygon(c, check_edges=False, closed=closed)
    h, k = as_vertex_field(h, c.shape, "h"), as_vertex_field(k, c.shape, "k")
    ell = np.sqrt(check_polygon_edges(c, "c", closed))
    eh, ek = kern.edges(h, closed), kern.edges(k, closed)
    pairing = eh[:, 0] * ek[:, 0]
    for j in range(1, c.shape[1]):
        pairing += eh[:, j] * ek[:, j]
    return float((pairing / ell).sum() / ell.sum())


def _planar_metric(c, h, k, closed):
    r""":func:`metric` for planar float arrays in one compiled pass, validated by its own result; ``None`` otherwise.

    :func:`curvelib._compiled.planar_metric_sums` returns the sum with the length and the shortest
    edge.  The checks of :func:`as_polygon` come free: every entry of ``c`` enters an edge, so a
    finite total length with no edge below ``1e-14`` of it proves ``c`` finite and immersed
    (:func:`curvelib._compiled.edges_clean`, stricter than the rule of
    :func:`curvelib._validation.check_polygon_edges`), and a NaN or infinity in ``h`` or ``k`` makes the value
    non-finite.  Anything else (other types, shapes, a short edge, a non-finite value: the light check
    :func:`curvelib._pairs.plain_planar` fails) returns ``None``, and :func:`metric` validates in full, raising
    the error that names the problem.
    """
    if not ((closed is True or closed is False) and plain_planar(c, True, h, k)):
        return None
    value, total, shortest, size = planar_metric_sums(c, h, k, closed)
    if not edges_clean(shortest, total, size):       # a collapsed, non-finite or far too small or large polygon
        return None
    value = value / total
    return value if value - value == 0.0 else None


def momentum(c, h, *, closed: bool = True, a=None, b=None, scale_invariant: bool = True) -> np.ndarray:
    r"""The momentum map :math:`\check G_c(h)` of Theorem 3.5 (``a``, ``b``, ``scale_invariant``: as in :func:`metric`).

    :math:`(\check G_c h)^i = \frac1{\ell_c}\Big(\frac{h^i-h^{i-1}}{\ell^{i-1}} - \frac{h^{i+1}-h^i}{\ell^i}\Big)`,
    i.e. :math:`\frac1{\ell_c} D_s^*(D_s h\, ds)`.  The result (shape ``(n, d)``) always
    has zero sum, and ``(momentum(c, h) * k).sum() == metric(c, h, k)``.  For an open polygon
    (``closed=False``) the terms of the missing edges (before vertex 0, after vertex n - 1) are 0.

    Examples
    --------
    >>> import numpy as np
    >>> import curvelib as cl
    >>> rng = np.random.default_rng(0)
    >>> c, h, k = rng.normal(size=(3, 6, 2))
    >>> bool(np.isclose((cl.momentum(c, h) * k).sum(), cl.metric(c, h, k)))
    True
    """
    c, h = _validated(c, ("h", h), closed=closed)
    family = elastic.family(a, b, scale_invariant)
    if family is not None:
        return elastic.elastic_momentum(c, h, *family, closed, scale_invariant)
    ell = kern.lengths(kern.edges(c, closed))
    return kern.d_s_adjoint(ell, kern.edges(h, closed), closed) / ell.sum()


def cometric(c, alpha, beta, *, closed: bool = True, a=None, b=None, scale_invariant: bool = True) -> float:
    r"""The cometric :math:`G_c^{-1}(\alpha, \beta)` of Theorem 3.5 (``a``, ``b``, ``scale_invariant``: as in
    :func:`metric`; then :math:`\langle\alpha, K\beta\rangle` with :func:`velocity`).

    .. math::

        G^{-1}_c(\alpha,\beta) &= \sum_{i,j}\big(\lambda^1\lambda^{\max(i,j)} - \lambda^i\lambda^j\big) \\
                               &\qquad \cdot\langle\alpha^i,\beta^j\rangle

    evaluated in O(n) as :math:`\ell_c\sum_k \ell^k\langle a^k, b^k\rangle` with
    :math:`a = (D_s^*)^{-1}\alpha/ds` (proof of Theorem 3.5, Lemma B.2).  For an open polygon
    (``closed=False``) :math:`a^k = -\sum_{j\le k}\alpha^j` and the weights are
    :math:`\lambda^1\lambda^{\max(i,j)}` (0 at the last vertex): the closing condition, which
    contributes :math:`-\lambda^i\lambda^j`, is absent.

    Parameters
    ----------
    c : array_like, shape (n, d)
    alpha, beta : array_like, shape (n, d)
        Covectors in :math:`T^*\mathcal{PI}^1_0`, i.e. with zero sum over the vertices;
        a ``ValueError`` is raised otherwise.  For arbitrary covectors use
        :func:`extended_cometric` or :func:`velocity`.
    closed : bool
        ``False`` for an open polygon (Remark 4.4).

    Examples
    --------
    The cometric inverts the metric on mean-zero velocities:

    >>> import numpy as np
    >>> import curvelib as cl
    >>> rng = np.random.default_rng(1)
    >>> c, h = rng.normal(size=(2, 7, 2))
    >>> alpha = cl.momentum(c, h)
    >>> bool(np.isclose(cl.cometric(c, alpha, alpha), cl.metric(c, h, h)))
    True
    """
    c, alpha, beta = _validated(c, ("alpha", alpha), ("beta", beta), closed=closed)
    check_sum_zero(alpha, None, "alpha", "T*PI^1_0")
    check_sum_zero(beta, None, "beta", "T*PI^1_0")
    family = elastic.family(a, b, scale_invariant)
    if family is not None:
        return float(np.sum(alpha * elastic.elastic_velocity(c, beta, *family, closed, scale_invariant)))
    ell = kern.lengths(kern.edges(c, closed))
    if closed:
        a = kern.d_s_adjoint_inverse_over_ds(ell, alpha)
        b = kern.d_s_adjoint_inverse_over_ds(ell, beta)
    else:   # D_s h = -l_c A on each edge, A the prefix sums: no closing condition to enforce
        a, b = np.cumsum(alpha, axis=0)[:-1], np.cumsum(beta, axis=0)[:-1]
    return float(ell.sum() * np.einsum("i,ij,ij->", ell, a, b))


def extended_cometric(c, *, closed: bool = True) -> np.ndarray:
    r"""The scalar weights :math:`K_{ij}(c)` of the extended cometric (Lemma 5.4).

    .. math::

        K_{ij} &= \lambda^1\lambda^{\max(i,j)} - \lambda^i\lambda^j \\
               &\quad + \frac{\kappa^1}{n}(\lambda^i+\lambda^j) - \frac{\lambda^1}{n}(\kappa^i+\kappa^j) \\
               &\quad - \frac{(\kappa^1)^2}{n^2} + \frac{\lambda^1}{n^2}\sum_k k^2\ell^k

    with :math:`\lambda^i=\sum_{j\ge i}\ell^j`, :math:`\kappa^i=\sum_{j\ge i} j\ell^j`
    (1-based indices as in the paper).  Then
    :math:`K_c(\alpha,\beta) = \sum_{ij}K_{ij}\langle\alpha^i,\beta^j\rangle` (the paper
    prints :math:`\langle\alpha^i,\alpha^j\rangle`, a typo) and ``K`` is the
    Moore-Penrose pseudo-inverse of the momentum matrix (Lemma 5.2).

    Dense by nature: O(n^2) memory.  To apply :math:`K_c` to a covector use
    :func:`velocity`, which is O(n).

    For an open polygon (``closed=False``, Remark 4.4) the same Definition 5.1 with the open
    section :math:`w^T h = 0` (trapezoid weights ``w``, summing to 1) gives
    :math:`K = Q K^0 Q^T` with :math:`K^0_{ij} = \lambda^1\lambda^{\max(i,j)}` (0-based:
    :math:`\lambda^{n-1} = 0`) and :math:`Q = I - \mathbb 1 w^T`, i.e.
    :math:`K_{ij} = K^0_{ij} - (K^0w)_i - (K^0w)_j + w^TK^0w`.  It is not the pseudo-inverse of the
    momentum matrix :math:`M` (its kernel is :math:`w`, not the constants) but the inverse with
    :math:`KM = I - \mathbb 1w^T` and :math:`MK = I - w\mathbb 1^T`.

    Parameters
    ----------
    c : array_like, shape (n, d)
    closed : bool

    Returns
    -------
    ndarray, shape (n, n)
        Symmetric, positive semi-definite, with the constant vector (closed) or the section
        weights (open) in its kernel.

    Examples
    --------
    >>> import numpy as np
    >>> import curvelib as cl
    >>> rng = np.random.default_rng(2)
    >>> c, h = rng.normal(size=(2, 5, 3))
    >>> K = cl.extended_cometric(c)
    >>> bool(np.allclose(K @ cl.momentum(c, h), h - h.mean(axis=0))), bool(np.allclose(K @ np.ones(5), 0))
    (True, True)
    """
    c = as_polygon(c, closed=closed)
    n = c.shape[0]
    ell = kern.lengths(kern.edges(c, closed))
    if not closed:
        lam = np.append(kern.tail_sums(ell), 0.0)          # lambda^i for vertices 0..n-1
        K0 = lam[0] * lam[np.maximum.outer(np.arange(n), np.arange(n))]
        K0w = K0 @ kern.section_weights(n, closed=False)
        return K0 - K0w[:, None] - K0w[None, :] + kern.section_weights(n, closed=False) @ K0w
    idx = np.arange(1, n + 1)
    lam = kern.tail_sums(ell)
    kap = kern.tail_sums(idx * ell)
    lam1, kap1 = lam[0], kap[0]
    lam_max = lam[np.maximum.outer(np.arange(n), np.arange(n))]
    K = lam1 * lam_max - np.outer(lam, lam)
    K += (kap1 / n) * (lam[:, None] + lam[None, :])
    K -= (lam1 / n) * (kap[:, None] + kap[None, :])
    K += -(kap1**2) / n**2 + lam1 / n**2 * np.sum(idx**2 * ell)
    return K


def velocity(c, alpha, *, closed: bool = True, a=None, b=None, scale_invariant: bool = True) -> np.ndarray:
    r"""Apply the extended cometric: :math:`\check K_c\alpha` (Definition 5.1, Lemma 5.2; ``a``, ``b``,
    ``scale_invariant``: as in :func:`metric`).

    :math:`\check K_c = \iota_1\circ(\check G_c|_{\mathcal P^1_0})^{-1}\circ\iota_1^*`.
    The mean of ``alpha`` is removed (:math:`\iota_1^*`), then
    :math:`\check G_c h = \frac1{\ell_c}D_s^*(D_s h\,ds)` is inverted on mean-zero
    velocities as :math:`h = \ell_c D_s^{-1}\big((D_s^*)^{-1}\alpha / ds\big)`: two
    cumulative sums, O(n), without forming the ``n x n`` matrix of
    :func:`extended_cometric`.

    Parameters
    ----------
    c : array_like, shape (n, d)
    alpha : array_like, shape (n, d)
        Any covector (its sum need not vanish; only its zero-sum part matters).
    closed : bool
        ``False`` for an open polygon (Remark 4.4): :math:`\iota_1^*\alpha = \alpha - w\sum_i\alpha^i`
        with the trapezoid weights ``w`` of the open section, and :math:`D_s h = -\ell_c A` with the
        prefix sums ``A`` (no closing condition).

    Returns
    -------
    ndarray, shape (n, d)
        The velocity ``h`` with centroid zero (vertex mean; trapezoid mean if open) and
        ``momentum(c, h) == iota_1^* alpha``; equals ``extended_cometric(c) @ alpha``.

    Examples
    --------
    >>> import numpy as np
    >>> import curvelib as cl
    >>> rng = np.random.default_rng(3)
    >>> c, alpha = rng.normal(size=(2, 9, 2))
    >>> bool(np.allclose(cl.velocity(c, alpha), cl.extended_cometric(c) @ alpha))
    True
    """
    closed = check_closed(closed)
    c = as_polygon(c, check_edges=False, closed=closed)    # the edges are checked below, on the kernel's lengths
    alpha = as_vertex_field(alpha, c.shape, "alpha")
    family = elastic.family(a, b, scale_invariant)
    if family is not None:
        c = as_polygon(c, closed=closed)
        zero_sum = alpha - kern.section_weights(len(c), closed=closed)[:, None] * alpha.sum(axis=0)   # iota_1^*
        return elastic.elastic_velocity(c, zero_sum, *family, closed, scale_invariant)
    cT = np.ascontiguousarray(c.T)
    ell = kern.lengths_cm(kern.edge_diff_cm(cT, np.empty((cT.shape[0], cT.shape[1] - (not closed)))))
    check_edge_lengths(ell, float(np.abs(cT).max()), "c", closed)
    return kern.velocity_cm(ell, np.array(alpha.T, order="C"), closed).T
