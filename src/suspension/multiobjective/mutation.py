"""Mutation: polynomial (Deb's C code) and random reset (Florea & Cofaru 2017), Chapter 6.

:func:`polynomial_perturbation` and :func:`reset_variable` are the deterministic formulas, given
the random numbers; :func:`mutate_polynomial` and :func:`mutate_random_reset` draw those and
mutate a whole population; :func:`mutate` chooses one by name.
"""

from __future__ import annotations

import numpy as np

from suspension.multiobjective._checks import _bounds_columns, _names

MUTATIONS = ("polynomial", "random_reset")


def polynomial_perturbation(
    x: np.ndarray, lower: np.ndarray, upper: np.ndarray, eta: float, u: np.ndarray
) -> np.ndarray:
    """Bounded polynomial mutation of values ``x`` for uniform random numbers ``u``.

    Deb's C code (revision 1.1.6), with ``d1 = (x - lower) / (upper - lower)``,
    ``d2 = (upper - x) / (upper - lower)`` and ``p = 1 / (eta + 1)``::

        u <= 0.5:  dq = (2u + (1 - 2u) (1 - d1)**(eta + 1))**p - 1            (moves down)
        u >  0.5:  dq = 1 - (2(1 - u) + 2(u - 0.5) (1 - d2)**(eta + 1))**p    (moves up)
        x_new = x + dq (upper - lower)

    so ``u -> 0`` sends ``x`` to ``lower``, ``u -> 1`` to ``upper``, ``u = 0.5`` leaves it.

    Parameters
    ----------
    x : ndarray
        Values to mutate, inside the bounds.
    lower, upper : ndarray
        Bounds (broadcast against ``x``).
    eta : float
        Distribution index ``eta_m`` (>= 0): large values make small changes.
    u : ndarray
        Uniform random numbers in [0, 1), shaped like ``x``.

    Returns
    -------
    ndarray
        Mutated values, clipped to the bounds against rounding.
    """
    span = upper - lower
    d1 = (x - lower) / span
    d2 = (upper - x) / span
    power = 1.0 / (eta + 1.0)
    down = (2.0 * u + (1.0 - 2.0 * u) * (1.0 - d1) ** (eta + 1.0)) ** power - 1.0
    up = 1.0 - (2.0 * (1.0 - u) + 2.0 * (u - 0.5) * (1.0 - d2) ** (eta + 1.0)) ** power
    step = np.where(u <= 0.5, down, up)
    return np.clip(x + step * span, lower, upper)


def mutate_polynomial(
    X: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    rng: np.random.Generator,
    eta: float = 20.0,
    probability: float = 1.0,
    variable_probability: float | None = None,
) -> np.ndarray:
    """Polynomial mutation of a whole population matrix, within bounds.

    Each design is mutated with ``probability`` (1 in Deb's C code), and then each of its
    variables with ``variable_probability`` (default ``1 / n_var``, one variable on average),
    by :func:`polynomial_perturbation`. Defaults as pymoo 0.6.2 (``eta = 20``) except that every
    design is eligible (pymoo's per-design probability is 0.9).

    Random numbers are drawn in this order, all at once (one call): one per design, then a
    matrix for the variables, then a matrix of ``u``.

    Parameters
    ----------
    X : ndarray, shape (N, n_var)
        Designs to mutate, inside the bounds.
    lower, upper : array_like, shape (n_var,)
        Bounds of the design variables.
    rng : numpy.random.Generator
        Source of random numbers.
    eta : float
        Distribution index ``eta_m`` (>= 0).
    probability : float
        Probability that a design is mutated at all.
    variable_probability : float, optional
        Probability that a variable of a mutated design changes; ``None`` means ``1 / n_var``.

    Returns
    -------
    ndarray, shape (N, n_var)
        A new array; ``X`` is not modified.
    """
    n, n_var = X.shape
    lower, upper = _bounds_columns(lower, upper, n_var)
    if variable_probability is None:
        variable_probability = 1.0 / n_var
    draws = rng.random(n * (1 + 2 * n_var))
    design_mutated = draws[:n] < probability
    variable_draws, u = draws[n:].reshape(2, n, n_var)
    cells = (design_mutated[:, None] & (variable_draws < variable_probability)).ravel().nonzero()[0]
    columns = cells % n_var
    result = np.array(X, dtype=float, order="C")  # a copy; ravel() is a view
    values = result.ravel()
    values[cells] = polynomial_perturbation(
        values[cells], lower[columns], upper[columns], eta, u.ravel()[cells]
    )
    return result


def reset_variable(
    X: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    mutated: np.ndarray,
    variable: np.ndarray,
    unit_value: np.ndarray,
) -> np.ndarray:
    """Give one chosen variable of each mutated design a new value (random-reset mutation).

    Design ``i`` (where ``mutated[i]``) gets ``lower + unit_value[i] (upper - lower)`` in
    variable ``variable[i]``; every other value is kept.

    Parameters
    ----------
    X : ndarray, shape (N, n_var)
        Designs, in the units of the design variables.
    lower, upper : array_like, shape (n_var,)
        Bounds of the design variables.
    mutated : ndarray of bool, shape (N,)
        Which designs to change.
    variable : ndarray of int, shape (N,)
        Which variable of each design to change (ignored where not ``mutated``).
    unit_value : ndarray, shape (N,)
        The new value as a fraction of the range, in [0, 1].

    Returns
    -------
    ndarray, shape (N, n_var)
        A new array; ``X`` is not modified.
    """
    n_var = X.shape[1]
    lower, upper = _bounds_columns(lower, upper, n_var)
    rows = np.flatnonzero(mutated)
    columns = np.asarray(variable)[rows]
    new_values = lower[columns] + np.asarray(unit_value)[rows] * (upper - lower)[columns]
    result = X.copy()
    result[rows, columns] = np.clip(new_values, lower[columns], upper[columns])
    return result


def mutate_random_reset(
    X: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    rng: np.random.Generator,
    probability: float = 1.0,
) -> np.ndarray:
    """The mutation of Florea & Cofaru (2017): a new uniform value for one random variable.

    Each design is mutated with ``probability``; a mutated design has one variable, chosen
    uniformly, replaced by a value uniform between its bounds (:func:`reset_variable`).
    Random numbers are drawn in this order: one per design, the variables, the new values.

    Parameters
    ----------
    X : ndarray, shape (N, n_var)
        Designs to mutate.
    lower, upper : array_like, shape (n_var,)
        Bounds of the design variables.
    rng : numpy.random.Generator
        Source of random numbers.
    probability : float
        Probability that a design is mutated.

    Returns
    -------
    ndarray, shape (N, n_var)
        A new array; ``X`` is not modified.
    """
    n, n_var = X.shape
    mutated = rng.random(n) < probability
    variable = rng.integers(0, n_var, size=n)
    unit_value = rng.random(n)
    return reset_variable(X, lower, upper, mutated, variable, unit_value)


def mutate(
    X: np.ndarray,
    bounds: np.ndarray,
    rng: np.random.Generator,
    method: str = "polynomial",
    *,
    probability: float = 1.0,
    eta: float = 20.0,
    variable_probability: float | None = None,
) -> np.ndarray:
    """Mutation by name: a thin wrapper over :func:`mutate_polynomial` and
    :func:`mutate_random_reset`.

    Parameters
    ----------
    X : ndarray, shape (N, n_var)
        Designs to mutate.
    bounds : ndarray, shape (n_var, 2)
        ``(lower, upper)`` of each design variable.
    rng : numpy.random.Generator
        Source of random numbers.
    method : {"polynomial", "random_reset"}
        Which mutation.
    probability : float
        Probability that a design is mutated.
    eta, variable_probability : float
        Polynomial mutation only: see :func:`mutate_polynomial`.

    Returns
    -------
    ndarray, shape (N, n_var)
    """
    if method == "polynomial":
        return mutate_polynomial(
            X,
            bounds[:, 0],
            bounds[:, 1],
            rng,
            eta=eta,
            probability=probability,
            variable_probability=variable_probability,
        )
    if method == "random_reset":
        return mutate_random_reset(X, bounds[:, 0], bounds[:, 1], rng, probability=probability)
    raise ValueError(f"method must be one of {_names(MUTATIONS)}; got {method!r}")
