"""Input checks shared by the parts of NSGA-II: objective matrices, violations, bounds, options.

Each turns an argument into the array or number the algorithm works on, or raises a
``ValueError`` that names the argument, what it got and what is allowed.
"""

from __future__ import annotations

import numbers

import numpy as np


def _objective_matrix(name: str, F: object) -> np.ndarray:
    """``F`` as a finite float array of shape (N, n_obj), or a ``ValueError`` naming ``name``."""
    array = np.asarray(F, dtype=float)
    if array.ndim != 2:
        raise ValueError(
            f"{name} must be a 2-D array of shape (N, n_obj), one row per design, "
            f"got shape {array.shape}"
        )
    if not np.all(np.isfinite(array)):
        rows = np.flatnonzero(~np.all(np.isfinite(array), axis=1))
        raise ValueError(f"{name} must be finite (no NaN or inf); rows {_list(rows)} are not")
    return array


def _violation_vector(violation: object, n: int) -> np.ndarray:
    """Total constraint violation as a float array of shape (n,), finite and >= 0."""
    if violation is None:
        return np.zeros(n)
    array = np.asarray(violation, dtype=float)
    if array.shape != (n,):
        raise ValueError(
            f"violation must be an array of shape ({n},), one total violation per design, "
            f"got shape {array.shape}"
        )
    if not np.all(np.isfinite(array)) or np.any(array < 0.0):
        raise ValueError(
            "violation must be finite and >= 0 (the sum of max(g, 0) over the constraints), "
            f"got min {np.nanmin(array)!r} and {int(np.sum(~np.isfinite(array)))} non-finite"
        )
    return array


def _bounds_columns(lower: object, upper: object, n_var: int) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds as float arrays of shape (n_var,)."""
    lower = np.asarray(lower, dtype=float)
    upper = np.asarray(upper, dtype=float)
    if lower.shape != (n_var,):
        lower = np.broadcast_to(lower, (n_var,))
    if upper.shape != (n_var,):
        upper = np.broadcast_to(upper, (n_var,))
    return lower, upper


def _list(indices: np.ndarray, limit: int = 10) -> str:
    """Indices as a short printable list, e.g. ``[0, 3, 7, ...] (12 in all)``."""
    shown = ", ".join(str(int(i)) for i in indices[:limit])
    more = f", ...] ({len(indices)} in all)" if len(indices) > limit else "]"
    return f"[{shown}{more}"


def _probability(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not 0.0 <= value <= 1.0:
        raise ValueError(f"{name} must be a probability between 0 and 1, got {value!r}")
    return float(value)


def _distribution_index(name: str, value: object) -> float:
    if (
        isinstance(value, bool)
        or not isinstance(value, numbers.Real)
        or not np.isfinite(value)
        or value < 0.0
    ):
        raise ValueError(
            f"{name} must be a finite number >= 0 (a distribution index; "
            f"larger keeps children closer to their parents), got {value!r}"
        )
    return float(value)


def _names(allowed: tuple[str, ...]) -> str:
    return ", ".join(map(repr, allowed))


def _choose(name: str, value: object, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise ValueError(f"{name} must be one of {_names(allowed)}; got {value!r}")
    return value
