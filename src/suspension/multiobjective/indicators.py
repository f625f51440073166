"""How good a front is: hypervolume and IGD (Chapter 6, "Testing on the ZDT problems").

:func:`hypervolume` is exact for 2 objectives (a sweep) and 3 (slicing along ``f3``);
:func:`igd` is the mean distance from a sample of the true front to the nearest point found.
"""

from __future__ import annotations

import numpy as np

from suspension.multiobjective._checks import _list, _objective_matrix


def hypervolume(F: object, ref: object) -> float:
    """Exact hypervolume dominated by a set of points, up to a reference point.

    The hypervolume is the measure (area for 2 objectives, volume for 3) of the region of
    objective space that is dominated by at least one point of ``F`` and dominates ``ref``
    (Zitzler & Thiele 1998): larger is better, and it rewards both closeness to the true front
    and spread along it. Points that do not dominate ``ref`` strictly (some ``f_k >= ref_k``)
    add nothing and are ignored; dominated points and duplicates are harmless.

    * 2 objectives -- a sweep: sort by ``f1``, keep the running minimum of ``f2``, and add the
      rectangles ``(f1[i+1] - f1[i]) (ref2 - min f2 so far)``, with ``f1[n] = ref1``. O(n log n).
    * 3 objectives -- slicing along ``f3`` (hypervolume by slicing objectives, While et al.,
      IEEE TEC 10(1), 2006): sorted by ``f3``, the slab between the k-th and (k+1)-th value of
      ``f3`` (the last up to ``ref3``) has as cross-section the 2-D hypervolume of the first k
      points; all these areas come from one vectorized 2-D sweep. O(n^2) time and memory
      (processed in blocks).

    Parameters
    ----------
    F : array_like, shape (N, 2) or (N, 3)
        Objective values (minimized); N may be 0.
    ref : array_like, shape (2,) or (3,)
        Reference point, worse than every point of interest in every objective.

    Returns
    -------
    float
        Hypervolume, in the product of the objectives' units.

    Examples
    --------
    >>> hypervolume([[1.0, 2.0], [2.0, 1.0]], ref=[3.0, 3.0])
    3.0
    """
    F = np.asarray(F, dtype=float)
    if F.ndim != 2 or F.shape[1] not in (2, 3):
        raise ValueError(
            f"F must be an (N, 2) or (N, 3) array: hypervolume is implemented for 2 or 3 "
            f"objectives, got shape {F.shape}"
        )
    ref = np.asarray(ref, dtype=float)
    if ref.shape != (F.shape[1],) or not np.all(np.isfinite(ref)):
        raise ValueError(
            f"ref must be a finite point with one value per objective, shape ({F.shape[1]},), "
            f"got {ref.tolist()!r}"
        )
    bad = np.isnan(F) | (F == -np.inf)
    if np.any(bad):
        rows = np.flatnonzero(np.any(bad, axis=1))
        raise ValueError(f"F must not contain NaN or -inf; rows {_list(rows)} do")
    points = F[np.all(F < ref, axis=1)]
    if points.shape[0] == 0:
        return 0.0
    with np.errstate(over="ignore", invalid="ignore"):
        volume = _hypervolume_2d(points, ref) if F.shape[1] == 2 else _hypervolume_3d(points, ref)
    if not np.isfinite(volume):
        raise ValueError(
            "the hypervolume overflows a float: F and ref span too wide a range "
            f"(ref {ref.tolist()!r}); normalise the objectives first"
        )
    return volume


def _hypervolume_2d(points: np.ndarray, ref: np.ndarray) -> float:
    order = np.lexsort((points[:, 1], points[:, 0]))
    f1 = points[order, 0]
    lowest_f2 = np.minimum.accumulate(points[order, 1])
    widths = np.diff(f1, append=ref[0])
    return float(np.sum(widths * (ref[1] - lowest_f2)))


def _hypervolume_3d(points: np.ndarray, ref: np.ndarray, block_elements: int = 4_000_000) -> float:
    n = points.shape[0]
    by_f3 = np.argsort(points[:, 2], kind="stable")
    points = points[by_f3]  # slab k lies between points[k, 2] and points[k + 1, 2] (or ref)
    thickness = np.diff(points[:, 2], append=ref[2])
    by_f1 = np.lexsort((points[:, 1], points[:, 0]))
    widths = np.diff(points[by_f1, 0], append=ref[0])
    f2_by_f1 = points[by_f1, 1]
    slab_of_point = by_f1  # index in f3 order = first slab whose cross-section contains it
    volume = 0.0
    block = max(1, block_elements // n)
    for start in range(0, n, block):
        slabs = np.arange(start, min(start + block, n))
        present = slab_of_point[None, :] <= slabs[:, None]
        heights = np.where(present, f2_by_f1[None, :], ref[1])
        lowest_f2 = np.minimum.accumulate(heights, axis=1)
        areas = (ref[1] - lowest_f2) @ widths
        volume += float(areas @ thickness[slabs])
    return volume


def igd(F: object, reference_front: object) -> float:
    """Inverted generational distance: mean distance from the true front to the found one.

    For every point of ``reference_front`` (a dense sample of the true Pareto front) the
    Euclidean distance to the nearest point of ``F`` is taken, and these are averaged
    (Coello & Reyes Sierra 2004). Zero when ``F`` covers every reference point; it grows both
    when ``F`` is far from the front and when parts of the front are missed.

    Parameters
    ----------
    F : array_like, shape (N, n_obj)
        The front found (N >= 1).
    reference_front : array_like, shape (R, n_obj)
        Points of the true front (R >= 1).

    Returns
    -------
    float
        IGD, in the units of the objectives.
    """
    F = _objective_matrix("F", F)
    reference = _objective_matrix("reference_front", reference_front)
    if F.shape[0] == 0 or reference.shape[0] == 0 or F.shape[1] != reference.shape[1]:
        raise ValueError(
            "F and reference_front must be non-empty with the same number of objectives, "
            f"got shapes {F.shape} and {reference.shape}"
        )
    block = max(1, 2_000_000 // F.shape[0])
    nearest = [
        np.sqrt(np.min(np.sum((chunk[:, None, :] - F[None, :, :]) ** 2, axis=2), axis=1))
        for chunk in np.array_split(reference, -(-reference.shape[0] // block))
    ]
    return float(np.mean(np.concatenate(nearest)))
