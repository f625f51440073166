"""Suspension design by multi-objective optimization.

The small package behind the course-book: vehicle models (quarter-car, half-car, seated
half-car, full car) described as data (:class:`LinearVehicle`), random roads,
integrators, ride-comfort objectives and NSGA-II. Units are SI everywhere.

``import suspension`` costs numpy, the models and the frequency-domain solvers: the rest is
imported when first used -- the integrators, NSGA-II and the time-domain simulation
(scipy.integrate) on first access to their names here, the modes' eigensolver (scipy.linalg)
inside :func:`~suspension.linear.undamped_modes`, the digital Wk filter
(scipy.signal) inside :func:`~suspension.comfort.wk_filter`, plotting (matplotlib) and the
widgets in their own modules. So ``suspension evaluate`` pays for what it uses.
"""

import importlib

from suspension.comfort import comfort_class, weighted_rms, wk_filter, wk_magnitude
from suspension.frequency import batched_frequency_response, rms_response
from suspension.full_car import FullCar
from suspension.half_car import HalfCar
from suspension.objectives import objective_matrix
from suspension.quarter_car import QuarterCar
from suspension.road import (
    BumpRoad,
    HarmonicRoad,
    PotholeRoad,
    ProfileRoad,
    RandomRoad,
    Road,
    TwoTrackRandomRoad,
    TwoTrackRoad,
    agostinacchio_amplitudes,
    agostinacchio_ratio,
    iso8608_gd,
    iso8608_psd,
    iso8608_rms_height,
)
from suspension.seated_car import SeatedHalfCar
from suspension.vehicle import LinearVehicle

__all__ = [
    "DORMAND_PRINCE",
    "EULER",
    "RK4",
    "ButcherTableau",
    "LinearVehicle",
    "SimulationResult",
    "comfort_class",
    "hypervolume",
    "igd",
    "nsga2",
    "objective_matrix",
    "simulate",
    "solve_fixed",
    "solve_rk45",
    "weighted_rms",
    "wk_filter",
    "wk_magnitude",
    "BumpRoad",
    "FullCar",
    "HalfCar",
    "HarmonicRoad",
    "PotholeRoad",
    "ProfileRoad",
    "QuarterCar",
    "RandomRoad",
    "Road",
    "SeatedHalfCar",
    "TwoTrackRandomRoad",
    "TwoTrackRoad",
    "agostinacchio_amplitudes",
    "agostinacchio_ratio",
    "batched_frequency_response",
    "iso8608_gd",
    "iso8608_psd",
    "iso8608_rms_height",
    "rms_response",
]
__version__ = "0.1.0"

#: Names imported on first access (``module.__getattr__``), with the module that holds them.
_LAZY = {
    **dict.fromkeys(
        ("DORMAND_PRINCE", "EULER", "RK4", "ButcherTableau", "solve_fixed", "solve_rk45"),
        "suspension.integrate",
    ),
    **dict.fromkeys(("hypervolume", "igd", "nsga2"), "suspension.multiobjective"),
    **dict.fromkeys(("SimulationResult", "simulate"), "suspension.simulation"),
}


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value  # later accesses are ordinary attribute look-ups
        return value
    raise AttributeError(f"module 'suspension' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
