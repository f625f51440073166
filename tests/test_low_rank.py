"""The rational form of many designs (suspension.low_rank), against direct complex solves."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from suspension import comfort, low_rank
from suspension.frequency import _input_phasors, batched_frequency_response, rms_response
from suspension.half_car import HalfCar
from suspension.quarter_car import QuarterCar
from suspension.road import RandomRoad
from suspension.seated_car import SeatedHalfCar

RANGES = {
    "k1": (96e3, 384e3),
    "k2": (96e3, 384e3),
    "k3": (5e3, 6e4),
    "k4": (5e3, 6e4),
    "c1": (200.0, 5e3),
    "c2": (200.0, 5e3),
    "k_seat": (2e4, 2e5),
    "c_seat": (100.0, 3e3),
    "ks": (5e3, 6e4),
    "cs": (100.0, 5e3),
    "kt": (96e3, 384e3),
    "ms": (800.0, 1400.0),
}


def random_designs(parameters, count, seed=0):
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(*RANGES[name], count) for name in parameters])


def direct_responses(vehicle, omega, velocity, rows):
    """Every design and frequency by numpy.linalg.solve on the full dynamic stiffness."""
    Q = np.exp(-1j * omega[None, :] * (vehicle.input_offsets[0][:, None] / velocity))  # (m, H)
    w = omega[None, :, None, None]
    A = vehicle.K[:, None] - w**2 * vehicle.M[:, None] + 1j * w * vehicle.C[:, None]
    b = np.einsum("dnm,mh->dhn", vehicle.F, Q)
    Z = np.linalg.solve(A, b[..., None])[..., 0]  # (N, H, n)
    W = omega[None, :, None]
    out = []
    for row in rows:
        G = vehicle.S0[:, None, row] + 1j * W * vehicle.S1[:, None, row]
        G = G - W**2 * vehicle.S2[:, None, row]  # (N, H, n)
        out.append(np.einsum("dhn,dhn->dh", G, Z) + np.einsum("dm,mh->dh", vehicle.D[:, row], Q))
    return np.array(out)  # (R, N, H)


def rational_responses(vehicle, omega, velocity, rows, max_parameters=low_rank.MAX_PARAMETERS):
    form = low_rank.rank_one_form(vehicle, max_parameters)
    assert form is not None
    Q = _input_phasors(omega, vehicle.delays(velocity))[0]
    denominator, numerators = low_rank.coefficients(form, omega, Q, rows)
    values, doubtful = low_rank.evaluate(form, denominator, numerators, "complex")
    assert not np.any(doubtful)
    return values


CASES = [
    (HalfCar(), ("k1", "k2")),
    (HalfCar(), ("c1", "c2")),
    (HalfCar(), ("k3", "c1")),
    (HalfCar(), ("ms",)),
    (SeatedHalfCar(), ("k_seat", "c_seat")),
    (QuarterCar(), ("ks", "cs")),
    (HalfCar(), ("k3", "k4", "c1", "c2")),  # the algebra for four parameters
    (HalfCar(), ("k1", "k2", "k3", "c2")),
    (SeatedHalfCar(), ("k3", "c2", "k_seat")),
]


@pytest.mark.parametrize(
    ("car", "parameters"),
    CASES,
    ids=lambda x: "-".join(x) if isinstance(x, tuple) else type(x).__name__,
)
def test_the_rational_form_equals_a_direct_solve(car, parameters):
    vehicle = car.vehicle(random_designs(parameters, 80), parameters)
    form = low_rank.rank_one_form(vehicle, max_parameters=4)
    rows = [r for r in range(len(vehicle.outputs)) if form.fixed[r]]
    omega = 2.0 * np.pi * np.geomspace(0.05, 80.0, 300)
    got = rational_responses(vehicle, omega, 20.0, rows, max_parameters=4)
    expected = direct_responses(vehicle, omega, 20.0, rows)
    scale = np.abs(expected).max(axis=2, keepdims=True)
    assert np.abs(got - expected).max() > 0.0  # two computations, not one
    assert np.all(np.abs(got - expected) <= 1e-11 * scale)


def test_which_outputs_have_a_fixed_map():
    vehicle = HalfCar().vehicle(random_designs(("k1", "k2"), 20), ("k1", "k2"))
    form = low_rank.rank_one_form(vehicle)
    fixed = dict(zip(vehicle.outputs, form.fixed))
    # the tyre forces k1 (q1 - z1) and k2 (q2 - z2) change with the tyres; the rest do not
    assert not fixed["tire_force_front"] and not fixed["tire_force_rear"]
    assert all(fixed[name] for name in vehicle.outputs if not name.startswith("tire_force"))


def test_a_tyre_is_a_rank_one_change_of_its_wheel():
    car = HalfCar()
    vehicle = car.vehicle(random_designs(("k1", "k2"), 20), ("k1", "k2"))
    form = low_rank.rank_one_form(vehicle)
    z1, z2 = car.coordinates.index("z1"), car.coordinates.index("z2")
    for k, (wheel, road_input) in enumerate(((z1, 0), (z2, 1))):
        dK = np.outer(form.u[k], form.wK[k])
        expected = np.zeros_like(dK)
        expected[wheel, wheel] = 1.0  # N/m per N/m
        assert np.allclose(dK, expected, rtol=0, atol=1e-14)
        dF = np.outer(form.u[k], form.f[k])
        assert dF[wheel, road_input] == pytest.approx(1.0, abs=1e-14)
        assert np.count_nonzero(np.abs(dF) > 1e-14) == 1
        assert np.all(form.wC[k] == 0) and np.all(form.wM[k] == 0)
    # the base design is the mean of the designs
    assert np.allclose(form.changes.mean(axis=0), 0.0, atol=1e-9)


@pytest.mark.parametrize(
    ("parameters", "count", "why"),
    [
        (("a",), 40, "a lever arm enters the matrices as a^2: not affine"),
        (("k1", "k2", "k3"), 200, "three parameters: more than MAX_PARAMETERS"),
        (("k1", "k2"), 15, "fewer designs than 2^(p + 2)"),
    ],
)
def test_no_rational_form(parameters, count, why):
    ranges = dict(RANGES, a=(0.8, 1.4))
    rng = np.random.default_rng(1)
    designs = np.column_stack([rng.uniform(*ranges[name], count) for name in parameters])
    assert low_rank.rank_one_form(HalfCar().vehicle(designs, parameters)) is None, why


def test_a_design_column_that_does_not_vary_is_no_parameter():
    designs = random_designs(("k1", "k2"), 30)
    designs[:, 1] = 192_000.0
    form = low_rank.rank_one_form(HalfCar().vehicle(designs, ("k1", "k2")))
    assert form.u.shape[0] == 1


def test_minors_and_monomials_by_brute_force():
    rng = np.random.default_rng(3)
    for q in range(1, 6):
        matrices = rng.normal(size=(7, q, q)) + 1j * rng.normal(size=(7, q, q))
        assert np.allclose(low_rank._determinant(matrices), np.linalg.det(matrices), atol=1e-12)
        minors = low_rank._principal_minors(matrices, with_last=False)
        bordered = low_rank._principal_minors(matrices, with_last=True)
        p = q - 1
        for position, subset in enumerate(low_rank.subsets(q)):
            index = list(subset)
            expected = np.linalg.det(matrices[:, index][:, :, index]) if index else 1.0
            assert np.allclose(minors[position], expected, atol=1e-12)
        for position, subset in enumerate(low_rank.subsets(p)):
            index = list(subset) + [q - 1]
            expected = np.linalg.det(matrices[:, index][:, :, index])
            assert np.allclose(bordered[position], expected, atol=1e-12)
    changes = rng.normal(size=(5, 3))
    mono = low_rank.monomials(changes)
    for position, subset in enumerate(low_rank.subsets(3)):
        assert np.allclose(mono[:, position], np.prod(changes[:, list(subset)], axis=1))
    assert low_rank.subsets(2) == [(), (0,), (1,), (0, 1)]


def loop_of_single_designs(car, designs, parameters, function):
    return [function(car.with_design(row, parameters)) for row in designs]


def test_rms_of_1000_tyre_designs_equals_the_loop():
    car, parameters = HalfCar(), ("k1", "k2")
    designs = random_designs(parameters, 1000, seed=5)
    road = RandomRoad(length=200.0, roughness="C", velocity=20.0, seed=2)
    weighting = comfort.wk_outputs(("body_acceleration",))
    batched = rms_response(car, road, designs=designs, parameters=parameters, weighting=weighting)
    assert low_rank.rank_one_form(car.vehicle(designs, parameters)) is not None
    loop = loop_of_single_designs(
        car, designs, parameters, lambda c: rms_response(c, road, weighting=weighting)
    )
    for name, values in batched.items():  # the tyre forces by elimination, the rest rational
        expected = np.array([row[name] for row in loop])
        assert np.max(np.abs(values / expected - 1.0)) <= 1e-12, name


def test_frequency_response_of_seat_designs_equals_the_loop():
    car, parameters = SeatedHalfCar(), ("k_seat", "c_seat")
    designs = random_designs(parameters, 40, seed=6)
    f = np.geomspace(0.1, 50.0, 120)
    batched = batched_frequency_response(car, f, 15.0, designs=designs, parameters=parameters)
    loop = loop_of_single_designs(
        car, designs, parameters, lambda c: batched_frequency_response(c, f, 15.0)
    )
    for name, values in batched.items():
        expected = np.array([row[name] for row in loop])
        scale = np.abs(expected).max(axis=1, keepdims=True)
        assert np.all(np.abs(values - expected) <= 1e-12 * scale), name


def test_an_undamped_resonance_is_recomputed_by_elimination():
    """Designs without a damper, driven at one of their own natural frequencies: the rational
    form's denominator cancels there, the designs are flagged and redone."""
    car, parameters = QuarterCar(), ("ks", "cs")
    designs = random_designs(parameters, 16, seed=7)
    designs[:3, 1] = 0.0  # three designs without a damper
    resonant = [car.replace(ks=ks, cs=0.0).natural_frequencies()[0] for ks in designs[:3, 0]]
    f = np.concatenate([np.geomspace(0.2, 30.0, 40), resonant])
    vehicle = car.vehicle(designs, parameters)
    form = low_rank.rank_one_form(vehicle)
    omega = 2.0 * np.pi * f
    rows = [vehicle.outputs.index("travel")]
    Q = _input_phasors(omega, vehicle.delays(None))[0]
    _, doubtful = low_rank.evaluate(form, *low_rank.coefficients(form, omega, Q, rows), "complex")
    assert doubtful[:3].all() and not doubtful[3:].any()
    batched = batched_frequency_response(car, f, designs=designs, parameters=parameters)
    for d, row in enumerate(designs):
        single = batched_frequency_response(car.with_design(row, parameters), f)
        for name, values in batched.items():
            assert np.allclose(values[d], single[name], rtol=1e-10, atol=0), (d, name)


def test_every_pair_of_half_car_parameters_matches_the_loop():
    car = HalfCar()
    road = RandomRoad(length=100.0, roughness="C", velocity=25.0, seed=3)
    for parameters in itertools.combinations(("k1", "k2", "k3", "k4", "c1", "c2"), 2):
        designs = random_designs(parameters, 20, seed=len(parameters[0]))
        batched = rms_response(car, road, designs=designs, parameters=parameters)
        for d in (0, 7, 19):
            single = rms_response(car.with_design(designs[d], parameters), road)
            for name in batched:
                assert batched[name][d] == pytest.approx(single[name], rel=1e-12), parameters
