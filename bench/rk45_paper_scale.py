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

Target: the whole run in under 60 s. The machine is shared, so the target is judged on the
run's CPU time (user + system of the command, which runs in one thread); wall time and the load
average are printed beside it. It also times one generation's batch by the generic function
batch (``solve_rk45_batch``, six stage evaluations per attempt) against the linear batch that
``simulate`` uses (``solve_rk45_linear``, the step as a polynomial in ``h A``), side by side.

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
from suspension.integrate import DORMAND_PRINCE, solve_rk45_batch, solve_rk45_linear
from suspension.objectives import objective_matrix
from suspension.problem import default_bounds
from suspension.results import read_json
from suspension.road import RandomRoad
from suspension.simulation import _RoadForcing, simulate
from suspension.vehicle import as_vehicle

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


def generic_against_linear(designs: np.ndarray) -> dict:
    """One generation's batch by the function batch and by the linear batch, CPU seconds.

    ``solve_rk45_batch`` evaluates ``x A^T + B q`` at six stages per attempt;
    ``solve_rk45_linear`` (what simulate uses) takes the step as a polynomial in ``h A``. Both
    with the same road forcing, tolerances and output grid.
    """
    car, road = HalfCar(), RandomRoad(roughness="C", velocity=20.0)
    vehicle = as_vehicle(car, designs)
    A, B, _, _ = vehicle.state_space_arrays()
    A_T, B_T = np.swapaxes(A, 1, 2), np.swapaxes(B, 1, 2)
    delays = vehicle.delays(road.velocity, True)[0]
    t = DT * np.arange(round(DURATION / DT) + 1)
    y0 = np.zeros(A.shape[:2])
    seconds = {}
    begin = time.process_time()
    forcing = _RoadForcing(road, road.velocity, delays, None, DORMAND_PRINCE.C[1:])
    generic = solve_rk45_batch(
        lambda time, x: np.matmul(x[:, None, :], A_T)[:, 0],
        (0.0, DURATION),
        y0,
        t_eval=t,
        forcing=lambda time, h: np.swapaxes(forcing(time, h) @ B_T, 0, 1),
    )
    seconds["function"] = time.process_time() - begin
    begin = time.process_time()
    forcing = _RoadForcing(road, road.velocity, delays, None, DORMAND_PRINCE.C[1:])
    linear = solve_rk45_linear(A, B, forcing, (0.0, DURATION), y0, t_eval=t)
    seconds["linear"] = time.process_time() - begin
    peak = np.abs(generic.y).max(axis=1, keepdims=True)
    return dict(
        seconds=seconds,
        attempts=(generic.n_accepted + generic.n_rejected, linear.n_accepted + linear.n_rejected),
        difference=float(np.max(np.abs(linear.y - generic.y) / peak)),
    )


def shared_against_per_design() -> dict:
    car, road = HalfCar(), RandomRoad(roughness="C", velocity=20.0)
    bounds = default_bounds(car)
    designs = bounds[:, 0] + np.random.default_rng(0).random((100, 4)) * np.ptp(bounds, axis=1)
    start = time.process_time()
    batch = simulate(car, road, None, DURATION, DT, method="rk45", designs=designs)
    batch_seconds = time.process_time() - start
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
        arithmetic=generic_against_linear(designs),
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
        f"{choice['batch_seconds']:.2f} s CPU for all 100 (simulate)"
    )
    arithmetic = choice["arithmetic"]
    seconds = arithmetic["seconds"]
    print(
        f"  the same batch by solve_rk45_batch (six evaluations of x A^T + B q per attempt): "
        f"{seconds['function']:.2f} s CPU; by solve_rk45_linear (the step as a polynomial in "
        f"h A, one product per attempt): {seconds['linear']:.2f} s CPU, "
        f"{seconds['function'] / seconds['linear']:.1f}x; attempts {arithmetic['attempts'][0]} "
        f"and {arithmetic['attempts'][1]}, states within {arithmetic['difference']:.0e} of "
        "their peak"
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

    time_ok = cpu < TIME_TARGET * args.generations / 100
    agree_ok = difference <= RMS_TOLERANCE
    print(
        f"\nrun under {TIME_TARGET:g} s of CPU: {'met' if time_ok else 'NOT met'}; objectives "
        f"within {RMS_TOLERANCE:g} of solve_ivp: {'met' if agree_ok else 'NOT met'}"
    )
    return 0 if time_ok and agree_ok else 1


if __name__ == "__main__":
    sys.exit(main())
