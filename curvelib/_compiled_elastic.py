r"""The compiled geodesic acceleration of the elastic family (numba), beside its numpy reference
:func:`curvelib.elastic.elastic_acceleration_reference` (the tests compare them).

Every vector of the edge equation is a combination of the edge :math:`e` and its velocity :math:`w`: with
:math:`k = a^2 - b^2`, :math:`\partial_eL - \dot Mw = (\tfrac32kh - (\tfrac12b^2 + k)|w|^2/|e|^3)\,e + b^2g\,w`
(:math:`g = e\cdot w/|e|^3`, :math:`h = (e\cdot w)^2/|e|^5`), the terms of the length's rate and of the energy add
multiples of :math:`e` and :math:`w`, and the inverse weight in closed form keeps that form
(:math:`M = \alpha_tP_v + \alpha_nP_v^\perp` with :math:`\alpha_t = a^2/|e| + \kappa`, :math:`\alpha_n = b^2/|e| + \kappa`,
so :math:`M^{-1}r = (r\cdot v)v/\alpha_t + (r - (r\cdot v)v)/\alpha_n`).  So each edge's acceleration is two numbers,
:math:`P_ie_i + Q_iw_i`, plus, for closed polygons, :math:`M_i^{-1}\lambda` with the one multiplier :math:`\lambda`
that closes the polygon.  Pass one: the lengths, the energy and the length's rate; pass two: ``P, Q`` and the sums that
fix :math:`\lambda`; pass three: the running sum and its mean.  O(n), no ``d x d`` matrix per edge.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ._compiled_geodesic import edge_dots

__all__ = ["family_acceleration"]


@numba.njit(cache=True, error_model="numpy", nogil=True, inline="always")
def _inverse_weights(li, a, b, flat):
    """``(1 / alpha_t, 1 / alpha_n)`` of an edge of length ``li``: ``li / (a^2 + kappa li)``, ``li / (b^2 + kappa li)``;
    without the control's flat term ``kappa`` two products (divisions cost several times more)."""
    if flat == 0.0:
        return li * (1.0 / (a * a)), li * (1.0 / (b * b))
    return li / (a * a + flat * li), li / (b * b + flat * li)


@numba.njit(cache=True, error_model="numpy", nogil=True)
def family_acceleration(c, u, a, b, closed, scale_invariant, flat, out, ell, P, Q):
    """Fill ``out`` (``(n, d)``) with the acceleration of :mod:`curvelib.elastic` at ``c``, ``u`` (``(n, d)`` each,
    C-ordered; ``out`` may be a view of any layout); returns the shortest edge length (for the caller's collapse
    check).  ``ell, P, Q`` (one entry per edge) are workspace: the caller allocates them, because memory allocated
    inside a compiled function is paged in afresh at every call (at n = 10^6 that doubled the time)."""
    n, d = c.shape
    m = ell.shape[0]
    length, energy, rate, shortest = 0.0, 0.0, 0.0, np.inf
    for i in range(m):
        s, ew, ww = edge_dots(c.T, u.T, i, i + 1 if i + 1 < n else 0)
        li = math.sqrt(s)
        ell[i] = li
        shortest = min(shortest, li)
        length += li
        inv = 1.0 / li
        rate += ew * inv
        # 2 L_i = w^T M w = alpha_t (w.v)^2 + alpha_n (|w|^2 - (w.v)^2)
        wv2 = ew * ew * inv * inv
        energy += 0.5 * ((a * a * inv + flat) * wv2 + (b * b * inv + flat) * (ww - wv2))
        P[i], Q[i] = ew, ww                                      # kept for the second pass
    if not shortest > 0.0:                                       # a collapsed edge: the caller says which
        out[:, :] = np.nan
        return shortest
    k2 = a * a - b * b
    # the multiplier of closed polygons: sum_i (P e + Q w + M_i^-1 lam) = 0, with M_i^-1 = tangential_i e e^T + I / alpha_n
    A, R = np.zeros((d, d)), np.zeros(d)
    for i in range(m):
        j = i + 1 if i + 1 < n else 0
        inv = 1.0 / ell[i]                                       # one division per edge, then products
        inv3 = inv * inv * inv
        ew, ww = P[i], Q[i]
        at, an = a * a * inv + flat, b * b * inv + flat
        inv_at, inv_an = _inverse_weights(ell[i], a, b, flat)
        g = ew * inv3                                            # (e.w) / |e|^3
        h = ew * ew * inv3 * inv * inv                           # (e.w)^2 / |e|^5
        re = 1.5 * k2 * h - (0.5 * b * b + k2) * ww * inv3       # dL/de - dM/dt w = re e + rw w
        rw = b * b * g
        if scale_invariant:
            # + rate / L M w - energy / L v, with M w = (alpha_t - alpha_n) (w.v) v + alpha_n w
            growth = rate / length                               # the length's relative rate of change
            re += growth * (at - an) * ew * inv * inv - energy / length * inv
            rw += growth * an
        rv = (re * ell[i] * ell[i] + rw * ew) * inv              # r.v
        P[i] = rv * inv * (inv_at - inv_an) + re * inv_an        # M^-1 r = P e + Q w
        Q[i] = rw * inv_an
    lam = np.zeros(d)
    if closed:
        # sums in scalars, one pass per entry: faster than accumulating a d x d array edge by edge
        for k in range(d):
            rk, ak = 0.0, 0.0
            for i in range(m):
                j = i + 1 if i + 1 < n else 0
                rk += P[i] * (c[j, k] - c[i, k]) + Q[i] * (u[j, k] - u[i, k])
                ak += _inverse_weights(ell[i], a, b, flat)[1]
            R[k] = rk
            A[k, k] = ak
            for q in range(k, d):
                aq = 0.0
                for i in range(m):
                    j = i + 1 if i + 1 < n else 0
                    inv_at, inv_an = _inverse_weights(ell[i], a, b, flat)
                    aq += (inv_at - inv_an) / (ell[i] * ell[i]) * (c[j, k] - c[i, k]) * (c[j, q] - c[i, q])
                A[k, q] += aq
                A[q, k] = A[k, q]
        lam = np.linalg.solve(A, -R)
        for i in range(m):                                       # M_i^-1 lam: its e part into P, its lam part below
            j = i + 1 if i + 1 < n else 0
            inv_at, inv_an = _inverse_weights(ell[i], a, b, flat)
            le = 0.0
            for k in range(d):
                le += lam[k] * (c[j, k] - c[i, k])
            inv = 1.0 / ell[i]
            P[i] += le * (inv_at - inv_an) * inv * inv
            ell[i] = inv_an                                      # from here on ell holds 1 / alpha_n
    # the vertices: the running sum from vertex 0, then the translation section (mean; trapezoid if open)
    for k in range(d):
        running, mean, lk = 0.0, 0.0, lam[k]
        for i in range(n - 1):
            out[i, k] = running
            running += P[i] * (c[i + 1, k] - c[i, k]) + Q[i] * (u[i + 1, k] - u[i, k])
            if closed:
                running += lk * ell[i]
            mean += running
        out[n - 1, k] = running
        mean = mean / n if closed else (mean - 0.5 * running) / (n - 1)
        for i in range(n):
            out[i, k] -= mean
    return shortest
