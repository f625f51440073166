"""_validation: one clear line naming the parameter, its value and what is allowed."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from suspension import _validation as check


def test_numbers_pass_through_as_floats():
    assert check.as_real("x", np.int64(3)) == 3.0 and type(check.as_real("x", 3)) is float
    assert check.positive("k", 2.5, "N/m") == 2.5
    assert check.non_negative("c", 0.0, "N s/m") == 0.0
    assert check.positive_int("count", np.int32(4)) == 4
    np.testing.assert_array_equal(check.finite_array("a", [[1, 2]], ndim=2), [[1.0, 2.0]])


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: check.as_real("x", True), "x must be a real number, got True of type bool"),
        (lambda: check.as_real("x", "1"), "x must be a real number"),
        (lambda: check.as_real("x", float("nan")), "x must be a finite number, got nan"),
        (lambda: check.positive("k", 0.0, "N/m"), r"k must be positive \(> 0 N/m\), got 0.0"),
        (lambda: check.non_negative("c", -1, "N s/m"), r"c must be zero or positive \(>= 0 N s/m\)"),
        (lambda: check.positive_int("n", 2.0), "n must be an integer >= 1, got 2.0"),
        (lambda: check.positive_int("n", 0, minimum=1), "n must be an integer >= 1, got 0"),
        (lambda: check.finite_array("a", [1, np.inf]), "a must contain only finite numbers"),
        (lambda: check.finite_array("a", "abc"), "a must be an array of real numbers"),
        (lambda: check.finite_array("a", [1.0], ndim=2), r"a must be a 2-D array, got shape \(1,\)"),
    ],
)
def test_bad_values_are_named(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_check_fields_stores_floats_and_stops_at_the_first_bad_field():
    @dataclass(frozen=True)
    class Part:
        m: float
        c: float

        def __post_init__(self):
            check.check_fields(self, positive_fields=(("m", "kg"),),
                               non_negative_fields=(("c", "N s/m"),))

    part = Part(np.int64(2), 0)
    assert type(part.m) is float and part.c == 0.0
    with pytest.raises(ValueError, match=r"^m must be positive \(> 0 kg\)"):
        Part(0.0, -1.0)
