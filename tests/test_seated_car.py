"""The seated half-car: matrices from its energies, steady state against time runs, the solvers."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from suspension import HarmonicRoad, RandomRoad, batched_frequency_response, rms_response, simulate
from suspension.comfort import WK, wk_magnitude
from suspension.half_car import HalfCar
from suspension.objectives import objective_matrix
from suspension.problem import SuspensionProblem, default_bounds
from suspension.seated_car import SEATED_CAR_OUTPUTS, SeatedHalfCar

CAR = SeatedHalfCar(seat_position=0.4, c_seat=900.0)


def hessian(function, n, h=1e-3):
    """Second derivatives of ``function(x)`` at ``x = 0`` by central differences (exact for a
    quadratic form, up to round-off)."""
    H = np.zeros((n, n))
    E = np.eye(n) * h
    for i in range(n):
        for j in range(n):
            H[i, j] = (
                function(E[i] + E[j])
                - function(E[i] - E[j])
                - function(-E[i] + E[j])
                + function(-E[i] - E[j])
            ) / (4 * h * h)
    return H


def kinetic(car, v):
    zs, theta, z1, z2, zp = v
    return 0.5 * (
        car.ms * zs**2 + car.Iy * theta**2 + car.m1 * z1**2 + car.m2 * z2**2 + car.m_seat * zp**2
    )


def potential(car, x):
    (zs, theta, z1, z2, zp), (q1, q2) = x[:5], x[5:]
    d = car.seat_position
    return 0.5 * (
        car.k3 * (zs + car.a * theta - z1) ** 2
        + car.k4 * (zs - car.b * theta - z2) ** 2
        + car.k1 * (z1 - q1) ** 2
        + car.k2 * (z2 - q2) ** 2
        + car.k_seat * (zp - zs - d * theta) ** 2
    )


def dissipation(car, v):
    zs, theta, z1, z2, zp = v
    d = car.seat_position
    return 0.5 * (
        car.c1 * (zs + car.a * theta - z1) ** 2
        + car.c2 * (zs - car.b * theta - z2) ** 2
        + car.c_seat * (zp - zs - d * theta) ** 2
    )


def test_matrices_are_the_hessians_of_the_energies():
    M, C, K, F = CAR.matrices()
    np.testing.assert_allclose(M, hessian(lambda v: kinetic(CAR, v), 5), rtol=1e-9, atol=1e-6)
    H = hessian(lambda x: potential(CAR, x), 7)
    np.testing.assert_allclose(K, H[:5, :5], rtol=1e-9, atol=1e-3)
    np.testing.assert_allclose(F, -H[:5, 5:], rtol=1e-9, atol=1e-3)
    np.testing.assert_allclose(C, hessian(lambda v: dissipation(CAR, v), 5), rtol=1e-9, atol=1e-4)


def test_outputs_are_the_named_combinations():
    rng = np.random.default_rng(3)
    z, v, a, q = rng.normal(size=5), rng.normal(size=5), rng.normal(size=5), rng.normal(size=2)
    S0, S1, S2, D = CAR.output_matrices()
    y = dict(zip(SEATED_CAR_OUTPUTS, S0 @ z + S1 @ v + S2 @ a + D @ q))
    assert y["seat_acceleration"] == a[4]
    assert y["seat_travel"] == pytest.approx(z[4] - z[0] - CAR.seat_position * z[1])
    assert y["travel_front"] == pytest.approx(z[0] + CAR.a * z[1] - z[2])
    assert y["tyre_force_rear"] == pytest.approx(CAR.k2 * (q[1] - z[3]))
    assert CAR.vehicle().unit_of["seat_acceleration_wk"] == "m/s^2"


def test_the_seat_alone_has_its_own_frequency():
    """With the body and wheels held (very heavy), the only free mode is the seat's."""
    heavy = CAR.replace(ms=1e9, Iy=1e9, m1=1e9, m2=1e9)
    assert heavy.natural_frequencies()[-1] == pytest.approx(CAR.seat_frequency, rel=1e-6)
    assert SeatedHalfCar().seat_frequency == pytest.approx(3.98, abs=0.01)


def test_a_light_stiff_seat_leaves_the_half_car_and_follows_the_body():
    """A seat of 1 g on a very stiff spring moves with its mount, zs + d theta."""
    light = SeatedHalfCar(m_seat=1e-3, k_seat=1e7, c_seat=10.0, seat_position=0.4)
    road = RandomRoad(length=100.0, step=0.1)
    seated = rms_response(light, road)
    plain = rms_response(HalfCar(), road)
    for name in plain:
        assert seated[name] == pytest.approx(plain[name], rel=1e-5)
    # the body point under the seat, from the plain half-car's frequency responses
    n, amplitudes = road.complex_amplitudes()
    f = n * road.velocity
    H = batched_frequency_response(
        HalfCar(), f, road.velocity, outputs=("body_acceleration", "pitch_acceleration")
    )
    mount = H["body_acceleration"] + 0.4 * H["pitch_acceleration"]
    expected = math.sqrt(np.sum(np.abs(mount * amplitudes) ** 2) / 2.0)
    assert seated["seat_acceleration"] == pytest.approx(expected, rel=1e-5)


@pytest.mark.parametrize("method, rel", [("exact", 2e-4), ("rk45", 1e-3)])
def test_steady_state_matches_a_time_domain_run(method, rel):
    """One road harmonic at 3.2 Hz (near the seat resonance): RMS over whole periods after
    the transient has died away, against the frequency-domain steady state."""
    velocity, wavelength = 16.0, 5.0
    road = HarmonicRoad([1.0 / wavelength], [0.01], [0.3])
    period = wavelength / velocity
    dt = period / 200
    duration = 40 * period
    run = simulate(CAR, road, velocity, duration, dt, method=method, rtol=1e-8, atol=1e-11)
    steady = rms_response(
        CAR, road, velocity, weighting={"seat_acceleration_wk": ("seat_acceleration", WK)}
    )
    keep = run.t > duration - 20 * period + 1e-9
    for name in ("seat_acceleration", "seat_travel", "body_acceleration", "travel_rear"):
        measured = np.sqrt(np.mean(run[name][keep] ** 2))
        assert measured == pytest.approx(steady[name], rel=rel), name
    # The weighted seat acceleration: the digital Wk filter against |Wk(f)| at the harmonic.
    measured = np.sqrt(np.mean(run["seat_acceleration_wk"][keep] ** 2))
    assert measured == pytest.approx(steady["seat_acceleration_wk"], rel=5e-3)
    assert steady["seat_acceleration_wk"] == pytest.approx(
        steady["seat_acceleration"] * wk_magnitude(velocity / wavelength), rel=1e-12
    )


def test_batched_seat_designs_match_one_by_one():
    road = RandomRoad(length=80.0, step=0.1)
    designs = np.array(
        [
            [18_000.0, 22_000.0, 1600.0, 1500.0, 30_000.0, 500.0],
            [25_000.0, 15_000.0, 900.0, 2500.0, 80_000.0, 0.0],
        ]
    )
    batched = rms_response(CAR, road, designs=designs)
    for row, design in enumerate(designs):
        single = rms_response(CAR.with_design(design), road)
        for name, value in single.items():
            assert batched[name][row] == pytest.approx(value, rel=1e-12, abs=1e-300), name
    only_seat = rms_response(CAR, road, designs=designs[:, 4:], parameters=("k_seat", "c_seat"))
    assert only_seat["seat_acceleration"][0] == pytest.approx(
        rms_response(CAR.replace(k_seat=30_000.0, c_seat=500.0), road)["seat_acceleration"],
        rel=1e-12,
    )


def test_the_optimization_problem_takes_the_seated_car_unchanged():
    road = RandomRoad(length=80.0, step=0.1)
    problem = SuspensionProblem(
        car=SeatedHalfCar(),
        road=road,
        objectives=("seat_acceleration_wk", "travel_front", "travel_rear"),
    )
    assert problem.variables == ("k3", "k4", "c1", "c2", "k_seat", "c_seat")
    assert problem.units == ("m/s^2", "m", "m")
    low, high = problem.bounds[4]
    mass = SeatedHalfCar().m_seat
    assert math.sqrt(low / mass) / (2 * math.pi) == pytest.approx(1.5)
    assert math.sqrt(high / mass) / (2 * math.pi) == pytest.approx(6.0)
    X = np.vstack([problem.bounds.mean(axis=1), problem.bounds[:, 0]])
    F = problem.evaluate(X)
    expected = objective_matrix(
        X, SeatedHalfCar(), road, parameters=problem.variables, objectives=problem.objectives
    )
    np.testing.assert_array_equal(F, expected)
    result = problem.optimize(pop_size=8, generations=2, seed=1)
    assert result.F.shape[1] == 3 and np.all(np.isfinite(result.F))
    # the body-only objectives work too, with the seat's k, c fixed
    np.testing.assert_allclose(
        default_bounds(SeatedHalfCar(), ("k3",)), default_bounds(HalfCar(), ("k3",))
    )


def test_description_is_json_and_the_seat_cannot_leave_the_wheelbase():
    description = json.loads(json.dumps(CAR.vehicle().to_json()))
    assert description["coordinates"][-1] == "zp"
    assert description["comfort_outputs"] == ["body_acceleration", "seat_acceleration"]
    assert np.array(description["K"]).shape == (1, 5, 5)
    with pytest.raises(ValueError, match="seat_position must lie between the axles"):
        SeatedHalfCar(seat_position=1.2)
    with pytest.raises(ValueError, match=r"between the axles.*got -1.6 m \(design 1\)"):
        CAR.vehicle([[0.0], [-1.6]], parameters=("seat_position",))
    with pytest.raises(ValueError, match=r"m_seat must be positive \(> 0 kg\)"):
        SeatedHalfCar(m_seat=0.0)
    with pytest.raises(ValueError, match="seat_position must be a finite number"):
        SeatedHalfCar(seat_position=math.nan)
    assert CAR.without_seat() == HalfCar()
