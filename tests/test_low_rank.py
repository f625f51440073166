"""The rational form of many designs (suspension.low_rank), against direct complex solves.

The references are written here from the description's ``M, C, K, F`` and output maps
(``numpy.linalg.solve`` per design and frequency), never from the package's solvers.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from suspension import comfort, low_rank
from suspension.frequency import _input_phasors, batched_frequency_response, rms_response
from suspension.half_car import HalfCar
from suspension.problem import SuspensionProblem
from suspension.quarter_car import QuarterCar
from suspension.road import RandomRoad
from suspension.seated_car import SeatedHalfCar
from suspension.vehicle import LinearVehicle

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
    "Iy": (600.0, 1200.0),
    "m1": (30.0, 60.0),
    "m2": (30.0, 60.0),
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


def rational_responses(form, vehicle, omega, velocity, rows):
    Q = _input_phasors(omega, vehicle.delays(velocity))[0]
    denominator, numerators = low_rank.coefficients(form, omega, Q, rows)
    values, doubtful = low_rank.evaluate(form, denominator, numerators, "complex")
    assert not np.any(doubtful)
    return values


def any_form(vehicle, group=True):
    """The form whatever the number of terms and designs (the algebra, not the dispatch)."""
    return low_rank.low_rank_form(vehicle, max_terms=10**4, group=group, designs_per_term=1)


CASES = [
    (HalfCar(), ("k1", "k2")),
    (HalfCar(), ("c1", "c2")),
    (HalfCar(), ("k3", "c1")),
    (HalfCar(), ("ms",)),
    (HalfCar(), ("k1", "m1")),  # a tyre and its wheel: one row of the equations
    (SeatedHalfCar(), ("k_seat", "c_seat")),
    (QuarterCar(), ("ks", "cs")),
    (HalfCar(), ("k3", "k4", "c1", "c2")),  # the paper's four: rank two
    (HalfCar(), ("c2", "k3", "k4", "c1")),
    (HalfCar(), ("k1", "k2", "k3", "c2")),
    (HalfCar(), ("k3", "k4", "c1", "c2", "k1", "k2")),
    (HalfCar(), ("k3", "k4", "k1", "k2", "ms", "Iy")),  # six single ones: 64 terms
    (SeatedHalfCar(), ("k3", "c2", "k_seat")),
    (SeatedHalfCar(), ("k3", "c1", "k_seat", "c_seat")),
]


@pytest.mark.parametrize("group", [True, False], ids=["grouped", "each-alone"])
@pytest.mark.parametrize(
    ("car", "parameters"),
    CASES,
    ids=lambda x: "-".join(x) if isinstance(x, tuple) else type(x).__name__,
)
def test_the_rational_form_equals_a_direct_solve(car, parameters, group):
    vehicle = car.vehicle(random_designs(parameters, 80), parameters)
    form = any_form(vehicle, group)
    rows = [r for r in range(len(vehicle.outputs)) if form.fixed[r]]
    omega = 2.0 * np.pi * np.geomspace(0.05, 80.0, 300)
    got = rational_responses(form, vehicle, omega, 20.0, rows)
    expected = direct_responses(vehicle, omega, 20.0, rows)
    scale = np.abs(expected).max(axis=2, keepdims=True)
    assert np.abs(got - expected).max() > 0.0  # two computations, not one
    assert np.all(np.abs(got - expected) <= 1e-12 * scale)


@pytest.mark.parametrize(
    ("car", "parameters", "groups"),
    [
        (HalfCar(), ("k3", "k4", "c1", "c2"), ((0, 2), (1, 3))),
        (HalfCar(), ("c2", "k3", "k4", "c1"), ((0, 2), (1, 3))),
        (HalfCar(), ("k3", "k4"), ((0,), (1,))),
        (HalfCar(), ("k1", "m1", "k2"), ((0, 1), (2,))),
        (HalfCar(), ("k3", "k1", "c1", "ms"), ((0, 2), (1,), (3,))),
        (SeatedHalfCar(), ("k_seat", "c_seat", "k3"), ((0, 1), (2,))),
        (QuarterCar(), ("ks", "cs", "kt"), ((0, 1), (2,))),
    ],
)
def test_parameters_acting_through_one_vector_are_grouped(car, parameters, groups):
    form = any_form(car.vehicle(random_designs(parameters, 60), parameters))
    assert form.groups == groups
    for members in groups:
        for k in members:  # one column per group; each parameter's change is still its own
            assert np.array_equal(form.u[k], form.u[members[0]])
    assert len(low_rank.terms(groups)) == int(np.prod([1 + len(g) for g in groups]))


def test_the_paper_variables_change_the_dynamic_stiffness_by_rank_two():
    car = HalfCar()
    form = any_form(car.vehicle(random_designs(("k3", "k4", "c1", "c2"), 60)))
    front, rear = np.array([1.0, car.a, -1.0, 0.0]), np.array([1.0, -car.b, 0.0, -1.0])
    for (spring, damper), vector in zip(form.groups, (front, rear)):
        u = form.u[spring]
        assert np.allclose(u / u[0], vector, rtol=0, atol=1e-14)
        assert np.allclose(np.outer(u, form.wK[spring]), np.outer(vector, vector), atol=1e-12)
        assert np.allclose(np.outer(u, form.wC[damper]), np.outer(vector, vector), atol=1e-12)
    # at each frequency the change of K - w^2 M + j w C has rank two
    w = 7.0
    change = sum(
        d * np.outer(form.u[k], form.wK[k] + 1j * w * form.wC[k] - w**2 * form.wM[k])
        for k, d in enumerate(form.changes[3])
    )
    assert np.linalg.matrix_rank(change) == 2


def hand_made_vehicle(designs):
    """Three coordinates and no car: a spring p0 and a damper p1 along one vector v, a mass p2.

    ``K = K0 + p0 v v^T``, ``C = C0 + p1 v v^T``, ``M = diag(1, 2 + p2, 3)``, one input.
    """
    N = designs.shape[0]
    v = np.array([0.7, -1.3, 2.0])
    K0 = np.array([[900.0, -200.0, 0.0], [-200.0, 700.0, -100.0], [0.0, -100.0, 1500.0]])
    C0 = 0.01 * K0
    vv = np.outer(v, v)
    M = np.tile(np.diag([1.0, 2.0, 3.0]), (N, 1, 1))
    M[:, 1, 1] += designs[:, 2]
    S0 = np.tile(np.array([[1.0, 0.0, 0.0], [0.0, 1.0, -1.0]]), (N, 1, 1))
    return LinearVehicle(
        name="hand-made",
        coordinates=("x", "y", "z"),
        inputs=("q",),
        outputs=("x", "y_minus_z"),
        units=("m", "m"),
        comfort_outputs=(),
        parameters=("p0", "p1", "p2"),
        designs=designs,
        M=M,
        C=C0 + designs[:, 1, None, None] * vv,
        K=K0 + designs[:, 0, None, None] * vv,
        F=np.tile(np.array([[0.0], [0.0], [1500.0]]), (N, 1, 1)),
        S0=S0,
        S1=np.zeros((N, 2, 3)),
        S2=np.zeros((N, 2, 3)),
        D=np.zeros((N, 2, 1)),
        input_offsets=np.zeros((N, 1)),
    )


def test_groups_are_read_from_the_matrices_not_from_names():
    rng = np.random.default_rng(11)
    designs = np.column_stack(
        [rng.uniform(50.0, 400.0, 80), rng.uniform(0.5, 8.0, 80), rng.uniform(0.1, 2.0, 80)]
    )
    vehicle = hand_made_vehicle(designs)
    form = any_form(vehicle)
    assert form.groups == ((0, 1), (2,))
    omega = 2.0 * np.pi * np.geomspace(0.1, 30.0, 200)
    got = rational_responses(form, vehicle, omega, None, [0, 1])
    expected = direct_responses(vehicle, omega, 1.0, [0, 1])
    scale = np.abs(expected).max(axis=2, keepdims=True)
    assert np.all(np.abs(got - expected) <= 1e-12 * scale)


def test_which_outputs_have_a_fixed_map():
    vehicle = HalfCar().vehicle(random_designs(("k1", "k2"), 20), ("k1", "k2"))
    form = low_rank.rank_one_form(vehicle)
    fixed = dict(zip(vehicle.outputs, form.fixed))
    # the tyre forces k1 (q1 - z1) and k2 (q2 - z2) change with the tyres; the rest do not
    assert not fixed["tyre_force_front"] and not fixed["tyre_force_rear"]
    assert all(fixed[name] for name in vehicle.outputs if not name.startswith("tyre_force"))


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
def test_no_rank_one_form(parameters, count, why):
    ranges = dict(RANGES, a=(0.8, 1.4))
    rng = np.random.default_rng(1)
    designs = np.column_stack([rng.uniform(*ranges[name], count) for name in parameters])
    assert low_rank.rank_one_form(HalfCar().vehicle(designs, parameters)) is None, why


PAPER = ("k3", "k4", "c1", "c2")
EIGHT = ("k3", "k4", "c1", "c2", "k1", "k2", "m1", "m2")  # 3^4 = 81 terms
TEN = EIGHT + ("ms", "Iy")  # 3^4 2^2 = 324 terms


@pytest.mark.parametrize(
    ("parameters", "count", "why"),
    [
        (("a",), 40, "a lever arm enters the matrices as a^2: not affine"),
        (TEN, 1400, "324 terms: more than MAX_TERMS"),
        (PAPER, 9 * low_rank.DESIGNS_PER_TERM - 1, "fewer than DESIGNS_PER_TERM per term"),
    ],
)
def test_no_low_rank_form(parameters, count, why):
    ranges = dict(RANGES, a=(0.8, 1.4))
    rng = np.random.default_rng(1)
    designs = np.column_stack([rng.uniform(*ranges[name], count) for name in parameters])
    assert low_rank.low_rank_form(HalfCar().vehicle(designs, parameters)) is None, why


@pytest.mark.parametrize(
    ("parameters", "outputs", "rational"),
    [
        (PAPER, HalfCar.outputs, True),  # 9 terms x 9 polynomials
        (EIGHT, ("body_acceleration", "travel_front", "travel_rear"), True),  # 81 x 4 = 324
        (
            EIGHT,
            (
                "body_displacement",
                "pitch",
                "body_acceleration",
                "pitch_acceleration",
                "travel_front",
                "travel_rear",
            ),
            False,
        ),  # 81 x 7 = 567: elimination is faster
    ],
)
def test_the_form_is_used_where_it_pays(parameters, outputs, rational, monkeypatch):
    designs = random_designs(parameters, 400, seed=8)
    road = RandomRoad(length=50.0, roughness="C", velocity=20.0, seed=4)
    calls = count_rational_calls(monkeypatch)
    got = rms_response(HalfCar(), road, designs=designs, outputs=outputs, parameters=parameters)
    assert bool(calls) == rational
    vehicle = HalfCar().vehicle(designs, parameters)
    expected = direct_rms(vehicle, road, 20.0)
    for name in outputs:
        row = vehicle.outputs.index(name)
        assert np.max(np.abs(got[name] / expected[row] - 1.0)) <= 1e-12, name


def test_the_paper_variables_have_the_form_from_DESIGNS_PER_TERM_designs_per_term():
    vehicle = HalfCar().vehicle(random_designs(PAPER, 9 * low_rank.DESIGNS_PER_TERM))
    assert low_rank.low_rank_form(vehicle) is not None
    assert low_rank.rank_one_form(vehicle) is None  # four parameters alone: 16 terms


def test_a_design_column_that_does_not_vary_is_no_parameter():
    designs = random_designs(("k1", "k2"), 30)
    designs[:, 1] = 192_000.0
    form = low_rank.rank_one_form(HalfCar().vehicle(designs, ("k1", "k2")))
    assert form.u.shape[0] == 1


def test_minors_terms_and_monomials_by_brute_force():
    rng = np.random.default_rng(3)
    for q in range(1, 6):
        matrices = rng.normal(size=(7, q, q)) + 1j * rng.normal(size=(7, q, q))
        assert np.allclose(low_rank._determinant(matrices), np.linalg.det(matrices), atol=1e-12)
    matrices = rng.normal(size=(7, 6, 5)) + 1j * rng.normal(size=(7, 6, 5))
    index = [
        ([], []),
        ([3], [1]),
        ([0, 5], [4, 2]),
        ([1, 2, 4], [0, 1, 3]),
        ([0, 1, 2, 3], [0, 1, 2, 4]),
    ]
    minors = low_rank._minors(matrices, index)
    assert np.all(minors[0] == 1.0)
    for position, (rows, columns) in enumerate(index[1:], start=1):
        expected = np.linalg.det(matrices[:, rows][:, :, columns])
        assert np.allclose(minors[position], expected, atol=1e-12)
    assert low_rank.subsets(2) == [(), (0,), (1,), (0, 1)]
    assert low_rank.terms(((0,), (1,))) == [(), (0,), (1,), (0, 1)]
    # the paper's groups (k3, c1) and (k4, c2): never two of one group in a term
    assert low_rank.terms(((0, 2), (1, 3))) == [
        (),
        (0,),
        (2,),
        (1,),
        (3,),
        (0, 1),
        (0, 3),
        (2, 1),
        (2, 3),
    ]
    changes = rng.normal(size=(5, 4))
    for groups in (((0,), (1,), (2,), (3,)), ((0, 2), (1, 3)), ((0, 1, 2), (3,))):
        mono = low_rank.monomials(changes, groups)
        for position, term in enumerate(low_rank.terms(groups)):
            assert np.allclose(mono[:, position], np.prod(changes[:, list(term)], axis=1))
    assert np.array_equal(
        low_rank.monomials(changes), low_rank.monomials(changes, ((0,), (1,), (2,), (3,)))
    )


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


@pytest.mark.parametrize("group", [True, False], ids=["grouped", "each-alone"])
def test_an_undamped_resonance_is_recomputed_by_elimination(group):
    """Designs without a damper, driven at one of their own natural frequencies: the rational
    form's denominator cancels there, the designs are flagged and redone."""
    car, parameters = QuarterCar(), ("ks", "cs")
    designs = random_designs(parameters, 16, seed=7)
    designs[:3, 1] = 0.0  # three designs without a damper
    resonant = [car.replace(ks=ks, cs=0.0).natural_frequencies()[0] for ks in designs[:3, 0]]
    f = np.concatenate([np.geomspace(0.2, 30.0, 40), resonant])
    vehicle = car.vehicle(designs, parameters)
    form = low_rank.low_rank_form(vehicle, group=group)
    assert form.groups == (((0, 1),) if group else ((0,), (1,)))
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


def direct_rms(vehicle, road, velocity, gains=None):
    """RMS of every output by direct solves: sqrt(sum_h |Y_h a_h|^2 / 2), (outputs, N)."""
    wavenumbers, amplitudes = road.complex_amplitudes()
    omega = 2.0 * np.pi * wavenumbers * velocity
    Y = direct_responses(vehicle, omega, velocity, range(len(vehicle.outputs)))
    gains = np.ones_like(omega) if gains is None else gains
    return np.sqrt(np.abs(Y * gains) ** 2 @ (np.abs(amplitudes) ** 2 / 2.0))


def count_rational_calls(monkeypatch):
    calls = []
    original = low_rank.evaluate

    def spy(form, *args, **kwargs):
        calls.append(form.groups)
        return original(form, *args, **kwargs)

    monkeypatch.setattr(low_rank, "evaluate", spy)
    return calls


def test_rms_of_1000_paper_designs_is_rational_and_equals_direct_solves(monkeypatch):
    """The optimizer's case: (k3, k4, c1, c2) within the problem's bounds on its road."""
    problem = SuspensionProblem()
    low, high = problem.bounds.T
    designs = low + (high - low) * np.random.default_rng(24).random((1000, 4))
    calls = count_rational_calls(monkeypatch)
    got = rms_response(problem.car, problem.road, problem.velocity, designs)
    assert calls == [((0, 2), (1, 3))]  # one rational evaluation, of rank two
    vehicle = problem.car.vehicle(designs)
    expected = direct_rms(vehicle, problem.road, problem.velocity)
    for r, name in enumerate(vehicle.outputs):
        assert np.max(np.abs(got[name] / expected[r] - 1.0)) <= 1e-12, name


def test_the_weighted_comfort_output_of_paper_designs_equals_direct_solves(monkeypatch):
    problem = SuspensionProblem()
    low, high = problem.bounds.T
    designs = low + (high - low) * np.random.default_rng(25).random((300, 4))
    weighting = comfort.wk_outputs(("body_acceleration",))
    calls = count_rational_calls(monkeypatch)
    got = rms_response(problem.car, problem.road, designs=designs, weighting=weighting)
    assert calls
    wavenumbers, _ = problem.road.complex_amplitudes()
    gains = comfort.wk_magnitude(wavenumbers * problem.velocity)
    vehicle = problem.car.vehicle(designs)
    expected = direct_rms(vehicle, problem.road, problem.velocity, gains)
    row = vehicle.outputs.index("body_acceleration")
    assert np.max(np.abs(got["body_acceleration_wk"] / expected[row] - 1.0)) <= 1e-12


def test_the_optimizer_evaluates_a_population_by_the_rational_form(monkeypatch):
    problem = SuspensionProblem()
    low, high = problem.bounds.T
    X = low + (high - low) * np.random.default_rng(26).random((200, 4))
    calls = count_rational_calls(monkeypatch)
    F = problem.evaluate(X)
    assert calls == [((0, 2), (1, 3))]
    vehicle = problem.car.vehicle(X)
    expected = direct_rms(vehicle, problem.road, problem.velocity)
    rows = [vehicle.outputs.index(name) for name in problem.objectives]
    assert np.max(np.abs(F / expected[rows].T - 1.0)) <= 1e-12
