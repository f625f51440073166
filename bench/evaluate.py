"""The paper's three objectives for many designs, by four methods, timed side by side.

For ``N`` random designs ``(k3, k4, c1, c2)`` of the default ``HalfCar`` (each parameter drawn
uniformly between 0.5 and 2 times its default value, ``numpy.random.default_rng(2017)``) on one
ISO 8608 class C road (``RandomRoad(roughness="C", seed=0)``: 250 m, wavelengths 0.5-50 m) at
20 m/s, the objectives of Florea & Cofaru (2017) -- RMS body acceleration, RMS front suspension
travel, RMS rear suspension travel -- are computed by:

(a) ``scipy.integrate.solve_ivp`` RK45, rtol 1e-6, atol 1e-9, one design after another, the
    road evaluated at each time the integrator asks for (``road.wheel_inputs(t)`` in Python,
    the paper's GenerateRoadSignalAtTime); outputs sampled every 1 ms over 10 s from rest;
(b) the package's own RK45 (``suspension.integrate.solve_rk45``), same tolerances, the very same
    right-hand side and output times;
(c) the batch exact method (``simulate(..., method="exact", designs=...)``): matrix-exponential
    discretization with a first-order hold of the road at dt = 1 ms, all designs at once, same
    10 s window from rest;
(d) the batch frequency method (``rms_response(..., designs=...)``): exact steady-state RMS over
    one period of the road (250 m = 12.5 s), no time stepping.

It prints the time per design, the speed-up over (a), and the largest relative difference of
any objective from (a) over the designs compared. Targets: (d) at least 1000x faster than (a);
(c) within 1e-3 of (a).

(a) and (b) take about a second per design; ``--timed M`` runs them on the first ``M`` designs
only, and their time per design is then extrapolated from those ``M`` (and the differences are
taken over those ``M``).

BLAS runs single-threaded (``OPENBLAS_NUM_THREADS=1`` unless set): on a small, shared machine
threaded BLAS on these tiny matrices only adds contention, and every method is timed per core.

Usage::

    python bench/evaluate.py [--designs 100] [--timed 100]
"""

from __future__ import annotations

import os

for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

import argparse  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
import scipy.integrate  # noqa: E402

from suspension.frequency import rms_response  # noqa: E402
from suspension.half_car import HalfCar  # noqa: E402
from suspension.integrate import solve_rk45  # noqa: E402
from suspension.road import RandomRoad  # noqa: E402
from suspension.simulation import simulate  # noqa: E402

VELOCITY = 20.0  # m/s
DURATION = 10.0  # s
DT = 1e-3  # s, output sampling (a, b) and first-order-hold step (c)
RTOL, ATOL = 1e-6, 1e-9
OBJECTIVES = ("body_acceleration", "travel_front", "travel_rear")
SPEED_TARGET_D = 1000.0
AGREEMENT_TARGET_C = 1e-3

EXPLANATION = """\
Why they differ from (a):
  (b) runs the same Dormand-Prince algorithm as (a) on the same right-hand side, with the same
      step-size control and starting step, so it takes the same steps and agrees to round-off.
  (c) differs from (a) by the first-order hold of the road between 1 ms samples, an error of
      about (2 pi f dt)^2 / 12 per road harmonic at f Hz, and by the RK45 tolerances of (a).
  (d) is the steady state over a whole road period (250 m = 12.5 s), while (a)-(c) average a
      10 s window that starts from rest: they include the start-up transient and see only 80 %
      of the road. That is a difference of what is computed, not of accuracy; the optimizer
      uses (d)."""


def random_designs(car: HalfCar, count: int, seed: int = 2017) -> np.ndarray:
    """``count`` rows of (k3, k4, c1, c2), each uniform in [0.5, 2] x the car's value."""
    rng = np.random.default_rng(seed)
    return car.design * rng.uniform(0.5, 2.0, size=(count, 4))


def objectives_from_states(car: HalfCar, design, states: np.ndarray, q: np.ndarray) -> np.ndarray:
    """RMS of the three objectives from states (T, 8) and road inputs (T, 2)."""
    k3, k4, c1, c2 = design
    system = car.replace(k3=k3, k4=k4, c1=c1, c2=c2).state_space()
    rows = [system.output_index(name) for name in OBJECTIVES]
    y = states @ system.C[rows].T + q @ system.D[rows].T
    return np.sqrt(np.mean(y**2, axis=0))


def time_integrator(car, road, designs, integrator) -> tuple[float, np.ndarray]:
    """Objectives of each design by an adaptive integrator; returns (seconds, (M, 3))."""
    t_eval = DT * np.arange(int(round(DURATION / DT)) + 1)
    wheelbase = car.a + car.b
    q = np.column_stack(road.wheel_inputs(t_eval, VELOCITY, wheelbase))
    results = np.empty((len(designs), 3))
    start = time.perf_counter()
    for i, (k3, k4, c1, c2) in enumerate(designs):
        system = car.replace(k3=k3, k4=k4, c1=c1, c2=c2).state_space()
        A, B = system.A, system.B

        def rhs(t, x, A=A, B=B):
            q1, q2 = road.wheel_inputs(t, VELOCITY, wheelbase)
            return A @ x + B @ np.array([q1, q2])

        states = integrator(rhs, t_eval)
        results[i] = objectives_from_states(car, (k3, k4, c1, c2), states, q)
    return time.perf_counter() - start, results


def scipy_rk45(rhs, t_eval):
    solution = scipy.integrate.solve_ivp(
        rhs, (0.0, DURATION), np.zeros(8), method="RK45", t_eval=t_eval, rtol=RTOL, atol=ATOL
    )
    if not solution.success:
        raise RuntimeError(solution.message)
    return solution.y.T


def own_rk45(rhs, t_eval):
    return solve_rk45(rhs, (0.0, DURATION), np.zeros(8), t_eval=t_eval, rtol=RTOL, atol=ATOL).y


def best_of(function, repeats: int):
    """Smallest wall time of ``repeats`` calls, and the last result."""
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return best, result


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=100, help="number of random designs")
    parser.add_argument(
        "--timed",
        type=int,
        default=None,
        help="run (a) and (b) on the first M designs only (default: all)",
    )
    args = parser.parse_args(argv)
    if args.designs < 1:
        parser.error("--designs must be at least 1")
    timed = args.designs if args.timed is None else min(max(args.timed, 1), args.designs)

    car = HalfCar()
    road = RandomRoad(roughness="C", velocity=VELOCITY, seed=0)
    designs = random_designs(car, args.designs)
    subset = designs[:timed]

    time_a, objectives_a = time_integrator(car, road, subset, scipy_rk45)
    time_b, objectives_b = time_integrator(car, road, subset, own_rk45)

    def exact():
        result = simulate(car, road, VELOCITY, DURATION, DT, method="exact", designs=designs)
        return np.column_stack([result.rms()[name] for name in OBJECTIVES])

    def frequency():
        result = rms_response(car, road, VELOCITY, designs=designs, outputs=OBJECTIVES)
        return np.column_stack([result[name] for name in OBJECTIVES])

    time_c, objectives_c = best_of(exact, 2)
    time_d, objectives_d = best_of(frequency, 5)

    per_design = {
        "(a) scipy solve_ivp RK45, loop": time_a / timed,
        "(b) own RK45 (solve_rk45), loop": time_b / timed,
        "(c) exact FOH, batch": time_c / args.designs,
        "(d) frequency domain, batch": time_d / args.designs,
    }
    differences = {
        "(a) scipy solve_ivp RK45, loop": 0.0,
        "(b) own RK45 (solve_rk45), loop": objectives_b,
        "(c) exact FOH, batch": objectives_c[:timed],
        "(d) frequency domain, batch": objectives_d[:timed],
    }
    print(
        f"HalfCar default, {args.designs} random designs (k3, k4, c1, c2 in [0.5, 2] x default, "
        f"seed 2017); class C road (seed 0) at {VELOCITY:g} m/s; {DURATION:g} s from rest"
    )
    if timed < args.designs:
        print(
            f"(a) and (b) timed on the first {timed} designs and extrapolated per design; "
            f"differences over those {timed}"
        )
    print()
    header = f"{'time/design':>12s} {'speed-up vs (a)':>16s} {'max rel. diff vs (a)':>21s}"
    print(f"{'method':34s} {header}")
    for name, seconds in per_design.items():
        other = differences[name]
        if isinstance(other, float):
            diff = "--"
        else:
            diff = f"{np.max(np.abs(other / objectives_a - 1.0)):.2e}"
        speed = per_design["(a) scipy solve_ivp RK45, loop"] / seconds
        print(f"{name:34s} {seconds * 1e3:9.3f} ms {speed:15.1f}x {diff:>21s}")
    print()
    print("largest relative difference from (a) per objective:")
    for label, other in (
        ("(b)", objectives_b),
        ("(c)", objectives_c[:timed]),
        ("(d)", objectives_d[:timed]),
    ):
        worst = np.max(np.abs(other / objectives_a - 1.0), axis=0)
        print(f"  {label} " + ", ".join(f"{n} {w:.2e}" for n, w in zip(OBJECTIVES, worst)))
    print()
    print(EXPLANATION)
    # Check of that explanation: the exact method over one whole road period after a run-in
    # long enough for the transient to die out reproduces the steady state (d).
    run_in = 10.0
    period = road.length / VELOCITY
    steady = simulate(car, road, VELOCITY, run_in + period, DT, method="exact", designs=designs)
    steady_rms = np.column_stack([steady.rms(start=run_in)[name] for name in OBJECTIVES])
    print(
        f"  Check: (c) over one road period ({period:g} s) after a {run_in:g} s run-in differs "
        f"from (d) by at most {np.max(np.abs(steady_rms / objectives_d - 1.0)):.1e}."
    )

    reference = per_design["(a) scipy solve_ivp RK45, loop"]
    speed_d = reference / per_design["(d) frequency domain, batch"]
    agreement_c = np.max(np.abs(objectives_c[:timed] / objectives_a - 1.0))
    ok_d, ok_c = speed_d >= SPEED_TARGET_D, agreement_c <= AGREEMENT_TARGET_C
    print()
    print(
        f"target (d) >= {SPEED_TARGET_D:g}x faster than (a): {speed_d:.0f}x  "
        f"{'PASS' if ok_d else 'FAIL'}"
    )
    print(
        f"target (c) within {AGREEMENT_TARGET_C:g} of (a): {agreement_c:.2e}  "
        f"{'PASS' if ok_c else 'FAIL'}"
    )
    return 0 if ok_c and ok_d else 1


if __name__ == "__main__":
    sys.exit(main())
