"""objectives: the matrix the optimizer minimizes, from the solvers, for any vehicle."""

from __future__ import annotations

import numpy as np
import pytest

from suspension import HalfCar, QuarterCar, RandomRoad, SeatedHalfCar, rms_response, simulate
from suspension.comfort import WK
from suspension.objectives import (
    OBJECTIVES,
    PAPER_OBJECTIVES,
    UNITS,
    WK_WEIGHTING,
    available_objectives,
    check_objectives,
    objective_matrix,
)

ROAD = RandomRoad(length=60.0, step=0.1, min_wavelength=0.5, max_wavelength=30.0)
DESIGNS = np.array([[18_000.0, 22_000.0, 1600.0, 1500.0], [30_000.0, 12_000.0, 700.0, 3000.0]])


def test_columns_are_the_rms_responses_of_each_design():
    names = OBJECTIVES
    F = objective_matrix(DESIGNS, HalfCar(), ROAD, objectives=names)
    assert F.shape == (2, len(names))
    for row, design in enumerate(DESIGNS):
        rms = rms_response(HalfCar().with_design(design), ROAD, weighting=WK_WEIGHTING)
        np.testing.assert_allclose(F[row], [rms[name] for name in names], rtol=1e-12)
    assert objective_matrix(DESIGNS, road=ROAD).shape == (2, 3)  # default car, paper objectives


def test_a_time_domain_method_gives_the_rms_of_the_run():
    options = dict(duration=3.0, dt=0.005, start=1.0)
    F = objective_matrix(
        DESIGNS,
        HalfCar(),
        ROAD,
        method="exact",
        objectives=("body_acceleration", "body_acceleration_wk"),
        **options,
    )
    run = simulate(HalfCar(), ROAD, None, 3.0, 0.005, method="exact", designs=DESIGNS)
    rms = run.rms(1.0)
    np.testing.assert_allclose(F[:, 0], rms["body_acceleration"], rtol=1e-14)
    np.testing.assert_allclose(F[:, 1], rms["body_acceleration_wk"], rtol=1e-14)


def test_any_vehicle_and_any_parameters():
    F = objective_matrix([[20_000.0, 900.0]], QuarterCar(), ROAD, objectives=("travel",))
    assert F[0, 0] == pytest.approx(rms_response(QuarterCar(ks=20_000.0, cs=900.0), ROAD)["travel"])
    tyres = objective_matrix([[150_000.0, 250_000.0]], HalfCar(), ROAD, parameters=("k1", "k2"))
    single = rms_response(HalfCar(k1=150_000.0, k2=250_000.0), ROAD)
    np.testing.assert_allclose(tyres[0], [single[name] for name in PAPER_OBJECTIVES], rtol=1e-12)
    seat = objective_matrix(
        [[40_000.0, 800.0]],
        SeatedHalfCar(),
        ROAD,
        objectives=("seat_acceleration_wk",),
        parameters=("k_seat", "c_seat"),
    )
    expected = rms_response(
        SeatedHalfCar(k_seat=40_000.0, c_seat=800.0),
        ROAD,
        weighting={"w": ("seat_acceleration", WK)},
    )["w"]
    assert seat[0, 0] == pytest.approx(expected, rel=1e-12)


def test_available_objectives_and_units():
    units = available_objectives(SeatedHalfCar().vehicle())
    assert units["seat_acceleration_wk"] == "m/s^2" and units["tyre_force_front"] == "N"
    assert "pitch_acceleration_wk" not in units  # Wk applies to the vertical comfort outputs
    assert UNITS == {name: available_objectives(HalfCar().vehicle())[name] for name in OBJECTIVES}


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: check_objectives(()), "objectives must name at least one of"),
        (lambda: check_objectives(("comfort",)), "objectives must be chosen from"),
        (lambda: check_objectives(("travel_front", "travel_front")), "must not repeat"),
        (lambda: objective_matrix(DESIGNS, road=ROAD, method="euler"), "method must be one of"),
        (lambda: objective_matrix(DESIGNS), "road is required"),
        (
            lambda: objective_matrix(DESIGNS, road=ROAD, objectives=("seat_acceleration",)),
            "objectives must be chosen from",
        ),
        (
            lambda: objective_matrix(
                DESIGNS, road=ROAD, method="exact", dt=0.05, objectives=("body_acceleration_wk",)
            ),
            "dt must be below 0.04",
        ),
    ],
)
def test_bad_input(call, message):
    with pytest.raises(ValueError, match=message):
        call()
