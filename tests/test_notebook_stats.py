"""tools/notebook_stats.py counts what a reader sees; and no visible chapter cell is only checks."""

import ast
import importlib.util
import json
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[1]


def load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_counts_lines_and_asserts_by_how_the_book_shows_them(tmp_path):
    cells = [
        nbformat.v4.new_markdown_cell("assert nothing here"),
        nbformat.v4.new_code_cell("x = 1\n\nfor i in range(3):\n    assert i < 3\nassert x == 1"),
        nbformat.v4.new_code_cell("%matplotlib inline\nassert x", metadata={"tags": ["remove-cell"]}),
        nbformat.v4.new_code_cell("y = 2\nprint(y)", metadata={"tags": ["hide-input"]}),
    ]
    path = tmp_path / "probe.ipynb"
    path.write_text(json.dumps(nbformat.v4.new_notebook(cells=cells)), encoding="utf-8")
    stats = load("notebook_stats").notebook_stats(path)
    assert stats == {"lines_visible": 4, "lines_folded": 2, "lines_removed": 2,
                     "asserts_visible": 2, "asserts_folded": 0, "asserts_removed": 1}


def test_no_visible_chapter_cell_is_only_checks():
    """A cell of asserts guards the prose: it belongs in a removed cell (tag remove-cell)."""
    view = load("notebook_stats").cell_view
    offenders = []
    for path in sorted((ROOT / "book").glob("*.ipynb")):
        for cell in nbformat.read(path, as_version=4).cells:
            if cell.cell_type != "code" or view(cell) == "removed":
                continue
            body = ast.parse(cell.source).body
            if body and all(isinstance(statement, ast.Assert) for statement in body):
                offenders.append(f"{path.name}:{cell.id}")
    assert not offenders, offenders
