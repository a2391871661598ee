"""Nearest-neighbour classification of a stratified subset of the cells by fdasrsf's elastic (SRV) distance, beside
curvelib's distance modulo reparametrization on the same polygons.

    python benchmarks/srv_knn.py [--out book/data/srv_knn.json] [--per-class 15] [--processes 1]

fdasrsf (the ``bench`` extra) takes hundreds of milliseconds per pair, so this benchmark takes the first
``per_class`` cells of each of the six classes (cell line x treatment, in the shipped order), resampled to n = 48
vertices by arc length; it computes fdasrsf's shape distance (benchmarks/srv_baseline.py: closed, modulo rotations,
the starting point, reparametrization and scale), the H^1 distance modulo rotations, scaling and reparametrization
and modulo rotations, scaling and the starting vertex, and the L^2 baselines of benchmarks/cells_knn.py, and the
leave-one-out k-nearest-neighbour accuracy (k = 5) for the cell line and for the treatment, with the binomial
standard error, the majority-class rate and the time per pair of each distance.  The results are written as JSON
for the chapter "Shape space", which quotes them (fdasrsf is not a book dependency, so the book does not recompute
them; it recomputes a sample of curvelib's entries).
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np
from cells_knn import baselines, knn_results, provenance, write_results
from shape_space_knn import N_VERTICES, record, stratified
from srv_baseline import srv_distance

import curvelib as cl

H1 = {
    "H1 mod rotations, scaling, reparametrization": {"modulo_rotations": True, "modulo_scaling": True,
                                                     "modulo_reparametrization": True},
    "H1 mod rotations, scaling, starting point": {"modulo_rotations": True, "modulo_scaling": True,
                                                  "modulo_starting_point": True},
}
SRV = "fdasrsf elastic (SRV) shape distance"


def _srv_row(args):
    i, polygons = args
    return i, [srv_distance(polygons[i], polygons[j]) for j in range(i + 1, len(polygons))]


def srv_matrix(polygons, processes):
    """fdasrsf's distances of every pair, row by row on ``processes`` workers (symmetrised: its search is not)."""
    m = len(polygons)
    D = np.zeros((m, m))
    with ProcessPoolExecutor(processes) as pool:
        for i, row in pool.map(_srv_row, [(i, polygons) for i in range(m - 1)]):
            D[i, i + 1:] = row
    return D + D.T


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="book/data/srv_knn.json")
    parser.add_argument("--per-class", type=int, default=15)
    parser.add_argument("--processes", type=int, default=1)
    args = parser.parse_args()
    start = time.perf_counter()
    outlines, lines, treatments = cl.datasets.load_cells()
    pick = stratified(lines, treatments, args.per_class)
    lines, treatments = np.asarray(lines)[pick], np.asarray(treatments)[pick]
    polygons = [cl.resample(outlines[i], N_VERTICES) for i in pick]
    pairs = len(polygons) * (len(polygons) - 1) // 2
    matrices, seconds = {}, {}
    t0 = time.perf_counter()
    matrices[SRV] = srv_matrix(polygons, args.processes)
    seconds[SRV] = time.perf_counter() - t0
    print(f"{SRV}: {seconds[SRV]:.0f} s", flush=True)
    for name, options in H1.items():
        t0 = time.perf_counter()
        matrices[name] = np.asarray(cl.distance_matrix(polygons, progress=False, **options))
        seconds[name] = time.perf_counter() - t0
        print(f"{name}: {seconds[name]:.0f} s", flush=True)
    matrices.update(baselines(polygons))
    results, majority = knn_results(matrices, lines, treatments, 20261218, 12)
    import fdasrsf

    out = record(__doc__, args.per_class, pick, majority, results,
                 provenance("python benchmarks/srv_knn.py", args.processes, seconds, start, fdasrsf=fdasrsf.__version__,
                            milliseconds_per_pair={k: round(1e3 * v * (args.processes if k == SRV else 1) / pairs, 2)
                                                   for k, v in seconds.items()}))
    write_results(out, args.out)


if __name__ == "__main__":
    main()
