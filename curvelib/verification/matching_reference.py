r"""References for the matching of polygons (:mod:`curvelib.planar.matching`), computed by other means.

- :func:`path_inner_product`: the value :math:`F_\alpha` of a piecewise linear matching from its definition, the
  path cut at every crossing of a grid line found by sorting all crossings (numpy), each piece's cell read off its
  midpoint;
- :func:`brute_force_match`: the best matching through a fine grid by a plain dynamic programme over *every* start
  of the second polygon on that grid and every angle of a grid of angles, each step's weight by the midpoint rule
  of :func:`path_inner_product` (compiled, but sharing no code with the library's search);
- :func:`grid_columns_match`: the columns' dynamic programme over every pair of grid points, no pruning;
- :func:`plain_polish`: the coordinate ascent of :func:`curvelib.planar._compiled_matching.polish_columns` as first
  written, every crossing stepped in every sweep and the value summed afresh (the kernel skips settled crossings and
  sums the value inside the sweep: the same numbers);
- :func:`follow_steps`: steps 3 and 4 of the search (:func:`curvelib.planar._compiled_matching.follow`) as Python
  calls of the compiled steps, each round of the ascent and of the grid a call of its own (the kernel runs them in
  one compiled call: the same numbers);
- :func:`continuous_open_match`: open curves, a smooth monotone warp (a cumulative softmax of ``knots`` values)
  optimised by ``scipy.optimize.minimize`` from the identity, with the value of its polygon interpolant.

Slow and obviously correct: for the tests and the ledger.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["path_pieces_of", "path_inner_product", "brute_force_match", "continuous_open_match", "lifts_of",
           "grid_columns_match", "plain_polish", "geometric_jump", "follow_steps"]

_jit = numba.njit(cache=True)


def lifts_of(c, closed):
    """The unit lift :math:`\\sqrt{e/L}` of a planar polygon ``(n, 2)`` (one complex value per edge)."""
    z = c[:, 0] + 1j * c[:, 1]
    e = np.diff(np.concatenate([z, z[:1]])) if closed else np.diff(z)
    return np.sqrt(e / np.abs(e).sum())


def path_pieces_of(A, B, x, y):
    r"""The complex inner products :math:`\bar A_iB_j\sqrt{dx\,dy}` of the pieces of the path through ``(x[k], y[k])``:
    every crossing of a grid line found by sorting, each piece's cell read off its midpoint (``y`` increasing, cells
    of ``B`` modulo its length, of ``A`` modulo its length)."""
    k1, k2 = len(A), len(B)
    z = []
    for x0, y0, x1, y1 in zip(x[:-1], y[:-1], x[1:], y[1:]):
        ts = [0.0, 1.0]
        ts += [(u - x0) / (x1 - x0) for u in range(int(np.floor(x0)) + 1, int(np.ceil(x1)))]
        ts += [(v - y0) / (y1 - y0) for v in range(int(np.floor(y0)) + 1, int(np.ceil(y1)))]
        ts = np.unique(np.clip(ts, 0, 1))
        for ta, tb in zip(ts[:-1], ts[1:]):
            mid = 0.5 * (ta + tb)
            i = int(np.floor(x0 + mid * (x1 - x0))) % k1
            j = int(np.floor(y0 + mid * (y1 - y0))) % k2
            z.append(np.conj(A[i]) * B[j] * np.sqrt((tb - ta) ** 2 * (x1 - x0) * (y1 - y0)))
    return np.array(z)


def path_inner_product(A, B, x, y, angle):
    r""":math:`\sum|\mathrm{Re}(e^{i\alpha}\bar A_iB_j)|\sqrt{dx\,dy}` of the path through ``(x[k], y[k])``
    (:func:`path_pieces_of`); ``angle`` a number or an array of angles."""
    z = path_pieces_of(A, B, x, y)
    values = np.abs(np.real(np.exp(1j * np.atleast_1d(angle))[:, None] * z[None, :])).sum(axis=1)
    return values if np.ndim(angle) else float(values[0])


@_jit
def _step_weight(W, m, x0, y0, p, q):
    """The weight of a straight step by the midpoint rule: every crossing parameter, sorted."""
    k2 = W.shape[1]
    ts = np.empty(p + q + 4)
    n = 0
    ts[n] = 0.0
    n += 1
    ts[n] = 1.0
    n += 1
    for u in range(1, p + 1):                        # x = (x0 + p t) / m meets an integer where x0 + p t = m u'
        t = (math.ceil((x0 + 1e-12) / m) * m + (u - 1) * m - x0) / p
        if 0.0 < t < 1.0:
            ts[n] = t
            n += 1
    for v in range(1, q + 1):
        t = (math.ceil((y0 + 1e-12) / m) * m + (v - 1) * m - y0) / q
        if 0.0 < t < 1.0:
            ts[n] = t
            n += 1
    ts = np.sort(ts[:n])
    total = 0.0
    for k in range(n - 1):
        if ts[k + 1] - ts[k] <= 1e-14:
            continue
        mid = 0.5 * (ts[k] + ts[k + 1])
        i = int(math.floor((x0 + mid * p) / m))
        j = int(math.floor((y0 + mid * q) / m)) % k2
        total += W[i, j] * (ts[k + 1] - ts[k]) * math.sqrt(p * q) / m
    return total


@_jit
def _best_path(W, m, sigma, steps):
    """Plain dynamic programme from ``(0, sigma)`` to ``(m k1, sigma + m k2)`` over every predecessor: ``(value, path)``."""
    k1, k2 = W.shape
    M1, M2 = m * k1, m * k2
    E = np.full((M1 + 1, M2 + 1), -np.inf)
    P = np.full((M1 + 1, M2 + 1), -1)
    E[0, 0] = 0.0
    for a in range(1, M1 + 1):
        for b in range(1, M2 + 1):
            for s in range(steps.shape[0]):
                p, q = steps[s, 0], steps[s, 1]
                if p <= a and q <= b and E[a - p, b - q] > -np.inf:
                    v = E[a - p, b - q] + _step_weight(W, m, a - p, sigma + b - q, p, q)
                    if v > E[a, b]:
                        E[a, b], P[a, b] = v, s
    count = 1
    a, b = M1, M2
    while a > 0 and P[a, b] >= 0:
        s = P[a, b]
        a, b = a - steps[s, 0], b - steps[s, 1]
        count += 1
    path = np.empty((count, 2))
    a, b = M1, M2
    for k in range(count - 1, -1, -1):
        path[k, 0], path[k, 1] = a / m, (sigma + b) / m
        if k:
            s = P[a, b]
            a, b = a - steps[s, 0], b - steps[s, 1]
    return E[M1, M2], path


def brute_force_match(A, B, *, closed, rotations, m=8, step_size=3, angles=64):
    """The best path through the grid of ``m`` points per edge over every start on that grid (closed curves) and, with
    ``rotations``, every angle of a grid of ``angles``: ``(value, x, y, angle)``, the value at the grid angle."""
    from math import gcd

    steps = np.array([(p, q) for p in range(1, step_size + 1) for q in range(1, step_size + 1) if gcd(p, q) == 1])
    grid = np.linspace(0, np.pi, angles, endpoint=False) if rotations else np.zeros(1)
    best = (-np.inf, None, None, 0.0)
    for angle in grid:
        W = np.abs(np.real(np.exp(1j * angle) * np.conj(A)[:, None] * B[None, :]))
        for sigma in range(m * len(B) if closed else 1):
            value, path = _best_path(W, m, sigma, steps)
            if value > best[0]:
                best = (float(value), path[:, 0], path[:, 1], float(angle))
    return best


def continuous_open_match(A, B, *, rotations, knots=12, seed=0):
    r"""Open curves: the value of a smooth monotone warp optimised by scipy, ``(value, x, y)``.

    :math:`\varphi(t) = k_2\sum_{i \le t}\mathrm{softmax}(\theta)_i` on ``knots`` equal intervals of ``[0, k1]`` (a
    monotone piecewise linear map), :math:`\theta` optimised by Nelder-Mead and then Powell from 0 (the identity), the
    value by the compiled :func:`curvelib.planar._compiled_matching.path_value` at the best angle (rotations), which
    the tests check against :func:`path_inner_product` (its speed makes the optimiser affordable).
    """
    from scipy.optimize import minimize

    from ..planar import _compiled_matching as cm

    k1, k2 = len(A), len(B)
    x = np.linspace(0, k1, knots + 1)

    def path(theta):
        w = np.exp(theta - theta.max())
        return np.concatenate([[0.0], np.cumsum(w / w.sum()) * k2])

    def negative(theta):
        y = path(theta)
        keep = np.concatenate([[True], np.diff(y) > 1e-12])
        return -cm.path_value(A, B, x[keep], y[keep], rotations)[0]

    theta = np.zeros(knots)
    for method in ("Nelder-Mead", "Powell"):
        theta = minimize(negative, theta, method=method, options={"maxiter": 4000, "xatol": 1e-6, "fatol": 1e-10}
                         if method == "Nelder-Mead" else {"maxiter": 4000}).x
    return -negative(theta), x, path(theta)


def grid_columns_match(W, r, start, turn=None):
    r"""The best path through the grid of ``r`` points per edge crossing each line ``x = i`` (the columns' formula of
    :mod:`curvelib.planar.matching`), from ``y = start / r`` to ``(start + turn) / r`` (``turn = r k2`` by default), by a
    plain dynamic programme over *every* pair of grid points on consecutive lines: ``(value, crossings)``.

    The columns' values from their definition: :math:`Q_i` by ``np.interp`` on the cumulative squared weights of
    ``W`` (``(k1, k2)``), read periodically; no pruning, no bands, ``O(k1 M^2)``.
    """
    k1, k2 = W.shape
    turn = r * k2 if turn is None else turn
    ys = (start + np.arange(turn + 1)) / r
    E = np.full(turn + 1, -np.inf)
    E[0] = 0.0
    P = np.zeros((k1 + 1, turn + 1), np.int64)
    for i in range(k1):
        knots = np.arange(k2 + 1.0)
        sums = np.concatenate([[0.0], np.cumsum(W[i] ** 2)])
        Q = np.interp(ys - k2 * np.floor(ys / k2), knots, sums) + np.floor(ys / k2) * sums[k2]
        gain = np.sqrt(np.maximum(Q[None, :] - Q[:, None], 0.0))
        gain[np.tril_indices(turn + 1, -1)] = -np.inf             # a path does not go down
        total = E[:, None] + gain
        P[i + 1] = np.argmax(total, axis=0)
        E = total[P[i + 1], np.arange(turn + 1)]
    crossings = np.empty(k1 + 1, np.int64)
    b = turn
    for i in range(k1, -1, -1):
        crossings[i] = b
        b = P[i, b]
    return float(E[turn]), (start + crossings) / r


def plain_polish(C, y, closed, sweeps, tol, omega, extrapolate=0):
    """The crossings ``y`` (``(k1 + 1,)``, changed in place) after the coordinate ascent of
    :func:`curvelib.planar._compiled_matching.polish_columns` without its economies; returns the sweeps done.  Each
    step is the kernel's exact :func:`~curvelib.planar._compiled_matching._best_crossing` (which the tests check
    against a fine search), the value :func:`~curvelib.planar._compiled_matching.column_value` after every sweep; every
    ``extrapolate`` sweeps (over-relaxed or plain) the jump of :func:`geometric_jump`, taken if it raises the value."""
    from curvelib.planar import _compiled_matching as cm

    k1, k2 = len(y) - 1, C.shape[1] - 1
    value = cm.column_value(C, y)
    steps = [y.copy(), y.copy()]                                 # the crossings before the last two sweeps
    since_jump = 0
    for sweep in range(sweeps):
        steps = [steps[1], y.copy()]
        for i in range(0 if closed else 1, k1):
            old = y[i]
            if i == 0:
                low = y[k1 - 1] - k2
                new = cm._best_crossing(C, 0, low, y[1], k1 - 1, low)
                new = min(max(old + omega * (new - old), low), y[1])
                y[0], y[k1] = new, new + k2
            else:
                new = cm._best_crossing(C, i, y[i - 1], y[i + 1], i - 1, y[i - 1])
                y[i] = min(max(old + omega * (new - old), y[i - 1]), y[i + 1])
        new_value = cm.column_value(C, y)
        if new_value < value:
            omega = 1.0
        elif new_value - value <= tol * (1.0 - new_value):
            return sweep + 1
        value = new_value
        since_jump += 1                                          # over-relaxed sweeps count as well
        if extrapolate and since_jump >= extrapolate:
            since_jump = 0
            jump = geometric_jump(C, y, steps[1], steps[0], closed, value)
            if jump is not None:
                y[:], value = jump
    return sweeps


def geometric_jump(C, y, before, before_last, closed, value):
    """The extrapolation of :func:`curvelib.planar._compiled_matching.polish_columns`, written out: the last two steps
    ``d = y - before``, ``d' = before - before_last``; if their cosine exceeds 0.99, with ``rho = <d, d'> / |d'|^2``:
    below ``CREEP``, the first of ``y + f d`` for ``f = rho / (1 - rho)``, ``f / 4``, ``f / 16``, ``f / 64`` whose
    crossings are in order (a closed path's last one ``k2`` above its first) and whose value exceeds ``value``; else
    the last of ``y + 2 d``, ``y + 4 d``, ... before the order breaks or the value stops rising.  ``(crossings,
    value)``, or None.  Sums in index order, as the kernel's (so the tests can compare bitwise)."""
    from curvelib.planar import _compiled_matching as cm

    k1, k2 = len(y) - 1, C.shape[1] - 1
    cross = last = previous = 0.0
    for i in range(k1 + 1):
        d, d_before = y[i] - before[i], before[i] - before_last[i]
        cross, last, previous = cross + d * d_before, last + d * d, previous + d_before * d_before
    if not (last > 0 and previous > 0 and cross > 0.99 * math.sqrt(last * previous)):
        return None

    def along(factor):
        trial = y + factor * (y - before)
        if closed:
            trial[k1] = trial[0] + k2
        return trial if np.all(trial[1:] >= trial[:-1]) else None

    rho = cross / previous
    if rho < cm.CREEP:
        factor = rho / (1 - rho)
        for _ in range(4):
            trial = along(factor)
            if trial is not None and cm.column_value(C, trial) > value:
                return trial, cm.column_value(C, trial)
            factor *= 0.25
        return None
    best = None
    for doublings in range(1, 61):
        trial = along(2.0 ** doublings)
        reached = None if trial is None else cm.column_value(C, trial)
        if reached is None or not reached > (value if best is None else best[1]):
            return best
        best = trial, reached
    return best


def follow_steps(A, B, start, angle, closed, rotations):
    """Steps 3 and 4 of :mod:`curvelib.planar.matching` from the grid start ``start`` at ``angle``, with its settings:
    ``(x, y, value, angle)`` of the best matching met, each step a Python call (the grid's programme, the ascent,
    the matching of its crossings), each repeated at the angle found while the value rises and the angle moves."""
    from ..planar import matching as mt
    from ..planar._compiled_matching import crossings_matching, polish_columns

    def better(found, best):
        return best is None or found[2] > best[2] * (1 + 1e-13)

    def alternate(step, angle, rounds):
        best = None
        for _ in range(rounds):
            found = step(angle)
            if not better(found, best):
                break
            best = found
            if not rotations or abs(found[3] - angle) < 1e-12:
                break
            angle = found[3]
        return best

    def ascend(y, angle):
        # the rounds but the last polished to ROUGH_TOL; a round that stops the alternation early polished on to
        # POLISH_TOL at its angle, and kept if better
        y = y.copy()

        def polish(angle, tol):
            W, C = mt._weights(A, B, angle)
            polish_columns(C, y, closed, mt.SWEEPS, tol, min(max(2 - 12 / len(A), 1.5), 1.95), mt.EXTRAPOLATE)
            return crossings_matching(A, B, W, y, rotations)

        best = None
        for round_index in range(mt.ROUNDS):
            final = round_index == mt.ROUNDS - 1
            found = polish(angle, mt.POLISH_TOL if final else mt.ROUGH_TOL)
            stops = not better(found, best) or not rotations or abs(found[3] - angle) < 1e-12
            if better(found, best):
                best = found
            if stops:
                if not final and mt.ROUGH_TOL > mt.POLISH_TOL:
                    found = polish(angle, mt.POLISH_TOL)
                    if better(found, best):
                        best = found
                return best
            angle = found[3]
        return best

    r = mt.grid_points(len(A), len(B))
    return alternate(lambda angle: ascend(mt._grid_search(mt._weights(A, B, angle)[1], start, r), angle), angle,
                     mt.GRID_ROUNDS)
