"""Tests of suspension.integrate against scipy's RK45, closed forms and convergence orders."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

from suspension import integrate
from suspension.integrate import (
    DORMAND_PRINCE,
    EULER,
    RK4,
    ButcherTableau,
    dense_output,
    linear_step_coefficients,
    rk_step,
    solve_fixed,
    solve_rk45,
    solve_rk45_batch,
    solve_rk45_linear,
)


def forced_oscillator(t, y):
    """A lightly damped 1 Hz oscillator driven at 3 rad/s (no closed form needed)."""
    return np.array([y[1], -4.0 * np.pi**2 * y[0] - 0.5 * y[1] + np.sin(3.0 * t)])


def harmonic(t, y, omega=2.0):
    return np.array([y[1], -(omega**2) * y[0]])


def harmonic_exact(t, omega=2.0):
    t = np.asarray(t)
    return np.column_stack([np.cos(omega * t), -omega * np.sin(omega * t)])


def convergence_slope(step_sizes, errors):
    return np.polyfit(np.log(step_sizes), np.log(errors), 1)[0]


# ------------------------------------------------------------------------------- tableaux


@pytest.mark.parametrize("tableau", [EULER, RK4, DORMAND_PRINCE], ids=lambda t: t.name)
def test_tableau_consistency(tableau):
    # Row sums of A are the nodes, the weights sum to one (order >= 1).
    np.testing.assert_allclose(tableau.A.sum(axis=1), tableau.C, atol=1e-15)
    assert tableau.B.sum() == pytest.approx(1.0, abs=1e-15)
    if tableau.order >= 2:
        assert tableau.B @ tableau.C == pytest.approx(1 / 2, abs=1e-15)
    if tableau.order >= 4:
        assert tableau.B @ tableau.C**3 == pytest.approx(1 / 4, abs=1e-15)
        assert tableau.B @ tableau.A @ tableau.A @ tableau.C == pytest.approx(1 / 24, abs=1e-15)


def test_dormand_prince_order_conditions_and_embedding():
    dp = DORMAND_PRINCE
    # Fifth-order quadrature conditions sum b_i c_i^(k-1) = 1/k, k = 1..5.
    for k in range(1, 6):
        assert dp.B @ dp.C ** (k - 1) == pytest.approx(1 / k, abs=1e-14)
    # The error weights are a difference of two consistent weight vectors: they sum to zero.
    assert dp.E.sum() == pytest.approx(0.0, abs=1e-15)
    # FSAL: the last stage row of A equals B.
    np.testing.assert_array_equal(dp.A[-1], dp.B)
    # Dense output is continuous with the step: at theta = 1 it reproduces B.
    np.testing.assert_allclose(dp.P.sum(axis=1), dp.B, atol=1e-14)


def test_dormand_prince_matches_scipy_coefficients():
    rk45 = scipy.integrate.RK45
    dp = DORMAND_PRINCE
    np.testing.assert_allclose(dp.C[:6], rk45.C, rtol=0, atol=1e-15)
    np.testing.assert_allclose(dp.A[:6, :5], rk45.A, rtol=0, atol=1e-15)
    np.testing.assert_allclose(dp.B[:6], rk45.B, rtol=0, atol=1e-15)
    # scipy's E has the opposite sign (b_hat - b); the norm is the same.
    np.testing.assert_allclose(dp.E, -rk45.E, rtol=0, atol=1e-15)
    np.testing.assert_allclose(dp.P, rk45.P, rtol=0, atol=1e-14)


def test_error_estimate_is_fifth_minus_fourth_order_solution():
    """Against the published fourth-order weights of Dormand & Prince (1980), not our E row."""
    b4 = np.array([5179 / 57600, 0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40])
    y, h = np.array([1.0, 0.0]), 0.3
    y5, K = rk_step(forced_oscillator, 0.2, y, forced_oscillator(0.2, y), h, DORMAND_PRINCE)
    y4 = y + h * (K.T @ b4)
    error = integrate.error_estimate(K, h, DORMAND_PRINCE)
    np.testing.assert_allclose(error, y5 - y4, rtol=1e-12, atol=1e-15)
    assert np.all(error != 0.0)
    with pytest.raises(ValueError, match="no embedded error estimate"):
        integrate.error_estimate(K[:4], h, RK4)


def test_error_norm_hand_value():
    # scales atol + rtol * max(|y|, |y_new|) = (0.1 + 0.5 * 2, 0.1 + 0.5 * 4) = (1.1, 2.1)
    error, y, y_new = np.array([1.1, -4.2]), np.array([2.0, -1.0]), np.array([-1.0, 4.0])
    assert integrate.error_norm(error, y, y_new, 0.5, 0.1) == pytest.approx(np.sqrt(2.5), rel=1e-15)
    per_state = integrate.error_norm(error, y, y_new, 0.5, np.array([0.1, 1.1]))
    assert per_state == pytest.approx(np.sqrt((1 + (4.2 / 3.1) ** 2) / 2), rel=1e-15)


def test_tableau_arrays_are_read_only():
    with pytest.raises(ValueError):
        RK4.B[0] = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        RK4.order = 3  # type: ignore[misc]


def test_tableau_must_be_explicit():
    with pytest.raises(ValueError, match="strictly lower triangular"):
        ButcherTableau(name="implicit", C=[1.0], A=[[1.0]], B=[1.0], order=1)


# ---------------------------------------------------------------------- against scipy RK45


def test_same_steps_as_scipy_rk45():
    ours = solve_rk45(forced_oscillator, (0.0, 10.0), [1.0, 0.0], rtol=1e-6, atol=1e-9)
    ref = scipy.integrate.solve_ivp(
        forced_oscillator, (0.0, 10.0), [1.0, 0.0], method="RK45", rtol=1e-6, atol=1e-9
    )
    # Same algorithm: same number of steps and evaluations, same step times up to round-off.
    assert ours.nfev == ref.nfev
    assert ours.t.shape == ref.t.shape
    np.testing.assert_allclose(ours.t, ref.t, rtol=0, atol=1e-10)
    np.testing.assert_allclose(ours.y, ref.y.T, rtol=0, atol=1e-9)


def test_dense_output_matches_scipy_at_t_eval():
    t_eval = np.linspace(0.0, 10.0, 201)
    ours = solve_rk45(forced_oscillator, (0.0, 10.0), [1.0, 0.0], t_eval=t_eval)
    ref = scipy.integrate.solve_ivp(
        forced_oscillator, (0.0, 10.0), [1.0, 0.0], rtol=1e-6, atol=1e-9, t_eval=t_eval
    )
    np.testing.assert_array_equal(ours.t, t_eval)
    np.testing.assert_allclose(ours.y, ref.y.T, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(ours.y[0], [1.0, 0.0])


def test_cost_accounting():
    sol = solve_rk45(forced_oscillator, (0.0, 5.0), [1.0, 0.0])
    # One evaluation at t0, one for the starting step, six per attempted step (FSAL).
    assert sol.nfev == 2 + 6 * (sol.n_accepted + sol.n_rejected)
    assert sol.step_sizes.shape == (sol.n_accepted,)
    assert sol.step_sizes.sum() == pytest.approx(5.0, abs=1e-12)
    np.testing.assert_allclose(np.diff(sol.t), sol.step_sizes, atol=1e-14)


# ------------------------------------------------------------------- against exact answers


def test_exponential_decay():
    t_eval = np.linspace(0.0, 3.0, 31)
    sol = solve_rk45(lambda t, y: -2.0 * y, (0.0, 3.0), [1.0], t_eval=t_eval, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(sol.y[:, 0], np.exp(-2.0 * t_eval), rtol=1e-7, atol=1e-11)


def test_harmonic_oscillator():
    t_eval = np.linspace(0.0, 10.0, 51)
    sol = solve_rk45(harmonic, (0.0, 10.0), [1.0, 0.0], t_eval=t_eval, rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(sol.y, harmonic_exact(t_eval), rtol=0, atol=1e-6)


def test_linear_system_against_matrix_exponential():
    rng = np.random.default_rng(4)
    A = rng.normal(size=(4, 4)) - 3.0 * np.eye(4)
    y0 = rng.normal(size=4)
    t_eval = np.linspace(0.0, 2.0, 9)
    sol = solve_rk45(lambda t, y: A @ y, (0.0, 2.0), y0, t_eval=t_eval, rtol=1e-9, atol=1e-12)
    exact = np.array([scipy.linalg.expm(A * t) @ y0 for t in t_eval])
    np.testing.assert_allclose(sol.y, exact, rtol=0, atol=1e-8)


def test_error_decreases_with_tolerance():
    errors = []
    for rtol in (1e-4, 1e-6, 1e-8):
        sol = solve_rk45(harmonic, (0.0, 5.0), [1.0, 0.0], t_eval=[5.0], rtol=rtol, atol=rtol)
        errors.append(np.abs(sol.y[-1] - harmonic_exact([5.0])[0]).max())
    assert errors[0] > 10 * errors[1] > 100 * errors[2]


# ---------------------------------------------------------------------- convergence orders


@pytest.mark.parametrize(
    ("method", "order", "steps"),
    [
        ("euler", 1, (0.02, 0.01, 0.005, 0.0025)),
        ("rk4", 4, (0.2, 0.1, 0.05, 0.025)),
        ("dopri5", 5, (0.05, 0.025, 0.0125, 0.00625)),
    ],
)
def test_fixed_step_convergence_order(method, order, steps):
    errors = []
    for dt in steps:
        sol = solve_fixed(harmonic, (0.0, 2.0), [1.0, 0.0], dt, method=method)
        errors.append(np.abs(sol.y[-1] - harmonic_exact([2.0])[0]).max())
    assert convergence_slope(steps, errors) == pytest.approx(order, abs=0.15)


def test_dense_output_is_fourth_order():
    # Local error of the continuous extension over one step is O(h^5) (order 4).
    theta = np.linspace(0.0, 1.0, 21)
    steps = np.array([0.4, 0.2, 0.1, 0.05])
    errors = []
    y0 = np.array([1.0, 0.0])
    for h in steps:
        _, K = rk_step(harmonic, 0.0, y0, harmonic(0.0, y0), h, DORMAND_PRINCE)
        inside = dense_output(y0, K, h, theta, DORMAND_PRINCE)
        errors.append(np.abs(inside - harmonic_exact(theta * h)).max())
    assert convergence_slope(steps, errors) == pytest.approx(5.0, abs=0.3)


def test_fixed_step_cost_and_grid():
    euler = solve_fixed(harmonic, (0.0, 1.0), [1.0, 0.0], 0.1, method="euler")
    rk4 = solve_fixed(harmonic, (0.0, 1.0), [1.0, 0.0], 0.1, method="rk4")
    dopri = solve_fixed(harmonic, (0.0, 1.0), [1.0, 0.0], 0.1, method="dopri5")
    assert (euler.nfev, rk4.nfev, dopri.nfev) == (10, 40, 1 + 6 * 10)
    np.testing.assert_allclose(rk4.t, np.linspace(0.0, 1.0, 11), atol=1e-15)
    assert rk4.y.shape == (11, 2) and rk4.n_rejected == 0


def test_fixed_step_shortens_last_step():
    sol = solve_fixed(harmonic, (0.0, 1.0), [1.0, 0.0], 0.3, method="rk4")
    np.testing.assert_allclose(sol.t, [0.0, 0.3, 0.6, 0.9, 1.0], atol=1e-15)
    assert sol.step_sizes[-1] == pytest.approx(0.1)


def test_one_euler_step_by_hand():
    sol = solve_fixed(lambda t, y: -y, (0.0, 0.5), [2.0], 0.5, method="euler")
    np.testing.assert_allclose(sol.y[:, 0], [2.0, 1.0])


# -------------------------------------------------------------------- step-size controller


def test_rejected_steps_on_a_stiff_transient():
    # dy/dt = -lam (y - cos t): a 2 ms transient, then a slow solution. The explicit method's
    # stability limit (h lam < about 3.3 on the negative real axis) caps the step; the
    # controller keeps trying larger steps and some are rejected.
    lam = 500.0

    def exact(t):
        return lam / (lam**2 + 1) * (lam * np.cos(t) + np.sin(t)) - lam**2 / (lam**2 + 1) * np.exp(
            -lam * t
        )

    t_eval = np.linspace(0.0, 10.0, 101)
    sol = solve_rk45(lambda t, y: -lam * (y - np.cos(t)), (0.0, 10.0), [0.0], t_eval=t_eval)
    assert sol.n_rejected > 0
    np.testing.assert_allclose(sol.y[:, 0], exact(t_eval), rtol=0, atol=1e-5)
    assert sol.step_sizes.max() * lam < 3.5


def test_step_factor_limits():
    assert integrate.step_factor(0.0, 4) == integrate.MAX_FACTOR
    assert integrate.step_factor(1e-12, 4) == integrate.MAX_FACTOR
    assert integrate.step_factor(1e6, 4) == integrate.MIN_FACTOR
    assert integrate.step_factor(1.0, 4) == pytest.approx(integrate.SAFETY)


def test_max_step_and_first_step_are_respected():
    sol = solve_rk45(harmonic, (0.0, 2.0), [1.0, 0.0], max_step=0.01, first_step=0.001)
    assert sol.step_sizes[0] == pytest.approx(0.001)
    assert sol.step_sizes.max() <= 0.01 + 1e-15


def test_initial_step_matches_scipy():
    from scipy.integrate._ivp.common import select_initial_step

    y0 = np.array([1.0, 0.0])
    f0 = forced_oscillator(0.0, y0)
    ours = integrate.initial_step(forced_oscillator, 0.0, y0, f0, 10.0, 4, 1e-6, 1e-9)
    ref = select_initial_step(forced_oscillator, 0.0, y0, 10.0, np.inf, f0, 1, 4, 1e-6, 1e-9)
    assert ours == pytest.approx(ref, rel=1e-12)


def test_deterministic():
    first = solve_rk45(forced_oscillator, (0.0, 3.0), [1.0, 0.0])
    second = solve_rk45(forced_oscillator, (0.0, 3.0), [1.0, 0.0])
    np.testing.assert_array_equal(first.y, second.y)
    np.testing.assert_array_equal(first.t, second.t)


def test_solution_is_immutable():
    sol = solve_rk45(harmonic, (0.0, 1.0), [1.0, 0.0])
    assert not sol.y.flags.writeable
    with pytest.raises(dataclasses.FrozenInstanceError):
        sol.nfev = 0  # type: ignore[misc]


# ------------------------------------------------------------------------------ validation


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"t_span": (1.0, 0.0)}, "t_span must be increasing"),
        ({"t_span": 5.0}, "t_span must be a pair"),
        ({"y0": [[1.0, 0.0]]}, "y0 must be a non-empty 1-D"),
        ({"y0": [np.nan, 0.0]}, "y0 must contain only finite"),
        ({"rtol": 1e-20}, "rtol must be at least"),
        ({"atol": [1e-9, 1e-9, 1e-9]}, "atol must be a non-negative"),
        ({"atol": -1.0}, "atol must be a non-negative"),
        ({"t_eval": [0.0, 2.0]}, "t_eval must lie within t_span"),
        ({"t_eval": [0.5, 0.2]}, "t_eval must be strictly increasing"),
        ({"max_step": 0.0}, "max_step must be positive"),
        ({"first_step": 5.0}, "first_step must not exceed"),
        ({"fun": "not a function"}, "fun must be a callable"),
        ({"fun": lambda t, y: np.zeros(3)}, r"fun\(t, y\) must return an array of shape \(2,\)"),
    ],
)
def test_solve_rk45_rejects_bad_input(kwargs, match):
    arguments = {"fun": harmonic, "t_span": (0.0, 1.0), "y0": [1.0, 0.0], **kwargs}
    with pytest.raises(ValueError, match=match):
        solve_rk45(**arguments)


def test_solve_fixed_rejects_bad_input():
    with pytest.raises(ValueError, match="dt must be positive"):
        solve_fixed(harmonic, (0.0, 1.0), [1.0, 0.0], 0.0)
    with pytest.raises(ValueError, match=r"method must be one of \['dopri5', 'euler', 'rk4'\]"):
        solve_fixed(harmonic, (0.0, 1.0), [1.0, 0.0], 0.1, method="rk2")


def test_step_size_too_small_raises():
    # dy/dt = y^2 blows up at t = 1: the step size collapses before t_end.
    with pytest.raises(integrate.IntegrationError, match="round-off level"):
        solve_rk45(lambda t, y: y**2, (0.0, 2.0), [1.0])


def test_work_is_bounded_with_advice_for_a_stiff_system():
    """A stiff spring (the half-car at k3 = 1e12 N/m took 9 minutes): the explicit method's
    steps shrink to the stiff time scale; the bound stops it with a clear error."""
    stiffness = 1e8  # y'' = -k y: steps of about 1e-4 s for rtol 1e-6, 10 s needs ~1e5
    fun = lambda t, y: np.array([y[1], -stiffness * y[0]])  # noqa: E731
    with pytest.raises(
        integrate.IntegrationError, match="too stiff for an explicit method; use method 'exact'"
    ) as error:
        solve_rk45(fun, (0.0, 10.0), [1.0, 0.0], max_attempts=500)
    assert "500 steps (max_attempts)" in str(error.value)
    fine = solve_rk45(fun, (0.0, 1e-3), [1.0, 0.0], max_attempts=500)  # within the bound
    assert fine.n_accepted + fine.n_rejected <= 500
    with pytest.raises(ValueError, match="max_attempts must be an integer >= 1"):
        solve_rk45(fun, (0.0, 1.0), [1.0, 0.0], max_attempts=0)
    batch = lambda t, Y: np.column_stack([Y[:, 1], -stiffness * Y[:, 0]])  # noqa: E731
    with pytest.raises(integrate.IntegrationError, match="too stiff for an explicit method"):
        solve_rk45_batch(batch, (0.0, 10.0), [[1.0, 0.0]], max_attempts=500)


def test_the_work_bound_counts_the_attempts_the_callback_sees():
    """max_attempts, tableau and callback together: the bound is on attempted steps."""
    fun = lambda t, y: np.array([y[1], -1e8 * y[0]])  # noqa: E731
    attempts = []
    with pytest.raises(integrate.IntegrationError, match="120 steps"):
        solve_rk45(
            fun,
            (0.0, 10.0),
            [1.0, 0.0],
            max_attempts=120,
            tableau=BOGACKI_SHAMPINE,
            callback=attempts.append,
        )
    assert len(attempts) == 120


# --------------------------------------------------------------------------- tableau and callback


HEUN_EULER = integrate.ButcherTableau(
    name="heun-euler",
    C=[0.0, 1.0],
    A=[[0.0, 0.0], [1.0, 0.0]],
    B=[0.5, 0.5],
    order=2,
    E=[-0.5, 0.5],
    error_order=1,
)
"""Heun's method with explicit Euler embedded: order 2(1), not FSAL, no dense output."""

BOGACKI_SHAMPINE = integrate.ButcherTableau(
    name="bs32",
    C=[0.0, 0.5, 0.75, 1.0],
    A=[[0, 0, 0, 0], [0.5, 0, 0, 0], [0, 0.75, 0, 0], [2 / 9, 1 / 3, 4 / 9, 0]],
    B=[2 / 9, 1 / 3, 4 / 9, 0.0],
    order=3,
    E=[2 / 9 - 7 / 24, 1 / 3 - 1 / 4, 4 / 9 - 1 / 3, -1 / 8],
    error_order=2,
    fsal=True,
)
"""The Bogacki-Shampine 3(2) pair (scipy's RK23), FSAL."""


def decay(t, y):
    return -y


def test_callback_sees_every_attempt_of_the_package_loop():
    attempts = []
    solution = integrate.solve_rk45(
        lambda t, y: np.array([y[1], -40.0 * y[0]]),
        (0.0, 3.0),
        [1.0, 0.0],
        rtol=1e-8,
        atol=1e-10,
        callback=attempts.append,
    )
    accepted = [a for a in attempts if a.accepted]
    rejected = [a for a in attempts if not a.accepted]
    assert len(accepted) == solution.n_accepted and len(rejected) == solution.n_rejected > 0
    np.testing.assert_array_equal([a.h for a in accepted], solution.step_sizes)
    assert all(a.error_norm <= 1.0 for a in accepted) and all(a.error_norm > 1 for a in rejected)
    np.testing.assert_array_equal(accepted[-1].y_new, solution.y[-1])
    assert accepted[0].t == 0.0 and accepted[-1].t + accepted[-1].h == 3.0


@pytest.mark.parametrize("tableau, calls_per_attempt", [(HEUN_EULER, 1), (BOGACKI_SHAMPINE, 3)])
def test_other_embedded_pairs_meet_the_tolerance(tableau, calls_per_attempt):
    solution = integrate.solve_rk45(decay, (0.0, 2.0), [1.0], rtol=1e-6, atol=1e-9, tableau=tableau)
    np.testing.assert_allclose(solution.y[:, 0], np.exp(-solution.t), rtol=1e-4)
    assert solution.method == tableau.name
    attempts = solution.n_accepted + solution.n_rejected
    # f(t0), one call in initial_step, then the s - 1 new stages of every attempt; a pair that
    # is not FSAL also evaluates f at the start of each step after the first.
    restarts = 0 if tableau.fsal else solution.n_accepted - 1
    assert solution.nfev == 2 + calls_per_attempt * attempts + restarts


def test_the_default_tableau_is_dormand_prince():
    fun = lambda t, y: np.array([y[1], -40.0 * y[0]])  # noqa: E731
    default = integrate.solve_rk45(fun, (0.0, 1.0), [1.0, 0.0])
    explicit = integrate.solve_rk45(fun, (0.0, 1.0), [1.0, 0.0], tableau=integrate.DORMAND_PRINCE)
    np.testing.assert_array_equal(default.y, explicit.y)
    assert default.method == "rk45"


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"tableau": integrate.RK4}, "has no embedded error estimate"),
        ({"tableau": HEUN_EULER, "t_eval": [0.5]}, "has no dense output"),
        ({"tableau": "dopri5"}, "tableau must be a ButcherTableau"),
        ({"callback": 3}, "callback must be a callable"),
    ],
)
def test_bad_tableau_or_callback(kwargs, message):
    with pytest.raises(ValueError, match=message):
        integrate.solve_rk45(decay, (0.0, 1.0), [1.0], **kwargs)


# ------------------------------------------------------------------------ batch of systems


def oscillators(omegas, zetas):
    """fun(t, Y) of damped oscillators y'' + 2 zeta omega y' + omega^2 y = 0, one per row."""
    omegas, zetas = np.asarray(omegas), np.asarray(zetas)

    def fun(t, Y):
        return np.column_stack([Y[:, 1], -(omegas**2) * Y[:, 0] - 2 * zetas * omegas * Y[:, 1]])

    return fun


def oscillator_exact(t, omega, zeta):
    """Closed form from y(0) = 1, y'(0) = 0 (underdamped)."""
    damped = omega * np.sqrt(1.0 - zeta**2)
    decay = np.exp(-zeta * omega * t)
    y = decay * (np.cos(damped * t) + zeta * omega / damped * np.sin(damped * t))
    dy = -decay * omega**2 / damped * np.sin(damped * t)
    return np.column_stack([y, dy])


def test_batch_of_one_takes_the_steps_of_solve_rk45():
    t_eval = np.linspace(0.0, 5.0, 41)
    single = solve_rk45(forced_oscillator, (0.0, 5.0), [1.0, 0.0], t_eval=t_eval)
    batch = solve_rk45_batch(
        lambda t, Y: forced_oscillator(t, Y[0])[None], (0.0, 5.0), [[1.0, 0.0]], t_eval=t_eval
    )
    # the same steps and solution, up to rounding (the stage sums are formed in another order)
    assert (batch.n_accepted, batch.n_rejected) == (single.n_accepted, single.n_rejected)
    np.testing.assert_allclose(batch.step_sizes, single.step_sizes, rtol=1e-8)
    np.testing.assert_allclose(batch.y[0], single.y, rtol=0, atol=1e-10)
    assert batch.nfev == single.nfev


def test_batch_shares_the_step_of_its_hardest_system():
    omegas, zetas = np.array([1.0, 5.0, 30.0]), np.array([0.05, 0.2, 0.01])
    t_eval = np.linspace(0.0, 3.0, 31)
    y0 = np.tile([1.0, 0.0], (3, 1))
    batch = solve_rk45_batch(
        oscillators(omegas, zetas), (0.0, 3.0), y0, t_eval=t_eval, rtol=1e-8, atol=1e-10
    )
    assert batch.y.shape == (3, 31, 2)
    alone = []
    for i, (omega, zeta) in enumerate(zip(omegas, zetas)):
        exact = oscillator_exact(t_eval, omega, zeta)
        scale = np.abs(exact).max(axis=0)
        assert np.all(np.abs(batch.y[i] - exact) <= 1e-6 * scale)
        single = solve_rk45(
            lambda t, y, i=i: oscillators(omegas[i : i + 1], zetas[i : i + 1])(t, y[None])[0],
            (0.0, 3.0),
            [1.0, 0.0],
            t_eval=t_eval,
            rtol=1e-8,
            atol=1e-10,
        )
        assert np.all(np.abs(batch.y[i] - single.y) <= 1e-6 * scale)
        alone.append(single.n_accepted)
    # the stiff-enough 30 rad/s oscillator sets the pace: at least as many steps as it alone
    assert batch.n_accepted >= max(alone) == alone[2]


def test_batch_forcing_is_added_at_the_stage_times():
    # y' = cos(t) for three systems with different gains: y = gain * sin(t).
    gains = np.array([1.0, 2.0, -0.5])
    C = DORMAND_PRINCE.C[1:]
    seen = []

    def forcing(t, h):
        seen.append((t, h))
        return gains[None, :, None] * np.cos(t + C * h)[:, None, None]

    t_eval = np.linspace(0.0, 6.0, 13)
    sol = solve_rk45_batch(
        lambda t, Y: np.zeros_like(Y),
        (0.0, 6.0),
        np.zeros((3, 1)),
        t_eval=t_eval,
        rtol=1e-9,
        atol=1e-12,
        forcing=forcing,
    )
    np.testing.assert_allclose(sol.y[:, :, 0], gains[:, None] * np.sin(t_eval), atol=1e-8)
    assert seen[0] == (0.0, 0.0) and all(h > 0 for _, h in seen[2:])


def test_batch_default_output_and_max_step():
    sol = solve_rk45_batch(
        oscillators([2.0, 3.0], [0.1, 0.1]), (0.0, 1.0), np.tile([1.0, 0.0], (2, 1)), max_step=0.01
    )
    assert sol.t[0] == 0.0 and sol.t[-1] == 1.0 and sol.y.shape == (2, sol.t.size, 2)
    assert np.all(sol.step_sizes <= 0.01 + 1e-15)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(y0=[1.0, 0.0]), r"y0 must be an \(N, n\) array"),
        (dict(rtol=1e-20), "rtol must be at least"),
        (dict(atol=[1e-9, 1e-9, 1e-9]), "atol must be a non-negative number or an array of shape"),
        (dict(t_span=(1.0, 0.0)), "t_span must be increasing"),
        (dict(fun=lambda t, Y: Y[:, :1]), r"fun\(t, Y\) must return shape \(2, 2\)"),
        (dict(forcing="road"), "must be callables"),
    ],
)
def test_batch_rejects_bad_input(kwargs, match):
    arguments = dict(
        fun=oscillators([1.0, 2.0], [0.1, 0.1]), t_span=(0.0, 1.0), y0=np.tile([1.0, 0.0], (2, 1))
    )
    arguments.update(kwargs)
    with pytest.raises(ValueError, match=match):
        solve_rk45_batch(**arguments)


# --------------------------------------------------------------------------- linear batch


def test_linear_step_is_the_dormand_prince_stability_polynomial():
    # On y' = lambda y the step is y_new = R(z) y, z = h lambda, with Dormand-Prince's
    # R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 + z^5/120 + z^6/600 (Hairer, Norsett & Wanner,
    # Sec. IV.2); no power above 6 in the increment.
    a, b = linear_step_coefficients()
    expected = [0.0, 1.0, 1 / 2, 1 / 6, 1 / 24, 1 / 120, 1 / 600, 0.0]
    np.testing.assert_allclose(a[0], expected, rtol=1e-13, atol=1e-15)
    # the forcing enters with the weights B at power 0: sum_l B_l v_l
    np.testing.assert_allclose(b[0, 0], DORMAND_PRINCE.B, atol=1e-15)
    # the error estimate is h E @ K and its dense output sums to the increment at theta = 1
    np.testing.assert_allclose(b[1, 0], DORMAND_PRINCE.E, atol=1e-15)
    np.testing.assert_allclose(a[2:].sum(axis=0), a[0], atol=1e-13)
    np.testing.assert_allclose(b[2:].sum(axis=0), b[0], atol=1e-13)


def linear_systems(N=5, seed=2):
    """N damped two-mass systems x' = A_i x + B_i u(t) (4 states, 2 inputs)."""
    rng = np.random.default_rng(seed)
    A = np.zeros((N, 4, 4))
    A[:, 0, 2] = A[:, 1, 3] = 1.0
    k1, k2 = rng.uniform(50.0, 400.0, (2, N))
    c1, c2 = rng.uniform(0.5, 5.0, (2, N))
    A[:, 2, 0], A[:, 2, 1], A[:, 2, 2] = -(k1 + k2), k2, -c1
    A[:, 3, 0], A[:, 3, 1], A[:, 3, 3] = k2, -k2, -c2
    B = np.zeros((N, 4, 2))
    B[:, 2, 0], B[:, 3, 1] = k1, 3.0
    return A, B


def road_inputs(t, h):
    times = t + DORMAND_PRINCE.C[1:] * h
    return np.column_stack([np.sin(7.0 * times), 0.5 * np.cos(3.0 * times + 1.0)])


def test_linear_batch_takes_the_steps_of_the_function_batch():
    A, B = linear_systems()
    t_eval = np.linspace(0.0, 4.0, 401)
    y0 = np.random.default_rng(3).normal(size=(5, 4)) * 0.01
    linear = solve_rk45_linear(A, B, road_inputs, (0.0, 4.0), y0, t_eval=t_eval)
    generic = solve_rk45_batch(
        lambda t, Y: np.matmul(A, Y[:, :, None])[:, :, 0],
        (0.0, 4.0),
        y0,
        t_eval=t_eval,
        forcing=lambda t, h: (B[None] @ road_inputs(t, h)[:, None, :, None])[..., 0],
    )
    assert (linear.n_accepted, linear.n_rejected) == (generic.n_accepted, generic.n_rejected)
    assert linear.nfev == generic.nfev and linear.y.shape == (5, 401, 4)
    # equal up to the rounding of the error estimate, which the controller carries on
    np.testing.assert_allclose(linear.step_sizes, generic.step_sizes, rtol=1e-6)
    peak = np.abs(generic.y).max(axis=1, keepdims=True)
    assert np.all(np.abs(linear.y - generic.y) <= 1e-11 * peak)


def test_linear_batch_against_solve_ivp():
    A, B = linear_systems(N=3, seed=4)
    t_eval = np.linspace(0.0, 3.0, 61)
    sol = solve_rk45_linear(
        A, B, road_inputs, (0.0, 3.0), np.zeros((3, 4)), t_eval=t_eval, rtol=1e-9, atol=1e-12
    )
    for i in range(3):
        reference = scipy.integrate.solve_ivp(
            lambda t, x: A[i] @ x + B[i] @ road_inputs(t, 0.0)[0],
            (0.0, 3.0),
            np.zeros(4),
            t_eval=t_eval,
            rtol=1e-11,
            atol=1e-14,
        )
        peak = np.abs(reference.y).max()
        assert np.abs(sol.y[i] - reference.y.T).max() <= 1e-6 * peak


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(A=np.zeros((2, 4, 4))), r"A and B must have shapes \(5, 4, 4\)"),
        (dict(B=np.zeros((5, 4))), r"A and B must have shapes"),
        (dict(inputs="road"), "inputs must be a callable"),
        (dict(inputs=lambda t, h: np.zeros((6, 3))), r"inputs\(t, h\) must return shape \(6, 2\)"),
        (dict(y0=np.zeros(4)), r"y0 must be an \(N, n\) array"),
        (dict(rtol=1e-20), "rtol must be at least"),
        (dict(A=np.full((5, 4, 4), 1e60)), r"A is too large for its powers up to A\^7"),
    ],
)
def test_linear_batch_rejects_bad_input(kwargs, match):
    A, B = linear_systems()
    arguments = dict(A=A, B=B, inputs=road_inputs, t_span=(0.0, 1.0), y0=np.zeros((5, 4)))
    arguments.update(kwargs)
    with pytest.raises(ValueError, match=match):
        solve_rk45_linear(**arguments)
