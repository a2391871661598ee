"""Benchmarks of curvelib's O(n) kernels against direct transcriptions and dense formulas.

Run with ``make bench`` (or ``.venv/bin/python benchmarks/run.py [--quick]``).  Every line
prints the figure, the baseline measured in the same run, and their ratio; times are the
median of several repetitions.  The baselines live here, not in the library.
"""

from __future__ import annotations

import argparse
import io
import time

import numpy as np

import curvelib as cl
from curvelib.geodesic import AccelerationKernel


def repeat_times(fn, repeat=7, number=1):
    """The time of one call of ``fn``, from ``repeat`` runs of ``number`` calls each: ``(median, minimum)``.

    On a shared virtual machine interference only adds time, so the minimum is the steadier figure;
    the median says what a call typically costs while the machine is as busy as it is.
    """
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number)
    return float(np.median(times)), float(np.min(times))


def median_time(fn, repeat=7, number=1):
    return repeat_times(fn, repeat, number)[0]


def baseline_acceleration(c, u):
    """Direct numpy transcription of Theorem 4.8: (n, d) edges, one temporary per term, cumsum."""
    d = c.shape[1]
    e = np.roll(c, -1, axis=0) - c
    du = np.roll(u, -1, axis=0) - u
    ell = np.linalg.norm(e, axis=1)
    L = ell.sum()
    g_cu = np.sum(np.sum(du * e, axis=1) / ell) / L
    g_uu = np.sum(np.sum(du * du, axis=1) / ell) / L
    w = (np.sum(e * du, axis=1) / ell**3)[:, None] * du - 0.5 * (np.sum(du * du, axis=1) / ell**3)[:, None] * e
    pw = w - (w * ell[:, None]).sum(axis=0) / L
    k = pw * ell[:, None]
    S = np.concatenate([np.zeros((1, d)), np.cumsum(k, axis=0)[:-1]])
    S -= S.mean(axis=0)
    return g_cu * u - 0.5 * g_uu * c + S


def baseline_open_acceleration(c, u):
    """Direct transcription of Theorem 4.8 for open polygons (Remark 4.4): n - 1 edges, no pi_0, trapezoid centroid."""
    d = c.shape[1]
    e, du = np.diff(c, axis=0), np.diff(u, axis=0)
    ell = np.linalg.norm(e, axis=1)
    L = ell.sum()
    g_cu = np.sum(np.sum(du * e, axis=1) / ell) / L
    g_uu = np.sum(np.sum(du * du, axis=1) / ell) / L
    w = (np.sum(e * du, axis=1) / ell**3)[:, None] * du - 0.5 * (np.sum(du * du, axis=1) / ell**3)[:, None] * e
    S = np.concatenate([np.zeros((1, d)), np.cumsum(w * ell[:, None], axis=0)])
    weights = np.ones(len(c))
    weights[[0, -1]] = 0.5
    S -= weights @ S / weights.sum()
    return g_cu * u - 0.5 * g_uu * c + S


def smooth_curve(n, d=2):
    th = 2 * np.pi * np.arange(n) / n
    c = np.zeros((n, d))
    c[:, 0] = np.cos(th) + 0.3 * np.cos(3 * th)
    c[:, 1] = np.sin(th) + 0.2 * np.sin(2 * th)
    u = np.zeros((n, d))
    u[:, 0] = 0.4 * np.sin(2 * th)
    u[:, 1] = 0.3 * np.cos(3 * th)
    return c - c.mean(0), u - u.mean(0)


def bench_acceleration(sizes):
    print("\n## geodesic_acceleration (Theorem 4.8), d = 2")
    print(f"{'n':>9} {'curvelib ms':>12} {'ns/vertex':>10} {'baseline ms':>12} {'ratio':>7} {'kernel ns/vertex':>17}")
    rows = []
    for n in sizes:
        c, u = smooth_curve(n)
        ccm, ucm = np.ascontiguousarray(c.T), np.ascontiguousarray(u.T)
        kernel = AccelerationKernel(2, n)  # as inside shoot: buffers reused across evaluations
        np.testing.assert_allclose(kernel(ccm, ucm)[0].T, baseline_acceleration(c, u), rtol=1e-9, atol=1e-9)
        rep = 7 if n >= 10**6 else 21
        t_api = median_time(lambda: cl.geodesic_acceleration(c, u), repeat=rep)
        t_kernel = median_time(lambda: kernel(ccm, ucm), repeat=rep)
        t_base = median_time(lambda: baseline_acceleration(c, u), repeat=rep)
        rows.append((n, t_kernel, t_base))
        print(f"{n:>9} {1e3 * t_api:>12.3f} {1e9 * t_api / n:>10.1f} {1e3 * t_base:>12.3f} {t_base / t_kernel:>7.2f}"
              f" {1e9 * t_kernel / n:>17.1f}")
    ns, tk, tb = np.array(rows).T
    slope = np.polyfit(np.log(ns), np.log(tk), 1)[0]
    slope_b = np.polyfit(np.log(ns), np.log(tb), 1)[0]
    print(f"fitted exponent of the kernel (time ~ n^p): p = {slope:.3f}; baseline p = {slope_b:.3f}")
    # Memory-traffic floor: the kernel must read c and u and write the result (3 * 2 doubles per vertex).
    bw = measure_bandwidth()
    floor = 48 / bw * 1e9
    print(f"memory bandwidth (numpy copy) ~ {bw / 1e9:.1f} GB/s: reading c, u and writing the result "
          f"takes >= {floor:.2f} ns/vertex; the kernel at n = {int(ns[-1])} is {1e9 * tk[-1] / ns[-1] / floor:.0f}x that floor")
    print("(ratio = baseline / the compiled coordinate-major kernel as used inside shoot, buffers reused; the API "
          "column adds\n input validation and fresh buffers, the kernel reading and writing transposed views)")


def bench_family_acceleration(sizes):
    print("\n## geodesic_acceleration of the elastic family G^(a,b) (curvelib.elastic, compiled), d = 2")
    print("the public call for the paper's metric (Theorem 4.8), for a = b = 1 through the family's kernel and for a "
          "generic member, beside the numpy transcription of Theorem 4.8; ratios to that transcription")
    print(f"{'n':>9} {'Theorem 4.8 ms':>15} {'a = b = 1 ms':>13} {'a = 2, b = 0.7 ms':>18} {'numpy ms':>9} "
          f"{'numpy / a=b':>12} {'numpy / generic':>16} {'generic / Thm 4.8':>18}")
    rows = []
    for n in sizes:
        c, u = smooth_curve(n)
        rep = 5 if n >= 10**6 else 15
        t_paper = median_time(lambda: cl.geodesic_acceleration(c, u), repeat=rep)
        t_equal = median_time(lambda: cl.geodesic_acceleration(c, u, a=1.0, b=1.0), repeat=rep)
        t_generic = median_time(lambda: cl.geodesic_acceleration(c, u, a=2.0, b=0.7), repeat=rep)
        t_base = median_time(lambda: baseline_acceleration(c, u), repeat=rep)
        rows.append((n, t_generic))
        print(f"{n:>9} {1e3 * t_paper:>15.2f} {1e3 * t_equal:>13.2f} {1e3 * t_generic:>18.2f} {1e3 * t_base:>9.2f} "
              f"{t_base / t_equal:>12.1f} {t_base / t_generic:>16.1f} {t_generic / t_paper:>18.2f}")
    ns, tg = np.array(rows).T
    print(f"fitted exponent of the family's public call: p = {np.polyfit(np.log(ns), np.log(tg), 1)[0]:.3f}")


def bench_open_acceleration(n):
    print("\n## geodesic_acceleration for open polygons (Remark 4.4) beside closed ones, d = 2")
    c, u = smooth_curve(n)
    weights = np.ones(n)
    weights[[0, -1]] = 0.5
    co, uo = c - weights @ c / weights.sum(), u - weights @ u / weights.sum()
    rows = {}
    for closed, (cc, uu), baseline in ((True, (c, u), baseline_acceleration), (False, (co, uo), baseline_open_acceleration)):
        ccm, ucm = np.ascontiguousarray(cc.T), np.ascontiguousarray(uu.T)
        kernel = AccelerationKernel(2, n, closed)
        np.testing.assert_allclose(kernel(ccm, ucm)[0].T, baseline(cc, uu), rtol=1e-9, atol=1e-9)
        rows[closed] = (median_time(lambda: kernel(ccm, ucm), repeat=7), median_time(lambda: baseline(cc, uu), repeat=7))
    for closed, (tk, tb) in rows.items():
        print(f"{'closed' if closed else 'open':>7}: kernel {1e9 * tk / n:.1f} ns/vertex, direct transcription "
              f"{1e9 * tb / n:.1f} ns/vertex, ratio {tb / tk:.2f}")
    print(f"n = {n}: open/closed kernel time {rows[False][0] / rows[True][0]:.2f}; speed-up ratios open/closed "
          f"{(rows[False][1] / rows[False][0]) / (rows[True][1] / rows[True][0]):.2f}")


def bench_rotations(n=2000):
    print("\n## horizontal_projection (Remark 4.3), d = 3")
    from curvelib.verification.dense import dense_horizontal_projection

    rng = np.random.default_rng(0)
    c, u = smooth_curve(n, 3)
    c[:, 2] = 0.3 * np.sin(3 * 2 * np.pi * np.arange(n) / n)
    u = rng.normal(size=c.shape)
    t_fast = median_time(lambda: cl.horizontal_projection(c, u), repeat=9)
    m = 300
    t_dense = median_time(lambda: dense_horizontal_projection(c[::n // m], u[::n // m]), repeat=3)
    t_fast_m = median_time(lambda: cl.horizontal_projection(c[::n // m], u[::n // m]), repeat=9)
    print(f"n = {n}: {1e3 * t_fast:.2f} ms; n = {m}: {1e3 * t_fast_m:.2f} ms, dense (nd x nd) reference "
          f"{1e3 * t_dense:.1f} ms (ratio {t_dense / t_fast_m:.0f}x)")


def naive_shooting_distance(c1, c2, tol=1e-10, max_iter=25):
    """The naive boundary value solver: Newton with a dense forward-difference Jacobian (n d + 1 shots per step)."""
    n, d = c1.shape
    c1, c2 = c1 - c1.mean(0), c2 - c2.mean(0)
    size = np.abs(c2).max()

    def F(u):
        return (cl.shoot(c1, u.reshape(n, d), [0.0, 1.0], rtol=1e-12, atol=1e-14).c[-1] - c2).ravel() / size

    u = (c2 - c1).ravel()
    r = F(u)
    for _ in range(max_iter):
        if np.abs(r).max() <= tol:
            break
        eps = 1e-7 * max(np.abs(u).max(), 1.0)
        J = np.column_stack([(F(u + eps * e) - r) / eps for e in np.eye(n * d)])
        u = u + np.linalg.lstsq(J, -r, rcond=None)[0]
        r = F(u)
    return float(np.sqrt(cl.metric(c1, u.reshape(n, d), u.reshape(n, d))))


def bench_distances(n=256):
    print("\n## geodesic distances by the shooting method (curvelib.distances), d = 3")
    th = 2 * np.pi * np.arange(n) / n
    c1 = np.stack([np.cos(th) + 0.3 * np.cos(3 * th), np.sin(th) + 0.2 * np.sin(2 * th), 0.3 * np.sin(3 * th)], 1)
    c2 = np.stack([1.2 * np.cos(th), 0.9 * np.sin(th) + 0.2 * np.cos(2 * th), 0.1 * np.cos(2 * th)], 1)
    t0 = time.perf_counter()
    res = cl.geodesic_between(c1, c2)
    t_newton = time.perf_counter() - t0
    print(f"d = 3, n = {n}: Newton-GMRES with exact directional derivatives {t_newton:.2f} s ({res.iterations} steps, "
          f"{res.message.split('(')[-1].rstrip(')')}), distance {res.distance:.10f}")
    m = 32
    t0 = time.perf_counter()
    small = cl.geodesic_between(c1[::n // m], c2[::n // m])
    t_small = time.perf_counter() - t0
    t0 = time.perf_counter()
    naive = naive_shooting_distance(c1[::n // m], c2[::n // m])
    t_naive = time.perf_counter() - t0
    print(f"d = 3, n = {m}: Newton-GMRES {t_small:.3f} s, naive Newton with a finite-difference Jacobian "
          f"({3 * m + 1} shots per step) {t_naive:.2f} s: ratio {t_naive / t_small:.0f}x; distances agree to "
          f"{abs(naive - small.distance) / small.distance:.1e}")


def planar_pair(n, seed=0):
    """Two closed planar polygons with noise (not only smooth ones), n vertices."""
    rng = np.random.default_rng(seed)
    th = 2 * np.pi * np.arange(n) / n
    p1 = np.stack([np.cos(th) + 0.3 * np.cos(3 * th), np.sin(th) + 0.2 * np.sin(2 * th)], 1)
    p2 = np.stack([1.2 * np.cos(th), 0.9 * np.sin(th) + 0.2 * np.cos(2 * th)], 1)
    return p1 + 0.004 * rng.normal(size=p1.shape), p2 + 0.004 * rng.normal(size=p2.shape)


def _busy_other_core(seconds):
    """A second process that keeps the other core busy (numpy on small and large arrays) for ``seconds``."""
    import subprocess
    import sys

    code = ("import numpy as np, time\nt = time.time()\na = np.random.rand(400, 400)\n"
            f"while time.time() - t < {seconds}:\n    a = a @ a.T; a /= np.abs(a).max()\n")
    return subprocess.Popen([sys.executable, "-c", code])


def bench_planar_distances(sizes=(64, 256), shooting=True):
    print("\n## exact planar distances (curvelib.planar), each also as a multiple of one metric evaluation")
    print("median and minimum of 9 repeats; noisy polygons (an ellipse-like pair with noise 0.004) and, below, random")
    print("polygons (standard normal vertices)")
    print(f"{'n':>5} {'shapes':>7} {'metric us':>13} {'closed ms':>13} {'x metric':>9} {'mod rot ms':>13} {'x metric':>9} "
          f"{'open ms':>13} {'x metric':>9} {'all quotients ms':>17}")
    rows = {}
    for n in sizes:
        noisy = planar_pair(n)
        for kind, (c1, c2) in (("noisy", noisy), ("random", np.random.default_rng(1).normal(size=(2, n, 2)))):
            h = np.random.default_rng(1).normal(size=c1.shape)
            o1, o2 = np.vstack([c1, c1[:1]]), np.vstack([c2, c2[:1]])
            t_metric = repeat_times(lambda: cl.metric(c1, h, h), repeat=9, number=200)
            t_closed = repeat_times(lambda: cl.distance(c1, c2), repeat=9, number=3)
            t_rot = repeat_times(lambda: cl.distance(c1, c2, modulo_rotations=True), repeat=9, number=10)
            t_open = repeat_times(lambda: cl.distance(o1, o2, closed=False), repeat=9, number=20)
            t_all = repeat_times(lambda: cl.distance(c1, c2, modulo_rotations=True, modulo_scaling=True,
                                                     modulo_starting_point=True), repeat=9, number=3)
            if kind == "noisy":
                rows[n] = tuple(t[0] for t in (t_metric, t_closed, t_rot, t_open, t_all))

            def pair(t, scale, digits):
                return f"{scale * t[0]:.{digits}f}/{scale * t[1]:.{digits}f}"

            print(f"{n:>5} {kind:>7} {pair(t_metric, 1e6, 1):>13} {pair(t_closed, 1e3, 2):>13} "
                  f"{t_closed[0] / t_metric[0]:>9.0f} {pair(t_rot, 1e3, 3):>13} {t_rot[0] / t_metric[0]:>9.0f} "
                  f"{pair(t_open, 1e3, 3):>13} {t_open[0] / t_metric[0]:>9.0f} {pair(t_all, 1e3, 2):>17}")
    busy = _busy_other_core(60)
    try:
        time.sleep(1.0)
        for n in sizes:
            c1, c2 = planar_pair(n)
            h = np.random.default_rng(1).normal(size=c1.shape)
            o1, o2 = np.vstack([c1, c1[:1]]), np.vstack([c2, c2[:1]])
            t_metric = median_time(lambda: cl.metric(c1, h, h), repeat=5, number=200)
            t_closed = median_time(lambda: cl.distance(c1, c2), repeat=5, number=3)
            t_rot = median_time(lambda: cl.distance(c1, c2, modulo_rotations=True), repeat=5, number=10)
            t_open = median_time(lambda: cl.distance(o1, o2, closed=False), repeat=5, number=20)
            print(f"n = {n}, a second process busy on the other core (noisy pair, medians): metric {1e6 * t_metric:.1f} us "
                  f"(x{t_metric / rows[n][0]:.2f} of idle), closed {1e3 * t_closed:.2f} ms (x{t_closed / rows[n][1]:.2f}), "
                  f"modulo rotations {1e3 * t_rot:.3f} ms (x{t_rot / rows[n][2]:.2f}), open {1e3 * t_open:.3f} ms "
                  f"(x{t_open / rows[n][3]:.2f})")
    finally:
        busy.kill()
    if shooting:
        n = sizes[-1]
        c1, c2 = planar_pair(n)
        exact = cl.geodesic_between(c1, c2)
        t0 = time.perf_counter()
        shot = cl.geodesic_between(c1, c2, method="shooting")
        t_shot = time.perf_counter() - t0
        print(f"n = {n}: the shooting method {t_shot:.2f} s ({shot.status}), the exact closed form {1e3 * rows[n][1]:.2f} ms:"
              f" ratio {t_shot / rows[n][1]:.0f}x; distances agree to {abs(shot.distance - exact.distance) / exact.distance:.1e}")
    # validation: the public functions against the compiled kernels (or the routes) they call on validated values
    from curvelib import _compiled as compiled
    from curvelib._pairs import pair_of
    from curvelib._routes import parse_options

    n = 64
    c1, c2 = planar_pair(n)
    h = np.random.default_rng(1).normal(size=c1.shape)
    o1, o2 = np.vstack([c1, c1[:1]]), np.vstack([c2, c2[:1]])
    signs = np.empty(n)
    t_api = median_time(lambda: cl.metric(c1, h, h), repeat=7, number=200)
    t_kernel = median_time(lambda: compiled.planar_metric_sums(c1, h, h, True), repeat=7, number=200)
    open_pair = pair_of(o1, o2, False)
    t_open_api = median_time(lambda: cl.distance(o1, o2, closed=False), repeat=7, number=100)
    t_open_kernel = median_time(lambda: compiled.open_lift_distance(open_pair.e1, open_pair.e2, open_pair.L1,
                                                                    open_pair.L2, True, False, signs), repeat=7, number=100)
    closed_pair, closed_options = pair_of(c1, c2, True), parse_options(n, 2)
    route = cl.distances.ROUTES[closed_options.route].solve
    t_closed_api = median_time(lambda: cl.distance(c1, c2), repeat=7, number=20)
    t_closed_route = median_time(lambda: route(closed_pair, closed_options), repeat=7, number=20)
    t_pair = median_time(lambda: pair_of(c1, c2, True), repeat=7, number=200)
    t_acc_api = median_time(lambda: cl.geodesic_acceleration(c1 - c1.mean(0), h - h.mean(0)), repeat=7, number=100)
    kernel = AccelerationKernel(2, n)
    ccm, hcm = np.ascontiguousarray((c1 - c1.mean(0)).T), np.ascontiguousarray((h - h.mean(0)).T)
    t_acc = median_time(lambda: kernel(ccm, hcm), repeat=7, number=100)
    print(f"validation at n = {n}: metric {1e6 * t_api:.1f} us against its compiled kernel {1e6 * t_kernel:.1f} us; "
          f"open distance {1e6 * t_open_api:.1f} us against its kernel {1e6 * t_open_kernel:.1f} us; "
          f"closed distance {1e6 * t_closed_api:.1f} us against its route on a validated pair {1e6 * t_closed_route:.1f} us "
          f"(the validated pair alone {1e6 * t_pair:.1f} us); "
          f"geodesic_acceleration {1e6 * t_acc_api:.1f} us against its kernel {1e6 * t_acc:.1f} us")


def bench_stiefel_logarithms(samples=20):
    print("\n## Stiefel logarithm (Euclidean metric), n = 64: the quaternion scan against Newton and Mataigne et al.")
    from curvelib.planar import stiefel_exp, stiefel_log
    from curvelib.verification.stiefel_references import mataigne_log, newton_log

    rng = np.random.default_rng(3)
    print(f"{'length':>7} {'scan ms':>8} {'ok':>4} {'Newton ms':>10} {'ok':>4} {'Mataigne ms':>12} {'ok':>4} "
          f"{'scan shorter than Newton':>25}")
    for length in (0.5, 1.5, 2.5, 3.0, 3.5):
        times, oks, shorter = {"scan": 0.0, "newton": 0.0, "mataigne": 0.0}, {"scan": 0, "newton": 0, "mataigne": 0}, 0
        for _ in range(samples):
            Y1 = np.linalg.qr(rng.normal(size=(64, 2)))[0]
            V = rng.normal(size=(64, 2))
            V -= Y1 @ (Y1.T @ V + V.T @ Y1) / 2
            Y2 = stiefel_exp(Y1, V * (length / np.linalg.norm(V)))([1.0])[0]
            t0 = time.perf_counter()
            log = stiefel_log(Y1, Y2)
            times["scan"] += time.perf_counter() - t0
            oks["scan"] += log.success
            t0 = time.perf_counter()
            _, d_newton, ok, _ = newton_log(Y1, Y2)
            times["newton"] += time.perf_counter() - t0
            oks["newton"] += ok
            shorter += ok and log.distance < d_newton - 1e-9
            t0 = time.perf_counter()
            oks["mataigne"] += mataigne_log(Y1, Y2)[2]
            times["mataigne"] += time.perf_counter() - t0
        print(f"{length:>7.1f} {1e3 * times['scan'] / samples:>8.2f} {oks['scan']:>4} {1e3 * times['newton'] / samples:>10.2f} "
              f"{oks['newton']:>4} {1e3 * times['mataigne'] / samples:>12.2f} {oks['mataigne']:>4} {shorter:>25}")
    print(f"(of {samples} random pairs per length; 'ok' = converged; past pi the generating geodesic need not be the "
          "shortest, and Newton converges to the one near its start)")


def bench_sign_search(pairs=1000):
    print(f"\n## the sign sweep against all patterns: {pairs} random pairs, n = 4 to 14")
    from curvelib.planar import planar_distance
    from curvelib.verification.dense import random_polygon

    rng = np.random.default_rng(4)
    hits = {False: 0, True: 0}
    worst = {False: 0.0, True: 0.0}
    t0 = time.perf_counter()
    for k in range(pairs):
        n = int(rng.integers(4, 15))
        c1, c2 = random_polygon(rng, n, 2), 1.3 * random_polygon(rng, n, 2)
        if k % 3 == 0:
            c2 = c2 @ cl.rotation_matrix(rng.uniform(0, 2 * np.pi)).T
        for rot in (False, True):
            best = planar_distance(c1, c2, modulo_rotations=rot, sign_search="exhaustive").distance
            sweep = planar_distance(c1, c2, modulo_rotations=rot, sign_search="sweep").distance
            hits[rot] += sweep <= best * (1 + 1e-12)
            worst[rot] = max(worst[rot], sweep / best - 1)
    print(f"without the rotation quotient (Stiefel): {hits[False]}/{pairs} optimal, largest excess {worst[False]:.1e}; "
          f"modulo rotations (Grassmannian): {hits[True]}/{pairs}, largest excess {worst[True]:.1e} "
          f"({time.perf_counter() - t0:.0f} s)")


def bench_cells(n=64, full=True):
    print(f"\n## real outlines: the 650 cells at n = {n}, modulo rotations, scaling and starting point")
    from concurrent.futures import ProcessPoolExecutor

    outlines, _, _ = cl.datasets.load_cells()
    polygons = [cl.resample(o, n) for o in outlines]
    quotients = dict(modulo_rotations=True, modulo_scaling=True, modulo_starting_point=True)
    h = np.random.default_rng(1).normal(size=polygons[0].shape)
    t_metric = median_time(lambda: cl.metric(polygons[0], h, h), repeat=7, number=200)
    t_pair = median_time(lambda: cl.distance(polygons[0], polygons[1], **quotients), repeat=7, number=3)
    print(f"one pair: {1e3 * t_pair:.2f} ms ({t_pair / t_metric:.0f} metric evaluations of {1e6 * t_metric:.1f} us)")
    sample = polygons[:100]
    t0 = time.perf_counter()
    mean = cl.frechet_mean(sample)
    print(f"Frechet mean of 100 cells: {time.perf_counter() - t0:.1f} s, {mean.status} in {mean.iterations} steps "
          f"(gradient norm {mean.gradient_norm:.1e})")
    def timed_matrix(shapes, processes):
        """The distance matrix of ``shapes`` and its wall time, in this process or in worker processes."""
        t0 = time.perf_counter()
        if processes == 1:
            D = cl.distance_matrix(shapes, progress=False, **quotients)
        else:
            with ProcessPoolExecutor(processes) as pool:
                D = cl.distance_matrix(shapes, executor=pool, progress=False, **quotients)
        return D, time.perf_counter() - t0

    subset = polygons[:80]
    (D_one, t_one), (D_two, t_two) = timed_matrix(subset, 1), timed_matrix(subset, 2)
    pairs = len(subset) * (len(subset) - 1) // 2
    print(f"{len(subset)} cells ({pairs} pairs): one process {t_one:.1f} s, two worker processes {t_two:.1f} s "
          f"(speed-up {t_one / t_two:.2f}x; the matrices agree to {np.abs(D_one - D_two).max():.0e})")
    if full:
        D, t_full = timed_matrix(polygons, 2)
        pairs = len(polygons) * (len(polygons) - 1) // 2
        print(f"all 650 cells ({pairs} pairs), two worker processes: {t_full / 60:.1f} min, {pairs / t_full:.0f} pairs/s "
              f"(symmetric {np.allclose(D, D.T)}, largest distance {D.max():.3f})")


def measure_bandwidth(n=2 * 10**7):
    a = np.ones(n)
    b = np.empty(n)
    t = median_time(lambda: np.copyto(b, a), repeat=5)
    return 2 * a.nbytes / t


def bench_shape_space(sizes=(32, 64, 128), pairs=10, growth=(32, 64, 128, 256, 512, 1024), srv_pairs=3):
    print("\n## shape space: distances modulo reparametrization (curvelib.planar.shape_space), pairs of cells, every "
          "quotient")
    print("beside the distance modulo the starting vertex (vertex i against vertex i, the same numbers of vertices), "
          "fdasrsf's elastic (SRV) distance on the first pairs (another metric, the same quotients: its cost, and the "
          "ratio to curvelib's on those pairs), how often "
          "the search from the second polygon's side finds the better matching, and the search's shortfall: how much "
          "longer than with 6 starts followed instead of the default")
    from srv_baseline import available, srv_distance

    from curvelib.planar import matching

    outlines, _, _ = cl.datasets.load_cells()
    pick = np.random.default_rng(3).choice(len(outlines), 2 * pairs, replace=False)
    every = dict(modulo_rotations=True, modulo_scaling=True)
    srv = available()
    if not srv:
        print("(fdasrsf is not installed: pip install -e '.[bench]' for its column)")
    print(f"(reparam: with the search's two sides in two threads, matching.THREADS = {matching.THREADS}; one thread: "
          "the same pairs one side after the other, the same distances; each pair the best of 3 calls back to back, "
          "with two threads, then with one, fdasrsf's the same way: interference only adds time)")
    print(f"{'n':>5} {'reparam ms/pair':>16} {'one thread':>11} {'starting point ms':>18} {'ratio':>7} {'fdasrsf ms':>11} "
          f"{'ours on those':>14} {'fdasrsf/ours':>13} {'one thread':>11} {'mean d':>8} {'mean d without':>15} "
          f"{'second side better':>19} {'6 starts: longer in':>20} {'by at most':>11}")
    for n in sizes:
        cells = [cl.resample(outlines[i], n) for i in pick]
        couples = [(cells[2 * k], cells[2 * k + 1]) for k in range(pairs)]
        cl.distance(*couples[0], modulo_reparametrization=True, **every)                 # compiled once
        d, each, alone = np.empty(pairs), np.empty(pairs), np.empty(pairs)
        for k, (a, b) in enumerate(couples):
            def reparam():
                return cl.distance(a, b, modulo_reparametrization=True, **every)
            d[k] = reparam()
            each[k] = repeat_times(reparam, repeat=3)[1]
            with matching.search_threads(1):
                same = reparam()
                alone[k] = repeat_times(reparam, repeat=3)[1]
            assert same == d[k], (n, k, same, d[k])
        t_reparam = each.mean()
        t0 = time.perf_counter()
        d0 = np.array([cl.distance(a, b, modulo_starting_point=True, **every) for a, b in couples])
        t_plain = (time.perf_counter() - t0) / pairs
        if srv:
            t_srv = np.mean([repeat_times(lambda a=a, b=b: srv_distance(a, b), repeat=3)[1]
                             for a, b in couples[:srv_pairs]])
            # the ratio on the same pairs: the first ones, whose cost may differ from the mean of all
            srv_columns = f"{1e3 * t_srv:>11.0f} {1e3 * each[:srv_pairs].mean():>14.1f} " \
                          f"{t_srv / each[:srv_pairs].mean():>13.0f} {t_srv / alone[:srv_pairs].mean():>11.0f}"
        else:
            srv_columns = f"{'-':>11} {'-':>14} {'-':>13} {'-':>11}"
        second = 0
        for a, b in couples:                  # the values of the two sides' searches, lifts as the route builds them
            A, B = (matching.unit_lift(*_lift_parts(c)) for c in (a, b))
            one, other = (max(m.value for m in side) for side in matching._both_ways(A, B, True, True))
            second += other > one * (1 + 1e-12)
        seeds = matching.SEEDS
        try:
            matching.SEEDS = 6
            d6 = np.array([cl.distance(a, b, modulo_reparametrization=True, **every) for a, b in couples])
        finally:
            matching.SEEDS = seeds
        print(f"{n:>5} {1e3 * t_reparam:>16.1f} {1e3 * alone.mean():>11.1f} {1e3 * t_plain:>18.2f} "
              f"{t_reparam / t_plain:>7.0f} {srv_columns} "
              f"{d.mean():>8.4f} {d0.mean():>15.4f} {second:>16}/{pairs} {int(np.sum(d > d6 + 1e-9)):>17}/{pairs} "
              f"{np.max(d - d6):>11.1e}")
    # how the cost grows with n: one pair of cells resampled, the best of three runs
    a, b = outlines[pick[0]], outlines[pick[1]]
    times = []
    for n in growth:
        first, second = cl.resample(a, n), cl.resample(b, n)
        times.append(repeat_times(lambda: cl.distance(first, second, modulo_reparametrization=True, **every),
                                  repeat=3)[1])
    exponent = np.polyfit(np.log(growth), np.log(times), 1)[0]
    print("cost against n (one pair, every quotient): " + ", ".join(f"n = {n}: {1e3 * t:.0f} ms"
                                                                    for n, t in zip(growth, times))
          + f"; fitted exponent {exponent:.2f}")


def bench_shape_space_matrix(cells=None, processes=2):
    """The distance matrix of the shipped cells (all 650, or the first ``cells``) modulo rotations, scaling and
    reparametrization at the chapter's n = 48, on worker processes, beside the shipped kNN benchmark's sample of it."""
    import json
    from pathlib import Path

    from cells_knn import timed_matrices
    from shape_space_knn import N_VERTICES, VARIANTS

    name = "H1 mod rotations, scaling, reparametrization"
    outlines, _, _ = cl.datasets.load_cells()
    polygons = [cl.resample(o, N_VERTICES) for o in outlines[:cells]]
    pairs = len(polygons) * (len(polygons) - 1) // 2
    print(f"\n## shape space: the matrix of {len(polygons)} cells at n = {N_VERTICES} ({pairs} pairs), {name}, "
          f"{processes} worker processes")
    matrices, seconds = timed_matrices(polygons, {name: VARIANTS[name]}, processes)
    D, seconds = matrices[name], seconds[name]
    shipped = json.loads((Path(__file__).parent.parent / "book/data/shape_space_knn.json").read_text())
    sample = [(i, j, d) for i, j, d in shipped["results"][name]["sample"] if max(i, j) < len(polygons)]
    against = (f"the {len(sample)} entries that book/data/shape_space_knn.json samples agree to "
               f"{max(abs(D[i, j] - d) for i, j, d in sample):.1e}" if sample else
               "book/data/shape_space_knn.json samples none of these entries")
    print(f"{seconds / 60:.1f} min, {pairs / seconds:.0f} pairs/s ({1e3 * processes * seconds / pairs:.1f} ms per pair "
          f"and process); symmetric {np.array_equal(D, D.T)}; {against}")


def bench_shape_space_mean(groups=5, cells=5):
    print("\n## the mean modulo reparametrization (curvelib.frechet_mean), tol 1e-3: random groups of cells of 28, 32 "
          "and 36 points; the step length of Barzilai-Borwein (default) beside the plain Karcher step (LONGEST_STEP = 1)")
    from curvelib import statistics as st

    outlines, _, _ = cl.datasets.load_cells()
    rng = np.random.default_rng(4)
    print(f"{'group':>6} {'steps':>6} {'evaluations':>12} {'s':>6} {'sum':>10}   {'plain steps':>12} {'evaluations':>12} "
          f"{'s':>6} {'sum':>10} {'evaluations ratio':>18}")
    plain, longest = st._registered_logs, st.LONGEST_STEP
    for g in range(groups):
        pick = rng.choice(len(outlines), cells, replace=False)
        shapes = [cl.resample(outlines[i], 28 + 4 * (k % 3)) for k, i in enumerate(pick)]
        row = []
        for cap in (longest, 1.0):
            calls = [0]

            def counted(*args, calls=calls):
                calls[0] += 1
                return plain(*args)

            st._registered_logs, st.LONGEST_STEP = counted, cap
            try:
                t0 = time.perf_counter()
                res = cl.frechet_mean(shapes, modulo_reparametrization=True, tol=1e-3, max_iter=300)
                seconds = time.perf_counter() - t0
            finally:
                st._registered_logs, st.LONGEST_STEP = plain, longest
            row.append((res.iterations, calls[0], seconds, float(np.sum(res.distances**2)), res.status))
        (i1, e1, s1, d1, _), (i2, e2, s2, d2, _) = row
        print(f"{g:>6} {i1:>6} {e1:>12} {s1:>6.1f} {d1:>10.6f}   {i2:>12} {e2:>12} {s2:>6.1f} {d2:>10.6f} {e2 / e1:>18.2f}")


def _lift_parts(c):
    """The complex edges and the length of a closed planar polygon (the arguments of matching.unit_lift)."""
    z = c[:, 0] + 1j * c[:, 1]
    e = np.roll(z, -1) - z
    return e, float(np.abs(e).sum())


def bench_velocity(n=4096):
    print("\n## velocity (extended cometric applied to a covector), d = 2")
    rng = np.random.default_rng(0)
    c, _ = smooth_curve(n)
    alpha = rng.normal(size=(n, 2))
    K = cl.extended_cometric(c)
    np.testing.assert_allclose(cl.velocity(c, alpha), K @ alpha, atol=1e-12 * np.abs(K @ alpha).max())
    t_fast = median_time(lambda: cl.velocity(c, alpha), repeat=15, number=5)
    t_matvec = median_time(lambda: K @ alpha, repeat=15, number=5)
    t_dense = median_time(lambda: cl.extended_cometric(c) @ alpha, repeat=5)
    print(f"n = {n}: velocity {1e6 * t_fast:.1f} us; dense K @ alpha {1e6 * t_matvec:.1f} us (ratio {t_matvec / t_fast:.0f}x);"
          f" forming K and multiplying {1e3 * t_dense:.1f} ms (ratio {t_dense / t_fast:.0f}x)")


def bench_shoot(n=10**5):
    print("\n## shoot, d = 2")
    c, u = smooth_curve(n)
    t0 = time.perf_counter()
    res = cl.shoot(c, u, [0.0, 1.0], rtol=1e-8)
    wall = time.perf_counter() - t0
    ccm, ucm = np.ascontiguousarray(c.T), np.ascontiguousarray(u.T)
    kernel = AccelerationKernel(2, n)
    t_rhs = median_time(lambda: kernel(ccm, ucm), repeat=7)
    print(f"n = {n}, T = 1, rtol = 1e-8: {wall:.2f} s, status {res.status}, {res.nfev} rhs evaluations, "
          f"{1e3 * wall / res.nfev:.2f} ms per evaluation (acceleration alone {1e3 * t_rhs:.2f} ms)")
    # The exact scale normalisation (powers of two) costs O(n) once per call: shoot at scale 1 and at
    # scales 1e-300 and 1e300 (the same geodesic, scaled) should take the same time.
    times = {}
    for scale in (1.0, 1e-300, 1e300):
        times[scale] = median_time(lambda s=scale: cl.shoot(s * c, s * u, [0.0, 1.0], rtol=1e-8), repeat=3)
    print("scale normalisation: shoot at scale 1 {:.3f} s, 1e-300 {:.3f} s (ratio {:.2f}), 1e300 {:.3f} s (ratio {:.2f})"
          .format(times[1.0], times[1e-300], times[1e-300] / times[1.0], times[1e300], times[1e300] / times[1.0]))


def bench_planar(n=10**4):
    print("\n## exact_planar_geodesic vs shoot, d = 2")
    from curvelib.planar import exact_planar_geodesic

    c, u = smooth_curve(n)
    t = np.linspace(0.0, 1.0, 11)
    numeric = cl.shoot(c, u, t, rtol=1e-10, atol=1e-12)
    t_shoot = median_time(lambda: cl.shoot(c, u, t, rtol=1e-10, atol=1e-12), repeat=3)
    t_exact = median_time(lambda: exact_planar_geodesic(c, u, t), repeat=15)
    exact = exact_planar_geodesic(c, u, t)
    err = np.abs(exact.c - numeric.c).max()
    per_time = median_time(lambda: exact_planar_geodesic(c, u, t[:2]), repeat=7) / 2
    print(f"n = {n}, 11 times in [0, 1]: closed form {1e3 * t_exact:.1f} ms, shoot (rtol 1e-10, {numeric.nfev} "
          f"evaluations) {1e3 * t_shoot:.1f} ms: ratio {t_shoot / t_exact:.0f}x; the two agree to {err:.1e}; "
          f"{1e6 * per_time / n:.2f} us per vertex and time")


def bench_widget():
    print("\n## explorer redraw (n <= 64)")
    from curvelib.widgets import GeodesicExplorer

    c0, u0 = cl.self_intersection(0.0)
    ex = GeodesicExplorer(c0, u0, subdivisions=(1, 16))
    for k in (1, 16):
        ex.points.value = k
        values = iter(np.linspace(0.1, 6.0, 40))

        def move():
            ex.time.value = next(values)
            ex.figure.savefig(io.BytesIO(), format="png")  # what the browser receives

        t_move = median_time(move, repeat=7, number=5)
        t_shoot = median_time(ex.recompute, repeat=5)
        print(f"n = {4 * k:>3}: time slider redraw incl. PNG render {1e3 * t_move:.1f} ms; "
              f"re-shoot on a velocity/points change {1e3 * t_shoot:.1f} ms")


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="smaller sizes (a smoke run)")
    args = parser.parse_args()
    sizes = [10**3, 10**4, 10**5] if args.quick else [10**4, 10**5, 10**6]
    print("# curvelib benchmarks (median of repetitions; this machine)")
    bench_acceleration(sizes)
    bench_open_acceleration(sizes[-1])
    bench_family_acceleration(sizes)
    bench_velocity()
    bench_rotations()
    bench_shoot(10**4 if args.quick else 10**5)
    bench_planar(10**3 if args.quick else 10**4)
    bench_distances(64 if args.quick else 256)
    bench_planar_distances((64,) if args.quick else (64, 256), shooting=not args.quick)
    bench_stiefel_logarithms(5 if args.quick else 20)
    bench_sign_search(50 if args.quick else 1000)
    bench_cells(full=not args.quick)
    bench_shape_space((32,) if args.quick else (32, 64, 128), 4 if args.quick else 10,
                      (32, 64) if args.quick else (32, 64, 128, 256, 512, 1024), 1 if args.quick else 3)
    bench_shape_space_matrix(60 if args.quick else None)
    bench_shape_space_mean(2 if args.quick else 5)
    bench_widget()


if __name__ == "__main__":
    main()
