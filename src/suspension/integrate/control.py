"""Step-size control of the adaptive solvers, apart from the stage arithmetic.

The embedded error estimate of a step (:func:`error_estimate`), its scaled RMS norm
(:func:`error_norm`, and the worst system's norm of a batch), the factor for the next step
(:func:`step_factor`), the starting step (:func:`initial_step`), the bound on the work
(:data:`MAX_ATTEMPTS`) and the checks of the solvers' options, in the manner of
``scipy.integrate._ivp.common``.

References
----------
E. Hairer, S. P. Norsett, G. Wanner, *Solving Ordinary Differential Equations I: Nonstiff
Problems*, 2nd ed., Springer, 1993: Sec. II.4 (step-size control, error norm, starting step
size).
"""

from __future__ import annotations

import math

import numpy as np

from suspension import _validation as check
from suspension.integrate.tableaus import ButcherTableau

__all__ = [
    "SAFETY",
    "MIN_FACTOR",
    "MAX_FACTOR",
    "MAX_ATTEMPTS",
    "IntegrationError",
    "error_estimate",
    "error_norm",
    "step_factor",
    "initial_step",
]

#: The step-size controller multiplies the asymptotically optimal step by this safety factor.
SAFETY = 0.9
#: A step is never shrunk by more than this factor at once.
MIN_FACTOR = 0.2
#: A step is never grown by more than this factor at once.
MAX_FACTOR = 10.0


#: Default bound on the steps (accepted and rejected) of one :func:`solve_rk45` run. A 10 s
#: half-car run on the paper's road takes about 3 700 (some 4 s); 100 000 allows runs 25 times
#: longer and stops a stiff design (``k3 = 1e12 N/m`` needs millions) after a couple of minutes.
MAX_ATTEMPTS = 100_000


class IntegrationError(RuntimeError):
    """The adaptive integrator could not continue (the step size fell to round-off level)."""


def _too_much_work(max_attempts: int, t: float, t1: float, h: float) -> IntegrationError:
    return IntegrationError(
        f"the adaptive RK45 run took {max_attempts} steps (max_attempts) and reached only "
        f"t = {t:.3g} s of {t1:g} s, with steps of {h:.2g} s: the system is too stiff for an "
        "explicit method; use method 'exact' (the exact discretization of a linear system), "
        "or raise max_attempts"
    )


def _check_attempt(
    attempts: int, max_attempts: int, t: float, t1: float, h: float, min_step: float
) -> None:
    """Raise before another step attempt when the work bound is reached or the step ``h`` (s)
    fell below ``min_step``, the round-off level at ``t`` (s)."""
    if attempts >= max_attempts:
        raise _too_much_work(max_attempts, t, t1, h)
    if h < min_step:
        raise IntegrationError(f"step size {h:.3g} s fell below round-off level at t = {t!r} s")


def error_estimate(K: np.ndarray, h: float, tableau: ButcherTableau) -> np.ndarray:
    """Local error estimate ``h * E @ K`` of the embedded pair (state units)."""
    if tableau.E is None:
        raise ValueError(f"tableau {tableau.name!r} has no embedded error estimate (E is None)")
    return np.dot(K.T, tableau.E) * h


def error_norm(error: np.ndarray, y: np.ndarray, y_new: np.ndarray, rtol: float, atol) -> float:
    """Scaled RMS norm of a local error estimate (Hairer, Norsett & Wanner, eq. II.4.11).

    ``sqrt(mean((error_i / sc_i)**2))`` with ``sc_i = atol_i + rtol * max(|y_i|, |y_new_i|)``.
    A step is accepted when this is <= 1.
    """
    scale = atol + np.maximum(np.abs(y), np.abs(y_new)) * rtol
    return float(np.sqrt(np.mean((error / scale) ** 2)))


def step_factor(norm: float, error_order: int) -> float:
    """Factor for the next step size from the scaled error norm of this one.

    The local error of the embedded method behaves like ``h**(q + 1)`` (``q = error_order``),
    so the step that would just meet the tolerance is ``h * norm**(-1 / (q + 1))``. The factor
    is that ratio times ``SAFETY``, kept within ``[MIN_FACTOR, MAX_FACTOR]``.
    """
    if norm == 0.0:
        return MAX_FACTOR
    factor = SAFETY * norm ** (-1.0 / (error_order + 1))
    return min(MAX_FACTOR, max(MIN_FACTOR, factor))


def initial_step(fun, t0, y0, f0, t_bound, error_order, rtol, atol, max_step=np.inf) -> float:
    """Starting step size by Hairer's algorithm (Hairer, Norsett & Wanner, Sec. II.4).

    Compares the sizes of ``y0`` and ``f0`` for a first guess ``h0``, takes one explicit Euler
    step of that size to estimate the second derivative, and returns the step for which the
    local error ``~ h**(q + 1)`` would be 0.01 of the tolerance, limited to ``100 h0``, the
    interval length and ``max_step``. Costs one evaluation of ``fun``.
    """
    interval = abs(t_bound - t0)
    if interval == 0.0:
        return 0.0
    scale = atol + np.abs(y0) * rtol
    d0 = float(np.sqrt(np.mean((y0 / scale) ** 2)))
    d1 = float(np.sqrt(np.mean((f0 / scale) ** 2)))
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, interval)
    f1 = fun(t0 + h0, y0 + h0 * f0)
    d2 = float(np.sqrt(np.mean(((f1 - f0) / scale) ** 2))) / h0
    if max(d1, d2) <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (error_order + 1))
    return min(100.0 * h0, h1, interval, max_step)


def _batch_squares(error, abs_y, y_new, rtol, atol):
    """``n * error_norm(...)**2`` of every system of a batch, shape (N,) from (N, n) arrays.

    The sum of squares of :func:`error_norm`, given ``|y|`` (the same for every attempt from
    ``y``), in place in a single temporary.
    """
    scaled = np.abs(y_new)
    np.maximum(scaled, abs_y, out=scaled)
    scaled *= rtol
    scaled += atol
    np.divide(error, scaled, out=scaled)
    np.square(scaled, out=scaled)
    return np.add.reduce(scaled, axis=1)


def _batch_error_norm(error, abs_y, y_new, rtol, atol) -> float:
    """The largest :func:`error_norm` of the systems of a batch, from (N, n) arrays.

    ``abs_y`` is ``|y|`` at the start of the step (the same for every attempt from it).
    """
    squares = _batch_squares(error, abs_y, y_new, rtol, atol)
    return math.sqrt(float(squares.max()) / error.shape[1])


def _batch_initial_step(rhs, t0, y0, f0, t_bound, error_order, rtol, atol, max_step) -> float:
    """:func:`initial_step` for a batch: the smallest of the systems' starting steps.

    Every system's first guess ``h0`` comes from its own ``y0`` and ``f0``; the Euler probe is
    taken with the smallest guess for all systems together (one evaluation of ``rhs(t, Y)``),
    and the step returned is the smallest of the systems' resulting steps.
    """
    interval = abs(t_bound - t0)
    scale = atol + np.abs(y0) * rtol
    d0 = np.sqrt(np.mean((y0 / scale) ** 2, axis=1))
    d1 = np.sqrt(np.mean((f0 / scale) ** 2, axis=1))
    small = (d0 < 1e-5) | (d1 < 1e-5)
    h0 = np.where(small, 1e-6, 0.01 * d0 / np.where(small, 1.0, d1))
    h0 = float(min(h0.min(), interval))
    f1 = rhs(t0 + h0, y0 + h0 * f0)
    d2 = np.sqrt(np.mean(((f1 - f0) / scale) ** 2, axis=1)) / h0
    largest = np.maximum(d1, d2)
    tiny = largest <= 1e-15
    h1 = np.where(
        tiny,
        max(1e-6, h0 * 1e-3),
        (0.01 / np.where(tiny, 1.0, largest)) ** (1.0 / (error_order + 1)),
    )
    return float(min(100.0 * h0, h1.min(), interval, max_step))


def _check_problem(fun, t_span, y0):
    if not callable(fun):
        raise ValueError(f"fun must be a callable fun(t, y), got {fun!r}")
    try:
        t0, t1 = t_span
    except (TypeError, ValueError) as error:
        raise ValueError(f"t_span must be a pair (t0, t1) in s, got {t_span!r}") from error
    t0, t1 = check.as_real("t_span[0]", t0), check.as_real("t_span[1]", t1)
    if not t1 > t0:
        raise ValueError(f"t_span must be increasing (t0 < t1), got {(t0, t1)!r}")
    y0 = check.finite_array("y0", y0)
    if y0.ndim != 1 or y0.size == 0:
        raise ValueError(
            f"y0 must be a non-empty 1-D array of initial states, got shape {y0.shape}"
        )
    return t0, t1, y0.copy()


def _check_t_eval(t_eval, t0, t1):
    t_eval = check.finite_array("t_eval", t_eval)
    if t_eval.ndim != 1:
        raise ValueError(f"t_eval must be a 1-D array of times, got shape {t_eval.shape}")
    if np.any(np.diff(t_eval) <= 0.0):
        raise ValueError("t_eval must be strictly increasing")
    if t_eval.size and (t_eval[0] < t0 or t_eval[-1] > t1):
        raise ValueError(
            f"t_eval must lie within t_span [{t0!r}, {t1!r}], "
            f"got values from {t_eval[0]!r} to {t_eval[-1]!r}"
        )
    return t_eval


def _check_controls(rtol, atol, state_shape, max_step, t_eval, span, max_attempts):
    """The step-control options of the adaptive solvers, checked: ``(rtol, atol, max_step,
    t_eval, max_attempts)``; ``atol`` a number or one per state of shape ``state_shape``."""
    max_attempts = check.positive_int("max_attempts", max_attempts, minimum=1)
    rtol = check.as_real("rtol", rtol)
    if rtol < 100.0 * np.finfo(float).eps:
        raise ValueError(f"rtol must be at least 100 * machine epsilon (2.2e-14), got {rtol!r}")
    atol = check.finite_array("atol", atol)
    if atol.shape not in ((), tuple(state_shape)) or np.any(atol < 0.0):
        raise ValueError(
            f"atol must be a non-negative number or an array of shape {tuple(state_shape)}, "
            f"got {atol!r}"
        )
    if max_step != np.inf:
        max_step = check.positive("max_step", max_step, "s")
    if t_eval is not None:
        t_eval = _check_t_eval(t_eval, *span)
    return rtol, atol, max_step, t_eval, max_attempts


def _check_batch(fun, t_span, y0, t_eval, rtol, atol, max_step, max_attempts):
    """The checked arguments of a batch integrator: ``t0, t1, y, t_eval, rtol, atol, ...``."""
    t0, t1, _ = _check_problem(fun, t_span, [0.0])
    y = check.finite_array("y0", y0)
    if y.ndim != 2 or y.size == 0:
        raise ValueError(f"y0 must be an (N, n) array, one row per system, got shape {y.shape}")
    rtol, atol, max_step, t_eval, max_attempts = _check_controls(
        rtol, atol, y.shape[1:], max_step, t_eval, (t0, t1), max_attempts
    )
    return t0, t1, y.copy(), t_eval, rtol, atol, max_step, max_attempts


def _check_adaptive_tableau(tableau, dense: bool) -> None:
    """``ValueError`` unless ``tableau`` is an embedded pair (with dense output if needed)."""
    if not isinstance(tableau, ButcherTableau):
        raise ValueError(f"tableau must be a ButcherTableau, got {type(tableau).__name__}")
    if tableau.E is None or tableau.error_order is None:
        raise ValueError(
            f"tableau {tableau.name!r} has no embedded error estimate (E and error_order), "
            "which an adaptive step needs"
        )
    if dense and tableau.P is None:
        raise ValueError(f"tableau {tableau.name!r} has no dense output (P), which t_eval needs")
