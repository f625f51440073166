"""One generation's offspring: tournament, crossover, mutation, duplicates removed.

:func:`make_offspring` strings together
:func:`~suspension.multiobjective.selection.binary_tournament`,
:func:`~suspension.multiobjective.crossover.cross`,
:func:`~suspension.multiobjective.mutation.mutate` and
:func:`~suspension.multiobjective.duplicates.new_unique_rows`.
"""

from __future__ import annotations

import numpy as np

from suspension.multiobjective.crossover import cross
from suspension.multiobjective.duplicates import new_unique_rows
from suspension.multiobjective.mutation import mutate
from suspension.multiobjective.selection import binary_tournament

#: How many extra batches of offspring :func:`nsga2` may make to replace duplicates.
MAX_DUPLICATE_RETRIES = 100


def make_offspring(
    X: np.ndarray,
    rank: np.ndarray,
    crowding: np.ndarray,
    bounds: np.ndarray,
    n_offspring: int,
    rng: np.random.Generator,
    *,
    crossover: str = "sbx",
    mutation: str = "polynomial",
    crossover_probability: float = 0.9,
    eta_c: float = 15.0,
    sbx_variable_probability: float = 0.5,
    sbx_exchange_probability: float = 0.5,
    mutation_probability: float = 1.0,
    mutation_variable_probability: float | None = None,
    eta_m: float = 20.0,
) -> np.ndarray:
    """One generation's offspring: tournament, crossover, mutation, duplicates removed.

    Parents are chosen in pairs by :func:`binary_tournament`; each pair gives two children by
    :func:`cross`, which stay next to each other, and all children then go through
    :func:`mutate`. Children equal to a design of ``X`` or to an earlier child are dropped
    (:func:`new_unique_rows`). Each batch is made with a few spare children (one in eight, at
    least two) and the first ``n_offspring`` new ones are kept; if duplicates leave too few, a
    further, smaller batch is made the same way (at most ``MAX_DUPLICATE_RETRIES`` times).

    Parameters
    ----------
    X : ndarray, shape (N, n_var)
        The current population.
    rank, crowding : ndarray, shape (N,)
        Its fronts and crowding distances (:func:`elitist_survival`).
    bounds : ndarray, shape (n_var, 2)
        ``(lower, upper)`` of each design variable.
    n_offspring : int
        Number of children wanted.
    rng : numpy.random.Generator
        Source of random numbers.
    crossover, mutation, crossover_probability, eta_c, sbx_variable_probability, \
sbx_exchange_probability, mutation_probability, mutation_variable_probability, eta_m
        As in :func:`nsga2`.

    Returns
    -------
    ndarray, shape (n_offspring, n_var)
        The children (fewer only if duplicates could not be replaced), inside the bounds.
    """
    known = X
    batches = []
    n_missing = n_offspring
    for _ in range(1 + MAX_DUPLICATE_RETRIES):
        n_matings = -(-(n_missing + max(2, n_missing // 8)) // 2)
        parents = binary_tournament(rank, crowding, 2 * n_matings, rng)
        children_a, children_b = cross(
            X[parents[0::2]],
            X[parents[1::2]],
            bounds,
            rng,
            crossover,
            probability=crossover_probability,
            eta=eta_c,
            variable_probability=sbx_variable_probability,
            exchange_probability=sbx_exchange_probability,
        )
        children = np.concatenate([children_a, children_b], axis=1).reshape(-1, X.shape[1])
        children = mutate(
            children,
            bounds,
            rng,
            mutation,
            probability=mutation_probability,
            eta=eta_m,
            variable_probability=mutation_variable_probability,
        )
        children = children[new_unique_rows(children, known)][:n_missing]
        batches.append(children)
        n_missing -= children.shape[0]
        if n_missing == 0:
            break
        known = np.vstack([known, children])
    return batches[0] if len(batches) == 1 else np.vstack(batches)
