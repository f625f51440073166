"""tools/execute_notebooks.py: the notebooks it executes in parallel are the ones the build does."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def _tool():
    spec = importlib.util.spec_from_file_location(
        "execute_notebooks", ROOT / "tools" / "execute_notebooks.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_it_executes_every_chapter_and_solution_and_no_exercise():
    paths = _tool().notebooks_to_execute(ROOT)
    expected = sorted((ROOT / "book").glob("*.ipynb")) + sorted(
        (ROOT / "solutions").glob("*.ipynb")
    )
    assert sorted(paths) == sorted(expected)
    assert not [path for path in paths if "exercises" in path.parts]


def test_the_table_of_contents_is_read_in_order_with_nested_sections():
    toc = {
        "root": "intro",
        "parts": [
            {"chapters": [{"file": "a", "sections": [{"file": "a1"}]}, {"file": "b"}]},
            {"chapters": [{"file": "c"}]},
        ],
    }
    assert _tool().toc_files(toc) == ["intro", "a", "a1", "b", "c"]


def test_the_exclude_patterns_of_the_config_are_honoured(tmp_path):
    (tmp_path / "x").mkdir()
    for name in ("intro", "x/one", "x/two"):
        (tmp_path / f"{name}.ipynb").write_text("{}")
    config = {"execute": {"execute_notebooks": "cache", "exclude_patterns": ["x/t*"]}}
    (tmp_path / "_config.yml").write_text(yaml.safe_dump(config))
    toc = {"root": "intro", "chapters": [{"file": "x/one"}, {"file": "x/two"}]}
    (tmp_path / "_toc.yml").write_text(yaml.safe_dump(toc))
    assert _tool().notebooks_to_execute(tmp_path) == [
        tmp_path / "intro.ipynb",
        tmp_path / "x/one.ipynb",
    ]
