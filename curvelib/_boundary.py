r"""The result of the boundary value problem (:class:`BoundaryGeodesic`) and its making from any route's solution."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["BoundaryGeodesic", "boundary_result", "STATUSES_WITH_DISTANCE"]

#: The statuses whose distance is a number.  A geodesic reached the target, the curves coincide, or the distance is
#: the infimum over paths of polygons (the shortest path collapses an edge).
STATUSES_WITH_DISTANCE = ("converged", "identical", "collapse")


@dataclass
class BoundaryGeodesic:
    """The geodesic from ``c1`` to the target made of ``c2``, as returned by :func:`curvelib.geodesic_between`.

    Attributes
    ----------
    distance : float
        Length of the geodesic, :math:`\\sqrt{G_{c_1}(u_0, u_0)}`; ``nan`` unless ``success`` or
        ``status == "collapse"`` (then it is the infimum over paths of polygons).
    u0 : ndarray, shape (n, d)
        Initial velocity at ``c1`` (centroid zero).
    t : ndarray, shape (T,)
    c : ndarray, shape (T, n, d)
        The geodesic, as :func:`curvelib.shoot` returns it (centroid zero).
    rotation : ndarray, shape (d, d)
        The rotation ``R`` applied to ``c2`` (the identity unless ``modulo_rotations``).
    residual : float
        Largest vertex distance between the end of the path and the target, relative to the
        target's size (its largest vertex norm).
    status : str
        ``"converged"``, ``"identical"`` (``c1`` and ``c2`` coincide: distance 0), ``"collapse"``
        (exact planar forms: the shortest path passes through a polygon with a collapsed edge, so
        the distance is an infimum), ``"not_converged"`` or ``"edge_collapse"`` (the shooting method
        failed, or its shot geodesic left the immersions), ``"not_minimal"`` (``fallback=True``: the
        shooting method reached the target by a geodesic longer than one the exact route had found;
        ``bounds`` brackets the distance).
    message : str
    iterations : int
        Newton steps of the shooting method (0 for the closed forms).
    method : str
        ``"shooting"`` or ``"exact"``.
    space : str
        The space the exact form worked in (``"sphere"``, ``"stiefel"``, ``"grassmann"``, ``"cone over ..."``
        without :math:`1/\\ell_c`), or ``"curves"`` for the shooting method.
    shift : int
        Vertex ``i`` of ``c1`` corresponds to vertex ``i + shift`` of ``c2`` (0 unless ``modulo_starting_point``).
    scale : float
        The factor applied to ``c2`` (1 unless ``modulo_scaling``).
    target : ndarray, shape (n, d)
        ``scale * np.roll(c2, -shift, axis=0) @ rotation.T``, centred: where the geodesic ends.
    signs : ndarray or None
        The signs of the second lift chosen by the exact planar forms.
    closed : bool
        Whether the polygons are closed (the plots draw the closing edge only then).
    bounds : tuple
        ``(lower, upper)``: bounds of the distance known to the exact search (of interest when it failed).
    matching : Matching or None
        Modulo reparametrization: the :class:`curvelib.planar.matching.Matching` of ``c1`` and ``c2`` (their
        corresponding parameters, in edge coordinates of the polygons as given); ``None`` otherwise.
    refined, registered : ndarray or None
        Modulo reparametrization: ``c1`` on the common refinement (the same curve, ``K`` edges) and the registered
        ``c2``, :math:`c_2\\circ\\varphi`, on it (where ``c`` starts and, turned and scaled, ends).
    how : str
        Modulo reparametrization: how the matching was found.
    """

    distance: float
    u0: np.ndarray
    t: np.ndarray
    c: np.ndarray
    rotation: np.ndarray
    residual: float
    status: str
    message: str
    iterations: int
    method: str
    space: str = "curves"
    shift: int = 0
    scale: float = 1.0
    target: np.ndarray = field(default=None, repr=False)
    signs: np.ndarray = field(default=None, repr=False)
    closed: bool = True
    bounds: tuple = (0.0, np.inf)
    matching: object = field(default=None, repr=False)
    refined: np.ndarray = field(default=None, repr=False)
    registered: np.ndarray = field(default=None, repr=False)
    how: str = ""

    @property
    def success(self) -> bool:
        return self.status in ("converged", "identical")


def boundary_result(solution, t=None) -> BoundaryGeodesic:
    """A :class:`BoundaryGeodesic` from a route's solution (:class:`curvelib.planar.PlanarDistance` or
    :class:`curvelib.shooting.ShootingSolution`); the path at the times ``t`` if given (else none).

    The path of an exact solution is the closed-form geodesic from ``(c1, u0)``; if it collapses an edge
    the distance is an infimum (status ``"collapse"``), and if its end misses the target by more than
    1e-8 the solution does not count (``"not_converged"``).
    """
    shooting = solution.method == "shooting"
    distance = solution.distance if solution.status in STATUSES_WITH_DISTANCE else np.nan
    common = dict(rotation=solution.rotation, iterations=getattr(solution, "iterations", 0), method=solution.method,
                  space=solution.space, shift=solution.shift, scale=solution.scale, signs=solution.signs,
                  closed=solution.closed, bounds=solution.bounds, matching=getattr(solution, "matching", None),
                  refined=getattr(solution, "refined", None), registered=getattr(solution, "registered", None),
                  how=getattr(solution, "found", ""))
    if t is None:
        residual = solution.residual if shooting else np.nan
        u0 = solution.u0 if shooting else None
        shape = (0,) + solution.c1.shape
        return BoundaryGeodesic(distance=distance, u0=u0, t=np.zeros(0), c=np.zeros(shape), residual=residual,
                                status=solution.status, message=solution.message, **common)
    target = solution.target
    status, message = solution.status, solution.message
    geo = solution.path(t)
    if shooting:
        return BoundaryGeodesic(distance=distance, u0=solution.u0, t=geo.t, c=geo.c, residual=solution.residual,
                                status=status, message=message, target=target, **common)
    if not geo.success and status == "converged":
        status = "collapse"
        message = (f"the shortest path leaves the immersions ({geo.message}): the distance is an infimum over paths "
                   "of polygons, not attained; the path is returned up to the collapse")
    residual = (float(np.abs(geo.c[-1] - target).max() / np.abs(target).max())
                if geo.success and len(geo.t) and geo.t[-1] == 1.0 else np.nan)
    if geo.success and not residual < 1e-8 and status == "converged":
        status, distance = "not_converged", np.nan
        message = f"the closed form does not reach the target (residual {residual:.1e}); try method='shooting'"
    return BoundaryGeodesic(distance=distance, u0=solution.u0, t=geo.t, c=geo.c, residual=residual, status=status,
                            message=message, target=target, **common)
