"""Ride-comfort objectives: a batch of designs to the matrix the optimizer minimizes.

The paper's three objectives (Florea & Cofaru 2017) are the RMS vertical body acceleration at the
centre of gravity (m/s^2) and the RMS front and rear suspension travel (m), all minimized. Optional
objectives: the RMS dynamic tyre loads (N, road holding) and the ISO 2631-1 Wk-weighted RMS body
acceleration (m/s^2).

Two ways to compute them:

``"frequency"`` (default)
    Exact steady-state RMS over the road's period, each road harmonic through the car's
    frequency response (:func:`suspension.frequency.rms_response`), all designs at once.
``"exact"``, ``"rk45"``, ``"scipy"``
    A time-domain run from rest over ``duration`` seconds (:func:`suspension.simulation.simulate`),
    RMS over the samples after ``start`` seconds. ``"exact"`` runs all designs together.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from suspension.comfort import max_dt, wk_outputs
from suspension.frequency import rms_response
from suspension.vehicle import as_vehicle

PAPER_OBJECTIVES = ("body_acceleration", "travel_front", "travel_rear")
"""The paper's objectives: RMS body acceleration (m/s^2), RMS front and rear travel (m)."""

OPTIONAL_OBJECTIVES = ("tyre_force_front", "tyre_force_rear", "body_acceleration_wk")
"""Further objectives of a half-car: RMS dynamic tyre loads (N) and Wk-weighted body
acceleration (m/s^2). Any output of the vehicle, and the Wk-weighted version ``name_wk`` of each
of its comfort outputs, is an objective (:func:`available_objectives`)."""

OBJECTIVES = PAPER_OBJECTIVES + OPTIONAL_OBJECTIVES
"""The half-car's usual objectives (the command line offers these)."""

METHODS = ("frequency", "exact", "rk45", "scipy")

WK_WEIGHTING = wk_outputs(("body_acceleration",))
"""The ISO 2631-1 Wk weighting of the body acceleration, as the ``weighting`` option of
:func:`~suspension.frequency.rms_response` and :func:`~suspension.simulation.simulate`."""


def __getattr__(name: str):
    # ``UNITS``, the SI unit of each of the default car's usual objectives, is computed on
    # first use from the registry's default vehicle (this module imports no particular car).
    if name == "UNITS":
        from suspension.registry import default_car

        units = default_car().vehicle().unit_of
        return {objective: units[objective] for objective in OBJECTIVES}
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def available_objectives(vehicle) -> dict[str, str]:
    """Every objective a vehicle offers, with its SI unit: its outputs and the weighted forms of
    its comfort outputs (``_wk``, ``_wf``: every vertical weighting of the registry).

    Parameters
    ----------
    vehicle : LinearVehicle
        A description (``car.vehicle()``).
    """
    return vehicle.unit_of


def default_objectives(car) -> tuple[str, ...]:
    """What an optimization of ``car`` minimizes unless told otherwise: its declaration."""
    names = tuple(getattr(car, "default_objectives", ()))
    if not names:
        raise ValueError(
            f"objectives must be given for a {type(car).__name__}: it declares no "
            "default_objectives"
        )
    return names


def check_objectives(objectives: Sequence[str], available: Sequence[str] = OBJECTIVES):
    """Validate objective names against ``available``; ``ValueError`` lists the allowed ones."""
    if isinstance(objectives, str):
        objectives = (objectives,)
    names = tuple(objectives)
    allowed = list(available)
    if not names:
        raise ValueError(f"objectives must name at least one of {allowed}")
    for name in names:
        if name not in allowed:
            raise ValueError(f"objectives must be chosen from {allowed}, got {name!r}")
    if len(set(names)) != len(names):
        raise ValueError(f"objectives must not repeat a name, got {list(names)}")
    return names


def objective_matrix(
    designs,
    car=None,
    road=None,
    velocity: float | None = None,
    objectives: Sequence[str] | None = None,
    method: str = "frequency",
    duration: float = 10.0,
    dt: float = 0.005,
    start: float = 0.0,
    parameters: Sequence[str] | None = None,
) -> np.ndarray:
    """Objective values of a batch of designs of a car, one row per design.

    Parameters
    ----------
    designs : array_like, shape (N, P)
        One row of ``parameters`` values per design; by default ``(k3, k4, c1, c2)``: front
        and rear spring (N/m), front and rear damper (N s/m).
    car : vehicle model, optional
        The vehicle whose other parameters are kept (default: the registry's default vehicle,
        ``HalfCar()``); any model (``QuarterCar``, ``HalfCar``, ``SeatedHalfCar``, ...).
    road : HarmonicRoad or RandomRoad
        The road (required).
    velocity : float, optional
        Speed, m/s; default the road's own.
    objectives : sequence of str, optional
        Outputs of the car or Wk-weighted comfort outputs (``body_acceleration_wk``, ...; see
        :func:`available_objectives`); default the car's ``default_objectives`` (the paper's
        three for a half-car).
    method : {"frequency", "exact", "rk45", "scipy"}
        Frequency-domain steady state (default) or a time-domain run (see the module notes).
    duration, dt, start : float
        Time-domain methods only: length of the run (s), output step (s), and the time (s)
        after which the RMS is taken.
    parameters : sequence of str, optional
        Names of the columns of ``designs``: any parameters of the car (default its
        ``design_parameters``).

    Returns
    -------
    ndarray, shape (N, n_objectives)
        Column ``j`` holds objective ``objectives[j]`` in its SI unit.

    Raises
    ------
    ValueError
        For bad input, and when an objective is not finite (a design whose responses overflow,
        e.g. springs of 1e300 N/m), naming the row.
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {list(METHODS)}, got {method!r}")
    if road is None:
        raise ValueError("road is required: a HarmonicRoad or RandomRoad to drive over")
    if car is None:
        from suspension.registry import default_car

        car = default_car()
    vehicle = as_vehicle(car, designs, parameters)
    if objectives is None:
        objectives = default_objectives(car)
    weighted = vehicle.weighted_outputs
    names = check_objectives(objectives, available_objectives(vehicle))
    weighting = {name: weighted[name] for name in names if name in weighted}
    if method == "frequency":
        with np.errstate(over="ignore", invalid="ignore"):  # non-finite rows refused below
            rms = rms_response(vehicle, road, velocity, outputs=names, weighting=weighting)
    else:
        limit = min((max_dt(w) for _, w in weighting.values()), default=np.inf)
        if not dt < limit:
            raise ValueError(
                f"dt must be below {limit!r} s for the weighted objectives "
                f"{[name for name in weighting]}, got {dt!r}"
            )
        # Imported here: the time domain needs scipy.integrate, the frequency domain does not.
        from suspension.simulation import simulate

        result = simulate(
            vehicle, road, velocity, duration, dt, method=method, outputs=names, weighting=weighting
        )
        rms = result.rms(start)
    matrix = np.column_stack([np.atleast_1d(rms[name]) for name in names])
    bad = np.flatnonzero(~np.all(np.isfinite(matrix), axis=1))
    if bad.size:
        raise ValueError(
            f"the objectives of design row {int(bad[0])} (and {bad.size - 1} more) are not "
            f"finite ({matrix[bad[0]].tolist()}): its parameters are outside what the model "
            "can compute in floating point"
        )
    return matrix
