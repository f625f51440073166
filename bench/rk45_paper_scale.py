"""The paper's run at the paper's scale, every design by RK45: time, and objectives checked.

Florea & Cofaru (2017) evaluated every design of NSGA-II by a Runge-Kutta 45 run over a random
road. This bench runs exactly that through the command line,

    suspension optimize --method rk45 --pop-size 100 --generations 100

(10 s of an ISO 8608 class C road at 20 m/s, output every 5 ms, rtol 1e-6, atol 1e-9: 10 000
designs), times it, and then re-evaluates designs of the final front one by one with scipy's
``solve_ivp`` (RK45, same tolerances; ``simulate(method="scipy")``), the reference: the largest
relative difference of the three objectives must stay within the tolerance ``simulate`` states
(RMS within 1e-5).

It also measures the choice of one shared step for the whole batch against per-design steps, on
one generation's 100 designs: the steps the shared-step batch takes, the steps each design takes
alone (a per-design-step batch needs as many rounds as the slowest design), and the cost of the
road, which a shared step evaluates once per step for all designs while per-design steps would
need it at 100 different times; and the old way, one design after another, extrapolated to the
10 000 designs of the run.

Target: the whole run in under 60 s.

Usage::

    python bench/rk45_paper_scale.py [--generations 100] [--check 10]
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

from suspension.half_car import HalfCar
from suspension.objectives import objective_matrix
from suspension.problem import default_bounds
from suspension.results import read_json
from suspension.road import RandomRoad
from suspension.simulation import simulate

TIME_TARGET = 60.0
RMS_TOLERANCE = 1e-5
DURATION, DT = 10.0, 0.005


def run_cli(generations: int, folder: str) -> tuple[float, dict]:
    output = os.path.join(folder, "results.txt")
    command = [
        sys.executable,
        "-m",
        "suspension",
        "optimize",
        "--method",
        "rk45",
        "--pop-size",
        "100",
        "--generations",
        str(generations),
        "--no-progress",
        "--output",
        output,
    ]
    cpu_before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    cpu_after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (cpu_after.ru_utime - cpu_before.ru_utime) + (cpu_after.ru_stime - cpu_before.ru_stime)
    return seconds, cpu, read_json(os.path.join(folder, "results.json"))


def check_front(record: dict, n_check: int) -> tuple[float, int]:
    """Largest relative difference, batch RK45 objectives vs per-design solve_ivp."""
    car, road = HalfCar(), RandomRoad(roughness="C", velocity=20.0)
    last = record["generations"][-1]
    X, F = np.asarray(last.X), np.asarray(last.F)
    rows = np.linspace(0, len(X) - 1, min(n_check, len(X))).astype(int)
    reference = objective_matrix(X[rows], car, road, method="scipy", duration=DURATION, dt=DT)
    return float(np.max(np.abs(F[rows] / reference - 1.0))), rows.size


def shared_against_per_design() -> dict:
    car, road = HalfCar(), RandomRoad(roughness="C", velocity=20.0)
    bounds = default_bounds(car)
    designs = bounds[:, 0] + np.random.default_rng(0).random((100, 4)) * np.ptp(bounds, axis=1)
    start = time.perf_counter()
    batch = simulate(car, road, None, DURATION, DT, method="rk45", designs=designs)
    batch_seconds = time.perf_counter() - start
    shared_attempts = (batch.cost["n_accepted"] + batch.cost["n_rejected"]) // 100
    # Each design alone, by the one-design integrator (the old loop), on a sample of designs.
    sample = designs[::25]
    alone, alone_seconds = [], []
    for row in sample:
        start = time.perf_counter()
        single = simulate(
            car.replace(k3=row[0], k4=row[1], c1=row[2], c2=row[3]),
            road,
            None,
            DURATION,
            DT,
            method="rk45",
        )
        alone_seconds.append(time.perf_counter() - start)
        alone.append(single.cost["n_accepted"] + single.cost["n_rejected"])
    # The road at the 6 stage times of one step, for all designs (shared step) or at 100
    # designs' own times (per-design steps).
    stage_times = 1.0 + np.linspace(0.0, 0.002, 6)
    times = {}
    for label, t in (("shared", stage_times), ("per-design", np.tile(stage_times, 100))):
        best = np.inf
        for _ in range(20):
            begin = time.perf_counter()
            road.at_time(t)
            road.at_time(t, delay=(car.a + car.b) / road.velocity)
            best = min(best, time.perf_counter() - begin)
        times[label] = best
    return dict(
        batch_seconds=batch_seconds,
        shared_attempts=shared_attempts,
        alone=alone,
        alone_seconds=float(np.mean(alone_seconds)),
        road=times,
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--generations", type=int, default=100)
    parser.add_argument(
        "--check",
        type=int,
        default=10,
        help="designs of the final front re-evaluated by solve_ivp (default 10)",
    )
    args = parser.parse_args(argv)

    print(f"load average before: {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    with tempfile.TemporaryDirectory() as folder:
        seconds, cpu, record = run_cli(args.generations, folder)
    n_designs = 100 * args.generations
    print(
        f"suspension optimize --method rk45 --pop-size 100 --generations {args.generations}: "
        f"{seconds:.1f} s wall, {cpu:.1f} s CPU, for {n_designs} designs "
        f"({seconds / n_designs * 1e3:.2f} ms a design)"
    )
    difference, n_checked = check_front(record, args.check)
    print(
        f"final front, {n_checked} designs re-evaluated one by one by solve_ivp (RK45, same "
        f"tolerances): largest relative difference of the objectives {difference:.1e} "
        f"(tolerance {RMS_TOLERANCE:g})"
    )

    choice = shared_against_per_design()
    alone = np.array(choice["alone"])
    print("\none generation's 100 random designs, 10 s of road:")
    print(
        f"  shared step (batch): {choice['shared_attempts']} step attempts, "
        f"{choice['batch_seconds']:.2f} s for all 100"
    )
    print(
        f"  each design alone: {alone.min()}..{alone.max()} attempts (sample of {alone.size}); "
        f"a per-design-step batch needs >= {alone.max()} rounds"
    )
    road = choice["road"]
    print(
        f"  road at one step's 6 stage times, both tyres: {road['shared'] * 1e6:.0f} us once "
        f"for all designs (shared) vs {road['per-design'] * 1e6:.0f} us at 100 designs' own "
        f"times (per design), per step"
    )
    print(
        f"  one design after another (the old loop): {choice['alone_seconds']:.2f} s a design, "
        f"{choice['alone_seconds'] * n_designs / 3600:.1f} h for {n_designs} designs"
    )
    print(f"load average after: {os.getloadavg()[0]:.1f}")

    time_ok = seconds < TIME_TARGET * args.generations / 100
    agree_ok = difference <= RMS_TOLERANCE
    print(
        f"\nrun under {TIME_TARGET:g} s: {'met' if time_ok else 'NOT met'}; objectives within "
        f"{RMS_TOLERANCE:g} of solve_ivp: {'met' if agree_ok else 'NOT met'}"
    )
    return 0 if time_ok and agree_ok else 1


if __name__ == "__main__":
    sys.exit(main())
