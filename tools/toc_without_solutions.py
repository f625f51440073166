"""Write copies of _toc.yml and _config.yml for the book without solutions (during term).

Usage: python tools/toc_without_solutions.py _toc.yml TOC_OUT.yml [_config.yml CONFIG_OUT.yml]

The table of contents loses its Solutions part; the configuration (if given) sets
sphinx-exercise's ``hide_solutions``, so the folded answers of the in-chapter exercises are left
out too. ``jupyter-book build . --toc TOC_OUT.yml --config CONFIG_OUT.yml`` then builds the book
without any solution.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import yaml


def without_solutions(toc: dict) -> dict:
    """The table of contents with every part captioned "Solutions" removed."""
    parts = [part for part in toc.get("parts", []) if part.get("caption") != "Solutions"]
    result = dict(toc, parts=parts)
    for part in parts:  # the chapters' links to their solutions would break: drop them too
        part["chapters"] = [c for c in part["chapters"] if not c["file"].startswith("solutions/")]
    return result


def config_without_solutions(config: dict) -> dict:
    """The book configuration with sphinx-exercise's solutions hidden."""
    result = dict(config)
    sphinx = dict(result.get("sphinx", {}))
    sphinx["config"] = dict(sphinx.get("config", {}), hide_solutions=True)
    result["sphinx"] = sphinx
    return result


def rebase_local_extensions(config: dict, source: Path, target: Path) -> dict:
    """The configuration moved from folder ``source`` to ``target``.

    Jupyter Book finds ``sphinx.local_extensions`` relative to the configuration file, so their
    paths are rewritten relative to ``target``; nothing else in the file is.
    """
    sphinx = dict(config.get("sphinx", {}))
    if not sphinx.get("local_extensions"):
        return dict(config)
    sphinx["local_extensions"] = {
        name: os.path.relpath(Path(source, path).resolve(), Path(target).resolve())
        for name, path in sphinx["local_extensions"].items()
    }
    return dict(config, sphinx=sphinx)


def _write(path: Path, data: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    print(f"wrote {path}")


if __name__ == "__main__":
    if len(sys.argv) not in (3, 5):
        sys.exit(
            "usage: python tools/toc_without_solutions.py _toc.yml TOC_OUT.yml "
            "[_config.yml CONFIG_OUT.yml]"
        )
    toc = yaml.safe_load(Path(sys.argv[1]).read_text(encoding="utf-8"))
    _write(Path(sys.argv[2]), without_solutions(toc))
    if len(sys.argv) == 5:
        config = yaml.safe_load(Path(sys.argv[3]).read_text(encoding="utf-8"))
        reduced = rebase_local_extensions(
            config_without_solutions(config), Path(sys.argv[3]).parent, Path(sys.argv[4]).parent
        )
        _write(Path(sys.argv[4]), reduced)
