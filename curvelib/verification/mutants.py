r"""A mutant suite: plausible bugs, each applied to a temporary copy of curvelib, never to the tree.

Every :class:`Mutant` replaces one exact piece of source (which must occur exactly once, so
that a mutant whose target has moved fails loudly instead of silently testing nothing) in a
copy of the package under a temporary directory.  For each mutant, in a fresh interpreter
whose ``sys.path`` puts the copy first, :func:`run_mutants` runs

- the verification ledger (every row's check; a row *kills* the mutant when its status is not
  the expected one, or when its check raises), and
- the tests that the ledger cites (``pytest`` on their ids, up to the first failure; a failing test kills
  the mutant), for the mutants that no ledger row catches.

A mutant that survives both is a hole in the verification: ``python -m curvelib.verification
--mutants`` exits 1.  So does a ledger row that lists a mutant of its own statement
(``mutants:`` in ``book/ledger.yml``) that its check does not catch.

A mutant's ledger run is restricted to the rows that can see it: :func:`trace_ledger` runs the
ledger once on the real package and records, per row, every function of curvelib it calls; a
mutant inside a function changes only the rows that call that function (the other rows run the
very same code, deterministically, so their statuses cannot change).  A mutant outside every
function (module or class level) runs all rows.  Compiled (numba) functions run no Python frames:
the trace wraps their callers' references to them, so a row sees the compiled functions it calls.
"""

from __future__ import annotations

import ast
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from ..planar.matching import search_threads

__all__ = ["Mutant", "MUTANTS", "KillMatrix", "apply_mutant", "compiled_importers", "package_imports", "module_name",
           "run_mutants", "trace_ledger", "rows_that_see"]

PACKAGE = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Mutant:
    """One plausible bug: in ``path`` (relative to the package), ``old`` becomes ``new``."""

    name: str
    description: str
    path: str
    old: str
    new: str


MUTANTS = [
    # Theorem 4.8, term by term (curvelib/_compiled_geodesic.py: the kernel inside shoot and geodesic_acceleration)
    Mutant("thm48-Gcu-term", "coefficient 1.1 on G(c, c_t) c_t in Theorem 4.8", "_compiled_geodesic.py",
           "+ g_cu * uk[i]", "+ 1.1 * g_cu * uk[i]"),
    Mutant("thm48-Guu-term", "coefficient 0.55 instead of 1/2 on G(c_t, c_t) c in Theorem 4.8", "_compiled_geodesic.py",
           "- 0.5 * g_uu * ck[i]", "- 0.55 * g_uu * ck[i]"),
    Mutant("thm48-edu-term", "coefficient 0.9 on <e, du> du / ell^3 in Theorem 4.8", "_compiled_geodesic.py",
           "ed[i] = p * inv * inv", "ed[i] = 0.9 * p * inv * inv"),
    Mutant("thm48-du2-term", "coefficient 0.45 instead of 1/2 on |du|^2 e / ell^3 in Theorem 4.8", "_compiled_geodesic.py",
           "dd[i] = -0.5 * q * inv * inv", "dd[i] = -0.45 * q * inv * inv"),
    Mutant("thm48-no-pi0", "pi_0 dropped before D_s^-1 in Theorem 4.8", "_compiled_geodesic.py",
           "            share /= length\n", "            share *= 0.0\n"),
    Mutant("thm48-Ds^-1-off-by-one", "D_s^-1 sums edges j <= i instead of j < i in Theorem 4.8", "_compiled_geodesic.py",
           "            ak[i] = running\n            running += edge\n", "            running += edge\n            ak[i] = running\n"),
    Mutant("thm48-1/length", "G(c, u) without its 1/length factor in Theorem 4.8", "_compiled_geodesic.py",
           "    g_cu /= length ", "    g_cu /= 1.0 "),
    Mutant("acceleration-x1.05", "the whole acceleration scaled by 1.05", "_compiled_geodesic.py",
           "ak[i] = ak[i] - mean + g_cu * uk[i] - 0.5 * g_uu * ck[i]",
           "ak[i] = 1.05 * (ak[i] - mean + g_cu * uk[i] - 0.5 * g_uu * ck[i])"),
    Mutant("acceleration-x1.03", "the whole acceleration scaled by 1.03 (3 %)", "_compiled_geodesic.py",
           "ak[i] = ak[i] - mean + g_cu * uk[i] - 0.5 * g_uu * ck[i]",
           "ak[i] = 1.03 * (ak[i] - mean + g_cu * uk[i] - 0.5 * g_uu * ck[i])"),
    # Remarks 4.3 and 4.4: curves modulo rotations, open curves
    Mutant("open-pi0-kept", "open polygons keep the closing projection pi_0 in Theorem 4.8", "_compiled_geodesic.py",
           "        if closed:\n            for i in range(ne):", "        if True:\n            for i in range(ne):"),
    Mutant("open-centroid-vertex-mean", "the open section uses the vertex mean, not the integral over [0, 2 pi]",
           "_kernels.py", "    w[0] = w[-1] = 0.5 / (n - 1)\n", ""),
    Mutant("open-velocity-closing", "the open extended cometric enforces the closing condition", "_kernels.py",
           "        np.negative(A, out=A)                   # no closing condition: the same without the mean\n",
           "        np.subtract(((A[:, :ell.size] @ ell) / length)[:, None], A, out=A)\n"),
    Mutant("open-hamiltonian-closing-term", "the open Hamiltonian keeps the -|S_1|^2 term of closed curves",
           "hamiltonian.py", "lack -lambda^i lambda^j)\n    s1 = ell @ A if closed else np.zeros(A.shape[1])",
           "lack -lambda^i lambda^j)\n    s1 = ell @ A"),
    Mutant("open-cone-omega", "the great-circle speed of the open closed form 5 % too fast", "planar/sphere.py",
           "omega = np.sqrt(max(dd / xx - rho**2, 0.0))", "omega = 1.05 * np.sqrt(max(dd / xx - rho**2, 0.0))"),
    Mutant("horizontal-euclidean", "the horizontal projection is Euclidean-orthogonal instead of G-orthogonal",
           "rotations.py", "MV = np.stack([momentum(c, v, closed=closed) for v in V])", "MV = V.copy()"),
    # Sections 2-3: operators, metric, cometric
    Mutant("metric-1/length", "the metric G without its 1/length factor", "metric.py",
           "return float((pairing / ell).sum() / ell.sum())", "return float((pairing / ell).sum())"),
    Mutant("planar-metric-1/length", "the planar (compiled) metric without its 1/length factor", "metric.py",
           "    value = value / total\n", "    value = value\n"),
    Mutant("planar-metric-no-closing-edge", "the compiled planar metric leaves out the closing edge of closed polygons",
           "_compiled.py", "    edges = n if closed else n - 1\n", "    edges = n - 1\n"),
    Mutant("momentum-1/length", "the momentum of Theorem 3.5 without its 1/length factor", "metric.py",
           "return kern.d_s_adjoint(ell, kern.edges(h, closed), closed) / ell.sum()",
           "return kern.d_s_adjoint(ell, kern.edges(h, closed), closed)"),
    Mutant("Ds^-1-off-by-one", "D_s^-1 of Lemma 3.4 sums j <= i instead of j < i", "_kernels.py",
           "np.cumsum(x[:-1], axis=0, out=out[1:])", "np.cumsum(x[1:], axis=0, out=out[1:])"),
    Mutant("Ds*-wrong-neighbour", "D_s^* of Lemma 3.4 takes edge i+1 instead of i-1", "_kernels.py",
           "return np.roll(b, 1, axis=0) - b", "return np.roll(b, -1, axis=0) - b"),
    Mutant("pi0-arithmetic-mean", "pi_0 of Lemma 3.4 removes the mean in dtheta, not in ds", "_kernels.py",
           "return k - (ell @ k) / ell.sum()", "return k - k.mean(axis=0)"),
    Mutant("lemma54-printed-pairing", "the cometric pairs alpha with alpha (the pairing printed in Lemma 5.4)",
           "metric.py", "b = kern.d_s_adjoint_inverse_over_ds(ell, beta)",
           "b = kern.d_s_adjoint_inverse_over_ds(ell, alpha)"),
    Mutant("lemma54-kappa-term", "coefficient 1.01 on the (lambda^1 / n)(kappa^i + kappa^j) term of Lemma 5.4",
           "metric.py", "K -= (lam1 / n) * (kap[:, None] + kap[None, :])",
           "K -= 1.01 * (lam1 / n) * (kap[:, None] + kap[None, :])"),
    Mutant("lemma54-constant-term", "the -(kappa^1)^2 / n^2 term of Lemma 5.4 dropped", "metric.py",
           "K += -(kap1**2) / n**2 + lam1", "K += lam1"),
    Mutant("velocity-keeps-mean", "the extended cometric does not remove the mean of alpha (iota_1^*)", "_kernels.py",
           "    A -= A.sum(axis=1)[:, None] * w\n", ""),
    Mutant("lemma54-step3-lambda", "Step 3 of the proof of Lemma 5.4 with lambda^k as printed", "verification/dense.py",
           '"step 3": abs(W.sum() - (lam[0] * np.sum(k**2 * ell)',
           '"step 3": abs(W.sum() - (lam[0] * np.sum(k**2 * lam)'),
    # Section 5: the Hamiltonian
    Mutant("hamiltonian-gradient-factor", "factor 1 instead of 1/2 in dH/dell of the Hamiltonian gradient",
           "hamiltonian.py", "dH_dell = 0.5 * (s2 +", "dH_dell = 1.0 * (s2 +"),
    # Section 7: the basic mapping
    Mutant("lift-velocity-factor-2", "the lifted velocity h_theta / w off by a factor 2", "planar/lift.py",
           "(ne / (2 * np.pi)) / w", "(ne / np.pi) / w"),
    Mutant("radial-rate-x2", "d/dt log r of the planar geodesic twice too fast", "planar/exact_geodesic.py",
           "self.rho = float(self.weight * np.sum(x0 * dx0) / r0**2)",
           "self.rho = float(2 * self.weight * np.sum(x0 * dx0) / r0**2)"),
    Mutant("basic-mapping-factor", "Phi integrates w^2 instead of w^2 / 2", "planar/lift.py",
           "np.cumsum((np.pi / n) * w[..., :-1] ** 2", "np.cumsum((2 * np.pi / n) * w[..., :-1] ** 2"),
    Mutant("unscaled-energy-term", "coefficient 0.45 instead of 1/2 in the geodesic equation without 1/length",
           "_kernels.py", '(-0.5 * np.einsum("ij,ij->i", du, du) / ell2)', '(-0.45 * np.einsum("ij,ij->i", du, du) / ell2)'),
    # rows added in the second audit
    Mutant("open-adjoint-first-edge", "the open D_s^* drops the first edge's term at vertex 1", "_kernels.py",
           "    out[1:] += b\n", "    out[2:] += b[1:]\n"),
    Mutant("kernel-normalised", "the Gaussian kernel normalised by its row sums (a weight that depends on every point)",
           "lddmm.py", "    return np.exp(-np.sum((q[:, None, :] - q[None, :, :]) ** 2, axis=-1) / (2 * sigma**2))\n",
           "    K = np.exp(-np.sum((q[:, None, :] - q[None, :, :]) ** 2, axis=-1) / (2 * sigma**2))\n"
           "    return K / K.sum(axis=1, keepdims=True)\n"),
    # survivors of the second audit (issue 22): each passed the ledger and the tests before its killing test
    Mutant("convergence-error-at-first-time", "convergence_study reports the error at the first time, not at T",
           "convergence.py", "rows.append((errs[-1], max(errs), vertex, errs[0], runtime))",
           "rows.append((errs[0], max(errs), vertex, errs[0], runtime))"),
    Mutant("angular-momentum-transposed", "the angular momentum alpha ^ c instead of c ^ alpha", "conservation.py",
           "        return m - m.T\n", "        return m.T - m\n"),
    Mutant("newton-accepts-large-residual", "the shooting method calls a residual 1e4 x tol converged", "shooting.py",
           "    ok = res <= tol\n", "    ok = res <= 1e4 * tol\n"),
    # Section 7 (the book's own): exact planar distances
    Mutant("stiefel-part-factor", "the Stiefel part of the planar distance with 4.4 alpha^2 instead of 4 alpha^2",
           "planar/solution.py", "return float(np.sqrt(4 * log_ratio**2 + 4 * alpha**2))",
           "return float(np.sqrt(4 * log_ratio**2 + 4.4 * alpha**2))"),
    Mutant("sign-choice-chordal", "closed curves take the chordal signs s_i = sign <Y1_i, Y2_i> instead of searching",
           "planar/sign_search.py", "        shift, signs, hint = _stiefel_search(cands, m, options.sign_search)",
           "        shift, signs, hint = 0, np.where(m[0, :, 0] + m[0, :, 3] >= 0, 1.0, -1.0), None"),
    Mutant("stiefel-log-stops-early", "the root refinement of the Stiefel logarithm stops after one Newton step",
           "planar/_compiled_stiefel.py", "    for _ in range(40):\n        gx, dg, _ = scalar_equation(",
           "    for _ in range(1):\n        gx, dg, _ = scalar_equation("),
    Mutant("nearby-logs-rows-for-columns", "the compiled equation of a nearby target built from the rows of [M; N], not its columns",
           "planar/_compiled_stiefel.py", "    P, q = _constants(m00, m10, n00, n01, m01, m11, n01, n11, far)\n    p0, p1",
           "    P, q = _constants(m00, m01, n00, n01, m10, m11, n01, n11, far)\n    p0, p1"),
    Mutant("gradient-drops-n-part", "the derivative of the Stiefel distance in M without the part through N(M)",
           "planar/_compiled_stiefel.py", "    return ((D10 - 2 * (m00 * c00 + m01 * c01)) * inv,", "    return (D10 * inv,"),
    Mutant("descent-ranks-flips-backwards", "the compiled descent tries the flips its gradient ranks worst",
           "planar/_compiled_stiefel.py", "if not taken and (j < 0 or change[i] < change[j]):",
           "if not taken and (j < 0 or change[i] > change[j]):"),
    Mutant("align-chunks-out-of-order", "align_lifts joins the results of its chunks in reverse order", "planar/alignment.py",
           "        return tuple(np.concatenate(arrays) for arrays in zip(*parts))",
           "        return tuple(np.concatenate(arrays[::-1]) for arrays in zip(*parts))"),
    Mutant("stiefel-exp-quaternion", "the quaternion of the reduced velocity takes (B01 - B10) / 2 for its k-part",
           "planar/stiefel.py", "0.5 * (B[..., 0, 1] + B[..., 1, 0])\n", "0.5 * (B[..., 0, 1] - B[..., 1, 0])\n"),
    Mutant("sweep-flip-adds", "the sweep adds a flipped edge's value instead of subtracting it twice", "planar/signs.py",
           "totals = flipped[..., -1:, :] - 2.0 * flipped", "totals = flipped[..., -1:, :] + 2.0 * flipped"),
    Mutant("sweep-keys-unsquared", "the sweep orders the flips by arg z instead of 2 arg z + pi (the cuts modulo pi)",
           "planar/signs.py", "keys = np.arctan2(square.imag, square.real)", "keys = np.arctan2(z.imag, z.real)"),
    Mutant("lift-angles-no-reflection", "the principal vectors ignore the reflection part Z' of Y1^T Y2",
           "planar/grassmann.py", "    half = np.arctan2(Zp.imag, Zp.real)\n", "    half = 0.0 * np.arctan2(Zp.imag, Zp.real)\n"),
    Mutant("grassmann-cost-drops-reflection", "the exhaustive sign search modulo rotations drops |Z'| from the second angle",
           "planar/alignment.py", "cosines = np.abs(totals) @ _HALF_SUM_DIFFERENCE",
           "cosines = np.abs(totals) @ np.array([[0.5, 0.5], [0.5, 0.0]])"),
    Mutant("sweep-kernel-drops-reflection", "the compiled sweep modulo rotations drops |Z'| from the second angle",
           "_compiled.py", "cos2 = min(max(0.5 * (abs(A) - abs(B)), -1.0), 1.0)", "cos2 = min(max(0.5 * abs(A), -1.0), 1.0)"),
    Mutant("sweep-kernel-keys-unsquared", "the compiled sweep orders the flips by arg a instead of arg(-a^2)",
           "_compiled.py", "keys[i] = math.atan2(square.imag, square.real)", "keys[i] = math.atan2(a[i].imag, a[i].real)"),
    Mutant("open-kernel-sign-imaginary", "the compiled open distance signs the edges by Im instead of Re of conj(w1) w2",
           "_compiled.py", "sign = 1.0 if (w1.conjugate() * w2).real >= 0.0 else -1.0",
           "sign = 1.0 if (w1.conjugate() * w2).imag >= 0.0 else -1.0"),
    Mutant("sweep-kernel-one-flip-short", "the compiled sweep modulo rotations rebuilds its best pattern one flip short",
           "_compiled.py", "        for c in range(best_k + 1):\n            signs[j, best_order[c]]",
           "        for c in range(best_k):\n            signs[j, best_order[c]]"),
    # the elastic family (curvelib/elastic.py) and the total-geodesy experiment
    Mutant("elastic-tangent-normal-swapped", "the elastic weights with a and b exchanged in the rank-one term (the "
           "tangential part weighted by b^2 - a^2 more)", "elastic.py",
           "((a * a - b * b) / ell)[:, None, None]", "((b * b - a * a) / ell)[:, None, None]"),
    Mutant("elastic-length-rate-dropped", "the compiled scaled elastic geodesic equation without the term of the "
           "length's rate of change", "_compiled_elastic.py",
           "growth = rate / length ", "growth = 0.0 * rate "),
    Mutant("elastic-open-cone-angle-doubled", "the exact open geodesics of G^(a,b) develop each edge's cone with "
           "lambda = b / a instead of b / (2a)", "planar/elastic_open.py", "    lam = b / (2 * a)\n    turn",
           "    lam = b / a\n    turn"),
    Mutant("total-geodesy-cuts-equal", "the total-geodesy experiment cuts every edge into equal pieces (where any "
           "first-order metric stays by symmetry: the experiment cannot tell invariance)", "verification/total_geodesy.py",
           "CUTS = (0.17, 0.45, 0.8)", "CUTS = (0.25, 0.5, 0.75)"),
    # shape space (curvelib/planar/matching.py, shape_space.py and their compiled loops)
    Mutant("column-sums-unsquared", "the columns' sums of the matching add the cell weights W instead of W^2 (the "
           "Cauchy-Schwarz value of a column)", "planar/_compiled_matching.py",
           "C[i, j + 1] = C[i, j] + W[i, j] * W[i, j]", "C[i, j + 1] = C[i, j] + W[i, j]"),
    Mutant("best-crossing-weights-swapped", "the exact step of the matching's ascent with the two columns' slopes "
           "swapped in the stationary point", "planar/_compiled_matching.py",
           "t = (p * p * B - q * q * A) / (p * q * (p + q))", "t = (q * q * B - p * p * A) / (p * q * (p + q))"),
    Mutant("cell-sign-fixed", "the matching's cell weights without the free sign of the lift (max(Re, 0) instead of "
           "|Re|: a lift that may not change sign between pieces)", "planar/_compiled_matching.py",
           "W[i, j] = abs((a * B[j]).real)", "W[i, j] = max((a * B[j]).real, 0.0)"),
    Mutant("band-best-choice-wrong-way", "the divide and conquer of the matching's programme scans the left half's "
           "best choices above the middle's instead of below (the monotone best choice taken the wrong way)",
           "planar/_compiled_matching.py",
           "stack[top, 0], stack[top, 1], stack[top, 2], stack[top, 3] = left, mid - 1, first, where",
           "stack[top, 0], stack[top, 1], stack[top, 2], stack[top, 3] = left, mid - 1, where, last"),
    Mutant("screen-band-capped-by-lower-path", "the screening of every start seeks a middle start's path at most an "
           "edge above the lower start's, not up to the upper start's", "planar/_compiled_matching.py",
           "hi[i] = max(min(paths[high_start, i], s + M), lo[i])",
           "hi[i] = max(min(paths[low_start, i] + r, s + M), lo[i])"),
    Mutant("screen-run-band-unshifted", "the screening seeks a run's first path round the run before's first path "
           "as it is, not shifted by the starts between them", "planar/_compiled_matching.py",
           "centre = paths[runs[k - 1], i] + first - runs[k - 1]", "centre = paths[runs[k - 1], i]"),
    Mutant("screen-last-run-unbounded-by-the-turn", "the screening's second share divides its last run between its "
           "first path and the first run's path as it found it, not shifted by a turn", "planar/_compiled_matching.py",
           "            paths[M] = path + M\n", "            paths[M] = path\n"),
    Mutant("straight-angle-fold-drops-sign", "the screening's straight-path angles fold a cell's argument by pi without "
           "turning its inner product round (the bins of the starts from wrong angles)", "planar/_compiled_matching.py",
           "                    delta -= math.pi\n                    z = -z\n", "                    delta -= math.pi\n"),
    Mutant("ascent-skips-on-one-neighbour", "the ascent skips a settled crossing when its lower neighbour has not moved, "
           "whatever the upper one did", "planar/_compiled_matching.py",
           "if not (settled[i] > moved[i - 1] and settled[i] > moved[i + 1]):", "if not (settled[i] > moved[i - 1]):"),
    Mutant("narrow-scan-skips-the-last-candidate", "the direct scan of a narrow column stops one candidate short "
           "of the neighbours' bound", "planar/_compiled_matching.py",
           "for b in range(first, min(last, mid) + 1):", "for b in range(first, min(last, mid)):"),
    Mutant("bucket-sort-leaves-the-last-of-a-bucket", "the order by buckets of the straight paths' keys never moves "
           "the last key of a bucket into place", "planar/_compiled_matching.py",
           "        for m in range(first[b] + 1, first[b + 1]):", "        for m in range(first[b] + 1, first[b + 1] - 1):"),
    Mutant("geometric-jump-short", "the jump of a shrinking step goes rho d instead of to the geometric limit "
           "rho / (1 - rho) d", "planar/_compiled_matching.py",
           "        factor = rho / (1.0 - rho)", "        factor = rho"),
    Mutant("grid-values-short-by-one", "the screening's shared grid values of a column stop one point short of the "
           "band (the programme reads a stale or unset value)", "planar/_compiled_matching.py",
           "    for b in range(filled[i, 1] + 1, hi_b + 1):", "    for b in range(filled[i, 1] + 1, hi_b):"),
    Mutant("follow-keeps-the-first-weights", "the compiled follow polishes every round of the ascent at the weights "
           "of its first angle, not at the angle the last round found", "planar/_compiled_matching.py",
           "            if ascent_round:\n                weights_at(A, B, at, W, C)\n",
           "            if ascent_round and False:\n                weights_at(A, B, at, W, C)\n"),
    Mutant("other-side-start-at-the-wrong-turn", "the other side starts where the polished path meets the second "
           "polygon's vertex 0 a turn below its start, not above (outside the path: its first point)",
           "planar/_compiled_matching.py",
           "turn_x[k] = np.interp(k2 * math.ceil(y_[0] / k2), y_, x_)",
           "turn_x[k] = np.interp(k2 * math.floor(y_[0] / k2), y_, x_)"),
    Mutant("share-bounded-by-a-banded-path", "the first half of the starts bounds its last run by the second half's "
           "first path sought within the band of its own last run, not in the whole rectangle as the second half "
           "finds it", "planar/_compiled_matching.py",
           "            if k == own_first or k == own_last:", "            if k == own_first:"),
    Mutant("share-bins-one-start-late", "each half of the starts takes each start's bin from the straight path of "
           "the start before it", "planar/_compiled_matching.py",
           "straight = (own[s - low] if s < high else after[0]) % math.pi",
           "straight = (own[max(s - low - 1, 0)] if s < high else after[0]) % math.pi"),
    Mutant("ascent-stops-at-a-share-of-the-value", "the ascent stops when a sweep gains a share of the value, not of "
           "what it lacks of its bound 1 (near a perfect match it stops far from its limit)",
           "planar/_compiled_matching.py",
           "        elif new_value - value <= tol * (1.0 - new_value):", "        elif new_value - value <= tol * new_value:"),
    Mutant("jumps-only-in-plain-sweeps", "the ascent's jumps along its last two steps are tried only once the "
           "over-relaxation has overshot (a creeping chain, which never overshoots, creeps to the end)",
           "planar/_compiled_matching.py",
           "        if extrapolate and since_jump >= extrapolate:\n            since_jump = 0\n            jumped",
           "        if omega == 1.0 and extrapolate and since_jump >= extrapolate:\n            since_jump = 0\n"
           "            jumped"),
    Mutant("rough-round-left-rough", "a round of the ascent that stops the alternation early is kept as polished to "
           "the rough tolerance, not polished on to POLISH_TOL", "planar/_compiled_matching.py",
           "                if not final and rough > tol:", "                if False:"),
    Mutant("helper-searches-the-first-side-again", "the second side's search matches the first polygon to the second "
           "again, from the first side's starts, instead of the second to the first", "planar/matching.py",
           "(B, A, closed, rotations, other_starts))", "(A, B, closed, rotations, one_starts))"),
    Mutant("lower-bound-two-arccos", "the bound that lets the route skip a matching takes the frames' distance 2 "
           "arccos F instead of sqrt(2) arccos F (too high: a matching that would win is skipped)",
           "planar/shape_space.py", "math.sqrt(2.0) * math.acos(min(value + 1e-12, 1.0))",
           "2.0 * math.acos(min(value + 1e-12, 1.0))"),
    Mutant("reversal-never-searched", "modulo_reversal accepted but the second polygon never matched backwards",
           "planar/shape_space.py",
           "    for backwards in ((False, True) if options.modulo_reversal else (False,)):\n        second",
           "    for backwards in (False,):\n        second"),
    Mutant("registered-at-uniform-parameters", "the registered polygon sampled at the first polygon's parameters "
           "scaled to the second's edges, not at the matched ones", "planar/matching.py",
           "C1, C2 = _points(pair.c1, pair.e1, x), _points(pair.c2, pair.e2, y)",
           "C1, C2 = _points(pair.c1, pair.e1, x), _points(pair.c2, pair.e2, np.mod(y[0] + (x - x[0]) * k2 / k1, "
           "k2) if pair.closed else x * k2 / k1)"),
    Mutant("grassmann-log-transposed", "the Grassmann logarithm decomposes Y2^T Y1 instead of Y1^T Y2 (the geodesic "
           "modulo rotations misses its target: a NaN distance)", "planar/grassmann.py",
           "U, sv, Vt = np.linalg.svd(np.swapaxes(Y1, -1, -2) @ Y2)", "U, sv, Vt = np.linalg.svd(np.swapaxes(Y2, -1, -2) @ Y1)"),
    Mutant("stiefel-far-branch-jk-sign", "the far-branch test of the compiled Stiefel logarithm with its j, k terms "
           "of t2 conj(t1) of the wrong sign (the bug fixed in 955d6b6)", "planar/_compiled_stiefel.py",
           "w1 = b1 * a0 - b0 * a1 + b3 * a2 - b2 * a3", "w1 = b1 * a0 - b0 * a1 - b3 * a2 + b2 * a3"),
    # Section 7's statistics (audit round 3: the five survivors)
    Mutant("mean-refined-row-sign-dropped", "the mean's gradient modulo reparametrization sums the refined "
           "logarithm's rows without the sign of the refined frame's row against the mean's", "statistics.py",
           "np.add.at(logs[j], edge, (sign * np.sqrt(tau))[:, None] * dY[0])",
           "np.add.at(logs[j], edge, np.sqrt(tau)[:, None] * dY[0])"),
    Mutant("mean-step-never-halved", "the Karcher iteration takes every step, also one that raises the sum of "
           "squared distances", "statistics.py",
           "            if np.sum(trial[2] ** 2) <= cost:", "            if True:"),
    Mutant("hints-never-measured", "the matchings passed as hints are ignored", "planar/shape_space.py",
           "    for found in hints:", "    for found in ():"),
    Mutant("mds-no-centring", "classical MDS without the centring matrix J", "statistics.py",
           "np.linalg.eigh(-0.5 * J @ (D**2) @ J)", "np.linalg.eigh(-0.5 * (D**2))"),
    Mutant("grassmann-distance-frame-halved", "grassmann_distance with sum theta^2 instead of 2 sum theta^2",
           "distances.py", "4 * np.log(r2 / r1) ** 2 + 2 * np.sum(theta**2)", "4 * np.log(r2 / r1) ** 2 + np.sum(theta**2)"),
    Mutant("mean-arithmetic-radius", "the Frechet mean modulo scaling at the arithmetic mean radius, not the geometric",
           "statistics.py", "r_mu = float(np.exp(np.mean(np.log(radii))))", "r_mu = float(np.mean(radii))"),
    Mutant("knn-tie-to-farther", "a tie of the nearest-neighbour vote goes to the label whose neighbours are farther",
           "statistics.py", "key=lambda lab: (-votes[lab][0], votes[lab][1])", "key=lambda lab: (-votes[lab][0], -votes[lab][1])"),
    Mutant("procrustes-skips-last-shift", "the Procrustes baseline never tries the last cyclic shift", "statistics.py",
           "best = np.abs(corr).max(axis=1) if", "best = np.abs(corr[:, :-1]).max(axis=1) if"),
    # Theorem 2.8 for smooth curves
    Mutant("thm28-Dsu2-term", "coefficient 0.45 instead of 1/2 on |D_s c_t|^2 D_s c in Theorem 2.8", "smooth.py",
           "- 0.5 * np.einsum(\"ij,ij->i\", ds_u, ds_u)[:, None] * ds_c", "- 0.45 * np.einsum(\"ij,ij->i\", ds_u, ds_u)[:, None] * ds_c"),
    Mutant("thm28-open-pi0", "the open equation of Theorem 2.8 keeps the closed curves' pi_0 (Remark 4.4: the identity)",
           "smooth.py", "    h = kern.chebyshev_antiderivative(k * speed[:, None])\n",
           "    k = k - kern.chebyshev_integral(k * speed[:, None]) / length\n"
           "    h = kern.chebyshev_antiderivative(k * speed[:, None])\n"),
    # Section 6: landmarks
    Mutant("lddmm-gradient-sign", "the momentum equation of LDDMM with the wrong sign", "lddmm.py",
           "dp = W.sum(axis=1)[:, None] * q - W @ q", "dp = W @ q - W.sum(axis=1)[:, None] * q"),
    Mutant("kernel-width", "Gaussian kernel exp(-|x|^2 / sigma^2) instead of exp(-|x|^2 / (2 sigma^2))", "lddmm.py",
           "axis=-1) / (2 * sigma**2))", "axis=-1) / sigma**2)"),
    Mutant("lddmm-momentum-halved", "the LDDMM initial momentum is half of K^-1 v (the geodesics no longer share v0)",
           "lddmm.py", "    return np.linalg.solve(K, v)\n", "    return 0.5 * np.linalg.solve(K, v)\n"),
    Mutant("lddmm-hamiltonian-no-half", "the LDDMM Hamiltonian without its 1/2", "lddmm.py",
           'return 0.5 * np.einsum("ij,ik,jk->", _kernel(q, sigma), p, p)',
           'return np.einsum("ij,ik,jk->", _kernel(q, sigma), p, p)'),
    # Audit round 2: the bug classes that weak rows let pass
    Mutant("close-pair-no-wraparound", "the close-far pair measures the gap along the curve without wrapping around",
           "topology.py", "gap = np.minimum(j - i, n - (j - i))", "gap = j - i"),
    Mutant("momentum-x0.95", "the momentum scaled by 0.95", "metric.py",
           "return kern.d_s_adjoint(ell, kern.edges(h, closed), closed) / ell.sum()",
           "return 0.95 * kern.d_s_adjoint(ell, kern.edges(h, closed), closed) / ell.sum()"),
    Mutant("scaling-momentum-sign", "the scaling momentum with the wrong sign (-G(c, c_t), conserved too)",
           "conservation.py", "lambda ci, ui: metric(ci, ci, ui, closed=closed)",
           "lambda ci, ui: -metric(ci, ci, ui, closed=closed)"),
    Mutant("energy-is-speed", "the energy G(c_t, c_t) replaced by the speed sqrt(G(c_t, c_t)) (conserved too)",
           "conservation.py", "lambda ci, ui: metric(ci, ui, ui, closed=closed)",
           "lambda ci, ui: np.sqrt(metric(ci, ui, ui, closed=closed))"),
    # Examples, topology, solitons
    Mutant("winding-orientation", "winding number with the opposite orientation", "topology.py",
           "return int(np.rint(np.arctan2(cross, dot).sum() / (2 * np.pi)))",
           "return int(np.rint(-np.arctan2(cross, dot).sum() / (2 * np.pi)))"),
    Mutant("subdivision-thirds", "subdivision puts the new vertices at 0.9 of the regular spacing", "examples.py",
           "s = np.arange(k) / k", "s = 0.9 * np.arange(k) / k"),
    Mutant("pair-momentum-dtheta", "the momentum pairing forgets Delta theta / ell (uses 1 / ell)", "solitons.py",
           "return float(np.sum(integral * dtheta / ell) / ell.sum())", "return float(np.sum(integral / ell) / ell.sum())"),
]


def module_name(path: Path) -> str:
    """The dotted name of the package's file ``path`` relative to the package (``""`` for its ``__init__.py``)."""
    parts = list(Path(path).relative_to(PACKAGE).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _package_of(path: Path) -> str:
    """The package (:func:`module_name`'s name) that the package's file ``path`` belongs to, against which its
    relative imports resolve."""
    name = module_name(path)
    return name if path.name == "__init__.py" else name.rpartition(".")[0]


def _import_target(node: ast.ImportFrom, package: str) -> str:
    """The module (:func:`module_name`'s name) of a relative ``from ... import`` in a module of ``package``."""
    base = package.split(".") if package else []
    base = base[:len(base) - node.level + 1]
    return ".".join(base + ([node.module] if node.module else []))


def package_imports(*, in_functions: bool = True) -> dict:
    """Every import of a module of the package by another, ``{module: {imported}}`` in :func:`module_name`'s names
    (``from . import x`` names the submodule ``x`` if there is one): at module level, and with ``in_functions`` inside
    functions too (the architecture test reads them all; a compiled kernel sees only its module's globals)."""
    names = {module_name(p) for p in PACKAGE.rglob("*.py")}
    graph = {}
    for path in PACKAGE.rglob("*.py"):
        name, package = module_name(path), _package_of(path)
        tree = ast.parse(path.read_text())
        inside = set()
        if not in_functions:
            for node in ast.walk(tree):
                if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
                    inside.update(id(n) for n in ast.walk(node) if n is not node)
        found = set()
        for node in ast.walk(tree):
            if id(node) in inside:
                continue
            if isinstance(node, ast.ImportFrom) and node.level:
                target = _import_target(node, package)
                for alias in node.names:
                    full = f"{target}.{alias.name}" if target else alias.name
                    found.add(full if full in names else target)
            elif isinstance(node, (ast.Import, ast.ImportFrom)):
                for alias in node.names if isinstance(node, ast.Import) else [node]:
                    module = alias.name if isinstance(node, ast.Import) else node.module
                    if module and (module == "curvelib" or module.startswith("curvelib.")):
                        found.add(module[len("curvelib."):] if module != "curvelib" else "")
        graph[name] = found - {name}
    return graph


def _caches_kernels(tree) -> bool:
    """Whether a module's syntax tree calls ``numba.njit`` (or ``jit``) with ``cache=True``."""
    return any(isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(node.func, "id", None)) in ("njit", "jit")
               and any(k.arg == "cache" and getattr(k.value, "value", None) is True for k in node.keywords)
               for node in ast.walk(tree))


def compiled_importers(path: str) -> list:
    """The package's files of cached compiled kernels (``numba.njit(cache=True, ...)``) that import from ``path``
    (relative to the package) at module level, directly or through one another, sorted.

    numba keys a kernel's cache by its own file only: a kernel that calls a compiled function of another file keeps
    its cached machine code when that file changes (a documented limitation of numba's caching), so a mutant of
    ``path`` must compile again those of these files' kernels that call what it changed (:func:`apply_mutant`), or
    it would run in them unchanged.
    """
    compiled = {module_name(p): p.relative_to(PACKAGE).as_posix() for p in PACKAGE.rglob("*.py")
                if _caches_kernels(ast.parse(p.read_text()))}
    graph = package_imports(in_functions=False)
    stale, todo = set(), [module_name(PACKAGE / path)]
    while todo:
        changed = todo.pop()
        for name in compiled:
            if changed in graph[name] and name not in stale and compiled[name] != path:
                stale.add(name)
                todo.append(name)
    return sorted(compiled[name] for name in stale)


def apply_mutant(mutant: Mutant, dest: Path) -> Path:
    """Copy the package to ``dest/curvelib`` and apply ``mutant``; returns the copy's root ``dest``."""
    target = Path(dest) / "curvelib"
    # numba's compiled kernels are cached in __pycache__, keyed by their file's contents: a copy keeps them,
    # so only the mutated kernels and those that call them compile again (seconds each; _keep_fresh_kernels), and
    # those of the files that import from the mutated one (compiled_importers); byte code is left behind
    shutil.copytree(PACKAGE, target, ignore=shutil.ignore_patterns("*.pyc"))
    path = target / mutant.path
    original = path.read_bytes()
    source = original.decode()
    count = source.count(mutant.old)
    if count != 1:
        raise RuntimeError(f"mutant {mutant.name}: its target occurs {count} times in {mutant.path} "
                           "(exactly once expected): update the mutant to the current source")
    path.write_text(source.replace(mutant.old, mutant.new))
    stale = _keep_fresh_kernels(path, original) if _caches_kernels(ast.parse(source)) else None
    for rel in compiled_importers(mutant.path):
        importer = target / rel
        callers = _stale_importers(rel, mutant.path, stale)
        for cached in (importer.parent / "__pycache__").glob(f"{importer.stem}.*.nb[ci]"):
            if callers is None or cached_kernel(cached.name) in callers:
                cached.unlink()
    return Path(dest)


def _cache_base(filename: str) -> str:
    """A numba cache file's base, ``<module>.<kernel>-<line>.py<version>``: its index is ``<base>.nbi``, its data
    ``<base>.<n>.nbc``."""
    stem = filename[:-len(".nbi")]
    return stem if filename.endswith(".nbi") else stem.rsplit(".", 1)[0]


def cached_kernel(filename: str) -> str:
    """The name of the kernel whose compiled code a numba cache file (index or data) of the package holds."""
    return _cache_base(filename).split(".")[1].rsplit("-", 1)[0]


def _stale_importers(importer: str, path: str, stale):
    """The kernels of the package's compiled file ``importer`` whose cached code holds one of the names ``stale`` of
    its file ``path`` (mutated): those that name what it imports of them, and their callers; ``None`` (all) if
    ``stale`` is or if ``importer`` imports ``path`` only through another file (paths relative to the package)."""
    if stale is None:
        return None
    tree = ast.parse((PACKAGE / importer).read_text())
    package, target = _package_of(PACKAGE / importer), module_name(PACKAGE / path)
    direct = [node for node in tree.body if isinstance(node, ast.ImportFrom) and node.level
              and _import_target(node, package) == target]
    if not direct:
        return None
    seeds = {alias.asname or alias.name for node in direct for alias in node.names if alias.name in stale}
    return _stale_closure(_bindings(tree)[0], seeds)


def _bindings(tree) -> tuple:
    """``(definitions, rest)``: the module's top-level statements by the names they bind (``{name: statement}``) and
    the dumps of the statements that bind none (docstrings, ``if`` blocks ...)."""
    definitions, rest = {}, []
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            definitions[node.name] = node
        elif isinstance(node, (ast.Assign, ast.AnnAssign, ast.AugAssign, ast.Import, ast.ImportFrom)):
            targets = node.targets if isinstance(node, ast.Assign) else [getattr(node, "target", None)]
            names = ([alias.asname or alias.name.partition(".")[0] for alias in node.names]
                     if isinstance(node, (ast.Import, ast.ImportFrom))
                     else [n.id for t in targets for n in ast.walk(t) if isinstance(n, ast.Name)])
            for name in names:
                definitions[name] = node
        else:
            rest.append(ast.dump(node))
    return definitions, rest


def stale_definitions(old: str, new: str):
    """The top-level names of a module whose compiled code a change of its source from ``old`` to ``new`` makes stale:
    those whose statement changed (compared without line numbers) and, transitively, those whose statement names
    one of them (a kernel calling a changed kernel, or reading a changed constant, compiles it in: numba freezes
    globals).  ``None`` if a statement that binds no name changed (then everything is stale)."""
    before, rest_before = _bindings(ast.parse(old))
    after, rest_after = _bindings(ast.parse(new))
    if rest_before != rest_after:
        return None
    return _stale_closure(after, {name for name in before.keys() | after.keys() if name not in before
                                  or name not in after or ast.dump(before[name]) != ast.dump(after[name])})


def _stale_closure(definitions: dict, stale: set) -> set:
    """``stale`` (names) with every name of ``definitions`` (:func:`_bindings`) whose statement names one of them,
    transitively."""
    stale = set(stale)
    names = {name: {n.id for n in ast.walk(node) if isinstance(n, ast.Name)} for name, node in definitions.items()}
    grown = True
    while grown:
        grown = False
        for name, used in names.items():
            if name not in stale and used & stale:
                stale.add(name)
                grown = True
    return stale


def _first_line(node) -> int:
    """The line numba names a kernel's cache by (``co_firstlineno``: its first decorator's)."""
    return min([node.lineno] + [d.lineno for d in node.decorator_list])


def _keep_fresh_kernels(path: Path, original: bytes):
    """In a copy whose file ``path`` (of compiled kernels) was mutated from the bytes ``original``, keep the cached
    kernels that the mutation leaves as they were (:func:`stale_definitions`, at the same line) and delete the others.

    numba stamps a file's caches with a hash of the whole file, so the mutation alone would make every kernel of the
    file compile again (seconds each).  The kept caches' indexes are written again with the mutated file's stamp,
    through numba's own index class; where anything fails (another numba's format), every cache of the file is
    deleted, as before.  A kernel kept by mistake would run unmutated: its mutant would survive, loudly.  Returns
    the stale names (:func:`stale_definitions`), or ``None`` if every cache was deleted."""
    cache = path.parent / "__pycache__"
    mutated = path.read_bytes()
    stale = stale_definitions(original.decode(), mutated.decode())
    kept = set()
    try:
        from numba.core.caching import IndexDataCacheFile, _hash_source_file

        stamps = [hashlib.sha256(text).digest() for text in (original, mutated)]
        st = path.stat()
        if stale is None or _hash_source_file(str(path), st.st_mtime, st.st_size) != stamps[1]:
            raise LookupError("not numba's stamp")
        before, _ = _bindings(ast.parse(original))
        after, _ = _bindings(ast.parse(mutated))
        for name, node in before.items():
            if (name in stale or not isinstance(node, ast.FunctionDef)
                    or _first_line(node) != _first_line(after[name])):
                continue
            for index in cache.glob(f"{path.stem}.{name}-{_first_line(node)}.py*.nbi"):
                base = _cache_base(index.name)
                overloads = IndexDataCacheFile(str(cache), base, stamps[0])._load_index()
                if overloads:                                      # fresh for the file as it was
                    IndexDataCacheFile(str(cache), base, stamps[1])._save_index(overloads)
                    kept.add(base)
    except Exception:                                              # any failure: every kernel compiles again
        kept, stale = set(), None
    for cached in cache.glob(f"{path.stem}.*.nb[ci]"):
        if _cache_base(cached.name) not in kept:
            cached.unlink()
    return stale


@dataclass
class KillMatrix:
    """Outcome of :func:`run_mutants`: for each mutant, the ledger rows and the cited tests that killed it."""

    rows: list                      # row keys in ledger order
    by_ledger: dict = field(default_factory=dict)   # mutant -> list of row keys whose status changed
    by_tests: dict = field(default_factory=dict)    # mutant -> the first failing cited test (a list)
    errors: dict = field(default_factory=dict)      # mutant -> message if the run itself broke
    rows_run: dict = field(default_factory=dict)    # mutant -> the row keys its ledger run checked

    def survivors(self) -> list:
        return [m.name for m in MUTANTS if not self.by_ledger.get(m.name) and not self.by_tests.get(m.name)]

    def to_json(self) -> str:
        return json.dumps({"rows": self.rows, "by_ledger": self.by_ledger, "by_tests": self.by_tests,
                           "errors": self.errors, "rows_run": self.rows_run,
                           "mutants": [{"name": m.name, "description": m.description, "path": m.path}
                                       for m in MUTANTS]}, indent=1)


def trace_ledger(entries) -> dict:
    """Run every entry's check (filling in its ``result``) and record the curvelib functions it calls.

    Returns ``{row key: {path relative to the package: [(first line, last line), ...]}}``, the line
    ranges of every function (code object) of the package that the row's check entered, in this
    thread or in threads it started.
    """
    package = str(PACKAGE) + os.sep
    coverage = {}
    current = [set()]                                      # the set of the entry being run
    restore = _watch_compiled(package, current)
    try:
        for entry in entries:
            seen = current[0] = set()

            def profile(frame, event, _arg, seen=seen):
                if event == "call" and frame.f_code.co_filename.startswith(package):
                    seen.add(frame.f_code)

            threading.setprofile(profile)
            sys.setprofile(profile)
            try:
                # the matching's second side in this thread: a helper thread started before (or by an earlier entry)
                # would not report its frames to this entry's profile
                with search_threads(1):
                    entry.run(catch=True)
            finally:
                sys.setprofile(None)
                threading.setprofile(None)
            coverage[entry.key] = _ranges(seen, package)
    finally:
        restore()
    return coverage


def _ranges(seen, package):
    """``{path relative to the package: [(first line, last line), ...]}`` of the code objects ``seen``."""
    ranges = {}
    for code in seen:
        lines = [line for _, _, line in code.co_lines() if line is not None] + [code.co_firstlineno]
        ranges.setdefault(code.co_filename[len(package):].replace(os.sep, "/"), []).append((min(lines), max(lines)))
    return ranges


def _watch_compiled(package, current):
    """Make the calls of the package's compiled (numba) functions visible to :func:`trace_ledger`; returns the undo.

    Compiled code runs no Python frames, so the profiler cannot see it.  Each module of the package that
    calls a compiled function by a global name (and defines none itself: a compiled caller needs the
    dispatcher) gets a wrapper that adds, to ``current[0]``, the code of that function and of every compiled
    function it calls by name, transitively.
    """
    try:
        from numba.core.dispatcher import Dispatcher
    except ImportError:                                    # no compiled code to see
        return lambda: None

    def callees(dispatcher):
        codes, todo = set(), [dispatcher]
        while todo:
            py_func = todo.pop().py_func
            if py_func.__code__ in codes:
                continue
            codes.add(py_func.__code__)
            todo.extend(g for g in (py_func.__globals__.get(name) for name in py_func.__code__.co_names)
                        if isinstance(g, Dispatcher))
        return frozenset(codes)

    patched = []
    for module in list(sys.modules.values()):
        space = getattr(module, "__dict__", {})
        if not str(space.get("__file__") or "").startswith(package):
            continue
        found = {name: obj for name, obj in space.items() if isinstance(obj, Dispatcher)}
        if not found or any(obj.py_func.__module__ == module.__name__ for obj in found.values()):
            continue
        for name, dispatcher in found.items():
            def watched(*args, _dispatcher=dispatcher, _codes=callees(dispatcher)):
                current[0].update(_codes)
                return _dispatcher(*args)

            patched.append((space, name, dispatcher))
            space[name] = watched

    def restore():
        for space, name, dispatcher in patched:
            space[name] = dispatcher
    return restore


def _target_lines(mutant: Mutant):
    """The line numbers of the mutant's target, and whether all of them lie inside a function."""
    source = (PACKAGE / mutant.path).read_text()
    body = mutant.old.strip("\n")                   # a target's leading or trailing newline is not a line of it
    start = source.index(mutant.old) + mutant.old.index(body)
    first = source.count("\n", 0, start) + 1
    lines = range(first, first + body.count("\n") + 1)
    functions = [(node.lineno, node.end_lineno) for node in ast.walk(ast.parse(source))
                 if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))]
    inside = all(any(a <= line <= b for a, b in functions) for line in lines)
    return lines, inside


def rows_that_see(mutant: Mutant, coverage: dict):
    """The keys of the rows whose checks call the function the mutant changes (all rows if it is outside one)."""
    lines, inside = _target_lines(mutant)
    if not inside:
        return list(coverage)
    return [key for key, files in coverage.items()
            if any(a <= line <= b for a, b in files.get(mutant.path, []) for line in lines)]


_LEDGER_RUNNER = """
import json, sys
from curvelib.verification.ledger import load_ledger, run_ledger
ledger = load_ledger(sys.argv[1])
rows = set(json.loads(sys.argv[2]))
chosen = [e for e in ledger.entries if e.key in rows]
run_ledger(chosen, catch=True)
print(json.dumps({e.key: e.result.status for e in chosen}))
"""


def _environment(root: Path) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(root) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env["MPLBACKEND"] = "Agg"
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    return env


def _run_one(mutant: Mutant, ledger_path: Path, expected: dict, test_ids: list, repo: Path, rows: list):
    with tempfile.TemporaryDirectory(prefix="curvelib-mutant-") as tmp:
        root = apply_mutant(mutant, Path(tmp))
        env = _environment(root)
        # cwd = the copy's root: `python -c` puts the cwd first on sys.path, so the copy wins.
        run = subprocess.run([sys.executable, "-c", _LEDGER_RUNNER, str(ledger_path), json.dumps(rows)], cwd=root,
                             env=env, capture_output=True, text=True, timeout=600)
        if run.returncode != 0:
            return mutant.name, None, None, f"ledger run failed: {run.stderr.strip().splitlines()[-1:]}"
        statuses = json.loads(run.stdout.strip().splitlines()[-1])
        killed_rows = [key for key, status in statuses.items() if status != expected[key]]
        failing = []
        # The cited tests run only for a mutant the ledger misses: the kill matrix records whether the ledger
        # caught it, and otherwise which tests did (this halves the suite's time).
        if test_ids and not killed_rows:
            # up to the first failure: the kill matrix needs to know that a cited test kills it, and which one
            cmd = [sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", "-o", "addopts=",
                   "--rootdir", str(repo), "-c", str(repo / "pyproject.toml"), *[str(repo / t) for t in test_ids]]
            tests = subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True, timeout=900)
            # pytest names the tests relative to the copy's directory: keep the part from tests/ on
            failing = sorted({re.sub(r"^.*?(?=tests/)", "", line.split()[1].split(" - ")[0])
                              for line in tests.stdout.splitlines() if line.startswith(("FAILED ", "ERROR "))})
            if tests.returncode not in (0, 1):
                return mutant.name, killed_rows, failing, f"pytest exited {tests.returncode}: {tests.stdout[-400:]}"
        return mutant.name, killed_rows, failing, None


def compile_kernels():
    """Call every compiled (numba) kernel of the package once, with the argument types of the library's calls.

    numba caches each compiled kernel in the package's ``__pycache__``; :func:`apply_mutant` copies that
    cache, so the mutants' processes load the kernels (a fraction of a second) instead of compiling them
    (seconds each), except those of the mutated file.
    """
    import numpy as np

    import curvelib as cl
    from curvelib.planar import stiefel

    theta = 2 * np.pi * np.arange(16) / 16
    c1 = np.stack([np.cos(theta), 0.6 * np.sin(theta) + 0.1 * np.cos(3 * theta)], 1)
    c2 = np.stack([1.2 * np.cos(theta) + 0.1 * np.sin(2 * theta), 0.8 * np.sin(theta)], 1)
    for closed in (True, False):
        cl.metric(c1, c2, c2, closed=closed)
    cl.distance(c1, c2)                                             # 16 edges: the sweep, the descent, the scan
    cl.distance(c1, c2, modulo_rotations=True, modulo_starting_point=True)
    for closed in (True, False):                                    # the matching's loops (shape space)
        cl.distance(c1, c2[:12], closed=closed, modulo_rotations=True, modulo_reparametrization=True)
    cl.distance(c1, c2, closed=False)
    cl.planar.planar_distance(c1, c2, closed=False)
    for closed in (True, False):                                    # the elastic family's kernel
        cl.geodesic_acceleration(c1, c2, closed=closed, a=1.0, b=0.5)
    from curvelib.geodesic import AccelerationKernel

    c, u = c1 - c1.mean(0), c2 - c2.mean(0)                         # Theorem 4.8's: each layout and dtype used
    cl.geodesic_acceleration(c, u)
    for dtype in (float, complex):
        AccelerationKernel(2, 16, True, dtype)(np.ascontiguousarray(c.T, dtype), np.ascontiguousarray(u.T, dtype))
    Y1, Y2 = (np.linalg.qr(c)[0] for c in (c1, c2))
    logs = stiefel.frame_logs((Y1.T @ Y2)[None])
    stiefel.stiefel_log(Y1, Y2, hint=(logs.phi[0], logs.ku[0], logs.kv[0]))
    logs.gradient()


def run_mutants(ledger, ledger_path, *, tests=True, workers=2, mutants=None, coverage=None) -> KillMatrix:
    """Run every mutant against the ledger (and the tests it cites); returns the kill matrix.

    ``ledger`` is the loaded :class:`~curvelib.verification.ledger.Ledger` (its rows' expected
    statuses are the reference), ``ledger_path`` its file.  ``workers`` mutants run at once.
    ``coverage`` (from :func:`trace_ledger`) restricts each mutant to :func:`rows_that_see` it;
    without it every mutant runs every row.
    """
    repo = Path(ledger_path).resolve().parents[1]
    expected = {e.key: e.expect for e in ledger.entries}
    test_ids = sorted({t for e in ledger.entries for t in e.tests}) if tests else []
    compile_kernels()
    matrix = KillMatrix(rows=[e.key for e in ledger.entries])
    chosen = MUTANTS if mutants is None else [m for m in MUTANTS if m.name in mutants]
    every_row = [e.key for e in ledger.entries]
    for m in chosen:
        matrix.rows_run[m.name] = every_row if coverage is None else rows_that_see(m, coverage)
    with ThreadPoolExecutor(max_workers=workers) as pool:
        for name, rows, failing, error in pool.map(
                lambda m: _run_one(m, Path(ledger_path).resolve(), expected, test_ids, repo, matrix.rows_run[m.name]),
                chosen):
            matrix.by_ledger[name], matrix.by_tests[name] = rows or [], failing or []
            if error:
                matrix.errors[name] = error
    return matrix
