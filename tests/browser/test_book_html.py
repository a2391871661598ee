"""The rendered book in headless Chromium, the way a reader sees it.

Every page of the table of contents loads without JavaScript errors, has no broken
images or internal links, typesets its formulas (with the MathJax copy served by the
book), and every animation has controls whose "step" button changes the frame.  A
screenshot of each page is saved under ``_build/screenshots``.
"""

from urllib.parse import urljoin, urlparse

import pytest
import yaml
from browser_support import HTML, ROOT, SCREENSHOTS


def toc_pages():
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    pages = [toc["root"]]
    for part in toc["parts"]:
        pages += [chapter["file"] for chapter in part["chapters"]]
    return pages


@pytest.fixture(scope="module")
def page(browser):
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    # Only the book itself: anything else (CDNs, launch services) is refused right away.
    context.route("**/*", lambda route: route.continue_() if urlparse(route.request.url).hostname == "127.0.0.1"
                  else route.abort())
    p = context.new_page()
    yield p
    context.close()


@pytest.mark.parametrize("doc", toc_pages())
def test_page(page, site, doc):
    errors = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    url = f"{site}/{doc}.html"
    response = page.goto(url, wait_until="load")
    assert response.ok, f"{url}: HTTP {response.status}"
    # Formulas: MathJax is the local copy and typesets without errors.
    if page.locator(".math").count():
        src = page.evaluate("Array.from(document.scripts).map(s => s.src).filter(s => s.includes('tex-chtml'))")
        assert src and all(s.startswith(site) for s in src), f"MathJax not served by the book: {src}"
        page.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=20000)
        page.evaluate("MathJax.startup.promise")
        assert page.locator("mjx-container").count() > 0, "formulas were not typeset"
        assert page.locator("mjx-merror").count() == 0, "MathJax reported errors"
    # Images load.
    broken = page.evaluate("Array.from(document.images).filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src.slice(0, 80))")
    assert not broken, f"broken images: {broken}"
    # Internal links point at files of the build.
    hrefs = page.evaluate("Array.from(document.querySelectorAll('a[href]')).map(a => a.getAttribute('href'))")
    for href in hrefs:
        target = urlparse(urljoin(url, href))
        if target.scheme in ("http", "https") and target.hostname == "127.0.0.1" and target.path:
            path = HTML / target.path.lstrip("/")
            assert path.exists() or (path / "index.html").exists(), f"broken link {href} on {doc}"
    # Animations: controls exist and stepping changes the frame.
    animations = page.locator("div.animation")
    for k in range(animations.count()):
        anim = animations.nth(k)
        frame = anim.locator("img").first
        before = frame.get_attribute("src")
        buttons = anim.locator("button")
        assert buttons.count() >= 8, "animation without its player controls"
        anim.locator("button[title='Next frame'], button[onclick*='next_frame']").first.click()
        page.wait_for_function("([img, old]) => img.src !== old", arg=[frame.element_handle(), before], timeout=5000)
        assert frame.get_attribute("src") != before
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SCREENSHOTS / f"{doc.replace('/', '_')}.png"), full_page=True)
    assert not errors, f"JavaScript errors on {doc}: {errors}"
