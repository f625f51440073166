"""Deb's fast non-dominated sort, the teaching version (Chapter 6, "Sorting into fronts").

:func:`fast_non_dominated_sort` peels the fronts ``F1, F2, ...`` off the domination matrix with
Deb's counters ``n_i`` (how many designs dominate ``i``) and sets ``S_i`` (the designs ``i``
dominates): O(N^2) time and memory. :mod:`suspension.multiobjective.fast_sort` gives the same
ranks in O(N log N); :func:`~suspension.multiobjective.nsga2` uses that.
"""

from __future__ import annotations

import numpy as np

from suspension.multiobjective._checks import _objective_matrix, _violation_vector
from suspension.multiobjective.dominance import _constraint_domination_matrix, _domination_matrix


def fast_non_dominated_sort(
    F: object, violation: object = None
) -> tuple[list[np.ndarray], np.ndarray]:
    """Sort designs into fronts F1, F2, ... by Deb's fast non-dominated sort.

    Deb 2002 (Section III-A) keeps for each design ``i`` a counter ``n_i``, the number of designs
    that dominate it, and the set ``S_i`` of designs it dominates. The designs with ``n_i = 0``
    form the first front. Removing a front means: for every ``p`` in it and every ``q`` in
    ``S_p``, decrease ``n_q`` by one; the designs whose counter reaches zero form the next front.

    Here the sets are the rows of the domination matrix ``D`` (:func:`domination_matrix`):
    ``n = D.sum(axis=0)``, and removing a front subtracts the column sums of its rows. The work
    is O(n_obj N^2), done by numpy a front at a time, and ``D`` takes N^2 bytes: for large N
    use :func:`non_dominated_rank`, which gives the same ranks.

    Parameters
    ----------
    F : array_like, shape (N, n_obj)
        Objective values, one row per design (minimized).
    violation : array_like, shape (N,), optional
        Total constraint violation of each design (>= 0). When given, constraint-domination
        (:func:`constrained_dominates`) replaces Pareto dominance: feasible designs come first.

    Returns
    -------
    fronts : list of ndarray of int
        ``fronts[k]`` holds the indices (ascending) of the designs in front ``k + 1``.
    rank : ndarray of int, shape (N,)
        The front of each design, counted from 0 (0 is the non-dominated front).
    """
    F = _objective_matrix("F", F)
    if violation is None:
        dominance = _domination_matrix(F)
    else:
        dominance = _constraint_domination_matrix(F, _violation_vector(violation, F.shape[0]))
    return _sort_fronts(dominance)


def _sort_fronts(dominance: np.ndarray) -> tuple[list[np.ndarray], np.ndarray]:
    """Deb's n_i / S_i front peeling on a precomputed domination matrix."""
    n = dominance.shape[0]
    n_dominating = dominance.sum(axis=0)  # n_i: how many designs dominate design i
    rank = np.full(n, -1, dtype=int)
    fronts = []
    front = np.flatnonzero(n_dominating == 0)
    while front.size:
        rank[front] = len(fronts)
        fronts.append(front)
        n_dominating -= dominance[front].sum(axis=0)  # for p in front, for q in S_p: n_q -= 1
        n_dominating[front] = -1  # removed: never counted again
        front = np.flatnonzero(n_dominating == 0)
    return fronts, rank
