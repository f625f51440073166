"""Every model owns its vocabulary, and generic code reads it from the registry (issue #21).

A vehicle declares its parameters (units, words, ranges, sign rules), design variables, tyres,
travel outputs, objectives and the (track, offset) of its inputs; the command line, the problem
and the objectives are generated from that declaration, and no module above the vehicles
imports a particular car.
"""

from __future__ import annotations

import ast
import dataclasses
from pathlib import Path

import numpy as np
import pytest

from suspension import cli
from suspension.objectives import available_objectives
from suspension.problem import SuspensionProblem
from suspension.registry import VEHICLES, Registry
from suspension.road import HarmonicRoad
from suspension.vehicle import TRACKS

SOURCE = Path(__file__).resolve().parents[1] / "src" / "suspension"
CAR_MODULES = {"quarter_car", "half_car", "seated_car", "full_car"}
GENERIC = ("cli", "problem", "objectives", "frequency", "simulation", "results", "multiobjective")
ROAD = HarmonicRoad([0.05, 0.2, 0.9], [0.01, 0.003, 0.0005], [0.0, 1.0, 2.0])


@pytest.mark.parametrize("name", VEHICLES.names())
def test_a_model_declares_every_parameter_it_has(name):
    model = VEHICLES.load(name)
    fields = [field.name for field in dataclasses.fields(model)]
    assert [entry.name for entry in model.parameter_table] == fields
    defaults = model.defaults()
    car = model()
    for entry in model.parameter_table:
        assert defaults[entry.name] == getattr(car, entry.name)
        assert entry.low <= defaults[entry.name] <= entry.high, entry
        assert entry.allows(defaults[entry.name])
        assert entry.unit and entry.text
    assert set(model.parameter_units()) == set(fields)


@pytest.mark.parametrize("name", VEHICLES.names())
def test_everything_generic_code_reads_is_declared_and_consistent(name):
    model = VEHICLES.load(name)
    car = model()
    vehicle = car.vehicle()
    units = car.parameter_units()
    for parameter in model.design_parameters + model.tyre_parameters:
        assert parameter in units
    available = available_objectives(vehicle)
    for output in model.travel_outputs + model.tyre_force_outputs + model.report_outputs:
        assert output in vehicle.outputs
    assert model.default_objectives and set(model.default_objectives) <= set(available)
    assert model.travel_outputs and model.tyre_force_outputs
    assert len(model.input_tracks) == len(model.inputs)
    positions = car.input_positions()
    assert len(positions) == len(model.inputs)
    assert all(track in range(len(TRACKS)) and offset >= 0.0 for track, offset in positions)
    for spring, damper, mass, band in car.tuned_elements():
        assert spring in units and damper in units and mass > 0 and band in ("ride", "seat")


@pytest.mark.parametrize("name", VEHICLES.names())
def test_the_problem_reads_the_declaration(name):
    car = VEHICLES.load(name)()
    problem = SuspensionProblem(car=car, road=ROAD, velocity=15.0, travel_limit=0.01)
    assert problem.objectives == car.default_objectives
    assert problem.variables == car.design_parameters
    assert problem.limited == car.travel_outputs
    X = problem.bounds.mean(axis=1)[None, :]
    assert problem.evaluate(X).shape == (1, len(car.default_objectives))
    assert problem.constraints(X).shape == (1, len(car.travel_outputs))


def test_no_module_above_the_vehicles_imports_a_particular_car():
    for module in GENERIC:
        package = SOURCE / module  # a package (multiobjective/) is read file by file
        files = sorted(package.glob("*.py")) if package.is_dir() else [SOURCE / f"{module}.py"]
        assert files, module
        for path in files:
            tree = ast.parse(path.read_text())
            for node in ast.walk(tree):
                if isinstance(node, ast.ImportFrom) and node.module:
                    assert node.module.rsplit(".", 1)[-1] not in CAR_MODULES, (path, node.module)
                if isinstance(node, ast.Import):
                    for alias in node.names:
                        assert alias.name.rsplit(".", 1)[-1] not in CAR_MODULES, (path, alias.name)


def test_a_registry_loads_on_demand_and_names_its_choices():
    registry = Registry("thing", {"a": "math:pi", "b": "math:tau"}, default="a")
    assert registry.names() == ("a", "b") and "b" in registry and len(registry) == 2
    assert registry.load() == registry["a"] == np.pi
    with pytest.raises(ValueError, match=r"thing must be one of \['a', 'b'\], got 'c'"):
        registry.load("c")
    assert VEHICLES.name_of(VEHICLES.load("half")()) == "half"


# ------------------------------------------------------------------------------ command line


@pytest.mark.parametrize("name", VEHICLES.names())
def test_evaluate_prints_each_cars_own_table_with_its_own_defaults(name, capsys):
    assert cli.main(["evaluate", "--car", name]) == 0
    out = capsys.readouterr().out
    model = VEHICLES.load(name)
    defaults = model.defaults()
    design = ", ".join(
        f"{p} = {defaults[p]:g} {model.parameter(p).unit}" for p in model.design_parameters
    )
    assert f"design: {design}" in out
    for output in model.report_outputs:
        assert f"\n{output} " in out
    assert "comfort (ISO 2631-1" in out


@pytest.mark.parametrize("name", VEHICLES.names())
def test_help_lists_each_cars_own_parameters(name, capsys):
    for command in ("evaluate", "optimize"):
        with pytest.raises(SystemExit) as stop:
            cli.main([command, "--car", name, "--help"])
        assert stop.value.code == 0
        text = capsys.readouterr().out
        model = VEHICLES.load(name)
        for entry in model.parameter_table:
            offered = command == "evaluate" or entry.name not in model.design_parameters
            assert (f"--{entry.name} " in text) == offered, (command, entry.name)


def test_a_parameter_of_another_car_is_not_an_option(capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["evaluate", "--car", "quarter", "--k3", "20000"])
    assert stop.value.code == 2
    assert "unrecognized arguments: --k3" in capsys.readouterr().err


def test_an_abbreviated_car_option_still_gives_that_cars_options(capsys):
    assert cli.main(["evaluate", "--ca", "quarter", "--ks", "30000"]) == 0
    assert "design: ks = 30000 N/m" in capsys.readouterr().out


def test_the_range_of_a_cars_own_parameter_is_checked(capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["evaluate", "--car", "quarter", "--mu", "1e6"])
    assert stop.value.code == 2
    assert "--mu must be between 0.1 and 10000 kg, got 1000000.0" in capsys.readouterr().err


def test_optimize_the_quarter_car(tmp_path):
    from suspension import results

    output = tmp_path / "q.txt"
    arguments = ["optimize", "--car", "quarter", "--pop-size", "8", "--generations", "3"]
    assert cli.main([*arguments, "--no-progress", "--output", str(output)]) == 0
    fronts, objectives, variables = results.read_text(output)
    assert objectives == ["body_acceleration", "travel"] and variables == ["ks", "cs"]
    assert results.read_json(tmp_path / "q.json")["settings"]["kt"] == 192_000.0
