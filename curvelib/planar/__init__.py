r"""Exact geometry of planar curves through the basic mapping (Section 7): geodesics, logarithms, distances.

Identify :math:`\mathbb R^2` with :math:`\mathbb C` and write :math:`c_\theta = w^2/2`,
:math:`w = e + i f`; a tangent vector ``h`` lifts to :math:`\delta w = h_\theta / w`.  With
:math:`x = (e, f) \in L^2(d\theta)^2`, the metric :math:`G` (including its :math:`1/\ell_c` factor) is

.. math:: G_c(h, h) = 4\,\frac{|\delta x|^2}{|x|^2}, \qquad \ell_c = \tfrac12|x|^2

(not :math:`|\delta x|^2`, as Lemma 7.1 states; see the book's errata).  With :math:`x = r\,y`,
:math:`|y| = 1`, this is :math:`4(\delta\log r)^2 + 4|\delta y|^2`: a product of a line and the unit
sphere of the lifts, on which the closing condition of closed curves cuts out a Stiefel manifold.
The package holds the three spaces side by side, each with its exponential and logarithm:

============================  ==============================================  ==========================
curves                        space of :math:`y`                              module
============================  ==============================================  ==========================
open                          the unit sphere of :math:`L^2(d\theta)^2`       :mod:`.sphere`
closed                        the Stiefel manifold :math:`V_2(\mathbb R^n)`   :mod:`.stiefel`
closed, modulo rotations      the oriented Grassmannian of 2-planes           :mod:`.grassmann`
============================  ==============================================  ==========================

:mod:`.lift` holds the lift and its coordinates, :mod:`.geodesic` the initial value problem
(:func:`exact_planar_geodesic`), :mod:`.exact_smooth` its smooth-curve version (the exact reference
of :mod:`curvelib.convergence`), :mod:`.signs` the choice of the square roots' signs, and the exact
routes of the boundary value problem with every quotient (rotations, scaling, starting point), which
:func:`curvelib.geodesic_between` and :func:`curvelib.distance` call for planar curves:
:mod:`.open_curves`, :mod:`.sign_search` (closed curves), :mod:`.alignment` (closed curves modulo
rotations), their table and :func:`planar_distance` in :mod:`.exact`, their result in :mod:`.solution`.
"""

from .._routes import EXHAUSTIVE_UP_TO
from .alignment import distances_to, grassmann_alignment
from .elastic_open import ElasticOpenGeodesic, elastic_open_geodesic
from .exact import EXACT_ROUTES, planar_distance
from .exact_geodesic import PlanarGeodesic, exact_planar_geodesic
from .exact_smooth import SmoothGeodesic, exact_smooth_geodesic
from .grassmann import grassmann_log, oriented_angles
from .lift import basic_mapping, closed_frame, frame_velocity, lift, lift_velocity, velocity_from_frame, velocity_from_lift
from .solution import PlanarDistance
from .sphere import sphere_coefficients, sphere_log
from .stiefel import StiefelGeodesic, StiefelLog, frame_distance, stiefel_exp, stiefel_log

__all__ = ["elastic_open_geodesic", "ElasticOpenGeodesic",
           "lift", "lift_velocity", "velocity_from_lift", "basic_mapping", "closed_frame", "frame_velocity",
           "velocity_from_frame", "exact_planar_geodesic", "PlanarGeodesic", "exact_smooth_geodesic", "SmoothGeodesic",
           "sphere_coefficients", "sphere_log", "stiefel_exp", "stiefel_log", "StiefelGeodesic", "StiefelLog",
           "frame_distance", "grassmann_log", "oriented_angles", "planar_distance", "PlanarDistance", "distances_to",
           "grassmann_alignment", "EXHAUSTIVE_UP_TO", "EXACT_ROUTES"]
