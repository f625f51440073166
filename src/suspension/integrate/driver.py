"""The one adaptive loop, and the solvers built on it.

:func:`adaptive_loop` is the step-size control of every adaptive solver of the package: it
proposes a step, asks the *stages* (:mod:`suspension.integrate.stages`) for the trial step and
its error norm, accepts or retries smaller, and passes the accepted step to the output -- as
``scipy.integrate.OdeSolver`` has one loop and each method supplies its step. The solvers differ
only in their stages and their first step:

- :func:`solve_rk45`: one system, any embedded tableau (:class:`~.stages.SystemStages`);
- :func:`solve_rk45_batch`: N systems with one shared step (:class:`~.stages.BatchStages`);
- :func:`solve_rk45_linear`: N linear systems ``x' = A x + B u``, the step a polynomial in
  ``h A`` (:class:`~.stages.LinearStages`).

:func:`solve_fixed` takes fixed steps of any tableau with :func:`~.tableaus.rk_step`.

Shape convention: solutions are returned as ``y`` of shape ``(n_times, n_states)``, one row per
output time. This is the *transpose* of ``scipy.integrate.solve_ivp``'s ``sol.y``, which is
``(n_states, n_times)``; compare with ``sol.y.T``.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from suspension import _validation as check
from suspension.integrate.control import (
    MAX_ATTEMPTS,
    _batch_initial_step,
    _check_adaptive_tableau,
    _check_attempt,
    _check_batch,
    _check_controls,
    _check_problem,
    initial_step,
    step_factor,
)
from suspension.integrate.stages import (
    BatchStages,
    LinearStages,
    Stages,
    SystemStages,
    _CountedFunction,
)
from suspension.integrate.tableaus import (
    _FIXED_METHODS,
    DORMAND_PRINCE,
    ButcherTableau,
    _frozen,
    rk_step,
)

__all__ = [
    "Solution",
    "Attempt",
    "adaptive_loop",
    "solve_fixed",
    "solve_rk45",
    "solve_rk45_batch",
    "solve_rk45_linear",
]


@dataclass(frozen=True)
class Solution:
    """The result of an integration (immutable).

    Attributes
    ----------
    t : ndarray, shape (n_times,)
        Output times, s.
    y : ndarray, shape (n_times, n_states)
        The state at each output time, one row per time (the transpose of scipy's ``sol.y``).
    nfev : int
        Number of evaluations of the right-hand side, including those for the starting step.
    n_accepted : int
        Number of accepted steps.
    n_rejected : int
        Number of rejected step attempts (always 0 for a fixed-step method).
    step_sizes : ndarray, shape (n_accepted,)
        The size of each accepted step, s, in order.
    method : str
        Name of the method.
    """

    t: np.ndarray
    y: np.ndarray
    nfev: int
    n_accepted: int
    n_rejected: int
    step_sizes: np.ndarray
    method: str


@dataclass(frozen=True)
class Attempt:
    """One attempted step of the adaptive loop, accepted or rejected (what a callback receives).

    Attributes
    ----------
    t : float
        Time at the start of the step, s.
    h : float
        Size of the attempted step, s.
    y : ndarray, shape (n,)
        State at ``t``.
    y_new : ndarray, shape (n,)
        The proposed state at ``t + h``.
    error_norm : float
        Scaled RMS norm of the local error estimate (:func:`error_norm`); accepted if <= 1.
    accepted : bool
        Whether the step was accepted.
    """

    t: float
    h: float
    y: np.ndarray
    y_new: np.ndarray
    error_norm: float
    accepted: bool


def _frozen_solution(t, y, nfev, n_accepted, n_rejected, steps, method) -> Solution:
    return Solution(
        t=_frozen(t),
        y=_frozen(y),
        nfev=int(nfev),
        n_accepted=int(n_accepted),
        n_rejected=int(n_rejected),
        step_sizes=_frozen(steps),
        method=method,
    )


class _Output:
    """What a run returns: the end of every accepted step, or the states at ``t_eval``.

    ``y0`` is the initial state (of shape (n,), or (N, n) for a batch); the states are returned
    with the times on axis ``time_axis`` (1 for a batch: one trajectory per system).
    """

    def __init__(self, t0: float, y0: np.ndarray, t_eval, time_axis: int = 0):
        self.t_eval, self.time_axis = t_eval, time_axis
        if t_eval is None:
            self.times, self.rows = [t0], [y0]
        else:  # written in place, step by step
            self.eval_times, self.next = t_eval.tolist(), 0
            shape = list(y0.shape)
            shape.insert(time_axis, t_eval.size)
            self.states = np.empty(shape)
            self.by_time = np.moveaxis(self.states, time_axis, 0)  # a view: the times first

    def record(self, t: float, t_new: float, h: float, y_new: np.ndarray, stages: Stages):
        """Keep the accepted step of ``stages`` from ``t`` to ``t_new = t + h`` (s)."""
        if self.t_eval is None:
            self.times.append(t_new)
            self.rows.append(y_new)
            return
        stop = bisect.bisect_right(self.eval_times, t_new, self.next)
        if stop > self.next:
            theta = (self.t_eval[self.next : stop] - t) / h
            self.by_time[self.next : stop] = stages.dense(theta)
            self.next = stop

    def result(self):
        """``(times, states)``: shapes (n_times,) and the state's with the times inserted."""
        if self.t_eval is not None:
            return self.t_eval, self.states
        return np.array(self.times), np.swapaxes(np.stack(self.rows), 0, self.time_axis)


def adaptive_loop(
    stages: Stages,
    t_span,
    y: np.ndarray,
    h_abs: float,
    max_step: float,
    max_attempts: int,
    output: _Output,
    callback: Callable[[Attempt], object] | None = None,
) -> tuple[list[float], int]:
    """The adaptive step-size loop of every adaptive solver, over a method's ``stages``.

    Each step is tried with the proposed size; it is accepted when the scaled error norm the
    stages return is at most 1, and the next size follows from :func:`~.control.step_factor`
    (no growth right after a rejection); a rejected step is tried again, smaller.

    Parameters
    ----------
    stages : Stages
        The method on the problem: ``attempt``, ``dense`` and ``accept``
        (:class:`~suspension.integrate.stages.Stages`).
    t_span : (float, float)
        Start and end time ``(t0, t1)``, s, checked (``t0 < t1``).
    y : ndarray
        State at ``t0``, shape (n,) or (N, n) for a batch.
    h_abs : float
        Size of the first step to try, s.
    max_step : float
        Largest allowed step, s.
    max_attempts : int
        Bound on the step attempts, accepted and rejected together.
    output : _Output
        Receives every accepted step (its end, or the dense output at the requested times).
    callback : callable, optional
        Called as ``callback(attempt)`` with an :class:`Attempt` after every attempt.

    Returns
    -------
    steps : list of float
        The sizes of the accepted steps, s, in order.
    n_rejected : int
        The number of rejected attempts.

    Raises
    ------
    IntegrationError
        If the step size falls below round-off level, or ``max_attempts`` is reached.
    """
    t, t1 = t_span
    steps: list[float] = []
    n_rejected = 0
    # --- the adaptive loop
    while t < t1:
        min_step = 10.0 * abs(math.nextafter(t, math.inf) - t)  # the round-off level at t
        h_abs = min(max(h_abs, min_step), max_step)
        rejected = False
        while True:
            _check_attempt(len(steps) + n_rejected, max_attempts, t, t1, h_abs, min_step)
            t_new = min(t + h_abs, t1)
            h = t_new - t
            y_new, norm = stages.attempt(t, y, h)  # the stages, the error estimate, its norm
            if callback is not None:
                callback(Attempt(t=t, h=h, y=y, y_new=y_new, error_norm=norm, accepted=norm <= 1.0))
            if norm <= 1.0:
                factor = step_factor(norm, stages.error_order)
                h_abs = h * (min(1.0, factor) if rejected else factor)  # no growth after a reject
                break
            h_abs = h * step_factor(norm, stages.error_order)  # try again, smaller
            rejected = True
            n_rejected += 1
        output.record(t, t_new, h, y_new, stages)  # the new state, or t_eval inside the step
        stages.accept()  # FSAL: the last stage is the first of the next step
        steps.append(h)
        t, y = t_new, y_new
    # --- end of the adaptive loop
    return steps, n_rejected


def solve_fixed(fun: Callable, t_span, y0, dt: float, method="rk4") -> Solution:
    """Integrate ``dy/dt = fun(t, y)`` with a fixed step size.

    Parameters
    ----------
    fun : callable
        Right-hand side ``fun(t, y)`` returning an array shaped like ``y0``.
    t_span : (float, float)
        Start and end time ``(t0, t1)``, s, with ``t0 < t1``.
    y0 : array_like, shape (n,)
        Initial state.
    dt : float
        Step size, s. The steps are ``t0, t0 + dt, ...``; if ``(t1 - t0) / dt`` is not a whole
        number the last step is shortened to end exactly at ``t1``.
    method : {"euler", "rk4", "dopri5"} or ButcherTableau
        ``"euler"`` (order 1), ``"rk4"`` (order 4) or ``"dopri5"`` (the fifth-order solution
        of Dormand-Prince, used without its error control), or any explicit tableau.

    Returns
    -------
    Solution
        ``t`` the step times (shape ``(n_steps + 1,)``) and ``y`` the states there,
        shape ``(n_steps + 1, n)``.
    """
    t0, t1, y = _check_problem(fun, t_span, y0)
    dt = check.positive("dt", dt, "s")
    if isinstance(method, ButcherTableau):
        tableau = method
    elif isinstance(method, str) and method in _FIXED_METHODS:
        tableau = _FIXED_METHODS[method]
    else:
        raise ValueError(
            f"method must be one of {sorted(_FIXED_METHODS)} or a ButcherTableau, got {method!r}"
        )
    counted = _CountedFunction(fun, y.size)
    n_steps = max(1, int(math.ceil((t1 - t0) / dt - 1e-9)))
    times = t0 + dt * np.arange(n_steps + 1)
    times[-1] = t1
    states = np.empty((n_steps + 1, y.size))
    states[0] = y
    f = None
    for i in range(n_steps):
        if f is None:
            f = counted(times[i], y)
        y, K = rk_step(counted, times[i], y, f, times[i + 1] - times[i], tableau)
        f = K[-1] if tableau.fsal else None
        states[i + 1] = y
    return _frozen_solution(times, states, counted.calls, n_steps, 0, np.diff(times), tableau.name)


def solve_rk45(
    fun: Callable,
    t_span,
    y0,
    t_eval=None,
    rtol: float = 1e-6,
    atol=1e-9,
    max_step: float = np.inf,
    first_step: float | None = None,
    *,
    max_attempts: int = MAX_ATTEMPTS,
    tableau: ButcherTableau = DORMAND_PRINCE,
    callback: Callable[[Attempt], object] | None = None,
) -> Solution:
    """Integrate ``dy/dt = fun(t, y)`` with an adaptive embedded Runge-Kutta pair.

    By default the Dormand-Prince 5(4) pair. Each step is accepted when the scaled RMS norm of
    the embedded error estimate is at most 1 (tolerance ``atol + rtol * |y|`` per component);
    the next step size follows from :func:`step_factor` (safety 0.9, change limited to
    0.2 ... 10, no growth right after a rejection). The solution is propagated with the
    higher-order formula (local extrapolation) and evaluated at ``t_eval`` by the tableau's
    continuous extension (fourth order for Dormand-Prince).

    Parameters
    ----------
    fun : callable
        Right-hand side ``fun(t, y)`` returning an array shaped like ``y0``.
    t_span : (float, float)
        Start and end time ``(t0, t1)``, s, with ``t0 < t1``.
    y0 : array_like, shape (n,)
        Initial state.
    t_eval : array_like, shape (m,), optional
        Increasing output times within ``t_span``. Default: the times of the accepted steps
        (including ``t0``).
    rtol : float
        Relative tolerance, at least ``100 * machine epsilon``.
    atol : float or array_like, shape (n,)
        Absolute tolerance (state units), >= 0; an array gives one per state.
    max_step : float
        Largest allowed step, s (default unlimited).
    first_step : float, optional
        Size of the first step, s; default chosen by :func:`initial_step`.
    max_attempts : int, keyword-only
        Bound on the work: at most this many steps are tried (accepted and rejected together,
        ``n_stages`` evaluations of ``fun`` each). An explicit method on a stiff system (a very
        stiff spring) needs steps far shorter than the motion it resolves; the bound turns an
        hours-long run into a clear error. Default :data:`MAX_ATTEMPTS`.
    tableau : ButcherTableau, keyword-only
        An embedded pair (with error weights ``E`` and ``error_order``; with a dense-output
        matrix ``P`` if ``t_eval`` is given). Default :data:`DORMAND_PRINCE`.
    callback : callable, optional, keyword-only
        Called as ``callback(attempt)`` with an :class:`Attempt` after every attempted step,
        accepted or rejected: the hook to record or plot what the controller does.

    Returns
    -------
    Solution
        ``t``, ``y`` (shape ``(n_times, n)``), the cost ``nfev``, ``n_accepted``,
        ``n_rejected`` and the accepted ``step_sizes``.

    Raises
    ------
    IntegrationError
        If the step size falls below round-off level (a singular or extremely stiff problem),
        or the run needs more than ``max_attempts`` steps.
    """
    t0, t1, y = _check_problem(fun, t_span, y0)
    rtol, atol, max_step, t_eval, max_attempts = _check_controls(
        rtol, atol, y.shape, max_step, t_eval, (t0, t1), max_attempts
    )
    _check_adaptive_tableau(tableau, dense=t_eval is not None)
    if callback is not None and not callable(callback):
        raise ValueError(f"callback must be a callable callback(attempt) or None, got {callback!r}")
    counted = _CountedFunction(fun, y.size)

    f = counted(t0, y)
    if first_step is None:
        h_abs = initial_step(counted, t0, y, f, t1, tableau.error_order, rtol, atol, max_step)
    else:
        h_abs = check.positive("first_step", first_step, "s")
        if h_abs > t1 - t0:
            raise ValueError(
                f"first_step must not exceed the interval length {t1 - t0!r} s, got {h_abs!r}"
            )
    stages = SystemStages(counted, f, tableau, rtol, atol)
    output = _Output(t0, y, t_eval)
    steps, n_rejected = adaptive_loop(
        stages, (t0, t1), y, h_abs, max_step, max_attempts, output, callback
    )
    times, states = output.result()
    return _frozen_solution(
        times,
        states,
        counted.calls,
        len(steps),
        n_rejected,
        steps,
        "rk45" if tableau is DORMAND_PRINCE else tableau.name,
    )


def _shared_run(stages, rhs, problem, controls):
    """The first step size (from ``rhs(t, Y)``, the derivative without the stages' state), then
    the one adaptive loop over ``stages`` with a shared step: ``(times, states, steps,
    n_rejected)``, the states of shape (N, n_times, n).

    ``problem`` is ``(t0, t1, y, f, t_eval)`` and ``controls`` ``(rtol, atol, max_step,
    max_attempts)``, as checked by :func:`~.control._check_batch`.
    """
    t0, t1, y, f, t_eval = problem
    rtol, atol, max_step, max_attempts = controls
    h_abs = _batch_initial_step(rhs, t0, y, f, t1, stages.error_order, rtol, atol, max_step)
    output = _Output(t0, y, t_eval, time_axis=1)
    steps, n_rejected = adaptive_loop(stages, (t0, t1), y, h_abs, max_step, max_attempts, output)
    times, states = output.result()
    return times, states, steps, n_rejected


def solve_rk45_batch(
    fun: Callable,
    t_span,
    y0,
    t_eval=None,
    rtol: float = 1e-6,
    atol=1e-9,
    max_step: float = np.inf,
    forcing: Callable | None = None,
    *,
    max_attempts: int = MAX_ATTEMPTS,
) -> Solution:
    """Integrate N systems ``dy_i/dt = f_i(t, y_i)`` together by Dormand-Prince 5(4).

    The same method and controller as :func:`solve_rk45`, on a batch: every step is taken by
    all systems with **one shared step size**, accepted when the error norm of **every** system
    (:func:`error_norm` of each row) is at most 1, and the next step follows from the largest
    of those norms -- the worst system controls the step. What is guaranteed: on every accepted
    step each system's *estimated local* error norm is at most 1 (its own tolerance). The
    shared step history is not the one a system would take alone (a step may be longer than
    its own controller would choose right after a hard system's rejection, or shorter), so the
    answers differ from solo runs by about the tolerance, not by round-off. The batch costs the
    steps of its hardest member, but each step is one vectorized operation on all of them.

    An input that depends on time only (a road) can be given apart as ``forcing``: it is
    evaluated once per step attempt, at all its stage times together, for every system. For
    linear systems :func:`solve_rk45_linear` takes the same steps faster.

    Parameters
    ----------
    fun : callable
        ``fun(t, Y) -> dY/dt`` (without the forcing) for ``Y`` of shape (N, n), all systems.
    t_span : (float, float)
        Start and end time ``(t0, t1)``, s, with ``t0 < t1``.
    y0 : array_like, shape (N, n)
        Initial state of each system, one row per system.
    t_eval : array_like, shape (m,), optional
        Increasing output times within ``t_span`` (default: the accepted steps).
    rtol, atol, max_step
        As in :func:`solve_rk45` (``atol`` a number or one value per state, shape (n,)).
    forcing : callable, optional
        ``forcing(t, h) -> G``, the time-only part of the right-hand side at the stage times
        ``t + C[1:] h`` of a step from ``t`` of size ``h`` (``h = 0`` asks for time ``t``
        alone), shape (s - 1, N, n) or broadcastable to it; ``dY/dt = fun(t, Y) + G``.
    max_attempts : int
        Bound on the shared steps tried, as in :func:`solve_rk45`.

    Returns
    -------
    Solution
        ``y`` of shape ``(N, n_times, n)`` (one trajectory per system); ``nfev`` counts the
        evaluations of ``fun`` (each for all N systems), ``n_accepted`` and ``n_rejected`` the
        shared steps, ``step_sizes`` the accepted ones.
    """
    if not callable(fun) or (forcing is not None and not callable(forcing)):
        raise ValueError(f"fun (and forcing) must be callables, got {fun!r} and {forcing!r}")
    t0, t1, y, t_eval, rtol, atol, max_step, max_attempts = _check_batch(
        fun, t_span, y0, t_eval, rtol, atol, max_step, max_attempts
    )
    stages = BatchStages(fun, forcing, y, rtol, atol)
    first = stages.first_inputs(t0)
    f = stages.rhs(t0, y, first[0])
    stages.start(f)
    times, states, steps, n_rejected = _shared_run(
        stages,
        lambda t, Y: stages.rhs(t, Y, stages.inputs(t, 0.0)[0]),
        (t0, t1, y, f, t_eval),
        (rtol, atol, max_step, max_attempts),
    )
    return _frozen_solution(times, states, stages.calls, len(steps), n_rejected, steps, "rk45")


def solve_rk45_linear(
    A,
    B,
    inputs: Callable,
    t_span,
    y0,
    t_eval=None,
    rtol: float = 1e-6,
    atol=1e-9,
    max_step: float = np.inf,
    *,
    max_attempts: int = MAX_ATTEMPTS,
) -> Solution:
    """Integrate N linear systems ``x_i' = A_i x_i + B_i u(t)`` together by Dormand-Prince 5(4).

    The method, the controller and the shared step of :func:`solve_rk45_batch`, with the
    arithmetic of a linear system: a Runge-Kutta step on ``x' = A x + B u`` is a polynomial in
    ``h A`` applied to ``x`` and to ``h B u`` at the stage times
    (:func:`linear_step_coefficients`). The powers ``A^j x`` (``j = 0 ... 7``) of every
    system are one product with the precomputed powers of ``A`` per accepted step, the same for
    every attempt from it; an attempt is then a single product giving the new state and its
    error estimate for all systems, instead of six evaluations of the right-hand side. The
    results equal those of :func:`solve_rk45_batch` up to rounding (the sums are formed in
    another order): the same number of steps, of sizes equal to about 1e-6 relative (the
    controller carries the rounding of the error estimate on), states to about 1e-11 of their
    peak (tested). The powers stay well scaled because an accepted step keeps ``h A`` inside
    the method's stability region.

    Parameters
    ----------
    A : array_like, shape (N, n, n)
        State matrices, one per system (1/s, 1/s^2 ... in the units of the state).
    B : array_like, shape (N, n, m)
        Input matrices.
    inputs : callable
        ``inputs(t, h) -> U``, the input ``u`` (shared by all systems) at the stage times
        ``t + C[1:] h`` of a step from ``t`` of size ``h`` (``h = 0`` asks for ``t`` in row
        0), shape (s - 1, m).
    t_span, y0, t_eval, rtol, atol, max_step, max_attempts
        As in :func:`solve_rk45_batch`; ``y0`` of shape (N, n).

    Returns
    -------
    Solution
        As :func:`solve_rk45_batch`, ``nfev`` counting the equivalent evaluations.
    """
    if not callable(inputs):
        raise ValueError(f"inputs must be a callable inputs(t, h), got {inputs!r}")
    t0, t1, y, t_eval, rtol, atol, max_step, max_attempts = _check_batch(
        inputs, t_span, y0, t_eval, rtol, atol, max_step, max_attempts
    )
    A, B = check.finite_array("A", A), check.finite_array("B", B)
    N, n = y.shape
    if A.shape != (N, n, n) or B.ndim != 3 or B.shape[:2] != (N, n):
        raise ValueError(
            f"A and B must have shapes {(N, n, n)} and {(N, n)} + (m,) for y0 of shape {y.shape}, "
            f"got {A.shape} and {B.shape}"
        )
    stages = LinearStages(A, B, inputs, rtol, atol)
    u0 = stages.check_inputs(t0)

    def rhs(t, Y, u):
        return np.matmul(A, Y[:, :, None])[:, :, 0] + B @ u

    f = rhs(t0, y, u0)
    stages.start(y, u0)
    times, states, steps, n_rejected = _shared_run(
        stages,
        lambda t, Y: rhs(t, Y, np.asarray(inputs(t, 0.0), dtype=float)[0]),
        (t0, t1, y, f, t_eval),
        (rtol, atol, max_step, max_attempts),
    )
    nfev = 2 + (DORMAND_PRINCE.stages - 1) * (len(steps) + n_rejected)  # as solve_rk45_batch
    return _frozen_solution(times, states, nfev, len(steps), n_rejected, steps, "rk45")
