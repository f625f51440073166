"""NSGA-II at large populations: our time per generation against pymoo 0.6.2, and memory.

For each problem (ZDT1 with 30 variables, 2 objectives; DTLZ2 with 12 variables, 3 objectives),
each population size N and each seed, ``suspension.multiobjective.nsga2`` and pymoo's ``NSGA2``
are run one after the other (the order alternating from seed to seed) with the same operators as
``bench/nsga2_vs_pymoo.py`` (SBX 0.9 / eta 15 / 0.5 / 0.5, polynomial mutation eta 20 on every
offspring with 1 / n_var per variable, duplicates removed) and the same number of generations.
The time per generation is the wall time of the whole run divided by the number of generations
(the initial population counts as one, as pymoo counts); the table gives medians over the seeds,
their ratio (pymoo / ours), and the hypervolume of each final first front (our exact
``hypervolume``, checked against pymoo's indicator in ``bench/nsga2_vs_pymoo.py``), median
[min, max] over the seeds, with reference point 1.1 in every objective.

Then the sorting alone, on the merged population of the last generation of a run (2N points):
the paper's n_i / S_i sort (``fast_non_dominated_sort``, an N x N matrix), the fast ranking
(``non_dominated_rank``) and pymoo's ``NonDominatedSorting`` (compiled), and a check that the
three give the same fronts.

Last, a population of 40 000 (80 000 designs sorted each generation): one run of 10 generations
in a fresh process for each problem, whose peak resident memory (``ru_maxrss``) must stay under
2 GiB. (The paper's sort would need an 80 000 x 80 000 boolean matrix, 6 GiB, for one sort.)

Targets: ours at least 10x faster per generation at every N, with a median final hypervolume no
lower than pymoo's by more than the seed-to-seed scatter; peak memory < 2 GiB at N = 40 000.

Usage::

    python bench/nsga2_scale.py [--seeds 3] [--sizes 100 1000 5000] [--problems ZDT1 DTLZ2]
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time

import numpy as np

from suspension.multiobjective import fast_non_dominated_sort, hypervolume, non_dominated_rank
from suspension.multiobjective import nsga2
from suspension.zdt import DTLZ2, ZDT1

PROBLEMS = {"ZDT1": (ZDT1(30), (1.1, 1.1)), "DTLZ2": (DTLZ2(12, 3), (1.1, 1.1, 1.1))}
#: Generations of each run, by population size (fewer for the large ones: pymoo takes ~1 s each).
GENERATIONS = {100: 100, 1000: 30, 5000: 10}
SPEED_TARGET = 10.0
MEMORY_LIMIT = 2 * 1024**3
LARGE_POPULATION = 40_000


def run_ours(problem, pop_size: int, generations: int, seed: int) -> np.ndarray:
    return np.asarray(nsga2(problem, problem.bounds, pop_size, generations, seed).F)


def run_pymoo(problem, pop_size: int, generations: int, seed: int) -> np.ndarray:
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.operators.crossover.sbx import SBX
    from pymoo.operators.mutation.pm import PM
    from pymoo.optimize import minimize

    sys.path.insert(0, "bench")
    from nsga2_vs_pymoo import VectorizedProblem

    algorithm = NSGA2(
        pop_size=pop_size,
        crossover=SBX(prob=0.9, eta=15, prob_var=0.5, prob_bin=0.5),
        mutation=PM(prob=1.0, eta=20, prob_var=1.0 / problem.n_var),
        eliminate_duplicates=True,
    )
    result = minimize(
        VectorizedProblem(problem), algorithm, ("n_gen", generations), seed=seed, verbose=False
    )
    return np.asarray(result.F)


def compare(name: str, pop_size: int, seeds: int) -> dict:
    problem, ref = PROBLEMS[name]
    generations = GENERATIONS.get(pop_size, 10)
    seconds = {"ours": [], "pymoo": []}
    hv = {"ours": [], "pymoo": []}
    for seed in range(seeds):
        order = ("ours", "pymoo") if seed % 2 == 0 else ("pymoo", "ours")
        for who in order:
            run = run_ours if who == "ours" else run_pymoo
            start = time.perf_counter()
            front = run(problem, pop_size, generations, seed)
            seconds[who].append((time.perf_counter() - start) / generations)
            hv[who].append(hypervolume(front, ref))
    ours, theirs = np.median(seconds["ours"]), np.median(seconds["pymoo"])
    return dict(name=name, N=pop_size, generations=generations, ours=ours, pymoo=theirs,
                ratio=theirs / ours, hv=hv)


def summary(values) -> str:
    return f"{np.median(values):.4f} [{min(values):.4f}, {max(values):.4f}]"


def sort_only(name: str, pop_size: int) -> str:
    """Sort the 2N designs of a late merged population three ways; times and agreement."""
    from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

    problem, _ = PROBLEMS[name]
    result = nsga2(problem, problem.bounds, pop_size, 5, 0)
    rng = np.random.default_rng(1)
    X = np.vstack([result.population_X, rng.random(result.population_X.shape)])
    F = problem(X)
    times = {}

    def timed(key, call, repeats=5):
        best = np.inf
        for _ in range(repeats):
            start = time.perf_counter()
            value = call()
            best = min(best, time.perf_counter() - start)
        times[key] = best
        return value

    fast = timed("fast", lambda: non_dominated_rank(F))
    pymoo_fronts = timed("pymoo", lambda: NonDominatedSorting().do(F))
    pymoo_rank = np.empty(F.shape[0], dtype=int)
    for k, front in enumerate(pymoo_fronts):
        pymoo_rank[front] = k
    same = np.array_equal(fast, pymoo_rank)
    if F.shape[0] <= 4000:
        paper = timed("paper", lambda: fast_non_dominated_sort(F)[1], repeats=2)
        same = same and np.array_equal(fast, paper)
        paper_text = f"{times['paper'] * 1e3:9.2f}"
    else:
        paper_text = f"{'(skipped)':>9}"
    return (f"{name:<6} {F.shape[0]:>6} {paper_text} {times['fast'] * 1e3:9.2f} "
            f"{times['pymoo'] * 1e3:9.2f}   {'yes' if same else 'NO'}")


def peak_resident_bytes() -> int:
    """Peak resident memory of this process (VmHWM; ``ru_maxrss`` survives ``exec`` on Linux
    and would report the parent's peak)."""
    try:
        with open("/proc/self/status") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def large_population_child(name: str) -> None:
    """Run in a fresh process: 10 generations at N = 40 000; print peak RSS and seconds as JSON."""
    problem, ref = PROBLEMS[name]
    before = peak_resident_bytes()
    start = time.perf_counter()
    result = nsga2(problem, problem.bounds, LARGE_POPULATION, 10, 0)
    seconds = time.perf_counter() - start
    peak = peak_resident_bytes()
    print(json.dumps(dict(peak=peak, before=before, seconds=seconds,
                          front=int(result.F.shape[0]), hv=hypervolume(result.F, ref))))


def large_population(name: str) -> dict:
    output = subprocess.run(
        [sys.executable, __file__, "--large-child", name], capture_output=True, text=True,
        check=True,
    ).stdout
    return json.loads(output.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--sizes", type=int, nargs="+", default=[100, 1000, 5000])
    parser.add_argument("--problems", nargs="+", default=list(PROBLEMS), choices=list(PROBLEMS))
    parser.add_argument("--large-child", choices=list(PROBLEMS), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.large_child:
        large_population_child(args.large_child)
        return 0

    for name in args.problems:  # warm up imports and caches, untimed
        run_ours(PROBLEMS[name][0], 100, 3, 0)
        run_pymoo(PROBLEMS[name][0], 100, 3, 0)

    print(f"NSGA-II time per generation (whole run / generations), median over seeds "
          f"0..{args.seeds - 1}; final first-front hypervolume median [min, max]")
    header = (f"{'problem':<7} {'N':>5} {'gens':>4} {'ours ms':>9} {'pymoo ms':>9} "
              f"{'speed-up':>8}  {'ours HV':<26} {'pymoo HV':<26}")
    print(header)
    print("-" * len(header))
    rows = []
    for name in args.problems:
        for size in args.sizes:
            row = compare(name, size, args.seeds)
            rows.append(row)
            print(f"{name:<7} {size:>5} {row['generations']:>4} {row['ours'] * 1e3:>9.2f} "
                  f"{row['pymoo'] * 1e3:>9.2f} {row['ratio']:>7.1f}x  "
                  f"{summary(row['hv']['ours']):<26} {summary(row['hv']['pymoo']):<26}",
                  flush=True)
    print("-" * len(header))

    print("\nsorting 2N designs of a merged population (best of 5; ms)")
    print(f"{'problem':<6} {'points':>6} {'paper':>9} {'fast':>9} {'pymoo':>9}   same fronts")
    for name in args.problems:
        for size in args.sizes:
            print(sort_only(name, size), flush=True)

    print(f"\npopulation {LARGE_POPULATION} ({2 * LARGE_POPULATION} designs sorted per "
          "generation), 10 generations, fresh process")
    memory_ok = True
    for name in args.problems:
        large = large_population(name)
        memory_ok = memory_ok and large["peak"] < MEMORY_LIMIT
        print(f"{name:<6} peak RSS {large['peak'] / 1024**2:7.0f} MiB (after imports "
              f"{large['before'] / 1024**2:.0f} MiB), {large['seconds']:.1f} s, "
              f"final front {large['front']} designs, HV {large['hv']:.4f}", flush=True)

    slowest = min(rows, key=lambda row: row["ratio"])
    speed_ok = slowest["ratio"] >= SPEED_TARGET
    print(f"\nslowest speed-up {slowest['ratio']:.1f}x ({slowest['name']}, N = {slowest['N']}; "
          f"target >= {SPEED_TARGET:g}x): {'met' if speed_ok else 'NOT met'}")
    print(f"peak memory at N = {LARGE_POPULATION} below 2 GiB: {'met' if memory_ok else 'NOT met'}")
    return 0 if speed_ok and memory_ok else 1


if __name__ == "__main__":
    sys.exit(main())
