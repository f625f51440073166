"""Non-dominated ranking that scales (Chapter 6, "Sorting many designs: a sweep").

:func:`non_dominated_rank` gives the fronts of
:func:`~suspension.multiobjective.sorting.fast_non_dominated_sort` without comparing every pair:
the designs are sorted lexicographically, and each is placed on the first front that does not
dominate it, by bisection. O(N log N) for 2 objectives, O(N log^2 N) for 3, blocks of numpy
comparisons for more; a small population of 3 or more objectives is ranked on one dominance
matrix instead.
"""

from __future__ import annotations

import bisect

import numpy as np

from suspension.multiobjective._checks import _objective_matrix, _violation_vector

#: Points per block of :func:`non_dominated_rank` for 4 or more objectives (the comparisons of
#: one block with every earlier point are held at once: ``RANK_BLOCK * N`` booleans).
RANK_BLOCK = 256


#: Up to this many distinct points, 3 or more objectives are ranked on one dominance matrix
#: (:func:`_rank_sorted_small`, numpy only): below it that beats a Python loop over the points.
#: The boolean matrix takes ``RANK_MATRIX_MAX**2`` bytes; its keys are int16, so the limit must
#: stay below 2**15. Measured: a little faster than the sweep for 500 random 3-objective points,
#: slower for 700.
RANK_MATRIX_MAX = 500


def non_dominated_rank(F: object, violation: object = None) -> np.ndarray:
    """The front of every design, as :func:`fast_non_dominated_sort` gives, but in O(N log N).

    The paper's sort compares every pair of designs (O(M N^2) time, an N x N matrix). Sorting
    the designs lexicographically first removes most of that work: a design can only be
    dominated by designs **before** it, so each design is placed once, in that order, on the
    first front none of whose members dominates it (such fronts come first, so the front is
    found by bisection):

    * 2 objectives: a front's members have ``f2`` falling in ``f1`` order, so "some member
      dominates p" is "the front's smallest ``f2`` is <= p's". These smallest values rise from
      front to front, and one binary search places the point. O(N log N).
    * 3 objectives: each front keeps its *staircase* in (``f2``, ``f3``), the members no other
      member beats in both; "dominated by the front" is one binary search in the staircase,
      and the front is found by bisection over the fronts. O(N log^2 N).
    * 4 or more: blocks of ``RANK_BLOCK`` points are compared with all earlier points at once
      (numpy), and a point's front is one more than the largest front of its dominators.
      O(M N^2) comparisons, O(RANK_BLOCK N) memory.
    * 3 or more objectives and at most ``RANK_MATRIX_MAX`` distinct points (the population of
      a small run): one dominance matrix, and the fronts peeled off it in numpy, which at this
      size costs less than the Python loop of the sweep.

    Identical objective vectors share their front (they do not dominate each other).

    Parameters
    ----------
    F : array_like, shape (N, n_obj)
        Objective values, one row per design (minimized).
    violation : array_like, shape (N,), optional
        Total constraint violation of each design (>= 0). When given, constraint-domination
        (:func:`constrained_dominates`) replaces Pareto dominance: the feasible designs are
        ranked among themselves, then every distinct violation level (smallest first) is one
        more front.

    Returns
    -------
    ndarray of int, shape (N,)
        The front of each design, counted from 0, the same as ``fast_non_dominated_sort(F,
        violation)[1]``.
    """
    F = _objective_matrix("F", F)
    if violation is None:
        return _pareto_rank(F)
    return _constrained_rank(F, _violation_vector(violation, F.shape[0]))


def _constrained_rank(F: np.ndarray, violation: np.ndarray) -> np.ndarray:
    """Constraint-domination ranks: feasible designs by Pareto rank, then violation levels."""
    feasible = violation <= 0.0
    if feasible.all():
        return _pareto_rank(F)
    rank = np.empty(F.shape[0], dtype=int)
    feasible_rank = _pareto_rank(F[feasible])
    rank[feasible] = feasible_rank
    n_feasible_fronts = int(feasible_rank.max()) + 1 if feasible_rank.size else 0
    levels = np.unique(violation[~feasible], return_inverse=True)[1]
    rank[~feasible] = n_feasible_fronts + levels.ravel()
    return rank


def _pareto_rank(F: np.ndarray) -> np.ndarray:
    """Pareto ranks: distinct points in lexicographic order, ranked by the rule for n_obj."""
    n, n_obj = F.shape
    rank = np.zeros(n, dtype=int)
    if n == 0:
        return rank
    order = np.lexsort(F.T[::-1])  # by f1, then f2, ...: every dominator comes first
    ordered = F[order]
    new = np.ones(n, dtype=bool)  # differs from the point before it
    new[1:] = ordered[1:, 0] != ordered[:-1, 0]
    for k in range(1, n_obj):  # a loop over the few columns is cheaper than any(axis=1)
        new[1:] |= ordered[1:, k] != ordered[:-1, k]
    repeats = not new.all()
    distinct = ordered[new] if repeats else ordered
    if n_obj == 1:
        distinct_rank = np.arange(distinct.shape[0])
    elif n_obj == 2:
        distinct_rank = _rank_sorted_2d(distinct[:, 1].tolist())
    elif distinct.shape[0] <= RANK_MATRIX_MAX:
        distinct_rank = _rank_sorted_small(distinct)
    elif n_obj == 3:
        distinct_rank = _rank_sorted_3d(distinct[:, 1].tolist(), distinct[:, 2].tolist())
    else:
        distinct_rank = _rank_sorted_blocked(distinct)
    distinct_rank = np.asarray(distinct_rank, dtype=int)
    rank[order] = distinct_rank[np.cumsum(new) - 1] if repeats else distinct_rank
    return rank


def _rank_sorted_2d(f2: list) -> list:
    """Ranks of distinct 2-objective points sorted by (f1, f2), from their f2 values.

    ``lowest[k]`` is the smallest f2 on front k (its last member so far); p is dominated by
    front k exactly when ``lowest[k] <= p``, and ``lowest`` rises with k, so p's front is the
    first k with ``lowest[k] > p``: ``bisect_right``.
    """
    lowest: list = []
    rank = []
    for value in f2:
        k = bisect.bisect_right(lowest, value)
        if k == len(lowest):
            lowest.append(value)
        else:
            lowest[k] = value
        rank.append(k)
    return rank


def _rank_sorted_3d(f2: list, f3: list) -> list:
    """Ranks of distinct 3-objective points sorted by (f1, f2, f3), from their f2, f3 values.

    Every front keeps its staircase: the (f2, f3) of the members no other member beats in
    both, f2 rising and f3 falling. p is dominated by the front when the last stair with
    ``f2 <= p2`` has ``f3 <= p3``. If front k dominates p, so does every earlier front, so p's
    front is found by bisection; then p joins that front's staircase, replacing the stairs it
    beats.
    """
    stairs_f2: list = []  # one list per front
    stairs_f3: list = []
    rank = []
    bisect_right, bisect_left = bisect.bisect_right, bisect.bisect_left
    for y, z in zip(f2, f3):
        low, high = 0, len(stairs_f2)
        while low < high:
            middle = (low + high) // 2
            ys = stairs_f2[middle]
            i = bisect_right(ys, y) - 1
            if i >= 0 and stairs_f3[middle][i] <= z:
                low = middle + 1  # dominated by front `middle`: look further back
            else:
                high = middle
        rank.append(low)
        if low == len(stairs_f2):
            stairs_f2.append([y])
            stairs_f3.append([z])
            continue
        ys, zs = stairs_f2[low], stairs_f3[low]
        start = bisect_left(ys, y)
        stop = start
        while stop < len(zs) and zs[stop] >= z:
            stop += 1
        ys[start:stop] = [y]
        zs[start:stop] = [z]
    return rank


def _rank_sorted_small(points: np.ndarray) -> np.ndarray:
    """Ranks of a few hundred distinct points sorted lexicographically, any number of objectives.

    In lexicographic order only an earlier point can dominate a later one, and for distinct
    points "earlier, and no worse in f2, f3, ..." is domination. Each objective is replaced by
    an integer key with the same order and ties (how many values are <= it), so that the N x N
    comparisons run on small integers. Then the fronts are peeled off one after another: the
    next front is the remaining points that no remaining point dominates.
    """
    position = np.arange(points.shape[0], dtype=np.int16)
    dominates = position[:, None] < position[None, :]  # dominates[j, i]: j is before i
    for column in points.T[1:]:
        key = np.searchsorted(np.sort(column), column, side="right").astype(np.int16)
        dominates &= key[:, None] <= key[None, :]
    rank = np.empty(points.shape[0], dtype=int)
    remaining = np.arange(points.shape[0])
    front = 0
    while remaining.size:
        dominated = dominates[remaining].any(axis=0)[remaining]
        rank[remaining[~dominated]] = front
        remaining = remaining[dominated]
        front += 1
    return rank


def _rank_sorted_blocked(points: np.ndarray, block: int = RANK_BLOCK) -> np.ndarray:
    """Ranks of distinct points sorted lexicographically, any number of objectives.

    A point's rank is one more than the largest rank of the points that dominate it (all of
    them earlier; for distinct points "no worse everywhere" is domination). Each block is
    compared with everything before it in one broadcast; inside a block the ranks are settled
    by relaxing until nothing changes.
    """
    n = points.shape[0]
    rank = np.zeros(n, dtype=int)
    for start in range(0, n, block):
        stop = min(start + block, n)
        current = points[start:stop]
        no_worse = np.all(points[:stop, None, :] <= current[None, :, :], axis=2)  # (stop, B)
        earlier = no_worse[:start]
        block_rank = np.where(earlier, rank[:start, None], -1).max(axis=0, initial=-1) + 1
        inside = np.triu(no_worse[start:stop], k=1)  # inside[q, p]: earlier q dominates p
        while True:
            candidate = np.where(inside, block_rank[:, None], -1).max(axis=0, initial=-1) + 1
            updated = np.maximum(block_rank, candidate)
            if np.array_equal(updated, block_rank):
                break
            block_rank = updated
        rank[start:stop] = block_rank
    return rank
