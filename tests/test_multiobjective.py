"""Tests of suspension.multiobjective: NSGA-II's parts, the indicators and the whole loop.

Expected values come from hand computations (written out in the comments), brute-force
definitions, closed forms and an independent second method (cell counting, Monte Carlo).
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from suspension import multiobjective as mo
from suspension.multiobjective import (
    NSGA2Result,
    binary_tournament,
    constrained_dominates,
    constraint_domination_matrix,
    constraint_violation,
    cross,
    cross_one_point,
    cross_sbx,
    crowding_distance,
    dominates,
    domination_matrix,
    elitist_survival,
    fast_non_dominated_sort,
    hypervolume,
    igd,
    make_offspring,
    mutate,
    mutate_polynomial,
    mutate_random_reset,
    new_unique_rows,
    non_dominated_rank,
    nsga2,
    one_point_crossover,
    polynomial_perturbation,
    reset_variable,
    sbx_children,
    sbx_spread_factor,
    tournament,
)
from suspension.zdt import ZDT1, ZDT4

FAST = settings(max_examples=60, deadline=None)

# Objective sets with small integer values: many ties and duplicates, the hard cases.
integer_fronts = hnp.arrays(
    np.float64,
    st.tuples(st.integers(1, 12), st.integers(2, 3)),
    elements=st.integers(0, 4).map(float),
)

# A hand example used several times (two objectives, both minimized):
#
#   index  point   dominated by            front
#   0      (1, 5)  -                        1
#   1      (2, 3)  -                        1
#   2      (3, 1)  -                        1
#   3      (2, 4)  1                        2
#   4      (3, 3)  1, 2                     2   (3 and 4 trade off: 2 < 3 but 4 > 3)
#   5      (4, 4)  1, 2, 3, 4               3
#   6      (5, 5)  0, 1, 2, 3, 4, 5         4
HAND_F = np.array([[1, 5], [2, 3], [3, 1], [2, 4], [3, 3], [4, 4], [5, 5]], dtype=float)


# ---------------------------------------------------------------------------------------------
# Dominance
# ---------------------------------------------------------------------------------------------


def test_dominates_basic_cases():
    assert dominates([1, 2], [1, 3])  # equal in f1, better in f2
    assert dominates([0, 0, 0], [1, 1, 1])
    assert not dominates([1, 3], [1, 2])
    assert not dominates([1, 2], [1, 2])  # equal vectors: neither dominates
    assert not dominates([1, 3], [2, 2]) and not dominates([2, 2], [1, 3])  # trade-off


def test_dominates_rejects_mismatched_shapes():
    with pytest.raises(ValueError, match="same length"):
        dominates([1, 2], [1, 2, 3])


def test_constrained_dominates_follows_debs_three_rules():
    # Rule 1: feasible beats infeasible, whatever the objectives.
    assert constrained_dominates([9, 9], [0, 0], violation_a=0.0, violation_b=0.1)
    assert not constrained_dominates([0, 0], [9, 9], violation_a=0.1, violation_b=0.0)
    # Rule 2: both infeasible -> smaller violation wins.
    assert constrained_dominates([9, 9], [0, 0], violation_a=0.2, violation_b=0.5)
    assert not constrained_dominates([0, 0], [9, 9], violation_a=0.5, violation_b=0.5)
    # Rule 3: both feasible -> Pareto dominance.
    assert constrained_dominates([0, 0], [1, 1])
    assert not constrained_dominates([0, 2], [1, 1])


def test_constraint_violation_sums_positive_parts():
    G = np.array([[-1.0, 0.0], [0.5, -3.0], [0.25, 2.0]])
    np.testing.assert_array_equal(constraint_violation(G), [0.0, 0.5, 2.25])


@FAST
@given(integer_fronts)
def test_domination_matrix_matches_pairwise_definition(F):
    D = domination_matrix(F)
    n = len(F)
    expected = np.array([[dominates(F[i], F[j]) for j in range(n)] for i in range(n)])
    np.testing.assert_array_equal(D, expected)


@FAST
@given(integer_fronts, st.data())
def test_constraint_domination_matrix_matches_pairwise_definition(F, data):
    violation = np.array(
        data.draw(st.lists(st.sampled_from([0.0, 0.0, 1.0, 2.0]), min_size=len(F), max_size=len(F)))
    )
    D = constraint_domination_matrix(F, violation)
    n = len(F)
    expected = [
        [constrained_dominates(F[i], F[j], violation[i], violation[j]) for j in range(n)]
        for i in range(n)
    ]
    np.testing.assert_array_equal(D, expected)


# ---------------------------------------------------------------------------------------------
# Fast non-dominated sort
# ---------------------------------------------------------------------------------------------


def brute_force_fronts(F, violation=None):
    """Peel fronts by the definition: the designs no remaining design dominates. O(N^3)."""
    v = np.zeros(len(F)) if violation is None else violation
    remaining = list(range(len(F)))
    fronts = []
    while remaining:
        front = [
            i
            for i in remaining
            if not any(constrained_dominates(F[j], F[i], v[j], v[i]) for j in remaining)
        ]
        fronts.append(front)
        remaining = [i for i in remaining if i not in front]
    return fronts


def test_sort_hand_example():
    fronts, rank = fast_non_dominated_sort(HAND_F)
    assert [f.tolist() for f in fronts] == [[0, 1, 2], [3, 4], [5], [6]]
    np.testing.assert_array_equal(rank, [0, 0, 0, 1, 1, 2, 3])


def test_sort_with_constraints_puts_feasible_first():
    # Same points; make the best one, (2, 3), infeasible (violation 1) and (5, 5) feasible
    # while everything else has violation 0 too. Feasible set: all but index 1, sorted by
    # Pareto dominance: (1,5), (3,1), (2,4) are non-dominated without (2,3) [(2,4) was only
    # dominated by (2,3)]; then (3,3) [dominated by (3,1)]; then (4,4); then (5,5).
    # The infeasible design comes last.
    violation = np.array([0, 1.0, 0, 0, 0, 0, 0])
    fronts, rank = fast_non_dominated_sort(HAND_F, violation)
    assert [f.tolist() for f in fronts] == [[0, 2, 3], [4], [5], [6], [1]]
    # Two infeasible designs: the smaller violation is better whatever the objectives.
    fronts, _ = fast_non_dominated_sort([[0, 0], [9, 9]], violation=[2.0, 1.0])
    assert [f.tolist() for f in fronts] == [[1], [0]]


def test_sort_small_and_degenerate_sets():
    fronts, rank = fast_non_dominated_sort([[1.0, 2.0]])
    assert [f.tolist() for f in fronts] == [[0]] and rank.tolist() == [0]
    # Duplicates do not dominate each other: both on the first front.
    fronts, rank = fast_non_dominated_sort([[1.0, 2.0], [1.0, 2.0], [2.0, 3.0]])
    assert [f.tolist() for f in fronts] == [[0, 1], [2]]
    fronts, rank = fast_non_dominated_sort(np.zeros((0, 2)))
    assert fronts == [] and rank.shape == (0,)


@FAST
@given(integer_fronts)
def test_sort_matches_brute_force_definition(F):
    fronts, rank = fast_non_dominated_sort(F)
    assert [f.tolist() for f in fronts] == brute_force_fronts(F)
    for k, front in enumerate(fronts):
        assert np.all(rank[front] == k)


@FAST
@given(integer_fronts, st.data())
def test_constrained_sort_matches_brute_force_definition(F, data):
    violation = np.array(
        data.draw(st.lists(st.sampled_from([0.0, 0.5, 1.0]), min_size=len(F), max_size=len(F)))
    )
    fronts, _ = fast_non_dominated_sort(F, violation)
    assert [f.tolist() for f in fronts] == brute_force_fronts(F, violation)


def test_sort_rejects_bad_input():
    with pytest.raises(ValueError, match=r"F must be a 2-D array"):
        fast_non_dominated_sort([1.0, 2.0])
    with pytest.raises(ValueError, match=r"rows \[1\]"):
        fast_non_dominated_sort([[1.0, 2.0], [np.nan, 1.0]])
    with pytest.raises(ValueError, match=r"violation must be an array of shape \(2,\)"):
        fast_non_dominated_sort([[1.0, 2.0], [2.0, 1.0]], violation=[0.0])
    with pytest.raises(ValueError, match=r"violation must be finite and >= 0"):
        fast_non_dominated_sort([[1.0, 2.0], [2.0, 1.0]], violation=[0.0, -1.0])


# ---------------------------------------------------------------------------------------------
# Fast ranking (non_dominated_rank), compared with the paper's sort
# ---------------------------------------------------------------------------------------------

# Small integer values in 1 to 5 objectives: ties, duplicates, chains; every ranking rule.
integer_sets_any_m = hnp.arrays(
    np.float64,
    st.tuples(st.integers(0, 40), st.integers(1, 5)),
    elements=st.integers(0, 3).map(float),
)


def violation_levels(data, n):
    values = data.draw(st.lists(st.sampled_from([0.0, 0.0, 0.5, 1.0]), min_size=n, max_size=n))
    return np.array(values)


@FAST
@given(integer_sets_any_m, st.data())
def test_fast_rank_equals_paper_sort_on_tied_and_duplicated_points(F, data):
    # Both rules for 3 or more objectives: the matrix for small sets, and (limit 0) the sweeps.
    # The limit is read where it is defined, fast_sort.py: patching the package's copy does nothing.
    for limit in (mo.RANK_MATRIX_MAX, 0):
        with pytest.MonkeyPatch.context() as patch:
            patch.setattr(mo.fast_sort, "RANK_MATRIX_MAX", limit)
            np.testing.assert_array_equal(non_dominated_rank(F), fast_non_dominated_sort(F)[1])
            violation = violation_levels(data, len(F))
            np.testing.assert_array_equal(
                non_dominated_rank(F, violation), fast_non_dominated_sort(F, violation)[1]
            )


@pytest.mark.parametrize("n_obj", [3, 4, 6])
@pytest.mark.parametrize("n", [mo.RANK_MATRIX_MAX - 1, mo.RANK_MATRIX_MAX])
def test_small_set_ranking_equals_paper_sort_up_to_its_size_limit(n_obj, n):
    rng = np.random.default_rng(n_obj)
    F = np.round(rng.random((n, n_obj)), 1)  # many ties in every objective
    points = np.unique(F, axis=0)  # distinct, lexicographically sorted, as the rule needs
    np.testing.assert_array_equal(mo._rank_sorted_small(points), fast_non_dominated_sort(points)[1])
    F = rng.random((n, n_obj))
    np.testing.assert_array_equal(non_dominated_rank(F), fast_non_dominated_sort(F)[1])


@pytest.mark.parametrize("n_obj", [2, 3, 4, 5])
@pytest.mark.parametrize("seed", range(3))
def test_fast_rank_equals_paper_sort_on_random_points(n_obj, seed):
    rng = np.random.default_rng(seed)
    F = rng.random((700, n_obj))  # more than one block of 256 for 4 and 5 objectives
    F[::7] = F[1::7][: len(F[::7])]  # and some exact duplicates
    F[::11, 0] = -0.0 * F[::11, 0]  # -0.0 and 0.0 are the same value
    F[1::11, 0] = 0.0
    np.testing.assert_array_equal(non_dominated_rank(F), fast_non_dominated_sort(F)[1])
    violation = np.where(rng.random(700) < 0.3, rng.integers(1, 4, 700) / 4.0, 0.0)
    np.testing.assert_array_equal(
        non_dominated_rank(F, violation), fast_non_dominated_sort(F, violation)[1]
    )
    everything_infeasible = 1.0 + violation
    np.testing.assert_array_equal(
        non_dominated_rank(F, everything_infeasible),
        fast_non_dominated_sort(F, everything_infeasible)[1],
    )


@pytest.mark.parametrize("block", [1, 2, 7])
def test_blocked_ranking_independent_of_the_block_size(block):
    rng = np.random.default_rng(5)
    F = rng.integers(0, 4, (60, 4)).astype(float)
    points = np.unique(F, axis=0)  # distinct, lexicographically sorted, as the sweep needs
    np.testing.assert_array_equal(
        mo._rank_sorted_blocked(points, block=block), fast_non_dominated_sort(points)[1]
    )


@pytest.mark.parametrize("n_obj", [2, 3, 4])
def test_fast_rank_of_a_grid_is_the_sum_of_the_coordinates(n_obj):
    # On the integer grid {0..k-1}^M the point x is dominated exactly by the points below it,
    # and the longest chain down to the origin has sum(x) steps: rank = sum of coordinates.
    # Independent of any sort; 13 824 points for three objectives, shuffled.
    k = {2: 120, 3: 24, 4: 9}[n_obj]
    grid = np.stack(np.meshgrid(*[np.arange(k)] * n_obj, indexing="ij"), -1).reshape(-1, n_obj)
    grid = grid[np.random.default_rng(0).permutation(len(grid))].astype(float)
    np.testing.assert_array_equal(non_dominated_rank(grid), grid.sum(axis=1).astype(int))
    # A chain (each point dominates the next) and a front (no point dominates another).
    t = np.linspace(0.0, 1.0, 5000)
    chain = np.column_stack([t] * n_obj)
    np.testing.assert_array_equal(non_dominated_rank(chain), np.arange(5000))
    front = np.column_stack([t, 1.0 - t] + [np.full_like(t, 0.5)] * (n_obj - 2))
    np.testing.assert_array_equal(non_dominated_rank(front), np.zeros(5000, dtype=int))


def test_fast_rank_small_sets_and_bad_input():
    assert non_dominated_rank(np.zeros((0, 3))).shape == (0,)
    np.testing.assert_array_equal(non_dominated_rank(HAND_F), [0, 0, 0, 1, 1, 2, 3])
    np.testing.assert_array_equal(non_dominated_rank([[2.0], [1.0], [2.0], [3.0]]), [1, 0, 1, 2])
    with pytest.raises(ValueError, match=r"F must be a 2-D array"):
        non_dominated_rank([1.0, 2.0])
    with pytest.raises(ValueError, match=r"rows \[1\]"):
        non_dominated_rank([[1.0, 2.0], [np.inf, 1.0]])
    with pytest.raises(ValueError, match=r"violation must be finite and >= 0"):
        non_dominated_rank([[1.0, 2.0], [2.0, 1.0]], violation=[0.0, -1.0])


@FAST
@given(integer_sets_any_m, st.data())
def test_survival_of_all_fronts_at_once_equals_the_per_front_survival(F, data):
    # nsga2's survival (ranks from the fast sort, crowding of all fronts at once) must choose
    # the same designs in the same order, with the same ranks and crowding bit for bit, as the
    # teaching version elitist_survival (paper's sort, one front after another).
    violation = violation_levels(data, len(F)) if data.draw(st.booleans()) else None
    n_survivors = data.draw(st.integers(0, len(F)))
    expected = elitist_survival(F, n_survivors, violation)
    rank = non_dominated_rank(F, violation)
    got = mo._survive_ranked(F, rank, n_survivors)
    for got_part, expected_part in zip(got, expected, strict=True):
        np.testing.assert_array_equal(got_part, expected_part)


@pytest.mark.parametrize("n_obj", [2, 3])
def test_crowding_of_all_fronts_at_once_equals_front_by_front(n_obj):
    rng = np.random.default_rng(n_obj)
    F = np.round(rng.random((400, n_obj)), 2)  # ties and duplicates
    F[5] = F[6]
    fronts, rank = fast_non_dominated_sort(F)
    expected = np.zeros(len(F))
    for front in fronts:
        expected[front] = crowding_distance(F[front])
    np.testing.assert_array_equal(mo._crowding_by_front(F, rank), expected)


def test_new_unique_rows_with_equal_sums_and_many_copies():
    rng = np.random.default_rng(3)
    pool = rng.integers(0, 3, (12, 4)).astype(float)  # few distinct rows, many equal sums
    existing, candidates = pool[rng.integers(0, 12, 30)], pool[rng.integers(0, 12, 40)]
    rows = np.vstack([existing, candidates])
    first_copy = [
        not any(np.array_equal(rows[j], rows[i]) for j in range(i)) for i in range(len(rows))
    ]
    np.testing.assert_array_equal(new_unique_rows(candidates, existing), first_copy[30:])
    swapped = np.array([[1.0, 2.0], [2.0, 1.0], [1.0, 2.0]])  # equal sums, two distinct rows
    np.testing.assert_array_equal(new_unique_rows(swapped), [True, True, False])


# ---------------------------------------------------------------------------------------------
# Crowding distance
# ---------------------------------------------------------------------------------------------


def test_crowding_hand_example():
    # Front (0,5), (1,3), (3,1), (6,0); ranges: f1 6 - 0 = 6, f2 5 - 0 = 5.
    # f1 order 0, 1, 3, 6:  (1,3) gets (3 - 0)/6 = 1/2;   (3,1) gets (6 - 1)/6 = 5/6.
    # f2 order 0, 1, 3, 5:  (3,1) gets (3 - 0)/5 = 3/5;   (1,3) gets (5 - 1)/5 = 4/5.
    # Sums: (1,3): 1/2 + 4/5 = 1.3;  (3,1): 5/6 + 3/5 = 43/30.  Ends: inf.
    F = [[0, 5], [1, 3], [3, 1], [6, 0]]
    np.testing.assert_allclose(crowding_distance(F), [np.inf, 1.3, 43 / 30, np.inf])


def test_crowding_three_objectives_hand_example():
    # Points a=(0,0,4), b=(1,1,2), c=(2,3,1), d=(4,4,0); ranges 4, 4, 4.
    # f1 order a, b, c, d: b gets (2-0)/4 = 0.5, c gets (4-1)/4 = 0.75.
    # f2 order a, b, c, d: b gets (3-0)/4 = 0.75, c gets (4-1)/4 = 0.75.
    # f3 order d, c, b, a: c gets (2-0)/4 = 0.5,  b gets (4-1)/4 = 0.75.
    # Sums: b = 0.5 + 0.75 + 0.75 = 2.0, c = 0.75 + 0.75 + 0.5 = 2.0; a, d are ends: inf.
    F = [[0, 0, 4], [1, 1, 2], [2, 3, 1], [4, 4, 0]]
    np.testing.assert_allclose(crowding_distance(F), [np.inf, 2.0, 2.0, np.inf])


def test_crowding_fronts_of_one_and_two_points_are_infinite():
    np.testing.assert_array_equal(crowding_distance([[1.0, 2.0]]), [np.inf])
    np.testing.assert_array_equal(crowding_distance([[1.0, 2.0], [2.0, 1.0]]), [np.inf, np.inf])
    assert crowding_distance(np.zeros((0, 2))).shape == (0,)


def test_crowding_duplicates_first_copy_counts_others_zero():
    # Without the copy the front is (0,5), (1,3), (6,0): the middle one gets
    # (6 - 0)/6 + (5 - 0)/5 = 2. Its copy (index 2) gets 0.
    F = [[0, 5], [1, 3], [1, 3], [6, 0]]
    np.testing.assert_allclose(crowding_distance(F), [np.inf, 2.0, 0.0, np.inf])
    # Three copies of one point: one distinct point -> inf for the first, 0 for the others.
    np.testing.assert_array_equal(crowding_distance([[1, 1]] * 3), [np.inf, 0.0, 0.0])
    # Two distinct points, one of them twice.
    np.testing.assert_array_equal(
        crowding_distance([[1, 1], [0, 2], [1, 1]]), [np.inf, np.inf, 0.0]
    )


def test_crowding_flat_objective_contributes_nothing():
    # f2 is 2 everywhere: only f1 counts (range 3): middle (3 - 0)/3 = 1, ends inf.
    np.testing.assert_allclose(crowding_distance([[0, 2], [1, 2], [3, 2]]), [np.inf, 1.0, np.inf])


def test_crowding_ties_broken_by_row_order_like_deb():
    # (0,2), (0,1), (1,0): f1 has a tie at the minimum 0. Stable sort by f1: rows 0, 1, 2;
    # so row 0 is the f1-end (inf), row 1 gets (1 - 0)/1 = 1 from f1. By f2 (range 2): rows
    # 2, 1, 0 -> row 1 gets (2 - 0)/2 = 1 from f2. Total for row 1: 2; rows 0 and 2 are ends.
    np.testing.assert_allclose(crowding_distance([[0, 2], [0, 1], [1, 0]]), [np.inf, 2.0, np.inf])


@FAST
@given(integer_fronts)
def test_crowding_never_nan_and_nonnegative(F):
    distance = crowding_distance(F)
    assert not np.any(np.isnan(distance))
    assert np.all(distance >= 0.0)


@FAST
@given(
    hnp.arrays(
        np.float64,
        st.tuples(st.integers(3, 15), st.integers(2, 3)),
        elements=st.integers(-1000, 1000).map(lambda k: k / 7),
        unique=True,
    ),
    st.randoms(use_true_random=False),
)
def test_crowding_is_scale_free_and_follows_row_order(F, random):
    # All values distinct: no ties, so a permutation of the rows permutes the distances, and
    # scaling or shifting an objective changes nothing (gaps are divided by the range).
    distance = crowding_distance(F)
    order = list(range(len(F)))
    random.shuffle(order)
    np.testing.assert_allclose(crowding_distance(F[order]), distance[order])
    scale = np.array([3.0, 0.5, 7.0])[: F.shape[1]]
    np.testing.assert_allclose(crowding_distance(F * scale + 1.0), distance, rtol=1e-9)


# ---------------------------------------------------------------------------------------------
# Tournament
# ---------------------------------------------------------------------------------------------


def test_tournament_rank_then_crowding_then_coin():
    rank = np.array([0, 1, 0, 0, 0])
    crowding = np.array([1.0, 5.0, 2.0, np.inf, np.inf])
    competitors = np.array([[0, 1], [1, 0], [0, 2], [3, 4], [3, 4]])
    coin = np.array([0.9, 0.9, 0.1, 0.2, 0.7])
    # 0 vs 1: rank 0 < 1 -> 0;   1 vs 0: -> 0;   0 vs 2: same rank, crowding 1 < 2 -> 2;
    # 3 vs 4: complete tie -> coin 0.2 < 0.5 -> 3;   again with coin 0.7 -> 4.
    np.testing.assert_array_equal(tournament(rank, crowding, competitors, coin), [0, 0, 2, 3, 4])


def test_binary_tournament_every_design_plays_twice_and_best_wins_both():
    rng = np.random.default_rng(3)
    rank = np.array([1, 1, 0, 1, 2, 2, 1, 1])  # design 2 is the unique best
    crowding = np.ones(8)
    winners = binary_tournament(rank, crowding, n_winners=8, rng=rng)
    assert winners.shape == (8,)
    assert np.sum(winners == 2) == 2  # two permutations: design 2 plays (and wins) twice
    # A design of rank 2 wins only against the other rank-2 design. The pool is rebuilt from
    # the same seed: binary_tournament draws its two permutations first.
    pool_rng = np.random.default_rng(3)
    pool = np.concatenate([pool_rng.permutation(8), pool_rng.permutation(8)]).reshape(8, 2)
    for (a, b), w in zip(pool, winners, strict=True):
        if w in (4, 5):
            assert {a, b} == {4, 5}


# ---------------------------------------------------------------------------------------------
# Crossover
# ---------------------------------------------------------------------------------------------


def test_cross_one_point_swaps_tails():
    a = np.array([[1.0, 2.0, 3.0, 4.0]])
    b = np.array([[5.0, 6.0, 7.0, 8.0]])
    child_a, child_b = cross_one_point(a, b, np.array([2]))
    np.testing.assert_array_equal(child_a, [[1, 2, 7, 8]])
    np.testing.assert_array_equal(child_b, [[5, 6, 3, 4]])
    child_a, child_b = cross_one_point(a, b, np.array([4]))  # cut at the end: copies
    np.testing.assert_array_equal(child_a, a)
    np.testing.assert_array_equal(child_b, b)


def test_one_point_crossover_mixes_both_parents_and_keeps_values():
    rng = np.random.default_rng(0)
    a = np.zeros((200, 5))
    b = np.ones((200, 5))
    child_a, child_b = one_point_crossover(a, b, rng, probability=1.0)
    np.testing.assert_array_equal(child_a + child_b, a + b)  # every value from one parent
    # The cut is in 1..4: child a starts with a's value, ends with b's.
    assert np.all(child_a[:, 0] == 0.0) and np.all(child_a[:, -1] == 1.0)
    # Each tail start is a non-increasing-then-jump pattern 0..0 1..1.
    assert np.all(np.diff(child_a, axis=1) >= 0.0)
    cuts = 5 - child_a.sum(axis=1)
    assert set(cuts.astype(int)) == {1, 2, 3, 4}
    same_a, same_b = one_point_crossover(a, b, rng, probability=0.0)
    np.testing.assert_array_equal(same_a, a)
    np.testing.assert_array_equal(same_b, b)


def test_sbx_spread_factor_hand_values():
    # eta = 1, beta = 3: alpha = 2 - 3**-2 = 17/9, 1/alpha = 9/17 = 0.529...
    # u = 0.25 <= 9/17:  beta_q = (0.25 * 17/9)**(1/2) = sqrt(17)/6
    # u = 0.9  >  9/17:  beta_q = (1 / (2 - 0.9 * 17/9))**(1/2) = (1/0.3)**(1/2)
    np.testing.assert_allclose(
        sbx_spread_factor(np.array([3.0, 3.0]), 1.0, np.array([0.25, 0.9])),
        [math.sqrt(17) / 6, math.sqrt(1 / 0.3)],
    )
    # Far from the bounds (beta -> inf, alpha -> 2): u = 0.5 gives beta_q = 1 (children = parents).
    np.testing.assert_allclose(sbx_spread_factor(np.array([1e12]), 15.0, np.array([0.5])), [1.0])


def test_sbx_children_hand_values():
    # y1 = 0.4, y2 = 0.6 in [0, 1], eta = 1: half gap 0.1; beta = 1 + 0.4/0.1 = 5 on both
    # sides; alpha = 2 - 5**-2 = 1.96; u = 0.25 <= 1/1.96 -> beta_q = sqrt(0.25 * 1.96) = 0.7;
    # children 0.5 -/+ 0.7 * 0.1 = 0.43 and 0.57.
    c1, c2 = sbx_children(np.array([0.4]), np.array([0.6]), 0.0, 1.0, 1.0, np.array([0.25]))
    np.testing.assert_allclose([c1[0], c2[0]], [0.43, 0.57])


def test_sbx_children_reach_the_bound_as_u_goes_to_one():
    # u -> 1: u alpha -> alpha, 2 - alpha = beta**-(eta+1), so beta_q -> beta and
    # c1 -> mean - beta * half_gap = y1 - (y1 - lower) = lower (and c2 -> upper).
    c1, c2 = sbx_children(np.array([0.3]), np.array([0.5]), 0.0, 1.0, 1.0, np.array([1.0 - 1e-15]))
    np.testing.assert_allclose([c1[0], c2[0]], [0.0, 1.0], atol=1e-6)


def test_sbx_half_of_children_lie_between_the_parents():
    # Far from the bounds, P(beta_q <= 1) = P(u <= 0.5) = 1/2: half of the children fall
    # between their parents (the contracting half of the SBX density).
    rng = np.random.default_rng(1)
    n = 20_000
    a = np.full((n, 1), -0.01)
    b = np.full((n, 1), 0.01)
    child_a, child_b = cross_sbx(
        a, b, -1e3, 1e3, rng, eta=15.0, probability=1.0, variable_probability=1.0
    )
    inside = np.abs(child_a) <= 0.01
    assert abs(inside.mean() - 0.5) < 0.02
    np.testing.assert_allclose(child_a + child_b, 0.0, atol=1e-12)  # symmetric about the mean


def test_cross_sbx_probabilities_zero_copy_the_parents():
    rng = np.random.default_rng(2)
    a, b = rng.random((10, 4)), rng.random((10, 4))
    for options in ({"probability": 0.0}, {"variable_probability": 0.0}):
        child_a, child_b = cross_sbx(a, b, 0.0, 1.0, rng, **options)
        np.testing.assert_array_equal(child_a, a)
        np.testing.assert_array_equal(child_b, b)
    # No exchange: child a always takes the lower child c1 of every crossed variable.
    child_a, child_b = cross_sbx(
        a, b, 0.0, 1.0, rng, probability=1.0, variable_probability=1.0, exchange_probability=0.0
    )
    assert np.all(child_a <= child_b)


bounded_problem = st.integers(1, 6).flatmap(
    lambda n_var: st.tuples(
        hnp.arrays(np.float64, n_var, elements=st.floats(-100, 100)),
        hnp.arrays(np.float64, n_var, elements=st.floats(1e-6, 50)),
        hnp.arrays(np.float64, (2, 5, n_var), elements=st.floats(0, 1)),
    )
)


@FAST
@given(bounded_problem, st.floats(0, 100), st.integers(0, 2**32 - 1))
def test_variation_operators_never_leave_bounds(problem, eta, seed):
    lower, width, unit = problem
    upper = lower + width
    a, b = lower + unit[0] * width, lower + unit[1] * width
    a, b = np.clip(a, lower, upper), np.clip(b, lower, upper)
    rng = np.random.default_rng(seed)
    children = [
        *cross_sbx(a, b, lower, upper, rng, eta=eta, probability=1.0, variable_probability=1.0),
        *one_point_crossover(a, b, rng, probability=1.0),
        mutate_polynomial(a, lower, upper, rng, eta=eta, variable_probability=1.0),
        mutate_random_reset(a, lower, upper, rng),
    ]
    for child in children:
        assert child.shape == a.shape
        assert np.all(np.isfinite(child))
        assert np.all(child >= lower) and np.all(child <= upper)


# ---------------------------------------------------------------------------------------------
# Mutation
# ---------------------------------------------------------------------------------------------


def test_polynomial_perturbation_hand_values_and_limits():
    # x = 0.5 in [0, 1], eta = 1, u = 0.25: d1 = 0.5, p = 1/2,
    # dq = (2*0.25 + 0.5 * 0.5**2)**(1/2) - 1 = sqrt(0.625) - 1; x_new = 0.5 + dq.
    x_new = polynomial_perturbation(np.array(0.5), 0.0, 1.0, 1.0, np.array(0.25))
    np.testing.assert_allclose(x_new, math.sqrt(0.625) - 0.5)
    # u = 0.5 leaves x alone; u -> 0 sends it to the lower bound, u -> 1 to the upper one.
    x = np.array([0.2, 0.2, 0.2])
    u = np.array([0.5, 0.0, 1.0 - 1e-16])
    np.testing.assert_allclose(
        polynomial_perturbation(x, 0.0, 1.0, 1.0, u), [0.2, 0.0, 1.0], atol=1e-12
    )


def test_mutate_polynomial_changes_about_one_variable_per_design():
    rng = np.random.default_rng(5)
    X = np.full((2000, 10), 0.5)
    Y = mutate_polynomial(X, 0.0, 1.0, rng)
    assert np.all(X == 0.5)  # input untouched
    assert abs(np.mean(np.sum(Y != X, axis=1)) - 1.0) < 0.1  # 1/n_var per variable
    np.testing.assert_array_equal(mutate_polynomial(X, 0.0, 1.0, rng, probability=0.0), X)


def test_reset_variable_and_random_reset():
    X = np.zeros((3, 2))
    Y = reset_variable(
        X,
        [0.0, 10.0],
        [1.0, 20.0],
        np.array([True, False, True]),
        np.array([1, 0, 0]),
        np.array([0.5, 0.9, 0.25]),
    )
    # Row 0: variable 1 -> 10 + 0.5 * 10 = 15;  row 1 untouched;  row 2: variable 0 -> 0.25.
    np.testing.assert_array_equal(Y, [[0.0, 15.0], [0.0, 0.0], [0.25, 0.0]])
    rng = np.random.default_rng(0)
    X = np.full((500, 4), 0.5)
    Y = mutate_random_reset(X, 0.0, 1.0, rng)
    np.testing.assert_array_equal(np.sum(Y != X, axis=1), 1)  # exactly one variable each


# ---------------------------------------------------------------------------------------------
# Duplicates and survival
# ---------------------------------------------------------------------------------------------


def test_new_unique_rows():
    existing = np.array([[0.0, 1.0], [2.0, 3.0]])
    candidates = np.array([[2.0, 3.0], [4.0, 5.0], [4.0, 5.0], [-0.0, 1.0], [6.0, 7.0]])
    # Row 0 is in existing; row 2 repeats row 1; row 3 equals existing row 0 (-0.0 == 0.0).
    np.testing.assert_array_equal(
        new_unique_rows(candidates, existing), [False, True, False, False, True]
    )
    np.testing.assert_array_equal(new_unique_rows(candidates), [True, True, False, True, True])


def test_elitist_survival_whole_fronts_then_crowding():
    # HAND_F: fronts {0,1,2}, {3,4}, {5}, {6}. Five survivors: the whole first two fronts.
    survivors, rank, crowding = elitist_survival(HAND_F, 5)
    assert survivors.tolist() == [0, 1, 2, 3, 4]
    np.testing.assert_array_equal(rank, [0, 0, 0, 1, 1])
    # First front (1,5), (2,3), (3,1): ranges 2 and 4; (2,3) gets (3-1)/2 + (5-1)/4 = 2.
    np.testing.assert_allclose(crowding, [np.inf, 2.0, np.inf, np.inf, np.inf])
    # Four survivors: front 2 is cut; both its designs have inf: the tie goes to the first.
    assert elitist_survival(HAND_F, 4)[0].tolist() == [0, 1, 2, 3]
    # A front of four needing three: the most crowded (index 1, distance 1.3) is dropped.
    survivors, _, _ = elitist_survival([[0, 5], [1, 3], [3, 1], [6, 0]], 3)
    assert sorted(survivors.tolist()) == [0, 2, 3]


def test_elitist_survival_rejects_too_many_survivors():
    with pytest.raises(ValueError, match="n_survivors must be at most the number of designs 7"):
        elitist_survival(HAND_F, 8)


def test_wrappers_dispatch_by_name_and_reject_unknown_names():
    bounds = np.tile([0.0, 1.0], (3, 1))
    a, b = np.zeros((4, 3)), np.ones((4, 3))
    # Same generator state -> the wrapper gives exactly what the operator gives.
    direct = cross_sbx(a, b, bounds[:, 0], bounds[:, 1], np.random.default_rng(0))
    wrapped = cross(a, b, bounds, np.random.default_rng(0), "sbx")
    np.testing.assert_array_equal(direct, wrapped)
    direct = mutate_random_reset(a, bounds[:, 0], bounds[:, 1], np.random.default_rng(0))
    np.testing.assert_array_equal(
        direct, mutate(a, bounds, np.random.default_rng(0), "random_reset")
    )
    with pytest.raises(ValueError, match="method must be one of 'sbx', 'one_point'; got 'x'"):
        cross(a, b, bounds, np.random.default_rng(0), "x")
    with pytest.raises(ValueError, match="method must be one of 'polynomial', 'random_reset'"):
        mutate(a, bounds, np.random.default_rng(0), "x")


def test_make_offspring_gives_new_designs_inside_the_bounds():
    rng = np.random.default_rng(4)
    bounds = np.array([[0.0, 1.0], [-5.0, 5.0]])
    X = np.array([[0.0, -5.0], [1.0, 5.0], [0.5, 0.0], [0.25, 2.5]])
    rank, crowding = np.zeros(4, dtype=int), np.full(4, np.inf)
    for crossover in ("sbx", "one_point"):
        children = make_offspring(X, rank, crowding, bounds, 7, rng, crossover=crossover)
        assert children.shape == (7, 2)
        assert np.all(children >= bounds[:, 0]) and np.all(children <= bounds[:, 1])
        assert new_unique_rows(children, X).all()  # no copy of a parent, no two alike


# ---------------------------------------------------------------------------------------------
# Hypervolume and IGD
# ---------------------------------------------------------------------------------------------


def test_hypervolume_single_point_and_staircase():
    assert hypervolume([[1.0, 2.0]], [3.0, 3.0]) == pytest.approx(2.0 * 1.0)
    # Staircase (1,3), (2,2), (3,1) up to (4,4): strips of width 1 and heights 1, 2, 3 -> 6.
    assert hypervolume([[1, 3], [2, 2], [3, 1]], [4, 4]) == pytest.approx(6.0)
    # Dominated points, duplicates and points beyond the reference change nothing.
    more = [[1, 3], [2, 2], [3, 1], [2, 2], [3, 3], [5, 0], [0, 4], [2, 4]]
    assert hypervolume(more, [4, 4]) == pytest.approx(6.0)
    assert hypervolume(np.zeros((0, 2)), [1, 1]) == 0.0
    assert hypervolume([[2.0, 0.0]], [1.0, 1.0]) == 0.0


@pytest.mark.parametrize("n", [2, 5, 100])
def test_hypervolume_points_on_a_line(n):
    # Points (i/n, 1 - i/n), i = 0..n, up to (1, 1): the two ends touch the reference (no
    # volume); strip i = 1..n-1 has width 1/n and height i/n: sum = (n - 1) / (2 n).
    i = np.arange(n + 1)
    F = np.column_stack([i / n, 1 - i / n])
    assert hypervolume(F, [1.0, 1.0]) == pytest.approx((n - 1) / (2 * n))


def test_hypervolume_three_dimensional_boxes():
    assert hypervolume([[1.0, 1.0, 1.0]], [2.0, 3.0, 4.0]) == pytest.approx(1 * 2 * 3)
    # (0,0,1) and (0,1,0) up to (2,2,2): boxes 2*2*1 = 4 and 2*1*2 = 4 overlapping in
    # [0,2] x [1,2] x [1,2] = 2 -> 4 + 4 - 2 = 6.
    assert hypervolume([[0, 0, 1], [0, 1, 0]], [2, 2, 2]) == pytest.approx(6.0)
    # Unit corners (1,0,0), (0,1,0), (0,0,1) up to (2,2,2): each box 1*2*2 = 4, each pair
    # overlaps in 1*1*2 = 2, all three in 1 -> 3*4 - 3*2 + 1 = 7 (inclusion-exclusion).
    assert hypervolume(np.eye(3)[::-1], [2, 2, 2]) == pytest.approx(7.0)


def cell_count_volume(F, ref):
    """Exact volume for integer points: count the unit cells some point dominates."""
    axes = [np.arange(0, r) for r in ref]
    cells = np.array(list(itertools.product(*axes)), dtype=float)
    covered = np.any(np.all(F[None, :, :] <= cells[:, None, :], axis=2), axis=1)
    return float(covered.sum())


@FAST
@given(
    hnp.arrays(
        np.float64,
        st.tuples(st.integers(0, 12), st.integers(2, 3)),
        elements=st.integers(0, 6).map(float),
    )
)
def test_hypervolume_matches_cell_counting(F):
    ref = [6] * F.shape[1]
    assert hypervolume(F, ref) == pytest.approx(cell_count_volume(F, ref), abs=1e-9)


def test_hypervolume_3d_matches_monte_carlo():
    rng = np.random.default_rng(7)
    F = rng.random((30, 3))
    F = F / np.linalg.norm(F, axis=1, keepdims=True)  # points on the unit sphere
    ref = np.array([1.1, 1.1, 1.1])
    samples = rng.random((400_000, 3)) * ref
    hit = np.zeros(len(samples), dtype=bool)
    for point in F:
        hit |= np.all(samples >= point, axis=1)
    estimate = hit.mean() * np.prod(ref)
    sigma = np.prod(ref) * math.sqrt(hit.mean() * (1 - hit.mean()) / len(samples))
    assert abs(hypervolume(F, ref) - estimate) < 4 * sigma


def test_hypervolume_rejects_bad_input():
    with pytest.raises(ValueError, match="2 or 3 objectives, got shape"):
        hypervolume(np.zeros((3, 4)), [1, 1, 1, 1])
    with pytest.raises(ValueError, match="2 or 3 objectives"):
        hypervolume([1.0, 2.0], [3.0, 3.0])
    with pytest.raises(ValueError, match=r"ref must be a finite point .* shape \(2,\)"):
        hypervolume([[1.0, 2.0]], [3.0, 3.0, 3.0])
    with pytest.raises(ValueError, match=r"NaN or -inf; rows \[0\]"):
        hypervolume([[np.nan, 2.0]], [3.0, 3.0])
    with pytest.raises(ValueError, match=r"NaN or -inf; rows \[1\]"):
        hypervolume([[1.0, 2.0], [-np.inf, 2.0]], [3.0, 3.0])
    assert hypervolume([[1.0, 2.0], [np.inf, 0.0]], [3.0, 3.0]) == pytest.approx(2.0)


def test_igd_hand_values():
    reference = np.column_stack([np.linspace(0, 1, 11), 1 - np.linspace(0, 1, 11)])
    assert igd(reference, reference) == 0.0
    # Shift the whole line by (d, d), perpendicular to it: each reference point's nearest
    # found point is its own shifted copy, at distance d * sqrt(2).
    assert igd(reference + 0.01, reference) == pytest.approx(0.01 * math.sqrt(2))
    # One found point (0, 0) against reference points (1, 0) and (0, 2): (1 + 2) / 2.
    assert igd([[0.0, 0.0]], [[1.0, 0.0], [0.0, 2.0]]) == pytest.approx(1.5)
    with pytest.raises(ValueError, match="same number of objectives"):
        igd([[0.0, 0.0]], [[1.0, 0.0, 0.0]])


# ---------------------------------------------------------------------------------------------
# nsga2
# ---------------------------------------------------------------------------------------------


def test_nsga2_converges_on_zdt1():
    problem = ZDT1()
    result = nsga2(problem, problem.bounds, pop_size=60, generations=100, seed=1)
    # Measured over seeds 0..29 with this budget: hypervolume 0.776..0.844 (median 0.823),
    # IGD 0.061 at worst; the best possible hypervolume is 1.21 - 1/3 = 0.877.
    assert hypervolume(result.F, [1.1, 1.1]) > 0.75
    assert igd(result.F, problem.pareto_front(200)) < 0.08
    assert len(result.history) == 100
    assert result.n_evaluations == 60 * 100
    assert [g.n_evaluations for g in result.history[:3]] == [60, 120, 180]
    hv = result.hypervolume_history([1.1, 1.1])
    assert hv[0] < 0.1 < 0.75 < hv[-1]


def test_nsga2_full_budget_on_zdt1_is_close_to_the_true_front():
    problem = ZDT1()
    result = nsga2(problem, problem.bounds, pop_size=100, generations=250, seed=0)
    # pymoo 0.6.2's NSGA2 reaches a median of 0.8697 with this budget (bench/nsga2_vs_pymoo.py).
    assert hypervolume(result.F, [1.1, 1.1]) > 0.868
    assert igd(result.F, problem.pareto_front(500)) < 0.01
    assert result.F.shape == (100, 2)


def test_nsga2_same_seed_same_result_bit_for_bit():
    problem = ZDT4()
    run = lambda seed, **kw: nsga2(problem, problem.bounds, 20, 15, seed, **kw)  # noqa: E731
    for options in ({}, {"crossover": "one_point", "mutation": "random_reset"}):
        first, again, other = run(3, **options), run(3, **options), run(4, **options)
        np.testing.assert_array_equal(first.population_X, again.population_X)
        np.testing.assert_array_equal(first.F, again.F)
        for g1, g2 in zip(first.history, again.history, strict=True):
            np.testing.assert_array_equal(g1.X, g2.X)
        assert not np.array_equal(first.population_X, other.population_X)


def test_nsga2_population_stays_in_bounds_and_has_no_duplicates():
    problem = ZDT4()
    bounds = problem.bounds

    def check(generation):
        assert np.all(generation.X >= bounds[:, 0]) and np.all(generation.X <= bounds[:, 1])

    for crossover, mutation in itertools.product(
        ("sbx", "one_point"), ("polynomial", "random_reset")
    ):
        result = nsga2(
            problem, bounds, 21, 10, 0, crossover=crossover, mutation=mutation, callback=check
        )
        X = result.population_X
        assert X.shape == (21, 10)  # odd population sizes work
        assert np.all(X >= bounds[:, 0]) and np.all(X <= bounds[:, 1])
        assert new_unique_rows(X).all()


def test_nsga2_paper_operators_improve_a_four_variable_problem():
    problem = ZDT1(n_var=4)
    result = nsga2(
        problem, problem.bounds, 40, 60, 2, crossover="one_point", mutation="random_reset"
    )
    hv = result.hypervolume_history([1.1, 1.1])
    assert hv[-1] > hv[0] + 0.1
    assert hv[-1] > 0.8


def test_nsga2_with_constraints_returns_feasible_front():
    problem = ZDT1(n_var=10)
    # Require f1 = x1 >= 0.5: g = 0.5 - x1 <= 0.
    result = nsga2(problem, problem.bounds, 40, 40, 0, constraints=lambda X: 0.5 - X[:, :1])
    assert np.all(result.violation == 0.0)
    assert np.all(result.X[:, 0] >= 0.5)
    assert result.F[:, 0].min() == pytest.approx(0.5, abs=0.05)


def test_nsga2_callback_can_stop_the_run_and_results_are_frozen():
    problem = ZDT1(n_var=5)
    seen = []

    def stop_at_three(generation):
        seen.append(generation.number)
        return generation.number == 3

    result = nsga2(problem, problem.bounds, 8, 50, 0, callback=stop_at_three)
    assert seen == [1, 2, 3] and len(result.history) == 3
    assert isinstance(result, NSGA2Result)
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.seed = 1
    with pytest.raises(ValueError):
        result.X[0, 0] = 1.0  # read-only array
    single = nsga2(problem, problem.bounds, 8, 1, 0)
    assert single.n_evaluations == 8 and len(single.history) == 1


def _zdt1(X):
    return ZDT1(n_var=3)(X)


BOUNDS = np.tile([0.0, 1.0], (3, 1))


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"pop_size": 3}, r"pop_size must be an integer >= 4, got 3"),
        ({"pop_size": 10.0}, r"pop_size must be an integer >= 4, got 10.0"),
        ({"generations": 0}, r"generations must be an integer >= 1, got 0"),
        ({"seed": -1}, r"seed must be an integer >= 0, got -1"),
        ({"bounds": [0.0, 1.0]}, r"bounds must be an \(n_var, 2\) array .* shape \(2,\)"),
        ({"bounds": np.zeros((3, 3))}, r"bounds must be an \(n_var, 2\) .* shape \(3, 3\)"),
        ({"bounds": [[0, 1], [1, 1], [0, 1]]}, r"lower < upper .* rows \[1\] .* \[1.0, 1.0\]"),
        ({"bounds": [[0, 1], [0, 1], [2, 1]]}, r"lower < upper .* rows \[2\]"),
        ({"bounds": [[0, np.inf], [0, 1], [0, 1]]}, r"bounds must be finite; rows \[0\]"),
        ({"crossover": "uniform"}, r"crossover must be one of 'sbx', 'one_point'; got 'uniform'"),
        ({"mutation": "gauss"}, r"mutation must be one of 'polynomial', 'random_reset'; got"),
        ({"eta_c": -1.0}, r"eta_c must be a finite number >= 0"),
        ({"crossover_probability": 1.5}, r"crossover_probability must be a probability"),
        ({"fun": "ZDT1"}, r"fun must be a callable"),
        ({"fun": lambda X: X[:, 0]}, r"fun must return an array of shape \(8, n\) .* \(8,\)"),
        ({"fun": lambda X: _zdt1(X)[:-1]}, r"fun must return .* got shape \(7, 2\)"),
        ({"constraints": lambda X: X[:, 0]}, r"constraints must return an array of shape"),
    ],
)
def test_nsga2_bad_arguments(changes, message):
    arguments = {"fun": _zdt1, "bounds": BOUNDS, "pop_size": 8, "generations": 3, "seed": 0}
    arguments.update(changes)
    with pytest.raises(ValueError, match=message):
        nsga2(**arguments)


def test_nsga2_names_the_rows_where_fun_returns_nan():
    def broken(X):
        F = _zdt1(X)
        F[[2, 5], 1] = np.nan
        return F

    with pytest.raises(ValueError, match=r"fun returned NaN or inf in rows \[2, 5\] of X"):
        nsga2(broken, BOUNDS, 8, 3, 0)


def test_nsga2_gives_fun_a_copy_of_the_designs():
    def careless(X):
        F = _zdt1(X)
        X[:] = -1.0  # must not reach the population
        return F

    result = nsga2(careless, BOUNDS, 8, 3, 0)
    assert np.all(result.population_X >= 0.0)


def test_nsga2_rejects_a_changing_number_of_objectives():
    calls = []

    def unstable(X):
        calls.append(1)
        F = _zdt1(X)
        return F if len(calls) == 1 else np.hstack([F, F])

    with pytest.raises(ValueError, match=r"same number of columns every call, \(8, 2\)"):
        nsga2(unstable, BOUNDS, 8, 3, 0)


#: Names other modules, the chapters and the tests take from ``suspension.multiobjective`` that
#: are not in its ``__all__`` (private internals, settings, the run types of suspension.runs).
FORMER_MODULE_NAMES = """
RANK_BLOCK RANK_MATRIX_MAX SBX_EPS MAX_DUPLICATE_RETRIES Checkpoint Generation
_domination_matrix _constraint_domination_matrix _sort_fronts _pareto_rank _constrained_rank
_rank_sorted_2d _rank_sorted_3d _rank_sorted_small _rank_sorted_blocked _crowding_distance
_crowding_of_distinct_points _crowding_by_front _survive _survive_ranked _hypervolume_2d
_hypervolume_3d _objective_matrix _violation_vector
""".split()


def test_the_package_still_offers_every_name_of_the_former_single_module():
    for name in (*mo.__all__, *FORMER_MODULE_NAMES):
        value = getattr(mo, name)
        home = getattr(value, "__module__", None)
        if home and home.startswith("suspension.multiobjective."):  # the very object of its file
            assert getattr(__import__(home, fromlist=[name]), name) is value, name


def test_a_result_pickled_when_the_package_was_one_module_still_loads(monkeypatch):
    result = nsga2(_zdt1, BOUNDS, 8, 3, 0)
    with monkeypatch.context() as patch:  # the class as the single module named it
        patch.setattr(NSGA2Result, "__module__", "suspension.multiobjective")
        old = pickle.dumps(result)
    assert b"suspension.multiobjective.algorithm" not in old
    for data in (old, pickle.dumps(result)):
        loaded = pickle.loads(data)
        assert type(loaded) is NSGA2Result
        np.testing.assert_array_equal(loaded.population_X, result.population_X)
        assert loaded.history[-1].checkpoint.rng_state == result.history[-1].checkpoint.rng_state
