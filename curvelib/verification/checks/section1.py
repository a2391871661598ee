r"""Checks of Section 1's belief ("Totally geodesic submanifolds"): the book's own statements about the elastic
metrics :math:`G^{a,b}` and the unscaled :math:`H^1` metric, which the paper names but does not treat."""

from __future__ import annotations

import numpy as np

from ...elastic import elastic_acceleration, elastic_metric_value
from ...geodesic import shoot
from ...planar.elastic_open import elastic_open_geodesic
from ..dense import elastic_euler_lagrange_acceleration, random_open_polygon, random_polygon
from ..total_geodesy import CUTS, EQUAL, deviation
from ._common import Check, largest, smallest

__all__ = ["check_elastic_family", "check_elastic_total_geodesy", "check_elastic_open_geodesics"]

MEMBERS = ((0.5, 1.0), (2.0, 0.7), (1.0, 1.0))


def _definition(c, h, k, a, b, closed):
    """The unscaled :math:`G^{a,b}` from its definition, the normal part as what the tangential part leaves."""
    e = np.diff(np.vstack([c, c[:1]]) if closed else c, axis=0)
    dh = np.diff(np.vstack([h, h[:1]]) if closed else h, axis=0)
    dk = np.diff(np.vstack([k, k[:1]]) if closed else k, axis=0)
    ds = np.linalg.norm(e, axis=1)
    v = e / ds[:, None]
    Dh, Dk = dh / ds[:, None], dk / ds[:, None]
    tangential = np.sum(Dh * v, 1) * np.sum(Dk * v, 1)
    return float(np.sum(ds * (a * a * tangential + b * b * (np.sum(Dh * Dk, 1) - tangential))))


def check_elastic_family():
    """The elastic family on polygons in R^2 and R^3, open and closed, scaled or not: the metric against its
    definition, the geodesic acceleration against central differences of the energy (dense pseudo-inverse)."""
    rng = np.random.default_rng(34)
    metric_error, acceleration_error = 0.0, 0.0
    for closed in (True, False):
        for d in (2, 3):
            c = random_polygon(rng, 7, d) if closed else random_open_polygon(rng, 7, d)
            h, k, u = rng.normal(size=(3, 7, d))
            for a, b in MEMBERS:
                value = elastic_metric_value(c, h, k, a, b, closed, False)
                metric_error = largest(metric_error, abs(value - _definition(c, h, k, a, b, closed)) / abs(value))
                for scale_invariant in (True, False):
                    found = elastic_acceleration(c, u, a, b, closed, scale_invariant)
                    reference = elastic_euler_lagrange_acceleration(c, u, a, b, closed, scale_invariant)
                    acceleration_error = largest(acceleration_error,
                                                 np.abs(found - reference).max() / np.abs(reference).max())
    ok = metric_error < 1e-12 and acceleration_error < 1e-6
    return Check(acceleration_error, f"largest relative deviation of the geodesic acceleration of G^(a,b) from the "
                                     f"Euler-Lagrange equation by central differences (3 members, R^2 and R^3, open "
                                     f"and closed, scaled or not); the metric against its definition to "
                                     f"{metric_error:.0e}",
                 "holds" if ok else "fails", details={"metric": metric_error})


def check_elastic_total_geodesy():
    """Along geodesics from subdivided polygons, every G^(a,b) (scaled or not, R^2 and R^3) keeps the cut points on
    the coarse polygons, under unequal cuts and equal ones; the flat control leaves under unequal cuts only and the
    L^2 control under both (so that the measurement can tell)."""
    rng = np.random.default_rng(341)
    stays, flat_unequal, flat_equal, l2 = 0.0, np.inf, 0.0, np.inf
    for d in (2, 3):
        c = random_polygon(rng, 6, d)
        u = 0.4 * rng.normal(size=(6, d))
        for a, b in MEMBERS:
            for scale_invariant in (True, False):
                for cuts in (CUTS, EQUAL):
                    found = deviation(c, u, a, b, scale_invariant=scale_invariant, cuts=cuts, samples=6)
                    stays = largest(stays, found.position, found.momentum)
        flat_unequal = smallest(flat_unequal, deviation(c, u, 1.0, 1.0, flat=1.0, samples=6).position)
        flat_equal = largest(flat_equal, deviation(c, u, 1.0, 1.0, flat=1.0, cuts=EQUAL, samples=6).position)
        for cuts in (CUTS, EQUAL):
            l2 = smallest(l2, deviation(c, u, 1.0, 1.0, scale_invariant=False, l2=1.0, cuts=cuts, samples=6).position)
    ok = stays < 1e-9 and flat_unequal > 1e-5 and flat_equal < 1e-9 and l2 > 1e-5      # round-off against O(1e-4)
    return Check(stays, f"largest deviation of the cut points (and of the momentum at them) from the coarse "
                        f"polygons along geodesics of 3 members of G^(a,b), scaled or not, R^2 and R^3, unequal and "
                        f"equal cuts; controls: the flat term leaves by {flat_unequal:.1e} under unequal cuts "
                        f"({flat_equal:.0e} under equal ones), the L^2 term by {l2:.1e}",
                 "holds" if ok else "fails",
                 details={"flat_unequal": flat_unequal, "flat_equal": flat_equal, "l2": l2})


def check_elastic_open_geodesics():
    """Open planar polygons: the geodesic of G^(a,b) in the developed cones (curvelib.planar.elastic_open) is the one
    curvelib.shoot integrates from its initial velocity: it ends at the second polygon, at the exact distance's speed."""
    rng = np.random.default_rng(343)
    endpoint, speed = 0.0, 0.0
    for k in range(3):
        c0, c1 = random_open_polygon(rng, 7, 2), random_open_polygon(rng, 7, 2)
        for a, b in MEMBERS:
            for scale_invariant in (True, False):
                exact = elastic_open_geodesic(c0, c1, a=a, b=b, scale_invariant=scale_invariant)
                h = 1e-5
                P = exact.path([0.0, h, 2 * h])
                geo = shoot(P[0], (-3 * P[0] + 4 * P[1] - P[2]) / (2 * h), [0.0, 1.0], closed=False, a=a, b=b,
                            scale_invariant=scale_invariant, rtol=1e-12, atol=1e-14)
                scale = np.abs(np.diff(c1, axis=0)).max()
                endpoint = largest(endpoint, np.abs(np.diff(geo.c[-1], axis=0) - np.diff(c1, axis=0)).max() / scale)
                speed = largest(speed, abs(np.sqrt(geo.energy[0]) - exact.distance) / exact.distance)
    ok = endpoint < 1e-7 and speed < 1e-7
    return Check(endpoint, f"largest relative miss of the second polygon by the geodesic shot from the exact open "
                           f"geodesic's initial velocity (3 pairs, 3 members, scaled or not); its speed is the exact "
                           f"distance to {speed:.0e}",
                 "holds" if ok else "fails", details={"speed": speed})
