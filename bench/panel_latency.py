"""Update latency of the live panels in the browser, beside the old kernel round-trip.

Browser: the built book (``make book``) opened from file:// in headless Chromium, offline; a
slider is moved by keyboard >= 20 times and the panel's own ``performance.now()`` timings around
recompute + redraw (uPlot commits synchronously inside ``batch``) are read back; medians.

Kernel: the same chapter's notebook run in a kernel up to its panel cell, then the callback the
old ``ipywidgets.interact`` panel called on every move (``plot_responses`` of Chapter 2,
``process_this_solution`` of Chapter 5) executed through the kernel >= 20 times, timed from the
request to the kernel's idle (the inline PNG included, the browser's drawing not); medians.

Usage: python bench/panel_latency.py [BUILT_HTML_DIR]   (default _build/html)
"""

from __future__ import annotations

import json
import shutil
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MOVES = 25
ARGS = ["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
        "--allow-file-access-from-files"]

CASES = [
    # chapter, panel index, slider, limit (ms), kernel: (last cell id, callback with {k3})
    ("02_half_car", 0, "k3", 16.0,
     ("cell-28", "plot_responses(k3={k3}, k4=22_000.0, c1=1_600.0, c2=1_500.0)")),
    ("05_ride_comfort", 0, "k3", 50.0,
     ("cell-19", "process_this_solution(k3={k3}, k4=22_000.0, c1=1_600.0, c2=1_500.0, "
                 "ms=1000.0, m1=45.4, m2=45.4, k1=192_000.0, k2=192_000.0, roughness='C', "
                 "speed=20.0)")),
]


def browser_medians(html: Path) -> dict[str, float]:
    from playwright.sync_api import sync_playwright

    executable = shutil.which("chromium") or shutil.which("chromium-browser")
    out = {}
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=executable, args=ARGS)
        for chapter, index, slider, _, _ in CASES:
            page = browser.new_context(offline=True).new_page()
            page.goto((html / "book" / f"{chapter}.html").as_uri(), wait_until="load")
            page.wait_for_selector(".suspension-panel", timeout=60_000)
            root = page.locator(".suspension-panel").nth(index)
            control = root.locator(f"input[name={slider}]")
            control.focus()
            control.press("Home")
            first = root.evaluate("r => r.suspension.timings.length")
            for move in range(MOVES):
                control.press("ArrowRight")
            timings = root.evaluate("r => r.suspension.timings")[first:]
            assert len(timings) == MOVES, (chapter, len(timings))
            out[chapter] = statistics.median(timings)
            page.context.close()
        browser.close()
    return out


def kernel_medians() -> dict[str, float]:
    import nbformat
    from jupyter_client.manager import start_new_kernel

    out = {}
    for chapter, _, _, _, (last_cell, callback) in CASES:
        notebook = nbformat.read(ROOT / "book" / f"{chapter}.ipynb", as_version=4)
        manager, client = start_new_kernel(kernel_name="python3", cwd=str(ROOT / "book"))
        try:
            for cell in notebook.cells:
                if cell.cell_type == "code":
                    reply = client.execute_interactive(cell.source, timeout=600,
                                                       output_hook=lambda message: None)
                    assert reply["content"]["status"] == "ok", (chapter, cell.get("id"))
                if cell.get("id") == last_cell:
                    break
            times = []
            for move in range(MOVES):
                code = callback.format(k3=8_000.0 + 1_000.0 * move)
                start = time.perf_counter()
                reply = client.execute_interactive(code, timeout=120,
                                                   output_hook=lambda message: None)
                times.append(1e3 * (time.perf_counter() - start))
                assert reply["content"]["status"] == "ok", chapter
            out[chapter] = statistics.median(times)
        finally:
            client.stop_channels()
            manager.shutdown_kernel(now=True)
    return out


def main() -> None:
    html = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "_build" / "html"
    if not (html / "book").exists():
        sys.exit(f"{html} holds no built book: run `make book` first")
    browser = browser_medians(html)
    kernel = kernel_medians()
    print(f"panel update latency, median of {MOVES} moves (ms)")
    print(f"{'panel':18s} {'browser':>9s} {'limit':>7s} {'old kernel':>11s} {'ratio':>7s}")
    for chapter, _, _, limit, _ in CASES:
        b, k = browser[chapter], kernel[chapter]
        verdict = "ok" if b < limit else "TOO SLOW"
        print(f"{chapter:18s} {b:9.2f} {limit:7.0f} {k:11.1f} {k / b:6.0f}x  {verdict}")
    print(json.dumps({"browser_ms": browser, "kernel_ms": kernel}))


if __name__ == "__main__":
    main()
