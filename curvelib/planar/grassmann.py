r"""Closed planar curves modulo rotations: the oriented Grassmannian of 2-planes, exponential and logarithm.

Turning a closed planar polygon by :math:`\psi` multiplies its lift by :math:`e^{i\psi/2}`, which turns
its frame ``Y`` (:func:`curvelib.planar.closed_frame`) by :math:`\psi/2` inside its plane.  The
quotient of :math:`V_2(\mathbb R^n)` (Euclidean metric) by these rotations is the Grassmannian of
*oriented* 2-planes with its standard metric (the projection is a Riemannian submersion: the
vertical vectors :math:`YA`, ``A`` skew, are orthogonal to the horizontal ones, :math:`Y^T\Delta = 0`,
and on those the metric is the Frobenius one).  The distance of two planes is
:math:`\sqrt{\theta_1^2 + \theta_2^2}` with the principal angles :math:`\theta_k`, where
:math:`\theta_2 \to \pi - \theta_2` when the orientations disagree; the geodesic is the horizontal
geodesic :math:`Y(t) = (P_1\cos\theta t + Q\sin\theta t)U^T` of :math:`V_2(\mathbb R^n)`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["oriented_angles", "grassmann_log", "lift_angles"]


def oriented_angles(M):
    r"""Principal angles ``(..., 2)`` of oriented planes from :math:`M = Y_1^TY_2` (``(..., 2, 2)``), in closed form.

    The singular values of a 2x2 matrix are :math:`\sigma_{1,2}^2 = \frac12(|M|^2 \pm \sqrt{|M|^4 - 4\det^2 M})`;
    :math:`\theta = \arccos\sigma`, and :math:`\theta_2 \to \pi - \theta_2` where :math:`\det M < 0`.
    Accurate to about :math:`\sqrt{\epsilon}` for tiny angles (``arccos`` near 1): for ranking many
    candidates; :func:`grassmann_log` computes the angles of one pair accurately.
    """
    M = np.asarray(M, dtype=float)
    f2 = np.einsum("...ij,...ij->...", M, M)
    det = M[..., 0, 0] * M[..., 1, 1] - M[..., 0, 1] * M[..., 1, 0]
    disc = np.sqrt(np.clip(f2 * f2 - 4 * det * det, 0.0, None))
    s1 = np.sqrt(np.clip(0.5 * (f2 + disc), 0.0, 1.0))
    s2 = np.sqrt(np.clip(0.5 * (f2 - disc), 0.0, 1.0))
    t1, t2 = np.arccos(s1), np.arccos(s2)
    return np.stack([t1, np.where(det < 0, np.pi - t2, t2)], -1)


def grassmann_log(Y1, Y2):
    r"""The geodesic of oriented planes from ``span Y1`` to ``span Y2`` (frames ``(..., n, 2)``): ``(dY, theta, R)``.

    ``dY`` (..., n, 2) is the horizontal velocity at ``Y1`` (:math:`Y_1^T\delta Y = 0`, :math:`|\delta Y|^2 =
    \theta_1^2 + \theta_2^2`), ``theta`` (..., 2) the two principal angles (orientations aligned, by
    ``atan2``: accurate when small), and ``R`` (..., 2, 2) the rotation of the plane with
    :math:`Y(1) = Y_2 R` (:math:`R \in SO(2)`): the end of the horizontal geodesic is ``Y2`` turned inside its
    plane.  Leading axes broadcast (one frame against many).
    """
    Y1, Y2 = np.asarray(Y1), np.asarray(Y2)
    U, sv, Vt = np.linalg.svd(np.swapaxes(Y1, -1, -2) @ Y2)
    V = np.swapaxes(Vt, -1, -2).copy()
    flip = np.linalg.det(U) * np.linalg.det(V) < 0             # align the orientations: reverse the second pair
    V[..., :, 1] = np.where(flip[..., None], -V[..., :, 1], V[..., :, 1])
    sv = sv.copy()
    sv[..., 1] = np.where(flip, -sv[..., 1], sv[..., 1])
    P1 = Y1 @ U
    normal = Y2 @ V - sv[..., None, :] * P1
    sines = np.sqrt(np.sum(normal * normal, axis=-2))
    theta = np.arctan2(sines, sv)
    Q = normal / np.where(sines > 0, sines, 1.0)[..., None, :]
    return (Q * theta[..., None, :]) @ np.swapaxes(U, -1, -2), theta, V @ np.swapaxes(U, -1, -2)


def lift_angles(u, v):
    r"""The oriented principal angles of two frames given as complex lifts, accurately: ``(theta (..., 2), Z (...))``.

    The frame :math:`Y = (\operatorname{Re}u, \operatorname{Im}u)` of a unit lift ``u`` (``(..., n)``,
    :math:`\sum_i|u_i|^2 = 2`, :math:`\sum_iu_i^2 = 0`) sends :math:`a \in \mathbb R^2 \cong \mathbb C` to
    :math:`\operatorname{Re}(\bar a u)`.  With :math:`Z = \sum_i\bar u_iv_i` and :math:`Z' = \sum_iu_iv_i`,
    :math:`\langle Y_1a, Y_2b\rangle = \frac12\operatorname{Re}(\bar a b\bar Z) + \frac12\operatorname{Re}(\bar a\bar bZ')`, so
    the principal pairs are :math:`(\alpha, \beta)` and :math:`(i\alpha, i\beta)` with
    :math:`\arg\beta - \arg\alpha = \arg Z`, :math:`\arg\alpha + \arg\beta = \arg Z'` (cosines
    :math:`(|Z| \pm |Z'|)/2`, the orientations kept), and each angle is :math:`2\arcsin(|x - y|/2)` of its
    unit vectors: with :math:`D = \bar\alpha u - \bar\beta v`, :math:`|x_1 - y_1| = |\operatorname{Re}D|` and
    :math:`|x_2 - y_2| = |\operatorname{Im}D|`.  Accurate for small angles (no ``arccos`` near 1); the same
    angles as :func:`grassmann_log`, without its SVD.  ``Z`` also gives the rotation of the plane,
    :math:`Y(1) = Y_2R(\arg Z)` for the horizontal geodesic.  Leading axes broadcast.
    """
    u, v = np.asarray(u), np.asarray(v)
    Z = np.sum(np.conj(u) * v, axis=-1) if u.ndim > 1 else v @ np.conj(u)
    Zp = np.sum(u * v, axis=-1) if u.ndim > 1 else v @ u
    arg_Z = np.arctan2(Z.imag, Z.real)
    half = np.arctan2(Zp.imag, Zp.real)
    half -= arg_Z
    half *= -0.5                                                          # -arg alpha; -arg beta = -arg alpha - arg Z
    D = np.exp(1j * half)[..., None] * u
    D -= np.exp(1j * (half - arg_Z))[..., None] * v
    chords = np.empty(D.shape[:-1] + (2,))
    chords[..., 0] = np.sum(D.real ** 2, axis=-1)
    chords[..., 1] = np.sum(D.imag ** 2, axis=-1)
    np.sqrt(chords, out=chords)
    chords *= 0.5
    return 2.0 * np.arcsin(np.minimum(chords, 1.0, out=chords)), Z
