r"""Exact geodesics and distances of the elastic metrics :math:`G^{a,b}` between open planar polygons.

In polar form :math:`e = \ell e^{i\theta}` an edge's part of :math:`G^{a,b}` (:mod:`curvelib.elastic`) is
:math:`a^2\,\delta\ell^2/\ell + b^2\ell\,\delta\theta^2`, and with :math:`\rho = 2a\sqrt\ell` it is
:math:`\delta\rho^2 + \lambda^2\rho^2\delta\theta^2`, :math:`\lambda = b/(2a)`: the flat cone of angle
:math:`2\pi\lambda`, developed into the plane by :math:`q = \rho e^{i\lambda\theta}` (the pointwise transform of
Younes et al. for :math:`a = b`, where :math:`q = 2a\sqrt e`; the square-root velocity map for :math:`a = b/2`,
:math:`q = 2a\,e/\sqrt{|e|}`; Needham and Kurtek's family for all :math:`a, b`).  An open polygon's edges are free
(no closing condition), so without :math:`1/\ell_c` the polygons are the product of these cones, and with it
(:math:`G = 4a^2|\delta Q|^2/|Q|^2`, :math:`|Q|^2 = 4a^2\ell_c`) the line of :math:`\log|Q|` times the unit sphere
of that product.  Between two polygons, each edge is developed from its first direction: the second point at the
angle :math:`\varphi_i = \lambda\Delta\theta_i`, :math:`\Delta\theta_i \in (-\pi, \pi]` the turn from the first edge
to the second (going round the other way is never shorter); if every :math:`|\varphi_i| < \pi` the straight segment
(unscaled) or the great circle with a linear :math:`\log|Q|` (scaled) stays inside the developed wedges, and

.. math::

    d^2 = \sum_i\rho_{0i}^2 + \rho_{1i}^2 - 2\rho_{0i}\rho_{1i}\cos\varphi_i

(unscaled), and (scaled)

.. math::

    d &= 2a\sqrt{\log^2\frac{|Q_1|}{|Q_0|} + \arccos^2 F}, \\
    F &= \frac{\sum_i\rho_{0i}\rho_{1i}\cos\varphi_i}{|Q_0||Q_1|}.

For :math:`a = b` (:math:`\lambda = \frac12`) these are the open-curve formulas of Section 7 with their explicit
signs.  A turn with :math:`|\varphi_i| \ge \pi` (possible for :math:`b > 2a`) sends the segment through the cone's
apex: an edge collapses on the way (status ``"collapse"``, the distance still the infimum over paths of polygons).
The tests check these geodesics against ``curvelib.shoot`` with the same :math:`(a, b)`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._validation import as_polygon, check_bool
from ..elastic import check_elastic

__all__ = ["ElasticOpenGeodesic", "elastic_open_geodesic"]


class ElasticOpenGeodesic(NamedTuple):
    """The exact geodesic of :math:`G^{a,b}` between two open planar polygons (:func:`elastic_open_geodesic`)."""

    distance: float
    status: str            # "converged", or "collapse" (an edge passes through length 0 on the way)
    message: str
    turns: np.ndarray      # the developed angles phi_i of the edges
    c0: np.ndarray
    flat0: np.ndarray      # developed coordinates (complex, (n - 1,)) of the first and second polygon's edges
    flat1: np.ndarray
    a: float
    b: float
    scale_invariant: bool

    def path(self, t) -> np.ndarray:
        """The polygons at times ``t`` (``(T,)``, 0 at the first, 1 at the second): ``(T, n, 2)``, starting at the first
        polygon's first vertex."""
        t = np.atleast_1d(np.asarray(t, dtype=float))[:, None]
        if self.scale_invariant:
            r0, r1 = np.linalg.norm(self.flat0), np.linalg.norm(self.flat1)
            u0, u1 = self.flat0 / r0, self.flat1 / r1
            angle = np.arccos(np.clip(np.real(np.vdot(u0, u1)), -1.0, 1.0))
            if angle < 1e-12:
                u = (1 - t) * u0 + t * u1
            else:
                u = (np.sin((1 - t) * angle) * u0 + np.sin(t * angle) * u1) / np.sin(angle)
            q = np.exp((1 - t) * np.log(r0) + t * np.log(r1)) * u
        else:
            q = (1 - t) * self.flat0 + t * self.flat1
        lam = self.b / (2 * self.a)
        lengths = (np.abs(q) / (2 * self.a)) ** 2
        directions = np.angle(self.c0_edges())[None, :] + np.angle(q) / lam
        edges = lengths * np.exp(1j * directions)
        z = self.c0[0, 0] + 1j * self.c0[0, 1] + np.concatenate([np.zeros((len(t), 1)), np.cumsum(edges, axis=1)], 1)
        return np.stack([z.real, z.imag], -1)

    def c0_edges(self) -> np.ndarray:
        """The first polygon's complex edges."""
        z = self.c0[:, 0] + 1j * self.c0[:, 1]
        return np.diff(z)


def elastic_open_geodesic(c0, c1, *, a, b, scale_invariant: bool = True) -> ElasticOpenGeodesic:
    r"""The exact geodesic of :math:`G^{a,b}` from the open planar polygon ``c0`` to ``c1`` (``(n, 2)`` each, vertex
    ``i`` against vertex ``i``, translations factored out), with or without :math:`1/\ell_c` (module docstring)."""
    scale_invariant = check_bool(scale_invariant, "scale_invariant")
    a, b = check_elastic(a, b) if (a is not None or b is not None) else (1.0, 1.0)
    c0 = as_polygon(c0, "c0", closed=False)
    c1 = as_polygon(c1, "c1", closed=False)
    if c0.shape != c1.shape or c0.shape[1] != 2:
        raise ValueError(f"c0 and c1 must be planar polygons of one shape (n, 2), got {c0.shape} and {c1.shape}")
    e0, e1 = (np.diff(c[:, 0] + 1j * c[:, 1]) for c in (c0, c1))
    lam = b / (2 * a)
    turn = np.angle(e1 * np.conj(e0))                        # in (-pi, pi]
    phi = lam * turn
    flat0 = 2 * a * np.sqrt(np.abs(e0)) + 0j
    flat1 = 2 * a * np.sqrt(np.abs(e1)) * np.exp(1j * phi)
    collapse = bool(np.any(np.abs(phi) >= np.pi))
    cosines = np.cos(np.minimum(np.abs(phi), np.pi))          # through the apex: rho0 + rho1, the cosine -1
    inner = float(np.sum(np.abs(flat0) * np.abs(flat1) * cosines))
    if scale_invariant:
        r0, r1 = np.linalg.norm(flat0), np.linalg.norm(flat1)
        distance = 2 * a * float(np.hypot(np.log(r1 / r0), np.arccos(np.clip(inner / (r0 * r1), -1.0, 1.0))))
    else:
        distance = float(np.sqrt(max(np.sum(np.abs(flat0) ** 2 + np.abs(flat1) ** 2) - 2 * inner, 0.0)))
    status = "collapse" if collapse else "converged"
    message = ("an edge turns by more than pi / lambda: the geodesic passes through a collapsed edge" if collapse
               else "exact: straight in the developed cones")
    return ElasticOpenGeodesic(distance, status, message, phi, c0, flat0, flat1, a, b, scale_invariant)
