"""Benchmark: RMS responses of many half-car designs on a 1000-harmonic road.

Times ``rms_response(car, road, designs=...)`` (every design solved together, vectorized) against
a Python loop of single-design calls, and against the same batch solved by ``numpy.linalg.solve``
(one LAPACK call per 4x4 system), side by side in one run, and prints the ratios: first for 100
suspension designs ``(k3, k4, c1, c2)`` (batched elimination), then for 1000 tyre designs
``(k1, k2)`` (``parameters=("k1", "k2")``: two rank-one changes, so the rational form of
``suspension.low_rank``), which must match the loop to 1e-12 and be at least 20 times faster.
Run with ``python bench/rms_response.py`` (``--designs``, ``--tyre-designs`` and ``--repeats`` to
change the size).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from suspension.frequency import rms_response
from suspension.half_car import HALF_CAR_OUTPUTS, HalfCar
from suspension.objectives import objective_matrix
from suspension.problem import SuspensionProblem
from suspension.road import RandomRoad


def median_time(function, repeats: int) -> float:
    """Median wall-clock time of ``function()`` over ``repeats`` runs, s (after one warm-up)."""
    function()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def rms_with_lapack(car, road, designs) -> dict[str, np.ndarray]:
    """The same RMS values with a plain ``numpy.linalg.solve`` on (N, H, 4, 4) matrices."""
    vehicle = car.vehicle(designs)
    M, C, K, F = vehicle.M[0], vehicle.C, vehicle.K, vehicle.F[0]
    S0, _, S2, D = car.output_matrices()
    n, a = road.complex_amplitudes()
    omega = 2.0 * np.pi * n * road.velocity
    delay = (car.a + car.b) / road.velocity
    Q = np.stack([np.ones_like(omega), np.exp(-1j * omega * delay)])  # (2, H)
    w = omega[None, :, None, None]
    dynamic = K[:, None] - w**2 * M + 1j * w * C[:, None]  # (N, H, 4, 4)
    forcing = np.broadcast_to((F @ Q).T[None, :, :, None], dynamic.shape[:-1] + (1,))
    Z = np.linalg.solve(dynamic, forcing)[..., 0]  # (N, H, 4)
    Y = np.einsum("pj,nhj->pnh", S0, Z) - omega**2 * np.einsum("pj,nhj->pnh", S2, Z)
    Y = Y + (D @ Q)[:, None, :]
    power = np.abs(a) ** 2 / 2.0
    return dict(zip(HALF_CAR_OUTPUTS, np.sqrt(np.abs(Y) ** 2 @ power)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=100)
    parser.add_argument("--tyre-designs", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=15)
    args = parser.parse_args()

    car = HalfCar()
    # Harmonics at every 1/1000 cycle/m from 1/1000 to 1 cycle/m: exactly 1000 of them.
    road = RandomRoad(
        length=1000.0,
        step=0.1,
        roughness="C",
        min_wavelength=1.0,
        max_wavelength=1000.0,
        velocity=20.0,
        seed=1,
    )
    rng = np.random.default_rng(0)
    designs = np.column_stack(
        [
            rng.uniform(10_000, 40_000, args.designs),  # k3, N/m
            rng.uniform(10_000, 40_000, args.designs),  # k4, N/m
            rng.uniform(500, 4_000, args.designs),  # c1, N s/m
            rng.uniform(500, 4_000, args.designs),  # c2, N s/m
        ]
    )
    variants = [car.with_design(row) for row in designs]

    def batched():
        return rms_response(car, road, designs=designs)

    def loop():
        return [rms_response(variant, road) for variant in variants]

    def lapack():
        return rms_with_lapack(car, road, designs)

    batch_result, loop_result, lapack_result = batched(), loop(), lapack()
    worst_loop = max(
        float(np.max(np.abs(batch_result[name] / [r[name] for r in loop_result] - 1.0)))
        for name in batch_result
    )
    worst_lapack = max(
        float(np.max(np.abs(batch_result[name] / lapack_result[name] - 1.0)))
        for name in batch_result
    )
    t_batch = median_time(batched, args.repeats)
    t_loop = median_time(loop, max(3, args.repeats // 3))
    t_lapack = median_time(lapack, max(3, args.repeats // 3))
    print(f"rms_response: {args.designs} designs x {len(road)} harmonics, 8 outputs")
    print(f"  batched (vectorized):        {t_batch * 1e3:8.2f} ms  (median of {args.repeats})")
    print(
        f"  loop of single designs:      {t_loop * 1e3:8.2f} ms   ratio {t_loop / t_batch:5.1f}x"
        f"   (largest relative difference {worst_loop:.1e})"
    )
    print(
        f"  same batch, numpy.linalg:    {t_lapack * 1e3:8.2f} ms"
        f"   ratio {t_lapack / t_batch:5.1f}x"
        f"   (largest relative difference {worst_lapack:.1e})"
    )
    tyres(car, road, rng, args.tyre_designs, args.repeats)


def tyres(car, road, rng, count: int, repeats: int) -> None:
    """Tyre stiffnesses batched like any other parameter, against the loop over single cars.

    The loop is what the optimization problem did before tyres could be batched: one
    ``objective_matrix`` call per design on a car with that design's ``k1, k2``. Both are timed
    on the bench road (1000 harmonics) and on the optimization problem's own default road (an
    ISO 8608 class C road at 20 m/s, 496 harmonics), for the paper's three objectives.
    """
    designs = np.column_stack(
        [rng.uniform(96_000, 384_000, count), rng.uniform(96_000, 384_000, count)]  # k1, k2, N/m
    )
    variants = [car.replace(k1=k1, k2=k2) for k1, k2 in designs]
    for label, chosen in (("bench road", road), ("problem road", SuspensionProblem().road)):

        def batched():
            return objective_matrix(designs, car, chosen, parameters=("k1", "k2"))

        def loop():
            return np.vstack([objective_matrix(v.design[None], v, chosen) for v in variants])

        worst = float(np.max(np.abs(batched() / loop() - 1.0)))
        t_batch = median_time(batched, max(3, repeats // 3))
        t_loop = median_time(loop, 3)
        ratio = t_loop / t_batch
        print(
            f"objective_matrix: {count} tyre designs (k1, k2) x {len(chosen)} harmonics "
            f"({label}), 3 objectives"
        )
        print(f"  batched (parameters=k1,k2):  {t_batch * 1e3:8.2f} ms")
        print(
            f"  loop of single designs:      {t_loop * 1e3:8.2f} ms   ratio {ratio:5.1f}x"
            f"   (largest relative difference {worst:.1e})"
        )
        ok = ratio >= 20.0 and worst <= 1e-12
        print(f"  target >= 20x and <= 1e-12: {'PASS' if ok else 'FAIL'}")


if __name__ == "__main__":
    main()
