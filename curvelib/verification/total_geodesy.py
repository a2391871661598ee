r"""Total geodesy of polygons, measured: do geodesics from subdivided polygons stay on the coarse polygons?

Theorem 4.1 says that for the paper's metric the polygons on a grid are totally geodesic; Section 1 of the paper
believes the same of the unscaled :math:`H^1` metric and of the elastic metrics :math:`G^{a,b}`.  The experiment: a
coarse polygon (``k`` vertices) with each edge cut at fixed, *unequal* shares (the fine polygon, the same curve),
and a velocity piecewise linear on the coarse grid; the fine polygon's geodesic equation
(:func:`curvelib.elastic.elastic_acceleration`, integrated by ``scipy.integrate.solve_ivp``) is solved, and along
the geodesic we measure

- how far each cut point leaves the point at its share of the coarse edge between its coarse neighbours (relative
  to the length), and
- how large the momentum is at the cut points against the coarse vertices (zero if the geodesic stays a coarse
  polygon: the momentum of a coarse polygon's velocity lives on the coarse vertices).

Two kinds of cuts, two statements.  *Equal* cuts (``cuts=EQUAL``): the fine polygon is the coarse one linear in
the parameter on each coarse edge, the setting of Theorem 4.1; every metric that is a sum over the edges of one
function of the edge and its velocity (any first-order metric without the position) keeps the pieces of an edge
equal, since permuting them is a symmetry of the equations.  *Unequal* cuts (:data:`CUTS`): the coarse polygon
reparametrized piecewise linearly; a first-order metric invariant under reparametrizations is a sum of a function
of degree 1 in (edge, velocity), and each piece then satisfies its equation with the whole edge's terms
(:mod:`curvelib.elastic`).  Two negative controls: ``flat`` adds :math:`\kappa\sum_i|\delta h_i|^2`
(:math:`\kappa\int\langle h', k'\rangle\,d\theta`: first order, but not invariant; it must leave under unequal
cuts and stay under equal ones), ``l2`` adds :math:`\varepsilon\int\langle h, k\rangle\,ds` (invariant, but of
order zero: it must leave under both).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.integrate import solve_ivp

from ..elastic import elastic_acceleration, elastic_metric_value, elastic_momentum

__all__ = ["Deviation", "subdivided", "deviation", "CUTS", "EQUAL"]

#: The shares at which each coarse edge is cut, unequal (a piecewise linear reparametrization; module docstring).
CUTS = (0.17, 0.45, 0.8)
#: Equal shares, the coarse polygon linear in the parameter on each coarse edge (Theorem 4.1's setting).
EQUAL = (0.25, 0.5, 0.75)


class Deviation(NamedTuple):
    """The largest deviations along a geodesic from a subdivided polygon (module docstring)."""

    position: float        # max over times and cut points of |c_cut - c_coarse(share)| / length
    momentum: float        # max over times of max |alpha at cuts| / max |alpha at coarse vertices| (NaN with l2)
    energy_drift: float    # relative change of the energy (the integration's own check)
    times: np.ndarray = None       # the sample times
    positions: np.ndarray = None   # the position deviation at each


def subdivided(c, u, cuts=CUTS, closed=True):
    """The polygon ``c`` (``(k, d)``) with each edge cut at the shares ``cuts``, and the velocity ``u`` interpolated
    linearly on the coarse grid: ``(fine c, fine u, index of each coarse vertex in the fine one, shares)``."""
    k = len(c)
    edges = k if closed else k - 1
    shares = np.concatenate([[0.0], np.asarray(cuts, float)])
    rows_c, rows_u, coarse = [], [], []
    for i in range(edges):
        j = (i + 1) % k
        coarse.append(len(rows_c))
        for s in shares:
            rows_c.append((1 - s) * c[i] + s * c[j])
            rows_u.append((1 - s) * u[i] + s * u[j])
    if not closed:
        coarse.append(len(rows_c))
        rows_c.append(c[-1])
        rows_u.append(u[-1])
    return np.array(rows_c), np.array(rows_u), np.array(coarse), shares


def _mass(ell, closed, n):
    r"""The matrix ``(n, n)`` of :math:`\int\langle h, k\rangle\,ds` on vertex values of piecewise linear fields:
    :math:`\ell_j/3` on the diagonal per edge end, :math:`\ell_j/6` between the two ends of edge ``j``."""
    mass = np.zeros((n, n))
    for j, length in enumerate(ell):
        i, k = j, (j + 1) % n
        mass[i, i] += length / 3
        mass[k, k] += length / 3
        mass[i, k] += length / 6
        mass[k, i] += length / 6
    return mass


def _l2_acceleration(c, u, a, b, closed, l2):
    r"""The geodesic acceleration of the unscaled :math:`G^{a,b} + \varepsilon\int\langle h, k\rangle ds` (the
    zeroth-order control): the Euler-Lagrange equation :math:`\mathbf M\ddot c = \partial_c\mathcal L -
    \dot{\mathbf M}u` with the full (nondegenerate, banded) matrix, solved densely."""
    from ..elastic import _edges, _transpose_difference, _weights, edge_forces

    n, d = c.shape
    e, w = _edges(c, closed), _edges(u, closed)
    M, ell, v = _weights(e, a, b)
    edges = len(ell)
    D = np.zeros((edges, n))
    D[np.arange(edges), np.arange(edges)] = -1.0
    D[np.arange(edges), (np.arange(edges) + 1) % n] = 1.0
    big = np.einsum("ji,jab,jk->iakb", D, M, D).reshape(n * d, n * d)
    big += l2 * np.kron(_mass(ell, closed, n), np.eye(d))
    # the first-order part's forces those of curvelib.elastic (unscaled), the mass term's by hand
    force = _transpose_difference(edge_forces(e, w, ell, a, b), closed)
    ends = np.arange(edges), (np.arange(edges) + 1) % n
    q = (np.einsum("id,id->i", u[ends[0]], u[ends[0]]) + np.einsum("id,id->i", u[ends[0]], u[ends[1]])
         + np.einsum("id,id->i", u[ends[1]], u[ends[1]])) / 3
    force += _transpose_difference(0.5 * l2 * q[:, None] * v, closed)          # d/dc of (eps / 2) sum l_j q_j
    rate = np.einsum("id,id->i", v, w)                                           # d l_j / dt
    force -= l2 * (np.kron(_mass(rate, closed, n), np.eye(d)) @ u.ravel()).reshape(n, d)
    return np.linalg.solve(big, force.ravel()).reshape(n, d)


def deviation(c, u, a, b, *, closed=True, scale_invariant=True, flat=0.0, l2=0.0, cuts=CUTS, T=1.0, samples=21,
              rtol=1e-11, atol=1e-13) -> Deviation:
    """Integrate the geodesic of the subdivided polygon (module docstring) for ``T`` and measure its deviation at
    ``samples`` times; ``l2 > 0`` (the zeroth-order control) needs ``scale_invariant=False`` and ``flat=0``."""
    fine_c, fine_u, coarse, shares = subdivided(c, u, cuts, closed)
    n, d = fine_c.shape
    if l2 and (scale_invariant or flat):
        raise ValueError("the L^2 control is for the unscaled metric without the flat term")

    def rhs(_t, y):
        x, v = y[:n * d].reshape(n, d), y[n * d:].reshape(n, d)
        acc = (_l2_acceleration(x, v, a, b, closed, l2) if l2
               else elastic_acceleration(x, v, a, b, closed, scale_invariant, flat))
        return np.concatenate([y[n * d:], acc.ravel()])

    times = np.linspace(0.0, T, samples)
    run = solve_ivp(rhs, (0.0, T), np.concatenate([fine_c.ravel(), fine_u.ravel()]), method="DOP853", t_eval=times,
                    rtol=rtol, atol=atol)
    if run.status != 0:
        raise RuntimeError(f"the geodesic of the subdivided polygon stopped: {run.message}")
    per_edge = len(shares)
    cut_rows = np.setdiff1d(np.arange(n), coarse)
    momentum, energies, positions = 0.0, [], []

    for y in run.y.T:
        x, v = y[:n * d].reshape(n, d), y[n * d:].reshape(n, d)
        start = coarse[:len(coarse) - (0 if closed else 1)]
        end = np.roll(coarse, -1)[:len(start)] if closed else coarse[1:]
        expected = np.concatenate([(1 - s) * x[start] + s * x[end] for s in shares[1:]])
        actual = np.concatenate([x[start + m] for m in range(1, per_edge)])
        length = np.linalg.norm(np.diff(np.vstack([x, x[:1]]) if closed else x, axis=0), axis=1).sum()
        positions.append(float(np.abs(actual - expected).max() / length))
        alpha = elastic_momentum(x, v, a, b, closed, scale_invariant, flat)
        momentum = np.nan if l2 else max(momentum, float(np.abs(alpha[cut_rows]).max() / np.abs(alpha[coarse]).max()))
        energy = elastic_metric_value(x, v, v, a, b, closed, scale_invariant, flat)
        if l2:
            ell = np.linalg.norm(np.diff(np.vstack([x, x[:1]]) if closed else x, axis=0), axis=1)
            energy += l2 * float(v.ravel() @ np.kron(_mass(ell, closed, n), np.eye(d)) @ v.ravel())
        energies.append(energy)
    return Deviation(max(positions), momentum, float(np.ptp(energies) / energies[0]), times, np.array(positions))
