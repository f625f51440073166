"""Tests of suspension.simulation: three methods against each other, the exact method against a
closed form, batches against single runs, and RMS values against the frequency domain."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from suspension.comfort import wk_magnitude
from suspension.frequency import rms_response
from suspension.half_car import HalfCar
from suspension.integrate import DORMAND_PRINCE
from suspension.problem import default_bounds
from suspension.quarter_car import QuarterCar
from suspension.road import BumpRoad, HarmonicRoad, RandomRoad
from suspension.simulation import _RoadForcing, foh_discretization, simulate

VELOCITY = 20.0
# Wavenumbers 0.05, 0.1 and 0.25 cycles/m at 20 m/s: 1, 2 and 5 Hz, a road periodic in 1 s.
PERIODIC_ROAD = HarmonicRoad([0.05, 0.1, 0.25], [0.01, 0.004, 0.001], [0.3, 1.0, 2.0])
DESIGNS = np.array(
    [
        [18_000.0, 22_000.0, 1600.0, 1500.0],
        [30_000.0, 15_000.0, 800.0, 2500.0],
        [12_000.0, 28_000.0, 2500.0, 900.0],
    ]
)


class RampRoad:
    """A road rising at a constant grade: h(x) = grade * x, so q(t) = grade * v * t."""

    def __init__(self, grade: float):
        self.grade = grade

    def at_time(self, t, velocity):
        return self.grade * velocity * np.asarray(t, dtype=float)


def relative_error(value, reference):
    return np.abs(value - reference).max() / np.abs(reference).max()


@pytest.fixture(scope="module")
def three_methods():
    car = HalfCar()
    return {
        method: simulate(car, PERIODIC_ROAD, VELOCITY, 2.0, 1e-3, method=method)
        for method in ("rk45", "scipy", "exact")
    }


def test_rk45_and_scipy_agree(three_methods):
    ours, ref = three_methods["rk45"], three_methods["scipy"]
    # The same Dormand-Prince algorithm with the same tolerances: equal up to round-off.
    assert ours.cost["nfev"] == ref.cost["nfev"]
    for name in ours.keys():
        assert relative_error(ours[name], ref[name]) < 1e-9, name


def test_exact_agrees_with_rk45(three_methods):
    # First-order hold at dt = 1 ms: a relative error ~ (2 pi 5 Hz dt)^2 / 12 ~ 1e-4 at most.
    exact, ours = three_methods["exact"], three_methods["rk45"]
    for name in exact.keys():
        assert relative_error(exact[name], ours[name]) < 5e-4, name


def test_exact_converges_at_second_order():
    car = QuarterCar()
    reference = simulate(
        car, PERIODIC_ROAD, VELOCITY, 1.0, 2.5e-4, method="scipy", rtol=1e-11, atol=1e-13
    )
    errors = []
    for step in (4, 2, 1):  # dt = 1 ms, 0.5 ms, 0.25 ms, sampled at the same times
        run = simulate(car, PERIODIC_ROAD, VELOCITY, 1.0, 2.5e-4 * step, method="exact")
        errors.append(relative_error(run["travel"], reference["travel"][::step]))
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.1)
    assert errors[1] / errors[2] == pytest.approx(4.0, rel=0.1)


@pytest.mark.parametrize("car", [QuarterCar(), HalfCar()], ids=["quarter", "half"])
def test_exact_is_exact_for_a_road_linear_in_time(car):
    road = RampRoad(grade=0.01)
    result = simulate(car, road, VELOCITY, 1.0, 0.01, method="exact")
    system = car.state_space()
    A, B = system.A, system.B
    # q(t) = q0 + c t: constant part (rear tyre starts lower) and slope.
    if B.shape[1] == 1:
        q0, c = np.zeros(1), np.array([road.grade * VELOCITY])
    else:
        delay = (car.a + car.b) / VELOCITY
        q0 = np.array([0.0, -road.grade * VELOCITY * delay])
        c = np.full(2, road.grade * VELOCITY)
    Ainv = np.linalg.inv(A)
    expected = []
    for t in result.t:
        growth = scipy.linalg.expm(A * t) - np.eye(A.shape[0])
        expected.append(growth @ Ainv @ B @ q0 + growth @ Ainv @ Ainv @ B @ c - Ainv @ B @ c * t)
    np.testing.assert_allclose(
        result.states, np.array(expected), rtol=0, atol=1e-10 * np.abs(expected).max()
    )


def test_foh_discretization_of_a_constant_input():
    A = np.array([[0.0, 1.0], [-4.0, -0.4]])
    B = np.array([[0.0], [1.0]])
    Phi, G0, G1 = foh_discretization(A, B, 0.1)
    np.testing.assert_allclose(Phi, scipy.linalg.expm(A * 0.1), rtol=1e-13)
    # For a constant input FOH reduces to the zero-order hold A^-1 (Phi - I) B.
    np.testing.assert_allclose(G0 + G1, np.linalg.solve(A, (Phi - np.eye(2)) @ B), atol=1e-14)


def test_batch_exact_equals_one_design_at_a_time():
    car = HalfCar()
    batch = simulate(car, PERIODIC_ROAD, VELOCITY, 1.0, 2e-3, method="exact", designs=DESIGNS)
    assert batch["travel_front"].shape == (3, 501)
    assert batch.states.shape == (3, 501, 8)
    for i, (k3, k4, c1, c2) in enumerate(DESIGNS):
        single = simulate(
            car.replace(k3=k3, k4=k4, c1=c1, c2=c2),
            PERIODIC_ROAD,
            VELOCITY,
            1.0,
            2e-3,
            method="exact",
        )
        for name in single.keys():
            np.testing.assert_allclose(
                batch[name][i], single[name], rtol=1e-12, atol=1e-12 * np.abs(single[name]).max()
            )


def test_batch_rk45_runs_each_design():
    # All designs share one step (the worst design's), so each design's history equals its own
    # integration within the tolerance (stated in simulate: 1e-4 of the peak, RMS 1e-5).
    car = HalfCar()
    batch = simulate(car, PERIODIC_ROAD, VELOCITY, 0.3, 1e-3, method="rk45", designs=DESIGNS[:2])
    single = simulate(
        car.replace(k3=30_000.0, k4=15_000.0, c1=800.0, c2=2500.0),
        PERIODIC_ROAD,
        VELOCITY,
        0.3,
        1e-3,
        method="rk45",
    )
    for name in single.keys():
        peak = np.abs(single[name]).max()
        np.testing.assert_allclose(batch[name][1], single[name], rtol=0, atol=1e-4 * peak)
    assert batch.cost["nfev"] > single.cost["nfev"]
    assert batch.cost["nfev"] == 2 * (batch.cost["nfev"] // 2)  # counted for both designs


@pytest.mark.parametrize(
    "road",
    [
        PERIODIC_ROAD,
        RandomRoad(length=100.0, min_wavelength=0.5, max_wavelength=20.0, seed=3),
        BumpRoad(peak=0.05, length=0.5, start=2.0),
    ],
    ids=["periodic", "random", "bump"],
)
def test_batch_rk45_equals_per_design_solve_ivp_within_tolerance(road):
    # The stated tolerance of simulate(..., designs=...) by "rk45" (rtol 1e-6, atol 1e-9):
    # every output within 1e-4 of its peak of scipy's solve_ivp run design by design with the
    # same tolerances, and every RMS within 1e-5 (relative). Measured: 3e-6 and 7e-8.
    car = HalfCar()
    rng = np.random.default_rng(1)
    bounds = default_bounds(car)
    designs = bounds[:, 0] + rng.random((6, 4)) * (bounds[:, 1] - bounds[:, 0])
    options = dict(max_step=0.02) if isinstance(road, BumpRoad) else {}
    ours = simulate(car, road, 15.0, 1.5, 2e-3, method="rk45", designs=designs, **options)
    reference = simulate(car, road, 15.0, 1.5, 2e-3, method="scipy", designs=designs, **options)
    ours_rms, reference_rms = ours.rms(), reference.rms()
    for name in (
        "body_acceleration",
        "pitch_acceleration",
        "travel_front",
        "travel_rear",
        "tyre_force_front",
        "tyre_force_rear",
    ):
        peak = np.abs(reference[name]).max(axis=1, keepdims=True)
        assert np.all(np.abs(ours[name] - reference[name]) <= 1e-4 * peak), name
        np.testing.assert_allclose(ours_rms[name], reference_rms[name], rtol=1e-5, err_msg=name)


def test_road_forcing_by_angle_addition_equals_the_road():
    # The batch integrator's road term: heights at t + c h by the road's Taylor series at t
    # (or, for long steps, rotations), the phasors carried over 1000 steps of varying size,
    # against road.at_time itself.
    road = RandomRoad(roughness="C", velocity=20.0)
    car = HalfCar()
    delay = (car.a + car.b) / 20.0
    nodes = np.array([0.2, 0.3, 0.8, 8 / 9, 1.0, 1.0])
    forcing = _RoadForcing(road, 20.0, (0.0, delay), None, nodes)
    rng = np.random.default_rng(0)
    steps = rng.uniform(1e-4, 8e-3, 1000)
    steps[rng.choice(1000, 50, replace=False)] = 0.02  # longer than the series serves
    assert 8e-3 < forcing.series_step < 0.02
    t, worst = 0.0, 0.0
    for h in steps:
        times = t + nodes * h
        heights = forcing(t, h)  # (nodes, tyres)
        worst = max(
            worst,
            np.abs(heights[:, 0] - road.at_time(times)).max(),
            np.abs(heights[:, 1] - road.at_time(times, delay=delay)).max(),
        )
        t = t + h
    assert worst < 1e-14  # m, against heights of about 1e-2 m


@pytest.mark.parametrize(
    "count, chunk", [(1, None), (2, None), (7, None), (2001, None), (2001, 500)]
)
def test_road_on_the_output_grid_by_blocks_equals_the_road(count, chunk, monkeypatch):
    # simulate's road heights at k dt: one product of (blocks, harmonics) @ (harmonics, b),
    # over the harmonics in chunks (500 complex numbers: 5 harmonics at a time)
    if chunk is not None:
        monkeypatch.setattr(_RoadForcing, "GRID_CHUNK", chunk)
    road = RandomRoad(roughness="C", velocity=20.0)
    delay = (HalfCar().a + HalfCar().b) / 20.0
    forcing = _RoadForcing(road, 20.0, (0.0, delay), None, DORMAND_PRINCE.C[1:])
    t = 0.005 * np.arange(count)
    heights = forcing.on_grid(0.005, count)
    assert heights.shape == (count, 2)
    np.testing.assert_allclose(heights[:, 0], road.at_time(t), rtol=0, atol=1e-14)
    np.testing.assert_allclose(heights[:, 1], road.at_time(t, delay=delay), rtol=0, atol=1e-14)


@pytest.mark.parametrize("car", [QuarterCar(), HalfCar()], ids=["quarter", "half"])
def test_long_run_rms_matches_frequency_domain(car):
    # After the transient from rest has died out (10 s), the RMS over whole periods of the
    # periodic road is the steady-state RMS. Remaining differences (measured: below 5e-5) come
    # from the first-order hold and, for the weighted acceleration, the digital Wk filter.
    result = simulate(car, PERIODIC_ROAD, VELOCITY, 30.0, 1e-3, method="exact")
    simulated = result.rms(start=10.0)
    steady = rms_response(
        car,
        PERIODIC_ROAD,
        VELOCITY,
        weighting={"body_acceleration_wk": ("body_acceleration", wk_magnitude)},
    )
    for name, value in steady.items():
        tolerance = 5e-4 if name == "body_acceleration_wk" else 2e-4
        assert simulated[name] == pytest.approx(value, rel=tolerance), name


def test_batch_rms_matches_frequency_domain_per_design():
    car = HalfCar()
    result = simulate(car, PERIODIC_ROAD, VELOCITY, 25.0, 1e-3, method="exact", designs=DESIGNS)
    simulated = result.rms(start=10.0)
    steady = rms_response(car, PERIODIC_ROAD, VELOCITY, designs=DESIGNS)
    for name in ("body_acceleration", "travel_front", "travel_rear"):
        np.testing.assert_allclose(simulated[name], steady[name], rtol=2e-4)


def test_random_road_rk45_against_exact():
    road = RandomRoad(length=100.0, min_wavelength=1.0, max_wavelength=20.0, seed=3)
    car = HalfCar()
    ours = simulate(car, road, None, 1.0, 1e-3, method="rk45")  # velocity from the road
    exact = simulate(car, road, road.velocity, 1.0, 1e-3, method="exact")
    for name in ("body_acceleration", "travel_front", "travel_rear"):
        assert relative_error(exact[name], ours[name]) < 1e-3, name


def test_result_access_and_start_from_rest(three_methods):
    result = three_methods["exact"]
    np.testing.assert_array_equal(result.states[0], np.zeros(8))
    assert result.t[0] == 0.0 and result.t[-1] == pytest.approx(2.0)
    assert result.t.shape == (2001,) and result.states.shape == (2001, 8)
    assert result.travel_front is result["travel_front"]
    assert "body_acceleration_wk" in result
    assert result.road.shape == (2001, 2)
    assert result.state_names[:4] == ("zs", "theta", "z1", "z2")
    assert set(result.rms()) == set(result.keys())
    assert isinstance(result.rms()["travel_rear"], float)
    with pytest.raises(KeyError, match="no output 'travel'"):
        result["travel"]
    with pytest.raises(AttributeError):
        result.travel  # noqa: B018
    with pytest.raises(ValueError):
        result["body_acceleration"][0] = 1.0
    with pytest.raises(TypeError):
        result.outputs["x"] = np.zeros(3)  # type: ignore[index]


def test_rear_input_is_the_front_one_delayed(three_methods):
    result = three_methods["exact"]
    shift = round((HalfCar().a + HalfCar().b) / VELOCITY / 1e-3)
    np.testing.assert_allclose(result.road[shift:, 1], result.road[:-shift, 0], atol=1e-12)


def test_quarter_car_outputs():
    result = simulate(QuarterCar(), PERIODIC_ROAD, VELOCITY, 0.5, 1e-3, method="exact")
    assert set(result.keys()) == {
        "body_displacement",
        "body_acceleration",
        "travel",
        "tyre_force",
        "body_acceleration_wk",
    }
    assert result.road.shape == (501, 1)


def test_no_weighted_output_for_coarse_sampling():
    result = simulate(QuarterCar(), PERIODIC_ROAD, VELOCITY, 2.0, 0.05, method="exact")
    assert "body_acceleration_wk" not in result


def test_deterministic():
    first = simulate(HalfCar(), PERIODIC_ROAD, VELOCITY, 0.5, 1e-3, method="rk45")
    second = simulate(HalfCar(), PERIODIC_ROAD, VELOCITY, 0.5, 1e-3, method="rk45")
    np.testing.assert_array_equal(first.states, second.states)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"method": "euler"}, r"method must be one of \['rk45', 'scipy', 'exact'\]"),
        ({"dt": 2.0}, "dt must not exceed duration"),
        ({"dt": 0.0}, "dt must be positive"),
        ({"duration": -1.0}, "duration must be positive"),
        ({"velocity": 0.0}, "velocity must be positive"),
        ({"velocity": None}, "velocity .* is needed"),
        ({"rtol": 0.0}, "rtol must be positive"),
        ({"car": "car"}, "car must be a vehicle model"),
        ({"road": 0.1}, "road must have an at_time"),
        ({"car": QuarterCar(), "designs": DESIGNS}, r"designs must be an \(N, 2\) array of \(ks"),
        ({"designs": [[1.0, 2.0]]}, r"designs must be an \(N, 4\) array"),
    ],
)
def test_bad_input(kwargs, match):
    arguments = {
        "car": HalfCar(),
        "road": PERIODIC_ROAD,
        "velocity": VELOCITY,
        "duration": 1.0,
        "dt": 0.01,
        "method": "exact",
        **kwargs,
    }
    with pytest.raises(ValueError, match=match):
        simulate(**arguments)


# --------------------------------------------------------------------------- options


def test_outputs_weighting_and_wheelbase_delay_options():
    from suspension.comfort import WK, wk_filter, wk_magnitude

    base = dict(
        car=HalfCar(), road=PERIODIC_ROAD, velocity=VELOCITY, duration=1.0, dt=0.01, method="exact"
    )
    full = simulate(**base)
    assert list(full.keys())[-1] == "body_acceleration_wk"
    chosen = simulate(**base, outputs=("travel_rear", "pitch"))
    assert list(chosen.keys()) == ["travel_rear", "pitch"]
    np.testing.assert_array_equal(chosen["pitch"], full["pitch"])
    assert "body_acceleration_wk" not in simulate(**base, weighting={})
    pitched = simulate(**base, weighting={"pitch_wk": ("pitch_acceleration", WK)})
    np.testing.assert_allclose(pitched["pitch_wk"], wk_filter(full["pitch_acceleration"], 0.01))
    in_phase = simulate(**base, wheelbase_delay=False)
    # without the delay both tyres meet the same heights; each input, and the front input of a
    # batch of another shape, is summed by the BLAS, which may take the harmonics in another
    # order: equal to round-off (1.7e-18 m seen), not necessarily bit for bit
    np.testing.assert_allclose(in_phase.road[:, 0], in_phase.road[:, 1], rtol=0, atol=1e-15)
    np.testing.assert_allclose(in_phase.road[:, 0], full.road[:, 0], rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match="a gain function of frequency has no digital filter"):
        simulate(**base, weighting={"w": ("body_acceleration", wk_magnitude)})
    with pytest.raises(ValueError, match="outputs must be chosen from"):
        simulate(**base, outputs=("seat_acceleration",))


def test_designs_of_other_wheelbases_get_their_own_road():
    rows = [[1.0, 1.5], [1.2, 1.6]]
    batch = simulate(
        HalfCar(),
        PERIODIC_ROAD,
        VELOCITY,
        1.0,
        0.01,
        method="exact",
        designs=rows,
        parameters=("a", "b"),
    )
    assert batch.road.shape == (2, batch.t.size, 2)
    for i, (a, b) in enumerate(rows):
        single = simulate(HalfCar(a=a, b=b), PERIODIC_ROAD, VELOCITY, 1.0, 0.01, method="exact")
        np.testing.assert_allclose(batch.road[i], single.road, rtol=0, atol=0)
        np.testing.assert_allclose(
            batch["travel_rear"][i], single["travel_rear"], rtol=1e-12, atol=1e-15
        )


# ------------------------------------------------------------------------------ max_step
# simulate(max_step=...): the adaptive methods cannot step over an isolated bump.
#
# Starting from rest on a flat road, the error estimate of RK45 is zero, so the step grows tenfold
# at every step; a short bump ahead is never seen by any stage unless the step is limited. The
# exact method (first-order hold on the output grid) sees it and is the reference.


def Bump():
    """A (1 - cos) bump 5 cm high and 1 m long, 2 m ahead of the front tyre."""
    return BumpRoad(peak=0.05, length=1.0, start=2.0)


@pytest.fixture(scope="module")
def exact_over_bump():
    return simulate(HalfCar(), Bump(), 10.0, 1.5, 1e-4, method="exact")


@pytest.mark.parametrize("method", ["rk45", "scipy"])
def test_without_max_step_the_bump_is_resolved_by_its_step_hint(method, exact_over_bump):
    # The integrators alone step over it (solve_rk45 without max_step, Chapter 4); simulate
    # reads the bump's step hint and never steps longer than half its crossing (issue #21).
    told_nothing = simulate(HalfCar(), Bump(), 10.0, 1.5, 1e-3, method=method)
    reference = exact_over_bump["body_displacement"][::10]
    peak = np.max(np.abs(reference))
    assert peak > 0.01
    assert np.max(np.abs(told_nothing["body_displacement"] - reference)) < 1e-3 * peak


@pytest.mark.parametrize("method", ["rk45", "scipy"])
def test_with_max_step_the_bump_is_resolved(method, exact_over_bump):
    careful = simulate(HalfCar(), Bump(), 10.0, 1.5, 1e-3, method=method, max_step=0.01)
    reference = exact_over_bump["body_displacement"][::10]
    peak = np.max(np.abs(reference))
    assert np.max(np.abs(careful["body_displacement"] - reference)) < 1e-3 * peak


def test_max_step_limits_the_steps_and_is_ignored_by_exact():
    result = simulate(HalfCar(), Bump(), 10.0, 1.0, 1e-3, method="rk45", max_step=0.01)
    assert result.cost["n_accepted"] >= 100  # 1 s in steps of at most 10 ms
    plain = simulate(HalfCar(), Bump(), 10.0, 1.0, 1e-3, method="exact")
    limited = simulate(HalfCar(), Bump(), 10.0, 1.0, 1e-3, method="exact", max_step=0.01)
    assert np.array_equal(plain.states, limited.states)


@pytest.mark.parametrize("bad", [0.0, -0.01, float("nan"), "10 ms"])
def test_a_bad_max_step_names_the_parameter(bad):
    with pytest.raises(ValueError, match="max_step"):
        simulate(HalfCar(), Bump(), 10.0, 1.0, 1e-3, method="rk45", max_step=bad)
