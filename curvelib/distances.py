r"""Geodesics between two polygons and their distance: the boundary value problem of Theorem 4.8.

Two polygons ``c1, c2`` with the same number of vertices (vertex ``i`` corresponds to vertex ``i``,
unless ``modulo_starting_point``) are joined by the geodesic :math:`c(t)`, :math:`t \in [0, 1]`, with
:math:`c(0) = c_1`, :math:`c(1) = c_2`; its length :math:`\sqrt{G_{c}(c_t, c_t)}` (constant along it) is
the distance it realises.  Translations are factored out; on request also rotations, scaling and the
starting vertex.  This module is the dispatcher:

- planar polygons (``d = 2``, ``method="exact"``, the default ``"auto"``): the closed forms of
  :mod:`curvelib.planar` (open curves on a sphere of lifts, closed curves on the Stiefel manifold,
  modulo rotations on the oriented Grassmannian), every quotient, the number without the path
  (:func:`distance`) or with it (:func:`geodesic_between`);
- any ``d`` (``method="shooting"``): Newton's method on the endpoint map ``u0 -> shoot(c1, u0, [0, 1]).c[-1]``,
  each step solved by GMRES (:func:`scipy.sparse.linalg.gmres`) whose products are exact directional
  derivatives of the endpoint map: the variational equation :math:`\dot p = Df(y)\,p` of the geodesic
  equation, integrated alongside it, with :math:`Df(y)\,p` by a complex step through the same kernel
  of Theorem 4.8 that :func:`curvelib.shoot` uses.  Damped by halving the step until the residual
  decreases; started from the straight line ``c2 - c1``.  Modulo rotations the unknowns include the
  rotation's angles, and zero angular momentum closes the system (the optimum is horizontal,
  Remark 4.3).  The result says whether it converged; a distance is never returned from a failed solve.
"""

from __future__ import annotations

import contextlib
import os
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import expm, expm_frechet
from scipy.sparse.linalg import LinearOperator, gmres

from . import _kernels as kern
from ._integrate import integrate
from ._validation import as_polygon_pair, check_bool
from .geodesic import AccelerationKernel, shoot
from .metric import metric, momentum
from .planar import distance as planar
from .planar.grassmann import grassmann_log
from .planar.lift import closed_frame
from .rotations import rotation_generators

__all__ = ["geodesic_between", "distance", "BoundaryGeodesic", "distance_matrix", "classical_mds", "grassmann_distance",
           "path_length"]

#: Budget of right-hand-side evaluations of one shot inside the Newton iteration: a trial step that
#: would need more (a velocity far too large, a near-collapse) counts as a failed trial.
_MAX_NFEV = 4_000


@dataclass
class BoundaryGeodesic:
    """The geodesic from ``c1`` to the target made of ``c2``, as returned by :func:`geodesic_between`.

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
        failed, or its shot geodesic left the immersions).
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

    @property
    def success(self) -> bool:
        return self.status in ("converged", "identical")


# ---------------------------------------------------------------- the endpoint map and its derivative

def _tangent_endpoint(c1, u0, v, closed, scale_invariant, rtol):
    r"""``(c(1), D c(1)[v])``: the endpoint of the geodesic from ``(c1, u0)`` and its derivative along ``v``.

    Integrates the geodesic equation together with its variational equation
    :math:`\dot p = Df(y)\,p`, :math:`p(0) = (0, v)`; the product :math:`Df(y)p` is a complex step,
    ``Im f(y + i s p) / s`` with ``s = 1e-30``, exact to round-off.  ``v`` has shape ``(n, d)``.
    """
    n, d = c1.shape
    nd = n * d
    step = 1e-30
    if scale_invariant:
        kernel = AccelerationKernel(d, n, closed, dtype=complex)

        def acc(c, u):
            return kernel(np.ascontiguousarray(c.T), np.ascontiguousarray(u.T))[0].T
    else:
        def acc(c, u):
            return kern.unscaled_acceleration(c, u, closed)[0]

    def rhs(_t, y):
        c, u, pc, pu = (y[k * nd:(k + 1) * nd].reshape(n, d) for k in range(4))
        perturbed = acc(c + 1j * step * pc, u + 1j * step * pu)
        return np.concatenate((u.ravel(), perturbed.real.ravel(), pu.ravel(), (perturbed.imag / step).ravel()))

    y0 = np.concatenate((c1.ravel(), u0.ravel(), np.zeros(nd), v.ravel()))
    scale = float(kern.lengths(kern.edges(c1, closed)).sum())
    atol = np.concatenate((np.full(2 * nd, rtol * scale), np.full(2 * nd, rtol * max(np.abs(v).max(), 1e-300))))
    run = integrate(rhs, np.array([0.0, 1.0]), y0, rtol=rtol, atol=atol, method="DOP853", max_nfev=_MAX_NFEV)
    if run.status != "completed":
        return None, None
    y = run.y[-1]
    return y[:nd].reshape(n, d), y[2 * nd:3 * nd].reshape(n, d)


def _kabsch(c1, c2):
    """The rotation ``R`` minimising ``|c1 - c2 @ R.T|`` (Euclidean, vertex by vertex), ``det R = 1``."""
    U, _, Vt = np.linalg.svd(c1.T @ c2)
    D = np.eye(c1.shape[1])
    D[-1, -1] = np.sign(np.linalg.det(U @ Vt)) or 1.0
    return U @ D @ Vt


# ---------------------------------------------------------------- public API

_STATUSES_WITH_DISTANCE = ("converged", "identical", "collapse")


def _options(c1, c2, closed, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point, method,
             sign_search):
    """Validate everything; returns the centred pair, the options and the method to use."""
    closed, c1, c2 = as_polygon_pair(c1, c2, closed)
    scale_invariant = check_bool(scale_invariant, "scale_invariant")
    modulo_rotations = check_bool(modulo_rotations, "modulo_rotations")
    modulo_scaling = check_bool(modulo_scaling, "modulo_scaling")
    modulo_starting_point = check_bool(modulo_starting_point, "modulo_starting_point")
    if method not in ("auto", "shooting", "exact"):
        raise ValueError(f"method must be 'auto', 'shooting' or 'exact', got {method!r}")
    n, d = c1.shape
    exact_possible = planar.has_exact_form(d, n, closed, modulo_rotations)
    if method == "exact" and not exact_possible:
        raise ValueError("method='exact' needs planar polygons (d = 2), and closed ones need n >= 4 vertices unless "
                         "modulo_rotations=True; use method='shooting'")
    use_exact = method == "exact" or (method == "auto" and exact_possible)
    if use_exact:
        planar_options = planar.check_options(closed, scale_invariant, modulo_rotations, modulo_scaling,
                                              modulo_starting_point, sign_search, n)
    else:
        if modulo_scaling or modulo_starting_point:
            raise ValueError("modulo_scaling and modulo_starting_point need the exact planar forms (planar polygons, "
                             "method='auto' or 'exact')")
        if sign_search not in ("auto", "exhaustive", "sweep"):
            raise ValueError(f"sign_search must be 'auto', 'exhaustive' or 'sweep', got {sign_search!r}")
        planar_options = None
    return closed, c1, c2, scale_invariant, modulo_rotations, use_exact, planar_options


def _times(t, samples):
    if t is None:
        if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2:
            raise ValueError(f"samples must be an integer >= 2, got {samples!r}")
        return np.linspace(0.0, 1.0, int(samples))
    from ._validation import as_times

    t = as_times(t)
    if t[0] < 0 or t[-1] > 1:
        raise ValueError(f"t must lie in [0, 1] (the geodesic runs from c1 at 0 to the target at 1), got [{t[0]}, {t[-1]}]")
    return t


def _exact_result(sol, t, path=True):
    """A :class:`BoundaryGeodesic` from a :class:`curvelib.planar.PlanarDistance`; the path only if ``path``."""
    distance = sol.distance if sol.status in _STATUSES_WITH_DISTANCE else np.nan
    if not path:
        return BoundaryGeodesic(distance, None, np.zeros(0), np.zeros((0,) + sol.c1.shape), sol.rotation, np.nan,
                                sol.status, sol.message, 0, "exact", sol.space, sol.shift, sol.scale, None, sol.signs)
    target = sol.target
    status, message = sol.status, sol.message
    geo = sol.path(t)
    if not geo.success and status == "converged":
        status = "collapse"
        message = (f"the shortest path leaves the immersions ({geo.message}): the distance is an infimum over paths "
                   "of polygons, not attained; the path is returned up to the collapse")
    residual = (float(np.abs(geo.c[-1] - target).max() / np.abs(target).max())
                if geo.success and len(geo.t) and geo.t[-1] == 1.0 else np.nan)
    if geo.success and not residual < 1e-8 and status == "converged":
        status, distance = "not_converged", np.nan
        message = f"the closed form does not reach the target (residual {residual:.1e}); try method='shooting'"
    return BoundaryGeodesic(distance, sol.u0, geo.t, geo.c, sol.rotation, residual, status, message, 0, "exact",
                            sol.space, sol.shift, sol.scale, target, sol.signs)


def geodesic_between(c1, c2, *, closed: bool = True, scale_invariant: bool = True, modulo_rotations: bool = False,
                     modulo_scaling: bool = False, modulo_starting_point: bool = False, method: str = "auto", t=None,
                     samples: int = 21, tol: float = 1e-10, max_iter: int = 25, u0=None, sign_search: str = "auto",
                     fallback: bool = False) -> BoundaryGeodesic:
    r"""The geodesic of :math:`G` from ``c1`` to ``c2`` and its length: the boundary value problem of Theorem 4.8.

    Parameters
    ----------
    c1, c2 : array_like, shape (n, d)
        Two polygons with the same number of vertices; vertex ``i`` of one corresponds to vertex
        ``i`` of the other unless ``modulo_starting_point``.  Both are centred.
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
    tol : float
        Shooting method: tolerance on the endpoint residual (relative to the size of ``c2``).
    max_iter : int
        Shooting method: budget of Newton steps (each solves its linear system by GMRES with at most
        80 exact directional derivatives of the endpoint map).
    u0 : array_like, shape (n, d), optional
        Shooting method: initial guess of the velocity (default: ``c2 - c1`` after centring and rotating).
    sign_search : str
        Exact forms of closed curves: ``"exhaustive"``, ``"sweep"`` or ``"auto"`` (see
        :func:`curvelib.planar.planar_distance`).
    fallback : bool
        If the exact form fails (status ``"not_converged"``), solve by the shooting method instead
        (the result's ``method`` says so).  Off by default: the failure is reported.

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
    closed, c1, c2, scale_invariant, modulo_rotations, use_exact, planar_options = _options(
        c1, c2, closed, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point, method, sign_search)
    times = _times(t, samples)
    n, d = c1.shape
    if not (modulo_rotations or modulo_scaling or modulo_starting_point) and np.abs(c1 - c2).max() <= 1e-14 * np.abs(c2).max():
        return BoundaryGeodesic(0.0, np.zeros_like(c1), times, np.repeat(c1[None], len(times), 0), np.eye(d), 0.0,
                                "identical", "c1 and c2 coincide (up to translation)", 0, "none", target=c2)
    if use_exact:
        res = _exact_result(planar.solve(c1, c2, closed, *planar_options), times)
        if res.status != "not_converged" or not fallback:
            return res
        shot = _shooting(c1, c2, times, closed, scale_invariant, modulo_rotations, tol, max_iter, u0)
        shot.message = f"{shot.message} (fallback after the exact form failed: {res.message})"
        return shot
    return _shooting(c1, c2, times, closed, scale_invariant, modulo_rotations, tol, max_iter, u0)


def distance(c1, c2, *, closed: bool = True, scale_invariant: bool = True, modulo_rotations: bool = False,
             modulo_scaling: bool = False, modulo_starting_point: bool = False, method: str = "auto",
             sign_search: str = "auto", check_collapse: bool = False, **shooting_options) -> float:
    """The geodesic distance from ``c1`` to ``c2``, without building the path where a closed form exists.

    The options are those of :func:`geodesic_between`; ``shooting_options`` (``tol``, ``max_iter``,
    ``u0``) go to the shooting method.  ``check_collapse=True`` also decides, from the formula, whether
    the shortest path collapses an edge (exact forms; the number is the same either way: an infimum
    over paths of polygons).  Raises ``RuntimeError`` with the solver's message if no distance was found.
    """
    if method in ("auto", "exact") and not shooting_options:       # clean planar input: light checks, no path
        value = planar.quick_distance(c1, c2, closed, scale_invariant, modulo_rotations, modulo_scaling,
                                      modulo_starting_point, sign_search, check_collapse)
        if value is not None:
            return value
    res = _distance_result(c1, c2, closed, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point,
                           method, sign_search, check_collapse, shooting_options)
    if res.status not in _STATUSES_WITH_DISTANCE:
        raise RuntimeError(f"no geodesic found ({res.status}): {res.message}")
    return res.distance


def _distance_result(c1, c2, closed, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point, method,
                     sign_search, check_collapse, shooting_options):
    unknown = set(shooting_options) - {"tol", "max_iter", "u0", "samples", "fallback"}
    if unknown:
        raise TypeError(f"distance() got unexpected keyword arguments {sorted(unknown)}")
    closed, c1, c2, scale_invariant, modulo_rotations, use_exact, planar_options = _options(
        c1, c2, closed, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point, method, sign_search)
    if use_exact:
        sol = planar.solve(c1, c2, closed, *planar_options, check_collapse=check_bool(check_collapse, "check_collapse"))
        res = _exact_result(sol, None, path=False)
        if res.status != "not_converged" or not shooting_options.get("fallback", False):
            return res
    opts = {k: v for k, v in shooting_options.items() if k in ("tol", "max_iter", "u0")}
    return _shooting(c1, c2, np.array([0.0, 1.0]), closed, scale_invariant, modulo_rotations, opts.get("tol", 1e-10),
                     opts.get("max_iter", 25), opts.get("u0"))


def _batchable(shapes, options):
    """Whether :func:`curvelib.planar.distance.distances_to` computes these distances (planar, closed, modulo rotations)."""
    allowed = {"closed", "scale_invariant", "modulo_rotations", "modulo_scaling", "modulo_starting_point", "method",
               "sign_search"}
    return (set(options) <= allowed and options.get("modulo_rotations") is True and options.get("closed", True) is True
            and options.get("scale_invariant", True) is True and options.get("method", "auto") in ("auto", "exact")
            and shapes[0].ndim == 2 and shapes[0].shape[1] == 2)


def _pair_rows(args):
    """Worker of :func:`distance_matrix`: the distances of row ``i`` to the shapes ``j > i`` (one BLAS thread)."""
    i, shapes, options, batched = args
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:                                        # the parallel extra is missing: BLAS runs as it is
        limit = contextlib.nullcontext()
    else:
        limit = threadpool_limits(1)
    with limit:
        if batched:
            search = options.get("sign_search", "auto")
            if search == "auto":
                search = "exhaustive" if len(shapes[i]) <= planar.EXHAUSTIVE_UP_TO else "sweep"
            return i, planar.distances_to(shapes[i], np.asarray(shapes[i + 1:]),
                                          modulo_scaling=options.get("modulo_scaling", False),
                                          modulo_starting_point=options.get("modulo_starting_point", False),
                                          sign_search=search)
        out = []
        for j in range(i + 1, len(shapes)):
            try:
                out.append(distance(shapes[i], shapes[j], **options))
            except RuntimeError as exc:
                raise RuntimeError(f"shapes {i} and {j}: {exc}") from None
        return i, np.array(out)


def distance_matrix(shapes, *, executor=None, progress=None, **options) -> np.ndarray:
    """Pairwise distances ``D[i, j] = distance(shapes[i], shapes[j], **options)``, shape ``(m, m)``.

    Parameters
    ----------
    shapes : sequence of array_like
        ``m`` polygons of one shape ``(n, d)``.
    executor : concurrent.futures.Executor, optional
        Where the rows are computed (a ``ProcessPoolExecutor`` here; a dask or ray cluster's executor
        works the same).  Each task is one row ``i`` against the shapes ``j > i`` and limits its BLAS to
        one thread (``threadpoolctl``, the ``parallel`` extra), since small matrix work in several
        processes otherwise oversubscribes the cores.  ``None``: in this process.
    progress : bool, optional
        Show a ``tqdm`` progress bar over the pairs (``None``: when there are more than 2000 pairs and
        tqdm is installed).
    **options
        Those of :func:`distance`.  Closed planar polygons modulo rotations (the shape analyst's case,
        with or without scaling and starting point) take the batched closed form
        (:func:`curvelib.planar.distance.distances_to`: one row at a time, the same numbers as
        :func:`distance`).

    Each unordered pair is solved once (the upper triangle is computed and mirrored); a pair that
    cannot be solved raises ``RuntimeError`` naming it.
    """
    shapes = [np.asarray(s, dtype=float) for s in shapes]
    m = len(shapes)
    if m == 0:
        return np.zeros((0, 0))
    batched = _batchable(shapes, options)
    if batched:
        for k, s in enumerate(shapes):                      # validate and centre once, as distance() would per pair
            _, shapes[k], _ = as_polygon_pair(s, shapes[0], True)
            planar.check_options(True, True, True, options.get("modulo_scaling", False),
                                 options.get("modulo_starting_point", False), options.get("sign_search", "auto"),
                                 len(s))
    D = np.zeros((m, m))
    tasks = [(i, shapes, options, batched) for i in range(m - 1)]
    bar = _progress_bar(progress, m * (m - 1) // 2)
    try:
        if executor is None:
            results = map(_pair_rows, tasks)
        else:
            results = executor.map(_pair_rows, tasks, chunksize=max(1, len(tasks) // (8 * (os.cpu_count() or 1))))
        for i, row in results:
            D[i, i + 1:] = row
            D[i + 1:, i] = row
            if bar is not None:
                bar.update(len(row))
    finally:
        if bar is not None:
            bar.close()
    return D


def _progress_bar(progress, total):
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
    _, c1, c2 = as_polygon_pair(c1, c2, True)
    if c1.shape[1] != 2:
        raise ValueError(f"grassmann_distance needs planar polygons, got d = {c1.shape[1]}")
    (Y1, r1), (Y2, r2) = closed_frame(c1), closed_frame(c2, signs=signs)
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


def classical_mds(D, dim: int = 2):
    r"""Classical (Torgerson) multidimensional scaling of a distance matrix ``(m, m)``.

    Returns ``(coordinates (m, dim), explained)``: the points whose Euclidean distances best match ``D``
    in the sense of the doubly centred Gram matrix :math:`B = -\frac12 JD^{\circ 2}J`, and the fraction of
    the positive eigenvalues of ``B`` that the ``dim`` largest carry (1 if ``D`` is Euclidean in ``dim``
    dimensions; a geodesic distance on a curved space need not be Euclidean at all).
    """
    D = np.asarray(D, dtype=float)
    if D.ndim != 2 or D.shape[0] != D.shape[1] or not np.allclose(D, D.T) or np.any(np.diag(D) != 0):
        raise ValueError("D must be a symmetric square matrix with a zero diagonal")
    m = len(D)
    J = np.eye(m) - 1.0 / m
    vals, vecs = np.linalg.eigh(-0.5 * J @ (D**2) @ J)
    order = np.argsort(vals)[::-1]
    vals, vecs = vals[order], vecs[:, order]
    top = np.clip(vals[:dim], 0, None)
    positive = vals[vals > 0].sum()
    return vecs[:, :dim] * np.sqrt(top), float(top.sum() / positive) if positive > 0 else 1.0


# ---------------------------------------------------------------- shooting, any d

def _shooting(c1, c2, t, closed, scale_invariant, modulo_rotations, tol, max_iter, u_guess):
    """Newton's method on the endpoint map, each step solved by GMRES with exact directional derivatives."""
    n, d = c1.shape
    nd = n * d
    weights = kern.section_weights(n, closed)
    gens = rotation_generators(d) if modulo_rotations else np.zeros((0, d, d))
    k = len(gens)
    R0 = _kabsch(c1, c2) if modulo_rotations else np.eye(d)
    size = float(np.abs(c2).max())
    # angular momentum of (c1, u): G(u, A_j c1) = <momentum(c1, A_j c1), u>, linear in u
    ang_rows = np.array([momentum(c1, c1 @ A.T, closed=closed).ravel() for A in gens]).reshape(k, nd)

    def generator(a):
        return np.einsum("k,kij->ij", a, gens)

    def target(a):
        return c2 @ (expm(generator(a)) @ R0).T

    def endpoint(u0):
        res = shoot(c1, u0, [0.0, 1.0], closed=closed, scale_invariant=scale_invariant, rtol=1e-12, atol=1e-14,
                    max_nfev=_MAX_NFEV)
        return res.c[-1] if res.success else None

    def residual(u0, a):
        """End minus target (centred), plus the centroid of u0 (which the end ignores), and the angular momentum."""
        end = endpoint(u0)
        if end is None:
            return None
        F = end - target(a) + weights @ u0
        return np.concatenate((F.ravel(), ang_rows @ u0.ravel())) / size

    u0 = np.asarray(target(np.zeros(k)) - c1 if u_guess is None else u_guess, dtype=float).reshape(n, d)
    a = np.zeros(k)
    F = residual(u0, a)
    if F is None:
        u0 = 0.5 * u0
        F = residual(u0, a)
    iterations, krylov = 0, 0
    while F is not None and np.abs(F).max() > tol and iterations < max_iter:
        iterations += 1
        uc = u0 - weights @ u0
        A_now = generator(a)

        def matvec(x, uc=uc, A_now=A_now):
            nonlocal krylov
            krylov += 1
            v, b = x[:nd].reshape(n, d), x[nd:]
            vc = v - weights @ v
            _, dend = _tangent_endpoint(c1, uc, vc, closed, scale_invariant, 1e-9)
            if dend is None:
                dend = np.zeros_like(v)
            dR = sum((bj * expm_frechet(A_now, G, compute_expm=False) for bj, G in zip(b, gens)), np.zeros((d, d)))
            dF = dend - c2 @ (dR @ R0).T + weights @ v
            return np.concatenate((dF.ravel(), ang_rows @ v.ravel())) / size

        op = LinearOperator((nd + k, nd + k), matvec=matvec, dtype=float)
        forcing = min(0.1, float(np.linalg.norm(F)))
        # a budget of 80 directional derivatives per step: near a solution J is close to the identity
        # (c(1) ~ c1 + u0) plus smoothing terms, and GMRES needs far fewer
        step, info = gmres(op, -F, rtol=forcing, atol=0.0, restart=min(nd + k, 40), maxiter=2)
        # damped: halve the step until the residual decreases (or give up)
        norm = np.linalg.norm(F)
        for damping in 0.5 ** np.arange(8):
            trial_u, trial_a = u0 + damping * step[:nd].reshape(n, d), a + damping * step[nd:]
            trial = residual(trial_u, trial_a)
            if trial is not None and np.linalg.norm(trial) < (1 - 1e-4 * damping) * norm:
                u0, a, F = trial_u, trial_a, trial
                break
        else:
            break
    u0 = u0 - weights @ u0
    R = expm(generator(a)) @ R0
    geo = shoot(c1, u0, t, closed=closed, scale_invariant=scale_invariant, rtol=1e-12, atol=1e-14)
    goal = c2 @ R.T
    if not geo.success:
        return BoundaryGeodesic(np.nan, u0, geo.t, geo.c, R, np.inf,
                                "edge_collapse" if geo.status == "edge_collapse" else "not_converged",
                                geo.message, iterations, "shooting")
    res = float(np.abs(geo.c[-1] - goal).max() / size)
    ok = res <= tol
    msg = (f"endpoint residual {res:.1e} after {iterations} Newton steps ({krylov} directional derivatives)" if ok else
           f"Newton's method stopped with endpoint residual {res:.1e} > tol = {tol:g} after {iterations} "
           f"step{'' if iterations == 1 else 's'}: the "
           "shapes may be too far apart for the straight-line start (pass u0), or no geodesic joins them inside the "
           "immersions")
    dist = float(np.sqrt(geo.energy[0])) if ok else np.nan
    return BoundaryGeodesic(dist, u0, geo.t, geo.c, R, res, "converged" if ok else "not_converged", msg,
                            iterations, "shooting")
