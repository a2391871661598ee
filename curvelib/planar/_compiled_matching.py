r"""Compiled loops (numba) of the matching of two planar polygons (:mod:`curvelib.planar.matching`).

A matching is a monotone path in the rectangle :math:`[0, k_1] \times [\sigma, \sigma + k_2]` of edge
coordinates (``x`` along the ``k_1`` edges of the first polygon, ``y`` along the ``k_2`` edges of the
second, edge ``j`` of the second at ``j <= y mod k_2 < j + 1``); on the piece of a straight segment that
lies in the cell of edges ``(i, j)`` and advances by ``dx`` and ``dy`` there, the unit lifts ``A_i`` and
``B_j`` contribute :math:`\bar A_iB_j\sqrt{dx\,dy}` to their inner product (the square-root action of a
reparametrization, :mod:`curvelib.planar.matching`).  The best path that crosses the line ``x = i`` at
``y_i`` for each ``i`` crosses column ``i`` with :math:`dx_j \propto W_{ij}^2dy_j` (Cauchy-Schwarz), worth
:math:`\sqrt{Q_i(y_{i+1}) - Q_i(y_i)}` with :math:`Q_i(y) = \int_0^yW_{i\lfloor t\rfloor}^2dt`; so the matching is a
chain of ``k1 + 1`` numbers: :func:`band_columns` maximises over them on a grid (dynamic programming;
:func:`screen_starts` from every start), :func:`polish_columns` moves each to its exact best place between its neighbours, past corners too.

Each kernel has a reference computed by other means in :mod:`curvelib.verification.matching_reference`
(the tests compare them).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from .._compiled import _argsort

__all__ = ["cell_weights", "path_pieces", "best_angle", "path_value", "straight_angles", "column_sums", "column_value",
           "band_columns", "band_path", "screen_starts", "polish_columns", "column_path"]

_jit = numba.njit(cache=True, error_model="numpy", nogil=True)


@_jit
def cell_weights(A, B, rot, W):
    r"""``W[i, j] = |Re(rot conj(A_i) B_j)|`` for unit lifts ``A`` (``(k1,)``) and ``B`` (``(k2,)``), ``rot = e^{i alpha}``:
    the weight of a cell with its sign chosen (the lift of the second curve may change sign on any piece)."""
    for i in range(A.shape[0]):
        a = rot * A[i].conjugate()
        for j in range(B.shape[0]):
            W[i, j] = abs((a * B[j]).real)


@_jit
def path_pieces(x, y, k1, k2, tol):
    r"""The pieces of the polygonal path through ``(x[k], y[k])`` (edge coordinates, strictly increasing) cut by the
    cell boundaries: ``(x_ends, y_ends, i, j)``, the end of each piece and its cell (``i`` modulo ``k1``, ``j`` modulo ``k2``).

    Boundaries met within ``tol`` of each other (or of a point of the path) are merged into one cut, so no
    piece is shorter than ``tol`` in both coordinates.
    """
    count = x.shape[0] - 1
    cap = 4 * (count + int(x[-1] - x[0]) + int(y[-1] - y[0]) + 4)
    xs, ys = np.empty(cap), np.empty(cap)
    ii, jj = np.empty(cap, np.int64), np.empty(cap, np.int64)
    n = 0
    for k in range(count):
        x0, y0, x1, y1 = x[k], y[k], x[k + 1], y[k + 1]
        if not (x1 >= x0 and y1 >= y0):
            raise ValueError("a matching must be monotone: its points must not decrease")
        while True:
            if n + 1 >= cap:
                raise ValueError("a matching's path crosses more cells than its extent allows (not monotone?)")
            # the cell of the piece that starts at (x0, y0): the one it enters
            i = int(math.floor(x0 + tol))
            j = int(math.floor(y0 + tol))
            tx = (i + 1 - x0) / (x1 - x0)                      # the fractions of the segment to the next boundaries
            ty = (j + 1 - y0) / (y1 - y0)
            t = min(tx, ty)
            if t >= 1.0 - tol / max(x1 - x0, y1 - y0):
                xs[n], ys[n], ii[n], jj[n] = x1, y1, i % k1, j % k2
                n += 1
                break
            xe = i + 1.0 if tx <= ty + tol else x0 + t * (x1 - x0)
            ye = j + 1.0 if ty <= tx + tol else y0 + t * (y1 - y0)
            xs[n], ys[n], ii[n], jj[n] = xe, ye, i % k1, j % k2
            n += 1
            x0, y0 = xe, ye                                      # the rest of the segment, from the cut
    return xs[:n], ys[:n], ii[:n], jj[:n]


@_jit
def best_angle(z):
    r"""``(value, alpha)``: the maximum over :math:`\alpha` of :math:`\sum_c|\mathrm{Re}(e^{i\alpha}z_c)|` and where it is.

    It equals the maximum over signs of :math:`|\sum_cs_cz_c|`: with :math:`w_c = \pm z_c` in the right half-plane
    (:math:`\arg w_c = \theta_c \in (-\pi/2, \pi/2]`) all signs are ``+`` at :math:`\alpha = 0`, and as
    :math:`\alpha` grows to :math:`\pi` the sign of cell ``c`` turns at :math:`\pi/2 - \theta_c`; the patterns
    of the arcs between the turns are visited in that order (a sort and one pass), each sum's modulus the best
    value on its arc or below the best of another.
    """
    n = z.shape[0]
    w = np.empty(n, np.complex128)
    keys = np.empty(n)
    order = np.empty(n, np.int64)
    S = 0j
    for c in range(n):
        w[c] = z[c] if z[c].real > 0.0 or (z[c].real == 0.0 and z[c].imag >= 0.0) else -z[c]
        keys[c] = 0.5 * math.pi - math.atan2(w[c].imag, w[c].real)
        S += w[c]
    _argsort(keys, order)
    best = S
    for k in range(n):
        S -= 2.0 * w[order[k]]
        if abs(S) > abs(best):
            best = S
    return abs(best), -math.atan2(best.imag, best.real)


@_jit
def path_value(A, B, x, y, rotations):
    r"""``(value, angle)``: :math:`F_\alpha` of the path through ``(x[k], y[k])`` at the best angle (``rotations``) or at 0.

    The pieces of :func:`path_pieces`, each :math:`z = \bar A_iB_j\sqrt{dx\,dy}`; the best angle by :func:`best_angle`.
    """
    xe, ye, ii, jj = path_pieces(x, y, A.shape[0], B.shape[0], 1e-10)
    n = xe.shape[0]
    z = np.empty(n, np.complex128)
    x0, y0 = x[0], y[0]
    for c in range(n):
        z[c] = A[ii[c]].conjugate() * B[jj[c]] * math.sqrt(max(xe[c] - x0, 0.0) * max(ye[c] - y0, 0.0))
        x0, y0 = xe[c], ye[c]
    if rotations:
        return best_angle(z)
    total = 0.0
    for c in range(n):
        total += abs(z[c].real)
    return total, 0.0


@_jit
def straight_angles(A, B, r):
    r"""The best angle (:func:`path_value`) of the straight path from ``(0, s / r)`` to ``(k1, s / r + k2)`` for every
    start ``0 <= s < r k2`` (``(r k2,)``)."""
    k1, k2 = A.shape[0], B.shape[0]
    out = np.empty(r * k2)
    x = np.array([0.0, float(k1)])
    y = np.empty(2)
    for s in range(r * k2):
        y[0], y[1] = s / r, s / r + k2
        out[s] = path_value(A, B, x, y, True)[1]
    return out


@_jit
def column_sums(W, C):
    r"""``C[i, j] = \sum_{l < j}W_{il}^2`` (``(k1, k2 + 1)``) for the cell weights ``W`` (``(k1, k2)``): the column
    sums whose differences are the values of the columns (:func:`column_value`)."""
    for i in range(W.shape[0]):
        C[i, 0] = 0.0
        for j in range(W.shape[1]):
            C[i, j + 1] = C[i, j] + W[i, j] * W[i, j]


@_jit
def _q(C, i, y):
    r""":math:`Q_i(y) = \int_0^yW_i(\lfloor t\rfloor \bmod k_2)^2dt` (piecewise linear, increasing, any real ``y``)."""
    k2 = C.shape[1] - 1
    turns = math.floor(y / k2)
    rest = y - turns * k2
    j = min(int(rest), k2 - 1)
    return turns * C[i, k2] + C[i, j] + (rest - j) * (C[i, j + 1] - C[i, j])


@_jit
def column_value(C, y):
    r""":math:`F = \sum_i\sqrt{Q_i(y_{i+1}) - Q_i(y_i)}`: the value of the best path that crosses the line ``x = i`` at
    ``y[i]`` (``(k1 + 1,)``, non-decreasing) for every ``i``."""
    total = 0.0
    for i in range(y.shape[0] - 1):
        total += math.sqrt(max(_q(C, i, y[i + 1]) - _q(C, i, y[i]), 0.0))
    return total


@_jit
def _band_step(C, i, r, lo_a, hi_a, lo_b, hi_b, E, P, row, stack):
    r"""One column of :func:`band_columns`: ``E[i + 1, b2] = max_b E[i, b] + sqrt(Q_i(b2 / r) - Q_i(b / r))`` over
    ``lo_a <= b <= min(hi_a, b2)`` for every ``b2`` in ``[lo_b, hi_b]`` (``lo_a <= lo_b``), ``P`` the leftmost best ``b``.

    The term is :math:`f(R(b_2) - R(b))` with :math:`R` increasing and :math:`f = \sqrt{\cdot}` concave, so it has
    the quadrangle property :math:`w(b, b_2) + w(b', b_2') \ge w(b, b_2') + w(b', b_2)` for :math:`b < b'`,
    :math:`b_2 < b_2'` (the two middle differences against the two extreme ones, of equal sum); adding ``E[i, b]`` keeps
    it, so the leftmost best ``b`` does not decrease with ``b2``: divide and conquer over ``b2``, each middle ``b2``
    scanned only between the best ``b`` of its neighbours, ``O(w log w)`` for a band ``w`` wide instead of ``w^2``."""
    for b in range(lo_a, hi_b + 1):
        row[b] = _q(C, i, b / r)
    top = 0
    stack[0, 0], stack[0, 1], stack[0, 2], stack[0, 3] = lo_b, hi_b, lo_a, hi_a
    top = 1
    while top:
        top -= 1
        left, right, first, last = stack[top, 0], stack[top, 1], stack[top, 2], stack[top, 3]
        mid = (left + right) // 2
        best, where = -np.inf, first
        for b in range(first, min(last, mid) + 1):
            value = E[i, b] + math.sqrt(max(row[mid] - row[b], 0.0))
            if value > best:
                best, where = value, b
        E[i + 1, mid] = best
        P[i + 1, mid] = where
        if left < mid:
            stack[top, 0], stack[top, 1], stack[top, 2], stack[top, 3] = left, mid - 1, first, where
            top += 1
        if mid < right:
            stack[top, 0], stack[top, 1], stack[top, 2], stack[top, 3] = mid + 1, right, where, last
            top += 1


@_jit
def band_columns(C, r, lo, hi, E, P):
    r"""The best path whose crossing of the line ``x = i`` is a point ``b / r`` of the grid of spacing ``1 / r`` with
    ``lo[i] <= b <= hi[i]`` (``(k1 + 1,)`` each, non-decreasing, ``lo[i] <= hi[i]``; the start ``lo[0] = hi[0]``, the end
    ``lo[k1] = hi[k1]``; ``b`` an absolute grid index, ``y = b / r`` may run past ``k2``): fills ``E`` and ``P``
    (``(k1 + 1, m)``, ``m > hi[k1]``: the best value to each point of the band, its predecessor on the line before),
    returns the best value (:func:`column_value` of the path).  The values are those of the plain programme over every
    pair of grid points (the tests compare them); each column by :func:`_band_step`."""
    k1 = C.shape[0]
    row = np.empty(E.shape[1])
    stack = np.empty((2 * E.shape[1] + 8, 4), np.int64)
    E[0, lo[0]] = 0.0
    for i in range(k1):
        _band_step(C, i, r, lo[i], hi[i], max(lo[i + 1], lo[i]), hi[i + 1], E, P, row, stack)
    return E[k1, lo[k1]]


@_jit
def band_path(P, lo, r):
    """The crossings ``y`` (``(k1 + 1,)``, grid indices over ``r``) of the best path of :func:`band_columns`, traced from
    its end ``lo[k1]``; ``out`` the same as grid indices."""
    k1 = P.shape[0] - 1
    b = lo[k1]
    out = np.empty(k1 + 1, np.int64)
    for i in range(k1, -1, -1):
        out[i] = b
        if i:
            b = P[i, b]
    return out


@_jit
def screen_starts(C, r, first, last, turn, near, width):
    r"""The value of the best grid path (:func:`band_columns`, ``r`` points per edge) from every start ``s / r``,
    ``first <= s <= last`` (``0 <= last - first < turn``), to ``(s + turn) / r`` (closed curves, ``turn = r k2`` grid
    points round the second polygon): ``(values, crossings)``, ``(last - first + 1,)`` and ``(last - first + 1, k1 + 1)``,
    the crossings as grid indices.

    Best paths from two starts need not cross: if they do, the pointwise lower and upper of the two are paths from
    the same starts worth as much together (the quadrangle property of :func:`_band_step`, column by column), so the
    lower is best for the lower start and the upper for the upper one.  So the path from a start between two others
    is sought in the band between theirs (Maes' divide and conquer over the starts of a cyclic matching: the bands
    of one level tile the band of the two outer starts), about ``log2(last - first)`` programmes on that band.  The
    outer paths: the first within ``width`` grid points of the path ``near`` (``(k1 + 1,)``; ``width >= turn`` for
    no limit), the last between the first and the first shifted by ``last - first + 2 width`` (at most a turn), the
    only places where the values may fall short of the plain programme's (a heuristic that the caller chooses).
    """
    k1 = C.shape[0]
    M = turn
    count = last - first + 1
    E = np.empty((k1 + 1, last + M + 1))
    P = np.zeros((k1 + 1, last + M + 1), np.int64)
    paths = np.empty((count, k1 + 1), np.int64)
    values = np.empty(count)
    lo = np.empty(k1 + 1, np.int64)
    hi = np.empty(k1 + 1, np.int64)
    for i in range(k1 + 1):
        lo[i] = min(max(near[i] - width, first), first + M)
        hi[i] = max(min(near[i] + width, first + M), first)
    lo[0], hi[0], lo[k1], hi[k1] = first, first, first + M, first + M
    values[0] = band_columns(C, r, lo, hi, E, P)
    paths[0] = band_path(P, lo, r)
    if count == 1:
        return values, paths
    for i in range(k1 + 1):                                    # the last: between the first path and its shift
        lo[i] = max(paths[0, i], last)
        hi[i] = min(paths[0, i] + min(M, last - first + 2 * width), last + M)
    lo[0], hi[0], lo[k1], hi[k1] = last, last, last + M, last + M
    values[count - 1] = band_columns(C, r, lo, hi, E, P)
    paths[count - 1] = band_path(P, lo, r)
    stack = np.empty((count + 2, 2), np.int64)
    stack[0, 0], stack[0, 1] = 0, count - 1
    top = 1
    while top:
        top -= 1
        below, above = stack[top, 0], stack[top, 1]
        if above - below < 2:
            continue
        k = (below + above) // 2
        s = first + k
        for i in range(k1 + 1):
            lo[i] = max(paths[below, i], s)
            hi[i] = min(paths[above, i], s + M)
        lo[0], hi[0], lo[k1], hi[k1] = s, s, s + M, s + M
        values[k] = band_columns(C, r, lo, hi, E, P)
        paths[k] = band_path(P, lo, r)
        stack[top, 0], stack[top, 1] = below, k
        stack[top + 1, 0], stack[top + 1, 1] = k, above
        top += 2
    return values, paths


@_jit
def _best_crossing(C, i, y_before, y_after, prev, low):
    r"""The ``y`` in ``[low, y_after]`` that maximises :math:`\sqrt{Q_{prev}(y) - Q_{prev}(y_{before})} +
    \sqrt{Q_i(y_{after}) - Q_i(y)}`: on each piece between integers both are square roots of linear functions
    (concave), whose maximum is explicit."""
    best_y, best = low, -1.0
    qb = _q(C, prev, y_before)
    qa = _q(C, i, y_after)
    u = low
    qpu, qiu = _q(C, prev, u), _q(C, i, u)                  # Q_prev and Q_i at u, carried from piece to piece
    while True:
        v = min(math.floor(u) + 1.0, y_after)
        qpv, qiv = _q(C, prev, v), _q(C, i, v)
        A = max(qpu - qb, 0.0)
        B = max(qa - qiu, 0.0)
        length = v - u
        p = max(qpv - qpu, 0.0) / length if length > 0.0 else 0.0
        q = max(qiv - qiu, 0.0) / length if length > 0.0 else 0.0
        if p > 0.0 and q > 0.0:
            t = (p * p * B - q * q * A) / (p * q * (p + q))
            t = min(max(t, 0.0), length)
        elif p > 0.0:
            t = length
        else:
            t = 0.0
        value = math.sqrt(max(A + p * t, 0.0)) + math.sqrt(max(B - q * t, 0.0))
        if value > best:
            best, best_y = value, u + t
        if v >= y_after:
            break
        u, qpu, qiu = v, qpv, qiv
    return best_y


@_jit
def polish_columns(C, y, closed, sweeps, tol, omega):
    r"""Coordinate ascent on the crossings ``y`` (``(k1 + 1,)``) of :func:`column_value`: each in turn moved to its best
    place between its neighbours (:func:`_best_crossing`, exact), over-relaxed by ``omega`` (the move times
    ``omega``, kept between the neighbours) until a sweep lowers the value, plainly from then on; a closed path's
    first crossing moves too (the last one ``k2`` above it).  Unlike an ascent through fixed cells, a crossing may
    move past a corner, so the cells of the path change.  Stops when a sweep raises the value by at most ``tol``
    times it; returns the sweeps done."""
    k1 = y.shape[0] - 1
    k2 = C.shape[1] - 1
    value = column_value(C, y)
    for sweep in range(sweeps):
        for i in range(0 if closed else 1, k1):
            old = y[i]
            if i == 0:
                low = y[k1 - 1] - k2
                new = _best_crossing(C, 0, low, y[1], k1 - 1, low)
                new = min(max(old + omega * (new - old), low), y[1])
                y[0], y[k1] = new, new + k2
            else:
                new = _best_crossing(C, i, y[i - 1], y[i + 1], i - 1, y[i - 1])
                y[i] = min(max(old + omega * (new - old), y[i - 1]), y[i + 1])
        new_value = column_value(C, y)
        if new_value < value:
            omega = 1.0                                          # over-relaxation overshot: plain ascent from here
        elif new_value - value <= tol * new_value:
            return sweep + 1
        value = new_value
    return sweeps


@_jit
def column_path(W, y, floor):
    r"""The points ``(x, y)`` (``(K + 1, 2)``) of the best path with crossings ``y`` of the lines ``x = i``: in column ``i``
    it crosses the lines ``y = j`` with :math:`dx_j \propto W_{ij}^2dy_j` (the Cauchy-Schwarz optimum, which makes the
    column's value :math:`\sqrt{Q_i(y_{i+1}) - Q_i(y_i)}`), each :math:`W_{ij}^2` raised to at least ``floor`` so that
    no piece is empty."""
    k1, k2 = W.shape
    cap = k1 + 2
    for i in range(k1):
        cap += int(y[i + 1] - y[i]) + 2
    out = np.empty((cap, 2))
    n = 0
    for i in range(k1):
        a, b = y[i], y[i + 1]
        total = 0.0
        u = a
        while u < b:
            v = min(math.floor(u) + 1.0, b)
            w = W[i, int(math.floor(u)) % k2]
            total += max(w * w, floor) * (v - u)
            u = v
        out[n, 0], out[n, 1] = float(i), a
        n += 1
        x = float(i)
        u = a
        while True:
            v = min(math.floor(u) + 1.0, b)
            if v >= b:
                break
            w = W[i, int(math.floor(u)) % k2]
            x = min(x + max(w * w, floor) * (v - u) / total, float(i + 1))   # rounding: never past the column
            out[n, 0], out[n, 1] = x, v
            n += 1
            u = v
    out[n, 0], out[n, 1] = float(k1), y[k1]
    n += 1
    return out[:n].copy()
