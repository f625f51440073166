"""QuarterCar against independent references: closed forms, scipy, a published example."""

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg
import scipy.signal

from suspension import QuarterCar


def closed_form_frequencies(ms, mu, ks, kt):
    """Roots of ms mu w^4 - (ms (ks + kt) + mu ks) w^2 + ks kt = 0, in Hz."""
    b = ms * (ks + kt) + mu * ks
    root = math.sqrt(b * b - 4 * ms * mu * ks * kt)
    omega_squared = np.array([(b - root), (b + root)]) / (2 * ms * mu)
    return np.sqrt(omega_squared) / (2 * math.pi)


@pytest.mark.parametrize(
    "parameters",
    [
        {},
        {"ms": 400.0, "mu": 50.0, "ks": 30_000.0, "kt": 250_000.0},
        {"ms": 250.0, "mu": 40.0, "ks": 15_000.0, "kt": 180_000.0, "cs": 0.0},
    ],
)
def test_natural_frequencies_match_closed_form(parameters):
    car = QuarterCar(**parameters)
    expected = closed_form_frequencies(car.ms, car.mu, car.ks, car.kt)
    np.testing.assert_allclose(car.natural_frequencies(), expected, rtol=1e-12)


def test_published_example_barton_fieldhouse():
    # Barton & Fieldhouse, Automotive Chassis Engineering (2018), Sec. 3.13: 7.87 rad/s (1.25 Hz)
    # and 68.73 rad/s (10.9 Hz); in the body mode the wheel moves 0.104 of the body.
    car = QuarterCar()
    f_body, f_wheel = car.natural_frequencies()
    assert abs(f_body - 1.25) <= 0.005
    assert abs(f_wheel - 10.9) <= 0.05
    assert abs(2 * math.pi * f_body - 7.87) <= 0.01
    assert abs(car.mode_shapes()[1, 0] - 0.104) <= 0.0005


def test_damped_modes_match_scipy_eig():
    car = QuarterCar()
    eigenvalues = scipy.linalg.eig(car.state_space().A, right=False)
    upper = eigenvalues[eigenvalues.imag > 0]
    upper = upper[np.argsort(np.abs(upper))]
    np.testing.assert_allclose(car.damping_ratios(), -upper.real / np.abs(upper), rtol=1e-10)
    # with no damper the damping ratios vanish and the damped frequencies are the undamped ones
    undamped = car.replace(cs=0.0)
    np.testing.assert_allclose(undamped.damping_ratios(), 0.0, atol=1e-12)


def test_mode_shapes_solve_the_eigenproblem():
    car = QuarterCar()
    M, _, K, _ = car.matrices()
    for f, shape in zip(car.natural_frequencies(), car.mode_shapes().T):
        residual = (K - (2 * math.pi * f) ** 2 * M) @ shape
        assert np.linalg.norm(residual) < 1e-8 * np.linalg.norm(K @ shape)
        assert np.max(np.abs(shape)) == pytest.approx(1.0)


@pytest.mark.filterwarnings("ignore::scipy.signal.BadCoefficients")
def test_frequency_response_matches_direct_solve_and_scipy_freqresp():
    car = QuarterCar()
    M, C, K, F = car.matrices()
    f = np.array([0.3, 1.25, 3.0, 10.9, 25.0])
    omega = 2 * np.pi * f
    for index, w in enumerate(omega):
        z = np.linalg.solve(K - w**2 * M + 1j * w * C, F[:, 0])
        assert car.frequency_response(f[index], output="body_displacement") == pytest.approx(z[0])
        assert car.frequency_response(f[index], output="travel") == pytest.approx(z[0] - z[1])
        assert car.frequency_response(f[index], output="body_acceleration") == pytest.approx(
            -(w**2) * z[0]
        )
        assert car.frequency_response(f[index], output="tyre_force") == pytest.approx(
            car.kt * (1 - z[1])
        )
    system = car.state_space()
    row = system.outputs.index("body_displacement")
    _, h = scipy.signal.freqresp(
        (system.A, system.B, system.C[row : row + 1], system.D[row : row + 1]), omega
    )
    np.testing.assert_allclose(car.frequency_response(f, output="body_displacement"), h, rtol=1e-10)


def test_transmissibility_limits():
    car = QuarterCar()
    assert car.transmissibility(0.0) == pytest.approx(1.0, abs=1e-12)
    assert car.transmissibility(200.0) < 1e-3
    assert np.shape(car.transmissibility(np.ones((2, 3)))) == (2, 3)


def test_state_space_outputs_are_consistent_with_the_equations():
    car = QuarterCar()
    system = car.state_space()
    x = np.array([0.01, -0.002, 0.3, -0.1])
    q = 0.005
    xdot = system.A @ x + system.B[:, 0] * q
    y = dict(zip(system.outputs, system.C @ x + system.D[:, 0] * q))
    zs, zu, vs, vu = x
    force = car.ks * (zs - zu) + car.cs * (vs - vu)
    assert xdot[2] == pytest.approx(-force / car.ms)
    assert xdot[3] == pytest.approx((force - car.kt * (zu - q)) / car.mu)
    assert y["body_acceleration"] == pytest.approx(xdot[2])
    assert y["travel"] == pytest.approx(zs - zu)
    assert y["tyre_force"] == pytest.approx(car.kt * (q - zu))


def test_frozen_and_replace():
    car = QuarterCar()
    with pytest.raises(dataclasses.FrozenInstanceError):
        car.ms = 1.0
    softer = car.replace(ks=11_000.0)
    assert softer.ks == 11_000.0 and car.ks == 22_000.0
    assert softer.natural_frequencies()[0] < car.natural_frequencies()[0]


@pytest.mark.parametrize("name", ["ms", "mu", "ks", "kt"])
@pytest.mark.parametrize("value", [0.0, -1.0])
def test_non_positive_mass_or_stiffness_is_rejected(name, value):
    with pytest.raises(ValueError, match=rf"{name} must be positive.*got {value!r}"):
        QuarterCar(**{name: value})


def test_negative_damping_is_rejected_and_zero_allowed():
    with pytest.raises(ValueError, match=r"cs must be zero or positive.*got -5.0"):
        QuarterCar(cs=-5.0)
    assert QuarterCar(cs=0).cs == 0.0


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -float("inf")])
@pytest.mark.parametrize("name", ["ms", "mu", "ks", "cs", "kt"])
def test_non_finite_values_are_rejected(name, value):
    with pytest.raises(ValueError, match=rf"{name} must be a finite number"):
        QuarterCar(**{name: value})


@pytest.mark.parametrize("value", ["300", None, True, [1.0], 1 + 2j])
def test_non_numbers_are_rejected(value):
    with pytest.raises(ValueError, match=r"ms must be a real number"):
        QuarterCar(ms=value)


def test_unknown_output_name():
    with pytest.raises(ValueError, match=r"output must be one of .*'travel'.*got 'travle'"):
        QuarterCar().frequency_response(1.0, output="travle")
