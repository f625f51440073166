"""Execute the book's notebooks in parallel into its execution cache, before the book build.

The book (``_config.yml``: ``execute_notebooks: cache``) executes each notebook of the table
of contents that ``exclude_patterns`` does not leave out, one after another, and keeps the
results in ``_build/.jupyter_cache``; a notebook whose code is in the cache is not executed
again. This tool fills that cache first with jupyter-cache's own parallel executor
(``local-parallel``: one process per CPU, each notebook run in its own folder, as the build
runs it), so that ``jupyter-book build`` then finds every notebook executed. On one CPU it
changes nothing.

It never decides whether the book is right: a notebook that fails here is simply not cached,
and the build executes it again and reports its error as it always does. Messages go to
standard output (the build's warnings are on standard error).

Usage::

    python tools/execute_notebooks.py [ROOT]
"""

from __future__ import annotations

import contextlib
import fnmatch
import logging
import sys
from pathlib import Path

import yaml
from jupyter_cache import get_cache
from jupyter_cache.executors import load_executor


def toc_files(toc: dict) -> list[str]:
    """Every ``file`` entry of a jupyter-book table of contents, in order (no suffix)."""
    found = [toc["root"]] if "root" in toc else []
    for key in ("parts", "chapters", "sections"):
        for entry in toc.get(key, []):
            found += ([entry["file"]] if "file" in entry else []) + toc_files(
                {k: v for k, v in entry.items() if k != "file"}
            )
    return found


def notebooks_to_execute(root: Path) -> list[Path]:
    """The notebooks the book build executes: in the table of contents, not excluded."""
    config = yaml.safe_load((root / "_config.yml").read_text())
    execute = config.get("execute", {})
    excluded = execute.get("exclude_patterns", [])
    paths = []
    for name in toc_files(yaml.safe_load((root / "_toc.yml").read_text())):
        path = root / f"{name}.ipynb"
        if path.exists() and not any(fnmatch.fnmatch(f"{name}.ipynb", p) for p in excluded):
            paths.append(path)
    return paths


def main(arguments: list[str]) -> int:
    root = Path(arguments[0] if arguments else ".").resolve()
    config = yaml.safe_load((root / "_config.yml").read_text())
    execute = config.get("execute", {})
    if execute.get("execute_notebooks") != "cache":
        print("execute_notebooks: the book does not use the cache; nothing to do")
        return 0
    logger = logging.getLogger("execute_notebooks")
    logger.addHandler(logging.StreamHandler(sys.stdout))
    logger.setLevel(logging.INFO)
    cache = get_cache(str(root / execute.get("cache", "_build/.jupyter_cache")))
    notebooks = notebooks_to_execute(root)
    for path in notebooks:
        cache.add_nb_to_project(str(path))
    executor = load_executor("local-parallel", cache, logger=logger)
    with contextlib.redirect_stderr(sys.stdout):  # the executor logs its workers to stderr
        result = executor.run_and_cache(
            filter_uris=[str(path) for path in notebooks],
            timeout=execute.get("timeout", 30),
            allow_errors=execute.get("allow_errors", False),
        )
    failed = result.excepted + result.errored
    print(
        f"execute_notebooks: {len(result.succeeded)} executed, {len(failed)} not cached"
        + (f" (the build runs them again): {', '.join(failed)}" if failed else "")
        + f", {len(notebooks) - len(result.succeeded) - len(failed)} already cached"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
