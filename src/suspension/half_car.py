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
from suspension.quarter_car import QuarterCar

HALF_CAR_OUTPUTS = (
    "body_displacement",
    "pitch",
    "body_acceleration",
    "pitch_acceleration",
    "travel_front",
    "travel_rear",
    "tire_force_front",
    "tire_force_rear",
)
"""Names of the half-car outputs, in the row order of :meth:`HalfCar.state_space`."""

DESIGN_PARAMETERS = ("k3", "k4", "c1", "c2")
"""The paper's design variables, in the column order of a ``designs`` array."""

_DESIGN_UNITS = {"k3": "N/m", "k4": "N/m", "c1": "N s/m", "c2": "N s/m"}


def check_designs(designs) -> np.ndarray:
    """Validate an array of designs, one ``(k3, k4, c1, c2)`` row per design.

    Parameters
    ----------
    designs : array_like, shape (N, 4)
        Front and rear suspension spring (N/m, > 0) and front and rear damper (N s/m, >= 0).

    Returns
    -------
    ndarray of float, shape (N, 4)
        The designs as a new float array.

    Raises
    ------
    ValueError
        If the shape is not ``(N, 4)`` with ``N >= 1``, an entry is NaN or infinite, a spring is
        not positive or a damper is negative. The message names the row and the parameter.
    """
    array = check.finite_array("designs", designs)
    if array.ndim != 2 or array.shape[1] != len(DESIGN_PARAMETERS) or array.shape[0] < 1:
        raise ValueError(
            "designs must be an (N, 4) array of (k3, k4, c1, c2) rows with N >= 1, "
            f"got shape {array.shape}"
        )
    for column, name in enumerate(DESIGN_PARAMETERS):
        values = array[:, column]
        bad = values <= 0.0 if name.startswith("k") else values < 0.0
        if np.any(bad):
            row = int(np.flatnonzero(bad)[0])
            allowed = "positive (> 0" if name.startswith("k") else "zero or positive (>= 0"
            raise ValueError(
                f"designs[{row}, {column}] ({name}) must be {allowed} {_DESIGN_UNITS[name]}), "
                f"got {float(values[row])!r}"
            )
    return np.array(array, dtype=float)


def _is_infinite_speed(velocity: object) -> bool:
    """True for ``+inf`` given as a real number (meaning: no wheelbase delay)."""
    return isinstance(velocity, (float, np.floating)) and velocity == np.inf


@dataclass(frozen=True)
class HalfCar:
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

    def __post_init__(self) -> None:
        check.check_fields(
            self,
            positive_fields=(
                ("ms", "kg"),
                ("Iy", "kg m^2"),
                ("m1", "kg"),
                ("m2", "kg"),
                ("a", "m"),
                ("b", "m"),
                ("k1", "N/m"),
                ("k2", "N/m"),
                ("k3", "N/m"),
                ("k4", "N/m"),
            ),
            non_negative_fields=(("c1", "N s/m"), ("c2", "N s/m")),
        )

    def replace(self, **changes: float) -> "HalfCar":
        """A copy with some parameters changed, e.g. ``car.replace(k3=25_000.0)``."""
        return dataclasses.replace(self, **changes)

    @property
    def wheelbase(self) -> float:
        """Distance between the axles ``a + b``, m."""
        return self.a + self.b

    def rear_delay(self, velocity: float) -> float:
        """Time (s) by which the rear tyre follows the front one at ``velocity`` (m/s)."""
        return self.wheelbase / check.velocity(velocity)

    @property
    def design(self) -> np.ndarray:
        """This car's design variables ``(k3, k4, c1, c2)`` as an array of shape (4,)."""
        return np.array([self.k3, self.k4, self.c1, self.c2])

    def design_matrices(self, designs) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Matrices of many variants of this car that differ only in ``(k3, k4, c1, c2)``.

        Parameters
        ----------
        designs : array_like, shape (N, 4)
            One ``(k3, k4, c1, c2)`` row per variant (N/m, N/m, N s/m, N s/m).

        Returns
        -------
        M : ndarray, shape (4, 4)
            Mass matrix (kg, kg m^2), the same for every design.
        C : ndarray, shape (N, 4, 4)
            Damping matrix of each design, N s/m (N m s/rad in the pitch row and column).
        K : ndarray, shape (N, 4, 4)
            Stiffness matrix of each design, N/m (N m/rad in the pitch row and column).
        F : ndarray, shape (4, 2)
            Road-input matrix, N/m, the same for every design.
        """
        d = check_designs(designs)
        k3, k4, c1, c2 = d.T
        M = np.diag([self.ms, self.Iy, self.m1, self.m2])
        K = self._suspension_matrix(k3, k4)
        K[:, 2, 2] += self.k1
        K[:, 3, 3] += self.k2
        C = self._suspension_matrix(c1, c2)
        F = np.array([[0.0, 0.0], [0.0, 0.0], [self.k1, 0.0], [0.0, self.k2]])
        return M, C, K, F

    def _suspension_matrix(self, front, rear) -> np.ndarray:
        """Stack of 4x4 matrices of front and rear suspension elements (springs or dampers).

        An element of rate ``r`` between body point ``zs + l theta`` and a wheel ``zw`` adds
        ``r [1, l, -1]^T [1, l, -1]`` in the rows and columns ``(zs, theta, zw)``.
        """
        a, b = self.a, self.b
        out = np.zeros((front.size, 4, 4))
        for rate, lever, wheel in ((front, a, 2), (rear, -b, 3)):
            vector = np.zeros((4,))
            vector[[0, 1, wheel]] = (1.0, lever, -1.0)
            out += rate[:, None, None] * np.outer(vector, vector)
        return out

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Mass, damping, stiffness and road-input matrices for ``z = (zs, theta, z1, z2)``.

        Returns
        -------
        M : ndarray, shape (4, 4)
            ``diag(ms, Iy, m1, m2)``, kg and kg m^2.
        C : ndarray, shape (4, 4)
            Damping matrix, N s/m (N m s/rad in the pitch row and column)::

                [[ c1 + c2,      a c1 - b c2,      -c1,   -c2 ],
                 [ a c1 - b c2,  a^2 c1 + b^2 c2,  -a c1,  b c2],
                 [-c1,          -a c1,              c1,    0  ],
                 [-c2,           b c2,              0,     c2 ]]

        K : ndarray, shape (4, 4)
            Stiffness matrix, N/m: the same pattern with ``k3, k4`` in place of ``c1, c2``,
            plus the tyres ``k1`` and ``k2`` on the wheel diagonal.
        F : ndarray, shape (4, 2)
            Road-input matrix, N/m: ``k1`` drives the front wheel from ``q1`` and ``k2`` the rear
            wheel from ``q2``.
        """
        M, C, K, F = self.design_matrices(self.design[None, :])
        return M, C[0], K[0], F

    coordinates = ("zs", "theta", "z1", "z2")
    """Names of the coordinates ``z`` (bounce m, pitch rad, front and rear wheel m)."""
    inputs = ("q1", "q2")
    """Names of the road inputs under the front and the rear tyre (m)."""
    outputs = HALF_CAR_OUTPUTS
    """Names of the outputs, in the row order of :meth:`output_matrices`."""

    @property
    def input_offsets(self) -> tuple[float, float]:
        """Where each road input acts, m behind the front axle: ``(0, a + b)``."""
        return (0.0, self.wheelbase)

    def output_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Outputs as ``y = S0 z + S1 z' + S2 z'' + D q``, rows in ``HALF_CAR_OUTPUTS`` order.

        These maps do not depend on the suspension springs and dampers, which is what lets the
        frequency-domain evaluation of many designs share them.

        Returns
        -------
        S0, S1, S2 : ndarray, shape (8, 4)
            Weights of the displacements, velocities and accelerations of ``(zs, theta, z1, z2)``.
        D : ndarray, shape (8, 2)
            Direct weights of the road heights ``(q1, q2)`` (N/m in the tyre-force rows).
        """
        a, b = self.a, self.b
        S0 = np.zeros((8, 4))
        S1 = np.zeros((8, 4))
        S2 = np.zeros((8, 4))
        D = np.zeros((8, 2))
        S0[0, 0] = 1.0  # body_displacement = zs
        S0[1, 1] = 1.0  # pitch = theta
        S2[2, 0] = 1.0  # body_acceleration = zs''
        S2[3, 1] = 1.0  # pitch_acceleration = theta''
        S0[4] = (1.0, a, -1.0, 0.0)  # travel_front = zs + a theta - z1
        S0[5] = (1.0, -b, 0.0, -1.0)  # travel_rear = zs - b theta - z2
        S0[6, 2], D[6, 0] = -self.k1, self.k1  # tire_force_front = k1 (q1 - z1)
        S0[7, 3], D[7, 1] = -self.k2, self.k2  # tire_force_rear = k2 (q2 - z2)
        return S0, S1, S2, D

    def state_space(self) -> StateSpace:
        """First-order model with state ``(z, z')`` (8 states) and inputs ``(q1, q2)`` (m).

        Outputs, in this order: ``body_displacement`` zs (m), ``pitch`` theta (rad),
        ``body_acceleration`` zs'' (m/s^2, vertical at the centre of gravity),
        ``pitch_acceleration`` theta'' (rad/s^2), ``travel_front`` = zs + a theta - z1 and
        ``travel_rear`` = zs - b theta - z2 (m, positive in extension), ``tire_force_front`` =
        k1 (q1 - z1) and ``tire_force_rear`` = k2 (q2 - z2) (N, dynamic tyre loads, positive in
        compression).
        """
        M, C, K, F = self.matrices()
        A, B = second_order_to_state_space(M, C, K, F)
        S0, S1, S2, D = self.output_matrices()
        n = M.shape[0]
        C_out = np.hstack([S0, S1]) + S2 @ A[n:]
        D_out = D + S2 @ B[n:]
        return StateSpace(
            A=A,
            B=B,
            C=C_out,
            D=D_out,
            states=("zs", "theta", "z1", "z2", "zs_dot", "theta_dot", "z1_dot", "z2_dot"),
            inputs=("q1", "q2"),
            outputs=HALF_CAR_OUTPUTS,
        )

    def natural_frequencies(self) -> np.ndarray:
        """Undamped natural frequencies in Hz (not rad/s), ascending (4 values).

        For the default car: bounce, pitch, then front and rear wheel hop.
        """
        M, _, K, _ = self.matrices()
        return undamped_modes(M, K)[0]

    def mode_shapes(self) -> np.ndarray:
        """Undamped mode shapes: column ``i`` is ``(zs, theta, z1, z2)`` of mode ``i``.

        Each column is scaled so that its largest entry is +1; ``zs, z1, z2`` are in m and
        ``theta`` in rad, so compare ``a theta`` with ``zs`` to judge bounce against pitch.
        """
        M, _, K, _ = self.matrices()
        return undamped_modes(M, K)[1]

    def damping_ratios(self) -> np.ndarray:
        """Damping ratio of each damped mode (dimensionless), ordered by natural frequency."""
        return damped_modes(self.state_space().A)[1]

    def frequency_response_matrix(self, frequencies_hz) -> np.ndarray:
        """Complex response of every output to a unit harmonic of each road input.

        Parameters
        ----------
        frequencies_hz : array_like, shape (F,)
            Frequencies in Hz.

        Returns
        -------
        ndarray of complex, shape (F, 8, 2)
            ``H[f, output, input]`` with outputs in ``HALF_CAR_OUTPUTS`` order and inputs
            ``(q1, q2)``: output units per metre of road height under that tyre alone.
        """
        frequencies = check.finite_array("frequencies_hz", frequencies_hz)
        return frequency_response(self.state_space(), frequencies.ravel())

    def frequency_response(
        self,
        frequencies_hz,
        velocity: float | None = None,
        output: str = "body_acceleration",
        wheelbase_delay: bool = True,
    ) -> np.ndarray:
        """Complex response of ``output`` to a harmonic road met by the front tyre.

        The road height under the front tyre is ``q1 = exp(j 2 pi f t)``. With the wheelbase
        delay the rear tyre meets it ``tau = (a + b) / velocity`` seconds later,
        ``q2 = q1 exp(-j 2 pi f tau)``, so ``H = H_q1 + H_q2 exp(-j 2 pi f tau)``. Without it
        both tyres rise and fall together, ``H = H_q1 + H_q2`` (the limit of infinite speed).

        Parameters
        ----------
        frequencies_hz : array_like
            Excitation frequencies seen by the car, Hz (a road wavenumber ``n`` in cycles/m
            gives ``f = n velocity``).
        velocity : float or None
            Forward speed, m/s (> 0). ``None`` or ``inf`` means no delay, as does
            ``wheelbase_delay=False``.
        output : str
            One of ``HALF_CAR_OUTPUTS``.
        wheelbase_delay : bool
            Delay the rear input by ``(a + b) / velocity`` (the default) or not.

        Returns
        -------
        ndarray of complex
            ``H(j 2 pi f)`` per metre of front road height, one value per frequency, in the
            shape of ``frequencies_hz``.
        """
        if isinstance(velocity, str):
            raise ValueError(
                f"velocity must be a speed in m/s or None, got {velocity!r}; to choose an output "
                f"pass it by keyword: frequency_response(f, velocity, output={velocity!r})"
            )
        system = self.state_space()
        row = system.output_index(output)
        frequencies = check.finite_array("frequencies_hz", frequencies_hz)
        H = frequency_response(system, frequencies.ravel())[:, row, :]
        rear = np.ones(frequencies.size, dtype=complex)
        if wheelbase_delay and velocity is not None and not _is_infinite_speed(velocity):
            tau = self.rear_delay(velocity)
            rear = np.exp(-2j * np.pi * frequencies.ravel() * tau)
        return (H[:, 0] + H[:, 1] * rear).reshape(frequencies.shape)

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
