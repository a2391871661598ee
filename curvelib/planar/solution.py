r"""The result of an exact planar distance route: the number, what the quotients chose, and the geodesic on request."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .. import _kernels as kern
from .exact_geodesic import exact_planar_geodesic
from .lift import velocity_from_frame

__all__ = ["PlanarDistance", "closed_solution", "curve_distance"]


class PlanarDistance(NamedTuple):
    r"""The distance of two planar polygons and what the quotients chose, from :func:`curvelib.planar.planar_distance`.

    A named tuple (made in a microsecond: the number is all that :func:`curvelib.distance` needs of it), whose
    velocity and geodesic are computed on request.

    Its fields are listed below; ``u0`` (the initial velocity at ``c1`` of the geodesic to the target), ``target``
    (where it ends) and ``frame_geodesic`` are computed on first access.
    """

    distance: float
    status: str
    message: str
    space: str
    sign_search: str
    signs: np.ndarray
    shift: int
    rotation: np.ndarray
    scale: float
    c1: np.ndarray
    c2: np.ndarray
    closed: bool
    scale_invariant: bool
    velocity: object = None
    bounds: tuple = (0.0, np.inf)
    cache: dict = None

    #: the route family (a class attribute, not a field)
    method = "exact"

    @property
    def success(self) -> bool:
        return self.status == "converged"

    def _solved(self):
        if "u0" not in self.cache:
            self.cache["u0"], self.cache["frames"] = self.velocity()
        return self.cache

    @property
    def u0(self) -> np.ndarray:
        return self._solved()["u0"]

    @property
    def frame_geodesic(self):
        """The geodesic of frames (closed curves; ``None`` for open ones), a :class:`curvelib.planar.StiefelGeodesic`."""
        return self._solved()["frames"]

    @property
    def target(self) -> np.ndarray:
        target = self.scale * np.roll(self.c2, -self.shift, axis=0) @ self.rotation.T
        return target - kern.centroid(target, self.closed)

    def path(self, t):
        """The geodesic at times ``t`` (:func:`curvelib.exact_planar_geodesic` from ``(c1, u0)``)."""
        return exact_planar_geodesic(self.c1, self.u0, t, closed=self.closed, scale_invariant=self.scale_invariant)

    def collapse_time(self, tol: float = 1e-8):
        """The first time in [0, 1] at which an edge of the geodesic is below ``tol`` x the length, or ``None``.

        Decided from the formula: never for open curves (the sign choice keeps every edge away from
        zero), by the certified bound of :meth:`curvelib.planar.StiefelGeodesic.first_collapse` for
        closed ones.
        """
        frames = self.frame_geodesic
        return None if frames is None else frames.first_collapse(tol)


#: What each field of :class:`PlanarDistance` holds (the named tuple's field docstrings).
_FIELDS = {
    "distance": "The distance (float); ``nan`` if ``status`` is ``\"not_converged\"``.",
    "status": "``\"converged\"``; ``\"collapse\"`` (the distance is an infimum over paths of polygons, the shortest path "
              "passes through a polygon with a collapsed edge, or through the point curve); ``\"not_converged\"`` (the "
              "Stiefel logarithm found no geodesic; ``message`` says why).",
    "message": "What the route did, in words.",
    "space": "``\"sphere\"``, ``\"stiefel\"`` or ``\"grassmann\"`` (the space of the unit lift), prefixed by "
             "``\"cone over \"`` for the metric without 1/length.",
    "sign_search": "``\"explicit\"`` (open curves), ``\"exhaustive\"`` or ``\"sweep\"``.",
    "signs": "The signs of the second lift, one per edge.",
    "shift": "Vertex ``i`` of ``c1`` corresponds to vertex ``i + shift`` of ``c2``.",
    "rotation": "The rotation applied to ``c2`` (2 x 2); the target is ``scale * np.roll(c2, -shift, axis=0) @ "
                "rotation.T``, centred.",
    "scale": "The factor applied to ``c2`` (1 unless modulo scaling).",
    "c1": "The first polygon, as given (n, 2).",
    "c2": "The second polygon, as given (n, 2).",
    "closed": "Whether the polygons are closed.",
    "scale_invariant": "Whether the metric is G (with 1/length).",
    "velocity": "``velocity() -> (u0, frame geodesic)``, called once, on first access to ``u0``.",
    "bounds": "``(lower, upper)`` bounds of the distance known to the search (``upper`` the best geodesic found), of "
              "interest when the search failed.",
    "cache": "Where the result of ``velocity()`` is kept (a fresh dict per solution).",
}
for _name, _doc in _FIELDS.items():
    getattr(PlanarDistance, _name).__doc__ = _doc


def closed_solution(pair, options, *, frame_distance, frames, status, message, signs, shift, rotation):
    r"""The :class:`PlanarDistance` of closed polygons from the distance of their frames (both closed routes).

    ``frame_distance`` is the distance of the frames (Stiefel or Grassmann); ``frames()`` returns the
    frame geodesic to the target (computed only when the velocity is asked for).  :math:`G` adds the
    radial term, :math:`d = \sqrt{4\log^2(r_2/r_1) + 2d_Y^2}` (none modulo scaling); the metric without
    :math:`1/\ell_c` is the flat cone over the frames, :math:`d^2 = 2(r_1^2 + r_2^2 - 2r_1r_2\cos\min(\alpha, \pi))`,
    :math:`\alpha = d_Y/\sqrt2`.
    """
    r1, r2 = math.sqrt(2 * pair.L1), math.sqrt(2 * pair.L2)                 # r^2 = 2 length
    scale = (r1 / r2) ** 2 if options.modulo_scaling else 1.0
    r2_eff = r1 if options.modulo_scaling else r2
    alpha = frame_distance / math.sqrt(2.0)
    dist = curve_distance(pair, options, frame_distance)
    if options.scale_invariant:
        radial, tangential = math.log(r2_eff / r1), 1.0
    elif alpha < np.pi:
        radial, tangential = (r2 * np.cos(alpha) - r1) / r1, (r2 / r1) * (np.sin(alpha) / alpha if alpha > 0 else 1.0)
    else:
        radial, tangential = -1.0, 0.0
        if status == "converged":
            status, message = "collapse", ("the frames are at least pi/sqrt(2) apart: the shortest path of the flat "
                                           "cone passes through its vertex, the point curve")
    if status == "not_converged":
        dist = np.nan

    def velocity():
        geo = frames()
        return velocity_from_frame(geo.Y0, r1, radial, tangential * geo.velocity), geo

    space = ("" if options.scale_invariant else "cone over ") + ("grassmann" if options.modulo_rotations else "stiefel")
    result = PlanarDistance(distance=dist, status=status, message=message, space=space, sign_search=options.sign_search,
                            signs=signs, shift=int(shift), rotation=rotation, scale=float(scale), c1=pair.c1, c2=pair.c2,
                            closed=True, scale_invariant=options.scale_invariant, velocity=velocity, cache={})
    if options.check_collapse and status == "converged":
        t_c = result.collapse_time()
        if t_c is not None:
            result = result._replace(status="collapse", message=f"the shortest path collapses an edge at t = {t_c:.6g}: "
                                     "the distance is an infimum over paths of polygons, not attained")
    return result


def curve_distance(pair, options, frame_distance):
    """The distance of the closed polygons of ``pair`` whose frames are ``frame_distance`` apart (:func:`closed_solution`)."""
    if not np.isfinite(frame_distance):
        return float(frame_distance)
    r1, r2 = math.sqrt(2 * pair.L1), math.sqrt(2 * pair.L2)
    alpha = frame_distance / math.sqrt(2.0)
    if options.scale_invariant:
        log_ratio = 0.0 if options.modulo_scaling else math.log(r2 / r1)
        return float(np.sqrt(4 * log_ratio**2 + 4 * alpha**2))
    return float(np.sqrt(2 * (r1**2 + r2**2 - 2 * r1 * r2 * np.cos(min(alpha, np.pi)))))
