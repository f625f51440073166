"""The results files: exact round trips, feasibility markers, damaged files, and a cost per
generation that does not depend on how many generations came before."""

import json

import numpy as np
import pytest

from suspension import cli, files, results
from suspension.multiobjective import Generation


def fronts(count=3, seed=0, infeasible=False):
    rng = np.random.default_rng(seed)
    items = []
    for g in range(1, count + 1):
        violation = rng.uniform(0, 1e-3, g + 1) if infeasible else np.zeros(g + 1)
        items.append(
            Generation(
                g,
                rng.uniform(1e3, 5e4, (g + 1, 4)),
                rng.uniform(0, 1, (g + 1, 3)),
                violation,
                n_evaluations=10 * g,
            )
        )
    return items


def test_one_generation_type_shared_with_the_optimizer():
    assert results.Generation is Generation
    front = results.Generation(4, np.ones((2, 4)), np.ones((2, 3)))
    assert front.number == 4
    assert not hasattr(results, "GenerationFront") and not hasattr(front, "generation")  # one name
    np.testing.assert_array_equal(front.violation, [0.0, 0.0])


@pytest.mark.parametrize("infeasible", [False, True])
def test_text_round_trip_bit_for_bit_with_violations(tmp_path, infeasible):
    names, variables = ["a", "b", "c"], ["k3", "k4", "c1", "c2"]
    items = fronts(infeasible=infeasible)
    text = results.format_text(items, names, variables, constraint="travel <= 0.006 m")
    blocks = [results.format_generation(front) for front in items]
    assert results.format_text(blocks, names, variables, constraint="travel <= 0.006 m") == text
    assert any(line.startswith(results.INFEASIBLE) for line in text.splitlines()) == infeasible
    path = tmp_path / "r.txt"
    results.write_atomically(path, text)
    back, back_names, back_variables = results.read_text(path)
    assert (back_names, back_variables) == (names, variables)
    for original, read in zip(items, back, strict=True):
        assert read.number == original.number
        np.testing.assert_array_equal(read.F, original.F)  # bit for bit
        np.testing.assert_array_equal(read.X, original.X)
        np.testing.assert_array_equal(read.violation, original.violation)


def test_json_record_round_trip_with_violations_and_evaluations(tmp_path):
    items = fronts(infeasible=True)
    settings = {"pop_size": 4, "travel_limit": 0.006}
    text = results.format_json(settings, items, extra={"units": {"a": "m"}})
    encoded = [results.generation_json(front) for front in items]
    assert results.format_json(settings, encoded, extra={"units": {"a": "m"}}) == text
    path = tmp_path / "r.json"
    results.write_atomically(path, text)
    record = results.read_json(path)
    assert record["settings"] == settings and record["checkpoint"] is None
    assert record["units"] == {"a": "m"} and record["run"] == results.run_id(settings)
    for original, read in zip(items, record["generations"], strict=True):
        np.testing.assert_array_equal(read.F, original.F)
        np.testing.assert_array_equal(read.X, original.X)
        np.testing.assert_array_equal(read.violation, original.violation)
        assert read.n_evaluations == original.n_evaluations
    # every line is JSON on its own (JSON Lines); the violation of every design is there
    lines = [json.loads(line) for line in text.splitlines()]
    assert [len(line["violation"]) for line in lines[1:]] == [2, 3, 4]


def test_a_line_cut_short_by_a_killed_run_is_left_out(tmp_path):
    path = tmp_path / "r.json"
    text = results.format_json({"seed": 1}, fronts())
    path.write_text(text[:-40])
    assert len(results.read_json(path)["generations"]) == 2


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("null\n", "holds a NoneType"),
        ("[1, 2]\n", "holds a list"),
        ('{"format_version": 2}\n', "no 'settings'"),
        ('{"format_version": 1, "settings": {}}\n', "format_version must be 2"),
        ("", "it is empty"),
        ("\x00\x01 not json\n", "line 1"),
        ('{"format_version": 2, "run": "x", "settings": {}}\n{"generation": 1, "X": 3}\n', "'F'"),
    ],
)
def test_damaged_json_records_give_one_line_errors(tmp_path, content, message):
    path = tmp_path / "r.json"
    path.write_text(content)
    with pytest.raises(ValueError, match=message) as error:
        results.read_json(path)
    assert "\n" not in str(error.value)


def test_damaged_checkpoints_give_one_line_errors(tmp_path):
    output = tmp_path / "run.txt"
    arguments = [
        "optimize",
        "--pop-size",
        "8",
        "--generations",
        "2",
        "--no-progress",
        "--output",
        str(output),
    ]
    assert cli.main(arguments) == 0
    checkpoint = results.checkpoint_path(tmp_path / "run.json")
    good = json.loads(checkpoint.read_text())
    broken_state = json.loads(json.dumps(good))
    del broken_state["checkpoint"]["rng_state"]["state"]["state"]
    for damaged in (
        None,
        [1, 2],
        {"format_version": 2},
        broken_state,
        {**good, "checkpoint": {**good["checkpoint"], "X": "oops"}},
    ):
        checkpoint.write_text(json.dumps(damaged))
        with pytest.raises(ValueError, match="checkpoint") as error:
            results.read_checkpoint(checkpoint)
        assert "\n" not in str(error.value)


def test_cost_of_a_generation_does_not_grow_with_the_run(tmp_path, monkeypatch):
    """Each generation appends its own lines and replaces a checkpoint of constant size: the
    bytes written for generation g do not depend on g (before, both files were rewritten in
    full every generation: quadratic in the run)."""
    written = []
    real_append, real_write = files.append, files.write_atomically

    def count_append(path, text, **options):
        written.append(("append", len(text)))
        return real_append(path, text, **options)

    def count_write(path, data, **options):
        written.append(("write", len(data)))
        return real_write(path, data, **options)

    monkeypatch.setattr(files, "append", count_append)
    monkeypatch.setattr(files, "write_atomically", count_write)
    output = tmp_path / "run.txt"
    assert (
        cli.main(
            [
                "optimize",
                "--pop-size",
                "8",
                "--generations",
                "30",
                "--seed",
                "3",
                "--no-progress",
                "--output",
                str(output),
            ]
        )
        == 0
    )
    # two headers, then per generation: two appends and one checkpoint write
    per_generation = [sum(size for _, size in written[2 + 3 * g : 5 + 3 * g]) for g in range(30)]
    assert [kind for kind, _ in written[2:5]] == ["append", "append", "write"]
    assert len(written) == 2 + 3 * 30
    assert max(per_generation) < 2 * min(per_generation)  # no growth with g
    monkeypatch.undo()
    assert output.read_text() == results.format_text(
        results.read_json(tmp_path / "run.json")["generations"],
        ["body_acceleration", "travel_front", "travel_rear"],
        ["k3", "k4", "c1", "c2"],
        run=results.run_id(results.read_json(tmp_path / "run.json")["settings"]),
    )
