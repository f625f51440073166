"""linear: first-order form, modes and frequency response against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from suspension.linear import (
    StateSpace,
    damped_modes,
    frequency_response,
    second_order_to_state_space,
    undamped_modes,
)

# One mass on a spring and a damper, driven through the spring by the ground: m z'' + c z' + k z
# = k q. Natural frequency sqrt(k / m), damping ratio c / (2 sqrt(k m)).
m, c, k = 2.0, 6.0, 800.0
M, C, K, F = np.array([[m]]), np.array([[c]]), np.array([[k]]), np.array([[k]])


def test_state_space_of_a_single_mass():
    A, B = second_order_to_state_space(M, C, K, F)
    np.testing.assert_allclose(A, [[0.0, 1.0], [-k / m, -c / m]])
    np.testing.assert_allclose(B, [[0.0], [k / m]])


def test_undamped_modes_of_two_masses_match_the_closed_form():
    """Two equal masses m, three equal springs k (wall-mass-mass-wall): sqrt(k/m), sqrt(3k/m)."""
    mass = np.diag([m, m])
    stiffness = np.array([[2 * k, -k], [-k, 2 * k]])
    frequencies, shapes = undamped_modes(mass, stiffness)
    np.testing.assert_allclose(frequencies * 2 * math.pi, [math.sqrt(k / m), math.sqrt(3 * k / m)])
    np.testing.assert_allclose(shapes, [[1.0, 1.0], [1.0, -1.0]], atol=1e-12)
    assert np.max(np.abs(shapes), axis=0).tolist() == [1.0, 1.0]


def test_damped_modes_give_the_natural_frequency_and_damping_ratio():
    A, _ = second_order_to_state_space(M, C, K, F)
    frequency, zeta = damped_modes(A)
    assert frequency[0] == pytest.approx(math.sqrt(k / m) / (2 * math.pi), rel=1e-12)
    assert zeta[0] == pytest.approx(c / (2 * math.sqrt(k * m)), rel=1e-12)


def test_an_overdamped_mode_is_two_first_order_modes():
    A, _ = second_order_to_state_space(M, np.array([[400.0]]), K, F)
    frequency, zeta = damped_modes(A)
    assert frequency.size == 2 and np.all(zeta == 1.0)
    # the real poles s1 s2 = k / m, s1 + s2 = -c / m
    s = -2 * math.pi * frequency
    assert s[0] * s[1] == pytest.approx(k / m) and s.sum() == pytest.approx(-400.0 / m)


def test_frequency_response_is_the_transmissibility_of_the_closed_form():
    A, B = second_order_to_state_space(M, C, K, F)
    system = StateSpace(A=A, B=B, C=np.array([[1.0, 0.0]]), D=np.zeros((1, 1)),
                        states=("z", "z_dot"), inputs=("q",), outputs=("z",))
    f = np.array([0.0, 1.0, 3.18, 10.0, 50.0])
    w = 2 * np.pi * f
    expected = k / (k - m * w**2 + 1j * c * w)
    H = frequency_response(system, f)
    assert H.shape == (5, 1, 1)
    np.testing.assert_allclose(H[:, 0, 0], expected, rtol=1e-12)


def test_output_index_names_the_outputs():
    system = StateSpace(A=np.zeros((1, 1)), B=np.zeros((1, 1)), C=np.zeros((2, 1)),
                        D=np.zeros((2, 1)), states=("x",), inputs=("u",), outputs=("a", "b"))
    assert system.output_index("b") == 1
    with pytest.raises(ValueError, match=r"output must be one of \['a', 'b'\], got 'c'"):
        system.output_index("c")
