"""The checker behind every autograded exercise cell.

A *task* names a function the student writes, the cases it is tried on (inputs and the value the
package's reference gives), and the usual mistakes, each a way of turning the right answer into a
typical wrong one, with a hint. :func:`check` runs the student's function on every case and
answers in plain words. The reference code itself is never shown: only values are.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

NOT_DONE = "Not done yet"


@dataclass(frozen=True)
class Case:
    """One call of the student's function and the value it must return.

    Attributes
    ----------
    args : tuple
        Positional arguments passed to the student's function.
    expected : Any
        The reference answer (a number, an array, or a tuple of arrays).
    label : str
        Plain-words description of the case, shown in feedback ("the default car").
    """

    args: tuple
    expected: Any
    label: str


@dataclass(frozen=True)
class Mistake:
    """A usual mistake: how it changes the answer, and what to tell the student.

    ``wrong(expected, *args)`` returns the value the mistaken function would give; when the
    student's answer matches it, ``hint`` is shown.
    """

    wrong: Callable[..., Any]
    hint: str


@dataclass(frozen=True)
class Task:
    """An autograded exercise: the function to write, its cases and its usual mistakes."""

    name: str
    title: str
    cases: Callable[[], Sequence[Case]]
    mistakes: tuple[Mistake, ...] = ()
    rtol: float = 1e-6
    atol: float = 1e-12
    unit: str = ""
    general_hint: str = ""


_REGISTRY: dict[str, Task] = {}


def register(task: Task) -> Task:
    """Add ``task`` to the registry under ``task.name`` (names are unique)."""
    if task.name in _REGISTRY:
        raise ValueError(f"task {task.name!r} is registered twice")
    _REGISTRY[task.name] = task
    return task


def task_names() -> list[str]:
    """Names of every registered task, sorted."""
    return sorted(_REGISTRY)


def _format(value: Any) -> str:
    with np.printoptions(precision=6, suppress=False, linewidth=100):
        if isinstance(value, tuple):
            return "(" + ", ".join(_format(item) for item in value) + ")"
        if isinstance(value, np.ndarray):
            return np.array2string(value, separator=", ")
        if isinstance(value, float):
            return f"{value:.6g}"
        return repr(value)


def _as_comparable(value: Any) -> Any:
    if isinstance(value, tuple | list) and value and not np.isscalar(value[0]):
        return tuple(np.asarray(item) for item in value)
    return np.asarray(value)


def _is_text(value: Any) -> bool:
    """True for a string, or a non-empty tuple or list of strings (compared exactly)."""
    if isinstance(value, str):
        return True
    return isinstance(value, tuple | list) and bool(value) and all(
        isinstance(item, str) for item in value
    )


def close(got: Any, expected: Any, rtol: float, atol: float) -> bool:
    """True when ``got`` has the shape of ``expected`` and equals it within the tolerances.

    Text (a string, or a tuple of strings) must be equal exactly, and of the same kind.
    """
    if _is_text(expected):
        if isinstance(expected, str):
            return isinstance(got, str) and got == expected
        return isinstance(got, tuple | list) and tuple(got) == tuple(expected)
    try:
        got_c, expected_c = _as_comparable(got), _as_comparable(expected)
        if isinstance(expected_c, tuple):
            if not isinstance(got_c, tuple) or len(got_c) != len(expected_c):
                return False
            return all(close(g, e, rtol, atol) for g, e in zip(got_c, expected_c))
        if np.iscomplexobj(got_c) and not np.iscomplexobj(expected_c):
            return False
        if got_c.shape != expected_c.shape:
            return False
        return bool(np.allclose(got_c, expected_c, rtol=rtol, atol=atol, equal_nan=False))
    except (TypeError, ValueError):
        return False


def _shape_note(got: Any, expected: Any) -> str:
    if _is_text(expected):
        if isinstance(expected, str) and not isinstance(got, str):
            return f"The answer is one string, yours is a {type(got).__name__}."
        return ""
    try:
        got_c, expected_c = _as_comparable(got), _as_comparable(expected)
    except (TypeError, ValueError):  # e.g. a list of arrays of different lengths
        return ("Part of your answer is not one array (a list of arrays of different lengths?): "
                "return NumPy arrays of the shapes the task gives.")
    if isinstance(expected_c, tuple):
        if not isinstance(got_c, tuple) or len(got_c) != len(expected_c):
            return f"Return {len(expected_c)} things, as a tuple, in the order the task gives."
        return ""
    if isinstance(got_c, np.ndarray) and got_c.shape != expected_c.shape:
        return f"The answer should have shape {expected_c.shape}, yours has shape {got_c.shape}."
    if isinstance(got_c, np.ndarray) and np.iscomplexobj(got_c) and not np.iscomplexobj(expected_c):
        return "The answer is a real number: did you forget to take the magnitude (np.abs)?"
    return ""


def _diagnose(task: Task, case: Case, got: Any) -> str:
    for mistake in task.mistakes:
        try:
            wrong = mistake.wrong(case.expected, *case.args)
        except Exception:  # a mistake model that does not apply to this case
            continue
        if close(got, wrong, rtol=max(task.rtol, 1e-6), atol=task.atol):
            return mistake.hint
    return task.general_hint


def check(name: str, function: Callable[..., Any]) -> None:
    """Run the student's ``function`` on every case of task ``name`` and give feedback.

    Prints a short confirmation when every case passes. Otherwise raises ``AssertionError``
    whose message says which case failed, what was expected, what came back and, for the usual
    mistakes, a hint. An untouched stub (one that raises ``NotImplementedError``) gets the
    "Not done yet" message.

    Parameters
    ----------
    name : str
        The task, as written in the exercise's check cell.
    function : callable
        The student's function.
    """
    if name not in _REGISTRY:
        raise ValueError(f"unknown exercise task {name!r}; known tasks: {task_names()}")
    task = _REGISTRY[name]
    if not callable(function):
        raise AssertionError(
            f"{task.title}: the check needs your function itself, got {function!r}. "
            "Pass the function's name without calling it, e.g. check(..., my_function)."
        )
    cases = list(task.cases())
    for number, case in enumerate(cases, start=1):
        try:
            got = function(*case.args)
        except NotImplementedError:
            raise AssertionError(
                f"{NOT_DONE}: {task.title}. Replace `raise NotImplementedError()` in "
                f"`{getattr(function, '__name__', 'your function')}` with your code, "
                "run that cell, then run this check again."
            ) from None
        except Exception as error:  # the student's code failed: say where, in plain words
            raise AssertionError(
                f"{task.title}: your function raised {type(error).__name__}: {error}\n"
                f"  on case {number} of {len(cases)} ({case.label}), called with "
                f"{_describe_args(function, case.args)}."
            ) from None
        if close(got, case.expected, task.rtol, task.atol):
            continue
        unit = f" {task.unit}" if task.unit else ""
        lines = [
            f"{task.title}: case {number} of {len(cases)} ({case.label}) is not right.",
            f"  expected: {_format(case.expected)}{unit}",
            f"  got:      {_format(got)}",
        ]
        note = _shape_note(got, case.expected)
        if note:
            lines.append(f"  note: {note}")
        hint = _diagnose(task, case, got)
        if hint:
            lines.append(f"  hint: {hint}")
        raise AssertionError("\n".join(lines))
    print(f"Well done: {task.title} passes all {len(cases)} checks.")


def _describe_args(function: Callable[..., Any], args: tuple) -> str:
    try:
        names = list(inspect.signature(function).parameters)
    except (TypeError, ValueError):
        names = []
    parts = []
    for index, value in enumerate(args):
        label = names[index] if index < len(names) else f"argument {index + 1}"
        numeric = isinstance(value, float | int | np.ndarray) and not isinstance(value, bool)
        parts.append(f"{label}={_format(value) if numeric else repr(value)}")
    return ", ".join(parts)
