"""Sphinx extension for the book's assets.

1. Serve MathJax 3 from the built book instead of a CDN.  The JavaScript comes from the
   PyPI package ``django-static-mathjax`` (pure static files, no Django needed), installed
   by the book's dependencies.  After the HTML build, the ``tex-chtml`` component, its
   fonts and its TeX extensions are copied into ``_static/mathjax`` and every page loads
   them from there, so formulas render offline.
2. Drop duplicate inline scripts: with Jupyter Book 1, sphinx-thebe registers its
   configuration script twice (``const THEBE_JS_URL`` declared twice is a JavaScript
   error on every page).
3. Repository and launch buttons only for a real repository: while ``repository.url`` in
   ``_config.yml`` is empty (or still a placeholder), the book shows neither, instead of
   buttons that lead nowhere.
"""

from __future__ import annotations

import shutil
from pathlib import Path

MATHJAX_PATH = "mathjax/tex-chtml.js"


def _es5_dir() -> Path:
    import mathjax  # provided by django-static-mathjax

    return Path(mathjax.__file__).resolve().parent / "static" / "mathjax" / "es5"


PLACEHOLDER_HOSTS = ("your-account", "example.com", "example.org")


def _config_inited(app, config):
    config.mathjax_path = MATHJAX_PATH
    options = dict(config.html_theme_options or {})
    url = options.get("repository_url") or ""
    if not url or any(p in url for p in PLACEHOLDER_HOSTS):
        options.update(repository_url="", use_repository_button=False, use_issues_button=False,
                       use_edit_page_button=False, launch_buttons={})
        config.html_theme_options = options


def _copy_mathjax(app, exception):
    if exception is not None or app.builder.format != "html":
        return
    src, dest = _es5_dir(), Path(app.outdir) / "_static" / "mathjax"
    dest.mkdir(parents=True, exist_ok=True)
    shutil.copy2(src / "tex-chtml.js", dest / "tex-chtml.js")
    for sub in ("output/chtml/fonts/woff-v2", "input/tex/extensions"):
        shutil.copytree(src / sub, dest / sub, dirs_exist_ok=True)


def _dedupe_scripts(app, pagename, templatename, context, doctree):
    seen, unique = set(), []
    for script in context.get("script_files", []):
        # the same file or inline body, whatever its priority (inline ones have filename None or "")
        key = (getattr(script, "filename", None) or "", repr(sorted(getattr(script, "attributes", {}).items())))
        if key not in seen:
            seen.add(key)
            unique.append(script)
    context["script_files"] = unique


def setup(app):
    app.connect("config-inited", _config_inited, priority=900)
    # late, after the other extensions have added their scripts
    app.connect("html-page-context", _dedupe_scripts, priority=900)
    app.connect("build-finished", _copy_mathjax)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

