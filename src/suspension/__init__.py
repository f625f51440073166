"""Suspension design by multi-objective optimization.

The small package behind the course-book: vehicle models (quarter-car, half-car, seated
half-car, full car) described as data (:class:`LinearVehicle`), random roads,
integrators, ride-comfort objectives and NSGA-II. Units are SI everywhere.

``import suspension`` costs nothing: each name here is imported on first use -- the models and
the frequency-domain solvers (numpy), the integrators, NSGA-II and the time-domain simulation
(scipy.integrate) on first access to their names, the modes' eigensolver (scipy.linalg) inside
:func:`~suspension.linear.undamped_modes`, the digital Wk filter
(scipy.signal) inside :func:`~suspension.comfort.wk_filter`, plotting (matplotlib) and the
widgets in their own modules. So ``suspension evaluate`` pays for what it uses.
"""

import importlib
import importlib.util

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

#: Every name is imported on first access (``module.__getattr__``) from the module that holds
#: it, so that ``import suspension`` itself costs nothing and ``python -m suspension`` reaches
#: :mod:`suspension.__main__` (which handles a Ctrl-C while the command line loads) at once.
_LAZY = {
    **dict.fromkeys(
        ("comfort_class", "weighted_rms", "wk_filter", "wk_magnitude"), "suspension.comfort"
    ),
    **dict.fromkeys(("batched_frequency_response", "rms_response"), "suspension.frequency"),
    "FullCar": "suspension.full_car",
    "HalfCar": "suspension.half_car",
    "objective_matrix": "suspension.objectives",
    "QuarterCar": "suspension.quarter_car",
    **dict.fromkeys(
        (
            "BumpRoad",
            "HarmonicRoad",
            "PotholeRoad",
            "ProfileRoad",
            "RandomRoad",
            "Road",
            "TwoTrackRandomRoad",
            "TwoTrackRoad",
            "agostinacchio_amplitudes",
            "agostinacchio_ratio",
            "iso8608_gd",
            "iso8608_psd",
            "iso8608_rms_height",
        ),
        "suspension.road",
    ),
    "SeatedHalfCar": "suspension.seated_car",
    "LinearVehicle": "suspension.vehicle",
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
    if not name.startswith("__") and importlib.util.find_spec(f"{__name__}.{name}") is not None:
        return importlib.import_module(f"{__name__}.{name}")  # suspension.road and the like
    raise AttributeError(f"module 'suspension' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
