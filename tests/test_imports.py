"""What importing the package and running ``suspension evaluate`` load (behaviour, not timing).

Each check runs in a fresh interpreter and reads ``sys.modules`` there: the package and the
frequency-domain evaluation need numpy and the models, not the modes' eigensolver
(scipy.linalg), the digital filter design (scipy.signal), the time-domain integrators
(scipy.integrate) or plotting (matplotlib).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

SOURCE = str(Path(__file__).resolve().parents[1] / "src")
HEAVY = ("scipy.linalg", "scipy.signal", "scipy.integrate", "matplotlib", "anywidget")
#: The package's own modules that the frequency-domain evaluation of a design does not use.
UNUSED = ("suspension.integrate", "suspension.multiobjective", "suspension.simulation")


def loaded_after(code: str, watched=HEAVY) -> set[str]:
    """The ``watched`` modules in ``sys.modules`` after running ``code`` in a new interpreter."""
    probe = f"{code}\nimport json, sys\nprint(json.dumps(sorted(sys.modules)))"
    environment = dict(os.environ, PYTHONPATH=SOURCE)
    result = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, env=environment, check=True
    )
    modules = json.loads(result.stdout.splitlines()[-1])
    return {name for name in watched if name in modules}


def test_import_suspension_loads_no_filter_design_integrator_or_plotting():
    assert loaded_after("import suspension", HEAVY + UNUSED) == set()


def test_evaluate_one_design_loads_none_of_them_either():
    code = (
        "import contextlib, io\n"
        "from suspension.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    assert main(['evaluate']) == 0"
    )
    assert loaded_after(code, HEAVY + UNUSED) == set()


@pytest.mark.parametrize(
    ("name", "module"),
    [
        ("simulate", "scipy.integrate"),
        ("SimulationResult", "scipy.integrate"),
        ("nsga2", "suspension.multiobjective"),
        ("solve_rk45", "suspension.integrate"),
        ("DORMAND_PRINCE", "suspension.integrate"),
    ],
)
def test_the_lazy_names_still_work_and_load_their_module_when_used(name, module):
    code = f"import suspension\nassert suspension.{name} is not None"
    assert module in loaded_after(code, HEAVY + UNUSED)


def test_the_public_names_are_all_there():
    code = (
        "import suspension\n"
        "missing = [n for n in suspension.__all__ if not hasattr(suspension, n)]\n"
        "assert not missing, missing\n"
        "assert set(suspension.__all__) <= set(dir(suspension))"
    )
    loaded_after(code)


def test_the_digital_wk_filter_imports_scipy_signal_when_it_is_used():
    code = (
        "import numpy as np\n"
        "from suspension import comfort\n"
        "assert comfort.wk_filter(np.ones(64), 0.01).shape == (64,)"
    )
    assert "scipy.signal" in loaded_after(code)


def test_an_unknown_attribute_is_still_an_attribute_error():
    code = (
        "import suspension\n"
        "try:\n"
        "    suspension.no_such_name\n"
        "except AttributeError as error:\n"
        "    assert 'no_such_name' in str(error)\n"
        "else:\n"
        "    raise SystemExit('no AttributeError')"
    )
    loaded_after(code)


def test_star_import_gives_every_public_name():
    code = "from suspension import *\nassert callable(simulate) and SimulationResult\n"
    assert "scipy.integrate" in loaded_after(code)


def test_the_modes_import_scipy_linalg_when_they_are_used():
    code = "from suspension import HalfCar\nassert HalfCar().natural_frequencies().shape == (4,)"
    assert "scipy.linalg" in loaded_after(code)
