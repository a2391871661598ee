r"""Compiled loops (numba) of the Stiefel logarithm for targets near solved ones (:class:`curvelib.planar.stiefel.NearbyLogs`).

The sign search of the closed planar distance solves hundreds of reduced logarithms whose targets
differ from a solved one by one edge's share of :math:`M = Y_1^TY_2`.  Each is a scalar equation in one
angle (the module docstring of :mod:`curvelib.planar.stiefel`), solved here by Newton's method from the
solved root, one target after the other in compiled code.  The formulas are those of
:func:`curvelib.planar.stiefel._completion`, ``_far``, ``_constants`` and ``_scalar``, written out for
one target in floats; the scan of :func:`curvelib.planar.stiefel.frame_logs` refines its sign changes
with the same safeguarded Newton iteration (:func:`refine_roots`).  The tests compare the nearby roots
with the scan, and the scan with Newton's method on the exponential and with the iteration of
Mataigne, Zimmermann and Miolane.
"""

from __future__ import annotations

import math

import numba

__all__ = ["nearby_roots", "refine_roots", "hinted_root", "target_equation", "scalar_equation", "distance_gradients"]

_jit = numba.njit(cache=True, error_model="numpy", nogil=True)
_TWO_PI = 2.0 * math.pi


@_jit
def _mul(p0, p1, p2, p3, q0, q1, q2, q3):
    """The quaternion product ``p q`` (components along 1, i, j, k)."""
    return (p0 * q0 - p1 * q1 - p2 * q2 - p3 * q3,
            p0 * q1 + p1 * q0 + p2 * q3 - p3 * q2,
            p0 * q2 - p1 * q3 + p2 * q0 + p3 * q1,
            p0 * q3 + p1 * q2 - p2 * q1 + p3 * q0)


@_jit
def _reduced_target(m00, m01, m10, m11):
    r"""``(n00, n01, n11, far)``: :math:`N = (I - M^TM)^{1/2}` in closed form and the branch of :func:`_constants`.

    ``far``: :math:`t_2\bar t_1` is near :math:`-i` (:math:`t_1, t_2` the columns of :math:`[M; N]` as quaternions).
    """
    c00, c01, c11 = 1.0 - m00 * m00 - m10 * m10, -(m00 * m01 + m10 * m11), 1.0 - m01 * m01 - m11 * m11
    sd = math.sqrt(max(c00 * c11 - c01 * c01, 0.0))
    scale = math.sqrt(max(c00 + c11 + 2.0 * sd, 0.0))
    if not scale > 0.0:
        scale = 1.0
    n00, n01, n11 = (c00 + sd) / scale, c01 / scale, (c11 + sd) / scale
    w1 = m11 * m00 - m01 * m10 - n11 * n00 + n01 * n01      # i-part of t2 conj(t1)
    dot = m00 * m01 + m10 * m11 + n00 * n01 + n01 * n11
    return n00, n01, n11, w1 < -0.5 * math.sqrt(max(1.0 - dot * dot, 0.0))


@_jit
def _constants(m00, m01, m10, m11, n00, n01, n11, far):
    r"""``(P0, q0)`` (quaternion 4-tuples): :math:`P_0\,i\,\bar P_0 = t_2\bar t_1` and :math:`q_0 = \bar P_0t_1`.

    :math:`P_0` is the shortest arc from ``i`` to :math:`w = t_2\bar t_1`, or through ``j`` where ``far``
    (``curvelib.planar._quaternions.rotation_taking_i_to``).
    """
    _, w1, w2, w3 = _mul(m01, m11, n01, n11, m00, -m10, -n00, -n01)
    s = 1.0 / math.sqrt(w1 * w1 + w2 * w2 + w3 * w3)        # pure and unit to round-off
    w1, w2, w3 = w1 * s, w2 * s, w3 * s
    if far:
        P0, P1, P2, P3 = -w3, w2, 1.0 - w1, 0.0
    else:
        P0, P1, P2, P3 = 1.0 + w1, 0.0, -w3, w2
    s = 1.0 / math.sqrt(P0 * P0 + P1 * P1 + P2 * P2 + P3 * P3)
    P = (P0 * s, P1 * s, P2 * s, P3 * s)
    return P, _mul(P[0], -P[1], -P[2], -P[3], m00, m10, n00, n01)


@_jit
def target_equation(m00, m01, m10, m11):
    r"""``(far, p0, p1, |p_jk|^2, q0, q1, |q_jk|^2)``: the branch and the constants of the scalar equation for :math:`[M; N]`.

    :func:`_reduced_target`, then :func:`_constants`: the constants are the (1, i) parts and the (j, k)
    norms of :math:`P_0` and :math:`q_0`.
    """
    n00, n01, n11, far = _reduced_target(m00, m01, m10, m11)
    P, q = _constants(m00, m01, m10, m11, n00, n01, n11, far)
    return far, P[0], P[1], P[2] * P[2] + P[3] * P[3], q[0], q[1], q[2] * q[2] + q[3] * q[3]


@_jit
def _branch(re, im, jk2, k):
    """``(i-part, theta, s)`` of the logarithm on branch ``k`` (``curvelib.planar.stiefel._branch_i``)."""
    s = max(math.sqrt(im * im + jk2), 1e-150)
    theta = math.atan2(s, re) + _TWO_PI * k
    return theta / s * im, theta, s


@_jit
def _rate(re, im, jk2, theta, s):
    r"""The derivative of the i-part of the logarithm when ``(re, im)`` turn at unit rate: ``(re, im)' = (-im, re)``.

    :math:`\mathrm{im}^2 + \mathrm{re}^2\,\mathrm{im}^2/s^2 + \mathrm{re}\,\theta\,|jk|^2/s^3`; on the (1, i) plane
    (:math:`|jk| = 0`, :math:`s = |\mathrm{im}|`) it is 1, also at :math:`\mathrm{im} = 0`.
    """
    s2 = s * s
    share = im * im / s2 if s2 > 1e-280 else 1.0
    return im * im + re * re * share + re * theta * (jk2 / s2) / s


@_jit
def scalar_equation(phi, p0, p1, jkp, q0, q1, jkq, ku, kv):
    r"""``(g, g', squared length)`` of the scalar equation at ``phi`` (``curvelib.planar.stiefel._scalar``, with its derivative).

    With :math:`a` the i-part of the logarithm of :math:`P = P_0e^{i\varphi}` and :math:`v_i` that of
    :math:`e^{i\beta}q_0`, :math:`\beta = a - \varphi`: :math:`g = v_i - a` and :math:`g' = (a' - 1)\,r_Q - a'`, where
    :math:`a'` and :math:`r_Q` are the rates (:func:`_rate`) of the two logarithms.
    """
    cs, sn = math.cos(phi), math.sin(phi)
    re, im = p0 * cs - p1 * sn, p0 * sn + p1 * cs
    a, theta_p, sp = _branch(re, im, jkp, ku)
    b = a - phi
    cb, sb = math.cos(b), math.sin(b)
    req, imq = cb * q0 - sb * q1, cb * q1 + sb * q0
    vi, theta_q, sq = _branch(req, imq, jkq, kv)
    da = _rate(re, im, jkp, theta_p, sp)
    dg = (da - 1.0) * _rate(req, imq, jkq, theta_q, sq) - da
    return vi - a, dg, 2.0 * theta_p * theta_p + 2.0 * theta_q * theta_q - 2.0 * a * a


@_jit
def _bracketed(lo, hi, glo, ghi, p0, p1, jkp, q0, q1, jkq, ku, kv):
    """Safeguarded Newton in the bracket ``[lo, hi]`` (the sign of ``g`` changes across it; ``glo, ghi`` its end values)."""
    x = 0.5 * (lo + hi)
    secant = lo - glo * (hi - lo) / (ghi - glo if ghi != glo else 1.0)
    if lo < secant < hi:
        x = secant
    for _ in range(40):
        gx, dg, _ = scalar_equation(x, p0, p1, jkp, q0, q1, jkq, ku, kv)
        if gx * glo > 0:                                     # the root lies in [x, hi]
            lo, glo = x, gx
        else:
            hi = x
        newton = x - gx / (dg if dg != 0 else 1.0)
        step = newton if (lo <= newton <= hi and dg != 0) else 0.5 * (lo + hi)
        moved = abs(step - x)
        x = step
        if not (moved > 4e-16 * (1.0 + abs(x)) and abs(gx) > 1e-16):
            break
    return x


@_jit
def hinted_root(p0, p1, jkp, q0, q1, jkq, ku, kv, phi0, width):
    """``(found, phi, g, squared length)``: a root near ``phi0`` (``curvelib.planar.stiefel._hinted_root``).

    Newton's method from ``phi0`` (stopping when its step is below 1e-7: quadratic convergence puts the
    root within ~1e-14); if it does not settle, safeguarded Newton in ``[phi0 - width, phi0 + width]``.
    """
    x = phi0
    for _ in range(8):
        g, dg, _ = scalar_equation(x, p0, p1, jkp, q0, q1, jkq, ku, kv)
        step = g / dg if dg != 0 and math.isfinite(g) else math.inf
        if not abs(step) < 0.5:                              # no root close by in sight: use the bracket
            break
        x -= step
        if abs(step) <= 1e-7:
            g, _, L2 = scalar_equation(x, p0, p1, jkp, q0, q1, jkq, ku, kv)
            return True, x, g, L2
    lo, hi = phi0 - width, phi0 + width
    glo = scalar_equation(lo, p0, p1, jkp, q0, q1, jkq, ku, kv)[0]
    ghi = scalar_equation(hi, p0, p1, jkp, q0, q1, jkq, ku, kv)[0]
    if not (glo * ghi <= 0 and math.isfinite(glo) and math.isfinite(ghi)):
        return False, phi0, math.nan, math.nan
    x = _bracketed(lo, hi, glo, ghi, p0, p1, jkp, q0, q1, jkq, ku, kv)
    g, _, L2 = scalar_equation(x, p0, p1, jkp, q0, q1, jkq, ku, kv)
    return True, x, g, L2


@_jit
def nearby_roots(M, phi0, ku, kv, width, length, phi, far):
    r"""Shortest-geodesic roots of the targets ``M`` (``(K, 4)``, entries 00, 01, 10, 11) near the roots ``phi0`` (``(K,)``).

    For each target: :func:`target_equation`, then :func:`hinted_root` on the branches ``ku, kv``
    (``(K,)`` integers) within ``width`` of ``phi0``.  A root is accepted only if it solves the equation
    to 1e-9 and is shorter than pi (then it is the unique minimiser: the injectivity radius is pi).
    Writes ``length`` (``nan`` where none was accepted), ``phi`` and ``far`` (each ``(K,)``).
    """
    for k in range(M.shape[0]):
        f, p0, p1, jkp, q0, q1, jkq = target_equation(M[k, 0], M[k, 1], M[k, 2], M[k, 3])
        far[k] = f
        found, x, g, L2 = hinted_root(p0, p1, jkp, q0, q1, jkq, ku[k], kv[k], phi0[k], width)
        if found and abs(g) < 1e-9 and L2 < math.pi ** 2:
            length[k], phi[k] = math.sqrt(max(L2, 0.0)), x
        else:
            length[k], phi[k] = math.nan, 0.0


@_jit
def refine_roots(C, lo, hi, glo, ku, kv, x):
    """Roots of the scalar equations with constants ``C`` (``(K, 6)``) in the brackets ``[lo, hi]`` (``(K,)`` each), into ``x``.

    ``glo`` holds the values at ``lo``; branches ``ku, kv`` for all.  Safeguarded Newton (:func:`_bracketed`).
    """
    for r in range(C.shape[0]):
        p0, p1, jkp, q0, q1, jkq = C[r, 0], C[r, 1], C[r, 2], C[r, 3], C[r, 4], C[r, 5]
        ghi = scalar_equation(hi[r], p0, p1, jkp, q0, q1, jkq, ku, kv)[0]
        x[r] = _bracketed(lo[r], hi[r], glo[r], ghi, p0, p1, jkp, q0, q1, jkq, ku, kv)


@_jit
def _branch_log(p0, p1, p2, p3, k):
    """Vector part of the logarithm on branch ``k`` of a unit quaternion (``curvelib.planar.stiefel._branch_log``)."""
    s = max(math.sqrt(p1 * p1 + p2 * p2 + p3 * p3), 1e-150)
    theta = math.atan2(s, p0) + _TWO_PI * k
    ratio = theta / s
    pole = s <= 1e-150 and p0 < 0
    return ratio * p1, theta if pole else ratio * p2, ratio * p3


@_jit
def _exp_pure(u0, u1, u2):
    """:math:`\\exp u` of the pure quaternion with vector part ``u``."""
    s = math.sqrt(u0 * u0 + u1 * u1 + u2 * u2)
    f = math.sin(s) / s if s != 0.0 else 1.0
    return math.cos(s), f * u0, f * u1, f * u2


@_jit
def _gradient(m00, m01, m10, m11, phi, ku, kv, far):
    """``(G00, G01, G10, G11)`` of :func:`distance_gradients` for one item."""
    n00, n01, n11, _ = _reduced_target(m00, m01, m10, m11)
    P, q = _constants(m00, m01, m10, m11, n00, n01, n11, far)
    # the reduced velocity of the root: u from P0 e^{i phi}, v from e^{i (a - phi)} q0 (a = u_1)
    c, s = math.cos(phi), math.sin(phi)
    u = _branch_log(P[0] * c - P[1] * s, P[0] * s + P[1] * c, P[2] * c + P[3] * s, P[3] * c - P[2] * s, ku)
    a = u[0]
    c, s = math.cos(a - phi), math.sin(a - phi)
    v = _branch_log(q[0] * c - q[1] * s, q[1] * c + q[0] * s, q[2] * c - q[3] * s, q[3] * c + q[2] * s, kv)
    # the columns X1 = e^u e^{-ia} e^v, X2 = e^u i e^{-ia} e^v at t = 1
    E = _exp_pure(u[0], u[1], u[2])
    c, s = math.cos(-a), math.sin(-a)
    L = (E[0] * c - E[1] * s, E[0] * s + E[1] * c, E[2] * c + E[3] * s, E[3] * c - E[2] * s)
    R = _exp_pure(v[0], v[1], v[2])
    X1 = _mul(L[0], L[1], L[2], L[3], R[0], R[1], R[2], R[3])
    X2 = _mul(-L[1], L[0], L[3], -L[2], R[0], R[1], R[2], R[3])
    # their velocities: X1' = u X1 + X1 v - a X2, X2' = u X2 + X2 v + a X1
    uX1 = _mul(0.0, u[0], u[1], u[2], X1[0], X1[1], X1[2], X1[3])
    X1v = _mul(X1[0], X1[1], X1[2], X1[3], 0.0, v[0], v[1], v[2])
    uX2 = _mul(0.0, u[0], u[1], u[2], X2[0], X2[1], X2[2], X2[3])
    X2v = _mul(X2[0], X2[1], X2[2], X2[3], 0.0, v[0], v[1], v[2])
    D10, D11, D12, D13 = (uX1[0] + X1v[0] - a * X2[0], uX1[1] + X1v[1] - a * X2[1],
                          uX1[2] + X1v[2] - a * X2[2], uX1[3] + X1v[3] - a * X2[3])
    D20, D21, D22, D23 = (uX2[0] + X2v[0] + a * X1[0], uX2[1] + X2v[1] + a * X1[1],
                          uX2[2] + X2v[2] + a * X1[2], uX2[3] + X2v[3] + a * X1[3])
    # the Sylvester equation N C + C N = S for symmetric 2x2 (Cramer's rule; its determinant is 4 tr N det N)
    s00, s01, s11 = D12, 0.5 * (D22 + D13), D23
    tr, det = n00 + n11, n00 * n11 - n01 * n01
    scale = 1.0 / (4.0 * tr * det) if tr * det > 1e-12 else 0.0
    c00 = (2 * s00 * (tr * n11 - n01 * n01) - 4 * n01 * n11 * s01 + 2 * n01 * n01 * s11) * scale
    c11 = (2 * s11 * (tr * n00 - n01 * n01) - 4 * n01 * n00 * s01 + 2 * n01 * n01 * s00) * scale
    c01 = (4 * n00 * n11 * s01 - 2 * n00 * n01 * s11 - 2 * n01 * n11 * s00) * scale
    length2 = 2 * (u[0] ** 2 + u[1] ** 2 + u[2] ** 2 + v[0] ** 2 + v[1] ** 2 + v[2] ** 2) - 2 * a * a
    inv = 1.0 / math.sqrt(length2) if length2 > 0 else 1.0
    return ((D10 - 2 * (m00 * c00 + m01 * c01)) * inv, (D20 - 2 * (m00 * c01 + m01 * c11)) * inv,
            (D11 - 2 * (m10 * c00 + m11 * c01)) * inv, (D21 - 2 * (m10 * c01 + m11 * c11)) * inv)


@_jit
def distance_gradients(M, phi, ku, kv, far, G):
    r"""The derivatives :math:`\partial d/\partial M` of the Stiefel distances (:func:`curvelib.planar.stiefel.distance_gradient`).

    ``M`` (``(K, 4)``, entries 00, 01, 10, 11) with the roots ``phi``, branches ``ku, kv`` and flags ``far``
    (``(K,)`` each) of their shortest geodesics; writes ``G`` (``(K, 4)``).
    """
    for k in range(M.shape[0]):
        G[k, 0], G[k, 1], G[k, 2], G[k, 3] = _gradient(M[k, 0], M[k, 1], M[k, 2], M[k, 3], phi[k], ku[k], kv[k], far[k])
