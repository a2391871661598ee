r"""The route ``shooting``: the boundary value problem of Theorem 4.8 by Newton's method, for polygons in any R^d.

Newton's method on the endpoint map ``u0 -> shoot(c1, u0, [0, 1]).c[-1]``, each step solved by GMRES
(:func:`scipy.sparse.linalg.gmres`) whose products are exact directional derivatives of the endpoint map:
the variational equation :math:`\dot p = Df(y)\,p` of the geodesic equation, integrated alongside it,
with :math:`Df(y)\,p` by a complex step through the same kernel of Theorem 4.8 that :func:`curvelib.shoot`
uses.  Damped by halving the step until the residual decreases; started from the straight line
``c2 - c1``.  Modulo rotations the unknowns include the rotation's angles, and zero angular momentum
closes the system (the optimum is horizontal, Remark 4.3).  The result says whether it converged; a
distance is never returned from a failed solve.  The exact planar routes (:mod:`curvelib.planar.exact`)
are thousands of times faster where they apply.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import expm, expm_frechet
from scipy.sparse.linalg import LinearOperator, gmres

from . import _kernels as kern
from ._integrate import integrate
from .geodesic import AccelerationKernel, shoot
from .metric import momentum
from .rotations import rotation_generators

__all__ = ["ShootingSolution", "shooting_route"]

#: Budget of right-hand-side evaluations of one shot inside the Newton iteration.  A trial step that
#: would need more (a velocity far too large, a near-collapse) counts as a failed trial.
_MAX_NFEV = 4_000


@dataclass
class ShootingSolution:
    """The outcome of :func:`shooting_route`: the number, the initial velocity and the rotation, the path on request.

    ``status`` is ``"converged"`` (the endpoint within ``tol`` of the target), ``"not_converged"`` or
    ``"edge_collapse"`` (the last shot left the immersions); ``distance`` is ``nan`` unless converged.
    """

    distance: float
    status: str
    message: str
    u0: np.ndarray
    rotation: np.ndarray
    residual: float
    iterations: int
    c1: np.ndarray
    c2: np.ndarray
    closed: bool
    scale_invariant: bool
    method: str = "shooting"
    space: str = "curves"
    shift: int = 0
    scale: float = 1.0
    signs: object = None
    bounds: tuple = (0.0, np.inf)
    path_result: object = field(default=None, repr=False)

    @property
    def target(self) -> np.ndarray:
        return self.c2 @ self.rotation.T

    def path(self, t):
        """The shot geodesic from ``(c1, u0)`` at times ``t`` (a :class:`curvelib.GeodesicResult`)."""
        return shoot(self.c1, self.u0, t, closed=self.closed, scale_invariant=self.scale_invariant, rtol=1e-12,
                     atol=1e-14)


def shooting_route(pair, options) -> ShootingSolution:
    """The geodesic between the polygons of ``pair`` (a :class:`curvelib._pairs.PolygonPair`, any ``d``) by shooting.

    ``options`` (:class:`curvelib._routes.DistanceOptions`) gives ``tol`` (the endpoint residual, relative to the
    size of ``c2``), ``max_iter`` (Newton steps, each with at most 80 directional derivatives) and ``u0``
    (the first guess; default the straight line).
    """
    c1 = pair.c1 - kern.centroid(pair.c1, pair.closed)
    c2 = pair.c2 - kern.centroid(pair.c2, pair.closed)
    return _newton(c1, c2, pair.closed, options.scale_invariant, options.modulo_rotations, options.tol, options.max_iter,
                   options.u0)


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


def _newton(c1, c2, closed, scale_invariant, modulo_rotations, tol, max_iter, u_guess):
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
    geo = shoot(c1, u0, [0.0, 1.0], closed=closed, scale_invariant=scale_invariant, rtol=1e-12, atol=1e-14)
    goal = c2 @ R.T
    common = dict(u0=u0, rotation=R, iterations=iterations, c1=c1, c2=c2, closed=closed, scale_invariant=scale_invariant)
    if not geo.success:
        return ShootingSolution(distance=np.nan, status="edge_collapse" if geo.status == "edge_collapse" else
                                "not_converged", message=geo.message, residual=np.inf, **common)
    res = float(np.abs(geo.c[-1] - goal).max() / size)
    ok = res <= tol
    msg = (f"endpoint residual {res:.1e} after {iterations} Newton steps ({krylov} directional derivatives)" if ok else
           f"Newton's method stopped with endpoint residual {res:.1e} > tol = {tol:g} after {iterations} "
           f"step{'' if iterations == 1 else 's'}: the "
           "shapes may be too far apart for the straight-line start (pass u0), or no geodesic joins them inside the "
           "immersions")
    return ShootingSolution(distance=float(np.sqrt(geo.energy[0])) if ok else np.nan,
                            status="converged" if ok else "not_converged", message=msg, residual=res, **common)
