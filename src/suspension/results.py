"""The results files of an optimization run: appended generation by generation, never rewritten.

Three files record a run (``--output r.txt`` gives ``r.txt``, ``r.json`` and
``r.checkpoint.json``):

* the **paper's text file** (Florea & Cofaru 2017): for each generation the best solutions (the
  first front), each solution as one line of objective values followed by one line of design
  variables::

      # suspension optimize results: objectives body_acceleration travel_front travel_rear
      # design variables k3 k4 c1 c2
      Generation 1: 14 solutions
      1.0234 0.012 0.0131
      21000 19000 1500 1400
      ...

  In a constrained run (``--travel-limit``) a design that breaks the constraint is followed by
  a line ``# infeasible: violation 0.00091`` (its total constraint violation, m).

* a **JSON Lines record**: a first line with the settings and names, then one line per
  generation with its designs ``X``, objectives ``F``, the ``violation`` of every design and
  the designs evaluated so far (:func:`read_json` reads it back as one record);
* a **checkpoint** (the population and the random generator's state after the last finished
  generation, and how many bytes of the other two files it covers) from which ``--resume``
  continues exactly. It is replaced atomically after every generation; its size does not grow.

A generation costs two appends (flushed to disk) and one small atomic write, whatever the
number of generations before it. Numbers are written as Python's shortest round-trip
representation, so reading a file back gives the same floats, bit for bit.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from suspension import files
from suspension.runs import Checkpoint, Generation

FORMAT_VERSION = 2
INFEASIBLE = "# infeasible: violation "
RUN = "# run "

__all__ = [
    "FORMAT_VERSION",
    "Generation",
    "RunFiles",
    "checkpoint_path",
    "format_generation",
    "format_json",
    "format_text",
    "generation_json",
    "read_json",
    "read_text",
    "run_id",
    "write_atomically",
]


def write_atomically(path: Path | str, text: str) -> Path:
    """Write ``text`` atomically: :func:`suspension.files.write_atomically`."""
    return files.write_atomically(path, text)


def run_id(settings: dict) -> str:
    """A short fingerprint of a run's settings: equal settings, equal id."""
    text = json.dumps(_to_json(settings), sort_keys=True, allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def checkpoint_path(json_path: Path | str) -> Path:
    """The checkpoint file beside a run's JSON record: ``r.json`` -> ``r.checkpoint.json``."""
    json_path = Path(json_path)
    stem = json_path.name[:-5] if json_path.name.endswith(".json") else json_path.name
    return json_path.with_name(stem + ".checkpoint.json")


def _line(values: np.ndarray) -> str:
    return " ".join(repr(float(value)) for value in values)


def format_generation(front: Generation) -> str:
    """One generation of the paper's text file: its ``Generation g: n solutions`` line, then
    an objective line and a design line per solution, and an ``# infeasible`` line after each
    design whose constraint violation is positive (each line ends with a newline)."""
    lines = [f"Generation {front.number}: {len(front.F)} solutions"]
    for f, x, v in zip(front.F, front.X, front.violation):
        lines.append(_line(f))
        lines.append(_line(x))
        if v > 0.0:
            lines.append(f"{INFEASIBLE}{float(v)!r}")
    return "\n".join(lines) + "\n"


def format_header(
    objective_names: Sequence[str],
    variable_names: Sequence[str],
    constraint: str | None = None,
    run: str | None = None,
) -> str:
    """The comment lines that open the paper's text file."""
    lines = [
        "# suspension optimize results: objectives " + " ".join(objective_names),
        "# design variables " + " ".join(variable_names),
        "# for each generation: one line of objective values, then one line of design variables,"
        " per solution of the first front",
    ]
    if constraint is not None:
        lines.append(
            f"# constraint: {constraint}; a design that breaks it is followed by a line "
            f"'{INFEASIBLE}V' (V its total violation)"
        )
    if run is not None:
        lines.append(f"{RUN}{run}")
    return "\n".join(lines) + "\n"


def format_text(
    fronts: Sequence[Generation | str],
    objective_names: Sequence[str],
    variable_names: Sequence[str],
    constraint: str | None = None,
    run: str | None = None,
) -> str:
    """The paper's results text for the given per-generation fronts.

    An item of ``fronts`` may also be the text :func:`format_generation` made of it before.
    """
    blocks = (item if isinstance(item, str) else format_generation(item) for item in fronts)
    return format_header(objective_names, variable_names, constraint, run) + "".join(blocks)


def read_text(path: Path | str) -> tuple[list[Generation], list[str], list[str]]:
    """Read the paper's results file back.

    Returns
    -------
    fronts : list of Generation
        With the violations of the ``# infeasible`` lines (zero elsewhere); ``n_evaluations``
        is not in this file (None).
    objective_names, variable_names : list of str

    Raises
    ------
    ValueError
        If the file does not follow the format (the message gives the line number).
    """
    text = _read(path).splitlines()
    objective_names: list[str] = []
    variable_names: list[str] = []
    fronts: list[Generation] = []
    number = 0

    def fail(message: str) -> ValueError:
        return ValueError(f"{path}: line {number}: {message}")

    rows: list[list[float]] = []
    violations: list[float] = []
    generation = None
    expected = 0

    def close_generation() -> None:
        if generation is None:
            return
        if len(rows) != 2 * expected:
            raise fail(
                f"generation {generation} announces {expected} solutions, found {len(rows) // 2}"
            )
        F = np.array(rows[0::2], dtype=float).reshape(expected, len(objective_names))
        X = np.array(rows[1::2], dtype=float).reshape(expected, len(variable_names))
        fronts.append(Generation(generation, X, F, np.array(violations, dtype=float)))

    for number, line in enumerate(text, start=1):
        if line.startswith("# suspension optimize results: objectives "):
            objective_names = line.split("objectives ", 1)[1].split()
        elif line.startswith("# design variables "):
            variable_names = line.split("variables ", 1)[1].split()
        elif line.startswith(INFEASIBLE):
            if generation is None or len(rows) % 2 or not rows or len(violations) * 2 != len(rows):
                raise fail("an '# infeasible' line that does not follow a design line")
            try:
                violations[-1] = float(line[len(INFEASIBLE) :])
            except ValueError:
                raise fail(f"cannot read the violation in {line!r}") from None
        elif line.startswith("#") or not line.strip():
            continue
        elif line.startswith("Generation "):
            close_generation()
            head, _, tail = line.partition(":")
            try:
                generation = int(head.split()[1])
                expected = int(tail.split()[0])
            except (IndexError, ValueError):
                raise fail(f"cannot read the generation header {line!r}") from None
            rows, violations = [], []
        else:
            if generation is None:
                raise fail("a line of numbers before the first 'Generation' header")
            try:
                values = [float(item) for item in line.split()]
            except ValueError:
                raise fail(f"not a line of numbers: {line!r}") from None
            width = len(objective_names) if len(rows) % 2 == 0 else len(variable_names)
            if len(values) != width:
                raise fail(f"expected {width} numbers, found {len(values)}")
            rows.append(values)
            if len(rows) % 2 == 0:
                violations.append(0.0)
    close_generation()
    if not objective_names or not variable_names:
        raise ValueError(f"{path}: the header lines naming objectives and variables are missing")
    return fronts, objective_names, variable_names


def _to_json(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, dict):
        return {key: _to_json(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_to_json(item) for item in value]
    return value


def generation_json(front: Generation) -> str:
    """One generation of the JSON record, encoded (one line, with its newline)."""
    item = {
        "generation": int(front.number),
        "n_evaluations": None if front.n_evaluations is None else int(front.n_evaluations),
        "X": np.asarray(front.X).tolist(),
        "F": np.asarray(front.F).tolist(),
        "violation": np.asarray(front.violation).tolist(),
    }
    return json.dumps(item, allow_nan=False) + "\n"


def json_header(settings: dict, extra: dict | None = None) -> str:
    """The first line of the JSON record: format version, settings, run id and ``extra``."""
    record = {
        "format_version": FORMAT_VERSION,
        "run": run_id(settings),
        "settings": _to_json(settings),
    }
    for key, value in _to_json(extra or {}).items():
        if key not in ("generations", "checkpoint"):
            record.setdefault(key, value)
    return json.dumps(record, allow_nan=False) + "\n"


def format_json(
    settings: dict, fronts: Sequence[Generation | str], extra: dict | None = None
) -> str:
    """The whole JSON record of a run: the header line, then one line per generation.

    An item of ``fronts`` may also be the text :func:`generation_json` made of it before.
    """
    items = (item if isinstance(item, str) else generation_json(item) for item in fronts)
    return json_header(settings, extra) + "".join(items)


def _read(path: Path | str) -> str:
    try:
        return Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError as error:
        raise ValueError(f"{path} is not a UTF-8 text file: {error.reason}") from None


def _fail(path, message: str) -> ValueError:
    return ValueError(f"{path} is not a results JSON record of suspension optimize: {message}")


def _array(path, item: dict, key: str, rows: int | None = None, ndim: int = 2) -> np.ndarray:
    try:
        array = np.asarray(item[key], dtype=float)
    except KeyError:
        raise _fail(path, f"a generation has no {key!r}") from None
    except (TypeError, ValueError):
        raise _fail(
            path, f"{key!r} of generation {item.get('generation')!r} is not a table of numbers"
        ) from None
    if array.size == 0:
        array = array.reshape((0,) * ndim if ndim == 1 else (0, 0))
    if array.ndim != ndim or (rows is not None and array.shape[0] != rows):
        raise _fail(
            path, f"{key!r} of generation {item.get('generation')!r} has shape {array.shape}"
        )
    return array


def _generation(path, line: str, number: int) -> Generation:
    try:
        item = json.loads(line, parse_constant=_no_constant)
    except (json.JSONDecodeError, ValueError) as error:
        raise _fail(path, f"line {number}: {error}") from None
    except RecursionError:
        raise _fail(path, f"line {number} is nested too deeply") from None
    if (
        not isinstance(item, dict)
        or not isinstance(item.get("generation"), int)
        or isinstance(item.get("generation"), bool)
    ):
        raise _fail(path, f"line {number} is not a generation")
    F = _array(path, item, "F")
    X = _array(path, item, "X", rows=F.shape[0])
    violation = _array(path, item, "violation", rows=F.shape[0], ndim=1)
    n_evaluations = item.get("n_evaluations")
    return Generation(
        item["generation"],
        X,
        F,
        violation,
        n_evaluations if isinstance(n_evaluations, int) else None,
    )


def _header(path, line: str) -> dict:
    try:
        record = json.loads(line, parse_constant=_no_constant)
    except (json.JSONDecodeError, ValueError) as error:
        raise _fail(path, f"line 1: {error}") from None
    except RecursionError:
        raise _fail(path, "line 1 is nested too deeply") from None
    if not isinstance(record, dict):
        raise _fail(path, f"its first line holds a {type(record).__name__}, not an object")
    if record.get("format_version") != FORMAT_VERSION:
        raise _fail(
            path, f"format_version must be {FORMAT_VERSION}, got {record.get('format_version')!r}"
        )
    if not isinstance(record.get("settings"), dict) or not isinstance(record.get("run"), str):
        raise _fail(path, "its first line has no 'settings' object or 'run' id")
    return record


def read_header(path: Path | str) -> dict:
    """The first line of a run's JSON record (format version, run id, settings, names)."""
    with open(path, "rb") as stream:
        first = stream.readline()
    try:
        return _header(path, first.decode("utf-8"))
    except UnicodeDecodeError:
        raise _fail(path, "line 1 is not UTF-8 text") from None


def read_json(path: Path | str, complete_only: bool = True) -> dict:
    """Read a run's JSON record (and its checkpoint file, when there is one).

    Returns
    -------
    dict
        The header's entries (``format_version``, ``run``, ``settings``, ``objective_names``,
        ...), ``generations`` (a list of :class:`Generation`) and ``checkpoint`` (the
        checkpoint file's contents, or None). A last line cut short by a killed run is left
        out when ``complete_only``.

    Raises
    ------
    ValueError
        If the file is damaged or is not such a record (one line saying what is wrong).
    """
    lines = _read(path).split("\n")
    if not lines[0].strip():
        raise _fail(path, "it is empty")
    record = _header(path, lines[0])
    body, tail = lines[1:-1], lines[-1]  # a complete file ends with a newline: tail == ""
    if tail and not complete_only:
        body.append(tail)
    record["generations"] = [
        _generation(path, line, number) for number, line in enumerate(body, start=2)
    ]
    check = checkpoint_path(path)
    record["checkpoint"] = read_checkpoint(check)["checkpoint"] if check.exists() else None
    return record


def _no_constant(name: str):
    raise ValueError(f"it holds {name}, which is not a number JSON allows")


def _digest(record: dict) -> str:
    """SHA-256 of a checkpoint's entries other than ``digest`` (canonical JSON)."""
    body = {key: value for key, value in record.items() if key != "digest"}
    text = json.dumps(body, sort_keys=True, allow_nan=False, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _prefix_sha256(path: Path, size: int, name: str, checkpoint: Path) -> str:
    """SHA-256 of the first ``size`` bytes of ``path``, which must end a line there."""
    actual = path.stat().st_size
    if actual < size:
        raise ValueError(
            f"{path} holds {actual} bytes, fewer than the {size} that {checkpoint} covers: "
            f"the {name} was cut short; it cannot be continued"
        )
    digest = hashlib.sha256()
    with open(path, "rb") as stream:
        left = size
        last = b""
        while left:
            block = stream.read(min(left, 1 << 20))
            if not block:
                break
            digest.update(block)
            last = block[-1:]
            left -= len(block)
    if last != b"\n":
        raise ValueError(
            f"{checkpoint} says the {name} {path} ends after {size} bytes, but that is not the "
            "end of a line; it cannot be continued"
        )
    return digest.hexdigest()


def read_checkpoint(path: Path | str) -> dict:
    """Read a checkpoint file: ``run``, ``generation``, byte counts and the ``checkpoint``.

    The checkpoint entry is checked by :meth:`Checkpoint.from_dict`; ``ValueError`` with one
    line when the file is damaged.
    """
    try:
        record = json.loads(_read(path), parse_constant=_no_constant)
    except (json.JSONDecodeError, ValueError) as error:
        raise ValueError(f"{path} is not a checkpoint file: {error}") from None
    except RecursionError:
        raise ValueError(f"{path} is not a checkpoint file: it is nested too deeply") from None
    keys = {
        "format_version": int,
        "run": str,
        "generation": int,
        "text_bytes": int,
        "json_bytes": int,
        "text_sha256": str,
        "json_sha256": str,
        "checkpoint": dict,
        "digest": str,
    }
    if not isinstance(record, dict) or any(
        not isinstance(record.get(key), kind) or isinstance(record.get(key), bool)
        for key, kind in keys.items()
    ):
        raise ValueError(
            f"{path} is not a checkpoint file of this version: it needs the entries "
            f"{list(keys)} (a checkpoint of an older version cannot be continued: start the "
            "run again with --force)"
        )
    if record["digest"] != _digest(record):
        raise ValueError(
            f"{path}: its contents do not match its digest (the file was changed or damaged); "
            "it cannot be continued: start the run again with --force"
        )
    if record["generation"] < 1 or record["text_bytes"] < 1 or record["json_bytes"] < 1:
        raise ValueError(
            f"{path}: generation {record['generation']}, text_bytes {record['text_bytes']} and "
            f"json_bytes {record['json_bytes']} must all be at least 1"
        )
    state = record["checkpoint"].get("rng_state")
    if not (
        isinstance(state, dict)
        and isinstance(state.get("state"), dict)
        and isinstance(state.get("bit_generator"), str)
    ):
        raise ValueError(f"{path} is not a checkpoint file: its random generator state is damaged")
    try:
        np.random.default_rng().bit_generator.state = state  # rejects a damaged state
        checkpoint = Checkpoint.from_dict(record["checkpoint"])
    except (KeyError, TypeError, ValueError, AttributeError) as error:
        raise ValueError(f"{path} is not a checkpoint file: {error!r}") from None
    if checkpoint.number != record["generation"]:
        raise ValueError(
            f"{path}: the checkpoint is of generation {checkpoint.number}, "
            f"the file says {record['generation']}"
        )
    return record


class RunFiles:
    """The three files of one run, written generation by generation.

    Parameters
    ----------
    text_path, json_path : Path
        The paper's text file and the JSON record; the checkpoint goes to
        :func:`checkpoint_path` of ``json_path``.
    settings : dict
        Everything that decides the run (its id is :func:`run_id` of it).
    objective_names, variable_names : sequence of str
    extra : dict, optional
        More entries for the JSON header (units, the constraint, ...).
    constraint : str, optional
        The constraint in words, for the text file's header.
    """

    def __init__(
        self,
        text_path,
        json_path,
        settings,
        objective_names,
        variable_names,
        extra=None,
        constraint=None,
    ):
        self.text_path, self.json_path = Path(text_path), Path(json_path)
        self.checkpoint_path = checkpoint_path(self.json_path)
        self.settings = settings
        self.run = run_id(settings)
        self.text_header = format_header(objective_names, variable_names, constraint, self.run)
        self.json_header = json_header(
            settings,
            {
                "objective_names": list(objective_names),
                "variable_names": list(variable_names),
                **(extra or {}),
            },
        )
        self.text_bytes = self.json_bytes = 0
        self._text_sha = hashlib.sha256()
        self._json_sha = hashlib.sha256()
        self.generations = 0
        self.last: Generation | None = None
        self.checkpoint: Checkpoint | None = None

    def start(self) -> None:
        """Begin a new run: the headers, written atomically; an old checkpoint removed."""
        self.checkpoint_path.unlink(missing_ok=True)
        files.write_atomically(self.text_path, self.text_header, name="--output")
        files.write_atomically(self.json_path, self.json_header, name="--json")
        self.text_bytes = len(self.text_header.encode("utf-8"))
        self.json_bytes = len(self.json_header.encode("utf-8"))
        self._text_sha = hashlib.sha256(self.text_header.encode("utf-8"))
        self._json_sha = hashlib.sha256(self.json_header.encode("utf-8"))

    def resume(self) -> Checkpoint | None:
        """Continue an interrupted run: check that the three files belong together, cut the
        records to the checkpoint's generation (a killed run may have written more), and
        return the checkpoint; None (after :meth:`start`) when the run was stopped before its
        first generation was recorded. ``ValueError`` when the files do not allow it."""
        if not self.checkpoint_path.exists():
            if read_header(self.json_path)["run"] == self.run and self._at_most_one_record():
                # stopped before its first checkpoint (the first generation's records may be
                # appended already): nothing to continue from, so the run starts over
                self.start()
                return None
            raise ValueError(
                f"{self.checkpoint_path} is missing: there is no checkpoint to "
                "continue from (start again without --resume)"
            )
        stored = read_checkpoint(self.checkpoint_path)
        if stored["run"] != self.run:
            raise ValueError(
                f"{self.checkpoint_path} belongs to another run (id {stored['run']},"
                f" this run's is {self.run})"
            )
        if not self.text_path.exists():
            raise ValueError(f"{self.text_path} is missing: the run cannot be continued")
        for path, size, expected, name in (
            (self.text_path, stored["text_bytes"], stored["text_sha256"], "text file"),
            (self.json_path, stored["json_bytes"], stored["json_sha256"], "JSON record"),
        ):
            if _prefix_sha256(path, size, name, self.checkpoint_path) != expected:
                raise ValueError(
                    f"{path}: its first {size} bytes are not the ones {self.checkpoint_path} "
                    f"recorded (the {name} was changed or damaged); it cannot be continued: "
                    "start the run again with --force"
                )
        with open(self.json_path, "rb") as stream:
            covered = stream.read(stored["json_bytes"]).decode("utf-8")
        if not covered.startswith(self.json_header):
            raise ValueError(f"{self.json_path} does not start with this run's settings line")
        lines = covered.split("\n")[1:-1]
        generations = [_generation(self.json_path, line, n) for n, line in enumerate(lines, 2)]
        numbers = [generation.number for generation in generations]
        if numbers != list(range(1, stored["generation"] + 1)):
            raise ValueError(
                f"{self.json_path} covers generations {numbers[:3]}...{numbers[-3:]} but "
                f"{self.checkpoint_path} is of generation {stored['generation']}: they do not "
                "belong together; it cannot be continued"
            )
        checkpoint = Checkpoint.from_dict(stored["checkpoint"])
        last = generations[-1]
        if last.n_evaluations is not None and last.n_evaluations != checkpoint.n_evaluations:
            raise ValueError(
                f"{self.checkpoint_path} has evaluated {checkpoint.n_evaluations} designs, its "
                f"record's last generation {last.n_evaluations}: they do not belong together"
            )
        files.truncate(self.text_path, stored["text_bytes"])
        files.truncate(self.json_path, stored["json_bytes"])
        self.text_bytes, self.json_bytes = stored["text_bytes"], stored["json_bytes"]
        with open(self.text_path, "rb") as stream:
            self._text_sha = hashlib.sha256(stream.read())
        self._json_sha = hashlib.sha256(covered.encode("utf-8"))
        self.generations = stored["generation"]
        self.last = last
        self.checkpoint = checkpoint
        return checkpoint

    def holds_only_headers(self) -> bool:
        """True when the run's files hold nothing but this run's headers: no checkpoint, and
        the text file and the JSON record each missing or byte for byte this run's header
        (one of them there). A run stopped right after writing its headers -- a full disk while
        the second was written, say -- left them: starting it again loses nothing."""
        if self.checkpoint_path.exists():
            return False
        present = False
        for path, header in (
            (self.text_path, self.text_header),
            (self.json_path, self.json_header),
        ):
            if not path.exists():
                continue
            expected = header.encode("utf-8")
            if not path.is_file() or path.stat().st_size != len(expected):
                return False
            if path.read_bytes() != expected:
                return False
            present = True
        return present

    def _at_most_one_record(self) -> bool:
        """True when the JSON record holds its header and at most one generation's line."""
        with open(self.json_path, "rb") as stream:
            return sum(1 for _ in stream) <= 2

    def add(self, generation: Generation) -> None:
        """Append one finished generation to both records, then replace the checkpoint."""
        block = format_generation(generation).encode("utf-8")
        line = generation_json(generation).encode("utf-8")
        files.append(self.text_path, block.decode("utf-8"))
        files.append(self.json_path, line.decode("utf-8"))
        self.text_bytes += len(block)
        self.json_bytes += len(line)
        self._text_sha.update(block)
        self._json_sha.update(line)
        self.generations, self.last = generation.number, generation
        if generation.checkpoint is not None:
            stored = {
                "format_version": FORMAT_VERSION,
                "run": self.run,
                "generation": generation.number,
                "text_bytes": self.text_bytes,
                "json_bytes": self.json_bytes,
                "text_sha256": self._text_sha.hexdigest(),
                "json_sha256": self._json_sha.hexdigest(),
                "checkpoint": generation.checkpoint.to_dict(),
            }
            stored["digest"] = _digest(stored)
            files.write_atomically(
                self.checkpoint_path,
                json.dumps(stored, allow_nan=False),
                name="checkpoint",
                sync_folder=False,
            )
