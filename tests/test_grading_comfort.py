"""The autograded tasks of Chapter 5: right answers pass, stubs are "not done", mistakes get hints."""

import math

import numpy as np
import pytest
from conftest import feedback

import suspension
from suspension.grading import check
from suspension.grading._core import close

TWO_PI = 2 * math.pi
# ISO 2631-1 Annex A, table A.1 (Wk): corner frequencies in Hz and quality factors.
F1, F2, F3, F4, Q4, F5, Q5, F6, Q6 = 0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91
SCALE = ((0.0, 0.315, "not uncomfortable"), (0.315, 0.63, "a little uncomfortable"),
         (0.5, 1.0, "fairly uncomfortable"), (0.8, 1.6, "uncomfortable"),
         (1.25, 2.5, "very uncomfortable"), (2.0, math.inf, "extremely uncomfortable"))


@pytest.fixture(autouse=True)
def strict_checks(monkeypatch):
    """Checks raise on failure, as under nbgrader."""
    monkeypatch.setenv("SUSPENSION_STRICT_CHECKS", "1")


def right_rms(x):
    return np.sqrt(np.mean(np.asarray(x) ** 2))


def right_wk(f, in_hz=True, band_limits=True, step_gain=True):
    f = np.asarray(f, dtype=float)
    s = 1j * (TWO_PI * f if in_hz else f)
    w1, w2, w3, w4, w5, w6 = (TWO_PI * x for x in (F1, F2, F3, F4, F5, F6))
    q1 = 1 / math.sqrt(2)
    Hh = 1 / (1 + w1 / (q1 * s) + (w1 / s) ** 2)
    Hl = 1 / (1 + s / (q1 * w2) + (s / w2) ** 2)
    Ht = (1 + s / w3) / (1 + s / (Q4 * w4) + (s / w4) ** 2)
    Hs = (1 + s / (Q5 * w5) + (s / w5) ** 2) / (1 + s / (Q6 * w6) + (s / w6) ** 2)
    if step_gain:
        Hs = Hs * (w5 / w6) ** 2
    H = Ht * Hs * (Hh * Hl if band_limits else 1.0)
    return np.abs(H)


def right_objective_vector(t, states, acceleration, a, b, start, pitch_sign=1.0, run_in=True,
                           order=(0, 1, 2)):
    keep = t >= start if run_in else np.ones(t.size, dtype=bool)
    zs, theta, z1, z2 = states[keep, :4].T
    values = [right_rms(acceleration[keep]),
              right_rms(zs + pitch_sign * a * theta - z1),
              right_rms(zs - pitch_sign * b * theta - z2)]
    return np.array([values[i] for i in order])


def right_design_objectives(design, car, road, velocity, names=None, **options):
    k3, k4, c1, c2 = design
    rms = suspension.rms_response(car.replace(k3=k3, k4=k4, c1=c1, c2=c2), road, velocity,
                                  **options)
    names = names or ("body_acceleration", "travel_front", "travel_rear")
    return np.array([rms[name] for name in names])


def right_label(a_w):
    return " / ".join(label for low, high, label in SCALE if low <= a_w < high)


RIGHT = {
    "comfort.rms": right_rms,
    "comfort.wk_magnitude": right_wk,
    "comfort.objective_vector": right_objective_vector,
    "comfort.design_objectives": right_design_objectives,
    "comfort.comfort_label": right_label,
}


@pytest.mark.parametrize(
    ("name", "wrong", "hint"),
    [
        ("comfort.rms", np.std, "standard deviation"),
        ("comfort.rms", lambda x: np.mean(np.abs(x)), "mean of |x|"),
        ("comfort.rms", lambda x: np.mean(x**2), "mean square"),
        ("comfort.rms", lambda x: np.sqrt(np.sum(x**2)), "number of samples"),
        ("comfort.rms", lambda x: np.max(np.abs(x)) / math.sqrt(2), "pure sine only"),
        ("comfort.wk_magnitude", lambda f: right_wk(f, in_hz=False), "in Hz"),
        ("comfort.wk_magnitude", lambda f: right_wk(TWO_PI * np.asarray(f)), "one of each"),
        ("comfort.wk_magnitude", lambda f: right_wk(f, step_gain=False), "gain factor"),
        ("comfort.wk_magnitude", lambda f: right_wk(f, band_limits=False), "band-limiting"),
        ("comfort.wk_magnitude", lambda f: right_wk(f) ** 2, "|Wk|**2"),
        ("comfort.wk_magnitude", lambda f: 1j * right_wk(f), "np.abs"),
        ("comfort.objective_vector", lambda *a: right_objective_vector(*a, pitch_sign=-1.0),
         "sign of the pitch term"),
        ("comfort.objective_vector", lambda *a: right_objective_vector(*a, run_in=False),
         "run-in"),
        ("comfort.objective_vector",
         lambda t, x, acc, a, b, s: right_objective_vector(t, x, acc, b, a, s), "FRONT axle"),
        ("comfort.objective_vector",
         lambda t, x, acc, a, b, s: right_objective_vector(t, x, acc, 0.0, 0.0, s),
         "The body pitches"),
        ("comfort.objective_vector", lambda *a: right_objective_vector(*a, order=(0, 2, 1)),
         "paper's order"),
        ("comfort.design_objectives", lambda d, car, road, v: right_design_objectives(
            car.design, car, road, v), "put the design into it"),
        ("comfort.design_objectives", lambda d, car, road, v: right_design_objectives(
            d[[1, 0, 3, 2]], car, road, v), "Front and rear are swapped"),
        ("comfort.design_objectives", lambda d, car, road, v: right_design_objectives(
            d[[2, 3, 0, 1]], car, road, v), "two springs first"),
        ("comfort.design_objectives", lambda d, car, road, v: right_design_objectives(
            d, car, road, v, ("body_acceleration", "travel_rear", "travel_front")),
         "paper's order"),
        ("comfort.design_objectives", lambda d, car, road, v: right_design_objectives(
            d, car, road, v, ("body_displacement", "travel_front", "travel_rear")),
         "not its displacement"),
        ("comfort.design_objectives", lambda d, car, road, v: right_design_objectives(
            d, car, road, v, ("body_acceleration_wk", "travel_front", "travel_rear"),
            weighting=suspension.objectives.WK_WEIGHTING), "Wk-weighted"),
        ("comfort.design_objectives", lambda d, car, road, v: right_design_objectives(
            d, car, road, v, wheelbase_delay=False), "wheelbase delay"),
        ("comfort.comfort_label",
         lambda a_w: next(label for low, high, label in SCALE if low <= a_w < high), "overlap"),
        ("comfort.comfort_label",
         lambda a_w: [label for low, high, label in SCALE if low <= a_w < high][-1], "overlap"),
        ("comfort.comfort_label",
         lambda a_w: tuple(label for low, high, label in SCALE if low <= a_w < high),
         "one string"),
        ("comfort.comfort_label",
         lambda a_w: " / ".join(label for low, high, label in SCALE if low < a_w <= high),
         "lower limit"),
    ],
)
def test_usual_mistakes_get_their_hint(name, wrong, hint):
    message = feedback(name, wrong)
    assert hint.lower() in message.lower(), message


def test_a_tuple_for_a_label_gets_a_note_about_its_type():
    with pytest.raises(AssertionError, match="one string, yours is a tuple"):
        check("comfort.comfort_label", lambda a_w: suspension.comfort_class(a_w))


def test_text_answers_are_compared_exactly():
    # The checker compares strings (and tuples of strings) for equality, not numerically.
    assert close("a little uncomfortable", "a little uncomfortable", 1e-6, 0.0)
    assert not close("uncomfortable", "a little uncomfortable", 1e-6, 0.0)
    assert close(("a", "b"), ("a", "b"), 1e-6, 0.0) and close(["a", "b"], ("a", "b"), 1e-6, 0.0)
    assert not close(("a",), "a", 1e-6, 0.0) and not close("a", ("a",), 1e-6, 0.0)
    assert not close(1.0, "1.0", 1e-6, 0.0)
    assert close(np.array([1.0, 2.0]), [1.0, 2.0 + 1e-9], 1e-6, 0.0)  # numbers unchanged
