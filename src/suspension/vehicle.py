"""A vehicle as data: its second-order matrices and output map, for the solvers and the browser.

A linear vehicle is ``M z'' + C z' + K z = F q`` with outputs ``y = S0 z + S1 z' + S2 z'' + D q``.
The springs, dampers and masses a designer tunes enter those matrices linearly, so around a base
design every matrix is ``X(p) = X0 + sum_j (p_j - p0_j) dX_j``: a description that holds ``X0``
and the ``dX_j`` lets any program (the static book's JavaScript among them) form the matrices of
any design without knowing the vehicle's equations.
"""

from __future__ import annotations

import numpy as np

MATRIX_NAMES = ("M", "C", "K", "F", "S0", "S1", "S2", "D")
"""The matrices of a description, in this order."""


def _second_order(car) -> dict[str, np.ndarray]:
    """The matrices of ``car`` by name (see ``MATRIX_NAMES``)."""
    M, C, K, F = car.matrices()
    S0, S1, S2, D = car.output_matrices()
    return dict(zip(MATRIX_NAMES, (M, C, K, F, S0, S1, S2, D)))


def _step(value: float) -> float:
    """A parameter step large enough to be exact in floating point and not change the sign."""
    return max(abs(value), 1.0)


def affine_description(car, parameters) -> dict:
    """JSON-ready description of ``car`` whose matrices are affine in ``parameters``.

    Parameters
    ----------
    car : QuarterCar or HalfCar
        The base design (any car with ``matrices()``, ``output_matrices()``, ``coordinates``,
        ``inputs``, ``outputs`` and ``input_offsets``).
    parameters : sequence of str
        Names of fields of ``car`` the description is to vary, e.g. ``("k3", "k4", "c1", "c2")``.

    Returns
    -------
    dict
        Plain lists and strings only: ``coordinates``, ``inputs``, ``outputs`` (names),
        ``input_offsets`` (m behind the front axle, one per input), ``parameters`` (names),
        ``values`` (the base design, SI units), ``M, C, K, F, S0, S1, S2, D`` (the base
        matrices) and ``dM, dC, ..., dD`` (for each parameter, the derivative of that matrix
        with respect to it, in the parameter's unit).

    Raises
    ------
    ValueError
        If a parameter is not a field of ``car`` or does not enter the matrices linearly (a
        lever arm such as ``a``, say).
    """
    names = tuple(parameters)
    for name in names:
        if not isinstance(name, str) or not hasattr(car, name):
            raise ValueError(f"parameters: {name!r} is not a parameter of {type(car).__name__}")
    base = _second_order(car)
    values = np.array([float(getattr(car, name)) for name in names])
    derivatives = {key: [] for key in MATRIX_NAMES}
    for name, value in zip(names, values):
        step = _step(value)
        shifted = _second_order(car.replace(**{name: value + step}))
        for key in MATRIX_NAMES:
            derivatives[key].append((shifted[key] - base[key]) / step)
    _check_affine(car, names, values, base, derivatives)
    description = {
        "coordinates": list(car.coordinates),
        "inputs": list(car.inputs),
        "outputs": list(car.outputs),
        "input_offsets": [float(x) for x in car.input_offsets],
        "parameters": list(names),
        "values": values.tolist(),
    }
    for key in MATRIX_NAMES:
        description[key] = base[key].tolist()
        description["d" + key] = [d.tolist() for d in derivatives[key]]
    return description


def _check_affine(car, names, values, base, derivatives) -> None:
    """Raise if the matrices at a second, jointly changed design differ from the affine model."""
    if not names:
        return
    changes = np.array([0.5 + 0.25 * i for i in range(len(names))]) * values + 1.0
    other = _second_order(car.replace(**dict(zip(names, values + changes))))
    for key in MATRIX_NAMES:
        predicted = base[key] + sum(c * d for c, d in zip(changes, derivatives[key]))
        scale = max(np.abs(other[key]).max(), 1e-300)
        if np.abs(predicted - other[key]).max() > 1e-12 * scale:
            raise ValueError(
                f"parameters {names!r}: the matrix {key} of {type(car).__name__} is not affine "
                "in them (a geometric parameter such as a lever arm cannot be varied this way)"
            )
