"""The full car: body bounce, pitch and roll on four wheels (7 degrees of freedom).

The body (sprung mass ``ms``, pitch inertia ``Iy`` and roll inertia ``Ix`` about its centre of
gravity) rests on four suspensions, one at each corner: springs ``k3`` and dampers ``c1`` at the
two front corners, a distance ``a`` ahead of the centre of gravity, ``k4`` and ``c2`` at the two
rear corners, ``b`` behind it; the left and right wheels are ``tw`` apart (the track width), the
centre of gravity midway between them. Each suspension carries a wheel (``m1`` front, ``m2`` rear,
each) on a tyre spring (``k1`` front, ``k2`` rear, each) that always touches the road. The
names follow the half-car (:mod:`suspension.half_car`), per corner instead of per axle.

State ``z = (zs, theta, phi, z1l, z1r, z2l, z2r)``, from static equilibrium: bounce (m, up),
pitch (rad, nose-up positive, as the half-car), roll (rad, positive with the left side up: a
right-handed rotation about the forward x axis of ISO 8855, whose y axis points left), and the
front-left, front-right, rear-left and rear-right wheels (m, up). The body moves above a corner
by ``zs + l theta + s phi`` with ``l = a`` at the front, ``-b`` at the rear, and ``s = tw / 2`` on
the left, ``-tw / 2`` on the right. A suspension element of rate ``r`` between that point and its
wheel ``zw`` stores ``r (zs + l theta + s phi - zw)^2 / 2``, so with
``u = e_zs + l e_theta + s e_phi - e_w`` it adds ``r u u^T`` to ``K`` (springs) or ``C``
(dampers), and each tyre ``kt`` adds ``kt`` to its wheel's diagonal and drives that wheel from
the road height under it::

    M z'' + C z' + K z = F q,     q = (q1l, q1r, q2l, q2r),

the heights under the four tyres. The left tyres run on the road's left track, the right tyres on
its right track (:data:`suspension.vehicle.TRACKS`), and the rear tyres meet each track
``(a + b) / v`` seconds after the front ones: the inputs sit at ``(track, offset)`` = ``(0, 0),
(1, 0), (0, a + b), (1, a + b)``. On a road whose two tracks are identical the left and right
sides move alike, roll is not excited, and the car is the half-car with twice each corner's
springs, dampers, tyres and wheel masses (tested to 1e-12); a road with two different tracks
(:class:`~suspension.road.TwoTrackRoad`) rolls it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from suspension.vehicle import LinearModel, Parameter

RATE_MAX = 1e15  # N/m, N s/m: beyond it the responses overflow
SPRING = (4_000.0, 30_000.0, 500.0)  # N/m: a panel's span of a corner spring (half an axle's)
DAMPER = (50.0, 3_000.0, 50.0)  # N s/m: and of a corner damper

FULL_CAR_OUTPUTS = (
    "body_displacement",
    "pitch",
    "roll",
    "body_acceleration",
    "pitch_acceleration",
    "roll_acceleration",
    "travel_front_left",
    "travel_front_right",
    "travel_rear_left",
    "travel_rear_right",
    "tyre_force_front_left",
    "tyre_force_front_right",
    "tyre_force_rear_left",
    "tyre_force_rear_right",
)
"""Names of the full car's outputs, in the row order of its output matrices."""

FULL_CAR_UNITS = ("m", "rad", "rad", "m/s^2", "rad/s^2", "rad/s^2") + ("m",) * 4 + ("N",) * 4

#: The corners: (name, lever arm parameter and sign, side sign, wheel coordinate, road input,
#: spring, damper, tyre). The lever arm is ``a`` (front) or ``-b`` (rear), the side ``+tw/2``
#: (left) or ``-tw/2`` (right).
CORNERS = (
    ("front_left", "a", 1.0, 1.0, 3, 0, "k3", "c1", "k1"),
    ("front_right", "a", 1.0, -1.0, 4, 1, "k3", "c1", "k1"),
    ("rear_left", "b", -1.0, 1.0, 5, 2, "k4", "c2", "k2"),
    ("rear_right", "b", -1.0, -1.0, 6, 3, "k4", "c2", "k2"),
)


@dataclass(frozen=True)
class FullCar(LinearModel):
    """A linear full-car model (7 degrees of freedom: bounce, pitch, roll and four wheels).

    The default vehicle is the half-car default split between its left and right sides: the
    body of S. S. Rao's pitch-and-bounce example (*Mechanical Vibrations*, 5th ed., 2011,
    Chapter 5: 1000 kg, ``Iy = 810 kg m^2``, ``a = 1.0 m``, ``b = 1.5 m``) with each axle's
    spring shared by its two corners, ``k3 = 18 000 / 2 = 9000 N/m`` and ``k4 = 22 000 / 2 =
    11 000 N/m``, and the half-car's dampers likewise, ``c1 = 800`` and ``c2 = 750 N s/m`` (about
    a quarter of each corner's critical damping). Every corner has the wheel of the quarter-car
    default (Barton & Fieldhouse, *Automotive Chassis Engineering*, 2018, Section 3.13): 45.4 kg
    on a 192 kN/m tyre. Neither source gives a track width or a roll inertia: ``tw = 1.5 m`` and
    ``Ix = 300 kg m^2`` (a roll radius of gyration of 0.55 m, about a third of the track) are our
    choice, typical of a mid-size car. The undamped natural frequencies are then 0.91 Hz
    (mostly bounce), 1.34 Hz (roll), 1.46 Hz (mostly pitch) and 10.6 Hz (the four wheels hop),
    with damping ratios 0.24 to 0.31 for the body modes and 0.13 for the wheels.

    Parameters
    ----------
    ms : float
        Sprung (body) mass, kg.
    Iy, Ix : float
        Pitch and roll moments of inertia of the body about its centre of gravity, kg m^2.
    m1, m2 : float
        Mass of each front and each rear wheel, kg.
    a, b : float
        Distances from the centre of gravity to the front and to the rear axle, m.
    tw : float
        Track width: the distance between the left and right wheels (and tracks), m.
    k1, k2 : float
        Vertical stiffness of each front and each rear tyre, N/m.
    k3, k4 : float
        Suspension spring of each front and each rear corner (wheel rate), N/m.
    c1, c2 : float
        Suspension damper of each front and each rear corner, N s/m (zero allowed).
    """

    ms: float = 1000.0
    Iy: float = 810.0
    Ix: float = 300.0
    m1: float = 45.4
    m2: float = 45.4
    a: float = 1.0
    b: float = 1.5
    tw: float = 1.5
    k1: float = 192_000.0
    k2: float = 192_000.0
    k3: float = 9_000.0
    k4: float = 11_000.0
    c1: float = 800.0
    c2: float = 750.0

    parameter_table = (
        Parameter("ms", "kg", "body mass", 1.0, 1e5),
        Parameter("Iy", "kg m^2", "body pitch inertia", 0.1, 1e7),
        Parameter("Ix", "kg m^2", "body roll inertia", 0.1, 1e7),
        Parameter("m1", "kg", "mass of each front wheel", 0.1, 1e4),
        Parameter("m2", "kg", "mass of each rear wheel", 0.1, 1e4),
        Parameter("a", "m", "CG to front axle", 0.01, 20.0),
        Parameter("b", "m", "CG to rear axle", 0.01, 20.0),
        Parameter("tw", "m", "track width (left to right wheel)", 0.01, 20.0),
        Parameter("k1", "N/m", "each front tyre's stiffness", 10.0, 1e9),
        Parameter("k2", "N/m", "each rear tyre's stiffness", 10.0, 1e9),
        Parameter("k3", "N/m", "each front corner's spring", 1e-3, RATE_MAX, slider=SPRING),
        Parameter("k4", "N/m", "each rear corner's spring", 1e-3, RATE_MAX, slider=SPRING),
        Parameter(
            "c1", "N s/m", "each front corner's damper", 0.0, RATE_MAX, "non_negative", DAMPER
        ),
        Parameter(
            "c2", "N s/m", "each rear corner's damper", 0.0, RATE_MAX, "non_negative", DAMPER
        ),
    )
    coordinates = ("zs", "theta", "phi", "z1l", "z1r", "z2l", "z2r")
    """Bounce (m), pitch and roll (rad), the front-left, front-right, rear-left, rear-right
    wheels (m)."""
    inputs = ("q1l", "q1r", "q2l", "q2r")
    """Road heights under the front-left, front-right, rear-left and rear-right tyres (m)."""
    input_tracks = (0, 1, 0, 1)
    """The left tyres on the road's left track (0), the right tyres on its right track (1)."""
    outputs = FULL_CAR_OUTPUTS
    """``body_displacement`` zs (m), ``pitch`` theta and ``roll`` phi (rad), their
    accelerations (m/s^2, rad/s^2), the four ``travel_*`` = body point above the corner minus
    its wheel (m, positive in extension) and the four ``tyre_force_*`` = kt (q - zw) (N,
    dynamic tyre loads, positive in compression)."""
    output_units = FULL_CAR_UNITS
    design_parameters = ("k3", "k4", "c1", "c2")
    """The paper's four design variables, each shared by the left and right corner of its axle."""
    tyre_parameters = ("k1", "k2")
    travel_outputs = tuple(f"travel_{corner[0]}" for corner in CORNERS)
    tyre_force_outputs = tuple(f"tyre_force_{corner[0]}" for corner in CORNERS)
    default_objectives = ("body_acceleration", "travel_front_left", "travel_rear_left")
    """The paper's three on the left side (the car and the two tracks' statistics are alike on
    both sides); a travel limit constrains all four corners."""
    report_outputs = (
        ("body_acceleration", "pitch_acceleration", "roll_acceleration")
        + travel_outputs
        + tyre_force_outputs
    )

    def tuned_elements(self) -> tuple[tuple[str, str, float, str], ...]:
        """Each corner's spring and damper with the static body mass on that corner (kg).

        By the lever rule a front corner carries ``ms b / (2 (a + b))`` and a rear corner
        ``ms a / (2 (a + b))``; both are tuned in the ``"ride"`` band.
        """
        front = self.ms * self.b / (2.0 * (self.a + self.b))
        rear = self.ms * self.a / (2.0 * (self.a + self.b))
        return (("k3", "c1", front, "ride"), ("k4", "c2", rear, "ride"))

    def track_spacing(self) -> float:
        """The lateral distance between the car's left and right tracks: its track width, m."""
        return self.tw

    def second_order(self, p) -> dict[str, np.ndarray]:
        """Matrices of ``N`` full cars at once, for ``z = (zs, theta, phi, z1l, z1r, z2l, z2r)``.

        ``M = diag(ms, Iy, Ix, m1, m1, m2, m2)``; ``K`` and ``C`` the sum over the corners of
        ``r u u^T`` (``r`` the corner's spring or damper, ``u = e_zs + l e_theta + s e_phi -
        e_wheel``, ``l = a`` or ``-b``, ``s = +tw/2`` or ``-tw/2``) plus the tyres on the
        wheels' diagonal; ``F`` (N/m) the tyre of each wheel from its road input; the output
        maps; and the input offsets ``(0, 0, a + b, a + b)``.
        """
        N = p["ms"].size
        M = np.zeros((N, 7, 7))
        for i, name in enumerate(("ms", "Iy", "Ix", "m1", "m1", "m2", "m2")):
            M[:, i, i] = p[name]
        K, C, F = np.zeros((N, 7, 7)), np.zeros((N, 7, 7)), np.zeros((N, 7, 4))
        S0, S2, D = np.zeros((N, 14, 7)), np.zeros((N, 14, 7)), np.zeros((N, 14, 4))
        S0[:, 0, 0], S0[:, 1, 1], S0[:, 2, 2] = 1.0, 1.0, 1.0  # zs, theta, phi
        S2[:, 3, 0], S2[:, 4, 1], S2[:, 5, 2] = 1.0, 1.0, 1.0  # their accelerations
        for row, (_, arm, sign, side, wheel, road, spring, damper, tyre) in enumerate(CORNERS):
            u = np.zeros((N, 7))
            u[:, 0], u[:, 1], u[:, 2], u[:, wheel] = 1.0, sign * p[arm], side * p["tw"] / 2, -1.0
            outer = u[:, :, None] * u[:, None, :]
            K += p[spring][:, None, None] * outer
            C += p[damper][:, None, None] * outer
            K[:, wheel, wheel] += p[tyre]
            F[:, wheel, road] = p[tyre]
            S0[:, 6 + row] = u  # travel = body point above the corner - wheel
            S0[:, 10 + row, wheel], D[:, 10 + row, road] = -p[tyre], p[tyre]  # kt (q - zw)
        wheelbase = p["a"] + p["b"]
        return {
            "M": M,
            "C": C,
            "K": K,
            "F": F,
            "S0": S0,
            "S1": np.zeros((N, 14, 7)),
            "S2": S2,
            "D": D,
            "input_offsets": np.stack([np.zeros(N), np.zeros(N), wheelbase, wheelbase], axis=1),
        }
