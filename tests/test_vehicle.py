"""The vehicle as data: the affine description reproduces the car's own matrices."""

from __future__ import annotations

import json

import numpy as np
import pytest

from suspension import HalfCar, QuarterCar
from suspension.vehicle import MATRIX_NAMES, affine_description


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
