"""The command line end to end: results files, resume after an interruption, bad arguments."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from suspension import cli, results
from suspension.problem import SuspensionProblem

SMALL = ["--pop-size", "12", "--generations", "6", "--seed", "5", "--no-progress"]


def run(arguments, capsys=None):
    code = cli.main(arguments)
    return code


def test_optimize_writes_both_files_in_the_paper_format(tmp_path, capsys):
    output = tmp_path / "run.txt"
    assert cli.main(["optimize", *SMALL, "--output", str(output)]) == 0
    fronts, objectives, variables = results.read_text(output)
    assert objectives == ["body_acceleration", "travel_front", "travel_rear"]
    assert variables == ["k3", "k4", "c1", "c2"]
    assert [front.generation for front in fronts] == [1, 2, 3, 4, 5, 6]
    record = results.read_json(tmp_path / "run.json")
    assert record["settings"]["pop_size"] == 12 and record["settings"]["seed"] == 5
    for text_front, json_front in zip(fronts, record["generations"]):
        np.testing.assert_array_equal(text_front.F, json_front.F)  # exact round trip
        np.testing.assert_array_equal(text_front.X, json_front.X)
    # the text file: a header per generation, then objective line, design line, alternately
    lines = [line for line in output.read_text().splitlines() if not line.startswith("#")]
    assert lines[0].startswith("Generation 1: ")
    assert len(lines[1].split()) == 3 and len(lines[2].split()) == 4
    # the last front is the optimizer's own result for the same problem and seed
    final = SuspensionProblem().optimize(12, 6, seed=5)
    np.testing.assert_array_equal(fronts[-1].F, final.F)
    assert not list(tmp_path.glob(".*.tmp"))


def test_same_seed_same_fronts_and_another_seed_differs(tmp_path):
    for name, seed in (("a", "5"), ("b", "5"), ("c", "6")):
        cli.main(["optimize", *SMALL[:-3], "--seed", seed, "--no-progress",
                  "--output", str(tmp_path / f"{name}.txt")])
    a, b, c = (tmp_path / f"{name}.txt" for name in "abc")
    assert a.read_text() == b.read_text()
    assert a.read_text() != c.read_text()


def test_interrupted_then_resumed_equals_uninterrupted(tmp_path, monkeypatch):
    whole, part = tmp_path / "whole.txt", tmp_path / "part.txt"
    assert cli.main(["optimize", *SMALL, "--output", str(whole)]) == 0

    real_add = results.RunFiles.add

    def interrupt_after_three_generations(self, generation):
        real_add(self, generation)
        if generation.number == 3:
            raise KeyboardInterrupt

    monkeypatch.setattr(results.RunFiles, "add", interrupt_after_three_generations)
    with pytest.raises(SystemExit) as exit_info:
        cli.main(["optimize", *SMALL, "--output", str(part)])
    assert exit_info.value.code == 130
    monkeypatch.setattr(results.RunFiles, "add", real_add)
    assert len(results.read_text(part)[0]) == 3

    assert cli.main(["optimize", *SMALL, "--output", str(part), "--resume"]) == 0
    assert part.read_text() == whole.read_text()
    assert (tmp_path / "part.json").read_bytes() == (tmp_path / "whole.json").read_bytes()


def test_sigint_from_outside_then_resume(tmp_path):
    """A real process interrupted with Ctrl-C at whatever generation, then resumed."""
    arguments = ["--pop-size", "40", "--generations", "60", "--seed", "2", "--no-progress"]
    whole, part = tmp_path / "whole.txt", tmp_path / "part.txt"
    command = [sys.executable, "-m", "suspension", "optimize", *arguments]
    subprocess.run([*command, "--output", str(whole)], check=True, capture_output=True)
    process = subprocess.Popen([*command, "--output", str(part)], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    while not (tmp_path / "part.json").exists() and time.monotonic() < deadline:
        time.sleep(0.02)
    process.send_signal(signal.SIGINT)
    process.communicate(timeout=60)
    subprocess.run([*command, "--output", str(part), "--resume"], check=True, capture_output=True)
    assert part.read_text() == whole.read_text()
    assert not [p for p in os.listdir(tmp_path) if p.endswith(".tmp")]


def test_resume_with_other_settings_is_refused(tmp_path, capsys):
    output = tmp_path / "run.txt"
    cli.main(["optimize", *SMALL, "--output", str(output)])
    with pytest.raises(SystemExit) as exit_info:
        cli.main(["optimize", *SMALL[:-1], "--seed", "9", "--no-progress", "--output",
                  str(output), "--resume"])
    assert exit_info.value.code == 2
    assert "settings differ" in capsys.readouterr().err


def test_evaluate_prints_the_rms_table_and_comfort_class(capsys):
    assert cli.main(["evaluate", "--k3", "20000", "--c2", "1800"]) == 0
    out = capsys.readouterr().out
    for name in ("body_acceleration", "travel_front", "travel_rear", "body_acceleration_wk"):
        assert name in out
    assert "comfort (ISO 2631-1" in out and "uncomfortable" in out


def test_road_saves_plot_and_data(tmp_path, capsys):
    plot, data = tmp_path / "r.png", tmp_path / "r.csv"
    assert cli.main(["road", "--roughness", "D", "--plot", str(plot), "--data", str(data)]) == 0
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    table = np.loadtxt(data, delimiter=",", skiprows=1)
    assert table.shape == (5001, 2)
    assert table[1, 0] == 0.05


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["optimize", "--pop-size", "2"], "--pop-size must be at least 4"),
        (["optimize", "--generations", "0"], "--generations must be at least 1"),
        (["optimize", "--objectives", "comfort"], "objectives must be chosen from"),
        (["evaluate", "--roughness", "Q"], "roughness must be an ISO 8608 class"),
        (["evaluate", "--k3", "-5"], "(k3) must be positive (> 0 N/m), got -5.0"),
        (["road", "--min-wavelength", "60"], "min_wavelength must be smaller"),
        (["road", "--velocity", "fast"], "invalid float value"),
        (["optimize", "--method", "euler"], "invalid choice"),
        (["optimize", "--resume", "--output", "/nonexistent/x.txt"], "no results file"),
    ],
)
def test_bad_arguments_give_one_message_and_status_2(arguments, message, capsys):
    with pytest.raises(SystemExit) as exit_info:
        cli.main(arguments)
    assert exit_info.value.code == 2
    error = capsys.readouterr().err
    assert message in error
    assert "Traceback" not in error


def test_help_of_every_command():
    for command in ([], ["optimize"], ["evaluate"], ["road"]):
        process = subprocess.run([sys.executable, "-m", "suspension", *command, "--help"],
                                 capture_output=True, text=True)
        assert process.returncode == 0 and "usage: suspension" in process.stdout


def test_installed_script_runs():
    script = os.path.join(os.path.dirname(sys.executable), "suspension")
    process = subprocess.run([script, "--help"], capture_output=True, text=True)
    assert process.returncode == 0 and "optimize" in process.stdout
