r"""The geodesic distance of planar polygons, exactly, with every quotient (Section 7 and Remarks 4.3, 4.4).

In the coordinates of the lift, :math:`r` (with :math:`r^2 = 2\ell_c`) and a unit vector ``y``,
:math:`G = 4(\delta\log r)^2 + 4|\delta y|^2`, so the distance of two polygons is

.. math:: d(c_1, c_2) = \sqrt{4\log^2(r_2/r_1) + 4\alpha^2},

where :math:`\alpha` is the distance of :math:`y_1, y_2` on the sphere of lifts (open curves, the
angle :math:`\varphi`), on the Stiefel manifold (closed curves, :math:`\alpha = d_{St}(Y_1, Y_2)/\sqrt2`)
or on the oriented Grassmannian (closed curves modulo rotations, :math:`\alpha = d_{Gr}/\sqrt2`),
minimised over the sign patterns of the second lift.  Modulo scaling the radial term drops
(:math:`d = 2\alpha`, the target scaled to the length of ``c1``).  Without the :math:`1/\ell_c` factor
the metric :math:`2|\delta x|^2` is the flat cone over the same spaces:
:math:`d^2 = 2(r_1^2 + r_2^2 - 2r_1r_2\cos\min(\alpha, \pi))`.  Modulo the starting point, every
cyclic relabelling of ``c2`` is tried, all at once (the sign sweeps of all shifts are one array
computation).

The number needs no path: :func:`planar_distance` returns it with the initial velocity, the signs,
rotation, scale and shift it chose, and :meth:`PlanarDistance.path` builds the geodesic on request.

Which optimum is proven:

- open curves: the best sign of each edge is explicit (:math:`\operatorname{Re}\langle x_1^i, s_ix_2^i\rangle \ge 0`),
  and modulo rotations the sweep's candidates contain the optimum (it maximises
  :math:`|\sum_i s_iz_i|` over signs and rotations jointly): exact;
- closed curves, ``sign_search="exhaustive"``: every pattern, pruned by lower bounds that hold
  for every pattern (the chordal distance and the Grassmann distance bound the Stiefel
  distance from below): exact;
- closed curves, ``"sweep"``: the sweep's :math:`2n` candidates (and, without the rotation quotient,
  a descent by single sign flips from the four best, screened by the derivative of the distance
  with respect to :math:`M`): not proven optimal; the book's chapter "Distances between shapes"
  measures how often it finds the exhaustive optimum.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import _kernels as kern
from .._compiled import open_lift_distance, sweep_alignment
from .._validation import as_polygon_pair, check_bool, edges_are_clean, is_plain_planar
from ..rotations import rotation_matrix
from .geodesic import exact_planar_geodesic
from .grassmann import grassmann_log, lift_angles, oriented_angles
from .lift import checked_edges, complex_edges, frame_of_unit_lift, unit_lift, unit_lift_of_frame, velocity_from_frame, velocity_from_lift
from .signs import Sweep, all_patterns, edge_products, rotation_phases
from .sphere import sphere_log
from .stiefel import NearbyLogs, descend_flips, frame_logs, stiefel_exp, stiefel_log

__all__ = ["planar_distance", "PlanarDistance", "EXHAUSTIVE_UP_TO", "distances_to", "grassmann_alignment", "align_lifts",
           "has_exact_form"]

#: ``sign_search="auto"`` searches every sign pattern up to this many edges (closed curves).
EXHAUSTIVE_UP_TO = 12


@dataclass
class PlanarDistance:
    r"""The distance of two planar polygons and what the quotients chose, from :func:`planar_distance`.

    Attributes
    ----------
    distance : float
        ``nan`` if ``status`` is ``"not_converged"``.
    status : str
        ``"converged"``; ``"collapse"`` (the distance is an infimum over paths of polygons: the
        shortest path passes through a polygon with a collapsed edge, or through the point curve);
        ``"not_converged"`` (the Stiefel logarithm found no geodesic; ``message`` says why).
    message : str
    space : str
        ``"sphere"``, ``"stiefel"`` or ``"grassmann"`` (the space of ``y``), prefixed by ``"cone over "``
        for the metric without :math:`1/\ell_c`.
    sign_search : str
        ``"explicit"`` (open curves), ``"exhaustive"`` or ``"sweep"``.
    signs : ndarray, shape (edges,)
        The signs of the second lift.
    shift, rotation, scale :
        The target is ``scale * np.roll(c2, -shift, axis=0) @ rotation.T`` (centred): vertex ``i`` of
        ``c1`` corresponds to vertex ``i + shift`` of ``c2``.
    u0 : ndarray, shape (n, 2)
        The initial velocity at ``c1`` of the geodesic to the target (computed on first access).
    target : ndarray, shape (n, 2)
        The end of that geodesic (computed on first access).
    """

    distance: float
    status: str
    message: str
    space: str
    sign_search: str
    signs: np.ndarray
    shift: int
    rotation: np.ndarray
    scale: float
    c1: np.ndarray
    c2: np.ndarray
    closed: bool
    scale_invariant: bool
    _velocity: object = field(default=None, repr=False)
    _cache: dict = field(default_factory=dict, repr=False)

    @property
    def success(self) -> bool:
        return self.status == "converged"

    def _solved(self):
        if not self._cache:
            self._cache["u0"], self._cache["frames"] = self._velocity()
        return self._cache

    @property
    def u0(self) -> np.ndarray:
        return self._solved()["u0"]

    @property
    def frame_geodesic(self):
        """The geodesic of frames (closed curves; ``None`` for open ones), a :class:`curvelib.planar.StiefelGeodesic`."""
        return self._solved()["frames"]

    @property
    def target(self) -> np.ndarray:
        target = self.scale * np.roll(self.c2, -self.shift, axis=0) @ self.rotation.T
        return target - kern.centroid(target, self.closed)

    def path(self, t):
        """The geodesic at times ``t`` (:func:`curvelib.exact_planar_geodesic` from ``(c1, u0)``)."""
        return exact_planar_geodesic(self.c1, self.u0, t, closed=self.closed, scale_invariant=self.scale_invariant)

    def collapse_time(self, tol: float = 1e-8):
        """The first time in [0, 1] at which an edge of the geodesic is below ``tol`` x the length, or ``None``.

        Decided from the formula: never for open curves (the sign choice keeps every edge away from
        zero), by the certified bound of :meth:`curvelib.planar.StiefelGeodesic.first_collapse` for
        closed ones.
        """
        frames = self.frame_geodesic
        return None if frames is None else frames.first_collapse(tol)


def planar_distance(c1, c2, *, closed: bool = True, scale_invariant: bool = True, modulo_rotations: bool = False,
                    modulo_scaling: bool = False, modulo_starting_point: bool = False, sign_search: str = "auto",
                    check_collapse: bool = False) -> PlanarDistance:
    r"""The exact geodesic distance of two planar polygons (module docstring), with the chosen quotients.

    Parameters
    ----------
    c1, c2 : array_like, shape (n, 2)
        Polygons with the same number of vertices (vertex ``i`` corresponds to vertex ``i``, unless
        ``modulo_starting_point``); both are centred.
    closed, scale_invariant : bool
        Open polygons (Remark 4.4); the metric without :math:`1/\ell_c`.
    modulo_rotations, modulo_scaling, modulo_starting_point : bool
        The quotients by rotations of ``c2`` (Remark 4.3), by its scale (:math:`G` only) and by
        the cyclic relabellings of its vertices (closed curves only).
    sign_search : str
        Closed curves: ``"exhaustive"`` (every pattern), ``"sweep"`` or ``"auto"`` (exhaustive up to
        :data:`EXHAUSTIVE_UP_TO` edges).
    check_collapse : bool
        Decide whether the geodesic collapses an edge (status ``"collapse"``); off by default, since
        the distance is the same either way (an infimum over paths of polygons).

    Returns
    -------
    PlanarDistance

    Examples
    --------
    A closed polygon, turned by a quarter, relabelled and doubled, is at distance 0 modulo all three:

    >>> import numpy as np
    >>> from curvelib.planar import planar_distance
    >>> rng = np.random.default_rng(1)
    >>> th = 2 * np.pi * np.arange(9) / 9
    >>> c = np.stack([np.cos(th), 0.6 * np.sin(th)], 1) + 0.05 * rng.normal(size=(9, 2))
    >>> c2 = 2 * np.roll(c, 3, axis=0) @ np.array([[0.0, -1.0], [1.0, 0.0]]).T
    >>> res = planar_distance(c, c2, modulo_rotations=True, modulo_scaling=True, modulo_starting_point=True)
    >>> bool(res.distance < 1e-12), res.shift, round(res.scale, 12)
    (True, 3, 0.5)
    """
    closed, c1, c2 = as_polygon_pair(c1, c2, closed)
    if c1.shape[1] != 2:
        raise ValueError(f"planar_distance needs planar polygons (shape (n, 2)), got d = {c1.shape[1]}")
    options = check_options(closed, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point,
                            sign_search, len(c1))
    return solve(c1, c2, closed, *options, check_collapse=check_bool(check_collapse, "check_collapse"))


def check_options(closed, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point, sign_search, n):
    """Validate the options of :func:`planar_distance`; returns them as bools and the sign search."""
    scale_invariant = check_bool(scale_invariant, "scale_invariant")
    modulo_rotations = check_bool(modulo_rotations, "modulo_rotations")
    modulo_scaling = check_bool(modulo_scaling, "modulo_scaling")
    modulo_starting_point = check_bool(modulo_starting_point, "modulo_starting_point")
    if modulo_scaling and not scale_invariant:
        raise ValueError("modulo_scaling needs scale_invariant=True: scaling is an isometry of G only")
    if modulo_starting_point and not closed:
        raise ValueError("modulo_starting_point needs closed curves (an open curve has a first vertex)")
    if sign_search not in ("auto", "exhaustive", "sweep"):
        raise ValueError(f"sign_search must be 'auto', 'exhaustive' or 'sweep', got {sign_search!r}")
    if sign_search == "auto":
        sign_search = "exhaustive" if n <= EXHAUSTIVE_UP_TO else "sweep"
    if closed and sign_search == "exhaustive" and n > 20:
        raise ValueError(f"sign_search='exhaustive' needs n <= 20 edges (2^n patterns), got n = {n}")
    if not has_exact_form(2, n, closed, modulo_rotations):
        raise ValueError("closed triangles without the rotation quotient have no exact planar form here "
                         "(their frames span R^3, whose Stiefel manifold is not the one of R^4): use method='shooting'")
    return scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point, sign_search


def has_exact_form(d, n, closed, modulo_rotations) -> bool:
    r"""Whether polygons of ``n`` vertices in :math:`\mathbb R^d` have the exact distance of this module.

    Planar ones do, except closed triangles without the rotation quotient (their frames span
    :math:`\mathbb R^3`, whose Stiefel manifold is not totally geodesic in that of :math:`\mathbb R^4` for distances).
    """
    return d == 2 and (not closed or modulo_rotations or n >= 4)


def solve(c1, c2, closed, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point, sign_search,
          check_collapse=False, edges=None) -> PlanarDistance:
    """:func:`planar_distance` on validated, centred polygons and options.

    ``edges``: the ``(e, L)`` pairs of :func:`curvelib.planar.lift.checked_edges` of both, if known.
    """
    if edges is None:
        edges = [(e, float(np.abs(e).sum())) for e in (complex_edges(c1, closed), complex_edges(c2, closed))]
    if not closed:
        return _open(c1, c2, scale_invariant, modulo_rotations, modulo_scaling, edges)
    return _closed(c1, c2, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point, sign_search,
                   check_collapse, edges)


def quick_distance(c1, c2, closed, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point,
                   sign_search, check_collapse):
    """``planar_distance(...).distance`` for clean input, with the light checks of :func:`curvelib.planar.lift.checked_edges`.

    ``None`` unless both polygons are clean, of one shape, the flags bools and the result has a
    distance: the caller then takes the validated path (which raises the error naming the problem).
    Bad options raise here as there.  The polygons need no centring: the distance depends on the edges.
    """
    if closed is not True and closed is not False:
        return None
    if closed is False and modulo_rotations is False:
        # the open form in one compiled pass, which measures the edges for the light checks as it goes
        if not (is_plain_planar(c1, False) and is_plain_planar(c2, False) and c1.shape == c2.shape):
            return None
        scale_invariant, _, modulo_scaling, _, _ = check_options(closed, scale_invariant, False, modulo_scaling,
                                                                 modulo_starting_point, sign_search, len(c1))
        check_bool(check_collapse, "check_collapse")
        dist, L1, s1, L2, s2 = open_lift_distance(c1, c2, scale_invariant, modulo_scaling, np.empty(len(c1) - 1))
        return dist if edges_are_clean(s1, L1) and edges_are_clean(s2, L2) else None
    first, second = checked_edges(c1, closed), checked_edges(c2, closed)
    if (first is None or second is None or c1.shape != c2.shape
            or not has_exact_form(2, len(c1), closed, modulo_rotations is True)):
        return None                                  # (closed triangles: method="auto" shoots)
    options = check_options(closed, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point,
                            sign_search, len(c1))
    res = solve(c1, c2, closed, *options, check_collapse=check_bool(check_collapse, "check_collapse"),
                edges=(first, second))
    return res.distance if res.status in ("converged", "collapse") else None


# ---------------------------------------------------------------------------------------------- open curves

def _open(c1, c2, scale_invariant, modulo_rotations, modulo_scaling, edges):
    n = len(c1)
    weight = 2 * np.pi / (n - 1)
    r1, r2 = (float(np.sqrt(2 * L)) for _, L in edges)                      # r^2 = 2 length
    rotation, phase, flat = np.eye(2), 1.0, not scale_invariant
    if modulo_scaling:
        scale, r2_eff = (r1 / r2) ** 2, r1
    else:
        scale, r2_eff = 1.0, r2

    def lifts():
        w1, w2 = (np.sqrt(e * ((n - 1) / np.pi)) for e, _ in edges)            # sqrt(2 edge / dtheta)
        return w1, w2

    def second(w2):                              # the second lift, signed, turned and scaled
        return s * w2 * (phase * (r2_eff / r2))

    if modulo_rotations:
        # rotating c2 by psi multiplies w2 by exp(i psi / 2): maximise |sum_i s_i z_i| over signs and psi; the
        # best signs for each direction of the sum are the sweep's candidates
        w1, w2 = lifts()
        z = np.conj(w1) * w2 * weight             # <x1_i, x2_i> = Re z_i, per edge
        sweep = Sweep(z, z[:, None], symmetric=True)                 # |sum_i s_i z_i| is the same for -s
        totals = sweep.totals[:, 0]
        k = int(np.abs(totals).argmax())
        s = sweep.pattern((), k)
        phase = np.conj(totals[k]) / abs(totals[k]) if totals[k] != 0 else 1.0    # aligns sum s_i z_i with R+
        rotation = rotation_matrix(2 * np.angle(phase))
        dist = sphere_log(w1, second(w2), weight, flat=flat, radii=(r1, r2_eff), velocity=False)[1]
    else:
        # the signs are explicit (Re <x1_i, s_i x2_i> >= 0): one compiled pass
        s = np.empty(n - 1)
        dist = open_lift_distance(np.ascontiguousarray(c1), np.ascontiguousarray(c2), scale_invariant, modulo_scaling,
                                  s)[0]
    space = "sphere" if scale_invariant else "cone over sphere"

    def velocity():
        w1, w2 = lifts()
        dx0 = sphere_log(w1, second(w2), weight, flat=flat, radii=(r1, r2_eff))[0]
        return velocity_from_lift(w1, dx0, closed=False), None

    return PlanarDistance(dist, "converged", "closed form on the " + ("line times the sphere of lifts" if scale_invariant
                          else "flat space of lifts"), space, "explicit", s, 0, rotation, scale, c1, c2, False,
                          scale_invariant, velocity)


# ---------------------------------------------------------------------------------------------- closed curves

def _lower_bounds(M):
    """Lower bounds of the Stiefel distance for every ``M`` (``(..., 4)``): the chordal and the Grassmann distance."""
    chord = np.sqrt(np.clip(4.0 - 2.0 * (M[..., 0] + M[..., 3]), 0.0, None))
    grass = np.sqrt(np.sum(oriented_angles(M.reshape(M.shape[:-1] + (2, 2))) ** 2, -1))
    return np.maximum(chord, grass)


class _Candidates:
    """Sign candidates of every shift (and every shape of a batch): totals ``(..., S, C, 4)``, and each one's signs."""

    def __init__(self, m, search):
        n = m.shape[-2]
        if search == "exhaustive":
            self.patterns = all_patterns(n)
            self.totals = np.einsum("pi,...ik->...pk", self.patterns, m)
            self.sweep = None
        else:
            self.sweep = Sweep(rotation_phases(m), m)
            self.totals = self.sweep.totals

    def signs(self, index, k):
        """The signs of candidate ``k`` at the batch position ``index`` (a tuple: ``(shift,)`` or ``(shape, shift)``)."""
        return self.patterns[k] if self.sweep is None else self.sweep.pattern(index, k)


def align_lifts(u, vs, *, modulo_starting_point: bool = False, search: str = "sweep", chunk: int = 16):
    r"""The best shift and signs of many unit lifts ``vs`` (``(m, n)``) against one, ``u`` (``(n,)``), modulo rotations.

    The lifts are complex (:func:`curvelib.planar.grassmann.lift_angles`: the frame is
    :math:`(\operatorname{Re}u, \operatorname{Im}u)`).  With :math:`Z = \sum_i\bar u_is_iv_i` and
    :math:`Z' = \sum_iu_is_iv_i`, the cosines of the oriented principal angles are :math:`(|Z| \pm |Z'|)/2`, so a
    candidate costs two absolute values and two arccosines (to rank them; the winner's angles are then
    computed accurately).  The sweep's candidates (those of :class:`curvelib.planar.signs.Sweep`, ``symmetric``:
    :math:`-Y = YR(\pi)` is the same oriented plane) are swept one shape and shift at a time in compiled
    code (:func:`curvelib._compiled.sweep_alignment`, O(n log n) each, no candidate arrays); the
    exhaustive search is one array computation over all patterns.
    Returns ``(shifts (m,), signs (m, n), aligned (m, n), theta (m, 2), Z (m,))``: ``aligned[j]`` is
    ``signs[j] * vs[j]`` relabelled by ``shifts[j]``, ``theta`` its principal angles and ``Z`` its rotation part.
    The shapes are taken ``chunk`` at a time (the exhaustive candidates of one shape with the starting-point
    quotient take :math:`2^{n+4}n` bytes).
    """
    m, n = vs.shape
    if m > chunk:
        parts = [align_lifts(u, vs[lo:lo + chunk], modulo_starting_point=modulo_starting_point, search=search,
                             chunk=chunk) for lo in range(0, m, chunk)]
        return tuple(np.concatenate(arrays) for arrays in zip(*parts))
    if search != "exhaustive":
        vs = np.ascontiguousarray(vs, dtype=complex)
        shifts, signs, aligned = np.empty(m, np.int64), np.empty((m, n)), np.empty((m, n), complex)
        theta, Z = np.empty((m, 2)), np.empty(m, complex)
        sweep_alignment(np.ascontiguousarray(u, dtype=complex), vs, modulo_starting_point, shifts, signs, aligned, theta, Z)
        return shifts, signs, aligned, theta, Z
    rolled = vs[:, _cyclic(n)] if modulo_starting_point else vs[:, None, :]          # (m, S, n)
    values = np.empty(rolled.shape + (2,), complex)
    np.multiply(np.conj(u), rolled, out=values[..., 0])                             # rotation parts
    np.multiply(u, rolled, out=values[..., 1])                                      # reflection parts
    patterns = all_patterns(n, first_positive=True)                                 # s and -s: the same plane
    totals = np.einsum("pi,msik->mspk", patterns, values)
    cosines = np.abs(totals) @ _HALF_SUM_DIFFERENCE                             # (|Z| + |Z'|, |Z| - |Z'|) / 2
    np.clip(cosines, -1.0, 1.0, out=cosines)                                    # round-off
    angles = np.arccos(cosines, out=cosines)
    cost = np.einsum("...k,...k->...", angles, angles)
    C = cost.shape[-1]
    best = cost.reshape(m, -1).argmin(axis=1)
    shifts, k = best // C, best % C
    signs = patterns[k]
    aligned = signs * rolled[np.arange(m), shifts]
    theta, Z = lift_angles(u, aligned)
    return shifts, signs, aligned, theta, Z


_HALF_SUM_DIFFERENCE = np.array([[0.5, 0.5], [0.5, -0.5]])


def _cyclic(n):
    """``[k, i] = (i + k) % n``: the vertex (edge) ``i`` of the relabelling that starts at ``k``."""
    return (np.arange(n)[None, :] + np.arange(n)[:, None]) % n


def grassmann_alignment(Y1, Ys, *, modulo_starting_point: bool = False, search: str = "sweep", chunk: int = 16):
    r"""The best shift and signs of many frames ``Ys`` (``(m, n, 2)``) against one frame ``Y1`` (``(n, 2)``), modulo rotations.

    :func:`align_lifts` on the frames as complex lifts.  Returns ``(shifts (m,), signs (m, n), aligned frames
    (m, n, 2))``: ``aligned[j] = signs[j] * Ys[j]`` relabelled by ``shifts[j]``.
    """
    shifts, signs, aligned, _, _ = align_lifts(unit_lift_of_frame(Y1), unit_lift_of_frame(Ys),
                                               modulo_starting_point=modulo_starting_point, search=search, chunk=chunk)
    return shifts, signs, frame_of_unit_lift(aligned)


def distances_to(c1, shapes, *, modulo_scaling: bool = False, modulo_starting_point: bool = False,
                 sign_search: str = "sweep", chunk: int = 16):
    r"""Distances modulo rotations from one closed planar polygon to many, in one array computation per chunk.

    ``c1`` (n, 2) and ``shapes`` (m, n, 2) are validated; returns ``(m,)``, equal to
    :func:`planar_distance` with ``modulo_rotations=True`` for each (the same search, batched).
    """
    shapes = np.asarray(shapes, dtype=float)
    u, L1 = unit_lift(complex_edges(c1))
    vs, L2 = unit_lift(complex_edges(shapes))
    theta = align_lifts(u, vs, modulo_starting_point=modulo_starting_point, search=sign_search, chunk=chunk)[3]
    radial = 0.0 if modulo_scaling else np.log(L2 / L1) ** 2                  # log^2(r2/r1) = log^2(L2/L1) / 4
    return np.sqrt(radial + 2 * np.sum(theta**2, axis=-1))


def _stiefel_search(cands, m, search):
    """The candidate with the smallest Stiefel distance: ``(shift, signs)``.

    Candidates are evaluated exactly (:func:`curvelib.planar.stiefel.frame_logs` for the first eight,
    :class:`curvelib.planar.stiefel.NearbyLogs` from the best root so far for later ones) in the order of their
    lower bounds until the next bound exceeds the best distance found; the sweep then descends by
    single sign flips from its four best candidates, each step trying the three flips that the
    derivative of the distance with respect to ``M`` predicts to help most.
    """
    S, C = cands.totals.shape[:2]
    flat = cands.totals.reshape(S * C, 4)
    bound = _lower_bounds(flat)
    order = np.argsort(bound, kind="stable")
    values = np.full(S * C, np.inf)
    where = {}                                                     # candidate -> (logs, index in them)
    best, pos, failed = np.inf, 0, []
    while pos < len(order) and bound[order[pos]] < best + 1e-7:    # bounds may err by ~1e-8 (arccos near 1)
        chunk = order[pos:pos + 8]
        pos += 8
        if pos == 8:
            logs = frame_logs(flat[chunk].reshape(-1, 2, 2))
        else:                                                      # later chunks: from the best root so far
            logs_, j = where[int(order[np.argmin(values[order[:pos - 8]])])]
            hint = tuple(np.repeat(x[j], len(chunk)) for x in (logs_.phi, logs_.ku, logs_.kv))
            logs = NearbyLogs(flat[chunk].reshape(-1, 2, 2), hint)
        d = logs.length
        values[chunk] = np.where(np.isfinite(d), d, np.inf)
        failed.extend(chunk[~np.isfinite(d)])
        where.update((int(k), (logs, j)) for j, k in enumerate(chunk))
        best = min(best, float(values[chunk].min()))
    if any(bound[k] < best for k in failed):
        raise _SearchFailure(f"the Stiefel logarithm found no geodesic for {len(failed)} candidate sign pattern(s) whose "
                             "lower bound is below the best distance: the optimum is not certain")
    top = [int(i) for i in np.argsort(values)[:1 if search == "exhaustive" else 4] if np.isfinite(values[i])]
    if not top:
        return 0, np.ones(m.shape[1]), None
    if search == "exhaustive":
        logs, j = where[top[0]]
        return top[0] // C, cands.signs((top[0] // C,), top[0] % C), (logs.phi[j], logs.ku[j], logs.kv[j])
    starts = [(i // C, cands.signs((i // C,), i % C), values[i], where[i][0].roots([where[i][1]])) for i in top]
    shift, signs, _, roots = min(_descend(m, starts), key=lambda item: item[2])
    return shift, signs, roots


class _SearchFailure(RuntimeError):
    """A candidate of the sign search could not be evaluated."""


def _descend(m, starts, tries=3):
    """Single-flip descent from each start ``(shift, signs, distance, roots)`` (:func:`curvelib.planar.stiefel.descend_flips`).

    Each trial's logarithm starts from its parent's root (a flip moves ``M`` by one edge's share).
    Returns ``(shift, signs, distance, (phi, ku, kv))`` per start.
    """
    shifts = np.array([s for s, _, _, _ in starts], dtype=np.int64)
    signs = np.array([s for _, s, _, _ in starts], dtype=float)
    dist = np.array([d for _, _, d, _ in starts], dtype=float)
    M, phi, ku, kv, far = (np.ascontiguousarray(np.concatenate([r[k] for _, _, _, r in starts]), dtype=t) for k, t in
                           enumerate((float, float, np.int64, np.int64, bool)))
    M = M.reshape(len(starts), 4)
    descend_flips(m, shifts, signs, dist, M, phi, ku, kv, far, tries)
    return [(int(s), sg, float(d), (phi[a], ku[a], kv[a])) for a, (s, sg, d) in enumerate(zip(shifts, signs, dist))]


def _closed(c1, c2, scale_invariant, modulo_rotations, modulo_scaling, modulo_starting_point, search, check_collapse,
            edges):
    n = len(c1)
    (u1, L1), (u2, L2) = (unit_lift(e, L) for e, L in edges)
    r1, r2 = math.sqrt(2 * L1), math.sqrt(2 * L2)                                 # r^2 = 2 length
    frames = None
    if modulo_rotations:
        shifts, signs_, aligned, theta, Z = align_lifts(u1, u2[None], modulo_starting_point=modulo_starting_point,
                                                       search=search)
        shift, signs, u2s = int(shifts[0]), signs_[0], aligned[0]
        frame_dist = math.hypot(*theta[0].tolist())
        # Y(1) = Y2s R(arg Z): the lift times exp(i gamma) with R(arg Z) = R(-gamma), the curve turned by 2 gamma
        z = complex(Z[0])
        rotation = rotation_matrix(-2.0 * math.atan2(z.imag, z.real))
        status, message = "converged", "closed form on the oriented Grassmannian"
    else:
        rotation = np.eye(2)
        Y1, Y2 = frame_of_unit_lift(u1), frame_of_unit_lift(u2)
        rolled = Y2[_cyclic(n)] if modulo_starting_point else Y2[None]            # (shift k, row i) = Y2[i + k]
        m = edge_products(Y1[None], rolled)                                      # (S, n, 4)
        cands = _Candidates(m, search)
        try:
            shift, signs, hint = _stiefel_search(cands, m, search)
        except _SearchFailure as exc:
            return PlanarDistance(np.nan, "not_converged", str(exc), "stiefel", search, np.ones(n), 0, np.eye(2), 1.0,
                                  c1, c2, True, scale_invariant, lambda: (np.zeros_like(c1), None))
        log = stiefel_log(Y1, signs[:, None] * rolled[shift], hint=hint)
        frames, frame_dist = log.geodesic, log.distance
        status = "converged" if log.success else "not_converged"
        message = f"closed form on the Stiefel manifold ({log.message})" if log.success else log.message
    scale = (r1 / r2) ** 2 if modulo_scaling else 1.0
    r2_eff = r1 if modulo_scaling else r2
    alpha = frame_dist / math.sqrt(2.0)
    if scale_invariant:
        log_ratio = math.log(r2_eff / r1)
        dist = float(np.sqrt(4 * log_ratio**2 + 4 * alpha**2))
        radial, tangential = log_ratio, 1.0
    else:
        dist = float(np.sqrt(2 * (r1**2 + r2**2 - 2 * r1 * r2 * np.cos(min(alpha, np.pi)))))
        if alpha < np.pi:
            radial, tangential = (r2 * np.cos(alpha) - r1) / r1, (r2 / r1) * (np.sin(alpha) / alpha if alpha > 0 else 1.0)
        else:
            radial, tangential = -1.0, 0.0
            status, message = "collapse", ("the frames are at least pi/sqrt(2) apart: the shortest path of the flat "
                                           "cone passes through its vertex, the point curve")
    if status == "not_converged":
        dist = np.nan

    def velocity():
        Y1 = frame_of_unit_lift(u1)
        geo = frames if frames is not None else stiefel_exp(Y1, grassmann_log(Y1, frame_of_unit_lift(u2s))[0])
        return velocity_from_frame(Y1, r1, radial, tangential * geo.velocity), geo

    result = PlanarDistance(dist, status, message, ("" if scale_invariant else "cone over ")
                            + ("grassmann" if modulo_rotations else "stiefel"), search, signs, int(shift), rotation,
                            float(scale), c1, c2, True, scale_invariant, velocity)
    if check_collapse and status == "converged":
        t_c = result.collapse_time()
        if t_c is not None:
            result.status = "collapse"
            result.message = (f"the shortest path collapses an edge at t = {t_c:.6g}: the distance is an infimum over "
                              "paths of polygons, not attained")
    return result
