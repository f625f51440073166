"""Panels that *run* the package in the browser: NSGA-II (Chapters 6 and 7) and RK45 (Chapter 4).

The other panels (:mod:`suspension.widgets.panels`) recompute a design's responses when a slider
moves; these run whole algorithms when the reader presses **Run**, in the static book as in
JupyterLab:

* :func:`nsga2_panel` -- the paper's application: population, generations, road class, speed,
  travel limit and seed, a Run button, the front forming generation by generation beside the
  hypervolume, a Stop button, the finished front to explore and the run's results file (the
  format of ``suspension optimize``) to download;
* :func:`zdt_panel` -- the same NSGA-II on a ZDT problem, against the true front;
* :func:`rk_panel` -- one explicit Runge-Kutta integrator for the Butcher tableaus of Euler, RK4
  and Dormand-Prince, with the package's step control, against the exact solution
  (:func:`exact_response`).

What JavaScript computes (design section 6): the physics stays in Python, which exports the
vehicle's affine description, the road's wavenumbers and amplitudes of every class offered, the
state-space matrices and the Butcher tableaus as data. The browser does generic numerics on
them: the Parseval RMS of many designs (``js/evaluate.js``, built on panel.js's
``formMatrices``, ``solveComplex``, ``parsevalRms`` and ``sectionsGain``), NSGA-II
(``js/nsga2.js``: the package's ``nsga2`` written again, with numpy's random generator written
again in ``js/pcg64.js``, so that the same seed gives the same run -- the tests compare every
generation with Python's), and the Runge-Kutta loop (``js/rk.js``). A random road's phases come
from its seed in the browser exactly as ``RandomRoad`` draws them, so a seed the reader types
gives the road the command line gives.

A run goes in a Web Worker made from a blob (the page never freezes; Stop ends the worker); where
a worker cannot be made, it goes in slices of one generation between two frames.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import anywidget
import numpy as np
import traitlets

from suspension import integrate
from suspension.widgets import _read_vendored, choice, vehicle_data

__all__ = [
    "RunPanel",
    "library_source",
    "worker_source",
    "nsga2_panel",
    "zdt_panel",
    "rk_panel",
    "tableau_data",
    "road_profile_data",
    "exact_response",
    "standalone_html",
]

_HERE = Path(__file__).resolve().parent
_JS = _HERE / "js"
_UPLOT = _HERE / "vendor" / "uPlot.iife.min.js"
_UPLOT_CSS = _HERE / "vendor" / "uPlot.min.css"
#: Our modules, in the order they build on each other (all in one scope).
LIBRARY_FILES = ("pcg64.js", "nsga2.js", "evaluate.js", "rk.js", "runs.js")

_EXPORT = re.compile(
    r"^export\s+(default\b)?(?:\s*(?:async\s+)?(function|const|let|class)\s+(\w+))?", re.M
)


def _classic(source: str, name: str) -> tuple[str, list[str]]:
    """An ES module's text as a classic script: ``export`` dropped, ``export default ...;`` (one
    line) removed. Returns the text and the exported names."""
    names: list[str] = []
    lines = []
    for line in source.splitlines():
        match = _EXPORT.match(line)
        if match is None:
            lines.append(line)
            continue
        if match.group(1):  # export default
            if not line.rstrip().endswith(";"):
                raise ValueError(f"{name}: 'export default' must fit on one line: {line!r}")
            continue
        if match.group(3) is None:
            raise ValueError(f"{name}: cannot make a classic script of {line!r}")
        names.append(match.group(3))
        lines.append(line[len("export") :].lstrip())
    return "\n".join(lines) + "\n", names


def _library() -> tuple[str, list[str]]:
    # the panels' generic numerics (complex solves, Parseval, weighting gains, eigenvalues):
    # numerics.js, the first part of the panels' module, which touches no page
    panel, panel_names = _classic(
        (_HERE / "numerics.js").read_text(encoding="utf-8"), "numerics.js"
    )
    parts = [
        "// the panels' numerics.js, as the namespace PANEL\n"
        f"const PANEL = (() => {{\n{panel}\nreturn {{ {', '.join(panel_names)} }};\n}})();\n"
    ]
    names = ["PANEL"]
    for file_name in LIBRARY_FILES:
        text, exported = _classic((_JS / file_name).read_text(encoding="utf-8"), file_name)
        parts.append(f"// {file_name}\n{text}")
        names += exported
    return "\n".join(parts), names


def library_source() -> str:
    """The numerics of the run panels as one classic script: panel.js as the namespace
    ``PANEL`` (its exports), then pcg64.js, nsga2.js, evaluate.js, rk.js and runs.js, whose
    declarations become globals (of a worker, or of a test page)."""
    return _library()[0]


def worker_source() -> str:
    """The Web Worker that runs NSGA-II: :func:`library_source` and the message loop."""
    return library_source() + "\n" + (_JS / "worker.js").read_text(encoding="utf-8")


def _esm() -> str:
    """The run panels' ES module: uPlot, then the library (imported once from a blob, as a
    module, and the same text the worker runs), the chapter panels' drawing (plots.js: the
    theme and following the container's width, shared), then the drawing (run_panel.js)."""
    library, names = _library()
    worker = (_JS / "worker.js").read_text(encoding="utf-8")
    return (
        _read_vendored(_UPLOT)
        + f"\nconst LIBRARY_SOURCE = {json.dumps(library)};\n"
        + f"const WORKER_SOURCE = LIBRARY_SOURCE + {json.dumps(chr(10) + worker)};\n"
        + "const LIBRARY_URL = URL.createObjectURL(new Blob([LIBRARY_SOURCE + "
        + json.dumps(f"\nexport {{ {', '.join(names)} }};\n")
        + '], { type: "text/javascript" }));\n'
        + f"const {{ {', '.join(names)} }} = await import(LIBRARY_URL);\n"
        + "URL.revokeObjectURL(LIBRARY_URL);\n"
        + (_HERE / "plots.js").read_text(encoding="utf-8")
        + "\n"
        + (_JS / "run_panel.js").read_text(encoding="utf-8")
    )


def _css() -> str:
    # the chapter panels' look and light/dark colours (panel.css), then the run panels' layout
    return "\n".join(
        [
            _read_vendored(_UPLOT_CSS),
            (_HERE / "panel.css").read_text(encoding="utf-8"),
            (_JS / "run_panel.css").read_text(encoding="utf-8"),
        ]
    )


class RunPanel(anywidget.AnyWidget):
    """A panel that runs an algorithm in the browser (see the module notes).

    Attributes
    ----------
    spec : dict
        What the panel runs and shows: ``kind`` (``"nsga2"``, ``"zdt"`` or ``"rk"``), its
        controls and the exported data.
    settings : dict
        The controls' values by name, synced with the browser both ways.
    readout : dict
        What the browser computed: for a run, the generations finished, the front's size and
        hypervolume, its objectives ``F`` and designs ``X`` (rows) and the time taken; for the
        integrator, the steps taken and the largest error.
    """

    _esm = traitlets.Unicode(_esm()).tag(sync=True)
    _css = traitlets.Unicode(_css()).tag(sync=True)
    spec = traitlets.Dict().tag(sync=True)
    settings = traitlets.Dict().tag(sync=True)
    readout = traitlets.Dict().tag(sync=True)

    def __init__(self, spec: dict, **kwargs):
        settings = {c["name"]: c["value"] for c in spec["controls"]}
        super().__init__(spec=spec, settings=settings, **kwargs)

    @traitlets.validate("settings")
    def _check_settings(self, proposal):
        settings = dict(proposal["value"])
        controls = {c["name"]: c for c in self.spec["controls"]}
        unknown = sorted(set(settings) - set(controls))
        if unknown:
            raise ValueError(f"settings: {unknown} are not controls (controls: {sorted(controls)})")
        for name, value in settings.items():
            c = controls[name]
            if "options" in c:
                if value not in c["options"]:
                    raise ValueError(f"settings[{name!r}] = {value!r}: allowed are {c['options']}")
            elif not (isinstance(value, (int, float)) and c["min"] <= value <= c["max"]):
                raise ValueError(
                    f"settings[{name!r}] = {value!r}: allowed is a number in "
                    f"[{c['min']:g}, {c['max']:g}]"
                )
        missing = sorted(set(controls) - set(settings))
        if missing:
            raise ValueError(f"settings: missing {missing}")
        return settings


def _slider(name, label, low, high, step, value, unit="", digits=0, kind="range") -> dict:
    low, high, step = float(low), float(high), float(step)
    positions = (value - low) / step
    if not (low <= value <= high) or abs(positions - round(positions)) > 1e-9:
        raise ValueError(f"control {name!r}: {value!r} is not low + k step within [{low}, {high}]")
    return {
        "name": name,
        "label": label,
        "min": low,
        "max": high,
        "step": step,
        "value": value,
        "unit": unit,
        "digits": int(digits),
        "type": kind,
    }


def _number(name, label, low, high, value) -> dict:
    """A box to type a whole number in (a seed)."""
    return _slider(name, label, low, high, 1, int(value), kind="number")


# ---------------------------------------------------------------------------------------------
# Chapter 7: the paper's run


def _cli_settings(car, road) -> tuple[dict, dict]:
    """The settings ``suspension optimize`` records for this car and road (their defaults for
    the rest), and which of them are Python ints (the JSON of the run id needs the types)."""
    from suspension import cli

    arguments = [
        "optimize",
        "--length",
        repr(float(road.length)),
        "--step",
        repr(float(road.step)),
        "--min-wavelength",
        repr(float(road.min_wavelength)),
        "--max-wavelength",
        repr(float(road.max_wavelength)),
    ]
    for name in cli.CAR_PARAMETERS:
        arguments += [f"--{name}", repr(float(getattr(car, name)))]
    settings = cli._settings(cli._parser().parse_args(arguments))
    kinds = {
        key: "int" if isinstance(value, int) and not isinstance(value, bool) else "float"
        for key, value in settings.items()
    }
    return settings, kinds


OPERATORS = {
    "SBX + polynomial (Deb)": ("sbx", "polynomial"),
    "one-point + random reset (paper)": ("one_point", "random_reset"),
}
OBJECTIVE_LABELS = (
    ("body_acceleration", "RMS body acceleration", "m/s²", 1.0),
    ("travel_front", "RMS front travel", "mm", 1000.0),
    ("travel_rear", "RMS rear travel", "mm", 1000.0),
)


def nsga2_panel(
    car=None,
    road=None,
    *,
    pop_size: int = 100,
    generations: int = 100,
    seed: int = 2017,
    classes: str = "ABCDE",
    velocity_range=(5.0, 40.0, 1.0),
    pop_range=(20, 200, 10),
    generation_range=(10, 200, 10),
    travel_limits=(6.0, 8.0, 10.0, 12.0, 15.0),
    title: str = "Run NSGA-II: the paper's application",
    note: str | None = None,
) -> RunPanel:
    """Chapter 7: the paper's optimization, run in the browser.

    Parameters
    ----------
    car : HalfCar, optional
        The car (default ``HalfCar()``); NSGA-II tunes its ``k3, k4, c1, c2`` within
        :func:`suspension.problem.default_bounds`.
    road : RandomRoad, optional
        The road of the default settings (default class C at 20 m/s, seed 0); its length,
        step and wavelengths are kept, the class, speed and seed are controls.
    pop_size, generations, seed : int
        The defaults of the controls (the paper's 100 x 100; the book's seed).
    classes : str
        ISO 8608 classes offered (their amplitudes are exported).
    velocity_range, pop_range, generation_range : (low, high, step)
        The sliders' ranges.
    travel_limits : sequence of float
        The RMS travel limits offered, mm (besides none).
    """
    from suspension.half_car import HalfCar
    from suspension.objectives import PAPER_OBJECTIVES
    from suspension.problem import default_bounds
    from suspension.road import RandomRoad, iso8608_amplitudes

    car = HalfCar() if car is None else car
    road = RandomRoad(roughness="C", velocity=20.0, seed=0) if road is None else road
    if not isinstance(road, RandomRoad) or road.amplitude_formula != "iso8608":
        raise ValueError("road must be a RandomRoad with the ISO 8608 amplitudes")
    variables = tuple(car.design_parameters)
    bounds = default_bounds(car, variables)
    wavenumbers = np.asarray(road.wavenumbers)
    amplitudes = {
        letter: iso8608_amplitudes(wavenumbers, road.delta_n, letter).tolist() for letter in classes
    }
    # the exported amplitudes of the road's class and its phases are the road's own
    own = road.replace(roughness=str(road.roughness))
    assert np.array_equal(amplitudes[str(road.roughness)], own.amplitudes)
    settings, kinds = _cli_settings(car, road)
    low, high, step = velocity_range
    controls = [
        _slider("pop_size", "population", *pop_range, pop_size),
        _slider("generations", "generations", *generation_range, generations),
        choice("roughness", "road class (ISO 8608)", list(classes), str(road.roughness)),
        _slider("velocity", "speed (m/s)", low, high, step, float(road.velocity), unit="m/s"),
        choice(
            "travel_limit",
            "RMS travel limit (mm)",
            ["none"] + [f"{limit:g}" for limit in travel_limits],
            "none",
        ),
        _number("seed", "seed of NSGA-II", 0, 2**31 - 1, seed),
        _number("road_seed", "seed of the road", 0, 2**31 - 1, int(road.seed)),
        choice("operators", "operators", list(OPERATORS), next(iter(OPERATORS))),
    ]
    spec = {
        "kind": "nsga2",
        "title": title,
        "note": note,
        "controls": controls,
        "operators": {label: list(pair) for label, pair in OPERATORS.items()},
        "vehicle": vehicle_data(car, variables),
        "variables": list(variables),
        "variable_units": [car.parameter_units()[name] for name in variables],
        "bounds": bounds.tolist(),
        "objectives": [
            {"name": name, "label": label, "unit": unit, "scale": scale}
            for (name, label, unit, scale), expected in zip(OBJECTIVE_LABELS, PAPER_OBJECTIVES)
            if name == expected
        ],
        "road": {
            "wavenumbers": wavenumbers.tolist(),
            "amplitudes": amplitudes,
            "length": float(road.length),
        },
        "hypervolume_reference": [2.0, 2.0, 2.0],
        "cli": {"settings": settings, "kinds": kinds},
    }
    return RunPanel(spec)


# ---------------------------------------------------------------------------------------------
# Chapter 6: NSGA-II on a ZDT problem


def zdt_panel(
    problems=("ZDT1", "ZDT2", "ZDT3"),
    *,
    n_var: int = 30,
    pop_size: int = 100,
    generations: int = 100,
    seed: int = 1,
    reference=(1.1, 1.1),
    title: str = "Run NSGA-II on a ZDT problem",
    note: str | None = None,
) -> RunPanel:
    """Chapter 6: the package's NSGA-II on ZDT1, ZDT2 or ZDT3, in the browser.

    The objectives are the package's formulas (:mod:`suspension.zdt`); the true fronts and
    their hypervolumes (from ``reference``) are exported.
    """
    from suspension import zdt
    from suspension.multiobjective import hypervolume

    fronts = {}
    for name in problems:
        problem = getattr(zdt, name)(n_var=n_var)
        front = problem.pareto_front(400)
        fronts[name] = {
            "points": front.tolist(),
            "hypervolume": hypervolume(front, reference),
            "bounds": problem.bounds.tolist(),
        }
    controls = [
        choice("problem", "problem", list(problems), problems[0]),
        _slider("pop_size", "population", 20, 200, 10, pop_size),
        _slider("generations", "generations", 10, 300, 10, generations),
        _number("seed", "seed", 0, 2**31 - 1, seed),
        choice("operators", "operators", list(OPERATORS), next(iter(OPERATORS))),
    ]
    spec = {
        "kind": "zdt",
        "title": title,
        "note": note,
        "controls": controls,
        "operators": {label: list(pair) for label, pair in OPERATORS.items()},
        "problems": fronts,
        "n_var": int(n_var),
        "hypervolume_reference": [float(x) for x in reference],
    }
    return RunPanel(spec)


# ---------------------------------------------------------------------------------------------
# Chapter 4: one Runge-Kutta loop for every tableau


def tableau_data(tableau: integrate.ButcherTableau) -> dict:
    """A Butcher tableau as plain lists (what the browser's integrator runs)."""

    def rows(value):
        return None if value is None else np.asarray(value, dtype=float).tolist()

    return {
        "name": tableau.name,
        "C": rows(tableau.C),
        "A": rows(tableau.A),
        "B": rows(tableau.B),
        "order": int(tableau.order),
        "E": rows(tableau.E),
        "error_order": None if tableau.error_order is None else int(tableau.error_order),
        "P": rows(tableau.P),
        "fsal": bool(tableau.fsal),
    }


def road_profile_data(road) -> dict | None:
    """A road as harmonics ``h(x) = sum A_i cos(2 pi n_i (x - origin) + phi_i)`` on a stretch
    (js/rk.js, js/from_rest.js): a BumpRoad is its constant term and one harmonic on its
    length; a RandomRoad or HarmonicRoad its harmonics everywhere; None is no road."""
    from suspension.road import BumpRoad

    if road is None:
        return None
    if isinstance(road, BumpRoad):
        half = 0.5 * road.peak
        return {
            "wavenumbers": [0.0, 1.0 / road.length],
            "amplitudes": [half, -half],
            "phases": [0.0, 0.0],
            "origin": float(road.start),
            "from": float(road.start),
            "to": float(road.start + road.length),
        }
    harmonics = road.harmonics
    return {
        "wavenumbers": np.asarray(harmonics.wavenumbers).tolist(),
        "amplitudes": np.asarray(harmonics.amplitudes).tolist(),
        "phases": np.asarray(harmonics.phases).tolist(),
        "origin": 0.0,
        "from": None,
        "to": None,
    }


def exact_response(system, road, velocity, wheelbase, x0, t) -> np.ndarray:
    """The exact solution of the half-car's ``x' = A x + B q(t)`` from ``x0`` at times ``t``.

    With the eigenvalues and eigenvectors of ``A``, ``e^{A t} = V e^{Lambda t} V^-1``; an input
    that is a sum of harmonics (a road met at ``velocity``, the rear tyre ``wheelbase /
    velocity`` later) has the particular solution ``Re sum_i (j w_i I - A)^-1 B Q_i e^{j w_i t}``
    and a constant input ``-A^-1 B q``, so ``x(t) = x_p(t) + e^{A (t - s)} (x(s) - x_p(s))`` on
    every stretch ``[s, ...)`` where the input keeps one form. A BumpRoad is such a form (its
    constant and one harmonic) while a tyre is on it, nothing before and after: the stretches end
    where a tyre meets an edge. No time step, so exact to round-off (about 1e-13 here).

    Parameters
    ----------
    system : StateSpace
        ``A`` (n, n), ``B`` (n, 2): the front and the rear road height.
    road : BumpRoad, RandomRoad, HarmonicRoad or None
        None is the free vibration.
    velocity, wheelbase : float
        m/s and m.
    x0 : array_like, shape (n,)
    t : array_like, shape (m,)
        Increasing times, s, from 0.

    Returns
    -------
    ndarray, shape (m, n)
    """
    from suspension.road import BumpRoad

    A, B = np.asarray(system.A, float), np.asarray(system.B, float)
    t = np.asarray(t, float)
    eigenvalues, V = np.linalg.eig(A)
    V_inverse = np.linalg.inv(V)

    def free(start, times, x_start):
        growth = np.exp(np.outer(times - start, eigenvalues))  # (m, n)
        return ((V[None] * growth[:, None, :]) @ (V_inverse @ x_start)).real

    delays = np.array([0.0, wheelbase / velocity])
    x_start = np.asarray(x0, float)
    if road is None:
        return free(0.0, t, x_start)
    identity = np.eye(A.shape[0])
    if not isinstance(road, BumpRoad):
        wavenumbers, phasors = road.complex_amplitudes()
        omega = 2.0 * np.pi * wavenumbers * velocity
        Q = np.exp(-1j * np.outer(omega, delays))  # (H, 2): the tyres' phasors
        matrices = 1j * omega[:, None, None] * identity - A  # (H, n, n)
        X = np.linalg.solve(matrices, B @ Q[:, :, None])[..., 0]  # (H, n)
        X *= phasors[:, None]  # the particular solution's harmonics

        def particular(times):
            return (np.exp(1j * np.outer(times, omega)) @ X).real

        return particular(t) + free(0.0, t, x_start - particular(np.zeros(1))[0])
    # the bump: under tyre k from on_k to on_k + length / velocity
    on = road.start / velocity + delays
    off = on + road.length / velocity
    Omega = 2.0 * np.pi * velocity / road.length
    half = 0.5 * road.peak
    steady = -np.linalg.solve(A, B)  # (n, 2): the response to a constant height, per tyre
    waves = np.linalg.solve(1j * Omega * identity - A, B.astype(complex))  # (n, 2)

    def particular(times, active):
        out = np.zeros((times.size, A.shape[0]))
        for k in np.flatnonzero(active):
            out += half * steady[:, k]
            out -= half * (np.exp(1j * Omega * (times - on[k]))[:, None] * waves[:, k]).real
        return out

    edges = np.unique(np.concatenate([[0.0], on, off, [max(t[-1], 0.0)]]))
    out = np.empty((t.size, A.shape[0]))
    for start, end in zip(edges[:-1], edges[1:]):
        middle = 0.5 * (start + end)
        active = (on <= middle) & (middle < off)
        inside = (t >= start) & ((t < end) | (end == edges[-1]))
        times = np.concatenate([t[inside], [end]])
        x_p = particular(times, active)
        x_p_start = particular(np.array([start]), active)[0]
        x = x_p + free(start, times, x_start - x_p_start)
        out[inside] = x[:-1]
        x_start = x[-1]
    return out


RK_METHODS = {
    "Euler (fixed step)": "euler",
    "RK4 (fixed step)": "rk4",
    "Dormand–Prince 5(4) (adaptive)": "dopri5",
}


def rk_panel(
    car=None,
    roads=None,
    *,
    duration: float = 1.5,
    sample: float = 0.001,
    x0=(0.05, 0.02, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    title: str = "One Runge–Kutta loop for every tableau",
    note: str | None = None,
) -> RunPanel:
    """Chapter 4: Euler, RK4 and adaptive Dormand-Prince on the half-car, in the browser.

    Parameters
    ----------
    car : HalfCar, optional
        The car (default ``HalfCar()``); its state-space matrices are exported.
    roads : dict, optional
        ``{label: (road, velocity, max_step)}``; a road of None is the free vibration from
        ``x0``, any other starts from rest. Default: the free vibration, the bump of the
        chapter (5 cm, 1 m, 2 m ahead, at 10 m/s, max_step 10 ms) and a class C road at
        20 m/s (seed 1).
    duration, sample : float
        The time of a run and of the exact solution's samples, s.
    """
    from suspension.half_car import HalfCar
    from suspension.road import BumpRoad, RandomRoad

    car = HalfCar() if car is None else car
    if roads is None:
        roads = {
            "free vibration (body 5 cm up)": (None, 10.0, None),
            "bump at 10 m/s": (BumpRoad(peak=0.05, length=1.0, start=2.0), 10.0, 0.01),
            "class C road at 20 m/s": (
                RandomRoad(roughness="C", velocity=20.0, seed=1),
                20.0,
                None,
            ),
        }
    system = car.state_space()
    count = int(round(duration / sample)) + 1
    t_eval = np.arange(count) * sample
    exported = {}
    for label, (road, velocity, max_step) in roads.items():
        start = np.asarray(x0, dtype=float) if road is None else np.zeros(len(system.states))
        reference = exact_response(system, road, velocity, car.wheelbase, start, t_eval)
        exported[label] = {
            "road": road_profile_data(road),
            "velocity": float(velocity),
            "x0": start.tolist(),
            "max_step": None if max_step is None else float(max_step),
            "reference": reference[:, 0].tolist(),
        }
    tableaus = {
        name: tableau_data(tableau)
        for name, tableau in (
            ("euler", integrate.EULER),
            ("rk4", integrate.RK4),
            ("dopri5", integrate.DORMAND_PRINCE),
        )
    }
    controls = [
        choice("method", "method", list(RK_METHODS), "Dormand–Prince 5(4) (adaptive)"),
        choice("road", "road", list(roads), list(roads)[1]),
        choice(
            "rtol",
            "rtol",
            ["1e-3", "1e-4", "1e-5", "1e-6", "1e-7", "1e-8", "1e-9", "1e-10"],
            "1e-6",
        ),
        choice("atol", "atol", ["1e-6", "1e-7", "1e-8", "1e-9", "1e-10", "1e-11", "1e-12"], "1e-9"),
        choice("step", "fixed step h (ms)", ["0.1", "0.2", "0.5", "1", "2", "5", "10"], "1"),
    ]
    spec = {
        "kind": "rk",
        "title": title,
        "note": note,
        "controls": controls,
        "methods": RK_METHODS,
        "tableaus": tableaus,
        "A": system.A.tolist(),
        "B": system.B.tolist(),
        "input_offsets": [0.0, float(car.wheelbase)],
        "states": list(system.states),
        "time": [0.0, float(sample), count],
        "roads": exported,
    }
    return RunPanel(spec)


_STANDALONE_MODEL = """
// A stand-in for the widget's model (what anywidget passes to render): the traits, synced
// to nothing; window.suspensionModels lists them for the tests.
function standaloneModel(state) {
  const listeners = {};
  const model = {
    get: (key) => state[key],
    set: (key, value) => {
      state[key] = value;
      (listeners["change:" + key] || []).forEach((f) => f());
    },
    save_changes: () => {},
    on: (event, f) => { (listeners[event] = listeners[event] || []).push(f); },
    off: (event, f) => { listeners[event] = (listeners[event] || []).filter((g) => g !== f); },
    state,
  };
  (window.suspensionModels = window.suspensionModels || []).push(model);
  return model;
}
for (const holder of document.querySelectorAll("[data-suspension-run-panel]")) {
  const state = JSON.parse(holder.querySelector("script").textContent);
  const el = document.createElement("div");
  holder.appendChild(el);
  await render({ model: standaloneModel(state), el });
}
document.body.dataset.ready = "true";
"""


def standalone_html(*panels: RunPanel) -> str:
    """A page that shows run panels without Jupyter (for the tests, the benchmark and a quick
    look from file://): their module inline, a stand-in for the model, nothing loaded."""
    holders = "\n".join(
        '<div data-suspension-run-panel><script type="application/json">'
        + json.dumps({"spec": panel.spec, "settings": panel.settings, "readout": {}}).replace(
            "</", "<\\/"
        )
        + "</script></div>"
        for panel in panels
    )
    esm = panels[0]._esm.replace("</script", "<\\/script")
    return (
        "<!doctype html>\n<html><head><meta charset='utf-8'><title>run panels</title>"
        f"<style>{panels[0]._css}</style></head><body>\n{holders}\n"
        f'<script type="module">\n{esm}\n{_STANDALONE_MODEL}\n</script>\n</body></html>\n'
    )
