r"""The compiled right-hand side of Theorem 4.8 (numba): a few passes over the edges instead of some thirty numpy calls.

.. math::

    c_{tt} &= G_c(c, u)\,u - \tfrac12 G_c(u, u)\,c \\
           &\quad + D_s^{-1}\pi_0\,m,

.. math::

    m^i = \frac{\langle e^i, \delta u^i\rangle\,\delta u^i - \frac12|\delta u^i|^2 e^i}{(\ell^i)^2}

(``m`` is the argument of :math:`D_s^{-1}\pi_0` times :math:`\ell^i`).  Pass one: the edge lengths and the two
metric sums; then per coordinate: :math:`\sum_i m^i` (which :math:`\pi_0` removes in proportion to the lengths), the
running sum :math:`D_s^{-1}` with its :math:`d\theta`-mean, and the mean removed with the two tangential terms added.
Memory is the caller's (``acc`` and the workspace): allocated inside, it would be paged in afresh at every call.

Arrays are coordinate-major, ``(d, n)``, as inside :func:`curvelib.shoot`.  One source serves float64 and
complex128 (the complex-step derivatives of :mod:`curvelib.shooting`: every operation, the square root of the squared
edge lengths included, is analytic; numba compiles and caches one specialisation per dtype).  Checked against the
Euler-Lagrange equation by finite differences (``tests/test_geodesic.py``), against the numpy transcription of the
elastic family at a = b = 1 (``tests/test_elastic.py``) and by the ledger's row of Theorem 4.8.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["theorem48_acceleration", "edge_dots"]


@numba.njit(cache=True, error_model="numpy", nogil=True, inline="always")
def edge_dots(c, u, i, j):
    """``(|e|^2, <e, w>, |w|^2)`` of the edge from vertex ``i`` to vertex ``j`` of ``c`` and of its velocity ``w`` in ``u``
    (coordinate-major ``(d, n)``; a vertex-major array enters as its transpose)."""
    s, p, q = 0.0 * c[0, i], 0.0 * c[0, i], 0.0 * c[0, i]
    for k in range(c.shape[0]):
        ek, wk = c[k, j] - c[k, i], u[k, j] - u[k, i]
        s += ek * ek
        p += ek * wk
        q += wk * wk
    return s, p, q


@numba.njit(cache=True, error_model="numpy", nogil=True)
def theorem48_acceleration(c, u, closed, acc, ell, ed, dd):
    """Fill ``acc`` (``(d, n)``) with Theorem 4.8's acceleration at the mean-zero ``c, u`` (``(d, n)``: C-ordered
    inside :func:`curvelib.shoot`, transposed views of ``(n, d)`` arrays in :func:`curvelib.geodesic_acceleration`)
    and ``ell`` with the edge lengths; ``ed, dd`` (one entry per edge, like ``ell``) are workspace.  Closed polygons
    have ``n`` edges (the last from vertex ``n - 1`` to vertex 0), open ones ``n - 1`` (Remark 4.4: no
    :math:`\\pi_0`, the trapezoid-weighted mean)."""
    d, n = c.shape
    ne = ell.shape[0]
    length, g_cu, g_uu = 0.0, 0.0, 0.0                # numba widens these to complex for complex input
    for i in range(ne):
        s, p, q = edge_dots(c, u, i, i + 1 if i + 1 < n else 0)
        li = np.sqrt(s)
        ell[i] = li
        length += li
        inv = 1.0 / li
        g_cu += p * inv
        g_uu += q * inv
        ed[i] = p * inv * inv                         # m^i = ed_i du^i + dd_i e^i
        dd[i] = -0.5 * q * inv * inv
    g_cu /= length                                    # G_c(c, u)
    g_uu /= length                                    # G_c(u, u)
    for k in range(d):
        ck, uk, ak = c[k], u[k], acc[k]
        share = 0.0 * length                          # pi_0: subtract ell^i sum(m) / L (closed polygons only)
        if closed:
            for i in range(ne):
                j = i + 1 if i + 1 < n else 0
                share += ed[i] * (uk[j] - uk[i]) + dd[i] * (ck[j] - ck[i])
            share /= length
        running, mean = 0.0 * share, 0.0 * share
        for i in range(n - 1):                        # D_s^-1: vertex i gets the sum over the edges j < i
            edge = ed[i] * (uk[i + 1] - uk[i]) + dd[i] * (ck[i + 1] - ck[i]) - ell[i] * share
            ak[i] = running
            running += edge
            mean += running
        ak[n - 1] = running
        # the dtheta-mean of the vertices (vertex 0 holds 0): all equal if closed, trapezoid weights if open
        mean = mean / n if closed else (mean - 0.5 * running) / (n - 1)
        for i in range(n):
            ak[i] = ak[i] - mean + g_cu * uk[i] - 0.5 * g_uu * ck[i]
