"""The vehicle as data: descriptions of any designs, their state space, JSON and affine form."""

from __future__ import annotations

import json

import numpy as np
import pytest

from suspension import HalfCar, LinearVehicle, QuarterCar, SeatedHalfCar
from suspension.vehicle import MATRIX_NAMES, affine_description, as_vehicle, describe


def formed(description: dict, values) -> dict[str, np.ndarray]:
    """The matrices at ``values`` from a description, as a browser would form them."""
    change = np.asarray(values, dtype=float) - np.array(description["values"])
    return {
        key: np.array(description[key])
        + sum(c * np.array(d) for c, d in zip(change, description["d" + key]))
        for key in MATRIX_NAMES
    }


@pytest.mark.parametrize(
    "car, names, values",
    [
        (HalfCar(), ("k3", "k4", "c1", "c2"), (31_000.0, 9_500.0, 0.0, 4_200.0)),
        (HalfCar(), ("k1", "k2", "ms", "Iy"), (150_000.0, 260_000.0, 1_350.0, 1_400.0)),
        (QuarterCar(), ("ms", "mu", "ks", "cs", "kt"), (250.0, 60.0, 30_000.0, 800.0, 2.5e5)),
    ],
)
def test_description_forms_the_matrices_of_another_design(car, names, values):
    description = affine_description(car, names)
    other = car.replace(**dict(zip(names, values)))
    M, C, K, F = other.matrices()
    S0, S1, S2, D = other.output_matrices()
    expected = dict(zip(MATRIX_NAMES, (M, C, K, F, S0, S1, S2, D)))
    got = formed(description, values)
    for key in MATRIX_NAMES:
        np.testing.assert_allclose(got[key], expected[key], rtol=1e-13, atol=1e-9, err_msg=key)


def test_description_is_plain_json_with_names_and_offsets():
    car = HalfCar()
    description = json.loads(json.dumps(affine_description(car, ("k3",))))
    assert description["coordinates"] == ["zs", "theta", "z1", "z2"]
    assert description["inputs"] == ["q1", "q2"]
    assert description["input_offsets"] == [0.0, 2.5]
    assert description["outputs"][2] == "body_acceleration"
    assert description["values"] == [18_000.0]
    assert np.array(description["dK"]).shape == (1, 4, 4)
    assert QuarterCar().input_offsets == (0.0,)


@pytest.mark.parametrize("name", ["a", "b"])
def test_a_lever_arm_is_refused(name):
    with pytest.raises(ValueError, match="not affine"):
        affine_description(HalfCar(), ("k3", name))


def test_an_unknown_parameter_is_named():
    with pytest.raises(ValueError, match="'k9' is not a parameter of HalfCar"):
        affine_description(HalfCar(), ("k9",))


# --------------------------------------------------------------------------- LinearVehicle

@pytest.mark.parametrize(
    "car, names, rows",
    [
        (HalfCar(), ("k1", "k2"), [[150_000.0, 260_000.0], [96_000.0, 384_000.0]]),
        (HalfCar(), ("a", "b", "ms"), [[1.2, 1.3, 1200.0], [0.9, 1.8, 800.0]]),
        (QuarterCar(), ("ms", "kt"), [[250.0, 2.5e5], [400.0, 1.5e5]]),
        (SeatedHalfCar(), ("m_seat", "seat_position", "c1"), [[60.0, 0.3, 0.0], [95.0, -1.0, 3e3]]),
    ],
)
def test_a_batch_of_any_parameters_equals_the_cars_one_by_one(car, names, rows):
    vehicle = describe(car, rows, names)
    assert vehicle.batched and vehicle.size == 2 and vehicle.parameters == names
    A, B, C, D = vehicle.state_space_arrays()
    for i, row in enumerate(rows):
        variant = car.replace(**dict(zip(names, row)))
        for key, expected in zip(MATRIX_NAMES, (*variant.matrices(), *variant.output_matrices())):
            np.testing.assert_array_equal(getattr(vehicle, key)[i], expected, err_msg=key)
        np.testing.assert_array_equal(vehicle.input_offsets[i], variant.input_offsets)
        system = variant.state_space()
        for got, expected in zip((A[i], B[i], C[i], D[i]), (system.A, system.B, system.C, system.D)):
            np.testing.assert_array_equal(got, expected)


def test_the_state_space_of_the_description_is_the_first_order_form():
    """x' = A x + B q with x = (z, z') reproduces M z'' + C z' + K z = F q, and the outputs."""
    car = SeatedHalfCar()
    v = car.vehicle()
    A, B, C_out, D_out = (array[0] for array in v.state_space_arrays())
    rng = np.random.default_rng(0)
    z, z_dot, q = rng.normal(size=5), rng.normal(size=5), rng.normal(size=2)
    x_dot = A @ np.concatenate([z, z_dot]) + B @ q
    np.testing.assert_array_equal(x_dot[:5], z_dot)
    z_ddot = x_dot[5:]
    np.testing.assert_allclose(v.M[0] @ z_ddot + v.C[0] @ z_dot + v.K[0] @ z, v.F[0] @ q,
                               atol=1e-9)
    y = C_out @ np.concatenate([z, z_dot]) + D_out @ q
    np.testing.assert_allclose(y, v.S0[0] @ z + v.S1[0] @ z_dot + v.S2[0] @ z_ddot + v.D[0] @ q,
                               rtol=1e-12, atol=1e-9)
    assert car.state_space().states[-1] == "zp_dot"


def test_to_json_is_plain_data_and_round_trips():
    vehicle = HalfCar().vehicle([[20_000.0, 21_000.0, 900.0, 1000.0]])
    data = json.loads(json.dumps(vehicle.to_json()))
    assert data["name"] == "HalfCar" and data["batched"] is True
    assert data["parameters"] == ["k3", "k4", "c1", "c2"]
    assert data["units"][2] == "m/s^2" and data["comfort_outputs"] == ["body_acceleration"]
    arrays = {key: np.array(data[key]) for key in MATRIX_NAMES + ("designs", "input_offsets")}
    rebuilt = LinearVehicle(name=data["name"], coordinates=tuple(data["coordinates"]),
                            inputs=tuple(data["inputs"]), outputs=tuple(data["outputs"]),
                            units=tuple(data["units"]),
                            comfort_outputs=tuple(data["comfort_outputs"]),
                            parameters=tuple(data["parameters"]), **arrays)
    for key in MATRIX_NAMES:
        np.testing.assert_array_equal(getattr(rebuilt, key), getattr(vehicle, key))
    assert as_vehicle(rebuilt) is rebuilt
    with pytest.raises(ValueError, match="M of a HalfCar description must have shape"):
        LinearVehicle(**{**rebuilt.__dict__, "M": np.zeros((1, 3, 3))})


def test_with_design_and_descriptions_refuse_bad_input():
    car = HalfCar()
    assert car.with_design([1.0, 2.0, 3.0, 4.0]) == HalfCar(k3=1.0, k4=2.0, c1=3.0, c2=4.0)
    assert car.with_design([1e5], parameters=("k1",)).k1 == 1e5
    with pytest.raises(ValueError, match=r"values must hold one value per parameter"):
        car.with_design([1.0, 2.0])
    with pytest.raises(ValueError, match=r"designs\[0, 0\] \(k1\) must be positive"):
        describe(car, [[0.0]], ("k1",))
    with pytest.raises(ValueError, match="parameters: 'q' is not a parameter of HalfCar"):
        describe(car, [[1.0]], ("q",))
    with pytest.raises(ValueError, match="parameters must name distinct parameters"):
        describe(car, [[1.0, 1.0]], ("k1", "k1"))
    with pytest.raises(ValueError, match="a LinearVehicle already holds its designs"):
        as_vehicle(car.vehicle(), designs=[[1.0, 1.0, 1.0, 1.0]])
    with pytest.raises(ValueError, match="car must be a vehicle model"):
        as_vehicle(3.0)
