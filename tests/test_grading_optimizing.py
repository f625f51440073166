"""The autograded tasks of Chapter 7: right answers pass, stubs are "not done", mistakes get hints.

The right answers are written here the way a student would, from the chapter's equations, with
the package's model pieces (rms_response) but not the functions that give the checker its
reference values (dominates, default_bounds, knee_point, read_text).
"""

import numpy as np
import pytest
from conftest import feedback

import suspension


@pytest.fixture(autouse=True)
def strict_checks(monkeypatch):
    """Checks raise on failure, as under nbgrader."""
    monkeypatch.setenv("SUSPENSION_STRICT_CHECKS", "1")


def right_beating(F, f_car, rule="dominates"):
    F, f_car = np.asarray(F), np.asarray(f_car)
    no_worse, better = np.all(F <= f_car, axis=1), np.any(F < f_car, axis=1)
    rows = {
        "dominates": no_worse & better,
        "any": better,
        "all strict": np.all(F < f_car, axis=1),
        "car dominates": np.all(F >= f_car, axis=1) & np.any(F > f_car, axis=1),
    }[rule]
    return [i for i in range(len(F)) if rows[i]]


def right_bounds(
    car, swap=False, omega=2 * np.pi, two=2.0, upper_spring="stiff", transpose=False, masses=None
):
    front = car.ms * car.b / (car.a + car.b)
    rear = car.ms * car.a / (car.a + car.b)
    if masses is not None:
        front, rear = masses(car)
    if swap:
        front, rear = rear, front
    rows_k, rows_c = [], []
    for m in (front, rear):
        k_min, k_max = m * (omega * 0.7) ** 2, m * (omega * 1.6) ** 2
        rows_k.append([k_min, k_max])
        k_for_upper = k_max if upper_spring == "stiff" else k_min
        rows_c.append([two * 0.1 * np.sqrt(k_min * m), two * 0.6 * np.sqrt(k_for_upper * m)])
    bounds = np.array(rows_k + rows_c)
    return bounds.T if transpose else bounds


def right_knee(
    F, normalize=True, subtract=True, pick=np.argmin, guard=True, plus_one=0, metric="euclid"
):
    F = np.asarray(F, dtype=float)
    if normalize:
        low, high = F.min(axis=0), F.max(axis=0)
        span = high - low if subtract else high
        if guard:
            span = np.where(span > 0, span, 1.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            F = ((F - low) if subtract else F) / span
    distance = np.linalg.norm(F, axis=1) if metric == "euclid" else F.sum(axis=1)
    return int(pick(distance)) + plus_one


def right_read_results(text, swap=False, first=1, drop_last=False, per_generation=False):
    generation, F, X = [], [], []
    number, pending = None, []
    blocks = []
    for line in text.splitlines():
        if line.startswith("#") or not line.strip():
            continue
        if line.startswith("Generation"):
            if number is not None:
                blocks.append((number, pending))
            number = int(line.split()[1].rstrip(":")) - 1 + first
            pending = []
        else:
            pending.append([float(value) for value in line.split()])
    if number is not None and not drop_last:
        blocks.append((number, pending))
    for number, rows in blocks:
        objectives, designs = rows[0::2], rows[1::2]
        if swap:
            objectives, designs = designs, objectives
        generation += [number] * (1 if per_generation else len(objectives))
        F += objectives
        X += designs
    if per_generation:
        generation = sorted(set(generation))
    return np.array(generation), np.array(F), np.array(X)


def right_best(F, limit, rule="right"):
    F = np.asarray(F)
    if rule == "strict":
        inside = (F[:, 1] < limit) & (F[:, 2] < limit)
    elif rule == "front only":
        inside = F[:, 1] <= limit
    elif rule == "no limit":
        inside = np.ones(len(F), dtype=bool)
    else:
        inside = (F[:, 1] <= limit) & (F[:, 2] <= limit)
    rows = np.flatnonzero(inside)
    if rule == "least travel":
        return int(rows[np.argmin(F[rows, 1:].max(axis=1))])
    best = int(np.argmin(F[rows, 0]))
    return best if rule == "filtered index" else int(rows[best])


RIGHT = {
    "optimizing.designs_beating_the_car": right_beating,
    "optimizing.design_bounds": right_bounds,
    "optimizing.knee": right_knee,
    "optimizing.read_results": right_read_results,
    "optimizing.best_within_limit": right_best,
}


hint_of = feedback


@pytest.mark.parametrize(
    ("wrong", "hint"),
    [
        (lambda F, f: right_beating(F, f, "any"), "not enough"),
        (lambda F, f: right_beating(F, f, "all strict"), "too strict"),
        (lambda F, f: right_beating(F, f, "car dominates"), "the car beats"),
        (lambda F, f: [i + 1 for i in right_beating(F, f)], "count from 0"),
    ],
)
def test_beating_the_car_mistakes_get_their_hints(wrong, hint):
    assert hint in hint_of("optimizing.designs_beating_the_car", wrong)


def test_a_mask_is_not_a_list_of_indices():
    def mask(F, f_car):
        return np.all(np.asarray(F) <= f_car, axis=1) & np.any(np.asarray(F) < f_car, axis=1)

    assert "True/False" in hint_of("optimizing.designs_beating_the_car", mask)


def test_the_car_on_the_front_is_beaten_by_none_and_worn_dampers_by_several():
    from suspension.grading.optimizing import _beating_cases

    worn, default, hand, none = _beating_cases()
    assert len(worn.expected) == 7 and len(default.expected) == 0
    assert hand.expected.tolist() == [0, 1] and none.expected.size == 0


@pytest.mark.parametrize(
    ("wrong", "hint"),
    [
        (lambda car: right_bounds(car, transpose=True), "shape (4, 2)"),
        (lambda car: right_bounds(car, swap=True), "axle shares are swapped"),
        (lambda car: right_bounds(car, masses=lambda c: (c.ms, c.ms)), "not all of ms"),
        (lambda car: right_bounds(car, masses=lambda c: (c.ms / 2, c.ms / 2)), "half and half"),
        (lambda car: right_bounds(car, omega=1.0), "in Hz"),
        (lambda car: right_bounds(car, two=1.0), "forget the 2"),
        (lambda car: right_bounds(car, upper_spring="soft"), "stiffest spring"),
        (lambda car: right_bounds(car)[[0, 2, 1, 3]], "paper's order"),
    ],
)
def test_bounds_mistakes_get_their_hints(wrong, hint):
    assert hint in hint_of("optimizing.design_bounds", wrong)


def test_bounds_lower_damper_on_the_stiff_spring_gets_its_hint():
    def wrong(car):
        bounds = right_bounds(car)
        for row, k_row in ((2, 0), (3, 1)):
            m = bounds[k_row, 1] / (2 * np.pi * 1.6) ** 2
            bounds[row, 0] = 2 * 0.1 * np.sqrt(bounds[k_row, 1] * m)
        return bounds

    assert "softest spring" in hint_of("optimizing.design_bounds", wrong)


@pytest.mark.parametrize(
    ("wrong", "hint"),
    [
        (lambda F: np.asarray(F)[right_knee(F)], "not its objective values"),
        (lambda F: right_knee(F, plus_one=1), "without adding 1"),
        (lambda F: right_knee(F, normalize=False), "Normalize first"),
        (lambda F: right_knee(F, subtract=False), "subtract each column's minimum"),
        (lambda F: right_knee(F, pick=np.argmax), "np.argmax"),
        (lambda F: right_knee(F, metric="sum"), "Euclidean distance"),
        (lambda F: right_knee(F, guard=False), "max - min = 0"),
    ],
)
def test_knee_mistakes_get_their_hints(wrong, hint):
    with np.errstate(divide="ignore", invalid="ignore"):
        assert hint in hint_of("optimizing.knee", wrong)


@pytest.mark.parametrize(
    ("wrong", "hint"),
    [
        (lambda text: right_read_results(text, swap=True), "objective line comes first"),
        (lambda text: right_read_results(text, first=0), "not 0"),
        (lambda text: right_read_results(text, drop_last=True), "last generation is missing"),
        (lambda text: right_read_results(text, per_generation=True), "one entry per solution"),
    ],
)
def test_results_file_mistakes_get_their_hints(wrong, hint):
    assert hint in hint_of("optimizing.read_results", wrong)


@pytest.mark.parametrize(
    ("rule", "hint"),
    [
        ("filtered index", "position among the designs"),
        ("front only", "Both travels"),
        ("strict", "means <="),
        ("least travel", "lowest body acceleration"),
        ("no limit", "keep only the designs"),
    ],
)
def test_travel_limit_mistakes_get_their_hints(rule, hint):
    assert hint in hint_of(
        "optimizing.best_within_limit", lambda F, limit: right_best(F, limit, rule)
    )


def test_the_results_file_task_reads_what_the_command_line_writes(tmp_path):
    """The reference answer of the results task is what the package's reader gives."""
    from suspension import cli, results

    output = tmp_path / "run.txt"
    assert (
        cli.main(
            [
                "optimize",
                "--pop-size",
                "8",
                "--generations",
                "3",
                "--seed",
                "1",
                "--no-progress",
                "--output",
                str(output),
            ]
        )
        == 0
    )
    generation, F, X = right_read_results(output.read_text())
    fronts, _, _ = results.read_text(output)
    assert np.array_equal(generation, np.concatenate([[f.number] * len(f.F) for f in fronts]))
    assert np.array_equal(F, np.vstack([f.F for f in fronts]))
    assert np.array_equal(X, np.vstack([f.X for f in fronts]))


def test_a_ragged_answer_gets_feedback_not_a_traceback():
    """One array per generation instead of one stacked array: the checker must still answer."""

    def per_generation(text):
        generation, F, X = right_read_results(text)
        numbers = sorted(set(generation.tolist()))
        return (
            numbers,
            [F[generation == g] for g in numbers],
            [X[generation == g] for g in numbers],
        )

    message = hint_of("optimizing.read_results", per_generation)
    assert "not one array" in message and "expected:" in message


def test_the_solution_notebooks_folded_answer_counts():
    """Chapter 7's exercise says: 1 of 40 designs beats the default car, 9 of 40 worn dampers."""
    from suspension.problem import SuspensionProblem

    problem = SuspensionProblem()
    run = problem.optimize(pop_size=40, generations=20, seed=1)
    counts = [
        len(right_beating(run.F, problem.evaluate(car.design[None, :])[0]))
        for car in (suspension.HalfCar(), suspension.HalfCar(c1=700.0, c2=600.0))
    ]
    assert (counts, len(run.F)) == ([1, 9], 40)
