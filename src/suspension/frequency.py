"""Steady-state response to a harmonic road, computed exactly in the frequency domain.

A linear car driven at speed ``v`` over ``h(x) = sum_i A_i cos(2 pi n_i x + phi_i)`` settles into
a sum of harmonics at the temporal frequencies ``f_i = n_i v``. At each of them the displacements
``z`` follow from one small complex linear system::

    (K - w^2 M + j w C) Z = F Q,      w = 2 pi f_i,
    Q_k = exp(-j w offset_k / v)      (the road height under tyre k, offset_k metres behind the
                                       front axle: (1, exp(-j w (a + b) / v)) for a half-car)

and every output is a fixed combination ``Y = (S0 + j w S1 - w^2 S2) Z + D Q`` of them (the
output map of the vehicle description, :class:`suspension.vehicle.LinearVehicle`). With the complex
road amplitude ``a_i = A_i exp(j phi_i)`` the output is ``Re(Y_i a_i exp(j w t))`` and its RMS is

    rms = sqrt( sum_i |Y_i a_i|^2 / 2 ).

This is exact -- no time step, no transient, no statistics -- and cheap: for many designs at once
the systems for all designs and harmonics are solved together by array arithmetic
(:func:`solve_batched`). When the designs differ in springs, dampers, tyres or masses, each
such change is of rank one, those acting through one vector (a spring and the damper beside it)
together too, and the response of every design is a ratio of two polynomials in the changes
whose coefficients are computed once per harmonic (:mod:`suspension.low_rank`): the paper's
four variables ``k3, k4, c1, c2`` are a change of rank two, and a thousand designs then cost
little more than one. That is the optimizer's default path.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from suspension import _validation as check
from suspension import low_rank
from suspension.comfort import check_weighting, gain_function
from suspension.vehicle import MATRIX_NAMES, LinearVehicle, as_vehicle

# Number of (design, harmonic) systems solved at once: it bounds the memory (about 16 n^2
# bytes per system) and keeps the working arrays in the processor cache.
_MAX_SYSTEMS = 2**13

Weighting = Mapping[str, tuple[str, object]]
"""A frequency weighting: ``{new_name: (base_output, weighting)}``, the weighting a
:class:`suspension.comfort.Weighting` (such as ``comfort.WK``, ISO 2631-1) or a function
``gain(f_hz)`` returning the gain of each harmonic (real or complex, dimensionless)."""


def _harmonics_of(road):
    """Distinct wavenumbers (cycles/m) and complex amplitudes (m) of a harmonic road."""
    from suspension.road import harmonics_of  # the one test of a harmonic road, both solvers'

    harmonics = harmonics_of(road)
    if harmonics is None:
        raise ValueError(
            "road must provide complex_amplitudes() -> (wavenumbers in cycles/m, complex "
            "amplitudes in m), a sum of harmonics as HarmonicRoad and RandomRoad are, for the "
            f"frequency-domain solution; got {type(road).__name__}"
        )
    return harmonics.complex_amplitudes()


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
        full = np.stack([np.stack([entries.get((i, j), zero) for j in range(n)]) for i in range(n)])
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


def _input_phasors(omega: np.ndarray, delays: np.ndarray, ratios=None) -> np.ndarray:
    """``Q`` per design, input and harmonic, shape (N or 1, m, H): ``exp(-j w delay)``.

    ``delays`` (s), shape (N, m); an input with no delay gets exactly 1. ``ratios`` (m, H),
    for a car on two different tracks, multiplies each input by its track's amplitude relative
    to the reference amplitude of the harmonic (see :func:`_road_inputs`).
    """
    common = delays[:1] if np.all(delays == delays[:1]) else delays
    Q = np.ones(common.shape + omega.shape, dtype=complex)
    for design, inputs in zip(*np.nonzero(common)):
        Q[design, inputs] = np.exp(-1j * omega * common[design, inputs])
    return Q if ratios is None else Q * ratios[None]


def _road_inputs(road, vehicle: LinearVehicle):
    """The road as the solver reads it for ``vehicle``: wavenumbers (cycles/m), the power
    ``|a|^2 / 2`` (m^2) of each harmonic, and the ratios (m, H) of each input's track amplitude
    to the harmonic's reference amplitude ``a`` -- None when every input meets one profile.

    An input on track ``t`` meets :func:`suspension.road.track_of` ``(road, t)``; a road with one
    track lies under every tyre. With two different tracks the reference amplitude of a
    harmonic is the larger of the two, so each ratio is at most 1 in size.
    """
    from suspension.road import track_of

    tracks = sorted(set(vehicle.input_tracks))
    roads = [track_of(road, track) for track in tracks]
    if all(item is roads[0] for item in roads):
        wavenumbers, phasors = _harmonics_of(roads[0])
        return wavenumbers, np.abs(phasors) ** 2 / 2.0, None
    spectra = [_harmonics_of(item) for item in roads]
    wavenumbers = np.unique(np.concatenate([n for n, _ in spectra]))
    amplitudes = np.zeros((len(roads), wavenumbers.size), dtype=complex)
    for row, (n, phasors) in enumerate(spectra):
        amplitudes[row, np.searchsorted(wavenumbers, n)] = phasors
    reference = np.max(np.abs(amplitudes), axis=0)
    ratios = np.zeros_like(amplitudes)
    np.divide(amplitudes, reference, out=ratios, where=reference > 0.0)
    per_input = ratios[[tracks.index(track) for track in vehicle.input_tracks]]
    return wavenumbers, reference**2 / 2.0, per_input


@dataclass(frozen=True)
class _Arrays:
    """The description's matrices as the solver uses them: an array that is the same for every
    design keeps a design axis of length 1 (it broadcasts), so shared parts cost nothing per
    design; plus the sparsity pattern of the dynamic stiffness."""

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    F: np.ndarray
    S0: np.ndarray
    S1: np.ndarray
    S2: np.ndarray
    D: np.ndarray
    pattern: np.ndarray
    size: int


def _compact(array: np.ndarray) -> np.ndarray:
    """``array[:1]`` if every design holds the same values, else ``array``."""
    return array[:1] if np.all(array == array[:1]) else array


def _solver_arrays(vehicle: LinearVehicle) -> _Arrays:
    arrays = {key: _compact(getattr(vehicle, key)) for key in MATRIX_NAMES}
    pattern = (
        np.any(arrays["M"] != 0, axis=0)
        | np.any(arrays["K"] != 0, axis=0)
        | np.any(arrays["C"] != 0, axis=0)
    )
    return _Arrays(**arrays, pattern=pattern, size=vehicle.size)


def _responses_chunk(model: _Arrays, omega: np.ndarray, Q: np.ndarray, rows):
    """Complex outputs ``rows`` for every design and harmonic, shape (len(rows), N, H)."""
    n = model.pattern.shape[0]
    N = model.size
    batch = (N, omega.size)
    w = omega[None, :]
    w2 = w**2
    M, C, K = model.M, model.C, model.K
    # Entries of the dynamic stiffness K - w^2 M + j w C, each an (N, H) array, and the size of
    # each row, sum_j |K_ij| + w^2 |M_ij| + w |C_ij|, against which the pivots are judged.
    entries = {}
    for i, j in zip(*np.nonzero(model.pattern)):
        entry = np.empty(batch, dtype=complex)
        entry.real = K[:, i, j][:, None] - M[:, i, j][:, None] * w2
        entry.imag = C[:, i, j][:, None] * w
        entries[int(i), int(j)] = entry
    size_K = np.abs(K).sum(axis=2)  # (N or 1, n)
    size_C = np.abs(C).sum(axis=2)
    size_M = np.abs(M).sum(axis=2)
    row_scale = [
        size_K[:, i][:, None] + size_M[:, i][:, None] * w2 + size_C[:, i][:, None] * w
        for i in range(n)
    ]
    forcing = model.F @ Q  # (N or 1, n, H)
    rhs = [np.broadcast_to(forcing[:, i], batch) for i in range(n)]
    Z = _finish(entries, rhs, row_scale, _elimination_order(model.pattern), batch)  # (n, N, H)
    out = np.empty((len(rows), N, omega.size), dtype=complex)
    for r, row in enumerate(rows):
        direct = model.D[:, row][:, None, :] @ Q  # (N or 1, 1, H)
        out[r] = direct[:, 0] if np.any(direct != 0) else 0.0
        for j in range(n):
            s0, s1, s2 = (S[:, row, j][:, None] for S in (model.S0, model.S1, model.S2))
            dynamic = np.any(s1) or np.any(s2)
            if not (dynamic or np.any(s0)):
                continue
            gain = (s0 - s2 * omega**2) + 1j * (s1 * omega) if dynamic else s0
            out[r] += gain * Z[j]
    return out


def _select(model: _Arrays, designs: np.ndarray) -> _Arrays:
    """The solver arrays of some of the designs (shared arrays stay shared)."""
    fields = {
        key: getattr(model, key)[designs]
        if getattr(model, key).shape[0] > 1
        else getattr(model, key)
        for key in MATRIX_NAMES
    }
    return _Arrays(**fields, pattern=model.pattern, size=int(designs.size))


def _row_of(item, kind: str) -> int:
    """The output row of an item: a row itself (``"complex"``) or a ``(row, weight)`` pair."""
    return item if kind == "complex" else item[0]


def _empty(items, N: int, H: int, kind: str) -> np.ndarray:
    """The result array: (R, N, H) complex responses, or (C, N) weighted sums of squares."""
    return np.zeros((len(items), N, H), complex) if kind == "complex" else np.zeros((len(items), N))


def _add_block(result, Y, items, rows, chunk, kind: str) -> None:
    """Add one block of harmonics' responses ``Y`` (over ``rows``) to ``result``."""
    if kind == "complex":
        result[:, :, chunk] = Y[[rows.index(row) for row in items]]
        return
    squared = np.abs(Y) ** 2
    for i, (row, weight) in enumerate(items):
        result[i] += squared[rows.index(row)] @ weight[chunk]


def _eliminated(model: _Arrays, omega_all, delays, items, kind: str, ratios=None) -> np.ndarray:
    """The items (see :func:`_outputs`) of every design by elimination, harmonics in blocks."""
    rows = sorted({_row_of(item, kind) for item in items})
    result = _empty(items, model.size, omega_all.size, kind)
    block = max(1, _MAX_SYSTEMS // model.size)
    for start in range(0, omega_all.size, block):
        chunk = slice(start, start + block)
        omega = omega_all[chunk]
        Q = _input_phasors(omega, delays, None if ratios is None else ratios[:, chunk])
        Y = _responses_chunk(model, omega, Q, rows)  # (R, N, H)
        _add_block(result, Y, items, rows, chunk, kind)
    return result


def _rational(form, omega_all, delays, items, kind: str, ratios=None):
    """The items of every design by the rational form of :mod:`suspension.low_rank`.

    Returns ``(values, doubtful)`` (see :func:`suspension.low_rank.evaluate`), or ``None``
    where the base design is singular at a harmonic.
    """
    rows = sorted({_row_of(item, kind) for item in items})
    N = form.changes.shape[0]
    result = _empty(items, N, omega_all.size, kind)
    doubtful = np.zeros(N, dtype=bool)
    for start in range(0, omega_all.size, _MAX_SYSTEMS):
        chunk = slice(start, start + _MAX_SYSTEMS)
        omega = omega_all[chunk]
        Q = _input_phasors(omega, delays, None if ratios is None else ratios[:, chunk])[0]
        coefficients = low_rank.coefficients(form, omega, Q, rows)
        if coefficients is None:
            return None
        if kind == "complex":
            Y, flagged = low_rank.evaluate(form, *coefficients, "complex")
            _add_block(result, Y, items, rows, chunk, kind)
        else:
            weights = [(rows.index(row), weight[chunk]) for row, weight in items]
            part, flagged = low_rank.evaluate(form, *coefficients, "squares", weights)
            result += part
        doubtful |= flagged
    return result, doubtful


def _outputs(vehicle: LinearVehicle, omega_all, delays, items, kind: str, ratios=None):
    """Outputs of every design at every harmonic, by the fastest exact method.

    Parameters
    ----------
    items : sequence
        ``kind="complex"``: output rows, result (R, N, H) of complex responses.
        ``kind="squares"``: ``(output row, weight of each harmonic)`` pairs, result (C, N) of
        ``sum_h |Y_h|^2 weight_h``.

    ``ratios`` (m, H): each input's track amplitude per harmonic, for a car on two different
    tracks (:func:`_road_inputs`); None when every input meets one profile.

    Outputs whose map does not depend on the design go by the rational form of
    :mod:`suspension.low_rank` when the designs have it and it pays for that many outputs
    (designs it cannot trust are redone by elimination); all others by elimination.
    """
    form = low_rank.low_rank_form(vehicle)
    fast = []
    if form is not None:
        fast = [i for i, item in enumerate(items) if form.fixed[_row_of(item, kind)]]
        fast = fast if low_rank.pays(form, len(fast)) else []
    result = _empty(items, vehicle.size, omega_all.size, kind)
    solved = None
    if fast:
        solved = _rational(form, omega_all, delays, [items[i] for i in fast], kind, ratios)
    if solved is not None:
        result[fast], doubtful = solved
        if np.any(doubtful):
            index = np.flatnonzero(doubtful)
            result[np.ix_(fast, index)] = _eliminated(
                _select(_solver_arrays(vehicle), index),
                omega_all,
                delays[index],
                [items[i] for i in fast],
                kind,
                ratios,
            )
    slow = [i for i in range(len(items)) if solved is None or i not in fast]
    if slow:
        model = _solver_arrays(vehicle)
        result[slow] = _eliminated(model, omega_all, delays, [items[i] for i in slow], kind, ratios)
    return result


UNDAMPED_RATIO = 1e-6
"""Damping ratio below which a mode counts as undamped (:func:`check_resonance`). The design
bounds of :mod:`suspension.problem` keep every suspension mode's ratio near 0.1 or above; a
damper of 1e-6 of the critical value lets a resonance ring for some 10^5 periods."""


class UndampedResonanceError(ValueError):
    """A design's steady-state RMS does not exist: an undamped mode inside the road's spectrum."""


#: The cheap modal screen of :func:`undamped_modes` sends a design to the full eigenvalue
#: test when a modal damping ratio is below ``SCREEN_RATIOS[0]`` or above ``SCREEN_RATIOS[1]``
#: (a damper stiff enough to lock its coordinates). Undamped natural frequencies within
#: ``SCREEN_GAP`` of each other (relatively) count as one cluster of modes.
SCREEN_RATIOS = (1e-2, 1e2)
SCREEN_GAP = 1e-3


def _screened(M, C, K) -> np.ndarray:
    """Which designs may have a mode with damping ratio below :data:`UNDAMPED_RATIO`.

    ``C`` is positive semi-definite, so a mode ``K phi - omega^2 M phi + j omega C phi = 0``
    with real ``omega`` has ``phi^H C phi = 0``, that is ``C phi = 0`` and ``K phi = omega^2 M
    phi``: an undamped mode shape (or, where frequencies coincide, a combination of shapes)
    that no damper moves. With the mass-normalized undamped shapes ``Phi`` (a symmetric
    eigenproblem, cheap) and the modal damping ratios ``R_ij = (Phi^T C Phi)_ij / (2
    sqrt(omega_i omega_j))`` restricted to each cluster of equal frequencies, such a shape
    makes a cluster's smallest eigenvalue of ``R`` zero. Where a damper locks its coordinates
    the locked system's mode is nearly undamped while every modal damping is large. So a design
    passes the screen (no eigenvalues of the state matrix needed) only when every eigenvalue of
    every cluster's block of ``R`` lies within :data:`SCREEN_RATIOS`, four decades above
    :data:`UNDAMPED_RATIO` on the low side.
    """
    size = np.broadcast_shapes(M.shape, C.shape, K.shape)[0]
    with np.errstate(all="ignore"):
        try:
            L = np.linalg.cholesky(M)
        except np.linalg.LinAlgError:  # a mass matrix that is not positive definite: test all
            return np.ones(size, dtype=bool)
        Linv = np.linalg.inv(L)
        omega_squared, V = np.linalg.eigh(Linv @ K @ np.swapaxes(Linv, -1, -2))
        Phi = np.swapaxes(Linv, -1, -2) @ V
        omega = np.sqrt(np.abs(omega_squared))
        scale = 1.0 / np.sqrt(2.0 * omega)
        R = scale[..., :, None] * (np.swapaxes(Phi, -1, -2) @ C @ Phi) * scale[..., None, :]
        cluster = np.cumsum(
            np.concatenate(
                [
                    np.zeros_like(omega[..., :1]),
                    np.diff(omega, axis=-1) >= SCREEN_GAP * omega[..., 1:],
                ],
                axis=-1,
            ),
            axis=-1,
        )
        R = np.where(cluster[..., :, None] == cluster[..., None, :], R, 0.0)
        if not np.all(np.isfinite(R)):
            return np.ones(size, dtype=bool)
        ratios = np.linalg.eigvalsh(R)
        passes = (
            np.all(omega_squared > 0.0, axis=-1)
            & (ratios[..., 0] >= SCREEN_RATIOS[0])
            & (ratios[..., -1] <= SCREEN_RATIOS[1])
        )
    return np.broadcast_to(~passes, (size,))


def undamped_modes(vehicle: LinearVehicle) -> list[tuple[int, float]]:
    """``(design, natural frequency in Hz)`` of every mode with damping ratio below
    :data:`UNDAMPED_RATIO`: the eigenvalues ``lambda`` of ``[[0, I], [-M^-1 K, -M^-1 C]]``
    with ``-Re(lambda) / |lambda|`` that small, ``|lambda| / 2 pi`` their frequency. Only the
    designs a cheap modal screen cannot clear (:func:`_screened`) have their eigenvalues
    computed."""
    M, C, K = (_compact(getattr(vehicle, key)) for key in ("M", "C", "K"))
    shape = np.broadcast_shapes(M.shape, C.shape, K.shape)
    n = shape[-1]
    M, C, K = (np.broadcast_to(X, shape) for X in (M, C, K))
    suspects = np.flatnonzero(_screened(M, C, K))
    if not suspects.size:
        return []
    M, C, K = M[suspects], C[suspects], K[suspects]
    try:
        stiffness, damping = np.linalg.solve(M, K), np.linalg.solve(M, C)
    except np.linalg.LinAlgError:  # a massless coordinate: no state form, nothing to judge
        return []
    A = np.zeros((suspects.size, 2 * n, 2 * n))
    A[:, :n, n:] = np.eye(n)
    A[:, n:, :n] = -stiffness
    A[:, n:, n:] = -damping
    with np.errstate(all="ignore"):
        lam = np.linalg.eigvals(A)
    size = np.abs(lam)
    undamped = (lam.imag > 0.0) & (-lam.real <= UNDAMPED_RATIO * size)
    modes = [
        (int(suspects[d]), float(size[d, k] / (2.0 * np.pi))) for d, k in zip(*np.nonzero(undamped))
    ]
    return sorted(modes)


def _design_label(vehicle: LinearVehicle, design: int, car=None) -> str:
    """``HalfCar(c1=0, ...)`` for a car's own design, else ``design 3 of the N (k3=..., ...)``."""
    if not vehicle.batched:
        return repr(car) if car is not None and not isinstance(car, LinearVehicle) else vehicle.name
    values = ", ".join(
        f"{name}={value:.6g}" for name, value in zip(vehicle.parameters, vehicle.designs[design])
    )
    if vehicle.size == 1:
        return f"the design {vehicle.name}({values})"
    return f"design {design} of {vehicle.size} ({vehicle.name}: {values})"


def check_resonance(vehicle: LinearVehicle, frequencies_hz, sums=(), car=None) -> None:
    """Refuse a steady-state RMS that is dominated by an undamped resonance or not finite.

    An undamped mode (damping ratio below :data:`UNDAMPED_RATIO`) has no steady state: its free
    vibration never decays, and a harmonic at its frequency drives it without bound. The sum
    over a road's harmonics then only measures how close the nearest harmonic happens to fall
    (the RMS of the continuous spectrum the harmonics sample is infinite). So a design is
    refused when such a mode's frequency ``f_n`` lies within one local harmonic spacing of the
    nearest harmonic ``f_k`` of the road (the smaller gap from ``f_k`` to its neighbours; every
    mode inside a random road's band is), or within ``1e-6 f_n`` of it on a road of one
    harmonic (an amplification above 5 10^5). ``sums`` (arrays over the designs) are also
    checked to be finite. Raises :class:`UndampedResonanceError` naming the design and the
    frequency.
    """
    f = np.unique(np.asarray(frequencies_hz, dtype=float))
    for design, f_n in undamped_modes(vehicle) if f.size else []:
        k = int(np.argmin(np.abs(f - f_n)))
        gaps = np.diff(f)
        spacing = min(gaps[max(k - 1, 0) : k + 1]) if gaps.size else 0.0
        if abs(f[k] - f_n) <= max(spacing, 1e-6 * f_n):
            raise UndampedResonanceError(
                f"{_design_label(vehicle, design, car)} has an undamped mode at {f_n:.4g} Hz "
                f"among the road's harmonics (nearest {f[k]:.4g} Hz): an undamped resonance has "
                "no steady state, so its RMS is meaningless; damp that mode (a damper of 0 "
                "leaves it undamped, and so does one stiff enough to lock its suspension)"
            )
    for values in sums:
        bad = np.flatnonzero(~np.isfinite(np.asarray(values, dtype=float).reshape(-1)))
        if bad.size:
            raise UndampedResonanceError(
                f"{_design_label(vehicle, int(bad[0]), car)} has no finite steady-state RMS on "
                "this road (a response overflowed or a system was singular: an undamped "
                "resonance or parameters out of range)"
            )


def _check_velocity(velocity, road):
    return check.velocity(velocity, getattr(road, "velocity", None))


def batched_frequency_response(
    car,
    frequencies_hz,
    velocity: float | None = None,
    designs=None,
    outputs=None,
    wheelbase_delay: bool = True,
    parameters=None,
) -> dict[str, np.ndarray]:
    """Complex response of each output to a unit road height at the front tyre, for many designs.

    Parameters
    ----------
    car : vehicle model or LinearVehicle
        The model (``QuarterCar``, ``HalfCar``, ``SeatedHalfCar``, or a description).
    frequencies_hz : array_like, shape (F,)
        Frequencies, Hz.
    velocity : float, optional
        Speed, m/s; sets the delay ``offset / velocity`` of the inputs behind the front one
        (``None`` means no delay).
    designs : array_like, shape (N, P), optional
        Rows of ``parameters`` values replacing those of the car (default ``k3, k4, c1, c2``
        for a half-car).
    outputs : sequence of str, optional
        Which outputs; by default all of the car's.
    wheelbase_delay : bool
        Delay the inputs behind the front one (default) or feed them in phase.
    parameters : sequence of str, optional
        Names of the columns of ``designs`` (any parameters of the car).

    Returns
    -------
    dict of str to ndarray of complex
        Shape (F,) per output for the car's own design, (N, F) with ``designs``; output units
        per metre of road height.
    """
    vehicle = as_vehicle(car, designs, parameters)
    frequencies = check.finite_array("frequencies_hz", frequencies_hz).ravel()
    names = check.output_names(outputs, vehicle.outputs)
    delayed = wheelbase_delay and velocity is not None
    v = check.velocity(velocity) if delayed else None
    delays = vehicle.delays(v, delayed)
    rows = [vehicle.outputs.index(name) for name in names]
    omega = 2.0 * np.pi * frequencies
    result = _outputs(vehicle, omega, delays, rows, "complex")
    if not vehicle.batched:
        result = result[:, 0, :]
    return {name: result[r] for r, name in enumerate(names)}


def rms_response(
    car,
    road,
    velocity: float | None = None,
    designs=None,
    outputs=None,
    weighting: Weighting | None = None,
    wheelbase_delay: bool = True,
    parameters=None,
) -> dict[str, float | np.ndarray]:
    """Steady-state RMS of every output of a car driven over a harmonic road.

    Exact in the frequency domain: each harmonic of the road, met at ``f_i = n_i v``, goes
    through the car's frequency response (each input behind the front one delayed by
    ``exp(-j 2 pi f_i offset / v)``, for a half-car the rear by ``(a + b) / v``), and
    ``rms = sqrt(sum_i |H_i a_i|^2 / 2)`` with ``a_i`` the complex road amplitude (harmonics
    sharing a wavenumber are merged first). This is the RMS over one period of a periodic road (a
    RandomRoad repeats every ``length`` metres), or the long-time RMS otherwise.

    Parameters
    ----------
    car : vehicle model or LinearVehicle
        The model (``QuarterCar``, ``HalfCar``, ``SeatedHalfCar``, or a description). A
        QuarterCar's single input is the front road height.
    road : road with complex_amplitudes()
        The road profile: a HarmonicRoad or a RandomRoad; or a road with two tracks
        (:class:`~suspension.road.TwoTrackRandomRoad`, :class:`~suspension.road.TwoTrackRoad`),
        whose left and right tracks the car's inputs meet by their ``input_tracks`` (a road with
        one track lies under every tyre).
    velocity : float, optional
        Forward speed, m/s (> 0); defaults to ``road.velocity`` for a RandomRoad.
    designs : array_like, shape (N, P), optional
        Rows of ``parameters`` values (SI units) replacing those of the car -- by default
        ``(k3, k4, c1, c2)`` (N/m, N/m, N s/m, N s/m) for a half-car; all N designs are
        evaluated together, vectorized.
    outputs : sequence of str, optional
        Outputs to compute (car outputs and weighted ones); by default all.
    weighting : mapping, optional
        Extra frequency-weighted outputs, ``{name: (base_output, weighting)}`` with a
        :class:`suspension.comfort.Weighting` or a function ``gain(f_hz)`` giving each
        harmonic's gain: ``{"body_acceleration_wk": ("body_acceleration", comfort.WK)}`` is the
        ISO 2631-1 comfort measure (:func:`suspension.comfort.wk_outputs` builds it).
    wheelbase_delay : bool
        Delay the inputs behind the front one by ``offset / v`` (default) or feed all tyres in
        phase.
    parameters : sequence of str, optional
        Names of the columns of ``designs``: any parameters of the car (``k1, k2``, ...).

    Returns
    -------
    dict of str to float or ndarray
        RMS of each output in its own unit (m, rad, m/s^2, rad/s^2, N): a float per output, or an
        array of N values (one per design) when ``designs`` is given.

    Raises
    ------
    UndampedResonanceError
        (a ``ValueError``) for a design with an undamped mode (damping ratio below 1e-6)
        among the road's harmonics, whose steady state does not exist, or with a non-finite
        RMS; the message names the design and the frequency (:func:`check_resonance`).

    Examples
    --------
    >>> from suspension.half_car import HalfCar
    >>> from suspension.road import RandomRoad
    >>> rms = rms_response(HalfCar(), RandomRoad(roughness="C", velocity=20.0))
    >>> sorted(rms)[:3]
    ['body_acceleration', 'body_displacement', 'pitch']
    """
    v = _check_velocity(velocity, road)
    vehicle = as_vehicle(car, designs, parameters)
    extra = check_weighting(weighting, vehicle.outputs)
    names = check.output_names(outputs, vehicle.outputs + tuple(extra))
    wavenumbers, power, ratios = _road_inputs(road, vehicle)  # power (H,) m^2
    omega_all = 2.0 * np.pi * wavenumbers * v
    columns = []  # (output row, weight of each harmonic's |Y|^2) per requested name
    for name in names:
        base, g = name, 1.0
        if name not in vehicle.outputs:
            base, weight = extra[name]
            g = np.abs(np.asarray(gain_function(weight)(omega_all / (2.0 * np.pi)), dtype=complex))
            if g.shape != omega_all.shape or not np.all(np.isfinite(g)):
                raise ValueError(
                    f"weighting[{name!r}] gain must return one finite value per frequency"
                )
            g = g**2
        columns.append((vehicle.outputs.index(base), power * g))
    delays = vehicle.delays(v, wheelbase_delay)
    excited = omega_all[power > 0.0] / (2.0 * np.pi)
    check_resonance(vehicle, excited, car=car)
    sums = dict(zip(names, _outputs(vehicle, omega_all, delays, columns, "squares", ratios)))
    check_resonance(vehicle, (), sums.values(), car=car)  # an overflow, a singular system
    rms = {name: np.sqrt(sums[name]) for name in names}
    if not vehicle.batched:
        return {name: float(value[0]) for name, value in rms.items()}
    return rms
