"""Every registered exercise task: a right answer passes and an untouched stub is "not done yet".

Each ``tests/test_grading_<topic>.py`` holds, in ``RIGHT``, an answer written independently of the
package for each of its tasks; this file runs them all, and fails when a task has none.
"""

import importlib
from pathlib import Path

import pytest

from suspension.grading import NOT_DONE, check, task_names
from suspension.grading._core import _REGISTRY

TOPICS = sorted(path.stem for path in Path(__file__).parent.glob("test_grading_*.py")
                if path.stem != "test_grading_tasks")
RIGHT = {}
for topic in TOPICS:
    RIGHT.update(importlib.import_module(topic).RIGHT)


@pytest.fixture(autouse=True)
def strict_checks(monkeypatch):
    """Checks raise on "Not done yet" too, as under nbgrader."""
    monkeypatch.setenv("SUSPENSION_STRICT_CHECKS", "1")


def test_every_task_has_an_independent_right_answer():
    assert sorted(RIGHT) == task_names()


@pytest.mark.parametrize("name", task_names())
def test_right_answer_passes(name, capsys):
    check(name, RIGHT[name])
    assert "Well done" in capsys.readouterr().out


@pytest.mark.parametrize("name", task_names())
def test_untouched_stub_says_not_done_yet(name):
    def stub(*args):
        # YOUR CODE HERE
        raise NotImplementedError()

    with pytest.raises(AssertionError, match=NOT_DONE):
        check(name, stub)


def test_every_task_has_hidden_cases_for_grading():
    assert [name for name in task_names() if _REGISTRY[name].hidden_cases is None] == []


@pytest.mark.parametrize("name", task_names())
def test_right_answer_passes_the_hidden_cases(name, capsys):
    check(name, RIGHT[name], hidden=True)
    assert "passes all" in capsys.readouterr().out


@pytest.mark.parametrize("name", task_names())
def test_hidden_cases_differ_from_the_visible_ones(name):
    visible = {case.label for case in _REGISTRY[name].cases()}
    hidden = [case.label for case in _REGISTRY[name].hidden_cases()]
    assert hidden and not visible.intersection(hidden)
