"""curvelib: the scale-invariant H^1 metric on closed polygons.

A reproducible companion to Bauer, Bruveris, Harms, Michor, "Soliton solutions for the
elastic metric on spaces of curves" (arXiv:1702.04344).  Closed polygons are arrays of
shape ``(n, d)``; see :mod:`curvelib.operators` for the conventions.
"""

from . import examples, planar, plotting, topology, unscaled
from .conservation import angular_momentum, energy, linear_momentum, scaling_momentum
from .examples import self_intersection, self_intersection_8, subdivide
from .geodesic import GeodesicResult, geodesic_acceleration, shoot
from .hamiltonian import HamiltonianResult, hamiltonian, hamiltonian_gradient, shoot_hamiltonian
from .metric import cometric, extended_cometric, metric, momentum, velocity
from .operators import (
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
from .solitons import grid, pair_momentum, point_masses
from .topology import min_nonadjacent_distance, self_intersections, turning_number, winding_number

__version__ = "0.1.0"

__all__ = [
    "GeodesicResult", "HamiltonianResult", "angular_momentum", "cometric", "curve_length", "d_s",
    "d_s_adjoint", "d_s_adjoint_inverse", "d_s_inverse", "divide_ds", "edge_lengths", "edge_vectors",
    "energy", "examples", "extended_cometric", "grid", "min_nonadjacent_distance", "pair_momentum",
    "planar", "plotting", "point_masses", "unscaled", "self_intersection", "self_intersection_8", "self_intersections", "subdivide",
    "topology", "turning_number", "winding_number", "geodesic_acceleration", "hamiltonian", "hamiltonian_gradient",
    "linear_momentum", "metric", "momentum", "pi_0", "pi_1", "scaling_momentum", "shoot",
    "shoot_hamiltonian", "tail_sums", "times_ds", "velocity",
]

from .lddmm import (  # noqa: E402
    LDDMMResult,
    gaussian_kernel,
    lddmm_gradient,
    lddmm_hamiltonian,
    lddmm_shoot,
    min_pairwise_distance,
    momentum_from_velocity,
)

__all__ += ["LDDMMResult", "gaussian_kernel", "lddmm_gradient", "lddmm_hamiltonian", "lddmm_shoot",
            "min_pairwise_distance", "momentum_from_velocity"]
