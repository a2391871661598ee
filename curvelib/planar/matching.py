r"""Matching two planar polygons: the reparametrization of the second that brings it closest to the first.

:math:`G` is invariant under reparametrizations (Remark 2.6), so it descends to shape space, curves modulo
:math:`\mathrm{Diff}`; the distance there is :math:`\inf_\varphi d(c_1, c_2\circ\varphi)`.  In the lift
:math:`w = \sqrt{2c'}` a reparametrization acts by :math:`w \mapsto (w\circ\varphi)\sqrt{\varphi'}`, an isometry of
:math:`L^2`.  A polygon's unit lift is piecewise constant: :math:`A_i = \sqrt{e_i/L}` on edge ``i`` (complex square
root, :math:`\sum|A_i|^2 = 1`, :math:`|A_i|^2` the share of the length), and a matching is a monotone path in the
rectangle of edge coordinates ``(x, y)`` (``x`` in ``[0, k1]`` along the first polygon's edges, ``y`` along the
second's).  Where the path crosses the cell of edges ``(i, j)`` by a straight piece advancing ``dx`` and ``dy``,
the two lifts meet with inner product :math:`\bar A_iB_j\sqrt{dx\,dy}`: the square-root velocity framework's
precise matching of polygons (Lahiri, Robinson and Klassen 2015, arXiv 1501.00577), here with this metric's complex
lift, whose sign is free on every piece (a Lipschitz lift may change sign anywhere).  With the sign chosen and the
second lift turned by :math:`e^{i\alpha}` (the second curve by :math:`2\alpha`), the path's *value*

.. math::  F_\alpha = \sum_{\text{pieces}} |\mathrm{Re}(e^{i\alpha}\bar A_iB_j)|\sqrt{dx\,dy}

is the cosine of the sphere angle of open curves (their distance is :math:`2\sqrt{\log^2(r_2/r_1) + \arccos^2F}`,
:mod:`curvelib.planar.open_curves`), and for closed curves the trace-part of :math:`Y_1^TY_2` (without rotations,
:math:`\alpha = 0`) or :math:`|Z| = \cos\theta_1 + \cos\theta_2` (modulo rotations, the best :math:`\alpha`): the chordal
distances of the Stiefel manifold and of the oriented Grassmannian, not their geodesic distances.

:func:`match` maximises :math:`F` (compiled loops: :mod:`curvelib.planar._compiled_matching`).  The best path
that crosses the line ``x = i`` (vertex ``i`` of the first polygon) at ``y_i`` crosses column ``i`` with
:math:`dx_j \propto W_{ij}^2dy_j` in its cells (Cauchy-Schwarz), and is worth

.. math::

    F &= \sum_i\sqrt{Q_i(y_{i+1}) - Q_i(y_i)}, \\
    Q_i(y) &= \int_0^yW_{i\lfloor t\rfloor}^2\,dt,

a function of ``k1 + 1`` numbers, concave between the corners (where a ``y_i`` is an integer).  Its terms have the
quadrangle property (:func:`curvelib.planar._compiled_matching.band_columns`), so the best grid paths from two
starts need not cross, and the best choice on one line moves up with the point on the next.  So:

1. closed curves, screening: the best grid path (:data:`SCREEN_POINTS` points per edge of the second polygon) from
   *every* start on that grid, on the polygons through every few vertices (at most :data:`COARSE_EDGES` edges), by
   Maes' divide and conquer over the starts (:func:`curvelib.planar._compiled_matching.screen_runs`); modulo
   rotations the starts are split into runs by the best angle of the straight path from them (it turns once through
   :math:`[0, \pi)` as the start goes round), each run screened at the middle of its bin
   (:data:`SCREEN_ANGLES` bins): its first path by one programme near the first path of the run before
   (:data:`SCREEN_BAND`), the rest of the run between its first path and the next run's; the two halves of the
   starts apart, each from one programme on the whole rectangle and bounded by the other half's first path (found
   as that half finds it), the two at once in two threads (:data:`THREADS`);
2. in each half, its best :data:`SCREEN_KEEP` distinct starts polished by a short step 4 (:data:`SCREEN_SWEEPS`
   sweeps; steps 1 and 2 of a half in one compiled call,
   :func:`curvelib.planar._compiled_matching.screen_share`), and the best :data:`SEEDS` of both halves followed;
3. dynamic programming over the ``y_i`` on a grid of :func:`grid_points` points per edge of the second polygon;
4. coordinate ascent on the ``y_i``, each moved to its exact best place between its neighbours (past corners too,
   so the cells of the path change; closed curves: the start moves as well; every :data:`EXTRAPOLATE` sweeps a
   jump along the last two steps, to their geometric limit or, if they do not shrink, by doubling steps, kept if it
   raises :math:`F`), alternating with the best angle of the path (exact,
   :func:`curvelib.planar._compiled_matching.best_angle`) until neither improves (:data:`ROUNDS`); each ascent stops
   when a sweep gains at most a share of what :math:`F` lacks of its bound 1 (the distance goes as the square root
   of :math:`1 - F` near a perfect match): :data:`ROUGH_TOL` while the angle may still move, :data:`POLISH_TOL` in the
   last round; steps 3 and 4 again at the angle found (:data:`GRID_ROUNDS` in all; steps 3 and 4 in one compiled call,
   :func:`curvelib.planar._compiled_matching.follow`);
5. steps 3 and 4 from the other side as well (the second polygon matched to the first, the path read backwards),
   from the same polished paths where they meet the second polygon's vertex 0: the two searches put their grids on
   different polygons and find different paths (how often the second side finds the better one: ``make bench``);
   the two at once, in two threads (one screening serves both sides).

The grid of step 3 loses a fixed share of :math:`1 - F` however fine the polygons (its crossings are off the best
ones by a share of an edge); step 4 removes that loss, so two samplings of one curve come out at a distance that
falls with the edges.  What is certified: every value is that of a genuine reparametrization (a piecewise linear
one), so the distance to the registered polygon (:func:`registered_pair`, computed exactly by the closed forms) is
an upper bound of the distance in shape space.  What is not: that the ascent reaches the best path (it stops at a
path that no single crossing can improve), or (closed curves) that the best start and angle are found: the search
is a heuristic, measured in the tests against an exhaustive dynamic programme over every start and a grid of
angles, against a continuous optimiser and by the convergence of two samplings of one curve.
"""

from __future__ import annotations

import contextlib
import os
import threading
from concurrent.futures import ThreadPoolExecutor
from typing import NamedTuple

import numpy as np

from .._compiled import pair_edges
from .._pairs import PolygonPair
from ._compiled_matching import (
    band_columns,
    band_path,
    distinct_best,
    follow,
    path_pieces,
    points_at,
    screen_share,
    weights_at,
)
from ._compiled_matching import path_value as compiled_path_value

__all__ = ["Matching", "unit_lift", "grid_points", "match", "candidates", "path_value", "registered_pair",
           "common_refinement", "SEEDS", "ROUNDS", "GRID_ROUNDS", "COARSE_EDGES", "SCREEN_POINTS", "SCREEN_ANGLES",
           "SCREEN_BAND", "SCREEN_KEEP", "SCREEN_SWEEPS", "SWEEPS", "EXTRAPOLATE", "POLISH_TOL", "ROUGH_TOL", "THREADS",
           "search_threads"]

#: Starts (closed curves) followed through the whole search, from each side.
SEEDS = 2
#: Rounds of the ascent alternating with the angle (step 4 of the module docstring).
ROUNDS = 3
#: Rounds of steps 3 and 4, each at the angle the last one found.
GRID_ROUNDS = 1
#: Edges of the polygons on which every start is screened (closed curves), at most.
COARSE_EDGES = 128
#: Points per edge in the screening of the starts.
SCREEN_POINTS = 2
#: Runs of starts by the angle of their straight path (rotations), the number of the angles' bins in ``[0, pi)``.
SCREEN_ANGLES = 24
#: The first path of a run is sought within this share of a turn of the last path of the run before.
SCREEN_BAND = 0.125
#: Starts kept from the screening of each half of the starts and polished before the best :data:`SEEDS` are chosen.
SCREEN_KEEP = 8
#: Sweeps of the ascent on each kept start.
SCREEN_SWEEPS = 8
#: Sweeps of the coordinate ascent, at most.
SWEEPS = 20000
#: Sweeps of the ascent (over-relaxed or plain) between extrapolations of its steps (0 for none).
EXTRAPOLATE = 4
#: The ascent stops when a sweep raises the value :math:`F` by at most this share of :math:`1 - F` (its last round).
POLISH_TOL = 1e-7
#: The same share in the rounds of the ascent before the last, whose angle may still move (their paths are rough).
ROUGH_TOL = 1e-5
#: Threads of the search, 1 or 2.  With 2 the two halves of the screening (steps 1 and 2) and then the two sides'
#: searches (step 5) run at once, the second of each in a helper thread (the compiled loops release the GIL; the same
#: numbers as one after the other), with 1 one after the other.  The default is 2 where this process may run on more
#: than one core; :func:`search_threads` overrides it in one thread.
THREADS = 2 if (len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1) > 1 else 1


def grid_points(k1: int, k2: int) -> int:
    """Points per edge of the second polygon in the dynamic programme for polygons of ``k1`` and ``k2`` edges:
    ``128 // max(k1, k2)``, between 2 and 8 (a fine grid where the polygons are coarse; the ascent of step 4 moves
    the crossings off the grid anyway)."""
    return min(max(128 // max(k1, k2), 2), 8)


class Matching(NamedTuple):
    r"""A matching of two polygons: corresponding points ``(x[k], y[k])`` joined by straight pieces.

    ``x`` (``(K + 1,)``) runs from ``x[0]`` to ``x[0] + k1`` along the first polygon's edges (edge ``i`` at
    ``i <= x mod k1 <= i + 1``), ``y`` from ``y[0]`` to ``y[0] + k2`` along the second's (edge ``j`` at
    ``j <= y mod k2 <= j + 1``; ``x[0] = y[0] = 0`` for open curves), both strictly increasing; ``angle`` is
    :math:`\alpha` (the second curve turned by :math:`2\alpha`, 0 without rotations), ``value`` the path's
    :math:`F_\alpha`, ``reversed`` whether the second polygon was traced backwards first (its vertex ``j`` is then
    vertex ``n - 1 - j`` of the given one, closed, or ``n - 1 - j``, open).
    """

    x: np.ndarray
    y: np.ndarray
    angle: float
    value: float
    reversed: bool = False


def unit_lift(e, L):
    r"""The unit lift :math:`A = \sqrt{e/L}` (complex, ``(k,)``) of a polygon with complex edges ``e`` and length ``L``."""
    return np.sqrt(e / L)


def path_value(A, B, x, y, rotations):
    r"""``(value, angle)``: :math:`F_\alpha` of the path ``(x, y)`` at the best angle (``rotations``) or at 0
    (:func:`curvelib.planar._compiled_matching.path_value`)."""
    value, angle = compiled_path_value(A, B, np.ascontiguousarray(x, dtype=float),
                                       np.ascontiguousarray(y, dtype=float), rotations)
    return float(value), float(angle)


def _weights(A, B, angle):
    """The cell weights ``W`` (``(k1, k2)``) at ``angle`` and their column sums ``C`` (``(k1, k2 + 1)``)."""
    W, C = np.empty((len(A), len(B))), np.empty((len(A), len(B) + 1))
    weights_at(A, B, angle, W, C)
    return W, C


def _grid_search(C, start, r):
    """Step 3 of the module docstring: the crossings ``y`` (``(k1 + 1,)``) of the best path through the grid of ``r``
    points per edge from ``y = start / r`` (0 for open curves) to ``start / r + k2``
    (:func:`curvelib.planar._compiled_matching.band_columns`, the band the whole rectangle)."""
    k1, k2 = C.shape[0], C.shape[1] - 1
    lo = np.full(k1 + 1, start, np.int64)
    hi = np.full(k1 + 1, start + r * k2, np.int64)
    lo[k1], hi[0] = start + r * k2, start
    E = np.empty((k1 + 1, start + r * k2 + 1))
    P = np.empty(E.shape, np.int64)
    band_columns(C, r, lo, hi, E, P)
    return band_path(P, lo, r) / r


def _follow(A, B, start, angle, closed, rotations) -> Matching:
    """Steps 3 and 4 of the module docstring from ``y = start / r``, alternating with the angle: the best matching
    (:func:`curvelib.planar._compiled_matching.follow`, one compiled call)."""
    x, y, value, found = follow(A, B, start, angle, closed, rotations, grid_points(len(A), len(B)), GRID_ROUNDS,
                                ROUNDS, SWEEPS, POLISH_TOL, EXTRAPOLATE, ROUGH_TOL)
    return Matching(x=x, y=y, angle=float(found), value=float(value))


def _coarse(A, edges):
    """The unit lift of the polygon through every ``len(A) / edges``-th vertex (``edges`` edges), and which vertices."""
    k = len(A)
    if k <= edges:
        return A, np.arange(k)
    cut = np.round(np.arange(edges + 1) * k / edges).astype(np.int64)
    squares = np.concatenate([[0.0], np.cumsum(A**2)])         # the edges' sums, in units of the length
    coarse = squares[cut[1:]] - squares[cut[:-1]]
    return np.sqrt(coarse / np.abs(coarse).sum()), cut[:-1]


def _starts(A, B, rotations):
    """Steps 1 and 2 of the module docstring (closed curves): the best :data:`SEEDS` starts, each for both sides, from
    the screening on the coarse polygons: ``(one, other)``, lists of ``(y0, angle)``, ``y0`` an edge coordinate of the
    second polygon (the first side's start, matching ``A`` to ``B``) and, for the other side (``B`` to ``A``), of the
    first polygon where the same polished path crosses the second's vertex 0, at the opposite angle."""
    Ac, cut = _coarse(A, COARSE_EDGES)
    Bc, vertices = _coarse(B, COARSE_EDGES)
    r = SCREEN_POINTS
    ends = np.append(vertices, len(B)).astype(float)
    ends_a = np.append(cut, len(A)).astype(float)
    M = r * len(Bc)
    # the best angle of the straight path from each start turns once through [0, pi) as the start goes round (by half
    # the second curve's turning): no one angle serves every start, so the starts fall into runs of close angles, each
    # screened at one angle (best paths need not cross at one weight, not at several); each half of the starts
    # screened, its best kept and polished in one compiled call, the two at once
    shares = _in_two(screen_share, *[(Ac, Bc, r, SCREEN_ANGLES, rotations, int(SCREEN_BAND * M), part, 2, SCREEN_KEEP,
                                      SCREEN_SWEEPS) for part in (0, 1)])
    value, found, first_y, turn_x = map(np.concatenate, zip(*shares))
    # each start as a point of the fine polygon: its share of the coarse edge, on the fine vertices
    where = np.interp(first_y % len(Bc), np.arange(len(ends)), ends)
    chosen = _distinct(where, len(B), value, SEEDS)
    # the other side follows the same paths from where they meet the second polygon's vertex 0 on the first
    other = np.interp(turn_x[chosen], np.arange(len(ends_a)), ends_a) % len(A)
    return ([(float(where[k]), float(found[k])) for k in chosen],
            [(float(x), -float(found[k])) for x, k in zip(other, chosen)])


def _distinct(where, k2, values, count):
    """The indices of the ``count`` best ``values`` whose starts ``where`` are more than half an edge apart on a
    polygon of ``k2`` edges (the ascent merges nearby starts; :func:`curvelib.planar._compiled_matching.distinct_best`)."""
    return [int(k) for k in distinct_best(np.ascontiguousarray(where, dtype=float), k2,
                                          np.ascontiguousarray(values, dtype=float), count)]


def match(A, B, *, closed: bool, rotations: bool) -> Matching:
    """The best :class:`Matching` found (module docstring) for the unit lifts ``A`` (``(k1,)``) and ``B`` (``(k2,)``),
    or None if no path is found: the best of :func:`candidates` by its value."""
    found = candidates(A, B, closed=closed, rotations=rotations)
    return max(found, key=lambda m: m.value) if found else None


def candidates(A, B, *, closed: bool, rotations: bool) -> list:
    r"""The matching found from each start followed (module docstring; one for open curves), best value first.

    The value :math:`F` is the chordal part of the distance; the geodesic distance of the registered pair is
    monotone in it for open curves, not always for closed ones (:math:`\sqrt{\theta_1^2 + \theta_2^2}` against
    :math:`\cos\theta_1 + \cos\theta_2`), so the route measures every candidate exactly."""
    one, other = _both_ways(A, B, closed, rotations)
    found = one + [_inverse(m) for m in other]
    return sorted(found, key=lambda m: -m.value)


_override = threading.local()                                     # search_threads' value, per thread
_helper_pool = None                                               # the helper thread's pool, once made
_helper_lock = threading.Lock()                                   # one pool, if threads of the caller race for it


def _fresh_helper_in_a_child():
    """After a fork: no pool (the parent's thread is not copied, so the child makes its own) and a fresh lock (the
    fork may have copied it held by another thread)."""
    global _helper_pool, _helper_lock
    _helper_pool, _helper_lock = None, threading.Lock()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_fresh_helper_in_a_child)


@contextlib.contextmanager
def search_threads(count: int):
    """Within the ``with`` block, in this thread only, the search uses ``count`` threads (1 or 2) instead of
    :data:`THREADS`: :func:`curvelib.distance_matrix`'s tasks on an executor take 1 (its workers fill the cores)."""
    if count not in (1, 2):
        raise ValueError(f"count must be 1 or 2, got {count!r}")
    before = getattr(_override, "count", None)
    _override.count = count
    try:
        yield
    finally:
        _override.count = before


def _helper():
    """The pool of the helper thread of this process (a forked child makes its own), or None when the search runs in
    one thread."""
    global _helper_pool
    count = getattr(_override, "count", None) or THREADS
    if count < 2:
        return None
    with _helper_lock:
        if _helper_pool is None:
            _helper_pool = ThreadPoolExecutor(1, thread_name_prefix="curvelib-matching")
        return _helper_pool


def _in_two(task, first, second):
    """``(task(*first), task(*second))``, the second in the helper thread while this one runs the first, if
    :func:`_helper` gives one (the compiled loops release the GIL)."""
    helper = _helper()
    if helper is None:
        return task(*first), task(*second)
    other = helper.submit(task, *second)
    try:
        one = task(*first)
    finally:
        two = other.result()                                       # waited for also when the first raised
    return one, two


def _both_ways(A, B, closed, rotations):
    """``(_one_way(A, B, ...), _one_way(B, A, ...))`` from the starts of one screening (closed curves, :func:`_starts`),
    the two at once (:func:`_in_two`)."""
    one_starts, other_starts = _starts(A, B, rotations) if closed else (None, None)
    return _in_two(_one_way, (A, B, closed, rotations, one_starts), (B, A, closed, rotations, other_starts))


def _one_way(A, B, closed, rotations, starts) -> list:
    """The matchings found by the search from the first polygon's side (module docstring), closed curves from
    ``starts`` (``(y0, angle)``, ``y0`` an edge coordinate of the second polygon)."""
    k1, k2 = len(A), len(B)
    if not closed:
        angle = path_value(A, B, np.array([0.0, k1]), np.array([0.0, k2]), rotations)[1]
        return [_follow(A, B, 0, angle, False, rotations)]
    r = grid_points(k1, k2)
    return [_follow(A, B, int(round(y0 * r)) % (k2 * r), angle, True, rotations) for y0, angle in starts]


def _inverse(found: Matching) -> Matching:
    r"""A matching of the second polygon to the first as one of the first to the second (the same path, its value at
    the opposite angle: :math:`\mathrm{Re}(e^{i\alpha}\bar B_jA_i) = \mathrm{Re}(e^{-i\alpha}\bar A_iB_j)`)."""
    return found._replace(x=found.y, y=found.x, angle=-found.angle)


def common_refinement(matching: Matching, k1: int, k2: int, closed: bool):
    """The vertices of the common refinement of a matching of polygons of ``k1`` and ``k2`` edges, as edge coordinates
    ``(x, y)`` on the first and on the second polygon (``(K,)`` each for closed polygons, in ``[0, k1)`` and
    ``[0, k2)``; ``(K + 1,)`` open): the ends of the pieces of the path cut where it crosses an edge boundary of either
    polygon (:func:`registered_pair`)."""
    sign = -1.0 if matching.reversed else 1.0
    xe, ye, _, _ = path_pieces(matching.x, sign * matching.y, 1, 1, 1e-10)
    x = np.concatenate([matching.x[:1], xe])
    y = sign * np.concatenate([sign * matching.y[:1], ye])
    if closed:
        x, y = np.mod(x[:-1], k1), np.mod(y[:-1], k2)          # the last point closes the polygon
    return x, y


def registered_pair(pair: PolygonPair, matching: Matching) -> PolygonPair:
    r"""The first polygon and the registered second one, :math:`c_2\circ\varphi`, on the common refinement of a matching.

    ``matching`` relates the polygons of ``pair`` as given: ``x`` on the first, increasing; ``y`` on the second,
    increasing, or decreasing if ``matching.reversed``.  Every piece of the path (cut where it crosses an edge
    boundary of either polygon) becomes an edge of both: the first polygon with its edges subdivided (the same
    curve), the second one's points at the matched parameters (the registered curve, the second curve
    reparametrized by the piecewise linear :math:`\varphi`, which also subdivides it).  Vertex ``k`` of one
    corresponds to vertex ``k`` of the other, so their distance is a polygon distance (Theorem 4.1: polygons are
    totally geodesic), and :math:`G` being invariant, it is :math:`d(c_1, c_2\circ\varphi)`.  Returns a validated
    pair (edges and lengths computed; ``K`` edges).
    """
    k1, k2 = len(pair.e1), len(pair.e2)
    x, y = common_refinement(matching, k1, k2, pair.closed)
    C1, C2 = _points(pair.c1, pair.e1, x), _points(pair.c2, pair.e2, y)
    edges = len(C1) if pair.closed else len(C1) - 1
    E1, E2 = np.empty(edges, complex), np.empty(edges, complex)
    L1, L2, _ = pair_edges(C1, C2, pair.closed, E1, E2)          # the compiled pass of curvelib._pairs
    return tuple.__new__(PolygonPair, (C1, C2, pair.closed, E1, L1, E2, L2))


def _points(c, e, t):
    """The points (``(K, 2)``) of the polygon ``c`` (edges ``e``) at edge coordinates ``t`` (``0 <= t <= len(e)``;
    :func:`curvelib.planar._compiled_matching.points_at`)."""
    out = np.empty((len(t), 2))
    points_at(c, e, np.ascontiguousarray(t, dtype=float), out)
    return out
