"""Road events give the solvers a step hint: an adaptive method no longer steps over a pothole
silently -- it resolves it, or the run is refused with a message that says why (issue #21).

Before: ``simulate(QuarterCar(), PotholeRoad(0.1, 0.5, start=10), 20, 1.5, dt, "rk45")`` took
about 50 evaluations, the body never moved (0 m/s^2) and the tyre force was 19.2 kN, the road
term ``kt q`` alone.
"""

from __future__ import annotations

import numpy as np
import pytest

from suspension import HalfCar, QuarterCar, simulate
from suspension.full_car import FullCar
from suspension.road import BumpRoad, HarmonicRoad, PotholeRoad, TwoTrackRoad
from suspension.simulation import step_hint

POTHOLE = PotholeRoad(depth=0.1, length=0.5, start=10.0)
CARS = [
    (QuarterCar(), "tyre_force"),
    (HalfCar(), "tyre_force_rear"),
    (FullCar(), "tyre_force_front_left"),
]


@pytest.mark.parametrize(("car", "force"), CARS, ids=lambda c: type(c).__name__)
@pytest.mark.parametrize("method", ["rk45", "scipy"])
def test_an_adaptive_method_resolves_the_pothole_without_being_told(car, force, method):
    exact = simulate(car, POTHOLE, 20.0, 1.5, 5e-4, method="exact")
    adaptive = simulate(car, POTHOLE, 20.0, 1.5, 5e-4, method=method)
    peak = np.abs(exact[force]).max()
    assert np.abs(adaptive[force] - exact[force]).max() < 0.01 * peak  # measured 8e-5
    assert np.abs(adaptive[force]).max() == pytest.approx(peak, rel=0.01)
    body = np.abs(exact["body_acceleration"]).max()
    assert body > 1.0  # the body does feel it
    assert np.abs(adaptive["body_acceleration"]).max() == pytest.approx(body, rel=0.01)


def test_the_batch_of_designs_resolves_it_too():
    designs = np.array([[18000.0, 22000.0, 1600.0, 1500.0], [30000.0, 15000.0, 900.0, 2500.0]])
    batch = simulate(HalfCar(), POTHOLE, 20.0, 1.5, 5e-4, method="rk45", designs=designs)
    exact = simulate(HalfCar(), POTHOLE, 20.0, 1.5, 5e-4, method="exact", designs=designs)
    peak = np.abs(exact["tyre_force_front"]).max(axis=1)
    error = np.abs(batch["tyre_force_front"] - exact["tyre_force_front"]).max(axis=1)
    assert np.all(error < 0.01 * peak)


def test_a_longer_max_step_is_shortened_to_the_hint_and_a_shorter_one_kept():
    free = simulate(QuarterCar(), POTHOLE, 20.0, 1.0, 1e-3, method="rk45")
    told = simulate(QuarterCar(), POTHOLE, 20.0, 1.0, 1e-3, method="rk45", max_step=1.0)
    np.testing.assert_array_equal(free["tyre_force"], told["tyre_force"])
    finer = simulate(QuarterCar(), POTHOLE, 20.0, 1.0, 1e-3, method="rk45", max_step=1e-3)
    assert finer.cost["n_accepted"] > free.cost["n_accepted"]


def test_the_hint_is_half_the_crossing_time_of_the_shortest_event_under_the_car():
    assert step_hint(POTHOLE, 20.0) == pytest.approx(0.5 * 0.5 / 20.0)
    assert step_hint(BumpRoad(0.05, 2.0), 10.0) == pytest.approx(0.1)
    assert step_hint(HarmonicRoad([0.1], [0.01], [0.0]), 20.0) == np.inf
    pair = TwoTrackRoad(BumpRoad(0.05, 2.0), PotholeRoad(0.05, 0.4))
    assert step_hint(pair, 10.0, tracks=(0,)) == pytest.approx(0.1)
    assert step_hint(pair, 10.0, tracks=(0, 1)) == pytest.approx(0.02)


def test_an_event_too_short_to_resolve_is_refused_with_a_clear_message():
    crack = PotholeRoad(depth=0.02, length=1e-4, start=5.0)
    with pytest.raises(ValueError, match=r"needs steps of at most 2.5e-06 s so that method 'rk45'"):
        simulate(QuarterCar(), crack, 20.0, 1.5, 1e-3, method="rk45")
    with pytest.raises(ValueError, match="use method='exact'"):
        simulate(QuarterCar(), crack, 20.0, 1.5, 1e-3, method="scipy")
    with pytest.raises(ValueError, match=r"dt = 0.02 s would sample the road's shortest event"):
        simulate(QuarterCar(), POTHOLE, 20.0, 1.5, 0.02, method="exact")


def test_the_pothole_road():
    assert POTHOLE.height(10.25) == pytest.approx(-0.1) and POTHOLE.height(9.0) == 0.0
    assert POTHOLE.slope(10.125) == pytest.approx(-np.pi * 0.1 / 0.5)
    assert POTHOLE.end == 10.5 and POTHOLE.tracks == 1
    with pytest.raises(ValueError, match="depth must be positive"):
        PotholeRoad(depth=-0.1, length=0.5)
