"""Duplicate designs: which offspring are new (not a copy of a design already present)."""

from __future__ import annotations

import numpy as np


def _row_keys(X: np.ndarray) -> np.ndarray:
    """Each row's bytes as one opaque value, so rows can be compared and sorted as a whole."""
    rows = np.ascontiguousarray(X + 0.0)  # + 0.0 makes -0.0 equal to 0.0
    return rows.view(np.dtype((np.void, rows.dtype.itemsize * rows.shape[1]))).ravel()


def new_unique_rows(candidates: np.ndarray, existing: np.ndarray | None = None) -> np.ndarray:
    """Which candidate designs are new: not a copy of an earlier candidate or of ``existing``.

    Rows are compared exactly (every variable equal). NSGA-II removes such duplicates from the
    offspring before survival, as pymoo's ``eliminate_duplicates`` does, so that copies of a
    design do not crowd out diversity.

    Parameters
    ----------
    candidates : ndarray, shape (N, n_var)
        New designs, e.g. offspring.
    existing : ndarray, shape (M, n_var), optional
        Designs already present, e.g. the parent population.

    Returns
    -------
    ndarray of bool, shape (N,)
        True for the first copy of each candidate that is not in ``existing``.
    """
    candidates = np.asarray(candidates, dtype=float)
    n_existing = 0 if existing is None else len(existing)
    rows = candidates if n_existing == 0 else np.concatenate([existing, candidates])
    keep = np.ones(rows.shape[0], dtype=bool)
    suspects = _rows_sharing_a_sum(rows)  # equal rows have equal sums: only these can repeat
    if suspects.size:
        # np.unique reports the first occurrence of each distinct row (it sorts stably).
        first = np.unique(_row_keys(rows[suspects]), return_index=True)[1]
        keep[suspects] = False
        keep[suspects[first]] = True
    return keep[n_existing:]


def _rows_sharing_a_sum(rows: np.ndarray) -> np.ndarray:
    """Indices (ascending) of the rows whose sum is not unique (all rows if any is not finite)."""
    sums = rows.sum(axis=1)
    if not np.isfinite(sums).all():
        return np.arange(rows.shape[0])
    order = np.argsort(sums)
    ordered = sums[order]
    tied = np.zeros(rows.shape[0], dtype=bool)
    same = ordered[1:] == ordered[:-1]
    tied[1:] |= same
    tied[:-1] |= same
    return np.sort(order[tied])
