r"""Initial conditions of the paper's examples and figures, and subdivision of polygons.

- :func:`self_intersection`: the closed-form geodesic of Example 4.9
  (Figure 1).
- :func:`self_intersection_8`: the 8-point initial condition of Figure 2 and Figure 4, which the paper does not print (see
  the docstring for the documented choice).
- :func:`subdivide`: cut every edge into ``k`` equal pieces.  By total geodesy
  (Theorem 4.1) the geodesic from a subdivided initial condition is the
  subdivided geodesic.
"""

from __future__ import annotations

import numpy as np

from ._validation import as_count, as_real_array, as_real_scalar, check_closed, check_finite

__all__ = ["self_intersection", "self_intersection_8", "subdivide", "peanut", "equilateral_polygon", "bean",
           "bean_velocity", "spiral_arc", "spiral_arc_velocity", "piecewise_linear_curve", "three_lobes", "two_samplings"]


def self_intersection(t):
    r"""The 4-point geodesic of Example 4.9 and its velocity at time ``t``.

    .. math::

        c^1 = -c^3 &= (\sin t, 0), \\
        c^2 = -c^4 &= (0, \cos t).

    Its acceleration is :math:`c_{tt} = -c`.  It self-intersects at the multiples of
    :math:`\pi/2` and has winding number :math:`\operatorname{sgn}\sin 2t` otherwise.

    Parameters
    ----------
    t : float or array_like, shape (T,)

    Returns
    -------
    c, c_t : ndarray, shape (4, 2), or (T, 4, 2) for an array of times
    """
    t = as_real_array(t, "t")
    check_finite(t, "t")
    s, co = np.sin(t), np.cos(t)
    z = np.zeros_like(t)
    c = np.stack([np.stack([s, z], -1), np.stack([z, co], -1), np.stack([-s, z], -1), np.stack([z, -co], -1)], -2)
    ct = np.stack([np.stack([co, z], -1), np.stack([z, -s], -1), np.stack([-co, z], -1), np.stack([z, s], -1)], -2)
    return c, ct


def self_intersection_8(t0: float = np.pi / 4):
    r"""The 8-point initial condition used for Figure 2 and Figure 4.

    The paper does not print it.  Documented choice: the 4-point example at time ``t0``
    (default :math:`\pi/4`, where the curve is a square and all landmarks are distinct,
    as LDDMM requires), subdivided by edge midpoints, positions and velocities alike.

    Returns
    -------
    c0, u0 : ndarray, shape (8, 2)
    """
    c, ct = self_intersection(as_real_scalar(t0, "t0"))
    return subdivide(c, 2), subdivide(ct, 2)


def subdivide(c, k: int, *, closed: bool = True):
    r"""Cut every edge of a polygon into ``k`` equal pieces.

    Vertex ``i * k + j`` of the result is :math:`c^i + \frac jk (c^{i+1} - c^i)`,
    ``j = 0, ..., k - 1``: the same piecewise linear function on a grid ``k`` times
    finer.  Linear in ``c``, so it applies to velocities as well as positions, and it
    preserves vertex means (both are the exact :math:`d\theta`-integral).

    Parameters
    ----------
    c : array_like, shape (..., n, d)
        Vertex arrays; leading axes (e.g. time) are kept.
    k : int
        Number of pieces per edge, ``k >= 1``; ``k = 2`` inserts the midpoints.
    closed : bool
        ``False``: an open polygon (Remark 4.4) with ``n - 1`` edges; the last vertex is kept, and
        the trapezoid-weighted centroid (the :math:`d\theta`-integral) is preserved.

    Returns
    -------
    ndarray, shape (..., n * k, d), or (..., (n - 1) * k + 1, d) if open

    Examples
    --------
    >>> import curvelib as cl
    >>> cl.subdivide([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]], 2)
    array([[0., 0.],
           [1., 0.],
           [2., 0.],
           [2., 1.],
           [2., 2.],
           [1., 1.]])
    """
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)):
        raise TypeError(f"k must be an integer, got {k!r}")
    if k < 1:
        raise ValueError(f"k must be >= 1, got {k}")
    closed = check_closed(closed)
    c = as_real_array(c, "c")
    if c.ndim < 2 or c.shape[-2] < (1 if closed else 2) or c.shape[-1] < 1:
        raise ValueError(f"c must have shape (..., n, d) with n >= {1 if closed else 2} and d >= 1, got {c.shape}")
    check_finite(c, "c")
    nxt = np.roll(c, -1, axis=-2)
    s = np.arange(k) / k
    pieces = c[..., :, None, :] + s[:, None] * (nxt - c)[..., :, None, :]
    sub = pieces.reshape(*c.shape[:-2], c.shape[-2] * k, c.shape[-1])
    if closed:
        return sub
    # the pieces of the (absent) closing edge are dropped; the last vertex closes the list
    return np.concatenate([sub[..., :-k, :], c[..., -1:, :]], axis=-2)


def peanut(theta, pinch=0.85):
    r"""A smooth closed curve with a neck: :math:`(2\cos\theta,\ \sin\theta\,(1 - p\sin^2\theta))`.

    For ``pinch`` :math:`p` close to 1 the points at :math:`\theta=\pi/2` and
    :math:`3\pi/2` are close in space (distance :math:`2(1-p)`) but half the curve apart
    along it: the landmark of Figure 3.  ``pinch = 0`` is an ellipse.

    Returns an array of shape ``(len(theta), 2)``.
    """
    theta = as_real_array(theta, "theta")
    s = np.sin(theta)
    return np.stack([2 * np.cos(theta), s * (1 - pinch * s**2)], axis=-1)


def equilateral_polygon(points, n: int, edge_length=None, start: int = 0):
    r"""Inscribe a closed polygon with ``n`` equal edges in a densely sampled closed curve.

    Walks along the polyline ``points`` (shape ``(N, d)``, closed, ``N >> n``) from
    ``points[start]`` in steps of equal chord length ``h``, with ``h`` found by Brent's
    method so that the ``n``-th step lands back on the start.  All ``n`` edges of the
    result have length ``h`` to ~1e-12 relative; the polygon is then scaled so that they
    have length ``edge_length`` (if given).  Since the :math:`H^1` cometric depends only on
    edge lengths (Lemma 6.3), all such polygons share the same :math:`K(q)`.

    Returns
    -------
    ndarray, shape (n, d)
    """
    from scipy.optimize import brentq

    P = np.roll(as_real_array(points, "points"), -start, axis=0)
    N = len(P)
    if n < 3 or N < 4 * n:
        raise ValueError(f"need n >= 3 and at least 4 n curve points, got n = {n}, {N} points")
    seg = np.roll(P, -1, axis=0) - P
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(seg, axis=1))])
    total = arc[-1]
    P2 = np.vstack([P, P, P[:1]])  # walk past the end at most once
    arc2 = np.concatenate([arc[:-1], total + arc])

    def walk(h):
        x, idx, s = P2[0], 0, 0.0
        verts = [x]
        for _ in range(n):
            dist = np.linalg.norm(P2[idx + 1:] - x, axis=1)
            j = idx + 1 + int(np.argmax(dist >= h))
            a, b = P2[j - 1], P2[j]
            e, f = b - a, a - x
            # |f + tau e| = h, the root in [0, 1]
            A, B, C = e @ e, 2 * (e @ f), f @ f - h * h
            tau = (-B + np.sqrt(max(B * B - 4 * A * C, 0.0))) / (2 * A)
            x = a + tau * e
            idx, s = j - 1, arc2[j - 1] + tau * np.sqrt(A)
            verts.append(x)
        return np.array(verts), s

    h = brentq(lambda h: walk(h)[1] - total, 0.3 * total / n, total / n, xtol=1e-15 * total, rtol=1e-15, maxiter=200)
    verts = walk(h)[0][:-1]
    if edge_length is not None:
        verts = verts * (float(edge_length) / h)
    return verts


def bean(theta):
    r"""A smooth non-convex simple closed curve :math:`(\cos\theta + 0.35\cos 2\theta,\ \sin\theta + 0.25\sin 2\theta)`.

    With :func:`bean_velocity` it is the first initial condition of the convergence study
    (Remark 4.10).  Shape ``(len(theta), 2)``.
    """
    theta = as_real_array(theta, "theta")
    return np.stack([np.cos(theta) + 0.35 * np.cos(2 * theta), np.sin(theta) + 0.25 * np.sin(2 * theta)], -1)


def bean_velocity(theta):
    r"""A smooth velocity that changes the bean a lot by t = 1.

    :math:`(0.5\sin 3\theta + 0.3\cos\theta,\ -0.6\cos 2\theta + 0.2\sin\theta)`.
    """
    theta = as_real_array(theta, "theta")
    return np.stack([0.5 * np.sin(3 * theta) + 0.3 * np.cos(theta), -0.6 * np.cos(2 * theta) + 0.2 * np.sin(theta)], -1)


def three_lobes(s):
    r"""A smooth closed curve with three lobes at parameters ``s`` in ``[0, 1)`` (period 1): radius
    :math:`1 + 0.25\cos 3\theta + 0.1\sin(2\theta + 1)` at the angle :math:`\theta = 2\pi s`.  Shape ``(len(s), 2)``."""
    theta = 2 * np.pi * as_real_array(s, "s")
    r = 1 + 0.25 * np.cos(3 * theta) + 0.1 * np.sin(2 * theta + 1)
    return np.stack([r * np.cos(theta), r * np.sin(theta)], -1)


def two_samplings(n: int):
    r"""Two samplings of :func:`three_lobes` with ``n`` vertices each (Remark 2.6: one curve, two parametrizations):
    at the equally spaced parameters :math:`s_k = k/n` and at the warped ones
    :math:`s_k + 0.08\sin 2\pi s_k + 0.03\sin 4\pi s_k` (an orientation-preserving diffeomorphism of the
    circle), so that the second one's points crowd where the first one's are sparse.  Returns two ``(n, 2)`` arrays."""
    n = as_count(n, "n", 3)
    s = np.arange(n) / n
    return three_lobes(s), three_lobes(s + 0.08 * np.sin(2 * np.pi * s) + 0.03 * np.sin(4 * np.pi * s))


def spiral_arc(theta):
    r"""A smooth open arc on :math:`[0, 2\pi]`: :math:`(\cos 0.9\theta + 0.1\theta,\ 0.8\sin 0.9\theta)`.

    With :func:`spiral_arc_velocity` the initial condition of the open convergence study and of the
    open check of Theorem 2.8 (Remark 4.4).  Shape ``(len(theta), 2)``.
    """
    theta = as_real_array(theta, "theta")
    return np.stack([np.cos(0.9 * theta) + 0.1 * theta, 0.8 * np.sin(0.9 * theta)], -1)


def spiral_arc_velocity(theta):
    r"""A smooth velocity for :func:`spiral_arc`: :math:`(0.3\sin 2\theta,\ 0.2\cos\theta + 0.1\theta)`."""
    theta = as_real_array(theta, "theta")
    return np.stack([0.3 * np.sin(2 * theta), 0.2 * np.cos(theta) + 0.1 * theta], -1)


def piecewise_linear_curve(m: int, corner_index, corners):
    r"""A polygon with corners ``corners`` (shape ``(K, d)``) at fine-grid indices ``corner_index``, sampled on ``m`` points.

    Between two corners the curve is linear in :math:`\theta`; the result (shape ``(m, d)``)
    is the same Lipschitz curve written on the grid :math:`2\pi j/m`.  With corners at
    indices that no coarse grid contains, it is Lipschitz but not :math:`W^{2,\infty}` for
    every coarse discretization.
    """
    corners = as_real_array(corners, "corners")
    idx = np.asarray(corner_index, dtype=int)
    if idx.ndim != 1 or len(idx) != len(corners) or np.any(np.diff(idx) <= 0) or idx[0] < 0 or idx[-1] >= m:
        raise ValueError("corner_index must be strictly increasing indices in [0, m), one per corner")
    out = np.empty((m, corners.shape[1]))
    K = len(idx)
    for a in range(K):
        stop = idx[a + 1] if a + 1 < K else idx[0] + m
        j = np.arange(idx[a], stop)
        s = (j - idx[a]) / (stop - idx[a])
        out[j % m] = corners[a] + s[:, None] * (corners[(a + 1) % K] - corners[a])
    return out
