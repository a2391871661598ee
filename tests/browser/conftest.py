"""Headless Chromium for the browser tests (Debian's chromium, driven by Playwright).

The browser is the system one (``/usr/bin/chromium``, installed by ``make browser``);
Playwright's own browser downloads are never used.  Where no browser can be had the
tests are skipped with a message saying so.
"""

import functools
import http.server
import threading
from pathlib import Path

import pytest
from browser_support import CHROMIUM, CHROMIUM_ARGS, HTML


@pytest.fixture(scope="session")
def browser():
    playwright = pytest.importorskip("playwright.sync_api", reason="playwright is not installed (pip install -e .[test])")
    if not Path(CHROMIUM).exists():
        pytest.skip(f"no Chromium at {CHROMIUM}: run `make browser` (needs root and apt-get) or set CHROMIUM")
    with playwright.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
        yield b
        b.close()


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@pytest.fixture(scope="session")
def site():
    """Serve _build/html on a free localhost port; yields the base URL."""
    if not (HTML / "index.html").exists():
        pytest.skip(f"the book is not built ({HTML} is missing): run `make book` first")
    handler = functools.partial(_QuietHandler, directory=str(HTML))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
