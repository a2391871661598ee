"""Shape space: the distance modulo reparametrization (curvelib.planar.shape_space, curvelib.planar.matching).

Each property against an independent computation: the distance without the quotient (a), a plain dynamic programme
over every start and a grid of angles (b), two samplings of one smooth curve (c), symmetry and the triangle
inequality on cells (d), a clockwise copy (e), a continuous optimiser of smooth warps (f); the compiled kernels
against their references in curvelib.verification.matching_reference.
"""

import threading

import numpy as np
import pytest

import curvelib as cl
from curvelib.planar import _compiled_matching as cm
from curvelib.planar import matching as mt
from curvelib.verification import matching_reference as ref


def closed_polygon(rng, n):
    """A star-shaped n-gon at random angles: uneven edges, so that matchings matter."""
    theta = 2 * np.pi * np.sort(rng.uniform(0, 1, n))
    r = 1 + 0.25 * rng.normal(size=n)
    return np.stack([r * np.cos(theta), r * np.sin(theta)], 1)


def open_polygon(rng, n):
    t = np.sort(rng.uniform(0, 3, n))
    return np.stack([t, 0.3 * np.sin(2 * t + rng.normal()) + 0.1 * rng.normal(size=n)], 1)


def _screened(A, B, r, bins, turns, band, parts):
    """The screening's ``(values, paths)`` for every start, from its ``parts`` shares (each filling its own starts)."""
    M = r * len(B)
    values, paths = np.full(M, np.nan), np.full((M, len(A) + 1), -1)
    for part in range(parts):
        share_values, share_paths, low, high = cm.screen_runs(A, B, r, bins, turns, band, part, parts)
        assert np.all(np.isnan(values[low:high]))                    # the shares do not overlap
        values[low:high], paths[low:high] = share_values[low:high], share_paths[low:high]
    assert not np.any(np.isnan(values))                               # and they fill every start
    return values, paths


QUOTIENTS = [dict(), dict(modulo_rotations=True), dict(modulo_scaling=True),
             dict(modulo_rotations=True, modulo_scaling=True)]


def test_never_above_the_distance_without_the_quotient(rng):
    """(a) 520 pairs of one number of vertices, open and closed, with every other quotient: the identity is a
    reparametrization (and so are the relabellings, closed curves), so the quotient can only lower the distance."""
    lowered = 0
    for k in range(520):
        closed = k % 2 == 0
        n = int(rng.integers(5, 14))
        c1, c2 = (closed_polygon(rng, n), closed_polygon(rng, n)) if closed else (open_polygon(rng, n), open_polygon(rng, n))
        options = QUOTIENTS[k // 2 % 4]
        without = cl.distance(c1, c2, closed=closed, modulo_starting_point=closed, **options)
        reparametrized = cl.distance(c1, c2, closed=closed, modulo_reparametrization=True, **options)
        assert reparametrized <= without * (1 + 1e-12) + 1e-15, (k, reparametrized, without)
        lowered += reparametrized < 0.95 * without
    assert lowered > 260                                # and it does lower it, in most pairs


@pytest.mark.parametrize("closed, rotations", [(False, False), (False, True), (True, False), (True, True)])
def test_the_search_beats_a_brute_force_programme(rng, closed, rotations):
    """(b) The value of the matching found against an exhaustive dynamic programme of another kind: straight grid steps
    (slopes 1/3 to 3) through 8 points per edge, from every start on that grid (closed curves) and at every angle of
    a grid of 12 (rotations), each step's weight by the midpoint rule.  Every path of that programme is a matching, so
    the search must not be worse; it is better wherever the best path is off the grid."""
    gains = []
    for _ in range(2 if rotations and closed else 5):
        n1, n2 = rng.integers(5, 8, 2)
        c1, c2 = ((closed_polygon(rng, n1), closed_polygon(rng, n2)) if closed
                  else (open_polygon(rng, n1), open_polygon(rng, n2)))
        A, B = ref.lifts_of(c1, closed), ref.lifts_of(c2, closed)
        found = mt.match(A, B, closed=closed, rotations=rotations)
        value = ref.path_inner_product(A, B, found.x, found.y, found.angle)
        assert value == pytest.approx(found.value, abs=1e-12)            # the value it reports is the path's
        brute = ref.brute_force_match(A, B, closed=closed, rotations=rotations, m=8, angles=12)[0]
        assert value >= brute - 1e-12, (value, brute)
        gains.append(value - brute)
    assert max(gains) > 1e-6                            # off the grid somewhere: the two programmes differ


def test_two_samplings_of_one_curve_converge_to_distance_zero():
    """(c) One smooth curve sampled at n equally spaced parameters and at n parameters of a smooth warp (the second
    sampling's points crowd where the first's are sparse): modulo reparametrization their distance goes to 0 as n
    grows, at the observed rate 1 (fitted on n = 32 ... 512: the inscribed polygons' edge directions differ by
    O(1/n) however they are matched); without the quotient it does not."""
    ns = np.array([32, 64, 128, 256, 512])
    with_quotient, without = [], []
    for n in ns:
        a, b = cl.examples.two_samplings(n)
        with_quotient.append(cl.distance(a, b, modulo_reparametrization=True))
        without.append(cl.distance(a, b, modulo_starting_point=True))
    rate = np.polyfit(np.log(ns), np.log(with_quotient), 1)[0]
    # the best registration leaves chords against chords: edge directions off by O(1/n), so the distance is O(1/n)
    assert -1.2 < rate < -0.85, (rate, with_quotient)
    assert min(without) > 0.6 and with_quotient[-1] < 0.02


def test_symmetric_and_no_triangle_violation_on_cells():
    """(d) 24 cells at 32 vertices, every quotient: the matrix is symmetric to 1e-9 against the pairs computed in the
    other order, and none of the 2024 triples violates the triangle inequality."""
    outlines, _, _ = cl.datasets.load_cells()
    rng = np.random.default_rng(11)
    cells = [cl.resample(outlines[i], 32) for i in rng.choice(len(outlines), 24, replace=False)]
    options = dict(modulo_rotations=True, modulo_scaling=True, modulo_reparametrization=True)
    D = cl.distance_matrix(cells, **options)
    for i, j in rng.choice(24, size=(30, 2)):
        if i != j:
            assert cl.distance(cells[j], cells[i], **options) == pytest.approx(D[i, j], rel=1e-9, abs=1e-12)
    violations = D[:, None, :] > D[:, :, None] + D[None, :, :] + 1e-12      # D[i, k] > D[i, j] + D[j, k]
    assert not violations.any()


def test_a_clockwise_copy_is_the_same_shape(rng):
    """(e) A polygon and a copy traced clockwise (relabelled, turned, scaled): distance 0 with orientation reversal,
    not without it; also with another number of vertices (the copy subdivided)."""
    c = closed_polygon(rng, 12)
    copy = 1.7 * np.roll(c[::-1], 5, axis=0) @ cl.rotation_matrix(2.0).T
    options = dict(modulo_rotations=True, modulo_scaling=True, modulo_reparametrization=True)
    assert cl.distance(c, copy, modulo_reversal=True, **options) < 1e-9
    assert cl.distance(c, copy, **options) > 0.3
    finer = cl.examples.subdivide(copy, 2)
    assert cl.distance(c, finer, modulo_reversal=True, **options) < 1e-6
    res = cl.geodesic_between(c, finer, modulo_reversal=True, **options)
    assert res.success and res.matching.reversed and np.all(np.diff(res.matching.y) < 0)


def test_open_curves_are_not_above_a_continuous_optimiser(rng):
    """(f) 100 pairs of open polygons: the matching found is at least as good as a smooth monotone warp optimised by
    scipy (Nelder-Mead and Powell from the identity), with and without rotations."""
    worse = []
    for k in range(100):
        n1, n2 = rng.integers(5, 9, 2)
        A, B = ref.lifts_of(open_polygon(rng, n1), False), ref.lifts_of(open_polygon(rng, n2), False)
        rotations = k % 2 == 1
        found = mt.match(A, B, closed=False, rotations=rotations)
        continuous = ref.continuous_open_match(A, B, rotations=rotations, knots=6)[0]
        worse.append(continuous - found.value)
    assert max(worse) <= 1e-9, max(worse)


def test_the_compiled_kernels_are_their_references(rng):
    """The path values and the best angle against the midpoint rule and a fine grid of angles; the columns' formula,
    its dynamic programme and the exact step of the ascent against the path they describe and brute force."""
    A, B = ref.lifts_of(closed_polygon(rng, 7), True), ref.lifts_of(closed_polygon(rng, 9), True)
    for _ in range(20):
        x = np.concatenate([[0.0], np.sort(rng.uniform(0, 7, 5)), [7.0]])
        y = np.concatenate([[0.0], np.sort(rng.uniform(0, 9, 5)), [9.0]]) + rng.uniform(0, 9)
        angle = rng.uniform(0, np.pi)
        z = ref.path_pieces_of(A, B, x, y)
        assert cm.path_value(A, B, x, y, False)[0] == pytest.approx(np.abs(z.real).sum(), rel=1e-12)
        value, best = cm.path_value(A, B, x, y, True)
        grid = np.linspace(0, np.pi, 200001)
        assert value == pytest.approx(ref.path_inner_product(A, B, x, y, grid).max(), rel=1e-8)
        assert value == pytest.approx(ref.path_inner_product(A, B, x, y, best), rel=1e-12)
        assert value >= ref.path_inner_product(A, B, x, y, angle)
        # the columns: crossings of the lines x = i, the path through them, its value by the midpoint rule
        W, C = mt._weights(A, B, angle)
        crossings = np.concatenate([[y[0]], np.sort(rng.uniform(y[0], y[0] + 9, 6)), [y[0] + 9]])
        points = cm.column_path(W, crossings, 1e-300)
        assert np.allclose(points[np.isin(points[:, 0], np.arange(8.0)), 1], crossings)
        assert cm.column_value(C, crossings) == pytest.approx(
            ref.path_inner_product(A, B, points[:, 0], points[:, 1], angle), rel=1e-12)
        # a bend inside a column is worse (Cauchy-Schwarz)
        bent = points.copy()
        inner = (bent[:, 0] % 1 > 0)
        bent[inner, 0] = np.clip(bent[inner, 0] + rng.normal(0, 0.05, inner.sum()), np.floor(bent[inner, 0]),
                                 np.floor(bent[inner, 0]) + 1)
        bent[:, 0] = np.maximum.accumulate(bent[:, 0])
        assert ref.path_inner_product(A, B, bent[:, 0], bent[:, 1], angle) <= cm.column_value(C, crossings) + 1e-14
        # the ascent's step: the best place of one crossing between its neighbours, against 20001 places
        i = int(rng.integers(1, 7))
        places = np.linspace(crossings[i - 1], crossings[i + 1], 20001)
        values = [cm.column_value(C, np.concatenate([crossings[:i], [p], crossings[i + 1:]])) for p in places]
        moved = crossings.copy()
        moved[i] = cm._best_crossing(C, i, crossings[i - 1], crossings[i + 1], i - 1, crossings[i - 1])
        assert cm.column_value(C, moved) >= max(values) - 1e-14
    # the dynamic programme on the columns against every path of its grid (2 points per edge, 4 edges, open)
    A4, B4 = ref.lifts_of(open_polygon(rng, 4), False), ref.lifts_of(open_polygon(rng, 5), False)
    W4, C4 = mt._weights(A4, B4, 0.0)
    import itertools
    every = max(cm.column_value(C4, np.array([0.0, *inner, 4.0]))
                for inner in itertools.combinations_with_replacement(np.arange(9) / 2, 2))
    assert ref.grid_columns_match(W4, 2, 0)[0] == pytest.approx(every, rel=1e-14)
    assert mt._grid_search(C4, 0, 2) == pytest.approx(ref.grid_columns_match(W4, 2, 0)[1], abs=0)
    # the divide and conquer of one programme, and over the starts (the screening's runs), against the plain
    # programme from every start
    for r in (2, 3):
        angle = rng.uniform(0, np.pi)
        W, C = mt._weights(A, B, angle)
        M = r * len(B)
        plain = np.array([ref.grid_columns_match(W, r, s)[0] for s in range(M)])
        full = mt._grid_search(C, 5, r)
        assert cm.column_value(C, full) == pytest.approx(plain[5], rel=1e-13)
        turn = np.array([complex(np.cos(angle), np.sin(angle))])
        for parts in (1, 2):
            # one bin: Maes' divide and conquer between the first path and its shift by a turn (one share), or
            # between the first paths of the two shares (each found in the whole rectangle by both shares)
            values, paths = _screened(A, B, r, np.zeros(M, np.int64), turn, 0, parts)
            assert values == pytest.approx(plain, rel=1e-13)
            assert [cm.column_value(C, p / r) for p in paths] == pytest.approx(values, rel=1e-13)
            # five runs of two bins at one weight: each first path within the band round the run before's (shifted
            # by the starts' difference), the rest between the first paths of two runs
            bins = np.arange(M) * 5 // M % 2
            values, paths = _screened(A, B, r, bins, np.repeat(turn, 2), M, parts)   # the band the whole rectangle
            assert values == pytest.approx(plain, rel=1e-13)
            assert [cm.column_value(C, p / r) for p in paths] == pytest.approx(values, rel=1e-13)
            # a band of one edge (a heuristic: values may fall short): genuine paths, none above the plain programme,
            # each share's first path (at the first of its half of the starts, beginning a run) the best, each later
            # run's first path within the band round the run before's, shifted
            values, paths = _screened(A, B, r, bins, np.repeat(turn, 2), r, parts)
            assert [cm.column_value(C, p / r) for p in paths] == pytest.approx(values, rel=1e-13)
            assert np.all(values <= plain * (1 + 1e-13))
            shares = np.array([M * part // parts for part in range(parts)])
            runs = np.union1d(np.flatnonzero(np.diff(bins, prepend=-1)), shares)
            assert values[shares] == pytest.approx(plain[shares], rel=1e-13)
            if parts == 2:
                # the first share bounds its last run by the second share's first path, found as that share finds it
                first_share, second_share = (cm.screen_runs(A, B, r, bins, np.repeat(turn, 2), r, part, 2)[1]
                                             for part in (0, 1))
                assert np.array_equal(first_share[M // 2], second_share[M // 2])
            for before, first in zip(runs[:-1], runs[1:]):
                if first not in shares:
                    assert np.abs(paths[first, 1:-1] - paths[before, 1:-1] - (first - before)).max() <= r
    # the best angles of the straight paths from every start (the screening's bins) against path_value, also with
    # as many edges on both sides (the path then runs through corners)
    for first, second in ((A, B), (B, B[::-1].conj())):
        for r in (2, 3):
            k1, k2 = len(first), len(second)
            expected = [cm.path_value(first, second, np.array([0.0, k1]), np.array([s / r, s / r + k2]), True)[1]
                        for s in range(r * k2)]
            gap = (cm.straight_angles(first, second, r, 0, r * k2) - np.array(expected)) % np.pi
            assert np.minimum(gap, np.pi - gap).max() < 1e-12
    # their order by buckets: spread keys, repeated ones (parallel edges) and keys crowded into one bucket
    for keys in (rng.uniform(0, np.pi, 130), np.repeat(rng.uniform(0, np.pi, 20), 3), 1e-3 * rng.uniform(0, 1, 40),
                 np.array([0.0, np.pi - 1e-15, 0.0, 1.0])):
        order = np.empty(len(keys), np.int64)
        cm._bucket_argsort(keys, order, np.pi, np.empty(len(keys) + 1, np.int64), np.empty(len(keys), np.int64))
        assert np.array_equal(np.sort(order), np.arange(len(keys))) and np.array_equal(keys[order], np.sort(keys))


@pytest.mark.parametrize("closed", [True, False])
def test_the_ascent_is_the_plain_ascent(rng, closed):
    """polish_columns skips settled crossings and sums its value inside the sweep: the same crossings, bitwise, and the
    same number of sweeps as the plain ascent, from grid paths (crossings on corners) and from random ones, over-relaxed
    and not, with the geometric jumps and without."""
    for k1, k2 in ((7, 9), (12, 12), (20, 13)):
        A = ref.lifts_of(closed_polygon(rng, k1) if closed else open_polygon(rng, k1 + 1), closed)
        B = ref.lifts_of(closed_polygon(rng, k2) if closed else open_polygon(rng, k2 + 1), closed)
        W, C = mt._weights(A, B, rng.uniform(0, np.pi))
        start = int(rng.integers(0, 2 * k2)) if closed else 0
        grid = mt._grid_search(C, start, 2)
        drawn = np.concatenate([[grid[0]], np.sort(rng.uniform(grid[0], grid[0] + k2, k1 - 1)), [grid[0] + k2]])
        for y0 in (grid, drawn):
            for sweeps, tol, omega, extrapolate in ((20000, 1e-10, 1.7, 0), (15, 1e-13, 1.8, 0),
                                                    (20000, 1e-12, 1.0, 0), (20000, 1e-12, 1.0, 2),
                                                    (20000, 1e-13, 1.7, 4)):
                fast, plain = y0.copy(), y0.copy()
                done = cm.polish_columns(C, fast, closed, sweeps, tol, omega, extrapolate)
                assert done == ref.plain_polish(C, plain, closed, sweeps, tol, omega, extrapolate)
                np.testing.assert_array_equal(fast, plain)


@pytest.mark.parametrize("closed", [True, False])
def test_the_compiled_follow_is_its_steps_in_python(rng, closed, monkeypatch):
    """follow (steps 3 and 4 in one compiled call) against follow_steps (each step a Python call): the same matching,
    bitwise, with rotations and without, from grid starts and angles at random, with the default rounds and with more
    (the loops' stopping rules: a value that stops rising, an angle that stops moving)."""
    for grid_rounds, rounds in ((mt.GRID_ROUNDS, mt.ROUNDS), (3, 5)):
        monkeypatch.setattr(mt, "GRID_ROUNDS", grid_rounds)
        monkeypatch.setattr(mt, "ROUNDS", rounds)
        for k1, k2 in ((7, 9), (16, 16), (23, 14)):
            A = ref.lifts_of(closed_polygon(rng, k1) if closed else open_polygon(rng, k1 + 1), closed)
            B = ref.lifts_of(closed_polygon(rng, k2) if closed else open_polygon(rng, k2 + 1), closed)
            for rotations in (True, False):
                start = int(rng.integers(0, mt.grid_points(k1, k2) * k2)) if closed else 0
                angle = rng.uniform(0, np.pi) if rotations else 0.0
                x, y, value, found = ref.follow_steps(A, B, start, angle, closed, rotations)
                m = mt._follow(A, B, start, angle, closed, rotations)
                np.testing.assert_array_equal(m.x, x)
                np.testing.assert_array_equal(m.y, y)
                assert (m.value, m.angle) == (value, found)


def test_the_kept_starts_are_polished_as_the_ascent_polishes_them(rng):
    """polish_starts against polish_columns and crossings_matching called one start at a time: the same values,
    angles and first crossings, bitwise, and where each matching meets the second polygon's vertex 0 (by
    path_pieces, another computation of where the path crosses the line)."""
    A, B = ref.lifts_of(closed_polygon(rng, 13), True), ref.lifts_of(closed_polygon(rng, 11), True)
    r, k2 = 2, 11
    angles = np.array([0.3, 0.3, 1.9, 2.5])
    paths = np.array([mt._grid_search(mt._weights(A, B, a)[1], s, r) * r for a, s in zip(angles, (0, 7, 12, 21))],
                     np.int64)
    values, found, first_y, turn_x = cm.polish_starts(A, B, paths, angles, r, True, 8)
    for k in range(len(angles)):
        W, C = mt._weights(A, B, angles[k])
        y = paths[k] / r
        cm.polish_columns(C, y, True, 8, 1e-13, 1.8, 0)
        x_, y_, value, angle = cm.crossings_matching(A, B, W, y, True)
        assert (values[k], found[k], first_y[k]) == (value, angle, y_[0])
        # the pieces' ends on the line y = k2 (the next turn above the start): the crossing of vertex 0
        xe, ye, _, _ = cm.path_pieces(x_, y_, len(A), k2, 1e-10)
        turn = k2 * np.ceil(y_[0] / k2)
        on_line = np.flatnonzero(np.isclose(ye, turn, atol=1e-9))
        assert turn_x[k] == pytest.approx(xe[on_line[0]], abs=1e-9) or y_[0] == turn == 0.0


@pytest.mark.parametrize("rotations", [True, False])
def test_each_half_of_the_starts_is_screened_kept_and_polished_in_one_call(rng, rotations):
    """screen_share against its steps called one by one: the bins of its own starts and of the next half's first
    (straight_angles' best angles in SCREEN_ANGLES bins, each screened at its middle), screen_runs, the best starts
    more than half an edge apart (distinct_best, in the share's own starts only) and polish_starts at their bins'
    middles: the same numbers, bitwise (a bin read at the wrong start, a kept start of the other half, an angle off
    the bin's middle differ)."""
    A, B = ref.lifts_of(closed_polygon(rng, 17), True), ref.lifts_of(closed_polygon(rng, 13), True)
    r, k2, count, keep = 2, 13, 7, 4
    M = r * k2
    if rotations:
        bins = np.floor(cm.straight_angles(A, B, r, 0, M) % np.pi * (count / np.pi)).astype(np.int64) % count
        middles = (np.arange(count) + 0.5) * (np.pi / count)
        turns = np.cos(middles) + 1j * np.sin(middles)
    else:
        bins, turns = np.zeros(M, np.int64), np.ones(1, complex)
    for part in (0, 1):
        values, paths, low, high = cm.screen_runs(A, B, r, bins, turns, 5, part, 2)
        assert (low, high) == (M * part // 2, M * (part + 1) // 2)
        kept = low + cm.distinct_best(np.arange(low, high) / r, k2, values[low:high], keep)
        assert len(kept) == keep and np.all((low <= kept) & (kept < high))
        at = middles[bins[kept]] if rotations else np.zeros(keep)
        expected = cm.polish_starts(A, B, paths[kept], at, r, rotations, 3)
        found = cm.screen_share(A, B, r, count, rotations, 5, part, 2, keep, 3)
        for a, b in zip(found, expected):
            np.testing.assert_array_equal(a, b)


def test_the_best_distinct_starts_are_the_greedy_choice(rng):
    """distinct_best against the greedy choice written out: the best value, then the best of those more than half an
    edge (round the polygon) from every one chosen; ties in index order; fewer than asked when the rest are too near."""
    for trial in range(100):
        k2 = int(rng.integers(3, 30))
        where = rng.uniform(0, k2, int(rng.integers(1, 60)))
        values = np.round(rng.normal(size=len(where)), 1)                # many ties
        for count in (1, 3, 40):
            chosen = []
            for k in np.argsort(-values, kind="stable"):
                gaps = [abs(where[k] - where[c]) % k2 for c in chosen]
                if all(min(g, k2 - g) > 0.5 for g in gaps):
                    chosen.append(k)
            assert list(cm.distinct_best(where, k2, values, count)) == chosen[:count]


def test_the_points_at_edge_coordinates_lie_on_their_edges(rng):
    """points_at (the registered polygon's points): edge coordinate i + f is the point f along edge i, the last edge
    up to its end, for open and closed polygons."""
    for closed in (True, False):
        c = closed_polygon(rng, 9) if closed else open_polygon(rng, 10)
        e = (np.roll(c, -1, axis=0) - c if closed else np.diff(c, axis=0)) @ np.array([1.0, 1j])
        t = np.concatenate([[0.0, 9.0], rng.uniform(0, 9, 30), np.arange(9.0)])
        out = np.empty((len(t), 2))
        cm.points_at(c, e, t, out)
        i = np.minimum(np.floor(t).astype(int), 8)
        ends = np.roll(c, -1, axis=0) if closed else c[1:]
        np.testing.assert_allclose(out, c[i] + (t - i)[:, None] * (ends[i] - c[i]), rtol=0, atol=1e-14)


def test_near_a_perfect_match_the_ascent_stops_within_a_share_of_what_the_value_lacks():
    """Two samplings of one curve (the second at a warp), n = 128 and 192: the value F of the best path is within
    1e-4 of its bound 1, and the distance goes as the square root of 1 - F, so the ascent must stop when a sweep
    gains a small share of 1 - F (POLISH_TOL), not of F: then less than 3e-5 of 1 - F remains to the ascent's
    limit (1.0e-6 and 1.2e-5 here).  A stop at the same share of F leaves 2% to 8% of it (so the case tells the two
    rules apart)."""
    def curve(s):
        return np.stack([np.cos(s) + 0.3 * np.cos(2 * s), np.sin(s) + 0.1 * np.sin(3 * s)], 1)

    for n in (128, 192):
        t = 2 * np.pi * np.arange(n) / n
        A, B = ref.lifts_of(curve(t), True), ref.lifts_of(curve(t + 0.3 * np.sin(t)), True)
        W, C = mt._weights(A, B, 0.0)
        start = mt._grid_search(C, 0, 2)
        limit = start.copy()
        cm.polish_columns(C, limit, True, 100000, 0.0, 1.7, 4)        # until a sweep gains nothing
        best = cm.column_value(C, limit)
        assert 0 < 1 - best < 1e-4
        left = []
        for tol in (mt.POLISH_TOL, mt.POLISH_TOL * best / (1 - best)):
            y = start.copy()
            cm.polish_columns(C, y, True, mt.SWEEPS, tol, 1.7, mt.EXTRAPOLATE)
            left.append((best - cm.column_value(C, y)) / (1 - best))
        assert 0 <= left[0] < 3e-5 and left[1] > 1e-2


@pytest.mark.parametrize("n", [40, 160])
def test_both_sides_start_from_the_same_polished_path(n):
    """A smooth curve against itself relabelled by s vertices (the second's vertex j the first's j + s) and turned by
    2 alpha (n = 160: the screening on coarse polygons): the best path runs from (0, n - s) to where it meets the
    second polygon's vertex 0, x = s on the first, so the first side starts at n - s with the angle -alpha and the
    other side, matching the second polygon to the first, at s with alpha (a start read at the wrong turn, or on the
    coarse polygon's vertices, lands elsewhere)."""
    t = 2 * np.pi * np.arange(n) / n
    c = np.stack([np.cos(t) + 0.3 * np.cos(2 * t), 0.6 * np.sin(t) + 0.1 * np.sin(3 * t)], 1)
    s, turned = 11 * n // 40, 0.7
    R = np.array([[np.cos(turned), -np.sin(turned)], [np.sin(turned), np.cos(turned)]])
    A, B = ref.lifts_of(c, True), ref.lifts_of(np.roll(c, -s, axis=0) @ R.T, True)
    one, other = mt._starts(A, B, True)
    (y0, angle), (x0, back) = one[0], other[0]
    assert y0 == pytest.approx(n - s, abs=0.05) and x0 == pytest.approx(s, abs=0.05)
    assert (angle + turned / 2) % np.pi == pytest.approx(0, abs=1e-2) and back == -angle


def _ellipse_lift(n, warp):
    """The unit lift of the ellipse with axes 2 and 1 sampled at n parameters t + warp sin t."""
    t = 2 * np.pi * np.arange(n) / n
    t = t + warp * np.sin(t)
    z = 2 * np.cos(t) + 1j * np.sin(t)
    e = np.roll(z, -1) - z
    return mt.unit_lift(e, np.abs(e).sum())


def test_the_geometric_jumps_speed_up_the_slow_ascent():
    """Two samplings of one ellipse: the plain ascent's crossings converge slowly to the best path (a chain of
    crossings moving together, geometrically); after 60 sweeps with a jump every 4 the value is within a hundredth
    of the plain ascent's gap to the limit (400,000 plain sweeps), never above the limit; a jump that lands short (a
    wrong factor) or never happens fails this."""
    for n, warp in ((32, 0.3), (64, 0.5)):
        W, C = mt._weights(_ellipse_lift(n, 0.0), _ellipse_lift(n, warp), 0.0)
        start = mt._grid_search(C, 0, mt.grid_points(n, n))
        limit = start.copy()
        cm.polish_columns(C, limit, True, 400000, 0.0, 1.0, 0)
        gaps = []
        for extrapolate in (0, 4):
            y = start.copy()
            cm.polish_columns(C, y, True, 60, 0.0, 1.0, extrapolate)
            gaps.append(cm.column_value(C, limit) - cm.column_value(C, y))
        assert gaps[0] > 1e-7 and -1e-13 < gaps[1] < 1e-2 * gaps[0]


def test_the_over_relaxed_ascent_takes_the_jumps_too():
    """An over-relaxed ascent whose sweeps never lower the value stays over-relaxed to the end, so the jumps must serve
    it as well: two samplings of one ellipse (n = 128), over-relaxed by 1.5, to a share 1e-7 of what the value lacks
    (:data:`curvelib.planar.matching.POLISH_TOL`): with a jump every 4 sweeps, at most half the sweeps without jumps
    (332 without, 137 with) and no further from the limit (400,000 plain sweeps); jumps taken only in plain sweeps
    (as before) give the same sweeps with and without them and fail this."""
    n = 128
    W, C = mt._weights(_ellipse_lift(n, 0.0), _ellipse_lift(n, 0.5), 0.0)
    start = mt._grid_search(C, 0, mt.grid_points(n, n))
    limit = start.copy()
    cm.polish_columns(C, limit, True, 400000, 0.0, 1.0, 0)
    sweeps, gaps = [], []
    for extrapolate in (0, 4):
        y = start.copy()
        sweeps.append(cm.polish_columns(C, y, True, mt.SWEEPS, 1e-7, 1.5, extrapolate))
        gaps.append(cm.column_value(C, limit) - cm.column_value(C, y))
    assert sweeps[1] <= sweeps[0] / 2 and -1e-13 < gaps[1] <= gaps[0]


def test_a_creeping_chain_is_followed_by_doubling_steps(rng):
    """The creep branch of the jumps (steps that do not shrink): from ``y`` along ``d = y - before`` by 2 d, 4 d, 8 d ...
    while the value rises and the order holds, against those points evaluated one by one; steps that shrink go to
    their geometric limit instead (ratio 1/2: one step more)."""
    W = rng.uniform(0.2, 1.0, (6, 8))
    C = np.empty((6, 9))
    cm.column_sums(W, C)
    y = np.array([0.0, 1.2, 2.5, 3.1, 5.0, 6.4, 8.0])
    d = np.array([0.0, 1e-4, -2e-4, 1e-4, 3e-4, -1e-4, 0.0])
    for step in (d, -d):
        trial = np.empty_like(y)
        value = cm.column_value(C, y)
        before = y - step
        reached = cm._extrapolated(C, y, before, before - step, False, value, trial)
        best, expected = value, None
        for k in range(1, 61):
            point = y + 2.0**k * (y - before)
            if np.any(np.diff(point) < 0) or not cm.column_value(C, point) > best:
                break
            best, expected = cm.column_value(C, point), point
        assert reached == best
        if expected is not None:
            np.testing.assert_array_equal(trial, expected)
        assert expected is not None or reached == value
    trial = np.empty_like(y)
    half = cm._extrapolated(C, y, y - d, y - 3 * d, False, -np.inf, trial)   # steps 2d then d: the limit is y + d
    np.testing.assert_allclose(trial, y + d, atol=1e-15)
    assert half == cm.column_value(C, trial)


def test_the_registered_pair_is_the_matched_curves(rng):
    """The registered polygons lie on the given ones (the first subdivided, the second at the matched parameters), and
    the exact distance of the pair is the reported one; the geodesic runs from the refined c1 to the registered c2."""
    c1, c2 = closed_polygon(rng, 10), closed_polygon(rng, 13)
    res = cl.geodesic_between(c1, c2, modulo_rotations=True, modulo_reparametrization=True)
    assert res.success and res.refined.shape == res.registered.shape == res.c.shape[1:]
    for given, points in ((c1, res.refined), (c2, res.registered)):
        assert cl.is_simple(points)
        segments = [(given[i], given[(i + 1) % len(given)]) for i in range(len(given))]
        for p in points:                                # every point on an edge of the given polygon
            gap = min(np.linalg.norm(p - a - np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0, 1) * (b - a))
                      for a, b in segments)
            assert gap < 1e-12
    assert cl.distance(res.refined, res.registered, modulo_rotations=True) == pytest.approx(res.distance, rel=1e-12)
    assert cl.distance(c1, c2, modulo_rotations=True, modulo_reparametrization=True) == pytest.approx(res.distance,
                                                                                                        rel=1e-12)


@pytest.mark.parametrize("bad, message", [
    (dict(c2=np.arange(15.0).reshape(5, 3) ** 1.5), "planar"),
    (dict(c1=np.array([[0.0, 0], [1, 0], [0, 1]])), "at least 4 vertices"),
    (dict(modulo_reversal=True, modulo_reparametrization=False), "needs modulo_reparametrization"),
    (dict(method="shooting"), "exact planar forms"),
    (dict(fallback=True), "no shooting method"),
    (dict(modulo_reparametrization=1), "modulo_reparametrization must be"),
    (dict(modulo_reparametrization=False), "or compare them in shape space"),
    (dict(closed=False, modulo_starting_point=True), "needs closed curves"),   # not dropped by the quotient
])
def test_bad_input_is_refused(rng, bad, message):
    kwargs = dict(c1=closed_polygon(rng, 6), c2=closed_polygon(rng, 7), modulo_reparametrization=True)
    kwargs.update(bad)
    with pytest.raises((ValueError, TypeError), match=message):
        cl.distance(**kwargs)


def test_a_matrix_of_outlines_with_different_numbers_of_points(rng):
    """distance_matrix modulo reparametrization takes polygons of different numbers of vertices, and traces in both
    directions with modulo_reversal: each entry is the pair's distance, in either order."""
    shapes = [closed_polygon(rng, n) for n in (9, 12, 7, 15, 10)]
    shapes[2] = shapes[2][::-1].copy()                          # clockwise
    options = dict(modulo_rotations=True, modulo_reparametrization=True, modulo_reversal=True)
    D = cl.distance_matrix(shapes, **options)
    assert D.shape == (5, 5) and np.all(np.diag(D) == 0)
    for i in range(5):
        for j in range(i + 1, 5):
            assert D[i, j] == pytest.approx(cl.distance(shapes[i], shapes[j], **options), rel=1e-12)
            assert D[j, i] == pytest.approx(cl.distance(shapes[j], shapes[i], **options), rel=1e-9)
    with pytest.raises(ValueError, match="turn both ways.*pass modulo_reversal=True"):
        cl.distance_matrix(shapes, modulo_rotations=True, modulo_reparametrization=True)


def _slope_of_the_sum(Y, r, cells, tangents, seed):
    """Half the squared shape-space distance (every quotient) from the polygon of the frame ``Y`` (radius ``r``) to each
    of ``cells``: its central difference along a random horizontal direction at ``Y``, and the slope that the
    logarithms ``tangents`` (``(m, k, 2)``) predict, ``-<log, V>_G`` (G = 2 |dY|^2 on frames); ``(m,)`` each."""
    from curvelib import statistics as st
    from curvelib.planar.stiefel import stiefel_exp

    options = dict(modulo_rotations=True, modulo_scaling=True, modulo_reparametrization=True)
    V = np.random.default_rng(seed).normal(size=Y.shape)
    V -= Y @ (Y.T @ V + V.T @ Y) / 2                                  # tangent: Y^T V skew
    turn = Y @ np.array([[0.0, -1.0], [1.0, 0.0]])
    V -= turn * np.sum(turn * V) / np.sum(turn * turn)                # horizontal: no rotation

    def halves(frame):
        return np.array([0.5 * cl.distance(st.polygon_of_frame(frame, r), c, **options) ** 2 for c in cells])

    eps = 1e-4
    central = (halves(stiefel_exp(Y, eps * V)([1.0])[0]) - halves(stiefel_exp(Y, -eps * V)([1.0])[0])) / (2 * eps)
    return central, -2 * np.einsum("mki,ki->m", tangents, V)


def test_the_mean_modulo_reparametrization_descends_along_its_gradient():
    """The Karcher step modulo reparametrization: its gradient (the registered logarithms projected on the mean's
    edges, sqrt(tau) per piece) against central differences of the sum of squared shape-space distances along a
    random horizontal direction (a projection by tau instead of sqrt(tau) is off by a factor of 5 here); the mean of
    cells with different numbers of vertices lowers that sum below the medoid's and below that of the mean of their
    24-gons without the quotient; its distances are those of curvelib.distance; tangent PCA runs on its tangents."""
    from curvelib import statistics as st

    outlines, _, _ = cl.datasets.load_cells()
    cells = [cl.resample(outlines[i], 24 + 4 * i) for i in range(5)]
    options = dict(modulo_rotations=True, modulo_scaling=True, modulo_reparametrization=True)
    start = st.frechet_mean(cells, modulo_reparametrization=True, max_iter=3)
    Y, r = start.frame, start.radius
    central, predicted = _slope_of_the_sum(Y, r, cells, start.tangents, seed=0)
    assert central.sum() == pytest.approx(predicted.sum(), rel=0.02), (central, predicted)
    # the mean, at a loose tolerance (its vertices keep sliding slowly along it: the sum falls by 1e-5 per step)
    mean = st.frechet_mean(cells, modulo_reparametrization=True, tol=2e-3, max_iter=60)
    assert mean.status == "converged" and len(mean.mean) in [len(c) for c in cells]     # the medoid's
    fresh = [cl.distance(mean.mean, c, **options) for c in cells]
    assert fresh == pytest.approx(mean.distances, rel=1e-9, abs=1e-12)
    medoid = min(sum(cl.distance(a, c, **options) ** 2 for c in cells) for a in cells)
    without = st.frechet_mean([cl.resample(c, 24) for c in cells]).mean      # the mean of 24-gons, vertex by vertex
    assert np.sum(mean.distances**2) < min(medoid, sum(cl.distance(without, c, **options) ** 2 for c in cells))
    pca = st.tangent_pca(mean, 2)
    assert pca.explained.sum() <= 1 and pca.shape(0, 1.0).shape == mean.mean.shape
    with pytest.raises(ValueError, match="modulo_starting_point"):
        st.frechet_mean(cells, modulo_reparametrization=True, modulo_starting_point=False)
    with pytest.raises(ValueError, match="modulo_starting_point needs closed curves"):     # open: not dropped
        st.frechet_mean(cells, closed=False, modulo_reparametrization=True, modulo_starting_point=True)


def test_the_mean_gradient_carries_the_sign_of_each_row_of_the_frame():
    """Modulo reparametrization the refined frame is a principal lift, the mean's frame need not be (the iteration
    moves it): at the mean's frame with rows negated (the same polygon, its edges the rows squared) the projected
    gradient is the one at the frame with those rows negated, and it predicts central differences of each squared
    distance there (the projection without the rows' signs gives the same gradient at both frames, which made the
    Karcher iteration climb after a few steps).  Each shape's slope, not their sum: the three nearly cancel here
    (0.118, -0.340 and 0.197 against a sum of -0.025), so an error of 0.5% in the third (seen: the prediction from its
    registration against the central difference) is 4% of the sum."""
    from curvelib import statistics as st
    from curvelib._routes import parse_options

    outlines, _, _ = cl.datasets.load_cells()
    cells = [cl.resample(outlines[i], 20 + 4 * i) for i in range(3)]
    start = st.frechet_mean(cells, modulo_reparametrization=True, max_iter=1)
    Y, r = start.frame, start.radius
    flip = np.where(np.arange(len(Y)) % 3 == 1, -1.0, 1.0)[:, None]
    assert np.array_equal(st.polygon_of_frame(flip * Y, r), st.polygon_of_frame(Y, r))
    options = dict(modulo_rotations=True, modulo_scaling=True, modulo_reparametrization=True)
    parsed = parse_options(len(Y), 2, closed=True, **options)
    polygons = st.ragged_polygon_set(cells, True)
    geometry = st.GEOMETRIES["grassmann"]
    (at_Y, _, _, _), _ = st._registered_logs(geometry, Y, r, polygons, parsed, "sweep", None)
    (at_flipped, _, _, _), _ = st._registered_logs(geometry, flip * Y, r, polygons, parsed, "sweep", None)
    np.testing.assert_allclose(at_flipped, flip * at_Y, atol=1e-12)
    central, predicted = _slope_of_the_sum(flip * Y, r, cells, at_flipped, seed=1)
    assert central == pytest.approx(predicted, rel=0.02), (central, predicted)          # each shape's slope


def test_an_iteration_whose_steps_all_raise_the_sum_stalls_at_the_last_mean(monkeypatch):
    """A Karcher step that raises the sum of squared distances is halved (down to STEP_HALVINGS times) and, if every
    fraction of it raises the sum (here the logarithms negated: every step goes uphill), the iteration stops as
    "stalled" at the mean it had, with its distances and gradient norm, instead of climbing for max_iter steps."""
    from curvelib import statistics as st

    outlines, _, _ = cl.datasets.load_cells()
    shapes = [cl.resample(outlines[i], 32) for i in range(0, 60, 6)]
    start = st.frechet_mean(shapes, max_iter=1, init=shapes[0])          # its distances: those from shapes[0]
    plain, calls = st._logs, []

    def uphill(*args):
        calls.append(1)
        out = plain(*args)
        return (-out[0],) + out[1:]

    monkeypatch.setattr(st, "_logs", uphill)
    stalled = st.frechet_mean(shapes, max_iter=25, init=shapes[0])
    assert stalled.status == "stalled" and stalled.iterations == 1
    assert len(calls) == 1 + st.STEP_HALVINGS + 1                      # the start, then each fraction tried
    from_first = [cl.distance(shapes[0], s, modulo_rotations=True, modulo_scaling=True, modulo_starting_point=True)
                  for s in shapes]
    np.testing.assert_allclose(stalled.distances, from_first, rtol=1e-9, atol=1e-12)
    assert stalled.gradient_norm == pytest.approx(start.gradient_norm, rel=1e-12) and stalled.gradient_norm > 0.1


def test_a_hinted_matching_is_measured_beside_the_search(monkeypatch):
    """A matching passed as a hint (as frechet_mean passes each shape's last registration) is measured exactly beside
    the search's: on a pair where following six starts finds a better matching than the default two, that matching
    as a hint gives its distance to the default search, and the result says the hint won."""
    from curvelib._pairs import pair_of
    from curvelib._routes import parse_options
    from curvelib.planar import matching
    from curvelib.planar.shape_space import reparametrization_route

    outlines, _, _ = cl.datasets.load_cells()
    c1, c2 = cl.resample(outlines[385], 48), cl.resample(outlines[534], 48)
    options = parse_options(48, 2, closed=True, modulo_rotations=True, modulo_scaling=True,
                            modulo_reparametrization=True)
    pair = pair_of(c1, c2, True, same_shape=False)
    default = reparametrization_route(pair, options)
    monkeypatch.setattr(matching, "SEEDS", 6)
    wider = reparametrization_route(pair, options)
    monkeypatch.undo()
    assert wider.distance < default.distance - 1e-3                 # the default search falls short here
    hinted = reparametrization_route(pair, options, hints=(wider.matching,))
    assert hinted.distance == pytest.approx(wider.distance, rel=1e-12)
    assert "hint" in hinted.found


def _threads_of_the_sides(monkeypatch):
    """The names of the threads that run the search's sides, recorded as they run."""
    names = []
    one_way = mt._one_way

    def recorded(*args):
        names.append(threading.current_thread().name)
        return one_way(*args)

    monkeypatch.setattr(mt, "_one_way", recorded)
    return names


def test_the_two_sides_run_at_once_with_the_same_numbers(rng, monkeypatch):
    """With two threads the second side runs in the helper thread while the first runs in the caller's, and the
    matchings are those of one thread, bitwise (a shared workspace or a side searched twice would differ); the
    second side matches the second polygon to the first (a side that matched the first to the second again would
    run along the wrong polygons, with other values)."""
    from curvelib._pairs import pair_of

    names = _threads_of_the_sides(monkeypatch)
    options = dict(closed=True, rotations=True)
    for n1, n2 in ((9, 9), (12, 7), (16, 21)):
        pair = pair_of(closed_polygon(rng, n1), closed_polygon(rng, n2), True, same_shape=False)
        A, B = mt.unit_lift(pair.e1, pair.L1), mt.unit_lift(pair.e2, pair.L2)
        monkeypatch.setattr(mt, "THREADS", 1)
        names.clear()
        alone = mt.candidates(A, B, **options)
        assert names == [threading.current_thread().name] * 2
        monkeypatch.setattr(mt, "THREADS", 2)
        names.clear()
        both = mt.candidates(A, B, **options)
        helper = [name for name in names if name.startswith("curvelib-matching")]
        assert len(names) == 2 and len(helper) == 1 and threading.current_thread().name in names
        assert len(alone) == len(both) == 4
        for m1, m2 in zip(alone, both):
            assert np.array_equal(m1.x, m2.x) and np.array_equal(m1.y, m2.y)
            assert (m1.angle, m1.value) == (m2.angle, m2.value)
        # each side's matchings: the first side's run along A then B, the other side's along B then A (its values
        # those of B matched to A, by the reference's own cut of the path)
        for side, (P, Q) in zip(mt._both_ways(A, B, True, True), ((A, B), (B, A))):
            assert len(side) == 2
            for m in side:
                assert (m.x[-1] - m.x[0], m.y[-1] - m.y[0]) == pytest.approx((len(P), len(Q)), abs=1e-9)
                assert ref.path_inner_product(P, Q, m.x, m.y, m.angle) == pytest.approx(m.value, rel=1e-9)
        with mt.search_threads(1):                                      # overridden in this thread only
            names.clear()
            mt.candidates(A, B, **options)
            assert names == [threading.current_thread().name] * 2
    with pytest.raises(ValueError, match="count must be 1 or 2, got 3"):
        with mt.search_threads(3):
            pass


def test_a_matrix_on_an_executor_searches_in_one_thread(rng, monkeypatch):
    """distance_matrix's tasks on an executor (its workers fill the cores) search each side in the worker's thread,
    the same numbers as in this process with the helper thread."""
    from concurrent.futures import ThreadPoolExecutor

    monkeypatch.setattr(mt, "THREADS", 2)
    names = _threads_of_the_sides(monkeypatch)
    shapes = [closed_polygon(rng, n) for n in (8, 11, 9)]
    options = dict(modulo_rotations=True, modulo_reparametrization=True)
    here = cl.distance_matrix(shapes, **options)
    assert any(name.startswith("curvelib-matching") for name in names)
    names.clear()
    with ThreadPoolExecutor(2, thread_name_prefix="worker") as pool:
        pooled = cl.distance_matrix(shapes, executor=pool, **options)
    assert names and all(name.startswith("worker") for name in names)
    assert np.array_equal(here, pooled)


def _distance_in_a_child(c1, c2):
    return cl.distance(c1, c2, modulo_rotations=True, modulo_reparametrization=True)


@pytest.mark.filterwarnings("ignore:This process .* is multi-threaded, use of fork:DeprecationWarning")
def test_a_forked_child_starts_its_own_helper_thread(rng, monkeypatch):
    """A process forked after the parent's helper thread started (a multiprocessing pool of fork) does not inherit the
    thread: it starts its own instead of waiting forever on the parent's queue."""
    import multiprocessing

    monkeypatch.setattr(mt, "THREADS", 2)
    c1, c2 = closed_polygon(rng, 10), closed_polygon(rng, 12)
    expected = _distance_in_a_child(c1, c2)
    assert mt._helper_pool is not None                               # the parent's helper is running
    with multiprocessing.get_context("fork").Pool(1) as pool:
        assert pool.apply_async(_distance_in_a_child, (c1, c2)).get(timeout=120) == expected


def test_a_matching_is_skipped_only_when_its_value_bounds_it_above_the_best(monkeypatch):
    """Closed curves modulo rotations: the exact distance of every matching the route measures is at least
    lower_bound of its value (cells at 40 points, G with and without the scaling quotient and the metric without
    1/length; a cell against itself, where F rounds to just below 1), the bound close somewhere (within 1%: it is
    not vacuous), and the route that skips by it returns what it returns measuring every matching, bitwise, while
    skipping some (a bound too high, the frames' distance 2 arccos F instead of sqrt(2) arccos F, fails)."""
    from curvelib.planar import shape_space as ss

    outlines, _, _ = cl.datasets.load_cells()
    picks = np.random.default_rng(5).choice(len(outlines), (12, 2))
    picks[0, 1] = picks[0, 0]
    plain, rule, measured, skipped = ss._measured, ss._cannot_beat, [], []

    def recorded(pair, found, options):
        solution, registered = plain(pair, found, options)
        measured.append((solution.distance, ss.lower_bound(pair, options, found.value)))
        return solution, registered

    def counted(*args):
        skipped.append(rule(*args))                             # what the route would skip
        return False                                            # measure every matching

    monkeypatch.setattr(ss, "_measured", recorded)
    for options in (dict(modulo_scaling=True), {}, dict(scale_invariant=False)):
        for i, j in picks:
            a, b = cl.resample(outlines[i], 40), cl.resample(outlines[j], 40)
            quick = cl.distance(a, b, modulo_rotations=True, modulo_reparametrization=True, **options)
            with monkeypatch.context() as m:
                m.setattr(ss, "_cannot_beat", counted)
                every = cl.distance(a, b, modulo_rotations=True, modulo_reparametrization=True, **options)
            assert quick == every, (options, i, j)
    distances, bounds = np.array(measured).T
    assert np.all(distances >= bounds * (1 - 1e-12)) and np.any(distances < 1.01 * bounds)
    assert 0 < sum(skipped) < len(skipped)
