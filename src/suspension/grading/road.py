"""Autograded tasks of Chapter 3 (the random road)."""

from __future__ import annotations

import numpy as np

from suspension.grading._core import Case, Mistake, Task, register
from suspension.road import (
    N0,
    HarmonicRoad,
    RandomRoad,
    iso8608_amplitudes,
    iso8608_gd,
    iso8608_rms_height,
)

TWO_PI = 2.0 * np.pi


def _class_cases(hidden=False):
    letters = (("A", "class A"), ("C", "class C"), ("e", "class E written in lower case"),
               ("H", "class H"))
    if hidden:
        letters = (("B", "class B"), ("d", "class D written in lower case"), ("G", "class G"))
    return [Case((letter,), iso8608_gd(letter), label) for letter, label in letters]


register(
    Task(
        name="road.class_gd",
        title="Gd(n0) of an ISO 8608 class",
        cases=_class_cases,
        hidden_cases=lambda: _class_cases(hidden=True),
        mistakes=(
            Mistake(
                lambda gd, letter: 2.0 * gd,
                "That is the upper limit of the class (twice the geometric mean), the value the "
                "Agostinacchio formula uses. ISO 8608 names a class by its geometric mean: "
                "A 16e-6, B 64e-6, ... m^3.",
            ),
            Mistake(
                lambda gd, letter: gd / 2.0,
                "That is the lower limit of the class; the class value is the geometric mean "
                "(A 16e-6 m^3, then x4 per class).",
            ),
            Mistake(
                lambda gd, letter: 1e6 * gd,
                "Give Gd(n0) in m^3: the table lists it in units of 1e-6 m^3, so multiply by "
                "1e-6.",
            ),
            Mistake(
                lambda gd, letter: 4.0 * gd,
                "One class too rough: A is 16e-6 m^3 and each later class is 4 times the one "
                "before (B 64e-6, C 256e-6, ...).",
            ),
            Mistake(
                lambda gd, letter: gd / 4.0,
                "One class too smooth: A is 16e-6 m^3 and each later class is 4 times the one "
                "before (B 64e-6, C 256e-6, ...).",
            ),
            Mistake(
                lambda gd, letter: gd * (TWO_PI * N0) ** 2 / TWO_PI,
                "That is Phi(Omega0), the angular form per rad/m at Omega0 = 1 rad/m. The task "
                "asks for Gd(n0) per cycle/m at n0 = 0.1 cycle/m.",
            ),
        ),
        rtol=1e-9,
        atol=0.0,
        unit="m^3",
        general_hint="Gd(n0) = 16e-6 m^3 for class A and 4 times more for each later class; "
        "accept lower-case letters too (letter.upper()).",
    )
)


def _amplitude_cases(hidden=False):
    road = RandomRoad(length=100.0, step=0.1, min_wavelength=1.0, max_wavelength=20.0)
    runs = (
        (iso8608_gd("C"), np.array([0.02, 0.1, 0.5, 2.0]), 0.004, "class C, four wavenumbers"),
        (iso8608_gd("A"), np.array([0.1]), 0.01, "class A at n0 itself"),
        (3e-4, road.wavenumbers, road.delta_n, "Gd(n0) = 3e-4 m^3 on a 100 m road's harmonics"),
    )
    if hidden:
        runs = (
            (iso8608_gd("D"), np.array([0.05, 0.25, 1.0]), 0.01, "class D, three wavenumbers"),
            (iso8608_gd("B"), road.wavenumbers[::7], road.delta_n, "class B, every 7th harmonic"),
        )
    return [
        Case((gd, n, dn), iso8608_amplitudes(n, dn, gd), label) for gd, n, dn, label in runs
    ]


register(
    Task(
        name="road.harmonic_amplitude",
        title="Amplitude of a harmonic from the PSD",
        cases=_amplitude_cases,
        hidden_cases=lambda: _amplitude_cases(hidden=True),
        mistakes=(
            Mistake(
                lambda A, gd, n, dn: A / np.sqrt(2.0),
                "Missing the factor 2: Gd is a one-sided PSD, and a cosine of amplitude A has "
                "mean square A^2 / 2, so A^2 / 2 = Gd(n) delta_n and A = sqrt(2 Gd(n) delta_n).",
            ),
            Mistake(
                lambda A, gd, n, dn: A**2,
                "You returned A^2 = 2 Gd(n) delta_n, a variance (m^2): take the square root.",
            ),
            Mistake(
                lambda A, gd, n, dn: A * (n / N0) ** 2,
                "Check the exponent: Gd(n) = Gd(n0) (n / n0)^-2 falls with n (long waves are "
                "high).",
            ),
            Mistake(
                lambda A, gd, n, dn: A * (N0 / n) ** -1,
                "Use the PSD at the harmonic's own wavenumber, Gd(n) = Gd(n0) (n / n0)^-2, not "
                "the constant Gd(n0).",
            ),
            Mistake(
                lambda A, gd, n, dn: A / TWO_PI,
                "Per cycle/m versus rad/m: n and delta_n are in cycles/m; do not multiply the "
                "wavenumber by 2 pi inside Gd.",
            ),
            Mistake(
                lambda A, gd, n, dn: A * np.sqrt(dn),
                "delta_n goes inside the square root: A = sqrt(2 Gd(n) delta_n).",
            ),
        ),
        rtol=1e-9,
        atol=0.0,
        unit="m",
        general_hint="A_i = sqrt(2 Gd(n_i) delta_n) with Gd(n) = Gd(n0) (n / n0)^-2, "
        "n0 = 0.1 cycle/m; work on the whole array n at once.",
    )
)


def _rms_cases(hidden=False):
    runs = (
        (iso8608_gd("C"), 0.5, 50.0, "class C, 0.5 m to 50 m"),
        (iso8608_gd("E"), 0.1, 100.0, "class E, 0.1 m to 100 m"),
        (1e-5, 2.0, 3.0, "a narrow band, 2 m to 3 m"),
    )
    if hidden:
        runs = ((iso8608_gd("B"), 1.0, 30.0, "class B, 1 m to 30 m"),
                (2e-4, 0.25, 8.0, "Gd(n0) = 2e-4 m^3, 0.25 m to 8 m"))
    return [
        Case((gd, low, high), iso8608_rms_height(gd, low, high), label)
        for gd, low, high, label in runs
    ]


register(
    Task(
        name="road.rms_height",
        title="RMS road height of a band of wavelengths",
        cases=_rms_cases,
        hidden_cases=lambda: _rms_cases(hidden=True),
        mistakes=(
            Mistake(
                lambda rms, gd, low, high: rms**2,
                "That is the variance (m^2); the RMS height is its square root.",
            ),
            Mistake(
                lambda rms, gd, low, high: rms / N0,
                "Missing n0^2: the variance is Gd(n0) n0^2 (1/n1 - 1/n2).",
            ),
            Mistake(
                lambda rms, gd, low, high: np.sqrt(gd * N0**2 * (1.0 / low - 1.0 / high)),
                "Wavelengths, not wavenumbers: with n1 = 1/max_wavelength and "
                "n2 = 1/min_wavelength, 1/n1 - 1/n2 = max_wavelength - min_wavelength.",
            ),
            Mistake(
                lambda rms, gd, low, high: np.sqrt(2.0) * rms,
                "No factor 2 here: the one-sided PSD integrates straight to the variance.",
            ),
        ),
        rtol=1e-9,
        atol=0.0,
        unit="m",
        general_hint="Integrate Gd(n0) (n0/n)^2 from n1 = 1/max_wavelength to "
        "n2 = 1/min_wavelength, then take the square root.",
    )
)


def _input_cases(hidden=False):
    two_waves = HarmonicRoad([0.05, 0.3], [0.02, 0.004], [0.3, 2.0])
    random = RandomRoad(length=60.0, step=0.1, min_wavelength=1.0, max_wavelength=30.0, seed=3)
    t = np.linspace(0.0, 2.0, 41)
    runs = (
        (two_waves, t, 1.0, 1.5, 20.0, "two harmonics, a = 1.0 m, b = 1.5 m at 20 m/s"),
        (two_waves, t[:7], 1.3, 1.3, 8.0, "two harmonics, a = b = 1.3 m at 8 m/s"),
        (random, t, 1.2, 1.6, 25.0, "a random road, a = 1.2 m, b = 1.6 m at 25 m/s"),
    )
    if hidden:
        runs = ((two_waves, t[::3], 1.4, 1.1, 13.0, "two harmonics, a = 1.4 m, b = 1.1 m"),
                (random, t[:15], 1.0, 1.7, 31.0, "a random road at 31 m/s"))
    return [
        Case((road, times, a, b, v), road.wheel_inputs(times, v, wheelbase=a + b), label)
        for road, times, a, b, v, label in runs
    ]


def _delayed_by(road, t, v, lag):
    return road.height(v * (t - lag))


register(
    Task(
        name="road.wheel_inputs",
        title="Front and rear wheel inputs",
        cases=_input_cases,
        hidden_cases=lambda: _input_cases(hidden=True),
        mistakes=(
            Mistake(
                lambda q, road, t, a, b, v: (q[0], q[0]),
                "The rear input is the same as the front one: the rear tyre meets each point "
                "of the road (a + b) / v seconds later, q2(t) = q1(t - (a + b) / v).",
            ),
            Mistake(
                lambda q, road, t, a, b, v: (q[0], _delayed_by(road, t, v, -(a + b) / v)),
                "The rear tyre comes later, not earlier: q2(t) = h(v (t - tau)), with a minus.",
            ),
            Mistake(
                lambda q, road, t, a, b, v: (q[0], _delayed_by(road, t, v, a / v)),
                "The delay is the whole wheelbase over the speed, (a + b) / v, not a / v.",
            ),
            Mistake(
                lambda q, road, t, a, b, v: (q[0], _delayed_by(road, t, v, b / v)),
                "The delay is the whole wheelbase over the speed, (a + b) / v, not b / v.",
            ),
            Mistake(
                lambda q, road, t, a, b, v: (q[1], q[0]),
                "Front and rear are swapped: return (q1, q2), front first.",
            ),
            Mistake(
                lambda q, road, t, a, b, v: (road.height(t), road.height(t - (a + b) / v)),
                "road.height takes a distance in m: the front tyre is at x = v t.",
            ),
        ),
        rtol=1e-9,
        atol=1e-15,
        unit="(m, m)",
        general_hint="q1 = road.height(v t) and q2 = road.height(v (t - (a + b) / v)).",
    )
)


def _band_cases(hidden=False):
    runs = ((0.5, 50.0, 20.0, "0.5-50 m at 20 m/s"), (0.1, 100.0, 30.0, "0.1-100 m at 30 m/s"),
            (1.0, 10.0, 8.3, "1-10 m at 8.3 m/s"))
    if hidden:
        runs = ((0.2, 40.0, 15.0, "0.2-40 m at 15 m/s"), (2.0, 25.0, 33.0, "2-25 m at 33 m/s"))
    cases = []
    for low, high, v, label in runs:
        road = RandomRoad(length=high, step=low / 2, min_wavelength=low, max_wavelength=high,
                          velocity=v)
        cases.append(Case((low, high, v), road.frequency_band, label))
    return cases


register(
    Task(
        name="road.temporal_band",
        title="Temporal frequency band of a road at speed v",
        cases=_band_cases,
        hidden_cases=lambda: _band_cases(hidden=True),
        mistakes=(
            Mistake(
                lambda band, low, high, v: (band[1], band[0]),
                "Lowest frequency first: the longest wavelength gives the lowest frequency, "
                "v / max_wavelength.",
            ),
            Mistake(
                lambda band, low, high, v: (TWO_PI * band[0], TWO_PI * band[1]),
                "These are angular frequencies in rad/s; f = v / wavelength is already in Hz.",
            ),
            Mistake(
                lambda band, low, high, v: (high / v, low / v),
                "wavelength / v is the time (s) to drive one wavelength, the period; the "
                "frequency is its inverse, v / wavelength.",
            ),
            Mistake(
                lambda band, low, high, v: (low / v, high / v),
                "wavelength / v is the time (s) to drive one wavelength, the period; the "
                "frequency is its inverse, v / wavelength.",
            ),
            Mistake(
                lambda band, low, high, v: (low * v, high * v),
                "Multiply the wavenumber 1 / wavelength (not the wavelength) by v: f = v / "
                "wavelength.",
            ),
        ),
        rtol=1e-9,
        unit="Hz",
        general_hint="A wave of length lambda passes under the tyre v / lambda times a second.",
    )
)
