"""Tests of suspension.comfort: the Wk weighting against the standard's table, the digital
filter against the analog weighting, and the comfort scale."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.signal

from suspension.comfort import (
    COMFORT_SCALE,
    WK,
    analog_sections,
    comfort_class,
    weighted_rms,
    wk_filter,
    wk_magnitude,
    wk_sos,
    wk_transfer,
)

# ISO 8041-1:2017 Annex B, table B.8: Wk weighting factor per one-third-octave band n, at the
# exact centre frequency 10^(n/10) Hz, printed to four significant figures. Transcribed from
# the test data of the phonometry package (github.com/jmrplens/phonometry,
# tests/reference_data/vibration.py, ISO8041_1_ANNEX_B_FACTORS["Wk"]). The same values to three
# figures are ISO 2631-1:1997 table 3 (e.g. 0.482 at 1 Hz, 0.531 at 2 Hz, 1.054 at 6.3 Hz).
ISO_8041_TABLE_B8_WK = (
    (-10, 0.03121),
    (-9, 0.04931),
    (-8, 0.07756),
    (-7, 0.1207),
    (-6, 0.1832),
    (-5, 0.2644),
    (-4, 0.3504),
    (-3, 0.4188),
    (-2, 0.4588),
    (-1, 0.4767),
    (0, 0.4825),
    (1, 0.4846),
    (2, 0.4935),
    (3, 0.5308),
    (4, 0.6335),
    (5, 0.8071),
    (6, 0.9648),
    (7, 1.039),
    (8, 1.054),
    (9, 1.037),
    (10, 0.9884),
    (11, 0.8989),
    (12, 0.7743),
    (13, 0.6373),
    (14, 0.5103),
    (15, 0.4031),
    (16, 0.316),
    (17, 0.2451),
    (18, 0.1857),
    (19, 0.1339),
    (20, 0.08873),
    (21, 0.05311),
    (22, 0.02922),
    (23, 0.01528),
    (24, 0.007795),
    (25, 0.003935),
    (26, 0.001978),
)


def test_wk_constants_are_those_of_iso_2631_annex_a():
    assert (WK.f1, WK.f2, WK.f3, WK.f4, WK.q4) == (0.4, 100.0, 12.5, 12.5, 0.63)
    assert (WK.f5, WK.q5, WK.f6, WK.q6) == (2.37, 0.91, 3.35, 0.91)
    assert WK.q1 == pytest.approx(1 / math.sqrt(2)) and WK.gain == 1.0


@pytest.mark.parametrize(("band", "factor"), ISO_8041_TABLE_B8_WK)
def test_wk_magnitude_matches_tabulated_values(band, factor):
    frequency = 10.0 ** (band / 10.0)
    # The table rounds to four significant figures: allow half a unit in the last place.
    half_unit = 0.5 * 10.0 ** (math.floor(math.log10(factor)) - 3)
    assert abs(wk_magnitude(frequency) - factor) <= half_unit * 1.001


def test_wk_magnitude_at_familiar_points():
    assert wk_magnitude(1.0) == pytest.approx(0.482, abs=5e-4)
    assert wk_magnitude(0.0) == 0.0
    frequencies = np.logspace(-1, 2, 2001)
    peak = frequencies[np.argmax(wk_magnitude(frequencies))]
    assert 5.0 < peak < 8.0 and wk_magnitude(peak) == pytest.approx(1.055, abs=2e-3)


def test_wk_transfer_agrees_with_scipy_freqs_of_the_sections():
    frequencies = np.array([0.3, 1.0, 5.0, 40.0])
    expected = np.ones(frequencies.size, dtype=complex)
    for numerator, denominator in analog_sections():
        expected *= scipy.signal.freqs(numerator, denominator, worN=2 * np.pi * frequencies)[1]
    np.testing.assert_allclose(wk_transfer(frequencies), expected, rtol=1e-12)
    assert wk_transfer(np.ones((2, 3))).shape == (2, 3)


def steady_state_gain(frequency, dt, periods=8):
    """Amplitude ratio of a sinusoid through the digital filter, after the transient."""
    duration = max(30.0, 12.0 / frequency)
    t = np.arange(0.0, duration, dt)
    weighted = wk_filter(np.sin(2 * np.pi * frequency * t), dt)
    tail = t >= t[-1] - periods / frequency
    basis = np.column_stack(
        [np.sin(2 * np.pi * frequency * t[tail]), np.cos(2 * np.pi * frequency * t[tail])]
    )
    coefficients, *_ = np.linalg.lstsq(basis, weighted[tail], rcond=None)
    return np.hypot(*coefficients)


@pytest.mark.parametrize("frequency", [0.5, 1.0, 2.0, 4.0, 6.3, 8.0, 16.0, 31.5])
def test_digital_filter_matches_analog_magnitude(frequency):
    dt = 1e-3  # 1 kHz sampling: every frequency here is well below the 500 Hz Nyquist.
    assert steady_state_gain(frequency, dt) == pytest.approx(wk_magnitude(frequency), rel=3e-3)


def test_digital_filter_at_coarser_sampling():
    # 200 Hz sampling: the 100 Hz band limit is at Nyquist and is left out; below 10 Hz the
    # response still follows the analog weighting within 0.2 %.
    dt = 5e-3
    frequencies = np.array([0.5, 1.0, 2.0, 4.0, 8.0])
    _, response = scipy.signal.sosfreqz(wk_sos(dt), worN=frequencies, fs=1 / dt)
    np.testing.assert_allclose(np.abs(response), wk_magnitude(frequencies), rtol=2e-3)
    assert wk_sos(dt).shape == (3, 6) and wk_sos(1e-3).shape == (4, 6)


def test_weighted_rms_of_a_sinusoid():
    dt = 1e-3
    t = np.arange(0.0, 40.0, dt)
    a = 2.0 * np.sin(2 * np.pi * 4.0 * t)
    rms = weighted_rms(a[None, :], dt)
    assert rms.shape == (1,)
    assert rms[0] == pytest.approx(2.0 / math.sqrt(2) * wk_magnitude(4.0), rel=5e-3)


def test_filter_is_linear_and_deterministic():
    rng = np.random.default_rng(7)
    x, y = rng.normal(size=(2, 2000))
    combined = 2 * wk_filter(x, 1e-3) + wk_filter(y, 1e-3)
    np.testing.assert_allclose(wk_filter(2 * x + y, 1e-3), combined, atol=1e-12)
    np.testing.assert_array_equal(wk_filter(x, 1e-3), wk_filter(x, 1e-3))


def test_filter_rejects_bad_input():
    with pytest.raises(ValueError, match="dt must be below 0.04 s"):
        wk_sos(0.05)
    with pytest.raises(ValueError, match="dt must be positive"):
        wk_filter([0.0, 1.0], -1.0)
    with pytest.raises(ValueError, match="acceleration must contain only finite"):
        wk_filter([0.0, np.nan], 1e-3)
    with pytest.raises(ValueError, match="frequencies_hz must contain only finite"):
        wk_magnitude([np.inf])


@pytest.mark.parametrize(
    ("a_w", "expected"),
    [
        (0.0, ("not uncomfortable",)),
        (0.3149, ("not uncomfortable",)),
        (0.315, ("a little uncomfortable",)),
        (0.4, ("a little uncomfortable",)),
        (0.5, ("a little uncomfortable", "fairly uncomfortable")),
        (0.63, ("fairly uncomfortable",)),
        (0.8, ("fairly uncomfortable", "uncomfortable")),
        (1.0, ("uncomfortable",)),
        (1.25, ("uncomfortable", "very uncomfortable")),
        (1.6, ("very uncomfortable",)),
        (2.0, ("very uncomfortable", "extremely uncomfortable")),
        (2.5, ("extremely uncomfortable",)),
        (10.0, ("extremely uncomfortable",)),
    ],
)
def test_comfort_class_boundaries(a_w, expected):
    assert comfort_class(a_w) == expected


def test_comfort_scale_covers_every_value_once_or_twice():
    for value in np.linspace(0.0, 4.0, 4001):
        assert 1 <= len(comfort_class(value)) <= 2
    assert [row[2] for row in COMFORT_SCALE][0] == "not uncomfortable"


@pytest.mark.parametrize("bad", [-0.1, float("nan"), "0.5", None])
def test_comfort_class_rejects_bad_input(bad):
    with pytest.raises(ValueError, match="a_w_rms must"):
        comfort_class(bad)
