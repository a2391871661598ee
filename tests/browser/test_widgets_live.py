"""Live widgets: each notebook with an explorer, run in JupyterLab, driven in headless Chromium.

A JupyterLab server is started on localhost for the session (and stopped after it); for
each notebook the test opens it, runs all cells from the Run menu, waits for the
explorer's sliders, moves the first slider with the keyboard and asserts that the
explorer's figure changed.
"""

import json
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest
from browser_support import ROOT, SCREENSHOTS

BOOK = ROOT / "book"
WIDGET_NOTEBOOKS = sorted(p.name for p in BOOK.glob("*.ipynb")
                          if "Explorer(" in "".join("".join(c["source"]) for c in json.loads(p.read_text())["cells"]))
TOKEN = "curvelib-test"


@pytest.fixture(scope="session")
def lab(tmp_path_factory):
    pytest.importorskip("jupyterlab", reason="jupyterlab is not installed (pip install -e .[test])")
    # A fresh workspace, and every cell rendered (JupyterLab 4 only renders the cells in view).
    settings = tmp_path_factory.mktemp("lab-settings")
    tracker = settings / "@jupyterlab" / "notebook-extension"
    tracker.mkdir(parents=True)
    (tracker / "tracker.jupyterlab-settings").write_text(json.dumps({"windowingMode": "none"}))
    docmanager = settings / "@jupyterlab" / "docmanager-extension"
    docmanager.mkdir(parents=True)
    (docmanager / "plugin.jupyterlab-settings").write_text(json.dumps({"autosave": False}))
    # Work on a copy: nothing the session does can touch the notebooks of the repository.
    root = tmp_path_factory.mktemp("lab-root")
    for nb in BOOK.glob("*.ipynb"):
        shutil.copy2(nb, root / nb.name)
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    log = open(ROOT / "_build" / "jupyterlab-test.log", "w") if (ROOT / "_build").exists() else subprocess.DEVNULL
    cmd = [sys.executable, "-m", "jupyterlab", "--no-browser", "--allow-root", "--ServerApp.ip=127.0.0.1",
           f"--ServerApp.port={port}", f"--IdentityProvider.token={TOKEN}", f"--ServerApp.root_dir={root}",
           "--LabApp.news_url=", "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
           f"--LabApp.user_settings_dir={settings}", f"--LabApp.workspaces_dir={tmp_path_factory.mktemp('lab-ws')}"]
    env = dict(os.environ)
    env.pop("MPLBACKEND", None)  # the notebooks choose the inline backend themselves
    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env)
    base = f"http://127.0.0.1:{port}"
    try:
        for _ in range(200):
            try:
                urllib.request.urlopen(f"{base}/api/status?token={TOKEN}", timeout=2)
                break
            except OSError:
                if proc.poll() is not None:
                    pytest.fail("JupyterLab exited at start-up; see _build/jupyterlab-test.log")
                time.sleep(0.25)
        else:
            pytest.fail("JupyterLab did not answer within 50 s")
        yield base
    finally:
        proc.terminate()
        try:
            proc.wait(20)
        except subprocess.TimeoutExpired:
            proc.kill()


def _stable_html(page, locator, quiet=1.0, timeout=60.0):
    """Wait until the element's HTML stops changing for ``quiet`` seconds; return it."""
    deadline = time.time() + timeout
    last, since = locator.inner_html(), time.time()
    while time.time() < deadline:
        time.sleep(0.2)
        now = locator.inner_html()
        if now != last:
            last, since = now, time.time()
        elif time.time() - since >= quiet:
            return now
    raise AssertionError("the widget output never settled")


@pytest.mark.parametrize("notebook", WIDGET_NOTEBOOKS)
def test_widget_responds_to_its_slider(browser, lab, notebook):
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    page = context.new_page()
    errors = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    try:
        page.goto(f"{lab}/lab/tree/{notebook}?reset&token={TOKEN}")
        page.wait_for_selector(".jp-Notebook:visible", timeout=60000)
        page.wait_for_selector(".jp-Notebook-ExecutionIndicator", timeout=60000)
        page.locator(".lm-MenuBar-itemLabel", has_text="Run").first.click()
        page.locator(".lm-Menu-itemLabel", has_text="Run All Cells").first.click()
        page.wait_for_selector(".jp-Notebook:visible .widget-slider .noUi-handle", timeout=180000)
        output = page.locator(".jp-Notebook:visible .widget-output").last
        page.wait_for_function("el => el.querySelector('img, svg') !== null", arg=output.element_handle(), timeout=60000)
        before = _stable_html(page, output)
        handle = page.locator(".jp-Notebook:visible .widget-slider .noUi-handle").first
        handle.focus()
        for _ in range(4):
            page.keyboard.press("ArrowRight")
        page.wait_for_function("([el, old]) => el.innerHTML !== old", arg=[output.element_handle(), before],
                               timeout=60000)
        after = _stable_html(page, output)
        assert after != before, f"{notebook}: the figure did not change when the slider moved"
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(SCREENSHOTS / f"live_{Path(notebook).stem}.png"))
    finally:
        context.close()
    assert not errors, f"JavaScript errors in JupyterLab on {notebook}: {errors}"
