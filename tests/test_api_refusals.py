"""The API refuses what it used to answer silently wrong: overflow, complex and bool designs."""

import numpy as np
import pytest

from suspension import HalfCar, RandomRoad, hypervolume
from suspension.objectives import objective_matrix


def test_designs_that_overflow_are_refused_naming_the_row():
    """Refused by the frequency solver's finiteness check, which names the design."""
    with pytest.raises(ValueError, match=r"the design HalfCar\(k3=1e\+300.*no finite"):
        objective_matrix([[1e300] * 4], HalfCar(), RandomRoad())
    designs = [[18000, 22000, 1600, 1500], [1e300] * 4]
    with pytest.raises(ValueError, match=r"design 1 of 2 \(HalfCar: k3=1e\+300.*no finite"):
        objective_matrix(designs, HalfCar(), RandomRoad())


@pytest.mark.parametrize(
    ("designs", "words"),
    [
        ([[20000 + 1j, 22000, 1800, 1500]], "complex"),
        ([[True, 22000, 1800, 1500]], "True/False"),
        (np.array([[20000, 22000, 1800, 1500]], dtype=complex), "complex"),
        (np.ones((1, 4), dtype=bool), "True/False"),
    ],
)
def test_complex_and_bool_designs_are_refused(designs, words):
    with pytest.raises(ValueError, match=words):
        objective_matrix(designs, HalfCar(), RandomRoad())


def test_a_hypervolume_that_overflows_is_refused():
    with pytest.raises(ValueError, match="overflows"):
        hypervolume([[-1e308, -1e308]], [1e308, 1e308])
    assert hypervolume([[1.0, 2.0], [2.0, 1.0]], [3.0, 3.0]) == 3.0
