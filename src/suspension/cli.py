"""Command line: ``suspension optimize``, ``suspension evaluate`` and ``suspension road``.

Run ``suspension --help`` or ``python -m suspension COMMAND --help``.

Exit status (also in ``--help``): 0 done; 2 a user error (one line naming the option, its value
and what is allowed, never a traceback: bad options, damaged or foreign files, work above the
size limits); 3 a constrained run (``--travel-limit``) finished but no design meets the limit;
130 interrupted (continue with ``--resume``).

The files of a run belong to it: a run does not overwrite another run's files without
``--force``, and a lock held for its lifetime makes a second run on the same files fail at once.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import os
import re
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from suspension import _validation as check
from suspension import files
from suspension.registry import OPTIMIZERS, ROADS, VEHICLES
from suspension.road import COHERENCES, RandomRoad, TwoTrackRandomRoad

# The options of a car -- its parameters with their units, words, defaults and allowed ranges,
# its design variables, objectives and travel outputs -- are not written here: they are read
# from the declaration of the model the registry names (``--car``), see
# :class:`suspension.vehicle.LinearModel`.
#: Hard bounds no option may pass, not even with ``--allow-large`` (beyond them the numbers
#: themselves overflow).
ROAD_LENGTH_MAX = 1e7  # m (10 000 km)
ROUGHNESS_RANGE = (1e-12, 1.0)  # Gd(n0), m^3 (class A is 1.6e-5, class H 2.6e-1)
COUNT_MAX = 10**12  # --pop-size and --generations
TIME_STEPS_MAX = 1e12  # --duration / --dt
#: Work above these is refused before it starts (``--allow-large`` runs it anyway).
MEMORY_LIMIT = 2e9  # bytes
ROAD_SAMPLES_LIMIT = 2_000_000
#: Memory of one NSGA-II generation per design of the population (the 2 N parents and
#: offspring: their evaluation, ``non_dominated_rank`` and survival, all O(N)), bytes. Measured
#: (peak resident memory above the interpreter's, ``--method frequency``): 2.6 kB at N = 10 000,
#: 20 000 and 40 000; rounded up.
OPTIMIZE_BYTES_PER_DESIGN = 3000
TIME_DOMAIN_BYTES_PER_STEP = 256  # per design and output time: 8 states, 8 bytes, 4 copies
#: Exit status of a constrained run that finished with no design meeting the limit.
INFEASIBLE_STATUS = 3
EPILOG = (
    "exit status: 0 done; 2 a user error (bad option, damaged or foreign file, work above "
    "the size limits); 3 a --travel-limit run finished but no design meets the limit; "
    "130 interrupted (continue with --resume)"
)


NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


class UserError(Exception):
    """A mistake in the command line or its files: reported in one line, exit status 2."""


# ----------------------------------------------------------------------------- arguments


def _generated_roads() -> tuple[str, ...]:
    """The road entries the command line builds: those made by the paper's random generator
    from the road options (the random road and its two-track form)."""
    return tuple(name for name in ROADS.names() if issubclass(ROADS.load(name), RandomRoad))


def _default_road(model) -> str:
    """The first generated road with a track for each of the car's tracks."""
    needed = len(set(model.input_tracks))
    return next(name for name in _generated_roads() if ROADS.load(name).tracks >= needed)


def _add_road(parser: argparse.ArgumentParser, model=None) -> None:
    road = RandomRoad()
    group = parser.add_argument_group("road (the paper's generator)")
    if model is not None:
        default = _default_road(model)
        group.add_argument(
            "--road",
            choices=_generated_roads(),
            default=default,
            help="; ".join(f"{name}: {_summary(ROADS.load(name))}" for name in _generated_roads())
            + f" (default for this car: {default}; a second track lies the car's track width "
            "from the first)",
        )
        group.add_argument(
            "--coherence",
            choices=COHERENCES,
            default=COHERENCES[0],
            help="two-track road: how the right track follows the left (default isotropic)",
        )
    group.add_argument(
        "--roughness", default="C", help="ISO 8608 class A-H or Gd(n0) in m^3 (default C)"
    )
    group.add_argument("--length", type=float, default=road.length, help="road length, m")
    group.add_argument("--step", type=float, default=road.step, help="sampling step, m")
    group.add_argument(
        "--min-wavelength", type=float, default=road.min_wavelength, help="shortest wavelength, m"
    )
    group.add_argument(
        "--max-wavelength", type=float, default=road.max_wavelength, help="longest wavelength, m"
    )
    low, high = check.VELOCITY_RANGE
    group.add_argument(
        "--velocity", type=float, default=20.0, help=f"speed, m/s, {low:g} to {high:g} (default 20)"
    )
    group.add_argument("--road-seed", type=int, default=0, help="seed of the random phases")


def _summary(model) -> str:
    """The first line of a model's docstring, without its final full stop."""
    return (model.__doc__ or model.__name__).strip().splitlines()[0].rstrip(".")


def _car_options(model, command: str):
    """The parameters of ``model`` that ``command`` offers as options: all of them for
    ``evaluate``; for ``optimize`` those it does not optimize."""
    return [
        entry
        for entry in model.parameter_table
        if command == "evaluate" or entry.name not in model.design_parameters
    ]


def _add_car(parser: argparse.ArgumentParser, car_name: str, command: str) -> None:
    model = VEHICLES.load(car_name)
    choices = "; ".join(
        f"{name}: {_summary(VEHICLES.load(name))}"
        + (" (default)" if name == VEHICLES.default else "")
        for name in VEHICLES.names()
    )
    group = parser.add_argument_group(
        f"car: --car {car_name}, the {model.__name__} (defaults: its documented vehicle; "
        "--car NAME --help lists another car's parameters)"
    )
    group.add_argument("--car", choices=VEHICLES.names(), default=VEHICLES.default, help=choices)
    defaults = model.defaults()
    for entry in _car_options(model, command):
        group.add_argument(
            f"--{entry.name}",
            type=float,
            default=defaults[entry.name],
            help=f"{entry.text}, {entry.unit}, {entry.low:g} to {entry.high:g} "
            f"(default {defaults[entry.name]:g})",
        )


def _add_method(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--method",
        default="frequency",
        choices=["frequency", "exact", "rk45", "scipy"],
        help="frequency domain (exact steady state, default) or a time-domain run",
    )
    parser.add_argument(
        "--duration", type=float, default=10.0, help="time-domain methods: length of the run, s"
    )
    parser.add_argument("--dt", type=float, default=0.005, help="time-domain methods: step, s")
    parser.add_argument(
        "--allow-large",
        action="store_true",
        help=f"run work estimated above the limits (memory "
        f"{MEMORY_LIMIT / 1e9:g} GB, {ROAD_SAMPLES_LIMIT:,} road samples)",
    )


def _optimizer_options() -> dict:
    """The options of every optimizer entry, by name (``crossover``, ``mutation``)."""
    options = {}
    for name in OPTIMIZERS.names():
        for option in OPTIMIZERS.load(name).options:
            options.setdefault(option.name, option)
    return options


def _owner(option_name: str) -> str:
    """The optimizers that have an option, for the help text."""
    owners = [
        name
        for name in OPTIMIZERS.names()
        if option_name in (option.name for option in OPTIMIZERS.load(name).options)
    ]
    return "/".join(owners)


def _algorithm_options(arguments) -> dict[str, str]:
    """The chosen optimizer's options from the command line (its defaults where not given);
    ``UserError`` for an option of another optimizer."""
    optimizer = OPTIMIZERS.load(arguments.algorithm)
    own = {option.name: option for option in optimizer.options}
    for name in _optimizer_options():
        if name not in own and getattr(arguments, name) is not None:
            raise UserError(
                f"--{name.replace('_', '-')} is an option of --algorithm {_owner(name)}, "
                f"not of --algorithm {arguments.algorithm}"
            )
    return {
        name: option.default if getattr(arguments, name) is None else getattr(arguments, name)
        for name, option in own.items()
    }


def _parser(
    car_name: str | None = None, command: str | None = "optimize"
) -> argparse.ArgumentParser:
    """The command line, with the options of the car ``car_name`` (default: the registry's).

    The optimizers' own options (and their labels) are read from their entries only when
    ``command`` is ``optimize``: building them imports the optimizers, which the other
    commands do not need.
    """
    car_name = VEHICLES.default if car_name is None else car_name
    model = VEHICLES.load(car_name)
    parser = argparse.ArgumentParser(
        prog="suspension",
        description="Suspension design by multi-objective optimization (half-car, NSGA-II).",
        epilog=EPILOG,
    )
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    commands.required = True

    variables = ", ".join(model.design_parameters)
    optimize = commands.add_parser(
        "optimize",
        help="tune a car's springs and dampers and write the results files",
        description=f"Tune the {model.__name__}'s springs and dampers ({variables}) with "
        "NSGA-II (or another --algorithm). Writes the paper's results text file, a JSON Lines "
        "record with the settings and every generation, and a checkpoint to --resume from.",
        epilog=EPILOG,
    )
    _add_road(optimize, model)
    _add_car(optimize, car_name, "optimize")
    _add_method(optimize)
    group = optimize.add_argument_group("optimizer")
    group.add_argument(
        "--algorithm",
        choices=OPTIMIZERS.names(),
        default=OPTIMIZERS.default,
        help="; ".join(
            f"{name}: {OPTIMIZERS.load(name).label if command == 'optimize' else name}"
            + (" (default)" if name == OPTIMIZERS.default else "")
            for name in OPTIMIZERS.names()
        ),
    )
    group.add_argument(
        "--pop-size", type=int, default=100, help="designs per generation (default 100)"
    )
    group.add_argument("--generations", type=int, default=100, help="generations (default 100)")
    group.add_argument("--seed", type=int, default=0, help="seed of the optimizer")
    for name, option in (_optimizer_options() if command == "optimize" else {}).items():
        group.add_argument(
            f"--{name.replace('_', '-')}",
            choices=option.choices,
            default=None,
            help=f"{option.help} (--algorithm {_owner(name)}; default {option.default})",
        )
    available = model().vehicle().unit_of
    group.add_argument(
        "--objectives",
        default=",".join(model.default_objectives),
        help=f"comma-separated, from {', '.join(available)} "
        f"(default {','.join(model.default_objectives)})",
    )
    group.add_argument(
        "--with-tyres",
        action="store_true",
        help=f"also optimize the tyre stiffnesses {', '.join(model.tyre_parameters)}",
    )
    group.add_argument(
        "--travel-limit",
        type=float,
        default=None,
        help=f"the RMS of {', '.join(model.travel_outputs)} must each stay below this, m",
    )
    group = optimize.add_argument_group("output")
    group.add_argument(
        "--output",
        type=Path,
        default=Path("results.txt"),
        help="the paper's results text file (default results.txt)",
    )
    group.add_argument(
        "--json",
        type=Path,
        default=None,
        help="machine-readable record (default: the output name with .json)",
    )
    group.add_argument(
        "--resume",
        action="store_true",
        help="continue an interrupted run from its checkpoint's last generation",
    )
    group.add_argument(
        "--force",
        action="store_true",
        help="overwrite the files of another run (or of this one) at these paths",
    )
    group.add_argument("--no-progress", action="store_true", help="no progress bar")

    evaluate = commands.add_parser(
        "evaluate",
        help="one design: the RMS objectives and the ISO 2631 comfort class",
        description="Evaluate one design (the paper's 'Process this solution').",
        epilog=EPILOG,
    )
    _add_road(evaluate, model)
    _add_car(evaluate, car_name, "evaluate")
    _add_method(evaluate)

    road = commands.add_parser(
        "road",
        help="generate a road; save its profile plot and data",
        description="Generate a road (the paper's 'Show road').",
        epilog=EPILOG,
    )
    _add_road(road)
    road.add_argument(
        "--allow-large",
        action="store_true",
        help=f"write more than {ROAD_SAMPLES_LIMIT:,} road samples",
    )
    road.add_argument(
        "--plot", type=Path, default=Path("road.png"), help="figure file (.png, .pdf, .svg, ...)"
    )
    road.add_argument(
        "--data",
        type=Path,
        default=Path("road.csv"),
        help="CSV of x (m) and each track's height (m)",
    )
    road.add_argument(
        "--force", action="store_true", help="overwrite --plot and --data if they exist"
    )
    tracks = road.add_argument_group("two tracks (--road two-track: a left and a right track)")
    tracks.add_argument(
        "--road",
        choices=_generated_roads(),
        default=ROADS.default,
        help="; ".join(f"{name}: {_summary(ROADS.load(name))}" for name in _generated_roads())
        + f" (default {ROADS.default}); with two tracks --data has a column per track",
    )
    tracks.add_argument(
        "--coherence",
        choices=COHERENCES,
        default=COHERENCES[0],
        help="how the right track follows the left (default isotropic)",
    )
    tracks.add_argument(
        "--track-width",
        type=float,
        default=TwoTrackRandomRoad.track_width,
        help=f"distance between the tracks, m (default {TwoTrackRandomRoad.track_width:g})",
    )
    for command in (parser, optimize, evaluate, road):  # "-1e-3" is a value, not an option
        command._negative_number_matcher = NEGATIVE_NUMBER
        command._has_negative_number_optionals = []
    return parser


# --------------------------------------------------------------------------- building


def _road(arguments) -> RandomRoad:
    roughness = arguments.roughness
    try:
        roughness = float(roughness)
    except ValueError:
        roughness = roughness.upper()
    else:
        low, high = ROUGHNESS_RANGE
        if not low <= roughness <= high:
            raise UserError(
                f"--roughness must be an ISO 8608 class A-H or Gd(n0) between {low:g} and "
                f"{high:g} m^3, got {arguments.roughness!r}"
            )
    entry = ROADS.load(getattr(arguments, "road", ROADS.default))
    options = dict(
        length=arguments.length,
        step=arguments.step,
        roughness=roughness,
        min_wavelength=arguments.min_wavelength,
        max_wavelength=arguments.max_wavelength,
        velocity=arguments.velocity,
        seed=arguments.road_seed,
    )
    if entry.tracks > 1:
        options["coherence"] = arguments.coherence
        spacing = getattr(arguments, "track_width", None)  # the road command's own option
        if spacing is None:
            spacing = _car(arguments).track_spacing()
        if spacing is not None:  # the tracks lie where the car's wheels run
            options["track_width"] = spacing
    return entry(**options)


def _car(arguments):
    """The car of the options: the model ``--car`` names with every parameter the command
    offers set from its option (an evaluated design is set apart, see :func:`_design`)."""
    model = VEHICLES.load(arguments.car)
    return model(
        **{entry.name: getattr(arguments, entry.name) for entry in _car_options(model, "optimize")}
    )


def _design(arguments) -> dict[str, float]:
    """The design ``evaluate`` is asked about: the car's design variables from their options."""
    model = VEHICLES.load(arguments.car)
    return {name: getattr(arguments, name) for name in model.design_parameters}


def _settings(arguments) -> dict:
    """Everything that decides the run, as plain JSON-able values."""
    keys = [
        "roughness",
        "length",
        "step",
        "min_wavelength",
        "max_wavelength",
        "velocity",
        "road_seed",
        "road",
        "coherence",
        "car",
        *(entry.name for entry in _car_options(VEHICLES.load(arguments.car), "optimize")),
        "method",
        "duration",
        "dt",
        "algorithm",
        "pop_size",
        "generations",
        "seed",
        "objectives",
        "with_tyres",
        "travel_limit",
    ]
    settings = {key: getattr(arguments, key) for key in keys}
    settings.update(_algorithm_options(arguments))
    return settings


def _problem(arguments):
    from suspension.problem import SuspensionProblem

    objectives = tuple(name.strip() for name in arguments.objectives.split(",") if name.strip())
    car = _car(arguments)
    tyres = car.tyre_parameters if arguments.with_tyres else ()
    return SuspensionProblem(
        car=car,
        road=_road(arguments),
        velocity=arguments.velocity,
        objectives=objectives,
        variables=car.design_parameters + tyres,
        method=arguments.method,
        travel_limit=arguments.travel_limit,
        duration=arguments.duration,
        dt=arguments.dt,
    )


# --------------------------------------------------------------------------- commands


def _check_common(arguments) -> None:
    """Check the options every command shares, naming the option (``--road-seed``, ...)."""
    check.velocity(arguments.velocity, name="--velocity")
    check.positive_int("--road-seed", arguments.road_seed, minimum=0)
    for name in ("length", "step", "min_wavelength", "max_wavelength"):
        option = f"--{name.replace('_', '-')}"
        check.positive(option, getattr(arguments, name), "m")
        if getattr(arguments, name) > ROAD_LENGTH_MAX:
            raise UserError(
                f"{option} must be at most {ROAD_LENGTH_MAX:g} m, got {getattr(arguments, name)!r}"
            )
    if getattr(arguments, "car", None) is not None:
        _check_car_options(arguments)
    if getattr(arguments, "method", "frequency") != "frequency":
        check.positive("--duration", arguments.duration, "s")
        check.positive("--dt", arguments.dt, "s")
        steps = arguments.duration / arguments.dt
        if not steps <= TIME_STEPS_MAX:
            raise UserError(
                f"--duration {arguments.duration:g} s at --dt {arguments.dt:g} s is {steps:.3g} "
                f"time steps; at most {TIME_STEPS_MAX:g} are possible (even with --allow-large)"
            )


def _check_car_options(arguments) -> None:
    """Each car option within its declared range (:class:`suspension.vehicle.Parameter`).

    A design variable of ``evaluate`` that breaks its sign rule (a negative spring) is left to
    the model, whose message names the design column.
    """
    model = VEHICLES.load(arguments.car)
    for entry in _car_options(model, arguments.command):
        value = check.as_real(f"--{entry.name}", getattr(arguments, entry.name))
        evaluated = arguments.command == "evaluate" and entry.name in model.design_parameters
        if evaluated and not entry.allows(value):
            continue
        if not entry.low <= value <= entry.high:
            raise UserError(
                f"--{entry.name} must be between {entry.low:g} and {entry.high:g} {entry.unit}, "
                f"got {value!r}"
            )


def _gigabytes(count: float) -> str:
    return f"{count / 1e9:.3g} GB"


def optimize_bytes(pop_size: int, generations: int, n_var: int, n_obj: int) -> float:
    """Estimated peak memory of ``suspension optimize`` above the interpreter's, bytes.

    Linear in the population: :data:`OPTIMIZE_BYTES_PER_DESIGN` per design for the generation
    being made; with 4 or more objectives, the blocked sort's ``RANK_BLOCK x 2 N x n_obj``
    booleans (measured: +40 MB at N = 20 000, 4 objectives; predicted 41 MB); plus what the run
    keeps of every generation (the checkpoint's population ``X``, ``F`` with violation, rank and
    crowding, and the first front's ``X``, ``F``): about ``16 (n_var + n_obj) + 64`` bytes per
    design and generation (176 for the paper's problem; measured 178 at N = 5 000 over 40
    generations).
    """
    from suspension.multiobjective import RANK_BLOCK

    sort = RANK_BLOCK * 2 * pop_size * n_obj if n_obj >= 4 else 0
    history = (16 * (n_var + n_obj) + 64) * pop_size * generations
    return float(OPTIMIZE_BYTES_PER_DESIGN * pop_size + sort + history)


def _check_work(arguments, designs: int, n_var: int = 4, n_obj: int = 3) -> None:
    """Refuse, before it starts, work whose memory is estimated above :data:`MEMORY_LIMIT`."""
    if arguments.allow_large:
        return
    estimates = []
    if arguments.command == "optimize":
        estimates.append(
            (
                optimize_bytes(designs, arguments.generations, n_var, n_obj),
                f"--pop-size {designs} for --generations {arguments.generations} "
                f"(memory linear in the population: {OPTIMIZE_BYTES_PER_DESIGN} bytes a "
                f"design for the generation being made, {16 * (n_var + n_obj) + 64} "
                "for each generation kept)",
            )
        )
    if arguments.method != "frequency":
        steps = arguments.duration / arguments.dt
        estimates.append(
            (
                TIME_DOMAIN_BYTES_PER_STEP * steps * designs,
                f"--duration {arguments.duration:g} s at --dt {arguments.dt:g} s is "
                f"{steps:.3g} time steps for each of {designs} designs",
            )
        )
    for size, what in estimates:
        if size > MEMORY_LIMIT:
            raise UserError(
                f"{what}: about {_gigabytes(size)} of memory, above the limit of "
                f"{_gigabytes(MEMORY_LIMIT)}; make it smaller, or run it anyway "
                "with --allow-large"
            )


#: |h lambda| at the edge of the Dormand-Prince 5(4) stability region on the negative real axis.
EXPLICIT_STABILITY = 3.3


def _check_explicit_steps(arguments, car) -> None:
    """Refuse at once an explicit (``rk45``/``scipy``) run that the bound on steps would stop.

    Stability alone needs steps ``h <= 3.3 / |lambda_max|`` (the fastest mode of ``car``), so
    at least ``duration |lambda_max| / 3.3`` steps; above the integrator's bound the run could
    only end in that error, after minutes.
    """
    from suspension.integrate import MAX_ATTEMPTS

    if arguments.method not in ("rk45", "scipy"):
        return
    fastest = float(np.abs(np.linalg.eigvals(car.state_space().A)).max())
    steps = arguments.duration * fastest / EXPLICIT_STABILITY
    if steps > MAX_ATTEMPTS:
        raise UserError(
            f"--method {arguments.method}: the fastest mode of this design "
            f"(|lambda| = {fastest:.3g} 1/s) needs at least {steps:.3g} explicit "
            f"steps over --duration {arguments.duration:g} s, above the bound of "
            f"{MAX_ATTEMPTS}: the design is too stiff for an explicit method; use "
            "--method exact"
        )


def _expand(arguments, *names: str) -> None:
    """Expand ``~`` in the path options once, so every check and write uses the same path
    (a shell does not expand ``--output=~/r.txt``)."""
    for name in names:
        value = getattr(arguments, name)
        if value is not None:
            setattr(arguments, name, Path(os.path.expanduser(str(value))))


def _paths(arguments) -> dict[str, Path]:
    """The optimize command's output files by option name, checked before any work."""
    from suspension.results import checkpoint_path

    _expand(arguments, "output", "json")
    for option, path in (("--output", arguments.output), ("--json", arguments.json)):
        if path is not None and (not path.name or path.name in (".", "..")):
            raise UserError(f"{option} {str(path)!r} has no file name; give one, e.g. results.txt")
    json_path = arguments.json or arguments.output.with_suffix(".json")
    if json_path.suffix != ".json":
        raise UserError(f"--json must end with .json, got {str(json_path)!r}")
    if arguments.output.suffix == ".json":
        raise UserError(
            f"--output is the text file; give it a name not ending with .json, got "
            f"{str(arguments.output)!r}"
        )
    paths = {
        "--output": arguments.output,
        "--json": json_path,
        "the checkpoint": checkpoint_path(json_path),
    }
    files.check_distinct(paths)
    for name, path in paths.items():
        files.check_output(path, name)
    return paths


class _Lock(files.RunLock):
    """A run lock whose failure to create its file is a one-line user error."""

    def __enter__(self):
        try:
            return super().__enter__()
        except OSError as error:
            raise UserError(
                f"cannot create the lock file {str(self.path)!r} beside the outputs: "
                f"{error.strerror}"
            ) from None


def _lock(path: Path, owner: str) -> files.RunLock:
    target = files.resolve(path)
    return _Lock(target.with_name(files.lock_name(target.name)), owner)


def _refuse_overwrite(paths: dict[str, Path], run_files, generations: int) -> None:
    """``UserError`` when an output already exists: a run owns its files (see ``--force``)."""
    from suspension import results

    existing = [name for name, path in paths.items() if path.exists()]
    if not existing or run_files.holds_only_headers():
        return  # nothing there, or only this run's headers (stopped right after writing them)
    json_path, checkpoint = paths["--json"], paths["the checkpoint"]
    if json_path.exists():
        try:
            header = results.read_header(json_path)
        except (ValueError, OSError):
            raise UserError(
                f"--json {str(json_path)!r} exists and is not a record of suspension "
                "optimize; choose another name, or overwrite it with --force"
            ) from None
        if header["run"] != run_files.run:
            changed = sorted(
                key
                for key in run_files.settings
                if header["settings"].get(key) != results._to_json(run_files.settings[key])
            )
            raise UserError(
                f"--json {str(json_path)!r} holds a different run (settings that "
                f"differ: {', '.join(changed) or 'none'}); choose another --output, "
                "or overwrite it with --force"
            )
        done = 0
        if checkpoint.exists():
            try:
                done = results.read_checkpoint(checkpoint)["generation"]
            except (ValueError, OSError):
                done = 0
        if done >= generations:
            raise UserError(
                f"{str(json_path)!r} already holds this run, complete ({done} "
                "generations); nothing to do (--force writes it again)"
            )
        raise UserError(
            f"{str(json_path)!r} holds this run, interrupted after generation {done}:"
            " continue it with --resume, or start it over with --force"
        )
    name = existing[0]
    text = paths["--output"]
    if name == "--output" and _starts_with(text, run_files.text_header):
        raise UserError(
            f"--output {str(text)!r} holds this run's start but its record {str(json_path)!r} "
            "is missing, so it cannot be continued; start the run over with --force"
        )
    raise UserError(
        f"{name} {str(paths[name])!r} exists and is not part of a run with these "
        "settings; choose another name, or overwrite it with --force"
    )


def _starts_with(path: Path, header: str) -> bool:
    """True when the file ``path`` begins with ``header`` (False if it cannot be read)."""
    expected = header.encode("utf-8")
    try:
        with open(path, "rb") as stream:
            return stream.read(len(expected)) == expected
    except OSError:
        return False


def _resume(run_files, paths: dict[str, Path], generations: int):
    from suspension import results

    json_path = paths["--json"]
    if not json_path.exists():
        if run_files.holds_only_headers():  # stopped right after the text file's header
            run_files.start()
            return None
        text = paths["--output"]
        if _starts_with(text, run_files.text_header):
            raise UserError(
                f"--resume: {str(json_path)!r} is missing, so {str(text)!r} (this run's start) "
                "cannot be continued; start the run over with --force"
            )
        raise UserError(f"--resume: no results file {str(json_path)!r} to continue from")
    header = results.read_header(json_path)
    if header["run"] != run_files.run:
        changed = sorted(
            key
            for key in run_files.settings
            if header["settings"].get(key) != results._to_json(run_files.settings[key])
        )
        raise UserError(f"--resume: the settings differ from the interrupted run's: {changed}")
    checkpoint = run_files.resume()
    return checkpoint


def _verify_resumed(problem, checkpoint, last, path: Path, arguments_algorithm: str) -> None:
    """``UserError`` unless the checkpoint's population and the record's last front are what
    the problem gives for their designs (objectives and constraint violations recomputed)."""
    from suspension.multiobjective import constraint_violation

    for what, designs, F, violation in (
        ("the checkpoint's population", checkpoint.X, checkpoint.F, checkpoint.violation),
        ("the record's last front", last.X, last.F, last.violation),
    ):
        designs = np.asarray(designs, dtype=float)
        if designs.ndim != 2 or designs.shape[1] != len(problem.variables):
            raise UserError(f"{path}: {what} has designs of shape {designs.shape}")
        inside = (designs >= problem.bounds[:, 0]) & (designs <= problem.bounds[:, 1])
        if not inside.all():
            raise UserError(f"{path}: {what} holds designs outside this run's bounds")
        recomputed = problem.evaluate(designs)
        if problem.travel_limit is not None:
            expected = constraint_violation(problem.constraints(designs))
        else:
            expected = np.zeros(len(designs))
        for name, stored, fresh in (
            ("objectives", F, recomputed),
            ("violations", violation, expected),
        ):
            stored = np.asarray(stored, dtype=float)
            if stored.shape != fresh.shape or not np.allclose(stored, fresh, rtol=1e-9, atol=1e-15):
                raise UserError(
                    f"{path}: the stored {name} of {what} are not those of its designs "
                    "(the file was changed); it cannot be continued: start again with --force"
                )
    if checkpoint.algorithm != arguments_algorithm:
        raise UserError(
            f"{path}: the checkpoint is of --algorithm {checkpoint.algorithm}, this run's is "
            f"{arguments_algorithm}"
        )


def _feasibility(problem, last) -> tuple[str, str | None, int]:
    """For a constrained run: words for the summary line, a closing line when no design meets
    the limit (else None), and the exit status."""
    limit = problem.travel_limit
    if limit is None:
        return "", None, 0
    feasible = last.violation <= 0.0
    limited = ", ".join(problem.limited)
    if feasible.any():
        return (f", all within --travel-limit {limit:g} m (RMS of {limited})", None, 0)
    best = int(np.argmin(last.violation))
    travel = 1e3 * (problem.constraints(np.asarray(last.X[best : best + 1]))[0] + limit)
    values = ", ".join(f"{name} {value:.3f} mm" for name, value in zip(problem.limited, travel))
    return (
        "",
        f"no design meets --travel-limit {limit:g} m: the least-violating one (design "
        f"{best + 1} of the final front, marked 'infeasible' in the files) misses it by "
        f"{1e3 * last.violation[best]:.3g} mm in total (RMS {values})",
        INFEASIBLE_STATUS,
    )


def _optimize(arguments) -> int:
    from suspension import results

    for option, value, low in (
        ("--pop-size", arguments.pop_size, 4),
        ("--generations", arguments.generations, 1),
    ):
        if value < low:
            raise UserError(f"{option} must be at least {low}, got {value}")
        if value > COUNT_MAX:
            shown = str(value) if len(str(value)) < 20 else f"a number of {len(str(value))} digits"
            raise UserError(f"{option} must be at most {COUNT_MAX:g}, got {shown}")
    check.positive_int("--seed", arguments.seed, minimum=0)
    if arguments.travel_limit is not None:
        check.positive("--travel-limit", arguments.travel_limit, "m")
    if arguments.resume and arguments.force:
        raise UserError("--resume continues a run and --force starts it over: give one of them")
    _check_common(arguments)
    paths = _paths(arguments)
    problem = _problem(arguments)
    _check_work(arguments, arguments.pop_size, len(problem.variables), len(problem.objectives))
    _check_explicit_steps(
        arguments,
        problem.car.replace(  # the stiffest corner of the bounds
            **dict(zip(problem.variables, problem.bounds[:, 1], strict=True))
        ),
    )
    settings = _settings(arguments)
    constraint = None
    if arguments.travel_limit is not None:
        constraint = (
            f"RMS {' and '.join(problem.limited)} <= {arguments.travel_limit!r} m (--travel-limit)"
        )
    run_files = results.RunFiles(
        paths["--output"],
        paths["--json"],
        settings,
        problem.objectives,
        problem.variables,
        extra={
            "units": dict(zip(problem.objectives, problem.units)),
            "constraint": constraint,
            "violation_unit": "m (total RMS travel above the limit; 0 = feasible)",
        },
        constraint=constraint,
    )
    owner = "suspension optimize --output " + str(arguments.output)
    with contextlib.ExitStack() as held:
        for path in paths.values():  # every file of the run: a run naming one of them waits
            held.enter_context(_lock(path, owner))
        held.enter_context(files.RecordLock(paths["--json"], "--json"))  # a live run's record
        resume_from = None
        if arguments.resume:
            resume_from = _resume(run_files, paths, arguments.generations)
            if resume_from is None:  # started over: lock the new record
                held.enter_context(files.RecordLock(paths["--json"], "--json"))
            else:
                _verify_resumed(
                    problem,
                    resume_from,
                    run_files.last,
                    paths["the checkpoint"],
                    arguments.algorithm,
                )
            if resume_from is not None and resume_from.number >= arguments.generations:
                print(
                    f"{paths['--json']}: the run is already complete "
                    f"({resume_from.number} generations)"
                )
                _, closing, status = _feasibility(problem, run_files.last)
                if closing is not None:
                    print(closing)
                return status
        else:
            if not arguments.force:
                _refuse_overwrite(paths, run_files, arguments.generations)
            run_files.start()
            held.enter_context(files.RecordLock(paths["--json"], "--json"))  # the new record
        progress = None
        if not arguments.no_progress:
            from tqdm import tqdm

            progress = tqdm(
                total=arguments.generations,
                initial=run_files.generations,
                unit="gen",
                desc=OPTIMIZERS.load(arguments.algorithm).label,
                file=sys.stderr,
            )

        def save(record) -> None:
            run_files.add(record)
            if progress is not None:
                progress.update(1)
                progress.set_postfix(front=len(record.F))

        try:
            problem.optimize(
                arguments.pop_size,
                arguments.generations,
                arguments.seed,
                callback=save,
                algorithm=arguments.algorithm,
                resume_from=resume_from,
                **_algorithm_options(arguments),
            )
        finally:
            if progress is not None:
                progress.close()
    words, closing, status = _feasibility(problem, run_files.last)
    size = len(run_files.last.F)
    print(
        f"wrote {arguments.output} and {paths['--json']} ({run_files.generations} generations, "
        f"{size} design{'s' if size != 1 else ''} in the final front{words})"
    )
    if closing is not None:
        print(closing)
    return status


def _report_names(car) -> tuple[str, ...]:
    """The outputs ``evaluate`` prints: the car's ``report_outputs``, each comfort output
    followed by its frequency-weighted forms."""
    vehicle = car.vehicle()
    names = []
    for name in car.report_outputs:
        names.append(name)
        if name in vehicle.comfort_outputs:
            names += [
                weighted for weighted, (base, _) in vehicle.weighted_outputs.items() if base == name
            ]
    return tuple(names)


def _evaluate(arguments) -> int:
    from suspension.comfort import comfort_class, comfort_weighting
    from suspension.objectives import objective_matrix

    _check_common(arguments)
    _check_work(arguments, 1)
    car = _car(arguments)
    chosen = _design(arguments)
    design = np.array([list(chosen.values())])
    if arguments.method in ("rk45", "scipy"):
        _check_explicit_steps(arguments, car.replace(**chosen))
    names = _report_names(car)
    units = car.vehicle().unit_of
    with np.errstate(all="ignore"):  # a non-finite result is reported below, in one line
        values = objective_matrix(
            design,
            car,
            _road(arguments),
            arguments.velocity,
            names,
            method=arguments.method,
            duration=arguments.duration,
            dt=arguments.dt,
            parameters=tuple(chosen),
        )[0]
    if not np.all(np.isfinite(values)):
        raise UserError(
            f"the responses of this design are not finite ({values.tolist()}): its "
            "parameters are outside what the model can compute"
        )
    print(
        "design: "
        + ", ".join(
            f"{name} = {value:g} {car.parameter(name).unit}" for name, value in chosen.items()
        )
    )
    road = _road(arguments)
    tracks = ""
    if road.tracks > 1:
        tracks = f", two tracks {road.track_width:g} m apart ({road.coherence})"
    print(
        f"road: ISO 8608 class {arguments.roughness} at {arguments.velocity:g} m/s{tracks}, "
        f"method {arguments.method}"
    )
    print(f"{'RMS output':<24}{'value':>14}  unit")
    for name, value in zip(names, values):
        print(f"{name:<24}{value:>14.6g}  {units[name]}")
    judged = f"{car.comfort_outputs[-1]}_{comfort_weighting().suffix}"  # at the seat if any
    weighted = values[names.index(judged)]
    print(
        f"comfort (ISO 2631-1 Annex C, a_w = {weighted:.3f} m/s^2): "
        f"{' / '.join(comfort_class(weighted))}"
    )
    return 0


def _figure_format(path: Path) -> str:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    supported = FigureCanvasAgg(Figure()).get_supported_filetypes()
    extension = path.suffix[1:].lower()
    if extension not in supported:
        raise UserError(
            f"--plot {str(path)!r}: the file name must end with one of "
            f"{', '.join('.' + name for name in sorted(supported))}, e.g. road.png"
        )
    return extension


def _road_command(arguments) -> int:
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    _check_common(arguments)
    width = arguments.track_width
    if not (np.isfinite(width) and 0.0 < width <= 1e3):
        raise UserError(
            f"--track-width must be a distance between the tracks in m, > 0, got {width:g}"
        )
    road = _road(arguments)
    samples = arguments.length / arguments.step + 1
    if samples > ROAD_SAMPLES_LIMIT and not arguments.allow_large:
        count = f"{samples:,.0f}" if samples < 1e12 else f"{samples:.3g}"
        raise UserError(
            f"--length {arguments.length:g} m at --step {arguments.step:g} m is "
            f"{count} samples (a CSV of about {samples * 31 / 1e6:.3g} MB), above "
            f"the limit of {ROAD_SAMPLES_LIMIT:,}; make it smaller, or write it "
            "anyway with --allow-large"
        )
    _expand(arguments, "plot", "data")
    files.check_distinct({"--plot": arguments.plot, "--data": arguments.data})
    extension = _figure_format(arguments.plot)
    for option, path in (("--plot", arguments.plot), ("--data", arguments.data)):
        files.check_output(path, option)
        if not arguments.force and (path.exists() or path.is_symlink()):
            raise UserError(
                f"{option} {str(path)!r} exists; choose another name, or overwrite it with --force"
            )
    x, tracks = _track_profiles(road)
    columns = ["x_m"] + [f"{name}_m" for name in tracks]
    rows = zip(x, *tracks.values())
    lines = [",".join(columns)] + [",".join(repr(float(value)) for value in row) for row in rows]
    fig, ax = plt.subplots(figsize=(10, 3))
    for name, h in tracks.items():
        ax.plot(x, 1000 * h, lw=0.8, label=name.replace("_", " ").replace("height", "track"))
    if len(tracks) > 1:
        ax.legend(loc="upper right")
    ax.set_xlabel("distance x (m)")
    ax.set_ylabel("height (mm)")
    rms = _track_rms(road)
    ax.set_title(
        f"ISO 8608 class {arguments.roughness} road, wavelengths "
        f"{arguments.min_wavelength:g}-{arguments.max_wavelength:g} m, "
        f"RMS {' / '.join(f'{1000 * value:.2f}' for value in rms)} mm"
        + (f" ({' / '.join(name.split('_')[0] for name in tracks)})" if len(tracks) > 1 else "")
    )
    fig.tight_layout()
    figure = io.BytesIO()
    try:
        fig.savefig(figure, dpi=120, format=extension)
    except (RuntimeError, OSError) as error:  # .pgf without xelatex, say
        raise UserError(
            f"--plot {str(arguments.plot)!r}: matplotlib cannot write .{extension} here "
            f"({' '.join(str(error).split())[:160]}); use .png, .pdf or .svg"
        ) from None
    finally:
        plt.close(fig)
    for option, path, data in (
        ("--data", arguments.data, "\n".join(lines) + "\n"),
        ("--plot", arguments.plot, figure.getvalue()),
    ):
        try:
            files.write_atomically(path, data, name=option, exclusive=not arguments.force)
        except FileExistsError:  # created by another process since the check above
            raise UserError(
                f"{option} {str(path)!r} was created by another process while this one ran; "
                "it is left as it is (choose another name, or overwrite it with --force)"
            ) from None
    if len(tracks) > 1:
        left, right = (1000 * value for value in rms)
        summary = f"two tracks, RMS height left {left:.3f} mm, right {right:.3f} mm"
    else:
        summary = f"RMS height {1000 * rms[0]:.3f} mm"
    print(f"wrote {arguments.plot} and {arguments.data} ({x.size} points, {summary})")
    return 0


def _track_profiles(road) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The sampled profile of each track of ``road``: ``{"height": h}`` for a road with one
    track, ``{"left_height": ..., "right_height": ...}`` for one with two (the CSV columns).

    The right track is sampled as the road samples its left one (one FFT, or chirp-z
    transforms), on the same points: the road with its harmonics replaced by the right track's.
    """
    x, left = road.profile()
    if getattr(road, "tracks", 1) < 2:
        return x, {"height": left}
    right = copy.copy(road)
    object.__setattr__(right, "harmonics", road.track(1))  # a private copy, never seen outside
    _, heights = right.profile()
    return x, {"left_height": left, "right_height": heights}


def _track_rms(road) -> list[float]:
    """RMS height of each track of ``road``, m."""
    if getattr(road, "tracks", 1) < 2:
        return [float(road.rms_height)]
    return [float(road.track(track).rms_height) for track in (0, 1)]


COMMANDS = {"optimize": _optimize, "evaluate": _evaluate, "road": _road_command}


def __getattr__(name: str):
    # ``CAR_PARAMETERS``: the optimize command's options of the default car, name -> words and
    # unit, as the page of the paper's run (suspension.widgets.run_panels) reads them; read from
    # the registry's default model, not written here.
    if name == "CAR_PARAMETERS":
        model = VEHICLES.load()
        return {
            entry.name: f"{entry.text}, {entry.unit}" for entry in _car_options(model, "optimize")
        }
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _named_car(argv: Sequence[str]) -> str:
    """The ``--car`` of a command line (also abbreviated, ``--ca``), or the default car (also
    for an unknown name, which the parser then refuses with its choices)."""
    name = VEHICLES.default
    for index, item in enumerate(argv):
        if item == "--":
            break
        option, equals, value = item.partition("=")
        if option in ("--ca", "--car"):
            if equals:
                name = value
            elif index + 1 < len(argv):
                name = argv[index + 1]
    return name if name in VEHICLES else VEHICLES.default


def _reported_errors() -> tuple[type[BaseException], ...]:
    """The errors reported in one line (exit status 2).

    An ``IntegrationError`` can only come from ``suspension.integrate`` once it is imported, and
    only the commands that integrate import it: it is not imported here for the others.
    """
    integrate = sys.modules.get("suspension.integrate")
    return (UserError, ValueError, OSError) + ((integrate.IntegrationError,) if integrate else ())


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``suspension`` command; returns the exit status.

    The options of a car are that car's own: the command line is built for the model ``--car``
    names (the default car without one), and built again if argparse read another one (an
    abbreviated ``--ca full``, say).
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    car_name = _named_car(argv)
    command = next((item for item in argv if not item.startswith("-")), None)
    parser = _parser(car_name, command)
    arguments, _ = parser.parse_known_args(argv)
    if getattr(arguments, "car", car_name) != car_name:  # argparse read another --car
        parser = _parser(arguments.car, command)
    arguments = parser.parse_args(argv)
    try:
        return COMMANDS[arguments.command](arguments)
    except _reported_errors() as error:
        message = " ".join(str(error).split())  # one line
        parser.exit(2, f"suspension {arguments.command}: error: {message}\n")
    except MemoryError:
        parser.exit(
            2,
            f"suspension {arguments.command}: error: out of memory; make the "
            "population, --duration / --dt or the road smaller\n",
        )
    except KeyboardInterrupt:
        parser.exit(130, "interrupted; continue with --resume\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
