"""The NSGA-II loop (Chapter 6, "The main loop of the package"): :func:`nsga2` and its result.

:func:`nsga2` makes the first population, then each generation
:func:`~suspension.multiobjective.offspring.make_offspring`, evaluates it and keeps the best
(``_survive_ranked``), recording a :class:`~suspension.runs.Generation` with a
:class:`~suspension.runs.Checkpoint` to resume from. :class:`NSGA2Result` is what it returns,
:data:`NSGA2` its entry in :data:`suspension.registry.OPTIMIZERS`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from suspension.multiobjective._checks import _choose, _distribution_index, _probability
from suspension.multiobjective.crossover import CROSSOVERS
from suspension.multiobjective.fast_sort import _constrained_rank
from suspension.multiobjective.mutation import MUTATIONS
from suspension.multiobjective.offspring import make_offspring
from suspension.multiobjective.survival import _survive_ranked
from suspension.runs import (
    Checkpoint,
    Generation,
    Optimizer,
    Option,
    RunResult,
    check_bounds,
    check_run,
    evaluate,
    total_violation,
)


def _readonly(array: np.ndarray) -> np.ndarray:
    array = np.array(array)  # own copy
    array.flags.writeable = False
    return array


def _frozen(array: np.ndarray) -> np.ndarray:
    """``array`` itself made read-only, not copied: for the arrays :func:`nsga2` makes anew
    every generation and never writes into, so a history entry can share them safely."""
    array.flags.writeable = False
    return array


@dataclass(frozen=True)
class NSGA2Result(RunResult):
    """The outcome of :func:`nsga2` (arrays are read-only): a :class:`~suspension.runs.RunResult`
    whose ``population_*`` arrays hold the final population ordered by front, with

    Attributes
    ----------
    rank, crowding : ndarray, shape (pop_size,)
        Front (0 = first) and crowding distance of each design of the final population.
    """

    rank: np.ndarray
    crowding: np.ndarray


_check_bounds = check_bounds


_evaluate = evaluate


def nsga2(
    fun: Callable[[np.ndarray], np.ndarray],
    bounds: object,
    pop_size: int,
    generations: int,
    seed: int,
    *,
    crossover: str = "sbx",
    mutation: str = "polynomial",
    constraints: Callable[[np.ndarray], np.ndarray] | None = None,
    callback: Callable[[Generation], object] | None = None,
    crossover_probability: float = 0.9,
    eta_c: float = 15.0,
    sbx_variable_probability: float = 0.5,
    sbx_exchange_probability: float = 0.5,
    mutation_probability: float = 1.0,
    mutation_variable_probability: float | None = None,
    eta_m: float = 20.0,
    resume_from: Checkpoint | None = None,
) -> NSGA2Result:
    """Minimize several objectives at once with NSGA-II (Deb et al. 2002).

    Generation 1 is a population of ``pop_size`` designs uniform between the bounds. Each later
    generation

    1. chooses parents by :func:`binary_tournament` on (rank, crowding distance);
    2. makes ``pop_size`` offspring by crossover (:func:`cross_sbx` or
       :func:`one_point_crossover`) and mutation (:func:`mutate_polynomial` or
       :func:`mutate_random_reset`), always inside the bounds, replacing offspring that
       duplicate a design already present (:func:`new_unique_rows`);
    3. evaluates them, and keeps the best ``pop_size`` of parents and offspring together
       (:func:`elitist_survival`).

    Parameters
    ----------
    fun : callable
        Vectorized objectives: an array (N, n_var) of designs -> an array (N, n_obj) of
        objective values, all minimized (negate a quantity to maximize it).
    bounds : array_like, shape (n_var, 2)
        ``(lower, upper)`` of each design variable, finite, ``lower < upper``.
    pop_size : int
        Designs per generation, at least 4 (odd sizes are fine).
    generations : int
        Number of generations, at least 1, counting the initial population as the first (as
        pymoo counts); ``fun`` is called on ``pop_size * generations`` designs (fewer if
        duplicates could not be replaced).
    seed : int
        Seed of the random number generator (``numpy.random.default_rng``); the same seed gives
        the same result, bit for bit.
    crossover : {"sbx", "one_point"}
        Simulated binary crossover, or the one-point crossover of Florea & Cofaru (2017).
    mutation : {"polynomial", "random_reset"}
        Polynomial mutation, or the random reset of one variable of Florea & Cofaru (2017).
    constraints : callable, optional
        Vectorized constraints: designs (N, n_var) -> values (N, n_con), ``g <= 0`` satisfied.
        Designs are then compared by constraint-domination (:func:`constrained_dominates`).
    callback : callable, optional
        Called with each :class:`Generation` as it is finished; a true return value stops the
        run after that generation.
    crossover_probability : float
        Probability that a pair of parents is crossed (else the children are copies).
    eta_c : float
        SBX distribution index (>= 0).
    sbx_variable_probability, sbx_exchange_probability : float
        SBX probabilities that a variable is crossed, and that its children swap.
    mutation_probability : float
        Probability that an offspring is mutated.
    mutation_variable_probability : float, optional
        Polynomial mutation: probability that each variable of a mutated offspring changes
        (default ``1 / n_var``). Random reset always changes exactly one variable.
    eta_m : float
        Polynomial-mutation distribution index (>= 0).
    resume_from : Checkpoint, optional
        Continue an interrupted run from the :class:`Checkpoint` of its last finished
        generation (each :class:`Generation` passed to ``callback`` carries one). With the same
        ``fun``, bounds and settings the run ends exactly as the uninterrupted one; the history
        then holds the generations after the checkpoint only.

    Returns
    -------
    NSGA2Result
        ``.X`` and ``.F``: the first front of the final population; ``.history``: one
        :class:`Generation` per generation; and the final population.

    Raises
    ------
    ValueError
        For bad arguments (naming the parameter, its value and what is allowed) and when
        ``fun`` or ``constraints`` return the wrong shape or non-finite values (naming the rows).

    Examples
    --------
    >>> from suspension.zdt import ZDT1
    >>> problem = ZDT1()
    >>> result = nsga2(problem, problem.bounds, pop_size=40, generations=20, seed=1)
    >>> result.F.shape[1], len(result.history), result.n_evaluations
    (2, 20, 800)
    """
    pop_size, generations, seed = check_run(fun, constraints, callback, pop_size, generations, seed)
    bounds = _check_bounds(bounds)
    crossover = _choose("crossover", crossover, CROSSOVERS)
    mutation = _choose("mutation", mutation, MUTATIONS)
    settings = dict(
        crossover=crossover,
        mutation=mutation,
        crossover_probability=_probability("crossover_probability", crossover_probability),
        eta_c=_distribution_index("eta_c", eta_c),
        sbx_variable_probability=_probability("sbx_variable_probability", sbx_variable_probability),
        sbx_exchange_probability=_probability("sbx_exchange_probability", sbx_exchange_probability),
        mutation_probability=_probability("mutation_probability", mutation_probability),
        mutation_variable_probability=(
            None
            if mutation_variable_probability is None
            else _probability("mutation_variable_probability", mutation_variable_probability)
        ),
        eta_m=_distribution_index("eta_m", eta_m),
    )

    rng = np.random.default_rng(seed)
    history = []
    if resume_from is None:
        lower, upper = bounds[:, 0], bounds[:, 1]
        X = lower + rng.random((pop_size, bounds.shape[0])) * (upper - lower)
        F = _evaluate(fun, X, "fun", None)
        n_obj = F.shape[1]
        V, n_con = _total_violation(constraints, X, None)
        n_evaluations = pop_size
        survivors, rank, crowding = _survive_ranked(F, _constrained_rank(F, V), pop_size)
        X, F, V = X[survivors], F[survivors], V[survivors]
        number = 1
    else:
        X, F, V, rank, crowding, number, n_evaluations, n_con = _restore(
            resume_from, rng, bounds, pop_size, constraints
        )
        n_obj = F.shape[1]
    while True:
        if number > (resume_from.number if resume_from is not None else 0):
            checkpoint = Checkpoint(
                number,
                n_evaluations,
                _frozen(X),
                _frozen(F),
                _frozen(V),
                rng.bit_generator.state,
                algorithm="nsga2",
                state={"rank": _frozen(rank), "crowding": _frozen(crowding)},
            )
            record = _record(number, n_evaluations, X, F, V, rank, checkpoint)
            history.append(record)
        else:  # just resumed: this generation was recorded by the interrupted run
            record = None
        if (record is not None and callback is not None and callback(record)) or (
            number >= generations
        ):
            break
        offspring = make_offspring(X, rank, crowding, bounds, pop_size, rng, **settings)
        F_offspring = _evaluate(fun, offspring, "fun", n_obj)
        V_offspring, _ = _total_violation(constraints, offspring, n_con)
        n_evaluations += offspring.shape[0]
        X = np.concatenate([X, offspring])
        F = np.concatenate([F, F_offspring])
        V = np.concatenate([V, V_offspring])
        survivors, rank, crowding = _survive_ranked(F, _constrained_rank(F, V), pop_size)
        X, F, V = X[survivors], F[survivors], V[survivors]
        number += 1

    first = rank == 0
    return NSGA2Result(
        X=_readonly(X[first]),
        F=_readonly(F[first]),
        violation=_readonly(V[first]),
        population_X=_readonly(X),
        population_F=_readonly(F),
        population_violation=_readonly(V),
        rank=_readonly(rank),
        crowding=_readonly(crowding),
        history=tuple(history),
        n_evaluations=n_evaluations,
        seed=seed,
    )


_total_violation = total_violation


def _record(number, n_evaluations, X, F, V, rank, checkpoint=None) -> Generation:
    first = rank == 0
    return Generation(
        number=number,
        n_evaluations=n_evaluations,
        X=_frozen(X[first]),
        F=_frozen(F[first]),
        violation=_frozen(V[first]),
        checkpoint=checkpoint,
    )


def _restore(checkpoint: Checkpoint, rng, bounds, pop_size, constraints):
    """Population, ranks, crowding and generator state of a checkpoint, checked."""
    if not isinstance(checkpoint, Checkpoint):
        raise ValueError(f"resume_from must be a Checkpoint, got {type(checkpoint).__name__}")
    if checkpoint.algorithm != "nsga2" or not {"rank", "crowding"} <= set(checkpoint.state):
        raise ValueError(
            f"resume_from is a checkpoint of {checkpoint.algorithm!r}, not of NSGA-II with its "
            "ranks and crowding distances"
        )
    rank, crowding = checkpoint.state["rank"], checkpoint.state["crowding"]
    if np.any(np.asarray(rank) < 0) or np.any(np.asarray(crowding) < 0):
        raise ValueError("resume_from: the checkpoint's ranks or crowding distances are negative")
    X = np.array(checkpoint.X, dtype=float)
    F = np.array(checkpoint.F, dtype=float)
    if X.shape != (pop_size, bounds.shape[0]) or F.shape[0] != pop_size:
        raise ValueError(
            f"resume_from holds a population of shape {X.shape}; this run needs "
            f"({pop_size}, {bounds.shape[0]}): use the settings of the interrupted run"
        )
    rng.bit_generator.state = checkpoint.rng_state
    n_con = None
    if constraints is not None:
        n_con = _evaluate(constraints, X[:1], "constraints", None).shape[1]
    return (
        X,
        F,
        np.array(checkpoint.violation, dtype=float),
        np.array(rank, dtype=int),
        np.array(crowding, dtype=float),
        checkpoint.number,
        checkpoint.n_evaluations,
        n_con,
    )


NSGA2 = Optimizer(
    name="nsga2",
    label="NSGA-II",
    run=nsga2,
    options=(
        Option("crossover", CROSSOVERS, "sbx", "NSGA-II's crossover operator"),
        Option("mutation", MUTATIONS, "polynomial", "NSGA-II's mutation operator"),
    ),
)
"""NSGA-II as an optimizer entry (:data:`suspension.registry.OPTIMIZERS`, ``"nsga2"``)."""
