"""The Examples sections of curvelib's docstrings run as tests (doctest, on every module of the package)."""

import doctest
import importlib
import pkgutil

import pytest

import curvelib

MODULES = sorted(name for _, name, _ in pkgutil.walk_packages(curvelib.__path__, "curvelib.")
                 if not name.endswith("__main__"))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE, verbose=False)
    assert result.failed == 0, f"{name}: {result.failed} of {result.attempted} doctest examples failed"


def test_the_main_functions_have_examples():
    """A guard that the examples exist (a module without any would pass the test above trivially)."""
    finder = doctest.DocTestFinder()
    documented = {t.name.split(".")[-1] for name in MODULES for t in finder.find(importlib.import_module(name))
                  if t.examples}
    expected = {"metric", "momentum", "cometric", "extended_cometric", "velocity", "edge_lengths", "d_s_inverse",
                "geodesic_acceleration", "AccelerationKernel", "shoot", "shoot_hamiltonian", "exact_planar_geodesic",
                "winding_number", "subdivide", "gaussian_kernel", "smooth_geodesic_acceleration", "centroid",
                "horizontal_projection", "geodesic_between"}
    assert expected <= documented, f"missing examples: {sorted(expected - documented)}"
