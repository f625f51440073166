"""Tests of the frequency-domain RMS evaluation against time-domain and closed-form references."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

from suspension import frequency as frequency_module
from suspension.frequency import batched_frequency_response, rms_response, solve_batched
from suspension.half_car import DESIGN_PARAMETERS, HALF_CAR_OUTPUTS, HalfCar
from suspension.quarter_car import QUARTER_CAR_OUTPUTS, QuarterCar
from suspension.road import HarmonicRoad, RandomRoad

# Wavenumbers 0.05, 0.1 and 0.35 cycles/m at 20 m/s: 1, 2 and 7 Hz, a road periodic in 1 s.
PERIODIC_ROAD = HarmonicRoad([0.05, 0.1, 0.35], [0.02, 0.008, 0.002], [0.4, -2.0, 1.1])
SPEED = 20.0
PERIOD = 1.0


def designs_sample(count: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack(
        [
            rng.uniform(10_000, 40_000, count),
            rng.uniform(10_000, 40_000, count),
            rng.uniform(300, 4_000, count),
            rng.uniform(300, 4_000, count),
        ]
    )


# --------------------------------------------------------------------------- frequency response


@pytest.mark.parametrize("car", [HalfCar(), HalfCar(c1=0.0, k3=35_000.0)])
def test_batched_response_equals_state_space_response(car):
    f = np.linspace(0.0, 40.0, 801)
    H = batched_frequency_response(car, f, velocity=SPEED)
    assert tuple(H) == HALF_CAR_OUTPUTS
    for name in HALF_CAR_OUTPUTS:
        reference = car.frequency_response(f, velocity=SPEED, output=name)
        scale = np.max(np.abs(reference))
        np.testing.assert_allclose(H[name], reference, rtol=0, atol=1e-12 * scale)
    no_delay = batched_frequency_response(car, f, velocity=SPEED, wheelbase_delay=False)
    in_phase = car.frequency_response(f, velocity=None, output="pitch")
    np.testing.assert_allclose(no_delay["pitch"], in_phase, atol=1e-15)


def test_batched_response_of_the_quarter_car():
    car = QuarterCar()
    f = np.linspace(0.0, 40.0, 401)
    H = batched_frequency_response(car, f)
    assert tuple(H) == QUARTER_CAR_OUTPUTS
    for name in QUARTER_CAR_OUTPUTS:
        reference = car.frequency_response(f, output=name)
        np.testing.assert_allclose(H[name], reference, atol=1e-12 * np.max(np.abs(reference)))


def test_batched_response_of_designs_has_one_row_per_design():
    car = HalfCar()
    designs = designs_sample(5)
    f = np.linspace(0.5, 20.0, 30)
    H = batched_frequency_response(car, f, SPEED, designs=designs, outputs=["travel_rear"])
    assert list(H) == ["travel_rear"] and H["travel_rear"].shape == (5, 30)
    variant = car.replace(**dict(zip(DESIGN_PARAMETERS, designs[3])))
    expected = variant.frequency_response(f, velocity=SPEED, output="travel_rear")
    np.testing.assert_allclose(H["travel_rear"][3], expected)


# --------------------------------------------------------------------------- time domain


def periodic_steady_state_rms(car, road, velocity, period, samples=2000):
    """RMS over one period of the periodic steady state, computed in the time domain.

    The periodic initial state solves x0 = expm(A T) x0 + x_forced(T), where x_forced is the
    response from rest over one period (solve_ivp). Integrating again from x0 gives the steady
    state, which must come back to x0; its RMS is the mean of squares on a uniform grid (exact
    for a trigonometric polynomial sampled this densely).
    """
    system = car.state_space()
    A, B = system.A, system.B
    two_inputs = B.shape[1] == 2
    wheelbase = car.a + car.b if two_inputs else None

    def inputs(t):
        if two_inputs:
            return np.array(road.wheel_inputs(t, velocity, wheelbase))
        return np.array([road.at_time(t, velocity)])

    def rhs(t, x):
        return A @ x + B @ inputs(t)

    options = dict(method="DOP853", rtol=1e-12, atol=1e-15)
    forced = scipy.integrate.solve_ivp(rhs, (0.0, period), np.zeros(A.shape[0]), **options)
    x0 = np.linalg.solve(np.eye(A.shape[0]) - scipy.linalg.expm(A * period), forced.y[:, -1])
    t = np.arange(samples) * (period / samples)
    steady = scipy.integrate.solve_ivp(
        rhs, (0.0, period), x0, t_eval=np.append(t, period), **options
    )
    assert np.allclose(steady.y[:, -1], x0, rtol=1e-8, atol=1e-12 * np.max(np.abs(x0)))
    q = np.atleast_2d(inputs(t))
    y = system.C @ steady.y[:, :-1] + system.D @ q
    return dict(zip(system.outputs, np.sqrt(np.mean(y**2, axis=1))))


def test_half_car_rms_equals_a_time_domain_steady_state():
    car = HalfCar()
    expected = periodic_steady_state_rms(car, PERIODIC_ROAD, SPEED, PERIOD)
    computed = rms_response(car, PERIODIC_ROAD, SPEED)
    assert set(computed) == set(HALF_CAR_OUTPUTS)
    for name in HALF_CAR_OUTPUTS:
        assert computed[name] == pytest.approx(expected[name], rel=1e-9), name
        assert isinstance(computed[name], float)


def test_quarter_car_rms_equals_a_time_domain_steady_state():
    car = QuarterCar()
    expected = periodic_steady_state_rms(car, PERIODIC_ROAD, SPEED, PERIOD)
    computed = rms_response(car, PERIODIC_ROAD, SPEED)
    for name in QUARTER_CAR_OUTPUTS:
        assert computed[name] == pytest.approx(expected[name], rel=1e-9), name


def test_single_harmonic_rms_is_amplitude_times_gain_over_sqrt2():
    car = HalfCar()
    road = HarmonicRoad([0.06], [0.01], [1.0])
    rms = rms_response(car, road, SPEED)
    gain = abs(
        car.frequency_response([0.06 * SPEED], velocity=SPEED, output="body_acceleration")[0]
    )
    assert rms["body_acceleration"] == pytest.approx(0.01 * gain / math.sqrt(2), rel=1e-12)


# ----------------------------------------------------------------- white-noise closed form


def white_noise_variances(car: QuarterCar, intensity: float) -> dict[str, float]:
    """Quarter-car variances under a white-noise road velocity q' of intensity W.

    With E[q'(t) q'(t + s)] = W delta(s) (two-sided, m^2/s), the Lyapunov equation of the
    state (zs - zu, zu - q, zs', zu') gives, in closed form (derived here; the same forms as
    Gobbi & Mastinu, "Analytical description and optimization of the dynamic behaviour of
    passively suspended road vehicles", J. Sound Vib. 245(3), 457-481, 2001):

        travel:            W (ms + mu) / (2 cs)
        body acceleration: W (kt cs / ms^2 + ks^2 (ms + mu) / (cs ms^2)) / 2
        tyre force:        W [cs^2 kt (ms + mu)^2 + ks^2 (ms + mu)^3
                              - 2 ks kt ms mu (ms + mu) + kt^2 ms^2 mu] / (2 cs ms^2)
    """
    ms, mu, ks, cs, kt = car.ms, car.mu, car.ks, car.cs, car.kt
    W = intensity
    return {
        "travel": W * (ms + mu) / (2 * cs),
        "body_acceleration": W * (kt * cs / ms**2 + ks**2 * (ms + mu) / (cs * ms**2)) / 2,
        "tyre_force": W
        * (
            cs**2 * kt * (ms + mu) ** 2
            + ks**2 * (ms + mu) ** 3
            - 2 * ks * kt * ms * mu * (ms + mu)
            + kt**2 * ms**2 * mu
        )
        / (2 * cs * ms**2),
    }


def lyapunov_variances(car: QuarterCar, intensity: float) -> dict[str, float]:
    """The same variances from scipy's Lyapunov solver (a numerical, independent check)."""
    ms, mu, ks, cs, kt = car.ms, car.mu, car.ks, car.cs, car.kt
    A = np.array(
        [
            [0.0, 0.0, 1.0, -1.0],
            [0.0, 0.0, 0.0, 1.0],
            [-ks / ms, 0.0, -cs / ms, cs / ms],
            [ks / mu, -kt / mu, cs / mu, -cs / mu],
        ]
    )
    B = np.array([[0.0], [-1.0], [0.0], [0.0]])
    P = scipy.linalg.solve_continuous_lyapunov(A, -intensity * B @ B.T)
    acceleration = A[2]
    return {
        "travel": P[0, 0],
        "body_acceleration": acceleration @ P @ acceleration,
        "tyre_force": kt**2 * P[1, 1],
    }


@pytest.mark.parametrize(
    "car", [QuarterCar(), QuarterCar(ms=250.0, mu=35.0, ks=16_000.0, cs=900.0)]
)
def test_closed_form_variances_solve_the_lyapunov_equation(car):
    closed, numeric = white_noise_variances(car, 0.7), lyapunov_variances(car, 0.7)
    for name in closed:
        assert closed[name] == pytest.approx(numeric[name], rel=1e-9), name


def test_rms_on_a_dense_iso_road_matches_the_white_noise_closed_form():
    """An ISO 8608 road, Gd(n) = Gd(n0) (n0/n)^2, driven at v has a white road velocity:
    one-sided PSD 4 pi^2 Gd(n0) n0^2 v per Hz, i.e. intensity W = 2 pi^2 Gd(n0) n0^2 v."""
    car = QuarterCar()
    road = RandomRoad(
        length=200.0,
        step=0.005,
        roughness="C",
        min_wavelength=0.01,
        max_wavelength=200.0,
        velocity=SPEED,
    )
    W = 2 * math.pi**2 * 256e-6 * 0.1**2 * SPEED
    closed = white_noise_variances(car, W)
    rms = rms_response(car, road)
    for name, variance in closed.items():
        assert rms[name] == pytest.approx(math.sqrt(variance), rel=0.01), name
    # The band covers the modes so well that travel and acceleration agree far better than 1 %;
    # the tyre force misses only its slow ~1/f^2 tail above 2 kHz.
    assert rms["travel"] == pytest.approx(math.sqrt(closed["travel"]), rel=1e-6)
    expected = math.sqrt(closed["body_acceleration"])
    assert rms["body_acceleration"] == pytest.approx(expected, rel=1e-6)
    assert rms["tyre_force"] == pytest.approx(math.sqrt(closed["tyre_force"]), rel=2e-3)


# --------------------------------------------------------------------------- designs


def test_designs_batch_equals_a_loop_of_single_designs():
    car = HalfCar()
    road = RandomRoad(length=100.0, step=0.1, min_wavelength=0.5, max_wavelength=50.0)
    designs = designs_sample(7)
    batch = rms_response(car, road, designs=designs)
    for row, design in enumerate(designs):
        single = rms_response(car.replace(**dict(zip(DESIGN_PARAMETERS, design))), road)
        for name in HALF_CAR_OUTPUTS:
            assert batch[name].shape == (7,)
            assert batch[name][row] == pytest.approx(single[name], rel=1e-12, abs=0.0), name


def test_batch_is_the_same_when_split_into_many_chunks(monkeypatch):
    car = HalfCar()
    road = RandomRoad(length=100.0, step=0.1, min_wavelength=0.5, max_wavelength=50.0)
    designs = designs_sample(3)
    whole = rms_response(car, road, designs=designs)
    monkeypatch.setattr(frequency_module, "_MAX_SYSTEMS", 7)
    split = rms_response(car, road, designs=designs)
    for name in whole:
        np.testing.assert_allclose(split[name], whole[name], rtol=1e-13)


@pytest.mark.parametrize(
    ("designs", "message"),
    [
        (np.ones((2, 3)), r"\(N, 4\) array"),
        (np.ones(4), r"\(N, 4\) array"),
        ([[20_000.0, -1.0, 1000.0, 1000.0]], r"designs\[0, 1\] \(k4\) must be positive"),
        ([[20_000.0, 20_000.0, 1000.0, np.inf]], "finite"),
    ],
)
def test_bad_designs(designs, message):
    with pytest.raises(ValueError, match=message):
        rms_response(HalfCar(), PERIODIC_ROAD, SPEED, designs=designs)


def test_designs_are_rows_of_the_cars_own_parameters():
    with pytest.raises(ValueError, match=r"designs must be an \(N, 2\) array of \(ks, cs\) rows"):
        rms_response(QuarterCar(), PERIODIC_ROAD, SPEED, designs=designs_sample(2))
    designs = [[20_000.0, 900.0], [30_000.0, 2500.0]]
    batched = rms_response(QuarterCar(), PERIODIC_ROAD, SPEED, designs=designs)
    for row, (ks, cs) in enumerate(designs):
        single = rms_response(QuarterCar(ks=ks, cs=cs), PERIODIC_ROAD, SPEED)
        for name, value in single.items():
            assert batched[name][row] == pytest.approx(value, rel=1e-12)


# --------------------------------------------------------------------------- options


def test_wheelbase_delay_option_and_decoupled_axles():
    """With Iy = ms a b each axle is a quarter-car; its travel RMS ignores the delay."""
    car = HalfCar(m2=50.0, k2=210_000.0, c2=1800.0)
    car = car.replace(Iy=car.ms * car.a * car.b)
    front, rear = car.equivalent_quarter_cars()
    road = RandomRoad(length=100.0, step=0.1, min_wavelength=0.5, max_wavelength=50.0)
    delayed = rms_response(car, road)
    in_phase = rms_response(car, road, wheelbase_delay=False)
    for name, quarter in (("travel_front", front), ("travel_rear", rear)):
        expected = rms_response(quarter, road)["travel"]
        assert delayed[name] == pytest.approx(expected, rel=1e-11)
        assert in_phase[name] == pytest.approx(expected, rel=1e-11)
    expected = rms_response(rear, road)["tyre_force"]
    assert delayed["tyre_force_rear"] == pytest.approx(expected, rel=1e-11)
    assert abs(delayed["pitch"] / in_phase["pitch"] - 1.0) > 0.05


def test_velocity_defaults_to_the_random_road_and_is_required_otherwise():
    road = RandomRoad(velocity=15.0)
    assert rms_response(HalfCar(), road) == rms_response(HalfCar(), road, 15.0)
    with pytest.raises(ValueError, match="velocity"):
        rms_response(HalfCar(), PERIODIC_ROAD)
    with pytest.raises(ValueError, match="velocity must be positive"):
        rms_response(HalfCar(), PERIODIC_ROAD, -1.0)


def test_outputs_subset_and_unknown_names():
    chosen = ["travel_rear", "body_acceleration"]
    rms = rms_response(HalfCar(), PERIODIC_ROAD, SPEED, outputs=chosen)
    assert list(rms) == ["travel_rear", "body_acceleration"]
    assert rms_response(HalfCar(), PERIODIC_ROAD, SPEED, outputs="pitch").keys() == {"pitch"}
    with pytest.raises(ValueError, match="outputs must be chosen from"):
        rms_response(HalfCar(), PERIODIC_ROAD, SPEED, outputs=["travel"])
    with pytest.raises(ValueError, match="car must be a vehicle model"):
        rms_response("car", PERIODIC_ROAD, SPEED)
    with pytest.raises(ValueError, match=r"road must provide complex_amplitudes\(\)"):
        rms_response(HalfCar(), [1.0, 2.0], SPEED)


def test_weighting_hook():
    car = HalfCar()
    plain = rms_response(car, PERIODIC_ROAD, SPEED)

    def gain(f):
        return np.where(f < 5.0, 2.0, 0.0)  # keeps 1 and 2 Hz (doubled), drops 7 Hz

    weighted = rms_response(
        car, PERIODIC_ROAD, SPEED, weighting={"body_acceleration_w": ("body_acceleration", gain)}
    )
    low_only = HarmonicRoad(PERIODIC_ROAD.wavenumbers[:2], PERIODIC_ROAD.amplitudes[:2], [0.0, 0.0])
    expected = 2.0 * rms_response(car, low_only, SPEED)["body_acceleration"]
    assert weighted["body_acceleration_w"] == pytest.approx(expected, rel=1e-12)
    assert weighted["body_acceleration"] == plain["body_acceleration"]
    only = rms_response(
        car,
        PERIODIC_ROAD,
        SPEED,
        outputs=["body_acceleration_w"],
        weighting={"body_acceleration_w": ("body_acceleration", gain)},
    )
    assert list(only) == ["body_acceleration_w"]
    with pytest.raises(ValueError, match="base output must be one of"):
        rms_response(car, PERIODIC_ROAD, SPEED, weighting={"w": ("travel", gain)})
    with pytest.raises(ValueError, match="clashes"):
        rms_response(car, PERIODIC_ROAD, SPEED, weighting={"pitch": ("pitch", gain)})
    with pytest.raises(ValueError, match="one finite value per frequency"):
        rms_response(car, PERIODIC_ROAD, SPEED, weighting={"w": ("pitch", lambda f: 1.0)})


def test_undamped_resonance_is_refused_not_a_huge_rms():
    """Was 7e12 m silently; tests/test_undamped_resonance.py has the criterion's cases."""
    car = HalfCar(c1=0.0, c2=0.0)
    f = car.natural_frequencies()[0]
    road = HarmonicRoad([f / SPEED], [0.01], [0.0])
    with pytest.raises(ValueError, match="undamped mode at 0.8905 Hz"):
        rms_response(car, road, SPEED)
    with pytest.raises(ValueError, match="undamped resonance"):
        rms_response(car, road, SPEED, designs=[[car.k3, car.k4, 0.0, 0.0]])


# --------------------------------------------------------------------------- the solver


def test_solve_batched_against_numpy():
    rng = np.random.default_rng(5)
    A = rng.standard_normal((4, 4, 6, 9)) + 1j * rng.standard_normal((4, 4, 6, 9))
    A[0, 3] = A[3, 0] = 0.0
    b = rng.standard_normal((4, 1, 9)) + 0j
    pattern = np.ones((4, 4), dtype=bool)
    pattern[0, 3] = pattern[3, 0] = False
    x = solve_batched(A, b, pattern)
    reference = np.linalg.solve(
        np.moveaxis(A, (0, 1), (-2, -1)),
        np.broadcast_to(np.moveaxis(b, 0, -1), (6, 9, 4))[..., None],
    )[..., 0]
    np.testing.assert_allclose(np.moveaxis(x, 0, -1), reference, rtol=1e-9, atol=1e-12)


def test_solve_batched_falls_back_to_pivoting():
    A = np.array([[[0.0, 2.0], [1.0, 0.0]], [[1.0, 1.0], [0.0, 3.0]]]).transpose(1, 2, 0)
    b = np.array([[4.0, 2.0], [3.0, 6.0]])
    x = solve_batched(A, b)
    np.testing.assert_allclose(x[:, 0], [3.0, 2.0])
    np.testing.assert_allclose(x[:, 1], [0.0, 2.0])
    singular = solve_batched(np.zeros((2, 2, 1)), np.ones((2, 1)))
    assert np.all(np.isinf(singular))


def test_tyre_designs_are_batched_like_any_parameter():
    """k1, k2 (and masses, or the lever arms) go through the same vectorized path."""
    rng = np.random.default_rng(4)
    rows = np.column_stack([rng.uniform(96e3, 384e3, 12), rng.uniform(96e3, 384e3, 12)])
    batched = rms_response(HalfCar(), PERIODIC_ROAD, SPEED, designs=rows, parameters=("k1", "k2"))
    for i, (k1, k2) in enumerate(rows):
        single = rms_response(HalfCar(k1=k1, k2=k2), PERIODIC_ROAD, SPEED)
        for name, value in single.items():
            assert batched[name][i] == pytest.approx(value, rel=1e-12), name
    lever = rms_response(
        HalfCar(), PERIODIC_ROAD, SPEED, designs=[[1.2, 1.3]], parameters=("a", "b")
    )
    single = rms_response(HalfCar(a=1.2, b=1.3), PERIODIC_ROAD, SPEED)
    assert lever["pitch"][0] == pytest.approx(single["pitch"], rel=1e-12)
    one = rms_response(HalfCar(), PERIODIC_ROAD, SPEED, designs=[[2e5]], parameters="k1")
    assert one["tyre_force_front"][0] == pytest.approx(
        rms_response(HalfCar(k1=2e5), PERIODIC_ROAD, SPEED)["tyre_force_front"], rel=1e-12
    )
