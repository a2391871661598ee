"""Theorem 4.8: the acceleration against the Euler-Lagrange equation; shoot and its conservation laws."""

import warnings

import numpy as np
import pytest
from support import dense_momentum_matrix, random_polygon, time_derivative

import curvelib as cl
from curvelib.verification.dense import euler_lagrange_acceleration


@pytest.mark.parametrize("n,d", [(3, 2), (6, 2), (5, 3), (10, 3)])
def test_acceleration_is_euler_lagrange(rng, n, d):
    c = random_polygon(rng, n, d)
    u = cl.pi_1(rng.normal(size=(n, d)))
    a = cl.geodesic_acceleration(c, u)
    ref = euler_lagrange_acceleration(c, u)
    np.testing.assert_allclose(a, ref, atol=1e-7 * np.abs(ref).max())
    np.testing.assert_allclose(a.mean(axis=0), 0, atol=1e-12)


@pytest.mark.parametrize("closed", [True, False])
def test_the_compiled_kernel_agrees_in_every_layout_and_its_complex_step_is_the_derivative(rng, closed):
    """One source, three uses: the public call (transposed views of (n, d) arrays) and shoot's coordinate-major
    buffers give the same numbers; the complex specialisation (shooting's complex-step derivatives) is analytic:
    Im a(c + i h dc, u + i h du) / h is the central difference of the real kernel in that direction."""
    from curvelib.geodesic import AccelerationKernel

    for n, d in ((4, 2), (9, 2), (7, 3)):
        c, u, dc, du = random_polygon(rng, n, d), *rng.normal(size=(3, n, d))
        c, u, dc, du = (x - cl.centroid(x, closed=closed) for x in (c, u, dc, du))
        public = cl.geodesic_acceleration(c, u, closed=closed)
        inside = AccelerationKernel(d, n, closed)(np.ascontiguousarray(c.T), np.ascontiguousarray(u.T))[0]
        np.testing.assert_array_equal(public, inside.T)
        h, step = 1e-20, 1e-5
        complex_kernel = AccelerationKernel(d, n, closed, dtype=complex)
        derivative = complex_kernel(np.ascontiguousarray((c + 1j * h * dc).T),
                                    np.ascontiguousarray((u + 1j * h * du).T))[0].imag.T / h
        central = (cl.geodesic_acceleration(c + step * dc, u + step * du, closed=closed)
                   - cl.geodesic_acceleration(c - step * dc, u - step * du, closed=closed)) / (2 * step)
        np.testing.assert_allclose(derivative, central, rtol=0, atol=1e-7 * np.abs(central).max())


def test_acceleration_requires_mean_zero(rng):
    c = random_polygon(rng, 5, 2)
    u = cl.pi_1(rng.normal(size=(5, 2)))
    with pytest.raises(ValueError, match="c must have zero mean"):
        cl.geodesic_acceleration(c + 1.0, u)
    with pytest.raises(ValueError, match="u must have zero mean"):
        cl.geodesic_acceleration(c, u + 1.0)


def test_acceleration_vanishes_without_velocity(rng):
    c = random_polygon(rng, 7, 3)
    np.testing.assert_array_equal(cl.geodesic_acceleration(c, np.zeros_like(c)), 0.0)


@pytest.fixture(params=[2, 3])
def geodesic(request, rng):
    d = request.param
    c0 = random_polygon(rng, 9, d)
    u0 = 0.5 * cl.pi_1(rng.normal(size=(9, d)))
    t = np.linspace(0, 1.0, 201)
    return cl.shoot(c0, u0, t), c0, u0


def test_shoot_completes_and_shapes(geodesic):
    res, c0, _ = geodesic
    assert res.status == "completed" and res.success
    assert res.c.shape == (201,) + c0.shape == res.u.shape
    assert res.t.shape == (201,) and res.energy.shape == (201,)
    assert res.nfev > 0 and res.t_stop == res.t[-1]
    np.testing.assert_allclose(res.c.mean(axis=1), 0, atol=1e-12)


def test_shoot_is_a_solution(geodesic):
    """c_t = u and u_t = Gamma(u, u) along the output, checked by finite differences in time."""
    res, _, _ = geodesic
    dt = res.t[1] - res.t[0]
    # 4th-order differences at dt = 0.005: truncation error ~1e-9 relative, far below a wrong term's effect
    np.testing.assert_allclose(time_derivative(res.c, dt), res.u[2:-2], atol=1e-7 * np.abs(res.u).max())
    acc = np.array([cl.geodesic_acceleration(c, u) for c, u in zip(res.c[2:-2], res.u[2:-2])])
    np.testing.assert_allclose(time_derivative(res.u, dt), acc, atol=1e-7 * np.abs(acc).max())


def test_shoot_conservation_laws(geodesic):
    res, _, _ = geodesic
    E = res.energy
    np.testing.assert_allclose(E, E[0], rtol=1e-9)
    # the energy reported, against u^T M u with M the dense momentum matrix from the definition
    dense = [np.sum(u * (dense_momentum_matrix(c) @ u)) for c, u in zip(res.c[::50], res.u[::50])]
    np.testing.assert_allclose(E[::50], dense, rtol=1e-12)
    L = cl.angular_momentum(res.c, res.u)
    np.testing.assert_allclose(L - L[0], 0, atol=1e-9 * np.abs(L).max())
    np.testing.assert_allclose(cl.linear_momentum(res.c, res.u), 0, atol=1e-12)
    S = cl.scaling_momentum(res.c, res.u)
    np.testing.assert_allclose(S, S[0], atol=1e-9 * max(abs(S[0]), np.sqrt(E[0])))
    # scaling momentum = d/dt log length, and it is constant: log length is affine in t.
    log_len = np.log([cl.curve_length(c) for c in res.c])
    np.testing.assert_allclose(log_len, log_len[0] + S[0] * (res.t - res.t[0]), atol=1e-8)


def test_angular_momentum_is_the_pairing_with_the_rotation():
    """For u = J c (the counter-clockwise rotation) the (0, 1) entry is +G_c(u, u): c ^ alpha, not alpha ^ c."""
    c = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    u = c @ np.array([[0.0, -1.0], [1.0, 0.0]]).T
    L = cl.angular_momentum(c, u)
    assert L[0, 1] == pytest.approx(cl.metric(c, u, u), rel=1e-14) and cl.metric(c, u, u) > 0
    np.testing.assert_allclose(L, -L.T)


def test_shoot_removes_means_and_reports_them(rng):
    c0 = random_polygon(rng, 6, 2)
    u0 = cl.pi_1(rng.normal(size=(6, 2)))
    t = np.linspace(0, 0.5, 5)
    ref = cl.shoot(c0, u0, t)
    moved = cl.shoot(c0 + [3.0, -2.0], u0 + [1.0, 1.0], t)
    np.testing.assert_allclose(moved.c, ref.c, atol=1e-12)
    np.testing.assert_allclose(moved.centroid, [3.0, -2.0])
    np.testing.assert_allclose(moved.drift, [1.0, 1.0])


def test_shoot_single_time(rng):
    c0 = random_polygon(rng, 5, 2)
    res = cl.shoot(c0, np.zeros_like(c0), [0.0])
    assert res.status == "completed" and res.c.shape == (1, 5, 2)


def test_shoot_reports_edge_collapse_without_nans():
    c0 = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    u0 = np.zeros_like(c0)
    u0[0], u0[1] = [1.0, 0.0], [-1.0, 0.0]  # squeeze edge 0
    res = cl.shoot(c0, u0, np.linspace(0, 3, 31))
    assert res.status == "edge_collapse" and not res.success
    assert "collapsed" in res.message
    assert 0 < res.t_stop < 3 and res.t[-1] <= res.t_stop
    assert np.all(np.isfinite(res.c)) and np.all(np.isfinite(res.u))
    ell = cl.edge_lengths(res.c[-1])
    assert ell.argmin() == 0


def test_shoot_is_time_reversible(rng):
    c0 = random_polygon(rng, 8, 2)
    u0 = cl.pi_1(rng.normal(size=(8, 2)))
    fwd = cl.shoot(c0, u0, [0.0, 0.7])
    back = cl.shoot(fwd.c[-1], -fwd.u[-1], [0.0, 0.7])
    np.testing.assert_allclose(back.c[-1], c0 - c0.mean(axis=0), atol=1e-9)


@pytest.mark.parametrize("scale", [1e-300, 1e-150, 1e150, 1e300])
def test_shoot_at_extreme_scales_is_the_scaled_geodesic(rng, scale):
    """G is scale-invariant: the geodesic from (s c0, s u0) is s times the one from (c0, u0), for any finite s."""
    c0 = random_polygon(rng, 7, 2)
    u0 = 0.5 * cl.pi_1(rng.normal(size=(7, 2)))
    t = np.linspace(0, 0.8, 5)
    ref = cl.shoot(c0, u0, t)
    with warnings.catch_warnings():
        warnings.simplefilter("error")             # no overflow or underflow warnings
        big = cl.shoot(scale * c0, scale * u0, t)
    assert big.status == "completed"
    np.testing.assert_allclose(big.c / scale, ref.c, atol=1e-12)
    np.testing.assert_allclose(big.u / scale, ref.u, atol=1e-12)
    np.testing.assert_allclose(big.energy, ref.energy, rtol=1e-9)   # both drift by ~1e-11 along the path


def test_shoot_with_a_huge_velocity_is_the_reparametrized_geodesic(rng):
    """Geodesics are invariant under affine changes of time: speed mu on [0, T] is speed 1 on [0, mu T]."""
    c0 = random_polygon(rng, 6, 2)
    u0 = 0.5 * cl.pi_1(rng.normal(size=(6, 2)))
    t = np.linspace(0, 0.6, 4)
    ref = cl.shoot(c0, u0, t)
    fast = cl.shoot(c0, 2.0**400 * u0, t / 2.0**400)
    assert fast.status == "completed"
    np.testing.assert_allclose(fast.c, ref.c, atol=1e-11)
    np.testing.assert_allclose(fast.t, ref.t / 2.0**400)


def test_solver_budget_stops_a_runaway_geodesic():
    """A velocity of 1e200 on [0, 1] needs astronomically many steps: the budget stops it, with a message."""
    c0, u0 = cl.self_intersection(0.3)
    res = cl.shoot(c0, 1e200 * u0, [0.0, 1.0], max_nfev=2000)
    assert res.status == "solver_failure" and not res.success
    assert "max_nfev" in res.message and "shorter time span" in res.message
    assert res.nfev <= 2000 + 20 and 0 < res.t_stop < 1
    assert np.all(np.isfinite(res.c)) and np.all(np.isfinite(res.u))


@pytest.mark.parametrize("fn, args", [(cl.shoot, "geodesic"), (cl.shoot_hamiltonian, "hamiltonian"),
                                      (cl.lddmm_shoot, "lddmm")])
def test_unknown_keywords_are_a_type_error(fn, args):
    c0, u0 = cl.self_intersection_8()
    with pytest.raises(TypeError, match="unexpected keyword argument.*'clsoed'"):
        fn(c0, u0, [0.0, 1.0], clsoed=False)
    with pytest.raises(ValueError, match="max_nfev must be a positive integer"):
        fn(c0, u0, [0.0, 1.0], max_nfev=0)


def test_collapse_message_quotes_the_callers_time():
    """shoot integrates in a normalised time (velocity 0.7 -> scale 0.5); its messages use the caller's time."""
    c0 = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    u0 = np.zeros_like(c0)
    u0[0], u0[1] = [0.7, 0.0], [-0.7, 0.0]
    res = cl.shoot(c0, u0, np.linspace(0, 3, 31))
    assert res.status == "edge_collapse"
    assert f"t = {res.t_stop:.6g}" in res.message, (res.t_stop, res.message)
