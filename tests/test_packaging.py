"""pyproject.toml, environment.yml and constraints.txt describe the same environment."""

import re
import sys
from pathlib import Path

import pytest
import yaml
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    tomllib = pytest.importorskip("tomli")

ROOT = Path(__file__).resolve().parents[1]


def pyproject_requirements():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    reqs = [Requirement(r) for r in project["dependencies"]]
    for extra in project["optional-dependencies"].values():
        reqs += [Requirement(r) for r in extra]
    return {canonicalize_name(r.name): r for r in reqs}


def conda_pins():
    env = yaml.safe_load((ROOT / "environment.yml").read_text())
    pins = {}
    for dep in env["dependencies"]:
        if isinstance(dep, str):
            name, _, version = dep.partition("=")
            pins[canonicalize_name(name)] = version.lstrip("=")
        elif isinstance(dep, dict):  # the pip: section, for packages conda-forge does not have
            for line in dep.get("pip", []):
                m = re.match(r"^([A-Za-z0-9_.\-]+)==(\S+)", line)
                if m:
                    pins[canonicalize_name(m.group(1))] = m.group(2)
    return pins


def constraint_pins():
    pins = {}
    for line in (ROOT / "constraints.txt").read_text().splitlines():
        m = re.match(r"^([A-Za-z0-9_.\-]+)==(\S+)$", line.strip())
        if m:
            pins[canonicalize_name(m.group(1))] = m.group(2)
    return pins


def test_every_dependency_is_in_environment_yml_with_the_pinned_version():
    reqs, conda, pip = pyproject_requirements(), conda_pins(), constraint_pins()
    for name, req in reqs.items():
        assert name in conda, f"{name} is in pyproject.toml but not in environment.yml"
        assert name in pip, f"{name} is in pyproject.toml but not pinned in constraints.txt"
        assert conda[name] == pip[name], f"{name}: environment.yml pins {conda[name]}, constraints.txt {pip[name]}"
        assert req.specifier.contains(pip[name], prereleases=True), f"{name}=={pip[name]} violates {req}"


def test_environment_yml_has_nothing_extra():
    extra = set(conda_pins()) - set(pyproject_requirements()) - {"python", "pip"}
    assert not extra, f"environment.yml lists packages that pyproject.toml does not: {sorted(extra)}"


def test_jupyter_book_is_version_1():
    assert constraint_pins()["jupyter-book"].startswith("1.")


def test_the_core_imports_neither_matplotlib_nor_ipywidgets():
    """`import curvelib` needs numpy, scipy and numba only; plotting and widgets load on first use."""
    import subprocess
    code = ("import sys, curvelib, curvelib.verification; "
            "print(sorted(m for m in ('matplotlib', 'ipywidgets', 'IPython') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]", f"the core loaded {out.strip()}"
    lazy = subprocess.run([sys.executable, "-c", "import sys, curvelib; curvelib.plotting; print('matplotlib' in sys.modules)"],
                          capture_output=True, text=True, check=True).stdout
    assert lazy.strip() == "True"


def test_core_dependencies_are_numpy_scipy_and_numba():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert sorted(canonicalize_name(Requirement(r).name) for r in project["dependencies"]) == ["numba", "numpy", "scipy"]
    plot = {canonicalize_name(Requirement(r).name) for r in project["optional-dependencies"]["plot"]}
    assert plot == {"matplotlib", "ipywidgets"}
    parallel = {canonicalize_name(Requirement(r).name) for r in project["optional-dependencies"]["parallel"]}
    assert parallel == {"threadpoolctl", "tqdm"}
    for extra in ("book", "test"):
        names = {canonicalize_name(Requirement(r).name) for r in project["optional-dependencies"][extra]}
        assert plot <= names, f"the {extra} extra must include the plot extra"
        assert parallel <= names, f"the {extra} extra must include the parallel extra"
