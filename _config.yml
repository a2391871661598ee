# Jupyter Book 1.x configuration.  The book root is the repository root; only the
# files listed in _toc.yml are built.
title: "Solitons of the scale-invariant H¹ metric on curves"
author: "The curvelib authors"
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [_build, .venv, .pytest_cache, .hypothesis, "**.ipynb_checkpoints", README.md, tests, benchmarks, curvelib, .ci, .github]

execute:
  # `make book` runs every notebook first, on all cores, into the cache read here
  # (book/_ext/execute_notebooks.py clears it, so every build runs every notebook once)
  execute_notebooks: cache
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

bibtex_bibfiles:
  - book/references.bib

# Where the book is published.  Set repository.url (and branch) here, in this one place,
# when you publish: the repository button and the launch buttons (Binder, Colab) read it.
# While it is empty the book shows neither (book/_ext/book_assets.py).  See README.md, "Publishing".
repository:
  url: ""
  branch: main
  path_to_book: ""

html:
  use_repository_button: false   # book/_ext/book_assets.py turns it on once repository.url is set
  use_issues_button: false
  use_edit_page_button: false
  home_page_in_navbar: true
  use_multitoc_numbering: true

launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: https://mybinder.org
  colab_url: https://colab.research.google.com
  thebe: false

sphinx:
  local_extensions:
    book_assets: book/_ext
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
  config:
    nb_execution_show_tb: true
    nb_render_markdown_format: myst   # tables in Markdown outputs
    # No widget JavaScript from a CDN: the explorers need a kernel anyway (JupyterLab, Binder).
    # Their outputs also carry an SVG of the first view, which the static page shows instead.
    nb_ipywidgets_js: {}
    nb_mime_priority_overrides: [["html", "application/vnd.jupyter.widget-view+json", null]]
    napoleon_numpy_docstring: true
    napoleon_google_docstring: false
    autodoc_member_order: bysource
    autodoc_typehints: none
    suppress_warnings: ["mystnb.unknown_mime_type"]
    bibtex_reference_style: label    # [1] in the text, [1] in the list: one style
    bibtex_default_style: plain
    html_static_path: [book/_static]
    html_css_files: [custom.css]
    math_numfig: true
    numfig: true
    # The book's own figures are numbered per chapter and labelled as the book's, so that they
    # cannot be mistaken for the paper's Figures 1-4 (or its equations (1), (2) for ours).
    numfig_secnum_depth: 1
    numfig_format: {figure: "Book figure %s", table: "Book table %s", code-block: "Listing %s", section: "Section %s"}
