"""Nearest-neighbour classification of all 650 shipped cells with every H^1 quotient and every baseline.

    python benchmarks/cells_knn.py [--out book/data/cells_knn.json] [--processes 2]

For each distance (the H^1 distance of curvelib with the quotients by rotations, scaling and the starting
point; the L^2 Procrustes distance with and without scaling; Procrustes modulo scaling with the log-perimeter
ratio added; the log-perimeter ratio alone) it computes the 650 x 650 matrix of the cells resampled to
n = 64 vertices, and the leave-one-out k-nearest-neighbour accuracy (k = 5) for the cell line and for the
treatment, with the binomial standard error sqrt(p (1 - p) / 650) and the majority-class rate.  The results,
the parameters, the provenance (date, commit, command, time taken) and a seeded sample of each matrix's
entries (for the book to recompute and compare) are written as JSON: the book's chapter "Cell shapes" loads
them instead of computing 211,575 distances per matrix on every build.
"""

from __future__ import annotations

import argparse
import datetime
import json
import platform
import subprocess
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

import curvelib as cl

N_VERTICES = 64
K = 5
H1_VARIANTS = {
    "H1 mod rotations": {"modulo_rotations": True},
    "H1 mod rotations, scaling": {"modulo_rotations": True, "modulo_scaling": True},
    "H1 mod rotations, starting point": {"modulo_rotations": True, "modulo_starting_point": True},
    "H1 mod rotations, scaling, starting point": {"modulo_rotations": True, "modulo_scaling": True,
                                                  "modulo_starting_point": True},
}


def log_perimeter_matrix(polygons):
    """``|log(L_i / L_j)|``: the distance of the perimeters alone (the radial part of H^1, which is log^2(L2/L1))."""
    logs = np.log([cl.curve_length(p) for p in polygons])
    return np.abs(logs[:, None] - logs[None, :])


def baselines(polygons):
    """The L^2 Procrustes baselines, and the log-perimeter ratio alone and added to Procrustes modulo scaling."""
    scaled = cl.procrustes_distance_matrix(polygons)
    perimeter = log_perimeter_matrix(polygons)
    return {
        "L2 Procrustes mod rotations, starting point": cl.procrustes_distance_matrix(polygons, scaling=False),
        "L2 Procrustes mod rotations, scaling, starting point": scaled,
        "L2 Procrustes mod scaling + log-perimeter": np.sqrt(scaled**2 + perimeter**2),
        "log-perimeter alone": perimeter,
    }


def git_commit() -> str:
    """The commit the benchmark ran on, and whether curvelib had uncommitted changes."""
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, check=True).stdout.strip()
        changed = subprocess.run(["git", "status", "--porcelain", "curvelib"], capture_output=True, text=True,
                                 check=True).stdout.strip()
        return commit + (" (with uncommitted changes to curvelib)" if changed else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def timed_matrices(polygons, variants, processes):
    """The distance matrix of each variant (``{name: options}``) on ``processes`` workers, and its time in seconds."""
    matrices, seconds = {}, {}
    with ProcessPoolExecutor(processes) as pool:
        for name, options in variants.items():
            t0 = time.perf_counter()
            matrices[name] = np.asarray(cl.distance_matrix(polygons, executor=pool, progress=False, **options))
            seconds[name] = time.perf_counter() - t0
            print(f"{name}: {seconds[name]:.0f} s", flush=True)
    return matrices, seconds


def write_results(out, path):
    """Write the benchmark's JSON to ``path`` and print its accuracies."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(json.dumps(out, indent=1) + "\n")
    for name, r in out["results"].items():
        print(f"{name:55s} line {r['cell line']['accuracy']:.3f} +- {r['cell line']['standard_error']:.3f}   "
              f"treatment {r['treatment']['accuracy']:.3f} +- {r['treatment']['standard_error']:.3f}")
    print(f"majority classes: {out['majority']}; written to {path} in {out['provenance']['total_seconds']:.0f} s")


def knn_results(matrices, lines, treatments, seed, samples):
    """Each matrix's leave-one-out accuracies for the cell line and the treatment with a seeded sample of its entries
    (``samples`` pairs, the diagonal dropped), and the majority-class rates: ``(results, majority)``."""
    rng = np.random.default_rng(seed)
    sample = rng.choice(len(lines), size=(samples, 2))
    sample = sample[sample[:, 0] != sample[:, 1]]
    results = {name: {"cell line": accuracy(D, lines), "treatment": accuracy(D, treatments),
                      "sample": [[int(i), int(j), float(D[i, j])] for i, j in sample]} for name, D in matrices.items()}
    majority = {"cell line": float(max(np.mean(lines == x) for x in set(lines))),
                "treatment": float(max(np.mean(treatments == x) for x in set(treatments)))}
    return results, majority


def provenance(command, processes, seconds, start, **more):
    """The provenance record of a benchmark's JSON: when, which commit and versions, where, the time of each part."""
    return {"date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"), "commit": git_commit(),
            "command": command, "curvelib": cl.__version__, "numpy": np.__version__, "machine": platform.platform(),
            "processes": processes, "seconds": {k: round(v, 1) for k, v in seconds.items()}, **more,
            "total_seconds": round(time.perf_counter() - start, 1)}


def accuracy(D, labels):
    acc, _ = cl.knn_classify(D, labels, k=K)
    return {"accuracy": acc, "standard_error": float(np.sqrt(acc * (1 - acc) / len(labels)))}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="book/data/cells_knn.json")
    parser.add_argument("--processes", type=int, default=2)
    args = parser.parse_args()
    start = time.perf_counter()
    outlines, lines, treatments = cl.datasets.load_cells()
    lines, treatments = np.asarray(lines), np.asarray(treatments)
    polygons = [cl.resample(o, N_VERTICES) for o in outlines]
    matrices, seconds = timed_matrices(polygons, H1_VARIANTS, args.processes)
    t0 = time.perf_counter()
    matrices.update(baselines(polygons))
    seconds["baselines"] = time.perf_counter() - t0
    results, majority = knn_results(matrices, lines, treatments, 20261217, 60)
    commit = git_commit()
    out = {
        "what": __doc__.split("\n\n")[2].replace("\n", " ").strip(),
        "parameters": {"cells": len(polygons), "vertices": N_VERTICES, "k": K, "resample": "arc length, counter-clockwise"},
        "majority": majority,
        "results": results,
        "provenance": {"date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
                       "commit": commit, "command": "python benchmarks/cells_knn.py", "curvelib": cl.__version__,
                       "numpy": np.__version__, "machine": platform.platform(), "processes": args.processes,
                       "seconds": {k: round(v, 1) for k, v in seconds.items()},
                       "total_seconds": round(time.perf_counter() - start, 1)},
    }
    write_results(out, args.out)


if __name__ == "__main__":
    main()
