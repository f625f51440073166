"""Selection by binary tournament on (rank, crowding distance) (Chapter 6, "Selection").

:func:`tournament` is the deterministic crowded comparison, given the competitors and the coins
that break ties; :func:`binary_tournament` draws those as Deb's C code does.
"""

from __future__ import annotations

import numpy as np


def tournament(
    rank: np.ndarray, crowding: np.ndarray, competitors: np.ndarray, coin: np.ndarray
) -> np.ndarray:
    """Winners of binary tournaments by Deb's crowded comparison (deterministic part).

    Design ``a`` beats ``b`` when it lies on a better front (smaller rank), or on the same front
    with a larger crowding distance; on a complete tie ``a`` wins when ``coin < 0.5``.

    Parameters
    ----------
    rank : ndarray of int, shape (N,)
        Front of each design, 0 the best (:func:`fast_non_dominated_sort`).
    crowding : ndarray, shape (N,)
        Crowding distance of each design (:func:`crowding_distance`).
    competitors : ndarray of int, shape (K, 2)
        The two designs (indices) of each of the K tournaments.
    coin : ndarray, shape (K,)
        Uniform random numbers in [0, 1) that break ties.

    Returns
    -------
    ndarray of int, shape (K,)
        Index of the winner of each tournament.
    """
    a, b = competitors[:, 0], competitors[:, 1]
    rank_a, rank_b, crowding_a, crowding_b = rank[a], rank[b], crowding[a], crowding[b]
    a_wins = (rank_a < rank_b) | (
        (rank_a == rank_b)
        & ((crowding_a > crowding_b) | ((crowding_a == crowding_b) & (coin < 0.5)))
    )
    return np.where(a_wins, a, b)


def binary_tournament(
    rank: np.ndarray, crowding: np.ndarray, n_winners: int, rng: np.random.Generator
) -> np.ndarray:
    """Choose ``n_winners`` parents by binary tournaments on (rank, crowding distance).

    As in Deb's C code, the competitors are consecutive pairs of random permutations of the
    population (as many permutations as needed), so every design plays one tournament per
    permutation (the last permutation may be used only in part), and the best design wins all
    of its own: with ``n_winners = N`` (two permutations) it is chosen exactly twice.

    Parameters
    ----------
    rank, crowding : ndarray, shape (N,)
        Front and crowding distance of each design of the population.
    n_winners : int
        Number of parents to choose.
    rng : numpy.random.Generator
        Source of the permutations and of the tie-breaking coins.

    Returns
    -------
    ndarray of int, shape (n_winners,)
        Indices of the chosen parents (a design may be chosen more than once).
    """
    n = rank.shape[0]
    n_permutations = -(-2 * n_winners // n)  # ceiling division
    pool = np.concatenate([rng.permutation(n) for _ in range(n_permutations)])
    competitors = pool[: 2 * n_winners].reshape(n_winners, 2)
    coin = rng.random(n_winners)
    return tournament(rank, crowding, competitors, coin)
