"""The package's shape: layers that import only downwards (no cycle), the route of a distance decided in one place,
and a public boundary that validates once and reaches the route in a few calls."""

import ast
import sys
from pathlib import Path

import numpy as np

import curvelib as cl
from curvelib.verification.mutants import module_name, package_imports

PACKAGE = Path(cl.__file__).parent

#: Each module's layer: a module may import from its own layer or lower ones, never from a higher one.
LAYERS = [
    # 0: private kernels, checks and validated values
    {"_validation", "_kernels", "_compiled", "_integrate", "_segment_sweep", "_pairs", "_routes", "planar._quaternions",
     "planar._compiled_stiefel", "planar._compiled_matching", "_compiled_elastic", "_compiled_geodesic", "_boundary"},
    # 1: the paper's objects on polygons in R^d
    {"operators", "metric", "conservation", "geodesic", "hamiltonian", "rotations", "unscaled", "smooth", "solitons",
     "examples", "topology", "lddmm", "outlines", "datasets", "datasets.make_cells", "elastic"},
    # 2: the planar geometry of Section 7
    {"planar.lift", "planar.sphere", "planar.stiefel", "planar.grassmann", "planar.signs", "planar.exact_geodesic",
     "planar.exact_smooth", "planar.matching", "planar.elastic_open"},
    # 3: the distance routes
    {"planar.solution", "planar.open_curves", "planar.sign_search", "planar.alignment", "planar.exact", "planar",
     "shooting", "planar.shape_space"},
    # 4: the public face of distances and the statistics on top of them
    {"distances", "statistics"},
    # 5: studies, figures, checks and the package's face
    {"convergence", "plotting", "widgets", "verification", "verification.dense", "verification.checks",
     "verification.ledger", "verification.mutants", "verification.__main__", "verification.stiefel_references",
     "verification.twins", "verification.matching_reference", "verification.total_geodesy",
     "verification.checks.section1",
     "verification.checks._common", "verification.checks.curves", "verification.checks.section4",
     "verification.checks.section5", "verification.checks.section6", "verification.checks.section7",
     "verification.checks.appendix_b", ""},
]


def layer_of(name):
    for k, layer in enumerate(LAYERS):
        if name in layer:
            return k
    raise AssertionError(f"curvelib.{name} has no layer in tests/test_architecture.py: give it one")


def test_every_import_goes_down_or_sideways():
    upward = [(a, b) for a, targets in package_imports().items() for b in targets if layer_of(b) > layer_of(a)]
    assert not upward, f"imports from a lower layer up: {upward}"


def test_there_is_no_import_cycle():
    graph = package_imports()
    state, stack = {}, []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                raise AssertionError(f"import cycle: {' -> '.join(stack[stack.index(nxt):] + [nxt])}")
            if nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            visit(node)


def test_the_route_is_decided_in_one_place():
    """Only ``curvelib._routes`` compares a route (``choose_route`` names it); everywhere else the parsed options' route
    is a key of a table (``ROUTES[options.route]``), never tested with ``==`` or ``in``."""
    from curvelib._routes import ROUTE_NAMES

    deciding = set()
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Compare) and any(isinstance(x, ast.Attribute) and x.attr == "route"
                                                     for x in [node.left, *node.comparators]):
                deciding.add(module_name(path))
    assert deciding <= {"_routes"}, f"modules that decide a route themselves: {sorted(deciding - {'_routes'})}"
    assert set(cl.distances.ROUTES) == set(ROUTE_NAMES) and set(cl.planar.EXACT_ROUTES) < set(ROUTE_NAMES)


def calls_before_the_route(fn, *args, **kwargs):
    """The Python calls (and the changes of module between them) from entering ``fn`` to entering a route of the table."""
    routes = {f.__code__ for route in cl.distances.ROUTES.values() for f in route if f is not None}
    fn(*args, **kwargs)                                       # warm: compiled kernels loaded, options cached
    events = []

    def profile(frame, event, _arg):
        if event == "call":
            events.append(frame.f_code)

    sys.setprofile(profile)
    try:
        fn(*args, **kwargs)
    finally:
        sys.setprofile(None)
    k = next(i for i, code in enumerate(events) if code in routes)
    before = events[:k + 1]
    changes = sum(a.co_filename != b.co_filename for a, b in zip(before, before[1:]))
    return k, changes, [f"{Path(c.co_filename).name}:{c.co_name}" for c in before]


def test_a_distance_reaches_its_route_in_a_few_calls(rng):
    """On clean numpy input the public ``distance`` validates both polygons in one compiled pass and calls the route:
    at most 6 Python calls and 3 changes of module before it (18 and 13 before the validated values)."""
    n = 16
    theta = 2 * np.pi * np.arange(n) / n
    c1 = np.stack([np.cos(theta), np.sin(theta)], 1) + 0.1 * rng.normal(size=(n, 2))
    c2 = np.stack([np.cos(theta), 0.5 * np.sin(theta)], 1) + 0.1 * rng.normal(size=(n, 2))
    for options in ({}, {"modulo_rotations": True}, {"closed": False}, {"modulo_rotations": True, "modulo_scaling": True,
                                                                         "modulo_starting_point": True}):
        calls, changes, trace = calls_before_the_route(cl.distance, c1, c2, **options)
        assert calls <= 6 and changes <= 3, (options, trace)
