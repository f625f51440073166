"""Steady-state response to a harmonic road, computed exactly in the frequency domain.

A linear car driven at speed ``v`` over ``h(x) = sum_i A_i cos(2 pi n_i x + phi_i)`` settles into
a sum of harmonics at the temporal frequencies ``f_i = n_i v``. At each of them the displacements
``z`` follow from one small complex linear system::

    (K - w^2 M + j w C) Z = F Q,      w = 2 pi f_i,
    Q = (1, exp(-j w (a + b) / v))    (front and rear road height; just 1 for a quarter-car)

and every output is a fixed combination ``Y = (S0 + j w S1 - w^2 S2) Z + D Q`` of them (see
:meth:`HalfCar.output_matrices <suspension.half_car.HalfCar.output_matrices>`). With the complex
road amplitude ``a_i = A_i exp(j phi_i)`` the output is ``Re(Y_i a_i exp(j w t))`` and its RMS is

    rms = sqrt( sum_i |Y_i a_i|^2 / 2 ).

This is exact -- no time step, no transient, no statistics -- and cheap: for many designs at once
the systems for all designs and harmonics are solved together by array arithmetic
(:func:`solve_batched`), which is what makes the optimizer fast.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from suspension import _validation as check
from suspension.half_car import HALF_CAR_OUTPUTS, HalfCar
from suspension.quarter_car import QUARTER_CAR_OUTPUTS, QuarterCar

# Number of (design, harmonic) systems solved at once: it bounds the memory (about 16 n^2
# bytes per system) and keeps the working arrays in the processor cache.
_MAX_SYSTEMS = 2**13

Weighting = Mapping[str, tuple[str, Callable[[np.ndarray], np.ndarray]]]
"""A frequency weighting: ``{new_name: (base_output, gain)}``; ``gain(f_hz)`` returns the gain of
each harmonic (real or complex, dimensionless), e.g. an ISO 2631-1 ``|Wk(f)|``."""


@dataclass(frozen=True)
class _Model:
    """What the frequency-domain solver needs of a car, for one or many designs."""

    M: np.ndarray  # (n, n)
    C: np.ndarray  # (N, n, n)
    K: np.ndarray  # (N, n, n)
    F: np.ndarray  # (n, m)
    S0: np.ndarray  # (p, n)
    S1: np.ndarray  # (p, n)
    S2: np.ndarray  # (p, n)
    D: np.ndarray  # (p, m)
    outputs: tuple[str, ...]
    wheelbase: float | None  # None for a single-input car


def _model(car, designs) -> _Model:
    """Gather the matrices of ``car`` (a QuarterCar or a HalfCar), for ``designs`` if given."""
    if isinstance(car, QuarterCar):
        if designs is not None:
            raise ValueError(
                "designs (rows of k3, k4, c1, c2) only apply to a HalfCar; for a QuarterCar use "
                "car.replace(...) per design"
            )
        M, C, K, F = car.matrices()
        S0, S1, S2, D = car.output_matrices()
        return _Model(M, C[None], K[None], F, S0, S1, S2, D, QUARTER_CAR_OUTPUTS, None)
    if not isinstance(car, HalfCar):
        raise ValueError(f"car must be a QuarterCar or a HalfCar, got {type(car).__name__}")
    chosen = car.design[None, :] if designs is None else designs
    M, C, K, F = car.design_matrices(chosen)
    S0, S1, S2, D = car.output_matrices()
    return _Model(M, C, K, F, S0, S1, S2, D, HALF_CAR_OUTPUTS, car.a + car.b)


def _harmonics_of(road):
    """Distinct wavenumbers (cycles/m) and complex amplitudes (m) of a harmonic road."""
    source = getattr(road, "harmonics", road)
    if not hasattr(source, "complex_amplitudes"):
        raise ValueError(
            f"road must be a HarmonicRoad or a RandomRoad, got {type(road).__name__}"
        )
    return source.complex_amplitudes()


def _elimination_order(pattern: np.ndarray) -> list[int]:
    """Pivot order that creates no fill-in for the car matrices: fewest non-zeros first.

    For the half-car the wheels (coupled only to the body) are eliminated before bounce and
    pitch, which reduces the 4x4 solve to a 2x2 one on the body.
    """
    return sorted(range(pattern.shape[0]), key=lambda i: (int(pattern[i].sum()), i))


def _eliminate(entries: dict, rhs: list, row_scale: list, order: list[int]):
    """Gaussian elimination on a dict of batch arrays ``entries[i, j]``, without pivoting.

    Returns the solution as a list of batch arrays and a boolean batch array flagging systems
    whose pivot fell below ``1e-6`` of its row scale (they are re-solved with pivoting).
    """
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # A zero pivot gives inf or nan here; those systems are flagged and solved again.
        return _eliminate_unchecked(entries, rhs, row_scale, order)


def _eliminate_unchecked(entries: dict, rhs: list, row_scale: list, order: list[int]):
    U = dict(entries)
    y = list(rhs)
    doubtful = False
    remaining = list(order)
    for k in order:
        remaining.remove(k)
        pivot = U[k, k]
        doubtful = doubtful | (np.abs(pivot) <= 1e-6 * row_scale[k])
        inverse = 1.0 / pivot
        for i in remaining:
            if (i, k) not in U:
                continue
            factor = U.pop((i, k)) * inverse
            for j in remaining:
                if (k, j) in U:
                    update = factor * U[k, j]
                    U[i, j] = U[i, j] - update if (i, j) in U else -update
            y[i] = y[i] - factor * y[k]
    x: list = [None] * len(order)
    for position in range(len(order) - 1, -1, -1):
        k = order[position]
        total = y[k]
        for j in order[position + 1 :]:
            if (k, j) in U:
                total = total - U[k, j] * x[j]
        x[k] = total / U[k, k]
    return x, doubtful


def solve_batched(A: np.ndarray, b: np.ndarray, pattern: np.ndarray | None = None) -> np.ndarray:
    """Solve many small systems ``A x = b`` at once by Gaussian elimination on arrays.

    Each entry ``A[i, j]`` is an array over the batch (designs x harmonics, say), so every step
    of the elimination is one vectorized operation on the whole batch instead of one LAPACK call
    per system. Entries that ``pattern`` marks as structurally zero are skipped, and the pivots
    are taken in an order that keeps them zero. Systems with a pivot below ``1e-6`` of its row's
    size (nearly singular, or needing row exchanges) are solved again by ``numpy.linalg.solve``
    with partial pivoting; a singular system gives ``inf``.

    Parameters
    ----------
    A : ndarray, shape (n, n, ...)
        The matrices, batch axes last (complex or real).
    b : ndarray, shape (n, ...)
        The right-hand sides, broadcastable against ``A[0, 0]``.
    pattern : ndarray of bool, shape (n, n), optional
        ``True`` where ``A`` may be non-zero; by default every entry.

    Returns
    -------
    ndarray, shape (n, ...)
        The solutions ``x``.
    """
    A = np.asarray(A)
    b = np.asarray(b)
    n = A.shape[0]
    batch = np.broadcast_shapes(A.shape[2:], b.shape[1:])
    nonzero = np.ones((n, n), dtype=bool) if pattern is None else np.asarray(pattern, dtype=bool)
    dtype = np.result_type(A, b, 1.0)
    entries = {
        (i, j): np.broadcast_to(A[i, j], batch).astype(dtype)
        for i in range(n)
        for j in range(n)
        if nonzero[i, j]
    }
    rhs = [np.broadcast_to(b[i], batch).astype(dtype) for i in range(n)]
    row_scale = [np.sum(np.abs(A[i]), axis=0) for i in range(n)]
    return _finish(entries, rhs, row_scale, _elimination_order(nonzero), batch)


def _finish(entries, rhs, row_scale, order, batch) -> np.ndarray:
    """Eliminate, then re-solve the doubtful systems with pivoting."""
    x, doubtful = _eliminate(entries, rhs, row_scale, order)
    solution = np.stack([np.broadcast_to(xi, batch) for xi in x])
    bad = np.broadcast_to(doubtful, batch) | ~np.all(np.isfinite(solution), axis=0)
    if np.any(bad):
        n = len(order)
        zero = np.zeros(batch, dtype=solution.dtype)
        full = np.stack(
            [np.stack([entries.get((i, j), zero) for j in range(n)]) for i in range(n)]
        )
        b = np.stack([np.broadcast_to(r, batch) for r in rhs])
        solution[:, bad] = _solve_with_pivoting(
            np.moveaxis(full, (0, 1), (-2, -1))[bad], np.moveaxis(b, 0, -1)[bad]
        )
    return solution


def _solve_with_pivoting(matrices: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """``numpy.linalg.solve`` on a stack of systems; ``inf`` where a matrix is singular."""
    try:
        return np.linalg.solve(matrices, rhs[..., None])[..., 0].T
    except np.linalg.LinAlgError:
        out = np.full((matrices.shape[-1], matrices.shape[0]), np.inf, dtype=matrices.dtype)
        for index in range(matrices.shape[0]):
            try:
                out[:, index] = np.linalg.solve(matrices[index], rhs[index])
            except np.linalg.LinAlgError:
                pass  # singular: an undamped resonance, the steady state is unbounded
        return out


def _rear_phasor(omega: np.ndarray, model: _Model, velocity, wheelbase_delay: bool):
    """``Q`` per harmonic, shape (m, H): ``(1,)`` or ``(1, exp(-j w L / v))``."""
    if model.wheelbase is None:
        return np.ones((1, omega.size), dtype=complex)
    if wheelbase_delay:
        delay = model.wheelbase / velocity
        return np.stack([np.ones(omega.size, dtype=complex), np.exp(-1j * omega * delay)])
    return np.ones((2, omega.size), dtype=complex)


def _responses_chunk(model: _Model, omega: np.ndarray, Q: np.ndarray, rows) -> np.ndarray:
    """Complex outputs ``rows`` for every design and harmonic, shape (len(rows), N, H)."""
    n = model.M.shape[0]
    N = model.K.shape[0]
    batch = (N, omega.size)
    w = omega[None, :]
    w2 = w**2
    pattern = (model.M != 0) | np.any(model.K != 0, axis=0) | np.any(model.C != 0, axis=0)
    # Entries of the dynamic stiffness K - w^2 M + j w C, each an (N, H) array, and the size of
    # each row, sum_j |K_ij| + w^2 |M_ij| + w |C_ij|, against which the pivots are judged.
    entries = {}
    for i, j in zip(*np.nonzero(pattern)):
        entry = np.empty(batch, dtype=complex)
        entry.real = model.K[:, i, j][:, None] - model.M[i, j] * w2
        entry.imag = model.C[:, i, j][:, None] * w
        entries[int(i), int(j)] = entry
    size_K = np.abs(model.K).sum(axis=2)  # (N, n)
    size_C = np.abs(model.C).sum(axis=2)
    size_M = np.abs(model.M).sum(axis=1)  # (n,)
    row_scale = [
        size_K[:, i][:, None] + size_M[i] * w2 + size_C[:, i][:, None] * w for i in range(n)
    ]
    forcing = model.F @ Q  # (n, H)
    rhs = [np.broadcast_to(forcing[i][None, :], batch) for i in range(n)]
    Z = _finish(entries, rhs, row_scale, _elimination_order(pattern), batch)  # (n, N, H)
    out = np.empty((len(rows), N, omega.size), dtype=complex)
    for r, row in enumerate(rows):
        direct = model.D[row] @ Q  # (H,)
        out[r] = direct if np.any(direct != 0) else 0.0
        for j in range(n):
            s0, s1, s2 = model.S0[row, j], model.S1[row, j], model.S2[row, j]
            if s0 == 0 and s1 == 0 and s2 == 0:
                continue
            gain = (s0 - s2 * omega**2) + 1j * (s1 * omega) if s1 or s2 else s0
            out[r] += gain * Z[j]
    return out


def _check_velocity(velocity, road):
    return check.velocity(velocity, getattr(road, "velocity", None))


def _check_weighting(weighting, outputs: tuple[str, ...]) -> dict:
    if weighting is None:
        return {}
    if not isinstance(weighting, Mapping):
        raise ValueError(
            "weighting must map a new output name to (base_output, gain function of f in Hz), "
            f"got {type(weighting).__name__}"
        )
    checked = {}
    for name, entry in weighting.items():
        if name in outputs:
            raise ValueError(f"weighted output name {name!r} clashes with an output of the car")
        if not (isinstance(entry, tuple) and len(entry) == 2 and callable(entry[1])):
            raise ValueError(
                f"weighting[{name!r}] must be a pair (base_output, gain function), got {entry!r}"
            )
        if entry[0] not in outputs:
            raise ValueError(
                f"weighting[{name!r}] base output must be one of {list(outputs)}, got {entry[0]!r}"
            )
        checked[name] = entry
    return checked


def batched_frequency_response(
    car,
    frequencies_hz,
    velocity: float | None = None,
    designs=None,
    outputs=None,
    wheelbase_delay: bool = True,
) -> dict[str, np.ndarray]:
    """Complex response of each output to a unit road height at the front tyre, for many designs.

    Parameters
    ----------
    car : QuarterCar or HalfCar
        The model.
    frequencies_hz : array_like, shape (F,)
        Frequencies, Hz.
    velocity : float, optional
        Speed, m/s; needed for the wheelbase delay of a HalfCar (``None`` means no delay).
    designs : array_like, shape (N, 4), optional
        ``(k3, k4, c1, c2)`` rows replacing those parameters of a HalfCar.
    outputs : sequence of str, optional
        Which outputs; by default all of the car's.
    wheelbase_delay : bool
        Delay the rear input by ``(a + b) / velocity`` (HalfCar only).

    Returns
    -------
    dict of str to ndarray of complex
        Shape (F,) per output without ``designs``, (N, F) with them; output units per metre of
        road height.
    """
    model = _model(car, designs)
    frequencies = check.finite_array("frequencies_hz", frequencies_hz).ravel()
    names = _check_outputs(outputs, model.outputs)
    delayed = wheelbase_delay and velocity is not None and model.wheelbase is not None
    v = check.velocity(velocity) if delayed else None
    rows = [model.outputs.index(name) for name in names]
    omega = 2.0 * np.pi * frequencies
    N = model.K.shape[0]
    result = np.empty((len(rows), N, omega.size), dtype=complex)
    block = max(1, _MAX_SYSTEMS // N)
    for start in range(0, omega.size, block):
        w = omega[start : start + block]
        Q = _rear_phasor(w, model, v, delayed)
        result[:, :, start : start + block] = _responses_chunk(model, w, Q, rows)
    if designs is None:
        result = result[:, 0, :]
    return {name: result[r] for r, name in enumerate(names)}


def _check_outputs(outputs, available) -> tuple[str, ...]:
    if outputs is None:
        return tuple(available)
    if isinstance(outputs, str):
        outputs = (outputs,)
    names = tuple(outputs)
    for name in names:
        if name not in available:
            raise ValueError(f"outputs must be chosen from {list(available)}, got {name!r}")
    if not names:
        raise ValueError("outputs must name at least one output")
    return names


def rms_response(
    car,
    road,
    velocity: float | None = None,
    designs=None,
    outputs=None,
    weighting: Weighting | None = None,
    wheelbase_delay: bool = True,
) -> dict[str, float | np.ndarray]:
    """Steady-state RMS of every output of a car driven over a harmonic road.

    Exact in the frequency domain: each harmonic of the road, met at ``f_i = n_i v``, goes
    through the car's frequency response (the rear input of a HalfCar delayed by
    ``exp(-j 2 pi f_i (a + b) / v)``), and ``rms = sqrt(sum_i |H_i a_i|^2 / 2)`` with ``a_i`` the
    complex road amplitude (harmonics sharing a wavenumber are merged first). This is the RMS
    over one period of a periodic road (a RandomRoad repeats every ``length`` metres), or the
    long-time RMS otherwise.

    Parameters
    ----------
    car : QuarterCar or HalfCar
        The model. A QuarterCar's single input is the front road height.
    road : HarmonicRoad or RandomRoad
        The road profile.
    velocity : float, optional
        Forward speed, m/s (> 0); defaults to ``road.velocity`` for a RandomRoad.
    designs : array_like, shape (N, 4), optional
        ``(k3, k4, c1, c2)`` rows (N/m, N/m, N s/m, N s/m) replacing those parameters of a
        HalfCar; all N designs are evaluated together, vectorized.
    outputs : sequence of str, optional
        Outputs to compute (car outputs and weighted ones); by default all.
    weighting : mapping, optional
        Extra frequency-weighted outputs, ``{name: (base_output, gain)}`` where ``gain(f_hz)``
        returns each harmonic's gain. This is the hook for a comfort measure such as
        ``{"body_acceleration_wk": ("body_acceleration", iso2631_wk_gain)}`` (ISO 2631-1).
    wheelbase_delay : bool
        Delay the rear road input by ``(a + b) / v`` (default) or feed both tyres in phase.

    Returns
    -------
    dict of str to float or ndarray
        RMS of each output in its own unit (m, rad, m/s^2, rad/s^2, N): a float per output, or an
        array of N values (one per design) when ``designs`` is given.

    Examples
    --------
    >>> from suspension.half_car import HalfCar
    >>> from suspension.road import RandomRoad
    >>> rms = rms_response(HalfCar(), RandomRoad(roughness="C", velocity=20.0))
    >>> sorted(rms)[:3]
    ['body_acceleration', 'body_displacement', 'pitch']
    """
    v = _check_velocity(velocity, road)
    model = _model(car, designs)
    extra = _check_weighting(weighting, model.outputs)
    names = _check_outputs(outputs, model.outputs + tuple(extra))
    base_names = sorted(
        {name if name in model.outputs else extra[name][0] for name in names},
        key=model.outputs.index,
    )
    rows = [model.outputs.index(name) for name in base_names]
    wavenumbers, phasors = _harmonics_of(road)
    omega_all = 2.0 * np.pi * wavenumbers * v
    N = model.K.shape[0]
    sums = {name: np.zeros(N) for name in names}
    block = max(1, _MAX_SYSTEMS // N)
    for start in range(0, omega_all.size, block):
        omega = omega_all[start : start + block]
        power = np.abs(phasors[start : start + block]) ** 2 / 2.0  # (H,) m^2
        Q = _rear_phasor(omega, model, v, wheelbase_delay)
        Y = _responses_chunk(model, omega, Q, rows)  # (len(rows), N, H)
        squared = {base: np.abs(Y[r]) ** 2 for r, base in enumerate(base_names)}
        for name in names:
            if name in model.outputs:
                sums[name] += squared[name] @ power
            else:
                base, gain = extra[name]
                g = np.abs(np.asarray(gain(omega / (2.0 * np.pi)), dtype=complex)) ** 2
                if g.shape != omega.shape or not np.all(np.isfinite(g)):
                    raise ValueError(
                        f"weighting[{name!r}] gain must return one finite value per frequency"
                    )
                sums[name] += squared[base] @ (power * g)
    # A singular system (an undamped resonance hit exactly) has an unbounded steady state; its
    # infinite terms may have combined into nan.
    rms = {name: np.sqrt(np.where(np.isnan(sums[name]), np.inf, sums[name])) for name in names}
    if designs is None:
        return {name: float(value[0]) for name, value in rms.items()}
    return rms
