"""curvelib: the scale-invariant H^1 metric on closed polygons.

A reproducible companion to Bauer, Bruveris, Harms, Michor, "Soliton solutions for the
elastic metric on spaces of curves" (arXiv:1702.04344).  Closed polygons are arrays of
shape ``(n, d)``; see :mod:`curvelib.operators` for the conventions.
"""

import importlib

from . import datasets, distances, examples, outlines, planar, rotations, solitons, statistics, topology, unscaled
from .conservation import angular_momentum, energy, linear_momentum, scaling_momentum
from .distances import BoundaryGeodesic, distance, distance_matrix, geodesic_between
from .examples import self_intersection, self_intersection_8, subdivide
from .geodesic import GeodesicResult, geodesic_acceleration, shoot
from .hamiltonian import (
    HamiltonianResult,
    hamiltonian,
    hamiltonian_gradient,
    shoot_hamiltonian,
)
from .lddmm import (
    LDDMMResult,
    gaussian_kernel,
    lddmm_gradient,
    lddmm_hamiltonian,
    lddmm_shoot,
    min_pairwise_distance,
    momentum_from_velocity,
)
from .metric import cometric, extended_cometric, metric, momentum, velocity
from .operators import (
    centroid,
    curve_length,
    d_s,
    d_s_adjoint,
    d_s_adjoint_inverse,
    d_s_inverse,
    divide_ds,
    edge_lengths,
    edge_vectors,
    pi_0,
    pi_1,
    tail_sums,
    times_ds,
)
from .outlines import is_simple, resample, signed_area
from .planar import exact_planar_geodesic
from .rotations import horizontal_projection, rotation_generators, rotation_matrix, vertical_norm, vertical_space
from .solitons import grid, pair_momentum, point_masses
from .statistics import FrechetMean, TangentPCA, frechet_mean, knn_classify, procrustes_distance_matrix, tangent_pca
from .topology import (
    close_far_pair,
    min_nonadjacent_distance,
    self_intersections,
    turning_number,
    winding_number,
)

__version__ = "0.1.0"

# Modules loaded on first use: the core needs numpy, scipy and numba only.  ``plotting`` and ``widgets``
# need matplotlib and ipywidgets (the ``plot`` extra); ``convergence`` and ``verification`` are
# heavier studies and checks that a user of the core rarely needs.
_LAZY_MODULES = ("convergence", "plotting", "verification", "widgets")


def __getattr__(name):
    if name in _LAZY_MODULES:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'curvelib' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY_MODULES))

__all__ = [
    # modules
    "datasets", "distances", "examples", "outlines", "planar", "rotations", "solitons", "statistics", "topology", "unscaled",
    # Sections 2-3: operators, metric, cometric
    "centroid", "curve_length", "d_s", "d_s_adjoint", "d_s_adjoint_inverse", "d_s_inverse", "divide_ds", "edge_lengths",
    "edge_vectors", "pi_0", "pi_1", "tail_sums", "times_ds", "metric", "momentum", "cometric",
    "extended_cometric", "velocity",
    # Sections 4-5: geodesics, solitons, Hamiltonian flow, conservation laws
    "GeodesicResult", "geodesic_acceleration", "shoot", "HamiltonianResult", "hamiltonian",
    "hamiltonian_gradient", "shoot_hamiltonian", "energy", "linear_momentum", "angular_momentum",
    "scaling_momentum", "grid", "point_masses", "pair_momentum", "self_intersection", "self_intersection_8",
    "subdivide", "winding_number", "turning_number", "self_intersections", "min_nonadjacent_distance", "close_far_pair",
    # Remark 4.3: curves modulo rotations; distances between polygons
    "horizontal_projection", "vertical_space", "vertical_norm", "rotation_generators", "rotation_matrix", "geodesic_between", "distance",
    "BoundaryGeodesic",
    # Sections 6-7: landmarks and the basic mapping
    "LDDMMResult", "gaussian_kernel", "lddmm_hamiltonian", "lddmm_gradient", "lddmm_shoot",
    "momentum_from_velocity", "min_pairwise_distance", "exact_planar_geodesic",
    # real shapes: traced outlines, statistics
    "resample", "signed_area", "is_simple", "distance_matrix", "frechet_mean", "FrechetMean", "tangent_pca", "TangentPCA",
    "knn_classify", "procrustes_distance_matrix",
]
