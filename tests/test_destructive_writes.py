"""No write destroys anything: the five destructive cases found by the hostile review.

Each test leaves the user's files byte-identical (or refuses before writing anything).
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from suspension import cli, files

SMALL = ["--pop-size", "8", "--generations", "3", "--seed", "1", "--no-progress"]


def snapshot(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}


def test_a_tilde_after_equals_is_expanded_once_for_every_check_and_write(
    tmp_path, monkeypatch, capsys
):
    home = tmp_path / "home"
    home.mkdir()
    (home / "x.txt").write_text("my thesis notes\n")
    (home / "x.json").write_text('{"mine": true}\n')
    monkeypatch.setenv("HOME", str(home))
    monkeypatch.chdir(tmp_path)
    before = snapshot(home)
    with pytest.raises(SystemExit) as stop:
        cli.main(["optimize", *SMALL, "--output=~/x.txt"])
    assert stop.value.code == 2
    assert snapshot(home) == before  # refused: the files exist and are not a run's
    assert not (tmp_path / "~").exists()
    assert "--force" in capsys.readouterr().err
    # and a run to a free name under ~ lands there, not in a folder named '~'
    assert cli.main(["optimize", *SMALL, "--output=~/run.txt"]) == 0
    assert (home / "run.txt").exists() and not (tmp_path / "~").exists()


@pytest.mark.parametrize("link", ["symlink", "hardlink"])
def test_a_lock_path_that_is_a_link_is_refused_and_its_target_untouched(tmp_path, link, capsys):
    victim = tmp_path / "v"
    victim.write_text("precious\n")
    lock = tmp_path / ".r.txt.lock"
    if link == "symlink":
        lock.symlink_to(victim)
    else:
        os.link(victim, lock)
    with pytest.raises(SystemExit) as stop:
        cli.main(["optimize", *SMALL, "--output", str(tmp_path / "r.txt")])
    assert stop.value.code == 2
    assert victim.read_text() == "precious\n"
    error = capsys.readouterr().err
    assert "lock file" in error and error.count("\n") == 1


def test_stale_cleanup_removes_only_the_package_s_own_temporaries(tmp_path, capsys):
    other = tmp_path / ".notes.2024.tmp"
    other.write_text("another program's file")
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        capture_output=True,
        text=True,
        check=True,
    )
    ours = tmp_path / files.temporary_name("old.txt", int(dead.stdout))
    ours.write_text("left by a killed run")
    assert cli.main(["optimize", *SMALL, "--output", str(tmp_path / "r.txt")]) == 0
    assert other.read_text() == "another program's file"
    assert not ours.exists()
    assert (
        cli.main(["road", "--plot", str(tmp_path / "a.png"), "--data", str(tmp_path / "a.csv")])
        == 0
    )
    assert other.exists()


HOLD = textwrap.dedent("""
    import sys, time
    from pathlib import Path
    from suspension import cli, problem
    real = problem.SuspensionProblem.optimize
    def held(self, *args, callback=None, **kwargs):
        def wrapped(record):
            callback(record)
            print("generation", record.number, flush=True)
            deadline = time.monotonic() + 300
            while record.number == 1 and not Path("release").exists():
                time.sleep(0.05)  # hold the run open until the test releases it
                assert time.monotonic() < deadline
        return real(self, *args, callback=wrapped, **kwargs)
    problem.SuspensionProblem.optimize = held
    sys.exit(cli.main(sys.argv[1:]))
""")


def held_run(tmp_path):
    """A first run, held open after its first generation until ``tmp_path/release`` exists."""
    first = subprocess.Popen(
        [sys.executable, "-c", HOLD, "optimize", *SMALL, "--output", str(tmp_path / "r.txt")],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
    )
    assert first.stdout.readline().startswith("generation 1")
    return first


def second_run(tmp_path, *arguments):
    """``suspension optimize`` beside the held run; it must be refused at once."""
    second = subprocess.run(
        [sys.executable, "-m", "suspension", "optimize", *SMALL, *arguments],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
    )
    assert second.returncode == 2, second.stderr
    assert "another run" in second.stderr


def release(tmp_path, first):
    (tmp_path / "release").touch()
    first.wait(timeout=120)
    assert first.returncode == 0, first.stderr


def test_two_runs_cannot_collide_through_the_checkpoint_name(tmp_path):
    first = held_run(tmp_path)
    try:
        second_run(tmp_path, "--output", str(tmp_path / "r.checkpoint.txt"))
    finally:
        release(tmp_path, first)
    from suspension import results

    assert results.read_checkpoint(tmp_path / "r.checkpoint.json")["generation"] == 3


def test_removing_the_lock_file_of_a_live_run_does_not_let_resume_run_beside_it(tmp_path):
    first = held_run(tmp_path)
    try:
        for lock in tmp_path.glob(".*.lock"):
            lock.unlink()
        second_run(tmp_path, "--output", str(tmp_path / "r.txt"), "--resume")
    finally:
        release(tmp_path, first)
    from suspension import results

    record = results.read_json(tmp_path / "r.json")
    assert [g.number for g in record["generations"]] == [1, 2, 3]


def test_road_refuses_existing_files_without_force(tmp_path, capsys):
    plot, data = tmp_path / "road.png", tmp_path / "road.csv"
    plot.write_bytes(b"my figure")
    data.write_text("my data\n")
    for arguments in (
        ["--plot", str(plot), "--data", str(tmp_path / "new.csv")],
        ["--plot", str(tmp_path / "new.png"), "--data", str(data)],
    ):
        with pytest.raises(SystemExit) as stop:
            cli.main(["road", *arguments])
        assert stop.value.code == 2
        assert "--force" in capsys.readouterr().err
    assert plot.read_bytes() == b"my figure" and data.read_text() == "my data\n"
    assert not (tmp_path / "new.csv").exists() and not (tmp_path / "new.png").exists()
    assert cli.main(["road", "--plot", str(plot), "--data", str(data), "--force"]) == 0
    assert plot.read_bytes() != b"my figure"


def test_an_exclusive_write_never_replaces_a_file_that_appeared(tmp_path):
    target = tmp_path / "road.csv"
    target.write_text("another run's data\n")
    with pytest.raises(FileExistsError):
        files.write_atomically(target, "mine\n", exclusive=True)
    assert target.read_text() == "another run's data\n"
    assert sorted(path.name for path in tmp_path.iterdir()) == ["road.csv"]  # no temporary left
    files.write_atomically(tmp_path / "new.csv", "mine\n", exclusive=True)
    assert (tmp_path / "new.csv").read_text() == "mine\n"


@pytest.mark.parametrize("created", ["--data", "--plot"])
def test_road_leaves_a_file_another_run_created_meanwhile(tmp_path, monkeypatch, capsys, created):
    """Two `road` runs at once on the same names: both pass the existence check, then the one
    that finishes second must not replace the first one's file."""
    plot, data = tmp_path / "road.png", tmp_path / "road.csv"
    appearing = data if created == "--data" else plot
    profiles = cli._track_profiles

    def meanwhile(road):
        appearing.write_bytes(b"the other run's file")  # after the check, before the writes
        return profiles(road)

    monkeypatch.setattr(cli, "_track_profiles", meanwhile)
    with pytest.raises(SystemExit) as stop:
        cli.main(["road", "--plot", str(plot), "--data", str(data)])
    assert stop.value.code == 2
    error = capsys.readouterr().err
    assert f"{created} {str(appearing)!r} was created by another process" in error
    assert error.count("\n") == 1
    assert appearing.read_bytes() == b"the other run's file"


@pytest.mark.parametrize("name", [".", "", "/"])
def test_an_output_without_a_file_name_is_one_clear_line(tmp_path, monkeypatch, name, capsys):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as stop:
        cli.main(["optimize", *SMALL, "--output", name])
    assert stop.value.code == 2
    error = capsys.readouterr().err
    assert "file name" in error and "PosixPath" not in error and error.count("\n") == 1


def test_a_stem_too_long_for_its_side_files_is_refused_before_any_work(tmp_path, capsys):
    stem = "r" * 236
    with pytest.raises(SystemExit) as stop:
        cli.main(["optimize", *SMALL, "--output", str(tmp_path / f"{stem}.txt")])
    assert stop.value.code == 2
    assert "bytes" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []
