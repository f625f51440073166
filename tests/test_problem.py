"""The suspension problem, its objectives, the knee point and NSGA-II's resume."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from suspension import HalfCar, HarmonicRoad, RandomRoad, rms_response, simulate
from suspension.comfort import wk_magnitude
from suspension.multiobjective import Checkpoint, nsga2
from suspension.objectives import PAPER_OBJECTIVES, objective_matrix
from suspension.problem import SuspensionProblem, best_within_limit, default_bounds, knee_point
from suspension.zdt import ZDT1

ROAD = RandomRoad(roughness="C", velocity=20.0)
DESIGNS = np.array([[18_000.0, 22_000.0, 1_600.0, 1_500.0], [30_000.0, 15_000.0, 3_000.0, 900.0]])


def test_paper_objectives_are_the_rms_of_the_named_outputs():
    F = objective_matrix(DESIGNS, road=ROAD)
    for row, design in enumerate(DESIGNS):
        car = HalfCar().replace(k3=design[0], k4=design[1], c1=design[2], c2=design[3])
        rms = rms_response(car, ROAD)
        np.testing.assert_allclose(F[row], [rms[name] for name in PAPER_OBJECTIVES], rtol=1e-12)


def test_frequency_and_exact_time_domain_objectives_agree_on_a_periodic_road():
    # one harmonic at 2 Hz: after 20 s of run-in the RMS over whole periods is the steady state
    road = HarmonicRoad([0.1], [0.01], [0.3])
    frequency = objective_matrix(DESIGNS, road=road, velocity=20.0)
    exact = objective_matrix(DESIGNS, road=road, velocity=20.0, method="exact",
                             duration=30.0, dt=0.0005, start=20.0)
    np.testing.assert_allclose(exact, frequency, rtol=2e-3)


def test_weighted_acceleration_is_the_wk_weighted_sum_of_harmonics():
    road = HarmonicRoad([0.05, 0.2], [0.01, 0.002], [0.0, 1.0])
    car = HalfCar()
    F = objective_matrix(car.design[None, :], car, road, 20.0,
                         ("body_acceleration", "body_acceleration_wk"))
    f = np.array([0.05, 0.2]) * 20.0
    H = car.frequency_response(f, velocity=20.0, output="body_acceleration")
    expected = math.sqrt(np.sum(np.abs(H * road.amplitudes * wk_magnitude(f)) ** 2) / 2)
    assert F[0, 1] == pytest.approx(expected, rel=1e-12)


def test_default_bounds_follow_the_stated_ride_frequencies_and_damping_ratios():
    car = HalfCar()
    bounds = default_bounds(car)
    front = car.ms * car.b / (car.a + car.b)
    f_low = math.sqrt(bounds[0, 0] / front) / (2 * math.pi)
    f_high = math.sqrt(bounds[0, 1] / front) / (2 * math.pi)
    assert (f_low, f_high) == pytest.approx((0.7, 1.6))
    assert bounds[2, 0] / (2 * math.sqrt(bounds[0, 0] * front)) == pytest.approx(0.1)
    assert bounds[2, 1] / (2 * math.sqrt(bounds[0, 1] * front)) == pytest.approx(0.6)
    # the default car's own design lies inside them
    assert np.all((bounds[:, 0] < car.design) & (car.design < bounds[:, 1]))


def test_travel_limit_constraint_is_respected_by_the_front():
    problem = SuspensionProblem(road=ROAD, travel_limit=0.010)
    result = problem.optimize(pop_size=24, generations=15, seed=4)
    assert np.all(result.violation == 0.0)
    assert np.all(result.F[:, 1:] <= 0.010)
    np.testing.assert_allclose(problem.constraints(result.X), result.F[:, 1:] - 0.010)


def test_optimizing_tyre_stiffness_too():
    problem = SuspensionProblem(road=ROAD, variables=("k3", "k4", "c1", "c2", "k1", "k2"))
    X = np.column_stack([DESIGNS, [150e3, 250e3], [200e3, 180e3]])
    F = problem.evaluate(X)
    car = HalfCar().replace(k1=150e3, k2=200e3)
    np.testing.assert_allclose(F[0], objective_matrix(DESIGNS[:1], car, ROAD)[0], rtol=1e-12)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"objectives": ("comfort",)}, "objectives must be chosen from"),
        ({"variables": ("k3", "k9")}, "variables: 'k9' is not a parameter of HalfCar"),
        ({"variables": ("k3", "k3")}, "variables must name distinct parameters"),
        ({"bounds": np.ones((3, 2))}, r"bounds must have shape \(4, 2\)"),
        ({"bounds": [[2e4, 1e4]] * 4}, "bounds of k3 must satisfy"),
        ({"velocity": -3.0}, "velocity must be positive"),
        ({"travel_limit": 0.0}, "travel_limit must be positive"),
        ({"car": "sedan"}, "car must be a vehicle model"),
    ],
)
def test_bad_problem_settings(changes, message):
    with pytest.raises(ValueError, match=message):
        SuspensionProblem(**changes)


def test_knee_point_of_a_convex_front():
    t = np.linspace(0.0, 1.0, 101)
    front = np.column_stack([t, (1 - np.sqrt(t)) ** 2])  # symmetric about t = 1 - sqrt(t)
    knee = knee_point(front)
    assert front[knee, 0] == pytest.approx(front[knee, 1], abs=0.02)
    assert knee_point([[1.0, 2.0]]) == 0
    with pytest.raises(ValueError, match="F must"):
        knee_point(np.empty((0, 2)))


def test_nsga2_resumed_from_any_checkpoint_equals_the_uninterrupted_run():
    problem = ZDT1(n_var=8)
    whole = nsga2(problem, problem.bounds, 20, 15, seed=11)
    checkpoints = {}

    def keep(record):
        checkpoints[record.number] = record.checkpoint

    nsga2(problem, problem.bounds, 20, 15, seed=11, callback=keep)
    for number in (1, 7, 14):
        restored = Checkpoint.from_dict(json.loads(json.dumps(checkpoints[number].to_dict())))
        rest = nsga2(problem, problem.bounds, 20, 15, seed=11, resume_from=restored)
        np.testing.assert_array_equal(rest.population_X, whole.population_X)
        np.testing.assert_array_equal(rest.F, whole.F)
        assert [g.number for g in rest.history] == list(range(number + 1, 16))
        assert rest.n_evaluations == whole.n_evaluations


def test_resume_from_a_checkpoint_of_another_population_size_is_refused():
    problem = ZDT1(n_var=8)
    saved = {}
    nsga2(problem, problem.bounds, 20, 3, seed=1, callback=lambda g: saved.update(c=g.checkpoint))
    with pytest.raises(ValueError, match="resume_from holds a population of shape"):
        nsga2(problem, problem.bounds, 24, 5, seed=1, resume_from=saved["c"])
    with pytest.raises(ValueError, match="not an NSGA-II checkpoint"):
        Checkpoint.from_dict({"number": 1})


def test_simulate_is_exported_as_a_function():
    result = simulate(HalfCar(), ROAD, 20.0, 1.0, 0.01, method="exact")
    assert result.t[-1] == pytest.approx(1.0)


def test_best_within_limit_against_a_plain_loop():
    rng = np.random.default_rng(8)
    F = rng.random((40, 3)) * [1.0, 0.02, 0.02]
    F[7] = [0.01, 0.010, 0.010]  # the most comfortable, exactly at the limit: it qualifies
    best, best_value = None, np.inf
    for row, (comfort, front, rear) in enumerate(F):
        if front <= 0.010 and rear <= 0.010 and comfort < best_value:
            best, best_value = row, comfort
    assert best_within_limit(F, 0.010) == best == 7
    assert best_within_limit(F, 1.0) == int(np.argmin(F[:, 0]))
    assert best_within_limit(F, 0.015, objective=1, limited=(2,)) == int(
        np.flatnonzero(F[:, 2] <= 0.015)[np.argmin(F[F[:, 2] <= 0.015, 1])]
    )
    with pytest.raises(ValueError, match="no design meets limit = 1e-06"):
        best_within_limit(F, 1e-6)
    with pytest.raises(ValueError, match="columns 0..2"):
        best_within_limit(F, 0.01, limited=(3,))


def test_wheelbase_filter_frequencies_are_zeros_of_the_bounce_input():
    car = HalfCar()
    frequencies = car.wheelbase_filter_frequencies(20.0, 4)
    np.testing.assert_allclose(frequencies, [4.0, 12.0, 20.0, 28.0])  # (a + b) / v = 0.125 s
    tau = car.rear_delay(20.0)
    bounce_input = np.abs(1 + np.exp(-2j * np.pi * frequencies * tau)) / 2
    np.testing.assert_allclose(bounce_input, 0.0, atol=1e-12)
    with pytest.raises(ValueError, match="count must be an integer >= 1"):
        car.wheelbase_filter_frequencies(20.0, 0)
