"""Nearest-neighbour classification of the shipped cells, with and without the quotient by reparametrizations.

    python benchmarks/shape_space_knn.py [--out book/data/shape_space_knn.json] [--per-class N] [--processes 2]

All 650 cells by default (``--per-class N``: the first N cells of each of the six classes, cell line x treatment, in
the shipped order), resampled to n = 48 vertices by arc length; the H^1 distance matrices modulo rotations and the
starting point, with and without scaling, each also modulo reparametrization instead of the starting point; the L^2
baselines of benchmarks/cells_knn.py on the same polygons; and the leave-one-out k-nearest-neighbour accuracy
(k = 5) for the cell line and for the treatment, with the binomial standard error and the majority-class rate.
The results, the parameters, the provenance (the time of each matrix) and a seeded sample of each matrix's entries
are written as JSON for the chapter "Shape space", which recomputes a few of them.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from cells_knn import baselines, knn_results, provenance, timed_matrices, write_results

import curvelib as cl

N_VERTICES = 48
VARIANTS = {
    "H1 mod rotations, starting point": {"modulo_rotations": True, "modulo_starting_point": True},
    "H1 mod rotations, reparametrization": {"modulo_rotations": True, "modulo_reparametrization": True},
    "H1 mod rotations, scaling, starting point": {"modulo_rotations": True, "modulo_scaling": True,
                                                  "modulo_starting_point": True},
    "H1 mod rotations, scaling, reparametrization": {"modulo_rotations": True, "modulo_scaling": True,
                                                     "modulo_reparametrization": True},
}


def stratified(lines, treatments, per_class):
    """The indices of the first ``per_class`` cells of each class (cell line, treatment), in the shipped order."""
    picked = []
    for key in sorted(set(zip(lines, treatments))):
        members = [i for i, c in enumerate(zip(lines, treatments)) if c == key]
        picked += members[:per_class]
    return np.array(sorted(picked))


def record(doc, per_class, pick, majority, results, provenance):
    """The JSON of a nearest-neighbour benchmark on the cells ``pick`` (``per_class`` of each class, or all)."""
    return {"what": doc.split("\n\n")[2].replace("\n", " ").strip(),
            "parameters": {"cells": len(pick), "per_class": per_class, "indices": pick.tolist(),
                           "vertices": N_VERTICES, "k": 5, "resample": "arc length, counter-clockwise"},
            "majority": majority, "results": results, "provenance": provenance}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="book/data/shape_space_knn.json")
    parser.add_argument("--per-class", type=int, default=None, help="the first N cells of each class (default: all)")
    parser.add_argument("--processes", type=int, default=2)
    args = parser.parse_args()
    start = time.perf_counter()
    outlines, lines, treatments = cl.datasets.load_cells()
    pick = np.arange(len(outlines)) if args.per_class is None else stratified(lines, treatments, args.per_class)
    lines, treatments = np.asarray(lines)[pick], np.asarray(treatments)[pick]
    polygons = [cl.resample(outlines[i], N_VERTICES) for i in pick]
    matrices, seconds = timed_matrices(polygons, VARIANTS, args.processes)
    matrices.update(baselines(polygons))
    results, majority = knn_results(matrices, lines, treatments, 20261217, 12)
    pairs = len(polygons) * (len(polygons) - 1) // 2
    out = record(__doc__, args.per_class, pick, majority, results,
                 provenance("python benchmarks/shape_space_knn.py", args.processes, seconds, start,
                            milliseconds_per_pair={k: round(1e3 * v * args.processes / pairs, 2)
                                                   for k, v in seconds.items()}))
    write_results(out, args.out)


if __name__ == "__main__":
    main()
