"""The book's live panels, one builder per chapter panel (see :mod:`suspension.widgets`).

Each builder gathers the data its panel needs from the package's public API and returns a
:class:`~suspension.widgets.Panel`; the browser module does the rest.
"""

from __future__ import annotations

import numpy as np

from suspension import road as roads
from suspension.widgets import (
    Panel,
    choice,
    comfort_scale_data,
    control,
    periodic_road_data,
    road_data,
    vehicle_data,
    weighting_data,
)

__all__ = ["half_car_panel", "quarter_car_panel", "process_panel"]

HALF_CAR_RESPONSES = (
    ("body_acceleration", "body acceleration", "|z̈s / q1| (m/s² per m)"),
    ("travel_front", "travel front", "|Δ1 / q1| (m/m)"),
    ("travel_rear", "travel rear", "|Δ2 / q1| (m/m)"),
)


def _outputs(rows, scale=1.0, digits=3):
    return [{"name": name, "title": title, "label": label, "scale": scale, "digits": digits}
            for name, title, label in rows]


def half_car_panel(car, frequencies, velocity, controls) -> Panel:
    """Chapter 2: springs and dampers; natural frequencies and three frequency responses.

    Parameters
    ----------
    car : HalfCar
        The default car (drawn in grey).
    frequencies : array_like
        Frequencies of the response plots, Hz.
    velocity : float
        Speed, m/s (the rear tyre's delay is wheelbase / velocity).
    controls : list of dict
        Sliders from :func:`~suspension.widgets.control`, named after HalfCar parameters.
    """
    names = [c["name"] for c in controls]
    spec = {
        "title": f"Springs and dampers at {velocity:g} m/s (grey: the default car)",
        "controls": controls,
        "vehicle": vehicle_data(car, names),
        "reference": {c["name"]: c["value"] for c in controls},
        "views": [
            {"type": "modes", "labels": ["bounce", "pitch", "wheel hop", "and"],
             "digits": [2, 2, 1, 1]},
            {"type": "response", "frequencies": np.asarray(frequencies, float).tolist(),
             "velocity": float(velocity), "outputs": _outputs(HALF_CAR_RESPONSES),
             "logx": False, "logy": True, "reference": True, "height": 180},
        ],
    }
    return Panel(car, spec)


def quarter_car_panel(car, frequencies, bump, velocity, controls, duration=3.0, dt=0.002,
                      period=200.0) -> Panel:
    """Chapter 1: body mass, spring and damper; transmissibility and the bump response.

    The bump response is the steady state of the bump repeated every ``period`` metres (its
    Fourier series, up to 10 cycles/m), which is the response from rest once the car has settled
    between two bumps: ``period / velocity`` seconds of decay.

    Parameters
    ----------
    car : QuarterCar
        The default car (drawn in grey).
    frequencies : array_like
        Frequencies of the transmissibility plot, Hz.
    bump : BumpRoad
        The bump (starting at x = 0).
    velocity : float
        Speed over the bump, m/s.
    controls : list of dict
        Sliders named after QuarterCar parameters.
    duration, dt : float
        The time axis of the bump response, s.
    """
    names = [c["name"] for c in controls]
    samples = int(round(period / 0.005))
    spec = {
        "title": "Springs, dampers and mass (grey: the default car)",
        "controls": controls,
        "vehicle": vehicle_data(car, names),
        "reference": {c["name"]: c["value"] for c in controls},
        "roads": {"bump": periodic_road_data(bump, period, samples, max_wavenumber=10.0)},
        "views": [
            {"type": "modes", "labels": ["body", "wheel hop"], "digits": [2, 1]},
            {"type": "response", "frequencies": np.asarray(frequencies, float).tolist(),
             "velocity": float(velocity),
             "outputs": _outputs([("body_displacement", "body transmissibility",
                                   "|zs / q|")]),
             "logx": True, "logy": True, "reference": True, "height": 200},
            {"type": "history", "road": "bump", "velocity": float(velocity),
             "time": [0.0, float(dt), int(round(duration / dt)) + 1], "window": 0.0,
             "outputs": _outputs([("body_displacement", "body displacement over the bump", "mm"),
                                  ("travel", "suspension travel over the bump", "mm")],
                                 scale=1000.0),
             "height": 150},
        ],
    }
    return Panel(car, spec)


PROCESS_OUTPUTS = (
    ("body_acceleration", "J1 (m/s²)", 1.0, 3),
    ("travel_front", "J2 (mm)", 1000.0, 2),
    ("travel_rear", "J3 (mm)", 1000.0, 2),
)


def process_panel(car, controls, road_length=100.0, seed=2017, duration=3.0, dt=0.0025,
                  run_in=1.0, radius_of_gyration=0.9, classes="ABCDE") -> Panel:
    """Chapter 5: "Process this solution": time histories, RMS table and comfort class.

    The roads (one per ISO 8608 class offered, the same seed) are exported as harmonics; the
    browser meets them at the panel's speed, synthesizes the steady-state time histories and
    takes the RMS over the histories after ``run_in`` and, exactly, by Parseval; the comfort
    class is that of the steady-state Wk-weighted RMS (ISO 2631-1 Annex C).

    Parameters
    ----------
    car : HalfCar
        The default car; its pitch inertia follows the body mass, ``Iy = ms r^2``.
    controls : list of dict
        Sliders for HalfCar parameters, a ``speed`` slider (m/s) and a ``roughness`` choice.
    """
    names = [c["name"] for c in controls if c["name"] not in ("speed", "roughness")]
    ties = {"ms": {"Iy": radius_of_gyration**2}} if "ms" in names else {}
    speed = {"control": "speed"}
    outputs = [{"name": name, "label": label, "scale": scale, "digits": digits,
                "title": name.replace("_", " ")}
               for name, label, scale, digits in PROCESS_OUTPUTS]
    weighted = {"name": "body_acceleration_wk", "base": "body_acceleration", "weighting": "wk",
                "label": "a_w (m/s²)", "scale": 1.0, "digits": 3}
    history_outputs = [dict(o, label=o["label"].split(" ", 1)[1].strip("()"),
                            title=o["title"]) for o in outputs]
    history_outputs[0]["label"] = "m/s²"
    spec = {
        "title": "Process this solution",
        "controls": controls,
        "vehicle": vehicle_data(car, names, ties),
        "ties": ties,
        "roads": {letter: road_data(roads.RandomRoad(length=road_length, roughness=letter,
                                                     seed=seed))
                  for letter in classes},
        "weightings": {"wk": weighting_data()},
        "comfort_scale": comfort_scale_data(),
        "views": [
            {"type": "history", "road": {"control": "roughness"}, "velocity": speed,
             "time": [0.0, float(dt), int(round(duration / dt))], "window": float(run_in),
             "outputs": history_outputs + [dict(weighted, hidden=True)], "height": 150},
            {"type": "rms", "road": {"control": "roughness"}, "velocity": speed,
             "outputs": outputs + [weighted],
             "caption": f"RMS values; the road is {road_length:g} m long (seed {seed})",
             "rows": [{"label": "steady state (Parseval)", "source": "steady"},
                      {"label": f"last {duration - run_in:g} s of the history",
                       "source": "window", "view": 0, "columns": [0, 1, 2, 3]}],
             "comfort": "body_acceleration_wk", "comfort_label": "ISO 2631-1 comfort",
             "comfort_source": "steady-state a_w, Annex C"},
        ],
    }
    return Panel(car, spec)

