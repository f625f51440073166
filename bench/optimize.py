"""The paper-scale optimization, timed in units of one scipy solve_ivp evaluation.

Florea & Cofaru (2017) tune the half-car's springs and dampers (k3, k4, c1, c2: 4 variables)
with NSGA-II, population 100 for 100 generations, against three objectives: RMS body
acceleration and RMS front and rear suspension travel. This benchmark runs that optimization
(``SuspensionProblem().optimize(100, 100, seed=0)``: the default ``HalfCar``, an ISO 8608 class C
``RandomRoad(seed=0)`` at 20 m/s, the package's default bounds) with two ways of evaluating the
objectives:

(F) the frequency method (``objective_matrix(method="frequency")``, the default): exact
    steady-state RMS over one road period, all designs of a generation at once;
(E) the exact time-domain method (``objective_matrix(method="exact")``): 10 s from rest,
    first-order-hold discretization at dt = 5 ms, all designs of a generation at once.

The unit of time is measured in the same run: **one** evaluation of **one** design by
``scipy.integrate.solve_ivp`` RK45 (rtol 1e-6, atol 1e-9) over 10 s of the same class C road at
20 m/s, the road evaluated at every time the integrator asks for (``road.wheel_inputs(t)``, the
paper's GenerateRoadSignalAtTime), outputs every 5 ms, and the three RMS objectives computed
from them. Its time is the best of ``--repeats`` runs.

Target: the whole paper-scale optimization by the frequency method costs less than 10 of those
single solve_ivp evaluations.

If the exact-method run would take longer than ``--budget`` seconds (default 120), it is
stopped after the generation that crosses the budget and its time is extrapolated to the full
run per evaluated design; the output says so.

BLAS runs single-threaded (``OPENBLAS_NUM_THREADS=1`` unless set), as in bench/evaluate.py.

With ``--file-cost`` it measures instead what the command line's results files cost per
generation, for runs of 100, 400 and 800 generations (population 100, frequency method):
``suspension optimize`` runs in a subprocess and every call of its per-generation callback (which
writes the files) is timed. The cost must not grow with the number of generations (before issue
11 both files were rewritten in full, with fsync, after every generation: quadratic in the run).
``--source DIR`` adds the same measurement for another checkout's ``src`` folder (e.g. the code
before a change), side by side in the same run.

Measured (issue 11; 2 shared cores under a load average of about 8, so the figures are noisy;
``--source`` the code before, ``this`` after), files' cost per generation, median of the last 50
generations: 100 generations 29.2 -> 31.8 ms, 400 generations 110.8 -> 27.9 ms, 800 generations
293.3 -> 21.5 ms; whole 800-generation run 173 -> 61 s (125 -> 20 s of it writing files). The
cost after is flat (three fsyncs per generation), the cost before grew with the run.

Usage::

    python bench/optimize.py [--repeats 3] [--budget 120]
    python bench/optimize.py --file-cost [--generations 100,400,800] [--source OLD/src]
"""

from __future__ import annotations

import os

for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import scipy.integrate  # noqa: E402

from suspension.half_car import HalfCar  # noqa: E402
from suspension.multiobjective import hypervolume  # noqa: E402
from suspension.objectives import PAPER_OBJECTIVES, objective_matrix  # noqa: E402
from suspension.problem import SuspensionProblem  # noqa: E402
from suspension.road import RandomRoad  # noqa: E402

POP_SIZE, GENERATIONS, SEED = 100, 100, 0
VELOCITY = 20.0  # m/s
DURATION = 10.0  # s
DT = 0.005  # s: output step of the unit, step of the exact method
RTOL, ATOL = 1e-6, 1e-9
TARGET_UNITS = 10.0


def solve_ivp_objectives(car: HalfCar, road: RandomRoad, design) -> np.ndarray:
    """RMS objectives of one design by solve_ivp RK45, 10 s from rest, road evaluated at each t."""
    k3, k4, c1, c2 = design
    system = car.replace(k3=k3, k4=k4, c1=c1, c2=c2).state_space()
    A, B = system.A, system.B
    wheelbase = car.a + car.b

    def rhs(t, x):
        q1, q2 = road.wheel_inputs(t, VELOCITY, wheelbase)
        return A @ x + B @ np.array([q1, q2])

    t_eval = DT * np.arange(int(round(DURATION / DT)) + 1)
    solution = scipy.integrate.solve_ivp(
        rhs,
        (0.0, DURATION),
        np.zeros(A.shape[0]),
        method="RK45",
        t_eval=t_eval,
        rtol=RTOL,
        atol=ATOL,
    )
    if not solution.success:
        raise RuntimeError(solution.message)
    q = np.column_stack(road.wheel_inputs(t_eval, VELOCITY, wheelbase))
    rows = [system.output_index(name) for name in PAPER_OBJECTIVES]
    y = solution.y.T @ system.C[rows].T + q @ system.D[rows].T
    return np.sqrt(np.mean(y**2, axis=0))


def time_unit(car, road, design, repeats: int) -> tuple[float, np.ndarray]:
    """Best wall time of ``repeats`` single-design solve_ivp evaluations, and its objectives."""
    best, objectives = np.inf, None
    for _ in range(repeats):
        start = time.perf_counter()
        objectives = solve_ivp_objectives(car, road, design)
        best = min(best, time.perf_counter() - start)
    return best, objectives


def timed_run(problem: SuspensionProblem, budget: float | None):
    """Run the paper's NSGA-II; stop after the generation that crosses ``budget`` seconds."""
    start = time.perf_counter()

    def stop(record) -> bool:
        return budget is not None and time.perf_counter() - start > budget

    result = problem.optimize(POP_SIZE, GENERATIONS, SEED, callback=stop)
    return time.perf_counter() - start, result


# Run in a subprocess with a given source folder first on the import path: time every call of
# the command line's per-generation callback (the writing of the results files), whatever code
# the command line has, by wrapping the callback it hands to SuspensionProblem.optimize.
FILE_COST_DRIVER = """
import json, sys, time
from suspension import cli, problem
seconds = []
real_optimize = problem.SuspensionProblem.optimize
def optimize(self, *arguments, callback=None, **options):
    def timed(record):
        start = time.perf_counter()
        stop = callback(record)
        seconds.append(time.perf_counter() - start)
        return stop
    return real_optimize(self, *arguments, callback=timed, **options)
problem.SuspensionProblem.optimize = optimize
start = time.perf_counter()
cli.main(["optimize", "--pop-size", "100", "--generations", sys.argv[1], "--seed", "0",
          "--no-progress", "--output", sys.argv[2]])
print(json.dumps({"total": time.perf_counter() - start, "files": seconds}))
"""


def _file_cost_run(count: int, source: Path) -> dict:
    """Total time and per-generation file-writing times of one CLI run of ``count`` generations."""
    environment = dict(os.environ, PYTHONPATH=str(source))
    with tempfile.TemporaryDirectory() as folder:
        completed = subprocess.run(
            [sys.executable, "-c", FILE_COST_DRIVER, str(count), str(Path(folder) / "run.txt")],
            check=True,
            env=environment,
            capture_output=True,
            text=True,
        )
    return json.loads(completed.stdout.splitlines()[-1])


def file_cost(generations: list[int], sources: dict[str, Path]) -> int:
    """Per-generation cost of the results files, for each source folder and run length."""
    print(
        "suspension optimize --pop-size 100 --generations N --seed 0 (frequency method); "
        "time spent writing the results files after each generation"
    )
    header = (
        f"{'code':8s} {'N':>5s} {'run (s)':>9s} {'files (s)':>10s} {'per generation':>15s} "
        f"{'median, last 50':>16s}"
    )
    print(header)
    print("-" * len(header))
    last = {}
    for count in generations:
        for label, source in sources.items():
            run = _file_cost_run(count, source)
            seconds = np.array(run["files"])
            last[label, count] = float(np.median(seconds[-50:]))
            print(
                f"{label:8s} {count:5d} {run['total']:9.2f} {seconds.sum():10.2f} "
                f"{1e3 * seconds.mean():12.2f} ms {1e3 * last[label, count]:13.2f} ms"
            )
    print()
    for label in sources:
        ratio = last[label, generations[-1]] / last[label, generations[0]]
        print(
            f"{label}: per-generation file cost at the end of a {generations[-1]}-generation "
            f"run / of a {generations[0]}-generation run (medians of the last 50): {ratio:.2f}"
        )
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--file-cost",
        action="store_true",
        help="measure the results files' cost per generation instead",
    )
    parser.add_argument(
        "--generations", default="100,400,800", help="--file-cost: comma-separated run lengths"
    )
    parser.add_argument(
        "--source",
        type=Path,
        default=None,
        help="--file-cost: another checkout's src folder, measured beside this one",
    )
    parser.add_argument(
        "--repeats", type=int, default=3, help="single solve_ivp evaluations timed (best taken)"
    )
    parser.add_argument(
        "--budget",
        type=float,
        default=120.0,
        help="seconds after which the exact-method run is cut and extrapolated",
    )
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error("--repeats must be at least 1")
    if args.file_cost:
        sources = {"this": Path(__file__).resolve().parents[1] / "src"}
        if args.source is not None:
            sources = {"source": args.source.resolve(), **sources}
        return file_cost([int(n) for n in args.generations.split(",")], sources)

    car = HalfCar()
    road = RandomRoad(roughness="C", velocity=VELOCITY, seed=0)
    full = POP_SIZE * GENERATIONS

    unit, unit_objectives = time_unit(car, road, car.design, args.repeats)
    frequency = SuspensionProblem(car=car, road=road, velocity=VELOCITY)
    exact = SuspensionProblem(
        car=car, road=road, velocity=VELOCITY, method="exact", duration=DURATION, dt=DT
    )
    time_f, result_f = timed_run(frequency, None)
    time_e, result_e = timed_run(exact, args.budget)
    generations_e = len(result_e.history)
    cut = generations_e < GENERATIONS
    time_e_full = time_e * full / result_e.n_evaluations if cut else time_e

    # Accuracy of the exact method at this dt, in this run: the unit design by both.
    exact_objectives = objective_matrix(
        car.design[None], car, road, VELOCITY, method="exact", duration=DURATION, dt=DT
    )[0]
    exact_error = np.max(np.abs(exact_objectives / unit_objectives - 1.0))

    print(
        f"NSGA-II, population {POP_SIZE}, {GENERATIONS} generations, seed {SEED}; 4 variables "
        f"(k3, k4, c1, c2), 3 objectives ({', '.join(PAPER_OBJECTIVES)})"
    )
    print(f"default HalfCar, ISO 8608 class C road (seed 0) at {VELOCITY:g} m/s")
    print(
        f"unit: one solve_ivp RK45 evaluation of one design (rtol {RTOL:g}, atol {ATOL:g}, "
        f"{DURATION:g} s, road at each t, output every {DT * 1e3:g} ms), best of {args.repeats}: "
        f"{unit:.3f} s"
    )
    print()
    header = (
        f"{'run':44s} {'time (s)':>9s} {'in units':>9s} {'evaluations':>12s} "
        f"{'per evaluation':>15s}"
    )
    print(header)
    print("-" * len(header))
    rows = [
        ("one design, solve_ivp RK45 (the unit)", unit, 1),
        ("NSGA-II, frequency method", time_f, result_f.n_evaluations),
        (
            f"NSGA-II, exact method, dt {DT * 1e3:g} ms" + (" (extrapolated)" if cut else ""),
            time_e_full,
            full if cut else result_e.n_evaluations,
        ),
    ]
    for name, seconds, evaluations in rows:
        print(
            f"{name:44s} {seconds:9.3f} {seconds / unit:9.2f} {evaluations:12d} "
            f"{seconds / evaluations * 1e3:12.4f} ms"
        )
    print()
    if cut:
        print(
            f"The exact-method run was stopped after {generations_e} of {GENERATIONS} "
            f"generations ({result_e.n_evaluations} evaluations, {time_e:.1f} s, over the "
            f"--budget of {args.budget:g} s); its full time is extrapolated per evaluation."
        )
    print(
        f"Exact method at dt = {DT * 1e3:g} ms: the default design's objectives differ from "
        f"the solve_ivp unit's by at most {exact_error:.1e} (relative); the error of the "
        f"first-order hold falls as dt^2."
    )
    print(
        f"Speed-up of the frequency method over solve_ivp per design evaluation: "
        f"{unit / (time_f / result_f.n_evaluations):.0f}x; over the exact method: "
        f"{time_e_full / time_f:.1f}x."
    )
    # The two runs optimize slightly different objectives (steady state vs a 10 s window from
    # rest); compare their final fronts on the frequency method's objectives.
    f0 = frequency.evaluate(car.design[None])[0]
    reference = 2.0 * f0
    hv_f = hypervolume(result_f.F, reference) / np.prod(f0)
    hv_e = hypervolume(frequency.evaluate(result_e.X), reference) / np.prod(f0)
    print(
        f"Hypervolume of the final fronts, both measured by the frequency method, objectives "
        f"divided by the default car's, reference point (2, 2, 2): frequency run {hv_f:.4f}, "
        f"exact run {hv_e:.4f}" + (f" (after {generations_e} generations)" if cut else "")
    )
    units = time_f / unit
    ok = units < TARGET_UNITS
    print()
    print(
        f"target: the paper-scale optimization by the frequency method costs < "
        f"{TARGET_UNITS:g} single solve_ivp evaluations: {units:.2f}  {'PASS' if ok else 'FAIL'}"
    )
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
