"""The rendered book in headless Chromium, the way a reader sees it.

Every page of the table of contents loads without JavaScript errors, shows no stderr text or progress bar,
and without a single
request leaving the machine, has no broken images or internal links and no link to a
placeholder repository, cites the paper by printed numbers (no LaTeX label in the visible
text outside code), typesets its formulas (with the MathJax copy served by the book), and
every animation has controls whose "step" button changes the frame.  At phone width no
page scrolls sideways.  Screenshots of each page at 1280 px and at 390 px are saved under
``_build/screenshots``.
"""

import re
from urllib.parse import urljoin, urlparse

import pytest
import yaml
from browser_support import HTML, ROOT, SCREENSHOTS


def toc_pages():
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    pages = [toc["root"]]
    for part in toc["parts"]:
        for chapter in part["chapters"]:
            pages += [chapter["file"]] + [section["file"] for section in chapter.get("sections", [])]
    return pages


EXTERNAL = []          # requests that tried to leave the machine, as (page, url)
LABEL = re.compile(r"\b(?:thm|lem|cor|rem|def|ex|fig|sec|res):[A-Za-z][\w:]*")
# A statement word followed by a word instead of its number: a label's name left in the text ("Lemma basic").
NAMED = re.compile(r"\b(?:Lemma|Theorem|Corollary|Remark|Definition|Example|Proposition)\s+(?!and\b|or\b|of\b|in\b)"
                   r"[a-z][a-z]+\b")


def _route(route):
    if urlparse(route.request.url).hostname == "127.0.0.1" or route.request.url.startswith("data:"):
        route.continue_()
    else:  # CDNs, launch services, fonts: refused right away, and recorded
        EXTERNAL.append((route.request.frame.url if route.request.frame else "?", route.request.url))
        route.abort()


def _context(browser, width, height):
    context = browser.new_context(viewport={"width": width, "height": height})
    context.route("**/*", _route)
    return context


@pytest.fixture(scope="module")
def page(browser):
    context = _context(browser, 1280, 900)
    p = context.new_page()
    yield p
    context.close()


@pytest.fixture(scope="module")
def phone(browser):
    context = _context(browser, 390, 844)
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
    # No placeholder repository, and the paper cited by number: no LaTeX label outside code.
    assert not page.locator("a[href*='your-account']").count(), f"placeholder link on {doc}"
    visible = page.evaluate("""() => { const b = document.querySelector('article') || document.body;
        const c = b.cloneNode(true); c.querySelectorAll('pre, code, .cell_input, script, style, mjx-container')
        .forEach(e => e.remove()); return c.innerText; }""")
    labels = sorted(set(LABEL.findall(visible)))
    assert not labels, f"{doc} shows LaTeX labels instead of the paper's numbers: {labels}"
    named = sorted(set(NAMED.findall(visible)))
    assert not named, f"{doc} names a statement by a word instead of its number: {named}"
    # Headings are numbered once (the book numbers them; no number typed into a heading as well).
    headings = page.evaluate("Array.from(document.querySelectorAll('article h1, article h2, article h3')).map(h => h.innerText)")
    doubled = [h for h in headings if re.match(r"^\s*\d+(\.\d+)*\.?\s+\d+\.\s", h)]
    assert not doubled, f"{doc}: headings numbered twice: {doubled}"
    # The book's own figures cannot be mistaken for the paper's: numbered "Book figure <chapter>.<k>".
    numbers = page.evaluate("Array.from(document.querySelectorAll('figcaption .caption-number')).map(e => e.innerText)")
    assert all(re.fullmatch(r"Book figure \d+\.\d+\s*", n) for n in numbers), f"{doc}: figure numbers {numbers}"
    # No progress bar, warning or other stderr text reaches the page.
    stderr = page.locator("div.output.stderr, div.cell_output .stderr").all_inner_texts()
    assert not stderr, f"{doc} shows stderr output: {[s[:80] for s in stderr]}"
    bars = re.findall(r"\d+%\|[^\n]{0,40}\|\s*\d+/\d+", visible)
    assert not bars, f"{doc} shows progress bars: {bars[:3]}"
    # Printed output never runs off its column.
    clipped = page.evaluate("""Array.from(document.querySelectorAll('.cell_output pre, .output pre'))
        .filter(e => e.scrollWidth > e.clientWidth + 1).map(e => e.innerText.slice(0, 60))""")
    assert not clipped, f"{doc}: output lines wider than the column: {clipped}"
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SCREENSHOTS / f"{doc.replace('/', '_')}.png"), full_page=True)
    assert not errors, f"JavaScript errors on {doc}: {errors}"
    leaving = [url for frame, url in EXTERNAL if doc in frame]
    assert not leaving, f"{doc} requested resources from the internet: {leaving}"


@pytest.mark.parametrize("doc", toc_pages())
def test_page_at_phone_width(phone, site, doc):
    """At 390 px the page itself never scrolls sideways (wide tables and outputs scroll inside their box)."""
    phone.goto(f"{site}/{doc}.html", wait_until="load")
    overflow = phone.evaluate("document.documentElement.scrollWidth - document.documentElement.clientWidth")
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    phone.screenshot(path=str(SCREENSHOTS / f"phone_{doc.replace('/', '_')}.png"), full_page=False)
    assert overflow <= 1, f"{doc} scrolls sideways by {overflow} px at phone width"


@pytest.mark.parametrize("doc", toc_pages())
def test_formulas_tables_and_controls_fit_a_phone(phone, site, doc):
    """At 390 px: every display formula fits the content column whole (neither reaching past it nor scrolling
    inside its own box: a long one is split into lines), every table wider than its box can scroll, and every
    animation control lies inside the viewport."""
    phone.goto(f"{site}/{doc}.html", wait_until="load")
    if phone.locator(".math").count():
        phone.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=20000)
        phone.evaluate("MathJax.startup.promise")
    result = phone.evaluate("""() => {
        const col = document.querySelector('article') || document.querySelector('main');
        const right = col.getBoundingClientRect().right + 1, width = document.documentElement.clientWidth + 1;
        // wider than the column, or cut at its own box's edge (MathJax lets it scroll inside: the reader sees
        // a formula cut off and has to swipe it)
        const formulas = Array.from(document.querySelectorAll('mjx-container[display="true"]'))
            .filter(m => m.getBoundingClientRect().right > right || m.scrollWidth > m.clientWidth + 1)
            .map(m => m.textContent.slice(0, 40));
        const tables = Array.from(document.querySelectorAll('table')).filter(t => t.scrollWidth > t.clientWidth + 1)
            .filter(t => !['auto', 'scroll'].includes(getComputedStyle(t).overflowX) &&
                         !['auto', 'scroll'].includes(getComputedStyle(t.parentElement).overflowX))
            .map(t => t.innerText.slice(0, 40));
        const controls = Array.from(document.querySelectorAll('div.animation button, div.animation input'))
            .filter(b => b.getBoundingClientRect().right > width || b.getBoundingClientRect().left < -1)
            .map(b => b.title || b.type);
        return {formulas, tables, controls};
    }""")
    assert not result["formulas"], f"{doc}: display formulas wider than the column at 390 px: {result['formulas']}"
    assert not result["tables"], f"{doc}: wide tables that cannot scroll: {result['tables']}"
    assert not result["controls"], f"{doc}: animation controls outside the viewport: {result['controls']}"


def test_get_started_names_a_way_to_the_code(page, site):
    """The landing page's 'Get started' links the source archive of this build, and the link resolves."""
    page.goto(f"{site}/book/intro.html", wait_until="load")
    section = page.locator("section#get-started")
    assert section.count() == 1, "no 'Get started' section on the landing page"
    href = section.locator("a[href*='curvelib-source.tar.gz']").first.get_attribute("href")
    target = urlparse(urljoin(f"{site}/book/intro.html", href))
    archive = HTML / target.path.lstrip("/")
    assert archive.exists() and archive.stat().st_size > 10_000, f"the archive {href} is not in the build"
    import tarfile

    with tarfile.open(archive) as tar:
        names = tar.getnames()
    assert "curvelib/Makefile" in names and "curvelib/curvelib/__init__.py" in names and "curvelib/book/intro.md" in names


def test_ledger_fits_its_column(page, site):
    """The ledger's table is no wider than the content column at 1280 px."""
    page.goto(f"{site}/book/ledger.html", wait_until="load")
    widths = page.evaluate("""() => { const col = document.querySelector('article, .bd-article, main');
        return [col.clientWidth, Math.max(...Array.from(col.querySelectorAll('table')).map(t => t.scrollWidth))]; }""")
    assert widths[1] <= widths[0] + 1, f"the ledger's table is {widths[1]} px wide in a {widths[0]} px column"


def test_search_shows_excerpts(page, site):
    """Searching the served book lists pages with an excerpt around the match (Sphinx fetches each
    result page for it, which a browser allows over http, as `make serve` serves the book, but not
    from file:// URLs)."""
    page.goto(f"{site}/search.html?q=soliton", wait_until="load")
    page.wait_for_selector("#search-results li p.context", timeout=30_000)
    excerpts = page.locator("#search-results li p.context").all_inner_texts()
    assert excerpts and any("soliton" in e.lower() for e in excerpts), excerpts[:3]
