"""The test suite against one plain execution of every chapter and solution notebook.

Measured side by side in one run, on the same machine:

(a) every notebook of ``book/`` and ``solutions/`` executed once, one after another, by
    nbclient (a fresh kernel each, no checks): the least any test of the notebooks must cost;
(b) the README's test command, ``make test`` (with ``CI=true``, as ``.ci/run`` runs it), which
    executes each notebook once (the strict build, from an empty execution cache) and runs
    every other test.

It prints both wall times, their ratio (target: at most 2.5) and the ten slowest tests of (b)
(pytest's ``--durations``). (b) takes several minutes; ``--plain-only`` times (a) alone.

Usage::

    python bench/test_suite.py [--plain-only]
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]


def plain_execution() -> tuple[float, dict[str, float]]:
    """Seconds to execute every book and solution notebook once, and the time of each."""
    each = {}
    start = time.perf_counter()
    for path in sorted((ROOT / "book").glob("*.ipynb")) + sorted(
        (ROOT / "solutions").glob("*.ipynb")
    ):
        began = time.perf_counter()
        notebook = nbformat.read(path, as_version=4)
        NotebookClient(
            notebook,
            timeout=600,
            kernel_name="python3",
            resources={"metadata": {"path": path.parent}},
        ).execute()
        each[str(path.relative_to(ROOT))] = time.perf_counter() - began
    return time.perf_counter() - start, each


def make_test() -> tuple[float, str]:
    """Seconds of ``CI=true make test`` and its output (pytest's durations included).

    The book's execution cache (``_build/.jupyter_cache``, rebuilt by any build) is emptied
    first, so that the strict build executes every notebook, as on a fresh clone."""
    environment = dict(os.environ, CI="true", PYTEST_ADDOPTS="--durations=10")
    shutil.rmtree(ROOT / "_build" / ".jupyter_cache", ignore_errors=True)
    start = time.perf_counter()
    process = subprocess.run(
        ["make", "test"], cwd=ROOT, env=environment, capture_output=True, text=True
    )
    elapsed = time.perf_counter() - start
    if process.returncode != 0:
        print(process.stdout[-3000:], process.stderr[-3000:], file=sys.stderr)
        raise SystemExit(f"make test failed (status {process.returncode})")
    return elapsed, process.stdout


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plain-only", action="store_true", help="time (a) only")
    arguments = parser.parse_args()
    plain, each = plain_execution()
    for name, seconds in each.items():
        print(f"  {name:<40} {seconds:7.1f} s")
    print(f"(a) every notebook once, one after another: {plain:7.1f} s")
    if arguments.plain_only:
        return
    suite, output = make_test()
    print(f"(b) CI=true make test:                      {suite:7.1f} s")
    print(f"ratio (b) / (a): {suite / plain:.2f} (target <= 2.5)")
    durations = re.search(r"=+ slowest 10 durations =+\n(.*?)\n(?:\n|=)", output, re.S)
    if durations:
        print("slowest ten tests of (b):")
        print(durations.group(1))


if __name__ == "__main__":
    main()
