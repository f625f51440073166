"""The build helpers in tools/: the table of contents without solutions, and the asset copy."""

import importlib.util
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_toc_without_solutions_keeps_everything_else():
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    reduced = load("toc_without_solutions").without_solutions(toc)
    files = [c["file"] for part in reduced["parts"] for c in part["chapters"]]
    assert files and not [f for f in files if f.startswith("solutions/")]
    original = [c["file"] for part in toc["parts"] for c in part["chapters"]]
    assert files == [f for f in original if not f.startswith("solutions/")]
    assert reduced["root"] == toc["root"]


def test_no_chapter_links_to_a_solution_page():
    # a lecturer's build without solutions must stay warning-free
    for chapter in (ROOT / "book").glob("*.ipynb"):
        assert "../solutions/" not in chapter.read_text(encoding="utf-8"), chapter.name


def test_vendored_assets_are_complete(tmp_path):
    node_modules = ROOT / "node_modules"
    if not node_modules.exists():
        import pytest

        pytest.skip("node_modules missing: make assets")
    target = tmp_path / "vendor"
    load("vendor_assets").vendor(node_modules, target, tmp_path / "widgets")
    for name in ("require.js", "html-manager/embed-amd.js", "mathjax/tex-chtml.js",
                 "anywidget/index.js"):
        assert (target / name).is_file()
    assert (tmp_path / "widgets" / "uPlot.iife.min.js").is_file()
    assert list((target / "html-manager").glob("*.woff2"))
    assert list((target / "mathjax/output/chtml/fonts/woff-v2").glob("*.woff"))
    assert not (tmp_path / "vendor.tmp").exists()


def test_config_without_solutions_hides_folded_answers_and_keeps_the_rest():
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    reduced = load("toc_without_solutions").config_without_solutions(config)
    assert reduced["sphinx"]["config"]["hide_solutions"] is True
    assert reduced["sphinx"]["config"]["html_static_path"] == config["sphinx"]["config"]["html_static_path"]
    assert "hide_solutions" not in config["sphinx"]["config"]  # the input is not changed
