"""Live panels for the course-book: anywidget widgets that compute in the browser.

Each panel is a :class:`Panel`, an ``anywidget.AnyWidget`` whose front end is one ES module
shipped with the package, joined from its parts (:data:`_MODULES`: ``numerics.js``,
``compute.js``, ``plots.js``, ``schematic.js`` and the entry point ``panel.js``). Python
exports the physics as data -- the vehicle's matrices and their derivatives in the design
parameters (:func:`suspension.vehicle.affine_description`), the road's complex harmonics, the
ISO 2631-1 weighting's analog sections, the comfort scale, the schematic drawing
(:func:`suspension.drawing.schematic_data`) -- and the browser does only generic numerics on
them: small complex linear solves per frequency, Parseval RMS, harmonic synthesis of steady-state
time histories, and small eigenproblems (the undamped natural frequencies from ``M`` and ``K``,
the damping ratios from the eigenvalues of the state matrix ``[[0, I], [-M^-1 K, -M^-1 C]]``).
So the same panel is live in JupyterLab and in the static HTML book (no kernel, no server), and
in JupyterLab its values are traits synced to Python::

    panel = frequency_panel(car, ...)
    panel                      # display it
    panel.design               # {"k3": 18000.0, ...}: the design the sliders show
    panel.design = {**panel.design, "k3": 25_000.0}   # moves the slider and redraws
    panel.readout              # what the browser computed (natural frequencies, damping
                               # ratios, RMS, ...)
    panel.car                  # the car of the chosen design
"""

from __future__ import annotations

import math
from pathlib import Path

import anywidget
import numpy as np
import traitlets

from suspension import comfort
from suspension.vehicle import MATRIX_NAMES, affine_description

__all__ = [
    "Panel",
    "control",
    "choice",
    "parameter_control",
    "parameter_controls",
    "vehicle_data",
    "road_data",
    "periodic_road_data",
    "weighting_data",
    "comfort_scale_data",
]

_HERE = Path(__file__).resolve().parent
_UPLOT = _HERE / "vendor" / "uPlot.iife.min.js"
_UPLOT_CSS = _HERE / "vendor" / "uPlot.min.css"


def _read_vendored(path: Path) -> str:
    if not path.exists():
        raise FileNotFoundError(
            f"{path} is missing: run `make assets` (it vendors uPlot from package-lock.json)"
        )
    return path.read_text(encoding="utf-8")


_MODULES = ("numerics.js", "compute.js", "plots.js", "schematic.js", "panel.js")
"""The parts of the panels' ES module, in order; the last one holds ``export default``. They
share one module scope (no imports): a new part goes before ``panel.js``."""


def _esm() -> str:
    """The panels' ES module: uPlot (defines ``uPlot``) followed by the parts in _MODULES, and
    js/from_rest.js in their scope (histories from rest, for the history views that ask)."""
    missing = [name for name in _MODULES if not (_HERE / name).is_file()]
    if missing:
        raise FileNotFoundError(
            f"the panels' module parts {missing} are missing from {_HERE}: the package data "
            "must include widgets/*.js (pyproject.toml, [tool.setuptools.package-data])"
        )
    parts = [(_HERE / name).read_text(encoding="utf-8") for name in _MODULES]
    parts.append((_HERE / "js" / "from_rest.js").read_text(encoding="utf-8"))
    return "\n".join([_read_vendored(_UPLOT), *parts])


def _css() -> str:
    return _read_vendored(_UPLOT_CSS) + "\n" + (_HERE / "panel.css").read_text(encoding="utf-8")


def control(name, label, low, high, step, value, unit="", digits=0) -> dict:
    """A slider: ``name`` (a parameter or a view input), range ``[low, high]`` by ``step``."""
    low, high, step, value = (float(x) for x in (low, high, step, value))
    if not (low < high and step > 0 and low <= value <= high):
        raise ValueError(
            f"control {name!r}: need low < high, step > 0 and low <= value <= high, got "
            f"low={low}, high={high}, step={step}, value={value}"
        )
    positions = (value - low) / step
    if abs(positions - round(positions)) > 1e-9 * max(1.0, positions):
        # a browser's slider snaps its value to low + k step: it would show another design
        raise ValueError(
            f"control {name!r}: value {value} is not low + k step (low={low}, step={step})"
        )
    return {
        "name": name,
        "label": label,
        "min": low,
        "max": high,
        "step": step,
        "value": value,
        "unit": unit,
        "digits": int(digits),
    }


def parameter_control(car, name, span=None) -> dict:
    """A slider for parameter ``name`` of ``car``, from the car's declaration.

    Label, unit, decimals and the slider's span come from the model's
    :class:`~suspension.vehicle.Parameter` (``car.parameter(name)``), the value from the car;
    ``span`` ``(low, high, step)`` overrides the declared span (a chapter may offer less or
    more), and must stay inside the range the parameter allows.
    """
    entry = car.parameter(name)
    span = entry.slider if span is None else tuple(float(x) for x in span)
    if span is None:
        raise ValueError(
            f"parameter {name!r} of {type(car).__name__} declares no slider span: give "
            "span=(low, high, step)"
        )
    low, high, step = span
    if not entry.low <= low < high <= entry.high:
        raise ValueError(
            f"control {name!r}: the span {low:g} to {high:g} {entry.unit} leaves the range "
            f"{entry.low:g} to {entry.high:g} that {type(car).__name__} allows"
        )
    return control(
        name, entry.label, low, high, step, getattr(car, name), unit=entry.unit, digits=entry.digits
    )


def parameter_controls(car, names=None, spans=None) -> list:
    """Sliders for ``names`` (default the car's ``design_parameters``), see
    :func:`parameter_control`; ``spans`` maps a name to its ``(low, high, step)``."""
    spans = dict(spans or {})
    names = list(car.design_parameters if names is None else names)
    unknown = set(spans) - set(names)
    if unknown:
        raise ValueError(f"spans: {sorted(unknown)} are not among the sliders {names}")
    return [parameter_control(car, name, spans.get(name)) for name in names]


def choice(name, label, options, value) -> dict:
    """A drop-down list of ``options`` (strings)."""
    options = [str(option) for option in options]
    if str(value) not in options:
        raise ValueError(f"choice {name!r}: value {value!r} is not one of {options}")
    return {"name": name, "label": label, "options": options, "value": str(value)}


def vehicle_data(car, parameters, ties=None) -> dict:
    """The affine description of ``car`` in ``parameters``, some of them moving others along.

    Parameters
    ----------
    car : QuarterCar or HalfCar
        The base design.
    parameters : sequence of str
        The parameters the panel's controls set.
    ties : dict, optional
        ``{parameter: {other: factor}}``: when ``parameter`` changes by ``d``, ``other`` changes
        by ``factor * d`` (e.g. ``{"ms": {"Iy": 0.81}}`` keeps ``Iy = 0.81 ms``, a radius of
        gyration of 0.9 m). The base car must satisfy ``other = factor * parameter``.

    Returns
    -------
    dict
        As :func:`suspension.vehicle.affine_description`, with one derivative per parameter.
    """
    ties = dict(ties or {})
    names = list(parameters)
    extra = [other for tied in ties.values() for other in tied if other not in names]
    description = affine_description(car, names + extra)
    for parameter, tied in ties.items():
        if parameter not in names:
            raise ValueError(f"ties: {parameter!r} is not one of the parameters {names}")
        for other, factor in tied.items():
            expected = factor * getattr(car, parameter)
            if not math.isclose(getattr(car, other), expected, rel_tol=1e-12):
                raise ValueError(
                    f"ties: {other} = {getattr(car, other)!r} of the base car is not "
                    f"{factor} * {parameter} = {expected!r}"
                )
    index = {name: i for i, name in enumerate(description["parameters"])}
    for key in ("d" + name for name in MATRIX_NAMES):
        derivatives = [np.array(d) for d in description[key]]
        combined = []
        for name in names:
            d = derivatives[index[name]].copy()
            for other, factor in ties.get(name, {}).items():
                d += factor * derivatives[index[other]]
            combined.append(d.tolist())
        description[key] = combined
    description["parameters"] = names
    description["values"] = description["values"][: len(names)]
    return description


def road_data(road, spectra="realized") -> dict:
    """A road's distinct wavenumbers (cycles/m) and complex amplitudes (m), as plain lists.

    A road with two tracks (``road.track(0)``, ``road.track(1)``, e.g.
    :class:`~suspension.road.TwoTrackRandomRoad`) also gives, on the union of the two tracks'
    wavenumbers, each track's amplitudes ``c_t`` (``"tracks"``: ``[{re, im}, {re, im}]``; the
    top-level ``re, im`` are the left track's, which a car with one track meets) and the
    per-harmonic spectral matrix ``S_st`` (m^2, ``"spectra"``: ``{re, im}``, each ``[s][t]`` a
    list over the harmonics), from which any program gets the mean square of an output by
    Parseval as the solvers do (see :func:`suspension.frequency.rms_response`)::

        Y_h = sum_t H_t c_t,   mean square = sum_h sum_s sum_t H_s S_st conj(H_t),

    ``H_t`` the output's response to a unit harmonic on track ``t`` (the inputs of that track
    with their delays). ``spectra="realized"`` (default) gives ``S_st = c_s conj(c_t) / 2``,
    the road itself: the panels then reproduce ``rms_response`` exactly. ``"expected"`` gives
    the mean over the random phases of the road model, ``S_ss = A^2 / 2`` and ``S_LR = gamma
    A^2 / 2`` (``A`` the left track's amplitude, ``gamma = road.correlation()``): the mean
    square ``sum_h A_h^2 / 2 (|H_L|^2 + |H_R|^2 + 2 gamma_h Re(H_L conj(H_R)))``. The model's
    ``gamma`` per harmonic goes along as ``"coherence"`` when the road has one.
    """
    if spectra not in ("realized", "expected"):
        raise ValueError(f"spectra must be 'realized' or 'expected', got {spectra!r}")
    select = getattr(road, "track", None)
    if not callable(select):
        if spectra != "realized":
            raise ValueError("spectra='expected' needs a road with two tracks")
        wavenumbers, phasors = road.complex_amplitudes()
        return {
            "wavenumbers": wavenumbers.tolist(),
            "re": phasors.real.tolist(),
            "im": phasors.imag.tolist(),
        }
    harmonics = [select(track).complex_amplitudes() for track in (0, 1)]
    wavenumbers = np.unique(np.concatenate([n for n, _ in harmonics]))
    amplitudes = np.zeros((2, wavenumbers.size), dtype=complex)
    for track, (n, phasors) in enumerate(harmonics):
        amplitudes[track, np.searchsorted(wavenumbers, n)] = phasors
    gamma = None
    if callable(getattr(road, "correlation", None)):
        left = road.track(0).wavenumbers
        gamma = np.zeros(wavenumbers.size)
        gamma[np.searchsorted(wavenumbers, left)] = road.correlation()
    if spectra == "realized":
        S = amplitudes[:, None, :] * np.conj(amplitudes[None, :, :]) / 2.0
    else:
        if gamma is None:
            raise ValueError("spectra='expected' needs a road with a correlation() model")
        power = np.abs(amplitudes[0]) ** 2 / 2.0
        S = np.array([[power, gamma * power], [gamma * power, power]], dtype=complex)
    out = {
        "wavenumbers": wavenumbers.tolist(),
        "re": amplitudes[0].real.tolist(),
        "im": amplitudes[0].imag.tolist(),
        "tracks": [{"re": a.real.tolist(), "im": a.imag.tolist()} for a in amplitudes],
        "spectra": {"re": S.real.tolist(), "im": S.imag.tolist()},
        "statistics": spectra,
    }
    if gamma is not None:
        out["coherence"] = gamma.tolist()
    return out


def periodic_road_data(road, period, samples, max_wavenumber) -> dict:
    """The Fourier series of ``road`` repeated every ``period`` metres, as :func:`road_data`.

    The profile ``road.profile(x)`` is sampled at ``samples`` points over ``[0, period)`` and
    transformed; the constant term (wavenumber 0) is kept, harmonics above ``max_wavenumber``
    (cycles/m) are dropped. For a single bump on a long period, the steady state of this road is
    the response to the bump once the car has settled.
    """
    x = np.arange(samples) * (period / samples)
    coefficients = np.fft.rfft(road.profile(x)[1]) / samples
    coefficients[1:] *= 2.0  # one-sided: cos terms carry both halves of the spectrum
    if samples % 2 == 0:
        coefficients[-1] /= 2.0
    wavenumbers = np.arange(coefficients.size) / period
    keep = wavenumbers <= max_wavenumber
    return {
        "wavenumbers": wavenumbers[keep].tolist(),
        "re": coefficients.real[keep].tolist(),
        "im": coefficients.imag[keep].tolist(),
    }


def weighting_data(weighting=comfort.WK) -> list:
    """The weighting's analog sections ``[[numerator, denominator], ...]`` (polynomials in s)."""
    return [
        [numerator.tolist(), denominator.tolist()]
        for numerator, denominator in comfort.analog_sections(weighting)
    ]


def comfort_scale_data() -> list:
    """ISO 2631-1 Annex C as ``[[low, high or None, reaction], ...]`` (m/s^2; None: no limit)."""
    return [
        [low, None if math.isinf(high) else high, label]
        for low, high, label in comfort.COMFORT_SCALE
    ]


class Panel(anywidget.AnyWidget):
    """A live panel: controls, readouts and plots computed in the browser from ``spec``.

    Parameters
    ----------
    car : QuarterCar or HalfCar
        The base car; :attr:`car` applies the panel's design to it.
    spec : dict
        What the panel shows (see ``panel.js``): ``title``, ``controls`` (from :func:`control`
        and :func:`choice`), ``vehicle`` (from :func:`vehicle_data`), ``views`` and the data
        they use (``roads``, ``weightings``, ``comfort_scale``, ``tables``), ``reference`` (the
        controls of the default design, drawn in grey beside the current one; controls it leaves
        out, such as the road, follow the panel), ``reference_parameters`` (vehicle parameters
        of the default car that no control reaches) and ``note`` (shown once, e.g. what the
        static view leaves out). Every panel can pin up to three designs over the current one,
        reset its controls to their first values and hold its plots' axes.

    Attributes
    ----------
    design : dict
        The controls' values by name, synced with the browser both ways.
    readout : dict
        The key numbers the browser computed for the design (read-only from Python).
    """

    _esm = traitlets.Unicode(_esm()).tag(sync=True)
    _css = traitlets.Unicode(_css()).tag(sync=True)
    spec = traitlets.Dict().tag(sync=True)
    design = traitlets.Dict().tag(sync=True)
    readout = traitlets.Dict().tag(sync=True)

    def __init__(self, car, spec: dict, **kwargs):
        self._car = car
        design = {c["name"]: c["value"] for c in spec["controls"]}
        super().__init__(spec=spec, design=design, **kwargs)

    @traitlets.validate("design")
    def _check_design(self, proposal):
        design = dict(proposal["value"])
        controls = {c["name"]: c for c in self.spec["controls"]}
        for name, value in design.items():
            if name not in controls:
                raise ValueError(
                    f"design: {name!r} is not a control of this panel "
                    f"(controls: {sorted(controls)})"
                )
            c = controls[name]
            if "options" in c:
                if value not in c["options"]:
                    raise ValueError(f"design[{name!r}] = {value!r}: allowed are {c['options']}")
            elif not (isinstance(value, (int, float)) and c["min"] <= value <= c["max"]):
                raise ValueError(
                    f"design[{name!r}] = {value!r}: allowed is a number in "
                    f"[{c['min']:g}, {c['max']:g}]"
                )
        missing = set(controls) - set(design)
        if missing:
            raise ValueError(f"design: missing {sorted(missing)}")
        return design

    @property
    def car(self):
        """The base car with the panel's design parameters applied (None without a car)."""
        if self._car is None:
            return None
        parameters = self.spec["vehicle"]["parameters"]
        values = {name: float(self.design[name]) for name in parameters if name in self.design}
        for control_name, table in self.spec.get("tables", {}).items():
            row = int(self.design[control_name])
            values.update({name: float(column[row]) for name, column in table.items()})
        ties = self.spec.get("ties", {})
        for name, tied in ties.items():
            for other, factor in tied.items():
                values[other] = factor * values[name]
        return self._car.replace(**values)
