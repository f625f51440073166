"""Ctrl-C while ``suspension`` loads its modules: exit 130, one line, no traceback.

The interrupt is made to land inside the imports, not before or after them, by a meta-path
finder that -- when numpy (the package's first heavy import) is looked for -- writes a marker
file and sleeps; the test waits for the marker and sends SIGINT. The console script is run as
the launcher pip generates from ``[project.scripts]`` runs it (``from module import function;
sys.exit(function())``), so the test follows pyproject.toml.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

SLOW_IMPORT = """
import sys, time
from pathlib import Path

class SlowNumpy:
    def find_spec(self, name, path=None, target=None):
        if name == "numpy":
            sys.meta_path.remove(self)
            Path(sys.argv[-1]).write_text("importing numpy")
            time.sleep(60)
        return None

sys.meta_path.insert(0, SlowNumpy())
"""


def _console_script() -> str:
    """The launcher of the ``suspension`` script, as pip writes it from pyproject.toml."""
    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    module, _, function = scripts["suspension"].partition(":")
    return f"import sys\nfrom {module} import {function}\nsys.exit({function}())\n"


def _interrupt_during_imports(tmp_path, program: list[str]) -> subprocess.CompletedProcess:
    marker = tmp_path / "marker"
    hook = tmp_path / "hook.py"
    hook.write_text(SLOW_IMPORT)
    # runpy-free: the hook runs first, then the program exactly as its launcher would
    code = f"exec(open({str(hook)!r}).read())\n" + program[1]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT / "src"), str(tmp_path)]))
    process = subprocess.Popen(
        [sys.executable, "-c", code, "evaluate", str(marker)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
        env=env,
    )
    deadline = time.monotonic() + 60
    while not marker.exists():
        assert process.poll() is None, process.communicate()
        assert time.monotonic() < deadline, "the imports never reached numpy"
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    stdout, stderr = process.communicate(timeout=60)
    return subprocess.CompletedProcess(process.args, process.returncode, stdout, stderr)


def test_python_dash_m_during_the_package_imports(tmp_path):
    result = _interrupt_during_imports(
        tmp_path, ["-m", "import runpy\nrunpy.run_module('suspension', run_name='__main__')\n"]
    )
    assert result.returncode == 130 and "Traceback" not in result.stderr, result.stderr


def test_console_script_is_the_import_free_entry():
    assert "suspension.cli" not in _console_script()  # cli imports the package outside any try


@pytest.mark.parametrize(
    "program",
    [
        ("console script", _console_script()),
        (
            "entry module",
            "import runpy\nrunpy.run_module('suspension_console', run_name='__main__')\n",
        ),
    ],
    ids=lambda item: item[0],
)
def test_ctrl_c_during_the_imports_is_one_line_and_exit_130(tmp_path, program):
    result = _interrupt_during_imports(tmp_path, list(program))
    assert result.returncode == 130, result.stderr
    assert "Traceback" not in result.stderr, result.stderr
    lines = result.stderr.strip().splitlines()
    assert lines == ["suspension: interrupted while loading; nothing was started"], result.stderr
    assert result.stdout == ""
