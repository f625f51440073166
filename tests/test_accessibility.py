"""Take the book home and read it with any eyes: every built page passes an axe-core audit in
headless Chromium (no serious or critical violation), every figure says in words what it shows,
and every chapter and exercise page offers its notebook as a download that works from file://
and over http in a browser with its default settings."""

from __future__ import annotations

import contextlib
import json
import re
from pathlib import Path

import nbformat
import pytest
from conftest import CHROMIUM_ARGS, browser_or_skip, console_errors, http_server

ROOT = Path(__file__).resolve().parents[1]
AXE = ROOT / "node_modules" / "axe-core" / "axe.min.js"
FAILING_IMPACTS = ("serious", "critical")
ARGS = CHROMIUM_ARGS
NOTEBOOK_PAGES = sorted(
    f"{folder}/{path.stem}"
    for folder in ("book", "exercises")
    for path in (ROOT / folder).glob("*.ipynb")
)
# Wait until MathJax has typeset the page (a no-op on pages without math).
MATH_DONE = (
    "() => window.MathJax && MathJax.startup ? MathJax.startup.promise.then(() => true) : true"
)


WIDGET_STATE = "application/vnd.jupyter.widget-state+json"
WIDGET_VIEW = re.compile(
    r'<script type="application/vnd\.jupyter\.widget-view\+json">(.*?)</script>', re.S
)
STATE = re.compile(
    r'<script type="application/vnd\.jupyter\.widget-state\+json">(.*?)</script>', re.S
)
REDIRECT = re.compile(r'<meta http-equiv="Refresh" content="0; url=([^"]+)"', re.I)


def book_pages(html: Path) -> tuple[list[Path], list[tuple[Path, str]]]:
    """The built pages, and the redirect stubs with their targets. The theme's template
    fragments copied into _static/ (webpack-macros.html) are not pages and are left out."""
    pages, redirects = [], []
    for path in sorted(html.rglob("*.html")):
        if path.relative_to(html).parts[0] == "_static":
            continue
        redirect = REDIRECT.search(path.read_text(encoding="utf-8"))
        if redirect:
            redirects.append((path, redirect.group(1)))
        else:
            pages.append(path)
    return pages, redirects


def shown_panels(page_html: str) -> tuple[int, int]:
    """How many chapter panels and run panels a built page shows: its widget views of the
    models that carry a ``design`` (suspension.widgets.Panel) or ``settings`` (RunPanel)."""
    state = STATE.search(page_html)
    if state is None:
        return 0, 0
    models = json.loads(state.group(1))["state"]
    panels = runs = 0
    for view in WIDGET_VIEW.findall(page_html):
        model = models.get(json.loads(view)["model_id"], {}).get("state", {})
        if "spec" in model and "design" in model:
            panels += 1
        elif "spec" in model and "settings" in model:
            runs += 1
    return panels, runs


def serious_violations(result: dict) -> list[str]:
    """One line per serious or critical axe violation: rule, what it asks, where."""
    lines = []
    for violation in result["violations"]:
        if violation["impact"] in FAILING_IMPACTS:
            targets = [" ".join(map(str, node["target"])) for node in violation["nodes"][:3]]
            lines.append(
                f"{violation['id']} ({violation['impact']}, {len(violation['nodes'])} "
                f"nodes): {violation['help']} -- e.g. {targets}"
            )
    return lines


def test_serious_violations_are_reported():
    """The filter keeps serious and critical violations and drops moderate and minor ones."""
    result = {
        "violations": [
            {
                "id": "image-alt",
                "impact": "critical",
                "help": "Images must have alternative text",
                "nodes": [{"target": ["img"]}],
            },
            {
                "id": "color-contrast",
                "impact": "serious",
                "help": "contrast",
                "nodes": [{"target": ["p"]}, {"target": ["a"]}],
            },
            {
                "id": "region",
                "impact": "moderate",
                "help": "landmarks",
                "nodes": [{"target": ["div"]}],
            },
            {
                "id": "heading-order",
                "impact": "minor",
                "help": "order",
                "nodes": [{"target": ["h3"]}],
            },
        ]
    }
    lines = serious_violations(result)
    assert [line.split(" ")[0] for line in lines] == ["image-alt", "color-contrast"]
    assert "2 nodes" in lines[1]


def test_every_page_passes_the_axe_audit(book_html):
    """axe-core (pinned in package-lock.json) on every built page, opened from file:// offline."""
    executable = browser_or_skip()
    if not AXE.exists():
        pytest.fail("node_modules/axe-core is missing: run `make assets` (make test does it)")
    from playwright.sync_api import sync_playwright

    html = book_html
    pages, redirects = book_pages(html)
    missing = {f"{name}.html" for name in NOTEBOOK_PAGES} - {
        str(p.relative_to(html)) for p in pages
    }
    assert not missing, f"pages not built: {missing}"
    for path, target in redirects:  # index.html: a bare meta refresh, nothing to audit
        assert (path.parent / target).exists(), f"{path.name} redirects to a missing {target}"
    found: dict[str, list[str]] = {}
    audited = 0
    run_panels: dict[str, int] = {}
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=executable, args=ARGS)
        context = browser.new_context(offline=True)
        page = context.new_page()
        for path in pages:
            page.goto(path.as_uri(), wait_until="load")
            page.evaluate(MATH_DONE)
            text = path.read_text(encoding="utf-8")
            if WIDGET_STATE in text:  # audit the rendered controls
                page.wait_for_selector(  # attached: on a slide show, most slides are hidden
                    ".widget-hslider, .widget-dropdown, .suspension-panel, .suspension-run-panel",
                    state="attached",
                    timeout=30_000,
                )
                # every panel of the page rendered, the run panels with their charts
                panels, runs = shown_panels(text)
                page.wait_for_function(
                    """([panels, runs]) =>
                        document.querySelectorAll('.suspension-panel').length >= panels
                        && document.querySelectorAll('.suspension-run-panel').length >= runs
                        && Array.from(document.querySelectorAll('.suspension-run-panel'))
                            .every(p => p.querySelector('.uplot'))""",
                    arg=[panels, runs],
                    timeout=30_000,
                )
                if runs:
                    run_panels[str(path.relative_to(html))] = runs
                page.wait_for_timeout(300)
            page.add_script_tag(path=str(AXE))
            result = page.evaluate(
                "async () => await axe.run(document, {resultTypes: ['violations']})"
            )
            audited += 1
            lines = serious_violations(result)
            if lines:
                found[str(path.relative_to(html))] = lines
        browser.close()
    assert audited == len(pages)
    # the run panels of Chapters 4, 6 and 7 are among the audited
    chapters = {name for name in run_panels if name.startswith("book/")}
    assert {"book/04_runge_kutta.html", "book/06_nsga2.html", "book/07_optimizing.html"} <= (
        chapters
    ), run_panels
    report = "\n".join(f"{name}:\n  " + "\n  ".join(lines) for name, lines in found.items())
    assert not found, f"serious or critical accessibility violations:\n{report}"


FILE_NAME_ALT = re.compile(r"(^|/)[\w.-]+\.(png|jpe?g|svg|gif)$", re.I)


def figure_alts(page_html: str) -> list[str]:
    """The alt texts of the output images of a built notebook page (None where missing)."""
    images = re.findall(r"<img\b[^>]*>", page_html)
    alts = []
    for tag in images:
        if "_images/" not in tag:  # only the notebook's own figures
            continue
        match = re.search(r'\balt="([^"]*)"', tag)
        alts.append(match.group(1) if match else None)
    return alts


def test_figure_alts_are_sentences_not_file_names():
    named = '<img alt="_images/abc.png" src="../_images/abc.png" />'
    assert figure_alts(named) == ["_images/abc.png"]
    assert figure_alts('<img src="../_images/abc.png" />') == [None]
    assert figure_alts('<img alt="logo" src="logo.png" />') == []


@pytest.mark.parametrize("chapter", sorted(p.stem for p in (ROOT / "book").glob("*.ipynb")))
def test_every_figure_says_what_it_shows(book_html, chapter):
    """Each figure of a chapter has alt text of at least eight words, not its file name."""
    html = book_html
    alts = figure_alts((html / "book" / f"{chapter}.html").read_text(encoding="utf-8"))
    assert alts, f"{chapter}: no figures found"
    bad = [alt for alt in alts if not alt or FILE_NAME_ALT.search(alt) or len(alt.split()) < 8]
    assert not bad, f"{chapter}: figures without a description: {bad}"


def test_notebook_pages_offer_their_ipynb(book_html):
    """Every chapter and exercise page links its own notebook, shipped in the HTML folder."""
    html = book_html
    for name in NOTEBOOK_PAGES:
        page = (html / f"{name}.html").read_text(encoding="utf-8")
        link = f"../_sources/{name}.ipynb"
        assert f'href="{link}"' in page, f"{name}: no download link to {link}"
        shipped = html / "_sources" / f"{name}.ipynb"
        notebook = nbformat.read(shipped, as_version=4)
        nbformat.validate(notebook)
        assert shipped.read_bytes() == (ROOT / f"{name}.ipynb").read_bytes()


def save_notebook_by_the_menu(browser, url, tmp_path):
    """Open ``url``, choose the download menu's .ipynb entry; the saved file and the page's
    URL afterwards (the page must stay, not be replaced by the notebook's text)."""
    context = browser.new_context(offline=url.startswith("file:"), accept_downloads=True)
    page = context.new_page()
    errors = console_errors(page)
    page.goto(url, wait_until="load")
    page.click("button[aria-label='Download this page']")
    entry = page.locator(".dropdown-download-buttons a[href$='.ipynb']")
    with page.expect_download(timeout=15_000) as event:
        entry.click()
    download = event.value
    saved = tmp_path / download.suggested_filename
    download.save_as(saved)
    page.wait_for_timeout(200)
    stayed = page.url
    label = page.locator(".btn-download-pdf-button").inner_text().strip()
    context.close()
    assert not errors, errors
    return saved, stayed, label


@pytest.mark.parametrize("name", ["book/01_quarter_car", "exercises/01_quarter_car"])
@pytest.mark.parametrize("served", ["file", "http"])
def test_download_button_saves_the_notebook(book_html, name, served, tmp_path):
    """In headless Chromium with its default flags (no --allow-file-access-from-files), from
    file:// and over a local http server: the download menu's .ipynb entry saves the notebook
    under its own name, byte for byte the one in the repository, and the page stays; the
    print entry says what it does."""
    executable = browser_or_skip()
    from playwright.sync_api import sync_playwright

    assert not any("allow-file-access" in flag for flag in ARGS)
    html = book_html
    with contextlib.ExitStack() as stack:
        if served == "http":
            base = stack.enter_context(http_server(html))
            url = f"{base}/{name}.html"
        else:
            url = (html / f"{name}.html").as_uri()
        playwright = stack.enter_context(sync_playwright())
        browser = playwright.chromium.launch(executable_path=executable, args=ARGS)
        saved, stayed, label = save_notebook_by_the_menu(browser, url, tmp_path)
        browser.close()
    assert stayed == url, f"the page was replaced by {stayed}"
    assert saved.name == f"{Path(name).name}.ipynb"
    assert saved.read_bytes() == (ROOT / f"{name}.ipynb").read_bytes()
    assert json.loads(saved.read_text(encoding="utf-8"))["nbformat"] == 4
    assert label == "Print / save as PDF"
