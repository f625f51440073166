"""The autograded tasks of Chapter 4: right answers pass, stubs are "not done", mistakes get hints.

The right answers are written from the physics and the definitions, not from the package: Newton's
law for the two masses, |1 + h s| <= 1 for complex s, and the least-squares slope by its formula.
"""

import numpy as np
import pytest
from conftest import feedback

from suspension import HalfCar, QuarterCar
from suspension.grading import check


@pytest.fixture(autouse=True)
def strict_checks(monkeypatch):
    """Checks raise on failure, as under nbgrader."""
    monkeypatch.setenv("SUSPENSION_STRICT_CHECKS", "1")


def right_derivative(car, x, q):
    zs, zu, vs, vu = x
    suspension_force = car.ks * (zs - zu) + car.cs * (vs - vu)  # pushes the body down
    tyre_force = car.kt * (zu - q)  # pushes the wheel down when compressed
    return np.array([vs, vu, -suspension_force / car.ms,
                     (suspension_force - tyre_force) / car.mu])


def right_rk4(fun, t, y, h, stage_h=None, weights=(1, 2, 2, 1), offsets=(0.5, 0.5, 1.0)):
    g = h if stage_h is None else stage_h
    k1 = fun(t, y)
    k2 = fun(t + offsets[0] * h, y + g / 2 * k1)
    k3 = fun(t + offsets[1] * h, y + g / 2 * k2)
    k4 = fun(t + offsets[2] * h, y + g * k3)
    w = np.array(weights, dtype=float) / sum(weights)
    return y + h * (w[0] * k1 + w[1] * k2 + w[2] * k3 + w[3] * k4)


def right_euler(fun, t, y, h):
    return y + h * fun(t, y)


def right_largest_stable_step(car):
    limits = []
    for s in np.linalg.eigvals(car.state_space().A):
        # |1 + h s|^2 = (1 + h Re s)^2 + (h Im s)^2 <= 1  <=>  h <= -2 Re s / |s|^2
        limits.append(-2.0 * s.real / (s.real**2 + s.imag**2))
    return max(0.0, min(limits))


def right_observed_order(h, errors):
    x, y = np.log(h), np.log(errors)
    return float(np.sum((x - x.mean()) * (y - y.mean())) / np.sum((x - x.mean()) ** 2))


RIGHT = {
    "integrate.quarter_car_derivative": right_derivative,
    "integrate.rk4_step": right_rk4,
    "integrate.largest_stable_euler_step": right_largest_stable_step,
    "integrate.observed_order": right_observed_order,
}


def derivative_variant(car, x, q, **change):
    zs, zu, vs, vu = x
    damper = change.get("damper", 1.0)
    spring = car.ks * (zs - zu) + damper * car.cs * (vs - vu)
    tyre = car.kt * (zu - (0.0 if change.get("no_road") else q))
    return np.array([vs, vu, -spring / car.ms, (spring - tyre) / car.mu])


@pytest.mark.parametrize(
    ("name", "wrong", "hint"),
    [
        ("integrate.quarter_car_derivative", lambda car, x, q: right_derivative(car, x, q)[2:],
         "all four derivatives"),
        ("integrate.quarter_car_derivative",
         lambda car, x, q: derivative_variant(car, x, q, no_road=True), "road is missing"),
        ("integrate.quarter_car_derivative",
         lambda car, x, q: derivative_variant(car, x, q, damper=-1.0), "sign of the damper"),
        ("integrate.quarter_car_derivative",
         lambda car, x, q: np.roll(right_derivative(car, x, q), 2), "order of the state"),
        ("integrate.rk4_step", lambda f, t, y, h: right_rk4(f, t, y, h, stage_h=1.0),
         "stages need the step size"),
        ("integrate.rk4_step", lambda f, t, y, h: right_rk4(f, t, y, h, weights=(1, 1, 1, 1)),
         "weights are not equal"),
        ("integrate.rk4_step", lambda f, t, y, h: right_rk4(f, t, y, h, offsets=(0, 0, 0)),
         "different times"),
        ("integrate.rk4_step", lambda f, t, y, h: right_rk4(f, t, y, h) - y, "only the change"),
        ("integrate.rk4_step", right_euler, "one Euler step"),
        ("integrate.largest_stable_euler_step",
         lambda car: float(np.min(2.0 / np.abs(np.linalg.eigvals(car.state_space().A)))),
         "real eigenvalue only"),
        ("integrate.largest_stable_euler_step",
         lambda car: right_largest_stable_step(car) / 2.0, "factor 2"),
        ("integrate.largest_stable_euler_step",
         lambda car: 1000.0 * right_largest_stable_step(car), "milliseconds"),
        ("integrate.observed_order", lambda h, e: right_observed_order(e, h), "axes are swapped"),
        ("integrate.observed_order", lambda h, e: -right_observed_order(h, e), "sign"),
        ("integrate.observed_order",
         lambda h, e: float(np.log(e[-1] / e[0]) / np.log(h[-1] / h[0])), "first and last"),
    ],
)
def test_usual_mistakes_get_their_hint(name, wrong, hint):
    message = feedback(name, wrong)
    assert hint.lower() in message.lower(), message


def test_the_step_limit_is_where_euler_starts_to_grow():
    """Independent of the formula: run Euler on the free car just below and above the limit."""
    for car in (QuarterCar(), HalfCar()):
        A = car.state_space().A
        limit = right_largest_stable_step(car)
        x0 = np.ones(A.shape[0])

        def final_size(h, steps=20_000):
            x = x0.copy()
            for _ in range(steps):
                x = x + h * (A @ x)
            return np.linalg.norm(x)

        assert final_size(0.98 * limit) < 10.0 * np.linalg.norm(x0)
        assert final_size(1.02 * limit) > 1e3 * np.linalg.norm(x0)


def test_the_observed_orders_are_the_methods_orders():
    from suspension.grading.integrate import _order_cases

    euler, rk4, _ = _order_cases()
    assert abs(euler.expected - 1.0) < 0.05 and abs(rk4.expected - 4.0) < 0.2


def test_a_step_that_changes_y_in_place_is_reported_in_plain_words():
    def in_place(fun, t, y, h):
        y += h * fun(t, y)
        return y

    with pytest.raises(AssertionError, match="raised ValueError"):
        check("integrate.rk4_step", in_place)
