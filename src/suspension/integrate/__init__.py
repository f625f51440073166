"""Explicit Runge-Kutta integrators: Euler, classic RK4 and adaptive Dormand-Prince RK45.

A Runge-Kutta method is *data*: its Butcher tableau. For ``s`` stages the step from ``t`` to
``t + h`` computes the stage derivatives

    k_1 = f(t, y),    k_i = f(t + c_i h, y + h sum_j a_ij k_j)   (i = 2 ... s),

and combines them as ``y_new = y + h sum_i b_i k_i``. An embedded method (weights ``b_hat``) gives
a second, lower-order answer from the same stages; the difference ``h sum_i e_i k_i`` with
``e = b - b_hat`` estimates the local error, and a dense-output matrix ``P`` gives the solution
anywhere inside the step. The package is laid out as Chapter 4 builds the method up, in the
manner of ``scipy.integrate._ivp``:

- :mod:`~suspension.integrate.tableaus`: the arrays in a :class:`ButcherTableau`, the methods
  :data:`EULER`, :data:`RK4`, :data:`DORMAND_PRINCE`, and one small step function,
  :func:`rk_step`, for every method (with its continuous extension :func:`dense_output`);
- :mod:`~suspension.integrate.control`: the step-size controller apart from the stage
  arithmetic -- :func:`error_estimate`, :func:`error_norm`, :func:`step_factor`,
  :func:`initial_step` -- and the checks of the solvers' options;
- :mod:`~suspension.integrate.stages`: the *stage protocol*, what the adaptive loop asks of a
  method on a problem (one system, a batch with a shared step, linear systems ``x' = A x + B u``
  whose step is a polynomial in ``h A``);
- :mod:`~suspension.integrate.driver`: the one adaptive loop and the solvers
  :func:`solve_fixed`, :func:`solve_rk45`, :func:`solve_rk45_batch`, :func:`solve_rk45_linear`.

Shape convention: solutions are returned as ``y`` of shape ``(n_times, n_states)``, one row per
output time. This is the *transpose* of ``scipy.integrate.solve_ivp``'s ``sol.y``, which is
``(n_states, n_times)``; compare with ``sol.y.T``.

References
----------
E. Hairer, S. P. Norsett, G. Wanner, *Solving Ordinary Differential Equations I: Nonstiff
Problems*, 2nd ed., Springer, 1993: Sec. II.1 (Butcher tableaux), II.4 (step-size control,
error norm, starting step size), II.5 (the Dormand-Prince pair, table 5.2) and II.6 (dense
output, the continuous extension of DOPRI5).
J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta formulae", *J. Comput. Appl.
Math.* 6 (1980) 19-26.
"""

from __future__ import annotations

from suspension.integrate.control import (
    MAX_ATTEMPTS,
    MAX_FACTOR,
    MIN_FACTOR,
    SAFETY,
    IntegrationError,
    error_estimate,
    error_norm,
    initial_step,
    step_factor,
)
from suspension.integrate.driver import (
    Attempt,
    Solution,
    solve_fixed,
    solve_rk45,
    solve_rk45_batch,
    solve_rk45_linear,
)
from suspension.integrate.stages import linear_step_coefficients
from suspension.integrate.tableaus import (
    DORMAND_PRINCE,
    EULER,
    RK4,
    ButcherTableau,
    dense_output,
    rk_step,
)

__all__ = [
    "ButcherTableau",
    "Solution",
    "Attempt",
    "IntegrationError",
    "EULER",
    "RK4",
    "DORMAND_PRINCE",
    "SAFETY",
    "MIN_FACTOR",
    "MAX_FACTOR",
    "MAX_ATTEMPTS",
    "rk_step",
    "error_estimate",
    "error_norm",
    "step_factor",
    "initial_step",
    "dense_output",
    "solve_fixed",
    "solve_rk45",
    "solve_rk45_batch",
    "solve_rk45_linear",
    "linear_step_coefficients",
]
