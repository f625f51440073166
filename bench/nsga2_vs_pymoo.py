"""Our NSGA-II against pymoo's NSGA2, same problems, same operators, same run.

For each test problem and seed, ``suspension.multiobjective.nsga2`` and pymoo 0.6.2's ``NSGA2``
are run one after the other (the order alternates from seed to seed, so neither always gets the
warmer cache), with the same settings:

* population 100, 250 generations counting the initial population (pymoo's ``n_gen``), so both
  evaluate 25 000 designs; duplicates of existing designs are removed before survival in both;
* SBX: crossover probability 0.9 per pair, ``eta_c = 15``, 0.5 per variable, 0.5 exchange;
* polynomial mutation: ``eta_m = 20``, every offspring eligible (pymoo ``prob=1.0``; its default
  is 0.9), each variable with probability ``1 / n_var``;
* the same vectorized objective functions (``suspension.zdt``) wrapped as a pymoo ``Problem``.

It prints the hypervolume of the final first front, median [min, max] over the seeds, with
reference points (1.1, 1.1) for ZDT1-ZDT4 -- also ZDT4, whose true front is that of ZDT1: a run
still far from it (g > 1.1) would score 0 and one on a nearby local front less, but with 250
generations every run we measured (60 seeds each) got close to g = 1 -- and
(1.1, 1.1, 1.1) for DTLZ2, whose front is the unit sphere; the median wall time per run; their
ratio (pymoo / ours, the speed-up); the difference of the median hypervolumes (ours - pymoo),
``dHV``, and, to judge whether a difference is more than seed-to-seed scatter, the difference
of the means with its standard error.
The best possible values (true fronts) are ZDT1/ZDT4 1.21 - 1/3 = 0.8767, ZDT2 1.21 - 2/3 =
0.5433 and DTLZ2 1.331 - pi/6 = 0.8074. Our hypervolume is checked against pymoo's indicator
on every front.

Targets: ours at least 3x faster, and no median hypervolume lower than pymoo's by more than 0.001.
The scatter between seeds matters for the second: on DTLZ2 the final hypervolume varies by
about 0.006 (standard deviation) from seed to seed for both optimizers, so with 5 seeds the two
medians differ by a few thousandths by chance alone. Over many seeds (measured while writing
this: 400 of ours, 360 of pymoo's) the means were 0.7004 +- 0.0003 and 0.7010 +- 0.0004.

Usage::

    python bench/nsga2_vs_pymoo.py [--seeds 5] [--generations 250] [--problems ZDT1 DTLZ2]
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.problem import Problem
from pymoo.indicators.hv import HV
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.optimize import minimize

from suspension.multiobjective import hypervolume, nsga2
from suspension.zdt import DTLZ2, ZDT1, ZDT2, ZDT3, ZDT4

PROBLEMS = {
    "ZDT1": (ZDT1(30), (1.1, 1.1)),
    "ZDT2": (ZDT2(30), (1.1, 1.1)),
    "ZDT3": (ZDT3(30), (1.1, 1.1)),
    "ZDT4": (ZDT4(10), (1.1, 1.1)),
    "DTLZ2": (DTLZ2(12, 3), (1.1, 1.1, 1.1)),
}
POP_SIZE = 100
SPEED_TARGET = 3.0
HV_TOLERANCE = 0.001


class VectorizedProblem(Problem):
    """A ``suspension.zdt`` problem as a pymoo ``Problem`` (whole population per call)."""

    def __init__(self, problem):
        bounds = problem.bounds
        super().__init__(n_var=problem.n_var, n_obj=problem.n_obj, xl=bounds[:, 0], xu=bounds[:, 1])
        self.problem = problem

    def _evaluate(self, x, out, *args, **kwargs):
        out["F"] = self.problem(x)


def run_ours(problem, generations: int, seed: int) -> np.ndarray:
    """Final first front of our NSGA-II (SBX + polynomial mutation, default settings)."""
    result = nsga2(problem, problem.bounds, POP_SIZE, generations, seed)
    return np.asarray(result.F)


def run_pymoo(problem, generations: int, seed: int) -> np.ndarray:
    """Final first front of pymoo's NSGA2 with the same operator settings as ours."""
    algorithm = NSGA2(
        pop_size=POP_SIZE,
        crossover=SBX(prob=0.9, eta=15, prob_var=0.5, prob_bin=0.5),
        mutation=PM(prob=1.0, eta=20, prob_var=1.0 / problem.n_var),
        eliminate_duplicates=True,
    )
    result = minimize(
        VectorizedProblem(problem), algorithm, ("n_gen", generations), seed=seed, verbose=False
    )
    return np.asarray(result.F)


def timed(run, *args) -> tuple[np.ndarray, float]:
    start = time.perf_counter()
    front = run(*args)
    return front, time.perf_counter() - start


def summary(values: list[float]) -> str:
    return f"{np.median(values):.5f} [{min(values):.5f}, {max(values):.5f}]"


def compare(name: str, seeds: int, generations: int) -> dict:
    """Run both optimizers on one problem for every seed, interleaved; collect the numbers."""
    problem, ref = PROBLEMS[name]
    indicator = HV(ref_point=np.array(ref))
    hv = {"ours": [], "pymoo": []}
    seconds = {"ours": [], "pymoo": []}
    worst_check = 0.0
    for seed in range(seeds):
        order = ("ours", "pymoo") if seed % 2 == 0 else ("pymoo", "ours")
        for who in order:
            run = run_ours if who == "ours" else run_pymoo
            front, elapsed = timed(run, problem, generations, seed)
            value = hypervolume(front, ref)
            worst_check = max(worst_check, abs(value - float(indicator(front))))
            hv[who].append(value)
            seconds[who].append(elapsed)
    spread = np.var(hv["ours"], ddof=1) + np.var(hv["pymoo"], ddof=1) if seeds > 1 else np.nan
    return {
        "name": name,
        "problem": problem,
        "ref": ref,
        "hv": hv,
        "seconds": seconds,
        "gap": float(np.median(hv["ours"]) - np.median(hv["pymoo"])),
        "mean_gap": float(np.mean(hv["ours"]) - np.mean(hv["pymoo"])),
        "standard_error": float(np.sqrt(spread / seeds)),
        "speed_up": float(np.median(seconds["pymoo"]) / np.median(seconds["ours"])),
        "hv_check": worst_check,
    }


def table_row(row: dict) -> str:
    ref_text = "(" + ", ".join(f"{r:g}" for r in row["ref"]) + ")"
    mean_text = f"{row['mean_gap']:+.5f} +- {row['standard_error']:.5f}"
    return (
        f"{row['name']:<7} {row['problem'].n_var:>5} {ref_text:<15} "
        f"{summary(row['hv']['ours']):<27} {summary(row['hv']['pymoo']):<27} "
        f"{row['gap']:>+8.5f} {mean_text:>17} {np.median(row['seconds']['ours']):>7.3f} "
        f"{np.median(row['seconds']['pymoo']):>7.3f} {row['speed_up']:>7.1f}x"
    )


def problems_difference() -> float:
    """Largest difference between our ZDT/DTLZ2 objectives and pymoo's, on random designs."""
    from pymoo.problems import get_problem

    rng = np.random.default_rng(2)
    largest = 0.0
    for name, (ours, *_rest) in PROBLEMS.items():
        options = {"n_var": ours.n_var, "n_obj": 3} if name == "DTLZ2" else {"n_var": ours.n_var}
        theirs = get_problem(name.lower(), **options)
        low, high = ours.bounds[:, 0], ours.bounds[:, 1]
        if not (np.array_equal(low, theirs.xl) and np.array_equal(high, theirs.xu)):
            return np.inf
        X = low + rng.random((100, ours.n_var)) * (high - low)
        largest = max(largest, float(np.max(np.abs(ours(X) - theirs.evaluate(X)))))
    return largest


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5, help="number of seeds (default 5)")
    parser.add_argument(
        "--generations", type=int, default=250, help="generations incl. the initial one (250)"
    )
    parser.add_argument("--problems", nargs="+", default=list(PROBLEMS), choices=list(PROBLEMS))
    args = parser.parse_args(argv)

    for name in args.problems:  # warm up imports and caches, untimed
        problem = PROBLEMS[name][0]
        run_ours(problem, 3, 0)
        run_pymoo(problem, 3, 0)

    print(
        f"NSGA-II, population {POP_SIZE}, {args.generations} generations, seeds "
        f"0..{args.seeds - 1}; hypervolume of the final first front, median [min, max]"
    )
    header = (
        f"{'problem':<7} {'n_var':>5} {'ref':<15} {'ours HV':<27} {'pymoo HV':<27} "
        f"{'dHV':>8} {'dmean +- se':>17} {'ours s':>7} {'pymoo s':>7} {'speed-up':>8}"
    )
    print(header)
    print("-" * len(header))
    rows = []
    for name in args.problems:
        rows.append(compare(name, args.seeds, args.generations))
        print(table_row(rows[-1]), flush=True)
    print("-" * len(header))
    print(
        f"our test problems vs pymoo's on 100 random designs each: max |difference| = "
        f"{problems_difference():.1e}"
    )
    print(
        "our hypervolume vs pymoo's HV indicator on every front: max |difference| = "
        f"{max(row['hv_check'] for row in rows):.1e}"
    )
    slowest = min(rows, key=lambda row: row["speed_up"])
    speed_ok = slowest["speed_up"] >= SPEED_TARGET
    print(
        f"slowest speed-up {slowest['speed_up']:.1f}x ({slowest['name']}, target >= "
        f"{SPEED_TARGET:g}x): {'met' if speed_ok else 'NOT met'}"
    )
    worst = min(rows, key=lambda row: row["gap"])
    hv_ok = worst["gap"] >= -HV_TOLERANCE
    print(
        f"worst median HV difference {worst['gap']:+.5f} ({worst['name']}, target >= "
        f"-{HV_TOLERANCE:g}): {'met' if hv_ok else 'NOT met'}"
    )
    for row in rows:
        if row["gap"] < -HV_TOLERANCE:
            within = abs(row["mean_gap"]) <= 2.0 * row["standard_error"]
            print(
                f"  {row['name']}: mean difference {row['mean_gap']:+.5f} is "
                f"{'within' if within else 'MORE than'} 2 standard errors "
                f"({2.0 * row['standard_error']:.5f}) of zero"
                + (" -- seed-to-seed scatter; try more --seeds" if within else "")
            )
    return 0 if speed_ok and hv_ok else 1


if __name__ == "__main__":
    sys.exit(main())
