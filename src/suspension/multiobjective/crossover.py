"""Crossover: one-point (Florea & Cofaru 2017) and simulated binary (SBX) (Chapter 6, "Variation").

:func:`cross_one_point` and :func:`sbx_children` are the deterministic formulas, given the
random numbers; :func:`one_point_crossover` and :func:`cross_sbx` draw those and cross whole
matrices of parents (SBX bounded, as in Deb's C code); :func:`cross` chooses one by name.
"""

from __future__ import annotations

import numpy as np

from suspension.multiobjective._checks import _bounds_columns, _names

#: Parents closer than this in a variable are not crossed by SBX in that variable (Deb's ``EPS``).
SBX_EPS = 1.0e-14


#: The crossover and mutation operators :func:`nsga2` knows, by name.
CROSSOVERS = ("sbx", "one_point")


def cross_one_point(
    parents_a: np.ndarray, parents_b: np.ndarray, cut: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """One-point crossover (Florea & Cofaru 2017): cut the variable vector and swap the tails.

    Child a takes variables ``0 .. cut-1`` from parent a and the rest from parent b; child b
    the other way round. ``cut = n_var`` (or 0) swaps nothing (or everything).

    Parameters
    ----------
    parents_a, parents_b : ndarray, shape (n_matings, n_var)
        The two parents of each mating, in the units of the design variables.
    cut : ndarray of int, shape (n_matings,)
        Index of the first variable of the tail, in ``0 .. n_var``.

    Returns
    -------
    children_a, children_b : ndarray, shape (n_matings, n_var)
    """
    tail = np.arange(parents_a.shape[1])[None, :] >= np.asarray(cut)[:, None]
    return np.where(tail, parents_b, parents_a), np.where(tail, parents_a, parents_b)


def one_point_crossover(
    parents_a: np.ndarray, parents_b: np.ndarray, rng: np.random.Generator, probability: float = 0.9
) -> tuple[np.ndarray, np.ndarray]:
    """One-point crossover with a random cut, applied to each mating with ``probability``.

    The cut is uniform in ``1 .. n_var - 1``, so both children mix both parents; matings that
    are not crossed (and every mating when ``n_var = 1``) return copies of the parents.

    Parameters
    ----------
    parents_a, parents_b : ndarray, shape (n_matings, n_var)
        The two parents of each mating.
    rng : numpy.random.Generator
        Source of random numbers: first one per mating (cross or not), then the cuts.
    probability : float
        Probability that a mating is crossed.

    Returns
    -------
    children_a, children_b : ndarray, shape (n_matings, n_var)
    """
    n_matings, n_var = parents_a.shape
    crossed = rng.random(n_matings) < probability
    cut = rng.integers(1, n_var, size=n_matings) if n_var > 1 else np.ones(n_matings, int)
    return cross_one_point(parents_a, parents_b, np.where(crossed, cut, n_var))


def sbx_spread_factor(beta: np.ndarray, eta: float, u: np.ndarray) -> np.ndarray:
    """Spread factor ``beta_q`` of bounded SBX from a uniform random number ``u``.

    With ``alpha = 2 - beta**-(eta + 1)`` (``beta >= 1`` measures the room between the parents
    and the bound, relative to their distance apart; Deb's C code, revision 1.1.6)::

        beta_q = (u alpha)**(1 / (eta + 1))              if u <= 1 / alpha
        beta_q = (1 / (2 - u alpha))**(1 / (eta + 1))    otherwise

    Without bounds (``beta -> inf``, ``alpha = 2``) this is the SBX of Deb & Agrawal (1995),
    whose children spread by ``beta_q`` have the density ``0.5 (eta + 1) beta_q**eta`` inside
    and ``0.5 (eta + 1) / beta_q**(eta + 2)`` outside the parents; the bounded version rescales
    it so that no child falls beyond the bound.

    Parameters
    ----------
    beta : ndarray
        ``1 + 2 (distance from the nearer parent to the bound) / (distance between parents)``.
    eta : float
        Distribution index ``eta_c`` (>= 0): large values keep the children near the parents.
    u : ndarray
        Uniform random numbers in [0, 1).

    Returns
    -------
    ndarray
        ``beta_q``; the children are at ``mean -/+ beta_q * (distance between parents) / 2``.
    """
    alpha = 2.0 - beta ** -(eta + 1.0)
    u_alpha = u * alpha
    inside = u <= 1.0 / alpha
    base = np.where(inside, u_alpha, 1.0 / np.where(inside, 1.0, 2.0 - u_alpha))
    return base ** (1.0 / (eta + 1.0))


def sbx_children(
    y1: np.ndarray, y2: np.ndarray, lower: np.ndarray, upper: np.ndarray, eta: float, u: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The two SBX children of parent values ``y1 < y2`` inside ``[lower, upper]``.

    The child near ``y1`` uses the room below (``beta = 1 + 2 (y1 - lower) / (y2 - y1)``), the
    child near ``y2`` the room above (``beta = 1 + 2 (upper - y2) / (y2 - y1)``), both with the
    same ``u`` (Deb's C code)::

        c1 = (y1 + y2)/2 - beta_q(beta_low) (y2 - y1)/2
        c2 = (y1 + y2)/2 + beta_q(beta_up)  (y2 - y1)/2

    and each is clipped to the bounds against rounding.

    Parameters
    ----------
    y1, y2 : ndarray
        Smaller and larger parent value of each crossed variable (``y2 - y1 > 0``).
    lower, upper : ndarray
        Bounds of each of those variables.
    eta : float
        Distribution index ``eta_c`` (>= 0).
    u : ndarray
        Uniform random numbers in [0, 1), one per variable.

    Returns
    -------
    c1, c2 : ndarray
        The children's values, ``lower <= c1``, ``c2 <= upper``.
    """
    mean = 0.5 * (y1 + y2)
    half_gap = 0.5 * (y2 - y1)
    beta_low = 1.0 + (y1 - lower) / half_gap
    beta_up = 1.0 + (upper - y2) / half_gap
    c1 = mean - sbx_spread_factor(beta_low, eta, u) * half_gap
    c2 = mean + sbx_spread_factor(beta_up, eta, u) * half_gap
    return np.clip(c1, lower, upper), np.clip(c2, lower, upper)


def cross_sbx(
    parents_a: np.ndarray,
    parents_b: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    rng: np.random.Generator,
    eta: float = 15.0,
    probability: float = 0.9,
    variable_probability: float = 0.5,
    exchange_probability: float = 0.5,
) -> tuple[np.ndarray, np.ndarray]:
    """Simulated binary crossover (SBX) of whole matrices of parents, within bounds.

    As in Deb's C code (nsga2 revision 1.1.6): a mating is crossed with ``probability``; in a
    crossed mating each variable is crossed with ``variable_probability`` (if the parents differ
    in it by more than ``SBX_EPS``), its two children computed by :func:`sbx_children` and
    given to child a and child b in swapped order with ``exchange_probability``. Every other
    value is copied from the parent. The defaults are those of pymoo 0.6.2 (``eta = 15``,
    crossover probability 0.9, 0.5 per variable, 0.5 exchange).

    Random numbers are drawn in this order, all at once (one call): one per mating (cross or
    not), then one matrix each for which variables to cross, ``u`` and the exchange.

    Parameters
    ----------
    parents_a, parents_b : ndarray, shape (n_matings, n_var)
        The two parents of each mating, inside the bounds.
    lower, upper : array_like, shape (n_var,)
        Bounds of the design variables.
    rng : numpy.random.Generator
        Source of random numbers.
    eta : float
        Distribution index ``eta_c`` (>= 0).
    probability : float
        Probability that a mating is crossed at all.
    variable_probability : float
        Probability that a variable of a crossed mating is crossed.
    exchange_probability : float
        Probability that the two children's values of a crossed variable change places.

    Returns
    -------
    children_a, children_b : ndarray, shape (n_matings, n_var)
        Inside the bounds.
    """
    n_matings, n_var = parents_a.shape
    lower, upper = _bounds_columns(lower, upper, n_var)
    draws = rng.random(n_matings * (1 + 3 * n_var))
    mated = draws[:n_matings] < probability
    crossed, u, exchanged = draws[n_matings:].reshape(3, n_matings, n_var)

    apart = np.abs(parents_a - parents_b) > SBX_EPS
    active = mated[:, None] & (crossed < variable_probability) & apart
    cells = active.ravel().nonzero()[0]  # (mating, variable) pairs crossed, as flat indices
    columns = cells % n_var
    children_a = np.array(parents_a, dtype=float, order="C")  # copies; ravel() is a view
    children_b = np.array(parents_b, dtype=float, order="C")
    a, b = children_a.ravel()[cells], children_b.ravel()[cells]
    c1, c2 = sbx_children(
        np.minimum(a, b), np.maximum(a, b), lower[columns], upper[columns], eta, u.ravel()[cells]
    )
    swap = exchanged.ravel()[cells] < exchange_probability
    children_a.ravel()[cells] = np.where(swap, c2, c1)
    children_b.ravel()[cells] = np.where(swap, c1, c2)
    return children_a, children_b


def cross(
    parents_a: np.ndarray,
    parents_b: np.ndarray,
    bounds: np.ndarray,
    rng: np.random.Generator,
    method: str = "sbx",
    *,
    probability: float = 0.9,
    eta: float = 15.0,
    variable_probability: float = 0.5,
    exchange_probability: float = 0.5,
) -> tuple[np.ndarray, np.ndarray]:
    """Crossover by name: a thin wrapper over :func:`cross_sbx` and :func:`one_point_crossover`.

    Parameters
    ----------
    parents_a, parents_b : ndarray, shape (n_matings, n_var)
        The two parents of each mating.
    bounds : ndarray, shape (n_var, 2)
        ``(lower, upper)`` of each design variable.
    rng : numpy.random.Generator
        Source of random numbers.
    method : {"sbx", "one_point"}
        Which crossover.
    probability : float
        Probability that a mating is crossed.
    eta, variable_probability, exchange_probability : float
        SBX only: see :func:`cross_sbx`.

    Returns
    -------
    children_a, children_b : ndarray, shape (n_matings, n_var)
    """
    if method == "sbx":
        return cross_sbx(
            parents_a,
            parents_b,
            bounds[:, 0],
            bounds[:, 1],
            rng,
            eta=eta,
            probability=probability,
            variable_probability=variable_probability,
            exchange_probability=exchange_probability,
        )
    if method == "one_point":
        return one_point_crossover(parents_a, parents_b, rng, probability=probability)
    raise ValueError(f"method must be one of {_names(CROSSOVERS)}; got {method!r}")
