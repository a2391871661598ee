# The verification ledger's data: one row per computable statement of the paper, by its printed
# number (book/paper_numbers.yml maps LaTeX labels to numbers).
#
#   paper      the statement(s), as numbered in the PDF
#   statement  what is claimed, in a line
#   check      the check in curvelib.verification.checks (CHECKS[name]); none: pending
#   expect     the status the check must give: holds, holds after correction, reproduced figure,
#              reconstructed figure (initial data the paper does not print), pending
#   tests      the tests that check the same claim (they run against every mutant too)
#   chapter    the book chapter that shows it
#   mutants    mutants of this statement (curvelib.verification.mutants) that the check must catch
#   own        true for the book's own checks (claims the book makes, not statements printed in the paper)
#
# `python -m curvelib.verification [--mutants]` runs it; book/ledger.ipynb renders it.
rows:
  - paper: [Section 1 (elastic family)]
    own: true
    statement: 'the elastic metrics $G^{a,b}$ on polygons in $\mathbb R^d$: a sum over the edges, and its geodesic equation is the Euler-Lagrange equation of its energy'
    check: elastic_family
    tests: [tests/test_elastic.py::test_the_acceleration_is_the_euler_lagrange_equation,
            tests/test_elastic.py::test_a_equal_b_is_the_papers_metric_and_the_unscaled_one]
    chapter: elastic_family
    mutants: [elastic-tangent-normal-swapped, elastic-length-rate-dropped]
  - paper: [Section 1 (totally geodesic, beyond the paper)]
    own: true
    statement: 'geodesics of every $G^{a,b}$ (scaled or not, in the plane and in space) from polygons stay polygons, also reparametrized piecewise linearly; a non-invariant and a zeroth-order control leave'
    check: elastic_total_geodesy
    tests: [tests/test_elastic.py::test_polygons_stay_polygons_for_every_member_and_the_controls_leave,
            tests/test_elastic.py::test_the_total_geodesy_controls_solve_their_own_equations]
    chapter: elastic_family
    mutants: [total-geodesy-cuts-equal]
  - paper: [Section 1 (elastic family, exact open geodesics)]
    own: true
    statement: 'between open planar polygons the geodesics of every $G^{a,b}$ are straight in the flat cones of $q = 2a\sqrt{\ell}\,e^{i(b/2a)\theta}$ per edge (a line times a sphere with $1/\ell_c$)'
    check: elastic_open_geodesics
    tests: [tests/test_elastic.py::test_exact_open_geodesics_are_the_shot_ones]
    chapter: elastic_family
    mutants: [elastic-open-cone-angle-doubled]
  - paper: [Lemma 2.7, Lemma 3.2]
    statement: '$D_s^{-1}$ inverts $D_s$ between the mean-zero spaces (discrete form)'
    check: operators
    tests: [tests/test_operators.py::test_d_s_inverse_is_inverse_on_its_domain]
    chapter: polygons
    mutants: [Ds^-1-off-by-one]
  - paper: [Lemma 3.4]
    statement: '$O(n)$ formulas for $D_s$, $D_s^{-1}$, $\pi_0$, $\pi_1$, $D_s^*$, $(D_s^*)^{-1}$'
    check: operators
    tests: [tests/test_operators.py::test_d_s_inverse_is_inverse_on_its_domain,
            tests/test_operators.py::test_d_s_adjoint_inverse, tests/test_operators.py::test_pi_0_is_ds_orthogonal_projection]
    chapter: polygons
    mutants: [Ds^-1-off-by-one, Ds*-wrong-neighbour, pi0-arithmetic-mean]
  - paper: [Lemma 2.5]
    statement: '$G$ is non-degenerate on mean-zero velocities (its kernel is the constants)'
    check: nondegenerate
    tests: [tests/test_metric.py::test_metric_and_momentum_against_dense]
    chapter: polygons
    mutants: [momentum-1/length, Ds*-wrong-neighbour, momentum-x0.95]
  - paper: [Remark 2.6]
    statement: '$G$ is invariant under reparametrizations and scalings'
    check: invariance
    tests: [tests/test_invariance.py::test_metric_invariances]
    chapter: polygons
    mutants: [metric-1/length]
  - paper: [Remark 2.6 (shape space)]
    own: true
    statement: '$G$ descends to curves modulo reparametrizations: a polygon is at distance 0 from its piecewise linear reparametrizations, two samplings of one curve at a distance that falls with the edges'
    check: shape_space
    tests: [tests/test_shape_space.py::test_a_clockwise_copy_is_the_same_shape,
            tests/test_shape_space.py::test_the_compiled_kernels_are_their_references,
            tests/test_shape_space.py::test_the_ascent_is_the_plain_ascent,
            tests/test_shape_space.py::test_the_geometric_jumps_speed_up_the_slow_ascent,
            tests/test_shape_space.py::test_the_over_relaxed_ascent_takes_the_jumps_too,
            tests/test_shape_space.py::test_a_creeping_chain_is_followed_by_doubling_steps,
            tests/test_shape_space.py::test_the_registered_pair_is_the_matched_curves,
            tests/test_shape_space.py::test_a_hinted_matching_is_measured_beside_the_search,
            tests/test_shape_space.py::test_a_matching_is_skipped_only_when_its_value_bounds_it_above_the_best,
            tests/test_shape_space.py::test_the_mean_gradient_carries_the_sign_of_each_row_of_the_frame,
            tests/test_shape_space.py::test_an_iteration_whose_steps_all_raise_the_sum_stalls_at_the_last_mean,
            tests/test_shape_space.py::test_the_two_sides_run_at_once_with_the_same_numbers,
            tests/test_shape_space.py::test_the_compiled_follow_is_its_steps_in_python,
            tests/test_shape_space.py::test_the_kept_starts_are_polished_as_the_ascent_polishes_them,
            tests/test_shape_space.py::test_both_sides_start_from_the_same_polished_path,
            tests/test_shape_space.py::test_each_half_of_the_starts_is_screened_kept_and_polished_in_one_call,
            tests/test_shape_space.py::test_the_best_distinct_starts_are_the_greedy_choice,
            tests/test_shape_space.py::test_the_points_at_edge_coordinates_lie_on_their_edges,
            tests/test_shape_space.py::test_near_a_perfect_match_the_ascent_stops_within_a_share_of_what_the_value_lacks]
    chapter: shape_space
    mutants: [column-sums-unsquared, best-crossing-weights-swapped, reversal-never-searched,
              registered-at-uniform-parameters, cell-sign-fixed, band-best-choice-wrong-way, grid-values-short-by-one,
              screen-run-band-unshifted]
  - paper: [Theorem 3.5]
    statement: metric, momentum and cometric of polygons
    check: metric
    tests: [tests/test_metric.py::test_cometric_against_double_sum_and_pinv,
            tests/test_metric.py::test_metric_and_momentum_against_dense]
    chapter: polygons
    mutants: [metric-1/length, momentum-1/length, lemma54-printed-pairing]
  - paper: [Lemma B.1, Lemma B.2]
    statement: 'momentum $\frac1{\ell_c} D_s^*(D_s h\,ds)$; cometric through $(D_s^*)^{-1}$'
    check: appendix_b
    tests: [tests/test_metric.py::test_velocity_inverts_momentum]
    chapter: polygons
    mutants: [momentum-1/length, Ds*-wrong-neighbour]
  - paper: [Theorem 4.1]
    statement: polygons are totally geodesic
    check: totally_geodesic
    tests: [tests/test_examples.py::test_total_geodesy_random_polygon, tests/test_planar.py::test_closed_form_matches_shoot]
    chapter: self_intersection
    mutants: [acceleration-x1.05]
  - paper: [Theorem 4.1 (dimensions), Remark 4.4 (dimensions)]
    statement: 'the polygons modulo translations form a manifold of dimension $(n-1)\times d$ (closed, $n$ vertices) and $n\times d$ (open, $n + 1$ vertices)'
    check: dimensions
    tests: [tests/test_metric.py::test_metric_and_momentum_against_dense]
    chapter: open_curves
    mutants: [open-adjoint-first-edge]
  - paper: [Remark 4.2]
    statement: 'for the rotation-invariant $G$ the concentric circles are totally geodesic: a regular polygon with velocity $ac + bJc$ stays regular'
    check: concentric_circles
    tests: [tests/test_invariance.py::test_metric_invariances]
    chapter: self_intersection      # its section "Remark 4.2: concentric circles"
    mutants: [acceleration-x1.05]
  - paper: [Remark 4.3]
    statement: polygons are totally geodesic in the space of curves modulo rotations
    check: rotations
    tests: [tests/test_rotations.py::test_horizontal_projection_against_dense,
            tests/test_rotations.py::test_horizontal_geodesics_commute_with_subdivision]
    chapter: open_curves
    mutants: [horizontal-euclidean]
  - paper: [Remark 4.4]
    statement: open polygons are totally geodesic in the space of open curves
    check: open_totally_geodesic
    tests: [tests/test_open_curves.py::test_open_total_geodesy_under_subdivision,
            tests/test_open_curves.py::test_open_closed_form_matches_shoot]
    chapter: open_curves
    mutants: [open-pi0-kept, open-centroid-vertex-mean, open-cone-omega]
  - paper: [Remark 4.4 (coordinate expressions)]
    statement: 'the open forms of Lemma 3.4, Theorem 3.5, Lemma 5.4 and Theorem 4.8 ($\pi_0$ the identity)'
    check: open_coordinates
    tests: [tests/test_open_curves.py::test_open_metric_against_dense,
            tests/test_open_curves.py::test_open_extended_cometric_against_definition,
            tests/test_open_curves.py::test_open_acceleration_is_euler_lagrange]
    chapter: open_curves
    mutants: [open-pi0-kept, open-velocity-closing, open-hamiltonian-closing-term]
  - paper: [Lemma 4.6, Corollary 4.7]
    statement: momenta of polygon geodesics are sums of point masses at the vertices
    check: soliton
    tests: [tests/test_solitons.py::test_momentum_is_point_masses]
    chapter: self_intersection
    mutants: [pair-momentum-dtheta]
  - paper: [Lemma 4.6 (converse)]
    statement: a velocity that is not piecewise linear has a momentum that is not a sum of point masses
    check: momentum_converse
    tests: [tests/test_solitons.py::test_smooth_velocity_has_an_absolutely_continuous_momentum]
    chapter: self_intersection
    mutants: [pair-momentum-dtheta]
  - paper: [Theorem 4.8]
    statement: the geodesic equation of polygons
    check: geodesic_equation
    tests: [tests/test_geodesic.py::test_acceleration_is_euler_lagrange]
    chapter: polygons
    mutants: [thm48-Gcu-term, thm48-Guu-term, thm48-edu-term, thm48-du2-term, thm48-no-pi0, thm48-Ds^-1-off-by-one,
              thm48-1/length, acceleration-x1.05]
  - paper: [Example 4.9]
    statement: the closed-form self-intersecting geodesic of four points
    check: self_intersection
    tests: [tests/test_topology.py::test_example_intersects_exactly_at_multiples_of_half_pi]
    chapter: self_intersection
    mutants: [winding-orientation, thm48-Guu-term]
  - paper: [Figure 1]
    statement: the 4-point self-intersecting geodesic
    check: fig_selfintersection
    expect: reproduced figure
    tests: [tests/test_examples.py::test_self_intersection_closed_form]
    chapter: self_intersection
    mutants: [acceleration-x1.05]
  - paper: [Figure 2]
    statement: the 8-point geodesic
    check: fig_selfintersection4
    expect: reconstructed figure
    tests: [tests/test_examples.py::test_self_intersection_8_is_subdivided_square]
    chapter: self_intersection
    mutants: [acceleration-x1.05]
  - paper: [Theorem 2.8]
    statement: the geodesic equation on Lipschitz curves, closed and open (Remark 4.4), evaluated along exact smooth geodesics
    check: smooth_geodesic_equation
    tests: [tests/test_smooth.py::test_exact_smooth_geodesic_solves_theorem_2_8,
            tests/test_smooth.py::test_exact_open_geodesic_solves_theorem_2_8]
    chapter: convergence
    mutants: [thm28-Dsu2-term, thm28-open-pi0]
  - paper: [Remark 4.10]
    statement: 'geodesics of piecewise linear interpolants converge in $W^{1,\infty}$ at rate $O(1/n)$'
    check: convergence_remark
    tests: [tests/test_planar.py::test_observed_convergence_rates]
    chapter: convergence
    mutants: [acceleration-x1.03, convergence-error-at-first-time]
  - paper: [Lemma 5.2]
    statement: '$K_c$ is the Moore-Penrose pseudo-inverse of $G_c$'
    check: pseudo_inverse
    tests: [tests/test_metric.py::test_extended_cometric_is_pseudo_inverse]
    chapter: hamiltonian
    mutants: [lemma54-constant-term, lemma54-kappa-term]
  - paper: [Theorem 5.3]
    statement: "Hamilton's equations on $\\mathcal P^1$ give the geodesics; only the zero-sum part of $\\alpha(0)$ matters"
    check: hamiltonian_theorem
    tests: [tests/test_hamiltonian.py::test_hamiltonian_flow_is_the_geodesic]
    chapter: hamiltonian
    mutants: [hamiltonian-gradient-factor, velocity-keeps-mean]
  - paper: [Section 5 (conservation laws)]
    own: true
    statement: energy, angular and scaling momentum are conserved along geodesics
    check: conservation
    tests: [tests/test_geodesic.py::test_shoot_conservation_laws,
            tests/test_geodesic.py::test_angular_momentum_is_the_pairing_with_the_rotation]
    chapter: hamiltonian
    mutants: [thm48-Gcu-term, angular-momentum-transposed, energy-is-speed, scaling-momentum-sign]
  - paper: [Lemma 5.4]
    statement: 'closed formula for $K_{ij}$ (printed with $\langle\alpha^i, \alpha^j\rangle$)'
    check: extended_cometric
    expect: holds after correction
    tests: [tests/test_errata.py::test_extended_cometric_pairs_alpha_with_beta]
    chapter: errata
    mutants: [lemma54-kappa-term]
  - paper: [Lemma 5.4 (proof)]
    statement: 'Steps 1-4 of the proof (Step 3 printed with $\lambda^k$)'
    check: extended_cometric_steps
    expect: holds after correction
    tests: [tests/test_errata.py::test_step_3_of_the_proof_needs_ell_not_lambda]
    chapter: errata
    mutants: [lemma54-step3-lambda]
  - paper: [Lemma 6.3]
    statement: 'the extended $H^1$ cometric on landmarks is $K(q)\otimes I_d$'
    check: landmark_cometric
    tests: [tests/test_hamiltonian.py::test_hamiltonian_matches_dense_extended_cometric]
    chapter: kernels
    mutants: [lemma54-constant-term]
  - paper: [Lemma 6.3 (LDDMM)]
    statement: 'the Gaussian cometric on landmarks is $K^H(q)\otimes I_d$'
    check: lddmm_cometric
    tests: [tests/test_lddmm.py::test_kernel_definition]
    chapter: kernels
    mutants: [kernel-width, kernel-normalised]
  - paper: [Remark 6.4 (locality)]
    statement: 'the Gaussian weight of a pair depends on those two points only, the $H^1$ weight on the whole curve'
    check: weights_locality
    tests: [tests/test_lddmm.py::test_kernel_definition]
    chapter: kernels
    mutants: [kernel-normalised]
  - paper: [Remark 6.4]
    statement: '$H^1$ weights depend only on edge lengths, Gaussian weights on distances'
    check: interpretation
    tests: [tests/test_lddmm.py::test_equilateral_polygon_has_equal_edges]
    chapter: kernels
    mutants: [lemma54-kappa-term]
  - paper: [Figure 3]
    statement: '$H^1$ against Gaussian kernel weights at a folded landmark'
    check: fig_kernels3
    expect: reconstructed figure
    tests: [tests/test_lddmm.py::test_kernel_definition]
    chapter: kernels
    mutants: [kernel-width, close-pair-no-wraparound]
  - paper: [Figure 4]
    statement: the LDDMM geodesic from the data of Figure 2; its landmarks never touch
    check: fig_lddmm1
    expect: reconstructed figure
    tests: [tests/test_lddmm.py::test_shoot_conserves_hamiltonian_and_solves_the_equations]
    chapter: lddmm
    mutants: [lddmm-gradient-sign, lddmm-momentum-halved, lddmm-hamiltonian-no-half]
  - paper: [Lemma 7.1]
    statement: 'the basic mapping is a local isometry onto the curves with the metric $G$'
    check: basic_mapping
    expect: holds after correction
    tests: [tests/test_errata.py::test_basic_mapping_is_not_an_isometry_for_G]
    chapter: errata
    mutants: [lift-velocity-factor-2]
  - paper: [Lemma 7.1 (sign patterns), Corollary 7.2 (i) (lifts)]
    statement: 'every sign pattern of the lift gives the same curve, the lift is unique up to signs (the second half of Corollary 7.2 (i): geodesics lift uniquely up to a sign function), and $\Phi$ closes the curve exactly on $S$'
    check: sign_patterns
    tests: [tests/test_planar.py::test_closed_form_matches_shoot]
    chapter: distances
    mutants: [basic-mapping-factor]
  - paper: [Corollary 7.2]
    statement: '(i), its first half: geodesics on $S$ project to geodesics of $G$; (ii) $\Phi$ is a local isometry from the Stiefel manifold'
    check: corollary_basic
    expect: holds after correction
    tests: [tests/test_errata.py::test_corollary_7_2_holds_for_the_metric_without_1_over_length]
    chapter: errata
    mutants: [unscaled-energy-term, radial-rate-x2]
  - paper: [Remark 7.3]
    statement: 'the scaling momentum $\partial_t\log\ell$ is invariant; the unit-length curves are not totally geodesic'
    check: unit_length_remark
    expect: holds after correction
    tests: [tests/test_errata.py::test_unit_length_curves_are_totally_geodesic_for_G,
            tests/test_unscaled.py::test_unscaled_acceleration_is_euler_lagrange]
    chapter: errata
    mutants: [unscaled-energy-term]

  - paper: [Section 7 (distances between planar polygons)]
    own: true
    statement: 'closed planar polygons: $d^2 = 4\log^2(r_2/r_1) + 2\,d_{St}(Y_1, SY_2)^2$, minimised over the signs $S$; modulo rotations the Grassmannian, modulo scaling without the radial term'
    check: planar_distances
    tests: [tests/test_planar_stiefel.py::test_the_quaternion_exponential_is_the_matrix_formula,
            tests/test_planar_stiefel.py::test_the_logarithm_inverts_the_exponential_inside_the_injectivity_radius,
            tests/test_planar_stiefel.py::test_the_scan_agrees_with_two_independent_logarithms,
            tests/test_planar_stiefel.py::test_the_gradient_is_the_derivative_of_the_distance,
            tests/test_planar_stiefel.py::test_nearby_logarithms_are_the_scanned_ones,
            tests/test_planar_stiefel.py::test_a_hinted_logarithm_is_the_scanned_one,
            tests/test_planar_distance.py::test_the_sweep_finds_the_optimum_of_all_patterns,
            tests/test_planar_distance.py::test_the_exhaustive_search_is_the_minimum_over_every_pattern,
            tests/test_planar_distance.py::test_modulo_scaling_drops_the_radial_term,
            tests/test_planar_distance.py::test_modulo_starting_point_is_the_best_shift,
            tests/test_planar_distance.py::test_every_quotient_at_once,
            tests/test_planar_distance.py::test_sweep_totals_are_the_sums_of_their_patterns,
            tests/test_planar_distance.py::test_lift_angles_are_the_principal_angles_of_the_svd,
            tests/test_planar_distance.py::test_the_light_check_lets_clean_input_pass_and_declines_the_rest,
            tests/test_planar_distance.py::test_many_shapes_are_aligned_a_chunk_at_a_time,
            tests/test_compiled.py::test_the_edges_and_the_metric_sums_are_the_numpy_ones,
            tests/test_compiled.py::test_the_open_distance_is_the_sphere_distance_of_the_best_signs,
            tests/test_compiled.py::test_the_compiled_sweep_is_the_numpy_sweep,
            tests/test_distances.py::test_success_means_the_residual_is_within_tol,
            tests/test_statistics.py::test_grassmann_distance_with_the_best_signs_is_the_distance_modulo_rotations,
            tests/test_statistics.py::test_classical_mds_reproduces_a_euclidean_point_set,
            tests/test_statistics.py::test_the_default_mean_has_the_geometric_mean_length,
            tests/test_statistics.py::test_knn_ties_go_to_the_nearer_label_at_k_2_and_4,
            tests/test_statistics.py::test_procrustes_finds_every_cyclic_shift,
            tests/test_planar_stiefel.py::test_conformal_targets_of_symmetric_shapes,
            tests/test_planar_distance.py::test_symmetric_shapes_have_exact_distances_at_every_n]
    chapter: distances
    mutants: [stiefel-part-factor, sign-choice-chordal, stiefel-exp-quaternion,
              sweep-flip-adds, lift-angles-no-reflection, sweep-kernel-one-flip-short,
              grassmann-log-transposed, stiefel-far-branch-jk-sign]

# Theorem-like environments that are not computable statements, with the reason.
not_computable:
  Definition 2.1: definition (Lipschitz immersions)
  Theorem 2.2: functional-analytic structure of the space of Lipschitz immersions
  Remark 2.3: other representations of the quotient by translations (a discussion)
  Definition 2.4: definition (implemented as curvelib.metric)
  Theorem 2.9: local well-posedness of the exponential map (infinite-dimensional)
  Definition 3.1: definition (the spaces of piecewise constant and linear functions)
  Definition 3.3: definition (the array conventions of curvelib)
  Definition 4.5: definition of solitons (it writes h where c_t is meant; see the errata chapter)
  Definition 5.1: definition (implemented as curvelib.hamiltonian)
  Definition 6.1: definition of landmark spaces
  Definition 6.2: definition of the metric induced by a reproducing kernel Hilbert space
  Result A.1: smoothness in the convenient calculus (functional analysis)
  Lemma A.2: smoothness of the arc-length derivative (functional analysis)
  Lemma A.3: smoothness of the arc-length derivative (functional analysis)
  Corollary A.4: smoothness of the arc-length derivative (functional analysis)
  Lemma A.5: Frechet differentiability (functional analysis)
  Corollary A.6: Frechet differentiability (functional analysis)
