r"""Shape statistics of planar polygons modulo rotations (and scaling, and the starting vertex of closed ones).

The space: a closed planar polygon is a frame ``Y`` and a radius ``r`` (:func:`curvelib.planar.closed_frame`),
:math:`G = 4(\delta\log r)^2 + 2|\delta Y|^2`, and modulo rotations the frame part is the oriented
Grassmannian of 2-planes (:mod:`curvelib.planar.grassmann`), whose exponential and logarithm are
exact.  Modulo the starting vertex, the cyclic relabellings act by permuting the rows of ``Y``;
modulo scaling the radial factor drops.  Open polygons are the same with the sphere of unit lifts in place of
the Stiefel manifold (:mod:`curvelib.planar.sphere`): ``Y`` is the unit lift written as a real array, the
rotations turn it inside its complex line, and the quotient is a complex projective space.  The geometry of
each quotient is looked up by the route of its distance (:data:`GEOMETRIES`, keyed like
:data:`curvelib.distances.ROUTES`).  On this quotient:

- :func:`frechet_mean`: the Karcher mean (a minimiser of the sum of squared distances), by the
  fixed-point iteration :math:`\mu \leftarrow \exp_\mu(\frac1m\sum_j\log_\mu x_j)` with every shape
  re-aligned to the current mean (shift, signs, rotation) at each step;
- :func:`tangent_pca`: principal geodesic directions at the mean (PCA of the logarithms, in the
  metric :math:`G`);
- :func:`knn_classify`: leave-one-out nearest-neighbour classification from a distance matrix;
- :func:`procrustes_distance_matrix`: the :math:`L^2` Procrustes baseline (rotation, scale and
  starting vertex optimised), for comparison.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._pairs import pair_of, polygon_set, ragged_polygon_set
from ._routes import parse_options
from ._validation import as_count, as_positive_scalar, as_real_array, check_bool, check_finite
from .outlines import check_one_orientation
from .planar.alignment import grassmann_alignment
from .planar.grassmann import grassmann_log
from .planar.lift import basic_mapping, complex_edges, edge_lift, frame_of_lift, frame_of_unit_lift, lift_of_frame, unit_lift_of_frame
from .planar.matching import common_refinement
from .planar.shape_space import reparametrization_route
from .planar.signs import Sweep
from .planar.stiefel import stiefel_exp

__all__ = ["frechet_mean", "FrechetMean", "STEP_HALVINGS", "LONGEST_STEP", "tangent_pca", "TangentPCA",
           "knn_classify", "procrustes_distance_matrix", "classical_mds"]


def _frames(shapes, closed):
    r"""Validated, centred planar polygons ``(m, n, 2)`` of one orientation (closed ones), their frames and radii.

    The frame is the unit lift :math:`\sqrt{2e/L}` as a real array ``(edges, 2)`` (orthonormal columns for closed
    polygons, Frobenius norm :math:`\sqrt2` either way) and :math:`r = \sqrt{2L}`.
    """
    polygons = polygon_set(shapes, closed)
    if polygons.E is None:
        raise ValueError(f"shape statistics are for planar polygons (n, 2), got d = {polygons.P.shape[2]}")
    P = polygons.P - polygons.P.mean(axis=1, keepdims=True)
    if closed:
        check_one_orientation(P)
    Y, r = frame_of_lift(edge_lift(complex_edges(P, closed)))
    return P, Y, r


def polygon_of_frame(Y, r, closed=True):
    """The centred polygon of a frame ``Y`` (``(edges, 2)``) and radius ``r`` (``r^2 = 2`` length): ``(n, 2)``."""
    return basic_mapping(lift_of_frame(Y, r), closed=closed)


@dataclass
class FrechetMean:
    """The result of :func:`frechet_mean`.

    Attributes
    ----------
    mean : ndarray, shape (n, 2)
        The mean polygon (centred); with ``modulo_scaling`` its length is the geometric mean of the lengths.
    frame, radius :
        Its frame (``(n, 2)``) and radius.
    status : str
        ``"converged"`` (the Riemannian gradient below ``tol``), ``"not_converged"`` (``max_iter`` steps), or
        ``"stalled"``: no step along the mean logarithm, down to :data:`STEP_HALVINGS` halvings of it, lowers the sum of
        squared distances (the alignments, discrete choices, change under it); the mean is the last one that did.
    iterations : int
    gradient_norm : float
        :math:`G`-norm of the mean of the logarithms at the last step.
    tangents : ndarray, shape (m, n, 2)
        The frame parts of the logarithms :math:`\\log_\\mu x_j` (horizontal: :math:`Y_\\mu^T\\delta Y = 0`).
    log_radii : ndarray, shape (m,)
        Their radial parts :math:`\\log(r_j/r_\\mu)` (zeros modulo scaling).
    distances : ndarray, shape (m,)
        The distances from the mean to each shape.
    shifts : ndarray, shape (m,)
        The starting vertex of each shape matched to vertex 0 of the mean (zeros modulo reparametrization).
    modulo_scaling, modulo_starting_point, closed, modulo_reparametrization : bool
    """

    mean: np.ndarray
    frame: np.ndarray
    radius: float
    status: str
    iterations: int
    gradient_norm: float
    tangents: np.ndarray
    log_radii: np.ndarray
    distances: np.ndarray
    shifts: np.ndarray
    modulo_scaling: bool
    modulo_starting_point: bool
    closed: bool = True
    modulo_reparametrization: bool = False

    @property
    def success(self) -> bool:
        return self.status == "converged"

    @property
    def geometry(self):
        """The geometry of the quotient (closed or open polygons modulo rotations)."""
        return _ClosedRotations if self.closed else _OpenRotations


class _ClosedRotations:
    """Closed polygons modulo rotations: the oriented Grassmannian of the frames (:mod:`curvelib.planar.grassmann`)."""

    closed = True

    @staticmethod
    def logs(Y_mu, Y, modulo_starting_point, search):
        """``(dY, theta2, shifts)``: horizontal logarithms at ``Y_mu``, their squared frame angles, the relabellings."""
        shifts, _, aligned = grassmann_alignment(Y_mu, Y, modulo_starting_point=modulo_starting_point, search=search)
        dY, theta, _ = grassmann_log(Y_mu, aligned)
        return dY, np.sum(theta**2, axis=-1), shifts

    @staticmethod
    def exp(Y, dY):
        """The end of the horizontal geodesic from ``Y`` with velocity ``dY``."""
        return stiefel_exp(Y, dY)([1.0])[0]


class _OpenRotations:
    r"""Open polygons modulo rotations: unit lifts on the sphere :math:`|Y| = \sqrt2`, each turned inside its complex
    line and signed edge by edge to the point nearest ``Y_mu`` (the sweep of :mod:`curvelib.planar.open_curves`)."""

    closed = False

    @staticmethod
    def logs(Y_mu, Y, modulo_starting_point, search):
        u, vs = unit_lift_of_frame(Y_mu), unit_lift_of_frame(Y)
        z = np.conj(u) * vs                                           # <u_i, s_i v_i> = Re(s_i z_i), per edge
        sweep = Sweep(z, z[..., None], symmetric=True)                # |sum_i s_i z_i| is the same for -s
        totals = sweep.totals[..., 0]                                 # (m, candidates)
        best = np.abs(totals).argmax(axis=1)
        signs = np.array([sweep.pattern((j,), best[j]) for j in range(len(vs))])
        total = totals[np.arange(len(vs)), best]
        phase = np.where(total != 0, np.conj(total) / np.where(total != 0, np.abs(total), 1.0), 1.0)
        aligned = phase[:, None] * signs * vs                         # sum_i conj(u_i) aligned_i = |total| > 0
        cosine = 0.5 * np.abs(total)                                  # |u|^2 = |v|^2 = 2
        normal = aligned - cosine[:, None] * u
        sine = np.sqrt(0.5 * np.sum(np.abs(normal) ** 2, axis=1))     # accurate when the angle is small
        theta = np.arctan2(sine, cosine)
        tangent = normal * np.where(sine > 0, theta / np.where(sine > 0, sine, 1.0), 0.0)[:, None]
        return frame_of_unit_lift(tangent), 2 * theta**2, np.zeros(len(vs), int)

    @staticmethod
    def exp(Y, dY):
        speed = np.sqrt(0.5 * np.sum(dY**2))                          # the angle travelled on the sphere |Y| = sqrt 2
        return Y * np.cos(speed) + dY * (np.sin(speed) / speed if speed > 0 else 1.0)


#: Halvings of a Karcher step that raises the sum of squared distances before :func:`frechet_mean` reports "stalled".
STEP_HALVINGS = 8
#: Modulo reparametrization, the longest step tried, in mean logarithms (the Barzilai-Borwein length, capped).
LONGEST_STEP = 8.0

#: The geometry of each quotient by the route of its distance (:mod:`curvelib._routes`).
GEOMETRIES = {"grassmann": _ClosedRotations, "open modulo rotations": _OpenRotations}


def _logs(geometry, Y_mu, r_mu, Y, r, modulo_scaling, modulo_starting_point, search):
    dY, theta2, shifts = geometry.logs(Y_mu, Y, modulo_starting_point, search)
    rho = np.zeros(len(Y)) if modulo_scaling else np.log(r / r_mu)
    return dY, rho, np.sqrt(4 * rho**2 + 2 * theta2), shifts


def _refined_frame(c, closed):
    """The frame ``(edges, 2)`` and radius of one planar polygon (not centred: the frame sees only the edges)."""
    Y, r = frame_of_lift(edge_lift(complex_edges(c[None], closed)))
    return Y[0], float(r[0])


def _registered_logs(geometry, Y_mu, r_mu, polygons, options, search, hints):
    r"""Modulo reparametrization: the logarithm at the mean of each shape registered to it, on the mean's edges.

    Each shape is matched to the mean (the route of :mod:`curvelib.planar.shape_space`); on the common refinement
    the mean is the same curve and the registered shape a polygon vertex for vertex against it, whose logarithm is
    that of the quotient (``geometry``).  The refined mean's frame row on a piece that covers the share ``tau`` of the
    mean's edge ``i`` is :math:`\sqrt\tau\,Y_i`, so the mean's polygons of its own ``k`` edges are a linear slice of
    the refined ones, totally geodesic (Theorem 4.1), and the gradient along them is the orthogonal projection of the
    refined logarithm, :math:`\delta Y_i = \sum_{\text{pieces of } i}\pm\sqrt\tau\,\delta Y_p` (the sign that of the
    refined frame's row against :math:`Y_i`: the refined frame is a principal lift, the mean's need not be; it keeps
    :math:`Y^T\delta Y`, so tangency and horizontality).  ``hints``: each shape's matching to an earlier mean of the
    same ``k`` vertices (or None), measured beside the search's (so that a distance never exceeds the one along the
    earlier registration, continuous in the mean).  Returns ``((dY (m, k, 2), rho, distances, shifts), matchings)``."""
    closed = polygons.closed
    mu = polygon_of_frame(Y_mu, r_mu, closed)
    k = len(Y_mu)
    logs, rho, dist = np.zeros((len(polygons.P), k, 2)), np.zeros(len(polygons.P)), np.zeros(len(polygons.P))
    matchings = []
    for j, c in enumerate(polygons.P):
        found = reparametrization_route(pair_of(mu, c, closed, same_shape=False), options,
                                        hints=() if hints is None else (hints[j],))
        matchings.append(found.matching)
        if found.status not in ("converged", "collapse"):
            raise RuntimeError(f"shapes[{j}]: no geodesic to the mean found ({found.status}): {found.message}")
        x = common_refinement(found.matching, k, len(c) if closed else len(c) - 1, closed)[0]
        Y_ref, _ = _refined_frame(found.refined, closed)
        Y_reg, r_j = _refined_frame(found.registered, closed)
        dY, theta2, _ = geometry.logs(Y_ref, Y_reg[None], False, search)
        tau = np.mod(np.diff(np.append(x, x[0] + k)), k) if closed else np.diff(x)
        edge = np.floor(x[:len(tau)] + 0.5 * tau).astype(np.int64) % k          # the mean's edge under each piece
        # the refined frame is the principal lift of the refined polygon, so its row on a piece is +-sqrt(tau) Y_i:
        # the mean's frame (moved by the iteration) need not be a principal lift, and the sign goes with the row
        sign = np.sign(np.einsum("pi,pi->p", Y_ref, Y_mu[edge]))
        np.add.at(logs[j], edge, (sign * np.sqrt(tau))[:, None] * dY[0])
        rho[j] = 0.0 if options.modulo_scaling else np.log(r_j / r_mu)
        dist[j] = np.sqrt(4 * rho[j] ** 2 + 2 * theta2[0])
    return (logs, rho, dist, np.zeros(len(polygons.P), int)), matchings


def frechet_mean(shapes, *, closed: bool = True, modulo_scaling: bool = True, modulo_starting_point=None,
                 modulo_reparametrization: bool = False, modulo_reversal: bool = False,
                 sign_search: str = "sweep", tol: float = 1e-8, max_iter: int = 100, init=None) -> FrechetMean:
    r"""The Karcher mean of planar polygons modulo rotations (module docstring).

    Parameters
    ----------
    shapes : sequence of array_like, each (n, 2)
        Planar polygons with the same number of vertices (:func:`curvelib.resample` them; any numbers modulo
        reparametrization); closed ones must all turn the same way (unless ``modulo_reversal``).
    closed : bool
        ``False``: open polygons (Remark 4.4), on the sphere of lifts.
    modulo_scaling : bool
        The quotient by scaling, besides rotations (which are always factored out).
    modulo_starting_point : bool, optional
        The quotient by the starting vertex (closed polygons only; default: ``closed``).
    modulo_reparametrization : bool
        Shape space (Remark 2.6): each shape is registered to the current mean at every step (the matching of
        :func:`curvelib.distance` with ``modulo_reparametrization=True``) and the mean is sought among the polygons
        of ``init``'s number of vertices, with the gradient of the registered logarithms projected on them (exact:
        those polygons are totally geodesic, Theorem 4.1).  The registrations are found by a heuristic search, so
        the distances are upper bounds and the mean is a stationary point of their sum.
    modulo_reversal : bool
        With ``modulo_reparametrization``: the orientation-reversing reparametrizations too.
    sign_search : str
        Closed polygons: ``"sweep"`` or ``"exhaustive"`` (:func:`curvelib.planar.planar_distance`); open
        polygons' signs are found exactly whichever is given.
    tol : float
        Stop when the :math:`G`-norm of the mean logarithm is below ``tol``.
    max_iter : int
    init : array_like, shape (n, 2), optional
        The starting point (default: the shape with the smallest sum of squared distances to the
        others among the first 20, the medoid of a sample; modulo reparametrization among the first 5).

    Returns
    -------
    FrechetMean
        With the status and the gradient norm: the iteration is not guaranteed to converge on a
        quotient with discrete choices (the alignments may change from step to step); it says so.  Each
        step lowers the sum of squared distances (a step that raises it is halved, status ``"stalled"`` if
        no fraction lowers it); modulo reparametrization each shape's last registration is measured beside
        the search's new ones, so a small step cannot jump to a worse registration, and a step's length is
        the Barzilai-Borwein one of the last two gradients (between 1 and :data:`LONGEST_STEP` mean
        logarithms: a full step creeps along the directions that slide the mean's vertices along it).

    Examples
    --------
    The mean of a polygon and its copies turned, relabelled and rescaled is that polygon:

    >>> import numpy as np
    >>> import curvelib as cl
    >>> from curvelib.statistics import frechet_mean
    >>> th = 2 * np.pi * np.arange(12) / 12
    >>> c = np.stack([np.cos(th) + 0.2 * np.cos(3 * th), np.sin(th)], 1)
    >>> copies = [s * np.roll(c, k, axis=0) @ cl.rotation_matrix(a).T for s, k, a in [(1, 0, 0), (2, 3, 1.0), (0.5, 7, 4.0)]]
    >>> res = frechet_mean(copies)
    >>> res.status, bool(res.distances.max() < 1e-10)
    ('converged', True)
    """
    closed = check_bool(closed, "closed")
    modulo_reparametrization = check_bool(modulo_reparametrization, "modulo_reparametrization")
    modulo_reversal = check_bool(modulo_reversal, "modulo_reversal")
    if modulo_starting_point is None:
        modulo_starting_point = closed
    if sign_search not in ("sweep", "exhaustive"):
        raise ValueError(f"sign_search must be 'sweep' or 'exhaustive', got {sign_search!r}")
    tol = as_positive_scalar(tol, "tol")
    if isinstance(max_iter, bool) or not isinstance(max_iter, (int, np.integer)) or max_iter < 1:
        raise ValueError(f"max_iter must be an integer >= 1, got {max_iter!r}")
    if modulo_reparametrization:
        if closed and modulo_starting_point is not True:
            raise ValueError("modulo_reparametrization includes the starting point of closed polygons (the "
                             "reparametrizations of the circle turn it): leave modulo_starting_point unset or True")
        polygons = ragged_polygon_set(shapes, closed)
        if closed and not modulo_reversal:
            check_one_orientation(polygons.P, hint="; or pass modulo_reversal=True")
        n = len(polygons.P[0]) if init is None else len(np.asarray(init))
        options = parse_options(n, 2, closed=closed, modulo_rotations=True, modulo_scaling=modulo_scaling,
                                modulo_starting_point=modulo_starting_point, sign_search=sign_search,
                                modulo_reparametrization=True, modulo_reversal=modulo_reversal)
        geometry = GEOMETRIES["grassmann" if closed else "open modulo rotations"]
        radii = np.sqrt(2 * polygons.L)
        registrations = {"accepted": None}      # each shape's matching to the last mean accepted, and the last found

        def logs(Y_mu, r_mu):
            found, registrations["last"] = _registered_logs(geometry, Y_mu, r_mu, polygons, options, sign_search,
                                                            registrations["accepted"])
            return found

        def accept():
            registrations["accepted"] = registrations["last"]

        def frame(k):
            return _refined_frame(polygons.P[k], closed)
        sample = np.arange(min(len(polygons.P), 5))
    else:
        P, Y, radii = _frames(shapes, closed)
        options = parse_options(P.shape[1], 2, closed=closed, modulo_rotations=True, modulo_scaling=modulo_scaling,
                                modulo_starting_point=modulo_starting_point, sign_search=sign_search)
        geometry = GEOMETRIES[options.route]

        def logs(Y_mu, r_mu):
            return _logs(geometry, Y_mu, r_mu, Y, radii, options.modulo_scaling, options.modulo_starting_point,
                         sign_search)

        def accept():
            pass

        def frame(k):
            return Y[k], float(radii[k])
        sample = np.arange(min(len(P), 20))
    modulo_scaling, modulo_starting_point = options.modulo_scaling, options.modulo_starting_point
    if init is None:
        cost = [np.sum(logs(*frame(k))[2] ** 2) for k in sample]
        Y_mu, r_mu = frame(sample[int(np.argmin(cost))])
    else:
        init = polygon_set([init], closed).P[0]
        if not modulo_reparametrization and init.shape != P.shape[1:]:
            raise ValueError(f"init must have the shape {P.shape[1:]} of the shapes, got {init.shape}")
        (_, (Y_mu,), (r_mu,)) = _frames([init], closed)
        r_mu = float(r_mu)
    if modulo_scaling:
        r_mu = float(np.exp(np.mean(np.log(radii))))
    status, norm = "not_converged", np.inf
    state = logs(Y_mu, r_mu)
    accept()
    previous = None                                 # the last mean and its mean logarithm
    for iteration in range(1, max_iter + 1):
        dY, rho, dist, shifts = state
        step, step_r = dY.mean(axis=0), float(rho.mean())
        norm = float(np.sqrt(2 * np.sum(step**2) + 4 * step_r**2))
        if norm < tol:
            status = "converged"
            break
        # a step along the mean logarithm (a horizontal geodesic), halved until it lowers the sum of squared
        # distances: the alignments are discrete choices, so a full step can land where they jump and the sum rises
        cost, fraction = float(np.sum(dist**2)), 1.0
        if modulo_reparametrization and previous is not None:
            # the directions that slide the mean's vertices along it are nearly flat, and a full step creeps along
            # them: the Barzilai-Borwein length <s, s>/<s, y> of the last move s and the change y of the gradient
            moved, turned = Y_mu - previous[0], previous[1] - step
            curvature = float(np.sum(moved * turned))
            if curvature > 0:
                fraction = min(max(float(np.sum(moved * moved)) / curvature, 1.0), LONGEST_STEP)
        previous = (Y_mu, step)
        for _ in range(STEP_HALVINGS + 1):
            Y_new, r_new = geometry.exp(Y_mu, fraction * step), r_mu * float(np.exp(fraction * step_r))
            trial = logs(Y_new, r_new)
            if np.sum(trial[2] ** 2) <= cost:
                break
            fraction /= 2
        else:
            status = "stalled"
            break
        Y_mu, r_mu, state = Y_new, r_new, trial
        accept()
    else:
        iteration = max_iter
    dY, rho, dist, shifts = state
    return FrechetMean(mean=polygon_of_frame(Y_mu, r_mu, closed), frame=Y_mu, radius=r_mu, status=status, iterations=iteration,
                       gradient_norm=norm, tangents=dY, log_radii=rho, distances=dist, shifts=shifts,
                       modulo_scaling=modulo_scaling, modulo_starting_point=modulo_starting_point, closed=closed,
                       modulo_reparametrization=modulo_reparametrization)


@dataclass
class TangentPCA:
    """Principal directions of the logarithms at a Fréchet mean (:func:`tangent_pca`).

    Attributes
    ----------
    components : ndarray, shape (k, n, 2)
        Frame parts of the directions, of unit :math:`G`-norm.
    radial : ndarray, shape (k,)
        Their radial parts (zeros modulo scaling).
    variances : ndarray, shape (k,)
        The mean squared :math:`G`-length of the logarithms along each direction.
    explained : ndarray, shape (k,)
        ``variances / total variance``.
    scores : ndarray, shape (m, k)
        The coordinates of each logarithm.
    """

    mean: FrechetMean
    components: np.ndarray
    radial: np.ndarray
    variances: np.ndarray
    explained: np.ndarray
    scores: np.ndarray

    def shape(self, j: int, t: float) -> np.ndarray:
        """The polygon ``exp_mean(t sqrt(variance_j) direction_j)``: ``t`` standard deviations along direction ``j``."""
        s = t * np.sqrt(self.variances[j])
        Y = self.mean.geometry.exp(self.mean.frame, s * self.components[j])
        return polygon_of_frame(Y, self.mean.radius * np.exp(s * self.radial[j]), self.mean.closed)


def tangent_pca(mean: FrechetMean, k: int | None = None) -> TangentPCA:
    r"""Principal component analysis of the logarithms :math:`\log_\mu x_j` in the metric :math:`G` (tangent PCA).

    The logarithms are written in coordinates where :math:`G` is Euclidean (:math:`\sqrt2\,\delta Y` and
    :math:`2\,\delta\log r`) and their singular value decomposition gives the directions, the variances
    (mean squared lengths along each) and the scores.  ``k`` directions are kept (default: all).
    """
    if not isinstance(mean, FrechetMean):
        raise TypeError(f"mean must be a FrechetMean (the result of curvelib.frechet_mean), got {type(mean).__name__}")
    m, n = mean.tangents.shape[:2]
    X = np.hstack([np.sqrt(2) * mean.tangents.reshape(m, -1), 2 * mean.log_radii[:, None]])
    _, s, Vt = np.linalg.svd(X, full_matrices=False)
    k = len(s) if k is None else as_count(k, "k", 1, len(s))
    variances = s**2 / m
    comps = Vt[:k]
    return TangentPCA(mean, comps[:, :-1].reshape(k, n, 2) / np.sqrt(2), comps[:, -1] / 2, variances[:k],
                      variances[:k] / variances.sum(), X @ comps.T)


def knn_classify(D, labels, k: int = 5):
    """Leave-one-out k-nearest-neighbour classification from a distance matrix ``D`` (``(m, m)``).

    Each item is labelled by the majority of its ``k`` nearest other items; a tie in the count goes to the
    label whose tied neighbours are nearer in total (and, were those sums equal too, to the label seen first
    among the nearest).  Neighbours at equal distances are taken in the order of the rows.  ``D`` must be a
    finite, non-negative, symmetric matrix (its diagonal is not used) and ``labels`` one label per row.
    Returns ``(accuracy, predictions)``.
    """
    D = as_real_array(D, "D")
    if D.ndim != 2 or D.shape[0] != D.shape[1] or D.shape[0] < 2:
        raise ValueError(f"D must be a square matrix of at least 2 x 2 distances, got shape {D.shape}")
    check_finite(D, "D")
    if D.min() < 0:
        raise ValueError(f"D must hold distances (>= 0), got {D.min():.3g}")
    if not np.allclose(D, D.T, rtol=1e-10, atol=1e-12 * max(float(D.max()), 1e-300)):
        raise ValueError("D must be symmetric (a distance matrix)")
    if isinstance(labels, (str, bytes, dict)) or not hasattr(labels, "__len__"):
        raise TypeError(f"labels must be a sequence of one label per row, got {type(labels).__name__}")
    try:
        labels = np.asarray(labels)
    except ValueError as exc:
        raise ValueError(f"labels must be one label per row of D: {exc}") from None
    m = len(D)
    if labels.ndim != 1 or len(labels) != m:
        raise ValueError(f"labels must hold one label per row of D ({m}), got shape {labels.shape}")
    k = as_count(k, "k", 1, m - 1)
    others = D + np.diag(np.full(m, np.inf))
    nearest = np.argsort(others, axis=1, kind="stable")[:, :k]
    predictions = []
    for i in range(m):
        votes = {}
        for j in nearest[i]:
            count, total = votes.get(labels[j], (0, 0.0))
            votes[labels[j]] = (count + 1, total + others[i, j])
        predictions.append(min(votes, key=lambda lab: (-votes[lab][0], votes[lab][1])))
    predictions = np.array(predictions)
    return float(np.mean(predictions == labels)), predictions


def procrustes_distance_matrix(shapes, *, scaling: bool = True, starting_point: bool = True) -> np.ndarray:
    r"""The :math:`L^2` Procrustes distances of closed planar polygons, rotation, scale and starting vertex optimised.

    Vertices as complex numbers, centred, and (``scaling``) divided by their norm:
    :math:`d(a, b)^2 = \min_{k,\psi}|a - e^{i\psi}\sigma^kb|^2 = |a|^2 + |b|^2 - 2\max_k|\langle a, \sigma^kb\rangle|`
    (:math:`\sigma^k` the cyclic shift), every shift at once by the FFT.  The baseline of the book's
    chapter "Cell shapes".  Returns ``(m, m)``; near 0 accurate to about 1e-8 (the difference cancels).
    """
    P = polygon_set(shapes, True).P
    if P.shape[2] != 2:
        raise ValueError(f"procrustes_distance_matrix needs planar polygons (n, 2), got d = {P.shape[2]}")
    check_one_orientation(P)
    z = P[..., 0] + 1j * P[..., 1]
    z -= z.mean(axis=1, keepdims=True)
    norms = np.sqrt(np.sum(np.abs(z) ** 2, axis=1))
    if scaling:
        z /= norms[:, None]
        norms = np.ones(len(z))
    F = np.fft.fft(z, axis=1)
    m = len(z)
    D = np.zeros((m, m))
    for i in range(m - 1):
        corr = np.fft.ifft(np.conj(F[i])[None, :] * F[i + 1:], axis=1)     # <a, sigma^k b> for every k
        best = np.abs(corr).max(axis=1) if starting_point else np.abs(corr[:, 0])
        D[i, i + 1:] = D[i + 1:, i] = np.sqrt(np.clip(norms[i] ** 2 + norms[i + 1:] ** 2 - 2 * best, 0, None))
    return D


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
