"""Many designs of one car at the cost of one: the frequency response as a rational function.

A spring, a damper or a tyre acts between two points of the car, so changing it changes the
dynamic stiffness by a matrix of rank one: a half-car's front tyre ``k1`` adds ``k1`` to one
diagonal entry, its front spring ``k3`` adds ``k3 v v^T`` with ``v = (1, -a, -1, 0)``. For
``p`` such parameters, changed by ``d = theta - theta_0`` from a base design,

    A(w) = A_0(w) + U diag(d) W(w),     F Q = F_0 Q + U diag(d) phi(w),

with ``U`` the ``n x p`` matrix of the vectors ``u_k`` and ``W(w)`` the rows
``w_k = dK_k - w^2 dM_k + j w dC_k`` (divided by ``u_k``). The Woodbury identity and the matrix
determinant lemma then give every output of every design as a ratio of two polynomials that are
affine in each ``d_k``:

    y(d, w) = sum_T n_T(w) prod_{k in T} d_k  /  sum_T s_T(w) prod_{k in T} d_k,

summed over the ``2^p`` subsets ``T`` of the parameters. With ``S = W A_0^-1 U`` (``p x p``),
``e = phi - W z_0``, ``g = G A_0^-1 U`` and ``y_0 = G z_0 + D Q`` (``z_0`` the base response,
``G = S0 + j w S1 - w^2 S2`` an output row), ``s_T`` is the principal minor of ``S`` on ``T`` and
``n_T`` the principal minor on ``T`` and the last index of the bordered matrix
``[[S, e], [-g, y_0]]``. The coefficients are computed once per harmonic (small determinants);
each design then costs one matrix product and a division per harmonic instead of a linear
solve, which is what makes thousands of designs cheap.

The solvers use this form when the designs of a :class:`~suspension.vehicle.LinearVehicle` have
it (:func:`rank_one_form` checks: the matrices affine in the design columns to 1e-12, each
column a rank-one change that leaves the requested outputs' maps unchanged), and the general
batched elimination otherwise or where the ratio would lose more than four digits to
cancellation.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np

from suspension.vehicle import MATRIX_NAMES, LinearVehicle

#: At most this many varying parameters: each design costs ``2^p`` terms per harmonic and
#: output, which for three or four parameters is as much as the elimination it replaces
#: (measured with ``bench/rms_response.py`` here); one or two (a pair of tyres, a seat's spring
#: and damper, a spring and a damper) make a batch of designs 3 to 60 times faster.
MAX_PARAMETERS = 2
#: With ``p`` parameters, fewer than ``2^(p + DESIGNS_PER_TERM)`` designs are solved by elimination:
#: the coefficients (small determinants for every harmonic) cost about as much as eliminating
#: that many designs (measured: p = 2 and 4 on the 496-harmonic road of the optimization).
DESIGNS_PER_TERM = 2
#: Relative tolerance of the affine and rank-one checks.
_EXACT = 1e-12
#: A denominator smaller than this fraction of the sum of its terms' sizes is recomputed.
_CANCELLATION = 1e-4


@dataclass(frozen=True)
class RankOneForm:
    """Designs of a car as rank-one changes of a base design (see the module notes).

    Attributes
    ----------
    M, C, K : ndarray, shape (n, n)
        The base design's matrices (at the mean of the designs).
    F : ndarray, shape (n, m)
        Its road-input matrix.
    S0, S1, S2, D : ndarray
        The output map of the base design (for the outputs in ``fixed``, of every design).
    u : ndarray, shape (p, n)
        Column space of each parameter's change.
    wK, wC, wM : ndarray, shape (p, n)
        Row of each parameter's change of ``K``, ``C`` and ``M``: ``dK_k = outer(u_k, wK_k)``.
    f : ndarray, shape (p, m)
        Row of each parameter's change of ``F``: ``dF_k = outer(u_k, f_k)``.
    changes : ndarray, shape (N, p)
        Each design's parameters minus the base ones (SI units).
    fixed : ndarray of bool, shape (outputs,)
        Outputs whose map ``S0, S1, S2, D`` is the same for every design: only those have the
        rational form (a tyre force ``k1 (q1 - z1)`` varies with ``k1``).
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    F: np.ndarray
    S0: np.ndarray
    S1: np.ndarray
    S2: np.ndarray
    D: np.ndarray
    u: np.ndarray
    wK: np.ndarray
    wC: np.ndarray
    wM: np.ndarray
    f: np.ndarray
    changes: np.ndarray
    fixed: np.ndarray


def _affine_fit(vehicle: LinearVehicle, varying: np.ndarray):
    """Base matrices (at the mean design) and their derivatives, or ``None`` if not affine."""
    theta = vehicle.designs[:, varying]
    centre = theta.mean(axis=0)
    changes = theta - centre
    basis = np.column_stack([np.ones(vehicle.size), changes])
    if np.linalg.matrix_rank(basis) < basis.shape[1]:
        return None
    shapes = [getattr(vehicle, key).shape[1:] for key in MATRIX_NAMES]
    flat = np.concatenate(
        [getattr(vehicle, key).reshape(vehicle.size, -1) for key in MATRIX_NAMES], axis=1
    )
    # Entries every design shares are the base and do not change; fit only the others.
    base = flat[0].copy()
    derivatives = np.zeros((varying.size, flat.shape[1]))
    moving = np.flatnonzero(np.any(flat != flat[:1], axis=0))
    if moving.size:
        values = flat[:, moving]
        coefficients = np.linalg.lstsq(basis, values, rcond=None)[0]
        scale = np.abs(values).max(axis=0)
        if np.any(np.abs(basis @ coefficients - values).max(axis=0) > _EXACT * scale):
            return None
        base[moving] = coefficients[0]
        derivatives[:, moving] = coefficients[1:]
    ends = np.cumsum([int(np.prod(shape)) for shape in shapes])
    split_base = np.split(base, ends[:-1])
    split_derivatives = np.split(derivatives, ends[:-1], axis=1)
    return (
        {key: b.reshape(shape) for key, b, shape in zip(MATRIX_NAMES, split_base, shapes)},
        {
            key: d.reshape((-1,) + shape)
            for key, d, shape in zip(MATRIX_NAMES, split_derivatives, shapes)
        },
        changes,
    )


def _rank_one(change: np.ndarray):
    """``(u, row)`` with ``change == outer(u, row)`` to 1e-12, or ``None``."""
    size = float(np.abs(change).max())
    if size == 0.0:
        return None
    i, j = np.unravel_index(np.argmax(np.abs(change)), change.shape)
    u = change[:, j] / change[i, j]
    row = change[i, :]
    if np.abs(change - np.outer(u, row)).max() > _EXACT * size:
        return None
    return u, row


def rank_one_form(
    vehicle: LinearVehicle, max_parameters: int = MAX_PARAMETERS
) -> RankOneForm | None:
    """The designs of ``vehicle`` as rank-one changes, or ``None`` where they are not.

    Parameters
    ----------
    vehicle : LinearVehicle
        A batch of designs.
    max_parameters : int
        At most this many varying parameters (the algebra holds for any number; the solvers use
        it where it pays, ``MAX_PARAMETERS``).

    Returns
    -------
    RankOneForm or None
        ``None`` for fewer than ``2^(p + DESIGNS_PER_TERM)`` designs, more than
        ``max_parameters`` varying parameters, designs that vary the road-input positions,
        matrices not affine in the
        parameters (lever arms), or a parameter whose change is not of rank one.
    """
    if not np.all(vehicle.input_offsets == vehicle.input_offsets[0]):
        return None
    varying = np.flatnonzero(np.ptp(vehicle.designs, axis=0) > 0)
    if not 0 < varying.size <= max_parameters or vehicle.size < 2 ** (
        varying.size + DESIGNS_PER_TERM
    ):
        return None
    fit = _affine_fit(vehicle, varying)
    if fit is None:
        return None
    base, derivatives, changes = fit
    fixed = ~np.any(
        [np.any(derivatives[key] != 0, axis=(0, 2)) for key in ("S0", "S1", "S2", "D")], axis=0
    )
    n = base["K"].shape[0]
    parts = {key: [] for key in ("u", "wK", "wC", "wM", "f")}
    for k in range(varying.size):
        stacked = np.concatenate(
            [derivatives["K"][k], derivatives["C"][k], derivatives["M"][k], derivatives["F"][k]],
            axis=1,
        )
        factors = _rank_one(stacked)
        if factors is None:
            return None
        u, row = factors
        parts["u"].append(u)
        parts["wK"].append(row[:n])
        parts["wC"].append(row[n : 2 * n])
        parts["wM"].append(row[2 * n : 3 * n])
        parts["f"].append(row[3 * n :])
    return RankOneForm(
        **{key: base[key] for key in MATRIX_NAMES},
        **{key: np.array(value) for key, value in parts.items()},
        changes=changes,
        fixed=fixed,
    )


def subsets(p: int) -> list[tuple[int, ...]]:
    """The ``2^p`` subsets of ``range(p)``, by size then in order (the empty one first)."""
    return [subset for size in range(p + 1) for subset in combinations(range(p), size)]


def monomials(changes: np.ndarray) -> np.ndarray:
    """``prod_{k in T} d_k`` for every design and subset ``T`` (:func:`subsets` order), (N, 2^p)."""
    N, p = changes.shape
    return np.column_stack(
        [
            np.prod(changes[:, list(subset)], axis=1) if subset else np.ones(N)
            for subset in subsets(p)
        ]
    )


def _determinant(matrices: np.ndarray) -> np.ndarray:
    """Determinants of a stack of small square matrices (closed form up to 3 x 3)."""
    q = matrices.shape[-1]
    a = matrices
    if q == 1:
        return a[..., 0, 0]
    if q == 2:
        return a[..., 0, 0] * a[..., 1, 1] - a[..., 0, 1] * a[..., 1, 0]
    if q == 3:
        return (
            a[..., 0, 0] * (a[..., 1, 1] * a[..., 2, 2] - a[..., 1, 2] * a[..., 2, 1])
            - a[..., 0, 1] * (a[..., 1, 0] * a[..., 2, 2] - a[..., 1, 2] * a[..., 2, 0])
            + a[..., 0, 2] * (a[..., 1, 0] * a[..., 2, 1] - a[..., 1, 1] * a[..., 2, 0])
        )
    return np.linalg.det(matrices)


def _principal_minors(matrices: np.ndarray, with_last: bool) -> np.ndarray:
    """Principal minors of a stack of square matrices on every subset of the first ``p`` indices.

    ``matrices`` has shape (..., q, q); with ``with_last`` (``p = q - 1``) each minor also takes
    the last index (the border). Returns shape (2^p, ...), the empty subset's minor being 1 (or
    the last diagonal entry with ``with_last``).
    """
    q = matrices.shape[-1]
    p = q - 1 if with_last else q
    minors = np.empty((2**p,) + matrices.shape[:-2], dtype=matrices.dtype)
    for position, subset in enumerate(subsets(p)):
        index = list(subset) + ([q - 1] if with_last else [])
        if not index:
            minors[position] = 1.0
        else:
            minors[position] = _determinant(matrices[..., index, :][..., :, index])
    return minors


def coefficients(form: RankOneForm, omega: np.ndarray, Q: np.ndarray, rows):
    """Coefficients of the rational response at each harmonic.

    Parameters
    ----------
    form : RankOneForm
    omega : ndarray, shape (H,)
        Angular frequencies, rad/s.
    Q : ndarray, shape (m, H)
        Road-input phasors (the same for every design).
    rows : sequence of int
        Output rows, among those ``form.fixed`` marks.

    Returns
    -------
    denominator : ndarray of complex, shape (2^p, H)
    numerators : ndarray of complex, shape (len(rows), 2^p, H)
        ``y = (monomials @ numerators) / (monomials @ denominator)``. ``None`` if the base
        design is singular at a harmonic (an undamped resonance).
    """
    rows = list(rows)
    w = omega[:, None, None]
    dynamic = form.K - w**2 * form.M + 1j * w * form.C  # (H, n, n)
    forcing = (form.F @ Q).T  # (H, n)
    p = form.u.shape[0]
    rhs = np.concatenate(
        [forcing[:, :, None], np.broadcast_to(form.u.T, dynamic.shape[:1] + form.u.T.shape)], axis=2
    )
    try:
        solved = np.linalg.solve(dynamic, rhs)  # (H, n, 1 + p)
    except np.linalg.LinAlgError:
        return None
    if not np.all(np.isfinite(solved)):
        return None
    z0, Y = solved[:, :, 0], solved[:, :, 1:]
    W = form.wK - w**2 * form.wM + 1j * w * form.wC  # (H, p, n)
    S = W @ Y  # (H, p, p)
    e = (form.f @ Q).T - np.einsum("hkn,hn->hk", W, z0)  # (H, p)
    G = form.S0[rows] + 1j * w * form.S1[rows] - w**2 * form.S2[rows]  # (H, R, n)
    g = G @ Y  # (H, R, p)
    y0 = np.einsum("hrn,hn->hr", G, z0) + (form.D[rows] @ Q).T  # (H, R)
    H, R = omega.size, len(rows)
    bordered = np.zeros((H, R, p + 1, p + 1), dtype=complex)
    bordered[:, :, :p, :p] = S[:, None]
    bordered[:, :, :p, p] = e[:, None]
    bordered[:, :, p, :p] = -g
    bordered[:, :, p, p] = y0
    denominator = _principal_minors(S, with_last=False)  # (2^p, H)
    numerators = np.moveaxis(_principal_minors(bordered, with_last=True), 0, 2)  # (H, R, 2^p)
    return denominator, np.transpose(numerators, (1, 2, 0))


def _design_blocks(N: int, per_design: int):
    """Slices of designs whose working arrays hold about 2^17 numbers (they stay in cache)."""
    block = max(1, 2**17 // max(per_design, 1))
    return [slice(start, min(start + block, N)) for start in range(0, N, block)]


def evaluate(
    form: RankOneForm, denominator: np.ndarray, numerators: np.ndarray, kind: str, weights=None
):
    """Outputs of every design from the coefficients (see :func:`coefficients`).

    Parameters
    ----------
    form : RankOneForm
    denominator, numerators : ndarray
        From :func:`coefficients`, for ``R`` rows and ``H`` harmonics.
    kind : {"complex", "squares"}
        ``"complex"``: the responses themselves, shape (R, N, H). ``"squares"``: the sums
        ``sum_h |y_h|^2 weights[i][h]`` for each ``(row, weight)`` pair ``weights[i]``, shape
        (len(weights), N) -- the squared RMS values when the weights are the harmonics' powers.
    weights : sequence of (int, ndarray of shape (H,)), for ``"squares"``

    Returns
    -------
    values : ndarray
        As described for ``kind``.
    doubtful : ndarray of bool, shape (N,)
        Designs whose denominator lost more than four digits to cancellation at some harmonic
        (near an undamped resonance): their values must be computed another way.
    """
    mono = monomials(form.changes)
    R, terms, H = numerators.shape
    N = mono.shape[0]
    # Real and imaginary parts side by side: one real matrix product gives them all.
    stacked = np.concatenate([denominator[None], numerators]).reshape(R + 1, terms, H)
    real = np.stack([stacked.real, stacked.imag], axis=2)  # (R + 1, terms, 2, H)
    real = np.moveaxis(real, 1, 0).reshape(terms, -1)
    size = np.abs(denominator)  # (terms, H)
    doubtful = np.zeros(N, dtype=bool)
    if kind == "complex":
        values = np.empty((R, N, H), dtype=complex)
    else:
        values = np.empty((len(weights), N))
    for block in _design_blocks(N, (R + 1) * 2 * H):
        parts = (mono[block] @ real).reshape(-1, R + 1, 2, H)
        den = parts[:, 0, 0] + 1j * parts[:, 0, 1]  # (Nb, H)
        scale = np.abs(mono[block]) @ size
        doubtful[block] = np.any(np.abs(den) <= _CANCELLATION * scale, axis=1)
        if kind == "complex":
            num = parts[:, 1:, 0] + 1j * parts[:, 1:, 1]  # (Nb, R, H)
            values[:, block] = np.moveaxis(num / den[:, None], 1, 0)
        else:
            squares = parts[:, :, 0] ** 2 + parts[:, :, 1] ** 2  # (Nb, R + 1, H)
            ratio = squares[:, 1:] / squares[:, :1]
            for i, (row, weight) in enumerate(weights):
                values[i, block] = ratio[:, row] @ weight
    return values, doubtful
