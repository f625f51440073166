"""The stage protocol: what the one adaptive loop asks of a method on a problem.

The adaptive driver (:mod:`suspension.integrate.driver`) proposes a step size; the *stages*
take the trial step and say how large its error is. Like a ``scipy.integrate.OdeSolver``
subclass supplies ``_step_impl`` to a single loop, each kind of problem supplies one object
with three methods (the protocol :class:`Stages`):

- ``attempt(t, y, h) -> (y_new, norm)``: one trial step of size ``h`` (s) from the state
  ``y`` at ``t`` (s): the proposed state at ``t + h`` and the scaled error norm of the
  embedded estimate (accepted when ``norm <= 1``);
- ``dense(theta)``: the states at ``t + theta h`` inside the last attempted step;
- ``accept()``: the last attempt was accepted; its end starts the next step (FSAL: its last
  stage is the next step's first).

Three implementations:

- :class:`SystemStages`: one system ``y' = fun(t, y)`` by any embedded tableau
  (:func:`~suspension.integrate.tableaus.rk_step`, :func:`~.control.error_estimate`,
  :func:`~.control.error_norm`), for :func:`~suspension.integrate.solve_rk45`;
- :class:`BatchStages`: N systems ``Y' = fun(t, Y) + forcing`` with one shared step,
  accepted when every system's norm is at most 1, for
  :func:`~suspension.integrate.solve_rk45_batch`;
- :class:`LinearStages`: N linear systems ``x' = A x + B u(t)``, a step being a polynomial in
  ``h A`` (:func:`linear_step_coefficients`), for
  :func:`~suspension.integrate.solve_rk45_linear`.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from suspension.integrate.control import (
    _batch_error_norm,
    _check_adaptive_tableau,
    error_estimate,
    error_norm,
)
from suspension.integrate.tableaus import DORMAND_PRINCE, ButcherTableau, dense_output, rk_step

__all__ = ["Stages", "SystemStages", "BatchStages", "LinearStages", "linear_step_coefficients"]


class Stages(Protocol):
    """The arithmetic of a method on a problem, one step attempt at a time.

    Attributes
    ----------
    error_order : int
        Order of the embedded method: its local error is ~ ``h**(error_order + 1)``, which
        sets the exponent of :func:`~suspension.integrate.control.step_factor`.
    """

    error_order: int

    def attempt(self, t: float, y: np.ndarray, h: float) -> tuple[np.ndarray, float]:
        """Try one step of size ``h`` (s) from the state ``y`` at time ``t`` (s).

        Returns
        -------
        y_new : ndarray, shaped like ``y``
            The proposed state at ``t + h``.
        norm : float
            Scaled RMS norm of the local error estimate (the largest over the systems of a
            batch); the step is accepted when it is at most 1.
        """

    def dense(self, theta: np.ndarray) -> np.ndarray:
        """The states at ``t + theta h`` inside the last attempted step, ``theta`` of shape
        (m,) in ``[0, 1]``: shape ``(m,) + y.shape``."""

    def accept(self) -> None:
        """The last attempt is accepted: its end ``(t + h, y_new)`` starts the next step."""


class _CountedFunction:
    """Wraps ``fun(t, y)``: counts evaluations and checks the returned shape."""

    def __init__(self, fun, n: int):
        self.fun = fun
        self.n = n
        self.calls = 0

    def __call__(self, t, y):
        self.calls += 1
        value = np.asarray(self.fun(t, y), dtype=float)
        if value.shape != (self.n,):
            raise ValueError(
                f"fun(t, y) must return an array of shape ({self.n},) like y0, "
                f"got shape {value.shape}"
            )
        return value


class SystemStages:
    """The stages of one system ``dy/dt = fun(t, y)`` by an embedded Runge-Kutta pair.

    Parameters
    ----------
    fun : callable
        Right-hand side ``fun(t, y) -> dy/dt``, shape (n,) (wrapped to count its calls).
    f : ndarray, shape (n,)
        ``fun(t0, y0)``, the first stage of the first step.
    tableau : ButcherTableau
        An embedded pair (``E`` and ``error_order``; ``P`` if :meth:`dense` is used).
    rtol : float
        Relative tolerance of :func:`~suspension.integrate.control.error_norm`.
    atol : float or ndarray, shape (n,)
        Absolute tolerance, in the units of the state.
    """

    def __init__(self, fun, f, tableau: ButcherTableau, rtol: float, atol):
        self.fun, self.f, self.tableau = fun, f, tableau
        self.rtol, self.atol = rtol, atol
        self.error_order = tableau.error_order

    def attempt(self, t, y, h):
        """One trial step of size ``h`` (s) from ``y`` at ``t`` (s): ``(y_new, norm)``."""
        if self.f is None:
            self.f = self.fun(t, y)  # not FSAL: the first stage of this step costs an evaluation
        y_new, K = rk_step(self.fun, t, y, self.f, h, self.tableau)
        norm = error_norm(error_estimate(K, h, self.tableau), y, y_new, self.rtol, self.atol)
        self.y, self.h, self.K = y, h, K
        return y_new, norm

    def dense(self, theta):
        return dense_output(self.y, self.K, self.h, theta, self.tableau)

    def accept(self):
        # FSAL: the last stage is f(t_new, y_new), the first stage of the next step
        self.f = self.K[-1] if self.tableau.fsal else None


class BatchStages:
    """Dormand-Prince stages of a batch ``dY/dt = fun(t, Y) + forcing``, one shared step.

    Parameters
    ----------
    fun : callable
        ``fun(t, Y) -> dY/dt`` (without the forcing) for ``Y`` of shape (N, n).
    forcing : callable or None
        ``forcing(t, h) -> G``, the time-only part at the stage times ``t + C[1:] h``, shape
        (s - 1, N, n) or broadcastable to it (see :func:`~suspension.integrate.solve_rk45_batch`).
    y0 : ndarray, shape (N, n)
        The initial states.
    rtol : float
        Relative tolerance.
    atol : float or ndarray, shape (n,)
        Absolute tolerance, in the units of the state.

    Call :meth:`start` with ``f0 = rhs(t0, y0, first_inputs(t0)[0])`` before the first attempt;
    ``calls`` counts the evaluations of ``fun``.
    """

    error_order = DORMAND_PRINCE.error_order

    def __init__(self, fun, forcing, y0, rtol, atol):
        self.fun, self.forcing, self.shape = fun, forcing, y0.shape
        self.rtol, self.atol = rtol, atol
        self.calls = 0
        self.K = np.zeros((DORMAND_PRINCE.stages,) + y0.shape)  # zeros: stages not yet computed
        self.flat_K = self.K.reshape(self.K.shape[0], -1)  # a view: the stages as rows
        self.abs_y = np.abs(y0)  # |y| at the start of the step, for every attempt from it

    def start(self, f0):
        """Set ``f0 = dY/dt`` at the start, the first stage of the first step."""
        self.f = f0

    def inputs(self, t, h):
        if self.forcing is None:
            return np.zeros((DORMAND_PRINCE.stages - 1, 1, 1))
        return self.forcing(t, h)  # broadcast when added to the stages

    def first_inputs(self, t0):
        first = np.asarray(self.inputs(t0, 0.0), dtype=float)
        try:
            np.broadcast_shapes(first.shape, (DORMAND_PRINCE.stages - 1,) + self.shape)
        except ValueError:
            raise ValueError(
                f"forcing(t, h) must return shape {(DORMAND_PRINCE.stages - 1,) + self.shape} "
                f"(stages, N, n) or one broadcastable to it, got {first.shape}"
            ) from None
        return first

    def rhs(self, t, Y, G):
        self.calls += 1
        value = self.fun(t, Y)
        if self.calls == 1:  # checked once: the shape cannot change from call to call
            value = np.asarray(value, dtype=float)
            if value.shape != Y.shape:
                raise ValueError(f"fun(t, Y) must return shape {Y.shape} like Y, got {value.shape}")
        return value + G

    def attempt(self, t, y, h):
        tableau = DORMAND_PRINCE
        y_new = _batch_step(
            self.fun, t, y, self.f, h, h * tableau.A, tableau.C, self.inputs(t, h), self.K,
            self.flat_K,
        )  # fmt: skip
        self.calls += self.K.shape[0] - 1
        self.y, self.h, self.y_new = y, h, y_new
        error = h * (tableau.E @ self.flat_K).reshape(y.shape)
        return y_new, _batch_error_norm(error, self.abs_y, y_new, self.rtol, self.atol)

    def dense(self, theta):
        P = DORMAND_PRINCE.P
        powers = theta[:, None] ** np.arange(1, P.shape[1] + 1)
        Q = P.T @ self.flat_K  # (q, N n): the dense-output polynomials
        return self.y + self.h * (powers @ Q).reshape((theta.size,) + self.y.shape)

    def accept(self):
        self.f = self.K[-1].copy()  # FSAL: the last stage is f(t_new, y_new)
        self.abs_y = np.abs(self.y_new)


def _batch_step(fun, t, y, f, h, hA, C, G, K, flat_K):
    """One Dormand-Prince step of a batch; stages into ``K`` (s, N, n); returns ``y_new``.

    ``hA`` is the step times the tableau's ``A``; ``G[i - 1]`` the forcing at ``t + C[i] h``,
    the time of stage ``i``; ``flat_K`` is ``K`` seen as (s, N n). Row ``i`` of ``A`` is zero
    from column ``i`` on, so the whole of ``K`` (old stages included, all finite) can be used.
    """
    K[0] = f
    flat_y = y.reshape(-1)
    for i in range(1, K.shape[0]):
        y_stage = (flat_y + hA[i] @ flat_K).reshape(y.shape)
        K[i] = fun(t + C[i] * h, y_stage)
        K[i] += G[i - 1]
    return y_stage  # FSAL: the last stage is evaluated at the new solution


# --------------------------------------------------------------------------------------------
# Linear systems: the step as a polynomial in h A.
# --------------------------------------------------------------------------------------------


def linear_step_coefficients(tableau: ButcherTableau = DORMAND_PRINCE):
    """The step of an explicit Runge-Kutta method on ``y' = A y + u(t)`` as polynomials in ``hA``.

    With ``M = h A`` and ``v_l = h u(t + C[l] h)``, every scaled stage ``h K_i = M Y_i + v_i``
    (``Y_i = y + sum_l A_il h K_l``) is a polynomial in ``M`` applied to ``y`` and the ``v_l``:

        h K_i = sum_j a_ij M^j y + sum_j sum_l b_ijl M^j v_l,    j = 0 ... s,

    and so is every combination ``sum_i w_i h K_i`` of the stages. This gives those of the
    increment ``y_new - y`` (weights ``B``), the error estimate (``E``) and the dense-output
    polynomials (the columns of ``P``).

    Parameters
    ----------
    tableau : ButcherTableau
        An embedded pair with dense output.

    Returns
    -------
    a : ndarray, shape (2 + q, s + 1)
        Rows: increment, error, then the ``q`` dense-output coefficients of ``theta**1 ...
        theta**q``; column ``j`` multiplies ``M^j y``.
    b : ndarray, shape (2 + q, s + 1, s)
        ``b[r, j, l]`` multiplies ``M^j v_l``.
    """
    _check_adaptive_tableau(tableau, dense=True)
    s = tableau.stages
    a = np.zeros((s, s + 1))
    b = np.zeros((s, s + 1, s))
    for i in range(s):  # Y_i from the stages before it, then h K_i = M Y_i + v_i
        Y_a = tableau.A[i] @ a
        Y_a[0] += 1.0
        Y_b = np.tensordot(tableau.A[i], b, 1)
        a[i, 1:], b[i, 1:] = Y_a[:-1], Y_b[:-1]  # Y_i has degree i - 1 < s: nothing dropped
        b[i, 0, i] = 1.0
    weights = np.vstack([tableau.B, tableau.E, tableau.P.T])
    return weights @ a, np.tensordot(weights, b, 1)


_LINEAR_A, _LINEAR_B = linear_step_coefficients()


class LinearStages:
    """Dormand-Prince steps of ``x' = A x + B u(t)`` by :func:`linear_step_coefficients`.

    Per system the powers ``A^j`` (``j = 0 ... J - 1``) and ``A^j B``, kept as one matrix
    ``basis`` of shape (J + J m, N n): rows ``A^j x`` (renewed at every accepted step), then
    the rows ``(A^j B)[:, :, k]``. Any combination ``sum_j c_j h^j A^j x + sum_j A^j B d_j`` of
    a step, for all systems, is then a single product ``[c, d] @ basis``. An attempt is
    accepted when every system's error norm is at most 1, as in :class:`BatchStages`.

    Parameters
    ----------
    A : ndarray, shape (N, n, n)
        State matrices, one per system (1/s, 1/s^2 ... in the units of the state).
    B : ndarray, shape (N, n, m)
        Input matrices.
    inputs : callable
        ``inputs(t, h) -> U``, the input ``u`` at the stage times ``t + C[1:] h``, shape
        (s - 1, m) (see :func:`~suspension.integrate.solve_rk45_linear`).
    rtol : float
        Relative tolerance.
    atol : float or ndarray, shape (n,)
        Absolute tolerance, in the units of the state.

    Call :meth:`start` with the initial states and the input at ``t0`` before the first
    attempt.
    """

    error_order = DORMAND_PRINCE.error_order

    def __init__(self, A, B, inputs, rtol, atol):
        self.rtol, self.atol = rtol, atol
        N, n, m = B.shape
        J = DORMAND_PRINCE.stages + 1
        powers = np.empty((N, J, n, n))
        powers[:, 0] = np.eye(n)
        with np.errstate(over="ignore", invalid="ignore"):
            for j in range(1, J):
                powers[:, j] = powers[:, j - 1] @ A
        if not np.all(np.isfinite(powers)):
            raise ValueError(
                f"A is too large for its powers up to A^{J - 1} (a largest entry of "
                f"{np.abs(A).max():.3g}): the linear batch needs them finite; integrate such a "
                "stiff system by an exact discretization"
            )
        # row form, x (1, n) @ (n, J n): entries (j, r) of A^j x
        self.powers_T = np.ascontiguousarray(np.transpose(powers, (0, 3, 1, 2))).reshape(
            N, n, J * n
        )
        self.basis = np.empty((J + J * m, N * n))
        # (A^j B)[N, r, k] in rows (j, k), columns (N, r)
        self.basis[J:] = np.transpose(powers @ B[:, None], (1, 3, 0, 2)).reshape(J * m, N * n)
        self.state_rows = self.basis[:J].reshape(J, N, n)  # a view: A^j x, filled by start()
        self.inputs = inputs
        # the power of h that multiplies each row of the basis: h^j for A^j x, h^(j+1) for A^j B
        self.exponents = np.concatenate([np.arange(J), np.repeat(np.arange(1, J + 1), m)]) * 1.0
        self.step_coefficients = np.empty((2, self.basis.shape[0]))
        self.step_coefficients[:, :J] = _LINEAR_A[:2]
        self.dense_exponents = np.arange(1.0, _LINEAR_A.shape[0] - 1)
        self.dense_b = _LINEAR_B[2:].reshape(_LINEAR_A.shape[0] - 2, -1)
        self.U = np.empty((DORMAND_PRINCE.stages, m))
        self.shape, self.J = (N, n), J

    def check_inputs(self, t0):
        first = np.asarray(self.inputs(t0, 0.0), dtype=float)
        expected = (DORMAND_PRINCE.stages - 1, self.U.shape[1])
        if first.shape != expected:
            raise ValueError(
                f"inputs(t, h) must return shape {expected} (stages, m), got {first.shape}"
            )
        return first[0]

    def start(self, y, u0):
        """Start a step from the states ``y`` (N, n), with the input ``u0`` (m,) at its time."""
        N, n = self.shape
        self.abs_y = np.abs(y)  # |y| at the start of the step, for every attempt from it
        Z = np.matmul(y[:, None, :], self.powers_T).reshape(N, self.J, n)
        self.state_rows[...] = Z.transpose(1, 0, 2)
        self.U[0] = u0

    def _combine(self, coefficients, b, h):
        """``sum_j a_rj h^j A^j x + sum_j A^j B (h^(j+1) sum_l b_rjl u_l)``: shape (r, N n).

        ``coefficients`` (r, J + J m) holds ``a`` in its first ``J`` columns and receives the
        rest, ``b`` of shape (r, J, s); both are scaled by the powers of ``h`` in place.
        """
        r = len(coefficients)
        np.matmul(b, self.U, out=coefficients[:, self.J :].reshape(r, self.J, -1))
        coefficients *= h**self.exponents
        return coefficients @ self.basis

    def attempt(self, t, y, h):
        self.U[1:] = self.inputs(t, h)
        self.y, self.h = y, h
        coefficients = self.step_coefficients.copy()
        step = self._combine(coefficients, _LINEAR_B[:2], h).reshape(2, *self.shape)
        self.y_new = y + step[0]
        return self.y_new, _batch_error_norm(step[1], self.abs_y, self.y_new, self.rtol, self.atol)

    def dense(self, theta):
        powers = theta[:, None] ** self.dense_exponents  # (m, q)
        coefficients = np.empty((theta.size, self.basis.shape[0]))
        np.matmul(powers, _LINEAR_A[2:], out=coefficients[:, : self.J])
        b = (powers @ self.dense_b).reshape(theta.size, self.J, -1)
        return self.y + self._combine(coefficients, b, self.h).reshape(theta.size, *self.shape)

    def accept(self):
        self.U[0] = self.U[-1]  # the input at the new time: the last stage's
        self.start(self.y_new, self.U[0])
