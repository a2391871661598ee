r"""The exact planar routes in one table, and :func:`planar_distance`, the distance by them alone (Section 7).

In the coordinates of the lift, :math:`r` (with :math:`r^2 = 2\ell_c`) and a unit vector ``y``,
:math:`G = 4(\delta\log r)^2 + 4|\delta y|^2`, so the distance of two polygons is

.. math:: d(c_1, c_2) = \sqrt{4\log^2(r_2/r_1) + 4\alpha^2},

where :math:`\alpha` is the distance of :math:`y_1, y_2` on the sphere of lifts (open curves, the
angle :math:`\varphi`: :mod:`curvelib.planar.open_curves`), on the Stiefel manifold (closed curves,
:math:`\alpha = d_{St}(Y_1, Y_2)/\sqrt2`: :mod:`curvelib.planar.sign_search`) or on the oriented Grassmannian
(closed curves modulo rotations, :math:`\alpha = d_{Gr}/\sqrt2`: :mod:`curvelib.planar.alignment`),
minimised over the sign patterns of the second lift.  Modulo scaling the radial term drops
(:math:`d = 2\alpha`, the target scaled to the length of ``c1``).  Without the :math:`1/\ell_c` factor
the metric :math:`2|\delta x|^2` is the flat cone over the same spaces:
:math:`d^2 = 2(r_1^2 + r_2^2 - 2r_1r_2\cos\min(\alpha, \pi))`.  Modulo the starting point, every
cyclic relabelling of ``c2`` is tried, all at once.

The number needs no path: :func:`planar_distance` returns it with the initial velocity, the signs,
rotation, scale and shift it chose, and :meth:`PlanarDistance.path` builds the geodesic on request.
Which optimum is proven is said by each route's module.
"""

from __future__ import annotations

from .._pairs import pair_of
from .._routes import Route, parse_options
from .alignment import grassmann_route
from .open_curves import open_number, open_route
from .sign_search import stiefel_route
from .solution import PlanarDistance

__all__ = ["EXACT_ROUTES", "planar_distance"]

#: The exact routes by name (:mod:`curvelib._routes`), each a ``Route(solve, number)`` with
#: ``solve(pair, options) -> PlanarDistance``.
#:
#: :meta hide-value:
EXACT_ROUTES = {
    "open": Route(open_route, open_number),
    "open modulo rotations": Route(open_route),
    "stiefel": Route(stiefel_route),
    "grassmann": Route(grassmann_route),
}


def planar_distance(c1, c2, *, closed: bool = True, scale_invariant: bool = True, modulo_rotations: bool = False,
                    modulo_scaling: bool = False, modulo_starting_point: bool = False, sign_search: str = "auto",
                    check_collapse: bool = False) -> PlanarDistance:
    r"""The exact geodesic distance of two planar polygons (module docstring), with the chosen quotients.

    Parameters
    ----------
    c1, c2 : array_like, shape (n, 2)
        Polygons with the same number of vertices (vertex ``i`` corresponds to vertex ``i``, unless
        ``modulo_starting_point``).
    closed : bool
        ``False``: open polygons (Remark 4.4), ``n >= 2`` vertices; closed ones need ``n >= 4`` unless
        ``modulo_rotations``.
    scale_invariant : bool
        ``False``: the metric without :math:`1/\ell_c` (:mod:`curvelib.unscaled`).
    modulo_rotations : bool
        Minimise also over rotations of ``c2`` (Remark 4.3).
    modulo_scaling : bool
        Minimise also over the scale of ``c2`` (:math:`G` only: scaling is an isometry of it).
    modulo_starting_point : bool
        Minimise also over the cyclic relabellings of the vertices of ``c2`` (closed curves only).
    sign_search : str
        Closed curves: ``"exhaustive"`` (every pattern), ``"sweep"`` or ``"auto"`` (exhaustive up to
        12 edges); ignored for open curves, whose signs are explicit.
    check_collapse : bool
        Decide whether the geodesic collapses an edge (status ``"collapse"``); off by default, since
        the distance is the same either way (an infimum over paths of polygons).

    Returns
    -------
    PlanarDistance

    Examples
    --------
    A closed polygon, turned by a quarter, relabelled and doubled, is at distance 0 modulo all three:

    >>> import numpy as np
    >>> from curvelib.planar import planar_distance
    >>> rng = np.random.default_rng(1)
    >>> th = 2 * np.pi * np.arange(9) / 9
    >>> c = np.stack([np.cos(th), 0.6 * np.sin(th)], 1) + 0.05 * rng.normal(size=(9, 2))
    >>> c2 = 2 * np.roll(c, 3, axis=0) @ np.array([[0.0, -1.0], [1.0, 0.0]]).T
    >>> res = planar_distance(c, c2, modulo_rotations=True, modulo_scaling=True, modulo_starting_point=True)
    >>> bool(res.distance < 1e-12), res.shift, round(res.scale, 12)
    (True, 3, 0.5)
    """
    pair = pair_of(c1, c2, closed)
    if pair.e1 is None:
        raise ValueError(f"planar_distance needs planar polygons (shape (n, 2)), got d = {pair.c1.shape[1]}")
    options = parse_options(len(pair.c1), 2, closed=pair.closed, scale_invariant=scale_invariant,
                            modulo_rotations=modulo_rotations, modulo_scaling=modulo_scaling,
                            modulo_starting_point=modulo_starting_point, method="exact", sign_search=sign_search,
                            check_collapse=check_collapse)
    return EXACT_ROUTES[options.route].solve(pair, options)
