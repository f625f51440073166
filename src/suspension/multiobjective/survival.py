"""Elitist (mu + lambda) survival of parents and children (Chapter 6, "Elitism").

:func:`elitist_survival` is the teaching version: the paper's sort, then whole fronts while they
fit and the crowding distance on the front that is cut (``_survive``). ``_survive_ranked`` gets
the same survivors from ranks, all fronts at once; :func:`~suspension.multiobjective.nsga2` uses it.
"""

from __future__ import annotations

import numpy as np

from suspension import _validation as check
from suspension.multiobjective._checks import _objective_matrix
from suspension.multiobjective.crowding import _crowding_by_front, _crowding_distance
from suspension.multiobjective.sorting import fast_non_dominated_sort


def elitist_survival(
    F: object, n_survivors: int, violation: object = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(mu + lambda) survival of NSGA-II: whole fronts first, crowding distance on the last.

    The parents and offspring together are sorted into fronts; fronts are taken whole, best
    first, while they fit; the first front that does not fit is cut, keeping its designs of
    largest crowding distance (ties by position, so the parents, listed first, win). The
    crowding distance is computed within each front of the merged population (Deb 2002).
    This is the teaching version (the paper's sort, one front after another); :func:`nsga2`
    gets exactly the same survivors, order, ranks and distances from ranks and all fronts at
    once (``_survive_ranked``).

    Parameters
    ----------
    F : array_like, shape (N, n_obj)
        Objective values of the merged population (parents then offspring).
    n_survivors : int
        Size of the next population (at most N).
    violation : array_like, shape (N,), optional
        Total constraint violation (constraint-domination when given).

    Returns
    -------
    survivors : ndarray of int, shape (n_survivors,)
        Indices into ``F`` of the survivors, by front, best first.
    rank : ndarray of int, shape (n_survivors,)
        Front of each survivor (0 = non-dominated).
    crowding : ndarray, shape (n_survivors,)
        Crowding distance of each survivor.
    """
    F = _objective_matrix("F", F)
    n_survivors = check.positive_int("n_survivors", n_survivors, minimum=0)
    if n_survivors > F.shape[0]:
        raise ValueError(
            f"n_survivors must be at most the number of designs {F.shape[0]}, got {n_survivors}"
        )
    fronts, rank = fast_non_dominated_sort(F, violation)
    return _survive(F, fronts, rank, n_survivors)


def _survive(F, fronts, rank, n_survivors):
    crowding = np.zeros(F.shape[0])
    chosen = []
    n_chosen = 0
    for front in fronts:
        if n_chosen >= n_survivors:
            break
        crowding[front] = _crowding_distance(F[front])
        room = n_survivors - n_chosen
        if front.size > room:
            order = np.argsort(-crowding[front], kind="stable")
            front = front[order[:room]]
        chosen.append(front)
        n_chosen += front.size
    survivors = np.concatenate(chosen) if chosen else np.zeros(0, dtype=int)
    return survivors, rank[survivors], crowding[survivors]


def _survive_ranked(
    F: np.ndarray, rank: np.ndarray, n_survivors: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`elitist_survival` from ranks, without a loop over fronts.

    The fronts that fit are taken whole, in (front, row) order; crowding distances are computed
    on them and on the front that is cut (:func:`_crowding_by_front`), and the cut front keeps
    its most isolated designs (ties by row). Gives what the per-front ``_survive`` gives.
    """
    sizes = np.bincount(rank, minlength=1)
    taken = np.cumsum(sizes)
    cut = min(int(np.searchsorted(taken, n_survivors)), sizes.size - 1)  # the n-th survivor's
    candidates = np.argsort(rank, kind="stable")[: taken[cut]]  # fronts up to the cut, in order
    crowding = _crowding_by_front(F[candidates], rank[candidates])
    n_whole = int(taken[cut] - sizes[cut])  # designs on the fronts taken whole
    room = n_survivors - n_whole
    if sizes[cut] > room:  # the cut front keeps its most isolated designs
        kept = n_whole + np.argsort(-crowding[n_whole:], kind="stable")[:room]
        chosen = np.concatenate([np.arange(n_whole), kept])
        candidates, crowding = candidates[chosen], crowding[chosen]
    return candidates, rank[candidates], crowding
