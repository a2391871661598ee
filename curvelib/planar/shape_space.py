r"""The route ``reparametrization``: planar polygons in shape space, modulo reparametrization (Remark 2.6).

:math:`G` is invariant under reparametrizations, so the distance in shape space is
:math:`\inf_\varphi d(c_1, c_2\circ\varphi)`, the infimum over the diffeomorphisms of the parameter domain (for closed
curves those of the circle, which include the change of starting point; with ``modulo_reversal`` the
orientation-reversing ones too).  For a piecewise linear :math:`\varphi`, :math:`c_2\circ\varphi` is again a polygon, on
the common refinement of the two breakpoint sets; vertex by vertex against the first polygon with its edges
subdivided, the pair is a pair of polygons, whose distance the exact routes compute (Theorem 4.1: polygons are
totally geodesic).  So the route

1. finds matchings :math:`\varphi` by the search of :mod:`curvelib.planar.matching` (one per start followed, for
   the pair in one order that does not depend on the order of the arguments, so that the distance is symmetric; with
   ``modulo_reversal`` also for the second polygon traced backwards);
2. registers the second polygon by each, :func:`curvelib.planar.matching.registered_pair`, and measures the pair exactly by
   the route its other quotients name (:mod:`curvelib._routes`: ``open``, ``open modulo rotations``, ``stiefel`` or
   ``grassmann``, on the refinement's number of edges); closed curves modulo rotations skip a matching whose value
   bounds its distance above the best one measured (:func:`lower_bound`: it could not win);
3. with polygons of one number of vertices, also measures them as given (every starting vertex, closed curves), the
   identity among the reparametrizations;

and returns the smallest of these exact distances.  It is the distance to a genuine reparametrization of ``c2``: an
upper bound of the distance in shape space, never above the distance without the quotient.  The matching is found
by a heuristic search (what it certifies: :mod:`curvelib.planar.matching`).
"""

from __future__ import annotations

import math

import numpy as np

from .._pairs import PolygonPair, reversed_second, swapped_pair
from .._routes import cached_options
from .exact import EXACT_ROUTES
from .matching import Matching, candidates, grid_points, registered_pair, unit_lift
from .solution import curve_distance

__all__ = ["reparametrization_route", "ShapeSpaceDistance", "identity_matching", "lower_bound"]



class ShapeSpaceDistance:
    r"""The distance in shape space: the exact solution on the registered pair, the matching, the registered curve.

    Every attribute of the exact solution (a :class:`curvelib.planar.PlanarDistance` between :attr:`refined` and
    :attr:`registered`: ``distance``, ``status``, ``rotation``, ``scale``, ``signs``, ``u0``, ``path``, ...) is
    available here; besides:

    - ``matching``: the :class:`curvelib.planar.matching.Matching` (``x`` on ``c1``, ``y`` on ``c2``, in edge
      coordinates of the polygons as given; ``reversed`` if ``c2`` was traced backwards);
    - ``refined``: ``c1`` on the common refinement (``(K, 2)`` closed, ``(K + 1, 2)`` open): the same curve;
    - ``registered``: :math:`c_2\circ\varphi` on it, vertex ``k`` matched with vertex ``k`` of ``refined``;
    - ``found``: how the matching was found, in words.
    """

    method = "exact"

    def __init__(self, solution, matching, refined, registered, found):
        self.solution, self.matching, self.refined, self.registered, self.found = (solution, matching, refined,
                                                                                   registered, found)

    def __getattr__(self, name):
        return getattr(self.__dict__["solution"], name)

    @property
    def space(self):
        return self.solution.space + " modulo reparametrization"

    @property
    def message(self):
        return f"{self.solution.message}; {self.found}"

    @property
    def shift(self):
        return 0


def identity_matching(k1, k2, shift, closed):
    """The matching of vertex ``i`` with vertex ``i + shift`` (polygons of one number ``k1 = k2`` of edges)."""
    x = np.arange(k1 + 1.0)
    return Matching(x=x, y=x + (shift if closed else 0), angle=0.0, value=np.nan)


def _inner_options(options, edges):
    """The options of the exact route on a registered pair of ``edges`` edges (its starting point fixed)."""
    n = edges if options.closed else edges + 1
    key = (options.closed, options.scale_invariant, options.modulo_rotations, options.modulo_scaling, False, "exact",
           options.sign_search, options.check_collapse, False, False, False)
    return cached_options(key, n, 2)


def _backwards(t, k, closed):
    """The coordinate on a polygon of ``k`` edges of the point at ``t`` on the polygon traced backwards (its vertex ``j``
    is vertex ``n - 1 - j``)."""
    return (k - 1 - t) if closed else (k - t)


def _user_matching(found: Matching, swap: bool, backwards: bool, k1: int, k2: int, closed: bool) -> Matching:
    """A matching of the canonical pair (``swap``: the given second polygon first; ``backwards``: its second polygon
    traced backwards) as one of ``c1`` to ``c2`` as given: ``x`` on ``c1`` increasing, ``y`` on ``c2``."""
    x, y, angle = found.x, found.y, found.angle
    if swap:
        x, y, angle = y, x, -angle                            # now x on (maybe reversed) c1, y on c2
        if backwards:                                           # c1 was traced backwards: run it forwards again
            x, y = _backwards(x[::-1], k1, closed), y[::-1]
    elif backwards:
        y = _backwards(y, k2, closed)
    return found._replace(x=np.ascontiguousarray(x), y=np.ascontiguousarray(y), angle=angle, reversed=backwards)


def _canonical_swap(pair: PolygonPair) -> bool:
    """Whether the search runs on ``(c2, c1)``: one order for both orders of the arguments, so the distance is symmetric."""
    key1 = (len(pair.c1), pair.L1, pair.c1.tobytes())
    key2 = (len(pair.c2), pair.L2, pair.c2.tobytes())
    return key2 < key1


def reparametrization_route(pair: PolygonPair, options, hints=()) -> ShapeSpaceDistance:
    """The distance in shape space of the planar polygons of ``pair`` (module docstring); ``pair`` may hold polygons with
    different numbers of vertices.  ``hints``: matchings of ``pair`` as given (``x`` on ``c1``, ``y`` on ``c2``, e.g. those
    found for a nearby ``c1`` with its vertices in the same places, as :func:`curvelib.frechet_mean` passes them),
    measured exactly beside the search's own, so that the distance never exceeds the one along a hint."""
    swap = _canonical_swap(pair)
    first = swapped_pair(pair) if swap else pair
    k1, k2 = len(pair.e1), len(pair.e2)
    A = unit_lift(first.e1, first.L1)
    bounded = pair.closed and options.modulo_rotations          # the Grassmann route: a bound from the value
    best = None
    for backwards in ((False, True) if options.modulo_reversal else (False,)):
        second = reversed_second(first) if backwards else first
        for found in candidates(A, unit_lift(second.e2, second.L2), closed=pair.closed,
                                rotations=options.modulo_rotations):
            if bounded and best is not None and _cannot_beat(pair, options, found.value, best[0]):
                continue                                        # measuring it could not change the result
            found = _user_matching(found, swap, backwards, k1, k2, pair.closed)
            solution, registered = _measured(pair, found, options)
            if best is None or _better(solution, best[0]):
                best = (solution, found, registered, "search")
    for found in hints:
        solution, registered = _measured(pair, found, options)
        if best is None or _better(solution, best[0]):
            best = (solution, found._replace(value=np.nan), registered, "hint")
    if k1 == k2:                                                 # the identity, at every starting vertex
        inner = _inner_options(options, k1)
        if pair.closed:
            inner = inner._replace(modulo_starting_point=True)
        for backwards in ((False, True) if options.modulo_reversal else (False,)):
            given = reversed_second(pair) if backwards else pair
            solution = EXACT_ROUTES[inner.route].solve(given, inner)
            if best is None or _better(solution, best[0]):
                found = identity_matching(k1, k2, solution.shift, pair.closed)
                if backwards:
                    found = found._replace(y=_backwards(found.y, k2, pair.closed), reversed=True)
                best = (solution, found, None, "given")
    solution, found, registered, origin = best
    backwards = " (the second one traced backwards)" if found.reversed else ""
    if origin == "given":                                         # the polygons as given (relabelled) were best
        c2 = (reversed_second(pair) if found.reversed else pair).c2
        how = ("no matching found beats the polygons as given" + (" at their best starting vertex" if pair.closed else "")
               + backwards)
        return ShapeSpaceDistance(solution, found, pair.c1, np.roll(c2, -solution.shift, axis=0), how)
    if origin == "hint":
        how = "the matching passed as a hint beats those found by the search"
    else:
        how = f"matched by dynamic programming on {grid_points(k1, k2)} points per edge and coordinate ascent"
    how += f"; the registered polygon measured exactly on {len(registered.e1)} edges" + backwards
    return ShapeSpaceDistance(solution, found, registered.c1, registered.c2, how)


def _measured(pair: PolygonPair, found: Matching, options):
    """The exact solution on the pair registered by the matching ``found`` (of ``pair`` as given), and that pair."""
    registered = registered_pair(pair, found)
    inner = _inner_options(options, len(registered.e1))
    return EXACT_ROUTES[inner.route].solve(registered, inner), registered


def lower_bound(pair: PolygonPair, options, value: float) -> float:
    r"""A lower bound of the exact distance modulo rotations of the closed polygons of ``pair`` registered by any
    matching of value :math:`F` (:mod:`curvelib.planar.matching`).

    On each piece of the common refinement the Grassmann lifts of the two polygons
    (:func:`curvelib.planar.lift.unit_lift`, :math:`\sqrt2` times the matching's) are :math:`\pm\sqrt2A_i\sqrt{dx}` and
    :math:`\pm\sqrt2B_j\sqrt{dy}`, so whatever the signs :math:`s`, the rotation part of the registered pair is
    :math:`|Z| = 2\max_\alpha\mathrm{Re}(e^{i\alpha}\sum s\bar A_iB_j\sqrt{dx\,dy}) \le 2F`, and the principal angles have
    :math:`\cos\theta_1 + \cos\theta_2 = |Z|` (:func:`curvelib.planar.alignment.align_lifts`).
    :math:`\arccos^2` is convex and decreasing, so :math:`\theta_1^2 + \theta_2^2 \ge 2\arccos^2F`, and the distance,
    increasing in the frames' distance :math:`\sqrt{\theta_1^2 + \theta_2^2}`
    (:func:`curvelib.planar.solution.curve_distance`; a reparametrization keeps the lengths), is at least its value
    at :math:`\sqrt2\arccos F`.  ``F`` is raised by 1e-12 against its round-off (:math:`\arccos` is steep at 1)."""
    return curve_distance(pair, options, math.sqrt(2.0) * math.acos(min(value + 1e-12, 1.0)))


def _cannot_beat(pair: PolygonPair, options, value: float, best) -> bool:
    """Whether a matching of value ``value`` cannot give a distance below the exact solution ``best`` (closed
    curves modulo rotations): its :func:`lower_bound` above ``best.distance`` by more than round-off."""
    return best.status in ("converged", "collapse") and lower_bound(pair, options, value) > best.distance * (1 + 1e-9)


def _better(solution, best) -> bool:
    """Whether an exact solution beats the best so far: a distance found, and smaller."""
    if solution.status not in ("converged", "collapse"):
        return False
    return best.status not in ("converged", "collapse") or solution.distance < best.distance
