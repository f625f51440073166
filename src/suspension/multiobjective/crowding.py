"""Crowding distance (Chapter 6, "Crowding distance"; Deb 2002, Section III-B).

:func:`crowding_distance` is the distance of each design on one front, the version the chapter
shows (``_crowding_of_distinct_points``). ``_crowding_by_front`` gives the same distances for
every front of a ranked population at once, as :func:`~suspension.multiobjective.nsga2`'s
survival needs them.
"""

from __future__ import annotations

import numpy as np

from suspension.multiobjective._checks import _objective_matrix


def crowding_distance(F: object) -> np.ndarray:
    """Crowding distance of each design on one front (Deb 2002, Section III-B).

    For each objective the designs are sorted by that objective; the two at the ends (smallest
    and largest value) get an infinite distance, and every other design adds the gap between
    its two neighbours divided by the range of the objective on the front,
    ``(f[next] - f[previous]) / (f_max - f_min)``. The crowding distance is the **plain sum**
    of these contributions over the objectives, as in Deb 2002 (pymoo divides it by the number
    of objectives, which orders the designs the same way). It is half the perimeter of the
    largest cuboid around the design that touches no other design, in normalized units.

    Conventions (none of which gives NaN):

    * Ties in an objective are broken by row order (a stable sort), as in Deb's code: of
      several designs sharing the smallest value only the first is a boundary design.
    * A flat objective (the same value on the whole front) contributes nothing, not even the
      infinite values of its ends, whose choice would be arbitrary.
    * Every design of a front of one or two distinct points gets ``inf``.
    * Duplicates (identical objective vectors): the first copy gets the distance of the point
      computed as if it were alone; every further copy gets 0, the most crowded possible, so
      survival drops the copies first (as pymoo does).

    Parameters
    ----------
    F : array_like, shape (N, n_obj)
        Objective values of the designs of one front (minimized).

    Returns
    -------
    ndarray, shape (N,)
        Crowding distance, dimensionless; larger is more isolated (preferred).
    """
    F = _objective_matrix("F", F)
    return _crowding_distance(F)


def _crowding_distance(F: np.ndarray) -> np.ndarray:
    distance = np.zeros(F.shape[0])
    if F.shape[0] == 0:
        return distance
    distinct = _first_copies(F)
    distance[distinct] = _crowding_of_distinct_points(F[distinct])
    return distance


def _first_copies(F: np.ndarray) -> np.ndarray:
    """Indices (ascending) of the rows of ``F`` that do not repeat an earlier row."""
    order = np.lexsort(F.T)  # stable: equal rows stay in row order
    sorted_rows = F[order]
    repeats = np.zeros(F.shape[0], dtype=bool)
    repeats[1:] = np.all(sorted_rows[1:] == sorted_rows[:-1], axis=1)
    return np.sort(order[~repeats])


def _crowding_of_distinct_points(F: np.ndarray) -> np.ndarray:
    n = F.shape[0]
    if n <= 2:
        return np.full(n, np.inf)
    order = np.argsort(F, axis=0, kind="stable")  # each column sorted on its own
    values = np.take_along_axis(F, order, axis=0)
    span = values[-1] - values[0]
    flat = span == 0.0
    gaps = np.full(F.shape, np.inf)  # the first and last of each column are boundary designs
    gaps[1:-1] = (values[2:] - values[:-2]) / np.where(flat, 1.0, span)
    gaps[:, flat] = 0.0
    contributions = np.empty_like(gaps)
    np.put_along_axis(contributions, order, gaps, axis=0)
    return contributions.sum(axis=1)


def _crowding_by_front(F: np.ndarray, rank: np.ndarray) -> np.ndarray:
    """:func:`crowding_distance` of every design within its own front, all fronts at once.

    Each objective is sorted once by (front, value), stably, so ties stay in row order as in
    the per-front ``_crowding_of_distinct_points``, and the same arithmetic follows on the
    whole matrix: the fronts are consecutive runs in every column, their first and last
    positions the boundary designs. Only the first copy of repeated objective vectors takes
    part; the others get 0.
    """
    n, n_obj = F.shape
    distance = np.zeros(n)
    if n == 0:
        return distance
    orders = _orders_by_front(F, rank)
    first = _first_copies_by_front(F, rank, orders[:, 0])
    if first is not None:  # repeated objective vectors: keep the first copies, sort again
        distance[first] = _crowding_by_front(F[first], rank[first])
        return distance
    sizes = np.bincount(rank)
    sizes = sizes[sizes > 0]
    last = np.cumsum(sizes) - 1
    front_start = last - sizes + 1
    columns = np.arange(n_obj)
    values = F[orders, columns]
    span = np.repeat(values[last] - values[front_start], sizes, axis=0)
    flat = span == 0.0
    gaps = np.full(F.shape, np.inf)  # boundary designs stay infinite
    gaps[1:-1] = (values[2:] - values[:-2]) / np.where(flat[1:-1], 1.0, span[1:-1])
    gaps[last] = np.inf
    gaps[front_start] = np.inf
    gaps[flat] = 0.0
    contributions = np.empty_like(gaps)
    contributions[orders, columns] = gaps
    distance = contributions.sum(axis=1)
    small = np.repeat(sizes <= 2, sizes)  # fronts of one or two distinct designs
    distance[orders[small, 0]] = np.inf
    return distance


def _orders_by_front(F: np.ndarray, rank: np.ndarray) -> np.ndarray:
    """Column k: the row order sorting objective k within each front (stable), fronts first.

    Every column is sorted by value at once, then (stably) by front: the order of
    ``lexsort((F[:, k], rank))`` for every k, in two sorts in all.
    """
    by_value = np.argsort(F, axis=0, kind="stable")
    by_front = np.argsort(rank[by_value], axis=0, kind="stable")
    return by_value[by_front, np.arange(F.shape[1])]


def _first_copies_by_front(F: np.ndarray, rank: np.ndarray, order: np.ndarray):
    """Rows (ascending) that do not repeat an earlier row of their front; None if none repeat.

    ``order`` sorts the first objective within each front; without two equal neighbours there
    no row can repeat another, and the full comparison is skipped.
    """
    f1 = F[order, 0]
    if not ((f1[1:] == f1[:-1]) & (rank[order[1:]] == rank[order[:-1]])).any():
        return None
    keys = [F[:, k] for k in range(F.shape[1] - 1, -1, -1)] + [rank]
    by_row = np.lexsort(keys)  # stable: equal rows stay in row order
    ordered, ordered_rank = F[by_row], rank[by_row]
    repeat = np.zeros(F.shape[0], dtype=bool)
    repeat[1:] = np.all(ordered[1:] == ordered[:-1], axis=1) & (
        ordered_rank[1:] == ordered_rank[:-1]
    )
    if not np.any(repeat):
        return None
    return np.sort(by_row[~repeat])
