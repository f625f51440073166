"""Time-domain simulation of a car driving over a road, by three independent methods.

The car is the linear system ``x' = A x + B q(t)``, ``y = C x + D q(t)`` of its vehicle
description (:meth:`suspension.vehicle.LinearVehicle.state_space_arrays`; state ``x = (z, z')``,
road heights ``q`` under the tyres). The road height is evaluated at any time ``t`` -- the
paper's GenerateRoadSignalAtTime -- as ``q1(t) = h(v t)`` under the front tyre and
``q_k(t) = q1(t - offset_k / v)`` under a tyre ``offset_k`` metres behind it (for a half-car
the rear one, ``a + b`` behind). The rear tyre starts behind the front one, on the part of the
profile with negative ``x`` (a harmonic road extends both ways).

Methods
-------
``"rk45"``
    The package's own adaptive Dormand-Prince integrator (:func:`suspension.integrate.solve_rk45`)
    with ``rtol`` and ``atol``, output at the sample times by its dense output. A batch of
    designs is integrated together, with a shared step (:func:`solve_rk45_linear`).
``"scipy"``
    ``scipy.integrate.solve_ivp(method="RK45")`` with the same tolerances, for comparison.
``"exact"``
    Exact discretization of the linear system with a first-order hold of the road: between two
    samples ``t_k`` and ``t_k + dt`` the road height is taken as the straight line through its
    sampled values, and the state is advanced by the matrix exponential of an augmented
    matrix::

        expm([[A, B, 0], [0, 0, I], [0, 0, 0]] dt) = [[Phi, G1, G2], ...]
        x_{k+1} = Phi x_k + (G1 - G2 / dt) q_k + (G2 / dt) q_{k+1}.

    The only error is the road's deviation from those straight lines, of order
    ``(2 pi f dt)^2 / 12`` relative for a road harmonic at ``f`` Hz. For a road that *is* linear
    in time the result is exact to round-off. Many designs are simulated at once: the
    recursion runs on all of them together.

Every simulation starts at rest in static equilibrium, ``z = z' = 0`` at ``t = 0`` (all
displacements are measured from the static position), while the road under the tyres need not
be zero at ``t = 0``: the first second or so of any run is a transient from rest.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import scipy.integrate
import scipy.linalg

from suspension import _validation as check
from suspension.comfort import (
    check_weighting,
    comfort_weighting,
    default_weighted_outputs,
    max_dt,
    wk_filter,
)
from suspension.integrate import DORMAND_PRINCE, solve_rk45, solve_rk45_linear
from suspension.vehicle import as_vehicle

__all__ = ["SimulationResult", "simulate", "foh_discretization", "step_hint", "METHODS"]

METHODS = ("rk45", "scipy", "exact")
"""Simulation methods accepted by :func:`simulate`."""


@dataclass(frozen=True)
class SimulationResult:
    """Time histories of a simulation (immutable).

    Read an output by name as ``result["body_acceleration"]`` or
    ``result.body_acceleration``; ``result.rms()`` gives the RMS of every output.

    Attributes
    ----------
    t : ndarray, shape (T,)
        Sample times, s: ``0, dt, 2 dt, ...``.
    states : ndarray, shape (T, n) or (N, T, n)
        The state ``(z, z')`` at each time (per design when ``designs`` was given); units m, rad,
        m/s, rad/s.
    outputs : mapping of str to ndarray
        Each named output, shape (T,) or (N, T), in its own unit (m, rad, m/s^2, rad/s^2, N).
    road : ndarray, shape (T, m) or (N, T, m)
        Road heights under the tyres (front[, rear]) at the sample times, m (per design only
        when the designs place their tyres differently, e.g. different wheelbases).
    state_names : tuple of str
        Names of the state components.
    method : str
        ``"rk45"``, ``"scipy"`` or ``"exact"``.
    cost : mapping of str to int
        Work done: right-hand-side evaluations ``nfev`` (and accepted/rejected steps for
        ``"rk45"``) summed over designs, or the number of ``steps`` of the exact recursion.
    """

    t: np.ndarray
    states: np.ndarray
    outputs: Mapping[str, np.ndarray]
    road: np.ndarray
    state_names: tuple[str, ...]
    method: str
    cost: Mapping[str, int]

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.outputs:
            raise KeyError(f"no output {name!r}; outputs are {list(self.outputs)}")
        return self.outputs[name]

    def __getattr__(self, name: str) -> np.ndarray:
        # Only called when normal attribute lookup fails: give the outputs as attributes.
        if not name.startswith("_"):
            outputs = object.__getattribute__(self, "outputs")
            if name in outputs:
                return outputs[name]
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def __contains__(self, name: object) -> bool:
        return name in self.outputs

    def keys(self):
        """Names of the outputs."""
        return self.outputs.keys()

    def rms(self, start: float = 0.0) -> dict[str, float | np.ndarray]:
        """Root-mean-square of every output over the samples with ``t >= start`` (s).

        Use ``start`` to leave out the transient from rest. Values are floats, or arrays of N
        values when the simulation ran N designs.
        """
        start = check.as_real("start", start)
        keep = self.t >= start - 1e-12 * max(1.0, abs(start))
        if not np.any(keep):
            raise ValueError(f"start must be at most the last sample time {self.t[-1]!r} s")
        values = {}
        for name, series in self.outputs.items():
            value = np.sqrt(np.mean(series[..., keep] ** 2, axis=-1))
            values[name] = float(value) if np.ndim(value) == 0 else value
        return values


# ------------------------------------------------------------------------ model assembly


def _road_function(road, velocity: float, delays: np.ndarray, tracks=None):
    """``q(t)``: the road heights under the tyres, delayed by ``delays`` (s, shape (m,)).

    Tyre ``i`` runs on track ``tracks[i]`` of the road (:func:`suspension.road.track_of`; all on
    track 0 by default, and a road with one track lies under every tyre). The returned function
    maps times ``t`` (array, s) to heights of shape (len(t), m), m.
    """
    from suspension.road import track_of

    tracks = (0,) * len(delays) if tracks is None else tuple(tracks)
    if not callable(getattr(road, "at_time", None)):
        raise ValueError(
            "road must have an at_time(t, velocity) method giving the height (m) under the front "
            f"tyre at times t (s), as every road of suspension.road has; got {type(road).__name__}"
        )
    roads = [track_of(road, track) for track in tracks]
    if all(item is roads[0] for item in roads):

        def heights(t):
            t = np.asarray(t, dtype=float)
            times = np.concatenate([t - delay for delay in delays])
            values = np.asarray(roads[0].at_time(times, velocity), dtype=float)
            return values.reshape(len(delays), t.size).T

        return heights

    def heights(t):
        t = np.asarray(t, dtype=float)
        columns = [item.at_time(t - delay, velocity) for item, delay in zip(roads, delays)]
        return np.stack([np.asarray(column, dtype=float) for column in columns], axis=-1)

    return heights


# ------------------------------------------------------------------------------- methods


def foh_discretization(A, B, dt: float):
    """Exact discretization of ``x' = A x + B u`` for an input linear between samples.

    Parameters
    ----------
    A : ndarray, shape (..., n, n)
        State matrices (any leading batch axes, e.g. one per design).
    B : ndarray, shape (..., n, m)
        Input matrices.
    dt : float
        Sampling interval, s.

    Returns
    -------
    Phi, G0, G1 : ndarray, shapes (..., n, n), (..., n, m), (..., n, m)
        ``x_{k+1} = Phi x_k + G0 u_k + G1 u_{k+1}``, exact when ``u`` is linear on
        ``[t_k, t_k + dt]`` (first-order hold).
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n, m = B.shape[-2], B.shape[-1]
    batch = np.broadcast_shapes(A.shape[:-2], B.shape[:-2])
    augmented = np.zeros(batch + (n + 2 * m, n + 2 * m))
    augmented[..., :n, :n] = A
    augmented[..., :n, n : n + m] = B
    augmented[..., n : n + m, n + m :] = np.eye(m)
    exponential = scipy.linalg.expm(augmented * dt)
    Phi = exponential[..., :n, :n]
    G1 = exponential[..., :n, n : n + m]
    G2 = exponential[..., :n, n + m :] / dt
    return Phi, G1 - G2, G2


def _exact_states(A, B, q, dt):
    """States of every design at every sample, shape (N, T, n), by the FOH recursion.

    ``q`` holds the road heights, shape (N or 1, T, m).
    """
    Phi, G0, G1 = foh_discretization(A, B, dt)
    N, n = A.shape[0], A.shape[1]
    T = q.shape[1]
    # The road's contribution to every step, for every design at once: (N, T - 1, n).
    drive = q[:, :-1] @ np.swapaxes(G0, 1, 2) + q[:, 1:] @ np.swapaxes(G1, 1, 2)
    states = np.empty((N, T, n))
    states[:, 0] = 0.0
    x = np.zeros((N, 1, n))
    PhiT = np.swapaxes(Phi, 1, 2)  # row-vector form: x_{k+1} = x_k Phi^T + drive_k
    for k in range(T - 1):
        x = np.matmul(x, PhiT)
        x += drive[:, k : k + 1]
        states[:, k + 1] = x[:, 0]
    return states


def _batch_rk45_states(A, B, road_inputs, t, rtol, atol, max_step=np.inf):
    """States of every design by the package's RK45, all designs together (shared steps).

    ``x' = A x + B q(t)``: the road heights ``q`` come from ``road_inputs`` once per step
    attempt for all stage times, shared by the designs
    (:func:`suspension.integrate.solve_rk45_linear`).
    """
    N, n = A.shape[0], A.shape[1]
    solution = solve_rk45_linear(
        A,
        B,
        road_inputs,
        (t[0], t[-1]),
        np.zeros((N, n)),
        t_eval=t,
        rtol=rtol,
        atol=atol,
        max_step=max_step,
    )
    cost = {
        "nfev": solution.nfev * N,
        "n_accepted": solution.n_accepted * N,
        "n_rejected": solution.n_rejected * N,
    }
    return solution.y, cost


class _RoadForcing:
    """The road heights ``q`` (m) at the stage times ``t + c h`` of a step: ``forcing(t, h)``.

    A road made of harmonics (:func:`suspension.road.harmonics_of`, the test the
    frequency-domain solver uses too) is ``q(t) = Re(sum_i z_i)`` with the phasors
    ``z_i = A_i exp(j alpha_i)``,
    ``alpha_i = omega_i t + phi_i`` (per tyre, ``omega_i = 2 pi n_i v``, the rear phase shifted
    by ``omega_i`` times its delay). Inside a step from ``t`` it is the Taylor series

        q(t + tau) = sum_k tau^k Re(sum_i (j omega_i)^k / k! z_i),    k < TERMS,

    whose coefficients (the road's derivatives at ``t`` over ``k!``) are one product per step;
    every attempt then evaluates a polynomial at its stage times, with no cosine at all. The
    series serves steps short enough for its remainder, ``(omega_max h)^TERMS / TERMS!`` of the
    amplitudes, to be below round-off (about 8 ms for the paper's road at 20 m/s); a longer
    step sums ``exp(j omega c h)`` directly. The phasors move on to the next step by the
    rotation ``exp(j omega h)``, recomputed directly every ``RESYNC`` steps so that rounding
    cannot accumulate. It agrees with ``road.at_time`` to about 1e-15 m. Any other road is
    evaluated by ``heights(times)``.
    """

    RESYNC = 128
    TERMS = 24
    GRID_CHUNK = 1 << 20  # complex numbers held at a time by on_grid

    def __init__(self, road, velocity, delays, heights, nodes, tracks=None):
        from suspension.road import harmonics_of, track_of

        self.nodes, self.index = np.unique(np.asarray(nodes, dtype=float), return_inverse=True)
        self.heights = heights
        tracks = (0,) * len(delays) if tracks is None else tuple(tracks)
        per_tyre = [harmonics_of(track_of(road, track)) for track in tracks]
        harmonics = per_tyre[0]
        self.harmonic = all(item is not None for item in per_tyre) and all(
            np.array_equal(item.wavenumbers, harmonics.wavenumbers) for item in per_tyre
        )
        if self.harmonic:  # every tyre's track on the same wavenumbers (one road, or two tracks)
            self.omega = 2.0 * np.pi * np.asarray(harmonics.wavenumbers, dtype=float) * velocity
            phases = np.stack([np.asarray(item.phases, dtype=float) for item in per_tyre])
            self.phase = phases - np.multiply.outer(np.asarray(delays, dtype=float), self.omega)
            self.amplitude = np.stack(
                [np.asarray(item.amplitudes, dtype=float) for item in per_tyre]
            )
            terms = np.arange(self.TERMS)
            factorials = np.array([float(math.factorial(k)) for k in terms])
            series = (1j * self.omega) ** terms[:, None] / factorials[:, None]
            # Re(a z) = [a.real, -a.imag] . [z.real, z.imag]: real products of interleaved views
            self.series = np.ascontiguousarray(np.conj(series)).view(float)  # (terms, 2 H)
            self.exponents = terms.astype(float)
            self.node_powers = self.nodes[:, None] ** self.exponents  # (nodes, terms)
            fastest = float(np.max(np.abs(self.omega), initial=0.0))
            reach = (1e-16 * math.factorial(self.TERMS)) ** (1.0 / self.TERMS)
            self.series_step = reach / fastest if fastest > 0.0 else np.inf
        self.t = None
        self.last_h = None

    def _anchor(self, t):
        alpha = self.omega * t + self.phase  # (tyres, harmonics)
        self.phasors = self.amplitude * np.cos(alpha) + 1j * (self.amplitude * np.sin(alpha))
        self.t, self.advances, self.coefficients = t, 0, None

    def __call__(self, t, h):
        if not self.harmonic:
            return self.heights(t + self.nodes * h)[self.index]
        if t != self.t:
            advanced = (
                self.last_h is not None
                and self.advances < self.RESYNC
                and abs(t - self.t - self.last_h) <= 1e-12 * max(1.0, abs(t))
            )
            if advanced:  # rotate by omega * (the step just taken)
                rotation = np.empty(self.omega.size, dtype=complex)
                np.multiply(self.omega, self.last_h, out=rotation.real)
                np.sin(rotation.real, out=rotation.imag)
                np.cos(rotation.real, out=rotation.real)
                self.phasors *= rotation
                self.t, self.advances, self.coefficients = t, self.advances + 1, None
            else:
                self._anchor(t)
        self.last_h = h
        phasors = self.phasors.view(float).T  # (2 harmonics, tyres), interleaved
        if h <= self.series_step:
            if self.coefficients is None:
                self.coefficients = self.series @ phasors  # (terms, tyres)
            heights = self.node_powers @ (self.coefficients * (h**self.exponents)[:, None])
        else:  # Re(exp(j omega c h) z) = Re(conj(r) z) with r = exp(-j omega c h)
            rotations = np.exp(np.multiply.outer(self.nodes * -h, 1j * self.omega))
            heights = rotations.view(float) @ phasors
        return heights[self.index]  # (times, tyres)

    def on_grid(self, dt, count):
        """Heights at the times ``k dt`` (s), ``k = 0 ... count - 1``: shape (count, tyres), m.

        With ``k = a b + r`` (``b`` about ``sqrt(count)``), ``exp(j omega k dt)`` is
        ``exp(j omega a b dt) exp(j omega r dt)``, so the heights of a tyre are the real part of
        one product ``(a, harmonics) @ (harmonics, b)``: about ``count / b`` times fewer cosines
        than summing the harmonics at every time, taken over the harmonics in chunks so that at
        most about ``GRID_CHUNK`` complex numbers are held at a time. Each tyre is computed on
        its own (and tyres on the same profile in phase only once), so a tyre's heights do not
        depend on the others'. Equal to ``road.at_time`` to about 1e-15 m.
        """
        if not self.harmonic:
            return self.heights(dt * np.arange(count))
        rows = np.concatenate([self.phase, self.amplitude], axis=1)
        distinct, inverse = np.unique(rows, axis=0, return_inverse=True)
        H = self.omega.size
        columns = [self._tyre_on_grid(row[:H], row[H:], dt, count) for row in distinct]
        return np.stack(columns, axis=1)[:, np.ravel(inverse)]

    def _tyre_on_grid(self, phase, amplitude, dt, count):
        """One tyre's heights at ``k dt`` (see :meth:`on_grid`), shape (count,), m."""
        b = max(1, math.isqrt(count - 1) + 1)
        blocks = -(-count // b)
        heights = np.zeros((blocks, b))
        chunk = max(1, self.GRID_CHUNK // (blocks + b))  # harmonics at a time
        for i in range(0, self.omega.size, chunk):
            omega = self.omega[i : i + chunk]
            alpha = np.multiply.outer(dt * b * np.arange(blocks), omega) + phase[i : i + chunk]
            starts = amplitude[i : i + chunk] * np.exp(1j * alpha)  # (blocks, H)
            within = np.exp(1j * np.multiply.outer(omega, dt * np.arange(b)))  # (H, b)
            heights += (starts @ within).real
        return heights.reshape(blocks * b)[:count]


def _integrate_states(method, A, B, heights, t, rtol, atol, max_step=np.inf):
    """States of every design by an adaptive integrator, one design after another.

    ``heights`` holds one road function per design (or one shared by all).
    """
    N, n = A.shape[0], A.shape[1]
    states = np.empty((N, t.size, n))
    cost = {"nfev": 0, "n_accepted": 0, "n_rejected": 0} if method == "rk45" else {"nfev": 0}
    for i in range(N):
        Ai, Bi, road_i = A[i], B[i], heights[i % len(heights)]

        def rhs(time, x, Ai=Ai, Bi=Bi, road_i=road_i):
            return Ai @ x + Bi @ road_i(np.array([time]))[0]

        if method == "rk45":
            solution = solve_rk45(
                rhs, (t[0], t[-1]), np.zeros(n), t_eval=t, rtol=rtol, atol=atol, max_step=max_step
            )
            states[i] = solution.y
            cost["nfev"] += solution.nfev
            cost["n_accepted"] += solution.n_accepted
            cost["n_rejected"] += solution.n_rejected
        else:
            solution = scipy.integrate.solve_ivp(
                rhs,
                (t[0], t[-1]),
                np.zeros(n),
                method="RK45",
                t_eval=t,
                rtol=rtol,
                atol=atol,
                max_step=max_step,
            )
            if not solution.success:
                raise RuntimeError(f"scipy solve_ivp failed: {solution.message}")
            states[i] = solution.y.T
            cost["nfev"] += solution.nfev
    return states, cost


# ------------------------------------------------------------------------------ road events


def step_hint(road, velocity: float, tracks=(0,)) -> float:
    """The longest step (s) with which no event of the road is stepped over.

    The smallest ``step_hint(velocity)`` of the road's tracks under the car (a bump's or a
    pothole's, :meth:`suspension.road.BumpRoad.step_hint`); ``inf`` for a road without events,
    such as a sum of harmonics, whose input never stops changing.
    """
    from suspension.road import track_of

    hints = [getattr(track_of(road, track), "step_hint", None) for track in sorted(set(tracks))]
    return min((float(hint(velocity)) for hint in hints if callable(hint)), default=np.inf)


def _resolve_events(road, vehicle, velocity, duration, dt, method, max_step) -> float:
    """The largest step of an adaptive method over ``road``: ``max_step``, shortened to the
    road's step hint; ``ValueError`` when that is not possible (see :func:`simulate`)."""
    from suspension.integrate import MAX_ATTEMPTS

    hint = step_hint(road, velocity, vehicle.input_tracks)
    if not np.isfinite(hint):
        return max_step
    if method == "exact":
        if dt > hint:
            raise ValueError(
                f"dt = {dt!r} s would sample the road's shortest event ({type(road).__name__}, "
                f"crossed in {2 * hint:.3g} s at {velocity:g} m/s) fewer than twice: the exact "
                f"method would miss it; use dt <= {hint:.3g} s"
            )
        return max_step
    steps = duration / hint
    if steps > MAX_ATTEMPTS:
        raise ValueError(
            f"the road's shortest event ({type(road).__name__}, crossed in {2 * hint:.3g} s at "
            f"{velocity:g} m/s) needs steps of at most {hint:.3g} s so that method {method!r} "
            f"does not step over it: {steps:.3g} steps over duration = {duration:g} s, above "
            f"the bound of {MAX_ATTEMPTS}; use method='exact' (dt <= {hint:.3g} s) or a "
            "shorter run"
        )
    return min(max_step, hint)


# ------------------------------------------------------------------------------ simulate


def simulate(
    car,
    road,
    velocity: float | None,
    duration: float,
    dt: float,
    method: str = "rk45",
    rtol: float = 1e-6,
    atol: float = 1e-9,
    designs=None,
    max_step: float = np.inf,
    *,
    outputs=None,
    weighting=None,
    wheelbase_delay: bool = True,
    parameters=None,
) -> SimulationResult:
    """Drive a car over a road from rest and record its outputs.

    Parameters
    ----------
    car : vehicle model or LinearVehicle
        The model (``QuarterCar``, ``HalfCar``, ``SeatedHalfCar``, or a description). A
        QuarterCar has one input, the road under its tyre (the front one).
    road : road with at_time(t, velocity)
        Anything with ``at_time(t, velocity)`` giving the road height (m) under the front tyre
        at times ``t`` (s): every road of :mod:`suspension.road`.
    velocity : float or None
        Forward speed, m/s (> 0); ``None`` uses ``road.velocity`` (a RandomRoad has one).
    duration : float
        Length of the run, s.
    dt : float
        Output sampling interval, s: results at ``t = 0, dt, 2 dt, ...`` up to ``duration``.
        For ``"exact"`` it is also the step of the first-order hold of the road; the adaptive
        methods choose their own steps and use ``dt`` only for output.
    method : {"rk45", "scipy", "exact"}
        Own Dormand-Prince RK45, scipy's ``solve_ivp`` RK45, or exact discretization with a
        first-order hold of the road (see the module notes).
    rtol, atol : float
        Relative and absolute tolerances of the adaptive methods (``atol`` in state units: m,
        rad, m/s, rad/s); ignored by ``"exact"``.
    designs : array_like, shape (N, P), optional
        Rows of ``parameters`` values replacing those of the car (by default ``(k3, k4, c1,
        c2)`` in N/m, N/m, N s/m, N s/m for a half-car). ``"exact"`` runs them all together
        (vectorized recursion); ``"rk45"`` too, with one step size shared by all designs and
        controlled by the worst of them (:func:`suspension.integrate.solve_rk45_linear`): every
        output then lies within ``1e-4`` of its peak, and every RMS within ``1e-5``
        (relative), of the design's own integration at the default tolerances (tested against
        ``"scipy"``). ``"scipy"`` runs the designs one after another, as does ``"rk45"`` for
        designs whose tyres meet the road at different delays (different wheelbases). Without
        ``designs`` ``"rk45"`` is the one-design :func:`suspension.integrate.solve_rk45`.
    max_step : float
        Largest step of the adaptive methods, s (default unlimited); ignored by ``"exact"``.
        Starting from rest on a flat road the error estimate is zero, the step grows tenfold per
        step, and an integrator could step over an isolated event (a bump, a pothole) entirely.
        So a road with events gives a *step hint* (its ``step_hint(velocity)``, half the
        shortest crossing time, :func:`step_hint`), and the adaptive methods never step longer
        than it: the event is resolved. A run that this would make longer than the
        integrator's bound on steps is refused with a ``ValueError``, as is an ``"exact"`` run
        whose samples ``dt`` would fall on either side of an event.
    outputs : sequence of str, optional, keyword-only
        Outputs to record (car outputs and weighted ones); by default all.
    weighting : mapping, optional, keyword-only
        Weighted outputs ``{name: (base_output, comfort.Weighting)}``, filtered by the digital
        weighting filter (:func:`suspension.comfort.wk_filter`); a weighting may be given by its
        registry name (``"Wf"``). By default the comfort weighting
        (:func:`suspension.comfort.comfort_weighting`, ISO 2631-1 Wk) of each of the car's
        comfort outputs (``body_acceleration_wk``, and ``seat_acceleration_wk`` for a car with
        a seat) when ``dt`` is below its :func:`suspension.comfort.max_dt` (0.04 s); ``{}`` for
        none.
    wheelbase_delay : bool, keyword-only
        Delay the inputs behind the front one by ``offset / velocity`` (default) or feed all
        tyres in phase.
    parameters : sequence of str, optional, keyword-only
        Names of the columns of ``designs`` (any parameters of the car).

    Returns
    -------
    SimulationResult
        ``t``, ``states`` and the outputs (for a HalfCar: ``body_displacement``, ``pitch``,
        ``body_acceleration``, ``pitch_acceleration``, ``travel_front``, ``travel_rear``,
        ``tyre_force_front``, ``tyre_force_rear``; for a QuarterCar: ``body_displacement``,
        ``body_acceleration``, ``travel``, ``tyre_force``), plus the weighted ones.
    """
    velocity = check.velocity(velocity, getattr(road, "velocity", None))
    duration = check.positive("duration", duration, "s")
    dt = check.positive("dt", dt, "s")
    if dt > duration:
        raise ValueError(f"dt must not exceed duration = {duration!r} s, got {dt!r} s")
    if method not in METHODS:
        raise ValueError(f"method must be one of {list(METHODS)}, got {method!r}")
    rtol = check.positive("rtol", rtol)
    atol = check.positive("atol", atol)
    if max_step != np.inf:
        max_step = check.positive("max_step", max_step, "s")

    vehicle = as_vehicle(car, designs, parameters)
    max_step = _resolve_events(road, vehicle, velocity, duration, dt, method, max_step)
    if weighting is None:
        default = default_weighted_outputs(vehicle.comfort_outputs)
        weighting = default if dt < max_dt(comfort_weighting()) else {}
    extra = check_weighting(weighting, vehicle.outputs, time_domain=True)
    names = check.output_names(outputs, vehicle.outputs + tuple(extra))
    A, B, C_out, D_out = vehicle.state_space_arrays()
    delays = vehicle.delays(velocity, wheelbase_delay)
    shared = bool(np.all(delays == delays[:1]))
    heights = [
        _road_function(road, velocity, row, vehicle.input_tracks)
        for row in (delays[:1] if shared else delays)
    ]
    t = dt * np.arange(int(np.floor(duration / dt + 1e-9)) + 1)
    roads = [
        _RoadForcing(road, velocity, row, road_of, DORMAND_PRINCE.C[1:], vehicle.input_tracks)
        for row, road_of in zip(delays[:1] if shared else delays, heights)
    ]
    q = np.stack([road_of.on_grid(dt, t.size) for road_of in roads])  # (N or 1, T, m)

    if method == "exact":
        states = _exact_states(A, B, q, dt)
        cost = {"steps": (t.size - 1) * A.shape[0]}
    elif method == "rk45" and vehicle.batched and shared:
        states, cost = _batch_rk45_states(A, B, roads[0], t, rtol, atol, max_step)
    else:
        states, cost = _integrate_states(method, A, B, heights, t, rtol, atol, max_step)

    # y = C x + D q for every design and time: (N, T, p).
    values = states @ np.swapaxes(C_out, 1, 2) + q @ np.swapaxes(D_out, 1, 2)
    series = {name: values[:, :, r] for r, name in enumerate(vehicle.outputs)}
    for name, (base, weight) in extra.items():
        series[name] = wk_filter(series[base], dt, weight)
    outputs = {name: series[name] for name in names}
    if not vehicle.batched:
        states = states[0]
        outputs = {name: series[0] for name, series in outputs.items()}
    q = q[0] if shared else q
    for array in (t, states, q, *outputs.values()):
        array.setflags(write=False)
    return SimulationResult(
        t=t,
        states=states,
        outputs=MappingProxyType(outputs),
        road=q,
        state_names=vehicle.states,
        method=method,
        cost=MappingProxyType(cost),
    )
