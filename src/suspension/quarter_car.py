"""The quarter-car: one corner of a vehicle as a two-degree-of-freedom system.

Body (sprung mass ``ms``) on a suspension spring ``ks`` and damper ``cs``; wheel (unsprung mass
``mu``) on a tyre spring ``kt`` that always touches the road::

    ms zs'' + cs (zs' - zu') + ks (zs - zu)                 = 0
    mu zu'' - cs (zs' - zu') - ks (zs - zu) + kt (zu - q)   = 0

with ``zs`` and ``zu`` measured upwards from static equilibrium and ``q`` the road height.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from suspension import _validation as check
from suspension.linear import (
    StateSpace,
    damped_modes,
    frequency_response,
    second_order_to_state_space,
    undamped_modes,
)

QUARTER_CAR_OUTPUTS = ("body_displacement", "body_acceleration", "travel", "tire_force")


@dataclass(frozen=True)
class QuarterCar:
    """A linear quarter-car model (2 degrees of freedom).

    The default is the rear corner of a mid-range saloon car from Barton & Fieldhouse,
    *Automotive Chassis Engineering* (Springer, 2018), Section 3.13: ``ms = 317.5 kg``,
    ``mu = 45.4 kg``, ``ks = 22 kN/m``, ``kt = 192 kN/m``, whose natural frequencies the book
    gives as 1.25 Hz and 10.9 Hz. The book leaves out the damper; ``cs = 1500 N s/m`` is our
    choice and gives the body mode a damping ratio near 0.24, typical of a passenger car.

    Parameters
    ----------
    ms : float
        Sprung (body) mass of the corner, kg.
    mu : float
        Unsprung (wheel, hub, brake) mass, kg.
    ks : float
        Suspension spring stiffness (wheel rate), N/m.
    cs : float
        Suspension damping coefficient, N s/m (zero allowed).
    kt : float
        Tyre vertical stiffness, N/m.
    """

    ms: float = 317.5
    mu: float = 45.4
    ks: float = 22_000.0
    cs: float = 1_500.0
    kt: float = 192_000.0

    def __post_init__(self) -> None:
        check.check_fields(
            self,
            positive_fields=(("ms", "kg"), ("mu", "kg"), ("ks", "N/m"), ("kt", "N/m")),
            non_negative_fields=(("cs", "N s/m"),),
        )

    def replace(self, **changes: float) -> "QuarterCar":
        """A copy with some parameters changed, e.g. ``car.replace(cs=2000.0)``."""
        return dataclasses.replace(self, **changes)

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Mass, damping, stiffness and road-input matrices for ``z = (zs, zu)``.

        Returns
        -------
        M : ndarray, shape (2, 2)
            Mass matrix, kg.
        C : ndarray, shape (2, 2)
            Damping matrix, N s/m.
        K : ndarray, shape (2, 2)
            Stiffness matrix, N/m.
        F : ndarray, shape (2, 1)
            Road-input matrix, N/m: the force on each mass per metre of road height ``q``.
        """
        M = np.diag([self.ms, self.mu])
        C = np.array([[self.cs, -self.cs], [-self.cs, self.cs]])
        K = np.array([[self.ks, -self.ks], [-self.ks, self.ks + self.kt]])
        F = np.array([[0.0], [self.kt]])
        return M, C, K, F

    coordinates = ("zs", "zu")
    """Names of the coordinates ``z`` (body and wheel displacement, m)."""
    inputs = ("q",)
    """Name of the road input (m)."""
    outputs = QUARTER_CAR_OUTPUTS
    """Names of the outputs, in the row order of :meth:`output_matrices`."""
    input_offsets = (0.0,)
    """Where the road input acts, m behind the front axle (one wheel: 0)."""

    def output_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Outputs as ``y = S0 z + S1 z' + S2 z'' + D q``, rows in ``QUARTER_CAR_OUTPUTS`` order.

        Returns
        -------
        S0, S1, S2 : ndarray, shape (4, 2)
            Weights of the displacements, velocities and accelerations of ``(zs, zu)``.
        D : ndarray, shape (4, 1)
            Direct weight of the road height ``q`` (N/m in the tyre-force row).
        """
        S0 = np.array([[1.0, 0.0], [0.0, 0.0], [1.0, -1.0], [0.0, -self.kt]])
        S1 = np.zeros((4, 2))
        S2 = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.0, 0.0]])
        D = np.array([[0.0], [0.0], [0.0], [self.kt]])
        return S0, S1, S2, D

    def state_space(self) -> StateSpace:
        """First-order model with state ``(zs, zu, zs', zu')`` and input ``q`` (m).

        Outputs: ``body_displacement`` (m), ``body_acceleration`` (m/s^2),
        ``travel`` = zs - zu (m, positive in extension) and ``tire_force`` = kt (q - zu)
        (N, the dynamic tyre load, positive in compression).
        """
        M, C, K, F = self.matrices()
        A, B = second_order_to_state_space(M, C, K, F)
        C_out = np.array(
            [
                [1.0, 0.0, 0.0, 0.0],
                A[2],
                [1.0, -1.0, 0.0, 0.0],
                [0.0, -self.kt, 0.0, 0.0],
            ]
        )
        D_out = np.array([[0.0], B[2, :], [0.0], [self.kt]]).reshape(4, 1)
        return StateSpace(
            A=A,
            B=B,
            C=C_out,
            D=D_out,
            states=("zs", "zu", "zs_dot", "zu_dot"),
            inputs=("q",),
            outputs=QUARTER_CAR_OUTPUTS,
        )

    def natural_frequencies(self) -> np.ndarray:
        """Undamped natural frequencies in Hz (not rad/s), ascending: body, then wheel hop."""
        M, _, K, _ = self.matrices()
        return undamped_modes(M, K)[0]

    def mode_shapes(self) -> np.ndarray:
        """Undamped mode shapes: column ``i`` is ``(zs, zu)`` of mode ``i``, largest entry +1."""
        M, _, K, _ = self.matrices()
        return undamped_modes(M, K)[1]

    def damping_ratios(self) -> np.ndarray:
        """Damping ratio of the body and the wheel-hop mode (dimensionless), in that order."""
        return damped_modes(self.state_space().A)[1]

    def frequency_response(self, frequencies_hz, output: str = "body_acceleration") -> np.ndarray:
        """Complex response of ``output`` to a unit road height at each frequency.

        Parameters
        ----------
        frequencies_hz : array_like
            Frequencies in Hz.
        output : str
            One of ``body_displacement`` (m/m), ``body_acceleration`` (m/s^2 per m),
            ``travel`` (m/m) or ``tire_force`` (N/m).

        Returns
        -------
        ndarray of complex
            ``H(j 2 pi f)``, one value per frequency; ``abs`` of the body-displacement response is
            the transmissibility.
        """
        system = self.state_space()
        row = system.output_index(output)
        frequencies = check.finite_array("frequencies_hz", frequencies_hz)
        return frequency_response(system, frequencies.ravel())[:, row, 0].reshape(frequencies.shape)

    def transmissibility(self, frequencies_hz) -> np.ndarray:
        """Body displacement amplitude per unit road amplitude, |zs / q| (dimensionless)."""
        return np.abs(self.frequency_response(frequencies_hz, "body_displacement"))
