"""The dense reference front: a grid over the bounds, its non-dominated designs."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from suspension import RandomRoad, hypervolume
from suspension.multiobjective import fast_non_dominated_sort
from suspension.problem import SuspensionProblem, reference_front

PROBLEM = SuspensionProblem(road=RandomRoad(roughness="C", velocity=20.0, seed=0))


def brute_force_grid(problem, points):
    # every design of the grid, built one tuple at a time (itertools, not meshgrid)
    axes = [np.linspace(low, high, points) for low, high in problem.bounds]
    return np.array(list(itertools.product(*axes)))


def test_front_of_a_tiny_grid_is_the_first_front_of_the_papers_sort():
    X, F = reference_front(PROBLEM, points=4, chunk=7)  # 256 designs, chunks that do not divide
    grid = brute_force_grid(PROBLEM, 4)
    grid_F = PROBLEM.evaluate(grid)
    first = fast_non_dominated_sort(grid_F)[0][0]
    assert 0 < len(first) < len(grid)
    np.testing.assert_array_equal(X, grid[np.sort(first)])
    np.testing.assert_allclose(F, grid_F[np.sort(first)], rtol=1e-12)


def test_no_returned_design_is_dominated_by_another():
    _, F = reference_front(PROBLEM, points=6)
    no_worse = np.all(F[:, None, :] <= F[None, :, :], axis=2)
    better = np.any(F[:, None, :] < F[None, :, :], axis=2)
    assert not np.any(no_worse & better)


@pytest.fixture(scope="module")
def grid_front():
    return reference_front(PROBLEM, points=10)[1]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_nsga2_fronts_do_not_beat_the_reference_by_more_than_half_a_per_cent(seed, grid_front):
    # A 10^4 grid samples the box finely enough that a short NSGA-II run cannot exceed its
    # hypervolume by more than 0.5 % (at the chapter's reference point: twice the default
    # car's objectives); it stays below it in fact.
    default = PROBLEM.evaluate(PROBLEM.car.design[None])[0]
    ref = 2.0 * default
    run = PROBLEM.optimize(pop_size=40, generations=20, seed=seed)
    assert hypervolume(run.F, ref) <= 1.005 * hypervolume(grid_front, ref)


@pytest.mark.parametrize(("option", "value"), [("points", 1), ("points", 2.5), ("chunk", 0)])
def test_bad_grid_settings_are_refused(option, value):
    with pytest.raises(ValueError, match=f"{option} must be an integer"):
        reference_front(PROBLEM, **{option: value})
