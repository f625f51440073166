"""Pareto dominance and Deb's constraint-domination (Chapter 6, "Dominance and the Pareto front").

:func:`dominates` compares two objective vectors (every objective minimized);
:func:`domination_matrix` compares all pairs at once by broadcasting.
:func:`constrained_dominates` and :func:`constraint_domination_matrix` add Deb's rule for
constraints (feasible first, then the smaller total violation, then Pareto dominance), with
:func:`constraint_violation` the total violation of each design.
"""

from __future__ import annotations

import numpy as np

from suspension.multiobjective._checks import _objective_matrix, _violation_vector


def dominates(a: object, b: object) -> bool:
    """Whether objective vector ``a`` Pareto-dominates ``b`` (all objectives minimized).

    ``a`` dominates ``b`` when it is no worse in every objective and strictly better in at
    least one: ``all(a <= b) and any(a < b)``. Equal vectors do not dominate each other.

    Parameters
    ----------
    a, b : array_like, shape (n_obj,)
        Objective values of two designs, in the units of the problem.

    Returns
    -------
    bool

    Examples
    --------
    >>> dominates([1.0, 2.0], [1.0, 3.0]), dominates([1.0, 3.0], [2.0, 2.0])
    (True, False)
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.ndim != 1 or a.shape != b.shape:
        raise ValueError(
            f"a and b must be 1-D objective vectors of the same length, "
            f"got shapes {a.shape} and {b.shape}"
        )
    return bool(np.all(a <= b) and np.any(a < b))


def constrained_dominates(
    a: object, b: object, violation_a: float = 0.0, violation_b: float = 0.0
) -> bool:
    """Deb's constraint-domination: whether design ``a`` is better than design ``b``.

    ``a`` constraint-dominates ``b`` when (Deb 2002, Section VI)

    1. ``a`` is feasible and ``b`` is not, or
    2. both are infeasible and ``a`` violates the constraints less, or
    3. both are feasible and ``a`` Pareto-dominates ``b``.

    Parameters
    ----------
    a, b : array_like, shape (n_obj,)
        Objective values of the two designs.
    violation_a, violation_b : float
        Their total constraint violations (>= 0; 0 means feasible), see
        :func:`constraint_violation`.

    Returns
    -------
    bool
    """
    feasible_a, feasible_b = violation_a <= 0.0, violation_b <= 0.0
    if feasible_a and feasible_b:
        return dominates(a, b)
    if feasible_a != feasible_b:
        return bool(feasible_a)
    return bool(violation_a < violation_b)


def constraint_violation(G: object) -> np.ndarray:
    """Total constraint violation of each design, ``sum(max(g_j, 0))`` over its constraints.

    Parameters
    ----------
    G : array_like, shape (N, n_con)
        Constraint values, ``g <= 0`` meaning satisfied, in the units of the constraints.

    Returns
    -------
    ndarray, shape (N,)
        Zero for a feasible design, positive otherwise.
    """
    G = _objective_matrix("G", G)
    return np.sum(np.maximum(G, 0.0), axis=1)


def domination_matrix(F: object) -> np.ndarray:
    """All pairwise Pareto dominances at once: ``D[i, j]`` is True when design i dominates j.

    Built by broadcasting, one objective at a time: ``W[i, j] = all_k F[i, k] <= F[j, k]``
    ("i is no worse than j"), then ``D = W & ~W.T``: no worse, and not equal in every objective
    (which would make ``j`` no worse than ``i`` too), i.e. strictly better somewhere.

    Parameters
    ----------
    F : array_like, shape (N, n_obj)
        Objective values, one row per design (minimized).

    Returns
    -------
    ndarray of bool, shape (N, N)
    """
    F = _objective_matrix("F", F)
    return _domination_matrix(F)


def _domination_matrix(F: np.ndarray) -> np.ndarray:
    # i dominates j  <=>  i is no worse than j everywhere, and j is not no-worse than i
    # everywhere (that would make them equal): D = W & ~W.T with W[i, j] = all(F[i] <= F[j]).
    no_worse = F[:, None, 0] <= F[None, :, 0]
    for k in range(1, F.shape[1]):
        no_worse &= F[:, None, k] <= F[None, :, k]
    return no_worse & ~no_worse.T


def constraint_domination_matrix(F: object, violation: object) -> np.ndarray:
    """Pairwise constraint-domination (see :func:`constrained_dominates`), ``D[i, j]``.

    Parameters
    ----------
    F : array_like, shape (N, n_obj)
        Objective values (minimized).
    violation : array_like, shape (N,)
        Total constraint violation of each design (>= 0; 0 is feasible).

    Returns
    -------
    ndarray of bool, shape (N, N)
    """
    F = _objective_matrix("F", F)
    return _constraint_domination_matrix(F, _violation_vector(violation, F.shape[0]))


def _constraint_domination_matrix(F: np.ndarray, violation: np.ndarray) -> np.ndarray:
    pareto = _domination_matrix(F)
    feasible = violation <= 0.0
    both_feasible = feasible[:, None] & feasible[None, :]
    only_i_feasible = feasible[:, None] & ~feasible[None, :]
    both_infeasible = ~feasible[:, None] & ~feasible[None, :]
    smaller_violation = violation[:, None] < violation[None, :]
    return (both_feasible & pareto) | only_i_feasible | (both_infeasible & smaller_violation)
