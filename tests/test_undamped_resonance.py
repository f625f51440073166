"""An undamped resonance is refused with one clear message, never a silent 7e12 m RMS.

The criterion (:func:`suspension.frequency.check_resonance`): a mode with damping ratio below
1e-6 whose frequency lies within one local harmonic spacing of the road's nearest harmonic (or
within 1e-6 of it relatively, on a road of one harmonic) has no steady state. Normal designs --
every corner of the optimizer's bounds, the chapters' lightly damped cars -- are not flagged.
"""

from __future__ import annotations

import itertools
import subprocess
import sys

import numpy as np
import pytest
import scipy.linalg

from suspension import FullCar, HalfCar, QuarterCar, SeatedHalfCar, objective_matrix, rms_response
from suspension.frequency import UndampedResonanceError, undamped_modes
from suspension.problem import default_bounds
from suspension.road import HarmonicRoad, RandomRoad, TwoTrackRandomRoad

SPEED = 20.0
RANDOM = RandomRoad(roughness="C", velocity=SPEED)


def _natural_frequencies(car) -> np.ndarray:
    """Undamped natural frequencies (Hz) from an independent eig of the car's M and K."""
    vehicle = car.vehicle()
    w2 = scipy.linalg.eigh(vehicle.K[0], vehicle.M[0], eigvals_only=True)
    return np.sqrt(w2) / (2.0 * np.pi)


def test_half_car_at_its_natural_frequency_is_refused_naming_design_and_frequency():
    car = HalfCar(c1=0.0, c2=0.0)
    f = _natural_frequencies(car)[0]
    road = HarmonicRoad([f / SPEED], [0.01], [0.0])
    with pytest.raises(UndampedResonanceError) as caught:
        rms_response(car, road, SPEED)
    message = str(caught.value)
    assert "undamped resonance" in message and f"{f:.4g} Hz" in message
    assert "c1=0.0, c2=0.0" in message  # the design, by its repr
    assert isinstance(caught.value, ValueError)


def test_a_batch_names_the_undamped_design():
    car = HalfCar()
    f = _natural_frequencies(HalfCar(c1=0.0, c2=0.0))[0]
    road = HarmonicRoad([f / SPEED], [0.01], [0.0])
    designs = [[car.k3, car.k4, car.c1, car.c2], [car.k3, car.k4, 0.0, 0.0]]
    with pytest.raises(UndampedResonanceError, match=r"design 1 of 2 \(HalfCar: .*c1=0, c2=0\)"):
        rms_response(car, road, SPEED, designs=designs)
    with pytest.raises(UndampedResonanceError, match="undamped"):
        objective_matrix(designs, car, road, SPEED)


@pytest.mark.parametrize(
    "car",
    [
        QuarterCar(cs=0.0),
        HalfCar(c1=0.0, c2=0.0),
        SeatedHalfCar(c1=0.0, c2=0.0, c_seat=0.0),
        FullCar(c1=0.0, c2=0.0),
    ],
    ids=lambda car: type(car).__name__,
)
def test_undamped_car_on_a_random_road_is_refused(car):
    """Finite (0.09 m for the half-car) but meaningless: the nearest harmonic decides it."""
    road = TwoTrackRandomRoad(roughness="C", velocity=SPEED) if isinstance(car, FullCar) else RANDOM
    with pytest.raises(UndampedResonanceError, match="undamped mode at"):
        rms_response(car, road, SPEED)


def test_an_undamped_car_away_from_its_modes_keeps_its_textbook_answer():
    """One harmonic at 5 Hz, between body (0.9, 1.4 Hz) and wheel (10.8 Hz) modes: the forced
    response of the undamped system is finite and is checked against a direct solve."""
    car = HalfCar(c1=0.0, c2=0.0)
    vehicle = car.vehicle()
    road = HarmonicRoad([5.0 / SPEED], [0.01], [0.0])
    rms = rms_response(car, road, SPEED, wheelbase_delay=False)
    w = 2 * np.pi * 5.0
    Z = np.linalg.solve(vehicle.K[0] - w**2 * vehicle.M[0], vehicle.F[0] @ np.ones(2) * 0.01)
    row = vehicle.outputs.index("body_displacement")
    y = (vehicle.S0[0][row] - w**2 * vehicle.S2[0][row]) @ Z
    assert rms["body_displacement"] == pytest.approx(abs(y) / np.sqrt(2), rel=1e-9)


@pytest.mark.parametrize("car", [QuarterCar(), HalfCar(), SeatedHalfCar(), FullCar()])
def test_every_corner_of_the_optimizer_bounds_is_not_flagged(car):
    bounds = default_bounds(car)
    corners = np.array(list(itertools.product(*bounds)))
    road = TwoTrackRandomRoad(roughness="C", velocity=SPEED) if isinstance(car, FullCar) else RANDOM
    values = objective_matrix(corners, car, road, SPEED)
    assert np.all(np.isfinite(values))
    assert undamped_modes(car.vehicle(corners)) == []


@pytest.mark.parametrize("fraction", [0.5, 0.1, 0.01])
def test_lightly_damped_cars_are_not_flagged(fraction):
    """The chapters halve the dampers; even 1 % of the default damping is not 'undamped'."""
    car = HalfCar()
    soft = car.replace(c1=fraction * car.c1, c2=fraction * car.c2)
    f = _natural_frequencies(car)[0]
    for road in (RANDOM, HarmonicRoad([f / SPEED], [0.01], [0.0])):
        assert np.isfinite(rms_response(soft, road, SPEED)["body_displacement"])


def test_undamped_modes_match_an_independent_eig():
    modes = undamped_modes(HalfCar(c1=0.0, c2=0.0).vehicle())
    assert [d for d, _ in modes] == [0, 0, 0, 0]
    np.testing.assert_allclose(
        [f for _, f in modes], _natural_frequencies(HalfCar(c1=0, c2=0)), rtol=1e-9
    )
    assert undamped_modes(HalfCar().vehicle()) == []


def test_cli_says_undamped_resonance_in_one_line(tmp_path):
    process = subprocess.run(
        [sys.executable, "-m", "suspension", "evaluate", "--c1", "0", "--c2", "0"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
    )
    assert process.returncode == 2, process.stderr
    lines = process.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in process.stderr, process.stderr
    assert "undamped resonance" in lines[0] and " Hz" in lines[0]


def _screen(car, designs=None):
    from suspension.frequency import _screened

    vehicle = car.vehicle() if designs is None else car.vehicle(designs=designs)
    return _screened(vehicle.M, vehicle.C, vehicle.K)


@pytest.mark.parametrize("car", [QuarterCar(), HalfCar(), SeatedHalfCar(), FullCar()], ids=str)
def test_the_modal_screen_clears_the_optimizer_box_without_eigenvalues(car):
    """1000 designs drawn in the bounds and every corner: none needs the state matrix's eig."""
    bounds = np.asarray(default_bounds(car))
    rng = np.random.default_rng(0)
    drawn = bounds[:, 0] + (bounds[:, 1] - bounds[:, 0]) * rng.random((1000, len(bounds)))
    designs = np.vstack([drawn, list(itertools.product(*bounds))])
    assert not _screen(car, designs).any()


@pytest.mark.parametrize(
    ("car", "why"),
    [
        (HalfCar(c1=0.0, c2=0.0), "no damper"),
        (HalfCar(c1=0.0), "the front undamped"),
        (FullCar(c1=0.0, c2=0.0), "four equal wheel modes, two by two"),
        (HalfCar(c1=1e12, c2=1e12), "locked suspension on undamped tyres"),
        (HalfCar(c1=1e-4, c2=1e-4), "dampers far below critical"),
    ],
    ids=lambda value: value if isinstance(value, str) else "",
)
def test_the_modal_screen_sends_every_nearly_undamped_design_to_the_eigenvalues(car, why):
    """Each of these has a mode of damping ratio below 1e-2 (checked by an independent eig of
    the state matrix), and the screen must not clear it."""
    vehicle = car.vehicle()
    n = vehicle.M.shape[-1]
    Minv = np.linalg.inv(vehicle.M[0])
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ vehicle.K[0], -Minv @ vehicle.C[0]]])
    poles = scipy.linalg.eigvals(A)
    assert np.min(-poles.real / np.abs(poles)) < 1e-2, why
    assert _screen(car).all(), why
