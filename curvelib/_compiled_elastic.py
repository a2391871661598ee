r"""The compiled geodesic acceleration of the elastic family (numba), beside its numpy reference
:func:`curvelib.elastic.elastic_acceleration_reference` (the tests compare them).

One pass over the edges for the length, the energy and the length's rate, one for each edge's right-hand side
with its inverse weight in closed form (:math:`M = \alpha_tP_v + \alpha_nP_v^\perp` with
:math:`\alpha_t = a^2/|e| + \kappa`, :math:`\alpha_n = b^2/|e| + \kappa`, so
:math:`M^{-1}r = (r\cdot v)v/\alpha_t + (r - (r\cdot v)v)/\alpha_n`) and the sums that fix the multiplier, one for
the running sum: O(n), no ``d x d`` matrix per edge.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["family_acceleration"]


@numba.njit(cache=True, error_model="numpy", nogil=True)
def family_acceleration(c, u, a, b, closed, scale_invariant, flat, out):
    """Fill ``out`` (``(n, d)``) with the acceleration of :mod:`curvelib.elastic` at ``c``, ``u`` (``(n, d)`` each,
    C-ordered); returns the shortest edge length (for the caller's collapse check)."""
    n, d = c.shape
    m = n if closed else n - 1
    e = np.empty((m, d))
    w = np.empty((m, d))
    ell = np.empty(m)
    length, energy, rate, shortest = 0.0, 0.0, 0.0, np.inf
    for i in range(m):
        j = i + 1 if i + 1 < n else 0
        s, ew, ww = 0.0, 0.0, 0.0
        for k in range(d):
            e[i, k] = c[j, k] - c[i, k]
            w[i, k] = u[j, k] - u[i, k]
            s += e[i, k] * e[i, k]
            ew += e[i, k] * w[i, k]
            ww += w[i, k] * w[i, k]
        ell[i] = math.sqrt(s)
        shortest = min(shortest, ell[i])
        length += ell[i]
        rate += ew / ell[i]
        # 2 L_i = w^T M w = alpha_t (w.v)^2 + alpha_n (|w|^2 - (w.v)^2)
        wv2 = ew * ew / s
        energy += 0.5 * ((a * a / ell[i] + flat) * wv2 + (b * b / ell[i] + flat) * (ww - wv2))
    wdot = np.empty((m, d))
    A = np.zeros((d, d))
    R = np.zeros(d)
    k2 = a * a - b * b
    r = np.empty(d)
    for i in range(m):
        li = ell[i]
        l3, l5 = li * li * li, li * li * li * li * li
        ew, ww = 0.0, 0.0
        for k in range(d):
            ew += e[i, k] * w[i, k]
            ww += w[i, k] * w[i, k]
        at, an = a * a / li + flat, b * b / li + flat
        for k in range(d):
            dLde = -0.5 * b * b * ww / l3 * e[i, k] + k2 * (ew / l3 * w[i, k] - 1.5 * ew * ew / l5 * e[i, k])
            mdot = -b * b * ew / l3 * w[i, k] + k2 * (ew / l3 * w[i, k] + ww / l3 * e[i, k] - 3 * ew * ew / l5 * e[i, k])
            r[k] = dLde - mdot
        if scale_invariant:
            wv = ew / li
            for k in range(d):
                v = e[i, k] / li
                p = at * wv * v + an * (w[i, k] - wv * v)           # M w
                r[k] += rate / length * p - energy / length * v
        rv = 0.0
        for k in range(d):
            rv += r[k] * e[i, k] / li
        for k in range(d):
            v = e[i, k] / li
            wdot[i, k] = rv * v / at + (r[k] - rv * v) / an        # M^-1 r
            R[k] += wdot[i, k]
            for q in range(d):
                A[k, q] += (1.0 / at - 1.0 / an) * v * (e[i, q] / li) + (1.0 / an if k == q else 0.0)
    if closed:                                                   # the multiplier: sum of the edge accelerations 0
        lam = np.linalg.solve(A, -R)
        for i in range(m):
            lv = 0.0
            for k in range(d):
                lv += lam[k] * e[i, k] / ell[i]
            at, an = a * a / ell[i] + flat, b * b / ell[i] + flat
            for k in range(d):
                v = e[i, k] / ell[i]
                wdot[i, k] += lv * v / at + (lam[k] - lv * v) / an
    # the vertices: the running sum from vertex 0, then the translation section (mean; trapezoid if open)
    for k in range(d):
        out[0, k] = 0.0
    for i in range(1, n):
        for k in range(d):
            out[i, k] = out[i - 1, k] + wdot[i - 1, k]
    for k in range(d):
        mean = 0.0
        if closed:
            for i in range(n):
                mean += out[i, k]
            mean /= n
        else:
            for i in range(n):
                mean += out[i, k] * (0.5 if i == 0 or i == n - 1 else 1.0)
            mean /= n - 1
        for i in range(n):
            out[i, k] -= mean
    return shortest
