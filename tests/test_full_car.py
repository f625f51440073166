"""The 7-DOF full car: its matrices against a derivation written out here, its symmetric limit
against the half-car, roll on a two-track road, and every solver, the optimizer and the
command line on it (issue #21)."""

from __future__ import annotations

import numpy as np
import pytest

from suspension import HalfCar, RandomRoad, rms_response, simulate
from suspension.full_car import FullCar
from suspension.problem import SuspensionProblem
from suspension.road import HarmonicRoad, TwoTrackRandomRoad, TwoTrackRoad

CAR = FullCar(ms=950.0, Iy=700.0, Ix=320.0, m1=40.0, m2=50.0, a=1.1, b=1.4, tw=1.6)
CAR = CAR.replace(k1=180_000.0, k2=200_000.0, k3=9500.0, k4=12_000.0, c1=900.0, c2=700.0)
SHORT = dict(length=60.0, max_wavelength=20.0, min_wavelength=0.5)


def hand_matrices(c: FullCar):
    """M, C, K, F from the energies, entry by entry (not from the package's loop).

    T = (ms zs'^2 + Iy th'^2 + Ix ph'^2 + m1 (z1l'^2 + z1r'^2) + m2 (z2l'^2 + z2r'^2)) / 2
    V = sum over corners k (zs + l th + s ph - zw)^2 / 2 + tyres kt (zw - q)^2 / 2, l = a | -b,
    s = +h | -h with h = tw / 2; the same with the dampers for the Rayleigh function.
    """
    a, b, h = c.a, c.b, c.tw / 2
    M = np.diag([c.ms, c.Iy, c.Ix, c.m1, c.m1, c.m2, c.m2])

    def suspension(front, rear):
        f, r = front, rear
        X = np.zeros((7, 7))
        X[0, 0] = 2 * f + 2 * r
        X[0, 1] = X[1, 0] = 2 * a * f - 2 * b * r
        X[0, 2] = X[2, 0] = 0.0  # left and right cancel
        X[1, 1] = 2 * a**2 * f + 2 * b**2 * r
        X[1, 2] = X[2, 1] = 0.0
        X[2, 2] = 2 * h**2 * (f + r)
        for wheel, rate, lever, side in (
            (3, f, a, h),
            (4, f, a, -h),
            (5, r, -b, h),
            (6, r, -b, -h),
        ):
            X[wheel, wheel] = rate
            X[0, wheel] = X[wheel, 0] = -rate
            X[1, wheel] = X[wheel, 1] = -rate * lever
            X[2, wheel] = X[wheel, 2] = -rate * side
        return X

    K = suspension(c.k3, c.k4)
    K[3, 3] += c.k1
    K[4, 4] += c.k1
    K[5, 5] += c.k2
    K[6, 6] += c.k2
    C = suspension(c.c1, c.c2)
    F = np.zeros((7, 4))
    F[3, 0] = F[4, 1] = c.k1
    F[5, 2] = F[6, 3] = c.k2
    return M, C, K, F


def test_matrices_match_the_derivation_from_the_energies():
    for mine, expected in zip(CAR.matrices(), hand_matrices(CAR)):
        np.testing.assert_allclose(mine, expected, rtol=1e-12, atol=1e-9)
    assert CAR.input_positions() == ((0, 0.0), (1, 0.0), (0, 2.5), (1, 2.5))


def test_outputs_are_the_corner_travels_and_tyre_loads():
    S0, S1, S2, D = CAR.output_matrices()
    z = np.array([0.01, 0.002, -0.003, 0.004, -0.001, 0.002, 0.0005])
    q = np.array([0.001, -0.002, 0.003, 0.0])
    y = dict(zip(CAR.outputs, S0 @ z + D @ q))
    h = CAR.tw / 2
    assert y["travel_front_left"] == pytest.approx(z[0] + CAR.a * z[1] + h * z[2] - z[3])
    assert y["travel_rear_right"] == pytest.approx(z[0] - CAR.b * z[1] - h * z[2] - z[6])
    assert y["tyre_force_front_right"] == pytest.approx(CAR.k1 * (q[1] - z[4]))
    assert y["roll"] == z[2] and not S1.any()
    assert S2[CAR.outputs.index("roll_acceleration"), 2] == 1.0


def equivalent_half_car(c: FullCar) -> HalfCar:
    """The half-car whose axles are the full car's two corners together."""
    return HalfCar(
        ms=c.ms,
        Iy=c.Iy,
        m1=2 * c.m1,
        m2=2 * c.m2,
        a=c.a,
        b=c.b,
        k1=2 * c.k1,
        k2=2 * c.k2,
        k3=2 * c.k3,
        k4=2 * c.k4,
        c1=2 * c.c1,
        c2=2 * c.c2,
    )


@pytest.mark.parametrize(
    "road",
    [RandomRoad(**SHORT), TwoTrackRandomRoad(**SHORT, coherence="identical")],
    ids=["one track", "identical tracks"],
)
def test_the_symmetric_limit_is_the_half_car_to_1e_12(road):
    full = rms_response(CAR, road, 20.0)
    half = rms_response(equivalent_half_car(CAR), road, 20.0)
    for name in ("body_displacement", "pitch", "body_acceleration", "pitch_acceleration"):
        assert full[name] == pytest.approx(half[name], rel=1e-12, abs=0.0), name
    for side in ("left", "right"):
        for axle in ("front", "rear"):
            assert full[f"travel_{axle}_{side}"] == pytest.approx(half[f"travel_{axle}"], rel=1e-12)
            assert 2 * full[f"tyre_force_{axle}_{side}"] == pytest.approx(
                half[f"tyre_force_{axle}"], rel=1e-12
            )
    assert full["roll"] == 0.0 and full["roll_acceleration"] == 0.0
    # every half-car mode is a full-car mode (the other three are roll and the wheels' roll)
    frequencies = CAR.natural_frequencies()
    for f in equivalent_half_car(CAR).natural_frequencies():
        assert np.min(np.abs(frequencies - f)) < 1e-9 * f


def test_roll_is_excited_by_two_different_tracks_and_only_then():
    designs = np.array([[9000.0, 11000.0, 800.0, 750.0], [14000.0, 8000.0, 1200.0, 500.0]])
    two = rms_response(CAR, TwoTrackRandomRoad(**SHORT), 20.0, designs=designs)
    same = rms_response(
        CAR, TwoTrackRandomRoad(**SHORT, coherence="identical"), 20.0, designs=designs
    )
    assert np.all(two["roll_acceleration"] > 0.1) and np.all(same["roll_acceleration"] == 0.0)
    # a generic pair of tracks too, and a half-car on it meets the left one
    left, right = (
        HarmonicRoad([0.1, 0.5], [0.01, 0.002], [0.0, 1.0]),
        HarmonicRoad([0.1, 0.7], [0.01, 0.001], [0.5, 2.0]),
    )
    pair = rms_response(CAR, TwoTrackRoad(left, right), 15.0)
    assert pair["roll_acceleration"] > 0.0
    assert rms_response(HalfCar(), TwoTrackRoad(left, right), 15.0) == rms_response(
        HalfCar(), left, 15.0
    )


def test_the_frequency_domain_roll_is_the_sum_over_both_tracks_harmonics():
    # independent: one harmonic per track, the response built from the frequency-response
    # matrix of each input alone
    n, v = 0.3, 18.0
    left = HarmonicRoad([n], [0.01], [0.2])
    right = HarmonicRoad([n], [0.006], [1.5])
    f = n * v
    H = CAR.frequency_response_matrix([f])[0]  # (outputs, inputs) per metre under each tyre
    delay = (CAR.a + CAR.b) / v
    amplitude = {0: 0.01 * np.exp(0.2j), 1: 0.006 * np.exp(1.5j)}
    q = np.array(
        [
            amplitude[track] * np.exp(-2j * np.pi * f * offset / v)
            for track, offset in CAR.input_positions()
        ]
    )
    expected = np.abs(H @ q) / np.sqrt(2)
    got = rms_response(CAR, TwoTrackRoad(left, right), v)
    for row, name in enumerate(CAR.outputs):
        assert got[name] == pytest.approx(expected[row], rel=1e-10, abs=1e-18), name
    assert delay > 0


def test_every_time_domain_method_rolls_the_car_as_the_frequency_domain_says():
    road = TwoTrackRandomRoad(length=20.0, max_wavelength=10.0, min_wavelength=1.0)
    v = 20.0
    steady = rms_response(CAR, road, v)["roll_acceleration"]
    period = road.length / v
    for method in ("exact", "rk45", "scipy"):
        run = simulate(CAR, road, v, 2 * period + 1.5, 0.002, method=method)
        roll = run.rms(start=1.5)["roll_acceleration"]
        assert roll == pytest.approx(steady, rel=0.02), method
    same = TwoTrackRandomRoad(length=40.0, max_wavelength=10.0, coherence="identical")
    run = simulate(CAR, same, v, 1.0, 0.002, method="exact")
    np.testing.assert_array_equal(run.road[:, 0], run.road[:, 1])  # the same heights, and so
    bounce = np.abs(run["body_acceleration"]).max()  # no roll but round-off in the matrix powers
    assert np.abs(run["roll_acceleration"]).max() < 1e-14 * bounce


def test_batched_designs_in_the_time_domain():
    road = TwoTrackRandomRoad(length=40.0, max_wavelength=10.0, min_wavelength=1.0)
    designs = np.array([[9000.0, 11000.0, 800.0, 750.0], [14000.0, 8000.0, 1200.0, 500.0]])
    batch = simulate(CAR, road, 20.0, 1.5, 0.002, method="rk45", designs=designs)
    exact = simulate(CAR, road, 20.0, 1.5, 0.002, method="exact", designs=designs)
    for i, design in enumerate(designs):
        alone = simulate(CAR.with_design(design), road, 20.0, 1.5, 0.002, method="rk45")
        peak = np.abs(alone["roll_acceleration"]).max()
        assert (
            np.abs(batch["roll_acceleration"][i] - alone["roll_acceleration"]).max() < 1e-4 * peak
        )
        assert (
            np.abs(exact["roll_acceleration"][i] - alone["roll_acceleration"]).max() < 0.02 * peak
        )


def test_the_optimizer_tunes_the_full_car_with_a_travel_limit_on_all_four_corners():
    problem = SuspensionProblem(car=CAR, road=TwoTrackRandomRoad(**SHORT), travel_limit=0.02)
    assert problem.limited == CAR.travel_outputs and len(problem.limited) == 4
    for algorithm in ("nsga2", "random"):
        result = problem.optimize(12, 3, seed=1, algorithm=algorithm)
        assert result.F.shape[1] == 3 and result.X.shape[1] == 4
        assert np.all((result.X >= problem.bounds[:, 0]) & (result.X <= problem.bounds[:, 1]))
    # the default bounds give each corner's share of the body a ride frequency of 0.7-1.6 Hz
    front = CAR.ms * CAR.b / (2 * (CAR.a + CAR.b))
    low, high = problem.bounds[0]
    assert np.sqrt(low / front) / (2 * np.pi) == pytest.approx(0.7)
    assert np.sqrt(high / front) / (2 * np.pi) == pytest.approx(1.6)


# ------------------------------------------------------------------------------ command line


def test_evaluate_the_full_car_on_two_tracks_and_on_one(capsys):
    from suspension import cli

    assert cli.main(["evaluate", "--car", "full"]) == 0
    out = capsys.readouterr().out
    assert "two tracks 1.5 m apart (isotropic)" in out
    roll = float(out.split("roll_acceleration")[1].split()[0])
    expected = rms_response(FullCar(), TwoTrackRandomRoad(), 20.0)["roll_acceleration"]
    assert roll == pytest.approx(expected, rel=1e-5) and roll > 0.0
    assert "design: k3 = 9000 N/m, k4 = 11000 N/m, c1 = 800 N s/m, c2 = 750 N s/m" in out
    assert cli.main(["evaluate", "--car", "full", "--road", "random"]) == 0
    assert float(capsys.readouterr().out.split("roll_acceleration")[1].split()[0]) == 0.0


@pytest.mark.parametrize("algorithm", ["nsga2", "random"])
def test_optimize_the_full_car_and_resume_it(algorithm, tmp_path, monkeypatch):
    from suspension import cli, results

    arguments = ["optimize", "--car", "full", "--algorithm", algorithm]
    arguments += ["--pop-size", "8", "--generations", "4", "--no-progress", "--length", "60"]
    arguments += ["--max-wavelength", "20", "--travel-limit", "0.02"]
    whole = tmp_path / "whole"
    whole.mkdir()
    assert cli.main([*arguments, "--output", str(whole / "r.txt")]) == 0
    real_add = results.RunFiles.add

    def interrupt(self, generation):
        real_add(self, generation)
        if generation.number == 2:
            raise KeyboardInterrupt

    with monkeypatch.context() as patch:
        patch.setattr(results.RunFiles, "add", interrupt)
        with pytest.raises(SystemExit):
            cli.main([*arguments, "--output", str(tmp_path / "r.txt")])
    assert cli.main([*arguments, "--output", str(tmp_path / "r.txt"), "--resume"]) == 0
    assert (tmp_path / "r.txt").read_bytes() == (whole / "r.txt").read_bytes()
    fronts, objectives, variables = results.read_text(tmp_path / "r.txt")
    assert objectives == list(FullCar.default_objectives) and variables == ["k3", "k4", "c1", "c2"]
    record = results.read_json(tmp_path / "r.json")
    assert record["settings"]["car"] == "full" and record["settings"]["road"] == "two-track"
    assert record["settings"]["tw"] == 1.5 and record["settings"]["algorithm"] == algorithm
    assert "travel_rear_right" in record["constraint"]
