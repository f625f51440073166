"""Time-domain simulation of a car driving over a road, by three independent methods.

The car is the linear system ``x' = A x + B q(t)``, ``y = C x + D q(t)`` of its
:meth:`state_space` (state ``x = (z, z')``, road heights ``q`` under the tyres). The road height
is evaluated at any time ``t`` -- the paper's GenerateRoadSignalAtTime -- as ``q1(t) = h(v t)``
under the front tyre and, for a half-car, ``q2(t) = q1(t - (a + b) / v)`` under the rear one.
The rear tyre starts ``a + b`` metres behind the front one, on the part of the profile with
negative ``x`` (a harmonic road extends both ways).

Methods
-------
``"rk45"``
    The package's own adaptive Dormand-Prince integrator (:func:`suspension.integrate.solve_rk45`)
    with ``rtol`` and ``atol``, output at the sample times by its dense output. A batch of
    designs is integrated together, with a shared step (:func:`solve_rk45_batch`).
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

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import scipy.integrate
import scipy.linalg

from suspension import _validation as check
from suspension.comfort import wk_filter
from suspension.half_car import HalfCar, check_designs
from suspension.integrate import DORMAND_PRINCE, solve_rk45, solve_rk45_batch
from suspension.linear import second_order_to_state_space
from suspension.quarter_car import QuarterCar

__all__ = ["SimulationResult", "simulate", "foh_discretization", "METHODS"]

METHODS = ("rk45", "scipy", "exact")
"""Simulation methods accepted by :func:`simulate`."""

_WK_MAX_DT = 0.04  # the digital Wk filter needs a Nyquist frequency above 12.5 Hz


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
    road : ndarray, shape (T, m)
        Road heights under the tyres (front[, rear]) at the sample times, m.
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


def _models(car, designs):
    """Batched ``A, B, C, D`` (leading axis: design) and the names of the car."""
    if isinstance(car, QuarterCar):
        if designs is not None:
            raise ValueError(
                "designs (rows of k3, k4, c1, c2) only apply to a HalfCar; for a QuarterCar "
                "use car.replace(...) per design"
            )
        system = car.state_space()
        return (system.A[None], system.B[None], system.C[None], system.D[None],
                system.states, system.outputs)
    if not isinstance(car, HalfCar):
        raise ValueError(f"car must be a QuarterCar or a HalfCar, got {type(car).__name__}")
    system = car.state_space()
    rows = car.design[None, :] if designs is None else check_designs(designs)
    M, C, K, F = car.design_matrices(rows)
    S0, S1, S2, D = car.output_matrices()
    n = M.shape[0]
    A = np.empty((rows.shape[0], 2 * n, 2 * n))
    B = np.empty((rows.shape[0], 2 * n, F.shape[1]))
    for i in range(rows.shape[0]):
        A[i], B[i] = second_order_to_state_space(M, C[i], K[i], F)
    C_out = np.concatenate([np.broadcast_to(S0, (rows.shape[0],) + S0.shape),
                            np.broadcast_to(S1, (rows.shape[0],) + S1.shape)], axis=2)
    C_out = C_out + S2 @ A[:, n:, :]
    D_out = D + S2 @ B[:, n:, :]
    return A, B, C_out, D_out, system.states, system.outputs


def _tyre_delays(car, velocity):
    """How long after the front tyre each tyre meets a point of the road, s."""
    if isinstance(car, QuarterCar):
        return (0.0,)
    return (0.0, (car.a + car.b) / velocity)


def _road_function(car, road, velocity):
    """``q(t)``: the road heights under the tyres at times ``t`` (array), shape (len(t), m)."""
    if not hasattr(road, "at_time"):
        raise ValueError(
            f"road must have an at_time(t, velocity) method (a HarmonicRoad or a RandomRoad), "
            f"got {type(road).__name__}"
        )
    if isinstance(car, QuarterCar):
        return lambda t: np.asarray(road.at_time(t, velocity), dtype=float).reshape(-1, 1)
    delay = _tyre_delays(car, velocity)[1]

    def heights(t):
        t = np.asarray(t, dtype=float)
        both = np.asarray(road.at_time(np.concatenate([t, t - delay]), velocity), dtype=float)
        return both.reshape(2, t.size).T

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
    """States of every design at every sample, shape (N, T, n), by the FOH recursion."""
    Phi, G0, G1 = foh_discretization(A, B, dt)
    N, n = A.shape[0], A.shape[1]
    T = q.shape[0]
    # The road's contribution to every step, for every design at once: (N, T - 1, n).
    drive = q[:-1] @ np.swapaxes(G0, 1, 2) + q[1:] @ np.swapaxes(G1, 1, 2)
    states = np.empty((N, T, n))
    states[:, 0] = 0.0
    x = np.zeros((N, 1, n))
    PhiT = np.swapaxes(Phi, 1, 2)  # row-vector form: x_{k+1} = x_k Phi^T + drive_k
    for k in range(T - 1):
        x = np.matmul(x, PhiT)
        x += drive[:, k : k + 1]
        states[:, k + 1] = x[:, 0]
    return states


def _batch_rk45_states(A, B, road_forcing, t, rtol, atol, max_step=np.inf):
    """States of every design by the package's RK45, all designs together (shared steps).

    ``x' = A x + B q(t)``: the road term ``B q`` comes from ``road_forcing`` once per step
    attempt for all stage times and designs (:func:`suspension.integrate.solve_rk45_batch`).
    """
    N, n = A.shape[0], A.shape[1]
    A_T = np.ascontiguousarray(np.swapaxes(A, 1, 2))  # row-vector form: x A^T

    def state_part(time, x):
        return np.matmul(x[:, None, :], A_T)[:, 0]

    solution = solve_rk45_batch(state_part, (t[0], t[-1]), np.zeros((N, n)), t_eval=t,
                                rtol=rtol, atol=atol, max_step=max_step, forcing=road_forcing)
    cost = {"nfev": solution.nfev * N, "n_accepted": solution.n_accepted * N,
            "n_rejected": solution.n_rejected * N}
    return np.array(solution.y), cost


class _RoadForcing:
    """``B q`` at the stage times ``t + c h`` of a step, every design: ``forcing(t, h)``.

    A road made of harmonics (``wavenumbers``, ``amplitudes``, ``phases``; a RandomRoad's
    ``harmonics``) is summed by angle addition: with ``alpha_i = omega_i t + phi_i`` (per tyre,
    ``omega_i = 2 pi n_i v``, the rear phase shifted by ``omega_i`` times its delay) and the
    phasors ``z_i = A_i exp(j alpha_i)``,

        sum_i A_i cos(alpha_i + omega_i c h) = Re(exp(j omega c h) @ z),

    so only the small angles ``omega c h`` are evaluated each step (a sine or cosine of a small
    angle is several times cheaper than of ``alpha``, which reaches thousands of radians), and
    ``z`` moves on to the next step by the same rotation, recomputed directly every ``RESYNC``
    steps so that rounding cannot accumulate. It agrees with ``road.at_time`` to about 1e-15 m.
    Any other road is evaluated by ``heights(times)``.
    """

    RESYNC = 128

    def __init__(self, road, velocity, delays, heights, B, nodes):
        self.shape = (len(nodes),) + B.shape[:2]
        self.B_rows = np.ascontiguousarray(np.transpose(B, (2, 0, 1))).reshape(B.shape[2], -1)
        self.nodes, self.index = np.unique(np.asarray(nodes, dtype=float), return_inverse=True)
        dopri = np.array([0.2, 0.3, 0.8, 8.0 / 9.0, 1.0])
        self.dopri_nodes = self.nodes.shape == dopri.shape and bool(
            np.all(np.abs(self.nodes - dopri) <= 1e-15))
        self.heights = heights
        harmonics = getattr(road, "harmonics", road)
        self.harmonic = all(hasattr(harmonics, name)
                            for name in ("wavenumbers", "amplitudes", "phases"))
        if self.harmonic:
            self.omega = 2.0 * np.pi * np.asarray(harmonics.wavenumbers, dtype=float) * velocity
            self.phase = (np.asarray(harmonics.phases, dtype=float)[None, :]
                          - np.multiply.outer(np.asarray(delays, dtype=float), self.omega))
            self.amplitude = np.asarray(harmonics.amplitudes, dtype=float)
            self.j_omega = 1j * self.omega
        self.t = None
        self.last_h = None

    def _anchor(self, t):
        alpha = self.omega * t + self.phase  # (tyres, harmonics)
        self.phasors = (self.amplitude * np.cos(alpha) + 1j * (self.amplitude * np.sin(alpha))).T
        self.t, self.advances = t, 0

    def __call__(self, t, h):
        if not self.harmonic:
            return self._times_B(self.heights(t + self.nodes * h))
        if t != self.t:
            advanced = (self.last_h is not None and self.advances < self.RESYNC
                        and abs(t - self.t - self.last_h) <= 1e-12 * max(1.0, abs(t)))
            if advanced:  # rotate by omega * (the step just taken): the node c = 1
                self.phasors = self.phasors * self.last_rotations[-1][:, None]
                self.t, self.advances = t, self.advances + 1
            else:
                self._anchor(t)
        self.last_h = h
        self.last_rotations = self._rotations(h)
        return self._times_B((self.last_rotations @ self.phasors).real)  # heights (times, tyres)

    def _rotations(self, h):
        """``exp(j omega c h)`` for the distinct nodes ``c``, shape (nodes, harmonics).

        For Dormand-Prince's nodes 1/5, 3/10, 4/5, 8/9, 1 from two exponentials only,
        ``exp(j omega h / 10)`` and ``exp(-j omega h / 9)``, by products (three times faster,
        equal to about 1e-15).
        """
        if not self.dopri_nodes:
            return np.exp(np.multiply.outer(self.nodes * h, self.j_omega))
        tenth = np.exp((0.1 * h) * self.j_omega)
        out = np.empty((5, tenth.size), dtype=complex)
        np.multiply(tenth, tenth, out=out[0])  # c = 2/10
        np.multiply(out[0], tenth, out=out[1])  # 3/10
        np.multiply(out[0], out[0], out=out[2])
        out[2] *= out[2]  # 8/10
        np.multiply(out[2], out[0], out=out[4])  # 10/10
        np.multiply(out[4], np.exp((-h / 9.0) * self.j_omega), out=out[3])  # 1 - 1/9
        return out

    def _times_B(self, q):
        """``B q`` for every design at every stage: (stages, N, n) from heights (times, m)."""
        return (q[self.index] @ self.B_rows).reshape(self.shape)


def _integrate_states(method, A, B, heights, t, rtol, atol, max_step=np.inf):
    """States of every design by an adaptive integrator, one design after another."""
    N, n = A.shape[0], A.shape[1]
    states = np.empty((N, t.size, n))
    cost = {"nfev": 0, "n_accepted": 0, "n_rejected": 0} if method == "rk45" else {"nfev": 0}
    for i in range(N):
        Ai, Bi = A[i], B[i]

        def rhs(time, x, Ai=Ai, Bi=Bi):
            return Ai @ x + Bi @ heights(np.array([time]))[0]

        if method == "rk45":
            solution = solve_rk45(rhs, (t[0], t[-1]), np.zeros(n), t_eval=t, rtol=rtol, atol=atol,
                                  max_step=max_step)
            states[i] = solution.y
            cost["nfev"] += solution.nfev
            cost["n_accepted"] += solution.n_accepted
            cost["n_rejected"] += solution.n_rejected
        else:
            solution = scipy.integrate.solve_ivp(
                rhs, (t[0], t[-1]), np.zeros(n), method="RK45", t_eval=t, rtol=rtol, atol=atol,
                max_step=max_step,
            )
            if not solution.success:
                raise RuntimeError(f"scipy solve_ivp failed: {solution.message}")
            states[i] = solution.y.T
            cost["nfev"] += solution.nfev
    return states, cost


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
) -> SimulationResult:
    """Drive a car over a road from rest and record its outputs.

    Parameters
    ----------
    car : QuarterCar or HalfCar
        The model. A QuarterCar has one input, the road under its tyre (the front one).
    road : HarmonicRoad or RandomRoad
        Anything with ``at_time(t, velocity)`` giving the road height (m) under the front tyre
        at times ``t`` (s).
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
    designs : array_like, shape (N, 4), optional
        ``(k3, k4, c1, c2)`` rows (N/m, N/m, N s/m, N s/m) replacing those parameters of a
        HalfCar. ``"exact"`` runs them all together (vectorized recursion); ``"rk45"`` too,
        with one step size shared by all designs and controlled by the worst of them
        (:func:`suspension.integrate.solve_rk45_batch`): every output then lies within
        ``1e-4`` of its peak, and every RMS within ``1e-5`` (relative), of the design's own
        integration at the default tolerances (tested against ``"scipy"``). ``"scipy"`` runs
        the designs one after another. Without ``designs`` ``"rk45"`` is the one-design
        :func:`suspension.integrate.solve_rk45`.
    max_step : float
        Largest step of the adaptive methods, s (default unlimited); ignored by ``"exact"``.
        Set it below the duration of an isolated event, such as a single bump met after a flat
        stretch: starting from rest on a flat road the error estimate is zero, the step grows
        tenfold per step, and without a limit the integrator can step over the bump entirely.

    Returns
    -------
    SimulationResult
        ``t``, ``states`` and the outputs of ``car.state_space()`` (for a HalfCar:
        ``body_displacement``, ``pitch``, ``body_acceleration``, ``pitch_acceleration``,
        ``travel_front``, ``travel_rear``, ``tire_force_front``, ``tire_force_rear``; for a
        QuarterCar: ``body_displacement``, ``body_acceleration``, ``travel``, ``tire_force``),
        plus ``body_acceleration_wk``, the body acceleration through the digital ISO 2631-1 Wk
        filter (:func:`suspension.comfort.wk_filter`), when ``dt < 0.04 s``.
    """
    if velocity is None:
        velocity = getattr(road, "velocity", None)
        if velocity is None:
            raise ValueError("velocity (m/s, > 0) is needed for a road without its own velocity")
    velocity = check.velocity(velocity)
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

    A, B, C_out, D_out, state_names, output_names = _models(car, designs)
    heights = _road_function(car, road, velocity)
    t = dt * np.arange(int(np.floor(duration / dt + 1e-9)) + 1)
    q = heights(t)

    if method == "exact":
        states = _exact_states(A, B, q, dt)
        cost = {"steps": (t.size - 1) * A.shape[0]}
    elif method == "rk45" and designs is not None:
        forcing = _RoadForcing(road, velocity, _tyre_delays(car, velocity), heights, B,
                               DORMAND_PRINCE.C[1:])
        states, cost = _batch_rk45_states(A, B, forcing, t, rtol, atol, max_step)
    else:
        states, cost = _integrate_states(method, A, B, heights, t, rtol, atol, max_step)

    # y = C x + D q for every design and time: (N, T, p).
    values = states @ np.swapaxes(C_out, 1, 2) + q @ np.swapaxes(D_out, 1, 2)
    outputs = {name: values[:, :, r] for r, name in enumerate(output_names)}
    if dt < _WK_MAX_DT:
        outputs["body_acceleration_wk"] = wk_filter(outputs["body_acceleration"], dt)
    if designs is None:
        states = states[0]
        outputs = {name: series[0] for name, series in outputs.items()}
    for array in (t, states, q, *outputs.values()):
        array.setflags(write=False)
    return SimulationResult(
        t=t,
        states=states,
        outputs=MappingProxyType(outputs),
        road=q,
        state_names=tuple(state_names),
        method=method,
        cost=MappingProxyType(cost),
    )
