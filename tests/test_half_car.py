"""Tests of the 4-DOF half-car against published values and independent computations."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg

from suspension.half_car import HALF_CAR_OUTPUTS, HalfCar
from suspension.quarter_car import QuarterCar
from suspension.vehicle import check_designs

RIGID_TYRE = 1e12  # N/m: wheels that follow the road exactly


def rigid_wheel_frequencies(ms, Iy, a, b, kf, kr):
    """Bounce and pitch frequencies (rad/s) of a body on two springs, closed form.

    det(K - w^2 M) = 0 for M = diag(ms, Iy), K = [[kf + kr, a kf - b kr], [a kf - b kr,
    a^2 kf + b^2 kr]] is a quadratic in w^2.
    """
    k11, k12, k22 = kf + kr, a * kf - b * kr, a * a * kf + b * b * kr
    p = k11 / ms + k22 / Iy
    q = (k11 * k22 - k12**2) / (ms * Iy)
    root = math.sqrt(p * p - 4.0 * q)
    return math.sqrt((p - root) / 2.0), math.sqrt((p + root) / 2.0)


# --------------------------------------------------------------------------- published examples


def test_rao_automobile_pitch_and_bounce():
    """S. S. Rao, Mechanical Vibrations (5th ed., 2011), Ch. 5, 'frequencies of an automobile':
    m = 1000 kg, r = 0.9 m, l1 = 1.0 m, l2 = 1.5 m, kf = 18 kN/m, kr = 22 kN/m; the book's
    answers are w1 = 5.8593 rad/s and w2 = 9.4341 rad/s. The default body is this car, so on
    rigid tyres its two lowest frequencies must be these."""
    car = HalfCar().replace(k1=RIGID_TYRE, k2=RIGID_TYRE)
    omega = 2.0 * np.pi * car.natural_frequencies()[:2]
    np.testing.assert_allclose(omega, [5.8593, 9.4341], atol=1e-4)
    closed = rigid_wheel_frequencies(1000.0, 810.0, 1.0, 1.5, 18_000.0, 22_000.0)
    np.testing.assert_allclose(omega, closed, rtol=1e-7)


def test_edwards_penney_two_axle_automobile():
    """Edwards & Penney, Differential Equations and Boundary Value Problems (2nd ed.),
    Section 7.4, problem 24, as worked at
    http://www.math.utah.edu/~gustafso/s2013/2250/lectureslides2250/references/faq-7.4-24.txt:
    100 x'' = -4000 x + 4000 theta, 1000 theta'' = 4000 x - 2000 (36 + 16) theta (slug, ft,
    lb/ft: the units cancel in the frequencies); published answer 6.13 and 10.31 rad/s.
    Their theta is ours with a = 4 ft, b = 6 ft (the published coupling sign)."""
    car = HalfCar(
        ms=100.0, Iy=1000.0, a=4.0, b=6.0, k3=2000.0, k4=2000.0, k1=RIGID_TYRE, k2=RIGID_TYRE
    )
    M, _, K, _ = car.matrices()
    np.testing.assert_allclose(K[:2, :2], [[4000.0, -4000.0], [-4000.0, 2000.0 * 52.0]])
    omega = 2.0 * np.pi * car.natural_frequencies()[:2]
    np.testing.assert_allclose(omega, [6.13, 10.31], atol=0.01)


def test_default_car_frequencies_are_those_of_a_passenger_car():
    f = HalfCar().natural_frequencies()
    assert np.all(np.diff(f) > 0)
    assert 0.8 < f[0] < 1.6 and 0.8 < f[1] < 1.6  # body bounce and pitch
    assert 10.0 < f[2] < 15.0 and 10.0 < f[3] < 15.0  # wheel hop
    np.testing.assert_allclose(f, [0.8905, 1.4223, 10.828, 10.937], rtol=1e-3)


# --------------------------------------------------------------------------- matrices and modes


def test_matrices_are_symmetric_and_positive_definite():
    M, C, K, F = HalfCar().matrices()
    assert M.shape == C.shape == K.shape == (4, 4) and F.shape == (4, 2)
    np.testing.assert_array_equal(C, C.T)
    np.testing.assert_array_equal(K, K.T)
    assert np.all(np.linalg.eigvalsh(K) > 0)
    np.testing.assert_array_equal(M, np.diag([1000.0, 810.0, 45.4, 45.4]))


def test_static_equilibria_on_a_raised_and_a_tilted_road():
    """Raising the whole road by 1 m lifts everything by 1 m; tilting it by theta tilts the car
    rigidly (body points and wheels on the road): K z = F q with no spring deflected."""
    car = HalfCar()
    _, _, K, F = car.matrices()
    np.testing.assert_allclose(K @ [1.0, 0.0, 1.0, 1.0], F @ [1.0, 1.0], atol=1e-9)
    theta = 0.01
    z = [0.0, theta, car.a * theta, -car.b * theta]
    np.testing.assert_allclose(K @ z, F @ [car.a * theta, -car.b * theta], atol=1e-9)


def test_natural_frequencies_against_eigh_and_an_unsymmetric_eigensolver():
    car = HalfCar()
    M, _, K, _ = car.matrices()
    expected = np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)) / (2.0 * np.pi)
    np.testing.assert_allclose(car.natural_frequencies(), np.sort(expected), rtol=1e-12)
    other = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)) / (2.0 * np.pi)
    np.testing.assert_allclose(car.natural_frequencies(), other, rtol=1e-10)


def test_mode_shapes_solve_the_eigenproblem():
    car = HalfCar()
    M, _, K, _ = car.matrices()
    omega2 = (2.0 * np.pi * car.natural_frequencies()) ** 2
    shapes = car.mode_shapes()
    np.testing.assert_allclose(K @ shapes, M @ shapes * omega2, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(np.max(shapes, axis=0), 1.0)
    # The first mode is mostly bounce, the second mostly pitch.
    assert abs(shapes[0, 0]) > car.a * abs(shapes[1, 0])
    assert car.a * abs(shapes[1, 1]) > abs(shapes[0, 1])


def test_undamped_state_space_eigenvalues_are_the_natural_frequencies():
    car = HalfCar(c1=0.0, c2=0.0)
    eigenvalues = np.linalg.eigvals(car.state_space().A)
    np.testing.assert_allclose(eigenvalues.real, 0.0, atol=1e-6)
    upper = np.sort(eigenvalues.imag[eigenvalues.imag > 0]) / (2.0 * np.pi)
    np.testing.assert_allclose(upper, car.natural_frequencies(), rtol=1e-9)
    np.testing.assert_allclose(car.damping_ratios(), 0.0, atol=1e-9)


def test_damped_eigenvalues_solve_the_quadratic_eigenproblem():
    """Each state-space eigenvalue s makes s^2 M + s C + K singular."""
    car = HalfCar()
    M, C, K, _ = car.matrices()
    for s in np.linalg.eigvals(car.state_space().A):
        P = s * s * M + s * C + K
        smallest = np.linalg.svd(P, compute_uv=False)[-1]
        assert smallest < 1e-9 * np.linalg.norm(P, 2)
    zeta = car.damping_ratios()
    assert zeta.shape == (4,) and np.all((zeta > 0.15) & (zeta < 0.35))


# --------------------------------------------------------------------------- state space


def test_state_space_shapes_and_names():
    system = HalfCar().state_space()
    assert system.A.shape == (8, 8) and system.B.shape == (8, 2)
    assert system.C.shape == (8, 8) and system.D.shape == (8, 2)
    assert system.outputs == HALF_CAR_OUTPUTS
    assert system.inputs == ("q1", "q2")
    for name in (
        "body_acceleration",
        "pitch_acceleration",
        "travel_front",
        "travel_rear",
        "tyre_force_front",
        "tyre_force_rear",
    ):
        assert name in system.outputs


def test_outputs_follow_their_definitions():
    car = HalfCar()
    system = car.state_space()
    rng = np.random.default_rng(3)
    x = rng.standard_normal(8)
    q = rng.standard_normal(2)
    y = dict(zip(system.outputs, system.C @ x + system.D @ q))
    zs, theta, z1, z2 = x[:4]
    accelerations = system.A[4:] @ x + system.B[4:] @ q
    assert y["body_displacement"] == pytest.approx(zs)
    assert y["pitch"] == pytest.approx(theta)
    assert y["body_acceleration"] == pytest.approx(accelerations[0])
    assert y["pitch_acceleration"] == pytest.approx(accelerations[1])
    assert y["travel_front"] == pytest.approx(zs + car.a * theta - z1)
    assert y["travel_rear"] == pytest.approx(zs - car.b * theta - z2)
    assert y["tyre_force_front"] == pytest.approx(car.k1 * (q[0] - z1))
    assert y["tyre_force_rear"] == pytest.approx(car.k2 * (q[1] - z2))


def test_static_gain_of_the_frequency_response():
    """At 0 Hz a road raised under both tyres lifts the body by the same amount."""
    H = HalfCar().frequency_response_matrix([0.0])[0].sum(axis=1)
    values = dict(zip(HALF_CAR_OUTPUTS, H))
    assert values["body_displacement"] == pytest.approx(1.0)
    for name in HALF_CAR_OUTPUTS[1:]:
        assert abs(values[name]) < 1e-9


def test_acceleration_is_minus_omega_squared_displacement():
    car = HalfCar()
    f = np.linspace(0.2, 25.0, 40)
    omega2 = (2.0 * np.pi * f) ** 2
    for displacement, acceleration in (
        ("body_displacement", "body_acceleration"),
        ("pitch", "pitch_acceleration"),
    ):
        np.testing.assert_allclose(
            car.frequency_response(f, velocity=20.0, output=acceleration),
            -omega2 * car.frequency_response(f, velocity=20.0, output=displacement),
            rtol=1e-10,
        )


def test_wheelbase_delay():
    car = HalfCar()
    f = np.linspace(0.1, 20.0, 50)
    H = car.frequency_response_matrix(f)[:, HALF_CAR_OUTPUTS.index("pitch"), :]
    v = 15.0
    tau = (car.a + car.b) / v
    delayed = car.frequency_response(f, velocity=v, output="pitch")
    np.testing.assert_allclose(delayed, H[:, 0] + H[:, 1] * np.exp(-2j * np.pi * f * tau))
    in_phase = H[:, 0] + H[:, 1]
    no_delay = car.frequency_response(f, velocity=v, output="pitch", wheelbase_delay=False)
    np.testing.assert_allclose(no_delay, in_phase)
    np.testing.assert_allclose(car.frequency_response(f, velocity=None, output="pitch"), in_phase)
    np.testing.assert_allclose(
        car.frequency_response(f, velocity=math.inf, output="pitch"), in_phase
    )
    # A delay of exactly one period is no delay at all.
    f1 = np.array([1.0 / tau, 2.0 / tau])
    np.testing.assert_allclose(
        car.frequency_response(f1, velocity=v, output="pitch"),
        car.frequency_response(f1, velocity=None, output="pitch"),
        rtol=1e-9,
    )
    assert car.rear_delay(v) == pytest.approx(tau)
    assert car.frequency_response(np.ones((2, 3)), velocity=v).shape == (2, 3)
    with pytest.raises(ValueError, match="output must be one of"):
        car.frequency_response(f, velocity=v, output="travel")
    with pytest.raises(TypeError, match="positional argument"):
        car.frequency_response(f, v, "pitch")  # velocity and output are keyword-only


# --------------------------------------------------------------------------- decoupled axles


def decoupled_car() -> HalfCar:
    car = HalfCar(m1=40.0, m2=50.0, k1=180_000.0, k2=210_000.0, c1=1200.0, c2=1700.0)
    return car.replace(Iy=car.ms * car.a * car.b)


def test_dynamic_index_one_splits_into_two_quarter_cars():
    car = decoupled_car()
    assert car.dynamic_index == pytest.approx(1.0)
    front, rear = car.equivalent_quarter_cars()
    assert front.ms == pytest.approx(car.ms * car.b / (car.a + car.b))
    assert rear.ms == pytest.approx(car.ms * car.a / (car.a + car.b))
    expected = np.sort(np.concatenate([front.natural_frequencies(), rear.natural_frequencies()]))
    np.testing.assert_allclose(car.natural_frequencies(), expected, rtol=1e-12)


def test_decoupled_axle_responses_equal_quarter_car_responses():
    car = decoupled_car()
    front, rear = car.equivalent_quarter_cars()
    f = np.linspace(0.1, 30.0, 300)
    H = car.frequency_response_matrix(f)
    out = {name: H[:, i, :] for i, name in enumerate(HALF_CAR_OUTPUTS)}
    np.testing.assert_allclose(
        out["travel_front"][:, 0], front.frequency_response(f, output="travel")
    )
    np.testing.assert_allclose(
        out["travel_rear"][:, 1], rear.frequency_response(f, output="travel")
    )
    np.testing.assert_allclose(out["travel_front"][:, 1], 0.0, atol=1e-12)
    tyre_front = front.frequency_response(f, output="tyre_force")
    tyre_rear = rear.frequency_response(f, output="tyre_force")
    np.testing.assert_allclose(out["tyre_force_front"][:, 0], tyre_front)
    np.testing.assert_allclose(out["tyre_force_rear"][:, 1], tyre_rear)
    np.testing.assert_allclose(out["tyre_force_rear"][:, 0], 0.0, atol=1e-6)
    # The centre of gravity moves as the lever average of the two body corners.
    lever = car.a + car.b
    np.testing.assert_allclose(
        out["body_acceleration"][:, 0] * lever,
        car.b * front.frequency_response(f, output="body_acceleration"),
        rtol=1e-9,
    )
    np.testing.assert_allclose(
        out["body_acceleration"][:, 1] * lever,
        car.a * rear.frequency_response(f, output="body_acceleration"),
        rtol=1e-9,
    )


def test_equivalent_quarter_cars_of_the_default_car():
    front, rear = HalfCar().equivalent_quarter_cars()
    assert isinstance(front, QuarterCar) and isinstance(rear, QuarterCar)
    parameters = (front.ms, front.mu, front.ks, front.cs, front.kt)
    assert parameters == (600.0, 45.4, 18_000.0, 1600.0, 192_000.0)
    assert rear.ms == pytest.approx(400.0)


# --------------------------------------------------------------------------- designs


def test_design_matrices_equal_matrices_of_each_design():
    car = HalfCar()
    designs = np.array([[20_000.0, 25_000.0, 1000.0, 0.0], [15_000.0, 30_000.0, 2500.0, 1800.0]])
    vehicle = car.vehicle(designs)
    M, C, K, F = vehicle.M, vehicle.C, vehicle.K, vehicle.F
    assert C.shape == K.shape == (2, 4, 4)
    for row, design in enumerate(designs):
        variant = car.with_design(design)
        M1, C1, K1, F1 = variant.matrices()
        np.testing.assert_array_equal(M[row], M1)
        np.testing.assert_array_equal(F[row], F1)
        np.testing.assert_allclose(C[row], C1, rtol=1e-15)
        np.testing.assert_allclose(K[row], K1, rtol=1e-15)
    np.testing.assert_array_equal(car.design, [18_000.0, 22_000.0, 1600.0, 1500.0])


@pytest.mark.parametrize(
    ("designs", "message"),
    [
        (np.ones(4), r"\(N, 4\) array"),
        (np.ones((3, 3)), r"\(N, 4\) array"),
        (np.ones((0, 4)), r"\(N, 4\) array"),
        ([[1.0, 1.0, 1.0, np.nan]], "finite"),
        ([[1.0, 0.0, 1.0, 1.0]], r"designs\[0, 1\] \(k4\) must be positive"),
        (
            [[1.0, 1.0, 1.0, 1.0], [1.0, 1.0, -5.0, 1.0]],
            r"designs\[1, 2\] \(c1\) must be zero or positive",
        ),
        ("abc", "array of real numbers"),
    ],
)
def test_bad_designs(designs, message):
    with pytest.raises(ValueError, match=message):
        check_designs(HalfCar(), designs)


# --------------------------------------------------------------------------- validation


POSITIVE = ("ms", "Iy", "m1", "m2", "a", "b", "k1", "k2", "k3", "k4")


@pytest.mark.parametrize("name", POSITIVE)
@pytest.mark.parametrize("value", [0.0, -1.0])
def test_non_positive_parameters_are_rejected(name, value):
    with pytest.raises(ValueError, match=rf"{name} must be positive \(> 0"):
        HalfCar(**{name: value})


@pytest.mark.parametrize("name", POSITIVE + ("c1", "c2"))
@pytest.mark.parametrize("value", [math.nan, math.inf, "1000", None, True])
def test_non_numbers_are_rejected(name, value):
    with pytest.raises(ValueError, match=name):
        HalfCar(**{name: value})


@pytest.mark.parametrize("name", ["c1", "c2"])
def test_dampers_may_be_zero_but_not_negative(name):
    assert getattr(HalfCar(**{name: 0.0}), name) == 0.0
    message = rf"{name} must be zero or positive \(>= 0 N s/m\), got -1.0"
    with pytest.raises(ValueError, match=message):
        HalfCar(**{name: -1.0})


def test_immutable_and_replace():
    car = HalfCar()
    with pytest.raises(dataclasses.FrozenInstanceError):
        car.k3 = 1.0  # type: ignore[misc]
    stiffer = car.replace(k3=30_000.0)
    assert stiffer.k3 == 30_000.0 and car.k3 == 18_000.0
    assert isinstance(HalfCar(ms=np.float64(900.0), k3=np.int64(20_000)).k3, float)
    with pytest.raises(ValueError, match="velocity must be positive"):
        car.rear_delay(0.0)
    assert car.wheelbase == pytest.approx(2.5)
