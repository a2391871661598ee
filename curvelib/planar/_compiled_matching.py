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
:func:`screen_runs` from every start), :func:`polish_columns` moves each to its exact best place between its neighbours, past corners too.

Each kernel has a reference computed by other means in :mod:`curvelib.verification.matching_reference`
(the tests compare them).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from .._compiled import _argsort

__all__ = ["cell_weights", "path_pieces", "best_angle", "path_value", "straight_angles", "column_sums", "column_value",
           "band_columns", "band_path", "screen_runs", "screen_share", "polish_columns", "column_path",
           "crossings_matching", "follow", "polish_starts", "weights_at", "points_at", "distinct_best"]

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
def _bucket_argsort(keys, order, span, first, place):
    """Write into ``order`` the permutation that sorts ``keys`` (``(n,)``, in ``[0, span)``; ``first`` ``(n + 1,)`` and
    ``place`` ``(n,)`` workspace): one bucket per key, each bucket's few keys sorted by insertion (stable), O(n) for
    spread keys against the heapsort's O(n log n) (the straight paths' keys are spread over ``[0, pi)``)."""
    n = keys.shape[0]
    scale = n / span
    for b in range(n + 1):
        first[b] = 0
    for c in range(n):
        first[min(max(int(keys[c] * scale), 0), n - 1) + 1] += 1
    for b in range(n):
        first[b + 1] += first[b]
        place[b] = first[b]
    for c in range(n):
        b = min(max(int(keys[c] * scale), 0), n - 1)
        order[place[b]] = c
        place[b] += 1
    for b in range(n):
        for m in range(first[b] + 1, first[b + 1]):
            c = order[m]
            key = keys[c]
            k = m - 1
            while k >= first[b] and keys[order[k]] > key:
                order[k + 1] = order[k]
                k -= 1
            order[k + 1] = c


@_jit
def straight_angles(A, B, r, low, high):
    r"""The best angle (:func:`path_value`) of the straight path from ``(0, s / r)`` to ``(k1, s / r + k2)`` for every
    start ``low <= s < high`` (``(high - low,)``; all of them: ``0`` and ``r k2``).

    The same pieces and the same sweep over the turning signs as :func:`path_value` with :func:`best_angle`, with
    what does not depend on the start done once: the arguments of :math:`\bar A_iB_j` are differences of the
    lifts' arguments, and a straight path's pieces are the merged cuts of two arithmetic progressions (at
    :math:`t = i/k_1` and :math:`t = (j - y_0)/k_2`), each piece worth :math:`\sqrt{k_1k_2}\,\Delta t`."""
    k1, k2 = A.shape[0], B.shape[0]
    out = np.empty(high - low)
    arg_a = np.empty(k1)
    arg_b = np.empty(k2)
    for i in range(k1):
        arg_a[i] = math.atan2(A[i].imag, A[i].real)
    for j in range(k2):
        arg_b[j] = math.atan2(B[j].imag, B[j].real)
    cap = k1 + k2 + 2
    w = np.empty(cap, np.complex128)
    keys = np.empty(cap)
    order = np.empty(cap, np.int64)
    first, place = np.empty(cap + 1, np.int64), np.empty(cap, np.int64)
    scale = math.sqrt(k1 * k2)                                    # sqrt(dx dy) = sqrt(k1 k2) dt on the straight path
    for s in range(low, high):
        y0 = s / r
        n = 0
        t0 = 0.0
        i_next, j_next = 1, int(math.floor(y0 + 1e-10)) + 1       # the next x- and y-lines that the path meets
        while t0 < 1.0:
            tx = i_next / k1
            ty = (j_next - y0) / k2
            t1 = min(tx, ty, 1.0)
            if t1 - t0 > 1e-12:
                tm = 0.5 * (t0 + t1)
                i = min(int(math.floor(tm * k1)), k1 - 1)
                j = int(math.floor(y0 + tm * k2)) % k2
                z = A[i].conjugate() * B[j] * (scale * (t1 - t0))
                delta = arg_b[j] - arg_a[i]                       # arg z, folded to (-pi/2, pi/2] with z's sign
                while delta > 0.5 * math.pi:
                    delta -= math.pi
                    z = -z
                while delta <= -0.5 * math.pi:
                    delta += math.pi
                    z = -z
                w[n] = z
                keys[n] = 0.5 * math.pi - delta
                n += 1
            if tx <= t1:
                i_next += 1
            if ty <= t1:
                j_next += 1
            t0 = t1
        # best_angle's sweep, its order by buckets (the keys of about k1 + k2 pieces spread over [0, pi)), comparing
        # squared moduli (no square root per turn): only the angle's bin is used here, while best_angle's values
        # enter every matching and keep its comparisons of moduli
        _bucket_argsort(keys[:n], order[:n], math.pi, first, place)
        S = 0j
        for c in range(n):
            S += w[c]
        best, largest = S, S.real * S.real + S.imag * S.imag
        for k in range(n):
            S -= 2.0 * w[order[k]]
            if S.real * S.real + S.imag * S.imag > largest:
                best, largest = S, S.real * S.real + S.imag * S.imag
        out[s - low] = -math.atan2(best.imag, best.real)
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
    # the turn: by comparison in the first two (where the paths run), else by division (the same integer: the
    # quotient is correctly rounded, so it is below 1 for y below k2 and below 2 below 2 k2)
    if 0.0 <= y < k2:
        turns = 0.0
    elif k2 <= y < 2 * k2:
        turns = 1.0
    else:
        turns = math.floor(y / k2)
    rest = y - turns * k2
    j = min(int(rest), k2 - 1)
    return turns * C[i, k2] + C[i, j] + (rest - j) * (C[i, j + 1] - C[i, j])


@_jit
def _q_corner(C, i, t):
    r""":func:`_q` at the integer ``t`` (a corner of the grid of cells): the same number without the division and the
    interpolation (whose weight is 0 there)."""
    k2 = C.shape[1] - 1
    turns = t // k2
    return turns * C[i, k2] + C[i, t - turns * k2]


@_jit
def column_value(C, y):
    r""":math:`F = \sum_i\sqrt{Q_i(y_{i+1}) - Q_i(y_i)}`: the value of the best path that crosses the line ``x = i`` at
    ``y[i]`` (``(k1 + 1,)``, non-decreasing) for every ``i``."""
    total = 0.0
    for i in range(y.shape[0] - 1):
        total += math.sqrt(max(_q(C, i, y[i + 1]) - _q(C, i, y[i]), 0.0))
    return total


#: Steps that shrink by less (their ratio at least this) are taken for a creep, not a geometric convergence
#: (:func:`_extrapolated`).
CREEP = 0.95

#: Points of a column that :func:`_band_step` scans directly instead of dividing further.
NARROW = 4


@_jit
def _band_step(C, r, Qg, filled, i, lo_a, hi_a, lo_b, hi_b, E, P, values, stack):
    r"""One column of :func:`band_columns`: ``E[i + 1, b2] = max_b E[i, b] + sqrt(Q_i(b2 / r) - Q_i(b / r))`` over
    ``lo_a <= b <= min(hi_a, b2)`` for every ``b2`` in ``[lo_b, hi_b]`` (``lo_a <= lo_b``), ``P`` the leftmost best ``b``.

    The term is :math:`f(R(b_2) - R(b))` with :math:`R` increasing and :math:`f = \sqrt{\cdot}` concave, so it has
    the quadrangle property :math:`w(b, b_2) + w(b', b_2') \ge w(b, b_2') + w(b', b_2)` for :math:`b < b'`,
    :math:`b_2 < b_2'` (the two middle differences against the two extreme ones, of equal sum); adding ``E[i, b]`` keeps
    it, so the leftmost best ``b`` does not decrease with ``b2``: divide and conquer over ``b2``, each middle ``b2``
    scanned only between the best ``b`` of its neighbours, ``O(w log w)`` for a band ``w`` wide instead of ``w^2``.
    ``Qg[i, b]`` holds :math:`Q_i(b / r)` for ``filled[i, 0] <= b <= filled[i, 1]``, extended here to the band (the
    programmes of one screening share it: each column's values computed once, not once per programme)."""
    row = Qg[i]
    if filled[i, 0] > filled[i, 1]:
        filled[i, 0], filled[i, 1] = lo_a, lo_a - 1
    for b in range(lo_a, filled[i, 0]):
        row[b] = _q(C, i, b / r)
    for b in range(filled[i, 1] + 1, hi_b + 1):
        row[b] = _q(C, i, b / r)
    filled[i, 0], filled[i, 1] = min(filled[i, 0], lo_a), max(filled[i, 1], hi_b)
    stack[0, 0], stack[0, 1], stack[0, 2], stack[0, 3] = lo_b, hi_b, lo_a, hi_a
    top = 1
    while top:
        top -= 1
        left, right, first, last = stack[top, 0], stack[top, 1], stack[top, 2], stack[top, 3]
        if right - left < NARROW:
            # a few points left: each scanned over all of its candidates (the same best, the leftmost: the
            # neighbours' bound only skips candidates that cannot win), cheaper than dividing further
            for mid in range(left, right + 1):
                top_q = row[mid]
                best, where = -np.inf, first
                for b in range(first, min(last, mid) + 1):
                    value = E[i, b] + math.sqrt(max(top_q - row[b], 0.0))
                    if value > best:
                        best, where = value, b
                E[i + 1, mid] = best
                P[i + 1, mid] = where
            continue
        mid = (left + right) // 2
        end = min(last, mid) + 1
        top_q = row[mid]
        for b in range(first, end):                               # the candidates' values first: a loop that
            values[b] = E[i, b] + math.sqrt(max(top_q - row[b], 0.0))   # compiles to vector square roots
        best, where = -np.inf, first
        for b in range(first, end):
            if values[b] > best:
                best, where = values[b], b
        E[i + 1, mid] = best
        P[i + 1, mid] = where
        if left < mid:
            stack[top, 0], stack[top, 1], stack[top, 2], stack[top, 3] = left, mid - 1, first, where
            top += 1
        if mid < right:
            stack[top, 0], stack[top, 1], stack[top, 2], stack[top, 3] = mid + 1, right, where, last
            top += 1


@_jit
def _grid_values(count, k1, m):
    """Room for :math:`Q_i(b / r)` of ``count`` weightings at ``m`` grid points per column: ``(Qg, filled)``,
    ``(count, k1, m)`` and ``(count, k1, 2)``, none computed yet (:func:`_band_step`)."""
    filled = np.empty((count, k1, 2), np.int64)
    filled[:, :, 0], filled[:, :, 1] = 1, 0
    return np.empty((count, k1, m)), filled


@_jit
def _band_programme(C, r, Qg, filled, lo, hi, E, P, values, stack):
    """:func:`band_columns` with the grid values ``Qg`` that ``filled`` says are computed (:func:`_band_step`;
    ``values``, ``stack``: workspace)."""
    k1 = C.shape[0]
    E[0, lo[0]] = 0.0
    for i in range(k1):
        _band_step(C, r, Qg, filled, i, lo[i], hi[i], max(lo[i + 1], lo[i]), hi[i + 1], E, P, values, stack)
    return E[k1, lo[k1]]


@_jit
def band_columns(C, r, lo, hi, E, P):
    r"""The best path whose crossing of the line ``x = i`` is a point ``b / r`` of the grid of spacing ``1 / r`` with
    ``lo[i] <= b <= hi[i]`` (``(k1 + 1,)`` each, non-decreasing, ``lo[i] <= hi[i]``; the start ``lo[0] = hi[0]``, the end
    ``lo[k1] = hi[k1]``; ``b`` an absolute grid index, ``y = b / r`` may run past ``k2``): fills ``E`` and ``P``
    (``(k1 + 1, m)``, ``m > hi[k1]``: the best value to each point of the band, its predecessor on the line before),
    returns the best value (:func:`column_value` of the path).  The values are those of the plain programme over every
    pair of grid points (the tests compare them); each column by :func:`_band_step`."""
    Qg, filled = _grid_values(1, C.shape[0], E.shape[1])
    return _band_programme(C, r, Qg[0], filled[0], lo, hi, E, P, np.empty(E.shape[1]),
                           np.empty((2 * E.shape[1] + 8, 4), np.int64))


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
def _divide_starts(C, r, Qg, filled, below, above, M, paths, values, lo, hi, E, P, work, band_stack, stack):
    r"""The best grid paths from the starts strictly between ``below`` and ``above`` (grid indices, ``above - below <=
    M``, ``M`` a turn) into ``paths[s]`` and ``values[s]``, given ``paths[below]`` and ``paths[above]``.

    Best paths from two starts need not cross: if they do, the pointwise lower and upper of the two are paths from
    the same starts worth as much together (the quadrangle property of :func:`_band_step`, column by column), so the
    lower is best for the lower start and the upper for the upper one.  So the path from a start between two others
    is sought in the band between theirs (Maes' divide and conquer over the starts of a cyclic matching: the bands
    of one level tile the band of the two outer starts), about ``log2(above - below)`` programmes on that band."""
    k1 = C.shape[0]
    stack[0, 0], stack[0, 1] = below, above
    top = 1
    while top:
        top -= 1
        low_start, high_start = stack[top, 0], stack[top, 1]
        if high_start - low_start < 2:
            continue
        s = (low_start + high_start) // 2
        for i in range(k1 + 1):
            lo[i] = max(paths[low_start, i], s)
            hi[i] = max(min(paths[high_start, i], s + M), lo[i])
        lo[0], hi[0], lo[k1], hi[k1] = s, s, s + M, s + M
        values[s] = _band_programme(C, r, Qg, filled, lo, hi, E, P, work, band_stack)
        paths[s] = band_path(P, lo, r)
        stack[top, 0], stack[top, 1] = low_start, s
        stack[top + 1, 0], stack[top + 1, 1] = s, high_start
        top += 2


@_jit
def screen_runs(A, B, r, bins, rotations, band, part, parts):
    r"""The best grid paths (:func:`band_columns`, ``r`` points per edge, closed curves) for unit lifts ``A``
    (``(k1,)``) and ``B`` (``(k2,)``) from the starts of share ``part`` of ``parts`` (1 or 2) of the starts: ``(values,
    paths, low, high)``, ``(r k2,)`` and ``(r k2, k1 + 1)``, filled for the starts ``low <= s < high``, the path from
    start ``s / r`` to ``s / r + k2`` as its crossings (grid indices).  The starts ``0 <= s < r k2`` fall into runs of one
    bin ``bins[s]`` (``(r k2,)``), each run screened at the weights of its bin's rotation ``rotations[bins[s]]``
    (:func:`cell_weights`, computed once per bin, as are the grid values of their columns).  With two shares the
    first holds the first half of the starts (``low = r k2 part // parts <= s < high``), the second the rest, each
    screened alone (the shares of one screening in two threads, with the same numbers as one after the other), a
    share's first start beginning a run; a share reads ``bins`` at its own starts and at ``high`` (modulo a turn) only:

    1. each run's first path, by one programme: the share's first run's in the whole rectangle, each later one's
       within ``band`` grid points of the run before's first path, shifted by the starts' difference; and the first
       path of the next share (with two: at ``high``, or a turn on from the first share's) in the whole rectangle,
       as that share finds it, or with one share its own first path shifted by a turn;
    2. the rest of each run by :func:`_divide_starts` between its first path and the next run's.

    With one bin (one weight) every value is that of the plain programme from its start (Maes' divide and conquer
    between the first path and its shift by a turn).  With several, the band and the bounds from the next run's
    weights are the caller's heuristic (paths at neighbouring starts and angles lie close): one programme on a band
    per run, the rest narrow."""
    k1, k2 = A.shape[0], B.shape[0]
    M = r * k2
    low, high = M * part // parts, M * (part + 1) // parts         # the share's starts
    runs = np.empty(M + 1, np.int64)                              # each run's first start, then M
    count = 0
    own_first, own_last = -1, -1
    for s in range(M):
        if s == low:
            own_first = count
        if s == high:
            own_last = count
        if s == 0 or s == low or s == high or bins[s] != bins[s - 1]:   # a share's first start begins a run
            runs[count] = s
            count += 1
    runs[count] = M
    if own_last < 0:
        own_last = count
    values = np.full(M, -np.inf)
    paths = np.zeros((M + 1, k1 + 1), np.int64)                   # and the first run's first path, a turn on
    if low == high:
        return values, paths[:M], 0, 0
    W = np.empty((k1, k2))
    C = np.empty((rotations.shape[0], k1, k2 + 1))
    Qg, filled = _grid_values(rotations.shape[0], k1, 2 * M + 1)
    done = np.zeros(rotations.shape[0], np.bool_)
    E = np.empty((k1 + 1, 2 * M + 1))
    P = np.empty((k1 + 1, 2 * M + 1), np.int64)
    work, band_stack = np.empty(2 * M + 1), np.empty((4 * M + 10, 4), np.int64)
    lo = np.empty(k1 + 1, np.int64)
    hi = np.empty(k1 + 1, np.int64)
    for k in range(own_first, own_last + 1):
        if k == count and own_first == 0:                         # one share: its own first path, a turn on
            paths[M] = paths[0] + M
            break
        first = runs[k] % M
        b = bins[first]
        if not done[b]:
            cell_weights(A, B, rotations[b], W)
            column_sums(W, C[b])
            done[b] = True
        for i in range(k1 + 1):
            if k == own_first or k == own_last:                   # a share's first path, and the next share's
                lo[i], hi[i] = first, first + M
            else:
                centre = paths[runs[k - 1], i] + first - runs[k - 1]
                lo[i] = min(max(centre - band, first), first + M)
                hi[i] = max(min(centre + band, first + M), first)
        lo[0], hi[0], lo[k1], hi[k1] = first, first, first + M, first + M
        value = _band_programme(C[b], r, Qg[b], filled[b], lo, hi, E, P, work, band_stack)
        path = band_path(P, lo, r)
        if k == count:                                            # the first run's first path, a turn on
            paths[M] = path + M
        else:
            paths[runs[k]] = path
            if k < own_last:
                values[runs[k]] = value
    stack = np.empty((M + 2, 2), np.int64)
    for k in range(own_first, own_last):
        b = bins[runs[k]]
        _divide_starts(C[b], r, Qg[b], filled[b], runs[k], runs[k + 1], M, paths, values, lo, hi, E, P, work,
                       band_stack, stack)
    return values, paths[:M], runs[own_first], runs[own_last]


@_jit
def screen_share(A, B, r, angles, rotations, band, part, parts, keep, sweeps):
    r"""Steps 1 and 2 of :mod:`curvelib.planar.matching` for share ``part`` of ``parts`` of the starts (closed curves):
    the bins of its starts (modulo ``rotations``: the best angle of the straight path from each, :func:`straight_angles`,
    in ``angles`` bins of ``[0, pi)``, each screened at its middle; else one bin at 0), their screening
    (:func:`screen_runs`, ``band``), the ``keep`` best starts more than half an edge apart (:func:`distinct_best`) and
    their polish (:func:`polish_starts`, ``sweeps``): its ``(values, found_angles, first_y, turn_x)``, ``(keep,)`` at most.
    One compiled call per share, so that the two shares run at once in two threads with nothing between them."""
    k2 = B.shape[0]
    M = r * k2
    low, high = M * part // parts, M * (part + 1) // parts
    bins = np.zeros(M, np.int64)
    turns = np.ones(angles if rotations else 1, np.complex128)
    width = math.pi / angles
    if rotations:
        for b in range(angles):
            turns[b] = complex(math.cos((b + 0.5) * width), math.sin((b + 0.5) * width))
        own = straight_angles(A, B, r, low, high)
        after = straight_angles(A, B, r, high % M, high % M + 1)           # the next share's first start's bin
        for s in range(low, high + 1):
            straight = (own[s - low] if s < high else after[0]) % math.pi
            bins[s % M] = int(math.floor(straight * (angles / math.pi))) % angles
    values, paths, _, _ = screen_runs(A, B, r, bins, turns, band, part, parts)
    kept = low + distinct_best(np.arange(low, high) / r, k2, values[low:high], keep)
    at = np.zeros(kept.shape[0])
    if rotations:
        for k in range(kept.shape[0]):
            at[k] = (bins[kept[k]] + 0.5) * width
    return polish_starts(A, B, paths[kept], at, r, rotations, sweeps)


@_jit
def _best_crossing(C, i, y_before, y_after, prev, low):
    r"""The ``y`` in ``[low, y_after]`` that maximises :math:`\sqrt{Q_{prev}(y) - Q_{prev}(y_{before})} +
    \sqrt{Q_i(y_{after}) - Q_i(y)}`: on each piece between integers both are square roots of linear functions
    (concave), whose maximum is explicit."""
    return _best_crossing_above(C, i, y_before, y_after, prev, low, _q(C, prev, y_before))


@_jit
def _best_crossing_above(C, i, y_before, y_after, prev, low, qb):
    """:func:`_best_crossing` given ``qb``, :math:`Q_{prev}(y_{before})` (which :func:`polish_columns` needs anyway)."""
    best_y, best = low, -1.0
    qa = _q(C, i, y_after)
    u = low
    qpu = qb if low == y_before else _q(C, prev, u)          # Q_prev and Q_i at u, carried from piece to piece
    qiu = _q(C, i, u)
    while True:
        corner = math.floor(u) + 1.0
        if corner < y_after:
            v = corner
            qpv, qiv = _q_corner(C, prev, int(corner)), _q_corner(C, i, int(corner))
        else:
            v = y_after
            qpv, qiv = _q(C, prev, v), qa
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
def polish_columns(C, y, closed, sweeps, tol, omega, extrapolate):
    r"""Coordinate ascent on the crossings ``y`` (``(k1 + 1,)``) of :func:`column_value`: each in turn moved to its best
    place between its neighbours (:func:`_best_crossing`, exact), over-relaxed by ``omega`` (the move times
    ``omega``, kept between the neighbours) until a sweep lowers the value, plainly from then on; a closed path's
    first crossing moves too (the last one ``k2`` above it).  Unlike an ascent through fixed cells, a crossing may
    move past a corner, so the cells of the path change.  Stops when a sweep raises the value by at most ``tol``
    times what it lacks of its bound 1 (Cauchy-Schwarz; near a perfect match the distance goes as the square root of
    that, so a share of the value itself would stop far short); returns the sweeps done.  Every ``extrapolate``
    sweeps, over-relaxed or plain (0: never), the crossings jump along the last two steps if that raises the value
    (:func:`_extrapolated`): a chain that converges slowly (``O(k1^2)`` plain sweeps) or creeps gets most of the way
    at once.  The same numbers as the plain ascent with those jumps
    (:func:`curvelib.verification.matching_reference.plain_polish`), with less work: a crossing that stayed put is
    not stepped again until a neighbour moves, and the value is summed during the sweep."""
    k1 = y.shape[0] - 1
    k2 = C.shape[1] - 1
    value = column_value(C, y)
    # a crossing whose best place was its own and whose neighbours have not moved since is skipped: its step
    # depends on them alone, so it would stay again (the same numbers as without the skip, sooner)
    moved = np.full(k1 + 1, -1, np.int64)                        # the step at which each crossing last moved
    settled = np.full(k1 + 1, -2, np.int64)                      # the step at which it last stayed where it was
    step = 0
    before, before_last, trial = y.copy(), y.copy(), np.empty_like(y)   # the crossings before the last two sweeps
    since_jump = 0                                               # sweeps since the last extrapolation
    for sweep in range(sweeps):
        if extrapolate:
            before_last[:] = before
            before[:] = y
        # the sweep's value as column_value sums it, column i - 1 once crossing i has moved (its Q at the lower
        # crossing is the step's own)
        new_value = 0.0
        for i in range(0 if closed else 1, k1):
            step += 1
            old = y[i]
            if i == 0:
                if not (settled[0] > moved[k1 - 1] and settled[0] > moved[1]):
                    low = y[k1 - 1] - k2
                    new = _best_crossing(C, 0, low, y[1], k1 - 1, low)
                    if new == old:
                        settled[0] = step
                    else:
                        new = min(max(old + omega * (new - old), low), y[1])
                        y[0], y[k1] = new, new + k2
                        moved[0] = moved[k1] = step
            else:
                below = _q(C, i - 1, y[i - 1])
                if not (settled[i] > moved[i - 1] and settled[i] > moved[i + 1]):
                    new = _best_crossing_above(C, i, y[i - 1], y[i + 1], i - 1, y[i - 1], below)
                    if new == old:
                        settled[i] = step
                    else:
                        y[i] = min(max(old + omega * (new - old), y[i - 1]), y[i + 1])
                        moved[i] = step
                new_value += math.sqrt(max(_q(C, i - 1, y[i]) - below, 0.0))
        new_value += math.sqrt(max(_q(C, k1 - 1, y[k1]) - _q(C, k1 - 1, y[k1 - 1]), 0.0))
        if new_value < value:
            omega = 1.0                                          # over-relaxation overshot: plain ascent from here
        elif new_value - value <= tol * (1.0 - new_value):
            return sweep + 1
        value = new_value
        # the jumps serve the over-relaxed sweeps too: a creeping chain, each crossing held back by its neighbour,
        # never overshoots, so its over-relaxation would last to the end (1547 sweeps on one pair of cells)
        since_jump += 1
        if extrapolate and since_jump >= extrapolate:
            since_jump = 0
            jumped = _extrapolated(C, y, before, before_last, closed, value, trial)
            if jumped > value:
                y[:] = trial
                value = jumped
                step += 1
                moved[:] = step                                  # every crossing's neighbours moved
    return sweeps


@_jit
def _along(y, before, factor, closed, k2, out):
    """``out = y + factor (y - before)`` (a closed path's last crossing ``k2`` above its first); whether its crossings
    do not decrease."""
    k1 = y.shape[0] - 1
    for i in range(k1 + 1):
        out[i] = y[i] + factor * (y[i] - before[i])
    if closed:
        out[k1] = out[0] + k2
    for i in range(k1):
        if out[i + 1] < out[i]:
            return False
    return True


@_jit
def _extrapolated(C, y, before, before_last, closed, value, trial):
    r"""The ascent's last two steps ``d = y - before`` and ``d' = before - before_last``, if nearly parallel
    (cosine above 0.99), followed: shrinking by ``rho = <d, d'> / |d'|^2 < CREEP``, to their geometric limit
    ``y + rho / (1 - rho) d`` (or a quarter, a sixteenth ... of that step, the first that keeps the crossings in order
    and raises the value); not shrinking (crossings that creep, each held back by its neighbour), by ``2 d``,
    ``4 d``, ``8 d`` ... while the value rises and the order holds.  ``trial`` holds the best point, the value is
    returned (``value`` if none is found).  A chain of crossings that moves together converges in ``O(k1^2)`` plain
    sweeps, a creeping one in as many as its distance takes; the jump takes either most of the way at once."""
    k1 = y.shape[0] - 1
    k2 = C.shape[1] - 1
    cross, last, previous = 0.0, 0.0, 0.0
    for i in range(k1 + 1):
        d, d_before = y[i] - before[i], before[i] - before_last[i]
        cross += d * d_before
        last += d * d
        previous += d_before * d_before
    if not (last > 0.0 and previous > 0.0 and cross > 0.99 * math.sqrt(last * previous)):
        return value
    rho = cross / previous
    if rho < CREEP:
        factor = rho / (1.0 - rho)
        for attempt in range(4):
            if _along(y, before, factor, closed, k2, trial):
                jumped = column_value(C, trial)
                if jumped > value:
                    return jumped
            factor *= 0.25
        return value
    best = value
    farther = np.empty_like(y)
    factor = 2.0
    for attempt in range(60):
        if not _along(y, before, factor, closed, k2, farther):
            break
        reached = column_value(C, farther)
        if not reached > best:
            break
        best = reached
        trial[:] = farther
        factor *= 2.0
    return best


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


@_jit
def crossings_matching(A, B, W, y, rotations):
    r"""The matching of the crossings ``y`` (``(k1 + 1,)``) at the cell weights ``W``: ``(x, y, value, angle)``, the
    points of :func:`column_path` and their :func:`path_value`.  First the crossings within ``1e-11`` of a corner are
    put on it and every column is made at least ``1e-9`` of an edge high, each crossing raised the least (taken off
    the top if that pushes the end), so that no edge of the registered polygons is empty or next to empty (the
    value changes by less than ``1e-9``).  ``y`` is not changed."""
    k1, k2 = W.shape
    gap = 1e-9
    z = np.empty(k1 + 1)
    running = -np.inf
    for i in range(k1 + 1):
        corner = math.floor(y[i] + 0.5)
        v = corner if abs(y[i] - corner) < 1e-11 else y[i]
        running = max(running, v - gap * i)                      # y[i + 1] >= y[i] + gap: the running maximum
        z[i] = running + gap * i
    end = z[0] + k2
    if z[k1] > end:                                              # the gaps pushed the end: take them off the top
        for i in range(k1 + 1):
            z[i] = min(z[i], end - gap * (k1 - i))
        z[k1] = end
    squares = 0.0
    for i in range(k1):
        for j in range(k2):
            squares += W[i, j] * W[i, j]
    points = column_path(W, z, 1e-9 * (squares / (k1 * k2)) + 1e-300)
    x, yy = points[:, 0].copy(), points[:, 1].copy()
    value, angle = path_value(A, B, x, yy, rotations)
    return x, yy, value, angle



@_jit
def points_at(c, e, t, out):
    """The points (``out``, ``(K, 2)``) of the polygon with vertices ``c`` (``(k + 1, 2)`` open, ``(k, 2)`` closed) and
    complex edges ``e`` (``(k,)``) at the edge coordinates ``t`` (``(K,)``, ``0 <= t <= k``): edge ``i`` at
    ``i <= t <= i + 1``, the last edge up to ``t = k``."""
    k = e.shape[0]
    for m in range(t.shape[0]):
        i = min(max(int(math.floor(t[m])), 0), k - 1)
        frac = t[m] - i
        out[m, 0] = c[i, 0] + frac * e[i].real
        out[m, 1] = c[i, 1] + frac * e[i].imag


@_jit
def distinct_best(where, k2, values, count):
    """The indices (``(at most count,)``) of the ``count`` best ``values`` (``(m,)``, ties in index order) whose places
    ``where`` (``(m,)``, edge coordinates on a closed polygon of ``k2`` edges) are more than half an edge apart: the
    best one, then the best of those more than half an edge from every one chosen, and so on."""
    chosen = np.empty(count, np.int64)
    n = 0
    for k in np.argsort(-values, kind="mergesort"):
        apart = True
        for c in range(n):
            gap = abs(where[k] - where[chosen[c]]) % k2
            if not min(gap, k2 - gap) > 0.5:
                apart = False
                break
        if apart:
            chosen[n] = k
            n += 1
            if n == count:
                break
    return chosen[:n].copy()


@_jit
def weights_at(A, B, angle, W, C):
    """The cell weights ``W`` at ``angle`` (:func:`cell_weights`) and their column sums ``C`` (:func:`column_sums`)."""
    cell_weights(A, B, complex(math.cos(angle), math.sin(angle)), W)
    column_sums(W, C)


@_jit
def _alternated(round_index, found, best, angle, rotations):
    r"""One step of :func:`follow`'s alternation with the angle: ``(best, angle, more)`` after the round ``round_index``
    found ``found`` (a matching ``(x, y, value, angle)``) from ``angle``.  A later round that raises the best value by
    at most a share ``1e-13`` is dropped and stops; a round whose angle moved by at most ``1e-12`` (or without
    rotations) is kept and stops; otherwise the next round starts from its angle."""
    if round_index > 0 and found[2] <= best[2] * (1 + 1e-13):
        return best, angle, False
    if not rotations or abs(found[3] - angle) < 1e-12:
        return found, angle, False
    return found, found[3], True


@_jit
def follow(A, B, start, angle, closed, rotations, r, grid_rounds, rounds, sweeps, tol, extrapolate, rough):
    r"""Steps 3 and 4 of :mod:`curvelib.planar.matching` from the grid start ``start`` (``y = start / r``; 0 for open
    curves) at ``angle``: the best matching met, ``(x, y, value, angle)`` as :func:`crossings_matching` gives it.

    Up to ``grid_rounds`` times: the best grid path (:func:`band_columns` on the whole rectangle, ``r`` points per
    edge) at the angle, then up to ``rounds`` times the ascent (:func:`polish_columns`, ``sweeps``, ``extrapolate``;
    over-relaxed by :math:`\omega = \min(\max(2 - 12/k_1, 1.5), 1.95)`, each round from the last one's crossings;
    to ``tol`` in the last round, to ``rough`` in the others, and a round that stops the alternation early polished on
    to ``tol``) and the best angle of its path (``rotations``), each repeated at the angle found while the value rises
    and the angle moves (:func:`_alternated`).  One compiled call, so that the two sides' searches run at once
    in two threads (the Python of the same steps holds the GIL between its calls:
    :func:`curvelib.verification.matching_reference.follow_steps`, the same numbers)."""
    k1, k2 = A.shape[0], B.shape[0]
    W = np.empty((k1, k2))
    C = np.empty((k1, k2 + 1))
    omega = min(max(2.0 - 12.0 / k1, 1.5), 1.95)
    end = start + r * k2
    lo = np.full(k1 + 1, start, np.int64)
    hi = np.full(k1 + 1, end, np.int64)
    lo[k1], hi[0] = end, start
    E = np.empty((k1 + 1, end + 1))
    P = np.empty((k1 + 1, end + 1), np.int64)
    best = (np.empty(0), np.empty(0), -np.inf, angle)
    grid_angle = angle
    for grid_round in range(grid_rounds):
        weights_at(A, B, grid_angle, W, C)
        band_columns(C, r, lo, hi, E, P)
        y = band_path(P, lo, r) / r
        ascent = (np.empty(0), np.empty(0), -np.inf, grid_angle)
        at = grid_angle
        for ascent_round in range(rounds):
            if ascent_round:
                weights_at(A, B, at, W, C)
            final = ascent_round == rounds - 1
            polish_columns(C, y, closed, sweeps, tol if final else rough, omega, extrapolate)
            ascent, at, more = _alternated(ascent_round, crossings_matching(A, B, W, y, rotations), ascent, at,
                                           rotations)
            if not more:
                if not final and rough > tol:
                    polish_columns(C, y, closed, sweeps, tol, omega, extrapolate)
                    ascent, at, more = _alternated(1, crossings_matching(A, B, W, y, rotations), ascent, at, rotations)
                break
        best, grid_angle, more = _alternated(grid_round, ascent, best, grid_angle, rotations)
        if not more:
            break
    return best


@_jit
def polish_starts(A, B, paths, angles, r, rotations, sweeps):
    r"""Step 2 of :mod:`curvelib.planar.matching` (closed curves): each screened grid path ``paths[k]`` (``(K, k1 + 1)``,
    grid indices of ``r`` points per edge) polished by ``sweeps`` sweeps of :func:`polish_columns` (over-relaxed by 1.8,
    no jumps) at the weights of ``angles[k]`` (``(K,)``), and its matching (:func:`crossings_matching`): ``(values,
    found_angles, first_y, turn_x)``, each ``(K,)``: the matching's value and best angle, where it starts on the
    second polygon (``y[0]``), and where it meets the next turn of the second polygon's edge coordinate (its vertex 0,
    ``y = k2 ceil(y[0] / k2)``) on the first polygon (the other side's start of the same path)."""
    count, k2 = paths.shape[0], B.shape[0]
    values, found_angles, first_y, turn_x = np.empty(count), np.empty(count), np.empty(count), np.empty(count)
    W = np.empty((A.shape[0], k2))
    C = np.empty((A.shape[0], k2 + 1))
    for k in range(count):
        if k == 0 or angles[k] != angles[k - 1]:
            weights_at(A, B, angles[k], W, C)
        y = paths[k] / r
        polish_columns(C, y, True, sweeps, 1e-13, 1.8, 0)
        x_, y_, value, angle = crossings_matching(A, B, W, y, rotations)
        values[k], found_angles[k], first_y[k] = value, angle, y_[0]
        turn_x[k] = np.interp(k2 * math.ceil(y_[0] / k2), y_, x_)
    return values, found_angles, first_y, turn_x
