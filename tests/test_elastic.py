"""The elastic family G^{a,b} (curvelib.elastic): each formula against an independent computation.

The metric against its definition with an explicit normal frame (the plane: n = J v; R^3: two normals by
Gram-Schmidt), a = b against the paper's metric and the unscaled one; the momentum as the metric's covector; the
cometric as its inverse; the geodesic acceleration against the Euler-Lagrange equation of E = G(u, u) / 2 by
central differences and a pseudo-inverse of the dense Gram matrix; the energy along shoot.
"""

import numpy as np
import pytest

import curvelib as cl
from curvelib import elastic as el
from curvelib.verification import dense

CASES = [(closed, d, a, b) for closed in (True, False) for d in (2, 3) for a, b in ((0.5, 1.0), (2.0, 0.7))]


def polygon(rng, n, d, closed):
    return dense.random_polygon(rng, n, d) if closed else dense.random_open_polygon(rng, n, d)


def definition(c, h, k, a, b, closed, scale_invariant):
    r"""sum over the edges of ds (a^2 <D_s h, v><D_s k, v> + b^2 sum over normals <D_s h, n><D_s k, n>)."""
    e = np.diff(np.vstack([c, c[:1]]) if closed else c, axis=0)
    dh = np.diff(np.vstack([h, h[:1]]) if closed else h, axis=0)
    dk = np.diff(np.vstack([k, k[:1]]) if closed else k, axis=0)
    total = 0.0
    for ei, hi, ki in zip(e, dh, dk):
        ds = np.linalg.norm(ei)
        v = ei / ds
        if len(v) == 2:
            normals = [np.array([-v[1], v[0]])]
        else:                                   # two unit normals by Gram-Schmidt from the coordinate axes
            frame = [v]
            for axis in np.eye(3):
                x = axis - sum(np.dot(axis, f) * f for f in frame)
                if np.linalg.norm(x) > 0.3:
                    frame.append(x / np.linalg.norm(x))
            normals = frame[1:3]
        Dh, Dk = hi / ds, ki / ds
        total += ds * (a * a * np.dot(Dh, v) * np.dot(Dk, v) + b * b * sum(np.dot(Dh, m) * np.dot(Dk, m) for m in normals))
    return total / (np.linalg.norm(e, axis=1).sum() if scale_invariant else 1.0)


@pytest.mark.parametrize("closed, d, a, b", CASES)
@pytest.mark.parametrize("scale_invariant", [True, False])
def test_metric_momentum_and_cometric_against_their_definitions(rng, closed, d, a, b, scale_invariant):
    c = polygon(rng, 9, d, closed)
    h, k = rng.normal(size=(2, 9, d))
    options = dict(closed=closed, a=a, b=b, scale_invariant=scale_invariant)
    value = cl.metric(c, h, k, **options)
    assert value == pytest.approx(definition(c, h, k, a, b, closed, scale_invariant), rel=1e-12)
    assert value == pytest.approx(cl.metric(c, k, h, **options), rel=1e-13)
    alpha = cl.momentum(c, h, **options)
    assert np.sum(alpha * k) == pytest.approx(value, rel=1e-12)
    assert np.abs(alpha.sum(axis=0)).max() < 1e-12 * np.abs(alpha).max()
    back = cl.velocity(c, alpha, **options)                           # the cometric inverts the momentum
    section = h - dense.trapezoid_weights(9) @ h if not closed else h - h.mean(axis=0)
    np.testing.assert_allclose(back, section, atol=1e-11 * np.abs(h).max())
    assert cl.cometric(c, alpha, alpha, **options) == pytest.approx(cl.metric(c, h, h, **options), rel=1e-11)


@pytest.mark.parametrize("closed", [True, False])
@pytest.mark.parametrize("d", [2, 3])
def test_a_equal_b_is_the_papers_metric_and_the_unscaled_one(rng, closed, d):
    """a = b = 1 reproduces Theorem 3.5's metric and momentum, Theorem 4.8's acceleration (edge differences: the
    centroid conventions differ) and the unscaled metric's acceleration, to round-off; a = b = beta scales them."""
    c = polygon(rng, 11, d, closed)
    u, k = rng.normal(size=(2, 11, d))
    u = u - cl.centroid(u, closed=closed)
    for scale_invariant, plain, acceleration in (
            (True, cl.metric(c, u, k, closed=closed), cl.geodesic_acceleration(c, u, closed=closed)),
            (False, cl.unscaled.unscaled_metric(c, u, k, closed=closed), cl.unscaled.unscaled_geodesic_acceleration(c, u, closed=closed))):
        assert cl.metric(c, u, k, closed=closed, a=1.0, b=1.0, scale_invariant=scale_invariant) == pytest.approx(plain, rel=1e-13)
        assert cl.metric(c, u, k, closed=closed, a=1.7, b=1.7, scale_invariant=scale_invariant) == pytest.approx(
            1.7**2 * plain, rel=1e-13)
        family = cl.geodesic_acceleration(c, u, closed=closed, a=1.0, b=1.0, scale_invariant=scale_invariant)
        np.testing.assert_allclose(np.diff(family, axis=0), np.diff(acceleration, axis=0),
                                   atol=1e-13 * np.abs(acceleration).max())
    np.testing.assert_allclose(cl.momentum(c, u, closed=closed, a=1.0, b=1.0), cl.momentum(c, u, closed=closed),
                               atol=1e-14 * np.abs(cl.momentum(c, u, closed=closed)).max())


@pytest.mark.parametrize("closed, d, a, b", CASES)
@pytest.mark.parametrize("scale_invariant", [True, False])
def test_the_acceleration_is_the_euler_lagrange_equation(rng, closed, d, a, b, scale_invariant):
    """Against central differences of E = G(u, u) / 2 with the dense Gram matrix's pseudo-inverse (error ~1e-8 from
    the differences; a dropped term, e.g. the time derivative of the weights or the length's, is off by O(1))."""
    c = polygon(rng, 7, d, closed)
    u = rng.normal(size=(7, d))
    found = cl.geodesic_acceleration(c, u, closed=closed, a=a, b=b, scale_invariant=scale_invariant)
    reference = dense.elastic_euler_lagrange_acceleration(c, u, a, b, closed, scale_invariant)
    np.testing.assert_allclose(found, reference, atol=2e-7 * np.abs(reference).max())


@pytest.mark.parametrize("closed", [True, False])
def test_energy_is_conserved_along_shoot(rng, closed):
    c = polygon(rng, 10, 3, closed)
    u = 0.3 * rng.normal(size=(10, 3))
    for scale_invariant in (True, False):
        geo = cl.shoot(c, u, np.linspace(0, 1, 5), closed=closed, a=0.6, b=1.4, scale_invariant=scale_invariant,
                       rtol=1e-11, atol=1e-13)
        assert geo.success
        assert np.ptp(geo.energy) < 1e-8 * geo.energy[0]
        assert geo.energy[0] == pytest.approx(
            cl.metric(c, u, u, closed=closed, a=0.6, b=1.4, scale_invariant=scale_invariant), rel=1e-12)


def test_bad_parameters_are_refused(rng):
    c = polygon(rng, 6, 2, True)
    with pytest.raises(ValueError, match="both a and b"):
        cl.metric(c, c, c, a=1.0)
    with pytest.raises(ValueError, match="a"):
        cl.metric(c, c, c, a=-1.0, b=1.0)
    with pytest.raises(ValueError, match="b"):
        cl.shoot(c, c, [0, 1], a=1.0, b=np.nan)
    with pytest.raises(TypeError, match="scale_invariant"):
        cl.momentum(c, c, scale_invariant="yes")
    assert el.family(None, None, True) is None and el.family(None, None, False) == (1.0, 1.0)


def test_the_total_geodesy_controls_solve_their_own_equations(rng):
    """The two negative controls of curvelib.verification.total_geodesy are geodesics of their metrics: the flat term
    through curvelib.elastic and the L^2 term through its own banded equation, both against central differences of
    their energies (so that their leaving the polygons is the metric's doing, not a wrong equation)."""
    from curvelib.elastic import elastic_metric_value
    from curvelib.verification import total_geodesy as tg

    c = dense.random_polygon(rng, 6, 2, mean_zero=False)
    u = rng.normal(size=(6, 2))
    flat = cl.elastic.elastic_acceleration(c, u, 0.8, 1.2, True, True, 0.7)
    np.testing.assert_allclose(flat, dense.elastic_euler_lagrange_acceleration(c, u, 0.8, 1.2, True, True, 0.7),
                               atol=2e-7 * np.abs(flat).max())

    def with_l2(x, h, k):
        ell = np.linalg.norm(np.roll(x, -1, axis=0) - x, axis=1)
        return elastic_metric_value(x, h, k, 0.8, 1.2, True, False) + 0.5 * float(
            h.ravel() @ np.kron(tg._mass(ell, True, len(x)), np.eye(2)) @ k.ravel())

    l2 = tg._l2_acceleration(c, u, 0.8, 1.2, True, 0.5)
    reference = dense.lagrangian_acceleration(with_l2, c, u, True)
    np.testing.assert_allclose(l2 - l2.mean(axis=0), reference, atol=2e-7 * np.abs(reference).max())


@pytest.mark.parametrize("d", [2, 3])
def test_polygons_stay_polygons_for_every_member_and_the_controls_leave(rng, d):
    """The total-geodesy experiment (curvelib.verification.total_geodesy): every (a, b), scaled or not, stays on the
    coarse polygons to round-off under unequal cuts; the flat control leaves under unequal cuts and stays under equal
    ones; the L^2 control leaves under both."""
    from curvelib.verification import total_geodesy as tg

    k = 6
    c = dense.random_polygon(rng, k, d)
    u = 0.4 * rng.normal(size=(k, d))
    for a, b in ((1.0, 1.0), (0.5, 1.0), (2.0, 0.7)):
        for scale_invariant in (True, False):
            found = tg.deviation(c, u, a, b, scale_invariant=scale_invariant, samples=6)
            assert found.position < 1e-10 and found.momentum < 1e-9, (a, b, scale_invariant, found)
    assert tg.deviation(c, u, 1.0, 1.0, flat=1.0, samples=6).position > 1e-5
    assert tg.deviation(c, u, 1.0, 1.0, flat=1.0, cuts=tg.EQUAL, samples=6).position < 1e-10
    for cuts in (tg.CUTS, tg.EQUAL):
        assert tg.deviation(c, u, 1.0, 1.0, scale_invariant=False, l2=1.0, cuts=cuts, samples=6).position > 1e-5


@pytest.mark.parametrize("closed", [True, False])
@pytest.mark.parametrize("d", [2, 3])
def test_the_compiled_acceleration_is_its_numpy_reference(rng, closed, d):
    """curvelib._compiled_elastic (inverse weights in closed form) against curvelib.elastic's numpy reference (d x d
    matrices inverted by numpy), with and without the scale factor and the flat control's term."""
    c = polygon(rng, 9, d, closed)
    u = rng.normal(size=(9, d))
    for scale_invariant in (True, False):
        for flat in (0.0, 0.7):
            compiled = el.elastic_acceleration(c, u, 0.6, 1.3, closed, scale_invariant, flat)
            reference = el.elastic_acceleration_reference(c, u, 0.6, 1.3, closed, scale_invariant, flat)
            np.testing.assert_allclose(compiled, reference, atol=1e-13 * np.abs(reference).max())


def test_exact_open_geodesics_are_the_shot_ones(rng):
    """curvelib.planar.elastic_open_geodesic (flat cones) against curvelib.shoot of the same member: the geodesic shot
    from the exact path's initial velocity (one-sided differences) ends at the second polygon and its speed is the
    exact distance; a = b is Section 7's open-curve distance."""
    from curvelib.planar import elastic_open_geodesic

    c0, c1 = dense.random_open_polygon(rng, 8, 2), dense.random_open_polygon(rng, 8, 2)
    for scale_invariant in (True, False):
        plain = cl.distance(c0, c1, closed=False, scale_invariant=scale_invariant)
        assert elastic_open_geodesic(c0, c1, a=1.0, b=1.0, scale_invariant=scale_invariant).distance == pytest.approx(
            plain, rel=1e-13)
        for a, b in ((0.5, 1.0), (2.0, 0.7), (1.0, 1.5)):
            exact = elastic_open_geodesic(c0, c1, a=a, b=b, scale_invariant=scale_invariant)
            assert exact.status == "converged"
            h = 1e-5
            P = exact.path([0.0, h, 2 * h])
            u0 = (-3 * P[0] + 4 * P[1] - P[2]) / (2 * h)
            geo = cl.shoot(P[0], u0, [0.0, 1.0], closed=False, a=a, b=b, scale_invariant=scale_invariant,
                           rtol=1e-12, atol=1e-14)
            np.testing.assert_allclose(np.diff(geo.c[-1], axis=0), np.diff(c1, axis=0), atol=1e-8)
            assert np.sqrt(geo.energy[0]) == pytest.approx(exact.distance, rel=1e-8)
            ends = exact.path([0.0, 1.0])
            np.testing.assert_allclose(np.diff(ends[1], axis=0), np.diff(c1, axis=0), atol=1e-13)


def test_an_open_geodesic_through_a_collapsed_edge_says_so():
    """b > 2a: a cone of angle more than 2 pi, where an edge turned by nearly pi is reached through the apex."""
    from curvelib.planar import elastic_open_geodesic

    c0 = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.1]])
    c1 = np.array([[0.0, 0.0], [-1.0, 0.05], [0.0, 0.1]])
    assert elastic_open_geodesic(c0, c1, a=1.0, b=1.0).status == "converged"
    assert elastic_open_geodesic(c0, c1, a=0.5, b=2.0).status == "collapse"
    with pytest.raises(ValueError, match="one shape"):
        elastic_open_geodesic(c0, c1[:2], a=1.0, b=1.0)
