"""A vehicle as data: its second-order matrices and output map, for the solvers and the browser.

A linear vehicle is ``M z'' + C z' + K z = F q`` with the outputs
``y = S0 z + S1 z' + S2 z'' + D q``: ``z`` its coordinates (m, rad), ``q`` the road heights under
its tyres (m), each tyre ``input_offsets[i]`` metres behind the front axle, so that at speed ``v``
input ``i`` is the front one delayed by ``input_offsets[i] / v``. :class:`LinearVehicle` holds
exactly that, with a leading *design* axis: ``N`` variants of one car (differing in any named
parameters) are one description whose matrices have shape ``(N, ...)``. Every solver of the
package (:func:`~suspension.frequency.rms_response`, :func:`~suspension.simulation.simulate`,
the objectives, the optimization problem) reads only this description, so a new vehicle model
needs no change to any of them.

A car model (:class:`~suspension.quarter_car.QuarterCar`,
:class:`~suspension.half_car.HalfCar`, :class:`~suspension.seated_car.SeatedHalfCar`) is a
frozen dataclass of physical parameters that derives from :class:`LinearModel` and writes its
equations once, in :meth:`LinearModel.second_order`, for arrays of parameter values.

The springs, dampers and masses a designer tunes enter those matrices linearly, so around a base
design every matrix is ``X(p) = X0 + sum_j (p_j - p0_j) dX_j``: :func:`affine_description` holds
``X0`` and the ``dX_j`` so that any program (the static book's JavaScript among them) can form the
matrices of any design without knowing the vehicle's equations.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from suspension import _validation as check
from suspension.linear import (
    StateSpace,
    damped_modes,
    frequency_response,
    second_order_to_state_space,
    undamped_modes,
)

MATRIX_NAMES = ("M", "C", "K", "F", "S0", "S1", "S2", "D")
"""The matrices of a description, in this order."""

TRACKS = ("left", "right")
"""Names of the road's tracks: track ``0`` (a single-track road's only one) and track ``1``."""

SIGNS = ("positive", "non_negative", "real")
"""What a parameter's value must be: > 0, >= 0, or any finite number."""


@dataclass(frozen=True)
class Parameter:
    """One parameter of a vehicle model, as generic code reads it.

    The command line builds its options, help texts, defaults and checks from these, the
    optimization problem its variables, and a panel its sliders
    (:func:`suspension.widgets.parameter_controls`: label, unit, span): no code above the
    vehicles needs to know a particular car.

    Attributes
    ----------
    name : str
        The dataclass field (``"k3"``).
    unit : str
        SI unit (``"N/m"``).
    text : str
        What it is, in a few words (``"front spring"``).
    low, high : float
        The values a user may give (from a small model car to a heavy truck axle): outside
        them the derived quantities (design bounds, responses) overflow or make no sense.
    sign : {"positive", "non_negative", "real"}
        The rule every value must obey (> 0, >= 0, finite), checked by the model itself.
    slider : (float, float, float) or None
        ``(low, high, step)`` of a panel's slider for it: the span a designer explores for
        the documented vehicle (inside ``[low, high]``, the default value on its grid); None
        for a parameter a panel does not offer unless told the span.
    digits : int
        Decimals a slider shows (0 for N/m, 1 for a wheel mass in kg).
    """

    name: str
    unit: str
    text: str
    low: float
    high: float
    sign: str = "positive"
    slider: tuple[float, float, float] | None = None
    digits: int = 0

    def __post_init__(self) -> None:
        if self.sign not in SIGNS:
            raise ValueError(f"sign of parameter {self.name!r} must be one of {SIGNS}")
        if not self.low < self.high:
            raise ValueError(f"parameter {self.name!r} needs low < high")
        if self.slider is not None:
            low, high, step = (float(x) for x in self.slider)
            if not (self.low <= low < high <= self.high and step > 0.0):
                raise ValueError(
                    f"slider of parameter {self.name!r} must be (low, high, step) with "
                    f"{self.low:g} <= low < high <= {self.high:g} and step > 0, got {self.slider}"
                )
            object.__setattr__(self, "slider", (low, high, step))

    @property
    def label(self) -> str:
        """A slider's label: name, words and unit (``"k3 front spring (N/m)"``)."""
        return f"{self.name} {self.text} ({self.unit})"

    def allows(self, value: float) -> bool:
        """True if ``value`` obeys :attr:`sign` (the model's own rule, not the range)."""
        if self.sign == "positive":
            return value > 0.0
        if self.sign == "non_negative":
            return value >= 0.0
        return math.isfinite(value)


def _frozen(array) -> np.ndarray:
    out = np.array(array, dtype=float)
    out.setflags(write=False)
    return out


@dataclass(frozen=True, eq=False)
class LinearVehicle:
    """One or ``N`` designs of a linear vehicle, as arrays (immutable).

    Attributes
    ----------
    name : str
        The model it was built from (``"HalfCar"``, ...).
    coordinates, inputs, outputs : tuple of str
        Names of the ``n`` coordinates ``z``, the ``m`` road inputs ``q`` and the ``p`` outputs.
    units : tuple of str
        SI unit of each output (``"m/s^2"``, ``"m"``, ``"N"``, ...).
    comfort_outputs : tuple of str
        The vertical accelerations a person feels: each vertical weighting of the registry
        (ISO 2631-1 ``Wk``, ``Wf``) applied to them gives an output ``name + "_" + suffix``
        (``body_acceleration_wk``) of the solvers (:func:`suspension.comfort.weighted_outputs`).
    parameters : tuple of str
        Names of the design columns.
    designs : ndarray, shape (N, len(parameters))
        Value of each parameter in each design (SI units).
    M, C, K : ndarray, shape (N, n, n)
        Mass (kg, kg m^2), damping (N s/m) and stiffness (N/m) matrices of each design.
    F : ndarray, shape (N, n, m)
        Road-input matrix, N/m.
    S0, S1, S2 : ndarray, shape (N, p, n)
        Output weights of ``z``, ``z'`` and ``z''``.
    D : ndarray, shape (N, p, m)
        Output weights of the road heights ``q``.
    input_offsets : ndarray, shape (N, m)
        Where each road input acts, m behind the front axle.
    input_tracks : tuple of int
        The road track each input runs on (0 left, 1 right, see :data:`TRACKS`); empty means
        all on track 0. Input ``i`` is at the position ``(input_tracks[i], input_offsets[i])``.
    batched : bool
        ``False`` when built for the car's own single design: the solvers then return one
        value per output instead of an array of ``N``.
    """

    name: str
    coordinates: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    units: tuple[str, ...]
    comfort_outputs: tuple[str, ...]
    parameters: tuple[str, ...]
    designs: np.ndarray
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    F: np.ndarray
    S0: np.ndarray
    S1: np.ndarray
    S2: np.ndarray
    D: np.ndarray
    input_offsets: np.ndarray
    batched: bool = True
    input_tracks: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        for key in MATRIX_NAMES + ("designs", "input_offsets"):
            object.__setattr__(self, key, _frozen(getattr(self, key)))
        tracks = tuple(int(track) for track in self.input_tracks) or (0,) * len(self.inputs)
        if len(tracks) != len(self.inputs) or not all(0 <= t < len(TRACKS) for t in tracks):
            raise ValueError(
                f"input_tracks of a {self.name} description must give a track 0..{len(TRACKS) - 1} "
                f"for each of its {len(self.inputs)} inputs, got {self.input_tracks!r}"
            )
        object.__setattr__(self, "input_tracks", tracks)
        N, n, m, p = (
            self.designs.shape[0],
            len(self.coordinates),
            len(self.inputs),
            len(self.outputs),
        )
        shapes = {
            "M": (N, n, n),
            "C": (N, n, n),
            "K": (N, n, n),
            "F": (N, n, m),
            "S0": (N, p, n),
            "S1": (N, p, n),
            "S2": (N, p, n),
            "D": (N, p, m),
            "input_offsets": (N, m),
            "designs": (N, len(self.parameters)),
        }
        for key, shape in shapes.items():
            if getattr(self, key).shape != shape:
                raise ValueError(
                    f"{key} of a {self.name} description must have shape {shape}, "
                    f"got {getattr(self, key).shape}"
                )
        if len(self.units) != p:
            raise ValueError(f"units must give one unit per output ({p}), got {len(self.units)}")
        for name in self.comfort_outputs:
            if name not in self.outputs:
                raise ValueError(f"comfort output {name!r} is not an output of {self.name}")

    @property
    def size(self) -> int:
        """Number of designs ``N``."""
        return int(self.designs.shape[0])

    @property
    def unit_of(self) -> dict[str, str]:
        """SI unit of each output and of each frequency-weighted comfort output (``name_wk``,
        ``name_wf``: :attr:`weighted_outputs`)."""
        units = dict(zip(self.outputs, self.units))
        units.update({name: units[base] for name, (base, _) in self.weighted_outputs.items()})
        return units

    @property
    def weighted_outputs(self) -> dict:
        """``{name: (base_output, weighting)}``: every registered vertical weighting of each
        comfort output (:func:`suspension.comfort.weighted_outputs`)."""
        from suspension.comfort import weighted_outputs

        return weighted_outputs(self.comfort_outputs)

    def output_index(self, name: str) -> int:
        """Row of output ``name``; ``ValueError`` naming the outputs for an unknown one."""
        if name not in self.outputs:
            raise ValueError(f"output must be one of {list(self.outputs)}, got {name!r}")
        return self.outputs.index(name)

    def delays(self, velocity: float | None, wheelbase_delay: bool = True) -> np.ndarray:
        """Delay of each road input behind the front one, s, shape (N, m).

        ``offset / velocity``; all zero without ``wheelbase_delay`` or for ``velocity=None``
        (both tyres then meet the road in phase, the limit of infinite speed).
        """
        if not wheelbase_delay or velocity is None:
            return np.zeros(self.input_offsets.shape)
        return self.input_offsets / velocity

    def state_space_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """First-order matrices of every design: the one place a description becomes ``A, B, C, D``.

        With the state ``x = (z, z')``: ``x' = A x + B q`` and ``y = C x + D q`` where
        ``C = [S0 S1] + S2 A[n:]`` and ``D = D + S2 B[n:]`` (the accelerations ``z''`` are the
        lower half of ``x'``).

        Returns
        -------
        A : ndarray, shape (N, 2n, 2n)
        B : ndarray, shape (N, 2n, m)
        C : ndarray, shape (N, p, 2n)
        D : ndarray, shape (N, p, m)
        """
        N, n, m = self.size, len(self.coordinates), len(self.inputs)
        A = np.empty((N, 2 * n, 2 * n))
        B = np.empty((N, 2 * n, m))
        for i in range(N):
            A[i], B[i] = second_order_to_state_space(self.M[i], self.C[i], self.K[i], self.F[i])
        C_out = np.concatenate([self.S0, self.S1], axis=2) + self.S2 @ A[:, n:, :]
        D_out = self.D + self.S2 @ B[:, n:, :]
        return A, B, C_out, D_out

    @property
    def states(self) -> tuple[str, ...]:
        """Names of the first-order states ``(z, z')``: the coordinates, then ``name_dot``."""
        return self.coordinates + tuple(f"{name}_dot" for name in self.coordinates)

    def state_space(self, design: int = 0) -> StateSpace:
        """The :class:`~suspension.linear.StateSpace` of one design (default the first)."""
        if not 0 <= design < self.size:
            raise ValueError(f"design must be an index 0..{self.size - 1}, got {design!r}")
        A, B, C_out, D_out = self.state_space_arrays()
        return StateSpace(
            A=A[design],
            B=B[design],
            C=C_out[design],
            D=D_out[design],
            states=self.states,
            inputs=self.inputs,
            outputs=self.outputs,
        )

    def to_json(self) -> dict:
        """The description as plain lists, numbers and strings (``json.dumps`` accepts it)."""
        out = {
            key: list(getattr(self, key))
            for key in (
                "coordinates",
                "inputs",
                "outputs",
                "units",
                "comfort_outputs",
                "parameters",
            )
        }
        out["name"] = self.name
        out["batched"] = bool(self.batched)
        out["input_tracks"] = list(self.input_tracks)
        for key in MATRIX_NAMES + ("designs", "input_offsets"):
            out[key] = getattr(self, key).tolist()
        return out


# ------------------------------------------------------------------------------ the car side


class LinearModel:
    """What every car model shares: its description and everything computed from it.

    A subclass is a frozen dataclass of parameters (floats, SI units) that declares, in the
    class attributes below, everything generic code reads -- the command line, the
    optimization problem, the objectives, the solvers -- and implements :meth:`second_order`.
    Adding a vehicle is that one module and one line of :data:`suspension.registry.VEHICLES`.

    Attributes
    ----------
    parameter_table : tuple of Parameter
        Every parameter (dataclass field) with its unit, words, allowed range and sign rule;
        the defaults are the dataclass defaults. ``positive_fields``, ``non_negative_fields``
        and ``real_fields`` (``(name, unit)`` pairs) are derived from it.
    coordinates, inputs, outputs, output_units : tuple of str
        Names of the coordinates, road inputs and outputs, and each output's SI unit.
    input_tracks : tuple of int
        The road track of each input (0 left, 1 right): with the offsets that
        :meth:`second_order` returns, input ``i`` sits at ``(track, offset)``.
    comfort_outputs : tuple of str
        The vertical accelerations a person feels (the ISO 2631-1 vertical weightings apply).
    design_parameters : tuple of str
        The parameters a ``designs`` array replaces by default: the design variables.
    tyre_parameters : tuple of str
        The tyre stiffnesses (``k1, k2``), design variables too on request (``--with-tyres``).
    travel_outputs : tuple of str
        The suspension travels, which a travel limit constrains.
    tyre_force_outputs : tuple of str
        The dynamic tyre loads (road holding).
    default_objectives : tuple of str
        What an optimization minimizes unless told otherwise.
    report_outputs : tuple of str
        What a one-design report prints (each comfort output followed by its weighted forms).
    """

    parameter_table: ClassVar[tuple[Parameter, ...]] = ()
    coordinates: ClassVar[tuple[str, ...]] = ()
    inputs: ClassVar[tuple[str, ...]] = ()
    input_tracks: ClassVar[tuple[int, ...]] = ()
    outputs: ClassVar[tuple[str, ...]] = ()
    output_units: ClassVar[tuple[str, ...]] = ()
    comfort_outputs: ClassVar[tuple[str, ...]] = ("body_acceleration",)
    design_parameters: ClassVar[tuple[str, ...]] = ()
    tyre_parameters: ClassVar[tuple[str, ...]] = ()
    travel_outputs: ClassVar[tuple[str, ...]] = ()
    tyre_force_outputs: ClassVar[tuple[str, ...]] = ()
    default_objectives: ClassVar[tuple[str, ...]] = ()
    report_outputs: ClassVar[tuple[str, ...]] = ()
    positive_fields: ClassVar[tuple[tuple[str, str], ...]] = ()
    non_negative_fields: ClassVar[tuple[tuple[str, str], ...]] = ()
    real_fields: ClassVar[tuple[tuple[str, str], ...]] = ()

    def __init_subclass__(cls, **kwargs) -> None:
        super().__init_subclass__(**kwargs)
        if "parameter_table" in cls.__dict__:  # the sign rules follow from the table
            for sign in SIGNS:
                cls_fields = tuple((p.name, p.unit) for p in cls.parameter_table if p.sign == sign)
                setattr(cls, f"{sign}_fields", cls_fields)

    def __post_init__(self) -> None:
        check.check_fields(
            self, positive_fields=self.positive_fields, non_negative_fields=self.non_negative_fields
        )
        for name, _ in self.real_fields:
            object.__setattr__(self, name, check.as_real(name, getattr(self, name)))

    @classmethod
    def parameter(cls, name: str) -> Parameter:
        """The declaration of parameter ``name``; ``ValueError`` naming the parameters."""
        for entry in cls.parameter_table:
            if entry.name == name:
                return entry
        raise ValueError(
            f"{name!r} is not a parameter of {cls.__name__}; choose from "
            f"{[entry.name for entry in cls.parameter_table]}"
        )

    @classmethod
    def defaults(cls) -> dict[str, float]:
        """The documented default vehicle's value of every parameter (SI units)."""
        fields = {field.name: field for field in dataclasses.fields(cls)}
        return {entry.name: float(fields[entry.name].default) for entry in cls.parameter_table}

    def tuned_elements(self) -> tuple[tuple[str, str, float, str], ...]:
        """Each suspension spring, its damper, the static mass it carries (kg) and its band.

        ``band`` names a frequency band of :data:`suspension.problem.FREQUENCY_BANDS`; the
        problem derives the default bounds of the design variables from them. None by default.
        """
        return ()

    def track_spacing(self) -> float | None:
        """Lateral distance between the car's left and right road tracks, m (None: one track)."""
        return None

    def input_positions(self) -> tuple[tuple[int, float], ...]:
        """Where each road input meets the road: ``(track, offset)`` pairs (track index, m)."""
        vehicle = self.vehicle()
        return tuple(
            (track, float(offset))
            for track, offset in zip(vehicle.input_tracks, vehicle.input_offsets[0])
        )

    def second_order(self, p: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """The model's equations for ``N`` designs at once.

        Parameters
        ----------
        p : mapping of str to ndarray, shape (N,)
            Every parameter of the car, one value per design.

        Returns
        -------
        dict
            ``M, C, K, F, S0, S1, S2, D`` with a leading design axis, and ``input_offsets``,
            shape (N, m).
        """
        raise NotImplementedError

    def check_values(self, p: Mapping[str, np.ndarray]) -> None:
        """Raise ``ValueError`` if designs break a rule between parameters (none by default).

        ``p`` is as for :meth:`second_order`; the single-valued rules (> 0, >= 0) are checked
        before, from the field tables.
        """

    @classmethod
    def parameter_units(cls) -> dict[str, str]:
        """SI unit of each parameter."""
        return dict(cls.positive_fields + cls.non_negative_fields + cls.real_fields)

    def replace(self, **changes: float):
        """A copy with some parameters changed, e.g. ``car.replace(k3=25_000.0)``."""
        return dataclasses.replace(self, **changes)

    def with_design(self, values, parameters: Sequence[str] | None = None):
        """A copy with the design variables set from one row of a design array.

        Parameters
        ----------
        values : array_like, shape (P,)
            One value per parameter (SI units), e.g. a row ``x`` of the optimizer's ``X``.
        parameters : sequence of str, optional
            Their names; default :attr:`design_parameters` (``k3, k4, c1, c2`` for a half-car).
        """
        names = check_parameters(self, parameters)
        row = check.finite_array("values", values)
        if row.shape != (len(names),):
            raise ValueError(
                f"values must hold one value per parameter {list(names)}, got shape {row.shape}"
            )
        return self.replace(**{name: float(value) for name, value in zip(names, row)})

    @property
    def design(self) -> np.ndarray:
        """This car's values of :attr:`design_parameters`, shape (P,)."""
        return np.array([getattr(self, name) for name in self.design_parameters])

    def vehicle(self, designs=None, parameters: Sequence[str] | None = None) -> LinearVehicle:
        """The description of this car, or of ``N`` variants of it (see :func:`describe`)."""
        return describe(self, designs, parameters)

    @property
    def input_offsets(self) -> tuple[float, ...]:
        """Where each road input acts, m behind the front axle."""
        return tuple(float(x) for x in self.vehicle().input_offsets[0])

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Mass, damping, stiffness and road-input matrices ``M, C, K, F`` of this design.

        Shapes (n, n), (n, n), (n, n) and (n, m); units kg (kg m^2), N s/m, N/m, N/m.
        """
        v = self.vehicle()
        return v.M[0].copy(), v.C[0].copy(), v.K[0].copy(), v.F[0].copy()

    def output_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Outputs as ``y = S0 z + S1 z' + S2 z'' + D q``, rows in :attr:`outputs` order."""
        v = self.vehicle()
        return v.S0[0].copy(), v.S1[0].copy(), v.S2[0].copy(), v.D[0].copy()

    def state_space(self) -> StateSpace:
        """First-order model with state ``(z, z')`` and the road heights as inputs (m)."""
        return self.vehicle().state_space()

    def natural_frequencies(self) -> np.ndarray:
        """Undamped natural frequencies in Hz (not rad/s), ascending."""
        M, _, K, _ = self.matrices()
        return undamped_modes(M, K)[0]

    def mode_shapes(self) -> np.ndarray:
        """Undamped mode shapes: column ``i`` holds the coordinates of mode ``i``, largest +1."""
        M, _, K, _ = self.matrices()
        return undamped_modes(M, K)[1]

    def damping_ratios(self) -> np.ndarray:
        """Damping ratio of each damped mode (dimensionless), ordered by natural frequency."""
        return damped_modes(self.state_space().A)[1]

    def frequency_response_matrix(self, frequencies_hz) -> np.ndarray:
        """Complex response of every output to a unit harmonic of each road input alone.

        Returns
        -------
        ndarray of complex, shape (F, p, m)
            ``H[f, output, input]``: output units per metre of road height under that tyre.
        """
        frequencies = check.finite_array("frequencies_hz", frequencies_hz)
        return frequency_response(self.state_space(), frequencies.ravel())

    def frequency_response(
        self,
        frequencies_hz,
        *,
        velocity: float | None = None,
        output: str = "body_acceleration",
        wheelbase_delay: bool = True,
    ) -> np.ndarray:
        """Complex response of ``output`` to a harmonic road met by the front tyre.

        The road height under the front tyre is ``q1 = exp(j 2 pi f t)``; input ``i`` meets it
        ``tau_i = offset_i / velocity`` seconds later, ``q_i = q1 exp(-j 2 pi f tau_i)``, so
        ``H = sum_i H_qi exp(-j 2 pi f tau_i)``. Without a delay all tyres rise and fall
        together (the limit of infinite speed).

        Parameters
        ----------
        frequencies_hz : array_like
            Excitation frequencies seen by the car, Hz (a road wavenumber ``n`` in cycles/m
            gives ``f = n velocity``).
        velocity : float or None, keyword-only
            Forward speed, m/s (a road vehicle's, :data:`~suspension._validation.VELOCITY_RANGE`).
            ``None`` or ``inf`` means no delay, as does
            ``wheelbase_delay=False``; a car with one road input has no delay anyway.
        output : str, keyword-only
            One of :attr:`outputs`.
        wheelbase_delay : bool, keyword-only
            Delay the inputs behind the front one (the default) or not.

        Returns
        -------
        ndarray of complex
            ``H(j 2 pi f)`` per metre of front road height, in the shape of ``frequencies_hz``
            (``abs`` of the body-displacement response is the transmissibility).
        """
        system = self.state_space()
        row = system.output_index(output)
        frequencies = check.finite_array("frequencies_hz", frequencies_hz)
        H = frequency_response(system, frequencies.ravel())[:, row, :]
        offsets = np.asarray(self.input_offsets)
        if velocity is None or _is_infinite_speed(velocity) or not wheelbase_delay:
            delays = np.zeros(offsets.shape)
        else:
            delays = offsets / check.velocity(velocity)
        total = H[:, 0].copy() if delays[0] == 0.0 else H[:, 0] * _phasor(frequencies, delays[0])
        for i in range(1, offsets.size):
            total += H[:, i] * _phasor(frequencies.ravel(), delays[i])
        return total.reshape(frequencies.shape)


def _phasor(frequencies: np.ndarray, delay: float) -> np.ndarray:
    """``exp(-j 2 pi f delay)``: a harmonic at ``f`` Hz delayed by ``delay`` s; exactly 1 at 0."""
    if delay == 0.0:
        return np.ones(np.size(frequencies), dtype=complex)
    return np.exp(-2j * np.pi * np.ravel(frequencies) * delay)


def _is_infinite_speed(velocity: object) -> bool:
    """True for ``+inf`` given as a real number (meaning: no wheelbase delay)."""
    return isinstance(velocity, (float, np.floating)) and velocity == np.inf


# ------------------------------------------------------------------------------ descriptions


def as_vehicle(car, designs=None, parameters: Sequence[str] | None = None) -> LinearVehicle:
    """The description the solvers read, from a car model or a description itself.

    Parameters
    ----------
    car : LinearModel or LinearVehicle
        A car model (``QuarterCar``, ``HalfCar``, ``SeatedHalfCar``, ...: anything with a
        ``vehicle(designs, parameters)`` method) or a ready description.
    designs : array_like, shape (N, P), optional
        Rows of parameter values replacing those of the car (see :func:`describe`).
    parameters : sequence of str, optional
        Names of the columns of ``designs``; default the car's ``design_parameters``.
    """
    if isinstance(car, LinearVehicle):
        if designs is not None or parameters is not None:
            raise ValueError(
                "designs and parameters apply to a car model; a LinearVehicle already holds its "
                "designs (build it with car.vehicle(designs, parameters))"
            )
        return car
    if not callable(getattr(car, "vehicle", None)):
        raise ValueError(
            "car must be a vehicle model with a vehicle(designs, parameters) method (QuarterCar, "
            f"HalfCar, SeatedHalfCar) or a LinearVehicle, got {type(car).__name__}"
        )
    return car.vehicle(designs, parameters)


def check_parameters(
    car, parameters: Sequence[str] | None = None, label: str = "parameters"
) -> tuple[str, ...]:
    """Validate the names of design columns: distinct parameters of ``car``.

    ``label`` names the argument in the error message (``variables`` for a problem, say).
    """
    if parameters is None:
        return tuple(car.design_parameters)
    names = (parameters,) if isinstance(parameters, str) else tuple(parameters)
    units = car.parameter_units()
    for name in names:
        if not isinstance(name, str) or name not in units:
            raise ValueError(
                f"{label}: {name!r} is not a parameter of {type(car).__name__}; "
                f"choose from {list(units)}"
            )
    if not names or len(set(names)) != len(names):
        raise ValueError(f"{label} must name distinct parameters, got {list(names)}")
    return names


def check_designs(car, designs, parameters: Sequence[str] | None = None) -> np.ndarray:
    """Validate an array of designs of ``car``, one row of ``parameters`` values per design.

    Returns
    -------
    ndarray of float, shape (N, P)
        The designs as a new float array.

    Raises
    ------
    ValueError
        If the shape is not ``(N, P)`` with ``N >= 1``, an entry is NaN or infinite, or a value
        is outside what its parameter allows (a spring must be > 0, a damper >= 0). The message
        names the row and the parameter.
    """
    names = check_parameters(car, parameters)
    array = check.finite_array("designs", designs)
    if array.ndim != 2 or array.shape[1] != len(names) or array.shape[0] < 1:
        raise ValueError(
            f"designs must be an (N, {len(names)}) array of ({', '.join(names)}) rows with "
            f"N >= 1, got shape {array.shape}"
        )
    units = car.parameter_units()
    positive, non_negative = dict(car.positive_fields), dict(car.non_negative_fields)
    for column, name in enumerate(names):
        values = array[:, column]
        if name in positive:
            bad = values <= 0.0
        elif name in non_negative:
            bad = values < 0.0
        else:
            continue
        if np.any(bad):
            row = int(np.flatnonzero(bad)[0])
            allowed = "positive (> 0" if name in positive else "zero or positive (>= 0"
            raise ValueError(
                f"designs[{row}, {column}] ({name}) must be {allowed} {units[name]}), "
                f"got {float(values[row])!r}"
            )
    return np.array(array, dtype=float)


def describe(car, designs=None, parameters: Sequence[str] | None = None) -> LinearVehicle:
    """The :class:`LinearVehicle` of ``car``, or of ``N`` variants of it at once.

    Parameters
    ----------
    car : LinearModel
        The car; its parameters not in ``parameters`` are shared by every design.
    designs : array_like, shape (N, P), optional
        One row per design, a value (SI units) for each of ``parameters``. Without it the
        description holds the car's own design (``N = 1``, ``batched=False``).
    parameters : sequence of str, optional
        Names of the columns of ``designs``: any parameters of the car (``k1, k2``, masses,
        lever arms, ...); default its ``design_parameters`` (``k3, k4, c1, c2`` for a half-car).

    Returns
    -------
    LinearVehicle
        Matrices for every design, assembled together by array arithmetic.
    """
    names = check_parameters(car, parameters)
    if designs is None:
        rows = np.array([[getattr(car, name) for name in names]], dtype=float)
    else:
        rows = check_designs(car, designs, names)
    N = rows.shape[0]
    values = {name: np.full(N, float(getattr(car, name))) for name in car.parameter_units()}
    for column, name in enumerate(names):
        values[name] = rows[:, column].copy()
    if designs is not None:
        car.check_values(values)
    matrices = car.second_order(values)
    return LinearVehicle(
        name=type(car).__name__,
        coordinates=tuple(car.coordinates),
        inputs=tuple(car.inputs),
        outputs=tuple(car.outputs),
        units=tuple(car.output_units),
        comfort_outputs=tuple(car.comfort_outputs),
        parameters=names,
        designs=rows,
        batched=designs is not None,
        input_tracks=tuple(getattr(car, "input_tracks", ())),
        **{key: matrices[key] for key in MATRIX_NAMES + ("input_offsets",)},
    )


# ------------------------------------------------------------------------------ affine form


def _step(value: float) -> float:
    """A parameter step large enough to be exact in floating point and not change the sign."""
    return max(abs(value), 1.0)


def affine_description(car, parameters) -> dict:
    """JSON-ready description of ``car`` whose matrices are affine in ``parameters``.

    Parameters
    ----------
    car : LinearModel
        The base design (``QuarterCar``, ``HalfCar``, ``SeatedHalfCar``, ...).
    parameters : sequence of str
        Names of parameters of ``car`` the description is to vary, e.g.
        ``("k3", "k4", "c1", "c2")``.

    Returns
    -------
    dict
        Plain lists and strings only: ``coordinates``, ``inputs``, ``outputs`` (names),
        ``input_offsets`` (m behind the front axle, one per input), ``parameters`` (names),
        ``values`` (the base design, SI units), ``M, C, K, F, S0, S1, S2, D`` (the base
        matrices) and ``dM, dC, ..., dD`` (for each parameter, the derivative of that matrix
        with respect to it, in the parameter's unit). Where each input meets the road:
        ``input_tracks`` (the road track of each input, 0 left, 1 right, see :data:`TRACKS`)
        and ``input_positions``, the ``[track, offset]`` pair of each input (m behind the
        front axle), so that a program meets a two-track road as the solvers do.

    Raises
    ------
    ValueError
        If a parameter is not a parameter of ``car`` or does not enter the matrices linearly (a
        lever arm such as ``a``, say).
    """
    names = tuple(parameters)
    for name in names:
        if not isinstance(name, str) or name not in as_model(car).parameter_units():
            raise ValueError(f"parameters: {name!r} is not a parameter of {type(car).__name__}")
    values = np.array([float(getattr(car, name)) for name in names])
    base = as_vehicle(car)
    derivatives = {key: [] for key in MATRIX_NAMES}
    if names:
        steps = np.array([_step(value) for value in values])
        # Row j shifts parameter j by its step; the last row changes all of them jointly.
        shifted = np.tile(values, (len(names) + 1, 1))
        shifted[np.arange(len(names)), np.arange(len(names))] += steps
        changes = np.array([0.5 + 0.25 * i for i in range(len(names))]) * values + 1.0
        shifted[-1] = values + changes
        batch = as_vehicle(car, shifted, names)
        for key in MATRIX_NAMES:
            X0, X = getattr(base, key)[0], getattr(batch, key)
            derivatives[key] = [(X[j] - X0) / steps[j] for j in range(len(names))]
            predicted = X0 + sum(c * d for c, d in zip(changes, derivatives[key]))
            scale = max(np.abs(X[-1]).max(), 1e-300)
            if np.abs(predicted - X[-1]).max() > 1e-12 * scale:
                raise ValueError(
                    f"parameters {names!r}: the matrix {key} of {type(car).__name__} is not affine "
                    "in them (a geometric parameter such as a lever arm cannot be varied this way)"
                )
    description = {
        "coordinates": list(base.coordinates),
        "inputs": list(base.inputs),
        "outputs": list(base.outputs),
        "input_offsets": [float(x) for x in base.input_offsets[0]],
        "input_tracks": [int(track) for track in base.input_tracks],
        "input_positions": [
            [int(track), float(offset)]
            for track, offset in zip(base.input_tracks, base.input_offsets[0])
        ],
        "parameters": list(names),
        "values": values.tolist(),
    }
    for key in MATRIX_NAMES:
        description[key] = getattr(base, key)[0].tolist()
        description["d" + key] = [d.tolist() for d in derivatives[key]]
    return description


def as_model(car) -> LinearModel:
    """``car`` itself if it is a car model, else a ``ValueError`` saying what is needed."""
    if not isinstance(car, LinearModel):
        raise ValueError(
            f"car must be a vehicle model (QuarterCar, HalfCar, SeatedHalfCar), "
            f"got {type(car).__name__}"
        )
    return car
