"""Autograded tasks of Chapter 4 (Runge-Kutta 45).

Four tasks: one of modelling (the quarter-car's first-order equations, the right-hand side every
integrator of the chapter steps), one of implementation (a classic RK4 step) and two of
interpretation (the largest stable Euler step read off the eigenvalues, and the order of a
method read off a convergence study). The references are the package's own parts
(:mod:`suspension.integrate`, the state-space model of :class:`~suspension.QuarterCar`); the
mistake models below are deliberately wrong variants, written out so that the hint can name what
went wrong.
"""

from __future__ import annotations

import numpy as np

from suspension import integrate
from suspension.grading._core import Case, Mistake, Task, register
from suspension.half_car import HalfCar
from suspension.quarter_car import QuarterCar


def _read_only(*values) -> tuple:
    """Float copies that the student's function cannot change in place."""
    arrays = []
    for value in values:
        array = np.array(value, dtype=float)
        array.setflags(write=False)
        arrays.append(array)
    return tuple(arrays)


# ------------------------------------------------------------------ right-hand sides to step


def decay(t, y):
    """dy/dt = -2 y (exponential decay, rate 2 per second)."""
    return -2.0 * y


def oscillator(t, y):
    """A 1 Hz undamped oscillator, y = (x, x'): dy/dt = (x', -(2 pi)^2 x)."""
    return np.array([y[1], -(2.0 * np.pi) ** 2 * y[0]])


def forced(t, y):
    """dy/dt = cos(3 t) - y: the right-hand side depends on t, not only on y."""
    return np.cos(3.0 * t) - y


_QUARTER_CAR = QuarterCar().state_space()


def quarter_car_on_a_sine(t, x):
    """The default quarter-car driven by a 1.5 Hz road sine of 20 mm: x' = A x + B q(t)."""
    q = 0.02 * np.sin(2.0 * np.pi * 1.5 * t)
    return _QUARTER_CAR.A @ x + _QUARTER_CAR.B[:, 0] * q


def _step_cases(hidden=False):
    cases = [
        (decay, 0.0, [1.0], 0.1, "dy/dt = -2 y from y = 1, h = 0.1 s"),
        (oscillator, 0.0, [1.0, 0.0], 0.05, "a 1 Hz oscillator released from x = 1, h = 0.05 s"),
        (quarter_car_on_a_sine, 0.2, [0.01, 0.002, -0.05, 0.1], 0.004,
         "the quarter-car on a road sine at t = 0.2 s, h = 4 ms"),
        (forced, 0.3, [0.5, -1.0], 0.2,
         "dy/dt = cos(3 t) - y at t = 0.3 s (depends on t), h = 0.2 s"),
    ]
    if hidden:
        cases = [
            (oscillator, 1.0, [0.0, 2.0], 0.02, "the oscillator from x' = 2 at t = 1 s"),
            (forced, 2.0, [1.0], 0.5, "dy/dt = cos(3 t) - y at t = 2 s, h = 0.5 s"),
            (quarter_car_on_a_sine, 0.0, [0.0, 0.0, 0.0, 0.0], 0.01,
             "the quarter-car at rest on a road sine, h = 10 ms"),
        ]
    return [(fun, t, *_read_only(y), h, label) for fun, t, y, h, label in cases]


def _reference_step(tableau, hidden=False):
    def cases():
        out = []
        for fun, t, y, h, label in _step_cases(hidden):
            y_new, _ = integrate.rk_step(fun, t, y, fun(t, y), h, tableau)
            out.append(Case((fun, t, y, h), y_new, label))
        return out

    return cases


# ---------------------------------------------------------------------------- RK4 step


def _rk4_variant(fun, t, y, h, stage_h=None, weights=(1, 2, 2, 1), times=True):
    """A classic RK4 step with one of its usual mistakes (see the hints)."""
    g = h if stage_h is None else stage_h
    c = (0.0, 0.5, 0.5, 1.0) if times else (0.0, 0.0, 0.0, 0.0)
    k1 = fun(t, y)
    k2 = fun(t + c[1] * h, y + 0.5 * g * k1)
    k3 = fun(t + c[2] * h, y + 0.5 * g * k2)
    k4 = fun(t + c[3] * h, y + g * k3)
    w = np.asarray(weights, dtype=float) / np.sum(weights)
    return y + h * (w[0] * k1 + w[1] * k2 + w[2] * k3 + w[3] * k4)


register(
    Task(
        name="integrate.rk4_step",
        title="One classic Runge-Kutta (RK4) step",
        cases=_reference_step(integrate.RK4),
        hidden_cases=_reference_step(integrate.RK4, hidden=True),
        mistakes=(
            Mistake(
                lambda expected, fun, t, y, h: _rk4_variant(fun, t, y, h, stage_h=1.0),
                "The stages need the step size too: k2 = f(t + h/2, y + h/2 * k1), "
                "k3 = f(t + h/2, y + h/2 * k2), k4 = f(t + h, y + h * k3).",
            ),
            Mistake(
                lambda expected, fun, t, y, h: _rk4_variant(fun, t, y, h, weights=(1, 1, 1, 1)),
                "The weights are not equal: y_new = y + h/6 * (k1 + 2 k2 + 2 k3 + k4).",
            ),
            Mistake(
                lambda expected, fun, t, y, h: _rk4_variant(fun, t, y, h, times=False),
                "The stages are taken at different times: k2 and k3 at t + h/2, k4 at t + h. "
                "It only shows when f depends on t, as in this case.",
            ),
            Mistake(
                lambda expected, fun, t, y, h: expected - y,
                "That is only the change over the step; add it to y.",
            ),
            Mistake(
                lambda expected, fun, t, y, h: y + h * fun(t, y),
                "That is one Euler step; RK4 combines four slopes k1 ... k4.",
            ),
        ),
        rtol=1e-10,
        atol=1e-14,
        general_hint="k1 = f(t, y); k2 = f(t + h/2, y + h/2 k1); k3 = f(t + h/2, y + h/2 k2); "
        "k4 = f(t + h, y + h k3); y_new = y + h/6 (k1 + 2 k2 + 2 k3 + k4).",
    )
)


# ------------------------------------------------- modelling: the quarter-car's equations

_CARS = (
    (QuarterCar(), "the default car"),
    (QuarterCar(ms=400.0, mu=50.0, ks=30_000.0, cs=2_500.0, kt=250_000.0), "a heavier car"),
)
_HIDDEN_CARS = (
    (QuarterCar(ms=520.0, mu=65.0, ks=42_000.0, cs=3_100.0, kt=300_000.0), "a van corner"),
)
_STATES = (
    ([0.0, 0.0, 0.0, 0.0], 0.02, "at rest, the road 20 mm up"),
    ([0.01, -0.004, 0.3, -0.8], 0.0, "moving, on a flat road"),
    ([-0.02, 0.015, -0.1, 0.4], -0.01, "moving, the road 10 mm down"),
)


def _derivative(car, x, q):
    """dx/dt of the quarter-car from its state-space model (the reference)."""
    model = car.state_space()
    return model.A @ x + model.B[:, 0] * q


def _derivative_cases(cars=_CARS, states=_STATES):
    cases = []
    for car, label in cars:
        for x, q, state_label in states:
            (x,) = _read_only(x)
            cases.append(Case((car, x, q), _derivative(car, x, q), f"{label}, {state_label}"))
    return cases


def _derivative_with(car, x, q, tyre_input=True, damper_sign=1.0, masses_swapped=False,
                     tyre_on_body=False):
    """The quarter-car's dx/dt with one of the usual modelling mistakes (wrong answers only)."""
    zs, zu, vs, vu = x
    spring = car.ks * (zs - zu) + damper_sign * car.cs * (vs - vu)  # force on the body, down
    tyre = car.kt * (zu - (q if tyre_input else 0.0))
    ms, mu = (car.mu, car.ms) if masses_swapped else (car.ms, car.mu)
    body = -spring - (tyre if tyre_on_body else 0.0)
    wheel = spring - (0.0 if tyre_on_body else tyre)
    return np.array([vs, vu, body / ms, wheel / mu])


register(
    Task(
        name="integrate.quarter_car_derivative",
        title="The quarter-car as a first-order system",
        cases=_derivative_cases,
        hidden_cases=lambda: _derivative_cases(_HIDDEN_CARS, _STATES[1:]),
        mistakes=(
            Mistake(
                lambda expected, car, x, q: expected[2:],
                "Return all four derivatives: (zs', zu', zs'', zu''). The first two are the "
                "velocities, which are part of the state x.",
            ),
            Mistake(
                lambda expected, car, x, q: _derivative_with(car, x, q, tyre_input=False),
                "The road is missing: the tyre spring is compressed by zu - q, not by zu alone.",
            ),
            Mistake(
                lambda expected, car, x, q: _derivative_with(car, x, q, damper_sign=-1.0),
                "Check the sign of the damper force: like the spring it opposes the relative "
                "motion, so the body feels -ks (zs - zu) - cs (zs' - zu').",
            ),
            Mistake(
                lambda expected, car, x, q: _derivative_with(car, x, q, masses_swapped=True),
                "The masses are swapped: the body ms carries the suspension force, the wheel mu "
                "the suspension and the tyre forces.",
            ),
            Mistake(
                lambda expected, car, x, q: _derivative_with(car, x, q, tyre_on_body=True),
                "The tyre spring acts on the wheel, between the wheel and the road, not on the "
                "body.",
            ),
            Mistake(
                lambda expected, car, x, q: np.concatenate([expected[2:], expected[:2]]),
                "Keep the order of the state: velocities first (they are dzs/dt and dzu/dt), "
                "then the accelerations.",
            ),
        ),
        rtol=1e-9,
        atol=1e-12,
        unit="(m/s, m/s, m/s^2, m/s^2)",
        general_hint="ms zs'' = -ks (zs - zu) - cs (zs' - zu'); "
        "mu zu'' = ks (zs - zu) + cs (zs' - zu') - kt (zu - q).",
    )
)


# ------------------------------------------------ interpretation: the stable Euler step


def _largest_stable_step(car):
    """The largest h with |1 + h s| <= 1 for every eigenvalue s of the car (the reference)."""
    s = np.linalg.eigvals(car.state_space().A)
    return float(max(0.0, np.min(-2.0 * s.real / np.abs(s) ** 2)))


_STABILITY_CARS = (
    (QuarterCar(), "the default quarter-car"),
    (QuarterCar(ms=400.0, mu=50.0, ks=30_000.0, cs=2_500.0, kt=250_000.0), "a heavier car"),
    (QuarterCar(cs=4_000.0), "the default car with a very hard damper"),
    (HalfCar(), "the default half-car"),
)
_HIDDEN_STABILITY_CARS = (
    (QuarterCar(ms=180.0, mu=28.0, ks=11_000.0, cs=900.0, kt=140_000.0), "a small car"),
    (HalfCar(c1=3_000.0, c2=2_600.0), "a half-car with hard dampers"),
)


def _stability_cases(cars=_STABILITY_CARS):
    return [Case((car,), _largest_stable_step(car), label) for car, label in cars]


def _eigenvalues(car):
    return np.linalg.eigvals(car.state_space().A)


register(
    Task(
        name="integrate.largest_stable_euler_step",
        title="The largest stable Euler step",
        cases=_stability_cases,
        hidden_cases=lambda: _stability_cases(_HIDDEN_STABILITY_CARS),
        mistakes=(
            Mistake(
                lambda expected, car: float(np.min(2.0 / np.abs(_eigenvalues(car)))),
                "2 / |s| is the limit for a real eigenvalue only. These eigenvalues are "
                "complex: |1 + h s|^2 <= 1 gives h <= -2 Re(s) / |s|^2.",
            ),
            Mistake(
                lambda expected, car: float(np.max(-2.0 * _eigenvalues(car).real
                                                   / np.abs(_eigenvalues(car)) ** 2)),
                "That step is stable for one mode only: every mode must stay bounded, so take "
                "the smallest limit over all eigenvalues.",
            ),
            Mistake(
                lambda expected, car: float(np.min(-_eigenvalues(car).real
                                                   / np.abs(_eigenvalues(car)) ** 2)),
                "The factor 2 is missing: |1 + h s|^2 = 1 + 2 h Re(s) + h^2 |s|^2 <= 1 gives "
                "h <= -2 Re(s) / |s|^2.",
            ),
            Mistake(
                lambda expected, car: 1000.0 * expected,
                "Give the step in seconds, not milliseconds.",
            ),
        ),
        rtol=1e-6,
        atol=1e-12,
        unit="s",
        general_hint="Euler multiplies each mode by 1 + h s per step: it stays bounded when "
        "|1 + h s| <= 1 for every eigenvalue s of A = car.state_space().A.",
    )
)


# ---------------------------------------------- interpretation: the order of a method


def _observed_order(h, errors):
    """Least-squares slope of log(error) against log(h) (the reference)."""
    return float(np.polyfit(np.log(h), np.log(errors), 1)[0])


def _convergence_study(tableau, fun, y0, t_end, exact, steps):
    """Errors at t_end of fixed steps of ``tableau`` (the package's rk_step)."""
    errors = []
    for n in steps:
        h, t, y = t_end / n, 0.0, np.array(y0, dtype=float)
        for _ in range(n):
            y, _ = integrate.rk_step(fun, t, y, fun(t, y), h, tableau)
            t += h
        errors.append(float(np.max(np.abs(y - exact))))
    return np.array([t_end / n for n in steps]), np.array(errors)


def _order_cases(hidden=False):
    exact = np.exp(-2.0)
    runs = [
        (integrate.EULER, (10, 20, 40, 80, 160), "Euler on dy/dt = -2 y over 1 s"),
        (integrate.RK4, (5, 10, 20, 40), "RK4 on dy/dt = -2 y over 1 s"),
    ]
    if hidden:
        runs = [(integrate.RK4, (4, 8, 16, 32, 64), "RK4 on dy/dt = -2 y, five step sizes")]
    cases = []
    for tableau, steps, label in runs:
        h, errors = _convergence_study(tableau, decay, [1.0], 1.0, exact, steps)
        cases.append(Case(_read_only(h, errors), _observed_order(h, errors), label))
    # a measured study with scatter: the points do not lie on one line
    h = np.array([0.1, 0.05, 0.02, 0.01, 0.005])
    scatter = np.array([1.3, 0.8, 1.1, 0.7, 1.2]) if not hidden else np.array([0.9, 1.4, 1.0,
                                                                                0.8, 1.1])
    errors = 3.0 * h**2 * scatter
    cases.append(Case(_read_only(h, errors), _observed_order(h, errors),
                      "another measured study with scatter" if hidden
                      else "a measured study with scatter (fit all points)"))
    return cases


def _two_point_order(expected, h, errors):
    return float(np.log(errors[-1] / errors[0]) / np.log(h[-1] / h[0]))


register(
    Task(
        name="integrate.observed_order",
        title="The order of a method from a convergence study",
        cases=_order_cases,
        hidden_cases=lambda: _order_cases(hidden=True),
        mistakes=(
            Mistake(
                lambda expected, h, errors: float(np.polyfit(np.log(errors), np.log(h), 1)[0]),
                "The axes are swapped: fit log(error) as a function of log(h); the slope "
                "of error ~ C h^p is p.",
            ),
            Mistake(
                lambda expected, h, errors: -expected,
                "Check the sign: the error falls as h falls, so the slope of log(error) "
                "against log(h) is positive.",
            ),
            Mistake(
                lambda expected, h, errors: float(np.polyfit(h, np.log(errors), 1)[0]),
                "Take the logarithm of both: error = C h^p is a straight line of slope p in "
                "log(error) against log(h).",
            ),
            Mistake(
                _two_point_order,
                "That is the slope between the first and last points only: fit a straight "
                "line through all of them (least squares, np.polyfit(..., 1)).",
            ),
        ),
        rtol=1e-6,
        general_hint="Fit log(error) = p log(h) + log(C) through all points by least squares; "
        "return the slope p.",
    )
)
