"""The book's live panels, one builder per chapter panel (see :mod:`suspension.widgets`).

Each builder gathers the data its panel needs from the package's public API and returns a
:class:`~suspension.widgets.Panel`; the browser module does the rest.
"""

from __future__ import annotations

import numpy as np

from suspension import road as roads
from suspension.drawing import schematic_data
from suspension.widgets import (
    Panel,
    choice,
    comfort_scale_data,
    control,
    parameter_controls,
    periodic_road_data,
    road_data,
    vehicle_data,
    weighting_data,
)

__all__ = [
    "half_car_panel",
    "quarter_car_panel",
    "process_panel",
    "front_panel",
    "full_car_panel",
    "lookup_panel",
    "lookup_view",
    "road_panel",
]

HALF_CAR_RESPONSES = (
    ("body_acceleration", "body acceleration", "|z̈s / q1| (m/s² per m)"),
    ("travel_front", "travel front", "|Δ1 / q1| (m/m)"),
    ("travel_rear", "travel rear", "|Δ2 / q1| (m/m)"),
)


def _with_coordinates(description):
    """The vehicle data with one more output per coordinate (its displacement, m or rad) and
    per road input (its height, m), each named after it, for the animated schematic."""
    n, m = len(description["coordinates"]), len(description["inputs"])
    count = len(description["parameters"])
    coordinate_rows = np.eye(n).tolist()
    zeros_n = np.zeros((n + m, n)).tolist()
    extra = {
        "S0": coordinate_rows + np.zeros((m, n)).tolist(),
        "S1": zeros_n,
        "S2": zeros_n,
        "D": np.zeros((n, m)).tolist() + np.eye(m).tolist(),
    }
    out = dict(description)
    out["outputs"] = (
        list(description["outputs"])
        + list(description["coordinates"])
        + list(description["inputs"])
    )
    for key, rows in extra.items():
        out[key] = [list(row) for row in description[key]] + rows
        zeros = np.zeros((n + m, len(rows[0]))).tolist()
        out["d" + key] = [
            [list(row) for row in description["d" + key][p]] + zeros for p in range(count)
        ]
    return out


def _coordinate_outputs(description):
    """Hidden history outputs for every coordinate and road input (the schematic's motion)."""
    return [
        {"name": name, "title": name, "label": "", "scale": 1.0, "digits": 4, "hidden": True}
        for name in list(description["coordinates"]) + list(description["inputs"])
    ]


def _schematic(car, history, title, readout, speed=1.0):
    """The animated schematic of ``car`` moving with the history view at index ``history``."""
    return {
        "type": "schematic",
        "history": history,
        "title": title,
        "drawing": schematic_data(car),
        "readout": [
            {"name": name, "label": label, "scale": scale, "unit": unit, "digits": digits}
            for name, label, scale, unit, digits in readout
        ],
        "speed": float(speed),
    }


def _outputs(rows, scale=1.0, digits=3):
    return [
        {"name": name, "title": title, "label": label, "scale": scale, "digits": digits}
        for name, title, label in rows
    ]


def half_car_panel(car, frequencies, velocity, controls=None, spans=None) -> Panel:
    """Chapter 2: springs and dampers; natural frequencies and three frequency responses.

    Parameters
    ----------
    car : HalfCar
        The default car (drawn in grey).
    frequencies : array_like
        Frequencies of the response plots, Hz.
    velocity : float
        Speed, m/s (the rear tyre's delay is wheelbase / velocity).
    controls : list of dict, optional
        Sliders from :func:`~suspension.widgets.control`, named after HalfCar parameters;
        default one per design parameter of the car's declaration
        (:func:`~suspension.widgets.parameter_controls`: label, unit, span and value).
    spans : dict, optional
        ``{name: (low, high, step)}`` overriding declared spans of the default sliders.
    """
    if controls is None:
        controls = parameter_controls(car, spans=spans)
    names = [c["name"] for c in controls]
    spec = {
        "title": f"Springs and dampers at {velocity:g} m/s (grey: the default car)",
        "controls": controls,
        "vehicle": vehicle_data(car, names),
        "reference": {c["name"]: c["value"] for c in controls},
        "views": [
            {
                "type": "modes",
                "labels": ["bounce", "pitch", "wheel hop", "and"],
                # each mode named after the coordinate that carries most of its kinetic energy
                "names": {
                    "zs": "bounce",
                    "theta": "pitch",
                    "z1": "front wheel hop",
                    "z2": "rear wheel hop",
                },
                "digits": [2, 2, 1, 1],
                "damping": {"digits": 2},
                "schematic": schematic_data(car),
            },
            {
                "type": "response",
                "frequencies": np.asarray(frequencies, float).tolist(),
                "velocity": float(velocity),
                "outputs": _outputs(HALF_CAR_RESPONSES),
                "logx": False,
                "logy": True,
                "reference": True,
                "height": 180,
            },
        ],
    }
    return Panel(car, spec)


def quarter_car_panel(
    car,
    frequencies,
    bump,
    velocity,
    controls=None,
    duration=3.0,
    dt=0.002,
    period=200.0,
    from_rest=False,
) -> Panel:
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
    controls : list of dict, optional
        Sliders named after QuarterCar parameters; default ``ms, ks, cs`` from the car's
        declaration (:func:`~suspension.widgets.parameter_controls`).
    duration, dt : float
        The time axis of the bump response, s.
    from_rest : bool
        Show the response from rest instead: the car at rest at ``t = 0``, the bump itself
        under the tyre, by the exact discretization of ``simulate(method="exact")`` at ``dt``
        (js/from_rest.js).
    """
    if controls is None:
        controls = parameter_controls(car, ("ms", "ks", "cs"))
    names = [c["name"] for c in controls]
    samples = int(round(period / 0.005))
    vehicle = _with_coordinates(vehicle_data(car, names))
    spec = {
        "title": "Springs, dampers and mass (grey: the default car)",
        "controls": controls,
        "vehicle": vehicle,
        "reference": {c["name"]: c["value"] for c in controls},
        "roads": {"bump": periodic_road_data(bump, period, samples, max_wavenumber=10.0)},
        "views": [
            {
                "type": "modes",
                "labels": ["body", "wheel hop"],
                "names": {"zs": "body", "zu": "wheel hop"},
                "digits": [2, 1],
                "damping": {"digits": 2},
            },
            {
                "type": "response",
                "frequencies": np.asarray(frequencies, float).tolist(),
                "velocity": float(velocity),
                "outputs": _outputs([("body_displacement", "body transmissibility", "|zs / q|")]),
                "logx": True,
                "logy": True,
                "reference": True,
                "height": 200,
            },
            _schematic(
                car,
                3,
                f"The car over the bump at {velocity:g} m/s",
                [
                    ("zs", "body", 1000.0, "mm", 1),
                    ("zu", "wheel", 1000.0, "mm", 1),
                    ("q", "road", 1000.0, "mm", 1),
                ],
                speed=0.5,
            ),
            {
                "type": "history",
                "road": "bump",
                "velocity": float(velocity),
                "time": [0.0, float(dt), int(round(duration / dt)) + 1],
                "window": 0.0,
                "outputs": _outputs(
                    [
                        ("body_displacement", "body displacement over the bump", "mm"),
                        ("travel", "suspension travel over the bump", "mm"),
                    ],
                    scale=1000.0,
                )
                + _coordinate_outputs(vehicle),
                "height": 170,
            },
        ],
    }
    if from_rest:
        from suspension.widgets.run_panels import road_profile_data

        spec["roads"]["bump_profile"] = road_profile_data(bump)
        history = next(view for view in spec["views"] if view["type"] == "history")
        history["from_rest"] = {"road": "bump_profile"}
        for output in history["outputs"]:
            output["title"] += " (from rest)"
    return Panel(car, spec)


PROCESS_OUTPUTS = (
    ("body_acceleration", "J1 (m/s²)", 1.0, 3),
    ("travel_front", "J2 (mm)", 1000.0, 2),
    ("travel_rear", "J3 (mm)", 1000.0, 2),
)


def _objective_outputs():
    """The readouts of the paper's objectives and a_w, and the same outputs for the histories.

    Returns ``(outputs, weighted, history_outputs)``: the RMS table rows (J1, J2, J3), the
    Wk-weighted body acceleration row, and the rows of the time-history plots (unit labels).
    """
    outputs = [
        {
            "name": name,
            "label": label,
            "scale": scale,
            "digits": digits,
            "title": name.replace("_", " "),
        }
        for name, label, scale, digits in PROCESS_OUTPUTS
    ]
    weighted = {
        "name": "body_acceleration_wk",
        "base": "body_acceleration",
        "weighting": "wk",
        "label": "a_w (m/s²)",
        "scale": 1.0,
        "digits": 3,
    }
    history_outputs = [dict(o, label="m/s²" if o["scale"] == 1.0 else "mm") for o in outputs]
    return outputs, weighted, history_outputs


def process_panel(
    car,
    controls,
    road_length=100.0,
    seed=2017,
    duration=3.0,
    dt=0.0025,
    run_in=1.0,
    radius_of_gyration=0.9,
    classes="ABCDE",
    from_rest=False,
) -> Panel:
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
    from_rest : bool
        Show the histories from rest instead of the steady state: the car at rest at ``t = 0``,
        by the exact discretization of ``simulate(method="exact")`` at ``dt``, the Wk-weighted
        acceleration by the digital filter (:func:`suspension.comfort.wk_sos`); the run-in is
        shaded, and the table's window row is then the RMS of these histories after it, as
        ``simulate(...).rms(run_in)`` gives.
    """
    names = [c["name"] for c in controls if c["name"] not in ("speed", "roughness")]
    ties = {"ms": {"Iy": radius_of_gyration**2}} if "ms" in names else {}
    speed = {"control": "speed"}
    outputs, weighted, history_outputs = _objective_outputs()
    vehicle = _with_coordinates(vehicle_data(car, names, ties))
    spec = {
        "title": "Process this solution (grey: the default car on the same road)",
        "controls": controls,
        "vehicle": vehicle,
        "ties": ties,
        # the default car's parameters; road class and speed stay the panel's
        "reference": {c["name"]: c["value"] for c in controls if c["name"] in names},
        "roads": {
            letter: road_data(roads.RandomRoad(length=road_length, roughness=letter, seed=seed))
            for letter in classes
        },
        "weightings": {"wk": weighting_data()},
        "comfort_scale": comfort_scale_data(),
        "views": [
            _schematic(
                car,
                1,
                "The car on the road (front to the right)",
                [
                    ("zs", "body", 1000.0, "mm", 1),
                    ("theta", "pitch", 1000.0, "mrad", 2),
                    ("q1", "road at the front tyre", 1000.0, "mm", 1),
                ],
            ),
            {
                "type": "history",
                "road": {"control": "roughness"},
                "velocity": speed,
                "time": [0.0, float(dt), int(round(duration / dt))],
                "window": float(run_in),
                "outputs": history_outputs
                + [dict(weighted, hidden=True)]
                + _coordinate_outputs(vehicle),
                "height": 170,
            },
            {
                "type": "rms",
                "road": {"control": "roughness"},
                "velocity": speed,
                "outputs": outputs + [weighted],
                "caption": f"RMS values; the road is {road_length:g} m long (seed {seed})",
                "rows": [
                    {"label": "steady state (Parseval)", "source": "steady"},
                    {
                        "label": f"last {duration - run_in:g} s of the history",
                        "source": "window",
                        "view": 1,
                        "columns": [0, 1, 2, 3],
                    },
                ],
                "comfort": "body_acceleration_wk",
                "comfort_label": "ISO 2631-1 comfort",
                "comfort_source": "steady-state a_w, Annex C",
            },
        ],
    }
    if from_rest:
        from suspension.comfort import wk_sos

        history = next(view for view in spec["views"] if view["type"] == "history")
        history["from_rest"] = {"sections": {"wk": wk_sos(dt).tolist()}}
        # t = 0, dt, ..., duration, the samples of simulate(..., duration, dt)
        history["time"][2] = int(round(duration / dt)) + 1
        table = next(view for view in spec["views"] if "rows" in view)
        table["rows"][1]["label"] = f"last {duration - run_in:g} s from rest"
    return Panel(car, spec)


def front_panel(car, road, X, F, default_F, duration=3.0, dt=0.0025, note=None) -> Panel:
    """Chapter 7: explore a precomputed Pareto front; pick a design by slider or click.

    The front (designs ``X`` and objectives ``F``, as ``SuspensionProblem.optimize`` returns
    them) is computed by NSGA-II in Python at build time; the browser draws it -- its
    comfort-travel projection and a rotatable 3-D view of the three objectives (drag or arrow
    keys; a click, Page Up/Down or the slider picks a design, and all views follow) -- and for
    the chosen design its steady-state time histories on ``road`` and its RMS table by Parseval
    (which reproduces the row of ``F``) with the ISO 2631-1 comfort class.

    Parameters
    ----------
    car : HalfCar
        The car the front was computed for (its ``k3, k4, c1, c2`` are replaced by the designs).
    road : RandomRoad
        The road of the run (its class and speed).
    X, F : array_like, shapes (N, P) and (N, 3)
        Designs (a column per design parameter of the car, ``k3, k4, c1, c2``) and objectives
        (RMS body acceleration in m/s^2, RMS front and rear travel in m).
    default_F : array_like, shape (3,)
        The default car's objectives (the black star).
    note : str, optional
        What the static view leaves out, shown once.
    """
    X, F = np.asarray(X, float), np.asarray(F, float)
    order = np.argsort(F[:, 1], kind="stable")  # by front travel: the plot's x axis
    X, F = X[order], F[order]
    names = tuple(car.design_parameters)
    outputs, weighted, history_outputs = _objective_outputs()
    velocity = float(road.velocity)
    controls = [
        control(
            "solution",
            f"design on the front (0-{len(X) - 1}: least to most front travel)",
            0,
            len(X) - 1,
            1,
            int(np.argmin(F[:, 0])),
        )
    ]
    spec = {
        "title": f"Evaluate: the front on a class {road.roughness} road at {velocity:g} m/s "
        "(grey: the default car)",
        "note": note,
        "controls": controls,
        "vehicle": vehicle_data(car, names),
        "reference": {"solution": controls[0]["value"]},
        "reference_parameters": {name: float(getattr(car, name)) for name in names},
        "tables": {"solution": {name: X[:, j].tolist() for j, name in enumerate(names)}},
        "roads": {"run": road_data(road)},
        "weightings": {"wk": weighting_data()},
        "comfort_scale": comfort_scale_data(),
        "front": {"F": F.tolist()},
        "views": [
            {
                "type": "front",
                "control": "solution",
                "x": (1e3 * F[:, 1]).tolist(),
                "y": F[:, 0].tolist(),
                "default": [1e3 * default_F[1], default_F[0]],
                "title": "the front (click a design)",
                "xlabel": "RMS front travel (mm)",
                "ylabel": "RMS body acceleration (m/s²)",
                "legend": "Dots: the designs of the front, coloured by their RMS rear travel; red "
                "ring: the chosen one; star: the default car.",
                "colour": {
                    "values": (1e3 * F[:, 2]).tolist(),
                    "label": "RMS rear travel",
                    "unit": "mm",
                    "digits": 2,
                    "note": "The third objective: a design that looks dominated in this "
                    "projection (another has less front travel and less acceleration) has less "
                    "rear travel than that one -- a darker dot.",
                },
            },
            {
                "type": "front3d",
                "control": "solution",
                "title": "the front in 3-D",
                "points": np.column_stack([1e3 * F[:, 1], 1e3 * F[:, 2], F[:, 0]]).tolist(),
                "default": [1e3 * default_F[1], 1e3 * default_F[2], default_F[0]],
                "axes": ["RMS front travel", "RMS rear travel", "RMS body acceleration"],
                "units": ["mm", "mm", "m/s²"],
                "digits": [2, 2, 3],
                "azimuth": -0.6,
                "elevation": 0.45,
                "readout": "3-D view, chosen design",
                "legend": "Blue: the designs (paler: farther); red ring: the chosen one; star: "
                "the default car.",
                "keys": "Drag, or focus the plot and press the arrow keys, to rotate it; click a "
                "design, or press Page Up / Page Down, to choose it.",
            },
            {
                "type": "design",
                "label": "Chosen design",
                "parameters": [
                    {"name": name, "label": name, "unit": car.parameter(name).unit}
                    for name in names
                ],
            },
            {
                "type": "rms",
                "road": "run",
                "velocity": velocity,
                "outputs": outputs + [weighted],
                "caption": "RMS values of the chosen design (steady state, Parseval)",
                "rows": [{"label": "steady state", "source": "steady"}],
                "comfort": "body_acceleration_wk",
                "comfort_label": "ISO 2631-1 comfort",
                "comfort_source": "steady-state a_w, Annex C",
            },
            {
                "type": "history",
                "road": "run",
                "velocity": velocity,
                "time": [0.0, float(dt), int(round(duration / dt))],
                "window": 0.0,
                "outputs": history_outputs,
                "height": 170,
            },
        ],
    }
    return Panel(car, spec)


FULL_CAR_RMS = (
    ("body_acceleration", "bounce z̈s (m/s²)", 1.0, 3),
    ("pitch_acceleration", "pitch θ̈ (rad/s²)", 1.0, 3),
    ("roll_acceleration", "roll φ̈ (rad/s²)", 1.0, 3),
)
"""The full-car panel's RMS accelerations: (output, column label, scale, decimals)."""

FULL_CAR_MODES = {
    "zs": "bounce",
    "theta": "pitch",
    "phi": "roll",
    "z1l": "front wheel hop",
    "z1r": "front wheel hop",
    "z2l": "rear wheel hop",
    "z2r": "rear wheel hop",
}
"""Each mode named after the coordinate that carries most of its kinetic energy (the two
wheels of an axle hop at nearly one frequency, in and out of phase: named by axle)."""

FULL_CAR_ROADS = (
    ("isotropic", "isotropic (Dodds & Robson)"),
    ("independent", "independent tracks"),
    ("identical", "identical tracks"),
)
"""The coherence models a full-car panel offers (:data:`suspension.road.COHERENCES`)."""


def full_car_panel(car, road, controls=None, duration=3.0, dt=0.0025) -> Panel:
    """The full car on a two-track road: modes, RMS of bounce, pitch, roll and the four travels.

    The road is ``road`` (a :class:`~suspension.road.TwoTrackRandomRoad`) for each coherence
    model of :data:`FULL_CAR_ROADS`, exported with both tracks and their spectral matrix
    (:func:`~suspension.widgets.road_data`); the browser meets the car's inputs with the
    tracks its description names (``input_positions``) and takes the RMS by Parseval over the
    two partially coherent tracks, as :func:`~suspension.frequency.rms_response` does.

    Parameters
    ----------
    car : FullCar
        The default car (grey); its design parameters are the sliders by default.
    road : TwoTrackRandomRoad
        The road (its class, seed, track width and speed); the panel's choice sets its
        coherence.
    controls : list of dict, optional
        Sliders named after the car's parameters; default its declaration's
        (:func:`~suspension.widgets.parameter_controls`). A ``coherence`` choice is added.
    duration, dt : float
        The time axis of the steady-state histories, s.
    """
    if controls is None:
        controls = parameter_controls(car)
    names = [c["name"] for c in controls]
    labels = dict(FULL_CAR_ROADS)
    coherence = choice("coherence", "the two tracks", list(labels), road.coherence)
    velocity = float(road.velocity)
    travels = [
        {
            "name": name,
            "label": f"{name.removeprefix('travel_').replace('_', '-')} travel (mm)",
            "title": name.replace("_", " "),
            "scale": 1000.0,
            "digits": 2,
        }
        for name in car.travel_outputs
    ]
    accelerations = [
        {"name": name, "label": label, "title": name.replace("_", " "), "scale": s, "digits": d}
        for name, label, s, d in FULL_CAR_RMS
    ]
    spec = {
        "title": f"The full car on a class {road.roughness} road with two tracks at "
        f"{velocity:g} m/s (grey: the default car)",
        "controls": controls + [coherence],
        "vehicle": vehicle_data(car, names),
        "reference": {c["name"]: c["value"] for c in controls},
        "roads": {name: road_data(road.replace(coherence=name)) for name in labels},
        "views": [
            {
                "type": "modes",
                "labels": ["bounce", "roll", "pitch"] + ["wheel hop"] * 4,
                "names": FULL_CAR_MODES,
                "digits": [2, 2, 2, 1, 1, 1, 1],
                "damping": {"digits": 2},
            },
            {
                "type": "rms",
                "road": {"control": "coherence"},
                "velocity": velocity,
                "outputs": accelerations + travels,
                "caption": "RMS values (steady state, Parseval over the two tracks)",
                "rows": [{"label": "steady state", "source": "steady"}],
            },
            {
                "type": "history",
                "road": {"control": "coherence"},
                "velocity": velocity,
                "time": [0.0, float(dt), int(round(duration / dt))],
                "window": 0.0,
                "outputs": [
                    {
                        "name": "roll",
                        "title": "roll angle",
                        "label": "mrad",
                        "scale": 1000.0,
                        "digits": 2,
                    },
                    {
                        "name": "body_acceleration",
                        "title": "bounce acceleration",
                        "label": "m/s²",
                        "scale": 1.0,
                        "digits": 3,
                    },
                ],
                "height": 160,
            },
        ],
    }
    return Panel(car, spec)


def lookup_panel(title, controls, views, note=None) -> Panel:
    """A panel whose every control position was computed in Python (e.g. random samples).

    Parameters
    ----------
    title : str
    controls : list of dict
        Sliders from :func:`~suspension.widgets.control`; each position a view uses must be
        precomputed.
    views : list of dict
        From :func:`lookup_view`.
    note : str, optional
        Shown once (what the panel precomputed, or leaves out).
    """
    for view in views:
        if view["control"] is None:
            continue
        c = next(c for c in controls if c["name"] == view["control"])
        count = int(round((c["max"] - c["min"]) / c["step"])) + 1
        expected = [c["min"] + k * c["step"] for k in range(count)]
        if not np.allclose(view["positions"], expected, rtol=0, atol=1e-9 * c["step"]):
            raise ValueError(
                f"view {view['title']!r}: positions must be every position of "
                f"{c['name']!r}, {expected[0]:g} to {expected[-1]:g} by {c['step']:g}"
            )
        view["positions"] = expected
    spec = {"title": title, "note": note, "controls": controls, "views": views}
    return Panel(None, spec)


def lookup_view(
    key,
    title,
    xlabel,
    ylabel,
    control_name,
    positions,
    edges,
    densities,
    readouts,
    colour=None,
    markers=None,
    bounds=None,
    marker_label="the parents",
) -> dict:
    """A step plot (a histogram over ``edges``) looked up by the value of ``control_name``.

    ``densities[k]`` (one value per bin) and ``readouts[k]`` (``[(label, value, digits, unit),
    ...]``) belong to ``positions[k]``; ``control_name=None`` means one fixed curve. The y axis
    starts at 0. ``markers`` (x values, e.g. the parents) are drawn as dotted lines, and
    ``bounds`` ``(low, high)`` shades 5 % of the range beyond each bound in grey, as the
    chapter's static figure does.
    """
    edges = np.asarray(edges, float)
    series = []
    for density in densities:
        density = np.asarray(density, float)
        if density.shape != (edges.size - 1,):
            raise ValueError(
                f"view {title!r}: each density needs {edges.size - 1} bins, got {density.shape}"
            )
        series.append(np.append(density, density[-1]).tolist())
    return {
        "type": "lookup",
        "key": key,
        "title": title,
        "xlabel": xlabel,
        "ylabel": ylabel,
        "control": control_name,
        "positions": [float(p) for p in positions],
        "x": edges.tolist(),
        "series": series,
        "readouts": [[[str(a), float(b), int(c), str(d)] for a, b, c, d in r] for r in readouts],
        "colour": colour,
        "markers": [float(m) for m in (markers or [])],
        "bounds": None if bounds is None else [float(bounds[0]), float(bounds[1])],
        "marker_label": str(marker_label),
    }


def road_panel(road, classes, seeds, velocity_range=(5.0, 40.0, 1.0), note=None) -> Panel:
    """Chapter 3: "Show road": the profile of ``road`` for another class, seed and speed.

    The roads of every seed offered are exported as harmonics (of ``road``'s class); another
    class of the same seed has the same phases and amplitudes scaled by one factor, which is
    computed here from the package's roads (and checked to be one factor). The browser sums the
    harmonics over the road's length.

    Parameters
    ----------
    road : RandomRoad
        The base road (its class, length, wavelengths, step and speed are the defaults).
    classes : sequence of str
        ISO 8608 classes offered.
    seeds : sequence of int
        Seeds offered (one exported road each).
    velocity_range : (float, float, float)
        Speed slider: lowest, highest, step (m/s).
    """
    base = road_data(road)
    scale = {}
    for letter in classes:
        _, phasors = road.replace(roughness=letter).complex_amplitudes()
        _, reference = road.complex_amplitudes()
        ratios = phasors / reference
        if not np.allclose(ratios, ratios[0], rtol=1e-12, atol=0.0):
            raise ValueError(
                f"class {letter}: the road is not a scaled class {road.roughness} road"
            )
        scale[letter] = float(ratios[0].real)
    low, high, step = velocity_range
    count = int(round(road.length / road.step))
    spec = {
        "title": "Show road",
        "note": note,
        "controls": [
            choice("roughness", "class (ISO 8608)", classes, road.roughness),
            control("seed", "seed", min(seeds), max(seeds), 1, road.seed),
            control("velocity", "velocity (m/s)", low, high, step, road.velocity, unit="m/s"),
        ],
        "roads": {
            str(seed): base if seed == road.seed else road_data(road.replace(seed=seed))
            for seed in seeds
        },
        "views": [
            {
                "type": "profile",
                "road": {"control": "seed"},
                "velocity": {"control": "velocity"},
                "scale": scale,
                "scale_control": "roughness",
                "distance": [0.0, road.length / count, count],
            }
        ],
    }
    if list(seeds) != list(range(min(seeds), max(seeds) + 1)):
        raise ValueError(f"seeds must be consecutive integers, got {list(seeds)}")
    return Panel(None, spec)
