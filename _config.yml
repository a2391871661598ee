# Jupyter Book 1.x configuration.  The book root is the repository root; only the
# files listed in _toc.yml are built.
title: "Solitons of the H¹ metric on curves"
author: "The curvelib authors"
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [_build, .venv, .pytest_cache, .hypothesis, "**.ipynb_checkpoints", README.md, tests, benchmarks, curvelib, .ci, .github]

execute:
  execute_notebooks: force   # every build runs every notebook
  timeout: 300               # seconds per cell
  allow_errors: false
  raise_on_error: true       # a failing cell fails the build
  stderr_output: show

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - dollarmath
    - linkify
    - substitution

sphinx:
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
  config:
    nb_execution_show_tb: true
    nb_render_markdown_format: myst   # tables in Markdown outputs
    napoleon_numpy_docstring: true
    napoleon_google_docstring: false
    autodoc_member_order: bysource
    autodoc_typehints: none
    suppress_warnings: ["mystnb.unknown_mime_type"]
