"""Every shipped report.html, opened in a real browser (headless Chromium through Playwright).

At a phone's width (390 px, mobile emulation: the page's viewport tag decides the layout width) and at
a desktop's (1280 px): no console error, no request other than the page itself, every image decoded,
no horizontal page scroll at 390 px (wide tables scroll inside their own box), and the verdict on the
first screen. A screenshot of the first screen goes to the test's temporary folder.

The browser is the system's Chromium (`.ci/run` installs Debian's package when it is missing); the
test is skipped, saying why, only where there is none.
"""

import shutil

import pytest

from conftest import ROOT

REPORTS = sorted((ROOT / "reports").glob("*/report.html"))
WIDTHS = {390: dict(viewport={"width": 390, "height": 844}, is_mobile=True, has_touch=True, device_scale_factor=2),
          1280: dict(viewport={"width": 1280, "height": 900})}
# Flags that keep Chromium from calling home: on a closed network its background connections are refused
# and logged; none of them is needed to render a file.
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"]


def _chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


@pytest.fixture(scope="module")
def contexts():
    sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright is not installed (pip install '.[test]')")
    executable = _chromium()
    if executable is None:
        pytest.skip("no Chromium on this machine (.ci/run installs Debian's chromium package with apt)")
    with sync_api.sync_playwright() as playwright:
        # launch() starts the browser on a fresh temporary profile; one context (window) per width
        browser = playwright.chromium.launch(executable_path=executable, headless=True, args=FLAGS)
        yield {width: browser.new_context(**options) for width, options in WIDTHS.items()}
        browser.close()


def test_there_are_shipped_reports():
    assert len(REPORTS) >= 10, REPORTS


def _open_and_judge(contexts, report, width, shot):
    """Open ``report`` at ``width`` and assert what a reader needs; a screenshot of the first screen to ``shot``."""
    page = contexts[width].new_page()
    errors, requests = [], []
    page.on("console", lambda message: errors.append(message.text) if message.type == "error" else None)
    page.on("pageerror", lambda error: errors.append(str(error)))
    page.on("requestfailed", lambda request: errors.append(f"failed request {request.url}"))

    def route(r):
        requests.append(r.request.url)
        r.continue_() if r.request.url == report.as_uri() else r.abort()

    page.route("**/*", route)
    try:
        page.goto(report.as_uri(), wait_until="load")
        assert errors == []
        assert requests == [report.as_uri()]             # nothing fetched: figures and style are in the file
        state = page.evaluate("""() => ({
            inner: innerWidth,
            scroll: document.scrollingElement.scrollWidth,
            images: Array.from(document.images).map(i => [i.alt.slice(0, 60), i.complete, i.naturalWidth]),
            wide: Array.from(document.querySelectorAll('body *'))
                       .filter(e => e.getBoundingClientRect().right > innerWidth + 0.5)
                       .map(e => e.tagName + ' ' + e.textContent.slice(0, 40)).slice(0, 5),
        })""")
        assert state["images"], "a report without a figure or an equation"
        assert [i for i in state["images"] if not (i[1] and i[2] > 0)] == []
        assert state["inner"] == width                   # the viewport tag sets the layout width on a phone
        if width == 390:
            assert state["scroll"] <= state["inner"], state["wide"]
        verdict = page.locator("li", has_text="verdict:")
        assert verdict.count() == 1
        assert verdict.inner_text().split("verdict:")[1].strip() in ("PASSED", "FAILED")
        assert verdict.is_visible()
        box = verdict.bounding_box()                     # on the first screen, inside the width
        assert 0 <= box["x"] and box["x"] + box["width"] <= width and box["y"] + box["height"] <= 844, box
        page.screenshot(path=str(shot))
        assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    finally:
        page.close()


@pytest.mark.parametrize("width", sorted(WIDTHS))
@pytest.mark.parametrize("report", REPORTS, ids=[p.parent.name for p in REPORTS])
def test_shipped_report_in_a_browser(contexts, report, width, tmp_path):
    _open_and_judge(contexts, report, width, tmp_path / f"{report.parent.name}-{width}.png")


@pytest.mark.parametrize("width", sorted(WIDTHS))
def test_a_page_wider_than_a_phone_fits_one(contexts, width, tmp_path):
    """What html_page writes today, with a table of 14 columns, a long token, a long equation and a wide figure."""
    from test_report_page import wide_report
    from lincoulomb.report.render import html_page

    path = tmp_path / "report.html"
    path.write_text(html_page(wide_report()), encoding="utf-8")
    _open_and_judge(contexts, path, width, tmp_path / f"wide-{width}.png")
