"""Butcher tableaus and the one step function of every explicit Runge-Kutta method.

A Runge-Kutta method is *data*: its Butcher tableau. For ``s`` stages the step from ``t`` to
``t + h`` computes the stage derivatives

    k_1 = f(t, y),    k_i = f(t + c_i h, y + h sum_j a_ij k_j)   (i = 2 ... s),

and combines them as ``y_new = y + h sum_i b_i k_i``. This module keeps those arrays in a
:class:`ButcherTableau` (with the error weights ``E`` of an embedded pair and the dense-output
matrix ``P``), defines Euler, RK4 and Dormand-Prince 5(4), and has the one step function,
:func:`rk_step`, with the continuous extension :func:`dense_output` of a step.

References
----------
E. Hairer, S. P. Norsett, G. Wanner, *Solving Ordinary Differential Equations I: Nonstiff
Problems*, 2nd ed., Springer, 1993: Sec. II.1 (Butcher tableaux), II.5 (the Dormand-Prince
pair, table 5.2) and II.6 (dense output, the continuous extension of DOPRI5).
J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta formulae", *J. Comput. Appl.
Math.* 6 (1980) 19-26.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

__all__ = ["ButcherTableau", "EULER", "RK4", "DORMAND_PRINCE", "rk_step", "dense_output"]


def _frozen(array) -> np.ndarray:
    """A float copy of ``array`` that cannot be modified in place."""
    out = np.array(array, dtype=float)
    out.setflags(write=False)
    return out


def _fractions(rows) -> np.ndarray:
    """A float array from nested lists of exact fractions (given as ``Fraction`` or int)."""
    return np.array([[float(value) for value in row] for row in rows])


@dataclass(frozen=True)
class ButcherTableau:
    """The coefficients that define an explicit Runge-Kutta method.

    Attributes
    ----------
    name : str
        Name shown in results and messages.
    C : ndarray, shape (s,)
        Nodes: stage ``i`` is evaluated at ``t + C[i] h``. ``C[0] = 0``.
    A : ndarray, shape (s, s)
        Stage coefficients, strictly lower triangular for an explicit method.
    B : ndarray, shape (s,)
        Weights of the solution that is propagated.
    order : int
        Order of the propagated solution (global error ~ h**order).
    E : ndarray, shape (s,) or None
        Error weights ``B - B_hat`` of an embedded method; the local error estimate of a step
        is ``h * E @ K``. ``None`` for a method without error estimate.
    error_order : int or None
        Order of the embedded (lower-order) method; its local error is ~ h**(error_order + 1).
    P : ndarray, shape (s, q) or None
        Dense output: ``y(t + theta h) = y + h * sum_j (K.T @ P)[:, j] * theta**(j + 1)``.
    fsal : bool
        "First same as last": the last stage is evaluated at ``(t + h, y_new)``, so it is the
        first stage of the next step and costs nothing there.
    """

    name: str
    C: np.ndarray
    A: np.ndarray
    B: np.ndarray
    order: int
    E: np.ndarray | None = None
    error_order: int | None = None
    P: np.ndarray | None = None
    fsal: bool = False

    def __post_init__(self) -> None:
        for name in ("C", "A", "B", "E", "P"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, _frozen(value))
        stages = self.C.size
        if self.A.shape != (stages, stages) or self.B.shape != (stages,):
            raise ValueError(
                f"tableau {self.name!r}: C, A and B must have shapes (s,), (s, s), (s,); "
                f"got {self.C.shape}, {self.A.shape}, {self.B.shape}"
            )
        if np.any(np.triu(self.A) != 0.0):
            raise ValueError(f"tableau {self.name!r}: A must be strictly lower triangular")

    @property
    def stages(self) -> int:
        """Number of stages ``s`` (function evaluations per step, one fewer if FSAL)."""
        return int(self.C.size)


def _euler() -> ButcherTableau:
    return ButcherTableau(name="euler", C=[0.0], A=[[0.0]], B=[1.0], order=1)


def _rk4() -> ButcherTableau:
    half = Fraction(1, 2)
    sixth, third = Fraction(1, 6), Fraction(1, 3)
    return ButcherTableau(
        name="rk4",
        C=[0.0, 0.5, 0.5, 1.0],
        A=_fractions([[0, 0, 0, 0], [half, 0, 0, 0], [0, half, 0, 0], [0, 0, 1, 0]]),
        B=[float(sixth), float(third), float(third), float(sixth)],
        order=4,
    )


def _dormand_prince() -> ButcherTableau:
    F = Fraction
    C = [0, F(1, 5), F(3, 10), F(4, 5), F(8, 9), 1, 1]
    # Fifth-order weights; the seventh stage is f(t + h, y_new), used only for the error
    # estimate and dense output, and re-used as the first stage of the next step (FSAL).
    B = [F(35, 384), 0, F(500, 1113), F(125, 192), F(-2187, 6784), F(11, 84), 0]
    B_hat = [
        F(5179, 57600),
        0,
        F(7571, 16695),
        F(393, 640),
        F(-92097, 339200),
        F(187, 2100),
        F(1, 40),
    ]
    A = [
        [0, 0, 0, 0, 0, 0, 0],
        [F(1, 5), 0, 0, 0, 0, 0, 0],
        [F(3, 40), F(9, 40), 0, 0, 0, 0, 0],
        [F(44, 45), F(-56, 15), F(32, 9), 0, 0, 0, 0],
        [F(19372, 6561), F(-25360, 2187), F(64448, 6561), F(-212, 729), 0, 0, 0],
        [F(9017, 3168), F(-355, 33), F(46732, 5247), F(49, 176), F(-5103, 18656), 0, 0],
        B[:6] + [0],
    ]
    E = [b - b_hat for b, b_hat in zip(B, B_hat)]
    # Continuous extension of order 4 (Hairer, Norsett & Wanner, Sec. II.6, the "d" row of
    # DOPRI5): y(t + theta h) = y + theta r2 + theta (1 - theta) r3 + theta^2 (1 - theta) r4
    #                           + theta^2 (1 - theta)^2 r5,
    # with r2 = h B.K, r3 = h k1 - r2, r4 = 2 r2 - h k1 - h k7 and r5 = h D.K. Expanding in
    # powers of theta gives the columns of P (coefficients of theta, theta^2, theta^3, theta^4).
    D = [
        F(-12715105075, 11282082432),
        0,
        F(87487479700, 32700410799),
        F(-10690763975, 1880347072),
        F(701980252875, 199316789632),
        F(-1453857185, 822651844),
        F(69997945, 29380423),
    ]
    first = [1, 0, 0, 0, 0, 0, 0]
    last = [0, 0, 0, 0, 0, 0, 1]
    P = [
        [e1, 3 * b - 2 * e1 - e7 + d, -2 * b + e1 + e7 - 2 * d, d]
        for b, d, e1, e7 in zip(B, D, first, last)
    ]
    return ButcherTableau(
        name="dopri5",
        C=[float(c) for c in C],
        A=_fractions(A),
        B=[float(b) for b in B],
        order=5,
        E=[float(e) for e in E],
        error_order=4,
        P=_fractions(P),
        fsal=True,
    )


#: Explicit (forward) Euler: one stage, order 1.
EULER = _euler()
#: The classic fourth-order Runge-Kutta method: four stages, order 4.
RK4 = _rk4()
#: Dormand-Prince 5(4): seven stages (FSAL, so six evaluations a step), order 5 with an
#: embedded order-4 error estimate and a fourth-order dense output.
DORMAND_PRINCE = _dormand_prince()

_FIXED_METHODS = {"euler": EULER, "rk4": RK4, "dopri5": DORMAND_PRINCE}

# --------------------------------------------------------------------------------------------
# Stage arithmetic: one step of any explicit Runge-Kutta method.
# --------------------------------------------------------------------------------------------


def rk_step(fun, t: float, y: np.ndarray, f: np.ndarray, h: float, tableau: ButcherTableau):
    """Take one step of an explicit Runge-Kutta method.

    Parameters
    ----------
    fun : callable
        Right-hand side ``fun(t, y) -> dy/dt``, an array of shape ``(n,)``.
    t : float
        Time at the start of the step, s.
    y : ndarray, shape (n,)
        State at ``t``.
    f : ndarray, shape (n,)
        ``fun(t, y)``, the first stage (already known: from the previous step if FSAL).
    h : float
        Step size, s.
    tableau : ButcherTableau
        The method.

    Returns
    -------
    y_new : ndarray, shape (n,)
        The state at ``t + h``.
    K : ndarray, shape (s, n)
        The stage derivatives, one per row; with an FSAL tableau ``K[-1] = fun(t + h, y_new)``.
    """
    A, C = tableau.A, tableau.C
    K = np.empty((tableau.stages, y.size))
    K[0] = f
    for i in range(1, tableau.stages):
        y_stage = y + np.dot(K[:i].T, A[i, :i]) * h
        K[i] = fun(t + C[i] * h, y_stage)
    if tableau.fsal:
        # The last stage is evaluated at the new solution itself (its row of A equals B).
        return y_stage, K
    return y + np.dot(K.T, tableau.B) * h, K


def dense_output(y_old: np.ndarray, K: np.ndarray, h: float, theta, tableau: ButcherTableau):
    """The continuous extension inside one step, at fractions ``theta`` of the step.

    Parameters
    ----------
    y_old : ndarray, shape (n,)
        State at the start of the step.
    K : ndarray, shape (s, n)
        The stages of the step, as returned by :func:`rk_step`.
    h : float
        Step size, s.
    theta : array_like, shape (m,)
        Positions in the step, ``(t - t_old) / h``, normally in ``[0, 1]``.
    tableau : ButcherTableau
        A method with a dense-output matrix ``P``.

    Returns
    -------
    ndarray, shape (m, n)
        ``y(t_old + theta h)``; for Dormand-Prince accurate to fourth order.
    """
    if tableau.P is None:
        raise ValueError(f"tableau {tableau.name!r} has no dense output (P is None)")
    theta = np.atleast_1d(np.asarray(theta, dtype=float))
    powers = theta[:, None] ** np.arange(1, tableau.P.shape[1] + 1)
    Q = np.dot(K.T, tableau.P)  # (n, q): polynomial coefficients per state
    return y_old + h * np.dot(powers, Q.T)
