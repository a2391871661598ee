r"""Open planar curves: the lift is a point of :math:`L^2(d\theta)^2 \setminus 0`, with no constraint (Remark 4.4).

With :math:`x = (\operatorname{Re} w, \operatorname{Im} w)`, :math:`r = |x|` and :math:`y = x/r`,

.. math:: G = 4\,\frac{|\delta x|^2}{|x|^2} = 4(\delta\log r)^2 + 4|\delta y|^2 ,

the product of a line and the unit sphere (not a metric cone: the factor in front of the
sphere's metric does not depend on ``r``).  A geodesic has :math:`\log r` linear in time and
:math:`y` on a great circle.  Without the :math:`1/\ell_c` factor the metric is the flat
:math:`2|\delta x|^2` (straight lines in ``x``).  Either way :math:`x(t) = a(t)x_0 + b(t)\delta x_0`
with real ``a, b`` (:func:`sphere_coefficients`), and the logarithm is explicit
(:func:`sphere_log`).  Points are complex arrays (one value per edge) with the inner product
:math:`\langle x, y\rangle = \Delta\theta\sum_i \operatorname{Re}(\bar x_i y_i)`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["sphere_coefficients", "sphere_log"]


def sphere_coefficients(xx, xd, dd, tau, flat=False):
    r"""``(a, b)`` with :math:`x(\tau) = a x_0 + b\,\delta x_0` from :math:`|x_0|^2, \langle x_0, \delta x_0\rangle, |\delta x_0|^2`.

    For :math:`G`: :math:`x = e^{\rho\tau}\big(\cos(\omega\tau)x_0 + \frac{\sin\omega\tau}{\omega}(\delta x_0 - \rho x_0)\big)`
    with :math:`\rho = \delta\log r` and :math:`\omega` the speed of ``y``.  ``flat=True`` (the metric
    without :math:`1/\ell_c`): ``a = 1, b = tau``.  ``tau`` has shape (T,); so do ``a`` and ``b``.
    """
    tau = np.asarray(tau, dtype=float)
    if flat:
        return np.ones_like(tau), tau
    rho = xd / xx                                   # d/dt log r
    omega = np.sqrt(max(dd / xx - rho**2, 0.0))     # speed of y on the sphere
    sinc = np.sin(omega * tau) / omega if omega > 0 else tau
    growth = np.exp(rho * tau)
    return growth * (np.cos(omega * tau) - rho * sinc), growth * sinc


def sphere_log(x1, x2, weight, *, flat=False, radii=None, velocity=True):
    r"""``(dx0, distance)``: the initial velocity at ``x1`` of the geodesic reaching ``x2`` at t = 1, and its length.

    ``x1, x2`` are complex arrays (one value per edge) with quadrature weight ``weight``.  For
    :math:`G` the distance is :math:`2\sqrt{\log^2(r_2/r_1) + \varphi^2}` with :math:`\varphi` the
    angle between :math:`y_1` and :math:`y_2`; ``flat=True``: :math:`\sqrt2\,|x_2 - x_1|`.  ``radii``:
    :math:`(r_1, r_2)` if known (:math:`r^2 = 2\ell_c`); ``velocity=False`` returns ``(None, distance)``.
    """
    if flat:
        dx0 = x2 - x1
        return dx0 if velocity else None, float(np.sqrt(2 * weight * np.vdot(dx0, dx0).real))
    if radii is None:
        radii = (np.sqrt(weight * np.vdot(x1, x1).real), np.sqrt(weight * np.vdot(x2, x2).real))
    r1, r2 = float(radii[0]), float(radii[1])
    cos_phi = weight * np.vdot(x1, x2).real / (r1 * r2)
    # the sine from the normal part, accurate for small angles
    normal = x2 * (1.0 / r2)
    normal -= x1 * (cos_phi / r1)
    sin_phi = float(np.sqrt(weight * np.vdot(normal, normal).real))
    phi, log_ratio = float(np.arctan2(sin_phi, cos_phi)), float(np.log(r2 / r1))
    if not velocity:
        return None, 2.0 * float(np.hypot(log_ratio, phi))
    tangent = normal * (phi / sin_phi) if sin_phi > 0 else 0.0 * x1
    return log_ratio * x1 + r1 * tangent, 2.0 * float(np.hypot(log_ratio, phi))
