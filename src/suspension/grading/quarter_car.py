"""Autograded tasks of Chapter 1 (the quarter-car)."""

from __future__ import annotations

import numpy as np
import scipy.linalg

from suspension.grading._core import Case, Mistake, Task, register
from suspension.quarter_car import QuarterCar

TWO_PI = 2.0 * np.pi

_CARS = (
    (QuarterCar(), "the default car of Barton & Fieldhouse"),
    (QuarterCar(ms=400.0, mu=50.0, ks=30_000.0, cs=2_500.0, kt=250_000.0), "a heavier car"),
    (QuarterCar(ms=250.0, mu=40.0, ks=15_000.0, cs=0.0, kt=180_000.0),
     "a light car with no damper"),
)

# Other cars for nbgrader's hidden tests (never shown in feedback of the visible checks).
_HIDDEN_CARS = (
    (QuarterCar(ms=520.0, mu=65.0, ks=42_000.0, cs=3_100.0, kt=300_000.0), "a van corner"),
    (QuarterCar(ms=180.0, mu=28.0, ks=11_000.0, cs=900.0, kt=140_000.0), "a small car"),
)


def _mass_stiffness_cases(cars=_CARS):
    cases = []
    for car, label in cars:
        M, _, K, _ = car.matrices()
        cases.append(Case((car.ms, car.mu, car.ks, car.kt), (M, K), label))
    return cases


def _without_tyre(expected, ms, mu, ks, kt):
    M, K = expected
    K = K.copy()
    K[1, 1] -= kt
    return M, K


def _positive_coupling(expected, *args):
    M, K = expected
    K = K.copy()
    K[0, 1] = K[1, 0] = -K[0, 1]
    return M, K


def _swapped(expected, *args):
    M, K = expected
    return K, M


register(
    Task(
        name="quarter_car.mass_and_stiffness",
        title="Mass and stiffness matrices",
        cases=_mass_stiffness_cases,
        hidden_cases=lambda: _mass_stiffness_cases(_HIDDEN_CARS),
        mistakes=(
            Mistake(_without_tyre, "K[1, 1] must hold both springs on the wheel: ks + kt."),
            Mistake(
                _positive_coupling,
                "Check the sign of the off-diagonal terms: stretching the suspension pulls "
                "the body down when the wheel moves up, so K[0, 1] = K[1, 0] = -ks.",
            ),
            Mistake(_swapped, "Return (M, K) in that order."),
        ),
        unit="(kg, N/m)",
        general_hint="M is diagonal (ms, mu); K couples zs and zu through ks only.",
    )
)


def _frequencies_without_tyre(expected, ms, mu, ks, kt):
    M = np.diag([ms, mu])
    K = np.array([[ks, -ks], [-ks, ks]])
    omega_squared = np.clip(scipy.linalg.eigh(K, M, eigvals_only=True), 0.0, None)
    return np.sqrt(omega_squared) / TWO_PI


def _frequency_cases(cars=_CARS):
    return [
        Case((car.ms, car.mu, car.ks, car.kt), car.natural_frequencies(), label)
        for car, label in cars
    ]


register(
    Task(
        name="quarter_car.natural_frequencies",
        title="Natural frequencies of the quarter-car",
        cases=_frequency_cases,
        hidden_cases=lambda: _frequency_cases(_HIDDEN_CARS),
        mistakes=(
            Mistake(
                lambda f, *a: f * TWO_PI,
                "These are angular frequencies in rad/s; divide by 2*pi to get Hz.",
            ),
            Mistake(lambda f, *a: f[::-1], "Sort the frequencies ascending: body mode first."),
            Mistake(
                lambda f, *a: f**2 * TWO_PI**2,
                "You returned omega squared (the eigenvalues); take the square root, then "
                "divide by 2*pi.",
            ),
            Mistake(
                _frequencies_without_tyre,
                "Did you leave out the tyre spring? The wheel sits on kt as well as ks.",
            ),
        ),
        rtol=1e-6,
        unit="Hz",
        general_hint="Solve the eigenproblem K phi = omega^2 M phi (scipy.linalg.eigh(K, M)).",
    )
)


def _damping_cases(cars=_CARS):
    return [(Case((car,), float(car.damping_ratios()[0]), label)) for car, label in cars]


register(
    Task(
        name="quarter_car.body_damping_ratio",
        title="Damping ratio of the body mode",
        cases=_damping_cases,
        hidden_cases=lambda: _damping_cases(_HIDDEN_CARS),
        mistakes=(
            Mistake(
                lambda z, car: car.cs / (2.0 * np.sqrt(car.ks * car.ms)),
                "That is the estimate for a body on a fixed wheel, cs / (2 sqrt(ks ms)). "
                "The wheel moves too: take the eigenvalues of the state matrix A and use "
                "zeta = -Re(s) / |s| for the low-frequency pair.",
            ),
            Mistake(
                lambda z, car: float(car.damping_ratios()[1]),
                "That is the wheel-hop mode; the body mode is the one with the lower |s|.",
            ),
            Mistake(
                lambda z, car: float(car.damping_ratios()[0]) * 100.0,
                "Give the ratio as a fraction (0.24), not in percent.",
            ),
        ),
        rtol=1e-6,
        atol=1e-9,
        general_hint="For an eigenvalue s of A, zeta = -Re(s) / |s|.",
    )
)


def _transmissibility_cases(cars=_CARS[:2], frequencies=(0.5, 1.25, 4.0, 11.0)):
    cases = []
    for car, label in cars:
        for frequency in frequencies:
            value = float(car.transmissibility(frequency))
            cases.append(Case((car, frequency), value, f"{label} at {frequency} Hz"))
    return cases


register(
    Task(
        name="quarter_car.transmissibility",
        title="Transmissibility |zs / q|",
        cases=_transmissibility_cases,
        hidden_cases=lambda: _transmissibility_cases(_HIDDEN_CARS, (0.8, 2.7, 9.0)),
        mistakes=(
            Mistake(
                lambda value, car, f: float(car.transmissibility(f / TWO_PI)),
                "The frequency is given in Hz: use omega = 2*pi*f in (K - omega^2 M + j omega C).",
            ),
            Mistake(
                lambda value, car, f: float(np.abs(car.frequency_response(f, output="travel"))),
                "That is the suspension travel zs - zu; the task asks for the body zs.",
            ),
            Mistake(
                lambda value, car, f: float(
                    np.abs(car.frequency_response(f, output="body_displacement")) ** 2
                ),
                "You returned |zs/q| squared: take np.abs of the complex amplitude only.",
            ),
        ),
        rtol=1e-6,
        general_hint="Solve (K - omega^2 M + j omega C) Z = F for the complex amplitudes Z.",
    )
)
