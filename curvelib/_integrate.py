"""One wrapper around :func:`scipy.integrate.solve_ivp` for every shooting function.

It evaluates the solution at the requested times, stops at an optional terminal
edge-collapse event, maps the solver's outcome to the statuses the results report
(``"completed"``, ``"edge_collapse"``, ``"solver_failure"``) and never returns
non-finite states.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp


@dataclass
class Integration:
    """Output of :func:`integrate`: states ``y`` of shape ``(T, size)`` at times ``t`` of shape ``(T,)``."""

    t: np.ndarray
    y: np.ndarray
    status: str
    message: str
    t_stop: float
    nfev: int
    solver: object


def check_tolerances(rtol, atol) -> None:
    if not (np.isfinite(rtol) and rtol > 0 and np.isfinite(atol) and np.all(np.asarray(atol) > 0)):
        raise ValueError(f"rtol and atol must be finite and > 0, got rtol={rtol}, atol={atol}")


def integrate(rhs, t, y0, *, rtol, atol, method, edge_lengths=None, collapse_tol=1e-8, **options) -> Integration:
    """Integrate ``y' = rhs(t, y)`` from ``y0`` at ``t[0]`` and sample it at the times ``t``.

    ``edge_lengths(y) -> (n,)``, if given, defines the terminal event "the shortest edge falls
    below ``collapse_tol`` times the length" (the curve leaves the immersions).
    """
    if t.size == 1:
        return Integration(t, y0[None, :], "completed", "only the initial time was requested", float(t[0]), 0, None)
    events = None
    if edge_lengths is not None:
        def events(_t, y):
            ell = edge_lengths(y)
            return ell.min() / ell.sum() - collapse_tol

        events.terminal, events.direction = True, -1
    sol = solve_ivp(rhs, (t[0], t[-1]), y0, method=method, t_eval=t, rtol=rtol, atol=atol, events=events, **options)
    ts, ys = np.asarray(sol.t), sol.y.T
    if sol.status == 1:
        t_stop = float(sol.t_events[0][0])
        status = "edge_collapse"
        message = (f"an edge collapsed at t = {t_stop:.6g} (shortest edge < {collapse_tol:g} x length): "
                   "the curve leaves the immersions")
    elif sol.status == 0:
        status, message, t_stop = "completed", "all requested times reached", float(ts[-1])
    else:
        status, message = "solver_failure", f"solve_ivp failed: {sol.message}"
        t_stop = float(ts[-1]) if ts.size else float(t[0])
    finite = np.all(np.isfinite(ys), axis=1)
    if not finite.all():  # never hand out NaNs: keep the states before the first non-finite one
        k = int(np.argmin(finite))
        ts, ys = ts[:k], ys[:k]
        status, message = "solver_failure", "non-finite values produced; truncated before them"
        t_stop = float(ts[-1]) if ts.size else float(t[0])
    return Integration(ts, ys, status, message, t_stop, int(sol.nfev), sol)
