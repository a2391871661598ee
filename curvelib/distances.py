r"""Geodesics between two polygons and their distance: the boundary value problem of Theorem 4.8.

Two polygons ``c1, c2`` with the same number of vertices (vertex ``i`` corresponds to vertex
``i``: reparametrizations are *not* factored out, translations are) are joined by the geodesic
:math:`c(t)`, :math:`t \in [0, 1]`, with :math:`c(0) = c_1`, :math:`c(1) = c_2`; its length
:math:`\sqrt{G_{c}(c_t, c_t)}` (constant along it) is the distance it realises.

- Any ``d`` (:func:`geodesic_between`, ``method="shooting"``): find the initial velocity ``u0``
  with ``shoot(c1, u0, [0, 1]).c[-1] = c2`` by Newton's method, each step solved by GMRES
  (:func:`scipy.sparse.linalg.gmres`) whose products are exact directional derivatives of the
  endpoint map: the variational equation :math:`\dot p = Df(y)\,p` of the geodesic equation,
  integrated alongside it, with :math:`Df(y)\,p` by a complex step through the same kernel of
  Theorem 4.8 that :func:`curvelib.shoot` uses (exact to round-off, O(n) per product).  Damped by
  halving the step until the residual decreases; started from the straight line ``c2 - c1``.  The
  result says whether it converged; a distance is never returned from a failed solve.
- Open planar curves (``method="exact"``, Remark 4.4 and Section 7): the lift of an open curve is
  unconstrained, a cone over a sphere for :math:`G` and a flat space without :math:`1/\ell_c`, so
  the geodesic is known in closed form.  Each edge's lift has a sign of its own; the sign pattern
  that makes every :math:`\langle x_1^i, s_i x_2^i\rangle \ge 0` maximises :math:`\langle y_1, y_2\rangle`
  and is the shortest (and keeps every edge away from zero along the path).
- Closed planar curves modulo rotations (``method="exact"``): the lift lies on the cone over the
  Stiefel manifold of 2-frames (Section 7), and rotating a curve by :math:`\psi` turns its frame by
  :math:`\psi/2`, so the quotient is the cone over the *oriented Grassmannian* of 2-planes: the
  distance is :math:`\sqrt{4\log^2(r_2/r_1) + 2(\theta_1^2 + \theta_2^2)}` with the principal angles
  :math:`\theta_k` of the two planes (:math:`\theta_2 \to \pi - \theta_2` when the orientations
  disagree), minimised over the edge signs of the second lift.  The sign pattern is a genuine
  choice here (no single sign per edge is best independently): the search is exhaustive for
  small ``n`` and a sweep over the rotations of the second frame otherwise (see ``sign_search``).
- Modulo rotations: the distance minimised over rotations :math:`R c_2`, :math:`R \in SO(d)`.  At
  the optimum the geodesic is horizontal (its angular momentum vanishes, Remark 4.3), which closes
  the system: unknowns ``u0`` and the rotation's angles, equations the endpoint and zero angular
  momentum.  Started from the Procrustes (Kabsch) rotation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm, expm_frechet
from scipy.sparse.linalg import LinearOperator, gmres

from . import _kernels as kern
from ._integrate import integrate
from ._validation import as_polygon, check_bool, check_closed
from .geodesic import AccelerationKernel, shoot
from .metric import metric, momentum
from .planar import exact_planar_geodesic, lift, velocity_from_lift
from .rotations import rotation_generators
from .unscaled import unscaled_acceleration

__all__ = ["geodesic_between", "distance", "BoundaryGeodesic", "distance_matrix", "classical_mds", "grassmann_distance",
           "path_length"]

#: Budget of right-hand-side evaluations of one shot inside the Newton iteration: a trial step that
#: would need more (a velocity far too large, a near-collapse) counts as a failed trial.
_MAX_NFEV = 4_000


@dataclass
class BoundaryGeodesic:
    """The geodesic from ``c1`` to (the rotated) ``c2``, as returned by :func:`geodesic_between`.

    Attributes
    ----------
    distance : float
        Length of the geodesic, :math:`\\sqrt{G_{c_1}(u_0, u_0)}`; ``nan`` unless ``success``.
    u0 : ndarray, shape (n, d)
        Initial velocity at ``c1`` (centroid zero).
    t : ndarray, shape (T,)
    c : ndarray, shape (T, n, d)
        The geodesic, as :func:`curvelib.shoot` returns it (centroid zero).
    rotation : ndarray, shape (d, d)
        The rotation ``R`` applied to ``c2`` (the identity unless ``modulo_rotations``): the
        path ends at ``c2 @ R.T`` (centred).
    residual : float
        Largest vertex distance between the end of the path and the target, relative to the
        target's size (its largest vertex norm).
    status : str
        ``"converged"``, ``"not_converged"`` (the iteration stopped above the tolerance),
        ``"edge_collapse"`` (the shot geodesic leaves the immersions) or ``"identical"``
        (``c1`` and ``c2`` coincide: distance 0).
    message : str
    iterations : int
        Newton steps of the shooting method (0 for the closed form).
    method : str
        ``"shooting"`` or ``"exact"``.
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
            return unscaled_acceleration(c, u, closed)[0]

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


# ---------------------------------------------------------------- public API

def _validated_pair(c1, c2, closed):
    closed = check_closed(closed)
    c1 = as_polygon(c1, "c1", closed=closed)
    c2 = as_polygon(c2, "c2", closed=closed)
    if c1.shape != c2.shape:
        raise ValueError(f"c1 and c2 must have the same shape (vertex i corresponds to vertex i); got {c1.shape} "
                         f"and {c2.shape}. Resample one of them first (reparametrizations are not factored out).")
    return closed, c1 - kern.centroid(c1, closed), c2 - kern.centroid(c2, closed)


def _kabsch(c1, c2):
    """The rotation ``R`` minimising ``|c1 - c2 @ R.T|`` (Euclidean, vertex by vertex), ``det R = 1``."""
    U, _, Vt = np.linalg.svd(c1.T @ c2)
    D = np.eye(c1.shape[1])
    D[-1, -1] = np.sign(np.linalg.det(U @ Vt)) or 1.0
    return U @ D @ Vt


def geodesic_between(c1, c2, *, closed: bool = True, scale_invariant: bool = True, modulo_rotations: bool = False,
                     method: str = "auto", samples: int = 21, tol: float = 1e-10, max_iter: int = 25,
                     u0=None, sign_search: str = "auto") -> BoundaryGeodesic:
    r"""The geodesic of :math:`G` from ``c1`` to ``c2`` and its length: the boundary value problem of Theorem 4.8.

    Parameters
    ----------
    c1, c2 : array_like, shape (n, d)
        Two polygons with the same number of vertices; vertex ``i`` of one corresponds to vertex
        ``i`` of the other (reparametrizations are not factored out).  Translations are: both are
        centred.
    closed : bool
        ``False``: open polygons (Remark 4.4).
    scale_invariant : bool
        ``False``: the metric without :math:`1/\ell_c` (:mod:`curvelib.unscaled`).
    modulo_rotations : bool
        Minimise also over rotations of ``c2`` (Remark 4.3); ``rotation`` reports the optimum.
    method : str
        ``"shooting"`` (any ``d``), ``"exact"`` (planar curves: open ones, and closed ones modulo
        rotations under :math:`G`; the closed forms of the module docstring) or ``"auto"`` (exact
        where available).
    samples : int
        Number of times in :math:`[0, 1]` at which the path is returned.
    tol : float
        Tolerance on the endpoint residual (relative to the size of ``c2``).
    max_iter : int
        Budget of Newton steps of the shooting method (each solves its linear system by GMRES with
        at most 80 exact directional derivatives of the endpoint map).
    u0 : array_like, shape (n, d), optional
        Initial guess of the velocity (default: ``c2 - c1`` after centring and rotating).
    sign_search : str
        Closed planar curves modulo rotations: how the sign pattern of the lift is chosen,
        ``"exhaustive"`` (all :math:`2^{n-1}` patterns; exact), ``"local"`` (the best pattern of
        each rotation of the second frame, ``2n`` candidates) or ``"auto"`` (exhaustive for
        ``n <= 16``).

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
    >>> res.status, res.method, bool(res.distance < 1e-12)
    ('converged', 'exact', True)
    """
    closed, c1, c2 = _validated_pair(c1, c2, closed)
    scale_invariant = check_bool(scale_invariant, "scale_invariant")
    modulo_rotations = check_bool(modulo_rotations, "modulo_rotations")
    if method not in ("auto", "shooting", "exact"):
        raise ValueError(f"method must be 'auto', 'shooting' or 'exact', got {method!r}")
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2:
        raise ValueError(f"samples must be an integer >= 2, got {samples!r}")
    n, d = c1.shape
    planar_open = d == 2 and not closed
    planar_closed_exact = d == 2 and closed and modulo_rotations and scale_invariant
    if method == "exact" and not (planar_open or planar_closed_exact):
        raise ValueError("method='exact' needs planar polygons (d = 2) that are open, or closed with "
                         "modulo_rotations=True and scale_invariant=True; use method='shooting'")
    if sign_search not in ("auto", "exhaustive", "local"):
        raise ValueError(f"sign_search must be 'auto', 'exhaustive' or 'local', got {sign_search!r}")
    t = np.linspace(0.0, 1.0, int(samples))
    size = float(np.abs(c2).max())
    if np.abs(c1 - c2).max() <= 1e-14 * size and not modulo_rotations:
        return BoundaryGeodesic(0.0, np.zeros_like(c1), t, np.repeat(c1[None], len(t), 0), np.eye(d), 0.0,
                                "identical", "c1 and c2 coincide (up to translation)", 0, "none")
    if planar_open and method in ("auto", "exact"):
        return _exact_open_planar(c1, c2, t, scale_invariant, modulo_rotations)
    if planar_closed_exact and method in ("auto", "exact"):
        return _exact_closed_planar_modulo_rotations(c1, c2, t, sign_search)
    return _shooting(c1, c2, t, closed, scale_invariant, modulo_rotations, tol, max_iter, u0)


def distance(c1, c2, **options) -> float:
    """The geodesic distance from ``c1`` to ``c2``: ``geodesic_between(c1, c2, **options).distance``.

    Raises ``RuntimeError`` with the solver's message if the boundary value problem was not solved.
    """
    res = geodesic_between(c1, c2, **options)
    if not res.success:
        raise RuntimeError(f"no geodesic found ({res.status}): {res.message}")
    return res.distance


def distance_matrix(shapes, **options) -> np.ndarray:
    """Pairwise distances ``D[i, j] = distance(shapes[i], shapes[j], **options)``, shape ``(m, m)``.

    ``shapes`` is a sequence of ``m`` polygons of one shape ``(n, d)``.  Each unordered pair is solved
    once (the distance is symmetric); a pair that cannot be solved raises ``RuntimeError`` naming it.
    """
    shapes = [np.asarray(s, dtype=float) for s in shapes]
    m = len(shapes)
    D = np.zeros((m, m))
    for i in range(m):
        for j in range(i + 1, m):
            try:
                D[i, j] = D[j, i] = distance(shapes[i], shapes[j], **options)
            except RuntimeError as exc:
                raise RuntimeError(f"shapes {i} and {j}: {exc}") from None
    return D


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


# ---------------------------------------------------------------- planar curves, exactly

def _sweep_signs(z):
    """Sign patterns ``(2m, m)`` that are best for some direction: ``s_i = sign Re(conj(v) z_i)``, one per arc of ``v``.

    ``z`` holds ``m`` complex numbers.  For a direction ``v`` on the unit circle the signs that
    maximise ``Re(conj(v) sum_i s_i z_i)`` are explicit, and they change only where ``v`` is
    perpendicular to some ``z_i``: one candidate per arc between those ``2m`` directions.
    """
    angles = np.angle(z)
    cuts = np.sort(np.mod(np.concatenate([angles + np.pi / 2, angles - np.pi / 2]), 2 * np.pi))
    mids = 0.5 * (cuts + np.append(cuts[1:], cuts[0] + 2 * np.pi))
    signs = np.sign(np.real(np.exp(-1j * mids)[:, None] * z[None, :]))
    signs[signs == 0] = 1.0
    return signs


# open curves

def _exact_open_planar(c1, c2, t, scale_invariant, modulo_rotations):
    n = len(c1)
    dtheta = 2 * np.pi / (n - 1)
    w1, w2 = lift(c1, closed=False), lift(c2, closed=False)
    z = np.conj(w1) * w2 * dtheta                 # <x1_i, x2_i> = Re z_i, per edge
    if modulo_rotations:
        # rotating c2 by psi multiplies w2 by exp(i psi / 2): maximise |sum_i s_i z_i| over signs and
        # psi; the best signs for each direction of the sum are the sweep's candidates
        signs = _sweep_signs(z)
        totals = signs @ z
        k = int(np.abs(totals).argmax())
        s = signs[k]
        phase = np.conj(totals[k]) / abs(totals[k])          # exp(i psi / 2) aligns sum s_i z_i with R+
        psi = 2 * np.angle(phase)
        rotation = np.array([[np.cos(psi), -np.sin(psi)], [np.sin(psi), np.cos(psi)]])
        w2 = w2 * phase
    else:
        rotation = np.eye(2)
        s = np.sign(np.real(z))
    s[s == 0] = 1.0
    x1, x2 = w1, s * w2                                   # complex form of (e, f)
    r1, r2 = np.sqrt(dtheta * np.sum(np.abs(x1) ** 2)), np.sqrt(dtheta * np.sum(np.abs(x2) ** 2))
    if scale_invariant:
        y1, y2 = x1 / r1, x2 / r2
        cos_phi = dtheta * np.sum(np.real(np.conj(y1) * y2))
        normal = y2 - cos_phi * y1
        sin_phi = float(np.sqrt(dtheta * np.sum(np.abs(normal) ** 2)))
        phi, log_ratio = float(np.arctan2(sin_phi, cos_phi)), float(np.log(r2 / r1))
        tangent = normal * (phi / sin_phi) if sin_phi > 0 else 0.0 * y1
        dx0 = log_ratio * x1 + r1 * tangent
        dist = 2.0 * np.hypot(log_ratio, phi)
    else:
        dx0 = x2 - x1
        dist = float(np.sqrt(2 * dtheta * np.sum(np.abs(dx0) ** 2)))
    u0 = velocity_from_lift(w1, dx0, closed=False)
    path = exact_planar_geodesic(c1, u0, t, closed=False, scale_invariant=scale_invariant)
    target = c2 @ rotation.T
    residual = float(np.abs(path.c[-1] - target).max() / np.abs(target).max()) if path.success else np.inf
    ok = path.success and residual < 1e-8
    return BoundaryGeodesic(dist if ok else np.nan, u0, path.t, path.c, rotation, residual,
                            "converged" if ok else "not_converged",
                            "closed form on the cone over the sphere" if ok else f"closed form failed: {path.message}",
                            0, "exact")


# ---------------------------------------------------------------- closed planar curves modulo rotations

def _frames(c):
    """The lift of a closed planar polygon as a Stiefel frame: ``(Y, r)`` with ``Y`` of shape (n, 2), ``Y^T Y = I``."""
    n = len(c)
    x = lift(c).view(float).reshape(n, 2)                    # (e, f) per edge
    weights = 2 * np.pi / n
    r = float(np.sqrt(weights * np.sum(x * x)))
    return np.sqrt(2 * weights) * x / r, r


def _oriented_grassmann_angles(M):
    """Principal angles ``(theta1, theta2)`` between two oriented planes with ``M = Y1^T Y2`` (..., 2, 2)."""
    sv = np.linalg.svd(M, compute_uv=False)
    theta = np.arccos(np.clip(sv, -1.0, 1.0))
    flip = np.linalg.det(M) < 0                               # orientations disagree: the second angle is pi - theta
    theta[..., 1] = np.where(flip, np.pi - theta[..., 1], theta[..., 1])
    return theta


def _best_signs(m, search):
    """Signs ``s`` (n,) minimising the oriented Grassmann distance of ``M = sum_i s_i m_i`` (m of shape (n, 2, 2))."""
    n = len(m)

    def cost(M):
        return np.sum(_oriented_grassmann_angles(M) ** 2, axis=-1)

    if search == "exhaustive" or (search == "auto" and n <= 16):
        if n > 22:
            raise ValueError(f"sign_search='exhaustive' needs n <= 22 edges (2^(n-1) patterns), got n = {n}")
        patterns = 1.0 - 2.0 * ((np.arange(2 ** (n - 1))[:, None] >> np.arange(n - 1)) & 1)   # s_0 = +1
        patterns = np.hstack([np.ones((len(patterns), 1)), patterns])
        best = int(cost(np.einsum("pi,ijk->pjk", patterns, m)).argmin())
        return patterns[best]
    # the sweep: for a rotation R of the second frame the best signs are explicit, s_i = sign tr(R^T m_i);
    # they change only at the 2n directions where some tr(R^T m_i) vanishes, so one candidate per arc
    # between them.  (Against the exhaustive search it found the optimum in every one of 1200 random
    # pairs of frames and of polygons, n = 8, 12, 16; a proof is not known to us.)
    # tr(R(phi)^T m_i) = Re(exp(-i phi) z_i) with z_i = (m_00 + m_11) + i (m_10 - m_01)
    candidates = _sweep_signs((m[:, 0, 0] + m[:, 1, 1]) + 1j * (m[:, 1, 0] - m[:, 0, 1]))
    return candidates[int(cost(np.einsum("pi,ijk->pjk", candidates, m)).argmin())]


def _aligned_principal_angles(Y1, Y2):
    """Principal angles of two oriented planes (frames ``(n, 2)``), orientations aligned.

    Returns ``(U, P1, normal, sines, theta)``: ``Y1 U`` and the matching principal vectors of ``Y2``
    (the second reversed, and its angle replaced by pi - theta, when the orientations disagree), the
    normal parts ``P2 - cos(theta) P1`` with their norms, and the angles (by atan2: accurate when small).
    """
    U, sv, Vt = np.linalg.svd(Y1.T @ Y2)
    V = Vt.T
    if np.linalg.det(U) * np.linalg.det(V) < 0:               # align the orientations: reverse the second pair
        V[:, 1], sv[1] = -V[:, 1], -sv[1]
    P1 = Y1 @ U
    normal = Y2 @ V - sv * P1
    sines = np.linalg.norm(normal, axis=0)
    return U, P1, normal, sines, np.arctan2(sines, sv)


def grassmann_distance(c1, c2, signs=None) -> float:
    r"""The distance modulo rotations of two closed planar polygons for a *given* sign pattern of the second lift.

    :math:`\sqrt{4\log^2(r_2/r_1) + 2(\theta_1^2 + \theta_2^2)}` on the cone over the oriented
    Grassmannian (module docstring), with ``signs`` (shape ``(n,)``, entries +-1) multiplying the lift of
    ``c2`` edge by edge; ``None`` takes the principal square root on every edge.
    :func:`geodesic_between` (``modulo_rotations=True``) minimises this over the signs.
    """
    _, c1, c2 = _validated_pair(c1, c2, True)
    if c1.shape[1] != 2:
        raise ValueError(f"grassmann_distance needs planar polygons, got d = {c1.shape[1]}")
    s = np.ones(len(c1)) if signs is None else np.asarray(signs, dtype=float)
    if s.shape != (len(c1),) or not np.all(np.abs(s) == 1):
        raise ValueError(f"signs must be {len(c1)} entries +1 or -1, one per edge")
    (Y1, r1), (Y2, r2) = _frames(c1), _frames(c2)
    theta = _aligned_principal_angles(Y1, s[:, None] * Y2)[-1]
    return float(np.sqrt(4 * np.log(r2 / r1) ** 2 + 2 * np.sum(theta**2)))


def _exact_closed_planar_modulo_rotations(c1, c2, t, search):
    n = len(c1)
    Y1, r1 = _frames(c1)
    Y2, r2 = _frames(c2)
    s = _best_signs(np.einsum("ij,ik->ijk", Y1, Y2), search)
    U, P1, normal, sines, theta = _aligned_principal_angles(Y1, s[:, None] * Y2)
    Q = normal / np.where(sines > 0, sines, 1.0)
    log_ratio = float(np.log(r2 / r1))
    dist = float(np.sqrt(4 * log_ratio**2 + 2 * np.sum(theta**2)))
    # initial velocity of the lift: d/dt of r(t) Y(t) / sqrt(2 dtheta) with Y(t) = (P1 cos(theta t) + Q sin(theta t)) U^T
    weights = 2 * np.pi / n
    dY = (Q * theta) @ U.T
    dx = (log_ratio * r1 * Y1 + r1 * dY) / np.sqrt(2 * weights)
    u0 = velocity_from_lift(lift(c1), dx[:, 0] + 1j * dx[:, 1])
    path = exact_planar_geodesic(c1, u0, t)
    if not path.success:
        return BoundaryGeodesic(np.nan, u0, path.t, path.c, np.eye(2), np.inf, "edge_collapse",
                                f"the geodesic of the oriented Grassmannian leaves the immersions: {path.message}",
                                0, "exact")
    R = _kabsch(path.c[-1], c2)                               # the rotation the quotient chose
    residual = float(np.abs(path.c[-1] - c2 @ R.T).max() / np.abs(c2).max())
    ok = residual < 1e-8
    return BoundaryGeodesic(dist if ok else np.nan, u0, path.t, path.c, R, residual,
                            "converged" if ok else "not_converged",
                            f"closed form on the cone over the oriented Grassmannian (signs: {search} search)" if ok else
                            f"the closed form does not reach the target (residual {residual:.1e})", 0, "exact")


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
           f"Newton's method stopped with endpoint residual {res:.1e} > tol = {tol:g} after {iterations} steps: the "
           "shapes may be too far apart for the straight-line start (pass u0), or no geodesic joins them inside the "
           "immersions")
    dist = float(np.sqrt(geo.energy[0])) if ok else np.nan
    return BoundaryGeodesic(dist, u0, geo.t, geo.c, R, res, "converged" if ok else "not_converged", msg,
                            iterations, "shooting")
