r"""The Stiefel manifold :math:`V_2(\mathbb R^n)` of orthonormal 2-frames, Euclidean metric: exponential and logarithm.

A closed planar polygon is a frame ``Y`` and a radius ``r`` (:func:`curvelib.planar.closed_frame`),
and :math:`G = 4(\delta\log r)^2 + 2|\delta Y|^2`: the geodesics of closed planar polygons are those of
the line times those of :math:`V_2(\mathbb R^n)` with the metric :math:`|\delta Y|^2` of the ambient
matrices (the *Euclidean* metric).

**Exponential** (Edelman, Arias and Smith 1998, eq. 2.14, in the reduced form of Zimmermann and
Hüper 2022, Section 3).  Write a velocity :math:`\Delta` at :math:`Y_0` as
:math:`\Delta = Y_0A + QB` with :math:`A = Y_0^T\Delta = aJ` skew and ``Q`` an orthonormal basis
of the rest; then

.. math::

    Y(t) &= [Y_0\ Q]\,\exp\Big(t\begin{bmatrix}2A & -B^T\\ B & 0\end{bmatrix}\Big)
            \begin{bmatrix}I\\0\end{bmatrix} \\
         &\quad \cdot \exp(-tA), \\
    |\Delta|^2 &= 2a^2 + |B|^2 .

The 4x4 skew exponent is :math:`L_u + R_v` in quaternions (:mod:`._quaternions`) with
:math:`u_1 = v_1 = a` and :math:`(u_2, u_3, v_2, v_3) = \frac12(B_{00}-B_{11}, B_{01}+B_{10}, B_{00}+B_{11}, B_{10}-B_{01})`,
so the two columns of the reduced frame are :math:`e^{tu}e^{-iat}e^{tv}` and :math:`e^{tu}\,i\,e^{-iat}e^{tv}`:
O(n) per time, no matrix exponential.

**Logarithm.**  Every geodesic from :math:`Y_1` to :math:`Y_2` lies in the span of
:math:`Y_1, Y_2` (when it is 4-dimensional), so with :math:`M = Y_1^TY_2` and the polar
decomposition :math:`Y_2 - Y_1M = QN` the problem is the one from :math:`[I; 0]` to
:math:`[M; N]` in :math:`V_2(\mathbb R^4)`, and the distance is a function of the 2x2 matrix
``M`` alone.  In quaternions the endpoint conditions read :math:`P\,i\,\bar P = t_2\bar t_1` and
:math:`R = e^{ia}\bar P t_1` for :math:`P = e^u`, :math:`R = e^v` (:math:`t_1, t_2` the columns of
:math:`[M; N]`).  The first makes ``P`` a point of a circle, :math:`P = P_0e^{i\varphi}`; then
:math:`a` is the ``i``-part of :math:`\log P` and the one remaining condition, "the ``i``-part of
:math:`\log(e^{i(a-\varphi)}\bar P_0t_1)` equals ``a``", is a scalar equation :math:`g(\varphi) = 0`
on the circle.  Its roots are *all* geodesics from :math:`Y_1` to :math:`Y_2` (one per root and
choice of the branches of the two logarithms).  :func:`stiefel_log` finds every sign change of
``g`` on a grid of ``grid`` angles, refines each by safeguarded Newton steps, and returns the shortest
geodesic.  Since :math:`|\Delta|^2 \ge |u|^2 + |v|^2`, a geodesic shorter than :math:`\pi` uses the
principal logarithms, and the injectivity radius of :math:`V_2(\mathbb R^n)` with the Euclidean
metric is :math:`\pi` (Zimmermann and Stoye 2024): a geodesic found shorter than :math:`\pi` *is*
the unique shortest one (status ``"minimal"``).  Otherwise the branches with
:math:`|u|, |v| < 2\pi` are scanned as well and the shortest geodesic found is returned (status
``"shortest"``).  What is not proven: that no pair of roots falls between two grid angles (a
double root, where ``g`` touches zero without changing sign, is non-generic); the tests compare
the scan with Newton's method on the exponential and with the iteration of Mataigne, Zimmermann and
Miolane (2025) (:mod:`curvelib.verification.stiefel_references`).

**Nearby targets.**  The sign search of :mod:`curvelib.planar.sign_search` asks for targets that differ
from one already solved by one edge's share of ``M``.  Newton's method from the known root finds a
root of the moved target in a few steps; if that geodesic is shorter than :math:`\pi` it is the unique
shortest one (the injectivity radius), with no scan (:class:`NearbyLogs`, ``stiefel_log(hint=...)``).
The derivative of the distance in ``M`` (:func:`distance_gradient`), which ranks the flips, is the first
variation of the length: the end velocity of the geodesic.

The scalar equation, the scan, the nearby roots and the gradient run in compiled code, one target
after the other (:mod:`curvelib.planar._compiled_stiefel`); the geodesics (exponential, velocities)
stay in numpy.

Triangles (``n = 3``) are excluded: :math:`V_2(\mathbb R^3)` is not totally geodesic in
:math:`V_2(\mathbb R^4)` for distances (a shorter path may leave :math:`\mathbb R^3`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from . import _quaternions as quat
from ._compiled_stiefel import (
    completions,
    descend,
    distance_gradients,
    hinted_geodesic,
    nearby_roots,
    root_velocities,
    scan_roots,
)

__all__ = ["StiefelGeodesic", "StiefelLog", "stiefel_exp", "stiefel_log", "frame_distance", "polar_complement",
           "ReducedLogs", "NearbyLogs", "frame_logs", "distance_gradient", "descend_flips"]

#: Angles of the grid on which the scalar equation of the logarithm is scanned for sign changes.
GRID = 64
_TWO_PI = 2 * np.pi
#: The grid's first angle, an irrational fraction of a cell, so that no grid angle sits on a typical root.
_GRID_OFFSET = 0.3819660112501051 * _TWO_PI / GRID


# ---------------------------------------------------------------------------------------------- geodesics

def velocity_quaternions(a, B):
    """The pure quaternions ``(u, v)`` (vector parts, arrays ``(..., 3)``) of the reduced velocity ``(a, B)``."""
    B = np.asarray(B, dtype=float)
    u, v = np.empty(B.shape[:-2] + (3,)), np.empty(B.shape[:-2] + (3,))
    u[..., 0] = v[..., 0] = a
    u[..., 1], u[..., 2] = 0.5 * (B[..., 0, 0] - B[..., 1, 1]), 0.5 * (B[..., 0, 1] + B[..., 1, 0])
    v[..., 1], v[..., 2] = 0.5 * (B[..., 0, 0] + B[..., 1, 1]), 0.5 * (B[..., 1, 0] - B[..., 0, 1])
    return u, v


def block_of(u, v):
    """The 2x2 block ``B`` of the reduced velocity from its quaternions (inverse of :func:`velocity_quaternions`)."""
    B = np.empty(np.shape(u)[:-1] + (2, 2))
    B[..., 0, 0], B[..., 0, 1] = u[..., 1] + v[..., 1], u[..., 2] - v[..., 2]
    B[..., 1, 0], B[..., 1, 1] = u[..., 2] + v[..., 2], v[..., 1] - u[..., 1]
    return B


def _reduced_columns(u, v, a, xp):
    r"""The columns :math:`e^{u}e^{-ia}e^{v}` and :math:`e^{u}\,i\,e^{-ia}e^{v}` of the reduced frame (quaternion tuples)."""
    left = quat.right_phase(quat.exp_pure(u, xp), -a, xp)
    right = quat.exp_pure(v, xp)
    return quat.mul(left, right), quat.mul(quat.times_i(left), right)


def reduced_frames(a, u, v, t):
    r"""The reduced geodesic :math:`[I;0] \mapsto [M(t); N(t)]` at times ``t`` (T,): shape ``(T, 4, 2)``."""
    t = np.asarray(t, dtype=float)
    first, second = _reduced_columns(tuple(x * t for x in u), tuple(x * t for x in v), a * t, quat.NUMPY)
    return np.stack([np.stack(first, -1), np.stack(second, -1)], -1)


@dataclass
class StiefelGeodesic:
    r"""The geodesic :math:`t \mapsto Y(t) = Y_0\,M(t) + Q\,N(t)` of :math:`V_2(\mathbb R^n)` (Euclidean metric).

    Attributes
    ----------
    Y0, Q : ndarray, shape (n, 2)
        The initial frame and an orthonormal basis of the normal part of the velocity
        (:math:`Q^TY_0 = 0`).
    a : float
        :math:`Y_0^T\dot Y(0) = aJ`.
    u, v : ndarray, shape (3,)
        The quaternions of the reduced velocity (module docstring).
    """

    Y0: np.ndarray
    Q: np.ndarray
    a: float
    u: np.ndarray
    v: np.ndarray

    @property
    def length(self) -> float:
        """:math:`|\\dot Y(0)| = \\sqrt{2|u|^2 + 2|v|^2 - 2a^2}`, the length on :math:`[0, 1]`."""
        return float(np.sqrt(max(2 * self.u @ self.u + 2 * self.v @ self.v - 2 * self.a**2, 0.0)))

    @property
    def velocity(self) -> np.ndarray:
        """:math:`\\dot Y(0) = aY_0J + QB`, shape (n, 2)."""
        B = block_of(self.u, self.v)
        return self.a * (self.Y0 @ np.array([[0.0, -1.0], [1.0, 0.0]])) + self.Q @ B

    def __call__(self, t) -> np.ndarray:
        """The frames at times ``t`` (T,): shape ``(T, n, 2)``; O(n) per time."""
        R = reduced_frames(self.a, self.u, self.v, t)                       # (T, 4, 2)
        return self.Y0 @ R[:, :2] + self.Q @ R[:, 2:]

    def end(self) -> np.ndarray:
        """The frame at ``t = 1`` (``(n, 2)``), the reduced frame in Python floats."""
        first, second = _reduced_columns(tuple(self.u.tolist()), tuple(self.v.tolist()), self.a, quat.MATH)
        R = np.array([first, second]).T                                     # (4, 2)
        return self.Y0 @ R[:2] + self.Q @ R[2:]

    def row_norms(self, t) -> np.ndarray:
        r""":math:`|Y_i(t)|^2` of every row at times ``t``: shape ``(T, n)`` (:math:`|Y_i|^2/2` is edge ``i``'s share of the length)."""
        Y = self(t)
        return np.einsum("tij,tij->ti", Y, Y)

    def first_collapse(self, tol: float, t_end: float = 1.0, samples: int = 65):
        r"""The first time in [0, t_end] at which some :math:`|Y_i(t)|^2 < 2\,\mathrm{tol}`, or ``None``: decided, not sampled.

        Row ``i`` of :math:`Y(t)` is the ``(1, i)``-part of the quaternion
        :math:`g_i(t) = e^{-tu}g_ie^{-tv}` (:math:`g_i` the row of :math:`[Y_0\ Q]`), whose speed is at most
        :math:`(|u| + |v|)|g_i|`.  On each interval between samples that bound gives a certified lower bound
        of :math:`|Y_i|`; intervals where it does not decide are subdivided (down to widths of 1e-9).
        """
        threshold = np.sqrt(2 * tol)
        G = np.hstack([self.Y0, self.Q])                                    # rows g_i as quaternions
        speed = (np.linalg.norm(self.u) + np.linalg.norm(self.v)) * np.linalg.norm(G, axis=1)

        def row_abs(ts, rows):
            tt = ts[:, None]
            left = quat.exp_pure(tuple(-x * tt for x in self.u), quat.NUMPY)
            right = quat.exp_pure(tuple(-x * tt for x in self.v), quat.NUMPY)
            gt = quat.mul(quat.mul(left, tuple(G[rows, k][None, :] for k in range(4))), right)
            return np.hypot(gt[0], gt[1])                                   # (T, rows)

        intervals = [(0.0, float(t_end), np.arange(len(G)))]
        found = []
        while intervals:
            lo, hi, rows = intervals.pop(0)
            if found and lo >= min(found):
                continue
            ts = np.linspace(lo, hi, samples)
            vals = row_abs(ts, rows)
            below = vals < threshold
            if below.any():
                k = int(np.argmax(below.any(axis=1)))
                if k == 0:
                    found.append(ts[0])
                    continue
                # the first crossing of the threshold, between the samples k - 1 and k, to round-off
                for r in rows[below[k]]:
                    found.append(brentq(lambda tk, r=r: row_abs(np.array([tk]), [r])[0, 0] - threshold, ts[k - 1],
                                        ts[k], xtol=1e-15))
                continue
            h = (hi - lo) / (samples - 1)
            bound = np.minimum(vals[:-1], vals[1:]) - 0.5 * h * speed[rows]
            undecided = bound < threshold                                   # (samples - 1, rows)
            for k in np.flatnonzero(undecided.any(axis=1)):
                if h < 1e-9:
                    found.append(ts[k])
                    break
                intervals.append((ts[k], ts[k + 1], rows[undecided[k]]))
        return min(found) if found else None


def _eig_sym2(a, b, c):
    """Eigenvalues (ascending) and orthonormal eigenvectors (columns) of ``[[a, b], [b, c]]``, in closed form."""
    mean, half = 0.5 * (a + c), math.hypot(0.5 * (a - c), b)
    if half == 0.0:
        return (mean, mean), np.eye(2)
    angle = 0.5 * math.atan2(2 * b, a - c)                   # direction of the larger eigenvalue
    cs, sn = math.cos(angle), math.sin(angle)
    return (mean - half, mean + half), np.array([[-sn, cs], [cs, sn]])


def polar_complement(Y, K):
    r"""``(Q, N)`` with :math:`K = QN`, ``Q`` orthonormal and orthogonal to ``Y``, ``N`` symmetric positive semidefinite.

    ``Y`` (n, 2) is a frame and ``K`` (n, 2) has columns orthogonal to it.  Directions in which ``K``
    vanishes (to 1e-12) are completed by orthonormal vectors orthogonal to ``Y`` and to the rest.
    """
    C = K.T @ K
    vals, V = _eig_sym2(C[0, 0], C[0, 1], C[1, 1])
    sv = np.sqrt(np.clip(vals, 0.0, None))
    good = sv > 1e-12
    if good.all():
        U = (K @ V) / sv
    else:
        U = np.empty_like(K)
        U[:, good] = (K @ V[:, good]) / sv[good]
        basis = [Y[:, 0], Y[:, 1]] + [U[:, k] for k in np.flatnonzero(good)]
        for k in np.flatnonzero(~good):
            B = np.stack(basis, 1)
            j = int(np.argmin(np.einsum("ij,ij->i", B, B)))                # the axis least covered so far
            q = -B @ B[j]
            q[j] += 1.0
            q -= B @ (B.T @ q)                                              # twice: Gram-Schmidt to round-off
            size = np.linalg.norm(q)
            # no direction left (n = 3): the column meets a zero singular value, so K = QN holds with 0 there
            U[:, k] = q / size if size > 1e-12 else 0.0
            basis.append(U[:, k])
    return U @ V.T, (V * sv) @ V.T


def stiefel_exp(Y0, dY0) -> StiefelGeodesic:
    r"""The geodesic of :math:`V_2(\mathbb R^n)` (Euclidean metric) from the frame ``Y0`` with velocity ``dY0`` (both ``(n, 2)``).

    ``dY0`` is projected onto the tangent space (:math:`Y_0^T\delta Y` made skew).  Evaluate the
    result at times ``t`` by calling it.  Edelman, Arias, Smith (1998), eq. 2.14 (module docstring).
    """
    Y0, dY0 = np.asarray(Y0, dtype=float), np.asarray(dY0, dtype=float)
    A = Y0.T @ dY0
    a = 0.5 * (A[1, 0] - A[0, 1])
    Q, B = polar_complement(Y0, dY0 - Y0 @ A)
    u, v = velocity_quaternions(a, B)
    return StiefelGeodesic(Y0, Q, float(a), u, v)


# ---------------------------------------------------------------------------------------------- logarithm

def _completed(M):
    r""":math:`N = (I - M^TM)^{1/2}` for ``M`` of shape ``(K, 2, 2)``, in closed form (compiled: :func:`completions`)."""
    N = np.empty((len(M), 4))
    completions(np.ascontiguousarray(M, dtype=float).reshape(-1, 4), N)
    return N.reshape(M.shape)


#: Within one grid cell the squared length at a root was never found more than 1.3e-4 below the
#: smaller of its values at the cell's ends (600 roots of random shape pairs); pruning keeps a margin
#: of 80 times that.
_PRUNE_MARGIN = 1e-2


def _hinted_geodesic(M, N, hint):
    """``(length, a, u, v)`` of the geodesic to ``[M; N]`` (2x2 each) from the root near ``hint = (phi, ku, kv)``, or ``None``.

    Compiled (:func:`curvelib.planar._compiled_stiefel.hinted_geodesic`); only a root shorter than pi is taken (the
    unique minimiser).
    """
    columns = np.ascontiguousarray(np.concatenate([M, N]).T).reshape(8)          # t1, t2 of the 4x2 target
    found, L2, a, u, v = hinted_geodesic(columns, float(hint[0]), int(hint[1]), int(hint[2]), _TWO_PI / GRID)
    if not found:
        return None
    return math.sqrt(max(L2, 0.0)), a, np.array(u), np.array(v)


class _Roots:
    """The roots of a batch of logarithms: ``M`` (K, 2, 2), ``phi, ku, kv, far`` (K,)."""

    def roots(self, index=slice(None)):
        """``(M, phi, ku, kv, far)`` of the items ``index``: what :func:`distance_gradient` needs."""
        return self.M[index], self.phi[index], self.ku[index], self.kv[index], self.far[index]

    def gradient(self):
        """:func:`distance_gradient` at every item."""
        return distance_gradient(*self.roots())


class ReducedLogs(_Roots):
    r"""The shortest geodesics from :math:`[I; 0]` to :math:`[M; N]` for a batch ``(K, 2, 2)`` (module docstring).

    Attributes: ``length`` (K,) (``nan`` where none was found), ``a`` (K,), ``u, v`` (K, 3), ``code``
    (K,): 0 = shorter than pi (minimal), 1 = the shortest geodesic with :math:`|u|, |v| < 2\pi`,
    longer than pi, 2 = none found; ``phi, ku, kv`` (K,), the root and the branches of the
    logarithms.  ``velocities=False`` leaves ``a, u, v`` out, for callers that need the lengths and roots only.
    For targets near ones whose roots are known, :class:`NearbyLogs` is faster.
    """

    def __init__(self, M, N, grid=GRID, prune=False, velocities=True):
        self.M, self.N = M, N
        K = len(M)
        T = np.concatenate([M, N], -2)                                        # (K, 4, 2)
        best, phi = np.empty(K), np.empty(K)
        ku, kv, self.far = np.empty(K, np.int64), np.empty(K, np.int64), np.empty(K, bool)
        # the columns t1, t2 of every target, one after the other: the compiled scan
        columns = np.ascontiguousarray(np.swapaxes(T, 1, 2)).reshape(K, 8)
        scan_roots(columns, grid, _GRID_OFFSET, prune, _PRUNE_MARGIN, best, phi, ku, kv, self.far)
        found = np.isfinite(best)
        self.a, self.u, self.v = (np.zeros(K), np.zeros((K, 3)), np.zeros((K, 3))) if velocities else (None, None, None)
        if velocities and found.any():
            a, u, v = np.empty(K), np.empty((K, 3)), np.empty((K, 3))
            root_velocities(columns, phi, ku, kv, self.far, a, u, v)
            self.a[found], self.u[found], self.v[found] = a[found], u[found], v[found]
        length = np.sqrt(np.clip(best, 0, None))
        self.code = np.where(~found | (length >= 2 * np.pi), 2, np.where(length < np.pi, 0, 1))
        self.length = np.where(found, length, np.nan)
        self.phi, self.ku, self.kv = phi, ku, kv


class NearbyLogs(_Roots):
    r"""The lengths of the shortest geodesics to targets :math:`M = Y_1^TY_2` (``(K, 2, 2)``) near targets with known roots.

    ``hint = (phi, ku, kv)`` (each ``(K,)``) are the roots of nearby targets (a sign flip of one edge:
    ``M`` moves by that edge's share).  Each target is solved in compiled code (``N`` from ``M``, the
    constants of the scalar equation, Newton's method from the hint:
    :func:`curvelib.planar._compiled_stiefel.nearby_roots`): a root near the hint that is shorter than pi
    is the unique minimiser (injectivity radius pi).  Targets without one are scanned in the same pass (the
    pruned scan of :func:`frame_logs`).  Attributes: ``length`` (K,) (``nan`` where no geodesic was found),
    ``scanned`` (K,) (which targets needed the scan) and those of :meth:`roots`.
    """

    def __init__(self, M, hint):
        K = len(M)
        self.M = M
        self.length, self.phi, self.far = np.full(K, np.nan), np.zeros(K), np.zeros(K, bool)
        phi0 = np.ascontiguousarray(hint[0], dtype=float)
        self.ku, self.kv = np.array(hint[1], dtype=np.int64), np.array(hint[2], dtype=np.int64)
        self.scanned = np.zeros(K, bool)
        # one target after the other in compiled code (the dozen targets of a descent step)
        nearby_roots(np.ascontiguousarray(M, dtype=float).reshape(K, 4), phi0, _TWO_PI / GRID, GRID, _GRID_OFFSET,
                     _PRUNE_MARGIN, self.length, self.phi, self.ku, self.kv, self.far, self.scanned)


def descend_flips(m, shifts, signs, dist, M, phi, ku, kv, far, tries=3):
    r"""The single-flip descent of the sign search (:func:`curvelib.planar._compiled_stiefel.descend`), in place.

    ``m`` (``(S, n, 4)``) holds each edge's share of :math:`M = Y_1^TY_2` for every shift; start ``a`` has
    the shift ``shifts[a]``, the signs ``signs[a]`` (``(A, n)``), the distance ``dist[a]`` and the root of its
    logarithm, ``M[a]`` (``(A, 4)``), ``phi, ku, kv, far`` (``(A,)``: float, int64, int64, bool arrays).  Each
    step solves the ``tries`` flips that :func:`distance_gradient` ranks best from the start's root
    (:class:`NearbyLogs`' rule: the hinted root if it is shorter than pi, else the scan).
    """
    descend(np.ascontiguousarray(m, dtype=float), shifts, signs, dist, M, phi, ku, kv, far, tries, _TWO_PI / GRID, GRID,
            _GRID_OFFSET, _PRUNE_MARGIN)


def distance_gradient(M, phi, ku, kv, far):
    r"""The derivatives :math:`\partial d/\partial M` (``(K, 2, 2)``) of the distances, with :math:`N = (I - M^TM)^{1/2}`.

    ``phi, ku, kv, far`` describe the shortest root of each item (:meth:`ReducedLogs.roots`).  The first
    variation of the length: at the end :math:`W = [M; N]` of the shortest geodesic (length ``d``, velocity
    :math:`\dot W = [\dot W_M; \dot W_N]`), :math:`\delta d = \langle\dot W, \delta W\rangle/d` for every tangent
    :math:`\delta W = [\delta M; \delta N]`, and :math:`N\,\delta N + \delta N\,N = -(\delta M^TM + M^T\delta M)`;
    so :math:`\partial d/\partial M = (\dot W_M - 2MC)/d` with :math:`NC + CN = \operatorname{sym}\dot W_N`.
    In quaternions the columns :math:`X_1 = e^ue^{-ia}e^v`, :math:`X_2 = e^u\,i\,e^{-ia}e^v` of the geodesic at
    ``t = 1`` move with :math:`\dot X_1 = uX_1 + X_1v - aX_2` and :math:`\dot X_2 = uX_2 + X_2v + aX_1`.  Where ``N``
    is singular (the frames share a direction: ``d`` is not differentiable there) the ``N``-part is left out.
    Compiled, one item after the other (:func:`curvelib.planar._compiled_stiefel.distance_gradients`).
    """
    K = len(M)
    G = np.empty((K, 4))
    distance_gradients(np.ascontiguousarray(M, dtype=float).reshape(K, 4), *(np.ascontiguousarray(x, dtype=t) for x, t in
                       ((phi, float), (ku, np.int64), (kv, np.int64), (far, bool))), G)
    return G.reshape(K, 2, 2)


def frame_logs(M, *, grid: int = GRID) -> ReducedLogs:
    """:class:`ReducedLogs` of frames with :math:`M = Y_1^TY_2` (``(K, 2, 2)``), ``N`` from ``M``, ranking accuracy (pruned scan).

    The lengths and roots only (no velocities: :func:`stiefel_log` builds the geodesic).

    For targets near ones whose roots are known, :class:`NearbyLogs` is faster.
    """
    M = np.asarray(M, dtype=float)
    return ReducedLogs(M, _completed(M), grid, prune=True, velocities=False)


def frame_distance(M, *, grid: int = GRID):
    r"""Distances :math:`d(Y_1, Y_2)` of :math:`V_2(\mathbb R^n)`, Euclidean metric, from :math:`M = Y_1^TY_2` alone.

    ``M`` has shape ``(..., 2, 2)`` with spectral norm at most 1 (``n >= 4``); :math:`N = (I - M^TM)^{1/2}`
    completes the reduced target (module docstring).  Returns an array of shape ``M.shape[:-2]``
    (``nan`` where no geodesic was found).  For close frames use :func:`stiefel_log`, which forms
    ``N`` from the frames (the form :math:`I - M^TM` loses accuracy where it is small).
    """
    M = np.asarray(M, dtype=float)
    return frame_logs(M.reshape(-1, 2, 2), grid=grid).length.reshape(M.shape[:-2])


@dataclass
class StiefelLog:
    """The result of :func:`stiefel_log`.

    Attributes
    ----------
    geodesic : StiefelGeodesic
        The shortest geodesic found, from ``Y1`` at t = 0 to ``Y2`` at t = 1.
    distance : float
        Its length (``nan`` unless ``status`` is ``"minimal"`` or ``"shortest"``).
    status : str
        ``"minimal"`` (shorter than the injectivity radius pi: the unique shortest geodesic),
        ``"shortest"`` (longer than pi: the shortest of all geodesics found) or ``"not_converged"``.
    residual : float
        Largest entry of ``geodesic(1) - Y2``.
    message : str
    """

    geodesic: StiefelGeodesic
    distance: float
    status: str
    residual: float
    message: str

    @property
    def success(self) -> bool:
        return self.status in ("minimal", "shortest")


def stiefel_log(Y1, Y2, *, grid: int = GRID, tol: float = 1e-10, hint=None) -> StiefelLog:
    r"""The Riemannian logarithm of :math:`V_2(\mathbb R^n)` with the Euclidean metric: the shortest geodesic from ``Y1`` to ``Y2``.

    Parameters
    ----------
    Y1, Y2 : array_like, shape (n, 2)
        Orthonormal frames, ``n >= 4``.
    grid : int
        Angles on which the scalar equation is scanned (module docstring).
    tol : float
        Largest accepted endpoint error.
    hint : tuple, optional
        ``(phi, ku, kv)``, the root of a nearby target (``ReducedLogs.phi``, ...): a geodesic found
        near it that is shorter than pi is the answer (the unique minimiser) without the scan.

    Returns
    -------
    StiefelLog
        A logarithm whose endpoint misses ``Y2`` by more than ``tol``, or that finds no geodesic,
        has status ``"not_converged"`` and distance ``nan``.

    Examples
    --------
    >>> import numpy as np
    >>> from curvelib.planar.stiefel import stiefel_exp, stiefel_log
    >>> rng = np.random.default_rng(0)
    >>> Y1 = np.linalg.qr(rng.normal(size=(6, 2)))[0]
    >>> V = rng.normal(size=(6, 2)); V -= Y1 @ (Y1.T @ V + V.T @ Y1) / 2      # a tangent vector
    >>> V *= 2.0 / np.linalg.norm(V)                                          # of length 2 < pi
    >>> log = stiefel_log(Y1, stiefel_exp(Y1, V)([1.0])[0])
    >>> log.status, bool(np.isclose(log.distance, 2.0)), bool(np.allclose(log.geodesic.velocity, V))
    ('minimal', True, True)
    """
    Y1, Y2 = np.asarray(Y1, dtype=float), np.asarray(Y2, dtype=float)
    if Y1.ndim != 2 or Y1.shape[1] != 2 or Y1.shape != Y2.shape:
        raise ValueError(f"Y1 and Y2 must be frames of the same shape (n, 2), got {Y1.shape} and {Y2.shape}")
    if len(Y1) < 4:
        raise ValueError(f"stiefel_log needs n >= 4 rows (frames of R^n), got n = {len(Y1)}")
    M = Y1.T @ Y2
    Q, N = polar_complement(Y1, Y2 - Y1 @ M)
    found = None if hint is None else _hinted_geodesic(M, N, hint)
    if found is None:
        logs = ReducedLogs(M[None], N[None], grid)
        length, code = float(logs.length[0]), int(logs.code[0])
        geo = StiefelGeodesic(Y1, Q, float(logs.a[0]), logs.u[0], logs.v[0])
    else:
        length, code = found[0], 0
        geo = StiefelGeodesic(Y1, Q, *found[1:])
    residual = float(np.abs(geo.end() - Y2).max()) if np.isfinite(length) else np.inf
    if code == 2 or not residual <= tol:
        return StiefelLog(geo, np.nan, "not_converged", residual,
                          f"no geodesic found whose end is within {tol:g} of Y2 (endpoint error {residual:.1e})")
    status = "minimal" if code == 0 else "shortest"
    what = ("shorter than the injectivity radius pi: the unique shortest geodesic" if status == "minimal" else
            "longer than pi: the shortest of the geodesics with |u|, |v| < 2 pi (a complete scan of the roots found)")
    return StiefelLog(geo, length, status, residual, f"length {length:.12g}, {what}")
