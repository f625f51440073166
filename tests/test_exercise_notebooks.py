"""Untouched exercises run top to bottom: every check prints "Not done yet", nothing raises.

Under grading (nbgrader sets ``NBGRADER_EXECUTION``; ``SUSPENSION_STRICT_CHECKS=1`` does the same)
every check cell raises instead, so that an untouched task scores no points.
"""

import os
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

from suspension.grading import NOT_DONE

ROOT = Path(__file__).resolve().parents[1]
EXERCISES = sorted((ROOT / "exercises").glob("*.ipynb"))


def execute(path, **environment):
    notebook = nbformat.read(path, as_version=4)
    saved = dict(os.environ)
    os.environ.pop("NBGRADER_EXECUTION", None)
    os.environ.pop("SUSPENSION_STRICT_CHECKS", None)
    os.environ.update(environment)
    try:  # the kernel inherits the environment of this process
        NotebookClient(
            notebook, timeout=120, kernel_name="python3", allow_errors=True,
            resources={"metadata": {"path": str(path.parent)}},
        ).execute()
    finally:
        os.environ.clear()
        os.environ.update(saved)
    return notebook


def text_of(cell):
    return "".join(output.get("text", "") for output in cell.outputs
                   if output.output_type == "stream")


@pytest.mark.parametrize("path", EXERCISES, ids=lambda p: p.name)
def test_untouched_exercise_runs_top_to_bottom_saying_not_done_yet(path):
    notebook = execute(path)
    checks = 0
    for index, cell in enumerate(notebook.cells):
        if cell.cell_type != "code":
            continue
        errors = [output for output in cell.outputs if output.output_type == "error"]
        assert not errors, f"{path.name} cell {index} raised {errors[0].ename}: {errors[0].evalue}"
        if "check" in cell.metadata.get("tags", []):
            checks += 1
            assert text_of(cell).startswith(NOT_DONE), f"{path.name} cell {index}: {text_of(cell)}"
    assert checks >= 4


@pytest.mark.parametrize("path", EXERCISES[:1], ids=lambda p: p.name)
def test_untouched_exercise_fails_every_check_when_graded(path):
    notebook = execute(path, NBGRADER_EXECUTION="autograde")
    checks = [cell for cell in notebook.cells if "check" in cell.metadata.get("tags", [])]
    for cell in checks:
        errors = [output for output in cell.outputs if output.output_type == "error"]
        assert errors and errors[0].ename == "AssertionError"
        assert errors[0].evalue.startswith(NOT_DONE), errors[0].evalue
    other = [cell for cell in notebook.cells
             if cell.cell_type == "code" and cell not in checks]
    assert not any(output.output_type == "error" for cell in other for output in cell.outputs)
