"""Count what a reader sees in the chapters: visible code lines and asserts, shown or hidden.

A code cell tagged ``remove-cell`` or ``remove-input`` shows no code in the book; one tagged
``hide-input`` or ``hide-cell`` shows it folded. The rest is visible. Blank lines are not counted.

Usage: python tools/notebook_stats.py [NOTEBOOK ...]   (default: book/*.ipynb)
"""

from __future__ import annotations

import ast
import json
import sys
from pathlib import Path

REMOVED = {"remove-cell", "remove-input"}
FOLDED = {"hide-input", "hide-cell"}


def cell_view(cell: dict) -> str:
    """'removed', 'folded' or 'visible': how the book shows a code cell's source."""
    tags = set(cell.get("metadata", {}).get("tags", []))
    return "removed" if tags & REMOVED else "folded" if tags & FOLDED else "visible"


def count_asserts(source: str) -> int:
    """Number of assert statements in a cell's source (IPython magics skipped)."""
    lines = [line for line in source.splitlines() if not line.lstrip().startswith(("%", "!"))]
    tree = ast.parse("\n".join(lines))
    return sum(isinstance(node, ast.Assert) for node in ast.walk(tree))


def notebook_stats(path: Path) -> dict[str, int]:
    """Code lines and asserts of one notebook, by how the book shows them."""
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    stats = {f"{kind}_{view}": 0 for kind in ("lines", "asserts")
             for view in ("visible", "folded", "removed")}
    for cell in cells:
        if cell["cell_type"] != "code":
            continue
        source = "".join(cell["source"])
        view = cell_view(cell)
        stats[f"lines_{view}"] += sum(1 for line in source.splitlines() if line.strip())
        stats[f"asserts_{view}"] += count_asserts(source)
    return stats


def main(paths: list[str]) -> None:
    notebooks = [Path(p) for p in paths] or sorted(Path("book").glob("*.ipynb"))
    columns = ("lines_visible", "lines_folded", "lines_removed",
               "asserts_visible", "asserts_folded", "asserts_removed")
    print(f"{'notebook':28s}" + "".join(f"{c:>16s}" for c in columns))
    totals = dict.fromkeys(columns, 0)
    for path in notebooks:
        stats = notebook_stats(path)
        for c in columns:
            totals[c] += stats[c]
        print(f"{path.name:28s}" + "".join(f"{stats[c]:16d}" for c in columns))
    print(f"{'total':28s}" + "".join(f"{totals[c]:16d}" for c in columns))


if __name__ == "__main__":
    main(sys.argv[1:])
