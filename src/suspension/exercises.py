"""Generate the student notebooks of ``exercises/`` from the answers in ``solutions/``.

Every code region between ``### BEGIN SOLUTION`` and ``### END SOLUTION`` is replaced by::

    # YOUR CODE HERE
    raise NotImplementedError()

at the indentation of the ``BEGIN`` marker (the markers of nbgrader, so a lecturer can also run
nbgrader on ``solutions/``). A title ``# Solutions: ...`` becomes ``# Exercises: ...``. Outputs and execution counts are stripped, cell metadata (nbgrader's
included) is kept, and the result is written atomically. Running it twice changes nothing.

Usage::

    python -m suspension.exercises solutions exercises          # write exercises/
    python -m suspension.exercises --check                      # exit 1 if exercises/ drifted

(the folders default to ``solutions`` and ``exercises`` of the current directory).
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

import nbformat

from suspension.files import write_atomically

BEGIN = "### BEGIN SOLUTION"
END = "### END SOLUTION"
STUB = ("# YOUR CODE HERE", "raise NotImplementedError()")
SOLUTION_TITLE, EXERCISE_TITLE = "# Solutions:", "# Exercises:"
_MARKER = re.compile(r"^(?P<indent>\s*)### (?P<which>BEGIN|END) SOLUTION\s*$")


def strip_solution(source: str) -> str:
    """Replace each solution region of a cell's source with the stub.

    Raises
    ------
    ValueError
        If the markers are unbalanced (a ``BEGIN`` without its ``END`` or the reverse).
    """
    lines_out: list[str] = []
    inside = False
    for number, line in enumerate(source.splitlines(), start=1):
        match = _MARKER.match(line)
        if match and match["which"] == "BEGIN":
            if inside:
                raise ValueError(f"line {number}: {BEGIN} inside another solution region")
            inside = True
            lines_out.extend(match["indent"] + stub for stub in STUB)
        elif match and match["which"] == "END":
            if not inside:
                raise ValueError(f"line {number}: {END} without a {BEGIN} before it")
            inside = False
        elif not inside:
            lines_out.append(line)
    if inside:
        raise ValueError(f"a {BEGIN} region is not closed by {END}")
    return "\n".join(lines_out)


def exercise_notebook(solution: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """The student version of a solution notebook (a new object; the input is not changed)."""
    notebook = nbformat.from_dict(solution)
    for cell in notebook.cells:
        if cell.cell_type == "code":
            cell.source = strip_solution(cell.source)
            cell.outputs = []
            cell.execution_count = None
        elif cell.cell_type == "markdown" and cell.source.startswith(SOLUTION_TITLE):
            cell.source = EXERCISE_TITLE + cell.source[len(SOLUTION_TITLE) :]
        elif cell.cell_type == "markdown" and BEGIN in cell.source:
            cell.source = strip_solution(cell.source).replace(
                "\n".join(STUB), "YOUR ANSWER HERE"
            )
    notebook.metadata.pop("widgets", None)
    return notebook


def render(notebook: nbformat.NotebookNode) -> str:
    """The notebook as the exact text written to disk."""
    return nbformat.writes(notebook, version=4) + "\n"


def generate(solutions: Path, exercises: Path, check: bool = False) -> list[Path]:
    """Write (or, with ``check``, compare) one exercise notebook per solution notebook.

    Returns
    -------
    list of Path
        The exercise notebooks that were out of date (with ``check``, nothing is written).
    """
    if not solutions.is_dir():
        raise ValueError(f"solutions folder {str(solutions)!r} does not exist")
    stale = []
    for source in sorted(solutions.glob("*.ipynb")):
        text = render(exercise_notebook(nbformat.read(source, as_version=4)))
        target = exercises / source.name
        current = target.read_text(encoding="utf-8") if target.exists() else None
        if current != text:
            stale.append(target)
            if not check:
                write_atomically(target, text, name="exercise notebook")
    expected = {source.name for source in solutions.glob("*.ipynb")}
    orphans = [p for p in sorted(exercises.glob("*.ipynb")) if p.name not in expected]
    if not check:
        for orphan in orphans:  # an exercise whose solution was removed
            orphan.unlink()
    return stale + orphans


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point; returns the exit status."""
    parser = argparse.ArgumentParser(
        prog="python -m suspension.exercises",
        description="Generate exercises/ from solutions/ (solution regions become stubs).",
    )
    parser.add_argument("solutions", type=Path, nargs="?", default=Path("solutions"),
                        help="folder of solution notebooks (default: solutions)")
    parser.add_argument("exercises", type=Path, nargs="?", default=Path("exercises"),
                        help="folder the exercise notebooks go to (default: exercises)")
    parser.add_argument(
        "--check", action="store_true", help="only compare; exit 1 when exercises/ is stale"
    )
    arguments = parser.parse_args(argv)
    try:
        stale = generate(arguments.solutions, arguments.exercises, check=arguments.check)
    except ValueError as error:
        parser.exit(2, f"error: {error}\n")
    if arguments.check:
        for path in stale:
            print(f"out of date: {path} (run `make exercises`)")
        return 1 if stale else 0
    for path in stale:
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
