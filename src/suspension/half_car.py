"""The half-car: body bounce and pitch on a front and a rear wheel (4 degrees of freedom).

The body (sprung mass ``ms``, pitch inertia ``Iy`` about its centre of gravity) rests on a front
suspension (spring ``k3``, damper ``c1``) at a distance ``a`` ahead of the centre of gravity and a
rear suspension (spring ``k4``, damper ``c2``) at ``b`` behind it. Each suspension carries a wheel
(unsprung masses ``m1`` front, ``m2`` rear) on a tyre spring (``k1`` front, ``k2`` rear) that always
touches the road. This is the model and the naming of Florea & Cofaru (2017): the design variables
of the optimization are ``k3, k4, c1, c2``.

State ``z = (zs, theta, z1, z2)``, measured from static equilibrium: body bounce at the centre of
gravity (m, up positive), pitch (rad, nose-up positive), front and rear wheel (m, up positive).
The body points above the axles move by ``zs + a theta`` (front) and ``zs - b theta`` (rear)::

    ms zs''    + c1 (zs' + a theta' - z1') + c2 (zs' - b theta' - z2')
               + k3 (zs  + a theta  - z1 ) + k4 (zs  - b theta  - z2 )      = 0
    Iy theta'' + a [c1 (zs' + a theta' - z1') + k3 (zs + a theta - z1)]
               - b [c2 (zs' - b theta' - z2') + k4 (zs - b theta - z2)]     = 0
    m1 z1''    - c1 (zs' + a theta' - z1') - k3 (zs + a theta - z1) + k1 (z1 - q1) = 0
    m2 z2''    - c2 (zs' - b theta' - z2') - k4 (zs - b theta - z2) + k2 (z2 - q2) = 0

that is ``M z'' + C z' + K z = F q`` with ``q = (q1, q2)`` the road heights under the front and
rear tyre. Driving at speed ``v`` the rear tyre meets the same road ``(a + b) / v`` seconds later:
``q2(t) = q1(t - (a + b) / v)``.

Sign conventions
----------------
The paper's equations (3) describe the same system, and its C# code calls the pitch inertia
``Ix``; with the ISO 8855 axes (x forward, y to the left, z up) pitch is a rotation about y, hence
``Iy`` here. If a text measures the pitch angle nose-down positive (or writes the rear point as
``zs + b theta``), the terms that couple pitch with bounce and with the wheels (the ``a k3 - b k4``
entries and the ``theta`` row and column of ``C`` and ``K``) change sign; natural frequencies,
suspension travels, tyre forces and their RMS values are unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from suspension import _validation as check
from suspension.quarter_car import QuarterCar
from suspension.vehicle import LinearModel, Parameter

HALF_CAR_OUTPUTS = (
    "body_displacement",
    "pitch",
    "body_acceleration",
    "pitch_acceleration",
    "travel_front",
    "travel_rear",
    "tyre_force_front",
    "tyre_force_rear",
)
"""Names of the half-car outputs, in the row order of its output matrices."""

HALF_CAR_UNITS = ("m", "rad", "m/s^2", "rad/s^2", "m", "m", "N", "N")
"""SI unit of each output in ``HALF_CAR_OUTPUTS``."""

DESIGN_PARAMETERS = ("k3", "k4", "c1", "c2")
"""The paper's design variables, in the column order of a ``designs`` array."""

#: Largest spring or damper rate a user may give, N/m or N s/m: beyond it the responses overflow.
RATE_MAX = 1e15

SPRING_SLIDER = (8_000.0, 60_000.0, 1_000.0)  # N/m: a panel's span of an axle spring
DAMPER_SLIDER = (100.0, 6_000.0, 100.0)  # N s/m: and of an axle damper

HALF_CAR_PARAMETERS = (
    Parameter("ms", "kg", "body mass", 1.0, 1e5, slider=(400.0, 2_500.0, 10.0)),
    Parameter("Iy", "kg m^2", "body pitch inertia (the paper's Ix)", 0.1, 1e7),
    Parameter("m1", "kg", "front wheel mass", 0.1, 1e4, slider=(15.0, 120.0, 0.1), digits=1),
    Parameter("m2", "kg", "rear wheel mass", 0.1, 1e4, slider=(15.0, 120.0, 0.1), digits=1),
    Parameter("a", "m", "CG to front axle", 0.01, 20.0),
    Parameter("b", "m", "CG to rear axle", 0.01, 20.0),
    Parameter("k1", "N/m", "front tyre stiffness", 10.0, 1e9, slider=(80e3, 500e3, 1e3)),
    Parameter("k2", "N/m", "rear tyre stiffness", 10.0, 1e9, slider=(80e3, 500e3, 1e3)),
    Parameter("k3", "N/m", "front spring", 1e-3, RATE_MAX, slider=SPRING_SLIDER),
    Parameter("k4", "N/m", "rear spring", 1e-3, RATE_MAX, slider=SPRING_SLIDER),
    Parameter("c1", "N s/m", "front damper", 0.0, RATE_MAX, "non_negative", DAMPER_SLIDER),
    Parameter("c2", "N s/m", "rear damper", 0.0, RATE_MAX, "non_negative", DAMPER_SLIDER),
)
"""The half-car's parameters: units, words and the ranges the command line accepts (from a
small model car to a heavy truck axle; outside them the derived design bounds overflow)."""


@dataclass(frozen=True)
class HalfCar(LinearModel):
    """A linear half-car model (4 degrees of freedom: bounce, pitch, front and rear wheel).

    The default vehicle joins two published sets of numbers. The body is the automobile of the
    pitch-and-bounce worked example in S. S. Rao, *Mechanical Vibrations* (5th ed., Prentice Hall,
    2011, Chapter 5): mass 1000 kg, radius of gyration 0.9 m (so ``Iy = 1000 * 0.9**2 = 810
    kg m^2``), front axle 1.0 m and rear axle 1.5 m from the centre of gravity, front spring
    18 kN/m and rear spring 22 kN/m; on rigid wheels its bounce and pitch frequencies are
    5.86 rad/s and 9.43 rad/s (0.93 Hz and 1.50 Hz). Each wheel is the wheel of the quarter-car
    default (:class:`~suspension.QuarterCar`, from Barton & Fieldhouse, *Automotive Chassis
    Engineering*, Springer, 2018, Section 3.13): unsprung mass 45.4 kg on a 192 kN/m tyre.
    Neither book gives dampers; ``c1 = 1600`` and ``c2 = 1500 N s/m`` are our choice, about a
    quarter of the critical damping of each corner (``2 sqrt(k m)`` with the static share of the
    body mass on that axle). The resulting undamped natural frequencies are 0.89 Hz (mostly
    bounce), 1.42 Hz (mostly pitch), 10.8 Hz and 10.9 Hz (front and rear wheel hop), with
    damping ratios between 0.22 and 0.29. The dynamic index ``Iy / (ms a b)`` is 0.54, so bounce
    and pitch are coupled.

    Parameters
    ----------
    ms : float
        Sprung (body) mass, kg.
    Iy : float
        Pitch moment of inertia of the body about its centre of gravity, kg m^2 (the paper's
        ``Ix``).
    m1, m2 : float
        Front and rear unsprung (wheel) masses, kg.
    a, b : float
        Distances from the centre of gravity to the front and to the rear axle, m.
    k1, k2 : float
        Front and rear tyre vertical stiffnesses, N/m.
    k3, k4 : float
        Front and rear suspension spring stiffnesses (wheel rates), N/m.
    c1, c2 : float
        Front and rear suspension damping coefficients, N s/m (zero allowed).
    """

    ms: float = 1000.0
    Iy: float = 810.0
    m1: float = 45.4
    m2: float = 45.4
    a: float = 1.0
    b: float = 1.5
    k1: float = 192_000.0
    k2: float = 192_000.0
    k3: float = 18_000.0
    k4: float = 22_000.0
    c1: float = 1_600.0
    c2: float = 1_500.0

    parameter_table = HALF_CAR_PARAMETERS
    coordinates = ("zs", "theta", "z1", "z2")
    """Names of the coordinates ``z`` (bounce m, pitch rad, front and rear wheel m)."""
    inputs = ("q1", "q2")
    """Names of the road inputs under the front and the rear tyre (m)."""
    input_tracks = (0, 0)
    """Both tyres run on one track (the rear ``a + b`` behind the front)."""
    outputs = HALF_CAR_OUTPUTS
    """Names of the outputs: ``body_displacement`` zs (m), ``pitch`` theta (rad),
    ``body_acceleration`` zs'' (m/s^2, vertical at the centre of gravity),
    ``pitch_acceleration`` theta'' (rad/s^2), ``travel_front`` = zs + a theta - z1 and
    ``travel_rear`` = zs - b theta - z2 (m, positive in extension), ``tyre_force_front`` =
    k1 (q1 - z1) and ``tyre_force_rear`` = k2 (q2 - z2) (N, dynamic tyre loads, positive in
    compression)."""
    output_units = HALF_CAR_UNITS
    design_parameters = DESIGN_PARAMETERS
    tyre_parameters = ("k1", "k2")
    travel_outputs = ("travel_front", "travel_rear")
    tyre_force_outputs = ("tyre_force_front", "tyre_force_rear")
    default_objectives = ("body_acceleration", "travel_front", "travel_rear")
    """The paper's three: RMS body acceleration, RMS front and rear travel."""
    report_outputs = ("body_acceleration",) + travel_outputs + tyre_force_outputs

    @property
    def wheelbase(self) -> float:
        """Distance between the axles ``a + b``, m."""
        return self.a + self.b

    def rear_delay(self, velocity: float) -> float:
        """Time (s) by which the rear tyre follows the front one at ``velocity`` (m/s)."""
        return self.wheelbase / check.velocity(velocity)

    def tuned_elements(self) -> tuple[tuple[str, str, float, str], ...]:
        """Each suspension spring, its damper, the static body mass it carries (kg) and its band.

        The front axle carries ``ms b / (a + b)`` and the rear ``ms a / (a + b)``, by the lever
        rule; ``"ride"`` names the band of body frequencies in
        :data:`suspension.problem.FREQUENCY_BANDS`.
        """
        front = self.ms * self.b / (self.a + self.b)
        rear = self.ms * self.a / (self.a + self.b)
        return (("k3", "c1", front, "ride"), ("k4", "c2", rear, "ride"))

    def second_order(self, p) -> dict[str, np.ndarray]:
        """Matrices of ``N`` half-cars at once, for ``z = (zs, theta, z1, z2)``.

        ``p`` maps each parameter to an array of ``N`` values (any of them may differ between
        the designs: the springs and dampers, the tyres, the masses, even ``a`` and ``b``).

        Returns
        -------
        dict of ndarray
            ``M = diag(ms, Iy, m1, m2)`` (kg, kg m^2), shape (N, 4, 4); the damping matrix
            ``C`` (N s/m, N m s/rad in the pitch row and column)::

                [[ c1 + c2,      a c1 - b c2,      -c1,   -c2 ],
                 [ a c1 - b c2,  a^2 c1 + b^2 c2,  -a c1,  b c2],
                 [-c1,          -a c1,              c1,    0  ],
                 [-c2,           b c2,              0,     c2 ]]

            and the stiffness matrix ``K`` (N/m): the same pattern with ``k3, k4`` in place of
            ``c1, c2``, plus the tyres ``k1`` and ``k2`` on the wheel diagonal; ``F`` (N/m,
            shape (N, 4, 2)): ``k1`` drives the front wheel from ``q1`` and ``k2`` the rear
            wheel from ``q2``; the output maps ``S0, S1, S2, D`` (rows in
            ``HALF_CAR_OUTPUTS`` order) and ``input_offsets`` ``(0, a + b)``.
        """
        N = p["ms"].size
        M = np.zeros((N, 4, 4))
        for i, name in enumerate(("ms", "Iy", "m1", "m2")):
            M[:, i, i] = p[name]
        K = self._suspension_matrix(p["k3"], p["k4"], p["a"], p["b"])
        K[:, 2, 2] += p["k1"]
        K[:, 3, 3] += p["k2"]
        C = self._suspension_matrix(p["c1"], p["c2"], p["a"], p["b"])
        F = np.zeros((N, 4, 2))
        F[:, 2, 0], F[:, 3, 1] = p["k1"], p["k2"]
        return {
            "M": M,
            "C": C,
            "K": K,
            "F": F,
            **self._outputs(p),
            "input_offsets": np.stack([np.zeros(N), p["a"] + p["b"]], axis=1),
        }

    @staticmethod
    def _suspension_matrix(front, rear, a, b) -> np.ndarray:
        """Stack of 4x4 matrices of front and rear suspension elements (springs or dampers).

        An element of rate ``r`` between body point ``zs + l theta`` and a wheel ``zw`` adds
        ``r [1, l, -1]^T [1, l, -1]`` in the rows and columns ``(zs, theta, zw)``; ``l = a``
        at the front, ``-b`` at the rear. Every argument is an array of ``N`` values.
        """
        out = np.zeros((front.size, 4, 4))
        for rate, lever, wheel in ((front, a, 2), (rear, -b, 3)):
            vector = np.zeros((lever.size, 4))
            vector[:, 0], vector[:, 1], vector[:, wheel] = 1.0, lever, -1.0
            out += rate[:, None, None] * (vector[:, :, None] * vector[:, None, :])
        return out

    @staticmethod
    def _outputs(p) -> dict[str, np.ndarray]:
        """``S0, S1, S2, D`` of ``N`` half-cars (rows in ``HALF_CAR_OUTPUTS`` order)."""
        N = p["ms"].size
        S0 = np.zeros((N, 8, 4))
        S2 = np.zeros((N, 8, 4))
        D = np.zeros((N, 8, 2))
        S0[:, 0, 0] = 1.0  # body_displacement = zs
        S0[:, 1, 1] = 1.0  # pitch = theta
        S2[:, 2, 0] = 1.0  # body_acceleration = zs''
        S2[:, 3, 1] = 1.0  # pitch_acceleration = theta''
        S0[:, 4, 0], S0[:, 4, 1], S0[:, 4, 2] = 1.0, p["a"], -1.0  # travel_front = zs + a th - z1
        S0[:, 5, 0], S0[:, 5, 1], S0[:, 5, 3] = 1.0, -p["b"], -1.0  # travel_rear = zs - b th - z2
        S0[:, 6, 2], D[:, 6, 0] = -p["k1"], p["k1"]  # tyre_force_front = k1 (q1 - z1)
        S0[:, 7, 3], D[:, 7, 1] = -p["k2"], p["k2"]  # tyre_force_rear = k2 (q2 - z2)
        return {"S0": S0, "S1": np.zeros((N, 8, 4)), "S2": S2, "D": D}

    def wheelbase_filter_frequencies(self, velocity: float, count: int) -> np.ndarray:
        """The first ``count`` frequencies (Hz) at which the wheelbase filters out bounce.

        With the rear input delayed by ``tau = (a + b) / v``, the average of the two tyre inputs
        (the bounce input) of a road harmonic at ``f`` is ``cos(pi f tau)`` times its amplitude:
        it vanishes at ``f_k = (2 k + 1) / (2 tau)``, ``k = 0, 1, ...``, where the rear tyre meets
        a trough when the front meets a crest.

        Parameters
        ----------
        velocity : float
            Speed, m/s (> 0).
        count : int
            How many frequencies (>= 1).

        Returns
        -------
        ndarray, shape (count,)
            Frequencies in Hz, ascending.
        """
        count = check.positive_int("count", count)
        tau = self.rear_delay(velocity)
        return (2.0 * np.arange(count) + 1.0) / (2.0 * tau)

    def equivalent_quarter_cars(self) -> tuple[QuarterCar, QuarterCar]:
        """The front and rear quarter-cars this half-car splits into when ``Iy = ms a b``.

        The body mass is shared by the static lever rule, ``ms b / (a + b)`` on the front axle and
        ``ms a / (a + b)`` on the rear. Only when the dynamic index ``Iy / (ms a b)`` equals 1 do
        the two axles move independently and these two quarter-cars reproduce the half-car
        exactly; otherwise they are the usual first approximation.

        Returns
        -------
        front, rear : QuarterCar
            ``QuarterCar(ms b/(a+b), m1, k3, c1, k1)`` and ``QuarterCar(ms a/(a+b), m2, k4, c2,
            k2)``.
        """
        share = self.ms / self.wheelbase
        front = QuarterCar(ms=share * self.b, mu=self.m1, ks=self.k3, cs=self.c1, kt=self.k1)
        rear = QuarterCar(ms=share * self.a, mu=self.m2, ks=self.k4, cs=self.c2, kt=self.k2)
        return front, rear

    @property
    def dynamic_index(self) -> float:
        """Dynamic index ``Iy / (ms a b)`` (dimensionless); 1 means uncoupled axles."""
        return self.Iy / (self.ms * self.a * self.b)
