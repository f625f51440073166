"""The autograder: passes right answers, names the usual mistakes, never shows the reference."""

from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

import suspension
from suspension.grading import NOT_DONE, check, task_names


@pytest.fixture(autouse=True)
def strict_checks(monkeypatch):
    """Checks raise on "Not done yet" too, as under nbgrader."""
    monkeypatch.setenv("SUSPENSION_STRICT_CHECKS", "1")


def right_frequencies(ms, mu, ks, kt):
    M = np.diag([ms, mu])
    K = np.array([[ks, -ks], [-ks, ks + kt]])
    return np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)) / (2 * np.pi)


def test_a_right_answer_passes(capsys):
    check("quarter_car.natural_frequencies", right_frequencies)
    assert "passes all 3 checks" in capsys.readouterr().out


def test_untouched_stub_says_not_done_yet():
    def natural_frequencies(ms, mu, ks, kt):
        # YOUR CODE HERE
        raise NotImplementedError()

    with pytest.raises(AssertionError, match=NOT_DONE) as error:
        check("quarter_car.natural_frequencies", natural_frequencies)
    assert "natural_frequencies" in str(error.value)


@pytest.mark.parametrize(
    ("wrong", "hint"),
    [
        (lambda *a: right_frequencies(*a) * 2 * np.pi, "rad/s"),
        (lambda *a: right_frequencies(*a)[::-1], "ascending"),
        (lambda *a: (right_frequencies(*a) * 2 * np.pi) ** 2, "square root"),
    ],
)
def test_usual_mistakes_get_their_hint(wrong, hint):
    with pytest.raises(AssertionError, match=hint) as error:
        check("quarter_car.natural_frequencies", wrong)
    message = str(error.value)
    assert "expected:" in message and "got:" in message and "case 1 of 3" in message


def test_missing_tyre_spring_is_diagnosed():
    def no_tyre(ms, mu, ks, kt):
        M = np.diag([ms, mu])
        K = np.array([[ks, -ks], [-ks, ks]])
        return np.sqrt(np.clip(scipy.linalg.eigh(K, M, eigvals_only=True), 0, None)) / (2 * np.pi)

    with pytest.raises(AssertionError, match="tyre spring"):
        check("quarter_car.natural_frequencies", no_tyre)


def test_matrix_sign_and_tyre_mistakes():
    def positive_coupling(ms, mu, ks, kt):
        return np.diag([ms, mu]), np.array([[ks, ks], [ks, ks + kt]])

    def forgot_tyre(ms, mu, ks, kt):
        return np.diag([ms, mu]), np.array([[ks, -ks], [-ks, ks]])

    with pytest.raises(AssertionError, match="sign of the off-diagonal"):
        check("quarter_car.mass_and_stiffness", positive_coupling)
    with pytest.raises(AssertionError, match=r"ks \+ kt"):
        check("quarter_car.mass_and_stiffness", forgot_tyre)


def test_transmissibility_mistakes():
    def in_rad_per_s(car, f):
        return float(car.transmissibility(f / (2 * np.pi)))

    def complex_answer(car, f):
        return complex(car.frequency_response(f, output="body_displacement"))

    with pytest.raises(AssertionError, match="given in Hz"):
        check("quarter_car.transmissibility", in_rad_per_s)
    with pytest.raises(AssertionError, match="magnitude"):
        check("quarter_car.transmissibility", complex_answer)


def test_damping_ratio_fixed_wheel_estimate_is_diagnosed():
    with pytest.raises(AssertionError, match="fixed wheel"):
        check("quarter_car.body_damping_ratio", lambda car: car.cs / (2 * np.sqrt(car.ks * car.ms)))


def test_student_exception_is_reported_in_plain_words():
    def broken(ms, mu, ks, kt):
        return undefined_name  # noqa: F821

    with pytest.raises(AssertionError, match=r"(?s)raised NameError.*case 1 of 3.*ms=317.5"):
        check("quarter_car.natural_frequencies", broken)


def test_wrong_shape_is_explained():
    with pytest.raises(AssertionError, match=r"shape \(2,\)"):
        check("quarter_car.natural_frequencies", lambda *a: right_frequencies(*a)[0])


def test_passing_a_call_instead_of_the_function():
    with pytest.raises(AssertionError, match="without calling it"):
        check("quarter_car.natural_frequencies", right_frequencies(300.0, 40.0, 2e4, 2e5))


def test_unknown_task_is_a_value_error():
    with pytest.raises(ValueError, match="unknown exercise task 'nope'"):
        check("nope", right_frequencies)


def package_source_lines():
    """Every substantial line of code in the package (the references the checker runs)."""
    lines = set()
    for path in Path(suspension.__file__).parent.rglob("*.py"):
        for line in path.read_text(encoding="utf-8").splitlines():
            line = line.strip()
            if len(line) >= 30 and not line.startswith(("#", '"', "'")) and "=" in line:
                lines.add(line)
    return lines


def test_feedback_never_shows_reference_source():
    code = package_source_lines()
    assert len(code) > 500
    for name in task_names():
        try:
            check(name, lambda *args: -12345.0)
        except AssertionError as error:
            message = str(error)
        else:
            raise AssertionError(f"{name}: a wrong answer passed")
        shown = [line for line in code if line in message]
        assert not shown, f"{name} shows package code: {shown[:3]}"
