"""The quarter-car: one corner of a vehicle as a two-degree-of-freedom system.

Body (sprung mass ``ms``) on a suspension spring ``ks`` and damper ``cs``; wheel (unsprung mass
``mu``) on a tyre spring ``kt`` that always touches the road::

    ms zs'' + cs (zs' - zu') + ks (zs - zu)                 = 0
    mu zu'' - cs (zs' - zu') - ks (zs - zu) + kt (zu - q)   = 0

with ``zs`` and ``zu`` measured upwards from static equilibrium and ``q`` the road height.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from suspension.vehicle import LinearModel, Parameter

QUARTER_CAR_OUTPUTS = ("body_displacement", "body_acceleration", "travel", "tyre_force")


@dataclass(frozen=True)
class QuarterCar(LinearModel):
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

    parameter_table = (
        Parameter(
            "ms", "kg", "body mass of the corner", 1.0, 1e5, slider=(200.0, 500.0, 2.5), digits=1
        ),
        Parameter("mu", "kg", "wheel (unsprung) mass", 0.1, 1e4),
        Parameter("ks", "N/m", "suspension spring", 1e-3, 1e15, slider=(10e3, 60e3, 1e3)),
        Parameter(
            "cs", "N s/m", "suspension damper", 0.0, 1e15, "non_negative", (200.0, 6e3, 100.0)
        ),
        Parameter("kt", "N/m", "tyre stiffness", 10.0, 1e9),
    )
    coordinates = ("zs", "zu")
    """Names of the coordinates ``z`` (body and wheel displacement, m)."""
    inputs = ("q",)
    """Name of the road input (m)."""
    input_tracks = (0,)
    outputs = QUARTER_CAR_OUTPUTS
    """Names of the outputs: ``body_displacement`` (m), ``body_acceleration`` (m/s^2),
    ``travel`` = zs - zu (m, positive in extension) and ``tyre_force`` = kt (q - zu) (N, the
    dynamic tyre load, positive in compression)."""
    output_units = ("m", "m/s^2", "m", "N")
    design_parameters = ("ks", "cs")
    """The parameters a ``designs`` array replaces by default: the suspension spring and damper."""
    tyre_parameters = ("kt",)
    travel_outputs = ("travel",)
    tyre_force_outputs = ("tyre_force",)
    default_objectives = ("body_acceleration", "travel")
    report_outputs = ("body_acceleration", "travel", "tyre_force")

    def tuned_elements(self) -> tuple[tuple[str, str, float, str], ...]:
        """The suspension spring, its damper, the body mass it carries (kg) and its band."""
        return (("ks", "cs", self.ms, "ride"),)

    def second_order(self, p) -> dict[str, np.ndarray]:
        """Matrices of ``N`` quarter-cars at once, for ``z = (zs, zu)`` and the input ``q``.

        ``p`` maps each parameter to an array of ``N`` values. The equations::

            M = diag(ms, mu),   C = [[cs, -cs], [-cs, cs]],   K = [[ks, -ks], [-ks, ks + kt]],
            F = [[0], [kt]]     (the force on each mass per metre of road height, N/m)

        and the outputs ``zs``, ``zs''``, ``zs - zu`` and ``kt (q - zu)``.
        """
        N = p["ms"].size
        M = np.zeros((N, 2, 2))
        M[:, 0, 0], M[:, 1, 1] = p["ms"], p["mu"]
        C = np.zeros((N, 2, 2))
        C[:, 0, 0], C[:, 0, 1], C[:, 1, 0], C[:, 1, 1] = p["cs"], -p["cs"], -p["cs"], p["cs"]
        K = np.zeros((N, 2, 2))
        K[:, 0, 0], K[:, 0, 1], K[:, 1, 0] = p["ks"], -p["ks"], -p["ks"]
        K[:, 1, 1] = p["ks"] + p["kt"]
        F = np.zeros((N, 2, 1))
        F[:, 1, 0] = p["kt"]
        S0 = np.zeros((N, 4, 2))
        S0[:, 0, 0] = 1.0  # body_displacement = zs
        S0[:, 2] = (1.0, -1.0)  # travel = zs - zu
        S0[:, 3, 1] = -p["kt"]  # tyre_force = kt (q - zu)
        S2 = np.zeros((N, 4, 2))
        S2[:, 1, 0] = 1.0  # body_acceleration = zs''
        D = np.zeros((N, 4, 1))
        D[:, 3, 0] = p["kt"]
        return {
            "M": M,
            "C": C,
            "K": K,
            "F": F,
            "S0": S0,
            "S1": np.zeros((N, 4, 2)),
            "S2": S2,
            "D": D,
            "input_offsets": np.zeros((N, 1)),
        }

    def transmissibility(self, frequencies_hz) -> np.ndarray:
        """Body displacement amplitude per unit road amplitude, |zs / q| (dimensionless)."""
        return np.abs(self.frequency_response(frequencies_hz, output="body_displacement"))
