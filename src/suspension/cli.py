"""Command line: ``suspension optimize``, ``suspension evaluate`` and ``suspension road``.

Run ``suspension --help`` or ``python -m suspension COMMAND --help``. Bad arguments give one
clear message and exit status 2, never a traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from suspension.half_car import HalfCar
from suspension.objectives import OBJECTIVES, PAPER_OBJECTIVES
from suspension.road import RandomRoad
from suspension.seated_car import SeatedHalfCar

CAR_PARAMETERS = {
    "ms": "body mass, kg",
    "Iy": "body pitch inertia, kg m^2 (the paper's Ix)",
    "m1": "front wheel mass, kg",
    "m2": "rear wheel mass, kg",
    "a": "CG to front axle, m",
    "b": "CG to rear axle, m",
    "k1": "front tyre stiffness, N/m",
    "k2": "rear tyre stiffness, N/m",
}
CARS = {"half": HalfCar, "seated": SeatedHalfCar}
"""The vehicle models of ``--car``: the paper's half-car, or the half-car with a driver's seat
(whose seat spring k_seat and damper c_seat are then optimized too)."""
DESIGN = {"k3": "front spring, N/m", "k4": "rear spring, N/m", "c1": "front damper, N s/m",
          "c2": "rear damper, N s/m"}


class UserError(Exception):
    """A mistake in the command line or its files: reported in one line, exit status 2."""


# ----------------------------------------------------------------------------- arguments

def _add_road(parser: argparse.ArgumentParser) -> None:
    road = RandomRoad()
    group = parser.add_argument_group("road (the paper's generator)")
    group.add_argument("--roughness", default="C",
                       help="ISO 8608 class A-H or Gd(n0) in m^3 (default C)")
    group.add_argument("--length", type=float, default=road.length, help="road length, m")
    group.add_argument("--step", type=float, default=road.step, help="sampling step, m")
    group.add_argument("--min-wavelength", type=float, default=road.min_wavelength,
                       help="shortest wavelength, m")
    group.add_argument("--max-wavelength", type=float, default=road.max_wavelength,
                       help="longest wavelength, m")
    group.add_argument("--velocity", type=float, default=20.0, help="speed, m/s (default 20)")
    group.add_argument("--road-seed", type=int, default=0, help="seed of the random phases")


def _add_car(parser: argparse.ArgumentParser) -> None:
    car = HalfCar()
    group = parser.add_argument_group("car (defaults: the package's HalfCar)")
    group.add_argument("--car", choices=sorted(CARS), default="half",
                       help="half: the paper's 4-DOF half-car (default); seated: with a driver's "
                            "seat (5 DOF; k_seat, c_seat optimized too, seat_acceleration_wk "
                            "available as an objective)")
    for name, text in CAR_PARAMETERS.items():
        group.add_argument(f"--{name}", type=float, default=getattr(car, name),
                           help=f"{text} (default {getattr(car, name):g})")


def _add_method(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--method", default="frequency",
                        choices=["frequency", "exact", "rk45", "scipy"],
                        help="frequency domain (exact steady state, default) or a time-domain run")
    parser.add_argument("--duration", type=float, default=10.0,
                        help="time-domain methods: length of the run, s")
    parser.add_argument("--dt", type=float, default=0.005, help="time-domain methods: step, s")


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="suspension",
        description="Suspension design by multi-objective optimization (half-car, NSGA-II).",
    )
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    optimize = commands.add_parser(
        "optimize", help="tune k3, k4, c1, c2 with NSGA-II and write the results files",
        description="Tune the half-car's springs and dampers with NSGA-II. Writes the paper's "
                    "results text file and a JSON file with the settings and every generation.")
    _add_road(optimize)
    _add_car(optimize)
    _add_method(optimize)
    group = optimize.add_argument_group("optimizer")
    group.add_argument("--pop-size", type=int, default=100, help="population size (default 100)")
    group.add_argument("--generations", type=int, default=100, help="generations (default 100)")
    group.add_argument("--seed", type=int, default=0, help="seed of NSGA-II")
    group.add_argument("--crossover", default="sbx", choices=["sbx", "one_point"])
    group.add_argument("--mutation", default="polynomial", choices=["polynomial", "random_reset"])
    group.add_argument("--objectives", default=",".join(PAPER_OBJECTIVES),
                       help=f"comma-separated, from {', '.join(OBJECTIVES)} (and "
                            "seat_acceleration, seat_acceleration_wk with --car seated)")
    group.add_argument("--with-tyres", action="store_true",
                       help="also optimize the tyre stiffnesses k1, k2")
    group.add_argument("--travel-limit", type=float, default=None,
                       help="RMS front and rear travel must stay below this, m")
    group = optimize.add_argument_group("output")
    group.add_argument("--output", type=Path, default=Path("results.txt"),
                       help="the paper's results text file (default results.txt)")
    group.add_argument("--json", type=Path, default=None,
                       help="machine-readable record (default: the output name with .json)")
    group.add_argument("--resume", action="store_true",
                       help="continue an interrupted run from its JSON file's last generation")
    group.add_argument("--no-progress", action="store_true", help="no progress bar")

    evaluate = commands.add_parser(
        "evaluate", help="one design: the RMS objectives and the ISO 2631 comfort class",
        description="Evaluate one design (the paper's 'Process this solution').")
    for name, text in DESIGN.items():
        evaluate.add_argument(f"--{name}", type=float, default=getattr(HalfCar(), name),
                              help=f"{text} (default {getattr(HalfCar(), name):g})")
    _add_road(evaluate)
    _add_car(evaluate)
    _add_method(evaluate)

    road = commands.add_parser("road", help="generate a road; save its profile plot and data",
                               description="Generate a road (the paper's 'Show road').")
    _add_road(road)
    road.add_argument("--plot", type=Path, default=Path("road.png"), help="figure file (PNG/PDF/SVG)")
    road.add_argument("--data", type=Path, default=Path("road.csv"), help="CSV of x (m), h (m)")
    return parser


# --------------------------------------------------------------------------- building

def _road(arguments) -> RandomRoad:
    roughness = arguments.roughness
    try:
        roughness = float(roughness)
    except ValueError:
        roughness = roughness.upper()
    return RandomRoad(length=arguments.length, step=arguments.step, roughness=roughness,
                      min_wavelength=arguments.min_wavelength,
                      max_wavelength=arguments.max_wavelength, velocity=arguments.velocity,
                      seed=arguments.road_seed)


def _car(arguments) -> HalfCar:
    model = CARS[arguments.car]
    return model().replace(**{name: getattr(arguments, name) for name in CAR_PARAMETERS})


def _settings(arguments) -> dict:
    """Everything that decides the run, as plain JSON-able values."""
    keys = ["roughness", "length", "step", "min_wavelength", "max_wavelength", "velocity",
            "road_seed", "car", *CAR_PARAMETERS, "method", "duration", "dt", "pop_size", "generations",
            "seed", "crossover", "mutation", "objectives", "with_tyres", "travel_limit"]
    return {key: getattr(arguments, key) for key in keys}


def _problem(arguments):
    from suspension.problem import SuspensionProblem

    objectives = tuple(name.strip() for name in arguments.objectives.split(",") if name.strip())
    car = _car(arguments)
    tyres = ("k1", "k2") if arguments.with_tyres else ()
    return SuspensionProblem(
        car=car, road=_road(arguments), velocity=arguments.velocity,
        objectives=objectives, variables=car.design_parameters + tyres,
        method=arguments.method, travel_limit=arguments.travel_limit,
        duration=arguments.duration, dt=arguments.dt,
    )


# --------------------------------------------------------------------------- commands

def _optimize(arguments) -> int:
    from suspension import results
    from suspension.multiobjective import Checkpoint

    if arguments.pop_size < 4:
        raise UserError(f"--pop-size must be at least 4, got {arguments.pop_size}")
    if arguments.generations < 1:
        raise UserError(f"--generations must be at least 1, got {arguments.generations}")
    json_path = arguments.json or arguments.output.with_suffix(".json")
    if json_path == arguments.output:
        raise UserError(f"--json and --output must be different files, both are {json_path}")
    problem = _problem(arguments)
    settings = _settings(arguments)
    fronts: list[results.GenerationFront] = []
    resume_from = None
    if arguments.resume:
        if not json_path.exists():
            raise UserError(f"--resume: no results file {json_path} to continue from")
        record = results.read_json(json_path)
        if record["settings"] != settings:
            changed = sorted(k for k in settings if record["settings"].get(k) != settings[k])
            raise UserError(f"--resume: the settings differ from the interrupted run's: {changed}")
        fronts = record["generations"]
        if record.get("checkpoint") is None:
            raise UserError(f"--resume: {json_path} holds no checkpoint")
        resume_from = Checkpoint.from_dict(record["checkpoint"])
        if resume_from.number >= arguments.generations:
            print(f"{json_path}: the run is already complete ({resume_from.number} generations)")
            return 0

    variables = problem.variables
    progress = None
    if not arguments.no_progress:
        from tqdm import tqdm

        progress = tqdm(total=arguments.generations, initial=len(fronts), unit="gen",
                        desc="NSGA-II", file=sys.stderr)

    # Each generation is formatted once and kept: rewriting both files after every generation
    # then costs a join, not a new formatting of the whole run (quadratic in the generations).
    text_blocks = [results.format_generation(front) for front in fronts]
    json_items = [results.generation_json(front) for front in fronts]

    def save(record) -> None:
        front = results.GenerationFront(record.number, np.asarray(record.X), np.asarray(record.F))
        fronts.append(front)
        text_blocks.append(results.format_generation(front))
        json_items.append(results.generation_json(front))
        checkpoint = record.checkpoint.to_dict() if record.checkpoint is not None else None
        results.write_atomically(json_path, results.format_json(
            settings, json_items, checkpoint,
            extra={"objective_names": list(problem.objectives), "variable_names": list(variables),
                   "units": dict(zip(problem.objectives, problem.units))}))
        results.write_atomically(arguments.output, results.format_text(
            text_blocks, problem.objectives, variables))
        if progress is not None:
            progress.update(1)
            progress.set_postfix(front=len(record.F))

    try:
        problem.optimize(arguments.pop_size, arguments.generations, arguments.seed,
                         callback=save, crossover=arguments.crossover,
                         mutation=arguments.mutation, resume_from=resume_from)
    finally:
        if progress is not None:
            progress.close()
    print(f"wrote {arguments.output} and {json_path} ({len(fronts)} generations, "
          f"{len(fronts[-1].F)} designs in the final front)")
    return 0


def _evaluate(arguments) -> int:
    from suspension.comfort import comfort_class
    from suspension.objectives import objective_matrix

    car = _car(arguments)
    design = np.array([[arguments.k3, arguments.k4, arguments.c1, arguments.c2]])
    names = ("body_acceleration", "body_acceleration_wk", "travel_front", "travel_rear",
             "tire_force_front", "tire_force_rear")
    names += tuple(f"{name}{suffix}" for name in car.comfort_outputs if name not in names
                   for suffix in ("", "_wk"))
    units = car.vehicle().unit_of
    values = objective_matrix(design, car, _road(arguments), arguments.velocity, names,
                              method=arguments.method, duration=arguments.duration,
                              dt=arguments.dt, parameters=tuple(DESIGN))[0]
    print(f"design: k3 = {arguments.k3:g} N/m, k4 = {arguments.k4:g} N/m, "
          f"c1 = {arguments.c1:g} N s/m, c2 = {arguments.c2:g} N s/m")
    print(f"road: ISO 8608 class {arguments.roughness} at {arguments.velocity:g} m/s, "
          f"method {arguments.method}")
    print(f"{'RMS output':<24}{'value':>14}  unit")
    for name, value in zip(names, values):
        print(f"{name:<24}{value:>14.6g}  {units[name]}")
    weighted = values[names.index(f"{car.comfort_outputs[-1]}_wk")]  # at the seat if there is one
    print(f"comfort (ISO 2631-1 Annex C, a_w = {weighted:.3f} m/s^2): "
          f"{' / '.join(comfort_class(weighted))}")
    return 0


def _road_command(arguments) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from suspension.results import write_atomically

    road = _road(arguments)
    x, h = road.profile()
    lines = ["x_m,height_m"] + [f"{float(xi)!r},{float(hi)!r}" for xi, hi in zip(x, h)]
    write_atomically(arguments.data, "\n".join(lines) + "\n")
    fig, ax = plt.subplots(figsize=(10, 3))
    ax.plot(x, 1000 * h, lw=0.8)
    ax.set_xlabel("distance x (m)")
    ax.set_ylabel("height (mm)")
    ax.set_title(f"ISO 8608 class {arguments.roughness} road, wavelengths "
                 f"{arguments.min_wavelength:g}-{arguments.max_wavelength:g} m, "
                 f"RMS {1000 * road.rms_height:.2f} mm")
    fig.tight_layout()
    arguments.plot.parent.mkdir(parents=True, exist_ok=True)
    temporary = arguments.plot.with_name(f".{arguments.plot.stem}.tmp{arguments.plot.suffix}")
    try:
        fig.savefig(temporary, dpi=120)
        temporary.replace(arguments.plot)
    finally:
        temporary.unlink(missing_ok=True)
        plt.close(fig)
    print(f"wrote {arguments.plot} and {arguments.data} ({x.size} points, "
          f"RMS height {1000 * road.rms_height:.3f} mm)")
    return 0


COMMANDS = {"optimize": _optimize, "evaluate": _evaluate, "road": _road_command}


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``suspension`` command; returns the exit status."""
    parser = _parser()
    arguments = parser.parse_args(argv)
    try:
        return COMMANDS[arguments.command](arguments)
    except (UserError, ValueError) as error:
        parser.exit(2, f"suspension {arguments.command}: error: {error}\n")
    except KeyboardInterrupt:
        parser.exit(130, "interrupted; continue with --resume\n")
    except OSError as error:
        parser.exit(2, f"suspension {arguments.command}: error: {error}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
