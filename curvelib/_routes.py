r"""The options of a distance, parsed once, and the one decision of which route computes it.

A distance between two polygons (:func:`curvelib.distance`, :func:`curvelib.geodesic_between`,
:func:`curvelib.distance_matrix`, :func:`curvelib.planar.planar_distance`) is computed by one of six
routes:

- ``reparametrization``: planar polygons modulo reparametrization, the matching found and the exact distance to the
  registered polygon by one of the exact routes below (:mod:`curvelib.planar.shape_space`);
- ``open``: open planar polygons, the line times the sphere of lifts (:mod:`curvelib.planar.open_curves`);
- ``open modulo rotations``: the same, the rotation found with the signs (:mod:`curvelib.planar.open_curves`);
- ``stiefel``: closed planar polygons, the Stiefel sign search (:mod:`curvelib.planar.sign_search`);
- ``grassmann``: closed planar polygons modulo rotations (:mod:`curvelib.planar.alignment`);
- ``shooting``: any ``d``, Newton-GMRES on the endpoint map (:mod:`curvelib.shooting`).

:func:`parse_options` checks every option once, resolves ``method="auto"`` and ``sign_search="auto"``
and names the route (:func:`choose_route`, the only place that decides it); the callers look the route
up in their table (:data:`curvelib.distances.ROUTES`, which extends :data:`curvelib.planar.EXACT_ROUTES`), whose
entries are :class:`Route` s.
Parsed options are cached by their values and the polygons' shape, so a call with the same options
costs one dictionary look-up.

A new route (a quotient, a metric) plugs in here: a name returned by :func:`choose_route` for the
options that select it, and an entry ``name -> Route(solve, number)`` in the table.
"""

from __future__ import annotations

from typing import NamedTuple

from ._validation import as_vertex_field, check_bool

__all__ = ["DistanceOptions", "Route", "parse_options", "choose_route", "has_exact_form", "cached_options", "EXHAUSTIVE_UP_TO",
           "ROUTE_NAMES"]

#: ``sign_search="auto"`` searches every sign pattern up to this many edges (closed curves).
EXHAUSTIVE_UP_TO = 12
#: Exhaustive sign searches beyond this many edges are refused (2^n patterns).
EXHAUSTIVE_LIMIT = 20

ROUTE_NAMES = ("open", "open modulo rotations", "stiefel", "grassmann", "shooting", "reparametrization")

#: The options of the shooting method (and of ``fallback=True``), with their defaults.
SHOOTING_DEFAULTS = {"tol": 1e-10, "max_iter": 25, "u0": None}


class Route(NamedTuple):
    """An entry of a table of routes: ``solve(pair, options)`` returns the route's solution (the number, what the
    quotients chose, the geodesic on request); ``number(pair, options)``, where given, returns the distance alone (a
    float) when that is cheaper, or ``None`` where ``solve`` must say what happened."""

    solve: object
    number: object = None


class DistanceOptions(NamedTuple):
    """Validated options of a distance and the route that computes it (:func:`parse_options`)."""

    route: str
    closed: bool
    scale_invariant: bool
    modulo_rotations: bool
    modulo_scaling: bool
    modulo_starting_point: bool
    sign_search: str            # "explicit" (open curves), "exhaustive" or "sweep" (closed), "none" (shooting)
    check_collapse: bool
    fallback: bool              # shoot where the exact route fails
    tol: float
    max_iter: int
    u0: object                  # the shooting method's first guess, (n, d) or None
    modulo_reparametrization: bool = False
    modulo_reversal: bool = False   # with modulo_reparametrization: orientation-reversing reparametrizations too


def has_exact_form(d: int, n: int, closed: bool, modulo_rotations: bool) -> bool:
    r"""Whether polygons of ``n`` vertices in :math:`\mathbb R^d` have an exact (closed-form) distance route.

    Planar ones do, except closed triangles without the rotation quotient (their frames span
    :math:`\mathbb R^3`, whose Stiefel manifold is not totally geodesic in that of :math:`\mathbb R^4` for distances).
    """
    return d == 2 and (not closed or modulo_rotations or n >= 4)


def choose_route(d: int, n: int, closed: bool, modulo_rotations: bool, method: str,
                 modulo_reparametrization: bool = False) -> str:
    """The route of a distance between polygons of ``n`` vertices in R^d (module docstring): the one decision."""
    if modulo_reparametrization:
        if d != 2:
            raise ValueError(f"modulo_reparametrization needs planar polygons (shape (n, 2)), got d = {d}")
        if method == "shooting":
            raise ValueError("modulo_reparametrization needs the exact planar forms (method='auto' or 'exact'): the "
                             "distance to each registered polygon is a closed form")
        return "reparametrization"
    exact = has_exact_form(d, n, closed, modulo_rotations)
    if method == "exact" and not exact:
        raise ValueError("method='exact' needs planar polygons (d = 2), and closed ones need n >= 4 vertices unless "
                         "modulo_rotations=True; use method='shooting'")
    if method == "shooting" or not exact:
        return "shooting"
    if not closed:
        return "open modulo rotations" if modulo_rotations else "open"
    return "grassmann" if modulo_rotations else "stiefel"


def parse_options(n: int, d: int, *, closed=True, scale_invariant=True, modulo_rotations=False, modulo_scaling=False,
                  modulo_starting_point=False, method="auto", sign_search="auto", check_collapse=False, fallback=False,
                  tol=None, max_iter=None, u0=None, modulo_reparametrization=False,
                  modulo_reversal=False) -> DistanceOptions:
    """Check every option of a distance between polygons ``(n, d)`` once; resolve ``auto``; name the route.

    Options that steer only the shooting method (``tol``, ``max_iter``, ``u0``) are refused on an exact
    route unless ``fallback=True`` (they would change nothing); ``sign_search`` is ignored where the
    signs are explicit (open curves) or absent (shooting), ``check_collapse`` on the shooting route
    (which stops at a collapse by itself).  ``modulo_reparametrization`` (planar polygons) implies the starting
    point for closed curves (the reparametrizations of the circle include its rotations) and allows polygons with
    different numbers of vertices (``n`` is then the first one's); ``modulo_reversal`` adds the orientation-reversing
    ones.
    """
    closed = check_bool(closed, "closed")
    scale_invariant = check_bool(scale_invariant, "scale_invariant")
    modulo_rotations = check_bool(modulo_rotations, "modulo_rotations")
    modulo_scaling = check_bool(modulo_scaling, "modulo_scaling")
    modulo_starting_point = check_bool(modulo_starting_point, "modulo_starting_point")
    check_collapse = check_bool(check_collapse, "check_collapse")
    fallback = check_bool(fallback, "fallback")
    modulo_reparametrization = check_bool(modulo_reparametrization, "modulo_reparametrization")
    modulo_reversal = check_bool(modulo_reversal, "modulo_reversal")
    if modulo_reversal and not modulo_reparametrization:
        raise ValueError("modulo_reversal (orientation-reversing reparametrizations) needs modulo_reparametrization=True")
    if not isinstance(method, str) or method not in ("auto", "shooting", "exact"):
        raise ValueError(f"method must be 'auto', 'shooting' or 'exact', got {method!r}")
    if not isinstance(sign_search, str) or sign_search not in ("auto", "exhaustive", "sweep"):
        raise ValueError(f"sign_search must be 'auto', 'exhaustive' or 'sweep', got {sign_search!r}")
    if modulo_starting_point and not closed:
        raise ValueError("modulo_starting_point needs closed curves (an open curve has a first vertex)")
    route = choose_route(d, n, closed, modulo_rotations, method, modulo_reparametrization)
    if modulo_reparametrization:
        if n < (4 if closed else 2):
            raise ValueError(f"modulo_reparametrization needs closed polygons of at least 4 vertices (open: 2), got n = {n}")
        if fallback:
            raise ValueError("fallback=True shoots where an exact route fails; modulo_reparametrization has no shooting "
                             "method to fall back on")
        modulo_starting_point = closed                          # Diff(S^1) turns the circle
    if modulo_scaling and not scale_invariant:
        raise ValueError("modulo_scaling needs scale_invariant=True: scaling is an isometry of G only")
    if route == "shooting" and (modulo_scaling or modulo_starting_point):
        raise ValueError("modulo_scaling and modulo_starting_point need the exact planar forms (planar polygons, "
                         "method='auto' or 'exact')")
    if fallback and (modulo_scaling or modulo_starting_point):
        raise ValueError("fallback=True shoots where the exact route fails, and the shooting method takes neither "
                         "modulo_scaling nor modulo_starting_point")
    given = [name for name, value in (("tol", tol), ("max_iter", max_iter), ("u0", u0)) if value is not None]
    if given and route != "shooting" and not fallback:
        raise ValueError(f"{', '.join(given)} steer{'s' if len(given) == 1 else ''} the shooting method, and this "
                         f"distance takes the exact route '{route}' (a closed form, no tolerance or iteration): "
                         "pass method='shooting', or fallback=True to shoot where the exact route fails")
    if tol is None:
        tol = SHOOTING_DEFAULTS["tol"]
    elif isinstance(tol, bool) or not isinstance(tol, (int, float)) or not 0 < tol < 1:
        raise ValueError(f"tol must be a number in (0, 1), got {tol!r}")
    if max_iter is None:
        max_iter = SHOOTING_DEFAULTS["max_iter"]
    elif isinstance(max_iter, bool) or not isinstance(max_iter, int) or max_iter < 0:
        raise ValueError(f"max_iter must be an integer >= 0, got {max_iter!r}")
    if u0 is not None:
        u0 = as_vertex_field(u0, (n, d), "u0", of="c1")
    if route == "reparametrization":
        pass                                                    # resolved per registered polygon (its own n)
    elif route in ("stiefel", "grassmann"):
        if sign_search == "auto":
            sign_search = "exhaustive" if n <= EXHAUSTIVE_UP_TO else "sweep"
        if route == "stiefel" and sign_search == "exhaustive" and n > EXHAUSTIVE_LIMIT:
            raise ValueError(f"sign_search='exhaustive' needs n <= {EXHAUSTIVE_LIMIT} edges (2^n patterns), got n = {n}")
    else:
        sign_search = "explicit" if route.startswith("open") else "none"
    fallback = fallback and route != "shooting"                # the shooting route has nothing to fall back on
    return DistanceOptions(route=route, closed=closed, scale_invariant=scale_invariant, modulo_rotations=modulo_rotations,
                           modulo_scaling=modulo_scaling, modulo_starting_point=modulo_starting_point,
                           sign_search=sign_search, check_collapse=check_collapse, fallback=fallback, tol=float(tol),
                           max_iter=int(max_iter), u0=u0, modulo_reparametrization=modulo_reparametrization,
                           modulo_reversal=modulo_reversal)


_CACHE: dict = {}


def cached_options(key, n, d):
    """:func:`parse_options` for ``key = (closed, scale_invariant, modulo_rotations, modulo_scaling,
    modulo_starting_point, method, sign_search, check_collapse, fallback, modulo_reparametrization, modulo_reversal)``
    (every flag a bool, both strings str: the caller checks), remembered per ``(key, n, d)``."""
    options = _CACHE.get((key, n, d))
    if options is None:
        options = parse_options(n, d, closed=key[0], scale_invariant=key[1], modulo_rotations=key[2],
                                modulo_scaling=key[3], modulo_starting_point=key[4], method=key[5], sign_search=key[6],
                                check_collapse=key[7], fallback=key[8], modulo_reparametrization=key[9],
                                modulo_reversal=key[10])
        if len(_CACHE) > 4096:
            _CACHE.clear()
        _CACHE[(key, n, d)] = options
    return options
