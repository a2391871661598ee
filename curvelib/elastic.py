r"""The elastic metrics :math:`G^{a,b}` on polygons in :math:`\mathbb R^d` (Section 1 of the paper, "Totally geodesic
submanifolds": the metrics its belief names).

.. math::

    G^{a,b}_c(h, k) &= \frac{1}{\ell_c^{\,s}}\int\Big(a^2\langle D_sh, v\rangle\langle D_sk, v\rangle \\
    &\qquad + b^2\langle D_sh, n\rangle\langle D_sk, n\rangle\Big)\,ds,

with :math:`v = D_sc` the unit tangent, the normal part :math:`\langle D_sh, n\rangle\langle D_sk, n\rangle` read in
:math:`\mathbb R^d` as :math:`\langle D_sh, D_sk\rangle - \langle D_sh, v\rangle\langle D_sk, v\rangle`, and
:math:`s = 1` (``scale_invariant=True``) or :math:`s = 0`.  :math:`a = b = 1` is the paper's metric (1.1) (with
:math:`s = 1`) and the unscaled :math:`H^1` metric of :mod:`curvelib.unscaled` (:math:`s = 0`).

On a polygon with edges :math:`e_i` and a velocity with edge differences :math:`w_i = \delta h_i`, :math:`D_sh` is
constant on each edge, so the metric is a sum over the edges,

.. math::

    G^{a,b}_c(h, h) &= \frac{1}{\ell_c^{\,s}}\sum_i w_i^TM(e_i)w_i, \\
    M(e) &= \frac{1}{|e|}\Big(b^2I + (a^2 - b^2)\frac{ee^T}{|e|^2}\Big),

a ``d x d`` weight per edge, of degree :math:`-1` in :math:`e` (the trace of reparametrization invariance).  The
geodesic equation is the Euler-Lagrange equation of :math:`\frac12G^{a,b}_c(u, u)` in the edges: the vertex
equation is :math:`\delta^T(\cdot) = 0`, and the kernel of :math:`\delta^T` is the constant edge fields (closed
polygons) or zero (open ones), so on every edge

.. math::

    M_i\dot w_i &= \lambda + \partial_eL_i - \dot M_iw_i \\
    &\quad \Big[{}+ \frac{\dot\ell_c}{\ell_c}M_iw_i - \frac{L}{\ell_c}v_i\ \text{ if } s = 1\Big], \\
    \textstyle\sum_i\dot w_i &= 0 \text{ (closed)},

with :math:`L_i = \frac12w_i^TM_iw_i`, :math:`L = \sum_iL_i`, one multiplier :math:`\lambda \in \mathbb R^d` for all
the edges of a closed polygon (a ``d x d`` solve) and none for an open one; the acceleration of the vertices is the
running sum of :math:`\dot w`, with the translation section of :mod:`curvelib.metric` (mean zero, trapezoid-weighted
for open polygons).  Everything is O(n) for O(n) data.  The momentum is :math:`\delta^T(Mw)/\ell_c^s` and the
cometric inverts it edge by edge with the same multiplier.

:math:`L` depends on each edge alone, by one function of degree 1 (:math:`L(\tau e, \tau w) = \tau L(e, w)`); so an
edge cut into pieces of shares :math:`\tau_j` with the velocity cut alike (``tau_j e``, ``tau_j w``) satisfies every
piece's equation as soon as the whole edge satisfies its own (each piece's :math:`\partial_wL`, :math:`\partial_eL`
and :math:`\dot M w` are those of the whole edge, degree 0): a polygon's geodesics stay polygons on its grid inside
every finer grid, for every :math:`(a, b)`, scaled or not, open or closed, in every dimension.  The chapter "Beyond
the paper: the elastic family" measures that along the geodesics (and a negative control, a term of another degree,
that the measurement catches).
"""

from __future__ import annotations

import numpy as np

from . import _kernels as kern
from ._compiled_elastic import family_acceleration
from ._validation import as_positive_scalar, check_bool

__all__ = ["family", "elastic_weights", "elastic_metric_value", "elastic_momentum", "elastic_velocity",
           "elastic_acceleration", "elastic_acceleration_reference", "check_elastic"]


def family(a, b, scale_invariant):
    """``(a, b)`` of the elastic family if a call leaves the paper's metric (``a``, ``b`` given, or not scale
    invariant), else ``None`` (the fast paths of :mod:`curvelib.metric` and :mod:`curvelib.geodesic`)."""
    scale_invariant = check_bool(scale_invariant, "scale_invariant")
    found = check_elastic(a, b)
    if found is None and scale_invariant:
        return None
    return found if found is not None else (1.0, 1.0)


def check_elastic(a, b):
    """``(a, b)`` as positive finite floats (``None`` for both: the paper's metric, ``a = b = 1``); a clear error."""
    if a is None and b is None:
        return None
    if a is None or b is None:
        raise ValueError("the elastic metric needs both a and b (or neither: the paper's metric, a = b = 1)")
    return as_positive_scalar(a, "a", 1e-150, 1e150), as_positive_scalar(b, "b", 1e-150, 1e150)


def _edges(c, closed):
    """Edge vectors ``(edges, d)`` of a vertex array."""
    return kern.edges(c, closed)


def _weights(e, a, b, flat=0.0):
    r"""The weights :math:`M(e_i)` (``(edges, d, d)``), their lengths and unit tangents; ``flat`` adds
    :math:`\kappa I` (the negative control of :mod:`curvelib.verification.elastic_controls`, a term of degree 0)."""
    ell = np.sqrt(np.einsum("id,id->i", e, e))
    v = e / ell[:, None]
    d = e.shape[1]
    M = (b * b / ell)[:, None, None] * np.eye(d) + ((a * a - b * b) / ell)[:, None, None] * (v[:, :, None] * v[:, None, :])
    if flat:
        M = M + flat * np.eye(d)
    return M, ell, v


def elastic_weights(c, a, b, *, closed=True):
    r"""The per-edge weights :math:`M(e_i)` (``(edges, d, d)``) of :math:`G^{a,b}` at the polygon ``c`` (``(n, d)``)."""
    return _weights(_edges(c, closed), a, b)[0]


def elastic_metric_value(c, h, k, a, b, closed, scale_invariant, flat=0.0):
    """:math:`G^{a,b}_c(h, k)` (module docstring) of validated arrays ``(n, d)``."""
    e, wh, wk = _edges(c, closed), _edges(h, closed), _edges(k, closed)
    M, ell, _ = _weights(e, a, b, flat)
    total = float(np.einsum("id,ide,ie->", wh, M, wk))
    return total / ell.sum() if scale_invariant else total


def _section(x, closed):
    """``x`` minus its centroid (the translation section of :mod:`curvelib.metric`)."""
    return x - kern.centroid(x, closed)


def _vertices_of_edges(w, closed):
    """The vertex field ``(n, d)`` with edge differences ``w`` (``sum w = 0`` for closed polygons), centroid zero."""
    if closed:
        x = np.concatenate([np.zeros((1, w.shape[1])), np.cumsum(w[:-1], axis=0)])
    else:
        x = np.concatenate([np.zeros((1, w.shape[1])), np.cumsum(w, axis=0)])
    return _section(x, closed)


def _transpose_difference(f, closed):
    r""":math:`\delta^Tf` (``(n, d)``) of an edge field ``f`` (``(edges, d)``): the covector of vertex ``j`` is
    :math:`f_{j-1} - f_j` (closed: cyclic; open: :math:`f_{-1} = f_{n-1} = 0`)."""
    if closed:
        return np.roll(f, 1, axis=0) - f
    zero = np.zeros((1, f.shape[1]))
    return np.concatenate([zero, f]) - np.concatenate([f, zero])


def _solve_edges(M, rhs, closed):
    r""":math:`w_i = M_i^{-1}(\lambda + r_i)` with :math:`\sum_iw_i = 0` (closed; :math:`\lambda = 0` open)."""
    Minv = np.linalg.inv(M)
    w = np.einsum("ide,ie->id", Minv, rhs)
    if closed:
        lam = np.linalg.solve(Minv.sum(axis=0), -w.sum(axis=0))
        w = w + np.einsum("ide,e->id", Minv, lam)
    return w


def elastic_momentum(c, u, a, b, closed, scale_invariant, flat=0.0):
    r"""The momentum :math:`\delta^T(M_iw_i)/\ell_c^s` (``(n, d)``) of the velocity ``u`` at ``c``: the covector with
    :math:`\alpha(k) = G^{a,b}_c(u, k)` for every ``k``."""
    M, ell, _ = _weights(_edges(c, closed), a, b, flat)
    p = np.einsum("ide,ie->id", M, _edges(u, closed))
    alpha = _transpose_difference(p, closed)
    return alpha / ell.sum() if scale_invariant else alpha


def elastic_velocity(c, alpha, a, b, closed, scale_invariant, flat=0.0):
    r"""The cometric: the velocity (``(n, d)``, translation section) whose momentum is ``alpha`` (``(n, d)``, summing to
    zero).  :math:`\delta^Tf = \alpha` is solved by the running sum (``f`` up to a constant for closed polygons, which
    the multiplier of :func:`_solve_edges` fixes), then :math:`w_i = M_i^{-1}\ell_c^sf_i`."""
    M, ell, _ = _weights(_edges(c, closed), a, b, flat)
    # f_{j-1} - f_j = alpha_j: f_j = -(alpha_0 + ... + alpha_j) (+ a constant, closed)
    f = -np.cumsum(alpha, axis=0)[: len(M)]
    if scale_invariant:
        f = f * ell.sum()
    return _vertices_of_edges(_solve_edges(M, f, closed), closed)


def elastic_acceleration(c, u, a, b, closed, scale_invariant, flat=0.0, shortest=False):
    r"""The acceleration ``(n, d)`` (translation section) of the geodesic of :math:`G^{a,b}` through ``c`` with velocity
    ``u`` (module docstring), O(n): the compiled kernel :func:`curvelib._compiled_elastic.family_acceleration`
    (``shortest``: also its shortest edge)."""
    out = np.empty(np.shape(c))
    edges = len(out) if closed else len(out) - 1
    short = family_acceleration(np.ascontiguousarray(c, dtype=float), np.ascontiguousarray(u, dtype=float), float(a),
                                float(b), bool(closed), bool(scale_invariant), float(flat), out,
                                *(np.empty(edges) for _ in range(3)))
    return (out, short) if shortest else out


def edge_forces(e, w, ell, a, b):
    r""":math:`\partial_eL_i - \dot M_iw_i` (``(edges, d)``) of the unscaled :math:`G^{a,b}` for edges ``e``, their
    velocities ``w`` and lengths ``ell``, with
    :math:`L = \frac12(b^2|w|^2/|e| + (a^2 - b^2)(w\cdot e)^2/|e|^3)` (the flat term of the control is free of ``e``)
    and :math:`\dot e = w`."""
    ew = np.einsum("id,id->i", e, w)
    ww = np.einsum("id,id->i", w, w)
    ell3, ell5 = ell**3, ell**5
    k = a * a - b * b
    dLde = (-0.5 * b * b * ww / ell3)[:, None] * e + k * ((ew / ell3)[:, None] * w - (1.5 * ew**2 / ell5)[:, None] * e)
    Mdot_w = (-b * b * ew / ell3)[:, None] * w + k * ((ew / ell3)[:, None] * w + (ww / ell3)[:, None] * e
                                                     - (3 * ew**2 / ell5)[:, None] * e)
    return dLde - Mdot_w


def elastic_acceleration_reference(c, u, a, b, closed, scale_invariant, flat=0.0):
    r"""The acceleration of :func:`elastic_acceleration` in numpy, the weights as ``d x d`` matrices and inverted by
    ``numpy.linalg.inv`` (the compiled kernel's reference)."""
    e, w = _edges(c, closed), _edges(u, closed)
    M, ell, v = _weights(e, a, b, flat)
    rhs = edge_forces(e, w, ell, a, b)
    if scale_invariant:
        p = np.einsum("ide,ie->id", M, w)
        length, lagrangian = ell.sum(), 0.5 * float(np.einsum("id,id->", w, p))
        rate = float(np.einsum("id,id->", v, w))
        rhs = rhs + (rate / length) * p - (lagrangian / length) * v
    return _vertices_of_edges(_solve_edges(M, rhs, closed), closed)
