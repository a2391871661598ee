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
    C-ordered); returns the shortest edge length (for the caller's collapse check).  ``out`` holds the edge
    accelerations first, then their running sum in place."""
    n, d = c.shape
    m = n if closed else n - 1
    ell = np.empty(m)
    length, energy, rate, shortest = 0.0, 0.0, 0.0, np.inf
    for i in range(m):
        j = i + 1 if i + 1 < n else 0
        s, ew, ww = 0.0, 0.0, 0.0
        for k in range(d):
            ek, wk = c[j, k] - c[i, k], u[j, k] - u[i, k]
            s += ek * ek
            ew += ek * wk
            ww += wk * wk
        ell[i] = math.sqrt(s)
        shortest = min(shortest, ell[i])
        length += ell[i]
        inv = 1.0 / ell[i]
        rate += ew * inv
        # 2 L_i = w^T M w = alpha_t (w.v)^2 + alpha_n (|w|^2 - (w.v)^2)
        wv2 = ew * ew * inv * inv
        energy += 0.5 * ((a * a * inv + flat) * wv2 + (b * b * inv + flat) * (ww - wv2))
    if not shortest > 0.0:                                       # a collapsed edge: the caller says which
        out[:, :] = np.nan
        return shortest
    A = np.zeros((d, d))
    R = np.zeros(d)
    k2 = a * a - b * b
    e, w, r, v = np.empty(d), np.empty(d), np.empty(d), np.empty(d)
    for i in range(m):
        j = i + 1 if i + 1 < n else 0
        inv = 1.0 / ell[i]                                       # reciprocals: one division per edge and factor
        inv3 = inv * inv * inv
        ew, ww = 0.0, 0.0
        for k in range(d):
            e[k], w[k] = c[j, k] - c[i, k], u[j, k] - u[i, k]
            ew += e[k] * w[k]
            ww += w[k] * w[k]
            v[k] = e[k] * inv
        at, an = a * a * inv + flat, b * b * inv + flat
        inv_at, inv_an = 1.0 / at, 1.0 / an
        g = ew * inv3                                            # (e.w) / |e|^3
        h = ew * ew * inv3 * inv * inv                           # (e.w)^2 / |e|^5
        for k in range(d):
            dLde = -0.5 * b * b * ww * inv3 * e[k] + k2 * (g * w[k] - 1.5 * h * e[k])
            mdot = -b * b * g * w[k] + k2 * (g * w[k] + ww * inv3 * e[k] - 3.0 * h * e[k])
            r[k] = dLde - mdot
        if scale_invariant:
            wv = ew * inv
            for k in range(d):
                p = at * wv * v[k] + an * (w[k] - wv * v[k])     # M w
                r[k] += rate / length * p - energy / length * v[k]
        rv = 0.0
        for k in range(d):
            rv += r[k] * v[k]
        for k in range(d):
            out[i, k] = rv * v[k] * inv_at + (r[k] - rv * v[k]) * inv_an      # M^-1 r
            R[k] += out[i, k]
            for q in range(d):
                A[k, q] += (inv_at - inv_an) * v[k] * v[q]
            A[k, k] += inv_an
    if closed:                                                   # the multiplier: sum of the edge accelerations 0
        lam = np.linalg.solve(A, -R)
        for i in range(m):
            j = i + 1 if i + 1 < n else 0
            inv = 1.0 / ell[i]
            lv = 0.0
            for k in range(d):
                v[k] = (c[j, k] - c[i, k]) * inv
                lv += lam[k] * v[k]
            inv_at, inv_an = 1.0 / (a * a * inv + flat), 1.0 / (b * b * inv + flat)
            for k in range(d):
                out[i, k] += lv * v[k] * inv_at + (lam[k] - lv * v[k]) * inv_an
    # the vertices: the running sum from vertex 0 (in place), then the translation section (mean; trapezoid if open)
    for k in range(d):
        running = 0.0
        for i in range(n):
            edge = out[i, k] if i < m else 0.0
            out[i, k] = running
            running += edge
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
