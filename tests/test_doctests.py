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


def _attribute_docs():
    """``(where, docstring)`` of what the API pages render as attributes: every ``#:`` comment of the package (its
    lines joined as Sphinx reads them) and the docstrings of the properties and named-tuple fields of its classes."""
    import inspect
    import re
    from pathlib import Path

    root = Path(curvelib.__file__).parent
    for path in sorted(root.rglob("*.py")):
        for block in re.finditer(r"(?:^[ \t]*#: ?.*\n)+", path.read_text(), re.M):
            lines = [re.sub(r"^[ \t]*#: ?", "", line) for line in block.group(0).splitlines()]
            yield f"{path.relative_to(root)}:{block.group(0).splitlines()[0].strip()[:40]}", "\n".join(lines)
    seen = set()
    for name in MODULES:
        for _, cls in inspect.getmembers(importlib.import_module(name), inspect.isclass):
            if not cls.__module__.startswith("curvelib") or cls in seen:      # each class once (modules re-export)
                continue
            seen.add(cls)
            for attribute, value in vars(cls).items():
                if (isinstance(value, property) or type(value).__name__ == "_tuplegetter") and value.__doc__:
                    yield f"{cls.__module__}.{cls.__name__}.{attribute}", value.__doc__


def test_attribute_docs_are_not_read_as_types():
    """napoleon takes the text before the first ": " of an attribute's first line for its type ("Threads of the search:
    with 2, ..." was rendered as "Type: Threads of the search"): no attribute documentation of the package starts so,
    checked with napoleon itself, as the book's build reads it (numpy style)."""
    from sphinx.ext.napoleon import Config
    from sphinx.ext.napoleon.docstring import NumpyDocstring

    config = Config(napoleon_numpy_docstring=True, napoleon_google_docstring=False)
    docs = list(_attribute_docs())
    assert len(docs) > 100                                         # the guard: the collection finds them
    # napoleon reads an attribute's first line as "type: text" only with the attribute's name given
    rendered = [(where, str(NumpyDocstring(doc, config, what="attribute", name="x", obj=None))) for where, doc in docs]
    typed = [where for where, text in rendered if any(line.startswith(":type:") for line in text.splitlines())]
    assert not typed, f"documentation read as a type (rephrase the text before the first ': '): {typed}"
