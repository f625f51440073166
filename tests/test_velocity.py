"""One velocity check for every model: finite, positive, within a road vehicle's speeds."""

import numpy as np
import pytest

from suspension import _validation as check
from suspension.frequency import rms_response
from suspension.half_car import HalfCar
from suspension.problem import best_within_limit
from suspension.road import RandomRoad
from suspension.simulation import simulate


@pytest.mark.parametrize("value", [1e300, 1e-300, 151.0, 0.0, -3.0])
def test_out_of_range_speeds_are_refused_with_the_range(value):
    with pytest.raises(ValueError, match="velocity must be") as error:
        check.velocity(value)
    assert "m/s" in str(error.value)


def test_the_range_ends_and_the_default():
    low, high = check.VELOCITY_RANGE
    assert check.velocity(low) == low and check.velocity(high) == high
    assert check.velocity(None, 20.0) == 20.0
    with pytest.raises(ValueError, match="velocity must be a finite number"):
        check.velocity(float("inf"))
    with pytest.raises(ValueError, match="is needed"):
        check.velocity(None)
    with pytest.raises(ValueError, match="--velocity must be between"):
        check.velocity(1e9, name="--velocity")


def test_rms_response_at_an_absurd_speed_raises_instead_of_returning_inf():
    """At 1e300 m/s rms_response returned inf with only a RuntimeWarning."""
    with pytest.raises(ValueError, match="velocity must be between 0.01 and 150 m/s"):
        rms_response(HalfCar(), RandomRoad(), 1e300)
    with pytest.raises(ValueError, match="velocity must be between"):
        rms_response(HalfCar(), RandomRoad(), 1e-300)
    with pytest.raises(ValueError, match="velocity must be between"):
        simulate(HalfCar(), RandomRoad(), 1e300, 1.0, 0.01, method="exact")
    with pytest.raises(ValueError, match="velocity must be between"):
        RandomRoad(velocity=1e300)
    assert np.isfinite(rms_response(HalfCar(), RandomRoad(), 150.0)["body_acceleration"])


@pytest.mark.parametrize("velocity", [1e300, 1e-300, -3.0])
def test_every_model_and_solver_uses_the_one_velocity_check(velocity):
    """LinearModel.frequency_response, batched_frequency_response, the seated car and
    SuspensionProblem refuse an absurd speed with the same range message."""
    from suspension.frequency import batched_frequency_response
    from suspension.problem import SuspensionProblem
    from suspension.seated_car import SeatedHalfCar

    message = "velocity must be (positive, )?between 0.01 and 150 m/s"
    calls = [
        lambda: HalfCar().frequency_response([1.0, 2.0], velocity=velocity),
        lambda: SeatedHalfCar().frequency_response([1.0], velocity=velocity),
        lambda: batched_frequency_response(HalfCar(), [1.0], velocity=velocity),
        lambda: SuspensionProblem(velocity=velocity),
    ]
    for call in calls:
        with pytest.raises(ValueError, match=message):
            call()
    assert np.isfinite(HalfCar().frequency_response([1.0], velocity=np.inf)).all()  # no delay


def test_best_within_limit_names_a_limit_that_is_not_a_number():
    with pytest.raises(ValueError, match="limit must be a real number, got '0.01'"):
        best_within_limit([[1.0, 0.005, 0.004]], "0.01")
