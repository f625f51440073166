"""The autograded tasks of Chapter 3: right answers pass, stubs are "not done", mistakes get hints."""

import numpy as np
import pytest

from suspension.grading import check

N0 = 0.1
TWO_PI = 2 * np.pi


@pytest.fixture(autouse=True)
def strict_checks(monkeypatch):
    """Checks raise on failure, as under nbgrader."""
    monkeypatch.setenv("SUSPENSION_STRICT_CHECKS", "1")


def right_class_gd(letter):
    return 16e-6 * 4.0 ** "ABCDEFGH".index(letter.upper())


def right_amplitude(gd_n0, n, delta_n):
    return np.sqrt(2 * gd_n0 * (np.asarray(n) / N0) ** -2 * delta_n)


def right_rms(gd_n0, low, high):
    return float(np.sqrt(gd_n0 * N0**2 * (high - low)))


def right_inputs(road, t, a, b, v):
    return road.height(v * t), road.height(v * (t - (a + b) / v))


def right_band(low, high, v):
    return v / high, v / low


RIGHT = {
    "road.class_gd": right_class_gd,
    "road.harmonic_amplitude": right_amplitude,
    "road.rms_height": right_rms,
    "road.wheel_inputs": right_inputs,
    "road.temporal_band": right_band,
}


def test_class_gd_without_upper_fails_on_lower_case():
    with pytest.raises(AssertionError, match=r"(?s)raised ValueError.*written in lower case"):
        check("road.class_gd", lambda letter: 16e-6 * 4.0 ** "ABCDEFGH".index(letter))


@pytest.mark.parametrize(
    ("wrong", "hint"),
    [
        (lambda letter: 2 * right_class_gd(letter), "upper limit"),
        (lambda letter: right_class_gd(letter) / 2, "lower limit"),
        (lambda letter: 1e6 * right_class_gd(letter), "units of 1e-6"),
        (lambda letter: 4 * right_class_gd(letter), "One class too rough"),
        (lambda letter: right_class_gd(letter) / 4, "One class too smooth"),
        (lambda letter: right_class_gd(letter) * (TWO_PI * N0) ** 2 / TWO_PI, "Phi"),
    ],
)
def test_class_gd_mistakes(wrong, hint):
    with pytest.raises(AssertionError, match=hint) as error:
        check("road.class_gd", wrong)
    assert "expected:" in str(error.value) and "got:" in str(error.value)


@pytest.mark.parametrize(
    ("wrong", "hint"),
    [
        (lambda gd, n, dn: np.sqrt(gd * (n / N0) ** -2 * dn), "factor 2"),
        (lambda gd, n, dn: 2 * gd * (n / N0) ** -2 * dn, "square root"),
        (lambda gd, n, dn: np.sqrt(2 * gd * (n / N0) ** 2 * dn), "exponent"),
        (lambda gd, n, dn: np.sqrt(2 * gd * dn) * np.ones_like(n), "constant Gd"),
        (lambda gd, n, dn: np.sqrt(2 * gd * (TWO_PI * n / N0) ** -2 * dn), "rad/m"),
        (lambda gd, n, dn: np.sqrt(2 * gd * (n / N0) ** -2) * dn, "inside the square root"),
    ],
)
def test_amplitude_mistakes(wrong, hint):
    with pytest.raises(AssertionError, match=hint):
        check("road.harmonic_amplitude", wrong)


def test_amplitude_of_a_scalar_instead_of_an_array_is_explained():
    with pytest.raises(AssertionError, match="shape"):
        check("road.harmonic_amplitude", lambda gd, n, dn: float(right_amplitude(gd, n, dn)[0]))


@pytest.mark.parametrize(
    ("wrong", "hint"),
    [
        (lambda gd, low, high: gd * N0**2 * (high - low), "variance"),
        (lambda gd, low, high: np.sqrt(gd * (high - low)), "n0"),
        (lambda gd, low, high: np.sqrt(gd * N0**2 * (1 / low - 1 / high)), "not wavenumbers"),
        (lambda gd, low, high: np.sqrt(2 * gd * N0**2 * (high - low)), "No factor 2"),
    ],
)
def test_rms_mistakes(wrong, hint):
    with pytest.raises(AssertionError, match=hint):
        check("road.rms_height", wrong)


@pytest.mark.parametrize(
    ("wrong", "hint"),
    [
        (lambda road, t, a, b, v: (road.height(v * t),) * 2, "same as the front"),
        (lambda road, t, a, b, v: (road.height(v * t), road.height(v * t + a + b)), "not earlier"),
        (lambda road, t, a, b, v: (road.height(v * t), road.height(v * t - a)), "not a / v"),
        (lambda road, t, a, b, v: (road.height(v * t), road.height(v * t - b)), "not b / v"),
        (lambda road, t, a, b, v: right_inputs(road, t, a, b, v)[::-1], "swapped"),
        (lambda road, t, a, b, v: (road.height(t), road.height(t - (a + b) / v)), "x = v t"),
    ],
)
def test_wheel_input_mistakes(wrong, hint):
    with pytest.raises(AssertionError, match=hint):
        check("road.wheel_inputs", wrong)


@pytest.mark.parametrize(
    ("wrong", "hint"),
    [
        (lambda low, high, v: (v / low, v / high), "Lowest frequency first"),
        (lambda low, high, v: (TWO_PI * v / high, TWO_PI * v / low), "rad/s"),
        (lambda low, high, v: (high / v, low / v), "period"),
        (lambda low, high, v: (low / v, high / v), "period"),
        (lambda low, high, v: (low * v, high * v), "wavenumber"),
    ],
)
def test_band_mistakes(wrong, hint):
    with pytest.raises(AssertionError, match=hint):
        check("road.temporal_band", wrong)


def test_band_as_an_array_is_accepted(capsys):
    check("road.temporal_band", lambda low, high, v: np.array([v / high, v / low]))
    assert "Well done" in capsys.readouterr().out
