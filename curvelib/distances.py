r"""Geodesics between two polygons and their distance: the boundary value problem of Theorem 4.8.

Two polygons ``c1, c2`` with the same number of vertices (vertex ``i`` corresponds to vertex ``i``,
unless ``modulo_starting_point``) are joined by the geodesic :math:`c(t)`, :math:`t \in [0, 1]`, with
:math:`c(0) = c_1`, :math:`c(1) = c_2`; its length :math:`\sqrt{G_{c}(c_t, c_t)}` (constant along it) is
the distance it realises.  Translations are factored out; on request also rotations, scaling and the
starting vertex.

This module is the public face: it validates the polygons once (:mod:`curvelib._pairs`), parses the
options once (:mod:`curvelib._routes`, which names the route), and calls the route from :data:`ROUTES`:

- planar polygons: the exact routes of :mod:`curvelib.planar.exact` (open curves on a sphere of lifts,
  closed curves on the Stiefel manifold, modulo rotations on the oriented Grassmannian), every
  quotient, the number without the path (:func:`distance`) or with it (:func:`geodesic_between`);
- any ``d`` (``method="shooting"``, and closed planar triangles without the rotation quotient): Newton's
  method on the endpoint map (:mod:`curvelib.shooting`).

``fallback=True`` chains the two in one place (:func:`solve`): where an exact route fails, the shooting
method takes over, and its geodesic is checked against the best one the exact search had found.
"""

from __future__ import annotations

import contextlib
import os

import numpy as np

from ._boundary import STATUSES_WITH_DISTANCE, BoundaryGeodesic, boundary_result
from ._pairs import pair_from_set, pair_of, polygon_set, ragged_polygon_set
from ._routes import _CACHE, Route, cached_options, parse_options
from ._validation import as_times, check_bool
from .metric import metric
from .outlines import check_one_orientation
from .planar.alignment import grassmann_row
from .planar.exact import EXACT_ROUTES
from .planar.grassmann import grassmann_log
from .planar.lift import closed_frame
from .planar.matching import search_threads
from .planar.shape_space import reparametrization_route
from .shooting import shooting_route

__all__ = ["geodesic_between", "distance", "BoundaryGeodesic", "distance_matrix", "DistanceMatrix", "grassmann_distance",
           "path_length", "ROUTES", "solve", "fall_back"]

#: Every route by name (:mod:`curvelib._routes`), each a ``Route(solve, number)`` whose ``solve(pair, options)``
#: returns the route's solution.
#:
#: :meta hide-value:
ROUTES = {**EXACT_ROUTES, "reparametrization": Route(reparametrization_route), "shooting": Route(shooting_route)}
#: Routes with a batched form for :func:`distance_matrix`, each ``row(shapes, i, options)`` giving the distances of
#: ``shapes[i]`` to ``shapes[i + 1:]``, the same numbers as the route one pair at a time.
#:
#: :meta hide-value:
BATCHED_ROUTES = {"grassmann": grassmann_row}


def solve(pair, options):
    """The route's solution for a validated pair and parsed options; with ``fallback``, shoot where it fails."""
    solution = ROUTES[options.route].solve(pair, options)
    if solution.status == "not_converged" and options.fallback:
        return fall_back(pair, options, solution)
    return solution


def fall_back(pair, options, failed):
    """The shooting method where the exact route failed (``failed``, its solution): the one place they are chained.

    A shot geodesic longer than the best geodesic the exact search found is no shortest path: its status
    is ``"not_minimal"`` and ``bounds`` brackets the distance.
    """
    shot = shooting_route(pair, options)
    shot.bounds = lower, upper = failed.bounds
    shot.message = f"{shot.message} (fallback after the exact form failed: {failed.message})"
    if shot.status == "converged" and not shot.distance <= upper * (1 + 1e-9):
        shot.status = "not_minimal"
        shot.message = (f"the shooting method reached the target by a geodesic of length {shot.distance:.6g}, longer "
                        f"than one of length {upper:.6g} that the exact search found: the distance lies in "
                        f"[{lower:.6g}, {upper:.6g}] ({failed.message})")
    return shot


def _options(pair, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point, method, sign_search,
             check_collapse, fallback, tol, max_iter, u0, modulo_reparametrization=False, modulo_reversal=False):
    """The parsed options (cached when every flag is a bool and no shooting option is given)."""
    n, d = pair.c1.shape
    if tol is None and max_iter is None and u0 is None:
        key = (pair.closed, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point, method,
               sign_search, check_collapse, fallback, modulo_reparametrization, modulo_reversal)
        if all(flag is True or flag is False for flag in key[:5] + key[7:]) and type(method) is str \
                and type(sign_search) is str:
            return cached_options(key, n, d)
    return parse_options(n, d, closed=pair.closed, scale_invariant=scale_invariant, modulo_rotations=modulo_rotations,
                         modulo_scaling=modulo_scaling, modulo_starting_point=modulo_starting_point, method=method,
                         sign_search=sign_search, check_collapse=check_collapse, fallback=fallback, tol=tol,
                         max_iter=max_iter, u0=u0, modulo_reparametrization=modulo_reparametrization,
                         modulo_reversal=modulo_reversal)


def _pair(c1, c2, closed, modulo_reparametrization, modulo_reversal):
    """The validated pair: of one shape, or (modulo reparametrization) of any numbers of vertices."""
    if modulo_reparametrization is False:
        if modulo_reversal is not False:                        # before the shapes, whose check would mislead
            check_bool(modulo_reversal, "modulo_reversal")
            raise ValueError("modulo_reversal (orientation-reversing reparametrizations) needs "
                             "modulo_reparametrization=True")
        return pair_of(c1, c2, closed)
    check_bool(modulo_reparametrization, "modulo_reparametrization")
    return pair_of(c1, c2, closed, same_shape=False)


def _times(t, samples):
    if t is None:
        if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2:
            raise ValueError(f"samples must be an integer >= 2, got {samples!r}")
        return np.linspace(0.0, 1.0, int(samples))
    t = as_times(t)
    if t[0] < 0 or t[-1] > 1:
        raise ValueError(f"t must lie in [0, 1] (the geodesic runs from c1 at 0 to the target at 1), got [{t[0]}, {t[-1]}]")
    return t


def geodesic_between(c1, c2, *, closed: bool = True, scale_invariant: bool = True, modulo_rotations: bool = False,
                     modulo_scaling: bool = False, modulo_starting_point: bool = False, method: str = "auto", t=None,
                     samples: int = 21, sign_search: str = "auto", check_collapse: bool = False, fallback: bool = False,
                     tol=None, max_iter=None, u0=None, modulo_reparametrization: bool = False,
                     modulo_reversal: bool = False) -> BoundaryGeodesic:
    r"""The geodesic of :math:`G` from ``c1`` to ``c2`` and its length: the boundary value problem of Theorem 4.8.

    Parameters
    ----------
    c1, c2 : array_like, shape (n, d)
        Two polygons with the same number of vertices; vertex ``i`` of one corresponds to vertex
        ``i`` of the other unless ``modulo_starting_point``.  Translations do not matter.
    closed : bool
        ``False``: open polygons (Remark 4.4).
    scale_invariant : bool
        ``False``: the metric without :math:`1/\ell_c` (:mod:`curvelib.unscaled`).
    modulo_rotations : bool
        Minimise also over rotations of ``c2`` (Remark 4.3); ``rotation`` reports the optimum.
    modulo_scaling : bool
        Minimise also over the scale of ``c2`` (planar, :math:`G` only); ``scale`` reports it.
    modulo_starting_point : bool
        Minimise also over the cyclic relabellings of the vertices of ``c2`` (closed planar polygons);
        ``shift`` reports it.
    method : str
        ``"exact"`` (planar polygons: the closed forms of :mod:`curvelib.planar`), ``"shooting"`` (any
        ``d``) or ``"auto"`` (exact where available: planar, and closed polygons with ``n >= 4``
        vertices or modulo rotations).
    t : array_like, optional
        Times in [0, 1] at which the path is returned (default: ``samples`` equally spaced times).
    samples : int
        Number of times when ``t`` is not given.
    sign_search : str
        Closed planar curves: ``"exhaustive"``, ``"sweep"`` or ``"auto"`` (exhaustive up to 12 edges: see
        :mod:`curvelib.planar.sign_search`, which says what each finds); ignored on the other routes.
    check_collapse : bool
        Exact routes: decide from the formula whether the shortest path collapses an edge.
    fallback : bool
        If the exact form fails (status ``"not_converged"``), solve by the shooting method instead (the
        result's ``method`` says so; ``"not_minimal"`` if its geodesic is longer than one the exact search
        found).  Off by default: the failure is reported.  Not with ``modulo_scaling`` or
        ``modulo_starting_point``, which the shooting method does not take.
    tol : float, optional
        Shooting method: tolerance on the endpoint residual relative to the size of ``c2`` (default 1e-10).
    max_iter : int, optional
        Shooting method: budget of Newton steps (default 25; each solves its linear system by GMRES with
        at most 80 exact directional derivatives of the endpoint map).
    u0 : array_like, shape (n, d), optional
        Shooting method: initial guess of the velocity (default: ``c2 - c1`` after centring and rotating).

    modulo_reparametrization : bool
        Shape space (planar polygons): minimise also over the reparametrizations of ``c2`` (Remark 2.6; for closed
        curves they include the starting point, so ``modulo_starting_point`` is implied), which may then have another
        number of vertices.  The geodesic runs from ``c1`` (subdivided: ``refined``) to the registered ``c2``
        (``registered``), both on the common refinement of the ``matching`` (:mod:`curvelib.planar.shape_space`: an
        exact distance to a genuine reparametrization, found by a heuristic search, whose two sides run in two threads
        where there are two cores, :data:`curvelib.planar.matching.THREADS`; in a pool of your own, set it to 1).
    modulo_reversal : bool
        With ``modulo_reparametrization``: the orientation-reversing reparametrizations too (``c2`` traced backwards).

    ``tol``, ``max_iter`` and ``u0`` steer the shooting method only: on an exact route (a closed form) they
    raise a ``ValueError`` unless ``fallback=True``.

    Returns
    -------
    BoundaryGeodesic
        Check ``status`` (or ``success``): a failed solve reports ``"not_converged"`` or
        ``"edge_collapse"`` with ``distance = nan``, never a wrong number.

    Examples
    --------
    :math:`G` is scale-invariant with :math:`\frac{d}{dt}\log\ell_c = G_c(c, c_t)`, so a curve and its
    double are :math:`\log 2` apart; modulo rotations a turned copy is at distance 0:

    >>> import numpy as np
    >>> import curvelib as cl
    >>> c = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.2], [0.1, -1.0]])
    >>> bool(np.isclose(cl.distance(c, 2 * c), np.log(2), rtol=1e-10))
    True
    >>> res = cl.geodesic_between(c, c @ [[0.0, 1.0], [-1.0, 0.0]], modulo_rotations=True)
    >>> res.status, res.method, res.space, bool(res.distance < 1e-12)
    ('converged', 'exact', 'grassmann', True)
    """
    pair = _pair(c1, c2, closed, modulo_reparametrization, modulo_reversal)
    options = _options(pair, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point, method,
                       sign_search, check_collapse, fallback, tol, max_iter, u0, modulo_reparametrization,
                       modulo_reversal)
    times = _times(t, samples)
    if not (options.modulo_rotations or options.modulo_scaling or options.modulo_starting_point
            or options.modulo_reparametrization):
        from ._kernels import centroid

        a, b = pair.c1 - centroid(pair.c1, pair.closed), pair.c2 - centroid(pair.c2, pair.closed)
        if np.abs(a - b).max() <= 1e-14 * np.abs(b).max():
            return BoundaryGeodesic(distance=0.0, u0=np.zeros_like(a), t=times, c=np.repeat(a[None], len(times), 0),
                                    rotation=np.eye(a.shape[1]), residual=0.0, status="identical",
                                    message="c1 and c2 coincide (up to translation)", iterations=0, method="none",
                                    target=b, closed=pair.closed)
    return boundary_result(solve(pair, options), times)


def distance(c1, c2, *, closed: bool = True, scale_invariant: bool = True, modulo_rotations: bool = False,
             modulo_scaling: bool = False, modulo_starting_point: bool = False, method: str = "auto",
             sign_search: str = "auto", check_collapse: bool = False, fallback: bool = False, tol=None, max_iter=None,
             u0=None, modulo_reparametrization: bool = False, modulo_reversal: bool = False) -> float:
    """The geodesic distance from ``c1`` to ``c2``, without building the path where a closed form exists.

    The options are those of :func:`geodesic_between`.  ``check_collapse=True`` also decides, from the
    formula, whether the shortest path collapses an edge (exact forms; the number is the same either way:
    an infimum over paths of polygons).  Raises ``RuntimeError`` with the solver's message if no distance
    was found.
    """
    pair = _pair(c1, c2, closed, modulo_reparametrization, modulo_reversal)
    options = None
    if tol is None and max_iter is None and u0 is None and (scale_invariant is True or scale_invariant is False) \
            and (modulo_rotations is True or modulo_rotations is False) \
            and (modulo_scaling is True or modulo_scaling is False) \
            and (modulo_starting_point is True or modulo_starting_point is False) \
            and (check_collapse is True or check_collapse is False) and (fallback is True or fallback is False) \
            and type(method) is str and type(sign_search) is str \
            and (modulo_reversal is True or modulo_reversal is False):
        # the options of an earlier call, by their values (the flags are bools, so 1 cannot stand for True)
        options = _CACHE.get(((pair.closed, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point,
                               method, sign_search, check_collapse, fallback, modulo_reparametrization, modulo_reversal),
                              pair.c1.shape[0], pair.c1.shape[1]))
    if options is None:
        options = _options(pair, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point, method,
                           sign_search, check_collapse, fallback, tol, max_iter, u0, modulo_reparametrization,
                           modulo_reversal)
    route = ROUTES[options.route]
    if route.number is not None:                                     # the number alone, where that is cheaper
        value = route.number(pair, options)
        if value is not None:
            return value
    solution = route.solve(pair, options)                            # solve(), inline: one call fewer on the fast path
    if solution.status == "not_converged" and options.fallback:
        solution = fall_back(pair, options, solution)
    if solution.status not in STATUSES_WITH_DISTANCE:
        raise RuntimeError(f"no geodesic found ({solution.status}): {solution.message}")
    return solution.distance


class DistanceMatrix(np.ndarray):
    """A distance matrix ``(m, m)`` (an ``ndarray``) with the pairs that :func:`distance_matrix` could not solve.

    ``failures``: a tuple of ``(i, j, status, message)``, empty unless ``errors="nan"`` met a failure
    (the entries of those pairs are ``nan``).
    """

    def __array_finalize__(self, obj):
        self.failures = getattr(obj, "failures", ())


def _pair_rows(args):
    """Worker of :func:`distance_matrix`: row ``i`` against the shapes ``j > i`` (one BLAS thread), and its failures;
    on an executor (``pooled``) the matching's search in one thread too (the workers fill the cores)."""
    i, shapes, options, pooled = args
    limit = contextlib.ExitStack()
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:                                        # the parallel extra is missing: BLAS runs as it is
        pass
    else:
        limit.enter_context(threadpool_limits(1))
    if pooled:
        limit.enter_context(search_threads(1))
    with limit:
        batch = BATCHED_ROUTES.get(options.route)
        if batch is not None:
            return i, batch(shapes, i, options), []
        row, failed = [], []
        for j in range(i + 1, len(shapes.P)):
            solution = solve(pair_from_set(shapes, i, j), options)
            if solution.status in STATUSES_WITH_DISTANCE:
                row.append(solution.distance)
            else:
                row.append(np.nan)
                failed.append((i, j, solution.status, solution.message))
        return i, np.array(row), failed


def distance_matrix(shapes, *, executor=None, progress=None, errors: str = "raise", **options) -> DistanceMatrix:
    """Pairwise distances ``D[i, j] = distance(shapes[i], shapes[j], **options)``, shape ``(m, m)``.

    Parameters
    ----------
    shapes : sequence of array_like
        ``m >= 1`` polygons of one shape ``(n, d)``, validated once each (an error names the shape by its
        index).  Closed planar shapes must all turn the same way (a shape traced backwards is far from
        itself for every quotient here): :func:`curvelib.resample` orients them.
    executor : concurrent.futures.Executor, optional
        Where the rows are computed (a ``ProcessPoolExecutor``, or a dask.distributed ``Client``'s
        ``get_executor()``; on macOS and Windows, where processes are spawned, create the pool under
        ``if __name__ == "__main__":``).  Each task is one row ``i`` against the shapes ``j > i`` and limits
        its BLAS to one thread (``threadpoolctl``, the ``parallel`` extra) and the matching's search modulo
        reparametrization to one (:data:`curvelib.planar.matching.THREADS`).  ``None``: in this process (the
        search in two threads where there are cores).
    progress : bool, optional
        Show a ``tqdm`` progress bar over the pairs (``None``: when there are more than 2000 pairs and
        tqdm is installed).
    errors : str
        ``"raise"``: a pair that cannot be solved raises ``RuntimeError`` naming both shapes and the reason;
        ``"nan"``: its entries are ``nan`` and the matrix lists it in ``failures``.
    **options
        Those of :func:`distance`, parsed once.  Closed planar polygons modulo rotations (the shape
        analyst's case, with or without scaling and starting point) take the batched closed form
        (:func:`curvelib.planar.alignment.grassmann_row`: one row at a time, the same numbers as
        :func:`distance`).

    Returns
    -------
    DistanceMatrix
        Symmetric with a zero diagonal; each unordered pair is solved once.
    """
    if errors not in ("raise", "nan"):
        raise ValueError(f"errors must be 'raise' or 'nan', got {errors!r}")
    if executor is not None and not callable(getattr(executor, "map", None)):
        raise TypeError(f"executor must be a concurrent.futures.Executor (with a map method), got {executor!r}")
    unknown = set(options) - {"closed", "scale_invariant", "modulo_rotations", "modulo_scaling", "modulo_starting_point",
                              "method", "sign_search", "check_collapse", "fallback", "tol", "max_iter",
                              "modulo_reparametrization", "modulo_reversal"}
    if unknown:
        raise TypeError(f"distance_matrix() got unexpected keyword argument(s) {sorted(unknown)}")
    closed = options.pop("closed", True)
    if options.get("modulo_reparametrization", False) is not False:
        check_bool(options["modulo_reparametrization"], "modulo_reparametrization")
        polygons = ragged_polygon_set(shapes, closed)           # shape space: any numbers of vertices
        m, n, d = len(polygons.P), min(len(p) for p in polygons.P), 2
    else:
        polygons = polygon_set(shapes, closed)
        m, n, d = polygons.P.shape
    parsed = parse_options(n, d, closed=polygons.closed, **options)
    if polygons.closed and d == 2 and not parsed.modulo_reversal:
        check_one_orientation(polygons.P, hint="; or, modulo reparametrization, pass modulo_reversal=True"
                              if parsed.modulo_reparametrization else "")
    D = np.zeros((m, m)).view(DistanceMatrix)
    tasks = [(i, polygons, parsed, executor is not None) for i in range(m - 1)]
    bar = _progress_bar(progress, m * (m - 1) // 2)
    failures = []
    try:
        if executor is None:
            results = map(_pair_rows, tasks)
        else:
            results = executor.map(_pair_rows, tasks, chunksize=max(1, len(tasks) // (8 * (os.cpu_count() or 1))))
        for i, row, failed in results:
            if failed and errors == "raise":
                j, status, message = failed[0][1:]
                raise RuntimeError(f"shapes {i} and {j}: no geodesic found ({status}): {message}")
            failures.extend(failed)
            D[i, i + 1:] = row
            D[i + 1:, i] = row
            if bar is not None:
                bar.update(len(row))
    finally:
        if bar is not None:
            bar.close()
    D.failures = tuple(failures)
    return D


def _progress_bar(progress, total):
    if progress is not None and progress is not True and progress is not False:
        raise TypeError(f"progress must be True, False or None, got {progress!r}")
    if progress is False or (progress is None and total <= 2000):
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        if progress:
            raise ImportError("progress=True needs tqdm (pip install tqdm)") from None
        return None
    return tqdm(total=total, unit="pair", desc="distances")


def grassmann_distance(c1, c2, signs=None) -> float:
    r"""The distance modulo rotations of two closed planar polygons for a *given* sign pattern of the second lift.

    :math:`\sqrt{4\log^2(r_2/r_1) + 2(\theta_1^2 + \theta_2^2)}` on the oriented Grassmannian
    (:mod:`curvelib.planar.grassmann`), with ``signs`` (shape ``(n,)``, entries +-1) multiplying the lift
    of ``c2`` edge by edge; ``None`` takes the principal square root on every edge.
    :func:`geodesic_between` (``modulo_rotations=True``) minimises this over the signs.
    """
    pair = pair_of(c1, c2, True)
    if pair.e1 is None:
        raise ValueError(f"grassmann_distance needs planar polygons, got d = {pair.c1.shape[1]}")
    (Y1, r1), (Y2, r2) = closed_frame(pair.c1), closed_frame(pair.c2, signs=signs)
    theta = grassmann_log(Y1, Y2)[1]
    return float(np.sqrt(4 * np.log(r2 / r1) ** 2 + 2 * np.sum(theta**2)))


def path_length(t, c, *, closed: bool = True) -> float:
    r"""The :math:`G`-length :math:`\int\sqrt{G_c(c_t, c_t)}\,dt` of a sampled path of polygons.

    ``t`` (T,) and ``c`` (T, n, d): velocities by second-order differences (``numpy.gradient``), the
    integral by the trapezoid rule, so the result is accurate to :math:`O(\Delta t^2)`.  For a
    geodesic it is the distance; for any other path joining the same ends it is larger.
    """
    t, c = np.asarray(t, dtype=float), np.asarray(c, dtype=float)
    velocity = np.gradient(c, t, axis=0)
    speed = [np.sqrt(metric(ci, vi, vi, closed=closed)) for ci, vi in zip(c, velocity)]
    return float(np.trapezoid(speed, t))
