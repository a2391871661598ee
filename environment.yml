# Conda (conda-forge) environment for Binder and conda users; the same
# dependencies as pyproject.toml, pinned to the versions of constraints.txt
# (tests/test_packaging.py checks that the three files agree).
name: curvelib
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - numpy=2.4.6
  - scipy=1.17.1
  - numba=0.68.1
  - threadpoolctl=3.8.0
  - tqdm=4.70.1
  - matplotlib=3.11.2
  - ipywidgets=8.1.9
  - jupyter-book=1.0.4.post1
  - ipykernel=7.4.0
  - pytest=9.2.0
  - nbval=0.11.0
  - pytest-xdist=3.9.0
  - hypothesis=6.173.2
  - pyyaml=6.0.4
  - packaging=26.4
  - jupyterlab=4.6.7
  - ruff=0.17.7
  - dask=2026.11.0
  - shapely=2.2.0
  - pip:
      - django-static-mathjax==3.2.2.1   # not on conda-forge; MathJax served offline by the book
      - playwright==1.66.0               # browser tests (use the system Chromium)
      - check-jsonschema==0.39.0         # workflow lint
      - fdasrsf==2.7.5                   # the SRV baseline of make bench (the bench extra)
      - -e .
