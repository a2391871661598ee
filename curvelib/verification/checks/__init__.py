r"""One check per computable statement of the paper: the figure it measures and its status.

Each ``check_*`` function computes one figure (a largest deviation from an independent
computation, or an observed rate) and returns a :class:`Check` with the status it implies:
``"holds"``; ``"holds after correction"`` (refuted as printed, the corrected statement of
``correction`` holds); ``"reproduced figure"``; ``"reconstructed figure"`` (a figure whose initial
data the paper does not print, rebuilt from assumed data); otherwise ``"fails"``.  Every check compares
curvelib with something that shares no code with the formula under test (dense matrices from
the definitions, finite differences, the closed form of Section 7, the continuous equation of
Theorem 2.8), so that a wrong formula changes the status: ``python -m curvelib.verification
--mutants`` shows which deliberate bugs each check catches.  A deviation that is not a finite number
(a solver that returned NaN) fails its check (:func:`largest`).

The checks live in one module per part of the paper (:mod:`.section1` for the introduction's belief, :mod:`.curves`
for Sections 2 and 3, :mod:`.section4` to :mod:`.section7`, :mod:`.appendix_b`); :data:`CHECKS` is their registry,
by the names the ledger's data (``book/ledger.yml``) uses.
"""

from . import appendix_b, curves, section1, section4, section5, section6, section7
from ._common import Check, largest
from .curves import random_smooth_data, smooth_geodesic_residual
from .section4 import open_geodesic_deviations, rotation_deviations
from .section6 import lddmm_gap
from .section7 import corollary_7_2_paths

__all__ = ["Check", "CHECKS", "largest", "random_smooth_data", "smooth_geodesic_residual", "open_geodesic_deviations",
           "rotation_deviations", "lddmm_gap", "corollary_7_2_paths"]

#: The checks by the names of ``book/ledger.yml``, part by part of the paper.
CHECKS = {
    # Section 1 (the book's own: the metrics the paper's belief names)
    "elastic_family": section1.check_elastic_family,
    "elastic_total_geodesy": section1.check_elastic_total_geodesy,
    "elastic_open_geodesics": section1.check_elastic_open_geodesics,
    # Sections 2 and 3
    "operators": curves.check_operators,
    "metric": curves.check_metric,
    "nondegenerate": curves.check_nondegenerate,
    "invariance": curves.check_invariance,
    "shape_space": curves.check_shape_space,
    "smooth_geodesic_equation": curves.check_smooth_geodesic_equation,
    # Section 4
    "totally_geodesic": section4.check_totally_geodesic,
    "dimensions": section4.check_dimensions,
    "concentric_circles": section4.check_concentric_circles,
    "rotations": section4.check_rotations,
    "open_totally_geodesic": section4.check_open_totally_geodesic,
    "open_coordinates": section4.check_open_coordinates,
    "soliton": section4.check_soliton,
    "momentum_converse": section4.check_momentum_converse,
    "geodesic_equation": section4.check_geodesic_equation,
    "self_intersection": section4.check_self_intersection,
    "fig_selfintersection": section4.check_fig_selfintersection,
    "fig_selfintersection4": section4.check_fig_selfintersection4,
    "convergence_remark": section4.check_convergence_remark,
    # Section 5
    "pseudo_inverse": section5.check_pseudo_inverse,
    "hamiltonian_theorem": section5.check_hamiltonian_theorem,
    "conservation": section5.check_conservation,
    "extended_cometric": section5.check_extended_cometric,
    "extended_cometric_steps": section5.check_extended_cometric_steps,
    # Section 6
    "landmark_cometric": section6.check_landmark_cometric,
    "lddmm_cometric": section6.check_lddmm_cometric,
    "weights_locality": section6.check_weights_locality,
    "interpretation": section6.check_interpretation,
    "fig_kernels3": section6.check_fig_kernels3,
    "fig_lddmm1": section6.check_fig_lddmm1,
    # Section 7
    "basic_mapping": section7.check_basic_mapping,
    "sign_patterns": section7.check_sign_patterns,
    "corollary_basic": section7.check_corollary_basic,
    "unit_length_remark": section7.check_unit_length_remark,
    "planar_distances": section7.check_planar_distances,
    # Appendix B
    "appendix_b": appendix_b.check_appendix_b,
}
