"""The autograded tasks of Chapter 2: right answers pass, stubs are "not done", mistakes get hints."""

import numpy as np
import pytest
import scipy.linalg

from suspension import HalfCar
from suspension.grading import check

NOSE_DOWN = np.diag([1.0, -1.0, 1.0, 1.0])


@pytest.fixture(autouse=True)
def strict_checks(monkeypatch):
    """Checks raise on failure, as under nbgrader."""
    monkeypatch.setenv("SUSPENSION_STRICT_CHECKS", "1")


def right_stiffness(a, b, k1, k2, k3, k4):
    front = np.array([1.0, a, -1.0, 0.0])
    rear = np.array([1.0, -b, 0.0, -1.0])
    return k3 * np.outer(front, front) + k4 * np.outer(rear, rear) + np.diag([0, 0, k1, k2])


def right_frequencies(car):
    M, _, K, _ = car.matrices()
    return np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)) / (2 * np.pi)


def right_delay(a, b, velocity):
    return (a + b) / velocity


def right_filter(a, b, velocity, count):
    return (2 * np.arange(count) + 1) * velocity / (2 * (a + b))


def right_coupling(a, b, k3, k4):
    return a * k3 - b * k4


RIGHT = {
    "half_car.stiffness_matrix": right_stiffness,
    "half_car.natural_frequencies": right_frequencies,
    "half_car.rear_delay": right_delay,
    "half_car.wheelbase_filter_frequencies": right_filter,
    "half_car.static_coupling": right_coupling,
}


def stiffness_without_tyres(a, b, k1, k2, k3, k4):
    return right_stiffness(a, b, 0.0, 0.0, k3, k4)


def stiffness_rear_plus(a, b, k1, k2, k3, k4):
    front = np.array([1.0, a, -1.0, 0.0])
    rear = np.array([1.0, b, 0.0, -1.0])
    return k3 * np.outer(front, front) + k4 * np.outer(rear, rear) + np.diag([0, 0, k1, k2])


def stiffness_levers_once(a, b, k1, k2, k3, k4):
    K = right_stiffness(a, b, k1, k2, k3, k4)
    K[1, 1] = a * k3 + b * k4
    return K


@pytest.mark.parametrize(
    ("wrong", "hint"),
    [
        (lambda *args: NOSE_DOWN @ right_stiffness(*args) @ NOSE_DOWN, "nose-down convention"),
        (stiffness_rear_plus, "rear lever"),
        (stiffness_without_tyres, r"k3 \+ k1"),
        (stiffness_levers_once, r"a\^2 k3 \+ b\^2 k4"),
        (lambda a, b, *k: right_stiffness(b, a, *k), "a and b are swapped"),
    ],
)
def test_stiffness_mistakes(wrong, hint):
    with pytest.raises(AssertionError, match=hint) as error:
        check("half_car.stiffness_matrix", wrong)
    assert "expected:" in str(error.value) and "got:" in str(error.value)


def body_only(car):
    M, _, K, _ = car.matrices()
    return np.sqrt(scipy.linalg.eigh(K[:2, :2], M[:2, :2], eigvals_only=True)) / (2 * np.pi)


@pytest.mark.parametrize(
    ("wrong", "hint"),
    [
        (lambda car: right_frequencies(car) * 2 * np.pi, "rad/s"),
        (lambda car: right_frequencies(car)[::-1], "ascending"),
        (lambda car: (right_frequencies(car) * 2 * np.pi) ** 2, "square root"),
        (body_only, "forget the wheels"),
        (lambda car: np.sqrt(np.linalg.eigvalsh(car.matrices()[2])) / (2 * np.pi), "eigh"),
    ],
)
def test_frequency_mistakes(wrong, hint):
    with pytest.raises(AssertionError, match=hint):
        check("half_car.natural_frequencies", wrong)


def test_body_only_also_explains_the_shape():
    with pytest.raises(AssertionError, match=r"shape \(4,\)"):
        check("half_car.natural_frequencies", body_only)


@pytest.mark.parametrize(
    ("wrong", "hint"),
    [
        (lambda a, b, v: v / (a + b), "upside down"),
        (lambda a, b, v: a / v, "not a"),
        (lambda a, b, v: b / v, "not b"),
        (lambda a, b, v: 1000 * (a + b) / v, "milliseconds"),
    ],
)
def test_delay_mistakes(wrong, hint):
    with pytest.raises(AssertionError, match=hint):
        check("half_car.rear_delay", wrong)


@pytest.mark.parametrize(
    ("wrong", "hint"),
    [
        (lambda a, b, v, n: 2 * np.pi * right_filter(a, b, v, n), "rad/s"),
        (lambda a, b, v, n: np.arange(n) * v / (a + b), "pitch input"),
        (lambda a, b, v, n: np.arange(1, n + 1) * v / (a + b), "pitch input"),
        (lambda a, b, v, n: (2 * np.arange(n) + 1) * v / (a + b), "factor 2"),
        (lambda a, b, v, n: (2 * np.arange(n) + 1) * v / (2 * a), "not a"),
        (lambda a, b, v, n: (2 * np.arange(n) + 1) * v / (2 * b), "not b"),
        (lambda a, b, v, n: (2 * np.arange(1, n + 1) + 1) * v / (2 * (a + b)), "k = 0"),
    ],
)
def test_wheelbase_filter_mistakes(wrong, hint):
    with pytest.raises(AssertionError, match=hint):
        check("half_car.wheelbase_filter_frequencies", wrong)


def test_wheelbase_filter_reference_is_where_a_symmetric_car_feels_nothing():
    """The reference frequencies are exact zeros of the package's body-acceleration response of
    a car symmetric front to rear (bounce and pitch uncoupled)."""
    from suspension.grading._core import _REGISTRY

    for case in _REGISTRY["half_car.wheelbase_filter_frequencies"].cases():
        a, b, velocity, _ = case.args
        half = (a + b) / 2
        symmetric = HalfCar(a=half, b=half, k3=20_000.0, k4=20_000.0, c1=1500.0, c2=1500.0)
        response = symmetric.frequency_response(case.expected, velocity=velocity, output="body_acceleration")
        nearby = symmetric.frequency_response(case.expected + 0.5, velocity=velocity, output="body_acceleration")
        assert np.all(np.abs(response) < 1e-9 * np.abs(nearby))


@pytest.mark.parametrize(
    ("wrong", "hint"),
    [
        (lambda a, b, k3, k4: b * k4 - a * k3, "Wrong sign"),
        (lambda a, b, k3, k4: a * k3 + b * k4, "lever is -b"),
        (lambda a, b, k3, k4: a * a * k3 + b * b * k4, r"pitch stiffness K\[1, 1\]"),
        (lambda a, b, k3, k4: k3 - k4, "lever arm"),
    ],
)
def test_coupling_mistakes(wrong, hint):
    with pytest.raises(AssertionError, match=hint):
        check("half_car.static_coupling", wrong)


def test_coupling_cases_include_an_uncoupled_car():
    from suspension.grading._core import _REGISTRY

    values = [case.expected for case in _REGISTRY["half_car.static_coupling"].cases()]
    assert min(values) < 0.0 < max(values) and 0.0 in values
