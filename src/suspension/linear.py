"""Linear time-invariant models shared by every vehicle: state space, modes, frequency response.

A vehicle model in this package is the second-order system

    M z'' + C z' + K z = F q

with ``z`` the displacements (m or rad) and ``q`` the road heights under the tyres (m). It is
written in first-order form with the state ``x = (z, z')``::

    x' = A x + B q,     y = C_out x + D_out q

for the named outputs ``y`` (body acceleration, suspension travel, tyre force, ...).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class StateSpace:
    """A linear state-space model ``x' = A x + B u``, ``y = C x + D u``.

    Attributes
    ----------
    A : ndarray, shape (n, n)
        State matrix (1/s and 1/s^2 entries).
    B : ndarray, shape (n, m)
        Input matrix; the inputs are road heights (m).
    C : ndarray, shape (p, n)
        Output matrix, one row per named output.
    D : ndarray, shape (p, m)
        Feed-through matrix, one row per named output.
    states, inputs, outputs : tuple of str
        Names of the states, inputs and outputs, in order.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]

    def output_index(self, name: str) -> int:
        """Row of output ``name`` in ``C`` and ``D``; ``ValueError`` for an unknown name."""
        if name not in self.outputs:
            raise ValueError(f"output must be one of {list(self.outputs)}, got {name!r}")
        return self.outputs.index(name)


def second_order_to_state_space(M, C, K, F):
    """First-order matrices of ``M z'' + C z' + K z = F q``.

    Parameters
    ----------
    M, C, K : ndarray, shape (n, n)
        Mass (kg, kg m^2), damping (N s/m) and stiffness (N/m) matrices.
    F : ndarray, shape (n, m)
        Road-input matrix (N/m): generalized force per metre of road height.

    Returns
    -------
    A : ndarray, shape (2n, 2n)
        State matrix for the state ``(z, z')``.
    B : ndarray, shape (2n, m)
        Input matrix for the road heights.
    """
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    B = np.vstack([np.zeros((n, F.shape[1])), Minv @ F])
    return A, B


def undamped_modes(M, K):
    """Undamped natural frequencies (Hz, ascending) and mass-normalized mode shapes.

    Solves the generalized symmetric eigenproblem ``K phi = omega^2 M phi``.

    Returns
    -------
    frequencies : ndarray, shape (n,)
        Natural frequencies in Hz (not rad/s), ascending.
    shapes : ndarray, shape (n, n)
        Column ``i`` is the mode shape of ``frequencies[i]``, scaled so that its largest
        entry (in absolute value) is +1.
    """
    import scipy.linalg  # here, not at the top: only the modes need it (0.2 s to import)

    omega_squared, shapes = scipy.linalg.eigh(K, M)
    order = np.argsort(omega_squared)
    omega_squared, shapes = omega_squared[order], shapes[:, order]
    largest = shapes[np.argmax(np.abs(shapes), axis=0), np.arange(shapes.shape[1])]
    return np.sqrt(omega_squared) / (2.0 * np.pi), shapes / largest


def damped_modes(A):
    """Damped natural frequencies (Hz) and damping ratios of a state matrix.

    Each complex pair ``s = -zeta omega_n +/- j omega_n sqrt(1 - zeta^2)`` of eigenvalues of ``A``
    gives one mode: ``omega_n = |s|`` and ``zeta = -Re(s) / |s|``.

    Returns
    -------
    natural_frequencies : ndarray
        Undamped natural frequency ``omega_n / (2 pi)`` of each mode (Hz), ascending.
    damping_ratios : ndarray
        Damping ratio ``zeta`` (dimensionless) of each mode, in the same order.
    """
    eigenvalues = np.linalg.eigvals(A)
    upper = eigenvalues[eigenvalues.imag > 0.0]
    real = eigenvalues[np.abs(eigenvalues.imag) == 0.0]
    # An overdamped mode gives two real eigenvalues; report each as its own first-order mode.
    poles = np.concatenate([upper, real])
    omega_n = np.abs(poles)
    zeta = -poles.real / omega_n
    order = np.argsort(omega_n)
    return omega_n[order] / (2.0 * np.pi), zeta[order]


def frequency_response(system: StateSpace, frequencies_hz) -> np.ndarray:
    """Complex frequency response ``H(j w) = C (j w I - A)^-1 B + D``.

    Parameters
    ----------
    system : StateSpace
        The model.
    frequencies_hz : array_like, shape (F,)
        Excitation frequencies in Hz (``w = 2 pi f``).

    Returns
    -------
    ndarray, shape (F, p, m)
        Response of each output (rows, in ``system.outputs`` order) to a unit harmonic of each
        input (columns): output units per metre of road height.
    """
    omega = 2.0 * np.pi * np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    n = system.A.shape[0]
    resolvent = 1j * omega[:, None, None] * np.eye(n) - system.A
    states = np.linalg.solve(resolvent, np.broadcast_to(system.B, (omega.size,) + system.B.shape))
    return system.C @ states + system.D
