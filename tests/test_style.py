"""One code style: ruff (configured in pyproject.toml) on package, tests and notebooks."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize(
    "command",
    [["check", "--output-format", "concise"], ["format", "--check"]],
    ids=["lint", "format"],
)
def test_ruff_finds_nothing(command):
    process = subprocess.run(
        [sys.executable, "-m", "ruff", *command, "."],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    assert process.returncode == 0, (
        f"ruff {' '.join(command)} failed (fix with: .venv/bin/ruff check --fix . && "
        f".venv/bin/ruff format .):\n{process.stdout[-4000:]}{process.stderr[-2000:]}"
    )
