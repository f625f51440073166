"""NSGA-II from the inside: dominance, sorting, crowding, operators, survival and indicators.

The fast elitist non-dominated sorting genetic algorithm of Deb, Pratap, Agarwal & Meyarivan,
*A fast and elitist multiobjective genetic algorithm: NSGA-II*, IEEE Transactions on
Evolutionary Computation 6(2), 182-197, 2002 ("Deb 2002" below), written as small pure
functions on numpy arrays so that each step can be shown, tested and replaced on its own.
One file per step, in the order of Chapter 6; every name is also importable from here:

1. ``dominance.py`` -- :func:`dominates`, :func:`domination_matrix`: Pareto dominance (every
   objective minimized); :func:`constraint_domination_matrix`: Deb's constraint-domination
   (feasible first, then the smaller total violation, then Pareto dominance).
2. ``sorting.py`` -- :func:`fast_non_dominated_sort`: the fronts ``F1, F2, ...`` with Deb's
   counters ``n_i`` (how many designs dominate ``i``) and sets ``S_i`` (the designs ``i``
   dominates): the teaching version, O(N^2) time and memory. ``fast_sort.py`` --
   :func:`non_dominated_rank` gives the same ranks in O(N log N) (2 and 3 objectives) and O(N)
   memory; :func:`nsga2` uses it.
3. ``crowding.py`` -- :func:`crowding_distance`: how isolated each design is on its front.
4. ``selection.py`` -- :func:`binary_tournament`: choose parents by (rank, crowding distance).
5. ``crossover.py`` -- :func:`cross_one_point` (the operator of Florea & Cofaru 2017) or
   :func:`cross_sbx` (simulated binary crossover, bounded, as in Deb's C code);
   ``mutation.py`` -- :func:`mutate_random_reset` (Florea & Cofaru 2017) or
   :func:`mutate_polynomial` (bounded polynomial mutation of Deb's C code).
   :func:`cross` and :func:`mutate` choose one by name; ``offspring.py`` --
   :func:`make_offspring` does a whole generation's tournament, crossover and mutation.
6. ``duplicates.py`` -- :func:`new_unique_rows`: drop offspring identical to a design already
   present.
7. ``survival.py`` -- :func:`elitist_survival`: (mu + lambda) survival, best fronts first,
   crowding on the last.
8. ``algorithm.py`` -- :func:`nsga2`: the loop that strings them together, its result
   :class:`NSGA2Result` and its optimizer entry :data:`NSGA2`.

``indicators.py`` -- :func:`hypervolume` and :func:`igd` measure how good a front is.
``_checks.py`` holds the input checks they share.

The randomized operators take a :class:`numpy.random.Generator` and draw every random number
they need up front, with fixed shapes, so a run is reproducible bit for bit from its seed. Each
of them is a thin layer over a deterministic formula that takes the random numbers as arguments
(:func:`sbx_children`, :func:`polynomial_perturbation`, :func:`reset_variable`,
:func:`tournament`), which is what the tests exercise with hand-picked numbers.

Objectives and constraints carry the units of the problem; the design variables those of
``bounds``. Nothing here knows about suspensions.

The module-level settings (``RANK_MATRIX_MAX``, ``SBX_EPS``, ...) are read by the file that
defines them: to change one, set it there (``multiobjective.fast_sort.RANK_MATRIX_MAX``), not
here.
"""

# This file re-exports the names of its modules, private ones too (other modules and the tests
# import them from here): none of its imports is unused.
# ruff: noqa: F401

from __future__ import annotations

from suspension.multiobjective._checks import (
    _bounds_columns,
    _choose,
    _distribution_index,
    _list,
    _names,
    _objective_matrix,
    _probability,
    _violation_vector,
)
from suspension.multiobjective.algorithm import (
    NSGA2,
    NSGA2Result,
    _check_bounds,
    _evaluate,
    _frozen,
    _readonly,
    _record,
    _restore,
    _total_violation,
    nsga2,
)
from suspension.multiobjective.crossover import (
    CROSSOVERS,
    SBX_EPS,
    cross,
    cross_one_point,
    cross_sbx,
    one_point_crossover,
    sbx_children,
    sbx_spread_factor,
)
from suspension.multiobjective.crowding import (
    _crowding_by_front,
    _crowding_distance,
    _crowding_of_distinct_points,
    _first_copies,
    _first_copies_by_front,
    _orders_by_front,
    crowding_distance,
)
from suspension.multiobjective.dominance import (
    _constraint_domination_matrix,
    _domination_matrix,
    constrained_dominates,
    constraint_domination_matrix,
    constraint_violation,
    dominates,
    domination_matrix,
)
from suspension.multiobjective.duplicates import _row_keys, _rows_sharing_a_sum, new_unique_rows
from suspension.multiobjective.fast_sort import (
    RANK_BLOCK,
    RANK_MATRIX_MAX,
    _constrained_rank,
    _pareto_rank,
    _rank_sorted_2d,
    _rank_sorted_3d,
    _rank_sorted_blocked,
    _rank_sorted_small,
    non_dominated_rank,
)
from suspension.multiobjective.indicators import _hypervolume_2d, _hypervolume_3d, hypervolume, igd
from suspension.multiobjective.mutation import (
    MUTATIONS,
    mutate,
    mutate_polynomial,
    mutate_random_reset,
    polynomial_perturbation,
    reset_variable,
)
from suspension.multiobjective.offspring import MAX_DUPLICATE_RETRIES, make_offspring
from suspension.multiobjective.selection import binary_tournament, tournament
from suspension.multiobjective.sorting import _sort_fronts, fast_non_dominated_sort
from suspension.multiobjective.survival import _survive, _survive_ranked, elitist_survival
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

__all__ = [
    "Checkpoint",
    "dominates",
    "constrained_dominates",
    "constraint_violation",
    "domination_matrix",
    "constraint_domination_matrix",
    "fast_non_dominated_sort",
    "non_dominated_rank",
    "crowding_distance",
    "tournament",
    "binary_tournament",
    "cross_one_point",
    "one_point_crossover",
    "sbx_spread_factor",
    "sbx_children",
    "cross_sbx",
    "polynomial_perturbation",
    "mutate_polynomial",
    "reset_variable",
    "mutate_random_reset",
    "new_unique_rows",
    "cross",
    "mutate",
    "make_offspring",
    "elitist_survival",
    "hypervolume",
    "igd",
    "Generation",
    "NSGA2",
    "NSGA2Result",
    "nsga2",
    "CROSSOVERS",
    "MUTATIONS",
]
