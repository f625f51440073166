"""Tests of harmonic and ISO 8608 random roads against analytic values and Welch's PSD."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.integrate
import scipy.signal

from suspension import road as road_module
from suspension.road import (
    AGOSTINACCHIO_K,
    ISO8608_CLASSES,
    N0,
    HarmonicRoad,
    RandomRoad,
    agostinacchio_amplitudes,
    agostinacchio_ratio,
    iso8608_amplitudes,
    iso8608_class_limits,
    iso8608_gd,
    iso8608_psd,
    iso8608_rms_height,
)

# --------------------------------------------------------------------------- ISO 8608


def test_iso8608_class_values():
    """ISO 8608 geometric means: A 16, B 64, ..., H 262144 x 1e-6 m^3."""
    expected = dict(zip("ABCDEFGH", (16, 64, 256, 1024, 4096, 16384, 65536, 262144)))
    for letter, value in expected.items():
        assert iso8608_gd(letter) == pytest.approx(value * 1e-6, rel=1e-15)
    assert iso8608_gd("c") == iso8608_gd(" C ") == 256e-6
    assert iso8608_gd(1e-4) == 1e-4
    assert iso8608_class_limits("B") == pytest.approx((32e-6, 128e-6))
    assert N0 == 0.1


@pytest.mark.parametrize("bad", ["I", "AB", "", 0.0, -1e-6, math.nan, None, True, [1e-6]])
def test_bad_roughness(bad):
    with pytest.raises(ValueError, match="roughness"):
        iso8608_gd(bad)


def test_iso8608_psd_slope_and_reference():
    n = np.array([0.01, 0.1, 1.0, 10.0])
    psd = iso8608_psd(n, "D")
    np.testing.assert_allclose(psd, 1024e-6 * (n / 0.1) ** -2)
    np.testing.assert_allclose(np.diff(np.log10(psd)) / np.diff(np.log10(n)), -2.0)
    with pytest.raises(ValueError, match="wavenumbers must be positive"):
        iso8608_psd([0.0, 1.0], "A")


def test_rms_height_formula_against_numerical_integration():
    variance, _ = scipy.integrate.quad(lambda n: iso8608_psd(n, "C"), 1.0 / 80.0, 1.0 / 0.3)
    assert iso8608_rms_height("C", 0.3, 80.0) == pytest.approx(math.sqrt(variance), rel=1e-10)
    assert iso8608_rms_height("C", 0.3, 80.0) == pytest.approx(math.sqrt(256e-6 * 0.01 * 79.7))
    with pytest.raises(ValueError, match="min_wavelength must be smaller"):
        iso8608_rms_height("C", 5.0, 5.0)


def test_agostinacchio_formula_is_the_class_upper_limit():
    n = np.linspace(0.01, 3.0, 50)
    for i, letter in enumerate(ISO8608_CLASSES):
        assert AGOSTINACCHIO_K[letter] == 3 + i
        assert agostinacchio_ratio(letter) == pytest.approx(math.sqrt(2.0), rel=1e-14)
        ago = agostinacchio_amplitudes(n, 0.01, letter)
        np.testing.assert_allclose(ago, math.sqrt(0.01) * 2.0 ** (3 + i) * 1e-3 * 0.1 / n)
        upper = iso8608_class_limits(letter)[1]
        np.testing.assert_allclose(ago, iso8608_amplitudes(n, 0.01, upper), rtol=1e-13)
        np.testing.assert_allclose(ago, math.sqrt(2.0) * iso8608_amplitudes(n, 0.01, letter))
    with pytest.raises(ValueError, match="class letter"):
        agostinacchio_amplitudes(n, 0.01, 256e-6)
    with pytest.raises(ValueError, match="class letter"):
        agostinacchio_ratio(1.0)


# --------------------------------------------------------------------------- HarmonicRoad


@pytest.fixture
def three_waves() -> HarmonicRoad:
    return HarmonicRoad([0.05, 0.2, 1.3], [0.01, 0.004, 0.001], [0.3, -1.0, 2.0])


def test_height_and_slope_match_the_definition(three_waves):
    x = np.linspace(-5.0, 40.0, 301)
    expected = sum(
        A * np.cos(2 * np.pi * n * x + p)
        for n, A, p in zip(three_waves.wavenumbers, three_waves.amplitudes, three_waves.phases)
    )
    np.testing.assert_allclose(three_waves.height(x), expected, atol=1e-15)
    slope = sum(
        -2 * np.pi * n * A * np.sin(2 * np.pi * n * x + p)
        for n, A, p in zip(three_waves.wavenumbers, three_waves.amplitudes, three_waves.phases)
    )
    np.testing.assert_allclose(three_waves.slope(x), slope, atol=1e-15)
    xs, h = three_waves.profile(x)
    np.testing.assert_array_equal(xs, x)
    np.testing.assert_array_equal(h, three_waves.height(x))


def test_vectorized_shapes(three_waves):
    assert np.ndim(three_waves.height(2.0)) == 0
    assert three_waves.height(np.zeros((3, 4))).shape == (3, 4)
    q1, q2 = three_waves.wheel_inputs(np.zeros((2, 5)), 10.0, 2.5)
    assert q1.shape == q2.shape == (2, 5)


def test_chunked_evaluation_equals_direct(three_waves, monkeypatch):
    rng = np.random.default_rng(0)
    road = HarmonicRoad(rng.uniform(0.01, 2, 37), rng.uniform(0, 0.01, 37), rng.uniform(0, 6, 37))
    x = np.linspace(0.0, 100.0, 1001)
    direct = road.height(x)
    monkeypatch.setattr(road_module, "_CHUNK", 5)  # 5 cosines at a time: many blocks
    np.testing.assert_allclose(road.height(x), direct, rtol=1e-13, atol=1e-16)
    np.testing.assert_allclose(road.slope(x[:50]), road.slope(x[:50]), rtol=1e-13)


def test_time_and_wheel_inputs(three_waves):
    t = np.linspace(0.0, 3.0, 31)
    v, L = 12.0, 2.7
    np.testing.assert_allclose(three_waves.at_time(t, v), three_waves.height(v * t))
    q1, q2 = three_waves.wheel_inputs(t, v, L)
    np.testing.assert_allclose(q1, three_waves.height(v * t))
    np.testing.assert_allclose(q2, three_waves.height(v * t - L), atol=1e-16)
    np.testing.assert_allclose(q2, three_waves.at_time(t - L / v, v), atol=1e-16)
    r1, r2 = three_waves.wheel_rates(t, v, L)
    np.testing.assert_allclose(r1, v * three_waves.slope(v * t))
    np.testing.assert_allclose(r2, v * three_waves.slope(v * t - L), atol=1e-15)
    np.testing.assert_allclose(three_waves.temporal_frequencies(v), [0.6, 2.4, 15.6])
    with pytest.raises(ValueError, match="velocity"):
        three_waves.at_time(t)
    with pytest.raises(ValueError, match="velocity must be positive"):
        three_waves.at_time(t, -3.0)
    with pytest.raises(ValueError, match="wheelbase"):
        three_waves.wheel_inputs(t, v)


def test_rms_height_is_the_period_average(three_waves):
    # Wavenumbers 0.05, 0.2, 1.3 share the period 20 m: sample it uniformly.
    x = np.arange(2000) * 0.01
    sampled = np.sqrt(np.mean(three_waves.height(x) ** 2))
    assert three_waves.rms_height == pytest.approx(sampled, rel=1e-12)
    assert three_waves.rms_height == pytest.approx(math.sqrt((1e-4 + 16e-6 + 1e-6) / 2))


def test_harmonics_sharing_a_wavenumber_are_merged():
    cancelling = HarmonicRoad([0.1, 0.1], [0.01, 0.01], [0.0, np.pi])
    assert cancelling.rms_height == pytest.approx(0.0, abs=1e-15)
    n, a = HarmonicRoad([0.2, 0.1, 0.2], [1.0, 2.0, 3.0], [0.0, 0.0, 0.0]).complex_amplitudes()
    np.testing.assert_array_equal(n, [0.1, 0.2])
    np.testing.assert_allclose(a, [2.0, 4.0])


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"wavenumbers": [0.1, 0.2], "amplitudes": [1.0], "phases": [0.0]}, "equal lengths"),
        (
            {"wavenumbers": [0.0], "amplitudes": [1.0], "phases": [0.0]},
            "wavenumbers must be positive",
        ),
        ({"wavenumbers": [np.nan], "amplitudes": [1.0], "phases": [0.0]}, "finite"),
        ({"wavenumbers": [], "amplitudes": [], "phases": []}, "non-empty"),
        ({"wavenumbers": [[0.1]], "amplitudes": [[1.0]], "phases": [[0.0]]}, "1-D"),
        ({"wavenumbers": ["a"], "amplitudes": [1.0], "phases": [0.0]}, "real numbers"),
    ],
)
def test_bad_harmonic_roads(kwargs, message):
    with pytest.raises(ValueError, match=message):
        HarmonicRoad(**kwargs)


def test_harmonic_road_arrays_are_read_only(three_waves):
    with pytest.raises(ValueError):
        three_waves.amplitudes[0] = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        three_waves.phases = np.zeros(3)  # type: ignore[misc]
    assert three_waves.harmonics is three_waves
    assert len(three_waves) == 3
    single = HarmonicRoad(0.1, 0.02, 0.0)
    assert len(single) == 1


# --------------------------------------------------------------------------- RandomRoad


def test_harmonics_fill_the_band_at_one_over_length():
    road = RandomRoad(length=100.0, step=0.1, min_wavelength=0.5, max_wavelength=20.0)
    assert road.delta_n == pytest.approx(0.01)
    np.testing.assert_allclose(road.wavenumbers, np.arange(5, 201) * 0.01)  # 1/20 .. 1/0.5
    assert len(road) == 196
    expected = np.sqrt(2 * iso8608_psd(road.wavenumbers, "C") * 0.01)
    np.testing.assert_allclose(road.amplitudes, expected)
    assert np.all((road.phases >= 0) & (road.phases < 2 * np.pi))
    assert isinstance(road.harmonics, HarmonicRoad)


def test_same_seed_same_road_bit_for_bit():
    a, b = RandomRoad(seed=7), RandomRoad(seed=7)
    np.testing.assert_array_equal(a.profile()[1], b.profile()[1])
    np.testing.assert_array_equal(a.phases, np.random.default_rng(7).uniform(0, 2 * np.pi, len(a)))
    assert not np.array_equal(a.phases, RandomRoad(seed=8).phases)
    assert a == b and a.replace(seed=8).seed == 8


def test_profile_grid_and_periodicity():
    road = RandomRoad(length=60.0, step=0.05, min_wavelength=0.4, max_wavelength=30.0)
    x, h = road.profile()
    assert x[0] == 0.0 and x[-1] == pytest.approx(60.0) and x.size == 1201
    np.testing.assert_allclose(np.diff(x), 0.05)
    assert h[-1] == pytest.approx(h[0], abs=1e-14)
    # One whole period sampled above Nyquist: the sample RMS is exactly sqrt(sum A^2 / 2).
    assert np.sqrt(np.mean(h[:-1] ** 2)) == pytest.approx(road.rms_height, rel=1e-12)


@pytest.mark.parametrize("length", [60.0, 60.03])
def test_default_profile_by_fft_equals_the_sum_of_cosines(length):
    road = RandomRoad(length=length, step=0.05, min_wavelength=0.1, max_wavelength=30.0, seed=4)
    x, h = road.profile()
    np.testing.assert_allclose(h, road.height(x), rtol=0, atol=1e-12 * road.rms_height)


@pytest.mark.parametrize(
    ("length", "step"), [(60.03, 0.05), (250.005, 0.05), (333.3, 0.07), (1000.013, 0.02)]
)
def test_profile_of_any_length_by_chirp_z_equals_the_sum_of_cosines(length, step, monkeypatch):
    """A length that is not a multiple of the step (``--length 10000.005 --step 0.01`` took
    14 minutes by the sum of cosines): the chirp z-transform gives the same heights, blocks of
    samples included, and never falls back to the slow sum."""
    road = RandomRoad(
        length=length, step=step, min_wavelength=2.5 * step, max_wavelength=30.0, seed=3
    )
    n = int(length / step + 1e-9) + 1
    # the direct sum at every 37th sample and at the first and last 300 (every block's seams
    # and both ends): the sum at all 50,001 samples of the longest road took 100 s
    checked = np.unique(np.r_[np.arange(0, n, 37), np.arange(min(n, 300)), np.arange(n - 300, n)])
    reference = road.harmonics.height(step * checked)

    def slow(*arguments, **options):
        raise AssertionError("the default profile used the sum of cosines")

    monkeypatch.setattr(road_module, "_sum_of_cosines", slow)
    x, h = road.profile()
    np.testing.assert_array_equal(x, step * np.arange(x.size))
    assert x[-1] <= length < x[-1] + step
    # Bluestein's FFTs round off more than the direct sum: 1e-8 of the RMS height (1e-10 m)
    assert x.size == n
    np.testing.assert_allclose(h[checked], reference, rtol=0, atol=1e-8 * road.rms_height)
    small_blocks = road._profile_by_czt(x.size, block=1000)  # many blocks, same heights
    np.testing.assert_allclose(
        small_blocks[checked], reference, rtol=0, atol=1e-8 * road.rms_height
    )


def test_discrete_and_analytic_rms_heights():
    """sum_i Gd(n_i) delta_n = Gd(n0) n0^2 L sum 1/i^2 exactly; it tends to the integral
    Gd(n0) n0^2 (max_wavelength - min_wavelength), with an excess of about max_wavelength/(2 L)."""
    road = RandomRoad(
        length=400.0, step=0.1, roughness="B", min_wavelength=0.5, max_wavelength=40.0
    )
    i = np.arange(10, 801)
    assert road.rms_height**2 == pytest.approx(64e-6 * 0.01 * 400.0 * np.sum(1.0 / i**2), rel=1e-12)
    assert road.analytic_rms_height == pytest.approx(iso8608_rms_height("B", 0.5, 40.0))
    excess = road.rms_height**2 / road.analytic_rms_height**2 - 1.0
    assert 0.0 < excess < 40.0 / 400.0
    assert excess == pytest.approx(40.0 / (2 * 400.0), rel=0.05)


def test_welch_psd_matches_iso8608_level():
    road = RandomRoad(
        length=400.0, step=0.05, roughness="D", min_wavelength=0.25, max_wavelength=100.0
    )
    x, h = road.profile()
    n, psd = scipy.signal.welch(h[:-1], fs=1.0 / road.step, nperseg=1024)
    band = (n >= 0.1) & (n <= 3.0)
    ratio = psd[band] / iso8608_psd(n[band], "D")
    assert np.mean(ratio) == pytest.approx(1.0, abs=0.05)  # 56 bins, each within a factor 2
    assert np.all((ratio > 0.4) & (ratio < 2.0))
    np.testing.assert_allclose(road.psd(n[band]), iso8608_psd(n[band], 1024e-6))


def test_agostinacchio_road_is_sqrt2_larger():
    iso = RandomRoad(roughness="E")
    ago = RandomRoad(roughness="E", amplitude_formula="agostinacchio")
    np.testing.assert_allclose(ago.amplitudes, math.sqrt(2) * iso.amplitudes, rtol=1e-13)
    np.testing.assert_array_equal(ago.phases, iso.phases)
    assert ago.gd_n0 == pytest.approx(2 * 4096e-6)
    assert ago.analytic_rms_height == pytest.approx(math.sqrt(2) * iso.analytic_rms_height)


def test_time_signals_use_the_road_velocity():
    road = RandomRoad(velocity=25.0)
    t = np.linspace(0.0, 2.0, 101)
    np.testing.assert_allclose(road.at_time(t), road.height(25.0 * t))
    np.testing.assert_allclose(road.at_time(t, 10.0), road.height(10.0 * t))
    q1, q2 = road.wheel_inputs(t, wheelbase=2.5)
    np.testing.assert_allclose(q2, road.height(25.0 * t - 2.5), atol=1e-15)
    np.testing.assert_allclose(q1, road.at_time(t))
    r1, _ = road.wheel_rates(t, wheelbase=2.5)
    np.testing.assert_allclose(r1, road.rate_at_time(t))
    assert road.duration == pytest.approx(10.0)
    assert road.frequency_band == pytest.approx((0.5, 50.0))
    np.testing.assert_allclose(road.temporal_frequencies(), 25.0 * road.wavenumbers)
    with pytest.raises(ValueError, match="wheelbase"):
        road.wheel_inputs(t)
    n, a = road.complex_amplitudes()
    np.testing.assert_allclose(np.abs(a), road.amplitudes)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"min_wavelength": 5.0, "max_wavelength": 5.0}, "min_wavelength must be smaller"),
        ({"step": 0.3, "min_wavelength": 0.5}, "Nyquist"),
        ({"length": 20.0, "max_wavelength": 50.0}, "length must be at least max_wavelength"),
        ({"length": 0.0}, "length must be positive"),
        ({"length": math.nan}, "length must be a finite number"),
        ({"roughness": "X"}, "roughness must be an ISO 8608 class letter"),
        ({"roughness": -1e-6}, "roughness must be positive"),
        ({"velocity": 0.0}, "velocity must be positive"),
        ({"seed": -1}, "seed must be an integer"),
        ({"seed": 1.5}, "seed must be an integer"),
        ({"amplitude_formula": "iso"}, "amplitude_formula must be one of"),
        (
            {"roughness": 1e-4, "amplitude_formula": "agostinacchio"},
            "needs a roughness class letter",
        ),
        ({"length": 1.5, "step": 0.1, "min_wavelength": 0.8, "max_wavelength": 1.0}, "no harmonic"),
    ],
)
def test_bad_random_roads(kwargs, message):
    with pytest.raises(ValueError, match=message):
        RandomRoad(**kwargs)


def test_roughness_given_as_a_value_or_lowercase():
    assert RandomRoad(roughness="d").roughness == "D"
    by_value = RandomRoad(roughness=1024e-6)
    np.testing.assert_allclose(by_value.amplitudes, RandomRoad(roughness="D").amplitudes)
    assert by_value.gd_n0 == 1024e-6


# --------------------------------------------------------------------------- BumpRoad


def test_bump_closed_form_values():
    from suspension.road import BumpRoad

    bump = BumpRoad(peak=0.05, length=2.0, start=3.0)
    x = np.array([-1.0, 2.999, 3.0, 3.5, 4.0, 4.5, 5.0, 5.001, 9.0])
    _, h = bump.profile(x)
    expected = [
        0.0,
        0.0,
        0.0,
        0.025 * (1 - math.cos(math.pi / 2)),
        0.05,
        0.025 * (1 - math.cos(3 * math.pi / 2)),
        0.0,
        0.0,
        0.0,
    ]
    np.testing.assert_allclose(h, expected, rtol=0, atol=1e-15)
    assert bump.profile(4.0)[1] == pytest.approx(0.05, abs=1e-15)  # the peak, at the middle
    assert h.max() == pytest.approx(bump.peak)
    # slope: height pi / length at a quarter of the bump, zero at the peak
    assert bump.slope(3.5) == pytest.approx(math.pi * 0.05 / 2.0)
    assert bump.slope(4.0) == pytest.approx(0.0, abs=1e-15)
    assert bump.end == 5.0


def test_bump_is_continuous_in_height_and_slope_at_both_ends():
    from suspension.road import BumpRoad

    bump = BumpRoad(0.08, 1.5, start=-0.5)
    eps = 1e-7
    for edge in (bump.start, bump.end):
        below, above = bump.profile([edge - eps, edge + eps])[1]
        assert abs(below - above) < 1e-12
        assert abs(bump.slope(edge - eps) - bump.slope(edge + eps)) < 1e-6
        assert bump.profile(edge)[1] == pytest.approx(0.0, abs=1e-17)
        assert bump.slope(edge) == pytest.approx(0.0, abs=1e-15)
    # the slope is the derivative of the height (central differences inside)
    x = np.linspace(bump.start + 0.01, bump.end - 0.01, 57)
    numeric = (bump.profile(x + 1e-6)[1] - bump.profile(x - 1e-6)[1]) / 2e-6
    np.testing.assert_allclose(bump.slope(x), numeric, atol=1e-8)


def test_bump_is_vectorized_and_keeps_shapes():
    from suspension.road import BumpRoad

    bump = BumpRoad(0.05, 1.0, start=2.0)
    t = np.linspace(0.0, 0.5, 12).reshape(3, 4)
    q = bump.at_time(t, 10.0)
    assert q.shape == (3, 4)
    np.testing.assert_array_equal(q.ravel(), [bump.at_time(s, 10.0) for s in t.ravel()])
    assert np.ndim(bump.at_time(0.25, 10.0)) == 0
    assert bump.at_time(0.25, 10.0) == pytest.approx(0.05)  # x = 2.5 m, the middle
    assert bump.profile(t)[1].shape == bump.slope(t).shape == (3, 4)
    assert bump.rate_at_time(0.225, 10.0) == pytest.approx(10.0 * bump.slope(2.25))


def test_bump_rear_wheel_is_delayed_by_wheelbase_over_velocity():
    from suspension.road import BumpRoad

    bump, velocity, wheelbase = BumpRoad(0.05, 1.0, start=2.0), 10.0, 2.5
    t = np.linspace(0.0, 1.0, 1001)
    front, rear = bump.wheel_inputs(t, velocity, wheelbase)
    np.testing.assert_allclose(rear, bump.at_time(t - 0.25, velocity), atol=0)
    np.testing.assert_allclose(rear[250:], front[:-250], atol=1e-15)
    assert t[np.argmax(front)] == pytest.approx(0.25) and t[np.argmax(rear)] == pytest.approx(0.5)
    front_rate, rear_rate = bump.wheel_rates(t, velocity, wheelbase)
    np.testing.assert_allclose(rear_rate, bump.rate_at_time(t, velocity, 0.25), atol=0)
    np.testing.assert_allclose(front_rate, velocity * bump.slope(velocity * t), atol=0)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (dict(peak=0.0, length=1.0), "peak must be positive"),
        (dict(peak=-0.05, length=1.0), "peak must be positive"),
        (dict(peak=0.05, length=0.0), "length must be positive"),
        (dict(peak=0.05, length=float("inf")), "length must be a finite number"),
        (dict(peak="5 cm", length=1.0), "peak must be a real number"),
        (dict(peak=0.05, length=1.0, start=float("nan")), "start must be a finite number"),
        (dict(peak=0.05, length=1.0, start=None), "start must be a real number"),
    ],
)
def test_bump_rejects_bad_parameters(kwargs, message):
    from suspension.road import BumpRoad

    with pytest.raises(ValueError, match=message):
        BumpRoad(**kwargs)


def test_bump_rejects_bad_calls():
    from suspension.road import BumpRoad

    bump = BumpRoad(0.05, 1.0)
    with pytest.raises(ValueError, match="velocity .* is needed"):
        bump.at_time(0.1)
    with pytest.raises(ValueError, match="velocity must be positive"):
        bump.at_time(0.1, -5.0)
    with pytest.raises(ValueError, match="delay must be a real number"):
        bump.at_time(0.1, 5.0, delay="late")
    with pytest.raises(ValueError, match="wheelbase .* is needed"):
        bump.wheel_inputs(0.1, 5.0)
    with pytest.raises(ValueError, match="t must contain only finite"):
        bump.at_time([0.0, np.nan], 5.0)
    with pytest.raises(ValueError, match="x must be an array of real numbers"):
        bump.profile("far")
    with pytest.raises(dataclasses.FrozenInstanceError):
        bump.peak = 0.1


def test_bump_response_agrees_with_lsim():
    """simulate(..., method="scipy") over the bump equals scipy.signal.lsim on the same input."""
    from suspension import QuarterCar, simulate
    from suspension.road import BumpRoad

    car, bump, velocity = QuarterCar(), BumpRoad(0.05, 1.0, start=1.0), 5.0
    # lsim holds the input linearly between samples: its error falls as dt^2 (2e-6 at 0.1 ms)
    result = simulate(
        car, bump, velocity, 3.0, 1e-4, method="scipy", rtol=1e-9, atol=1e-12, max_step=0.01
    )
    system = car.state_space()
    t = result.t
    q = bump.at_time(t, velocity)
    np.testing.assert_array_equal(result.road[:, 0], q)
    _, outputs, _ = scipy.signal.lsim((system.A, system.B, system.C, system.D), q, t)
    peak = np.max(np.abs(outputs[:, 0]))
    assert peak > 0.02  # the body does feel the 50 mm bump
    for column, name in enumerate(system.outputs):
        scale = np.max(np.abs(outputs[:, column]))
        np.testing.assert_allclose(result[name], outputs[:, column], atol=1e-5 * scale)
    # without max_step the adaptive integrator, at rest on the flat, would step over the bump;
    # the bump's step hint keeps it from doing so (issue #21): the far bump is felt in full
    far = simulate(car, BumpRoad(0.05, 1.0, start=10.0), velocity, 4.0, 1e-3, method="scipy")
    assert np.max(np.abs(far["body_displacement"])) == pytest.approx(peak, rel=1e-3)


# --------------------------------------------------------------------------- the Road interface


def test_every_road_honours_the_road_protocol():
    from suspension.road import BumpRoad, HarmonicProfile, Road

    bump = BumpRoad(peak=0.05, length=1.0, start=0.5)
    sine = HarmonicRoad([0.5], [0.01], [0.3])
    random_road = RandomRoad(length=100.0, step=0.1)
    for road in (bump, sine, random_road):
        assert isinstance(road, Road)
        x = np.linspace(-1.0, 3.0, 41)
        # height(x) is the profile at distances, at_time the same profile under a moving tyre.
        np.testing.assert_array_equal(road.height(x), road.profile(x)[1])
        np.testing.assert_allclose(
            road.at_time(x / 8.0, 8.0, 0.1), road.height(x - 0.8), rtol=1e-12, atol=1e-15
        )
    assert isinstance(sine, HarmonicProfile) and isinstance(random_road, HarmonicProfile)
    assert not isinstance(bump, HarmonicProfile)
    assert bump.height(1.0) == pytest.approx(0.05)  # the top, in the middle of the bump
    assert not isinstance(3.0, Road)


def test_a_bump_is_refused_by_the_frequency_domain_with_what_a_road_must_provide():
    from suspension import QuarterCar, rms_response
    from suspension.road import BumpRoad

    with pytest.raises(ValueError, match=r"road must provide complex_amplitudes\(\)"):
        rms_response(QuarterCar(), BumpRoad(peak=0.05, length=1.0), 10.0)


def test_a_new_road_is_one_class_with_height_and_slope():
    """A maintainer's road: a ramp up to a plateau, given only along its length; the time
    methods come from ProfileRoad, and the solvers take it as it is."""
    from dataclasses import dataclass

    from suspension import HalfCar, ProfileRoad, simulate

    @dataclass(frozen=True)
    class Ramp(ProfileRoad):
        rise: float = 0.02  # m
        start: float = 1.0  # m
        length: float = 4.0  # m

        def height(self, x):
            return self.rise * np.clip((np.asarray(x) - self.start) / self.length, 0.0, 1.0)

        def slope(self, x):
            x = np.asarray(x)
            inside = (x > self.start) & (x < self.start + self.length)
            return np.where(inside, self.rise / self.length, 0.0)

    ramp = Ramp()
    t = np.linspace(0.0, 2.0, 9)
    front, rear = ramp.wheel_inputs(t, 5.0, wheelbase=2.5)
    assert np.allclose(front, ramp.height(5.0 * t)) and np.allclose(
        rear, ramp.height(5.0 * t - 2.5)
    )
    assert np.allclose(ramp.rate_at_time(t, 5.0), 5.0 * ramp.slope(5.0 * t))
    run = simulate(HalfCar(), ramp, 5.0, 4.0, 0.005, method="exact")
    # after both tyres have climbed, the body settles at the plateau (a static offset)
    assert run["body_displacement"][-1] == pytest.approx(0.02, rel=0.05)
    assert abs(run["pitch"][-1]) < 1e-3
