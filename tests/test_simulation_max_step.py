"""simulate(max_step=...): the adaptive methods cannot step over an isolated bump.

Starting from rest on a flat road, the error estimate of RK45 is zero, so the step grows tenfold
at every step; a short bump ahead is never seen by any stage unless the step is limited. The
exact method (first-order hold on the output grid) sees it and is the reference.
"""

import numpy as np
import pytest

from suspension import BumpRoad
from suspension.half_car import HalfCar
from suspension.simulation import simulate


def Bump():
    """A (1 - cos) bump 5 cm high and 1 m long, 2 m ahead of the front tyre."""
    return BumpRoad(peak=0.05, length=1.0, start=2.0)


@pytest.fixture(scope="module")
def exact():
    return simulate(HalfCar(), Bump(), 10.0, 1.5, 1e-4, method="exact")


@pytest.mark.parametrize("method", ["rk45", "scipy"])
def test_without_max_step_the_bump_is_missed(method, exact):
    blind = simulate(HalfCar(), Bump(), 10.0, 1.5, 1e-3, method=method)
    peak = np.max(np.abs(exact["body_displacement"]))
    assert peak > 0.01
    assert np.max(np.abs(blind["body_displacement"])) < 1e-6 * peak


@pytest.mark.parametrize("method", ["rk45", "scipy"])
def test_with_max_step_the_bump_is_resolved(method, exact):
    careful = simulate(HalfCar(), Bump(), 10.0, 1.5, 1e-3, method=method, max_step=0.01)
    reference = exact["body_displacement"][::10]
    peak = np.max(np.abs(reference))
    assert np.max(np.abs(careful["body_displacement"] - reference)) < 1e-3 * peak


def test_max_step_limits_the_steps_and_is_ignored_by_exact():
    result = simulate(HalfCar(), Bump(), 10.0, 1.0, 1e-3, method="rk45", max_step=0.01)
    assert result.cost["n_accepted"] >= 100          # 1 s in steps of at most 10 ms
    plain = simulate(HalfCar(), Bump(), 10.0, 1.0, 1e-3, method="exact")
    limited = simulate(HalfCar(), Bump(), 10.0, 1.0, 1e-3, method="exact", max_step=0.01)
    assert np.array_equal(plain.states, limited.states)


@pytest.mark.parametrize("bad", [0.0, -0.01, float("nan"), "10 ms"])
def test_a_bad_max_step_names_the_parameter(bad):
    with pytest.raises(ValueError, match="max_step"):
        simulate(HalfCar(), Bump(), 10.0, 1.0, 1e-3, method="rk45", max_step=bad)
